"""The report's pages drawn on worker processes are the pages drawn in the calling process, bit for bit; a page
a worker could not draw (a figure that does not pickle, a worker that died) is drawn in the calling process;
the one-page PDFs join into one document; and the report built on two processes is the report built on one."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from pypdf import PdfReader

from fes.cli import main
from fes.report import build_report
from fes.report.render import Renderer, draw, join_pdf

from fom_support import toy_report, toy_results


def _figure(k: int) -> Figure:
    fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")
    ax = fig.add_subplot()
    t = np.linspace(0, 10, 400)
    ax.plot(t, np.sin((k + 1) * t), label=f"figure {k}")
    ax.set_xlabel("time [s]")
    ax.legend()
    return fig


class _KillsItsWorker(Line2D):
    """A line whose unpickling ends the process: the worker that receives it dies."""

    def __setstate__(self, state):
        os._exit(3)


def _pages(pdf: bytes) -> int:
    return len(PdfReader(io.BytesIO(pdf)).pages)


def test_workers_draw_what_this_process_draws():
    figs = [_figure(k) for k in range(4)]
    with Renderer(workers=2) as r:
        assert r.workers == 2
        handles = [r.submit(f, png=k % 2 == 0) for k, f in enumerate(figs)]
        drawn = [r.result(h) for h in handles]
        assert r.drawn_here == 0
    here = [draw(_figure(k), png=k % 2 == 0) for k in range(4)]
    assert [d.png for d in drawn] == [d.png for d in here]
    assert drawn[0].png and not drawn[1].png  # PNG only where asked for
    assert all(_pages(d.pdf) == 1 for d in drawn)


def test_a_page_the_workers_cannot_draw_is_drawn_here():
    unpicklable = _figure(0)
    unpicklable.on_draw = lambda: None  # a lambda does not pickle
    killer = _figure(1)
    killer.axes[0].add_line(_KillsItsWorker([0, 1], [0, 1]))
    figs = [unpicklable, killer, _figure(2), _figure(3)]
    with Renderer(workers=2) as r:
        drawn = [r.result(r.submit(f)) for f in figs]
        assert r.drawn_here >= 2  # the lambda's figure and the killer's, at least (a dead worker breaks the pool)
    assert [bool(d.png) and _pages(d.pdf) == 1 for d in drawn] == [True] * 4
    assert drawn[2].png == draw(_figure(2)).png


def test_small_reports_start_no_process():
    assert Renderer(pages=5).workers == 1
    assert Renderer(workers=1, pages=1000).workers == 1


def test_join_pdf_keeps_order_and_shares_fonts():
    singles = [draw(_figure(k), png=False).pdf for k in range(5)]
    joined = join_pdf(singles, {"Title": "FES test", "Creator": "pytest"})
    reader = PdfReader(io.BytesIO(joined))
    assert len(reader.pages) == 5
    assert reader.metadata.title == "FES test"
    assert [p.extract_text().count("figure") for p in reader.pages] == [1] * 5
    assert "figure 3" in reader.pages[3].extract_text()
    assert len(joined) < sum(map(len, singles))  # the glyphs the pages share are kept once


def test_report_on_two_processes_is_the_report_on_one(tmp_path):
    serial = toy_report()  # 21 pages: drawn in the calling process by default
    parallel = build_report(toy_results("fom_toy_mc"), tmp_path, workers=2)
    assert parallel.html.read_text(encoding="utf-8") == serial.html.read_text(encoding="utf-8")
    assert _pages(parallel.pdf.read_bytes()) == _pages(serial.pdf.read_bytes()) == serial.n_figures


@pytest.mark.parametrize("n", ["0", "-2"])
def test_report_cli_refuses_a_bad_worker_count(tmp_path, capsys, n):
    assert main(["report", str(toy_results("fom_toy_mc")), "-o", str(tmp_path), "--workers", n]) == 2
    assert "--workers must be at least 1" in capsys.readouterr().err
