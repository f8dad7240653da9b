"""The finite-span validation of docs/finite_span.md: the paper's motion (St = 0.3, theta0 = 10 deg,
Psi = 90 deg, pivot c/3, symmetric foil, inviscid) on rectangular foils of aspect ratio A at reduced
frequency k (h0/c = pi St / (2 k)), each 2D model with span_effects = "lifting-line" against
PteraSoftware's UVLM. Used by tests/test_span.py (a fast subset) and docs/finite_span_figures.py."""

from __future__ import annotations

import math

from ..case import Case, case_from_dict, derive
from ..runner import simulate_foil

STROUHAL = 0.3
#: inviscid settings and resolution of each model in the validation
MODELS = {
    "uvlm": ({"steps_per_cycle": 40, "cycles": 1, "settle_cycles": 1}, {}),
    "theodorsen": ({"steps_per_cycle": 256, "cycles": 1, "settle_cycles": 1},
                   {"theodorsen": {"viscous_drag": False}}),
    "panel": ({"steps_per_cycle": 128, "cycles": 2, "settle_cycles": 1},
              {"panel": {"viscous_correction": False, "panels": 80}}),
}


def case_for(model: str, aspect_ratio: float, k: float, span_effects: str = "none", uvlm: dict | None = None) -> Case:
    """The validation case of `model` at aspect ratio A = s / c and reduced frequency k."""
    simulation, tables = MODELS[model]
    data = {"foil": {"span": 0.1 * aspect_ratio},
            "motion": {"strouhal": STROUHAL, "heave_over_chord": math.pi * STROUHAL / (2 * k)},
            "simulation": {**simulation, "model": model, "span_effects": span_effects}, **tables}
    if uvlm:
        data["uvlm"] = uvlm
    return case_from_dict(data)


def thrust_coefficient(case: Case) -> float:
    """Mean C_T of the case's symmetric foil over its measured cycles."""
    from .. import metrics

    d = derive(case)
    h = simulate_foil(case, "symmetric", None, case.simulation.model, d)
    return float(metrics.cycle_metrics(h, case.flow.density, case.foil.chord, case.foil.span)["thrust_coefficient"])
