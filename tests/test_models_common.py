"""Properties every registered model must have (same inputs, same History, same signs)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from flapfoil import metrics, models
from flapfoil.case import case_from_dict, setup_of
from flapfoil.runner import motion_for, polars_for

# Modest resolution keeps the panel model quick; the properties hold at any resolution.
CASE = {"simulation": {"steps_per_cycle": 48, "cycles": 1, "settle_cycles": 1}, "panel": {"panels": 40},
        "uvlm": {"steps_per_cycle": 16, "chordwise_panels": 4, "spanwise_panels": 4}}


@pytest.fixture(scope="module")
def case():
    return case_from_dict(CASE)


@pytest.fixture(scope="module")
def polars(case):
    return polars_for(case)


def _simulate(name, case, motion, polars):
    table = models.options_table(name)
    return models.get_model(name)(setup_of(case, case.table(table) if table else None), motion, polars)


def _mirrored(m):
    """+h/-h, +theta/-theta and mirrored camber (docs/conventions.md)."""
    flip = {k: -getattr(m, k) for k in ("h", "h_dot", "h_ddot", "theta", "theta_dot", "theta_ddot",
                                       "delta", "delta_dot")}
    return dataclasses.replace(m, **flip)


@pytest.mark.parametrize("name", models.fast_models())
def test_mirror_invariance(name, case, polars):
    # without its constants the motion is marched as a changed one is (its samples' interpolant:
    # kinematics.resample_case), so that the LDVM marches both motions alike
    m = dataclasses.replace(motion_for(case, "morphing"), constants=None)
    a, b = _simulate(name, case, m, polars), _simulate(name, case, _mirrored(m), polars)
    scale = np.max(np.abs(a.vertical))
    np.testing.assert_allclose(b.thrust, a.thrust, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(b.vertical, -a.vertical, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(b.power, a.power, rtol=0, atol=1e-9 * np.max(np.abs(a.power)))


def _metrics(name, case, polars, foil="symmetric"):
    h = _simulate(name, case, motion_for(case, foil), polars)
    return h, {k: float(v) for k, v in metrics.cycle_metrics(h, case.flow.density, case.foil.chord,
                                                              case.foil.span).items()}


# The panel model starts from rest: its starting vortex stays in the free wake and breaks the
# up/down symmetry by an amount that decays like 1/distance, i.e. like 1/cycles (measured:
# 0.94 %, 0.48 %, 0.21 % of the peak after 1, 2, 4 settling cycles at 48 steps per cycle).
STARTS_FROM_REST = {"panel"}
#: models whose leading-edge vortex shedding makes successive cycles differ by about 1 % (no start-up
#: transient to see decay: LDVM marches a warm-up cycle first); the start-up models' bound
SHEDDING = {"ldvm"}


@pytest.mark.parametrize("name", models.fast_models())
def test_symmetric_foil_zero_mean_vertical_and_signs(name, case, polars):
    h, m = _metrics(name, case, polars)
    bound = 2e-2 if name in STARTS_FROM_REST | SHEDDING else 1e-3
    assert abs(m["mean_vertical_n"]) < bound * m["peak_vertical_n"]
    # The paper's motion is a propulsor for every model: thrust and input power positive.
    assert float(m["mean_thrust_n"]) > 0 and float(m["mean_power_w"]) > 0
    assert h.thrust.shape == h.vertical.shape == h.moment.shape == h.t.shape
    for kind in ("thrust", "vertical", "moment"):
        parts = [v for k, v in h.parts.items() if k.startswith(kind + "_")]
        if parts:  # named contributions add up to the total
            np.testing.assert_allclose(np.sum(parts, axis=0), getattr(h, kind), rtol=1e-9,
                                       atol=1e-12 * np.max(np.abs(getattr(h, kind))))


@pytest.mark.parametrize("name", sorted(STARTS_FROM_REST))
def test_start_up_asymmetry_decays_with_settling(name):
    ratios = []
    for settle in (1, 2):
        case = case_from_dict({**CASE, "simulation": {**CASE["simulation"], "settle_cycles": settle}})
        _, m = _metrics(name, case, polars_for(case))
        ratios.append(abs(m["mean_vertical_n"]) / m["peak_vertical_n"])
    assert ratios[1] < 0.6 * ratios[0]
