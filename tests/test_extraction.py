"""Power extraction (the oscillating-foil turbine, the water drives the foil): every 2D fast model
adds `extraction_efficiency` and `swept_height_m` when the mean power is negative."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cli_helpers import run_subprocess
from flapfoil import models
from flapfoil.case import case_from_dict
from flapfoil.runner import run_case

#: Kinsey & Dumas (2008) case I kinematics (f* = 0.14, theta0 = 76.33 deg, h0 = c, pivot c/3,
#: heave leading pitch by 90 deg), at Re = 1e5 where every polar source is confident.
TURBINE = {"flow": {"speed": 1.0},
           "foil": {"chord": 0.1, "section": "NACA0015", "morph_section": "NACA0015", "pivot": 1 / 3},
           "motion": {"frequency_hz": 1.4, "heave_over_chord": 1.0, "pitch_amplitude_deg": 76.33,
                      "phase_deg": 90.0, "camber_transition_time": 0.05},
           "simulation": {"cycles": 1, "settle_cycles": 1, "steps_per_cycle": 128}}


def _swept_height(case) -> float:
    """Overall vertical extent of the leading and trailing edges, sampled densely here."""
    m = case.motion
    t = np.linspace(0, 1 / m.frequency_hz, 20001)
    w = 2 * np.pi * m.frequency_hz
    theta = np.radians(m.pitch_amplitude_deg) * np.sin(w * t)
    h = m.heave_over_chord * case.foil.chord * np.sin(w * t + np.radians(m.phase_deg))
    c, xp = case.foil.chord, case.foil.pivot
    edges = np.concatenate([h + xp * c * np.sin(theta), h - (1 - xp) * c * np.sin(theta)])
    return float(edges.max() - edges.min())


@pytest.mark.parametrize("name", models.fast_models(two_dimensional=True))
def test_every_model_reports_extraction_efficiency_when_the_water_drives_the_foil(name):
    case = case_from_dict(TURBINE)
    m = run_case(case, name).metrics["symmetric"]
    assert m["mean_power_w"] < 0
    d = _swept_height(case)
    assert m["swept_height_m"] == pytest.approx(d, rel=1e-3)   # 2.56 c for these kinematics
    assert m["extraction_efficiency"] == pytest.approx(
        -m["mean_power_w"] / (0.5 * case.flow.density * case.flow.speed**3 * d * case.foil.span), rel=1e-3)
    assert 0 < m["extraction_efficiency"] < 16 / 27                # below Betz's limit


def test_a_propulsor_has_no_extraction_keys_and_the_json_carries_them(tmp_path):
    paper = run_case(case_from_dict({"simulation": {"steps_per_cycle": 64}}), "quasi-steady")
    assert all("extraction_efficiency" not in m for m in paper.metrics.values())
    f = tmp_path / "turbine.toml"
    f.write_text("\n".join(f"[{table}]\n" + "\n".join(f"{k} = {json.dumps(v)}" for k, v in values.items())
                           for table, values in TURBINE.items()))
    code, out, err = run_subprocess(["run", f, "--model", "theodorsen", "--json"])
    assert code == 0, err
    foil = json.loads(out)["foils"]["symmetric"]
    assert foil["extraction_efficiency"] > 0 and foil["swept_height_m"] == pytest.approx(0.256, abs=0.002)
