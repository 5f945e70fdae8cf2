"""fes validate refuses what a flight or a campaign would refuse, before anything flies: each scenario to fly is
assembled at its nominal values and each campaign is planned, and what they refuse is reported at its file and
line, as ``fes simulate`` and ``fes campaign run`` would report it."""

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


def validate(tmp_path, capsys, *edits: tuple[str, str]):
    """``fes validate`` of the shipped database and MINE with ``edits`` (old, new: each found once) applied: its
    exit code, its standard error and the edited text."""
    text = MINE
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / "mine.xml"
    path.write_text(text, encoding="utf-8")
    capsys.readouterr()
    rc = main(["validate", "--db", str(shipped_database_dir()), "--db", str(path)])
    return rc, capsys.readouterr().err, text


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
