"""The campaign driver: plan the runs, hand chunks to an executor, write each finished chunk, merge at the end.

>>> from fes import db
>>> from fes.campaign import run_campaign
>>> summary = run_campaign(db.load(), "tuning_jam_sweep", "results.h5", workers=2)

Planning probes every scenario once (one nominal run, assembled, never simulated) with the campaign's designs,
to find the design blocks (passive ones share a simulation; each closed-loop one gets its own), the sampling
dimensions, the signals to log and their units, so that a mistake in the campaign (an unknown scenario, a log
pattern that matches nothing, a design that is not one) is reported before any worker starts.
"""

from __future__ import annotations

import fnmatch
import hashlib
import json
import platform
import socket
import sys
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Sequence

import numpy as np

from .. import __version__
from ..db.model import Database
from ..errors import Problem, UsageError
from ..paths import format_of
from ..plugins import import_plugins
from . import sampling as csampling
from .chunks import Group, Layout, layout
from .executors import Executor, WorkerPayload, make_executor
from .spec import CampaignError, CampaignSpec, parameter_location, record_to_dict
from .store import FORMAT, PartsFolder, ShardInfo, driving, merge, parts_dir, write_shard
from .worker import ChunkTask, design_info, is_design, sampled_ids

#: packages whose versions a results file records
PACKAGES = ("numpy", "scipy", "h5py", "control", "slycot", "lxml", "xmlschema", "dask", "distributed")
#: the design outputs a campaign of ``log_designs`` keeps (those a design has): the report draws its residuals
#: against the thresholds its rule applied
DESIGN_OUTPUTS = ("residuals", "alarms", "estimates", "thresholds")


@dataclass
class ScenarioPlan:
    """What the probe of a scenario found, per group."""

    id: str
    index: int
    duration: float
    base_step: float
    decimation: int
    dimensions: list[str]  # the scenario's: those of group 0, then any a later group's designs add
    group_dimensions: dict[int, list[str]]
    logs: dict[int, list[str]]
    units: dict[str, str]
    designs: dict[int, list[str]]
    parameters: dict[int, list[str]]
    record: dict
    members: list[dict]
    points: dict[int, np.ndarray] = field(default_factory=dict)  # group -> (samples, D_group)
    requirements: list[dict] = field(default_factory=list)  # requirement records, for the figures of merit


@dataclass
class Plan:
    spec: CampaignSpec
    groups: tuple[Group, ...]
    scenarios: list[ScenarioPlan]
    designs: list[dict]
    layout: Layout
    fingerprint: str
    #: what the driver tells before it flies (a closed-loop design whose outputs nothing reads)
    notes: list[str] = field(default_factory=list)
    #: the hashes of the files the runs depend on besides the database, which the fingerprint covers: each
    #: design's (its module, its filter file) and each plugin block type's (kept so that a refused resume can
    #: say which changed)
    code: dict[str, dict[str, list[str]]] = field(default_factory=dict)

    @property
    def design_index(self) -> dict[str, int]:
        return {d["id"]: i for i, d in enumerate(self.designs)}

    def to_json(self, provenance: dict) -> dict:
        n_cases = self.spec.cases_per_scenario
        return {
            "format": "fes-results-plan",
            "fingerprint": self.fingerprint,
            "campaign": self.spec.as_dict(),
            "n_runs": self.layout.n_runs,
            "n_chunks": len(self.layout.chunks),
            "groups": [{"index": g.index, "designs": list(g.designs), "closed_loop": g.closed_loop}
                       for g in self.groups],
            "designs": self.designs,
            "scenarios": [{
                "id": s.id, "index": s.index, "n_rows": n_cases * len(self.groups), "duration": s.duration,
                "base_step": s.base_step, "decimation": s.decimation, "dimensions": s.dimensions,
                "group_dimensions": {str(k): v for k, v in s.group_dimensions.items()},
                "logs": {str(k): v for k, v in s.logs.items()}, "units": s.units,
                "designs": {str(k): v for k, v in s.designs.items()},
                "parameters": {str(k): v for k, v in s.parameters.items()}, "record": s.record, "members": s.members,
                "requirements": s.requirements,
            } for s in self.scenarios],
            "provenance": provenance,
            "code": self.code,
        }


@dataclass
class CampaignSummary:
    """What :func:`run_campaign` did."""

    output: Path
    n_runs: int
    counts: dict[str, int]
    chunks_run: int
    chunks_resumed: int
    wall_s: float
    executor: dict
    already_complete: bool = False

    def line(self) -> str:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(self.counts.items()))
        if self.already_complete:
            return f"{self.output}: already complete ({self.n_runs} runs: {counts})"
        resumed = f", {self.chunks_resumed} chunk(s) kept from before" if self.chunks_resumed else ""
        rate = self.n_runs / self.wall_s if self.wall_s > 0 else float("nan")
        return (f"{self.n_runs} runs ({counts}) in {self.wall_s:.1f} s ({rate:.1f} runs/s, "
                f"{self.executor.get('executor')} x{self.executor.get('workers')}){resumed} -> {self.output}")


# -- planning ---------------------------------------------------------------------------------------------


def _match(patterns: Sequence[str], names: Sequence[str], matched: set[str]) -> list[str]:
    """The signals of ``names`` the log ``patterns`` match, in their order; the patterns that matched any go
    into ``matched`` (a pattern needs to match in one scenario of a campaign only: a fault block's signals are
    in the faulty scenarios alone)."""
    out: list[str] = []
    for pat in patterns:
        hits = [n for n in names if fnmatch.fnmatchcase(n, pat)]
        if hits:
            matched.add(pat)
        out.extend(h for h in hits if h not in out)
    return out


def _requirements(db: Database, record) -> list[str]:
    """Requirement records of a scenario: its own ``requirement`` links, else those of the scenario it extends."""
    seen = set()
    while record is not None and record.id not in seen:
        seen.add(record.id)
        reqs = [link.to for link in record.role_links("requirement") if link.to in db]
        if reqs:
            return reqs
        base = record.role_links("extends")
        record = db[base[0].to] if base and base[0].to in db else None
    return []


def _unstable_filter(block) -> str | None:
    """A note for a state-space design whose filter is unstable (its residuals grow without bound: check-design
    fails it and validate refuses its record, but a campaign flies what it is given), or None."""
    from ..fdd.conformance import unstable_message
    from ..fdd.statespace import StateSpaceDesign, stability

    design = getattr(block, "design", None)
    if not isinstance(design, StateSpaceDesign):
        return None
    verdict, radius = stability(design.filter)
    if verdict != "unstable":
        return None
    return (f"design {block.name!r}: {unstable_message(radius)} (at its sample time, {design.sample_time:g} s); "
            "fes check-design fails it and fes validate refuses its record")


def _source_hashes(block) -> list[str]:
    """SHA-256 of each file a design block's results depend on besides its record (its ``sources()``: the
    team's module, a filter file), or of its class's module for a design block of another kind."""
    from ..fdd.api import source_file

    if hasattr(block, "sources"):
        files = block.sources()
    else:
        f = source_file(type(block))
        files = [f] if f is not None else []
    return _hashes(files)


def _hashes(files) -> list[str]:
    """SHA-256 of each file; a file gone since it was loaded stands in by its name."""
    from ..files import digest

    out = []
    for f in files:
        try:
            out.append(digest(f))
        except OSError:
            out.append(str(f))
    return out


def _plugin_hashes(graphs) -> dict[str, list[str]]:
    """Block type -> SHA-256 of the files of each block class in ``graphs`` that FES does not ship (a plugin's
    module and the modules it imported from its folder): the runs are not the same once one has changed."""
    from .. import __file__ as fes_init
    from ..fdd.api import source_file
    from ..files import imported_beside

    ours = Path(fes_init).resolve().parent
    out: dict[str, list[str]] = {}
    seen: set[tuple[type, bool]] = set()  # (each class once: a graph holds many blocks of one, a campaign many graphs)
    for graph in graphs:
        for b in graph.blocks.values():
            design = is_design(b)
            if (type(b), design) in seen:
                continue
            seen.add((type(b), design))
            f = source_file(type(b))
            if f is None or design or b.type_name in out or Path(f).resolve().is_relative_to(ours):
                continue
            out[b.type_name] = _hashes(dict.fromkeys([Path(f), *imported_beside(f)]))
    return out


def _flight_problems(db: Database, spec: CampaignSpec, sc, duration: float) -> list[Problem]:
    """What makes the flights of scenario ``sc`` in campaign ``spec`` (``duration`` long) not what the campaign
    says: a duration of the campaign's that is not a whole number of the scenario's base steps or that ends
    before every onset of one of its faults (its runs would fly fault-free); a masking time that masks the whole
    flight (the scenario's requirement's, where it gives one, which the figures of merit apply instead of the
    campaign's)."""
    from ..graph.assemble import onset_problems, steps_problem

    problems = []
    if spec.duration is not None:
        where = parameter_location(db, spec, "duration")
        why = steps_problem(duration, sc.base_step)
        if why is not None:
            problems.append(Problem(where, f"campaign {spec.id!r}, scenario {sc.id!r}: {why}", "duration"))
        problems.extend(onset_problems(db, sc, duration, where, f", the duration of campaign {spec.id!r}"))
    # the masking time that scores the runs: the scenario's requirement's where it gives one, else the campaign's
    reqs = _requirements(db, sc.record)
    own = db[reqs[0]].parameters.get("masking_time") if reqs else None
    if own is not None and own.origin != "default":
        masking, where, whose = float(np.asarray(own.value)), own.location, f" of requirement {reqs[0]!r}"
    else:
        masking, where, whose = spec.masking_time, parameter_location(db, spec, "masking_time"), ""
    if masking >= duration:
        problems.append(Problem(where, f"campaign {spec.id!r}: the masking time {masking:g} s{whose} is not shorter "
                                f"than the flight of scenario {sc.id!r} ({duration:g} s): no alarm of its runs would "
                                "count", "masking_time"))
    return problems


def plan_campaign(db: Database, spec: CampaignSpec, probes: dict | None = None) -> Plan:
    """Probe the scenarios and lay out every run and chunk of ``spec``. ``probes`` holds the assemblies made so
    far, by ``(scenario, designs)`` (one nominal run, the designs added): those of a scenario alone may come
    from :func:`fes.graph.assemble.assembly_problems`, and those this makes go into it."""
    from ..db import sampling
    from ..graph.assemble import assemble

    probes = {} if probes is None else probes

    def probe(sid: str, designs: tuple[str, ...]):
        key = (sid, designs)
        if key not in probes:
            probes[key] = assemble(db, sid, 1, extra_members=designs)
        return probes[key]

    first = probe(spec.scenarios[0], spec.designs)
    closed, passive = [], []
    for d in spec.designs:
        block = first.graph.blocks.get(d)
        if block is None or not is_design(block):
            what = "is not a block of the assembled scenario" if block is None else \
                f"is a {block.type_name!r} block, not an FDD design (no alarm_names and 'alarms' output)"
            raise CampaignError.single(f"campaign {spec.id!r}: design {d!r} {what}",
                                       parameter_location(db, spec, "design", d))
        (closed if getattr(block, "closed_loop", False) else passive).append(d)
    groups: list[Group] = []
    if passive or not spec.designs:
        groups.append(Group(0, tuple(passive), False))
    for d in closed:
        groups.append(Group(len(groups), (d,), True))

    dicts: dict[str, dict] = {}  # record -> record_to_dict (the scenarios share most of their members)

    def as_dict(rid: str) -> dict:
        if rid not in dicts:
            dicts[rid] = record_to_dict(db[rid])
        return dicts[rid]

    designs: dict[str, dict] = {}
    notes: list[str] = []  # what the campaign should be told before it flies (it flies all the same)
    code: dict[str, list[str]] = {}  # design -> hashes of the files its results depend on besides the database
    matched: set[str] = set()  # the log patterns that matched a signal
    scenarios = []
    for si, sid in enumerate(spec.scenarios):
        sp = None
        for g in groups:
            asm = probe(sid, g.designs)
            sc = asm.scenario
            blocks = asm.graph.blocks
            ids = sampled_ids(asm)
            dim_objs = sampling.dimensions(db, ids)
            dims = csampling.dimension_names(dim_objs)
            # the parameters a draw moves, and the derived ones that may follow them
            moved = {q for d in dim_objs for q in getattr(d, "parameters", (str(d),))}
            moved |= {q for q in getattr(db, "derived_order", ()) if q.split(".", 1)[0] in ids}
            found = [b for b in blocks.values() if is_design(b)]
            for b in found:
                if b.name not in designs:
                    unstable = _unstable_filter(b)
                    if unstable:
                        notes.append(unstable)
                designs.setdefault(b.name, design_info(b))
                code.setdefault(b.name, _source_hashes(b))
            outputs = [f"{b}.{p}" for b, blk in blocks.items() for p in blk.outputs]
            patterns = list(spec.log) if spec.log else sc.log
            here: set[str] = set()
            log = _match(patterns, outputs, here) if patterns else []
            matched |= here
            missing = [] if spec.log else [pat for pat in patterns if pat not in here]
            if missing:  # the scenario's own list: each of its patterns is its own
                raise CampaignError.single(f"scenario {sid!r}: log pattern {missing[0]!r} matches no signal of it",
                                           sc.location)
            if spec.log_designs:
                log.extend(n for b in found for n in (f"{b.name}.{p}" for p in DESIGN_OUTPUTS if p in b.outputs)
                           if n not in log)
            units = {n: blocks[n.rsplit(".", 1)[0]].outputs[n.rsplit(".", 1)[1]].unit for n in log}
            if sp is None:
                duration = spec.duration if spec.duration is not None else sc.duration
                if not (np.isfinite(duration) and duration > 0):
                    raise CampaignError.single(f"scenario {sid!r}: duration must be positive, got {duration}",
                                               sc.location)
                flights = _flight_problems(db, spec, sc, duration)
                if flights:
                    raise CampaignError(flights)
                sp = ScenarioPlan(
                    id=sid, index=si, duration=float(duration), base_step=float(sc.base_step),
                    decimation=int(spec.decimation or sc.decimation), dimensions=list(dims), group_dimensions={},
                    logs={}, units={}, designs={}, parameters={}, record=as_dict(sc.record.id),
                    members=[as_dict(m) for m in sc.members],
                    requirements=[as_dict(r) for r in _requirements(db, sc.record)])
            sp.group_dimensions[g.index] = dims
            sp.dimensions.extend(d for d in dims if d not in sp.dimensions)
            sp.logs[g.index] = log
            sp.parameters[g.index] = sorted(moved)
            sp.units.update(units)
            sp.designs[g.index] = [b.name for b in found]
        scenarios.append(sp)

    missing = [pat for pat in spec.log if pat not in matched]
    if missing:
        raise CampaignError.single(f"campaign {spec.id!r}: log pattern {missing[0]!r} matches no signal of any of "
                                   f"its scenarios ({', '.join(spec.scenarios)})", parameter_location(db, spec, "log"))
    lay = layout(spec, groups)
    for sp in scenarios:
        cases = lay.sampled_cases(sp.index)
        base_names = sp.group_dimensions[groups[0].index]
        base = csampling.scenario_points(spec, sp.id, base_names, cases, db)
        for g in groups:
            names = sp.group_dimensions[g.index]
            sp.points[g.index] = base if names == base_names else \
                csampling.group_points(base_names, base, names, spec.seed, cases)

    h = hashlib.sha256()
    h.update(spec.fingerprint.encode())
    h.update(db.content_hash.encode())
    h.update(json.dumps([[g.designs, g.closed_loop] for g in groups]).encode())
    h.update(json.dumps(code, sort_keys=True).encode())  # a design's code or filter file edited: not the same runs
    # a plugin block's code edited: not the same runs either
    plugin_code = _plugin_hashes(a.graph for a in probes.values())
    h.update(json.dumps(plugin_code, sort_keys=True).encode())
    h.update(json.dumps([[s.id, s.group_dimensions, s.logs, s.duration, s.decimation] for s in scenarios],
                        sort_keys=True).encode())
    h.update(json.dumps([[c.start, c.stop] for c in lay.chunks]).encode())  # a shard belongs to one layout
    for g in groups:
        if not g.closed_loop:
            continue
        d = g.designs[0]
        unread = [sid for sid in spec.scenarios
                  if not any(src[0] == d for src in probe(sid, g.designs).graph.wires.values())]
        if unread:
            notes.append(f"design {d!r} declares closed_loop, but no block of {', '.join(unread)} reads its outputs: "
                         "it flies a simulation of its own that it does not change (a scenario wires its outputs "
                         f"into the aircraft, a link to \"{d}.PORT\" on the input they act on: docs/designs.md)")
    return Plan(spec, tuple(groups), scenarios, list(designs.values()), lay, h.hexdigest(), notes,
                {"designs": code, "plugins": plugin_code})


def _tasks(plan: Plan, pending: Sequence[int]):
    """The task of each pending chunk, built lazily (its unit points sliced from the scenario's)."""
    lay, spec = plan.layout, plan.spec
    for c in pending:
        ch = lay.chunks[c]
        sp = plan.scenarios[ch.scenario_index]
        g = plan.groups[ch.group]
        sl = slice(ch.start, ch.stop)
        nominal = lay.nominal[sl]
        sampled = ~nominal.all()  # the nominal run's row of unit points is not read: any sample's stands in
        yield ChunkTask(
            chunk=ch.index, scenario=ch.scenario, designs=g.designs,
            runs=np.arange(ch.start, ch.stop, dtype=np.int64), cases=lay.case[sl].copy(),
            unit_points=sp.points[g.index][np.maximum(lay.sample[sl], 0)] if sampled else None,
            nominal=nominal.copy() if sampled and nominal.any() else None,
            dimensions=tuple(sp.group_dimensions[g.index]), seed=spec.seed, duration=sp.duration,
            log=tuple(sp.logs[g.index]), decimation=sp.decimation, parameters=tuple(sp.parameters[g.index]),
            closed_loop=g.designs if g.closed_loop else (),
        )


def warm_up_chunk(plan: Plan, pending: Sequence[int]) -> ChunkTask:
    """The task of the first of the ``pending`` chunks with sampled runs (whose noise draws compile too), else
    of the first: what the workers' warm-up flies a small copy of (:mod:`fes.campaign.warmup`)."""
    lay = plan.layout
    sampled = [c for c in pending if not lay.nominal[lay.chunks[c].start:lay.chunks[c].stop].all()]
    return next(_tasks(plan, (sampled or list(pending))[:1]))


def _shard_info(plan: Plan, task: ChunkTask) -> ShardInfo:
    lay = plan.layout
    ch = lay.chunks[task.chunk]
    sp = plan.scenarios[ch.scenario_index]
    n = ch.n_runs
    points = np.full((n, len(sp.dimensions)), np.nan)
    if task.unit_points is not None:
        cols = [sp.dimensions.index(d) for d in task.dimensions]
        points[:, cols] = task.unit_points
        if task.nominal is not None:  # the nominal run, with no point of its own
            points[task.nominal] = np.nan
    return ShardInfo(chunk=ch.index, scenario=ch.scenario, group=ch.group, rows=lay.row[ch.start:ch.stop],
                     unit_points=points, design_index=plan.design_index,
                     expected_designs=tuple(sp.designs[ch.group]))


# -- provenance -------------------------------------------------------------------------------------------


def provenance(db: Database, executor: Executor, plugins: Sequence[str], db_paths) -> dict:
    packages = {}
    for name in PACKAGES:
        try:
            packages[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return {
        "fes_version": __version__,
        "database_hash": db.content_hash,
        "database_files": [{"path": f.path, "revision": f.revision, "sha256": f.sha256} for f in db.files],
        "database_paths": None if db_paths is None else [str(Path(p).resolve()) for p in db_paths],
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "packages": packages,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "executor": executor.describe(),
        "plugins": list(plugins),
    }


# -- running ----------------------------------------------------------------------------------------------


def run_campaign(
    db: Database,
    campaign: str | CampaignSpec,
    output: str | Path,
    *,
    executor: Executor | None = None,
    workers: int | None = None,
    resume: bool = False,
    progress: bool | None = None,
    plugins: Sequence[str] = (),
    db_paths: Sequence[str] | None = None,
    max_attempts: int = 3,
) -> CampaignSummary:
    """Run (or complete, with ``resume``) a campaign and write its merged results to ``output``.

    Parameters
    ----------
    db:
        The database holding the campaign, its scenarios and designs.
    campaign:
        A campaign record id, or a :class:`CampaignSpec`.
    executor:
        Where chunks run (default: :class:`~fes.campaign.executors.ProcessExecutor` with ``workers``).
    resume:
        Complete a campaign a kill interrupted: finished chunks are kept, the others run. Without it an
        existing output or parts folder is an error.
    progress:
        Show a progress bar (default: when standard error is a terminal).
    plugins:
        Modules or ``.py`` files to import in the driver and in every worker (blocks and designs that are not
        installed through entry points).
    db_paths:
        The paths the database was loaded from (recorded so that ``fes replay`` can load it again; ``None``
        for the shipped database).
    """
    t0 = time.perf_counter()
    output = Path(output)
    plugins = tuple(str(p) for p in plugins)
    import_plugins(plugins)
    spec = campaign if isinstance(campaign, CampaignSpec) else CampaignSpec.from_db(db, campaign)
    with driving(output):  # one driver a campaign: a second one is refused, not let loose on the same shards
        return _drive(db, spec, output, executor, workers, resume, progress, plugins, db_paths, max_attempts, t0)


def _drive(db, spec, output, executor, workers, resume, progress, plugins, db_paths, max_attempts, t0):
    """:func:`run_campaign`'s work, this process holding the campaign's file."""
    folder = PartsFolder(parts_dir(output))
    other = format_of(output) if output.is_file() else None
    if other not in (None, FORMAT):
        raise UsageError(f"{output} exists and is not a campaign's results (its format is {other!r}): write "
                         "elsewhere, or remove it first")
    if not resume and (output.exists() or folder.path.exists()):
        what = output if output.exists() else folder.path
        raise UsageError(f"{what} exists; pass --resume to complete that campaign, or remove it first")
    if resume and output.is_file() and not folder.exists():
        plan = plan_campaign(db, spec)
        done = _complete_output(output, plan)
        return CampaignSummary(output, plan.layout.n_runs, done, 0, len(plan.layout.chunks),
                               time.perf_counter() - t0, {"executor": "none", "workers": 0}, already_complete=True)

    executor = executor or make_executor(workers=workers, max_attempts=max_attempts)
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    bar = None
    with executor:
        # the workers start (spawn, imports, the database) while the driver plans
        executor.start(WorkerPayload(db, plugins))
        plan = plan_campaign(db, spec)
        for note in plan.notes:
            print(f"fes campaign: {note}", file=sys.stderr)
        lay = plan.layout
        expected = {c.index: c.n_runs for c in lay.chunks}
        old = folder.plan_or_none() if folder.path.is_dir() else None
        if old is not None:
            if old.get("fingerprint") != plan.fingerprint:
                raise UsageError(f"{folder.path} holds a campaign run with other settings, another database or "
                                 f"other versions of its designs (campaign {old.get('campaign', {}).get('id')!r}); "
                                 "remove it to start afresh")
            plan_json = old
            done = folder.finished(plan.fingerprint, expected)
            sessions = folder.sessions(plan_json, done, old.get("provenance"))
        elif folder.path.is_dir():
            # The plan is missing or damaged, but the shards name the campaign they belong to (its fingerprint):
            # the plan is written again from this one, and its shards are kept, if none is of another.
            foreign = folder.foreign_shards(plan.fingerprint)
            if foreign:
                raise UsageError(f"{folder.plan_path} cannot be read, and {folder.path} holds {len(foreign)} "
                                 f"shard(s) of another campaign ({foreign[0]} ...); remove it to start afresh")
            plan_json = plan.to_json(provenance(db, executor, plugins, db_paths))
            done = folder.finished(plan.fingerprint, expected)
            sessions = folder.sessions(plan_json, done)  # (read before the manifest is written anew)
            folder.create(plan_json)
            print(f"fes campaign: {folder.plan_path} could not be read; written again from campaign "
                  f"{spec.id!r}, whose {len(done)} finished chunk(s) are kept", file=sys.stderr)
        else:
            plan_json = plan.to_json(provenance(db, executor, plugins, db_paths))
            folder.create(plan_json)
            done, sessions = {}, []
        # this driver session, after those before it (each chunk of done marked with the session that finished it)
        session = len(sessions)
        sessions.append({"executor": executor.describe(), "started": started, "host": socket.gethostname()})
        folder.record(plan_json, done, sessions)
        resumed = len(done)
        pending = [c.index for c in lay.chunks if c.index not in done]
        if pending:
            executor.warm_up(warm_up_chunk(plan, pending))

        bar = _progress_bar(lay.n_runs, sum(v["n_runs"] for v in done.values()), progress)
        counts: dict[str, int] = {}
        tasks = {}

        def tracked():
            for task in _tasks(plan, pending):
                tasks[task.chunk] = task
                yield task

        try:
            for result in executor.map(tracked()) if pending else ():
                task = tasks.pop(result.chunk)
                write_shard(folder.path, plan.fingerprint, _shard_info(plan, task), result)
                done[result.chunk] = {"file": folder.shard(result.chunk).name, "n_runs": result.n_runs,
                                      "attempts": result.attempts, "session": session}
                folder.record(plan_json, done, sessions)
                for st in result.status:
                    counts[st] = counts.get(st, 0) + 1
                if bar is not None:
                    bar.update(result.n_runs)
                    bad = sum(v for k, v in counts.items() if k != "ok")
                    if bad:
                        bar.set_postfix_str(f"{bad} not ok", refresh=False)
        finally:
            if bar is not None:
                bar.close()
    merge(folder, output)
    folder.remove()
    final = _complete_output(output, plan)
    return CampaignSummary(output, lay.n_runs, final, len(pending), resumed, time.perf_counter() - t0,
                           executor.describe())


def _complete_output(output: Path, plan: Plan) -> dict[str, int]:
    import h5py

    from .store import read_table

    try:
        with h5py.File(output, "r") as f:
            if f.attrs.get("format") != FORMAT:
                raise UsageError(f"{output} exists and is not a FES results file; remove it or choose another name")
            if f.attrs.get("fingerprint") != plan.fingerprint:
                held = f.attrs.get("campaign")
                raise UsageError(f"{output} holds the results of a campaign with other settings, another "
                                 "database or other versions of its designs"
                                 + (f" (campaign {held!r})" if held is not None else "")
                                 + "; choose another name (or remove it, if those results are no longer wanted)")
            st = read_table(f["runs"])["status"]
    except OSError as exc:
        raise UsageError(f"{output} exists but cannot be read ({exc}); remove it") from None
    return {k: int(np.count_nonzero(st == k)) for k in sorted(set(st))}


def _progress_bar(total: int, initial: int, progress: bool | None):
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", desc="campaign", dynamic_ncols=True, smoothing=0.1,
                file=sys.stderr)
