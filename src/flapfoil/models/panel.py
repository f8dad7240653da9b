"""2D unsteady panel method (docs/panel.md): source/doublet panels on the instantaneous
section, Kutta condition, free (vortex-blob) or prescribed wake, unsteady Bernoulli loads,
optional rigid-lid free surface and skin-friction correction.

    F = -s sum p n L  (pressure, leading-edge suction included),  T = -F_x, F_v = F_y
    D_f = q c s C_f,  C_f = Cd_polar(alpha = 0, delta)  or  2 * 1.328 / sqrt(Re)
    M (nose-up, about the pivot) = -M_z,  P_heave = -F_v h_dot,  P_pitch = -M theta_dot
"""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..kinematics import case_rows
from ..thin_airfoil import family_of
from .tables import PanelTable

ADDED_MASS_IN_LOADS = True   # its pressure loads hold the added mass unsplit (flapfoil.span)
#: Runs with more time steps than this show a progress bar when stderr is a terminal.
PROGRESS_STEPS = 400


POLAR_FREE = '[panel] friction = "flat-plate" or viscous_correction = false'


def needs_polars(options) -> bool:
    """Only the skin friction from the polar reads it."""
    o = options if options is not None else PanelTable()
    return o.viscous_correction and o.friction == "polar"


def _friction_coefficient(options, polars, delta, reynolds):
    if options.friction == "polar" and polars is not None:
        return polars(np.zeros_like(delta), delta).cd
    return np.full_like(delta, 2 * 1.328 / np.sqrt(reynolds))


def _case_setup(setup, i):
    """Scalar setup of case i of a batch (fields scalars or (n, 1) arrays)."""
    pick = lambda x: float(np.asarray(x, dtype=float).reshape(-1)[i if np.size(x) > 1 else 0])  # noqa: E731
    return replace(setup, **{k: pick(getattr(setup, k)) for k in ("density", "viscosity", "chord", "span", "pivot")})


def simulate_one(setup, kin, family, options, speed, progress=False, save_steps=()):
    """March one case (kin: 1-D arrays of the motion) with sub-steps where the samples are
    coarser than options.max_step_chords (panel/timestep.py); solver.MarchResult at the
    samples, with `substeps` set."""
    from ..panel import solver, timestep

    chord, pivot, density = setup.chord, setup.pivot, setup.density
    wall = None
    if options.depth_over_chord is not None:
        wall = options.depth_over_chord * chord
        top = np.max(kin["h"]) + max(pivot, 1 - pivot) * chord * np.max(np.abs(np.sin(kin["theta"]))) + 0.1 * chord
        if top >= wall:
            raise InputError(f"panel.depth_over_chord: {options.depth_over_chord:g} puts the foil through the "
                             f"surface; must exceed {top / chord:.3g} for this motion")
    m = timestep.substeps(float(kin["t"][1] - kin["t"][0]), speed, chord, options.max_step_chords)
    r = solver.march(family, timestep.refine(kin, m), options.panels, chord, pivot, speed, density, wall,
                     options.wake == "free", options.core_over_chord, (None, 0.25), [m * s for s in save_steps],
                     progress, options.merge_far_wake)
    return r.every(m)


def simulate(setup, motion, polars, progress=None):
    """History of the panel method for every case of `motion` (leading axes looped)."""
    from ..forces import actuator_power, project
    from ..history import History

    options = setup.options if setup.options is not None else PanelTable()
    family = family_of(setup, polars)
    shape = np.shape(motion.t)
    n_t = shape[-1]
    flat, speeds = case_rows(motion)
    n_cases = speeds.size
    if progress is None:
        progress = sys.stderr.isatty() and n_t * n_cases > PROGRESS_STEPS
    force = np.zeros((n_cases, n_t, 2))
    moments = np.zeros((n_cases, n_t, 2))
    p_camber = np.zeros((n_cases, n_t))
    extra = {"circulation_body": np.zeros((n_cases, n_t)), "circulation_wake": np.zeros((n_cases, n_t))}
    spc = motion.steps_per_cycle
    save = list(range(n_t - spc, n_t, max(spc // 48, 1)))
    snapshots, substeps = [], []
    for i in range(n_cases):
        kin = {k: v[i] for k, v in flat.items()}
        r = simulate_one(_case_setup(setup, i), kin, family, options, float(speeds[i]), progress, save)
        force[i], moments[i], p_camber[i] = r.force, r.moments, r.power_camber
        extra["circulation_body"][i], extra["circulation_wake"][i] = r.circulation_body, r.circulation_wake
        snapshots.append(r.snapshots)
        substeps.append(r.substeps)
    extra["wake_snapshots"] = snapshots if n_cases > 1 else snapshots[0]
    extra["substeps"] = substeps if n_cases > 1 else substeps[0]
    reshape = lambda a: a.reshape(shape)  # noqa: E731
    s = setup.span
    thrust_p, vertical_p = reshape(-force[..., 0]) * s, reshape(force[..., 1]) * s
    moment = reshape(-moments[..., 0]) * s
    U, h_dot = motion.speed, motion.h_dot
    gamma, alpha = motion.gamma, motion.alpha
    q = 0.5 * setup.density * (U**2 + h_dot**2)
    qcs = q * setup.chord * s
    if options.viscous_correction:
        cf = _friction_coefficient(options, polars, motion.delta, np.asarray(U) * setup.chord / setup.viscosity)
        thrust_v, vertical_v = project(0.0, qcs * cf, gamma)
    else:
        thrust_v = vertical_v = np.zeros(shape)
    thrust, vertical = thrust_p + thrust_v, vertical_p + vertical_v
    # lift and drag: components of the force along e_L = (-sin g, -cos g), e_D = (cos g, -sin g)
    fx, fy = -thrust, vertical
    lift = -fx * np.sin(gamma) - fy * np.cos(gamma)
    drag = fx * np.cos(gamma) - fy * np.sin(gamma)
    p_heave, p_pitch = actuator_power(vertical, moment, h_dot, motion.theta_dot)
    parts = {"thrust_pressure": thrust_p, "thrust_viscous": np.broadcast_to(thrust_v, shape),
             "vertical_pressure": vertical_p, "vertical_viscous": np.broadcast_to(vertical_v, shape)}
    return History(t=motion.t, alpha=alpha, gamma=gamma, cl=lift / qcs, cd=drag / qcs,
                   cm=reshape(moments[..., 1]) * s / (qcs * setup.chord),
                   lift=lift, drag=drag, thrust=thrust, vertical=vertical, moment=moment,
                   power_heave=p_heave, power_pitch=p_pitch, power_camber=reshape(p_camber) * s,
                   speed=motion.speed, steps_per_cycle=motion.steps_per_cycle,
                   settle_cycles=motion.settle_cycles, trust=None, parts=parts, extra=extra)
