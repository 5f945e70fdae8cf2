"""The faults of a scenario as the figures of merit see them: which run has which fault, from when, and which
alarm classes name it.

A fault is a member record of the scenario with an ``onset`` parameter and a ``target`` link (the records of
``fesdb/catalogue/faults.xml``, or any record type that keeps that shape). It happens in a run when its
``enable`` parameter is 1 (default 1) and its onset falls before the end of the run; its per-run onset and
enable come from the sampled parameters where they were sampled, else from the record's nominal value.

An alarm class ``fault.target`` (``jam.act_ail_li``) names a fault when its ``fault`` part is one of the
fault's class words and its ``target`` part (if any) is the fault's target. The class words of a fault are
the parts of its record type (``fault.actuator.solid_jam`` -> ``actuator``, ``solid_jam``) with the family
names of :data:`FAMILIES` (``solid_jam`` -> ``jam``); ``fault`` is a wildcard class (``fault.act_ail_li``
isolates the surface only). ``any`` detects without isolating.

A class ``disturbance`` (or ``disturbance.<what>``) is a diagnosis, not a fault alarm: the design says that
the aircraft is being moved by something outside it (a gust) with healthy actuators and sensors. It is never a
false alarm nor a detection; in a scenario whose requirement says ``disturbance = 1`` it is the correct
classification (:func:`is_disturbance`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .results import ScenarioResults

#: class words a fault mode answers to besides its own name (the words designs use for alarm classes)
FAMILIES: dict[str, tuple[str, ...]] = {
    "liquid_jam": ("jam", "jamming"),
    "solid_jam": ("jam", "jamming"),
    "disconnection": (),
    "ofc_liquid": ("ofc", "oscillation"),
    "ofc_solid": ("ofc", "oscillation"),
    "runaway": ("hardover",),
    "effectiveness": ("loss_of_effectiveness", "loe"),
    "oscillation": ("ofc",),
}

#: alarm classes that name no fault class: ``any`` detects only, ``fault`` isolates the target only
DETECT_ONLY = "any"
WILDCARD = "fault"
#: the class word of a diagnosis that the aircraft meets a disturbance, not a fault
DISTURBANCE = "disturbance"


def is_disturbance(alarm_name: str) -> bool:
    """Whether an alarm class is the disturbance diagnosis (``disturbance``, ``disturbance.<what>``)."""
    return alarm_name.partition(".")[0] == DISTURBANCE

#: fault modes whose effect needs the command to move away from a reference after the onset
#: (mode -> what the command is compared with): see :func:`excitation`
EXCITATION_REFERENCE = {
    "solid_jam": "jam",            # command at onset, or the jam position
    "disconnection": "trail_position",
    "effectiveness": "zero",       # the lost share of the deflection
}


@dataclass(frozen=True)
class Fault:
    """A fault record of a scenario (nominal values in SI)."""

    id: str
    type: str
    target: str
    parameters: dict

    @property
    def mode(self) -> str:
        """The fault mode: the last part of its record type that is not a dimension (``solid_jam``, ``bias``)."""
        parts = [p for p in self.type.split(".") if p]
        if len(parts) >= 3 and parts[1] == "sensor":
            return parts[2]
        return parts[-1] if parts else self.type

    @property
    def words(self) -> frozenset[str]:
        parts = {p for p in self.type.split(".") if p} - {WILDCARD}
        return frozenset(parts | {self.mode} | set(FAMILIES.get(self.mode, ())))

    @property
    def label(self) -> str:
        """``mode.target``: the row label of the confusion matrix."""
        return f"{self.mode}.{self.target}" if self.target else self.mode

    def nominal(self, name: str, default=np.nan):
        p = self.parameters.get(name)
        if p is None:
            return default
        return p.get("value", default)

    def names(self, alarm: str) -> bool:
        """Whether alarm class ``alarm`` (``fault.target``, ``fault``) names this fault (``any`` never does)."""
        fault, _, target = alarm.partition(".")
        if fault == DETECT_ONLY:
            return False
        if target and target != self.target:
            return False
        return fault == WILDCARD or fault in self.words


def alarm_addresses(alarm: str, fault: Fault) -> bool:
    """Whether a design with alarm class ``alarm`` claims to detect ``fault``: ``any``, a class without target
    that names the fault's class, or any class on the fault's target (a jam monitor of a surface addresses
    every fault of that surface)."""
    cls, _, target = alarm.partition(".")
    if cls == DETECT_ONLY:
        return True
    if target:
        return target == fault.target
    return cls == WILDCARD or cls in fault.words


def scenario_faults(sc: ScenarioResults) -> list[Fault]:
    """The fault records among a scenario's members, in member order."""
    out = []
    for m in sc.members:
        params = m.get("parameters", {}) or {}
        targets = [link.get("to") for link in m.get("links", []) if link.get("role") == "target"]
        if "onset" in params and targets:
            out.append(Fault(id=str(m["id"]), type=str(m.get("type", "")), target=str(targets[0]),
                             parameters=params))
    return out


def per_row(sc: ScenarioResults, fault: Fault, name: str, default=np.nan) -> np.ndarray:
    """Per-row value of a fault's scalar parameter: the sampled value, else the nominal (NaN if neither)."""
    nominal = fault.nominal(name, default)
    try:
        nominal = float(np.asarray(nominal, dtype=float).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        nominal = np.nan
    out = np.full(sc.n_rows, nominal, dtype=float)
    sampled = sc.parameters.get(f"{fault.id}.{name}")
    if sampled is not None:
        v = np.asarray(sampled, dtype=float).reshape(sc.n_rows, -1)[:, 0]
        out = np.where(np.isfinite(v), v, out)
    return out


@dataclass
class RunFaults:
    """Per row of a scenario: the active faults and the onset of the first one.

    Attributes
    ----------
    faults:
        The scenario's fault records.
    active:
        (n_rows, n_faults) bool: enabled in that run, with an onset before the end of the run.
    onset:
        (n_rows, n_faults) onset of each fault (s).
    t_f:
        (n_rows,) onset of the first active fault; ``inf`` in a fault-free run.
    first:
        (n_rows,) index of the first active fault, -1 in a fault-free run.
    """

    faults: list[Fault]
    active: np.ndarray
    onset: np.ndarray
    t_f: np.ndarray
    first: np.ndarray

    @property
    def faulty(self) -> np.ndarray:
        return self.active.any(axis=1) if self.active.size else np.zeros(len(self.t_f), dtype=bool)

    def labels(self) -> np.ndarray:
        """Per row: the first active fault's label, ``"none"`` in a fault-free run."""
        names = np.array([f.label for f in self.faults] + ["none"], dtype=object)
        return names[np.where(self.first >= 0, self.first, len(self.faults))]


def run_faults(sc: ScenarioResults) -> RunFaults:
    faults = scenario_faults(sc)
    n, k = sc.n_rows, len(faults)
    onset = np.full((n, k), np.inf)
    active = np.zeros((n, k), dtype=bool)
    for j, f in enumerate(faults):
        on = per_row(sc, f, "onset", 0.0)
        en = per_row(sc, f, "enable", 1.0)
        onset[:, j] = np.where(np.isfinite(on), on, np.inf)
        active[:, j] = (en > 0.5) & (onset[:, j] < sc.duration)
    t = np.where(active, onset, np.inf)
    first = np.where(active.any(axis=1), np.argmin(t, axis=1), -1) if k else np.full(n, -1)
    t_f = t.min(axis=1) if k else np.full(n, np.inf)
    return RunFaults(faults, active, onset, t_f, first)


def command_signal(sc: ScenarioResults, actuator: str) -> str | None:
    """The signal an actuator's ``command`` port reads: a scenario rewire ``actuator.command``, else the link of
    the actuator's record."""
    for link in sc.record.get("links", []):
        if link.get("port") == f"{actuator}.command":
            return link.get("to")
    rec = sc.member(actuator) or {}
    return next((link.get("to") for link in rec.get("links", []) if link.get("port") == "command"), None)


#: :func:`excitation`'s value for a run whose excitation could not be determined (NaN: the test does not apply)
EXCITATION_UNKNOWN = -1.0


#: the span (s) over which a command is averaged before it is compared with the excitation threshold
EXCITATION_AVERAGE_S = 0.5


def excitation(sc: ScenarioResults, rf: RunFaults, window_end: np.ndarray, threshold: float,
               command_trace) -> tuple[np.ndarray, list[str]]:
    """Which faulty rows had their fault excited by the command after the onset.

    A fault whose effect needs a command change (:data:`EXCITATION_REFERENCE`: a surface jammed where it
    already is, a disconnection at the trail position, a loss of effectiveness at zero deflection) is excited
    in a run when the command of its target actuator (the signal its ``command`` port is linked to, from the
    logged traces), averaged over :data:`EXCITATION_AVERAGE_S` so that the sensor noise the control laws pass on
    is no movement (0.07 deg rms of the ailerons' commands in still air, against the 0.1-deg threshold), differs
    from the reference by more than ``threshold`` (rad) at some trace sample in [t_f, window_end]. The reference
    is the averaged command at the onset (solid jam at onset), the jam position (``jam_at`` position), the trail
    position (disconnection) or zero (loss of effectiveness).

    Returns
    -------
    excited:
        (n_rows,) float: 1 excited, 0 not excited, :data:`EXCITATION_UNKNOWN` unknown (the command was not
        logged), NaN not applicable (a fault-free run, a fault that excites itself: bias, oscillation, runaway,
        sensor faults).
    notes:
        Why some rows are unknown.
    """
    n = sc.n_rows
    out = np.full(n, np.nan)
    notes: list[str] = []
    t = np.asarray(sc.time, dtype=float)
    for j, f in enumerate(rf.faults):
        rows = np.flatnonzero(rf.first == j)
        kind = EXCITATION_REFERENCE.get(f.mode)
        if kind is None or rows.size == 0:
            continue
        cmd = command_signal(sc, f.target)
        if cmd is None or cmd not in sc.trace_names:
            notes.append(f"{f.id}: excitation unknown: the command of {f.target} "
                         f"({cmd or 'no command link'}) is not logged")
            out[rows] = EXCITATION_UNKNOWN
            continue
        y = np.asarray(command_trace(cmd, rows), dtype=float).reshape(len(rows), len(t), -1)[:, :, 0]
        if len(t) > 1:  # the command's mean over the samples around each (centred), its noise averaged out
            from scipy.ndimage import uniform_filter1d

            size = max(1, int(round(EXCITATION_AVERAGE_S / float(t[1] - t[0]))))
            y = uniform_filter1d(np.where(np.isfinite(y), y, 0.0), size=size, axis=1, mode="nearest")
        t_f = rf.t_f[rows]
        i0 = np.clip(np.searchsorted(t, t_f), 0, len(t) - 1)
        if kind == "jam":
            at_position = str(f.nominal("jam_at", "onset")) == "position"
            ref = per_row(sc, f, "position", 0.0)[rows] if at_position else y[np.arange(len(rows)), i0]
        elif kind == "trail_position":
            ref = per_row(sc, f, "trail_position", 0.0)[rows]
        else:
            ref = np.zeros(len(rows))
        inside = (t[None, :] >= t_f[:, None]) & (t[None, :] <= window_end[rows][:, None])
        dev = np.where(inside, np.abs(y - ref[:, None]), 0.0)
        dev = np.where(np.isfinite(dev), dev, 0.0)
        out[rows] = (dev.max(axis=1) > threshold).astype(float)
    return out, notes
