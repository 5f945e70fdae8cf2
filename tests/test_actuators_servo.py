"""The healthy servo actuator: lag, rate limit, stops, delay, hydraulic supply, equilibrium, rod sensor noise."""

import control
import numpy as np
import pytest

from fes.errors import AssemblyError
from fes.systems.sensor import DelayLine
from test_actuators_support import AILERON, DEG, H, block, fault, run, servo

STEP = {"type": "source.step", "step_time": 0.5, "initial": 0.0}


def test_small_step_is_the_first_order_lag_exactly_at_the_steps():
    # 1 deg: the lag's largest rate, 1/0.15 deg/s, stays under the rate limit, so the loop is linear.
    t, s = servo({**STEP, "final": 1 * DEG}, duration=2.0)
    after = t >= 0.5 - 1e-12
    ref = control.step_response(control.tf([1.0], [0.15, 1.0]), T=t[after] - 0.5).outputs * DEG
    np.testing.assert_allclose(s["act.position"][0, after], ref, atol=1e-9 * DEG)
    assert np.all(s["act.position"][0, ~after] == 0.0)
    # healthy: rod, surface and sensor are one signal
    np.testing.assert_array_equal(s["act.rod"], s["act.surface"])
    np.testing.assert_array_equal(s["act.rod_sensed"], s["act.rod"])


def test_hydraulic_supply_slows_the_loop_by_its_square_root():
    t, s = servo({**STEP, "final": 1 * DEG}, {"hydraulic_supply": 0.5}, duration=2.0)
    after = t >= 0.5 - 1e-12
    tau = 0.15 / np.sqrt(0.5)
    ref = control.step_response(control.tf([1.0], [tau, 1.0]), T=t[after] - 0.5).outputs * DEG
    np.testing.assert_allclose(s["act.position"][0, after], ref, atol=1e-9 * DEG)


@pytest.mark.parametrize("supply", [1.0, 0.64])
def test_large_step_moves_at_the_rate_limit(supply):
    t, s = servo({**STEP, "final": 20 * DEG}, {"hydraulic_supply": supply}, duration=2.5)
    p = s["act.position"][0]
    rate = 25 * DEG * np.sqrt(supply)
    steps = np.diff(p) / H
    assert np.max(np.abs(steps)) <= rate * (1 + 1e-9)
    # from the step until the error is within rate * tau', the rod moves at exactly the rate limit
    k0 = int(round(0.5 / H))
    tau = 0.15 / np.sqrt(supply)
    n_sat = int((20 * DEG - rate * tau) / (rate * H))
    np.testing.assert_allclose(steps[k0:k0 + n_sat - 1], rate, rtol=1e-9)
    # the servo current is saturated meanwhile
    np.testing.assert_allclose(s["act.current"][0, k0:k0 + n_sat - 1], 0.01, rtol=1e-12)
    # then the linear lag: the error shrinks by exp(-h / tau') each step
    err = 20 * DEG - p[k0 + n_sat + 5:]
    np.testing.assert_allclose(err[1:] / err[:-1], np.exp(-H / tau), rtol=1e-7)


def test_dissymmetric_stops_hold_the_rod():
    elevator = {"position_min": -25 * DEG, "position_max": 10 * DEG, "rate_limit": 15 * DEG}
    t, up = servo({**STEP, "final": 30 * DEG}, elevator, duration=4.0)
    t, down = servo({**STEP, "final": -40 * DEG}, elevator, duration=4.0)
    assert up["act.position"].max() == pytest.approx(10 * DEG, abs=1e-15)
    assert up["act.position"][0, -1] == pytest.approx(10 * DEG, abs=1e-15)
    assert down["act.position"].min() == pytest.approx(-25 * DEG, abs=1e-15)
    # at the stop the loop keeps asking: the current stays saturated
    assert up["act.current"][0, -1] == pytest.approx(0.01)
    assert down["act.current"][0, -1] == pytest.approx(-0.01)


def test_command_delay_of_whole_steps_shifts_the_response():
    t, s0 = servo({**STEP, "final": 1 * DEG}, duration=2.0)
    t, s5 = servo({**STEP, "final": 1 * DEG}, {"delay": 5 * H}, duration=2.0)
    np.testing.assert_array_equal(s5["act.position"][0, 5:], s0["act.position"][0, :-5])


def test_fractional_delay_interpolates_a_ramp_exactly():
    line = DelayLine(np.array([0.0, 0.023, 0.05, 0.0799]), H)
    buf = line.initial(np.zeros(4))
    slope = 2.0
    for k in range(40):
        now = np.full(4, slope * k * H)
        y = line.read(buf, now)
        buf = line.push(buf, now)
    # after the buffer has filled, y = slope (t - delay)
    np.testing.assert_allclose(y, slope * (39 * H - np.array([0.0, 0.023, 0.05, 0.0799])), rtol=0, atol=1e-12)
    assert line.feedthrough and DelayLine(np.array([0.01, 0.05]), H).feedthrough is False


def test_feedthrough_only_for_a_delay_under_one_step():
    fast = block("actuator.servo", "a", {**AILERON, "delay": 0.0})
    slow = block("actuator.servo", "a", {**AILERON, "delay": 0.075})
    assert fast.feedthrough["current"] == ("command",)
    assert slow.feedthrough["current"] == ()
    for b in (fast, slow):
        assert all(b.feedthrough[p] == () for p in ("position", "surface", "rod", "rod_sensed"))


def test_starts_at_rest_at_the_operating_point():
    op = {"act.position": np.array([3 * DEG, -2 * DEG]), "act.command": np.array([3 * DEG, -2 * DEG])}
    cmd = block("source.constant", "cmd", {"value": np.array([3 * DEG, -2 * DEG])}, n=2)
    act = block("actuator.servo", "act", {**AILERON, "delay": 0.07}, n=2, op=op)
    t, s = run([cmd, act], {"act.command": "cmd.y"}, 2.0, ["act.position", "act.current"])
    np.testing.assert_array_equal(s["act.position"], np.repeat(op["act.position"][:, None], len(t), axis=1))
    assert np.all(s["act.current"] == 0.0)


def test_operating_point_outside_the_stops_is_an_error():
    with pytest.raises(AssemblyError, match="outside its position limits"):
        block("actuator.servo", "act", {**AILERON, "position_max": 10 * DEG}, op={"act.position": 12 * DEG})


def test_rod_sensor_noise_of_the_grade_and_none_in_a_nominal_run():
    n = 20
    const = {"type": "source.constant", "value": 2 * DEG}
    op = {"act.position": np.full(n, 2 * DEG)}
    t, noisy = servo(const, {"grade": "transport"}, n=n, duration=5.0, noise=True, op=op)
    t, quiet = servo(const, {"grade": "transport"}, n=n, duration=5.0, noise=False, op=op)
    err = noisy["act.rod_sensed"] - noisy["act.rod"]
    # 20 runs x 500 samples of a 0.05 deg white noise: the sample std is within 3 %
    assert np.std(err) == pytest.approx(0.05 * DEG, rel=0.03)
    # the noise is inside the loop: the surface jitters, by the predicted amount
    a = np.exp(-H / 0.15)
    jitter = 0.05 * DEG * (1 - a) / np.sqrt(1 - a * a)
    assert np.std(noisy["act.surface"][:, 100:]) == pytest.approx(jitter, rel=0.1)
    assert np.all(quiet["act.rod_sensed"] == 2 * DEG) and np.all(quiet["act.surface"] == 2 * DEG)


def test_a_run_is_the_same_alone_and_in_a_batch():
    const = {"type": "source.sine", "amplitude": 3 * DEG, "frequency": 0.7}
    t, batch = servo(const, {"grade": "transport"}, n=6, duration=1.0, noise=True)
    cmd = block("source.sine", "cmd", {"amplitude": 3 * DEG, "frequency": 0.7}, n=1)
    act = block("actuator.servo", "act", {**AILERON, "grade": "transport"}, n=1, noise=True, run_indices=[4])
    t, alone = run([cmd, act], {"act.command": "cmd.y"}, 1.0, ["act.rod_sensed"])
    np.testing.assert_array_equal(alone["act.rod_sensed"][0], batch["act.rod_sensed"][4])


def test_update_recomputes_when_the_input_changed_since_the_output_call():
    # the engine may call a block for part of its outputs before an input is final (port-level order);
    # the next state must then come from the final input, not from the output call's
    act = block("actuator.servo", "act", AILERON)
    z = act.initial_discrete()
    early, final = {"command": np.array([0.0])}, {"command": np.array([5 * DEG])}
    act.output(0.0, None, z, early)
    fresh = block("actuator.servo", "act", AILERON)
    np.testing.assert_array_equal(act.update(0.0, None, z, final)["rod"], fresh.update(0.0, None, z, final)["rod"])
    assert act.update(0.0, None, z, final)["rod"][0] > 0


@pytest.mark.parametrize("faulty", [False, True])
def test_update_after_a_later_command_pushes_it_into_the_delay_line(faulty):
    """With a delay of a step or more, the command of a step only enters the delay line: an update that sees a
    command the output call did not (the control laws' new one, later in the pass) takes the output call's next
    state with the final command pushed, without computing the step again, on the compiled path and on the numpy
    one (a faulty actuator's), and gives what a fresh block computes from the final command."""
    params = {**AILERON, "delay": 0.025}
    faults = [fault("fault.actuator.solid_jam", "act", onset=10.0)] if faulty else []
    act = block("actuator.servo", "act", params, faults=faults)
    assert not (faulty and act._kernel)  # a faulty actuator steps on the numpy path
    z = act.initial_discrete()
    early, final = {"command": np.array([1 * DEG])}, {"command": np.array([5 * DEG])}
    act.output(0.3, None, z, early)
    calls = []
    real = act._step
    act._step = lambda *a: calls.append(a) or real(*a)
    got = act.update(0.3, None, z, final)
    assert not calls
    fresh = block("actuator.servo", "act", params, faults=faults)
    want = fresh.update(0.3, None, z, final)
    assert got.keys() == want.keys()
    for key in want:
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
    assert got["buffer"][0, 0] == final["command"][0] and got["buffer"][0, 1] == z["buffer"][0, 0]
