"""Fault models as data: what each fault record type does to the actuator or sensor it targets.

A fault is a database record (``fesdb/faults.xml``) with a ``target`` role link to an actuator or a sensor
record, an ``onset`` time, a per-run ``enable`` flag and the parameters of its mode. The assembly attaches it
to its target block (``ctx.attachments``); the block turns it into an :class:`Injection` with
:func:`injections` and applies it at major steps only, so a fault never switches inside an RK4 stage.

Every fault parameter is a per-run array, so one batch may mix fault types, onsets and sizes: a run where
``enable`` is 0 is healthy, and several fault records may target the same block (a joint ``table``
uncertainty over their ``enable`` parameters picks exactly one per run).

Modes (:data:`FAULT_MODES`)
    Actuator faults (target an ``actuator.*`` record):

    - ``fault.actuator.liquid_jam``: a bias on the in-loop rod position sensor; the loop servoes the sensed
      position, so the surface settles at command minus bias while the loop sees no error (ADDSAFE S1.1).
    - ``fault.actuator.solid_jam``: rod and surface stuck where they are at onset, or driven at the rate
      limit to ``position`` and stuck there (S1.2).
    - ``fault.actuator.disconnection``: the surface is detached from the rod; the rod and its sensor keep
      following the command, the surface floats towards ``trail_position`` with the actuator's float
      dynamics (S1.3).
    - ``fault.actuator.ofc_liquid``: a sinusoid added to the servo-loop signal, at the rod sensor
      (``location = sensor``, ``amplitude`` an angle) or at the servo current (``location = current``,
      ``current_amplitude``).
    - ``fault.actuator.ofc_solid``: the servo-loop signal replaced by a sinusoid: the rod sensor reads its
      last healthy value plus the sinusoid, or the servo current is the sinusoid.
    - ``fault.actuator.runaway``: the servo current driven to a hardover, so the surface runs to the stop of
      ``direction`` at ``rate`` (0: the rate limit) and stays there.
    - ``fault.actuator.effectiveness``: loss of effectiveness; the surface moves as commanded but only a
      fraction ``effectiveness`` of its deflection acts on the aircraft (a damaged panel).

    Sensor faults, ``fault.sensor.<mode>.<quantity>`` (magnitudes in the unit of the measured quantity:
    ``angle``, ``angular_rate``, ``dimensionless``, ``speed``, ``length``, ``current``), and
    ``fault.sensor.stuck`` for any quantity:

    - ``bias``: a constant ``bias`` added from onset;
    - ``drift``: a bias growing by ``drift`` every ``drift_time`` from onset;
    - ``noise``: extra white noise of standard deviation ``sigma`` (from its own stream, on even in a
      nominal run, because it is the fault);
    - ``oscillation``: ``amplitude sin(2 pi frequency (t - onset) + phase)`` added;
    - ``stuck``: the reading frozen at its last value before onset.

    A sensor fault on a monitoring sensor (a ``sensor.*`` record) changes only what is seen. An angle
    sensor fault that targets an actuator acts on its in-loop rod sensor, so it moves the surface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ..errors import AssemblyError, Location, Problem
from ..graph.block import Block

#: the quantities a sensor measures, as dimensions of the unit vocabulary
QUANTITIES = ("angle", "angular_rate", "dimensionless", "speed", "length", "current")

#: relative tolerance (in sample periods) of the onset test, so that ``k h`` rounding below onset does not
#: delay a fault by one step
ONSET_TOLERANCE = 1e-9


@dataclass(frozen=True)
class FaultMode:
    """What a fault record type does.

    Attributes
    ----------
    type_name:
        The catalogue type of the fault records.
    target:
        ``"actuator"`` or ``"sensor"``: the kind of block it may target (an angle sensor fault may also
        target an actuator, where it acts on the rod sensor).
    effect:
        The effect the target applies: ``bias``, ``drift``, ``noise``, ``oscillation``, ``stuck`` (signal
        faults), ``liquid_jam``, ``solid_jam``, ``disconnection``, ``ofc_liquid``, ``ofc_solid``, ``runaway``,
        ``effectiveness`` (actuator faults).
    parameters:
        The mode's own parameters besides ``onset`` and ``enable``.
    quantity:
        For a sensor fault with a magnitude: the dimension of the signal it applies to; ``None`` for any.
    """

    type_name: str
    target: str
    effect: str
    parameters: tuple[str, ...] = ()
    quantity: str | None = None


def _modes() -> dict[str, FaultMode]:
    modes = [
        FaultMode("fault.actuator.liquid_jam", "actuator", "liquid_jam", ("bias",)),
        FaultMode("fault.actuator.solid_jam", "actuator", "solid_jam", ("jam_at", "position")),
        FaultMode("fault.actuator.disconnection", "actuator", "disconnection", ("trail_position",)),
        FaultMode("fault.actuator.ofc_liquid", "actuator", "ofc_liquid",
                  ("location", "amplitude", "current_amplitude", "frequency", "phase")),
        FaultMode("fault.actuator.ofc_solid", "actuator", "ofc_solid",
                  ("location", "amplitude", "current_amplitude", "frequency", "phase")),
        FaultMode("fault.actuator.runaway", "actuator", "runaway", ("direction", "rate")),
        FaultMode("fault.actuator.effectiveness", "actuator", "effectiveness", ("effectiveness",)),
        FaultMode("fault.sensor.stuck", "sensor", "stuck"),
    ]
    signal = {
        "bias": ("bias",),
        "drift": ("drift", "drift_time"),
        "noise": ("sigma",),
        "oscillation": ("amplitude", "frequency", "phase"),
    }
    for effect, params in signal.items():
        for q in QUANTITIES:
            modes.append(FaultMode(f"fault.sensor.{effect}.{q}", "sensor", effect, params, q))
    return {m.type_name: m for m in modes}


#: every fault record type, by type name
FAULT_MODES: dict[str, FaultMode] = _modes()

#: the signal effects a sensor (or a rod sensor) applies
SIGNAL_EFFECTS = ("bias", "drift", "noise", "oscillation", "stuck")


class FaultError(AssemblyError):
    """A fault record that its target cannot take, or with a parameter that makes no sense."""


@dataclass(eq=False)
class Injection:
    """One fault record attached to a block, with its per-run values.

    Attributes
    ----------
    record_id, type_name:
        The fault record and its type.
    mode:
        Its :class:`FaultMode`.
    onset:
        Onset time per run (s), shape (n_runs,).
    enabled:
        Whether the fault happens in each run, bool (n_runs,).
    values:
        The mode's real parameters, each (n_runs,) in SI.
    texts:
        The mode's text parameters.
    """

    record_id: str
    type_name: str
    mode: FaultMode
    onset: np.ndarray
    enabled: np.ndarray
    values: dict[str, np.ndarray]
    texts: dict[str, str]
    location: Location | None = None
    #: the block it is attached to, as messages name it (``'act_rud' (actuator.servo)``), or ""
    target: str = ""
    #: per sample period, the earliest time at which the fault acts in some run (see :meth:`started`)
    _first: dict = field(default_factory=dict, repr=False)

    @property
    def effect(self) -> str:
        return self.mode.effect

    def active(self, t: float, period: float) -> np.ndarray:
        """Per run, whether the fault acts at the major step ``t`` (s); ``period`` is the block's sample time."""
        return self.enabled & (t >= self.onset - ONSET_TOLERANCE * period)

    def started(self, t: float, period: float) -> bool:
        """Whether the fault acts in some run at the major step ``t``: ``active(t, period).any()`` by one
        comparison with :meth:`first_time` (a faulty block asks at every step, and an array operation and a
        reduction cost some 4 us)."""
        return t >= self.first_time(period)

    def first_time(self, period: float) -> float:
        """The earliest major step time (s) at which the fault acts in some run: the earliest onset, less its
        tolerance, of a run where it is enabled (inf where there is none); found once per ``period``."""
        first = self._first.get(period)
        if first is None:
            lead = (self.onset - ONSET_TOLERANCE * period)[self.enabled]
            lead = lead[~np.isnan(lead)]
            first = self._first[period] = float(lead.min()) if lead.size else math.inf
        return first

    def elapsed(self, t: float) -> np.ndarray:
        """Time since onset (s), per run (negative before it)."""
        return t - self.onset

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    def error(self, message: str, location: Location | None = None) -> FaultError:
        """A :class:`FaultError` at the fault record's line (or ``location``, one of its parameters'), naming
        the fault and the block it is attached to."""
        on = f" on {self.target}" if self.target else ""
        return FaultError.single(f"fault {self.record_id!r} ({self.type_name}){on}: {message}",
                                 location or self.location, "fault")


def injections(block: Block, attachments: Sequence, accepts: Callable[[FaultMode], str | None]) -> list[Injection]:
    """The fault records among ``attachments`` as :class:`Injection` objects, checked.

    Parameters
    ----------
    block:
        The target block (for its run count and its name in messages).
    attachments:
        ``ctx.attachments``: objects with ``record`` (:class:`fes.db.model.Record`) and ``params`` (per-run
        :class:`fes.graph.block.Params`).
    accepts:
        ``accepts(mode)`` returns ``None`` when the block takes faults of this mode, else the reason why not
        (which names the fault types it does take).

    Raises
    ------
    FaultError
        For a ``fault.*`` type no model implements, a fault mode the block does not take, or a bad value;
        with the fault record's file and line. Attachments that are not faults are left to their readers.
    """
    out = []
    n = block.n_runs
    target = f"{block.name!r} ({block.type_name})"
    for att in attachments:
        rec = att.record
        mode = FAULT_MODES.get(rec.type)
        if mode is None:
            if rec.type.startswith("fault."):
                raise FaultError.single(f"fault {rec.id!r} on {target} has type {rec.type!r}, which no fault model "
                                        f"implements; known: {', '.join(sorted(FAULT_MODES))}", rec.location, "fault")
            continue  # another kind of attachment (an FDD setting): not ours
        why = accepts(mode)
        if why:
            raise FaultError.single(f"fault {rec.id!r} ({rec.type}) targets {block.name!r}: {why}", rec.location,
                                    "fault")
        params = att.params

        def bad(why: str) -> FaultError:  # (at the fault's line, naming the fault and its block)
            return FaultError.single(f"fault {rec.id!r} ({rec.type}) on {target}: {why}", rec.location, "fault")

        values: dict[str, np.ndarray] = {}
        texts: dict[str, str] = {}
        for name in ("onset", "enable", *mode.parameters):
            if name not in params:
                raise bad(f"lacks the parameter {name!r}")
            v = params[name]
            if isinstance(v, str):
                texts[name] = v.strip()
                continue
            a = np.asarray(v, dtype=float)
            if a.ndim == 0:
                a = np.full(n, float(a))
            if a.ndim != 1:
                raise bad(f"parameter {name!r} must be a scalar per run")
            a = np.broadcast_to(a, (n,)) if a.shape[0] == 1 else a
            if a.shape[0] != n:
                raise bad(f"parameter {name!r} has {a.shape[0]} rows, expected one per run ({n})")
            if not np.all(np.isfinite(a)):
                raise bad(f"parameter {name!r} must be finite")
            values[name] = np.ascontiguousarray(a, dtype=float)
        enable = values.pop("enable")
        if not np.all((enable == 0) | (enable == 1)):
            raise bad("enable must be 0 or 1 in every run (a choice of 0 and 1 mixes faulty and healthy runs)")
        onset = values.pop("onset")
        if np.any(onset < 0):
            raise bad("onset must be >= 0 s")
        inj = Injection(rec.id, rec.type, mode, onset, enable == 1, values, texts, rec.location, target)
        _check_values(inj)
        _check_nyquist(inj, rec, block.ctx.base_step)
        out.append(inj)
    return out


def _check_values(inj: Injection) -> None:
    """Checks of a mode's own parameters that hold whatever the target."""
    v = inj.values
    e = inj.effect
    if "frequency" in v and np.any(v["frequency"] <= 0):
        raise inj.error("frequency must be > 0 Hz")
    if e == "drift" and np.any(v["drift_time"] <= 0):
        raise inj.error("drift_time must be > 0 s")
    if e == "noise" and np.any(v["sigma"] < 0):
        raise inj.error("sigma must be >= 0")
    if e == "effectiveness" and np.any((v["effectiveness"] < 0) | (v["effectiveness"] > 1)):
        raise inj.error("effectiveness must be in [0, 1] (1: healthy, 0: no effect on the aircraft)")
    if e == "runaway":
        if not np.all(np.abs(v["direction"]) == 1):
            raise inj.error("direction must be +1 (towards position_max) or -1 (towards position_min)")
        if np.any(v["rate"] < 0):
            raise inj.error("rate must be >= 0 (0: the rate limit)")
    if e == "solid_jam" and inj.texts.get("jam_at") not in ("onset", "position"):
        raise inj.error(f"jam_at must be 'onset' or 'position', got {inj.texts.get('jam_at')!r}")
    if e in ("ofc_liquid", "ofc_solid") and inj.texts.get("location") not in ("sensor", "current"):
        raise inj.error(f"location must be 'sensor' or 'current', got {inj.texts.get('location')!r}")


def _nyquist_text(frequency: float, base_step: float) -> str:
    return (f"frequency {frequency:g} Hz is at or above the Nyquist frequency of the base step "
            f"({0.5 / base_step:g} Hz at {base_step:g} s): it would be sampled as a slower oscillation (aliasing)")


def _check_nyquist(inj: Injection, rec, base_step: float) -> None:
    """An oscillation (an OFC, a sensor oscillation) at or above the Nyquist frequency of the base step would
    be sampled into a slower one (aliasing): refused at the record's ``frequency`` line."""
    if "frequency" not in inj.values or not base_step > 0:
        return
    f = inj["frequency"]
    bad = f >= 0.5 / base_step * (1 - 1e-12)
    if np.any(bad):
        p = rec.parameters.get("frequency") if hasattr(rec, "parameters") else None
        where = p.location if p is not None and p.location.line else None
        first = int(np.flatnonzero(bad)[0])
        text = _nyquist_text(float(f[first]), base_step)
        if not np.all(f == f[0]):
            text = text.replace(" Hz is", f" Hz (run {first} of the batch) is", 1)
        raise inj.error(text, where)


def nyquist_problem(rec, base_step: float, scenario_id: str = "") -> Problem | None:
    """Why an oscillatory fault record (one with a ``frequency``) cannot fly at ``base_step`` (s): its nominal
    frequency, or the highest its draws may take (the ``high`` of a uniform or truncated normal, the largest
    of a choice), at or above the Nyquist frequency; at the ``frequency`` line; None if it can. For a check
    of a whole database (``fes validate``), which builds no block."""
    p = rec.parameters.get("frequency")
    if p is None or p.is_text or not base_step > 0:
        return None
    top = float(np.max(np.asarray(p.value, dtype=float)))
    drawn = ""
    unc = p.uncertainty
    if unc is not None and ("high" in unc.args or unc.distribution == "choice"):
        high = float(np.max(unc.args["high" if "high" in unc.args else "values"]))
        if high > top:
            top, drawn = high, f" (the highest its draws take; nominal {float(np.max(p.value)):g} Hz)"
    if top < 0.5 / base_step * (1 - 1e-12):
        return None
    text = _nyquist_text(top, base_step).replace(" Hz is", f" Hz{drawn} is", 1)
    who = f"scenario {scenario_id!r}: " if scenario_id else ""
    return Problem(p.location, f"{who}fault {rec.id!r} ({rec.type}): {text}", "nyquist")


# -- the signal faults of one measured signal ---------------------------------------------------------------


class SignalFaults:
    """The sensor faults acting on one measured signal: additive offsets and replacements of the reading.

    Parameters
    ----------
    injections:
        Faults whose effect is one of :data:`SIGNAL_EFFECTS`, plus, for an actuator's rod sensor,
        ``liquid_jam`` (a bias) and OFC at the sensor (``ofc_liquid``: an added sinusoid; ``ofc_solid``: the
        reading replaced by its last healthy value plus the sinusoid).
    period:
        The sample time of the block (s).
    white:
        ``white(purpose, k)``: sample ``k`` (n_runs,) of a standard normal sequence of the block's stream
        ``purpose`` (for the noise-increase faults).
    """

    def __init__(self, injections: Sequence[Injection], period: float, white: Callable[[str, int], np.ndarray]):
        self.period = period
        self.white = white
        self.additive = [i for i in injections if i.effect in ("bias", "drift", "noise", "oscillation", "liquid_jam",
                                                                 "ofc_liquid")]
        self.replacing = [i for i in injections if i.effect in ("stuck", "ofc_solid")]

    def __bool__(self) -> bool:
        return bool(self.additive or self.replacing)

    def offset(self, t: float, k: int, n: int, at_element: bool | None = None) -> np.ndarray:
        """The sum of the additive faults acting at major step ``t`` (hit ``k``), per run.

        ``at_element`` True: only the faults of the sensing element (all but the noise increase); False:
        only the noise increase (it adds to the reading's noise); None: all.
        """
        total = np.zeros(n)
        for inj in self.additive:
            if at_element is not None and (inj.effect == "noise") == at_element:
                continue
            if not inj.started(t, self.period):
                continue
            on = inj.active(t, self.period)
            e = inj.effect
            if e in ("bias", "liquid_jam"):
                d = inj["bias"]
            elif e == "drift":
                d = inj["drift"] * inj.elapsed(t) / inj["drift_time"]
            elif e == "noise":
                d = inj["sigma"] * self.white(f"fault.{inj.record_id}", k)
            else:  # oscillation, ofc_liquid at the sensor
                d = oscillation(inj, t, "amplitude")
            total += np.where(on, d, 0.0)
        return total

    def replace(self, t: float, reading: np.ndarray, held: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The reading after the replacing faults, and where it was replaced.

        ``held`` is the last reading before any replacing fault (the value a stuck sensor keeps); the first
        listed fault wins where several replace the reading of one run.
        """
        replaced = np.zeros(reading.shape[0], dtype=bool)
        out = reading
        for inj in reversed(self.replacing):
            if not inj.started(t, self.period):
                continue
            on = inj.active(t, self.period)
            value = held if inj.effect == "stuck" else held + oscillation(inj, t, "amplitude")
            out = np.where(on, value, out)
            replaced |= on
        return out, replaced


def oscillation(inj: Injection, t: float, amplitude: str) -> np.ndarray:
    """``amplitude sin(2 pi f (t - onset) + phase)`` of an oscillatory fault, per run (zero phase at onset)."""
    return inj[amplitude] * np.sin(2.0 * np.pi * inj["frequency"] * inj.elapsed(t) + inj["phase"])


def accept_signal_faults(quantity: str, kind: str) -> Callable[[FaultMode], str | None]:
    """An ``accepts`` test for :func:`injections`: the sensor faults of signals of ``quantity``."""

    def accepts(mode: FaultMode) -> str | None:
        if mode.target != "sensor":
            return (f"{kind} takes sensor faults (fault.sensor.<mode>.{quantity} or fault.sensor.stuck), "
                    f"not {mode.target} faults")
        if mode.quantity is not None and mode.quantity != quantity:
            return (f"it measures a signal of dimension {quantity!r}, so its faults are "
                    f"fault.sensor.{mode.effect}.{quantity}")
        return None

    return accepts
