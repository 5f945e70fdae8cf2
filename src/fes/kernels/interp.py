"""Linear interpolation in a table, one point at a time, as ``numpy.interp`` computes it (for the kernels)."""

from __future__ import annotations

from . import jit


@jit(inline=True)
def bracket(x, xp):
    """The interval of ``x`` in increasing ``xp`` as ``np.interp`` finds it: -1 below the first breakpoint (or
    with one breakpoint: numpy gives fp[0] for every x, NaN included), ``len(xp) - 1`` at or above the last,
    else ``j`` with ``xp[j] <= x < xp[j + 1]`` (0 for NaN). One search serves several tables over the same
    breakpoints (:func:`interp_at`)."""
    n = xp.shape[0]
    if n == 1 or x < xp[0]:
        return -1
    if x >= xp[n - 1]:
        return n - 1
    j = 0
    while xp[j + 1] <= x:
        j += 1
    return j


@jit(inline=True)
def interp_at(j, x, xp, fp):
    """``np.interp(x, xp, fp)`` at the interval ``j = bracket(x, xp)``: held at the ends, ``fp[j]`` exactly at a
    breakpoint, else ``slope (x - xp[j]) + fp[j]`` with numpy's slope (NaN in, NaN out)."""
    if j < 0:
        return fp[0]
    if j >= xp.shape[0] - 1:
        return fp[xp.shape[0] - 1]
    if x == xp[j]:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    return slope * (x - xp[j]) + fp[j]


@jit(inline=True)
def interp(x, xp, fp):
    """``np.interp(x, xp, fp)`` for one ``x`` and increasing ``xp``."""
    return interp_at(bracket(x, xp), x, xp, fp)
