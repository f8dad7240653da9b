"""Figures of docs/cfd.md from the finished runs of docs/cfd_runs.py (cached: instant).

    python docs/cfd_figures.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cfd_runs import DATA, FIGURES, LEVELS, SYMMETRIC, finished, kinsey_dumas_case, paper  # noqa: E402

from flapfoil.cfd import reference  # noqa: E402
from flapfoil.validation import cfd  # noqa: E402
from flapfoil.runner import run_case  # noqa: E402

FAST = ("quasi-steady", "theodorsen", "dynamic-stall", "panel", "ldvm")


def _cycle(h):
    """Phase (t/T) and the measured samples of a History."""
    w = h.measured
    t = h.t[w]
    period = h.steps_per_cycle * (t[1] - t[0])
    return (t - t[0]) / period, w


def verdict_histories():
    """Thrust and vertical force over the measured cycles: CFD (medium) against the fast models,
    both foils, the same finite-rate camber schedule."""
    case = paper("medium")
    if not finished(case):
        return
    cfd = run_case(case)
    fast = {name: run_case(case, name) for name in FAST}
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for j, foil in enumerate(("symmetric", "morphing")):
        for i, (attr, label) in enumerate((("thrust", "thrust [mN]"), ("vertical", "vertical force [mN]"))):
            ax = axes[i, j]
            h = cfd.histories[foil]
            phase, w = _cycle(h)
            ax.plot(phase, 1e3 * getattr(h, attr)[w], "k-", lw=2, label="cfd (OpenFOAM, medium)")
            for name, r in fast.items():
                hf = r.histories[foil]
                p, wf = _cycle(hf)
                ax.plot(p, 1e3 * getattr(hf, attr)[wf], lw=1, label=name)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"{foil} foil: gain cfd {cfd.thrust_gain:.2f}" if foil == "morphing" else f"{foil} foil")
            else:
                ax.set_xlabel("t / T (measured cycles)")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Paper's case, camber ramped over 0.5 s (T/10), Re = 1e4", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / "cfd_paper_histories.png", dpi=110)
    plt.close(fig)


def mesh_convergence():
    """Thrust of both foils and the gain against the cell size (1 + 1 cycles at every level)."""
    study = json.loads((DATA / "cfd_verdict.json").read_text())["mesh_study"]
    levels = [k for k in LEVELS if k in study["levels"]]
    if len(levels) < 2:
        return
    h = np.array([study["levels"][k]["cells"] ** -0.5 for k in levels])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for foil, style in (("symmetric", "o-"), ("morphing", "s-")):
        have = [i for i, k in enumerate(levels) if foil in study["levels"][k]]
        axes[0].plot(h[have], [1e3 * study["levels"][levels[i]][foil]["mean_thrust_n"] for i in have], style,
                     label=foil)
        _limit(axes[0], study.get(f"richardson_{foil}_thrust", {}), 1e3)
    axes[0].set_ylabel("mean thrust [mN]")
    axes[0].legend(fontsize=7)
    have = [i for i, k in enumerate(levels) if "thrust_gain" in study["levels"][k]]
    axes[1].plot(h[have], [study["levels"][levels[i]]["thrust_gain"] for i in have], "o-")
    _limit(axes[1], study.get("richardson_thrust_gain", {}), 1.0)
    if "richardson_thrust_gain" in study:
        axes[1].legend(fontsize=7)
    axes[1].set_ylabel("thrust gain")
    for ax in axes:
        ax.set_xlabel("N_cells^-1/2")
        ax.set_xlim(left=-0.0004)   # the limit at h = 0 clear of the axis
        ax.grid(alpha=0.3)
        for k, x in zip(levels, h):
            ax.annotate(k, (x, ax.get_ylim()[0]), fontsize=7, ha="center", va="bottom")
    fig.suptitle("Mesh convergence, paper's case (1 settling + 1 measured cycle at every level)", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / "cfd_mesh_convergence.png", dpi=110)
    plt.close(fig)


def _limit(ax, rich: dict, scale: float):
    """The Richardson limit at h = 0: a star where the levels converge, else the range of the
    extrapolations under an assumed order 1-2."""
    if rich.get("converging"):
        ax.plot([0], [scale * rich["extrapolated"]], "k*", ms=10, label="Richardson")
    elif rich:
        ends = [scale * rich["assumed_order"][p]["extrapolated"] for p in ("1", "2")]
        ax.plot([0, 0], ends, "k-", lw=3, alpha=0.5, label="extrapolated, order 1-2 (not converging)")


def reference_scatter(rows, entries):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for name, marker in zip(FAST, "osD^v"):
        es = [e for e in entries if e["model"] == name]
        for foil, fill in (("symmetric", "none"), ("morphing", None)):
            x = [e[f"cfd_{foil}_thrust_coefficient"] for e in es]
            y = [e[f"{foil}_thrust_coefficient"] for e in es]
            axes[0].scatter(x, y, marker=marker, facecolors=fill, label=f"{name}, {foil}" if fill is None else None,
                            edgecolors=f"C{FAST.index(name)}", color=f"C{FAST.index(name)}")
        axes[1].scatter([e["cfd_thrust_gain"] for e in es], [e["thrust_gain"] for e in es], marker=marker,
                        color=f"C{FAST.index(name)}", label=name)
    for ax, label in zip(axes, ("C_T", "thrust gain")):
        lims = np.array(ax.get_xlim() + ax.get_ylim())
        lo, hi = lims.min(), lims.max()
        ax.plot([lo, hi], [lo, hi], "k--", lw=0.8)
        ax.set_xlabel(f"{label}, cfd")
        ax.set_ylabel(f"{label}, fast model")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6)
    fig.suptitle(f"Fast models against the CFD reference set ({len(rows)} points; filled: morphing)", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / "cfd_reference.png", dpi=110)
    plt.close(fig)


#: the error maps: relative errors of C_T and of the peak vertical force, absolute of the gain
MAP_QUANTITIES = (("symmetric_thrust_coefficient", "C_T sym", True), ("morphing_thrust_coefficient", "C_T morph", True),
                  ("thrust_gain", "gain", False), ("symmetric_peak_vertical_n", "peak F_y sym", True),
                  ("morphing_peak_vertical_n", "peak F_y morph", True))


def error_maps(entries=None):
    """Where in the design space each fast model holds: its error against the CFD at every
    coarse reference point over St x alpha_max (marker size: h0/c), one row per model."""
    rows = [r for r in reference.load(DATA / "cfd_reference.csv") if r["mesh"] == "coarse"]
    entries = entries or cfd.compare(rows, list(FAST))
    by_point = {r["point"]: r for r in rows}
    fig, axes = plt.subplots(len(FAST), len(MAP_QUANTITIES), figsize=(2.9 * len(MAP_QUANTITIES), 2.4 * len(FAST)),
                             sharex=True, sharey=True, squeeze=False)
    for i, name in enumerate(FAST):
        es = [e for e in entries if e["model"] == name]
        st = [by_point[e["point"]]["strouhal"] for e in es]
        am = [by_point[e["point"]]["alpha_max_deg"] for e in es]
        size = [30 + 120 * (by_point[e["point"]]["heave_over_chord"] - 0.5) for e in es]
        for j, (key, label, relative) in enumerate(MAP_QUANTITIES):
            err = np.array([e[key] / e[f"cfd_{key}"] - 1 if relative else e[key] - e[f"cfd_{key}"] for e in es])
            ax = axes[i, j]
            im = ax.scatter(st, am, c=err, s=size, cmap="RdBu_r", vmin=-1, vmax=1, edgecolors="k", linewidths=0.4)
            rms = float(np.sqrt(np.mean(err**2)))
            ax.set_title(f"{name}: {label}\n{'rel.' if relative else 'abs.'} error, rms {rms:.2f}", fontsize=7)
            ax.grid(alpha=0.3)
            if i == len(FAST) - 1:
                ax.set_xlabel("St")
            if j == 0:
                ax.set_ylabel("alpha_max [deg]")
    fig.colorbar(im, ax=axes, shrink=0.6, label="model - cfd (relative: model / cfd - 1)")
    fig.suptitle(f"Fast models against the CFD over the design space ({len(rows)} coarse points; "
                 "marker size: h0/c 0.5-1)", fontsize=9)
    fig.savefig(FIGURES / "cfd_error_maps.png", dpi=100)
    plt.close(fig)


def kinsey_dumas():
    case = kinsey_dumas_case("I")
    if not finished(case, SYMMETRIC):
        return
    h = run_case(case, "cfd", SYMMETRIC).histories["symmetric"]
    q = 0.5 * case.flow.density * case.flow.speed**2 * case.foil.chord * case.foil.span
    phase, w = _cycle(h)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(phase, h.vertical[w] / q, label="C_Y (vertical force)")
    ax.plot(phase, -h.thrust[w] / q, label="C_X (drag)")
    ax.plot(phase, -h.power[w] / (q * case.flow.speed), label="C_P (power extracted)")
    ax.set_xlabel("t / T")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    data = json.loads((DATA / "cfd_validation.json").read_text())["kinsey_dumas"]["I"]
    ax.set_title(f"Kinsey & Dumas case I (Re 1100, f* 0.14, theta0 76.33 deg; coarse mesh, far field 40 c): "
                 f"eta = {100 * data['efficiency']:.1f} % (paper 33.7 %)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIGURES / "cfd_kinsey_dumas.png", dpi=110)
    plt.close(fig)


def main():
    FIGURES.mkdir(exist_ok=True)
    verdict_histories()
    mesh_convergence()
    rows = reference.load(DATA / "cfd_reference.csv")
    entries = cfd.compare(rows, list(FAST))
    reference_scatter(rows, entries)
    error_maps([e for e in entries if e["mesh"] == "coarse"])
    kinsey_dumas()


if __name__ == "__main__":
    main()
