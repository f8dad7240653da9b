"""CFD cost: cells, solver steps and CPU time per cycle at each mesh level (from the kept cases
of docs/cfd_runs.py's paper's-case runs: the verdict's cost is the medium line; the smooth-ramp
runs were made with the cheaper morphing step), and the MPI
speed-up from 1 to 2 ranks measured now on the same stretch of the paper's case (medium mesh,
morphing foil), and with --coarse-wall the wall time of the coarse paper's case from an empty
cache (1 + 1 cycles, both foils; on 2 cores flapfoil runs them at once) with each foil's steps and
CPU time. Run the timed parts on an otherwise idle machine: ranks that share cores with other busy
processes wait for a scheduler slice at every reduction, and a loaded machine's wall time says
little (its CPU times still compare).

    python benchmarks/bench_cfd.py [--stretch 0.25] [--coarse-wall [--courant 2]] [--switch-ab N] [--medium-cpu]
                                   [--case-writing]

--switch-ab N times the coarse case 2 N times, alternately with and without the morphing foil's
switch to 2 ranks once the rigid one has ended (solve.WIDEN_AFTER_S), so that a machine whose
speed drifts over the hour weighs on both alike. --medium-cpu times the medium paper's case on smooth
ramps from an empty cache (1 + 2 cycles, both foils at once, one rank each throughout): each foil's
CPU time, the rigid one's the measure of the machine's speed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "docs"))

from cfd_runs import DATA, LEVELS, finished, paper, plan  # noqa: E402

from flapfoil.case import derive, setup_of  # noqa: E402
from flapfoil.cfd import job as jobs  # noqa: E402
from flapfoil.cfd import results, solve  # noqa: E402
from flapfoil.models import cfd  # noqa: E402
from flapfoil.runner import FOILS, case_for_model, motion_for, run_case  # noqa: E402


def _cpu(log: Path) -> tuple[float, int]:
    """CPU seconds and solver steps over every sitting of a run (its pimpleFoam log, appended
    at each restart; each sitting's ExecutionTime starts again from zero). CPU, not wall: the
    machine is shared, and an interrupted sitting's own clock covers only part of the run."""
    times = [float(m) for m in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", log.read_text(), re.M)]
    return sum(a for a, b in zip(times, times[1:] + [0.0]) if b < a), len(times)   # each sitting's last


def _cpu_per_step(log: Path) -> float:
    total, steps = _cpu(log)
    return total / steps


def _jobs(case) -> dict:
    """The CFD job of each foil of a case."""
    c = case_for_model(case, "cfd")
    d, setup = derive(c), setup_of(c, c.table("cfd"))
    return {foil: cfd.jobs(setup, motion_for(c, foil, d))[0] for foil in FOILS}


def _folders(case) -> dict:
    """The cache folder of each foil's run of a case."""
    return {foil: solve.cache_root() / jobs.key(job) for foil, job in _jobs(case).items()}


#: the paper's-case runs of the plan whose cost is printed: each mesh level (linear ramps, the
#: verdict's), and the smooth-ramp coarse and medium runs (the cheaper morphing step's)
COST_RUNS = tuple(f"paper_{level}" for level in LEVELS) + ("paper_smooth_coarse", "paper_smooth_medium")


def per_level():
    """Cost of the paper's-case runs of the plan at each mesh level (kept cases' logs)."""
    print("run                  foil       cells  cycles  steps/cycle  CPU s/step  CPU min/cycle  CPU min (run)")
    runs = plan()
    for name in COST_RUNS:
        case, _ = runs[name]
        if not finished(case):
            print(f"{name:20s} (not run here yet: python docs/cfd_runs.py run {name})")
            continue
        cycles = case.simulation.cycles + case.simulation.settle_cycles
        for foil, folder in _folders(case).items():
            steps = results.Forces.load(folder / solve.RESULT).steps
            per_step = _cpu_per_step(folder / "log.pimpleFoam")
            print(f"{name:20s} {foil:9s} {json.loads((folder / solve.MESH_REPORT).read_text())['cells']:6d}  "
                  f"{cycles:6d}  {steps / cycles:11.0f}  {per_step:10.3f}  {steps / cycles * per_step / 60:13.1f}  "
                  f"{steps * per_step / 60:13.1f}")


def case_writing():
    """Wall and CPU seconds to write the paper's case for each foil at each mesh level (gmsh's
    mesh, its extrusion, gmshToFoam and checkMesh, the wall's shape table and the frozen
    diffusivity): what every run pays before its solver starts."""
    print("level    foil       wall s  CPU s (this process + its OpenFOAM utilities)")
    for level in LEVELS:
        for foil, job in _jobs(paper(level)).items():
            with tempfile.TemporaryDirectory() as tmp:
                start, cpu = time.perf_counter(), _cpu_now()
                jobs.write(job, Path(tmp) / "case")
                print(f"{level:8s} {foil:9s} {time.perf_counter() - start:7.1f}  {_cpu_now() - cpu:7.1f}")


def _cpu_now() -> float:
    """CPU seconds of this process and of its ended children."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def mpi_speedup(stretch: float):
    job = _jobs(paper("medium"))["morphing"]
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


def timed_run(case, stored: dict, label: str, widen: bool = True) -> float:
    """`flapfoil run`'s path on `case` from an empty cache, with or without the morphing foil's
    switch to 2 ranks once the rigid one has ended: wall time, each foil's steps and CPU time, and
    its means against the `stored` run of the same case. Returns the wall time, s."""
    default = solve.WIDEN_AFTER_S
    solve.WIDEN_AFTER_S = default if widen else math.inf
    try:
        with tempfile.TemporaryDirectory() as tmp:
            os.environ["FLAPFOIL_CACHE_DIR"] = tmp
            start = time.perf_counter()
            result = run_case(case, "cfd")
            wall = time.perf_counter() - start
            cost = {foil: _cpu(folder / "log.pimpleFoam") for foil, folder in _folders(case).items()}
    finally:
        solve.WIDEN_AFTER_S = default
    change = ", ".join(f"{foil} {result.metrics[foil]['mean_thrust_n'] / stored[foil]['mean_thrust_n'] - 1:+.3%}"
                       for foil in FOILS)
    print(f"{label}, both foils ({cfd.concurrent_runs(None)} runs at once{'' if widen else ', no switch to 2 ranks'}): "
          f"{wall / 60:.1f} min wall, thrust gain {result.thrust_gain:.4f}; " +
          ", ".join(f"{foil} {steps} steps, {cpu / 60:.1f} CPU min" for foil, (cpu, steps) in cost.items()) +
          f"; mean thrust against the stored run: {change}, gain {result.thrust_gain / stored['thrust_gain'] - 1:+.3%}",
          flush=True)
    return wall


def coarse_wall(courant: float = 2.0, widen: bool = True) -> float:
    """The coarse paper's case (1 + 1 cycles, linear ramps) at `max_courant`, against the stored run
    at the default Courant 2 (cfd_verdict.json's coarse level). Returns the wall time, s."""
    stored = json.loads((DATA / "cfd_verdict.json").read_text())["mesh_study"]["levels"]["coarse"]
    return timed_run(paper("coarse", cycles=1, courant=courant), stored,
                     f"coarse paper's case, Courant {courant:g}, 1 + 1 cycles", widen)


def medium_cpu() -> float:
    """The medium paper's case on smooth ramps (1 + 2 cycles, the verdict's run), one rank a foil
    throughout so that each foil's CPU time is its whole cost, against cfd_smooth_ramp.json's run."""
    stored = json.loads((DATA / "cfd_smooth_ramp.json").read_text())["runs"]["paper_smooth_medium"]
    return timed_run(paper("medium", ramp="smooth"), stored, "medium paper's case, smooth ramps, 1 + 2 cycles",
                     widen=False)


def switch_ab(rounds: int, courant: float):
    """The coarse case alternately with and without the switch to 2 ranks: wall time of each."""
    walls = {True: [], False: []}
    for i in range(2 * rounds):
        widen = i % 2 == 0
        walls[widen].append(coarse_wall(courant, widen))
    print("switch to 2 ranks, interleaved: with " + ", ".join(f"{w / 60:.2f}" for w in walls[True]) +
          " min, without " + ", ".join(f"{w / 60:.2f}" for w in walls[False]) +
          f" min; mean saving {1 - sum(walls[True]) / sum(walls[False]):+.1%}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--stretch", type=float, default=0.25, help="simulated seconds of the MPI comparison")
    parser.add_argument("--coarse-wall", action="store_true", help="also time the coarse paper's case (~15 min)")
    parser.add_argument("--courant", type=float, default=2.0, help="max_courant of the timed coarse case")
    parser.add_argument("--switch-ab", type=int, default=0, metavar="N",
                        help="only time the coarse case, N rounds with and without the switch to 2 ranks (~16 min a round)")
    parser.add_argument("--medium-cpu", action="store_true",
                        help="only time the medium paper's case on smooth ramps, one rank a foil (~35 min)")
    parser.add_argument("--case-writing", action="store_true",
                        help="only time the writing of the paper's case at each mesh level (~2 min)")
    args = parser.parse_args()
    if args.case_writing:
        case_writing()
        sys.exit()
    if args.medium_cpu:
        medium_cpu()
        sys.exit()
    if args.switch_ab:
        switch_ab(args.switch_ab, args.courant)
        sys.exit()
    per_level()
    mpi_speedup(args.stretch)
    if args.coarse_wall:
        coarse_wall(args.courant)
