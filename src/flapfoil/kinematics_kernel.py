"""Compiled sampling of the prescribed motion (the equations of `kinematics`).

`motion_at` evaluates one time sample of one case; `kinematics.sample_motion` fills the
Motion arrays with it in one parallel pass, and the quasi-steady batch kernel calls it
inline, so both see the same arithmetic. Inputs are what numpy computes once: the sine
and cosine of the sample phases (shared by all cases) and per-case constants. No fast
math: every operation is the one numpy would do, in the same order, so results are
bit-identical whatever the batch layout.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from . import parallel  # noqa: F401  (threads wait passively)

TWO_PI = 2.0 * np.pi
NONE, SIGN_PITCH, SIGN_ALPHA, FINITE_RATE = 0, 1, 2, 3
CODES = {"none": NONE, "sign-pitch": SIGN_PITCH, "sign-alpha": SIGN_ALPHA, "finite-rate": FINITE_RATE}
# per-case constants, columns of the `cases` array
COLUMNS = ("speed", "frequency", "omega", "heave_amplitude", "pitch_amplitude", "cos_psi", "sin_psi",
           "pitch_bias", "width", "start", "camber_scale", "camber_bias", "smooth_ramp")
(U_, F_, OMEGA_, H0_, TH0_, CPSI_, SPSI_, BIAS_, WIDTH_, START_, SCALE_, CBIAS_, SMOOTH_) = range(len(COLUMNS))


@numba.njit(inline="always")
def _sign(x):
    """np.sign: -1, 0 or 1 (NaN stays NaN)."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0 if x == 0.0 else x


@numba.njit(inline="always")
def _ramp(u, width, smooth):
    """delta and d(delta)/d(phase) at phase u in [0, width) of a -1 -> +1 ramp.

    linear: delta = -1 + 2 u / w (constant rate: its jumps at the ends are impulses of
    acceleration); smooth: the cycloidal cam profile delta = -1 + 2 (s - sin(2 pi s) / (2 pi)),
    s = u / w, whose rate 2 (1 - cos 2 pi s) / w and acceleration 4 pi sin(2 pi s) / w^2 both
    start and end at zero (a raised cosine's acceleration would still jump at the ends, and the
    force with it)."""
    w = width if width > 0 else 1.0
    if smooth == 0.0:
        return -1.0 + 2.0 / w * u, 2.0 / w
    a = TWO_PI / w
    return -1.0 + 2.0 * (u / w - math.sin(a * u) / TWO_PI), 2.0 / w * (1.0 - math.cos(a * u))


@numba.njit(inline="always")
def motion_at(phase, sin_p, cos_p, k, schedule):
    """(h, h_dot, h_ddot, theta, theta_dot, theta_ddot, delta, delta_dot) at one sample
    of phase 2 pi f t, given within its cycle (kinematics.cycle_phases: every cycle the same
    numbers), with its sine and cosine, for the case constants k (COLUMNS)."""
    omega, h0, th0 = k[OMEGA_], k[H0_], k[TH0_]
    sin_h = sin_p * k[CPSI_] - cos_p * k[SPSI_]          # sin(phase - Psi)
    cos_h = cos_p * k[CPSI_] + sin_p * k[SPSI_]          # cos(phase - Psi)
    h = h0 * sin_h
    h_dot = h0 * omega * cos_h
    h_ddot = -omega**2 * h
    theta = th0 * sin_p + k[BIAS_]
    theta_dot = th0 * omega * cos_p
    theta_ddot = -th0 * omega**2 * sin_p
    delta_dot = 0.0
    if schedule == SIGN_PITCH:
        delta = _sign(theta)
    elif schedule == SIGN_ALPHA:
        delta = _sign(math.atan2(h_dot, k[U_]) - theta)
    elif schedule == FINITE_RATE:   # ramp -1 -> +1 over `width` rad from `start`, back half a cycle later
        width = k[WIDTH_]
        u = (phase - k[START_]) % TWO_PI
        if u < width:
            delta, delta_dot = _ramp(u, width, k[SMOOTH_])
        elif u < np.pi:
            delta = 1.0
        elif u < np.pi + width:
            delta, delta_dot = _ramp(u - np.pi, width, k[SMOOTH_])
            delta, delta_dot = -delta, -delta_dot
        else:
            delta = -1.0
        delta_dot = delta_dot * TWO_PI * k[F_]
    else:
        delta = 0.0
    scale, bias = k[SCALE_], k[CBIAS_]
    rescaled = scale != 1.0 or bias != 0.0
    if rescaled:
        delta = min(max(scale * delta + bias, -1.0), 1.0)
    if rescaled or schedule == FINITE_RATE:   # delta_dot = 0 where delta is clipped
        delta_dot = scale * delta_dot * (1.0 if abs(delta) < 1.0 else 0.0)
    return h, h_dot, h_ddot, theta, theta_dot, theta_ddot, delta, delta_dot


@numba.njit(parallel=True, cache=True)
def sample_kernel(phase, local, sin_p, cos_p, cases, schedule, out):
    """out[:, c, i] = t, h, h_dot, h_ddot, theta, theta_dot, theta_ddot, delta, delta_dot;
    t = phase / omega, the motion at the phase within the cycle, `local`."""
    for c in numba.prange(cases.shape[0]):
        k = cases[c]
        for i in range(phase.size):
            h, h_dot, h_ddot, theta, theta_dot, theta_ddot, delta, delta_dot = motion_at(
                local[i], sin_p[i], cos_p[i], k, schedule)
            out[0, c, i], out[1, c, i], out[2, c, i], out[3, c, i] = phase[i] / k[OMEGA_], h, h_dot, h_ddot
            out[4, c, i], out[5, c, i], out[6, c, i] = theta, theta_dot, theta_ddot
            out[7, c, i], out[8, c, i] = delta, delta_dot
