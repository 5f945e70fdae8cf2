"""The engine's log recorder (fes.graph.engine._Recorder): what it stores is each sample's float32, in place, on
either kernel path, whatever the signals' shapes, dtypes and layouts."""

from __future__ import annotations

import mmap
import os

import numpy as np
import pytest

from fes import kernels
from fes.graph.engine import _Recorder


@pytest.fixture
def mode():
    saved = kernels.mode()
    yield kernels.use
    kernels.use(saved)


@pytest.mark.parametrize("kernel_mode", ["numba", "numpy"])
@pytest.mark.parametrize("n_log", [1, 31, 32, 70, 150])
@pytest.mark.parametrize("block", [16, 64])
def test_recorder_stores_each_sample_as_float32(mode, kernel_mode, n_log, block, monkeypatch):
    """Scalar and vector signals, float64, float32 and bool values, a strided view, and a sample given as one
    value for every run (broadcast, as an assignment would): the logs are the samples cast to float32, in
    staged blocks of 16 samples or of 64 (a small batch's)."""
    if kernel_mode == "numba" and not kernels.HAVE_NUMBA:
        pytest.skip("numba is not installed")
    mode(kernel_mode)
    if block == 16:
        monkeypatch.setattr(_Recorder, "STAGE_BYTES", 0)
    n = 5
    shapes = {"a.x": (), "b.y": (3,), "c.z": (), "d.w": (2, 2)}
    rng = np.random.default_rng(1)
    rec = _Recorder(shapes, n, n_log)
    assert rec._block == min(block, n_log)
    want = {name: np.empty((n, n_log, *shape), dtype=np.float32) for name, shape in shapes.items()}
    for j in range(n_log):
        wide = rng.normal(size=(n, 4)) * 1e3
        sig = {
            ("a", "x"): wide[:, 1],  # a column of a wider array: strided
            ("b", "y"): rng.normal(size=(n, 3)).astype(np.float32),
            ("c", "z"): rng.normal(size=n) > 0,
            ("d", "w"): rng.normal(size=(n, 2, 2)),
        }
        if j == 3:
            sig[("c", "z")] = np.array([2.5])  # one value for all runs
        for (b, p), v in sig.items():
            want[f"{b}.{p}"][:, j] = v
        rec.record(sig)
    logs = rec.finish()
    assert logs.keys() == want.keys()
    for name, log in logs.items():
        assert log.dtype == np.float32 and log.shape == want[name].shape
        np.testing.assert_array_equal(log, want[name], err_msg=name)


def test_the_staged_block_grows_only_while_it_stays_small():
    per_sample = 70 * 512 * 4  # (bytes) the bench's 54 signals, 70 values a run, at 512 runs
    assert _Recorder._block_samples(per_sample) == 64
    assert _Recorder._block_samples(4 * per_sample) == 48  # 2,048 runs
    assert _Recorder._block_samples(16 * per_sample) == 16  # 8,192 runs: a block of 37 MB at 16 samples
    assert _Recorder._block_samples(64) == 64


def test_recorder_without_signals(mode):
    rec = _Recorder({}, 4, 40)
    for _ in range(40):
        rec.record({})
    assert rec.finish() == {}


def test_logs_are_separate_arrays_of_one_aligned_buffer():
    """Each log is a C-ordered array of its own memory on a cache line of its own."""
    shapes = {"a.x": (), "b.y": (3,), "c.z": (), "d.w": (2, 2)}
    for n_runs, n_log, big in ((5, 7, False), (512, 3001, True)):
        logs = _Recorder(shapes, n_runs, n_log).finish()
        arrays = list(logs.values())
        for name, log in logs.items():
            assert log.flags.c_contiguous and log.flags.writeable
            assert log.shape == (n_runs, n_log, *shapes[name])
            assert log.ctypes.data % 64 == 0
        for i, a in enumerate(arrays):
            for b in arrays[i + 1:]:
                assert not np.shares_memory(a, b)
        if big:
            assert arrays[0].ctypes.data % 4096 == 0


@pytest.mark.skipif(not hasattr(mmap, "MAP_POPULATE"), reason="Linux's MAP_POPULATE")
def test_logs_of_some_megabytes_are_written_without_page_faults():
    """The pages of a large log are present before the simulation writes them: filling 55 MB of logs (some
    13,500 pages of 4 KiB) takes next to no page fault, where a mapping left to fault takes one a page."""
    import resource

    def faults():
        return resource.getrusage(resource.RUSAGE_SELF).ru_minflt

    shapes = {"a.x": (), "b.y": (3,), "c.z": (), "d.w": (2, 2)}
    logs = _Recorder(shapes, 512, 3001).finish()
    pages = sum(log.nbytes for log in logs.values()) // 4096
    before = faults()
    for log in logs.values():
        log[...] = 1.0
    assert faults() - before < pages // 100
    lazy_pages = mmap.mmap(-1, pages * 4096, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    if hasattr(mmap, "MADV_NOHUGEPAGE"):  # 4 KiB pages, one fault each, where huge pages are on for all
        lazy_pages.madvise(mmap.MADV_NOHUGEPAGE)
    lazy = np.frombuffer(lazy_pages, np.float32)
    before = faults()
    lazy[...] = 1.0
    assert faults() - before > pages // 2  # (what the count tells apart)


@pytest.fixture
def spare(monkeypatch):
    """A pool of kept log mappings of the test's own."""
    from fes.graph import engine

    pool = engine._SpareLogs()
    monkeypatch.setattr(engine, "_SPARE", pool)
    return pool


def _big_logs(n_runs=512):
    """Logs of 24.6 MB (512 runs, 3,001 samples, four values a sample), as a recorder that has written nothing."""
    return _Recorder({"a.x": (), "b.y": (3,)}, n_runs, 3001).finish()


@pytest.mark.skipif(not hasattr(mmap, "MAP_POPULATE"), reason="Linux's MAP_POPULATE")
def test_a_later_run_writes_its_logs_into_an_earlier_run_s_mapping_once_nothing_holds_it(spare, monkeypatch):
    def mapping(logs):
        return logs["a.x"].base.base.obj  # the log, a view of the array on the mapping, a buffer of it

    first = _big_logs()
    a = mapping(first)
    del first
    again = _big_logs()
    assert mapping(again) is a  # the same pages, not populated again

    row = again["b.y"][7]  # a view of the logs, kept after the logs themselves
    del again
    other = _big_logs()
    b = mapping(other)
    assert b is not a
    del other, row
    assert mapping(_big_logs()) is b  # both free: the latest

    assert mapping(_big_logs(200)) not in (a, b)  # less than half of a kept mapping: a mapping of its own
    monkeypatch.setattr(os, "getpid", lambda: -1)  # a forked process: the parent's pages would be copied on write
    assert mapping(_big_logs()) not in (a, b)


@pytest.mark.skipif(not hasattr(mmap, "MAP_POPULATE"), reason="Linux's MAP_POPULATE")
def test_logs_in_a_reused_mapping_hold_what_the_run_recorded(spare):
    """Every sample of every log is written in the run, so a mapping's earlier contents never show."""
    n, n_log = 512, 3001
    stale = _big_logs()
    for log in stale.values():
        log[...] = np.nan
    pages = stale["a.x"].base.base.obj
    del stale, log
    rec = _Recorder({"a.x": (), "b.y": (3,)}, n, n_log)
    runs = np.arange(n, dtype=float)
    for j in range(n_log):
        rec.record({("a", "x"): runs + j, ("b", "y"): np.repeat((runs - j)[:, None], 3, axis=1)})
    logs = rec.finish()
    assert logs["a.x"].base.base.obj is pages
    np.testing.assert_array_equal(logs["a.x"], (runs[:, None] + np.arange(n_log)).astype(np.float32))
    np.testing.assert_array_equal(logs["b.y"], np.repeat((runs[:, None] - np.arange(n_log))[..., None], 3, axis=2)
                                  .astype(np.float32))
