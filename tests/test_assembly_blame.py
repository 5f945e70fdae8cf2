"""What a user sees when a scenario fails to assemble: the record at fault leads with its file and line (a fault
attached to an actuator, not the actuator; the scenario whose base step a block's sample time does not divide),
and an oscillatory fault too fast for the base step is refused at its frequency line."""

from fes.cli import main
from fes.db import shipped_database_dir


def _overlay(tmp_path, records: str) -> tuple[list[str], str]:
    path = tmp_path / "mine.xml"
    path.write_text(f'''<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="mine">
{records}
  </table>
</fesdb>
''', encoding="utf-8")
    return ["--db", str(shipped_database_dir()), "--db", str(path)], str(path)


def _line(path: str, text: str) -> int:
    lines = open(path, encoding="utf-8").read().splitlines()
    return next(i for i, line in enumerate(lines, 1) if text in line)


def _simulate(tmp_path, capsys, db, scenario="sc_mine") -> str:
    out = tmp_path / "x.h5"
    assert main(["simulate", scenario, *db, "-o", str(out)]) == 2
    assert not out.exists()
    return capsys.readouterr().err


def test_a_fault_its_actuator_refuses_is_blamed_at_the_fault_s_line(tmp_path, capsys):
    db, path = _overlay(tmp_path, '''
    <record id="f_rud_jam_big" type="fault.actuator.solid_jam">
      <parameter name="onset" value="6" unit="s"/>
      <parameter name="jam_at" value="position"/>
      <parameter name="position" value="40" unit="deg"/>
      <link role="target" to="act_rud"/>
    </record>
    <record id="sc_mine" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="member" to="f_rud_jam_big"/>
      <link role="requirement" to="req_jamming"/>
    </record>''')
    err = _simulate(tmp_path, capsys, db)
    line = _line(path, 'id="f_rud_jam_big"')
    assert err.startswith(f"fes simulate: {path}:{line}:5: fault 'f_rud_jam_big' (fault.actuator.solid_jam) on "
                          "'act_rud' (actuator.servo): position is outside the actuator's position limits"), err
    assert "actuators.xml" not in err


def test_a_base_step_a_sample_time_does_not_divide_names_the_scenario_and_its_line(tmp_path, capsys):
    db, path = _overlay(tmp_path, '''
    <record id="sc_mine" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <parameter name="base_step" value="0.015" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="requirement" to="req_jamming"/>
    </record>''')
    err = _simulate(tmp_path, capsys, db)
    line = _line(path, 'name="base_step"')
    assert "parameter 'sample_time': must be 0 (the base step) or a positive integer multiple of the base step " \
        f"0.015 s (scenario 'sc_mine', {path}:{line}:7), got 0.02 s" in err, err


def test_a_base_step_of_a_base_scenario_names_the_base(tmp_path, capsys):
    """The base step a scenario inherits is blamed where it is written: in the scenario it extends."""
    db, path = _overlay(tmp_path, '''
    <record id="sc_mine_base" type="scenario">
      <parameter name="abstract" value="1"/>
      <parameter name="base_step" value="0.015" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
    </record>
    <record id="sc_mine" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_mine_base"/>
      <link role="requirement" to="req_jamming"/>
    </record>''')
    err = _simulate(tmp_path, capsys, db)
    line = _line(path, 'name="base_step"')
    assert f"(scenario 'sc_mine_base', {path}:{line}:7)" in err, err


def _ofc(frequency: str) -> str:
    return f'''
    <record id="f_rud_ofc" type="fault.actuator.ofc_liquid">
      <parameter name="onset" value="6" unit="s"/>
      <parameter name="location" value="sensor"/>
      <parameter name="amplitude" value="1" unit="deg"/>
      <parameter name="frequency" value="{frequency}" unit="Hz"/>
      <link role="target" to="act_rud"/>
    </record>
    <record id="sc_mine" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="member" to="f_rud_ofc"/>
      <link role="requirement" to="req_jamming"/>
    </record>'''


def test_an_oscillatory_failure_at_or_above_the_nyquist_frequency_is_refused_at_its_frequency(tmp_path, capsys):
    for frequency in ("80", "50"):
        db, path = _overlay(tmp_path, _ofc(frequency))
        err = _simulate(tmp_path, capsys, db)
        line = _line(path, 'name="frequency"')
        assert err.startswith(f"fes simulate: {path}:{line}:7: fault 'f_rud_ofc' (fault.actuator.ofc_liquid) on "
                              f"'act_rud' (actuator.servo): frequency {frequency} Hz is at or above the Nyquist "
                              "frequency of the base step (50 Hz at 0.01 s)"), err


def test_a_sensor_oscillation_above_the_nyquist_frequency_is_refused_too(tmp_path, capsys):
    db, path = _overlay(tmp_path, '''
    <record id="f_beta_fast" type="fault.sensor.oscillation.angle">
      <parameter name="onset" value="6" unit="s"/>
      <parameter name="amplitude" value="1" unit="deg"/>
      <parameter name="frequency" value="60" unit="Hz"/>
      <link role="target" to="sen_beta"/>
    </record>
    <record id="sc_mine" type="scenario">
      <parameter name="duration" value="15" unit="s"/>
      <link role="extends" to="sc_base_lateral_calm"/>
      <link role="member" to="f_beta_fast"/>
      <link role="requirement" to="req_jamming"/>
    </record>''')
    err = _simulate(tmp_path, capsys, db)
    line = _line(path, 'name="frequency"')
    assert f"{path}:{line}:7: fault 'f_beta_fast'" in err and "Nyquist" in err, err


def test_nyquist_problem_says_so_for_a_whole_database_check(tmp_path):
    """:func:`fes.systems.faults.nyquist_problem`, for a check that builds no block (``fes validate``): the nominal
    frequency or the highest a draw may take, at the frequency line; the shipped OFC records pass."""
    from fes.db import load
    from fes.graph.assemble import resolve_scenario
    from fes.systems.faults import nyquist_problem

    drawn = _ofc("3").replace('value="3" unit="Hz"/>', 'value="3" unit="Hz">\n        <uncertainty '
                              'distribution="uniform" low="1" high="60"/>\n      </parameter>')
    for records, shown in ((_ofc("80"), "frequency 80 Hz is"),
                           (drawn, "frequency 60 Hz (the highest its draws take; nominal 3 Hz) is")):
        db_args, path = _overlay(tmp_path, records)
        db = load([db_args[1], db_args[3]])
        sc = resolve_scenario(db, "sc_mine")
        p = nyquist_problem(db["f_rud_ofc"], sc.base_step, sc.id)
        line = _line(path, 'name="frequency"')
        assert str(p).startswith(f"{path}:{line}:7: "), str(p)
        assert f"scenario 'sc_mine': fault 'f_rud_ofc' (fault.actuator.ofc_liquid): {shown} at or above the " \
            "Nyquist frequency of the base step (50 Hz at 0.01 s)" in str(p), str(p)
    shipped = load()
    for rid in ("f_ail_lo_ofc_liquid", "f_elev_ofc_solid", "f_beta_oscillation"):
        assert nyquist_problem(shipped[rid], 0.01) is None
