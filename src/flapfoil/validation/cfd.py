"""The fast models against the CFD reference set (cfd.reference, data/cfd_reference.csv): each
model on every reference point with the same motion and finite-rate camber schedule, its C_T,
efficiency, thrust gain and peak vertical force against the CFD's, and the rms errors per model
over the set's mesh level (coarse); the points rerun on the medium mesh give the set's mesh error."""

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


def _rms(xs) -> float:
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def errors(entries: list[dict]) -> dict[str, dict[str, float]]:
    """Per model, over the reference points: rms errors in C_T and efficiency (both foils) and
    in the thrust gain, absolute, next to the CFD's own rms values for scale, and the mean
    ratio model / CFD of each (its bias: below 1, the model under-predicts)."""
    by_model: dict[str, list[dict]] = {}
    for e in entries:
        by_model.setdefault(e["model"], []).append(e)
    table = {}
    for name, es in by_model.items():
        row = {}
        for key in KEYS:
            per_foil = key != "thrust_gain"
            pairs = ([(e[f"{f}_{key}"], e[f"cfd_{f}_{key}"]) for e in es for f in FOILS] if per_foil
                     else [(e[key], e[f"cfd_{key}"]) for e in es])
            row[f"{key}_rms_error"] = _rms([a - b for a, b in pairs])
            row[f"{key}_cfd_rms"] = _rms([b for _, b in pairs])
            row[f"{key}_mean_ratio"] = sum(a / b for a, b in pairs) / len(pairs)
        table[name] = row
    return table


SET_MESH = "coarse"
MESH_KEYS = ("thrust_coefficient", "peak_vertical_n")


def mesh_changes(rows: list[dict]) -> list[dict]:
    """The points stored on the medium mesh as well as on the set's: the coarse / medium - 1 of each
    foil's C_T and peak vertical force and of the gain (the set's mesh error, measured where it
    was rerun)."""
    coarse = {r["point"]: r for r in rows if r["mesh"] == SET_MESH}
    out = []
    for m in (r for r in rows if r["mesh"] == "medium" and r["point"] in coarse):
        c = coarse[m["point"]]
        change = {f"{f}_{k}": c[f"{f}_{k}"] / m[f"{f}_{k}"] - 1 for f in FOILS for k in MESH_KEYS}
        out.append({"point": m["point"], "coarse": c, "medium": m, "thrust_gain": c["thrust_gain"] / m["thrust_gain"] - 1,
                    **change})
    return out


def mesh_error(changes: list[dict]) -> dict[str, float]:
    """rms over the rerun points (both foils) of each change in `mesh_changes`."""
    out = {k: _rms([c[f"{f}_{k}"] for c in changes for f in FOILS]) for k in MESH_KEYS}
    out["thrust_gain"] = _rms([c["thrust_gain"] for c in changes])
    return out


def mesh_summary(changes: list[dict]) -> str:
    """One line: the rms mesh error of `mesh_changes` (printed by the CLI, heading the report's table)."""
    e = mesh_error(changes)
    return (f"mesh error ({len(changes)} points rerun on the medium mesh), rms of coarse / medium - 1: "
            f"C_T {100 * e['thrust_coefficient']:.1f} %, thrust gain {100 * e['thrust_gain']:.1f} %, "
            f"peak vertical force {100 * e['peak_vertical_n']:.1f} % (both foils)")


def _mesh_lines(changes: list[dict]) -> list[str]:
    if not changes:
        return []
    lines = ["", f"## Mesh error: {len(changes)} points rerun on the medium mesh", "", mesh_summary(changes) + ".", "",
             "| point | C_T sym, coarse / medium | C_T morph, coarse / medium | gain, coarse / medium "
             "| peak vertical sym, N | peak vertical morph, N |", "|---|---|---|---|---|---|"]
    for c in changes:
        cell = lambda k: f"{c['coarse'][k]:.3f} / {c['medium'][k]:.3f} ({100 * c[k]:+.1f} %)"  # noqa: E731
        lines.append(f"| {c['point']} | {cell('symmetric_thrust_coefficient')} | {cell('morphing_thrust_coefficient')} "
                     f"| {cell('thrust_gain')} | {cell('symmetric_peak_vertical_n')} | {cell('morphing_peak_vertical_n')} |")
    return lines


def report(rows: list[dict], entries: list[dict], table: dict) -> str:
    """Markdown: the rms errors per model over the set's mesh level, every point's values (CFD and
    each model; medium-mesh rows marked), then the mesh error where points were rerun."""
    n_set = sum(r["mesh"] == SET_MESH for r in rows)
    lines = ["# Fast models against the CFD reference set", "",
             f"{n_set} OpenFOAM points on the {SET_MESH} mesh (data/cfd_reference.csv), both foils; fast models on "
             "NeuralFoil polars", "with the same finite-rate camber schedule; rms errors over those points.", "",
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
        point = e["point"] if e["mesh"] == SET_MESH else f"{e['point']} ({e['mesh']})"
        lines.append(f"| {point} | {e['model']} | {cell('symmetric_thrust_coefficient')} | "
                     f"{cell('morphing_thrust_coefficient')} | {cell('symmetric_efficiency')} | "
                     f"{cell('morphing_efficiency')} | {cell('thrust_gain')} | {cell('symmetric_peak_vertical_n')} | "
                     f"{cell('morphing_peak_vertical_n')} |")
    return "\n".join(lines + _mesh_lines(mesh_changes(rows))) + "\n"
