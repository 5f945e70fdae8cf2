"""``fes scenarios``: the benchmark's scenarios with their fault, flight condition and requirement."""

from __future__ import annotations

import json

import numpy as np

from ..db.cli import add_db_option
from ..db.units import SI_UNIT, UNITS
from ..errors import UsageError
from ..graph.assemble import scenario_ids

_DEG = 180.0 / np.pi


def register(sub) -> None:
    p = sub.add_parser("scenarios", help="list the scenarios: fault, flight condition, wind, requirement",
                       description="List the scenarios of the database (those a design is run on: bases that "
                       "other scenarios extend are left out) with their fault, flight condition, wind (and the "
                       "other sources wired into the aircraft's gust inputs), manoeuvres, duration and "
                       "requirement.")
    p.add_argument("scenario", nargs="*", help="only these scenarios")
    add_db_option(p)
    p.add_argument("--json", action="store_true", help="print the list as JSON")
    p.set_defaults(func=_scenarios)


def describe_scenario(db, scenario_id: str) -> dict:
    """A scenario's fault, flight condition, wind, the other disturbances wired into the aircraft's gust inputs,
    manoeuvres, duration and requirement, as plain data (SI)."""
    from ..graph.assemble import resolve_scenario

    sc = resolve_scenario(db, scenario_id)
    faults, winds, manoeuvres = [], [], []
    for rid in sc.members:
        rec = db[rid]
        if rec.type.startswith("fault."):
            targets = [link.to for link in rec.role_links("target")]
            onset = rec.parameters.get("onset")
            faults.append({
                "id": rid, "type": rec.type, "target": targets[0] if targets else "",
                "onset_s": None if onset is None else float(np.asarray(onset.value)),
                "onset_range_s": _support(onset),
                "parameters": [_as_written(p) for name, p in rec.parameters.items()
                               if name != "onset" and p.origin != "default"],
                "description": rec.description,
            })
        elif rec.type == "atmosphere.wind":
            winds.append({"id": rid, "turbulence": rec.get("turbulence", "none"),
                          "gust": bool(np.any(np.asarray(rec.get("gust_amplitude", 0.0)) != 0)),
                          "wind_speed": float(np.asarray(rec.get("wind_speed", 0.0)))})
        elif rec.type.startswith("manoeuvre."):
            start = rec.parameters.get("start")
            manoeuvres.append({"id": rid, "type": rec.type,
                               "start_s": None if start is None else float(np.asarray(start.value))})
    condition = {}
    if sc.initial and sc.initial in db:
        init = db[sc.initial]
        condition = {"id": init.id, "type": init.type, "tas": _number(init.get("tas")),
                     "altitude": _number(init.get("altitude")),
                     "gamma_deg": float(np.asarray(init.get("gamma", 0.0))) * _DEG,
                     "turn_rate_deg_s": float(np.asarray(init.get("turn_rate", 0.0))) * _DEG}
    else:
        trim = _trim_point(db, sc.members)
        if trim is not None:  # its states are deviations from a level cruise, zero at the start
            condition = {"id": trim.id, "type": trim.type, "tas": _number(trim.get("airspeed")),
                         "altitude": _number(trim.get("altitude")), "gamma_deg": 0.0, "turn_rate_deg_s": 0.0}
    requirement = None
    for link in _requirement_links(db, scenario_id):
        req = db[link]
        requirement = {"id": req.id, "summary": requirement_summary(req),
                       **{k: (p.value if p.is_text else float(np.asarray(p.value))) for k, p in req.parameters.items()}}
        if "masking_time" in req.parameters and req.parameters["masking_time"].origin == "default":
            requirement["masking_time"] = None  # none of its own: the campaign's (as the summary says)
        break
    return {"id": scenario_id, "description": db[scenario_id].description, "faults": faults,
            "flight_condition": condition, "wind": winds, "disturbances": _disturbances(db, sc),
            "manoeuvres": manoeuvres,
            "duration_s": sc.duration, "base_step_s": sc.base_step, "requirement": requirement}


def _trim_point(db, members: list[str]):
    """The aircraft record of a flight that names no initial condition because its model is linear about a
    trim it holds (the B747's airspeed and altitude), or None."""
    for rid in members:
        rec = db[rid]
        if rec.type.startswith("aircraft.") and "airspeed" in rec.parameters and "altitude" in rec.parameters:
            return rec
    return None


def _disturbances(db, sc) -> list[dict]:
    """The records other than wind records wired into the aircraft's gust and wind inputs (the B747's gust
    doublet on ``b747.gust_u``), by the scenario's rewiring or else the aircraft record's own link, with the
    inputs each feeds; a source of zero (still air) disturbs nothing."""
    out: dict[str, dict] = {}
    for aid in sc.members:
        aircraft = db[aid]
        if not aircraft.type.startswith("aircraft."):
            continue
        links = aircraft.port_links()
        for port in db.types[aircraft.type].inputs:
            to = sc.rewires.get((aid, port)) or (links[port].to if port in links else None)
            src = db.records.get(to.rpartition(".")[0]) if to and port.startswith(("gust", "wind")) else None
            if src is None or src.type == "atmosphere.wind" or (
                    src.type == "source.constant" and not np.any(np.asarray(src.get("value", 0.0)))):
                continue
            out.setdefault(src.id, {"id": src.id, "type": src.type, "inputs": []})["inputs"].append(f"{aid}.{port}")
    return list(out.values())


def _requirement_links(db, scenario_id: str) -> list[str]:
    """The scenario's requirement records, else those of the scenario it extends (nearest first)."""
    seen = set()
    rid = scenario_id
    while rid in db and rid not in seen:
        seen.add(rid)
        rec = db[rid]
        reqs = [link.to for link in rec.role_links("requirement") if link.to in db]
        if reqs:
            return reqs
        parents = rec.role_links("extends")
        rid = parents[0].to if parents else ""
    return []


def _number(value) -> float | None:
    """A scalar value as a float; None for none (JSON's null) or one that is not a single number (a grid's)."""
    if value is None or isinstance(value, str) or np.size(value) != 1:
        return None
    v = float(np.asarray(value).reshape(-1)[0])
    return v if np.isfinite(v) else None


def _as_written(p) -> dict:
    """A parameter as the file wrote it: its name, nominal value in the file's unit and, for a uniform
    uncertainty, the range its draws take, in the same unit."""
    if p.is_text:
        return {"name": p.name, "value": p.value}
    u = UNITS.get(p.unit)
    shown = u.from_si if u is not None else (lambda v: np.asarray(v, dtype=float))
    value = shown(p.value)
    out = {"name": p.name, "value": float(value) if np.size(value) == 1 else np.asarray(value).tolist(),
           "unit": p.unit if u is not None else SI_UNIT.get(p.dimension, "1")}
    support = _support(p)
    if support is not None:
        out["range"] = [float(shown(v)) for v in support]
    return out


def _support(p):
    if p is None or p.uncertainty is None:
        return None
    a = p.uncertainty.args
    if "low" in a and "high" in a:
        return [float(np.asarray(a["low"])), float(np.asarray(a["high"]))]
    return None


def requirement_summary(req) -> str:
    """One line: the detection window and what is allowed."""
    def v(name):
        p = req.parameters.get(name)
        return 0.0 if p is None else float(np.asarray(p.value))

    parts = []
    if v("detection_window") > 0:
        parts.append(f"detect within {v('detection_window'):g} s")
    if v("detection_periods") > 0:
        parts.append(f"detect within {v('detection_periods'):g} periods")
    if v("detection_angle") > 0:
        parts.append(f"detect before {v('detection_angle') * _DEG:g} deg beyond command")
    if not parts:
        parts.append("no alarm")
    parts.append(f"{v('false_alarms'):g} false alarms")
    if parts[0] != "no alarm":
        parts.append(f"{v('missed_detections'):g} missed")
    masking = req.parameters.get("masking_time")
    parts.append("the campaign's masking time" if masking is None or masking.origin == "default"
                 else f"masking {v('masking_time'):g} s")
    return ", ".join(parts)


def _scenarios(args) -> int:
    from ..db import load

    db = load(args.db)
    ids = scenario_ids(db)
    if args.scenario:
        unknown = [s for s in args.scenario if s not in db or db[s].type != "scenario"]
        if unknown:
            raise UsageError(f"no scenario {', '.join(map(repr, unknown))}; scenarios: {', '.join(ids) or '(none)'}")
        ids = list(args.scenario)
    rows = [describe_scenario(db, s) for s in ids]
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    if not rows:
        print("no scenarios in the database")
        return 0
    for r in rows:
        fault = ", ".join(f"{f['type'].removeprefix('fault.')} on {f['target']} at {_onset(f)}"
                          + "".join(f"; {_shown(q)}" for q in f["parameters"]) for f in r["faults"])
        fc = r["flight_condition"]
        if not fc:
            cond = "(no initial condition)"
        elif fc["tas"] is None or fc["altitude"] is None:  # a grid of points, one a run
            cond = f"each run's own point of {fc['id']} ({fc['type']})"
        else:
            cond = f"{fc['tas']:g} m/s at {fc['altitude']:g} m" + (f", gamma {fc['gamma_deg']:g} deg"
                                                                  if fc.get("gamma_deg") else "")
            if fc["type"].startswith("aircraft."):
                cond += f" (the trim of {fc['id']})"
        wind = ", ".join([w["id"] for w in r["wind"]] + [f"{d['id']} ({d['type']} on {', '.join(d['inputs'])})"
                                                         for d in r["disturbances"]]) or "-"
        req = r["requirement"]["summary"] if r["requirement"] else "(no requirement record)"
        print(f"{r['id']}")
        print(f"    fault:       {fault or 'none'}")
        print(f"    condition:   {cond}, {r['duration_s']:g} s; wind {wind}; "
              f"{len(r['manoeuvres'])} manoeuvre(s)")
        print(f"    requirement: {req}")
    return 0


def _shown(q) -> str:
    """A fault's parameter (:func:`_as_written`) in a line: ``position 2 deg (1 to 3)``."""
    if "unit" not in q:
        return f"{q['name']} {q['value']}"
    unit = "" if q["unit"] == "1" else f" {q['unit']}"
    value = f"{q['value']:g}" if isinstance(q["value"], float) else str(q["value"])
    span = f" ({q['range'][0]:g} to {q['range'][1]:g})" if "range" in q else ""
    return f"{q['name']} {value}{unit}{span}"


def _onset(f) -> str:
    if f["onset_range_s"]:
        lo, hi = f["onset_range_s"]
        return f"{f['onset_s']:g} s ({lo:g} to {hi:g})"
    return f"{f['onset_s']:g} s"
