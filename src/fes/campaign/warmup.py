"""Warming the JIT cache on a campaign's workers, the compilation shared among them.

With a cold cache (a fresh install, another Python or numba, a kernel changed) every worker of a campaign
compiles every kernel its first chunk calls, the same ones on every core: some 70 s for a fault scenario of
the benchmark with the three reference designs, two thirds of it RCAM's step. Before their first chunks the
workers fly a small copy of one chunk instead (two runs, a few steps), each compiling a share:

- the first worker the whole loop, RCAM's kernels first in the pass, and holds a lock meanwhile;
- the second the parts of RCAM's kernels that the first gets to last (:func:`fes.kernels.rcam.compile_aside`)
  and a faulty actuator's step (:func:`fes.kernels.servo.compile_aside`), then the loop with RCAM on its numpy
  path (:func:`fes.kernels.held_back`), which puts the other kernels in the cache before the first worker
  reaches them; it then waits for the lock, and loads RCAM's step from the cache instead of compiling it too;
- any other worker waits for the lock.

Local worker processes get their shares through their pipes, Dask workers as tasks bound to each worker that
has joined, with the lock in each host's temporary folder (:func:`fes.campaign._dask.warm_up`): the workers of
one host that share an install share the compilation, those on other hosts each compile what they fly.

Nothing is shared but numba's cache on disk, so the results are what they would have been. With a warm
cache a warm-up costs a worker the small copy's assembly, some tenths of a second. A warm-up that fails is
ignored: the chunk it copies reports any real problem.
"""

from __future__ import annotations

import contextlib
import os
import time
from dataclasses import dataclass, replace

from .worker import ChunkTask, describe_exception, simulate_chunk

#: runs and flight time (s) of the small copy of a chunk: every block is called at least once, the designs and
#: control laws at their first samples, the logs flushed
RUNS, DURATION = 2, 0.05


@dataclass(frozen=True)
class WarmUp:
    """A worker's share of the warm-up: ``part`` 0, 1 or more (see the module), the small ``task`` it flies
    and the ``lock`` file that the first part holds (None: no waiting)."""

    task: ChunkTask
    part: int
    lock: str | None = None


def small_copy(task: ChunkTask) -> ChunkTask:
    """``task`` with its first :data:`RUNS` runs and :data:`DURATION` of flight."""
    k = min(RUNS, task.n_runs)
    return replace(task, runs=task.runs[:k], cases=task.cases[:k],
                   unit_points=None if task.unit_points is None else task.unit_points[:k],
                   nominal=None if task.nominal is None else task.nominal[:k], duration=min(task.duration, DURATION))


def shares(task: ChunkTask, workers: int, lock: str | None) -> list[WarmUp]:
    """One :class:`WarmUp` per worker, for the chunk ``task``; none for a single worker (nothing to share), nor
    on the numpy path (nothing to compile)."""
    from .. import kernels

    if workers < 2 or not kernels.enabled():
        return []
    small = small_copy(task)
    return [WarmUp(small, part, lock) for part in range(workers)]


def warm(db, share: WarmUp) -> tuple[float, str]:
    """Do ``share`` (in a worker process): the seconds it took, and the error that stopped it ("" if none)."""
    from .. import kernels

    t0 = time.perf_counter()
    error = ""
    try:
        if share.part == 0:
            with _locked(share.lock, exclusive=True):
                simulate_chunk(db, share.task)
        else:
            if share.part == 1:
                if kernels.enabled():
                    from ..kernels import rcam, servo

                    rcam.compile_aside()  # the parts of RCAM's kernels that the first share gets to last
                    servo.compile_aside()  # a faulty actuator's step and sensor's hit, which it may not fly
                with kernels.held_back("rcam"):
                    simulate_chunk(db, share.task)
            with _locked(share.lock, exclusive=False):
                pass
    except Exception as exc:  # noqa: BLE001 - a warm-up only saves time; the chunks report real errors
        error = describe_exception(exc)
    return time.perf_counter() - t0, error


@contextlib.contextmanager
def _locked(path: str | None, exclusive: bool):
    """Hold an advisory lock on ``path`` (shared or exclusive); nothing where there is no path or no ``fcntl``."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no waiting, at worst a kernel compiled twice
        fcntl = None
    if path is None or fcntl is None:
        yield
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH)
        yield
    finally:
        os.close(fd)  # (releases the lock)
