"""What the reference designs detect, with their shipped thresholds.

Default tier: nominal runs (no uncertainty, no noise, no turbulence) of the benchmark's scenarios and of the
pseudo-linear ones, the designs read from the database. Slow tier: the tuning and pseudo-linear campaigns
through the campaign runner and the figures of merit.

What the physics lets each design see (docs/reference-designs.md): the local monitor sees the rod, so a solid
jam and a runaway, and a liquid jam only in the moment its bias appears; it is blind to a disconnection. The
global filters see the aircraft's motion, so the three jamming cases of the seed paper in still air (their
threshold rises with the manoeuvres and the turbulence, so that they stay silent in turbulent flight, where
the rolling gusts hide those faults).
"""

import numpy as np
import pytest

from fes.db import load
from fes.graph.assemble import assemble
from fes.graph.engine import Engine


@pytest.fixture(scope="module")
def db():
    return load()


def first_alarms(db, scenario, designs, duration, mask=5.0):
    """{design: (first alarm time after ``mask`` (inf: none), alarm names, flags then)} in the nominal run."""
    asm = assemble(db, scenario, 1, extra_members=list(designs))
    log = [f"{d}.alarms" for d in designs]
    res = Engine(asm.graph).run(duration, log=log)
    out = {}
    for d in designs:
        a = np.asarray(res[f"{d}.alarms"][0])
        hits = np.flatnonzero(a.any(axis=1) & (res.time >= mask - 1e-9))
        out[d] = (res.time[hits[0]] if hits.size else np.inf, asm.graph.blocks[d].alarm_names,
                  a[hits[0]] if hits.size else None)
    return out


@pytest.mark.parametrize("scenario", ["sc_lateral_fault_free", "sc_lateral_fault_free_calm"])
def test_no_design_alarms_in_the_fault_free_lateral_flight(db, scenario):
    got = first_alarms(db, scenario, ["local_monitor", "hinf_global", "kalman_cusum"], 60.0)
    assert all(np.isinf(t) for t, _, _ in got.values()), got


#: the seed paper's three jamming cases in still air and their fault records
SEED_PAPER_CASES = {"sc_ail_li_liquid_jam": "f_ail_li_liquid_jam", "sc_ail_li_solid_jam": "f_ail_li_jam_small",
                    "sc_ail_li_disconnection": "f_ail_li_disconnection"}


@pytest.mark.parametrize("scenario", sorted(SEED_PAPER_CASES))
def test_the_global_filters_detect_the_seed_paper_s_jamming_cases_in_still_air(db, scenario):
    onset = float(db[SEED_PAPER_CASES[scenario]]["onset"])
    got = first_alarms(db, scenario, ["hinf_global", "kalman_cusum"], onset + 12.0)
    # the seed paper's nonlinear case: 0.6 s (liquid), 1.24 s (solid), 0.42 s (disconnection); its fault sizes
    # differ, so within 2 s for the H-infinity filter; the CUSUM integrates, slower, well inside the 30 s
    # the requirement allows
    for d, late in (("hinf_global", 2.0), ("kalman_cusum", 10.0)):
        t, names, flags = got[d]
        assert onset < t <= onset + late, (d, t)
        assert names == ["fault.act_ail_li"] and flags.all()


def test_the_local_monitor_catches_the_solid_jam_and_names_the_surface(db):
    onset = float(db["f_ail_li_jam_small"]["onset"])
    got = first_alarms(db, "sc_ail_li_solid_jam", ["local_monitor"], onset + 2.0)
    t, names, flags = got["local_monitor"]
    # the rod stops 2 deg away from where the model takes it: over 0.2 deg within 0.1 s at the rate limit
    assert onset <= t <= onset + 0.2
    assert [n for n, f in zip(names, flags) if f] == ["fault.act_ail_li"]


def test_the_local_monitor_catches_the_runaway_before_the_surface_has_run_5_deg(db):
    onset = float(db["f_ail_ro_runaway"]["onset"])
    got = first_alarms(db, "sc_ail_ro_runaway", ["local_monitor"], onset + 1.0)
    t, names, flags = got["local_monitor"]
    rate = float(db["act_ail_ro"]["rate_limit"])
    assert onset <= t <= onset + np.radians(5) / rate
    assert [n for n, f in zip(names, flags) if f] == ["fault.act_ail_ro"]


def test_the_local_monitor_is_blind_to_a_disconnection(db):
    got = first_alarms(db, "sc_ail_li_disconnection", ["local_monitor"], 60.0)
    assert np.isinf(got["local_monitor"][0])


def test_the_global_filters_see_the_three_faults_of_the_pseudo_linear_plant(db):
    designs = ["hinf_global_pl", "kalman_cusum_pl"]
    free = first_alarms(db, "sc_pl_fault_free", designs, 12.0, mask=1.0)
    assert all(np.isinf(t) for t, _, _ in free.values()), free
    for scenario in ("sc_pl_liquid_jam", "sc_pl_solid_jam", "sc_pl_disconnection"):
        got = first_alarms(db, scenario, designs, 12.0, mask=1.0)
        for d in designs:
            t, names, _ = got[d]
            assert 2.0 <= t <= 12.0, (scenario, d, t)
            assert names == ["fault.act_ail_li"]


@pytest.mark.slow
def test_on_the_tuning_set_no_design_raises_a_false_alarm_and_each_catches_the_faults_it_is_meant_for(
        db, tmp_path):
    from fes.campaign import run_campaign
    from fes.fdd.reference.tuning import tuning_spec
    from fes.fom import assess

    results = []
    for cid in ("tuning_fault_free", "tuning"):
        out = tmp_path / f"{cid}.h5"
        run_campaign(db, tuning_spec(db, cid), out, workers=2, progress=False)
        results.append(assess(out).document)
    for doc in results:
        for d in doc["designs"]:
            assert d["totals"]["false_alarm_runs"]["k"] == 0, d["id"]
    lm = next(d for d in results[1]["designs"] if d["id"] == "local_monitor")
    for sid in ("sc_ail_li_solid_jam", "sc_ail_li_jam_in_place", "sc_ail_ro_runaway"):
        st = lm["scenarios"][sid]
        assert st["missed_detections"]["k"] == 0, sid
    assert lm["scenarios"]["sc_ail_li_disconnection"]["detections"]["k"] == 0
    # the global filters: the seed paper's three cases in still air (a disconnection floating within a
    # fraction of a degree of the trim shows only in the manoeuvres, so not every run; the CUSUM, whose
    # threshold the turbulent runs set, misses some liquid jams of 0.5 to 1.1 deg)
    for did, rate in (("hinf_global", 0.95), ("kalman_cusum", 0.9)):
        d = next(x for x in results[1]["designs"] if x["id"] == did)
        for sid in SEED_PAPER_CASES:
            assert d["scenarios"][sid]["detections"]["rate"] >= rate, (did, sid)


@pytest.mark.slow
def test_the_pseudo_linear_assessment_gives_the_seed_paper_s_table_for_every_design(db, tmp_path):
    from fes.campaign import run_campaign
    from fes.fom import assess
    from fes.report import tables

    out = tmp_path / "pseudolinear.h5"
    run_campaign(db, "pseudolinear", out, workers=2, progress=False)
    a = assess(out)
    header, rows, any_paper = tables.pseudo_linear(a)
    assert any_paper
    cases = {(r[0], r[1].split(" ")[0]) for r in rows}
    for d in ("local_monitor_pl", "hinf_global_pl", "kalman_cusum_pl"):
        assert {(d, c) for c in ("liquid", "solid", "disconnection")} <= cases
    for d in a.document["designs"]:
        assert d["scenarios"]["sc_pl_fault_free"]["false_alarm_runs"]["k"] == 0, d["id"]
    by = {(r[0], r[1].split(" ")[0]): r for r in rows}
    # the 940 grid plants: the nominal plant (the design point) is the reference, not one of them
    assert by[("local_monitor_pl", "solid")][6] == "940 / 940"
    assert by[("local_monitor_pl", "disconnection")][6] == "0 / 940"
    for d in ("hinf_global_pl", "kalman_cusum_pl"):
        for c in ("liquid", "solid", "disconnection"):
            assert by[(d, c)][6] == "940 / 940", (d, c)
