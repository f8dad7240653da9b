"""The CFD-calibrated model: a base model times exp(GP of ln(CFD / base)) fitted to CFD runs.
Statistics and physics: the correction is the identity where the CFD equals the base, leave-one-out
never sees the point it predicts, the uncertainty grows away from the CFD set, refits are
deterministic, bad options are exit 2; and `optimize --verify cfd` confirms a tiny case's optimum
with real OpenFOAM runs."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from cli_helpers import run_cli, run_subprocess
from flapfoil.case import case_from_dict, derive, setup_of
from flapfoil.cfd.reference import load
from flapfoil.models import calibrated as cal
from flapfoil.runner import FOILS, case_for_model, motion_for, run_case
from flapfoil.validation import calibration

BASE = "quasi-steady"


@pytest.fixture(scope="module")
def stored():
    """The stored CFD set as samples, their features and the base model's runs."""
    samples = calibration.reference_samples(load())
    return samples, [calibration.features(s) for s in samples], [calibration.base_metrics(s, BASE) for s in samples]


def _fit_file(tmp_path, samples, runs, name="fit.json"):
    path = tmp_path / name
    path.write_text(calibration.dumps(calibration.fit(samples, [BASE], runs={BASE: runs})))
    return path


def test_correction_is_exactly_the_identity_where_the_cfd_equals_the_base(stored, tmp_path):
    """CFD := base at every sample: ln(CFD / base) = 0, so the calibrated model is the base,
    metric for metric and sample for sample (exp(0) = 1, no round-off)."""
    samples, _, runs = stored
    same = [replace(s, cfd={f: {m: runs[i][f][m] for m in s.cfd[f]} for f in FOILS}) for i, s in enumerate(samples)]
    fit = _fit_file(tmp_path, same, runs)
    for case in (calibration._case(samples[0]), case_from_dict({"motion": {"strouhal": 0.25}})):
        case = case_for_model(case_from_dict({**case.given(), "calibrated": {"base": BASE, "fit": str(fit)}}),
                              "calibrated")
        calibrated, base = run_case(case, "calibrated"), run_case(case, BASE)
        for foil in FOILS:
            for k in ("mean_thrust_n", "mean_power_w", "peak_vertical_n", "efficiency", "thrust_coefficient"):
                assert calibrated.metrics[foil][k] == base.metrics[foil][k]
            np.testing.assert_array_equal(calibrated.histories[foil].thrust, base.histories[foil].thrust)
        assert calibrated.thrust_gain == base.thrust_gain


def test_leave_one_out_never_sees_the_point_it_predicts(stored):
    """Scaling sample i's CFD values leaves its own leave-one-out prediction unchanged to the bit,
    and moves the others' (each of their folds holds sample i)."""
    samples, feats, runs = stored
    samples, feats, runs = samples[:5], feats[:5], runs[:5]
    i = 2
    moved = list(samples)
    moved[i] = replace(samples[i], cfd={f: {m: 1.5 * v for m, v in samples[i].cfd[f].items()} for f in FOILS})
    a, b = calibration.leave_one_out(samples, feats, runs), calibration.leave_one_out(moved, feats, runs)
    assert a[i] == b[i]
    assert all(a[j]["morphing"]["mean_thrust_n"] != b[j]["morphing"]["mean_thrust_n"] for j in range(5) if j != i)


def test_mirrored_motion_gets_the_same_correction_and_mirrored_loads():
    """+h/-h, +theta/-theta, -delta (docs/conventions.md): the features (amplitudes, Psi, peak
    camber rate) are unchanged, so thrust and power are the same and the vertical force flips."""
    from flapfoil import models
    from flapfoil.runner import model_options, polars_for

    case = case_for_model(case_from_dict({"simulation": {"steps_per_cycle": 64}}), "calibrated")
    model, polars = models.resolve("calibrated"), polars_for(case)
    setup = setup_of(case, model_options(case, "calibrated"))
    # both marched on their samples' interpolant, as a motion changed after sampling is (resample_case)
    m = replace(motion_for(case, "morphing", derive(case)), constants=None)
    flip = replace(m, **{k: -getattr(m, k) for k in ("h", "h_dot", "h_ddot", "theta", "theta_dot", "theta_ddot",
                                                     "delta", "delta_dot")})
    np.testing.assert_allclose(cal.features(setup, flip)[0], cal.features(setup, m)[0], rtol=1e-12)
    a, b = model.simulate(setup, m, polars), model.simulate(setup, flip, polars)
    scale = np.max(np.abs(a.vertical))
    np.testing.assert_allclose(b.thrust, a.thrust, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(b.vertical, -a.vertical, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(b.power, a.power, rtol=0, atol=1e-9 * np.max(np.abs(a.power)))


def test_uncertainty_grows_away_from_the_cfd_set():
    """Along St beyond the stored set's box, the ln-sigma of every correction rises (never falls)
    to the prior's sqrt(s^2 + sigma_n^2) std(y); inside, at a CFD point, it is well below it where
    the fit explains most of the scatter (s^2 > sigma_n^2; a correction that is a constant plus the
    CFD's scatter, as the morphing foil's power on 19 points, has the noise's sigma everywhere);
    the first excursion is named."""
    data = cal.fitted()
    fits = data["bases"][data["default_base"]]
    case = case_from_dict({"motion": {"camber_schedule": "finite-rate", "camber_ramp": "linear",
                                      "camber_transition_time": 0.5, "alpha_max_deg": 25.0}})
    for foil in FOILS:
        x = cal.features(setup_of(case), motion_for(case, foil, derive(case)))[0]
        xs = np.repeat(x, 6, axis=0)
        xs[:, 0] = [0.3, 0.45, 0.55, 0.7, 1.0, 3.0]   # the set's St: 0.2 - 0.4
        for target in cal.TARGETS:
            entry = fits[foil][target]
            _, s = cal.predict(entry, xs)
            prior = math.sqrt(entry["amplitude"] + entry["noise"]) * (entry["y_std"] or 1.0)
            assert np.all(np.diff(s) >= -1e-12 * prior) and s[1] > s[0] and s[2] > s[1]
            assert s[0] < (0.9 if entry["amplitude"] > entry["noise"] else 1.0) * prior
            assert s[-1] == pytest.approx(prior, rel=1e-6)
            assert cal.outside(entry, xs[:1]) == [] and cal.outside(entry, xs[1:2])[0].startswith("strouhal 0.45")


def test_json_carries_the_uncertainties_and_the_histories_are_the_base_scaled(tmp_path):
    """`flapfoil run --model calibrated --json`: NAME_std beside each corrected metric and
    thrust_gain_std = gain sqrt(s_m^2 + s_s^2); a case outside the set warns in one stderr line."""
    case = tmp_path / "c.toml"
    case.write_text('[motion]\nstrouhal = 0.6\n[simulation]\nsteps_per_cycle = 64\n[calibrated]\nbase = "quasi-steady"\n')
    code, out, err = run_subprocess(["run", case, "--model", "calibrated", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("warning: calibrated: outside") and "strouhal 0.6" in lines[0]
    rel = {}
    for foil in FOILS:
        m = doc["foils"][foil]
        for k in ("mean_thrust_n", "thrust_coefficient", "mean_power_w", "peak_vertical_n", "efficiency"):
            assert m[f"{k}_std"] > 0
        rel[foil] = m["mean_thrust_n_std"] / m["mean_thrust_n"]
        assert m["thrust_coefficient_std"] / m["thrust_coefficient"] == pytest.approx(rel[foil], rel=1e-12)
    assert doc["thrust_gain_std"] == pytest.approx(doc["thrust_gain"] * math.hypot(*rel.values()), rel=1e-12)
    c = case_for_model(case_from_dict({"motion": {"strouhal": 0.6}, "simulation": {"steps_per_cycle": 64},
                                       "calibrated": {"base": BASE}}), "calibrated")
    calibrated, base = run_case(c, "calibrated"), run_case(c, BASE)
    for foil in FOILS:
        h, hb = calibrated.histories[foil], base.histories[foil]
        factor = calibrated.metrics[foil]["mean_thrust_n"] / base.metrics[foil]["mean_thrust_n"]
        np.testing.assert_allclose(h.thrust, factor * hb.thrust, rtol=1e-12, atol=0)


def test_the_shipped_fit_is_of_the_stored_cfd_set():
    """data/calibration.json is fitted to every coarse-mesh row of data/cfd_reference.csv (each
    target to all of them but any named in `left_out`), its default base the lowest C_T error:
    when the set grows, `flapfoil calibrate` must be rerun."""
    data = cal.fitted()
    rows = [r for r in load() if r["mesh"] == "coarse"]
    assert data["samples"] == [r["point"] for r in rows]
    for name, fits in data["bases"].items():
        for foil in FOILS:
            for target in cal.TARGETS:
                entry = fits[foil][target]
                assert sorted(entry["points"] + entry["left_out"]) == sorted(data["samples"]), (name, foil, target)
                assert len(entry["x_train"]) == len(entry["y_train"]) == len(entry["points"])
    assert data["default_base"] == min(data["base_thrust_coefficient_rms_error"],
                                       key=data["base_thrust_coefficient_rms_error"].get)


def test_a_refit_writes_the_shipped_fit_exactly(tmp_path):
    """`flapfoil calibrate` is deterministic (fixed seeds and restarts, exact floats): a refit of
    one base in a fresh process gives data/calibration.json's entry for it, float for float."""
    code, out, err = run_subprocess(["calibrate", "--base", BASE, "--out", tmp_path / "refit.json"])
    assert code == 0, err
    data = json.loads((tmp_path / "refit.json").read_text())
    assert data["default_base"] == BASE and set(data["bases"]) == {BASE}
    assert data["samples"] == cal.fitted()["samples"]
    assert data["bases"][BASE] == cal.fitted()["bases"][BASE]
    assert len(data["bases"][BASE]["morphing"]["mean_thrust_n"]["x_train"]) == len(data["samples"])


@pytest.mark.parametrize("args,field", [
    (["run", "{case}", "--model", "calibrated"], "calibrated.base"),
    (["calibrate", "--base", "cfd", "--out", "{tmp}/x.json"], "--base"),
    (["optimize", "{opt}", "--verify", "xfoil"], "--verify"),
    (["optimize", "{opt}", "--verify", "cfd", "--budget", "0"], "--budget"),
    (["optimize", "{opt}", "--verify", "cfd", "--margin", "-1"], "--margin"),
])
def test_bad_options_are_exit_2_naming_the_field(tmp_path, capsys, monkeypatch, args, field):
    case = tmp_path / "c.toml"
    case.write_text('[calibrated]\nbase = "nonsense"\n')
    spec = tmp_path / "o.toml"
    spec.write_text('[variables]\n"motion.strouhal" = [0.2, 0.4]\n')
    args = [a.format(case=case, tmp=tmp_path, opt=spec) for a in args]
    code, _, err = run_cli(args, capsys, monkeypatch)
    assert code == 2 and field in err and err.strip().count("\n") == 0


def test_a_missing_fit_file_is_exit_2(tmp_path, capsys, monkeypatch):
    case = tmp_path / "c.toml"
    case.write_text(f'[calibrated]\nfit = "{tmp_path / "none.json"}"\n')
    code, _, err = run_cli(["run", case, "--model", "calibrated"], capsys, monkeypatch)
    assert code == 2 and "calibrated.fit" in err and err.strip().count("\n") == 0


#: A tiny real case (tests/test_cfd.py's TINY: one cycle of T = 0.1 s at Re = 1000, about 430 solver
#: steps per foil), XFOIL polars for the base (NeuralFoil starts at Re 3000); a peak-force limit the
#: quasi-steady base keeps and the CFD does not (its added mass at f = 10 Hz).
VERIFY = """
[optimize]
objective = "thrust"
maxiter = 2
popsize = 4
polish = false
[base.motion]
frequency_hz = 10.0
heave_over_chord = 0.02
pitch_amplitude_deg = 3.0
camber_transition_time = 0.02
[base.flow]
viscosity = 1e-5
[base.simulation]
cycles = 1
settle_cycles = 0
steps_per_cycle = 64
polars = "xfoil"
[base.cfd]
mesh = "coarse"
domain_chords = 6
[base.calibrated]
base = "quasi-steady"
[variables]
"motion.pitch_amplitude_deg" = [2.0, 4.0]
[constraints]
peak_vertical_n = 1.0
"""


@pytest.mark.xdist_group("cfd-long")
def test_optimize_verify_cfd_confirms_with_real_cfd_runs_and_refits(tmp_path):
    """budget 2: the CFD runs the calibrated optimum; the JSON gives it beside the prediction, feasible
    only where the CFD's own numbers meet the limit; the runs go to OUT/cfd_runs.json, a rerun there
    resumes (its budget spent: no new run), and a refit with them predicts the verified point within
    2 sigma and closer than the fit before its run."""
    spec = tmp_path / "opt.toml"
    spec.write_text(VERIFY)
    out = tmp_path / "out"
    code, text, err = run_subprocess(["optimize", spec, "--verify", "cfd", "--budget", "2", "--out", out, "--json"])
    assert code == 0, err
    doc = json.loads(text)
    assert {"optimum", "predicted", "cfd", "feasible", "iterations"} <= set(doc)
    assert 1 <= len(doc["iterations"]) <= 2 and err.count("iteration ") == len(doc["iterations"])
    for key in ("predicted", "cfd"):
        assert all(doc[key]["foils"][f]["mean_thrust_n"] > 0 for f in FOILS) and doc[key]["thrust_gain"] > 0
    assert doc["predicted"]["thrust_gain_std"] > 0 and doc["predicted"]["foils"]["morphing"]["peak_vertical_n_std"] > 0
    peak = doc["cfd"]["foils"]["morphing"]["peak_vertical_n"]
    assert doc["feasible"] == (peak <= 1.0)
    assert all(it["feasible"] == (it["cfd"]["morphing"]["peak_vertical_n"] <= 1.0) for it in doc["iterations"])
    runs = json.loads((out / "cfd_runs.json").read_text())
    assert len(runs) == len(doc["iterations"])
    assert all(runs[0]["cfd"]["morphing"][k] == v for k, v in doc["iterations"][0]["cfd"]["morphing"].items())
    # a rerun on the same folder resumes: the budget counts the runs made, so none is added, and
    # the same optimum and iterations come back
    code, again, err = run_subprocess(["optimize", spec, "--verify", "cfd", "--budget", str(len(runs)), "--out", out,
                                       "--json"])
    assert code == 0, err
    again = json.loads(again)
    assert "iteration " not in err and len(json.loads((out / "cfd_runs.json").read_text())) == len(runs)
    assert again["optimum"] == doc["optimum"] and again["iterations"] == doc["iterations"]
    first = doc["iterations"][0]
    refit = tmp_path / "refit.json"
    code, _, err = run_subprocess(["calibrate", "--samples", out / "cfd_runs.json", "--base", BASE, "--out", refit])
    assert code == 0, err
    tables = calibration.load_samples(out / "cfd_runs.json")[0].case
    case = case_for_model(case_from_dict({**tables, "calibrated": {"base": BASE, "fit": str(refit)}}), "calibrated")
    after = run_case(case, "calibrated").metrics["morphing"]
    cfd = first["cfd"]["morphing"]["mean_thrust_n"]
    sigma = after["mean_thrust_n_std"] / after["mean_thrust_n"]
    assert abs(math.log(after["mean_thrust_n"] / cfd)) <= 2 * sigma
    assert abs(after["mean_thrust_n"] - cfd) < abs(first["predicted"]["morphing"]["mean_thrust_n"] - cfd)


def test_the_cfd_check_runs_as_the_reference_set_unless_the_file_says_otherwise():
    """A candidate's CFD run joins the set it refits: coarse mesh, 1 + 1 cycles (an optimisation
    file without [base.cfd] once ran the medium mesh over 1 + 3 cycles, ten times the cost);
    the file's own settings win."""
    from flapfoil.validation.verify import _as_reference_run

    plain = case_from_dict(_as_reference_run({"simulation": {"model": "cfd"}}))
    assert (plain.table("cfd").mesh, plain.simulation.cycles, plain.simulation.settle_cycles) == ("coarse", 1, 1)
    own = case_from_dict(_as_reference_run({"simulation": {"model": "cfd", "cycles": 2}, "cfd": {"mesh": "medium"}}))
    assert (own.table("cfd").mesh, own.simulation.cycles, own.simulation.settle_cycles) == ("medium", 2, 1)


def test_the_search_keeps_the_peak_force_a_margin_of_sigmas_inside_its_limit():
    """The model-read constraint (peak vertical force) is lowered by margin x the calibrated ln-sigma,
    limit exp(-margin std / value); the kinematic ones stay; no sigma or margin 0: unchanged. (The CFD
    checks of the morphing-thrust optimum under a 50 mN limit landed at 50.8 and 50.6 mN, searched on
    the limit itself.)"""
    from flapfoil.optimize import Problem
    from flapfoil.validation.verify import inside_limits

    problem = Problem(base={}, variables={}, weights={"mean_thrust_n": 1.0}, foil="morphing",
                      constraints={"peak_vertical_n": 0.05, "alpha_max_deg": 25.0})
    predicted = {"foils": {"morphing": {"peak_vertical_n": 0.05, "peak_vertical_n_std": 0.002}}}
    inner = inside_limits(problem, predicted, 1.0)
    assert inner["peak_vertical_n"] == pytest.approx(0.05 * math.exp(-0.04)) and inner["alpha_max_deg"] == 25.0
    assert inside_limits(problem, predicted, 2.0)["peak_vertical_n"] == pytest.approx(0.05 * math.exp(-0.08))
    assert inside_limits(problem, predicted, 0.0) == problem.constraints
    assert inside_limits(problem, {"foils": {"morphing": {"peak_vertical_n": 0.05}}}, 1.0) == problem.constraints


def test_the_verify_loop_stops_only_on_a_cfd_verified_best():
    """A candidate the CFD puts outside a constraint ends nothing: with no feasible run yet, a worse
    infeasible candidate does not stop the loop (it once stopped after 2 of 6 runs with no feasible
    optimum); a feasible run beats any infeasible one, and among feasible ones the higher CFD objective."""
    from flapfoil.validation.verify import _better, _verified

    infeasible, worse = {"feasible": False, "objective": 0.030}, {"feasible": False, "objective": 0.012}
    feasible, better = {"feasible": True, "objective": 0.004}, {"feasible": True, "objective": 0.005}
    assert not _verified(None) and not _verified(infeasible) and not _better(worse, infeasible)
    assert _better(feasible, infeasible) and not _better(infeasible, feasible) and _verified(feasible)
    assert _better(better, feasible) and not _better(feasible, better)
