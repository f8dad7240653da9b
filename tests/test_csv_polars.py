"""User polar files (`--polars FILE.csv`): same extension and mirror rules as the sources."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from cli_helpers import run_cli
from flapfoil.polars.neuralfoil_source import neuralfoil_polar
from flapfoil.sections import MorphingFamily

ALPHA = np.arange(-30.0, 30.5, 0.5)     # the NeuralFoil source's own angles (polars/table.py)


def write_polar_file(path, re=1e4):
    """NeuralFoil's confident points (confidence >= 0.9) of NACA 0012 (delta 0) and
    NACA 6412 (delta 1) as CSV: the same points the NeuralFoil table keeps."""
    family = MorphingFamily.from_names("NACA0012", "NACA6412")
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["delta", "alpha_deg", "cl", "cd", "cm"])
        for delta in (0.0, 1.0):
            raw = neuralfoil_polar(family.coordinates(delta), re, ALPHA)
            keep = raw.confidence >= 0.9
            for row in zip(raw.alpha_deg[keep], raw.cl[keep], raw.cd[keep], raw.cm[keep]):
                w.writerow([delta, *(repr(float(v)) for v in row)])
    return path


def test_csv_polars_reproduce_the_source_they_came_from(tmp_path, capsys, monkeypatch):
    f = write_polar_file(tmp_path / "polar.csv")
    code, out, err = run_cli(["run", "--polars", f, "--json"], capsys, monkeypatch)
    assert code == 0, err
    from_file = json.loads(out)
    code, out, _ = run_cli(["run", "--json"], capsys, monkeypatch)
    from_source = json.loads(out)
    # The same confident points through the same extension: the same answer. (Beyond the
    # confident window NeuralFoil's table blends in the source while its confidence falls
    # from 0.9 to 0.5; the file has no such points: measured differences <= 0.34 %.)
    for foil in ("symmetric", "morphing"):
        for key in ("mean_thrust_n", "mean_power_w", "peak_vertical_n"):
            assert from_file["foils"][foil][key] == pytest.approx(from_source["foils"][foil][key], rel=0.01), key
    assert abs(from_file["foils"]["symmetric"]["mean_vertical_n"]) < 1e-9


def test_csv_polars_skip_a_source_header(tmp_path):
    from flapfoil.polars import Polars
    from flapfoil.polars.csv_source import load_csv_table

    family = MorphingFamily.from_names("NACA0012", "NACA6412")
    plain = write_polar_file(tmp_path / "polar.csv")
    headed = tmp_path / "headed.csv"
    headed.write_text("# Source: a header line naming where the numbers come from\n# and a second one\n"
                      + plain.read_text())
    a = np.radians(np.linspace(-20.0, 20.0, 41))
    p, q = (Polars(load_csv_table(str(f), family), 1e4) for f in (plain, headed))
    for d in (0.0, 1.0):
        np.testing.assert_array_equal(p(a, d).cl, q(a, d).cl)


def test_csv_polars_levels_between_are_interpolated(tmp_path):
    from flapfoil.polars import Polars
    from flapfoil.polars.csv_source import load_csv_table

    f = write_polar_file(tmp_path / "polar.csv")
    p = Polars(load_csv_table(str(f), MorphingFamily.from_names("NACA0012", "NACA6412")), 1e4)
    a = np.radians(np.array([5.0]))
    mid = p(a, 0.5).cl[0]
    assert mid == pytest.approx(0.5 * (p(a, 0.0).cl[0] + p(a, 1.0).cl[0]), rel=1e-12)
    np.testing.assert_allclose(p(-a, -1.0).cl, -p(a, 1.0).cl, atol=1e-12)   # mirror identity


@pytest.mark.parametrize("content, message", [
    ("delta,alpha_deg,cl,cd\n0,0,0,0.01\n", "lacks column(s) cm"),
    ("delta,alpha_deg,cl,cd,cm\n", "has no rows"),
    ("delta,alpha_deg,cl,cd,cm\n0,zero,0,0.01,0\n", "line 2, column alpha_deg"),
    ("delta,alpha_deg,cl,cd,cm\n0,0,nan,0.01,0\n", "line 2, column cl: not finite"),
    ("# source header\n# second line\ndelta,alpha_deg,cl,cd,cm\n0,zero,0,0.01,0\n", "line 4, column alpha_deg"),
    ("delta,alpha_deg,cl,cd,cm\n-1,0,0,0.01,0\n", "column delta must lie in [0, 1]"),
    ("delta,alpha_deg,cl,cd,cm\n0,0,0,0.01,0\n0,1,0.1,0.01,0\n0,-1,-0.1,0.01,0\n", "rows at delta = 0 and delta = 1"),
])
def test_bad_polar_files_exit_2(tmp_path, capsys, monkeypatch, content, message):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    code, _, err = run_cli(["run", "--polars", f], capsys, monkeypatch)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
