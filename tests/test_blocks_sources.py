"""Sources: values against their definitions (scipy.signal.chirp for the sweeps), and their timing."""

import numpy as np
import pytest
import scipy.signal

from fes.blocks._base import ParameterError

from blocks_support import PerRun, block, run


def series(type_name, params, duration=3.0, h=0.01, n_runs=1):
    b = block(type_name, "src", params, n_runs=n_runs, base_step=h)
    res = run([b], [], duration, ["src.y"], base_step=h)
    return res.time, res.exact["src.y"]


def test_constant():
    t, y = series("source.constant", {"value": PerRun([1.5, -2.0])}, n_runs=2)
    np.testing.assert_array_equal(y, np.array([[1.5], [-2.0]]) * np.ones_like(t))


def test_step_switches_at_the_first_major_step_at_or_after_its_time():
    t, y = series("source.step", {"step_time": PerRun([0.5, 0.555, 0.3]), "initial": 1.0, "final": -1.0}, n_runs=3)
    for i, ts in enumerate([0.5, 0.56, 0.3]):  # 0.555 falls between steps: it acts at 0.56
        k = int(round(ts / 0.01))
        assert np.all(y[i, :k] == 1.0) and np.all(y[i, k:] == -1.0), i


def test_step_time_on_the_grid_is_not_delayed_by_rounding():
    # 11 * 0.03 = 0.32999999999999996 < 0.33: the step must still act at k = 11
    assert 11 * 0.03 < 0.33
    t, y = series("source.step", {"step_time": 0.33}, duration=0.6, h=0.03)
    np.testing.assert_array_equal(y[0], (np.arange(21) >= 11).astype(float))


def test_ramp():
    t, y = series("source.ramp", {"slope": -2.0, "start_time": 1.0, "initial": 0.5})
    np.testing.assert_allclose(y[0], 0.5 - 2.0 * np.maximum(t - 1.0, 0.0), rtol=0, atol=1e-14)


def test_doublet():
    t, y = series("source.doublet", {"amplitude": 2.0, "start_time": 1.0, "width": 0.5, "bias": 0.1})
    k = np.arange(len(t))
    want = np.where((k >= 100) & (k < 150), 2.1, np.where((k >= 150) & (k < 200), -1.9, 0.1))
    np.testing.assert_allclose(y[0], want, rtol=0, atol=1e-15)


@pytest.mark.parametrize("type_name, params", [
    ("source.doublet", {"amplitude": [2.0, -0.3], "start_time": [1.0, 0.555], "width": [0.5, 0.33],
                        "bias": [0.1, -0.0]}),
    ("source.step", {"step_time": [0.33, 0.555], "initial": [1.0, -0.0], "final": [-1.0, 2.5]}),
])
def test_a_source_shared_by_every_run_gives_each_run_its_own_series(type_name, params):
    """A batch whose runs share the parameters takes the source's shared path (its levels computed once);
    each run of a batch of different parameters, the per-run path: the same series, bit for bit (times on
    and between the steps)."""
    _, batch = series(type_name, {k: PerRun(v) for k, v in params.items()}, h=0.03, n_runs=2)
    for i in range(2):
        _, alone = series(type_name, {k: v[i] for k, v in params.items()}, h=0.03, n_runs=3)
        for row in alone:
            np.testing.assert_array_equal(np.signbit(row), np.signbit(batch[i]))
            np.testing.assert_array_equal(row, batch[i])


def test_multistep_3211_with_per_run_times():
    times = PerRun([[1.0, 1.3, 1.5, 1.6], [0.5, 0.8, 1.0, 1.1]])
    levels = [1.0, -1.0, 1.0, -1.0]
    t, y = series("source.multistep", {"times": times, "levels": levels, "initial": 0.0}, n_runs=2)
    for i, tt in enumerate(times.values):
        k = np.round(tt / 0.01).astype(int)
        want = np.zeros(len(t))
        for kk, lv in zip(k, levels):
            want[kk:] = lv
        np.testing.assert_array_equal(y[i], want)


def test_multistep_refuses_unsorted_times_and_mismatched_levels():
    with pytest.raises(ParameterError, match="increase strictly"):
        block("source.multistep", "m", {"times": [1.0, 1.0], "levels": [1.0, 2.0]})
    with pytest.raises(ParameterError, match="2 values per run but times has 3"):
        block("source.multistep", "m", {"times": [1.0, 2.0, 3.0], "levels": [1.0, 2.0]})


def test_sine():
    t, y = series("source.sine", {"amplitude": 2.0, "frequency": 1.5, "phase": 0.3, "bias": -1.0})
    np.testing.assert_allclose(y[0], -1.0 + 2.0 * np.sin(2 * np.pi * 1.5 * t + 0.3), rtol=0, atol=1e-14)


@pytest.mark.parametrize("method", ["linear", "logarithmic"])
def test_chirp_matches_scipy(method):
    t, y = series("source.chirp", {"amplitude": 0.5, "f0": 0.2, "f1": 3.0, "start_time": 1.0, "duration": 5.0,
                                   "method": method, "bias": 0.1}, duration=8.0)
    tau = t - 1.0
    on = (tau >= 0) & (tau <= 5.0)
    # scipy's chirp is cos(phase + phi); phi = -90 degrees turns it into the sine that starts at 0
    ref = scipy.signal.chirp(np.clip(tau, 0, 5.0), f0=0.2, t1=5.0, f1=3.0, method=method, phi=-90)
    np.testing.assert_allclose(y[0], 0.1 + np.where(on, 0.5 * ref, 0.0), rtol=0, atol=1e-12)


def test_chirp_is_evaluated_inside_the_rk4_stages():
    b = block("source.chirp", "c", {})
    assert b.time_varying and not b.held
    assert block("source.step", "s", {}).held


def test_logarithmic_chirp_needs_positive_frequencies():
    with pytest.raises(ParameterError, match="f0 > 0 and f1 > 0"):
        block("source.chirp", "c", {"f0": 0.0, "method": "logarithmic"})
    with pytest.raises(ParameterError, match="expected one of linear, logarithmic"):
        block("source.chirp", "c", {"method": "quadratic"})
