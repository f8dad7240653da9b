"""The stored CFD results (data/cfd_*.{csv,json}, made by docs/cfd_runs.py) and
`flapfoil validate --against cfd`, which needs no OpenFOAM: it reruns the fast models only."""

from __future__ import annotations

import json
import math
from importlib import resources

import pytest

from cli_helpers import run_subprocess
from flapfoil.cfd import reference

ROWS = reference.load()


def test_the_reference_set_holds_the_whole_grid_and_the_paper_point():
    """Every point of the grid (St 0.2 / 0.3 / 0.4 x alpha_max 15 / 25 deg and the paper's) on the
    coarse mesh, each stored point once per mesh, and every stored point one of the set's."""
    keys = [(r["point"], r["mesh"]) for r in ROWS]
    assert len(set(keys)) == len(keys)
    assert {(p.name, "coarse") for p in reference.GRID} <= set(keys)
    assert {name for name, _ in keys} <= {p.name for p in reference.points()}
    for r in ROWS:
        case = reference.point_of(r).case(r["mesh"])
        assert r["camber_ramp"] == case.motion.camber_ramp
        assert r["heave_over_chord"] == pytest.approx(case.motion.heave_over_chord or 0.75, rel=1e-5)
        for foil in reference.FOILS:
            assert r[f"{foil}_mean_thrust_n"] > 0                      # every point is a propulsor
            # C_T and the mean thrust are the same number: T = C_T 1/2 rho U^2 c s (paper's foil)
            assert r[f"{foil}_thrust_coefficient"] == pytest.approx(
                r[f"{foil}_mean_thrust_n"] / (0.5 * 1000 * 0.1**2 * 0.1 * 0.1), rel=1e-4)
        assert r["thrust_gain"] == pytest.approx(r["morphing_mean_thrust_n"] / r["symmetric_mean_thrust_n"], rel=1e-4)


def test_the_design_space_sample_is_a_latin_hypercube_of_reachable_motions():
    """The sample covers St 0.15-0.45, alpha_max 10-35 deg, h0/c 0.5-1 with one point in each
    of n equal strata of every axis (Latin hypercube), minus the unreachable ones, each named
    with its reason."""
    points, skipped = reference.sample()
    assert len(points) >= 30 and all("alpha_max" in why for why in skipped.values())
    n = len(points) + len(skipped)
    for key, lo, hi in (("strouhal", 0.15, 0.45), ("alpha_max_deg", 10.0, 35.0), ("heave_over_chord", 0.5, 1.0)):
        values = [p.data["motion"][key] for p in points]
        strata = sorted(int((v - lo) / (hi - lo) * n) for v in values)
        assert len(set(strata)) == len(points) and 0 <= strata[0] and strata[-1] < n
    for p in points:
        case = p.case()
        assert case.motion.camber_ramp == "smooth" and case.simulation.model == "cfd"
        assert case.table("cfd").mesh == "coarse" and case.motion.phase_deg == 90.0


def test_the_paper_point_is_the_mesh_studys_coarse_and_medium_runs():
    verdict = json.loads(resources.files("flapfoil").joinpath("data/cfd_verdict.json").read_text())
    # the CSV keeps 6 significant digits; the medium row is the verdict's first measured cycle
    for mesh in ("coarse", "medium"):
        row = next(r for r in ROWS if r["point"] == "paper" and r["mesh"] == mesh)
        level = verdict["mesh_study"]["levels"][mesh]
        assert row["thrust_gain"] == pytest.approx(level["thrust_gain"], rel=1e-5)
        assert row["morphing_peak_vertical_n"] == pytest.approx(level["morphing"]["peak_vertical_n"], rel=1e-5)


def test_the_smooth_ramp_removes_the_cfds_camber_impulse_and_keeps_the_means():
    """The paper's case on smooth camber ramps (cfd_smooth_ramp.json) against the linear-ramp run of
    the mesh study: the morphing foil's peak vertical force loses the ramp ends' impulse (646 -> 216
    mN), its mean thrust and the gain move by less than 2 %, and the rigid foil, whose motion the
    ramp does not touch, by less than 0.1 %."""
    data = json.loads(resources.files("flapfoil").joinpath("data/cfd_smooth_ramp.json").read_text())
    moved = data["runs"]["paper_smooth_coarse"]["change_from_linear"]
    assert moved["morphing_peak_vertical_n"] < -0.5
    assert abs(moved["morphing_mean_thrust_n"]) < 0.02 and abs(moved["thrust_gain"]) < 0.02
    assert abs(moved["symmetric_mean_thrust_n"]) < 1e-3 and abs(moved["symmetric_peak_vertical_n"]) < 1e-3


def test_validate_against_cfd_tabulates_the_fast_models_errors(tmp_path):
    code, out, err = run_subprocess(["validate", "--against", "cfd", "--models", "quasi-steady",
                                     "--out", tmp_path])
    assert code == 0, err
    report = (tmp_path / "report_cfd.md").read_text()
    assert report.count("| quasi-steady |") == 1 + len(ROWS)            # the rms row + one per point
    # the CFD's own rms C_T over both foils and the set's (coarse) points, as printed for scale
    coarse = [r for r in ROWS if r["mesh"] == "coarse"]
    cfd_rms = math.sqrt(sum(r[f"{f}_thrust_coefficient"] ** 2 for r in coarse for f in reference.FOILS) / (2 * len(coarse)))
    assert f"{cfd_rms:.3f}" in out and f"({len(coarse)} points, coarse mesh" in out.replace("\n", " ")


def test_the_mesh_error_compares_each_rerun_point_with_its_coarse_row():
    """A point on both meshes gives coarse / medium - 1 of each foil's C_T and of the gain; the
    gain's change follows from the two thrusts' (the gain is their ratio)."""
    from flapfoil.validation import cfd

    coarse = next(r for r in ROWS if r["point"] == "lhs05" and r["mesh"] == "coarse")
    medium = {**coarse, "mesh": "medium", "symmetric_thrust_coefficient": coarse["symmetric_thrust_coefficient"] / 1.02,
              "morphing_thrust_coefficient": coarse["morphing_thrust_coefficient"] / 0.97,
              "thrust_gain": coarse["thrust_gain"] * 1.02 / 0.97}
    (c,) = cfd.mesh_changes([coarse, medium, {**coarse, "point": "lhs06"}])
    assert c["symmetric_thrust_coefficient"] == pytest.approx(0.02)
    assert c["morphing_thrust_coefficient"] == pytest.approx(-0.03)
    assert 1 + c["thrust_gain"] == pytest.approx(0.97 / 1.02)
    assert cfd.mesh_error([c])["thrust_coefficient"] == pytest.approx(math.sqrt((0.02**2 + 0.03**2) / 2))


@pytest.mark.parametrize("args,field", [(["--against", "xfoil"], "--against"),
                                        (["--against", "cfd", "--models", "uvlm"], "--models")])
def test_bad_against_input_is_exit_2(args, field):
    code, _, err = run_subprocess(["validate", *args])
    assert code == 2 and err.strip().count("\n") == 0 and field in err
