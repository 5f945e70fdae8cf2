"""Command-line tools of the database: ``fes validate`` and ``fes db show | diff | doc``."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from ..errors import DatabaseError, UsageError
from ..plugins import add_plugin_option, import_plugins
from .catalogue import suggest
from .loader import load
from .units import SI_UNIT
from .values import format_array


def add_db_option(parser) -> None:
    """The commands' ``--db PATH`` (repeatable): the database files or folders to load instead of the shipped one."""
    parser.add_argument("--db", action="append", default=None, metavar="PATH",
                        help="database file or folder (repeatable; default: the shipped database)")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "validate",
        help="check database files (default: the shipped database)",
        description="Check FESDB files against the schema and the catalogue. Prints a one-line summary and "
        "exits 0 when valid; prints one 'file:line:col: message' line per problem and exits 2 otherwise.",
    )
    p.add_argument("paths", nargs="*", metavar="PATH", help="files or folders (searched for *.xml)")
    p.add_argument("--db", action="append", default=[], metavar="PATH",
                   help="a file or folder too, as the other commands take it (repeatable)")
    p.add_argument("--json", action="store_true", help="print the result as JSON on stdout")
    add_plugin_option(p)
    p.set_defaults(func=cmd_validate)

    db = subparsers.add_parser("db", help="inspect the database: show a record, diff two versions, write docs")
    sub = db.add_subparsers(dest="db_command", metavar="SUBCOMMAND")
    db.set_defaults(func=lambda args: (db.print_help(sys.stderr), 2)[1])

    show = sub.add_parser("show", help="print a record with its SI values, uncertainties and links")
    show.add_argument("record", metavar="RECORD_ID")
    add_db_option(show)
    show.add_argument("--json", action="store_true", help="print the record as JSON")
    show.set_defaults(func=cmd_show)

    d = sub.add_parser("diff", help="list what changed between two database versions")
    d.add_argument("old", metavar="OLD", help="the old version: a database folder, or a file that holds a whole "
                   "database (its catalogue included)")
    d.add_argument("new", metavar="NEW", help="the new version, likewise")
    d.add_argument("--json", action="store_true", help="print the changes as JSON")
    d.add_argument("--exit-code", action="store_true", help="exit 1 when there are differences")
    d.set_defaults(func=cmd_diff)

    doc = sub.add_parser("doc", help="write an HTML reference of the schema and the record types")
    doc.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write index.html into")
    doc.add_argument("--db", action="append", metavar="PATH", help="database file or folder whose catalogue to document (repeatable, merged; default: the shipped database)")
    doc.set_defaults(func=cmd_doc)


def _load(paths):
    return load(paths if paths else None)


def cmd_validate(args) -> int:
    import_plugins(args.plugin)  # (a plugin's blocks and fault modes are types validate must know)
    try:
        database = _load([*args.paths, *args.db])
        problems = database_problems(database)
    except DatabaseError as exc:
        problems = exc.problems
    if problems:
        if args.json:
            print(json.dumps({"ok": False, "problems": [p.as_dict() for p in problems]}, indent=2))
        else:
            for p in problems:
                print(p, file=sys.stderr)
            n = len(problems)
            print(f"fes validate: {n} problem{'s' if n != 1 else ''}", file=sys.stderr)
        return 2
    summary = {
        "ok": True,
        "files": len(database.files),
        "tables": len(database.tables),
        "records": len(database.records),
        "types": len(database.types),
        "problems": [],
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"fes validate: OK: {summary['files']} files, {summary['tables']} tables, "
              f"{summary['records']} records, {summary['types']} record types")
    return 0


def database_problems(database) -> list:
    """What ``fes validate`` finds wrong with a database whose records hold, beyond them: the scenarios as
    wholes, the state-space designs' filter files, the design records' settings against their designs' bounds
    and the ports of the block classes FES does not ship; then each scenario to fly is assembled as a flight
    would be, and each campaign planned as its run would be, with the scenarios' assemblies (those found wrong
    already, or holding a record that is, left out: they would only say it again)."""
    from ..campaign.checks import campaign_problems
    from ..fdd.api import setting_problems
    from ..fdd.statespace import record_problems
    from ..graph.assemble import (assembly_problems, class_port_problems, resolve_scenario, scenario_ids,
                                  scenario_problems)

    flagged: set[str] = set()
    problems = (scenario_problems(database, flagged) + record_problems(database) + setting_problems(database)
                + class_port_problems(database))
    reported = _owners(database, problems)
    for sid in scenario_ids(database):
        if sid not in flagged and reported & set(resolve_scenario(database, sid).members):
            flagged.add(sid)
    assemblies: dict = {}
    flown, failed = assembly_problems(database, flagged, assemblies)
    planned = campaign_problems(database, assemblies, flagged | failed, reported)
    return problems + flown + planned


def _owners(database, problems) -> set[str]:
    """The records the ``problems`` lie in: in each one's file, the record that begins last at or before its
    line."""
    import bisect

    starts: dict[str, list[tuple[int, str]]] = {}
    for r in database.records.values():
        starts.setdefault(r.location.file, []).append((r.location.line, r.id))
    for v in starts.values():
        v.sort()
    out = set()
    for p in problems:
        records = starts.get(p.location.file, [])
        i = bisect.bisect_right(records, (p.location.line, "\uffff")) - 1
        if i >= 0:
            out.add(records[i][1])
    return out


def _json_value(v):
    if isinstance(v, str):
        return v
    a = np.asarray(v)
    return a.tolist()


def _inherited(database, record) -> dict:
    """Parameter name -> the record it comes from, for the parameters a record takes from the chain of
    records it ``extends`` (a scenario: the nearest that gives it, where the record itself does not)."""
    out: dict = {}
    seen = {record.id}
    r = record
    while True:
        parents = r.role_links("extends")
        r = database.records.get(parents[0].to) if parents else None
        if r is None or r.id in seen:
            return out
        seen.add(r.id)
        for name, p in r.parameters.items():
            # ``abstract`` says what the record itself is: it is not inherited
            if name != "abstract" and p.origin != "default" and name not in out and name in record.parameters \
                    and record.parameters[name].origin == "default":
                out[name] = r


def record_dict(database, rid: str) -> dict:
    """A record as plain data (for ``--json``): SI values, uncertainties, joints, links with their targets;
    the parameters a scenario inherits from those it extends with their values and where they come from."""
    r = database[rid]
    params = {}
    inherited = _inherited(database, r)
    for name in r.parameters:
        p = inherited[name].parameters[name] if name in inherited else r.parameters[name]
        d = {
            "value": _json_value(p.value),
            "unit": "text" if p.is_text else SI_UNIT.get(p.dimension, "1"),
            "dimension": p.dimension,
            "written_in": p.unit,
            "origin": "inherited" if name in inherited else p.origin,
        }
        if name in inherited:
            d["from"] = inherited[name].id
        if p.expr:
            d["expr"] = p.expr
        if p.lower is not None or p.upper is not None:
            d["bounds"] = [p.lower, p.upper]
        if p.uncertainty is not None:
            d["uncertainty"] = {"distribution": p.uncertainty.distribution,
                                **{k: _json_value(v) for k, v in p.uncertainty.args.items()}}
        if p.description:
            d["description"] = p.description
        params[p.name] = d
    links = []
    for lk in r.links:
        kind = "port" if lk.port else "parameter" if lk.parameter else "role"
        entry = {"kind": kind, "name": lk.port or lk.parameter or lk.role, "to": lk.to}
        target = database.records.get(lk.target_record)
        if target is not None:
            entry["target_type"] = target.type
        links.append(entry)
    joints = [{"name": j.name, "kind": j.kind, "parameters": list(j.parameters),
               **{k: _json_value(v) for k, v in j.data.items() if k not in ("triangles", "factor")}} for j in r.joints]
    return {"id": r.id, "type": r.type, "table": r.table, "location": str(r.location), "description": r.description,
            "parameters": params, "joints": joints, "links": links}


def cmd_show(args) -> int:
    database = _load(args.db)
    if args.record not in database:
        raise UsageError(f"no record {args.record!r} in the database" + suggest(args.record, database.records, "records"))
    d = record_dict(database, args.record)
    if args.json:
        print(json.dumps(d, indent=2))
        return 0
    print(f"{d['id']}  ({d['type']}, table {d['table']})  {d['location']}")
    if d["description"]:
        print(f"  {d['description']}")
    print("parameters (SI):")
    width = max((len(n) for n in d["parameters"]), default=0)
    for name, p in d["parameters"].items():
        param = database[p.get("from", args.record)].parameters[name]
        value = repr(param.value) if param.is_text else format_array(param.value) + (
            "" if p["unit"] == "1" else f" {p['unit']}")
        notes = []
        if p["origin"] == "inherited":
            notes.append(f"from {p['from']}, which it extends")
        elif p["origin"] != "file":
            notes.append(p["origin"])
        if "expr" in p:
            notes.append(f"= {p['expr']}")
        if "bounds" in p:
            lo, hi = p["bounds"]
            notes.append(f"in [{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}]")
        if "uncertainty" in p:
            u = dict(p["uncertainty"])
            notes.append(u.pop("distribution") + "(" + ", ".join(f"{k}={format_array(v)}" for k, v in u.items()) + ")")
        print(f"  {name:<{width}} = {value}" + (f"   [{'; '.join(notes)}]" if notes else ""))
    for j in d["joints"]:
        print(f"joint {j['name']}: {j['kind']} over {', '.join(j['parameters'])}")
    if d["links"]:
        print("links:")
        for lk in d["links"]:
            arrow = "->" if lk["kind"] == "role" else "<-"
            target = f" ({lk['target_type']})" if "target_type" in lk else ""
            print(f"  {lk['kind']} {lk['name']} {arrow} {lk['to']}{target}")
    return 0


def cmd_diff(args) -> int:
    from .diff import diff

    old, new = load(args.old), load(args.new)
    changes = diff(old, new)
    if args.json:
        print(json.dumps({"old": args.old, "new": args.new, "changes": [c.as_dict() for c in changes]}, indent=2))
    elif not changes:
        print("no differences")
    else:
        for c in changes:
            print(c)
    return 1 if (changes and args.exit_code) else 0


def cmd_doc(args) -> int:
    from .doc import write_reference

    database = _load(args.db)
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} exists and is not a folder")
    try:
        target = write_reference(database, out)
    except OSError as exc:
        raise UsageError(f"cannot write {out}: {exc.strerror or exc}") from None
    print(f"wrote {target}")
    return 0


__all__ = ["register", "record_dict"]
