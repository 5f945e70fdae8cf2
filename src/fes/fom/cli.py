"""``fes fom``, ``fes compare`` and ``fes export``: figures of merit of a results file, two results side by side,
and the traces and labels as a data set."""

from __future__ import annotations

import json
import sys


def register(sub) -> None:
    p = sub.add_parser("fom", help="figures of merit of a campaign's results",
                       description="Score every design of a results file (fes campaign run or fes benchmark): false "
                       "alarms, detections, detection time, isolation, estimation, the performance and robustness "
                       "matrix and the leaderboard. Reads the results file only (no simulation, no database). The "
                       "JSON document is described in docs/fom.md.")
    p.add_argument("results", help="results file (results.h5)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON (schema: docs/fom.md)")
    p.add_argument("--runs", action="store_true", help="with --json: add every design's per-run figures")
    p.add_argument("--design", action="append", default=None, metavar="ID",
                   help="only this design (repeatable)")
    p.set_defaults(func=_fom)

    c = sub.add_parser("compare", help="two results files side by side",
                       description="Set the figures of merit of two results files side by side, per design and "
                       "scenario (designs and scenarios matched by id), with the leaderboard of each.")
    c.add_argument("a", metavar="A.h5")
    c.add_argument("b", metavar="B.h5")
    c.add_argument("--json", action="store_true", help="print JSON")
    c.set_defaults(func=_compare)

    e = sub.add_parser("export", help="the runs' traces and labels as a data set (mat or csv)",
                       description="Write every run's logged traces with its labels (fault, onset, per-sample "
                       "fault_active flag, status) and sampled parameters, for training data-driven detectors: one "
                       "MATLAB file (--format mat) or a folder of CSV files (--format csv).")
    e.add_argument("results", help="results file (results.h5)")
    e.add_argument("--format", required=True, choices=("mat", "csv"), help="mat: one .mat file; csv: a folder")
    e.add_argument("-o", "--output", default=None,
                   help="file (mat) or folder (csv) to write (default: beside the results file)")
    e.set_defaults(func=_export)


def _fom(args) -> int:
    from ..errors import UsageError
    from .assessment import assess

    a = assess(args.results)
    doc = a.document
    if args.design:
        unknown = sorted(set(args.design) - set(a.runs))
        if unknown:
            raise UsageError(f"no design {', '.join(unknown)} in {args.results}; designs: {', '.join(a.runs)}")
        doc = dict(doc)
        doc["designs"] = [d for d in doc["designs"] if d["id"] in args.design]
        doc["leaderboard"] = [e for e in doc["leaderboard"] if e["design"] in args.design]
        doc["matrix"] = {**doc["matrix"], "rows": [r for r in doc["matrix"]["rows"] if r["design"] in args.design]}
    if args.json:
        if args.runs:
            doc = dict(doc)
            doc["designs"] = [{**d, "runs": a.per_run(d["id"])} for d in doc["designs"]]
        json.dump(doc, sys.stdout, indent=1)
        print()
        return 0
    print(_text(doc))
    return 0


def _text(doc: dict) -> str:
    from .matrix import not_clean_reasons
    from .text import fmt

    lines = [f"{doc['results']}: campaign {doc['campaign']} ({doc['purpose']}), {doc['n_runs']} runs ("
             + ", ".join(f"{v} {k}" for k, v in doc["run_status"].items()) + ")"]
    lines.append("leaderboard (no missed detection and no false alarm, then detection time, then cost):")
    for e in doc["leaderboard"]:
        verdict = "clean" if e["clean"] else f"NOT clean ({'; '.join(not_clean_reasons(e))})"
        lines.append(f"  {e['rank']}. {e['design']}: {verdict}, missed {e['missed']} of "
                     f"{e['addressed_runs']} faulty runs addressed, "
                     f"false-alarm runs {e['false_alarm_runs']}, mean detection time "
                     f"{fmt(e['mean_detection_time_s'])} s, {e['fault_scenarios_addressed']} fault scenario(s) "
                     f"addressed, states {fmt(e['states'])}")
    lines.append("matrix (cells not met):")
    bad = 0
    for r in doc["matrix"]["rows"]:
        for col, c in r["cells"].items():
            if c["status"] == "not met":
                bad += 1
                lines.append(f"  {r['design']} on {r['scenario']}: {col} {c['value']}" + (f" ({c['note']})" if c["note"] else ""))
    if not bad:
        lines.append("  none")
    for s in doc["scenarios"]:
        if s["not_excited_runs"]:
            lines.append(f"scenario {s['id']}: {len(s['not_excited_runs'])} faulty run(s) without excitation after "
                         f"the onset: {', '.join(map(str, s['not_excited_runs'][:10]))}")
    lines.extend(f"note: {n}" for n in doc["notes"])
    return "\n".join(lines)


def _compare(args) -> int:
    from .assessment import assess

    a, b = assess(args.a), assess(args.b)
    out = compare(a.document, b.document)
    if args.json:
        json.dump(out, sys.stdout, indent=1)
        print()
        return 0
    from .text import fmt

    print(f"A: {args.a} (campaign {out['a']['campaign']}, {out['a']['purpose']}, {out['a']['n_runs']} runs)")
    print(f"B: {args.b} (campaign {out['b']['campaign']}, {out['b']['purpose']}, {out['b']['n_runs']} runs)")
    for w in out["warnings"]:
        print(f"note: {w}")
    print(f"{'design':<18} {'scenario':<22} {'FA runs A':>10} {'FA runs B':>10} {'missed A':>9} {'missed B':>9} "
          f"{'mean det A':>11} {'mean det B':>11}")
    for r in out["rows"]:
        print(f"{r['design']:<18} {r['scenario']:<22} {_k(r['a'], 'false_alarm_runs'):>10} "
              f"{_k(r['b'], 'false_alarm_runs'):>10} {_k(r['a'], 'missed'):>9} {_k(r['b'], 'missed'):>9} "
              f"{fmt(_g(r['a'], 'mean_detection_time_s')):>11} {fmt(_g(r['b'], 'mean_detection_time_s')):>11}")
    print("rank  A: " + ", ".join(f"{e['rank']}. {e['design']}" for e in out["leaderboard_a"]))
    print("rank  B: " + ", ".join(f"{e['rank']}. {e['design']}" for e in out["leaderboard_b"]))
    return 0


def _k(d, key):
    return "-" if d is None else str(d[key])


def _g(d, key):
    return None if d is None else d[key]


def compare(a: dict, b: dict) -> dict:
    """Two fom documents side by side: per (design, scenario) the main figures of each (None where absent)."""
    def cells(doc):
        out = {}
        for d in doc["designs"]:
            for sid, st in d["scenarios"].items():
                out[(d["id"], sid)] = {
                    "false_alarm_runs": st["false_alarm_runs"]["k"], "scored": st["scored"],
                    "missed": st["missed_detections"]["k"] if st["faulty_runs"] else 0,
                    "faulty_runs": st["faulty_runs"], "mean_detection_time_s": st["detection_time_s"]["mean"],
                    "max_detection_time_s": st["detection_time_s"]["max"], "applicable": st["applicable"],
                }
        return out

    ca, cb = cells(a), cells(b)
    keys = sorted(set(ca) | set(cb))
    warnings = []
    pa, pb = a["provenance"], b["provenance"]
    if pa.get("database_hash") != pb.get("database_hash"):
        warnings.append("the two campaigns ran on different databases (database hashes differ)")
    if a["purpose"] != b["purpose"]:
        warnings.append(f"purposes differ: A is {a['purpose']}, B is {b['purpose']}")
    only = sorted({d for d, _ in ca} ^ {d for d, _ in cb})
    if only:
        warnings.append(f"design(s) in one file only: {', '.join(only)}")

    def brief(doc):
        return {"campaign": doc["campaign"], "purpose": doc["purpose"], "n_runs": doc["n_runs"], "results": doc["results"]}

    return {
        "a": brief(a), "b": brief(b), "warnings": warnings,
        "rows": [{"design": d, "scenario": s, "a": ca.get((d, s)), "b": cb.get((d, s))} for d, s in keys],
        "leaderboard_a": [{k: e[k] for k in ("rank", "design", "clean", "mean_detection_time_s")} for e in a["leaderboard"]],
        "leaderboard_b": [{k: e[k] for k in ("rank", "design", "clean", "mean_detection_time_s")} for e in b["leaderboard"]],
    }


def _export(args) -> int:
    from pathlib import Path

    from .export import export

    out = args.output
    if out is None:
        p = Path(args.results)
        out = p.with_name(p.stem + (".mat" if args.format == "mat" else "-dataset"))
    path = export(args.results, args.format, out)
    print(f"data set ({args.format}) -> {path}")
    return 0
