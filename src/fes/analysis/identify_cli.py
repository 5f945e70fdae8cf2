"""``fes identify``: least-squares identification of ``[A B]`` from a simulated flight.

An identification case (record type ``identification.state_space``) names the flight (a scenario), the
signals of the states, their rates and the commanded inputs, and the nominal lags of the inputs' actuators.
The command simulates the scenario's nominal run (no noise), samples the signals at every base step in float64
(an engine observer, not the float32 logs), passes the commands through the nominal lags and solves

- ``--method ls``: batch least squares (:func:`fes.analysis.identification.identify_state_space`), with the
  regression's condition number;
- ``--method sls``: sequential least squares (:class:`~fes.analysis.identification.RecursiveLeastSquares`,
  ``--forgetting``), with the time after which every estimate stays within 1 % of its final value;
  ``-o FILE.h5`` writes the estimates' histories as a simulation file for ``fes plot`` (signals
  ``sls.A11 .. sls.B42``).
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass

import numpy as np

from ..db.cli import add_db_option
from ..errors import FesError, UsageError
from ..paths import HDF5_SUFFIXES, output_file

CASE_TYPE = "identification.state_space"


def register(sub) -> None:
    p = sub.add_parser(
        "identify", help="identify [A B] of a linear model by least squares on a simulated flight",
        description="Simulate the flight of an identification case (its nominal run, no noise) and identify "
        "dx/dt = A x + B u by batch (ls) or sequential (sls) least squares. CASE is an identification record or "
        "the aircraft record one of them links to (fes identify b747).")
    p.add_argument("case", help="identification record id, or the aircraft it identifies")
    p.add_argument("--method", choices=("ls", "sls"), default="ls", help="batch (ls, default) or sequential (sls)")
    p.add_argument("--forgetting", type=float, default=None,
                   help="sls: forgetting factor per sample in (0, 1] (default 1: remember everything)")
    p.add_argument("--tolerance", type=float, default=None,
                   help="sls: relative tolerance of the convergence time (default 0.01)")
    p.add_argument("--scenario", default=None, help="identify from this scenario instead of the case's")
    p.add_argument("--duration", type=float, default=None, help="simulated time in s (default: the scenario's)")
    add_db_option(p)
    p.add_argument("-o", "--output", default=None, help="sls: write the estimates' histories to this HDF5 file")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_identify)


def find_case(db, name: str):
    """The identification record ``name``, or the one that links to the record ``name`` as its aircraft."""
    cases = db.of_type(CASE_TYPE)
    if name in db and db[name].type == CASE_TYPE:
        return db[name]
    if name not in db:
        known = ", ".join(sorted({c.id for c in cases} | {l.to for c in cases for l in c.role_links("aircraft")}))
        raise UsageError(f"no record {name!r} in the database; identification cases and their aircraft: "
                         f"{known or '(none)'}")
    linked = [c for c in cases if any(l.to == name for l in c.role_links("aircraft"))]
    if len(linked) != 1:
        what = "no identification case links" if not linked else f"{len(linked)} identification cases link"
        raise UsageError(f"{what} to {name!r} as its aircraft; give the case: "
                         + (", ".join(sorted(c.id for c in linked)) or ", ".join(sorted(c.id for c in cases))))
    return linked[0]


@dataclass
class Flight:
    """A flight sampled for identification: float64 arrays with the run axis first, at every base step."""

    scenario: str
    time: np.ndarray  # (N,) s
    states: np.ndarray  # (1, N, n)
    rates: np.ndarray  # (1, N, n)
    commands: np.ndarray  # (1, N, m)
    input_lags: np.ndarray  # (m,) s
    sample_time: float


def fly(db, case, scenario: str | None = None, duration: float | None = None) -> Flight:
    """Simulate the case's flight (the scenario's nominal run, or ``scenario``'s) and sample its signals."""
    from ..graph.assemble import assemble
    from ..graph.engine import Engine

    if scenario is None:
        links = case.role_links("scenario")
        if len(links) != 1:
            raise UsageError(f"identification case {case.id!r} must link to one scenario (role scenario)")
        scenario = links[0].to
    asm = assemble(db, scenario, 1)
    graph = asm.graph
    inputs = str(case["inputs"]).split()
    names = [str(case["states"]), str(case["rates"]), *inputs]
    for n in names:
        block, _, port = n.rpartition(".")
        b = graph.blocks.get(block)
        if b is None or port not in b.outputs:
            raise FesError(f"identification case {case.id!r} ({case.location}): signal {n!r} is not an output of "
                           f"scenario {scenario!r}")
    n_states = graph.blocks[names[0].rpartition(".")[0]].outputs[names[0].rpartition(".")[2]].shape
    n_rates = graph.blocks[names[1].rpartition(".")[0]].outputs[names[1].rpartition(".")[2]].shape
    if len(n_states) != 1 or n_states != n_rates:
        raise FesError(f"identification case {case.id!r}: states and rates must be vectors of the same size, got "
                       f"shapes {n_states} and {n_rates}")
    for n in inputs:
        if graph.blocks[n.rpartition(".")[0]].outputs[n.rpartition(".")[2]].shape != ():
            raise FesError(f"identification case {case.id!r}: input {n!r} must be a scalar signal")
    lags = np.asarray(case["input_lags"], dtype=float).reshape(-1)
    if lags.shape != (len(inputs),):
        raise FesError(f"identification case {case.id!r}: input_lags gives {lags.size} time constants for "
                       f"{len(inputs)} inputs")
    samples: dict[str, list] = {n: [] for n in names}

    def observe(k, t, signals):
        for n in names:
            samples[n].append(np.array(signals[n], dtype=float))

    T = asm.scenario.duration if duration is None else float(duration)
    if not (np.isfinite(T) and T > 0):
        raise UsageError(f"duration must be positive, got {T}")
    engine = Engine(graph)
    engine.run(T, observers=[observe])
    h = engine.h
    x = np.stack(samples[names[0]], axis=1)
    xd = np.stack(samples[names[1]], axis=1)
    u = np.stack([np.stack(samples[n], axis=1) for n in inputs], axis=2)
    return Flight(scenario, np.arange(x.shape[1]) * h, x, xd, u, lags, h)


def _identify(args) -> int:
    from ..db import load
    from . import identification as ident

    if args.method != "sls":
        given = [o for o, v in (("--forgetting", args.forgetting), ("--tolerance", args.tolerance)) if v is not None]
        if given:
            raise UsageError(f"{' and '.join(given)} appl{'ies' if len(given) == 1 else 'y'} to the sequential "
                             f"estimate (--method sls), not to --method {args.method}")
    args.forgetting = 1.0 if args.forgetting is None else args.forgetting
    args.tolerance = 0.01 if args.tolerance is None else args.tolerance
    if not (0 < args.forgetting <= 1):
        raise UsageError(f"--forgetting must be in (0, 1], got {args.forgetting}")
    if not args.tolerance > 0:
        raise UsageError(f"--tolerance must be positive, got {args.tolerance}")
    if args.output and args.method != "sls":
        raise UsageError("-o/--output writes the estimates' histories of --method sls")
    if args.output:
        output_file(args.output, suffixes=HDF5_SUFFIXES)
    db = load(args.db)
    case = find_case(db, args.case)
    flight = fly(db, case, args.scenario, args.duration)
    time, x, xd, h, scenario = flight.time, flight.states, flight.rates, flight.sample_time, flight.scenario
    u = ident.lagged(flight.commands, flight.input_lags, h)
    n, m = x.shape[2], u.shape[2]
    X = ident.state_space_regression(x, u)
    fit = ident.least_squares(X, xd)
    result = {
        "case": case.id, "scenario": scenario, "method": args.method, "sample_time": h,
        "samples": int(x.shape[1]), "duration": float(time[-1]),
        "states": _names(case, "state_names", n, "x"), "inputs": _names(case, "input_names", m, "u"),
        "condition_number": float(fit.condition[0]), "rank": int(fit.rank[0]),
    }
    if args.method == "ls":
        A, B = ident.split_state_space(fit.theta, n)
        result["residual_rms"] = fit.residual_rms[0].tolist()
    else:
        history = ident.sequential_least_squares(X, xd, forgetting=args.forgetting)
        A, B = ident.split_state_space(history[:, -1], n)
        conv = ident.convergence_time(time, history, rtol=args.tolerance)
        result.update(forgetting=args.forgetting, tolerance=args.tolerance,
                      converged_after=None if np.isnan(conv[0]) else float(conv[0]))
        if args.output:
            _write_history(args.output, time, history, n, m, scenario, db, h)
            result["output"] = str(args.output)
    result["A"], result["B"] = A[0].tolist(), B[0].tolist()
    aircraft = case.role_links("aircraft")
    if aircraft and aircraft[0].to in db and {"A", "B"} <= set(db[aircraft[0].to].parameters):
        A0 = np.asarray(db[aircraft[0].to]["A"], dtype=float)
        B0 = np.asarray(db[aircraft[0].to]["B"], dtype=float)
        if A0.shape == A[0].shape and B0.shape == B[0].shape:
            nz = B0 != 0
            result["reference"] = {"record": aircraft[0].to, "A": A0.tolist(), "B": B0.tolist(),
                                   "A_max_abs_error": float(np.max(np.abs(A[0] - A0))),
                                   "B_max_rel_error": float(np.max(np.abs(B[0][nz] - B0[nz]) / np.abs(B0[nz]))),
                                   "B_max_abs_error_of_zeros": float(np.max(np.abs(B[0][~nz]), initial=0.0))}
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        _print_text(result, sys.stdout)
    return 0


def _names(case, param: str, k: int, stem: str) -> list[str]:
    names = str(case.get(param, "") or "").split()
    return names if len(names) == k else [f"{stem}{i + 1}" for i in range(k)]


def _write_history(path, time, history, n, m, scenario, db, h) -> None:
    from ..graph.engine import SimulationResult
    from ..graph.io import write_simulation
    from .identification import split_state_space

    A, B = split_state_space(history, n)  # (1, K, n, n), (1, K, n, m)
    signals = {}
    for i in range(n):
        for j in range(n):
            signals[f"sls.A{i + 1}{j + 1}"] = A[:, :, i, j].astype(np.float32)
        for j in range(m):
            signals[f"sls.B{i + 1}{j + 1}"] = B[:, :, i, j].astype(np.float32)
    res = SimulationResult(time=time, signals=signals, run_indices=np.zeros(1, dtype=np.int64),
                           diverged=np.zeros(1, dtype=bool), diverged_time=np.full(1, np.nan),
                           diverged_signal=[""], base_step=h, n_steps=len(time) - 1)
    write_simulation(path, res, scenario=scenario, seed=0, duration=float(time[-1]), decimation=1,
                     database_hash=db.content_hash, nominal=True, units={k: "1" for k in signals})


def _print_text(r: dict, out) -> None:
    w = out.write
    w(f"{r['case']}: {r['method']} on {r['scenario']} ({r['samples']} samples, {r['sample_time']:g} s)\n")
    w(f"condition number {r['condition_number']:.4g} (rank {r['rank']} of {len(r['states']) + len(r['inputs'])})\n")
    for name, cols in (("A", r["states"]), ("B", r["inputs"])):
        w(f"{name} " + " ".join(f"{c:>14}" for c in cols) + "\n")
        for s, row in zip(r["states"], r[name]):
            w(f"{s:<6}" + " ".join(f"{v:14.6g}" for v in row) + "\n")
    ref = r.get("reference")
    if ref:
        w(f"against {ref['record']}: A max abs error {ref['A_max_abs_error']:.3g}, B max relative error "
          f"{ref['B_max_rel_error']:.3g}\n")
    if r["method"] == "sls":
        conv = r["converged_after"]
        w("every estimate within {:g} % of its final value from t = {} s\n".format(
            100 * r["tolerance"], "never" if conv is None else f"{conv:g}"))
