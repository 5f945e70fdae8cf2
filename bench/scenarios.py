"""Closed-loop speed of a benchmark scenario (pilot, control laws, 8 servos, RCAM, 25 sensors, turbulence), and
what it makes the default assessment campaign cost, printed as JSON.

FES simulates the runs of a batch in lock-step, so a batch costs little more than one run; the peer is the
same scenario simulated one run at a time (as a simulator without batching runs a Monte Carlo campaign),
timed in the same process. CPU time (``time.process_time``) is reported beside the wall time, since a
machine shared with other jobs stretches the wall time.

Usage: ``python bench/scenarios.py [--scenario sc_ail_li_solid_jam] [--duration 10] [--sizes 1 25 256]``
"""

from __future__ import annotations

import argparse
import json
import platform
import time

from fes.db import load
from fes.graph.assemble import assemble
from fes.graph.engine import Engine


def simulate(db, scenario, n, duration, seed=0):
    t0 = time.perf_counter()
    asm = assemble(db, scenario, n, seed=seed, unit_points=None if n == 1 else "random")
    t1, c1 = time.perf_counter(), time.process_time()
    res = Engine(asm.graph).run(duration, log=["rcam.phi", "fcl.ail_li_cmd"])
    t2, c2 = time.perf_counter(), time.process_time()
    assert not res.diverged.any()
    return {"runs": n, "assemble_s": t1 - t0, "simulate_wall_s": t2 - t1, "simulate_cpu_s": c2 - c1,
            "run_seconds_per_cpu_second": n * duration / max(c2 - c1, 1e-9)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="sc_ail_li_solid_jam")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per measurement")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 25, 256])
    ap.add_argument("--campaign", default="assessment", help="campaign whose cost is estimated")
    args = ap.parse_args(argv)
    db = load()
    simulate(db, args.scenario, 1, 1.0)  # imports and caches
    rows = [simulate(db, args.scenario, n, args.duration) for n in args.sizes]
    one = next((r for r in rows if r["runs"] == 1), None) or simulate(db, args.scenario, 1, args.duration)
    for r in rows:
        # the peer: the same runs one at a time
        r["one_at_a_time_cpu_s"] = one["simulate_cpu_s"] * r["runs"]
        r["batch_speed_up"] = r["one_at_a_time_cpu_s"] / max(r["simulate_cpu_s"], 1e-9)
    from fes.campaign.spec import CampaignSpec

    spec = CampaignSpec.from_db(db, args.campaign)
    per_step = {r["runs"]: r["simulate_cpu_s"] / args.duration for r in rows}
    big = max(per_step)
    estimate = 0.0
    for sid in spec.scenarios:
        duration = spec.duration or float(assemble(db, sid, 1).scenario.duration)
        chunks = -(-spec.samples_per_scenario // spec.chunk_size)
        # the nominal run alone, then chunks of chunk_size runs (costed at the largest measured batch)
        estimate += duration * (per_step[min(per_step)] + chunks * per_step[big])
    print(json.dumps({
        "benchmark": "scenarios", "scenario": args.scenario, "duration_s": args.duration, "rows": rows,
        "campaign": {"id": spec.id, "scenarios": len(spec.scenarios), "cases_per_scenario": spec.cases_per_scenario,
                     "chunk_size": spec.chunk_size, "estimated_simulation_cpu_s": estimate,
                     "estimated_wall_s_on_2_workers": estimate / 2},
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine()},
    }, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
