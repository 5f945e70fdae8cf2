"""Reading one FESDB file as untrusted input: bounded, UTF-8, no DOCTYPE, parsed by a locked-down lxml.

A database is shared between teams, so every file is treated as hostile. :func:`read_source` refuses a
file before lxml sees it when it is too large, binary, not UTF-8 or declares a DOCTYPE (the door to
external entities and entity-expansion bombs); it then parses with entity resolution, DTD loading and
network access off and the huge-tree limits on, and refuses a tree nested deeper than :data:`MAX_DEPTH`.

It also indexes where each element and attribute starts in the text (lxml keeps only a line, and that
of the end of a start tag), so that problems point at ``file:line:column`` of the attribute at fault.
"""

from __future__ import annotations

import bisect
import hashlib
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from ..errors import Location, Problem

NS = "urn:fes:fesdb:1"
XINCLUDE_NS = "http://www.w3.org/2001/XInclude"

#: largest file accepted, bytes
MAX_FILE_BYTES = 16 * 2**20
#: deepest element nesting accepted (the format needs 5: fesdb/table/record/parameter/uncertainty)
MAX_DEPTH = 16

# Tokens of the text that can contain '<' without being a start tag, then start tags themselves.
_TOKENS = re.compile(
    r"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>|</[^>]*>|<([A-Za-z_][\w.\-]*(?::[\w.\-]+)?)",
    re.DOTALL,
)
_ATTRIBUTE = re.compile(r"\s+([A-Za-z_][\w.\-]*(?::[\w.\-]+)?)\s*=\s*(\"[^\"]*\"|'[^']*')")
_ENCODING = re.compile(rb"""^<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._\-]+)["']""")


@dataclass
class SourceFile:
    """A parsed file: its text, tree, hash, and where each element and attribute starts."""

    path: str
    text: str
    root: etree._Element
    sha256: str
    _line_starts: list[int] = field(default_factory=list, repr=False)
    _elements: dict[etree._Element, int] = field(default_factory=dict, repr=False)
    _attributes: dict[etree._Element, dict[str, int]] = field(default_factory=dict, repr=False)

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based line and column of a character offset."""
        i = bisect.bisect_right(self._line_starts, offset) - 1
        return i + 1, offset - self._line_starts[i] + 1

    def location(self, element: etree._Element, attribute: str | None = None, offset: int = 0) -> Location:
        """Where ``element`` (or its ``attribute``'s value, ``offset`` characters in) starts."""
        pos = None
        if attribute is not None:
            pos = self._attributes.get(element, {}).get(attribute)
            if pos is not None:
                pos += offset
        if pos is None:
            pos = self._elements.get(element)
        if pos is None:
            line, col = (element.sourceline or 0), 0
        else:
            line, col = self.line_col(pos)
        return Location(self.path, line, col, element_path(element))


def element_path(element: etree._Element) -> str:
    """A readable path to ``element``: ``/fesdb/table[actuators]/record[act_ail_li]/parameter[rate_limit]``."""
    parts = []
    e = element
    while e is not None:
        if not isinstance(e.tag, str):
            e = e.getparent()
            continue
        name = etree.QName(e).localname
        key = e.get("id") or e.get("name") or e.get("port") or e.get("parameter") or e.get("role")
        if key is None and e.getparent() is not None:
            same = [c for c in e.getparent() if c.tag == e.tag]
            key = str(same.index(e) + 1) if len(same) > 1 else None
        parts.append(f"{name}[{key}]" if key else name)
        e = e.getparent()
    return "/" + "/".join(reversed(parts))


class _Refused(Exception):
    def __init__(self, message: str, line: int = 0, column: int = 0, code: str = "refused"):
        self.message, self.line, self.column, self.code = message, line, column, code


def _line_col_of(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def _scan_prolog(text: str) -> None:
    """Refuse a DOCTYPE before the root element (the only place XML allows one), without parsing it."""
    i, n = 0, len(text)
    while i < n:
        if text[i].isspace():
            i += 1
        elif text.startswith("<?", i):
            j = text.find("?>", i)
            i = n if j < 0 else j + 2
        elif text.startswith("<!--", i):
            j = text.find("-->", i)
            i = n if j < 0 else j + 3
        elif text.startswith("<!", i):
            line, col = _line_col_of(text, i)
            what = "a DOCTYPE" if text.startswith("<!DOCTYPE", i) else "a markup declaration"
            raise _Refused(
                f"{what} is not allowed in a FESDB file (no DTD, no entities: the file is untrusted input)",
                line, col, "doctype",
            )
        else:
            return


def _decode(data: bytes) -> str:
    if data.startswith((b"\xff\xfe", b"\xfe\xff")) or data[:4] in (b"<\x00?\x00", b"\x00<\x00?"):
        raise _Refused("the file is UTF-16; FESDB files are UTF-8", 1, 1, "encoding")
    if b"\x00" in data:
        at = data.index(b"\x00")
        line, col = data.count(b"\n", 0, at) + 1, at - (data.rfind(b"\n", 0, at) + 1) + 1
        raise _Refused("binary file (it contains NUL bytes); expected FESDB XML text", line, col, "binary")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise _Refused(f"not UTF-8: byte 0x{data[exc.start]:02x} cannot be decoded; FESDB files are UTF-8",
                       line, col, "encoding") from None
    m = _ENCODING.match(data.removeprefix(b"\xef\xbb\xbf"))
    if m and m.group(1).lower() not in (b"utf-8", b"utf8", b"us-ascii", b"ascii"):
        raise _Refused(f"the XML declaration says encoding {m.group(1).decode()!r}; FESDB files are UTF-8",
                       1, m.start(1) + 1, "encoding")
    return text.removeprefix("\ufeff")


def _parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_blank_text=False,
        collect_ids=False,
        remove_pis=True,
    )


def _clean(message: str) -> str:
    return message.replace("{" + NS + "}", "").strip()


def read_source(path: Path, display: str | None = None) -> tuple[SourceFile | None, list[Problem]]:
    """Read and parse one file; return it (or ``None``) and the problems that stopped it."""
    name = display or str(path)

    def refuse(message: str, line: int = 0, column: int = 0, code: str = "unreadable"):
        return None, [Problem(Location(name, line, column), message, code)]

    try:
        st = os.stat(path)
        if stat.S_ISDIR(st.st_mode):
            return refuse("is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):  # a FIFO or a device would block or never end
            return refuse("is not a regular file")
        size = st.st_size
        if size > MAX_FILE_BYTES:
            return refuse(f"file is {size} bytes; the limit for a FESDB file is {MAX_FILE_BYTES} bytes", code="size")
        with open(path, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
    except PermissionError:
        return refuse("cannot read the file: permission denied")
    except OSError as exc:
        return refuse(f"cannot read the file: {exc.strerror or exc}")
    if len(data) > MAX_FILE_BYTES:
        return refuse(f"file is larger than the limit of {MAX_FILE_BYTES} bytes", code="size")
    if not data.strip():
        return refuse("file is empty; expected a FESDB document <fesdb xmlns=\"urn:fes:fesdb:1\" ...>", 1, 1,
                      code="empty")
    try:
        text = _decode(data)
        _scan_prolog(text)
    except _Refused as r:
        return refuse(r.message, r.line, r.column, r.code)

    parser = _parser()
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        entries = [e for e in parser.error_log if e.level >= etree.ErrorLevels.ERROR] or []
        if not entries:
            line, col = (exc.position if exc.position else (exc.lineno or 0, 0))
            return refuse(f"not well-formed XML: {_clean(exc.msg)}", line, col, "xml")
        e = entries[0]  # libxml2 stops at the first fatal error; what follows it is the same error's echo
        return refuse(f"not well-formed XML: {_clean(e.message)}", e.line, e.column, "xml")
    except (ValueError, MemoryError) as exc:  # e.g. lxml refusing input it cannot represent
        return refuse(f"cannot parse the file: {exc}", code="xml")

    if root is None:
        return refuse("no root element; expected <fesdb xmlns=\"urn:fes:fesdb:1\" ...>", code="root")
    docinfo = root.getroottree().docinfo
    if docinfo.doctype or docinfo.internalDTD is not None:  # defence in depth: the scan refuses these first
        return refuse("a DOCTYPE is not allowed in a FESDB file", 1, 1, "doctype")

    qname = etree.QName(root)
    if qname.localname != "fesdb" or qname.namespace != NS:
        if qname.localname == "fesdb":
            why = f"in namespace {qname.namespace!r}" if qname.namespace else "without a namespace"
            msg = f"root element <fesdb> is {why}; expected <fesdb xmlns=\"{NS}\">"
        else:
            msg = f"root element is <{qname.localname}>; expected <fesdb xmlns=\"{NS}\">"
        return refuse(msg, root.sourceline or 1, 1, "root")

    # Depth and foreign markup, before anything walks the tree recursively.
    stack = [(root, 1)]
    while stack:
        e, d = stack.pop()
        if d > MAX_DEPTH:
            return refuse(f"elements are nested deeper than {MAX_DEPTH} levels", e.sourceline or 0, 1, "depth")
        for c in e:
            if isinstance(c.tag, str):
                if etree.QName(c).namespace == XINCLUDE_NS:
                    return refuse("XInclude is not allowed in a FESDB file", c.sourceline or 0, 1, "xinclude")
                stack.append((c, d + 1))
            elif isinstance(c, etree._Entity):
                return refuse("entity references are not allowed in a FESDB file", c.sourceline or 0, 1, "entity")

    src = SourceFile(name, text, root, hashlib.sha256(data).hexdigest())
    _index(src)
    return src, []


def _index(src: SourceFile) -> None:
    """Map each element to the offset of its '<' and each attribute to the offset of its value."""
    text = src.text
    src._line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
    elements = [e for e in src.root.iter() if isinstance(e.tag, str)]
    starts = []
    for m in _TOKENS.finditer(text):
        if m.group(1):
            starts.append(m.start())
    if len(starts) != len(elements):  # cannot happen for well-formed XML; fall back to lxml's lines
        return
    for e, pos in zip(elements, starts):
        src._elements[e] = pos
        attrs = {}
        i = pos + 1 + len(e.prefix or "") + (1 if e.prefix else 0) + len(etree.QName(e).localname)
        while True:
            m = _ATTRIBUTE.match(text, i)
            if not m:
                break
            attrs[m.group(1)] = m.start(2) + 1
            i = m.end()
        src._attributes[e] = attrs
