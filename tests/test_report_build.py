"""The report builds from a small campaign: a self-contained HTML file (every image inline and a valid PNG, the
leaderboard with one row per design), a PDF, and the figures show what they should (thresholds, onsets)."""

from __future__ import annotations

import base64
import json

import numpy as np
import pytest
from lxml import html as lhtml

from fes.cli import main
from fes.fom.assessment import assess
from fes.report import figures as figs

from fom_support import (actuator, design, fault, pulse, requirement, scenario, toy_report, toy_results,
                         write_results)


@pytest.fixture(scope="module")
def report():
    files = toy_report()
    return files, lhtml.fromstring(files.html.read_text(encoding="utf-8"))


def test_files_written(report):
    files, _ = report
    assert files.html.is_file() and files.pdf.is_file() and files.fom_json.is_file()
    assert json.loads(files.fom_json.read_text())["format"] == "fes-fom"
    pdf = files.pdf.read_bytes()
    assert pdf.startswith(b"%PDF") and pdf.rstrip().endswith(b"%%EOF")
    assert f"/Count {files.n_figures}".encode() in pdf


def test_html_is_self_contained_with_valid_images(report):
    _, doc = report
    imgs = doc.xpath("//img")
    assert len(imgs) >= 8
    for img in imgs:
        src = img.get("src")
        assert src.startswith("data:image/png;base64,")
        png = base64.b64decode(src.split(",", 1)[1])
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 1000
    assert not doc.xpath("//script[@src] | //link[@href] | //iframe")


def test_leaderboard_table_has_one_row_per_design(report):
    files, doc = report
    rows = doc.xpath("//table[@id='leaderboard']/tbody/tr")
    board = json.loads(files.fom_json.read_text())["leaderboard"]
    assert [r.get("data-design") for r in rows] == [e["design"] for e in board] == ["det", "det_slow", "det_low"]
    assert rows[0].xpath("td")[2].text_content() == "yes" and rows[1].xpath("td")[2].text_content() == "no"


def test_sections_present(report):
    _, doc = report
    for anchor in ("matrix-section", "scenarios-section", "detection-section", "false-alarms-section",
                   "isolation-section", "distributions-section", "residuals-section",
                   "robustness-section", "provenance-section", "definitions-section"):
        assert doc.xpath(f"//*[@id='{anchor}']"), anchor
    assert not doc.xpath("//*[@id='pseudo-linear-section']")  # no flight on linear plants: no such table
    assert len(doc.xpath("//table[contains(@class, 'matrix')]")) == 3
    assert "assessment set" in doc.xpath("//*[@id='purpose']")[0].text_content()
    assert doc.xpath("//*[@id='verdict']")[0].text_content().startswith("Leader: det (no missed detection")
    prov = doc.xpath("//table[@id='provenance']")[0].text_content()
    assert "database hash" in prov and "campaign seed" in prov
    # the sample time as the resolution of the detection times is stated
    assert "detection-time resolution" in doc.xpath("//*[@id='definitions-section']/following-sibling::ul")[0].text_content()


def test_sweep_figure_from_a_grid_campaign():
    files = toy_report("fom_toy_sweep")
    doc = lhtml.fromstring(files.html.read_text(encoding="utf-8"))
    sweep = doc.xpath("//*[@id='sweep-section']/following-sibling::figure[1]//figcaption")
    assert sweep and "against the fault's parameters" in sweep[0].text_content()
    assert "parametric sweep" in doc.xpath("//*[@id='purpose']")[0].text_content()


def test_report_cli(tmp_path, capsys):
    assert main(["report", str(toy_results("fom_toy_sweep")), "-o", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "report.html").is_file() and "report ->" in capsys.readouterr().out
    assert main(["report", str(tmp_path / "missing.h5"), "-o", str(tmp_path / "x")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_residual_figure_draws_thresholds_and_onsets(tmp_path):
    t = np.arange(0, 20.01, 0.1)
    r = np.zeros((3, len(t), 1))
    r[:, t >= 10, 0] = 1.0
    sc = scenario("jam", 3, duration=20.0, members=[fault("f", onset=10.0)],
                  requirements=[requirement(masking_time=1.0, detection_window=5.0)],
                  traces={"mon.residuals": r}, time=t)
    path = write_results(tmp_path / "r.h5", [sc], [design("mon", settings={"threshold": [0.5]}, evaluation="threshold"),
                                                   design("cus", settings={"threshold": [0.5]}, evaluation="cusum")],
                         pulse(0, 10.5) + pulse(1, 10.5) + pulse(2, 10.5))
    a = assess(path)
    fig = figs.residuals(a, "jam", "mon")
    ax = fig.axes[0]
    levels = sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--")
    assert levels == [-0.5, 0.5]
    onset = [line for line in ax.get_lines() if line.get_label() == "onset (nominal)"]
    assert onset and onset[0].get_xdata()[0] == 10.0
    assert figs.residuals(a, "jam", "cus") is None     # no residual trace logged for it


def test_residuals_and_thresholds_are_drawn_in_the_units_the_design_gives(tmp_path):
    """A design computes in SI (rad) and names the unit to show each residual in (Design.residual_units)."""
    t = np.arange(0, 5.01, 0.1)
    r = np.zeros((1, len(t), 2))
    r[0, :, 0] = 0.01  # rad
    r[0, :, 1] = 3.0  # a pure number
    sc = scenario("s", 1, duration=5.0, traces={"mon.residuals": r}, time=t, nominal_first=True)
    shown = design("mon", settings={"threshold": [0.02, 5.0]}, evaluation="threshold")
    shown.update(residual_names=["angle", "count"], residual_units=["deg", "1"])
    fig = figs.residuals(assess(write_results(tmp_path / "u.h5", [sc], [shown])), "s", "mon")
    top, bottom = fig.axes[0], fig.axes[1]
    assert top.get_ylabel() == "angle [deg]" and bottom.get_ylabel() == "count"
    nominal = [line for line in top.get_lines() if line.get_label() == "nominal run"][0]
    assert nominal.get_ydata()[0] == pytest.approx(np.degrees(0.01))
    levels = sorted(line.get_ydata()[0] for line in top.get_lines() if line.get_linestyle() == "--")
    assert levels == pytest.approx([-np.degrees(0.02), np.degrees(0.02)])
    levels = sorted(line.get_ydata()[0] for line in bottom.get_lines() if line.get_linestyle() == "--")
    assert levels == [-5.0, 5.0]


def test_every_residual_is_drawn_and_of_too_many_those_that_move_most(tmp_path):
    """Six residuals, drawn all six; asked for two, the two that reach furthest against their thresholds, in
    their order, and the title says so."""
    t = np.arange(0, 5.01, 0.1)
    r = np.zeros((3, len(t), 6))
    r[:, :, 4] = 0.9  # 9 thresholds
    r[:, :, 1] = 0.5  # 5 thresholds
    r[:, :, 2] = 1.0  # 2 thresholds
    sc = scenario("s", 3, duration=5.0, traces={"mon.residuals": r}, time=t, nominal_first=True)
    six = design("mon", settings={"threshold": [0.1, 0.1, 0.5, 0.1, 0.1, 0.1]}, evaluation="threshold")
    six.update(residual_names=[f"c{i}" for i in range(6)])
    a = assess(write_results(tmp_path / "six.h5", [sc], [six]))
    assert [ax.get_ylabel() for ax in figs.residuals(a, "s", "mon").axes] == [f"c{i}" for i in range(6)]
    fig = figs.residuals(a, "s", "mon", max_channels=2)
    assert [ax.get_ylabel() for ax in fig.axes] == ["c1", "c4"]
    assert "the 2 of its 6 residuals that move most" in fig._suptitle.get_text()


def test_cusum_threshold_is_not_drawn_on_the_residual_without_its_logged_bound(tmp_path):
    """A file that does not record which residual a CUSUM's threshold bounds (written before FES logged it)."""
    t = np.arange(0, 5.01, 0.1)
    sc = scenario("s", 1, duration=5.0, traces={"cus.residuals": np.zeros((1, len(t), 1))}, time=t)
    a = assess(write_results(tmp_path / "c.h5", [sc], [design("cus", settings={"threshold": [0.5]},
                                                              evaluation="cusum")]))
    fig = figs.residuals(a, "s", "cus")
    assert not [line for line in fig.axes[0].get_lines() if line.get_linestyle() == "--"]
    assert "CUSUM" in fig.axes[0].get_title()


def test_a_cusum_s_threshold_is_drawn_on_its_statistic_s_panel(tmp_path):
    """kalman_cusum's residuals: the estimate (no threshold applies to it) and the CUSUM statistic, bounded by
    the threshold (92.49), which the design logs on the statistic's column."""
    t = np.arange(0, 5.01, 0.1)
    r = np.zeros((2, len(t), 2))
    r[:, :, 1] = np.linspace(0, 120, len(t))
    applied = np.zeros((2, len(t), 2))
    applied[:, :, 0], applied[:, :, 1] = np.nan, 92.49
    sc = scenario("s", 2, duration=5.0, traces={"cus.residuals": r, "cus.thresholds": applied}, time=t,
                  nominal_first=True)
    cus = design("cus", settings={"threshold": 92.49}, evaluation="cusum")
    cus.update(residual_names=["f_ail_li", "cusum"], residual_units=["deg", "1"])
    fig = figs.residuals(assess(write_results(tmp_path / "k.h5", [sc], [cus])), "s", "cus")
    estimate, statistic = fig.axes

    def thresholds(ax):
        return [line for line in ax.get_lines() if line.get_linestyle() == "--"]

    assert not thresholds(estimate)
    [line] = thresholds(statistic)  # the statistic is not negative: the bound above it only
    assert line.get_label() == "threshold (CUSUM)" and list(line.get_ydata()) == pytest.approx([92.49, 92.49])
    assert "CUSUM" not in estimate.get_title()


def _fixture_campaign(tmp_path):
    """A small real campaign of the FDD fixture's world: an adaptive state-space monitor (threshold 0.0005 +
    0.01 x low-pass of |cmd.y|, 0.3 s) on the tracking filter, at the base step, its traces every step."""
    from fdd_support import DATA, fixture_db
    from fes.campaign.executors import SerialExecutor
    from fes.campaign.runner import run_campaign
    from fes.campaign.spec import CampaignSpec

    records = tmp_path / "adaptive.xml"
    records.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="filters">
    <record id="f_adaptive" type="fdd.statespace">
      <parameter name="file" value="{DATA / 'filters' / 'tracking.npz'}"/>
      <parameter name="sample_time" value="0.01" unit="s"/>
      <parameter name="initial" value="zero"/>
      <parameter name="evaluation" value="adaptive"/>
      <parameter name="activity" value="cmd.y"/>
      <parameter name="threshold" value="0.0005"/>
      <parameter name="gain" value="0.01"/>
      <parameter name="time_constant" value="0.3" unit="s"/>
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>
</fesdb>
""")
    spec = CampaignSpec(id="adaptive", scenarios=("sc_fixture",), designs=("f_adaptive",), samples=3, seed=3,
                        chunk_size=4, log=("cmd.y",), decimation=1, purpose="assessment")
    out = tmp_path / "adaptive.h5"
    run_campaign(fixture_db(records), spec, out, executor=SerialExecutor(), progress=False)
    return out


def test_an_adaptive_design_s_figure_draws_the_threshold_its_rule_applied(tmp_path):
    """The figure's threshold is the one the design applied, logged with its residuals: it moves with the
    activity, and at each alarm of the nominal run it is the rule's threshold then (0.0005 + 0.01 x the low-pass
    of |cmd.y| from the logged command), which the residual exceeds."""
    a = assess(_fixture_campaign(tmp_path))
    fig = figs.residuals(a, "sc_fixture", "f_adaptive")
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert "threshold (base; the applied one is not recorded)" not in lines
    applied = lines["threshold (adaptive), nominal run"]
    assert any(c.get_label() == "threshold (adaptive), repetitions' 10-90 %" for c in ax.collections)
    t, thr = applied.get_xdata(), applied.get_ydata()
    assert thr.max() > 1.5 * thr.min() > 0  # it moves with |cmd.y|

    res = a.results
    run = int(np.flatnonzero(res.runs["nominal"])[0])
    cmd = np.abs(res.traces("sc_fixture", "cmd.y", [res.runs["row"][run]])[0].astype(float))
    level = np.empty_like(cmd)  # the rule's low-pass, exact for a held input, from |cmd_0|
    level[0] = cmd[0]
    for k in range(1, len(cmd)):
        level[k] = level[k - 1] - np.expm1(-0.01 / 0.3) * (cmd[k] - level[k - 1])
    rule = 0.0005 + 0.01 * level
    ev = res.events
    raised = ev["time"][(ev["run"] == run) & (ev["edge"] == 1)]
    assert raised.size
    k = np.searchsorted(t, raised - 1e-9)
    np.testing.assert_array_equal(t[k], raised)
    np.testing.assert_allclose(thr[k], rule[k], rtol=1e-5)
    nominal = lines["nominal run"].get_ydata()
    assert (np.abs(nominal[k]) > thr[k]).all() and (np.abs(nominal[k - 1]) <= thr[k - 1] * (1 + 1e-6)).all()


def test_an_adaptive_design_without_its_logged_threshold_gets_its_base_said_so(tmp_path):
    t = np.arange(0, 5.01, 0.1)
    sc = scenario("s", 1, duration=5.0, traces={"mon.residuals": np.zeros((1, len(t), 1))}, time=t)
    a = assess(write_results(tmp_path / "b.h5", [sc], [design("mon", settings={"threshold": [0.5]},
                                                              evaluation="adaptive")]))
    [line, _] = [line for line in figs.residuals(a, "s", "mon").axes[0].get_lines() if line.get_linestyle() == "--"]
    assert line.get_label() == "threshold (base; the applied one is not recorded)"



def test_the_pdf_holds_the_html_s_tables():
    """Besides the figures: the leaderboard with its rule, each design's matrix with values and notes, the
    designs, and the definitions with the sample times."""
    from fes.report import build, tables

    a = assess(toy_results("fom_toy_mc"))  # (the key toy_report's cache uses)
    sections = build._sections(a)
    pages = build._pdf_pages(a, sections, figs.matrix(a))

    def words(fig):
        out = [t.get_text() for t in fig.texts]
        for ax in fig.axes:
            out += [t.get_text() for t in ax.texts]
            for tab in ax.tables:
                out += [c.get_text().get_text() for c in tab.get_celld().values()]
        return " ".join(out).replace("\n", " ")

    text = [words(p) for p in pages]
    assert any(tables.LEADERBOARD_RULE.split(",")[0] in t for t in text)
    for did, rows in tables.matrix_by_design(a):
        page = next(t for t in text if f"Performance and robustness matrix: {did}" in t)
        sid, cells = rows[0]
        assert sid in page and cells["false alarms"]["value"] in page
    designs = next(t for t in text if t.startswith("Designs"))
    assert all(d["id"] in designs for d in a.document["designs"])
    assert any(t.startswith("Definitions") and "detection-time resolution" in t for t in text)


def test_the_pdf_holds_each_section_s_text(report):
    """The HTML's explanatory text, the tables' notes and each figure section's text, is in the PDF as well: in
    the text the file holds (pypdf's extraction, compared without the line breaks of either)."""
    from pypdf import PdfReader

    files, doc = report
    pdf = "".join("".join(page.extract_text().split()) for page in PdfReader(files.pdf).pages)
    paragraphs = [p.text_content() for p in doc.xpath("//p[@class='small']")]
    assert len(paragraphs) >= 9  # rule, matrix, detection, false alarms, isolation, four sections, rebuild
    assert any("adaptive threshold over time" in p for p in paragraphs)
    missing = [p for p in paragraphs if "".join(p.split()) not in pdf]
    assert not missing


def test_a_long_text_page_is_wrapped_and_continued():
    from fes.report.build import TEXT_WIDTH, _text_pages

    pages = _text_pages("Residuals and thresholds", ["word " * 2000])
    lines = [line for p in pages for line in p.texts[1].get_text().split("\n")]
    assert len(pages) > 1 and "(continued 2/" in pages[1].texts[0].get_text()
    assert max(map(len, lines)) <= TEXT_WIDTH and " ".join(lines).split() == ["word"] * 2000


def test_missed_runs_are_within_the_sweep_panel(tmp_path):
    """The small faults missed, the large ones detected: the crosses of the missed runs are inside the x range."""
    size = np.array([0.01, 0.02, 0.03, 0.04])
    sc = scenario("sweep", 4, members=[fault("f", onset=10.0, position=0.0)], parameters={"f.position": size},
                  requirements=[requirement(detection_window=5.0)])
    a = assess(write_results(tmp_path / "s.h5", [sc], [design("mon")], pulse(2, 10.5) + pulse(3, 10.4)))
    fig = figs.sweep(a, "sweep")
    ax = fig.axes[0]
    lo, hi = ax.get_xlim()
    detected, missed = (np.ma.compressed(c.get_offsets()[:, 0]) for c in ax.collections)
    assert list(detected) == [0.03, 0.04] and list(missed) == [0.01, 0.02]
    assert lo < 0.01 and 0.04 < hi


def test_a_pdf_table_row_is_as_tall_as_its_wrapped_text():
    from fes.report.build import _table_pages

    long = ", ".join(f"setting_{k}: {k}.5" for k in range(20))  # some eight lines once wrapped
    pages = _table_pages("Designs", ["id", "settings"], [["a", long], ["b", "short"]] * 6)
    cells = pages[0].axes[0].tables[0].get_celld()
    assert cells[1, 1].get_height() > 3 * cells[2, 1].get_height()  # a wrapped row, a one-line row
    assert len(pages) == 3  # 6 x (8 + 1) lines at some 28 a page
    assert cells[1, 1].get_width() > 3 * cells[1, 0].get_width()  # the long column the wider


def test_the_paper_s_pseudo_linear_table_holds_the_flights_on_linear_plants_only(tmp_path):
    """The seed paper's table is of 509 linear plants: a solid jam flown on the plant grid is in it, with the
    paper's numbers beside it; the same jam on the nonlinear aircraft is not (the detection-time table has it)."""
    from fes.report import tables

    grid = {"id": "lti_plants", "type": "aircraft.lti_grid", "parameters": {}, "links": []}
    linear = scenario("pl", 2, members=[grid, actuator(), fault("f_solid", position=0.05)],
                      requirements=[requirement(detection_window=5.0)])
    nonlinear = scenario("nl", 2, members=[actuator(), fault("f_solid", position=0.05)],
                         requirements=[requirement(detection_window=5.0)])
    a = assess(write_results(tmp_path / "pl.h5", [linear, nonlinear], [design("mon")],
                             pulse(0, 11.0) + pulse(1, 11.0) + pulse(2, 11.0) + pulse(3, 11.0)))
    _, rows, any_paper = tables.pseudo_linear(a)
    by_case = {r[1]: r for r in rows}
    assert any_paper and set(by_case) == {"solid (pl)"} and by_case["solid (pl)"][-4] == "0.8996"


def test_no_empty_detection_figures_for_a_fault_no_design_addresses(tmp_path):
    """A scenario whose fault no design addresses has no detection time to plot: no sweep, no robustness figure
    (they were blank axes); a design that addresses it gets both."""
    params = {"f_jam.position": np.array([0.01, 0.02, 0.03]), "rcam.mass": np.array([1.0e5, 1.1e5, 1.2e5])}
    sc = scenario("s", 3, members=[actuator(), fault("f_jam", position=0.02)], parameters=params,
                  requirements=[requirement(detection_window=5.0)])
    lateral = assess(write_results(tmp_path / "z.h5", [sc], [design("lat", ("jam.act_z",))]))
    assert figs.sweep(lateral, "s") is None and figs.robustness(lateral, "s") is None
    both = assess(write_results(tmp_path / "x.h5", [sc], [design("mon", ("jam.act_x",))], pulse(0, 11.0)))
    assert figs.sweep(both, "s") is not None and figs.robustness(both, "s") is not None


def test_the_linear_figures_of_a_state_space_design_are_tabled(tmp_path):
    """A design the campaign recorded linear figures of gets a row: its panels' gains, its structure matrix,
    decoupling, sensitivity condition and fault-to-noise gap; without such a design, no section."""
    from fes.report import build, tables

    lin = {"condition": {"trim": "trim_x", "tas": 80.0, "altitude": 300.0}, "residuals": ["r1", "r2"],
           "panels": ["ail_li", "rudder"], "panel_gain": [0.983, 2.37], "structure": [[1, 0], [1, 1]],
           "steady_gain": [[0.98, 0.0], [-0.5, 2.0]],
           "decoupling": 4e-5, "sensitivity_condition": 0.415, "fault_to_noise_gap": 0.133}
    sc = scenario("free", 2, requirements=[requirement()])
    a = assess(write_results(tmp_path / "r.h5", [sc], [design("ss", linear=lin), design("py")]))
    header, rows = tables.linear_figures(a)
    assert rows == [["ss", "trim_x (80 m/s, 300 m)", "ail_li 0.983, rudder 2.37", "r1: 0.98 0 / r2: -0.5 2",
                     "r1: 1 0 / r2: 1 1", "4e-05", "0.415", "0.133"]]
    page = lhtml.fromstring(build._html(a, [], ""))
    table = page.xpath("//table[@id='linear']")[0]
    assert [td.text_content() for td in table.xpath(".//tbody/tr/td")] == rows[0]
    b = assess(write_results(tmp_path / "s.h5", [sc], [design("py")]))
    assert tables.linear_figures(b)[1] == [] and not lhtml.fromstring(build._html(b, [], "")).xpath("//table[@id='linear']")


def test_of_many_residuals_those_a_design_decides_on_come_first_with_their_thresholds(tmp_path):
    """A design of a rule of its own (the MRFDI) that logs thresholds on two of its six residuals: asked for
    three, those two with their thresholds (one line each, not mirrored: an RMS and a variance), then the one
    of the others that moves most, though larger raw values elsewhere would have won."""
    t = np.arange(0, 5.01, 0.1)
    r = np.zeros((3, len(t), 6))
    r[:, :, 1], r[:, :, 2] = 0.2, 0.05
    r[:, :, 0], r[:, :, 3], r[:, :, 4], r[:, :, 5] = 40.0, 20.0, 10.0, 30.0
    thr = np.full(r.shape, np.nan)
    thr[:, :, 1], thr[:, :, 2] = 0.1, 0.25
    sc = scenario("s", 3, duration=5.0, traces={"mon.residuals": r, "mon.thresholds": thr}, time=t,
                  nominal_first=True)
    own = design("mon")
    own.update(residual_names=[f"c{i}" for i in range(6)])
    a = assess(write_results(tmp_path / "own.h5", [sc], [own]))
    fig = figs.residuals(a, "s", "mon", max_channels=3)
    assert [ax.get_ylabel() for ax in fig.axes] == ["c0", "c1", "c2"]
    assert "those it decides on, then those that move most" in " ".join(fig._suptitle.get_text().split())
    for ax, level in zip(fig.axes[1:], (0.1, 0.25)):
        drawn = [line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--"]
        assert drawn == [pytest.approx(level)]
    assert "threshold (the design's)" in [x.get_text() for x in fig.axes[0].get_legend().get_texts()]


def test_a_threshold_s_peaks_do_not_flatten_the_residuals(tmp_path):
    """An adaptive threshold that spikes to 100 on command steps over residuals of a few tenths: the axis holds
    the residuals and the typical threshold, says it clips; a CUSUM statistic far past its bound gets a log
    scale, linear up to the bound."""
    t = np.arange(0, 20.01, 0.1)
    r = np.random.default_rng(0).normal(0, 0.1, (3, len(t), 2))
    r[:, :, 1] = np.linspace(0, 8000, len(t))  # a statistic growing far past its bound
    thr = np.full(r.shape, 0.3)
    thr[:, ::40, 0] = 100.0  # peaks
    thr[:, :, 1] = 92.5
    sc = scenario("s", 3, duration=20.0, traces={"ad.residuals": r, "ad.thresholds": thr}, time=t,
                  nominal_first=True)
    a = assess(write_results(tmp_path / "r.h5", [sc], [design("ad", evaluation="adaptive"),
                                                        design("cu", evaluation="cusum")]))
    ax = figs.residuals(a, "s", "ad").axes[0]
    low, high = ax.get_ylim()
    assert 0.45 < high < 1.0 and low == -high  # 1.15 x 1.5 x the typical 0.3, not 100
    assert any("axis clipped" in x.get_text() for x in ax.texts)
    sc2 = scenario("s", 3, duration=20.0, traces={"cu.residuals": r, "cu.thresholds": thr * [np.nan, 1]}, time=t,
                   nominal_first=True)
    b = assess(write_results(tmp_path / "c.h5", [sc2], [design("cu", evaluation="cusum")]))
    panel = figs.residuals(b, "s", "cu").axes[1]
    assert panel.get_yscale() == "symlog"


def test_the_pdf_s_tables_break_no_name_and_no_number():
    """An alarm class is not split mid-name in a narrow header, a long settings cell is cut after a whole value
    with an ellipsis, and a table's first page is not called its continuation."""
    from fes.report import build, tables

    wrapped = build._wrap("first fault.act_ail_li+fault.act_ail_lo", 16)
    assert "fault.act_ail_li+fault.act_ail_lo" in wrapped.split("\n")
    settings = '{"a": [0.123456, 0.654321], "threshold": [0.00872664625997165, 0.01745329251994]}'
    cut = tables._shortened(settings, 60)
    assert len(cut) <= 60 and cut.endswith(", …") and settings.startswith(cut[:-3])
    assert build._part(0, 1) == "" and build._part(0, 2) == " (1/2)" and build._part(1, 2) == " (continued 2/2)"


def test_the_provenance_says_which_masking_times_scored():
    from fes.report.tables import masking_statement

    def doc(*own):
        return {"masking_time_s": 0.0, "scenarios": [{"id": f"sc{i}", "requirement": {"masking_time_s": t}}
                                                     for i, t in enumerate(own)]}

    assert masking_statement(doc(None, None)) == "0 s (the campaign's)"
    # a requirement's own masking time is what scored its scenario, not the campaign's 0 s
    assert masking_statement(doc(5.0, 5.0, 2.0)) == (
        "set by the scenarios' requirements: 2 s in sc2; 5 s in sc0, sc1 (the campaign's 0 s applies to none)")
    assert masking_statement(doc(None, 5.0)) == (
        "0 s (the campaign's); set by the scenarios' requirements instead: 5 s in sc1")
