"""Per-run figures of merit on synthetic results files with known answers: rising-edge counting, masking,
windows, latched alarms, OR of alarm classes, isolation, exclusions, estimation, excitation, windows from
periods and angles."""

from __future__ import annotations

import numpy as np
import pytest

from fes.fom.assessment import assess
from fes.fom.events import context, score_design
from fes.fom.faults import EXCITATION_UNKNOWN
from fes.fom.results import ResultsError, load

from fom_support import DEG, actuator, design, fault, pulse, requirement, scenario, write_results

# design 0: alarms 0 jam.act_x, 1 jam.act_y, 2 any; design 1 ("lat") addresses another surface
MON, LAT, EST = 0, 1, 2
N_FREE, N_JAM = 6, 13


def _events():
    ev = []
    # fault-free scenario, runs 0..5, masking 2 s, t_end 30 s
    ev += pulse(1, 1.0, 1.5) + pulse(1, 3.0, 4.0) + pulse(1, 5.0, 6.0) + pulse(1, 7.0)   # masked, then 3
    ev += pulse(2, 0.5, 2.5, alarm=2)                                                  # high at t_mask: 1
    ev += pulse(3, 3.0, 5.0, alarm=0) + pulse(3, 4.0, 6.0, alarm=1) + pulse(3, 6.0, 7.0, alarm=2)  # OR: 1
    ev += pulse(4, 30.0)                                                               # at t_end: 1
    ev += pulse(5, 0.1)                                                                # latched in mask: 1
    # jam scenario, runs 6..18, onset 10 s, window 5 s
    j = N_FREE
    ev += pulse(j + 0, 12.0)
    ev += pulse(j + 1, 9.0, 9.5) + pulse(j + 1, 11.0)
    ev += pulse(j + 2, 16.0)
    ev += pulse(j + 3, 10.0)
    ev += pulse(j + 4, 15.0)
    ev += pulse(j + 5, 8.0)
    ev += pulse(j + 6, 11.0, alarm=1)
    ev += pulse(j + 7, 11.0, alarm=2) + pulse(j + 7, 12.0, alarm=0)
    ev += pulse(j + 8, 11.0, alarm=0) + pulse(j + 8, 11.0, alarm=1)
    ev += pulse(j + 9, 11.0)           # diverged: excluded
    ev += pulse(j + 10, 11.0)          # design failed: excluded
    ev += pulse(j + 11, 12.0, 13.0) + pulse(j + 11, 21.0)   # onset 20
    ev += pulse(j + 12, 25.0)          # fault disabled in this run: fault-free
    ev += pulse(j + 0, 12.0, design=EST, alarm=0)
    return ev


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    path = tmp_path_factory.mktemp("fom") / "results.h5"
    onset = np.full(N_JAM, 10.0)
    onset[11] = 20.0
    enable = np.ones(N_JAM)
    enable[12] = 0.0
    t = np.arange(0, 30.01, 0.5)
    est = np.full((N_JAM, len(t), 1), 0.05)
    est[0, t >= 12.0, 0] += 0.01
    est[0, t < 12.0, 0] = 5.0   # before the detection: not scored
    free = scenario("free", N_FREE, members=[actuator()], requirements=[requirement("req_free", masking_time=2.0)])
    jam = scenario("jam", N_JAM, members=[actuator(), fault("f_jam", position=0.05)],
                   requirements=[requirement("req_jam", detection_window=5.0, masking_time=2.0)],
                   parameters={"f_jam.onset": onset, "f_jam.enable": enable}, traces={"est.estimates": est}, time=t)
    designs = [design("mon", ("jam.act_x", "jam.act_y", "any"), cost={"states": 4, "inputs": 5, "outputs": 4}),
               design("lat", ("jam.act_z",), cost={"states": 2, "inputs": 5, "outputs": 2}),
               design("est", ("any",), estimates=("position.act_x",))]
    write_results(path, [free, jam], designs, _events(), masking_time=1.0,
                  run_status={N_FREE + 9: "diverged"}, design_status={(N_FREE + 10, MON): "failed"})
    return path


@pytest.fixture(scope="module")
def mon(synthetic):
    res = load(synthetic)
    return score_design(res, context(res), MON)


def _at(dr, run):
    i = int(np.flatnonzero(dr.run == run)[0])
    return {k: getattr(dr, k)[i] for k in ("status", "false_alarms", "first_false_alarm", "detected",
                                            "detection_time", "missed", "isolated", "isolation_time",
                                            "first_alarm", "exposure_s", "label", "faulty")}


def test_rising_edges_counted_after_masking(mon):
    r = _at(mon, 1)
    assert r["false_alarms"] == 3          # the pulse inside the masking time does not count
    assert r["first_false_alarm"] == 3.0
    assert _at(mon, 0)["false_alarms"] == 0


def test_latched_alarm_is_one_event(mon):
    assert _at(mon, 5)["false_alarms"] == 1     # raised at 0.1 s inside the masking time, still high after it
    assert _at(mon, 5)["first_false_alarm"] == 2.0
    assert _at(mon, N_FREE + 5)["false_alarms"] == 1   # latched at 8 s, before the onset


def test_alarm_high_across_the_masking_time_counts_once(mon):
    r = _at(mon, 2)
    assert r["false_alarms"] == 1 and r["first_false_alarm"] == 2.0


def test_or_of_alarm_classes_and_simultaneous_edges(mon):
    assert _at(mon, 3)["false_alarms"] == 1     # overlapping classes, a fall and a rise at the same sample


def test_fault_free_interval_is_closed_at_the_end(mon):
    assert _at(mon, 4)["false_alarms"] == 1


def test_detection_window_boundaries(mon):
    j = N_FREE
    assert _at(mon, j + 0)["detection_time"] == pytest.approx(2.0)
    assert _at(mon, j + 3)["detected"] and _at(mon, j + 3)["detection_time"] == 0.0     # at t_f
    assert _at(mon, j + 4)["detected"] and _at(mon, j + 4)["detection_time"] == pytest.approx(5.0)  # t_f + T_req
    r = _at(mon, j + 2)   # after the window: missed, and not a false alarm either
    assert r["missed"] and not r["detected"] and r["false_alarms"] == 0 and np.isnan(r["detection_time"])


def test_false_alarm_before_onset_then_detection(mon):
    r = _at(mon, N_FREE + 1)
    assert r["false_alarms"] == 1 and r["detected"] and r["detection_time"] == pytest.approx(1.0)


def test_alarm_already_high_at_onset_detects_nothing(mon):
    r = _at(mon, N_FREE + 5)
    assert r["missed"] and r["false_alarms"] == 1


def test_per_run_onset_and_enable(mon):
    r = _at(mon, N_FREE + 11)   # onset 20 s: the alarm at 12 s is a false alarm, 21 s a detection
    assert r["false_alarms"] == 1 and r["detection_time"] == pytest.approx(1.0) and r["exposure_s"] == 18.0
    r = _at(mon, N_FREE + 12)   # enable 0: a fault-free run
    assert not r["faulty"] and r["label"] == "none" and r["false_alarms"] == 1 and r["exposure_s"] == 28.0


def test_isolation(mon):
    j = N_FREE
    assert _at(mon, j + 0)["isolated"] == 1.0 and _at(mon, j + 0)["isolation_time"] == pytest.approx(2.0)
    assert _at(mon, j + 6)["isolated"] == 0.0 and _at(mon, j + 6)["first_alarm"] == "jam.act_y"
    r = _at(mon, j + 7)   # "any" first detects, the class comes a second later
    assert r["detection_time"] == pytest.approx(1.0) and r["isolated"] == 1.0 and r["isolation_time"] == pytest.approx(2.0)
    r = _at(mon, j + 8)   # two surfaces at the same sample: ambiguous, not isolated
    assert r["isolated"] == 0.0 and r["first_alarm"] == "jam.act_x+jam.act_y"
    assert _at(mon, j + 2)["isolated"] == 0.0   # missed: not isolated


def test_excluded_runs_are_counted_not_scored(mon):
    assert _at(mon, N_FREE + 9)["status"] == "diverged"
    assert _at(mon, N_FREE + 10)["status"] == "design failed"
    for run in (N_FREE + 9, N_FREE + 10):
        r = _at(mon, run)
        assert not r["detected"] and not r["missed"] and r["false_alarms"] == 0 and r["exposure_s"] == 0


def test_scenario_statistics(synthetic):
    a = assess(synthetic)
    mon = next(d for d in a.document["designs"] if d["id"] == "mon")
    jam = mon["scenarios"]["jam"]
    assert jam["scored"] == 11 and jam["excluded"] == {"diverged": 1, "design failed": 1}
    assert jam["faulty_runs"] == 10 and jam["fault_free_runs"] == 1
    assert jam["detections"]["k"] == 8 and jam["missed_detections"]["k"] == 2
    assert jam["false_alarm_runs"]["k"] == 4
    assert jam["false_alarm_events"] == 4
    # exposure: 9 faulty runs from 2 s to 10 s, one to 20 s, one fault-free run to 30 s
    assert jam["exposure_h"] == pytest.approx((9 * 8 + 18 + 28) / 3600)
    assert jam["isolation"]["k"] == 6          # runs 6, 7, 9, 10, 13, 17 of the jam scenario
    free = mon["scenarios"]["free"]
    assert free["false_alarm_events"] == 3 + 1 + 1 + 1 + 1
    assert free["exposure_h"] == pytest.approx(6 * 28 / 3600)
    assert free["false_alarms_per_hour"] == pytest.approx(7 / (6 * 28 / 3600))
    times = [2.0, 1.0, 0.0, 5.0, 1.0, 1.0, 1.0, 1.0]
    t = jam["detection_time_s"]
    assert t["mean"] == pytest.approx(np.mean(times)) and t["min"] == 0.0 and t["max"] == 5.0
    assert t["std"] == pytest.approx(np.std(times, ddof=1))
    assert t["p50"] == pytest.approx(1.0)


def test_confusion_matrix(synthetic):
    a = assess(synthetic)
    c = next(d for d in a.document["designs"] if d["id"] == "mon")["confusion"]
    counts = {(r, col): v for r, row in zip(c["rows"], c["counts"]) for col, v in zip(c["columns"], row)}
    assert counts[("solid_jam.act_x", "jam.act_x")] == 6
    assert counts[("solid_jam.act_x", "jam.act_y")] == 1
    assert counts[("solid_jam.act_x", "jam.act_x+jam.act_y")] == 1
    assert counts[("solid_jam.act_x", "(none)")] == 2
    assert sum(v for (r, _), v in counts.items() if r == "none") == N_FREE + 1


def test_estimation_rms_after_detection(synthetic):
    a = assess(synthetic)
    dr = a.runs["est"]
    i = int(np.flatnonzero(dr.run == N_FREE)[0])
    assert dr.estimate_names == ["position.act_x"]
    assert dr.estimation_rms[i, 0] == pytest.approx(0.01, rel=1e-5)   # float32 traces
    assert np.isnan(dr.estimation_rms[i + 1, 0])                        # no detection: no figure
    est = next(d for d in a.document["designs"] if d["id"] == "est")["scenarios"]["jam"]["estimation"]
    assert est["position.act_x"]["n"] == 1


def test_default_requirement_and_campaign_masking(tmp_path):
    """A file that records no requirements: window to the end of the run, the campaign's masking time."""
    path = write_results(tmp_path / "r.h5", [scenario("jam", 2, members=[fault("f", onset=10.0)])],
                         [design("mon")], pulse(0, 0.5, 0.8) + pulse(0, 1.5, 1.6) + pulse(0, 29.0) + pulse(1, 25.0),
                         masking_time=1.0)
    a = assess(path)
    dr = a.runs["mon"]
    assert list(dr.false_alarms) == [1, 0]
    assert dr.detection_time[0] == pytest.approx(19.0) and dr.detection_time[1] == pytest.approx(15.0)
    s = a.document["scenarios"][0]
    assert not s["requirement_recorded"] and s["requirement"]["id"] is None


def test_window_from_periods_and_angle(tmp_path):
    ofc = scenario("ofc", 2, members=[actuator(), fault("f", type="fault.actuator.ofc_liquid", onset=10.0,
                                                          frequency=2.0)],
                   requirements=[requirement(detection_periods=3.0)])
    run = scenario("run", 3, members=[actuator(rate_limit=25 * DEG), fault("g", type="fault.actuator.runaway",
                                                                            onset=10.0, rate=10 * DEG)],
                   requirements=[requirement(detection_angle=2 * DEG)],
                   parameters={"g.rate": np.array([10 * DEG, 0.0, 0.0]),
                               "act_x.rate_limit": np.array([np.nan, np.nan, 20 * DEG])})
    ev = pulse(0, 11.4) + pulse(1, 11.6) + pulse(2, 10.19) + pulse(3, 10.19) + pulse(4, 10.09)
    a = assess(write_results(tmp_path / "w.h5", [ofc, run], [design("mon")], ev))
    dr = a.runs["mon"]
    assert dr.window[:2] == pytest.approx([1.5, 1.5])                 # 3 periods of 2 Hz
    assert list(dr.detected[:2]) == [True, False]
    # 2 deg at the fault's 10 deg/s; at the nominal rate limit of 25 deg/s; at the run's own 20 deg/s
    assert dr.window[2:] == pytest.approx([0.2, 2 / 25, 2 / 20])
    assert list(dr.detected[2:]) == [True, False, True]


def test_excitation_from_the_command_trace(tmp_path):
    t = np.arange(0, 20.01, 0.1)
    cmd = np.full((3, len(t)), 0.1)
    cmd[1, t >= 12.0] += 1.0 * DEG
    cmd[2, t >= 16.0] += 1.0 * DEG     # after the window: not excited
    sc = scenario("jam", 3, duration=20.0, members=[actuator(), fault("f", onset=10.0)],
                  requirements=[requirement(detection_window=5.0)], traces={"fcl.x_cmd": cmd}, time=t)
    a = assess(write_results(tmp_path / "e.h5", [sc], [design("mon")], pulse(1, 12.5)))
    assert list(a.context.excited) == [0.0, 1.0, 0.0]
    s = a.document["scenarios"][0]
    assert s["not_excited_runs"] == [0, 2]
    st = a.document["designs"][0]["scenarios"]["jam"]
    assert st["missed_not_excited"] == 2
    assert "without excitation" in st["cells"]["missed detections"]["note"]


def test_the_command_s_noise_is_no_excitation_a_manoeuvre_is(tmp_path):
    """A command the laws pass the sensors' noise on to (0.07 deg rms at 50 Hz, a 0.21-deg peak now and then)
    does not excite a jam in place; the same noise with a 1-deg step of the command does."""
    t = np.arange(0, 20.01, 0.02)
    noise = np.random.default_rng(3).normal(0.0, 0.07 * DEG, (2, len(t)))
    cmd = 0.1 + noise
    cmd[1, t >= 12.0] += 1.0 * DEG
    assert np.abs(noise[0, t >= 10.0] - noise[0, np.searchsorted(t, 10.0)]).max() > 0.1 * DEG  # raw: "moved"
    sc = scenario("jam", 2, duration=20.0, members=[actuator(), fault("f", onset=10.0)],
                  requirements=[requirement(detection_window=5.0)], traces={"fcl.x_cmd": cmd}, time=t)
    a = assess(write_results(tmp_path / "n.h5", [sc], [design("mon")]))
    assert list(a.context.excited) == [0.0, 1.0]


def test_excitation_unknown_without_the_command(tmp_path):
    """Unknown (the command not logged) is told apart from not applicable (a runaway excites itself) and from
    known, per scenario and in the design's totals."""
    t = np.arange(0, 20.01, 0.1)
    unknown = scenario("jam", 1, members=[actuator(), fault("f", onset=10.0)])
    known = scenario("jam_logged", 2, duration=20.0, members=[actuator(), fault("f", onset=10.0)],
                     traces={"fcl.x_cmd": np.full((2, len(t)), 0.1)}, time=t)
    runaway = scenario("run", 2, members=[actuator(), fault("g", type="fault.actuator.runaway", onset=10.0,
                                                               rate=10 * DEG)])
    a = assess(write_results(tmp_path / "u.h5", [unknown, known, runaway], [design("mon")]))
    assert a.context.excited[0] == EXCITATION_UNKNOWN
    assert list(a.context.excited[1:3]) == [0.0, 0.0] and np.isnan(a.context.excited[3:]).all()
    assert any("excitation unknown" in n for n in a.document["notes"])
    d = a.document["designs"][0]
    assert [d["scenarios"][s]["excitation_unknown_runs"] for s in ("jam", "jam_logged", "run")] == [1, 0, 0]
    assert d["totals"]["excitation_unknown_runs"] == 1
    assert [r["excited"] for r in a.per_run("mon")] == ["unknown", False, False, None, None]


def test_bad_files_are_clear_errors(tmp_path):
    with pytest.raises(ResultsError, match="no such file"):
        load(tmp_path / "missing.h5")
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(ResultsError, match="cannot be read as HDF5"):
        load(tmp_path / "text.h5")
    import h5py

    with h5py.File(tmp_path / "other.h5", "w") as f:
        f.attrs["format"] = "something"
    with pytest.raises(ResultsError, match="not a FES campaign results file"):
        load(tmp_path / "other.h5")
    with h5py.File(tmp_path / "partial.h5", "w") as f:
        f.attrs.update(format="fes-results", format_version="1", complete=False)
    with pytest.raises(ResultsError, match="not complete"):
        load(tmp_path / "partial.h5")
    with h5py.File(tmp_path / "newer.h5", "w") as f:
        f.attrs.update(format="fes-results", format_version="2", complete=True)
    with pytest.raises(ResultsError, match="results of format version '2', which this FES does not read"):
        load(tmp_path / "newer.h5")


def test_edges_exactly_at_the_masking_time(tmp_path):
    """A fall at t_mask leaves no false alarm; a rise at t_mask is one; float noise in edge times is ignored."""
    ev = pulse(0, 1.0, 2.0) + pulse(1, 2.0) + pulse(2, 1.0, 2.0 + 1e-12) + pulse(3, 1.0, 2.0 - 1e-12) + \
        pulse(4, 10.0 - 1e-12)
    sc = scenario("s", 5, members=[fault("f", onset=10.0)], requirements=[requirement(masking_time=2.0,
                                                                                      detection_window=1.0)])
    dr = assess(write_results(tmp_path / "m.h5", [sc], [design("mon")], ev)).runs["mon"]
    assert list(dr.false_alarms) == [0, 1, 0, 0, 0]
    assert dr.detected[4] and dr.detection_time[4] == pytest.approx(0.0, abs=1e-9)


def test_a_requirement_without_a_masking_time_takes_the_campaign_s(tmp_path):
    """req_disturbance gives no masking time (the catalogue's default fills the record): the campaign's applies,
    100 s for the B747's filters; req_jamming's own 5 s stays."""
    from fes.campaign.spec import record_to_dict
    from fes.db import load
    from fes.fom.requirements import from_record

    db = load()
    disturbance, jamming = (from_record(record_to_dict(db[r])) for r in ("req_disturbance", "req_jamming"))
    assert disturbance.masking_time is None and disturbance.disturbance
    assert jamming.masking_time == 5.0
    stored = record_to_dict(db["req_disturbance"])["parameters"]["masking_time"]
    sc = scenario("gust", 2, requirements=[requirement("req_disturbance", disturbance=1.0)])
    sc["requirements"][0]["parameters"]["masking_time"] = stored
    a = assess(write_results(tmp_path / "m.h5", [sc], [design("mon")], masking_time=100.0))
    assert list(a.context.t_mask) == [100.0, 100.0]


def test_a_requirement_s_zeros_leave_out_a_window_but_are_values_of_masking_and_excitation():
    """As the catalogue says: 0 leaves a kind of window or a bound out, while a masking time or an excitation
    threshold of 0 is the value itself (no masking; any movement of the command excites), not the default."""
    from fes.fom.requirements import DEFAULT, from_record

    zeros = {name: {"value": 0.0} for name in ("detection_window", "detection_time", "masking_time",
                                               "excitation_threshold")}
    req = from_record({"id": "r", "parameters": zeros})
    assert req.detection_window is None and req.detection_time is None
    assert req.masking_time == 0.0 and req.excitation_threshold == 0.0 != DEFAULT.excitation_threshold


def test_the_nominal_run_is_the_reference_not_a_draw(tmp_path):
    """Where a scenario has sampled runs, its nominal run (nominal parameters, noise and turbulence off: in a
    turbulence scenario, a calm flight) keeps its own figures under status "nominal" and counts in no
    statistic; a scenario flown with its nominal run alone scores it."""
    jam = scenario("jam", 4, members=[actuator(), fault("f_jam", position=0.05)], nominal_first=True,
                   requirements=[requirement("req_jam", detection_window=5.0)],
                   parameters={"f_jam.onset": np.full(4, 10.0)})
    alone = scenario("alone", 1, members=[actuator(), fault("f_jam", position=0.05)], nominal_first=True,
                     requirements=[requirement("req_jam", detection_window=5.0)],
                     parameters={"f_jam.onset": np.full(1, 10.0)})
    path = write_results(tmp_path / "n.h5", [jam, alone], [design("mon")],
                         pulse(0, 11.0) + pulse(1, 12.0) + pulse(4, 13.0))
    a = assess(path)
    dr = a.runs["mon"]
    assert list(dr.status) == ["nominal", "scored", "scored", "scored", "scored"]
    assert dr.detection_time[0] == pytest.approx(1.0)  # its own figures, shown per run
    st = next(d for d in a.document["designs"] if d["id"] == "mon")["scenarios"]
    assert st["jam"]["scored"] == 3 and st["jam"]["excluded"] == {"nominal": 1}
    assert (st["jam"]["detections"]["k"], st["jam"]["missed_detections"]["k"]) == (1, 2)
    assert st["jam"]["detection_time_s"]["mean"] == pytest.approx(2.0)
    assert st["alone"]["scored"] == 1 and st["alone"]["detection_time_s"]["mean"] == pytest.approx(3.0)


def test_a_fault_free_scenario_s_requirement_reads_as_its_false_alarms_alone(synthetic, tmp_path):
    summaries = {s["id"]: s["requirement_summary"] for s in assess(synthetic).document["scenarios"]}
    assert summaries == {"free": "0 false-alarm run(s) allowed",
                         "jam": "detect within 5 s, 0 false-alarm run(s) and 0 missed allowed"}
    gust = scenario("gust", 2, requirements=[requirement("req_disturbance", disturbance=1.0)])
    a = assess(write_results(tmp_path / "g.h5", [gust], [design("mon")]))
    assert a.document["scenarios"][0]["requirement_summary"] == (
        "0 false-alarm run(s) allowed, the disturbance is not a fault: a design's disturbance class is the right "
        "diagnosis")
