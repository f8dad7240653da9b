"""LDVM (models.ldvm): the attached-flow limits (Wagner, Garrick, d'Alembert), mirror symmetry,
time-step convergence and the onset of leading-edge shedding (docs/ldvm.md)."""

import numpy as np
import pytest

from flapfoil import runner
from flapfoil.case import Case, case_from_dict, setup_of
from flapfoil.metrics import cycle_metrics
from flapfoil.models import ldvm
from flapfoil.models import ldvm_kernel as k
from flapfoil.models.theodorsen import TheodorsenTable
from flapfoil.models.theodorsen import simulate as theodorsen
from flapfoil.sections import section_family

FAMILY = section_family("NACA0012", "NACA6412")
ATTACHED = dict(lesp_crit=1e3, viscous_drag=False)
C, U, RHO = 0.1, 0.1, 1000.0


def _steady(alpha, delta, chord_lengths=20.0, step=0.02):
    """Loads of a foil started impulsively at pitch alpha with constant camber delta (the starting
    vortex lumped past 4 chords, circulation and centroid kept)."""
    n = int(chord_lengths / step) + 1
    t = np.arange(n) * step * C / U
    zero = np.zeros(n)
    kin = dict(t=t, h=zero, h_dot=zero, theta=np.full(n, alpha), theta_dot=zero, delta=np.full(n, delta),
               delta_dot=zero)
    out, _ = ldvm.march_case(kin, FAMILY, ldvm.LdvmTable(**ATTACHED, far_wake_chords=4.0, drop_chords=1e4),
                             U, C, 1 / 3, RHO, 1e3)
    return U * t / C, out


def test_impulsive_start_follows_wagner():
    """Normal force of a plate started at 2 deg over 2 pi alpha q c: Wagner's function (Jones' fit)."""
    s, out = _steady(np.radians(2.0), 0.0)
    ratio = out[:, k.NORMAL] / (0.5 * RHO * U**2 * C * 2 * np.pi * np.sin(np.radians(2.0)))
    wagner = 1 - 0.165 * np.exp(-0.0455 * 2 * s) - 0.335 * np.exp(-0.3 * 2 * s)
    late = s >= 2.0
    assert np.max(np.abs(ratio[late] - wagner[late])) < 0.015


def test_cambered_foil_at_constant_angle_has_no_inviscid_thrust():
    """d'Alembert: once the starting vortex is far, the morphed section's suction, normal force and
    the pressure on its camber slopes cancel along the chord."""
    alpha = np.radians(3.0)
    s, out = _steady(alpha, 1.0, chord_lengths=40.0)
    thrust = -out[-1, k.NORMAL] * np.sin(alpha) - (out[-1, k.CHORDWISE] - out[-1, k.SUCTION]) * np.cos(alpha)
    assert abs(thrust) < 0.01 * abs(out[-1, k.NORMAL])
    assert abs(out[-1, k.CHORDWISE]) > 0.1 * abs(thrust) + 1e-9   # the camber term is really there


def _case(heave_over_chord=0.75, strouhal=0.3, pitch_deg=10.0, steps=300, cycles=2, settle=2):
    case = Case()
    case.motion.heave_over_chord, case.motion.strouhal = heave_over_chord, strouhal
    case.motion.pitch_amplitude_deg = pitch_deg
    case.simulation.steps_per_cycle, case.simulation.cycles, case.simulation.settle_cycles = steps, cycles, settle
    return case


def _sample_step(case):
    """The case's sample step in chords travelled, U dt / c = 2 (h0 / c) / (St n): the march step
    of the tests that refine it with the samples (the model's own is a constant, step_chords)."""
    return 2 * case.motion.heave_over_chord / (case.motion.strouhal * case.simulation.steps_per_cycle)


def _run(case, foil="symmetric", **options):
    motion = runner.motion_for(case, foil)
    history = ldvm.simulate(setup_of(case, ldvm.LdvmTable(**options)), motion, None)
    return motion, history, cycle_metrics(history, RHO, C, case.foil.span)


def test_small_heave_thrust_reaches_garrick():
    """Pure heave h0 = 0.05 c at k = 1.26, no shedding: Garrick's thrust in the limit of a small
    vortex core and a fine step. The offset is the discrete wake's near field and independent of
    the amplitude (h0 0.0125-0.05 c): +2.7 % at a 0.005 c core and 300 steps a cycle, +1.4 % at
    0.00125 c and 1200 steps, +1.0 % at 0.000625 c and 2400 (docs/ldvm.md), the march on the samples."""
    case = _case(heave_over_chord=0.05, strouhal=0.02, pitch_deg=0.0, settle=3)
    errors = []
    for core, steps in ((0.005, 300), (0.00125, 1200)):
        case.simulation.steps_per_cycle = steps
        motion, history, metrics = _run(case, **ATTACHED, core_over_chord=core, step_chords=_sample_step(case))
        garrick = theodorsen(setup_of(case, TheodorsenTable(viscous_drag=False)), motion, None)
        errors.append(float(metrics["mean_thrust_n"]) / float(garrick.extra["garrick_rigid"]["mean_thrust_n"]) - 1)
    assert abs(errors[1]) < 0.02 and abs(errors[1]) < 0.7 * abs(errors[0]), errors


@pytest.mark.parametrize("lesp", [1e3, 0.2])
def test_mirrored_motion_mirrors_the_loads(lesp):
    """h -> -h, theta -> -theta on the symmetric section: the flow is the mirror image, so normal
    force, moment and A_0 change sign and the suction stays (with and without shedding)."""
    case = _case(steps=120, cycles=1, settle=1)
    m = runner.motion_for(case, "symmetric")
    kin = {name: np.ravel(getattr(m, name)) for name in ("t", "h", "h_dot", "theta", "theta_dot", "delta", "delta_dot")}
    flip = {name: (-v if name in ("h", "h_dot", "theta", "theta_dot") else v) for name, v in kin.items()}
    options = ldvm.LdvmTable(lesp_crit=lesp, viscous_drag=False)
    a, _ = ldvm.march_case(kin, FAMILY, options, U, C, 1 / 3, RHO, lesp)
    b, _ = ldvm.march_case(flip, FAMILY, options, U, C, 1 / 3, RHO, lesp)
    scale = np.max(np.abs(a[:, k.NORMAL]))
    for col, sign in ((k.NORMAL, -1), (k.MOMENT, -1), (k.SUCTION, 1)):
        assert np.max(np.abs(b[:, col] - sign * a[:, col])) < 1e-8 * scale
    assert np.array_equal(a[:, k.LEV] != 0, b[:, k.LEV] != 0)


def test_symmetric_motion_has_no_mean_vertical_force():
    _, _, metrics = _run(_case(), **ATTACHED)
    assert abs(float(metrics["mean_vertical_n"])) < 0.01 * float(metrics["peak_vertical_n"])


def test_halving_the_step_changes_thrust_and_peak_little():
    """Paper's motion, no shedding: 300 -> 600 steps per cycle (the march on the samples) moves the
    mean thrust and the peak vertical force by less than 2 %."""
    coarse, fine = (_run(case, **ATTACHED, step_chords=_sample_step(case))[2]
                    for case in (_case(steps=n) for n in (300, 600)))
    for key in ("mean_thrust_n", "peak_vertical_n"):
        assert float(fine[key]) == pytest.approx(float(coarse[key]), rel=0.02)


@pytest.mark.xfail(strict=True, reason="the LEV circulation shed falls 5 % a halving of the step (docs/ldvm.md, "
                   "The time step with shedding): C_T 0.5085 -> 0.4830")
def test_halving_the_step_with_shedding_changes_thrust_little():
    """The LUDVM peer's protocol (paper's motion, inviscid, LESP_crit 0.2, 2 cycles from rest + 1),
    333 -> 667 steps a cycle (dt* 0.015 -> 0.0075): the mean thrust within 2 % (the peer's moves by
    0.7 %, through its lagged A_n rates, while it sheds as this march does)."""
    coarse, fine = (_run(case, lesp_crit=0.2, viscous_drag=False, warm_cycles=0, step_chords=_sample_step(case))[2]
                    for case in (_case(steps=n, cycles=1, settle=2) for n in (333, 667)))
    assert float(fine["mean_thrust_n"]) == pytest.approx(float(coarse["mean_thrust_n"]), rel=0.02)


def test_shedding_starts_where_the_attached_lesp_first_exceeds_the_critical_value():
    """Up to the first shedding step both runs are the same march, so the LEV appears exactly at
    the first step where the attached run's |A_0| passes LESP_crit, and never below it (the march
    from rest, no warm-up cycle, on the samples' step)."""
    case = _case(steps=200, cycles=1, settle=0)
    march = dict(warm_cycles=0, step_chords=_sample_step(case))
    _, attached, _ = _run(case, **ATTACHED, **march)
    lesp = np.abs(attached.extra["lesp"])
    crit = 0.6 * float(np.max(lesp))
    _, shed, _ = _run(case, lesp_crit=crit, viscous_drag=False, **march)
    first = int(np.argmax(shed.extra["lev_circulation"] != 0))
    assert first == int(np.argmax(lesp > crit))
    assert np.all(np.abs(shed.extra["lesp"]) <= crit * (1 + 1e-9))
    _, none, _ = _run(case, lesp_crit=1.001 * float(np.max(lesp)), viscous_drag=False, **march)
    assert not np.any(none.extra["lev_circulation"] != 0)


def test_run_through_the_case_file():
    """`model = "ldvm"` with its table runs both foils through the runner (History contract)."""
    case = case_from_dict({"simulation": {"model": "ldvm", "steps_per_cycle": 100, "cycles": 1},
                           "ldvm": {"viscous_drag": False, "lesp_crit": 0.2}})
    result = runner.run_case(case)
    for foil in runner.FOILS:
        h = result.histories[foil]
        assert np.all(np.isfinite(h.thrust)) and h.thrust.shape == h.t.shape
        parts = sum(v for name, v in h.parts.items() if name.startswith("thrust_"))
        assert np.allclose(parts, h.thrust)


def test_pressure_loads_match_the_impulse_of_the_vorticity_while_shedding():
    """Impulse theorem: the force on the foil is -d/dt of rho sum Gamma (y, -x) over bound and free
    vortices. With leading-edge shedding the pressure-jump loads agree only with the leading edge's
    potential jump (-L, the LEV circulation shed) in the unsteady term."""
    case = _case(steps=300, cycles=1, settle=1)
    m = runner.motion_for(case, "symmetric")
    kin = {name: np.ravel(getattr(m, name)) for name in ("t", "h", "h_dot", "theta", "theta_dot", "delta", "delta_dot")}
    out, _ = ldvm.march_case(kin, FAMILY, ldvm.LdvmTable(lesp_crit=0.2, viscous_drag=False), U, C, 1 / 3, RHO, 0.2)
    assert np.count_nonzero(out[:, k.LEV]) > 50
    dt = kin["t"][1] - kin["t"][0]
    impulse_fy = -np.gradient(out[:, k.IMPULSE_Y], dt)
    th = kin["theta"]
    fy = out[:, k.NORMAL] * np.cos(th) + out[:, k.SUCTION] * np.sin(th)
    last = slice(300, None)
    rms = lambda x: float(np.sqrt(np.mean(x[last] ** 2)))  # noqa: E731
    assert rms(fy - impulse_fy) < 0.1 * rms(impulse_fy)


def test_agrees_with_the_ludvm_peer_on_the_papers_motion():
    """The peer's paper's symmetric motion at LESP_crit 0.2, dt* 0.015, inviscid, last of 3 cycles
    (tests/data/ludvm_paper.csv, from benchmarks/ludvm_reference.py): C_T within 5 %, and
    leading-edge shedding on the same phases (the shedding state agrees on 90 % of the cycle)."""
    from pathlib import Path

    path = Path(__file__).parent / "data" / "ludvm_paper.csv"
    header = path.read_text().splitlines()[0]
    peer_ct = float(header.rsplit("CT=", 1)[1])
    phase_deg, shed, _ = np.loadtxt(path, delimiter=",", skiprows=2, unpack=True)
    case = _case(steps=333, cycles=1, settle=2)
    motion, history, metrics = _run(case, lesp_crit=0.2, viscous_drag=False, step_chords=0.015)
    assert float(metrics["thrust_coefficient"]) == pytest.approx(peer_ct, rel=0.05)
    ours = history.extra["lev_circulation"][history.measured] != 0
    ours_phase = np.degrees(motion.phase[history.measured]) % 360.0
    nearest = np.abs(((ours_phase[:, None] - phase_deg[None, :]) + 180.0) % 360.0 - 180.0).argmin(axis=1)
    assert np.mean(ours == (shed[nearest] > 0)) > 0.9


def test_kinsey_dumas_case_one_extraction_efficiency():
    """Kinsey & Dumas (2008) case I: NACA 0015 turbine at Re 1100 (f* 0.14, theta0 76.33 deg,
    h0 = c, pivot c/3): efficiency within 10 % of their 33.7 % and of the project's CFD's 34.2 %
    (docs/cfd.md). The friction is XFOIL's Cd at alpha = 0 (NeuralFoil stops at Re 3e3), LESP_crit the
    rule's (fitted at Re 1e3 and 1e4 with the polar's friction; for this 15 %-thick section an
    extrapolation). Its leading-edge shedding varies from cycle to cycle, so the mean is taken over
    8 cycles, as an experiment's would be (measured: 35.5 %; with laminar flat-plate friction 36.4 %)."""
    case = case_from_dict({"flow": {"speed": 1.0, "viscosity": 0.1 / 1100},
                           "foil": {"chord": 0.1, "section": "NACA0015", "morph_section": "NACA0015", "pivot": 1 / 3},
                           "motion": {"frequency_hz": 1.4, "heave_over_chord": 1.0, "pitch_amplitude_deg": 76.33,
                                      "phase_deg": 90.0},
                           "simulation": {"model": "ldvm", "cycles": 8, "settle_cycles": 2, "steps_per_cycle": 300,
                                          "polars": "xfoil"}})
    eta = runner.run_case(case, foils=("symmetric",)).metrics["symmetric"]["extraction_efficiency"]
    for reference in (0.337, 0.342):
        assert eta == pytest.approx(reference, rel=0.10)


def _grid_point_ldvm(name, reynolds, polars=None, lesp_crit=None):
    """The LDVM's symmetric-foil C_T at a reference grid point (its CFD schedule) at `reynolds`."""
    from flapfoil.cfd import reference

    p = next(p for p in reference.GRID if p.name == name)
    case = p.at_reynolds(reynolds, simulation={"polars": polars} if polars else {},
                         ldvm={} if lesp_crit is None else {"lesp_crit": lesp_crit}).case()
    return runner.run_case(case, "ldvm", ("symmetric",)).metrics["symmetric"]["thrust_coefficient"]


def test_the_lesp_rule_holds_at_both_reynolds_numbers_it_was_fitted_at():
    """One LESP_crit (0.15) against the CFD's symmetric NACA 0012 at the grid's alpha_max 25 deg points,
    at Re 1e4 (NeuralFoil friction) and Re 1e3 (XFOIL friction, data/cfd_low_re.json): C_T rms error
    within 6 % at each (measured 4.8 % and 2.6 %, docs/ldvm.md), and at Re 1e3 the rule's neighbouring
    candidates (0.12, 0.20: 13.7 %, 23.1 %) are worse."""
    import json
    from importlib import resources

    from flapfoil.cfd import reference

    low = json.loads(resources.files("flapfoil").joinpath("data/cfd_low_re.json").read_text())
    cfd = {1e4: {r["point"]: r["symmetric_thrust_coefficient"] for r in reference.load() if r["mesh"] == "coarse"},
           1e3: {name.split("_", 1)[1]: run["symmetric"]["thrust_coefficient"] for name, run in low["runs"].items()}}
    polars = {1e4: None, 1e3: "xfoil"}

    def rms(reynolds, lesp_crit=None):
        errors = [_grid_point_ldvm(p, reynolds, polars[reynolds], lesp_crit) / cfd[reynolds][p] - 1
                  for p in ("St0.2_a25", "St0.3_a25", "St0.4_a25")]
        return float(np.sqrt(np.mean(np.square(errors))))

    assert ldvm.LESP_CRIT_FIT == 0.15
    assert rms(1e4) < 0.06
    rule = rms(1e3)
    assert rule < 0.06 and rule < rms(1e3, 0.12) and rule < rms(1e3, 0.20)


def test_the_lesp_rule_says_so_outside_the_reynolds_numbers_it_was_fitted_at(capsys):
    """One stderr line, once, where Re lies outside Re 1e3-1e4; inside, none; the option is taken as given."""
    ldvm._WARNED.clear()
    table = ldvm.LdvmTable()
    assert ldvm.lesp_crit_of(table, 3e3) == ldvm.LESP_CRIT_FIT and capsys.readouterr().err == ""
    assert ldvm.lesp_crit_of(table, 1e5) == ldvm.LESP_CRIT_FIT
    assert ldvm.lesp_crit_of(table, 1e2) == ldvm.LESP_CRIT_FIT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Re = 1e+05 is outside the Re 1000-10000" in err and "[ldvm] lesp_crit" in err
    assert ldvm.lesp_crit_of(ldvm.LdvmTable(lesp_crit=0.3), 1e5) == 0.3


def test_lifting_line_wraps_it_and_costs_thrust_at_aspect_ratio_one():
    """span_effects = "lifting-line" (flapfoil.span, ADDED_MASS_IN_LOADS): the iteration converges
    on the attached LDVM and the tips take thrust off at A = 1."""
    table = {"ldvm": {"lesp_crit": 1000.0, "viscous_drag": False}}
    sim = {"model": "ldvm", "steps_per_cycle": 96, "cycles": 1, "settle_cycles": 1}
    two_d = runner.run_case(case_from_dict({"simulation": sim, **table}), foils=("symmetric",))
    finite = runner.run_case(case_from_dict({"simulation": {**sim, "span_effects": "lifting-line"}, **table}),
                             foils=("symmetric",))
    h = finite.histories["symmetric"]
    assert h.extra["span_residual"] < 2e-4
    assert 0.3 < finite.metrics["symmetric"]["mean_thrust_n"] / two_d.metrics["symmetric"]["mean_thrust_n"] < 0.9


def test_a_march_whose_loads_turn_non_finite_stops_with_a_one_line_reason():
    """The kernel divides as IEEE does (no zero-division check in its loops), so a march that
    diverges would return inf or NaN loads: march_case refuses them instead of passing them on.
    A NaN in the pitch rate at one sample stands in for a divergence."""
    n = 200
    t = np.arange(n) * 0.02 * C / U
    zero = np.zeros(n)
    rate = zero.copy()
    rate[50] = np.nan
    kin = dict(t=t, h=zero, h_dot=zero, theta=np.full(n, 0.05), theta_dot=rate, delta=zero, delta_dot=zero)
    with pytest.raises(RuntimeError, match=r"^ldvm: the free wake diverged at t = [0-9.]+ s; a smaller step"):
        ldvm.march_case(kin, FAMILY, ldvm.LdvmTable(**ATTACHED), U, C, 1 / 3, RHO, 1e3)
