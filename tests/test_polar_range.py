"""A case outside a polar source's Reynolds range is bad input (exit 2, saying what to use
instead), and a model that needs no polar never builds one (models.needs_polars)."""

from __future__ import annotations

import numpy as np
import pytest

from cli_helpers import json_of, run_cli
from flapfoil import models
from flapfoil.case import case_from_dict
from flapfoil.errors import InputError
from flapfoil.polars.table import RE_RANGE, check_reynolds
from flapfoil.runner import model_options, run_case

COARSE = {"simulation": {"steps_per_cycle": 64, "cycles": 1, "settle_cycles": 1}}
RE_1100 = {"flow": {"speed": 1.0, "viscosity": 9.09e-5}}      # U c / nu = 1100, c = 0.1 m
RE_50 = {"flow": {"speed": 0.1, "viscosity": 2.0e-4}}          # below every source


def _write(tmp_path, data) -> str:
    lines = []
    for table, values in data.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"' for k, v in values.items()]
    path = tmp_path / "case.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_run_outside_neuralfoil_range_is_exit_2(tmp_path, capsys, monkeypatch):
    code, out, err = run_cli(["run", _write(tmp_path, RE_1100)], capsys, monkeypatch)
    assert code == 2 and out == "" and err.count("\n") == 1
    for part in ("simulation.polars", "Re = 1100", "neuralfoil", "Re 3e3 to 1e9", "xfoil (Re 1e2 to 1e9)",
                 "CSV polar file", "theodorsen with [theodorsen] viscous_drag = false", "panel with [panel]"):
        assert part in err, (part, err)


def test_the_advice_works_xfoil_at_re_1100(tmp_path, capsys, monkeypatch):
    """XFOIL converges at Re = 1100 (laminar): the run the message suggests gives a propulsor."""
    code, out, _ = run_cli(["run", _write(tmp_path, {**RE_1100, **COARSE}), "--polars", "xfoil", "--json"],
                           capsys, monkeypatch)
    assert code == 0
    doc = json_of(out)
    assert doc["derived"]["reynolds"] == pytest.approx(1100, rel=1e-3)
    assert doc["foils"]["symmetric"]["mean_thrust_n"] > 0


def test_below_every_source_only_polar_free_models_run():
    case = case_from_dict({**RE_50, **COARSE})
    with pytest.raises(InputError) as err:
        run_case(case)
    assert "Re = 50 " in str(err.value) and "xfoil" not in str(err.value).split("; use ")[1]
    # Models that need no polar with these options run (they would fail if they built one).
    inviscid = case_from_dict({**RE_50, **COARSE, "theodorsen": {"viscous_drag": False}})
    r = run_case(inviscid, "theodorsen")
    assert r.metrics["symmetric"]["mean_thrust_n"] > 0
    flat = case_from_dict({**RE_50, **COARSE, "panel": {"friction": "flat-plate", "panels": 40}})
    assert np.isfinite(run_case(flat, "panel").metrics["morphing"]["mean_thrust_n"])


def test_needs_polars_is_the_registry_s_decision():
    case = case_from_dict({})
    needs = {name: models.needs_polars(name, model_options(case, name)) for name in models.MODELS}
    # defaults: every model reads the polar (drag, friction) but the CFD, which never does
    assert {name for name, needed in needs.items() if not needed} == {"cfd"}
    assert not models.needs_polars("theodorsen", case_from_dict({"theodorsen": {"viscous_drag": False}}).table("theodorsen"))
    assert not models.needs_polars("panel", case_from_dict({"panel": {"viscous_correction": False}}).table("panel"))
    assert not models.needs_polars("ldvm", case_from_dict({"ldvm": {"viscous_drag": False}}).table("ldvm"))
    assert {h.split(" with ")[0] for h in models.polar_free()} == {"theodorsen", "panel", "ldvm", "cfd"}


def test_polar_command_outside_range(capsys, monkeypatch):
    code, _, err = run_cli(["polar", "NACA0012", "--re", "1100", "--json"], capsys, monkeypatch)
    assert code == 2 and "Re = 1100" in err and "xfoil" in err


@pytest.mark.parametrize("source", sorted(RE_RANGE))
def test_range_edges(source):
    lo, hi = RE_RANGE[source]
    check_reynolds(source, [lo, hi])
    for re in (lo * 0.99, hi * 1.01):
        with pytest.raises(InputError, match=f"outside the {source} polar source's range"):
            check_reynolds(source, [re])


@pytest.mark.parametrize("name", ["NACA0012", "NACA6412"])
def test_neuralfoil_range_is_where_it_is_confident(name):
    """The declared NeuralFoil range: confident (>= 0.9) points on both sides of alpha = 0 at
    its edges, 3e3 and 1e9; none at 1e3 (measured max confidence 0.46 and 0.34)."""
    from flapfoil.polars.neuralfoil_source import neuralfoil_polar
    from flapfoil.sections import parse_naca4

    a = np.arange(-10.0, 10.5, 0.5)
    xy = parse_naca4(name).coordinates()
    for re in RE_RANGE["neuralfoil"]:
        c = neuralfoil_polar(xy, re, a).confidence
        assert np.any(c[a > 0] >= 0.9) and np.any(c[a < 0] >= 0.9)
    assert np.all(neuralfoil_polar(xy, 1e3, a).confidence < 0.9)
