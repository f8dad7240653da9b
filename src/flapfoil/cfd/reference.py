"""The CFD reference set: OpenFOAM runs of the paper's motion on a grid around its case (both
foils), stored in data/cfd_reference.csv, and the fast models' errors against it.

Made (and extended, resuming: finished points are skipped, each run is cached) by
    python docs/cfd_runs.py run && python docs/cfd_runs.py write
Every point is the paper's case (NACA 0012 / 6412, h0/c = 0.75, Psi = 90 deg, pivot c/3,
Re = 1e4) at a Strouhal number and an alpha_max of the grid, or the paper's own point
(St 0.3, theta0 = 10 deg), with the camber switches ramped over motion.camber_transition_time
(0.5 s: the CFD cannot switch instantly; the fast models are run with the same schedule).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..case import Case, case_from_dict

GRID_STROUHAL = (0.2, 0.3, 0.4)
GRID_ALPHA_MAX_DEG = (15.0, 25.0)
FILE = "data/cfd_reference.csv"
FOILS = ("symmetric", "morphing")
METRICS = ("thrust_coefficient", "efficiency", "mean_thrust_n", "mean_power_w", "peak_vertical_n")
COLUMNS = ("point", "strouhal", "alpha_max_deg", "theta0_deg", "mesh", "cycles", "settle_cycles",
           "transition_time_s", *(f"{foil}_{m}" for foil in FOILS for m in METRICS), "thrust_gain")


@dataclass(frozen=True)
class Point:
    name: str
    strouhal: float
    alpha_max_deg: float | None = None     # None: the paper's theta0 = 10 deg

    def case(self, mesh: str = "coarse", cycles: int = 1, settle_cycles: int = 1) -> Case:
        motion = {"strouhal": self.strouhal, "camber_schedule": "finite-rate"}
        if self.alpha_max_deg is not None:
            motion["alpha_max_deg"] = self.alpha_max_deg
        return case_from_dict({"motion": motion, "simulation": {"model": "cfd", "cycles": cycles,
                                                                "settle_cycles": settle_cycles},
                               "cfd": {"mesh": mesh}}, f"reference point {self.name}")


POINTS = (Point("paper", 0.3),) + tuple(Point(f"St{st:g}_a{a:g}", st, a)
                                        for st in GRID_STROUHAL for a in GRID_ALPHA_MAX_DEG)


def row(point: Point, result) -> dict:
    """A CSV row of a finished `runner.RunResult`."""
    case, d = result.case, result.derived
    out = {"point": point.name, "strouhal": point.strouhal, "alpha_max_deg": math.degrees(d.alpha_max),
           "theta0_deg": math.degrees(d.pitch_amplitude), "mesh": case.table("cfd").mesh,
           "cycles": case.simulation.cycles, "settle_cycles": case.simulation.settle_cycles,
           "transition_time_s": case.motion.camber_transition_time, "thrust_gain": result.thrust_gain}
    for foil in FOILS:
        out.update({f"{foil}_{m}": result.metrics[foil][m] for m in METRICS})
    return out


def load(path: Path | None = None) -> list[dict]:
    """Rows of the stored reference set (numbers as floats)."""
    text = path.read_text() if path else resources.files("flapfoil").joinpath(FILE).read_text()
    rows = []
    for r in csv.DictReader(line for line in text.splitlines() if not line.startswith("#")):
        rows.append({k: (v if k in ("point", "mesh") else float(v)) for k, v in r.items()})
    return rows


def point_of(r: dict) -> Point:
    return next(p for p in POINTS if p.name == r["point"])


def compare(rows: list[dict], model_names: list[str], progress=None) -> list[dict]:
    """Each fast model on each reference case (same motion, same finite-rate camber schedule,
    NeuralFoil polars): its C_T, efficiency and gain against the CFD's, relative errors."""
    from ..runner import run_case

    out = []
    for r in rows:
        case = point_of(r).case(r["mesh"], int(r["cycles"]), int(r["settle_cycles"]))
        case.motion.camber_transition_time = r["transition_time_s"]
        for name in model_names:
            result = run_case(case, name)
            entry = {"point": r["point"], "model": name, "thrust_gain": result.thrust_gain,
                     "cfd_thrust_gain": r["thrust_gain"]}
            for foil in FOILS:
                for m in ("thrust_coefficient", "efficiency"):
                    entry[f"{foil}_{m}"] = result.metrics[foil][m]
                    entry[f"cfd_{foil}_{m}"] = r[f"{foil}_{m}"]
            out.append(entry)
            if progress:
                progress()
    return out


KEYS = ("thrust_coefficient", "efficiency", "thrust_gain")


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
             "thrust gain rms error (model / cfd) |", "|---|---|---|---|"]
    first = next(iter(table.values()))
    lines.append(f"| (CFD rms value) | {first['thrust_coefficient_cfd_rms']:.3f} | {first['efficiency_cfd_rms']:.3f} "
                 f"| {first['thrust_gain_cfd_rms']:.3f} |")
    lines += ["| " + " | ".join([n] + [f"{e[k + '_rms_error']:.3f} ({e[k + '_mean_ratio']:.2f})" for k in KEYS]) + " |"
              for n, e in table.items()]
    lines += ["", "| point | model | C_T sym (cfd) | C_T morph (cfd) | eta sym (cfd) | eta morph (cfd) | gain (cfd) |",
              "|---|---|---|---|---|---|---|"]
    for e in entries:
        cell = lambda k: f"{e[k]:.3f} ({e['cfd_' + k]:.3f})"  # noqa: E731
        lines.append(f"| {e['point']} | {e['model']} | {cell('symmetric_thrust_coefficient')} | "
                     f"{cell('morphing_thrust_coefficient')} | {cell('symmetric_efficiency')} | "
                     f"{cell('morphing_efficiency')} | {cell('thrust_gain')} |")
    return "\n".join(lines) + "\n"
