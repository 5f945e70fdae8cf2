"""Finding designs: an installed package's entry point, module:Class, path/file.py:Class, and the errors."""

import importlib
import json
import os
import subprocess
import sys
import textwrap

import pytest

from fdd_support import DATA, DESIGNS, ROOT
from fes.errors import UsageError
from fes.fdd import Design, available_designs, design_record, load_design_class, register_design
from fes.fdd import registry

PACKAGE = '''
import numpy as np
from fes.fdd import Design


class PluginMonitor(Design):
    name = "plugin_monitor"
    version = "3.1.4"
    authors = ("Team Plugin",)
    sample_time = 0.02
    inputs = ("cmd.y", "act.y")
    residuals = ("r",)
    alarms = ("jam.act",)

    def step(self, t, u):
        r = u[:, 1:2] - u[:, 0:1]
        return r, np.abs(r) > 1.0
'''


@pytest.fixture
def installed(tmp_path, monkeypatch):
    """A throw-away package 'fes_plugin_pkg' installed into a folder on sys.path, with its entry points."""
    pkg = tmp_path / "fes_plugin_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(PACKAGE)
    (tmp_path / "broken_plugin.py").write_text("raise RuntimeError('plugin import exploded')\n")
    info = tmp_path / "fes_plugin_pkg-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: fes-plugin-pkg\nVersion: 0.1.0\n")
    (info / "entry_points.txt").write_text(textwrap.dedent("""\
        [fes.designs]
        plugin_monitor = fes_plugin_pkg:PluginMonitor
        broken = broken_plugin:Anything
        """))
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    yield tmp_path
    for m in ("fes_plugin_pkg", "broken_plugin"):
        sys.modules.pop(m, None)


def test_an_installed_package_is_found_by_its_entry_point(installed):
    cls = load_design_class("plugin_monitor")
    assert cls.__name__ == "PluginMonitor" and issubclass(cls, Design)
    listed = {e.name: e for e in available_designs()}
    e = listed["plugin_monitor"]
    assert (e.version, e.origin, e.target, e.error) == ("3.1.4", "package fes-plugin-pkg 0.1.0",
                                                        "fes_plugin_pkg:PluginMonitor", "")
    assert e.authors == ("Team Plugin",)
    assert "plugin import exploded" in listed["broken"].error  # listed, not fatal
    with pytest.raises(UsageError, match="loading raised RuntimeError: plugin import exploded"):
        load_design_class("broken")


def test_fes_designs_list_shows_installed_designs_with_versions(installed):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(installed), str(ROOT / "src")]))
    out = subprocess.run([sys.executable, "-m", "fes.cli", "designs", "list"], capture_output=True, text=True,
                         env=env, cwd=installed, timeout=120)
    assert out.returncode == 0, out.stderr
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("plugin_monitor"))
    assert "3.1.4" in line and "fes-plugin-pkg 0.1.0" in line and "Team Plugin" in line
    assert "ERROR" in next(ln for ln in out.stdout.splitlines() if ln.startswith("broken"))


def test_the_entry_point_design_runs_in_a_simulation(installed):
    from fdd_support import fixture_db, run_scenario

    db = fixture_db()
    rec = design_record("plugin_monitor", "bus_fixture", record_id="d_plugin")
    db.records[rec.id] = rec
    _, graph, seen = run_scenario(db, ["d_plugin"], duration=0.5, observe=["d_plugin.residuals", "cmd.y", "act.y"])
    blk = graph.blocks["d_plugin"]
    assert (blk.design_name, blk.design_version) == ("plugin_monitor", "3.1.4")
    expected = seen["act.y"][0, ::2] - seen["cmd.y"][0, ::2]
    assert (seen["d_plugin.residuals"][0, ::2, 0] == expected).all()


def test_module_and_file_specs():
    by_module = load_design_class("designs:TrackingMonitor")  # tests/data/fdd is on sys.path
    by_file = load_design_class(f"{DESIGNS}:TrackingMonitor")
    relative = load_design_class("designs.py:TrackingMonitor", base_dir=DATA)
    assert by_module.name == by_file.name == relative.name == "tracking_monitor"
    assert by_file is relative  # a file is imported once


@pytest.mark.parametrize("spec, message", [
    ("no_such_design", "no design named 'no_such_design'; registered designs:"),
    ("no_such_module_xyz:Cls", "cannot import module 'no_such_module_xyz'"),
    ("designs:Nope", "has no 'Nope'; designs in it: AdaptiveMonitor, AlarmNotBinary"),
    ("designs:np", "is a module, not a subclass of fes.fdd.Design"),
    ("designs.py:Nope", "'designs.py:Nope': designs.py has no 'Nope'; designs in it: AdaptiveMonitor, AlarmNotBinary"),
    ("designs.py:np.ndarray", "is the class ndarray, not a subclass"),
    ("missing/file.py:Cls", "no such file"),
])
def test_bad_specs_say_what_was_tried(spec, message):
    with pytest.raises(UsageError, match=message.replace("(", r"\(").replace("<", ".")):
        load_design_class(spec, base_dir=DATA)


def test_a_file_that_fails_to_import_is_a_usage_error(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\n1 / 0\n")
    with pytest.raises(UsageError, match="importing it raised ZeroDivisionError"):
        load_design_class(f"{bad}:X")


def test_register_design_rejects_a_taken_name():
    class A(Design):
        name = "fes_test_registered_once"

    class B(Design):
        name = "fes_test_registered_once"

    try:
        register_design(A)
        assert load_design_class("fes_test_registered_once") is A
        with pytest.raises(TypeError, match="already taken"):
            register_design(B)
    finally:
        registry._BUILTIN.pop("fes_test_registered_once", None)


def test_design_record_is_what_a_campaign_adds_for_a_spec():
    rec = design_record("designs.py:TrackingMonitor", "bus_fixture", settings={"threshold": 0.1})
    assert rec.id == "design_trackingmonitor" and rec.type == "fdd.design"
    assert rec["plugin"] == "designs.py:TrackingMonitor" and float(rec["threshold"]) == 0.1
    assert [link.to for link in rec.role_links("bus")] == ["bus_fixture"]


def test_cli_designs_show(capsys):
    from fes.cli import main

    assert main(["designs", "show", f"{DESIGNS}:TrackingMonitor"]) == 0
    out = capsys.readouterr().out
    assert "tracking_monitor 1.2 by FES tests" in out and "inputs: cmd.y, act.y" in out
    assert "setting confirmation_time: default 0.1 s, >= 0 s" in out
    assert "setting time_constant: default 0.15 s, > 0 s - lag of the command model" in out
    assert main(["designs", "show", f"{DESIGNS}:TrackingMonitor", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)["settings"]["time_constant"]
    assert (shown["minimum"], shown["maximum"], shown["positive"]) == (None, None, True)
    assert main(["designs", "show", "no_such_design"]) == 2


def test_every_shipped_design_bounds_its_settings_and_its_defaults_keep_them():
    """The registry's designs (the reference designs, the MRFDI): declarations FES reads, defaults within the
    bounds, and a bound on every setting but those any real number may take (a model's matrices, the stops)."""
    from fes.fdd.api import declaration_problems

    unbounded = {"A", "B", "position_min", "position_max"}
    for entry in available_designs():
        if entry.origin != "built-in":
            continue
        design = load_design_class(entry.name)()
        assert declaration_problems(design) == [], entry.name
        for name, s in design.settings.items():
            assert s.check(s.si) is None, (entry.name, name)
            assert bool(s.bounds) == (name not in unbounded), (entry.name, name, s.bounds)


def test_cli_designs_show_refuses_declarations_it_cannot_read(tmp_path, capsys):
    """Shown as check-design and a campaign refuse them, not as a TypeError from listing them."""
    from fes.cli import main

    (tmp_path / "bad.py").write_text(f"import sys\nsys.path.insert(0, {str(DESIGNS.parent)!r})\n"
                                     "from designs import TrackingMonitor\n\n"
                                     "class Bad(TrackingMonitor):\n    alarms = 5\n    sample_time = -0.01\n")
    assert main(["designs", "show", f"{tmp_path / 'bad.py'}:Bad"]) == 2
    err = capsys.readouterr().err
    assert "declares what FES cannot read" in err and "sample_time must be a positive number" in err
    assert "Traceback" not in err



def test_an_isolated_designs_files_are_found_without_importing_it(tmp_path, monkeypatch):
    """What a campaign hashes for an isolated design is found on the path; the design's package is not imported
    in the driver (its __init__ here would raise)."""
    from fes.fdd.isolation import _spec_files

    (tmp_path / "team").mkdir()
    (tmp_path / "team" / "__init__.py").write_text("raise RuntimeError('imported in the driver')\n")
    (tmp_path / "team" / "d.py").write_text("X = 1\n")
    (tmp_path / "mine.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert _spec_files("team.d:Design", None) == ((tmp_path / "team" / "d.py").resolve(),)
    assert _spec_files("mine.py:Design", tmp_path) == ((tmp_path / "mine.py").resolve(),)
    assert _spec_files("local_monitor", None) == () and _spec_files("nowhere.mod:X", None) == ()
