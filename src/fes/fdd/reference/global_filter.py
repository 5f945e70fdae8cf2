"""What the two global filters share: the nominal servo models in front of a linear filter, and its adaptive
threshold.

A global filter (:mod:`.hinf`, :mod:`.kalman`) reads the lateral measurements and commands of
:data:`.lateral.FILTER_INPUTS`. Each command goes through the nominal servo loop of its surface
(:class:`.servo.ServoModel`: delay, first-order response, rate limit, stops), and the linear filter reads the
measurements and the modelled surface positions, ``x+ = A x + B [y; d]``, ``r = C x + D [y; d]``, discrete at
the design's sample time, started at rest. Its residual estimates ``f``, the deviation of the left inboard
aileron from its servo model (:mod:`.lateral`).

The threshold is ``base + manoeuvre_gain x m + turbulence_gain x w`` (:mod:`.envelope`), with

- ``m`` the manoeuvre activity: the peak envelope of the largest deviation of the four aileron commands from
  their trim (:class:`.envelope.DeflectionEnvelope`). One linear model at nominal mass and CG is wrong in
  proportion to the deflections a manoeuvre asks for;
- ``w`` the turbulence level: the RMS of the measured lateral load factor between about 10 and 30 rad/s
  above its still-air level (:class:`.envelope.TurbulenceLevel`). The rolling gusts of turbulence move the
  aircraft as a fault of the left inboard panel would, so in turbulence the threshold must rise above what
  they do, and in still air it must not.

So the filters stay sensitive in still air and silent in turbulence, where the faults they are built for
(0.5 to 4 deg on a panel with a fifth of the roll power) are smaller than what the gusts do to the residual.

Where the compiled kernels are in use (:func:`fes.kernels.enabled` at reset), a sample is one call of
:func:`fes.kernels.fdd.global_filter_step` (servo models, activity, core and evaluation), with the
coefficients of the numpy objects; otherwise the objects step themselves. The two agree to a few ulp.
"""

from __future__ import annotations

import numpy as np

from ... import kernels
from ..api import Design, Setting
from .envelope import DeflectionEnvelope, TurbulenceLevel
from .lateral import COMMANDS, FILTER_INPUTS, MEASUREMENTS, SERVOS
from .servo import NOMINAL, ServoModel

#: the alarm class of the global filters: any fault of the left inboard aileron (liquid, solid, disconnection)
ALARM = "fault.act_ail_li"
SERVO_SETTINGS = ("time_constant", "rate_limit", "position_min", "position_max", "delay")
_ACTUATORS = tuple(SERVOS[c][1] for c in COMMANDS)
_N_MEAS = len(FILTER_INPUTS) - len(COMMANDS)
#: the aileron commands (columns of the commands) of the manoeuvre activity
AILERONS = slice(1, 5)
#: the measured signal of the turbulence level: the lateral load factor
TURBULENCE_SIGNAL = "sen_ny.measured"
_NY = MEASUREMENTS.index(TURBULENCE_SIGNAL)
#: the activity signals, in the order of the gains
ACTIVITY = ("manoeuvre", "turbulence")


def servo_settings() -> dict[str, Setting]:
    """The nominal servo figures of the five lateral surfaces, in command order, as design settings."""
    def nominal(field):
        return [getattr(NOMINAL[a], field) for a in _ACTUATORS]

    def deg(values):
        return [float(np.round(np.degrees(v), 9)) for v in values]

    return {
        "time_constant": Setting(nominal("time_constant"), "s", "nominal servo time constants (rud li ri lo ro)",
                                 positive=True),
        "rate_limit": Setting(deg(nominal("rate_limit")), "deg/s", "nominal servo rate limits", positive=True),
        "position_min": Setting(deg(nominal("position_min")), "deg", "nominal lower stops"),
        "position_max": Setting(deg(nominal("position_max")), "deg", "nominal upper stops"),
        "delay": Setting(nominal("delay"), "s", "nominal command delays", minimum=0),
    }


def activity_settings() -> dict[str, Setting]:
    """The settings of the two activity signals of the threshold (:mod:`.envelope`)."""
    return {
        "manoeuvre_decay": Setting(2.0, "s", "decay time constant of the aileron deflection envelope",
                                   positive=True),
        "turbulence_band": Setting([0.1, 0.03], "s", "high-pass and low-pass time constants of the lateral "
                                   "load factor's band", positive=True),
        "turbulence_level_time": Setting([1.0, 20.0], "s", "rise and fall time constants of its mean square",
                                         positive=True),
        "turbulence_floor": Setting(0.0007, "1", "its RMS in still air with the transport-grade accelerometer "
                                    "(0.001 g noise), subtracted (g)", minimum=0),
    }


class Activity:
    """The manoeuvre activity and the turbulence level of a global filter, per run: ``(n_runs, 2)``.

    Steps on the commands (the five lateral ones, :data:`.lateral.COMMANDS` order) and the lateral load factor.
    The tuning tool runs the same object over the logged traces, so its samples are the design's own.
    """

    def __init__(self, settings, sample_time: float):
        self.manoeuvre = DeflectionEnvelope(settings["manoeuvre_decay"], sample_time)
        self.turbulence = TurbulenceLevel(settings["turbulence_band"], settings["turbulence_level_time"],
                                          settings["turbulence_floor"], sample_time)

    def reset(self, n_runs: int) -> None:
        self.manoeuvre.reset(n_runs)
        self.turbulence.reset(n_runs)

    def step(self, commands: np.ndarray, ny: np.ndarray) -> np.ndarray:
        return np.concatenate([self.manoeuvre.step(commands[:, AILERONS]), self.turbulence.step(ny)], axis=1)

    @classmethod
    def over(cls, settings, sample_time: float, commands: np.ndarray, ny: np.ndarray) -> np.ndarray:
        """The activity over whole traces: commands (n, T, 5), ny (n, T) -> (n, T, 2)."""
        n, T = ny.shape
        act = cls(settings, sample_time)
        act.reset(n)
        out = np.empty((n, T, len(ACTIVITY)))
        for j in range(T):
            out[:, j] = act.step(commands[:, j], ny[:, j:j + 1])
        return out


class LinearCore:
    """A discrete linear filter on per-run rows, started at rest (zero state).

    The design model is a deviation model about wings-level trim, where the lateral measurements and surface
    positions are zero, so the zero state is the filter's steady state at the trim. (Starting at the steady
    state of the first sample instead would carry that sample's sensor noise through the filter's DC gain.)
    """

    def __init__(self, A, B, C, D):
        self.A, self.B, self.C, self.D = (np.asarray(M, dtype=float) for M in (A, B, C, D))
        self._CDAB = np.block([[self.C, self.D], [self.A, self.B]])
        self.x = None

    def reset(self) -> None:
        self.x = None

    def step(self, u: np.ndarray) -> np.ndarray:
        if self.x is None:
            self.x = np.zeros((u.shape[0], self.A.shape[0]))
        # one product per run (einsum): a run's result does not depend on the batch it sits in
        ry = np.einsum("ij,rj->ri", self._CDAB, np.concatenate([self.x, u], axis=1))
        p = self.C.shape[0]
        r, self.x = ry[:, :p], ry[:, p:]
        return r


class GlobalFilter(Design):
    """Base of the global filters: servo models, a linear core (:meth:`core`) and the activity signals.

    Subclasses give :meth:`core` and :meth:`evaluate` (the residuals and alarms from the core's output and
    the activity, ``(n_runs, 2)``: manoeuvre, turbulence).
    """

    sample_time = 0.01
    inputs = FILTER_INPUTS
    alarms = (ALARM,)
    #: states besides the linear filter's: the five modelled rods, the deflection envelope and the turbulence
    #: level's four (band-pass, mean square) (the delay lines' samples not counted)
    PREFILTER_STATES = 10

    def core(self, settings) -> LinearCore:  # pragma: no cover - abstract
        raise NotImplementedError

    def start(self, n_runs: int, settings) -> None:
        """Reset the evaluation (called by :meth:`reset` after the core)."""

    def evaluate(self, f: np.ndarray, activity: np.ndarray):  # pragma: no cover - abstract
        raise NotImplementedError

    def compiled_evaluation(self, n_runs: int):
        """The evaluation as the compiled step computes it (:func:`fes.kernels.fdd.global_filter_step`), after
        :meth:`start`: ``(rule, offset (n_runs,), gains (n_runs, 2), p1, p2 (n_runs, p))``; None (the base's
        answer) keeps the whole step on the numpy objects."""
        return None

    def compiled_result(self, residuals: np.ndarray, alarms: np.ndarray, level: np.ndarray):
        """What :meth:`step` returns from the compiled step's residuals, alarms and threshold (or spread)
        ``level`` (n_runs,)."""
        return residuals, alarms

    def reset(self, n_runs, settings, ctx):
        self._servo = ServoModel(n_runs, self.sample_time, **{k: settings[k] for k in SERVO_SETTINGS})
        self._activity = Activity(settings, self.sample_time)
        self._activity.reset(n_runs)
        self._core = self.core(settings)
        self._core.reset()
        self.start(n_runs, settings)
        self._compiled = _CompiledStep.of(self, n_runs) if kernels.enabled() else None

    def step(self, t, u):
        if self._compiled is not None:
            return self._compiled.step(self, u)
        y, command = u[:, :_N_MEAS], u[:, _N_MEAS:]
        positions = self._servo.step(command)
        a = self._activity.step(command, y[:, _NY:_NY + 1])
        f = self._core.step(np.concatenate([y, positions], axis=1))
        return self.evaluate(f, a)


def _owner(cls, name: str):
    """The class of ``cls``'s MRO that defines ``name``."""
    return next(c for c in cls.__mro__ if name in c.__dict__)


class _CompiledStep:
    """A global filter's state and coefficients for :func:`fes.kernels.fdd.global_filter_step`, one call a sample.

    The coefficients are the numpy objects' (built by :meth:`GlobalFilter.reset` as always), so both paths
    start from the same numbers; the states start at zero and the kernel's first call starts them from its
    inputs, as the objects do.
    """

    @classmethod
    def of(cls, gf: GlobalFilter, n_runs: int):
        """The compiled step of ``gf`` just reset, or None where it steps on the numpy objects: a subclass that
        gives no compiled evaluation, or replaces a part the kernel computes (step, evaluate, the core)."""
        kind = type(gf)
        if (not n_runs or _owner(kind, "step") is not GlobalFilter or type(gf._core) is not LinearCore
                or _owner(kind, "evaluate") is not _owner(kind, "compiled_evaluation")):
            return None
        spec = gf.compiled_evaluation(n_runs)
        return None if spec is None else cls(gf, n_runs, spec)

    def __init__(self, gf: GlobalFilter, n: int, spec):
        from ...kernels import fdd

        self._kernel = fdd.global_filter_step
        servo, man, turb, core = gf._servo, gf._activity.manoeuvre, gf._activity.turbulence, gf._core
        rule, offset, gains_, p1, p2 = spec
        k, line = servo.k, servo.line
        p = core.C.shape[0]

        def runs(a, dtype=float):
            """(n, ...) per-run numbers as the kernel takes them: (rows, n), or (rows, 1) where the runs agree."""
            t = np.ascontiguousarray(np.asarray(a, dtype=dtype).reshape(n, -1).T)
            return np.ascontiguousarray(t[:, :1]) if np.all(t == t[:, :1]) else t

        def columns(*arrays):  # per-run numbers (n, ...) side by side
            return np.column_stack([np.asarray(a, dtype=float).reshape(n, -1) for a in arrays])

        self.n_runs, self.width, self.rule = n, _N_MEAS + k, int(rule)
        self.n_res = 2 * p if self.rule == fdd.CUSUM else p
        self.servo = (runs(servo.alpha), runs(servo.max_step), runs(servo.pmin), runs(servo.pmax),
                      runs(line.whole.reshape(n, k), np.int64), runs(line.frac.reshape(n, k)), bool(line._interp))
        self.buf, self.rod = np.zeros((line.length, k, n)), np.zeros((k, n))
        self.act_coef = runs(columns(man._keep, turb._hp, turb._lp, turb._rise, turb._fall, turb._floor))
        self.trim = np.zeros((AILERONS.stop - AILERONS.start, n))
        self.act_state = np.zeros((5, n))  # envelope, last signal, high-pass, band-pass, mean square
        self.clock = np.zeros(2, dtype=np.int64)  # samples so far, the delay ring's newest row
        self.CDAB = np.ascontiguousarray(core._CDAB, dtype=float)
        self.x = np.zeros((core.A.shape[0], n))
        self.eval_coef = runs(columns(offset, gains_, p1, p2))
        self.c1 = np.full((p, n), -1.0 if self.rule == fdd.THRESHOLD_CONFIRM else 0.0)
        self.c2 = np.zeros((p, n))

    def step(self, gf: GlobalFilter, u):
        u = np.ascontiguousarray(u, dtype=float)
        if u.shape != (self.n_runs, self.width):  # the kernel does not check its indices
            raise ValueError(f"{gf.name}: inputs of shape {u.shape}, expected ({self.n_runs}, {self.width})")
        n = self.n_runs
        res = np.empty((n, self.n_res))
        alarm = np.empty((n, self.c1.shape[0]), dtype=bool)
        level = np.empty(n)
        self._kernel(u, _N_MEAS, _NY, AILERONS.start, AILERONS.stop, *self.servo, self.buf, self.rod,
                     self.act_coef, self.trim, self.act_state, self.clock, self.CDAB, self.x,
                     self.rule, self.eval_coef, self.c1, self.c2, res, alarm, level)
        return gf.compiled_result(res, alarm, level)


def gains(settings, n_runs: int) -> np.ndarray:
    """The threshold gains per run, ``(n_runs, 2)`` (manoeuvre, turbulence), from the settings."""
    return np.stack([np.asarray(settings[f"{k}_gain"], dtype=float).reshape(-1) * np.ones(n_runs)
                     for k in ACTIVITY], axis=1)
