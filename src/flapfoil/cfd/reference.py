"""The CFD reference set: OpenFOAM runs of the paper's motion on a grid around its case (both
foils), stored in data/cfd_reference.csv (the fast models against it: validation.cfd).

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
