"""The march's time step from the convective time c / U.

The shed wake resolves the circulation history in segments of about U dt, so the step is
bounded in chords travelled: U dt / c <= max_step (0.05 by default, the step at which the
Wagner, Theodorsen and Garrick checks of tests/test_panel.py pass). A case sampled more
coarsely (low reduced frequency: U dt / c = 2 pi / (2 k steps_per_cycle)) is marched with
m = ceil(U dt / (c max_step)) sub-steps per sample and reported at its own samples. A march on
its own step (the LDVM) reads the motion between the samples (`resample`) and reaches them by
box means (`project`); as it places each new vortex from the edge it leaves, it is also bounded
in the edges' own travel through the water: V_edge dt / c <= max_edge_step, V_edge the largest
speed of the leading or trailing edge relative to the water (`edge_speed`; heave and pitch rates
included; at k 2.6 and h0/c 0.75 it is 4.4 U, and a new vortex a third of the way to the last
one lands 0.1 c off the edge, where the two-vortex shedding solve turns singular).

Between two samples heave and pitch follow the cubic Hermite interpolant of the values and
rates (exact for cubics; for a harmonic motion the error is below (omega dt)^4 / 384 of the
amplitude), and so do their rates (its derivative). The camber command follows the same
interpolant where the schedule ramps (finite rate, delta_dot != 0 at either end) and is held
otherwise, so an instant sign switch stays instant, between the same two samples. Its end rates
are limited as Fritsch & Carlson's (1980, SIAM J. Numer. Anal. 17(2)) so that it stays between
the two samples' values: a ramp that ends, or lasts, within a sample interval would otherwise
overshoot the camber range [-1, 1] (by 1e36 for a ramp of 1e-38 s: a degenerate section).
"""

from __future__ import annotations

import math

import numpy as np

#: Default largest step, chords travelled by the free stream per step (U dt / c).
MAX_STEP_CHORDS = 0.05


def substeps(dt: float, speed: float, chord: float, max_step: float = MAX_STEP_CHORDS) -> int:
    """Sub-steps per sample so that U dt / (c m) <= max_step."""
    return max(1, math.ceil(speed * dt / (chord * max_step) * (1.0 - 1e-12)))


def edge_speed(kin: dict, speed: float, chord: float, pivot: float) -> float:
    """Largest speed of the leading or trailing edge relative to the water over the samples: the
    edge at chordwise arm a from the pivot (a = -x_p c, (1 - x_p) c) moves at
    (-U - a theta_dot sin theta, h_dot - a theta_dot cos theta)."""
    theta, rate = kin["theta"], kin["theta_dot"]
    arms = np.array([-pivot, 1.0 - pivot])[:, None] * chord
    return float(np.max(np.hypot(-speed - arms * rate * np.sin(theta), kin["h_dot"] - arms * rate * np.cos(theta))))


def _monotone(p0, p1, r0, r1, step):
    """End rates of a cubic Hermite from p0 to p1 over `step` that stays between them (Fritsch &
    Carlson): with alpha, beta = (r0, r1) step / (p1 - p0), none against the secant, none on a
    flat interval, (alpha, beta) scaled onto the circle of radius 3 where beyond it; the rates
    themselves where they already lie inside."""
    d = p1 - p0
    flat = d == 0
    a, b = (np.where(flat, 0.0, r * step / np.where(flat, 1.0, d)) for r in (r0, r1))
    radius = np.hypot(a, b)
    inside = ~flat & (a >= 0) & (b >= 0) & (radius <= 3.0)
    scale = np.minimum(1.0, 3.0 / np.where(radius > 0, radius, 1.0)) * d / step
    return (np.where(inside, r0, np.maximum(a, 0.0) * scale), np.where(inside, r1, np.maximum(b, 0.0) * scale))


def _interpolate(kin: dict, i: np.ndarray, tau: np.ndarray) -> dict:
    """Kinematics at t_i + tau (t_{i+1} - t_i), 0 <= tau <= 1, within sample interval i: heave and
    pitch on the cubic Hermite of values and rates, the camber on it (monotone end rates) where
    the schedule ramps and held at the interval's first sample otherwise (its last at tau = 1)."""
    t = kin["t"]
    step = t[i + 1] - t[i]
    h00, h10, h01, h11 = 2 * tau**3 - 3 * tau**2 + 1, tau**3 - 2 * tau**2 + tau, 3 * tau**2 - 2 * tau**3, tau**3 - tau**2
    d00, d10, d01, d11 = 6 * tau**2 - 6 * tau, 3 * tau**2 - 4 * tau + 1, 6 * tau - 6 * tau**2, 3 * tau**2 - 2 * tau
    out = {"t": t[i] + tau * step}
    for name in ("h", "theta", "delta"):
        p, r = kin[name], kin[name + "_dot"]
        p0, p1, r0, r1 = p[i], p[i + 1], r[i], r[i + 1]
        if name == "delta":
            r0, r1 = _monotone(p0, p1, r0, r1, step)
        out[name] = h00 * p0 + h10 * step * r0 + h01 * p1 + h11 * step * r1
        out[name + "_dot"] = (d00 * p0 + d01 * p1) / step + d10 * r0 + d11 * r1
    d, dd = kin["delta"], kin["delta_dot"]
    ramp = (dd[i] != 0) | (dd[i + 1] != 0)
    end = tau >= 1.0
    out["delta"] = np.where(ramp, out["delta"], np.where(end, d[i + 1], d[i]))
    out["delta_dot"] = np.where(ramp, out["delta_dot"], np.where(end, dd[i + 1], dd[i]))
    return out


def refine(kin: dict, m: int) -> dict:
    """Kinematics (1-D arrays t, h, h_dot, theta, theta_dot, delta, delta_dot) at m sub-steps
    per sample interval: (n - 1) m + 1 points, every m-th one a sample."""
    if m == 1:
        return kin
    n = kin["t"].size
    i = np.append(np.repeat(np.arange(n - 1), m), n - 2)
    tau = np.append(np.tile(np.arange(m) / m, n - 1), 1.0)
    out = _interpolate(kin, i, tau)
    out["t"][-1] = kin["t"][-1]
    return out


def resample(kin: dict, times: np.ndarray) -> dict:
    """Kinematics at any times within the samples' span (as `refine` between the samples)."""
    t = kin["t"]
    i = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 2)
    return _interpolate(kin, i, np.clip((times - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0))


def project(times: np.ndarray, values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Values (n_march, k) of a march at uniform `times` onto uniform samples t, as the CFD reports
    its solver's steps: each step holds its value over its cell (its time +- half a step), each
    sample is the mean over its own interval (+- half a sample step, within the span) of what the
    cells hold. On samples every step this is the march itself; on coarser ones its box means (an
    impulse keeps its area, the cycle means are the march's); on finer ones its steps' values."""
    dm = times[1] - times[0]
    ds = t[1] - t[0]
    start, end = times[0] - 0.5 * dm, times[-1] + 0.5 * dm
    lo, hi = np.maximum(t - 0.5 * ds, start), np.minimum(t + 0.5 * ds, end)
    first = np.floor((lo - start) / dm + 1e-9).astype(int)
    num = np.zeros((t.size,) + values.shape[1:])
    for j in range(int(math.ceil(ds / dm)) + 2):
        k = first + j
        ok = k < times.size
        cell = start + k[ok] * dm
        overlap = np.minimum(hi[ok], cell + dm) - np.maximum(lo[ok], cell)
        overlap = np.where(overlap > 1e-9 * dm, overlap, 0.0)      # below: round-off of a shared edge
        num[ok] += overlap[:, None] * values[k[ok]]
    return num / (hi - lo)[:, None]
