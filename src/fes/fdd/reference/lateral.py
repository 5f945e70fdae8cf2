"""The design model of the global reference filters: RCAM's lateral motion at a trim, as a python-control
system.

Both global designs (:mod:`.hinf`, :mod:`.kalman`) start from the same linear model, built from the database
the way a design team would build it: trim the aircraft record at a scenario's initial condition (its nominal
mass and CG), linearise and keep the lateral-directional part.

States of the aircraft part
    ``v p r phi`` (m/s, rad/s, rad/s, rad). Heading ``psi`` is dropped: nothing lateral depends on it, and its
    pole at s = 0 would make the plant part unstable (an H-infinity filter cannot stabilise what its output
    does not drive).
Outputs
    ``beta p r phi ny`` (rad, rad/s, rad/s, rad, g): the filter's measured signals, in :data:`MEASUREMENTS`.
Inputs
    the five lateral commands of :data:`COMMANDS` through linear servo models, or the positions of the
    surfaces they drive (rad), in the seed paper's order (rudder, left inboard, right inboard, left outboard,
    right outboard aileron); the turbulence: body-axis gust ``gust_v`` (m/s) and rotational gusts ``gust_p
    gust_r`` (rad/s); and the fault ``f`` (rad), an additive deviation of the faulty surface's position from
    what its servo model makes of its command. The servos are not linear: at the benchmark's manoeuvres
    the aileron commands move faster than the 25 deg/s rate limit, which a linear servo model mistakes for
    a fault of several degrees. The H-infinity filter keeps the seed paper's linear servo models and lets an
    adaptive threshold absorb that error; the Kalman filter puts each command through the nominal servo
    loop first (:mod:`.servo`, rate limit and stops included) and reads the surface positions it gives.

One fault signal covers the three jamming cases of the left inboard aileron: a liquid jam (rod sensor bias b)
holds the panel at ``command - b`` (``f = -b``), a solid jam at its jam position, a disconnection at its
trail position (``f = position - modelled response``).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import control
import numpy as np

from ...errors import UsageError
from .servo import ServoFigures

#: the measured signals a global filter reads, in its input order (record.port on the bus)
MEASUREMENTS = ("sen_beta.measured", "sen_p.measured", "sen_r.measured", "sen_phi.measured", "sen_ny.measured")
#: the lateral commands a global filter reads, in its input order (the seed paper's: rudder, ail, air, aol, aor)
COMMANDS = ("fcl.rudder_cmd", "fcl.ail_li_cmd", "fcl.ail_ri_cmd", "fcl.ail_lo_cmd", "fcl.ail_ro_cmd")
#: per command: the aircraft model input it drives and the actuator record whose nominal servo it goes through
SERVOS = {
    "fcl.rudder_cmd": ("rudder", "act_rud"),
    "fcl.ail_li_cmd": ("ail_li", "act_ail_li"),
    "fcl.ail_ri_cmd": ("ail_ri", "act_ail_ri"),
    "fcl.ail_lo_cmd": ("ail_lo", "act_ail_lo"),
    "fcl.ail_ro_cmd": ("ail_ro", "act_ail_ro"),
}
STATES = ("v", "p", "r", "phi")
OUTPUTS = ("beta", "p", "r", "phi", "ny")
PANELS = ("ail_li", "ail_lo", "ail_ri", "ail_ro", "rudder")
#: turbulence inputs of the model: lateral gust velocity (m/s), rolling and yawing gust rates (rad/s)
GUSTS = ("gust_v", "gust_p", "gust_r")
#: the filter inputs: measurements, then commands
FILTER_INPUTS = MEASUREMENTS + COMMANDS
#: the shipped design model, relative to the shipped database folder
SHIPPED_MODEL = "designs/lateral_model.npz"


@dataclass
class LateralModel:
    """The lateral aircraft at one trim, with the nominal servo figures of the five lateral surfaces.

    Attributes
    ----------
    aircraft:
        Linear lateral aircraft, states :data:`STATES`, inputs ``ail_li ail_lo ail_ri ail_ro rudder gust_v
        gust_p gust_r`` (rad, m/s, rad/s), outputs :data:`OUTPUTS`; deviations from the trim.
    servos:
        Per actuator record of :data:`SERVOS`: its nominal figures (:class:`.servo.ServoFigures`).
    condition:
        The trim it was linearised at: ``trim`` (record id), ``tas`` (m/s), ``altitude`` (m), ``mass`` (kg),
        ``xcg`` (fraction of cbar).
    """

    aircraft: control.StateSpace
    servos: dict[str, ServoFigures]
    condition: dict = field(default_factory=dict)

    def servo(self, command: str) -> control.StateSpace:
        """The linear model of one servo, command -> position: ``exp(-T s) / (tau s + 1)``, the delay ``T`` as
        a first-order Pade approximation (rate limit and stops left out)."""
        model, act = SERVOS[command]
        fig = self.servos[act]
        num, den = control.pade(fig.delay, 1)
        lag = control.tf([1.0], [fig.time_constant, 1.0]) * control.tf(num, den)
        return control.ss(lag, inputs=[signal_name(command)], outputs=[model], name=f"servo_{model}")

    def plant(self, fault: str = "ail_li", servos: bool = False) -> control.StateSpace:
        """Surfaces (or commands), gusts and fault -> measured signals.

        Inputs: the positions of the surfaces the commands of :data:`COMMANDS` drive, in that order (named
        ``rudder ail_li ail_ri ail_lo ail_ro``), or with ``servos`` the commands themselves (named
        ``rudder_cmd ail_li_cmd ...``, :func:`signal_name`) through the linear servo models of :meth:`servo`;
        then the gusts :data:`GUSTS` (m/s, rad/s) and ``f`` (rad), the deviation of surface ``fault``'s
        position from its model. Outputs :data:`OUTPUTS`. Four aircraft states, and two per servo.
        """
        if fault not in PANELS:
            raise UsageError(f"fault surface {fault!r}: expected one of {', '.join(PANELS)}")
        surfaces = [SERVOS[c][0] for c in COMMANDS]
        labels = list(self.aircraft.input_labels)
        # the aircraft's inputs from [surfaces in command order, gusts, f]
        M = np.zeros((len(labels), len(surfaces) + len(GUSTS) + 1))
        for j, name in enumerate((*surfaces, *GUSTS)):
            M[labels.index(name), j] = 1.0
        M[labels.index(fault), -1] = 1.0
        A, B, C, D = (np.asarray(getattr(self.aircraft, k)) for k in "ABCD")
        ac = control.ss(A, B @ M, C, D @ M, states=list(self.aircraft.state_labels), inputs=[*surfaces, *GUSTS, "f"],
                        outputs=list(OUTPUTS), name="lateral_aircraft")
        if not servos:
            return ac
        inputs = [*map(signal_name, COMMANDS), *GUSTS, "f"]
        return control.interconnect([*(self.servo(c) for c in COMMANDS), ac], inplist=inputs, inputs=inputs,
                                    outlist=list(OUTPUTS), outputs=list(OUTPUTS), name="lateral_plant")


def _with_gust_rates(ac: control.StateSpace, trim) -> control.StateSpace:
    """``ac`` with the rolling and yawing gust rates ``gust_p gust_r`` (rad/s) as two more inputs.

    RCAM's aerodynamics see the rates relative to the air, ``p - p_g`` and ``r - r_g`` (MIL-F-8785C's
    rotational turbulence); their Jacobians at the trim come from central differences of the RCAM equations,
    as :mod:`fes.analysis.linearise` differentiates the other inputs.
    """
    from ...aircraft import rcam

    x0, u0, c = trim.state[:1], trim.controls[:1], trim.constants
    h = 1e-6
    cols_x, cols_y = [], []
    for axis in (0, 2):  # p_g, r_g
        g = np.zeros((2, 3))
        g[0, axis], g[1, axis] = h, -h
        ev = rcam.evaluate(np.repeat(x0, 2, 0), np.repeat(u0, 2, 0), c, gust_rates=g)
        out = rcam.outputs_of(np.repeat(x0, 2, 0), ev)
        cols_x.append((ev.xdot[0] - ev.xdot[1]) / (2 * h))
        cols_y.append(np.array([(out[n][0] - out[n][1]) / (2 * h) for n in OUTPUTS]))
    si = [rcam.STATE_NAMES.index(n) for n in ac.state_labels]
    Bg = np.stack(cols_x, axis=1)[si]
    Dg = np.stack(cols_y, axis=1)
    A, B, C, D = (np.asarray(getattr(ac, k)) for k in "ABCD")
    return control.ss(A, np.hstack([B, Bg]), C, np.hstack([D, Dg]), states=list(ac.state_labels),
                      inputs=[*ac.input_labels, "gust_p", "gust_r"], outputs=list(ac.output_labels), name=ac.name)


def signal_name(bus_signal: str) -> str:
    """A bus signal's name inside python-control systems (no dots): ``fcl.ail_li_cmd`` -> ``ail_li_cmd``."""
    return bus_signal.split(".", 1)[1] if bus_signal.startswith("fcl.") else bus_signal.replace(".", "_")


def lateral_model(db, trim: str = "trim_rcam_design", heading: bool = False) -> LateralModel:
    """The design model at initial condition ``trim`` (an ``initial.trim`` record) of database ``db``.

    The aircraft the record links is trimmed at its nominal mass and CG at the record's airspeed and
    altitude (level flight, wings level) and linearised; ``heading`` keeps the heading state ``psi`` (to show
    the synthesis refusing it). The servo figures are the nominal ones of the actuator records of
    :data:`SERVOS` (those :data:`.servo.NOMINAL` repeats for the designs' defaults).
    """
    from ...aircraft.rcam import RcamConstants
    from ...analysis.linearise import linearise, reduce
    from ...analysis.trim import trim_batch

    if trim not in db:
        raise UsageError(f"no initial condition {trim!r} in the database")
    rec = db[trim]
    if rec.type != "initial.trim":
        raise UsageError(f"{trim!r} is a {rec.type} record, not an initial.trim")
    if float(rec.get("turn_rate", 0.0) or 0.0) != 0.0:
        raise UsageError(f"initial condition {trim!r} is a turn ({np.degrees(float(rec['turn_rate'])):g} deg/s): the "
                         "design model is the lateral motion about wings-level flight")
    links = rec.role_links("aircraft")
    if not links or links[0].to not in db:
        raise UsageError(f"initial condition {trim!r} links no aircraft record")
    aircraft = db[links[0].to]
    c = RcamConstants.from_record(aircraft)
    tas, altitude = float(rec["tas"]), float(rec["altitude"])
    result = trim_batch(c, tas, altitude, gamma=float(rec.get("gamma", 0.0)))
    full = linearise(result, name=aircraft.id)
    states = STATES + (("psi",) if heading else ())
    ac = reduce(full, states, PANELS[:4] + ("rudder", "gust_v"), OUTPUTS, name=f"{aircraft.id}_lateral")
    ac = _with_gust_rates(ac, result)
    servos = {}
    for _, act in SERVOS.values():
        if act not in db:
            raise UsageError(f"the design model needs actuator record {act!r}, which the database lacks")
        servos[act] = ServoFigures(*(float(db[act][k]) for k in ServoFigures.__dataclass_fields__))
    condition = {"trim": trim, "aircraft": aircraft.id, "tas": tas, "altitude": altitude,
                 "mass": float(aircraft["mass"]), "xcg": float(aircraft["xcg"])}
    return LateralModel(ac, servos, condition)


def save_model(model: LateralModel, path: str | Path) -> Path:
    """Write the design model as ``.npz``: the aircraft's ``A B C D`` with their names, the servo figures and the
    flight condition (JSON)."""
    ac = model.aircraft
    path = Path(path)
    np.savez(path, A=np.asarray(ac.A), B=np.asarray(ac.B), C=np.asarray(ac.C), D=np.asarray(ac.D),
             states=np.asarray(ac.state_labels, dtype=str), inputs=np.asarray(ac.input_labels, dtype=str),
             outputs=np.asarray(ac.output_labels, dtype=str),
             servos=np.asarray(json.dumps({k: asdict(v) for k, v in model.servos.items()}, sort_keys=True)),
             condition=np.asarray(json.dumps(model.condition, sort_keys=True)))
    return path


def load_model(path: str | Path) -> LateralModel:
    """Read a design model written by :func:`save_model`."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{path}: no such design model file (tools/synthesise_hinf.py writes it)")
    with np.load(path, allow_pickle=False) as f:
        names = {k: [str(s) for s in f[k]] for k in ("states", "inputs", "outputs")}
        ac = control.ss(f["A"], f["B"], f["C"], f["D"], states=names["states"], inputs=names["inputs"],
                        outputs=names["outputs"], name="lateral_aircraft")
        servos = {k: ServoFigures(**v) for k, v in json.loads(str(f["servos"])).items()}
        condition = json.loads(str(f["condition"]))
    return LateralModel(ac, servos, condition)


def shipped_model_path() -> Path:
    from ...db import shipped_database_dir

    return Path(shipped_database_dir()) / SHIPPED_MODEL
