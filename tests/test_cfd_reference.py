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
    """Every point of the grid (St 0.2 / 0.3 / 0.4 x alpha_max 15 / 25 deg and the paper's), once."""
    names = [r["point"] for r in ROWS]
    assert len(set(names)) == len(names) == 7
    assert set(names) == {p.name for p in reference.POINTS} and "paper" in names
    for r in ROWS:
        for foil in reference.FOILS:
            assert r[f"{foil}_mean_thrust_n"] > 0                      # every point is a propulsor
            # C_T and the mean thrust are the same number: T = C_T 1/2 rho U^2 c s (paper's foil)
            assert r[f"{foil}_thrust_coefficient"] == pytest.approx(
                r[f"{foil}_mean_thrust_n"] / (0.5 * 1000 * 0.1**2 * 0.1 * 0.1), rel=1e-4)
        assert r["thrust_gain"] == pytest.approx(r["morphing_mean_thrust_n"] / r["symmetric_mean_thrust_n"], rel=1e-4)


def test_the_paper_point_is_the_mesh_studys_coarse_run():
    verdict = json.loads(resources.files("flapfoil").joinpath("data/cfd_verdict.json").read_text())
    paper = next(r for r in ROWS if r["point"] == "paper")
    # the CSV keeps 6 significant digits
    assert paper["thrust_gain"] == pytest.approx(verdict["mesh_study"]["levels"]["coarse"]["thrust_gain"], rel=1e-5)


def test_validate_against_cfd_tabulates_the_fast_models_errors(tmp_path):
    code, out, err = run_subprocess(["validate", "--against", "cfd", "--models", "quasi-steady",
                                     "--out", tmp_path])
    assert code == 0, err
    report = (tmp_path / "report_cfd.md").read_text()
    assert report.count("| quasi-steady |") == 1 + len(ROWS)            # the rms row + one per point
    # the CFD's own rms C_T over both foils, as printed for scale
    cfd_rms = math.sqrt(sum(r[f"{f}_thrust_coefficient"] ** 2 for r in ROWS for f in reference.FOILS) / (2 * len(ROWS)))
    assert f"{cfd_rms:.3f}" in out


@pytest.mark.parametrize("args,field", [(["--against", "xfoil"], "--against"),
                                        (["--against", "cfd", "--models", "uvlm"], "--models")])
def test_bad_against_input_is_exit_2(args, field):
    code, _, err = run_subprocess(["validate", *args])
    assert code == 2 and err.strip().count("\n") == 0 and field in err
