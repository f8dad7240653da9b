"""The fast models against the CFD reference set (cfd.reference, data/cfd_reference.csv): each
model on every reference point with the same motion and finite-rate camber schedule, its C_T,
efficiency, thrust gain and peak vertical force against the CFD's, and the rms errors per model."""

from __future__ import annotations

import math

from ..cfd.reference import FOILS, point_of
from ..runner import run_case


def compare(rows: list[dict], model_names: list[str], progress=None) -> list[dict]:
    """Each fast model on each reference case (same motion, same finite-rate camber schedule,
    NeuralFoil polars): its C_T, efficiency and gain against the CFD's, relative errors."""
    out = []
    for r in rows:
        case = point_of(r).case(r["mesh"], int(r["cycles"]), int(r["settle_cycles"]))
        for name in model_names:
            result = run_case(case, name)
            entry = {"point": r["point"], "mesh": r["mesh"], "model": name, "thrust_gain": result.thrust_gain,
                     "cfd_thrust_gain": r["thrust_gain"]}
            for foil in FOILS:
                for m in ("thrust_coefficient", "efficiency", "peak_vertical_n"):
                    entry[f"{foil}_{m}"] = result.metrics[foil][m]
                    entry[f"cfd_{foil}_{m}"] = r[f"{foil}_{m}"]
            out.append(entry)
            if progress:
                progress()
    return out


KEYS = ("thrust_coefficient", "efficiency", "thrust_gain", "peak_vertical_n")


def errors(entries: list[dict]) -> dict[str, dict[str, float]]:
    """Per model, over the reference points: rms errors in C_T and efficiency (both foils) and
    in the thrust gain, absolute, next to the CFD's own rms values for scale, and the mean
    ratio model / CFD of each (its bias: below 1, the model under-predicts)."""
    by_model: dict[str, list[dict]] = {}
    for e in entries:
        by_model.setdefault(e["model"], []).append(e)
    rms = lambda xs: math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")  # noqa: E731
    table = {}
    for name, es in by_model.items():
        row = {}
        for key in KEYS:
            per_foil = key != "thrust_gain"
            pairs = ([(e[f"{f}_{key}"], e[f"cfd_{f}_{key}"]) for e in es for f in FOILS] if per_foil
                     else [(e[key], e[f"cfd_{key}"]) for e in es])
            row[f"{key}_rms_error"] = rms([a - b for a, b in pairs])
            row[f"{key}_cfd_rms"] = rms([b for _, b in pairs])
            row[f"{key}_mean_ratio"] = sum(a / b for a, b in pairs) / len(pairs)
        table[name] = row
    return table


def report(rows: list[dict], entries: list[dict], table: dict) -> str:
    """Markdown: the rms errors per model, then every point's values (CFD and each model)."""
    lines = ["# Fast models against the CFD reference set", "",
             f"{len(rows)} OpenFOAM points (data/cfd_reference.csv), both foils; fast models on NeuralFoil polars",
             "with the same finite-rate camber schedule.", "",
             "| model | C_T rms error (model / cfd) | efficiency rms error (model / cfd) | "
             "thrust gain rms error (model / cfd) | peak vertical force rms error, N (model / cfd) |",
             "|---|---|---|---|---|"]
    first = next(iter(table.values()))
    lines.append("| (CFD rms value) | " + " | ".join(f"{first[k + '_cfd_rms']:.3f}" for k in KEYS) + " |")
    lines += ["| " + " | ".join([n] + [f"{e[k + '_rms_error']:.3f} ({e[k + '_mean_ratio']:.2f})" for k in KEYS]) + " |"
              for n, e in table.items()]
    lines += ["", "| point | model | C_T sym (cfd) | C_T morph (cfd) | eta sym (cfd) | eta morph (cfd) | gain (cfd) "
              "| peak vertical sym, N (cfd) | peak vertical morph, N (cfd) |", "|---|---|---|---|---|---|---|---|---|"]
    for e in entries:
        cell = lambda k: f"{e[k]:.3f} ({e['cfd_' + k]:.3f})"  # noqa: E731
        lines.append(f"| {e['point']} | {e['model']} | {cell('symmetric_thrust_coefficient')} | "
                     f"{cell('morphing_thrust_coefficient')} | {cell('symmetric_efficiency')} | "
                     f"{cell('morphing_efficiency')} | {cell('thrust_gain')} | {cell('symmetric_peak_vertical_n')} | "
                     f"{cell('morphing_peak_vertical_n')} |")
    return "\n".join(lines) + "\n"
