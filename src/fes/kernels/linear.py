"""Linear blocks compiled: per-run matrix products, the linear subsystems' affine maps, the rate limiter.

:func:`matvec2` computes ``M1 v1 + M2 v2`` for every run with the same sums as
:func:`fes.blocks._base.matvec_into`, term by term in column order (first ``M1``'s columns, then ``M2``'s),
without BLAS, fused multiply-add or reassociation: the same bits as the numpy path, and a run's result does
not depend on its batch. A matrix array is (R, p, m) with R = 1 (shared by every run) or n_runs.
:func:`sparse_affine` is the map of a linear subsystem (:mod:`fes.graph.linear`), over its structural
non-zeros with the run index innermost.
"""

from __future__ import annotations

import numpy as np

from . import jit


@jit
def matvec2(M1, v1, M2, v2, second, out):
    """``out[r] = M1[r] v1[r] (+ M2[r] v2[r] where second)``; ``out`` is (n, p)."""
    n, p = out.shape
    m1 = M1.shape[2]
    m2 = M2.shape[2]
    s1 = M1.shape[0] == 1
    s2 = M2.shape[0] == 1
    for r in range(n):
        a = M1[0] if s1 else M1[r]
        b = M2[0] if s2 else M2[r]
        x = v1[r]
        for i in range(p):
            if m1:
                s = a[i, 0] * x[0]
                for j in range(1, m1):
                    s += a[i, j] * x[j]
            else:
                s = 0.0
            if second:
                u = v2[r]
                for j in range(m2):
                    s += b[i, j] * u[j]
            out[r, i] = s


@jit
def sparse_affine(x, xcols, w, rows, cols, per_run, shared, vals, c, c_rows, out, xs, x_next, gathered):
    """``out[i, r] = sum_k v_k(r) s[cols[k], r] + c[i, r]`` over the entries ``k`` of row ``i`` (in order),
    with ``s`` the sources of run ``r``: its states ``x[r, xcols]`` then its inputs ``w[:, r]``.

    Layout over runs (the run index last, so the loops over runs vectorise): ``w`` (nw, n), ``out`` (p, n),
    ``xs`` (nx, n) the states ``x[:, xcols]`` run-last (gathered here unless ``gathered``). Only the
    structural non-zeros of the matrices are stored (``rows``, ``cols``, sorted by row then column); entry
    ``k`` has the value ``shared[k]`` in every run where ``per_run[k]`` is -1, else ``vals[per_run[k], r]``
    (``vals`` (nnz_per_run, n)). ``c`` is (p, R), R = 1 or n, added where ``c_rows``. With ``x_next`` of the
    engine's state's shape, the rows are also written to its columns ``xcols`` (a step of the subsystem's
    states)."""
    n = x.shape[0]
    nx = xcols.shape[0]
    if not gathered:
        for j in range(nx):
            col = xcols[j]
            for r in range(n):
                xs[j, r] = x[r, col]
    out[:, :] = 0.0
    for k in range(rows.shape[0]):
        i = rows[k]
        j = cols[k]
        src = xs[j] if j < nx else w[j - nx]
        q = per_run[k]
        if q < 0:
            v = shared[k]
            for r in range(n):
                out[i, r] += v * src[r]
        else:
            vk = vals[q]
            for r in range(n):
                out[i, r] += vk[r] * src[r]
    for i in range(out.shape[0]):
        if c_rows[i]:
            if c.shape[1] == 1:
                e = c[i, 0]
                for r in range(n):
                    out[i, r] += e
            else:
                for r in range(n):
                    out[i, r] += c[i, r]
    if x_next.shape[0] == n:
        for i in range(nx):
            col = xcols[i]
            for r in range(n):
                x_next[r, col] = out[i, r]


@jit
def rate_limit(prev, target, up, down, out):
    """One hit of :class:`fes.blocks.nonlinear.RateLimiter`: ``prev + up`` where the target is further up
    than ``up``, ``prev - down`` where it is further down than ``down``, else the target (per-run limits of
    length 1 or n)."""
    for i in range(prev.shape[0]):
        a = up[i] if up.shape[0] > 1 else up[0]
        b = down[i] if down.shape[0] > 1 else down[0]
        p, t = prev[i], target[i]
        if t - p > a:
            out[i] = p + a
        elif p - t > b:
            out[i] = p - b
        else:
            out[i] = t


#: runs per tile of :func:`affine_steps` (a compile-time constant, so that its loops vectorise)
TILE = 128


@jit(inline=True)
def _tile_affine(S, rows, cols, per_run, shared, vals, c, c_rows, acc):
    """``acc = M s + c`` over one tile of runs: the arithmetic of :func:`sparse_affine` (the same sums in the
    same order), from the tile's sources ``S`` (states, then inputs; (n_sources, TILE)), per-run values
    ``vals`` (nnz_per_run, TILE) and constants ``c`` (p, TILE)."""
    p = acc.shape[0]
    for i in range(p):
        o = acc[i]
        for q in range(TILE):
            o[q] = 0.0
    for k in range(rows.shape[0]):
        o = acc[rows[k]]
        src = S[cols[k]]
        pr = per_run[k]
        if pr < 0:
            v = shared[k]
            for q in range(TILE):
                o[q] += v * src[q]
        else:
            vk = vals[pr]
            for q in range(TILE):
                o[q] += vk[q] * src[q]
    for i in range(p):
        if c_rows[i]:
            o = acc[i]
            ci = c[i]
            for q in range(TILE):
                o[q] += ci[q]


@jit
def affine_steps(xs, W, m, advance_last, srows, scols, sper, sshared, svals, sc, scr,
                 orows, ocols, oper, oshared, ovals, oc, ocr, Y, log_rows, bad):
    """``m`` steps of a linear subsystem nothing reads during them: at step ``s`` the outputs ``C x + D w[s] +
    e`` (written as float32 into ``Y[r, log_rows[s], :]`` where ``log_rows[s] >= 0``), then the state ``M x +
    N w[s] + c`` (except after the last step unless ``advance_last``); the same numbers as one call of
    :func:`sparse_affine` a step, computed a tile of runs over all ``m`` steps at a time, so that the tile's
    matrices stay in the caches instead of being read from memory once a step.

    ``xs`` (nx, n) the states (run-last; updated); ``W`` (m, nw, n_tiles * TILE) the inputs; the terms as
    :func:`sparse_affine`'s with ``vals`` and ``c`` tiled, (n_tiles, rows, TILE); ``Y`` (n, T, ny); ``bad``
    (n,) gets the first step ``s`` after which a run's state is not finite (where it is still -1).
    """
    nx, n = xs.shape
    nw = W.shape[1]
    ny = Y.shape[2]
    S = np.zeros((nx + nw, TILE))
    nxt = np.empty((nx, TILE))
    y = np.empty((ny, TILE))
    check = np.empty(TILE)
    for b in range(ovals.shape[0]):
        r0 = b * TILE
        width = min(TILE, n - r0)
        for j in range(nx):
            for q in range(width):
                S[j, q] = xs[j, r0 + q]
            for q in range(width, TILE):
                S[j, q] = 0.0
        for s in range(m):
            for j in range(nw):
                S[nx + j] = W[s, j, r0:r0 + TILE]
            row = log_rows[s]
            if row >= 0 and ny:
                _tile_affine(S, orows, ocols, oper, oshared, ovals[b], oc[b], ocr, y)
                for q in range(width):
                    for i in range(ny):
                        Y[r0 + q, row, i] = y[i, q]
            if s < m - 1 or advance_last:
                _tile_affine(S, srows, scols, sper, sshared, svals[b], sc[b], scr, nxt)
                for q in range(TILE):
                    check[q] = 0.0
                for j in range(nx):
                    for q in range(TILE):
                        S[j, q] = nxt[j, q]
                        check[q] += nxt[j, q] * 0.0  # NaN where a state is not finite
                for q in range(width):
                    if check[q] != 0.0 and bad[r0 + q] < 0:
                        bad[r0 + q] = s
        for j in range(nx):
            for q in range(width):
                xs[j, r0 + q] = S[j, q]
