"""``--design`` on the command line: a design record, a registered name, module:Class or file.py:Class."""

from __future__ import annotations

import h5py
import pytest

from fes.cli import main
from fes.errors import UsageError
from fes.fdd.registry import designs_from_arguments

from fdd_support import CATALOGUE, DATA, FIXTURE, fixture_db

DESIGNS_PY = str(DATA / "designs.py")

CAMPAIGN = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="campaigns">
    <record id="c_fixture" type="campaign">
      <parameter name="samples" value="3"/>
      <parameter name="seed" value="5"/>
      <link role="scenario" to="sc_fixture"/>
      <link role="design" to="d_monitor"/>
    </record>
  </table>
</fesdb>
"""


def campaign_file(tmp_path):
    path = tmp_path / "campaign.xml"
    path.write_text(CAMPAIGN)
    return path


def test_a_class_becomes_a_design_record_on_the_campaign_designs_bus(tmp_path):
    db = fixture_db(campaign_file(tmp_path))
    ids = designs_from_arguments(db, ["d_default", f"{DESIGNS_PY}:TrackingMonitor"], like=("d_monitor",))
    assert ids[0] == "d_default"
    rec = db[ids[1]]
    assert rec.type == "fdd.design" and rec["plugin"] == f"{DESIGNS_PY}:TrackingMonitor"
    assert [link.to for link in rec.role_links("bus")] == ["bus_fixture"]


def test_bad_design_arguments_are_usage_errors(tmp_path):
    db = fixture_db(campaign_file(tmp_path))
    with pytest.raises(UsageError, match="no design record 'nope' in the database, and no design class"):
        designs_from_arguments(db, ["nope"], like=("d_monitor",))
    with pytest.raises(UsageError, match="--bus ghost: no bus record"):
        designs_from_arguments(db, [f"{DESIGNS_PY}:TrackingMonitor"], bus="ghost")


def test_campaign_run_with_a_design_file_beside_the_campaigns_design(tmp_path, capsys):
    out = tmp_path / "r.h5"
    args = ["campaign", "run", "c_fixture", "--db", str(CATALOGUE), "--db", str(FIXTURE),
            "--db", str(campaign_file(tmp_path)),
            "--serial", "--quiet", "--design", f"{DESIGNS_PY}:TrackingMonitor", "--compare", "-o", str(out)]
    assert main(args) == 0, capsys.readouterr().err
    with h5py.File(out) as f:
        names = list(f["designs/name"].asstr()[()])
        status = set(f["run_designs/status"].asstr()[()])
    # the campaign's own design and the one given as a class, both scored on the same runs
    assert names == ["tracking_monitor", "tracking_monitor"] and status == {"ok"}


def test_a_campaign_is_not_completed_with_an_edited_design(tmp_path, capsys):
    """A design's results belong to its version: once its file is edited, the campaign's results are another
    campaign's (refused with a message, the results kept), not silently completed or reused."""
    import shutil

    design = tmp_path / "mine.py"
    shutil.copy(DESIGNS_PY, design)
    out = tmp_path / "r.h5"
    args = ["campaign", "run", "c_fixture", "--db", str(CATALOGUE), "--db", str(FIXTURE),
            "--db", str(campaign_file(tmp_path)), "--serial", "--quiet", "--design", f"{design}:TrackingMonitor",
            "-o", str(out)]
    assert main(args) == 0, capsys.readouterr().err
    kept = out.read_bytes()
    assert main([*args, "--resume"]) == 0 and out.read_bytes() == kept  # the same design: complete already
    design.write_text(design.read_text() + "\n# the next version\n")
    assert main([*args, "--resume"]) == 2
    assert "other versions of its designs" in capsys.readouterr().err
    assert out.read_bytes() == kept


def test_compare_puts_the_campaign_s_designs_first_and_needs_a_design(tmp_path):
    db = fixture_db(campaign_file(tmp_path))
    assert designs_from_arguments(db, ["d_default", "d_monitor"], like=("d_monitor",), compare=True) == (
        "d_monitor", "d_default")
    with pytest.raises(UsageError, match="--compare scores the --design ones beside the campaign's own"):
        designs_from_arguments(db, [], like=("d_monitor",), compare=True)
