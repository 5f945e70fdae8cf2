"""The FDD design API, version 1: what a design declares and computes, and the block that runs it.

A design is a Python class. It declares who it is and what it reads and produces::

    class MyMonitor(Design):
        name = "my_monitor"                 # registered name (letters, digits, _ and -)
        version = "1.0"
        authors = ("A. Team",)
        sample_time = 0.01                  # s; a multiple of the scenario's base step
        inputs = ("fcl.ail_li_cmd", "act_ail_li.rod")   # bus signals, record.port
        residuals = ("tracking_error",)
        alarms = ("jam.act_ail_li",)        # fault class and target per alarm; "any" for a global alarm
        settings = {"threshold": Setting(0.5, "deg", minimum=0)}   # tuning, overridable by the design record

and computes, for every run of a batch at once (arrays with the run index first):

``reset(n_runs, settings, ctx)``
    start ``n_runs`` runs: ``settings`` maps each setting to a per-run array ``(n_runs, *shape)`` in SI, ``ctx``
    is a :class:`DesignContext` (per-run random streams, run indices, the inputs' initial values);
``step(t, u)``
    one sample at time ``t`` (s) with ``u`` the declared inputs, a float64 array ``(n_runs, n_inputs)`` in
    declaration order; returns ``(residuals, alarms)`` or ``(residuals, alarms, estimates)``, arrays
    ``(n_runs, n_residuals)``, ``(n_runs, n_alarms)`` (bool, or float 0/1) and ``(n_runs, n_estimates)``.
    With a single column a 1-D ``(n_runs,)`` array is accepted.

A design holds its own state between steps (the block below resets it at the start of every simulation). It
sees nothing but its declared inputs: fault records, onset times and true states never reach it. A design that
is easier to write for one run at a time derives from :class:`ScalarDesign` instead (slower: FES loops over
the runs in Python).

:class:`DesignBlock` runs a design in a simulation graph (record type ``fdd.design``). It wires the design's
inputs from the bus record the design record links by role ``bus``, refuses at assembly a signal that is not
on the bus or that the bus marks unreadable, and, in a campaign, turns a design that raises, returns bad
shapes or NaN into failed runs (with the error recorded in :attr:`DesignBlock.failures`) instead of stopping
the simulation of the aircraft and of the other designs.
"""

from __future__ import annotations

import inspect
import math
import numbers
import re
import time as _time
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Mapping, Sequence

import numpy as np

from .. import kernels
from ..db.units import UNITS
from ..errors import AssemblyError, FesError, Location, Problem, raised
from ..graph.block import Block, BlockContext, Params, RunStreams, honours_quiet, register_block
from ..graph.engine import reader
from .bus import Bus

API_VERSION = "1.0"
"""Version of this API. A design written for 1.x runs on any FES with API 1.y, y >= x."""

#: what a design's own code may raise that fails the design, not FES: any exception, and ``sys.exit`` (which
#: would end the campaign's process, with exit code 0 at that); Ctrl-C still stops the run
DESIGN_ERRORS = (Exception, SystemExit)

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*\Z")
_SIGNAL = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*\Z")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


# -- declarations -----------------------------------------------------------------------------------------

#: the residual evaluation rules a design may declare (:attr:`Design.evaluation`; "" declares none)
RULES = ("threshold", "adaptive", "cusum")
EVALUATIONS = ("", *RULES)
#: the rules whose applied threshold a design block outputs (port ``thresholds``): one that moves in flight, one
#: that bounds a statistic among the residuals (a fixed threshold is the design's ``threshold`` setting)
APPLIED_THRESHOLD_RULES = ("adaptive", "cusum")


@dataclass(frozen=True)
class AlarmClass:
    """What an alarm says: a fault class (``jam``, ``oscillation``, ``runaway``, ``sensor``, ...) and where.

    ``target`` is the record id of the actuator or sensor (``act_ail_li``), or ``""`` for a fault class
    anywhere. The alarm's name is ``fault.target`` (``jam.act_ail_li``), ``fault`` without a target, and
    ``any`` for an alarm that only detects.
    """

    fault: str
    target: str = ""

    @property
    def name(self) -> str:
        return f"{self.fault}.{self.target}" if self.target else self.fault

    @classmethod
    def parse(cls, text: str | AlarmClass) -> AlarmClass:
        """``"jam.act_ail_li"`` -> AlarmClass("jam", "act_ail_li"); ``"any"`` -> AlarmClass("any")."""
        if isinstance(text, AlarmClass):
            return text
        if not isinstance(text, str):
            raise ValueError(f"an alarm class is a string 'fault.target' or 'fault', got {text!r}")
        fault, _, target = text.partition(".")
        if not _WORD.match(fault) or (target and not _WORD.match(target)):
            raise ValueError(f"alarm class {text!r} is not of the form fault.target or fault (e.g. jam.act_ail_li)")
        return cls(fault, target)


@dataclass(frozen=True)
class Setting:
    """A tuning parameter of a design: its default (written in ``unit``), unit, meaning, shape and bounds.

    A design record overrides it by a parameter of the same name, in any unit of the same dimension; the design
    always receives SI values (``Setting(0.5, "deg").si == 0.00872...``), one per run. ``default=None`` makes
    the setting required (then give ``shape``, default scalar). A scalar given for a vector setting applies to
    every element.

    The bounds hold for every element, in ``unit``: ``minimum`` and ``maximum`` are inclusive (as a catalogue
    parameter's ``min`` and ``max``), ``positive`` asks for > 0 (a time constant, a spread one divides by);
    ``Setting(0.99, positive=True, maximum=1)`` is a forgetting factor in (0, 1]. Whatever the bounds, a value
    must be finite: a database holds finite numbers only, so a setting that means "never" takes a finite value
    or a flag of its own, not inf. FES refuses a value out of bounds wherever it comes from (a design record,
    ``--set``), naming the source (:meth:`check`).
    """

    default: float | Sequence[float] | None
    unit: str = "1"
    description: str = ""
    shape: tuple[int, ...] | None = None
    _: KW_ONLY
    minimum: float | None = None
    maximum: float | None = None
    positive: bool = False

    def __post_init__(self):
        if self.shape is None:
            object.__setattr__(self, "shape", () if self.default is None else tuple(np.shape(self.default)))
        else:
            object.__setattr__(self, "shape", tuple(int(k) for k in self.shape))

    @property
    def required(self) -> bool:
        return self.default is None

    @property
    def si(self) -> np.ndarray:
        if self.default is None:
            raise ValueError("a required setting has no default")
        v = UNITS[self.unit].to_si(np.asarray(self.default, dtype=float))
        return np.broadcast_to(v, self.shape).copy()

    @property
    def dimension(self) -> str:
        return UNITS[self.unit].dimension

    @property
    def bounds(self) -> str:
        """The bounds in the setting's unit: ``">= 0 s"``, ``"> 0 s"``, ``"in (0, 1]"``; "" where there are none."""
        unit = "" if self.unit == "1" else f" {self.unit}"
        if self.minimum is not None and not (self.positive and self.minimum <= 0):
            low, bracket, relation = self.minimum, "[", ">="
        elif self.positive:
            low, bracket, relation = 0.0, "(", ">"
        else:
            return "" if self.maximum is None else f"<= {self.maximum:g}{unit}"
        if self.maximum is None:
            return f"{relation} {low:g}{unit}"
        return f"in {bracket}{low:g}, {self.maximum:g}]{unit}"

    def admits(self, value) -> np.ndarray:
        """Per element of ``value`` (SI, any shape), whether it is finite and within the bounds."""
        v = np.asarray(value, dtype=float)
        to_si = UNITS[self.unit].to_si  # the bounds convert as a value written in the setting's unit does
        ok = np.isfinite(v)
        if self.minimum is not None:
            ok &= v >= to_si(self.minimum)
        if self.positive:
            ok &= v > to_si(0.0)
        if self.maximum is not None:
            ok &= v <= to_si(self.maximum)
        return ok

    def check(self, value, unit: str | None = None) -> str | None:
        """Why ``value`` (SI; the setting's shape, or one per run before it) is not this setting's, for its first
        element that is not: ``"must be >= 0 s, got -1 s"`` (the value in ``unit``, default the setting's; the
        bounds in the setting's); None where every element is."""
        v = np.asarray(value, dtype=float)
        ok = self.admits(v)
        if ok.all():
            return None
        at = np.unravel_index(int(np.argmin(ok.reshape(-1))), v.shape)
        x = float(v[at])
        shown = unit or self.unit
        got = f"{float(UNITS[shown].from_si(x)):g}" + ("" if shown == "1" else f" {shown}")
        need = self.bounds if math.isfinite(x) else f"a finite number {self.bounds}".rstrip()
        element = at[v.ndim - len(self.shape):] if len(self.shape) <= v.ndim else ()
        where = f" (element {element[0] if len(element) == 1 else list(element)})" if element else ""
        return f"must be {need}, got {got if math.isfinite(x) else x}{where}"


@dataclass
class DesignContext:
    """What a design learns about the batch at :meth:`Design.reset`.

    Attributes
    ----------
    name:
        The design's block name (its record id) in the graph.
    n_runs:
        Runs in this batch.
    sample_time:
        The design's sample time (s).
    seed:
        The campaign seed.
    run_indices:
        Global index of each run in its campaign, (n_runs,) int64.
    initial_inputs:
        The declared inputs at the initial trim, (n_runs, n_inputs), NaN where not known.
    noise:
        False for a batch of nominal runs (no uncertainty, no noise).
    quiet:
        The nominal runs of a noisy batch ((n_runs,) bool; they have no noise), or None. A design that adds
        noise of its own leaves them without and says so (:attr:`Design.quiet_runs`).
    """

    name: str
    n_runs: int
    sample_time: float
    seed: int = 0
    run_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    initial_inputs: np.ndarray | None = None
    noise: bool = True
    quiet: np.ndarray | None = None

    def streams(self, purpose: str) -> RunStreams:
        """Per-run random generators for the stream ``<design block>.<purpose>``, independent of the batch."""
        runs = self.run_indices if len(self.run_indices) else np.arange(self.n_runs)
        return RunStreams(self.seed, runs, f"{self.name}.{purpose}")


class Design:
    """Base class of a batched FDD design. See the module documentation for the protocol."""

    #: registered name: letters, digits, ``_`` and ``-``
    name: ClassVar[str] = ""
    version: ClassVar[str] = "0"
    authors: ClassVar[tuple[str, ...]] = ()
    description: ClassVar[str] = ""
    #: the API version the design was written for
    api_version: ClassVar[str] = API_VERSION

    #: sample time (s); an integer multiple of the base step of the scenarios it runs in
    sample_time: float = 0.01
    #: bus signals read, ``record.port``, in the column order of ``u``
    inputs: Sequence[str] = ()
    residuals: Sequence[str] = ()
    #: the unit each residual is shown in (symbols of the unit vocabulary: ``"deg"``, ``"deg/s"``, ``"m"``), one
    #: per residual, or none (shown as computed). A design computes in SI (radians, metres, seconds); the
    #: report draws each residual and its threshold converted to its unit
    residual_units: Sequence[str] = ()
    #: one alarm per entry: ``"fault.target"``, ``"fault"``, ``"any"`` or :class:`AlarmClass`
    alarms: Sequence[str | AlarmClass] = ("any",)
    #: fault estimates (names), if the design outputs any
    estimates: Sequence[str] = ()
    settings: ClassVar[Mapping[str, Setting]] = {}
    #: the design's outputs feed back into the aircraft (fault-tolerant reallocation): it gets a simulation of
    #: its own in a campaign, where passive designs share one
    closed_loop: bool = False
    #: True where the design adds no noise of its own, or none in the quiet runs of its context
    #: (``DesignContext.quiet``): then a campaign simulates its nominal run with the noisy ones, in one batch.
    #: None (the default): True for FES's reference designs, False for others.
    quiet_runs: ClassVar[bool | None] = None
    #: outputs at ``t`` read the inputs at ``t``. Set False to output the previous sample's results instead
    #: (one sample delay), which breaks the algebraic loop of a design whose alarms feed the control laws.
    direct_feedthrough: bool = True
    #: filter states per run, for the cost figure of merit
    n_states: int = 0
    #: how the alarms come from the residuals, for the report's residual plots: ``"threshold"`` (each residual
    #: against plus and minus its ``threshold`` setting), ``"adaptive"`` (a threshold that moves, its base the
    #: ``threshold`` setting), ``"cusum"`` (the threshold bounds a cumulative sum), or ``""`` (not said: a
    #: ``threshold`` setting is drawn as for ``"threshold"``). For ``"adaptive"`` and ``"cusum"`` the block
    #: outputs :attr:`threshold` as its port ``thresholds``, which a campaign logs with the residuals
    evaluation: str = ""
    #: the threshold each residual was held against in the last ``step``, in the residuals' SI units:
    #: ``(n_runs, n_residuals)`` or what broadcasts to it, NaN for a residual no threshold applies to (the
    #: estimate a CUSUM accumulates, beside the statistic), None where the design does not say. Set by a
    #: design of ``evaluation`` ``"adaptive"`` (the moving threshold) or ``"cusum"`` (its bound, on the
    #: statistic's column), or of :attr:`sets_threshold`, so that the report draws the threshold the rule applied
    threshold: np.ndarray | None = None
    #: True for a design of a rule of its own (``evaluation`` ``""``) that sets :attr:`threshold` on the residuals
    #: it decides on (the MRFDI's actuator-feedback RMS and parameter variance): its block outputs them too, and
    #: the report draws those residuals first
    sets_threshold: bool = False

    def reset(self, n_runs: int, settings: Mapping[str, np.ndarray], ctx: DesignContext) -> None:
        """Start ``n_runs`` runs. ``settings``: name -> per-run SI array ``(n_runs, *shape)``."""

    def step(self, t: float, u: np.ndarray):
        """One sample: ``u`` (n_runs, n_inputs) -> ``(residuals, alarms[, estimates])``."""
        raise NotImplementedError(f"design {self.name!r} does not implement step()")

    def close(self) -> None:
        """Release what the design holds (a worker process); called when a simulation is done with it."""

    # -- derived ------------------------------------------------------------------------------------------
    @property
    def alarm_classes(self) -> list[AlarmClass]:
        return [AlarmClass.parse(a) for a in self.alarms]

    def info(self) -> dict[str, Any]:
        """The declarations as plain data (for ``fes designs show`` and the results file's provenance)."""
        return {
            "name": self.name, "version": str(self.version), "authors": list(self.authors),
            "description": self.description, "api_version": self.api_version,
            "sample_time": _number(self.sample_time), "inputs": list(self.inputs), "residuals": list(self.residuals),
            "residual_units": list(self.residual_units), "alarms": [AlarmClass.parse(a).name for a in self.alarms],
            "estimates": list(self.estimates),
            "settings": {k: {"default": None if s.default is None else np.asarray(s.default).tolist(),
                             "unit": s.unit, "description": s.description, "shape": list(s.shape),
                             "minimum": _bound(s.minimum), "maximum": _bound(s.maximum),
                             "positive": bool(s.positive)}
                         for k, s in self.settings.items()},
            "closed_loop": bool(self.closed_loop), "direct_feedthrough": bool(self.direct_feedthrough),
            "n_states": int(self.n_states), "evaluation": str(self.evaluation or ""),
        }


class ScalarDesign(Design):
    """A design written for one run: FES makes one instance per run and loops over them (slower).

    Implement :meth:`reset_run` and :meth:`step_run` instead of ``reset`` and ``step``. Use it to port an
    existing per-run algorithm; rewrite it batched (:class:`Design`) once it works: a Python loop over runs
    costs about a microsecond per run and step before the design computes anything.
    """

    def reset_run(self, settings: Mapping[str, float | np.ndarray], rng: np.random.Generator) -> None:
        """Start one run: ``settings`` are this run's SI values, ``rng`` its own random generator."""

    def step_run(self, t: float, u: np.ndarray):
        """One sample of one run: ``u`` (n_inputs,) -> ``(residuals, alarms[, estimates])`` as 1-D arrays."""
        raise NotImplementedError(f"design {self.name!r} does not implement step_run()")

    def reset(self, n_runs, settings, ctx):
        streams = ctx.streams("rng")
        self._runs = []
        for i in range(n_runs):
            one = type(self)()
            one.reset_run({k: (v[i] if np.ndim(v) else v) for k, v in settings.items()}, streams.generators[i])
            self._runs.append(one)

    def step(self, t, u):
        outs = [one.step_run(t, u[i]) for i, one in enumerate(self._runs)]
        if not outs:
            n = len(self.estimates)
            empty = (np.zeros((0, len(self.residuals))), np.zeros((0, len(self.alarms))))
            return empty + ((np.zeros((0, n)),) if n else ())
        return tuple(np.stack([np.atleast_1d(np.asarray(o[j], dtype=float)) for o in outs])
                     for j in range(len(outs[0])))


def api_compatible(version: str) -> bool:
    """Whether a design written for API ``version`` runs here: same major version, minor not newer."""
    try:
        major, minor = (int(x) for x in (version.split(".") + ["0"])[:2])
        ours_major, ours_minor = (int(x) for x in API_VERSION.split(".")[:2])
    except ValueError:
        return False
    return major == ours_major and minor <= ours_minor


def _is_number(v) -> bool:
    """A real number, as a declaration must give one: not a string, not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def declaration_problems(design: Design) -> list[str]:
    """What is wrong with a design's declarations (empty when nothing is)."""
    out = []
    who = f"design {getattr(design, 'name', '?')!r}"
    if not isinstance(design.name, str) or not _NAME.match(design.name):
        out.append(f"{who}: name must be letters, digits, '_' and '-' (starting with a letter or '_')")
    if not isinstance(design.version, str) or not design.version:
        out.append(f"{who}: version must be a non-empty string")
    if not api_compatible(str(getattr(design, "api_version", API_VERSION))):
        out.append(f"{who}: written for design API {design.api_version}, this FES has {API_VERSION} (a design "
                   f"for 1.x runs on 1.y with y >= x)")
    ts = float(design.sample_time) if _is_number(design.sample_time) else math.nan  # not "0.01": a number
    if not (math.isfinite(ts) and ts > 0):
        out.append(f"{who}: sample_time must be a positive number of seconds, got {design.sample_time!r}")
    for flag in ("closed_loop", "direct_feedthrough"):
        value = getattr(design, flag)
        if not isinstance(value, (bool, np.bool_)):  # "no" would be true
            out.append(f"{who}: {flag} must be True or False, got {value!r}")

    def names(kind: str, values, pattern, required: bool) -> None:
        if isinstance(values, str) or not isinstance(values, Sequence):
            out.append(f"{who}: {kind} must be a tuple or list of names, got {values!r}")
            return
        if required and not values:
            out.append(f"{who}: declares no {kind}")
        for v in values:
            if not isinstance(v, str) or not pattern.match(v):
                out.append(f"{who}: {kind[:-1] if kind.endswith('s') else kind} {v!r} is not a valid name"
                           + (" (record.port)" if pattern is _SIGNAL else ""))
        dup = sorted({v for v in values if isinstance(v, str) and list(values).count(v) > 1})
        if dup:
            out.append(f"{who}: {kind} declared twice: {', '.join(dup)}")

    names("inputs", design.inputs, _SIGNAL, True)
    names("residuals", design.residuals, _NAME, True)
    names("estimates", design.estimates, _NAME, False)
    units = design.residual_units
    if isinstance(units, str) or not isinstance(units, Sequence):
        out.append(f"{who}: residual_units must be a tuple or list of unit symbols, got {units!r}")
    elif units:
        n = len(design.residuals) if isinstance(design.residuals, Sequence) else -1
        if len(units) != n:
            out.append(f"{who}: {len(units)} residual_units for {n} residuals: give one per residual, or none")
        for u in units:
            if u not in UNITS:
                out.append(f"{who}: residual unit {u!r} is not in the unit vocabulary (docs/fesdb-format.md)")
            elif UNITS[u].offset:
                out.append(f"{who}: residual unit {u!r} has an offset from SI (a residual is a difference)")
    alarms = design.alarms
    if isinstance(alarms, str) or not isinstance(alarms, Sequence) or not alarms:
        out.append(f"{who}: alarms must be a non-empty tuple of alarm classes ('jam.act_ail_li', 'any')")
    else:
        parsed = []
        for a in alarms:
            try:
                parsed.append(AlarmClass.parse(a).name)
            except ValueError as exc:
                out.append(f"{who}: {exc}")
        dup = sorted({a for a in parsed if parsed.count(a) > 1})
        if dup:
            out.append(f"{who}: alarms declared twice: {', '.join(dup)}")
    settings = design.settings
    if not isinstance(settings, Mapping):
        out.append(f"{who}: settings must be a dict name -> Setting")
    else:
        for k, s in settings.items():
            if not isinstance(k, str) or not _WORD.match(k):
                out.append(f"{who}: setting name {k!r} is not an identifier")
            if not isinstance(s, Setting):
                out.append(f"{who}: setting {k!r} must be a Setting(default, unit), got {s!r}")
            elif s.unit not in UNITS:
                out.append(f"{who}: setting {k!r} has unit {s.unit!r}, which is not in the unit vocabulary")
            elif s.default is not None and not all(map(_is_number, np.ravel(np.asarray(s.default, dtype=object)))):
                out.append(f"{who}: setting {k!r} has default {s.default!r}; expected a number or numbers in "
                           f"{s.unit}")
            else:
                out.extend(f"{who}: setting {k!r}: {p}" for p in _bounds_problems(s))
    if not isinstance(design.n_states, (int, np.integer)) or design.n_states < 0:
        out.append(f"{who}: n_states must be a non-negative integer")
    if design.evaluation not in EVALUATIONS:
        out.append(f"{who}: evaluation must be one of {', '.join(repr(e) for e in EVALUATIONS)}, got "
                   f"{design.evaluation!r}")
    return out


def _bounds_problems(s: Setting) -> list[str]:
    """What is wrong with a setting's declared bounds: not numbers, an empty range, a default outside them."""
    for name in ("minimum", "maximum"):
        v = getattr(s, name)
        if v is not None and not (_is_number(v) and math.isfinite(v)):
            return [f"{name} must be a finite number in {s.unit} or None, got {v!r}"]
    if not isinstance(s.positive, (bool, np.bool_)):
        return [f"positive must be True or False, got {s.positive!r}"]
    if s.minimum is not None and s.maximum is not None and s.minimum > s.maximum:
        return [f"minimum ({s.minimum:g}) must not exceed maximum ({s.maximum:g})"]
    if s.positive and s.maximum is not None and not s.maximum > 0:
        return [f"positive, yet its maximum is {s.maximum:g}"]
    problem = None if s.default is None else s.check(s.si)
    return [] if problem is None else [f"its default {problem}"]


def record_setting_problems(record, design: Design, skip=()) -> list[Problem]:
    """The settings a design record gives (a :class:`fes.db.model.Record`) that its design's bounds refuse, at
    their lines of the database: a nominal value out of bounds, or an uncertainty (its own, or a joint over it)
    that can draw one. ``skip``: settings given elsewhere (``--set``). Values derived by an expression are checked
    per run when the block is built."""
    out = []
    joints = {q.rpartition(".")[2]: (j, k) for j in record.joints for k, q in enumerate(j.parameters)}
    for name, p in record.parameters.items():
        spec = design.settings.get(name)
        if name in skip or p.is_text or not isinstance(spec, Setting):
            continue
        given = UNITS[p.unit].dimension if p.unit in UNITS else None
        if given is not None and given != spec.dimension and not (given == "dimensionless" and not p.unit):
            # (a catalogue type and its design that disagree: the value would be read in the wrong unit)
            out.append(Problem(p.location, f"design record {record.id!r}: setting {name!r} is given in {p.unit} "
                               f"({given}); design {design.name!r} expects {spec.dimension} ({spec.unit})", "unit"))
            continue
        shown = p.unit if given == spec.dimension else None
        v = np.asarray(p.value, dtype=float)
        # (one value sets every element; a catalogue default sized by the record follows what the record gives)
        if v.size != 1 and v.size != int(np.prod(spec.shape)) and p.origin != "default":
            out.append(Problem(p.location, f"design record {record.id!r}: setting {name!r} of design "
                               f"{design.name!r} takes {int(np.prod(spec.shape))} value(s) (shape "
                               f"{spec.shape or 'scalar'}), the record gives {v.size}", "shape"))
            continue
        problem = spec.check(p.value, shown)
        where = p.location
        if problem is None and p.uncertainty is not None:
            problem, where = _draws_problem(spec, p.uncertainty, shown), p.uncertainty.location
        elif problem is None and name in joints:
            problem, where = _joint_draws_problem(spec, *joints[name], shown), joints[name][0].location
        if problem:
            out.append(Problem(where, f"design record {record.id!r}: setting {name!r} of design {design.name!r} "
                               f"{problem}", "bounds"))
    return out


def _draws_problem(spec: Setting, unc, unit: str | None) -> str | None:
    """Why the draws of an uncertainty can fall outside a setting's bounds (as the loader checks a catalogue
    parameter's min and max), or None."""
    from ..db import distributions

    lo, hi = distributions.support(unc.distribution, unc.args)
    lowest = np.nextafter(0.0, 1.0) if unc.distribution == "lognormal" else lo  # (a lognormal draws > 0)
    return _range_problem(spec, lo, hi, f"{unc.distribution} uncertainty", unit, "truncnormal", lowest)


def _joint_draws_problem(spec: Setting, joint, k: int, unit: str | None) -> str | None:
    """Why the draws of a joint uncertainty for its ``k``-th parameter can fall outside a setting's bounds: the
    span of its vertices' or cases' column (a polygon draws within its vertices), a normal's whole line."""
    points = joint.data.get("vertices", joint.data.get("cases"))
    lo, hi = (-math.inf, math.inf) if points is None else (float(points[:, k].min()), float(points[:, k].max()))
    return _range_problem(spec, lo, hi, f"{joint.kind} joint {joint.name!r}", unit, "a polygon or table joint")


def _range_problem(spec: Setting, lo: float, hi: float, what: str, unit: str | None, bounded_kind: str,
                   lowest: float | None = None) -> str | None:
    """Why draws over ``[lo, hi]`` (SI; ``lowest``: the least value actually drawn, default ``lo``) by ``what``
    can fall outside a setting's bounds, or None; ``bounded_kind`` is what to use instead of unbounded draws."""

    def outside(x, bounded: bool) -> bool:  # an infinite end (a normal's tail) where the setting is bounded
        return spec.check(x) is not None if math.isfinite(x) else bounded

    lowest = lo if lowest is None else lowest
    if not (outside(lowest, spec.minimum is not None or spec.positive) or outside(hi, spec.maximum is not None)):
        return None
    shown = unit or spec.unit

    def fmt(x):
        return f"{float(UNITS[shown].from_si(x)):g}" if math.isfinite(x) else ("-inf" if x < 0 else "inf")

    hint = "" if math.isfinite(lo) and math.isfinite(hi) else f" (use {bounded_kind} for a bounded setting)"
    return (f"must be {spec.bounds}, but its {what} draws from "
            f"[{fmt(lo)}, {fmt(hi)}]{'' if shown == '1' else ' ' + shown}{hint}")


def record_design(rec) -> Design:
    """The design a design record (of a :class:`DesignBlock` type) makes from its nominal values, outside any
    scenario (what ``fes validate`` and ``fes designs linear`` hold against the record); raises what the
    block's ``make_design`` raises (:class:`~fes.errors.AssemblyError`, :class:`~fes.errors.UsageError`)."""
    from types import SimpleNamespace

    from ..graph.block import Params, block_class

    params = Params({name: p.value for name, p in rec.parameters.items()})
    return block_class(rec.type).make_design(params, SimpleNamespace(name=rec.id, location=rec.location))


def undeclared_settings(record_id: str, design: Design, unknown: Sequence[str]) -> str:
    """What the assembly and ``fes validate`` say of a design record that gives settings its design does not
    declare."""
    known = ", ".join(design.settings) or "(none)"
    return (f"design record {record_id!r} gives {', '.join(repr(u) for u in unknown)}, which design "
            f"{design.name!r} {design.version} does not declare; its settings: {known}")


def setting_problems(db) -> list[Problem]:
    """What ``fes validate`` finds wrong with the database's design records against their designs, whether or
    not a scenario flies them: a design that cannot be made (a plugin file or class that is not there; a
    state-space record's filter file is :func:`fes.fdd.statespace.record_problems`'s), its declarations
    (:func:`declaration_problems`), parameters that are no setting of the design, settings out of their
    designs' bounds (:func:`record_setting_problems`), alarm classes whose target is no record of the database,
    an unstable state-space filter (as ``fes check-design`` fails them), and inputs that the bus the record
    links does not carry or marks unreadable."""
    from ..graph.block import block_class
    from .bus import BUS_TYPE, Bus
    from .conformance import alarm_vocabulary, missing_targets, unstable_message
    from .statespace import StateSpaceDesign, StateSpaceDesignBlock, stability

    out = []
    targets: list = []  # (the database's alarm targets, found once a design has an alarm class with a target)
    for rec in db.records.values():
        cls = block_class(rec.type)
        if cls is None or not issubclass(cls, DesignBlock):
            continue
        buses = [link.to for link in rec.role_links("bus") if link.to in db and db[link.to].type == BUS_TYPE]
        try:
            design = record_design(rec)
        except FesError as exc:
            if not issubclass(cls, StateSpaceDesignBlock):  # (record_problems reports a filter file's)
                out.extend(_unmade(rec, exc))
            continue
        try:
            declared = declaration_problems(design)
            if declared:
                def where(why: str):  # (a residual unit's problem at the residual_units line the record gives)
                    return rec.given_at("residual_units") if "residual unit" in why or "residual_units" in why \
                        else rec.location

                out.extend(Problem(where(p), f"design record {rec.id!r}: {p}", "design") for p in declared)
                continue
            fixed = set(cls.FIXED_PARAMETERS)
            unknown = [name for name in rec.parameters if name not in fixed and name not in design.settings]
            for name in unknown:  # (at its line; a catalogue default's is its type's declaration of it)
                out.append(Problem(rec.parameters[name].location, undeclared_settings(rec.id, design, [name]),
                                   "parameter"))
            out.extend(record_setting_problems(rec, design))
            if any(a.target for a in design.alarm_classes):
                if not targets:
                    targets.append(alarm_vocabulary(db)[1])
                out.extend(Problem(rec.given_at("alarm_classes"), f"design record {rec.id!r}: alarm class {why}",
                                   "alarm")
                           for why in missing_targets(design, targets[0]))
            if isinstance(design, StateSpaceDesign):
                verdict, radius = stability(design.filter)
                if verdict == "unstable":
                    out.append(Problem(rec.location, f"design record {rec.id!r}: {unstable_message(radius)} "
                                       f"(at its sample time, {design.sample_time:g} s)", "stability"))
            if buses:
                try:
                    bus = Bus.from_record(db[buses[0]])
                except FesError:  # (the bus record's own problems are the loader's and the assembly's)
                    continue
                out.extend(Problem(rec.location, why, "bus")
                           for why in bus.refusals(design.name, rec.id, design.inputs))
        finally:
            design.close()
    return out


def _unmade(rec, exc: FesError) -> list[Problem]:
    """The problems of a design record whose design cannot be made, at its ``plugin`` parameter's line where the
    record gives one, each once."""
    where = rec.given_at("plugin")
    messages = [p.message for p in exc.problems] if getattr(exc, "problems", None) else [exc.message]
    prefix = f"design record {rec.id!r}"
    return [Problem(where, m if m.startswith(prefix) else f"{prefix}: {m}", "design")
            for m in dict.fromkeys(messages)]


# -- running a design ---------------------------------------------------------------------------------------


class DesignError(FesError):
    """A design broke the API at run time (raised, bad shape or dtype, non-finite output)."""


@dataclass(frozen=True)
class DesignFailure:
    """Why a design failed one run: when, how (``kind``) and the message recorded in the results."""

    run_index: int
    time: float
    kind: str
    message: str

    def __str__(self) -> str:
        return f"run {self.run_index}, t = {self.time:g} s: {self.message}"


_F8, _BOOL = np.dtype(np.float64), np.dtype(np.bool_)
_STRIDE = (8,)  # a contiguous float64 column's strides

#: failure kinds: the design raised, returned the wrong structure/shape/dtype, alarms not 0/1, NaN or Inf,
#: did not answer in time or its worker process died
FAILURE_KINDS = ("exception", "shape", "dtype", "alarm_value", "nonfinite", "timeout", "crashed")


def check_outputs(out, n_runs: int, n_res: int, n_alarm: int, n_est: int, kernel=None):
    """Validate what ``step`` returned.

    Returns ``(residuals, alarms, estimates, bad_rows, problem)``: float64 arrays of the declared shapes, a
    per-run mask of rows with a non-finite value or an alarm that is not 0/1, and ``(kind, message)`` for the
    first problem found (``None`` when there is none). A structural problem (wrong count, shape or dtype) makes
    the arrays ``None``. ``kernel`` (:func:`fes.kernels.fdd.check_rows`) copies and checks float64 residuals
    and estimates and float64 or bool alarms in one pass (the same arrays and mask).
    """
    want = 3 if n_est else 2
    arrays = None
    if kernel is not None and type(out) is tuple and len(out) == want:  # what designs return: checked at once
        arrays = _plain_outputs(out, n_runs, n_res, n_alarm, n_est)
    compiled = arrays is not None
    if arrays is None:
        arrays = _structured(out, want, n_runs, n_res, n_alarm, n_est)
        if type(arrays) is tuple:  # (kind, message): the structure is wrong
            return None, None, None, None, arrays
        compiled = (kernel is not None and all(a.dtype is _F8 for a in arrays[::2])
                    and arrays[1].dtype in (_F8, _BOOL))
    if compiled:
        outs = [np.empty(a.shape) for a in arrays]
        bad = np.empty(n_runs, dtype=bool)
        if not kernel(*arrays, *outs, bad):
            return (*outs, bad, None)
        res, alarms, est = outs
    else:
        res, alarms, est = (a.astype(np.float64, copy=True) for a in arrays)
        finite = np.isfinite(res).all(axis=1) & np.isfinite(alarms).all(axis=1) & np.isfinite(est).all(axis=1)
        binary = ((alarms == 0.0) | (alarms == 1.0)).all(axis=1)
        bad = ~(finite & binary)
    problem = None
    if bad.any():
        finite = np.isfinite(res).all(axis=1) & np.isfinite(alarms).all(axis=1) & np.isfinite(est).all(axis=1)
        row = int(np.flatnonzero(bad)[0])
        if not finite[row]:
            for what, a, in (("residuals", res), ("alarms", alarms), ("estimates", est)):
                cols = np.flatnonzero(~np.isfinite(a[row]))
                if cols.size:
                    problem = ("nonfinite", f"{what}[{int(cols[0])}] is {a[row, cols[0]]}")
                    break
        else:
            col = int(np.flatnonzero(~((alarms[row] == 0) | (alarms[row] == 1)))[0])
            problem = ("alarm_value", f"alarms[{col}] is {alarms[row, col]:g}, expected 0 or 1")
    return res, alarms, est, bad, problem


def _structured(out, want: int, n_runs: int, n_res: int, n_alarm: int, n_est: int) -> list | tuple:
    """What a step returned as the arrays [residuals, alarms, estimates] of the declared 2-D shapes (lists
    turned into arrays, a single column given as (n,) reshaped, no estimates as (n, 0)), or the structural
    problem ``(kind, message)``."""
    if not isinstance(out, (tuple, list)) or len(out) != want:
        got = f"a {type(out).__name__}" + (f" of {len(out)} items" if isinstance(out, (tuple, list)) else "")
        return ("shape", f"step() must return {want} arrays "
                f"({'residuals, alarms, estimates' if n_est else 'residuals, alarms'}), got {got}")
    arrays = []
    for what, v, k in zip(("residuals", "alarms", "estimates"), out, (n_res, n_alarm, n_est)):
        a = v if isinstance(v, np.ndarray) else np.asarray(v) if isinstance(v, (list, tuple)) else None
        if a is None:
            return ("dtype", f"{what} must be a numpy array, got {type(v).__name__}")
        if a.dtype.kind not in "biuf":
            return ("dtype", f"{what} has dtype {a.dtype}, expected float (or bool)")
        if a.shape == (n_runs,) and k == 1:
            a = a[:, None]
        if a.shape != (n_runs, k):
            return ("shape", f"{what} has shape {a.shape}, expected ({n_runs}, {k})")
        arrays.append(a)
    if not n_est:
        arrays.append(np.zeros((n_runs, 0)))
    return arrays


@register_block
class DesignBlock(Block):
    """An FDD design in a simulation graph (record type ``fdd.design``).

    Parameters (record)
    -------------------
    plugin:
        The design: a registered name (``fes designs list``), ``module:Class`` or ``path/to/file.py:Class``
        (a relative path is taken from the folder of the database file that holds the record).
    isolation:
        ``inprocess`` (default) or ``process``: run the design in a separate worker process.
    any other parameter:
        A setting the design declares (a threshold...), overriding its default.

    Ports
    -----
    ``in1 .. in<n>``
        the declared bus signals, wired by the block itself (:meth:`wiring`) from ``record.port``;
    ``residuals`` (n_res,), ``alarms`` (n_alarm,), 0.0/1.0, and ``estimates`` (n_est,) if the design has any;
    ``thresholds`` (n_res,)
        for a design of evaluation ``adaptive`` or ``cusum``: the threshold its rule applied to each residual
        (:attr:`Design.threshold`, SI), NaN where it gives none;
    ``failed``
        1.0 from the sample at which the design failed that run, else 0.0; residuals and estimates are then NaN
        and alarms 0.

    Attributes
    ----------
    design_name, design_version, residual_names, alarm_names, alarm_classes, estimate_names, closed_loop
        From the design's declarations.
    failures:
        Per batch row, the :class:`DesignFailure` that failed the run, or ``None``.
    strict:
        Raise :class:`DesignError` at the first failure instead of recording it (``fes check-design``).
    """

    type_name: ClassVar[str] = "fdd.design"
    #: a design's own record type ``fdd.design.NAME`` (declaring its settings in the catalogue) runs here too
    covers_subtypes: ClassVar[bool] = True
    held = True
    #: parameters of the record that are not settings of the design
    FIXED_PARAMETERS: ClassVar[tuple[str, ...]] = ("plugin", "isolation")
    #: the block checks what the design returns (structure, shape, dtype, finiteness, 0/1 alarms), fails the runs
    #: of bad outputs with the reason (:meth:`failure_messages`) and outputs NaN for them: a campaign's worker
    #: need not check its outputs again (:class:`fes.campaign.worker.DesignGuard`)
    validates_outputs: ClassVar[bool] = True

    def __init__(self, params: Params, ctx: BlockContext, design: Design | None = None, *,
                 bus: Bus | None = None, strict: bool = False):
        super().__init__(params, ctx)
        self.strict = strict
        self.bus = bus if bus is not None else self._linked_bus(ctx)
        if design is None:
            design = self.make_design(params, ctx)
        self.design = design
        try:
            problems = declaration_problems(design)
            if problems:
                raise AssemblyError([Problem(Location(), p, "design") for p in problems])
            refusals = self.bus.refusals(design.name, ctx.name, design.inputs)
            if refusals:
                raise AssemblyError([Problem(Location(), r, "bus") for r in refusals])
            self.settings = self._settings(params, design)
        except BaseException:
            design.close()  # an isolated design's worker goes with the refused block
            raise

        self.design_name = design.name
        self.design_version = str(design.version)
        self.residual_names = list(design.residuals)
        self.residual_units = list(design.residual_units)
        self.alarm_classes = design.alarm_classes
        self.alarm_names = [a.name for a in self.alarm_classes]
        self.estimate_names = list(design.estimates)
        self.closed_loop = bool(design.closed_loop)
        self.sample_time = float(design.sample_time)
        self.n_states_filter = int(design.n_states)
        self._sources = list(design.inputs)
        self._in_ports = tuple(f"in{i + 1}" for i in range(len(self._sources)))
        #: the input dictionary's arrays in the ports' order, as a tuple (picked in C)
        self._columns = reader(self._in_ports)
        for port, sig in zip(self._in_ports, self._sources):
            self.add_input(port, (), self.bus[sig].unit, description=sig)
        # One feedthrough for every output, so the port-level schedule calls the design once per sample.
        ft = self._in_ports if design.direct_feedthrough else ()
        self.add_output("residuals", (len(self.residual_names),), feedthrough=ft)
        self.add_output("alarms", (len(self.alarm_names),), feedthrough=ft)
        if self.estimate_names:
            self.add_output("estimates", (len(self.estimate_names),), feedthrough=ft)
        #: whether the block outputs the threshold the design applied (a fixed one is its setting)
        self.applies_thresholds = design.evaluation in APPLIED_THRESHOLD_RULES or bool(design.sets_threshold)
        if self.applies_thresholds:
            self.add_output("thresholds", (len(self.residual_names),), feedthrough=ft)
        self.add_output("failed", (), feedthrough=ft)
        self._reset_bookkeeping()
        #: the compiled gathering of the inputs and checks of the outputs, where the kernels are in use
        self._kernels = _fdd_kernels() if kernels.enabled() else None

    # -- construction hooks ---------------------------------------------------------------------------------
    @classmethod
    def make_design(cls, params: Params, ctx: BlockContext) -> Design:
        """The design object for a record's parameters (subclasses build it from other parameters)."""
        from .registry import base_dir_of, design_from_spec

        plugin = params.get("plugin")
        if not isinstance(plugin, str) or not plugin.strip():
            raise AssemblyError.single(f"design record {ctx.name!r} has no 'plugin' parameter (a registered "
                                       "design name, module:Class or path/to/file.py:Class)")
        isolation = params.get("isolation", "inprocess")
        if isolation not in ("inprocess", "process"):
            raise AssemblyError.single(f"design record {ctx.name!r}: isolation must be 'inprocess' or 'process', "
                                       f"got {isolation!r}")
        return design_from_spec(plugin.strip(), base_dir=base_dir_of(ctx), isolate=isolation == "process")

    @staticmethod
    def _linked_bus(ctx: BlockContext) -> Bus:
        links = ctx.linked.get("bus", [])
        if len(links) != 1:
            raise AssemblyError.single(
                f"design record {ctx.name!r} must link to exactly one bus record "
                f"(<link role=\"bus\" to=\"BUS_ID\"/>), it links to {len(links)}")
        return Bus.from_record(links[0].record)

    def _settings(self, params: Params, design: Design) -> dict[str, np.ndarray]:
        n = self.n_runs
        given = {k: v for k, v in params.items() if k not in self.FIXED_PARAMETERS}
        unknown = sorted(set(given) - set(design.settings))
        if unknown:
            raise AssemblyError.single(undeclared_settings(self.name, design, unknown))
        out: dict[str, np.ndarray] = {}
        for k, spec in design.settings.items():
            if k in given:
                v = given[k]
                if isinstance(v, str):
                    raise AssemblyError.single(f"design record {self.name!r}: setting {k!r} must be a number, "
                                               f"got the text {v!r}")
                v = np.asarray(v, dtype=float)
                if v.ndim == 0:
                    v = v[None]
                if v.shape[1:] in ((), (1,)) and spec.shape:  # one value for all
                    v = np.broadcast_to(v.reshape(-1, *([1] * len(spec.shape))), (v.shape[0], *spec.shape))
                if v.shape[1:] != spec.shape:
                    raise AssemblyError.single(
                        f"design record {self.name!r}: setting {k!r} has shape {v.shape[1:]}, design "
                        f"{design.name!r} expects {spec.shape or 'a scalar'}")
                problem = spec.check(v)
                if problem:  # (values drawn per run: the first run out of bounds)
                    row = int(np.argmin(spec.admits(v).reshape(len(v), -1).all(axis=1)))
                    same = np.array_equal(v, np.broadcast_to(v[:1], v.shape), equal_nan=True)
                    run = "" if same else f" in run {self._run_index(row)}"
                    raise AssemblyError.single(f"design record {self.name!r}: setting {k!r} of design "
                                               f"{design.name!r} {problem}{run}")
            elif spec.required:
                raise AssemblyError.single(f"design record {self.name!r} must give setting {k!r} "
                                           f"({spec.description or 'no default'}; unit {spec.unit})")
            else:
                v = spec.si[None]
            out[k] = np.ascontiguousarray(np.broadcast_to(v, (n, *spec.shape)))
        return out

    # -- block protocol ---------------------------------------------------------------------------------------
    def wiring(self) -> dict[str, str]:
        return dict(zip(self._in_ports, self._sources))

    def initial_discrete(self):
        """Reset the design (the engine calls this at the start of every simulation)."""
        self._reset_bookkeeping()
        n_out = len(self.residual_names), len(self.alarm_names), len(self.estimate_names)
        z = {"residuals": np.zeros((self.n_runs, n_out[0])), "alarms": np.zeros((self.n_runs, n_out[1])),
             "estimates": np.zeros((self.n_runs, n_out[2])), "thresholds": np.full((self.n_runs, n_out[0]), np.nan),
             "failed": np.zeros(self.n_runs)}
        ctx = DesignContext(
            name=self.name, n_runs=self.n_runs, sample_time=self.sample_time, seed=self.ctx.seed,
            run_indices=np.asarray(self.ctx.run_indices, dtype=np.int64), noise=self.ctx.noise,
            quiet=self.ctx.quiet, initial_inputs=self._initial_inputs(),
        )
        try:
            self.design.reset(self.n_runs, {k: v.copy() for k, v in self.settings.items()}, ctx)
        except DESIGN_ERRORS as exc:  # noqa: BLE001 - the design is third-party code; its failure is recorded
            self._fail_all(0.0, _exception_kind(exc), f"reset() raised {design_raised(exc)}")
        return z

    def output(self, t, x, z, u):
        if not self.design.direct_feedthrough:
            return self._as_outputs(z)
        if self._last_t == t and self._last_out is not None:  # called again in the same sample
            return self._last_out
        out = self._step(t, u)
        self._last_t, self._last_out = t, out
        return out

    def update(self, t, x, z, u):
        if self.design.direct_feedthrough:
            return z
        return self._step(t, u)

    # -- the step, guarded ----------------------------------------------------------------------------------
    def _step(self, t: float, u) -> dict[str, np.ndarray]:
        n = self.n_runs
        n_res, n_alarm, n_est = len(self.residual_names), len(self.alarm_names), len(self.estimate_names)
        res = alarms = est = thr = None
        if not self._dead:
            uu = np.empty((n, len(self._in_ports)))
            columns = self._columns(u)
            if self._kernels is not None and _plain_columns(columns, n):
                self._kernels.gather_columns(columns, uu)
            else:
                for j, c in enumerate(columns):
                    uu[:, j] = c
            t0 = _time.perf_counter()
            try:
                raw = self.design.step(float(t), uu)
            except DESIGN_ERRORS as exc:  # noqa: BLE001 - recorded as the failure of every run of the batch
                self._fail_all(t, _exception_kind(exc), f"step() raised {design_raised(exc)}")
            else:
                self.step_seconds += _time.perf_counter() - t0
                self.step_count += 1
                res, alarms, est, bad, problem = check_outputs(
                    raw, n, n_res, n_alarm, n_est, None if self._kernels is None else self._kernels.check_rows)
                if res is None:
                    self._fail_all(t, *problem)
                elif problem is not None:  # some rows are bad (check_outputs names the first problem)
                    self._fail_rows(t, bad, *problem)
                if res is not None and self.applies_thresholds:
                    thr = self._applied_threshold(n, n_res)
        if res is None:
            res, alarms, est = np.zeros((n, n_res)), np.zeros((n, n_alarm)), np.zeros((n, n_est))
        if thr is None and self.applies_thresholds:
            thr = np.full((n, n_res), np.nan)
        if self._any_failed:
            f = self.failed_mask
            res[f] = np.nan
            est[f] = np.nan
            alarms[f] = 0.0
            if thr is not None:
                thr[f] = np.nan
        out = {"residuals": res, "alarms": alarms, "failed": self._failed}
        if self.estimate_names:
            out["estimates"] = est
        if thr is not None:
            out["thresholds"] = thr
        return out

    def _applied_threshold(self, n: int, n_res: int) -> np.ndarray:
        """The design's :attr:`Design.threshold` after its step as float64 (n, n_res); NaN where it gives none.
        Not checked as the outputs are: the alarms do not depend on it, so it fails no run."""
        value = getattr(self.design, "threshold", None)  # (None: NaN)
        try:
            return np.array(np.broadcast_to(np.asarray(value, dtype=float), (n, n_res)))
        except (TypeError, ValueError):
            return np.full((n, n_res), np.nan)

    def sources(self) -> list[Path]:
        """The files whose contents decide what this design computes, besides its record: the modules of its
        block and design classes (a team's ``.py`` file, or FES's own for a reference design), the modules a
        team's design file imported from its folder, and what the design names in ``source_files`` (a
        state-space filter's ``.npz`` or ``.mat``). A campaign's fingerprint hashes them, so that results are
        not reused once one of them has changed."""
        from ..files import imported_beside
        from .registry import FILE_MODULE_PREFIX

        cls = type(self.design)
        own = source_file(cls)
        files = [f for f in (source_file(type(self)), own) if f is not None]
        if own is not None and cls.__module__.startswith(FILE_MODULE_PREFIX):
            files.extend(imported_beside(own))
        files.extend(Path(f) for f in getattr(self.design, "source_files", ()))
        return list(dict.fromkeys(files))

    @property
    def quiet_runs(self) -> bool:
        """The design's :attr:`Design.quiet_runs` (:func:`fes.graph.block.honours_quiet`)."""
        return honours_quiet(self.design)

    def _as_outputs(self, z) -> dict[str, np.ndarray]:
        out = {"residuals": z["residuals"], "alarms": z["alarms"], "failed": z["failed"]}
        if self.estimate_names:
            out["estimates"] = z["estimates"]
        if self.applies_thresholds:
            out["thresholds"] = z["thresholds"]
        return out

    def _reset_bookkeeping(self) -> None:
        self.failures: list[DesignFailure | None] = [None] * self.n_runs
        self.failed_mask = np.zeros(self.n_runs, dtype=bool)
        # the ``failed`` output and whether any run failed, renewed (never written into) when a run fails
        self._failed = np.zeros(self.n_runs)
        self._any_failed = False
        self._dead = False
        self._last_t = None
        self._last_out = None
        self.step_seconds = 0.0
        self.step_count = 0

    def _run_index(self, row: int) -> int:
        runs = self.ctx.run_indices
        return int(runs[row]) if len(runs) else row

    def _fail_rows(self, t: float, rows: np.ndarray, kind: str, message: str) -> None:
        new = np.flatnonzero(rows & ~self.failed_mask)
        if new.size and self.strict:
            raise DesignError(f"design {self.design_name!r} ({self.name}): at t = {float(t):g} s, run "
                              f"{self._run_index(int(new[0]))}: {message}")
        for row in new:
            self.failures[row] = DesignFailure(self._run_index(int(row)), float(t), kind, message)
        self.failed_mask |= rows
        self._failed = self.failed_mask.astype(np.float64)
        self._any_failed = bool(self.failed_mask.any())

    def _fail_all(self, t: float, kind: str, message: str) -> None:
        self._fail_rows(t, np.ones(self.n_runs, dtype=bool), kind, message)
        self._dead = True

    def _initial_inputs(self) -> np.ndarray:
        out = np.full((self.n_runs, len(self._sources)), np.nan)
        for j, sig in enumerate(self._sources):
            v = self.ctx.operating_point.get(sig)
            if v is not None:
                out[:, j] = np.broadcast_to(np.asarray(v, dtype=float).reshape(-1), (self.n_runs,))
        return out

    def close(self) -> None:
        """Release what the design holds (an isolated design's worker process); call when the simulation is done."""
        self.design.close()

    # -- information -------------------------------------------------------------------------------------------
    def cost(self) -> dict[str, int]:
        """The design's size: filter states, inputs and outputs (residuals + alarms + estimates)."""
        return {"states": self.n_states_filter, "inputs": len(self._sources),
                "outputs": len(self.residual_names) + len(self.alarm_names) + len(self.estimate_names)}

    def timing(self) -> dict[str, float]:
        """Measured wall time in the design's ``step`` (s): per call, and per call and run."""
        per = self.step_seconds / self.step_count if self.step_count else float("nan")
        return {"steps": self.step_count, "seconds_per_step": per, "seconds_per_step_per_run": per / self.n_runs}

    def failure_messages(self) -> list[str]:
        """Per batch row, the recorded failure as text ("" for a run the design did not fail)."""
        return ["" if f is None else str(f) for f in self.failures]

    def describe(self) -> dict[str, Any]:
        d = super().describe()
        d.update(design=self.design_name, version=self.design_version, cost=self.cost(),
                 alarms=self.alarm_names, residuals=self.residual_names, estimates=self.estimate_names,
                 closed_loop=self.closed_loop, bus=self.bus.id)
        return d


def _plain_outputs(out: tuple, n: int, n_res: int, n_alarm: int, n_est: int) -> tuple | None:
    """A step's ``(residuals, alarms[, estimates])`` as the arrays :func:`check_outputs` gives its kernel, where
    they are numpy arrays of the declared 2-D shapes, float64 (the alarms float64 or bool); else None."""
    res, alarms = out[0], out[1]
    est = out[2] if n_est else _NO_ESTIMATES.get(n)
    if est is None:
        est = _NO_ESTIMATES.setdefault(n, np.zeros((n, 0)))
    if (type(res) is np.ndarray and type(alarms) is np.ndarray and type(est) is np.ndarray
            and res.dtype is _F8 and est.dtype is _F8 and (alarms.dtype is _F8 or alarms.dtype is _BOOL)
            and res.shape == (n, n_res) and alarms.shape == (n, n_alarm) and est.shape == (n, n_est)):
        return res, alarms, est
    return None


#: (n, 0) float64 per batch size: the estimates of a design that has none (read, never written)
_NO_ESTIMATES: dict[int, np.ndarray] = {}


def source_file(cls: type) -> Path | None:
    """The file that defines ``cls``, or None for a class without one (built in C, or made at run time)."""
    try:
        f = inspect.getsourcefile(cls)
    except TypeError:
        return None
    return Path(f) if f else None


def _plain_columns(columns, n: int) -> bool:
    """Whether every column is a writeable contiguous float64 array (n,): one type, which the compiled gathering
    takes (others, a broadcast or a view, go through numpy)."""
    shape = (n,)
    for c in columns:
        if type(c) is not np.ndarray or c.shape != shape or c.dtype is not _F8 or c.strides != _STRIDE \
                or not c.flags.writeable:
            return False
    return True


def _fdd_kernels():
    from ..kernels import fdd

    return fdd


def _bound(v) -> float | None:
    return None if v is None else _number(v)


def _number(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def _exception_kind(exc: BaseException) -> str:
    from .isolation import WorkerCrashed, WorkerTimeout

    if isinstance(exc, WorkerTimeout):
        return "timeout"
    if isinstance(exc, WorkerCrashed):
        return "crashed"
    return "exception"


def design_raised(exc: BaseException) -> str:
    """``Type: message (file.py, line N)`` for what a design raised, in this process or in its worker."""
    from .isolation import DesignRaised

    if isinstance(exc, DesignRaised):  # already that, from the worker (bounded: the worker's text is the design's)
        return str(exc)[:500]
    return raised(exc)
