"""Shared helpers of the generic blocks: parameter checks, sample times, and products over the run axis.

Nothing here is a block. The helpers read a block's :class:`~fes.graph.block.Params` (per-run arrays with the
run index first) and raise :class:`ParameterError` with the block, the parameter and what was expected, so a
bad record gives a one-line message and never a traceback.
"""

from __future__ import annotations

import numpy as np

from ..errors import AssemblyError, Location, Problem
from ..graph.block import Block

#: relative tolerance (in base steps) when comparing a time with a switching time at a major step, so that
#: ``k * h`` rounding a hair below ``t_switch`` does not delay a step by one base step
TIME_TOLERANCE = 1e-9


class ParameterError(AssemblyError):
    """A block parameter that makes no sense (wrong shape, out of range, not a multiple of the base step).

    Attributes
    ----------
    block, type_name, parameter:
        The block's name, its record type and the parameter at fault, so the assembly can point at the
        record's line in the database.
    """

    def __init__(self, block: Block, parameter: str, message: str):
        self.block = block.name
        self.type_name = block.type_name
        self.parameter = parameter
        text = f"block {block.name!r} ({block.type_name}): parameter {parameter!r}: {message}"
        super().__init__([Problem(Location(), text, "parameter")])


class GenericBlock(Block):
    """Base of the generic blocks: their ports are unit-agnostic (unit ``any``), as in the catalogue."""

    default_unit = "any"


def _runs(bad: np.ndarray) -> str:
    runs = np.flatnonzero(np.asarray(bad).reshape(len(bad), -1).any(axis=1))
    shown = ", ".join(str(int(i)) for i in runs[:5])
    return f" (batch row{'s' if len(runs) > 1 else ''} {shown}{', ...' if len(runs) > 5 else ''})"


def real(block: Block, name: str, shape: tuple[int, ...] | None = None, ndim: int | None = None) -> np.ndarray:
    """Parameter ``name`` as a float64 array ``(n_runs, *shape)``, checked for shape and finiteness.

    A parameter given for one run only (leading size 1) is broadcast to the batch. ``shape`` fixes the
    per-run shape; ``ndim`` only its number of dimensions.
    """
    raw = block.params[name]
    if isinstance(raw, str):
        raise ParameterError(block, name, f"expected a number, got the text {raw!r}")
    v = np.asarray(raw, dtype=float)
    n = block.n_runs
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape[0] == 1 and n != 1:
        v = np.broadcast_to(v, (n, *v.shape[1:]))
    if v.shape[0] != n:
        raise ParameterError(block, name, f"has {v.shape[0]} rows, expected one per run ({n})")
    per_run = v.shape[1:]
    if shape is not None and per_run != tuple(shape):
        raise ParameterError(block, name, f"expected shape {_fmt(shape)} per run, got {_fmt(per_run)}")
    if ndim is not None and len(per_run) != ndim:
        what = {0: "a scalar", 1: "a vector", 2: "a matrix"}.get(ndim, f"{ndim} dimensions")
        raise ParameterError(block, name, f"expected {what}, got shape {_fmt(per_run)}")
    if not np.all(np.isfinite(v)):
        raise ParameterError(block, name, "must be finite" + _runs(~np.isfinite(v)))
    return v


def scalar(block: Block, name: str, *, positive: bool = False, nonnegative: bool = False) -> np.ndarray:
    """A scalar parameter as a (n_runs,) float64 array, optionally checked > 0 or >= 0."""
    v = real(block, name, shape=())
    if positive and not np.all(v > 0):
        raise ParameterError(block, name, f"must be > 0, got {_first_bad(v, v <= 0)}" + _runs(v <= 0))
    if nonnegative and not np.all(v >= 0):
        raise ParameterError(block, name, f"must be >= 0, got {_first_bad(v, v < 0)}" + _runs(v < 0))
    return v


def compact(v: np.ndarray) -> np.ndarray:
    """``v`` with a leading size of 1 where every run holds the same value (it broadcasts to the batch).

    Broadcasting gives each run exactly the arithmetic it gets alone, so this changes speed, never results.
    """
    if v.shape[0] > 1 and np.all(v == v[:1]):
        return np.ascontiguousarray(v[:1])
    return v


def uniform(block: Block, name: str) -> np.ndarray:
    """The value of a parameter that must not vary across runs (a size, a count), as run 0's array."""
    v = real(block, name)
    if v.shape[0] > 1 and not np.all(v == v[:1]):
        raise ParameterError(block, name, "must be the same in every run (it fixes a size), but it varies")
    return v[0]


def count(block: Block, name: str, minimum: int = 1) -> int:
    """A whole-number parameter that is the same in every run (a number of ports, a width)."""
    v = float(uniform(block, name))
    if v != round(v) or v < minimum:
        raise ParameterError(block, name, f"must be a whole number >= {minimum}, got {v:g}")
    return int(round(v))


def text(block: Block, name: str, choices: tuple[str, ...] | None = None) -> str:
    """A text parameter, checked against ``choices``."""
    v = block.params[name]
    if not isinstance(v, str):
        raise ParameterError(block, name, f"expected text, got {v!r}")
    v = v.strip()
    if choices is not None and v not in choices:
        raise ParameterError(block, name, f"expected one of {', '.join(choices)}; got {v!r}")
    return v


def sample_time(block: Block, name: str = "sample_time") -> float:
    """A held block's period (s): the parameter, 0 meaning the base step; a positive multiple of the base step."""
    ts = float(uniform(block, name))
    h = block.ctx.base_step
    if ts == 0:
        return h
    ratio = ts / h
    if ts < 0 or round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
        origin = getattr(block.ctx, "base_step_origin", "")  # the scenario's line: the edit at fault may be there
        raise ParameterError(
            block, name, f"must be 0 (the base step) or a positive integer multiple of the base step {h:g} s"
            f"{f' ({origin})' if origin else ''}, got {ts:g} s"
        )
    return round(ratio) * h


def reached(t: float, t_switch: np.ndarray, h: float) -> np.ndarray:
    """``t >= t_switch`` per run, with a tolerance of a billionth of a base step for ``t = k h`` rounding."""
    return t >= switch_threshold(t_switch, h)


def switch_threshold(t_switch, h: float):
    """The time from which :func:`reached` holds for the switching time ``t_switch`` (s; base step ``h``)."""
    return t_switch - TIME_TOLERANCE * h


def matvec_layout(M: np.ndarray) -> np.ndarray:
    """Per-run matrices ``(R, p, m)`` rearranged ``(m, p, R)`` for :func:`matvec` (R is 1 or n_runs)."""
    return np.ascontiguousarray(np.moveaxis(M, 0, -1).swapaxes(0, 1))


def matvec(Mt: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Per-run products ``M[r] @ v[r]``, shape (n_runs, p), from ``Mt`` = :func:`matvec_layout` (M).

    The sum runs over the columns in a fixed order with elementwise numpy operations, never BLAS, so a run's
    result does not depend on the batch it sits in (bit for bit), and a matrix shared by all runs (R = 1)
    gives the same numbers as the same matrix repeated per run.
    """
    return matvec_into(None, Mt, v).T


def matvec_into(acc: np.ndarray | None, Mt: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``acc + M v`` per run in the transposed layout (p, n_runs); ``acc`` None starts from zero.

    ``acc`` is accumulated into in place (pass an array this call may own); ``v`` is (n_runs, m).
    """
    vt = v.T
    m, p = Mt.shape[0], Mt.shape[1]
    j0 = 0
    if acc is None:
        if m == 0:
            return np.zeros((p, v.shape[0]))
        acc = Mt[0] * vt[0]
        j0 = 1
    for j in range(j0, m):
        acc += Mt[j] * vt[j]
    return acc


def _fmt(shape) -> str:
    return "scalar" if tuple(shape) == () else "x".join(str(s) for s in shape)


def _first_bad(v: np.ndarray, bad: np.ndarray) -> str:
    return f"{float(v[np.flatnonzero(bad)[0]]):g}"
