"""``fes campaign run | list | status`` and ``fes replay``."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..db.cli import add_db_option
from ..errors import FesError, UsageError
from ..paths import HDF5_SUFFIXES, output_file
from ..plugins import add_plugin_option


def register(sub) -> None:
    from ..fdd.registry import add_design_arguments

    p = sub.add_parser("campaign", help="Monte Carlo campaigns: run, list, status",
                       description="Run campaigns (scenarios x designs x samples) and inspect their results.")
    csub = p.add_subparsers(dest="campaign_command", metavar="COMMAND")

    r = csub.add_parser("run", help="run a campaign and write its results (HDF5)",
                        description="Run CAMPAIGN (a campaign record of the database) in chunks of runs on local "
                        "processes (default, one per core), in the driver (--serial), or on Dask. Each finished "
                        "chunk is kept in OUTPUT.parts/ as it completes, so a killed campaign loses only the chunks "
                        "in flight and --resume completes it; at the end the chunks are merged into OUTPUT.")
    r.add_argument("campaign", help="campaign record id (fes campaign list shows them)")
    r.add_argument("-o", "--output", required=True, help="results file to write (e.g. results.h5)")
    where = r.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="local worker processes (default: the number of cores)")
    where.add_argument("--serial", action="store_true", help="simulate in this process, one chunk at a time")
    where.add_argument("--scheduler", default=None, metavar="ADDR",
                       help="a running Dask scheduler, tcp://HOST:PORT (needs fes[dask])")
    where.add_argument("--dask-local", type=int, default=None, metavar="N",
                       help="start a Dask LocalCluster of N worker processes (needs fes[dask])")
    r.add_argument("--resume", action="store_true", help="complete an interrupted campaign (keeps finished chunks)")
    r.add_argument("--max-attempts", type=int, default=None, metavar="K",
                   help="tries of a chunk whose worker dies before it is recorded as failed (default 3; on a "
                        "Dask scheduler, its own allowed-failures setting)")
    r.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    add_strict_option(r)
    add_subset_options(r)
    add_design_arguments(r)
    add_db_option(r)
    add_plugin_option(r, workers=True)
    r.set_defaults(func=_run)

    ls = csub.add_parser("list", help="list the campaigns of the database",
                         description="List the campaign records of the database with their size.")
    add_db_option(ls)
    ls.add_argument("--json", action="store_true", help="print JSON")
    ls.set_defaults(func=_list)

    st = csub.add_parser("status", help="how far a campaign's results are",
                         description="Summarise a results file, or the parts folder of a campaign in progress "
                         "(RESULTS.parts/): chunks done, runs by status, examples of failed runs.")
    st.add_argument("results", help="results file given to fes campaign run -o, or its parts folder (RESULTS.parts/)")
    st.add_argument("--json", action="store_true", help="print JSON")
    st.set_defaults(func=_status)
    p.set_defaults(func=lambda args: (p.print_help(sys.stderr), 2)[1])

    rp = sub.add_parser("replay", help="re-simulate one run of a campaign from its results file",
                        description="Re-simulate run RUN_ID from what RESULTS recorded (scenario, designs, case, "
                        "uncertainty draw, seed) and compare its traces and alarm events with the stored ones. "
                        "Exit status 1 if they differ.")
    rp.add_argument("results", help="results file written by fes campaign run")
    rp.add_argument("run", type=int, metavar="RUN_ID", help="run id (the runs table's 'run' column)")
    rp.add_argument("-o", "--output", default=None,
                    help="write the replayed traces to a simulation file (fes plot reads it)")
    add_db_option(rp)
    add_plugin_option(rp)
    rp.set_defaults(func=_replay)


def _run(args) -> int:
    from ..db import load
    from .executors import ClusterError, make_executor
    from .runner import run_campaign
    from .store import ResultsFile, design_failure_lines, parts_dir

    output_file(args.output, keep_results=False, suffixes=HDF5_SUFFIXES)  # before the campaign
    if args.max_attempts is not None and args.max_attempts < 1:
        raise UsageError(f"--max-attempts must be at least 1, got {args.max_attempts}")
    if args.max_attempts is not None and args.scheduler:
        print("fes campaign run: --max-attempts applies to local workers; on a Dask scheduler its own setting "
              "distributed.scheduler.allowed-failures decides how often a chunk is tried again", file=sys.stderr)
    attempts = 3 if args.max_attempts is None else args.max_attempts
    if args.scheduler:
        absolute_paths_for_scheduler(args)
    check_subset_options(args)
    db = load(args.db)
    campaign = args.campaign
    if args.design or args.compare or args.bus or args.samples is not None or args.scenario:
        import dataclasses

        from ..fdd.registry import designs_from_arguments
        from .spec import CampaignSpec

        spec = subset(CampaignSpec.from_db(db, args.campaign), args)
        if args.design or args.compare or args.bus:
            spec = dataclasses.replace(spec, designs=designs_from_arguments(
                db, args.design or [], bus=args.bus, like=spec.designs, compare=args.compare))
        campaign = spec
    if args.resume and not Path(args.output).exists() and not parts_dir(args.output).exists():
        print(f"fes campaign run: nothing to resume at {args.output} (no results, no parts folder): running the "
              "whole campaign", file=sys.stderr)  # (a mistyped -o would otherwise go unnoticed)
    executor = make_executor(workers=args.workers, scheduler=args.scheduler, dask_local=args.dask_local,
                             serial=args.serial, max_attempts=attempts)
    try:
        summary = run_campaign(db, campaign, args.output, executor=executor, resume=args.resume,
                               progress=False if args.quiet else None, plugins=args.plugin, db_paths=args.db,
                               max_attempts=attempts)
    except (KeyboardInterrupt, ClusterError) as exc:
        return stopped("fes campaign run", exc, parts_dir(args.output),
                       "complete the campaign with the same command and --resume")
    except UsageError as exc:
        if not (args.resume and "other settings" in str(exc)):
            raise
        from .spec import CampaignSpec

        spec = campaign if isinstance(campaign, CampaignSpec) else CampaignSpec.from_db(db, campaign)
        what = mismatch(args.output, spec, db)
        raise UsageError(f"{exc} (it holds {what})" if what else str(exc)) from None
    res = ResultsFile(summary.output)
    if not args.quiet:
        print(summary.line())
        for line in design_failure_lines(res.designs, res.run_designs):
            print(f"fes campaign run: {line}", file=sys.stderr)
    return strict_exit("fes campaign run", args, res.runs, res.designs, res.run_designs)


def add_subset_options(p) -> None:
    """``--samples N`` and ``--scenario ID`` (repeatable): a smaller campaign than the record's, for a first
    try. It is another campaign (its own fingerprint): ``--resume`` completes only one started with the same."""
    p.add_argument("--samples", type=int, default=None, metavar="N",
                   help="Monte Carlo samples per scenario instead of the campaign's (repetitions per grid point "
                        "for a grid campaign; the nominal run besides): a shorter campaign, and another one, "
                        "which --resume and a reused results file must match")
    p.add_argument("--scenario", action="append", default=None, metavar="ID",
                   help="run only this scenario of the campaign's (repeatable; fes campaign list shows them); "
                        "another campaign, as with --samples")


def check_subset_options(args) -> None:
    """``--samples`` refused before any work where it cannot be a number of samples."""
    if args.samples is not None and args.samples < 1:
        raise UsageError(f"--samples must be at least 1, got {args.samples}")


def subset(spec, args):
    """``spec`` with the command line's ``--samples`` and ``--scenario`` applied (as
    ``dataclasses.replace(spec, samples=..., scenarios=...)``); a scenario not of the campaign is refused."""
    import dataclasses

    check_subset_options(args)
    changes = {}
    if args.samples is not None:
        changes["samples"] = args.samples
    if args.scenario:
        unknown = [s for s in dict.fromkeys(args.scenario) if s not in spec.scenarios]
        if unknown:
            what = "a scenario" if len(unknown) == 1 else "scenarios"
            raise UsageError(f"--scenario {', '.join(map(repr, unknown))}: not {what} of campaign {spec.id!r}; "
                             f"its scenarios: {', '.join(spec.scenarios)}")
        wanted = set(args.scenario)
        changes["scenarios"] = tuple(s for s in spec.scenarios if s in wanted)  # the campaign's order
    return dataclasses.replace(spec, **changes) if changes else spec


def _stored(output: Path) -> tuple[dict, dict, dict] | None:
    """The campaign settings, provenance and code hashes (:attr:`fes.campaign.runner.Plan.code`; {} in files
    written before they were kept) that ``output`` holds, where the runner compares them: the plan of its parts
    folder when there is one, else the results file; None where neither can be read."""
    from .store import PartsFolder, parts_dir

    folder = PartsFolder(parts_dir(output))
    if folder.path.is_dir():
        plan = folder.plan_or_none()
        return None if plan is None else (plan.get("campaign", {}), plan.get("provenance", {}), plan.get("code", {}))
    try:
        import h5py

        with h5py.File(output, "r") as f:
            prov = dict(f["provenance"].attrs)
        return (json.loads(prov["campaign"]), {"database_files": json.loads(prov.get("database_files", "[]"))},
                json.loads(prov.get("code", "{}")))
    except (OSError, KeyError, ValueError):
        return None


def _listed(values) -> str:
    if isinstance(values, (list, tuple)):
        return ", ".join(map(str, values)) or "(none)"
    return str(values)


def mismatch(output, spec, db) -> str | None:
    """What differs between the campaign ``output`` holds and ``spec`` on ``db``, as far as the stored settings,
    provenance and code hashes tell (a file written before the hashes were kept: the files the designs read, one
    of which changed): one phrase, or None where nothing stored tells."""
    stored = _stored(Path(output))
    if stored is None:
        return None
    there, prov, code = stored
    here = spec.as_dict()
    if there.get("id") != spec.id:
        return f"the results of campaign {there.get('id')!r}, not of {spec.id!r}"
    causes = []
    if list(there.get("designs", [])) != list(here["designs"]):
        causes.append(f"other designs ({_listed(there.get('designs', []))} there; {_listed(here['designs'])} here)")
    for key in sorted(here):
        if key not in ("id", "designs", "record") and key in there and there[key] != here[key]:
            causes.append(f"other {key} ({_listed(there[key])} there; {_listed(here[key])} here)")
    old = {f.get("path"): f.get("sha256") for f in prov.get("database_files", []) if isinstance(f, dict)}
    new = {f.path: f.sha256 for f in db.files}
    changed = [p for p in new if p in old and old[p] != new[p]]
    for what, paths in (("changed since", changed), ("not in it", [p for p in new if p not in old]),
                        ("not given here", [p for p in old if p not in new])):
        if paths:
            causes.append(f"database files {what} ({', '.join(paths[:3])}{' ...' if len(paths) > 3 else ''})")
    if causes:
        return f"campaign {spec.id!r} with " + ", ".join(causes)
    if code:  # a file that keeps the code hashes: they tell, or what differs is none of what it records
        changed = _changed_code(code, spec, db)
        return f"campaign {spec.id!r} with the same designs, settings and database files, but {changed}" \
            if changed else None
    import os

    from ..fdd.registry import is_file_spec, spec_path

    files = {}
    for d in spec.designs:
        rec = db.records.get(d)
        for name in ("plugin", "file"):
            value = rec.get(name) if rec is not None else None
            if not (isinstance(value, str) and value):
                continue
            path = value.rpartition(":")[0] if name == "plugin" and ":" in value else value
            if name == "file" or is_file_spec(path):  # (a module's design: no file of its own to name)
                full = spec_path(path, Path(rec.location.file).parent if rec.location.file else None)
                shown = os.path.relpath(full)
                files.setdefault(full if shown.startswith("..") else shown, []).append(d)
    which = "; ".join(f"{p} of {', '.join(ds)}" for p, ds in files.items())
    return (f"campaign {spec.id!r} with the same designs, settings and database files: so the code or filter "
            "file of one of its designs" + (f" ({which})" if which else "") + " or a plugin block's code has "
            "changed since (the results keep no hashes of them to say which)")


def _changed_code(stored: dict, spec, db) -> str | None:
    """Which designs' code or filter files, and which plugin block types' code, hash otherwise now than in
    ``stored`` (the code hashes a results file keeps), said as a phrase; None where the file keeps none, or
    they all agree (or the campaign cannot be planned here to tell)."""
    if not stored:
        return None
    from ..errors import FesError
    from .runner import plan_campaign

    try:
        now = plan_campaign(db, spec).code
    except FesError:
        return None
    said = []
    for kind, what in (("designs", "the code or filter file of design"), ("plugins", "the code of plugin block")):
        old, new = stored.get(kind, {}), now.get(kind, {})
        differ = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        if differ:
            said.append(f"{what}{'s' if len(differ) > 1 else ''} {', '.join(differ)} changed since")
    return "; ".join(said) or None


def add_strict_option(p) -> None:
    p.add_argument("--strict", action="store_true",
                   help="exit 1 when a run did not fly to the end or a design failed in any run (the results are "
                        "written all the same): for scripts that must not pass a broken design")


def strict_exit(command: str, args, runs: dict, designs: dict, run_designs: dict) -> int:
    """The exit code after a campaign: 1 under ``--strict`` where it had failures (said on stderr), else 0."""
    from .store import strict_failures

    failures = strict_failures(runs, designs, run_designs) if args.strict else None
    if failures:
        print(f"{command}: --strict: {failures}", file=sys.stderr)
        return 1
    return 0


def stopped(command: str, exc: BaseException, parts, then: str) -> int:
    """Say that a campaign was stopped from outside its runs (Ctrl-C, or a :class:`ClusterError`), with the
    folder ``parts`` that keeps its finished chunks and what to do ``then``; the exit code (130 for Ctrl-C)."""
    interrupted = isinstance(exc, KeyboardInterrupt)
    kept = any(Path(parts).glob("chunk-*.h5"))
    where = f"the finished chunks are kept in {parts}" if kept else "no chunk had finished, so none is kept"
    print(f"{command}: {'interrupted' if interrupted else exc}; {where}; {then}", file=sys.stderr)
    return 130 if interrupted else exc.exit_code


def absolute_paths_for_scheduler(args) -> None:
    """Relative paths as absolute ones: a Dask scheduler's workers run in folders of their own, where a plugin
    file, a design file or a record's file given relative to this folder would not be found. (The driver
    sends those files' contents with the campaign, by these paths: :mod:`fes.files`.)"""
    from ..fdd.registry import is_file_spec, spec_path

    args.db = [str(Path(p).resolve()) for p in args.db] if args.db else args.db
    args.plugin = [str(spec_path(p)) if is_file_spec(p) else p for p in (args.plugin or [])]
    designs = []
    for spec in args.design or []:
        path, sep, attr = spec.rpartition(":")
        designs.append(f"{spec_path(path)}{sep}{attr}" if sep and is_file_spec(path) else spec)
    args.design = designs or args.design


def _list(args) -> int:
    from ..db import load
    from .spec import CampaignError, campaigns

    db = load(args.db)
    items = campaigns(db)
    if args.json:
        out = []
        for c in items:
            if isinstance(c, CampaignError):
                out.append({"error": str(c)})
            else:
                out.append({"id": c.id, "scenarios": list(c.scenarios), "designs": list(c.designs),
                            "sampling": c.sampling, "samples": c.samples,
                            "cases": c.cases_per_scenario * len(c.scenarios),
                            "seed": c.seed, "chunk_size": c.chunk_size, "purpose": c.purpose})
        print(json.dumps(out, indent=1))
        return 0
    if not items:
        print("no campaign in the database")
        return 0
    for c in items:
        if isinstance(c, CampaignError):
            print(f"(invalid) {c}")
            continue
        sampling = c.sampling + (" " + " ".join(f"{a.dimension}={a.levels}" for a in c.grid) if c.grid else "")
        print(f"{c.id}: {len(c.scenarios)} scenario(s) x {c.cases_per_scenario} case(s) "
              f"({sampling}, seed {c.seed}, chunks of {c.chunk_size}); designs: {', '.join(c.designs) or '(none)'}; "
              f"purpose {c.purpose}")
    return 0


def _status(args) -> int:
    from .store import parts_dir, status_summary

    path = Path(args.results)
    if path.name.endswith(".parts") and path.is_dir() and not parts_dir(path).exists():
        path = path.with_name(path.name[:-len(".parts")])  # the parts folder named: the campaign it belongs to
    s = status_summary(path)
    if args.json:
        print(json.dumps(s, indent=1))
        return 0
    counts = ", ".join(f"{v} {k}" for k, v in s["counts"].items())
    if s.get("damaged_chunks"):
        print(f"{s['file']}: the shards of chunk(s) {', '.join(map(str, s['damaged_chunks']))} cannot be read; "
              "--resume runs them again", file=sys.stderr)
    if s["complete"]:
        print(f"{s['file']}: campaign {s['campaign']}, complete: {s['n_runs']} runs in {s['n_chunks']} chunks "
              f"({counts})")
    elif s["driver_pid"] is not None:  # a driver holds it: running, not interrupted
        pid = f" (process {s['driver_pid']})" if s["driver_pid"] else ""
        print(f"{s['file']}: campaign {s['campaign']}, running{pid}: {s['chunks_done']} of {s['n_chunks']} chunks "
              f"done ({counts})")
    else:
        print(f"{s['file']}: campaign {s['campaign']}, in progress: {s['chunks_done']} of {s['n_chunks']} chunks "
              f"done ({counts}); complete it with (adding any --design it was started "
              f"with):\n  {s['resume']}")
    for e in s["failed_examples"]:
        print(f"  run {e['run']} ({e['scenario']}): {e['status']}: {e['error']}")
    return 0


def _replay(args) -> int:
    import numpy as np

    from .replay import replay

    if args.run < 0:
        raise UsageError(f"RUN_ID must be a run id (0 or more), got {args.run}")
    if args.output:
        output_file(args.output, suffixes=HDF5_SUFFIXES)  # before the flight: nor the results it replays
    r = replay(args.results, args.run, db_paths=args.db, plugins=args.plugin)
    res = r.result
    diffs = r.differences()
    why = f" ({res.error[0]})" if res.error[0] else ""
    print(f"run {r.run}: scenario {r.scenario}, case {int(r.task.cases[0])}, designs: "
          f"{', '.join(res.designs) or '(none)'}; status {res.status[0]}{why}")
    width = max([len(n) for n in diffs] + [6])
    for name, d in diffs.items():
        y = np.asarray(r.trace(name), dtype=float)
        y2 = y.reshape(y.shape[0], -1)
        finite = y2[np.isfinite(y2)]
        lo, hi = (finite.min(), finite.max()) if finite.size else (np.nan, np.nan)
        last = y2[-1]
        same = "= stored" if d == 0.0 else f"DIFFERS from stored (max |diff| {d:.3g})"
        unit = f" {r.units.get(name)}" if r.units.get(name) not in (None, "", "1") else ""
        print(f"  {name:<{width}}  min {lo: .6g}  max {hi: .6g}  final {np.array2string(last, precision=6)}{unit}"
              f"  {same}")
    ev = res.events
    rising = ev["edge"] > 0
    for j, dname in enumerate(res.designs):
        sel = rising & (ev["design"] == j)
        if sel.any():
            times = ", ".join(f"{t:g}" for t in ev["time"][sel][:8]) + (" ..." if sel.sum() > 8 else "")
            print(f"  {dname}: {int(sel.sum())} alarm rising edge(s) at t = {times} s")
    print("alarm events " + ("= stored" if r.events_match else "DIFFER from stored"))
    if args.output:
        _write(args.output, r)
        print(f"replayed traces -> {args.output}")
    return 0 if r.matches else 1


def _write(path, r) -> None:
    import numpy as np

    from .. import graph
    from ..graph.io import write_simulation

    res = r.result
    sim = graph.SimulationResult(
        time=r.time, signals=res.traces, run_indices=np.asarray(r.task.cases), diverged=np.array(
            [s == "diverged" for s in res.status]), diverged_time=res.diverged_time,
        diverged_signal=res.diverged_signal, base_step=r.base_step, n_steps=int(res.timings.get("steps", 0)))
    try:
        write_simulation(path, sim, scenario=r.scenario, seed=int(r.task.seed), duration=r.task.duration,
                         decimation=r.task.decimation, database_hash=r.database_hash,
                         nominal=r.task.unit_points is None,
                         units=r.units, parameters=res.parameters)
    except OSError as exc:
        raise FesError(f"cannot write {path}: {exc}") from None
