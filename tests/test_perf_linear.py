"""Linear subsystems (fes.graph.linear): continuous linear blocks advanced together by RK4's map.

The subsystem replaces the engine's stage passes over those blocks; the results must be RK4's (to rounding,
against the stage-by-stage engine on the plain numpy path), a run must give the same bits alone or in a
batch, and the engine must keep the stage passes wherever something nonlinear varies in the stages.
"""

from __future__ import annotations

import numpy as np
import pytest

from fes import kernels
from fes.graph import Engine, Graph
from fes.graph.testing import PerRun, make_block

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


@pytest.fixture
def mode():
    saved = kernels.mode()
    yield kernels.use
    kernels.use(saved)


def _loop(n, seed=1, saturate=False, rows=None):
    """A doublet through a rate limiter into a per-run lag, a 3-state plant with feedthrough (D != 0), its
    output fed back through a gain and a sum into the lag (a loop inside the subsystem), a transfer function
    on the plant's output and a demux of it; optionally a saturation inside the loop (nonlinear). ``rows``
    keeps some runs of the n drawn (their parameters as in the whole batch)."""
    rng = np.random.default_rng(seed)
    h = 0.01
    A = -np.eye(3)[None] * rng.uniform(0.5, 2.0, (n, 1, 1)) + 0.3 * rng.standard_normal((n, 3, 3))
    B = rng.standard_normal((n, 3, 1))
    C = rng.standard_normal((n, 2, 3))
    D = 0.1 * rng.standard_normal((n, 2, 1))
    tau, k = rng.uniform(0.05, 0.2, n), rng.uniform(0.1, 0.5, n)
    if rows is not None:
        A, B, C, D, tau, k = (v[rows] for v in (A, B, C, D, tau, k))
        n = len(rows)

    def mk(t, name, params):
        return make_block(t, name, params, n_runs=n, base_step=h, use_catalogue=False)

    g = Graph(base_step=h)
    g.add(mk("source.doublet", "cmd", {"amplitude": 1.0, "start_time": 0.5, "width": 1.0, "bias": 0.2}))
    g.add(mk("nonlinear.rate_limiter", "rl", {"rate": 2.0, "falling_rate": 0.0, "initial": 0.0, "sample_time": 0.0}))
    g.add(mk("math.sum", "err", {"signs": "+-"}))
    g.add(mk("dynamics.lag", "act", {"tau": PerRun(tau), "gain": 1.0, "initial": 0.0}))
    g.add(mk("math.mux", "u", {"n": 1}))
    g.add(mk("dynamics.state_space", "plant", {"A": PerRun(A), "B": PerRun(B), "C": PerRun(C), "D": PerRun(D),
                                                "x0": 0.0}))  # fmt: skip
    g.add(mk("math.demux", "y", {"n": 2}))
    g.add(mk("math.gain", "k", {"k": PerRun(k)}))
    g.add(mk("dynamics.transfer_function", "tf", {"num": [1.0, 2.0], "den": [1.0, 3.0, 2.0]}))
    g.connect("cmd.y", "rl.u")
    g.connect("rl.y", "err.in1")
    g.connect("k.y", "err.in2")
    if saturate:
        g.add(mk("nonlinear.saturation", "sat", {"lower": -0.3, "upper": 0.3}))
        g.connect("err.y", "sat.u")
        g.connect("sat.y", "act.u")
    else:
        g.connect("err.y", "act.u")
    g.connect("act.y", "u.in1")
    g.connect("u.y", "plant.u")
    g.connect("plant.y", "y.u")
    g.connect("y.y1", "k.u")
    g.connect("y.y2", "tf.u")
    return g


LOG = ["plant.y", "tf.y", "act.y", "err.y"]


def test_subsystem_is_rk4(mode):
    """Against the stage-by-stage RK4 of the numpy path, over 5 s with the loop closed inside the subsystem."""
    mode("numba")
    eng = Engine(_loop(16))
    (members,) = eng.schedule.groups.values()
    assert set(members) == {"err", "act", "u", "plant", "y", "k", "tf"}
    assert eng.schedule.stage_calls == ()
    got = eng.run(5.0, log=LOG)
    mode("numpy")
    want = Engine(_loop(16)).run(5.0, log=LOG)
    scale = np.abs(want.final_state).max()
    assert np.max(np.abs(got.final_state - want.final_state)) < 1e-12 * scale
    for name in LOG:
        np.testing.assert_allclose(got.signals[name], want.signals[name], rtol=1e-6, atol=1e-7 * scale)


def test_subsystem_keeps_batch_invariance(mode):
    """A run alone gives the bits it gives inside the batch (its per-run matrices, its own sums)."""
    mode("numba")
    batch = Engine(_loop(8, seed=3)).run(3.0, log=LOG)
    for i in (0, 5):
        alone = Engine(_loop(8, seed=3, rows=[i])).run(3.0, log=LOG)
        np.testing.assert_array_equal(alone.final_state[0], batch.final_state[i])
        for name in LOG:
            np.testing.assert_array_equal(alone.signals[name][0], batch.signals[name][i])


def test_nonlinear_stage_block_keeps_the_stage_passes(mode):
    """A saturation in the loop varies in the stages and is not linear: no subsystem, the engine's RK4."""
    mode("numba")
    eng = Engine(_loop(4, saturate=True))
    assert not eng.schedule.linear
    assert any(c.block == "sat" for c in eng.schedule.stage_calls)
    assert np.isfinite(eng.run(1.0).final_state).all()


def test_outputs_nobody_reads_are_not_computed_but_logged_ones_are(mode):
    """The subsystem computes the outputs read outside it or logged; an observer gets every signal."""

    def graph():
        g = _loop(3)
        g.add(make_block("nonlinear.rate_limiter", "obs", {"rate": 1.0, "falling_rate": 0.0, "initial": 0.0,
                                                           "sample_time": 0.0}, n_runs=3, use_catalogue=False))
        g.connect("tf.y", "obs.u")
        return g

    mode("numba")
    eng = Engine(graph())
    r = eng.run(0.5, log=["act.y", "obs.y"])
    (sub,) = eng._fused.values()
    names = {(sub.names[mi], p) for mi, p, *_ in sub._ports}
    assert names == {("act", "y"), ("tf", "y")}  # logged, and read by a block outside
    seen = []
    eng.run(0.05, observers=[lambda k, t, view: seen.append(view["plant.y"].copy())])
    mode("numpy")
    ref = Engine(graph())
    np.testing.assert_allclose(r["obs.y"], ref.run(0.5, log=["obs.y"])["obs.y"], rtol=1e-6, atol=1e-9)
    want = []
    ref.run(0.05, observers=[lambda k, t, view: want.append(view["plant.y"].copy())])
    np.testing.assert_allclose(np.array(seen), np.array(want), rtol=1e-12, atol=1e-15)


def _fed(n, feedback=False, unstable=None, states=2):
    """A plant of ``states`` states fed by a doublet through a mux and a matrix gain (linear blocks without states between a
    held source and the plant); with ``feedback``, the gain's input instead comes from the plant's output
    through a held rate limiter (the gain is then downstream of the plant); run ``unstable`` with a pole at
    +900 rad/s."""
    rng = np.random.default_rng(7)
    h = 0.01
    ns = states
    A = -np.eye(ns)[None] * rng.uniform(0.5, 2.0, (n, 1, 1)) + 0.2 * rng.standard_normal((n, ns, ns))
    if unstable is not None:  # RK4 multiplies it by 445 a step: inf some 1.2 s after the input
        A[unstable] = np.diag([900.0] + [-1.0] * (ns - 1))

    def mk(t, name, params):
        return make_block(t, name, params, n_runs=n, base_step=h, use_catalogue=False)

    g = Graph(base_step=h)
    g.add(mk("source.doublet", "cmd", {"amplitude": 1.0, "start_time": 0.3, "width": 0.5, "bias": 0.0}))
    g.add(mk("math.mux", "one", {"n": 1}))
    g.add(mk("math.matrix_gain", "panels", {"K": np.array([[1.0], [-0.5]])}))
    g.add(mk("dynamics.state_space", "plant", {"A": PerRun(A), "B": PerRun(rng.standard_normal((n, ns, 2))),
                                                "C": PerRun(rng.standard_normal((n, 3, ns))),
                                                "D": PerRun(0.1 * rng.standard_normal((n, 3, 2)) * (not feedback)),
                                                "x0": 0.0}))  # (no feedthrough in the loop)
    g.connect("one.y", "panels.u")
    g.connect("panels.y", "plant.u")
    if feedback:
        g.add(mk("math.demux", "first", {"n": 3}))
        g.add(mk("nonlinear.rate_limiter", "held", {"rate": 5.0, "falling_rate": 0.0, "initial": 0.0,
                                                     "sample_time": 0.02}))
        g.add(mk("math.sum", "err", {"signs": "+-"}))
        g.connect("plant.y", "first.u")
        g.connect("first.y1", "held.u")
        g.connect("cmd.y", "err.in1")
        g.connect("held.y", "err.in2")
        g.connect("err.y", "one.in1")
    else:
        g.connect("cmd.y", "one.in1")
    return g


@pytest.mark.parametrize("feedback", [False, True])
def test_linear_blocks_feeding_the_subsystem_join_it_unless_downstream_of_it(mode, feedback):
    """The mux and the gain between the source and the plant join the subsystem (its input is then the
    doublet alone) and their logged outputs are computed with its own; fed back from the plant through a held
    block they stay outside. Either way RK4's results, against the stage-by-stage numpy path."""
    mode("numba")
    eng = Engine(_fed(6, feedback))
    (members,) = eng.schedule.groups.values()
    absorbed = {"one", "panels"} <= set(members)
    assert absorbed != feedback
    log = ["plant.y", "panels.y", "one.y"]
    got = eng.run(2.0, log=log)
    mode("numpy")
    want = Engine(_fed(6, feedback)).run(2.0, log=log)
    scale = np.abs(want.final_state).max()
    assert np.max(np.abs(got.final_state - want.final_state)) < 1e-12 * scale
    for name in log:
        np.testing.assert_allclose(got.signals[name], want.signals[name], rtol=1e-6, atol=1e-7)


class _Watch:
    """An observer that reads nothing: it keeps the engine on its step-by-step path."""

    signals = ()

    def __call__(self, k, t, view):
        pass


@pytest.mark.parametrize("n_runs, duration, decimation, states", [(6, 2.0, 1, 2), (131, 1.37, 3, 6)])
def test_a_subsystem_nobody_reads_is_advanced_many_steps_a_call_to_the_same_bits(mode, n_runs, duration,
                                                                                    decimation, states):
    """Read by no block (only logged), the subsystem is advanced many steps a call: its logs (several ports,
    decimated) and final states are those of the step-by-step path, bit for bit, for runs that do not fill
    the last tile, a number of steps that does not fill the last chunk, and plants of two and of six states."""
    mode("numba")
    eng = Engine(_fed(n_runs, states=states))
    assert eng._ahead([]) is not None
    log = ["plant.y", "panels.y", "cmd.y"]
    got = eng.run(duration, log=log, decimation=decimation)
    want = eng.run(duration, log=log, decimation=decimation, observers=[_Watch()])
    assert list(got.signals) == log
    for name in log:
        assert got.signals[name].flags.c_contiguous
        np.testing.assert_array_equal(got.signals[name], want.signals[name])
    np.testing.assert_array_equal(got.final_state, want.final_state)
    assert np.abs(got.final_state).max() > 0.01


def test_a_diverging_run_of_the_many_steps_path_is_marked_as_on_the_step_by_step_path(mode):
    """An unstable plant in one run overflows: the run is marked diverged at the same time, on the same state,
    as the step-by-step engine marks it; the other runs are untouched."""

    mode("numba")
    got = Engine(_fed(4, unstable=2)).run(1.5, log=["plant.y"])
    want = Engine(_fed(4, unstable=2)).run(1.5, log=["plant.y"], observers=[_Watch()])
    assert list(got.diverged) == [False, False, True, False] == list(want.diverged)
    assert got.diverged_time[2] == want.diverged_time[2] < 1.5
    assert got.diverged_signal == want.diverged_signal and got.diverged_signal[2].startswith("plant.state")
    np.testing.assert_array_equal(got.signals["plant.y"][[0, 1, 3]], want.signals["plant.y"][[0, 1, 3]])


def test_a_subsystem_read_by_a_block_or_watched_is_advanced_step_by_step(mode):
    mode("numba")
    assert Engine(_fed(3, feedback=True))._ahead([]) is None
    assert Engine(_fed(3))._ahead([_Watch()]) is None
