"""The command line: fes campaign run | list | status, fes replay, and their errors (exit 2, no traceback)."""

import json
import subprocess
import sys

import pytest

from fes.cli import main
from fes.graph.io import read_simulation

from campaign_support import CLI_DB, ROOT


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "grid.h5"
    assert main(["campaign", "run", "toy_grid", "-o", str(out), "--serial", "--quiet", *CLI_DB]) == 0
    return out


def test_list(capsys):
    assert main(["campaign", "list", *CLI_DB[:4]]) == 0
    out = capsys.readouterr().out
    assert "toy_mc: 2 scenario(s) x 7 case(s) (random, seed 7, chunks of 4); designs: det, det2" in out
    assert "toy_grid: 1 scenario(s) x 13 case(s) (grid fault.size=3 fault.onset=2" in out
    assert main(["campaign", "list", "--json", *CLI_DB[:4]]) == 0
    items = {c["id"]: c for c in json.loads(capsys.readouterr().out)}
    assert items["toy_lhs"]["sampling"] == "lhs" and items["toy_lhs"]["cases"] == 10


def test_run_prints_a_summary_and_status_reads_it(results, capsys, tmp_path):
    out = tmp_path / "r.h5"
    assert main(["campaign", "run", "toy_lhs", "-o", str(out), "--serial", *CLI_DB]) == 0
    assert "10 runs (10 ok) in " in capsys.readouterr().out
    assert main(["campaign", "status", str(results)]) == 0
    assert "campaign toy_grid, complete: 13 runs in 3 chunks (13 ok)" in capsys.readouterr().out
    assert main(["campaign", "status", "--json", str(results)]) == 0
    st = json.loads(capsys.readouterr().out)
    assert st["complete"] and st["counts"] == {"ok": 13}


def test_run_names_the_designs_that_failed(capsys, tmp_path):
    assert main(["campaign", "run", "toy_faults", "-o", str(tmp_path / "f.h5"), "--serial", *CLI_DB]) == 0
    captured = capsys.readouterr()
    assert "runs (" in captured.out and "failed in" not in captured.out  # the summary on stdout, the failures apart
    err = captured.err
    assert ("fes campaign run: design det_fail failed in 9 of its 9 runs (not scored); the first: design 'det_fail' "
            "failed") in err
    assert "design det_nan failed in 1 of its 9 runs" in err and "design det failed" not in err
    # --strict: the same results, exit 1 (here the complete file taken again), saying why
    assert main(["campaign", "run", "toy_faults", "-o", str(tmp_path / "f.h5"), "--serial", "--resume", "--quiet",
                 "--strict", *CLI_DB]) == 1
    assert capsys.readouterr().err == ("fes campaign run: --strict: 4 run(s) diverged; design det_fail failed in 9 "
                                       "run(s); design det_nan failed in 1 run(s)\n")
    assert main(["campaign", "run", "toy_lhs", "-o", str(tmp_path / "ok.h5"), "--serial", "--quiet", "--strict",
                 *CLI_DB]) == 0


def test_replay_shows_the_run_and_writes_its_traces(results, capsys, tmp_path):
    sim = tmp_path / "run5.h5"
    assert main(["replay", str(results), "5", "-o", str(sim), *CLI_DB]) == 0
    out = capsys.readouterr().out
    assert out.startswith("run 5: scenario toy_fault, case 5, designs: det; status ok")
    assert out.count("= stored") == 5  # plant.y, sensor.y, det.residuals, det.alarms, and the alarm events
    f = read_simulation(sim)
    assert set(f.signal_names) == {"plant.y", "sensor.y", "det.residuals", "det.alarms"}
    assert f.signal("plant.y").shape == (1, 41)


@pytest.mark.parametrize("argv, message", [
    (["campaign", "run", "nope", "-o", "{tmp}/x.h5", "--serial"], "no campaign 'nope' in the database; campaigns:"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/x.h5", "--workers", "0"], "--workers must be at least 1"),
    (["campaign", "run", "toy_grid", "-o", "{results}", "--serial"], "exists; pass --resume"),
    (["campaign", "run", "bad_design", "-o", "{tmp}/x.h5", "--serial"],
     "design 'plant' is a 'toy.plant' block, not an FDD design"),
    (["campaign", "run", "bad_log", "-o", "{tmp}/x.h5", "--serial"],
     "log pattern 'nope.*' matches no signal of any of its scenarios (toy_base)"),
    (["campaign", "run", "bad_grid", "-o", "{tmp}/x.h5", "--serial"],
     "grid dimension 'fault.size' is not an uncertain dimension of scenario 'toy_base'; its dimensions are: "
     "cmd.amplitude, plant.tau"),
    (["campaign", "status", "{tmp}/none.h5"], "neither a results file nor a campaign in progress"),
    (["replay", "{results}", "99"], "no run 99; run ids go from 0 to 12"),
    (["replay", "{results}", "-1"], "RUN_ID must be a run id"),
    (["replay", "{tmp}/none.h5", "0"], "no such file"),
    (["replay", "{tmp}", "0"], "a folder, not a results file"),
    # nothing a campaign computed is replaced: its results file is not an output of anything else
    (["replay", "{results}", "5", "-o", "{results}"], "holds a campaign's results"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}", "--serial"], "is a folder; give the name of a file"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/x.png", "--serial"], "give a name ending in .h5 or .hdf5"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/x.h5", "--serial", "--bus", "bus"],
     "--bus names the bus a --design class reads: give --design, or leave --bus out"),
    (["replay", "{results}", "5", "-o", "{tmp}/r.png"], "give a name ending in .h5 or .hdf5"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/sim.h5", "--serial", "--resume"],
     "exists and is not a campaign's results (its format is 'fes-simulation')"),
    (["campaign", "run", "toy_lhs", "-o", "{results}/x.h5", "--serial"], "cannot make its folder"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/x.h5", "--max-attempts", "0"], "--max-attempts must be at least 1"),
    (["campaign", "run", "toy_lhs", "-o", "{tmp}/x.h5", "--serial", "--plugin", "{tmp}/broken.py"],
     "importing it raised SyntaxError: '(' was never closed (broken.py, line 2)"),
])
def test_user_mistakes_exit_2_with_a_message(argv, message, results, tmp_path, capsys):
    import h5py

    (tmp_path / "broken.py").write_text("import numpy\nx = (\n")
    with h5py.File(tmp_path / "sim.h5", "w") as f:
        f.attrs["format"] = "fes-simulation"
    before = results.read_bytes()
    argv = [a.format(tmp=tmp_path, results=results) for a in argv]
    if argv[0] == "campaign" and argv[1] == "run" or argv[0] == "replay":
        argv += CLI_DB
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert results.read_bytes() == before


@pytest.mark.parametrize("address, message", [
    ("tcp://host:99999", "port 99999 is not between 1 and 65535"),
    ("tcp://host:0", "port 0 is not between 1 and 65535"),
    ("tcp://host:abc", "'host:abc' is not HOST:PORT with a whole port number"),
    ("tcp://:8786", "no host"),
    ("htp://host:8786", "unknown scheme 'htp'"),
])
def test_a_scheduler_address_that_cannot_be_is_refused_before_connecting(address, message, tmp_path, capsys):
    """Said at once: a port out of range is not a scheduler that is slow to answer (the client would wait for
    its timeout, then say it could not connect)."""
    pytest.importorskip("distributed")
    argv = ["campaign", "run", "toy_lhs", "-o", str(tmp_path / "x.h5"), "--scheduler", address, *CLI_DB]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "expected SCHEME://HOST:PORT" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_a_damaged_results_file_is_refused_without_a_traceback(results, tmp_path, capsys):
    """A results file damaged inside (not only cut short) gives a message and exit 2 wherever it is read."""
    damaged = tmp_path / "damaged.h5"
    data = bytearray(results.read_bytes())
    middle = len(data) // 2
    data[middle:middle + len(data) // 4] = bytes(len(data) // 4)
    damaged.write_bytes(bytes(data))
    for argv in (["campaign", "status", str(damaged)], ["fom", str(damaged)], ["replay", str(damaged), "3", *CLI_DB]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert "damaged" in err or "cannot be read" in err, (argv, err)


@pytest.mark.parametrize("change, message", [
    (lambda f: f.__delitem__("runs"), "lacks the group(s) runs"),
    (lambda f: f.attrs.__setitem__("format_version", "99"), "results of format version '99', which this FES does "
                                                             "not read (it reads 1)"),
])
def test_a_results_file_of_missing_groups_or_another_format_is_refused(change, message, results, tmp_path, capsys):
    """Whole HDF5, but not what this FES reads: every reader of results says so (exit 2), none reads it wrong."""
    import shutil

    import h5py

    odd = tmp_path / "odd.h5"
    shutil.copy(results, odd)
    with h5py.File(odd, "r+") as f:
        change(f)
    for argv in (["campaign", "status", str(odd)], ["fom", str(odd)], ["replay", str(odd), "3", *CLI_DB]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, (argv, err)


def test_status_of_a_campaign_in_progress_says_how_to_complete_it(tmp_path, capsys):
    """The command it suggests names the databases and plugins the campaign was started with."""
    from fes.campaign.store import _resume_command

    plan = {"campaign": {"id": "toy_mc"}, "provenance": {"database_paths": ["/d/a.xml", "/d/my db.xml"],
                                                         "plugins": ["/p/blocks.py"]}}
    line = _resume_command(plan, tmp_path / "r.h5")
    assert line == (f"fes campaign run toy_mc --db /d/a.xml --db '/d/my db.xml' --plugin /p/blocks.py "
                    f"-o {tmp_path / 'r.h5'} --resume")
    # one started with --samples and --scenario is completed by the same campaign, not the record's
    from dataclasses import replace

    from fes.campaign.spec import CampaignSpec
    from fes.db import load

    spec = CampaignSpec.from_db(load(None), "benchmark")
    shorter = replace(spec, samples=3, scenarios=(spec.scenarios[2], spec.scenarios[4]))
    assert _resume_command({"campaign": shorter.as_dict(), "provenance": {}}, tmp_path / "r.h5") == (
        f"fes campaign run benchmark --samples 3 --scenario {spec.scenarios[2]} --scenario {spec.scenarios[4]} "
        f"-o {tmp_path / 'r.h5'} --resume")
    assert _resume_command({"campaign": spec.as_dict(), "provenance": {}}, tmp_path / "r.h5") == (
        f"fes campaign run benchmark -o {tmp_path / 'r.h5'} --resume")


def test_not_a_results_file(tmp_path, capsys):
    bogus = tmp_path / "bogus.h5"
    bogus.write_bytes(b"not hdf5")
    assert main(["campaign", "status", str(bogus)]) == 2
    assert "cannot be read as HDF5" in capsys.readouterr().err


def test_dask_is_imported_only_when_asked():
    code = ("import sys, fes.cli, fes.campaign.runner, fes.campaign.executors; fes.cli.build_parser(); "
            "print(any(m == 'distributed' or m.startswith('distributed.') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_plugin_changed_since_this_process_imported_it_is_refused(tmp_path):
    """A long-lived process (a Dask worker) keeps the blocks a plugin registered; an edited plugin is refused
    rather than silently run with its old code."""
    from fes.plugins import import_plugins
    from fes.errors import FesError

    plugin = tmp_path / "counter.py"
    plugin.write_text("VALUE = 1\n")
    import_plugins([str(plugin)])
    import_plugins([str(plugin)])  # the same file again: nothing to do
    plugin.write_text("VALUE = 2\n")
    with pytest.raises(FesError, match="has changed since this process imported it"):
        import_plugins([str(plugin)])


def test_paths_are_made_absolute_for_a_scheduler_s_workers(tmp_path, monkeypatch):
    import argparse

    from fes.campaign.cli import absolute_paths_for_scheduler

    monkeypatch.chdir(tmp_path)
    tmp_path = tmp_path.resolve()
    args = argparse.Namespace(db=["mine.xml"], plugin=["blocks.py", "my_package.blocks"],
                              design=["my_monitor.py:JamMonitor", "hinf_global", "pkg.mod:Cls"])
    absolute_paths_for_scheduler(args)
    assert args.db == [str(tmp_path / "mine.xml")]
    assert args.plugin == [str(tmp_path / "blocks.py"), "my_package.blocks"]
    assert args.design == [f"{tmp_path / 'my_monitor.py'}:JamMonitor", "hinf_global", "pkg.mod:Cls"]


def test_an_interruption_before_any_chunk_finished_says_none_is_kept(tmp_path, capsys):
    from fes.campaign.cli import stopped

    parts = tmp_path / "r.h5.parts"
    parts.mkdir()
    (parts / "plan.json").write_text("{}")
    assert stopped("fes campaign run", KeyboardInterrupt(), parts, "run it again with --resume") == 130
    assert capsys.readouterr().err == ("fes campaign run: interrupted; no chunk had finished, so none is kept; run it "
                                       "again with --resume\n")
    (parts / "chunk-000000.h5").write_bytes(b"")
    stopped("fes campaign run", KeyboardInterrupt(), parts, "run it again with --resume")
    assert f"the finished chunks are kept in {parts}" in capsys.readouterr().err


def test_a_plugin_block_s_code_is_part_of_the_campaign_s_fingerprint(tmp_path):
    """Results of a campaign are not taken again (--resume, fes benchmark's reuse) once the code of a plugin
    block it flies has changed: the fingerprint hashes the files of the block classes FES does not ship (the
    plugin's module and those it imported beside it), as it hashes a design's."""
    from types import SimpleNamespace

    import numpy as np

    from fes.campaign.runner import _plugin_hashes
    from fes.plugins import import_plugins
    from fes.files import digest
    from fes.graph.block import BlockContext, Params, block_class

    (tmp_path / "gain_table.py").write_text("GAIN = 2.0\n")
    plugin = tmp_path / "fingerprinted.py"
    plugin.write_text("from fes.graph.block import Block, register_block\nfrom gain_table import GAIN\n\n\n"
                      "@register_block\nclass Doubled(Block):\n    type_name = 'test.fingerprinted'\n")
    import_plugins([str(plugin)])
    blocks = {"b": block_class("test.fingerprinted")(Params(), BlockContext("b", 1, 0.01)),
              "c": block_class("source.constant")(Params({"value": np.zeros(1)}), BlockContext("c", 1, 0.01))}
    # FES's own blocks are the installed version's, which the provenance names: not hashed
    assert _plugin_hashes([SimpleNamespace(blocks=blocks)]) == {
        "test.fingerprinted": [digest(plugin), digest(tmp_path / "gain_table.py")]}


def test_simulate_takes_the_plugins_a_campaign_takes(tmp_path):
    """A maintainer's new block flies with fes simulate --plugin (in a fresh process, which has no block of the
    plugin's yet); without it, the message says what is missing."""
    run = lambda *argv: subprocess.run([sys.executable, "-c", "import sys; from fes.cli import main; "  # noqa: E731
                                        "sys.exit(main(sys.argv[1:]))", *argv], capture_output=True, text=True)
    db = [a for a in CLI_DB if a != "--plugin" and not a.endswith(".py")]
    bare = run("simulate", "toy_base", *db, "-o", str(tmp_path / "bare.h5"), "--quiet")
    assert bare.returncode == 2 and "for which no block is registered" in bare.stderr, bare.stderr
    assert "a type a plugin implements? (--plugin FILE.py)" in bare.stderr and "Traceback" not in bare.stderr
    flown = run("simulate", "toy_base", *CLI_DB, "-o", str(tmp_path / "toy.h5"), "--quiet")
    assert flown.returncode == 0, flown.stderr
    assert read_simulation(tmp_path / "toy.h5").signal("plant.y").shape == (1, 41)


def test_samples_and_scenario_make_a_shorter_campaign_that_resume_holds_to(tmp_path, capsys):
    """--samples N and --scenario ID (repeatable) shorten the campaign as replace(spec, samples=...,
    scenarios=...) does: another campaign, which --resume does not complete from the record's nor from one of
    other --samples (a finished file and a parts folder alike)."""
    import h5py

    from fes.campaign.runner import plan_campaign, provenance
    from fes.campaign.executors import SerialExecutor
    from fes.campaign.store import PartsFolder, parts_dir

    from campaign_support import spec, toy_db

    out = tmp_path / "short.h5"
    base = ["campaign", "run", "toy_mc", "--serial", *CLI_DB]
    assert main([*base, "--samples", "2", "--scenario", "toy_fault", "-o", str(out)]) == 0
    assert "3 runs (3 ok)" in capsys.readouterr().out  # one scenario, two samples and the nominal run
    with h5py.File(out, "r") as f:
        assert sorted(f["scenarios"]) == ["toy_fault"]
    assert main([*base, "--samples", "2", "--scenario", "toy_fault", "-o", str(out), "--resume"]) == 0
    assert "already complete (3 runs" in capsys.readouterr().out
    for other, what in ((["--samples", "3", "--scenario", "toy_fault"], "other samples (2 there; 3 here)"),
                        (["--samples", "2"], "other scenarios (toy_fault there; toy_base, toy_fault here)"),
                        ([], "other samples (2 there; 6 here), other scenarios")):
        assert main([*base, *other, "-o", str(out), "--resume"]) == 2, other
        err = capsys.readouterr().err
        assert "holds the results of a campaign with other settings" in err and "Traceback" not in err, other
        assert f"(it holds campaign 'toy_mc' with {what}" in err, err
    # a campaign in progress (its plan in the parts folder) of --samples 2: not completed with --samples 3
    held = tmp_path / "held.h5"
    plan = plan_campaign(toy_db(), spec("toy_mc", samples=2))
    PartsFolder(parts_dir(held)).create(plan.to_json(provenance(toy_db(), SerialExecutor(), [], None)))
    assert main([*base, "--samples", "3", "-o", str(held), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "holds a campaign run with other settings" in err
    assert "(it holds campaign 'toy_mc' with other samples (2 there; 3 here))" in err, err


@pytest.mark.parametrize("args, message", [
    (["--scenario", "nope"], "--scenario 'nope': not a scenario of campaign 'toy_mc'; its scenarios: toy_base, "
                             "toy_fault"),
    (["--scenario", "toy_fault", "--scenario", "toy_lhs", "--scenario", "x"],
     "--scenario 'toy_lhs', 'x': not scenarios of campaign 'toy_mc'; its scenarios: toy_base, toy_fault"),
    (["--samples", "0"], "--samples must be at least 1, got 0"),
])
def test_samples_and_scenario_refusals(args, message, tmp_path, capsys):
    for command in (["campaign", "run", "toy_mc", "-o", str(tmp_path / "x.h5")],
                    ["benchmark", "--campaign", "toy_mc", "-o", str(tmp_path / "rep")]):
        assert main([*command, "--serial", *args, *CLI_DB]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err
        assert not list(tmp_path.iterdir())


def test_status_takes_the_parts_folder_of_a_campaign_in_progress(tmp_path, capsys):
    """As its help says: RESULTS or RESULTS.parts/ (what a user sees beside the results during a run)."""
    from fes.campaign.executors import SerialExecutor
    from fes.campaign.runner import plan_campaign, provenance
    from fes.campaign.store import PartsFolder, parts_dir

    from campaign_support import spec, toy_db

    held = tmp_path / "res.h5"
    plan = plan_campaign(toy_db(), spec("toy_mc"))
    PartsFolder(parts_dir(held)).create(plan.to_json(provenance(toy_db(), SerialExecutor(), [], None)))
    outs = []
    for given in (str(held), str(parts_dir(held)), str(parts_dir(held)) + "/"):
        assert main(["campaign", "status", given]) == 0, given
        outs.append(capsys.readouterr().out)
    assert f"{held}: campaign toy_mc, in progress: 0 of 4 chunks done" in outs[0]
    assert outs[1] == outs[2] == outs[0]
