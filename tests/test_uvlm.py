"""model = "uvlm": PteraSoftware's 3D vortex lattice behind the model contract (real solver, short runs)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapfoil.case import case_from_dict, derive, setup_of
from flapfoil.models import uvlm
from flapfoil.runner import motion_for, simulate_foil
from flapfoil.sections import section_family


COARSE = {"steps_per_cycle": 24, "chordwise_panels": 6, "spanwise_panels": 6}


def test_meshed_wing_follows_the_motion():
    # Heave of the pivot and pitch (nose up) recovered from the panel corners at every step.
    case = case_from_dict({})
    d = derive(case)
    m = motion_for(case, "symmetric", d)
    t, f = m.t[0] if m.t.ndim > 1 else m.t, d.frequency_hz
    heave = uvlm.sine_of(np.ravel(m.h), np.ravel(t), f)
    a, ph, mean = uvlm.sine_of(np.ravel(m.theta), np.ravel(t), f)
    options = uvlm.UvlmTable(**COARSE)
    solver = uvlm.build_solver(section_family("NACA0012", "NACA6412").coordinates(0.0), 0.1, 0.1, 1 / 3, 0.1,
                               1000.0, 1e-6, f, heave, (math.degrees(a), ph, math.degrees(mean)), 24, options)
    dt = 1 / (f * 24)
    for i, sp in enumerate(solver.unsteady_problem.steady_problems):
        panels = sp.airplanes[0].wings[0].panels
        le, te = panels[0, 0].Flpp_G_Cg, panels[-1, 0].Blpp_G_Cg
        theta = math.atan2(-(te[2] - le[2]), te[0] - le[0])
        z_pivot = le[2] + (te[2] - le[2]) / 3
        assert z_pivot == pytest.approx(d.heave_amplitude * math.sin(2 * math.pi * f * i * dt - math.pi / 2), abs=1e-12)
        assert theta == pytest.approx(d.pitch_amplitude * math.sin(2 * math.pi * f * i * dt), abs=1e-12)


def test_paper_case_thrust_and_signs():
    # AR 1, paper's motion: converged C_T = 0.41 (0.408 at 40 steps, 8 x 8 panels; 0.415 at 80 steps);
    # the coarse grid must be within 5 %. Symmetric foil: zero mean vertical force, power in.
    case = case_from_dict({"simulation": {"model": "uvlm", "steps_per_cycle": 48, "cycles": 1}, "uvlm": COARSE})
    h = simulate_foil(case, "symmetric", None, "uvlm", derive(case))
    w = h.measured
    ct = np.mean(h.thrust[..., w]) / (0.5 * 1000 * 0.1**2 * 0.1 * 0.1)
    assert ct == pytest.approx(0.41, rel=0.05)
    assert abs(np.mean(h.vertical[..., w])) < 1e-3 * np.max(np.abs(h.vertical))
    assert np.mean(h.power[..., w]) > 0


def test_steady_plate_lift_slope_and_moment():
    # A plate at 5 deg nose down, no motion, A = 4 (converged wake: 15 chords, U dt = c / 4): C_L within
    # 5 % of Helmbold's 2 pi A / (2 + sqrt(A^2 + 4)) (measured +1 %; at A = 1 PteraSoftware gives
    # 1.79 / rad against Helmbold's 1.48, docs/finite_span.md), the load pushes down (alpha > 0),
    # nose-down moment about the c/3 pivot (centre of pressure ahead of it), a small induced drag.
    options = uvlm.UvlmTable(steps_per_cycle=40, chordwise_panels=6, spanwise_panels=8)
    T, V, M = uvlm.run_ptera(section_family("NACA0012", "NACA6412").coordinates(0.0), 0.1, 0.4, 1 / 3, 0.1,
                             1000.0, 1e-6, 0.1, (0.0, 0.0, 0.0), (0.0, 0.0, -5.0), 60, options)
    q = 0.5 * 1000 * 0.1**2 * 0.1 * 0.4
    helmbold = 2 * math.pi * 4 / (2 + math.sqrt(20)) * math.radians(5)
    assert -V[-1] / q == pytest.approx(helmbold, rel=0.05)
    assert M[-1] < 0 and -0.1 * abs(V[-1]) < T[-1] < 0
    x_cp = 1 / 3 - M[-1] / (V[-1] * 0.1)        # centre of pressure / c
    assert 0.2 < x_cp < 1 / 3


def test_held_cambers():
    delta = np.array([0.0, 1, 1, 0, -1, -1, 0, 1])
    index, cambers = uvlm.held_cambers(delta)
    np.testing.assert_array_equal(cambers, [-1.0, 1.0])
    np.testing.assert_array_equal(index, [1, 1, 1, 1, 0, 0, 0, 1])
    assert uvlm.held_cambers(np.zeros(4))[1].tolist() == [0.0]


def test_wall_root_raises_thrust_coefficient():
    base = {"simulation": {"model": "uvlm", "steps_per_cycle": 48, "cycles": 1}, "uvlm": COARSE}
    cts = []
    for root in ("free", "wall"):
        case = case_from_dict({**base, "foil": {"root": root}})
        h = simulate_foil(case, "symmetric", None, "uvlm", derive(case))
        cts.append(np.mean(h.thrust[..., h.measured]))
    assert cts[1] > 1.2 * cts[0]


def test_uvlm_setup_rejects_non_sine_motion():
    with pytest.raises(Exception, match="sinusoidal"):
        uvlm.sine_of(np.sign(np.sin(np.linspace(0, 6, 50))), np.linspace(0, 6, 50), 1 / (2 * np.pi))


def test_setup_of_carries_root():
    assert setup_of(case_from_dict({"foil": {"root": "wall"}})).root == "wall"


@pytest.mark.parametrize("ar, k", [(1, 0.6), (4, 0.9)])
def test_lifting_line_against_uvlm_fast_subset(ar, k):
    # The fast subset of docs/finite_span.md's table: Theodorsen (inviscid) with span_effects =
    # "lifting-line" within 15 % of the UVLM (coarse grid here; the table uses 40 steps, 8 x 4A panels).
    from flapfoil.validation.finite_span import case_for, thrust_coefficient

    ref = thrust_coefficient(case_for("uvlm", ar, k, uvlm={**COARSE, "spanwise_panels": max(6, 2 * ar)}))
    ll = thrust_coefficient(case_for("theodorsen", ar, k, "lifting-line"))
    two_d = thrust_coefficient(case_for("theodorsen", ar, k))
    assert ll == pytest.approx(ref, rel=0.15)
    assert abs(ll - ref) < abs(two_d - ref)     # the correction moves the 2D model toward 3D
