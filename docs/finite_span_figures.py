"""Validation of docs/finite_span.md: C_T of the 2D models with span_effects = "lifting-line"
against PteraSoftware's UVLM, aspect ratio 1, 2, 4, 10 and k = 0.3 ... 1.5 (validation.finite_span).

    python docs/finite_span_figures.py   ->  docs/figures/finite_span_validation.png and the
                                             markdown table (stdout), ~15 min on 2 cores
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from flapfoil.validation.finite_span import case_for, thrust_coefficient  # noqa: E402

ASPECT_RATIOS = (1, 2, 4, 10)
FREQUENCIES = (0.3, 0.6, 0.9, 1.2, 1.5)
MODELS_2D = ("theodorsen", "panel")


def table():
    rows = []
    for ar in ASPECT_RATIOS:
        for k in FREQUENCIES:
            row = {"aspect_ratio": ar, "k": k, "uvlm": thrust_coefficient(case_for("uvlm", ar, k))}
            for m in MODELS_2D:
                row[m] = thrust_coefficient(case_for(m, ar, k))
                row[f"{m}_ll"] = thrust_coefficient(case_for(m, ar, k, "lifting-line"))
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    return rows


def markdown(rows):
    head = ("| AR | k | UVLM | theodorsen 2D | theodorsen + LL | error | panel 2D | panel + LL | error |\n"
            "|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        err = {m: 100 * (r[f"{m}_ll"] / r["uvlm"] - 1) for m in MODELS_2D}
        lines.append(f"| {r['aspect_ratio']} | {r['k']:.1f} | {r['uvlm']:.3f} | {r['theodorsen']:.3f} | "
                     f"{r['theodorsen_ll']:.3f} | {err['theodorsen']:+.0f} % | {r['panel']:.3f} | "
                     f"{r['panel_ll']:.3f} | {err['panel']:+.0f} % |")
    return "\n".join(lines)


def figure(rows, out):
    fig, axes = plt.subplots(1, len(ASPECT_RATIOS), figsize=(14, 3.6), sharey=True)
    for ax, ar in zip(axes, ASPECT_RATIOS):
        rs = [r for r in rows if r["aspect_ratio"] == ar]
        k = [r["k"] for r in rs]
        ax.plot(k, [r["uvlm"] for r in rs], "ko-", label="UVLM (PteraSoftware)")
        for m, color in zip(MODELS_2D, ("C0", "C1")):
            ax.plot(k, [r[m] for r in rs], ":", color=color, label=f"{m} 2D")
            ax.plot(k, [r[f"{m}_ll"] for r in rs], "s-", color=color, label=f"{m} + lifting line")
        ax.fill_between(k, [0.85 * r["uvlm"] for r in rs], [1.15 * r["uvlm"] for r in rs], color="0.85")
        ax.set_title(f"AR = {ar}")
        ax.set_xlabel("k = pi f c / U")
    axes[0].set_ylabel("C_T (symmetric foil, inviscid)")
    axes[-1].legend(fontsize=7)
    fig.suptitle("Paper's motion (St = 0.3, theta0 = 10 deg, Psi = 90 deg); grey: UVLM +/- 15 %")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main(out=Path(__file__).parent / "figures" / "finite_span_validation.png"):
    rows = table()
    figure(rows, out)
    print(markdown(rows))


if __name__ == "__main__":
    main()
