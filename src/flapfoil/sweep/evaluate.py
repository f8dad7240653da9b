"""Evaluate many points of a design space for both foils: the unit of work of every
executor. Runs anywhere (in process, a worker process, a Dask worker) and never raises
for a bad point: its error message is recorded and its metrics are NaN.

A batch is a base case plus per-point values of some dotted case paths (`Points`).
Float fields of [flow], [foil] and [motion] (`fields.is_vector`) travel as (n,) arrays;
every other field (sections, schedule, model, sampling, model tables) splits the points
into groups, and each group's case is validated by pydantic once. Inside a group the
array values are range-checked against the same pydantic limits, derived in one pass
(`case.derive_batch`), split by polar (design Re and Re grid), and turned into one
MotionParameters / Setup of arrays per foil. A model with a batch `cycle_metrics`
(quasi-steady) computes a whole polar group in one compiled call; other models run
point by point with the group's polar.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, fields as dataclass_fields

import numpy as np

from .. import metrics, models
from ..case import Derived, case_from_dict, derive_batch, motion_parameters, setup_of
from ..errors import InputError
from ..runner import FOILS, case_for_model, model_options, polars_for, reynolds_grid, simulate_foil
from . import fields
from .spec import case_data

DERIVED = ("frequency_hz", "strouhal", "theta0_deg", "alpha_max_deg", "reynolds", "heave_amplitude_m")
_POLARS: dict = {}           # per-process memo: polar key -> Polars


@dataclass(frozen=True)
class Points:
    """A base case (TOML tables) and per-point values: dotted path -> (n,) array; the foils to
    run (the others' metrics stay NaN)."""

    base: dict
    values: dict
    foils: tuple[str, ...] = FOILS

    def __len__(self) -> int:
        return len(next(iter(self.values.values()))) if self.values else 1


def message(err: Exception) -> str:
    return str(err) if isinstance(err, InputError) else f"{type(err).__name__}: {err}"


def empty_result(n: int) -> dict[str, np.ndarray]:
    res = {f"{foil}.{k}": np.full(n, np.nan) for foil in FOILS for k in metrics.KEYS}
    res.update({k: np.full(n, np.nan) for k in DERIVED})
    res["thrust_gain"] = np.full(n, np.nan)
    res["error"] = np.full(n, "", dtype=object)
    return res


def _groups(points: Points, vector: set[str]):
    """(rows, {path: value}) for each distinct combination of the non-vector values."""
    other = [p for p in points.values if p not in vector]
    n = len(points)
    if not other:
        return [(np.arange(n), {})]
    keys: dict[str, int] = {}
    codes = np.array([keys.setdefault(json.dumps([points.values[p][i] for p in other], default=repr), len(keys))
                      for i in range(n)])
    out = []
    for code in range(len(keys)):
        rows = np.flatnonzero(codes == code)
        out.append((rows, {p: points.values[p][rows[0]] for p in other}))
    return out


def _template(base: dict, fixed: dict, at: dict):
    """The group's case, validated once (vector fields at the values `at` of one point), as its
    model runs it (runner.case_for_model: a finite camber rate where the model needs one)."""
    case = case_for_model(case_from_dict(case_data(base, {**fixed, **at}), "point"))
    return case, models.resolve(case.simulation.model)


def _subset(values: dict, idx) -> dict:
    return {p: v[idx] for p, v in values.items()}


def _take(d: Derived, idx) -> Derived:
    return Derived(**{f.name: getattr(d, f.name)[idx] for f in dataclass_fields(Derived)})


def _point(case, values: dict, d: Derived, i: int):
    """The case and Derived of one point (the case's vector fields set, not revalidated:
    they were range-checked)."""
    tables: dict[str, dict] = {}
    for path, v in values.items():
        table, key = path.split(".")
        tables.setdefault(table, {})[key] = float(v[i])
    point = case.model_copy(update={t: getattr(case, t).model_copy(update=kv) for t, kv in tables.items()})
    return point, Derived(**{f.name: float(getattr(d, f.name)[i]) for f in dataclass_fields(Derived)})


def _polars(case, d):
    f, s = case.foil, case.simulation
    key = (f.section, f.morph_section, s.polars, s.n_crit, tuple(reynolds_grid(case, d)), d.reynolds)
    if key not in _POLARS:
        _POLARS[key] = polars_for(case, d)
    return _POLARS[key]


def _polar_groups(case, values, d: Derived):
    """Indices of the points sharing a polar: the same design Re and, with instantaneous
    Re, the same Re span (`runner.reynolds_grid`)."""
    key = d.reynolds[:, None]
    if case.simulation.reynolds == "instantaneous":
        U = np.broadcast_to(np.asarray(values.get("flow.speed", case.flow.speed), dtype=float), d.reynolds.shape)
        key = np.column_stack([d.reynolds, np.hypot(U, 2 * np.pi * d.frequency_hz * d.heave_amplitude) / U])
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    return [np.flatnonzero(inverse.ravel() == g) for g in range(inverse.max() + 1)]


def _simulate(case, model, values, d: Derived, polars, foils=FOILS) -> dict[str, dict[str, np.ndarray]]:
    """Metrics of `foils` at the points of `values`: {foil: {metric: (n,)}}."""
    options = model_options(case, model)
    batch = model.cycle_metrics
    sim = case.simulation
    n = len(d.reynolds)
    if batch is not None:
        setup = setup_of(case, options, values)
        return {foil: batch(setup, motion_parameters(case, d, "none" if foil == "symmetric" else None, values),
                            polars, sim.steps_per_cycle, sim.cycles, sim.settle_cycles) for foil in foils}
    out = {foil: {k: np.full(n, np.nan) for k in metrics.KEYS} for foil in foils}
    for i in range(n):
        point, di = _point(case, values, d, i)
        for foil in foils:
            history = simulate_foil(point, foil, polars, model, di)
            m = metrics.cycle_metrics(history, point.flow.density, point.foil.chord, point.foil.span)
            for k, v in m.items():
                out[foil][k][i] = float(np.asarray(v).squeeze())
    return out


def _store(res, rows, group_metrics):
    for foil, m in group_metrics.items():
        for k, v in m.items():
            res[f"{foil}.{k}"][rows] = v
    res["thrust_gain"][rows] = thrust_gain(res, rows)


def thrust_gain(res, rows) -> np.ndarray:
    """Morphing over symmetric mean thrust at `rows` (NaN where the symmetric thrust is 0)."""
    sym, mor = res["symmetric.mean_thrust_n"][rows], res["morphing.mean_thrust_n"][rows]
    return np.where(sym != 0, mor / np.where(sym != 0, sym, 1.0), np.nan)


def derived_columns(d: Derived) -> dict[str, np.ndarray]:
    """Derived.as_json's DERIVED values, over points."""
    return {"frequency_hz": d.frequency_hz, "strouhal": d.strouhal, "theta0_deg": np.degrees(d.pitch_amplitude),
            "alpha_max_deg": np.degrees(d.alpha_max), "reynolds": d.reynolds, "heave_amplitude_m": d.heave_amplitude}


def _evaluate_group(res, rows, base, fixed, values, foils):
    """Fill res at `rows` for one group: range checks, the group's case, derivation,
    polars, simulation."""
    err = fields.errors(values, len(rows))
    res["error"][rows] = err
    ok = np.flatnonzero(err == "")
    if ok.size == 0:
        return
    try:
        case, model = _template(base, fixed, {p: float(v[ok[0]]) for p, v in values.items()})
        d, derr = derive_batch(case, _subset(values, ok), n=ok.size)
    except Exception as e:  # noqa: BLE001 - a bad point is recorded, never fatal
        res["error"][rows[ok]] = message(e)
        return
    res["error"][rows[ok]] = derr
    good = ok[derr == ""]
    if good.size == 0:
        return
    d, values = _take(d, derr == ""), _subset(values, good)
    for k, v in derived_columns(d).items():
        res[k][rows[good]] = v
    needed = model.needs_polars(model_options(case, model))
    for idx in _polar_groups(case, values, d):
        at = rows[good[idx]]
        di, vi = _take(d, idx), _subset(values, idx)
        try:
            polars = _polars(*_point(case, vi, di, 0)) if needed else None
        except Exception as e:  # noqa: BLE001
            res["error"][at] = message(e)
            continue
        try:
            _store(res, at, _simulate(case, model, vi, di, polars, foils))
        except Exception:  # noqa: BLE001 - rerun one by one to find the failing point(s)
            for j in range(len(idx)):
                one = slice(j, j + 1)
                try:
                    _store(res, at[one], _simulate(case, model, _subset(vi, one), _take(di, one), polars, foils))
                except Exception as e:  # noqa: BLE001
                    res["error"][at[j]] = message(e)


def evaluate(points: Points) -> dict[str, np.ndarray]:
    """Metrics of the foils (both unless `points.foils` says), derived values and error text at
    every point."""
    n = len(points)
    res = empty_result(n)
    vector = {p for p, v in points.values.items() if fields.is_vector(p) and np.asarray(v).dtype.kind in "fiu"}
    arrays = {p: np.asarray(points.values[p], dtype=float) for p in vector}
    for rows, fixed in _groups(points, vector):
        _evaluate_group(res, rows, points.base, fixed, _subset(arrays, rows), points.foils)
    return res
