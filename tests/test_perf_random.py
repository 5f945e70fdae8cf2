"""The compiled per-run draws (fes.kernels.random) are numpy's: the same numbers, bit for bit, whatever the path."""

from __future__ import annotations

import numpy as np
import pytest

from fes import kernels
from fes.graph.block import NoiseBuffer, RunStreams, stream_id

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


@pytest.fixture
def mode():
    saved = kernels.mode()
    yield kernels.use
    kernels.use(saved)


def _numpy_runs(seed, runs, name):
    sid = stream_id(name)
    return [np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(int(i), sid)))) for i in runs]


def test_normals_are_numpys_including_wedges_and_tail(mode):
    """A million normals over 64 streams: numpy's ziggurat rejects about 1 % of its first tries (wedges) and
    visits the tail about 260 times in that many draws; every number must be numpy's."""
    mode("numba")
    runs = np.arange(1000, 1064)
    rs = RunStreams(11, runs, "sen_p.noise")
    assert rs._states is not None  # the compiled path is in use
    got = rs.standard_normal_steps(16384)
    gens = _numpy_runs(11, runs, "sen_p.noise")
    want = np.stack([g.standard_normal(16384) for g in gens], axis=1)
    np.testing.assert_array_equal(got, want)
    assert np.abs(want).max() > 3.6541528853610088  # the tail was drawn
    # and the streams go on in step with numpy's
    np.testing.assert_array_equal(rs.standard_normal((3, 2)), np.stack([g.standard_normal((3, 2)) for g in gens]))
    np.testing.assert_array_equal(rs.uniform((5,)), np.stack([g.random(5) for g in gens]))


def test_seeded_states_are_numpys_seeding():
    """The generators' states seeded for all runs at once (fes.kernels.random.seeded_states) are those numpy's
    ``PCG64(SeedSequence(seed, spawn_key=(run, stream)))`` gives: seeds of one to four 32-bit words and more
    (the pool padded or overflowed), run indices of one and two words, in any order."""
    from fes.kernels import random as kr

    runs = np.array([0, 1, 7, 2**32 - 1, 2**32, 3, 2**40 + 5, 2**63 - 1])
    for seed in (0, 1, 20261224, 2**32 + 5, 2**100 + 3, 2**150 + 1):
        for stream in (0, 7, stream_id("sen_p.noise"), 2**33 + 1):
            want = [kr.state_words(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(int(r), stream))))
                    for r in runs]  # fmt: skip
            np.testing.assert_array_equal(kr.seeded_states(seed, runs, stream), np.stack(want),
                                          err_msg=f"seed {seed}, stream {stream}")  # fmt: skip
    assert kr.seeded_states(3, np.arange(0), 5).shape == (0, 4)
    with pytest.raises(ValueError, match="non-negative"):
        kr.seeded_states(3, np.array([2, -1]), 5)


def test_paths_agree_and_hand_over(mode):
    """Both paths give the same numbers in every shape; ``generators`` hands the compiled states to numpy."""
    runs = np.array([3, 17, 2**40])
    mode("numba")
    a = RunStreams(5, runs, "turb.turbulence")
    mode("numpy")
    b = RunStreams(5, runs, "turb.turbulence")
    assert a._states is not None and b._states is None
    for call, args in [("standard_normal_steps", (37, (4,))), ("standard_normal", ((6,),)), ("uniform_steps", (9,)),
                       ("standard_normal", ((),)), ("uniform", ((2, 2),))]:
        np.testing.assert_array_equal(getattr(a, call)(*args), getattr(b, call)(*args), err_msg=call)
    ga, gb = a.generators, b.generators
    np.testing.assert_array_equal(ga[2].standard_normal(10), gb[2].standard_normal(10))
    np.testing.assert_array_equal(a.standard_normal((4,))[:2], b.standard_normal((4,))[:2])


def test_noise_buffer_is_batch_invariant(mode):
    """A run's white noise is the same alone and inside a batch, on the compiled path."""
    mode("numba")
    batch = NoiseBuffer(RunStreams(2, np.arange(6), "w.turbulence"), (4,), block_steps=50)
    alone = NoiseBuffer(RunStreams(2, np.array([4]), "w.turbulence"), (4,), block_steps=50)
    for _ in range(120):  # over two refills
        np.testing.assert_array_equal(batch.next()[4], alone.next()[0])


def test_normals_rows_draw_each_stream_into_its_row(mode):
    """The bank draw (fes.kernels.random.normals_rows): each stream's next numbers, in step order, into its
    own row of one array; the rows of no stream are left as they were."""
    from fes.kernels import random as kr

    mode("numba")
    runs = np.arange(50, 114)
    names = ["a.noise", "b.noise", "c.noise"]
    states = np.stack([RunStreams(3, runs, name)._states.T for name in names])  # (streams, 4, runs)
    out = np.full((700, 5, len(runs)), 7.0)
    kr.normals_rows(states, np.array([4, 0, 2]), out[:300])
    kr.normals_rows(states, np.array([4, 0, 2]), out[300:])  # and the streams go on
    for name, row in zip(names, (4, 0, 2)):
        want = np.stack([g.standard_normal(700) for g in _numpy_runs(3, runs, name)], axis=1)
        np.testing.assert_array_equal(out[:, row], want, err_msg=name)
    assert np.abs(out[:, [4, 0, 2]]).max() > 3.6541528853610088  # the tail was drawn
    assert np.all(out[:, [1, 3]] == 7.0)


@pytest.mark.parametrize("kernel_mode", ["numba", "numpy"])
def test_white_bank_rows_are_the_members_sequences(mode, kernel_mode):
    """A fused group's noise bank (fes.systems.sensor.WhiteBank) gives, row by row, each member's own white
    sequence (zeros for a member without noise), whatever the order of the steps asked: the same step
    twice, a jump ahead, a restart from step 0."""
    from fes.graph.block import BlockContext
    from fes.systems.sensor import WhiteBank, WhiteSequence

    mode(kernel_mode)
    runs = np.array([3, 9, 1, 40, 2])
    ctxs = [BlockContext(name=f"s{i}", n_runs=5, base_step=0.01, seed=4, run_indices=runs) for i in range(4)]
    bank = WhiteBank([ctxs[0], None, ctxs[2], ctxs[3]], "noise", 5)
    alone = [WhiteSequence(c, "noise") for c in ctxs]
    for k in [0, 1, 1, 2, 70, 71, 200, 5, 6, 0, 130]:
        got = bank(k).copy()
        assert got.shape == (4, 5)
        for m in (0, 2, 3):
            np.testing.assert_array_equal(got[m], alone[m](k), err_msg=f"member {m}, step {k}")
        assert not got[1].any()
