"""The shipped scenarios, bus, requirements and campaigns: what a design team and an assessor agree on."""

import json
from pathlib import Path

import numpy as np
import pytest

from fes.cli import main
from fes.db import load, shipped_database_dir
from fes.fdd.bus import Bus, check_against_graph
from fes.graph.assemble import assemble, is_abstract, resolve_scenario, scenario_ids
from fes.graph.engine import Engine
from fes.systems.cli import describe_scenario

DEG = np.pi / 180.0
SHIPPED = Path(shipped_database_dir())
#: the scenarios the issue asks for, by what they hold
EXPECTED = {
    "sc_fault_free": None,
    "sc_ail_li_liquid_jam": "fault.actuator.liquid_jam",
    "sc_ail_li_solid_jam": "fault.actuator.solid_jam",
    "sc_ail_li_disconnection": "fault.actuator.disconnection",
    "sc_ail_lo_ofc_liquid": "fault.actuator.ofc_liquid",
    "sc_elev_ofc_solid": "fault.actuator.ofc_solid",
    "sc_ail_ro_runaway": "fault.actuator.runaway",
    "sc_alpha_bias": "fault.sensor.bias.angle",
    "sc_gust_lateral": None,
}


@pytest.fixture(scope="module")
def db():
    return load()


@pytest.fixture(scope="module")
def ours(db):
    """The scenarios of fesdb/scenarios.xml (the database may hold others, e.g. the B747 case)."""
    return [s for s in scenario_ids(db) if Path(db[s].location.file) == SHIPPED / "scenarios.xml"]


def test_the_scenarios_of_the_benchmark_are_there(db, ours):
    assert set(EXPECTED) <= set(ours)
    for sid, fault in EXPECTED.items():
        faults = [m for m in resolve_scenario(db, sid).members if db[m].type.startswith("fault.")]
        assert [db[m].type for m in faults] == ([] if fault is None else [fault]), sid
    assert all(not is_abstract(db[s]) for s in ours)
    assert "sc_base" not in ours and is_abstract(db["sc_base"])


@pytest.mark.parametrize("base", ["sc_base", "sc_base_calm"])
def test_an_abstract_scenario_is_refused_with_the_ones_to_fly(db, capsys, tmp_path, base):
    """A base is refused for what it is, with the scenarios to fly that extend it, whether it leaves inputs open
    (sc_base leaves the gusts to them) or would assemble (sc_base_calm); nothing is written."""
    out = tmp_path / "unused.h5"
    assert main(["simulate", base, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    def flyable_below(base):
        for r in db.of_type("scenario"):
            if any(lk.to == base for lk in r.role_links("extends")):
                yield from flyable_below(r.id) if is_abstract(r) else [r.id]

    below = sorted(set(flyable_below(base)))
    assert f"'{base}' is abstract" in err and below and all(b in err for b in below)
    assert not out.exists()


def test_an_unknown_scenario_lists_the_ones_to_fly(db, capsys, tmp_path):
    assert main(["simulate", "sc_nope", "-o", str(tmp_path / "unused.h5")]) == 2
    listed = capsys.readouterr().err.split("scenarios: ", 1)[1].replace(",", " ").split()
    assert set(listed) == set(scenario_ids(db))


def test_every_scenario_starts_trimmed_inside_the_envelope_with_a_requirement(db, ours):
    for sid in ours:
        d = describe_scenario(db, sid)
        fc = d["flight_condition"]
        assert 70 <= fc["tas"] <= 110 and 0 <= fc["altitude"] <= 3000, sid
        assert d["requirement"] is not None, sid
        assert d["wind"], sid
        assert d["base_step_s"] == 0.01, sid  # the aircraft at 100 Hz, the laws at 50 Hz


def test_faults_are_followed_by_manoeuvres(db, ours):
    """A jam where the surface is, under a steady command, shows nothing: every fault scenario manoeuvres after
    the latest onset its fault may draw."""
    for sid in ours:
        d = describe_scenario(db, sid)
        for f in d["faults"]:
            latest = f["onset_range_s"][1] if f["onset_range_s"] else f["onset_s"]
            starts = []
            for m in d["manoeuvres"]:
                p = db[m["id"]].parameters["start"]
                low = float(p.uncertainty.args["low"]) if p.uncertainty is not None else float(p.value)
                starts.append(low)
            assert any(s > latest for s in starts), (sid, f["id"], latest, starts)
            assert d["duration_s"] > latest + 5, sid


def test_requirements_state_the_windows_of_the_issue(db):
    jam = describe_scenario(db, "sc_ail_li_solid_jam")["requirement"]
    assert 10 <= jam["detection_window"] < 100  # tens of seconds
    ofc = describe_scenario(db, "sc_ail_lo_ofc_liquid")["requirement"]
    assert ofc["detection_periods"] == 3 and ofc["detection_window"] == 0
    run = describe_scenario(db, "sc_ail_ro_runaway")["requirement"]
    assert run["detection_angle"] == pytest.approx(5 * DEG)
    for sid in ("sc_fault_free", "sc_gust_lateral"):
        req = describe_scenario(db, sid)["requirement"]
        assert req["false_alarms"] == 0 and req["detection_window"] == 0 == req["detection_periods"]
    for sid in EXPECTED:
        req = describe_scenario(db, sid)["requirement"]
        assert req["false_alarms"] == 0 and req["missed_detections"] == 0
        # a masking time of its own, or none (the disturbance's: the campaign's applies)
        assert req["masking_time"] > 0 if req["id"] != "req_disturbance" else req["masking_time"] is None


@pytest.mark.parametrize("sid", list(EXPECTED) + ["sc_ail_li_jam_in_place", "sc_cruise_turbulence"])
def test_every_scenario_assembles_and_starts_in_equilibrium(db, sid):
    """The nominal run (no uncertainty, no noise): the first second, before any fault or manoeuvre, stays at the
    trim (to the slow drift of a descent into denser air); the bus agrees with the graph."""
    asm = assemble(db, sid, 1)
    assert not check_against_graph(Bus.from_record(db["bus"]), asm.graph)
    res = Engine(asm.graph).run(1.0, log=["rcam.p", "rcam.q", "rcam.r", "rcam.tas", "fcl.elevator_cmd"])
    assert not res.diverged.any()
    for rate in ("rcam.p", "rcam.q", "rcam.r"):
        assert np.abs(res[rate]).max() < 2e-5, (sid, rate)  # 0.001 deg/s
    assert np.ptp(res["rcam.tas"]) < 1e-3 and np.ptp(res["fcl.elevator_cmd"]) < 2e-5


def test_a_batch_of_runs_assembles_with_its_draws(db):
    asm = assemble(db, "sc_ail_li_solid_jam", 4, unit_points="random", seed=3)
    assert np.ptp(asm.values["rcam.mass"]) > 0 and np.ptp(asm.values["f_ail_li_jam_small.position"]) > 0
    assert np.ptp(asm.values["m_roll_doublet.start"]) > 0
    res = Engine(asm.graph).run(0.5, log=["rcam.phi"])
    assert not res.diverged.any()


def test_the_bus_lists_what_designs_may_read(db):
    bus = Bus.from_record(db["bus"])
    readable = set(bus.readable)
    cmds = {f"fcl.{c}_cmd" for c in ("rudder", "ail_li", "ail_lo", "ail_ri", "ail_ro", "elevator", "throttle1",
                                     "throttle2")}
    assert cmds <= readable
    sensors = {r.id for r in db.of_type("sensor") if Path(r.location.file) == SHIPPED / "sensors.xml"}
    assert {f"{s}.measured" for s in sensors} <= readable
    for s in bus.signals:
        record = s.name.split(".")[0]
        if record == "rcam" or s.name.split(".")[1] in ("surface", "rod", "position", "current"):
            assert not s.readable, s.name  # true states and true positions
        assert s.unit and (s.sample_rate > 0 or not s.readable), s.name
        assert s.convention, s.name
    assert bus["fcl.ail_li_cmd"].sample_rate == 50 and bus["fcl.ail_li_cmd"].delay == pytest.approx(0.02)
    # nothing of a fault is a signal of the graph, so none can be on the bus
    assert not any(db[n.split(".")[0]].type.startswith("fault.") for n in bus.names if n.split(".")[0] in db)


def test_a_design_cannot_read_what_the_bus_marks_unreadable(db, tmp_path):
    """A design declaring the true sideslip (unreadable) is refused at assembly, naming the signal and the bus;
    the same design on the sideslip vane's reading runs."""
    from fes.errors import AssemblyError

    (tmp_path / "peek.py").write_text(
        "import numpy as np\n"
        "from fes.fdd import Design\n"
        "class Peek(Design):\n"
        "    name = 'peek'\n"
        "    version = '1'\n"
        "    sample_time = 0.02\n"
        "    residuals = ('beta',)\n"
        "    alarms = ('any',)\n"
        "    def reset(self, n_runs, settings, ctx):\n"
        "        pass\n"
        "    def step(self, t, u):\n"
        "        return u[:, :1], np.zeros((u.shape[0], 1))\n"
        "class Cheat(Peek):\n"
        "    name = 'cheat'\n"
        "    inputs = ('rcam.beta',)\n"
        "class Honest(Peek):\n"
        "    name = 'honest'\n"
        "    inputs = ('sen_beta.measured',)\n")
    (tmp_path / "designs.xml").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="1">\n'
        '  <table name="test_designs">\n'
        '    <record id="cheat" type="fdd.design"><parameter name="plugin" value="peek.py:Cheat"/>'
        '<link role="bus" to="bus"/></record>\n'
        '    <record id="honest" type="fdd.design"><parameter name="plugin" value="peek.py:Honest"/>'
        '<link role="bus" to="bus"/></record>\n'
        "  </table>\n</fesdb>\n")
    from fes.db import shipped_database_dir

    db2 = load([shipped_database_dir(), tmp_path / "designs.xml"])
    with pytest.raises(AssemblyError, match=r"rcam\.beta.*marks unreadable"):
        assemble(db2, "sc_ail_li_solid_jam", 1, extra_members=["cheat"])
    asm = assemble(db2, "sc_ail_li_solid_jam", 1, extra_members=["honest"])
    res = Engine(asm.graph).run(0.1, log=["honest.residuals"])
    assert np.isfinite(res["honest.residuals"]).all()


def test_fes_scenarios_lists_fault_condition_and_requirement(capsys, ours):
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert "sc_ail_li_solid_jam" in out and "solid_jam on act_ail_li" in out and "detect within 30 s" in out
    assert "sc_base" not in out.split()
    assert main(["scenarios", "--json", "sc_ail_ro_runaway"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in rows] == ["sc_ail_ro_runaway"]
    assert rows[0]["faults"][0]["target"] == "act_ail_ro" and rows[0]["flight_condition"]["tas"] == 80
    assert main(["scenarios", "sc_nothing"]) == 2
    assert "no scenario 'sc_nothing'" in capsys.readouterr().err


def test_fes_scenarios_shows_each_fault_as_written_and_strict_json(db, capsys):
    """A fault's own parameters in the file's units with their draws' range; a grid's point, which has no one
    airspeed, is null in the JSON (which any strict reader takes), not NaN."""
    fault = db["f_ail_li_liquid_jam"]
    bias = fault.parameters["bias"]
    deg = 180.0 / np.pi
    low, high = (float(bias.uncertainty.args[k]) * deg for k in ("low", "high"))
    assert bias.unit == "deg"
    assert main(["scenarios", "sc_ail_li_liquid_jam"]) == 0
    assert f"bias {float(bias.value) * deg:g} deg ({low:g} to {high:g})" in capsys.readouterr().out
    assert main(["scenarios", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
    grid = [r for r in rows if r["flight_condition"].get("type") == "initial.lti_grid"]
    assert grid and all(r["flight_condition"]["tas"] is None for r in grid)
    jam = next(r for r in rows if r["id"] == "sc_ail_li_liquid_jam")["faults"][0]
    assert {"name": "bias", "value": pytest.approx(float(bias.value) * deg), "unit": "deg",
            "range": [pytest.approx(low), pytest.approx(high)]} in jam["parameters"]


def test_campaigns_tuning_and_assessment(db, ours):
    from fes.campaign.spec import CampaignSpec

    def of(name):
        return [CampaignSpec.from_db(db, r.id) for r in db.of_type("campaign")
                if Path(r.location.file) == SHIPPED / "campaigns" / name]

    tuning, assessment = of("tuning.xml"), of("assessment.xml")
    assert tuning and assessment
    assert {c.purpose for c in tuning} <= {"tuning", "sweep"} and {c.purpose for c in assessment} == {"assessment"}
    for c in tuning + assessment:
        assert set(c.scenarios) <= set(ours)
    default = {c.id: c for c in assessment}["assessment"]
    assert set(EXPECTED) <= set(default.scenarios)
    # the assessment draws its own runs: no seed of a tuning campaign is reused
    assert not {c.seed for c in tuning} & {c.seed for c in assessment}


def test_the_guides_new_scenario_validates_and_flies(tmp_path):
    """The example of docs/scenarios.md (a flight condition, a fault and a scenario extending a base) loads
    beside the shipped database and assembles with its fault, condition and inherited parameters."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "scenarios.md").read_text()
    xml = text.split("### Adding a fault scenario")[1].split("```xml")[1].split("```")[0]
    (tmp_path / "mine.xml").write_text(xml.lstrip())
    db = load([shipped_database_dir(), tmp_path / "mine.xml"])
    asm = assemble(db, "sc_ail_li_jam_large_slow", 2, unit_points="random")
    assert "f_ail_li_jam_large" in asm.scenario.members and asm.scenario.initial == "trim_slow"
    assert asm.scenario.decimation == int(db["sc_base"]["decimation"]) == 2
    Engine(asm.graph).run(1.0)


def test_a_scenario_flown_at_each_runs_own_point_says_so(capsys):
    """The pseudo-linear scenario starts every run at its own plant's trim: no single speed and altitude."""
    assert main(["scenarios", "sc_pl_fault_free"]) == 0
    out = capsys.readouterr().out
    assert "each run's own point of trim_lti_grid (initial.lti_grid)" in out and "nan" not in out


def test_the_b747_scenarios_list_the_trim_they_start_from_and_their_gust(capsys):
    """The B747 flies from its linear model's trim (it names no initial record), and its disturbance is a gust
    doublet wired into the aircraft's gust input, not a wind record: the listing names both, the JSON too."""
    assert main(["scenarios", "b747_disturbance", "b747_fault_free"]) == 0
    out = capsys.readouterr().out
    assert "235.9 m/s at 12192 m (the trim of b747), 420 s; wind b747_gust (source.doublet on b747.gust_u);" in out
    assert out.count("wind b747_gust") == 1 and "; wind -;" in out  # the fault-free flight's still air
    assert main(["scenarios", "--json", "b747_disturbance", "sc_gust_lateral"]) == 0
    b747, rcam = json.loads(capsys.readouterr().out)
    assert b747["disturbances"] == [{"id": "b747_gust", "type": "source.doublet", "inputs": ["b747.gust_u"]}]
    assert b747["wind"] == [] and b747["flight_condition"]["id"] == "b747"
    assert b747["flight_condition"]["tas"] == pytest.approx(235.9)
    assert rcam["disturbances"] == [] and [w["id"] for w in rcam["wind"]] == ["gust_lateral"]


def test_a_requirement_without_a_masking_time_says_it_takes_the_campaign_s():
    from fes.db import load
    from fes.systems.cli import requirement_summary

    db = load()
    assert requirement_summary(db["req_disturbance"]).endswith("the campaign's masking time")
    assert requirement_summary(db["req_jamming"]).endswith("masking 5 s")
    # and the JSON gives no masking time of its own (the catalogue's default is not the one scored)
    from fes.systems.cli import describe_scenario

    assert describe_scenario(db, "sc_gust_lateral")["requirement"]["masking_time"] is None
    assert describe_scenario(db, "sc_ail_li_solid_jam")["requirement"]["masking_time"] == 5.0


def test_a_campaign_of_an_abstract_scenario_is_refused_at_its_link(tmp_path, capsys):
    import shutil

    root = tmp_path / "fesdb"
    shutil.copytree(shipped_database_dir(), root)
    designs = root / "designs.xml"
    text = designs.read_text(encoding="utf-8")
    link = '<link role="scenario" to="sc_gust_lateral"/>'
    assert text.count(link) == 1
    designs.write_text(text.replace(link, '<link role="scenario" to="sc_base_calm"/>'), encoding="utf-8")
    line = text[: text.index(link)].count("\n") + 1
    out = tmp_path / "out.h5"
    assert main(["campaign", "run", "benchmark", "--db", str(root), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"designs.xml:{line}:" in err and "'sc_base_calm' is abstract" in err
    assert not out.exists()


def test_validate_refuses_a_fault_that_would_begin_after_the_flight(tmp_path, capsys):
    import shutil

    root = tmp_path / "fesdb"
    shutil.copytree(shipped_database_dir(), root)
    faults = root / "faults.xml"
    text = faults.read_text(encoding="utf-8")
    start = text.index('<record id="f_ail_li_liquid_jam"')
    onset = text.index('<parameter name="onset" value="20" unit="s">', start)
    bounds = '<uncertainty distribution="uniform" low="10" high="30"/>'
    assert text.index(bounds, onset) < text.index("</parameter>", onset)
    late = (text[:onset] + text[onset:].replace('value="20"', 'value="75"', 1)
            .replace(bounds, '<uncertainty distribution="uniform" low="70" high="80"/>', 1))
    faults.write_text(late, encoding="utf-8")
    line = text[:onset].count("\n") + 1
    assert main(["validate", str(root)]) == 2
    err = capsys.readouterr().err
    duration = resolve_scenario(load(), "sc_ail_li_liquid_jam").duration
    assert f"faults.xml:{line}:" in err and "'sc_ail_li_liquid_jam'" in err and f"({duration:g} s)" in err
    assert "drawn from 70 s" in err
    # the same fault beginning within the flight for some of its draws is a scenario to fly
    faults.write_text(late.replace('low="70"', f'low="{duration - 5:g}"', 1), encoding="utf-8")
    assert main(["validate", str(root)]) == 0


def test_validate_refuses_a_flight_condition_outside_the_aircraft_s_envelope(tmp_path, capsys):
    """A scenario's initial trim at an airspeed the aircraft's envelope excludes is refused by fes validate at
    the initial record, as fes simulate would refuse it, before anything is flown."""
    import shutil

    root = tmp_path / "fesdb"
    shutil.copytree(shipped_database_dir(), root)
    scenarios = root / "scenarios.xml"
    text = scenarios.read_text(encoding="utf-8")
    start = text.index('<record id="trim_fes_fast"')
    fast = '<parameter name="tas" value="100" unit="m/s"/>'
    at = text.index(fast, start)
    scenarios.write_text(text[:at] + fast.replace('"100"', '"300"') + text[at + len(fast):], encoding="utf-8")
    line = text[:start].count("\n") + 1
    assert main(["validate", str(root)]) == 2
    err = capsys.readouterr().err
    assert f"scenarios.xml:{line}:" in err and "true airspeed 300 m/s" in err and "outside the validity envelope" in err
    assert main(["simulate", "sc_elev_ofc_solid", "--db", str(root), "-o", str(tmp_path / "x.h5")]) == 2


def test_validate_refuses_a_fault_type_nothing_computes_unless_a_plugin_implements_it(tmp_path, capsys):
    """A fault.* type of a catalogue of one's own that no actuator or sensor model computes flies nowhere: it is
    refused at its record; given the plugin whose block implements it, it validates."""
    mine = tmp_path / "mine.xml"
    mine.write_text('''<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <catalogue>
    <type name="fault.actuator.test_creep">
      <parameter name="onset" dimension="time" default="0" min="0"/>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1"/>
      <input name="command" unit="rad"/>
      <output name="command_out" unit="rad" feedthrough="command"/>
      <role name="target" types="actuator.servo" max="1"/>
    </type>
  </catalogue>
  <table name="mine">
    <record id="f_creep" type="fault.actuator.test_creep">
      <parameter name="onset" value="20" unit="s"/>
      <link role="target" to="act_ail_li"/>
    </record>
    <record id="sc_creep" type="scenario">
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="member" to="f_creep"/>
      <link role="requirement" to="req_jamming"/>
    </record>
  </table>
</fesdb>
''')
    db = ["--db", str(shipped_database_dir()), "--db", str(mine)]
    assert main(["validate", *db]) == 2
    err = capsys.readouterr().err
    assert "mine.xml:13:" in err and "fault 'f_creep' has type 'fault.actuator.test_creep', which no fault model " \
        "computes and no block implements (a plugin's? give it with --plugin FILE.py)" in err
    plugin = tmp_path / "creep.py"
    plugin.write_text("from fes.graph.block import Block, register_block\n\n\n@register_block\n"
                      "class Creep(Block):\n    type_name = 'fault.actuator.test_creep'\n")
    assert main(["validate", *db, "--plugin", str(plugin)]) == 0
