"""Quasi-steady model (paper eq. 3): steady polar of the instantaneous section at the
instantaneous angle of attack, dynamic pressure from the relative flow |(h_dot, U)|.

    [L, D] = 1/2 rho |V_rel|^2 c s [Cl(alpha, delta), Cd(alpha, delta)]
    M      = -1/2 rho |V_rel|^2 c^2 s Cm_pivot(alpha, delta)

Valid for slow motions (reduced frequency k = pi f c / U << 1); no added mass, no wake.
`_loads` is the model at one sample (compiled, using the shared polar lookup and the
projection/moment/power functions of `forces`). Two parallel kernels (numba, over cases)
call it: `simulate` fills a History from a sampled Motion, `cycle_metrics` goes from the
motion parameters straight to the cycle metrics (kinematics inline, no per-sample
arrays; the sums are numpy's pairwise summation, so both paths agree bit for bit).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .. import forces, kinematics, metrics
from ..history import History
from ..kinematics_kernel import CODES, U_, motion_at
from ..polars.interp import levels, lookup

_project = numba.njit(forces.project_sc)
_pivot_cm = numba.njit(forces.pivot_moment_coefficient_sc)
_power = numba.njit(forces.actuator_power)
OUTPUTS = ("gamma", "alpha", "cl", "cd", "cm", "trust", "lift", "drag", "thrust", "vertical",
           "moment", "power_heave", "power_pitch", "q")
SETUP = ("density", "viscosity", "chord", "span", "pivot")                # per-case values of the Setup
MEANS = ("thrust", "vertical", "power_heave", "power_pitch", "power", "abs_power")   # summed by `cycle_metrics`


@numba.njit(inline="always")
def _loads(U, hd, th, td, dl, rho, nu, chord, span, pivot, use_pitch,
           stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd):
    """The OUTPUTS at one sample: speed U, heave rate hd, pitch th and its rate td, camber dl
    (Re from |V_rel| when the table has Re levels, log_re not None)."""
    v2 = U * U + hd * hd
    v = math.sqrt(v2)
    sg, cg = hd / v, U / v            # sin, cos of gamma without trig
    st, ct = math.sin(th), math.cos(th)
    gamma = math.atan2(hd, U)
    alpha = gamma - th
    sa, ca = sg * ct - cg * st, cg * ct + sg * st
    lre = 0.0 if log_re is None else math.log(chord * v / nu)
    cl, cd, cm, trust = lookup(stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd, alpha, dl, lre)
    q = 0.5 * rho * v2
    lift, drag = q * chord * span * cl, q * chord * span * cd
    thrust, vertical = _project(lift, drag, st, ct) if use_pitch else _project(lift, drag, sg, cg)
    moment = -q * chord**2 * span * _pivot_cm(cl, cd, cm, sa, ca, pivot)
    p_heave, p_pitch = _power(vertical, moment, hd, td)
    return gamma, alpha, cl, cd, cm, trust, lift, drag, thrust, vertical, moment, p_heave, p_pitch, q


@numba.njit(parallel=True, cache=True)
def _kernel(U, h_dot, theta, theta_dot, delta, rho, nu, chord, span, pivot, use_pitch,
            stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd, out):
    n_cases, n_t = h_dot.shape
    for c in numba.prange(n_cases):
        for i in range(n_t):
            r = _loads(U[c], h_dot[c, i], theta[c, i], theta_dot[c, i], delta[c, i], rho[c], nu[c], chord[c],
                       span[c], pivot[c], use_pitch, stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd)
            out[0, c, i], out[1, c, i], out[2, c, i], out[3, c, i], out[4, c, i] = r[0], r[1], r[2], r[3], r[4]
            out[5, c, i], out[6, c, i], out[7, c, i], out[8, c, i], out[9, c, i] = r[5], r[6], r[7], r[8], r[9]
            out[10, c, i], out[11, c, i], out[12, c, i], out[13, c, i] = r[10], r[11], r[12], r[13]


@numba.njit
def _block_sum(a, lo, n):
    """numpy's sum of a[lo:lo + n] for n <= 128: eight accumulators, then the rest."""
    if n < 8:
        s = 0.0
        for i in range(lo, lo + n):
            s += a[i]
        return s
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    while i < n - n % 8:
        j = lo + i
        r0, r1, r2, r3 = r0 + a[j], r1 + a[j + 1], r2 + a[j + 2], r3 + a[j + 3]
        r4, r5, r6, r7 = r4 + a[j + 4], r5 + a[j + 5], r6 + a[j + 6], r7 + a[j + 7]
        i += 8
    s = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for j in range(lo + i, lo + n):
        s += a[j]
    return s


@numba.njit(inline="always")
def _half(n):
    half = n // 2
    return half - half % 8


@numba.njit
def _pairwise_sum(a, n, frames):
    """sum(a[:n]) exactly as numpy adds a contiguous row: halves (multiples of 8) down to
    blocks of at most 128, left + right. The recursion runs on an explicit stack
    (frames: (64, 4) scratch of lo, n, stage, left sum): numba cannot cache a caller of
    a recursive function."""
    if n <= 128:
        return _block_sum(a, 0, n)
    top = 0
    frames[0, 0], frames[0, 1], frames[0, 2] = 0.0, n, 0.0
    while True:
        lo, k = int(frames[top, 0]), int(frames[top, 1])
        if k > 128:                       # first visit of a node: descend into its left half
            frames[top, 2] = 1.0
            top += 1
            frames[top, 0], frames[top, 1], frames[top, 2] = lo, _half(k), 0.0
            continue
        s = _block_sum(a, lo, k)          # a leaf: hand its sum up
        top -= 1
        while top >= 0 and frames[top, 2] == 2.0:
            s = frames[top, 3] + s
            top -= 1
        if top < 0:
            return s
        frames[top, 2], frames[top, 3] = 2.0, s   # left half done: now the right half
        lo, k = int(frames[top, 0]), int(frames[top, 1])
        top += 1
        frames[top, 0], frames[top, 1], frames[top, 2] = lo + _half(k), k - _half(k), 0.0


@numba.njit(inline="always")
def _peak(m, x):
    """max(m, x) that keeps a NaN (as np.max does)."""
    return x if (x > m or x != x) else m


@numba.njit(parallel=True, cache=True)
def _metrics_kernel(phase, sin_p, cos_p, first, cases, schedule, rho, nu, chord, span, pivot, use_pitch,
                    stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd, out):
    """out[:, c] = means of MEANS, peak |vertical|, peak thrust, fraction outside the
    confident polar, over samples first..n-1 (the measured cycles; `phase` within its cycle,
    kinematics.cycle_phases) of case c."""
    n = phase.size
    m = n - first
    for c in numba.prange(cases.shape[0]):
        k = cases[c]
        buf, frames = np.empty((len(MEANS), m)), np.empty((64, 4))
        peak_vertical, peak_thrust, outside = -np.inf, -np.inf, 0.0
        for i in range(first, n):
            _, hd, _, th, td, _, dl, _ = motion_at(phase[i], sin_p[i], cos_p[i], k, schedule)
            r = _loads(k[U_], hd, th, td, dl, rho[c], nu[c], chord[c], span[c], pivot[c], use_pitch,
                       stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd)
            trust, thrust, vertical, p_heave, p_pitch = r[5], r[8], r[9], r[11], r[12]
            j = i - first
            buf[0, j], buf[1, j], buf[2, j], buf[3, j] = thrust, vertical, p_heave, p_pitch
            buf[4, j] = p_heave + p_pitch + 0.0          # History.power: heave + pitch + camber (0)
            buf[5, j] = abs(buf[4, j])
            peak_vertical, peak_thrust = _peak(peak_vertical, abs(vertical)), _peak(peak_thrust, thrust)
            if trust < 0.999:
                outside += 1.0
        for q in range(len(MEANS)):
            out[q, c] = _pairwise_sum(buf[q], m, frames) / m
        out[len(MEANS), c], out[len(MEANS) + 1, c], out[len(MEANS) + 2, c] = peak_vertical, peak_thrust, outside / m


def _check(setup):
    if setup.projection not in forces.PROJECTIONS:
        raise ValueError(f"unknown projection {setup.projection!r}; allowed: {', '.join(forces.PROJECTIONS)}")


def _flat(x, lead) -> np.ndarray:
    """A per-case value (scalar, or an array of shape (..., 1) over the case axes) as (n_cases,)."""
    return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), lead + (1,)).reshape(-1))


def _per_case(setup, lead, polars) -> tuple:
    """Kernel arguments after the motion: setup values as (n_cases,) arrays, the flags and
    the polar table."""
    stack, log_re = polars.tables(setup.instantaneous_reynolds)
    return (*(_flat(getattr(setup, k), lead) for k in SETUP),
            setup.projection == "pitch", stack, levels(log_re), *polars.grid)


def section_loads(setup, motion, polars) -> dict[str, np.ndarray]:
    """All per-sample quantities of the quasi-steady model by name (see OUTPUTS)."""
    _check(setup)
    shape = np.broadcast_shapes(motion.h_dot.shape, motion.theta.shape, motion.delta.shape)
    lead, n_t = shape[:-1], shape[-1]
    n_cases = int(np.prod(lead, dtype=int))
    samples = lambda x: np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float).reshape(n_cases, n_t)  # noqa: E731
    out = np.empty((len(OUTPUTS), n_cases, n_t))
    _kernel(_flat(motion.speed, lead), samples(motion.h_dot), samples(motion.theta), samples(motion.theta_dot),
            samples(motion.delta), *_per_case(setup, lead, polars), out)
    return {name: out[k].reshape(shape) for k, name in enumerate(OUTPUTS)}


def simulate(setup, motion, polars) -> History:
    s = section_loads(setup, motion, polars)
    return History(t=motion.t, alpha=s["alpha"], gamma=s["gamma"], cl=s["cl"], cd=s["cd"], cm=s["cm"],
                   lift=s["lift"], drag=s["drag"], thrust=s["thrust"], vertical=s["vertical"],
                   moment=s["moment"], power_heave=s["power_heave"], power_pitch=s["power_pitch"],
                   power_camber=np.zeros_like(s["thrust"]), speed=motion.speed,
                   steps_per_cycle=motion.steps_per_cycle, settle_cycles=motion.settle_cycles,
                   trust=s["trust"])


def cycle_metrics(setup, params: kinematics.MotionParameters, polars, steps_per_cycle: int, cycles: int,
                  settle_cycles: int = 0) -> dict[str, np.ndarray]:
    """metrics.cycle_metrics(simulate(setup, sample_motion(params, ...), polars), ...) in one
    compiled pass without sampling the motion or storing a History (the settling cycles
    are skipped: the model has no memory). Arrays over the cases of `params`."""
    _check(setup)
    n = steps_per_cycle * (settle_cycles + cycles)
    phase, sin, cos = kinematics.cycle_phases(steps_per_cycle, n)
    constants, lead = kinematics.motion_constants(params)
    cases = np.broadcast_shapes(lead, *(np.shape(getattr(setup, k))[:-1] for k in SETUP))
    constants = np.ascontiguousarray(np.broadcast_to(constants.reshape(lead + (-1,)), cases + constants.shape[-1:])
                                     .reshape(-1, constants.shape[-1]))
    out = np.empty((len(MEANS) + 3, constants.shape[0]))
    _metrics_kernel(phase, sin, cos, steps_per_cycle * settle_cycles, constants, CODES[params.schedule],
                    *_per_case(setup, cases, polars), out)
    means = dict(zip(MEANS + ("peak_vertical", "peak_thrust", "outside"), (x.reshape(cases) for x in out)))
    means["power_camber"] = np.zeros(cases)
    density, chord, span = (_flat(getattr(setup, k), cases).reshape(cases) for k in ("density", "chord", "span"))
    return metrics.from_means(means, constants[:, U_].reshape(cases), density, chord, span)
