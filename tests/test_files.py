"""The driver's plugin, design and filter files reach workers on other machines with the campaign."""

import hashlib
import pickle
import shutil
import sys
from pathlib import Path

import pytest

from fes import files
from fes.campaign.executors import WorkerPayload
from fes.db.model import Parameter, Record
from fes.errors import Location

DESIGNS = Path(__file__).resolve().parent / "data" / "fdd" / "designs.py"


@pytest.fixture(autouse=True)
def no_copies(tmp_path_factory, monkeypatch):
    """Each test starts and ends with no copies in this process, and keeps them in a temporary folder of its
    own."""
    own = str(tmp_path_factory.mktemp("tmp"))
    monkeypatch.setattr(files.tempfile, "gettempdir", lambda: own)
    files._COPIES.clear()
    yield
    files._COPIES.clear()


def _record(rid, location, **text):
    params = {k: Parameter(k, v, unit="", dimension="text") for k, v in text.items()}
    return Record(rid, "fdd.design", "designs", parameters=params, location=Location(file=str(location)))


def test_gather_finds_the_files_that_records_and_plugins_name(tmp_path):
    team = tmp_path / "team"
    team.mkdir()
    shutil.copy(DESIGNS, team / "designs.py")
    (team / "filter.npz").write_bytes(b"not read here")
    plugin = tmp_path / "blocks.py"
    plugin.write_text("X = 1\n")
    db = [
        _record("mine", team / "team.xml", plugin="designs.py:TrackingMonitor", isolation="inprocess"),
        _record("ss", team / "team.xml", file="filter.npz", plugin="hinf_global"),
        _record("gone", team / "team.xml", plugin="missing.py:Cls"),
        _record("bus", team / "team.xml", signals=" ".join(f"sensor_{i:03d}.measured" for i in range(60)),
                one=f"{'x' * 300}.measured", module="fes.blocks.math:Gain"),  # names, not files
    ]
    got = files.gather(db, [str(plugin), "fes.blocks.math"])
    assert sorted(got) == sorted(str(p.resolve()) for p in (team / "designs.py", team / "filter.npz", plugin))
    assert got[str((team / "designs.py").resolve())] == DESIGNS.read_bytes()


def test_a_missing_or_different_file_is_read_from_the_driver_s_copy(tmp_path):
    driver = tmp_path / "driver"
    driver.mkdir()
    same, changed, missing = (driver / n for n in ("same.py", "changed.py", "missing.py"))
    for p in (same, changed, missing):
        p.write_text(f"NAME = {p.stem!r}\n")
    sent = files.gather([], [str(same), str(changed), str(missing)])
    changed.write_text("NAME = 'the worker s own version'\n")
    missing.unlink()

    made = files.install(sent)

    assert set(made) == {str(changed), str(missing)}  # the same bytes at the same path: the worker's own file
    assert files.local(same) == same
    for p in (changed, missing):
        copy = files.local(p)
        assert copy != p and copy.read_text() == f"NAME = {p.stem!r}\n"
        assert copy.parent.name == hashlib.sha256(copy.read_bytes()).hexdigest()[:16]
    assert files.install(sent) == made  # installed again (another campaign): the copies are found, not rewritten
    assert files.copies() == {k: str(v) for k, v in made.items()}


def test_a_dask_worker_without_the_plugin_and_design_files_flies_the_driver_s(tmp_path):
    """The worker side of the Dask plugin, run in this process: the files it would not find are the copies."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from fes.campaign._dask import STATE, CampaignPayload
    from fes.fdd.registry import load_design_class

    from campaign_support import toy_db

    driver = tmp_path / "driver"
    driver.mkdir()
    plugin = driver / "team_blocks.py"
    plugin.write_text("LOADED_FROM = __file__\n")
    design = driver / "team_design.py"
    shutil.copy(DESIGNS, design)
    db = [_record("team", driver / "team.xml", plugin="team_design.py:TrackingMonitor")]
    payload = WorkerPayload(toy_db(), (str(plugin),), files=files.gather(db, [str(plugin)]))
    shutil.rmtree(driver)  # what the worker's machine does not have

    CampaignPayload(pickle.dumps(payload), "fes-campaign-files").setup(None)
    try:
        module = next(m for m in sys.modules.values() if getattr(m, "LOADED_FROM", None))
        assert Path(module.LOADED_FROM) == files.local(str(plugin.resolve()))
        cls = load_design_class(f"{design}:TrackingMonitor")
        assert cls.__name__ == "TrackingMonitor"
        assert Path(sys.modules[cls.__module__].__file__) == files.local(design.resolve())
    finally:
        STATE.pop("fes-campaign-files", None)


def test_a_copy_that_cannot_be_kept_is_a_clear_error(tmp_path, monkeypatch):
    from fes.errors import FesError

    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    monkeypatch.setattr(files.tempfile, "gettempdir", lambda: str(blocker))
    with pytest.raises(FesError, match=r"cannot keep a copy of the driver's /elsewhere/blocks\.py in "):
        files.install({"/elsewhere/blocks.py": b"X = 1\n"})
