"""Regenerate the figures of docs/added_mass.md, docs/theodorsen.md and docs/validation.md.

Run:  python docs/unsteady_figures.py      (writes docs/figures/*.png; about a minute)
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from flapfoil import kinematics  # noqa: E402
from flapfoil.validation import experiments, theory  # noqa: E402
from flapfoil.case import Case, Setup  # noqa: E402
from flapfoil.models import theodorsen  # noqa: E402
from flapfoil.polars.table import Polars  # noqa: E402
from flapfoil.runner import run_case  # noqa: E402
from flapfoil.sections import section_family  # noqa: E402
from flapfoil.thin_airfoil import polar_table  # noqa: E402

OUT = Path(__file__).parent / "figures"


def parts_figure(model, path, names):
    r = run_case(Case(), model)
    h = r.histories["morphing"]
    n = h.steps_per_cycle
    t = np.linspace(0, 1, n, endpoint=False)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, kind in zip(axes, ("thrust", "vertical")):
        ax.plot(t, 1e3 * getattr(h, kind)[..., -n:].ravel(), "k", lw=2, label="total")
        for name in names:
            key = f"{kind}_{name}"
            if key in h.parts:
                ax.plot(t, 1e3 * h.parts[key][..., -n:].ravel(), label=name.replace("_", " "))
        ax.set_xlabel("t / T")
        ax.set_ylabel(f"{kind} [mN]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"{model}: morphing foil, paper's case (k = {r.derived.reduced_frequency:.2f})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


GARRICK_MOTIONS = {  # (h0/c or None for omega h0 / U = 0.1, theta0, Psi)
    "pure heave": (None, 0.0, math.pi / 2),
    "pure pitch": (0.0, math.radians(1.0), 0.0),
    "heave + pitch, Psi = 90": (0.01, math.radians(0.5), math.pi / 2),
    "heave + pitch, Psi = 60": (0.01, math.radians(0.5), math.pi / 3),
}


def garrick_errors(ks, steps=512):
    """Relative error of the time-domain model's mean thrust and power against Garrick, per
    motion: (periodic model with exact C(k), Garrick evaluated with Jones' fit = the old model)."""
    c, U, pivot = 0.1, 0.1, 1 / 3
    thin = Polars(polar_table(section_family("NACA0012", "NACA6412")), 1.0)
    setup = Setup(density=1000.0, viscosity=1e-6, chord=c, span=0.1, pivot=pivot,
                  options=theodorsen.TheodorsenTable(viscous_drag=False))
    out = {}
    for name, (h0_c, theta0, psi) in GARRICK_MOTIONS.items():
        rows = []
        for k in ks:
            p = kinematics.MotionParameters(speed=U, frequency=k * U / (math.pi * c),
                                            heave_amplitude=(0.05 / k if h0_c is None else h0_c) * c,
                                            pitch_amplitude=theta0, heave_phase=psi, schedule="none")
            m = kinematics.sample_motion(p, steps, 1, 1)
            h = theodorsen.simulate(setup, m, thin)
            args = (2 * math.pi * float(m.frequency.squeeze()), U, c, pivot, theodorsen.first_harmonic(m.h, steps),
                    theodorsen.first_harmonic(m.theta, steps), 1000.0, 0.1)
            exact = theodorsen.garrick(*args)
            jones = theodorsen.garrick(*args, lift_deficiency=theodorsen.jones_function)
            model = (np.mean(h.thrust[..., h.measured]), np.mean(h.power[..., h.measured]))
            rows.append([abs(v / float(exact[key]) - 1) for v, key in zip(model, ("mean_thrust_n", "mean_power_w"))]
                        + [abs(float(jones[key]) / float(exact[key]) - 1) for key in ("mean_thrust_n", "mean_power_w")])
        out[name] = np.array(rows)
    return out


def theodorsen_figure(path):
    """C(k) and Jones' fit; the model's mean thrust and power against Garrick over k = 0.05..5."""
    ks = np.geomspace(0.05, 5.0, 25)
    errors = garrick_errors(ks)
    kk = np.geomspace(0.01, 5, 300)
    C = theodorsen.theodorsen_function(kk)
    J = theodorsen.jones_function(kk)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    axes[0].semilogx(kk, C.real, "k", label="F(k) (Hankel)")
    axes[0].semilogx(kk, C.imag, "k--", label="G(k) (Hankel)")
    axes[0].semilogx(kk, J.real, "tab:blue", lw=1, label="F, Jones fit")
    axes[0].semilogx(kk, J.imag, "tab:blue", ls="--", lw=1, label="G, Jones fit")
    axes[0].set_xlabel("k")
    axes[0].legend(fontsize=7)
    axes[0].set_title("Theodorsen's function C(k)")
    print("worst |error| against Garrick, k = 0.05..5: model (exact C(k)) thrust, power | Jones' fit thrust, power")
    for i, (name, e) in enumerate(errors.items()):
        colour = f"C{i}"
        axes[1].loglog(ks, 100 * np.maximum(e[:, 0], 1e-14), "o-", color=colour, ms=3, label=f"{name}: model")
        axes[1].loglog(ks, 100 * e[:, 2], ":", color=colour, lw=1, label=f"{name}: Jones' C(k)")
        print(f"  {name:24s} {100 * e[:, 0].max():.1e} %, {100 * e[:, 1].max():.1e} % | "
              f"{100 * e[:, 2].max():.2f} % (k = {ks[np.argmax(e[:, 2])]:.2f}), {100 * e[:, 3].max():.2f} %")
    axes[1].axhline(0.5, color="k", lw=0.8, ls="--")
    axes[1].text(0.06, 0.6, "0.5 %", fontsize=7)
    axes[1].set_xlabel("k")
    axes[1].set_ylabel("|mean thrust / Garrick - 1| [%]")
    axes[1].legend(fontsize=6, ncol=2)
    axes[1].set_title("time-domain model vs Garrick (inviscid, small amplitude)")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def validation_figure(path):
    """Every registered model against Garrick and the experiments."""
    from flapfoil.models import MODELS

    results = {n: experiments.sweep_model(n, 64) for n in MODELS}
    experiments.figure(results, theory.sweep_garrick(), experiments.load_experiments(), path)


if __name__ == "__main__":
    OUT.mkdir(exist_ok=True)
    parts_figure("quasi-steady+added-mass", OUT / "added_mass_parts.png", ("circulatory", "added_mass"))
    parts_figure("theodorsen", OUT / "theodorsen_parts.png",
                 ("circulatory", "suction", "camber", "added_mass", "viscous"))
    theodorsen_figure(OUT / "theodorsen_closed_form.png")
    validation_figure(OUT / "validation.png")
