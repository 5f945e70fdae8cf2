"""Build the report of a results file: one self-contained HTML file (figures inline as base64 PNG) and a PDF
with the same tables and figures (drawn on the spare cores, :mod:`.render`).

>>> from fes.report import build_report
>>> paths = build_report("results.h5", "fes-report")      # report.html, report.pdf (and fom.json)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from matplotlib.figure import Figure

from .. import __version__
from ..errors import FesError
from ..fom.assessment import Assessment, assess
from ..fom.matrix import COLUMNS, MET, NA, NOT_MET
from . import figures as figs
from . import tables
from .render import Renderer, join_pdf

TEMPLATES = Path(__file__).with_name("templates")
#: characters a line of the PDF's text pages (10 pt) and of a table page's note (8 pt) holds on landscape A4
TEXT_WIDTH = 130
NOTE_WIDTH = 175


@dataclass
class ReportFiles:
    html: Path
    pdf: Path
    fom_json: Path | None
    n_figures: int


@dataclass
class _Fig:
    section: str
    caption: str
    figure: Figure
    png: str = ""


def _sections(a: Assessment, progress=None, built=None) -> list[dict]:
    """Figures of the report, grouped in sections; ``built(figure)`` is called with each as it is built."""
    doc = a.document
    scen = [s["id"] for s in doc["scenarios"]]
    faulty = {s["id"]: s["faulty_runs"] > 0 for s in doc["scenarios"]}
    sections = [
        {"anchor": "distributions-section", "title": "Detection-time distributions",
         "text": "Every scored faulty run as a dot, with the box of its quartiles, per design that addresses "
                 "the scenario's faults.", "figures": []},
        {"anchor": "residuals-section", "title": "Residuals and thresholds",
         "text": "Residuals of every repetition (grey) against the nominal run (black), with the threshold the "
                 "design's rule applied (dashed): an adaptive threshold over time, the nominal run's and the "
                 "repetitions' middle 80 % as a band, a CUSUM's bound on the panel of its statistic, a fixed "
                 "threshold as set; an axis holds 99.5 % of the samples and says where it clips; where a results "
                 "file does not record the applied threshold, the design's threshold setting, which for an "
                 "adaptive rule is only its base (the legend says which). Shaded: the masking time and the span "
                 "of the fault onsets; a vertical line: the nominal run's onset.",
         "figures": []},
        {"anchor": "sweep-section", "title": "Detection time against the fault's parameters",
         "text": "Where the campaign varied a fault's parameters (a size on a grid, an uncertain size, a phase, a "
                 "direction): detection time per run of each design that addresses the fault; crosses along "
                 "the top are missed detections.", "figures": []},
        {"anchor": "robustness-section", "title": "Robustness",
         "text": "Detection time (faulty scenarios) or false alarms (fault-free scenarios) against the uncertain "
                 "parameters, mass, CG, speed and turbulence first.", "figures": []},
    ]
    by = {s["anchor"]: s for s in sections}

    def add(anchor, caption, fig):
        if fig is not None:
            by[anchor]["figures"].append(_Fig(anchor, caption, fig))
            if built is not None:
                built(fig)

    for sid in scen:
        if faulty[sid]:
            add("distributions-section", f"{sid}: detection time per design", figs.detection_times(a, sid))
            add("sweep-section", f"{sid}: detection time against the fault's parameters",
                figs.sweep(a, sid))
        add("robustness-section", f"{sid}: robustness", figs.robustness(a, sid))
        for did in a.runs:
            add("residuals-section", f"{sid}: residuals of {did}", figs.residuals(a, sid, did))
        if progress is not None:
            progress(sid)
    return sections


def build_report(source: str | os.PathLike | Assessment, out_dir: str | os.PathLike, *, write_json: bool = True,
                 progress=None, workers: int | None = None) -> ReportFiles:
    """Write ``report.html``, ``report.pdf`` (and ``fom.json`` with ``write_json``) to ``out_dir``.

    ``source`` is a results file or an :class:`~fes.fom.Assessment` already made from one. The pages are
    drawn on ``workers`` processes (default: one per core; 1 draws them in this process); the files are the
    same either way.
    """
    a = source if isinstance(source, Assessment) else assess(source)
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FesError(f"cannot create the report folder {out}: {exc}") from None
    doc = a.document
    fom_path = None
    if write_json:
        fom_path = out / "fom.json"
        _write_text(fom_path, json.dumps(doc, indent=1, sort_keys=False))

    # Every page is drawn to PDF, and the figures of the HTML to PNG first; each figure goes to the renderer
    # as soon as it is built, so that drawing overlaps building.
    handles = {}
    # about the pages to come (a residual figure per scenario and design, up to three more per scenario, the
    # tables), which sets how many processes are worth starting
    expected = len(doc["scenarios"]) * (len(doc["designs"]) + 3) + 8
    with Renderer(workers, pages=expected) as renderer:
        def submit(fig: Figure, png: bool) -> None:
            handles[id(fig)] = renderer.submit(fig, png)

        sections = _sections(a, progress, lambda fig: submit(fig, True))
        matrix_fig = figs.matrix(a)
        submit(matrix_fig, True)
        pages = _pdf_pages(a, sections, matrix_fig)
        for p in pages:
            if id(p) not in handles:
                submit(p, False)
        drawings = {key: renderer.result(h) for key, h in handles.items()}
    for sec in sections:
        for f in sec["figures"]:
            f.png = drawings[id(f.figure)].png

    html = _html(a, sections, drawings[id(matrix_fig)].png)
    html_path = out / "report.html"
    _write_text(html_path, html)

    pdf_path = out / "report.pdf"
    pdf = join_pdf([drawings[id(p)].pdf for p in pages],
                   {"Title": f"FES benchmark report: {doc['campaign']}", "Creator": f"FES {__version__}"})
    _write_bytes(pdf_path, pdf)
    return ReportFiles(html_path, pdf_path, fom_path, len(pages))


def _write_text(path: Path, text: str) -> None:
    _write_bytes(path, text.encode("utf-8"))


def _write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise FesError(f"cannot write {path}: {exc}") from None


# -- HTML -------------------------------------------------------------------------------------------------


def _html(a: Assessment, sections: list[dict], matrix_png: str) -> str:
    from jinja2 import Environment, FileSystemLoader, select_autoescape

    env = Environment(loader=FileSystemLoader(str(TEMPLATES)), autoescape=select_autoescape(["html", "j2"]),
                      trim_blocks=True, lstrip_blocks=True)
    doc = a.document
    lh, lrows = tables.leaderboard(a)
    clean = [e["clean"] for e in doc["leaderboard"]]
    css = {MET: "met", NOT_MET: "not-met", NA: "na"}
    matrix = [{"design": did, "rows": [(sid, [{**c[k], "css": css[c[k]["status"]]} for k in COLUMNS])
                                       for sid, c in rows]}
              for did, rows in tables.matrix_by_design(a)]
    sh, srows = tables.scenarios(a)
    dh, drows = tables.detection(a)
    fh, frows = tables.false_alarms(a)
    ph, prows, any_paper = tables.pseudo_linear(a)
    vh, vrows = tables.provenance(a)
    lin_h, lin_rows = tables.linear_figures(a)
    confusions = []
    for d in doc["designs"]:
        h, r = tables.confusion(d)
        confusions.append({"design": d["id"], "header": h, "rows": r})
    run_status = ", ".join(f"{v} {k}" for k, v in doc["run_status"].items())
    fig_sections = [{"anchor": s["anchor"], "title": s["title"], "text": s["text"],
                     "figures": [{"png": f.png, "caption": f.caption, "alt": f.caption} for f in s["figures"]]}
                    for s in sections]
    definitions = _definitions(a)
    return env.get_template("report.html.j2").render(
        fes_version=__version__, campaign=doc["campaign"], n_runs=doc["n_runs"], run_status=run_status,
        designs=doc["designs"], created=doc["provenance"].get("created"),
        purpose_class=doc["purpose"] if doc["purpose"] in ("assessment", "tuning") else "other",
        purpose_statement=tables.purpose_statement(a), verdict=tables.verdict(a),
        leaderboard={"header": lh, "rows": list(zip(lrows, clean))}, leaderboard_rule=tables.LEADERBOARD_RULE,
        matrix_note=tables.MATRIX_NOTE,
        matrix=matrix, matrix_columns=COLUMNS, matrix_figure=matrix_png,
        scenarios_header=sh, scenarios_rows=srows, notes=doc["notes"],
        detection_header=dh, detection_rows=drows, fa_header=fh, fa_rows=frows,
        pl_header=ph, pl_rows=prows, pseudo_linear_note=tables.pseudo_linear_note(any_paper),
        detection_note=tables.DETECTION_NOTE, false_alarms_note=tables.FALSE_ALARMS_NOTE,
        isolation_note=tables.ISOLATION_NOTE,
        confusions=confusions, figure_sections=fig_sections, design_rows=tables.design_descriptions(a),
        linear_header=lin_h, linear_rows=lin_rows, linear_note=tables.LINEAR_NOTE,
        prov_header=vh, prov_rows=vrows, definitions=definitions, results_name=Path(doc["results"]).name,
    )


def _definitions(a: Assessment) -> list[tuple[str, str]]:
    """The figures' definitions and the designs' sample times (the detection times' resolution)."""
    doc = a.document
    times = sorted({f"{d['id']}: {tables.fmt(d['sample_time_s'])} s" for d in doc["designs"]})
    return list(doc["definitions"].items()) + [("design sample times (detection-time resolution)",
                                                 ", ".join(times) or "-")]


# -- PDF --------------------------------------------------------------------------------------------------


def _table_pages(title: str, header: list[str], rows: list[list[str]], note: str = "",
                 lines_per_page: int = 28) -> list[Figure]:
    """A table as landscape A4 pages, its cells wrapped and each row as tall as its most wrapped cell; a long
    table continues on further pages, some ``lines_per_page`` lines of text each."""
    body = [[_wrap(str(v), 38) for v in r] for r in rows]
    heights = [max(v.count("\n") + 1 for v in r) if r else 1 for r in body]
    chunks, chunk, used = [], [], 0
    for r, h in zip(body, heights):
        if chunk and used + h > lines_per_page:
            chunks.append(chunk)
            chunk, used = [], 0
        chunk.append((r, h))
        used += h
    chunks = chunks + [chunk] if chunk or not chunks else chunks
    note = _wrap(note, NOTE_WIDTH)
    # the table below the note, lower by its lines past two (8 pt: some 0.017 of the page's height each)
    top = 0.87 - 0.017 * max(0, note.count("\n") + 1 - 2) if note else 0.87
    pages = []
    for k, chunk in enumerate(chunks):
        fig = Figure(figsize=(11.69, 8.27), dpi=100)
        fig.text(0.04, 0.95, title + _part(k, len(chunks)), fontsize=14, weight="bold", va="top")
        if note:
            fig.text(0.04, 0.91, note, fontsize=8, va="top")
        ax = fig.add_axes((0.03, 0.05, 0.94, top - 0.05))
        ax.axis("off")
        if chunk:
            labels = [_wrap(h, 16) for h in header]
            header_lines = max(v.count("\n") + 1 for v in labels)
            # each column as wide as its longest line (a long settings column, narrow ids)
            chars = [max(len(line) for v in col for line in v.split("\n")) + 2
                     for col in zip(labels, *(r for r, _ in chunk))]
            t = ax.table(cellText=[r for r, _ in chunk], colLabels=labels, loc="upper center", cellLoc="left",
                         colWidths=[c / sum(chars) for c in chars])
            t.auto_set_font_size(False)
            t.set_fontsize(7)
            t.scale(1, 1.5)
            for (r, _), cell in t.get_celld().items():  # (the table lays its rows out by their cells' heights)
                if r == 0:  # as tall as its most wrapped label
                    cell.set_facecolor("#f4f6f8")
                    cell.set_height(cell.get_height() * (0.4 + 0.6 * max(2, header_lines)))
                else:
                    cell.set_height(cell.get_height() * (0.4 + 0.6 * chunk[r - 1][1]))
        else:
            ax.text(0.0, 0.9, "none", fontsize=9)
        pages.append(fig)
    return pages


def _part(k: int, n: int) -> str:
    """The title's page mark of page ``k`` of ``n``: none for one page, ``(1/3)``, then ``(continued 2/3)``."""
    return "" if n == 1 else f" ({k + 1}/{n})" if k == 0 else f" (continued {k + 1}/{n})"


def _wrap(text: str, width: int) -> str:
    """``text`` in lines of ``width`` characters, a word longer than that on a line of its own, not broken (an
    alarm class such as ``fault.act_ail_li`` split mid-name reads as two)."""
    import textwrap

    if len(text) <= width:
        return text
    return "\n".join(textwrap.wrap(text, max(width, max(map(len, text.split()), default=0)), break_long_words=False))


def _text_pages(title: str, paragraphs: list[str], lines_per_page: int = 36) -> list[Figure]:
    """A section's explanatory text as landscape A4 pages: its title, then the paragraphs wrapped to some
    :data:`TEXT_WIDTH` characters of 10 pt a line, continued on further pages past ``lines_per_page`` lines."""
    lines: list[str] = []
    for para in paragraphs:
        lines += ([""] if lines else []) + _wrap(para, TEXT_WIDTH).split("\n")
    chunks = [lines[i:i + lines_per_page] for i in range(0, len(lines), lines_per_page)] or [[]]
    pages = []
    for k, chunk in enumerate(chunks):
        fig = Figure(figsize=(11.69, 8.27), dpi=100)
        fig.text(0.06, 0.92, title + _part(k, len(chunks)),
                 fontsize=18, weight="bold", va="top")
        fig.text(0.06, 0.85, "\n".join(chunk), fontsize=10, va="top", linespacing=1.5)
        pages.append(fig)
    return pages


def _pdf_pages(a: Assessment, sections: list[dict], matrix_fig: Figure) -> list[Figure]:
    """The PDF's pages in order: title, leaderboard, matrix, tables, the figures' sections, definitions."""
    doc = a.document
    pages: list[Figure] = []
    title = Figure(figsize=(11.69, 8.27), dpi=100)
    title.text(0.06, 0.85, "FES benchmark report", fontsize=24, weight="bold")
    title.text(0.06, 0.78, f"campaign {doc['campaign']}: {doc['n_runs']} runs, {len(doc['designs'])} design(s), "
                            f"{len(doc['scenarios'])} scenario(s)", fontsize=13)
    title.text(0.06, 0.72, _wrap(tables.purpose_statement(a), 110) + "\n" + _wrap(tables.verdict(a), 110),
               fontsize=11, va="top")
    lines = [f"{k}: {v}" for k, v in tables.provenance(a)[1]]
    title.text(0.06, 0.60, "\n".join(_wrap(s, 140) for s in lines), fontsize=8, va="top", family="monospace")
    pages.append(title)
    h, r = tables.leaderboard(a)
    pages += _table_pages("Leaderboard", h, r, tables.LEADERBOARD_RULE)
    pages.append(matrix_fig)
    for did, rows in tables.matrix_by_design(a):
        h, r = tables.matrix(rows)
        pages += _table_pages(f"Performance and robustness matrix: {did}", h, r, tables.MATRIX_NOTE)
    pages += _table_pages("Scenarios and requirements", *tables.scenarios(a))
    if doc["notes"]:
        pages += _text_pages("Scenarios and requirements: notes", doc["notes"])
    pages += _table_pages("Detection time", *tables.detection(a), tables.DETECTION_NOTE)
    pages += _table_pages("False alarms", *tables.false_alarms(a), tables.FALSE_ALARMS_NOTE)
    h, r, any_paper = tables.pseudo_linear(a)
    if r:  # (a campaign of nonlinear flights has none)
        pages += _table_pages("Pseudo-linear table (seed paper's layout)", h, r, tables.pseudo_linear_note(any_paper))
    for d in doc["designs"]:
        h, r = tables.confusion(d)
        pages += _table_pages(f"Isolation: confusion matrix of {d['id']}", h, r, tables.ISOLATION_NOTE)
    for sec in sections:  # the HTML's text of each section before its figures
        pages += _text_pages(sec["title"], [sec["text"]] + ([] if sec["figures"] else
                                                           ["Not available for this campaign."]))
        pages += [f.figure for f in sec["figures"]]
    pages += _table_pages("Designs", *tables.designs(a))
    lin_h, lin_rows = tables.linear_figures(a)
    if lin_rows:
        pages += _table_pages("Linear figures", lin_h, lin_rows, tables.LINEAR_NOTE)
    name = Path(doc["results"]).name
    pages += _table_pages("Definitions", ["figure", "definition"], _definitions(a),
                          f"Rebuild this report from the results file alone: fes report {name} -o DIR; figures as "
                          f"JSON: fes fom {name} --json.")
    return pages
