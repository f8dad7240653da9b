"""Garrick's (1936) inviscid thrust and efficiency of a harmonically heaving and pitching plate
(models.theodorsen.garrick) on the grid of the experiments (validation.experiments)."""

from __future__ import annotations

import math

import numpy as np

from ..case import derive
from ..errors import InputError
from .experiments import ALPHA_MAX_DEG, STROUHAL, Sweep, case_at


def garrick_point(case):
    """Garrick's inviscid C_T and efficiency for the case's harmonic heave + pitch."""
    from ..models.theodorsen import garrick

    d = derive(case)
    psi = math.radians(case.motion.phase_deg)
    omega = 2 * math.pi * d.frequency_hz
    g = garrick(omega, case.flow.speed, case.foil.chord, case.foil.pivot,
                -1j * d.heave_amplitude * np.exp(-1j * psi), -1j * d.pitch_amplitude)
    return float(g["thrust_coefficient"]), float(g["efficiency"])


def sweep_garrick() -> Sweep:
    out = Sweep()
    for a in ALPHA_MAX_DEG:
        for st in STROUHAL:
            try:
                out.ct[a, st], out.eta[a, st] = garrick_point(case_at(st, a))
            except InputError:
                out.ct[a, st] = out.eta[a, st] = float("nan")
    return out
