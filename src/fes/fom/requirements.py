"""Requirements a scenario's runs are scored against: detection window, allowed false alarms and missed
detections, masking time, and the optional targets of the other figures of merit.

A requirement is a record linked from the scenario (role ``requirement``) that the results file stores with the
scenario. Its parameters, all optional (SI values):

``detection_window`` (s)
    T_req: a detection counts in [t_f, t_f + T_req].
``detection_periods``
    The window in periods of the fault's oscillation (its ``frequency`` parameter, per run): an oscillatory
    failure detected within 3 periods.
``detection_angle`` (rad)
    The window as the time the surface takes to run this far beyond the command: the angle over the fault's
    ``rate`` (per run; 0 or absent: the target actuator's ``rate_limit``).
``false_alarms``, ``missed_detections``
    Runs allowed with a false alarm / a missed detection (default 0: the ADDSAFE hard constraints).
``masking_time`` (s)
    Alarms before it do not count (default: the campaign's masking time).
``detection_time`` (s)
    A bound on the maximum detection time over the runs, stricter than the window.
``isolation``
    1: the alarm must name the fault (a design that only detects is then "not met"), 0: isolation is not
    scored; absent: scored for designs that isolate.
``estimation_error``
    A bound on the RMS estimation error after detection, in the estimate's SI unit.
``excitation_threshold`` (rad)
    How far the command must move after the onset for a run to count as excited (default 0.1 deg).
``disturbance``
    1: the scenario flies through a disturbance with healthy actuators and sensors (the DIST requirement):
    a design's ``disturbance`` class raised there, and no fault class, is the correct classification.
``tracking_signal``, ``tracking_reference``, ``tracking_error``
    The flight a closed-loop design must keep: the largest ``|signal - reference|`` (logged signals
    ``block.port``; without a reference, the signal's value at the onset, or at the masking time in a
    fault-free run) from the onset (the masking time) to the end, bounded by ``tracking_error`` in the signal's
    SI unit: the altitude an altitude hold keeps through an actuator jam with the fault-tolerant control in the
    loop.

When several windows are given the smallest applies in each run; with none the window runs to the end of the
run. A scenario without a requirement record gets :data:`DEFAULT` (and the report says so).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .faults import RunFaults, per_row
from .results import ScenarioResults

DEG = np.pi / 180.0


@dataclass(frozen=True)
class Requirement:
    """A scenario's requirement, with defaults where the record says nothing."""

    id: str | None = None
    detection_window: float | None = None
    detection_periods: float | None = None
    detection_angle: float | None = None
    false_alarms: int = 0
    missed_detections: int = 0
    masking_time: float | None = None
    detection_time: float | None = None
    isolation: bool | None = None
    estimation_error: float | None = None
    excitation_threshold: float = 0.1 * DEG
    disturbance: bool = False
    tracking_signal: str | None = None
    tracking_reference: str | None = None
    tracking_error: float | None = None
    description: str = ""

    def as_dict(self) -> dict:
        return {
            "id": self.id, "detection_window_s": self.detection_window, "detection_periods": self.detection_periods,
            "detection_angle_rad": self.detection_angle, "false_alarms_allowed": self.false_alarms,
            "missed_detections_allowed": self.missed_detections, "masking_time_s": self.masking_time,
            "detection_time_s": self.detection_time, "isolation": self.isolation,
            "estimation_error": self.estimation_error, "excitation_threshold_rad": self.excitation_threshold,
            "disturbance": self.disturbance, "tracking_signal": self.tracking_signal,
            "tracking_reference": self.tracking_reference, "tracking_error": self.tracking_error,
            "description": self.description,
        }

    def summary(self, fault_free: bool = False) -> str:
        """One line for the report: the window and the allowances (of a scenario ``fault_free``, the false alarms
        alone; of a disturbance, that it is not a fault)."""
        if fault_free:
            parts = [f"{self.false_alarms} false-alarm run(s) allowed"]
            if self.disturbance:
                parts.append("the disturbance is not a fault: a design's disturbance class is the right diagnosis")
            if self.tracking is not None:
                parts.append(self.tracking)
            return ("" if self.id else "default requirement: ") + ", ".join(parts)
        parts = []
        if self.detection_window is not None:
            parts.append(f"detect within {self.detection_window:g} s")
        if self.detection_periods is not None:
            parts.append(f"within {self.detection_periods:g} periods")
        if self.detection_angle is not None:
            parts.append(f"before {self.detection_angle / DEG:g} deg beyond command")
        if not parts:
            parts.append("detect before the end of the run")
        parts.append(f"{self.false_alarms} false-alarm run(s) and {self.missed_detections} missed allowed")
        if self.detection_time is not None:
            parts.append(f"max detection time {self.detection_time:g} s")
        if self.tracking is not None:
            parts.append(self.tracking)
        return ("" if self.id else "default requirement: ") + ", ".join(parts)

    @property
    def tracking(self) -> str | None:
        """The tracking bound in words (None: the requirement sets none)."""
        if self.tracking_signal is None or self.tracking_error is None:
            return None
        ref = self.tracking_reference or "its value at the onset"
        return f"|{self.tracking_signal} - {ref}| <= {self.tracking_error:g}"

    def window(self, sc: ScenarioResults, rf: RunFaults) -> np.ndarray:
        """T_req per row (s): the smallest of the windows the record gives; ``inf`` where none applies."""
        n = sc.n_rows
        w = np.full(n, np.inf)
        if self.detection_window is not None:
            w = np.minimum(w, self.detection_window)
        first = rf.first
        if self.detection_periods is not None or self.detection_angle is not None:
            for j, f in enumerate(rf.faults):
                rows = first == j
                if not rows.any():
                    continue
                if self.detection_periods is not None:
                    freq = per_row(sc, f, "frequency")
                    ok = rows & np.isfinite(freq) & (freq > 0)
                    w[ok] = np.minimum(w[ok], self.detection_periods / freq[ok])
                if self.detection_angle is not None:
                    rate = per_row(sc, f, "rate")
                    rate = np.where(np.isfinite(rate) & (rate > 0), rate, _rate_limit(sc, f.target))
                    ok = rows & np.isfinite(rate) & (rate > 0)
                    w[ok] = np.minimum(w[ok], self.detection_angle / rate[ok])
        return w


def _rate_limit(sc: ScenarioResults, actuator: str) -> np.ndarray:
    """Per-row rate limit of an actuator: its sampled value where it was sampled, else the nominal (NaN if none)."""
    act = sc.member(actuator) or {}
    nominal = (act.get("parameters", {}).get("rate_limit") or {}).get("value", np.nan)
    try:
        nominal = float(np.asarray(nominal, dtype=float).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        nominal = np.nan
    out = np.full(sc.n_rows, nominal)
    sampled = sc.parameters.get(f"{actuator}.rate_limit")
    if sampled is not None:
        v = np.asarray(sampled, dtype=float).reshape(sc.n_rows, -1)[:, 0]
        out = np.where(np.isfinite(v), v, out)
    return out


DEFAULT = Requirement()

_REAL = ("detection_window", "detection_periods", "detection_angle", "masking_time", "detection_time",
         "estimation_error", "excitation_threshold", "tracking_error")
_TEXT = ("tracking_signal", "tracking_reference")
_COUNT = ("false_alarms", "missed_detections")


def from_record(record: dict) -> Requirement:
    """A requirement from its record as stored in a results file (unknown parameters are ignored)."""
    params = record.get("parameters", {}) or {}

    def real(name):
        p = params.get(name)
        if p is None:
            return None
        try:
            return float(np.asarray(p.get("value"), dtype=float).reshape(-1)[0])
        except (TypeError, ValueError, IndexError):
            return None

    kw = {}
    for name in _REAL:
        if name == "masking_time" and (params.get(name) or {}).get("origin") == "default":
            continue  # the record gives none: the campaign's masking time applies
        v = real(name)
        # 0 leaves a window or a bound out (the catalogue's "none of this kind"); a masking time or an
        # excitation threshold of 0 is a value (no masking; any movement of the command excites)
        if v is not None and np.isfinite(v) and (v > 0 or name in ("masking_time", "excitation_threshold")):
            kw[name] = v
    for name in _COUNT:
        v = real(name)
        if v is not None and np.isfinite(v) and v >= 0:
            kw[name] = int(round(v))
    iso = real("isolation")
    if iso is not None:
        kw["isolation"] = bool(iso > 0.5)
    dist = real("disturbance")
    if dist is not None:
        kw["disturbance"] = bool(dist > 0.5)
    for name in _TEXT:
        v = (params.get(name) or {}).get("value")
        if isinstance(v, str) and v.strip():
            kw[name] = v.strip()
    return Requirement(id=str(record.get("id")), description=str(record.get("description", "")), **kw)


def scenario_requirement(sc: ScenarioResults) -> Requirement:
    """The requirement of a scenario: its first requirement record, else :data:`DEFAULT`."""
    if sc.requirements:
        return from_record(sc.requirements[0])
    return DEFAULT
