"""The command line: DESIGN.md's contract, bad input handling, output files."""

from __future__ import annotations

import json
import tomllib

import pytest

from cli_helpers import run_cli, run_subprocess

METRIC_KEYS = {"mean_thrust_n", "mean_vertical_n", "peak_vertical_n", "thrust_coefficient", "mean_power_w", "efficiency"}


def test_run_json_contract_on_defaults():
    code, out, err = run_subprocess(["run", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert {"case", "derived", "foils", "thrust_gain"} <= set(doc)
    assert {"frequency_hz", "theta0_deg", "alpha_max_deg", "reynolds"} <= set(doc["derived"])
    assert set(doc["foils"]) == {"symmetric", "morphing"}
    for m in doc["foils"].values():
        assert METRIC_KEYS <= set(m)
    d = doc["derived"]
    assert d["frequency_hz"] == pytest.approx(0.2)
    assert d["alpha_max_deg"] == pytest.approx(33.3, abs=0.05)
    assert d["reynolds"] == pytest.approx(1e4)
    assert 1.3 < doc["thrust_gain"] < 1.55
    sym = doc["foils"]["symmetric"]
    assert abs(sym["mean_vertical_n"]) < 0.01 * sym["peak_vertical_n"]
    assert doc["case"]["flow"]["speed"] == 0.1


def test_run_table_and_outputs(tmp_path, capsys, monkeypatch):
    code, out, err = run_cli(["run", "--out", tmp_path / "o"], capsys, monkeypatch)
    assert code == 0, err
    assert "thrust gain" in out
    names = {p.name for p in (tmp_path / "o").iterdir()}
    assert {"history_symmetric.csv", "history_morphing.csv", "result.json", "kinematics.png",
            "forces.png", "foil_forces.png"} <= names
    header = (tmp_path / "o" / "history_morphing.csv").read_text().splitlines()[0].split(",")
    assert {"t", "alpha_deg", "gamma_deg", "thrust", "vertical", "moment", "power_heave", "power_pitch"} <= set(header)


def test_case_file_subset_and_model_override(tmp_path, capsys, monkeypatch):
    f = tmp_path / "c.toml"
    f.write_text('[motion]\nalpha_max_deg = 20.0\n[simulation]\nprojection = "pitch"\n')
    code, out, err = run_cli(["run", f, "--json"], capsys, monkeypatch)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["derived"]["alpha_max_deg"] == pytest.approx(20.0, abs=1e-6)
    assert doc["case"]["simulation"]["projection"] == "pitch"


@pytest.mark.parametrize("content, field", [
    ("[motion]\nstrouhal = -0.3\n", "motion.strouhal"),
    ("[motion]\nstrouhal = 0.3\nfrequency_hz = 0.2\n", "strouhal or frequency_hz"),
    ("[motion]\nalpha_max_deg = 80.0\n", "motion.alpha_max_deg"),
    ("[foil]\nchord = 0.0\n", "foil.chord"),
    ("[foil]\nsection = \"NACA 00x2\"\n", "foil.section"),
    ("[flow]\nspeed = nan\n", "flow.speed"),
    ("[flow]\nspeed = inf\n", "flow.speed"),
    ("[flow]\nbogus = 1\n", "flow.bogus"),
    ("[simulation]\nmodel = \"lattice-boltzmann\"\n", "simulation.model"),
    ("[simulation]\npolars = \"nosuchfile.csv\"\n", "simulation.polars"),
    ("not = [toml", "not valid TOML"),
])
def test_bad_input_exit_2_one_line_no_files(tmp_path, capsys, monkeypatch, content, field):
    f = tmp_path / "bad.toml"
    f.write_text(content)
    out_dir = tmp_path / "out"
    code, out, err = run_cli(["run", f, "--out", out_dir], capsys, monkeypatch)
    assert code == 2
    assert field in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out_dir.exists() or not any(out_dir.iterdir())


def test_missing_case_file(capsys, monkeypatch, tmp_path):
    code, _, err = run_cli(["run", tmp_path / "nope.toml"], capsys, monkeypatch)
    assert code == 2 and "not found" in err


def test_case_defaults_prints_valid_complete_toml(capsys, monkeypatch):
    code, out, _ = run_cli(["case", "--defaults"], capsys, monkeypatch)
    assert code == 0
    data = tomllib.loads(out)
    assert data["motion"]["strouhal"] == 0.3 and data["simulation"]["steps_per_cycle"] == 256


def test_polar_json_contract(capsys, monkeypatch, tmp_path):
    code, out, err = run_cli(["polar", "NACA6412", "--re", "1e4", "--alpha", "-30:30:1", "--json",
                              "--out", tmp_path], capsys, monkeypatch)
    assert code == 0, err
    doc = json.loads(out)
    assert {"section", "re", "source", "alpha_deg", "cl", "cd", "cm", "converged"} <= set(doc)
    assert len(doc["alpha_deg"]) == 61 == len(doc["cl"]) == len(doc["converged"])
    assert doc["source"] == "neuralfoil" and doc["re"] == 1e4
    assert all(doc["converged"][25:36])          # attached range from the source itself
    assert not doc["converged"][0]               # -30 deg: beyond NeuralFoil's confident range
    assert (tmp_path / "polar.png").exists() and (tmp_path / "polar.csv").exists()


@pytest.mark.parametrize("args, field", [
    (["polar", "NACA64-012"], "SECTION"),
    (["polar", "NACA0012", "--alpha", "5:1:1"], "--alpha"),
    (["polar", "NACA0012", "--alpha", "a:b"], "--alpha"),
    (["polar", "NACA0012", "--re", "-5"], "--re"),
    (["polar", "NACA0012", "--source", "cfd"], "--source"),
])
def test_polar_bad_input(capsys, monkeypatch, args, field):
    code, _, err = run_cli(args, capsys, monkeypatch)
    assert code == 2 and field in err and len(err.strip().splitlines()) == 1
