"""Crash-safe campaign results: one shard file per finished chunk, a manifest, and the merged results.h5.

While a campaign runs, ``results.h5.parts/`` beside the output holds

``plan.json``
    what the campaign is (its record, groups, scenarios, designs, provenance), written once;
``chunk-NNNNNN.h5``
    one shard per finished chunk, written by the driver alone to a temporary name, flushed, and moved into
    place with :func:`os.replace`, so a shard is either whole or absent;
``manifest.json``
    the finished chunks (replaced atomically after each shard). The shards are the truth: on resume a valid
    shard the manifest does not list yet (a kill between the two renames) counts as done.

A kill at any moment loses at most the chunks in flight. When every chunk is done the shards are merged into
``results.h5`` (again through a temporary file and :func:`os.replace`) and the parts folder is removed. The
layout of both is documented in ``docs/results-format.md``; h5py (or pandas) reads them without FES.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

import h5py
import numpy as np

try:  # the drivers' lock (POSIX); elsewhere a campaign's file is not held
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None

from ..errors import FesError, UsageError
from .worker import TRACE_DEFLATE, ChunkResult

FORMAT = "fes-results"
SHARD_FORMAT = "fes-results-shard"
FORMAT_VERSION = "1"
PLAN = "plan.json"
MANIFEST = "manifest.json"
_SHARD = re.compile(r"^chunk-(\d{6,})\.h5$")

STR = h5py.string_dtype("utf-8")
#: HDF5 1.10 file format or later: chunked datasets of fixed size get a compact chunk index (a fixed array,
#: not a B-tree), so a file of many runs keeps a small index in memory
LIBVER = ("v110", "latest")


def parts_dir(output: str | os.PathLike) -> Path:
    """The folder of shards that belongs to results file ``output``."""
    output = Path(output)
    return output.with_name(output.name + ".parts")


def shard_name(chunk: int) -> str:
    return f"chunk-{chunk:06d}.h5"


# -- small atomic writes ----------------------------------------------------------------------------------


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def _fsync_file(path: Path) -> None:
    """Flush a closed file's data to disk, so that a rename never exposes a file whose blocks are missing."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_json_atomic(path: Path, data, durable: bool = True) -> None:
    """Write JSON to ``path`` through a temporary file and :func:`os.replace` (never a half-written file).

    ``durable``: also flush it to disk (against a power loss; a killed process needs only the rename).
    """
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        if durable:
            f.flush()
            os.fsync(f.fileno())
    os.replace(tmp, path)
    if durable:
        _fsync_dir(path.parent)


def _str_array(values: Iterable[str]) -> np.ndarray:
    return np.array([str(v) for v in values], dtype=object)


def _write_table(group: h5py.Group, columns: dict[str, np.ndarray], compress: bool = False) -> None:
    kw = {"compression": "gzip", "compression_opts": 4, "shuffle": True} if compress else {}
    for name, data in columns.items():
        a = np.asarray(data)
        if a.dtype == object or a.dtype.kind == "U":
            group.create_dataset(name, data=a.astype(object), dtype=STR, **(kw if len(a) else {}))
        else:
            group.create_dataset(name, data=a, **(kw if a.size else {}))


def read_table(group: h5py.Group) -> dict[str, np.ndarray]:
    """A group of equal-length columns as a dict of numpy arrays (strings decoded to ``str``)."""
    out = {}
    for name, ds in group.items():
        if ds is None:  # h5py's answer for an object the file's own index cannot find
            raise FesError(f"{group.file.filename}: {group.name}/{name} cannot be read: the file is damaged")
        if h5py.check_string_dtype(ds.dtype) is not None:
            out[name] = ds.asstr()[()].astype(object) if ds.shape else np.array([], dtype=object)
        else:
            out[name] = ds[()]
    return out


# -- shards -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ShardInfo:
    """What the driver knows of a chunk when it writes its shard."""

    chunk: int
    scenario: str
    group: int
    rows: np.ndarray
    unit_points: np.ndarray  # (n, D), NaN rows for the nominal run
    design_index: dict  # design block name -> index in the campaign's design table
    expected_designs: tuple[str, ...]  # the group's designs, for the runs of a chunk that failed outright


def write_shard(folder: Path, fingerprint: str, info: ShardInfo, result: ChunkResult) -> Path:
    """Write one chunk's results to ``folder/chunk-NNNNNN.h5`` atomically."""
    path = folder / shard_name(info.chunk)
    tmp = folder / f".{path.name}.{os.getpid()}.tmp"
    n = result.n_runs
    designs = result.designs or info.expected_designs
    with h5py.File(tmp, "w", libver=LIBVER) as f:
        f.attrs.update(format=SHARD_FORMAT, format_version=FORMAT_VERSION, fingerprint=fingerprint,
                       chunk=info.chunk, scenario=info.scenario, group=info.group, n_runs=n,
                       attempts=result.attempts)
        _write_table(f.create_group("runs"), {
            "run": result.runs, "row": np.asarray(info.rows, dtype=np.int64),
            "status": _str_array(result.status), "error": _str_array(result.error),
            "diverged_time": result.diverged_time, "diverged_signal": _str_array(result.diverged_signal),
            "designs": _str_array([" ".join(designs)] * n),
        })
        f.create_dataset("unit_points", data=np.asarray(info.unit_points, dtype=float).reshape(n, -1))
        d_run, d_design, d_status, d_error = [], [], [], []
        for j, name in enumerate(designs):
            for i in range(n):
                err = result.design_error[i][j] if result.design_error else ""
                status = "failed" if err else "ok"
                if not err and result.status[i] == "failed":  # the run failed (not the design): nothing to score
                    status, err = "not run", result.error[i]
                d_run.append(result.runs[i])
                d_design.append(info.design_index[name])
                d_status.append(status)
                d_error.append(err)
        order = np.lexsort((np.asarray(d_design, dtype=np.int64), np.asarray(d_run, dtype=np.int64))) if d_run \
            else np.zeros(0, dtype=np.int64)
        _write_table(f.create_group("run_designs"), {
            "run": np.asarray(d_run, dtype=np.int64)[order], "design": np.asarray(d_design, dtype=np.int32)[order],
            "status": _str_array(np.asarray(d_status, dtype=object)[order]),
            "error": _str_array(np.asarray(d_error, dtype=object)[order]),
        })
        ev = result.events
        local = np.asarray(ev["design"], dtype=np.int64)
        glob = np.array([info.design_index[result.designs[j]] for j in local], dtype=np.int32) if len(local) \
            else np.zeros(0, dtype=np.int32)
        order = np.lexsort((ev["time"], ev["alarm"], glob, ev["run"])) if len(local) else np.zeros(0, dtype=np.int64)
        _write_table(f.create_group("events"), {
            "run": np.asarray(ev["run"], dtype=np.int64)[order], "design": glob[order],
            "alarm": np.asarray(ev["alarm"], dtype=np.int32)[order], "time": np.asarray(ev["time"], float)[order],
            "edge": np.asarray(ev["edge"], dtype=np.int8)[order],
        })
        f.create_dataset("time", data=np.asarray(result.time, dtype=float))
        tg = f.create_group("traces")
        for name, (shape, chunks) in result.trace_chunks.items():
            ds = _trace_dataset(tg, name, (n, *shape))
            for i, data in enumerate(chunks):
                ds.id.write_direct_chunk((i,) + (0,) * len(shape), data)
        for name, data in result.traces.items():  # a result whose traces were not encoded by its worker
            _trace_dataset(tg, name, np.shape(data))[...] = np.asarray(data, dtype=np.float32)
        pg = f.create_group("parameters")
        for name, data in result.parameters.items():
            pg.create_dataset(name, data=np.asarray(data, dtype=float))
        tm = dict(result.timings)
        f.attrs["timings"] = json.dumps({k: v for k, v in tm.items()}, sort_keys=True)
    # Its data reach the disk before the rename makes it visible: a power loss then loses the rename at worst
    # (the chunk runs again); a killed process loses nothing either way.
    _fsync_file(tmp)
    os.replace(tmp, path)
    return path


def read_shard_header(path: Path) -> dict | None:
    """The attributes of a shard, or ``None`` if it cannot be read as one."""
    try:
        with h5py.File(path, "r") as f:
            attrs = dict(f.attrs)
            if attrs.get("format") != SHARD_FORMAT or "runs" not in f:
                return None
            attrs["n_rows_stored"] = f["runs"]["run"].shape[0]
            return attrs
    except (OSError, KeyError):
        return None


# -- the parts folder -------------------------------------------------------------------------------------


def version_problem(attrs) -> str | None:
    """Why a results file of root attributes ``attrs`` is not one this FES reads (another format version), or
    None: every reader of results files asks (status, replay, the figures of merit)."""
    version = str(attrs.get("format_version", ""))
    if version == FORMAT_VERSION:
        return None
    return (f"results of format version {version!r}, which this FES does not read (it reads {FORMAT_VERSION}): "
            "written by another version of FES")


def _lock_path(output: Path) -> Path:
    return output.parent / f".{output.name}.lock"


@contextlib.contextmanager
def driving(output: str | os.PathLike):
    """Hold the campaign of results file ``output`` for this process while it runs it: a second driver of the
    same file (which would remove the first's writes in progress as strays, or merge under it) is refused.

    The lock is the operating system's (``flock`` on a hidden file beside ``output``, holding the driver's
    process id), so it goes with the process however that ends; where there is no ``flock`` (Windows), nothing
    is held.
    """
    if fcntl is None:  # pragma: no cover - not POSIX
        yield
        return
    path = _lock_path(Path(output))
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            other = driver_pid(output)
            raise UsageError(f"{output}: another fes campaign run is running this campaign"
                             + (f" (process {other})" if other else "") + "; wait for it, or stop it and "
                             "complete the campaign with --resume") from None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        try:
            yield
        finally:
            path.unlink(missing_ok=True)  # (still held: a driver that opened it meanwhile is refused)
    finally:
        os.close(fd)


def driver_pid(output: str | os.PathLike) -> int | None:
    """The process id of the driver running the campaign of ``output`` now (0 where it has not written it yet),
    or None where none holds it."""
    if fcntl is None:  # pragma: no cover - not POSIX
        return None
    path = _lock_path(Path(output))
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:  # held: read who holds it
            text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            return int(text) if text.isdigit() else 0  # (0: a driver whose id is not written yet)
        fcntl.flock(fd, fcntl.LOCK_UN)
        return None
    finally:
        os.close(fd)


class PartsFolder:
    """The shards, manifest and plan of a campaign in progress."""

    def __init__(self, path: Path):
        self.path = Path(path)

    @property
    def plan_path(self) -> Path:
        return self.path / PLAN

    @property
    def manifest_path(self) -> Path:
        return self.path / MANIFEST

    def exists(self) -> bool:
        return self.plan_path.is_file()

    def create(self, plan: dict) -> None:
        self.path.mkdir(parents=True, exist_ok=True)
        write_json_atomic(self.plan_path, plan)
        write_json_atomic(self.manifest_path, self._manifest(plan, {}, []))

    def plan(self) -> dict:
        try:
            return self._read_plan()
        except (OSError, ValueError) as exc:
            campaign = self.manifest().get("campaign", "CAMPAIGN")
            output = self.path.with_name(self.path.name.removesuffix(".parts"))
            raise FesError(f"{self.plan_path}: cannot be read ({exc}); `fes campaign run {campaign} -o {output} "
                           "--resume`, with the databases it was started with, writes it again and keeps the "
                           f"finished chunks (or remove {self.path} to start afresh)") from None

    def _read_plan(self) -> dict:
        plan = json.loads(self.plan_path.read_text(encoding="utf-8"))
        if not isinstance(plan, dict) or not isinstance(plan.get("fingerprint"), str):
            raise ValueError("not a campaign's plan")
        return plan

    def plan_or_none(self) -> dict | None:
        """The plan, or None where it is missing or cannot be read (the shards may still be good)."""
        try:
            return self._read_plan()
        except (OSError, ValueError):
            return None

    def foreign_shards(self, fingerprint: str) -> list[str]:
        """The shards that are readable but of another campaign than ``fingerprint``'s."""
        names = []
        for p in sorted(self.path.glob("chunk-*.h5")):
            head = read_shard_header(p)
            if _SHARD.match(p.name) and head is not None and head.get("fingerprint") != fingerprint:
                names.append(p.name)
        return names

    def manifest(self) -> dict:
        try:
            return json.loads(self.manifest_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return {"chunks": {}}

    @staticmethod
    def _manifest(plan: dict, chunks: dict, sessions: list[dict]) -> dict:
        return {"format": "fes-results-manifest", "format_version": FORMAT_VERSION,
                "fingerprint": plan["fingerprint"], "campaign": plan["campaign"]["id"],
                "n_chunks": plan["n_chunks"], "n_runs": plan["n_runs"], "chunks": chunks, "sessions": sessions}

    def sessions(self, plan: dict, done: dict[int, dict], first: dict | None = None) -> list[dict]:
        """The driver sessions that ran this campaign so far (the first run, each ``--resume``), as the
        manifest lists them, and each chunk of ``done`` marked with the ``session`` that finished it.

        A finished chunk the manifest does not list (a kill between its shard and the manifest) was finished by
        the last session. Where the manifest lists no session (lost, or written before sessions were kept),
        there is one: ``first``, the provenance of the plan that session wrote (its executor, time and host),
        or, without it (the plan was written again), one whose executor, time and host are unknown (null).
        """
        m = self.manifest()
        ours = m.get("fingerprint") == plan["fingerprint"]
        listed = m.get("chunks", {}) if ours else {}
        sessions = [dict(x) for x in m.get("sessions", [])] if ours else []
        if not sessions:
            if not done and first is None:
                return []  # nothing to credit to a session no record describes
            p = first or {}
            sessions = [{"executor": p.get("executor"), "started": p.get("created"), "host": p.get("host")}]
        last = len(sessions) - 1
        for chunk, entry in done.items():
            at = listed.get(str(chunk), {}).get("session")
            entry["session"] = at if isinstance(at, int) and 0 <= at <= last else last
        return sessions

    def finished(self, fingerprint: str, expected: dict[int, int]) -> dict[int, dict]:
        """Chunks with a valid shard: chunk -> {"status", "attempts", "n_runs"}. Stray temporary files go.

        ``expected`` maps chunk index -> number of runs, to refuse a shard that does not belong.
        """
        done = {}
        for p in self.path.iterdir():
            if p.name.startswith(".") and p.name.endswith(".tmp"):
                p.unlink(missing_ok=True)  # a write the kill interrupted: its chunk runs again
                continue
            m = _SHARD.match(p.name)
            if not m:
                continue
            chunk = int(m.group(1))
            head = read_shard_header(p)
            if (head is None or head.get("fingerprint") != fingerprint or int(head.get("chunk", -1)) != chunk
                    or expected.get(chunk) != int(head.get("n_rows_stored", -1))):
                p.unlink(missing_ok=True)
                continue
            done[chunk] = {"file": p.name, "n_runs": int(head["n_runs"]), "attempts": int(head.get("attempts", 1))}
        return done

    def record(self, plan: dict, done: dict[int, dict], sessions: list[dict] | None = None) -> None:
        # an index only (the shards are the truth), so not flushed to disk at every chunk
        if sessions is None:
            sessions = self.manifest().get("sessions", [])
        write_json_atomic(self.manifest_path, self._manifest(plan, {str(k): v for k, v in sorted(done.items())},
                                                             sessions), durable=False)

    def shard(self, chunk: int) -> Path:
        return self.path / shard_name(chunk)

    def remove(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


# -- merge ------------------------------------------------------------------------------------------------


def _trace_dataset(group: h5py.Group, name: str, shape: tuple[int, ...]) -> h5py.Dataset:
    """A trace dataset (n_rows, T, *shape): float32, NaN where unwritten, one HDF5 chunk per run (so a run
    reads alone and chunks copy between files as they are), shuffle and deflate as :func:`encode_trace`."""
    return group.create_dataset(name, shape=shape, dtype=np.float32, fillvalue=np.nan, chunks=(1, *shape[1:]),
                                compression="gzip", compression_opts=TRACE_DEFLATE, shuffle=True)


def merge(folder: PartsFolder, output: Path) -> Path:
    """Merge every shard of ``folder`` into ``output`` (through a temporary file and :func:`os.replace`).

    Memory holds the runs table and one shard at a time, whatever the number of runs.
    """
    plan = folder.plan()
    n_runs = int(plan["n_runs"])
    n_chunks = int(plan["n_chunks"])
    shards = [folder.shard(c) for c in range(n_chunks)]
    missing = [c for c, p in enumerate(shards) if not p.is_file()]
    if missing:
        raise FesError(f"{folder.path}: {len(missing)} chunk(s) are not finished (first: {missing[0]}); "
                       "run the campaign again with --resume")
    scen = {s["id"]: s for s in plan["scenarios"]}

    # Pass 1: what each scenario's traces and parameters hold (names, shapes), and the events' size.
    shapes: dict[str, dict[str, dict[str, tuple]]] = {sid: {"traces": {}, "parameters": {}, "time": None}
                                                      for sid in scen}
    n_events = n_run_designs = 0
    for p in shards:
        with h5py.File(p, "r") as f:
            sid = f.attrs["scenario"]
            for kind in ("traces", "parameters"):
                for name, ds in f[kind].items():
                    shapes[sid][kind].setdefault(name, ds.shape[1:])
            if f["time"].shape[0] and shapes[sid]["time"] is None:
                shapes[sid]["time"] = f["time"][()]
            n_events += f["events"]["run"].shape[0]
            n_run_designs += f["run_designs"]["run"].shape[0]

    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    for stale in output.parent.glob(f".{output.name}.*.tmp"):  # a merge a kill interrupted
        stale.unlink(missing_ok=True)
    tmp = output.with_name(f".{output.name}.{os.getpid()}.tmp")
    runs = _runs_skeleton(plan)
    timings = {k: [] for k in ("chunk", "scenario", "group", "n_runs", "attempts", "setup_s", "simulate_s",
                               "steps", "worker")}
    dtimings = {k: [] for k in ("chunk", "design", "seconds", "n_runs", "steps")}
    design_index = {d["id"]: i for i, d in enumerate(plan["designs"])}
    with h5py.File(tmp, "w", libver=LIBVER) as out:
        out.attrs.update(format=FORMAT, format_version=FORMAT_VERSION, campaign=plan["campaign"]["id"],
                         n_runs=n_runs, fingerprint=plan["fingerprint"], masking_time=plan["campaign"]["masking_time"],
                         seed=plan["campaign"]["seed"], purpose=plan["campaign"]["purpose"])
        _write_provenance(out, plan, _session_counts(folder, plan, n_chunks))
        _write_designs(out, plan["designs"])
        sgroups = {}
        for s in plan["scenarios"]:
            g = out.create_group(f"scenarios/{s['id']}")
            n_rows = int(s["n_rows"])
            g.attrs.update(duration=s["duration"], base_step=s["base_step"], decimation=s["decimation"],
                           index=s["index"], n_rows=n_rows, logs=json.dumps(s["logs"]),
                           record=json.dumps(s["record"]), members=json.dumps(s["members"]),
                           requirements=json.dumps(s.get("requirements", [])),
                           group_dimensions=json.dumps(s["group_dimensions"]), designs=json.dumps(s["designs"]),
                           sampled_parameters=json.dumps(s["parameters"]))
            g.create_dataset("run", data=runs["run"][runs["scenario_index"] == s["index"]])
            g.create_dataset("dimensions", data=_str_array(s["dimensions"]), dtype=STR)
            g.create_dataset("unit_points", shape=(n_rows, len(s["dimensions"])), dtype=float, fillvalue=np.nan)
            t = shapes[s["id"]]["time"]
            g.create_dataset("time", data=np.zeros(0) if t is None else t)
            tg = g.create_group("traces")
            for name, shp in sorted(shapes[s["id"]]["traces"].items()):
                ds = _trace_dataset(tg, name, (n_rows, *shp))
                ds.attrs["unit"] = s.get("units", {}).get(name, "")
            pg = g.create_group("parameters")
            for name, shp in sorted(shapes[s["id"]]["parameters"].items()):
                pg.create_dataset(name, shape=(n_rows, *shp), dtype=float, fillvalue=np.nan)
            sgroups[s["id"]] = g
        ev = out.create_group("events")
        ev_ds = {
            "run": ev.create_dataset("run", shape=(n_events,), dtype=np.int64),
            "design": ev.create_dataset("design", shape=(n_events,), dtype=np.int32),
            "alarm": ev.create_dataset("alarm", shape=(n_events,), dtype=np.int32),
            "time": ev.create_dataset("time", shape=(n_events,), dtype=float),
            "edge": ev.create_dataset("edge", shape=(n_events,), dtype=np.int8),
        }
        rd = {"run": [], "design": [], "status": [], "error": []}
        e0 = 0
        # Pass 2: copy each shard into place.
        for chunk, p in enumerate(shards):
            with h5py.File(p, "r") as f:
                sid = f.attrs["scenario"]
                g = sgroups[sid]
                t = read_table(f["runs"])
                r, rows = t["run"], t["row"]
                for col in ("status", "error", "diverged_time", "diverged_signal", "designs"):
                    runs[col][r] = t[col]
                runs["attempts"][r] = int(f.attrs.get("attempts", 1))
                if len(rows):
                    lo, hi = int(rows.min()), int(rows.max()) + 1
                    contiguous = hi - lo == len(rows) and np.all(np.diff(rows) == 1)
                    sel = slice(lo, hi) if contiguous else np.sort(rows)
                    order = np.argsort(rows)
                    up = f["unit_points"][()]
                    if up.shape[1]:
                        g["unit_points"][sel] = up[order]
                    for name, ds in f["parameters"].items():
                        g["parameters"][name][sel] = ds[()][order]
                    for name, ds in f["traces"].items():  # compressed chunks copied as they are
                        dst, zeros = g["traces"][name].id, (0,) * (len(ds.shape) - 1)
                        for i, row in enumerate(rows):
                            mask, data = ds.id.read_direct_chunk((i, *zeros))
                            dst.write_direct_chunk((int(row), *zeros), data, mask)
                e = read_table(f["events"])
                k = len(e["run"])
                for col, ds in ev_ds.items():
                    ds[e0:e0 + k] = e[col]
                e0 += k
                d = read_table(f["run_designs"])
                for col in rd:
                    rd[col].append(d[col])
                tm = json.loads(f.attrs.get("timings", "{}"))
                row = {"chunk": chunk, "scenario": sid, "group": int(f.attrs["group"]),
                       "n_runs": int(f.attrs["n_runs"]), "attempts": int(f.attrs.get("attempts", 1)),
                       "setup_s": float(tm.get("setup_s", 0.0)), "simulate_s": float(tm.get("simulate_s", 0.0)),
                       "steps": int(tm.get("steps", 0)), "worker": str(tm.get("worker", ""))}
                for key, v in row.items():
                    timings[key].append(v)
                for name, sec in (tm.get("design_s") or {}).items():
                    dtimings["chunk"].append(chunk)
                    dtimings["design"].append(design_index.get(name, -1))
                    dtimings["seconds"].append(float(sec))
                    dtimings["n_runs"].append(int(f.attrs["n_runs"]))
                    dtimings["steps"].append(int(tm.get("steps", 0)))
        _write_table(out.create_group("runs"), runs, compress=n_runs > 1000)
        _write_table(out.create_group("run_designs"), {
            "run": np.concatenate(rd["run"]) if rd["run"] else np.zeros(0, np.int64),
            "design": np.concatenate(rd["design"]) if rd["design"] else np.zeros(0, np.int32),
            "status": np.concatenate(rd["status"]) if rd["status"] else np.zeros(0, object),
            "error": np.concatenate(rd["error"]) if rd["error"] else np.zeros(0, object),
        }, compress=n_run_designs > 1000)
        _write_table(out.create_group("timings"), {
            "chunk": np.asarray(timings["chunk"], np.int64), "scenario": _str_array(timings["scenario"]),
            "group": np.asarray(timings["group"], np.int32), "n_runs": np.asarray(timings["n_runs"], np.int64),
            "attempts": np.asarray(timings["attempts"], np.int32), "setup_s": np.asarray(timings["setup_s"], float),
            "simulate_s": np.asarray(timings["simulate_s"], float), "steps": np.asarray(timings["steps"], np.int64),
            "worker": _str_array(timings["worker"]),
        })
        _write_table(out.create_group("design_timings"), {
            "chunk": np.asarray(dtimings["chunk"], np.int64), "design": np.asarray(dtimings["design"], np.int32),
            "seconds": np.asarray(dtimings["seconds"], float), "n_runs": np.asarray(dtimings["n_runs"], np.int64),
            "steps": np.asarray(dtimings["steps"], np.int64),
        })
        out.attrs["complete"] = True
    _fsync_file(tmp)
    os.replace(tmp, output)
    _fsync_dir(output.parent)
    return output


def plan_layout(plan: dict):
    """The campaign's :class:`~fes.campaign.chunks.Layout`, recomputed from a plan (it is a pure function)."""
    from .chunks import Group, layout
    from .spec import CampaignSpec

    spec = CampaignSpec.from_json(json.dumps(plan["campaign"]))
    return layout(spec, [Group(g["index"], tuple(g["designs"]), bool(g["closed_loop"])) for g in plan["groups"]])


def _runs_skeleton(plan: dict) -> dict[str, np.ndarray]:
    """The runs table as far as the plan knows it (status "pending" until a shard says otherwise)."""
    lay = plan_layout(plan)
    n = lay.n_runs
    sids = np.asarray([s["id"] for s in plan["scenarios"]], dtype=object)
    return {
        "run": lay.run,
        "scenario": sids[lay.scenario_index] if n else np.zeros(0, object),
        "scenario_index": lay.scenario_index.astype(np.int32),
        "group": lay.group.astype(np.int32),
        "case": lay.case,
        "sample": lay.sample,
        "row": lay.row,
        "nominal": lay.nominal,
        "chunk": lay.chunk,
        "designs": np.full(n, "", dtype=object),
        "status": np.full(n, "pending", dtype=object),
        "error": np.full(n, "", dtype=object),
        "diverged_time": np.full(n, np.nan),
        "diverged_signal": np.full(n, "", dtype=object),
        "attempts": np.zeros(n, dtype=np.int32),
    }


def _write_designs(out: h5py.File, designs: list[dict]) -> None:
    _write_table(out.create_group("designs"), {
        "id": _str_array(d["id"] for d in designs),
        "name": _str_array(d["name"] for d in designs),
        "version": _str_array(d["version"] for d in designs),
        "closed_loop": np.array([bool(d["closed_loop"]) for d in designs], dtype=bool),
        "alarm_names": _str_array(json.dumps(d["alarm_names"]) for d in designs),
        "residual_names": _str_array(json.dumps(d["residual_names"]) for d in designs),
        "residual_units": _str_array(json.dumps(d.get("residual_units", [])) for d in designs),
        "estimate_names": _str_array(json.dumps(d.get("estimate_names", [])) for d in designs),
        "n_alarms": np.array([len(d["alarm_names"]) for d in designs], dtype=np.int32),
        "sample_time": np.array([np.nan if d["sample_time"] is None else d["sample_time"] for d in designs], float),
        "type": _str_array(d["type"] for d in designs),
        "cost": _str_array(json.dumps(d["cost"], sort_keys=True) for d in designs),
        "settings": _str_array(json.dumps(d.get("settings", {}), sort_keys=True) for d in designs),
        "evaluation": _str_array(d.get("evaluation", "") for d in designs),
        "linear": _str_array(json.dumps(d.get("linear"), sort_keys=True) for d in designs),
    })


def _session_counts(folder: PartsFolder, plan: dict, n_chunks: int) -> list[dict]:
    """The driver sessions of the campaign, each with the chunks and runs it finished (from the manifest; its
    shards, every one present at the merge, are the chunks)."""
    m = folder.manifest()
    listed = m.get("chunks", {}) if m.get("fingerprint") == plan["fingerprint"] else {}
    done = {c: {"n_runs": int(listed.get(str(c), {}).get("n_runs", 0)), **listed.get(str(c), {})}
            for c in range(n_chunks)}
    for c, entry in done.items():
        if not entry["n_runs"]:
            head = read_shard_header(folder.shard(c))
            entry["n_runs"] = int(head.get("n_runs", 0)) if head else 0
    sessions = folder.sessions(plan, done, plan.get("provenance"))
    for i, sess in enumerate(sessions):
        mine = [e for e in done.values() if e["session"] == i]
        sess["chunks_completed"] = len(mine)
        sess["runs_completed"] = sum(e["n_runs"] for e in mine)
    return sessions


def _write_provenance(out: h5py.File, plan: dict, sessions: list[dict] | None = None) -> None:
    prov = out.create_group("provenance")
    p = plan["provenance"]
    if sessions is not None:
        prov.attrs["sessions"] = json.dumps(sessions, sort_keys=True)
    prov.attrs.update(
        fes_version=p["fes_version"], database_hash=p["database_hash"], host=p["host"], platform=p["platform"],
        python=p["python"], created=p["created"], executor=json.dumps(p["executor"]),
        campaign_record=json.dumps(plan["campaign"]["record"], sort_keys=True),
        campaign=json.dumps(plan["campaign"], sort_keys=True), packages=json.dumps(p["packages"], sort_keys=True),
        database_files=json.dumps(p["database_files"]), database_paths=json.dumps(p["database_paths"]),
        plugins=json.dumps(p["plugins"]), seed=plan["campaign"]["seed"], fingerprint=plan["fingerprint"],
        groups=json.dumps(plan["groups"]), code=json.dumps(plan.get("code", {}), sort_keys=True),
    )


# -- reading ----------------------------------------------------------------------------------------------


class ResultsFile:
    """A merged results file, read with h5py (a thin convenience: the layout is plain HDF5).

    >>> res = ResultsFile("results.h5")
    >>> res.runs["status"], res.events["time"]
    >>> t, y = res.trace(12, "ail_li.position")
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        if not self.path.is_file():
            raise FesError(f"{self.path}: " + ("a folder, not a results file" if self.path.is_dir() else "no such file"))
        try:
            with h5py.File(self.path, "r") as f:
                if f.attrs.get("format") != FORMAT:
                    raise FesError(f"{self.path}: not a FES campaign results file (written by fes campaign run)")
                problem = version_problem(f.attrs)
                if problem:
                    raise FesError(f"{self.path}: {problem}")
                self.attrs = dict(f.attrs)
                missing = [g for g in ("runs", "run_designs", "events", "designs", "timings", "provenance",
                                       "scenarios") if g not in f]
                if missing:
                    raise FesError(f"{self.path}: a results file that lacks the group(s) {', '.join(missing)}: "
                                   "damaged, or not written by fes campaign run")
                self.runs = read_table(f["runs"])
                self.run_designs = read_table(f["run_designs"])
                self.events = read_table(f["events"])
                self.designs = read_table(f["designs"])
                self.timings = read_table(f["timings"])
                self.provenance = dict(f["provenance"].attrs)
                self.scenarios = {sid: {**dict(g.attrs), "run": g["run"][()], "time": g["time"][()],
                                        "dimensions": list(g["dimensions"].asstr()[()]) if g["dimensions"].shape[0]
                                        else [], "traces": sorted(g["traces"]), "parameters": sorted(g["parameters"])}
                                  for sid, g in f["scenarios"].items()}
        except (KeyError, ValueError) as exc:  # a group or column gone from inside: damaged
            raise FesError(f"{self.path}: a damaged results file ({exc})") from None
        except OSError as exc:
            raise FesError(f"{self.path}: cannot be read as HDF5 ({exc})") from None

    @property
    def n_runs(self) -> int:
        return len(self.runs["run"])

    @property
    def campaign(self) -> dict:
        return json.loads(self.provenance["campaign"])

    def _where(self, run: int) -> tuple[str, int]:
        if not 0 <= run < self.n_runs:
            raise FesError(f"{self.path}: no run {run}; run ids go from 0 to {self.n_runs - 1}")
        return str(self.runs["scenario"][run]), int(self.runs["row"][run])

    def trace(self, run: int, signal: str) -> tuple[np.ndarray, np.ndarray]:
        """Time (s) and the stored (decimated, float32) trace of ``signal`` in run ``run``."""
        sid, row = self._where(run)
        with h5py.File(self.path, "r") as f:
            g = f["scenarios"][sid]
            if signal not in g["traces"]:
                raise FesError(f"{self.path}: run {run} ({sid}) has no trace {signal!r}; traces: "
                               + ", ".join(sorted(g["traces"])))
            return g["time"][()], g["traces"][signal][row]

    def unit_point(self, run: int) -> np.ndarray:
        sid, row = self._where(run)
        with h5py.File(self.path, "r") as f:
            return f["scenarios"][sid]["unit_points"][row]

    def parameters(self, run: int) -> dict[str, np.ndarray]:
        sid, row = self._where(run)
        with h5py.File(self.path, "r") as f:
            return {k: ds[row] for k, ds in f["scenarios"][sid]["parameters"].items()}


def status_summary(path: str | os.PathLike) -> dict:
    """How far a campaign is: from a merged results file, or from the parts folder of one in progress."""
    path = Path(path)
    folder = PartsFolder(parts_dir(path))
    if path.is_file() and not folder.exists():
        res = ResultsFile(path)
        st = res.runs["status"]
        if not bool(res.attrs.get("complete")):  # (a merge writes the whole campaign, complete)
            raise FesError(f"{path}: its attribute complete is false, which no merged campaign has: damaged, or "
                           "written by something else than fes campaign run")
        return {"file": str(path), "campaign": res.attrs["campaign"], "complete": True, "n_runs": res.n_runs,
                "n_chunks": int(len(res.timings["chunk"])), "chunks_done": int(len(res.timings["chunk"])),
                "counts": {k: int(np.count_nonzero(st == k)) for k in sorted(set(st))},
                "failed_examples": _examples(res.runs)}
    if not folder.path.is_dir():
        raise FesError(f"{path}: neither a results file nor a campaign in progress ({folder.path} is missing)")
    plan = folder.plan()
    done = {int(k): v for k, v in folder.manifest().get("chunks", {}).items()}
    # the shards are the truth (a kill may come between a shard and the manifest)
    for p in folder.path.glob("chunk-*.h5"):
        m = _SHARD.match(p.name)
        if m and int(m.group(1)) not in done and read_shard_header(p) is not None:
            done[int(m.group(1))] = {"file": p.name}
    runs = _runs_skeleton(plan)
    damaged = []
    for chunk in sorted(done):
        p = folder.shard(chunk)
        try:
            with h5py.File(p, "r") as f:
                t = read_table(f["runs"])
        except (OSError, KeyError):  # damaged (or gone since): not done; --resume runs it again
            damaged.append(chunk)
            continue
        runs["status"][t["run"]] = t["status"]
        runs["error"][t["run"]] = t["error"]
    for chunk in damaged:
        del done[chunk]
    st = runs["status"]
    return {"file": str(path), "campaign": plan["campaign"]["id"], "complete": False, "n_runs": int(plan["n_runs"]),
            "n_chunks": int(plan["n_chunks"]), "chunks_done": len(done),
            "counts": {k: int(np.count_nonzero(st == k)) for k in sorted(set(st))},
            "failed_examples": _examples(runs), "resume": _resume_command(plan, path),
            "driver_pid": driver_pid(path), "damaged_chunks": damaged}


def _resume_command(plan: dict, path: Path) -> str:
    """The ``fes campaign run`` that completes the campaign in progress: its databases and plugins as it was
    started with (the plan's provenance), the ``--samples`` and ``--scenario`` that made it differ from its
    record, its file, ``--resume``. (A design added with ``--design`` is not told apart from the record's.)"""
    import shlex

    prov, campaign = plan.get("provenance", {}), plan["campaign"]
    words = ["fes", "campaign", "run", campaign["id"]]
    for p in prov.get("database_paths") or []:
        words += ["--db", p]
    for p in prov.get("plugins") or []:
        words += ["--plugin", p]
    record = campaign.get("record") or {}
    given = (record.get("parameters") or {}).get("samples", {}).get("value")
    if given is not None and "samples" in campaign and int(given) != int(campaign["samples"]):
        words += ["--samples", str(campaign["samples"])]
    listed = [lk.get("to") for lk in record.get("links") or [] if lk.get("role") == "scenario"]
    if listed and "scenarios" in campaign and list(campaign["scenarios"]) != listed:
        for sid in campaign["scenarios"]:
            words += ["--scenario", sid]
    return shlex.join(words + ["-o", str(path), "--resume"])


def failed_designs(designs: dict, run_designs: dict) -> list[tuple[str, int, int, str]]:
    """``(design, failed runs, its runs, the first failure's message)`` for each design that failed in some of
    its runs, from a results file's ``designs`` and ``run_designs`` tables (runs in which a design failed are
    not scored: its figures are those of the others)."""
    out = []
    for j, name in enumerate(designs["id"]):
        mine = run_designs["design"] == j
        failed = np.flatnonzero(mine & (run_designs["status"] == "failed"))
        if failed.size:
            out.append((str(name), int(failed.size), int(np.count_nonzero(mine)), str(run_designs["error"][failed[0]])))
    return out


def design_failure_lines(designs: dict, run_designs: dict) -> list[str]:
    """One line per design that failed in some of its runs (:func:`failed_designs`), as `fes campaign run` and
    `fes benchmark` print them."""
    return [f"design {name} failed in {failed} of its {runs} runs (not scored); the first: {first}"
            for name, failed, runs, first in failed_designs(designs, run_designs)]


def strict_failures(runs: dict, designs: dict, run_designs: dict) -> str | None:
    """What ``--strict`` fails on (exit 1), or None: runs that did not fly to the end (diverged, or their chunk
    failed), and designs that failed in any of their runs."""
    status = runs["status"]
    parts = [f"{np.count_nonzero(status == s)} run(s) {s}" for s in sorted(set(status.tolist()) - {"ok"})]
    parts += [f"design {name} failed in {failed} run(s)" for name, failed, _, _ in failed_designs(designs, run_designs)]
    return "; ".join(parts) or None


def _examples(runs: dict, limit: int = 5) -> list[dict]:
    bad = np.flatnonzero((runs["status"] != "ok") & (runs["status"] != "pending"))
    return [{"run": int(runs["run"][i]), "scenario": str(runs["scenario"][i]), "status": str(runs["status"][i]),
             "error": str(runs["error"][i])} for i in bad[:limit]]
