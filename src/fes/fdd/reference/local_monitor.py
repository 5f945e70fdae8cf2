"""The industrial local monitor: per actuator, the servo model's response to the command against the rod sensor.

Current practice for jamming and runaway (REFERENCE section 1): compare the commanded surface motion with the
measured rod position and alarm when the difference stays over a threshold for a confirmation time. Per servo
of :data:`ACTUATORS` the monitor runs the nominal servo loop on the command the flight control computer sent
(:class:`.servo.ServoModel`: delay, first-order response, rate limit, stops) and watches

    r = rod sensor - modelled position,

alarming ``fault.<actuator>`` when ``|r|`` exceeds ``threshold + threshold_gain x a`` for ``confirmation_time``,
``a`` the peak envelope of the command's rate (:class:`.envelope.CommandActivity`): a run's own delay and rate
limit differ from the nominal ones, which shows in ``r`` while the command moves fast.

What it can see: a solid jam (the rod stops while the model follows the command), a runaway (the rod runs
away from the model), an oscillatory failure in the loop. What it cannot: a disconnection (the rod follows
the command; the surface does not) and, once the loop has settled, a liquid jam (the rod sensor reads the
command while the surface sits a bias away); an abrupt bias still shows for a moment at its onset, while the
loop moves the rod off the command.
"""

from __future__ import annotations

import numpy as np

from ... import kernels
from ..api import Design, Setting
from ..evaluation import ThresholdConfirm
from ..registry import register_design
from .envelope import CommandActivity
from .servo import NOMINAL, ServoModel

#: the monitored servos and the commands they take
ACTUATORS = ("act_ail_li", "act_ail_lo", "act_ail_ri", "act_ail_ro", "act_elev", "act_rud")
COMMANDS = ("fcl.ail_li_cmd", "fcl.ail_lo_cmd", "fcl.ail_ri_cmd", "fcl.ail_ro_cmd", "fcl.elevator_cmd",
            "fcl.rudder_cmd")
_K = len(ACTUATORS)


def _nominal(field: str) -> list[float]:
    return [getattr(NOMINAL[a], field) for a in ACTUATORS]


def _deg(values) -> list[float]:
    return [float(np.round(np.degrees(v), 9)) for v in values]


@register_design
class LocalMonitor(Design):
    """Per-actuator servo monitors (see the module docstring); one residual and one alarm per servo."""

    name = "local_monitor"
    version = "1.0"
    authors = ("FES reference designs",)
    description = "industrial local monitor: nominal servo model against the rod sensor, per actuator"
    sample_time = 0.01
    inputs = COMMANDS + tuple(f"{a}.rod_sensed" for a in ACTUATORS)
    residuals = tuple(f"{a}_tracking" for a in ACTUATORS)
    residual_units = ("deg",) * len(ACTUATORS)  # (computed in rad)
    evaluation = "adaptive"  # the threshold setting is the still-air base; activity raises it
    alarms = tuple(f"fault.{a}" for a in ACTUATORS)
    n_states = 2 * _K  # the modelled rod and the activity envelope per servo (plus each delay line's samples)
    settings = {
        "threshold": Setting([0.5] * _K, "deg", "alarm threshold on |rod sensor - model| with the command still",
                             minimum=0),
        "threshold_gain": Setting([0.05] * _K, "s", "threshold increase per unit of command-rate envelope",
                                  minimum=0),
        "activity_decay": Setting(0.5, "s", "decay time constant of the command-rate envelope", positive=True),
        "confirmation_time": Setting(0.05, "s", "time the residual must stay over the threshold", minimum=0),
        "time_constant": Setting(_nominal("time_constant"), "s", "nominal servo time constants", positive=True),
        "rate_limit": Setting(_deg(_nominal("rate_limit")), "deg/s", "nominal servo rate limits", positive=True),
        "position_min": Setting(_deg(_nominal("position_min")), "deg", "nominal lower stops"),
        "position_max": Setting(_deg(_nominal("position_max")), "deg", "nominal upper stops"),
        "delay": Setting(_nominal("delay"), "s", "nominal command delays", minimum=0),
    }

    def reset(self, n_runs, settings, ctx):
        ts = self.sample_time
        self._servo = ServoModel(n_runs, ts, **{k: settings[k] for k in
                                                ("time_constant", "rate_limit", "position_min", "position_max",
                                                 "delay")})
        self._activity = CommandActivity(settings["activity_decay"], ts)
        self._activity.reset(n_runs, _K)
        self._base, self._gain = settings["threshold"], settings["threshold_gain"]
        self._rule = ThresholdConfirm(self._base, settings["confirmation_time"], ts)
        self._rule.reset(n_runs, _K)
        self.threshold = None
        standard = (type(self._servo) is ServoModel and type(self._activity) is CommandActivity
                    and type(self._rule) is ThresholdConfirm)  # what the kernel computes
        self._compiled = _CompiledMonitor(self, n_runs) if kernels.enabled() and n_runs and standard else None

    def step(self, t, u):
        if self._compiled is not None:
            r, alarms, self.threshold = self._compiled.step(u)
            return r, alarms
        command, rod = u[:, :_K], u[:, _K:]
        r = rod - self._servo.step(command)
        self.threshold = self._base + self._gain * self._activity.step(command)
        return r, self._rule.step(r, self.threshold)


class _CompiledMonitor:
    """The monitor's states and coefficients for :func:`fes.kernels.fdd.local_monitor_step`, one call a sample.

    The coefficients are those of the numpy objects :meth:`LocalMonitor.reset` built, so both paths compute
    with the same numbers; the states start where the objects' do (the first sample starts the servo models).
    """

    def __init__(self, monitor: LocalMonitor, n: int):
        from ...kernels import fdd

        self._kernel = fdd.local_monitor_step
        servo, activity, rule, line = monitor._servo, monitor._activity, monitor._rule, monitor._servo.line

        def per(a, dtype=float):  # (n, k) C-contiguous
            return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=dtype).reshape(n, -1), (n, _K)))

        self.n_runs = n
        self.sample_time = float(activity.sample_time)
        self.servo = (per(servo.alpha), per(servo.max_step), per(servo.pmin), per(servo.pmax),
                      per(line.whole, np.int64), per(line.frac), bool(line._interp))
        self.buf, self.rod = np.zeros((line.length, n, _K)), np.zeros((n, _K))
        self.keep, self.last, self.envelope = per(activity._keep), np.zeros((n, _K)), np.zeros((n, _K))
        self.base, self.gain = per(monitor._base), per(monitor._gain)
        self.need, self.count = per(rule._need), np.full((n, _K), -1.0)
        self.clock = np.zeros(2, dtype=np.int64)  # samples so far, the delay ring's newest row

    def step(self, u):
        u = np.ascontiguousarray(u, dtype=float)
        if u.shape != (self.n_runs, 2 * _K):  # the kernel does not check its indices
            raise ValueError(f"local_monitor: inputs of shape {u.shape}, expected ({self.n_runs}, {2 * _K})")
        n = self.n_runs
        res, threshold = np.empty((n, _K)), np.empty((n, _K))
        alarm = np.empty((n, _K), dtype=bool)
        self._kernel(u, *self.servo, self.buf, self.rod, self.keep, self.last, self.envelope, self.base,
                     self.gain, self.need, self.count, self.clock, self.sample_time, res, alarm, threshold)
        return res, alarm, threshold
