"""Elementary functions a loop over runs can vectorise: sin and cos, atan2, asin, exp, expm1, log and log1p.

The C library's ``sin``, ``atan2``, ``asin``, ``exp`` and ``log1p`` are calls that LLVM cannot vectorise,
and they cost some 8, 12, 4, 5 and 6 ns each: in RCAM's evaluation of a step (three sin-cos pairs, an atan2
and an asin a run) they were half of the loop's time, in the Dryden filters' step (eight exponentials a run)
a third. Here they are the classical reductions (Cody and Waite's; for the logarithm the exponent taken
from the bits) with the minimax polynomials of fdlibm (Sun's freely distributable libm, 1993, which most C
libraries took up) or, for the exponentials and the logarithm, the Taylor series, written with no branch on
the data: every case is computed and one picked by a select, so that the loops that inline them vectorise.
They are within an ulp or two of the correctly rounded value (``tests/test_perf_elementary.py`` holds them to
the C library's over their domains), and give the same bits in a vector lane as in scalar code.

:func:`exp`, :func:`expm1`, :func:`log` and :func:`log1p` take every double (their limits by selects).
:func:`sincos`, :func:`atan2_fast` and :func:`asin_small` hold on a domain that their caller tests
(:func:`sin_cos_ok`, :func:`atan2_ok`, :func:`asin_ok`): a vectorised loop flags the runs outside it and
evaluates those with :func:`sin_cos`, :func:`atan2` and :func:`asin`, which take the library there and these
functions inside, so that both give the same bits.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from . import jit

#: pi and log(2) to 80 digits
_PI = Fraction("3.1415926535897932384626433832795028841971693993751058209749445923078164062862089986")
_LN2 = Fraction("0.69314718055994530941723212145817656807550013436025525412068000949339362196969471561")


def _split(value: Fraction, bits: int, parts: int) -> tuple[float, ...]:
    """``value`` as a sum of ``parts`` doubles of ``bits`` significant bits each (the last one rounded):
    for a reduction ``x - k * c`` whose products ``k * c_i`` are exact while ``|k| < 2**(53 - bits)``."""
    out = []
    rest = value
    for i in range(parts):
        if i == parts - 1:
            out.append(float(rest))
            break
        e = math.floor(math.log2(rest))
        scale = Fraction(2) ** (bits - 1 - e)
        chunk = Fraction(math.floor(rest * scale)) / scale
        out.append(float(chunk))
        rest -= chunk
    return tuple(out)


_PIO2_1, _PIO2_2, _PIO2_3 = _split(_PI / 2, 33, 3)
_INV_PIO2 = float(2 / _PI)
_PI_HI = float(_PI)
_PI_LO = float(_PI - Fraction(_PI_HI))
#: the largest |x| for :func:`sincos`: ``k = round(x / (pi/2))`` stays below 2**20, so ``k * _PIO2_1`` is exact
SIN_COS_LIMIT = 1.0e5
#: the largest |x| for :func:`asin_small`
ASIN_LIMIT = 0.5
#: log 2 in two parts, ``k * _LN2_HI`` exact for ``|k| < 2**11`` (every k of a normal double's exponent)
_LN2_HI, _LN2_LO = _split(_LN2, 42, 2)
_INV_LN2 = float(1 / _LN2)
#: below it exp is flushed to 0.0 (the C library's gives subnormals down to -745), above it inf; expm1 is
#: -1.0 below -40 (exactly, rounded)
EXP_LOW, EXP_HIGH, EXPM1_LOW = -708.0, 709.0, -40.0
#: 1/k! for k = 2 .. 14: expm1(r) = r + r^2 (1/2! + r (1/3! + ...)) on |r| <= log(2)/2, where the first
#: omitted term, r^15/15!, is below 3e-19 of r
_F2, _F3, _F4, _F5, _F6, _F7, _F8, _F9, _F10, _F11, _F12, _F13, _F14 = (
    float(Fraction(1, math.factorial(k))) for k in range(2, 15))
#: 2/(2m+1) for m = 1 .. 10: log(1+f) = 2 atanh(s), s = f/(2+f), = 2s + s R(s^2), R(z) = sum 2 z^m/(2m+1);
#: |s| <= 3 - 2 sqrt(2) = 0.172 for 1+f in [sqrt(2)/2, sqrt(2)), where the first omitted term is below 1e-17
#: of the result
_L1, _L2, _L3, _L4, _L5, _L6, _L7, _L8, _L9, _L10 = (float(Fraction(2, 2 * m + 1)) for m in range(1, 11))
_SQRT2 = math.sqrt(2.0)
_MANTISSA, _ONE_BITS = (1 << 52) - 1, 0x3FF0000000000000

# fdlibm's minimax coefficients: sin and cos on [-pi/4, pi/4] (error below 2**-58), atan on [-7/16, 7/16]
# (below 2**-57), asin's rational approximation on [-1/2, 1/2]
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
_AT = (3.33333333333329318027e-01, -1.99999999998764832476e-01, 1.42857142725034663711e-01,
       -1.11111104054623557880e-01, 9.09088713343650656196e-02, -7.69187620504482999495e-02,
       6.66107313738753120669e-02, -5.83357013379057348645e-02, 4.97687799461593236017e-02,
       -3.65315727442169155270e-02, 1.62858201153657823623e-02)  # fmt: skip
_AT0, _AT1, _AT2, _AT3, _AT4, _AT5, _AT6, _AT7, _AT8, _AT9, _AT10 = _AT
#: atan at the reduction's breakpoints 1/2, 1, 3/2 and infinity, as hi + lo
_ATAN_HI = (4.63647609000806093515e-01, 7.85398163397448278999e-01, 9.82793723247329054082e-01,
            1.57079632679489655800e+00)  # fmt: skip
_ATAN_LO = (2.26987774529616870924e-17, 3.06161699786838301793e-17, 1.39033110312309984516e-17,
            6.12323399573676603587e-17)  # fmt: skip
_AH0, _AH1, _AH2, _AH3 = _ATAN_HI
_AL0, _AL1, _AL2, _AL3 = _ATAN_LO
_PS0, _PS1, _PS2 = 1.66666666666666657415e-01, -3.25565818622400915405e-01, 2.01212532134862925881e-01
_PS3, _PS4, _PS5 = -4.00555345006794114027e-02, 7.91534994289814532176e-04, 3.47933107596021167570e-05
_QS1, _QS2 = -2.40339491173441421878e+00, 2.02094576023350569471e+00
_QS3, _QS4 = -6.88283971605453293030e-01, 7.70381505559019352791e-02


@jit(inline=True)
def sincos(x):
    """``(sin x, cos x)`` for ``|x| <= SIN_COS_LIMIT``: ``x = k pi/2 + r`` (Cody and Waite's reduction with
    pi/2 in three parts), the polynomials on ``|r| <= pi/4``, the quadrant ``k mod 4`` by selects."""
    k = math.floor(x * _INV_PIO2 + 0.5)
    r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_3
    z = r * r
    s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    s = s if z != 0.0 else r  # sin(-0) = -0 (r + (-0) z S1 would be +0)
    hz = 0.5 * z
    w = 1.0 - hz  # cos r = w + the rest, w's rounding error recovered by ((1 - w) - hz)
    c = w + (((1.0 - w) - hz) + z * (z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))))
    q = k - 4.0 * math.floor(0.25 * k)  # 0, 1, 2 or 3
    sin = s if q == 0.0 else (c if q == 1.0 else (-s if q == 2.0 else -c))
    cos = c if q == 0.0 else (-s if q == 1.0 else (-c if q == 2.0 else s))
    return sin, cos


@jit(inline=True)
def sin_cos_ok(x):
    """Whether :func:`sincos` holds at ``x`` (False for NaN)."""
    return abs(x) <= SIN_COS_LIMIT


@jit(inline=True)
def sin_cos(x):
    """:func:`sincos` where it holds, else the library's (the same bits as a vectorised loop's fallback)."""
    if sin_cos_ok(x):
        return sincos(x)
    return math.sin(x), math.cos(x)


@jit(inline=True)
def atan_positive(t):
    """``atan t`` for ``t >= 0`` (or +inf): fdlibm's reduction to ``|t'| <= 7/16`` about 1/2, 1, 3/2 or
    infinity, the breakpoint's constants picked by selects and one division."""
    i1, i2, i3, i4 = t >= 0.4375, t >= 0.6875, t >= 1.1875, t >= 2.4375
    # t' = (a t + b) / (c t + d): t, (2t - 1) / (t + 2), (t - 1) / (t + 1), (t - 1.5) / (1.5 t + 1), -1 / t
    a = 1.0 if i3 else (1.0 if i2 else (2.0 if i1 else 1.0))
    b = -1.5 if i3 else (-1.0 if i2 else (-1.0 if i1 else 0.0))
    c = 1.5 if i3 else (1.0 if i2 else (1.0 if i1 else 0.0))
    d = 1.0 if i3 else (1.0 if i2 else (2.0 if i1 else 1.0))
    hi = _AH3 if i4 else (_AH2 if i3 else (_AH1 if i2 else (_AH0 if i1 else 0.0)))
    lo = _AL3 if i4 else (_AL2 if i3 else (_AL1 if i2 else (_AL0 if i1 else 0.0)))
    num = -1.0 if i4 else a * t + b
    den = t if i4 else c * t + d
    tr = num / den
    z = tr * tr
    w = z * z
    s1 = z * (_AT0 + w * (_AT2 + w * (_AT4 + w * (_AT6 + w * (_AT8 + w * _AT10)))))
    s2 = w * (_AT1 + w * (_AT3 + w * (_AT5 + w * (_AT7 + w * _AT9))))
    return hi - ((tr * (s1 + s2) - lo) - tr)


@jit(inline=True)
def atan2_fast(y, x):
    """``atan2(y, x)`` for finite ``x, y`` not both zero: ``atan(|y / x|)``, then the quadrant."""
    z = atan_positive(abs(y / x))
    r = z if x > 0.0 else _PI_HI - (z - _PI_LO)
    return math.copysign(r, y)


@jit(inline=True)
def atan2_ok(y, x):
    """Whether :func:`atan2_fast` holds at ``y, x``: both finite, not both zero (False for a NaN); ``&`` and
    ``|``, not ``and`` and ``or``, which would branch."""
    ax, ay = abs(x), abs(y)
    return ((ax > 0.0) | (ay > 0.0)) & (ax < math.inf) & (ay < math.inf)


@jit(inline=True)
def atan2(y, x):
    """:func:`atan2_fast` where it holds, else the library's."""
    if atan2_ok(y, x):
        return atan2_fast(y, x)
    return math.atan2(y, x)


@jit(inline=True)
def asin_small(x):
    """``asin x`` for ``|x| <= 1/2``: ``x + x R(x^2)``, R fdlibm's rational approximation."""
    t = x * x
    p = t * (_PS0 + t * (_PS1 + t * (_PS2 + t * (_PS3 + t * (_PS4 + t * _PS5)))))
    q = 1.0 + t * (_QS1 + t * (_QS2 + t * (_QS3 + t * _QS4)))
    return x + x * (p / q)


@jit(inline=True)
def asin_ok(x):
    """Whether :func:`asin_small` holds at ``x`` (False for NaN)."""
    return abs(x) <= ASIN_LIMIT


@jit(inline=True)
def asin(x):
    """:func:`asin_small` where it holds, else the library's."""
    if asin_ok(x):
        return asin_small(x)
    return math.asin(x)


@jit(inline=True)
def _expm1_reduced(x):
    """``(expm1 r, 2**k)`` for ``x = k log 2 + r``, ``|r| <= log(2)/2``, k clamped to the normal exponents
    (a NaN gives NaN through r)."""
    k = min(max(math.floor(x * _INV_LN2 + 0.5), -1022.0), 1023.0)
    r = (x - k * _LN2_HI) - k * _LN2_LO
    q = _F8 + r * (_F9 + r * (_F10 + r * (_F11 + r * (_F12 + r * (_F13 + r * _F14)))))
    em = r + r * r * (_F2 + r * (_F3 + r * (_F4 + r * (_F5 + r * (_F6 + r * (_F7 + r * q))))))
    return em, np.int64((np.int64(k) + 1023) << 52).view(np.float64)  # 2**k from its bits


@jit(inline=True)
def exp(x):
    """``exp x``: 0.0 below :data:`EXP_LOW`, inf above :data:`EXP_HIGH`, NaN for NaN."""
    em, scale = _expm1_reduced(x)
    y = (1.0 + em) * scale
    return 0.0 if x < EXP_LOW else (math.inf if x > EXP_HIGH else y)


@jit(inline=True)
def expm1(x):
    """``exp x - 1``, to an ulp or two also where it is small: ``2**k expm1(r) + (2**k - 1)``, which is
    ``expm1(r)`` itself for ``|x| <= log(2)/2``; -1.0 below :data:`EXPM1_LOW`, inf above :data:`EXP_HIGH`."""
    em, scale = _expm1_reduced(x)
    y = scale * em + (scale - 1.0) if x != 0.0 else x  # expm1(-0) = -0
    return -1.0 if x < EXPM1_LOW else (math.inf if x > EXP_HIGH else y)


@jit(inline=True)
def _log_parts(u, c):
    """``log(u) + c`` for a normal ``u > 0`` and a small correction ``c``: ``u = 2**k (1 + f)``, ``1 + f`` in
    [sqrt(2)/2, sqrt(2)), k and f from the bits; ``log(1 + f) = f - (f^2/2 - s (f^2/2 + R(s^2)))``."""
    bits = np.float64(u).view(np.int64)
    m = np.int64((bits & _MANTISSA) | _ONE_BITS).view(np.float64)  # in [1, 2)
    k = np.float64((bits >> 52) - 1023)
    big = m > _SQRT2
    m = 0.5 * m if big else m
    k = k + 1.0 if big else k
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    r = z * (_L1 + z * (_L2 + z * (_L3 + z * (_L4 + z * (_L5 + z * (_L6 + z * (_L7 + z * (_L8 + z * (_L9
                                                                                                + z * _L10)))))))))
    hfsq = 0.5 * f * f
    return k * _LN2_HI + ((f - (hfsq - s * (hfsq + r))) + (k * _LN2_LO + c))


@jit(inline=True)
def log1p(x):
    """``log(1 + x)``, to an ulp or two also where x is small: ``u = 1 + x`` rounded, its logarithm, and the
    rounding's ``(x - (u - 1)) / u``; -inf at -1, NaN below, inf and NaN as they come."""
    u = 1.0 + x
    y = _log_parts(u, (x - (u - 1.0)) / u)
    y = y if x < math.inf else x  # inf stays, NaN fails every test below and stays too
    y = y if x != 0.0 else x  # log1p(-0) = -0
    return math.nan if x < -1.0 else (-math.inf if x == -1.0 else (y if x == x else x))


@jit(inline=True)
def log(x):
    """``log x`` for a normal ``x > 0``; -inf at 0, NaN below, inf and NaN as they come; a subnormal ``x``
    (below 2.2e-308) gives a wrong value (RCAM's uses take ratios near 1)."""
    y = _log_parts(x, 0.0)
    y = y if x < math.inf else x
    return math.nan if x < 0.0 else (-math.inf if x == 0.0 else (y if x == x else x))
