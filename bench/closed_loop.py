"""The full closed loop against its peers, printed as JSON (what ``fes bench --json`` measures, all of it).

The closed loop of ``sc_fault_free`` (RCAM at 100 Hz, 8 servo loops, 25 sensors, the control laws at 50 Hz,
moderate turbulence, the pilot's manoeuvres and the H-infinity FDD design) for each batch size, split over one
process per core, beside JSBSim's A320 (one process per core, its own rate) and the same closed loop written
as one hand-vectorised numpy loop (same runs, checked against the engine); with ``--sensor-rate 50`` also with
every sensor at 50 Hz (a variant of the data), with ``--unlogged`` also recording nothing (like JSBSim's
flights); then the pseudo-linear assessment against python-control, peak
memory against runs, and the machine's arithmetic. See :mod:`fes.bench`.

Usage: ``python bench/closed_loop.py [--runs 1024 4096] [--duration 60] [--workers 2] [--hand-duration 10]
[--sensor-rate 50] [--unlogged] [--rounds 3]`` (``--rounds``: JSBSim and the closed loop flown in turn, medians).
"""

import argparse
import json
import sys

from fes import bench


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[1024, 4096])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--hand-duration", type=float, default=10.0)
    ap.add_argument("--memory-runs", type=int, nargs="*", default=[64, 256, 1024, 4096])
    ap.add_argument("--skip", nargs="*", default=[])
    ap.add_argument("--sensor-rate", type=float, default=None)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--unlogged", action="store_true")
    args = ap.parse_args(argv)
    report = bench.run(args.runs, args.duration, args.workers, args.hand_duration, args.memory_runs, args.skip,
                       progress=lambda m: print(m, file=sys.stderr, flush=True), sensor_rate=args.sensor_rate,
                       rounds=args.rounds, unlogged=args.unlogged)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
