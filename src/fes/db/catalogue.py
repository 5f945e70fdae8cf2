"""Reading the catalogue of record types from ``<catalogue>`` elements.

A record type says which parameters its records hold (kind, dimension, shape, default, bounds, choices),
its input and output ports, and the roles of its links to whole records. The loader checks records
against it, so a database is checked without importing any simulation code.
"""

from __future__ import annotations

import difflib

import numpy as np
from lxml import etree

from ..errors import ProblemList
from .model import ParameterSpec, PortSpec, RecordType, RoleSpec
from .source import SourceFile
from .units import SI_UNIT, UNITS

#: the unit of a unit-agnostic port (a generic block's), which links to ports of any unit
ANY_UNIT = "any"
from .values import ValueSyntaxError, parse_array, parse_number, parse_shape


def local(element: etree._Element) -> str:
    return etree.QName(element).localname


def children(element: etree._Element, name: str | None = None):
    """Child elements (not comments), optionally only those named ``name``."""
    for c in element:
        if isinstance(c.tag, str) and (name is None or local(c) == name):
            yield c


def description(element: etree._Element) -> str:
    """The text of an element's ``<description>`` child, whitespace collapsed ('' if none)."""
    for c in children(element, "description"):
        return " ".join((c.text or "").split())
    return ""


def suggest(name: str, known, what: str = "") -> str:
    """'; did you mean X?' for a close match, or the list of known names when it is short."""
    known = sorted(known)
    close = difflib.get_close_matches(name, known, n=3, cutoff=0.6)
    if close:
        return "; did you mean " + " or ".join(repr(c) for c in close) + "?"
    if known and len(known) <= 12:
        return f"; {what or 'known'}: " + ", ".join(known)
    return ""


def shape_matches(shape: tuple[int | str, ...], actual: tuple[int, ...], sizes: dict[str, int]) -> str | None:
    """Check ``actual`` against a catalogue ``shape``, binding named sizes in ``sizes``; a message or None."""
    if len(shape) != len(actual):
        return f"expected {describe_shape(shape)}, got {describe_shape(actual)}"
    for want, got in zip(shape, actual):
        if isinstance(want, int):
            if want != got:
                return f"expected {describe_shape(shape)}, got {describe_shape(actual)}"
        elif want in sizes and sizes[want] != got:
            return f"size {want!r} is {sizes[want]} elsewhere in the record but {got} here (shape {describe_shape(shape)})"
        else:
            sizes[want] = got
    return None


def describe_shape(shape) -> str:
    if len(shape) == 0:
        return "a scalar"
    text = "x".join(str(s) for s in shape)
    return f"a vector of {text}" if len(shape) == 1 else f"a {text} matrix" if len(shape) == 2 else f"an array {text}"


def read_catalogue(src: SourceFile, catalogue: etree._Element, types: dict[str, RecordType], problems: ProblemList) -> None:
    """Add the types of one ``<catalogue>`` element to ``types``, reporting problems."""
    for t in children(catalogue, "type"):
        name = t.get("name")
        loc = src.location(t, "name")
        if name in types:
            problems.add(loc, f"record type {name!r} is declared twice (first at {types[name].location})", "duplicate")
            continue
        rt = RecordType(name=name, description=description(t), location=src.location(t))
        roles = []
        for c in children(t):
            kind = local(c)
            if kind == "parameter":
                spec = _parameter_spec(src, c, name, problems)
                if spec is not None:
                    rt.parameters[spec.name] = spec
            elif kind in ("input", "output"):
                unit = c.get("unit", "1")
                if unit != ANY_UNIT and not UNITS[unit].is_si:
                    problems.add(
                        src.location(c, "unit"),
                        f"port units are SI: write {SI_UNIT[UNITS[unit].dimension]!r}, not {unit!r}",
                        "unit",
                    )
                port = PortSpec(
                    name=c.get("name"),
                    shape=parse_shape(c.get("shape")),
                    unit=unit,
                    feedthrough=tuple((c.get("feedthrough") or "").split()),
                    description=description(c),
                    location=src.location(c),
                )
                (rt.inputs if kind == "input" else rt.outputs)[port.name] = port
            elif kind == "role":
                role = RoleSpec(name=c.get("name"), types=tuple((c.get("types") or "").split()),
                                most=int(c.get("max")) if c.get("max") is not None else None,
                                acyclic=_flag(c.get("acyclic")), description=description(c),
                                location=src.location(c))
                roles.append(role.name)
                rt.role_specs[role.name] = role
        rt.roles = tuple(roles)
        for out in rt.outputs.values():
            for f in out.feedthrough:
                if f not in rt.inputs and rt.input(f) is None:
                    problems.add(
                        out.location,
                        f"output {out.name!r} feeds through {f!r}, which is not an input of {name}"
                        + suggest(f, rt.inputs, "inputs"),
                        "port",
                    )
        types[name] = rt


def _flag(text: str | None) -> bool:
    """An ``xs:boolean`` attribute's value (absent: false)."""
    return text is not None and text.strip() in ("1", "true")


def fractions(value) -> np.ndarray:
    """The elements of ``value`` that are not whole numbers (what an integer parameter may not take)."""
    v = np.asarray(value, dtype=float).reshape(-1)
    return v[~(np.isfinite(v) & (v == np.round(v)))]


def whole(value) -> bool:
    """Whether every element of ``value`` is a whole number (an integer parameter's values)."""
    return fractions(value).size == 0


def _parameter_spec(src: SourceFile, e: etree._Element, type_name: str, problems: ProblemList) -> ParameterSpec | None:
    name = e.get("name")
    kind = e.get("kind", "real")
    default_text = e.get("default")
    ok = True

    def bad(attr: str | None, msg: str, offset: int = 0, code: str = "catalogue"):
        nonlocal ok
        ok = False
        problems.add(src.location(e, attr, offset), f"{type_name}.{name}: {msg}", code)

    spec = ParameterSpec(name=name, kind=kind, description=description(e), location=src.location(e))
    if kind in ("text", "names"):
        spec.dimension = "text"
        for attr in ("dimension", "shape", "min", "max", "integer"):
            if e.get(attr) is not None:
                bad(attr, f"{attr!r} applies to real parameters, not to a {kind} parameter")
        spec.choices = tuple((e.get("choices") or "").split())
        if default_text is not None:
            values = default_text.split() if kind == "names" else [default_text]
            for v in values:
                if spec.choices and v not in spec.choices:
                    bad("default", f"default {v!r} is not one of the choices: {', '.join(spec.choices)}")
            spec.default = default_text
        return spec if ok else None

    if e.get("choices") is not None:
        bad("choices", "choices apply to text parameters; a real parameter has min and max")
    spec.dimension = e.get("dimension", "dimensionless")
    spec.shape = parse_shape(e.get("shape"))
    spec.integer = _flag(e.get("integer"))
    if spec.integer and spec.dimension != "dimensionless":
        bad("integer", f"an integer parameter is dimensionless (a count, a flag or an index), not {spec.dimension}")
    for attr in ("min", "max"):
        if e.get(attr) is not None:
            try:
                setattr(spec, "lower" if attr == "min" else "upper", parse_number(e.get(attr)))
            except ValueSyntaxError as exc:  # the XSD's xs:double takes 1e309 (infinity); a bound may not
                bad(attr, f"{attr} is not a finite number: {exc.message}", exc.offset)
    if not ok:
        return None
    if spec.lower is not None and spec.upper is not None and not spec.lower < spec.upper:
        bad("min", f"min ({spec.lower:g}) must be less than max ({spec.upper:g})")
    if default_text is not None:
        try:
            value = parse_array(default_text)
        except ValueSyntaxError as exc:
            bad("default", f"default is not a number, vector or matrix: {exc.message}", exc.offset)
            return None
        # a single number fills a shaped parameter (default="0": a zero matrix of the record's sizes)
        msg = None if value.ndim == 0 else shape_matches(spec.shape, value.shape, {})
        if msg:
            bad("default", f"default has the wrong shape: {msg}")
        elif (spec.lower is not None and np.any(value < spec.lower)) or (spec.upper is not None and np.any(value > spec.upper)):
            bad("default", f"default {default_text} is outside [{spec.lower}, {spec.upper}]", code="bounds")
        elif spec.integer and not whole(value):
            bad("default", f"default {default_text} is not a whole number (the parameter is an integer)")
        spec.default = value
    return spec if ok else None


def fit_rank(value: np.ndarray, shape: tuple) -> np.ndarray:
    """A single number where the catalogue wants a one-element vector (shape ``1`` or a named size)."""
    if value.ndim == 0 and len(shape) == 1 and shape[0] in (1,) + tuple(s for s in shape if isinstance(s, str)):
        return value.reshape(1)
    return value

