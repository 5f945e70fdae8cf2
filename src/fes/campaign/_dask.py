"""The Dask side of :class:`fes.campaign.executors.DaskExecutor` (imported only when Dask is asked for).

The database and plugin list reach every worker through a worker plugin: the scheduler hands it to each
worker that joins, including one a nanny restarts after a crash, so a worker's death never loses the data the
other chunks need (scattered data would be lost with the last worker holding it).

A scheduler may serve several campaigns at once (two drivers, two terminals): each campaign's plugin has a
name of its own, the payload is kept under it, and each task names the payload it runs with.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import socket
import threading

from distributed.diagnostics.plugin import WorkerPlugin

#: what the plugins installed in this worker process: plugin name -> the unpickled payload
STATE: dict = {}
#: one chunk at a time in a worker process: a worker with several threads would run two chunks at once, which
#: only compete for the interpreter (a chunk's Python holds it) and share the lazy imports and JIT caches
_ONE_CHUNK = threading.Lock()


class CampaignPayload(WorkerPlugin):
    """Installs a campaign's :class:`~fes.campaign.executors.WorkerPayload` in each worker, under ``name``."""

    idempotent = False

    def __init__(self, payload: bytes, name: str):
        from .. import __version__

        self.payload = payload
        self.name = name
        self.version = __version__

    def setup(self, worker) -> None:
        from .. import __version__, files
        from ..errors import FesError
        from ..graph.block import registered_types
        from ..plugins import import_plugins

        where = f"on the Dask worker {socket.gethostname()} (working directory {os.getcwd()})"
        if __version__ != self.version:  # the same campaign gives the same bits only with the same FES
            raise FesError(f"{where}: FES {__version__}, the driver's is {self.version}; install the same version")
        payload = pickle.loads(self.payload)
        try:
            files.install(payload.files)  # the driver's files where this machine's are missing or differ
            import_plugins(payload.plugins)
        except FesError as exc:  # where it failed: this worker, not the driver
            raise FesError(f"{where}: {exc}") from None
        registered_types()
        STATE[self.name] = payload

    def teardown(self, worker) -> None:
        STATE.pop(self.name, None)


def run_chunk(task, name: str):
    """Runs on a Dask worker: simulate one chunk with the database the plugin ``name`` installed."""
    from ..errors import FesError
    from .worker import run_task

    if name not in STATE:  # a worker that joined later and failed the plugin's setup (another FES, a plugin)
        raise FesError(f"the Dask worker {socket.gethostname()} has not installed the campaign: its set-up failed "
                       "(the worker's log says why)")
    with _ONE_CHUNK:
        return run_task(STATE[name].db, task)


def warm_up(share, name: str) -> tuple[str, float, str]:
    """Runs on a Dask worker before its first chunk: its share of the JIT cache's warm-up
    (:func:`fes.campaign.warmup.warm`), with the lock file ``share.lock`` (a bare name) in the worker's own
    temporary folder, which the workers of one host share. Returns the worker's address, the seconds it took
    and the error that stopped it ("" if none); nothing where the campaign is not installed (its chunks say
    why)."""
    import dataclasses
    import tempfile

    from distributed import get_worker

    from .warmup import warm

    where = get_worker().address
    if name not in STATE:
        return where, 0.0, "the campaign is not installed on this worker"
    lock = None if share.lock is None else os.path.join(tempfile.gettempdir(), share.lock)
    with _ONE_CHUNK:
        seconds, error = warm(STATE[name].db, dataclasses.replace(share, lock=lock))
    if lock is not None:  # done, and so is the first share: one that opens the lock now has nothing to wait for
        with contextlib.suppress(OSError):
            os.unlink(lock)
    return where, seconds, error

