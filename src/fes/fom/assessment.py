"""Evaluate a results file: per-run figures of every design, campaign statistics per scenario, the performance
and robustness matrix and the leaderboard, as one JSON-ready document (``fes fom --json``; schema in
``docs/fom.md``).

>>> from fes.fom import assess
>>> a = assess("results.h5")
>>> a.document["leaderboard"][0]["design"]
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from .. import __version__
from . import matrix as mx
from . import stats
from .events import Context, DesignRuns, applicable, context, score_design
from .faults import EXCITATION_UNKNOWN
from .results import CampaignResults, load

FOM_FORMAT = "fes-fom"
FOM_FORMAT_VERSION = "1"

DEFINITIONS = {
    "false_alarm": "rising edge of the OR of a design's fault alarm classes (all but 'disturbance') in "
                   "[t_mask, t_f) (faulty run) or [t_mask, t_end] (fault-free run); an alarm still high at "
                   "t_mask counts once at t_mask",
    "true_detection": "first rising edge of any fault alarm class in [t_f, t_f + T_req]; detection time "
                      "t_alarm - t_f",
    "disturbance_classification": "in a scenario whose requirement says disturbance: the design's "
                                  "'disturbance' class rises after t_mask and no fault alarm does",
    "missed_detection": "faulty run of a fault the design addresses without a true detection (a run of a fault "
                        "it does not address is in no detection figure)",
    "isolation": "the alarm classes raised first in the window all name an active fault (class and target)",
    "rates": "exact Clopper-Pearson 95 %: two-sided interval and one-sided upper bound",
    "false_alarms_per_hour": "false-alarm events / fault-free flight time after t_mask (h); upper bound exact "
                             "one-sided 95 % Poisson",
    "detection_time_std": "sample standard deviation (ddof = 1); null for a single detection",
    "time_resolution": "a design raises its alarms at its sample hits, so a detection time (t_alarm - t_f, t_f "
                       "anywhere between two hits) is known to one sample time",
    "excluded_runs": "runs that diverged or failed, runs in which the design failed, and the nominal run of a "
                     "scenario with sampled runs are not scored",
    "excitation": "solid jam, disconnection and loss of effectiveness need the target's command (its mean over "
                  "0.5 s: its noise is no movement) to move more than the requirement's excitation threshold from "
                  "its reference after the onset",
    "leaderboard": "no missed detection, no false alarm and no run in which the design failed first (then "
                   "fewer; a design that addresses none of "
                   "the faults after those that do), then mean detection time, then cost (filter states, then "
                   "time per step per run)",
    "tracking": "where the requirement sets one: the largest |signal - reference| of two logged signals (without a "
                "reference, the signal's first logged value from the onset) over the logged samples from the onset "
                "(t_mask in a fault-free run) to the end; scored for closed-loop designs, a diverged run failing it",
    "scored_runs": "every sampled run that completed; a scenario's nominal run (nominal parameters, noise and "
                   "turbulence off) is the reference the figures draw the draws against, not one of them, and is "
                   "scored only where the scenario has no sampled run",
}


def _clean(v):
    """JSON-ready: numpy scalars to Python, non-finite floats to None."""
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return _clean(v.tolist())
    if isinstance(v, (np.bool_, bool)):
        return bool(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(float(v)) else None
    return v


@dataclass
class Assessment:
    """The figures of merit of a results file: the JSON document and the per-run arrays behind it."""

    results: CampaignResults
    context: Context
    runs: dict[str, DesignRuns]  # design id -> per-run figures
    document: dict

    def per_run(self, design: str) -> list[dict]:
        """The per-run figures of one design as JSON-ready rows."""
        dr = self.runs[design]
        rows = []
        for i in range(len(dr)):
            rows.append(_clean({
                "run": dr.run[i], "scenario": dr.scenario[i], "nominal": dr.nominal[i], "status": dr.status[i],
                "reason": dr.reason[i], "fault": dr.label[i], "t_f": dr.t_f[i], "window_s": dr.window[i],
                "t_mask": dr.t_mask[i], "false_alarms": dr.false_alarms[i],
                "first_false_alarm": dr.first_false_alarm[i], "detected": dr.detected[i],
                "detection_time_s": dr.detection_time[i], "addressed": dr.addressed[i], "missed": dr.missed[i],
                "isolated": None if np.isnan(dr.isolated[i]) else bool(dr.isolated[i] > 0.5),
                "isolation_time_s": dr.isolation_time[i], "first_alarm": dr.first_alarm[i],
                "excited": _excitation(dr.excited[i]),
                "exposure_s": dr.exposure_s[i],
                "classified": None if dr.classified is None or np.isnan(dr.classified[i])
                else bool(dr.classified[i] > 0.5),
                "estimation_rms": None if dr.estimation_rms is None else dict(zip(dr.estimate_names,
                                                                                 dr.estimation_rms[i])),
                "tracking_error": None if dr.tracking is None else dr.tracking[i],
            }))
        return rows


def _excitation(value: float) -> bool | str | None:
    """A run's excitation in JSON: true or false, "unknown" where the command was not logged, null where it
    does not apply (a fault-free run, a fault that excites itself)."""
    if value == EXCITATION_UNKNOWN:
        return "unknown"
    return None if np.isnan(value) else bool(value > 0.5)


def assess(source: str | os.PathLike | CampaignResults, *, robustness_bins: int = 4) -> Assessment:
    """Figures of merit of every design of a results file (a path, or results already loaded)."""
    res = source if isinstance(source, CampaignResults) else load(source)
    ctx = context(res)
    runs_status = np.asarray(res.runs["status"], dtype=object)
    scenarios = []
    for sid, sc in sorted(res.scenarios.items(), key=lambda kv: kv[1].index):
        rf, req = ctx.faults[sid], ctx.requirements[sid]
        runs = np.asarray(sc.runs, dtype=np.int64)
        faulty = np.isfinite(ctx.t_f[runs])
        not_excited = runs[faulty & (ctx.excited[runs] == 0)]
        scenarios.append({
            "id": sid, "index": sc.index, "description": sc.description, "duration_s": sc.duration,
            "faults": [{"id": f.id, "type": f.type, "mode": f.mode, "target": f.target, "label": f.label}
                       for f in rf.faults],
            "fault_free": not faulty.any(), "runs": int(len(runs)), "faulty_runs": int(faulty.sum()),
            # flown on a grid of linear plants (the pseudo-linear assessment), not on the nonlinear aircraft
            "linear_plants": any(m.get("type") == "aircraft.lti_grid" for m in sc.members),
            "requirement": req.as_dict(), "requirement_summary": req.summary(fault_free=not faulty.any()),
            "requirement_recorded": sc.requirements is not None,
            "not_excited_runs": [int(r) for r in not_excited],
            "status": {k: int(np.count_nonzero(runs_status[runs] == k)) for k in sorted(set(runs_status[runs]))},
        })

    designs, matrix_rows, board, per_design_runs = [], [], [], {}
    for d, did in enumerate(res.design_ids):
        info = res.design(d)
        dr = score_design(res, ctx, d)
        per_design_runs[did] = dr
        cost = stats.cost(res, d)
        by_scenario, robust = {}, {}
        total_missed = total_fa = total_addressed = 0
        means = []
        addressed = 0
        for s in scenarios:
            sid = s["id"]
            here = dr.scenario == sid
            if not here.any():
                continue
            part = dr.select(here)
            st = stats.summary(part)
            if st["tracking"]:  # (in the tracked signal's unit, as logged)
                st["tracking"]["unit"] = res.scenarios[sid].trace_units.get(ctx.requirements[sid].tracking_signal, "")
            app = applicable(res, ctx, d, sid)
            cells = mx.matrix_row(st, ctx.requirements[sid], app, info)
            st["applicable"] = app
            st["cells"] = cells
            by_scenario[sid] = st
            robust[sid] = stats.robustness(res, dr, sid, bins=robustness_bins)
            matrix_rows.append({"scenario": sid, "design": did, "cells": cells})
            total_fa += st["false_alarm_runs"]["k"]
            if app and st["faulty_runs"]:
                addressed += 1
                total_missed += st["missed_detections"]["k"]
                total_addressed += st["addressed_runs"]
                if st["detection_time_s"]["mean"] is not None:
                    means.append(st["detection_time_s"]["mean"])
        totals = stats.summary(dr)
        designs.append({
            "id": did, "name": info["name"], "version": info["version"], "type": info["type"],
            "closed_loop": info["closed_loop"], "alarm_names": info["alarm_names"],
            "residual_names": info["residual_names"], "residual_units": info["residual_units"],
            "estimate_names": info["estimate_names"], "sample_time_s": info["sample_time"], "cost": cost,
            "totals": totals, "scenarios": by_scenario, "confusion": stats.confusion(dr), "robustness": robust,
            "linear": info["linear"],
        })
        cells_not_met = sum(1 for r in matrix_rows if r["design"] == did
                            for c in r["cells"].values() if c["status"] == mx.NOT_MET)
        board.append({
            "design": did, "name": info["name"], "missed": total_missed, "addressed_runs": total_addressed,
            "false_alarm_runs": total_fa,
            "failed_runs": int(totals["excluded"].get("design failed", 0)),
            "false_alarms_per_hour": totals["false_alarms_per_hour"],
            "mean_detection_time_s": float(np.mean(means)) if means else None,
            "fault_scenarios_addressed": addressed, "cells_not_met": cells_not_met,
            "states": cost["states"], "inputs": cost["inputs"], "outputs": cost["outputs"],
            "time_per_step_per_run_s": cost["time_per_step_per_run_s"],
        })

    prov = res.provenance
    counts = {k: int(np.count_nonzero(runs_status == k)) for k in sorted(set(runs_status))}
    doc = {
        "format": FOM_FORMAT, "format_version": FOM_FORMAT_VERSION, "fes_version": __version__,
        "results": str(res.path), "campaign": res.campaign_id, "purpose": res.purpose,
        "n_runs": res.n_runs, "run_status": counts, "masking_time_s": res.masking_time,
        "provenance": {
            "fes_version": prov.get("fes_version"), "database_hash": prov.get("database_hash"),
            "seed": res.attrs.get("seed"), "created": prov.get("created"), "host": prov.get("host"),
            "platform": prov.get("platform"), "python": prov.get("python"),
            "packages": _json_attr(prov.get("packages"), {}), "fingerprint": res.attrs.get("fingerprint"),
            "plugins": _json_attr(prov.get("plugins"), []),
            "executor": _json_attr(prov.get("executor"), None),
            # each driver session (the first run, each --resume), where the results file records them
            "sessions": _json_attr(prov.get("sessions"), []),
        },
        "definitions": DEFINITIONS,
        "scenarios": scenarios,
        "designs": designs,
        "matrix": {"columns": list(mx.COLUMNS), "rows": matrix_rows},
        "leaderboard": mx.leaderboard(board),
        "notes": list(ctx.notes),
    }
    return Assessment(res, ctx, per_design_runs, _clean(doc))


def _json_attr(v, default):
    import json

    if v is None:
        return default
    try:
        return json.loads(v)
    except (TypeError, ValueError):
        return default
