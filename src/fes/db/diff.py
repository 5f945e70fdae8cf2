"""What changed between two versions of a database: files, record types, records, values, uncertainties, links.

Values are compared in SI, so rewriting ``25 deg/s`` as ``0.436332 rad/s`` is no change (a changed value is
shown in the unit its file wrote it in, then in SI); a file's revision string is reported when it changes.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .model import Database, Parameter, Record, RecordType
from .units import SI_UNIT, UNITS
from .values import format_array


@dataclass(frozen=True)
class Change:
    """One difference: ``+`` added, ``-`` removed, ``~`` changed; ``what`` names it; ``old``/``new`` as text."""

    sign: str
    what: str
    old: str = ""
    new: str = ""

    def __str__(self) -> str:
        if self.sign == "~":
            return f"~ {self.what}: {self.old} -> {self.new}"
        return f"{self.sign} {self.what}" + (f" {self.new or self.old}" if (self.new or self.old) else "")

    def as_dict(self) -> dict:
        return {"change": {"+": "added", "-": "removed", "~": "changed"}[self.sign], "what": self.what,
                "old": self.old, "new": self.new}


def _value_text(p: Parameter) -> str:
    """The value as compared, in SI; first as the file wrote it where that is another unit (``2.5 deg
    (0.0436 rad)``)."""
    if p.is_text:
        return repr(p.value)
    unit = SI_UNIT.get(p.dimension, "1")
    si = format_array(p.value) + ("" if unit == "1" else f" {unit}")
    written = UNITS.get(p.unit)
    if written is None or written.is_si or written.dimension != p.dimension:
        return si
    return f"{format_array(written.from_si(p.value))} {p.unit} ({si})"


def _uncertainty_text(p: Parameter) -> str:
    u = p.uncertainty
    if u is None:
        return "none"
    args = ", ".join(f"{k}={format_array(v)}" for k, v in sorted(u.args.items()))
    return f"{u.distribution}({args})"


def _same(a, b) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=1e-12, atol=0.0, equal_nan=True))


def _file_key(path: str, root: str) -> str:
    try:
        return os.path.relpath(path, root)
    except ValueError:
        return os.path.basename(path)


def _root(db: Database) -> str:
    paths = [os.path.dirname(os.path.abspath(f.path)) for f in db.files]
    return os.path.commonpath(paths) if paths else ""


def diff(old: Database, new: Database) -> list[Change]:
    """The changes from ``old`` to ``new``, in a stable order (files, types, records)."""
    out: list[Change] = []
    # files, matched by their path relative to each database's folder
    ro, rn = _root(old), _root(new)
    fo = {_file_key(f.path, ro): f for f in old.files}
    fn = {_file_key(f.path, rn): f for f in new.files}
    for k in sorted(fo.keys() | fn.keys()):
        a, b = fo.get(k), fn.get(k)
        if a is None:
            out.append(Change("+", f"file {k}", new=f"(revision {b.revision})"))
        elif b is None:
            out.append(Change("-", f"file {k}", old=f"(revision {a.revision})"))
        elif a.sha256 != b.sha256 or a.revision != b.revision:
            if a.revision != b.revision:
                out.append(Change("~", f"file {k} revision", a.revision, b.revision))
            elif a.sha256 != b.sha256:
                out.append(Change("~", f"file {k}", "content", "edited without a new revision"))
    for name in sorted(old.types.keys() | new.types.keys()):
        a, b = old.types.get(name), new.types.get(name)
        if a is None:
            out.append(Change("+", f"type {name}"))
        elif b is None:
            out.append(Change("-", f"type {name}"))
        else:
            out.extend(_type_changes(a, b))
    for rid in sorted(old.records.keys() | new.records.keys()):
        a, b = old.records.get(rid), new.records.get(rid)
        if a is None:
            out.append(Change("+", f"record {rid}", new=f"({b.type}, table {b.table})"))
        elif b is None:
            out.append(Change("-", f"record {rid}", old=f"({a.type}, table {a.table})"))
        else:
            out.extend(_record_changes(a, b))
    return out


def _type_changes(a: RecordType, b: RecordType) -> list[Change]:
    out = []
    for kind, da, db_ in (("parameter", a.parameters, b.parameters), ("input", a.inputs, b.inputs),
                          ("output", a.outputs, b.outputs)):
        for n in sorted(da.keys() | db_.keys()):
            x, y = da.get(n), db_.get(n)
            if x is None:
                out.append(Change("+", f"type {a.name} {kind} {n}"))
            elif y is None:
                out.append(Change("-", f"type {a.name} {kind} {n}"))
            else:
                fields = [f for f in ("kind", "dimension", "shape", "unit", "feedthrough", "choices", "lower", "upper",
                                      "integer") if hasattr(x, f) and getattr(x, f) != getattr(y, f)]
                if hasattr(x, "default") and not _same(*(v if v is not None else np.nan for v in (x.default, y.default))):
                    fields.append("default")
                for f in fields:
                    out.append(Change("~", f"type {a.name} {kind} {n} {f}", str(getattr(x, f)), str(getattr(y, f))))
    for r in sorted(set(a.roles) ^ set(b.roles)):
        out.append(Change("+" if r in b.roles else "-", f"type {a.name} role {r}"))
    for r in sorted(set(a.role_specs) & set(b.role_specs)):
        x, y = a.role_specs[r], b.role_specs[r]
        for f in ("types", "most", "acyclic"):
            if getattr(x, f) != getattr(y, f):
                out.append(Change("~", f"type {a.name} role {r} {'max' if f == 'most' else f}", str(getattr(x, f)),
                                  str(getattr(y, f))))
    return out


def _record_changes(a: Record, b: Record) -> list[Change]:
    out = []
    if a.type != b.type:
        out.append(Change("~", f"record {a.id} type", a.type, b.type))
    if a.table != b.table:
        out.append(Change("~", f"record {a.id} table", a.table, b.table))
    for n in sorted(a.parameters.keys() | b.parameters.keys()):
        x, y = a.parameters.get(n), b.parameters.get(n)
        q = f"{a.id}.{n}"
        if x is None:
            out.append(Change("+", q, new=_value_text(y)))
        elif y is None:
            out.append(Change("-", q, old=_value_text(x)))
        else:
            if not _same(x.value, y.value):
                out.append(Change("~", q, _value_text(x), _value_text(y)))
            if (x.expr or "") != (y.expr or ""):
                out.append(Change("~", f"{q} expr", x.expr or "none", y.expr or "none"))
            if _uncertainty_text(x) != _uncertainty_text(y):
                out.append(Change("~", f"{q} uncertainty", _uncertainty_text(x), _uncertainty_text(y)))
            if (x.lower, x.upper) != (y.lower, y.upper):
                out.append(Change("~", f"{q} bounds", f"[{x.lower}, {x.upper}]", f"[{y.lower}, {y.upper}]"))
    la = {_link_text(lk) for lk in a.links}
    lb = {_link_text(lk) for lk in b.links}
    for t in sorted(la - lb):
        out.append(Change("-", f"{a.id} link", old=t))
    for t in sorted(lb - la):
        out.append(Change("+", f"{a.id} link", new=t))
    ja = {j.name: j for j in a.joints}
    jb = {j.name: j for j in b.joints}
    for n in sorted(ja.keys() | jb.keys()):
        x, y = ja.get(n), jb.get(n)
        if x is None or y is None:
            out.append(Change("+" if x is None else "-", f"{a.id} joint {n}", new=(y or x).kind))
        elif x.kind != y.kind or x.parameters != y.parameters or x.data.keys() != y.data.keys() or not all(
                _same(x.data[k], y.data[k]) for k in x.data):
            out.append(Change("~", f"{a.id} joint {n}", f"{x.kind} {' '.join(x.parameters)}",
                              f"{y.kind} {' '.join(y.parameters)} (edited)"))
    return out


def _link_text(link) -> str:
    if link.port is not None:
        return f"port {link.port} <- {link.to}"
    if link.parameter is not None:
        return f"parameter {link.parameter} <- {link.to}"
    return f"role {link.role} -> {link.to}"
