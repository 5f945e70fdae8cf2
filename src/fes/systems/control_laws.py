"""Flight control laws of the benchmark aircraft: a digital normal law at the flight control computer's rate.

Type ``control_laws`` (record ``fcl`` in ``fesdb/control_laws.xml``). The flight control computer (FCC)
samples the sensors every ``sample_time`` (an integer multiple of the base step) and computes, in RCAM's
sign conventions (aileron dA positive rolls left, tailplane trailing edge down, rudder trailing edge left):

Lateral: roll-rate command with bank-angle hold, yaw damper, turn coordination
    The pilot's roll demand ``p_d`` (rad/s, right positive) is integrated into a bank reference
    ``phi_ref`` (the bank is held where the stick is released), clipped to ``bank_limit``::

        dA = K_p (p - p_d) + K_phi (phi - phi_ref)
        r_c = r - (g / V) sin(phi)                     turn coordination: the yaw rate of a level turn
        dR = K_r (r_c - w) - K_beta beta + pedal       w: the washout state, w' = (r_c - w) / tau_w

    dA is allocated to the four aileron panels antisymmetrically, panel i = s_i dA with the side signs
    ``s = (-1, -1, +1, +1)`` of :data:`fes.aircraft.rcam.PANEL_SIDE` (left panels trailing edge up for a
    positive dA): each panel deflects by dA, as RCAM's single aileron would. The law does not know which
    panel works: a jammed panel is compensated by the others through the feedback, and by the rudder.

Longitudinal: pitch-rate command with attitude hold
    The pilot's pitch demand ``q_d`` (rad/s, nose up positive) is integrated into a pitch reference
    ``theta_ref``::

        dT = I_e + K_q (q - q_d) + K_theta (theta - theta_ref),    I_e' = K_i (theta - theta_ref)

Auto-thrust holding speed
    On a complementary estimate ``V_e`` of the airspeed against ``V_ref`` = the trim speed plus the pilot's
    speed demand, both engines alike::

        V_e' = g (n_x - sin(theta)) + (V - V_e) / tau_V,    the acceleration along the path, and the
                                                              measured calibrated airspeed V below 1 / tau_V
        throttle = I_t - K_V (V_e - V_ref),    I_t' = -K_iV (V_e - V_ref)

    (as auto-thrust systems do: the measured airspeed moves with every gust, which the engines cannot
    follow; chasing it only moves the aircraft. ``tau_V`` = 0 uses the measured airspeed itself.)

Every error is taken from the operating point (the trim values of the measured signals), and the
integrators ``I_e``, ``I_t`` start at the trim tailplane and throttle, so the laws start in equilibrium.
Integrators are discrete (forward Euler at the FCC rate) and stop integrating while their command is at
its limit and the error would drive it further (anti-windup).

Gain scheduling: every gain is a table over the measured calibrated airspeed (``schedule_cas``),
interpolated linearly and held at the ends. A scheduled gain multiplies an error that is zero at the trim
(never a state that carries the trim), so the schedule adds no hidden terms to the linearised loops.

Timing: the computation takes one frame. The commands output during frame k were computed from the
samples of frame k - 1, so no output reads an input in the same step (the loop through the aircraft, and
any FDD design fed back into the laws, has no algebraic loop). The gains come from
``tools/design_control_laws.py``, which checks them on the linearised plants of the flight-envelope grid
with :mod:`fes.systems.loop_analysis` (the same linear model of the laws as :func:`law_statespace`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..aircraft.rcam import PANEL_SIDE
from ..blocks._base import ParameterError, compact, sample_time, scalar
from ..graph.block import Block, BlockContext, Params, register_block
from ..kernels import row_length

#: the measured signals the laws read, in the order of the linear model's inputs
MEASUREMENTS = ("p", "q", "r", "phi", "theta", "beta", "cas", "nx")
MEASUREMENT_UNITS = ("rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "m/s", "1")
#: the pilot's demands
DEMANDS = ("roll_demand", "pitch_demand", "pedal", "speed_demand")
DEMAND_UNITS = ("rad/s", "rad/s", "rad", "m/s")
#: the commands, in RCAM's control order (fes.aircraft.rcam.CONTROL_NAMES)
COMMANDS = ("ail_li", "ail_lo", "ail_ri", "ail_ro", "elevator", "rudder", "throttle1", "throttle2")
COMMAND_PORTS = tuple(f"{c}_cmd" for c in COMMANDS)
#: outputs that show what the laws aim at (for plots)
REFERENCES = ("bank_ref", "pitch_ref", "speed_ref")
REFERENCE_UNITS = ("rad", "rad", "m/s")

#: scheduled gains of each axis (tables over schedule_cas), with their SI units
LATERAL_GAINS = {
    "roll_rate_gain": "s",  # rad of dA per rad/s of roll rate
    "bank_gain": "1",  # rad of dA per rad of bank error
    "yaw_rate_gain": "s",  # rad of rudder per rad/s of washed-out yaw rate
    "sideslip_gain": "1",  # rad of rudder per rad of sideslip
}
LONGITUDINAL_GAINS = {
    "pitch_rate_gain": "s",  # rad of tailplane per rad/s of pitch rate
    "pitch_gain": "1",  # rad of tailplane per rad of attitude error
    "pitch_integral_gain": "1/s",  # rad/s of tailplane per rad of attitude error
    "speed_gain": "1",  # throttle (rad) per m/s of airspeed error
    "speed_integral_gain": "1",  # throttle (rad) per second per m/s of airspeed error (SI numbers: 1/s s/m)
}
GAINS = {**LATERAL_GAINS, **LONGITUDINAL_GAINS}

#: the inputs and outputs of each axis' linear model, in order
LATERAL_IO = (("p", "r", "phi", "beta"), ("ail_li", "ail_lo", "ail_ri", "ail_ro", "rudder"))
LONGITUDINAL_IO = (("q", "theta", "cas", "nx"), ("elevator", "throttle1", "throttle2"))


@dataclass(frozen=True)
class GainSchedule:
    """Gain tables over calibrated airspeed: ``breakpoints`` (m/s, increasing) and one table per gain."""

    breakpoints: np.ndarray
    tables: dict[str, np.ndarray]

    def speed(self, cas) -> np.ndarray:
        """The scheduling speed: ``cas`` (m/s) clipped to the breakpoints' range (also the turn
        coordination's V, which must stay away from zero)."""
        return np.clip(np.asarray(cas, dtype=float), self.breakpoints[0], self.breakpoints[-1])

    def at(self, cas) -> dict[str, np.ndarray]:
        """Every gain at calibrated airspeed ``cas`` (m/s, any shape), held constant beyond the ends."""
        cas = np.asarray(cas, dtype=float)
        return {k: np.interp(cas, self.breakpoints, v) for k, v in self.tables.items()}

    @classmethod
    def from_record(cls, record_or_params) -> GainSchedule:
        """The schedule of a ``control_laws`` record (nominal values) or of a block's per-run ``Params``."""
        get = record_or_params.get
        bp = np.asarray(get("schedule_cas"), dtype=float)
        bp = bp[0] if bp.ndim == 2 else bp
        tables = {}
        for k in GAINS:
            v = np.asarray(get(k), dtype=float)
            tables[k] = v[0] if v.ndim == 2 else v
        return cls(bp, tables)


def law_statespace(axis: str, gains: dict[str, np.ndarray], cas, sample_time: float, washout: float,
                   gravity: float = 9.81, speed_filter: float = 0.0, theta=0.0):
    """The linear model of one axis of the laws about a wings-level trim, for a batch of points.

    Parameters
    ----------
    axis:
        ``"lateral"`` (inputs p r phi beta, outputs the four panels and the rudder) or ``"longitudinal"``
        (inputs q theta cas nx, outputs tailplane and both throttles); see :data:`LATERAL_IO`,
        :data:`LONGITUDINAL_IO`.
    gains:
        The gains at each point, arrays (n,).
    cas:
        The scheduling speed at each point (m/s), (n,): :meth:`GainSchedule.speed` of the trim calibrated
        airspeed, the turn coordination's V.
    sample_time, washout:
        FCC period and washout time constant (s).
    gravity, speed_filter, theta:
        g (m/s^2), the auto-thrust's complementary filter time constant (s, 0: none) and the trim pitch
        attitude at each point (rad, (n,) or a scalar), about which its ``sin(theta)`` is linearised.

    Returns
    -------
    (A, B, C, D)
        Discrete matrices at ``sample_time``, (n, k, k) ... with the inputs the deviations of the measured
        signals from their trim and the outputs the deviations of the commands. The states are the washout
        or the two integrators, then the commands computed one frame earlier (the computation delay), so
        ``D`` is zero. Pilot demands and references are held at their trim (they are not in the loop).
    Longitudinal states: the two integrators, the airspeed estimate (with ``speed_filter`` > 0), then the
    commands.
    """
    cas = np.atleast_1d(np.asarray(cas, dtype=float))
    n = cas.shape[0]
    T = float(sample_time)
    g = {k: np.broadcast_to(np.asarray(v, dtype=float), (n,)) for k, v in gains.items()}
    if axis == "lateral":
        # states: washout w, then the commands li lo ri ro rudder; inputs p r phi beta
        a_w = np.exp(-T / washout)
        k_turn = gravity / cas  # r_c = r - (g / V) phi about wings level
        A = np.zeros((n, 6, 6))
        B = np.zeros((n, 6, 4))
        A[:, 0, 0] = a_w
        B[:, 0, 1] = 1.0 - a_w
        B[:, 0, 2] = -(1.0 - a_w) * k_turn
        for i, s in enumerate(PANEL_SIDE):
            B[:, 1 + i, 0] = s * g["roll_rate_gain"]
            B[:, 1 + i, 2] = s * g["bank_gain"]
        A[:, 5, 0] = -g["yaw_rate_gain"]
        B[:, 5, 1] = g["yaw_rate_gain"]
        B[:, 5, 2] = -g["yaw_rate_gain"] * k_turn
        B[:, 5, 3] = -g["sideslip_gain"]
        C = np.zeros((n, 5, 6))
        C[:, :, 1:] = np.eye(5)
    elif axis == "longitudinal":
        # states: I_e, I_t, [V_e], then the commands tailplane, throttle1, throttle2; inputs q theta cas nx
        filtered = speed_filter > 0
        e = 2 if filtered else None  # the airspeed estimate's state
        k = 3 if filtered else 2  # first command state
        A = np.zeros((n, k + 3, k + 3))
        B = np.zeros((n, k + 3, 4))
        A[:, 0, 0] = 1.0
        B[:, 0, 1] = T * g["pitch_integral_gain"]
        A[:, 1, 1] = 1.0
        A[:, k, 0] = 1.0
        B[:, k, 0] = g["pitch_rate_gain"]
        B[:, k, 1] = g["pitch_gain"]
        if filtered:
            # V_e+ = V_e + T (g (nx - cos(theta0) theta) + (cas - V_e) / tau)
            A[:, e, e] = 1.0 - T / speed_filter
            B[:, e, 2] = T / speed_filter
            B[:, e, 3] = T * gravity
            B[:, e, 1] = -T * gravity * np.cos(np.broadcast_to(np.asarray(theta, dtype=float), (n,)))
            A[:, 1, e] = -T * g["speed_integral_gain"]
            for j in (k + 1, k + 2):
                A[:, j, 1] = 1.0
                A[:, j, e] = -g["speed_gain"]
        else:
            B[:, 1, 2] = -T * g["speed_integral_gain"]
            for j in (k + 1, k + 2):
                A[:, j, 1] = 1.0
                B[:, j, 2] = -g["speed_gain"]
        C = np.zeros((n, 3, k + 3))
        C[:, :, k:] = np.eye(3)
    else:
        raise ValueError(f"axis must be 'lateral' or 'longitudinal', not {axis!r}")
    D = np.zeros((n, C.shape[1], B.shape[2]))
    return A, B, C, D


def law_reference_matrix(axis: str, gains: dict[str, np.ndarray], sample_time: float,
                         speed_filter: float = 0.0) -> np.ndarray:
    """How the references enter the states of :func:`law_statespace` (n, k, n_ref).

    Lateral: one reference, ``bank_ref``; longitudinal: ``pitch_ref`` and ``speed_ref``. For step responses
    (the design tool's performance figures); the references are not in the feedback loop.
    """
    n = np.broadcast_shapes(*(np.shape(v) for v in gains.values()))[0] if gains else 1
    g = {k: np.broadcast_to(np.asarray(v, dtype=float), (n,)) for k, v in gains.items()}
    T = float(sample_time)
    if axis == "lateral":
        B = np.zeros((n, 6, 1))
        for i, s in enumerate(PANEL_SIDE):
            B[:, 1 + i, 0] = -s * g["bank_gain"]
    elif axis == "longitudinal":
        k = 3 if speed_filter > 0 else 2
        B = np.zeros((n, k + 3, 2))
        B[:, 0, 0] = -T * g["pitch_integral_gain"]
        B[:, k, 0] = -g["pitch_gain"]
        B[:, 1, 1] = T * g["speed_integral_gain"]
        B[:, k + 1, 1] = B[:, k + 2, 1] = g["speed_gain"]
    else:
        raise ValueError(f"axis must be 'lateral' or 'longitudinal', not {axis!r}")
    return B


@register_block
class ControlLaws(Block):
    """The normal law of the benchmark aircraft as a held block at the FCC rate (see the module docstring).

    Inputs: the measured signals :data:`MEASUREMENTS` and the pilot's :data:`DEMANDS`. Outputs: the
    commands :data:`COMMAND_PORTS` (RCAM units: rad, the throttles in RCAM's throttle units) and the
    references :data:`REFERENCES`. The record links the aircraft in the role ``aircraft``: the trim values of
    its controls and of the measured signals in the operating point are where the laws start.
    """

    type_name = "control_laws"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = T = sample_time(self)
        self.schedule = GainSchedule.from_record(params)
        bp = self.schedule.breakpoints
        if bp.ndim != 1 or bp.size < 1 or np.any(np.diff(bp) <= 0) or np.any(bp <= 0):
            raise ParameterError(self, "schedule_cas", "must be positive airspeeds in increasing order")
        for k, v in self.schedule.tables.items():
            if v.shape != bp.shape:
                raise ParameterError(self, k, f"needs one value per breakpoint of schedule_cas ({bp.size}), "
                                     f"got {v.size}")
            if not np.all(np.isfinite(v)):
                raise ParameterError(self, k, "must be finite")
        tau_w = scalar(self, "washout_time_constant", positive=True)
        self._a_w = compact(np.exp(-T / tau_w))
        tau_v = scalar(self, "speed_filter_time_constant", nonnegative=True)
        self._speed_filter = bool(np.any(tau_v > 0))
        if self._speed_filter and not np.all(tau_v > 0):
            raise ParameterError(self, "speed_filter_time_constant", "must be 0 in every run or in none")
        self._k_v = compact(np.where(tau_v > 0, T / np.where(tau_v > 0, tau_v, 1.0), 0.0))
        self._g = compact(scalar(self, "gravity", positive=True))
        self._bank_limit = compact(scalar(self, "bank_limit", positive=True))
        self._roll_rate_limit = compact(scalar(self, "roll_rate_limit", positive=True))
        self._pitch_rate_limit = compact(scalar(self, "pitch_rate_limit", positive=True))
        self._pitch_min = compact(scalar(self, "pitch_min"))
        self._pitch_max = compact(scalar(self, "pitch_max"))
        limits = {}
        for surface in ("aileron", "elevator", "rudder", "throttle"):
            lo, hi = scalar(self, f"{surface}_min"), scalar(self, f"{surface}_max")
            if not np.all(lo < hi):
                raise ParameterError(self, f"{surface}_max", f"must be > {surface}_min")
            limits[surface] = (compact(lo), compact(hi))
        order = ("aileron",) * 4 + ("elevator", "rudder", "throttle", "throttle")
        self._cmd_min = np.stack(np.broadcast_arrays(*[limits[s][0] for s in order]), axis=-1)
        self._cmd_max = np.stack(np.broadcast_arrays(*[limits[s][1] for s in order]), axis=-1)

        for name, unit in zip(MEASUREMENTS, MEASUREMENT_UNITS):
            self.add_input(name, (), unit)
        for name, unit in zip(DEMANDS, DEMAND_UNITS):
            self.add_input(name, (), unit)
        for name in COMMAND_PORTS:
            self.add_output(name, (), "rad")
        for name, unit in zip(REFERENCES, REFERENCE_UNITS):
            self.add_output(name, (), unit)
        self._trim = self._operating_point()
        from .. import kernels

        #: the compiled update (fes.kernels.laws): parameter, trim and gain tables, or None for numpy
        self._kernel = self._kernel_tables() if kernels.enabled() else None
        if self._kernel is not None:
            from ..kernels.laws import law_update

            self._law_update = law_update  # (an import in the step costs a microsecond or two)

    def _kernel_tables(self):
        n = self.n_runs
        cols = [self._a_w, self._k_v, self._g, self._bank_limit, self._roll_rate_limit, self._pitch_rate_limit,
                self._pitch_min, self._pitch_max]
        cmd_min = np.broadcast_to(self._cmd_min, (np.shape(self._cmd_min)[0], 8))
        cmd_max = np.broadcast_to(self._cmd_max, (np.shape(self._cmd_max)[0], 8))
        rows = max([np.shape(c)[0] for c in cols] + [cmd_min.shape[0], cmd_max.shape[0]])
        rows = 1 if rows == 1 else n
        par = np.empty((rows, 24))
        for j, c in enumerate(cols):
            par[:, j] = np.broadcast_to(c, (rows,))
        par[:, 8:16] = np.broadcast_to(cmd_min, (rows, 8))
        par[:, 16:24] = np.broadcast_to(cmd_max, (rows, 8))
        trim = np.stack([self._trim[m] for m in MEASUREMENTS] + [self._trim[c] for c in COMMANDS], axis=1)
        gains = np.stack([self.schedule.tables[k] for k in GAINS])
        return (par, trim, np.ascontiguousarray(self.schedule.breakpoints, dtype=float),
                np.ascontiguousarray(gains, dtype=float))

    # -- equilibrium -----------------------------------------------------------------------------------------
    def _operating_point(self) -> dict[str, np.ndarray]:
        """Trim commands and measured values per run: this block's ports, else the linked aircraft's."""
        n = self.n_runs
        links = self.ctx.linked.get("aircraft", [])
        aircraft = links[0].record.id if links else None

        def value(own: str, signal: str, default: float) -> np.ndarray:
            v = self.ctx.op(own)
            if v is None and aircraft is not None:
                v = self.ctx.operating_point.get(f"{aircraft}.{signal}")
            if v is None:
                v = default
            return np.broadcast_to(np.asarray(v, dtype=float), (n,)).astype(float)

        trim = {c: value(f"{c}_cmd", c, 0.0) for c in COMMANDS}
        # without a trim the throttles start at the nearer limit of zero (an engine cannot run at 0)
        if self.ctx.op("throttle1_cmd") is None and aircraft is None:
            for c in ("throttle1", "throttle2"):
                trim[c] = np.clip(trim[c], self._cmd_min[..., 6], self._cmd_max[..., 6]) * np.ones(n)
        for m in MEASUREMENTS:
            trim[m] = value(m, m, 0.0)
        if np.any(trim["cas"] <= 0):
            trim["cas"] = np.where(trim["cas"] > 0, trim["cas"], self.schedule.breakpoints[0])
        return trim

    def initial_discrete(self):
        tr = self._trim
        cmd = np.stack([tr[c] for c in COMMANDS], axis=-1)
        r_c = tr["r"] - self._g / self.schedule.speed(tr["cas"]) * np.sin(tr["phi"])
        return {
            "bank_ref": tr["phi"].copy(),
            "pitch_ref": tr["theta"].copy(),
            "speed_ref": tr["cas"].copy(),
            "washout": r_c,
            "elevator_integrator": tr["elevator"].copy(),
            "throttle_integrator": tr["throttle1"].copy(),
            "speed_estimate": tr["cas"].copy(),
            "cmd": cmd,
        }

    # -- the law ------------------------------------------------------------------------------------------
    def output(self, t, x, z, u):
        cmd = z["cmd"]
        out = {name: cmd[:, i].copy() for i, name in enumerate(COMMAND_PORTS)}
        out.update(bank_ref=z["bank_ref"], pitch_ref=z["pitch_ref"], speed_ref=z["speed_ref"])
        return out

    def _update_kernel(self, z, u):
        n = self.n_runs
        # the kernel reads the 12 rows at each run: rows a multiple of 4 KiB apart (512 or 2,048 runs) would
        # share the level-1 cache's sets
        inputs = np.empty((12, row_length(n)))[:, :n]
        for j, name in enumerate((*MEASUREMENTS, *DEMANDS)):
            inputs[j] = u[name]
        new = {k: np.empty(n) for k in ("bank_ref", "pitch_ref", "speed_ref", "washout", "elevator_integrator",
                                         "throttle_integrator", "speed_estimate")}  # fmt: skip
        new["cmd"] = np.empty((n, 8))
        par, trim, bp, gains = self._kernel
        self._law_update(inputs, par, trim, bp, gains, float(self.sample_time), self._speed_filter,
                         z["bank_ref"], z["pitch_ref"], z["washout"], z["elevator_integrator"],
                         z["throttle_integrator"], z["speed_estimate"], new["bank_ref"], new["pitch_ref"],
                         new["speed_ref"], new["washout"], new["elevator_integrator"], new["throttle_integrator"],
                         new["speed_estimate"], new["cmd"])
        return new

    def update(self, t, x, z, u):
        if self._kernel is not None:
            return self._update_kernel(z, u)
        T = self.sample_time
        tr = self._trim
        f = {k: np.asarray(u[k], dtype=float) for k in (*MEASUREMENTS, *DEMANDS)}
        cas = f["cas"]
        v = self.schedule.speed(np.where(np.isfinite(cas), cas, tr["cas"]))
        k = self.schedule.at(v)
        lo, hi = self._cmd_min, self._cmd_max

        # lateral: roll-rate command, bank hold, yaw damper with turn coordination
        p_d = np.clip(f["roll_demand"], -self._roll_rate_limit, self._roll_rate_limit)
        roll = k["roll_rate_gain"] * (f["p"] - tr["p"] - p_d) + k["bank_gain"] * (f["phi"] - z["bank_ref"])
        r_c = f["r"] - self._g / v * np.sin(f["phi"])
        yaw = (k["yaw_rate_gain"] * (r_c - z["washout"]) - k["sideslip_gain"] * (f["beta"] - tr["beta"])
               + f["pedal"] + tr["rudder"])
        washout = z["washout"] + (1.0 - self._a_w) * (r_c - z["washout"])  # it removes the trim yaw rate too
        bank_ref = np.clip(z["bank_ref"] + T * p_d, -self._bank_limit, self._bank_limit)

        # longitudinal: pitch-rate command, attitude hold
        q_d = np.clip(f["pitch_demand"], -self._pitch_rate_limit, self._pitch_rate_limit)
        e_theta = f["theta"] - z["pitch_ref"]
        i_e = z["elevator_integrator"]
        elevator = i_e + k["pitch_rate_gain"] * (f["q"] - tr["q"] - q_d) + k["pitch_gain"] * e_theta
        step = T * k["pitch_integral_gain"] * e_theta
        i_e = np.clip(_integrate(i_e, step, elevator, lo[..., 4], hi[..., 4]), lo[..., 4], hi[..., 4])
        pitch_ref = np.clip(z["pitch_ref"] + T * q_d, self._pitch_min, self._pitch_max)

        # auto-thrust, on the complementary airspeed estimate: the acceleration along the path at high
        # frequency, the measured airspeed at low frequency (the equilibrium's acceleration is zero)
        speed_ref = tr["cas"] + f["speed_demand"]
        v_e = z["speed_estimate"]
        if self._speed_filter:
            accel = self._g * ((f["nx"] - tr["nx"]) - (np.sin(f["theta"]) - np.sin(tr["theta"])))
            v_next = v_e + T * accel + self._k_v * (cas - v_e)
            v_next = np.where(np.isfinite(v_next), v_next, v_e)
        else:
            v_e = v_next = cas
        e_v = v_e - speed_ref
        e_v = np.where(np.isfinite(e_v), e_v, 0.0)
        i_t = z["throttle_integrator"]
        throttle = i_t - k["speed_gain"] * e_v
        i_t = np.clip(_integrate(i_t, -T * k["speed_integral_gain"] * e_v, throttle, lo[..., 6], hi[..., 6]),
                      lo[..., 6], hi[..., 6])

        panels = np.stack([tr[c] for c in COMMANDS[:4]], axis=-1) + PANEL_SIDE * roll[:, None]
        cmd = np.concatenate([panels, np.stack([elevator, yaw, throttle, throttle], axis=-1)], axis=-1)
        cmd = np.clip(cmd, lo, hi)
        return {
            "bank_ref": bank_ref,
            "pitch_ref": pitch_ref,
            "speed_ref": speed_ref,
            "washout": washout,
            "elevator_integrator": i_e,
            "throttle_integrator": i_t,
            "speed_estimate": v_next,
            "cmd": cmd,
        }

    def describe(self):
        d = super().describe()
        d.update(schedule_cas=self.schedule.breakpoints.tolist())
        return d


def _integrate(state, step, command, lo, hi):
    """``state + step``, except while ``command`` is at a limit and ``step`` would push it further."""
    wind_up = ((command >= hi) & (step > 0)) | ((command <= lo) & (step < 0))
    return np.where(wind_up, state, state + step)
