"""``fes bench``: FES's speed against its peers, measured side by side in one run on this machine.

Measurements (each one JSON object with FES's figures, the peer's and the ratio):

``closed_loop``
    The full closed loop of the benchmark (scenario ``sc_fault_free``: RCAM at 100 Hz, 8 servo loops, 25
    sensors, the control laws at 50 Hz, moderate Dryden turbulence, the pilot's manoeuvres, and the seed
    paper's global H-infinity FDD design ``hinf_global``), N runs of T s split over one process per core, all
    processes simulating at once. ``flight_seconds_per_second`` = runs x T / wall time of the simulation
    (from the moment every process has assembled its runs; setup is reported apart). With
    ``--sensor-rate 50`` the sensors sample at the control laws' 50 Hz instead of the database's 100 Hz (a
    variant of the data, reported as such). The runs record the scenario's logged signals (54, float32 at
    50 Hz), as a campaign does. ``system_share`` is the share of the flight the processes spent in the
    operating system (on Linux, mostly the page faults of the logs' first touch) and ``minor_faults`` their
    count.
``closed_loop_unlogged`` (with ``--unlogged``)
    The same flight recording nothing, flown right after each logged one: like for like with JSBSim's
    flights, which record nothing either, and the share of the logged flight's wall time its recording took.
``jsbsim``
    JSBSim's A320 (C++), trimmed at 3000 ft and 220 kt in moderate turbulence, flights of the same T s at its
    own rate (120 Hz), one process per core, in flight-seconds per second; flown just before each size of the
    closed loop, in every round (``--rounds``), and the ratio the median of the rounds' ratios.
``hand_numpy``
    The same closed loop as one hand-vectorised numpy loop (:class:`fes.bench_peers.HandLoop`, every block on
    its numpy path), the same runs split the same way; its final states are checked against the engine's
    (``agreement``).
``plant_grid``
    Like for like with python-control: the 940 linear plants of the flight-envelope grid alone (14 states, 8
    inputs, 25 outputs, one per run) under an aileron doublet, every output logged, against a loop of
    python-control's ``c2d`` (zero-order hold) and ``forced_response`` over the same plants and held input
    (timed on a subset, scaled per plant), in seven rounds of both back to back, the ratio the median of the
    rounds'; the outputs agree to RK4's error. FES's time is the whole ``run`` call, the 113 MB of logs'
    allocation and first touch included (``loop_wall_s``: the engine's loop alone). Nothing reads the plants
    during the run, so the engine advances them many steps a call
    (:meth:`fes.graph.linear.LinearSubsystem.steps`).
``pseudolinear``
    The pseudo-linear assessment as the shipped campaign ``pseudolinear`` runs it: every plant of the
    flight-envelope grid (940 trimmed and linearised RCAM points, one per run) behind the nonlinear servo
    models, with the sensors, the control laws, the pilot's doublet, a solid jam at 2 s and the design
    ``hinf_global_pl``, 12 s in one process, against a loop of python-control's ``forced_response`` over the
    same plants alone (it cannot take the rest; timed on a subset, scaled per plant).
``memory``
    Peak resident memory of one process simulating the closed loop with the scenario's logging, against the
    number of runs.
``machine``
    The arithmetic the closed loop does per run-step (counted in the kernels' source) and the machine's
    measured peak (double-precision matrix product, one core), so a figure can be read as a fraction of it.

Every worker runs with BLAS and OpenMP pinned to one thread (as the campaign runner's workers do).
"""

from __future__ import annotations

import ast
import inspect
import json
import math
import multiprocessing as mp
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

SCENARIO = "sc_fault_free"
#: the scenario's base step (s): the aircraft at 100 Hz
BASE_STEP = 0.01
_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
            "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")  # fmt: skip


def register(sub) -> None:
    p = sub.add_parser("bench", help="measure FES's speed against its peers (JSBSim, numpy, python-control)",
                       description="Measure, side by side on this machine: the full closed loop in flight-seconds "
                       "per second against JSBSim's A320 and a hand-written numpy loop, the pseudo-linear "
                       "simulation of the plant grid against python-control, and peak memory against runs.")
    p.add_argument("--runs", type=int, nargs="+", default=[1024], help="closed-loop batch sizes (default 1024)")
    p.add_argument("--duration", type=float, default=60.0, help="flight time per run, s (default 60)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: one per core)")
    p.add_argument("--hand-duration", type=float, default=10.0,
                   help="flight time of the hand-numpy peer, s (default 10; its figure is per flight-second)")
    p.add_argument("--memory-runs", type=int, nargs="*", default=[64, 256, 1024], help="batch sizes for memory")
    p.add_argument("--skip", nargs="*", action="extend", default=[], choices=["jsbsim", "hand_numpy", "pseudolinear", "memory",
                                                             "machine"], help="measurements to leave out")
    p.add_argument("--sensor-rate", type=float, default=None, metavar="HZ",
                   help="also fly the closed loop with every sensor sampled at HZ (a variant of the data, e.g. 50)")
    p.add_argument("--unlogged", action="store_true",
                   help="also fly each closed loop recording nothing (like JSBSim's flights), right after it")
    p.add_argument("--rounds", type=int, default=1,
                   help="fly JSBSim and the closed loop in turn this many times; medians (default 1)")
    p.add_argument("--json", action="store_true", help="print the JSON only")
    p.set_defaults(func=_main)


# -- processes ---------------------------------------------------------------------------------------------------


def database():
    """The shipped database (the benchmark's design ``hinf_global`` is one of its reference designs)."""
    from .db import load

    return load()


def sensor_overrides(db, scenario: str, sample_time: float | None) -> dict:
    """``record.sample_time`` overrides putting every sensor of ``scenario`` at ``sample_time`` (s)."""
    if sample_time is None:
        return {}
    from .graph.assemble import assemble

    asm = assemble(db, scenario, 1, seed=0)
    return {f"{b}.sample_time": float(sample_time) for b, blk in asm.graph.blocks.items()
            if blk.type_name.startswith("sensor.")}


def _peak_rss_mb() -> float:
    """This process's peak resident memory (MB). On Linux from /proc (VmHWM, this program's own), since
    getrusage's ru_maxrss survives exec and would report a larger parent's peak in a spawned worker."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _system_time() -> tuple[float, int]:
    """This process's system CPU time (s) and minor page faults so far (0 where ``resource`` is missing)."""
    try:
        import resource
    except ImportError:  # (Windows has none)
        return 0.0, 0
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_stime, r.ru_minflt


def _closed_loop_worker(kind, runs, duration, seed, log, sensor_time, barrier, queue):
    try:
        from . import kernels
        from .bench_peers import DESIGN_ID, HandLoop
        from .graph.assemble import assemble
        from .graph.engine import Engine

        if kind != "engine":
            kernels.use("numpy")  # the hand loop calls the blocks' own numpy code
        t0 = time.perf_counter()
        db = database()
        asm = assemble(db, SCENARIO, len(runs), seed=seed, run_indices=runs, unit_points="random",
                       extra_members=[DESIGN_ID], overrides=sensor_overrides(db, SCENARIO, sensor_time))
        if kind == "engine":
            engine = Engine(asm.graph)
            names = _log_names(asm) if log else []
            engine.run(0.02, log=names)  # loads (or compiles) the kernels: setup, not flight
            setup = time.perf_counter() - t0
            if barrier is not None:
                barrier.wait()
            before = _system_time()
            res, wall = _timed_run(engine, duration, log=names, decimation=asm.scenario.decimation)
            state = res.final_state
        else:
            loop = HandLoop(asm)
            setup = time.perf_counter() - t0
            if barrier is not None:
                barrier.wait()
            before = _system_time()
            out = loop.run(duration)
            wall, state = out["wall_s"], out["state"]
        after = _system_time()
        queue.put({"runs": len(runs), "wall_s": wall, "setup_s": setup, "peak_rss_mb": _peak_rss_mb(),
                   "system_s": after[0] - before[0], "minor_faults": after[1] - before[1],
                   "finite": bool(np.isfinite(state).all())})
    except BaseException as exc:  # report, so the driver does not wait forever
        queue.put({"error": f"{type(exc).__name__}: {exc}"})


def _log_names(asm):
    import fnmatch

    outputs = [f"{b}.{p}" for b, blk in asm.graph.blocks.items() for p in blk.outputs]
    return [n for n in outputs if any(fnmatch.fnmatchcase(n, pat) for pat in asm.scenario.log)]


def _jsbsim_worker(n_flights, duration, barrier, queue):
    try:
        from .bench_peers import jsbsim_flight

        jsbsim_flight(1.0)  # load the model files once before the clock starts
        if barrier is not None:
            barrier.wait()
        flights = [jsbsim_flight(duration) for _ in range(n_flights)]
        queue.put({"flights": n_flights, "flight_s": sum(f["flight_s"] for f in flights),
                   "wall_s": sum(f["wall_s"] for f in flights), "rate_hz": flights[0]["rate_hz"]})
    except BaseException as exc:
        queue.put({"error": f"{type(exc).__name__}: {exc}"})


def _parallel(target, args_per_worker):
    """Run ``target(*args, barrier, queue)`` in one spawned process per entry, all released at once."""
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(len(args_per_worker))
    queue = ctx.Queue()
    saved = {k: os.environ.get(k) for k in _THREADS}
    os.environ.update({k: "1" for k in _THREADS})
    try:
        procs = [ctx.Process(target=target, args=(*a, barrier, queue)) for a in args_per_worker]
        for p in procs:
            p.start()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    results = [queue.get() for _ in procs]
    for p in procs:
        p.join()
    errors = [r["error"] for r in results if "error" in r]
    if errors:
        from .errors import FesError

        raise FesError("benchmark worker failed: " + "; ".join(errors))
    return results


def _split(n_runs, workers):
    return [a.tolist() for a in np.array_split(np.arange(n_runs), workers) if len(a)]


# -- measurements ------------------------------------------------------------------------------------------------


def closed_loop(n_runs: int, duration: float, workers: int, kind: str = "engine", seed: int = 0,
                log: bool = True, sensor_sample_time: float | None = None) -> dict:
    """The closed loop over ``workers`` processes: flight-seconds per second of the engine or the hand loop.
    ``sensor_sample_time`` (s) puts every sensor at that period instead of the database's."""
    parts = _split(n_runs, workers)
    res = _parallel(_closed_loop_worker, [(kind, p, duration, seed, log, sensor_sample_time) for p in parts])
    wall = max(r["wall_s"] for r in res)
    return {
        "n_runs": n_runs, "duration_s": duration, "workers": len(parts),
        "sensor_sample_time_s": sensor_sample_time,
        "flight_seconds_per_second": n_runs * duration / wall,
        "wall_s": wall, "setup_s": max(r["setup_s"] for r in res),
        "per_run_step_s": wall * len(parts) / (n_runs * duration / BASE_STEP),
        "peak_rss_mb_per_worker": max(r["peak_rss_mb"] for r in res),
        # the operating system's share of the flight: mostly the first touch of the logs' pages (the README)
        "system_share": float(np.mean([r["system_s"] / r["wall_s"] for r in res if r["wall_s"] > 0] or [0.0])),
        "minor_faults": sum(r["minor_faults"] for r in res),
        "all_finite": all(r["finite"] for r in res), "logged": bool(log),
    }  # fmt: skip


def jsbsim(duration: float, workers: int, flights: int = 16, repeats: int = 3) -> dict:
    """JSBSim's A320: ``flights`` flights of ``duration`` s per process, one process per core, ``repeats``
    times; the median rate (a repeat is a few seconds, and JSBSim's rate varies by 20 % from one to the
    next on a shared machine)."""
    rates = []
    for _ in range(repeats):
        res = _parallel(_jsbsim_worker, [(flights, duration)] * workers)
        rates.append(sum(r["flight_s"] for r in res) / max(r["wall_s"] for r in res))
    return {"model": "A320 (JSBSim, C++)", "flights": flights * workers, "duration_s": duration,
            "workers": workers, "rate_hz": res[0]["rate_hz"], "repeats": repeats,
            "flight_seconds_per_second": float(np.median(rates)), "repeat_rates": rates,
            "turbulence": "MIL-F-8785C Dryden, moderate"}  # fmt: skip


def agreement(n_runs: int = 8, duration: float = 3.0) -> dict:
    """The engine and the hand loop fly the same runs: their final states' largest relative difference."""
    from .bench_peers import DESIGN_ID
    from .bench_peers import agreement as _agreement

    return _agreement(database(), SCENARIO, DESIGN_ID, n_runs, duration)


def memory(sizes, duration: float = 5.0) -> list[dict]:
    """Peak resident memory (MB) of one process simulating ``duration`` s of the closed loop with the
    scenario's logging (its float32 traces grow with the duration; the noise buffers and states do not)."""
    out = []
    for n in sizes:
        r = _parallel(_closed_loop_worker, [("engine", list(range(n)), duration, 0, True, None)])[0]
        out.append({"n_runs": n, "duration_s": duration, "peak_rss_mb": r["peak_rss_mb"],
                    "per_run_kb": None})
    base = out[0]["peak_rss_mb"] if out else 0.0
    for o in out[1:]:
        o["per_run_kb"] = (o["peak_rss_mb"] - base) * 1024.0 / (o["n_runs"] - out[0]["n_runs"])
    return out


PSEUDOLINEAR_SCENARIO = "sc_pl_solid_jam"
PSEUDOLINEAR_DESIGN = "hinf_global_pl"


def assemble_pseudolinear(db, n: int):
    """The pseudo-linear assessment's closed loop over the grid's first ``n`` plants, one per run."""
    from .graph.assemble import assemble

    return assemble(db, PSEUDOLINEAR_SCENARIO, n, seed=509, unit_points="random",
                    overrides={"lti_plants.plant": np.arange(n, dtype=float)}, extra_members=[PSEUDOLINEAR_DESIGN])


def pseudolinear(n_plants: int | None = None, duration: float | None = None, control_plants: int = 16) -> dict:
    """The pseudo-linear assessment's closed loop over the grid's plants in one batch, against a
    python-control ``forced_response`` loop over the same plants (see the module docstring)."""
    import control

    from .graph.engine import Engine

    db = database()
    n = n_plants or 940
    asm = assemble_pseudolinear(db, n)
    plant = asm.graph.blocks["lti_plants"]
    duration = float(duration if duration is not None else asm.scenario.duration)
    h = float(asm.graph.base_step)
    engine = Engine(asm.graph)
    log = [name for name in _log_names(asm)]
    engine.run(0.05, log=log)  # kernels loaded: setup, not simulation
    res, t_eng = _timed_run(engine, duration, log=log, decimation=asm.scenario.decimation)
    steps = res.n_steps
    ns, ni = plant.A.shape[1], plant.B.shape[2]
    t = np.arange(steps + 1) * h
    u = _grid_inputs(t, ni)
    rows = np.arange(min(n, control_plants))
    t0 = time.perf_counter()
    for i in rows:
        control.forced_response(control.ss(plant.A[i], plant.B[i], plant.C[i], plant.D[i]), T=t, U=u)
    t_ctl = time.perf_counter() - t0
    eng_per = t_eng / (n * steps)
    ctl_per = t_ctl / (len(rows) * steps)
    return {"plants": n, "states": ns, "inputs": ni, "outputs": plant.C.shape[1], "duration_s": duration,
            "base_step_s": h, "scenario": PSEUDOLINEAR_SCENARIO, "design": PSEUDOLINEAR_DESIGN,
            "fes": {"wall_s": t_eng, "loop_wall_s": res.wall_time, "per_plant_step_s": eng_per,
                    "all_finite": bool(np.isfinite(res.final_state).all()),
                    "model": "plant, 8 nonlinear servo loops, 25 sensors, control laws, pilot, fault, FDD design"},
            "python_control": {"plants_timed": int(len(rows)), "wall_s": t_ctl, "per_plant_step_s": ctl_per,
                               "model": "the plant alone, under an aileron doublet"},
            "speedup": ctl_per / eng_per,
            "note": "FES simulates the whole closed loop of the assessment; python-control only the linear "
                    "plants, which is all it can take"}  # fmt: skip


def _timed_run(engine, duration: float, **kwargs):
    """``engine.run(duration, **kwargs)`` and the wall time of the whole call (s): the run's set-up and its logs'
    allocation and first touch included, as a peer's time includes its own arrays (the result's
    ``wall_time`` is the loop's alone)."""
    t0 = time.perf_counter()
    res = engine.run(duration, **kwargs)
    return res, time.perf_counter() - t0


def _grid_inputs(t: np.ndarray, n_inputs: int) -> np.ndarray:
    """The aileron doublet of :func:`pseudolinear`'s python-control peer, (n_inputs, T) at the times ``t``."""
    u = np.zeros((n_inputs, t.size))
    doublet = np.radians(2.0) * (((t >= 3.0) & (t < 5.0)) * 1.0 - ((t >= 5.0) & (t < 7.0)))
    u[:4] = doublet * np.array([1.0, 1.0, -1.0, -1.0])[:, None]  # the aileron panels, antisymmetric
    return u


def plant_grid(n_plants: int | None = None, duration: float = 12.0, control_plants: int = 16,
               repeats: int = 7) -> dict:
    """Like for like with python-control: the grid's linear plants alone (14 states, 8 inputs, 25 outputs,
    one per run) under the aileron doublet, every output logged every 0.01 s, against a loop of python-control's
    ``c2d`` and ``forced_response`` over the same plants and input; their outputs compared. Each of ``repeats``
    rounds times both back to back; the figures are medians, the ratio the median of the rounds' ratios (the
    machine's speed drifts by a factor of two within minutes, and the two respond to it differently)."""
    import control

    from .graph import Engine, Graph
    from .graph.testing import PerRun, make_block

    db = database()
    n = n_plants or 940
    asm = assemble_pseudolinear(db, n)
    plant = asm.graph.blocks["lti_plants"]
    A, B, C, D = (np.ascontiguousarray(getattr(plant, k)[:n]) for k in "ABCD")
    h = BASE_STEP
    ni = B.shape[2]
    gains = _grid_inputs(np.array([4.0]), ni)[:, 0] / np.radians(2.0)  # the panels' signs
    g = Graph(base_step=h)

    def mk(type_name, name, params):
        return make_block(type_name, name, params, n_runs=n, base_step=h, use_catalogue=False)

    g.add(mk("source.doublet", "doublet", {"amplitude": np.radians(2.0), "start_time": 3.0, "width": 2.0,
                                           "bias": 0.0}))
    g.add(mk("math.mux", "one", {"n": 1}))
    g.add(mk("math.matrix_gain", "panels", {"K": gains.reshape(ni, 1)}))
    g.add(mk("dynamics.state_space", "plant", {"A": PerRun(A), "B": PerRun(B), "C": PerRun(C), "D": PerRun(D),
                                               "x0": 0.0}))
    g.connect("doublet.y", "one.in1")
    g.connect("one.y", "panels.u")
    g.connect("panels.y", "plant.u")
    engine = Engine(g)
    engine.run(0.05, log=["plant.y"])  # kernels loaded: setup, not simulation
    rows = np.arange(min(n, control_plants))
    walls, loops, ctl_walls = [], [], []
    for _ in range(repeats):  # in turn, so that other load on the machine falls on both alike
        res = None  # the last round's logs released before this run allocates its own
        res, wall = _timed_run(engine, duration, log=["plant.y"])
        walls.append(wall)
        loops.append(res.wall_time)
        t = np.arange(res.n_steps + 1) * h
        u = _grid_inputs(t, ni)
        t0 = time.perf_counter()  # the input held over each step, as python-control simulates a sampled system
        ys = [control.forced_response(control.c2d(control.ss(A[i], B[i], C[i], D[i]), h, "zoh"), T=t, U=u).outputs
              for i in rows]
        ctl_walls.append(time.perf_counter() - t0)
    steps = res.n_steps
    t_eng, t_ctl = float(np.median(walls)), float(np.median(ctl_walls))
    round_ratios = [(c / len(rows)) / (e / n) for e, c in zip(walls, ctl_walls)]
    y_eng = np.asarray(res.signals["plant.y"], dtype=float)[rows]  # (plants, T, 25)
    y_ctl = np.stack(ys).transpose(0, 2, 1)
    scale = np.abs(y_ctl).max(axis=1, keepdims=True) + 1e-12
    eng_per, ctl_per = t_eng / (n * steps), t_ctl / (len(rows) * steps)
    return {"plants": n, "duration_s": duration, "base_step_s": h, "repeats": repeats,
            "fes": {"wall_s": t_eng, "loop_wall_s": float(np.median(loops)), "per_plant_step_s": eng_per,
                    "integrator": "RK4, inputs held"},
            "python_control": {"plants_timed": int(len(rows)), "wall_s": t_ctl, "per_plant_step_s": ctl_per,
                               "integrator": "c2d (zero-order hold, exact) and forced_response"},
            "speedup": float(np.median(round_ratios)), "round_ratios": round_ratios,
            "max_difference_relative_to_peak": float(np.max(np.abs(y_eng - y_ctl) / scale)),
            "note": "the same plants and held input in both: the outputs differ by RK4's error and the "
                    "log's float32; FES's time is the whole run call, its logs' allocation included: the first "
                    "round's run maps their 113 MB anew, the later ones reuse that mapping as repeated runs of a "
                    "process do (round_ratios[0] is the first's)"}  # fmt: skip


# -- the machine's arithmetic ------------------------------------------------------------------------------------


def _count_flops(fn) -> int:
    """Arithmetic operations in the source of a kernel (binary and unary operators; a call of a math function,
    the library's or :mod:`fes.kernels.elementary`'s, counts as one), without following calls."""
    tree = ast.parse(inspect.getsource(inspect.unwrap(getattr(fn, "py_func", fn))))
    n = 0
    for node in ast.walk(tree):
        if isinstance(node, ast.BinOp) or (isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub)):
            n += 1
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and getattr(
                node.func.value, "id", "") in ("math", "_el") and not node.func.attr.endswith("_ok"):
            n += 1
    return n


def flops_per_run_step(design_cost: dict | None = None) -> dict:
    """Operations per run and base step of the closed loop, counted in the kernels' source (RCAM: four
    evaluations, the outputs and the RK4 combination; each sensor hit and servo step; the Dryden step; the
    control laws at 50 Hz; the pilot), plus the FDD design's linear filter from its size (``design_cost``:
    states, inputs, outputs, as its ``describe()`` gives them)."""
    from .kernels import interp as ki
    from .kernels import laws as kl
    from .kernels import rcam as kr
    from .kernels import servo as ks
    from .kernels import wind as kw

    # one evaluation: the model, the ISA pressure and temperature, and the attitude's sin and cos (the RK4
    # stages take those from the step's by a short series: counted as the full calls)
    ev = (_count_flops(kr._evaluate) + _count_flops(kr._dynamics) + _count_flops(kr._rotation)
          + _count_flops(kr._air_velocity) + _count_flops(kr._pressure) + _count_flops(kr._temperature)
          + _count_flops(kr._attitude))
    outputs_extra = _count_flops(kr.outputs)
    rk4_combine = 14 * (2 + 2 + 2 + 6)  # the stage states and the final combination, per state
    sensor = _count_flops(ks.sensor_hits)
    servo = _count_flops(ks.servo_steps)
    wind = (_count_flops(kw._filters) + _count_flops(kw._scales) + _count_flops(ki.interp)
            + 2 * (_count_flops(kw._pair) + _count_flops(kw._phi1_chi)))
    laws = (_count_flops(kl.law_update) + 9 * _count_flops(ki.interp)) / 2  # 50 Hz
    pilot = 5 * _count_flops(kl.pilot_output) // 2  # five manoeuvres, about half of the body each
    cost = design_cost or {"states": 15, "inputs": 10, "outputs": 2}
    n, m, p = cost["states"], cost["inputs"], cost["outputs"]
    design = 2 * (n + p) * (n + m) + 20 * m  # the filter's products, and the servo models and envelope
    total = 4 * ev + outputs_extra + rk4_combine + 25 * sensor + 8 * servo + wind + laws + pilot + design
    return {"rcam_evaluation": ev, "rcam_outputs_extra": outputs_extra, "rk4_combination": rk4_combine,
            "sensor_hit": sensor, "servo_step": servo, "dryden_step": wind, "control_laws_per_step": laws,
            "pilot": pilot, "design": design, "total": int(round(total)),
            "note": "a transcendental function (sin, atan2, exp, pow) counts as one operation, though it is some "
                    "15-40 of them; both sides of a branch or a select are counted"}  # fmt: skip


def _design_cost() -> dict:
    """The benchmark design's size (states, inputs, outputs), as it describes itself."""
    from .bench_peers import DESIGN_ID
    from .graph.assemble import assemble

    asm = assemble(database(), SCENARIO, 1, seed=0, extra_members=[DESIGN_ID])
    return asm.graph.blocks[DESIGN_ID].describe()["cost"]


def machine_peak(size: int = 1536, repeats: int = 3) -> dict:
    """Double-precision peak of one core, measured: a matrix product (BLAS, one thread), in flop/s."""
    code = ("import numpy as np, time; a=np.random.rand({n},{n}); b=np.random.rand({n},{n}); a@b; "
            "ts=[]\nfor _ in range({r}):\n t=time.perf_counter(); a@b; ts.append(time.perf_counter()-t)\n"
            "print(2*{n}**3/min(ts))").format(n=size, r=repeats)
    import subprocess

    env = dict(os.environ, **{k: "1" for k in _THREADS})
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return {"dgemm_flops_per_s_one_core": float(out.stdout.strip()), "matrix_size": size}


def environment() -> dict:
    from . import kernels

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    env = {"python": platform.python_version(), "numpy": np.__version__, "cpu": cpu, "cores": os.cpu_count(),
           "platform": platform.platform(), "kernels": kernels.mode()}
    try:
        import numba

        env["numba"] = numba.__version__
    except ImportError:
        pass
    return env


def _median_round(results: list[dict]) -> dict:
    """The round whose ``flight_seconds_per_second`` is the median (the lower of the middle two), with every
    round's rate in ``round_rates``; an error where no round has a rate."""
    ok = [r for r in results if "flight_seconds_per_second" in r]
    if not ok:
        return results[0]
    rates = [r["flight_seconds_per_second"] for r in ok]
    mid = dict(ok[int(np.argsort(rates)[(len(rates) - 1) // 2])])
    if len(results) > 1:
        mid["round_rates"] = rates
    return mid


def _paired_ratios(flights: list[dict], peers: list[dict]) -> list[float] | None:
    """Each round's FES flight over that round's JSBSim flight; None where a JSBSim round has no rate (it
    failed, or was skipped)."""
    if not peers or not all("flight_seconds_per_second" in p for p in peers):
        return None
    return [f["flight_seconds_per_second"] / p["flight_seconds_per_second"] for f, p in zip(flights, peers)]


def _put_ratios(m: dict, ratios: list[float] | None) -> bool:
    """Into measurement ``m``: the median of the rounds' ``ratios`` (and, from two rounds on, the rounds'
    own); whether there were any."""
    if ratios is None:
        return False
    m["ratio"] = float(np.median(ratios))
    if len(ratios) > 1:
        m["round_ratios"] = ratios
    return True


def _unlogged(logged: list[dict], bare: list[dict], peers: list[dict]) -> dict:
    """The ``closed_loop_unlogged`` measurement from the rounds' flights recording nothing (``bare``), each flown
    right after the logged one of its round and paired with the same JSBSim flight."""
    fes = _median_round(bare)
    shares = [1.0 - a["flight_seconds_per_second"] / b["flight_seconds_per_second"] for a, b in zip(logged, bare)]
    m = {"measurement": "closed_loop_unlogged", "flight_seconds_per_second": fes["flight_seconds_per_second"],
         "fes": fes, "logging_share": float(np.median(shares)),
         "note": "the closed loop recording nothing, like JSBSim's flights; closed_loop records the scenario's "
                 "logged signals, as a campaign does"}  # fmt: skip
    if _put_ratios(m, _paired_ratios(bare, peers)) and len(shares) > 1:
        m["round_logging_shares"] = shares
    return m


def run(runs=(1024,), duration=60.0, workers=None, hand_duration=10.0, memory_runs=(64, 256, 1024), skip=(),
        progress=None, sensor_rate: float | None = None, rounds: int = 1, unlogged: bool = False) -> dict:
    """Every measurement; the JSON object ``fes bench --json`` prints. The closed loop and JSBSim are flown in
    ``rounds`` alternating rounds (medians); with ``unlogged``, each closed-loop flight once more recording
    nothing, right after it."""
    workers = workers or os.cpu_count() or 1
    say = progress or (lambda msg: None)
    report = {"benchmark": "fes bench", "scenario": SCENARIO, "environment": environment(), "measurements": []}
    # Rounds of JSBSim then FES, at every size a JSBSim of its own just before, so that a drift of the
    # machine's speed (by half within a minute, at times) falls on both alike; the figures are the medians over
    # rounds, the ratio the median of each round's ratio.
    peers, flights, bare = {n: [] for n in runs}, {n: [] for n in runs}, {n: [] for n in runs}
    for r in range(rounds):
        tag = f" (round {r + 1} of {rounds})" if rounds > 1 else ""
        for n in runs:
            if "jsbsim" not in skip:
                say(f"JSBSim A320{tag} ...")
                try:
                    peers[n].append(jsbsim(duration, workers, repeats=3 if rounds == 1 else 1))
                except Exception as exc:  # JSBSim is in the bench extra
                    peers[n].append({"error": f"{type(exc).__name__}: {exc}"})
            say(f"closed loop, {n} runs x {duration:g} s{tag} ...")
            flights[n].append(closed_loop(n, duration, workers))
            if unlogged:
                say(f"closed loop, {n} runs x {duration:g} s, nothing logged{tag} ...")
                bare[n].append(closed_loop(n, duration, workers, log=False))
    for n in runs:
        js = _median_round(peers[n]) if peers[n] else None
        fes = _median_round(flights[n])
        m = {"measurement": "closed_loop", "flight_seconds_per_second": fes["flight_seconds_per_second"],
             "fes": fes, "peer": js, "targets": {"min": 10.0, "goal": 30.0}}  # fmt: skip
        if _put_ratios(m, _paired_ratios(flights[n], peers[n])):
            m["targets"]["met"] = m["ratio"] >= 10.0
        report["measurements"].append(m)
        if unlogged:
            report["measurements"].append(_unlogged(flights[n], bare[n], peers[n]))
        if sensor_rate:
            say(f"closed loop, {n} runs x {duration:g} s, sensors at {sensor_rate:g} Hz ...")
            var = closed_loop(n, duration, workers, sensor_sample_time=1.0 / sensor_rate)
            v = {"measurement": "closed_loop_sensor_rate", "sensor_rate_hz": sensor_rate,
                 "flight_seconds_per_second": var["flight_seconds_per_second"], "fes": var, "peer": js,
                 "note": "a variant of the data: every sensor sampled at this rate instead of the database's"}
            if js and "flight_seconds_per_second" in js:
                v["ratio"] = var["flight_seconds_per_second"] / js["flight_seconds_per_second"]
            report["measurements"].append(v)
        if "hand_numpy" not in skip:
            say(f"hand-written numpy loop, {n} runs x {hand_duration:g} s ...")
            hand = closed_loop(n, hand_duration, workers, kind="hand")
            report["measurements"].append({
                "measurement": "hand_numpy", "n_runs": n,
                "flight_seconds_per_second": fes["flight_seconds_per_second"], "fes": fes, "peer": hand,
                "ratio": fes["flight_seconds_per_second"] / hand["flight_seconds_per_second"],
                "agreement": agreement(),
            })  # fmt: skip
    if "pseudolinear" not in skip:
        say("plant grid against python-control ...")
        grid = plant_grid()
        report["measurements"].append({"measurement": "plant_grid", "fes": grid["fes"], "peer": grid["python_control"],
                                       "ratio": grid["speedup"], "round_ratios": grid["round_ratios"],
                                       "targets": {"min": 100.0, "met": grid["speedup"] >= 100},
                                       "details": grid})  # fmt: skip
        say("pseudo-linear assessment's closed loop against python-control ...")
        pl = pseudolinear()
        report["measurements"].append({"measurement": "pseudolinear", "fes": pl["fes"], "peer": pl["python_control"],
                                       "ratio": pl["speedup"], "details": pl,
                                       "note": "not like for like (the whole closed loop against the plants "
                                               "alone), so no target: the 100x is the plant grid's"})  # fmt: skip
    if "memory" not in skip and memory_runs:
        say("peak memory ...")
        report["measurements"].append({"measurement": "memory", "points": memory(memory_runs)})
    if "machine" not in skip:
        say("machine peak ...")
        flops = flops_per_run_step(_design_cost())
        peak = machine_peak()
        mach = {"measurement": "machine", "flops_per_run_step": flops, "peak": peak}
        loops = [m for m in report["measurements"] if m["measurement"] == "closed_loop"]
        if loops:
            best = max(loops, key=lambda m: m["flight_seconds_per_second"])
            achieved = best["flight_seconds_per_second"] / BASE_STEP * flops["total"]
            mach["closed_loop_flops_per_s"] = achieved
            mach["fraction_of_peak"] = achieved / (peak["dgemm_flops_per_s_one_core"] * workers)
        report["measurements"].append(mach)
    return report


def _main(args) -> int:
    from .errors import UsageError

    if any(n < 1 for n in args.runs) or not (math.isfinite(args.duration) and args.duration > 0):
        raise UsageError("--runs must be >= 1 and --duration > 0")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be at least 1, not {args.workers}")
    if not (math.isfinite(args.hand_duration) and args.hand_duration > 0):
        raise UsageError(f"--hand-duration must be > 0, not {args.hand_duration}")
    if args.rounds < 1:
        raise UsageError(f"--rounds must be >= 1, not {args.rounds}")
    if any(n < 1 for n in args.memory_runs):
        raise UsageError(f"--memory-runs must be batch sizes of at least 1, not {' '.join(map(str, args.memory_runs))}")
    if args.sensor_rate is not None:
        # a sensor's period is a whole number of the scenario's base steps (0.01 s: 100, 50, 33.3.., 25 Hz ...)
        steps = BASE_STEP * args.sensor_rate
        whole = math.isfinite(steps) and steps > 0 and abs(1.0 / steps - round(1.0 / steps)) < 1e-9
        if not whole:
            raise UsageError(f"--sensor-rate {args.sensor_rate:g}: the sensors' period must be a whole number of "
                             f"base steps ({BASE_STEP:g} s): {1 / BASE_STEP:g} Hz divided by 1, 2, 3 ...")
    say = None if args.json else (lambda msg: print(msg, file=sys.stderr, flush=True))
    report = run(args.runs, args.duration, args.workers, args.hand_duration, args.memory_runs, args.skip, say,
                 args.sensor_rate, args.rounds, args.unlogged)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    for m in report["measurements"]:
        kind = m["measurement"]
        if kind == "closed_loop":
            peer = m["peer"] or {}
            ratio = (f"{m['ratio']:.1f}x JSBSim, {peer.get('flight_seconds_per_second', float('nan')):,.0f}"
                     if "ratio" in m else f"JSBSim: {peer['error']}" if peer.get("error") else "JSBSim not flown")
            print(f"closed loop  {m['fes']['n_runs']:5d} runs: {m['flight_seconds_per_second']:10,.0f} flight-s/s  "
                  f"({ratio}; "
                  f"{100 * m['fes'].get('system_share', 0.0):.0f} % system time)")
        elif kind == "closed_loop_unlogged":
            ratio = f"{m['ratio']:.1f}x JSBSim, " if "ratio" in m else ""
            print(f"  nothing logged: {m['flight_seconds_per_second']:10,.0f} flight-s/s  ({ratio}logging took "
                  f"{100 * m['logging_share']:.0f} % of the logged flight)")
        elif kind == "closed_loop_sensor_rate":
            ratio = f"  ({m['ratio']:.1f}x JSBSim)" if "ratio" in m else ""
            print(f"  sensors at {m['sensor_rate_hz']:g} Hz: {m['flight_seconds_per_second']:10,.0f} flight-s/s{ratio}")
        elif kind == "hand_numpy":
            print(f"hand numpy   {m['n_runs']:5d} runs: {m['peer']['flight_seconds_per_second']:10,.0f} flight-s/s  "
                  f"(engine {m['ratio']:.2f}x; agree to {m['agreement']['max_relative_difference']:.1e})")
        elif kind == "plant_grid":
            print(f"plant grid   {m['details']['plants']:5d} plants: {m['ratio']:,.0f}x python-control c2d + "
                  f"forced_response, the first round {m['round_ratios'][0]:,.0f}x (agree to "
                  f"{m['details']['max_difference_relative_to_peak']:.1e})")
        elif kind == "pseudolinear":
            print(f"pseudolinear {m['details']['plants']:5d} plants: {m['ratio']:,.0f}x python-control "
                  f"forced_response on the plants alone (the closed loop against them)")
        elif kind == "memory":
            for p in m["points"]:
                print(f"memory       {p['n_runs']:5d} runs: {p['peak_rss_mb']:8.0f} MB peak")
        elif kind == "machine":
            f = m.get("fraction_of_peak")
            print(f"machine: {m['flops_per_run_step']['total']} flop per run-step; one-core peak "
                  f"{m['peak']['dgemm_flops_per_s_one_core'] / 1e9:.1f} Gflop/s"
                  + (f"; closed loop at {100 * f:.2f} % of the cores' peak" if f is not None else ""))
    return 0
