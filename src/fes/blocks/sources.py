"""Signal sources: constant, step, ramp, doublet, multistep, sine and chirp (pilot and test inputs).

Every parameter is per run (shape ``(n_runs,)``, or ``(n_runs, n)`` for the multistep's times and levels), so
one batch can sweep step times, amplitudes or frequencies.

Timing. Discontinuous sources (step, doublet, multistep) are held blocks: they switch at major steps only and
their value is held through the RK4 stages, so a step at ``t_s`` acts from the first base step ``t_k >= t_s``
(a switching time between two base steps takes effect at the next one). Continuous sources (ramp, sine,
chirp) are evaluated at every RK4 stage (``time_varying``), so the integrator sees the true input.
"""

from __future__ import annotations

import numpy as np

from ..graph.block import BlockContext, Params, register_block
from ._base import GenericBlock, ParameterError, compact, real, reached, scalar, switch_threshold, text


def _per_run(y: np.ndarray, n: int) -> np.ndarray:
    """``y`` computed from parameters shared by every run (leading size 1) as the batch's (n,) array."""
    return y if y.shape[0] == n else np.full(n, y[0])


def _shared_phases(h: float, switches, params) -> tuple[float, ...] | None:
    """The thresholds of :func:`reached` (base step ``h``) for the increasing switching times ``switches`` where
    every one of ``params`` is shared by all runs (compact, leading size 1), else None. A source so shared
    outputs one of a few arrays, computed once (a signal array is never written into)."""
    if any(v.shape[0] != 1 for v in params):
        return None
    return tuple(float(switch_threshold(t[0], h)) for t in switches)


def _phase(t: float, thresholds: tuple[float, ...]) -> int:
    """How many of the increasing thresholds ``t`` has reached (:func:`reached`, as a count)."""
    return sum(t >= th for th in thresholds)


@register_block
class Constant(GenericBlock):
    """A constant signal ``y = value`` (one value per run)."""

    type_name = "source.constant"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self._y = scalar(self, "value").copy()
        self.add_output("y")

    def output(self, t, x, z, u):
        return {"y": self._y}


@register_block
class Step(GenericBlock):
    """A step from ``initial`` to ``final`` at ``step_time`` (s)."""

    type_name = "source.step"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.step_time = compact(scalar(self, "step_time"))
        self.initial = compact(scalar(self, "initial"))
        self.final = compact(scalar(self, "final"))
        self.add_output("y")
        self._phases = _shared_phases(ctx.base_step, (self.step_time,), (self.step_time, self.initial, self.final))
        if self._phases is not None:  # one step for every run: its two levels computed once
            self._levels = [self._y(np.array([p == 1])) for p in range(2)]

    def _y(self, after):
        return _per_run(np.where(after, self.final, self.initial), self.n_runs)

    def output(self, t, x, z, u):
        if self._phases is not None:
            return {"y": self._levels[_phase(t, self._phases)]}
        return {"y": self._y(reached(t, self.step_time, self.ctx.base_step))}


@register_block
class Ramp(GenericBlock):
    """``y = initial + slope * max(t - start_time, 0)``; ``slope`` in signal units per second."""

    type_name = "source.ramp"
    time_varying = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.slope = scalar(self, "slope")
        self.start_time = scalar(self, "start_time")
        self.initial = scalar(self, "initial")
        self.add_output("y")

    def output(self, t, x, z, u):
        return {"y": self.initial + self.slope * np.maximum(t - self.start_time, 0.0)}


@register_block
class Doublet(GenericBlock):
    """``bias + amplitude`` during ``[start_time, start_time + width)``, ``bias - amplitude`` during the next
    ``width`` seconds, ``bias`` otherwise."""

    type_name = "source.doublet"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.amplitude = compact(scalar(self, "amplitude"))
        self.start_time = compact(scalar(self, "start_time"))
        self.width = compact(scalar(self, "width", positive=True))
        self.bias = compact(scalar(self, "bias"))
        self.add_output("y")
        t0, w = self.start_time, self.width
        self._phases = _shared_phases(ctx.base_step, (t0, t0 + w, t0 + 2.0 * w),
                                      (self.amplitude, t0, w, self.bias))
        if self._phases is not None:  # one doublet for every run: its four levels computed once
            self._levels = [self._y(np.array([p == 1]), np.array([p == 2])) for p in range(4)]

    def _y(self, up, down):
        return _per_run(self.bias + self.amplitude * (up.astype(float) - down.astype(float)), self.n_runs)

    def output(self, t, x, z, u):
        if self._phases is not None:
            return {"y": self._levels[_phase(t, self._phases)]}
        h = self.ctx.base_step
        t0 = self.start_time
        up = reached(t, t0, h) & ~reached(t, t0 + self.width, h)
        down = reached(t, t0 + self.width, h) & ~reached(t, t0 + 2.0 * self.width, h)
        return {"y": self._y(up, down)}


@register_block
class Multistep(GenericBlock):
    """A staircase: ``initial`` before ``times[0]``, then ``levels[i]`` from ``times[i]`` on.

    ``times`` must increase strictly in each run. A 3-2-1-1 input is a multistep with four times and
    levels ``+a, -a, +a, -a`` (and a last return to zero).
    """

    type_name = "source.multistep"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.times = real(self, "times", ndim=1)
        levels = real(self, "levels", ndim=1)
        if levels.shape != self.times.shape:
            raise ParameterError(
                self, "levels", f"has {levels.shape[1]} values per run but times has {self.times.shape[1]}"
            )
        if self.times.shape[1] == 0:
            raise ParameterError(self, "times", "needs at least one switching time")
        if self.times.shape[1] > 1 and not np.all(np.diff(self.times, axis=1) > 0):
            raise ParameterError(self, "times", "must increase strictly")
        initial = scalar(self, "initial")
        # column 0 is the value before the first switch, column i the value after switch i
        self._table = np.concatenate([initial[:, None], levels], axis=1)
        self.add_output("y")

    def output(self, t, x, z, u):
        n_passed = reached(t, self.times, self.ctx.base_step).sum(axis=1)
        return {"y": np.take_along_axis(self._table, n_passed[:, None], axis=1)[:, 0]}


@register_block
class Sine(GenericBlock):
    """``y = bias + amplitude * sin(2 pi frequency t + phase)``; frequency in Hz, phase in rad."""

    type_name = "source.sine"
    time_varying = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.amplitude = scalar(self, "amplitude")
        self.omega = 2.0 * np.pi * scalar(self, "frequency", nonnegative=True)
        self.phase = scalar(self, "phase")
        self.bias = scalar(self, "bias")
        self.add_output("y")

    def output(self, t, x, z, u):
        return {"y": self.bias + self.amplitude * np.sin(self.omega * t + self.phase)}


@register_block
class Chirp(GenericBlock):
    """A frequency sweep from ``f0`` to ``f1`` (Hz) over ``duration`` s from ``start_time``.

    ``y = bias + amplitude * sin(phi(tau))`` for ``0 <= tau = t - start_time <= duration``, ``bias`` outside.
    ``linear``: ``phi = 2 pi (f0 tau + (f1 - f0) tau^2 / (2 duration))``; ``logarithmic`` (f0, f1 > 0):
    ``phi = 2 pi f0 duration (k^(tau / duration) - 1) / ln k`` with ``k = f1 / f0``. The instantaneous
    frequency is ``f0`` at the start and ``f1`` at the end. The output starts continuously (``sin 0 = 0``)
    but in general jumps back to ``bias`` at the end.
    """

    type_name = "source.chirp"
    time_varying = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.amplitude = scalar(self, "amplitude")
        self.f0 = scalar(self, "f0", nonnegative=True)
        self.f1 = scalar(self, "f1", nonnegative=True)
        self.start_time = scalar(self, "start_time")
        self.duration = scalar(self, "duration", positive=True)
        self.bias = scalar(self, "bias")
        self.method = text(self, "method", ("linear", "logarithmic"))
        if self.method == "logarithmic":
            if not (np.all(self.f0 > 0) and np.all(self.f1 > 0)):
                raise ParameterError(self, "f0", "a logarithmic sweep needs f0 > 0 and f1 > 0")
            ratio = self.f1 / self.f0
            log_k = np.log(ratio)
            same = ratio == 1.0
            # k = 1 is a constant frequency: the limit of the formula is 2 pi f0 tau
            self._log_k = np.where(same, 1.0, log_k)
            self._same = same
        self.add_output("y")

    def output(self, t, x, z, u):
        tau = t - self.start_time
        active = (tau >= 0.0) & (tau <= self.duration)
        tau = np.clip(tau, 0.0, self.duration)
        if self.method == "linear":
            phi = 2.0 * np.pi * (self.f0 * tau + (self.f1 - self.f0) * tau * tau / (2.0 * self.duration))
        else:
            growth = np.expm1(self._log_k * tau / self.duration) / self._log_k
            phi = 2.0 * np.pi * self.f0 * np.where(self._same, tau, self.duration * growth)
        return {"y": self.bias + np.where(active, self.amplitude * np.sin(phi), 0.0)}
