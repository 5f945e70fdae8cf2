"""Trim: the RCAM check value, residuals over the envelope, climbs and turns, batching, refusals and errors."""

import json

import numpy as np
import pytest

from fes.aircraft import rcam
from fes.aircraft.rcam import RcamConstants
from fes.analysis.trim import EnvelopeError, TrimError, trim, trim_batch
from fes.cli import main
from fes.db import load

# GARTEUR RCAM check value: sea level, rho = 1.225, wings level, beta = 0, equal throttles, 80 m/s
CHECK = {"alpha_deg": 2.211870, "tailplane_rad": -0.1992925, "throttle": 0.0790773}


@pytest.fixture(scope="module")
def shipped():
    return RcamConstants.from_record(load()["rcam"])


def test_reference_check_value(shipped):
    for c in (shipped.replace(density_model="constant"), shipped):  # ISA at sea level is 1.225 too
        p = trim(c, 80.0, 0.0).point(0)
        assert p["alpha_deg"] == pytest.approx(CHECK["alpha_deg"], abs=1e-6)
        assert p["tailplane_rad"] == pytest.approx(CHECK["tailplane_rad"], abs=1e-6)
        assert p["throttle"] == pytest.approx([CHECK["throttle"]] * 2, abs=1e-6)
        assert p["beta_deg"] == p["phi_deg"] == p["aileron_rad"] == p["rudder_rad"] == 0.0
        assert p["theta_deg"] == pytest.approx(p["alpha_deg"], abs=1e-12)


def test_cli_prints_the_check_value(capsys):
    assert main(["trim", "--aircraft", "rcam", "--tas", "80", "--altitude", "0", "--json"]) == 0
    p = json.loads(capsys.readouterr().out)
    assert p["alpha_deg"] == pytest.approx(CHECK["alpha_deg"], abs=1e-6)
    assert p["tailplane_rad"] == pytest.approx(CHECK["tailplane_rad"], abs=1e-6)
    assert p["throttle"] == pytest.approx([CHECK["throttle"]] * 2, abs=1e-6)
    assert p["residual"] < 1e-8 and "theta_deg" in p


def test_cli_json_says_a_refusal_in_json(capsys):
    assert main(["trim", "--tas", "20", "--altitude", "300", "--json"]) == 2
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] is False and out["reason"] == "envelope_tas" and out["aircraft"] == "rcam"
    assert "outside the validity envelope" in out["message"]


POINTS = [  # tas, altitude, mass, xcg, gamma (deg), turn rate (deg/s)
    (70.0, 0.0, 100e3, 0.15, 0.0, 0.0),
    (110.0, 3000.0, 150e3, 0.31, 0.0, 0.0),
    (90.0, 1500.0, 125e3, 0.23, 3.0, 0.0),
    (75.0, 500.0, 110e3, 0.2, -3.0, 0.0),
    (95.0, 2000.0, 140e3, 0.28, 0.0, 3.0),
    (85.0, 1000.0, 120e3, 0.23, 2.0, -2.0),
]


def test_residual_below_1e_8_over_the_envelope_in_one_batch(shipped):
    pts = np.array(POINTS)
    c = shipped.at(mass=pts[:, 2], xcg=pts[:, 3])
    r = trim_batch(c, pts[:, 0], pts[:, 1], gamma=np.deg2rad(pts[:, 4]), turn_rate=np.deg2rad(pts[:, 5]))
    assert r.ok.all()
    assert np.all(r.residual < 1e-8)
    # the residual is what the equations say: every acceleration, attitude rate and engine rate is steady
    xdot = rcam.derivative(r.state, r.controls, c)
    assert np.abs(xdot[:, :8]).max() < 1e-8
    np.testing.assert_allclose(xdot[:, rcam.PSI], np.deg2rad(pts[:, 5]), atol=1e-10)
    out = rcam.outputs(r.state, r.controls, c)
    np.testing.assert_allclose(out["gamma"], np.deg2rad(pts[:, 4]), atol=1e-10)
    np.testing.assert_allclose(out["tas"], pts[:, 0], rtol=1e-12)
    # coordinated turns: no lateral load factor, bank close to atan(V psi_dot / g)
    turning = pts[:, 5] != 0
    assert np.abs(out["ny"][turning]).max() < 1e-10
    bank = np.arctan(pts[:, 0] * np.deg2rad(pts[:, 5]) * np.cos(np.deg2rad(pts[:, 4])) / 9.81)
    np.testing.assert_allclose(r.phi[turning], bank[turning], rtol=0.02)
    # each run alone trims to the same values
    for i, p in enumerate(POINTS):
        one = trim(shipped.at(mass=p[2], xcg=p[3]), p[0], p[1], gamma=np.deg2rad(p[4]), turn_rate=np.deg2rad(p[5]))
        np.testing.assert_allclose(one.state[0], r.state[i], rtol=1e-9, atol=1e-11)
        np.testing.assert_allclose(one.controls[0], r.controls[i], rtol=1e-9, atol=1e-11)


def test_trimmed_flight_stays_put_when_integrated(shipped):
    # RK4 over 20 s from the trim, no controls moved: a trim that is not one would drift
    r = trim_batch(shipped, [80.0, 100.0], [300.0, 2500.0], turn_rate=[0.0, np.deg2rad(2.0)])
    x, dt = r.state.copy(), 0.02
    for _ in range(1000):
        k1 = rcam.derivative(x, r.controls, shipped)
        k2 = rcam.derivative(x + dt / 2 * k1, r.controls, shipped)
        k3 = rcam.derivative(x + dt / 2 * k2, r.controls, shipped)
        k4 = rcam.derivative(x + dt * k3, r.controls, shipped)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    keep = [rcam.U, rcam.V, rcam.W, rcam.P, rcam.Q, rcam.R, rcam.PHI, rcam.THETA, rcam.ALT]
    np.testing.assert_allclose(x[:, keep], r.state[:, keep], atol=1e-6)
    assert x[1, rcam.PSI] == pytest.approx(np.deg2rad(2.0) * 20.0, rel=1e-9)


def test_operating_point_and_initial_state(shipped):
    r = trim_batch(shipped.at(mass=np.array([110e3, 140e3])), 85.0, 1000.0)
    op = r.operating_point("ac")
    for i, name in enumerate(rcam.CONTROL_NAMES):
        np.testing.assert_array_equal(op[f"ac.{name}"], r.controls[:, i])
    np.testing.assert_array_equal(op["ac.state"], r.state)
    np.testing.assert_allclose(op["ac.alpha"], r.alpha)
    assert op["ac.wind"].shape == (2, 3) and not op["ac.wind"].any()
    x0 = r.initial_state()
    x0[0, 0] = -1.0
    assert r.state[0, 0] != -1.0  # a copy


def test_envelope_refusals_say_why(shipped):
    with pytest.raises(EnvelopeError, match=r"Mach 0\.78.*outside 70 to 110 m/s.*no Mach effects"):
        trim(shipped, 0.78 * 296.535, 10668.0)
    with pytest.raises(EnvelopeError, match=r"mass 160 t is outside 100 to 150 t"):
        trim(shipped.at(mass=160e3), 90.0, 1000.0)
    with pytest.raises(EnvelopeError, match=r"CG position xcg 0\.4 cbar is outside 0\.15 to 0\.31"):
        trim(shipped.at(xcg=0.4), 90.0, 1000.0)
    with pytest.raises(EnvelopeError, match=r"altitude 4000 m is outside 0 to 3000 m"):
        trim(shipped, 90.0, 4000.0)
    # without the check the equations still solve (meaninglessly: RCAM's drag then wants 22 deg of throttle)
    r = trim_batch(shipped, 231.0, 2000.0, check_envelope=False, on_failure="report")
    assert r.residual[0] < 1e-8 and r.reason[0] == "throttle_limit"


def test_no_trim_reasons(shipped):
    # too slow for the weight: the wing would stall
    with pytest.raises(TrimError, match=r"stall"):
        trim(shipped.at(mass=150e3), 70.0, 3000.0)
    # a 12 deg climb needs more thrust than the throttle gives (thrust / weight = D / W + sin 12 deg > 2 x 10 deg)
    with pytest.raises(TrimError, match=r"throttle would have to be .* outside its limits"):
        trim(shipped, 90.0, 1000.0, gamma=np.deg2rad(12.0))
    # a 14 deg descent needs less than idle thrust (D / W about 0.23 < sin 14 deg)
    with pytest.raises(TrimError, match=r"throttle would have to be -"):
        trim(shipped, 110.0, 1000.0, gamma=np.deg2rad(-14.0))
    # slow, heavy, with the CG at 0.31 (the most static margin in RCAM): the tailplane runs out of travel
    with pytest.raises(TrimError, match=r"tailplane would have to be .* outside its limits .*-25\.00 to 10\.00"):
        trim(shipped.at(mass=137.5e3, xcg=0.31), 70.0, 3000.0)
    # the report mode marks the runs and keeps the others
    r = trim_batch(shipped, [80.0, 80.0, 300.0], 1000.0, gamma=[0.0, np.deg2rad(12.0), 0.0], on_failure="report")
    assert list(r.ok) == [True, False, False]
    assert list(r.reason) == ["", "throttle_limit", "envelope_tas"]
    assert np.isnan(r.residual[2]) and r.residual[0] < 1e-8
    with pytest.raises(TrimError, match=r"2 of 3 runs have no trim"):
        r.raise_if_failed()


def test_cli_refusals_exit_2(capsys):
    assert main(["trim", "--mach", "0.78", "--altitude", "10668"]) == 2
    err = capsys.readouterr().err
    assert "Mach 0.78" in err and "validity envelope" in err and "Traceback" not in err
    assert main(["trim", "--tas", "70", "--altitude", "3000", "--mass", "150000"]) == 2
    assert "stall" in capsys.readouterr().err
    assert main(["trim", "--tas", "80", "--altitude", "0", "--aircraft", "nope"]) == 2
    assert "no aircraft record 'nope'" in capsys.readouterr().err


def test_initialiser_trims_each_run_for_its_sampled_aircraft():
    from fes.graph.assemble import initialiser_for

    db = load()
    init = db["trim_rcam_turn"]
    f = initialiser_for(init.type)
    mass = np.array([105e3, 145e3])
    values = {"rcam.mass": mass, "rcam.inertia": mass[:, None, None] * (db["rcam"]["inertia"] / 120e3)}
    op = f(init, db, values, ["rcam"], 2)
    c = RcamConstants.from_record(db["rcam"]).at(mass=mass)
    want = trim_batch(c, 90.0, 2000.0, turn_rate=np.deg2rad(1.5))
    np.testing.assert_allclose(op["rcam.state"], want.state, rtol=1e-12, atol=1e-12)
    assert op["rcam.elevator"][0] != op["rcam.elevator"][1]
    with pytest.raises(TrimError, match="not a block of the scenario"):
        f(init, db, values, ["other"], 2)
