"""Transport delay and zero-order hold: held blocks that sample their input at their sample hits.

The transport delay counts whole samples: ``y[k] = u[k - n]`` with ``n = delay / sample_time`` per run,
kept in a ring buffer in the block's discrete state (so it is checkpointed and reset with the rest of the
state). A delay that is not a whole number of samples is rounded to the nearest one (``rounding =
nearest``, the default, so an uncertain delay can be drawn from a continuous distribution) or refused
(``rounding = exact``).
"""

from __future__ import annotations

import numpy as np

from ..graph.block import BlockContext, Params, register_block
from ._base import GenericBlock, ParameterError, sample_time, scalar, text


@register_block
class TransportDelay(GenericBlock):
    """``y(t_k) = u(t_k - n_i Ts)``: a delay of ``n_i`` samples in run ``i``; ``initial`` until it fills.

    With ``n_i = 0`` the input passes through (direct feedthrough); otherwise the output reads only the
    buffer, which breaks algebraic loops. The buffer starts full of ``initial`` (or of the operating point
    of ``u`` when the scenario gives one).
    """

    type_name = "delay.transport"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = ts = sample_time(self)
        delay = scalar(self, "delay", nonnegative=True)
        rounding = text(self, "rounding", ("nearest", "exact"))
        steps = delay / ts
        n = np.rint(steps)
        if rounding == "exact":
            off = np.abs(steps - n) > 1e-9 * np.maximum(1.0, steps)
            if np.any(off):
                bad = float(delay[np.flatnonzero(off)[0]])
                raise ParameterError(
                    self, "delay", f"{bad:g} s is not a whole number of samples of {ts:g} s (set rounding to "
                    f"'nearest' to round it)"
                )
        self.steps = n.astype(np.int64)
        self.length = int(self.steps.max()) if self.n_runs else 0
        self.initial = scalar(self, "initial")
        self._passthrough = self.steps == 0
        self._uniform = bool(np.all(self.steps == self.length))
        self._rows = np.arange(self.n_runs)
        self.add_input("u")
        self.add_output("y", feedthrough=("u",) if np.any(self._passthrough) else ())

    @property
    def delay(self) -> np.ndarray:
        """The delay applied in each run (s), after rounding to whole samples."""
        return self.steps * self.sample_time

    def initial_discrete(self):
        u0 = self.ctx.op("u")
        fill = self.initial if u0 is None else np.broadcast_to(np.asarray(u0, dtype=float), (self.n_runs,))
        return {
            "buffer": np.repeat(np.asarray(fill, dtype=float)[:, None], self.length, axis=1),
            "count": np.zeros(self.n_runs, dtype=np.int64),
        }

    def output(self, t, x, z, u):
        if self.length == 0:
            return {"y": np.array(u["u"], dtype=float)}
        k = int(z["count"][0]) if self.n_runs else 0
        buf = z["buffer"]
        if self._uniform:
            # every run is delayed by the whole buffer: the oldest sample sits where the next one goes
            return {"y": buf[:, k % self.length].copy()}
        y = buf[self._rows, (k - self.steps) % self.length]
        return {"y": np.where(self._passthrough, u["u"], y)}

    def update(self, t, x, z, u):
        count = z["count"]
        if self.length == 0:
            return {"buffer": z["buffer"], "count": count + 1}
        k = int(count[0]) if self.n_runs else 0
        buf = z["buffer"].copy()
        buf[:, k % self.length] = u["u"]
        return {"buffer": buf, "count": count + 1}


@register_block
class ZeroOrderHold(GenericBlock):
    """Samples ``u`` every ``sample_time`` (0: every base step) and holds it until the next sample."""

    type_name = "delay.zoh"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = sample_time(self)
        self.add_input("u")
        self.add_output("y", feedthrough=("u",))

    def output(self, t, x, z, u):
        return {"y": np.array(u["u"], dtype=float)}
