"""Figures of docs/dynamic_stall.md: the measured deep-stall loops against the dynamic-stall and
quasi-steady models (and the rms table, printed as Markdown); lift hysteresis loops versus
reduced frequency (pitch about 3/4 chord, alpha = 20 +/- 15 deg, NACA 0012, Re = 1e4, NeuralFoil
polar) and the paper's case (both foils) against the quasi-steady model.

    python docs/dynamic_stall_figure.py   ->  docs/figures/dynamic_stall_loops.png, dynamic_stall.png
    python docs/dynamic_stall_figure.py constants   (the time-constant table, printed as Markdown)
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from flapfoil import kinematics  # noqa: E402
from flapfoil.validation import stall_loops  # noqa: E402
from flapfoil.case import Case, derive, setup_of  # noqa: E402
from flapfoil.models import dynamic_stall  # noqa: E402
from flapfoil.runner import polars_for, simulate_foil  # noqa: E402


FIGURES = Path(__file__).parent / "figures"


def loops(out=FIGURES / "dynamic_stall_loops.png"):
    results = stall_loops.compare()
    stall_loops.figure([r for r in results if r.deep], out)
    print("\n".join(stall_loops.report_lines(results, out.name)))
    print(out)


def constants():
    """Mean rms (Cl / Cd / Cm) over the deep loops on NeuralFoil's polars and over the loops with a
    supplied table on it, per onset criterion, for each of stall_loops.TIME_CONSTANT_CHANGES."""
    deep = [lp for lp in stall_loops.load_loops() if stall_loops.is_deep(lp)]
    sets = {"NeuralFoil": (deep, stall_loops.polars_for),
            "table": ([lp for lp in deep if lp.section in stall_loops.SUPPLIED_POLARS], stall_loops.supplied_polars_for)}
    columns = [(onset, name) for onset in ("pressure", "lagged-angle") for name in sets]
    print("| change | " + " | ".join(f"{onset} onset, {name}" for onset, name in columns) + " |")
    print("|---" * (len(columns) + 1) + "|")
    for label, change in stall_loops.TIME_CONSTANT_CHANGES.items():
        means = (stall_loops.mean_rms(*sets[name], {**change, "onset": onset}) for onset, name in columns)
        print(f"| {label} | " + " | ".join(" / ".join(f"{x:.3f}" for x in m.values()) for m in means) + " |")


def main(out=FIGURES / "dynamic_stall.png"):
    case = Case()
    polars = polars_for(case)
    k = np.array([0.02, 0.05, 0.1, 0.2])
    U, c = 0.1, 0.1
    p = kinematics.MotionParameters(speed=np.full_like(k, U), frequency=k * U / (np.pi * c),
                                    heave_amplitude=np.zeros_like(k), pitch_amplitude=np.full_like(k, np.radians(15)),
                                    heave_phase=np.zeros_like(k), schedule="none", pitch_bias=-np.radians(20),
                                    camber_scale=0.0)
    m = kinematics.sample_motion(p, 256, 2, 1)
    h = dynamic_stall.simulate(replace(setup_of(case, case.table("dynamic_stall")), pivot=0.75), m, polars)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    a = np.radians(np.linspace(0, 40, 161))
    ax[0].plot(np.degrees(a), polars(a, 0.0).cl, "k--", label="static (NeuralFoil + extension)")
    last = slice(-256, None)
    for i, ki in enumerate(k):
        ax[0].plot(np.degrees(h.alpha[i, last]), h.cl[i, last], label=f"k = {ki:g}")
    ax[0].set(xlabel="alpha [deg]", ylabel="Cl", title="NACA 0012, Re = 1e4: pitch 20 +/- 15 deg about 3c/4")
    ax[0].legend(fontsize=8)
    d = derive(case)
    for foil, style in (("symmetric", "-"), ("morphing", "-")):
        for model, color in (("quasi-steady", "0.5"), ("dynamic-stall", "C3" if foil == "morphing" else "C0")):
            hf = simulate_foil(case, foil, polars, model, d)
            w = hf.measured
            ax[1].plot(np.degrees(hf.alpha[..., w]).ravel()[:256], hf.cl[..., w].ravel()[:256], style,
                       color=color, lw=1.2 if model == "dynamic-stall" else 0.8, label=f"{foil}, {model}")
    ax[1].set(xlabel="alpha [deg]", ylabel="Cl (total, incl. added mass)",
              title=f"paper case: k = {d.reduced_frequency:.2f}, alpha_max = {np.degrees(d.alpha_max):.1f} deg")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    if sys.argv[1:] == ["constants"]:
        constants()
    else:
        loops()
        main()
