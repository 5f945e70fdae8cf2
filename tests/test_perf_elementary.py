"""The vectorisable elementary functions of fes.kernels.elementary against the C library's."""

import math

import numpy as np
import pytest

pytest.importorskip("numba")

import numba  # noqa: E402

from fes.kernels import elementary as el  # noqa: E402

_J = numba.njit(error_model="numpy")


@_J
def _sincos_loop(x, s, c):
    for i in range(x.shape[0]):
        s[i], c[i] = el.sincos(x[i])


@_J
def _atan2_loop(y, x, out):
    for i in range(x.shape[0]):
        out[i] = el.atan2_fast(y[i], x[i])


@_J
def _asin_loop(x, out):
    for i in range(x.shape[0]):
        out[i] = el.asin_small(x[i])


@_J
def _exp_loop(x, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = el.exp(x[i]), el.expm1(x[i])


@_J
def _library_exp(x, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = math.exp(x[i]), math.expm1(x[i])


@_J
def _log_loop(x, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = el.log1p(x[i]), el.log(x[i])


@_J
def _library_log(x, out):
    for i in range(x.shape[0]):
        out[0, i] = math.log1p(x[i]) if x[i] > -1.0 else (-math.inf if x[i] == -1.0 else math.nan)
        out[1, i] = math.log(x[i]) if x[i] > 0.0 else (-math.inf if x[i] == 0.0 else math.nan)


@_J
def _library(x, y, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = math.sin(x[i]), math.cos(x[i])
        out[2, i], out[3, i] = math.atan2(y[i], x[i]), math.asin(min(max(y[i], -1.0), 1.0))


@_J
def _one_by_one(x, y, out):
    """The wrappers that take the library outside the domains, one value at a time."""
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = el.sin_cos(x[i])
        out[2, i], out[3, i] = el.atan2(y[i], x[i]), el.asin(min(max(y[i], -1.0), 1.0))


def _ulps(got, want):
    return float(np.max(np.abs(got - want) / np.spacing(np.abs(want)).clip(min=np.finfo(float).tiny)))


def _library_values(x, y):
    out = np.empty((4, x.size))
    _library(x, y, out)
    return out


@pytest.mark.parametrize("span, ulps", [(1.0, 1.0), (4.0, 1.0), (100.0, 1.0), (el.SIN_COS_LIMIT, 2.0)])
def test_sincos_is_within_an_ulp_or_two_of_the_library(span, ulps):
    x = np.random.default_rng(1).uniform(-span, span, 200_000)
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_loop(x, s, c)
    ref = _library_values(x, x)
    assert _ulps(s, ref[0]) <= ulps and _ulps(c, ref[1]) <= ulps
    # the quadrants' edges and signed zero
    edges = np.array([-0.0, 0.0, math.pi / 4, math.pi / 2, math.pi, -math.pi, 1.5 * math.pi, 2 * math.pi])
    s, c = np.empty_like(edges), np.empty_like(edges)
    _sincos_loop(edges, s, c)
    ref = _library_values(edges, edges)
    np.testing.assert_allclose(s, ref[0], rtol=0, atol=3e-16)
    np.testing.assert_allclose(c, ref[1], rtol=0, atol=3e-16)
    assert math.copysign(1.0, s[0]) == -1.0 and s[1] == 0.0 and c[0] == c[1] == 1.0


@pytest.mark.parametrize("scale", [1e-9, 0.1, 1.0, 10.0, 1e9])
def test_atan2_is_within_an_ulp_of_the_library_in_every_quadrant(scale):
    rng = np.random.default_rng(2)
    y, x = rng.normal(0.0, scale, 200_000), rng.normal(0.0, 1.0, 200_000)
    got = np.empty_like(x)
    _atan2_loop(y, x, got)
    assert _ulps(got, _library_values(x, y)[2]) <= 1.0
    # the axes and signed zeros, as the library gives them
    y = np.array([0.0, -0.0, 0.0, -0.0, 1.0, -1.0, 1.0, -1.0, 3.0, -2.0])
    x = np.array([1.0, 1.0, -1.0, -1.0, 0.0, 0.0, -0.0, -0.0, 3.0, -2.0])
    got = np.empty_like(x)
    _atan2_loop(y, x, got)
    want = _library_values(x, y)[2]
    np.testing.assert_allclose(got, want, rtol=2.3e-16, atol=0)
    np.testing.assert_array_equal(np.signbit(got), np.signbit(want))


def test_asin_is_within_an_ulp_of_the_library():
    x = np.random.default_rng(3).uniform(-el.ASIN_LIMIT, el.ASIN_LIMIT, 200_000)
    got = np.empty_like(x)
    _asin_loop(x, got)
    assert _ulps(got, _library_values(x, x)[3]) <= 1.0


def test_outside_their_domains_the_wrappers_give_the_library_and_inside_the_fast_bits():
    x = np.array([0.3, -2.0, 2e5, -1e6, np.inf, np.nan, 0.0, 0.0, -0.0])
    y = np.array([0.2, 0.7, -0.9, 0.3, 1.0, 0.5, 0.0, -0.0, np.inf])
    out = np.empty((4, x.size))
    _one_by_one(x, y, out)
    ref = _library_values(x, y)
    outside_sc = ~(np.abs(x) <= el.SIN_COS_LIMIT)
    outside_at = ~(((np.abs(x) > 0) | (np.abs(y) > 0)) & np.isfinite(x) & np.isfinite(y))
    outside_as = ~(np.abs(np.clip(y, -1, 1)) <= el.ASIN_LIMIT)
    for row, outside in ((0, outside_sc), (1, outside_sc), (2, outside_at), (3, outside_as)):
        np.testing.assert_array_equal(out[row, outside], ref[row, outside])
    s, c, a, b = (np.empty(x.size) for _ in range(4))
    _sincos_loop(x, s, c)
    _atan2_loop(y, x, a)
    _asin_loop(np.clip(y, -1, 1), b)
    np.testing.assert_array_equal(out[0, ~outside_sc], s[~outside_sc])
    np.testing.assert_array_equal(out[2, ~outside_at], a[~outside_at])
    np.testing.assert_array_equal(out[3, ~outside_as], b[~outside_as])


def test_a_vector_lane_gives_the_bits_of_scalar_code():
    """The loops above vectorise; one value at a time (the wrappers, inside the domains) is scalar code."""
    rng = np.random.default_rng(4)
    x, y = rng.uniform(-3.0, 3.0, 1001), rng.uniform(-0.5, 0.5, 1001)
    one = np.empty((4, x.size))
    _one_by_one(x, y, one)
    s, c, a, b = (np.empty(x.size) for _ in range(4))
    _sincos_loop(x, s, c)
    _atan2_loop(y, x, a)
    _asin_loop(y, b)
    np.testing.assert_array_equal(one, np.stack([s, c, a, b]))


@pytest.mark.parametrize("span", [1e-9, 0.3, 5.0, 700.0])
def test_exp_and_expm1_are_within_an_ulp_or_two_of_the_library(span):
    x = np.random.default_rng(5).uniform(-span, span, 200_000)
    got, want = np.empty((2, x.size)), np.empty((2, x.size))
    _exp_loop(x, got)
    _library_exp(x, want)
    assert _ulps(got[0], want[0]) <= 1.0
    assert _ulps(got[1], want[1]) <= 2.0  # expm1 relative to itself, where it is small too


def test_exp_and_expm1_at_their_limits():
    x = np.array([-np.inf, -800.0, el.EXP_LOW - 1.0, -50.0, -0.0, 0.0, 700.0, el.EXP_HIGH + 0.5, np.inf, np.nan])
    got = np.empty((2, x.size))
    _exp_loop(x, got)
    np.testing.assert_array_equal(got[0, :3], 0.0)  # flushed to zero below EXP_LOW
    np.testing.assert_array_equal(got[1, :4], -1.0)
    np.testing.assert_array_equal(got[:, 4:6], [[1.0, 1.0], [-0.0, 0.0]])
    assert np.signbit(got[1, 4]) and not np.signbit(got[1, 5])
    assert got[0, 6] == pytest.approx(math.exp(700.0), rel=3e-16)
    np.testing.assert_array_equal(got[:, 7:9], np.inf)
    assert np.isnan(got[:, 9]).all()


@pytest.mark.parametrize("low, high", [(-1e-9, 1e-9), (-0.3, 0.3), (0.0, 1.0), (0.5, 2.0), (-0.999, 10.0)])
def test_log1p_and_log_are_within_an_ulp_of_the_library(low, high):
    x = np.random.default_rng(6).uniform(low, high, 200_000)
    got, want = np.empty((2, x.size)), np.empty((2, x.size))
    _log_loop(x, got)
    _library_log(x, want)
    assert _ulps(got[0], want[0]) <= 1.0
    positive = x > 0
    assert _ulps(got[1, positive], want[1, positive]) <= 1.0
    wide = np.exp(np.random.default_rng(7).uniform(-700.0, 700.0, 100_000))  # every exponent of a normal double
    got, want = np.empty((2, wide.size)), np.empty((2, wide.size))
    _log_loop(wide, got)
    _library_log(wide, want)
    assert _ulps(got, want) <= 1.0


def test_log1p_and_log_at_their_limits():
    x = np.array([-2.0, -1.0, -0.0, 0.0, 1.0, np.inf, np.nan])
    got, want = np.empty((2, x.size)), np.empty((2, x.size))
    _log_loop(x, got)
    _library_log(x, want)
    np.testing.assert_array_equal(got, want)
    assert np.signbit(got[0, 2]) and not np.signbit(got[0, 3])  # log1p(-0) = -0
