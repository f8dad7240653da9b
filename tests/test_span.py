"""Finite span (flapfoil.span): the unsteady lifting line around every 2D model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapfoil import span
from flapfoil.case import case_from_dict, derive
from flapfoil.models.theodorsen import garrick, theodorsen_function
from flapfoil.runner import motion_for, run_case
from flapfoil.validation.finite_span import case_for, thrust_coefficient

from cli_helpers import json_of, run_cli

K_PAPER = 0.2 * math.pi  # the paper's k = pi f c / U


def test_downwash_factor_limits_and_table():
    # Prandtl's downwash at nu = 0; the table reproduces the quadrature; the wake looks ever
    # more 2D as the span-based frequency grows, so the 3D downwash fades monotonically.
    assert span.downwash_factor(0.0) == pytest.approx(1.0)
    for nu in (0.05, 0.7, 3.0, 40.0):
        assert abs(span.downwash_factor(nu) - span._kappa_direct(nu)) < 2e-3
    mags = np.abs(span.downwash_factor(np.geomspace(1e-3, 1e3, 60)))
    assert np.all(np.diff(mags) < 0) and mags[-1] < 0.05


def test_bound_circulation_ratio_quasi_steady_limit():
    assert span.bound_circulation_ratio(1e-6) == pytest.approx(1.0, abs=1e-4)
    assert abs(span.bound_circulation_ratio(0.628)) == pytest.approx(0.82, abs=0.01)


@pytest.mark.parametrize("ar", [1.0, 4.0, 10.0])
def test_theodorsen_with_lifting_line_is_the_frequency_domain_lifting_line(ar):
    # Theodorsen's model is linear: the time-domain iteration must equal the closed form, the
    # section heaving at h - W / (i omega) with W = 2 K C Q / (A + 2 K C), K = kappa R (Garrick).
    case = case_for("theodorsen", ar, K_PAPER, "lifting-line")
    d = derive(case)
    U, b, a = case.flow.speed, 0.5 * case.foil.chord, 2 * case.foil.pivot - 1
    w, h, th = 2 * math.pi * d.frequency_hz, -d.heave_amplitude, d.pitch_amplitude / 1j
    k = w * b / U
    q = 1j * w * h - U * th - b * (0.5 - a) * 1j * w * th
    kk = span.downwash_factor(k * ar) * span.bound_circulation_ratio(k)
    W = 2 * kk * theodorsen_function(k) * q / (ar + 2 * kk * theodorsen_function(k))
    closed = garrick(w, U, case.foil.chord, case.foil.pivot, h - W / (1j * w), th, lift_deficiency=theodorsen_function)
    assert thrust_coefficient(case) == pytest.approx(float(closed["thrust_coefficient"]), rel=2e-3)


@pytest.mark.parametrize("model", ["theodorsen", "quasi-steady", "quasi-steady+added-mass", "dynamic-stall"])
def test_infinite_aspect_ratio_returns_the_2d_model(model):
    # The correction vanishes like 1/A: at A = 1e2 and 1e4 the deviation from 2D shrinks 100-fold.
    def ct(ar, effects):
        c = case_from_dict({"foil": {"span": 0.1 * ar}, "simulation": {"model": model, "span_effects": effects,
                                                                       "steps_per_cycle": 128, "cycles": 1}})
        return run_case(c).metrics["morphing"]["thrust_coefficient"]

    two_d = ct(1.0, "none")
    dev = [abs(ct(ar, "lifting-line") / two_d - 1) for ar in (1e2, 1e4)]
    assert dev[1] < 1e-3 and dev[1] < dev[0] / 30


def test_thrust_falls_with_aspect_ratio_and_a_wall_doubles_it():
    cts = [thrust_coefficient(case_for("theodorsen", ar, K_PAPER, "lifting-line")) for ar in (1, 2, 4, 10)]
    two_d = thrust_coefficient(case_for("theodorsen", 1, K_PAPER))
    assert cts == sorted(cts) and cts[-1] < two_d
    wall = case_for("theodorsen", 1, K_PAPER, "lifting-line").model_copy(deep=True)
    wall.foil.root = "wall"
    assert thrust_coefficient(wall) == pytest.approx(cts[1], rel=1e-9)


def test_lifting_line_keeps_mirror_symmetry_and_zero_mean_vertical():
    c = case_from_dict({"simulation": {"span_effects": "lifting-line", "steps_per_cycle": 128, "cycles": 1}})
    r = run_case(c)
    for foil in ("symmetric", "morphing"):
        m = r.metrics[foil]
        assert abs(m["mean_vertical_n"]) < 1e-3 * m["peak_vertical_n"]
        h = r.histories[foil]
        assert h.extra["span_residual"] < span.TOLERANCE
        # the powers use the true heave rate: P_heave = -F_v h_dot
        np.testing.assert_allclose(h.power_heave, -h.vertical * motion_for(c, foil).h_dot, rtol=1e-12)


def test_run_reports_the_aspect_ratio(tmp_path, capsys, monkeypatch):
    code, out, _ = run_cli(["run", "--json"], capsys, monkeypatch)
    doc = json_of(out)
    assert code == 0 and doc["span"]["aspect_ratio"] == 1.0 and doc["span"]["span_effects"] == "none"
    assert "AR < 4" in doc["span"]["note"]
    code, out, _ = run_cli(["run"], capsys, monkeypatch)
    assert "aspect ratio 1" in out and "tip losses ignored" in out
    bad = tmp_path / "bad.toml"
    bad.write_text('[simulation]\nspan_effects = "strip"\n')
    code, _, err = run_cli(["run", str(bad)], capsys, monkeypatch)
    assert code == 2 and "simulation.span_effects" in err


def test_sweeps_apply_the_lifting_line_like_run():
    # The vectorised quasi-steady sweep path and `flapfoil run` give the same corrected thrust, to the
    # iteration's tolerance (a batch stops on its worst point; measured 1.2e-4; 2D is 45 % higher).
    import flapfoil

    base = {"simulation": {"span_effects": "lifting-line", "steps_per_cycle": 64, "cycles": 1}}
    ds = flapfoil.sweep(base=base, axes={"motion.strouhal": [0.25, 0.3]})
    for i, st in enumerate((0.25, 0.3)):
        r = run_case(case_from_dict({**base, "motion": {"strouhal": st}}))
        got = float(ds["mean_thrust_n"].sel(foil="morphing").values.ravel()[i])
        assert got == pytest.approx(r.metrics["morphing"]["mean_thrust_n"], rel=1e-3)
        assert r.histories["morphing"].extra["span_iterations"] > 1
