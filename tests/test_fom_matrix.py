"""The performance and robustness matrix (met / not met / not applicable against the requirement records) and
the lexicographic leaderboard, on a synthetic campaign with known answers."""

from __future__ import annotations

import pytest

from fes.fom.assessment import assess
from fes.fom.matrix import MET, NA, NOT_MET, leaderboard

from fom_support import design, fault, pulse, requirement, scenario, write_results

N = 4
DESIGNS = [design("fast", ("jam.act_x",), cost={"states": 10}), design("slow", ("jam.act_x",), cost={"states": 2}),
           design("noisy", ("any",), cost={"states": 1}), design("lateral", ("jam.act_z",), cost={"states": 1}),
           design("tie", ("jam.act_x",), cost={"states": 4})]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    free = scenario("free", N, requirements=[requirement("req_free")])
    jam = scenario("jam_x", N, members=[fault("f", target="act_x", onset=10.0)],
                   requirements=[requirement("req_jam", detection_window=5.0, detection_time=1.5, isolation=1)])
    ev = []
    for i in range(N):
        r = N + i
        ev += pulse(r, 11.0, design=0) + pulse(r, 12.0, design=1) + pulse(r, 10.5, design=2) + pulse(r, 11.0, design=4)
    ev += pulse(0, 5.0, design=2)   # the noisy design's false alarm in the fault-free scenario
    return write_results(tmp_path_factory.mktemp("mx") / "r.h5", [free, jam], DESIGNS, ev)


@pytest.fixture(scope="module")
def doc(results):
    return assess(results).document


def _cells(doc, scen, des):
    return next(r["cells"] for r in doc["matrix"]["rows"] if r["scenario"] == scen and r["design"] == des)


def test_fault_free_scenario_has_only_false_alarms(doc):
    for d in DESIGNS:
        c = _cells(doc, "free", d["id"])
        assert [c[k]["status"] for k in ("missed detections", "detection time", "isolation", "estimation")] == [NA] * 4
    assert _cells(doc, "free", "noisy")["false alarms"]["status"] == NOT_MET
    assert _cells(doc, "free", "noisy")["false alarms"]["value"] == "1/4"
    assert _cells(doc, "free", "fast")["false alarms"]["status"] == MET


def test_design_that_does_not_address_the_fault_is_not_applicable(doc):
    c = _cells(doc, "jam_x", "lateral")
    assert c["false alarms"]["status"] == MET
    assert {c[k]["status"] for k in ("missed detections", "detection time", "isolation")} == {NA}
    assert "does not address" in c["missed detections"]["note"]


def test_cells_against_the_requirement(doc):
    fast, slow, noisy = (_cells(doc, "jam_x", d) for d in ("fast", "slow", "noisy"))
    assert fast["missed detections"]["status"] == MET and fast["detection time"]["status"] == MET
    assert slow["missed detections"]["status"] == MET
    assert slow["detection time"]["status"] == NOT_MET          # 2 s > the 1.5 s bound
    assert fast["isolation"]["status"] == MET
    assert noisy["isolation"]["status"] == NOT_MET              # detection only, the requirement asks isolation
    assert fast["estimation"]["status"] == NA


def test_leaderboard_is_lexicographic(doc):
    board = doc["leaderboard"]
    assert [e["design"] for e in board] == ["tie", "fast", "slow", "noisy", "lateral"]
    assert [e["rank"] for e in board] == [1, 2, 3, 4, 5]
    assert [e["clean"] for e in board] == [True, True, True, False, False]
    assert board[0]["mean_detection_time_s"] == pytest.approx(1.0)
    assert board[3]["false_alarm_runs"] == 1 and board[4]["fault_scenarios_addressed"] == 0
    # what the missed detections count over: the faulty runs of the scenarios each design addresses
    assert board[4]["addressed_runs"] == 0 and all(e["addressed_runs"] > 0 for e in board[:4])


def test_the_text_leaderboard_says_why_a_design_is_not_clean(results, capsys):
    from fes.cli import main

    assert main(["fom", str(results)]) == 0
    out = capsys.readouterr().out
    assert "  1. tie: clean, missed 0 of" in out
    assert "  4. noisy: NOT clean (a false alarm in 1 run), missed 0 of" in out
    assert "  5. lateral: NOT clean (idle: it addresses none of the campaign's fault scenarios), missed 0 of 0 " in out


def test_not_clean_reasons_name_each_violation_the_key_counts():
    from fes.fom.matrix import not_clean_reasons

    def e(name, **kw):
        return {"design": name, "missed": 0, "false_alarm_runs": 0, "mean_detection_time_s": 1.0, "states": 1,
                "time_per_step_per_run_s": None, "fault_scenarios_addressed": 1, **kw}

    board = {x["design"]: x for x in leaderboard([e("clean"), e("bad", missed=2, false_alarm_runs=3, failed_runs=1),
                                                  e("idle", fault_scenarios_addressed=0)])}
    assert not_clean_reasons(board["clean"]) == []
    assert not_clean_reasons(board["bad"]) == ["2 missed detections", "a false alarm in 3 runs",
                                               "failed in 1 run (not scored)"]
    assert not_clean_reasons(board["idle"]) == ["idle: it addresses none of the campaign's fault scenarios"]


def test_leaderboard_order_of_criteria():
    def e(name, missed=0, fa=0, t=1.0, states=1, tps=None, addressed=1):
        return {"design": name, "missed": missed, "false_alarm_runs": fa, "mean_detection_time_s": t,
                "states": states, "time_per_step_per_run_s": tps, "fault_scenarios_addressed": addressed}

    board = leaderboard([e("fast_but_missed", missed=1, t=0.1), e("slow_clean", t=9.0), e("big", t=1.0, states=20),
                         {**e("failed_once", t=0.1), "failed_runs": 1}, {**e("failed_twice", t=0.1), "failed_runs": 2},
                         e("small", t=1.0, states=2), e("unknown_cost", t=1.0, states=None),
                         e("timed", t=1.0, states=2, tps=1e-6), e("fa2", fa=2, t=0.1), e("fa1", fa=1, t=5.0)])
    # clean first (then by detection time, then states, then time per step), then by number of violations
    # (a run in which the design failed counts as one violation: it was not scored, so it cannot be clean)
    assert [x["design"] for x in board] == ["timed", "small", "big", "unknown_cost", "slow_clean", "failed_once",
                                            "fast_but_missed", "fa1", "fa2", "failed_twice"]


def test_runs_of_a_fault_the_design_does_not_address_are_not_missed(doc):
    """The lateral design's jam_x runs: not missed, in no detection figure, its false alarms still counted."""
    lateral = next(d for d in doc["designs"] if d["id"] == "lateral")
    st = lateral["scenarios"]["jam_x"]
    assert st["faulty_runs"] == N and st["addressed_runs"] == 0 and not st["applicable"]
    assert (st["missed_detections"]["k"], st["missed_detections"]["n"]) == (0, 0)
    assert st["detection_time_s"]["n"] == 0
    assert lateral["totals"]["missed_detections"]["n"] == 0 and lateral["totals"]["addressed_runs"] == 0
    assert lateral["totals"]["false_alarm_runs"]["n"] == 2 * N
    fast = next(d for d in doc["designs"] if d["id"] == "fast")
    assert fast["totals"]["addressed_runs"] == N and fast["totals"]["missed_detections"]["n"] == N


def test_isolation_with_no_detection_is_not_applicable(tmp_path):
    jam = scenario("jam_x", N, members=[fault("f", target="act_x", onset=10.0)],
                   requirements=[requirement("req_jam", detection_window=5.0, isolation=1)])
    a = assess(write_results(tmp_path / "s.h5", [jam], [design("silent", ("jam.act_x",))], []))
    c = _cells(a.document, "jam_x", "silent")
    assert c["missed detections"]["status"] == NOT_MET and c["missed detections"]["value"] == f"{N}/{N}"
    assert c["isolation"]["status"] == NA and c["isolation"]["note"] == "no detection"
    assert a.per_run("silent")[0]["missed"] and a.per_run("silent")[0]["addressed"]


def test_a_scenario_drawing_one_of_two_faults_addresses_per_run(tmp_path):
    """Runs draw the fault on act_x or the one on act_y (their enable): the act_x monitor is scored on its two
    runs, which it detects, and not missed on the two others."""
    mix = scenario("mix", N, members=[fault("fx", target="act_x", onset=10.0), fault("fy", target="act_y", onset=10.0)],
                   parameters={"fx.enable": [1, 1, 0, 0], "fy.enable": [0, 0, 1, 1]},
                   requirements=[requirement("req", detection_window=5.0)])
    a = assess(write_results(tmp_path / "mix.h5", [mix], [design("mon_x", ("jam.act_x",))],
                             pulse(0, 10.5) + pulse(1, 10.5)))
    dr = a.runs["mon_x"]
    assert list(dr.addressed) == [True, True, False, False] and not dr.missed.any()
    st = a.document["designs"][0]["scenarios"]["mix"]
    assert (st["missed_detections"]["k"], st["missed_detections"]["n"]) == (0, 2)
    assert st["cells"]["missed detections"]["status"] == MET


def test_detection_time_without_a_bound_says_what_was_not_detected(tmp_path):
    """With no detection_time of its own, the cell follows the detections in the window: its note names the
    runs not detected where it is not met (the times shown are those of the detected runs)."""
    jam = scenario("jam_x", N, members=[fault("f", target="act_x", onset=10.0)],
                   requirements=[requirement("req_jam", detection_window=5.0)])
    ev = [e for r in range(N) for e in pulse(r, 11.0, design=0)]  # "fast": every run within the window
    ev += [e for r in range(2) for e in pulse(r, 12.0, design=1)]  # "slow": two runs of four
    path = write_results(tmp_path / "r.h5", [jam], DESIGNS[:2], ev)
    doc = assess(path).document
    fast, slow = (_cells(doc, "jam_x", d) for d in ("fast", "slow"))
    assert fast["detection time"]["status"] == MET and fast["detection time"]["note"] == "within the window"
    assert slow["detection time"]["status"] == NOT_MET
    assert slow["detection time"]["note"] == f"{N - 2} run(s) not detected within the window"


def test_tracking_scores_the_flight_a_closed_loop_design_keeps(tmp_path):
    """The largest |signal - reference| from the onset (the masking time when fault-free; without a reference,
    the signal's own value there) to the end, against the requirement's bound: the closed-loop design's cell,
    n/a for a passive one; what happened before the onset does not count."""
    import numpy as np

    t = np.arange(31.0)
    cmd = np.full((3, t.size), 1000.0)
    dev = np.zeros((3, t.size))
    dev[0, t < 10] = 100.0  # before the onset: not scored
    dev[0, 20], dev[1, 25], dev[2, 10] = 5.0, 20.0, -30.0  # the onset's own sample counts
    track = requirement("req_track", tracking_signal="ac.h", tracking_reference="ac.h_cmd", tracking_error=25.0)
    jam = scenario("jam", 3, duration=30.0, members=[fault("f", onset=10.0)], requirements=[track], time=t,
                   traces={"ac.h": cmd + dev, "ac.h_cmd": cmd}, trace_units={"ac.h": "m"})
    level = np.full((2, t.size), 500.0)
    level[:, 3] = 550.0  # in the masking time
    level[0, 20], level[1, 8] = 507.0, 498.0
    hold = requirement("req_hold", tracking_signal="ac.h", tracking_error=10.0, masking_time=5.0)
    free = scenario("free", 2, duration=30.0, requirements=[hold], time=t, traces={"ac.h": level})
    designs = [design("ftfc", ("jam.act_x",), closed_loop=True), design("monitor", ("jam.act_x",))]
    a = assess(write_results(tmp_path / "r.h5", [jam, free], designs))
    cells = {(r["scenario"], r["design"]): r["cells"]["tracking"] for r in a.document["matrix"]["rows"]}
    assert cells["jam", "ftfc"]["status"] == NOT_MET and cells["jam", "ftfc"]["value"].startswith("max 30 m (run 2)")
    assert cells["free", "ftfc"]["status"] == MET and cells["free", "ftfc"]["value"].startswith("max 7 (run 3)")
    assert cells["jam", "monitor"]["status"] == NA and cells["free", "monitor"]["status"] == NA
    assert [r["tracking_error"] for r in a.per_run("ftfc")] == [5.0, 20.0, 30.0, 7.0, 2.0]
    # a closed-loop design's run that diverged kept no flight: the cell is not met, whatever the others kept
    c = assess(write_results(tmp_path / "d.h5", [jam, free], designs, run_status={4: "diverged"}))
    cell = next(r["cells"]["tracking"] for r in c.document["matrix"]["rows"] if r["scenario"] == "free"
                and r["design"] == "ftfc")
    assert cell["status"] == NOT_MET and cell["value"] == "max 7 (run 3), mean 7; 1 run(s) diverged"
    # a requirement without a tracking bound leaves the column out, as does one whose signal was not logged
    # (then, for the closed-loop design, not met: the campaign did not log what the requirement scores)
    other = scenario("other", 1, members=[fault("f", onset=10.0)], time=t,
                     requirements=[requirement("req_x", tracking_signal="ac.nope", tracking_error=1.0)])
    b = assess(write_results(tmp_path / "s.h5", [other, scenario("plain", 1, time=t)], designs))
    cells = {(r["scenario"], r["design"]): r["cells"]["tracking"] for r in b.document["matrix"]["rows"]}
    assert cells["other", "ftfc"]["status"] == NOT_MET and cells["other", "ftfc"]["value"] == "not logged"
    assert cells["plain", "ftfc"]["status"] == NA
    assert any("ac.nope not logged" in n for n in b.document["notes"])
