"""Campaign records: scenarios x designs x samples, how they are sampled, chunked and logged.

A campaign is a database record of type ``campaign`` (catalogue: ``fesdb/catalogue/campaign.xml``)::

    <record id="jam_sweep" type="campaign">
      <parameter name="samples" value="20"/>
      <parameter name="sampling" value="grid"/>
      <parameter name="grid" value="fault_jam.position=5"/>
      <parameter name="seed" value="2026"/>
      <parameter name="chunk_size" value="10"/>
      <parameter name="masking_time" value="5" unit="s"/>
      <link role="scenario" to="cruise_jam_ail_li"/>
      <link role="design" to="hinf_global"/>
    </record>

Everything else a run needs (its uncertainties, correlated ones included, noise, duration) comes from the
scenario's records. :class:`CampaignSpec` is the checked, immutable form of the record; it is what the driver
hands to the workers and what a results file records as provenance.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field

import numpy as np

from ..db.model import Database, Record
from ..errors import Location, ProblemList, ProblemsError, UsageError
from ..graph.assemble import MAX_SEED, abstract_problem

CAMPAIGN_TYPE = "campaign"
SAMPLING_METHODS = ("random", "lhs", "grid")
PURPOSES = ("tuning", "assessment", "sweep", "other")

#: parameter defaults, the same as the catalogue's (a test checks they agree)
DEFAULTS: dict[str, object] = {
    "samples": 1,
    "sampling": "random",
    "grid": "",
    "seed": 0,
    "chunk_size": 25,
    "nominal": 1,
    "log": "",
    "decimation": 0,
    "log_designs": 1,
    "masking_time": 0.0,
    "duration": 0.0,
    "purpose": "other",
}


class CampaignError(ProblemsError):
    """A campaign record that cannot be run (bad sampling settings, unknown scenario, bad grid)."""


@dataclass(frozen=True)
class GridAxis:
    """One dimension of a full-factorial grid: its sampling dimension name and its number of levels.

    Level ``i`` of ``L`` is the unit-interval point ``i / (L - 1)`` (0.5 for a single level), so the
    levels span the dimension's support end to end through its inverse CDF: a uniform fault size on
    [1, 5] deg with 5 levels gives 1, 2, 3, 4 and 5 deg.
    """

    dimension: str
    levels: int

    def points(self) -> np.ndarray:
        if self.levels == 1:
            return np.array([0.5])
        return np.arange(self.levels) / (self.levels - 1)


@dataclass(frozen=True)
class CampaignSpec:
    """A campaign record, checked.

    Attributes
    ----------
    id:
        The campaign record's id.
    scenarios, designs:
        Record ids linked in the roles ``scenario`` and ``design``, in file order.
    samples:
        Monte Carlo samples per scenario (``random``, ``lhs``), or repetitions per grid point (``grid``).
    sampling:
        ``random`` (independent draws per run), ``lhs`` (Latin hypercube over the scenario's uncertain
        dimensions, scipy.stats.qmc) or ``grid`` (full factorial over :attr:`grid`, the other dimensions
        drawn at random per run).
    grid:
        Grid axes (``grid`` sampling only).
    seed:
        Campaign seed: every random stream of every run derives from it and the run's case index.
    chunk_size:
        Runs per chunk of work, fixed by the campaign (never by the number of workers).
    nominal:
        Whether each scenario also gets one nominal run (no uncertainty, no noise), the reference that
        repetitions are plotted against.
    log:
        Signal patterns (``block.port``, globs allowed) to keep as decimated traces; empty: the scenario's
        own ``log`` list.
    decimation:
        Keep every n-th base step of the traces; ``None``: the scenario's decimation.
    log_designs:
        Also keep every design's ``residuals``, ``alarms``, ``estimates`` and ``thresholds`` (the threshold its
        rule applied, where it outputs one) as traces.
    masking_time:
        Time (s) after the start during which alarms do not count (trim transients); recorded for the
        figures of merit, which apply it.
    duration:
        Simulated time (s) per run; ``None``: each scenario's duration.
    purpose:
        ``tuning``, ``assessment``, ``sweep`` or ``other`` (reported with the results).
    record:
        The record as a JSON-ready dict (provenance).
    """

    id: str
    scenarios: tuple[str, ...]
    designs: tuple[str, ...] = ()
    samples: int = 1
    sampling: str = "random"
    grid: tuple[GridAxis, ...] = ()
    seed: int = 0
    chunk_size: int = 25
    nominal: bool = True
    log: tuple[str, ...] = ()
    decimation: int | None = None
    log_designs: bool = True
    masking_time: float = 0.0
    duration: float | None = None
    purpose: str = "other"
    record: dict = field(default_factory=dict, compare=False, hash=False)
    location: Location = field(default_factory=Location, compare=False, hash=False)

    def __post_init__(self):
        problems = ProblemList()
        if not self.scenarios:
            problems.add(self.location, f"campaign {self.id!r} links no scenario (add <link role=\"scenario\" "
                         "to=\"SCENARIO_ID\"/>)")
        if len(set(self.scenarios)) != len(self.scenarios):
            problems.add(self.location, f"campaign {self.id!r} links a scenario twice")
        if len(set(self.designs)) != len(self.designs):
            problems.add(self.location, f"campaign {self.id!r} links a design twice")
        if self.sampling not in SAMPLING_METHODS:
            problems.add(self.location, f"sampling must be one of {', '.join(SAMPLING_METHODS)}, got "
                         f"{self.sampling!r}")
        if self.sampling == "grid" and not self.grid:
            problems.add(self.location, "sampling 'grid' needs grid axes, e.g. grid=\"fault.size=5 mass=3\"")
        if self.sampling != "grid" and self.grid:
            problems.add(self.location, f"grid axes are given but sampling is {self.sampling!r} (set "
                         "sampling=\"grid\")")
        for name, v, lo in (("samples", self.samples, 1), ("chunk_size", self.chunk_size, 1), ("seed", self.seed, 0)):
            if v < lo:
                problems.add(self.location, f"{name} must be at least {lo}, got {v}")
        if self.seed >= MAX_SEED:
            problems.add(self.location, f"seed must be below 2**63 (kept with the results as a 64-bit integer), "
                         f"got {self.seed}")
        if self.decimation is not None and self.decimation < 1:
            problems.add(self.location, f"decimation must be at least 1, got {self.decimation}")
        if not (np.isfinite(self.masking_time) and self.masking_time >= 0):
            problems.add(self.location, f"masking_time must be a non-negative time, got {self.masking_time}")
        if self.duration is not None and not (np.isfinite(self.duration) and self.duration > 0):
            problems.add(self.location, f"duration must be positive, got {self.duration}")
        if self.purpose not in PURPOSES:
            problems.add(self.location, f"purpose must be one of {', '.join(PURPOSES)}, got {self.purpose!r}")
        problems.raise_if_any(CampaignError)

    # -- derived figures --------------------------------------------------------------------------------
    @property
    def grid_points(self) -> int:
        return int(np.prod([a.levels for a in self.grid], dtype=np.int64)) if self.grid else 1

    @property
    def samples_per_scenario(self) -> int:
        """Sampled (non-nominal) cases per scenario."""
        return self.samples * (self.grid_points if self.sampling == "grid" else 1)

    @property
    def cases_per_scenario(self) -> int:
        """Cases per scenario, the nominal one included."""
        return self.samples_per_scenario + int(self.nominal)

    def as_dict(self) -> dict:
        d = asdict(self)
        d.pop("location")
        d["grid"] = [[a.dimension, a.levels] for a in self.grid]
        for k in ("scenarios", "designs", "log"):
            d[k] = list(d[k])
        return d

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> "CampaignSpec":
        d = json.loads(text)
        d["grid"] = tuple(GridAxis(str(n), int(L)) for n, L in d.get("grid", ()))
        for k in ("scenarios", "designs", "log"):
            d[k] = tuple(d.get(k, ()))
        return cls(**d)

    @property
    def fingerprint(self) -> str:
        """A hash of everything that decides the campaign's runs (not its record's provenance)."""
        d = self.as_dict()
        d.pop("record")
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()

    # -- from the database ------------------------------------------------------------------------------
    @classmethod
    def from_record(cls, record: Record) -> "CampaignSpec":
        """Read and check a ``campaign`` record; every problem is reported with the record's file and line."""
        if record.type != CAMPAIGN_TYPE:
            raise CampaignError.single(f"record {record.id!r} is a {record.type!r}, not a campaign", record.location)
        problems = ProblemList()

        def where(name):
            p = record.parameters.get(name)
            return p.location if p is not None and p.location != Location() else record.location

        def raw(name):
            p = record.parameters.get(name)
            return DEFAULTS[name] if p is None else p.value

        def integer(name, allow_zero_as_none=False):
            v = raw(name)
            try:
                a = float(np.asarray(v, dtype=float).reshape(()))
            except (TypeError, ValueError):
                problems.add(where(name), f"campaign {record.id!r}: {name} must be a whole number, got {v!r}")
                return None
            if not np.isfinite(a) or a != round(a):
                problems.add(where(name), f"campaign {record.id!r}: {name} must be a whole number, got {a:g}")
                return None
            a = int(round(a))
            return None if allow_zero_as_none and a == 0 else a

        def real(name):
            v = raw(name)
            try:
                return float(np.asarray(v, dtype=float).reshape(()))
            except (TypeError, ValueError):
                problems.add(where(name), f"campaign {record.id!r}: {name} must be a number, got {v!r}")
                return 0.0

        def text(name):
            v = raw(name)
            if not isinstance(v, str):
                problems.add(where(name), f"campaign {record.id!r}: {name} must be text, got {v!r}")
                return str(DEFAULTS[name])
            return v.strip()

        grid = ()
        grid_text = text("grid")
        if grid_text:
            try:
                grid = parse_grid(grid_text)
            except ValueError as exc:
                problems.add(where("grid"), f"campaign {record.id!r}: grid: {exc}")
        values = dict(
            samples=integer("samples"), seed=integer("seed"), chunk_size=integer("chunk_size"),
            nominal=integer("nominal"), decimation=integer("decimation", allow_zero_as_none=True),
            log_designs=integer("log_designs"),
        )
        for flag in ("nominal", "log_designs"):
            if values[flag] not in (None, 0, 1):
                problems.add(where(flag), f"campaign {record.id!r}: {flag} must be 0 or 1, got {values[flag]}")
        duration = real("duration")
        problems.raise_if_any(CampaignError)
        return cls(
            id=record.id,
            scenarios=tuple(link.to for link in record.role_links("scenario")),
            designs=tuple(link.to for link in record.role_links("design")),
            samples=values["samples"],
            sampling=text("sampling"),
            grid=grid,
            seed=values["seed"],
            chunk_size=values["chunk_size"],
            nominal=bool(values["nominal"]),
            log=tuple(text("log").split()),
            decimation=values["decimation"],
            log_designs=bool(values["log_designs"]),
            masking_time=real("masking_time"),
            duration=None if duration == 0 else duration,
            purpose=text("purpose"),
            record=record_to_dict(record),
            location=record.location,
        )

    @classmethod
    def from_db(cls, db: Database, campaign_id: str) -> "CampaignSpec":
        """The campaign ``campaign_id`` of ``db``, its scenarios and designs checked to exist."""
        rec = db.records.get(campaign_id)
        if rec is None or rec.type != CAMPAIGN_TYPE:
            known = ", ".join(sorted(r.id for r in db.of_type(CAMPAIGN_TYPE))) or "(none)"
            if rec is None:
                raise UsageError(f"no campaign {campaign_id!r} in the database; campaigns: {known}")
            raise UsageError(f"record {campaign_id!r} is a {rec.type!r}, not a campaign; campaigns: {known}")
        spec = cls.from_record(rec)
        problems = ProblemList()
        for link in rec.links:
            if link.role in ("scenario", "design") and link.to not in db:
                problems.add(link.location if link.location != Location() else rec.location,
                             f"campaign {rec.id!r} links {link.to!r} as a {link.role}, but there is no such record")
            elif link.role == "scenario" and db[link.to].type != "scenario":
                problems.add(link.location if link.location != Location() else rec.location,
                             f"campaign {rec.id!r} links {link.to!r} as a scenario, but it is a {db[link.to].type!r}")
            elif link.role == "scenario" and (base := abstract_problem(db, link.to)) is not None:
                problems.add(link.location if link.location != Location() else rec.location,
                             f"campaign {rec.id!r} links {link.to!r}: {base.message}")
        problems.raise_if_any(CampaignError)
        return spec


def parse_grid(text: str) -> tuple[GridAxis, ...]:
    """``"fault.size=5 mass_cg.mass_cg[0]=3"`` -> grid axes (dimension name, number of levels)."""
    axes = []
    for item in text.split():
        name, sep, levels = item.partition("=")
        if not sep or not name:
            raise ValueError(f"expected DIMENSION=LEVELS items separated by spaces, got {item!r}")
        try:
            n = int(levels)
        except ValueError:
            raise ValueError(f"{item!r}: the number of levels must be a whole number") from None
        if n < 1:
            raise ValueError(f"{item!r}: at least one level")
        if any(a.dimension == name for a in axes):
            raise ValueError(f"dimension {name!r} is given twice")
        axes.append(GridAxis(name, n))
    return tuple(axes)


def record_to_dict(record: Record) -> dict:
    """A record as plain JSON-ready data (SI values), for provenance and the figures of merit."""
    params = {}
    for name, p in record.parameters.items():
        entry = {"value": p.value if p.is_text else np.asarray(p.value).tolist(), "unit": p.unit,
                 "dimension": p.dimension}
        if p.expr:
            entry["expr"] = p.expr
        if p.origin != "file":  # the catalogue's default, or a link: what the record itself did not say
            entry["origin"] = p.origin
        if p.uncertainty is not None:
            entry["uncertainty"] = {"distribution": p.uncertainty.distribution,
                                    **{k: np.asarray(v).tolist() for k, v in p.uncertainty.args.items()}}
        params[name] = entry
    links = []
    for link in record.links:
        kind = "port" if link.port is not None else "parameter" if link.parameter is not None else "role"
        links.append({kind: getattr(link, kind), "to": link.to})
    out = {"id": record.id, "type": record.type, "parameters": params, "links": links}
    joints = getattr(record, "joints", None) or []
    if joints:
        out["joints"] = [{"name": j.name, "kind": j.kind, "parameters": list(j.parameters),
                          **{k: np.asarray(v).tolist() for k, v in j.data.items()}} for j in joints]
    if record.location.file != "<python>":
        out["location"] = str(record.location)
    return out


def parameter_location(db: Database | None, spec: CampaignSpec, name: str, to: str | None = None) -> Location:
    """The line of the campaign record's parameter ``name`` (with ``to``: of its link in the role ``name`` to
    ``to``), where the record gives it; else the record's."""
    rec = db.records.get(spec.id) if db is not None else None
    if rec is None or rec.location != spec.location:  # (a spec made in Python)
        return spec.location
    if to is not None:
        links = [lk for lk in rec.role_links(name) if lk.to == to]
        return links[0].location if links and links[0].location != Location() else spec.location
    return rec.given_at(name)


def campaigns(db: Database) -> list[CampaignSpec | CampaignError]:
    """Every campaign of ``db``, checked (a record that fails its check is given as its error)."""
    out = []
    for rec in sorted(db.of_type(CAMPAIGN_TYPE), key=lambda r: r.id):
        if rec.type != CAMPAIGN_TYPE:
            continue
        try:
            out.append(CampaignSpec.from_record(rec))
        except CampaignError as exc:
            out.append(exc)
    return out
