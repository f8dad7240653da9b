"""`flapfoil validate`: report content, experiments with sources, failures reported."""

from __future__ import annotations

import math
import subprocess
import sys


from flapfoil.validation import experiments as validation, theory


def test_experiments_carry_their_source():
    rows = validation.load_experiments()
    assert rows
    for r in rows:
        assert r["source"] and r["reference"] and r["location"] and r["note"]
        assert r["kind"] in ("point", "peak")
        assert (r["strouhal"] is None) == (r["kind"] == "peak")
        assert r["thrust_coefficient"] is not None or r["efficiency"] is not None


def test_garrick_point_is_inviscid_theory():
    # Garrick's efficiency of a propulsive heave + pitch lies in (0, 1) and thrust grows with St.
    ct = [theory.garrick_point(validation.case_at(st, 15.0))[0] for st in (0.2, 0.3, 0.4)]
    eta = theory.garrick_point(validation.case_at(0.3, 15.0))[1]
    assert ct[0] < ct[1] < ct[2] and 0.0 < eta < 1.0


def test_failing_model_is_reported_not_skipped():
    sweep = validation.sweep_model("no-such-model", steps_per_cycle=16)
    assert sweep.error and "no-such-model" in sweep.error
    text = validation.report({"no-such-model": sweep}, theory.sweep_garrick(), [], {}, "v.png")
    assert "## Model failures" in text and "no-such-model" in text


def test_cli_writes_report(tmp_path):
    out = tmp_path / "val"
    subprocess.run([sys.executable, "-m", "flapfoil", "validate", "--out", str(out),
                    "--models", "quasi-steady,theodorsen", "--steps", "32"], check=True, capture_output=True)
    text = (out / "report.md").read_text()
    assert (out / "validation.png").stat().st_size > 10_000
    for name in ("quasi-steady", "theodorsen", "Garrick", "Anderson et al. 1998", "Read et al. 2003"):
        assert name in text
    row = next(line for line in text.splitlines() if line.startswith("| theodorsen |"))
    assert math.isfinite(float(row.split("|")[2]))


def test_cli_rejects_unknown_model(tmp_path):
    r = subprocess.run([sys.executable, "-m", "flapfoil", "validate", "--out", str(tmp_path), "--models", "nope"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--models" in r.stderr
