"""A ``--db`` given to extend the shipped database replaces it: the command's problems are followed by one line
saying so, where the files name record types only the shipped catalogue defines (and only then)."""

from __future__ import annotations

import pytest

from fes.cli import main
from fes.db.schema import shipped_database_dir

HINT = f"--db replaces the shipped database; add --db {shipped_database_dir()} (fes validate --help) to extend it"

CATALOGUE = """<catalogue>
  <type name="my.block"><parameter name="gain" default="1"/><output name="y"/></type>
</catalogue>"""

TABLE = """<table name="mine">
  <record id="my_campaign" type="campaign">
    <parameter name="samples" value="3"/>
    <link role="scenario" to="sc_fault_free"/>
  </record>
  <record id="mine_b" type="{second}"/>
</table>"""


def _file(tmp_path, catalogue=True, second="my.block"):
    path = tmp_path / "mine.xml"
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t1">\n'
                    + (CATALOGUE if catalogue else "") + TABLE.format(second=second) + "\n</fesdb>\n")
    return path


@pytest.mark.parametrize("catalogue", [True, False], ids=["its own catalogue", "no catalogue"])
def test_a_db_without_the_shipped_catalogue_says_it_replaced_it(catalogue, tmp_path, capsys):
    mine = _file(tmp_path, catalogue)
    assert main(["campaign", "run", "my_campaign", "--db", str(mine), "-o", str(tmp_path / "x.h5")]) == 2
    err = capsys.readouterr().err
    assert "unknown record type 'campaign'" in err and "Traceback" not in err, err
    assert err.count(HINT) == 1 and err.rstrip().endswith(HINT), err


def test_no_hint_where_the_shipped_database_is_given_too(tmp_path, capsys):
    mine = _file(tmp_path, second="my.blok")  # a typo of its own: not the shipped database's type
    assert main(["campaign", "list", "--db", str(shipped_database_dir()), "--db", str(mine)]) == 2
    err = capsys.readouterr().err
    assert "unknown record type 'my.blok'" in err and "--db replaces" not in err, err
