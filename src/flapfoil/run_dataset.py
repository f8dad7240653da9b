"""One labelled xarray.Dataset of a run: several foils' histories, motions and cycle metrics
(RunResult.to_xarray); units from the series' kinds and the metrics' names."""

from __future__ import annotations

import numpy as np

from .history import History
from .metrics import UNITS as METRIC_UNITS

UNITS = {"alpha": "deg", "gamma": "deg", "cl": "1", "cd": "1", "cm": "1", "lift": "N", "drag": "N",
         "thrust": "N", "vertical": "N", "moment": "N m", "power": "W", "trust": "1"}


def _units(name: str) -> str:
    """Units of a series by its name or its kind (parts are named KIND_PART, e.g. power_heave)."""
    return UNITS[name] if name in UNITS else UNITS[name.split("_")[0]]


def _suffix_units(key: str) -> str:
    """Units of a metric from its name's suffix (_n, _n_m, _w, _m, _s, _hz); else 1."""
    for suffix, unit in (("_n_m", "N m"), ("_n", "N"), ("_w", "W"), ("_m", "m"), ("_s", "s"), ("_hz", "Hz")):
        if key.endswith(suffix):
            return unit
    return "1"


def to_dataset(histories: dict[str, History], motions: dict, metrics: dict[str, dict[str, float]]):
    """One xarray.Dataset of several foils' histories (dims foil, time; angles in degrees),
    their motions (heave_m, pitch_deg, camber) and cycle metrics (dim foil)."""
    import xarray as xr

    foils = list(histories)
    first = histories[foils[0]]
    data = {}
    for name in first.series():
        if name == "t":
            continue
        values = np.stack([np.ravel(histories[f].series()[name]) for f in foils])
        if name in ("alpha", "gamma"):
            name, values = f"{name}_deg", np.degrees(values)
        data[name] = (("foil", "time"), values, {"units": _units(name.removesuffix("_deg"))})
    for name, key, scale, unit in (("heave_m", "h", 1.0, "m"), ("pitch_deg", "theta", 180 / np.pi, "deg"),
                                   ("camber", "delta", 1.0, "1")):
        data[name] = (("foil", "time"), np.stack([np.ravel(getattr(motions[f], key)) * scale for f in foils]),
                      {"units": unit})
    for key in dict.fromkeys(k for f in foils for k in metrics[f]):   # a key only some foils have: NaN
        data[key] = ("foil", [metrics[f].get(key, np.nan) for f in foils], {"units": METRIC_UNITS.get(key) or _suffix_units(key)})
    t = np.ravel(first.t)
    return xr.Dataset(data, coords={"foil": foils, "time": ("time", t, {"units": "s"})},
                      attrs={"steps_per_cycle": first.steps_per_cycle, "settle_cycles": first.settle_cycles})
