"""The block API: what a block declares and computes, with the engine owning every state array.

A block is a system apart from its state (the Drake / Collimator idea). It declares

- named input and output :class:`Port` objects (shapes per run: ``()`` is a scalar signal held as an array of
  shape ``(n_runs,)``, ``(k,)`` a vector held as ``(n_runs, k)``);
- for each output, which inputs it reads directly in the same step (``feedthrough``), so the engine can order
  blocks port by port and find algebraic loops;
- ``n_states`` continuous states per run, integrated by the engine (RK4 at the base step);
- an optional ``sample_time`` at which :meth:`Block.update` advances its discrete state, an integer multiple
  of the base step.

and computes, for all runs of a batch at once (never a Python loop over runs):

``output(t, x, z, u)``
    the outputs from time ``t`` (s), continuous state ``x`` (n_runs, n_states), discrete state ``z`` (a dict
    of arrays with the run index first) and inputs ``u`` (dict port -> array);
``derivative(t, x, z, u)``
    dx/dt, shape (n_runs, n_states);
``update(t, x, z, u)``
    the next discrete state, at a sample hit; it returns a new dict and never mutates ``z`` in place.

Timing semantics
    A block with ``held = True`` is evaluated only at its sample hits (major steps) and its outputs are held
    (zero-order hold) through the RK4 stages and until its next hit. Non-smooth or stateful elements (rate
    limiter, delay, latch, switch, fault onset, samplers, control laws, FDD filters) are held blocks, so they
    never change inside an RK4 stage. Other blocks are evaluated at every stage where their inputs vary, where
    they have continuous states, or where they declare ``time_varying = True`` (a sine source).

Speed (optional)
    :meth:`Block.integrate` (a block's own compiled RK4 step), :meth:`Block.fusion_key` and :meth:`Block.fuse`
    (several instances computed as one :class:`FusedBlocks` call) and :meth:`Block.linear_form` (the block as
    an affine system, for a linear subsystem of :mod:`fes.graph.linear`) let the engine take faster paths
    with the same results.

Parameters reach a block as arrays with the run index first, shape ``(n_runs, *shape)``, even when they are
not uncertain (``params.is_uniform(name)`` tells a block it may take a faster path), and text parameters as
``str``.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field
from typing import Any, ClassVar, Hashable, Mapping, Sequence

import numpy as np

Signals = Mapping[str, np.ndarray]
State = dict[str, np.ndarray]


@dataclass(frozen=True)
class Port:
    """A named input or output. ``shape`` is per run: ``()`` scalar, ``(k,)`` vector, ``(k, m)`` matrix."""

    name: str
    shape: tuple[int, ...] = ()
    unit: str = "1"
    description: str = ""

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=int))


class Params(dict):
    """A block's parameters: name -> per-run array ``(n_runs, *shape)`` in SI, or ``str`` for text."""

    def is_uniform(self, name: str) -> bool:
        """True where every run has the same value (a nominal or non-uncertain parameter)."""
        v = self[name]
        if isinstance(v, str):
            return True
        v = np.asarray(v)
        return v.shape[0] <= 1 or bool(np.all(v == v[:1]))

    def scalar(self, name: str) -> np.ndarray:
        """A scalar parameter as a (n_runs,) array."""
        return np.asarray(self[name], dtype=float).reshape(-1)

    def first(self, name: str) -> np.ndarray:
        """The value of run 0 (for parameters that must not vary across runs, such as a matrix size)."""
        v = self[name]
        return v if isinstance(v, str) else np.asarray(v)[0]


def stream_id(name: str) -> int:
    """A stable 32-bit id for a random stream named after a block (and a purpose), e.g. ``sen_p.noise``.

    It depends only on the name, never on block order or the process, so a run's noise is the same in any
    batch and on any worker.
    """
    return zlib.crc32(name.encode("utf-8"))


class RunStreams:
    """Per-run random generators for one named stream of a batch.

    Run ``i`` of the campaign (global index ``run_indices[j]``) draws from
    ``Generator(PCG64(SeedSequence(seed, spawn_key=(i, stream_id(name)))))``, so its numbers do not depend
    on the batch it sits in. Draw many steps at a time (:class:`NoiseBuffer`), never one call per step.

    Where the compiled kernels are in use, the draws come from :mod:`fes.kernels.random` (numpy's PCG64 and
    ziggurat re-implemented: the same numbers bit for bit, for all runs in one loop); elsewhere from numpy's
    generators themselves. :attr:`generators` hands each run's numpy Generator out at its current state.
    """

    def __init__(self, seed: int, run_indices: np.ndarray, name: str):
        sid = stream_id(name)
        self.name = name
        self._generators = None
        self._states = None
        from .. import kernels

        if kernels.enabled():
            from ..kernels import random as kr

            if kr.check():  # the generators' states seeded for all runs at once, numpy's bits
                self._states = kr.seeded_states(seed, run_indices, sid)
        if self._states is None:
            seqs = (np.random.SeedSequence(seed, spawn_key=(int(i), sid)) for i in run_indices)
            self._generators = [np.random.Generator(np.random.PCG64(sq)) for sq in seqs]

    @property
    def generators(self) -> list[np.random.Generator]:
        """Each run's numpy Generator, at the state the draws so far left it (from then on this object draws
        through them too)."""
        if self._generators is None:
            from ..kernels.random import bit_generator_at

            self._generators = [np.random.Generator(bit_generator_at(w)) for w in self._states]
            self._states = None
        return self._generators

    def _steps(self, kind: str, steps: int, shape: tuple[int, ...]) -> np.ndarray:
        """(steps, n_runs, *shape): each run's next ``steps * prod(shape)`` numbers, in its own order."""
        n = len(self._states) if self._states is not None else len(self._generators)
        size = int(np.prod(shape, dtype=int))
        if self._states is not None:
            from ..kernels import random as kr

            out = np.empty((steps, n, size))
            (kr.normals if kind == "normal" else kr.uniforms)(self._states, out)
            return out.reshape(steps, n, *shape)
        runwise = np.empty((n, steps, *shape))
        rows = runwise.reshape(n, steps * size)
        for g, row in zip(self._generators, rows):  # each run's draws straight into its row: no stacking copy
            if kind == "normal":
                g.standard_normal(out=row)
            else:
                g.random(out=row)
        return np.ascontiguousarray(np.moveaxis(runwise, 1, 0))

    def standard_normal(self, shape: tuple[int, ...]) -> np.ndarray:
        """Array (n_runs, *shape) of independent N(0, 1) draws, one generator per run."""
        return self._runwise("normal", tuple(shape))

    def uniform(self, shape: tuple[int, ...]) -> np.ndarray:
        """Array (n_runs, *shape) of independent U[0, 1) draws."""
        return self._runwise("uniform", tuple(shape))

    def standard_normal_steps(self, steps: int, shape: tuple[int, ...] = ()) -> np.ndarray:
        """(steps, n_runs, *shape) N(0, 1): the numbers of ``standard_normal((steps, *shape))``, time first."""
        return self._steps("normal", int(steps), tuple(shape))

    def uniform_steps(self, steps: int, shape: tuple[int, ...] = ()) -> np.ndarray:
        """(steps, n_runs, *shape) U[0, 1): the numbers of ``uniform((steps, *shape))``, time first."""
        return self._steps("uniform", int(steps), tuple(shape))

    def _runwise(self, kind: str, shape: tuple[int, ...]) -> np.ndarray:
        if self._states is not None and shape:
            return np.ascontiguousarray(np.moveaxis(self._steps(kind, shape[0], shape[1:]), 0, 1))
        if self._states is not None:  # one number per run
            return self._steps(kind, 1, ())[0]
        n = len(self._generators)
        out = np.empty((n, *shape))
        rows = out.reshape(n, int(np.prod(shape, dtype=int)))
        for g, row in zip(self._generators, rows):
            if kind == "normal":
                g.standard_normal(out=row)
            else:
                g.random(out=row)
        return out


class NoiseBuffer:
    """White noise for a held block: one (n_runs, *shape) draw per call of :meth:`next`, refilled in blocks.

    The sequence a run sees is a fixed function of (seed, run index, stream name, step), whatever the block
    length or batch.
    """

    def __init__(self, streams: RunStreams, shape: tuple[int, ...], block_steps: int = 512, kind: str = "normal"):
        self.streams = streams
        self.shape = tuple(shape)
        self.block_steps = int(block_steps)
        self.kind = kind
        self._buf = None
        self._i = 0

    def next(self) -> np.ndarray:
        if self._buf is None or self._i >= self.block_steps:
            draw = self.streams.standard_normal_steps if self.kind == "normal" else self.streams.uniform_steps
            self._buf = draw(self.block_steps, self.shape)  # (steps, n_runs, *shape), each run in step order
            self._i = 0
        out = self._buf[self._i]
        self._i += 1
        return out


@dataclass
class BlockContext:
    """What the engine tells a block about the batch it runs in.

    Attributes
    ----------
    name:
        The block's stable name (its record id), used for signal names ``name.port`` and random streams.
    n_runs:
        Runs in this batch.
    base_step:
        The engine's fixed base step (s).
    seed:
        The campaign seed.
    run_indices:
        Global index of each run of the batch in its campaign, shape (n_runs,), int64.
    operating_point:
        Steady values of signals ``record.port`` at the initial trim (per-run arrays), where known; a block
        uses those of its own ports to start in equilibrium.
    attachments:
        Records attached to this block (see :mod:`fes.graph.assemble`).
    linked:
        Records this block's record links to by role, as role -> list of Attachment.
    noise:
        False for a batch of nominal runs (no uncertainty, no noise): noise sources output zeros.
    quiet:
        The runs of a noisy batch that have no noise (its nominal run, (n_runs,) bool), or None: each block
        with noise gives those runs exactly what it gives a nominal run alone.
    """

    name: str
    n_runs: int
    base_step: float
    seed: int = 0
    run_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    operating_point: Mapping[str, np.ndarray] = field(default_factory=dict)
    #: records attached to this block by a ``target`` link (faults on an actuator), as
    #: :class:`fes.graph.assemble.Attachment` objects with their per-run parameters
    attachments: list = field(default_factory=list)
    #: records this block's record links to by role (role -> list of Attachment: record and per-run params),
    #: e.g. the bus record a design reads from
    linked: dict = field(default_factory=dict)
    #: False for a nominal run: noise sources and sensor noise output zeros
    noise: bool = True
    #: the runs without noise in a noisy batch (its nominal run), or None
    quiet: np.ndarray | None = None
    #: where the block's record is (file, line): relative file paths in the record are taken from its folder
    location: Any = None
    #: where the base step was set, for messages that blame it (``scenario 'sc_x', fesdb/scenarios.xml:89:7``),
    #: or ""
    base_step_origin: str = ""

    def streams(self, purpose: str) -> RunStreams:
        """Per-run random generators for the stream ``<block name>.<purpose>``."""
        return RunStreams(self.seed, self.run_indices, f"{self.name}.{purpose}")

    def op(self, port: str, default=None):
        """The operating-point value of this block's port ``port`` (``name.port``), or ``default``."""
        return self.operating_point.get(f"{self.name}.{port}", default)


def _own(cls) -> bool:
    return cls.__module__ == "fes" or cls.__module__.startswith("fes.")


def honours_quiet(block) -> bool:
    """Whether a batch may hold a nominal run among noisy ones with this block in it (:attr:`Block.quiet_runs`):
    else the nominal run is simulated alone."""
    q = getattr(block, "quiet_runs", None)
    return _own(type(block)) if q is None else bool(q)


class Block:
    """Base class of every block. Subclasses set the class attribute ``type_name`` (the catalogue type)."""

    type_name: ClassVar[str] = ""

    #: continuous states per run
    n_states: int = 0
    #: period (s) of :meth:`update`; ``None`` for no discrete update
    sample_time: float | None = None
    #: outputs evaluated only at sample hits and held (zero-order hold) in between
    held: bool = False
    #: outputs depend on time directly (a sine source), so a block that is not held is re-evaluated in stages
    time_varying: bool = False
    #: unit of ports declared without one; ``"any"`` for the unit-agnostic ports of generic blocks
    default_unit: ClassVar[str] = "1"
    #: also implements records of the catalogue's subtypes ``type_name.*`` (an FDD design's own record type)
    covers_subtypes: ClassVar[bool] = False
    #: gives the quiet runs of a noisy batch (:attr:`BlockContext.quiet`, its nominal run) exactly what they
    #: would get alone: True for a block that draws no noise or honours ``quiet``; None (the default) means
    #: True for FES's own blocks and False for others (a plugin's block that draws noise knows only
    #: ``BlockContext.noise``), see :func:`honours_quiet`
    quiet_runs: ClassVar[bool | None] = None

    def __init__(self, params: Params, ctx: BlockContext):
        self.params = params
        self.ctx = ctx
        self.name = ctx.name
        self.n_runs = ctx.n_runs
        self.inputs: dict[str, Port] = {}
        self.outputs: dict[str, Port] = {}
        #: output port -> input ports it reads in the same step
        self.feedthrough: dict[str, tuple[str, ...]] = {}

    # -- declarations -------------------------------------------------------------------------------------
    def add_input(self, name: str, shape: tuple[int, ...] = (), unit: str | None = None, description: str = "") -> None:
        self.inputs[name] = Port(name, tuple(shape), unit or self.default_unit, description)

    def add_output(
        self,
        name: str,
        shape: tuple[int, ...] = (),
        unit: str | None = None,
        feedthrough: tuple[str, ...] | list[str] = (),
        description: str = "",
    ) -> None:
        self.outputs[name] = Port(name, tuple(shape), unit or self.default_unit, description)
        self.feedthrough[name] = tuple(feedthrough)

    # -- state ----------------------------------------------------------------------------------------------
    def initial_state(self) -> np.ndarray:
        """Continuous state at t = 0, shape (n_runs, n_states)."""
        return np.zeros((self.n_runs, self.n_states))

    def initial_discrete(self) -> State:
        """Discrete state at t = 0: a dict of arrays with the run index first."""
        return {}

    # -- computation ----------------------------------------------------------------------------------------
    def output(self, t: float, x: np.ndarray, z: State, u: Signals) -> dict[str, np.ndarray]:
        return {}

    def derivative(self, t: float, x: np.ndarray, z: State, u: Signals) -> np.ndarray:
        return np.zeros((self.n_runs, self.n_states))

    def update(self, t: float, x: np.ndarray, z: State, u: Signals) -> State:
        return z

    def integrate(self, t: float, h: float, x: np.ndarray, z: State, u: Signals) -> np.ndarray | None:
        """Optional: the state at ``t + h`` by one classic RK4 step of :meth:`derivative` with ``u`` held.

        The engine calls it (instead of its own RK4 over this block's columns) only where none of the
        block's inputs and outputs vary inside the step, so the result must equal, element by element, what
        the engine's RK4 computes: ``x + h/6 (k1 + 2 (k2 + k3) + k4)`` with stages ``x + h/2 k1``,
        ``x + h/2 k2``, ``x + h k3``. A block with a fused, compiled step (RCAM) overrides it; ``None`` (the
        default) leaves the step to the engine. The array returned must be new (not ``x``, not a buffer the
        block writes again): where the block's columns are the whole state, the engine keeps it as its state.
        """
        return None

    def select_outputs(self, ports: set[str] | None) -> None:
        """Optional: compute only the output ports in ``ports`` from now on, or all of them for None.

        Before a run the engine passes the ports someone reads (wired to an input, logged, or declared by every
        observer, :data:`fes.graph.engine.Observer`). A block whose outputs cost different amounts (RCAM's air
        data) may then leave the others out of what :meth:`output` returns; the default computes them all.
        """

    # -- fusion -------------------------------------------------------------------------------------------
    def fusion_key(self) -> Hashable | None:
        """Optional: a key under which this block may be computed together with others (see :meth:`fuse`).

        Held blocks without continuous states whose classes share one :meth:`fuse`, with the same sample
        period and equal keys, are candidates for one fused call; the scheduler fuses them where one call at
        one point of the order serves every member's inputs and outputs (otherwise each is called alone).
        ``None`` (the default) keeps the block on its own.
        """
        return None

    @classmethod
    def fuse(cls, members: Sequence[Block]) -> FusedBlocks:
        """Several instances (equal :meth:`fusion_key`) as one :class:`FusedBlocks`; a class that returns a key
        from :meth:`fusion_key` overrides this."""
        raise NotImplementedError(f"{cls.__name__} gives a fusion key but does not implement fuse()")

    def linear_form(self) -> LinearForm | None:
        """Optional: the block as an affine time-invariant system (see :class:`LinearForm`), or ``None``.

        A block that gives one (the first-order lag, the state space, a gain, a mux) may be integrated with
        its neighbours as one linear subsystem (:mod:`fes.graph.linear`): where every signal that varies in
        the RK4 stages comes from such blocks, the engine advances their states together by the RK4 map of
        the composite system, with no stage passes.
        """
        return None

    def wiring(self) -> dict[str, str]:
        """Sources of inputs the block wires itself: input port -> ``record.port``.

        For blocks whose inputs follow from their parameters rather than from links in their record (an FDD
        design reading the bus signals it declares). The assembly adds these wires; an input wired both
        here and by a record link is an error.
        """
        return {}

    # -- information ----------------------------------------------------------------------------------------
    def describe(self) -> dict[str, Any]:
        """Size figures (for the cost figure of merit and the conformance check)."""
        return {
            "type": self.type_name,
            "states": self.n_states,
            "inputs": {k: list(p.shape) for k, p in self.inputs.items()},
            "outputs": {k: list(p.shape) for k, p in self.outputs.items()},
            "sample_time": self.sample_time,
        }

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} ({self.type_name})>"


@dataclass(frozen=True)
class LinearForm:
    """A block's dynamics and outputs as an affine time-invariant system, per run::

        dx/dt = A x + B u + f,    y = C x + D u + g

    with ``u`` the block's inputs and ``y`` its outputs, each concatenated in port order (a vector port
    flattened). Arrays carry a leading run axis of 1 (shared by every run) or n_runs: ``A`` (R, n, n), ``B``
    (R, n, m), ``C`` (R, p, n), ``D`` (R, p, m), ``f`` (R, n), ``g`` (R, p). ``D`` must be zero in the columns of
    inputs that no output reads directly (the block's feedthrough).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    f: np.ndarray
    g: np.ndarray

    @classmethod
    def static(cls, D: np.ndarray, g: np.ndarray | None = None) -> LinearForm:
        """A memoryless block ``y = D u (+ g)``."""
        D = np.asarray(D, dtype=float)
        R, p, m = D.shape
        return cls(np.zeros((R, 0, 0)), np.zeros((R, 0, m)), np.zeros((R, p, 0)), D, np.zeros((R, 0)),
                   np.zeros((R, p)) if g is None else np.asarray(g, dtype=float))


class FusedBlocks:
    """Several held blocks of one class and sample period, computed for all their runs in one call.

    The engine calls a fused group in place of its members, at one point of the schedule where every
    member's inputs are ready: :meth:`output` at its sample hits, and :meth:`update` after the pass, as it
    would call each member. The members' discrete states live in the group's own state (stacked arrays,
    the member index first), which the engine owns like a block's. The results must be bit for bit those of
    the members called one by one (``tests/test_perf_fusion.py`` holds the shipped groups to it).

    Attributes
    ----------
    members:
        The member blocks, in the order of the lists below.
    """

    def __init__(self, members: Sequence[Block]):
        self.members = list(members)
        self.sample_time = self.members[0].sample_time
        self.n_runs = self.members[0].n_runs

    def initial_discrete(self) -> State:
        """The group's discrete state at t = 0."""
        return {}

    def output(self, t: float, z: State, u: Sequence[Signals]) -> list[dict[str, np.ndarray]]:
        """Every member's outputs (a dict per member) from the group's state and the members' inputs."""
        raise NotImplementedError

    def update(self, t: float, z: State, u: Sequence[Signals]) -> State:
        """The group's next discrete state, at a sample hit (a new dict; ``z`` is not mutated)."""
        return z

    #: A group that names the ports here (the same for every member) is called by the engine with flat lists,
    #: which spares the dicts a call per member: :meth:`output_flat` and :meth:`update_flat` take the input
    #: arrays (a sequence: the engine gives a tuple) member by member, ``input_ports`` in order within a
    #: member, and :meth:`output_flat` gives the output arrays in the same way, ``output_ports`` in order.
    #: Empty: the dict-per-member methods above.
    input_ports: tuple[str, ...] = ()
    output_ports: tuple[str, ...] = ()

    def output_flat(self, t: float, z: State, u: Sequence[np.ndarray]) -> Sequence[np.ndarray]:
        """:meth:`output` with flat lists (see :attr:`input_ports`)."""
        raise NotImplementedError

    def update_flat(self, t: float, z: State, u: Sequence[np.ndarray]) -> State:
        """:meth:`update` with the inputs as a flat list (see :attr:`input_ports`)."""
        return z

    def __repr__(self) -> str:
        return f"<{type(self).__name__} of {len(self.members)}: {', '.join(b.name for b in self.members)}>"


# -- registry ---------------------------------------------------------------------------------------------

_REGISTRY: dict[str, type[Block]] = {}
_ENTRY_POINTS_LOADED = False


def register_block(cls: type[Block]) -> type[Block]:
    """Class decorator: make ``cls`` the implementation of records of type ``cls.type_name``."""
    if not cls.type_name:
        raise TypeError(f"{cls.__name__} has no type_name")
    existing = _REGISTRY.get(cls.type_name)
    if existing is not None and existing is not cls:
        raise TypeError(f"record type {cls.type_name!r} is already implemented by "
                        f"{existing.__module__}.{existing.__qualname__}; give {cls.__qualname__} a type of its own")
    _REGISTRY[cls.type_name] = cls
    return cls


def _load_builtin_and_plugins() -> None:
    global _ENTRY_POINTS_LOADED
    if _ENTRY_POINTS_LOADED:
        return
    _ENTRY_POINTS_LOADED = True
    import importlib
    from importlib.metadata import entry_points

    for module in BUILTIN_BLOCK_MODULES:
        importlib.import_module(module)
    for ep in entry_points(group="fes.blocks"):
        ep.load()


#: modules whose import registers the shipped blocks (each later issue adds its own)
BUILTIN_BLOCK_MODULES: list[str] = [
    "fes.blocks.sources",
    "fes.blocks.noise",
    "fes.blocks.math",
    "fes.blocks.nonlinear",
    "fes.blocks.dynamics",
    "fes.blocks.delay",
    "fes.blocks.lookup",
    "fes.systems.actuator", "fes.systems.sensor", "fes.systems.control_laws", "fes.systems.pilot",
    "fes.aircraft.rcam", "fes.aircraft.turbulence", "fes.analysis.trim",
    "fes.fdd.api", "fes.fdd.statespace",
    "fes.aircraft.b747", "fes.systems.autopilot", "fes.systems.allocation",
    "fes.aircraft.lti_grid",
]


def block_class(type_name: str) -> type[Block] | None:
    """The block class registered for a record type (built-in or from the ``fes.blocks`` entry points).

    A type without a class of its own (``fdd.design.my_monitor``) takes the class of its nearest parent type
    whose class declares ``covers_subtypes``.
    """
    _load_builtin_and_plugins()
    cls = _REGISTRY.get(type_name)
    parts = type_name.split(".")
    for i in range(len(parts) - 1, 0, -1):
        if cls is not None:
            break
        parent = _REGISTRY.get(".".join(parts[:i]))
        cls = parent if parent is not None and parent.covers_subtypes else None
    return cls


def registered_types() -> dict[str, type[Block]]:
    _load_builtin_and_plugins()
    return dict(_REGISTRY)
