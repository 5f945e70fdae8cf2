"""Each actuator fault mode against its definition (ADDSAFE S1.1-S1.3, OFC, runaway, loss of effectiveness),
faults mixed per run in one batch, the errors a bad fault record gives, and the compiled faulty step against
the numpy one."""

import control
import numpy as np
import pytest

from fes import kernels
from fes.errors import FesError, Location
from fes.systems.actuator import ServoActuator
from fes.systems.faults import FaultError
from test_actuators_support import AILERON, DEG, H, block, fault, on_both_paths, servo, sine_fit, staggered

ONSET = 1.0
CONST = {"type": "source.constant", "value": 3 * DEG}
OP = {"act.position": np.array([3 * DEG])}
SINE = {"type": "source.sine", "amplitude": 4 * DEG, "frequency": 0.5}
TAU, RATE, I_MAX = 0.15, 25 * DEG, 0.01
K = 1 / TAU  # loop bandwidth (1/s)
K_V = RATE / I_MAX  # valve gain ((rad/s)/A)


def at(t, time):
    return int(np.argmin(np.abs(t - time)))


def test_liquid_jam_settles_off_command_while_the_rod_sensor_reads_the_command():
    bias = 2 * DEG
    t, s = servo(CONST, faults=[fault("fault.actuator.liquid_jam", "act", onset=ONSET, bias=bias)], op=OP,
                 duration=5.0)
    k = at(t, ONSET)
    # before onset at rest; after, the surface goes to command - bias along the loop's lag
    assert np.all(s["act.surface"][0, :k + 1] == 3 * DEG)
    ref = 3 * DEG - bias * control.step_response(control.tf([1], [TAU, 1]), T=t[k:] - ONSET).outputs
    np.testing.assert_allclose(s["act.surface"][0, k:], ref, rtol=0, atol=1e-12)
    assert s["act.surface"][0, -1] == pytest.approx(3 * DEG - bias, abs=1e-12)
    # the loop sees no error: the sensor reads the command, the current goes back to zero
    assert s["act.rod_sensed"][0, -1] == pytest.approx(3 * DEG, abs=1e-12)
    assert abs(s["act.current"][0, -1]) < 1e-12


def test_a_bias_on_the_rod_sensor_is_a_liquid_jam():
    jam = [fault("fault.actuator.liquid_jam", "act", onset=ONSET, bias=1.5 * DEG)]
    sen = [fault("fault.sensor.bias.angle", "act", onset=ONSET, bias=1.5 * DEG)]
    t, a = servo(SINE, faults=jam, duration=3.0)
    t, b = servo(SINE, faults=sen, duration=3.0)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_solid_jam_stops_the_surface_where_it_is_at_onset():
    t, healthy = servo(SINE, duration=4.0)
    t, s = servo(SINE, faults=[fault("fault.actuator.solid_jam", "act", onset=ONSET)], duration=4.0)
    k = at(t, ONSET)
    np.testing.assert_array_equal(s["act.surface"][0, :k + 1], healthy["act.surface"][0, :k + 1])
    assert np.all(s["act.surface"][0, k:] == healthy["act.surface"][0, k])
    np.testing.assert_array_equal(s["act.rod_sensed"], s["act.rod"])
    # the command keeps moving, so the loop asks for more and more current
    assert np.abs(s["act.current"][0, k:]).max() == pytest.approx(I_MAX)


def test_solid_jam_at_a_given_position_gets_there_at_the_rate_limit():
    t, s = servo(SINE, faults=[fault("fault.actuator.solid_jam", "act", onset=ONSET, jam_at="position",
                                     position=-7 * DEG)], duration=4.0)
    k = at(t, ONSET)
    p0 = s["act.surface"][0, k]
    n = int(np.ceil((p0 + 7 * DEG) / (RATE * H) - 1e-9))
    np.testing.assert_allclose(np.diff(s["act.surface"][0, k:k + n]), -RATE * H, rtol=1e-9)
    assert np.all(s["act.surface"][0, k + n:] == pytest.approx(-7 * DEG, abs=1e-15))


def test_disconnection_rod_follows_the_command_and_the_surface_floats_to_trail():
    trail = -2 * DEG
    f_n, zeta = 2.0, 0.4
    t, healthy = servo(CONST, op=OP, duration=4.0)
    t, s = servo(CONST, faults=[fault("fault.actuator.disconnection", "act", onset=ONSET, trail_position=trail)],
                 op=OP, duration=4.0)
    np.testing.assert_array_equal(s["act.rod"], healthy["act.rod"])
    np.testing.assert_array_equal(s["act.rod_sensed"], healthy["act.rod_sensed"])
    k = at(t, ONSET)
    w = 2 * np.pi * f_n
    free = control.ss([[0, 1], [-w * w, -2 * zeta * w]], [[0], [0]], [[1, 0]], [[0]])
    ref = trail + control.initial_response(free, T=t[k:] - ONSET, X0=[3 * DEG - trail, 0.0]).outputs
    np.testing.assert_allclose(s["act.surface"][0, k:], ref, rtol=0, atol=1e-9 * DEG)
    assert s["act.surface"][0, -1] == pytest.approx(trail, abs=1e-3 * DEG)
    # the aircraft sees the floating surface
    np.testing.assert_array_equal(s["act.position"], s["act.surface"])


def test_disconnection_under_a_moving_command():
    t, healthy = servo(SINE, duration=3.0)
    t, s = servo(SINE, faults=[fault("fault.actuator.disconnection", "act", onset=ONSET)], duration=3.0)
    np.testing.assert_array_equal(s["act.rod"], healthy["act.rod"])
    k = at(t, ONSET)
    assert np.abs(s["act.surface"][0, -1]) < 0.05 * DEG  # trail 0, the command still swings +-4 deg
    assert np.abs(s["act.rod"][0, k:] - s["act.surface"][0, k:]).max() > 2 * DEG


def _ofc(location, kind, **sizes):
    return [fault(f"fault.actuator.ofc_{kind}", "act", onset=ONSET, location=location, **sizes)]


@pytest.mark.parametrize("kind, location, size, freq, plant", [
    # liquid, at the current: the loop filters K_v / (s + K)
    ("liquid", "current", {"current_amplitude": 0.002}, 1.5, control.tf([K_V], [1, K])),
    # liquid, at the sensor: the loop servoes the surface to -K / (s + K) of the sinusoid
    ("liquid", "sensor", {"amplitude": 0.5 * DEG}, 2.0, control.tf([K], [1, K])),
    # solid, at the current: the rod integrates the valve rate, K_v / s
    ("solid", "current", {"current_amplitude": 0.002}, 1.5, control.tf([K_V], [1, 0])),
    # solid, at the sensor: the open loop integrates K (command - sinusoid), K / s
    ("solid", "sensor", {"amplitude": 0.5 * DEG}, 2.0, control.tf([K], [1, 0])),
])
def test_oscillatory_failure_has_the_injected_frequency_and_amplitude(kind, location, size, freq, plant):
    t, s = servo(CONST, faults=_ofc(location, kind, frequency=freq, **size), op=OP, duration=8.0)
    window = t >= ONSET + 2.0
    amplitude, f = sine_fit(t[window], s["act.surface"][0, window])
    injected = next(iter(size.values()))
    expected = injected * abs(plant(2j * np.pi * freq))
    assert f == pytest.approx(freq, rel=0.02)
    assert amplitude == pytest.approx(expected, rel=0.02)
    assert np.all(s["act.surface"][0, t < ONSET] == 3 * DEG)


def test_liquid_ofc_at_the_sensor_is_seen_by_the_rod_sensor():
    t, s = servo(CONST, faults=_ofc("sensor", "liquid", amplitude=0.5 * DEG, frequency=2.0), op=OP, duration=6.0)
    window = t >= ONSET + 2.0
    amplitude, f = sine_fit(t[window], s["act.rod_sensed"][0, window])
    # the reading is the sinusoid plus the rod's answer to it; the loop samples its sensor at each step, so
    # the reference is the zero-order-hold equivalent of the loop, 1 - G_d(z), at z = exp(j w h)
    loop = control.c2d(control.tf([K], [1, K]), H, method="zoh")
    z = np.exp(2j * np.pi * 2.0 * H)
    assert f == pytest.approx(2.0, rel=0.02)
    assert amplitude == pytest.approx(0.5 * DEG * abs(1 - loop(z)), rel=0.02)


@pytest.mark.parametrize("direction, rate, stop", [(1, 0.0, 25 * DEG), (-1, 10 * DEG, -25 * DEG)])
def test_runaway_reaches_the_stop_at_the_rate_limit(direction, rate, stop):
    t, s = servo({"type": "source.constant", "value": 0.0}, faults=[
        fault("fault.actuator.runaway", "act", onset=ONSET, direction=direction, rate=rate)], duration=5.0)
    speed = rate or RATE
    expected = np.clip(direction * speed * np.maximum(t - ONSET, 0.0), -25 * DEG, 25 * DEG)
    np.testing.assert_allclose(s["act.surface"][0], expected, rtol=0, atol=1e-12)
    reach = ONSET + 25 * DEG / speed
    assert s["act.surface"][0, at(t, reach) - 2] != stop and s["act.surface"][0, at(t, reach)] == pytest.approx(stop)
    assert np.all(s["act.surface"][0, t >= reach + H] == stop)


def test_loss_of_effectiveness_scales_what_the_aircraft_sees_only():
    t, healthy = servo(SINE, duration=3.0)
    t, s = servo(SINE, faults=[fault("fault.actuator.effectiveness", "act", onset=ONSET, effectiveness=0.4)],
                 duration=3.0)
    k = at(t, ONSET)
    np.testing.assert_array_equal(s["act.surface"], healthy["act.surface"])
    np.testing.assert_array_equal(s["act.position"][0, :k], s["act.surface"][0, :k])
    np.testing.assert_allclose(s["act.position"][0, k:], 0.4 * s["act.surface"][0, k:], rtol=1e-15)


def test_a_stuck_rod_sensor_moves_the_surface_to_a_stop():
    step = {"type": "source.step", "step_time": 1.5, "initial": 0.0, "final": 2 * DEG}
    t, s = servo(step, faults=[fault("fault.sensor.stuck", "act", onset=ONSET)], duration=5.0)
    assert np.all(s["act.rod_sensed"][0] == 0.0)
    assert s["act.surface"][0, -1] == 25 * DEG


def test_onset_acts_from_the_first_major_step_at_or_after_it():
    t, s = servo({"type": "source.constant", "value": 0.0}, faults=[
        fault("fault.actuator.runaway", "act", onset=1.004)], duration=1.5)
    assert s["act.surface"][0, at(t, 1.01)] == 0.0
    assert s["act.surface"][0, at(t, 1.02)] == pytest.approx(RATE * H)
    t, s = servo({"type": "source.constant", "value": 0.0}, faults=[
        fault("fault.actuator.runaway", "act", onset=0.3)], duration=1.5)  # 30 * 0.01 rounds to 0.30000000000000004
    assert s["act.surface"][0, at(t, 0.31)] == pytest.approx(RATE * H)


def test_fault_types_and_onsets_mix_per_run_in_one_batch():
    n = 5
    kinds = [
        ("fault.actuator.liquid_jam", {"bias": 2 * DEG}),
        ("fault.actuator.solid_jam", {}),
        ("fault.actuator.runaway", {"direction": -1.0}),
        ("fault.actuator.disconnection", {"trail_position": -1 * DEG}),
    ]
    onsets = np.array([0.5, 0.8, 1.1, 1.4, 1.7])
    batch = [fault(kind, "act", n=n, id=f"f{i}", onset=onsets, enable=(np.arange(n) == i + 1).astype(float), **p)
             for i, (kind, p) in enumerate(kinds)]
    t, mixed = servo(SINE, n=n, faults=batch, duration=3.0)
    t, alone = servo(SINE, duration=3.0)
    np.testing.assert_array_equal(mixed["act.surface"][0], alone["act.surface"][0])  # run 0 healthy
    for i, (kind, p) in enumerate(kinds):
        t, one = servo(SINE, faults=[fault(kind, "act", onset=onsets[i + 1], **p)], duration=3.0)
        for name in one:
            np.testing.assert_array_equal(mixed[name][i + 1], one[name][0], err_msg=f"{kind}: {name}")


def _error(faults, params=None, type_name="actuator.servo"):
    with pytest.raises(FesError) as info:
        block(type_name, "act", {**AILERON, **(params or {})} if type_name == "actuator.servo" else params,
              faults=faults)
    return str(info.value)


def test_bad_fault_records_are_clear_errors_with_the_fault_record_line():
    f = fault("fault.sensor.bias.speed", "act", id="f_speed")
    f.record.location = Location("fesdb/faults.xml", 42, 5)
    msg = _error([f])
    assert "fesdb/faults.xml:42" in msg and "f_speed" in msg and "fault.sensor.bias.angle" in msg
    assert "enable must be 0 or 1" in _error([fault("fault.actuator.solid_jam", "act", enable=0.5)])
    assert "'amplitude' is for location" in _error(_ofc("current", "liquid", amplitude=1 * DEG,
                                                        current_amplitude=0.001))
    assert "outside the actuator's position limits" in _error(
        [fault("fault.actuator.solid_jam", "act", jam_at="position", position=30 * DEG)])
    assert "direction must be" in _error([fault("fault.actuator.runaway", "act", direction=0.0)])
    assert "effectiveness must be" in _error([fault("fault.actuator.effectiveness", "act", effectiveness=1.5)])
    assert "not actuator faults" in _error([fault("fault.actuator.runaway", "sen")], {}, "sensor.angle")
    with pytest.raises(FaultError):
        block("actuator.servo", "act", AILERON, faults=[fault("fault.actuator.ofc_liquid", "act", frequency=0.0)])


def test_a_fault_has_started_when_it_acts_in_some_run():
    """``Injection.started`` (one comparison with the earliest onset) answers as ``active(t, h).any()``: onsets
    per run, a run where the fault is disabled (its earlier onset does not count), a run that never sees it
    (an infinite onset) and the onset's tolerance of a fraction of the sample time."""
    from fes.systems.faults import ONSET_TOLERANCE, Injection

    onset = np.array([2.0, 0.5, np.inf, 1.25])
    inj = Injection("f", "fault.actuator.solid_jam", None, onset, np.array([True, False, True, True]), {}, {})
    never = Injection("g", "fault.actuator.solid_jam", None, onset, np.zeros(4, dtype=bool), {}, {})
    for t in (0.0, 0.5, 1.0, 1.25 - 0.5 * ONSET_TOLERANCE * H, 1.25 - 2 * ONSET_TOLERANCE * H, 1.25, 1.3, 2.0, 1e9):
        assert inj.started(t, H) == bool(inj.active(t, H).any()), t
        assert not never.started(t, H) and not never.active(t, H).any()
    assert not inj.started(1.0, H) and inj.started(1.25, H)


#: every fault an actuator takes, each alone and several at once in one run (the first listed replacing
#: fault wins, the first disconnection sets the trail): type and parameters
_EVERY_FAULT = {
    "liquid_jam": [("fault.actuator.liquid_jam", {"bias": 2 * DEG})],
    "solid_jam": [("fault.actuator.solid_jam", {})],
    "solid_jam_at_position": [("fault.actuator.solid_jam", {"jam_at": "position", "position": -7 * DEG})],
    "runaway": [("fault.actuator.runaway", {"direction": -1.0})],
    "runaway_at_a_rate": [("fault.actuator.runaway", {"direction": 1.0, "rate": 10 * DEG})],
    "disconnection": [("fault.actuator.disconnection", {"trail_position": -1 * DEG})],
    "effectiveness": [("fault.actuator.effectiveness", {"effectiveness": 0.4})],
    "ofc_liquid_sensor": [("fault.actuator.ofc_liquid", {"location": "sensor", "amplitude": DEG, "frequency": 2.0})],
    "ofc_liquid_current": [("fault.actuator.ofc_liquid", {"location": "current", "current_amplitude": 0.002,
                                                          "frequency": 3.0})],
    "ofc_solid_sensor": [("fault.actuator.ofc_solid", {"location": "sensor", "amplitude": DEG, "frequency": 2.0})],
    "ofc_solid_current": [("fault.actuator.ofc_solid", {"location": "current", "current_amplitude": 0.002,
                                                        "frequency": 3.0})],
    "sensor_bias": [("fault.sensor.bias.angle", {"bias": DEG})],
    "sensor_drift": [("fault.sensor.drift.angle", {"drift": DEG, "drift_time": 1.0})],
    "sensor_noise": [("fault.sensor.noise.angle", {"sigma": 0.5 * DEG})],
    "sensor_oscillation": [("fault.sensor.oscillation.angle", {"amplitude": DEG, "frequency": 1.5})],
    "sensor_stuck": [("fault.sensor.stuck", {})],
    "several": [("fault.sensor.stuck", {}),
                ("fault.actuator.ofc_solid", {"location": "sensor", "amplitude": DEG, "frequency": 2.0}),
                ("fault.actuator.runaway", {"direction": -1.0}),
                ("fault.actuator.disconnection", {"trail_position": 2 * DEG}),
                ("fault.actuator.disconnection", {"trail_position": -3 * DEG}),
                ("fault.actuator.effectiveness", {"effectiveness": 0.5}),
                ("fault.sensor.noise.angle", {"sigma": 0.2 * DEG}),
                ("fault.actuator.liquid_jam", {"bias": -DEG})],
}


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")
@pytest.mark.parametrize("case", list(_EVERY_FAULT))
@pytest.mark.parametrize("variant", [{}, {"params": {"delay": 0.015}, "noise": True}], ids=["plain", "delay_noise"])
def test_the_compiled_faulty_step_is_the_numpy_one(case, variant):
    """A faulty actuator's compiled step (fes.kernels.servo.faulty_servo_step) gives the numpy step's bits:
    per-run onsets and enables, every fault mode alone and mixed, with a fractional command delay and noise."""
    n = 6

    def fly(path):
        act = block("actuator.servo", "act", {**AILERON, **variant.get("params", {})}, n=n,
                    faults=staggered(_EVERY_FAULT[case], "act", n))
        assert isinstance(act, ServoActuator) and (act._faulty is not None) == (path == "numba")
        return servo(SINE, n=n, faults=staggered(_EVERY_FAULT[case], "act", n), duration=3.0, **variant)[1]

    got = on_both_paths(fly)
    for name, want in got["numpy"].items():
        np.testing.assert_array_equal(got["numba"][name], want, err_msg=name)
    assert np.ptp(got["numpy"]["act.surface"][1:], axis=1).min() > 0  # (every faulty run moved)


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")
def test_the_warm_up_compiles_the_faulty_step_a_faulty_actuator_calls():
    """``fes.kernels.servo.compile_aside`` (a campaign worker's warm-up) compiles the one version of the faulty
    step that an actuator with faults then calls: no second one for other array types."""
    from fes.kernels import servo as ks

    saved = kernels.mode()
    try:
        kernels.use("numba")
        ks.compile_aside()
        servo(SINE, n=3, faults=[fault("fault.actuator.solid_jam", "act", n=3, onset=0.05)], duration=0.1,
              params={"delay": 0.015})
        servo(SINE, n=2, faults=[fault("fault.sensor.stuck", "act", n=2, onset=0.05)], duration=0.1, noise=True)
    finally:
        kernels.use(saved)
    assert len(ks.faulty_servo_step.signatures) == 1
