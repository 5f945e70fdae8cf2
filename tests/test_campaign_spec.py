"""Campaign records and the layout of a campaign's runs and chunks (no simulation)."""

import numpy as np
import pytest
import xmlschema
from lxml import etree

from fes.campaign.chunks import Group, layout
from fes.campaign.spec import DEFAULTS, CampaignError, CampaignSpec, GridAxis, parse_grid
from fes.db.model import Link, Parameter, Record
from fes.errors import Location, UsageError

from campaign_support import ROOT, toy_db

CATALOGUE = ROOT / "fesdb" / "catalogue" / "campaign.xml"
NS = {"f": "urn:fes:fesdb:1"}


def test_catalogue_is_valid_and_its_defaults_are_the_code_defaults():
    xmlschema.XMLSchema(str(ROOT / "schema" / "fesdb.xsd")).validate(str(CATALOGUE))
    t = etree.parse(str(CATALOGUE)).getroot().find("f:catalogue/f:type[@name='campaign']", NS)
    declared = {p.get("name"): p for p in t.iterfind("f:parameter", NS)}
    assert sorted(declared) == sorted(DEFAULTS)
    for name, el in declared.items():
        default = DEFAULTS[name]
        if el.get("kind") == "text":
            assert el.get("default") == default, name
        else:
            assert float(el.get("default")) == float(default), name
    assert {r.get("name") for r in t.iterfind("f:role", NS)} == {"scenario", "design"}
    assert set(t.find("f:parameter[@name='sampling']", NS).get("choices").split()) == {"random", "lhs", "grid"}


def test_record_read_with_its_links_and_settings():
    s = CampaignSpec.from_db(toy_db(), "toy_mc")
    assert s.scenarios == ("toy_base", "toy_fault")
    assert s.designs == ("det", "det2")
    assert (s.samples, s.seed, s.chunk_size, s.sampling) == (6, 7, 4, "random")
    assert s.masking_time == pytest.approx(0.2) and s.purpose == "assessment"
    assert s.decimation is None and s.duration is None and s.nominal
    assert s.cases_per_scenario == 7
    g = CampaignSpec.from_db(toy_db(), "toy_grid")
    assert g.grid == (GridAxis("fault.size", 3), GridAxis("fault.onset", 2))
    assert g.samples_per_scenario == 2 * 3 * 2
    # the spec survives JSON (it travels in the results file and to the workers)
    assert CampaignSpec.from_json(g.to_json()) == g
    assert CampaignSpec.from_json(g.to_json()).fingerprint == g.fingerprint
    assert g.fingerprint != s.fingerprint


def test_grid_levels_span_the_unit_interval():
    assert np.array_equal(GridAxis("a", 5).points(), [0, 0.25, 0.5, 0.75, 1])
    assert np.array_equal(GridAxis("a", 1).points(), [0.5])
    assert parse_grid("a.b=2 c.d[1]=3") == (GridAxis("a.b", 2), GridAxis("c.d[1]", 3))
    for bad, why in (("a.b", "DIMENSION=LEVELS"), ("a.b=x", "whole number"), ("a.b=0", "at least one"),
                     ("a.b=2 a.b=3", "twice")):
        with pytest.raises(ValueError, match=why):
            parse_grid(bad)


def _record(**params):
    where = Location("campaigns.xml", 12, 5)
    rec = Record("c1", "campaign", "campaigns", location=where)
    for k, v in params.items():
        rec.parameters[k] = Parameter(k, v if isinstance(v, str) else np.asarray(float(v)),
                                      location=Location("campaigns.xml", 13, 7))
    rec.links.append(Link("s1", role="scenario"))
    return rec


@pytest.mark.parametrize("params, message", [
    ({"samples": 0}, "samples must be at least 1"),
    ({"chunk_size": 2.5}, "chunk_size must be a whole number"),
    ({"sampling": "sobol"}, "sampling must be one of random, lhs, grid"),
    ({"sampling": "grid"}, "needs grid axes"),
    ({"grid": "plant.tau=3"}, "set sampling=\"grid\""),
    ({"sampling": "grid", "grid": "plant.tau"}, "DIMENSION=LEVELS"),
    ({"nominal": 2}, "nominal must be 0 or 1"),
    ({"seed": 2.0**64}, "seed must be below 2**63"),
    ({"purpose": "fun"}, "purpose must be one of"),
])
def test_bad_record_is_reported_at_its_line(params, message):
    with pytest.raises(CampaignError) as info:
        CampaignSpec.from_record(_record(**params))
    text = str(info.value)
    assert message in text
    assert text.startswith("campaigns.xml:1")  # the record's (12) or the parameter's (13) line


def test_campaign_without_scenario_and_unknown_ids():
    rec = _record()
    rec.links.clear()
    with pytest.raises(CampaignError, match="links no scenario"):
        CampaignSpec.from_record(rec)
    with pytest.raises(UsageError, match="no campaign 'nope' in the database; campaigns: .*toy_mc"):
        CampaignSpec.from_db(toy_db(), "nope")
    with pytest.raises(UsageError, match="is a 'toy.plant', not a campaign"):
        CampaignSpec.from_db(toy_db(), "plant")


def _spec(**kw):
    base = dict(id="c", scenarios=("s0", "s1"), samples=5, chunk_size=2, seed=1)
    base.update(kw)
    return CampaignSpec(**base)


def test_layout_run_ids_cases_and_chunks():
    spec = _spec()
    groups = (Group(0, ("a", "b")), Group(1, ("cl",), True))
    lay = layout(spec, groups)
    n_cases = 6  # nominal + 5 samples
    assert lay.n_runs == 2 * 2 * n_cases
    # run ids ordered by scenario, group, case; the same case in both groups
    assert np.array_equal(lay.scenario_index, np.repeat([0, 1], 2 * n_cases))
    assert np.array_equal(lay.group, np.tile(np.repeat([0, 1], n_cases), 2))
    assert np.array_equal(lay.case, np.concatenate([np.tile(np.arange(6), 2), np.tile(np.arange(6, 12), 2)]))
    assert np.array_equal(lay.sample[:n_cases], [-1, 0, 1, 2, 3, 4])
    assert np.array_equal(lay.nominal, lay.sample == -1)
    assert np.array_equal(lay.row[:2 * n_cases], np.arange(2 * n_cases))
    # chunks: consecutive runs of one scenario and group, at most chunk_size sampled ones, the nominal run
    # with the first of them
    covered = np.zeros(lay.n_runs, dtype=int)
    for c in lay.chunks:
        covered[c.start:c.stop] += 1
        assert len(set(lay.scenario_index[c.start:c.stop])) == 1 and len(set(lay.group[c.start:c.stop])) == 1
        assert np.array_equal(lay.nominal[c.start:c.stop], [c.nominal] + [False] * (c.n_runs - 1))
        assert 1 <= (~lay.nominal[c.start:c.stop]).sum() <= spec.chunk_size
        assert np.all(lay.chunk[c.start:c.stop] == c.index)
    assert np.all(covered == 1)
    assert [c.n_runs for c in lay.chunks[:4]] == [3, 2, 1, 3]
    assert [c.nominal for c in lay.chunks[:4]] == [True, False, False, True]


def test_run_ids_do_not_depend_on_chunking():
    groups = (Group(0, ()),)
    a, b = layout(_spec(chunk_size=1), groups), layout(_spec(chunk_size=4), groups)
    for col in ("scenario_index", "group", "case", "sample", "row", "nominal"):
        assert np.array_equal(getattr(a, col), getattr(b, col)), col
    assert len(a.chunks) == 10 and len(b.chunks) == 4


def test_no_nominal_run():
    lay = layout(_spec(nominal=False, samples=3), (Group(0, ()),))
    assert lay.n_runs == 6 and not lay.nominal.any()
    assert np.array_equal(lay.sample, [0, 1, 2, 0, 1, 2]) and np.array_equal(lay.case, np.arange(6))


def test_public_api_resolves():
    import fes.campaign as campaign

    for name in campaign.__all__:
        assert getattr(campaign, name) is not None
    from fes.campaign.replay import replay

    assert campaign.replay_run is replay
    with pytest.raises(AttributeError):
        campaign.nothing_here
