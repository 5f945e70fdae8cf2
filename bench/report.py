"""What writing a report costs: its pages drawn on one worker process per core against the same report drawn
in one process, printed as JSON.

The report is built from a results file (by default the toy campaign of the tests, 21 pages; pass the
``results.h5`` of ``fes benchmark`` for the main job's 80 pages). The two builds alternate, so that a change
of the machine's load falls on both; their HTML must be the same, byte for byte.

Usage: ``python bench/report.py [RESULTS.h5] [--repeats 3] [--workers N]``
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from fes.campaign.executors import default_workers  # noqa: E402
from fes.fom.assessment import assess  # noqa: E402
from fes.report import build_report  # noqa: E402


def build(a, workers: int) -> tuple[float, str, int]:
    with tempfile.TemporaryDirectory(prefix="fes-bench-report-") as out:
        t0 = time.perf_counter()
        files = build_report(a, out, workers=workers, write_json=False)
        wall = time.perf_counter() - t0
        return wall, files.html.read_text(encoding="utf-8"), files.n_figures


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="?", help="results file (default: the tests' toy campaign)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=None, help="worker processes (default: one per core)")
    args = ap.parse_args(argv)
    if args.results is None:
        from fom_support import toy_results

        args.results = toy_results()
    workers = args.workers or default_workers()
    a = assess(args.results)
    serial, parallel, pages = [], [], 0
    for _ in range(args.repeats):
        w1, html1, pages = build(a, 1)
        w2, html2, _ = build(a, workers)
        if html1 != html2:
            raise SystemExit("bench/report.py: the reports drawn on 1 and on several processes differ")
        serial.append(w1)
        parallel.append(w2)
    s, p = statistics.median(serial), statistics.median(parallel)
    print(json.dumps({
        "measurement": "report", "results": os.fspath(args.results), "pages": pages, "workers": workers,
        "wall_s": p, "peer": "the same report drawn in one process", "peer_wall_s": s, "ratio": s / p,
        "runs_s": {"workers": parallel, "one_process": serial},
        "machine": {"python": platform.python_version(), "cores": os.cpu_count(), "cpu": platform.processor()},
    }, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
