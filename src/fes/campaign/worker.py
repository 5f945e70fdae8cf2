"""What a worker does with a chunk: assemble the scenario once, simulate its runs in lock-step, and return
the results (the driver alone writes them).

Designs are found by duck typing: a block with an ``alarm_names`` attribute and an ``alarms`` output. Each
design block is watched by

- an :class:`AlarmRecorder` (an engine observer): rising and falling edges of every alarm class at the
  design's own sample hits, so detection times have the design's full time resolution whatever the trace
  decimation;
- a :class:`DesignGuard` around its ``output``/``update``/``derivative``: a passive design that raises or
  returns outputs of the wrong shape fails its own runs, with the error recorded, and the simulation goes on
  for the other designs (its outputs read NaN, its alarms 0). A closed-loop design's error fails the chunk,
  since the aircraft read its outputs. The guard also times the design (cost figure of merit). A design block
  that contains its own failures per run (``failure_messages()``, as :class:`fes.fdd.api.DesignBlock` does)
  has them recorded as its failed runs; one that also says it checks its design's outputs
  (``validates_outputs``, as ``DesignBlock`` does) has its outputs checked by neither the guard nor the
  recorder again.
"""

from __future__ import annotations

import os
import socket
import time
import traceback
import zlib
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import FesError

OK, DIVERGED, FAILED = "ok", "diverged", "failed"


def is_design(block) -> bool:
    """An FDD design block (duck typing, so this works with any design API that keeps the contract)."""
    return hasattr(block, "alarm_names") and "alarms" in getattr(block, "outputs", {})


def design_info(block) -> dict:
    """What a results file records of a design: names, version, alarm classes, loop and cost."""
    cost = getattr(block, "cost", None)
    try:
        cost = cost() if callable(cost) else (cost or {})
    except Exception as exc:  # a design's cost() is its own business: record what went wrong
        cost = {"error": describe_exception(exc)}
    return {
        "id": block.name,
        "name": str(getattr(block, "design_name", block.name)),
        "version": str(getattr(block, "design_version", "")),
        "closed_loop": bool(getattr(block, "closed_loop", False)),
        "alarm_names": [str(a) for a in getattr(block, "alarm_names", ())],
        "residual_names": [str(r) for r in getattr(block, "residual_names", ())],
        "residual_units": [str(u) for u in getattr(block, "residual_units", ())],
        "estimate_names": [str(e) for e in getattr(block, "estimate_names", ())],
        "sample_time": None if block.sample_time is None else float(block.sample_time),
        "type": block.type_name,
        "cost": _jsonable(cost),
        # nominal settings (SI, first run) and residual evaluation rule: the report draws thresholds from them
        "settings": _nominal_settings(block),
        "evaluation": str(getattr(getattr(block, "design", None), "evaluation", "") or ""),
        # Varga's figures of a state-space filter on the lateral design model (fes designs linear)
        "linear": _linear_figures(block),
    }


def _linear_figures(block) -> dict | None:
    from ..fdd.linear_figures import design_figures

    return design_figures(getattr(block, "design", None))


def _nominal_settings(block) -> dict:
    """A design block's settings (SI) in its first run, for the report (thresholds); {} if it has none."""
    settings = getattr(block, "settings", None)
    if not isinstance(settings, dict):
        return {}
    out = {}
    for k, v in settings.items():
        a = np.asarray(v)
        if a.ndim >= 1 and len(a) and a.dtype.kind in "fiub":
            out[str(k)] = a[0].tolist()
    return out


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.generic,)):
        return v.item()
    if isinstance(v, (str, int, float, bool)) or v is None:
        return v
    return str(v)


def describe_exception(exc: BaseException) -> str:
    """One line: the error's message, and for an unexpected exception its type and innermost frame."""
    if isinstance(exc, FesError):
        return str(exc).replace("\n", "; ")
    text = f"{type(exc).__name__}: {exc}".replace("\n", "; ")
    tb = traceback.extract_tb(exc.__traceback__)
    if tb:
        frame = tb[-1]
        text += f" (at {os.path.basename(frame.filename)}:{frame.lineno} in {frame.name})"
    return text


# -- tasks and results ------------------------------------------------------------------------------------


@dataclass
class ChunkTask:
    """A chunk of runs to simulate, with everything a worker needs besides the database.

    ``unit_points`` is ``None`` for a chunk of nominal runs (no uncertainty, no noise); ``dimensions`` the
    names of its columns, checked against the assembly's own; ``nominal`` marks the nominal runs of a chunk
    of sampled ones (their rows of ``unit_points`` are not read). ``parameters`` are the per-run values to
    return (the sampled ones and those derived from them).
    """

    chunk: int
    scenario: str
    designs: tuple[str, ...]
    runs: np.ndarray
    cases: np.ndarray
    unit_points: np.ndarray | None
    dimensions: tuple[str, ...]
    seed: int
    duration: float
    log: tuple[str, ...]
    decimation: int
    parameters: tuple[str, ...] = ()
    closed_loop: tuple[str, ...] = ()
    nominal: np.ndarray | None = None

    @property
    def n_runs(self) -> int:
        return len(self.runs)


@dataclass
class ChunkResult:
    """What a worker returns for a chunk (all arrays have the chunk's runs first).

    ``design_error[i][j]`` is ``""`` where design ``designs[j]`` ran cleanly on run ``runs[i]``, else why
    it failed. Events are ``(run, design, alarm, time, edge)`` rows with ``design`` an index into
    ``designs`` and ``edge`` +1 (rising) or -1 (falling).
    """

    chunk: int
    runs: np.ndarray
    status: list[str]
    error: list[str]
    diverged_time: np.ndarray
    diverged_signal: list[str]
    designs: tuple[str, ...] = ()
    design_error: list[list[str]] = field(default_factory=list)
    events: dict[str, np.ndarray] = field(default_factory=dict)
    time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    traces: dict[str, np.ndarray] = field(default_factory=dict)
    #: the traces encoded for the results file (see :func:`encode_traces`): name -> (per-run shape, one
    #: compressed HDF5 chunk per run); a worker returns these instead of ``traces``
    trace_chunks: dict[str, tuple[tuple[int, ...], list[bytes]]] = field(default_factory=dict)
    parameters: dict[str, np.ndarray] = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    attempts: int = 1

    @property
    def n_runs(self) -> int:
        return len(self.runs)

    @classmethod
    def failed(cls, task: ChunkTask, message: str, attempts: int = 1, worker: str = "") -> "ChunkResult":
        """Every run of the chunk failed with ``message`` (a chunk that could not be simulated)."""
        n = task.n_runs
        return cls(
            chunk=task.chunk, runs=np.asarray(task.runs, dtype=np.int64), status=[FAILED] * n, error=[message] * n,
            diverged_time=np.full(n, np.nan), diverged_signal=[""] * n, events=empty_events(),
            timings={"worker": worker, "setup_s": 0.0, "simulate_s": 0.0, "steps": 0}, attempts=attempts,
        )


def empty_events() -> dict[str, np.ndarray]:
    return {"run": np.zeros(0, np.int64), "design": np.zeros(0, np.int32), "alarm": np.zeros(0, np.int32),
            "time": np.zeros(0), "edge": np.zeros(0, np.int8)}


# -- watching designs -------------------------------------------------------------------------------------


class DesignFailure(FesError):
    """A closed-loop design raised: the runs that read its outputs cannot go on."""


class DesignGuard:
    """Wraps one design block's computations: timing, and containment of a passive design's errors."""

    def __init__(self, block, passive: bool):
        self.block = block
        self.passive = passive
        self.error = ""
        self.seconds = 0.0
        #: a block that checks its design's outputs and records its failed runs (fes.fdd.api.DesignBlock)
        self._validated = bool(getattr(block, "validates_outputs", False))
        n = block.n_runs
        self._fallback = {
            p: np.zeros((n, *port.shape)) if p == "alarms" else np.full((n, *port.shape), np.nan)
            for p, port in block.outputs.items()
        }
        self._output, self._update, self._derivative = block.output, block.update, block.derivative
        block.output, block.update, block.derivative = self.output, self.update, self.derivative

    def _fail(self, t: float, exc: BaseException | str):
        msg = exc if isinstance(exc, str) else describe_exception(exc)
        msg = f"design {self.block.name!r} failed at t = {t:g} s: {msg}"
        if not self.passive:
            raise DesignFailure(msg) from (exc if isinstance(exc, BaseException) else None)
        self.error = msg

    def output(self, t, x, z, u):
        if self.error:
            return self._fallback
        t0 = time.perf_counter()
        try:
            out = self._output(t, x, z, u)
            bad = "" if self._validated else self._check(out)
            if bad:
                self._fail(t, bad)
                out = self._fallback
        except DesignFailure:
            raise
        except Exception as exc:
            self._fail(t, exc)
            out = self._fallback
        finally:
            self.seconds += time.perf_counter() - t0
        return out

    def update(self, t, x, z, u):
        if self.error:
            return z
        t0 = time.perf_counter()
        try:
            return self._update(t, x, z, u)
        except DesignFailure:
            raise
        except Exception as exc:
            self._fail(t, exc)
            return z
        finally:
            self.seconds += time.perf_counter() - t0

    def derivative(self, t, x, z, u):
        if self.error:
            return np.zeros((self.block.n_runs, self.block.n_states))
        t0 = time.perf_counter()
        try:
            return self._derivative(t, x, z, u)
        except DesignFailure:
            raise
        except Exception as exc:
            self._fail(t, exc)
            return np.zeros((self.block.n_runs, self.block.n_states))
        finally:
            self.seconds += time.perf_counter() - t0

    def _check(self, out) -> str:
        if not isinstance(out, dict):
            return f"output() returned {type(out).__name__}, expected a dict of arrays"
        n = self.block.n_runs
        for p, port in self.block.outputs.items():
            if p not in out:
                continue  # port-level scheduling may ask for part of the outputs; the engine checks the rest
            v = out[p]
            want = (n, *port.shape)
            if not isinstance(v, np.ndarray) or v.shape != want:
                return f"output {p!r} has shape {getattr(v, 'shape', type(v).__name__)}, expected {want}"
            if v.dtype.kind not in "fb":
                return f"output {p!r} has dtype {v.dtype}, expected float"
        return ""


class AlarmRecorder:
    """Engine observer: alarm edges of one design, and the first non-finite output of each run.

    Called after every major output pass; it looks at the design's outputs at its sample hits only (between
    hits they are held), so an edge is timed at the hit where the design raised it.
    """

    def __init__(self, block, design_index: int, period_steps: int):
        self.name = block.name
        self.index = design_index
        self.period = max(1, int(period_steps))
        n = block.n_runs
        self.n_alarms = int(np.prod(block.outputs["alarms"].shape, dtype=int))
        self.prev = np.zeros((n, self.n_alarms), dtype=bool)
        self._alarms = f"{block.name}.alarms"
        watched = [f"{block.name}.{p}" for p in ("residuals", "alarms", "estimates") if p in block.outputs]
        #: what it reads (so the engine computes no output for it alone)
        self.signals = tuple(watched)
        # the outputs whose NaN or Inf it times: none of a block that fails those runs itself (their failure
        # messages say why and when)
        self.watch = [] if getattr(block, "validates_outputs", False) else watched
        self.nan_time = np.full(n, np.nan)
        self._rows: list[np.ndarray] = []
        self._cols: list[np.ndarray] = []
        self._times: list[np.ndarray] = []
        self._edges: list[np.ndarray] = []

    def __call__(self, k: int, t: float, signals) -> None:
        if k % self.period:
            return
        n = len(self.prev)
        now = np.asarray(signals[self._alarms]).reshape(n, -1) > 0.5
        if now.tobytes() != self.prev.tobytes():  # (bool arrays as bytes: 0.2 us against 3 for a != and .any())
            changed = now != self.prev
            rows, cols = np.nonzero(changed)
            self._rows.append(rows)
            self._cols.append(cols)
            self._times.append(np.full(len(rows), t))
            self._edges.append(np.where(now[rows, cols], 1, -1).astype(np.int8))
            self.prev = now
        for name in self.watch:
            v = np.asarray(signals[name])
            # a NaN or an Inf anywhere makes the sum non-finite (so does a sum that overflows): only then look
            # for the runs (one reduction a hit instead of four array operations)
            if not np.isfinite(v.sum()):
                bad = ~np.isfinite(v.reshape(n, -1)).all(axis=1)
                first = bad & np.isnan(self.nan_time)
                self.nan_time[first] = t

    def events(self, runs: np.ndarray) -> dict[str, np.ndarray]:
        if not self._rows:
            return empty_events()
        rows = np.concatenate(self._rows)
        return {
            "run": np.asarray(runs, dtype=np.int64)[rows],
            "design": np.full(len(rows), self.index, dtype=np.int32),
            "alarm": np.concatenate(self._cols).astype(np.int32),
            "time": np.concatenate(self._times),
            "edge": np.concatenate(self._edges),
        }


# -- a chunk ----------------------------------------------------------------------------------------------


def sampled_ids(asm) -> list[str]:
    """The records whose uncertainties an assembly sampled, in the order :func:`fes.graph.assemble` uses."""
    ids = list(asm.graph.blocks) + [a.record.id for atts in asm.attachments.values() for a in atts]
    if asm.scenario.initial:
        ids.append(asm.scenario.initial)
    return ids


def worker_label() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def simulate_chunk(db, task: ChunkTask) -> ChunkResult:
    """Simulate every run of ``task`` in one batch and collect runs, events, traces and timings."""
    from ..db import sampling
    from ..graph.assemble import assemble
    from ..graph.block import honours_quiet
    from ..graph.engine import Engine

    t0 = time.perf_counter()
    nominal = task.unit_points is None
    asm = assemble(db, task.scenario, run_indices=task.cases, seed=task.seed,
                   unit_points=None if nominal else np.asarray(task.unit_points, dtype=float),
                   noise=False if nominal else None, extra_members=task.designs, nominal=task.nominal)
    if not nominal:
        dims = tuple(str(getattr(d, "name", d)) for d in sampling.dimensions(db, sampled_ids(asm)))
        if dims != tuple(task.dimensions):
            raise RuntimeError(f"the chunk's sampling dimensions {list(task.dimensions)} differ from the "
                               f"assembly's {list(dims)} (a bug in FES)")
    graph = asm.graph
    if task.nominal is not None and not all(honours_quiet(b) for b in graph.blocks.values()):
        return _nominal_apart(db, task)  # a block that may draw noise in the nominal run
    designs = [b for b in graph.blocks.values() if is_design(b)]
    guards = [DesignGuard(b, passive=b.name not in task.closed_loop and not getattr(b, "closed_loop", False))
              for b in designs]
    recorders = [AlarmRecorder(b, j, graph.sample_period_steps(b) if b.held else 1) for j, b in enumerate(designs)]
    engine = Engine(graph)
    setup = time.perf_counter() - t0

    try:
        result = engine.run(task.duration, log=task.log, decimation=task.decimation, observers=recorders)
    finally:
        for b in designs:  # release what a design holds (an isolated design's process)
            if callable(getattr(b, "close", None)):
                b.close()
    n = task.n_runs
    status = [DIVERGED if d else OK for d in result.diverged]
    error = [result.divergence(i) for i in range(n)]
    design_error = [["" for _ in designs] for _ in range(n)]
    for j, (b, g, rec) in enumerate(zip(designs, guards, recorders)):
        # a design block may contain its own failures per run (fes.fdd.api.DesignBlock does)
        own = b.failure_messages() if callable(getattr(b, "failure_messages", None)) else [""] * n
        for i in range(n):
            if g.error:
                design_error[i][j] = g.error
            elif own[i]:
                design_error[i][j] = f"design {b.name!r} failed: {own[i]}"
            elif result.diverged[i] and result.diverged_signal[i].startswith(f"{b.name}.state"):
                # the design's own state blew up: its failure, not the aircraft's
                design_error[i][j] = f"design {b.name!r}: its state diverged at t = {result.diverged_time[i]:g} s"
                if g.passive:
                    status[i], error[i] = OK, ""
            elif np.isfinite(rec.nan_time[i]) and not (result.diverged[i] and
                                                       rec.nan_time[i] >= result.diverged_time[i] - result.base_step):
                design_error[i][j] = f"design {b.name!r} output a NaN or Inf at t = {rec.nan_time[i]:g} s"
    events = [rec.events(task.runs) for rec in recorders]
    merged = {k: np.concatenate([e[k] for e in events]) if events else empty_events()[k] for k in empty_events()}
    return ChunkResult(
        chunk=task.chunk,
        runs=np.asarray(task.runs, dtype=np.int64),
        status=status,
        error=error,
        diverged_time=np.asarray(result.diverged_time, dtype=float),
        diverged_signal=list(result.diverged_signal),
        designs=tuple(b.name for b in designs),
        design_error=design_error,
        events=merged,
        time=np.asarray(result.time, dtype=float),
        traces=dict(result.signals),
        parameters={k: np.asarray(asm.values[k], dtype=float) for k in task.parameters if k in asm.values},
        timings={"worker": worker_label(), "setup_s": setup, "simulate_s": result.wall_time,
                 "steps": int(result.n_steps), "design_s": {b.name: g.seconds for b, g in zip(designs, guards)}},
    )


def _nominal_apart(db, task: ChunkTask) -> ChunkResult:
    """:func:`simulate_chunk` of a chunk with its nominal run simulated alone, then the others in a batch."""
    m = np.asarray(task.nominal, dtype=bool)
    parts = [simulate_chunk(db, replace(task, runs=task.runs[rows], cases=task.cases[rows], nominal=None,
                                        unit_points=points))
             for rows, points in ((m, None), (~m, np.asarray(task.unit_points)[~m]))]
    order = np.argsort(np.concatenate([task.runs[m], task.runs[~m]]), kind="stable")

    def rows(values):
        return np.concatenate([np.asarray(v) for v in values])[order]

    a, b = parts
    t = [p.timings for p in parts]
    return ChunkResult(
        chunk=task.chunk, runs=rows([a.runs, b.runs]),
        status=[(a.status + b.status)[i] for i in order], error=[(a.error + b.error)[i] for i in order],
        diverged_time=rows([a.diverged_time, b.diverged_time]),
        diverged_signal=[(a.diverged_signal + b.diverged_signal)[i] for i in order],
        designs=a.designs, design_error=[(a.design_error + b.design_error)[i] for i in order],
        events={k: np.concatenate([a.events[k], b.events[k]]) for k in a.events},
        time=a.time, traces={k: rows([a.traces[k], b.traces[k]]) for k in a.traces},
        parameters={k: rows([a.parameters[k], b.parameters[k]]) for k in b.parameters},
        timings={"worker": t[0]["worker"], "setup_s": t[0]["setup_s"] + t[1]["setup_s"],
                 "simulate_s": t[0]["simulate_s"] + t[1]["simulate_s"], "steps": t[1]["steps"],
                 "design_s": {k: v + t[1]["design_s"].get(k, 0.0) for k, v in t[0]["design_s"].items()}},
    )


#: deflate level of the traces in results files (with HDF5's shuffle filter before it)
TRACE_DEFLATE = 4


def encode_trace(run_trace: np.ndarray, level: int = TRACE_DEFLATE) -> bytes:
    """One run's trace (T, *shape) as the bytes of an HDF5 chunk after the shuffle and deflate filters.

    The workers compress, in parallel, what the driver then writes as is (``write_direct_chunk``): the
    shuffle filter puts byte k of every float32 together, then zlib deflates, as HDF5's own filters do.
    """
    raw = np.ascontiguousarray(run_trace, dtype="<f4")
    return zlib.compress(raw.view(np.uint8).reshape(-1, 4).T.tobytes(), level)


def encode_traces(result: ChunkResult) -> ChunkResult:
    """Move ``result.traces`` into ``result.trace_chunks``, one compressed chunk per run."""
    for name, data in result.traces.items():
        result.trace_chunks[name] = (tuple(data.shape[1:]), [encode_trace(row) for row in data])
    result.traces = {}
    return result


def run_task(db, task: ChunkTask) -> ChunkResult:
    """:func:`simulate_chunk`, traces encoded, any error turned into a failed chunk (every run failed with
    the message)."""
    try:
        return encode_traces(simulate_chunk(db, task))
    except Exception as exc:
        return ChunkResult.failed(task, describe_exception(exc), worker=worker_label())


