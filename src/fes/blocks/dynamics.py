"""Linear dynamics: first-order lag, continuous and discrete state space, transfer function.

Matrices may differ per run (a batch of different plants): ``A`` arrives as (n_runs, n, n). Products over
the run axis are elementwise sums in a fixed order (:func:`fes.blocks._base.matvec`), never BLAS, so a plant
simulated alone gives the same numbers, bit for bit, as the same plant inside a batch. Matrices shared by
every run are kept once and broadcast, which changes the speed only.

Continuous blocks are integrated by the engine (RK4 at the base step). A discrete state space is a held
block with its own sample time: ``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]``, output held
between hits.
"""

from __future__ import annotations

import numpy as np

from ..graph.block import Block, BlockContext, LinearForm, Params, register_block
from ._base import GenericBlock, ParameterError, compact, matvec_into, matvec_layout, real, sample_time, scalar


@register_block
class FirstOrderLag(GenericBlock):
    """``tau dy/dt = gain u - y``: time constant ``tau`` (s) and static gain, per run.

    The output is the state (no direct feedthrough). It starts at ``initial``, or at the operating point of
    ``y`` (or ``gain`` times that of ``u``) when the scenario gives one, so a trimmed actuator starts at rest.
    """

    type_name = "dynamics.lag"
    n_states = 1

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        tau = scalar(self, "tau", positive=True)
        self.gain = scalar(self, "gain")
        self.initial = scalar(self, "initial")
        self._inv_tau = compact(1.0 / tau)
        self._gain = compact(self.gain)
        self.add_input("u")
        self.add_output("y")

    def initial_state(self):
        y0 = self.ctx.op("y")
        if y0 is None and self.ctx.op("u") is not None:
            y0 = self.gain * np.asarray(self.ctx.op("u"), dtype=float)
        y0 = self.initial if y0 is None else y0
        return np.broadcast_to(np.asarray(y0, dtype=float), (self.n_runs,))[:, None].copy()

    def output(self, t, x, z, u):
        return {"y": x[:, 0].copy()}  # a copy: the state array belongs to the engine

    def derivative(self, t, x, z, u):
        return ((self._gain * u["u"] - x[:, 0]) * self._inv_tau)[:, None]

    def linear_form(self):
        inv, gain = self._inv_tau, self._gain
        R = max(inv.shape[0], gain.shape[0])
        a = np.broadcast_to(-inv, (R,)).reshape(R, 1, 1)
        b = np.broadcast_to(gain * inv, (R,)).reshape(R, 1, 1)
        return LinearForm(a, b, np.ones((1, 1, 1)), np.zeros((1, 1, 1)), np.zeros((1, 1)), np.zeros((1, 1)))


def _matrices(block: Block, names=("A", "B", "C", "D")) -> tuple[np.ndarray, ...]:
    """``A, B, C, D`` per run, checked to fit together; ``D`` given as a scalar 0 means a zero matrix."""
    a, b, c, d = names
    A = real(block, a, ndim=2)
    n = A.shape[1]
    if A.shape[2] != n:
        raise ParameterError(block, a, f"must be square, got {A.shape[1]}x{A.shape[2]}")
    B = real(block, b, ndim=2)
    if B.shape[1] != n:
        raise ParameterError(block, b, f"must have {n} rows (the size of {a}), got {B.shape[1]}")
    C = real(block, c, ndim=2)
    if C.shape[2] != n:
        raise ParameterError(block, c, f"must have {n} columns (the size of {a}), got {C.shape[2]}")
    m, p = B.shape[2], C.shape[1]
    D = real(block, d)
    if D.ndim == 1 and (np.all(D == 0) or (p, m) == (1, 1)):
        D = np.broadcast_to(D[:, None, None], (block.n_runs, p, m))
    if D.shape[1:] != (p, m):
        raise ParameterError(block, d, f"must be {p}x{m} (rows of {c} x columns of {b}), got "
                             f"{'x'.join(map(str, D.shape[1:])) or 'a scalar'}")
    return A, B, C, D


class _StateSpaceCore:
    """The per-run products of one (A, B, C, D) quadruple, in the layout :func:`matvec_into` wants."""

    def __init__(self, A, B, C, D):
        from .. import kernels

        self.n, self.m, self.p = A.shape[1], B.shape[2], C.shape[1]
        self.At, self.Bt = matvec_layout(compact(A)), matvec_layout(compact(B))
        self.Ct, self.Dt = matvec_layout(compact(C)), matvec_layout(compact(D))
        self.feedthrough = bool(np.any(D != 0))
        # the compiled products (fes.kernels.linear): the same sums in the same order, one call
        self._kernel = kernels.enabled()
        if self._kernel:
            from ..kernels.linear import matvec2

            self._M = tuple(np.ascontiguousarray(compact(M), dtype=float) for M in (A, B, C, D))
            self._matvec2 = matvec2  # (an import in the step costs a microsecond or two)

    def _products(self, M1, v1, M2, v2, second, p):
        if v1 is None:  # no state: the engine passes none
            v1 = np.empty((v2.shape[0], 0))
        out = np.empty((v1.shape[0], p))
        self._matvec2(M1, np.ascontiguousarray(v1, dtype=float), M2, np.ascontiguousarray(v2, dtype=float), second, out)
        return out

    def linear_form(self) -> LinearForm:
        """The quadruple as a :class:`~fes.graph.block.LinearForm` (no offsets)."""
        A, B = np.moveaxis(self.At, -1, 0).swapaxes(1, 2), np.moveaxis(self.Bt, -1, 0).swapaxes(1, 2)
        C, D = np.moveaxis(self.Ct, -1, 0).swapaxes(1, 2), np.moveaxis(self.Dt, -1, 0).swapaxes(1, 2)
        return LinearForm(A, B, C, D, np.zeros((1, self.n)), np.zeros((1, self.p)))

    def state_rate(self, x, u) -> np.ndarray:
        """``A x + B u``, (n_runs, n)."""
        if self._kernel:
            A, B, _, _ = self._M
            return self._products(A, x, B, u, True, self.n)
        return matvec_into(matvec_into(None, self.At, x), self.Bt, u).T

    def output(self, x, u) -> np.ndarray:
        """``C x + D u`` (``D u`` only when D is non-zero), (n_runs, p)."""
        if self._kernel:
            _, _, C, D = self._M
            return self._products(C, x, D, u, self.feedthrough, self.p)
        y = matvec_into(None, self.Ct, x) if self.n else np.zeros((self.p, u.shape[0]))
        if self.feedthrough:
            y = matvec_into(y, self.Dt, u)
        return y.T


def _equilibrium(block: Block, A: np.ndarray, B: np.ndarray, u0) -> np.ndarray:
    """``x0 = -A^-1 B u0`` per run (the steady state under a constant input)."""
    u0 = np.broadcast_to(np.asarray(u0, dtype=float).reshape(block.n_runs, -1), (block.n_runs, B.shape[2]))
    rhs = -np.einsum("rij,rj->ri", B, u0)
    try:
        return np.linalg.solve(A, rhs[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        raise ParameterError(
            block, "A", "is singular, so the operating point of u gives no steady state; set x0 instead"
        ) from None


@register_block
class StateSpace(GenericBlock):
    """``dx/dt = A x + B u``, ``y = C x + D u`` with matrices per run (n states, m inputs, p outputs).

    ``y`` reads ``u`` directly only when ``D`` is non-zero in some run. The state starts at ``x0``, or at the
    steady state ``-A^-1 B u0`` when the scenario gives an operating point ``u0`` for ``u``.
    """

    type_name = "dynamics.state_space"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        A, B, C, D = _matrices(self)
        self._A, self._B = A, B
        self.core = _StateSpaceCore(A, B, C, D)
        self.n_states = self.core.n
        self.x0 = _initial_vector(self, "x0", self.core.n)
        self.add_input("u", (self.core.m,))
        self.add_output("y", (self.core.p,), feedthrough=("u",) if self.core.feedthrough else ())

    def initial_state(self):
        u0 = self.ctx.op("u")
        if u0 is not None:
            return _equilibrium(self, self._A, self._B, u0)
        return self.x0.copy()

    def output(self, t, x, z, u):
        return {"y": self.core.output(x, u["u"])}

    def derivative(self, t, x, z, u):
        return self.core.state_rate(x, u["u"])

    def linear_form(self):
        return self.core.linear_form()


def _initial_vector(block: Block, name: str, n: int) -> np.ndarray:
    v = real(block, name)
    if v.ndim == 1:
        v = np.repeat(v[:, None], n, axis=1)
    if v.shape[1:] != (n,):
        raise ParameterError(block, name, f"must have {n} elements (one per state), got shape {v.shape[1:]}")
    return np.array(v, dtype=float)


@register_block
class DiscreteStateSpace(GenericBlock):
    """``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]`` at ``sample_time`` (0: the base step).

    A held block: the output changes at its sample hits and is held in between.
    """

    type_name = "dynamics.discrete_state_space"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = sample_time(self)
        A, B, C, D = _matrices(self)
        self.core = _StateSpaceCore(A, B, C, D)
        self.x0 = _initial_vector(self, "x0", self.core.n)
        self.add_input("u", (self.core.m,))
        self.add_output("y", (self.core.p,), feedthrough=("u",) if self.core.feedthrough else ())

    def initial_discrete(self):
        return {"x": self.x0.copy()}

    def output(self, t, x, z, u):
        return {"y": self.core.output(z["x"], u["u"])}

    def update(self, t, x, z, u):
        return {"x": self.core.state_rate(z["x"], u["u"])}


@register_block
class TransferFunction(GenericBlock):
    """A SISO transfer function ``num(s) / den(s)`` (coefficients in descending powers of s), per run.

    Each distinct (num, den) pair of the batch is realised once with ``control.tf2ss(tf, method="scipy")``
    (controllable canonical form, ``len(den) - 1`` states, no order reduction, so every run has the same
    state size). The leading coefficient of ``den`` must be non-zero and the function proper
    (``num`` no longer than ``den`` once its leading zeros are dropped).
    """

    type_name = "dynamics.transfer_function"

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        num = real(self, "num", ndim=1)
        den = real(self, "den", ndim=1)
        if den.shape[1] == 0 or not np.all(den[:, 0] != 0):
            raise ParameterError(self, "den", "its leading coefficient must be non-zero in every run")
        if num.shape[1] == 0:
            raise ParameterError(self, "num", "needs at least one coefficient")
        excess = num.shape[1] - den.shape[1]
        if excess > 0:
            if np.any(num[:, :excess] != 0):
                raise ParameterError(
                    self, "num", "is of higher degree than den: the transfer function must be proper"
                )
            num = num[:, excess:]
        A, B, C, D = _realise(num, den)
        self._A, self._B = A, B
        self.core = _StateSpaceCore(A, B, C, D)
        self.n_states = self.core.n
        self.add_input("u")
        self.add_output("y", feedthrough=("u",) if self.core.feedthrough else ())

    def initial_state(self):
        u0 = self.ctx.op("u")
        if u0 is not None and self.n_states:
            return _equilibrium(self, self._A, self._B, u0)
        return np.zeros((self.n_runs, self.n_states))

    def output(self, t, x, z, u):
        return {"y": self.core.output(x, u["u"][:, None])[:, 0]}

    def derivative(self, t, x, z, u):
        return self.core.state_rate(x, u["u"][:, None])

    def linear_form(self):
        return self.core.linear_form()


def _realise(num: np.ndarray, den: np.ndarray):
    """State-space matrices per run for the rows of ``num`` and ``den``, one tf2ss call per distinct pair."""
    import control

    pairs = np.concatenate([num, den], axis=1)
    unique, inverse = np.unique(pairs, axis=0, return_inverse=True)
    k = num.shape[1]
    mats = []
    for row in unique:
        sys = control.tf2ss(control.tf(row[:k], row[k:]), method="scipy")
        mats.append(tuple(np.atleast_2d(np.asarray(M, dtype=float)) for M in (sys.A, sys.B, sys.C, sys.D)))
    n = den.shape[1] - 1
    A = np.stack([m[0].reshape(n, n) for m in mats])[inverse.reshape(-1)]
    B = np.stack([m[1].reshape(n, 1) for m in mats])[inverse.reshape(-1)]
    C = np.stack([m[2].reshape(1, n) for m in mats])[inverse.reshape(-1)]
    D = np.stack([m[3].reshape(1, 1) for m in mats])[inverse.reshape(-1)]
    return A, B, C, D
