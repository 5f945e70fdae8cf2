"""The FESDB schema (``schema/fesdb.xsd``): where it is, and validating a parsed file against it.

Validation uses libxml2 through lxml, the same engine as ``xmllint --schema``, so that the command line,
the loader and an XML editor agree on what a valid file is.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

from lxml import etree

from ..errors import Location, Problem
from .source import NS, SourceFile

_PACKAGE = Path(__file__).resolve().parent.parent  # src/fes


def _data_dir(installed: str, repository: str) -> Path:
    """A data folder inside the package (wheel install) or at the top of the repository (editable)."""
    inside = _PACKAGE / installed
    if inside.is_dir():
        return inside
    return _PACKAGE.parent.parent / repository


def shipped_database_dir() -> Path:
    """The folder of the shipped database: ``fes/_fesdb`` in a wheel, the repository's ``fesdb/`` otherwise."""
    return _data_dir("_fesdb", "fesdb")


def schema_path() -> Path:
    """The schema file: ``fes/_schema/fesdb.xsd`` in a wheel, the repository's ``schema/fesdb.xsd`` otherwise."""
    return _data_dir("_schema", "schema") / "fesdb.xsd"


@lru_cache(maxsize=1)
def xml_schema() -> etree.XMLSchema:
    """The compiled schema (parsed with the same locked-down settings as data files)."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False)
    return etree.XMLSchema(etree.parse(str(schema_path()), parser))


_SET = re.compile(r"The value '([^']*)' is not an element of the set \{([^}]*)\}")
_ATTR = re.compile(r"attribute '([^']+)'")


def _readable(message: str) -> str:
    message = message.replace("{" + NS + "}", "").strip().rstrip(".")
    m = _SET.search(message)
    if m:
        choices = [c.strip().strip("'") for c in m.group(2).split(",")]
        shown = ", ".join(choices[:12]) + (", ..." if len(choices) > 12 else "")
        message = message[: m.start()] + f"{m.group(1)!r} is not one of: {shown}" + message[m.end():]
    message = message.replace("[facet 'enumeration'] ", "").replace("[facet 'pattern'] ", "")
    return message


def validate(src: SourceFile) -> list[Problem]:
    """Schema problems of a parsed file, each at the element (and attribute) at fault."""
    schema = xml_schema()
    if schema.validate(src.root):
        return []
    tree = src.root.getroottree()
    problems = []
    seen: set[tuple] = set()
    for entry in schema.error_log:
        element = None
        if entry.path:
            try:
                found = tree.xpath(entry.path)
                element = found[0] if found and isinstance(found[0], etree._Element) else None
            except etree.XPathError:
                element = None
        m = _ATTR.search(entry.message)
        attribute = m.group(1) if m else None
        key = (element, attribute)
        # libxml2 reports a bad attribute value twice (facet, then type); keep the first.
        if element is not None and key in seen and "is not a valid value of" in entry.message:
            continue
        seen.add(key)
        if element is not None:
            location = src.location(element, attribute)
        else:
            location = Location(src.path, entry.line, entry.column)
        problems.append((element, Problem(location, _readable(entry.message), "schema")))
    # An attribute that fails its type also makes libxml2 say that an identity constraint on it has no value
    # and that it has no "precomputed value": echoes of the one mistake, left out where it is reported.
    faulty = {el for el, p in problems if not _echo(p.message)}
    return [p for el, p in problems if not (_echo(p.message) and el is not None and el in faulty)]


def _echo(message: str) -> bool:
    return ("identity-constraint" in message and "evaluate to a node" in message) or "No precomputed value" in message
