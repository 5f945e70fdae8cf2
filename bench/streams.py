"""The per-run random streams, seeded and drawn, against numpy's own objects, printed as JSON.

A block's noise is one stream per run, ``Generator(PCG64(SeedSequence(seed, spawn_key=(run, stream))))``
(:class:`fes.graph.block.RunStreams`), and every chunk of a campaign seeds its runs' streams anew (27 streams in
the bench's scenario). For each batch size, timed in turn within each repeat:

- seeding: :func:`fes.kernels.random.seeded_states` (all runs in one compiled loop) against numpy's objects
  built run by run and their states read back (what ``RunStreams`` did before);
- drawing: :func:`fes.kernels.random.normals` (all runs in one loop) against each run's numpy Generator
  filling its own row (``standard_normal(out=...)``), both from the same states, made before the clock starts.

Both sides give the same bits, which the script checks. Figures are medians of the repeats; ``ratio`` is the
peer's time over FES's.

Usage: ``python bench/streams.py [--sizes 64 512 2048] [--steps 64] [--repeats 7]``
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numpy as np

from fes.graph.block import stream_id
from fes.kernels import random as kr

SEED = 20261224
STREAM = stream_id("sen_p.noise")


def seed_numpy(runs: np.ndarray) -> np.ndarray:
    return np.stack([kr.state_words(np.random.PCG64(np.random.SeedSequence(SEED, spawn_key=(int(r), STREAM))))
                     for r in runs])  # fmt: skip


def seed_fes(runs: np.ndarray) -> np.ndarray:
    return kr.seeded_states(SEED, runs, STREAM)


def draw_numpy(gens: list, steps: int) -> np.ndarray:
    out = np.empty((len(gens), steps))
    for g, row in zip(gens, out):
        g.standard_normal(out=row)
    return out.T


def draw_fes(states: np.ndarray, steps: int) -> np.ndarray:
    out = np.empty((steps, states.shape[0], 1))
    kr.normals(states, out)
    return out[:, :, 0]


def timed(fn, *args) -> tuple[float, np.ndarray]:
    t0 = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - t0, out


def measure(n: int, steps: int, repeats: int) -> dict:
    runs = np.arange(n)
    draw_fes(seed_fes(runs[:2]), 2)  # compiled (or loaded from the cache) before timing
    times = {"seed_fes": [], "seed_numpy": [], "draw_fes": [], "draw_numpy": []}
    same = True
    for _ in range(repeats):
        states = seed_fes(runs)  # both draw from the same states, their objects made before the clock starts
        gens = [np.random.Generator(kr.bit_generator_at(w)) for w in states]
        for name, fn, args in (("seed_numpy", seed_numpy, (runs,)), ("seed_fes", seed_fes, (runs,)),
                               ("draw_numpy", draw_numpy, (gens, steps)), ("draw_fes", draw_fes, (states, steps))):
            t, out = timed(fn, *args)
            times[name].append(t)
            if name.endswith("numpy"):
                want = out
            else:
                same &= bool(np.array_equal(out, want))
    med = {k: statistics.median(v) for k, v in times.items()}
    return {"n_runs": n, "steps": steps,
            "seeding": {"fes_s": med["seed_fes"], "peer_s": med["seed_numpy"], "fes_us_per_run": med["seed_fes"] / n * 1e6,
                        "peer_us_per_run": med["seed_numpy"] / n * 1e6, "ratio": med["seed_numpy"] / med["seed_fes"]},
            "drawing": {"fes_ns_per_normal": med["draw_fes"] / (n * steps) * 1e9,
                        "peer_ns_per_normal": med["draw_numpy"] / (n * steps) * 1e9,
                        "ratio": med["draw_numpy"] / med["draw_fes"]},
            "same_bits": same}  # fmt: skip


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[64, 512, 2048])
    p.add_argument("--steps", type=int, default=64, help="normals drawn per run (a sensor's refill: 64)")
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args(argv)
    results = [measure(n, args.steps, args.repeats) for n in args.sizes]
    print(json.dumps({"benchmark": "streams", "machine": platform.processor() or platform.machine(),
                      "numpy": np.__version__, "peer": "numpy's SeedSequence, PCG64 and Generator, run by run",
                      "results": results}, indent=2))
    return 0 if all(r["same_bits"] for r in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
