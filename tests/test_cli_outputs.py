"""Output paths and numbers the commands refuse before any work (exit 2, one line, nothing written), and the
file-system errors they report instead of a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from fes.cli import main


@pytest.fixture
def places(tmp_path):
    (tmp_path / "folder").mkdir()
    (tmp_path / "folder.h5").mkdir()
    (tmp_path / "a_file").write_text("not a folder")
    return tmp_path


@pytest.mark.parametrize("argv, message", [
    (["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", "{t}/folder"], "is a folder; give the name of a file"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", "{t}/a_file/x.h5"], "cannot make its folder"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "inf", "-o", "{t}/x.h5"], "positive number of seconds, got inf"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "nan", "-o", "{t}/x.h5"], "positive number of seconds, got nan"),
    (["simulate", "sc_ail_li_solid_jam", "--decimation", "0", "-o", "{t}/x.h5"], "--decimation must be at least 1"),
    (["simulate", "sc_ail_li_solid_jam", "--runs", "2", "--seed", str(2**63), "-o", "{t}/x.h5"],
     f"the seed must be a whole number from 0 to {2**63 - 1}, got {2**63}"),
    (["simulate", "sc_ail_li_solid_jam", "--runs", "2", "--seed", "-1", "-o", "{t}/x.h5"], "got -1"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", "{t}/x.txt"], "give a name ending in .h5 or .hdf5"),
    (["identify", "b747", "--method", "sls", "-o", "{t}/x.txt"], "give a name ending in .h5 or .hdf5"),
    (["identify", "b747", "--forgetting", "0.9"], "--forgetting applies to the sequential estimate (--method sls), "
                                                  "not to --method ls"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "0.004", "-o", "{t}/x.h5"],
     "--duration 0.004 s is shorter than the scenario's base step (0.01 s)"),
    (["simulate", "sc_ail_li_solid_jam", "--duration", "1e9", "-o", "{t}/x.h5"], "more than this machine's"),
    (["simulate", "sc_ail_li_solid_jam", "--runs", "100000000", "-o", "{t}/x.h5"], "fewer --runs"),
    (["linearise", "--tas", "80", "--altitude", "300", "--step", "0", "-o", "{t}/l.npz"], "above 0 and at most 0.1"),
    (["linearise", "--tas", "80", "--altitude", "300", "-o", "{t}/a_file/l.npz"], "cannot make its folder"),
    (["trim", "--tas", "80", "--altitude", "300", "--mass", "0"], "--mass must be positive"),
    (["trim", "--tas", "80", "--altitude", "300", "--xcg", "nan"], "--xcg must be a finite number"),
    (["trim", "--tas", "1e308", "--altitude", "300"], "true airspeed 1e+308 m/s, Mach 2.95e+305 is outside 70 to 110"),
    (["plants", "--grid", "grid_coarse", "-o", "{t}/folder"], "is a folder"),
    (["plot", "{t}/folder.h5", "rcam.p", "-o", "{t}/p.png"], "folder.h5: a folder, not a simulation file"),
    (["check-design", "local_monitor", "--duration", "-1"], "--duration must be a positive number of seconds"),
    (["check-design", "local_monitor", "--set", "nosuch=1"], "design 'local_monitor' has no setting 'nosuch'"),
    (["check-design", "local_monitor", "--set", "threshold=0.3s"], "declares it in"),
    (["check-design", "local_monitor", "--bus", "nosuch"], "no bus record 'nosuch' in the database; buses:"),
    (["check-design", "nosuch"], "no design named 'nosuch'"),
    (["bench", "--runs", "2", "--duration", "1", "--workers", "0"], "--workers must be at least 1"),
    (["bench", "--runs", "2", "--duration", "1", "--memory-runs", "0"], "--memory-runs must be batch sizes"),
    (["bench", "--runs", "2", "--duration", "1", "--sensor-rate", "-5"], "a whole number of base steps"),
    (["bench", "--runs", "2", "--duration", "1", "--sensor-rate", "0"], "a whole number of base steps"),
    (["bench", "--runs", "2", "--duration", "1", "--sensor-rate", "30"], "100 Hz divided by 1, 2, 3"),
])
def test_refused_before_any_work(argv, message, places, capsys):
    before = sorted(p.name for p in places.iterdir())
    assert main([a.format(t=places) for a in argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert sorted(p.name for p in places.iterdir()) == before  # nothing written, no temporary file left


@pytest.mark.parametrize("argv", [
    ["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", "{t}/x.h5"],
    ["identify", "b747", "--method", "sls", "-o", "{t}/x.h5"],
    ["linearise", "--tas", "80", "--altitude", "300", "-o", "{t}/l.npz"],
    ["plants", "--grid", "grid_coarse", "-o", "{t}/p.h5"],
    ["campaign", "run", "benchmark", "-o", "{t}/c.h5"],
])
def test_a_folder_that_cannot_be_written_in_is_refused_before_any_work(argv, tmp_path, capsys, monkeypatch):
    """(Root writes in a read-only folder, so the folder's refusal is the system's, given here.)"""
    import tempfile

    made = tempfile.TemporaryFile

    def refuse(*args, dir=None, **kwargs):
        if Path(dir) == tmp_path:
            raise PermissionError(13, "Permission denied")
        return made(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "TemporaryFile", refuse)
    assert main([a.format(t=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert f"cannot write in its folder {tmp_path}: Permission denied" in err and "Traceback" not in err, err
    assert not list(tmp_path.iterdir())


def test_a_file_system_refusal_is_one_line(tmp_path, capsys, monkeypatch):
    """What only the writing finds (a full disk, a permission) is reported as the file and the system's reason,
    exit 2, not as a traceback."""
    import fes.graph.io

    def refuse(path, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(fes.graph.io, "write_simulation", refuse)
    out = tmp_path / "x.h5"
    assert main(["simulate", "sc_ail_li_solid_jam", "--duration", "0.1", "-o", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == f"fes simulate: {out}: Permission denied"


def test_simulate_says_when_it_rounds_the_duration_to_whole_steps(tmp_path, capsys):
    import h5py

    from fes.db import load
    from fes.graph.assemble import resolve_scenario

    h = resolve_scenario(load(), "sc_ail_li_solid_jam").base_step
    out = tmp_path / "s.h5"
    asked = 12.34 * h
    assert main(["simulate", "sc_ail_li_solid_jam", "--duration", repr(asked), "-o", str(out)]) == 0
    flown = round(asked / h) * h
    assert f"x {flown:g} s ({asked:g} s rounded to whole {h:g} s steps)" in capsys.readouterr().out
    with h5py.File(out) as f:
        assert f.attrs["duration"] == flown


def test_plot_names_the_file_it_writes(tmp_path, capsys):
    sim = tmp_path / "s.h5"
    assert main(["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", str(sim), "--quiet"]) == 0
    assert main(["plot", str(sim), "rcam.p", "-o", str(tmp_path / "noext")]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "noext.png").is_file() and out.strip().endswith(f"-> {tmp_path / 'noext.png'}")
    # a signal the flight did not log is named, not left out of the figure without a word
    assert main(["plot", str(sim), "rcam.p", "sen_p.measured", "-o", str(tmp_path / "two.png")]) == 2
    assert "no signal matches 'sen_p.measured' (a signal the simulation did not log" in capsys.readouterr().err
    assert not (tmp_path / "two.png").exists()


def test_plot_keeps_the_order_asked_for_and_its_title_clear_of_the_panels(tmp_path, capsys, monkeypatch):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    sim = tmp_path / "s.h5"
    assert main(["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", str(sim), "--quiet"]) == 0
    saved = []
    save = Figure.savefig
    monkeypatch.setattr(Figure, "savefig", lambda fig, *a, **k: (saved.append(fig), save(fig, *a, **k))[1])
    asked = ["rcam.r", "fcl.ail_*_cmd", "act_ail_*.surface", "act_rud.surface", "rcam.phi", "rcam.beta", "rcam.p"]
    assert main(["plot", str(sim), *asked, "-o", str(tmp_path / "p.png")]) == 0  # 13 panels
    fig = saved[0]
    shown = [ax.get_ylabel().split("\n")[0] for ax in fig.axes]
    ailerons = ("li", "lo", "ri", "ro")
    assert shown == ["rcam.r", *(f"fcl.ail_{a}_cmd" for a in ailerons), *(f"act_ail_{a}.surface" for a in ailerons),
                     "act_rud.surface", "rcam.phi", "rcam.beta", "rcam.p"]
    canvas = FigureCanvasAgg(fig)  # (closed by the command: drawn again, laid out as it was written)
    canvas.draw()
    renderer = canvas.get_renderer()
    title, top = fig._suptitle.get_window_extent(renderer), fig.axes[0].get_window_extent(renderer)
    assert title.y0 >= top.y1  # the title above the first panel (and its legend), not over it
    assert fig._suptitle.get_text() == "sc_ail_li_solid_jam"


def test_bench_skips_add_up(monkeypatch, capsys):
    """Two --skip options leave out what both name (argparse's extend), and a closed loop without JSBSim prints."""
    import fes.bench as bench

    seen = {}

    def fake_run(runs, duration, workers, hand, memory, skip, *rest):
        seen["skip"] = list(skip)
        return {"measurements": [{"measurement": "closed_loop", "flight_seconds_per_second": 10.0, "peer": None,
                                  "fes": {"n_runs": 2, "system_share": 0.0}}]}

    monkeypatch.setattr(bench, "run", fake_run)
    assert main(["bench", "--runs", "2", "--duration", "1", "--skip", "jsbsim", "--skip", "memory"]) == 0
    assert seen["skip"] == ["jsbsim", "memory"]
    assert "JSBSim not flown" in capsys.readouterr().out


def test_running_out_of_memory_is_a_message(tmp_path, capsys, monkeypatch):
    """What the machine cannot hold despite the estimate (other programs' memory, a block's own arrays) ends in
    one line and exit 2, not numpy's traceback."""
    import fes.graph.engine

    def too_big(self, *args, **kwargs):
        raise MemoryError("Unable to allocate 9.82 TiB for an array with shape (1, 5000000001) and data type float32")

    monkeypatch.setattr(fes.graph.engine.Engine, "run", too_big)
    assert main(["simulate", "sc_ail_li_solid_jam", "--duration", "1", "-o", str(tmp_path / "x.h5")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fes simulate: not enough memory (Unable to allocate 9.82 TiB") and "Traceback" not in err
