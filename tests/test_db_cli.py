"""The database commands: fes validate, fes db show | diff | doc."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from fes.cli import main
from fes.db import schema_path

DATA = Path(__file__).parent / "data" / "db"
GOOD = DATA / "good"
BAD = DATA / "bad"
LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<msg>.+)$")


def fes(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fes.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=120)


def test_validate_shipped_database():
    run = fes("validate")
    assert run.returncode == 0, run.stderr
    lines = run.stdout.strip().splitlines()
    assert len(lines) == 1
    assert re.fullmatch(r"fes validate: OK: \d+ files, \d+ tables, \d+ records, \d+ record types", lines[0])


def test_a_file_without_its_catalogue_says_where_the_types_are(capsys):
    """Data files alone (their record types in the database's catalogue, not loaded): every unknown type is
    reported at its line, and the first says what is missing; with the catalogue (validate's --db, as the other
    commands take it) the same files are valid."""
    data = [str(GOOD / "plant.xml"), str(GOOD / "sensors.xml")]
    assert main(["validate", *data]) == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if LINE.match(line)]
    assert len(lines) > 1 and all("unknown record type" in line for line in lines)
    assert "no catalogue was loaded" in lines[0] and not any("no catalogue" in line for line in lines[1:])
    assert main(["validate", *data, "--db", str(GOOD / "catalogue.xml")]) == 0


def test_validate_json_summary():
    run = fes("validate", GOOD, "--json")
    assert run.returncode == 0
    assert json.loads(run.stdout) == {"ok": True, "files": 3, "tables": 3, "records": 4, "types": 4, "problems": []}


def test_validate_reports_each_problem_on_one_line(tmp_path):
    text = (GOOD / "sensors.xml").read_text().replace('unit="deg/s"', 'unit="m"').replace('"plant.mass"', '"plant.mas"')
    (tmp_path / "sensors.xml").write_text(text)
    run = fes("validate", GOOD / "catalogue.xml", GOOD / "plant.xml", tmp_path / "sensors.xml")
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert lines[-1] == "fes validate: 3 problems"
    matches = [LINE.match(line) for line in lines[:-1]]
    assert all(matches), lines
    assert [int(m["line"]) for m in matches] == [5, 8, 26]  # both deg/s units, then the link
    assert all(m["file"].endswith("sensors.xml") for m in matches)

    run = fes("validate", GOOD / "catalogue.xml", GOOD / "plant.xml", tmp_path / "sensors.xml", "--json")
    assert run.returncode == 2
    out = json.loads(run.stdout)
    assert out["ok"] is False and len(out["problems"]) == 3
    assert set(out["problems"][0]) == {"file", "line", "column", "path", "code", "message"}
    assert out["problems"][2]["path"] == "/fesdb/table[sensors]/record[sensor]/link[plant_mass]"


CORPUS = sorted(p for p in BAD.iterdir() if p.suffix == ".xml" or p.is_dir())


@pytest.mark.parametrize("case", CORPUS, ids=[c.stem for c in CORPUS])
def test_no_traceback_for_any_bad_file(case, capsys):
    assert main(["validate", str(case)]) == 2
    err = capsys.readouterr().err
    problem_lines = err.strip().splitlines()[:-1]
    assert problem_lines and all(LINE.match(line) for line in problem_lines), err
    assert main(["validate", str(case), "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["ok"] is False


@pytest.mark.parametrize("data", [b"", b"\x00\x01\x02binary", b"\xff\xfe<\x00", b"<fesdb", b"<other/>", b"\xc3\x28"])
def test_no_traceback_for_non_xml(tmp_path, data):
    path = tmp_path / "input.xml"
    path.write_bytes(data)
    run = fes("validate", path)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert LINE.match(run.stderr.splitlines()[0]) or run.stderr.startswith(f"{path}: ")


def test_no_traceback_for_bad_paths(tmp_path):
    (tmp_path / "nothing").mkdir()
    for path in (tmp_path / "missing.xml", tmp_path / "nothing"):
        run = fes("validate", path)
        assert run.returncode == 2 and "Traceback" not in run.stderr
        assert run.stderr.startswith(f"{path}: ")


def test_show_record_in_si():
    run = fes("db", "show", "act_elev")
    assert run.returncode == 0, run.stderr
    assert "actuator.servo" in run.stdout
    assert re.search(r"rate_limit\s+= 0\.2617993878 rad/s", run.stdout)  # 15 deg/s
    assert "uniform(" in run.stdout and "role source -> garteur_rcam" in run.stdout
    d = json.loads(fes("db", "show", "act_elev", "--json").stdout)
    assert d["type"] == "actuator.servo"
    assert d["parameters"]["position_min"]["value"] == pytest.approx(np.deg2rad(-25))
    assert d["parameters"]["rate_limit"]["written_in"] == "deg/s"
    assert d["parameters"]["rate_limit"]["uncertainty"]["distribution"] == "uniform"
    assert {"kind": "role", "name": "source", "to": "garteur_rcam", "target_type": "reference.document"} in d["links"]


def test_show_derived_joint_and_default():
    d = json.loads(fes("db", "show", "plant", "--db", GOOD, "--json").stdout)
    assert d["parameters"]["inertia"]["expr"].startswith("mass *")
    assert d["parameters"]["inertia"]["value"][1][1] == pytest.approx(64 * 120e3)
    assert d["parameters"]["tau"]["origin"] == "default"
    assert d["joints"][0]["kind"] == "polygon" and len(d["joints"][0]["vertices"]) == 4


def test_show_scenario_with_what_it_inherits():
    """A scenario shows the values it flies with: a parameter it does not give comes from the nearest scenario
    it extends that does (as the assembly takes it), not from the catalogue's default."""
    from fes.db import load
    from fes.graph.assemble import resolve_scenario

    db = load()
    d = json.loads(fes("db", "show", "sc_ail_li_liquid_jam", "--json").stdout)
    flown = resolve_scenario(db, "sc_ail_li_liquid_jam").parameters
    for name in ("decimation", "log", "duration"):
        assert d["parameters"][name]["origin"] == "inherited", name
        assert d["parameters"][name]["value"] == (flown[name] if isinstance(flown[name], str) else float(flown[name]))
    assert db["sc_ail_li_liquid_jam"].parameters["decimation"].origin == "default" and flown["decimation"] != 1
    assert d["parameters"]["decimation"]["from"] == "sc_base"
    assert d["parameters"]["abstract"]["origin"] == "default"  # what the record itself is, never inherited
    run = fes("db", "show", "sc_ail_li_liquid_jam")
    assert re.search(r"decimation = 2\s+\[from sc_base, which it extends", run.stdout), run.stdout


def test_show_unknown_record():
    run = fes("db", "show", "act_elevv")
    assert run.returncode == 2 and "did you mean 'act_elev'" in run.stderr and "Traceback" not in run.stderr


def test_diff(tmp_path):
    new = tmp_path / "new"
    shutil.copytree(GOOD, new)
    text = (new / "sensors.xml").read_text()
    text = text.replace('revision="good-1"', 'revision="good-2"').replace('value="20" unit="ms"', 'value="25" unit="ms"')
    text = text.replace('sigma="0.3"', 'sigma="0.4"')
    start = text.index('    <record id="cases"')
    text = text[:start] + text[text.index("</record>", start) + len("</record>\n"):]
    (new / "sensors.xml").write_text(text)
    plant = (new / "plant.xml").read_text().replace('value="0.23"', 'value="0.230"')  # same value: no change
    (new / "plant.xml").write_text(plant.replace('revision="good-1"', 'revision="good-2"'))
    run = fes("db", "diff", GOOD, new)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.strip().splitlines()
    assert "~ file sensors.xml revision: good-1 -> good-2" in lines
    assert "~ file plant.xml revision: good-1 -> good-2" in lines
    assert "- record cases (test.cases, table sensors)" in lines
    assert "~ sensor.lag: 20 ms (0.02 s) -> 25 ms (0.025 s)" in lines  # as written, then as compared
    assert any(line.startswith("~ sensor.noise uncertainty: lognormal(") for line in lines)
    assert not any("plant.xcg" in line for line in lines)
    assert fes("db", "diff", GOOD, new, "--exit-code").returncode == 1
    same = fes("db", "diff", GOOD, GOOD, "--exit-code")
    assert same.returncode == 0 and same.stdout.strip() == "no differences"
    changes = json.loads(fes("db", "diff", GOOD, new, "--json").stdout)["changes"]
    assert {"change": "removed", "what": "record cases", "old": "(test.cases, table sensors)", "new": ""} in changes


def test_diff_of_the_catalogue_roles_and_integer_parameters(tmp_path):
    from fes.db import shipped_database_dir

    new = tmp_path / "fesdb"
    shutil.copytree(shipped_database_dir(), new)
    cat = new / "catalogue" / "scenario.xml"
    text = cat.read_text().replace('types="scenario" max="1" acyclic="1"', 'types="scenario group" max="2"')
    cat.write_text(text.replace('min="1" integer="1"', 'min="1"'))
    lines = fes("db", "diff", shipped_database_dir(), new).stdout.splitlines()
    assert "~ type scenario role extends types: ('scenario',) -> ('scenario', 'group')" in lines
    assert "~ type scenario role extends max: 1 -> 2" in lines
    assert "~ type scenario role extends acyclic: True -> False" in lines
    assert "~ type scenario parameter decimation integer: True -> False" in lines


class _Collector(HTMLParser):
    def __init__(self):
        super().__init__()
        self.text = []

    def handle_data(self, data):
        self.text.append(data)


def test_doc_documents_every_element_and_type(tmp_path):
    from lxml import etree

    run = fes("db", "doc", "-o", tmp_path / "ref", "--db", GOOD)
    assert run.returncode == 0, run.stderr
    html = (tmp_path / "ref" / "index.html").read_text()
    parser = _Collector()
    parser.feed(html)
    text = " ".join(parser.text)
    xs = "{http://www.w3.org/2001/XMLSchema}"
    schema = etree.parse(str(schema_path()))
    for el in schema.iter(f"{xs}element"):
        if el.get("name"):
            assert f"<{el.get('name')}>" in text
    for doc in schema.iter(f"{xs}documentation"):
        first = " ".join((doc.text or "").split())[:40]
        assert first in " ".join(text.split()), first
    for name in ("test.plant", "test.sensor", "test.cases", "test.document", "kg*m^2", "slug*ft^2"):
        assert name in text
    assert "required" in text  # test.plant.mass has no default


def test_doc_gives_what_roles_take_and_integer_parameters(tmp_path):
    assert fes("db", "doc", "-o", tmp_path).returncode == 0
    text = (tmp_path / "index.html").read_text()
    assert "extends (scenario; at most 1; no cycle)" in text and "member (no cycle)" in text
    assert "dimensionless (1), integer" in text


def test_db_without_subcommand_is_a_usage_error():
    run = fes("db")
    assert run.returncode == 2 and "Traceback" not in run.stderr
