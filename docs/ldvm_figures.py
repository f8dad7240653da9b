"""Figures of docs/ldvm.md: the paper's case wake, its thrust and vertical force beside the CFD's
(cached runs of docs/cfd_runs.py) and the other fast models, and the CFD reference points.

    python docs/ldvm_figures.py   (writes docs/figures/ldvm_wake.png, ldvm_paper_histories.png,
    ldvm_cfd_reference.png)
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cfd_runs import FIGURES, finished, paper  # noqa: E402

from flapfoil.case import case_from_dict, setup_of  # noqa: E402
from flapfoil.cfd import reference  # noqa: E402
from flapfoil.models import ldvm  # noqa: E402
from flapfoil.runner import motion_for, run_case  # noqa: E402
from flapfoil.validation import cfd  # noqa: E402

FAST = ("quasi-steady", "panel", "ldvm")


def wake():
    """Free vortices (TEVs, LEVs, lumps) at the end of the paper's case, symmetric foil."""
    case = case_from_dict({"simulation": {"steps_per_cycle": 300, "cycles": 1, "settle_cycles": 1}})
    m = motion_for(case, "symmetric")
    h = ldvm.simulate(setup_of(case, ldvm.LdvmTable(viscous_drag=False)), m, None)
    w, c = h.extra["wake"], case.foil.chord
    fig, ax = plt.subplots(figsize=(10, 4))
    for kinds, marker, label in (((0,), ".", "TEV"), ((1,), "o", "LEV"), ((2, 3), "s", "far-wake lump")):
        sel = np.isin(w[:, 3], kinds)
        kind = kinds[0]
        ax.scatter(w[sel, 0] / c, w[sel, 1] / c, c=np.sign(w[sel, 2]), cmap="bwr", vmin=-1, vmax=1, s=6 if kind < 2 else 30,
                   marker=marker, label=label)
    th, hh, xp = m.theta[-1], m.h[-1] / c, case.foil.pivot
    ax.plot([-xp * np.cos(th), (1 - xp) * np.cos(th)], [hh + xp * np.sin(th), hh - (1 - xp) * np.sin(th)], "k-", lw=3)
    ax.set_aspect("equal")
    ax.set_xlabel("x / c (foil frame)")
    ax.set_ylabel("y / c")
    ax.set_title(f"LDVM wake at the end of the run, paper's case, symmetric foil, LESP_crit {h.extra['lesp_crit']:g} "
                 "(red: counter-clockwise)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(FIGURES / "ldvm_wake.png", dpi=100)
    plt.close(fig)


#: the CFD runs of the paper's case the histories figure can use, best first (the first one cached)
PAPER_RUNS = (("medium, smooth ramps", dict(mesh="medium", ramp="smooth")),
              ("coarse, smooth ramps", dict(mesh="coarse", cycles=1, ramp="smooth")),
              ("medium, linear ramps", dict(mesh="medium")))


def paper_histories():
    """Thrust and vertical force over the measured cycles: the CFD (the best cached run of
    PAPER_RUNS) against LDVM and the other fast models, both foils, the CFD's camber schedule."""
    cached = [(label, paper(**kw)) for label, kw in PAPER_RUNS if finished(paper(**kw))]
    if not cached:
        print("no paper's-case CFD run in the cache: ldvm_paper_histories.png not written")
        return
    label, case = cached[0]
    runs = {f"cfd (OpenFOAM, {label})": run_case(case), **{name: run_case(case, name) for name in FAST}}
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for j, foil in enumerate(("symmetric", "morphing")):
        for i, (attr, label) in enumerate((("thrust", "thrust [mN]"), ("vertical", "vertical force [mN]"))):
            ax = axes[i, j]
            for name, r in runs.items():
                h = r.histories[foil]
                w = h.measured
                t = h.t[w]
                phase = (t - t[0]) / (h.steps_per_cycle * (t[1] - t[0]))
                style = dict(color="k", lw=2) if name.startswith("cfd") else dict(lw=1.6 if name == "ldvm" else 0.9)
                ax.plot(phase, 1e3 * getattr(h, attr)[w], label=f"{name}: {1e3 * r.metrics[foil]['mean_thrust_n']:.1f} mN",
                        **style)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"{foil} foil")
                ax.legend(fontsize=7)
            else:
                ax.set_xlabel("t / T (measured cycles)")
    fig.suptitle("Paper's case, Re = 1e4, the CFD's camber ramp; legend: mean thrust", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / "ldvm_paper_histories.png", dpi=110)
    plt.close(fig)


def reference_points():
    """C_T and thrust gain of LDVM against the CFD reference set (coarse mesh points)."""
    rows = [r for r in reference.load() if r.get("mesh") == "coarse"]
    entries = cfd.compare(rows, ["ldvm", "quasi-steady", "panel"])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for name, marker in (("ldvm", "o"), ("quasi-steady", "^"), ("panel", "s")):
        es = [e for e in entries if e["model"] == name]
        for foil, colour in (("symmetric", "C0"), ("morphing", "C3")):
            axes[0].scatter([e[f"cfd_{foil}_thrust_coefficient"] for e in es], [e[f"{foil}_thrust_coefficient"] for e in es],
                            marker=marker, color=colour, alpha=1.0 if name == "ldvm" else 0.35, label=f"{name}, {foil}")
        axes[1].scatter([e["cfd_thrust_gain"] for e in es], [e["thrust_gain"] for e in es], marker=marker,
                        alpha=1.0 if name == "ldvm" else 0.35, label=name)
    for ax, top, label in ((axes[0], 2.0, "C_T"), (axes[1], 3.2, "thrust gain")):
        ax.plot([0, top], [0, top], "k--", lw=0.8)
        ax.set_xlabel(f"{label}, CFD")
        ax.set_ylabel(f"{label}, model")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    span = lambda k: f"{min(r[k] for r in rows):.2g}-{max(r[k] for r in rows):.2g}"  # noqa: E731
    fig.suptitle(f"Fast models against the CFD reference set ({len(rows)} points, coarse mesh: St "
                 f"{span('strouhal')}, alpha_max {span('alpha_max_deg')} deg)", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / "ldvm_cfd_reference.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    wake()
    reference_points()
    paper_histories()
