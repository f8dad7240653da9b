"""Dynamic-stall throughput next to the quasi-steady model on the same motions and polars
(compiled kernels, parallel over cases): time per cycle of the paper's case, and time samples
per second for a batch of different motions; each figure printed with its in-run baseline.

    python benchmarks/bench_dynamic_stall.py [--cases 1000 10000] [--steps 256]
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from flapfoil.case import Case, derive, setup_of
from flapfoil.models import dynamic_stall, quasi_steady
from flapfoil.runner import motion_for, polars_for

from common import batch_motion, best_of


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, nargs="+", default=[1000, 10000])
    ap.add_argument("--steps", type=int, default=256)
    args = ap.parse_args()
    case = Case()
    polars = polars_for(case)
    setup = setup_of(case, case.table("dynamic_stall"))
    lagged = replace(setup, options=dynamic_stall.DynamicStallTable(onset="lagged-angle"))
    m = motion_for(case, "morphing", derive(case))
    models = {"dynamic-stall": (dynamic_stall.simulate, setup), "lagged-angle onset": (dynamic_stall.simulate, lagged),
              "quasi-steady": (quasi_steady.simulate, setup)}
    for simulate, s in models.values():
        simulate(s, m, polars)   # compile, fit the stall constants once (cached)
    cycles = m.t.shape[-1] / m.steps_per_cycle
    times = {name: best_of(lambda f=f, s=s: f(s, m, polars)) for name, (f, s) in models.items()}
    print(f"paper's case, one foil, {m.steps_per_cycle} steps/cycle: " + ", ".join(
        f"{name} {1e3 * t / cycles:.3f} ms per cycle" for name, t in times.items()))
    for n in args.cases:
        motion = batch_motion(n, args.steps)
        times = {name: best_of(lambda f=f, s=s: f(s, motion, polars), repeats=2) for name, (f, s) in models.items()}
        rate = {name: n * args.steps / t for name, t in times.items()}
        print(f"batch {n} x {args.steps}: " + ", ".join(f"{name} {r:.3g} samples/s" for name, r in rate.items())
              + f" (quasi-steady / dynamic-stall {rate['quasi-steady'] / rate['dynamic-stall']:.2g})")


if __name__ == "__main__":
    main()
