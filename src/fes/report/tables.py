"""The report's tables as plain rows (header + rows of text), shared by the HTML and the PDF: leaderboard,
scenarios and requirements, detection-time statistics, false alarms, the pseudo-linear table in the seed
paper's layout, confusion matrices, the performance matrix per design, the designs, provenance.
"""

from __future__ import annotations

import json

from ..fom.assessment import Assessment
from ..fom.matrix import COLUMNS
from ..fom.text import fmt
from ..words import counted

#: how the leaderboard ranks (:func:`fes.fom.matrix.leaderboard`), as the report says it
LEADERBOARD_RULE = ("Ranked lexicographically, as the ADDSAFE assessment: first the designs with no missed detection, "
                    "no false alarm and no run in which the design failed (then fewer such runs; a design that "
                    "addresses none of the campaign's faults after those that address one), then the mean "
                    "detection time (mean over the fault scenarios a design addresses), then cost (filter states, "
                    "then measured time per step per run).")
#: what a cell of the performance matrix says
MATRIX_NOTE = ("Each cell is checked against the scenario's requirement: met, not met, or n/a (the design does not "
               "address the scenario's fault, a fault-free scenario's detection columns, or a figure the requirement "
               "does not ask for), with its value and note.")
#: what the detection-time, false-alarm and isolation tables hold (the HTML's and the PDF's text)
DETECTION_NOTE = ("Over the scored faulty runs of each scenario a design addresses. Std is the sample standard "
                  "deviation (none for a single detection); missed detections with their exact one-sided 95 % "
                  "Clopper-Pearson upper bound. A design raises its alarms at its sample hits, so a detection time "
                  "is known to one sample time (the resolution column).")
FALSE_ALARMS_NOTE = ("Over every scored run (fault-free runs, and faulty runs before the onset). Rates with exact "
                     "Clopper-Pearson 95 % intervals, two-sided and one-sided upper (with zero events in N runs the "
                     "one-sided bound is 1 - 0.05^(1/N)). False alarms per hour use the fault-free flight time after "
                     "the masking time as exposure, with the exact one-sided 95 % Poisson upper bound.")
ISOLATION_NOTE = ("Confusion matrix per design over the scored runs: the true fault (mode.target, none when "
                  "fault-free) against the alarm classes raised first (in the detection window; after the masking "
                  "time in a fault-free run).")

#: The seed paper's published pseudo-linear results (H-infinity global filter, 16 states, 10 inputs, 1 output,
#: 509 LTI plants of the Airbus benchmark, fault at t = 2 s): mean, min, max, std of the detection time (s).
#: Context only: another aircraft model, other fault sizes.
PAPER_PSEUDO_LINEAR = {
    "liquid_jam": ("liquid", 0.4904, 0.3800, 0.7200, 0.0616),
    "solid_jam": ("solid", 0.8996, 0.7100, 1.4300, 0.1228),
    "disconnection": ("disconnection", 0.3263, 0.2700, 0.4300, 0.0309),
}
PAPER_SOURCE = ("seed paper (ADDSAFE, H-infinity global filter, 509 LTI plants, fault at 2 s; "
                "nonlinear simulator at one flight condition: liquid 0.6 s, solid 1.24 s, disconnection 0.42 s)")


def pseudo_linear_note(any_paper: bool) -> str:
    """What the pseudo-linear table holds, and where the paper's numbers beside it come from."""
    text = ("Detection time per case of the scenarios flown on the grid of linear plants, in the seed paper's layout "
            "(mean, min, max, std).")
    return text + (f" The paper's numbers are shown as context only: {PAPER_SOURCE}; other aircraft model, other "
                   "fault sizes." if any_paper else "")


def _ci(r: dict) -> str:
    lo, hi = r["ci95_two_sided"]
    return f"[{fmt(lo)}, {fmt(hi)}]"


def leaderboard(a: Assessment) -> tuple[list[str], list[list[str]]]:
    header = ["rank", "design", "no missed, no false alarm", "missed / faulty runs addressed", "false-alarm runs",
              "false alarms / h", "mean detection time [s]", "fault scenarios addressed", "cells not met",
              "states / inputs / outputs (residuals + alarms + estimates)", "time per step per run [us]"]
    rows = []
    for e in a.document["leaderboard"]:
        tps = e["time_per_step_per_run_s"]
        rows.append([str(e["rank"]), e["design"], "yes" if e["clean"] else "no",
                     f"{e['missed']} / {e['addressed_runs']}",
                     str(e["false_alarm_runs"]), fmt(e["false_alarms_per_hour"]), fmt(e["mean_detection_time_s"]),
                     str(e["fault_scenarios_addressed"]), str(e["cells_not_met"]),
                     f"{fmt(e['states'])} / {fmt(e['inputs'])} / {fmt(e['outputs'])}",
                     fmt(None if tps is None else tps * 1e6)])
    return header, rows


def scenarios(a: Assessment) -> tuple[list[str], list[list[str]]]:
    header = ["scenario", "faults", "runs (faulty)", "requirement", "status", "runs without excitation"]
    rows = []
    for s in a.document["scenarios"]:
        faults = ", ".join(f"{f['mode']} on {f['target']}" for f in s["faults"]) or "none (fault-free)"
        status = ", ".join(f"{v} {k}" for k, v in s["status"].items())
        ne = s["not_excited_runs"]
        rows.append([s["id"] + (f": {s['description']}" if s["description"] else ""), faults,
                     f"{s['runs']} ({s['faulty_runs']})", s["requirement_summary"]
                     + ("" if s["requirement_recorded"] else " (file records no requirements)"), status,
                     (", ".join(map(str, ne[:20])) + (" ..." if len(ne) > 20 else "")) if ne else "none"])
    return header, rows


def detection(a: Assessment) -> tuple[list[str], list[list[str]]]:
    header = ["scenario", "design", "detected / faulty", "missed (95 % upper)", "mean [s]", "min [s]", "max [s]",
              "std [s]", "p50 [s]", "p95 [s]", "isolated", "resolution [s]"]
    rows = []
    for d in a.document["designs"]:
        for sid, st in d["scenarios"].items():
            if not st["faulty_runs"] or not st["applicable"]:
                continue
            t = st["detection_time_s"]
            md = st["missed_detections"]
            iso = st["isolation"]
            rows.append([sid, d["id"], f"{st['detections']['k']} / {st['faulty_runs']}",
                         f"{md['k']} ({fmt(md['upper95_one_sided'])})", fmt(t["mean"], 4), fmt(t["min"], 4),
                         fmt(t["max"], 4), fmt(t["std"], 3), fmt(t["p50"], 4), fmt(t["p95"], 4),
                         f"{iso['k']} / {iso['n']}" if iso else "detection only", fmt(d["sample_time_s"])])
    return header, rows


def false_alarms(a: Assessment) -> tuple[list[str], list[list[str]]]:
    header = ["design", "scored runs", "false-alarm runs", "rate 95 % two-sided", "rate 95 % one-sided upper",
              "events", "exposure [h]", "per hour", "per hour 95 % upper", "excluded runs"]
    rows = []
    for d in a.document["designs"]:
        t = d["totals"]
        fa = t["false_alarm_runs"]
        rows.append([d["id"], str(t["scored"]), f"{fa['k']} / {fa['n']}", _ci(fa), fmt(fa["upper95_one_sided"]),
                     str(t["false_alarm_events"]), fmt(t["exposure_h"]), fmt(t["false_alarms_per_hour"]),
                     fmt(t["false_alarms_per_hour_upper95"]),
                     ", ".join(f"{v} {k}" for k, v in t["excluded"].items()) or "0"])
    return header, rows


def pseudo_linear(a: Assessment) -> tuple[list[str], list[list[str]], bool]:
    """Detection time per case of the scenarios flown on linear plants (the pseudo-linear assessment) in the
    seed paper's layout (mean, min, max, std), beside the paper's numbers, which are of 509 linear plants.

    Returns the header, the rows (none for a campaign of nonlinear flights: the detection-time table holds those)
    and whether any row is a case the paper published (liquid jamming, solid jamming, disconnection).
    """
    header = ["design", "case (scenario)", "mean [s]", "min [s]", "max [s]", "std [s]", "detected / faulty",
              "false alarms (fault-free runs)", "paper mean", "paper min", "paper max", "paper std"]
    rows = []
    any_paper = False
    linear = {s["id"] for s in a.document["scenarios"] if s.get("linear_plants")}
    modes = {s["id"]: [f["mode"] for f in s["faults"]] for s in a.document["scenarios"]}
    for d in a.document["designs"]:
        fa_free = [(sid, st) for sid, st in d["scenarios"].items() if not st["faulty_runs"] and sid in linear]
        fa_txt = ", ".join(f"{sid} {st['false_alarm_runs']['k']}/{st['false_alarm_runs']['n']}"
                           for sid, st in fa_free) or "-"
        for sid, st in d["scenarios"].items():
            if not st["faulty_runs"] or not st["applicable"] or sid not in linear:
                continue
            t = st["detection_time_s"]
            mode = next((m for m in modes.get(sid, []) if m in PAPER_PSEUDO_LINEAR), None)
            paper = PAPER_PSEUDO_LINEAR.get(mode)
            any_paper |= paper is not None
            case = f"{paper[0]} ({sid})" if paper else sid
            rows.append([d["id"], case, fmt(t["mean"], 4), fmt(t["min"], 4), fmt(t["max"], 4), fmt(t["std"], 3),
                         f"{st['detections']['k']} / {st['addressed_runs']}", fa_txt,
                         *([f"{v:.4g}" for v in paper[1:]] if paper else ["-"] * 4)])
    return header, rows, any_paper


def confusion(design: dict) -> tuple[list[str], list[list[str]]]:
    c = design["confusion"]
    header = ["true fault \\ first alarm"] + list(c["columns"])
    rows = [[r] + [str(v) for v in counts] for r, counts in zip(c["rows"], c["counts"])]
    return header, rows


def provenance(a: Assessment) -> tuple[list[str], list[list[str]]]:
    doc = a.document
    p = doc["provenance"]
    camp = a.results.campaign
    seeds = a.results.attrs.get("seed")
    rows = [
        ["results file", doc["results"]],
        ["campaign", f"{doc['campaign']} (purpose: {doc['purpose']})"],
        ["set", purpose_statement(a)],
        ["campaign seed", f"{seeds} (run streams: SeedSequence(seed, spawn_key=(case, stream)); case per run in "
                          "the results file)"],
        ["sampling", f"{camp.get('sampling', '?')}, {camp.get('samples', '?')} sample(s) per scenario"
                     + (", grid " + " ".join(f"{g[0]}={g[1]}" for g in camp.get("grid", [])) if camp.get("grid") else "")
                     + (", with a nominal run" if camp.get("nominal", True) else "")],
        ["masking time", masking_statement(doc)],
        ["database hash", str(p.get("database_hash"))],
        ["FES version (campaign / report)", f"{p.get('fes_version')} / {doc['fes_version']}"],
        ["created", str(p.get("created"))],
        ["host, platform, Python", f"{p.get('host')}, {p.get('platform')}, {p.get('python')}"],
        ["packages", ", ".join(f"{k} {v}" for k, v in sorted((p.get("packages") or {}).items()))],
        ["plugins", ", ".join(p.get("plugins") or []) or "none"],
        ["executor", sessions_statement(p)],
        ["fingerprint", str(p.get("fingerprint"))],
        ["runs", ", ".join(f"{v} {k}" for k, v in doc["run_status"].items())],
    ]
    return ["item", "value"], rows


def _executor(e) -> str:
    """``{"executor": "processes", "workers": 2}`` as ``processes (2 workers)``."""
    if not isinstance(e, dict):
        return str(e) if e else "?"
    n = e.get("workers")
    where = f", {e['scheduler']}" if e.get("scheduler") else ""
    return f"{e.get('executor', '?')} ({n} worker{'s' if n != 1 else ''}{where})"


def sessions_statement(p: dict) -> str:
    """What ran the campaign: its executor, or each driver session (a run killed and resumed, perhaps on
    another executor) with what it completed."""
    sessions = p.get("sessions") or []
    if len(sessions) <= 1:
        return _executor(sessions[0].get("executor") if sessions else p.get("executor"))
    return "; ".join(f"{'first' if i == 0 else f'resume {i}'}: {_executor(s.get('executor'))} from "
                     f"{s.get('started')}, {counted(s.get('chunks_completed', '?'), 'chunk')}, "
                     f"{counted(s.get('runs_completed', '?'), 'run')}" for i, s in enumerate(sessions))


def masking_statement(doc: dict) -> str:
    """The masking times the scores used: the campaign's, and those the scenarios' requirements set instead
    (a requirement's own masking time takes the campaign's place)."""
    own: dict[float, list[str]] = {}
    for sc in doc["scenarios"]:
        t = sc["requirement"].get("masking_time_s")
        if t is not None:
            own.setdefault(float(t), []).append(sc["id"])
    campaign = f"{doc['masking_time_s']:g} s"
    if not own:
        return f"{campaign} (the campaign's)"
    set_by = "; ".join(f"{t:g} s in {', '.join(ids)}" for t, ids in sorted(own.items()))
    if sum(len(ids) for ids in own.values()) == len(doc["scenarios"]):
        return f"set by the scenarios' requirements: {set_by} (the campaign's {campaign} applies to none)"
    return f"{campaign} (the campaign's); set by the scenarios' requirements instead: {set_by}"


def purpose_statement(a: Assessment) -> str:
    purpose = a.document["purpose"]
    if purpose == "assessment":
        return ("assessment set: scores from seeds and fault draws of the assessment campaign; a design tuned on "
                "tuning campaigns (the RCAM reference designs) saw none of these runs")
    if purpose == "tuning":
        return ("TUNING set: designs may have been tuned on these very runs, so these figures are not an "
                "assessment")
    if purpose == "sweep":
        return "parametric sweep: detection performance against the swept parameters"
    return "campaign of purpose 'other': neither the tuning nor the assessment set"


def verdict(a: Assessment) -> str:
    """One sentence for the top of the report: the leader and how many designs are clean."""
    board = a.document["leaderboard"]
    if not board:
        return "No design in this campaign."
    best = board[0]
    clean = sum(1 for e in board if e["clean"])
    how = "no missed detection and no false alarm" if best["clean"] else \
        f"{best['missed']} missed detection(s) and {best['false_alarm_runs']} false-alarm run(s)"
    det = f", mean detection time {fmt(best['mean_detection_time_s'])} s" if best["mean_detection_time_s"] is not None else ""
    return (f"Leader: {best['design']} ({how}{det}). {clean} of {len(board)} design(s) without a missed detection "
            "or a false alarm.")


def design_descriptions(a: Assessment) -> list[dict]:
    out = []
    for d in a.document["designs"]:
        settings = a.results.design(a.results.design_ids.index(d["id"])).get("settings") or {}
        out.append({"id": d["id"], "name": d["name"], "version": d["version"], "type": d["type"],
                    "alarms": ", ".join(d["alarm_names"]), "residuals": ", ".join(d["residual_names"]),
                    "estimates": ", ".join(d["estimate_names"] or []) or "none",
                    "sample_time": fmt(d["sample_time_s"]), "closed_loop": d["closed_loop"],
                    "settings": _shortened(json.dumps(settings, sort_keys=True), 300) if settings else "not recorded"})
    return out


LINEAR_NOTE = ("Varga's linear figures of the designs given as state-space filters, on the global filters' lateral "
               "design model (fes designs linear): each panel's fault gain ||R_f,j|| (H-infinity norm, per rad of "
               "a deviation of the panel from its servo model; the steady-state gains per residual, in the panels' order), "
               "the structure matrix (1 where a residual responds), "
               "the decoupling from the commands ||R_d|| / max ||R_f,j|| (0: blind to them), the fault sensitivity "
               "condition min / max ||R_f,j|| and the fault-to-noise gap min ||R_f,j|| / ||R_w|| (the gusts in SI "
               "units). A linear property of the filter at one flight condition, no flight's result.")


def linear_figures(a: Assessment) -> tuple[list[str], list[list[str]]]:
    """The designs' linear figures (:mod:`fes.fdd.linear_figures`, recorded by the campaign) as text rows; no
    rows where no design has a state-space filter."""
    rows = []
    header = ["design", "design point", "fault gain per panel", "steady-state gain", "structure", "decoupling",
              "sensitivity condition", "fault-to-noise gap"]
    for d in a.document["designs"]:
        lin = d.get("linear")
        if not lin:
            continue
        if "not_computed" in lin:
            rows.append([d["id"], "", f"not computed: {lin['not_computed']}", "", "", "", "", ""])
            continue
        c = lin.get("condition", {})
        point = f"{c.get('trim', '?')} ({fmt(c.get('tas'))} m/s, {fmt(c.get('altitude'))} m)"
        gains = ", ".join(f"{p} {fmt(g)}" for p, g in zip(lin["panels"], lin["panel_gain"]))
        structure = " / ".join(f"{r}: {' '.join(map(str, s))}" for r, s in zip(lin["residuals"], lin["structure"]))
        steady = " / ".join(f"{r}: {' '.join(fmt(g) for g in s)}" for r, s in zip(lin["residuals"], lin["steady_gain"]))
        rows.append([d["id"], point, gains, steady, structure, fmt(lin["decoupling"]),
                     fmt(lin["sensitivity_condition"]), fmt(lin["fault_to_noise_gap"])])
    return header, rows


def _shortened(text: str, limit: int) -> str:
    """``text`` of at most ``limit`` characters, cut after a whole item (a comma) with an ellipsis."""
    if len(text) <= limit:
        return text
    cut = text.rfind(", ", 0, limit - 2)
    return text[:cut if cut > 0 else limit - 2] + ", …"


def matrix_by_design(a: Assessment) -> list[tuple[str, list[tuple[str, dict]]]]:
    """The performance matrix as ``(design, [(scenario, cells)])`` in the leaderboard's order, each ``cells``
    a column -> ``{status, value, note}`` (:data:`fes.fom.matrix.COLUMNS`)."""
    doc = a.document
    cells = {(r["scenario"], r["design"]): r["cells"] for r in doc["matrix"]["rows"]}
    return [(e["design"], [(s["id"], cells[s["id"], e["design"]]) for s in doc["scenarios"]
                           if (s["id"], e["design"]) in cells]) for e in doc["leaderboard"]]


def matrix(rows: list[tuple[str, dict]]) -> tuple[list[str], list[list[str]]]:
    """One design's matrix (a :func:`matrix_by_design` entry's rows) as text: status, value and note a cell."""
    def text(c):
        note = c["note"] if c["status"] != "n/a" else ""
        return "; ".join(x for x in (c["status"], c["value"], note) if x)

    return ["scenario", *COLUMNS], [[sid, *(text(c[k]) for k in COLUMNS)] for sid, c in rows]


def designs(a: Assessment) -> tuple[list[str], list[list[str]]]:
    """The designs table (:func:`design_descriptions`) as text rows."""
    header = ["id", "name, version", "type", "alarm classes", "residuals", "estimates", "sample time [s]",
              "nominal settings (SI)"]
    return header, [[d["id"], f"{d['name']} {d['version']}", d["type"] + (" (closed loop)" if d["closed_loop"] else ""),
                     d["alarms"], d["residuals"], d["estimates"], d["sample_time"], d["settings"]]
                    for d in design_descriptions(a)]
