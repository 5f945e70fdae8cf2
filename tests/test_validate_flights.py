"""fes validate refuses what a flight or a campaign would refuse, before anything flies: each scenario to fly is
assembled at its nominal values and each campaign is planned, and what they refuse is reported at its file and
line, as ``fes simulate`` and ``fes campaign run`` would report it."""

from pathlib import Path

import pytest

from fes.cli import main
from fes.db import shipped_database_dir

#: a file of one's own beside the shipped database: a flight condition, two faults, two scenarios, a campaign
MINE = '''<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="mine">
    <record id="trim_mine" type="initial.trim">
      <parameter name="tas" value="85" unit="m/s"/>
      <parameter name="altitude" value="4000" unit="ft"/>
      <parameter name="gamma" value="2" unit="deg"/>
      <link role="aircraft" to="rcam"/>
    </record>
    <record id="f_elev_jam" type="fault.actuator.liquid_jam">
      <parameter name="onset" value="6" unit="s">
        <uncertainty distribution="uniform" low="5" high="8"/>
      </parameter>
      <parameter name="bias" value="1" unit="deg"/>
      <link role="target" to="act_elev"/>
    </record>
    <record id="f_rud_loe" type="fault.actuator.effectiveness">
      <parameter name="onset" value="6" unit="s">
        <uncertainty distribution="uniform" low="5" high="8"/>
      </parameter>
      <parameter name="effectiveness" value="0.5"/>
      <link role="target" to="act_rud"/>
    </record>
    <record id="sc_mine_elev" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_base_longitudinal"/>
      <link role="initial" to="trim_mine"/>
      <link role="member" to="f_elev_jam"/>
      <link role="requirement" to="req_jamming"/>
    </record>
    <record id="sc_mine_rud" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="member" to="f_rud_loe"/>
      <link role="requirement" to="req_jamming"/>
    </record>
  </table>
  <table name="my_campaigns">
    <record id="mine" type="campaign">
      <parameter name="samples" value="4"/>
      <parameter name="sampling" value="lhs"/>
      <parameter name="seed" value="777"/>
      <parameter name="nominal" value="1"/>
      <parameter name="masking_time" value="2" unit="s"/>
      <parameter name="log" value="act_*.surface rcam.phi rcam.q"/>
      <parameter name="decimation" value="5"/>
      <link role="scenario" to="sc_mine_elev"/>
      <link role="scenario" to="sc_mine_rud"/>
      <link role="design" to="hinf_global"/>
    </record>
  </table>
</fesdb>
'''


def line_of(text: str, needle: str) -> int:
    """The line of ``text`` on which ``needle`` (found once) begins."""
    assert text.count(needle) == 1, needle
    return text[: text.index(needle)].count("\n") + 1


def record_line(text: str, rid: str) -> int:
    return line_of(text, f'<record id="{rid}"')


def validate(tmp_path, capsys, *edits: tuple[str, str]):
    """``fes validate`` of the shipped database and MINE with ``edits`` (old, new: each found once) applied: its
    exit code, its standard error (the file written named by its name alone) and the edited text."""
    text = MINE
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / "mine.xml"
    path.write_text(text, encoding="utf-8")
    capsys.readouterr()
    rc = main(["validate", "--db", str(shipped_database_dir()), "--db", str(path)])
    return rc, capsys.readouterr().err.replace(f"{tmp_path}/", ""), text


def test_the_file_as_written_validates(tmp_path, capsys):
    rc, err, _ = validate(tmp_path, capsys)
    assert rc == 0, err


@pytest.mark.parametrize("name, bad", [("decimation", "2.5"), ("nominal", "0.5"), ("log_designs", "0.5")])
def test_a_campaign_s_counts_and_flags_are_whole_numbers(tmp_path, capsys, name, bad):
    """The catalogue says decimation, nominal and log_designs are integers, so the loader refuses a fraction at
    its line (fes campaign run refused it; validate said OK)."""
    given = f'<parameter name="{name}" value="{bad}"/>'
    old = {"decimation": '<parameter name="decimation" value="5"/>',
           "nominal": '<parameter name="nominal" value="1"/>'}.get(name, '<parameter name="seed" value="777"/>')
    new = given if name != "log_designs" else old + "\n      " + given
    rc, err, text = validate(tmp_path, capsys, (old, new))
    assert rc == 2
    assert f"mine.xml:{line_of(text, given)}:" in err and f"mine.{name}: the value ({bad}) is not a whole number" in err


def problems_of(err: str) -> list[str]:
    """The problem lines of validate's standard error (its summary line left out)."""
    return [line for line in err.strip().splitlines() if not line.startswith("fes validate:")]


# -- a scenario is assembled as a flight would be --------------------------------------------------------------

def test_a_fault_without_a_target_is_refused_as_such(tmp_path, capsys):
    """A fault that names no target is refused at its record for what it is, not as a type no block implements
    (which advised a plugin); the campaign flying its scenario says it no second time."""
    rc, err, text = validate(tmp_path, capsys, ('      <link role="target" to="act_rud"/>\n', ""))
    assert rc == 2
    at = f"mine.xml:{record_line(text, 'f_rud_loe')}:"
    (line,) = problems_of(err)
    assert line.startswith(at) and "record 'f_rud_loe' (fault.actuator.effectiveness) has no target: link it to " \
        "the block it acts on" in line and "actuator.servo" in line and "plugin" not in line


def test_a_fault_targeting_a_block_of_another_aircraft_is_refused(tmp_path, capsys):
    """The B747's elevator is an actuator (the link's type holds) but no block of the RCAM scenario."""
    rc, err, text = validate(tmp_path, capsys, ('<link role="target" to="act_rud"/>',
                                                '<link role="target" to="act_b747_elevator"/>'))
    assert rc == 2
    assert problems_of(err) == [
        f"mine.xml:{record_line(text, 'f_rud_loe')}:5: 'f_rud_loe' targets 'act_b747_elevator', which is "
        "not a block of scenario 'sc_mine_rud' (/fesdb/table[mine]/record[f_rud_loe])"]


def test_a_solid_jam_beyond_the_actuator_s_stops_is_refused_at_the_fault(tmp_path, capsys):
    jam = '''<record id="f_rud_jam" type="fault.actuator.solid_jam">
      <parameter name="onset" value="6" unit="s"/>
      <parameter name="jam_at" value="position"/>
      <parameter name="position" value="40" unit="deg"/>
      <link role="target" to="act_rud"/>
    </record>
    <record id="sc_mine_rud"'''
    rc, err, text = validate(tmp_path, capsys, ('<record id="sc_mine_rud"', jam),
                             ('<link role="member" to="f_rud_loe"/>', '<link role="member" to="f_rud_jam"/>'))
    assert rc == 2
    (line,) = problems_of(err)
    assert line.startswith(f"mine.xml:{record_line(text, 'f_rud_jam')}:")
    assert "fault 'f_rud_jam' (fault.actuator.solid_jam) on 'act_rud' (actuator.servo): position" in line


def test_a_base_step_that_does_not_divide_the_control_laws_sample_time_is_refused(tmp_path, capsys):
    rc, err, _ = validate(tmp_path, capsys, ('<parameter name="duration" value="15" unit="s"/>\n'
                                             '      <link role="extends" to="sc_base_longitudinal"/>',
                                             '<parameter name="duration" value="15" unit="s"/>\n'
                                             '      <parameter name="base_step" value="0.015" unit="s"/>\n'
                                             '      <link role="extends" to="sc_base_longitudinal"/>'))
    assert rc == 2
    (line,) = problems_of(err)
    laws = (Path(shipped_database_dir()) / "control_laws.xml").read_text(encoding="utf-8")
    lines = laws.splitlines()
    at = next(i for i in range(record_line(laws, "fcl"), len(lines)) if 'name="sample_time"' in lines[i]) + 1
    assert line.startswith(f"{Path(shipped_database_dir()) / 'control_laws.xml'}:{at}:")  # the parameter's line
    assert "block 'fcl' (control_laws): parameter 'sample_time'" in line and "record 'fcl'" not in line
    assert "multiple of the base step 0.015 s (scenario " in line


def test_a_fault_of_a_type_nothing_computes_is_said_once(tmp_path, capsys):
    """scenario_problems refuses the type; the assembly of its scenario, which would say it again as a type no
    block implements, and the campaign's plan are left out."""
    catalogue = '''<catalogue>
    <type name="fault.actuator.test_unmodelled">
      <parameter name="onset" dimension="time" default="0" min="0"/>
      <role name="target" types="actuator.servo" max="1"/>
    </type>
  </catalogue>
  <table name="mine">'''
    rc, err, text = validate(tmp_path, capsys, ('<table name="mine">', catalogue),
                             ('type="fault.actuator.effectiveness"', 'type="fault.actuator.test_unmodelled"'),
                             ('      <parameter name="effectiveness" value="0.5"/>\n', ""))
    assert rc == 2
    (line,) = problems_of(err)
    assert "fault 'f_rud_loe' has type 'fault.actuator.test_unmodelled', which no fault model computes" in line


def test_a_duration_that_is_not_a_whole_number_of_base_steps_is_refused(tmp_path, capsys):
    """15.005 s at 0.01 s: the engine would fly 15 s. Refused by validate at the duration's line, and by the
    assembly (so fes simulate and a campaign refuse it too)."""
    from fes.db import load
    from fes.errors import AssemblyError
    from fes.graph.assemble import assemble

    given = '<parameter name="duration" value="15.005" unit="s"/>'
    rc, err, text = validate(tmp_path, capsys,
                             ('<parameter name="duration" value="15" unit="s"/>\n      <link role="extends" '
                              'to="sc_base_longitudinal"/>', given + '\n      <link role="extends" '
                              'to="sc_base_longitudinal"/>'))
    assert rc == 2
    why = "scenario 'sc_mine_elev': the duration 15.005 s is not a whole number of base steps (0.01 s): the " \
        "engine would fly 15 s"
    assert problems_of(err) == [f"mine.xml:{line_of(text, given)}:7: {why} "
                                "(/fesdb/table[mine]/record[sc_mine_elev]/parameter[duration])"]
    db = load([shipped_database_dir(), tmp_path / "mine.xml"])
    with pytest.raises(AssemblyError) as exc:
        assemble(db, "sc_mine_elev", 1)
    (p,) = exc.value.problems
    assert p.message == why and p.location.line == line_of(text, given)
    assert main(["simulate", "sc_mine_elev", "--db", str(shipped_database_dir()), "--db", str(tmp_path / "mine.xml"),
                 "-o", str(tmp_path / "x.h5")]) == 2
    assert not (tmp_path / "x.h5").exists()


# -- a campaign is planned as fes campaign run plans it --------------------------------------------------------

def test_a_campaign_of_an_abstract_scenario_is_refused_at_its_link(tmp_path, capsys):
    link = '<link role="scenario" to="sc_base_lateral_calm"/>'
    rc, err, text = validate(tmp_path, capsys, ('<link role="scenario" to="sc_mine_rud"/>', link))
    assert rc == 2
    (line,) = problems_of(err)
    assert line.startswith(f"mine.xml:{line_of(text, link)}:")
    assert "campaign 'mine' links 'sc_base_lateral_calm': scenario 'sc_base_lateral_calm' is abstract" in line


def test_a_campaign_s_design_that_is_no_design_is_refused_at_its_link(tmp_path, capsys):
    link = '<link role="design" to="act_rud"/>'
    rc, err, text = validate(tmp_path, capsys, ('<link role="design" to="hinf_global"/>', link))
    assert rc == 2
    (line,) = problems_of(err)
    assert line.startswith(f"mine.xml:{line_of(text, link)}:") and line.endswith(
        ": campaign 'mine': design 'act_rud' is a 'actuator.servo' block, not an FDD design (no alarm_names and "
        "'alarms' output) (/fesdb/table[my_campaigns]/record[mine]/link[design])")


def test_a_grid_dimension_that_is_not_uncertain_is_refused_at_the_grid(tmp_path, capsys):
    grid = '<parameter name="grid" value="f_nosuch.position=3"/>'
    rc, err, text = validate(tmp_path, capsys, ('value="lhs"', 'value="grid"'),
                             ('<parameter name="seed" value="777"/>', grid))
    assert rc == 2
    (line,) = problems_of(err)
    assert line.startswith(f"mine.xml:{line_of(text, grid)}:")
    assert "campaign 'mine': grid dimension 'f_nosuch.position' is not an uncertain dimension of scenario " \
        "'sc_mine_elev'; its dimensions are: " in line


def test_a_log_pattern_that_matches_no_signal_is_refused_at_the_log(tmp_path, capsys):
    log = '<parameter name="log" value="act_*.surface rcam.phi rcam.qq"/>'
    rc, err, text = validate(tmp_path, capsys, ('<parameter name="log" value="act_*.surface rcam.phi rcam.q"/>', log))
    assert rc == 2
    assert problems_of(err) == [
        f"mine.xml:{line_of(text, log)}:7: campaign 'mine': log pattern 'rcam.qq' matches no signal of any of its "
        "scenarios (sc_mine_elev, sc_mine_rud) (/fesdb/table[my_campaigns]/record[mine]/parameter[log])"]


def test_a_campaign_duration_that_ends_before_every_onset_is_refused(tmp_path, capsys):
    """A campaign's duration of 3 s cuts the flights before the faults' earliest onset (5 s) and within the
    requirement's masking time (5 s): the runs would fly fault-free and score nothing. fes validate and the
    campaign's plan (fes campaign run) refuse it, at the campaign's duration and at the requirement's masking."""
    from fes.campaign.runner import plan_campaign
    from fes.campaign.spec import CampaignError, CampaignSpec
    from fes.db import load

    given = '<parameter name="duration" value="3" unit="s"/>'
    rc, err, text = validate(tmp_path, capsys, ('<parameter name="seed" value="777"/>',
                                                '<parameter name="seed" value="777"/>\n      ' + given))
    assert rc == 2
    requirements = (Path(shipped_database_dir()) / "requirements.xml").read_text(encoding="utf-8")
    start = requirements.index('<record id="req_jamming"')
    record = requirements[start:requirements.index("</record>", start)]
    masking = record_line(requirements, "req_jamming") + line_of(record, '<parameter name="masking_time"') - 1
    assert problems_of(err) == [
        f"mine.xml:{line_of(text, given)}:7: scenario 'sc_mine_elev': fault 'f_elev_jam' begins at 6 s (drawn from "
        "5 s), at or after the end of the flight (3 s, the duration of campaign 'mine'): its runs would fly "
        "fault-free (/fesdb/table[my_campaigns]/record[mine]/parameter[duration])",
        f"{Path(shipped_database_dir()) / 'requirements.xml'}:{masking}:7: campaign 'mine': the masking time 5 s of "
        "requirement 'req_jamming' is not shorter than the flight of scenario 'sc_mine_elev' (3 s): no alarm of its "
        "runs would count (/fesdb/table[requirements]/record[req_jamming]/parameter[masking_time])"]
    db = load([shipped_database_dir(), tmp_path / "mine.xml"])
    with pytest.raises(CampaignError, match="its runs would fly fault-free"):
        plan_campaign(db, CampaignSpec.from_db(db, "mine"))


def test_a_campaign_duration_that_is_not_a_whole_number_of_base_steps_is_refused(tmp_path, capsys):
    given = '<parameter name="duration" value="10.004" unit="s"/>'
    rc, err, text = validate(tmp_path, capsys, ('<parameter name="seed" value="777"/>',
                                                '<parameter name="seed" value="777"/>\n      ' + given))
    assert rc == 2
    (line,) = problems_of(err)
    assert line.startswith(f"mine.xml:{line_of(text, given)}:7: campaign 'mine', scenario 'sc_mine_elev': the "
                           "duration 10.004 s is not a whole number of base steps (0.01 s): the engine would fly 10 s")


def test_a_campaign_masking_time_that_masks_the_whole_flight_is_refused(tmp_path, capsys):
    """The campaign's masking time scores a scenario whose requirement gives none (req_disturbance); at the
    flight's 15 s or more no alarm would count. Where the requirement gives its own (req_jamming's 5 s), that
    one applies, and the campaign's is no mistake there."""
    given = '<parameter name="masking_time" value="20" unit="s"/>'
    masking = ('<parameter name="masking_time" value="2" unit="s"/>', given)
    rc, err, text = validate(tmp_path, capsys, masking)
    assert rc == 0, err
    rc, err, text = validate(tmp_path, capsys, masking, (
        '<link role="member" to="f_rud_loe"/>\n      <link role="requirement" to="req_jamming"/>',
        '<link role="member" to="f_rud_loe"/>\n      <link role="requirement" to="req_disturbance"/>'))
    assert rc == 2
    assert problems_of(err) == [
        f"mine.xml:{line_of(text, given)}:7: campaign 'mine': the masking time 20 s is not shorter than the flight of "
        "scenario 'sc_mine_rud' (15 s): no alarm of its runs would count "
        "(/fesdb/table[my_campaigns]/record[mine]/parameter[masking_time])"]
