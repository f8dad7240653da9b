"""Prescribed motion: heave, pitch and camber schedules (paper eq. 1-2).

    h(t)     = h0 sin(2 pi f t - Psi)
    theta(t) = theta0 sin(2 pi f t) + theta_bias
    delta(t) = schedule(theta, alpha, phase)        (camber command in [-1, 1])
               finite-rate ramps over w: smooth (cycloidal, default) -1 + 2 (s - sin(2 pi s) / 2 pi),
               s = u / w, or linear -1 + 2 s
    gamma    = atan(h_dot / U),  alpha = gamma - theta

Every function broadcasts over leading "case" axes, so a batch of motions is one call.
Time is sampled on whole cycles with `steps_per_cycle` points per cycle (endpoint
excluded), so a plain mean over whole cycles is the exact periodic average.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SCHEDULES = ("sign-pitch", "sign-alpha", "finite-rate", "none")
RAMPS = {"linear": 0.0, "smooth": 1.0}   # finite-rate ramp shape -> kinematics_kernel's smooth_ramp column
TWO_PI = 2.0 * np.pi


def frequency_from_strouhal(speed, strouhal, heave_amplitude):
    """f = U St / (2 h0)  (St based on the peak-to-peak heave 2 h0)."""
    return np.asarray(speed) * strouhal / (2.0 * np.asarray(heave_amplitude))


def strouhal_from_frequency(speed, frequency, heave_amplitude):
    """St = 2 f h0 / U; NaN (not applicable) for pure pitch, h0 = 0."""
    h0 = np.asarray(heave_amplitude, dtype=float)
    return np.where(h0 > 0, 2.0 * np.asarray(frequency) * h0 / np.asarray(speed), np.nan)


def angle_of_attack(phase, speed, frequency, heave_amplitude, pitch_amplitude, heave_phase):
    """alpha(phase) = atan(h_dot / U) - theta for the sinusoidal motion (radians)."""
    omega = TWO_PI * frequency
    h_dot = heave_amplitude * omega * np.cos(phase - heave_phase)
    return np.arctan2(h_dot, speed) - pitch_amplitude * np.sin(phase)


def _alpha_max(theta0, speed, frequency, h0, psi, samples=360):
    """max |alpha| over a cycle, for one case or an array of cases: periodic sampling, then
    two parabolic refinements (step dphi, then dphi / 1000) of every local peak within
    0.05 rad of the highest (two peaks of nearly equal height occur where alpha_max(theta0)
    is least)."""
    scalar = all(np.ndim(x) == 0 for x in (theta0, speed, frequency, h0, psi))
    th, U, f, h, ps = (x.reshape(-1, 1) for x in np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (theta0, speed, frequency, h0, psi))))
    dphi = TWO_PI / samples
    sin, cos = np.sin(dphi * np.arange(samples)), np.cos(dphi * np.arange(samples))
    h_dot = np.cos(ps) * cos                           # h0 omega cos(phase - Psi), one trig table
    h_dot += np.sin(ps) * sin
    h_dot *= h * (TWO_PI * f)
    a = np.arctan2(h_dot, U)
    a -= th * sin
    a = np.abs(a, out=a)
    ring = np.concatenate((a[:, -1:], a, a[:, :1]), axis=1)
    top = a.max(axis=1)
    rows, cols = np.nonzero((a >= ring[:, :-2]) & (a >= ring[:, 2:]) & (a > top[:, None] - 0.05))
    th, U, f, h, ps = (x[rows] for x in (th, U, f, h, ps))          # one row per peak
    p = dphi * cols[:, None]
    for step in (dphi, dphi * 1e-3):
        lo, mid, hi = np.abs(angle_of_attack(p + np.array([-step, 0.0, step]), U, f, h, th, ps)).T
        curv = lo - 2 * mid + hi
        p = p + np.where(curv < 0, 0.5 * step * (lo - hi) / np.where(curv < 0, curv, -1.0), 0.0)[:, None]
    np.maximum.at(top, rows, np.abs(angle_of_attack(p, U, f, h, th, ps))[:, 0])
    return float(top[0]) if scalar else top


def alpha_max_from_pitch(theta0, speed, frequency, h0, psi):
    """Peak |alpha| over the cycle for a given pitch amplitude theta0 (radians); arrays of
    cases give an array."""
    return _alpha_max(theta0, speed, frequency, h0, psi)


def alpha_max_range(speed, frequency, h0, psi):
    """(lowest, highest, theta0 at lowest) alpha_max reachable with theta0 >= 0.

    alpha_max(theta0) falls from gamma_max at theta0 = 0 to a minimum; the input
    alpha_max must lie on that decreasing branch (Anderson et al. 1998 convention)."""
    from scipy import optimize

    gamma_max = np.arctan(TWO_PI * frequency * h0 / speed)
    res = optimize.minimize_scalar(
        lambda th: _alpha_max(th, speed, frequency, h0, psi),
        bounds=(0.0, 2.0 * gamma_max), method="bounded", options={"xatol": 1e-9})
    return float(res.fun), float(gamma_max), float(res.x)


def pitch_from_alpha_max(alpha_max, speed, frequency, h0, psi):
    """theta0 giving the requested alpha_max: root of alpha_max(theta0) - target on the
    decreasing branch; pure pitch (h0 = 0): theta0 = alpha_max. Raises ValueError (with the
    reachable range) when out of reach."""
    from scipy import optimize

    gamma_max = float(np.arctan(TWO_PI * frequency * h0 / speed))
    if gamma_max == 0.0:
        return float(alpha_max)
    if abs(alpha_max - gamma_max) <= 1e-12 * max(1.0, gamma_max):
        return 0.0   # pure heave reaches alpha_max = gamma_max (no root search at round-off level)
    excess = lambda th: _alpha_max(th, speed, frequency, h0, psi) - alpha_max  # noqa: E731
    if 0.0 < alpha_max <= gamma_max and excess(gamma_max) < 0:
        # single crossing in [0, gamma_max]: no need to locate the minimum first
        return optimize.brentq(excess, 0.0, gamma_max, xtol=1e-12)
    lowest, highest, theta_at_lowest = alpha_max_range(speed, frequency, h0, psi)
    if not lowest <= alpha_max <= highest:
        raise ValueError(
            f"{np.degrees(alpha_max):.4g} deg is not reachable with this heave; "
            f"allowed range is [{np.degrees(lowest):.4g}, {np.degrees(highest):.4g}] deg")
    if alpha_max >= highest:
        return 0.0
    return optimize.brentq(excess, 0.0, theta_at_lowest, xtol=1e-12)


@dataclass(frozen=True)
class MotionParameters:
    """Inputs of the prescribed motion; each field a scalar or an array of cases."""

    speed: np.ndarray            # U, m/s
    frequency: np.ndarray        # f, Hz
    heave_amplitude: np.ndarray  # h0, m
    pitch_amplitude: np.ndarray  # theta0, rad
    heave_phase: np.ndarray      # Psi, rad (heave lags pitch)
    schedule: str = "sign-pitch"
    transition_time: np.ndarray | float = 0.0   # finite-rate: s for delta to go -1 -> +1
    switch_phase: np.ndarray | float | None = None  # finite-rate: start phase of that ramp, rad
    pitch_bias: np.ndarray | float = 0.0        # theta offset, rad
    camber_scale: np.ndarray | float = 1.0      # |delta| reached by the schedule
    camber_bias: np.ndarray | float = 0.0       # constant added to delta (clipped to [-1, 1])
    camber_ramp: str = "smooth"                 # finite-rate: ramp shape, "smooth" | "linear"


@dataclass(frozen=True)
class Motion:
    """Sampled motion, arrays of shape (..., n_t); SI units, radians."""

    t: np.ndarray
    phase: np.ndarray
    speed: np.ndarray
    frequency: np.ndarray
    h: np.ndarray
    h_dot: np.ndarray
    h_ddot: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    theta_ddot: np.ndarray
    delta: np.ndarray
    delta_dot: np.ndarray
    steps_per_cycle: int
    settle_cycles: int
    #: the cases' motion_constants rows and the schedule, where sample_motion made it (resample_case)
    constants: np.ndarray | None = None
    schedule: str | None = None

    @property
    def gamma(self) -> np.ndarray:
        """Inflow angle gamma = atan(h_dot / U)."""
        return np.arctan2(self.h_dot, self.speed)

    @property
    def alpha(self) -> np.ndarray:
        """Angle of attack alpha = gamma - theta."""
        return self.gamma - self.theta


#: the motion a marching model steps through, per case
MARCH_FIELDS = ("t", "h", "h_dot", "theta", "theta_dot", "delta", "delta_dot")


def case_rows(motion: Motion) -> tuple[dict, np.ndarray]:
    """The marching fields of `motion` as (n_cases, n_t) rows, and each case's speed (n_cases,)."""
    shape = np.shape(motion.t)
    flat = {key: np.reshape(getattr(motion, key), (-1, shape[-1])) for key in MARCH_FIELDS}
    return flat, np.broadcast_to(motion.speed, shape[:-1] + (1,)).reshape(-1)


def _column(x):
    """Scalar or (n,) array -> array broadcastable against (..., n_t)."""
    return np.asarray(x, dtype=float)[..., None]


def cycle_phases(steps_per_cycle: int, n: int):
    """Phase within its cycle, in [0, 2 pi), of n samples, `steps_per_cycle` per cycle, with
    its sine and cosine (one table shared by all cases of a batch). Every cycle gets the same
    numbers, so the samples are exactly periodic (the camber ramps too: the phase of a later
    cycle, 2 pi k + local, carries the round-off of 2 pi k, which at a ramp end lands a sample
    on either side of it); sine and cosine have exact zeros at multiples of pi/2 (not +-1e-16),
    so the samples are mirror-symmetric (sign(theta) = 0 at each crossing)."""
    local = TWO_PI * (np.arange(n) % steps_per_cycle) / steps_per_cycle
    sin, cos = np.sin(local), np.cos(local)
    sin[np.abs(sin) < 1e-12] = 0.0
    cos[np.abs(cos) < 1e-12] = 0.0
    return local, sin, cos


def phases(steps_per_cycle: int, n: int):
    """Phase 2 pi f t of n samples (counting the cycles: t = phase / omega), with the sine and
    cosine of `cycle_phases`."""
    _, sin, cos = cycle_phases(steps_per_cycle, n)
    return TWO_PI * np.arange(n) / steps_per_cycle, sin, cos


def motion_constants(p: MotionParameters) -> tuple[np.ndarray, tuple]:
    """Per-case constants of the compiled motion (kinematics_kernel.COLUMNS) as an
    (n_cases, 13) array, and the cases' shape (the broadcast of the fields' shapes)."""
    if p.schedule not in SCHEDULES:
        raise ValueError(f"unknown camber schedule {p.schedule!r}; allowed: {', '.join(SCHEDULES)}")
    if p.camber_ramp not in RAMPS:
        raise ValueError(f"unknown camber ramp {p.camber_ramp!r}; allowed: {', '.join(RAMPS)}")
    f = np.asarray(p.frequency, dtype=float)
    psi = np.asarray(p.heave_phase, dtype=float)
    width = TWO_PI * f * np.asarray(p.transition_time, dtype=float)
    start = -0.5 * width if p.switch_phase is None else p.switch_phase
    cols = [p.speed, f, TWO_PI * f, p.heave_amplitude, p.pitch_amplitude, np.cos(psi), np.sin(psi),
            p.pitch_bias, width, start, p.camber_scale, p.camber_bias, RAMPS[p.camber_ramp]]
    cols = [np.asarray(c, dtype=float) for c in cols]
    lead = np.broadcast_shapes(*(c.shape for c in cols))
    return np.stack([np.broadcast_to(c, lead).ravel() for c in cols], axis=-1), lead


#: the compiled sampler's output rows (kinematics_kernel.sample_kernel)
SAMPLED_FIELDS = ("t", "h", "h_dot", "h_ddot", "theta", "theta_dot", "theta_ddot", "delta", "delta_dot")


def _sampled(cases: np.ndarray, schedule: str, steps_per_cycle: int, n: int) -> dict:
    """SAMPLED_FIELDS, (n_cases, n) each, of n samples at steps_per_cycle of the motion_constants
    rows `cases` (compiled, one parallel pass: kinematics_kernel.sample_kernel)."""
    from .kinematics_kernel import CODES, sample_kernel

    local, sin, cos = cycle_phases(steps_per_cycle, n)
    out = np.empty((len(SAMPLED_FIELDS), len(cases), n))
    sample_kernel(TWO_PI * np.arange(n) / steps_per_cycle, local, sin, cos, cases, CODES[schedule], out)
    return dict(zip(SAMPLED_FIELDS, out))


def sample_motion(p: MotionParameters, steps_per_cycle: int, cycles: int,
                  settle_cycles: int = 0) -> Motion:
    """Sample `settle_cycles + cycles` whole cycles of the motion described by `p`."""
    n = steps_per_cycle * (settle_cycles + cycles)
    cases, lead = motion_constants(p)
    shape = lead + (n,)
    fields = {key: x.reshape(shape) for key, x in _sampled(cases, p.schedule, steps_per_cycle, n).items()}
    phase = TWO_PI * np.arange(n) / steps_per_cycle
    return Motion(**fields, phase=np.broadcast_to(phase, shape), speed=_column(p.speed),
                  frequency=_column(p.frequency), steps_per_cycle=steps_per_cycle, settle_cycles=settle_cycles,
                  constants=cases, schedule=p.schedule)


def resample_case(motion: Motion, case: int, steps_per_cycle: int, lead_cycles: int = 0) -> dict | None:
    """MARCH_FIELDS of the flattened case `case` sampled anew (the motion itself, not an
    interpolant of its samples) at steps_per_cycle, over lead_cycles before t = 0 and the motion's
    own cycles; None where the motion carries no constants or its samples are no longer theirs
    (changed after sampling, as by the lifting line's induced heave)."""
    shape = np.shape(motion.t)
    n_t = shape[-1]
    if motion.constants is None or n_t % motion.steps_per_cycle or len(motion.constants) != np.prod(shape[:-1]):
        return None
    row = motion.constants[case:case + 1]
    flat, _ = case_rows(motion)
    own = _sampled(row, motion.schedule, motion.steps_per_cycle, n_t)
    if not all(np.array_equal(own[key][0], flat[key][case]) for key in MARCH_FIELDS):
        return None
    cycles = n_t // motion.steps_per_cycle + lead_cycles
    new = {key: x[0] for key, x in _sampled(row, motion.schedule, steps_per_cycle, steps_per_cycle * cycles).items()}
    period = (own["t"][0, 1] - own["t"][0, 0]) * motion.steps_per_cycle
    new["t"] = new["t"] - lead_cycles * period
    return {key: new[key] for key in MARCH_FIELDS}
