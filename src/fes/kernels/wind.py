"""Dryden turbulence compiled: one step of :func:`fes.aircraft.turbulence.dryden_step` as a loop over runs.

The expressions follow :func:`~fes.aircraft.turbulence.dryden_scales`, ``_first_order``, ``_dryden_pair``,
:func:`~fes.aircraft.turbulence.dryden_step` and :func:`~fes.aircraft.turbulence.dryden_output` term by term
and in the same order of operations (``np.interp`` as numpy computes it, :func:`fes.kernels.interp.interp`), so the two paths differ only where
numpy's and the C library's ``exp``, ``expm1`` and ``pow`` round differently in the last bit. Change both
together.
"""

from __future__ import annotations

import math

import numpy as np

from ..aircraft import turbulence as _t
from . import jit
from .interp import interp as _interp

_FT = _t.FT
_FLOOR = _t.ALTITUDE_FLOOR_FT
_SQRT3 = float(_t._SQRT3)
_C2 = 1.0 - _SQRT3
_PI = math.pi
_TABLE_ALT = np.ascontiguousarray(_t._TABLE_ALTITUDE_FT, dtype=float)


@jit(inline=True)
def _phi1(x):
    if abs(x) < 1e-6:
        return 1.0 - x / 2.0 + x * x / 6.0
    return -math.expm1(-x) / x


@jit(inline=True)
def _chi(x):
    if abs(x) < 1e-4:
        return 0.5 - x / 6.0 + x * x / 24.0
    return (x + math.expm1(-x)) / (x * x)


@jit(inline=True)
def _phi1_chi(x):
    """``(_phi1(x), _chi(x))``, the one ``expm1(-x)`` computed once."""
    if abs(x) < 1e-6:
        return 1.0 - x / 2.0 + x * x / 6.0, 0.5 - x / 6.0 + x * x / 24.0
    em = math.expm1(-x)
    if abs(x) < 1e-4:
        return -em / x, 0.5 - x / 6.0 + x * x / 24.0
    return -em / x, (x + em) / (x * x)


@jit(inline=True)
def _band_constants(table_sigma):
    """What the scales of every altitude from 1000 ft up share: ``k**0.4`` and ``k**1.2`` at ``h = 1000 ft``
    (the low-altitude formulas take ``min(h, 1000)``), and the table's sigma at 2000 ft (the high-altitude
    one takes ``max(h, 2000)``); computed once per call by the same expressions."""
    k = 0.177 + 0.000823 * 1000.0
    return k**0.4, k**1.2, _interp(2000.0, _TABLE_ALT, table_sigma)


@jit(inline=True)
def _scales(altitude, w20, table_sigma, band, out):
    """``dryden_scales`` of one altitude (m): out = sigma_u, sigma_v, sigma_w, L_u, L_v, L_w (SI). ``band``:
    :func:`_band_constants`, which serve where ``min(h, 1000)`` is 1000 ft and ``max(h, 2000)`` is 2000 ft."""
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
    out[0] = suv * _FT
    out[1] = suv * _FT
    out[2] = sw * _FT
    out[3] = luv * _FT
    out[4] = luv * _FT
    out[5] = lw * _FT


@jit(inline=True)
def _pair(x1, x2, z, tau, tau_rot, dt, e, out):
    """One exact step of a second-order Dryden filter and its rotational lag (``_dryden_pair`` and ``pair``)."""
    lam = 1.0 / tau
    mu = 1.0 / tau_rot
    a = math.exp(-lam * dt)
    e_mu = math.exp(-mu * dt)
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
    out[0] = a * x1 + g1 * e
    out[1] = a * ld * x1 + a * x2 + g2 * e
    out[2] = phi31 * x1 + phi32 * x2 + e_mu * z + g3 * e


@jit
def dryden_step(u, v, w, p, noise, tas, altitude, dt, wingspan, w20, table_sigma,
                u_new, v_new, w_new, p_new, gust, rates):
    """:func:`fes.aircraft.turbulence.dryden_step` for every run: the filter states after the step and the
    gusts (n, 3) and gust rates (n, 3) of the new state. ``wingspan`` is (1,) or (n,)."""
    n = tas.shape[0]
    sc = np.empty(6)
    tmp = np.empty(3)
    sqrt_dt = math.sqrt(dt)
    band = _band_constants(table_sigma)
    for i in range(n):
        b = wingspan[i] if wingspan.shape[0] > 1 else wingspan[0]
        v_air = max(tas[i], 1.0)
        _scales(altitude[i], w20, table_sigma, band, sc)
        su, sv, sw, lu, lv, lw = sc[0], sc[1], sc[2], sc[3], sc[4], sc[5]
        tau_u, tau_v, tau_w = lu / v_air, lv / v_air, lw / v_air
        tau_p = 4.0 * b / (_PI * v_air)
        tau_q = 4.0 * b / (_PI * v_air)
        tau_r = 3.0 * b / (_PI * v_air)
        a_u = math.exp(-dt / tau_u)
        g_u = math.sqrt(2.0 * tau_u) * (1.0 - a_u)
        a_p = math.exp(-dt / tau_p)
        g_p = math.sqrt(2.0 * tau_p) * (1.0 - a_p)
        un = a_u * u[i] + g_u * (noise[i, 0] / sqrt_dt)
        pn = a_p * p[i] + g_p * (noise[i, 3] / sqrt_dt)
        u_new[i] = un
        p_new[i] = pn
        _pair(v[i, 0], v[i, 1], v[i, 2], tau_v, tau_r, dt, noise[i, 1] / sqrt_dt, tmp)
        v_new[i, 0], v_new[i, 1], v_new[i, 2] = tmp[0], tmp[1], tmp[2]
        y_v = _SQRT3 * tmp[0] + _C2 * tmp[1]
        r_g = sv * (y_v - tmp[2]) / (3.0 * b / _PI)
        _pair(w[i, 0], w[i, 1], w[i, 2], tau_w, tau_q, dt, noise[i, 2] / sqrt_dt, tmp)
        w_new[i, 0], w_new[i, 1], w_new[i, 2] = tmp[0], tmp[1], tmp[2]
        y_w = _SQRT3 * tmp[0] + _C2 * tmp[1]
        q_g = -sw * (y_w - tmp[2]) / (4.0 * b / _PI)
        gust[i, 0] = su * un
        gust[i, 1] = sv * y_v
        gust[i, 2] = sw * y_w
        rates[i, 0] = 1.9 * sw / math.sqrt(lw * b) * pn
        rates[i, 1] = q_g
        rates[i, 2] = r_g
