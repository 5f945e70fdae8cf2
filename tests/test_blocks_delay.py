"""Transport delay and zero-order hold: exact on known signals."""

import numpy as np
import pytest

from fes.blocks._base import ParameterError
from fes.graph import Engine, Graph

from blocks_support import PerRun, block, run


def delayed(params, n_runs=1, h=0.01, duration=1.0, source=("source.ramp", {"slope": 1.0, "initial": 0.25})):
    src = block(source[0], "src", source[1], n_runs=n_runs, base_step=h)
    d = block("delay.transport", "d", params, n_runs=n_runs, base_step=h)
    res = run([src, d], [("src.y", "d.u")], duration, ["d.y", "src.y"], base_step=h)
    return res.exact["d.y"], res.exact["src.y"], d


def test_delay_is_exact_in_whole_steps_per_run():
    y, u, d = delayed({"delay": PerRun([0.05, 0.0, 0.13]), "initial": -1.0}, n_runs=3)
    for i, n in enumerate([5, 0, 13]):
        np.testing.assert_array_equal(y[i, n:], u[i, : u.shape[1] - n])
        np.testing.assert_array_equal(y[i, :n], -1.0)
    np.testing.assert_allclose(d.delay, [0.05, 0.0, 0.13])
    assert d.feedthrough["y"] == ("u",)  # one run passes through


def test_uniform_delay_reads_the_oldest_sample_and_has_no_feedthrough():
    y, u, d = delayed({"delay": 0.1})
    np.testing.assert_array_equal(y[0, 10:], u[0, :-10])
    assert d.feedthrough["y"] == ()


def test_zero_delay_passes_through():
    y, u, d = delayed({"delay": 0.0})
    np.testing.assert_array_equal(y, u)


def test_delay_breaks_an_algebraic_loop():
    g = Graph(base_step=0.01)
    g.add(block("delay.transport", "d", {"delay": 0.02, "initial": 1.0}))
    g.add(block("math.gain", "k", {"k": 0.5}))
    g.connect("d.y", "k.u")
    g.connect("k.y", "d.u")
    res = Engine(g).run(0.1, log=["d.y"])
    np.testing.assert_allclose(res.signals["d.y"][0], 0.5 ** (np.arange(11) // 2))


def test_delay_counts_its_own_samples():
    ts = 0.04
    y, u, _ = delayed({"delay": 0.08, "sample_time": ts}, duration=1.0)
    hits = y[0, ::4]
    np.testing.assert_array_equal(hits[2:], u[0, ::4][:-2])  # two samples of 0.04 s
    assert np.all(y[0, :-1].reshape(-1, 4) == y[0, :-1:4, None])


def test_delay_rounding():
    _, _, d = delayed({"delay": 0.0549})
    assert d.steps[0] == 5
    with pytest.raises(ParameterError, match="0.0549 s is not a whole number of samples of 0.01 s"):
        block("delay.transport", "d", {"delay": 0.0549, "rounding": "exact"})
    with pytest.raises(ParameterError, match="must be >= 0"):
        block("delay.transport", "d", {"delay": -0.01})


def test_delay_buffer_starts_at_the_operating_point():
    d = block("delay.transport", "d", {"delay": 0.03}, n_runs=2, operating_point={"d.u": np.array([1.0, 2.0])})
    np.testing.assert_array_equal(d.initial_discrete()["buffer"], [[1.0] * 3, [2.0] * 3])


def test_zoh_samples_and_holds():
    h = 0.01
    sine = block("source.sine", "s", {"frequency": 0.9}, base_step=h)
    zoh = block("delay.zoh", "z", {"sample_time": 0.1}, base_step=h)
    res = run([sine, zoh], [("s.y", "z.u")], 1.0, ["z.y"], base_step=h)
    y = res.exact["z.y"][0]
    t = np.arange(101) * h
    want = np.sin(2 * np.pi * 0.9 * (np.floor(t / 0.1 + 1e-9) * 0.1))
    np.testing.assert_allclose(y, want, rtol=0, atol=1e-14)
