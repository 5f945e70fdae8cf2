"""The in-memory form of the FES database (FESDB): tables of records holding parameters, uncertainties, links.

This module is the contract between the loader (:mod:`fes.db.loader`) and everything downstream. It knows
nothing of blocks or simulation: a :class:`Database` is data, with every value already converted to SI.

Vocabulary
----------
record
    One thing in the benchmark (an actuator, the aircraft, a fault, a scenario), with a unique ``id`` across
    the whole database and a ``type`` that names its entry in the catalogue.
parameter
    A named value: a real scalar, vector or matrix in SI units (``numpy`` array), or a text value. A parameter
    may be derived from others by an expression (``expr``); derived values follow sampled ones.
uncertainty
    A distribution attached to one parameter, or a :class:`JointUncertainty` over several (correlated or
    constrained: a mass-CG envelope, a table of cases).
link
    A reference from this record to another one: an input ``port`` bound to another record's output
    (``to="record.port"``), a ``parameter`` bound to another record's parameter (``to="record.param"``), or a
    whole record by ``role`` (``to="record"``: a scenario's members, a fault's target).
catalogue
    The record types (:class:`RecordType`), described in the database itself, so that a record can be
    checked against its type without importing simulation code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from ..errors import Location

Value = np.ndarray | str
"""A parameter value: a float64 array in SI (shape () scalar, (n,) vector, (n, m) matrix), or text."""


@dataclass
class Uncertainty:
    """A distribution attached to one parameter.

    Attributes
    ----------
    distribution:
        ``uniform`` (low, high), ``normal`` (sigma, mean defaults to the nominal value),
        ``truncnormal`` (sigma, low, high, mean defaults to the nominal), ``lognormal`` (sigma of the
        logarithm, median defaults to the nominal), ``choice`` (values, optional weights).
    args:
        The distribution's arguments, converted to SI like the parameter's value.
    """

    distribution: str
    args: dict[str, np.ndarray]
    location: Location = field(default_factory=Location)


@dataclass
class JointUncertainty:
    """An uncertainty over several parameters of the database at once.

    Attributes
    ----------
    kind:
        ``table`` (one of a list of cases, each giving every parameter; optional weights),
        ``normal`` (multivariate normal about the nominals, from sigmas and a correlation matrix), or
        ``polygon`` (uniform over a convex or non-convex polygon in the plane of two parameters, such as a
        mass-CG envelope).
    parameters:
        Fully qualified names ``record.param`` of the parameters it sets.
    data:
        The kind's arrays, in SI: ``cases`` (n_cases, n_params) and ``weights`` for a table; ``sigma`` and
        ``correlation`` for normal; ``vertices`` (n_vertices, 2) for a polygon.
    """

    name: str
    kind: str
    parameters: tuple[str, ...]
    data: dict[str, np.ndarray]
    location: Location = field(default_factory=Location)


@dataclass
class Parameter:
    """A named value of a record, in SI, with its provenance.

    ``value`` is the nominal value (for a derived parameter, the expression evaluated on the nominals).
    ``unit`` is the unit the file wrote it in (kept for display); ``dimension`` the physical dimension
    (``angle``, ``length``, ...) from the unit vocabulary, or ``text``.
    """

    name: str
    value: Value
    unit: str = "1"
    dimension: str = "dimensionless"
    expr: str | None = None
    lower: float | None = None
    upper: float | None = None
    description: str = ""
    uncertainty: Uncertainty | None = None
    location: Location = field(default_factory=Location)
    #: where the value comes from: ``file`` (value or expr in the record), ``default`` (the catalogue's) or
    #: ``link`` (another record's parameter, see the record's links)
    origin: str = "file"

    @property
    def is_text(self) -> bool:
        return isinstance(self.value, str)

    @property
    def shape(self) -> tuple[int, ...]:
        return () if self.is_text else np.shape(self.value)


@dataclass
class Link:
    """A reference to another record.

    Exactly one of ``port``, ``parameter`` and ``role`` is set:

    - ``port``: this record's input port is fed by the signal ``to`` = ``record.port``;
    - ``parameter``: this record's parameter takes the value of ``to`` = ``record.param``;
    - ``role``: this record refers to the whole record ``to`` in the given role (``member``, ``target``,
      ``extends``, ...); a record may hold several links of the same role, kept in file order.
    """

    to: str
    port: str | None = None
    parameter: str | None = None
    role: str | None = None
    location: Location = field(default_factory=Location)

    @property
    def target_record(self) -> str:
        return self.to.split(".", 1)[0]

    @property
    def target_field(self) -> str | None:
        parts = self.to.split(".", 1)
        return parts[1] if len(parts) == 2 else None


@dataclass
class Record:
    """One record of a table: an id, a type, and its fields."""

    id: str
    type: str
    table: str
    parameters: dict[str, Parameter] = field(default_factory=dict)
    links: list[Link] = field(default_factory=list)
    description: str = ""
    location: Location = field(default_factory=Location)
    #: the record's joint uncertainties (also listed in :attr:`Database.joints`)
    joints: list[JointUncertainty] = field(default_factory=list)

    def __getitem__(self, name: str) -> Value:
        """The nominal SI value of parameter ``name``."""
        return self.parameters[name].value

    def get(self, name: str, default=None):
        p = self.parameters.get(name)
        return default if p is None else p.value

    def port_links(self) -> dict[str, Link]:
        return {link.port: link for link in self.links if link.port is not None}

    def role_links(self, role: str) -> list[Link]:
        return [link for link in self.links if link.role == role]

    def given_at(self, name: str) -> Location:
        """Where the record gives parameter ``name`` (its line), for a message that blames the value; the
        record's own line where it gives none (a catalogue default, or a record made in Python)."""
        p = self.parameters.get(name)
        return p.location if p is not None and p.origin != "default" and p.location.line else self.location


@dataclass
class Table:
    """A named table: the records of one kind in one file (a table may continue across files)."""

    name: str
    records: dict[str, Record] = field(default_factory=dict)
    location: Location = field(default_factory=Location)


@dataclass
class ParameterSpec:
    """A parameter of a record type in the catalogue.

    ``kind`` is ``real`` or ``text``. For ``real``: ``dimension`` (from the unit vocabulary) and ``shape``
    (a tuple whose items are ints or names such as ``"n"`` for sizes fixed by the record). ``default`` is in
    SI (``None``: the parameter is required). ``choices`` restricts a text parameter. ``lower`` and
    ``upper`` bound every record's value (SI; ``None``: unbounded). ``integer``: a count, a flag or an
    index, whose every value must be a whole number.
    """

    name: str
    kind: str = "real"
    dimension: str = "dimensionless"
    shape: tuple[int | str, ...] = ()
    default: Value | None = None
    choices: tuple[str, ...] = ()
    description: str = ""
    lower: float | None = None
    upper: float | None = None
    integer: bool = False
    location: Location = field(default_factory=Location)

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass
class RoleSpec:
    """A role in which a record of a type links to whole records.

    ``types`` lists the record types the linked record may have (a name ending in ``*`` stands for every type
    it begins: ``sensor.*``); empty: any. ``most`` is how many links of the role a record may hold (``None``:
    any number). With ``acyclic``, no chain of links of the role may lead back to where it started (a scenario
    that extends itself through others, a group that is its own member).
    """

    name: str
    types: tuple[str, ...] = ()
    most: int | None = None
    acyclic: bool = False
    description: str = ""
    location: Location = field(default_factory=Location)

    def admits(self, type_name: str) -> bool:
        """Whether a record of type ``type_name`` may be linked in this role."""
        return not self.types or any(type_name == t or (t.endswith("*") and type_name.startswith(t[:-1]))
                                     for t in self.types)


@dataclass
class PortSpec:
    """An input or output port of a record type.

    ``shape`` as for :class:`ParameterSpec` (``()`` is a scalar signal, array shape (n_runs,)).
    ``feedthrough`` (outputs only) names the inputs the output depends on directly, within the same step.
    """

    name: str
    shape: tuple[int | str, ...] = ()
    unit: str = "1"
    feedthrough: tuple[str, ...] = ()
    description: str = ""
    location: Location = field(default_factory=Location)

    def matches(self, name: str) -> bool:
        """Whether port ``name`` is this port, or a member of this numbered family (``in*``: ``in1``, ...)."""
        if self.name.endswith("*"):
            stem = self.name[:-1]
            return name.startswith(stem) and name[len(stem):].isdigit()
        return name == self.name


@dataclass
class RecordType:
    """A catalogue entry: what a record of this type must hold."""

    name: str
    description: str = ""
    parameters: dict[str, ParameterSpec] = field(default_factory=dict)
    inputs: dict[str, PortSpec] = field(default_factory=dict)
    outputs: dict[str, PortSpec] = field(default_factory=dict)
    roles: tuple[str, ...] = ()
    #: the roles' specifications, by name (the same names as ``roles``, in order)
    role_specs: dict[str, RoleSpec] = field(default_factory=dict)
    location: Location = field(default_factory=Location)

    def input(self, name: str) -> PortSpec | None:
        """The input port spec that ``name`` is (or belongs to, for a numbered family)."""
        return _find_port(self.inputs, name)

    def output(self, name: str) -> PortSpec | None:
        """The output port spec that ``name`` is (or belongs to, for a numbered family)."""
        return _find_port(self.outputs, name)


def _find_port(ports: dict[str, PortSpec], name: str) -> PortSpec | None:
    if name in ports:
        return ports[name]
    return next((p for p in ports.values() if p.matches(name)), None)


@dataclass
class SourceFile:
    """A data file of the database: its path, format version and revision, and a hash of its bytes."""

    path: str
    format_version: str
    revision: str
    sha256: str


@dataclass
class Database:
    """A loaded, validated database: records by id (unique across files), tables, and the catalogue."""

    files: list[SourceFile] = field(default_factory=list)
    tables: dict[str, Table] = field(default_factory=dict)
    records: dict[str, Record] = field(default_factory=dict)
    types: dict[str, RecordType] = field(default_factory=dict)
    joints: list[JointUncertainty] = field(default_factory=list)
    #: qualified names ``record.param`` of derived (expression) and linked parameters, in an order where
    #: each comes after everything it reads (for re-evaluation after sampling)
    derived_order: list[str] = field(default_factory=list)

    def __contains__(self, record_id: str) -> bool:
        return record_id in self.records

    def __getitem__(self, record_id: str) -> Record:
        return self.records[record_id]

    def __iter__(self) -> Iterator[Record]:
        return iter(self.records.values())

    def of_type(self, type_name: str) -> list[Record]:
        """Records whose type is ``type_name`` or starts with ``type_name + "."``."""
        return [r for r in self.records.values() if r.type == type_name or r.type.startswith(type_name + ".")]

    def value(self, qualified: str) -> Value:
        """The nominal SI value of ``record.param``."""
        record_id, name = qualified.split(".", 1)
        return self.records[record_id].parameters[name].value

    @property
    def content_hash(self) -> str:
        """A hash of the database content (the sorted file hashes), for provenance."""
        import hashlib

        h = hashlib.sha256()
        for f in sorted(self.files, key=lambda f: f.sha256):
            h.update(f.sha256.encode())
        return h.hexdigest()
