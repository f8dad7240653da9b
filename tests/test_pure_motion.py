"""Pure pitch (h0 = 0) and pure heave (theta0 = 0): accepted by the case, derive, every model,
sweeps and the design tools; St is not applicable for pure pitch (NaN, null in JSON)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cli_helpers import json_of, run_cli
from flapfoil import kinematics, metrics, models
from flapfoil.case import case_from_dict, derive, setup_of
from flapfoil.errors import InputError
from flapfoil.models.theodorsen import garrick
from flapfoil.runner import motion_for, polars_for, run_case

U, C = 0.1, 0.1
K_HIGH = 3.0                                   # k = pi f c / U
PITCH = {"motion": {"heave_over_chord": 0.0, "frequency_hz": K_HIGH * U / (math.pi * C), "pitch_amplitude_deg": 5.0}}
HEAVE = {"motion": {"pitch_amplitude_deg": 0.0}}
#: models marched from rest (their start-up, and LDVM's leading-edge shedding, leave ~1 % of the peak)
FROM_REST = ("panel", "ldvm")
COARSE = {"simulation": {"steps_per_cycle": 48, "cycles": 1, "settle_cycles": 1}, "panel": {"panels": 40}}


def test_pure_pitch_needs_the_frequency(capsys, monkeypatch, tmp_path):
    f = tmp_path / "pitch.toml"
    f.write_text("[motion]\nheave_over_chord = 0.0\n")
    code, out, err = run_cli(["run", f], capsys, monkeypatch)
    assert code == 2 and out == ""
    assert err.startswith("error: motion.frequency_hz: pure pitch") and err.count("\n") == 1
    with pytest.raises(InputError, match="motion.strouhal: pure pitch"):
        derive(case_from_dict({"motion": {"heave_amplitude": 0.0, "strouhal": 0.3}}))


def test_pure_pitch_derived_values_and_json_keys(capsys, monkeypatch, tmp_path):
    d = derive(case_from_dict(PITCH))
    assert math.isnan(d.strouhal) and d.heave_amplitude == 0.0
    assert d.alpha_max == pytest.approx(math.radians(5.0), abs=1e-12)   # alpha = -theta: gamma = 0
    assert d.reduced_frequency == pytest.approx(K_HIGH)
    # alpha_max given instead of theta0: theta0 = alpha_max
    d2 = derive(case_from_dict({"motion": {**PITCH["motion"], "pitch_amplitude_deg": None, "alpha_max_deg": 7.0}}))
    assert math.degrees(d2.pitch_amplitude) == pytest.approx(7.0, abs=1e-12)
    f = tmp_path / "pitch.toml"
    f.write_text("[motion]\nheave_over_chord = 0.0\nfrequency_hz = 0.5\n[simulation]\nsteps_per_cycle = 64\n")
    code, out, _ = run_cli(["run", f, "--json"], capsys, monkeypatch)
    _, paper, _ = run_cli(["run", "--json", "--model", "quasi-steady"], capsys, monkeypatch)
    doc, ref = json_of(out), json_of(paper)
    assert code == 0 and set(doc["derived"]) == set(ref["derived"]) and doc["derived"]["strouhal"] is None
    for foil in ("symmetric", "morphing"):
        assert set(doc["foils"][foil]) == set(ref["foils"][foil])
        assert all(v is not None for v in doc["foils"][foil].values())
    assert doc["derived"]["heave_amplitude_m"] == 0.0


def test_pure_heave_derived_values_and_camber():
    """theta0 = 0: alpha_max is the peak inflow angle atan(2 pi f h0 / U) = 43.3 deg; the
    sign-pitch schedule has no pitch to follow (delta = 0, gain exactly 1), sign-alpha does."""
    d = derive(case_from_dict(HEAVE))
    assert math.degrees(d.alpha_max) == pytest.approx(math.degrees(math.atan(2 * math.pi * 0.2 * 0.075 / 0.1)), abs=1e-9)
    assert d.strouhal == pytest.approx(0.3)
    case = case_from_dict({**HEAVE, **COARSE})
    assert run_case(case).thrust_gain == 1.0
    alpha = case_from_dict({"motion": {"pitch_amplitude_deg": 0.0, "camber_schedule": "sign-alpha"}, **COARSE})
    assert run_case(alpha).thrust_gain > 1.05


def _symmetric_metrics(name, data):
    case = case_from_dict({**data, **COARSE})
    table = models.options_table(name)
    h = models.get_model(name)(setup_of(case, case.table(table) if table else None),
                               motion_for(case, "symmetric"), polars_for(case))
    return h, metrics.as_floats(metrics.cycle_metrics(h, case.flow.density, case.foil.chord, case.foil.span))


@pytest.mark.parametrize("name", models.fast_models())
def test_every_model_pure_pitch(name):
    """Symmetric foil pitching 5 deg about c/3 at k = 3: zero mean vertical force (the panel
    model and LDVM start from rest: 2 % of the peak), no energy extracted (mean power >= round-off;
    quasi-steady: exactly 0 in theory, the moment is in phase with theta), and no model
    beats Garrick's inviscid thrust (1.60 mN; viscous drag only lowers it)."""
    h, m = _symmetric_metrics(name, PITCH)
    bound = 2e-2 if name in FROM_REST else 1e-3
    assert abs(m["mean_vertical_n"]) < bound * m["peak_vertical_n"]
    assert m["mean_power_heave_w"] == 0.0
    assert m["mean_power_w"] > -1e-9 * float(np.mean(np.abs(h.power)))
    ref = garrick(2 * K_HIGH * U / C, U, C, 1 / 3, 0.0, -1j * math.radians(5.0), 1000.0, 0.1)
    assert m["mean_thrust_n"] < 1.05 * float(ref["mean_thrust_n"])
    assert np.all(np.isfinite(h.thrust)) and np.all(np.isfinite(h.vertical))


@pytest.mark.parametrize("name", models.fast_models())
def test_every_model_pure_heave(name):
    """Symmetric foil heaving at the paper's amplitude and St without pitch: a propulsor
    (Knoller-Betz: thrust and input power positive), zero mean vertical force."""
    h, m = _symmetric_metrics(name, HEAVE)
    bound = 2e-2 if name in FROM_REST else 1e-3
    assert abs(m["mean_vertical_n"]) < bound * m["peak_vertical_n"]
    assert m["mean_thrust_n"] > 0 and m["mean_power_w"] > 0
    assert m["mean_power_pitch_w"] == 0.0


def test_theodorsen_pure_pitch_thrust_at_high_k_per_garrick():
    """Inviscid Theodorsen model, pure pitch about c/3: drag at k = 0.5, thrust at k = 3 (Garrick)."""
    for k, sign in ((0.5, -1.0), (K_HIGH, 1.0)):
        data = {"motion": {**PITCH["motion"], "frequency_hz": k * U / (math.pi * C)},
                "theodorsen": {"viscous_drag": False}, **COARSE}
        case = case_from_dict(data)
        m = run_case(case, "theodorsen").metrics["symmetric"]
        assert np.sign(m["mean_thrust_n"]) == sign and m["mean_power_w"] > 0


def test_sweep_through_zero_heave(tmp_path):
    from flapfoil.sweep import run_sweep, spec_from_dict

    spec = spec_from_dict({"base": {**COARSE, "motion": {"frequency_hz": 0.5, "pitch_amplitude_deg": 5.0}},
                           "axes": {"motion.heave_over_chord": [0.0, 0.25]}})
    ds, _ = run_sweep(spec, tmp_path, fmt="netcdf")
    assert (ds["error"] == "").all()
    st = ds["strouhal"].values
    assert math.isnan(st[0]) and st[1] == pytest.approx(2 * 0.5 * 0.025 / 0.1)
    assert np.all(np.isfinite(ds["mean_thrust_n"].values))


def test_design_tools_pure_pitch():
    """Sizing a pure-pitch case: the heave servo does not move but holds the vertical force,
    the top speed is U f_max / f (same k), St reported as not applicable."""
    from flapfoil.design.sizing import size

    r = size(case_from_dict({**PITCH, **COARSE}))
    assert math.isnan(r["strouhal"]) and r["rack_travel_m"] == 0.0 and r["peak_heave_speed_m_s"] == 0.0
    assert r["servos"]["heave"]["required_speed_rad_s"] == 0.0 and r["heave"]["peak_hydrodynamic_force_n"] > 0
    assert r["max_speed_m_s"] == pytest.approx(U * r["max_frequency_hz"] / r["frequency_hz"])
    heave = size(case_from_dict({**HEAVE, **COARSE}))
    assert heave["pitch"]["peak_rate_rad_s"] == 0.0 and math.isfinite(heave["max_speed_m_s"])


def test_kinematics_zero_amplitudes():
    assert math.isnan(float(kinematics.strouhal_from_frequency(0.1, 0.5, 0.0)))
    assert kinematics.pitch_from_alpha_max(0.2, 0.1, 0.5, 0.0, math.pi / 2) == 0.2
    assert kinematics.pitch_from_alpha_max(math.atan(2 * math.pi * 0.2 * 0.075 / 0.1), 0.1, 0.2, 0.075,
                                           math.pi / 2) == pytest.approx(0.0, abs=1e-6)
