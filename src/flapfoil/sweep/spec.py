"""Sweep definition: a base case, axes over dotted case paths, grid or Latin-hypercube
sampling, and the points they produce.

    [sweep]  sampling = "grid" | "latin-hypercube", samples, seed, chunk_size
    [base]   case tables ([base.motion] ...), any subset
    [axes]   "table.key" = [v1, v2, ...]  or  {start, stop, num}

A grid has prod(len(axis)) points in C order (last axis fastest). A Latin hypercube
(scipy.stats.qmc.LatinHypercube) draws `samples` points: a `{start, stop}` axis is
sampled continuously, a list axis by index (value k for u in [k/n, (k+1)/n)).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..case import case_from_dict, field_type, read_toml
from ..errors import InputError, reject_unknown
from . import fields

SAMPLINGS = ("grid", "latin-hypercube")
SWEEP_KEYS = {"sampling", "samples", "seed", "chunk_size"}
FORMAT_VERSION = 2          # 2: one values array per checkpoint chunk


@dataclass(frozen=True)
class Axis:
    path: str                 # dotted case path, e.g. "motion.strouhal"
    values: tuple             # list axis values (grid and LHS), or the range's grid values
    bounds: tuple | None      # (start, stop) of a range axis, else None

    @property
    def table(self) -> str:
        return self.path.split(".")[0]

    @property
    def key(self) -> str:
        return self.path.split(".")[1]

    @property
    def numeric(self) -> bool:
        """A float field of [flow], [foil] or [motion] with numbers only: carried as floats."""
        return fields.is_vector(self.path) and all(_is_number(v) for v in self.values)

    def array(self) -> np.ndarray:
        """The values as floats (numeric axes) or Python objects."""
        return np.asarray(self.values, dtype=float if self.numeric else object)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


@dataclass(frozen=True)
class SweepSpec:
    base: dict
    axes: tuple[Axis, ...]
    sampling: str = "grid"
    samples: int = 0
    seed: int = 0
    chunk_size: int = 256

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape (one entry per axis) or (samples,) for a Latin hypercube."""
        if self.sampling == "grid":
            return tuple(len(a.values) for a in self.axes)
        return (self.samples,)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def definition(self) -> dict:
        """Everything that determines the result (hashed for resume)."""
        return {"version": FORMAT_VERSION, "base": self.base, "sampling": self.sampling,
                "samples": self.samples, "seed": self.seed, "chunk_size": self.chunk_size,
                "axes": {a.path: {"values": list(a.values), "bounds": a.bounds} for a in self.axes}}

    def digest(self) -> str:
        text = json.dumps(self.definition(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    def point_values(self) -> dict[str, np.ndarray]:
        """Value of each axis at every point (flat, C order for a grid): float arrays for
        numeric axes, object arrays otherwise."""
        if self.sampling == "grid":
            idx = np.indices(self.shape).reshape(len(self.axes), -1)
            return {a.path: a.array()[i] for a, i in zip(self.axes, idx)}
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(self.axes), seed=self.seed).random(self.samples)
        out = {}
        for a, col in zip(self.axes, u.T):
            if a.bounds is not None:
                out[a.path] = a.bounds[0] + col * (a.bounds[1] - a.bounds[0])
            else:
                k = np.minimum((col * len(a.values)).astype(int), len(a.values) - 1)
                out[a.path] = a.array()[k]
        return out

    def chunks(self) -> list[np.ndarray]:
        """Flat point indices of each chunk."""
        return [np.arange(s, min(s + self.chunk_size, self.size)) for s in range(0, self.size, self.chunk_size)]


def case_data(base: dict, overrides: dict) -> dict:
    """The base case tables with dotted-path overrides applied (a new dict; the tables
    are copied, their values shared)."""
    data = {table: dict(keys) for table, keys in base.items()}
    for path, value in overrides.items():
        table, key = path.split(".")
        data.setdefault(table, {})[key] = value.item() if isinstance(value, np.generic) else value
    return data


def _axis(path: str, raw, source: str) -> Axis:
    field = f"{source}: axes.{path}"
    parts = path.split(".")
    if len(parts) != 2 or not all(parts):
        raise InputError(f"{field}: axis name must be a dotted case path TABLE.KEY, e.g. motion.strouhal")
    if isinstance(raw, list):
        if not raw:
            raise InputError(f"{field}: empty list; give at least one value")
        return Axis(path, tuple(raw), None)
    if isinstance(raw, dict):
        unknown = set(raw) - {"start", "stop", "num"}
        if unknown or not {"start", "stop"} <= set(raw):
            raise InputError(f"{field}: a range is {{start, stop, num}} (got keys {sorted(raw)})")
        try:
            start, stop, num = float(raw["start"]), float(raw["stop"]), int(raw.get("num", 2))
        except (TypeError, ValueError):
            raise InputError(f"{field}: start and stop must be numbers, num an integer") from None
        if not (np.isfinite(start) and np.isfinite(stop)) or num < 1 or num > 1_000_000:
            raise InputError(f"{field}: need finite start/stop and 1 <= num <= 1000000")
        values = tuple(float(v) for v in np.linspace(start, stop, num))
        if field_type(path) is int:   # an integer field takes integers only (case_table)
            values = tuple(int(v) if v.is_integer() else v for v in values)
        return Axis(path, values, (start, stop))
    raise InputError(f"{field}: must be a list of values or {{start, stop, num}}")


def _check_values(base: dict, axis: Axis, source: str):
    """Every value of an axis must be valid for its case field: numeric axes against the
    field's range (vectorised), others through pydantic, one distinct value at a time."""
    if axis.numeric:
        bad = np.flatnonzero(fields.outside(axis.path, axis.array()))
        if bad.size:
            raise InputError(f"{source}: axes.{fields.out_of_range(axis.path, axis.values[bad[0]])}")
        return
    seen = []
    for v in axis.values:
        if v not in seen:
            seen.append(v)
            case_from_dict(case_data(base, {axis.path: v}), f"{source}: axes.{axis.path} = {v!r}")


def spec_from_dict(data: dict, source: str = "sweep") -> SweepSpec:
    """Validate the sweep: its structure, the base case, every axis value against its
    case field (exit 2 naming the axis and the value), and the base with the first value
    of every axis together. Per-point physics (e.g. an unreachable alpha_max) is checked
    when the points run, and recorded."""
    reject_unknown(data, {"sweep", "base", "axes"}, source)
    sweep = data.get("sweep", {})
    reject_unknown(sweep, SWEEP_KEYS, source, "sweep")
    sampling = sweep.get("sampling", "grid")
    if sampling not in SAMPLINGS:
        raise InputError(f"{source}: sweep.sampling: {sampling!r}; allowed: {', '.join(SAMPLINGS)}")
    samples, seed, chunk = sweep.get("samples", 0), sweep.get("seed", 0), sweep.get("chunk_size", 256)
    for name, v, lo in (("samples", samples, 1 if sampling != "grid" else 0), ("seed", seed, 0),
                        ("chunk_size", chunk, 1)):
        if not isinstance(v, int) or isinstance(v, bool) or v < lo or v > 100_000_000:
            raise InputError(f"{source}: sweep.{name}: must be an integer in [{lo}, 100000000] (got {v!r})")
    base = data.get("base", {})
    if not isinstance(base, dict) or not all(isinstance(t, dict) for t in base.values()):
        raise InputError(f"{source}: base: must hold case tables, e.g. [base.motion]")
    axes_raw = data.get("axes", {})
    if not axes_raw:
        raise InputError(f"{source}: axes: give at least one axis, e.g. \"motion.strouhal\" = [0.2, 0.3]")
    axes = tuple(_axis(p, v, source) for p, v in axes_raw.items())
    case_from_dict(base, f"{source}: base")
    for a in axes:
        _check_values(base, a, source)
    case_from_dict(case_data(base, {a.path: a.values[0] for a in axes}), f"{source}: axes")  # pairs, tables
    spec = SweepSpec(base=base, axes=axes, sampling=sampling, samples=samples, seed=seed, chunk_size=chunk)
    if spec.size > 100_000_000:
        raise InputError(f"{source}: axes: {spec.size} points; allowed at most 100000000")
    return spec


def load_spec(path: str | Path) -> SweepSpec:
    return spec_from_dict(read_toml(path, "sweep file"), str(path))
