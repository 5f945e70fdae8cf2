"""Loading the FES database: files -> secure parse -> schema -> catalogue -> records -> links -> :class:`Database`.

:func:`load` reads one file, a folder (searched recursively for ``*.xml``) or the shipped database, checks
everything a schema cannot (types, units, shapes, bounds, uncertainties, expressions, links across files)
and either returns a :class:`~fes.db.model.Database` with every value in SI or raises
:class:`~fes.errors.DatabaseError` listing every problem found, each at ``file:line:column`` with the
element's path.

A file that fails the schema is reported and left out of the deeper checks; the ids and types it
declares still count as known, so that its neighbours are not blamed for links into it.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np
from lxml import etree

from ..errors import DatabaseError, Location, ProblemList
from . import distributions as dist
from .catalogue import (ANY_UNIT, children, describe_shape, description, fit_rank, local, read_catalogue, shape_matches,
                        fractions, suggest, whole)
from .expressions import ExpressionError, parse, same_dimension
from .model import Database, JointUncertainty, Link, Parameter, Record, RecordType, Table, Uncertainty
from .model import SourceFile as FileInfo
from .schema import schema_path, shipped_database_dir, validate
from .source import SourceFile, read_source
from .units import SI_UNIT, UNITS, units_of
from .values import ValueSyntaxError, parse_array, parse_list, parse_number

#: the record type whose port links may rewire a member's input (port="MEMBER.PORT")
REWIRING_TYPE = "scenario"

__all__ = ["load", "shipped_database_dir", "schema_path"]

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def load(paths: str | os.PathLike | Iterable[str | os.PathLike] | None = None) -> Database:
    """Load and check a database.

    Parameters
    ----------
    paths:
        A file, a folder (searched recursively for ``*.xml``), or a list of them; ``None`` loads the
        shipped database (:func:`shipped_database_dir`).

    Returns
    -------
    Database
        Records by id, tables, the catalogue and the joint uncertainties, values in SI.

    Raises
    ------
    DatabaseError
        With every problem found (``.problems``), not only the first.
    """
    if paths is None:
        paths = [shipped_database_dir()]
    elif isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    problems = ProblemList()
    files = _collect(list(paths), problems)

    sources: list[SourceFile] = []
    unchecked_ids: set[str] = set()
    unchecked_types: set[str] = set()
    lost_file = False
    for path in files:
        src, read_problems = read_source(path, str(path))
        problems.extend(read_problems)
        if src is None:
            lost_file = True
            continue
        schema_problems = validate(src)
        if schema_problems:
            problems.extend(schema_problems)
            unchecked_ids.update(e.get("id") for e in src.root.iter("{*}record") if e.get("id"))
            unchecked_types.update(e.get("name") for e in src.root.iter("{*}type") if e.get("name"))
            continue
        sources.append(src)

    builder = _Builder(problems, unchecked_ids, unchecked_types, lost_file)
    for src in sources:
        for c in children(src.root, "catalogue"):
            read_catalogue(src, c, builder.db.types, problems)
    for src in sources:
        builder.db.files.append(FileInfo(src.path, src.root.get("format"), src.root.get("revision"), src.sha256))
        for t in children(src.root, "table"):
            builder.table(src, t)
    builder.resolve()
    problems.raise_if_any(DatabaseError)
    return builder.db


def _collect(paths: list, problems: ProblemList) -> list[Path]:
    """The files to read, in a stable order, each once."""
    out: list[Path] = []
    seen: set[str] = set()

    def add(p: Path) -> None:
        key = os.path.realpath(p)
        if key not in seen:
            seen.add(key)
            out.append(p)

    if not paths:
        problems.add(Location("<arguments>"), "no database files given", "path")
    for raw in paths:
        p = Path(raw)
        try:
            if p.is_dir():
                found = []
                for folder, dirs, names in os.walk(p, onerror=lambda e: problems.add(
                        Location(str(e.filename or p)), f"cannot list the folder: {e.strerror}", "path")):
                    dirs.sort()
                    found += [Path(folder) / n for n in sorted(names) if n.endswith(".xml")]
                if not found:
                    problems.add(Location(str(p)), "no .xml files in this folder (searched recursively)", "path")
                for f in found:
                    add(f)
            elif p.exists():
                add(p)
            else:
                problems.add(Location(str(p)), "no such file or folder", "path")
        except OSError as exc:
            problems.add(Location(str(p)), f"cannot access: {exc.strerror or exc}", "path")
    return out


def _fmt(si: float, unit: str) -> str:
    """An SI value written in the file's unit, for messages."""
    x = float(UNITS[unit].from_si(si))
    return f"{x:g}" if unit == "1" else f"{x:g} {unit}"


def _article(dimension: str) -> str:
    return dimension.replace("_", " ")


class _Builder:
    """Builds the Database from schema-valid files, collecting problems."""

    def __init__(self, problems: ProblemList, unchecked_ids: set[str], unchecked_types: set[str], lost_file: bool):
        self.db = Database()
        self.problems = problems
        self.unchecked_ids = unchecked_ids
        self.unchecked_types = unchecked_types
        self.lost_file = lost_file  # a file could not be read at all: unknown names may live there
        self.unchecked_records: set[str] = set()  # records of unknown type: known ids, content unchecked
        self.sizes: dict[str, dict[str, int]] = {}  # record -> named sizes bound by its parameters
        self.exprs: dict[str, tuple[SourceFile, etree._Element]] = {}  # qualified derived param -> element
        self.good_links: set[int] = set()  # parameter links whose target exists and agrees
        self.failed: set[str] = set()  # record.param already reported: its dependents stay quiet
        self.said_no_catalogue = False  # an unknown type's message has said that no catalogue was loaded

    def add(self, location: Location, message: str, code: str = "invalid") -> None:
        self.problems.add(location, message, code)

    # -- tables and records -------------------------------------------------------------------------------
    def table(self, src: SourceFile, t: etree._Element) -> None:
        name = t.get("name")
        table = self.db.tables.get(name)
        if table is None:
            table = self.db.tables[name] = Table(name, location=src.location(t))
        for r in children(t, "record"):
            record = self.record(src, r, name)
            if record is not None:
                table.records[record.id] = record

    def record(self, src: SourceFile, r: etree._Element, table: str) -> Record | None:
        rid, type_name = r.get("id"), r.get("type")
        if rid in self.db.records or rid in self.unchecked_records:
            first = self.db.records[rid].location if rid in self.db.records else "another record"
            self.add(src.location(r, "id"), f"duplicate record id {rid!r} (first defined at {first})", "duplicate")
            return None
        rt = self.db.types.get(type_name)
        if rt is None:
            self.unchecked_records.add(rid)
            if type_name not in self.unchecked_types and not self.lost_file:
                if self.db.types:
                    hint = suggest(type_name, self.db.types, "known types")
                else:  # the files name types, but none of them is a catalogue: say where the types are, once
                    hint = "" if self.said_no_catalogue else (
                        ": no catalogue was loaded (the record types are in the database's catalogue/ folder: "
                        "give the database's folder, or its catalogue with the files)")
                    self.said_no_catalogue = True
                self.add(src.location(r, "type"), f"unknown record type {type_name!r}{hint}", "type")
            return None
        record = Record(rid, type_name, table, description=description(r), location=src.location(r))
        self.sizes[rid] = sizes = {}
        linked = {}
        for c in children(r, "link"):
            link = self.link(src, c, record, rt)
            if link is not None:
                record.links.append(link)
                if link.parameter is not None:
                    linked[link.parameter] = c
        for c in children(r, "parameter"):
            name = c.get("name")
            spec = rt.parameters.get(name)
            if spec is None:
                self.add(src.location(c, "name"), f"type {type_name} has no parameter {name!r}"
                         + suggest(name, rt.parameters, "its parameters"), "parameter")
                continue
            if name in linked:
                self.add(src.location(c, "name"), f"parameter {name!r} is given a value and also linked "
                         f"(line {src.location(linked[name]).line}); keep one", "link")
                continue
            p = self.parameter(src, c, record, rt, sizes)
            if p is not None:
                record.parameters[name] = p
            else:
                self.failed.add(f"{rid}.{name}")
        # catalogue defaults and linked parameters fill the rest
        given = {c.get("name") for c in children(r, "parameter")}
        for name, spec in rt.parameters.items():
            if name in record.parameters or name in given:
                continue
            if name in linked:
                record.parameters[name] = Parameter(name, np.array(np.nan) if spec.kind == "real" else "",
                                                    unit=SI_UNIT.get(spec.dimension, "1"), dimension=spec.dimension,
                                                    description=spec.description, origin="link",
                                                    lower=spec.lower, upper=spec.upper,
                                                    location=src.location(linked[name]))
            elif spec.default is None:
                self.add(record.location, f"record {rid!r} ({type_name}) lacks the required parameter {name!r}"
                         + (f" ({spec.description})" if spec.description else ""), "required")
            else:
                value = spec.default if isinstance(spec.default, str) else np.array(spec.default, dtype=float)
                if not isinstance(value, str) and spec.shape:
                    if value.ndim == 0:  # a number filling the shape, once the record fixes its sizes
                        unknown = [s for s in spec.shape if isinstance(s, str) and s not in sizes]
                        if unknown and any(f"{rid}.{q}" in self.failed and unknown[0] in rt.parameters[q].shape
                                           for q in given if q in rt.parameters and rt.parameters[q].shape):
                            continue  # (a parameter that would have fixed the size was refused, and said so)
                        if unknown:
                            self.add(record.location, f"{rid}.{name}: cannot size the default: size "
                                     f"{unknown[0]!r} is not fixed by the record's other parameters; give {name!r}",
                                     "shape")
                            continue
                        value = np.full(tuple(s if isinstance(s, int) else sizes[s] for s in spec.shape), float(value))
                    msg = shape_matches(spec.shape, value.shape, sizes)
                    if msg:
                        self.add(record.location, f"{rid}.{name}: the default: {msg}", "shape")
                record.parameters[name] = Parameter(name, value, unit=SI_UNIT.get(spec.dimension, "1"),
                                                    dimension=spec.dimension, description=spec.description,
                                                    lower=spec.lower, upper=spec.upper, origin="default",
                                                    location=spec.location)
        used: set[str] = set()
        for c in children(r, "joint"):
            joint = self.joint(src, c, record, used)
            if joint is not None:
                record.joints.append(joint)
                self.db.joints.append(joint)
        self.db.records[rid] = record
        return record

    def parameter(self, src: SourceFile, e: etree._Element, record: Record, rt: RecordType, sizes) -> Parameter | None:
        name = e.get("name")
        spec = rt.parameters[name]
        value_text, expr_text = e.get("value"), e.get("expr")
        where = f"{record.id}.{name}"
        if (value_text is None) == (expr_text is None):
            self.add(src.location(e), f"{where}: give exactly one of 'value' and 'expr'", "value")
            return None
        unc = next(children(e, "uncertainty"), None)
        if spec.kind in ("text", "names"):
            for attr in ("unit", "min", "max", "expr"):
                if e.get(attr) is not None:
                    self.add(src.location(e, attr), f"{where} is a {spec.kind} parameter: {attr!r} does not apply", "value")
                    return None
            if unc is not None:
                self.add(src.location(unc), f"{where} is a {spec.kind} parameter and cannot be uncertain", "uncertainty")
            items = value_text.split() if spec.kind == "names" else [value_text]
            if spec.kind == "names":
                for v in items:
                    if not _IDENTIFIER.fullmatch(v):
                        self.add(src.location(e, "value"), f"{where}: {v!r} is not a name", "value")
            for v in items:
                if spec.choices and v not in spec.choices:
                    self.add(src.location(e, "value"), f"{where}: {v!r} is not one of the choices: "
                             + ", ".join(spec.choices), "choice")
            return Parameter(name, value_text, unit="1", dimension=spec.kind, description=description(e) or spec.description,
                             location=src.location(e))

        unit = e.get("unit", "1")
        u = UNITS[unit]
        if u.dimension != spec.dimension:
            self.add(src.location(e, "unit" if e.get("unit") else None),
                     f"{where}: unit {unit!r} measures {_article(u.dimension)}, but {name!r} of {rt.name} is "
                     f"{_article(spec.dimension)} (units: {', '.join(units_of(spec.dimension))})", "unit")
            return None
        lower, upper = spec.lower, spec.upper
        for attr in ("min", "max"):
            if e.get(attr) is not None:
                try:
                    v = float(u.to_si(parse_number(e.get(attr))))
                except ValueSyntaxError as exc:  # xs:double takes 1e309 (infinity); a bound may not
                    self.add(src.location(e, attr, exc.offset), f"{where}: {attr} is not a finite number: {exc.message}",
                             "value")
                    return None
                if attr == "min":
                    lower = v if lower is None else max(lower, v)
                else:
                    upper = v if upper is None else min(upper, v)
        if lower is not None and upper is not None and not lower < upper:
            self.add(src.location(e, "min"), f"{where}: min must be less than max "
                     f"(with the catalogue's bounds: [{_fmt(lower, unit)}, {_fmt(upper, unit)}])", "bounds")
            return None
        p = Parameter(name, np.array(np.nan), unit=unit, dimension=spec.dimension, lower=lower, upper=upper,
                      description=description(e) or spec.description, location=src.location(e))
        if expr_text is not None:
            p.expr = expr_text
            if not u.is_si:
                self.add(src.location(e, "unit"), f"{where}: an expression is evaluated in SI, so its unit must be "
                         f"{SI_UNIT[spec.dimension]!r}, not {unit!r}", "unit")
            if unc is not None:
                self.add(src.location(unc), f"{where} is derived by an expression and cannot be uncertain; "
                         "give its operands uncertainties instead", "uncertainty")
            try:
                parse(expr_text)
            except ExpressionError as exc:
                self.add(src.location(e, "expr", exc.offset or 0), f"{where}: expression {expr_text!r}: {exc.message}", "expression")
                return None
            self.exprs[where] = (src, e)
            return p
        try:
            value = parse_array(value_text)
        except ValueSyntaxError as exc:
            self.add(src.location(e, "value", exc.offset), f"{where}: value is not a number, vector or matrix: {exc.message}", "value")
            return None
        value = fit_rank(value, spec.shape)
        msg = shape_matches(spec.shape, value.shape, sizes)
        if msg:
            self.add(src.location(e, "value"), f"{where}: wrong shape: {msg}", "shape")
            return None
        p.value = np.asarray(u.to_si(value), dtype=float)
        self.check_bounds(src.location(e, "value"), where, p.value, lower, upper, unit, "the value")
        if spec.integer:
            self.check_whole(src.location(e, "value"), where, p.value, "the value")
        if unc is not None:
            if p.value.ndim:
                self.add(src.location(unc), f"{where}: only a scalar parameter can be uncertain "
                         f"(this one is {describe_shape(p.value.shape)})", "uncertainty")
            else:
                p.uncertainty = self.uncertainty(src, unc, where, unit, float(p.value), lower, upper)
                if spec.integer and p.uncertainty is not None:
                    self.check_whole_draws(src, unc, where, p.uncertainty)
        return p

    def check_whole(self, loc: Location, where: str, value, what: str) -> bool:
        """Report ``value`` of an integer parameter unless it is whole."""
        bad = fractions(value)
        if not bad.size:
            return True
        self.add(loc, f"{where}: {what} ({bad[0]:g}) is not a whole number (the parameter is an integer: a count, "
                 "a flag or an index)", "value")
        return False

    def check_whole_draws(self, src, e, where: str, unc: Uncertainty) -> None:
        """Report an uncertainty of an integer parameter that can draw other values than whole numbers."""
        if unc.distribution != "choice":
            self.add(src.location(e, "distribution"), f"{where}: a {unc.distribution} uncertainty draws fractions, "
                     "but the parameter is an integer; give a choice of whole numbers", "uncertainty")
        else:
            self.check_whole(src.location(e, "values"), where, unc.args["values"], "a value of the choice")

    def check_bounds(self, loc: Location, where: str, value, lower, upper, unit: str, what: str) -> bool:
        v = np.asarray(value, dtype=float)
        if (lower is not None and np.any(v < lower)) or (upper is not None and np.any(v > upper)):
            lo = _fmt(lower, unit) if lower is not None else "-inf"
            hi = _fmt(upper, unit) if upper is not None else "inf"
            shown = _fmt(float(v), unit) if v.ndim == 0 else "some elements"
            self.add(loc, f"{where}: {what} ({shown}) is outside the bounds [{lo}, {hi}]", "bounds")
            return False
        return True

    def uncertainty(self, src, e, where, unit, nominal, lower, upper) -> Uncertainty | None:
        d = e.get("distribution")
        required, optional = dist.ARGUMENTS[d]
        names = ("low", "high", "sigma", "mean", "median", "values", "weights")
        given = {a: e.get(a) for a in names if e.get(a) is not None}
        ok = True
        for a in given:
            if a not in required + optional:
                self.add(src.location(e, a), f"{where}: argument {a!r} does not apply to a {d} distribution "
                         f"(it takes {', '.join(required + optional)})", "uncertainty")
                ok = False
        for a in required:
            if a not in given:
                self.add(src.location(e), f"{where}: a {d} distribution needs {a!r}", "uncertainty")
                ok = False
        if not ok:
            return None
        u = UNITS[unit]
        args: dict[str, np.ndarray] = {}
        for a, text in given.items():
            try:  # xs:double takes 1e309 (infinity)
                nums = np.array(parse_list(text)) if a in ("values", "weights") else np.array(parse_number(text))
            except ValueSyntaxError as exc:
                self.add(src.location(e, a, exc.offset), f"{where}: {a} is not finite: {exc.message}", "uncertainty")
                return None
            if a == "weights" or (a == "sigma" and d == "lognormal"):
                args[a] = nums
            elif a == "sigma":
                args[a] = np.asarray(u.scale_only(nums))
            else:
                args[a] = np.asarray(u.to_si(nums))
        if d in ("normal", "truncnormal"):
            args.setdefault("mean", np.array(nominal))
        if d == "lognormal":
            args.setdefault("median", np.array(nominal))

        def fmt(x):
            return _fmt(x, unit)

        found = dist.check(d, args, nominal, fmt)
        for msg, attr in found:
            self.add(src.location(e, attr), f"{where}: {d} uncertainty: {msg}", "uncertainty")
        if found:
            return None
        lo, hi = dist.support(d, args)
        if (lower is not None and lo < lower) or (upper is not None and hi > upper):
            lb = fmt(lower) if lower is not None else "-inf"
            ub = fmt(upper) if upper is not None else "inf"
            span = f"[{fmt(lo) if np.isfinite(lo) else '-inf'}, {fmt(hi) if np.isfinite(hi) else 'inf'}]"
            hint = " (use truncnormal for a bounded parameter)" if not (np.isfinite(lo) and np.isfinite(hi)) else ""
            self.add(src.location(e, "distribution"), f"{where}: the {d} support {span} goes outside the "
                     f"parameter's bounds [{lb}, {ub}]{hint}", "bounds")
            return None
        return Uncertainty(d, args, src.location(e))

    def link(self, src, e, record: Record, rt: RecordType) -> Link | None:
        kinds = [a for a in ("port", "parameter", "role") if e.get(a) is not None]
        if len(kinds) != 1:
            self.add(src.location(e), f"{record.id}: a link names exactly one of port, parameter and role "
                     f"({'none' if not kinds else ' and '.join(kinds)} given)", "link")
            return None
        kind = kinds[0]
        name = e.get(kind)
        if kind == "port" and "." in name:
            if rt.name != REWIRING_TYPE:
                self.add(src.location(e, "port"), f"{record.id}: only a {REWIRING_TYPE} may rewire another "
                         f"record's input ({name!r}); name one of this record's inputs", "port")
                return None
        elif kind == "port" and rt.input(name) is None:
            self.add(src.location(e, "port"), f"{record.id}: type {rt.name} has no input port {name!r}"
                     + suggest(name, rt.inputs, "its inputs"), "port")
            return None
        if kind == "parameter" and name not in rt.parameters:
            self.add(src.location(e, "parameter"), f"{record.id}: type {rt.name} has no parameter {name!r}"
                     + suggest(name, rt.parameters, "its parameters"), "parameter")
            return None
        if kind == "role" and name not in rt.roles:
            self.add(src.location(e, "role"), f"{record.id}: type {rt.name} has no role {name!r}"
                     + suggest(name, rt.roles, "its roles"), "role")
            return None
        return Link(to=e.get("to"), location=src.location(e, "to"), **{kind: name})

    def joint(self, src, e, record: Record, used: set[str]) -> JointUncertainty | None:
        name, kind = e.get("name"), e.get("kind")
        where = f"{record.id}.{name}"
        params = e.get("parameters").split()
        units = e.get("units").split()
        loc = src.location(e)
        ok = True

        def bad(msg, el=None, attr=None, code="joint"):
            nonlocal ok
            ok = False
            self.add(src.location(el if el is not None else e, attr), f"{where}: {kind} joint: {msg}", code)

        if name in self.db.types[record.type].parameters:
            bad(f"a joint may not be named like a parameter ({name!r})", attr="name")
        if len(units) != len(params):
            bad(f"{len(units)} units for {len(params)} parameters", attr="units")
            return None
        if len(set(params)) != len(params):
            bad("a parameter is listed twice", attr="parameters")
        nominal = []
        for p, unit in zip(params, units):
            par = record.parameters.get(p)
            if par is None or par.origin != "file" or par.expr is not None or par.is_text or par.shape != ():
                why = ("is not given in this record" if par is None or par.origin == "default" else
                       "is linked" if par.origin == "link" else "is derived by an expression" if par.expr else
                       "is text" if par.is_text else "is not a scalar")
                bad(f"parameter {p!r} {why}; a joint sets real scalar parameters whose nominal the record gives",
                    attr="parameters")
                continue
            if par.uncertainty is not None or any(c.get("name") == p for c in children(e.getparent(), "parameter")
                                                  if next(children(c, "uncertainty"), None) is not None):
                bad(f"parameter {p!r} has its own uncertainty; a joint takes its place", attr="parameters")
            if p in used:
                bad(f"parameter {p!r} is already set by another joint", attr="parameters")
            used.add(p)
            if UNITS[unit].dimension != par.dimension:
                bad(f"unit {unit!r} measures {_article(UNITS[unit].dimension)} but {p!r} is "
                    f"{_article(par.dimension)}", attr="units", code="unit")
            nominal.append(float(par.value))
        if not ok:
            return None
        n = len(params)
        rows = []
        for row in children(e, "row"):
            try:
                nums = parse_list(row.text)
            except ValueSyntaxError as exc:
                bad(f"a row is not a list of finite numbers: {exc.message}", el=row)
                continue
            if len(nums) != n:
                bad(f"a row has {len(nums)} numbers for {n} parameters", el=row)
                continue
            rows.append((row, np.array([UNITS[u].to_si(x) for u, x in zip(units, nums)], dtype=float)))
        sigma_el = next(children(e, "sigma"), None)
        corr_el = next(children(e, "correlation"), None)
        data: dict[str, np.ndarray] = {}
        bounds = [(record.parameters[p].lower, record.parameters[p].upper) for p in params]
        if kind in ("polygon", "table"):
            for el in (sigma_el, corr_el):
                if el is not None:
                    bad(f"<{local(el)}> applies to a normal joint", el=el)
            if kind == "polygon":
                if n != 2:
                    bad(f"a polygon is in the plane of two parameters, not {n}", attr="parameters")
                for row, _ in rows:
                    if row.get("weight") is not None:
                        bad("a polygon vertex has no weight", el=row, attr="weight")
                if not ok:
                    return None
                vertices = np.array([v for _, v in rows])
                try:
                    triangles = dist.triangulate(vertices)
                except ValueError as exc:
                    bad(str(exc))
                    return None
                if not dist.in_polygon(nominal, triangles):
                    bad(f"the nominal point ({', '.join(f'{p}={_fmt(x, u)}' for p, x, u in zip(params, nominal, units))})"
                        " is outside the polygon", code="support")
                data = {"vertices": vertices, "triangles": triangles}
            else:
                if not rows:
                    bad("a table needs at least one row")
                    return None
                weights = []
                for row, _ in rows:
                    try:
                        w = parse_number(row.get("weight", "1"))
                    except ValueSyntaxError as exc:
                        bad(f"a case's weight is not a finite number: {exc.message}", el=row, attr="weight")
                        continue
                    if not w > 0:
                        bad(f"a case's weight must be > 0, not {w:g}", el=row, attr="weight")
                    weights.append(w)
                cases = np.array([v for _, v in rows])
                if not np.any(np.all(np.isclose(cases, nominal, rtol=1e-9, atol=0.0), axis=1)):
                    bad("the nominal values are not one of the table's cases", code="support")
                data = {"cases": cases, "weights": np.array(weights)}
            points = data.get("vertices", data.get("cases"))
            if points is not None:
                for k, (p, (lo, hi)) in enumerate(zip(params, bounds)):
                    col = points[:, k]
                    if (lo is not None and col.min() < lo) or (hi is not None and col.max() > hi):
                        bad(f"{p!r} goes to [{_fmt(col.min(), units[k])}, {_fmt(col.max(), units[k])}], outside its "
                            f"bounds [{_fmt(lo, units[k]) if lo is not None else '-inf'}, "
                            f"{_fmt(hi, units[k]) if hi is not None else 'inf'}]", code="bounds")
        else:  # normal
            if rows:
                bad("rows apply to polygon and table joints", el=rows[0][0])
            if sigma_el is None:
                bad("a normal joint needs <sigma>")
                return None
            try:
                sig = np.array(parse_list(sigma_el.text))
            except ValueSyntaxError as exc:
                bad(f"sigmas are not finite numbers: {exc.message}", el=sigma_el)
                return None
            if sig.size != n:
                bad(f"{sig.size} sigmas for {n} parameters", el=sigma_el)
                return None
            if np.any(sig <= 0):
                bad("sigmas must be > 0", el=sigma_el, code="uncertainty")
            sig = np.array([UNITS[u].scale_only(s) for u, s in zip(units, sig)], dtype=float)
            corr = np.eye(n)
            if corr_el is not None:
                try:
                    corr = parse_array(corr_el.text or "")
                    corr = corr.reshape(1, 1) if corr.ndim == 0 else corr
                    if corr.shape != (n, n):
                        raise ValueError(f"the correlation matrix must be {n}x{n}, not {describe_shape(corr.shape)}")
                    factor = dist.correlation_factor(corr)
                except (ValueSyntaxError, ValueError) as exc:
                    bad(str(exc), el=corr_el)
                    return None
            else:
                factor = np.eye(n)
            if any(lo is not None or hi is not None for lo, hi in bounds):
                bad("a normal joint has unbounded support, but its parameters have bounds", code="bounds")
            data = {"mean": np.array(nominal), "sigma": sig, "correlation": corr, "factor": factor}
        specs = self.db.types[record.type].parameters
        for k, p in enumerate(params):
            if not specs[p].integer:
                continue
            if kind != "table":
                bad(f"a {kind} joint draws fractions, but {p!r} is an integer; give a table of whole numbers",
                    attr="kind", code="uncertainty")
            elif "cases" in data and not whole(data["cases"][:, k]):
                bad(f"{p!r} is an integer, but a case gives it a fraction", code="uncertainty")
        if not ok:
            return None
        return JointUncertainty(name, kind, tuple(f"{record.id}.{p}" for p in params), data, loc)

    # -- across records -----------------------------------------------------------------------------------
    def unknown_ok(self, record_id: str) -> bool:
        """Whether a missing record may be one we could not check (so its absence is not reported)."""
        return record_id in self.unchecked_ids or record_id in self.unchecked_records or self.lost_file

    def resolve(self) -> None:
        for record in self.db.records.values():
            rt = self.db.types[record.type]
            for link in record.links:
                self.resolve_link(record, rt, link)
            self.count_roles(record, rt)
        self.role_cycles()
        self.derive()

    def count_roles(self, record: Record, rt: RecordType) -> None:
        """Report the roles of ``record`` with more links than the catalogue allows."""
        for role in rt.role_specs.values():
            if role.most is None:
                continue
            links = record.role_links(role.name)
            if len(links) > role.most:
                self.add(links[role.most].location, f"{record.id}: {len(links)} links in the role {role.name!r}, "
                         f"but a {rt.name} takes at most {role.most}", "role")

    def role_cycles(self) -> None:
        """Report every chain of links of an acyclic role that leads back to where it started."""
        acyclic = {r.name for rt in self.db.types.values() for r in rt.role_specs.values() if r.acyclic}
        for name in sorted(acyclic):
            deps: dict[str, list[str]] = {}
            where: dict[str, Location] = {}
            for record in self.db.records.values():
                spec = self.db.types[record.type].role_specs.get(name)
                if spec is None or not spec.acyclic:
                    continue
                links = [lk for lk in record.role_links(name) if lk.to in self.db.records]
                if links:
                    deps[record.id] = [lk.to for lk in links]
                    where[record.id] = links[0].location
            for comp in _cycles(deps):
                first = min(comp, key=lambda q: (where[q].file, where[q].line, where[q].column))
                loop = _cycle_path(first, deps, set(comp))
                self.add(where[first], f"a cycle of {name!r} links: " + " -> ".join(loop), "cycle")

    def resolve_link(self, record: Record, rt: RecordType, link: Link) -> None:
        target_id, field_name = link.target_record, link.target_field
        target = self.db.records.get(target_id)
        what = f"{record.id}: link {link.port or link.parameter or link.role!r} to {link.to!r}"
        if target is None:
            if not self.unknown_ok(target_id):
                self.add(link.location, f"{what}: there is no record {target_id!r}"
                         + suggest(target_id, self.db.records, "records"), "dangling")
            return
        trt = self.db.types[target.type]
        if link.role is not None:
            if field_name is not None:
                self.add(link.location, f"{what}: a role link names a whole record ({target_id!r}), not a field", "link")
                return
            role = rt.role_specs[link.role]
            if not role.admits(target.type):
                self.add(link.location, f"{what}: {target_id!r} is {_article_type(target.type)}, but the role "
                         f"{link.role!r} of {rt.name} takes {_types_text(role.types)}", "role")
            return
        if link.port is not None:
            if field_name is None:
                if len(trt.outputs) != 1:
                    outs = ", ".join(trt.outputs) or "none"
                    self.add(link.location, f"{what}: ambiguous, {target_id!r} ({target.type}) has outputs {outs}; "
                             f"write {target_id}.PORT", "ambiguous")
                    return
                (only,) = trt.outputs
                if only.endswith("*"):
                    self.add(link.location, f"{what}: ambiguous, {target_id!r} has a family of outputs {only!r}", "ambiguous")
                    return
                field_name = only
                link.to = f"{target_id}.{only}"
            out = trt.output(field_name)
            if out is None:
                self.add(link.location, f"{what}: {target_id!r} ({target.type}) has no output port {field_name!r}"
                         + suggest(field_name, trt.outputs, "its outputs"), "port")
                return
            if "." in link.port:  # a scenario rewiring a member's input
                member_id, port = link.port.split(".", 1)
                member = self.db.records.get(member_id)
                if member is None:
                    if not self.unknown_ok(member_id):
                        self.add(link.location, f"{what}: there is no record {member_id!r} to rewire"
                                 + suggest(member_id, self.db.records, "records"), "dangling")
                    return
                mrt = self.db.types[member.type]
                inp = mrt.input(port)
                if inp is None:
                    self.add(link.location, f"{what}: {member_id!r} ({member.type}) has no input port {port!r}"
                             + suggest(port, mrt.inputs, "its inputs"), "port")
                    return
            else:
                inp = rt.input(link.port)
            if ANY_UNIT not in (inp.unit, out.unit) and inp.unit != out.unit:
                self.add(link.location, f"{what}: output {field_name!r} is in {out.unit!r}, input "
                         f"{link.port!r} in {inp.unit!r}", "unit")
            return
        # parameter link
        if field_name is None:
            self.add(link.location, f"{what}: a parameter link names RECORD.PARAM (here {target_id}.{link.parameter}?)",
                     "ambiguous")
            return
        tp = target.parameters.get(field_name)
        if tp is None:
            self.add(link.location, f"{what}: record {target_id!r} ({target.type}) has no parameter {field_name!r}"
                     + suggest(field_name, target.parameters, "its parameters"), "dangling")
            return
        spec = rt.parameters[link.parameter]
        mine = "text" if spec.kind != "real" else spec.dimension
        if tp.dimension != mine:
            self.add(link.location, f"{what}: {link.to} is {_article(tp.dimension)}, but {link.parameter!r} of "
                     f"{rt.name} is {_article(mine)}", "unit")
            return
        self.good_links.add(id(link))

    def derive(self) -> None:
        """Evaluate derived and linked parameters in dependency order; report cycles and failures."""
        deps: dict[str, list[str]] = {}
        where: dict[str, Location] = {}
        for record in self.db.records.values():
            for p in record.parameters.values():
                q = f"{record.id}.{p.name}"
                if p.expr is not None and q in self.exprs:
                    src, e = self.exprs[q]
                    names = []
                    ok = True
                    for n in parse(p.expr).names:
                        target = n if "." in n else f"{record.id}.{n}"
                        rid, pname = target.split(".", 1)
                        tr = self.db.records.get(rid)
                        if target in self.failed:
                            ok = False
                        elif tr is None or pname not in tr.parameters:
                            if tr is None and self.unknown_ok(rid):
                                ok = False
                                continue
                            known = tr.parameters if tr is not None else self.db.records
                            self.add(src.location(e, "expr", p.expr.find(n.split(".")[0])),
                                     f"{q}: expression {p.expr!r} reads {n!r}, which is not "
                                     + (f"a parameter of {rid!r}" if tr is not None else "a record's parameter")
                                     + suggest(pname if tr is not None else rid, known), "expression")
                            ok = False
                        elif tr.parameters[pname].is_text:
                            self.add(src.location(e, "expr"), f"{q}: expression reads {n!r}, a text parameter", "expression")
                            ok = False
                        else:
                            names.append(target)
                    if ok:
                        deps[q] = names
                        where[q] = src.location(e, "expr")
                    else:
                        self.failed.add(q)
                elif p.origin == "link":
                    link = next(lk for lk in record.links if lk.parameter == p.name)
                    if id(link) in self.good_links:
                        deps[q] = [link.to]
                        where[q] = link.location
                    else:
                        self.failed.add(q)
        # cycles: strongly connected components (Tarjan, iterative)
        cyclic = set()
        for comp in _cycles(deps):
            cyclic.update(comp)
            first = min(comp, key=lambda q: (where[q].file, where[q].line, where[q].column))
            loop = _cycle_path(first, deps, set(comp))
            self.add(where[first], "cycle of derived parameters: " + " -> ".join(loop), "cycle")
        order: list[str] = []
        state: dict[str, int] = {}
        failed: set[str] = set(cyclic) | self.failed

        def visit(q: str) -> None:  # iterative post-order DFS
            stack = [(q, iter(deps.get(q, ())))]
            state[q] = 1
            while stack:
                node, it = stack[-1]
                nxt = next(it, None)
                if nxt is None:
                    stack.pop()
                    state[node] = 2
                    order.append(node)
                elif nxt in deps and state.get(nxt, 0) == 0 and nxt not in cyclic:
                    state[nxt] = 1
                    stack.append((nxt, iter(deps[nxt])))

        for q in deps:
            if q not in cyclic and state.get(q, 0) == 0:
                visit(q)
        # the parameters the runs draw (an uncertainty, a joint), and those that follow them
        drawn = {f"{r.id}.{p.name}" for r in self.db.records.values() for p in r.parameters.values()
                 if p.uncertainty is not None} | {q for r in self.db.records.values() for j in r.joints
                                                  for q in j.parameters}
        for q in order:
            if q in failed or any(d in failed for d in deps[q]):
                failed.add(q)
                continue
            if not self.evaluate(q, deps[q], where[q]) or not self.whole_draws(q, deps[q], where[q], drawn):
                failed.add(q)
            if any(d in drawn for d in deps[q]):
                drawn.add(q)
        self.db.derived_order = [q for q in order if q not in failed]

    def whole_draws(self, q: str, deps: list[str], loc: Location, drawn: set[str]) -> bool:
        """Report an integer parameter that follows a drawn one whose draws need not be whole: derived from it
        by an expression, or linked to one that is not an integer itself."""
        rid, name = q.split(".", 1)
        record = self.db.records[rid]
        if not self.db.types[record.type].parameters[name].integer:
            return True
        for d in deps:
            if d not in drawn:
                continue
            src = self.db.records[d.split(".", 1)[0]]
            if record.parameters[name].origin == "link" and self.db.types[src.type].parameters[d.split(".", 1)[1]].integer:
                continue
            how = "is linked to" if record.parameters[name].origin == "link" else "is derived from"
            self.add(loc, f"{q}: the parameter is an integer, but it {how} {d}, which the runs draw, so its draws "
                     "could be fractions; link it to an integer parameter, or give it a choice of its own", "value")
            return False
        return True

    def evaluate(self, q: str, deps: list[str], loc: Location) -> bool:
        rid, name = q.split(".", 1)
        record = self.db.records[rid]
        p = record.parameters[name]
        spec = self.db.types[record.type].parameters[name]
        if p.origin == "link":
            tp = self.db.value(deps[0])
            if isinstance(tp, str):
                p.value = tp
                return True
            value = np.array(tp, dtype=float)
            what = f"the linked value of {deps[0]}"
        else:
            env, dims = {}, {}
            for n in parse(p.expr).names:
                target_id, target_name = (n if "." in n else f"{rid}.{n}").split(".", 1)
                target = self.db.records[target_id].parameters[target_name]
                env[n] = np.asarray(target.value, dtype=float)[None]
                dims[n] = target.dimension
            try:
                dimension = parse(p.expr).dimension(dims)
                # a dimensionless parameter (a source's value, a gain) takes a value of any dimension
                if dimension and spec.dimension != "dimensionless" and not same_dimension(dimension, spec.dimension):
                    self.add(loc, f"{q}: expression {p.expr!r} is {_article(dimension)}, but {name!r} of "
                             f"{record.type} is {_article(spec.dimension)}", "unit")
                    return False
                value = parse(p.expr).evaluate(env)[0]
            except ExpressionError as exc:
                self.add(loc, f"{q}: {exc.message}", "expression")
                return False
            what = f"expression {p.expr!r}"
        value = fit_rank(value, spec.shape)
        msg = shape_matches(spec.shape, value.shape, self.sizes.get(rid, {}))
        if msg:
            self.add(loc, f"{q}: {what} has the wrong shape: {msg}", "shape")
            return False
        p.value = value
        if not self.check_bounds(loc, q, value, p.lower, p.upper, SI_UNIT.get(p.dimension, "1"),
                                 f"{what} gives a value that"):
            return False
        return not spec.integer or self.check_whole(loc, q, value, f"{what} gives a value that")


def _article_type(type_name: str) -> str:
    return f"{'an' if type_name[0] in 'aeiou' else 'a'} {type_name}"


def _types_text(types: tuple[str, ...]) -> str:
    """The types a role takes, for a message: ``a scenario``, ``a sensor.* or an actuator.servo``."""
    return " or ".join(_article_type(t) for t in types)


def _cycles(deps: dict[str, list[str]]) -> list[list[str]]:
    """Strongly connected components with a cycle (more than one node, or a node reading itself)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on: set[str] = set()
    stack: list[str] = []
    out: list[list[str]] = []
    counter = 0
    for root in deps:
        if root in index:
            continue
        work = [(root, iter(deps.get(root, ())))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in deps:
                    continue
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on.add(nxt)
                    work.append((nxt, iter(deps.get(nxt, ()))))
                elif nxt in on:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                if len(comp) > 1 or node in deps.get(node, ()):
                    out.append(comp)
    return out


def _cycle_path(start: str, deps: dict[str, list[str]], comp: set[str]) -> list[str]:
    """One loop through ``start`` inside a component, as a list of names ending where it began."""
    path, seen = [start], {start}
    node = start
    while True:
        nxt = next((d for d in deps[node] if d in comp and (d == start or d not in seen)), None)
        if nxt is None:
            nxt = next(d for d in deps[node] if d in comp)
        path.append(nxt)
        if nxt == start or nxt in seen:
            return path
        seen.add(nxt)
        node = nxt
