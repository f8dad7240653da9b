"""Dynamic-stall model (Leishman-Beddoes type) and the stall constants fitted from the polar."""

from __future__ import annotations

import json
from dataclasses import replace
import subprocess
import sys

import numpy as np
import pytest

from flapfoil import kinematics, stall_constants
from flapfoil.case import Case, Setup, case_from_dict, derive
from flapfoil.errors import InputError
from flapfoil.models import dynamic_stall
from flapfoil.runner import motion_for, simulate_foil

SETUP = Setup(density=1000.0, viscosity=1e-6, chord=0.1, span=0.1, pivot=1 / 3,
              options=dynamic_stall.DynamicStallTable())


def pitch_oscillation(k, mean_deg, amp_deg, cycles=3, steps=256):
    """Pure pitch about the pivot, alpha = mean + amp sin: one case per reduced frequency k."""
    k = np.atleast_1d(np.asarray(k, dtype=float))
    U, c = 0.1, 0.1
    p = kinematics.MotionParameters(
        speed=np.full_like(k, U), frequency=k * U / (np.pi * c), heave_amplitude=np.zeros_like(k),
        pitch_amplitude=np.full_like(k, np.radians(amp_deg)), heave_phase=np.zeros_like(k),
        schedule="none", pitch_bias=-np.radians(mean_deg), camber_scale=0.0)
    return kinematics.sample_motion(p, steps, cycles, settle_cycles=1)


def circulatory_loop_area(history, q_cs):
    """|closed integral of Cl d(alpha)| over the last cycle (per case), Cl of the
    circulatory and vortex loads only (the added-mass loop is the 90-deg-lead ellipse)."""
    n = history.steps_per_cycle
    lift = -(history.parts["vertical_circulatory"] + history.parts["vertical_vortex"])  # pure pitch: gamma = 0
    cl, a = (np.concatenate([x[..., -n:], x[..., -n:][..., :1]], axis=-1) for x in (lift / q_cs, history.alpha))
    return np.abs(np.sum(0.5 * (cl[..., 1:] + cl[..., :-1]) * np.diff(a, axis=-1), axis=-1))


# Pitch about the 3/4-chord point, so that the 3/4-chord angle is the geometric angle and the
# loop shows the lag of the circulation (Wagner, pressure, separation, vortex) alone.
PITCH_34 = replace(SETUP, pivot=0.75)
Q_CS = 0.5 * 1000.0 * 0.1**2 * 0.1 * 0.1


def test_hysteresis_area_grows_with_reduced_frequency_and_vanishes_when_slow(paper_polars):
    # attached oscillation alpha = 5 +/- 2 deg of the symmetric section
    k = np.array([0.001, 0.005, 0.02, 0.05, 0.1, 0.2])
    area = circulatory_loop_area(dynamic_stall.simulate(PITCH_34, pitch_oscillation(k, 5.0, 2.0), paper_polars), Q_CS)
    assert np.all(np.diff(area) > 0), area
    # Linear lag: loop area ~ k for k -> 0, so area(0.001)/area(0.1) ~ 0.01; allow 0.03.
    assert area[0] / area[4] < 0.03, area


def test_large_amplitude_loop_grows_with_pitch_rate(paper_polars):
    # alpha = 20 +/- 15 deg, through the stall of the symmetric section
    k = np.array([0.005, 0.02, 0.05, 0.1, 0.2])
    h = dynamic_stall.simulate(PITCH_34, pitch_oscillation(k, 20.0, 15.0), paper_polars)
    area = circulatory_loop_area(h, Q_CS)
    assert np.all(np.diff(area) > 0), area
    assert np.all(np.isfinite(h.thrust))


ONSETS = ("pressure", "lagged-angle")


def with_onset(onset):
    return replace(SETUP, options=dynamic_stall.DynamicStallTable(onset=onset))


@pytest.mark.parametrize("onset", ONSETS)
@pytest.mark.parametrize("foil", ["symmetric", "morphing"])
def test_tends_to_quasi_steady_as_k_goes_to_zero(paper_polars, foil, onset):
    # Same alpha(phase) (St, theta0 fixed) with h0/c growing: k = pi St / (2 h0/c) -> 0.
    errors = []
    for hc in (0.75, 7.5, 75.0):
        case = case_from_dict({"motion": {"heave_over_chord": hc}, "simulation": {"steps_per_cycle": 512},
                               "dynamic_stall": {"onset": onset}})
        d = derive(case)
        ct = [simulate_foil(case, foil, paper_polars, m, d) for m in ("quasi-steady", "dynamic-stall")]
        t_qs, t_ds = (np.mean(h.thrust[..., h.measured]) for h in ct)
        errors.append(abs(t_ds - t_qs) / abs(t_qs))
    assert errors[2] < 0.02 and errors[2] < errors[1] < errors[0], errors


@pytest.mark.parametrize("onset", ONSETS)
def test_cl_tends_to_static_polar_pointwise(paper_polars, onset):
    h = dynamic_stall.simulate(with_onset(onset), pitch_oscillation([1e-4], 10.0, 8.0), paper_polars)
    static = paper_polars(h.alpha, 0.0).cl
    assert np.max(np.abs(h.cl - static)) < 2e-3


def test_symmetric_foil_zero_mean_vertical_force(paper_polars):
    # with a low Cn1 the leading-edge vortex module is active on both strokes
    for options in ({}, {"cn1_override": 0.4}):
        case = case_from_dict({"dynamic_stall": options, "simulation": {"settle_cycles": 2}})
        h = simulate_foil(case, "symmetric", paper_polars, "dynamic-stall", derive(case))
        w = h.measured
        if options:
            assert np.max(np.abs(h.parts["vertical_vortex"])) > 1e-4
        # linear states start periodic (exact); the vortex module starts at rest and its
        # memory decays as exp(-s / T_v), ~0.19 per cycle here, so after 2 settling cycles
        # an asymmetry of order 1e-5 of the peak remains (measured 1.6e-5)
        tol = 1e-4 if options else 1e-9
        assert abs(np.mean(h.vertical[..., w])) < tol * np.max(np.abs(h.vertical[..., w]))


@pytest.mark.parametrize("onset", ONSETS)
@pytest.mark.parametrize("schedule", ["none", "sign-pitch", "finite-rate"])
def test_mirror_invariance(paper_polars, schedule, onset):
    d = derive(Case())
    base = dict(speed=0.1, frequency=d.frequency_hz, heave_amplitude=d.heave_amplitude,
                schedule=schedule, transition_time=0.5)
    a = kinematics.MotionParameters(pitch_amplitude=d.pitch_amplitude, heave_phase=np.pi / 2, **base)
    # mirrored: h -> -h, theta -> -theta, and delta -> -delta (automatic for sign-pitch)
    b = kinematics.MotionParameters(pitch_amplitude=-d.pitch_amplitude, heave_phase=np.pi / 2 + np.pi,
                                    camber_scale=-1.0 if schedule == "finite-rate" else 1.0, **base)
    ma, mb = (kinematics.sample_motion(p, 256, 2, 1) for p in (a, b))
    np.testing.assert_allclose(mb.delta, -ma.delta, atol=1e-12)
    ha, hb = (dynamic_stall.simulate(with_onset(onset), m, paper_polars) for m in (ma, mb))
    scale = np.max(np.abs(ha.vertical))
    np.testing.assert_allclose(hb.thrust, ha.thrust, atol=1e-9 * scale)
    np.testing.assert_allclose(hb.vertical, -ha.vertical, atol=1e-9 * scale)
    np.testing.assert_allclose(hb.moment, -ha.moment, atol=1e-9 * np.max(np.abs(ha.moment)))


def test_parts_sum_to_totals(paper_polars):
    case = Case()
    h = simulate_foil(case, "morphing", paper_polars, "dynamic-stall", derive(case))
    names = ("circulatory", "vortex", "added_mass")
    for kind, total in (("thrust", h.thrust), ("vertical", h.vertical), ("moment", h.moment),
                        ("power_heave", h.power_heave), ("power_pitch", h.power_pitch)):
        np.testing.assert_allclose(sum(h.parts[f"{kind}_{n}"] for n in names), total, atol=1e-12)


def test_kirchhoff_fit_recovers_known_constants():
    # synthetic polar built from the L&B curve with chosen constants; the fit must find them
    a = stall_constants.fit_grid()
    true = dict(alpha0=np.radians(-2.0), cn_alpha=5.7, pos=np.radians([14.0, 2.0, 3.0]),
                neg=np.radians([10.0, 1.5, 4.0]))
    cn = stall_constants.kirchhoff_cn(a, true["alpha0"], true["cn_alpha"], true["pos"], true["neg"])
    # cd = 0 and cl = cn / cos(a) give back exactly this C_N
    c = stall_constants.fit_constants(a, cn / np.cos(a), np.zeros_like(a), np.zeros_like(a))
    assert c.rms_cn < 1e-6
    np.testing.assert_allclose([c.alpha0, c.cn_alpha, c.alpha1_pos, c.alpha1_neg],
                               [true["alpha0"], 5.7, true["pos"][0], true["neg"][0]], rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("level", [0.0, 1.0])
def test_fitted_constants_reproduce_static_normal_force(paper_polars, level):
    """Kirchhoff reconstruction of the NeuralFoil C_N at Re = 1e4 over a0 +/- 30 deg:
    rms misfit below 10 % of the largest |C_N| there (measured: 5 % for NACA 0012, 8 % for
    NACA 6412; the low-Re polar is not Kirchhoff-shaped near a0)."""
    levels, consts = stall_constants.family_constants(paper_polars)
    c = consts[int(np.argmin(np.abs(levels - level)))]
    a = stall_constants.fit_grid()
    a = a[np.abs(a - c.alpha0) <= np.radians(stall_constants.FIT_RANGE_DEG)]
    s = paper_polars(a, np.full_like(a, level))
    cn = s.cl * np.cos(a) + s.cd * np.sin(a)
    pos, neg = (c.alpha1_pos, c.s1_pos, c.s2_pos), (c.alpha1_neg, c.s1_neg, c.s2_neg)
    rms = np.sqrt(np.mean((stall_constants.kirchhoff_cn(a, c.alpha0, c.cn_alpha, pos, neg) - cn) ** 2))
    assert rms < 0.10 * np.max(np.abs(cn))
    assert c.cn1 > 0 > c.cn2


def test_mirrored_levels_have_mirrored_constants(paper_polars):
    levels, consts = stall_constants.family_constants(paper_polars)
    for i in range(levels.size):
        m, c = consts[-1 - i].as_json(), consts[i].mirrored().as_json()
        assert all(abs(m[k] - c[k]) < 1e-12 for k in m)
    assert consts[levels.size // 2].alpha0 == 0.0


def test_camber_switch_keeps_states_continuous(paper_polars):
    case = Case()
    h = simulate_foil(case, "morphing", paper_polars, "dynamic-stall", derive(case))
    m = motion_for(case, "morphing")
    switch = np.flatnonzero(np.diff(np.sign(m.delta)) != 0) + 1
    assert switch.size >= 4
    other = np.setdiff1d(np.arange(1, h.t.size), switch)
    step = {k: np.abs(np.diff(h.extra[k])) for k in ("cn_prime", "f_separation", "cn_vortex", "cn_potential")}
    for name in ("cn_prime", "f_separation"):
        # lagged states: at a switch they move no more than in one step elsewhere (x 1.5)
        assert np.max(step[name][switch - 1]) <= 1.5 * np.max(step[name][other - 1]), name
    # the vortex is fed by the (Wagner: half) step of the potential normal force at the switch
    bound = step["cn_potential"][switch - 1] + np.max(step["cn_vortex"][other - 1])
    assert np.all(step["cn_vortex"][switch - 1] <= bound)
    assert all(np.all(np.isfinite(x)) for x in h.extra.values())
    assert np.all(np.isfinite(h.thrust)) and np.all(np.isfinite(h.moment))


def test_options_table_and_errors(paper_polars):
    case = case_from_dict({"dynamic_stall": {"vortex": False, "t_f": 6.0}})
    h = simulate_foil(case, "morphing", paper_polars, "dynamic-stall", derive(case))
    assert np.all(h.parts["thrust_vortex"] == 0)
    with pytest.raises(InputError, match="t_q: unknown key"):
        case_from_dict({"dynamic_stall": {"t_q": 1.0}})
    with pytest.raises(InputError, match="dynamic_stall.onset: Input should be 'pressure' or 'lagged-angle'"):
        case_from_dict({"dynamic_stall": {"onset": "early"}})
    bad = case_from_dict({"simulation": {"reynolds": "instantaneous"}})
    with pytest.raises(InputError, match="simulation.reynolds"):
        simulate_foil(bad, "morphing", paper_polars, "dynamic-stall", derive(bad))


def test_cli_run_json_and_polar_stall_constants():
    run = subprocess.run([sys.executable, "-m", "flapfoil", "run", "--model", "dynamic-stall", "--json"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["model"] == "dynamic-stall" and np.isfinite(doc["thrust_gain"])
    assert set(doc["foils"]) == {"symmetric", "morphing"}
    pol = subprocess.run([sys.executable, "-m", "flapfoil", "polar", "NACA0012", "--re", "1e4",
                          "--alpha", "0:2:1", "--stall-constants", "--json"],
                         capture_output=True, text=True, timeout=120)
    assert pol.returncode == 0, pol.stderr
    sc = json.loads(pol.stdout)["stall_constants"]
    # NACA 0012 is symmetric: zero-lift angle 0 (to the fit's resolution) and Cn2 = -Cn1
    assert abs(sc["alpha0_deg"]) < 0.05 and sc["cn1"] == pytest.approx(-sc["cn2"], rel=1e-3)


def test_static_stall_angle_is_the_lift_extremum_not_a_laminar_dip():
    # synthetic cambered polar: a laminar-separation dip of Cl near -2 deg (local extremum) and
    # the real negative stall at -16 deg; the stall angle must be the real one
    a = stall_constants.fit_grid()
    deg = np.degrees(a)
    cl = 0.1 * deg * np.exp(-((np.abs(deg) - 16.0).clip(0) / 4.0) ** 2)
    cl -= 0.3 * np.exp(-((deg + 2.0) / 1.0) ** 2)
    x = stall_constants.static_stall_angle(a, cl, np.ones_like(a), 0.0, -1)   # distance below a0 = 0
    assert abs(np.degrees(x) - 16.0) < 1.0, np.degrees(x)


def test_naca6412_at_re_1e4_negative_stall_threshold(paper_polars):
    """NeuralFoil's NACA 6412 at Re 1e4 has a laminar dip (Cl = -0.38 at -2 deg, then back
    towards 0); its leading-edge criterion Cn2 must come from the lift minimum of the trusted
    range (-24.5 deg), not from that dip (it was -0.27 with the old break-angle definition)."""
    levels, consts = stall_constants.family_constants(paper_polars)
    c = consts[-1]
    assert np.degrees(c.alpha_ss_neg) > 20.0
    assert c.cn2 == pytest.approx(-c.cn_alpha * c.alpha_ss_neg) and c.cn2 < -1.0
    a = np.radians(np.linspace(-10.0, 0.0, 41))   # the dip region: never past the criterion
    cn_potential = c.cn_alpha * (a - c.alpha0)
    assert np.all(cn_potential > c.cn2)


def test_lagged_angle_onset_separates_at_static_stall_when_slow_and_later_when_fast():
    """Sheng et al.'s criterion: alpha' (lag T_alpha) past a_ss + 3.6 deg once the reduced pitch
    rate passes r0 = 0.01; in slow motion both criteria separate the leading edge at the static
    stall (NACA 0012, Re 4e6: 19 deg), at k = 0.1 (r up to 0.017) the lagged-angle one later."""
    from flapfoil.validation import stall_loops

    polars = stall_loops.polars_for("NACA0012", 4e6)
    a_ss = stall_loops.static_stall_deg(polars)
    setup = Setup(density=1.0, viscosity=1 / 4e6, chord=1.0, span=1.0, pivot=0.25)
    loop = stall_loops.load_loops()[0]

    def first_separation_deg(k, onset):
        m = stall_loops.pitch_motion([replace(loop, k=k, mean_deg=15.0, amplitude_deg=10.0)], 4096)
        out = dynamic_stall.stall_loads(setup, m, polars, dynamic_stall.DynamicStallTable(onset=onset))
        separated = out["tau_vortex"][0] > 0
        begins = np.flatnonzero(separated & ~np.roll(separated, 1))
        assert begins.size == 1
        return np.degrees(m.alpha[0, begins[0]])

    for onset in ONSETS:
        assert first_separation_deg(1e-4, onset) == pytest.approx(a_ss, abs=0.1)
    pressure, lagged = (first_separation_deg(0.1, onset) for onset in ONSETS)
    assert a_ss + 3.6 < lagged and pressure < lagged - 1.0, (pressure, lagged)
