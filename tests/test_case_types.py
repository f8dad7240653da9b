"""Case values take TOML's own types (case_table.CaseTable, strict): a boolean must be a
boolean, an integer an integer, a string a string, in every table the case knows (its own
and every model's and tool's, extensions.TABLES); a float field takes an integer. The CLI
reports a wrong type on one line naming the field, exit 2; the Python API raises the same
InputError, and numpy scalars count as the Python values of their type."""

from __future__ import annotations

import json

import numpy as np
import pytest
from pydantic import BaseModel

import flapfoil as ff
from cli_helpers import run_cli
from flapfoil.case import Case
from flapfoil.extensions import TABLES


def _fields(prefix: str, model: type[BaseModel]):
    """(dotted path, annotation) of every field of a table, nested tables included."""
    for name, info in model.model_fields.items():
        kind = info.annotation
        if isinstance(kind, type) and issubclass(kind, BaseModel):
            yield from _fields(f"{prefix}.{name}", kind)
        else:
            yield f"{prefix}.{name}", kind


TABLE_MODELS = {name: Case.model_fields[name].annotation for name in ("flow", "foil", "motion", "simulation")}
FIELDS = [f for name, model in {**TABLE_MODELS, **TABLES}.items() for f in _fields(name, model)]
BOOLS = [p for p, kind in FIELDS if kind is bool]
INTS = [p for p, kind in FIELDS if kind is int]
STRINGS = [p for p, kind in FIELDS if kind is str]


def _nested(path: str, value) -> dict:
    """{"a": {"b": {"c": value}}} for "a.b.c"."""
    *tables, key = path.split(".")
    data = node = {}
    for t in tables:
        node = node.setdefault(t, {})
    node[key] = value
    return data


def test_every_kind_of_field_is_covered():
    """The lists below are read from the tables, so a new table's fields are checked too."""
    assert {"cfd.keep_case", "theodorsen.viscous_drag", "panel.merge_far_wake"} <= set(BOOLS)
    assert {"simulation.cycles", "simulation.steps_per_cycle", "panel.panels", "cfd.processes"} <= set(INTS)
    assert {"foil.section", "simulation.model"} <= set(STRINGS)


@pytest.mark.parametrize("path", BOOLS)
@pytest.mark.parametrize("value", ["yes", "true", 1, 0])
def test_a_boolean_must_be_a_boolean(path, value):
    with pytest.raises(ff.InputError, match=rf"^case: {path}: Input should be a valid boolean \(got {value!r}\)$"):
        Case.from_dict(_nested(path, value))


@pytest.mark.parametrize("path", INTS)
@pytest.mark.parametrize("value", [3.5, 4.0, "4", True])
def test_an_integer_must_be_an_integer(path, value):
    """4.0 too: TOML has an integer type, and 4.0 is a float in it."""
    with pytest.raises(ff.InputError, match=rf"^case: {path}: Input should be a valid integer \(got {value!r}\)$"):
        Case.from_dict(_nested(path, value))


@pytest.mark.parametrize("path", STRINGS)
def test_a_string_must_be_a_string(path):
    with pytest.raises(ff.InputError, match=rf"^case: {path}: Input should be a valid string \(got 12\)$"):
        Case.from_dict(_nested(path, 12))


@pytest.mark.parametrize("path, value", [("flow.speed", "0.1"), ("motion.strouhal", True), ("panel.core_over_chord", "0.1")])
def test_a_number_must_be_a_number(path, value):
    with pytest.raises(ff.InputError, match=rf"^case: {path}: Input should be a valid number"):
        Case.from_dict(_nested(path, value))


def test_a_float_field_takes_an_integer_and_values_of_the_right_type_pass():
    case = Case.from_dict({"flow": {"speed": 1}, "motion": {"phase_deg": 90}, "cfd": {"keep_case": True},
                           "simulation": {"cycles": 2}, "panel": {"panels": 80}})
    assert isinstance(case.flow.speed, float) and case.flow.speed == 1.0 and case.motion.phase_deg == 90.0
    assert case.table("cfd").keep_case is True and case.table("panel").panels == 80 and case.simulation.cycles == 2


def test_numpy_scalars_are_judged_by_their_type():
    """Sweeps and scripts hand numpy scalars: np.int64 is an integer, np.float64 a float."""
    case = Case.from_dict({"simulation": {"cycles": np.int64(2)}, "motion": {"strouhal": np.float64(0.4)},
                           "cfd": {"keep_case": np.bool_(True)}})
    assert case.simulation.cycles == 2 and type(case.simulation.cycles) is int and case.motion.strouhal == 0.4
    assert case.table("cfd").keep_case is True
    moved = Case.paper().replace(**{"motion.strouhal": np.arange(0.2, 0.5, 0.1)[1], "simulation.cycles": np.int64(4)})
    assert moved.motion.strouhal == pytest.approx(0.3) and moved.simulation.cycles == 4
    with pytest.raises(ff.InputError, match=r"simulation.cycles: Input should be a valid integer \(got 4.0\)"):
        Case.from_dict({"simulation": {"cycles": np.float64(4.0)}})


def test_replace_is_as_strict_as_a_case_file():
    with pytest.raises(ff.InputError, match=r"^case: cfd.keep_case: Input should be a valid boolean \(got 'yes'\)$"):
        Case.paper().replace(**{"cfd.keep_case": "yes"})
    with pytest.raises(ff.InputError, match=r"^case: simulation.steps_per_cycle: Input should be a valid integer"):
        Case.paper().replace(**{"simulation.steps_per_cycle": 128.0})


def test_a_sweep_range_over_an_integer_field_gives_integers():
    from flapfoil.sweep.spec import spec_from_dict

    spec = spec_from_dict({"axes": {"simulation.steps_per_cycle": {"start": 32, "stop": 64, "num": 3}}})
    assert spec.axes[0].values == (32, 48, 64) and all(type(v) is int for v in spec.axes[0].values)
    with pytest.raises(ff.InputError, match=r"axes.simulation.cycles = 1.5: simulation.cycles: Input should be a "
                                            r"valid integer"):
        spec_from_dict({"axes": {"simulation.cycles": {"start": 1, "stop": 2, "num": 3}}})


@pytest.mark.parametrize("content, message", [
    ('[cfd]\nkeep_case = "yes"\n', "cfd.keep_case: Input should be a valid boolean (got 'yes')"),
    ("[theodorsen]\nviscous_drag = 1\n", "theodorsen.viscous_drag: Input should be a valid boolean (got 1)"),
    ("[simulation]\ncycles = 3.5\n", "simulation.cycles: Input should be a valid integer (got 3.5)"),
    ("[simulation]\ncycles = 3.0\n", "simulation.cycles: Input should be a valid integer (got 3.0)"),
    ('[simulation]\ncycles = "3"\n', "simulation.cycles: Input should be a valid integer (got '3')"),
    ("[panel]\npanels = 80.0\n", "panel.panels: Input should be a valid integer (got 80.0)"),
    ('[servos.heave]\nmass_kg = "0.1"\n', "servos.heave.mass_kg: Input should be a valid number (got '0.1')"),
    ("[foil]\nsection = 12\n", "foil.section: Input should be a valid string (got 12)"),
])
def test_cli_reports_a_wrong_type_on_one_line_exit_2(tmp_path, capsys, monkeypatch, content, message):
    f = tmp_path / "typo.toml"
    f.write_text(content)
    code, out, err = run_cli(["run", f, "--json"], capsys, monkeypatch)
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [f"error: {f}: {message}"]


def test_cli_runs_the_same_case_with_the_right_types(tmp_path, capsys, monkeypatch):
    f = tmp_path / "ok.toml"
    f.write_text("[cfd]\nkeep_case = true\n[simulation]\ncycles = 1\nsettle_cycles = 0\nsteps_per_cycle = 32\n"
                 "[flow]\nspeed = 1\n")
    code, out, err = run_cli(["run", f, "--json", "--model", "quasi-steady+added-mass"], capsys, monkeypatch)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["case"]["flow"]["speed"] == 1.0 and doc["case"]["simulation"]["cycles"] == 1


def test_a_number_or_a_table_and_lists_of_integers_for_floats():
    """waves.rao is a number or a table; TOML integers in a list of floats are floats."""
    assert Case.from_dict({"waves": {"rao": 1}}).table("waves").rao == 1.0
    rao = Case.from_dict({"waves": {"rao": {"frequency_hz": [0.1, 1], "amplitude": [1, 1]}}}).table("waves").rao
    assert rao.amplitude == [1.0, 1.0]
    with pytest.raises(ff.InputError, match=r"waves.rao"):
        Case.from_dict({"waves": {"rao": "1"}})
