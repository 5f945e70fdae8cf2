"""Faults during a campaign: a diverging run, a design that raises or outputs NaN, a worker that dies."""

import h5py
import numpy as np
import pytest

from fes.campaign.executors import ProcessExecutor
from fes.campaign.store import ResultsFile, design_failure_lines

from campaign_support import assert_same_results, run, spec


@pytest.fixture(scope="module")
def faults(tmp_path_factory):
    out = tmp_path_factory.mktemp("faults") / "faults.h5"
    run("toy_faults", out)
    return ResultsFile(out)


def _by_design(res):
    ids = list(res.designs["id"])
    rd = res.run_designs
    return {(int(r), ids[d]): (s, e) for r, d, s, e in zip(rd["run"], rd["design"], rd["status"], rd["error"])}


def test_diverging_runs_are_marked_and_the_others_stand(faults):
    runs = faults.runs
    with h5py.File(faults.path) as f:
        rate = f["scenarios/toy_diverge/parameters/blowup.rate"][()]
    # toy.unstable is dx/dt = rate x, x(0) = 1. One RK4 step of h from x multiplies it by
    # g = 1 + z + z^2/2 + z^3/6 + z^4/24 (z = rate h); its largest intermediate is the last stage's slope
    # rate x (1 + z + z^2/2 + z^3/4), so the step from x_k = g^k overflows float64 once
    # k log g + log(c) > log(1.797e308), c the larger of g and that slope factor; the engine marks the run at
    # the end of that step, if it comes within the run's 200 steps
    h, steps = 0.01, 200
    z = rate * h
    g = 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24
    c = np.maximum(g, rate * (1 + z + z**2 / 2 + z**3 / 4))
    with np.errstate(divide="ignore", invalid="ignore"):
        k_first = np.ceil((np.log(np.finfo(float).max) - np.log(c)) / np.log(g))
    expect = k_first + 1 <= steps
    assert expect.any() and (~expect).sum() > 1 and rate[0] == 0  # the nominal run does not grow
    assert np.array_equal(runs["status"] == "diverged", expect)
    for i in np.flatnonzero(expect):
        assert abs(runs["diverged_time"][i] - (k_first[i] + 1) * h) <= h + 1e-9
        assert runs["error"][i] == f"diverged at t = {runs['diverged_time'][i]:g} s in blowup.state[0]"
        assert runs["diverged_signal"][i] == "blowup.state[0]"
        assert np.isfinite(faults.trace(int(i), "plant.y")[1]).all()  # runs never mix: the plant is unharmed
    assert np.isnan(runs["diverged_time"][~expect]).all()
    assert set(runs["error"][~expect]) == {""}


def test_a_design_that_raises_fails_its_own_runs_only(faults, tmp_path):
    status = _by_design(faults)
    for run_id in range(faults.n_runs):
        s, e = status[(run_id, "det_fail")]
        assert s == "failed" and e.startswith("design 'det_fail' failed at t = 1 s: RuntimeError: toy detector")
        assert status[(run_id, "det")] == ("ok", "")
    # det's results are those of the same campaign without the failing designs
    alone = tmp_path / "det_only.h5"
    run(spec("toy_faults", designs=("det",)), alone)
    ref = ResultsFile(alone)
    assert np.array_equal(ref.runs["status"], faults.runs["status"])
    d = list(faults.designs["id"]).index("det")
    sel = faults.events["design"] == d
    for k in ("run", "alarm", "time", "edge"):
        assert np.array_equal(faults.events[k][sel], ref.events[k])
    for run_id in range(faults.n_runs):
        assert np.array_equal(faults.trace(run_id, "det.residuals")[1], ref.trace(run_id, "det.residuals")[1])
    # the failing design's outputs after the failure are NaN residuals and no alarm
    t, r = faults.trace(1, "det_fail.residuals")
    assert np.isnan(r[t >= 1.0]).all() and np.isfinite(r[t < 1.0]).all()


def test_a_design_that_outputs_nan_fails_that_run(faults):
    status = _by_design(faults)
    case4 = int(np.flatnonzero(faults.runs["case"] == 4)[0])
    for run_id in range(faults.n_runs):
        s, e = status[(run_id, "det_nan")]
        if run_id == case4:
            assert s == "failed" and e == "design 'det_nan' output a NaN or Inf at t = 0.5 s"
        else:
            assert (s, e) == ("ok", "")


def test_a_worker_that_dies_once_is_replaced_and_its_chunk_rerun(tmp_path, monkeypatch):
    marker = tmp_path / "killed-once"
    monkeypatch.setenv("FES_TOY_KILL_MARKER", str(marker))
    out = tmp_path / "kill_once.h5"
    summary = run("mc_kill_once", out, executor=ProcessExecutor(2, max_attempts=3))
    assert marker.exists()  # a worker did die
    assert summary.counts == {"ok": 7}
    res = ResultsFile(out)
    chunk = res.runs["chunk"][res.runs["case"] == 3][0]
    assert set(res.runs["attempts"][res.runs["chunk"] == chunk]) == {2}
    assert set(res.runs["attempts"][res.runs["chunk"] != chunk]) == {1}
    # the same results as a campaign in which no worker died
    ref = tmp_path / "no_kill.h5"
    run("mc_kill_once", ref)  # serial, the marker exists now: nothing dies
    assert_same_results(out, ref)


def test_a_chunk_whose_worker_always_dies_is_recorded_failed(tmp_path):
    out = tmp_path / "kill_always.h5"
    summary = run("mc_kill_always", out, executor=ProcessExecutor(2, max_attempts=2))
    res = ResultsFile(out)
    runs = res.runs
    chunk = runs["chunk"][runs["case"] == 3][0]
    bad = runs["chunk"] == chunk
    assert summary.counts == {"failed": int(bad.sum()), "ok": int((~bad).sum())}
    for e in runs["error"][bad]:
        assert e == "the worker process died running this chunk 2 times (last: killed by signal 9)"
    assert set(runs["attempts"][bad]) == {2}
    assert set(runs["status"][~bad]) == {"ok"}
    # the designs of those runs did not fail: they were not run (and are not named as failures)
    assert set(res.run_designs["status"][np.isin(res.run_designs["run"], runs["run"][bad])]) == {"not run"}
    assert design_failure_lines(res.designs, res.run_designs) == []
    # the failed chunk has no traces (NaN), the others have theirs
    for i in range(res.n_runs):
        y = res.trace(i, "plant.y")[1]
        assert np.isnan(y).all() if bad[i] else np.isfinite(y).all()


def test_a_closed_loop_design_that_raises_fails_its_own_simulation(tmp_path):
    out = tmp_path / "cl_fail.h5"
    summary = run("toy_cl_fail", out)
    res = ResultsFile(out)
    runs = res.runs
    closed = runs["group"] == 1
    assert summary.counts == {"ok": int((~closed).sum()), "failed": int(closed.sum())}
    for e in runs["error"][closed]:
        assert e.startswith("design 'det_cl_fail' failed at t = 1 s: RuntimeError: toy detector: deliberate")
    # the passive group's simulation of the same cases stands
    assert set(runs["status"][~closed]) == {"ok"}
    assert np.isfinite(res.trace(1, "det.residuals")[1]).all()


def test_guard_contains_a_passive_design_returning_bad_shapes():
    from fes.campaign.worker import DesignFailure, DesignGuard
    from fes.graph.block import Block, BlockContext, Params

    class Bad(Block):
        type_name = "toy.bad"
        held = True

        def __init__(self, params, ctx):
            super().__init__(params, ctx)
            self.alarm_names = ["a"]
            self.add_output("residuals", (2,))
            self.add_output("alarms", (1,))

        def output(self, t, x, z, u):
            return {"residuals": np.zeros((self.n_runs, 3)), "alarms": np.zeros((self.n_runs, 1))}

    ctx = BlockContext(name="bad", n_runs=4, base_step=0.01)
    b = Bad(Params(), ctx)
    g = DesignGuard(b, passive=True)
    out = b.output(0.5, None, {}, {})
    assert g.error == "design 'bad' failed at t = 0.5 s: output 'residuals' has shape (4, 3), expected (4, 2)"
    assert out["residuals"].shape == (4, 2) and np.isnan(out["residuals"]).all()
    assert np.array_equal(out["alarms"], np.zeros((4, 1)))
    closed = Bad(Params(), ctx)
    DesignGuard(closed, passive=False)
    with pytest.raises(DesignFailure, match="expected \\(4, 2\\)"):
        closed.output(0.5, None, {}, {})


def test_dask_reruns_the_chunk_of_a_dead_worker_then_records_it_failed(tmp_path):
    pytest.importorskip("distributed", reason="Dask is the optional extra fes[dask]")
    from fes.campaign.executors import DaskExecutor

    out = tmp_path / "dask_kill.h5"
    run("mc_kill_always", out, executor=DaskExecutor(local_workers=2, max_attempts=2))
    runs = ResultsFile(out).runs
    bad = runs["chunk"] == runs["chunk"][runs["case"] == 3][0]
    # the tries the scheduler allowed (its allowed-failures, set from max_attempts on a LocalCluster)
    assert set(runs["error"][bad]) == {"the Dask worker died running this chunk, on each of 2 tries (KilledWorker)"}
    assert set(runs["status"][bad]) == {"failed"} and set(runs["status"][~bad]) == {"ok"}
    assert set(runs["attempts"][bad]) == {2}
