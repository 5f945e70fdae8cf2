"""The FDD performance and robustness matrix and the leaderboard.

The matrix has, per design, one row per scenario (fault-free manoeuvres included) and one column per figure
of merit (:data:`COLUMNS`); each cell is checked against the scenario's requirement and is ``met``, ``not met``
or ``n/a`` (not applicable: a design that does not address the scenario's fault, a fault-free scenario's
detection columns, a figure the requirement does not ask for or the design does not provide).

The leaderboard ranks designs lexicographically, as the ADDSAFE assessment did: first the designs without a
missed detection and without a false alarm (then fewer such runs), then the mean detection time (the mean
over the scenarios the design addresses of each scenario's mean), then cost (filter states, then the
measured time per step per run). A design that addresses none of the campaign's faults comes after those that
address one: silence is not a detection.
"""

from __future__ import annotations

import math

from ..words import counted

MET, NOT_MET, NA = "met", "not met", "n/a"

#: figures of merit, the matrix's columns
COLUMNS = ("false alarms", "missed detections", "detection time", "isolation", "estimation", "tracking")


def _cell(status: str, value: str, note: str = "") -> dict:
    return {"status": status, "value": value, "note": note}


def matrix_row(stats: dict, req, applicable: bool, design: dict) -> dict[str, dict]:
    """The cells of one (scenario, design): ``column -> {status, value, note}``."""
    cells = _detection_cells(stats, req, applicable)
    cells["tracking"] = _tracking_cell(stats, req, design)
    return cells


def _tracking_cell(stats: dict, req, design: dict) -> dict:
    """The flight kept: a closed-loop design's (a passive one does not fly the aircraft)."""
    if req.tracking is None:
        return _cell(NA, "", "no requirement")
    if not design.get("closed_loop"):
        return _cell(NA, "", "a passive design does not fly the aircraft")
    tr = stats.get("tracking")
    # a closed-loop design flies its own simulation: a run that diverged there kept no flight (its scores leave
    # it out; this cell does not)
    diverged = int(stats["excluded"].get("diverged", 0))
    if stats["scored"] == 0 and not diverged:
        return _cell(NA, "no scored run")
    if not tr:
        return _cell(NOT_MET, f"{diverged} run(s) diverged" if diverged else "not logged", req.tracking)
    unit = f" {tr['unit']}" if tr.get("unit") not in (None, "", "1", "any") else ""
    value = f"max {tr['max']:.3g}{unit} (run {tr['worst_run']}), mean {tr['mean']:.3g}{unit}"
    if diverged:
        value += f"; {diverged} run(s) diverged"
    return _cell(MET if tr["max"] <= req.tracking_error and not diverged else NOT_MET, value, req.tracking + unit)


def _detection_cells(stats: dict, req, applicable: bool) -> dict[str, dict]:
    """The cells of the columns before ``tracking``."""
    cells = {}
    n = stats["scored"]
    fa = stats["false_alarm_runs"]
    if n == 0:
        why = ", ".join(f"{v} {k}" for k, v in stats["excluded"].items()) or "no run"
        for c in COLUMNS[:-1]:
            cells[c] = _cell(NOT_MET if c == "false alarms" else NA, "no scored run", why)
        return cells
    cells["false alarms"] = _cell(MET if fa["k"] <= req.false_alarms else NOT_MET, f"{fa['k']}/{fa['n']}",
                                  f"{stats['false_alarm_events']} event(s), {stats['exposure_h']:.3g} h exposure")
    faulty = stats["faulty_runs"]
    if faulty == 0 or not applicable:
        why = "fault-free scenario" if faulty == 0 else "the design does not address this fault"
        for c in COLUMNS[1:-1]:
            cells[c] = _cell(NA, "", why)
        cl = stats.get("disturbance_classified")
        if faulty == 0 and cl is not None:
            # a disturbance scenario: the isolation column scores the design's diagnosis "disturbance"
            cells["isolation"] = _cell(MET if cl["k"] == cl["n"] else NOT_MET, f"{cl['k']}/{cl['n']} disturbance",
                                       "classified as a disturbance, no fault alarm")
        return cells
    md = stats["missed_detections"]
    not_excited = stats["missed_not_excited"]
    cells["missed detections"] = _cell(MET if md["k"] <= req.missed_detections else NOT_MET, f"{md['k']}/{md['n']}",
                                       f"{not_excited} missed run(s) without excitation" if not_excited else "")
    dt = stats["detection_time_s"]
    if dt["n"] == 0:
        cells["detection time"] = _cell(NOT_MET, "no detection")
    else:
        bound = req.detection_time
        ok = (dt["max"] <= bound) if bound is not None else md["k"] <= req.missed_detections
        if bound is not None:
            what = f"max <= {bound:g} s"
        else:  # no bound of its own: met with the detections in the window (the times are of those detected)
            what = "within the window" if ok else f"{md['k']} run(s) not detected within the window"
        cells["detection time"] = _cell(MET if ok else NOT_MET, f"mean {dt['mean']:.3g} s, max {dt['max']:.3g} s", what)
    iso = stats["isolation"]
    isolates = iso is not None
    if req.isolation is False or (not isolates and req.isolation is None):
        cells["isolation"] = _cell(NA, "", "detection only" if not isolates else "not required")
    elif not isolates:
        cells["isolation"] = _cell(NOT_MET, "detection only", "the requirement asks for isolation")
    else:
        k_det = stats["detections"]["k"]
        ok_iso = iso["k"]
        if k_det == 0:  # nothing to isolate: the detection columns say the design missed every run
            cells["isolation"] = _cell(NA, "", "no detection")
        else:
            cells["isolation"] = _cell(MET if ok_iso >= k_det else NOT_MET, f"{ok_iso}/{k_det} detected",
                                       "correct class and target at the first isolating alarm")
    est = stats.get("estimation")
    if not est or req.estimation_error is None:
        cells["estimation"] = _cell(NA, "" if not est else ", ".join(
            f"{k} rms {v['mean_rms']:.3g}" for k, v in est.items() if v["mean_rms"] is not None),
            "no estimate" if not est else "no requirement")
    else:
        worst = [v["max_rms"] for v in est.values() if v["max_rms"] is not None]
        if not worst:
            cells["estimation"] = _cell(NOT_MET, "no estimate matched a fault parameter")
        else:
            w = max(worst)
            cells["estimation"] = _cell(MET if w <= req.estimation_error else NOT_MET, f"max rms {w:.3g}",
                                        f"<= {req.estimation_error:g}")
    return cells


def leaderboard(per_design: list[dict]) -> list[dict]:
    """Rank designs: ``per_design`` entries hold ``design``, ``missed``, ``false_alarm_runs``, ``failed_runs``
    (runs in which the design failed, which are not scored: each counts against it as a missed detection or a
    false alarm does; absent: 0), ``mean_detection_time_s`` (None: no detection), ``states`` and
    ``time_per_step_per_run_s`` (None: unknown).

    Returns the entries sorted, each with its ``rank`` (1-based) and the ``key`` it was ranked by.
    """
    def num(v):
        return math.inf if v is None else float(v)

    faults_to_address = any(int(e.get("fault_scenarios_addressed", 0)) > 0 for e in per_design)

    def key(e):
        violations = int(e["missed"]) + int(e["false_alarm_runs"]) + int(e.get("failed_runs", 0))
        # a design that addresses none of the campaign's faults detects nothing: it cannot lead by silence
        idle = faults_to_address and int(e.get("fault_scenarios_addressed", 0)) == 0
        return (0 if violations == 0 and not idle else 1, int(idle), violations, num(e["mean_detection_time_s"]),
                num(e["states"]), num(e["time_per_step_per_run_s"]), e["design"])

    ranked = sorted(per_design, key=key)
    out = []
    for i, e in enumerate(ranked):
        k = key(e)
        out.append({**e, "rank": i + 1, "clean": k[0] == 0,
                    "key": [None if isinstance(v, float) and math.isinf(v) else v for v in k[:-1]]})
    return out


def not_clean_reasons(entry: dict) -> list[str]:
    """Why a :func:`leaderboard` entry is not clean, in words, from what its ``key`` counts: idle (it addresses
    none of the campaign's fault scenarios while another design does), then each kind of violation (missed
    detections, runs with a false alarm, runs in which the design failed); empty for a clean entry."""
    out = []
    if entry["key"][1]:
        out.append("idle: it addresses none of the campaign's fault scenarios")
    missed, fa, failed = (int(entry.get(k, 0)) for k in ("missed", "false_alarm_runs", "failed_runs"))
    if missed:
        out.append(counted(missed, "missed detection"))
    if fa:
        out.append("a false alarm in " + counted(fa, "run"))
    if failed:
        out.append("failed in " + counted(failed, "run") + " (not scored)")
    return out
