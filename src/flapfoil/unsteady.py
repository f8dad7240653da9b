"""Unsteady thin-plate aerodynamics that the models and the finite-span correction share:
Theodorsen's lift deficiency C(k) and the non-circulatory (added-mass) loads.

Non-circulatory loads (Theodorsen 1935; Leishman 2006, eq. 8.129-8.130), with b = c/2,
a = 2 x_p - 1 and the chord-normal components of the motion, exact for the normal added
mass pi rho b^2 of a flat plate at any theta:
    N_nc = -pi rho b^2 s [A + a b theta_ddot - U theta_dot cos(theta)]        along n = (sin theta, cos theta)
    M_nc = -pi rho b^2 s [a b A + b (1/2 - a) U theta_dot cos(theta) + b^2 (1/8 + a^2) theta_ddot]
    A    = h_ddot cos(theta) - h_dot theta_dot sin(theta)     (normal acceleration of the pivot)
(world frame, M nose-up about the pivot; the chordwise Kirchhoff coupling is neglected).
"""

from __future__ import annotations

import numpy as np


def theodorsen_function(k):
    """C(k) = H1^(2)(k) / (H1^(2)(k) + i H0^(2)(k)), k = omega b / U (Theodorsen 1935)."""
    from scipy import special   # heavy import, only when used

    k = np.asarray(k, dtype=float)
    h1, h0 = special.hankel2(1, k), special.hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def non_circulatory(motion, density, chord, span, pivot, linear: bool = False):
    """(thrust, vertical, moment) of the added-mass loads; `linear` uses cos(theta) = 1,
    sin(theta) = theta and A = h_ddot (Theodorsen's small-amplitude form)."""
    b, a = 0.5 * chord, 2.0 * pivot - 1.0
    U, th = motion.speed, motion.theta
    cos, sin = (np.ones_like(th), th) if linear else (np.cos(th), np.sin(th))
    A = motion.h_ddot * cos - (0.0 if linear else motion.h_dot * motion.theta_dot * sin)
    m = np.pi * density * b**2 * span
    normal = -m * (A + a * b * motion.theta_ddot - U * motion.theta_dot * cos)
    moment = -m * (a * b * A + b * (0.5 - a) * U * motion.theta_dot * cos
                   + b**2 * (0.125 + a**2) * motion.theta_ddot)
    return -normal * sin, normal * cos, moment
