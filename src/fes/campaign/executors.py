"""Executors: where chunks of runs are simulated. Serial (in the driver), local processes, or Dask.

All three behind one interface (:class:`Executor`): ``start(payload)`` once, then ``map(tasks)`` yields a
:class:`~fes.campaign.worker.ChunkResult` per task as chunks finish, in any order, and ``close()``. The driver
alone writes results, so an executor only computes. A chunk whose worker dies is re-queued up to
``max_attempts`` times in all, then returned as a failed chunk; an error inside a chunk is not retried (it
would happen again) and fails its runs with the message.

Workers get the database once (pickled, so a database built in Python works as well as one loaded from
files) and import the plugin modules that register extra blocks. BLAS and OpenMP pools are pinned to one
thread per worker: the variables are set in the environment each worker process starts with, before it
imports numpy, since runs are parallel over processes and nested threads only compete for the cores.
Local processes warm numba's cache before their first chunks, sharing the compilation out
(``warm_up(task)``, :mod:`fes.campaign.warmup`).
"""

from __future__ import annotations

import collections
import contextlib
import multiprocessing
import multiprocessing.connection
import os
import pickle
import signal
import sys
import tempfile
import threading
import uuid
from dataclasses import dataclass, field, replace
from typing import Iterable, Iterator

from ..errors import FesError, UsageError

#: thread-pool variables of the BLAS and OpenMP libraries numpy and scipy may use
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                    "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


@dataclass
class WorkerPayload:
    """What every worker needs before its first chunk: the database and the plugin modules to import; for
    workers on other machines, the contents of the files they read by the driver's paths (:mod:`fes.files`)."""

    db: object
    plugins: tuple[str, ...] = field(default_factory=tuple)
    files: dict[str, bytes] = field(default_factory=dict)


@contextlib.contextmanager
def pinned_threads():
    """Set every :data:`THREAD_VARIABLES` to 1 while processes are started (they inherit the environment)."""
    saved = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    os.environ.update({k: "1" for k in THREAD_VARIABLES})
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@contextlib.contextmanager
def interrupts_ignored():
    """Ignore Ctrl-C (SIGINT) while processes are started: they inherit the disposition, and Python leaves an
    ignored SIGINT ignored. For a LocalCluster's workers, which are in the driver's process group, so a Ctrl-C
    at the terminal reaches them too: each would print a traceback of its own, where the driver says once that
    it was interrupted and closes the cluster, which stops them. (Only the main thread may set a handler.)"""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    saved = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:  # (None: a handler not set from Python, which cannot be put back; the default then)
        signal.signal(signal.SIGINT, signal.SIG_DFL if saved is None else saved)


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class Executor:
    """Runs chunk tasks and yields their results as they finish."""

    name = "executor"
    workers = 1

    def start(self, payload: WorkerPayload) -> None:
        raise NotImplementedError

    def map(self, tasks: Iterable) -> Iterator:
        raise NotImplementedError

    def warm_up(self, task) -> None:
        """Have the workers warm the JIT cache on a small copy of the chunk ``task`` before their first chunks,
        the compilation shared among them (:mod:`fes.campaign.warmup`); by default nothing."""

    def close(self) -> None:
        pass

    def describe(self) -> dict:
        return {"executor": self.name, "workers": self.workers}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class SerialExecutor(Executor):
    """Every chunk in the driver's own process, one after the other (debugging, small campaigns)."""

    name = "serial"

    def start(self, payload: WorkerPayload) -> None:
        from ..plugins import import_plugins

        import_plugins(payload.plugins)
        self._db = payload.db

    def map(self, tasks: Iterable) -> Iterator:
        from .worker import run_task

        for task in tasks:
            yield run_task(self._db, task)


# -- local processes --------------------------------------------------------------------------------------


def _process_main(conn) -> None:
    """Entry point of a worker process: set up once, then simulate the chunks the driver sends."""
    try:
        payload: WorkerPayload = pickle.loads(conn.recv_bytes())
        from ..graph.block import registered_types
        from ..plugins import import_plugins
        from .warmup import WarmUp, warm
        from .worker import run_task, worker_label

        import_plugins(payload.plugins)
        registered_types()  # import every block module now, while the driver is still planning
    except BaseException as exc:  # report set-up problems (a plugin that does not import) to the driver
        conn.send(("setup_error", f"{type(exc).__name__}: {exc}"))
        return
    conn.send(("ready", worker_label()))
    try:
        while True:
            try:
                task = conn.recv()
            except EOFError:
                return
            if task is None:
                return
            if isinstance(task, WarmUp):  # no reply: the driver has sent the first chunk already
                warm(payload.db, task)
                continue
            conn.send(("result", run_task(payload.db, task)))
    except KeyboardInterrupt:  # Ctrl-C reaches the whole process group: the driver says so, once, and keeps
        return  # the chunks finished so far; a worker's traceback would only repeat it
    except (BrokenPipeError, ConnectionResetError):  # the driver has gone (stopped, or interrupted again while
        return  # it let its workers go): there is no one to send the chunk to, and its shard is not written


@dataclass
class _Worker:
    process: multiprocessing.Process
    conn: multiprocessing.connection.Connection
    ready: bool = False
    task: object = None
    label: str = ""


class ProcessExecutor(Executor):
    """Local worker processes (started with ``spawn``, so each imports numpy with its threads pinned).

    Parameters
    ----------
    workers:
        Number of processes (default: the cores available).
    max_attempts:
        Times a chunk is tried when its worker dies (killed, out of memory, a crash in native code) before it
        is recorded as failed.
    """

    name = "processes"

    def __init__(self, workers: int | None = None, max_attempts: int = 3):
        self.workers = default_workers() if workers is None else int(workers)
        if self.workers < 1:
            raise UsageError(f"--workers must be at least 1, got {self.workers}")
        self.max_attempts = max(1, int(max_attempts))
        # spawn: a fresh interpreter with the driver's environment as it is now (thread pools pinned) and
        # nothing else of the driver's state; a forkserver would hand out the environment it started with
        self._ctx = multiprocessing.get_context("spawn")
        self._pool: list[_Worker] = []
        self._payload = b""
        self.restarts = 0
        self._stillborn = 0
        self._lock: str | None = None

    def start(self, payload: WorkerPayload) -> None:
        self._payload = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
        with pinned_threads():
            for _ in range(self.workers):
                self._pool.append(self._spawn())

    def warm_up(self, task) -> None:
        from .warmup import shares

        todo = shares(task, len(self._pool), None)
        if todo and self._lock is None:  # the lock file the first share holds, made only where there are shares
            fd, self._lock = tempfile.mkstemp(prefix="fes-warm-up-", suffix=".lock")
            os.close(fd)
        for w, share in zip(self._pool, todo):
            share = replace(share, lock=self._lock)
            try:
                w.conn.send(share)  # read after the worker's set-up, before its first chunk
            except (BrokenPipeError, OSError):
                pass  # it died: map() starts another, which does without

    def _spawn(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        # not a daemon, so that a design isolated in a process of its own can start one; a worker whose driver
        # is gone reads the end of its pipe and exits
        p = self._ctx.Process(target=_process_main, args=(child,), daemon=False, name="fes-campaign-worker")
        with pinned_threads():
            p.start()
        child.close()
        try:
            parent.send_bytes(self._payload)
        except (BrokenPipeError, OSError):
            pass  # it died before reading: map() sees its sentinel and deals with it
        return _Worker(p, parent)

    def map(self, tasks: Iterable) -> Iterator:
        from .worker import ChunkResult

        queue = collections.deque()
        source = iter(tasks)
        attempts: dict[int, int] = collections.defaultdict(int)
        exhausted = False

        def feed():
            """Give every ready, idle worker its next chunk (before the driver writes anything)."""
            nonlocal exhausted
            for w in self._pool:
                if w.ready and w.task is None:
                    if not queue and not exhausted:
                        try:
                            queue.append(next(source))
                        except StopIteration:
                            exhausted = True
                    if queue:
                        w.task = queue.popleft()
                        attempts[w.task.chunk] += 1
                        try:
                            w.conn.send(w.task)
                        except (BrokenPipeError, OSError):
                            pass  # it died: the wait below sees it

        while True:
            feed()
            busy = [w for w in self._pool if w.task is not None or not w.ready]
            if exhausted and not queue and not any(w.task is not None for w in self._pool):
                return
            waitables = {}
            for w in busy:
                waitables[w.conn] = w
                waitables[w.process.sentinel] = w
            ready = multiprocessing.connection.wait(list(waitables))
            handled = set()
            for obj in ready:
                w = waitables[obj]
                if id(w) in handled:
                    continue
                handled.add(id(w))
                msg = None
                if obj is w.conn or w.conn.poll():
                    try:
                        msg = w.conn.recv()
                    except (EOFError, OSError):
                        msg = None
                if msg is None:
                    # the process died: charge its chunk and start another worker in its place
                    w.process.join(timeout=5)
                    code = w.process.exitcode
                    self._pool.remove(w)
                    w.conn.close()
                    task, w.task = w.task, None
                    self._pool.append(self._spawn())
                    self.restarts += 1
                    if task is not None:
                        how = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
                        if attempts[task.chunk] < self.max_attempts:
                            queue.appendleft(task)
                        else:
                            yield ChunkResult.failed(task, f"the worker process died running this chunk "
                                                     f"{attempts[task.chunk]} times (last: {how})",
                                                     attempts=attempts[task.chunk])
                    if task is None and not w.ready:
                        self._stillborn += 1
                        if self._stillborn > self.max_attempts * self.workers:
                            raise FesError(f"worker processes die as they start (exit code {code}); the "
                                           "error they printed is above")
                    continue
                kind = msg[0]
                if kind == "setup_error":
                    raise FesError(f"a worker process could not start: {msg[1]}")
                if kind == "ready":
                    w.ready, w.label = True, msg[1]
                elif kind == "result":
                    result = msg[1]
                    result.attempts = attempts[w.task.chunk]
                    w.task = None
                    feed()  # the worker computes its next chunk while the driver writes this one
                    yield result

    def close(self) -> None:
        for w in self._pool:
            try:
                w.conn.send(None)
            except (BrokenPipeError, OSError):
                pass
        for w in self._pool:
            w.process.join(timeout=2)
            if w.process.is_alive():
                w.process.terminate()
                w.process.join(timeout=2)
            if w.process.is_alive():  # pragma: no cover - a worker ignoring SIGTERM
                w.process.kill()
                w.process.join()
            w.conn.close()
        self._pool = []
        if self._lock is not None:
            with contextlib.suppress(OSError):
                os.remove(self._lock)
            self._lock = None


# -- Dask -------------------------------------------------------------------------------------------------

class ClusterError(FesError):
    """The cluster failed the campaign (a lost scheduler), not the campaign's runs: the chunks finished so far
    are kept for ``--resume``."""

    exit_code = 1


class DaskExecutor(Executor):
    """Dask distributed: a running scheduler (``tcp://HOST:PORT``) or a LocalCluster of ``local_workers``.

    Dask itself re-runs the task of a worker that dies, up to ``max_attempts`` times in all on a LocalCluster
    (a remote scheduler applies its own ``distributed.scheduler.allowed-failures``), then the chunk is
    recorded as failed. The database travels to every worker (a worker plugin), so remote workers need FES
    and the plugin files, not the database files.
    """

    name = "dask"
    #: how often (s) the driver looks for workers while a campaign waits on them (it says when none is left)
    WATCH_S = 5.0

    def __init__(self, scheduler: str | None = None, local_workers: int | None = None, max_attempts: int = 3):
        if (scheduler is None) == (local_workers is None):
            raise UsageError("give a Dask scheduler address or a number of local workers, not both")
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise UsageError("Dask is not installed; install it with: pip install 'fes[dask]'") from None
        if scheduler is not None:
            problem = address_problem(scheduler)
            if problem:
                raise UsageError(f"--scheduler {scheduler}: {problem}")
        self.scheduler = scheduler
        self.local_workers = local_workers
        self.max_attempts = max(1, int(max_attempts))
        self.workers = local_workers or 0
        self._cluster = None
        self._client = None
        self._plugin = None
        self._warming: list = []  # the warm-up's futures, held until the campaign ends (a released one is dropped)
        self._client_log_level: int | None = None  # the client logger's level before start() (restored by close)

    def start(self, payload: WorkerPayload) -> None:
        import logging

        import dask
        from distributed import Client, LocalCluster

        if self.local_workers is not None:
            if self.local_workers < 1:
                raise UsageError(f"--dask-local needs at least 1 worker, got {self.local_workers}")
            dask.config.set({"distributed.scheduler.allowed-failures": self.max_attempts - 1})
            with pinned_threads(), interrupts_ignored():
                self._cluster = LocalCluster(n_workers=self.local_workers, threads_per_worker=1, processes=True,
                                             dashboard_address=":0", silence_logs=logging.ERROR)
            self._client = Client(self._cluster)
        else:
            # the client's own log line on a lost scheduler ("Failed to reconnect ...") would repeat what the
            # campaign says of it (ClusterError): its errors are told by the campaign, until close()
            client_log = logging.getLogger("distributed.client")
            self._client_log_level = client_log.level
            client_log.setLevel(logging.CRITICAL)
            try:
                self._client = Client(self.scheduler, timeout=10)
            except (OSError, TimeoutError, ValueError) as exc:
                raise UsageError(f"cannot connect to the Dask scheduler at {self.scheduler}: {exc}") from None
            joined = len(self._joined())
            if not joined:
                print(f"fes: no worker has joined the Dask scheduler at {self.scheduler} yet; the campaign starts "
                      "when one does (Ctrl-C stops it)", file=sys.stderr)
            self.workers = max(1, joined)
        from .. import files
        from ._dask import CampaignPayload

        # the plugin, design and filter files go with the database: a worker elsewhere may not have them
        payload = replace(payload, files=files.gather(payload.db, payload.plugins))
        # a name of this campaign's own: another campaign on the same scheduler installs its own payload
        self._plugin = f"fes-campaign-{uuid.uuid4().hex}"
        self._client.register_plugin(CampaignPayload(pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL),
                                                     self._plugin))

    def _joined(self) -> dict:
        """The workers that have joined, by address: all of them (some versions of distributed list five unless
        asked for more; older ones take no such argument)."""
        try:
            info = self._client.scheduler_info(n_workers=-1)
        except TypeError:
            info = self._client.scheduler_info()
        return info.get("workers", {})

    def warm_up(self, task) -> None:
        """A share of the warm-up (:mod:`fes.campaign.warmup`) for each worker that has joined, before its first
        chunk; the workers of one host share the lock in their temporary folder (and, where they share an
        install, the compilation), those on other hosts each compile what they fly."""
        from ._dask import warm_up
        from .warmup import shares

        workers = sorted(self._joined())
        lock = f"fes-warm-up-{self._plugin}.lock"
        for address, share in zip(workers, shares(task, len(workers), lock)):
            self._warming.append(self._client.submit(warm_up, share, self._plugin, workers=[address],
                                                     allow_other_workers=False, pure=False, retries=0,
                                                     priority=1))

    def map(self, tasks: Iterable) -> Iterator:
        from distributed import as_completed

        from ._dask import run_chunk

        source = iter(tasks)
        futures = {}

        def window():  # two chunks in flight per worker, as many as have joined by now (a cluster that scales)
            if self._cluster is None:
                self.workers = max(1, len(self._joined()), self.workers)
            return max(2, 2 * self.workers)

        def submit(n):
            for task in source:
                fut = self._client.submit(run_chunk, task, self._plugin, pure=False, retries=0)
                futures[fut.key] = task
                pending.add(fut)
                n -= 1
                if n <= 0:
                    return

        pending = as_completed()
        submit(window())
        stop = threading.Event()
        watch = threading.Thread(target=self._watch_workers, args=(stop,), daemon=True, name="fes-dask-workers")
        watch.start()
        try:
            yield from self._results(pending, futures, submit, window)
        finally:
            stop.set()
            watch.join(timeout=1.0)

    def _watch_workers(self, stop: threading.Event) -> None:
        """Say on standard error when the scheduler has no worker left (the campaign waits for one, silent
        otherwise), and when one has joined again."""
        alone = False
        while not stop.wait(self.WATCH_S):
            try:
                n = len(self._joined())
            except Exception:  # noqa: BLE001 - a lost scheduler: the campaign's own loop says so
                return
            if (n == 0) != alone:
                alone = n == 0
                where = self.scheduler or "the local cluster"
                print(f"fes: no worker is left on the Dask scheduler at {where}; the campaign goes on when one "
                      "joins (Ctrl-C stops it, the finished chunks kept)" if alone else
                      f"fes: {n} worker(s) on the Dask scheduler at {where} again", file=sys.stderr, flush=True)

    def _results(self, pending, futures, submit, window) -> Iterator:
        from .worker import ChunkResult

        for fut in pending:
            task = futures.pop(fut.key)
            try:
                result = fut.result()
            except Exception as exc:
                if type(exc).__name__ != "KilledWorker":
                    # a chunk's own failures come back as its results (worker.run_task): this is Dask's, a lost
                    # scheduler or connection, which says nothing of the runs: stop, the finished chunks kept
                    first = (str(exc).splitlines() or [""])[0]
                    raise ClusterError(f"the Dask cluster stopped serving the campaign ({type(exc).__name__}: "
                                       f"{first})") from None
                tries = getattr(exc, "allowed_failures", self.max_attempts - 1) + 1  # the scheduler's setting
                result = ChunkResult.failed(task, f"the Dask worker died running this chunk, on each of {tries} "
                                            "tries (KilledWorker)", attempts=tries)
            fut.release()
            submit(max(1, window() - len(futures)))
            yield result

    def describe(self) -> dict:
        return {"executor": self.name, "workers": self.workers,
                "scheduler": self.scheduler or f"LocalCluster({self.local_workers})"}

    def close(self) -> None:
        for fut in self._warming:
            fut.release()
        self._warming = []
        if self._client is not None:
            if self._plugin is not None and self._cluster is None:  # a scheduler that others go on using
                with contextlib.suppress(Exception):  # (a lost scheduler: nothing to take back)
                    self._client.unregister_worker_plugin(self._plugin)
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None
        if self._client_log_level is not None:
            import logging

            logging.getLogger("distributed.client").setLevel(self._client_log_level)
            self._client_log_level = None


def address_problem(address: str) -> str | None:
    """What is wrong with a Dask scheduler address (``tcp://HOST:PORT``, or ``tls://``...), or None: told at
    once, where a connection to a port that cannot exist would wait for its timeout."""
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port
    from distributed.comm.registry import backends

    expected = "expected SCHEME://HOST:PORT, such as tcp://scheduler.example.org:8786"
    try:
        scheme, location = parse_address(address)
    except ValueError as exc:
        return f"{exc}; {expected}"
    if scheme not in backends:
        return f"unknown scheme {scheme!r} (Dask knows {', '.join(sorted(backends))}); {expected}"
    if scheme not in ("tcp", "tls", "ws", "wss"):
        return None
    try:
        host, port = parse_host_port(location)
    except ValueError:
        return f"{location!r} is not HOST:PORT with a whole port number; {expected}"
    if not host:
        return f"no host; {expected}"
    if not 1 <= port <= 65535:
        return f"port {port} is not between 1 and 65535; {expected}"
    return None


def make_executor(workers: int | None = None, scheduler: str | None = None, dask_local: int | None = None,
                  serial: bool = False, max_attempts: int = 3) -> Executor:
    """The executor the command-line options ask for (default: local processes, one per core)."""
    chosen = sum(x is not None for x in (workers, scheduler, dask_local)) + bool(serial)
    if chosen > 1:
        raise UsageError("choose one of --serial, --workers, --scheduler and --dask-local")
    if serial:
        return SerialExecutor()
    if scheduler is not None or dask_local is not None:
        return DaskExecutor(scheduler=scheduler, local_workers=dask_local, max_attempts=max_attempts)
    return ProcessExecutor(workers, max_attempts=max_attempts)
