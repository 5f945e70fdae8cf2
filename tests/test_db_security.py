"""A database file is untrusted input: no entity, DTD or include reaches a local file; bombs are refused fast."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from fes.db import load, source
from fes.errors import DatabaseError

GOOD = Path(__file__).parent / "data" / "db" / "good"
VALID = (GOOD / "catalogue.xml").read_text()


def problems_of(path) -> list:
    with pytest.raises(DatabaseError) as info:
        load(path)
    return info.value.problems


def run_cli(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fes.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=60)


@pytest.fixture()
def secret(tmp_path) -> tuple[Path, str]:
    token = f"TOP-SECRET-{uuid.uuid4().hex}"
    path = tmp_path / "secret.txt"
    path.write_text(token)
    return path, token


XXE_VARIANTS = {
    "general_entity_in_text": """<?xml version="1.0"?>
<!DOCTYPE fesdb [<!ENTITY xxe SYSTEM "file://{secret}">]>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x"><description>&xxe;</description></fesdb>
""",
    "entity_in_attribute": """<?xml version="1.0"?>
<!DOCTYPE fesdb [<!ENTITY xxe SYSTEM "{secret}">]>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="&xxe;"/>
""",
    "parameter_entity": """<?xml version="1.0"?>
<!-- a comment first -->
<!DOCTYPE fesdb [<!ENTITY % remote SYSTEM "file://{secret}"> %remote;]>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x"/>
""",
    "external_dtd": """<?xml version="1.0"?>
<!DOCTYPE fesdb SYSTEM "file://{secret}">
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x"/>
""",
    "xinclude": """<?xml version="1.0"?>
<fesdb xmlns="urn:fes:fesdb:1" xmlns:xi="http://www.w3.org/2001/XInclude" format="1.0" revision="x">
  <description><xi:include href="file://{secret}" parse="text"/></description>
</fesdb>
""",
    "undeclared_entity": """<?xml version="1.0"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x"><description>&xxe;</description></fesdb>
""",
}


@pytest.mark.parametrize("variant", sorted(XXE_VARIANTS))
def test_external_entities_never_leak_a_local_file(tmp_path, secret, variant):
    path, token = secret
    bad = tmp_path / "xxe.xml"
    bad.write_text(XXE_VARIANTS[variant].format(secret=path))
    problems = problems_of(bad)
    assert token not in "\n".join(str(p) + p.location.path for p in problems)
    for args in ([bad], [bad, "--json"]):
        run = run_cli("validate", *args)
        assert run.returncode == 2
        assert token not in run.stdout and token not in run.stderr
        assert "Traceback" not in run.stderr
    run = run_cli("db", "show", "x", "--db", bad)
    assert run.returncode == 2 and token not in run.stdout + run.stderr


def test_doctype_is_refused_even_when_harmless(tmp_path):
    bad = tmp_path / "doctype.xml"
    bad.write_text('<?xml version="1.0"?>\n\n<!DOCTYPE fesdb>\n' + VALID.split("\n", 1)[1])
    (p,) = problems_of(bad)
    assert p.code == "doctype" and (p.location.line, p.location.column) == (3, 1)
    assert "DOCTYPE is not allowed" in p.message


def billion_laughs(levels: int = 10) -> str:
    lines = ['<?xml version="1.0"?>', "<!DOCTYPE fesdb [", '<!ENTITY lol0 "lol">']
    for i in range(1, levels):
        lines.append(f'<!ENTITY lol{i} "{("&lol%d;" % (i - 1)) * 10}">')
    lines += ["]>", f'<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x"><description>&lol{levels - 1};'
              "</description></fesdb>"]
    return "\n".join(lines)


def test_entity_bomb_is_refused_fast_with_bounded_memory(tmp_path):
    bomb = tmp_path / "bomb.xml"
    bomb.write_text(billion_laughs())  # 10^10 'lol's if expanded: about 30 GB
    code = f"""
import json, resource, time
from fes.db import load
from fes.errors import DatabaseError
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
try:
    load({str(bomb)!r})
    outcome = "loaded"
except DatabaseError as exc:
    outcome = exc.problems[0].code
elapsed = time.perf_counter() - t0
grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
print(json.dumps({{"outcome": outcome, "elapsed": elapsed, "grown_kib": grown}}))
"""
    # an address-space limit turns an expansion into a MemoryError instead of exhausting the machine
    limit = "import resource; resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30));"
    run = subprocess.run([sys.executable, "-c", limit + code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout)
    assert result["outcome"] == "doctype"
    assert result["elapsed"] < 1.0
    assert result["grown_kib"] < 20 * 1024


def test_oversize_file_is_refused_before_parsing(tmp_path, monkeypatch):
    big = tmp_path / "big.xml"
    with open(big, "w") as f:
        f.write(VALID.replace("</fesdb>", ""))
        f.write("<!--" + "x" * (source.MAX_FILE_BYTES) + "-->\n</fesdb>\n")
    (p,) = problems_of(big)
    assert p.code == "size" and f"limit for a FESDB file is {source.MAX_FILE_BYTES} bytes" in p.message


def test_too_deep_files_are_refused(tmp_path):
    deep = tmp_path / "deep.xml"
    deep.write_text('<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">\n' + "<description>" * 30
                    + "</description>" * 30 + "\n</fesdb>\n")
    (p,) = problems_of(deep)
    assert p.code == "depth" and f"deeper than {source.MAX_DEPTH} levels" in p.message and p.location.line == 2
    very_deep = tmp_path / "very_deep.xml"
    very_deep.write_text('<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">' + "<a>" * 100000
                         + "</a>" * 100000 + "</fesdb>")
    t0 = time.perf_counter()
    (p,) = problems_of(very_deep)
    assert time.perf_counter() - t0 < 2.0
    assert p.code in ("xml", "depth")


@pytest.mark.parametrize("name, data, code, fragment", [
    ("empty.xml", b"", "empty", "file is empty"),
    ("blank.xml", b"  \n\t\n", "empty", "file is empty"),
    ("binary.xml", bytes(range(256)) * 4, "binary", "binary file"),
    ("latin1.xml", VALID.replace("Record types", "R\u00e9cord types").encode("latin-1"), "encoding", "not UTF-8"),
    ("utf16.xml", VALID.encode("utf-16"), "encoding", "UTF-16"),
    ("declared.xml", VALID.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"').encode(), "encoding", "ISO-8859-1"),
    ("text.xml", b"just some words\n", "xml", "not well-formed XML"),
    ("json.xml", b'{"fesdb": 1}', "xml", "not well-formed XML"),
])
def test_inputs_that_are_not_fesdb_xml(tmp_path, name, data, code, fragment):
    path = tmp_path / name
    path.write_bytes(data)
    (p,) = problems_of(path)
    assert p.code == code and fragment in p.message, p


def test_an_empty_file_and_a_nul_byte_are_placed(tmp_path):
    """The problem's place: line 1 of an empty file, the line and column of the first NUL byte."""
    empty = tmp_path / "empty.xml"
    empty.write_bytes(b"")
    (p,) = problems_of(empty)
    assert (p.location.line, p.location.column) == (1, 1)
    nul = tmp_path / "nul.xml"
    nul.write_bytes(VALID.replace("Record types", "Record\x00types").encode())
    lines = VALID.split("\n")
    row = next(i for i, text in enumerate(lines) if "Record types" in text)
    (p,) = problems_of(nul)
    assert p.code == "binary" and (p.location.line, p.location.column) == (row + 1, lines[row].index(" types") + 1)


def test_utf8_with_bom_is_fine(tmp_path):
    path = tmp_path / "bom.xml"
    path.write_bytes(b"\xef\xbb\xbf" + VALID.encode())
    assert "test.plant" in load(path).types


def test_paths_that_are_not_files(tmp_path):
    (p,) = problems_of(tmp_path / "missing.xml")
    assert "no such file or folder" in p.message
    (tmp_path / "empty_dir").mkdir()
    (p,) = problems_of(tmp_path / "empty_dir")
    assert "no .xml files in this folder" in p.message
    os.mkfifo(tmp_path / "pipe.xml")
    (p,) = problems_of(tmp_path / "pipe.xml")  # must not block reading a FIFO
    assert "not a regular file" in p.message
    (p,) = problems_of("/dev/zero")
    assert "not a regular file" in p.message


def test_permission_denied(tmp_path, monkeypatch):
    path = tmp_path / "locked.xml"
    path.write_text(VALID)

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(source, "open", denied, raising=False)
    (p,) = problems_of(path)
    assert "permission denied" in p.message


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_permission_denied_for_real(tmp_path):
    path = tmp_path / "locked.xml"
    path.write_text(VALID)
    path.chmod(0)
    (p,) = problems_of(path)
    assert "permission denied" in p.message
