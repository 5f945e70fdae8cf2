"""Residual evaluation rules against their definitions, computed independently (analytic or scalar loops)."""

import numpy as np
import pytest

from fes.fdd import AdaptiveThreshold, Cusum, Latch, ThresholdConfirm

TS = 0.01


def scalar_confirm(r, thr, tc, ts):
    """Reference: alarm at k when r[k0..k] all exceed thr and (k - k0) ts >= tc (a loop over one channel)."""
    out, start = [], None
    for k, x in enumerate(r):
        if abs(x) > thr:
            start = k if start is None else start
            out.append((k - start) * ts >= tc - 1e-12)
        else:
            start = None
            out.append(False)
    return np.array(out)


def test_threshold_with_confirmation_matches_its_definition():
    rng = np.random.default_rng(1)
    r = rng.normal(0, 1, (4, 500, 2))  # runs, samples, channels
    thr = np.array([0.5, 1.0, 1.5, 0.8])  # per run
    tc = 0.03
    rule = ThresholdConfirm(thr, tc, TS)
    rule.reset(4, 2)
    got = np.stack([rule.step(r[:, k]) for k in range(r.shape[1])], axis=1)
    for i in range(4):
        for c in range(2):
            np.testing.assert_array_equal(got[i, :, c], scalar_confirm(r[i, :, c], thr[i], tc, TS))


def test_confirmation_time_delays_a_step_by_exactly_that_time():
    r = np.zeros((1, 100, 1))
    r[:, 20:] = 1.0  # exceedance from sample 20 (t = 0.2 s)
    for tc, first in ((0.0, 20), (0.05, 25), (0.049, 25), (0.051, 26)):
        rule = ThresholdConfirm(0.5, tc, TS)
        rule.reset(1, 1)
        a = np.array([rule.step(r[:, k])[0, 0] for k in range(100)])
        assert np.argmax(a) == first, tc


def test_threshold_confirm_resets_its_count_when_the_residual_drops():
    r = np.array([1, 1, 0, 1, 1, 1, 0], dtype=float)[None, :, None]
    rule = ThresholdConfirm(0.5, 2 * TS, TS)
    rule.reset(1, 1)
    a = [bool(rule.step(r[:, k])[0, 0]) for k in range(r.shape[1])]
    assert a == [False, False, False, False, False, True, False]


def test_cusum_on_a_constant_change_alarms_when_the_sum_crosses():
    # g_k = k (c - drift) for a constant residual c > drift: the first k with k (c - d) > h.
    c, d, h = 0.3, 0.1, 1.0
    cus = Cusum(d, h)
    cus.reset(2, 1)
    first = None
    for k in range(1, 20):
        a = cus.step(np.array([[c], [-c]]))
        if first is None and a[0, 0]:
            first = k
            assert a[1, 0]  # the two-sided sum sees the negative change at the same sample
    assert first == int(np.floor(h / (c - d))) + 1
    np.testing.assert_allclose(cus.g_plus[0, 0], 19 * (c - d))
    np.testing.assert_allclose(cus.statistic[:, 0], [19 * (c - d)] * 2)


def test_cusum_stays_at_zero_below_the_drift_and_one_sided_ignores_negative():
    cus = Cusum(0.5, 1.0, one_sided=True)
    cus.reset(1, 1)
    for x in (0.2, -3.0, 0.4, -0.1):
        assert not cus.step(np.array([[x]]))[0, 0]
    assert cus.g_plus[0, 0] == 0.0


def test_cusum_reset_on_alarm_restarts_the_sum():
    cus = Cusum(0.0, 0.95, reset_on_alarm=True)
    cus.reset(1, 1)
    a = [bool(cus.step(np.array([[0.5]]))[0, 0]) for _ in range(6)]
    assert a == [False, True, False, True, False, True]


def test_adaptive_threshold_follows_the_exact_lowpass_of_the_activity():
    tau, base, gain = 0.5, 0.1, 2.0
    rule = AdaptiveThreshold(base, gain, tau, TS)
    rule.reset(1, 1)
    act = np.ones(300)
    act[0] = 0.0  # the level starts at |activity_0| = 0, then steps to 1
    thresholds = []
    for k in range(300):
        rule.step(np.zeros((1, 1)), np.array([[act[k]]]))
        thresholds.append(rule.value[0, 0])
    k = np.arange(300)
    expected = base + gain * (1 - np.exp(-k * TS / tau))  # step response of the lag, sampled
    np.testing.assert_allclose(thresholds, expected, rtol=1e-12, atol=1e-14)


def test_adaptive_threshold_suppresses_an_alarm_during_activity():
    rule = AdaptiveThreshold(0.1, 1.0, 0.2, TS)
    rule.reset(2, 1)
    r = np.full((2, 1), 0.3)
    act = np.array([[0.0], [1.0]])
    for _ in range(100):
        a = rule.step(r, act)
    assert a[0, 0] and not a[1, 0]


def test_latch_holds_until_cleared():
    latch = Latch()
    latch.reset(2, 1)
    seq = [[0, 1], [1, 0], [0, 0]]
    outs = [latch.step(np.array(s, dtype=bool)[:, None])[:, 0].tolist() for s in seq]
    assert outs == [[False, True], [True, True], [True, True]]
    assert latch.step(np.zeros((2, 1), bool), clear=np.array([[True], [False]]))[:, 0].tolist() == [False, True]


@pytest.mark.parametrize("shape", [(3,), (1, 2), (3, 2)])
def test_parameters_per_run_per_channel_or_both(shape):
    thr = np.arange(1, 1 + np.prod(shape), dtype=float).reshape(shape) * 0.1
    rule = ThresholdConfirm(thr, 0.0, TS)
    rule.reset(3, 2)
    expected = np.broadcast_to(thr[:, None] if thr.ndim == 1 else thr, (3, 2))
    np.testing.assert_array_equal(rule.step(expected + 1e-9), np.ones((3, 2), bool))
    np.testing.assert_array_equal(rule.step(expected - 1e-9), np.zeros((3, 2), bool))


@pytest.mark.parametrize("threshold, message", [
    ([0.1, 10.0], r"one value per run: 3 expected, got 2 \(per-channel values are given as \(1, n_channels\)\)"),
    (np.ones((2, 2)), r"shape \(2, 2\) does not apply to 3 run\(s\) x 2 channel\(s\)"),
])
def test_a_parameter_of_another_shape_is_refused_saying_which_shapes_apply(threshold, message):
    """A flat list of one threshold per channel reads as one per run: refused with the shape to give, not a
    numpy broadcast error (or, where the counts agree, the thresholds of the wrong runs)."""
    with pytest.raises(ValueError, match=message):
        ThresholdConfirm(threshold, 0.0, TS).reset(3, 2)
