"""The reference designs compiled: one sample of a whole design as one loop over runs.

A global filter (:class:`fes.fdd.reference.global_filter.GlobalFilter`) steps, per sample, the nominal servo
models of the five lateral commands (:class:`~fes.fdd.reference.servo.ServoModel`), the two activity signals
(:class:`~fes.fdd.reference.envelope.DeflectionEnvelope`, :class:`~fes.fdd.reference.envelope.TurbulenceLevel`),
its linear core (:class:`~fes.fdd.reference.global_filter.LinearCore`) and its evaluation rule
(:class:`fes.fdd.ThresholdConfirm` for ``hinf_global``, :class:`fes.fdd.Cusum` for ``kalman_cusum``): some 60
numpy operations on small arrays. :func:`global_filter_step` does the same arithmetic in the same order per
run, in one call, with the coefficients the numpy objects computed at reset (so the two paths share every
``exp``). Only the core's sums run in another order than ``einsum``'s (term by term, in column order), so
residuals agree to a few ulp, not bit for bit. The local monitor
(:class:`fes.fdd.reference.local_monitor.LocalMonitor`: six such servo models, the command-rate envelope and
the confirmation rule, some 30 numpy operations a sample) is :func:`local_monitor_step`, bit for bit.

The maxima and clips keep numpy's NaN propagation, so a run whose inputs turn NaN gets NaN residuals on either
path (and fails the run in :class:`fes.fdd.api.DesignBlock`, as it must).
"""

from __future__ import annotations

import math

import numpy as np

from . import jit

#: evaluation rules of :func:`global_filter_step`
THRESHOLD_CONFIRM = 0
CUSUM = 1


@jit(inline=True)
def _max(a, b):
    """``np.maximum(a, b)``: NaN if either is NaN."""
    return a if (a >= b or a != a) else b


@jit(inline=True)
def _clip(a, lo, hi):
    """``np.clip(a, lo, hi)``: NaN stays NaN."""
    if a < lo:
        return lo
    if a > hi:
        return hi
    return a


#: runs per block of :func:`global_filter_step`: its scratch rows (some 40 x BLOCK doubles) stay in L1
BLOCK = 128


@jit(inline=True)
def _blockwise(a):
    """A per-run coefficient (rows, R) as the loops read it, a block of runs at a time: ``(a, 1)`` where R = n
    (block ``r0`` reads ``a[j, r0:]``), else ``(rows of BLOCK copies of its value, 0)`` (it reads row ``j`` from
    0), so that every loop over runs reads contiguous rows."""
    if a.shape[1] > 1:
        return a, 1
    out = np.empty((a.shape[0], BLOCK))
    for j in range(a.shape[0]):
        out[j, :] = a[j, 0]
    return out, 0


@jit
def global_filter_step(u, n_meas, ny_col, ail_first, ail_last,
                       alpha, max_step, pmin, pmax, whole, frac, interp, buf, rod,
                       act_coef, trim, act_state, clock, CDAB, x,
                       rule, eval_coef, c1, c2,
                       res, alarm, threshold):
    """One sample of a global filter for every run: residuals ``res`` (n, p or 2p), alarms ``alarm`` (n, p)
    (bool) and the threshold or spread of the evaluation ``threshold`` (n,); the states advance in place.

    Per-run arrays have the run index last, so that the loops over runs, innermost, vectorise; runs go in
    blocks of :data:`BLOCK`. A coefficient is (rows, R), R = n or 1 where every run has the same
    (:func:`fes.blocks._base.compact`), so that a step streams through the batch's states only.

    ``u`` (n, n_meas + k): the measurements (SI), then the ``k`` commands (rad); ``ny_col`` the column of the
    turbulence signal (g), commands ``ail_first .. ail_last - 1`` those of the deflection envelope.

    Servo models (k, R), SI: ``alpha`` (the first-order step), ``max_step`` (rad per sample), stops ``pmin
    pmax``, the delay line's whole samples ``whole`` (int) and fraction ``frac``, ``interp`` whether any run
    interpolates; states ``buf`` (L, k, n), the delay line's ring (the newest sample in row ``clock[1]``), and
    ``rod`` (k, n) (rad).

    Activity: ``act_coef`` (6, R) the envelope's decay factor, the band-pass and mean square factors ``hp lp
    rise fall`` and the still-air ``floor`` (g); states ``trim`` (ail, n) and ``act_state`` (5, n): the
    envelope (rad), the last signal, high-pass, band-pass and mean square; ``clock[0]`` the samples so far, 0
    before the first (which starts every state from its inputs).

    Core: ``CDAB`` = ``[[C, D], [A, B]]`` (p + nx, nx + n_meas + k), state ``x`` (nx, n), its inputs the
    measurements then the modelled positions; each sum term by term in column order.

    Evaluation: ``eval_coef`` (3 + 2p, R) holds ``offset, gain_m, gain_w, p1 (p rows), p2 (p rows)``;
    ``offset + gain_m m + gain_w w`` (manoeuvre, turbulence) is the threshold (:data:`THRESHOLD_CONFIRM`, ``p1``
    the samples to confirm, state ``c1`` the samples over it, -1 when none) or the spread that divides the
    residual into the two-sided CUSUM (:data:`CUSUM`: ``p1`` the drift, ``p2`` the decision threshold, states
    ``c1 c2`` = g+, g-; residuals ``[f, max(g+, g-)]``); ``c1 c2`` (p, n).
    """
    n = u.shape[0]
    k = rod.shape[0]
    L = buf.shape[0]
    nx = x.shape[0]
    p = CDAB.shape[0] - nx
    m = CDAB.shape[1]
    if clock[0] == 0:  # the first sample: the servos at rest under the commands, the filters at their inputs
        for i in range(n):
            for j in range(k):
                c0 = _clip(u[i, n_meas + j], pmin[j, i if pmin.shape[1] > 1 else 0],
                           pmax[j, i if pmax.shape[1] > 1 else 0])
                rod[j, i] = c0
                for q in range(L):
                    buf[q, j, i] = c0
            for j in range(ail_first, ail_last):
                trim[j - ail_first, i] = u[i, n_meas + j]
            act_state[1, i] = u[i, ny_col]
    clock[0] += 1
    inv_cnt = 1.0 / clock[0]
    head = clock[1]
    new = head + 1 if head + 1 < L else 0  # the ring's row of this sample
    clock[1] = new
    shared_delay = whole.shape[1] == 1 and frac.shape[1] == 1
    al, al_r = _blockwise(alpha)
    ms, ms_r = _blockwise(max_step)
    lo, lo_r = _blockwise(pmin)
    up, up_r = _blockwise(pmax)
    ac, ac_r = _blockwise(act_coef)
    ev, ev_r = _blockwise(eval_coef)
    envelope, last, high, band, square = act_state[0], act_state[1], act_state[2], act_state[3], act_state[4]
    v = np.empty((m, BLOCK))  # the core's inputs: state, measurements, modelled positions
    ry = np.empty((p + nx, BLOCK))
    uc = np.empty((k, BLOCK))  # the commands
    dl = np.empty(BLOCK)
    act = np.empty((2, BLOCK))
    for r0 in range(0, n, BLOCK):
        nb = min(BLOCK, n - r0)
        for b in range(nb):
            for j in range(n_meas):
                v[nx + j, b] = u[r0 + b, j]
            for j in range(k):
                uc[j, b] = u[r0 + b, n_meas + j]
        # nominal servo models: the delayed commands, then the modelled positions now (rows nx + n_meas + j of
        # v) and a step
        for j in range(k):
            cj = uc[j]
            if L == 0:
                for b in range(nb):
                    dl[b] = cj[b]
            elif shared_delay:  # every run reads the same rows of the ring
                w = whole[j, 0]
                fr = frac[j, 0]
                at = head - w + 1  # the row of the sample w back (w >= 1)
                if at < 0:
                    at += L
                at_next = head if w == 0 else (at if w >= L else at - 1)
                if at_next < 0:
                    at_next += L
                old = cj if w == 0 else buf[at, j, r0:]
                older = buf[at_next, j, r0:]
                if interp:
                    for b in range(nb):
                        d = old[b]
                        dl[b] = d + fr * (older[b] - d)
                else:
                    for b in range(nb):
                        dl[b] = old[b]
            else:
                for b in range(nb):
                    i = r0 + b
                    w = whole[j, i if whole.shape[1] > 1 else 0]
                    at = head - w + 1
                    if at < 0:
                        at += L
                    d = cj[b] if w == 0 else buf[at, j, i]
                    if interp:  # and the sample before it, the oldest where w is the line's length
                        at_next = head if w == 0 else (at if w >= L else at - 1)
                        if at_next < 0:
                            at_next += L
                        d = d + frac[j, i if frac.shape[1] > 1 else 0] * (buf[at_next, j, i] - d)
                    dl[b] = d
            if L > 0:  # this sample over the oldest, once read
                row = buf[new, j, r0:]
                for b in range(nb):
                    row[b] = cj[b]
            vj, rj = v[nx + n_meas + j], rod[j, r0:]
            aj, mj, lj, uj = al[j, r0 * al_r:], ms[j, r0 * ms_r:], lo[j, r0 * lo_r:], up[j, r0 * up_r:]
            for b in range(nb):
                now = rj[b]
                travel = _clip(aj[b] * (dl[b] - now), -mj[b], mj[b])
                rj[b] = _clip(now + travel, lj[b], uj[b])
                vj[b] = now
        # manoeuvre: peak envelope of the aileron commands' largest deviation from their first sample
        dev = act[0]
        for j in range(ail_first, ail_last):
            cj = uc[j]
            tj = trim[j - ail_first, r0:]
            if j == ail_first:
                for b in range(nb):
                    dev[b] = abs(cj[b] - tj[b])
            else:
                for b in range(nb):
                    dev[b] = _max(dev[b], abs(cj[b] - tj[b]))
        keep, ej = ac[0, r0 * ac_r:], envelope[r0:]
        for b in range(nb):
            e = _max(dev[b], ej[b] * keep[b])
            ej[b] = e
            dev[b] = e
        # turbulence: RMS of the band-passed signal above its still-air level
        sig = v[nx + ny_col]
        hp, lp, rise, fall, floor = (ac[1, r0 * ac_r:], ac[2, r0 * ac_r:], ac[3, r0 * ac_r:], ac[4, r0 * ac_r:],
                                     ac[5, r0 * ac_r:])
        lb, hb, bb, sb = last[r0:], high[r0:], band[r0:], square[r0:]
        for b in range(nb):
            s = sig[b]
            hi = hp[b] * (hb[b] + s - lb[b])
            hb[b] = hi
            lb[b] = s
            bp = bb[b] + lp[b] * (hi - bb[b])
            bb[b] = bp
            b2 = bp * bp
            g = _max(rise[b] if b2 > sb[b] else fall[b], inv_cnt)
            sq = sb[b] + g * (b2 - sb[b])
            sb[b] = sq
            act[1, b] = _max(math.sqrt(sq) - floor[b], 0.0)
        # linear core: [r; x+] = [[C, D], [A, B]] [x; y; positions] over the block's runs, the terms of each sum
        # in column order (four a pass, to load and store the sums less often)
        for j in range(nx):
            xj = x[j, r0:]
            for b in range(nb):
                v[j, b] = xj[b]
        for q in range(p + nx):
            rq = ry[q]
            e = CDAB[q, 0]
            v0 = v[0]
            for b in range(nb):
                rq[b] = e * v0[b]
            j = 1
            while j + 3 < m:
                e1, e2, e3, e4 = CDAB[q, j], CDAB[q, j + 1], CDAB[q, j + 2], CDAB[q, j + 3]
                v1, v2, v3, v4 = v[j], v[j + 1], v[j + 2], v[j + 3]
                for b in range(nb):
                    rq[b] = (((rq[b] + e1 * v1[b]) + e2 * v2[b]) + e3 * v3[b]) + e4 * v4[b]
                j += 4
            while j < m:
                e = CDAB[q, j]
                vj = v[j]
                for b in range(nb):
                    rq[b] += e * vj[b]
                j += 1
        for j in range(nx):
            xj, rj = x[j, r0:], ry[p + j]
            for b in range(nb):
                xj[b] = rj[b]
        # evaluation
        offset, gm, gw = ev[0, r0 * ev_r:], ev[1, r0 * ev_r:], ev[2, r0 * ev_r:]
        level = threshold[r0:]
        for b in range(nb):
            level[b] = offset[b] + (gm[b] * act[0, b] + gw[b] * act[1, b])
        for j in range(p):
            fj, c1j, c2j = ry[j], c1[j, r0:], c2[j, r0:]
            p1, p2 = ev[3 + j, r0 * ev_r:], ev[3 + p + j, r0 * ev_r:]
            if rule == THRESHOLD_CONFIRM:
                for b in range(nb):
                    f = fj[b]
                    res[r0 + b, j] = f
                    over = abs(f) > level[b]
                    cn = c1j[b] + 1.0 if over else -1.0
                    c1j[b] = cn
                    alarm[r0 + b, j] = over and cn >= p1[b]
            else:
                for b in range(nb):
                    f = fj[b]
                    res[r0 + b, j] = f
                    r = f / level[b]
                    gp = _max(0.0, c1j[b] + r - p1[b])
                    gn = _max(0.0, c2j[b] - r - p1[b])
                    c1j[b] = gp
                    c2j[b] = gn
                    alarm[r0 + b, j] = gp > p2[b] or gn > p2[b]
                    res[r0 + b, p + j] = _max(gp, gn)


@jit
def local_monitor_step(u, alpha, max_step, pmin, pmax, whole, frac, interp, buf, rod, keep, last, envelope,
                       base, gain, need, count, clock, sample_time, res, alarm, threshold):
    """One sample of the local monitor (:class:`fes.fdd.reference.local_monitor.LocalMonitor`) for every run and
    servo: residuals ``res`` (rod sensor - modelled position, rad), thresholds ``threshold`` (rad) and alarms
    ``alarm`` (bool), all (n, k); the states advance in place. The arithmetic of its numpy objects
    (:class:`~fes.fdd.reference.servo.ServoModel`, :class:`~fes.fdd.reference.envelope.CommandActivity`,
    :class:`fes.fdd.ThresholdConfirm`) in their order, so the two paths agree bit for bit.

    ``u`` (n, 2k): the commands, then the rod sensors. Servo models, (n, k) SI: ``alpha``, ``max_step``,
    ``pmin``, ``pmax``, the delay line's ``whole`` samples (int) and ``frac``, ``interp`` whether any
    interpolates; states ``buf`` (L, n, k), the delay line as a ring (the newest sample in row ``clock[1]``),
    and ``rod``. Activity: the decay factor ``keep``, states ``last`` (the last command) and ``envelope``
    (rad/s). Threshold ``base + gain envelope``; ``need`` the samples to confirm, state ``count`` (the samples
    over the threshold, -1 when none). ``clock[0]`` the samples so far: the first starts the servo models at
    rest under the commands and the envelope at 0.
    """
    n, k = rod.shape
    L = buf.shape[0]
    first = clock[0] == 0
    if first:
        for i in range(n):
            for j in range(k):
                c0 = _clip(u[i, j], pmin[i, j], pmax[i, j])
                rod[i, j] = c0
                for q in range(L):
                    buf[q, i, j] = c0
    clock[0] += 1
    head = clock[1]
    new = head + 1 if head + 1 < L else 0  # the ring's row of this sample
    clock[1] = new
    for i in range(n):
        for j in range(k):
            c = u[i, j]
            d = c
            if L > 0:
                w = whole[i, j]
                at = head - w + 1  # the row of the sample w back (w >= 1)
                if at < 0:
                    at += L
                if w > 0:
                    d = buf[at, i, j]
                if interp:  # and the sample before it, the oldest where w is the line's length
                    at_next = head if w == 0 else (at if w >= L else at - 1)
                    if at_next < 0:
                        at_next += L
                    d = d + frac[i, j] * (buf[at_next, i, j] - d)
                buf[new, i, j] = c  # this sample over the oldest, once read
            now = rod[i, j]
            travel = _clip(alpha[i, j] * (d - now), -max_step[i, j], max_step[i, j])
            rod[i, j] = _clip(now + travel, pmin[i, j], pmax[i, j])
            r = u[i, k + j] - now
            rate = 0.0 if first else abs(c - last[i, j]) / sample_time
            last[i, j] = c
            env = _max(rate, envelope[i, j] * keep[i, j])
            envelope[i, j] = env
            thr = base[i, j] + gain[i, j] * env
            over = abs(r) > thr
            cnt = count[i, j] + 1.0 if over else -1.0
            count[i, j] = cnt
            res[i, j] = r
            threshold[i, j] = thr
            alarm[i, j] = over and cnt >= need[i, j]


@jit
def gather_columns(columns, out):
    """``out[:, j] = columns[j]`` for a design's inputs: the bus signals (n,) into ``u`` (n, n_inputs), written
    row by row (``len(columns)`` is known when compiling, so the loop over columns unrolls)."""
    for i in range(out.shape[0]):
        for j in range(len(columns)):
            out[i, j] = columns[j][i]


@jit
def check_rows(res, alarms, est, res_out, alarms_out, est_out, bad):
    """Copy what a design's step returned into float64 ``*_out`` and mark in ``bad`` (n,) the rows with a
    non-finite residual, alarm or estimate or an alarm other than 0 and 1; returns how many rows are bad.

    A column at a time; ``x - x == 0`` is false exactly for NaN and infinities.
    """
    n = res.shape[0]
    for i in range(n):
        bad[i] = False
    for j in range(res.shape[1]):
        for i in range(n):
            r = res[i, j]
            res_out[i, j] = r
            bad[i] |= not (r - r == 0.0)
    for j in range(alarms.shape[1]):
        for i in range(n):
            alarms_out[i, j] = alarms[i, j]
            a = alarms_out[i, j]
            bad[i] |= not ((a == 0.0) | (a == 1.0))
    for j in range(est.shape[1]):
        for i in range(n):
            e = est[i, j]
            est_out[i, j] = e
            bad[i] |= not (e - e == 0.0)
    n_bad = 0
    for i in range(n):
        n_bad += bad[i]
    return n_bad
