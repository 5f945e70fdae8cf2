"""The pilot: flies the manoeuvres of a scenario through the side stick, the pedals and the speed selector.

Type ``pilot`` (record ``pilot`` in ``fesdb/pilot.xml``). Manoeuvres are records of their own
(``manoeuvre.*``, :data:`MANOEUVRES`) that a scenario lists as members and that attach to the pilot by a
``target`` link, so their parameters (start times, amplitudes) may be uncertain and drawn per run, and a
scenario picks its manoeuvres by listing them. The pilot adds up what every manoeuvre asks at each step:

- open-loop inputs, the same whatever the aircraft does: ``manoeuvre.stick_step`` and
  ``manoeuvre.stick_doublet`` (roll or pitch rate demand, rad/s), ``manoeuvre.pedal_step`` and
  ``manoeuvre.pedal_doublet`` (rudder demand, rad), ``manoeuvre.speed_step`` (a change of the auto-thrust's
  airspeed target, m/s);
- closed-loop bank manoeuvres, flown on the measured bank angle: ``manoeuvre.turn`` (roll into a bank,
  hold it, roll out wings level) and ``manoeuvre.bank_to_bank`` (rolls from one bank to the opposite one).
  While one is active the pilot asks ``p_d = clip(bank_gain (phi_target - phi), +-roll_rate)``, the way a
  pilot flies a rate-command law to an attitude; after its last segment the pilot keeps flying the
  wings-level target for ``settle_time`` and then lets go of the stick (the laws hold the bank).

Sign conventions: roll right wing down positive, pitch nose up positive, pedal as the rudder (positive
trailing edge left, nose left), speed faster positive. The pilot is a held block at its sample time; a
manoeuvre switches at the first major step at or after its switching time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..blocks._base import TIME_TOLERANCE, compact, sample_time, scalar
from ..errors import AssemblyError, Location, Problem
from ..graph.block import Block, BlockContext, Params, register_block

#: the pilot's outputs (the demands the control laws read)
DEMANDS = ("roll_demand", "pitch_demand", "pedal", "speed_demand")
DEMAND_UNITS = ("rad/s", "rad/s", "rad", "m/s")

#: manoeuvre record types and what they act on
MANOEUVRES = {
    "manoeuvre.stick_step": "stick",
    "manoeuvre.stick_doublet": "stick",
    "manoeuvre.pedal_step": "pedal",
    "manoeuvre.pedal_doublet": "pedal",
    "manoeuvre.speed_step": "speed_demand",
    "manoeuvre.turn": "bank",
    "manoeuvre.bank_to_bank": "bank",
}


@dataclass
class Manoeuvre:
    """One attached manoeuvre record: its type and per-run parameters ``(n_runs,)``, and its text choices."""

    record_id: str
    type_name: str
    values: dict[str, np.ndarray]
    texts: dict[str, str]
    location: Location

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]


def _on(t, start, end, h):
    """Per run: ``start <= t < end`` with a tolerance of a billionth of a step (``t = k h`` rounding)."""
    eps = TIME_TOLERANCE * h
    return (t >= start - eps) & (t < end - eps)


def open_loop(m: Manoeuvre, t: float, h: float) -> np.ndarray:
    """The demand of an open-loop manoeuvre at time ``t``, per run."""
    a, t0, enable = m["amplitude"], m["start"], m["enable"]
    if m.type_name.endswith("_step") or m.type_name == "manoeuvre.speed_step":
        d = m["duration"]
        end = np.where(d > 0, t0 + d, np.inf)
        return enable * np.where(_on(t, t0, end, h), a, 0.0)
    w = m["width"]  # a doublet: +a for width, -a for width
    return enable * (np.where(_on(t, t0, t0 + w, h), a, 0.0) - np.where(_on(t, t0 + w, t0 + 2 * w, h), a, 0.0))


def bank_target(m: Manoeuvre, t: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """``(active, target)`` of a bank manoeuvre at time ``t``, per run: whether it flies, and to what bank."""
    t0, bank, settle, enable = m["start"], m["bank"], m["settle_time"], m["enable"] > 0
    if m.type_name == "manoeuvre.turn":
        # roll in and hold for `duration`, then back to wings level
        end = t0 + m["duration"]
        target = np.where(_on(t, t0, end, h), bank, 0.0)
    else:  # bank_to_bank: +bank, -bank, ... for `hold` each, `reversals` rolls after the first
        hold = m["hold"]
        segments = m["reversals"] + 1.0
        end = t0 + segments * hold
        k = np.floor((t - t0 + TIME_TOLERANCE * h) / np.where(hold > 0, hold, 1.0))
        sign = np.where(np.mod(k, 2.0) == 0, 1.0, -1.0)
        target = np.where(_on(t, t0, end, h), sign * bank, 0.0)
    active = enable & _on(t, t0, end + settle, h)
    return active, target


@register_block
class Pilot(Block):
    """The pilot of the benchmark scenarios: the sum of the attached manoeuvres (see the module docstring).

    Input: ``phi`` (rad), the measured bank angle the closed-loop manoeuvres are flown on. Outputs
    :data:`DEMANDS`.
    """

    type_name = "pilot"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = sample_time(self)
        self.bank_gain = compact(scalar(self, "bank_gain", positive=True))
        self.roll_rate = compact(scalar(self, "roll_rate", positive=True))
        self.add_input("phi", (), "rad", "measured bank angle")
        for name, unit in zip(DEMANDS, DEMAND_UNITS):
            self.add_output(name, (), unit, feedthrough=("phi",) if name == "roll_demand" else ())
        self.manoeuvres = self._attached(ctx.attachments)
        from .. import kernels

        #: the compiled output (fes.kernels.laws.pilot_output): shapes, demand rows, parameters; or None
        self._kernel = self._kernel_tables() if kernels.enabled() else None
        if self._kernel is not None:
            from ..kernels.laws import pilot_output

            self._pilot_output = pilot_output  # (an import in the step costs a microsecond or two)

    def _kernel_tables(self):
        from ..kernels import laws as kl

        n = self.n_runs
        shapes, rows = [], []
        mpar = np.zeros((len(self.manoeuvres), n, 6))
        for j, m in enumerate(self.manoeuvres):
            kind = MANOEUVRES[m.type_name]
            if kind == "bank":
                shapes.append(kl.SHAPE_TURN if m.type_name == "manoeuvre.turn" else kl.SHAPE_BANK_TO_BANK)
                rows.append(-1)
                cols = {kl.M_AMP: "bank", kl.M_SETTLE: "settle_time",
                        kl.M_LENGTH: "duration" if m.type_name == "manoeuvre.turn" else "hold"}
                if m.type_name != "manoeuvre.turn":
                    cols[kl.M_REVERSALS] = "reversals"
            else:
                step = m.type_name.endswith("_step")
                shapes.append(kl.SHAPE_STEP if step else kl.SHAPE_DOUBLET)
                if kind == "stick":
                    kind = "roll_demand" if m.texts.get("axis", "roll") == "roll" else "pitch_demand"
                rows.append(DEMANDS.index(kind))
                cols = {kl.M_AMP: "amplitude", kl.M_LENGTH: "duration" if step else "width"}
            cols.update({kl.M_START: "start", kl.M_ENABLE: "enable"})
            for c, name in cols.items():
                mpar[j, :, c] = m[name]
        return np.array(shapes, dtype=np.int64), np.array(rows, dtype=np.int64), mpar

    def _attached(self, attachments) -> list[Manoeuvre]:
        out, problems = [], []
        for a in attachments:
            rec = a.record
            if rec.type not in MANOEUVRES:
                problems.append(Problem(rec.location, f"{rec.id!r} ({rec.type}) targets the pilot {self.name!r}, "
                                        f"which flies manoeuvres only ({', '.join(sorted(MANOEUVRES))})",
                                        "attachment"))
                continue
            values, texts = {}, {}
            for k, v in a.params.items():
                if isinstance(v, str):
                    texts[k] = v
                else:
                    values[k] = np.broadcast_to(np.asarray(v, dtype=float).reshape(len(v), -1)[:, 0],
                                                (self.n_runs,))
            out.append(Manoeuvre(rec.id, rec.type, values, texts, rec.location))
        if problems:
            raise AssemblyError(problems)
        return out

    def output(self, t, x, z, u):
        if self._kernel is not None:
            out = np.empty((4, self.n_runs))
            shapes, rows, mpar = self._kernel
            self._pilot_output(float(t), float(self.sample_time), TIME_TOLERANCE, shapes, rows, mpar,
                               np.ascontiguousarray(u["phi"], dtype=float), self.bank_gain, self.roll_rate, out)
            return dict(zip(DEMANDS, out))
        n, h = self.n_runs, self.sample_time
        out = {k: np.zeros(n) for k in DEMANDS}
        flying = np.zeros(n, dtype=bool)
        target = np.zeros(n)
        for m in self.manoeuvres:
            kind = MANOEUVRES[m.type_name]
            if kind == "bank":
                active, tgt = bank_target(m, t, h)
                target = np.where(active & ~flying, tgt, target)  # the first active one flies
                flying |= active
            elif kind == "stick":
                axis = m.texts.get("axis", "roll")
                out["roll_demand" if axis == "roll" else "pitch_demand"] += open_loop(m, t, h)
            else:
                out[kind] += open_loop(m, t, h)
        if flying.any():
            phi = np.asarray(u["phi"], dtype=float)
            p = np.clip(self.bank_gain * (target - phi), -self.roll_rate, self.roll_rate)
            out["roll_demand"] += np.where(flying, p, 0.0)
        return out

    def describe(self):
        d = super().describe()
        d.update(manoeuvres=[m.record_id for m in self.manoeuvres])
        return d
