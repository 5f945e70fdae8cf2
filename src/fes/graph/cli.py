"""``fes simulate`` and ``fes plot``."""

from __future__ import annotations

import fnmatch
import math
import os
import sys
from pathlib import Path

from ..db.cli import add_db_option
from ..errors import AssemblyError, FesError, UsageError
from ..paths import HDF5_SUFFIXES, output_file
from ..plugins import add_plugin_option, import_plugins


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate a scenario for a batch of runs and write an HDF5 file",
                       description="Simulate SCENARIO from the database for N runs in lock-step. With no --runs "
                       "the nominal run is simulated (no uncertainty, no noise).")
    p.add_argument("scenario", help="scenario record id (fes scenarios lists them)")
    p.add_argument("--runs", type=int, default=None, help="number of Monte Carlo runs (uncertainties drawn)")
    p.add_argument("--seed", type=int, default=0, help="campaign seed (default 0)")
    p.add_argument("--duration", type=float, default=None, help="simulated time in s (default: the scenario's)")
    p.add_argument("--log", nargs="+", default=None, metavar="SIGNAL",
                   help="signals block.port to log (default: the scenario's list; glob patterns allowed)")
    p.add_argument("--decimation", type=int, default=None, help="log every Nth base step")
    add_db_option(p)
    add_plugin_option(p)
    p.add_argument("-o", "--output", required=True, help="output HDF5 file")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_simulate)

    p = sub.add_parser("plot", help="plot signals of simulation files against time",
                       description="Plot SIGNALs (block.port, glob patterns allowed) of one or more simulation "
                       "files, every run overlaid, one colour per file (e.g. nominal against faulty).")
    p.add_argument("items", nargs="+", metavar="FILE.h5|SIGNAL")
    p.add_argument("-o", "--output", required=True, help="figure file (.png, .pdf, .svg)")
    p.add_argument("--title", default=None)
    p.set_defaults(func=_plot)


def _simulate(args) -> int:
    import numpy as np

    from ..db import load
    from .assemble import abstract_problem, assemble, resolve_scenario
    from .engine import Engine
    from .io import write_simulation

    output_file(args.output, suffixes=HDF5_SUFFIXES)
    import_plugins(args.plugin)
    db = load(args.db)
    runs = args.runs
    if runs is not None and runs < 1:
        raise UsageError("--runs must be at least 1")
    if args.decimation is not None and args.decimation < 1:
        raise UsageError(f"--decimation must be at least 1 (every base step), got {args.decimation}")
    nominal = runs is None
    base = abstract_problem(db, args.scenario)
    if base is not None:  # a base may well assemble (what it leaves open has defaults), but is not a scenario
        raise AssemblyError([base])
    sc = resolve_scenario(db, args.scenario)
    asked = sc.duration if args.duration is None else args.duration
    if not (math.isfinite(asked) and asked > 0):
        raise UsageError(f"duration must be a positive number of seconds, got {asked}")
    steps = round(asked / sc.base_step)  # what the engine flies: whole base steps
    if steps < 1:
        raise UsageError(f"--duration {asked:g} s is shorter than the scenario's base step ({sc.base_step:g} s)")
    flown = steps * sc.base_step
    duration = asked if math.isclose(flown, asked, rel_tol=1e-9) else flown  # (the number as given, if whole)
    decimation = args.decimation or sc.decimation
    patterns = args.log if args.log is not None else sc.log
    n_log = steps // decimation + 1
    _check_memory(runs or 1, n_log, len(patterns))  # at least a value per pattern: before sampling the runs
    asm = assemble(db, args.scenario, runs or 1, seed=args.seed, unit_points=None if nominal else "random")
    outputs = {f"{b}.{p}": blk.outputs[p] for b, blk in asm.graph.blocks.items() for p in blk.outputs}
    log = _match(patterns, list(outputs)) if patterns else []
    _check_memory(runs or 1, n_log, sum(int(np.prod(outputs[n].shape, dtype=int)) for n in log))
    engine = Engine(asm.graph)
    progress = None if args.quiet or not sys.stderr.isatty() else _progress_bar(engine)
    result = engine.run(duration, log=log, decimation=decimation, progress=progress)
    units = {n: outputs[n].unit for n in log}
    path = write_simulation(
        args.output, result, scenario=sc.id, seed=args.seed, duration=duration,
        decimation=decimation, database_hash=db.content_hash, nominal=nominal,
        units=units, parameters=asm.values,
    )
    n_div = int(np.count_nonzero(result.diverged))
    if not args.quiet:
        rate = result.n_runs * duration / max(result.wall_time, 1e-9)
        rounded = "" if duration == asked else f" ({asked:g} s rounded to whole {sc.base_step:g} s steps)"
        print(f"{sc.id}: {result.n_runs} run(s) x {duration:g} s{rounded} in {result.wall_time:.2f} s "
              f"({rate:,.0f} flight-s/s), {len(log)} signals -> {path}" + (f"; {n_div} diverged" if n_div else ""))
        if n_div:
            first = int(np.argmin(np.where(result.diverged, result.diverged_time, np.inf)))
            print(f"  the first: run {int(result.run_indices[first])} {result.divergence(first)}")
    return 0


#: what a run takes besides its logs, roughly (bytes): its parameters, states, signals and noise streams
#: (fes bench's memory measurement: some 40 KB a run)
_PER_RUN_BYTES = 40_000


def _check_memory(runs: int, n_log: int, values_per_sample: int) -> None:
    """Refuse a flight whose logs (float32) and runs would need more memory than the machine has at all."""
    need = runs * (n_log * values_per_sample * 4 + _PER_RUN_BYTES)
    try:
        have = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):  # a platform without these: nothing to compare with
        return
    if need > have:
        raise UsageError(f"{runs} run(s) of {n_log} logged samples of {values_per_sample} values would need some "
                         f"{need / 1e9:,.3g} GB, more than this machine's {have / 1e9:,.3g} GB: fewer --runs, a "
                         "shorter --duration, a larger --decimation or fewer --log signals")


def _match(patterns, names, then: str = "") -> list[str]:
    """The ``names`` each of ``patterns`` matches, pattern after pattern (in the order asked for); a pattern that
    matches none is refused, all of them in one message, ``then`` after it."""
    out, unmatched = [], []
    for pat in patterns:
        hits = [n for n in names if fnmatch.fnmatchcase(n, pat)]
        if not hits:
            unmatched.append(pat)
        out.extend(h for h in hits if h not in out)
    if unmatched:
        raise UsageError(f"no signal matches {' '.join(map(repr, unmatched))}{then}")
    return out


def _progress_bar(engine):
    from tqdm import tqdm

    bar = {"bar": None}

    def update(k, n):
        if bar["bar"] is None:
            bar["bar"] = tqdm(total=n, unit="step", leave=False)
        bar["bar"].n = k
        bar["bar"].refresh()
        if k >= n:
            bar["bar"].close()

    return update


def _plot(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from .io import read_simulation

    files = [read_simulation(i) for i in args.items if Path(i).suffix.lower() in (".h5", ".hdf5")]
    patterns = [i for i in args.items if Path(i).suffix.lower() not in (".h5", ".hdf5")]
    if not files:
        raise UsageError("give at least one simulation file (.h5)")
    if not patterns:
        raise UsageError("give at least one signal (block.port or a glob pattern); the files hold: "
                         + ", ".join(files[0].signal_names[:20]))
    # every pattern must match (not one panel fewer without a word: a signal the flight did not log, --log it)
    held = list(dict.fromkeys(n for f in files for n in f.signal_names))
    names = _match(patterns, held, " (a signal the simulation did not log: fes simulate --log it); the files hold: "
                   + ", ".join(files[0].signal_names))
    panels = []  # (signal, component index or None)
    shapes = {}
    for n in names:
        for f in files:
            if n in f.signal_names:
                shapes[n] = f.signal(n).shape[2:]
                break
        comps = int(np.prod(shapes[n])) if shapes[n] else 0
        panels.extend([(n, None)] if comps == 0 else [(n, c) for c in range(comps)])
    # the constrained layout keeps the title above the first panel and its legend
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 1.9 * len(panels) + 0.8), sharex=True, squeeze=False,
                             layout="constrained")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for fi, f in enumerate(files):
        colour = colours[fi % len(colours)]
        label = f"{f.path.stem} ({'nominal' if f.attrs.get('nominal') else str(f.attrs.get('n_runs')) + ' runs'})"
        cache = {}
        labelled = False
        for ax, (n, c) in zip(axes[:, 0], panels):
            if n not in f.signal_names:
                continue
            data = cache.setdefault(n, f.signal(n))
            y = data.reshape(data.shape[0], data.shape[1], -1)[:, :, c] if c is not None else data
            lw = 1.6 if y.shape[0] == 1 else 0.6
            alpha = 1.0 if y.shape[0] == 1 else max(0.15, 1.0 / np.sqrt(y.shape[0]))
            for r in range(y.shape[0]):
                first = r == 0 and not labelled
                ax.plot(f.time, y[r], color=colour, lw=lw, alpha=alpha, label=label if first else None)
            labelled = True
            unit = f.unit(n)
            ax.set_ylabel(f"{n}{'' if c is None else f'[{c}]'}" + (f"\n[{unit}]" if unit else ""), fontsize=8)
            ax.grid(True, lw=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    handles, labels = [], []
    for ax in axes[:, 0]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    if handles:
        axes[0, 0].legend(handles, labels, fontsize=8, loc="best")
    fig.suptitle(args.title or ", ".join(dict.fromkeys(str(f.attrs.get("scenario")) for f in files)), fontsize=10)
    out = Path(args.output)
    if not out.suffix:  # matplotlib would write OUT.png: say so, and write what it says
        out = out.with_suffix(".png")
    try:
        fig.savefig(out, dpi=130)
    except (ValueError, OSError) as exc:
        raise FesError(f"cannot write {out}: {exc}") from None
    plt.close(fig)
    print(f"{len(panels)} panel(s) -> {out}")
    return 0

