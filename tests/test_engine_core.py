"""The engine core: scheduling, multi-rate semantics, divergence, determinism, structural errors.

The blocks here are minimal test doubles defined in this file, so the engine is tested on its own.
"""

import numpy as np
import pytest

from fes.errors import AssemblyError
from fes.graph import Block, BlockContext, Engine, Graph, NoiseBuffer, Params, BlockError


def ctx(name, n=2, runs=None, seed=0):
    return BlockContext(name=name, n_runs=n, base_step=0.01, seed=seed,
                        run_indices=np.arange(n) if runs is None else np.asarray(runs))


class Clock(Block):
    """Outputs t (time-varying, continuous)."""

    type_name = "t.clock"
    time_varying = True

    def __init__(self, params, c):
        super().__init__(params, c)
        self.add_output("t")

    def output(self, t, x, z, u):
        return {"t": np.full(self.n_runs, t)}


class Integrator(Block):
    type_name = "t.int"
    n_states = 1

    def __init__(self, params, c, x0=0.0):
        super().__init__(params, c)
        self.x0 = x0
        self.add_input("u")
        self.add_output("y")

    def initial_state(self):
        return np.full((self.n_runs, 1), self.x0)

    def output(self, t, x, z, u):
        return {"y": x[:, 0].copy()}

    def derivative(self, t, x, z, u):
        return u["u"][:, None]


class Gain(Block):
    type_name = "t.gain"

    def __init__(self, params, c, k=1.0):
        super().__init__(params, c)
        self.k = k
        self.add_input("u")
        self.add_output("y", feedthrough=["u"])

    def output(self, t, x, z, u):
        return {"y": self.k * u["u"]}


class Sampler(Block):
    """A held block: samples its input every `period` s and holds it; counts its hits."""

    type_name = "t.sampler"
    held = True

    def __init__(self, params, c, period):
        super().__init__(params, c)
        self.sample_time = period
        self.add_input("u")
        self.add_output("y", feedthrough=["u"])
        self.add_output("hits")

    def initial_discrete(self):
        return {"hits": np.zeros(self.n_runs)}

    def output(self, t, x, z, u):
        return {"y": u["u"].copy(), "hits": z["hits"].copy()}

    def update(self, t, x, z, u):
        return {"hits": z["hits"] + 1}


class Split(Block):
    """Two outputs: `a` reads input `u` directly, `b` does not (it is a state). Port-level scheduling test."""

    type_name = "t.split"
    n_states = 1

    def __init__(self, params, c):
        super().__init__(params, c)
        self.add_input("u")
        self.add_output("a", feedthrough=["u"])
        self.add_output("b")

    def output(self, t, x, z, u):
        return {"a": u["u"] + 1.0, "b": x[:, 0].copy()}

    def derivative(self, t, x, z, u):
        return -x


class Noise(Block):
    type_name = "t.noise"
    held = True

    def __init__(self, params, c):
        super().__init__(params, c)
        self.sample_time = c.base_step
        self.buf = NoiseBuffer(c.streams("noise"), (), block_steps=37)
        self.add_output("y")

    def output(self, t, x, z, u):
        return {"y": self.buf.next()}


def test_integrates_time_exactly_with_rk4():
    g = Graph(0.01)
    g.add(Clock(Params(), ctx("clk")))
    g.add(Integrator(Params(), ctx("i")))
    g.connect("clk.t", "i.u")
    r = Engine(g).run(1.0, log=["i.y"])
    # RK4 integrates a linear-in-time input exactly: y = t^2 / 2.
    np.testing.assert_allclose(r["i.y"][0], (r.time**2 / 2).astype(np.float32), rtol=1e-6, atol=1e-9)
    assert r.time.shape == (101,) and r.time[-1] == pytest.approx(1.0)


def test_held_signal_is_constant_inside_steps_and_sampled_at_its_rate():
    # clock -> sampler(0.05 s) -> integrator: the integral of a staircase sampled every 5 steps.
    g = Graph(0.01)
    g.add(Clock(Params(), ctx("clk")))
    g.add(Sampler(Params(), ctx("s"), period=0.05))
    g.add(Integrator(Params(), ctx("i")))
    g.connect("clk.t", "s.u")
    g.connect("s.y", "i.u")
    r = Engine(g).run(1.0, log=["s.y", "s.hits", "i.y"])
    t = r.time
    expected_held = np.floor(np.round(t / 0.05, 9)) * 0.05
    np.testing.assert_allclose(r["s.y"][0], expected_held, atol=1e-6)
    # the integral of the staircase, exact (RK4 is exact on a constant input)
    step_idx = np.floor(np.round(t / 0.05, 9))
    integral = 0.05 * 0.05 * step_idx * (step_idx - 1) / 2 + (t - step_idx * 0.05) * step_idx * 0.05
    np.testing.assert_allclose(r["i.y"][0], integral, atol=1e-6)
    # update ran at each hit before t; the output at t shows the hits made before it
    assert r["s.hits"][0, -1] == 20


def test_port_level_schedule_has_no_false_loop():
    # split.b (no feedthrough) -> gain -> split.u -> split.a: a loop at block level, none at port level.
    g = Graph(0.01)
    g.add(Split(Params(), ctx("sp")))
    g.add(Gain(Params(), ctx("g"), k=2.0))
    g.connect("sp.b", "g.u")
    g.connect("g.y", "sp.u")
    eng = Engine(g)
    calls = [(c.block, c.ports) for c in eng.schedule.calls]
    assert calls == [("sp", ("b",)), ("g", ("y",)), ("sp", ("a",))]
    r = eng.run(0.1, log=["sp.a"])
    np.testing.assert_allclose(r["sp.a"][0, 0], 1.0)


def test_algebraic_loop_names_every_block_and_port():
    g = Graph(0.01)
    for n in "abc":
        g.add(Gain(Params(), ctx(n)))
    g.connect("a.y", "b.u")
    g.connect("b.y", "c.u")
    g.connect("c.y", "a.u")
    with pytest.raises(AssemblyError) as e:
        Engine(g)
    msg = str(e.value)
    assert "algebraic loop through blocks a, b, c" in msg
    for piece in ("a.y -> b.u", "b.y -> c.u", "c.y -> a.u"):
        assert piece in msg


def test_structural_errors_are_all_reported():
    g = Graph(0.01)
    g.add(Gain(Params(), ctx("a")))
    g.add(Integrator(Params(), ctx("i")))
    g.add(Sampler(Params(), ctx("s"), period=0.015))
    g.connect("a.nope", "i.u")
    g.connect("i.y", "s.u")
    g.connect("i.y", "s.u")
    with pytest.raises(AssemblyError) as e:
        Engine(g)
    msg = str(e.value)
    assert "input a.u is not connected" in msg
    assert "'a' (t.gain) has no output 'nope'" in msg
    assert "s.u is connected twice" in msg
    assert "sample time 0.015 s of 's' is not a positive integer multiple of the base step 0.01 s" in msg


def test_a_sample_time_the_base_step_does_not_divide_names_where_the_base_step_was_set():
    g = Graph(0.01, base_step_origin="scenario 'sc_x', mine.xml:4:7")
    g.add(Integrator(Params(), ctx("i")))
    g.add(Sampler(Params(), ctx("s"), period=0.015))
    g.connect("i.y", "s.u")
    g.connect("s.y", "i.u")
    with pytest.raises(AssemblyError) as e:
        Engine(g)
    assert "of the base step 0.01 s (scenario 'sc_x', mine.xml:4:7)" in str(e.value)


def test_shape_mismatch_reported():
    class Vec(Block):
        type_name = "t.vec"

        def __init__(self, params, c):
            super().__init__(params, c)
            self.add_output("y", shape=(3,))

        def output(self, t, x, z, u):
            return {"y": np.zeros((self.n_runs, 3))}

    g = Graph(0.01)
    g.add(Vec(Params(), ctx("v")))
    g.add(Gain(Params(), ctx("g")))
    g.connect("v.y", "g.u")
    with pytest.raises(AssemblyError, match="expects shape scalar per run, but v.y gives 3"):
        Engine(g)


def test_divergence_is_marked_per_run_and_others_go_on():
    class Unstable(Block):
        type_name = "t.unstable"
        n_states = 1

        def __init__(self, params, c):
            super().__init__(params, c)
            self.rate = params["rate"]
            self.add_output("y")

        def initial_state(self):
            return np.ones((self.n_runs, 1))

        def output(self, t, x, z, u):
            return {"y": x[:, 0].copy()}

        def derivative(self, t, x, z, u):
            return self.rate[:, None] * x**2  # finite-time blow-up at t = 1/rate

    g = Graph(0.01)
    g.add(Unstable(Params(rate=np.array([0.1, 5.0, 0.2])), ctx("u", n=3)))
    r = Engine(g).run(2.0, log=["u.y"])
    assert r.diverged.tolist() == [False, True, False]
    assert 0.2 <= r.diverged_time[1] <= 0.6
    assert r.diverged_signal[1] == "u.state[0]"
    # the healthy runs are exact: y = 1 / (1 - rate t)
    np.testing.assert_allclose(r["u.y"][[0, 2], -1], 1 / (1 - np.array([0.1, 0.2]) * 2.0), rtol=1e-6)


def test_divergence_names_the_output_the_nan_came_from():
    """A block feeding a NaN into an integrator through a gain: the integrator's state diverges, and the run
    names the block that made the NaN, not the gain that passed it on, nor the state it reached."""

    class NanAfter(Block):
        type_name = "t.nan_after"
        time_varying = True

        def __init__(self, params, c):
            super().__init__(params, c)
            self.add_input("u")
            self.add_output("y", feedthrough=["u"])

        def output(self, t, x, z, u):
            y = np.ones(self.n_runs)
            y[1] = np.nan if t >= 0.3 else 1.0  # run 1 only, from 0.3 s
            return {"y": y}

    g = Graph(0.01)
    g.add(Clock(Params(), ctx("c", n=3)))
    g.add(NanAfter(Params(), ctx("bad", n=3)))
    g.add(Gain(Params(), ctx("g", n=3), k=2.0))
    g.add(Integrator(Params(), ctx("i", n=3)))
    g.connect("c.t", "bad.u")
    g.connect("bad.y", "g.u")
    g.connect("g.y", "i.u")
    r = Engine(g).run(1.0)
    assert r.diverged.tolist() == [False, True, False]
    assert r.diverged_signal[1] == "i.state[0]"
    assert r.diverged_source == ["", "bad.y", ""]
    assert r.divergence(1) == f"diverged at t = {r.diverged_time[1]:g} s in i.state[0], from the output bad.y"
    assert r.divergence(0) == ""


def test_noise_is_batch_invariant_and_deterministic():
    def run(runs, seed=7):
        g = Graph(0.01)
        g.add(Noise(Params(), ctx("n", n=len(runs), runs=runs, seed=seed)))
        return Engine(g).run(2.0, log=["n.y"])["n.y"]

    batch = run([0, 1, 2, 3, 4])
    alone = run([3])
    np.testing.assert_array_equal(batch[3], alone[0])
    np.testing.assert_array_equal(run([0, 1, 2, 3, 4]), batch)
    assert not np.array_equal(run([3], seed=8)[0], alone[0])
    assert not np.array_equal(batch[0], batch[1])
    assert abs(batch.std() - 1.0) < 0.05


def test_block_breaking_the_api_is_reported():
    class Bad(Block):
        type_name = "t.bad"

        def __init__(self, params, c):
            super().__init__(params, c)
            self.add_output("y")

        def output(self, t, x, z, u):
            return {"y": np.zeros((self.n_runs, 2))}

    g = Graph(0.01)
    g.add(Bad(Params(), ctx("bad")))
    with pytest.raises(BlockError, match=r"output 'y' has shape \(2, 2\), expected \(2,\)"):
        Engine(g).run(0.1)


def test_logging_decimation_and_unknown_signal():
    g = Graph(0.01)
    g.add(Clock(Params(), ctx("clk")))
    r = Engine(g).run(1.0, log=["clk.t"], decimation=10)
    np.testing.assert_allclose(r.time, np.arange(11) * 0.1)
    np.testing.assert_allclose(r["clk.t"][0], r.time, atol=1e-6)
    assert r["clk.t"].dtype == np.float32
    from fes.errors import FesError

    with pytest.raises(FesError, match="cannot log 'clk.x'"):
        Engine(g).run(1.0, log=["clk.x"])
    for duration in (float("nan"), float("inf"), -1.0):  # the engine's message, not int()'s ValueError
        with pytest.raises(FesError, match="duration must be a non-negative number of seconds"):
            Engine(g).run(duration, log=["clk.t"])


@pytest.mark.parametrize("kernel_mode", ["numba", "numpy"])
def test_a_graph_run_twice_flies_the_same_runs(kernel_mode):
    """Every block starts its state and its noise afresh at each run: the fault-free flight in turbulence with
    both reference filters, simulated twice on one graph, gives the same bits (the turbulence's noise once
    carried on from the first run)."""
    from fes import kernels
    from fes.db import load
    from fes.graph.assemble import assemble

    saved = kernels.use(kernel_mode)
    try:
        asm = assemble(load(), "sc_fault_free", 3, seed=2, unit_points="random",
                       extra_members=["hinf_global", "kalman_cusum"])
    finally:
        kernels.use(saved)
    names = [f"{b}.{p}" for b, blk in asm.graph.blocks.items() for p in blk.outputs]
    first = Engine(asm.graph).run(0.3, log=names)
    again = Engine(asm.graph).run(0.3, log=names)
    assert asm.graph.blocks["turb_moderate"].intensity != "none"
    for name in names:
        np.testing.assert_array_equal(again.signals[name], first.signals[name], err_msg=name)


class RaisesLater(Clock):
    """A block of a user's file (a plugin's, as this test file is to FES) that raises from t = 0.05 s."""

    type_name = "t.raises_later"

    def output(self, t, x, z, u):
        if t >= 0.05 - 1e-12:
            raise ZeroDivisionError("gain table ran out")
        return super().output(t, x, z, u)


def test_a_block_of_a_user_s_file_that_raises_is_named_with_its_line_and_the_time():
    """A plugin's bug is the user's to mend: the block, the exception at the plugin's line and the time, not a
    traceback through the engine (FES's own code still gives its traceback, as a bug)."""
    g = Graph(0.01)
    g.add(RaisesLater(Params(), ctx("late")))
    with pytest.raises(BlockError, match=r"block 'late' \(t.raises_later\) raised ZeroDivisionError: gain table "
                                         r"ran out \(test_engine_core.py, line \d+\) at t = 0.05 s"):
        Engine(g).run(1.0, log=["late.t"])
