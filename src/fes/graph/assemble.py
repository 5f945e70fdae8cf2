"""Assembly: database + scenario record + uncertainty draws -> a checked simulation :class:`Graph`.

A scenario (record type ``scenario``) names the records that make up the graph by ``member`` links (a member
of type ``group`` stands for its own members), may build on another scenario (``extends``: members and
parameters inherited, the child's parameters win), names its initial condition (``initial``: a record whose
type has a registered initialiser, e.g. a trim), and holds the base step, the duration and the signals to
log. Its port links may rewire a member's input: ``<link port="act_ail_li.command" to="pilot.roll"/>``.

Every member whose type has a registered block class becomes a block named after its record id. A member
without a block class that links to another member by a ``target`` role (a fault, an FDD evaluation setting)
is attached to its target: the target block finds it in ``ctx.attachments``. Anything else is an error.

Per-run parameters come from :func:`fes.db.sampling.sample`; the operating point from the initialiser,
propagated along the wires so that every block can start in equilibrium from ``ctx.op(port)``. Every problem
(unknown type, unknown port, missing link, bad parameter) is reported at once with the record's file and
line, before any step runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from ..db.model import Database, Record, RecordType
from ..errors import AssemblyError, FesError, Location, Problem, ProblemList, ProblemsError, from_user_code, raised
from .block import Block, BlockContext, Params, block_class
from .graph import Graph

SCENARIO_TYPE = "scenario"
#: seeds are stored with the results as 64-bit signed integers
MAX_SEED = 2**63
GROUP_TYPE = "group"


@dataclass
class Attachment:
    """A record attached to a block (a fault on an actuator): its record and per-run parameters."""

    record: Record
    params: Params


@dataclass
class Scenario:
    """A scenario record with its inheritance resolved."""

    id: str
    record: Record
    members: list[str]
    parameters: dict[str, object]
    rewires: dict[tuple[str, str], str]
    initial: str | None
    location: Location
    #: parameter name -> the scenario record of the chain that gives the value it flies with, and where that
    #: record writes it (None: the catalogue's default)
    origins: dict[str, tuple[str, Location | None]] = field(default_factory=dict)

    def origin(self, name: str) -> str:
        """Where parameter ``name`` was set, as messages name it (``scenario 'sc_x', fesdb/scenarios.xml:89:7``;
        ``scenario 'sc_x', the catalogue's default``), or ""."""
        if name not in self.origins:
            return ""
        rid, where = self.origins[name]
        return f"scenario {rid!r}, {where if where is not None else 'the catalogue' + chr(39) + 's default'}"

    def location_of(self, name: str) -> Location:
        """The line that sets parameter ``name``; the scenario's own record's for a catalogue default."""
        where = self.origins.get(name, ("", None))[1]
        return where if where is not None else self.location

    @property
    def base_step(self) -> float:
        return float(np.asarray(self.parameters["base_step"]))

    @property
    def base_step_origin(self) -> str:
        """Where the base step was set (see :attr:`origins`), or ""."""
        return self.origin("base_step")

    @property
    def duration(self) -> float:
        return float(np.asarray(self.parameters["duration"]))

    @property
    def log(self) -> list[str]:
        v = self.parameters.get("log", "")
        return v.split() if isinstance(v, str) else list(v)

    @property
    def decimation(self) -> int:
        return int(np.asarray(self.parameters.get("decimation", 1)))


@dataclass
class Assembly:
    """The result of :func:`assemble`: the graph and what went into it."""

    graph: Graph
    scenario: Scenario
    values: dict[str, np.ndarray]
    operating_point: dict[str, np.ndarray]
    run_indices: np.ndarray
    seed: int
    attachments: dict[str, list[Attachment]] = field(default_factory=dict)


# -- initialisers -----------------------------------------------------------------------------------------

Initialiser = Callable[..., Mapping[str, np.ndarray]]
_INITIALISERS: dict[str, Initialiser] = {}
#: what a message adds where a record's type has no block: the type may be a plugin's
_PLUGIN_HINT = "a type a plugin implements? (--plugin FILE.py)"
#: the initialisers cheap enough to run on every scenario's nominal values when a database is validated
_VALIDATED: set[str] = set()


def register_initialiser(type_name: str, *, validate: bool = False):
    """Decorator: ``f(record, db, values, members, n_runs) -> {"record.port": per-run array}``.

    ``values`` holds the sampled per-run parameters ("record.param" -> (n_runs, *shape)), so each run is
    initialised (trimmed) for its own mass, CG and speed. A prefix ``"initial.trim"`` also matches
    ``"initial.trim.rcam"``. With ``validate``, :func:`scenario_problems` (``fes validate``) runs it on each
    scenario's nominal values (``values`` empty, one run), so that an initial condition it refuses (a flight
    condition outside the aircraft's envelope, no trim) is reported before anything is flown.
    """

    def deco(f: Initialiser) -> Initialiser:
        _INITIALISERS[type_name] = f
        if validate:
            _VALIDATED.add(type_name)
        return f

    return deco


def initialiser_for(type_name: str, *, validated: bool = False) -> Initialiser | None:
    """The initialiser of records of ``type_name`` (or of its nearest prefix); with ``validated``, only one
    registered to run when a database is validated."""
    from .block import _load_builtin_and_plugins

    _load_builtin_and_plugins()  # initialisers live beside the blocks they start
    parts = type_name.split(".")
    for i in range(len(parts), 0, -1):
        name = ".".join(parts[:i])
        f = _INITIALISERS.get(name)
        if f is not None:
            return f if not validated or name in _VALIDATED else None
    return None


# -- scenario resolution ----------------------------------------------------------------------------------


def is_abstract(record: Record) -> bool:
    """Whether a scenario record is a base for others (its own ``abstract`` parameter, never inherited)."""
    p = record.parameters.get("abstract")
    return p is not None and float(np.asarray(p.value)) > 0.5


def scenario_ids(db: Database) -> list[str]:
    """The scenarios to fly, in file order: every ``scenario`` record that is not a base."""
    return [r.id for r in db.of_type(SCENARIO_TYPE) if r.type == SCENARIO_TYPE and not is_abstract(r)]


def abstract_problem(db: Database, scenario_id: str) -> Problem | None:
    """Why ``scenario_id`` is not one to fly where it is abstract, naming the scenarios to fly that extend it
    (through other bases too); None where it is not (or is not a scenario)."""
    record = db.records.get(scenario_id)
    if record is None or record.type != SCENARIO_TYPE or not is_abstract(record):
        return None
    below, bases, seen = [], [scenario_id], {scenario_id}
    while bases:
        base = bases.pop(0)
        for r in db.of_type(SCENARIO_TYPE):
            if r.id not in seen and any(lk.to == base for lk in r.role_links("extends")):
                seen.add(r.id)
                (bases if is_abstract(r) else below).append(r.id)
    return Problem(record.location, f"scenario {scenario_id!r} is abstract (abstract = 1): a base that other "
                   "scenarios extend and complete, not one to fly" +
                   (f"; fly one that extends it: {', '.join(below)}" if below else ""), "abstract")


def resolve_scenario(db: Database, scenario_id: str) -> Scenario:
    """The scenario ``scenario_id`` with ``extends`` chains and ``group`` members expanded."""
    if scenario_id not in db:
        known = ", ".join(sorted(scenario_ids(db))) or "(none)"
        raise AssemblyError.single(f"no scenario {scenario_id!r} in the database; scenarios: {known}")
    record = db[scenario_id]
    if record.type != SCENARIO_TYPE:
        raise AssemblyError.single(
            f"record {scenario_id!r} is a {record.type!r}, not a scenario", record.location, "type"
        )
    chain: list[Record] = []
    seen: set[str] = set()
    r = record
    while True:
        if r.id in seen:
            raise AssemblyError.single(
                "scenario inheritance cycle: " + " -> ".join(c.id for c in chain) + f" -> {r.id}", r.location
            )
        seen.add(r.id)
        chain.append(r)
        parents = r.role_links("extends")
        if not parents:
            break
        if len(parents) > 1:
            raise AssemblyError.single(f"scenario {r.id!r} extends more than one scenario", parents[1].location)
        parent = db.records.get(parents[0].to)
        if parent is None or parent.type != SCENARIO_TYPE:
            raise AssemblyError.single(f"scenario {r.id!r} extends {parents[0].to!r}, which is not a scenario",
                                       parents[0].location)
        r = parent

    members: list[str] = []
    parameters: dict[str, object] = {}
    rewires: dict[tuple[str, str], str] = {}
    initial = None
    origins: dict[str, tuple[str, Location | None]] = {}
    for r in reversed(chain):  # base first, so the child's settings win
        for name, p in r.parameters.items():
            if p.origin == "default" and name in parameters:
                continue  # a catalogue default of the child does not override what a parent gives
            parameters[name] = p.value
            where = None if p.origin == "default" or not p.location.line else p.location
            origins[name] = (r.id, where)
        for link in r.links:
            if link.role == "member":
                for m in _expand_member(db, link.to, link.location, []):
                    if m not in members:
                        members.append(m)
            elif link.role == "initial":
                initial = link.to
            elif link.port is not None and "." in link.port:
                blk, port = link.port.rsplit(".", 1)
                rewires[(blk, port)] = link.to
    return Scenario(scenario_id, record, members, parameters, rewires, initial, record.location, origins)


def steps_problem(duration: float, base_step: float) -> str | None:
    """Why a flight of ``duration`` is not a whole number of base steps (the engine flies whole steps, so it
    would fly another duration than the one asked for, silently), or None."""
    steps = round(duration / base_step) if np.isfinite(duration) and base_step > 0 else 0
    if steps >= 1 and math.isclose(steps * base_step, duration, rel_tol=1e-9):
        return None
    if steps < 1:
        return (f"the duration {duration:g} s is not a whole number of base steps: it is shorter than one "
                f"({base_step:g} s)")
    return (f"the duration {duration:g} s is not a whole number of base steps ({base_step:g} s): the engine would "
            f"fly {steps * base_step:g} s")


def duration_problem(scenario: Scenario) -> Problem | None:
    """A scenario whose duration is not a whole number of its base steps (:func:`steps_problem`), at the line
    of the duration (or of the base step, where the scenario gives that and takes its duration from a base)."""
    why = steps_problem(scenario.duration, scenario.base_step)
    if why is None:
        return None

    def own(name):
        p = scenario.record.parameters.get(name)
        return p is not None and p.origin != "default"

    where = scenario.location_of("duration")
    if own("base_step") and not own("duration"):  # its own base step against an inherited duration: its line
        where = scenario.location_of("base_step")
    return Problem(where, f"scenario {scenario.id!r}: {why}", "duration")


def scenario_problems(db: Database, flagged: set[str] | None = None) -> list[Problem]:
    """What makes a scenario of ``db`` (every one to fly) wrong as a whole, beyond its records' own checks: an
    ``extends`` chain or a group that does not resolve; a duration that is not a whole number of base steps; an
    initial condition its initialiser refuses at the nominal values (those registered with ``validate``: a trim
    outside the aircraft's envelope, or with none); a fault of a type nothing computes; and a fault whose onset,
    every value its draws may take, falls at or after the end of the flight (its runs would fly fault-free).
    The scenarios found wrong go into ``flagged`` (those whose assembly would only say it again)."""
    problems: list[Problem] = []
    flagged = set() if flagged is None else flagged
    initialised: dict[str, Problem | None] = {}  # initial record -> its problem (scenarios share them)
    typed: dict[str, Problem | None] = {}  # fault record -> the problem of its type
    for sid in scenario_ids(db):
        record = db[sid]
        try:
            sc = resolve_scenario(db, sid)
        except AssemblyError as exc:
            problems.extend(exc.problems)
            flagged.add(sid)
            continue
        found: list[Problem] = []
        for rid in sc.members:  # a fault no model computes and no block (a plugin's) implements
            rec = db.records.get(rid)
            if rec is not None and rec.type.startswith("fault."):
                if rid not in typed:
                    why = fault_type_problem(rec)
                    typed[rid] = Problem(rec.location, why, "type") if why else None
                    found.extend([typed[rid]] if why else [])
                elif typed[rid] is not None:
                    flagged.add(sid)  # (said at its first scenario)
        steps = duration_problem(sc) if "duration" in sc.parameters else None
        if steps is not None:
            found.append(steps)
        initial = db.records.get(sc.initial) if sc.initial else None
        if initial is not None and initial.id not in initialised:
            initialised[initial.id] = None
            start = initialiser_for(initial.type, validated=True)
            try:
                if start is not None:
                    start(initial, db, {}, sc.members, 1)
            except FesError as exc:
                where = exc.location if getattr(exc, "location", None) else initial.location
                initialised[initial.id] = Problem(where, f"scenario {record.id!r}: {exc.message}", "initial")
                found.append(initialised[initial.id])
        elif initial is not None and initialised[initial.id] is not None:
            flagged.add(sid)
        if "duration" in sc.parameters:
            found.extend(onset_problems(db, sc, sc.duration))
        if found:
            flagged.add(sid)
            problems.extend(found)
    return problems


def _block_problems(exc: FesError, rec: Record) -> list[Problem]:
    """The problems of the error a block's constructor raised, each where it lies: one located in another
    record (a fault attached to the block, a record it reads) keeps that record's file and line, and names the
    block where its message does not; one without a location (a parameter of the block's own) is the block's
    record's, at the parameter's line where the error names a parameter the record gives."""
    own = f"record {rec.id!r} ({rec.type})"
    here = rec.given_at(getattr(exc, "parameter", None) or "")

    def named(message: str) -> str:  # (a ParameterError's text names its block already)
        return message if repr(rec.id) in message else f"{own}: {message}"

    problems = getattr(exc, "problems", None)
    if problems is None:  # a plain FesError, perhaps at a place of its own
        problems = [Problem(exc.location or Location(), exc.message, "parameter")]
    if all(p.location == Location() for p in problems):
        return [Problem(here, named(exc.message), "parameter")]
    out = []
    for p in problems:
        if p.location == Location():
            out.append(Problem(here, named(p.message), p.code))
        elif repr(rec.id) in p.message:
            out.append(p)
        else:
            out.append(Problem(p.location, f"{p.message} (in {own}, {rec.location})", p.code))
    return out


def onset_problems(db: Database, sc: Scenario, duration: float, where: Location | None = None,
                   why: str = "") -> list[Problem]:
    """The faults of scenario ``sc`` whose onset, every value its draws may take, falls at or after
    ``duration`` (its runs would fly fault-free), each at its onset's line or at ``where`` (a campaign's
    duration), ``why`` saying whose duration it is where it is not the scenario's."""
    problems = []
    for rid in sc.members:
        fault = db.records.get(rid)
        onset = None if fault is None or not fault.type.startswith("fault.") else fault.parameters.get("onset")
        if onset is None or onset.is_text:
            continue
        unc, nominal = onset.uncertainty, float(np.asarray(onset.value))
        if unc is None:
            earliest, shown = nominal, f"{nominal:g} s"
        elif "low" in unc.args or unc.distribution == "choice":  # draws bounded below
            earliest = float(np.min(unc.args["low" if "low" in unc.args else "values"]))
            shown = f"{nominal:g} s (drawn from {earliest:g} s)"
        else:  # a draw may fall anywhere
            continue
        if earliest >= duration:
            problems.append(Problem(where or onset.location, f"scenario {sc.id!r}: fault {rid!r} begins at {shown}, "
                                    f"at or after the end of the flight ({duration:g} s{why}): its runs would "
                                    "fly fault-free", "onset"))
    return problems


def assembly_problems(db: Database, skip: set[str] = frozenset(),
                      assemblies: dict | None = None) -> tuple[list[Problem], set[str]]:
    """``fes validate``'s assembly of each scenario to fly, but those of ``skip`` (found wrong already), as
    ``fes simulate`` builds it: at its nominal values, one run. What the assembly refuses (a fault's target
    that is not a block of the scenario, a block's parameters its class refuses, a base step that does not
    divide a sample time, an unconnected input) is returned once each with the scenarios it stopped, and each
    assembly that holds goes into ``assemblies`` under ``(scenario, ())`` (what
    :func:`fes.campaign.runner.plan_campaign` probes a scenario with, no design added)."""
    problems: dict[Problem, None] = {}  # (in order, once: scenarios share their members)
    failed: set[str] = set()
    for sid in scenario_ids(db):
        if sid in skip:
            continue
        try:
            asm = assemble(db, sid, 1)
        except ProblemsError as exc:
            problems.update(dict.fromkeys(exc.problems))
        except FesError as exc:
            where = exc.location if exc.location is not None else db[sid].location
            problems[Problem(where, f"scenario {sid!r}: {exc.message}", "assembly")] = None
        else:
            if assemblies is not None:
                assemblies[(sid, ())] = asm
            continue
        failed.add(sid)
    return list(problems), failed


def fault_type_problem(rec: Record) -> str | None:
    """Why a ``fault.*`` record cannot fly (its type is neither a mode the actuators' and sensors' models
    compute, :data:`fes.systems.faults.FAULT_MODES`, nor a block's, a plugin's), or None."""
    from ..systems.faults import FAULT_MODES

    if rec.type in FAULT_MODES or block_class(rec.type) is not None:
        return None
    actuator = sorted(m.rsplit(".", 1)[1] for m in FAULT_MODES if m.startswith("fault.actuator."))
    sensor = sorted({m.split(".")[2] for m in FAULT_MODES if m.startswith("fault.sensor.")})
    return (f"fault {rec.id!r} has type {rec.type!r}, which no fault model computes and no block implements "
            f"(a plugin's? give it with --plugin FILE.py); the models compute fault.actuator."
            f"{{{', '.join(actuator)}}} and fault.sensor.{{{', '.join(sensor)}}}")


def _expand_member(db: Database, rid: str, where: Location, stack: list[str]) -> list[str]:
    rec = db.records.get(rid)
    if rec is None:
        raise AssemblyError.single(f"member {rid!r} is not in the database", where, "link")
    if rec.type != GROUP_TYPE:
        return [rid]
    if rid in stack:
        raise AssemblyError.single("group cycle: " + " -> ".join(stack + [rid]), rec.location)
    out = []
    for link in rec.role_links("member"):
        out.extend(_expand_member(db, link.to, link.location, stack + [rid]))
    return out


# -- assembly ---------------------------------------------------------------------------------------------


def assemble(
    db: Database,
    scenario_id: str,
    n_runs: int = 1,
    *,
    seed: int = 0,
    run_indices: Sequence[int] | None = None,
    unit_points: np.ndarray | str | None = None,
    overrides: Mapping[str, object] | None = None,
    noise: bool | None = None,
    extra_members: Sequence[str] = (),
    nominal: Sequence[bool] | np.ndarray | None = None,
) -> Assembly:
    """Build the graph of ``scenario_id`` for a batch of runs.

    Parameters
    ----------
    n_runs:
        Runs in the batch (ignored when ``run_indices`` is given).
    seed:
        Campaign seed: uncertainty draws and every block's noise streams derive from it and the run index.
    run_indices:
        Global index of each run in its campaign (default ``0 .. n_runs-1``).
    unit_points:
        ``None`` for the nominal run (no uncertainty), ``"random"`` for independent per-run draws, or an
        array (n_runs, D) of points of the unit hypercube (Latin hypercube, grid) from the campaign.
    overrides:
        ``"record.param"`` -> value (scalar or per-run array) applied after sampling (a parametric sweep).
    noise:
        Whether noise sources are on; default: off for the nominal runs (``unit_points=None``, or those of
        ``nominal``), else on.
    nominal:
        Per run (n_runs,), the nominal runs of a batch of sampled ones (their rows of ``unit_points`` are not
        read): each gets the nominal values and, unless ``noise`` is True, no noise; it flies as it would
        alone (``unit_points=None``), to the bit.
    extra_members:
        Records added to the scenario's members (the FDD designs a campaign runs on the scenario).
    """
    from ..db import sampling

    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < MAX_SEED:
        raise AssemblyError.single(f"the seed must be a whole number from 0 to {MAX_SEED - 1}, got {seed!r}")
    scenario = resolve_scenario(db, scenario_id)
    for rid in extra_members:
        for m in _expand_member(db, rid, scenario.location, []):
            if m not in scenario.members:
                scenario.members.append(m)
    runs = np.arange(n_runs, dtype=np.int64) if run_indices is None else np.asarray(run_indices, dtype=np.int64)
    n = len(runs)
    if n < 1:
        raise AssemblyError.single("a batch needs at least one run")
    nominal_rows = None if nominal is None or unit_points is None else np.asarray(nominal, dtype=bool).reshape(-1)
    if nominal_rows is not None and len(nominal_rows) != n:
        raise FesError(f"nominal has {len(nominal_rows)} entries for a batch of {n} runs")
    if nominal_rows is not None and nominal_rows.all():
        unit_points, nominal_rows = None, None  # every run nominal
    elif nominal_rows is not None and not nominal_rows.any():
        nominal_rows = None
    quiet = None
    if noise is None:
        noise = unit_points is not None
        quiet = nominal_rows
    problems = ProblemList()
    steps = duration_problem(scenario)
    if steps is not None:
        problems.add(steps.location, steps.message, steps.code)

    # Which members are blocks and which are attached to a block.
    block_ids: list[str] = []
    attached: dict[str, list[Record]] = {}
    for rid in scenario.members:
        rec = db[rid]
        if block_class(rec.type) is not None:
            block_ids.append(rid)
            continue
        targets = rec.role_links("target")
        role = db.types[rec.type].role_specs.get("target") if rec.type in db.types else None
        if targets:
            attached.setdefault(targets[0].to, []).append(rec)
        elif role is not None:  # (a fault, a manoeuvre: a record that acts on the block it targets)
            kinds = f", a record of type {' or '.join(role.types)}" if role.types else ""
            problems.add(rec.location, f"record {rid!r} ({rec.type}) has no target: link it to the block it acts "
                         f"on (<link role=\"target\" to=\"RECORD_ID\"/>{kinds})", "link")
        else:
            problems.add(rec.location, f"record {rid!r} has type {rec.type!r}, for which no block is registered "
                         f"(and it has no target to attach to): {_PLUGIN_HINT}", "type")
    for target, recs in attached.items():
        if target not in block_ids:
            for rec in recs:
                problems.add(rec.location, f"{rec.id!r} targets {target!r}, which is not a block of scenario "
                             f"{scenario.id!r}", "link")
    problems.raise_if_any(AssemblyError)

    # Per-run parameter values.
    sampled_ids = block_ids + [r.id for recs in attached.values() for r in recs]
    if scenario.initial:
        sampled_ids.append(scenario.initial)
    if isinstance(unit_points, str):
        if unit_points != "random":
            raise FesError(f"unit_points must be None, 'random' or an array, got {unit_points!r}")
        dims = sampling.dimensions(db, sampled_ids)
        unit_points = sampling.random_unit_points(len(dims), seed, runs)
    if nominal_rows is None:
        raw = sampling.sample(db, sampled_ids, unit_points, n_runs=n)
    else:  # the nominal runs' rows from the nominal values
        points = np.where(nominal_rows[:, None], 0.5, np.asarray(unit_points, dtype=float))
        raw = sampling.sample(db, sampled_ids, points, n_runs=n)
        for k, v in sampling.sample(db, sampled_ids, None, n_runs=1).items():
            raw[k] = np.array(raw[k])
            raw[k][nominal_rows] = v[0]
    values = {k: _per_run(v, n, _param_shape(db, k)) for k, v in raw.items()}
    for key, v in (overrides or {}).items():
        if key not in values:
            raise FesError(f"override {key!r}: no such real parameter among the scenario's records")
        values[key] = _per_run(v, n, values[key].shape[1:])

    # Operating point from the initial condition, propagated along the wires.
    wires = _wires(db, scenario, block_ids, problems)
    op: dict[str, np.ndarray] = {}
    if scenario.initial:
        init_rec = db.records.get(scenario.initial)
        f = initialiser_for(init_rec.type) if init_rec is not None else None
        if f is None:
            problems.add(scenario.location, f"initial condition {scenario.initial!r} has no registered initialiser",
                         "type")
        else:
            problems.raise_if_any(AssemblyError)
            op = dict(f(init_rec, db, values, block_ids, n))
            _propagate(op, wires)

    attachments = {rid: [Attachment(a, _params(a, values, n)) for a in recs] for rid, recs in attached.items()}

    def linked_of(rec: Record) -> dict[str, list[Attachment]]:
        out: dict[str, list[Attachment]] = {}
        for link in rec.links:
            if link.role is not None and link.to in db.records:
                target = db[link.to]
                out.setdefault(link.role, []).append(Attachment(target, _params(target, values, n)))
        return out

    graph = Graph(base_step=scenario.base_step, base_step_origin=scenario.base_step_origin)
    mismatched: set[str] = set()  # types whose class's ports are not the catalogue's: said once
    for rid in block_ids:
        rec = db[rid]
        ctx = BlockContext(name=rid, n_runs=n, base_step=scenario.base_step, seed=seed, run_indices=runs,
                           operating_point=op, attachments=attachments.get(rid, []), noise=noise, quiet=quiet,
                           linked=linked_of(rec), location=rec.location,
                           base_step_origin=scenario.base_step_origin)
        try:
            block: Block = block_class(rec.type)(_params(rec, values, n), ctx)
        except FesError as exc:  # each problem at its own line where it has one (an attached fault's)
            problems.extend(_block_problems(exc, rec))
            continue
        except Exception as exc:  # a plugin's block: its file and line (in FES's own, a bug with its traceback)
            if not from_user_code(exc):
                raise
            problems.add(rec.location, f"record {rid!r} ({rec.type}): its block raised {raised(exc)}", "block")
            continue
        mismatch = port_mismatch(block, db.types[rec.type])
        if mismatch:  # left out of the graph: its links and wires would only say it again, port by port
            if rec.type not in mismatched:
                mismatched.add(rec.type)
                problems.add(rec.location, mismatch, "port")
            continue
        graph.add(block, rec.location)
        for port, src in block.wiring().items():
            if (rid, port) in wires:
                problems.add(rec.location, f"input {rid}.{port} is wired by the block and by a link", "wire")
            elif src.split(".", 1)[0] not in graph.blocks and src.split(".", 1)[0] not in block_ids:
                problems.add(rec.location, f"{rid}.{port} reads {src!r}, but record {src.split('.', 1)[0]!r} is "
                             f"not a member of scenario {scenario.id!r}", "link")
            else:
                wires[(rid, port)] = (src, rec.location)
    for dst, (src, where) in wires.items():
        graph.connect(src, f"{dst[0]}.{dst[1]}", where)
    problems.raise_if_any(AssemblyError)
    graph.check()
    return Assembly(graph, scenario, values, op, runs, seed, attachments)


def port_mismatch(block: Block, rtype: RecordType) -> str | None:
    """Why ``block``'s ports are not its catalogue type's: the ports its class declares that the type does not
    (records and scenarios link by the catalogue's names, so no link can reach them); None where there are
    none. A type's port the class leaves out is no mismatch: a block may declare an optional one only where it
    is used (FTFC's estimates), and a link to it is refused at the link."""
    inputs = [p for p in block.inputs if rtype.input(p) is None]
    outputs = [p for p in block.outputs if rtype.output(p) is None]
    if not inputs and not outputs:
        return None
    where = f"{Path(rtype.location.file).name}:{rtype.location.line}"
    return (f"class {_class_shown(type(block))} declares {_ports(inputs, outputs)}, which the catalogue type "
            f"{rtype.name} ({where}) does not: it declares {_ports(list(rtype.inputs), list(rtype.outputs), True)}")


def _ports(inputs: list[str], outputs: list[str], every: bool = False) -> str:
    """``inputs x, z / output out``; with ``every``, ``no inputs`` for a side without ports too."""
    sides = [f"{what}{'s' if len(names) > 1 else ''} {', '.join(names)}" if names else f"no {what}s"
             for what, names in (("input", inputs), ("output", outputs)) if names or every]
    return " / ".join(sides)


def _class_shown(cls: type) -> str:
    """``module.Class (file.py:line)``, a plugin file's module by the file's name."""
    import inspect

    from ..plugins import module_shown

    name = f"{module_shown(cls.__module__)}.{cls.__qualname__}"
    try:
        lines, first = inspect.getsourcelines(cls)
    except (OSError, TypeError):  # no source to point at (a class made at run time)
        return name
    line = first + next(i for i, text in enumerate(lines) if text.lstrip().startswith("class "))  # past decorators
    return f"{name} ({Path(inspect.getsourcefile(cls)).name}:{line})"


def class_port_problems(db: Database) -> list[Problem]:
    """``fes validate``'s check of the block classes FES does not ship (a plugin's, an installed package's)
    against their catalogue types (:func:`port_mismatch`), once per type: each member of a scenario to fly
    whose type is such a class's is built alone, at its nominal values for one run and the scenario's base
    step. A block that needs more of the scenario to be built (its trim, its attachments) is left to the
    assembly, which reports it at its record."""
    from ..db import sampling
    from .block import _own

    problems: list[Problem] = []
    checked: set[str] = set()
    for sid in scenario_ids(db):
        try:
            sc = resolve_scenario(db, sid)
        except AssemblyError:  # (scenario_problems reports it)
            continue
        for rid in sc.members:
            rec = db[rid]
            cls = block_class(rec.type)
            if cls is None or _own(cls) or rec.type in checked:
                continue
            values = {k: _per_run(v, 1, _param_shape(db, k)) for k, v in sampling.sample(db, [rid]).items()}
            ctx = BlockContext(name=rid, n_runs=1, base_step=sc.base_step, location=rec.location)
            try:
                block = cls(_params(rec, values, 1), ctx)
            except Exception:  # noqa: BLE001 - it needs more of a scenario: its flight reports it
                continue
            checked.add(rec.type)
            mismatch = port_mismatch(block, db.types[rec.type])
            if mismatch:
                problems.append(Problem(rec.location, mismatch, "port"))
    return problems


def _params(rec: Record, values: Mapping[str, np.ndarray], n: int) -> Params:
    """A record's parameters for a block of ``n`` runs: text as it is, reals from ``values`` (``record.param``
    -> per-run array) where sampled, else its value for every run."""
    return Params({
        name: p.value if p.is_text else values.get(f"{rec.id}.{name}", _per_run(p.value, n, p.shape))
        for name, p in rec.parameters.items()
    })


def _param_shape(db: Database, qualified: str) -> tuple[int, ...]:
    rid, name = qualified.split(".", 1)
    return db[rid].parameters[name].shape


def _per_run(v, n: int, shape: tuple[int, ...]) -> np.ndarray:
    """A value of per-run shape ``shape`` given bare, as (1, *shape) or as (n, *shape) -> (n, *shape)."""
    a = np.asarray(v, dtype=float)
    if a.shape == tuple(shape):
        a = a[None]
    return np.ascontiguousarray(np.broadcast_to(a, (n, *shape)))


def _wires(db: Database, scenario: Scenario, block_ids: list[str], problems: ProblemList):
    """Input (block, port) -> (source "record.port", location), scenario rewires applied."""
    wires: dict[tuple[str, str], tuple[str, Location]] = {}
    members = set(block_ids)
    for rid in block_ids:
        for link in db[rid].links:
            if link.port is None:
                continue
            wires[(rid, link.port)] = (link.to, link.location)
    for (blk, port), to in scenario.rewires.items():
        if blk not in members:
            problems.add(scenario.location, f"scenario {scenario.id!r} rewires {blk}.{port}, but {blk!r} is not a "
                         "member block", "link")
            continue
        wires[(blk, port)] = (to, scenario.location)
    for (blk, port), (to, where) in wires.items():
        src = to.split(".", 1)[0]
        if src in scenario.members and src not in members:  # attached to its target, for want of a block class
            problems.add(where, f"input {blk}.{port} is linked to {to!r}, but no block is registered for the type "
                         f"of record {src!r} ({db[src].type}), which has no outputs then: {_PLUGIN_HINT}", "link")
        elif src not in members:
            problems.add(where, f"input {blk}.{port} is linked to {to!r}, but record {src!r} is not a member of "
                         f"scenario {scenario.id!r}", "link")
    return wires


def _propagate(op: dict[str, np.ndarray], wires) -> None:
    """Give both ends of every wire the operating-point value known at either end."""
    pairs = [(f"{d[0]}.{d[1]}", src) for d, (src, _) in wires.items()]
    changed = True
    while changed:
        changed = False
        for dst, src in pairs:
            if dst in op and src not in op:
                op[src] = op[dst]
                changed = True
            elif src in op and dst not in op:
                op[dst] = op[src]
                changed = True
