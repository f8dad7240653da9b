"""Regenerate tests/data/ludvm_paper.csv: the LUDVM peer (a pure-Python LDVM) on the paper's
symmetric motion at LESP_crit 0.2, 3 cycles at dt* = 0.015 (its README's run), for
tests/test_ldvm.py. Writes the last cycle's phase, whether a leading-edge vortex was shed at
that step and the normal-force coefficient, with the last cycle's mean C_T in the header.

The peer's motion (h = h0 cos(2 pi f t), alpha = -theta0 sin(2 pi f t)) is the mirror image of
flapfoil's paper's motion at the same instants, so thrust and shedding phases are the same.

Run: python benchmarks/ludvm_reference.py PEER_FOLDER  (the folder with run.sh and LUDVM.py; its
run.sh builds the peer's virtual environment on first use)
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "ludvm_paper.csv"

SCRIPT = r"""
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from LUDVM import LUDVM

class Peer(LUDVM):
    def motion_sinusoidal(self, **kw):
        self.piv = 1 / 3
        return super().motion_sinusoidal(**kw)

period, cycles, dt = 5.0, 3, 0.015
s = Peer(t0=0, tf=cycles * period, dt=dt, chord=1, rho=1000, Uinf=1, Npoints=81, Ncoeffs=30, LESPcrit=0.2,
         Naca="0012", alpha_m=0, alpha_max=10, k=2 * np.pi / period, phi=90, h_max=0.75, verbose=False)
cd, cn, shed = np.asarray(s.Cd), np.asarray(s.Cn), np.asarray(s.LEV_shed)
n = len(cd)
last = np.arange(n) * dt >= (cycles - 1) * period
print(f"# LUDVM, paper's symmetric motion, LESP_crit 0.2, dt* {dt}, {cycles} cycles; last-cycle CT={-cd[last].mean():.5f}")
print("phase_deg,lev_shed,cn")
for i in np.flatnonzero(last):
    print(f"{(360.0 * i * dt / period) % 360.0:.4f},{int(shed[i] >= 0)},{cn[i]:.5f}")
"""


def main():
    folder = Path(sys.argv[1]).resolve()
    python = subprocess.run(["bash", "-c", f'source <(sed -n "/^VENV=/p" {folder}/run.sh); echo "$VENV"'],
                            capture_output=True, text=True, check=True).stdout.strip()
    subprocess.run([str(folder / "run.sh"), "--cycles", "1"], check=True, capture_output=True)   # builds the venv
    out = subprocess.run([f"{python}/bin/python", "-c", SCRIPT, str(folder)], capture_output=True, text=True,
                         check=True, env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"}).stdout
    out = "".join(line + "\n" for line in out.splitlines() if line.startswith(("#", "phase")) or line[:1].isdigit())
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(out)   # (the peer prints its own timer too: dropped)
    print(out.splitlines()[0])


if __name__ == "__main__":
    main()
