"""``fes validate``'s check of the database's campaigns: each is read and planned as ``fes campaign run`` plans
it (:func:`fes.campaign.runner.plan_campaign`: its scenarios probed with its designs, its grid, log and
durations held to them), so that what the run would refuse is refused before it starts."""

from __future__ import annotations

from ..db.model import Database
from ..errors import FesError, Problem, ProblemsError
from .spec import CAMPAIGN_TYPE, CampaignSpec


def campaign_problems(db: Database, probes: dict, skip_scenarios: set[str] = frozenset(),
                      skip_records: set[str] = frozenset()) -> list[Problem]:
    """What planning each campaign of ``db`` refuses, once each (a campaign's first problem stops its plan).
    A campaign linking a scenario of ``skip_scenarios`` or a record of ``skip_records`` (found wrong already)
    is only read: its plan would say the same again. ``probes`` (``(scenario, designs)`` -> assembly) is shared
    between the plans and with the scenarios' assembly (:func:`fes.graph.assemble.assembly_problems`)."""
    from .runner import plan_campaign

    problems: dict[Problem, None] = {}
    for rec in db.of_type(CAMPAIGN_TYPE):
        try:
            spec = CampaignSpec.from_db(db, rec.id)
            if set(spec.scenarios) & skip_scenarios or set(spec.designs) & skip_records:
                continue
            plan_campaign(db, spec, probes)
        except ProblemsError as exc:
            problems.update(dict.fromkeys(exc.problems))
        except FesError as exc:
            where = exc.location if exc.location is not None else rec.location
            problems[Problem(where, f"campaign {rec.id!r}: {exc.message}", "campaign")] = None
    return list(problems)
