"""Model-reference fault detection and identification (MRFDI) and the fault-tolerant twin-actuator control
(FTFC) of the seed paper (Jaganraj and Velu, 2019), as FDD designs of the design API.

MRFDI runs a reference model beside the aircraft and watches two channels:

actuator feedback
    The reference model of the primary elevator servo (a first-order lag of the nominal time constant,
    stepped exactly for the held command) predicts the deflection from the primary's command; the feedback
    instrument measures it. Their difference ``r_a`` is the actuator-feedback residual and its mean square
    about zero over an exponential window of ``actuator_window`` (the "variance in actuator feedback",
    ``actuator_rms`` its root) is compared with ``actuator_threshold``.
aircraft parameters
    Sequential least squares with forgetting (:class:`fes.analysis.identification.RecursiveLeastSquares`,
    memory ``memory``) identifies ``[A B]`` of the rigid body from the measured states (``u = V - U0``,
    ``w = U0 alpha``, ``q``, ``theta``) and the *commanded* inputs passed through the reference model of the
    actuators (elevator servo, engine lag), starting from the baseline. Regressors and outputs are passed
    through one state-variable filter ``F(s) = w^2 / (s^2 + 2 zeta w s + w^2)`` (``filter_frequency``,
    ``filter_damping``), which gives each signal's derivative without differentiating noise:
    ``s F x = A F x + B F u`` holds whenever the model does. The "variance in aircraft parameters" is the
    share of each derivative's forgetting-weighted energy by which the identified model's predictions differ
    from the baseline's, ``sum lambda^(N-k) |(theta - theta_0)^T phi_k|^2 / sum lambda^(N-k) |y_k|^2``, the
    largest over the four derivatives, compared with ``parameter_threshold``. A fault of the actuator
    (the aircraft does not answer its commands as the baseline says) or an uncontrolled disturbance (a
    gust: motion no input explains) moves the estimates; a fault of the feedback instrument does not, since
    the regression never reads it.

The seed paper's Table 3 combines the two: (1, 0) instrument fault, (1, 1) actuator fault, (0, 1) uncontrolled
disturbance, (0, 0) none. A channel raised at time ``t1`` is combined with whatever the other channel does up
to ``t1 + decision_time``: both raised within that time is an actuator fault (decided as soon as the second
rises); one alone for the whole time is an instrument fault or a disturbance. The decision is then latched (a
diagnosis, one alarm per run). Nothing is decided before ``warmup``, while the estimates settle.

FTFC (:class:`MrfdiFtfc`) adds the seed paper's Table 4: only an actuator fault moves control to the secondary
actuator. Its estimate ``allocation`` (0: primary, 1: secondary) feeds the allocation block
(:mod:`fes.systems.allocation`); it is a closed-loop design, one sample late so that the loop through the
autopilot has no algebraic loop.

Both designs are sampled at the autopilot's period (0.02 s), so the commands they read are constant between
their samples and the reference servo model is exact.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import cont2discrete

from ..aircraft.b747 import REFERENCE_A, REFERENCE_B, REFERENCE_AIRSPEED
from ..analysis.identification import RecursiveLeastSquares, join_state_space
from .api import Design, Setting
from .registry import register_design

#: the classes of the seed paper's Table 3, in the order of the alarms
CLASSES = ("actuator", "instrument", "disturbance")
ACTUATOR, INSTRUMENT, DISTURBANCE = range(3)
#: parameter names of [A B] in the order of the parameter-deviation residuals (rows of A and B, then columns)
PARAMETER_NAMES = tuple(f"d{m}{i + 1}{j + 1}" for m, cols in (("A", 4), ("B", 2)) for i in range(4)
                        for j in range(cols))


def diagnose(actuator_feedback, parameters) -> np.ndarray:
    """The seed paper's Table 3: (actuator, instrument, disturbance) flags from the two variance flags.

    ``actuator_feedback`` and ``parameters`` are bool arrays (any shape): whether the variance in actuator
    feedback and in the aircraft parameters exceeds its threshold. Returns bool ``(*shape, 3)``:
    (1, 0) -> instrument, (1, 1) -> actuator, (0, 1) -> disturbance, (0, 0) -> none.
    """
    a = np.asarray(actuator_feedback, dtype=bool)
    p = np.asarray(parameters, dtype=bool)
    return np.stack([a & p, a & ~p, ~a & p], axis=-1)


def ftfc_allocation(flags) -> np.ndarray:
    """The seed paper's Table 4: 1.0 (control on the secondary actuator) where the actuator-fault flag is
    raised, 0.0 (primary) for an instrument fault, a disturbance or no fault. ``flags`` is ``(..., 3)``."""
    return np.asarray(flags, dtype=bool)[..., ACTUATOR].astype(float)


class FirstOrderModel:
    """``tau dy/dt = u - y`` per run, stepped exactly for an input held over each sample of period ``ts``."""

    def __init__(self, tau, ts: float, n_runs: int):
        self.a = np.exp(-ts / np.broadcast_to(np.asarray(tau, dtype=float), (n_runs,)))
        self.y = np.zeros(n_runs)

    def step(self, u: np.ndarray) -> np.ndarray:
        """The output now (before ``u`` acts), then advance by one sample under ``u``."""
        y = self.y
        self.y = self.a * y + (1.0 - self.a) * u
        return y


class StateVariableFilter:
    """``F(s) = w^2 / (s^2 + 2 zeta w s + w^2)`` on every column of a signal, with its output's derivative.

    Discretised with ``scipy.signal.cont2discrete`` at the sample period: ``foh`` (a signal sampled from a
    continuous one) or ``zoh`` (a signal held between samples, such as a command), per column. The state starts
    at rest at zero (signals are perturbations from the trim).
    """

    def __init__(self, omega, zeta, ts: float, holds: tuple[str, ...], n_runs: int):
        w, z = float(omega), float(zeta)
        A = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])
        B = np.array([[0.0], [w * w]])
        C = np.eye(2)
        D = np.zeros((2, 1))
        self._mats = {}
        for method in set(holds):
            Ad, Bd, Cd, Dd, _ = cont2discrete((A, B, C, D), ts, method=method)
            self._mats[method] = (Ad, Bd[:, 0], Cd, Dd[:, 0])
        self.holds = holds
        self.x = np.zeros((n_runs, len(holds), 2))

    def step(self, u: np.ndarray):
        """Filtered values and derivatives ``(n_runs, k)`` each for the sample ``u`` (n_runs, k)."""
        out = np.empty((u.shape[0], len(self.holds), 2))
        nxt = np.empty_like(self.x)
        for method, (Ad, Bd, Cd, Dd) in self._mats.items():
            cols = [j for j, h in enumerate(self.holds) if h == method]
            x = self.x[:, cols]
            uu = u[:, cols]
            out[:, cols] = x @ Cd.T + uu[:, :, None] * Dd
            nxt[:, cols] = x @ Ad.T + uu[:, :, None] * Bd
        self.x = nxt
        return out[:, :, 0], out[:, :, 1]


@register_design
class Mrfdi(Design):
    """The seed paper's MRFDI on the B747 under altitude hold: actuator fault, instrument fault or uncontrolled
    disturbance, by Table 3. See the module documentation."""

    name = "mrfdi"
    version = "1.0"
    authors = ("FES project, after R. Jaganraj and R. Velu",)
    description = ("Model-reference FDI: actuator feedback against a reference servo model, sequential least "
                   "squares of [A B] against the baseline, combined by the seed paper's Table 3.")
    sample_time = 0.02
    inputs = (
        "b747_allocation.primary",      # the primary elevator's command
        "sen_b747_elevator.measured",   # its feedback instrument
        "b747_elevator_command.y",      # the effective elevator command (autopilot and excitation)
        "b747_throttle_command.y",      # the throttle command
        "sen_b747_airspeed.measured",
        "sen_b747_alpha.measured",
        "sen_b747_q.measured",
        "sen_b747_theta.measured",
    )
    residuals = ("actuator_feedback", "actuator_rms", "parameter_variance") + PARAMETER_NAMES
    sets_threshold = True  # on actuator_rms and parameter_variance (Table 3's two channels)
    alarms = ("actuator.act_b747_elevator", "sensor.sen_b747_elevator", "disturbance")
    #: per run: 3 reference models, 6 two-state filters, the least squares' information (21, symmetric) and
    #: right-hand side (24), 4 energies and the actuator-feedback mean square
    n_states = 3 + 12 + 21 + 24 + 4 + 1
    settings = {
        "A": Setting(REFERENCE_A.tolist(), "1", "baseline state matrix [u w q theta], SI"),
        "B": Setting(REFERENCE_B.tolist(), "1", "baseline control matrix [elevator throttle], SI"),
        "airspeed": Setting(REFERENCE_AIRSPEED, "m/s", "trim true airspeed U0 (u = V - U0, w = U0 alpha)",
                            positive=True),
        "servo_time_constant": Setting(0.1, "s", "reference model of the elevator servo", positive=True),
        "engine_time_constant": Setting(3.5, "s", "reference model of the engine lag", positive=True),
        # a stable filter: an undamped one rings for ever at its frequency
        "filter_frequency": Setting(1.0, "rad/s", "natural frequency of the state-variable filter", positive=True),
        "filter_damping": Setting(0.7, "1", "damping ratio of the state-variable filter", positive=True),
        # (the forgetting 1 - Ts / memory is in (0, 1] for a memory over one sample, 0.02 s; the least squares
        # refuses a shorter one at reset)
        "memory": Setting(60.0, "s", "memory of the sequential least squares (forgetting 1 - Ts / memory)",
                          positive=True),
        "prior_covariance": Setting(1e4, "1", "prior covariance of the estimates about the baseline", positive=True),
        "actuator_window": Setting(2.0, "s", "time constant of the actuator-feedback mean square", positive=True),
        "actuator_threshold": Setting(0.3, "deg", "threshold on the actuator-feedback RMS", minimum=0),
        "parameter_threshold": Setting(0.25, "1", "threshold on the parameter variance (share of energy)",
                                       minimum=0),
        "decision_time": Setting(20.0, "s", "time within which the two channels are combined (Table 3)",
                                 minimum=0),
        "warmup": Setting(100.0, "s", "no decision before this time", minimum=0),
    }

    def reset(self, n_runs, settings, ctx):
        ts = self.sample_time
        self.n = n_runs
        self.U0 = settings["airspeed"]
        theta0 = join_state_space(settings["A"], settings["B"])  # (n, 6, 4)
        self.theta0 = theta0
        self.servo = FirstOrderModel(settings["servo_time_constant"], ts, n_runs)
        self.servo_total = FirstOrderModel(settings["servo_time_constant"], ts, n_runs)
        self.engine = FirstOrderModel(settings["engine_time_constant"], ts, n_runs)
        omega, zeta = settings["filter_frequency"], settings["filter_damping"]
        if not (np.all(omega == omega[0]) and np.all(zeta == zeta[0])):
            raise ValueError("filter_frequency and filter_damping must be the same in every run")
        self.svf = StateVariableFilter(omega[0], zeta[0], ts, ("foh",) * 4 + ("zoh",) * 2, n_runs)
        forgetting = 1.0 - ts / settings["memory"]
        prior = settings["prior_covariance"][:, None, None] * np.eye(6)
        self.rls = RecursiveLeastSquares(n_runs, 6, 4, forgetting, theta0, prior)
        self.forgetting = forgetting
        self.energy = np.zeros((n_runs, 4))
        self.a_ms = np.zeros(n_runs)
        self.a_alpha = -np.expm1(-ts / settings["actuator_window"])
        self.a_threshold = settings["actuator_threshold"]
        self.p_threshold = settings["parameter_threshold"]
        self.decision_time = settings["decision_time"]
        self.warmup = settings["warmup"]
        self.t_actuator = np.full(n_runs, np.nan)  # first time each channel rose after the warm-up
        self.t_parameter = np.full(n_runs, np.nan)
        self.flags = np.zeros((n_runs, 3), dtype=bool)
        # the thresholds the decision holds the RMS and the variance against (the others decide nothing)
        self.threshold = np.full((n_runs, len(self.residuals)), np.nan)
        self.threshold[:, 1], self.threshold[:, 2] = self.a_threshold, self.p_threshold

    def step(self, t, u):
        primary, feedback, elevator_cmd, throttle_cmd, airspeed, alpha, q, theta = u.T
        # actuator feedback: the reference servo against the instrument
        reference = self.servo.step(primary)
        r_a = feedback - reference
        self.a_ms = self.a_ms + self.a_alpha * (r_a * r_a - self.a_ms)
        a_rms = np.sqrt(self.a_ms)

        # aircraft parameters: filtered regression on the measured states and the modelled deflections
        states = np.stack([airspeed - self.U0, self.U0 * alpha, q, theta], axis=1)
        deflections = np.stack([self.servo_total.step(elevator_cmd), self.engine.step(throttle_cmd)], axis=1)
        value, rate = self.svf.step(np.concatenate([states, deflections], axis=1))
        phi, y = value, rate[:, :4]
        theta_hat = self.rls.update(phi, y)
        self.energy = self.forgetting[:, None] * self.energy + y * y
        d = theta_hat - self.theta0  # (n, 6, 4)
        change = np.sum(d * (self.rls.information @ d), axis=1)  # (theta - theta_0)^T R (theta - theta_0) per row
        share = change / np.maximum(self.energy, 1e-300)
        p_var = np.max(share, axis=1)

        self._decide(t, a_rms > self.a_threshold, p_var > self.p_threshold)
        d_flat = np.concatenate([np.swapaxes(d[:, :4], 1, 2).reshape(self.n, 16),
                                 np.swapaxes(d[:, 4:], 1, 2).reshape(self.n, 8)], axis=1)
        residuals = np.concatenate([np.stack([r_a, a_rms, p_var], axis=1), d_flat], axis=1)
        return residuals, self.flags.astype(float)

    def _decide(self, t, actuator_high, parameter_high) -> None:
        """Table 3 over the decision window, latched once decided."""
        live = (t >= self.warmup) & ~self.flags.any(axis=1)
        self.t_actuator = np.where(live & actuator_high & np.isnan(self.t_actuator), t, self.t_actuator)
        self.t_parameter = np.where(live & parameter_high & np.isnan(self.t_parameter), t, self.t_parameter)
        ta, tp, T = self.t_actuator, self.t_parameter, self.decision_time
        a_seen, p_seen = ~np.isnan(ta), ~np.isnan(tp)
        both = a_seen & p_seen & (np.abs(ta - tp) <= T)
        a_alone = a_seen & (t >= ta + T) & ~(p_seen & (tp <= ta + T))
        p_alone = p_seen & (t >= tp + T) & ~(a_seen & (ta <= tp + T))
        self.flags = self.flags | (live[:, None] & diagnose(both | a_alone, both | p_alone))


@register_design
class MrfdiFtfc(Mrfdi):
    """MRFDI with the seed paper's fault-tolerant control logic (Table 4): its estimate ``allocation`` moves
    control to the secondary actuator on an actuator fault only. A closed-loop design."""

    name = "mrfdi_ftfc"
    description = "MRFDI (Table 3) driving the twin-actuator allocation by the seed paper's Table 4."
    estimates = ("allocation",)
    closed_loop = True
    direct_feedthrough = False

    def step(self, t, u):
        residuals, flags = super().step(t, u)
        return residuals, flags, ftfc_allocation(flags)[:, None]
