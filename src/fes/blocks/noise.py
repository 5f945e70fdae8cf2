"""Seeded white noise: Gaussian and uniform, one independent stream per run.

Run ``i`` of a campaign draws from ``SeedSequence(seed, spawn_key=(i, stream_id("<block>.noise")))``
(:class:`fes.graph.block.RunStreams`), so its noise depends on the seed, its run index and the block's name
only: not on the batch it sits in, the order of the blocks, or the number of workers.

A noise block is held: it draws one sample per sample hit and holds it through the RK4 stages and until the
next hit (discrete white noise; ``sigma`` is the standard deviation of each sample, not a spectral density).
Samples are drawn 512 hits at a time per run. In a nominal run (``BlockContext.noise`` false, or a run of
``BlockContext.quiet``) the random part is zero: a Gaussian block outputs its ``mean``, a uniform block the
middle of its interval. The block keeps the index of the next sample in its discrete
state, so its output is a function of (seed, run, name, hit index): evaluating a hit twice, or restarting
from the initial state, gives the same numbers.
"""

from __future__ import annotations

import numpy as np

from ..graph.block import BlockContext, Params, RunStreams, register_block
from ._base import GenericBlock, ParameterError, sample_time, scalar

#: samples drawn per run and per refill
CHUNK = 512


class _Draws:
    """Sample ``k`` (n_runs,) of a per-run white sequence, drawn ``CHUNK`` samples at a time."""

    def __init__(self, ctx: BlockContext, kind: str):
        self.ctx = ctx
        self.kind = kind
        self._rewind()

    def _rewind(self) -> None:
        if len(self.ctx.run_indices):
            self._streams = self.ctx.streams("noise")
        else:  # a context built without run indices: runs 0 .. n-1
            self._streams = RunStreams(self.ctx.seed, np.arange(self.ctx.n_runs), f"{self.ctx.name}.noise")
        self._start = -CHUNK  # first sample index held in the buffer
        self._buf = None

    def _refill(self) -> None:
        draw = self._streams.standard_normal if self.kind == "normal" else self._streams.uniform
        # (n_runs, CHUNK) in each run's draw order, stored (CHUNK, n_runs) so one sample is contiguous
        self._buf = np.ascontiguousarray(draw((CHUNK,)).T)
        self._start += CHUNK

    def sample(self, k: int) -> np.ndarray:
        if k < self._start:
            self._rewind()
        while k >= self._start + CHUNK:
            self._refill()
        return self._buf[k - self._start]


class _Noise(GenericBlock):
    held = True
    kind = "normal"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = sample_time(self)
        self._draws = _Draws(ctx, self.kind) if getattr(ctx, "noise", True) else None
        self.add_output("y")

    def initial_discrete(self):
        return {"k": np.zeros(self.n_runs, dtype=np.int64)}

    def _white(self, z) -> np.ndarray:
        """The standard sample of this hit; the distribution's centre (0 or 0.5) when noise is off, in the
        batch or in its quiet runs (``BlockContext.quiet``)."""
        centre = 0.0 if self.kind == "normal" else 0.5
        if not getattr(self.ctx, "noise", True) or not self.n_runs:
            return np.full(self.n_runs, centre)
        w = self._draws.sample(int(z["k"][0]))
        quiet = getattr(self.ctx, "quiet", None)
        return w if quiet is None else np.where(quiet, centre, w)

    def update(self, t, x, z, u):
        return {"k": z["k"] + 1}


@register_block
class GaussianNoise(_Noise):
    """``y = mean + sigma * w`` with ``w`` standard normal, a new sample at each sample hit."""

    type_name = "noise.gaussian"
    kind = "normal"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.mean = scalar(self, "mean")
        self.sigma = scalar(self, "sigma", nonnegative=True)

    def output(self, t, x, z, u):
        return {"y": self.mean + self.sigma * self._white(z)}


@register_block
class UniformNoise(_Noise):
    """``y`` uniform on ``[low, high)``, a new sample at each sample hit."""

    type_name = "noise.uniform"
    kind = "uniform"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.low = scalar(self, "low")
        high = scalar(self, "high")
        if not np.all(high >= self.low):
            raise ParameterError(self, "high", "must be >= low")
        self.span = high - self.low

    def output(self, t, x, z, u):
        return {"y": self.low + self.span * self._white(z)}
