"""Validation of the 2D unsteady panel method (docs/panel.md).

Panel counts and time steps are the smallest that meet the stated tolerances, so the
file runs in well under a minute on one core. Thin-aerofoil references (Theodorsen,
Garrick, Wagner) are flat-plate theories: those checks use a thin section (NACA 0006)
and a prescribed (planar-convected) wake, as the theories assume."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from flapfoil.models.theodorsen import first_harmonic, garrick, harmonic_loads
from flapfoil.panel import geometry, kernels, solver, timestep
from flapfoil.panel.wake import Wake
from flapfoil.sections import section_family

FAMILY = section_family("NACA0012", "NACA6412")
THIN = section_family("NACA0006", "NACA6406")


def steady_cl(family, alpha, panels=100, delta=0.0, depth=None):
    """Cl (conventions: L = F . e_L, gamma = 0) of a fixed foil at the paper's alpha = -theta."""
    b = geometry.body(family, panels, 1.0, 0.25, 0.0, -alpha, 0.0, 0.0, delta, 0.0)
    (loads,), _ = solver.steady([b], 1.0, 1.0, 1.0, wall=depth)
    return -loads.force[1] / 0.5, loads.force[0] / 0.5


def march(family, t, panels=80, free=False, wall=None, merge=True, **motion):
    kin = {k: motion.get(k, np.zeros_like(t)) for k in ("h", "h_dot", "theta", "theta_dot", "delta", "delta_dot")}
    return solver.march(family, dict(t=t, **kin), panels, 1.0, 1 / 3, 1.0, 1.0, wall, free, 0.05, merge=merge)


def heave(k, h0, cycles, steps):
    """Pure heave h = h0 sin(omega t), c = U = 1, k = omega c / (2 U)."""
    w = 2.0 * k
    t = np.arange(cycles * steps) * (2 * np.pi / w / steps)
    return t, dict(h=h0 * np.sin(w * t), h_dot=h0 * w * np.cos(w * t)), w


def test_steady_lift_naca0012_thickness_corrected_thin_aerofoil():
    # Thin-aerofoil theory Cl = 2 pi alpha; thickness raises the slope to about
    # 2 pi (1 + 0.77 t/c) (Joukowski section, Katz & Plotkin 2001 sec. 6.6; inviscid XFOIL
    # gives Cl = 0.60 at 5 deg for NACA 0012). Tolerance 1.5 %.
    for deg in (2.0, 5.0):
        a = np.radians(deg)
        cl, cd = steady_cl(FAMILY, a, 160)
        assert cl > 2 * np.pi * a
        assert cl == pytest.approx(2 * np.pi * (1 + 0.77 * 0.12) * a, rel=0.015)
        assert abs(cd) < 1e-3  # d'Alembert: no drag in steady potential flow


def test_cambered_section_zero_lift_angle_and_mirror():
    from flapfoil.thin_airfoil import camber_integrals

    a0 = camber_integrals(FAMILY).alpha_zero  # thin-aerofoil zero-lift angle of NACA 6412
    c1, _ = steady_cl(FAMILY, np.radians(-2.0), 100, delta=1.0)
    c2, _ = steady_cl(FAMILY, np.radians(2.0), 100, delta=1.0)
    zero = np.radians(-2.0) - c1 * np.radians(4.0) / (c2 - c1)
    assert np.degrees(abs(zero - a0)) < 0.3   # thickness shifts it by a few tenths of a degree
    # mirror identity of docs/conventions.md: Cl(alpha, -delta) = -Cl(-alpha, delta)
    cm, _ = steady_cl(FAMILY, np.radians(-3.0), 100, delta=-1.0)
    cp, _ = steady_cl(FAMILY, np.radians(3.0), 100, delta=1.0)
    assert cm == pytest.approx(-cp, abs=1e-10)


def test_panel_count_convergence():
    # Steady Cl at 5 deg converges monotonically (about first order in 1/N for constant-
    # strength panels): each doubling changes it less, 160 -> 320 by < 0.4 %.
    cl = np.array([steady_cl(FAMILY, np.radians(5.0), n)[0] for n in (40, 80, 160, 320)])
    change = np.diff(cl)
    assert np.all(change > 0) and np.all(np.diff(change) < 0)
    assert change[-1] < 0.004 * cl[-1]


def test_wagner_indicial_lift():
    # Impulsive start at 2 deg: Cl(s) / Cl_steady against Wagner's function in R.T. Jones'
    # (1940) form, s = 2 U t / c; within 0.02 for s >= 2 (the early response of a
    # thick section and the first steps differ more).
    a, dt = np.radians(2.0), 0.05
    t = np.arange(241) * dt
    r = march(THIN, t, 80, theta=np.full_like(t, -a))
    ratio = (-r.force[:, 1] / 0.5) / steady_cl(THIN, a, 80)[0]
    s = 2 * t
    phi = 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)
    late = s >= 2.0
    assert np.max(np.abs(ratio[late] - phi[late])) < 0.02
    assert 0.5 < ratio[5] < 0.75        # about half the steady lift just after the start


@pytest.mark.parametrize("kind", ["heave", "pitch"])
def test_theodorsen_small_amplitude(kind):
    # First harmonic of the vertical force against Theodorsen (1935) at k = 0.5:
    # amplitude within 4 % and phase within 3 deg (NACA 0006, prescribed wake).
    k, steps = 0.5, 64
    t, m, w = heave(k, 0.02, 4, steps)
    if kind == "pitch":
        th0 = np.radians(1.0)
        m = dict(theta=th0 * np.sin(w * t), theta_dot=th0 * w * np.cos(w * t))
        ref = -harmonic_loads(w, 1.0, 1.0, 1 / 3, 0.0, -1j * th0)["lift"]
    else:
        ref = -harmonic_loads(w, 1.0, 1.0, 1 / 3, -0.02j, 0.0)["lift"]
    got = first_harmonic(march(THIN, t, 80, **m).force[:, 1], steps)
    assert abs(got) == pytest.approx(abs(ref), rel=0.04)
    assert abs(np.degrees(np.angle(got / ref))) < 3.0


@pytest.mark.parametrize("k", [0.1, 0.5, 1.0, 2.0])
def test_garrick_mean_thrust_pure_heave(k):
    # Garrick (1936) mean thrust of small-amplitude pure heave (theodorsen.garrick) within 5 %.
    # Amplitude: peak induced angle omega h0 / U = 0.1; dt <= 0.05 c / U; mean over the
    # last cycle after >= 12 chords of travel (start-up transient gone).
    period = np.pi / k
    steps = max(64, int(np.ceil(period / 0.05)))
    cycles = int(np.ceil(12 / period)) + 1
    t, m, w = heave(k, 0.05 / k, cycles, steps)
    thrust = -march(THIN, t, 80, **m).force[-steps:, 0].mean()
    ref = garrick(w, 1.0, 1.0, 1 / 3, -1j * 0.05 / k, 0.0)["mean_thrust_n"]
    assert thrust == pytest.approx(float(ref), rel=0.05)


def test_time_step_convergence():
    # Mean thrust of the paper's heave amplitude (h0/c = 0.75, k = 0.63, symmetric foil,
    # free wake): the change 50 -> 100 steps/cycle is below 3 % and below the change 25 -> 50.
    k = np.pi * 0.2 * 0.1 / 0.1
    thrust = []
    for steps in (25, 50, 100):
        t, m, w = heave(k, 0.75, 2, steps)
        th0 = np.radians(10.0)
        m.update(h=0.75 * np.sin(w * t - np.pi / 2), h_dot=0.75 * w * np.cos(w * t - np.pi / 2),
                 theta=th0 * np.sin(w * t), theta_dot=th0 * w * np.cos(w * t))
        thrust.append(-march(FAMILY, t, 60, free=True, **m).force[-steps:, 0].mean())
    assert abs(thrust[2] - thrust[1]) < 0.03 * abs(thrust[2])
    assert abs(thrust[2] - thrust[1]) < abs(thrust[1] - thrust[0])


def test_image_system_equals_mirrored_foil():
    # Rigid lid at y = d: the image system must equal an explicit computation with the
    # mirror-image foil (two bodies, each with its own Kutta condition), to round-off;
    # the lid changes the lift by more than 1 % at d = 1 c, and far away the change decays
    # like c / d (the image vortex's induced speed Gamma / (4 pi d)).
    a, d = np.radians(4.0), 1.0
    b = geometry.body(FAMILY, 80, 1.0, 0.25, 0.0, -a, 0.0, 0.0, 1.0, 0.0)
    (with_image,), _ = solver.steady([b], 1.0, 1.0, 1.0, wall=d)
    nodes = (b.nodes * [1.0, -1.0] + [0.0, 2 * d])[::-1]
    twin = geometry.Body(nodes, 0.5 * (nodes[1:] + nodes[:-1]), *_panel_frame(nodes),
                         np.zeros((80, 2)), np.zeros((80, 2)))
    (pair, mirror_loads), _ = solver.steady([b, twin], 1.0, 1.0, 1.0)
    np.testing.assert_allclose(with_image.force, pair.force, rtol=1e-9, atol=1e-12)
    assert mirror_loads.force[1] == pytest.approx(-pair.force[1], rel=1e-9)
    deep, _ = steady_cl(FAMILY, a, 80, delta=1.0)
    assert abs(-with_image.force[1] / 0.5 - deep) > 0.01 * deep
    far = [steady_cl(FAMILY, a, 80, delta=1.0, depth=d)[0] - deep for d in (25.0, 50.0)]
    assert far[1] == pytest.approx(0.5 * far[0], rel=0.05)
    assert abs(far[1]) < 0.005 * deep


def _panel_frame(nodes):
    d = np.diff(nodes, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    t = d / length[:, None]
    return t, np.column_stack([t[:, 1], -t[:, 0]]), length


def test_morphing_conserves_total_circulation():
    # Kelvin: bound + wake circulation stays zero through the camber flips (to round-off),
    # while the bound circulation itself is O(1) and changes sign every half stroke.
    w, steps = 2 * np.pi * 0.2 * 0.1 / 0.1, 32
    t = np.arange(2 * steps) * (2 * np.pi / w / steps)
    th = np.radians(10.0) * np.sin(w * t)
    r = march(FAMILY, t, 40, free=True, h=0.75 * np.sin(w * t - np.pi / 2),
              h_dot=0.75 * w * np.cos(w * t - np.pi / 2), theta=th,
              theta_dot=np.radians(10.0) * w * np.cos(w * t), delta=np.sign(th))
    gb = r.circulation_body
    assert np.max(np.abs(gb)) > 0.1
    assert np.min(gb) < 0 < np.max(gb)
    assert np.max(np.abs(gb + r.circulation_wake)) < 1e-12 * np.max(np.abs(gb))


def test_symmetric_foil_heave_is_propulsive_and_antisymmetric():
    # Symmetric foil in pure heave: positive mean thrust; the vertical force reverses
    # every half cycle once the start-up has decayed (within 2 % of its peak).
    steps = 40
    t, m, w = heave(1.0, 0.25, 4, steps)
    r = march(FAMILY, t, 40, free=True, **m)
    fy = r.force[-steps:, 1]
    assert -r.force[-steps:, 0].mean() > 0
    assert np.max(np.abs(fy[: steps // 2] + fy[steps // 2:])) < 0.02 * np.max(np.abs(fy))


def test_run_model_panel_json(tmp_path, capsys, monkeypatch):
    from cli_helpers import json_of, run_cli

    case = tmp_path / "case.toml"
    case.write_text("[simulation]\nsteps_per_cycle = 32\ncycles = 1\n[panel]\npanels = 40\n")
    code, out, err = run_cli(["run", case, "--model", "panel", "--json"], capsys, monkeypatch)
    assert code == 0, err
    res = json_of(out)
    assert res["model"] == "panel" and np.isfinite(res["thrust_gain"])
    assert res["foils"]["symmetric"]["mean_thrust_n"] > 0
    code, out, err = run_cli(["wake", case, "--out", tmp_path / "w"], capsys, monkeypatch)
    assert code == 0, err
    assert (tmp_path / "w" / "wake.png").stat().st_size > 1000
    case.write_text("[panel]\npanels = 41\n")
    code, _, err = run_cli(["run", case, "--model", "panel", "--json"], capsys, monkeypatch)
    assert code == 2 and "panels: must be even" in err
    case.write_text("[panel]\ndepth_over_chord = 0.5\n")
    code, _, err = run_cli(["run", case, "--model", "panel", "--json"], capsys, monkeypatch)
    assert code == 2 and "depth_over_chord" in err


def _direct_chain_potential(px, py, x, y, m):
    """Doublet-chain potential summed segment by segment (numpy, no expansion)."""
    ax, ay, bx, by = x[1:], y[1:], x[:-1], y[:-1]
    rx, ry = ax[None] - px[:, None], ay[None] - py[:, None]
    qx, qy = bx[None] - px[:, None], by[None] - py[:, None]
    return -(m[None] * np.arctan2(rx * qy - ry * qx, rx * qx + ry * qy)).sum(axis=1) / (2 * np.pi)


def test_far_field_expansions_match_direct_sums():
    # The local expansion of far wake segments (potential on the body) and the multipole of
    # the body's sources (velocity far from it) against direct sums, within the bounds of
    # kernels.py: 5e-9 sum|M| / (2 pi) and 3e-7 Q / (2 pi r).
    rng = np.random.default_rng(1)
    b = geometry.body(FAMILY, 100, 1.0, 1 / 3, 0.2, 0.3, 0.0, 0.0, 1.0, 0.0)
    (cx, cy), radius = b.centre, b.radius
    mx, my = np.ascontiguousarray(b.mid.T)
    s = np.linspace(0.0, 6.0, 300)   # a wavy chain from just behind the trailing edge, far and near
    x, y = b.trailing_edge[0] + 0.01 + s, b.trailing_edge[1] + 0.8 * np.sin(2.0 * s) * (s > 0.3)
    m = rng.normal(size=299)
    got = kernels.chain_potential(mx, my, x, y, m, cx, cy, radius)
    assert np.max(np.abs(got - _direct_chain_potential(mx, my, x, y, m))) < 5e-9 * np.abs(m).sum() / (2 * np.pi)
    sigma = rng.normal(size=100)
    bx, by = np.ascontiguousarray(b.nodes.T)
    ang = rng.uniform(0, 2 * np.pi, 50)
    r = radius * rng.uniform(kernels.FAR_RATIO, 4.0, 50)
    px, py = cx + r * np.cos(ang), cy + r * np.sin(ang)
    zero = np.zeros(0)
    u, v = kernels.velocity(px, py, bx, by, np.zeros(100), sigma, zero, zero, zero, 0.0)
    z = (px + 1j * py)[:, None]
    a, c = (bx[:-1] + 1j * by[:-1])[None], (bx[1:] + 1j * by[1:])[None]
    w = (sigma * np.abs(c - a) / (c - a) * np.log((z - a) / (z - c)) / (2 * np.pi)).sum(axis=1)
    q = np.sum(np.abs(sigma) * b.length)
    assert np.max(np.abs((u - 1j * v) - w) * 2 * np.pi * r) < 3e-7 * q


def test_wake_merge_error_bound_and_kelvin():
    # Amalgamation of a far wake (alternating runs of one sign): total circulation kept to
    # round-off; at every point of the body the velocity of the merged wake differs from
    # that of the original by less than theta^2 / (1 - theta) sum|Gamma| / (2 pi r), and its
    # potential by less than theta^2 / (2 (1 - theta)) sum|Gamma| / (2 pi) (wake.py).
    theta = 0.1
    b = geometry.body(FAMILY, 60, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    (cx, cy), radius = b.centre, b.radius
    n = 400
    s = np.linspace(1.0, 20.0, n)
    w = Wake(n)
    for xi, yi in zip(s, 0.7 * np.sin(1.3 * s)):
        w.shed([xi, yi])
    w.strength[:n] = np.cumsum(np.sin(1.3 * s + 0.4)) * 0.01   # Gamma_q = M_(q-1) - M_q changes sign each half wave
    gamma0, x0, y0 = w.circulation().copy(), w.x.copy(), w.y.copy()
    mx, my = np.ascontiguousarray(b.mid.T)
    phi0 = _direct_chain_potential(mx, my, x0, y0, w.strength[: n - 1])
    w.merge(b.centre, radius, theta, 2.0, 4)
    assert w.count < n / 4
    assert np.sum(w.circulation()) == pytest.approx(np.sum(gamma0), abs=1e-14)
    z = (mx + 1j * my)[:, None]

    def vel(x, y, g):
        return (-1j * g[None] / (2 * np.pi * (z - (x + 1j * y)[None]))).sum(axis=1)

    r_min = np.min(np.abs(z - (x0 + 1j * y0)[None]))
    scale = np.abs(gamma0).sum() / (2 * np.pi)
    assert np.max(np.abs(vel(w.x, w.y, w.circulation()) - vel(x0, y0, gamma0))) < theta**2 / (1 - theta) * scale / r_min
    phi = _direct_chain_potential(mx, my, w.x, w.y, w.strength[: w.count - 1])
    assert np.ptp(phi - phi0) < theta**2 / (2 * (1 - theta)) * scale


def test_amalgamation_keeps_the_thrust():
    # Paper's heave and pitch, free wake, 4 cycles: the far-wake amalgamation moves the mean
    # thrust of the last cycle by less than 0.5 % (measured 0.05 % at 256 steps per cycle)
    # while it keeps a fraction of the wake nodes.
    w, steps = 2 * np.pi * 0.2 * 0.1 / 0.1, 64
    t = np.arange(4 * steps) * (2 * np.pi / w / steps)
    th = np.radians(10.0) * np.sin(w * t)
    m = dict(h=0.75 * np.sin(w * t - np.pi / 2), h_dot=0.75 * w * np.cos(w * t - np.pi / 2), theta=th,
             theta_dot=np.radians(10.0) * w * np.cos(w * t), delta=np.sign(th))
    merged, full = (march(FAMILY, t, 60, free=True, merge=flag, **m) for flag in (True, False))
    tm, tf = (-r.force[-steps:, 0].mean() for r in (merged, full))
    assert tm == pytest.approx(tf, rel=0.005)


def test_refined_kinematics():
    # Sub-step kinematics: heave within the cubic-Hermite bound (omega dt)^4 / 384 of the
    # amplitude, its rate within (omega dt)^3 / 24 (scaled by omega), the samples kept, an
    # instant camber switch between the same two samples.
    w, n, m = 1.3, 40, 4
    t = np.arange(n) * (2 * np.pi / w / 16)
    dt = t[1] - t[0]
    kin = dict(t=t, h=np.sin(w * t), h_dot=w * np.cos(w * t), theta=0.2 * np.cos(w * t),
               theta_dot=-0.2 * w * np.sin(w * t), delta=np.sign(np.cos(w * t)), delta_dot=np.zeros(n))
    fine = timestep.refine(kin, m)
    assert fine["t"].size == (n - 1) * m + 1
    np.testing.assert_array_equal(fine["h"][::m], kin["h"])
    assert np.max(np.abs(fine["h"] - np.sin(w * fine["t"]))) < (w * dt) ** 4 / 384
    assert np.max(np.abs(fine["h_dot"] - w * np.cos(w * fine["t"]))) < w * (w * dt) ** 3 / 24
    jumps = np.flatnonzero(np.diff(fine["delta"]))
    assert np.all(jumps % m == m - 1)   # the switch lands on a sample, as in the coarse series
    assert timestep.substeps(0.12, 1.0, 1.0) == 3 and timestep.substeps(0.05, 1.0, 1.0) == 1


def test_low_reduced_frequency_time_step():
    # At k ~ 0.1 the case's 64 steps per cycle give U dt / c = 0.47; the model marches
    # with sub-steps of U dt / c <= 0.05 and halving that step changes the mean thrust of
    # both foils by less than 0.5 % (measured 0.07 % / 0.01 %; 0.13 / 0.07 % at 256 steps per cycle),
    # while marching at the case's own step would be off by more than that.
    from flapfoil.case import case_from_dict, setup_of
    from flapfoil.metrics import cycle_metrics
    from flapfoil.models import panel
    from flapfoil.runner import motion_for, polars_for

    thrust, substeps = {}, {}
    for step in (1.0, 0.05, 0.025):
        case = case_from_dict({"motion": {"strouhal": 0.1, "heave_over_chord": 1.5},
                               "simulation": {"steps_per_cycle": 64, "cycles": 2, "settle_cycles": 1},
                               "panel": {"panels": 60, "max_step_chords": step}})
        setup, polars = setup_of(case, case.table("panel")), polars_for(case)
        for foil in ("symmetric", "morphing"):
            h = panel.simulate(setup, motion_for(case, foil), polars, progress=False)
            thrust[step, foil] = cycle_metrics(h, 1000.0, 0.1, 0.1)["mean_thrust_n"]
        substeps[step] = h.extra["substeps"]
    assert substeps == {1.0: 1, 0.05: 10, 0.025: 19}
    for foil in ("symmetric", "morphing"):
        fine, half, coarse = thrust[0.05, foil], thrust[0.025, foil], thrust[1.0, foil]
        assert abs(half - fine) < 0.005 * abs(half)
        assert abs(coarse - half) > abs(half - fine)


def test_against_u2diif_teng1987():
    # Code-to-code check against Teng's (1987) U2DIIF, digitised curves (noisy): rms
    # difference at most 25 % of the curves' rms size for the plunge (measured 18-21 %),
    # 35 % for the k = 10 pitch (measured 27-32 %) and 3 % for the ramp (measured 1.8 %).
    # Where they differ, Theodorsen sides with the panel method: its CL is within 3 deg in
    # phase and 10 % in amplitude of Theodorsen's, U2DIIF lags both by about 10 deg.
    from flapfoil.panel import u2diif

    limit = {"plunge": 0.25, "pitch": 0.35, "ramp": 0.03}
    rows = u2diif.compare()
    assert len(rows) == 7
    for r in rows:
        assert r["rms_error"] < limit[r["case"]] * r["rms_reference"], r
    for case, w, h_hat, theta_hat in (("plunge", 4.3, 0.018j, 0.0), ("pitch", 20.0, 0.0, -0.01j)):
        ours = u2diif.simulate(case)
        steps = int(np.rint(1 / ours["t"][1]))
        got = first_harmonic(ours["CL"][:-1], steps)
        ref = -harmonic_loads(w, 1.0, 1.0, 0.0, h_hat, theta_hat)["lift"] / 0.5
        assert abs(np.degrees(np.angle(got / ref))) < 3.0
        assert abs(got) == pytest.approx(abs(ref), rel=0.10)


def _large_velocity_problem(seed):
    """A body and a random wake with just over kernels.PARALLEL_WORK interactions (threaded sums)."""
    rng = np.random.default_rng(seed)
    b = geometry.body(FAMILY, 100, 1.0, 1 / 3, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0)
    bx, by = np.ascontiguousarray(b.nodes.T)
    n = kernels.PARALLEL_WORK // 100 + 1
    wx, wy, wm = rng.uniform(-1, 10, n), rng.uniform(-2, 2, n), rng.normal(size=n)
    return wx, wy, bx, by, rng.normal(size=100), rng.normal(size=100), wx, wy, wm, 0.0025


def test_parallel_velocity_sums_equal_serial():
    # Above kernels.PARALLEL_WORK interactions the velocity sums run as row slices on threads:
    # the result is bitwise that of one call on all rows, whatever the thread count.
    args = _large_velocity_problem(2)
    us, vs = np.zeros(args[0].size), np.zeros(args[0].size)
    kernels._velocity_rows(*args, 3.0, True, us, vs)
    threads, most = numba.get_num_threads(), numba.config.NUMBA_NUM_THREADS
    try:
        for count in sorted({1, min(2, most), most}):
            numba.set_num_threads(count)
            u, v = kernels.velocity(*args, 3.0)
            np.testing.assert_array_equal(u, us)
            np.testing.assert_array_equal(v, vs)
    finally:
        numba.set_num_threads(threads)


def _threaded_velocity_sum():
    u, v = kernels.velocity(*_large_velocity_problem(3))
    return float(np.sum(u)), float(np.sum(v))


def test_threaded_velocity_sums_work_in_a_forked_child():
    # A child forked after the parent's threaded sums has none of the parent's threads: it starts
    # its own (with the parent's pool it waited forever) and gives the same numbers.
    import multiprocessing

    parent = _threaded_velocity_sum()
    with multiprocessing.get_context("fork").Pool(1) as pool:
        child = pool.apply_async(_threaded_velocity_sum).get(timeout=60)
    assert child == parent
