"""Residual evaluation: from residuals to alarm decisions, vectorised over runs and channels.

Residual generation (a filter) and evaluation (a decision rule) are separate steps. Each evaluator here is
a small stateful object for one design: ``reset(n_runs, n_channels)`` then ``step(...)`` once per sample with
arrays ``(n_runs, n_channels)``. Parameters are scalars, per run (``(n_runs,)``, e.g. a design setting drawn
per run for a sensitivity study), per channel (``(1, n_channels)``: a flat list of one per channel is refused,
as it would read as one per run) or both (``(n_runs, n_channels)``). All time arguments are in seconds and the
sample time is the design's.

- :class:`ThresholdConfirm`: ``|r| > threshold`` held for a confirmation time (the industrial monitor rule).
- :class:`AdaptiveThreshold`: the threshold grows with a low-pass-filtered activity signal (commands, rates),
  so a manoeuvre does not raise a false alarm where the model errors grow with excitation.
- :class:`Cusum`: Page's cumulative sum, two-sided, for small persistent changes hidden in noise.
- :class:`Latch`: an alarm that stays on once raised (until ``reset``).
"""

from __future__ import annotations

import numpy as np


def _param(v, n_runs: int, n_channels: int) -> np.ndarray:
    """A parameter as (n_runs, n_channels).

    A scalar applies everywhere; a 1-D array is per run (the run index comes first, as everywhere in FES);
    per-channel values are given as (1, n_channels), both as (n_runs, n_channels).
    """
    a = np.asarray(v, dtype=float)
    if a.ndim == 1:
        if a.size not in (1, n_runs):
            hint = " (per-channel values are given as (1, n_channels))" if a.size == n_channels else ""
            raise ValueError(f"a 1-D parameter is one value per run: {n_runs} expected, got {a.size}{hint}")
        a = a[:, None]
    try:
        return np.ascontiguousarray(np.broadcast_to(a, (n_runs, n_channels)))
    except ValueError:
        raise ValueError(f"a parameter of shape {a.shape} does not apply to {n_runs} run(s) x {n_channels} "
                         "channel(s): give a scalar, (n_runs,), (1, n_channels) or (n_runs, n_channels)") from None


def _confirm_samples(confirmation_time, sample_time: float) -> np.ndarray:
    """Samples an exceedance must last, beyond the first, to span ``confirmation_time``."""
    c = np.asarray(confirmation_time, dtype=float) / float(sample_time)
    return np.ceil(c - 1e-9)


class ThresholdConfirm:
    """Alarm when ``|r|`` exceeds ``threshold`` for at least ``confirmation_time``.

    The alarm rises at the first sample ``k`` such that samples ``k0 .. k`` all exceed the threshold and
    ``(k - k0) * sample_time >= confirmation_time``; it falls at the first sample within the threshold (combine
    with :class:`Latch` to hold it). ``confirmation_time = 0`` alarms on the first sample over the threshold.
    """

    def __init__(self, threshold, confirmation_time, sample_time: float):
        self.threshold = threshold
        self.confirmation_time = confirmation_time
        self.sample_time = float(sample_time)

    def reset(self, n_runs: int, n_channels: int = 1) -> None:
        self._thr = _param(self.threshold, n_runs, n_channels)
        self._need = _param(_confirm_samples(self.confirmation_time, self.sample_time), n_runs, n_channels)
        self._count = np.full((n_runs, n_channels), -1.0)  # samples since the exceedance began, -1 when none

    def step(self, r: np.ndarray, threshold=None) -> np.ndarray:
        """Decide on residuals ``r`` (n_runs, n_channels); ``threshold`` replaces the fixed one this sample."""
        thr = self._thr if threshold is None else threshold
        over = np.abs(r) > thr
        self._count = np.where(over, self._count + 1.0, -1.0)
        return over & (self._count >= self._need)


class AdaptiveThreshold:
    """Threshold ``base + gain * a`` with ``a`` the first-order low-pass of ``|activity|`` (time constant ``tau``).

    The low-pass is discretised exactly for a held input: ``a_k = a_{k-1} + (1 - exp(-Ts / tau)) (|x_k| - a_{k-1})``,
    starting from ``|x_0|``. ``step`` returns the alarm decision (with the confirmation time) and keeps the
    threshold used in :attr:`value`.
    """

    def __init__(self, base, gain, time_constant, sample_time: float, confirmation_time=0.0):
        self.base = base
        self.gain = gain
        self.time_constant = time_constant
        self.sample_time = float(sample_time)
        self._confirm = ThresholdConfirm(base, confirmation_time, sample_time)

    def reset(self, n_runs: int, n_channels: int = 1) -> None:
        self._base = _param(self.base, n_runs, n_channels)
        self._gain = _param(self.gain, n_runs, n_channels)
        tau = _param(self.time_constant, n_runs, n_channels)
        self._alpha = -np.expm1(-self.sample_time / tau)
        self._level = None
        self._confirm.reset(n_runs, n_channels)
        self.value = self._base.copy()

    def step(self, r: np.ndarray, activity: np.ndarray) -> np.ndarray:
        """Decide on ``r`` (n_runs, n_channels) given ``activity`` of the same shape (or (n_runs, 1))."""
        x = np.abs(np.broadcast_to(activity, np.shape(r)))
        self._level = x.astype(float, copy=True) if self._level is None else self._level + self._alpha * (
            x - self._level)
        self.value = self._base + self._gain * self._level
        return self._confirm.step(r, self.value)


class Cusum:
    """Two-sided CUSUM: ``g+ = max(0, g+ + r - drift)``, ``g- = max(0, g- - r - drift)``, alarm while ``g > h``.

    ``drift`` is about half the change to detect (in the residual's unit), ``threshold`` ``h`` sets the false
    alarm rate against detection delay. The sums are not reset at an alarm (use ``reset_on_alarm`` to restart
    them, which makes the alarm a series of pulses for a persistent change). ``one_sided = True`` keeps ``g+``
    only.
    """

    def __init__(self, drift, threshold, one_sided: bool = False, reset_on_alarm: bool = False):
        self.drift = drift
        self.threshold = threshold
        self.one_sided = bool(one_sided)
        self.reset_on_alarm = bool(reset_on_alarm)

    def reset(self, n_runs: int, n_channels: int = 1) -> None:
        self._drift = _param(self.drift, n_runs, n_channels)
        self._h = _param(self.threshold, n_runs, n_channels)
        self.g_plus = np.zeros((n_runs, n_channels))
        self.g_minus = np.zeros((n_runs, n_channels))

    def step(self, r: np.ndarray) -> np.ndarray:
        self.g_plus = np.maximum(0.0, self.g_plus + r - self._drift)
        if self.one_sided:
            alarm = self.g_plus > self._h
        else:
            self.g_minus = np.maximum(0.0, self.g_minus - r - self._drift)
            alarm = (self.g_plus > self._h) | (self.g_minus > self._h)
        if self.reset_on_alarm:
            self.g_plus = np.where(alarm, 0.0, self.g_plus)
            self.g_minus = np.where(alarm, 0.0, self.g_minus)
        return alarm

    @property
    def statistic(self) -> np.ndarray:
        """``max(g+, g-)``, the decision statistic (a natural residual output)."""
        return self.g_plus if self.one_sided else np.maximum(self.g_plus, self.g_minus)


class Latch:
    """Hold an alarm once raised: ``latched = latched or alarm``; ``clear`` (bool mask) releases rows."""

    def reset(self, n_runs: int, n_channels: int = 1) -> None:
        self.state = np.zeros((n_runs, n_channels), dtype=bool)

    def step(self, alarm: np.ndarray, clear: np.ndarray | None = None) -> np.ndarray:
        if clear is not None:
            self.state = self.state & ~np.asarray(clear, dtype=bool)
        self.state = self.state | np.asarray(alarm, dtype=bool)
        return self.state.copy()


EVALUATIONS = ("threshold", "adaptive", "cusum")
"""Evaluation rules a state-space design record may name (``evaluation``)."""
