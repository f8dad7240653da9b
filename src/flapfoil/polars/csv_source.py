"""A polar table from a user's CSV file: columns alpha_deg, cl, cd, cm and delta
(camber command; rows for delta >= 0 at least at 0 and 1), optional re; lines starting
with '#' (a source header) are skipped.

Rows go through the same post-stall extension as the other sources (trust 1 on the
given angles); delta < 0 follows from the mirror identity; levels between the given
ones are interpolated."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import extension
from .raw import RawPolar
from .table import CAMBER_LEVELS, PolarTable, _mirror_levels

REQUIRED = ("alpha_deg", "cl", "cd", "cm", "delta")


def load_csv_table(path: str, family, field: str = "polars") -> PolarTable:
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{field}: {path!r} is neither 'neuralfoil', 'xfoil' nor a readable CSV polar file")
    try:
        with p.open(newline="") as f:
            lines = f.readlines()
        header = next((i for i, line in enumerate(lines) if not line.startswith("#")), len(lines))
        rows = list(csv.DictReader(lines[header:]))
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        raise InputError(f"{field}: cannot read {path!r} ({err})") from None
    if not rows:
        raise InputError(f"{field}: {path!r} has no rows")
    missing = [c for c in REQUIRED if c not in rows[0]]
    if missing:
        raise InputError(f"{field}: {path!r} lacks column(s) {', '.join(missing)}; needs {', '.join(REQUIRED)}")
    cols = {c: [] for c in (*REQUIRED, "re")}
    for n, row in enumerate(rows, start=header + 2):
        for c in cols:
            if c == "re" and "re" not in row:
                continue
            try:
                v = float(row[c])
            except (TypeError, ValueError):
                raise InputError(f"{field}: {path!r} line {n}, column {c}: {row[c]!r} is not a number") from None
            if not np.isfinite(v):
                raise InputError(f"{field}: {path!r} line {n}, column {c}: not finite")
            cols[c].append(v)
    data = {c: np.array(v) for c, v in cols.items()}
    if np.any(data["delta"] < 0) or np.any(data["delta"] > 1):
        raise InputError(f"{field}: {path!r} column delta must lie in [0, 1] (negative follows by mirror)")
    res = np.unique(data["re"]) if data["re"].size else np.array([np.nan])
    given = np.unique(data["delta"])
    if given[0] != 0 or given[-1] != 1:
        raise InputError(f"{field}: {path!r} needs rows at delta = 0 and delta = 1")
    alpha = np.linspace(-180.0, 180.0, 1441)
    levels = np.linspace(0.0, 1.0, CAMBER_LEVELS)
    table = np.empty((res.size, given.size, alpha.size, 4))
    for i, re in enumerate(res):
        for j, d in enumerate(given):
            sel = (data["delta"] == d) & ((data["re"] == re) if data["re"].size else True)
            if sel.sum() < 3:
                raise InputError(f"{field}: {path!r} needs at least 3 angles at delta={d:g}, re={re:g}")
            order = np.argsort(data["alpha_deg"][sel])
            a = data["alpha_deg"][sel][order]
            raw = RawPolar(a, data["cl"][sel][order], data["cd"][sel][order], data["cm"][sel][order], np.ones(a.size))
            try:
                table[i, j] = np.stack(extension.extend(raw, alpha), axis=-1)
            except ValueError as err:
                raise InputError(f"{field}: {path!r} at delta={d:g}: {err}") from None
    values = np.empty((res.size, levels.size, alpha.size, 4))
    for li, level in enumerate(levels):
        j = min(int(np.searchsorted(given, level, side="right")) - 1, given.size - 2)
        w = (level - given[j]) / (given[j + 1] - given[j])
        values[:, li] = (1 - w) * table[:, j] + w * table[:, j + 1]
    re_grid = res if np.all(np.isfinite(res)) else np.array([1.0])
    return PolarTable(alpha, np.linspace(-1, 1, 2 * CAMBER_LEVELS - 1), re_grid,
                      _mirror_levels(values), f"csv:{p.name}", family.key)
