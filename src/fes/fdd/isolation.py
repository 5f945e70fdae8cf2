"""Running a design in a separate process: designs are untrusted code.

:class:`IsolatedDesign` stands for a design whose class is imported only in a worker process (started with
``spawn``, so it shares nothing with this one but what is sent to it). Each ``reset`` and ``step`` is one
message each way; a step's answer carries the design's :attr:`~fes.fdd.api.Design.threshold` too, where it
applies one (the block's ``thresholds`` output). Messages carry numbers and names only, a JSON header and raw
numeric arrays: nothing the worker sends is unpickled or can run code here. A worker that raises, answers too late
(``timeout``), sends something malformed or dies makes the call raise, and the :class:`~fes.fdd.api.DesignBlock`
records it as the failure of its runs; the simulation goes on without it.

It costs a round trip per step (of the order of 100 microseconds for the whole batch) and the worker's start
(about a second, importing numpy and FES): small beside the simulation of a chunk of runs.

What it does not do: limit CPU time or file and network access of the worker (run untrusted designs under an
operating-system sandbox for that); ``memory_limit`` caps the worker's address space where the OS allows it.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import struct
import weakref
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FesError, UsageError, raised
from .api import API_VERSION, APPLIED_THRESHOLD_RULES, AlarmClass, Design, DesignContext, Setting

#: the largest message accepted from a worker (bytes)
MAX_MESSAGE = 1 << 30


class WorkerError(FesError):
    """The worker process of an isolated design failed."""


class WorkerTimeout(WorkerError):
    """The worker did not answer within the timeout (it is killed)."""


class WorkerCrashed(WorkerError):
    """The worker process died or sent a malformed message."""


class DesignRaised(WorkerError):
    """The design raised an exception inside the worker."""


# -- messages: a JSON header and .npy arrays, never pickles ---------------------------------------------------


_DTYPES = {"b1", "i1", "i2", "i4", "i8", "u1", "u2", "u4", "u8", "f4", "f8"}


def pack(header: dict, arrays: list[np.ndarray] = ()) -> bytes:
    """A message: 4-byte length, a JSON header (with each array's dtype and shape), the arrays' raw bytes."""
    arrays = [np.ascontiguousarray(a) for a in arrays]
    meta = [[a.dtype.str, list(a.shape)] for a in arrays]
    head = json.dumps(dict(header, arrays=meta)).encode()
    return b"".join([struct.pack("<I", len(head)), head, *(a.tobytes() for a in arrays)])


def unpack(data: bytes) -> tuple[dict, list[np.ndarray]]:
    """The header and arrays of a message; anything but numbers and booleans is refused (no pickles)."""
    (n,) = struct.unpack_from("<I", data, 0)
    header = json.loads(data[4:4 + n].decode())
    if not isinstance(header, dict) or not isinstance(header.get("arrays", []), list):
        raise ValueError("malformed header")
    arrays, pos = [], 4 + n
    for item in header.pop("arrays", []):
        dtype, shape = item
        if not isinstance(dtype, str) or dtype.lstrip("<>|=") not in _DTYPES:
            raise ValueError(f"array of dtype {dtype!r}: only numbers and booleans are accepted")
        dt = np.dtype(dtype)
        shape = tuple(int(k) for k in shape)
        size = dt.itemsize * int(np.prod(shape, dtype=np.int64))
        if min(shape, default=0) < 0 or pos + size > len(data):
            raise ValueError("malformed array size")
        arrays.append(np.frombuffer(data, dtype=dt, count=size // dt.itemsize, offset=pos).reshape(shape).copy())
        pos += size
    return header, arrays


# -- the parent's side -----------------------------------------------------------------------------------------


#: the least time (s) a worker has to start (see :class:`IsolatedDesign`'s ``start_timeout``)
START_TIMEOUT = 60.0
#: the time (s) a worker has, by default, to answer each reset and step (``fes check-design --timeout``'s default)
CALL_TIMEOUT = 60.0


def _spec_files(spec: str, base_dir) -> tuple[Path, ...]:
    """The file a design spec names (``file.py:Class``, or the module of ``module:Class``), found on the path
    without importing anything here (the design's code runs in the worker only); none for a registered name."""
    import sys

    from .. import files
    from .registry import is_file_spec, spec_path

    target = spec.strip().rpartition(":")[0]
    if not target:
        return ()
    if is_file_spec(target):
        p = spec_path(target, base_dir)
        return (p,) if files.local(p).is_file() else ()
    parts = target.split(".")
    for folder in sys.path:
        base = Path(folder or ".").joinpath(*parts)
        for candidate in (base.with_suffix(".py"), base / "__init__.py"):
            if candidate.is_file():
                return (candidate.resolve(),)
    return ()


class IsolatedDesign(Design):
    """A design running in a worker process, with the declarations the worker reported.

    Parameters
    ----------
    spec:
        The design (``NAME``, ``module:Class`` or ``file.py:Class``), resolved in the worker.
    base_dir:
        Folder relative file specs are taken from.
    timeout:
        Seconds the worker has to reset and for each step before it is killed.
    start_timeout:
        Seconds it has to start: a new process importing FES, numpy and the design's module, which takes a few
        seconds on a loaded machine (default: the larger of ``timeout`` and :data:`START_TIMEOUT`).
    memory_limit:
        Address-space limit of the worker in bytes (``None``: no limit).
    """

    #: what the design in the worker does with noise is not known here
    quiet_runs = False

    def __init__(self, spec: str, base_dir=None, timeout: float = CALL_TIMEOUT, memory_limit: int | None = None,
                 start_timeout: float | None = None):
        self.spec = spec
        self.source_files = _spec_files(spec, base_dir)  # what decides the design's results (DesignBlock.sources)
        self.timeout = float(timeout)
        start_timeout = max(self.timeout, START_TIMEOUT) if start_timeout is None else float(start_timeout)
        ctx = mp.get_context("spawn")
        self._conn, child = ctx.Pipe(duplex=True)
        from .. import files

        self._proc = ctx.Process(target=_serve, args=(child, spec, str(base_dir) if base_dir else None,
                                                      memory_limit, files.copies()),
                                 daemon=True, name=f"fes-design {spec}")  # fmt: skip
        self._proc.start()
        child.close()
        self._finalizer = weakref.finalize(self, _stop, self._proc, self._conn)
        try:
            header, _ = self._receive(what="start", timeout=start_timeout)
        except WorkerError as exc:
            self.close()
            raise UsageError(f"design {spec!r} in a worker process: {exc}") from None
        if "error" in header:
            self.close()
            raise UsageError(f"design {spec!r} in a worker process: {header['error']}")
        self._declare(header["info"])

    def _declare(self, info: dict[str, Any]) -> None:
        # Instance attributes shadow the class defaults: the proxy declares what the worker's design declares.
        self.name = str(info.get("name", ""))
        self.version = str(info.get("version", ""))
        self.authors = tuple(str(a) for a in info.get("authors", ()))
        self.description = str(info.get("description", ""))
        self.api_version = str(info.get("api_version", API_VERSION))
        self.sample_time = info.get("sample_time")
        self.inputs = tuple(info.get("inputs", ()))
        self.residuals = tuple(info.get("residuals", ()))
        self.residual_units = tuple(info.get("residual_units", ()))
        self.alarms = tuple(info.get("alarms", ()))
        self.estimates = tuple(info.get("estimates", ()))
        self.settings = {k: Setting(v["default"], v["unit"], v.get("description", ""), tuple(v.get("shape", ())),
                                    minimum=v.get("minimum"), maximum=v.get("maximum"),
                                    positive=v.get("positive", False))
                         for k, v in info.get("settings", {}).items()}
        self.closed_loop = bool(info.get("closed_loop", False))
        self.direct_feedthrough = bool(info.get("direct_feedthrough", True))
        self.n_states = int(info.get("n_states", 0))
        self.evaluation = str(info.get("evaluation", ""))
        self.sets_threshold = bool(info.get("sets_threshold", False))
        self._applies_threshold = self.evaluation in APPLIED_THRESHOLD_RULES or self.sets_threshold

    # -- calls ------------------------------------------------------------------------------------------------
    def reset(self, n_runs, settings, ctx: DesignContext):
        names = list(settings)
        header = {"op": "reset", "n_runs": int(n_runs), "settings": names, "name": ctx.name,
                  "sample_time": float(ctx.sample_time), "seed": int(ctx.seed), "noise": bool(ctx.noise)}
        initial = ctx.initial_inputs if ctx.initial_inputs is not None else np.full((n_runs, 0), np.nan)
        arrays = [np.asarray(settings[k], dtype=float) for k in names]
        arrays += [np.asarray(ctx.run_indices, dtype=np.int64), np.asarray(initial, dtype=float)]
        self._call(header, arrays)

    def step(self, t, u):
        reply, out = self._call({"op": "step", "t": float(t)}, [u])
        if self._applies_threshold:  # the worker's Design.threshold after this step, last (None: not sent)
            self.threshold = out.pop() if reply.get("threshold") else None
        return tuple(out)

    def _call(self, header, arrays) -> tuple[dict, list[np.ndarray]]:
        if self._finalizer.alive is False or not self._proc.is_alive():
            raise WorkerCrashed(f"the worker process is not running (exit code {self._proc.exitcode})")
        try:
            self._conn.send_bytes(pack(header, arrays))
        except (OSError, ValueError) as exc:
            raise WorkerCrashed(f"cannot send to the worker process ({exc})") from None
        reply, out = self._receive(what=header["op"])
        if "error" in reply:
            raise DesignRaised(str(reply["error"]))
        return reply, out

    def _receive(self, what: str, timeout: float | None = None):
        timeout = self.timeout if timeout is None else timeout
        if not self._conn.poll(timeout):
            self._proc.kill()  # (not asked to close: it is not listening)
            self.close()
            raise WorkerTimeout(f"no answer to {what} within {timeout:g} s; the worker was stopped")
        try:
            data = self._conn.recv_bytes(MAX_MESSAGE)
            return unpack(data)
        except (EOFError, OSError):
            self._proc.join(1.0)
            code = self._proc.exitcode
            self.close()
            raise WorkerCrashed(f"the worker process died during {what} (exit code {code})") from None
        except Exception as exc:  # noqa: BLE001 - a malformed message is the worker's failure
            self.close()
            raise WorkerCrashed(f"malformed answer to {what} ({type(exc).__name__}: {exc})") from None

    def close(self) -> None:
        self._finalizer()

    @property
    def pid(self) -> int | None:
        return self._proc.pid


def _stop(proc, conn) -> None:
    try:
        if proc.is_alive():
            try:
                conn.send_bytes(pack({"op": "close"}))
            except (OSError, ValueError):
                pass
            proc.join(2.0)
        if proc.is_alive():
            proc.kill()
            proc.join(2.0)
    finally:
        conn.close()


# -- the worker's side ---------------------------------------------------------------------------------------------


def _serve(conn, spec: str, base_dir: str | None, memory_limit: int | None, copies=None) -> None:
    """The worker: import the design (``copies``: the parent's copies of the driver's files, see
    :mod:`fes.files`), report its declarations, then answer reset and step messages."""
    if memory_limit:
        try:
            import resource

            resource.setrlimit(resource.RLIMIT_AS, (int(memory_limit), int(memory_limit)))
        except (ImportError, ValueError, OSError):
            pass
    from .. import files
    from .registry import design_from_spec

    files.use(copies or {})
    try:
        design = design_from_spec(spec, base_dir=base_dir)
        info = design.info()
        info["alarms"] = [AlarmClass.parse(a).name for a in design.alarms]
        info["sets_threshold"] = bool(design.sets_threshold)  # (not a declaration info() gives the results file)
        applies_threshold = design.evaluation in APPLIED_THRESHOLD_RULES or design.sets_threshold
    except Exception as exc:  # noqa: BLE001 - report, do not crash
        conn.send_bytes(pack({"error": f"{type(exc).__name__}: {exc}"}))
        return
    conn.send_bytes(pack({"info": info}))
    while True:
        try:
            header, arrays = unpack(conn.recv_bytes())
        except (EOFError, OSError):
            return
        op = header.get("op")
        reply = {"ok": True}
        if op == "close":
            design.close()
            return
        try:
            if op == "reset":
                names = header["settings"]
                settings = dict(zip(names, arrays[:len(names)]))
                runs, initial = arrays[len(names)], arrays[len(names) + 1]
                ctx = DesignContext(name=header["name"], n_runs=header["n_runs"], sample_time=header["sample_time"],
                                    seed=header["seed"], run_indices=runs, noise=header["noise"],
                                    initial_inputs=initial if initial.size else None)
                design.reset(header["n_runs"], settings, ctx)
                out = []
            elif op == "step":
                raw = design.step(header["t"], arrays[0])
                if not isinstance(raw, (tuple, list)):
                    raise TypeError(f"step() must return a tuple of arrays, got {type(raw).__name__}")
                out = [np.asarray(a) for a in raw]
                for a in out:
                    if a.dtype.kind not in "biuf":
                        raise TypeError(f"step() returned an array of dtype {a.dtype}, expected float (or bool)")
                threshold = _applied_threshold(design) if applies_threshold else None
                if threshold is not None:  # the block's thresholds output, sent last
                    out.append(threshold)
                    reply["threshold"] = True
            else:
                raise ValueError(f"unknown operation {op!r}")
        except (Exception, SystemExit) as exc:  # noqa: BLE001 - sent back as the design's failure
            conn.send_bytes(pack({"error": raised(exc)}))  # (with the line of the design's file it raised at)
            continue
        conn.send_bytes(pack(reply, out))


def _applied_threshold(design: Design) -> np.ndarray | None:
    """The design's :attr:`Design.threshold` as float64, as the block reads it in process; None where it gives
    none, or none that is numbers (the block outputs NaN for it then, as in process)."""
    value = getattr(design, "threshold", None)
    try:
        return None if value is None else np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
