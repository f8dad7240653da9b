"""Dynamic stall against measured pitching loops (McAlister et al. 1982 NACA 0012; NACA 0015 at
Re 1.48e6 with Cm): rms targets, the comparison with quasi-steady, features, no negative drag."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapfoil import stall_constants
from flapfoil.validation import stall_loops as sl
from flapfoil.case import Case, derive
from flapfoil.runner import simulate_foil

COEFS = list(sl.COEFFICIENTS)


@pytest.fixture(scope="module")
def results():
    return sl.compare()


@pytest.fixture(scope="module")
def deep(results):
    return [r for r in results if r.deep]


def test_packaged_data_keep_their_source_headers():
    files = sl.data_files()
    assert len(files) == 31
    for f in files:
        head = f.read_text().splitlines()[0]
        assert head.startswith("# Source: github.com/"), f.name


def test_loops_parse_with_their_kinematics():
    loops = sl.load_loops()
    assert len(loops) == 16 and {lp.section for lp in loops} == {"NACA0012", "NACA0015"}
    for lp in loops:
        assert set(lp.measured) == ({"cl", "cd", "cm"} if lp.section == "NACA0015" else {"cl", "cd"})
    # the NACA 0015 alpha is measured: a sinusoid fits it to 0.15 deg rms, mean/amplitude near nominal
    for lp in (x for x in loops if x.section == "NACA0015"):
        assert abs(lp.amplitude_deg - 10.0) < 0.5 and lp.mean_deg in (pytest.approx(15.0, abs=0.3),
                                                                       pytest.approx(20.0, abs=0.3))


def test_deep_stall_loops_are_well_past_static_stall(results):
    """Deep stall: alpha_max >= the polar's static stall + 5 deg; that selects the 15 +- 10 and
    15 +- 14 deg McAlister frames and both NACA 0015 loops, not the 10 +- 10 deg frames."""
    deep = {r.loop.key for r in results if r.deep}
    assert deep == {r.loop.key for r in results if r.loop.mean_deg >= 14.9}
    for r in results:
        ss = sl.static_stall_deg(sl.polars_for(r.loop.section, r.loop.reynolds))
        assert 15.0 < ss < 22.0
        assert r.deep == (r.loop.alpha_max_deg >= ss + sl.DEEP_MARGIN_DEG)


# Measured (this model, NeuralFoil polars; worst deep loop): Cl 0.596, Cd 0.313, Cm 0.099.
# Why these are missed is in docs/dynamic_stall.md (return-stroke lift below the Kirchhoff floor,
# the polar's post-stall suction and moment, frame-to-frame scatter of the McAlister data: no
# prediction can meet the Cd target on every frame of any deep McAlister group, nor the Cl target
# in two of the three, test_repeated_frames_differ_by_more_than_the_model_does_over_their_k).
MISSED = {"cl": "worst 0.596 (15 +- 10, k = 0.153) > 0.2", "cd": "worst 0.313 (15 +- 10, k = 0.153) > 0.08",
          "cm": "worst 0.099 (NACA 0015 20 +- 10) > 0.06"}
RECORDED_WORST = {"cl": 0.596, "cd": 0.313, "cm": 0.099}


@pytest.mark.parametrize("coef", [pytest.param(c, marks=pytest.mark.xfail(strict=True, reason=MISSED[c]))
                                  for c in COEFS])
def test_deep_stall_rms_targets(deep, coef):
    errors = [r.rms["dynamic-stall"][coef] for r in deep if coef in r.rms["dynamic-stall"]]
    assert errors and max(errors) <= sl.TARGET[coef], errors


@pytest.mark.parametrize("coef", COEFS)
def test_deep_stall_rms_no_worse_than_recorded(deep, coef):
    """Regression guard while the targets are missed: worst deep-loop rms within 10 % of the
    value recorded in docs/dynamic_stall.md."""
    worst = max(r.rms["dynamic-stall"][coef] for r in deep if coef in r.rms["dynamic-stall"])
    assert worst <= 1.1 * RECORDED_WORST[coef], worst


@pytest.mark.parametrize("coef", [pytest.param("cl", marks=pytest.mark.xfail(
    strict=True, reason="Cl rms DS/QS: 1.06 (15 +- 10, k = 0.103), 1.08 (k = 0.153), 0.91 (15 +- 14, k = 0.104)")),
    "cd", "cm"])
def test_clearly_below_quasi_steady_on_every_deep_loop(deep, coef):
    """'Clearly below': at most 0.9 of the quasi-steady rms on the same polar, loop by loop."""
    ratios = {r.loop.key: r.rms["dynamic-stall"][coef] / r.rms["quasi-steady"][coef]
              for r in deep if coef in r.rms["dynamic-stall"]}
    assert ratios and max(ratios.values()) <= 0.9, ratios


def test_below_quasi_steady_on_average(deep):
    for coef in COEFS:
        pairs = [(r.rms["dynamic-stall"][coef], r.rms["quasi-steady"][coef]) for r in deep if coef in r.rms["quasi-steady"]]
        ds, qs = (np.mean(x) for x in zip(*pairs))
        assert ds <= 0.85 * qs, (coef, ds, qs)


def _upstroke(curve):
    return np.cos(curve["phase"]) > 0.0   # alpha = mean + amp sin(phase) rising


def _branch_gap(alpha, cl, up, lo, hi):
    """Mean over alpha in [lo, hi] of Cl(upstroke) - Cl(downstroke)."""
    grid = np.linspace(lo, hi, 60)
    branch = [np.interp(grid, alpha[m][np.argsort(alpha[m])], cl[m][np.argsort(alpha[m])]) for m in (up, ~up)]
    return float(np.mean(branch[0] - branch[1]))


def test_deep_stall_features(deep):
    """Lift overshoot past the static maximum, stall later than static, a lift drop after the
    peak, hysteresis (return-stroke lift below the upstroke), drag and moment peaks beyond
    quasi-steady's."""
    for r in deep:
        pol = sl.polars_for(r.loop.section, r.loop.reynolds)
        ss = sl.static_stall_deg(pol)
        a = np.radians(np.linspace(0.0, ss, 200))
        cl_max_static = float(np.max(pol(a, np.zeros_like(a)).cl))
        d, q = r.curves["dynamic-stall"], r.curves["quasi-steady"]
        up = _upstroke(d)
        peak = int(np.argmax(np.where(up, d["cl"], -np.inf)))
        assert d["cl"][peak] > 1.2 * cl_max_static, r.loop.key                       # overshoot
        assert math.degrees(d["alpha"][peak]) > ss + 2.0, r.loop.key                  # stall delayed
        after = np.roll(d["cl"], -peak)[: d["cl"].size // 4]                          # next quarter cycle
        assert after.min() < d["cl"][peak] - 0.6, r.loop.key                         # lift drop
        lo, hi = (math.radians(r.loop.mean_deg + s * 0.8 * r.loop.amplitude_deg) for s in (-1, 1))
        assert _branch_gap(d["alpha"], d["cl"], up, lo, hi) > 0.3, r.loop.key         # hysteresis
        phase, cl = r.loop.measured["cl"]                                              # ... as measured
        assert _branch_gap(np.radians(r.loop.mean_deg + r.loop.amplitude_deg * np.sin(phase)), cl,
                           np.cos(phase) > 0, lo, hi) > 0.3
        assert d["cd"].max() > q["cd"].max() + 0.1, r.loop.key                        # drag peak
        if "cm" in r.loop.measured:
            assert d["cm"].min() < 2.0 * q["cm"].min() < 0.0, r.loop.key               # moment stall


def test_no_negative_drag_anywhere(results):
    """The polar-based section drag never falls below the friction drag Cd0, on every loop and
    on both foils of the paper's case; the added mass (exact potential flow) is not floored."""
    from flapfoil.models import dynamic_stall
    from flapfoil.case import Setup

    for key in sorted({(r.loop.section, r.loop.reynolds) for r in results}):
        loops = [r.loop for r in results if (r.loop.section, r.loop.reynolds) == key]
        setup = Setup(density=1.0, viscosity=1.0 / key[1], chord=1.0, span=1.0, pivot=0.25,
                      options=dynamic_stall.DynamicStallTable())
        polars = sl.polars_for(*key)
        h = dynamic_stall.simulate(setup, sl.pitch_motion(loops), polars)
        levels, consts = stall_constants.family_constants(polars)
        cd0 = consts[levels.size // 2].cd0
        assert cd0 > 0 and h.extra["cd_polar_based"].min() >= cd0 - 1e-12
    case = Case()
    from flapfoil.runner import polars_for

    polars = polars_for(case)
    for foil in ("symmetric", "morphing"):
        h = simulate_foil(case, foil, polars, "dynamic-stall", derive(case))
        assert h.extra["cd_polar_based"].min() > 0.0, foil


def test_states_start_periodic():
    """Linear lags start in their exact periodic state and the stall states by repeating the
    first cycle: the second sampled cycle equals the first."""
    from flapfoil import kinematics
    from flapfoil.case import Setup
    from flapfoil.models import dynamic_stall

    lp = next(x for x in sl.load_loops() if x.key == "naca0015_20_10")
    p = kinematics.MotionParameters(speed=1.0, frequency=lp.k / np.pi, heave_amplitude=0.0,
                                    pitch_amplitude=-math.radians(lp.amplitude_deg), heave_phase=0.0,
                                    schedule="none", pitch_bias=-math.radians(lp.mean_deg))
    m = kinematics.sample_motion(p, 240, cycles=2)
    setup = Setup(density=1.0, viscosity=1.0 / lp.reynolds, chord=1.0, span=1.0, pivot=0.25,
                  options=dynamic_stall.DynamicStallTable())
    h = dynamic_stall.simulate(setup, m, sl.polars_for(lp.section, lp.reynolds))
    assert h.extra["tau_vortex"].max() > 0        # the vortex module is active in this loop
    for name in ("cl", "cd", "cm"):
        y = getattr(h, name)
        np.testing.assert_allclose(y[..., 240:], y[..., :240], rtol=0, atol=1e-9)


def test_report_section_lists_every_loop(results, tmp_path):
    lines = sl.report_lines(results, "loops.png")
    text = "\n".join(lines)
    for r in results:
        assert r.loop.label in text
    assert "| cm | 0.06 |" in text and "not measured" in text
    sl.figure(results[-2:], tmp_path / "loops.png")
    assert (tmp_path / "loops.png").stat().st_size > 20_000


def _synthetic(key, offset, k=0.1):
    phase = np.linspace(0.0, 2 * np.pi, 97)[:-1]
    return sl.Loop(key, "NACA0012", 4e6, 15.0, 10.0, k, "synthetic", {"cl": (phase, np.sin(phase) + offset)})


def test_repeatability_of_two_frames_a_constant_apart():
    """Frames d apart everywhere: frame-to-frame rms d, floor d / 2, the mean curve d / 2 from each."""
    rep = sl.repeatability((_synthetic("a", 0.0), _synthetic("b", 0.3)), "cl")
    np.testing.assert_allclose(rep.pairwise, [[0.0, 0.3], [0.3, 0.0]], atol=1e-12)
    assert rep.bound == pytest.approx(0.15)
    np.testing.assert_allclose(rep.about_mean, [0.15, 0.15], atol=1e-6)   # linear interpolation of sin


def test_repeat_groups_join_one_nominal_motion_only():
    loops = [_synthetic("a", 0.0, 0.099), _synthetic("b", 0.0, 0.103), _synthetic("c", 0.0, 0.15)]
    assert [tuple(lp.key for lp in g) for g in sl.repeat_groups(loops)] == [("a", "b")]
    groups = {tuple(lp.key for lp in g) for g in sl.repeat_groups(sl.load_loops())}
    assert ("mcalister_15_10_0p099", "mcalister_15_10_0p0990", "mcalister_15_10_0p100",
            "mcalister_15_10_0p103") in groups and len(groups) == 4


def test_repeated_frames_differ_by_more_than_the_model_does_over_their_k(results):
    """The McAlister frames of one nominal motion lie 0.36-0.41 apart in Cl (rms) while the model's
    own loops over the same k range differ by less than a tenth of that: the scatter is in the
    data, not a k effect. It puts the Cd target out of any model's reach on every deep group and
    the Cl target on two of the three."""
    by_key = {r.loop.key: r for r in results}
    beyond = {"cl": 0, "cd": 0}
    groups = [g for g in sl.repeat_groups([r.loop for r in results]) if by_key[g[0].key].deep]
    for g in groups:
        for coef in beyond:
            rep = sl.repeatability(g, coef)
            spread = sl.pairwise_rms([by_key[lp.key].curves["dynamic-stall"][coef] for lp in g]).max()
            assert spread < 0.1 * np.max(rep.pairwise), (g[0].key, coef, spread)
            beyond[coef] += rep.bound > sl.TARGET[coef]
    assert len(groups) == 3 and beyond == {"cl": 2, "cd": 3}, beyond


def test_the_supplied_polar_separates_the_polar_error_from_the_model_error(results):
    """The NACA 0015 loops on the static table they came with: the model's Cd and Cm errors fall
    against NeuralFoil's polar (that share is the polar's), and the model stays below
    quasi-steady on the same table in Cl and Cm. Measured: Cd 0.112 / 0.150 (NeuralFoil 0.162 /
    0.236), Cm 0.064 / 0.082 (0.080 / 0.099); Cl 0.279 / 0.356 against quasi-steady's 0.530 / 0.570."""
    ds, qs = "dynamic-stall", "quasi-steady"
    rows = [r for r in results if ds + sl.ON_SUPPLIED_POLAR in r.rms]
    assert {r.loop.section for r in rows} == {"NACA0015"} and len(rows) == 2
    for r in rows:
        e = r.rms
        for coef in ("cd", "cm"):
            assert e[ds + sl.ON_SUPPLIED_POLAR][coef] < 0.85 * e[ds][coef], (r.loop.key, coef)
        for coef in ("cl", "cm"):
            assert e[ds + sl.ON_SUPPLIED_POLAR][coef] < e[qs + sl.ON_SUPPLIED_POLAR][coef], (r.loop.key, coef)
    # the table is the packaged file: it stalls at 14 deg (its Cl maximum, 1.2653)
    pol = sl.supplied_polars_for("NACA0015", sl.NACA0015_RE)
    a = np.radians(np.arange(0.0, 24.5, 0.5))
    cl = pol(a, np.zeros_like(a)).cl
    assert np.degrees(a[np.argmax(cl)]) == pytest.approx(14.0) and cl.max() == pytest.approx(1.2653, abs=1e-4)


def test_the_lagged_angle_onset_wins_on_the_supplied_polar_and_the_default_on_neuralfoil(results):
    """Sheng et al.'s lagged-angle onset on the NACA 0015 loops' own static table: every rms below
    the pressure onset's and quasi-steady's on that table (measured Cl 0.213 / 0.282, Cd 0.067 /
    0.112, Cm 0.060 / 0.068 against 0.279 / 0.356, 0.112 / 0.150, 0.064 / 0.082). On NeuralFoil's
    polars, which stall later than these experiments, the default pressure onset is the better one
    over the deep loops in Cd and Cm (mean 0.252, 0.089 against 0.303, 0.113): docs/dynamic_stall.md."""
    on = sl.ON_SUPPLIED_POLAR
    rows = [r for r in results if sl.LAGGED_ANGLE + on in r.rms]
    assert len(rows) == 2
    for r in rows:
        e = r.rms
        for coef in sl.COEFFICIENTS:
            assert e[sl.LAGGED_ANGLE + on][coef] < min(e["dynamic-stall" + on][coef], e["quasi-steady" + on][coef])
        for coef in ("cl", "cd"):
            assert e[sl.LAGGED_ANGLE + on][coef] < 0.85 * e["dynamic-stall" + on][coef], (r.loop.key, coef)
    # the 15 +- 10 deg loop within the Cd and Cm targets on the table (0.067, 0.0598)
    low = next(r for r in rows if r.loop.key == "naca0015_15_10").rms[sl.LAGGED_ANGLE + on]
    assert low["cd"] <= sl.TARGET["cd"] and low["cm"] <= sl.TARGET["cm"], low
    default, lagged = (sl.deep_mean_rms(results, m) for m in ("dynamic-stall", sl.LAGGED_ANGLE))
    for coef in ("cd", "cm"):
        assert default[coef] < 0.9 * lagged[coef], (coef, default, lagged)


def test_no_single_time_constant_change_lowers_every_rms_on_neuralfoil():
    """docs/dynamic_stall.md's tuning table: changing one of L&B's time constants (TIME_CONSTANT_CHANGES)
    never lowers all three mean rms over the deep loops on NeuralFoil's polars, with either onset,
    and never brings Cl below 0.43 (the polar's late stall); on the NACA 0015 loops' own table,
    with the lagged-angle onset, t_v = 12 lowers all three and t_f = 6 brings Cl under its target
    (measured 0.230 / 0.068 / 0.058 and Cl 0.196)."""
    deep = [lp for lp in sl.load_loops() if sl.is_deep(lp)]
    changes = [c for c in sl.TIME_CONSTANT_CHANGES.values() if c]
    for onset in ("pressure", "lagged-angle"):
        base = sl.mean_rms(deep, options={"onset": onset})
        assert base["cl"] > 0.43, (onset, base)
        for change in changes:
            got = sl.mean_rms(deep, options={**change, "onset": onset})
            assert any(got[c] >= base[c] for c in base) and got["cl"] > 0.43, (onset, change, got)
    tabled = [lp for lp in deep if lp.section in sl.SUPPLIED_POLARS]
    base, slow_vortex, slow_f = (sl.mean_rms(tabled, sl.supplied_polars_for, {**change, "onset": "lagged-angle"})
                                 for change in ({}, {"t_v": 12.0}, {"t_f": 6.0}))
    assert all(slow_vortex[c] < base[c] for c in base), (slow_vortex, base)
    assert slow_f["cl"] <= sl.TARGET["cl"] < base["cl"], (slow_f, base)
