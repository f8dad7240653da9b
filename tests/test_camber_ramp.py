"""The finite-rate camber ramp's shape and the peak forces it gives (docs/kinematics.md).

A linear ramp's rate jumps at both ends: the camber line's acceleration there is an impulse,
so the panel method's peak vertical force grows with the sampling rate (about doubling with
each halving of the step). The smooth (cycloidal) ramp keeps rate and acceleration continuous,
and the peak converges."""

import numpy as np
import pytest

from flapfoil.case import case_from_dict
from flapfoil.runner import run_case


def _case(model, steps, ramp):
    return case_from_dict({"motion": {"camber_schedule": "finite-rate", "camber_transition_time": 0.5,
                                      "camber_ramp": ramp},
                           "simulation": {"model": model, "steps_per_cycle": steps}}, "ramp test")


def _peak(model, steps, ramp, foil="morphing"):
    return run_case(_case(model, steps, ramp), foils=(foil,)).metrics[foil]["peak_vertical_n"]


def test_smooth_ramp_peak_force_converges_in_the_panel_method():
    """Halving the step (512 -> 1024 samples a cycle) moves the morphing foil's peak by < 2 %
    on the smooth ramp (measured 0.4 %), while on the linear ramp it nearly doubles (2.27 -> 4.44 N)."""
    smooth = [_peak("panel", n, "smooth") for n in (512, 1024)]
    assert smooth[1] == pytest.approx(smooth[0], rel=0.02)
    linear = [_peak("panel", n, "linear") for n in (512, 1024)]
    assert linear[1] / linear[0] > 1.8
    assert max(smooth) < 0.2 * min(linear)


@pytest.mark.parametrize("model", ["quasi-steady", "quasi-steady+added-mass", "theodorsen", "dynamic-stall", "ldvm"])
def test_smooth_ramp_peak_force_converges(model):
    peaks = [_peak(model, n, "smooth") for n in (256, 512)]
    assert np.isfinite(peaks).all()
    assert peaks[1] == pytest.approx(peaks[0], rel=0.02)


def test_the_ldvm_marches_the_same_whatever_the_samples():
    """The LDVM marches on its own step (step_chords) with the motion sampled anew at it
    (kinematics.resample_case), so 256, 512 and 1024 samples a cycle read one march: the cycle
    means agree within 1e-4 (the box means' windows lie half a sample apart on a march that is not
    exactly periodic: measured 2e-5), and the peaks differ only by the box means (docs/ldvm.md;
    measured on the paper's smooth case: morphing 0.2911 / 0.2930 / 0.2930 N, symmetric 0.2201 /
    0.2227 / 0.2227 N). On the samples' own step the morphing peak fell 6-8 % a halving. The LEV
    circulation reported per sample interval sums to the march's, whatever the interval (measured
    within 0.1 %)."""
    runs = [run_case(_case("ldvm", n, "smooth")) for n in (256, 512, 1024)]
    for foil in ("symmetric", "morphing"):
        means = [r.metrics[foil]["mean_thrust_n"] for r in runs]
        assert max(means) - min(means) < 1e-4 * abs(means[0])
        assert runs[2].metrics[foil]["peak_vertical_n"] == pytest.approx(runs[1].metrics[foil]["peak_vertical_n"],
                                                                          rel=1e-3)
        for sign in (1, -1):
            shed = [np.sum(np.clip(sign * r.histories[foil].extra["lev_circulation"][r.histories[foil].measured],
                                   0, None)) for r in runs]
            assert max(shed) - min(shed) < 5e-3 * max(shed)
