"""Helpers of the figures-of-merit tests: synthetic results files with known answers, written with h5py in the
layout of docs/results-format.md (no simulation), and a small real campaign of a toy database."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "fom"
TOY_BLOCKS = str(ROOT / "tests" / "data" / "campaign" / "toy_blocks.py")
DB_PATHS = [str(ROOT / "fesdb" / "catalogue" / "campaign.xml"), str(DATA / "fom_toy.xml")]
CLI_DB = [a for p in DB_PATHS for a in ("--db", p)] + ["--plugin", TOY_BLOCKS]

STR = h5py.string_dtype("utf-8")
DEG = np.pi / 180


def fault(id, type="fault.actuator.solid_jam", target="act_x", onset=10.0, enable=1.0, **params):
    """A fault member record as a results file stores it (SI values)."""
    p = {"onset": {"value": onset, "unit": "s"}, "enable": {"value": enable, "unit": "1"}}
    for k, v in params.items():
        p[k] = {"value": v}
    return {"id": id, "type": type, "parameters": p, "links": [{"role": "target", "to": target}]}


def actuator(id="act_x", command="fcl.x_cmd", rate_limit=25 * DEG):
    return {"id": id, "type": "actuator.servo", "parameters": {"rate_limit": {"value": rate_limit}},
            "links": [{"port": "command", "to": command}]}


def requirement(id="req", **params):
    return {"id": id, "type": "requirement", "parameters": {k: {"value": v} for k, v in params.items()},
            "links": []}


def scenario(id, n_rows, duration=30.0, members=(), requirements=None, parameters=None, traces=None,
             time=None, nominal_first=False, trace_units=None):
    """A scenario's part of a results file: ``n_rows`` sampled runs, or with ``nominal_first`` its first the
    nominal one (which the figures of merit hold apart from the draws)."""
    return {"id": id, "n_rows": n_rows, "duration": duration, "members": list(members),
            "requirements": requirements, "parameters": parameters or {}, "traces": traces or {},
            "time": np.zeros(0) if time is None else np.asarray(time, float), "nominal_first": nominal_first,
            "trace_units": trace_units or {}}


def design(id, alarms=("any",), sample_time=0.01, cost=None, estimates=(), settings=None, evaluation="",
           closed_loop=False, linear=None):
    return {"id": id, "alarm_names": list(alarms), "sample_time": sample_time, "closed_loop": closed_loop,
            "linear": linear,
            "cost": cost if cost is not None else {"states": 2, "inputs": 3, "outputs": 2},
            "estimate_names": list(estimates), "settings": settings or {}, "evaluation": evaluation}


def _strs(values):
    return np.array([str(v) for v in values], dtype=object)


def write_results(path, scenarios, designs, events=(), masking_time=0.0, run_status=None, design_status=None,
                  design_timings=None, purpose="assessment", campaign="synthetic"):
    """Write a complete results file.

    Runs are numbered scenario after scenario (row i of scenario s is run offset_s + i); every design runs
    every run. ``events``: (run, design index, alarm index, time, edge) rows. ``run_status``: run -> status
    ("diverged", "failed"); ``design_status``: (run, design) -> "failed".
    """
    run_status = run_status or {}
    design_status = design_status or {}
    runs = {k: [] for k in ("run", "scenario", "scenario_index", "group", "case", "sample", "row", "nominal",
                            "designs", "status", "error", "diverged_time", "diverged_signal", "chunk", "attempts")}
    offset = 0
    offsets = []
    for si, s in enumerate(scenarios):
        offsets.append(offset)
        for i in range(s["n_rows"]):
            r = offset + i
            st = run_status.get(r, "ok")
            nominal = s["nominal_first"] and i == 0
            for k, v in (("run", r), ("scenario", s["id"]), ("scenario_index", si), ("group", 0), ("case", r),
                         ("sample", -1 if nominal else i), ("row", i), ("nominal", nominal),
                         ("designs", " ".join(d["id"] for d in designs)), ("status", st),
                         ("error", "" if st == "ok" else f"{st} on purpose"), ("diverged_time", np.nan),
                         ("diverged_signal", ""), ("chunk", si), ("attempts", 1)):
                runs[k].append(v)
        offset += s["n_rows"]
    n = offset
    with h5py.File(path, "w") as f:
        f.attrs.update(format="fes-results", format_version="1", campaign=campaign, n_runs=n, complete=True,
                       fingerprint="synthetic", seed=1, masking_time=masking_time, purpose=purpose)
        g = f.create_group("runs")
        for k, v in runs.items():
            a = np.asarray(v)
            if a.dtype.kind in "OU":
                g.create_dataset(k, data=_strs(v), dtype=STR)
            else:
                g.create_dataset(k, data=a)
        rd = f.create_group("run_designs")
        pairs = [(r, j) for r in range(n) for j in range(len(designs))]
        rd.create_dataset("run", data=np.array([p[0] for p in pairs], dtype=np.int64))
        rd.create_dataset("design", data=np.array([p[1] for p in pairs], dtype=np.int32))
        st = ["failed" if design_status.get(p) == "failed" or run_status.get(p[0], "ok") == "failed" else "ok"
              for p in pairs]
        rd.create_dataset("status", data=_strs(st), dtype=STR)
        rd.create_dataset("error", data=_strs(["failed on purpose" if s == "failed" else "" for s in st]), dtype=STR)
        ev = sorted(events, key=lambda e: (e[0], e[1], e[2], e[3]))
        eg = f.create_group("events")
        for k, j, dt in (("run", 0, np.int64), ("design", 1, np.int32), ("alarm", 2, np.int32), ("time", 3, float),
                         ("edge", 4, np.int8)):
            eg.create_dataset(k, data=np.array([e[j] for e in ev], dtype=dt))
        dg = f.create_group("designs")
        dg.create_dataset("id", data=_strs(d["id"] for d in designs), dtype=STR)
        dg.create_dataset("name", data=_strs(d["id"] for d in designs), dtype=STR)
        dg.create_dataset("version", data=_strs("1" for _ in designs), dtype=STR)
        dg.create_dataset("type", data=_strs("fdd.design" for _ in designs), dtype=STR)
        dg.create_dataset("closed_loop", data=np.array([d.get("closed_loop", False) for d in designs], bool))
        for k in ("alarm_names", "estimate_names", "cost", "settings", "linear"):
            dg.create_dataset(k, data=_strs(json.dumps(d[k]) for d in designs), dtype=STR)
        for k, default in (("residual_names", ["r"]), ("residual_units", [])):
            dg.create_dataset(k, data=_strs(json.dumps(d.get(k, default)) for d in designs), dtype=STR)
        dg.create_dataset("evaluation", data=_strs(d["evaluation"] for d in designs), dtype=STR)
        dg.create_dataset("n_alarms", data=np.array([len(d["alarm_names"]) for d in designs], np.int32))
        dg.create_dataset("sample_time", data=np.array([d["sample_time"] for d in designs], float))
        tm = f.create_group("timings")
        tm.create_dataset("chunk", data=np.arange(len(scenarios)))
        dtg = f.create_group("design_timings")
        rows = design_timings or []
        for k, j, dt in (("chunk", 0, np.int64), ("design", 1, np.int32), ("seconds", 2, float),
                         ("n_runs", 3, np.int64), ("steps", 4, np.int64)):
            dtg.create_dataset(k, data=np.array([r[j] for r in rows], dtype=dt))
        pv = f.create_group("provenance")
        pv.attrs.update(fes_version="test", database_hash="0" * 64, campaign=json.dumps({"id": campaign}),
                        packages=json.dumps({"numpy": np.__version__}), created="2026-12-14T00:00:00+00:00",
                        host="test", platform="test", python="3", plugins="[]", seed=1)
        for si, s in enumerate(scenarios):
            sg = f.create_group(f"scenarios/{s['id']}")
            attrs = dict(index=si, n_rows=s["n_rows"], duration=s["duration"], base_step=0.01, decimation=1,
                         record=json.dumps({"id": s["id"], "type": "scenario", "parameters": {}, "links": []}),
                         members=json.dumps(s["members"]), logs="{}", designs="{}", group_dimensions="{}",
                         sampled_parameters="{}")
            if s["requirements"] is not None:
                attrs["requirements"] = json.dumps(s["requirements"])
            sg.attrs.update(attrs)
            sg.create_dataset("run", data=np.arange(s["n_rows"]) + offsets[si])
            sg.create_dataset("dimensions", data=_strs([]), dtype=STR)
            sg.create_dataset("unit_points", data=np.zeros((s["n_rows"], 0)))
            sg.create_dataset("time", data=s["time"])
            pg = sg.create_group("parameters")
            for k, v in s["parameters"].items():
                pg.create_dataset(k, data=np.asarray(v, float))
            tg = sg.create_group("traces")
            for k, v in s["traces"].items():
                tg.create_dataset(k, data=np.asarray(v, np.float32)).attrs["unit"] = s["trace_units"].get(k, "")
    return path


def pulse(run, on, off=None, design=0, alarm=0):
    """Events of an alarm raised at ``on`` and cleared at ``off`` (None: latched)."""
    out = [(run, design, alarm, on, 1)]
    if off is not None:
        out.append((run, design, alarm, off, -1))
    return out


# -- a small real campaign --------------------------------------------------------------------------------


@lru_cache(maxsize=1)
def toy_db():
    from fes.plugins import import_plugins
    from fes.db import load

    import_plugins([TOY_BLOCKS])
    return load(DB_PATHS)


def run_toy(campaign, output, **kw):
    from fes.campaign.executors import SerialExecutor
    from fes.campaign.runner import run_campaign

    return run_campaign(toy_db(), campaign, output, executor=SerialExecutor(), progress=False,
                        plugins=[TOY_BLOCKS], db_paths=DB_PATHS, **kw)


@lru_cache(maxsize=None)  # every campaign once: a rerun would differ in its timestamps
def toy_results(campaign="fom_toy_mc"):
    """A results file of the toy campaign, run once per test session (in a temporary folder)."""
    import tempfile

    folder = Path(tempfile.mkdtemp(prefix="fes-fom-"))
    out = folder / f"{campaign}.h5"
    run_toy(campaign, out)
    return out


@lru_cache(maxsize=None)
def toy_report(campaign="fom_toy_mc"):
    """The report of :func:`toy_results`, built once per test session: (ReportFiles, folder)."""
    import tempfile

    from fes.report import build_report

    folder = Path(tempfile.mkdtemp(prefix="fes-report-"))
    return build_report(toy_results(campaign), folder)
