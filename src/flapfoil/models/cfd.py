"""Viscous CFD referee: OpenFOAM's incompressible pimpleFoam around the moving, morphing foil
(flapfoil.cfd, docs/cfd.md). Needs no polar.

    T = -F_x,  F_v = F_y  (world frame, pressure + viscous, from the `forces` function object)
    moment (nose-up about the pivot) = -M_z(pivot),  Cm about c/4 as in the polar models
    P_heave = -F_v h_dot,  P_pitch = -moment theta_dot,  P_camber: pressure work of the morphing wall
"""

from __future__ import annotations

import numpy as np

from ..cfd.table import CfdTable

#: Never reads a polar (models.needs_polars, models.polar_free).
POLAR_FREE = ""
#: A deforming mesh cannot follow an instantaneous camber switch (infinite wall speed).
FINITE_CAMBER_RATE = True
#: Minutes per run: a referee for the fast models, not one of them.
REFERENCE = True
#: Its loads include the added mass (flapfoil.span).
ADDED_MASS_IN_LOADS = True


def needs_polars(options) -> bool:
    return False


def jobs(setup, motion) -> list:
    """One OpenFOAM job per case of `motion` (leading axes flattened)."""
    from ..cfd.job import Job

    options = setup.options if setup.options is not None else CfdTable()
    shape = np.shape(motion.t)
    n_t = shape[-1]
    flat = {k: np.reshape(np.broadcast_to(getattr(motion, k), shape), (-1, n_t))
            for k in ("t", "h", "theta", "delta")}
    speeds = np.broadcast_to(motion.speed, shape[:-1] + (1,)).reshape(-1)
    pick = lambda x, i: float(np.asarray(x, dtype=float).reshape(-1)[i if np.size(x) > 1 else 0])  # noqa: E731
    return [Job(family=setup.extra["family"], chord=pick(setup.chord, i), pivot=pick(setup.pivot, i),
                span=pick(setup.span, i), speed=float(speeds[i]), density=pick(setup.density, i),
                viscosity=pick(setup.viscosity, i), t=flat["t"][i], h=flat["h"][i], theta=flat["theta"][i],
                delta=flat["delta"][i], steps_per_cycle=motion.steps_per_cycle, options=options)
            for i in range(speeds.size)]


def concurrent_runs(options) -> int:
    """Runs that fit on this machine at once: its cores over the MPI ranks of one run."""
    import os

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return max(1, cores // (options or CfdTable()).processes)


def stop():
    """End the OpenFOAM runs of this process (their cases resume later)."""
    from ..cfd import solve

    solve.stop()


def quiet():
    """A context in which the runs show no progress display of their own (a sweep shows its own)."""
    from ..cfd import solve

    return solve.quiet()


def simulate(setup, motion, polars=None, progress=None):
    """History of the CFD for every case of `motion` (each one OpenFOAM run, cached)."""
    from ..cfd import solve

    return history(setup, motion, [solve.run(job, progress) for job in jobs(setup, motion)])


def history(setup, motion, runs):
    """The History of CFD loads `runs` (one `cfd.results.Forces` per case of `motion`)."""
    from ..forces import actuator_power, lift_drag
    from ..history import History

    shape = np.shape(motion.t)
    stack = lambda name: np.stack([getattr(r, name) for r in runs]).reshape(shape)  # noqa: E731
    fx, fy, moment_z = stack("fx"), stack("fy"), stack("moment_z")
    thrust, vertical, moment = -fx, fy, -moment_z
    U, h_dot, gamma = motion.speed, motion.h_dot, motion.gamma
    qcs = 0.5 * setup.density * (U**2 + h_dot**2) * setup.chord * setup.span
    lift, drag = lift_drag(thrust, vertical, gamma)
    # moment about the quarter chord: r = (1/4 - x_p) c along the chord, turned nose-up by theta
    arm = (0.25 - setup.pivot) * setup.chord
    rx, ry = arm * np.cos(motion.theta), -arm * np.sin(motion.theta)
    m_quarter = moment_z - (rx * fy - ry * fx)
    p_heave, p_pitch = actuator_power(vertical, moment, h_dot, motion.theta_dot)
    parts = {"thrust_pressure": -stack("fx_pressure"), "thrust_viscous": stack("fx_pressure") - fx,
             "vertical_pressure": stack("fy_pressure"), "vertical_viscous": fy - stack("fy_pressure")}
    extra = {"cfd": [{"steps": r.steps, "mean_step_s": r.mean_step, "wall_s": r.wall_s, "cells": r.cells}
                    for r in runs]}
    return History(t=motion.t, alpha=motion.alpha, gamma=gamma, cl=lift / qcs, cd=drag / qcs,
                   cm=m_quarter / (qcs * setup.chord), lift=lift, drag=drag, thrust=thrust, vertical=vertical,
                   moment=moment, power_heave=p_heave, power_pitch=p_pitch, power_camber=stack("power_camber"),
                   speed=motion.speed, steps_per_cycle=motion.steps_per_cycle, settle_cycles=motion.settle_cycles,
                   trust=None, parts=parts, extra=extra)
