"""The workers' warm-up of the JIT cache (fes.campaign.warmup): small copies of a chunk, the shares, the lock."""

from __future__ import annotations

import dataclasses
import threading
import time

import numpy as np
import pytest

from fes import kernels
from fes.campaign import warmup
from fes.campaign.runner import plan_campaign, warm_up_chunk
from fes.campaign.spec import CampaignSpec
from fes.db import load


@pytest.fixture(scope="module")
def benchmark_chunk():
    """The shipped database and the first chunk of its benchmark campaign with sampled runs."""
    db = load()
    plan = plan_campaign(db, CampaignSpec.from_db(db, "benchmark"))
    task = warm_up_chunk(plan, range(len(plan.layout.chunks)))
    assert task.unit_points is not None  # sampled runs: their noise draws compile too
    return db, task


@pytest.mark.skipif(not kernels.enabled(), reason="the compiled kernels are not in use")
def test_each_worker_gets_a_share_of_a_small_copy_of_the_chunk(benchmark_chunk, tmp_path):
    _, task = benchmark_chunk
    assert warmup.shares(task, 1, None) == []  # one worker: nothing to share
    saved = kernels.use("numpy")
    try:
        assert warmup.shares(task, 2, None) == []  # nothing to compile
    finally:
        kernels.use(saved)
    shares = warmup.shares(task, 3, str(tmp_path / "lock"))
    assert [s.part for s in shares] == [0, 1, 2]
    small = shares[0].task
    assert small.n_runs == warmup.RUNS < task.n_runs and small.duration == warmup.DURATION
    np.testing.assert_array_equal(small.cases, task.cases[:warmup.RUNS])
    np.testing.assert_array_equal(small.unit_points, task.unit_points[:warmup.RUNS])
    assert (small.scenario, small.designs, small.log) == (task.scenario, task.designs, task.log)


def test_the_first_share_flies_the_loop_and_the_second_leaves_rcam_to_it(benchmark_chunk, tmp_path, monkeypatch):
    db, task = benchmark_chunk
    shares = warmup.shares(task, 2, str(tmp_path / "lock"))
    for share in shares:  # the real small flights, in this process
        seconds, error = warmup.warm(db, share)
        assert error == "" and seconds > 0
    seen = []
    monkeypatch.setattr(warmup, "simulate_chunk", lambda db, t: seen.append((t, kernels.enabled("rcam"))))
    for share in shares:
        warmup.warm(db, share)
    assert [t for t, _ in seen] == [shares[0].task, shares[1].task]
    assert [rcam for _, rcam in seen] == [kernels.enabled(), False]
    assert kernels.enabled("rcam") == kernels.enabled()  # held back only meanwhile


def test_a_share_that_fails_says_why_and_raises_nothing(benchmark_chunk):
    db, task = benchmark_chunk
    share = warmup.shares(task, 2, None)[0]
    bad = warmup.WarmUp(warmup.small_copy(dataclasses.replace(task, scenario="no_such_scenario")), 0)
    assert warmup.warm(db, share)[1] == ""
    assert "no_such_scenario" in warmup.warm(db, bad)[1]


def test_the_other_shares_wait_for_the_first(benchmark_chunk, tmp_path):
    db, task = benchmark_chunk
    lock = str(tmp_path / "lock")
    share = warmup.shares(task, 3, lock)[2]  # a third worker: nothing to fly, only the wait
    held = threading.Event()

    def first():
        with warmup._locked(lock, exclusive=True):
            held.set()
            time.sleep(0.5)

    thread = threading.Thread(target=first)
    thread.start()
    held.wait()
    seconds, error = warmup.warm(db, share)
    thread.join()
    assert error == "" and seconds >= 0.4


def test_rcam_held_back_takes_its_numpy_path():
    from fes.aircraft.rcam import RcamBlock
    from fes.graph.block import BlockContext, Params

    def kernel():
        return RcamBlock(Params(), BlockContext("rcam", 2, 0.01))._kernel

    with kernels.held_back("rcam"):
        assert kernel() is None
        assert kernels.enabled("servo") == kernels.enabled()
    assert (kernel() is not None) == kernels.enabled()


_ASIDE_THEN_STEP = """
import numpy as np
from fes.aircraft.rcam import RcamConstants
from fes.kernels import rcam as kr

kr.compile_aside()
n = 3
x = np.zeros((n, 14))
x[:, 0], x[:, 11], x[-1, 6] = 80.0, 1000.0, 5.0  # the last run outside the fast functions' domains
ports = {name: np.zeros(n) for name in kr._CONTROL_PORTS}
ports.update({p: np.zeros((n, 3)) for p in ("wind", "gust", "gust_rates")})
kernel = kr.RcamKernel(RcamConstants(), n)
kernel.outputs(0.0, x, ports)
kernel.rk4_step(0.0, 0.01, x, ports)
print(len(kr._stage_fallback.signatures), len(kr.outputs.signatures))
"""


@pytest.mark.slow
@pytest.mark.skipif(not kernels.enabled(), reason="the compiled kernels are not in use")
def test_rcam_compiled_aside_is_what_its_step_calls(tmp_path):
    """The second share compiles part of RCAM's kernels for the first: of the very types its step then calls
    them with, so that nothing is compiled twice (a constant argument would have numba compile another). In a
    process with a cache of its own: a step loaded from the cache types none of its calls."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    out = subprocess.run([sys.executable, "-c", _ASIDE_THEN_STEP], env=env, capture_output=True, text=True,
                         timeout=600, check=True).stdout
    assert out.split() == ["1", "1"]


@pytest.mark.skipif(not kernels.enabled(), reason="the compiled kernels are not in use")
def test_a_process_pool_makes_its_warm_up_lock_file_only_for_shares(benchmark_chunk):
    """One worker has nothing to share and leaves no lock file behind; two get their shares with the lock,
    which the pool removes when it closes."""
    import os

    from fes.campaign.executors import ProcessExecutor

    class Worker:  # what warm_up uses of a worker: its pipe
        def __init__(self):
            self.conn = self
            self.sent = []

        def send(self, share):
            self.sent.append(share)

    _, task = benchmark_chunk
    pool = ProcessExecutor(workers=2)
    pool._pool = [Worker()]
    pool.warm_up(task)
    assert pool._lock is None and pool._pool[0].sent == []
    pool._pool = [Worker(), Worker()]
    pool.warm_up(task)
    lock = pool._lock
    assert lock is not None and os.path.exists(lock)
    assert [(w.sent[0].part, w.sent[0].lock) for w in pool._pool] == [(0, lock), (1, lock)]
    pool._pool = []
    pool.close()
    assert not os.path.exists(lock)
