"""GARTEUR RCAM: the nonlinear rigid-body model of a twin-engine civil transport, vectorised over runs.

The Research Civil Aircraft Model (GARTEUR FM(AG08), TP-088-3, 1995) is the open stand-in for the
benchmark's confidential aircraft. This module holds its equations as pure numpy functions of
``(state, controls, wind, constants)``; every argument may carry any leading batch shape (the run index
first), and every per-run constant may be an array ``(n_runs,)`` (vectors ``(n_runs, 3)``, matrices
``(n_runs, 3, 3)``). There is no Python loop over runs, and the arithmetic is written column by column so a
later pass can fuse it (numba) without changing results.

State (14 per run, :data:`STATE_NAMES`)
    ``u v w`` body-axis velocity over the ground (m/s), ``p q r`` body rates (rad/s), ``phi theta psi``
    Euler angles (rad), ``north east altitude`` position (m, altitude positive up), ``eng1 eng2`` the engines'
    effective throttle after the thrust lag (RCAM throttle units: thrust = value x m x g).

Controls (8 per run, :data:`CONTROL_NAMES`)
    ``ail_li ail_lo ail_ri ail_ro`` four aileron panels (rad), ``elevator`` RCAM's all-moving tailplane
    (rad), ``rudder`` (rad), ``throttle1 throttle2`` (RCAM throttle units, the thrust command of engine i
    is throttle_i x m x g).

Aileron panels: convention
    Panel order left inboard, left outboard, right inboard, right outboard. Each deflection is positive
    trailing edge down. RCAM's single aileron input is ``dA = sum_i w_i s_i delta_i`` with side signs
    ``s = (-1, -1, +1, +1)`` and roll shares ``w_i`` (``panel_roll_share``, the two panels of a side summing
    to 1/2), so a positive dA (right trailing edge down, left up) rolls left, as in RCAM (Cl = -0.6 dA), and
    an antisymmetric deflection ``(-d, -d, d, d)`` is RCAM's ``dA = d``. RCAM has no yaw or drag from the
    ailerons, so each panel adds (our extension, not RCAM):

    - an adverse-yaw coefficient ``Cn_i = k_i Cl_i``, ``k_i = panel_yaw_ratio`` (negative: the yaw opposes
      the roll), where ``Cl_i = Du[0, 0] w_i s_i delta_i`` is the panel's share of RCAM's rolling moment;
    - a drag coefficient ``dCD_i = panel_drag_i |delta_i|``, added to RCAM's drag and acting at the panel's
      spanwise station ``y_i`` (``panel_span_station``, m), which gives a yawing moment
      ``dCD_i cos(alpha) y_i / cbar`` (and a rolling moment ``-dCD_i sin(alpha) y_i / cbar``).

    With ``panel_yaw_ratio`` and ``panel_drag`` zero the model is RCAM exactly.

Wind
    ``wind`` (3,) the air mass velocity in north-east-down axes (m/s: a steady wind), ``gust`` (3,) a
    body-axis air velocity (m/s: Dryden turbulence and discrete gusts), ``gust_rates`` (3,) rotational
    turbulence ``p_g q_g r_g`` (rad/s). The aerodynamics see the air-relative velocity
    ``V - R_nb wind - gust`` and rates ``omega - gust_rates``; the dynamics integrate the inertial velocity.

Density: ``density_model = "isa"`` (the default) uses the ISA density at altitude; ``"constant"`` RCAM's
constant ``rho0`` = 1.225 kg/m^3 (for RCAM's own check values).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Mapping, NamedTuple

import numpy as np

from ..errors import FesError
from ..graph.block import Block, BlockContext, Params, register_block
from . import atmosphere

STATE_NAMES = (
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude", "eng1", "eng2",
)  # fmt: skip
STATE_UNITS = ("m/s",) * 3 + ("rad/s",) * 3 + ("rad",) * 3 + ("m",) * 3 + ("rad",) * 2
CONTROL_NAMES = ("ail_li", "ail_lo", "ail_ri", "ail_ro", "elevator", "rudder", "throttle1", "throttle2")
CONTROL_UNITS = ("rad",) * 8
#: side sign of each aileron panel in RCAM's dA (left panels -1, right panels +1)
PANEL_SIDE = np.array([-1.0, -1.0, 1.0, 1.0])
N_STATES = len(STATE_NAMES)
N_CONTROLS = len(CONTROL_NAMES)

# state indices
U, V, W, P, Q, R, PHI, THETA, PSI, NORTH, EAST, ALT, ENG1, ENG2 = range(N_STATES)
# control indices
AIL_LI, AIL_LO, AIL_RI, AIL_RO, ELEVATOR, RUDDER, THROTTLE1, THROTTLE2 = range(N_CONTROLS)


@dataclass(frozen=True)
class Envelope:
    """RCAM's validity envelope and the surface and throttle limits a trim must respect (SI)."""

    tas: tuple[float, float] = (70.0, 110.0)
    altitude: tuple[float, float] = (0.0, 3000.0)
    mass: tuple[float, float] = (100000.0, 150000.0)
    xcg: tuple[float, float] = (0.15, 0.31)
    zcg: tuple[float, float] = (0.0, 0.21)
    aileron: tuple[float, float] = (np.deg2rad(-25.0), np.deg2rad(25.0))
    elevator: tuple[float, float] = (np.deg2rad(-25.0), np.deg2rad(10.0))
    rudder: tuple[float, float] = (np.deg2rad(-30.0), np.deg2rad(30.0))
    throttle: tuple[float, float] = (np.deg2rad(0.5), np.deg2rad(10.0))


#: record parameter name of each envelope field (a 2-vector ``min max``)
ENVELOPE_PARAMETERS = {
    "tas": "envelope_tas",
    "altitude": "envelope_altitude",
    "mass": "envelope_mass",
    "xcg": "envelope_xcg",
    "zcg": "envelope_zcg",
    "aileron": "limits_aileron",
    "elevator": "limits_elevator",
    "rudder": "limits_rudder",
    "throttle": "limits_throttle",
}


@dataclass(frozen=True)
class RcamConstants:
    """Every constant of the RCAM model, in SI (the fields are the parameters of an ``aircraft.rcam`` record).

    Defaults are GARTEUR RCAM's nominal values (mass 120 t, CG at 0.23 / 0 / 0.10 cbar) plus this project's
    aileron-panel extension, as shipped in ``fesdb/aircraft/rcam.xml`` (a test checks they agree). A scalar
    field may be an array (n_runs,), a vector field (n_runs, k), a matrix field (n_runs, k, m): the physics
    broadcasts them against the state's batch shape.
    """

    mass: Any = 120000.0
    #: inertia about the CG in body axes (kg m^2): RCAM's m x [[40.07, 0, -2.0923], [0, 64, 0], [-2.0923, 0, 99.92]]
    inertia: Any = field(
        default_factory=lambda: 120000.0 * np.array([[40.07, 0.0, -2.0923], [0.0, 64.0, 0.0], [-2.0923, 0.0, 99.92]])
    )
    #: mean aerodynamic chord (m), wing area (m^2), tail area (m^2), tail arm (m), wingspan (m, not in RCAM)
    cbar: Any = 6.6
    wing_area: Any = 260.0
    tail_area: Any = 64.0
    tail_arm: Any = 24.8
    wingspan: Any = 44.8
    #: CG and aerodynamic centre in RCAM's reference frame Fm (x aft, y right, z up), m
    cg_position: Any = field(default_factory=lambda: np.array([0.23 * 6.6, 0.0, 0.10 * 6.6]))
    ac_position: Any = field(default_factory=lambda: np.array([0.12 * 6.6, 0.0, 0.0]))
    #: engine thrust application points in Fm (m), one row per engine
    engine_position: Any = field(default_factory=lambda: np.array([[0.0, -7.94, -1.9], [0.0, 7.94, -1.9]]))
    gravity: Any = 9.81
    #: wing-body lift: CL = lift_slope (alpha - alpha_zero_lift) up to alpha_switch, then the cubic
    #: poststall = (a3, a2, a1, a0)
    lift_slope: Any = 5.5
    alpha_zero_lift: Any = np.deg2rad(-11.5)
    alpha_switch: Any = np.deg2rad(14.5)
    poststall: Any = field(default_factory=lambda: np.array([-768.5, 609.2, -155.2, 15.212]))
    #: downwash d(eps)/d(alpha), tail lift slope (1/rad), tail pitch-rate factor of alpha_t
    downwash_slope: Any = 0.25
    tail_lift_slope: Any = 3.1
    tail_rate_factor: Any = 1.3
    #: drag CD = cd0 + cd_k (cd_alpha alpha + cd_offset)^2
    cd0: Any = 0.13
    cd_k: Any = 0.07
    cd_alpha: Any = 5.5
    cd_offset: Any = 0.654
    #: side force CY = cy_beta beta + cy_rudder dR
    cy_beta: Any = -1.6
    cy_rudder: Any = 0.24
    #: static moment coefficients about the aerodynamic centre:
    #: [cl_beta beta, cm0 + cm_alpha (alpha - eps), cn_beta (1 - alpha / cn_beta_alpha) beta]
    cl_beta: Any = -1.4
    cm0: Any = -0.59
    cm_alpha: Any = -3.1 * 64.0 * 24.8 / (260.0 * 6.6)
    cn_beta: Any = 1.0
    cn_beta_alpha: Any = np.deg2rad(15.0)
    #: rate and control derivative matrices Dx, Du (rows roll, pitch, yaw; Du columns dA, dT, dR)
    rate_derivatives: Any = field(
        default_factory=lambda: np.array([[-11.0, 0.0, 5.0], [0.0, -4.03 * 64.0 * 24.8**2 / (260.0 * 6.6**2), 0.0],
                                          [1.7, 0.0, -11.5]])
    )  # fmt: skip
    control_derivatives: Any = field(
        default_factory=lambda: np.array([[-0.6, 0.0, 0.22], [0.0, -3.1 * 64.0 * 24.8 / (260.0 * 6.6), 0.0],
                                          [0.0, 0.0, -0.63]])
    )  # fmt: skip
    #: first-order thrust lag (s)
    engine_time_constant: Any = 1.5
    #: aileron panels (li, lo, ri, ro): roll share w_i, adverse-yaw ratio k_i = Cn_i / Cl_i, drag per rad of
    #: |deflection|, spanwise station (m, right positive)
    panel_roll_share: Any = field(default_factory=lambda: np.array([0.2, 0.3, 0.2, 0.3]))
    panel_yaw_ratio: Any = field(default_factory=lambda: np.array([-0.1, -0.1, -0.1, -0.1]))
    panel_drag: Any = field(default_factory=lambda: np.array([0.01, 0.01, 0.01, 0.01]))
    panel_span_station: Any = field(default_factory=lambda: np.array([-9.0, -19.0, 9.0, 19.0]))
    #: air density model: "isa" (ISA at altitude) or "constant" (rho0 everywhere, as RCAM itself)
    density_model: str = "isa"
    rho0: Any = 1.225
    envelope: Envelope = field(default_factory=Envelope)

    # -- construction -------------------------------------------------------------------------------------
    @classmethod
    def from_record(cls, record_or_params) -> RcamConstants:
        """Constants from an ``aircraft.rcam`` record (nominal SI values) or a block's per-run ``Params``.

        Per-run arrays that hold the same value in every run are reduced to that value, so the physics
        broadcasts a scalar instead of carrying (n_runs,) copies.
        """
        from ..db.model import Record

        per_run = not isinstance(record_or_params, Record)
        if per_run:
            source: Mapping[str, Any] = record_or_params

            def get(name):
                return source[name] if name in source else None
        else:
            record = record_or_params

            def get(name):
                return record.get(name)

        values: dict[str, Any] = {}
        for f in dataclasses.fields(cls):
            if f.name == "envelope":
                continue
            v = get(f.name)
            if v is None:
                continue
            if isinstance(v, str):
                values[f.name] = v
                continue
            v = np.asarray(v, dtype=float)
            if per_run and v.ndim >= 1 and v.shape[0] >= 1 and np.all(v == v[:1]):
                v = v[0]
            values[f.name] = v[()] if v.ndim == 0 else v
        env = {}
        for key, pname in ENVELOPE_PARAMETERS.items():
            v = get(pname)
            if v is not None:
                v = np.asarray(v, dtype=float)
                v = v[0] if per_run and v.ndim == 2 else v
                env[key] = (float(v[0]), float(v[1]))
        values["envelope"] = Envelope(**env)
        c = cls(**values)
        if c.density_model not in ("isa", "constant"):
            raise FesError(f"aircraft.rcam: density_model must be 'isa' or 'constant', not {c.density_model!r}")
        return c

    def replace(self, **changes) -> RcamConstants:
        return dataclasses.replace(self, **changes)

    def at(self, mass=None, xcg=None, zcg=None) -> RcamConstants:
        """The same aircraft at another mass (kg) and CG (fractions of cbar), arrays (n_runs,) allowed.

        Re-derives what the record derives from them: the inertia is proportional to the mass (RCAM's
        ``inertia = mass x matrix``) and the CG position is ``(xcg, ycg, zcg) x cbar``.
        """
        changes: dict[str, Any] = {}
        if mass is not None:
            mass = np.asarray(mass, dtype=float)
            ratio = np.asarray(self.inertia, dtype=float) / np.asarray(self.mass, dtype=float)[..., None, None]
            changes["mass"] = mass
            changes["inertia"] = mass[..., None, None] * ratio
        if xcg is not None or zcg is not None:
            cg = np.asarray(self.cg_position, dtype=float)
            cbar = np.asarray(self.cbar, dtype=float)
            shape = np.broadcast_shapes(cg.shape[:-1], np.shape(xcg) if xcg is not None else (),
                                        np.shape(zcg) if zcg is not None else ())  # fmt: skip
            cg = np.broadcast_to(cg, (*shape, 3)).copy()
            if xcg is not None:
                cg[..., 0] = np.asarray(xcg) * cbar
            if zcg is not None:
                cg[..., 2] = np.asarray(zcg) * cbar
            changes["cg_position"] = cg
        return dataclasses.replace(self, **changes)

    # -- derived ------------------------------------------------------------------------------------------
    @cached_property
    def inertia_inverse(self) -> np.ndarray:
        return np.linalg.inv(np.asarray(self.inertia, dtype=float))

    @property
    def xcg(self) -> np.ndarray:
        """CG x position as a fraction of cbar."""
        return np.asarray(self.cg_position)[..., 0] / self.cbar

    @property
    def zcg(self) -> np.ndarray:
        return np.asarray(self.cg_position)[..., 2] / self.cbar

    def select(self, index) -> RcamConstants:
        """The constants of the runs ``index`` (an int, a slice or a boolean mask); shared values are kept."""
        changes = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, (str, Envelope)):
                continue
            if np.ndim(v) > _FIELD_RANK.get(f.name, 0):
                changes[f.name] = np.asarray(v)[index]
        return dataclasses.replace(self, **changes)

    def batch_size(self) -> int:
        """The largest run count among the per-run constants (1 when all are nominal)."""
        n = 1
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, (str, Envelope)):
                continue
            rank = _FIELD_RANK.get(f.name, 0)
            shape = np.shape(v)
            if len(shape) > rank:
                n = max(n, shape[0])
        return n


#: the per-run rank of the non-scalar fields (vector 1, matrix 2)
_FIELD_RANK = {
    "inertia": 2, "cg_position": 1, "ac_position": 1, "engine_position": 2, "poststall": 1,
    "rate_derivatives": 2, "control_derivatives": 2, "panel_roll_share": 1, "panel_yaw_ratio": 1,
    "panel_drag": 1, "panel_span_station": 1,
}  # fmt: skip


class Evaluation(NamedTuple):
    """The model evaluated at one instant: the state derivative and what the outputs are made of."""

    xdot: np.ndarray  # (..., 14)
    alpha: np.ndarray  # rad
    beta: np.ndarray  # rad
    tas: np.ndarray  # m/s, air-relative
    rho: np.ndarray  # kg/m^3
    specific_force: np.ndarray  # (..., 3) aerodynamic + thrust force over m g, body axes
    ground_velocity: np.ndarray  # (..., 3) north, east, down (m/s)


def density(c: RcamConstants, altitude) -> np.ndarray:
    """Air density the aerodynamics use (kg/m^3): ISA at ``altitude`` or RCAM's constant."""
    if c.density_model == "constant":
        return np.broadcast_to(np.asarray(c.rho0, dtype=float), np.shape(altitude))
    return atmosphere.density(altitude)


def _sum4(a):
    """Sum over the last axis of length 4, in a fixed order (a reduction's order may depend on the batch shape,
    and a run must give the same bits alone or in any batch)."""
    return a[..., 0] + a[..., 1] + a[..., 2] + a[..., 3]


def rcam_aileron(c: RcamConstants, panels) -> np.ndarray:
    """RCAM's aileron input dA (rad) from the four panel deflections ``panels`` (..., 4)."""
    w = np.asarray(c.panel_roll_share, dtype=float)
    return _sum4(w * PANEL_SIDE * np.asarray(panels, dtype=float))


def antisymmetric_panels(d_a) -> np.ndarray:
    """Panel deflections (..., 4) equivalent to RCAM's aileron ``d_a`` (rad): (-dA, -dA, +dA, +dA)."""
    d_a = np.asarray(d_a, dtype=float)
    return d_a[..., None] * PANEL_SIDE


def evaluate(x, controls, c: RcamConstants, wind=None, gust=None, gust_rates=None) -> Evaluation:
    """Evaluate RCAM at states ``x`` (..., 14) and controls ``controls`` (..., 8).

    Parameters
    ----------
    x, controls:
        State and controls in the orders :data:`STATE_NAMES`, :data:`CONTROL_NAMES` (SI).
    c:
        The constants; per-run arrays broadcast against the batch shape ``x.shape[:-1]``.
    wind, gust, gust_rates:
        Optional (..., 3): steady wind in north-east-down axes (m/s), body-axis gust velocity (m/s) and
        rotational turbulence (rad/s). ``None`` is still air.

    Returns
    -------
    Evaluation
        ``xdot`` (..., 14) and the air data and forces the outputs are computed from.
    """
    x = np.asarray(x, dtype=float)
    controls = np.asarray(controls, dtype=float)
    u, v, w = x[..., U], x[..., V], x[..., W]
    p, q, r = x[..., P], x[..., Q], x[..., R]
    phi, theta, psi = x[..., PHI], x[..., THETA], x[..., PSI]
    h = x[..., ALT]

    sphi, cphi = np.sin(phi), np.cos(phi)
    sth, cth = np.sin(theta), np.cos(theta)
    spsi, cpsi = np.sin(psi), np.cos(psi)
    # rows of the direction cosine matrix from north-east-down to body axes
    r00, r01, r02 = cth * cpsi, cth * spsi, -sth
    r10, r11, r12 = sphi * sth * cpsi - cphi * spsi, sphi * sth * spsi + cphi * cpsi, sphi * cth
    r20, r21, r22 = cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi, cphi * cth

    # air-relative velocity and rates
    ua, va, wa = u, v, w
    if wind is not None:
        wind = np.asarray(wind, dtype=float)
        wn, we, wd = wind[..., 0], wind[..., 1], wind[..., 2]
        ua = ua - (r00 * wn + r01 * we + r02 * wd)
        va = va - (r10 * wn + r11 * we + r12 * wd)
        wa = wa - (r20 * wn + r21 * we + r22 * wd)
    if gust is not None:
        gust = np.asarray(gust, dtype=float)
        ua, va, wa = ua - gust[..., 0], va - gust[..., 1], wa - gust[..., 2]
    pa, qa, ra = p, q, r
    if gust_rates is not None:
        gust_rates = np.asarray(gust_rates, dtype=float)
        pa, qa, ra = p - gust_rates[..., 0], q - gust_rates[..., 1], r - gust_rates[..., 2]

    va_sq = ua * ua + va * va + wa * wa
    tas = np.sqrt(va_sq)
    alpha = np.arctan2(wa, ua)
    beta = np.arcsin(np.clip(va / tas, -1.0, 1.0))
    rho = density(c, h)
    qbar = 0.5 * rho * va_sq

    # controls
    panels = controls[..., AIL_LI : AIL_RO + 1]
    d_t = controls[..., ELEVATOR]
    d_r = controls[..., RUDDER]
    share = np.asarray(c.panel_roll_share, dtype=float)
    d_a = _sum4(share * PANEL_SIDE * panels)

    cbar, s_w, s_t, l_t = c.cbar, c.wing_area, c.tail_area, c.tail_arm
    # sin and cos of alpha = atan2(wa, ua) from the velocity components (two library calls fewer)
    inv_uw = 1.0 / np.sqrt(ua * ua + wa * wa)
    sa, ca = wa * inv_uw, ua * inv_uw

    # lift: wing-body (linear, then the post-stall cubic) and tailplane
    a3, a2, a1, a0 = (np.asarray(c.poststall)[..., i] for i in range(4))
    cl_wb = np.where(
        alpha <= c.alpha_switch,
        c.lift_slope * (alpha - c.alpha_zero_lift),
        ((a3 * alpha + a2) * alpha + a1) * alpha + a0,
    )
    eps = c.downwash_slope * (alpha - c.alpha_zero_lift)
    alpha_t = alpha - eps + d_t + c.tail_rate_factor * qa * l_t / tas
    cl = cl_wb + c.tail_lift_slope * (s_t / s_w) * alpha_t

    # drag, with the panels' increments
    panel_cd = np.asarray(c.panel_drag, dtype=float) * np.abs(panels)
    cd = c.cd0 + c.cd_k * (c.cd_alpha * alpha + c.cd_offset) ** 2 + _sum4(panel_cd)
    cy = c.cy_beta * beta + c.cy_rudder * d_r

    # aerodynamic force: stability axes [-CD, CY, -CL] q S, rotated to body axes
    fs_x, fs_y, fs_z = -cd * qbar * s_w, cy * qbar * s_w, -cl * qbar * s_w
    fa_x = ca * fs_x - sa * fs_z
    fa_y = fs_y
    fa_z = sa * fs_x + ca * fs_z

    # moment coefficients about the aerodynamic centre, body axes
    dx = np.asarray(c.rate_derivatives, dtype=float)
    du = np.asarray(c.control_derivatives, dtype=float)
    k = cbar / tas
    cl_roll = (
        c.cl_beta * beta
        + k * (dx[..., 0, 0] * pa + dx[..., 0, 1] * qa + dx[..., 0, 2] * ra)
        + du[..., 0, 0] * d_a + du[..., 0, 1] * d_t + du[..., 0, 2] * d_r
    )  # fmt: skip
    cm = (
        c.cm0 + c.cm_alpha * (alpha - eps)
        + k * (dx[..., 1, 0] * pa + dx[..., 1, 1] * qa + dx[..., 1, 2] * ra)
        + du[..., 1, 0] * d_a + du[..., 1, 1] * d_t + du[..., 1, 2] * d_r
    )  # fmt: skip
    cn = (
        c.cn_beta * (1.0 - alpha / c.cn_beta_alpha) * beta
        + k * (dx[..., 2, 0] * pa + dx[..., 2, 1] * qa + dx[..., 2, 2] * ra)
        + du[..., 2, 0] * d_a + du[..., 2, 1] * d_t + du[..., 2, 2] * d_r
    )  # fmt: skip
    # aileron panels: adverse yaw in proportion to each panel's rolling moment, and the yaw and roll of
    # each panel's drag at its spanwise station
    panel_cl = du[..., 0, 0, None] * share * PANEL_SIDE * panels
    station = np.asarray(c.panel_span_station, dtype=float)
    drag_arm = _sum4(panel_cd * station) / cbar
    cn = cn + _sum4(np.asarray(c.panel_yaw_ratio, dtype=float) * panel_cl) + ca * drag_arm
    cl_roll = cl_roll - sa * drag_arm

    qsc = qbar * s_w * cbar
    # transfer to the CG: M_cg = M_ac + F_A x (r_cg - r_ac), positions in Fm (RCAM's definition)
    cg = np.asarray(c.cg_position, dtype=float)
    ac = np.asarray(c.ac_position, dtype=float)
    dxc, dyc, dzc = cg[..., 0] - ac[..., 0], cg[..., 1] - ac[..., 1], cg[..., 2] - ac[..., 2]
    m_x = cl_roll * qsc + (fa_y * dzc - fa_z * dyc)
    m_y = cm * qsc + (fa_z * dxc - fa_x * dzc)
    m_z = cn * qsc + (fa_x * dyc - fa_y * dxc)

    # engines: thrust along body x at the engine's point; arm in body axes [Xcg - X, Y - Ycg, Zcg - Z]
    mass, g = c.mass, c.gravity
    eng = np.asarray(c.engine_position, dtype=float)
    thrust1 = x[..., ENG1] * mass * g
    thrust2 = x[..., ENG2] * mass * g
    arm1_y, arm1_z = eng[..., 0, 1] - cg[..., 1], cg[..., 2] - eng[..., 0, 2]
    arm2_y, arm2_z = eng[..., 1, 1] - cg[..., 1], cg[..., 2] - eng[..., 1, 2]
    m_y = m_y + arm1_z * thrust1 + arm2_z * thrust2
    m_z = m_z - arm1_y * thrust1 - arm2_y * thrust2

    f_x = fa_x + thrust1 + thrust2
    f_y = fa_y
    f_z = fa_z
    mg = mass * g

    # translational dynamics (inertial velocity, body axes), gravity included
    u_dot = f_x / mass - g * sth - (q * w - r * v)
    v_dot = f_y / mass + g * cth * sphi - (r * u - p * w)
    w_dot = f_z / mass + g * cth * cphi - (p * v - q * u)

    # rotational dynamics: I omega_dot = M - omega x I omega
    inertia = np.asarray(c.inertia, dtype=float)
    inv = c.inertia_inverse
    i_p = inertia[..., 0, 0] * p + inertia[..., 0, 1] * q + inertia[..., 0, 2] * r
    i_q = inertia[..., 1, 0] * p + inertia[..., 1, 1] * q + inertia[..., 1, 2] * r
    i_r = inertia[..., 2, 0] * p + inertia[..., 2, 1] * q + inertia[..., 2, 2] * r
    t_x = m_x - (q * i_r - r * i_q)
    t_y = m_y - (r * i_p - p * i_r)
    t_z = m_z - (p * i_q - q * i_p)
    p_dot = inv[..., 0, 0] * t_x + inv[..., 0, 1] * t_y + inv[..., 0, 2] * t_z
    q_dot = inv[..., 1, 0] * t_x + inv[..., 1, 1] * t_y + inv[..., 1, 2] * t_z
    r_dot = inv[..., 2, 0] * t_x + inv[..., 2, 1] * t_y + inv[..., 2, 2] * t_z

    # Euler angle kinematics
    phi_dot = p + (q * sphi + r * cphi) * sth / cth
    theta_dot = q * cphi - r * sphi
    psi_dot = (q * sphi + r * cphi) / cth

    # position over the ground: body velocity rotated to north-east-down
    v_n = r00 * u + r10 * v + r20 * w
    v_e = r01 * u + r11 * v + r21 * w
    v_d = r02 * u + r12 * v + r22 * w

    tau = c.engine_time_constant
    e1_dot = (controls[..., THROTTLE1] - x[..., ENG1]) / tau
    e2_dot = (controls[..., THROTTLE2] - x[..., ENG2]) / tau

    xdot = np.stack(
        [u_dot, v_dot, w_dot, p_dot, q_dot, r_dot, phi_dot, theta_dot, psi_dot, v_n, v_e, -v_d, e1_dot, e2_dot],
        axis=-1,
    )
    specific_force = np.stack(np.broadcast_arrays(f_x / mg, f_y / mg, f_z / mg), axis=-1)
    ground_velocity = np.stack([v_n, v_e, v_d], axis=-1)
    return Evaluation(xdot, alpha, beta, tas, rho, specific_force, ground_velocity)


def derivative(x, controls, c: RcamConstants, wind=None, gust=None, gust_rates=None) -> np.ndarray:
    """dx/dt (..., 14) of RCAM; see :func:`evaluate` for the arguments."""
    return evaluate(x, controls, c, wind, gust, gust_rates).xdot


#: names of the scalar outputs :func:`outputs` computes (besides the states)
AIR_DATA_NAMES = ("alpha", "beta", "tas", "cas", "mach", "nx", "ny", "nz", "gamma", "track", "ground_speed")
AIR_DATA_UNITS = ("rad", "rad", "m/s", "m/s", "1", "1", "1", "1", "rad", "rad", "m/s")
OUTPUT_NAMES = STATE_NAMES + AIR_DATA_NAMES


def outputs(x, controls, c: RcamConstants, wind=None, gust=None, gust_rates=None) -> dict[str, np.ndarray]:
    """RCAM's outputs: the states and the air data, load factors and flight path.

    ``nx, ny, nz`` are the load factors at the CG: the aerodynamic and thrust force over m g in body axes,
    with ``nz`` positive up (1 in level flight: ``nz = -Fz / (m g)``). ``gamma`` is the flight path angle
    over the ground (rad, climbing positive), ``track`` the ground track (rad from north), ``cas`` the
    calibrated airspeed in the ISA whatever the density model.
    """
    x = np.asarray(x, dtype=float)
    return outputs_of(x, evaluate(x, controls, c, wind, gust, gust_rates))


def outputs_of(x, ev: Evaluation) -> dict[str, np.ndarray]:
    """The outputs (as :func:`outputs`) at state ``x`` from its evaluation ``ev``."""
    h = x[..., ALT]
    out = {name: x[..., i] for i, name in enumerate(STATE_NAMES)}
    vn, ve, vd = ev.ground_velocity[..., 0], ev.ground_velocity[..., 1], ev.ground_velocity[..., 2]
    horizontal = np.hypot(vn, ve)
    out.update(
        alpha=ev.alpha,
        beta=ev.beta,
        tas=ev.tas,
        cas=atmosphere.cas_from_tas(ev.tas, h),
        mach=atmosphere.mach(ev.tas, h),
        nx=ev.specific_force[..., 0],
        ny=ev.specific_force[..., 1],
        nz=-ev.specific_force[..., 2],
        gamma=np.arctan2(-vd, horizontal),
        track=np.arctan2(ve, vn),
        ground_speed=np.sqrt(horizontal**2 + vd**2),
    )
    return out


# -- the block -----------------------------------------------------------------------------------------------

#: outputs that read inputs in the same step (the others are functions of the state alone)
_WIND_PORTS = ("wind", "gust", "gust_rates")
_FEEDTHROUGH = {
    "alpha": _WIND_PORTS, "beta": _WIND_PORTS, "tas": _WIND_PORTS, "cas": _WIND_PORTS, "mach": _WIND_PORTS,
    "nx": CONTROL_NAMES[:6] + _WIND_PORTS, "ny": CONTROL_NAMES[:6] + _WIND_PORTS,
    "nz": CONTROL_NAMES[:6] + _WIND_PORTS,
}  # fmt: skip


@register_block
class RcamBlock(Block):
    """The RCAM aircraft as a continuous block: 14 states per run, every constant a per-run parameter.

    Inputs: the eight controls of :data:`CONTROL_NAMES` (scalars), ``wind`` (3,) north-east-down steady
    wind (m/s), ``gust`` (3,) body-axis gust velocity (m/s), ``gust_rates`` (3,) rotational turbulence
    (rad/s); a wind port left unconnected is still air. Outputs: every state by name, ``state`` (14,), and
    :data:`AIR_DATA_NAMES`.

    The initial state is the trim in the engine's operating point (``<name>.state``, as
    :meth:`fes.analysis.trim.TrimResult.operating_point` gives it); without one the block trims itself in
    straight and level flight at its parameters ``trim_tas`` and ``trim_altitude``.
    """

    type_name = "aircraft.rcam"
    n_states = N_STATES

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.constants = RcamConstants.from_record(params)
        from .. import kernels

        #: the compiled path (fes.kernels), or None for numpy
        self._kernel = None
        if kernels.enabled("rcam"):
            from ..kernels.rcam import RcamKernel

            self._kernel = RcamKernel(self.constants, self.n_runs)
        for name, unit in zip(CONTROL_NAMES, CONTROL_UNITS):
            self.add_input(name, (), unit)
        self.add_input("wind", (3,), "m/s", "steady wind, north-east-down axes")
        self.add_input("gust", (3,), "m/s", "gust velocity, body axes")
        self.add_input("gust_rates", (3,), "rad/s", "rotational turbulence")
        for name, unit in zip(STATE_NAMES, STATE_UNITS):
            self.add_output(name, (), unit)
        self.add_output("state", (N_STATES,), "1", description="the state vector, STATE_NAMES order")
        for name, unit in zip(AIR_DATA_NAMES, AIR_DATA_UNITS):
            self.add_output(name, (), unit, feedthrough=_FEEDTHROUGH.get(name, ()))

    def initial_state(self) -> np.ndarray:
        n = self.n_runs
        x0 = self.ctx.op("state")
        if x0 is not None:
            return np.broadcast_to(np.asarray(x0, dtype=float), (n, N_STATES)).copy()
        from ..analysis.trim import trim_batch

        tas = np.broadcast_to(self.params.scalar("trim_tas") if "trim_tas" in self.params else 80.0, (n,))
        alt = np.broadcast_to(self.params.scalar("trim_altitude") if "trim_altitude" in self.params else 0.0, (n,))
        return trim_batch(self.constants, tas, alt).initial_state()

    def _signals(self, u):
        controls = np.stack([np.broadcast_to(np.asarray(u[k], dtype=float), (self.n_runs,)) for k in CONTROL_NAMES],
                            axis=-1)  # fmt: skip
        winds = [u.get(k) for k in _WIND_PORTS]
        return controls, [None if w is None else np.asarray(w, dtype=float) for w in winds]

    def derivative(self, t, x, z, u):
        if self._kernel is not None:
            return self._kernel.derivative(x, u)
        controls, (wind, gust, rates) = self._signals(u)
        return derivative(x, controls, self.constants, wind, gust, rates)

    def output(self, t, x, z, u):
        if self._kernel is not None:
            out = self._kernel.outputs(t, x, u)
        else:
            controls, (wind, gust, rates) = self._signals(u)
            out = outputs(x, controls, self.constants, wind, gust, rates)
        out["state"] = x
        return out

    def select_outputs(self, ports):
        """On the compiled path the air data and flight path outputs nobody reads are not computed."""
        if self._kernel is not None:
            self._kernel.select(ports)

    def integrate(self, t, h, x, z, u):
        """One RK4 step with the inputs held (see :meth:`fes.graph.block.Block.integrate`): the compiled
        kernel's fused step, reusing the first stage from the output call of the same step; ``None`` on the
        numpy path (the engine's RK4 then calls :meth:`derivative`)."""
        if self._kernel is None:
            return None
        return self._kernel.rk4_step(t, h, x, u)
