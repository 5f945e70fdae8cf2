"""Running campaigns: the same results on every executor, the results file, replay, design groups, resume."""

import json
import logging
import os
import tempfile

import h5py
import numpy as np
import pytest

from fes import kernels
from fes.campaign.executors import DaskExecutor, ProcessExecutor, SerialExecutor
from fes.campaign.replay import replay
from fes.campaign.store import ResultsFile, parts_dir, status_summary
from fes.errors import UsageError

from campaign_support import PLUGIN, assert_same_results, run, spec


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial") / "results.h5"
    run("toy_mc", out)
    return out


def test_serial_and_processes_give_bit_identical_results(serial, tmp_path):
    procs = tmp_path / "processes.h5"
    summary = run("toy_mc", procs, executor=ProcessExecutor(2))
    assert summary.counts == {"ok": 14}
    assert_same_results(serial, procs)
    with h5py.File(procs) as f:
        assert json.loads(f["provenance"].attrs["executor"]) == {"executor": "processes", "workers": 2}


def test_dask_gives_the_serial_results_bit_for_bit(serial, tmp_path):
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    dask = tmp_path / "dask.h5"
    run("toy_mc", dask, executor=DaskExecutor(local_workers=2))
    assert_same_results(serial, dask)


def test_results_file_opens_with_h5py_alone(serial):
    with h5py.File(serial) as f:
        assert f.attrs["format"] == "fes-results" and f.attrs["complete"]
        runs = {k: f["runs"][k][()] for k in f["runs"]}
        n = f.attrs["n_runs"]
        assert n == 14 and all(len(v) == n for v in runs.values())
        assert list(f["runs"]["scenario"].asstr()[:2]) == ["toy_base", "toy_base"]
        assert set(f["runs"]["status"].asstr()[()]) == {"ok"}
        g = f["scenarios/toy_fault"]
        t = g["time"][()]
        assert np.allclose(t, np.arange(41) * 0.05)  # 2 s at 0.01 s, every 5th step
        y = g["traces/plant.y"]
        assert y.shape == (7, 41) and y.dtype == np.float32 and y.attrs["unit"] == "1"
        assert g["traces/det.alarms"].shape == (7, 41, 2)
        assert list(g["dimensions"].asstr()[()]) == ["cmd.amplitude", "fault.onset", "fault.size", "plant.tau"]
        # the sampled values follow the unit points through the uniform laws of the database
        u = g["unit_points"][()]
        assert np.all(np.isnan(u[0]))  # the nominal run
        assert np.allclose(g["parameters/fault.onset"][1:], 0.5 + u[1:, 1])
        assert np.allclose(g["parameters/plant.tau"][1:], 0.2 + 0.2 * u[1:, 3])
        assert g["parameters/fault.onset"][0] == 1.0
        designs = f["designs"]
        assert list(designs["id"].asstr()[()]) == ["det", "det2"]
        assert json.loads(designs["alarm_names"].asstr()[0]) == ["bias.plant", "any"]
        assert designs["version"].asstr()[0] == "1.2" and not designs["closed_loop"][0]
        assert json.loads(designs["cost"].asstr()[0]) == {"inputs": 2, "outputs": 3, "states": 1}
        prov = f["provenance"].attrs
        assert prov["fes_version"] and len(prov["database_hash"]) == 64 and prov["seed"] == 7
        assert json.loads(prov["campaign_record"])["id"] == "toy_mc"
        assert "numpy" in json.loads(prov["packages"])
        assert f.attrs["masking_time"] == pytest.approx(0.2)


def test_events_are_the_edges_of_the_alarms_at_the_design_rate(tmp_path):
    out = tmp_path / "full_rate.h5"
    run(spec("toy_mc", decimation=1), out)
    res = ResultsFile(out)
    ev = res.events
    assert len(ev["run"]) > 0
    for run_id in range(res.n_runs):
        for d, design in enumerate(res.designs["id"]):
            t, a = res.trace(run_id, f"{design}.alarms")
            on = a > 0.5
            prev = np.vstack([np.zeros((1, on.shape[1]), bool), on[:-1]])
            for k in range(on.shape[1]):
                sel = (ev["run"] == run_id) & (ev["design"] == d) & (ev["alarm"] == k)
                assert np.array_equal(ev["time"][sel & (ev["edge"] == 1)], t[on[:, k] & ~prev[:, k]])
                assert np.array_equal(ev["time"][sel & (ev["edge"] == -1)], t[~on[:, k] & prev[:, k]])
    # det2 samples every 0.05 s: its edges fall on its own sample hits
    t2 = ev["time"][ev["design"] == 1]
    assert np.allclose(np.round(t2 / 0.05), t2 / 0.05)


def test_replayed_run_equals_its_stored_traces(serial):
    for run_id in (0, 5, 7, 12):  # nominal and sampled runs of both scenarios
        r = replay(serial, run_id, plugins=[PLUGIN])
        assert r.differences() and all(v == 0.0 for v in r.differences().values())
        assert r.events_match and r.matches
        assert r.result.status == ["ok"]


def test_a_closed_loop_design_gets_its_own_simulation_of_the_same_cases(tmp_path, capsys):
    out = tmp_path / "cl.h5"
    run("toy_cl", out)
    # the toy's scenarios read nothing of det_cl: said before it flies, as its runs are the passive ones
    assert ("fes campaign: design 'det_cl' declares closed_loop, but no block of toy_fault reads its outputs"
            in capsys.readouterr().err)
    res = ResultsFile(out)
    runs = res.runs
    assert res.n_runs == 10  # 5 cases x (passive group, closed-loop group)
    assert list(runs["designs"]) == ["det"] * 5 + ["det_cl"] * 5
    assert np.array_equal(runs["case"][:5], runs["case"][5:])
    closed = dict(zip(res.designs["id"], res.designs["closed_loop"]))
    assert closed == {"det": False, "det_cl": True}
    for a, b in zip(range(5), range(5, 10)):
        for sig in ("plant.y", "sensor.y"):  # same uncertainties and noise in both simulations
            assert np.array_equal(res.trace(a, sig)[1], res.trace(b, sig)[1])
        assert res.parameters(a) == pytest.approx(res.parameters(b))
    assert set(res.events["run"][res.events["design"] == 1]) <= set(range(5, 10))


def test_existing_output_needs_resume_and_a_complete_one_is_left_alone(serial, tmp_path):
    with pytest.raises(UsageError, match="exists; pass --resume"):
        run("toy_mc", serial)
    before = serial.stat().st_mtime_ns
    summary = run("toy_mc", serial, resume=True)
    assert summary.already_complete and summary.counts == {"ok": 14}
    assert serial.stat().st_mtime_ns == before
    with pytest.raises(UsageError, match="other settings"):
        run(spec("toy_mc", seed=8), serial, resume=True)


class _Interrupting(SerialExecutor):
    """A serial executor that is interrupted (as by Ctrl-C) after ``n`` chunks."""

    def __init__(self, n):
        self.n = n

    def map(self, tasks):
        for i, result in enumerate(super().map(tasks)):
            if i == self.n:
                raise KeyboardInterrupt
            yield result


def test_interrupted_campaign_resumes_to_the_same_results(serial, tmp_path):
    out = tmp_path / "resumed.h5"
    with pytest.raises(KeyboardInterrupt):
        run("toy_mc", out, executor=_Interrupting(3))
    assert not out.exists() and parts_dir(out).is_dir()
    st = status_summary(out)
    # per scenario: the nominal run with the first 4 samples, then 2 samples
    assert not st["complete"] and st["chunks_done"] == 3 and st["n_chunks"] == 4
    assert st["counts"]["ok"] == (1 + 4) + 2 + (1 + 4) and st["counts"]["pending"] == 2
    with pytest.raises(UsageError, match="holds a campaign run with other settings"):
        run(spec("toy_mc", samples=5), out, resume=True)
    with pytest.raises(UsageError, match="exists; pass --resume"):
        run("toy_mc", out)
    assert st["driver_pid"] is None and st["damaged_chunks"] == []  # interrupted: nothing runs it
    shard = sorted(parts_dir(out).glob("chunk-*.h5"))[0]
    good = shard.read_bytes()
    shard.write_bytes(good[:5000])  # a damaged shard is not done (its runs pending), and is named
    damaged = status_summary(out)
    assert damaged["damaged_chunks"] == [int(shard.stem.split("-")[1])] and damaged["chunks_done"] == 2
    lost = st["counts"]["ok"] - damaged["counts"]["ok"]
    assert lost > 0 and damaged["counts"]["pending"] == st["counts"]["pending"] + lost
    shard.write_bytes(good)
    summary = run("toy_mc", out, resume=True)
    assert summary.chunks_resumed == 3 and summary.chunks_run == 1
    assert not parts_dir(out).exists()
    assert_same_results(serial, out)
    assert status_summary(out)["complete"]


def _sessions(path):
    with h5py.File(path) as f:
        prov = f["provenance"].attrs
        return json.loads(prov["executor"]), prov["created"], json.loads(prov["sessions"])


def test_a_resumed_campaign_records_each_session_of_its_driver(serial, tmp_path):
    """Interrupted on one executor, resumed on another: /provenance keeps the first session's executor and
    time as they were, and its ``sessions`` lists both, each with its executor, start and what it finished."""
    out = tmp_path / "resumed.h5"
    with pytest.raises(KeyboardInterrupt):
        run("toy_mc", out, executor=_Interrupting(3))
    manifest = json.loads((parts_dir(out) / "manifest.json").read_text())
    assert [x["executor"] for x in manifest["sessions"]] == [{"executor": "serial", "workers": 1}]
    (parts_dir(out) / "manifest.json").write_text(json.dumps({**manifest, "chunks": {}}))  # as if killed early
    run("toy_mc", out, executor=ProcessExecutor(2), resume=True)
    executor, created, sessions = _sessions(out)
    assert executor == {"executor": "serial", "workers": 1}
    assert [x["executor"] for x in sessions] == [{"executor": "serial", "workers": 1},
                                                 {"executor": "processes", "workers": 2}]
    assert sessions[0]["started"] <= created <= sessions[1]["started"]
    # per scenario: the nominal run with the first 4 samples, then 2 samples (chunks 0, 1, 2 before the stop)
    assert [(x["chunks_completed"], x["runs_completed"]) for x in sessions] == [(3, 12), (1, 2)]
    assert all(x["host"] for x in sessions)
    _, _, one = _sessions(serial)  # a campaign run at one go: one session, all of it
    assert [(x["executor"]["executor"], x["chunks_completed"], x["runs_completed"]) for x in one] == \
        [("serial", 4, 14)]
    # the figures of merit carry them, and the report's provenance says what ran each part
    from fes.fom import assess
    from fes.report.tables import sessions_statement

    prov = assess(out).document["provenance"]
    assert [x["runs_completed"] for x in prov["sessions"]] == [12, 2]
    said = sessions_statement(prov)
    assert said.startswith("first: serial (1 worker) from ") and ", 3 chunks, 12 runs; resume 1: processes " \
        "(2 workers) from " in said and said.endswith(", 1 chunk, 2 runs")
    assert sessions_statement(assess(serial).document["provenance"]) == "serial (1 worker)"


def test_a_damaged_plan_is_written_again_and_the_finished_chunks_kept(serial, tmp_path, capsys):
    """plan.json damaged (or gone) while the shards are whole: status says how to go on, --resume writes the plan
    again from the campaign, keeps the chunks its shards hold and gives the same results; shards of another
    campaign's are not taken for this one's."""
    from fes.errors import FesError

    out = tmp_path / "replanned.h5"
    with pytest.raises(KeyboardInterrupt):
        run("toy_mc", out, executor=_Interrupting(3))
    plan = parts_dir(out) / "plan.json"
    plan.write_text(plan.read_text()[:200])
    with pytest.raises(FesError, match=r"plan.json: cannot be read .*`fes campaign run toy_mc -o .*replanned.h5 "
                                       r"--resume`.*keeps the finished chunks"):
        status_summary(out)
    other = tmp_path / "other.h5"
    with pytest.raises(KeyboardInterrupt):
        run(spec("toy_mc", samples=5), other, executor=_Interrupting(1))
    (parts_dir(other) / "plan.json").unlink()
    with pytest.raises(UsageError, match=r"holds 1 shard\(s\) of another campaign"):
        run("toy_mc", other, resume=True)
    assert len(list(parts_dir(other).glob("chunk-*.h5"))) == 1  # left as it was
    capsys.readouterr()
    summary = run("toy_mc", out, resume=True)
    assert "could not be read; written again from campaign 'toy_mc', whose 3 finished chunk(s) are kept" in \
        capsys.readouterr().err
    assert summary.chunks_resumed == 3 and summary.chunks_run == 1
    assert_same_results(serial, out)
    # the sessions were kept in the manifest: the plan written again does not make the first one this one's
    assert [(x["executor"]["executor"], x["chunks_completed"]) for x in _sessions(out)[2]] == [("serial", 3),
                                                                                             ("serial", 1)]


def test_resuming_into_the_results_of_another_campaign_names_it(serial, tmp_path, capsys):
    """A complete results file of other settings given to --resume is refused naming the campaign it holds and
    left as it was; a --resume that finds nothing to resume says so and runs the whole campaign."""
    import hashlib

    from campaign_support import CLI_DB
    from fes.cli import main

    out = tmp_path / "other.h5"
    run("toy_mc", out)
    digest = hashlib.sha256(out.read_bytes()).hexdigest()
    with pytest.raises(UsageError, match=r"other settings.*\(campaign 'toy_mc'\); choose another name"):
        run(spec("toy_mc", samples=5), out, resume=True)
    assert hashlib.sha256(out.read_bytes()).hexdigest() == digest
    fresh = tmp_path / "fresh.h5"
    assert main(["campaign", "run", "toy_mc", *CLI_DB, "-o", str(fresh), "--resume", "--serial", "--quiet"]) == 0
    assert f"nothing to resume at {fresh}" in capsys.readouterr().err
    assert_same_results(serial, fresh)


def test_a_second_driver_of_the_same_campaign_is_refused(serial, tmp_path):
    """While a driver runs a campaign (here this process, holding its file), another fes campaign run on the
    same results is refused before it plans (it would take the first's writes in progress for strays, or merge
    under it), and status says the campaign is running, not interrupted; nothing of the first is touched."""
    import os

    from fes.campaign.store import driving

    out = tmp_path / "held.h5"
    with pytest.raises(KeyboardInterrupt):
        run("toy_mc", out, executor=_Interrupting(2))
    before = sorted(p.name for p in parts_dir(out).iterdir())
    with driving(out):
        with pytest.raises(UsageError, match=f"another fes campaign run is running this campaign .process {os.getpid()}"):
            run("toy_mc", out, resume=True)
        assert status_summary(out)["driver_pid"] == os.getpid()
        assert sorted(p.name for p in parts_dir(out).iterdir()) == before
    assert status_summary(out)["driver_pid"] is None  # let go with the driver
    run("toy_mc", out, resume=True)
    assert_same_results(serial, out)
    assert not any(p.name.endswith(".lock") for p in tmp_path.iterdir())


def test_workers_run_with_blas_threads_pinned_to_one(tmp_path, monkeypatch):
    import os

    from fes.campaign.executors import THREAD_VARIABLES

    probe = tmp_path / "probe_env.py"
    probe.write_text("import os, pathlib, numpy\n"
                     "out = pathlib.Path(os.environ['FES_TEST_ENV_DIR']) / f'{os.getpid()}.json'\n"
                     "out.write_text(__import__('json').dumps({k: os.environ.get(k) for k in "
                     f"{list(THREAD_VARIABLES)!r}}}))\n")
    monkeypatch.setenv("FES_TEST_ENV_DIR", str(tmp_path))
    before = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    from fes.campaign.runner import run_campaign

    from campaign_support import toy_db

    run_campaign(toy_db(), "toy_lhs", tmp_path / "r.h5", executor=ProcessExecutor(2), progress=False,
                 plugins=[PLUGIN, str(probe)])
    seen = [json.loads(p.read_text()) for p in tmp_path.glob("*.json") if int(p.stem) != os.getpid()]
    assert len(seen) == 2  # each worker imported the probe once
    for env in seen:
        assert env == {k: "1" for k in THREAD_VARIABLES}
    assert {k: os.environ.get(k) for k in THREAD_VARIABLES} == before  # the driver's own are left alone


def test_two_campaigns_on_one_scheduler_keep_their_own_databases(serial, tmp_path):
    """A scheduler serving two drivers: each campaign's chunks run with its own database. A second campaign
    starts on the same workers after the first one's first chunk (its command at 0.7 Hz, not 0.5)."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from distributed import LocalCluster

    from fes.campaign.executors import WorkerPayload
    from fes.db import load

    from campaign_support import DATA, DB_PATHS

    other_xml = tmp_path / "toy.xml"
    other_xml.write_text((DATA / "toy.xml").read_text().replace('value="0.5" unit="Hz"', 'value="0.7" unit="Hz"'))

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        other = DaskExecutor(scheduler=cluster.scheduler_address)

        class Interleaved(DaskExecutor):
            def map(self, tasks):
                results = super().map(tasks)
                yield next(results)
                other.start(WorkerPayload(load([DB_PATHS[0], str(other_xml)]), (PLUGIN,)))
                yield from results

        out = tmp_path / "shared.h5"
        try:
            run("toy_mc", out, executor=Interleaved(scheduler=cluster.scheduler_address))
        finally:
            other.close()
    assert_same_results(serial, out)


def test_a_campaign_left_without_workers_says_so_and_goes_on_when_one_joins(serial, tmp_path, capsys):
    """Every worker gone after the first chunk: the driver says that it waits (it would be silent otherwise),
    and that a worker is back; the campaign then completes to the same results."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    import time

    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:

        class Deserted(DaskExecutor):
            WATCH_S = 0.1

            def map(self, tasks):
                results = super().map(tasks)
                yield next(results)
                cluster.scale(0)
                deadline = time.monotonic() + 60
                while self._joined() and time.monotonic() < deadline:
                    time.sleep(0.1)
                time.sleep(1.0)  # some looks of the watch with no worker
                cluster.scale(1)
                yield from results

        out = tmp_path / "deserted.h5"
        run("toy_mc", out, executor=Deserted(scheduler=cluster.scheduler_address))
    err = capsys.readouterr().err
    assert f"no worker is left on the Dask scheduler at {cluster.scheduler_address}" in err
    assert "1 worker(s) on the Dask scheduler" in err and err.count("no worker is left") == 1
    assert_same_results(serial, out)


def test_a_lost_scheduler_stops_the_campaign_with_its_chunks_kept(serial, tmp_path):
    """The scheduler gone after the first chunk: a ClusterError (exit 1 on the command line) and no log line of
    Dask's client besides, no chunk recorded as failed, and --resume on another cluster completes the campaign
    to the same results."""
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from distributed import LocalCluster

    from fes.campaign.executors import ClusterError

    cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0")

    class Lost(DaskExecutor):
        def map(self, tasks):
            results = super().map(tasks)
            yield next(results)
            cluster.close()
            yield from results

    class Kept(logging.Handler):  # what Dask's client would print of it (its logger writes to stderr)
        def emit(self, record):
            said.append(record.getMessage())

    said, kept = [], Kept(logging.ERROR)
    client_log = logging.getLogger("distributed.client")
    level = client_log.level
    client_log.addHandler(kept)
    out = tmp_path / "lost.h5"
    try:
        with pytest.raises(ClusterError, match="the Dask cluster stopped serving the campaign"):
            run("toy_mc", out, executor=Lost(scheduler=cluster.scheduler_address))
    finally:
        client_log.removeHandler(kept)
    assert said == []  # the campaign's own message says it once
    assert client_log.level == level  # and the client's logging is as it was
    shards = sorted(parts_dir(out).glob("chunk-*.h5"))
    assert len(shards) == 1 and not out.exists()
    summary = run("toy_mc", out, executor=SerialExecutor(), resume=True)
    assert summary.counts == {"ok": 14}
    assert_same_results(serial, out)


@pytest.mark.skipif(not kernels.enabled(), reason="the compiled kernels are not in use: nothing to warm")
def test_each_dask_worker_flies_a_share_of_the_warm_up():
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from fes.campaign.executors import WorkerPayload
    from fes.campaign.runner import plan_campaign, warm_up_chunk

    from campaign_support import toy_db

    plan = plan_campaign(toy_db(), spec("toy_mc"))
    executor = DaskExecutor(local_workers=2)
    try:
        executor.start(WorkerPayload(toy_db(), (PLUGIN,)))
        executor.warm_up(warm_up_chunk(plan, range(len(plan.layout.chunks))))
        done = [f.result() for f in executor._warming]
        lock = os.path.join(tempfile.gettempdir(), f"fes-warm-up-{executor._plugin}.lock")
    finally:
        executor.close()
    assert len({address for address, _, _ in done}) == 2  # one share on each worker
    assert [error for _, _, error in done] == ["", ""] and all(seconds > 0 for _, seconds, _ in done)
    assert not os.path.exists(lock)  # removed by the shares once they are done


def test_a_worker_with_another_fes_refuses_the_campaign_and_an_empty_cluster_is_said(capsys):
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    import pickle

    from distributed import LocalCluster

    from fes.campaign._dask import CampaignPayload
    from fes.campaign.executors import WorkerPayload
    from fes.errors import FesError

    from campaign_support import toy_db

    plugin = CampaignPayload(pickle.dumps(WorkerPayload(toy_db(), (PLUGIN,))), "fes-campaign-test")
    plugin.version = "0.0.1"  # what a driver of another version would send
    with pytest.raises(FesError, match=r"FES .*, the driver's is 0\.0\.1; install the same version"):
        plugin.setup(None)
    from fes.campaign._dask import run_chunk

    with pytest.raises(FesError, match="has not installed the campaign: its set-up failed"):
        run_chunk(None, "fes-campaign-test")  # what a task then meets on that worker

    with LocalCluster(n_workers=0, processes=True, dashboard_address=":0") as cluster:
        executor = DaskExecutor(scheduler=cluster.scheduler_address)
        executor.start(WorkerPayload(toy_db(), (PLUGIN,)))
        executor.close()
    assert "no worker has joined the Dask scheduler" in capsys.readouterr().err


def test_a_campaign_s_log_pattern_needs_to_match_in_one_of_its_scenarios_only(tmp_path):
    """A block's signals are in the scenarios that fly it alone (a fault block's in the faulty ones): a campaign
    of several scenarios logs them where they are; a pattern that matches in none is refused."""
    both = spec("toy_mc", scenarios=("toy_base", "toy_diverge"), log=("plant.y", "blowup.*"), samples=1)
    run(both, tmp_path / "log.h5")
    traces = {sid: [t for t in sc["traces"] if not t.startswith("det")]  # (and the designs' own)
              for sid, sc in ResultsFile(tmp_path / "log.h5").scenarios.items()}
    assert traces == {"toy_base": ["plant.y"], "toy_diverge": ["blowup.y", "plant.y"]}
    from fes.campaign.spec import CampaignError

    with pytest.raises(CampaignError, match=r"log pattern 'nope\.\*' matches no signal of any of its scenarios "
                                         r"\(toy_base, toy_diverge\)"):
        run(spec("toy_mc", scenarios=("toy_base", "toy_diverge"), log=("nope.*",)), tmp_path / "no.h5")
