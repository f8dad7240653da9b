"""A model's periodic signals evaluated at arbitrary cycle phases (shared by the
comparison and the synthetic-data generator)."""

from __future__ import annotations

import numpy as np

TWO_PI = 2 * np.pi


def model_history(case, model=None, foil="morphing"):
    """(History, Motion, Derived) of one foil of the case through a registered model."""
    from .. import models
    from ..case import derive
    from ..runner import model_polars, motion_for, simulate_foil

    model = models.resolve(model or case.simulation.model, "--model")
    d = derive(case)
    return simulate_foil(case, foil, model_polars(case, model, d), model, d), motion_for(case, foil, d), d


def at_phase(series, steps_per_cycle, phase):
    """Last sampled cycle of `series` (phase 2 pi i / n) interpolated periodically at `phase`."""
    y = np.asarray(series)[..., -steps_per_cycle:].ravel()
    grid = TWO_PI * np.arange(steps_per_cycle) / steps_per_cycle
    return np.interp(np.mod(phase, TWO_PI), grid, y, period=TWO_PI)
