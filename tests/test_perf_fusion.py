"""Fused calls (Block.fuse): a group of blocks computed in one call gives the bits its members give alone,
faults stay per member, and the scheduler fuses only where one call at one point of the order is possible."""

from __future__ import annotations

import numpy as np
import pytest

from fes import kernels
from fes.db import load
from fes.graph import Block, Engine, Graph
from fes.graph.assemble import assemble
from fes.graph.block import FusedBlocks, Params
from fes.graph.testing import PerRun, make_block

needs_numba = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


@pytest.fixture(scope="module")
def db():
    return load()


@pytest.fixture
def compiled():
    saved = kernels.use("numba")
    yield
    kernels.use(saved)


def _same(a, b):
    np.testing.assert_array_equal(a.final_state, b.final_state)
    assert a.signals.keys() == b.signals.keys()
    for name in a.signals:
        np.testing.assert_array_equal(a.signals[name], b.signals[name], err_msg=name)


def _log(asm):
    return [f"{b}.{p}" for b, blk in asm.graph.blocks.items() for p in blk.outputs
            if b.startswith(("sen_", "act_")) or b in ("fcl", "hinf_global")]


@needs_numba
@pytest.mark.parametrize("scenario", ["sc_fault_free", "sc_ail_li_liquid_jam", "sc_ail_li_solid_jam"])
def test_fused_closed_loop_is_bit_identical(db, compiled, scenario):
    """The benchmark's closed loop with the H-infinity design: sensors and servos fused or not, the same bits
    in every logged signal; a faulty servo stays out of the group and keeps its fault."""
    runs = {}
    for fuse in (True, False):
        asm = assemble(db, scenario, 4, seed=8, unit_points="random", extra_members=["hinf_global"])
        eng = Engine(asm.graph, fuse=fuse)
        groups = eng.schedule.groups
        if fuse:
            members = {m for g in groups.values() for m in g}
            assert len(members) >= 25 + 7  # the sensors and the healthy servos
            faulty = {b for b, blk in asm.graph.blocks.items() if getattr(blk, "_faults", None)}
            assert not (faulty & members)
        else:
            assert not groups
        runs[fuse] = eng.run(2.5, log=_log(asm))
    _same(runs[True], runs[False])


@needs_numba
def test_fused_sensors_with_filters_delays_and_quantisation(compiled):
    """Sensors that differ in filter, delay (whole and fractional, per run), noise and quantum, in one group."""
    n, h = 5, 0.01

    def graph():
        g = Graph(base_step=h)
        g.add(make_block("source.sine", "src", {"amplitude": 0.3, "frequency": 0.7}, n_runs=n, base_step=h))
        specs = [
            {"grade": "subscale", "signal": "phi"},
            {"grade": "custom", "delay": PerRun(rng.uniform(0.0, 0.035, n)), "noise": 0.01},
            {"grade": "custom", "time_constant": 0.05, "quantum": 0.002, "bias": PerRun(rng.normal(0, 0.01, n))},
            {"grade": "transport", "signal": "theta", "scale_factor": 1.01},
            {"grade": "custom", "delay": 0.02},
        ]
        for i, spec in enumerate(specs):
            g.add(make_block("sensor.angle", f"s{i}", spec, n_runs=n, base_step=h, seed=3))
            g.connect("src.y", f"s{i}.value")
        return g

    rng = np.random.default_rng(4)
    fused = Engine(graph())
    assert list(fused.schedule.groups.values()) == [tuple(f"s{i}" for i in range(5))]
    a = fused.run(1.0, log=[f"s{i}.measured" for i in range(5)])
    rng = np.random.default_rng(4)
    b = Engine(graph(), fuse=False).run(1.0, log=[f"s{i}.measured" for i in range(5)])
    _same(a, b)
    assert np.ptp(a.signals["s1.measured"]) > 0


@needs_numba
@pytest.mark.parametrize("case", ["direct", "late"])
def test_fused_servos_with_per_run_delays_and_a_late_command(compiled, case):
    """Servos that differ in command delay (none, under a step, whole and fractional, per run), rod noise and
    supply in one group: the same bits as one by one. In the ``late`` case each command is computed from the
    servos' own held rods, after the group's output call in the pass (every member delays by a step or
    more): the update writes the final command into the delay ring. The same engine run twice gives the same
    bits (the group's noise and delay ring start afresh)."""
    n, h = 6, 0.01
    deg = np.pi / 180
    base = {"time_constant": 0.15, "rate_limit": 25 * deg, "position_min": -25 * deg, "position_max": 25 * deg,
            "grade": "transport"}

    def graph():
        g = Graph(base_step=h)
        g.add(make_block("source.sine", "src", {"amplitude": 4 * deg, "frequency": 0.9}, n_runs=n, base_step=h))
        specs = [
            {"delay": 0.02, "hydraulic_supply": PerRun(rng.uniform(0.6, 1.0, n))},
            {"delay": PerRun(rng.uniform(0.01, 0.09, n)), "grade": "custom"},
            {"delay": PerRun(rng.uniform(0.01, 0.05, n))},
        ]
        if case == "direct":  # some runs under a step, and none: the command of the step
            specs += [{"delay": PerRun(rng.uniform(0.0, 0.035, n))}, {"delay": 0.0}]
        for i, spec in enumerate(specs):
            g.add(make_block("actuator.servo", f"a{i}", {**base, **spec}, n_runs=n, base_step=h, seed=5))
            if case == "direct":
                g.connect("src.y", f"a{i}.command")
            else:  # command = sine - 0.5 rod
                g.add(make_block("math.gain", f"k{i}", {"gain": 0.5}, n_runs=n, base_step=h))
                g.add(make_block("math.sum", f"c{i}", {"signs": "+-"}, n_runs=n, base_step=h))
                g.connect(f"a{i}.rod", f"k{i}.u")
                g.connect("src.y", f"c{i}.in1")
                g.connect(f"k{i}.y", f"c{i}.in2")
                g.connect(f"c{i}.y", f"a{i}.command")
        return g, [f"a{i}.{p}" for i in range(len(specs)) for p in ("position", "rod", "rod_sensed", "current")]

    rng = np.random.default_rng(6)
    g, log = graph()
    fused = Engine(g)
    groups = list(fused.schedule.groups.values())
    assert [len(m) for m in groups] == [len(log) // 4]
    a = fused.run(1.0, log=log)
    rng = np.random.default_rng(6)
    g, log = graph()
    b = Engine(g, fuse=False).run(1.0, log=log)
    _same(a, b)
    _same(fused.run(1.0, log=log), a)
    assert np.ptp(a.signals["a1.rod_sensed"]) > 0 and np.ptp(a.signals["a2.rod"]) > 0


@needs_numba
@pytest.mark.parametrize("kinds", ["all", "plain"])
def test_compiled_sensors_are_the_numpy_ones(kinds):
    """Healthy sensors on the compiled path (fused, and one by one) against the numpy path, with filters,
    delays (whole and fractional, per run), quantisation, per-run figures and noise; or (``plain``) only
    sensors without filter or delay, whose filter states the kernel leaves alone: the same bits."""
    n, h = 6, 0.01

    def graph():
        rng = np.random.default_rng(9)
        g = Graph(base_step=h)
        g.add(make_block("source.sine", "src", {"amplitude": 0.3, "frequency": 0.7}, n_runs=n, base_step=h))
        specs = [
            {"grade": "transport", "signal": "theta", "scale_factor": 1.01, "quantum": 0.001},
            {"grade": "custom", "noise": PerRun(rng.uniform(0.001, 0.01, n)), "bias": PerRun(rng.normal(0, 0.01, n))},
        ]
        if kinds == "all":
            specs += [
                {"grade": "subscale", "signal": "phi"},
                {"grade": "custom", "delay": PerRun(rng.uniform(0.0, 0.035, n)), "noise": 0.01},
                {"grade": "custom", "time_constant": PerRun(rng.uniform(0.0, 0.08, n)), "quantum": 0.002},
            ]
        for i, spec in enumerate(specs):
            g.add(make_block("sensor.angle", f"s{i}", spec, n_runs=n, base_step=h, seed=3))
            g.connect("src.y", f"s{i}.value")
        return g, [f"s{i}.measured" for i in range(len(specs))]

    runs = {}
    for mode, fuse in (("numpy", False), ("numba", True), ("numba", False)):
        saved = kernels.use(mode)
        try:
            g, log = graph()
            assert all(g.blocks[name.split(".")[0]]._kernel == (mode == "numba") for name in log)
            seen = []  # the readings in float64 (the logs are float32)
            Engine(g, fuse=fuse).run(1.0, observers=[lambda k, t, view: seen.append([view[s].copy() for s in log])])
            runs[mode, fuse] = np.array(seen)
        finally:
            kernels.use(saved)
    np.testing.assert_array_equal(runs["numba", True], runs["numpy", False])
    np.testing.assert_array_equal(runs["numba", False], runs["numpy", False])
    assert np.ptp(runs["numpy", False][:, 1]) > 0


# -- the scheduler's side, with a toy fusible block -------------------------------------------------------------


class Scale(Block):
    """y = k u, held at the base step, fusible with its kind."""

    type_name = "test.scale"
    held = True

    def __init__(self, name, k, through=True):
        from fes.graph.block import BlockContext

        super().__init__(Params(), BlockContext(name=name, n_runs=2, base_step=0.01))
        self.k = k
        self.sample_time = 0.01
        self.add_input("u")
        self.add_output("y", feedthrough=("u",) if through else ())

    def output(self, t, x, z, u):
        return {"y": self.k * u["u"]}

    def fusion_key(self):
        return "scale"

    @classmethod
    def fuse(cls, members):
        return FusedScale(members)


class FusedScale(FusedBlocks):
    calls = 0

    def output(self, t, z, u):
        FusedScale.calls += 1
        return [{"y": b.k * inputs["u"]} for b, inputs in zip(self.members, u)]


class Source(Block):
    type_name = "test.source"

    def __init__(self, name):
        from fes.graph.block import BlockContext

        super().__init__(Params(), BlockContext(name=name, n_runs=2, base_step=0.01))
        self.time_varying = True
        self.add_output("y")

    def output(self, t, x, z, u):
        return {"y": np.full(2, 1.0 + t)}


def _parallel_scales(cls=Scale) -> Engine:
    """A source feeding three scales in parallel (gains 2, 3, 5), which the scheduler fuses."""
    g = Graph(0.01)
    g.add(Source("src"))
    for i, k in enumerate((2.0, 3.0, 5.0)):
        g.add(cls(f"s{i}", k))
        g.connect("src.y", f"s{i}.u")
    return Engine(g)


def test_scheduler_fuses_parallel_members_in_one_call():
    eng = _parallel_scales()
    (group,) = eng.schedule.groups.values()
    assert group == ("s0", "s1", "s2")
    FusedScale.calls = 0
    r = eng.run(0.05, log=["s2.y"])
    assert FusedScale.calls == 6  # one call per major step (6 steps, t = 0 to 0.05)
    np.testing.assert_allclose(r["s2.y"][0], 5.0 * (1.0 + np.arange(6) * 0.01), rtol=1e-6)


def test_scheduler_leaves_a_chain_unfused():
    """s0 feeds s1 directly (feedthrough): no single call can compute both, so they stay apart; s2, reading
    the source, joins neither."""
    g = Graph(0.01)
    g.add(Source("src"))
    g.add(Scale("s0", 2.0))
    g.add(Scale("s1", 3.0))
    g.connect("src.y", "s0.u")
    g.connect("s0.y", "s1.u")
    eng = Engine(g)
    assert eng.schedule.groups == {}
    assert [c.block for c in eng.schedule.calls] == ["src", "s0", "s1"]
    np.testing.assert_allclose(eng.run(0.0, log=["s1.y"])["s1.y"][0, 0], 6.0)


def test_scheduler_fuses_across_a_held_break():
    """Without feedthrough the chain is no obstacle: s1 reads s0's held output, so both fit in one call."""
    g = Graph(0.01)
    g.add(Source("src"))
    g.add(Scale("s0", 2.0, through=False))
    g.add(Scale("s1", 3.0, through=False))
    g.connect("src.y", "s0.u")
    g.connect("s0.y", "s1.u")
    assert list(Engine(g).schedule.groups.values()) == [("s0", "s1")]


class FlatScale(Scale):
    """:class:`Scale` whose fused group takes and gives flat lists (FusedBlocks.input_ports)."""

    @classmethod
    def fuse(cls, members):
        return FusedScaleFlat(members)


class FusedScaleFlat(FusedBlocks):
    input_ports = ("u",)
    output_ports = ("y",)
    calls = 0

    def output_flat(self, t, z, u):
        FusedScaleFlat.calls += 1
        return [b.k * v for b, v in zip(self.members, u)]


def test_a_group_called_with_flat_lists_gives_what_the_dict_per_member_group_gives():
    runs = {}
    for cls in (Scale, FlatScale):
        eng = _parallel_scales(cls)
        assert list(eng.schedule.groups.values()) == [("s0", "s1", "s2")]
        FusedScaleFlat.calls = 0
        runs[cls] = eng.run(0.05, log=["s0.y", "s1.y", "s2.y"])
    assert FusedScaleFlat.calls == 6
    for name in ("s0.y", "s1.y", "s2.y"):
        np.testing.assert_array_equal(runs[FlatScale][name], runs[Scale][name])
    np.testing.assert_allclose(runs[FlatScale]["s1.y"][0], 3.0 * (1.0 + np.arange(6) * 0.01), rtol=1e-6)


def test_a_fused_groups_hit_count_goes_on_past_its_precomputed_views():
    from fes.systems.sensor import _COUNTS, next_count

    last = _COUNTS.shape[0] - 1
    for k in (0, 41, last - 1, last, last + 5):
        count = np.array([k], dtype=np.int64)
        after = next_count(count, k)
        assert after.dtype == np.int64 and after.shape == (1,) and int(after[0]) == k + 1
    with pytest.raises(ValueError):  # a view of the shared counts refuses to be written into
        next_count(np.array([3]), 3)[0] = 0
    assert next_count(np.zeros(0, dtype=np.int64), 0).shape == (0,)  # a group of no runs
