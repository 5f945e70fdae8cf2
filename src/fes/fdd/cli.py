"""``fes designs list``, ``fes designs show`` and ``fes check-design``."""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

from ..db.cli import add_db_option
from ..errors import FesError, UsageError
from ..plugins import add_plugin_option, import_plugins


def register(sub) -> None:
    p = sub.add_parser("designs", help="list the FDD designs FES can find (built-in and installed)",
                       description="Designs are found by name (built-in, or installed by a package through the "
                       "entry-point group fes.designs), as module:Class or as path/to/file.py:Class.")
    dsub = p.add_subparsers(dest="designs_command", metavar="COMMAND")
    q = dsub.add_parser("list", help="built-in and installed designs with their versions")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_list)
    q = dsub.add_parser("show", help="a design's declarations: inputs, residuals, alarms, settings")
    q.add_argument("design", help="registered name, module:Class or path/to/file.py:Class")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_show)
    q = dsub.add_parser("linear", help="Varga's linear figures of a state-space filter on the design model",
                        description="The internal form of a linear residual filter on the global filters' lateral "
                        "design model: each surface panel's fault gain, the structure matrix, the decoupling from "
                        "the commands, the fault sensitivity condition and the fault-to-noise gap (A. Varga, "
                        "Solving Fault Diagnosis Problems, 2017; docs/designs.md). FILTER is a filter file (.npz, "
                        ".mat), an fdd.statespace record of the database or a design with a state-space filter "
                        "(hinf_global).")
    q.add_argument("design", metavar="FILTER")
    add_db_option(q)
    q.add_argument("--trim", action="append", default=[], metavar="ID",
                   help="linearise the database's aircraft at this initial.trim record (repeatable; default: the "
                   "shipped design model, at trim_rcam_design)")
    q.add_argument("--tolerance", type=float, default=None, metavar="FRACTION",
                   help="a residual responds to a fault whose gain is over this fraction of the largest (default "
                   "1e-4); the sensitivity condition and the gap are over the panels some residual responds to")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_linear)
    p.set_defaults(func=lambda args: _list(args) if args.designs_command is None else 0, json=False)

    p = sub.add_parser(
        "check-design", help="run the conformance suite on a design; exit 0 pass, 1 fail, 2 usage error",
        description="Check that a design keeps the design API's promises: declared signals on the bus and "
        "readable, steps that do not raise and return the declared shapes and dtypes, no NaN on nominal runs, "
        "batch invariance, determinism, the same results as a block in the engine, time per step. DESIGN is a "
        "design record of the database (fdd.design, fdd.design.*, fdd.statespace), a registered design name, "
        "module:Class or path/to/file.py:Class. Its "
        "inputs come from --scenario (simulated), --replay (a fes simulate file) or, by default, smooth "
        "synthetic signals. Each check's line is printed as it ends (on a terminal, the running check's too).")
    p.add_argument("design", metavar="DESIGN")
    add_db_option(p)
    p.add_argument("--bus", default=None, metavar="ID", help="bus record (default: the design record's, or the "
                   "only bus of the database)")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--scenario", default=None, metavar="ID", help="simulate this scenario (a nominal run and "
                     "--runs - 1 Monte Carlo runs) with the design in it")
    src.add_argument("--replay", default=None, metavar="FILE.h5", help="inputs from a fes simulate file")
    p.add_argument("--runs", type=int, default=8, help="runs (default 8)")
    p.add_argument("--duration", type=float, default=None, help="seconds of inputs (default 10, or the "
                   "scenario's)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE[UNIT]",
                   help="a setting of the design (repeatable), e.g. --set threshold=0.5deg")
    p.add_argument("--isolate", action="store_true", help="run the design in a separate process")
    p.add_argument("--timeout", type=float, default=None, metavar="SECONDS",
                   help="the longest a call of the design (reset, a step) may take, in process or isolated "
                   "(default 60); one that takes longer fails its check and ends the suite")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    add_plugin_option(p)
    p.set_defaults(func=_check)


# -- designs list / show -----------------------------------------------------------------------------------------


def _list(args) -> int:
    from .registry import available_designs

    entries = available_designs()
    if args.json:
        print(json.dumps([e.as_dict() for e in entries], indent=2))
        return 0
    if not entries:
        print("no designs found: none built in, none installed (entry-point group fes.designs)")
        return 0
    w = max(len(e.name) for e in entries)
    for e in entries:
        status = f"  ERROR: {e.error}" if e.error else ""
        authors = f"  ({', '.join(e.authors)})" if e.authors else ""
        print(f"{e.name:<{w}}  {e.version or '?':<8} {e.origin:<28} {e.target}{authors}{status}")
    return 0


def _show(args) -> int:
    from .api import declaration_problems
    from .registry import design_from_spec

    d = design_from_spec(args.design, base_dir=Path.cwd())
    try:
        problems = declaration_problems(d)
        if problems:  # (info() reads the declarations as they should be)
            raise UsageError(f"design {args.design!r} declares what FES cannot read: " + "; ".join(problems))
        info = d.info()
    finally:
        d.close()
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"{info['name']} {info['version']}" + (f" by {', '.join(info['authors'])}" if info["authors"] else ""))
    if info["description"]:
        print(f"  {info['description']}")
    print(f"  sample time {info['sample_time']:g} s, design API {info['api_version']}, "
          f"{'closed loop' if info['closed_loop'] else 'passive'}, {info['n_states']} states")
    shown = info.get("residual_units") or ()
    residuals = [f"{r} [{u}]" for r, u in zip(info["residuals"], shown)] if shown else info["residuals"]
    for key, values in (("inputs", info["inputs"]), ("residuals", residuals), ("alarms", info["alarms"]),
                        ("estimates", info["estimates"])):
        print(f"  {key}: {', '.join(values) or '(none)'}")
    for k, s in info["settings"].items():
        default = "required" if s["default"] is None else f"default {s['default']} {s['unit']}"
        bounds = d.settings[k].bounds
        print(f"  setting {k}: {default}" + (f", {bounds}" if bounds else "")
              + (f" - {s['description']}" if s["description"] else ""))
    return 0


def _linear(args) -> int:
    from ..words import counted
    from .linear_figures import TOLERANCE, linear_figures
    from .reference.lateral import lateral_model, load_model, shipped_model_path

    filt, name = _statespace_filter(args)
    tolerance = TOLERANCE if args.tolerance is None else args.tolerance
    if not math.isfinite(tolerance) or not 0 < tolerance < 1:
        raise UsageError(f"--tolerance must be between 0 and 1, got {args.tolerance:g}")
    if args.trim:
        from ..db import load

        db = load(args.db)
        models = [lateral_model(db, trim) for trim in args.trim]
    else:
        models = [load_model(shipped_model_path())]
    results = [(m, linear_figures(filt, m, tolerance)) for m in models]
    if args.json:
        print(json.dumps([{"design": name, "condition": m.condition, **r.as_dict()} for m, r in results], indent=2))
        return 0
    kind = "continuous" if filt.dt == 0 else f"discrete at {filt.dt:g} s"
    reads = "modelled surface positions" if results[0][1].reads == "positions" else "commands"
    print(f"{name}: {kind}, {counted(filt.n_states, 'state')}, {counted(filt.n_inputs, 'input')} (the "
          f"measurements and the {reads}), {counted(filt.n_outputs, 'residual')}")
    for m, r in results:
        c = m.condition
        print(f"on the design model at {c.get('trim', '?')} ({c.get('tas', float('nan')):g} m/s, "
              f"{c.get('altitude', float('nan')):g} m, {c.get('mass', float('nan')):g} kg):")
        w = max(len(s) for s in r.residuals)
        print(f"  {'||R_f|| (R_f(0))':<{w + 2}}" + "".join(f"{p:>17}" for p in r.panels) + "   per rad of fault")
        for i, res in enumerate(r.residuals):
            print(f"  {res:<{w + 2}}" + "".join(f"{g:>8.3g} ({s:>6.3g})" for g, s in zip(r.fault_gain[i], r.steady_gain[i])))
        print(f"  structure matrix (tolerance {r.tolerance:g} of the largest gain):")
        for i, res in enumerate(r.residuals):
            print(f"  {res:<{w + 2}}" + "".join(f"{v:>17d}" for v in r.structure[i]))
        print(f"  decoupling from the commands, ||R_d|| / max ||R_f||: {r.decoupling:.3g}")
        print(f"  fault sensitivity condition, min ||R_f,j|| / max ||R_f,j||: {r.sensitivity_condition:.3g}")
        print(f"  fault-to-noise gap, min ||R_f,j|| / ||R_w||: {r.fault_to_noise_gap:.3g} "
              f"(||R_w|| = {r.noise_gain:.3g}, the gusts in m/s and rad/s)")
    return 0


def _statespace_filter(args):
    """The linear filter FILTER names (a file, an fdd.statespace record, a design that has one) and its name."""
    from .api import DesignBlock
    from .statespace import load_statespace

    spec = args.design
    path = Path(spec)
    if path.suffix.lower() in (".npz", ".mat"):
        return load_statespace(path), path.name
    db = _database(args.db) if args.db is not None or ":" not in spec else None
    if db is not None and spec in db:  # a design record (fdd.statespace, fdd.design, ...): the design it makes
        from ..errors import AssemblyError
        from ..graph.block import block_class
        from .api import record_design

        rec = db[spec]
        cls = block_class(rec.type)
        if cls is None or not issubclass(cls, DesignBlock):
            raise UsageError(f"{spec!r} is a {rec.type} record, not a design record")
        try:
            d = record_design(rec)
        except AssemblyError as exc:
            raise UsageError("; ".join(p.message for p in exc.problems)) from None
    else:
        from .registry import design_from_spec

        d = design_from_spec(spec, base_dir=Path.cwd())
    try:
        filt = getattr(d, "statespace_filter", None)
    finally:
        d.close()
    if filt is None:
        raise UsageError(f"design {spec!r} has no state-space filter (statespace_filter): the linear figures are "
                         "for linear residual filters (a file, an fdd.statespace record, hinf_global)")
    return filt, spec


# -- check-design ---------------------------------------------------------------------------------------------------


#: the longest --timeout (s), a day: the POSIX timer and the worker's wait take no more
MAX_TIMEOUT = 86400.0


def _check(args) -> int:
    from ..graph.assemble import MAX_SEED
    from .conformance import alarm_vocabulary, base_steps, check_design, parse_set, traces_from_simulation

    if args.runs < 1:
        raise UsageError("--runs must be at least 1")
    if not 0 <= args.seed < MAX_SEED:
        raise UsageError(f"--seed must be a whole number from 0 to {MAX_SEED - 1}, got {args.seed}")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise UsageError(f"--duration must be a positive number of seconds, got {args.duration:g}")
    if args.timeout is None:
        from .isolation import CALL_TIMEOUT

        args.timeout = CALL_TIMEOUT
    elif not (math.isfinite(args.timeout) and 0 < args.timeout <= MAX_TIMEOUT):
        raise UsageError(f"--timeout must be a positive number of seconds up to {MAX_TIMEOUT:g}, got {args.timeout:g}")
    import_plugins(args.plugin)
    db = _database(args.db)
    from .api import declaration_problems
    from .conformance import CallTimeout, CallTimer

    timer = CallTimer(args.timeout, active=not args.isolate)
    try:  # a design's import and constructor are its code too: bounded as its calls are (in process)
        with timer, timer.call():
            subject, record = _subject(args, db)
            probe = subject.make()
    except (CallTimeout, UsageError):
        if not timer.expired:  # (the registry reports a constructor's exception as a UsageError)
            raise
        print(f"fes check-design: design {args.design!r}: importing and making it did not return within "
              f"{args.timeout:g} s (--timeout)", file=sys.stderr)
        return 1
    if db is not None:
        words, targets = alarm_vocabulary(db)
        subject = dataclasses.replace(subject, alarm_words=words, alarm_targets=targets, base_steps=base_steps(db))
    traces = None
    failures = None
    try:
        numeric = set() if record is None else {n for n, ps in db.types[record.type].parameters.items()
                                                  if ps.kind != "text"}  # (not a record's authors, file, ...)
        _check_set(args.set, probe, numeric)
        _check_record(record, probe, parse_set(args.set)[0])
        if declaration_problems(probe) or subject.bus.refusals(probe.name, subject.record_id, probe.inputs):
            pass  # nothing to simulate: the suite reports why
        elif args.replay:
            traces = traces_from_simulation(args.replay, probe, args.runs)
        elif args.scenario:
            traces, failures = _from_scenario(args, db, subject, record, probe)
    finally:
        probe.close()
    report = check_design(subject, traces, n_runs=args.runs, duration=args.duration or 10.0, seed=args.seed,
                          scenario_failures=failures, timeout=args.timeout,
                          echo=None if args.json else _echo(sys.stdout))
    print(json.dumps(report.as_dict(), indent=2) if args.json else report.verdict(), flush=True)
    return 0 if report.passed else 1


def _echo(stream):
    """Prints the report's lines as they come; on a terminal also the check that has started, which its line
    then overwrites (it is at least as long)."""
    tty = stream.isatty()

    def echo(line: str, pending: bool = False) -> None:
        if not pending:
            print(line, file=stream, flush=True)
        elif tty:
            print(line, end="\r", file=stream, flush=True)

    return echo


def _check_set(items, design, record_parameters=frozenset()) -> None:
    """The ``--set`` settings against the design's declared ones (and, for a design record, its type's other
    parameters, such as a state-space design's ``sample_time``): a name neither declares, a value that is not
    finite, of another dimension than the setting's or out of its bounds, is the command line's mistake (exit
    2), not the design's. A setting the design declares wrongly is left to the suite, which reports it."""
    from ..db.catalogue import suggest
    from ..db.units import UNITS
    from .api import Setting, declaration_problems
    from .conformance import parse_set

    declared = getattr(design, "settings", {}) or {}
    values, dims = parse_set(items)
    given = {item.partition("=")[0].strip(): item.strip() for item in items}
    readable = not declaration_problems(design)  # (wrong declarations, bounds among them, are the suite's)
    for name, dim in dims.items():
        if name not in declared and name not in record_parameters:
            known = sorted({*declared, *record_parameters})
            raise UsageError(f"--set {name}: design {design.name!r} has no setting {name!r}"
                             + (suggest(name, known, "its settings") or f"; its settings: {', '.join(known) or '(none)'}"))
        spec = declared.get(name)
        if not isinstance(spec, Setting) or spec.unit not in UNITS:
            continue
        if dim != spec.dimension and np.isfinite(values[name]).all():  # (a NaN has no dimension to compare)
            raise UsageError(f"--set {name}: design {design.name!r} declares it in {spec.unit} ({spec.dimension}); "
                             f"the value given is {dim}")
        v = np.asarray(values[name], dtype=float)
        if readable and v.size != 1 and v.shape != tuple(spec.shape):  # (one value sets every element)
            raise UsageError(f"--set {given[name]}: setting {name!r} of design {design.name!r} takes "
                             f"{int(np.prod(spec.shape))} value(s) (shape {spec.shape or 'scalar'}), got {v.size}")
        problem = spec.check(values[name]) if readable else None
        if problem:
            raise UsageError(f"--set {given[name]}: setting {name!r} of design {design.name!r} {problem}")


def _check_record(record, design, overridden) -> None:
    """A design record's settings against its design's bounds, as ``fes validate`` checks them (exit 2, at the
    lines of the database), those ``--set`` overrides aside."""
    from ..errors import DatabaseError
    from .api import declaration_problems, record_setting_problems

    if record is not None and not declaration_problems(design):
        problems = record_setting_problems(record, design, skip=overridden)
        if problems:
            raise DatabaseError(problems)


def _database(paths):
    from ..db import load

    try:
        return load(paths)
    except FesError:
        if paths is None:
            return None
        raise


def _subject(args, db):
    from ..db.model import Record
    from ..graph.block import block_class
    from .api import DesignBlock
    from .bus import BUS_TYPE, Bus, given_bus
    from .conformance import Subject, parse_set
    from .registry import design_from_spec, design_record

    record: Record | None = db.records.get(args.design) if db is not None else None
    if record is not None and block_class(record.type) is not None and issubclass(block_class(record.type),
                                                                                  DesignBlock):
        cls = block_class(record.type)
        links = record.role_links("bus")
        bus_id = given_bus(args.bus, db) or (links[0].to if links else None)
        if bus_id is None or bus_id not in db:
            raise UsageError(f"design record {record.id!r} links to no bus record in the database")
        bus = Bus.from_record(db[bus_id])
        params = {k: p.value for k, p in record.parameters.items()}
        dims = {k: p.dimension for k, p in record.parameters.items() if k not in cls.FIXED_PARAMETERS}
        values, set_dims = parse_set(args.set)
        params.update(values)
        dims.update(set_dims)
        if args.isolate:
            params["isolation"] = "process"
        from ..graph.block import BlockContext, Params

        def make():
            n = 1
            p = Params({k: v if isinstance(v, str) else np.asarray(v, float)[None] for k, v in params.items()})
            ctx = BlockContext(record.id, n, 1.0, location=record.location)
            return cls.make_design(p, ctx)

        return Subject(f"record {record.id}", make, bus, params, dims, cls, record.id), record
    if record is not None:
        raise UsageError(f"record {args.design!r} is a {record.type!r}, not a design record")
    if db is None:
        raise UsageError("cannot load the shipped database to find a bus; give --db with a bus record")
    spec = args.design
    design_from_spec(spec, base_dir=Path.cwd(), isolate=False) if not args.isolate else None  # fail early
    buses = [r for r in db.of_type(BUS_TYPE) if r.type == BUS_TYPE]
    if given_bus(args.bus, db):
        bus_rec = db[args.bus]
    elif len(buses) == 1:
        bus_rec = buses[0]
    else:
        raise UsageError("give --bus ID: the database has " + (
            f"{len(buses)} bus records ({', '.join(r.id for r in buses)})" if buses else "no bus record"))
    values, dims = parse_set(args.set)
    # the block's name in messages: the class's, as a campaign's --design names it
    block_name = design_record(spec, bus_rec.id).id
    return Subject(spec, lambda: design_from_spec(spec, base_dir=Path.cwd(), isolate=args.isolate),
                   Bus.from_record(bus_rec), values, dims, DesignBlock, block_name), None


def _from_scenario(args, db, subject, record, probe):
    """Simulate the scenario (nominal run, then Monte Carlo runs) with the design in it; its logged inputs."""
    from ..graph.assemble import assemble
    from ..graph.engine import Engine
    from .bus import check_against_graph
    from .conformance import CallTimer, InputTraces, limited
    from .isolation import IsolatedDesign
    from .registry import design_record

    if record is None:
        settings = {k: v for k, v in subject.params.items()}
        record = design_record(subject.spec, subject.bus.id, record_id=subject.record_id, settings=settings,
                               isolate=args.isolate)
        db.records[record.id] = record
    runs = []
    failures: list[str] = []
    values = []
    duration = None
    problems: list[str] = []
    for unit_points, n, first in ((None, 1, 0), ("random", args.runs - 1, 1)):
        if n < 1:
            continue
        asm = assemble(db, args.scenario, n, seed=args.seed, unit_points=unit_points,
                       run_indices=np.arange(first, first + n), extra_members=[record.id])
        if not problems:
            problems = check_against_graph(subject.bus, asm.graph)
        duration = args.duration or asm.scenario.duration
        log = list(probe.inputs)
        block = asm.graph.blocks[record.id]
        # a call past the limit fails the design's runs (the block records it), the flight goes on without it
        design = limited(block.design, args.timeout)
        if not args.json:  # (the suite's lines come after the flights: say what is taking the time)
            what = "the nominal run" if first == 0 else f"{n} Monte Carlo run(s)"
            print(f"flying {args.scenario}: {what} x {duration:g} s ...", file=sys.stderr, flush=True)
        with CallTimer(args.timeout, active=not isinstance(design, IsolatedDesign)) as timer:
            with timer.watching(design):
                res = Engine(asm.graph).run(duration, log=log)
        failures += block.failure_messages()
        ts = float(probe.sample_time)
        k = int(round(ts / res.base_step))
        values.append(np.stack([res[s][:, ::k].astype(float) for s in log], axis=2))
        runs.append(res.run_indices)
        block.design.close()
    if problems:
        failures.append("; ".join(problems))
    v = np.concatenate(values, axis=0)
    t = np.arange(v.shape[1]) * float(probe.sample_time)
    return InputTraces(t, v, f"scenario {args.scenario}: nominal run + {args.runs - 1} Monte Carlo runs x "
                       f"{duration:g} s", np.concatenate(runs)), failures
