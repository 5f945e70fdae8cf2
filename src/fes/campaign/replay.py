"""Replay: re-simulate one run of a campaign from its id alone and compare it with what the campaign stored.

Everything a run needs is in the results file: its scenario, design group, case index (which seeds its
noise), unit point (its uncertainty draw), seed, duration, logged signals and decimation; the database is
found again from the recorded paths (or given) and must have the recorded content hash. Since a run's
arithmetic does not depend on the batch it ran in, the replayed traces and alarm events equal the stored ones
bit for bit.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import AssemblyError, FesError
from ..plugins import import_plugins
from .store import ResultsFile
from .worker import ChunkResult, ChunkTask, simulate_chunk


@dataclass
class Replay:
    """A replayed run: the new simulation, the stored traces, and how they compare."""

    run: int
    scenario: str
    task: ChunkTask
    result: ChunkResult
    stored: dict[str, np.ndarray]
    time: np.ndarray
    units: dict[str, str] = field(default_factory=dict)
    stored_events: dict[str, np.ndarray] = field(default_factory=dict)
    base_step: float = float("nan")
    database_hash: str = ""

    def trace(self, name: str) -> np.ndarray:
        """The replayed (decimated, float32) trace of ``name``."""
        return self.result.traces[name][0]

    def differences(self) -> dict[str, float]:
        """Per stored signal: 0.0 where the replay is bit-identical, else the largest absolute difference."""
        out = {}
        for name, old in self.stored.items():
            new = self.trace(name)
            if new.shape == old.shape and np.array_equal(new, old, equal_nan=True):
                out[name] = 0.0
            elif new.shape != old.shape:
                out[name] = float("inf")
            else:
                with np.errstate(invalid="ignore"):
                    d = np.abs(new.astype(float) - old.astype(float))
                out[name] = float(np.nanmax(d)) if np.isfinite(d).any() else float("inf")
        return out

    @property
    def events_match(self) -> bool:
        """Whether the replay raised and cleared the same alarms at the same times as the campaign."""
        new = self.result.events
        design = np.array([self._design_ids[self.result.designs[j]] for j in new["design"]], dtype=np.int64)
        order = np.lexsort((new["time"], new["alarm"], design))
        replayed = {"design": design[order], "alarm": new["alarm"][order], "time": new["time"][order],
                    "edge": new["edge"][order]}
        return all(np.array_equal(replayed[k], np.asarray(self.stored_events[k])) for k in replayed)

    @property
    def matches(self) -> bool:
        return all(v == 0.0 for v in self.differences().values()) and self.events_match

    _design_ids: dict = field(default_factory=dict, repr=False)


def replay(results: str | Path | ResultsFile, run: int, *, db=None, db_paths: Sequence[str] | None = None,
           plugins: Sequence[str] = ()) -> Replay:
    """Re-simulate run ``run`` of a results file.

    Parameters
    ----------
    db:
        The database (default: loaded from ``db_paths``, or else from the paths the campaign recorded).
    plugins:
        Modules or files registering blocks the campaign used (``--plugin``); never imported from the file.
    """
    res = results if isinstance(results, ResultsFile) else ResultsFile(results)
    n = res.n_runs
    if not 0 <= int(run) < n:
        raise FesError(f"{res.path}: no run {run}; run ids go from 0 to {n - 1}")
    run = int(run)
    prov = res.provenance
    recorded_plugins = json.loads(prov.get("plugins", "[]"))
    import_plugins(plugins)
    if db is None:
        from ..db import load

        paths = db_paths if db_paths else json.loads(prov.get("database_paths", "null"))
        db = load(paths)
        if db.content_hash != prov["database_hash"]:
            where = "the shipped database" if not paths else ", ".join(map(str, paths))
            raise FesError(f"{where} is not the database the campaign ran on (content hash {db.content_hash[:12]} "
                           f"instead of {str(prov['database_hash'])[:12]}); pass --db with that database")
    campaign = json.loads(prov["campaign"])
    groups = json.loads(prov["groups"])
    runs = res.runs
    sid = str(runs["scenario"][run])
    row = int(runs["row"][run])
    g = int(runs["group"][run])
    group = groups[g]
    scen = res.scenarios[sid]
    gdims = json.loads(scen["group_dimensions"])[str(g)]
    names = scen["dimensions"]
    nominal = bool(runs["nominal"][run])
    point = None
    if not nominal:
        up = res.unit_point(run)
        point = up[[names.index(d) for d in gdims]][None, :]
    logs = json.loads(scen["logs"])[str(g)]
    task = ChunkTask(
        chunk=int(runs["chunk"][run]), scenario=sid, designs=tuple(group["designs"]),
        runs=np.array([run], dtype=np.int64), cases=np.array([int(runs["case"][run])], dtype=np.int64),
        unit_points=point, dimensions=tuple(gdims), seed=int(campaign["seed"]), duration=float(scen["duration"]),
        log=tuple(logs), decimation=int(scen["decimation"]),
        parameters=tuple(json.loads(scen["sampled_parameters"])[str(g)]),
        closed_loop=tuple(group["designs"]) if group["closed_loop"] else (),
    )
    try:
        result = simulate_chunk(db, task)
    except AssemblyError as exc:
        if not recorded_plugins:
            raise
        raise FesError(f"{exc}\n(the campaign ran with --plugin {' --plugin '.join(recorded_plugins)})") from None
    stored = {}
    units = {}
    import h5py

    with h5py.File(res.path, "r") as f:
        tg = f["scenarios"][sid]["traces"]
        for name in logs:
            if name in tg:
                stored[name] = tg[name][row]
                units[name] = str(tg[name].attrs.get("unit", ""))
    ev = res.events
    sel = ev["run"] == run
    stored_events = {k: v[sel] for k, v in ev.items()}
    out = Replay(run, sid, task, result, stored, scen["time"], units, stored_events, float(scen["base_step"]),
                 str(prov["database_hash"]))
    out._design_ids = {str(d): i for i, d in enumerate(res.designs["id"])}
    return out
