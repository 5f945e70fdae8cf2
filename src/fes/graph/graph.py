"""A simulation graph: blocks, the wires between their ports, and the engine's base step.

Signals are named ``block.port`` everywhere (in the XML, the logs, the results file and the plugin API).
A :class:`Graph` is built by :func:`fes.graph.assemble.assemble` from the database, or by hand in Python::

    g = Graph(base_step=0.01)
    g.add(step_block)
    g.add(lag_block)
    g.connect("step.y", "lag.u")

:meth:`Graph.check` finds every structural problem at once (unconnected or doubly connected inputs, unknown
ports, shape mismatches, sample times that are not multiples of the base step) before any step runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import AssemblyError, Location, ProblemList
from .block import Block


def split_signal(name: str) -> tuple[str, str]:
    """``"act_ail_li.position"`` -> ``("act_ail_li", "position")``."""
    block, sep, port = name.rpartition(".")
    if not sep or not block or not port:
        raise ValueError(f"signal name {name!r} is not of the form block.port")
    return block, port


@dataclass
class Graph:
    """Blocks by name (in insertion order), wires ``(dst, port) -> (src, port)``, and the base step (s)."""

    base_step: float
    blocks: dict[str, Block] = field(default_factory=dict)
    wires: dict[tuple[str, str], tuple[str, str]] = field(default_factory=dict)
    #: where each block and wire came from, for error messages (record locations in the database)
    locations: dict[str, Location] = field(default_factory=dict)
    #: where the base step was set (``scenario 'sc_x', FILE:LINE``), named where it is blamed, or ""
    base_step_origin: str = ""
    _duplicate_wires: list[tuple[tuple[str, str], tuple[str, str]]] = field(default_factory=list, repr=False)

    def __post_init__(self):
        if not self.base_step > 0:
            raise AssemblyError.single(f"base step must be positive, got {self.base_step!r} s")

    @property
    def n_runs(self) -> int:
        return next(iter(self.blocks.values())).n_runs if self.blocks else 0

    def add(self, block: Block, location: Location | None = None) -> Block:
        if block.name in self.blocks:
            raise AssemblyError.single(f"a block named {block.name!r} is already in the graph", location)
        self.blocks[block.name] = block
        if location is not None:
            self.locations[block.name] = location
        return block

    def connect(self, src: str, dst: str, location: Location | None = None) -> None:
        """Wire output ``src`` (``block.port``) to input ``dst`` (``block.port``)."""
        s, d = split_signal(src), split_signal(dst)
        if d in self.wires:
            self._duplicate_wires.append((d, s))
        else:
            self.wires[d] = s
        if location is not None:
            self.locations[dst] = location

    def consumers(self) -> dict[tuple[str, str], list[tuple[str, str]]]:
        """Output ``(block, port)`` -> the inputs it feeds."""
        out: dict[tuple[str, str], list[tuple[str, str]]] = {}
        for dst, src in self.wires.items():
            out.setdefault(src, []).append(dst)
        return out

    def _where(self, key: str) -> Location:
        return self.locations.get(key) or self.locations.get(key.split(".")[0]) or Location()

    def check(self) -> None:
        """Raise :class:`AssemblyError` listing every structural problem of the graph."""
        problems = ProblemList()
        n_runs = {b.n_runs for b in self.blocks.values()}
        if len(n_runs) > 1:
            problems.add(Location(), f"blocks disagree on the number of runs: {sorted(n_runs)}")
        for (dname, dport), src in self._duplicate_wires:
            first = self.wires[(dname, dport)]
            problems.add(
                self._where(f"{dname}.{dport}"),
                f"input {dname}.{dport} is connected twice: to {first[0]}.{first[1]} and to {src[0]}.{src[1]}",
                "wire",
            )
        for (dname, dport), (sname, sport) in self.wires.items():
            where = self._where(f"{dname}.{dport}")
            dst = self.blocks.get(dname)
            src = self.blocks.get(sname)
            if dst is None:
                problems.add(where, f"wire to unknown block {dname!r}", "wire")
                continue
            if dport not in dst.inputs:
                problems.add(
                    where,
                    f"block {dname!r} ({dst.type_name}) has no input {dport!r}; inputs: {_names(dst.inputs)}",
                    "port",
                )
                continue
            if src is None:
                problems.add(where, f"input {dname}.{dport} is linked to {sname}.{sport}, but no block "
                             f"{sname!r} is in the graph", "wire")
                continue
            if sport not in src.outputs:
                problems.add(
                    where,
                    f"input {dname}.{dport} is linked to {sname}.{sport}, but {sname!r} ({src.type_name}) has "
                    f"no output {sport!r}; outputs: {_names(src.outputs)}",
                    "port",
                )
                continue
            want, have = dst.inputs[dport].shape, src.outputs[sport].shape
            if want != have:
                problems.add(
                    where,
                    f"input {dname}.{dport} expects shape {_shape(want)} per run, but {sname}.{sport} gives "
                    f"{_shape(have)}",
                    "shape",
                )
        for name, block in self.blocks.items():
            for port in block.inputs:
                if (name, port) not in self.wires:
                    problems.add(self._where(name), f"input {name}.{port} is not connected", "unconnected")
            if block.sample_time is not None:
                ratio = block.sample_time / self.base_step
                if block.sample_time <= 0 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
                    problems.add(
                        self._where(name),
                        f"sample time {block.sample_time:g} s of {name!r} is not a positive integer multiple of "
                        f"the base step {self.base_step:g} s"
                        + (f" ({self.base_step_origin})" if self.base_step_origin else ""),
                        "rate",
                    )
        problems.raise_if_any(AssemblyError)

    def sample_period_steps(self, block: Block) -> int:
        """Base steps between sample hits of a block (1 for a held block without a sample time)."""
        if block.sample_time is None:
            return 1
        return max(1, int(round(block.sample_time / self.base_step)))


def _names(ports) -> str:
    return ", ".join(sorted(ports)) or "(none)"


def _shape(shape: tuple[int, ...]) -> str:
    return "scalar" if shape == () else "x".join(str(s) for s in shape)
