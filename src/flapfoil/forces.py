"""Projection of section forces onto thrust / vertical, moment transfer, actuator power.

Shared by every model so that all outputs follow docs/conventions.md:
    T   = L sin(phi) - D cos(phi)
    F_v = -L cos(phi) - D sin(phi)        phi = gamma ("inflow") or theta ("pitch", paper eq. 3)
    Cm_pivot = Cm_c/4 + (x_p - 1/4)(Cl cos(alpha) + Cd sin(alpha));  M = -q c^2 s Cm_pivot
    P_heave = -F_v h_dot,  P_pitch = -M theta_dot
The `*_sc` forms take the sine and cosine of the angle (compiled kernels avoid the trig).
"""

from __future__ import annotations

import numpy as np

PROJECTIONS = ("inflow", "pitch")


def project_sc(lift, drag, sin_phi, cos_phi):
    """(thrust, vertical) from lift and drag referred to a flow at angle phi."""
    return lift * sin_phi - drag * cos_phi, -lift * cos_phi - drag * sin_phi


def project(lift, drag, angle):
    """(thrust, vertical) from lift and drag, both referred to the flow at `angle`."""
    return project_sc(lift, drag, np.sin(angle), np.cos(angle))


def lift_drag(thrust, vertical, gamma):
    """(lift, drag) referred to the inflow at gamma from (thrust, vertical): `project` inverted."""
    s, c = np.sin(gamma), np.cos(gamma)
    return thrust * s - vertical * c, -thrust * c - vertical * s


def projection_angle(projection: str, gamma, theta):
    if projection == "inflow":
        return gamma
    if projection == "pitch":
        return theta
    raise ValueError(f"unknown projection {projection!r}; allowed: {', '.join(PROJECTIONS)}")


def pivot_moment_coefficient_sc(cl, cd, cm, sin_alpha, cos_alpha, pivot):
    """Section moment coefficient about the pivot (nose-up in the section frame)."""
    return cm + (pivot - 0.25) * (cl * cos_alpha + cd * sin_alpha)


def pivot_moment_coefficient(cl, cd, cm, alpha, pivot):
    return pivot_moment_coefficient_sc(cl, cd, cm, np.sin(alpha), np.cos(alpha), pivot)


def actuator_power(vertical, moment, h_dot, theta_dot):
    """(P_heave, P_pitch) delivered by the actuators to the water."""
    return -vertical * h_dot, -moment * theta_dot

