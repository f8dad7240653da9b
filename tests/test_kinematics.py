"""Kinematics: analytic derivatives, St <-> f, theta0 <-> alpha_max, camber schedules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flapfoil import kinematics as k

speeds = st.floats(0.02, 3.0)
heaves = st.floats(0.01, 0.3)
strouhals = st.floats(0.05, 0.8)
pitches = st.floats(0.0, 0.7)
phases = st.floats(0.0, 2 * np.pi)


def _params(U, h0, St, th0, psi, **kw):
    return k.MotionParameters(speed=U, frequency=k.frequency_from_strouhal(U, St, h0), heave_amplitude=h0,
                              pitch_amplitude=th0, heave_phase=psi, **kw)


@settings(max_examples=40, deadline=None)
@given(U=speeds, h0=heaves, St=strouhals, th0=pitches, psi=phases)
def test_derivatives_match_finite_differences(U, h0, St, th0, psi):
    m = k.sample_motion(_params(U, h0, St, th0, psi), 4096, 1)
    dt = m.t[1] - m.t[0]
    # periodic central differences, O(dt^2): relative error ~ (2 pi / 4096)^2 / 6
    for x, dx in ((m.h, m.h_dot), (m.h_dot, m.h_ddot), (m.theta, m.theta_dot), (m.theta_dot, m.theta_ddot)):
        fd = (np.roll(x, -1) - np.roll(x, 1)) / (2 * dt)
        scale = max(np.max(np.abs(dx)), 1e-12)
        assert np.max(np.abs(fd - dx)) <= 1e-5 * scale + 1e-12


@settings(max_examples=50, deadline=None)
@given(U=speeds, h0=heaves, St=strouhals)
def test_strouhal_frequency_round_trip(U, h0, St):
    f = k.frequency_from_strouhal(U, St, h0)
    assert k.strouhal_from_frequency(U, f, h0) == pytest.approx(St, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(U=speeds, h0=heaves, St=strouhals, frac=st.floats(0.0, 1.0), psi=st.floats(np.pi / 3, 2 * np.pi / 3))
def test_alpha_max_round_trip(U, h0, St, frac, psi):
    f = float(k.frequency_from_strouhal(U, St, h0))
    lowest, highest, _ = k.alpha_max_range(U, f, h0, psi)
    target = lowest + frac * (highest - lowest)
    theta0 = k.pitch_from_alpha_max(target, U, f, h0, psi)
    assert k.alpha_max_from_pitch(theta0, U, f, h0, psi) == pytest.approx(target, abs=1e-8)
    # ... and equals the maximum of the densely sampled alpha
    m = k.sample_motion(k.MotionParameters(U, f, h0, theta0, psi), 20000, 1)
    assert np.max(np.abs(m.alpha)) == pytest.approx(target, abs=1e-6)


def test_unreachable_alpha_max_is_refused():
    # Paper case: gamma_max = atan(2 pi 0.2 0.075 / 0.1) = 43.3 deg; 50 deg cannot be reached.
    with pytest.raises(ValueError, match="allowed range"):
        k.pitch_from_alpha_max(np.radians(50), 0.1, 0.2, 0.075, np.pi / 2)


def test_paper_alpha_max_10_needs_theta0_about_33():
    # SEED_NOTES: alpha_max = 10 deg needs theta0 ~ 33.3 deg = 43.3 - 10 (peak-phase estimate).
    # With theta0 that close to gamma_max the peak of |alpha| moves off mid-stroke, so the
    # exact root is a little larger (33.78 deg).
    th = k.pitch_from_alpha_max(np.radians(10), 0.1, 0.2, 0.075, np.pi / 2)
    assert 33.3 < np.degrees(th) < 34.0
    assert np.degrees(k.alpha_max_from_pitch(th, 0.1, 0.2, 0.075, np.pi / 2)) == pytest.approx(10, abs=1e-8)


def test_sign_pitch_schedule_follows_theta():
    m = k.sample_motion(_params(0.1, 0.075, 0.3, np.radians(10), np.pi / 2), 64, 1)
    assert np.all(m.delta == np.sign(m.theta))
    assert np.all(m.delta_dot == 0)


def test_sign_alpha_schedule_follows_alpha():
    m = k.sample_motion(_params(0.1, 0.075, 0.3, np.radians(10), np.pi / 2, schedule="sign-alpha"), 64, 1)
    assert np.all(m.delta == np.sign(m.alpha))


@settings(max_examples=30, deadline=None)
@given(tau_frac=st.floats(0.02, 0.45), start=st.floats(-np.pi, np.pi))
def test_finite_rate_schedule(tau_frac, start):
    f = 0.2
    tau = tau_frac / f
    m = k.sample_motion(_params(0.1, 0.075, 0.3, 0.2, np.pi / 2, schedule="finite-rate",
                                transition_time=tau, switch_phase=start, camber_ramp="linear"), 4000, 1)
    assert np.all(np.abs(m.delta) <= 1)
    moving = np.abs(m.delta) < 1
    # the ramp rate is 2 / tau while moving; the command takes tau per switch, two per cycle
    np.testing.assert_allclose(np.abs(m.delta_dot[moving]), 2 / tau, rtol=1e-12)
    assert np.mean(moving) == pytest.approx(2 * tau * f, abs=2e-3)
    # delta_dot integrates to the sampled delta (periodic, trapezoidal)
    dt = m.t[1] - m.t[0]
    rebuilt = m.delta[0] + np.concatenate([[0], np.cumsum(0.5 * (m.delta_dot[1:] + m.delta_dot[:-1]) * dt)])
    assert np.max(np.abs(rebuilt - m.delta)) <= (2 / tau) * dt + 1e-9  # one sample of ramp at the corners


@settings(max_examples=30, deadline=None)
@given(tau_frac=st.floats(0.02, 0.45), start=st.floats(-np.pi, np.pi))
def test_smooth_ramp_has_continuous_acceleration(tau_frac, start):
    """The cycloidal ramp: same switch times and duration as the linear ramp, rate 4 / tau at
    mid-ramp (twice the linear 2 / tau), and rate and acceleration (at most 4 pi / tau^2) that
    start and end at zero: the rate changes by at most 4 pi / tau^2 dt in a step, and the
    acceleration (differenced rate) by at most 8 pi^2 / tau^3 dt, both halving with the step."""
    f = 0.2
    tau = tau_frac / f
    motions = [k.sample_motion(_params(0.1, 0.075, 0.3, 0.2, np.pi / 2, schedule="finite-rate",
                                       transition_time=tau, switch_phase=start), n, 1) for n in (4000, 8000)]
    rate_jumps, accel_jumps = [], []
    for m in motions:
        dt = m.t[1] - m.t[0]
        assert np.all(np.abs(m.delta) <= 1)
        moving = np.abs(m.delta) < 1
        assert np.mean(moving) == pytest.approx(2 * tau * f, abs=2e-3)
        assert np.max(np.abs(m.delta_dot)) == pytest.approx(4 / tau, rel=1e-3)
        assert np.all(m.delta_dot[~moving] == 0)
        rebuilt = m.delta[0] + np.concatenate([[0], np.cumsum(0.5 * (m.delta_dot[1:] + m.delta_dot[:-1]) * dt)])
        assert np.max(np.abs(rebuilt - m.delta)) <= 4 * np.pi / tau**2 * dt**2 + 1e-9   # no corners
        accel = np.diff(np.append(m.delta_dot, m.delta_dot[0])) / dt                     # periodic
        rate_jumps.append(np.max(np.abs(accel)) * dt)
        accel_jumps.append(np.max(np.abs(np.diff(accel))))
        assert rate_jumps[-1] <= 4 * np.pi / tau**2 * dt * (1 + 1e-6)
        assert accel_jumps[-1] <= 8 * np.pi**2 / tau**3 * dt * (1 + 1e-3)
    assert rate_jumps[1] == pytest.approx(rate_jumps[0] / 2, rel=0.05)
    assert accel_jumps[1] == pytest.approx(accel_jumps[0] / 2, rel=0.1)


def test_smooth_and_linear_ramps_switch_at_the_same_times():
    base = dict(schedule="finite-rate", transition_time=0.5)
    smooth = k.sample_motion(_params(0.1, 0.075, 0.3, 0.2, np.pi / 2, **base), 256, 1)
    linear = k.sample_motion(_params(0.1, 0.075, 0.3, 0.2, np.pi / 2, camber_ramp="linear", **base), 256, 1)
    np.testing.assert_array_equal(np.abs(smooth.delta) == 1, np.abs(linear.delta) == 1)
    np.testing.assert_allclose(smooth.delta, linear.delta, atol=0.33)   # max |2 sin(2 pi s) / 2 pi| = 1 / pi
    with pytest.raises(ValueError, match="camber ramp"):
        k.sample_motion(_params(0.1, 0.075, 0.3, 0.2, np.pi / 2, camber_ramp="cubic", **base), 16, 1)


def test_instantaneous_switch_is_limit_of_finite_rate():
    base = _params(0.1, 0.075, 0.3, np.radians(10), np.pi / 2, schedule="finite-rate", transition_time=1e-9)
    m = k.sample_motion(base, 256, 1)
    ideal = k.sample_motion(_params(0.1, 0.075, 0.3, np.radians(10), np.pi / 2), 256, 1)
    assert np.mean(m.delta != ideal.delta) < 2 / 256 + 1e-12


@settings(max_examples=40, deadline=None)
@given(steps=st.sampled_from([8, 16, 64, 100, 256, 360]), ramp_steps=st.integers(1, 1000),
       switch_steps=st.one_of(st.none(), st.integers(-1000, 1000)), f=st.sampled_from([0.25, 0.2, 1.4, 1 / 3]),
       cycles=st.integers(2, 12), ramp=st.sampled_from(["linear", "smooth"]))
def test_finite_rate_cycles_are_identical_also_with_ramp_ends_on_the_grid(steps, ramp_steps, switch_steps, f,
                                                                         cycles, ramp):
    """Every cycle samples bit for bit the camber of the first, also where a ramp starts or ends
    exactly on a sample (transition time and switch phase whole numbers of steps): the schedule
    reads the phase within the cycle. With the phase counted over the cycles, 2 pi k carried its
    round-off there and put a later cycle's sample on the other side of the ramp end (rate 2/tau
    instead of 0: Theodorsen's periodic_lag refused such a case)."""
    ramp_steps = 1 + ramp_steps % (steps // 2 - 1)               # tau in (0, T/2): whole steps
    switch = None if switch_steps is None else k.TWO_PI * (switch_steps % (2 * steps) - steps) / steps
    p = k.MotionParameters(speed=0.1, frequency=f, heave_amplitude=0.05, pitch_amplitude=0.3, heave_phase=np.pi / 2,
                           schedule="finite-rate", transition_time=ramp_steps / steps / f, switch_phase=switch,
                           camber_ramp=ramp)
    m = k.sample_motion(p, steps, cycles)
    for name in ("delta", "delta_dot", "h", "theta_dot"):
        x = getattr(m, name).reshape(cycles, steps)
        np.testing.assert_array_equal(x, np.broadcast_to(x[0], x.shape), err_msg=name)


def test_the_issue_case_a_ramp_of_t_over_8_on_256_steps_is_periodic():
    """St 0.25, h0 = c/2 (f = 0.25 Hz), tau = 0.5 s = T/8: both ramp ends fall on samples."""
    p = k.MotionParameters(speed=0.1, frequency=0.25, heave_amplitude=0.05, pitch_amplitude=0.3,
                           heave_phase=np.pi / 2, schedule="finite-rate", transition_time=0.5, camber_ramp="linear")
    m = k.sample_motion(p, 256, 20)
    rate = m.delta_dot.reshape(20, 256)
    assert np.array_equal(rate, np.broadcast_to(rate[0], rate.shape))
    # two ramps of T/8 = 32 steps; at the first sample of each, delta = -+1 and the rate counts as 0
    assert 2 * 31 <= np.count_nonzero(rate[0]) <= 2 * 32


def test_batch_of_finite_rate_motions_equals_each_alone():
    """Cases of different frequency, transition time and switch phase sample in one batch
    exactly as one by one (the compiled sampler has no batch-wide branches)."""
    rng = np.random.default_rng(2)
    n = 20
    f = rng.uniform(0.1, 2.0, n)
    kw = dict(speed=rng.uniform(0.05, 1, n), frequency=f, heave_amplitude=rng.uniform(0.01, 0.2, n),
              pitch_amplitude=rng.uniform(0, 0.8, n), heave_phase=rng.uniform(0, 6.3, n), schedule="finite-rate",
              transition_time=rng.uniform(0, 0.49, n) / f, switch_phase=rng.uniform(-3, 3, n),
              camber_scale=np.where(np.arange(n) % 2, 1.0, 0.7), camber_bias=np.where(np.arange(n) % 3, 0.0, 0.2))
    batch = k.sample_motion(k.MotionParameters(**kw), 64, 2, 1)
    for i in range(n):
        one = k.sample_motion(k.MotionParameters(**{key: (v[i] if isinstance(v, np.ndarray) else v)
                                                    for key, v in kw.items()}), 64, 2, 1)
        for name in ("t", "h", "h_dot", "theta", "theta_dot", "delta", "delta_dot"):
            np.testing.assert_array_equal(getattr(batch, name)[i], getattr(one, name), err_msg=name)
    assert batch.delta.min() >= -1 and batch.delta.max() <= 1


def test_a_case_of_a_batch_samples_anew_at_any_step():
    """resample_case (the LDVM's march at its own step): at the batch's steps a cycle it gives each
    case's samples exactly; at three times as many, every third sample is one of them; the lead
    cycles before t = 0 repeat the first cycle one period earlier; a motion changed after sampling,
    or whose constants are not one row a case, gets None (it is interpolated instead)."""
    import dataclasses

    f = np.array([0.2, 0.7, 1.3])
    p = k.MotionParameters(speed=np.array([0.1, 0.3, 1.0]), frequency=f, heave_amplitude=0.075,
                           pitch_amplitude=np.array([0.1, 0.5, 0.3]), heave_phase=1.5, schedule="finite-rate",
                           transition_time=0.1 / f, camber_ramp="smooth")
    m = k.sample_motion(p, 40, 2, 1)
    flat, _ = k.case_rows(m)
    for i in range(3):
        same = k.resample_case(m, i, 40)
        finer = k.resample_case(m, i, 120, lead_cycles=1)
        for name in k.MARCH_FIELDS:
            np.testing.assert_array_equal(same[name], flat[name][i], err_msg=name)
            np.testing.assert_allclose(finer[name][120::3], flat[name][i], rtol=1e-12, atol=1e-12, err_msg=name)
            if name != "t":
                np.testing.assert_array_equal(finer[name][:120], finer[name][120:240], err_msg=name)
        np.testing.assert_allclose(finer["t"][120] - finer["t"][0], 1 / f[i], rtol=1e-12)
    assert k.resample_case(dataclasses.replace(m, h=m.h + 1e-6), 0, 40) is None
    assert k.resample_case(dataclasses.replace(m, constants=m.constants[:2]), 0, 40) is None
