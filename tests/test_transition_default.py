"""The camber transition time follows the case: left out, a tenth of the period (the paper's
0.5 s exactly, so its numbers stay); given, it keeps the check "shorter than half a period"."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flapfoil as ff
from cli_helpers import run_cli
from flapfoil import kinematics
from flapfoil.case import Case, case_from_dict, derive, derive_batch, motion_parameters, tenth_of_period
from flapfoil.runner import case_for_model, motion_for, run_case

FINITE = {"camber_schedule": "finite-rate"}
#: Kinsey & Dumas (2008) case I kinematics: f = 1.4 Hz (T/2 = 0.357 s, under the old fixed 0.5 s)
KINSEY_DUMAS = {"flow": {"speed": 1.0, "viscosity": 0.1 / 1100},
                "foil": {"chord": 0.1, "section": "NACA0015", "morph_section": "NACA0015"},
                "motion": {"frequency_hz": 1.4, "heave_over_chord": 1.0, "pitch_amplitude_deg": 76.33},
                "simulation": {"model": "cfd", "cycles": 1, "settle_cycles": 0, "steps_per_cycle": 64}}


def test_the_paper_case_gets_exactly_its_half_second():
    default = case_from_dict({"motion": FINITE})
    explicit = case_from_dict({"motion": {**FINITE, "camber_transition_time": 0.5}})
    assert derive(default).camber_transition_time == 0.5          # bit for bit, though 0.1 / f = 0.5000000000000001
    a, b = (kinematics.sample_motion(motion_parameters(c), 256, 2, 1) for c in (default, explicit))
    for name in ("delta", "delta_dot", "h", "theta"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert run_case(default).metrics == run_case(explicit).metrics


def test_a_sign_pitch_case_run_by_a_finite_rate_model_gets_the_default_too():
    case = case_for_model(Case.paper(), "cfd")
    assert case.motion.camber_schedule == "finite-rate" and case.motion.camber_transition_time is None
    assert derive(case).camber_transition_time == 0.5


def test_kinsey_dumas_runs_as_cfd_without_a_transition_time():
    """f = 1.4 Hz: the old fixed default 0.5 s was longer than half a period, and the case stopped
    with a message about a value the user never set."""
    case = case_for_model(case_from_dict(KINSEY_DUMAS), "cfd")
    d = derive(case)
    assert d.camber_transition_time == pytest.approx(0.1 / 1.4, rel=1e-11)
    motion = motion_for(case, "morphing", d)
    moving = np.abs(motion.delta) < 1                     # the ramps take 2 x T/10 of the cycle
    assert np.mean(moving) == pytest.approx(0.2, abs=1.5 / 64)


def test_a_given_transition_time_keeps_its_check():
    data = {**KINSEY_DUMAS, "motion": {**KINSEY_DUMAS["motion"], "camber_transition_time": 0.5}}
    with pytest.raises(ff.InputError, match=r"^motion.camber_transition_time: 0.5 s must be shorter than half a "
                                            r"period \(0.357143 s\)$"):
        derive(case_for_model(case_from_dict(data), "cfd"))


@settings(max_examples=30, deadline=None)
@given(f=st.floats(1e-2, 1e3))
def test_the_default_is_a_tenth_of_the_period(f):
    tau = derive(case_from_dict({"motion": {**FINITE, "frequency_hz": f}})).camber_transition_time
    assert tau == tenth_of_period(f) and abs(tau * f * 10 - 1) < 5e-12


def test_sweep_points_each_get_their_own_tenth():
    """The batch path (sweeps): every point's default follows its own frequency."""
    case = case_from_dict({"motion": FINITE})
    st_ = np.array([0.1, 0.3, 2.0, 3.0])                      # f = St U / 2 h0: 0.067 ... 2 Hz
    d, errors = derive_batch(case, {"motion.strouhal": st_})
    assert not any(errors)
    np.testing.assert_array_equal(d.camber_transition_time, tenth_of_period(d.frequency_hz))
    given_tau, errors = derive_batch(case_from_dict({"motion": {**FINITE, "camber_transition_time": 0.5}}),
                                     {"motion.strouhal": st_})
    assert list(errors != "") == [False, False, True, True]   # T/2 = 2.5 s at St 0.3, 0.375 s at St 2
    assert errors[2].startswith("motion.camber_transition_time: 0.5 s must be shorter")


def test_json_shows_what_was_read_and_what_was_used(tmp_path, capsys, monkeypatch):
    f = tmp_path / "finite.toml"
    f.write_text('[motion]\ncamber_schedule = "finite-rate"\nfrequency_hz = 0.4\n[simulation]\nsteps_per_cycle = 64\n')
    code, out, err = run_cli(["run", f, "--json"], capsys, monkeypatch)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["case"]["motion"]["camber_transition_time"] is None
    assert doc["derived"]["camber_transition_time_s"] == 0.25
    code, out, err = run_cli(["run", "--json"], capsys, monkeypatch)     # sign-pitch: what finite-rate would use
    assert code == 0, err
    assert json.loads(out)["derived"]["camber_transition_time_s"] == 0.5
