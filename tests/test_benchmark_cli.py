"""``fes benchmark``: campaign, figures of merit and report in one command; the default campaign; reuse of a
finished campaign; clear errors."""

from __future__ import annotations

import json

import pytest

from fes.benchmark import default_campaign
from fes.cli import main
from fes.errors import UsageError

from fom_support import CLI_DB, DB_PATHS, toy_db


def test_benchmark_writes_the_four_files_and_reuses_them(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["benchmark", *CLI_DB, "--serial", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "campaign fom_toy_mc (the database's assessment campaign" in captured.err
    for name in ("results.h5", "fom.json", "report.html", "report.pdf"):
        assert (out / name).is_file(), name
    doc = json.loads((out / "fom.json").read_text())
    assert doc["campaign"] == "fom_toy_mc" and [e["design"] for e in doc["leaderboard"]][0] == "det"
    assert "best design: det" in captured.out
    mtime = (out / "results.h5").stat().st_mtime_ns
    assert main(["benchmark", *CLI_DB, "--serial", "-o", str(out)]) == 0
    assert "reusing" in capsys.readouterr().err
    assert (out / "results.h5").stat().st_mtime_ns == mtime          # not simulated again
    # other designs are another campaign: refused with a clear message, the old results kept
    assert main(["benchmark", *CLI_DB, "--serial", "--design", "det", "-o", str(out)]) == 2
    assert "holds campaign 'fom_toy_mc' with other designs (det, det_slow, det_low there; det here)" in \
        capsys.readouterr().err


def test_benchmark_says_which_designs_failed_and_does_not_rank_them_clean(tmp_path, capsys):
    """A design that fails in its runs is named with its first failure, and ranks after the clean ones (its
    failed runs are not scored, so silence in them is no merit)."""
    import campaign_support

    out = tmp_path / "faults"
    assert main(["benchmark", *campaign_support.CLI_DB, "--serial", "--campaign", "toy_faults", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "design det_fail failed in 9 of its 9 runs (not scored); the first:" in captured.err
    assert "deliberate failure" in captured.err and "design det_nan failed in 1 of its 9 runs" in captured.err
    board = json.loads((out / "fom.json").read_text())["leaderboard"]
    assert board[0]["design"] == "det" and board[0]["clean"]
    failed = {e["design"]: e["failed_runs"] for e in board}
    assert failed["det"] == 0 and failed["det_fail"] > 0 and failed["det_nan"] > 0
    assert not any(e["clean"] for e in board[1:])
    # --strict (for a script): the report all the same, exit 1
    assert main(["benchmark", *campaign_support.CLI_DB, "--serial", "--campaign", "toy_faults", "-o", str(out),
                 "--strict"]) == 1
    assert ("fes benchmark: --strict: 4 run(s) diverged; design det_fail failed in 9 run(s); design det_nan failed "
            "in 1 run(s)") in capsys.readouterr().err
    assert (out / "report.html").is_file()


def test_a_refused_benchmark_leaves_no_empty_folder(tmp_path, capsys):
    import campaign_support

    out = tmp_path / "never"
    assert main(["benchmark", *campaign_support.CLI_DB, "--serial", "--campaign", "bad_design", "-o", str(out)]) == 2
    assert "not an FDD design" in capsys.readouterr().err and not out.exists()


def test_benchmark_with_chosen_designs_and_campaign(tmp_path, capsys):
    out = tmp_path / "one"
    assert main(["benchmark", *CLI_DB, "--serial", "--quiet", "--campaign", "fom_toy_sweep", "--design", "det",
                 "-o", str(out)]) == 0
    doc = json.loads((out / "fom.json").read_text())
    assert doc["campaign"] == "fom_toy_sweep" and [d["id"] for d in doc["designs"]] == ["det"]
    assert capsys.readouterr().out == ""


@pytest.mark.parametrize("args,message", [
    (["--campaign", "nope"], "no campaign 'nope'"),
    (["--design", "nope"], "no design record 'nope'"),
    (["--workers", "0"], "--workers must be at least 1"),
    (["--compare"], "--compare scores the --design ones beside the campaign's own: give --design"),
])
def test_benchmark_usage_errors(tmp_path, capsys, args, message):
    assert main(["benchmark", *CLI_DB, *args, "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_default_campaign_choice():
    cid, why = default_campaign(toy_db())
    assert cid == "fom_toy_mc" and "assessment" in why
    from fes.db import load

    with pytest.raises(UsageError, match="no assessment campaign"):
        default_campaign(load(DB_PATHS[:1]))


def test_benchmark_on_dask_gives_the_serial_figures(tmp_path, capsys):
    """--dask-local (and --scheduler, the same executor): the campaign on Dask, the same figures of merit."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    assert main(["benchmark", *CLI_DB, "--serial", "-o", str(tmp_path / "serial"), "--quiet"]) == 0
    assert main(["benchmark", *CLI_DB, "--dask-local", "2", "-o", str(tmp_path / "dask"), "--quiet"]) == 0
    serial, dask = (json.loads((tmp_path / d / "fom.json").read_text()) for d in ("serial", "dask"))

    def figures(doc):  # all but the measured time per step
        return ([(e["design"], e["missed"], e["false_alarm_runs"], e["mean_detection_time_s"])
                 for e in doc["leaderboard"]], [d["scenarios"] for d in doc["designs"]])

    assert figures(dask) == figures(serial) and dask["n_runs"] == serial["n_runs"] > 0
    assert main(["benchmark", *CLI_DB, "--serial", "--dask-local", "2", "-o", str(tmp_path / "x")]) == 2
    assert "choose one of --serial, --workers, --scheduler and --dask-local" in capsys.readouterr().err


def test_benchmark_samples_and_scenario_shorten_the_campaign(tmp_path, capsys):
    """--samples and --scenario: the campaign made shorter, scored and reported; the full campaign's folder is
    not taken for it (another campaign)."""
    out = tmp_path / "short"
    assert main(["benchmark", *CLI_DB, "--serial", "--quiet", "--samples", "2", "--scenario", "fom_bias",
                 "-o", str(out)]) == 0
    doc = json.loads((out / "fom.json").read_text())
    assert doc["campaign"] == "fom_toy_mc" and doc["n_runs"] == 3 * 1  # two samples and the nominal, one scenario
    assert main(["benchmark", *CLI_DB, "--serial", "--quiet", "--samples", "3", "--scenario", "fom_bias",
                 "-o", str(out)]) == 2
    assert "holds campaign 'fom_toy_mc' with other samples (2 there; 3 here)" in capsys.readouterr().err


def test_benchmark_says_why_it_does_not_take_a_results_file_again(tmp_path, capsys, monkeypatch):
    """It says 'reusing' only once it has: a results file of another campaign is refused naming what differs,
    as far as the file records it (the campaign, its designs, its settings, its database files), and a design
    whose file was edited since by the files the designs read."""
    import shutil

    from fdd_support import CATALOGUE, DATA, FIXTURE
    from test_fdd_design_arguments import campaign_file

    monkeypatch.chdir(tmp_path)  # the files named relative to it where they are in it
    design = tmp_path / "mine.py"
    shutil.copy(DATA / "designs.py", design)
    out = tmp_path / "rep"
    base = ["benchmark", "--db", str(CATALOGUE), "--db", str(FIXTURE), "--db", str(campaign_file(tmp_path)),
            "--campaign", "c_fixture", "--serial", "--samples", "1", "-o", str(out)]
    mine = ["--design", f"{design}:TrackingMonitor", "--compare"]
    assert main([*base, *mine]) == 0, capsys.readouterr().err
    assert "reusing" not in capsys.readouterr().err
    assert main([*base, *mine]) == 0
    err = capsys.readouterr().err
    assert f"reusing {out / 'results.h5'}, complete" in err
    design.write_text(design.read_text() + "\n# the next version\n")
    assert main([*base, *mine]) == 2
    err = capsys.readouterr().err
    assert "reusing" not in err, err
    # the file keeps each design's code hashes: the one edited is named (d_monitor's file is the same)
    assert (f"{out / 'results.h5'} holds campaign 'c_fixture' with the same designs, settings and database files, "
            "but the code or filter file of design design_trackingmonitor changed since") in err, err
    assert main([*base, "--samples", "2", *mine]) == 2
    assert "with other samples (1 there; 2 here)" in capsys.readouterr().err
    assert main(base) == 2
    assert "with other designs (d_monitor, design_trackingmonitor there; d_monitor here)" in capsys.readouterr().err
