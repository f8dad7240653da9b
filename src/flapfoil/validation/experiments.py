"""Every fast model against oscillating-foil experiments, with Garrick's theory beside them
(validation.theory; the dynamic-stall model also against measured pitching loops: validation.stall_loops).

Runs the NACA 0012 (symmetric foil) of Anderson et al. (1998) / Read et al. (2003) kinematics:
h0/c = 0.75, Psi = 90 deg, pivot at 1/3 chord, Re = 40 000, C_T and efficiency over St for
several alpha_max, through every fast model (`models.fast_models`); adds Garrick's inviscid closed
form and the experimental points of data/experiments.csv (each with its source). A model that
fails is reported with its error, never skipped.
"""

from __future__ import annotations

import csv
import math
import traceback
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from .. import models
from ..case import case_from_dict, derive
from ..errors import InputError
from ..metrics import cycle_metrics
from ..runner import model_polars, run_case, simulate_foil

STROUHAL = (0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45)
ALPHA_MAX_DEG = (15.0, 20.0, 35.0)
BASE = {"flow": {"speed": 0.4, "viscosity": 1.0e-6}, "foil": {"chord": 0.1, "span": 0.1, "pivot": 1 / 3},
        "motion": {"heave_over_chord": 0.75, "phase_deg": 90.0}}


def load_experiments() -> list[dict]:
    """Rows of data/experiments.csv (numbers as floats, blanks as None)."""
    text = resources.files("flapfoil").joinpath("data/experiments.csv").read_text()
    rows = []
    for row in csv.DictReader(text.splitlines()):
        for key in ("h0_c", "psi_deg", "pivot", "alpha_max_deg", "strouhal", "thrust_coefficient", "efficiency"):
            row[key] = float(row[key]) if row[key] else None
        rows.append(row)
    return rows


def case_at(strouhal, alpha_max_deg, steps_per_cycle=64, cycles=2, settle_cycles=2, polars="neuralfoil"):
    data = {k: dict(v) for k, v in BASE.items()}
    data["motion"].update(strouhal=strouhal, alpha_max_deg=alpha_max_deg)
    data["simulation"] = {"steps_per_cycle": steps_per_cycle, "cycles": cycles,
                          "settle_cycles": settle_cycles, "polars": polars}
    return case_from_dict(data, "validation")


@dataclass
class Sweep:
    """C_T and efficiency on the (alpha_max, St) grid; NaN where alpha_max is unreachable."""

    ct: dict = field(default_factory=dict)
    eta: dict = field(default_factory=dict)
    error: str | None = None


def sweep_model(model, steps_per_cycle=64, polars="neuralfoil", progress=None) -> Sweep:
    out = Sweep()
    try:
        model = models.resolve(model)
        table = None
        for a in ALPHA_MAX_DEG:
            for st in STROUHAL:
                try:
                    case = case_at(st, a, steps_per_cycle, polars=polars)
                    d = derive(case)
                except InputError:
                    out.ct[a, st] = out.eta[a, st] = float("nan")
                    continue
                table = table if table is not None else model_polars(case, model, d)
                h = simulate_foil(case, "symmetric", table, model, d)
                m = cycle_metrics(h, case.flow.density, case.foil.chord, case.foil.span)
                out.ct[a, st], out.eta[a, st] = float(m["thrust_coefficient"]), float(m["efficiency"])
                if progress:
                    progress()
    except Exception as err:  # noqa: BLE001  (reported in the validation report)
        out.error = f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}"
    return out


def default_case_gains(model) -> dict:
    """Thrust gain and metrics of the paper's case (the README table), or the error."""
    try:
        r = run_case(case_from_dict({}), model)
        return {"thrust_gain": r.thrust_gain, "symmetric_mn": 1e3 * r.metrics["symmetric"]["mean_thrust_n"],
                "morphing_mn": 1e3 * r.metrics["morphing"]["mean_thrust_n"],
                "eta_symmetric": r.metrics["symmetric"]["efficiency"],
                "eta_morphing": r.metrics["morphing"]["efficiency"]}
    except Exception as err:  # noqa: BLE001
        return {"error": f"{type(err).__name__}: {err}"}


def figure(results: dict, garrick_sweep: Sweep, experiments: list[dict], path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(ALPHA_MAX_DEG), figsize=(4 * len(ALPHA_MAX_DEG), 6.5), sharex=True)
    st = np.array(STROUHAL)
    for j, a in enumerate(ALPHA_MAX_DEG):
        for row, attr, label in ((0, "ct", "C_T"), (1, "eta", "efficiency")):
            ax = axes[row, j]
            for name, sw in results.items():
                if sw.error is None:
                    ax.plot(st, [getattr(sw, attr)[a, s] for s in STROUHAL], "o-", ms=3, label=name)
            ax.plot(st, [getattr(garrick_sweep, attr)[a, s] for s in STROUHAL], "k--", label="Garrick (inviscid)")
            key = "thrust_coefficient" if attr == "ct" else "efficiency"
            for e in experiments:
                if e["alpha_max_deg"] != a or e[key] is None:
                    continue
                tag = f"{e['source']} ({e['location']})"
                if e["strouhal"] is None:
                    ax.axhline(e[key], color="tab:red", ls=":", label=f"{tag}: peak")
                else:
                    ax.plot(e["strouhal"], e[key], "r*", ms=10, label=tag)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(f"alpha_max = {a:g} deg")
            else:
                ax.set_xlabel("St")
                ax.set_ylim(-0.2, 1.05)
    handles = {}
    for ax in axes.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=3, fontsize=7)
    fig.suptitle("NACA 0012, h0/c = 0.75, Psi = 90 deg, pivot c/3, Re = 4e4 (symmetric foil)", fontsize=10)
    fig.tight_layout(rect=(0, 0.12, 1, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(results: dict, garrick_sweep: Sweep, experiments: list[dict], gains: dict, figure_name: str,
           stall_lines: list[str] | None = None) -> str:
    """The validation report, Markdown; `stall_lines`: the dynamic-stall section (stall_loops.report_lines)."""
    lines = ["# flapfoil validation report", "",
             "Symmetric NACA 0012, h0/c = 0.75, Psi = 90 deg, pivot at c/3, Re = 40 000 (Anderson et al. 1998;",
             "Read, Hover & Triantafyllou 2003). Garrick (1936) is linear inviscid theory (no stall, no drag).",
             "Experimental entries are approximate (see the `note` column of data/experiments.csv).", "",
             f"![C_T and efficiency vs St]({figure_name})", "",
             "## Default case (the paper's): morphing thrust gain per model", "",
             "| model | thrust gain | symmetric T [mN] | morphing T [mN] | eta sym | eta morph |",
             "|---|---|---|---|---|---|"]
    for name, g in gains.items():
        if "error" in g:
            lines.append(f"| {name} | error: {g['error']} | | | | |")
        else:
            lines.append(f"| {name} | {g['thrust_gain']:.3f} | {g['symmetric_mn']:.2f} | {g['morphing_mn']:.2f} | "
                         f"{g['eta_symmetric']:.3f} | {g['eta_morphing']:.3f} |")
    lines += ["", *(stall_lines or []), "## C_T and efficiency vs St", ""]
    header = "| alpha_max [deg] | St | " + " | ".join(f"{n} C_T / eta" for n in [*results, "Garrick"]) + " |"
    lines += [header, "|" + "---|" * (len(results) + 3)]
    for a in ALPHA_MAX_DEG:
        for st in STROUHAL:
            cells = []
            for sw in [*results.values(), garrick_sweep]:
                ct, eta = sw.ct.get((a, st), float("nan")), sw.eta.get((a, st), float("nan"))
                cells.append("failed" if sw.error else ("unreachable" if math.isnan(ct) else f"{ct:.3f} / {eta:.3f}"))
            lines.append(f"| {a:g} | {st:g} | " + " | ".join(cells) + " |")
    failures = {n: sw.error for n, sw in results.items() if sw.error}
    if failures:
        lines += ["", "## Model failures", ""]
        for n, e in failures.items():
            lines += [f"### {n}", "", "```", e.strip(), "```", ""]
    lines += ["", "## Experimental data used", "", "| source | where | alpha_max | St | C_T | eta | note |",
              "|---|---|---|---|---|---|---|"]
    fmt = lambda v: "" if v is None else f"{v:g}"  # noqa: E731
    for e in experiments:
        lines.append(f"| {e['source']}, {e['reference']} | {e['location']} | {fmt(e['alpha_max_deg'])} | "
                     f"{fmt(e['strouhal'])} | {fmt(e['thrust_coefficient'])} | {fmt(e['efficiency'])} | {e['note']} |")
    return "\n".join(lines) + "\n"


def model_names() -> list[str]:
    return models.fast_models()
