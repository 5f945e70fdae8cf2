"""Non-smooth elements: saturation, rate limiter, switch and latch.

The saturation is algebraic (a clip is continuous, so evaluating it inside the RK4 stages is harmless). The
rate limiter, switch and latch are held blocks: they act at major steps only (every ``sample_time``, by
default every base step) and hold their output in between, so a discontinuity never falls inside an RK4
stage.
"""

from __future__ import annotations

import numpy as np

from ..graph.block import BlockContext, Params, register_block
from ._base import GenericBlock, ParameterError, compact, sample_time, scalar, text


@register_block
class Saturation(GenericBlock):
    """``y = min(max(u, lower), upper)``, with limits that may be dissymmetric and differ per run."""

    type_name = "nonlinear.saturation"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        lower = scalar(self, "lower")
        upper = scalar(self, "upper")
        if not np.all(lower <= upper):
            raise ParameterError(self, "upper", "must be >= lower")
        self.lower, self.upper = compact(lower), compact(upper)
        self.add_input("u")
        self.add_output("y", feedthrough=("u",))

    def output(self, t, x, z, u):
        return {"y": np.minimum(np.maximum(u["u"], self.lower), self.upper)}


@register_block
class RateLimiter(GenericBlock):
    """The output follows ``u`` but moves by at most ``rate * Ts`` up and ``falling_rate * Ts`` down per hit.

    ``Ts`` is the sample time (default the base step); ``falling_rate = 0`` means the same as ``rate``
    (units of the signal per second). At a hit ``y = u`` exactly when ``u`` is within reach, otherwise
    ``y = y_prev +- rate * Ts``. The output starts at ``initial`` (or at the operating point of ``y``, else
    of ``u``, when the scenario gives one).
    """

    type_name = "nonlinear.rate_limiter"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        rate = scalar(self, "rate", positive=True)
        falling = scalar(self, "falling_rate", nonnegative=True)
        self.sample_time = sample_time(self)
        self.up = compact(rate * self.sample_time)
        self.down = compact(np.where(falling > 0, falling, rate) * self.sample_time)
        self.initial = scalar(self, "initial")
        self._last = None
        from .. import kernels

        self._kernel = kernels.enabled()
        if self._kernel:
            from ..kernels.linear import rate_limit

            self._rate_limit = rate_limit  # (an import in the step costs a microsecond or two)
        self.add_input("u")
        self.add_output("y", feedthrough=("u",))

    def initial_discrete(self):
        y0 = self.ctx.op("y")
        if y0 is None:
            y0 = self.ctx.op("u")  # at rest the output equals the input
        y0 = self.initial if y0 is None else np.broadcast_to(np.asarray(y0, dtype=float), (self.n_runs,))
        return {"y": np.array(y0, dtype=float)}

    def _step(self, z, u) -> np.ndarray:
        prev, target = z["y"], u["u"]
        if self._kernel:
            out = np.empty(self.n_runs)
            self._rate_limit(prev, np.ascontiguousarray(target, dtype=float), self.up, self.down, out)
            return out
        return np.where(
            target - prev > self.up, prev + self.up, np.where(prev - target > self.down, prev - self.down, target)
        )

    def output(self, t, x, z, u):
        y = self._step(z, u)
        # the update of this hit needs the same value: keep it, keyed by the very arrays it came from
        self._last = (z["y"], u["u"], y)
        return {"y": y}

    def update(self, t, x, z, u):
        last = self._last
        if last is not None and last[0] is z["y"] and last[1] is u["u"]:
            return {"y": last[2]}
        return {"y": self._step(z, u)}


_CRITERIA = ("ge", "gt", "ne")


@register_block
class Switch(GenericBlock):
    """``y = u1`` where the ``control`` input passes the criterion, else ``u2``; evaluated at major steps.

    ``criterion``: ``ge`` (control >= threshold), ``gt`` (control > threshold), ``ne`` (control != threshold).
    """

    type_name = "nonlinear.switch"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.criterion = text(self, "criterion", _CRITERIA)
        self.threshold = compact(scalar(self, "threshold"))
        self.sample_time = ctx.base_step
        for p in ("u1", "control", "u2"):
            self.add_input(p)
        self.add_output("y", feedthrough=("u1", "control", "u2"))

    def output(self, t, x, z, u):
        c = u["control"]
        if self.criterion == "ge":
            on = c >= self.threshold
        elif self.criterion == "gt":
            on = c > self.threshold
        else:
            on = c != self.threshold
        return {"y": np.where(on, u["u1"], u["u2"]).astype(float, copy=False)}


@register_block
class Latch(GenericBlock):
    """A set-reset latch: ``q`` becomes 1 when ``set > 0.5`` and stays 1 until ``reset > 0.5``.

    ``priority`` says which input wins when both are active. ``q`` is 0.0 or 1.0; it starts at
    ``initial`` (0 or 1).
    """

    type_name = "nonlinear.latch"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.priority = text(self, "priority", ("reset", "set"))
        initial = scalar(self, "initial")
        if not np.all((initial == 0) | (initial == 1)):
            raise ParameterError(self, "initial", "must be 0 or 1")
        self.initial = initial
        self.sample_time = ctx.base_step
        self.add_input("set")
        self.add_input("reset")
        self.add_output("q", feedthrough=("set", "reset"))

    def initial_discrete(self):
        return {"q": self.initial > 0.5}

    def _step(self, z, u) -> np.ndarray:
        s, r = u["set"] > 0.5, u["reset"] > 0.5
        if self.priority == "reset":
            return ~r & (s | z["q"])
        return s | (~r & z["q"])

    def output(self, t, x, z, u):
        return {"q": self._step(z, u).astype(float)}

    def update(self, t, x, z, u):
        return {"q": self._step(z, u)}
