"""The closed loop in flight: the seed paper's jammed aileron held by the other surfaces, ten minutes in
moderate turbulence, and every scenario's nominal run to its end."""

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import root

from fes.aircraft import atmosphere, rcam
from fes.aircraft.rcam import PANEL_SIDE, RcamConstants
from fes.analysis.trim import trim
from fes.db import load, shipped_database_dir
from fes.graph.assemble import assemble
from fes.graph.engine import Engine
from fes.graph.assemble import scenario_ids
from fes.systems.control_laws import GainSchedule

DEG = np.pi / 180.0
SHIPPED = Path(shipped_database_dir())
JAM = 5 * DEG


@pytest.fixture(scope="module")
def db():
    return load()


def jammed_equilibrium(db, jam):
    """The steady state the laws must reach with the left inboard panel stuck at ``jam`` (rad), solved on the
    nonlinear RCAM equations with the laws' steady relations (no simulation):

    - the integrators hold the pitch attitude and the calibrated airspeed of the trim;
    - the washout passes no steady yaw rate, so the rudder is -K_beta beta;
    - the other panels take s_i (K_p p + K_phi phi) (bank reference and roll demand zero).

    Unknowns: u v w p q r phi, tailplane, throttle; equations: the eight derivatives u..theta and the airspeed.
    """
    c = RcamConstants.from_record(db["rcam"])
    tr = trim(c, float(db["trim_rcam_design"]["tas"]), float(db["trim_rcam_design"]["altitude"]))
    x0 = tr.state[0]
    h = x0[rcam.ALT]
    cas0 = float(atmosphere.cas_from_tas(80.0, h))
    sched = GainSchedule.from_record(db["fcl"])
    k = sched.at(sched.speed(cas0))
    theta0 = x0[rcam.THETA]

    def unpack(y):
        x = x0.copy()
        x[[rcam.U, rcam.V, rcam.W, rcam.P, rcam.Q, rcam.R, rcam.PHI]] = y[:7]
        x[rcam.THETA] = theta0
        x[rcam.ENG1] = x[rcam.ENG2] = y[8]
        ev = rcam.evaluate(x, np.zeros(8), c)  # for beta only
        roll = k["roll_rate_gain"] * x[rcam.P] + k["bank_gain"] * x[rcam.PHI]
        u = np.zeros(8)
        u[:4] = PANEL_SIDE * roll
        u[rcam.AIL_LI] = jam
        u[rcam.ELEVATOR] = y[7]
        u[rcam.RUDDER] = -k["sideslip_gain"] * ev.beta
        u[rcam.THROTTLE1] = u[rcam.THROTTLE2] = y[8]
        return x, u

    def equations(y):
        x, u = unpack(y)
        ev = rcam.evaluate(x, u, c)
        cas = atmosphere.cas_from_tas(ev.tas, h)
        return np.concatenate([ev.xdot[:8], [cas - cas0]])

    y0 = np.concatenate([x0[[rcam.U, rcam.V, rcam.W, rcam.P, rcam.Q, rcam.R, rcam.PHI]],
                         [tr.controls[0, rcam.ELEVATOR], tr.controls[0, rcam.THROTTLE1]]])
    sol = root(equations, y0, tol=1e-12)
    assert sol.success and np.abs(equations(sol.x)).max() < 1e-9
    x, u = unpack(sol.x)
    ev = rcam.evaluate(x, u, c)
    return {"phi": x[rcam.PHI], "beta": float(ev.beta), "ail_lo": u[rcam.AIL_LO], "ail_ri": u[rcam.AIL_RI],
            "ail_ro": u[rcam.AIL_RO], "rudder": u[rcam.RUDDER], "r": x[rcam.R], "elevator": u[rcam.ELEVATOR],
            "trim_elevator": tr.controls[0, rcam.ELEVATOR]}


def test_jammed_aileron_is_held_by_the_other_ailerons_and_the_rudder(db):
    """The seed paper's case, nominal run: the left inboard aileron solid-jammed at 5 deg in level flight. The
    laws hold the aircraft with the opposite and the outboard panels and the rudder, at a small steady bank
    and sideslip: the simulation settles where the steady-state equations put it."""
    onset = 2.0
    asm = assemble(db, "sc_base_calm", 1, extra_members=["f_ail_li_jam_small"],
                   overrides={"f_ail_li_jam_small.position": JAM, "f_ail_li_jam_small.onset": onset})
    log = ["act_ail_li.surface", "act_ail_lo.surface", "act_ail_ri.surface", "act_ail_ro.surface",
           "act_rud.surface", "rcam.phi", "rcam.beta", "rcam.r", "fcl.ail_li_cmd"]
    res = Engine(asm.graph).run(40.0, log=log)
    assert not res.diverged.any()
    end = {name: float(res[name][0, -1]) for name in log}
    want = jammed_equilibrium(db, JAM)

    assert end["act_ail_li.surface"] == pytest.approx(JAM, abs=1e-6)  # it got there and stayed
    # the jammed panel rolls right (trailing edge down on the left wing): the law answers with a positive
    # dA, the left outboard panel up and both right panels down, each by about the jam's share over theirs
    assert want["ail_lo"] < 0 and want["ail_ri"] > 0 and want["ail_ro"] > 0
    share = 0.2 * JAM / (0.3 + 0.2 + 0.3)  # rolling moment balance, to first order
    assert want["ail_ri"] == pytest.approx(share, rel=0.25)
    # the rudder takes the jam's adverse yaw and drag yaw, which pull the nose left (to the jammed side)
    assert want["rudder"] < 0
    # a small steady bank and sideslip: under a degree
    assert 0.02 * DEG < abs(want["phi"]) < 1.0 * DEG
    assert 0.01 * DEG < abs(want["beta"]) < 1.0 * DEG
    # the simulation settles at the equilibrium
    for name, key in (("act_ail_lo.surface", "ail_lo"), ("act_ail_ri.surface", "ail_ri"),
                      ("act_ail_ro.surface", "ail_ro"), ("act_rud.surface", "rudder"), ("rcam.phi", "phi"),
                      ("rcam.beta", "beta")):
        assert end[name] == pytest.approx(want[key], rel=0.05, abs=0.005 * DEG), name
    # the law is blind to the jam: it keeps commanding the jammed panel like the other left panel
    assert end["fcl.ail_li_cmd"] == pytest.approx(end["act_ail_lo.surface"], abs=0.01 * DEG)


@pytest.mark.slow
def test_ten_minutes_in_moderate_turbulence_over_16_seeds(db):
    """Hands-off level flight in moderate Dryden turbulence (mass, CG, actuators drawn per run): the laws keep
    the bank within 5 deg and the airspeed within 3 m/s of the trim, in every run.

    The airspeed is the aircraft's speed through the mean air mass: the scenario has no steady wind, so it is
    the speed over the ground. The true airspeed also carries the gust itself (sigma_u about 1.5 m/s at
    1000 ft, MIL-F-8785C's lowest at low altitude, correlated over L_u / V = 4 s), which no thrust can follow:
    its peaks over ten minutes reach 5 to 9 m/s whatever the laws do, and the test checks that it is the gust,
    not the aircraft, that moves it (the auto-thrust holds a complementary airspeed estimate, 40 s, so it
    does not chase the gusts)."""
    assert float(db["turb_moderate"].get("wind_speed", 0.0)) == 0.0
    asm = assemble(db, "sc_cruise_turbulence", 16, unit_points="random", seed=11)
    res = Engine(asm.graph).run(600.0, log=["rcam.phi", "rcam.tas", "rcam.ground_speed", "turb_moderate.gust"],
                                decimation=10)
    assert not res.diverged.any()
    phi = np.abs(res["rcam.phi"]).max(axis=1)
    assert phi.max() < 5 * DEG, np.degrees(phi)
    speed = res["rcam.ground_speed"].astype(float)
    dev = np.abs(speed - speed[:, :1]).max(axis=1)
    assert dev.max() < 3.0, dev
    gust_u = res["turb_moderate.gust"][:, :, 0].astype(float)
    assert gust_u.std(axis=1).min() > 1.0  # the turbulence was there: sigma_u about 1.5 m/s
    # the true airspeed moves with the gust, not with the aircraft: its deviation is the headwind gust's
    tas = res["rcam.tas"].astype(float)
    for i in range(len(tas)):
        assert np.corrcoef(tas[i] - tas[i, 0], -gust_u[i])[0, 1] > 0.8, i


@pytest.mark.slow
def test_every_nominal_run_flies_to_its_end(db):
    """Each scenario's nominal run (no uncertainty, no noise) to its full duration: no divergence, and the
    aircraft stays in RCAM's envelope."""
    for sid in scenario_ids(db):
        if Path(db[sid].location.file) != SHIPPED / "scenarios.xml" or sid == "sc_cruise_turbulence":
            continue
        asm = assemble(db, sid, 1)
        res = Engine(asm.graph).run(asm.scenario.duration, log=["rcam.tas", "rcam.phi", "rcam.altitude"],
                                    decimation=10)
        assert not res.diverged.any(), sid
        assert 60 < res["rcam.tas"].min() and res["rcam.tas"].max() < 120, sid
        assert np.abs(res["rcam.phi"]).max() < 35 * DEG, sid
