"""The driver's plugin, design and filter files reach workers on other machines with the campaign."""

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


def test_a_folder_with_a_missing_or_different_file_is_read_from_the_driver_s_copies(tmp_path):
    kept, driver = tmp_path / "kept", tmp_path / "driver"
    kept.mkdir()
    driver.mkdir()
    own = kept / "own.py"
    same, changed, missing = (driver / n for n in ("same.py", "changed.py", "missing.py"))
    for p in (own, same, changed, missing):
        p.write_text(f"NAME = {p.stem!r}\n")
    sent = files.gather([], [str(own), str(same), str(changed), str(missing)])
    changed.write_text("NAME = 'the worker s own version'\n")
    missing.unlink()

    made = files.install(sent)

    assert files.local(own) == own  # a folder all of whose files hold the driver's bytes: the worker's own
    # the other folder whole, side by side: a module imported from a copy finds its siblings as the driver has them
    assert set(made) == {str(same), str(changed), str(missing)}
    assert len({copy.parent for copy in made.values()}) == 1
    for p in (same, changed, missing):
        copy = files.local(p)
        assert copy != p and copy.name == p.name and copy.read_text() == f"NAME = {p.stem!r}\n"
    assert files.install(sent) == made  # installed again (another campaign): the copies are found, not rewritten
    assert files.copies() == {k: str(v) for k, v in made.items()}
    # a later campaign from a driver whose folder the worker has as it is: the worker's own files again
    assert files.install(files.gather([], [str(same), str(changed)])) == {}
    assert files.local(same) == same and files.local(changed) == changed


def test_a_python_file_travels_with_the_modules_and_packages_beside_it(tmp_path):
    team = tmp_path / "team"
    for d in ("pkg/sub", "pkg/data", "pkg/.hidden", "notes"):
        (team / d).mkdir(parents=True)
    for name in ("design.py", "helpers.py", "tuning.py", "pkg/__init__.py", "pkg/lag.py", "pkg/sub/__init__.py",
                 "pkg/sub/deep.py", "pkg/data/loose.py", "pkg/.hidden/__init__.py", "notes/draft.py"):
        (team / name).write_text("X = 1\n")
    (team / "notes.txt").write_text("not Python")
    (team / "gains.npz").write_bytes(b"data")
    crowd = tmp_path / "home"
    crowd.mkdir()
    for i in range(files.SIBLINGS_MAX + 1):
        (crowd / f"script{i}.py").write_text("")

    got = files.gather([_record("d", team / "team.xml", plugin="design.py:Cls", file="gains.npz")],
                       [str(crowd / "script0.py")])

    # the packages whole (a subfolder without an __init__.py is no package, a hidden one is left alone)
    travelling = ("design.py", "helpers.py", "tuning.py", "gains.npz", "pkg/__init__.py", "pkg/lag.py",
                  "pkg/sub/__init__.py", "pkg/sub/deep.py")
    assert sorted(got) == sorted([str((team / n).resolve()) for n in travelling] + [str(crowd / "script0.py")])


def test_packages_that_would_make_too_many_files_stay_behind(tmp_path):
    team = tmp_path / "team"
    (team / "big").mkdir(parents=True)
    for name in ("design.py", "helpers.py", "big/__init__.py"):
        (team / name).write_text("")
    for i in range(files.SIBLINGS_MAX):
        (team / "big" / f"m{i}.py").write_text("")
    assert files.siblings(team / "design.py") == [team / "helpers.py"]
    for f in (team / "big").glob("m*.py"):
        f.unlink()
    assert files.siblings(team / "design.py") == [team / "helpers.py", team / "big" / "__init__.py"]


def test_a_worker_copies_a_folder_with_its_packages_as_it_lies(tmp_path):
    driver = tmp_path / "driver"
    (driver / "pkg" / "sub").mkdir(parents=True)
    names = ("design.py", "helpers.py", "pkg/__init__.py", "pkg/lag.py", "pkg/sub/__init__.py", "pkg/sub/deep.py")
    for name in names:
        (driver / name).write_text(f"NAME = {name!r}\n")
    sent = files.gather([], [str(driver / "design.py")])
    shutil.rmtree(driver)

    made = files.install(sent)

    home = files.local(driver / "design.py").parent
    assert home != driver and len(made) == len(names)
    for name in names:
        assert files.local(driver / name) == home / name and (home / name).read_text() == f"NAME = {name!r}\n"


def _helper_design(folder: Path, gain: float) -> Path:
    """A design file that imports a module beside it by name, and that module."""
    folder.mkdir(exist_ok=True)
    (folder / "team_helpers_x7.py").write_text(f"GAIN = {gain!r}\n")
    design = folder / "team_design_x7.py"
    design.write_text(DESIGNS.read_text() + "\n\nfrom team_helpers_x7 import GAIN\n\n\n"
                      "class Scaled(TrackingMonitor):\n    name = 'scaled'\n    gain = GAIN\n")
    return design


@pytest.fixture
def fresh_imports():
    """sys.path and the helper module as they were before the test."""
    path = list(sys.path)
    yield
    sys.path[:] = path
    for name in ("team_helpers_x7", "team_pkg_x7", "team_pkg_x7.lag"):
        sys.modules.pop(name, None)


def test_a_design_file_imports_the_modules_beside_it(tmp_path, fresh_imports):
    from fes.fdd import Bus, DesignBlock
    from fes.fdd.api import source_file
    from fes.fdd.registry import load_design_class
    from fes.graph.block import BlockContext, Params

    design = _helper_design(tmp_path / "team", 2.5)
    assert str(design.parent) not in sys.path

    cls = load_design_class(f"{design}:Scaled")

    assert cls.gain == 2.5
    block = DesignBlock(Params(), BlockContext("d", 2, 0.01), cls(), bus=Bus.from_signals("b", ["cmd.y", "act.y"]))
    # the helper decides what the design computes: a campaign's fingerprint hashes it with the design's file
    assert block.sources() == [source_file(DesignBlock), Path(sys.modules[cls.__module__].__file__),
                               design.parent / "team_helpers_x7.py"]


def test_a_dask_worker_without_the_plugin_and_design_files_flies_the_driver_s(tmp_path, fresh_imports):
    """The worker side of the Dask plugin, run in this process: the files it would not find are the copies."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from fes.campaign._dask import STATE, CampaignPayload
    from fes.fdd.registry import load_design_class

    from campaign_support import toy_db

    driver = tmp_path / "driver"
    design = _helper_design(driver, 4.0)  # (it imports a module beside it)
    plugin = driver / "team_blocks.py"
    plugin.write_text("LOADED_FROM = __file__\n")
    db = [_record("team", driver / "team.xml", plugin="team_design_x7.py:Scaled")]
    payload = WorkerPayload(toy_db(), (str(plugin),), files=files.gather(db, [str(plugin)]))
    shutil.rmtree(driver)  # what the worker's machine does not have

    CampaignPayload(pickle.dumps(payload), "fes-campaign-files").setup(None)
    try:
        module = next(m for m in sys.modules.values() if getattr(m, "LOADED_FROM", None))
        assert Path(module.LOADED_FROM) == files.local(str(plugin.resolve()))
        cls = load_design_class(f"{design}:Scaled")
        assert cls.__name__ == "Scaled" and cls.gain == 4.0
        assert Path(sys.modules[cls.__module__].__file__) == files.local(design.resolve())
        assert Path(sys.modules["team_helpers_x7"].__file__).parent == files.local(design.resolve()).parent
    finally:
        STATE.pop("fes-campaign-files", None)


def test_a_design_file_imports_a_package_beside_it_here_and_from_a_worker_s_copy(tmp_path, fresh_imports):
    """A package beside a design file imports by name, locally and from the copies a worker keeps where the
    driver's folder is missing; the campaign's fingerprint covers its modules."""
    from fes.fdd.registry import load_design_class

    driver = tmp_path / "driver"
    (driver / "team_pkg_x7").mkdir(parents=True)
    (driver / "team_pkg_x7" / "__init__.py").write_text("")
    (driver / "team_pkg_x7" / "lag.py").write_text("GAIN = 6.0\n")
    design = driver / "team_design_x7.py"
    design.write_text(DESIGNS.read_text() + "\n\nfrom team_pkg_x7.lag import GAIN\n\n\n"
                      "class Scaled(TrackingMonitor):\n    name = 'scaled'\n    gain = GAIN\n")
    sent = files.gather([_record("d", driver / "team.xml", plugin="team_design_x7.py:Scaled")])
    names = ("team_design_x7.py", "team_pkg_x7/__init__.py", "team_pkg_x7/lag.py")
    assert sorted(sent) == [str(driver / n) for n in names]

    assert load_design_class(f"{design}:Scaled").gain == 6.0
    assert files.imported_beside(design) == [driver / "team_pkg_x7" / "__init__.py", driver / "team_pkg_x7" / "lag.py"]

    for name in ("team_pkg_x7", "team_pkg_x7.lag"):
        sys.modules.pop(name)
    sys.path.remove(str(driver))
    shutil.rmtree(driver)
    files.install(sent)
    cls = load_design_class(f"{design}:Scaled")
    assert cls.gain == 6.0
    copy = files.local(design)
    assert copy != design and Path(sys.modules["team_pkg_x7.lag"].__file__) == copy.parent / "team_pkg_x7" / "lag.py"


def test_a_copy_that_cannot_be_kept_is_a_clear_error(tmp_path, monkeypatch):
    from fes.errors import FesError

    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    monkeypatch.setattr(files.tempfile, "gettempdir", lambda: str(blocker))
    with pytest.raises(FesError, match=r"cannot keep a copy of the driver's /elsewhere/blocks\.py in "):
        files.install({"/elsewhere/blocks.py": b"X = 1\n"})
