"""Speed of the LDVM march (models.ldvm): the paper's case, the cost against the number of cycles
(far-wake lumping keeps it near-linear), and the ratio to the LUDVM peer on the same motion.

    model time: both foils of the paper's case, 300 steps per cycle (the march's step set to the samples'),
        the warm-up cycle, 1 settling + 3 cycles,
        LESP_crit 0.2 (compiled kernels warm), wall and CPU time (best of --repeat);
    cycles: the symmetric foil at 1, 2, 4, 8, 16 cycles (no warm-up cycle), time per cycle;
    peer (with --ludvm PEER_FOLDER, the folder with run.sh): the peer's own timer on its motion
        (rigid NACA 0012, dt* = 0.015, LESP_crit 0.2) for --peer-cycles cycles next to flapfoil's
        march of the same motion, steps and cycles (inviscid, no settling or warm-up cycle).

Run: python benchmarks/bench_ldvm.py [--ludvm PEER_FOLDER] [--peer-cycles 1] [--repeat 3]
"""

from __future__ import annotations

import argparse
import re
import resource
import subprocess
import time
from pathlib import Path

from flapfoil import runner
from flapfoil.case import case_from_dict, setup_of
from flapfoil.metrics import cycle_metrics
from flapfoil.models import ldvm


PERIOD_CHORDS = 5.0   # the paper's motion: U T / c = 2 (h0 / c) / St


def _case(steps, cycles, settle, warm=1):
    """The paper's motion, marched on its samples' step (`steps` a cycle)."""
    return case_from_dict({"simulation": {"model": "ldvm", "steps_per_cycle": steps, "cycles": cycles,
                                          "settle_cycles": settle},
                           "ldvm": {"lesp_crit": 0.2, "viscous_drag": False, "warm_cycles": warm,
                                    "step_chords": PERIOD_CHORDS / steps}})


def march(case, foils=runner.FOILS):
    """(wall s, CPU s, C_T of the first foil) of the model alone on the case's foils."""
    setup = setup_of(case, case.table("ldvm"))
    motions = [runner.motion_for(case, f) for f in foils]
    w0, c0 = time.perf_counter(), time.process_time()
    histories = [ldvm.simulate(setup, m, None) for m in motions]
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    ct = float(cycle_metrics(histories[0], case.flow.density, case.foil.chord, case.foil.span)["thrust_coefficient"])
    return wall, cpu, ct


def best(case, repeat, foils=runner.FOILS):
    runs = [march(case, foils) for _ in range(repeat)]
    return min(r[0] for r in runs), min(r[1] for r in runs), runs[0][2]


def peer(folder: Path, cycles: int) -> tuple[float, float, float]:
    """The peer's own wall time of its march, the CPU time of the whole command (its start-up
    included), and its C_T."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([str(folder / "run.sh"), "--cycles", str(cycles)], capture_output=True, text=True,
                         check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    m = re.search(r"wall_s=([\d.]+) CT=([-\d.]+)", out)
    return float(m.group(1)), cpu, float(m.group(2))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ludvm", type=Path, help="folder of the LUDVM peer (run.sh)")
    ap.add_argument("--peer-cycles", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    march(_case(64, 1, 0))   # compile (or load the cache)
    wall, cpu, ct = best(_case(300, 3, 1), a.repeat)
    print(f"paper's case, both foils, 300 steps/cycle, warm-up + 1 + 3 cycles, LESP_crit 0.2: "
          f"wall {wall:.3f} s, CPU {cpu:.3f} s (symmetric C_T {ct:.3f}, inviscid)")
    print("cycles  wall_s  cpu_s  cpu_s_per_cycle")
    for n in (1, 2, 4, 8, 16):
        w, c, _ = best(_case(300, n, 0, warm=0), 1, foils=("symmetric",))
        print(f"{n:6d}  {w:6.3f}  {c:5.3f}  {c / n:.3f}")
    if a.ludvm:
        steps = 333   # the peer's dt* = 0.015 on the period U T / c = 5
        w, c, ct = best(_case(steps, a.peer_cycles, 0, warm=0), a.repeat, foils=("symmetric",))
        pw, pc, pct = peer(a.ludvm, a.peer_cycles)
        print(f"peer LUDVM, {a.peer_cycles} cycle(s) at dt* 0.015: {pw:.2f} s wall, {pc:.2f} s CPU (C_T {pct:.3f}); "
              f"flapfoil {w:.3f} s wall, {c:.3f} s CPU (C_T {ct:.3f}): {pw / w:.0f}x (wall), {pc / c:.0f}x (CPU)")


if __name__ == "__main__":
    main()
