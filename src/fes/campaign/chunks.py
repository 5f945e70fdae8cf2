"""The layout of a campaign: run ids, cases, and the chunks of work they are cut into.

Vocabulary
----------
case
    One draw of a scenario's uncertainties and noise: its *case index* (global in the campaign) seeds every
    random stream of the run, as ``SeedSequence(seed, spawn_key=(case, stream_id))``. Each scenario has
    ``cases_per_scenario`` cases: the nominal one first (if the campaign asks for it), then the samples.
group
    The designs simulated together: every passive design of the campaign in one group (they read the same
    bus of the same simulation), each closed-loop design in a group of its own. The same case is simulated
    once per group, with the same uncertainties and noise, so designs are compared on the same runs.
run
    One simulation: a (scenario, group, case). Its *run id* is its stable index in the campaign, ordered by
    scenario, then group, then case; the runs of one scenario and group have consecutive ids.
chunk
    Consecutive runs of one scenario and group, at most ``chunk_size`` sampled ones (the first chunk also
    holds the nominal run, without noise, as it would fly alone: a batch of one run costs nearly as much as
    a batch of sixty): the unit of work. Chunking depends on the campaign only, never on the number of
    workers, and no result depends on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .spec import CampaignSpec


@dataclass(frozen=True)
class Group:
    """Designs simulated together. ``closed_loop``: a design whose outputs feed back into the aircraft."""

    index: int
    designs: tuple[str, ...]
    closed_loop: bool = False

    @property
    def label(self) -> str:
        return " ".join(self.designs) if self.designs else "(no design)"


@dataclass(frozen=True)
class Chunk:
    """Runs ``start <= run < stop`` (run ids), all of one scenario and one group; ``nominal``: its first run is
    the nominal one."""

    index: int
    start: int
    stop: int
    scenario: str
    scenario_index: int
    group: int
    nominal: bool

    @property
    def n_runs(self) -> int:
        return self.stop - self.start


@dataclass
class Layout:
    """Every run of a campaign (one row each, indexed by run id) and its chunks.

    Attributes
    ----------
    scenario_index, group, case, sample, row, nominal, chunk:
        Per run (arrays of length ``n_runs``). ``sample`` is the index of the sampled case within its
        scenario (-1 for the nominal run); ``row`` the run's row in its scenario's tables (traces,
        parameters), ``group * cases_per_scenario + case - first case of the scenario``.
    """

    spec: CampaignSpec
    groups: tuple[Group, ...]
    scenario_index: np.ndarray
    group: np.ndarray
    case: np.ndarray
    sample: np.ndarray
    row: np.ndarray
    nominal: np.ndarray
    chunk: np.ndarray
    chunks: list[Chunk]

    @property
    def n_runs(self) -> int:
        return len(self.case)

    @property
    def run(self) -> np.ndarray:
        return np.arange(self.n_runs, dtype=np.int64)

    def sampled_cases(self, scenario_index: int) -> np.ndarray:
        """Case indices of a scenario's sampled (non-nominal) cases, in sample order."""
        first = scenario_index * self.spec.cases_per_scenario + int(self.spec.nominal)
        return np.arange(first, first + self.spec.samples_per_scenario, dtype=np.int64)


def layout(spec: CampaignSpec, groups: tuple[Group, ...] | list[Group]) -> Layout:
    """Lay out the runs and chunks of ``spec`` for the given design groups (at least one, maybe empty)."""
    groups = tuple(groups)
    if not groups:
        raise ValueError("a campaign has at least one group (possibly without designs)")
    n_cases = spec.cases_per_scenario
    n_scen, n_groups = len(spec.scenarios), len(groups)
    n = n_scen * n_groups * n_cases
    # run id = (s * n_groups + g) * n_cases + c
    s_idx, g_idx, c_idx = (a.reshape(-1) for a in np.meshgrid(
        np.arange(n_scen), np.arange(n_groups), np.arange(n_cases), indexing="ij"))
    nominal = np.zeros(n, dtype=bool)
    if spec.nominal:
        nominal[c_idx == 0] = True
    chunk_of = np.empty(n, dtype=np.int64)
    chunks: list[Chunk] = []
    for s in range(n_scen):
        for g in range(n_groups):
            first = (s * n_groups + g) * n_cases
            lo = int(spec.nominal)
            bounds = [(a, min(a + spec.chunk_size, n_cases), False) for a in range(lo, n_cases, spec.chunk_size)]
            if spec.nominal:  # the nominal run rides with the first chunk of samples
                bounds[:1] = [(0, bounds[0][1] if bounds else 1, True)]
            for a, b, nom in bounds:
                chunk = Chunk(len(chunks), first + a, first + b, spec.scenarios[s], s, g, nom)
                chunk_of[chunk.start:chunk.stop] = chunk.index
                chunks.append(chunk)
    return Layout(
        spec=spec,
        groups=groups,
        scenario_index=s_idx.astype(np.int64),
        group=g_idx.astype(np.int64),
        case=(s_idx * n_cases + c_idx).astype(np.int64),
        sample=(c_idx - int(spec.nominal)).astype(np.int64),
        row=(g_idx * n_cases + c_idx).astype(np.int64),
        nominal=nominal,
        chunk=chunk_of,
        chunks=chunks,
    )
