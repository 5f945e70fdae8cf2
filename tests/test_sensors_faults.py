"""Sensor faults against their definitions: bias, drift, stuck, noise increase, oscillation; a monitoring
sensor's fault changes only what is seen, a rod sensor's fault moves the surface."""

import numpy as np
import pytest

from fes import kernels
from fes.errors import FesError
from test_actuators_support import DEG, H, block, fault, on_both_paths, run, servo, sine_fit, staggered

ONSET = 1.0
SINE = {"type": "source.sine", "amplitude": 0.1, "frequency": 0.3}
CUSTOM = {"grade": "custom"}


def measure(faults, params=None, source=SINE, duration=3.0, noise=False, type_name="sensor.angle"):
    src = block(source["type"], "src", {k: v for k, v in source.items() if k != "type"})
    sen = block(type_name, "sen", {**CUSTOM, **(params or {})}, faults=faults, noise=noise)
    t, s = run([src, sen], {"sen.value": "src.y"}, duration, ["src.y", "sen.measured"])
    return t, s["src.y"][0], s["sen.measured"][0]


def test_bias():
    t, x, y = measure([fault("fault.sensor.bias.angle", "sen", onset=ONSET, bias=0.5 * DEG)])
    np.testing.assert_allclose(y - x, np.where(t >= ONSET - 1e-12, 0.5 * DEG, 0.0), rtol=0, atol=1e-15)


def test_drift_grows_by_drift_every_drift_time():
    f = fault("fault.sensor.drift.speed", "sen", onset=ONSET, drift=2.0, drift_time=10.0)
    t, x, y = measure([f], type_name="sensor.speed", source={"type": "source.constant", "value": 80.0})
    np.testing.assert_allclose(y - x, 0.2 * np.maximum(t - ONSET, 0.0), rtol=0, atol=1e-12)


def test_stuck_keeps_the_last_reading_before_onset():
    t, x, y = measure([fault("fault.sensor.stuck", "sen", onset=ONSET)])
    k = int(round(ONSET / H))
    np.testing.assert_array_equal(y[:k], x[:k])
    assert np.all(y[k:] == x[k - 1])
    assert np.ptp(x[k:]) > 0.05  # while the signal moves on


def test_noise_increase_from_onset_even_in_a_nominal_run():
    n = 30
    src = block("source.constant", "src", {"value": 0.1}, n=n)
    f = fault("fault.sensor.noise.angular_rate", "sen", n=n, onset=ONSET, sigma=0.2 * DEG)
    sen = block("sensor.angular_rate", "sen", CUSTOM, n=n, faults=[f], noise=False)
    t, s = run([src, sen], {"sen.value": "src.y"}, 5.0, ["sen.measured"])
    err = s["sen.measured"] - 0.1
    before = t < ONSET - 1e-12
    assert np.all(err[:, before] == 0.0)
    assert np.std(err[:, ~before]) == pytest.approx(0.2 * DEG, rel=0.03)
    # its own stream: the sensor's measurement noise sequence is untouched by the fault
    quiet = block("sensor.angular_rate", "sen", {"grade": "transport", "signal": "q"}, n=n, noise=True)
    noisy = block("sensor.angular_rate", "sen", {"grade": "transport", "signal": "q"}, n=n, noise=True,
                  faults=[fault("fault.sensor.noise.angular_rate", "sen", n=n, onset=ONSET, sigma=0.2 * DEG)])
    t, a = run([src, quiet], {"sen.value": "src.y"}, 2.0, ["sen.measured"])
    t, b = run([src, noisy], {"sen.value": "src.y"}, 2.0, ["sen.measured"])
    np.testing.assert_array_equal(a["sen.measured"][:, before[:len(t)]], b["sen.measured"][:, before[:len(t)]])


def test_oscillation_has_the_injected_frequency_and_amplitude():
    f = fault("fault.sensor.oscillation.dimensionless", "sen", onset=ONSET, amplitude=0.05, frequency=3.0)
    t, x, y = measure([f], type_name="sensor.dimensionless", source={"type": "source.constant", "value": 1.0},
                      duration=5.0)
    after = t >= ONSET
    amplitude, freq = sine_fit(t[after], y[after] - x[after])
    assert freq == pytest.approx(3.0, rel=0.02) and amplitude == pytest.approx(0.05, rel=0.02)
    assert y[int(round(ONSET / H))] == pytest.approx(1.0)  # zero phase at onset: no jump


def test_faults_at_the_sensing_element_go_through_the_filter_and_the_delay():
    f = fault("fault.sensor.bias.angle", "sen", onset=ONSET, bias=1.0)
    t, x, y = measure([f], {"delay": 0.05}, source={"type": "source.constant", "value": 0.0})
    k = int(round(ONSET / H))
    assert np.all(y[:k + 5] == 0.0) and np.all(y[k + 5:] == 1.0)


def test_monitoring_sensor_bias_changes_the_reading_not_the_motion():
    sine = {"type": "source.sine", "amplitude": 4 * DEG, "frequency": 0.5}
    bias = 1.0 * DEG
    surface_sensor = ("sen", "sensor.angle", {**CUSTOM, "signal": "surface"},
                      [fault("fault.sensor.bias.angle", "sen", onset=ONSET, bias=bias)], "act.surface")
    healthy_sensor = ("sen", "sensor.angle", {**CUSTOM, "signal": "surface"}, [], "act.surface")
    log = ("act.surface", "act.rod_sensed", "sen.measured")
    t, faulty = servo(sine, sensors=[surface_sensor], log=log, duration=4.0)
    t, healthy = servo(sine, sensors=[healthy_sensor], log=log, duration=4.0)
    after = t >= ONSET - 1e-12
    np.testing.assert_array_equal(faulty["act.surface"], healthy["act.surface"])
    np.testing.assert_allclose(faulty["sen.measured"] - healthy["sen.measured"], np.where(after, bias, 0)[None],
                               rtol=0, atol=1e-15)
    # the same bias on the rod sensor, inside the loop, moves the surface by -bias once settled
    in_loop = [fault("fault.sensor.bias.angle", "act", onset=ONSET, bias=bias)]
    t, moved = servo(sine, faults=in_loop, sensors=[healthy_sensor], log=log, duration=4.0)
    shift = moved["act.surface"][0, -50:] - healthy["act.surface"][0, -50:]
    np.testing.assert_allclose(shift, -bias, atol=0.01 * DEG)
    np.testing.assert_allclose(moved["act.rod_sensed"][0, -50:], healthy["act.rod_sensed"][0, -50:],
                               atol=0.01 * DEG)


def test_a_fault_of_another_dimension_is_refused():
    with pytest.raises(FesError, match="fault.sensor.bias.speed"):
        block("sensor.speed", "sen", CUSTOM, faults=[fault("fault.sensor.bias.angle", "sen")])


#: every fault a sensor takes, each alone and several at once (the first listed replacing fault wins)
_EVERY_FAULT = {
    "bias": [("fault.sensor.bias.angle", {"bias": DEG})],
    "drift": [("fault.sensor.drift.angle", {"drift": DEG, "drift_time": 1.0})],
    "noise": [("fault.sensor.noise.angle", {"sigma": 0.5 * DEG})],
    "oscillation": [("fault.sensor.oscillation.angle", {"amplitude": DEG, "frequency": 1.5})],
    "stuck": [("fault.sensor.stuck", {})],
    "several": [("fault.sensor.stuck", {}), ("fault.sensor.noise.angle", {"sigma": 0.2 * DEG}),
                ("fault.sensor.bias.angle", {"bias": -DEG}), ("fault.sensor.stuck", {}),
                ("fault.sensor.oscillation.angle", {"amplitude": 0.5 * DEG, "frequency": 2.0}),
                ("fault.sensor.drift.angle", {"drift": DEG, "drift_time": 2.0})],
}


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")
@pytest.mark.parametrize("case", list(_EVERY_FAULT))
@pytest.mark.parametrize("variant", [
    {},
    {"params": {"delay": 0.015, "time_constant": 0.05, "quantum": 1e-4}, "noise": True, "op": {"sen.value": 0.02}},
], ids=["plain", "delay_filter_noise_primed"])
def test_the_compiled_faulty_hit_is_the_numpy_one(case, variant):
    """A faulty sensor's compiled hit (fes.kernels.servo.faulty_sensor_hit, the faults' offsets and replacements
    by numpy) gives the numpy hit's bits: per-run onsets and enables, every fault mode alone and mixed, with a
    fractional delay, a filter, quantisation, noise and a primed start."""
    n = 6

    def fly(path):
        src = block(SINE["type"], "src", {k: v for k, v in SINE.items() if k != "type"}, n=n)
        sen = block("sensor.angle", "sen", {**CUSTOM, **variant.get("params", {})}, n=n,
                    faults=staggered(_EVERY_FAULT[case], "sen", n), noise=variant.get("noise", False),
                    op=variant.get("op"))
        assert not sen._kernel and (sen._k is not None) == (path == "numba")
        return run([src, sen], {"sen.value": "src.y"}, 3.0, ["src.y", "sen.measured"])[1]

    got = on_both_paths(fly)
    np.testing.assert_array_equal(got["numba"]["sen.measured"], got["numpy"]["sen.measured"])
    y, x = got["numpy"]["sen.measured"], got["numpy"]["src.y"]
    assert np.abs(y - x)[:, -100:].max(axis=1).min() > 1e-3  # (every run's reading is off by its faults)


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")
def test_the_warm_up_compiles_the_faulty_hit_a_faulty_sensor_calls():
    """``fes.kernels.servo.compile_aside`` (a campaign worker's warm-up) compiles the one version of the faulty
    hit that a sensor with faults then calls, with or without a delay line, a filter, noise or figures per run."""
    from fes.kernels import servo as ks

    saved = kernels.mode()
    try:
        kernels.use("numba")
        ks.compile_aside()
        measure([fault("fault.sensor.stuck", "sen", onset=0.05)], duration=0.1)
        measure([fault("fault.sensor.bias.angle", "sen", onset=0.05, bias=DEG)],
                {"delay": 0.015, "time_constant": 0.05}, duration=0.1, noise=True)
        n = 3
        src = block(SINE["type"], "src", {k: v for k, v in SINE.items() if k != "type"}, n=n)
        sen = block("sensor.angle", "sen", {**CUSTOM, "bias": np.array([0.0, 0.1, 0.2])}, n=n,
                    faults=[fault("fault.sensor.noise.angle", "sen", n=n, onset=0.05, sigma=DEG)])
        run([src, sen], {"sen.value": "src.y"}, 0.1, ["sen.measured"])
    finally:
        kernels.use(saved)
    assert len(ks.faulty_sensor_hit.signatures) == 1
