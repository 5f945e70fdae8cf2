"""Trim of the RCAM aircraft: straight and level flight, steady climb and coordinated turn, for many runs at once.

A trim is the state and controls at which the aircraft flies steadily: every body acceleration is zero,
the Euler angles hold (or the heading turns at the commanded rate) and the engines have settled. The
solver is a batch Newton iteration over all runs together (each run with its own mass, CG, airspeed and
altitude): one vectorised residual call per iteration evaluates the central-difference Jacobian of every
run, and ``numpy.linalg.solve`` takes the Newton step of every run.

Unknowns per run: angle of attack, sideslip, bank, RCAM's aileron dA (applied antisymmetrically to the
four panels), tailplane, rudder and one throttle setting shared by both engines. Equations: the six body
accelerations, and one lateral condition: wings level (phi = 0) for straight flight, zero lateral load
factor (ny = 0, the ball centred) in a turn, or zero sideslip on request. The pitch attitude follows from
the flight path angle (the rate-of-climb constraint of Stevens and Lewis), the body rates from the turn
rate.

A point outside RCAM's validity envelope is refused before solving, and a trim that needs a stalled wing,
a surface or a throttle beyond its limit is reported with the reason (:class:`TrimError`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..aircraft import atmosphere, rcam
from ..aircraft.rcam import RcamConstants
from ..errors import FesError

#: the unknowns of the trim, in order
UNKNOWNS = ("alpha", "beta", "phi", "aileron", "elevator", "rudder", "throttle")
_ALPHA, _BETA, _PHI, _AIL, _ELEV, _RUD, _THR = range(len(UNKNOWNS))
#: lateral conditions
LATERAL = ("wings_level", "zero_sideslip", "coordinated")


class TrimError(FesError):
    """No trim exists (stall, surface or throttle limit) or the solver did not converge."""


class EnvelopeError(TrimError):
    """The requested flight condition lies outside the aircraft model's validity envelope."""


@dataclass
class TrimResult:
    """Trimmed flight conditions of a batch of runs (every array has the run index first).

    Attributes
    ----------
    constants:
        The aircraft constants the trim was computed for (per-run arrays where they vary).
    tas, altitude, gamma, turn_rate:
        The requested condition: true airspeed (m/s), altitude (m), flight path angle (rad), turn rate
        (rad/s).
    state:
        (n, 14) trimmed state in :data:`fes.aircraft.rcam.STATE_NAMES` order (north = east = 0, psi the
        requested heading).
    controls:
        (n, 8) trimmed controls in :data:`fes.aircraft.rcam.CONTROL_NAMES` order.
    residual:
        (n,) the largest state derivative left (m/s^2, rad/s^2, rad/s), NaN where no trim was computed.
    ok:
        (n,) True where the run trimmed within limits and inside the envelope.
    reason:
        (n,) short reason code where not ``ok`` (``stall``, ``elevator_limit``, ``envelope_tas``, ...),
        ``""`` otherwise; ``message`` the sentence that explains it.
    iterations:
        Newton iterations taken.
    """

    constants: RcamConstants
    tas: np.ndarray
    altitude: np.ndarray
    gamma: np.ndarray
    turn_rate: np.ndarray
    state: np.ndarray
    controls: np.ndarray
    residual: np.ndarray
    ok: np.ndarray
    reason: np.ndarray
    message: np.ndarray
    iterations: int = 0

    def __len__(self) -> int:
        return self.state.shape[0]

    # -- named views ----------------------------------------------------------------------------------------
    @property
    def alpha(self) -> np.ndarray:
        """Angle of attack (rad)."""
        return np.arctan2(self.state[:, rcam.W], self.state[:, rcam.U])

    @property
    def beta(self) -> np.ndarray:
        """Sideslip (rad)."""
        speed = np.linalg.norm(self.state[:, : rcam.W + 1], axis=1)
        return np.arcsin(self.state[:, rcam.V] / speed)

    @property
    def phi(self) -> np.ndarray:
        return self.state[:, rcam.PHI]

    @property
    def theta(self) -> np.ndarray:
        return self.state[:, rcam.THETA]

    @property
    def elevator(self) -> np.ndarray:
        """RCAM tailplane deflection (rad)."""
        return self.controls[:, rcam.ELEVATOR]

    @property
    def aileron(self) -> np.ndarray:
        """RCAM's aileron dA (rad) the four panels make."""
        return rcam.rcam_aileron(self.constants, self.controls[:, : rcam.AIL_RO + 1])

    @property
    def rudder(self) -> np.ndarray:
        return self.controls[:, rcam.RUDDER]

    @property
    def throttle(self) -> np.ndarray:
        """(n, 2) throttle of each engine (RCAM units: thrust = throttle x m x g)."""
        return self.controls[:, rcam.THROTTLE1 : rcam.THROTTLE2 + 1]

    def select(self, index) -> TrimResult:
        """The runs ``index`` (a slice or a boolean mask) of this result, per-run constants included."""
        return TrimResult(
            self.constants.select(index), self.tas[index], self.altitude[index], self.gamma[index],
            self.turn_rate[index], self.state[index], self.controls[index], self.residual[index], self.ok[index],
            self.reason[index], self.message[index], self.iterations,
        )  # fmt: skip

    # -- for the engine's assembly --------------------------------------------------------------------------
    def initial_state(self) -> np.ndarray:
        """(n, 14) the aircraft block's initial continuous state."""
        return self.state.copy()

    def operating_point(self, name: str = "rcam") -> dict[str, np.ndarray]:
        """Steady values of the aircraft block ``name``'s ports: ``{"name.port": array}``.

        Inputs (the surfaces, throttles, and still air on the wind ports) and outputs (states, air data,
        load factors), so that actuators, engines and sensors linked to them can start in equilibrium too.
        """
        n = len(self)
        op = {f"{name}.{port}": self.controls[:, i].copy() for i, port in enumerate(rcam.CONTROL_NAMES)}
        for port in ("wind", "gust", "gust_rates"):
            op[f"{name}.{port}"] = np.zeros((n, 3))
        for port, value in rcam.outputs(self.state, self.controls, self.constants).items():
            op[f"{name}.{port}"] = np.broadcast_to(value, (n,)).copy()
        op[f"{name}.state"] = self.state.copy()
        return op

    def point(self, i: int = 0) -> dict:
        """Run ``i``'s trim as plain numbers (for the command line's JSON)."""
        out = rcam.outputs(self.state[i], self.controls[i], self.constants.select(i))
        return {
            "ok": bool(self.ok[i]),
            "reason": str(self.reason[i]),
            "tas": float(self.tas[i]),
            "altitude": float(self.altitude[i]),
            "gamma_deg": float(np.rad2deg(self.gamma[i])),
            "turn_rate_deg_s": float(np.rad2deg(self.turn_rate[i])),
            "mass": float(np.broadcast_to(self.constants.mass, (len(self),))[i]),
            "xcg": float(np.broadcast_to(self.constants.xcg, (len(self),))[i]),
            "alpha_deg": float(np.rad2deg(self.alpha[i])),
            "beta_deg": float(np.rad2deg(self.beta[i])),
            "phi_deg": float(np.rad2deg(self.phi[i])),
            "theta_deg": float(np.rad2deg(self.theta[i])),
            "tailplane_rad": float(self.elevator[i]),
            "aileron_rad": float(self.aileron[i]),
            "rudder_rad": float(self.rudder[i]),
            "throttle": [float(t) for t in self.throttle[i]],
            "panels_rad": {p: float(self.controls[i, k]) for k, p in enumerate(rcam.CONTROL_NAMES[:4])},
            "cas": float(out["cas"]),
            "mach": float(out["mach"]),
            "residual": float(self.residual[i]),
            "state": {s: float(self.state[i, k]) for k, s in enumerate(rcam.STATE_NAMES)},
            "iterations": int(self.iterations),
        }

    def raise_if_failed(self) -> None:
        """Raise :class:`EnvelopeError` or :class:`TrimError` naming every run that did not trim."""
        bad = np.flatnonzero(~self.ok)
        if bad.size == 0:
            return
        if len(self) == 1:
            text = str(self.message[0])
        else:
            lines = [f"run {i}: {self.message[i]}" for i in bad[:10]]
            if bad.size > 10:
                lines.append(f"... and {bad.size - 10} more runs")
            text = f"{bad.size} of {len(self)} runs have no trim:\n" + "\n".join(lines)
        envelope_only = all(str(r).startswith("envelope") for r in self.reason[bad])
        raise (EnvelopeError if envelope_only else TrimError)(text)


# -- envelope -----------------------------------------------------------------------------------------------


def envelope_violations(c: RcamConstants, tas, altitude) -> tuple[np.ndarray, np.ndarray]:
    """Reason codes and messages (arrays (n,), ``""`` inside) for points outside the validity envelope."""
    env = c.envelope
    tas = np.asarray(tas, dtype=float)
    altitude = np.asarray(altitude, dtype=float)
    n = tas.shape[0]
    mass = np.broadcast_to(np.asarray(c.mass, dtype=float), (n,))
    xcg = np.broadcast_to(c.xcg, (n,))
    zcg = np.broadcast_to(c.zcg, (n,))
    reason = np.full(n, "", dtype=object)
    message = np.full(n, "", dtype=object)
    mach = atmosphere.mach(tas, np.clip(altitude, -1000.0, 20000.0))
    checks = [
        ("envelope_tas", tas, env.tas, 1.0, "m/s", "true airspeed",
         " (RCAM has a constant zero-lift drag, no Mach effects and altitude-independent thrust: a "
         "high-speed or cruise point would trim numerically but mean nothing)"),
        ("envelope_altitude", altitude, env.altitude, 1.0, "m", "altitude",
         " (RCAM is a low-altitude model: thrust does not lapse with altitude)"),
        ("envelope_mass", mass, env.mass, 1e-3, "t", "mass", ""),
        ("envelope_xcg", xcg, env.xcg, 1.0, "cbar", "CG position xcg", ""),
        ("envelope_zcg", zcg, env.zcg, 1.0, "cbar", "CG height zcg", ""),
    ]  # fmt: skip
    tol = 1e-9
    for code, value, (lo, hi), scale, unit, what, why in checks:
        out = (value < lo - tol * max(1.0, abs(lo))) | (value > hi + tol * max(1.0, abs(hi)))
        for i in np.flatnonzero(out):
            extra = f", Mach {mach[i]:.3g}" if code == "envelope_tas" else ""
            text = f"{what} {value[i] * scale:g} {unit}{extra} is outside {lo * scale:g} to {hi * scale:g} {unit}{why}"
            if reason[i]:  # every violation is named; the first gives the reason code
                message[i] += "; " + text
            else:
                reason[i] = code
                message[i] = "outside the validity envelope: " + text
    return reason, message


# -- the trim ------------------------------------------------------------------------------------------------


def _theta_from_gamma(alpha, beta, phi, gamma):
    """Pitch attitude giving flight path angle ``gamma`` (Stevens and Lewis' rate-of-climb constraint)."""
    a = np.cos(alpha) * np.cos(beta)
    b = np.sin(phi) * np.sin(beta) + np.cos(phi) * np.sin(alpha) * np.cos(beta)
    sg = np.sin(gamma)
    return np.arctan2(a * b + sg * np.sqrt(np.maximum(a * a - sg * sg + b * b, 0.0)), a * a - sg * sg)


def _state_controls(y, tas, altitude, gamma, turn_rate, heading=0.0):
    """State (..., 14) and controls (..., 8) of the unknowns ``y`` (..., 7)."""
    alpha, beta, phi = y[..., _ALPHA], y[..., _BETA], y[..., _PHI]
    theta = _theta_from_gamma(alpha, beta, phi, gamma)
    shape = y.shape[:-1]
    x = np.zeros((*shape, rcam.N_STATES))
    x[..., rcam.U] = tas * np.cos(alpha) * np.cos(beta)
    x[..., rcam.V] = tas * np.sin(beta)
    x[..., rcam.W] = tas * np.sin(alpha) * np.cos(beta)
    x[..., rcam.P] = -turn_rate * np.sin(theta)
    x[..., rcam.Q] = turn_rate * np.cos(theta) * np.sin(phi)
    x[..., rcam.R] = turn_rate * np.cos(theta) * np.cos(phi)
    x[..., rcam.PHI] = phi
    x[..., rcam.THETA] = theta
    x[..., rcam.PSI] = heading
    x[..., rcam.ALT] = altitude
    x[..., rcam.ENG1] = y[..., _THR]
    x[..., rcam.ENG2] = y[..., _THR]
    u = np.zeros((*shape, rcam.N_CONTROLS))
    u[..., : rcam.AIL_RO + 1] = rcam.antisymmetric_panels(y[..., _AIL])
    u[..., rcam.ELEVATOR] = y[..., _ELEV]
    u[..., rcam.RUDDER] = y[..., _RUD]
    u[..., rcam.THROTTLE1] = y[..., _THR]
    u[..., rcam.THROTTLE2] = y[..., _THR]
    return x, u


def _residuals(y, c, tas, altitude, gamma, turn_rate, lateral_eq):
    """The 7 trim equations (..., 7) at unknowns ``y`` (..., 7)."""
    x, u = _state_controls(y, tas, altitude, gamma, turn_rate)
    ev = rcam.evaluate(x, u, c)
    g = np.empty(y.shape)
    g[..., :6] = ev.xdot[..., :6]
    # lateral condition: 0 wings level, 1 zero sideslip, 2 zero lateral load factor
    g[..., 6] = np.where(
        lateral_eq == 0, y[..., _PHI], np.where(lateral_eq == 1, y[..., _BETA], ev.specific_force[..., 1])
    )
    return g, ev.xdot


def _max_residual(xdot, turn_rate):
    parts = np.abs(xdot[..., :8])
    return np.maximum(
        parts.max(axis=-1),
        np.maximum(np.abs(xdot[..., rcam.PSI] - turn_rate), np.abs(xdot[..., rcam.ENG1 :]).max(axis=-1)),
    )


# a point outside the envelope (1e308 m/s) is refused by name; its arithmetic, carried with the others, would
# only add numpy's overflow warnings to the message
@np.errstate(over="ignore", invalid="ignore")
def trim_batch(
    constants: RcamConstants,
    tas,
    altitude,
    *,
    gamma=0.0,
    turn_rate=0.0,
    heading=0.0,
    lateral: str | None = None,
    check_envelope: bool = True,
    on_failure: str = "raise",
    tol: float = 1e-11,
    max_iterations: int = 40,
) -> TrimResult:
    """Trim RCAM for every run of a batch at once.

    Parameters
    ----------
    constants:
        The aircraft; per-run arrays (mass, CG, ...) give each run its own aircraft (:meth:`RcamConstants.at`).
    tas, altitude:
        True airspeed (m/s) and altitude (m), scalars or arrays (n,).
    gamma:
        Flight path angle (rad, climb positive), scalar or (n,).
    turn_rate:
        Turn rate (rad/s, right turn positive), scalar or (n,); non-zero for a steady turn.
    heading:
        Initial heading psi (rad), scalar or (n,); it does not change the trim.
    lateral:
        ``"wings_level"`` (phi = 0), ``"zero_sideslip"`` (beta = 0) or ``"coordinated"`` (ny = 0). By default
        wings level in straight flight and coordinated in a turn.
    check_envelope:
        Refuse points outside the record's validity envelope (reason ``envelope_*``).
    on_failure:
        ``"raise"``: raise :class:`EnvelopeError` / :class:`TrimError` if any run fails; ``"report"``: return
        the result with ``ok`` False and the reason for those runs.
    tol:
        Newton convergence tolerance on the largest trim equation.

    Returns
    -------
    TrimResult
    """
    if on_failure not in ("raise", "report"):
        raise FesError(f"on_failure must be 'raise' or 'report', not {on_failure!r}")
    if lateral is not None and lateral not in LATERAL:
        raise FesError(f"lateral must be one of {', '.join(LATERAL)}, not {lateral!r}")
    n = max(np.size(tas), np.size(altitude), np.size(gamma), np.size(turn_rate), constants.batch_size())
    tas = np.broadcast_to(np.asarray(tas, dtype=float), (n,)).copy()
    altitude = np.broadcast_to(np.asarray(altitude, dtype=float), (n,)).copy()
    gamma = np.broadcast_to(np.asarray(gamma, dtype=float), (n,)).copy()
    turn_rate = np.broadcast_to(np.asarray(turn_rate, dtype=float), (n,)).copy()
    c = constants

    if lateral is None:
        lateral_eq = np.where(turn_rate == 0.0, 0, 2)
    else:
        lateral_eq = np.full(n, LATERAL.index(lateral))
        if lateral == "wings_level" and np.any(turn_rate != 0.0):
            raise FesError("a turn cannot be flown wings level: use lateral='coordinated' or 'zero_sideslip'")

    reason = np.full(n, "", dtype=object)
    message = np.full(n, "", dtype=object)
    bad_input = ~(np.isfinite(tas) & np.isfinite(altitude) & (tas > 0.0))
    reason[bad_input] = "invalid_condition"
    message[bad_input] = "airspeed must be a positive finite number and altitude finite"
    if check_envelope:
        env_reason, env_message = envelope_violations(c, np.where(bad_input, 1.0, tas), altitude)
        take = (env_reason != "") & (reason == "")
        reason[take], message[take] = env_reason[take], env_message[take]
    active = reason == ""

    # initial guess from the lift and drag balances (RCAM's lift and drag, thrust-free)
    rho = rcam.density(c, altitude)
    weight = np.asarray(c.mass, dtype=float) * c.gravity
    qs = 0.5 * rho * tas**2 * c.wing_area
    cos_bank = 1.0 / np.sqrt(1.0 + (turn_rate * tas / c.gravity) ** 2)
    cl_needed = weight * np.cos(gamma) / (qs * cos_bank)
    y = np.zeros((n, len(UNKNOWNS)))
    y[:, _ALPHA] = np.clip(cl_needed / c.lift_slope + c.alpha_zero_lift, -0.1, c.alpha_switch - 0.02)
    y[:, _PHI] = np.where(lateral_eq == 0, 0.0, np.arctan(turn_rate * tas / c.gravity))
    y[:, _ELEV] = -0.1
    cd_guess = c.cd0 + c.cd_k * (c.cd_alpha * y[:, _ALPHA] + c.cd_offset) ** 2
    y[:, _THR] = (cd_guess * qs + weight * np.sin(gamma)) / (2.0 * weight)

    alpha_cap = c.alpha_switch + 0.1  # keep the iteration out of the meaningless deep-stall branch
    steps = 0.5 ** np.arange(8)  # line-search step lengths
    h = 1e-7
    eye = np.eye(len(UNKNOWNS)) * h
    conv = np.zeros(n, dtype=bool)
    args = (tas, altitude, gamma, turn_rate, lateral_eq)
    g, _ = _residuals(y, c, *args)
    norm = np.abs(g).max(axis=1)
    iterations = 0
    for iterations in range(1, max_iterations + 1):
        conv = (norm < tol) | ~active
        if conv.all():
            break
        # central-difference Jacobian of all runs in one batch: (2 k, n, k) evaluations
        probes = np.concatenate([y[None] + eye[:, None, :], y[None] - eye[:, None, :]])
        gp, _ = _residuals(probes, c, *args)
        k = len(UNKNOWNS)
        jac = np.moveaxis((gp[:k] - gp[k:]) / (2.0 * h), 0, -1)  # (n, equations, unknowns)
        with np.errstate(all="ignore"):
            ok_jac = np.isfinite(jac).all(axis=(1, 2)) & (np.abs(np.linalg.det(jac)) > 1e-300)
            safe = np.where(ok_jac[:, None, None], jac, np.eye(k))
            delta = -np.linalg.solve(safe, g[..., None])[..., 0]
        delta[~ok_jac | conv] = 0.0
        # backtracking line search, every step length tried at once
        trial = y[None] + steps[:, None, None] * delta[None]
        trial[..., _ALPHA] = np.clip(trial[..., _ALPHA], -0.3, alpha_cap)
        gt, _ = _residuals(trial, c, *args)
        nt = np.abs(gt).max(axis=2)
        nt = np.where(np.isfinite(nt), nt, np.inf)
        better = nt < norm[None]
        first = np.where(better.any(axis=0), better.argmax(axis=0), len(steps) - 1)
        take = np.arange(n)
        y_new = trial[first, take]
        improved = better[first, take] & ~conv
        y = np.where(improved[:, None], y_new, y)
        g = np.where(improved[:, None], gt[first, take], g)
        norm = np.where(improved, nt[first, take], norm)
        if not (improved | conv).any():
            break

    x, u = _state_controls(y, tas, altitude, gamma, turn_rate, np.broadcast_to(heading, (n,)))
    ev = rcam.evaluate(x, u, c)
    residual = _max_residual(ev.xdot, turn_rate)
    alpha = np.arctan2(x[:, rcam.W], x[:, rcam.U])
    env = c.envelope
    d_a = y[:, _AIL]

    def flag(mask, code, text):
        sel = mask & (reason == "")
        for i in np.flatnonzero(sel):
            reason[i] = code
            message[i] = text(i)

    def where(i):
        mass = float(np.broadcast_to(np.asarray(c.mass, dtype=float), (n,))[i])
        return f"at TAS {tas[i]:g} m/s, altitude {altitude[i]:g} m, mass {mass / 1000:g} t"

    converged = norm < tol
    stalled = alpha > np.asarray(c.alpha_switch) - 1e-9
    flag(stalled | (~converged & (alpha > np.asarray(c.alpha_switch) - 0.03)), "stall",
         lambda i: f"no trim {where(i)}: the wing would need an angle of attack of {np.rad2deg(alpha[i]):.1f} "
                   f"deg or more, beyond the stall (alpha_switch {np.rad2deg(np.asarray(c.alpha_switch)):.1f} "
                   "deg); fly faster or lighter")  # fmt: skip
    flag(~converged, "no_convergence",
         lambda i: f"no trim {where(i)}: the Newton iteration did not converge (largest equation "
                   f"{norm[i]:.3g} after {iterations} iterations)")  # fmt: skip
    limits = [
        ("elevator_limit", y[:, _ELEV], env.elevator, "tailplane"),
        ("throttle_limit", y[:, _THR], env.throttle, "throttle"),
        ("aileron_limit", d_a, env.aileron, "aileron"),
        ("rudder_limit", y[:, _RUD], env.rudder, "rudder"),
    ]
    for code, value, (lo, hi), what in limits:
        unit = "" if what == "throttle" else " rad"
        flag((value < lo) | (value > hi), code,
             lambda i, value=value, lo=lo, hi=hi, what=what, unit=unit: (
                 f"no trim {where(i)}: the {what} would have to be {value[i]:.4g}{unit} "
                 f"({np.rad2deg(value[i]):.2f} deg), outside its limits {lo:.4g} to {hi:.4g}{unit} "
                 f"({np.rad2deg(lo):.2f} to {np.rad2deg(hi):.2f} deg)"))  # fmt: skip

    ok = reason == ""
    state = np.where(active[:, None], x, np.nan)
    controls = np.where(active[:, None], u, np.nan)
    residual = np.where(active, residual, np.nan)
    result = TrimResult(c, tas, altitude, gamma, turn_rate, state, controls, residual, ok, reason, message,
                        iterations)  # fmt: skip
    if on_failure == "raise":
        result.raise_if_failed()
    return result


def trim(constants: RcamConstants, tas: float, altitude: float, **kwargs) -> TrimResult:
    """Trim one flight condition; :func:`trim_batch` with scalars, raising when no trim exists."""
    kwargs.setdefault("on_failure", "raise")
    return trim_batch(constants, tas, altitude, **kwargs)


# -- the scenario initialiser ---------------------------------------------------------------------------------


def _aircraft_constants(record, values, n: int) -> RcamConstants:
    """The per-run constants of aircraft ``record`` from the sampled ``values`` ("record.param" -> (n, ...))."""
    from ..graph.block import Params

    params = Params()
    for name, p in record.parameters.items():
        key = f"{record.id}.{name}"
        if p.is_text:
            params[name] = p.value
        elif key in values:
            params[name] = np.asarray(values[key], dtype=float)
        else:
            params[name] = np.broadcast_to(np.asarray(p.value, dtype=float), (n, *np.shape(p.value)))
    return RcamConstants.from_record(params)


def _initial_trim(record, db, values, members, n_runs):
    """Initialiser of ``initial.trim`` records: every run trimmed for its own sampled aircraft."""
    links = record.role_links("aircraft")
    if not links:
        raise TrimError(f'initial condition {record.id!r} names no aircraft (add <link role="aircraft" to="..."/>)',
                        location=record.location)  # fmt: skip
    aircraft_id = links[0].to
    if aircraft_id not in members:
        raise TrimError(f"initial condition {record.id!r} trims {aircraft_id!r}, which is not a block of the "
                        "scenario", location=record.location)  # fmt: skip
    aircraft = db[aircraft_id]
    if aircraft.type != "aircraft.rcam":
        raise TrimError(f"{record.id!r} can trim an aircraft.rcam, not a {aircraft.type}", location=record.location)
    c = _aircraft_constants(aircraft, values, n_runs)

    def get(name, default=0.0):
        key = f"{record.id}.{name}"
        if key in values:
            return np.asarray(values[key], dtype=float).reshape(n_runs)
        return np.full(n_runs, float(record.get(name, default)))

    lateral = record.get("lateral", "auto")
    try:
        result = trim_batch(c, get("tas"), get("altitude"), gamma=get("gamma"), turn_rate=get("turn_rate"),
                            heading=get("heading"), lateral=None if lateral == "auto" else lateral)  # fmt: skip
    except TrimError as exc:
        raise type(exc)(f"initial condition {record.id!r}: {exc.message}", location=record.location) from None
    return result.operating_point(aircraft_id)


def _register() -> None:
    from ..graph.assemble import register_initialiser

    register_initialiser("initial.trim", validate=True)(_initial_trim)  # one nominal trim: milliseconds


_register()
