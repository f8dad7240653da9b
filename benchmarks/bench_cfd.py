"""CFD cost: cells, solver steps and wall time per cycle at each mesh level (from the cached runs
of docs/cfd_runs.py), and the MPI speed-up from 1 to 2 ranks measured now on the same stretch
of the paper's case (medium mesh, both runs in this process, so the ratio holds on a busy machine).

    python benchmarks/bench_cfd.py [--stretch 0.25]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "docs"))

from cfd_runs import LEVELS, finished, paper, plan  # noqa: E402

from flapfoil.case import derive, setup_of  # noqa: E402
from flapfoil.cfd import job as jobs  # noqa: E402
from flapfoil.cfd import solve  # noqa: E402
from flapfoil.models import cfd  # noqa: E402
from flapfoil.runner import case_for_model, motion_for, run_case  # noqa: E402


def per_level():
    print("level   cells   steps/cycle   wall s/cycle (serial, both foils: sum)")
    runs = plan()
    for level in LEVELS:
        case, _ = runs[f"paper_{level}"]
        if not finished(case):
            print(f"{level:7s} (not run yet: python docs/cfd_runs.py run paper_{level})")
            continue
        result = run_case(case)
        cycles = case.simulation.cycles + case.simulation.settle_cycles
        runs = [h.extra["cfd"][0] for h in result.histories.values()]
        print(f"{level:7s} {runs[0]['cells']:6d}   {sum(r['steps'] for r in runs) / 2 / cycles:11.0f}   "
              f"{sum(r['wall_s'] for r in runs) / cycles:12.0f}")


def mpi_speedup(stretch: float):
    case = case_for_model(paper("medium"), "cfd")
    job = cfd.jobs(setup_of(case, case.table("cfd")), motion_for(case, "morphing", derive(case)))[0]
    times = {}
    with tempfile.TemporaryDirectory() as tmp:
        for ranks in (1, 2):
            folder = Path(tmp) / f"np{ranks}"
            jobs.write(job, folder)
            start = time.perf_counter()
            solve.march(folder, ranks, stretch, progress=False)
            times[ranks] = time.perf_counter() - start
            shutil.rmtree(folder)
    print(f"MPI, medium morphing foil, {stretch:g} s of simulated time: 1 rank {times[1]:.1f} s, "
          f"2 ranks {times[2]:.1f} s, speed-up {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--stretch", type=float, default=0.25, help="simulated seconds of the MPI comparison")
    args = parser.parse_args()
    per_level()
    mpi_speedup(args.stretch)
