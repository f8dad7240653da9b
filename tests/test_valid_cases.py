"""Valid cases never crash: `flapfoil run --json` over drawn motions, camber schedules, step and
cycle counts for every fast 2D model (models.fast_models(two_dimensional=True): cfd and uvlm
are left out) either exits 0 with finite numbers or exits 2 with a one-line reason (an
unreachable alpha_max, a transition time of half a period or more, pure pitch without a
frequency, a schedule a model cannot follow); and the symmetric foil (NACA 0012, delta = 0,
no bias) has zero mean vertical force, whatever Psi: the motion is odd under a half-period
shift, h(t + T/2) = -h(t), theta(t + T/2) = -theta(t), so the vertical force is too. Not
so for a free wake (panel, ldvm): it starts from rest and, fast and far enough, deflects to
one side (a symmetry the flow itself breaks: deflected jets behind a plunging foil, Jones,
Dohring & Platzer 1998, AIAA J. 36(7)); measured here, after two settling cycles, up to
+-6 % of the peak vertical force at 40 deg of pure pitch and k = pi, varying from cycle to
cycle. Those models are held to it on the paper's motion instead.

The CLI runs in process (flapfoil.cli.main). The suite's run is short and the same every
time (6 derandomized examples, some seconds); to search longer, with fresh examples, run by hand

    HYPOTHESIS_PROFILE=long python -m pytest tests/test_valid_cases.py -p no:cacheprovider

(400 examples, 10 to 20 minutes on a shared core). It found, and the tests below keep: the
Theodorsen refusal of grid-aligned ramps, the LDVM's division by a lumped zero circulation,
the panel's sub-step overshoot on a ramp shorter than a step, a NaN extraction efficiency, and
an LDVM free wake that blew up on a coarse step of a fast motion.
"""

from __future__ import annotations

import json
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cli_helpers import run_main
from flapfoil import models

settings.register_profile("valid-cases", max_examples=6, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("valid-cases-long", max_examples=400, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
PROFILE = "valid-cases-long" if os.environ.get("HYPOTHESIS_PROFILE") == "long" else "valid-cases"

FAST = models.fast_models(two_dimensional=True)
#: free-wake models: no symmetry asserted on drawn motions (see above)
FREE_WAKE = {"panel", "ldvm"}
#: the symmetric foil's mean vertical force over its peak: round-off for the periodic models; the
#: stall states, warmed up by repeating the first cycle, settle slowly at 8 steps a cycle (7e-6
#: measured; 1e-13 from 16 steps on)
TOLERANCE = {"dynamic-stall": 1e-4}
EXACT = 1e-9
#: derived values that are null where not applicable (St of pure pitch)
MAY_BE_NULL = {"strouhal"}


@st.composite
def cases(draw):
    """A case file's tables and the model to run it with. Speed 0.1 m/s and chord 0.1 m stay
    the paper's (Re 1e4, one polar table for every example)."""
    model = draw(st.sampled_from(FAST))
    steps = draw(st.integers(8, 96))
    sim = {"steps_per_cycle": steps, "cycles": draw(st.integers(1, 3)), "settle_cycles": draw(st.integers(0, 2))}
    if draw(st.booleans()):                                   # St and h0/c: f = U St / 2 h0 = St / (2 h0/c) Hz
        h_c = draw(st.floats(0.1, 1.5))
        motion = {"strouhal": draw(st.floats(0.05, 0.8)), "heave_over_chord": h_c}
        frequency = motion["strouhal"] / (2 * h_c)
    else:                                                     # f and h0/c, pure pitch (h0 = 0) included
        frequency = draw(st.floats(0.05, 1.0))
        motion = {"frequency_hz": frequency, "heave_over_chord": draw(st.sampled_from([0.0, 0.25, 0.75, 1.2]))}
    if draw(st.booleans()):
        motion["alpha_max_deg"] = draw(st.floats(2.0, 40.0))
    else:
        motion["pitch_amplitude_deg"] = draw(st.floats(0.0, 60.0))
    motion["phase_deg"] = draw(st.sampled_from([90.0, 0.0, 180.0, 45.0]) | st.floats(-180.0, 180.0))
    schedule = draw(st.sampled_from(["sign-pitch", "sign-alpha", "finite-rate"]))
    motion["camber_schedule"] = schedule
    if schedule == "finite-rate":
        motion["camber_ramp"] = draw(st.sampled_from(["linear", "smooth"]))
        kind = draw(st.sampled_from(["default", "grid", "any"]))
        if kind == "grid":                                    # ramps on the sample grid: k steps, k <= N/2
            motion["camber_transition_time"] = draw(st.integers(1, steps // 2)) / steps / frequency
            if draw(st.booleans()):
                motion["camber_switch_phase_deg"] = 360.0 * draw(st.integers(-steps, steps)) / steps
        elif kind == "any":                                   # up to 0.6 T: from 0.5 T on, exit 2
            motion["camber_transition_time"] = draw(st.floats(0.0, 0.6)) / frequency
    foil = {"pivot": draw(st.floats(0.0, 1.0))}
    return model, {"foil": foil, "motion": motion, "simulation": sim}


def _toml(tables: dict) -> str:
    def value(v):
        return f'"{v}"' if isinstance(v, str) else repr(v)

    return "".join(f"[{name}]\n" + "".join(f"{k} = {value(v)}\n" for k, v in keys.items())
                   for name, keys in tables.items())


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("valid_cases")


def _numbers(doc: dict) -> list[tuple[str, object]]:
    """(name, value) of every number the JSON must hold: both foils' metrics, the gain, the
    derived values (but those that are null where not applicable)."""
    out = [(f"foils.{foil}.{k}", v) for foil, m in doc["foils"].items() for k, v in m.items()]
    out += [(f"derived.{k}", v) for k, v in doc["derived"].items() if not (k in MAY_BE_NULL and v is None)]
    return out + [("thrust_gain", doc["thrust_gain"])]


def check_case(model: str, tables: dict, path) -> tuple[int, dict | None]:
    """Exit code and JSON document (None on exit 2) of the case, checked as the module says."""
    path.write_text(_toml(tables))
    code, out, err = run_main(["run", path, "--model", model, "--json"])
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
        return code, None
    assert code == 0, f"exit {code}: {err}"
    doc = json.loads(out)
    for name, v in _numbers(doc):
        assert isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v), (name, v)
    sym = doc["foils"]["symmetric"]
    if tables["simulation"]["steps_per_cycle"] % 2 == 0 and model not in FREE_WAKE:   # T/2: whole steps
        scale = 0.5 * 1000.0 * 0.1**2 * 0.1 * 0.1             # q c s of the paper's foil, N
        tol = TOLERANCE.get(model, EXACT)
        assert abs(sym["mean_vertical_n"]) <= tol * sym["peak_vertical_n"] + 1e-12 * scale, sym
    return code, doc


@pytest.mark.parametrize("model", sorted(FREE_WAKE & set(FAST)))
def test_a_free_wake_keeps_the_symmetric_foils_mean_vertical_force_small_on_the_paper_motion(model, folder):
    """The paper's motion (St 0.3, h0/c 0.75, theta0 10 deg), 64 steps, 2 + 2 cycles: the start-up
    wake leaves 0.4 % (panel) and 0.6 % (ldvm) of the peak vertical force as its mean."""
    tables = {"foil": {"pivot": 1 / 3}, "motion": {"phase_deg": 90.0},
              "simulation": {"steps_per_cycle": 64, "cycles": 2, "settle_cycles": 2}}
    code, doc = check_case(model, tables, folder / f"paper_{model}.toml")
    sym = doc["foils"]["symmetric"]
    assert code == 0 and abs(sym["mean_vertical_n"]) <= 0.02 * sym["peak_vertical_n"]


@settings(settings.get_profile(PROFILE))
@given(drawn=cases())
def test_valid_cases_exit_0_with_finite_numbers_or_2_with_a_reason(drawn, folder):
    model, tables = drawn
    check_case(model, tables, folder / "case.toml")


@pytest.mark.parametrize("model", FAST)
def test_the_issue_case_runs_on_every_fast_model(model, folder):
    """St 0.25, h0/c 0.5, alpha_max 20 deg, finite-rate over 0.5 s = T/8, so both ramp ends fall on
    samples: Theodorsen's periodic_lag refused it on the default 256 steps and 1 + 3 cycles (the
    fourth cycle's samples fell on the other side of a ramp end); the others run it on 64 steps."""
    steps, cycles = (256, 3) if model == "theodorsen" else (64, 1)
    for ramp in ("linear", "smooth"):
        tables = {"foil": {"pivot": 1 / 3},
                  "motion": {"strouhal": 0.25, "heave_over_chord": 0.5, "alpha_max_deg": 20.0,
                             "camber_schedule": "finite-rate", "camber_transition_time": 0.5, "camber_ramp": ramp},
                  "simulation": {"steps_per_cycle": steps, "cycles": cycles, "settle_cycles": 1}}
        assert check_case(model, tables, folder / f"issue_{model}_{ramp}.toml")[0] == 0


@pytest.mark.parametrize("model", FAST)
def test_a_foil_that_does_not_move_has_drag_and_no_vertical_force(model, folder):
    """h0 = 0 and theta0 = 0 (a valid case: the foil only translates): the LDVM divided by the
    zero circulation of two wake vortices it lumped (exit 1: ZeroDivisionError)."""
    tables = {"foil": {"pivot": 0.0},
              "motion": {"frequency_hz": 0.25, "heave_over_chord": 0.0, "pitch_amplitude_deg": 0.0},
              "simulation": {"steps_per_cycle": 8, "cycles": 1, "settle_cycles": 0}}
    code, doc = check_case(model, tables, folder / f"still_{model}.toml")
    assert code == 0
    for foil in doc["foils"].values():                    # round-off: the panel solve's 4e-15 N
        assert foil["mean_thrust_n"] < 0 and foil["mean_power_w"] == pytest.approx(0.0, abs=1e-15)
        assert foil["peak_vertical_n"] <= 1e-10 * abs(foil["mean_thrust_n"])


@pytest.mark.parametrize("model", FAST)
def test_camber_alone_on_a_still_foil_and_a_ramp_far_shorter_than_a_step(model, folder):
    """Found by the long profile on the panel method: a ramp of 1e-38 s, a sample in its middle
    (delta 0 at a rate of 1.7e38 /s), made the sub-steps' cubic Hermite overshoot to delta = 3e36
    (a singular panel matrix: exit 1); and a still foil whose camber alone moves, extracting
    power, had an extraction efficiency over a swept height of 0 (null in the JSON)."""
    for tau in (1e-38, 0.05):
        tables = {"foil": {"pivot": 0.0},
                  "motion": {"frequency_hz": 1.0, "heave_over_chord": 0.0, "pitch_amplitude_deg": 0.0,
                             "camber_schedule": "finite-rate", "camber_ramp": "linear",
                             "camber_transition_time": tau},
                  "simulation": {"steps_per_cycle": 8, "cycles": 1, "settle_cycles": 0}}
        assert check_case(model, tables, folder / f"camber_alone_{model}.toml")[0] == 0


@pytest.mark.skipif("ldvm" not in FAST, reason="no ldvm model registered")
def test_ldvm_free_wake_on_a_coarse_step_of_a_fast_motion(folder):
    """Found by the long profile: 15 steps a cycle, k = 2.6, theta0 26 deg about 0.81 c, sign-alpha
    camber. The edges move at 4.4 U; marched on U dt / c alone (then 4 sub-steps a sample, 0.02 c
    of stream a step), each new vortex landed 0.09 c off its edge, the TEV and LEV strengths grew
    to 1e23 within a cycle and the LEV system's determinant reached 0 (exit 1, ZeroDivisionError).
    With the edges' travel bounded too, the march's step is 0.0115 c of stream (7 a sample), no
    edge moves more than 0.05 c through the water in one, and the case runs with finite numbers
    (check_case). Its thrust is not converged in the step (docs/ldvm.md: a motion this fast sheds
    chaotically)."""
    from flapfoil.case import case_from_dict, derive
    from flapfoil.kinematics import case_rows
    from flapfoil.models import ldvm
    from flapfoil.panel import timestep
    from flapfoil.runner import motion_for

    tables = {"foil": {"pivot": 0.8126537122236379},
              "motion": {"frequency_hz": 0.8350470553896442, "heave_over_chord": 0.75,
                         "pitch_amplitude_deg": 26.470261780896422, "phase_deg": 90.0, "camber_schedule": "sign-alpha"},
              "simulation": {"steps_per_cycle": 15, "cycles": 1, "settle_cycles": 2}}
    case = case_from_dict(tables)
    flat, speeds = case_rows(motion_for(case, "morphing", derive(case)))
    kin = {key: v[0] for key, v in flat.items()}
    options, chord, pivot = ldvm.LdvmTable(), case.foil.chord, case.foil.pivot
    fine = ldvm.march_kinematics(kin, options, speeds[0], chord, pivot)
    dt = fine["t"][1] - fine["t"][0]
    assert speeds[0] * dt < 0.6 * options.step_chords * chord
    assert timestep.edge_speed(kin, speeds[0], chord, pivot) * dt <= options.max_edge_step_chords * chord * (1 + 1e-9)
    assert check_case("ldvm", tables, folder / "ldvm_coarse.toml")[0] == 0
