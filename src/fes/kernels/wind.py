"""Dryden turbulence compiled: one step of :func:`fes.aircraft.turbulence.dryden_step` as a loop over runs.

The expressions follow :func:`~fes.aircraft.turbulence.dryden_scales`, ``_first_order``, ``_dryden_pair``,
:func:`~fes.aircraft.turbulence.dryden_step` and :func:`~fes.aircraft.turbulence.dryden_output` term by term
and in the same order of operations (``np.interp`` as numpy computes it, :func:`fes.kernels.interp.interp`),
so the two paths differ only where numpy's ``exp``, ``expm1`` and ``pow`` and the kernel's
(:mod:`.elementary`'s exponentials, the C library's ``pow``) round differently in the last bit. Change both
together.
"""

from __future__ import annotations

import math

import numpy as np

from ..aircraft import turbulence as _t
from . import elementary as _el
from . import jit, row_length
from .interp import interp as _interp

_FT = _t.FT
_FLOOR = _t.ALTITUDE_FLOOR_FT
_SQRT3 = float(_t._SQRT3)
_C2 = 1.0 - _SQRT3
_PI = math.pi
_TABLE_ALT = np.ascontiguousarray(_t._TABLE_ALTITUDE_FT, dtype=float)
_row_length = jit(inline=True)(row_length)


@jit(inline=True)
def _phi1_chi(x):
    """``(1 - exp(-x)) / x`` and ``(x - 1 + exp(-x)) / x^2`` (``_phi1`` and ``_chi``), the one ``expm1(-x)``
    computed once, their series near 0 picked by selects, not branches (the loop over runs vectorises)."""
    em = _el.expm1(-x)
    ax = abs(x)
    p1 = 1.0 - x / 2.0 + x * x / 6.0 if ax < 1e-6 else -em / x
    ch = 0.5 - x / 6.0 + x * x / 24.0 if ax < 1e-4 else (x + em) / (x * x)
    return p1, ch


@jit(inline=True)
def _band_constants(table_sigma):
    """What the scales of every altitude from 1000 ft up share: ``k**0.4`` and ``k**1.2`` at ``h = 1000 ft``
    (the low-altitude formulas take ``min(h, 1000)``), and the table's sigma at 2000 ft (the high-altitude
    one takes ``max(h, 2000)``); computed once per call by the same expressions."""
    k = 0.177 + 0.000823 * 1000.0
    return k**0.4, k**1.2, _interp(2000.0, _TABLE_ALT, table_sigma)


@jit(inline=True)
def _scales(altitude, w20, table_sigma, band, out, i):
    """``dryden_scales`` of one altitude (m): column ``i`` of ``out`` (6, n) = sigma_u, sigma_v, sigma_w, L_u,
    L_v, L_w (SI). ``band``: :func:`_band_constants`, which serve where ``min(h, 1000)`` is 1000 ft and
    ``max(h, 2000)`` is 2000 ft."""
    h = max(altitude / _FT, _FLOOR)
    hl = min(h, 1000.0)
    if hl == 1000.0:
        k04, k12 = band[0], band[1]
    else:
        k = 0.177 + 0.000823 * hl
        k04, k12 = k**0.4, k**1.2
    sw_lo = 0.1 * w20 / _FT
    suv_lo = sw_lo / k04
    luv_lo = hl / k12
    lw_lo = hl
    hh = max(h, 2000.0)
    s_hi = band[2] if hh == 2000.0 else _interp(hh, _TABLE_ALT, table_sigma)
    l_hi = 1750.0
    blend = min(max((h - 1000.0) / 1000.0, 0.0), 1.0)
    if h <= 1000.0:
        suv, sw, luv, lw = suv_lo, sw_lo, luv_lo, lw_lo
    elif h >= 2000.0:
        suv, sw, luv, lw = s_hi, s_hi, l_hi, l_hi
    else:
        suv = suv_lo + (s_hi - suv_lo) * blend
        sw = sw_lo + (s_hi - sw_lo) * blend
        luv = luv_lo + (l_hi - luv_lo) * blend
        lw = lw_lo + (l_hi - lw_lo) * blend
    out[0, i] = suv * _FT
    out[1, i] = suv * _FT
    out[2, i] = sw * _FT
    out[3, i] = luv * _FT
    out[4, i] = luv * _FT
    out[5, i] = lw * _FT


@jit(inline=True)
def _pair(x1, x2, z, tau, tau_rot, dt, e):
    """One exact step of a second-order Dryden filter and its rotational lag (``_dryden_pair`` and ``pair``):
    the new ``x1, x2, z``."""
    lam = 1.0 / tau
    mu = 1.0 / tau_rot
    a = _el.exp(-lam * dt)
    e_mu = _el.exp(-mu * dt)
    ld = lam * dt
    d = (mu - lam) * dt
    p1, ch = _phi1_chi(d)
    i0 = a * dt * p1
    i1 = a * dt * dt * ch
    rt = math.sqrt(tau)
    g1 = rt * (1.0 - a)
    g2 = rt * (1.0 - a * (1.0 + ld))
    phi31 = mu * (_SQRT3 * i0 + _C2 * lam * i1)
    phi32 = mu * _C2 * i0
    j = 1.0 - e_mu
    g3 = rt * (_SQRT3 * (j - mu * i0) + _C2 * (j - mu * i0 - mu * lam * i1))
    return a * x1 + g1 * e, a * ld * x1 + a * x2 + g2 * e, phi31 * x1 + phi32 * x2 + e_mu * z + g3 * e


@jit
def dryden_step(u, v, w, p, noise, tas, altitude, dt, wingspan, w20, table_sigma,
                u_new, v_new, w_new, p_new, gust, rates, quiet, gust_held, rates_held):
    """:func:`fes.aircraft.turbulence.dryden_step` for every run: the filter states after the step and the
    gusts (n, 3) and gust rates (n, 3) of the new state. ``wingspan`` is (1,) or (n,). The runs where ``quiet``
    (n,) or (0,) is true keep their states as they were and the gusts ``gust_held`` and rates ``rates_held``
    (n, 3) (a nominal run flies in still air: :meth:`fes.aircraft.turbulence.WindBlock.update`).

    The filters run in a loop that vectorises (:func:`_filters`): the exponentials :mod:`.elementary`'s, the
    run index innermost (the states, noise and scales transposed into rows first, the results back after);
    the scales of each run's altitude (branches and a table look-up) in a loop of their own."""
    n = tas.shape[0]
    m = _row_length(n, 8)  # rows a multiple of 4 KiB apart would share the level-1 cache's sets
    rows = np.empty((18, m))  # inputs: u, v (3), w (3), p, noise (4); the scales (6)
    for i in range(n):
        rows[0, i], rows[7, i] = u[i], p[i]
        for j in range(3):
            rows[1 + j, i], rows[4 + j, i] = v[i, j], w[i, j]
        for j in range(4):
            rows[8 + j, i] = noise[i, j]
    band = _band_constants(table_sigma)
    scales = rows[12:]
    for i in range(n):
        _scales(altitude[i], w20, table_sigma, band, scales, i)
    out = np.empty((14, m))  # u, v (3), w (3), p, gust (3), rates (3)
    b = np.empty(n)
    for i in range(n):
        b[i] = wingspan[i] if wingspan.shape[0] > 1 else wingspan[0]
        out[0, i] = max(tas[i], 1.0)  # the airspeed, until the filters overwrite the row
    _filters(n, rows, b, dt, out)
    for i in range(n):
        u_new[i], p_new[i] = out[0, i], out[7, i]
        for j in range(3):
            v_new[i, j], w_new[i, j] = out[1 + j, i], out[4 + j, i]
            gust[i, j], rates[i, j] = out[8 + j, i], out[11 + j, i]
    for i in range(quiet.shape[0]):
        if quiet[i]:
            u_new[i], p_new[i] = u[i], p[i]
            for j in range(3):
                v_new[i, j], w_new[i, j] = v[i, j], w[i, j]
                gust[i, j], rates[i, j] = gust_held[i, j], rates_held[i, j]


@jit
def _filters(n, rows, span, dt, out):
    """The loop of :func:`dryden_step` over runs that vectorises: ``rows`` (18, n) its inputs, ``span`` (n,)
    the wingspans, ``out`` (14, n) its results (row 0 the airspeed, max(tas, 1), on the way in)."""
    u_, v0_, v1_, v2_, w0_, w1_, w2_, p_ = rows[0], rows[1], rows[2], rows[3], rows[4], rows[5], rows[6], rows[7]
    n0_, n1_, n2_, n3_ = rows[8], rows[9], rows[10], rows[11]
    su_, sv_, sw_, lu_, lv_, lw_ = rows[12], rows[13], rows[14], rows[15], rows[16], rows[17]
    o_u, o_v0, o_v1, o_v2, o_w0, o_w1, o_w2, o_p = out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]
    o_gu, o_gv, o_gw, o_rp, o_rq, o_rr = out[8], out[9], out[10], out[11], out[12], out[13]
    sqrt_dt = math.sqrt(dt)
    for i in range(n):
        b = span[i]
        v_air = o_u[i]
        su, sv, sw, lu, lv, lw = su_[i], sv_[i], sw_[i], lu_[i], lv_[i], lw_[i]
        tau_u, tau_v, tau_w = lu / v_air, lv / v_air, lw / v_air
        tau_p = 4.0 * b / (_PI * v_air)
        tau_q = 4.0 * b / (_PI * v_air)
        tau_r = 3.0 * b / (_PI * v_air)
        a_u = _el.exp(-dt / tau_u)
        g_u = math.sqrt(2.0 * tau_u) * (1.0 - a_u)
        a_p = _el.exp(-dt / tau_p)
        g_p = math.sqrt(2.0 * tau_p) * (1.0 - a_p)
        un = a_u * u_[i] + g_u * (n0_[i] / sqrt_dt)
        pn = a_p * p_[i] + g_p * (n3_[i] / sqrt_dt)
        v0, v1, v2 = _pair(v0_[i], v1_[i], v2_[i], tau_v, tau_r, dt, n1_[i] / sqrt_dt)
        y_v = _SQRT3 * v0 + _C2 * v1
        r_g = sv * (y_v - v2) / (3.0 * b / _PI)
        w0, w1, w2 = _pair(w0_[i], w1_[i], w2_[i], tau_w, tau_q, dt, n2_[i] / sqrt_dt)
        y_w = _SQRT3 * w0 + _C2 * w1
        q_g = -sw * (y_w - w2) / (4.0 * b / _PI)
        o_u[i], o_p[i] = un, pn
        o_v0[i], o_v1[i], o_v2[i] = v0, v1, v2
        o_w0[i], o_w1[i], o_w2[i] = w0, w1, w2
        o_gu[i], o_gv[i], o_gw[i] = su * un, sv * y_v, sw * y_w
        o_rp[i], o_rq[i], o_rr[i] = 1.9 * sw / math.sqrt(lw * b) * pn, q_g, r_g
