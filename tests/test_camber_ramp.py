"""The finite-rate camber ramp's shape and the peak forces it gives (docs/kinematics.md).

A linear ramp's rate jumps at both ends: the camber line's acceleration there is an impulse,
so the panel method's peak vertical force grows with the sampling rate (about doubling with
each halving of the step). The smooth (cycloidal) ramp keeps rate and acceleration continuous,
and the peak converges."""

import numpy as np
import pytest

from flapfoil.case import case_from_dict
from flapfoil.runner import run_case


def _peak(model, steps, ramp, foil="morphing"):
    case = case_from_dict({"motion": {"camber_schedule": "finite-rate", "camber_transition_time": 0.5,
                                      "camber_ramp": ramp},
                           "simulation": {"model": model, "steps_per_cycle": steps}}, "ramp test")
    return run_case(case, foils=(foil,)).metrics[foil]["peak_vertical_n"]


def test_smooth_ramp_peak_force_converges_in_the_panel_method():
    """Halving the step (512 -> 1024 samples a cycle) moves the morphing foil's peak by < 2 %
    on the smooth ramp (measured 0.4 %), while on the linear ramp it nearly doubles (2.27 -> 4.44 N)."""
    smooth = [_peak("panel", n, "smooth") for n in (512, 1024)]
    assert smooth[1] == pytest.approx(smooth[0], rel=0.02)
    linear = [_peak("panel", n, "linear") for n in (512, 1024)]
    assert linear[1] / linear[0] > 1.8
    assert max(smooth) < 0.2 * min(linear)


LDVM_STEP = pytest.mark.xfail(strict=True, reason="LDVM's shed LEV circulation moves with its step (docs/ldvm.md): the "
                               "morphing foil's peak 0.306 / 0.288 / 0.265 N at 256 / 512 / 1024 steps")


@pytest.mark.parametrize("model", ["quasi-steady", "quasi-steady+added-mass", "theodorsen", "dynamic-stall",
                                   pytest.param("ldvm", marks=LDVM_STEP)])
def test_smooth_ramp_peak_force_converges(model):
    peaks = [_peak(model, n, "smooth") for n in (256, 512)]
    assert np.isfinite(peaks).all()
    assert peaks[1] == pytest.approx(peaks[0], rel=0.02)
