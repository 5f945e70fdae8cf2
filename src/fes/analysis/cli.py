"""``fes trim``, ``fes linearise`` and ``fes plants``: the aircraft's trim, linear models and plant grid."""

from __future__ import annotations

import json
import sys

import numpy as np

from ..db.cli import add_db_option
from ..errors import UsageError
from ..paths import output_file


def register(sub) -> None:
    p = sub.add_parser("trim", help="trim the aircraft at a flight condition",
                       description="Trim the aircraft record in straight and level flight, a steady climb or "
                       "a coordinated turn, and print the trim (angles in deg, surfaces in rad, throttles in "
                       "RCAM units). Points outside the aircraft's validity envelope are refused.")
    _trim_arguments(p)
    p.add_argument("--json", action="store_true", help="print the trim as JSON")
    p.set_defaults(func=_trim_command)

    p = sub.add_parser("linearise", help="linearise the aircraft about a trim and write the model",
                       description="Trim as `fes trim` does, linearise about the trim (central differences) and "
                       "write the state-space model (A B C D and the names of states, inputs and outputs) to "
                       ".npz or .mat; print its modes.")
    _trim_arguments(p)
    p.add_argument("--reduce", choices=("full", "longitudinal", "lateral"), default="full",
                   help="which model to write (default full)")
    p.add_argument("--step", type=float, default=1e-6, help="relative finite-difference step (default 1e-6)")
    p.add_argument("-o", "--output", required=True, help="output file, .npz or .mat")
    p.set_defaults(func=_linearise_command)

    p = sub.add_parser("plants", help="build the flight-envelope grid of linear plants (HDF5)",
                       description="Trim and linearise every point of a flight-envelope grid record (true "
                       "airspeed x altitude x mass x CG), drop the points outside the envelope or without a "
                       "trim, and write the surviving plants with their trim values to HDF5.")
    p.add_argument("--grid", default="grid_default", help="grid record id (default grid_default)")
    add_db_option(p)
    p.add_argument("-o", "--output", required=True, help="output HDF5 file (.h5)")
    p.add_argument("--quiet", action="store_true", help="no summary")
    p.set_defaults(func=_plants_command)


def _trim_arguments(p) -> None:
    p.add_argument("--aircraft", default="rcam", help="aircraft record id (default rcam)")
    speed = p.add_mutually_exclusive_group(required=True)
    speed.add_argument("--tas", type=float, help="true airspeed (m/s)")
    speed.add_argument("--cas", type=float, help="calibrated airspeed (m/s)")
    speed.add_argument("--mach", type=float, help="Mach number")
    p.add_argument("--altitude", type=float, required=True, help="altitude (m)")
    p.add_argument("--mass", type=float, default=None, help="mass (kg; default: the record's)")
    p.add_argument("--xcg", type=float, default=None, help="CG x position, fraction of cbar")
    p.add_argument("--zcg", type=float, default=None, help="CG z position, fraction of cbar")
    climb = p.add_mutually_exclusive_group()
    climb.add_argument("--gamma", type=float, default=0.0, help="flight path angle (deg, climb positive)")
    climb.add_argument("--climb-rate", type=float, default=None, help="rate of climb (m/s)")
    p.add_argument("--turn-rate", type=float, default=0.0, help="turn rate (deg/s, right positive)")
    p.add_argument("--lateral", choices=("wings_level", "zero_sideslip", "coordinated"), default=None,
                   help="lateral condition (default: wings level straight, coordinated in a turn)")
    p.add_argument("--density", choices=("isa", "constant"), default=None,
                   help="air density: ISA at altitude, or RCAM's constant rho0 (default: the record's)")
    add_db_option(p)


def _aircraft(db, record_id: str):
    from ..aircraft.rcam import RcamConstants

    if record_id not in db:
        known = ", ".join(sorted(r.id for r in db.of_type("aircraft"))) or "(none)"
        raise UsageError(f"no aircraft record {record_id!r} in the database; aircraft: {known}")
    record = db[record_id]
    if record.type != "aircraft.rcam":
        raise UsageError(f"record {record_id!r} is of type {record.type!r}; trim knows aircraft.rcam records")
    return RcamConstants.from_record(record)


def _do_trim(args, on_failure: str = "raise"):
    from ..aircraft import atmosphere
    from ..db import load
    from .trim import trim_batch

    for name in ("tas", "cas", "mach", "mass", "xcg", "zcg"):
        v = getattr(args, name)
        if v is not None and not np.isfinite(v):
            raise UsageError(f"--{name} must be a finite number, got {v}")
    if args.mass is not None and not args.mass > 0:
        raise UsageError(f"--mass must be positive (kg), got {args.mass:g}")
    db = load(args.db)
    c = _aircraft(db, args.aircraft)
    if args.density is not None:
        c = c.replace(density_model=args.density)
    if args.mass is not None or args.xcg is not None or args.zcg is not None:
        c = c.at(mass=args.mass, xcg=args.xcg, zcg=args.zcg)
    if not np.isfinite(args.altitude) or not -1000.0 <= args.altitude <= 20000.0:
        raise UsageError(f"--altitude {args.altitude:g} m: the standard atmosphere of FES covers -1000 to 20000 m")
    if args.tas is not None:
        tas = args.tas
    elif args.cas is not None:
        tas = float(atmosphere.tas_from_cas(args.cas, args.altitude))
    else:
        tas = float(args.mach * atmosphere.speed_of_sound(args.altitude))
    if not tas > 0:
        raise UsageError("the airspeed must be positive")
    if args.climb_rate is not None:
        if abs(args.climb_rate) >= tas:
            raise UsageError(f"--climb-rate {args.climb_rate:g} m/s is not below the airspeed {tas:g} m/s")
        gamma = float(np.arcsin(args.climb_rate / tas))
    else:
        gamma = float(np.deg2rad(args.gamma))
    turn = float(np.deg2rad(args.turn_rate))
    result = trim_batch(c, tas, args.altitude, gamma=gamma, turn_rate=turn, lateral=args.lateral,
                        on_failure=on_failure)
    return db, c, result


def _trim_command(args) -> int:
    # with --json, a point without a trim is an answer too: ok false, its reason code and message (exit 2)
    _, _, result = _do_trim(args, on_failure="report" if args.json else "raise")
    point = result.point(0)
    point["aircraft"] = args.aircraft
    if args.json:
        if not point["ok"]:
            point["message"] = str(result.message[0])
        print(json.dumps(point, indent=2))
        return 0 if point["ok"] else 2
    rows = [
        ("true airspeed", f"{point['tas']:.3f} m/s (CAS {point['cas']:.3f} m/s, Mach {point['mach']:.4f})"),
        ("altitude", f"{point['altitude']:.1f} m"),
        ("mass, xcg", f"{point['mass']:.0f} kg, {point['xcg']:.4f} cbar"),
        ("flight path, turn rate", f"{point['gamma_deg']:.4f} deg, {point['turn_rate_deg_s']:.4f} deg/s"),
        ("alpha, beta", f"{point['alpha_deg']:.6f} deg, {point['beta_deg']:.6f} deg"),
        ("theta, phi", f"{point['theta_deg']:.6f} deg, {point['phi_deg']:.6f} deg"),
        ("tailplane", f"{point['tailplane_rad']:.7f} rad"),
        ("aileron dA, rudder", f"{point['aileron_rad']:.7f} rad, {point['rudder_rad']:.7f} rad"),
        ("throttle", ", ".join(f"{t:.7f}" for t in point["throttle"]) + " (RCAM units)"),
        ("residual", f"{point['residual']:.3g}"),
    ]
    width = max(len(k) for k, _ in rows)
    print(f"trim of {args.aircraft}:")
    for k, v in rows:
        print(f"  {k:<{width}}  {v}")
    return 0


def _linearise_command(args) -> int:
    from . import linearise as lin

    if not (np.isfinite(args.step) and 0 < args.step <= 0.1):
        raise UsageError(f"--step is a relative finite-difference step, above 0 and at most 0.1, got {args.step:g}")
    output_file(args.output)
    _, _, result = _do_trim(args)
    sys_full = lin.linearise(result, step=args.step, name=args.aircraft)
    model = {"full": sys_full, "longitudinal": lin.longitudinal(sys_full), "lateral": lin.lateral(sys_full)}
    chosen = model[args.reduce]
    point = result.point(0)
    meta = {k: point[k] for k in ("tas", "altitude", "mass", "xcg", "alpha_deg", "theta_deg", "tailplane_rad",
                                  "residual")}  # fmt: skip
    meta["throttle"] = np.array(point["throttle"])
    meta["trim_state"] = result.state[0]
    meta["trim_controls"] = result.controls[0]
    lin.save(chosen, args.output, metadata=meta)
    print(f"{args.reduce} model of {args.aircraft} at {point['tas']:g} m/s, {point['altitude']:g} m: "
          f"{chosen.nstates} states, {chosen.ninputs} inputs, {chosen.noutputs} outputs -> {args.output}")
    lateral = ("roll", "dutch_roll", "spiral", "lateral")
    blocks = {"full": "u w q theta and v p r phi blocks", "longitudinal": "u w q theta block",
              "lateral": "v p r phi block"}[args.reduce]
    print(f"  rigid-body modes (eigenvalues of the model's {blocks}, without the position and engine states):")
    for name, mode in lin.modes(sys_full).items():
        if args.reduce == "full" or (args.reduce == "lateral") == name.startswith(lateral):
            print(f"  {name:<16} {_format_eig(mode)}")
    return 0


def _format_eig(mode: dict) -> str:
    ev = mode["eigenvalue"]
    if abs(ev.imag) > 0:
        return f"{ev.real:.4f} +- {abs(ev.imag):.4f}j  (wn {mode['wn']:.4f} rad/s, zeta {mode['zeta']:.4f})"
    return f"{ev.real:.4f}  (time constant {mode['time_constant']:.3f} s)"


def _plants_command(args) -> int:
    from ..db import load
    from .envelope import GRID_TYPE, Grid, build_plants, write_plants

    output_file(args.output)
    db = load(args.db)
    if args.grid not in db or db[args.grid].type != GRID_TYPE:
        known = ", ".join(sorted(r.id for r in db.of_type(GRID_TYPE))) or "(none)"
        raise UsageError(f"no grid record {args.grid!r} in the database; grids: {known}")
    grid = Grid.from_record(db[args.grid])
    c = _aircraft(db, grid.aircraft)
    plants = build_plants(c, grid)
    path = write_plants(args.output, plants, database_hash=db.content_hash)
    if not args.quiet:
        total = int(np.prod(grid.shape))
        print(f"{grid.name}: {len(plants)} of {total} points trimmed and linearised -> {path}")
        for reason, count in plants.dropped.items():
            print(f"  dropped {count:4d}  {reason}")
        sys.stdout.flush()
    return 0
