"""Accuracy of the CFD-calibrated model (docs/calibrated.md): leave-one-out and held-out errors on
the stored CFD set, and the parity plot docs/figures/calibrated_parity.png.

    python docs/calibrated_figures.py          # prints the markdown table of docs/calibrated.md
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from flapfoil.cfd.reference import load  # noqa: E402
from flapfoil.models import calibrated  # noqa: E402
from flapfoil.runner import FOILS  # noqa: E402
from flapfoil.validation import calibration  # noqa: E402

FIGURE = Path(__file__).resolve().parent / "figures" / "calibrated_parity.png"
PANELS = (("mean_thrust_n", 1e3, "mean thrust, mN"), ("peak_vertical_n", 1e3, "peak |vertical force|, mN"),
          ("thrust_gain", 1.0, "thrust gain"))


def _values(entry: dict, key: str):
    """(CFD, base, calibrated, calibrated one sigma) of one parity entry, both foils or the gain."""
    if key != "thrust_gain":
        return [(entry["cfd"][f][key], entry["base"][f][key], *entry["calibrated"][f][key]) for f in FOILS]
    t = lambda d: d["morphing"]["mean_thrust_n"] / d["symmetric"]["mean_thrust_n"]  # noqa: E731
    c = entry["calibrated"]
    gain = c["morphing"]["mean_thrust_n"][0] / c["symmetric"]["mean_thrust_n"][0]
    return [(t(entry["cfd"]), t(entry["base"]), gain, np.hypot(c["morphing"]["mean_thrust_n"][1],
                                                               c["symmetric"]["mean_thrust_n"][1]))]


def parity(acc: dict, path: Path = FIGURE) -> Path:
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), constrained_layout=True)
    for ax, (key, scale, label) in zip(axes, PANELS):
        for part, marker, name in (("leave_one_out", "o", "calibrated, leave-one-out"),
                                   ("held_out", "s", "calibrated, held out")):
            v = np.array([row for e in acc["parity"][part] for row in _values(e, key)])
            cfd, pred, sigma = v[:, 0] * scale, v[:, 2] * scale, v[:, 3]
            ax.errorbar(cfd, pred, yerr=[np.abs(pred) * (1 - np.exp(-sigma)), np.abs(pred) * (np.exp(sigma) - 1)], fmt=marker,
                        ms=5, capsize=2, label=f"{name} (+-1 sigma)", mfc="none" if part == "held_out" else None)
            if part == "leave_one_out":
                ax.plot(cfd, v[:, 1] * scale, "x", color="0.5", label=f"base ({acc['base']}), uncorrected")
        lim = ax.get_xlim() + ax.get_ylim()
        lo, hi = min(lim), max(lim)
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.8)
        ax.set_xlabel(f"CFD {label}")
        ax.set_ylabel(f"model {label}")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"CFD-calibrated model on {acc['samples']} stored CFD points (both foils)", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def table(acc: dict) -> str:
    rows = [("C_T rms relative error", "thrust_coefficient_rms_error", ".1%"),
            ("thrust gain rms error", "thrust_gain_rms_error", ".4f"),
            ("mean power rms relative error", "mean_power_w_rms_error", ".1%"),
            ("peak vertical force rms relative error", "peak_vertical_n_rms_error", ".1%")]
    lo, ho = acc["leave_one_out"], acc["held_out"]
    lines = ["| | leave-one-out: calibrated (base) | held out: calibrated (base) |", "|---|---|---|"]
    for label, key, spec in rows:
        lines.append(f"| {label} | {lo[key]:{spec}} ({lo['base_' + key]:{spec}}) | "
                     f"{ho[key]:{spec}} ({ho['base_' + key]:{spec}}) |")
    for k in (1, 2):
        lines.append(f"| CFD values within +-{k} sigma (thrust, power, peak force; gain) | "
                     f"{lo[f'within_{k}_sigma']:.0%}; {lo[f'gain_within_{k}_sigma']:.0%} | "
                     f"{ho[f'within_{k}_sigma']:.0%}; {ho[f'gain_within_{k}_sigma']:.0%} |")
    lines.append(f"\nheld out: {', '.join(ho['points'])} ({ho['values']} values); "
                 f"leave-one-out: {len(lo['points'])} points ({lo['values']} values)")
    return "\n".join(lines)


def main():
    samples = calibration.reference_samples(load())
    acc = calibration.accuracy(samples, calibrated.fitted()["default_base"])
    print(f"saved {parity(acc)}")
    print(table(acc))


if __name__ == "__main__":
    main()
