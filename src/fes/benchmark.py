"""``fes benchmark``: the main job. Run the default assessment campaign with the reference designs, then score
it and write the report.

``fes benchmark`` with no arguments runs the shipped database's default assessment campaign (:func:`default_campaign`)
with the designs it links and writes, to ``./fes-report``: ``results.h5`` (the campaign), ``fom.json`` (the
figures of merit, ``docs/fom.md``), ``report.html`` (self-contained) and ``report.pdf``. Run again, it reuses a
complete ``results.h5`` of the same campaign (or completes an interrupted one) and rebuilds the report.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

from .db.cli import add_db_option
from .errors import FesError, UsageError
from .plugins import add_plugin_option

#: campaign ids ``fes benchmark`` looks for first, in this order
DEFAULT_CAMPAIGN_IDS = ("benchmark", "assessment", "default_assessment")


def default_campaign(db) -> tuple[str, str]:
    """The campaign ``fes benchmark`` runs without ``--campaign``, and why it was chosen.

    The first of :data:`DEFAULT_CAMPAIGN_IDS` the database has; else its only campaign of purpose
    ``assessment`` (the first by id when there are several); else its only campaign.
    """
    from .campaign.spec import CampaignError, campaigns

    specs = [c for c in campaigns(db) if not isinstance(c, CampaignError)]
    ids = {c.id: c for c in specs}
    for cid in DEFAULT_CAMPAIGN_IDS:
        if cid in ids:
            return cid, f"the default campaign {cid!r}"
    assess = sorted(c.id for c in specs if c.purpose == "assessment")
    if assess:
        why = "the database's assessment campaign" if len(assess) == 1 else \
            f"the first of the assessment campaigns ({', '.join(assess)})"
        return assess[0], why
    if len(specs) == 1:
        return specs[0].id, "the database's only campaign (no assessment campaign)"
    known = ", ".join(sorted(ids)) or "(none)"
    raise UsageError(f"the database has no assessment campaign to run by default; choose one with --campaign "
                     f"(campaigns: {known})")


def register(sub) -> None:
    from .campaign.cli import add_strict_option, add_subset_options
    from .fdd.registry import add_design_arguments

    p = sub.add_parser("benchmark", help="run the assessment campaign, score the designs, write the report",
                       description="The main job: run the default assessment campaign of the database (or "
                       "--campaign) with its reference designs (or --design), then write results.h5, fom.json, "
                       "report.html and report.pdf to DIR. A complete results.h5 of the same campaign in DIR is "
                       "reused, an interrupted one completed. --samples and --scenario make it shorter (another "
                       "campaign, in another DIR).")
    add_design_arguments(p)
    p.add_argument("--campaign", default=None, metavar="NAME", help="campaign record (default: the assessment campaign)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes, for the simulation and for drawing the report (default: one per core)")
    p.add_argument("--serial", action="store_true", help="simulate and draw the report in this process")
    p.add_argument("--scheduler", default=None, metavar="ADDR",
                   help="simulate on a running Dask scheduler, tcp://HOST:PORT (needs fes[dask]); the report is "
                        "drawn here")
    p.add_argument("--dask-local", type=int, default=None, metavar="N",
                   help="simulate on a Dask LocalCluster of N worker processes (needs fes[dask])")
    p.add_argument("-o", "--output", default="fes-report", metavar="DIR", help="folder to write (default fes-report)")
    add_db_option(p)
    add_plugin_option(p, workers=True)
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    add_strict_option(p)
    add_subset_options(p)
    p.set_defaults(func=_benchmark)


def _benchmark(args) -> int:
    from .campaign.cli import (absolute_paths_for_scheduler, check_subset_options, mismatch, stopped, strict_exit,
                               subset)
    from .campaign.executors import ClusterError, make_executor
    from .campaign.runner import run_campaign
    from .campaign.spec import CampaignSpec
    from .campaign.store import design_failure_lines, parts_dir
    from .plugins import import_plugins
    from .db import load
    from .fdd.registry import designs_from_arguments
    from .fom.assessment import assess
    from .report.build import build_report

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be at least 1, got {args.workers}")
    check_subset_options(args)
    t0 = time.perf_counter()
    if args.scheduler:
        absolute_paths_for_scheduler(args)
    executor = make_executor(workers=args.workers, scheduler=args.scheduler, dask_local=args.dask_local,
                             serial=args.serial)  # (the options' combinations refused before any work)
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, file=sys.stderr))
    import_plugins(args.plugin)
    db = load(args.db)
    if args.campaign:
        cid, why = args.campaign, "given with --campaign"
    else:
        cid, why = default_campaign(db)
    spec = subset(CampaignSpec.from_db(db, cid), args)
    if args.design or args.compare or args.bus:
        spec = dataclasses.replace(spec, designs=designs_from_arguments(db, args.design or [], bus=args.bus,
                                                                        like=spec.designs, compare=args.compare))
    if not spec.designs:
        raise UsageError(f"campaign {cid!r} links no design; give designs with --design NAME")
    out = Path(args.output)
    made = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create {out}: {exc}") from None
    results = out / "results.h5"
    resume = results.exists() or parts_dir(results).exists()
    say(f"fes benchmark: campaign {cid} ({why}, purpose {spec.purpose}), designs: {', '.join(spec.designs)}"
        + (f"; {results} exists: taken again if it holds this campaign" if resume else ""))
    try:
        summary = run_campaign(db, spec, results, executor=executor, resume=resume,
                               progress=False if args.quiet else None, plugins=args.plugin, db_paths=args.db)
    except (KeyboardInterrupt, ClusterError) as exc:
        return stopped("fes benchmark", exc, parts_dir(results), "run the same command again to complete the campaign")
    except FesError as exc:
        if made and not any(out.iterdir()):  # refused before anything was written: no empty folder left behind
            out.rmdir()
        if not isinstance(exc, UsageError):
            raise
        if resume and "other settings" in str(exc):
            what = mismatch(results, spec, db) or ("the results of another campaign, other designs, or a design "
                                                   "whose code or filter file has changed since")
            raise UsageError(f"{results} holds {what}; choose another -o DIR or remove it") from None
        raise
    if summary.already_complete:
        say(f"fes benchmark: reusing {results}, complete")
    say(summary.line())
    say("fes benchmark: scoring and writing the report ...")
    a = assess(results)
    files = build_report(a, out, workers=1 if args.serial else args.workers)
    if not args.quiet:
        board = a.document["leaderboard"]
        best = board[0] if board else None
        print(f"{results}\n{files.fom_json}\n{files.html}\n{files.pdf}")
        for line in design_failure_lines(a.results.designs, a.results.run_designs):
            print(f"fes benchmark: {line}", file=sys.stderr)
        if best is not None:
            record = ("no missed detection, no false alarm" if best["clean"] else
                      f"{best['missed']} missed detection(s), {best['false_alarm_runs']} false-alarm run(s)"
                      + (f", {best['failed_runs']} failed run(s)" if best.get("failed_runs") else ""))
            print(f"best design: {best['design']} ({record}), {len(board)} design(s) ranked; "
                  f"{time.perf_counter() - t0:.0f} s in all; open {files.html}")
    res = a.results
    return strict_exit("fes benchmark", args, res.runs, res.designs, res.run_designs)
