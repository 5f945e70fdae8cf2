"""The measurement and command bus: the list of signals an FDD design may read.

A bus record (type ``bus``, catalogue ``fesdb/catalogue/bus.xml``) lists signals by their ``record.port``
names, one column per signal across parallel parameters::

    <record id="bus_lateral" type="bus">
      <parameter name="signals"  value="sen_p.y  sen_r.y  fcl.ail_li_cmd  act_ail_li.surface"/>
      <parameter name="units"    value="rad/s    rad/s    rad             rad"/>
      <parameter name="sample_rate" value="100 100 100 100" unit="Hz"/>
      <parameter name="delay"    value="15 15 0 0" unit="ms"/>
      <parameter name="readable" value="1 1 1 0"/>
      <parameter name="conventions" value="right wing down positive; nose right positive; ; "/>
    </record>

The bus describes the signals as their producers (sensor models, control laws) deliver them: the sample rate
and the delay are properties of those models, stated here so that a design team knows them; FES does not add
them a second time. ``readable = 0`` marks a signal that exists in the simulation but that no design may read
(a true surface position without a sensor, a fault flag): a design declaring it is refused at assembly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from ..db.model import Record
from ..db.units import SI_UNIT, UNITS
from ..errors import AssemblyError, Location, ProblemList

BUS_TYPE = "bus"


def given_bus(bus: str | None, db) -> str | None:
    """A ``--bus`` the command line gave (None where it gave none), checked to name a bus record of ``db``."""
    from ..errors import UsageError

    if bus and (bus not in db or db[bus].type != BUS_TYPE):
        raise UsageError(f"--bus {bus}: no bus record {bus!r} in the database; buses: "
                         + (", ".join(r.id for r in db.of_type(BUS_TYPE) if r.type == BUS_TYPE) or "(none)"))
    return bus or None

_SIGNAL = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class BusSignal:
    """One signal of the bus.

    Attributes
    ----------
    name:
        ``record.port`` of the producing block's output.
    unit:
        SI unit of the signal (a unit symbol of the vocabulary).
    sample_rate:
        Rate at which the producer refreshes it (Hz); 0 where it varies continuously.
    delay:
        Transport delay between the physical quantity and the signal, as the producer models it (s).
    readable:
        Whether a design may read it.
    convention:
        Sign convention, free text ("" where none is stated).
    """

    name: str
    unit: str = "1"
    sample_rate: float = 0.0
    delay: float = 0.0
    readable: bool = True
    convention: str = ""


@dataclass(frozen=True)
class Bus:
    """A bus record read into signals, in the order it lists them."""

    id: str
    signals: tuple[BusSignal, ...]
    location: Location = Location()

    def __contains__(self, name: str) -> bool:
        return any(s.name == name for s in self.signals)

    def __getitem__(self, name: str) -> BusSignal:
        for s in self.signals:
            if s.name == name:
                return s
        raise KeyError(name)

    @property
    def names(self) -> list[str]:
        return [s.name for s in self.signals]

    @property
    def readable(self) -> list[str]:
        return [s.name for s in self.signals if s.readable]

    def where(self) -> str:
        """``bus 'ID' (file:line)`` for messages."""
        return f"bus {self.id!r}" + (f" ({self.location})" if self.location != Location() else "")

    def refusals(self, design: str, record: str, inputs: Iterable[str]) -> list[str]:
        """Why each of ``inputs`` may not be read by ``design`` (record ``record``); empty when all may."""
        out = []
        who = f"design {design!r} (record {record!r})"
        missing = [name for name in inputs if name not in self]
        if missing:  # (one message: the bus's list once, not once per signal)
            out.append(f"{who} reads {', '.join(map(repr, missing))}, which {'is' if len(missing) == 1 else 'are'} "
                       f"not on {self.where()}; readable signals: " + (", ".join(self.readable) or "(none)"))
        for name in inputs:
            if name in self and not self[name].readable:
                out.append(f"{who} reads {name!r}, which {self.where()} marks unreadable")
        return out

    @classmethod
    def from_signals(cls, bus_id: str, signals: Iterable[BusSignal | str]) -> Bus:
        """A bus built in Python (tests, notebooks): readable signals given by name or as :class:`BusSignal`."""
        sigs = tuple(s if isinstance(s, BusSignal) else BusSignal(s) for s in signals)
        return cls(bus_id, sigs)

    @classmethod
    def from_record(cls, record: Record) -> Bus:
        """Read and check a ``bus`` record; every problem is reported at once, at the record's location."""
        problems = ProblemList()
        where = record.location

        def bad(message: str) -> None:
            problems.add(where, f"bus {record.id!r}: {message}", "bus")

        if record.type != BUS_TYPE:
            bad(f"is a {record.type!r} record, not a bus")
            problems.raise_if_any(AssemblyError)
        names = _words(record.get("signals", ""))
        n = len(names)
        if n == 0:
            bad("lists no signals (parameter 'signals': record.port names separated by spaces)")
        for name in names:
            if not _SIGNAL.match(name):
                bad(f"signal {name!r} is not of the form record.port")
        dup = sorted({s for s in names if names.count(s) > 1})
        if dup:
            bad("lists " + ", ".join(repr(d) for d in dup) + " more than once")

        units = _words(record.get("units", ""))
        if not units:
            units = ["1"] * n
        elif len(units) != n:
            bad(f"'units' gives {len(units)} units for {n} signals")
        for u in units:
            if u not in UNITS:
                bad(f"unit {u!r} is not in the unit vocabulary")
            elif not UNITS[u].is_si:
                bad(f"unit {u!r}: signals are in SI, give {SI_UNIT[UNITS[u].dimension]!r}")

        def column(name: str, default: float) -> np.ndarray:
            v = record.get(name)
            if v is None:
                return np.full(n, default)
            if isinstance(v, str):
                bad(f"{name!r} must be numbers, one per signal")
                return np.full(n, default)
            a = np.asarray(v, dtype=float).reshape(-1)
            if a.size != n:
                bad(f"{name!r} gives {a.size} values for {n} signals")
                return np.full(n, default)
            return a

        rate = column("sample_rate", 0.0)
        delay = column("delay", 0.0)
        readable = column("readable", 1.0)
        if np.any(rate < 0) or np.any(delay < 0):
            bad("'sample_rate' and 'delay' must not be negative")
        if not np.all(np.isin(readable, (0.0, 1.0))):
            bad("'readable' must be 1 (readable) or 0 (not readable) for each signal")
        text = record.get("conventions", "") or ""
        conventions = [c.strip() for c in text.split(";")] if text.strip() else [""] * n
        if len(conventions) != n:
            bad(f"'conventions' gives {len(conventions)} entries (separated by ';') for {n} signals")
            conventions = [""] * n
        problems.raise_if_any(AssemblyError)
        return cls(record.id, tuple(
            BusSignal(names[i], units[i], float(rate[i]), float(delay[i]), bool(readable[i]), conventions[i])
            for i in range(n)
        ), record.location)


def check_against_graph(bus: Bus, graph) -> list[str]:
    """Problems between a bus and a simulation graph: signals that no block produces, or in another unit.

    The [SCENARIOS] bus and the assembled scenarios must agree; ``fes check-design`` runs this on the scenario
    it simulates.
    """
    out = []
    for s in bus.signals:
        block, _, port = s.name.rpartition(".")
        b = graph.blocks.get(block)
        if b is None or port not in b.outputs:
            out.append(f"{bus.where()} lists {s.name!r}, which no block of the graph outputs")
            continue
        have = b.outputs[port].unit
        if have not in (s.unit, "any"):  # "any": a unit-agnostic port of a generic block
            out.append(f"{bus.where()} gives {s.name!r} in {s.unit!r}, but the block outputs it in {have!r}")
    return out


def _words(v) -> list[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return v.split()
    return [str(x) for x in v]
