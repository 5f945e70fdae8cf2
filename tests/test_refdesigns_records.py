"""The reference designs in the database: registered, conforming, their records' settings checked against the
catalogue, thresholds written by the tuning tool, and the campaigns that score them."""

import re
import shutil

import numpy as np
import pytest

from fes.benchmark import default_campaign
from fes.campaign.spec import CampaignSpec
from fes.cli import main
from fes.db import load, shipped_database_dir
from fes.fdd.registry import available_designs, load_design_class
from fes.fdd.reference.tuning import Tuned, write_thresholds

RECORDS = ("local_monitor", "hinf_global", "kalman_cusum", "local_monitor_pl", "hinf_global_pl", "kalman_cusum_pl")


@pytest.fixture(scope="module")
def db():
    return load()


def test_the_reference_designs_and_the_mrfdi_are_built_in():
    names = {e.name: e for e in available_designs()}
    for n in ("local_monitor", "hinf_global", "kalman_cusum", "mrfdi", "mrfdi_ftfc"):
        assert names[n].origin == "built-in" and not names[n].error


@pytest.mark.parametrize("record", ["local_monitor", "hinf_global", "kalman_cusum"])
def test_each_design_record_passes_the_conformance_check(record, capsys):
    assert main(["check-design", record, "--runs", "3", "--duration", "2"]) == 0
    assert "verdict: PASS" in capsys.readouterr().out


def test_the_catalogue_declares_every_setting_with_the_design_s_default_and_dimension(db):
    for name in ("local_monitor", "hinf_global", "kalman_cusum"):
        design = load_design_class(name)()
        spec = db.types[f"fdd.design.{name}"]
        assert set(spec.parameters) == {"plugin", "isolation", *design.settings}
        for k, s in design.settings.items():
            p = spec.parameters[k]
            assert p.dimension == s.dimension, (name, k)
            np.testing.assert_allclose(np.asarray(p.default, dtype=float).reshape(s.shape), s.si, rtol=1e-9)


def test_thresholds_come_from_tuning_campaigns(db):
    text = (shipped_database_dir() / "designs.xml").read_text()
    for rid in RECORDS:
        body = re.search(rf'<record id="{rid}".*?</record>', text, re.S).group(0)
        note = re.search(r"<!-- tools/tune_thresholds.py: from the fault-free runs of (.*?) -->", body)
        assert note, rid
        named = re.findall(r"(\w+) \(seed (\d+)", note.group(1))
        assert named, note.group(1)
        for cid, seed in named:
            spec = CampaignSpec.from_db(db, cid)
            assert spec.purpose == "tuning" and spec.seed == int(seed)


def test_no_tuning_campaign_shares_a_seed_with_the_assessment_campaigns_that_score_the_designs(db):
    specs = [CampaignSpec.from_db(db, r.id) for r in db.of_type("campaign")]
    tuning = {s.seed for s in specs if s.purpose == "tuning"}
    scoring = [s for s in specs if s.purpose == "assessment" and set(s.designs) & set(RECORDS)]
    assert {s.id for s in scoring} >= {"benchmark", "pseudolinear"}
    assert not tuning & {s.seed for s in scoring}


def test_fes_benchmark_runs_the_assessment_campaign_with_the_reference_designs(db):
    assert default_campaign(db)[0] == "benchmark"
    bench, assess = CampaignSpec.from_db(db, "benchmark"), CampaignSpec.from_db(db, "assessment")
    assert bench.designs == ("local_monitor", "hinf_global", "kalman_cusum")
    mine = {k: v for k, v in bench.as_dict().items() if k not in ("id", "designs", "record")}
    theirs = {k: v for k, v in assess.as_dict().items() if k not in ("id", "designs", "record")}
    assert mine == theirs, "fesdb/designs.xml's benchmark campaign no longer repeats fesdb/campaigns/assessment.xml"


def test_the_mrfdi_is_scored_on_its_own_b747_campaign(db):
    spec = CampaignSpec.from_db(db, "b747_mrfdi_assessment")
    assert spec.purpose == "assessment" and "b747_mrfdi" in spec.designs
    assert db["b747_mrfdi"].get("plugin") == "mrfdi"


def test_write_thresholds_replaces_values_in_place_and_rounds_them_up(tmp_path):
    path = tmp_path / "designs.xml"
    shutil.copy(shipped_database_dir() / "designs.xml", path)
    before = path.read_text()
    write_thresholds(path, [Tuned("hinf_global", "hinf_global", {"threshold": np.array([np.radians(1.23456)]),
                                                                  "manoeuvre_gain": np.array([0.5])})], "test note")
    after = path.read_text()
    body = re.search(r'<record id="hinf_global".*?</record>', after, re.S).group(0)
    assert '<parameter name="threshold" value="1.235" unit="deg"/>' in body
    assert '<parameter name="manoeuvre_gain" value="0.5"/>' in body
    assert body.count("<!--") == 1 and "<!-- test note -->" in body
    # the other records are untouched
    strip = lambda t: re.sub(r'<record id="hinf_global".*?</record>', "", t, flags=re.S)  # noqa: E731
    assert strip(before) == strip(after)
    others = [p for p in shipped_database_dir().rglob("*.xml") if p.name != "designs.xml" or p.parent.name != "fesdb"]
    db = load([*others, path])
    assert float(db["hinf_global"]["threshold"][0]) >= np.radians(1.23456)


def test_the_results_record_each_reference_design_s_evaluation(db):
    """What the report reads to draw thresholds on the residuals: kalman_cusum's threshold bounds a cumulative
    sum (its residual cusum), the others' is the base that their activity raises; and the thresholds applied."""
    from fes.campaign.worker import design_info
    from fes.graph.assemble import assemble
    from fes.graph.engine import Engine

    asm = assemble(db, "sc_fault_free", 2, seed=0, extra_members=["local_monitor", "hinf_global", "kalman_cusum"])
    evaluation = {name: design_info(asm.graph.blocks[name])["evaluation"]
                  for name in ("local_monitor", "hinf_global", "kalman_cusum")}
    assert evaluation == {"local_monitor": "adaptive", "hinf_global": "adaptive", "kalman_cusum": "cusum"}
    assert design_info(asm.graph.blocks["kalman_cusum"])["settings"]["threshold"] > 0
    # each outputs the threshold its rule applies, which a campaign logs: kalman_cusum's on its statistic only
    assert all("thresholds" in asm.graph.blocks[name].outputs for name in evaluation)
    seen = []
    Engine(asm.graph).run(0.05, observers=[lambda k, t, view: seen.append(np.array(view["kalman_cusum.thresholds"]))])
    h = float(db["kalman_cusum"]["threshold"])
    assert all(np.isnan(s[:, 0]).all() and (s[:, 1] == h).all() for s in seen)
