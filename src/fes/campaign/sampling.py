"""Points of the unit hypercube for a campaign's runs: random, Latin hypercube, or a full-factorial grid.

Every uncertainty of the database maps a point of the unit hypercube to values (:mod:`fes.db.sampling`), so
the three methods differ only in how they place the points:

``random``
    Run ``c`` (its case index in the campaign) gets :func:`fes.db.sampling.random_unit_points` for its own
    index: independent of chunking, worker count and order, and of the number of samples.
``lhs``
    A Latin hypercube over the scenario's dimensions (:class:`scipy.stats.qmc.LatinHypercube`), one design
    of ``samples`` points per scenario, seeded from the campaign seed and the scenario's id.
``grid``
    A full factorial over the campaign's grid axes (each level is a point of the unit interval, see
    :class:`fes.campaign.spec.GridAxis`), ``samples`` repetitions per grid point; the other dimensions are
    drawn at random per run as in ``random``.

The driver computes the points of a whole scenario once and records them with each run, so a run can be
replayed from its id alone.
"""

from __future__ import annotations

import itertools
from typing import Sequence

import numpy as np

from ..db.model import Database
from ..graph.block import stream_id
from .spec import CampaignError, CampaignSpec, parameter_location

#: distributions (and joint kinds) without a bounded support: a grid cannot span them end to end
UNBOUNDED = {"normal", "lognormal"}


def dimension_names(dims: Sequence) -> list[str]:
    """Names of sampling dimensions (``record.param`` or ``record.joint[k]``) from ``sampling.dimensions``."""
    return [str(getattr(d, "name", d)) for d in dims]


def random_points(n_dims: int, seed: int, cases: np.ndarray) -> np.ndarray:
    """(n, n_dims) independent uniform points, one stream per case (the engine's seeding rules)."""
    from ..db import sampling

    cases = np.asarray(cases, dtype=np.int64)
    if n_dims == 0:
        return np.zeros((len(cases), 0))
    return np.asarray(sampling.random_unit_points(n_dims, seed, cases), dtype=float).reshape(len(cases), n_dims)


def scenario_points(spec: CampaignSpec, scenario_id: str, names: Sequence[str], cases: np.ndarray,
                    db: Database | None = None) -> np.ndarray:
    """The unit points of a scenario's sampled cases, shape (spec.samples_per_scenario, len(names)).

    Parameters
    ----------
    names:
        The scenario's sampling dimensions, in the order :func:`fes.db.sampling.dimensions` gives them.
    cases:
        The campaign case index of each sampled case (what seeds its random streams).
    db:
        The database, to refuse a grid over an unbounded distribution with a clear message.
    """
    names = list(names)
    cases = np.asarray(cases, dtype=np.int64)
    n, d = spec.samples_per_scenario, len(names)
    if len(cases) != n:
        raise ValueError(f"expected {n} case indices, got {len(cases)}")
    if spec.sampling == "random":
        return random_points(d, spec.seed, cases)
    if spec.sampling == "lhs":
        return latin_hypercube(d, n, spec.seed, scenario_id)
    if spec.sampling == "grid":
        return grid_points(spec, scenario_id, names, cases, db)
    raise CampaignError.single(f"unknown sampling method {spec.sampling!r}", spec.location)


def latin_hypercube(n_dims: int, n: int, seed: int, scenario_id: str) -> np.ndarray:
    """A Latin hypercube of ``n`` points in ``n_dims`` dimensions, seeded by the campaign seed and scenario."""
    from scipy.stats import qmc

    if n_dims == 0:
        return np.zeros((n, 0))
    rng = np.random.Generator(np.random.PCG64(
        np.random.SeedSequence(seed, spawn_key=(stream_id("campaign.lhs"), stream_id(scenario_id), 0))))
    return qmc.LatinHypercube(d=n_dims, rng=rng).random(n)


def grid_points(spec: CampaignSpec, scenario_id: str, names: list[str], cases: np.ndarray,
                db: Database | None) -> np.ndarray:
    """Full factorial over the grid axes, first axis slowest, ``samples`` repetitions per grid point."""
    cols = []
    for axis in spec.grid:
        if axis.dimension not in names:
            known = ", ".join(names) or "(none: the scenario has no uncertain parameter)"
            raise CampaignError.single(
                f"campaign {spec.id!r}: grid dimension {axis.dimension!r} is not an uncertain dimension of scenario "
                f"{scenario_id!r}; its dimensions are: {known}", parameter_location(db, spec, "grid"))
        kind = distribution_of(db, axis.dimension) if db is not None else None
        if kind in UNBOUNDED:
            raise CampaignError.single(
                f"campaign {spec.id!r}: grid dimension {axis.dimension!r} has a {kind} distribution, which is "
                "unbounded; a grid spans a dimension's support end to end, so give it a bounded one (uniform, "
                "truncnormal, choice, or a polygon or table joint)", parameter_location(db, spec, "grid"))
        cols.append(names.index(axis.dimension))
    points = random_points(len(names), spec.seed, cases)
    levels = np.array(list(itertools.product(*(a.points() for a in spec.grid))), dtype=float)
    points[:, cols] = np.repeat(levels, spec.samples, axis=0)
    return points


def group_points(base_names: Sequence[str], base: np.ndarray, names: Sequence[str], seed: int,
                 cases: np.ndarray) -> np.ndarray:
    """Points for a run whose dimensions are ``names``, reusing the columns of ``base`` for shared dimensions.

    A design linked to a scenario may add uncertain dimensions of its own; the scenario's dimensions keep the
    values every other design's run of the same case has (designs are compared on the same runs), and each
    added dimension is drawn from a stream of its own per case.
    """
    base_names = list(base_names)
    cases = np.asarray(cases, dtype=np.int64)
    out = np.empty((len(cases), len(names)))
    for j, name in enumerate(names):
        if name in base_names:
            out[:, j] = base[:, base_names.index(name)]
        else:
            sid = stream_id(f"campaign.dimension.{name}")
            out[:, j] = [np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(int(c), sid))))
                         .random() for c in cases]
    return out


def distribution_of(db: Database, name: str) -> str | None:
    """The distribution (or joint kind) behind sampling dimension ``name``, ``None`` where unknown."""
    record_id, _, rest = name.partition(".")
    rec = db.records.get(record_id)
    if rec is None:
        return None
    pname = rest.split("[", 1)[0]
    p = rec.parameters.get(pname)
    if p is not None and p.uncertainty is not None:
        return p.uncertainty.distribution
    for j in list(getattr(rec, "joints", None) or []) + list(db.joints):
        if j.name == pname and (not j.parameters or j.parameters[0].split(".", 1)[0] == record_id):
            return j.kind
    return None
