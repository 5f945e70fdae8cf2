"""Generic blocks written as FESDB records: loaded with the shipped catalogue, built, wired, run.

This is the path a model takes from XML: units converted to SI by the loader, catalogue defaults filled in
(a zero D matrix of the right size), then the blocks built from the records' values.
"""

import numpy as np
import pytest

from fes.db import load
from fes.db.loader import shipped_database_dir
from fes.errors import DatabaseError
from fes.graph import Engine, Graph
from fes.graph.block import BlockContext, Params, block_class

from blocks_support import block

RECORDS = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="test-1">
  <table name="demo">
    <record id="cmd" type="source.step">
      <parameter name="step_time" value="200" unit="ms"/>
      <parameter name="final" expr="deg(10)" unit="1"/>
    </record>
    <record id="rl" type="nonlinear.rate_limiter">
      <parameter name="rate" expr="deg(25)" unit="1/s"/>
      <link port="u" to="cmd.y"/>
    </record>
    <record id="act" type="dynamics.lag">
      <parameter name="tau" value="150" unit="ms"/>
      <link port="u" to="rl.y"/>
    </record>
    <record id="dly" type="delay.transport">
      <parameter name="delay" value="0.05" unit="s"/>
      <link port="u" to="act.y"/>
    </record>
    <record id="mux" type="math.mux">
      <parameter name="n" value="1"/>
      <link port="in1" to="dly.y"/>
    </record>
    <record id="plant" type="dynamics.state_space">
      <parameter name="A" value="0 1; -4 -0.4"/>
      <parameter name="B" value="0; 1"/>
      <parameter name="C" value="1 0; 0 1"/>
      <link port="u" to="mux.y"/>
    </record>
  </table>
</fesdb>
"""


def build_from_records(db, ids, n_runs=1, base_step=0.01):
    """What the assembly does, in short: a block per record, its input links as wires."""
    g = Graph(base_step=base_step)
    for rid in ids:
        rec = db[rid]
        params = Params({
            name: p.value if p.is_text else np.broadcast_to(np.asarray(p.value, float), (n_runs, *np.shape(p.value)))
            for name, p in rec.parameters.items()
        })
        ctx = BlockContext(name=rid, n_runs=n_runs, base_step=base_step, run_indices=np.arange(n_runs))
        g.add(block_class(rec.type)(params, ctx))
    for rid in ids:
        for port, link in db[rid].port_links().items():
            g.connect(link.to, f"{rid}.{port}")
    return g


@pytest.fixture
def db(tmp_path):
    path = tmp_path / "demo.xml"
    path.write_text(RECORDS)
    return load([shipped_database_dir(), path])


def test_records_load_in_si_with_catalogue_defaults(db):
    assert db["act"]["tau"] == pytest.approx(0.15)
    assert db["rl"]["rate"] == pytest.approx(np.radians(25))
    assert db["cmd"]["final"] == pytest.approx(np.radians(10))
    np.testing.assert_array_equal(db["plant"]["D"], np.zeros((2, 1)))  # default sized by B and C
    np.testing.assert_array_equal(db["plant"]["x0"], np.zeros(2))
    assert db["dly"]["rounding"] == "nearest"


def test_blocks_built_from_records_run_like_blocks_built_in_python(db):
    ids = ["cmd", "rl", "act", "dly", "mux", "plant"]
    from_xml = Engine(build_from_records(db, ids)).run(3.0, log=["plant.y", "dly.y"])

    g = Graph(base_step=0.01)
    g.add(block("source.step", "cmd", {"step_time": 0.2, "final": np.radians(10)}))
    g.add(block("nonlinear.rate_limiter", "rl", {"rate": np.radians(25)}))
    g.add(block("dynamics.lag", "act", {"tau": 0.15}))
    g.add(block("delay.transport", "dly", {"delay": 0.05}))
    g.add(block("math.mux", "mux", {"n": 1}))
    g.add(block("dynamics.state_space", "plant", {"A": [[0, 1], [-4, -0.4]], "B": [[0], [1]], "C": [[1, 0], [0, 1]]}))
    for src, dst in [("cmd.y", "rl.u"), ("rl.y", "act.u"), ("act.y", "dly.u"), ("dly.y", "mux.in1"),
                     ("mux.y", "plant.u")]:
        g.connect(src, dst)
    in_python = Engine(g).run(3.0, log=["plant.y", "dly.y"])
    np.testing.assert_array_equal(from_xml.signals["plant.y"], in_python.signals["plant.y"])
    # the delayed actuator output is 5 steps behind, and the plant moved
    assert np.all(from_xml.signals["dly.y"][0, :25] == 0) and from_xml.signals["dly.y"][0, 26] > 0
    assert np.abs(from_xml.signals["plant.y"][0, -1, 0]) > 1e-3


def test_a_record_without_a_required_parameter_is_refused_with_its_line(tmp_path):
    path = tmp_path / "bad.xml"
    path.write_text(RECORDS.replace('<parameter name="tau" value="150" unit="ms"/>', ""))
    with pytest.raises(DatabaseError) as info:
        load([shipped_database_dir(), path])
    msg = str(info.value)
    assert "bad.xml:" in msg and "'act'" in msg and "'tau'" in msg


#: a plugin's block whose class names its ports otherwise than its catalogue type (x / out against u / y)
MISMATCHED_PLUGIN = '''from fes.blocks._base import GenericBlock
from fes.graph.block import register_block


@register_block
class Renamed(GenericBlock):
    type_name = "test.renamed_ports"
    held = True

    def __init__(self, params, ctx):
        super().__init__(params, ctx)
        self.add_input("x")
        self.add_output("out", feedthrough=("x",))

    def output(self, t, x, z, u):
        return {"out": u["x"].copy()}
'''

MISMATCHED_RECORDS = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="test-1">
  <catalogue>
    <type name="test.renamed_ports">
      <input name="u" unit="any"/>
      <output name="y" unit="any" feedthrough="u"/>
    </type>
  </catalogue>
  <table name="demo">
    <record id="src" type="source.constant"/>
    <record id="first" type="test.renamed_ports">
      <link port="u" to="src.y"/>
    </record>
    <record id="second" type="test.renamed_ports">
      <link port="u" to="first.y"/>
    </record>
    <record id="gain" type="math.gain">
      <link port="u" to="second.y"/>
    </record>
    <record id="sc_renamed" type="scenario">
      <parameter name="duration" value="0.1" unit="s"/>
      <link role="member" to="src"/>
      <link role="member" to="first"/>
      <link role="member" to="second"/>
      <link role="member" to="gain"/>
    </record>
  </table>
</fesdb>
"""


@pytest.fixture(scope="module")
def renamed(tmp_path_factory):
    """The plugin and its records, in one folder for the module (a process registers a plugin's type once)."""
    folder = tmp_path_factory.mktemp("renamed")
    (folder / "renamed.py").write_text(MISMATCHED_PLUGIN)
    (folder / "demo.xml").write_text(MISMATCHED_RECORDS)
    return folder


def mismatch_reported(folder) -> str:
    return (f"{folder / 'demo.xml'}:11:5: class renamed.Renamed (renamed.py:6) declares input x / output out, which "
            "the catalogue type test.renamed_ports (demo.xml:4) does not: it declares input u / output y "
            "(/fesdb/table[demo]/record[first])")


def test_a_class_whose_ports_are_not_its_catalogue_type_s_is_one_problem(renamed, capsys):
    """The class's ports against its catalogue type, said once for the type (two records of it, each linked
    by the catalogue's names) at the first record, with both lists and where each is written; none of the
    links' and wires' messages that follow from it."""
    from fes.cli import main

    argv = ["simulate", "sc_renamed", "--db", str(shipped_database_dir()), "--db", str(renamed / "demo.xml"),
            "--plugin", str(renamed / "renamed.py"), "-o", str(renamed / "out.h5"), "--quiet"]
    assert main(argv) == 2
    assert capsys.readouterr().err.strip().splitlines() == [f"fes simulate: {mismatch_reported(renamed)}"]
    assert not (renamed / "out.h5").exists()


def test_validate_with_the_plugin_reports_its_class_s_ports_as_the_flight_does(renamed, capsys):
    from fes.cli import main

    assert main(["validate", str(shipped_database_dir()), str(renamed / "demo.xml"),
                 "--plugin", str(renamed / "renamed.py")]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [mismatch_reported(renamed), "fes validate: 1 problem"]
