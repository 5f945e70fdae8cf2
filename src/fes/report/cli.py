"""``fes report``: rebuild the HTML and PDF report of a results file."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("report", help="build the HTML and PDF report of a results file",
                       description="Build report.html (self-contained, figures inline), report.pdf and fom.json "
                       "in DIR from a results file alone (no simulation, no database).")
    p.add_argument("results", help="results file (results.h5)")
    p.add_argument("-o", "--output", default="fes-report", metavar="DIR", help="folder to write (default fes-report)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes drawing the pages (default: one per core for a report of many pages; 1: this "
                   "process alone)")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(func=_report)


def _report(args) -> int:
    from ..errors import UsageError
    from .build import build_report

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be at least 1, got {args.workers}")
    files = build_report(args.results, args.output, workers=args.workers)
    if not args.quiet:
        print(f"report -> {files.html}, {files.pdf} ({files.n_figures} PDF pages); figures -> {files.fom_json}")
    return 0
