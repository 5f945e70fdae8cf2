"""JSBSim's A320 in flight-seconds per second, one process per core, printed as JSON.

Trimmed at 3000 ft and 220 kt in moderate MIL-F-8785C turbulence, flights of ``--duration`` s at JSBSim's
own rate (120 Hz): the peer of the closed-loop figure (:func:`fes.bench.jsbsim`).

Usage: ``python bench/jsbsim_peer.py [--duration 60] [--flights 16] [--repeats 3] [--workers 2]``
"""

import argparse
import json
import os

from fes import bench


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--flights", type=int, default=16, help="flights per process and repeat")
    ap.add_argument("--repeats", type=int, default=3, help="repeats (the median is reported)")
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    args = ap.parse_args(argv)
    print(json.dumps({"benchmark": "jsbsim", "environment": bench.environment(),
                      "jsbsim": bench.jsbsim(args.duration, args.workers, args.flights, args.repeats)},
                     indent=2))


if __name__ == "__main__":
    main()
