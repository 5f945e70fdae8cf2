"""docs/designs.md works as written: its design passes the conformance check, its records load and run."""

import re

import numpy as np

from fdd_support import ROOT, _catalogue_files
from fes.cli import main

GUIDE = (ROOT / "docs" / "designs.md").read_text()


def blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", GUIDE, flags=re.S)


BUS = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="guide">
    <record id="BUS_ID" type="bus">
      <parameter name="signals" value="fcl.ail_li_cmd act_ail_li.rod_sensed"/>
      <parameter name="units" value="rad rad"/>
      <parameter name="readable" value="1 1"/>
    </record>
  </table>
</fesdb>
"""


def test_the_guides_design_is_short_and_passes_the_check(tmp_path, capsys):
    code = blocks("python")[0]
    lines = [ln for ln in code.splitlines() if ln.strip() and not ln.strip().startswith("#")]
    assert len(lines) < 30
    (tmp_path / "my_monitor.py").write_text(code)
    (tmp_path / "bus.xml").write_text(BUS)
    db = [a for f in (*_catalogue_files(), str(tmp_path / "bus.xml")) for a in ("--db", f)]
    assert main(["check-design", f"{tmp_path / 'my_monitor.py'}:JamMonitor", *db, "--runs", "3",
                 "--duration", "2"]) == 0, capsys.readouterr().out


def test_the_guides_design_type_and_tuned_record_load_and_assemble(tmp_path):
    from fes.db import load
    from fes.graph.assemble import Attachment
    from fes.graph.block import BlockContext, Params, block_class

    xml = next(b for b in blocks("xml") if "fdd.design.jam_monitor" in b)
    (tmp_path / "my_monitor.py").write_text(blocks("python")[0])
    (tmp_path / "bus.xml").write_text(BUS)
    (tmp_path / "tuned.xml").write_text(xml.lstrip())  # a whole file, as the guide shows it
    db = load([*_catalogue_files(), tmp_path / "bus.xml", tmp_path / "tuned.xml"])
    rec = db["jam_monitor_tuned"]
    assert float(rec["threshold"]) == np.deg2rad(0.35)
    cls = block_class(rec.type)
    params = Params({k: p.value if p.is_text else np.asarray(p.value)[None] for k, p in rec.parameters.items()})
    ctx = BlockContext(rec.id, 1, 0.01, location=rec.location,
                       linked={"bus": [Attachment(db["BUS_ID"], Params())]})
    blk = cls(params, ctx)
    assert blk.design_name == "jam_monitor" and blk.alarm_names == ["jam.act_ail_li"]
    assert blk.settings["threshold"][0] == np.deg2rad(0.35) and blk.settings["time_constant"][0] == 0.15


def test_the_guides_linear_figures_are_what_fes_designs_linear_prints(capsys):
    (console,) = [b for b in blocks("console") if "fes designs linear" in b]
    command, *shown = console.strip().splitlines()
    assert main(command.removeprefix("$ fes ").split()) == 0
    assert capsys.readouterr().out.strip().splitlines() == shown
