"""Designs for the FDD API tests: a good one, a per-run one, and one deliberately broken design per fault.

They read the fixture bus of ``db/fdd_fixture.xml``: ``cmd.y`` (a command), ``act.y`` (a lagged response to
it) and ``hidden.y`` (on the bus, marked unreadable).
"""

import os
import time

import numpy as np

from fes.fdd import Design, ScalarDesign, Setting, ThresholdConfirm


class TrackingMonitor(Design):
    """|lagged model of the command - response| over a threshold for a confirmation time."""

    name = "tracking_monitor"
    version = "1.2"
    authors = ("FES tests",)
    sample_time = 0.02
    inputs = ("cmd.y", "act.y")
    residuals = ("tracking_error",)
    alarms = ("jam.act",)
    n_states = 1
    settings = {
        "threshold": Setting(0.05, "1", "residual threshold", minimum=0),
        "confirmation_time": Setting(0.1, "s", minimum=0),
        "time_constant": Setting(0.15, "s", "lag of the command model", positive=True),
    }

    def reset(self, n_runs, settings, ctx):
        self.a = -np.expm1(-self.sample_time / settings["time_constant"])
        self.model = None
        self.rule = ThresholdConfirm(settings["threshold"], settings["confirmation_time"], self.sample_time)
        self.rule.reset(n_runs, 1)

    def step(self, t, u):
        cmd, pos = u[:, 0], u[:, 1]
        self.model = pos.copy() if self.model is None else self.model + self.a * (cmd - self.model)
        r = (pos - self.model)[:, None]
        return r, self.rule.step(r)


class ScalarTrackingMonitor(ScalarDesign):
    """The same monitor written for one run at a time."""

    name = "scalar_tracking_monitor"
    version = "1.2"
    sample_time = 0.02
    inputs = ("cmd.y", "act.y")
    residuals = ("tracking_error",)
    alarms = ("jam.act",)
    settings = TrackingMonitor.settings

    def reset_run(self, settings, rng):
        self.a = -np.expm1(-self.sample_time / settings["time_constant"])
        self.thr, self.need = settings["threshold"], np.ceil(settings["confirmation_time"] / self.sample_time - 1e-9)
        self.model = None
        self.count = -1

    def step_run(self, t, u):
        cmd, pos = u
        self.model = pos if self.model is None else self.model + self.a * (cmd - self.model)
        r = pos - self.model
        self.count = self.count + 1 if abs(r) > self.thr else -1
        return np.array([r]), np.array([self.count >= self.need])


class WithEstimates(TrackingMonitor):
    name = "with_estimates"
    estimates = ("offset",)

    def step(self, t, u):
        r, a = super().step(t, u)
        return r, a, 2.0 * r


class NoisyMonitor(TrackingMonitor):
    """Adds per-run seeded noise from its own stream: deterministic and batch invariant."""

    name = "noisy_monitor"

    def reset(self, n_runs, settings, ctx):
        super().reset(n_runs, settings, ctx)
        self.streams = ctx.streams("noise")

    def step(self, t, u):
        r, a = super().step(t, u)
        return r + 1e-3 * self.streams.standard_normal((1,)), a


class Feedback(TrackingMonitor):
    """A closed-loop design: outputs lag one sample (no direct feedthrough)."""

    name = "feedback"
    closed_loop = True
    direct_feedthrough = False


class AdaptiveMonitor(TrackingMonitor):
    """The threshold rises with the command's activity, per run and sample: the block outputs it."""

    name = "adaptive_monitor"
    evaluation = "adaptive"

    def reset(self, n_runs, settings, ctx):
        super().reset(n_runs, settings, ctx)
        self.base, self.activity = settings["threshold"][:, None], np.zeros((n_runs, 1))

    def step(self, t, u):
        r, _ = super().step(t, u)
        self.activity += 0.1 * (np.abs(u[:, :1]) - self.activity)
        self.threshold = self.base + 0.5 * self.activity
        return r, np.abs(r) > self.threshold


class OwnRule(AdaptiveMonitor):
    """A rule of its own that says the threshold it applied."""

    name = "own_rule"
    evaluation = ""
    sets_threshold = True


# -- deliberately broken --------------------------------------------------------------------------------------


class RaisesLater(TrackingMonitor):
    name = "raises_later"

    def step(self, t, u):
        if t >= 1.0:
            raise ZeroDivisionError("gain table ran out")
        return super().step(t, u)


class Exits(TrackingMonitor):
    """Calls sys.exit in its step: a design's failure, not the end of FES's process (with exit code 0)."""

    name = "exits"

    def step(self, t, u):
        import sys

        if t > 0.1:
            sys.exit(0)
        return super().step(t, u)


class WrongShape(TrackingMonitor):
    name = "wrong_shape"

    def step(self, t, u):
        r, a = super().step(t, u)
        return np.hstack([r, r]), a


class WrongDtype(TrackingMonitor):
    name = "wrong_dtype"

    def step(self, t, u):
        r, a = super().step(t, u)
        return r.astype(complex), a


class NaNInOneRun(TrackingMonitor):
    name = "nan_in_one_run"

    def step(self, t, u):
        r, a = super().step(t, u)
        if t >= 0.5:
            r[-1] = np.nan
        return r, a


class AlarmNotBinary(TrackingMonitor):
    name = "alarm_not_binary"

    def step(self, t, u):
        r, a = super().step(t, u)
        return r, np.full(a.shape, 0.5)


class MixesRuns(TrackingMonitor):
    """Normalises residuals over the batch: a run's result depends on the other runs."""

    name = "mixes_runs"

    def step(self, t, u):
        r, a = super().step(t, u)
        return r - r.mean(axis=0), a


class Unseeded(TrackingMonitor):
    """Draws noise from an unseeded generator: not deterministic."""

    name = "unseeded"

    def reset(self, n_runs, settings, ctx):
        super().reset(n_runs, settings, ctx)
        self.rng = np.random.default_rng()

    def step(self, t, u):
        r, a = super().step(t, u)
        return r + self.rng.standard_normal(r.shape), a


class StateOutsideReset(TrackingMonitor):
    """Keeps an accumulator that reset() does not clear."""

    name = "state_outside_reset"

    def __init__(self):
        self.total = 0.0

    def step(self, t, u):
        r, a = super().step(t, u)
        self.total += 1.0
        return r + self.total, a


class Slow(TrackingMonitor):
    name = "slow"
    sample_time = 0.001

    def step(self, t, u):
        time.sleep(0.01)  # 10 ms for a 1 ms sample, even shared by a batch of 4 runs
        return super().step(t, u)


class NoInputs(TrackingMonitor):
    name = "no_inputs"
    inputs = ()
    sample_time = 0.0


class ReadsHidden(TrackingMonitor):
    name = "reads_hidden"
    inputs = ("cmd.y", "hidden.y")


class ReadsMissing(TrackingMonitor):
    name = "reads_missing"
    inputs = ("cmd.y", "nowhere.y")


class Crashes(TrackingMonitor):
    """Kills its own process at t = 0.5 s (only ever run isolated)."""

    name = "crashes"

    def step(self, t, u):
        if t >= 0.5:
            os._exit(3)
        return super().step(t, u)


class Hangs(TrackingMonitor):
    name = "hangs"

    def step(self, t, u):
        if t >= 0.2:
            time.sleep(60)
        return super().step(t, u)
