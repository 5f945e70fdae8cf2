"""What the figures of merit read from a campaign results file (``results.h5``), as arrays.

The figures of merit never simulate and never load the database: everything comes from the file the campaign
runner wrote (layout: ``docs/results-format.md``). :func:`load` reads the tables (runs, run-design pairs,
alarm edges, designs, timings), and per scenario its records (scenario, members, requirements), the per-run
values of the sampled parameters and the trace names; traces themselves are read on demand, one signal of one
scenario at a time (:meth:`CampaignResults.traces`).

A file written before a field existed reads as "not available" for that field (``requirements`` absent:
the default requirement; ``estimate_names`` absent: no estimation figure), never as an error.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from ..campaign.store import version_problem
from ..errors import FesError

FORMAT = "fes-results"


class ResultsError(FesError):
    """A file that is not a readable, complete campaign results file."""


def _table(group: h5py.Group) -> dict[str, np.ndarray]:
    out = {}
    for name, ds in group.items():
        if not isinstance(ds, h5py.Dataset):
            continue
        if h5py.check_string_dtype(ds.dtype) is not None:
            out[name] = ds.asstr()[()].astype(object) if ds.shape and ds.shape[0] else np.array([], dtype=object)
        else:
            out[name] = ds[()]
    return out


def _json(text, default):
    if text is None:
        return default
    if isinstance(text, bytes):
        text = text.decode()
    try:
        return json.loads(text)
    except (TypeError, ValueError):
        return default


@dataclass
class ScenarioResults:
    """One scenario of a campaign: its records, rows (runs) and sampled per-run parameters.

    Attributes
    ----------
    id, index:
        Scenario record id and its position in the campaign.
    duration, base_step:
        Simulated time per run and the engine's base step (s).
    runs:
        Run id of each row, shape (n_rows,).
    record, members:
        The scenario record and its member records as JSON dicts (SI values).
    requirements:
        The requirement records linked to the scenario (JSON dicts), ``None`` when the file does not record
        them (written before requirements were stored).
    parameters:
        ``record.param`` -> per-row values (n_rows, ...) of every sampled parameter (and those derived from
        them); NaN where a row's group did not sample it.
    dimensions, unit_points:
        Sampling dimensions and each row's unit-hypercube point (n_rows, D); NaN for the nominal run.
    time:
        Trace sample times (s).
    trace_names:
        Logged signals ``block.port`` (with their ``unit`` in :attr:`trace_units`).
    """

    id: str
    index: int
    duration: float
    base_step: float
    decimation: int
    runs: np.ndarray
    record: dict
    members: list[dict]
    requirements: list[dict] | None
    parameters: dict[str, np.ndarray]
    dimensions: list[str]
    unit_points: np.ndarray
    time: np.ndarray
    trace_names: list[str]
    trace_units: dict[str, str]
    logs: dict[str, list[str]]

    @property
    def n_rows(self) -> int:
        return len(self.runs)

    def member(self, record_id: str) -> dict | None:
        for m in self.members:
            if m.get("id") == record_id:
                return m
        return None

    @property
    def description(self) -> str:
        return str(self.record.get("description", ""))


@dataclass
class CampaignResults:
    """Everything the figures of merit use from one results file (traces excepted: :meth:`traces`)."""

    path: Path
    attrs: dict
    runs: dict[str, np.ndarray]
    run_designs: dict[str, np.ndarray]
    events: dict[str, np.ndarray]
    designs: dict[str, np.ndarray]
    timings: dict[str, np.ndarray]
    design_timings: dict[str, np.ndarray]
    provenance: dict
    scenarios: dict[str, ScenarioResults] = field(default_factory=dict)

    # -- campaign-level facts -------------------------------------------------------------------------------
    @property
    def n_runs(self) -> int:
        return len(self.runs["run"])

    @property
    def campaign_id(self) -> str:
        return str(self.attrs.get("campaign", ""))

    @property
    def masking_time(self) -> float:
        return float(self.attrs.get("masking_time", 0.0))

    @property
    def purpose(self) -> str:
        return str(self.attrs.get("purpose", "other"))

    @property
    def campaign(self) -> dict:
        return _json(self.provenance.get("campaign"), {})

    @property
    def design_ids(self) -> list[str]:
        return [str(d) for d in self.designs["id"]]

    def design(self, index: int) -> dict:
        """Row ``index`` of the designs table as a dict (JSON columns decoded)."""
        d = {k: v[index] for k, v in self.designs.items()}
        out = {
            "id": str(d["id"]), "name": str(d.get("name", d["id"])), "version": str(d.get("version", "")),
            "type": str(d.get("type", "")), "closed_loop": bool(d.get("closed_loop", False)),
            "alarm_names": [str(a) for a in _json(d.get("alarm_names"), [])],
            "residual_names": [str(a) for a in _json(d.get("residual_names"), [])],
            "residual_units": [str(a) for a in _json(d.get("residual_units"), [])],  # (older files have none)
            "estimate_names": None if "estimate_names" not in d else [str(a) for a in _json(d["estimate_names"], [])],
            "sample_time": float(d.get("sample_time", np.nan)),
            "cost": _json(d.get("cost"), {}),
            "settings": _json(d.get("settings"), {}) if "settings" in d else None,
            "evaluation": str(d.get("evaluation", "")),
            "linear": _json(d.get("linear"), None),  # (older files have none)
        }
        return out

    def rows_in(self, scenario: str, run) -> np.ndarray:
        """Per run id of ``run``: its row in ``scenario`` (an index into the scenario's traces and parameters),
        -1 for a run of another scenario."""
        sc = self.scenarios[scenario]
        rows_of = np.full(self.n_runs, -1, dtype=np.int64)
        rows_of[np.asarray(sc.runs, dtype=np.int64)] = np.arange(sc.n_rows)
        return rows_of[np.asarray(run, dtype=np.int64)]

    # -- traces ---------------------------------------------------------------------------------------------
    def traces(self, scenario: str, signal: str, rows=None) -> np.ndarray:
        """The stored (decimated, float32) trace of ``signal`` for rows ``rows`` of ``scenario``: (n, T, ...)."""
        sc = self.scenarios[scenario]
        if signal not in sc.trace_names:
            raise ResultsError(f"{self.path}: scenario {scenario!r} has no trace {signal!r}")
        with h5py.File(self.path, "r") as f:
            ds = f["scenarios"][scenario]["traces"][signal]
            if rows is None:
                return ds[()]
            rows = np.asarray(rows, dtype=np.int64)
            if rows.size == 0:
                return np.zeros((0, *ds.shape[1:]), dtype=ds.dtype)
            uniq = np.unique(rows)  # h5py reads increasing indices only
            return ds[uniq][np.searchsorted(uniq, rows)]


def load(path: str | os.PathLike) -> CampaignResults:
    """Read a merged campaign results file; a clear error for anything else.

    Raises
    ------
    ResultsError
        The file is missing, not HDF5, not a FES results file, or an incomplete campaign (still running, or
        killed: complete it with ``fes campaign run ... --resume``).
    """
    path = Path(path)
    if not path.exists():
        parts = path.with_name(path.name + ".parts")
        hint = f"; {parts} holds a campaign in progress (complete it with --resume)" if parts.is_dir() else ""
        raise ResultsError(f"{path}: no such file{hint}")
    if not path.is_file():
        raise ResultsError(f"{path}: not a file")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise ResultsError(f"{path}: cannot be read as HDF5 ({exc}); expected a results file written by "
                           "fes campaign run") from None
    with f:
        if f.attrs.get("format") != FORMAT:
            raise ResultsError(f"{path}: not a FES campaign results file (attribute format is "
                               f"{f.attrs.get('format')!r}, expected {FORMAT!r})")
        problem = version_problem(f.attrs)
        if problem:
            raise ResultsError(f"{path}: {problem}")
        if not bool(f.attrs.get("complete", False)):
            raise ResultsError(f"{path}: the campaign is not complete (complete it with fes campaign run ... --resume)")
        missing = [g for g in ("runs", "run_designs", "events", "designs", "scenarios") if g not in f]
        if missing:
            raise ResultsError(f"{path}: results file lacks the group(s) {', '.join(missing)}")
        empty = {}
        res = CampaignResults(
            path=path, attrs=dict(f.attrs), runs=_table(f["runs"]), run_designs=_table(f["run_designs"]),
            events=_table(f["events"]), designs=_table(f["designs"]),
            timings=_table(f["timings"]) if "timings" in f else empty,
            design_timings=_table(f["design_timings"]) if "design_timings" in f else {},
            provenance=dict(f["provenance"].attrs) if "provenance" in f else {},
        )
        for sid, g in f["scenarios"].items():
            a = g.attrs
            params = {}
            for name, ds in g["parameters"].items():
                params[name] = ds[()]
            dims = list(g["dimensions"].asstr()[()]) if "dimensions" in g and g["dimensions"].shape[0] else []
            res.scenarios[sid] = ScenarioResults(
                id=sid, index=int(a.get("index", 0)), duration=float(a.get("duration", np.nan)),
                base_step=float(a.get("base_step", np.nan)), decimation=int(a.get("decimation", 1)),
                runs=g["run"][()], record=_json(a.get("record"), {}), members=_json(a.get("members"), []),
                requirements=_json(a.get("requirements"), None) if "requirements" in a else None,
                parameters=params, dimensions=dims,
                unit_points=g["unit_points"][()] if "unit_points" in g else np.zeros((len(g["run"]), 0)),
                time=g["time"][()], trace_names=sorted(g["traces"]),
                trace_units={k: str(ds.attrs.get("unit", "")) for k, ds in g["traces"].items()},
                logs=_json(a.get("logs"), {}),
            )
    return res
