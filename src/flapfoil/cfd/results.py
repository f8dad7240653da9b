"""Reading a finished (or partly finished) OpenFOAM case back onto the History's time grid.

`forces` writes, every solver step, the force on the foil and its moment about the world
origin (postProcessing/forces/<start>/force.dat, moment.dat; one folder per restart). The
one-cell mesh's values are scaled to the foil's span; the moment is moved to the pivot,
which sits at (0, h(t)):  M_pivot = M_origin + h F_x  (z components).
Camber power (morphing foils): the pressure work of the deforming wall,
    P_camber = rho s / t_z  sum_faces p_f (n_f . v_f) A_f,
with p the sampled foil pressure (kinematic), n the outward normal and v the body-frame
velocity of the deformation, d(P)/d(delta) delta_dot (the viscous part is neglected).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

#: The wall's body-frame shape on a grid of camber commands (written with the case).
WALL = "wall.npz"


@dataclass(frozen=True)
class Forces:
    """Per-sample loads of a CFD run (N, N m about the pivot, W), on the History grid."""

    fx: np.ndarray
    fy: np.ndarray
    fx_pressure: np.ndarray
    fy_pressure: np.ndarray
    moment_z: np.ndarray
    power_camber: np.ndarray
    steps: int
    mean_step: float
    wall_s: float = float("nan")   # solver wall time of the run (NaN when read from a cluster case)
    cells: int = 0

    def save(self, path: Path):
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, **{f.name: getattr(self, f.name) for f in fields(self)})
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> "Forces":
        with np.load(path) as z:
            scalars = {"steps": int(z["steps"]), "mean_step": float(z["mean_step"]), "wall_s": float(z["wall_s"]),
                       "cells": int(z["cells"])}
            return cls(**{f.name: z[f.name] for f in fields(cls) if f.name not in scalars}, **scalars)


def _is_time(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True


def table(folder: Path, name: str) -> np.ndarray:
    """Rows (time, total x, y, z, ...) of every restart's `name`, later restarts winning."""
    starts = sorted((d for d in folder.iterdir() if (d / name).exists()), key=lambda d: float(d.name))
    if not starts:
        raise FileNotFoundError(f"no {name} under {folder}")
    pieces = []
    for i, d in enumerate(starts):
        rows = []
        for line in (d / name).read_text().splitlines():
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.replace("(", " ").replace(")", " ").split()])
        rows = np.array(rows)
        if i + 1 < len(starts):
            rows = rows[rows[:, 0] <= float(starts[i + 1].name) + 1e-12]
        pieces.append(rows)
    return np.concatenate(pieces)


def read(case: Path, meta: dict) -> Forces:
    """Forces of a case (see the module doc) resampled linearly at the History times."""
    t = np.asarray(meta["t"])
    scale = meta["span"] / meta["thickness"]
    force = table(case / "postProcessing" / "forces", "force.dat")
    moment = table(case / "postProcessing" / "forces", "moment.dat")
    end = meta["t"][1] * len(t)
    if force[-1, 0] < end * (1 - 1e-6):
        raise FileNotFoundError(f"the run reached t = {force[-1, 0]:.6g} s of {end:.6g} s")
    at = lambda table, col: averaged(t, table[:, 0], table[:, col])  # noqa: E731
    fx, fy = at(force, 1) * scale, at(force, 2) * scale     # total; columns 4, 5: pressure part
    h = np.asarray(meta["h"])
    moment_z = at(moment, 3) * scale + h * fx
    steps = len(force)
    power = camber_power(case, meta) if np.any(np.diff(meta["delta"])) else np.zeros_like(t)
    return Forces(fx=fx, fy=fy, fx_pressure=at(force, 4) * scale, fy_pressure=at(force, 5) * scale,
                  moment_z=moment_z, power_camber=power, steps=steps,
                  mean_step=float(force[-1, 0] / max(steps, 1)))


def averaged(t: np.ndarray, times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Mean of the solver's piecewise-linear series over each sample's interval t_k +- dt/2
    (clipped to the run): the samples' mean over whole cycles is the exact time average, even
    where a one-step impulse falls (the wall's acceleration at the ends of a camber ramp)."""
    half = 0.5 * (t[1] - t[0])
    times = np.concatenate([[0.0], times])
    values = np.concatenate([values[:1], values])       # the first solver value held back to t = 0
    integral = np.concatenate([[0.0], np.cumsum(np.diff(times) * 0.5 * (values[1:] + values[:-1]))])
    lo, hi = np.maximum(t - half, 0.0), t + half
    return (np.interp(hi, times, integral) - np.interp(lo, times, integral)) / (hi - lo)


def camber_power(case: Path, meta: dict) -> np.ndarray:
    """P_camber at the History times from the sampled foil pressure (zero where not sampled).
    The wall's body-frame shape against delta comes from the case's wall.npz."""
    t, h, theta, delta = (np.asarray(meta[k]) for k in ("t", "h", "theta", "delta"))
    with np.load(case / WALL) as z:
        grid, shapes = z["delta"], z["points"]
    delta_dot = np.gradient(delta, t)
    out = np.zeros_like(t)
    samples = case / "postProcessing" / "foilPressure"
    for d in samples.iterdir() if samples.exists() else ():
        if not _is_time(d.name):
            continue
        raw = next(d.glob("*.raw"), None)
        k = int(round(float(d.name) / (t[1] - t[0])))
        if raw is None or not 0 <= k < len(t) or delta_dot[k] == 0:
            continue
        data = np.loadtxt(raw, comments="#", ndmin=2)
        x, y = data[:, 0], data[:, 1] - h[k]          # undo the heave, then the nose-up turn
        c, s = np.cos(theta[k]), np.sin(theta[k])
        centres = np.stack([c * x - s * y, s * x + c * y], axis=-1)
        j = int(np.clip(np.searchsorted(grid, delta[k]) - 1, 0, len(grid) - 2))
        w = (delta[k] - grid[j]) / (grid[j + 1] - grid[j])
        poly = (1 - w) * shapes[j] + w * shapes[j + 1]
        v_nodes = (shapes[j + 1] - shapes[j]) / (grid[j + 1] - grid[j]) * delta_dot[k]
        out[k] = meta["density"] * meta["span"] * _pressure_work(poly, v_nodes, centres, data[:, 3])
    return out


def _pressure_work(poly: np.ndarray, v_nodes: np.ndarray, centres: np.ndarray, p: np.ndarray) -> float:
    """sum over wall segments of p (n . v) |segment| (per unit span), each segment's pressure the
    mean of the sampled faces nearest to its midpoint; n outward, v the mean of its nodes'."""
    seg = np.roll(poly, -1, axis=0) - poly
    mid = poly + 0.5 * seg
    v_mid = 0.5 * (v_nodes + np.roll(v_nodes, -1, axis=0))
    area2 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    normal = np.stack([seg[:, 1], -seg[:, 0]], axis=-1) * np.sign(area2)
    nearest = np.argmin(np.sum((centres[:, None, :] - mid[None, :, :]) ** 2, axis=-1), axis=1)
    count = np.bincount(nearest, minlength=len(mid))
    p_seg = np.bincount(nearest, weights=p, minlength=len(mid)) / np.maximum(count, 1)
    return float(np.sum(p_seg * np.sum(normal * v_mid, axis=-1)))
