"""LESP-modulated discrete-vortex method (LDVM; Ramesh, Gopalarathnam, Granlund, Ol & Edwards,
JFM 751, 2014) on large-angle unsteady thin-aerofoil theory (Ramesh et al., TCFD 27, 2013),
with the camber line of the section family at delta(t) (docs/ldvm.md). The march is compiled
(models.ldvm_kernel). Loads on the foil (e_n = (sin theta, cos theta), e_t = (cos theta, -sin theta)):
    F = N e_n + (F_t - S) e_t,   T = -F_x,   F_v = F_y,   S = eta_s rho pi c U^2 A_0^2 (|A_0| <= LESP_crit)
with the suction efficiency eta_s (1 inviscid; sized on the CFD's heave runs) and the viscous
drag D_f = q c s Cd_f along the inflow, Cd_f the polar's Cd at alpha = 0 (or laminar flat plate
2 * 1.328 / sqrt(Re)); P_heave = -F_v h_dot, P_pitch = -M theta_dot,
P_camber = -int dp eta_dot. The march steps at its own U dt / c (step_chords), whatever the
samples, and reaches them as the CFD's solver steps do (march_kinematics, timestep.project).
"""

from __future__ import annotations

import math
import sys
from functools import lru_cache

import numpy as np

from ..history import History
from ..kinematics import case_rows, resample_case
from .tables import LdvmTable

ADDED_MASS_IN_LOADS = True     # its pressure loads hold the added mass unsplit (flapfoil.span)
NODES = 72                     # Gauss nodes of the bound sheet (in the angle t)
FOURIER_TERMS = 40             # A_0 .. A_39
#: LESP_crit of the rule (docs/ldvm.md, docs/ldvm_lesp_rule.py), fitted once to the CFD's symmetric
#: NACA 0012 at the reference grid's three alpha_max = 25 deg points, at Re 1e3 and at Re 1e4
#: separately (the friction from the polar, XFOIL's below NeuralFoil's range; the march at its
#: step_chords 0.02): 0.15 at both (C_T rms 2.6 % and 4.8 %); outside that range the same value, warned
LESP_CRIT_FIT = 0.15
LESP_CRIT_RE_RANGE = (1e3, 1e4)
_WARNED: set = set()


POLAR_FREE = '[ldvm] friction = "flat-plate" or viscous_drag = false'


def needs_polars(options) -> bool:
    """Only the skin friction from the polar reads it."""
    o = options if options is not None else LdvmTable()
    return o.viscous_drag and o.friction == "polar"


@lru_cache(maxsize=1)
def quadrature():
    """Nodes xi_j / c, basis weights gk[k, j] = g_k(t_j) w_j (g_0 = 1 + cos t, g_n = sin t sin n t)
    and the projection proj[k, j] (A_0 = -(1/pi) int W / U dt, A_n = (2/pi) int W / U cos n t dt)."""
    z, w = np.polynomial.legendre.leggauss(NODES)
    t, w = 0.5 * np.pi * (z + 1.0), 0.5 * np.pi * w
    n = np.arange(FOURIER_TERMS)[:, None]
    gk = np.where(n == 0, 1.0 + np.cos(t), np.sin(t) * np.sin(n * t)) * w
    proj = np.where(n == 0, -1.0 / np.pi, 2.0 / np.pi * np.cos(n * t)) * w
    return 0.5 * (1.0 - np.cos(t)), gk, proj


@lru_cache(maxsize=16)
def camber_at_nodes(family):
    """(y_c, dy_c/dx, int_x^1 y_c dx) of the delta = +1 camber line at the nodes (section frame)
    and int_0^1 y_c dx."""
    from scipy.integrate import cumulative_trapezoid

    xi = quadrature()[0]
    yc, slope = (np.asarray(a, dtype=float) for a in family.camber(xi, 1.0))
    fine = np.linspace(0.0, 1.0, 20001)
    tail = cumulative_trapezoid(family.camber(fine, 1.0)[0][::-1], -fine[::-1], initial=0.0)[::-1]
    return yc, slope, np.interp(xi, fine, tail), float(tail[0])


def lesp_crit_of(options, reynolds: float) -> float:
    """The option, else LESP_CRIT_FIT (the rule of docs/ldvm.md: one value for the project's 12 %-thick
    NACA sections, whose leading-edge radius sets LESP_crit with the Reynolds number, Ramesh et al.
    2014), with one stderr line the first time Re = U c / nu lies outside LESP_CRIT_RE_RANGE."""
    if options.lesp_crit is not None:
        return options.lesp_crit
    low, high = LESP_CRIT_RE_RANGE
    if not low * (1 - 1e-9) <= reynolds <= high * (1 + 1e-9) and not _WARNED:
        _WARNED.add("re")
        print(f"warning: ldvm: Re = {reynolds:.3g} is outside the Re {low:g}-{high:g} where the LESP_crit rule "
              f"was fitted; it takes {LESP_CRIT_FIT:g} there too ([ldvm] lesp_crit sets another)", file=sys.stderr)
    return LESP_CRIT_FIT


def warmed(kin, samples):
    """The motion with its first `samples` samples marched once before t = 0, where it is periodic
    with that many samples (the samples before t = 0 are those one period later); else as it is."""
    n = kin["t"].size
    periodic = 0 < samples and 2 * samples <= n and all(
        np.allclose(kin[key][:samples], kin[key][samples:2 * samples], rtol=1e-9, atol=1e-12)
        for key in ("h", "h_dot", "theta", "theta_dot", "delta"))
    if not periodic:
        return kin
    dt = kin["t"][1] - kin["t"][0]
    return {key: np.concatenate([v[:samples] - samples * dt if key == "t" else v[:samples], v])
            for key, v in kin.items()}


def march_step(kin, options, speed, chord, pivot) -> float:
    """The march's own time step, whatever the samples: the free stream travels step_chords and
    either edge at most max_edge_step_chords through the water per step (docs/ldvm.md: the LEV shed,
    and so every load, depends on the step through the forward-Euler convection of the free
    vortices, so the step is a constant of the model, Ramesh et al.'s dt* = 0.015)."""
    from ..panel import timestep

    edge = timestep.edge_speed(kin, speed, chord, pivot)
    return min(options.step_chords * chord / speed, options.max_edge_step_chords * chord / edge)


def march_kinematics(kin, options, speed, chord, pivot, sampler=None) -> dict:
    """The kinematics at the march's steps: `sampler(dt)`, the motion sampled anew at about that
    step (kinematics.resample_case), else the samples' interpolant (panel/timestep.py) on a
    uniform step of at most dt over their span."""
    from ..panel import timestep

    dt = march_step(kin, options, speed, chord, pivot)
    exact = sampler(dt) if sampler is not None else None
    if exact is not None:
        return exact
    t = kin["t"]
    span = float(t[-1] - t[0])
    n = max(1, math.ceil(span / dt - 1e-9))
    return timestep.resample(kin, t[0] + span * np.arange(n + 1) / n)


def march_case(kin, family, options, speed, chord, pivot, density, lesp, warm=0, sampler=None):
    """Per-sample loads and state (ldvm_kernel columns) of one case, kin: 1-D arrays of the
    motion, after `warm` samples of lead-in (`warmed`); sampler(dt, lead_samples): the motion
    sampled anew (`march_kinematics`). The march is projected onto the samples as the CFD's steps
    are (timestep.project; LEV and TEV: the circulation shed per sample interval)."""
    from ..panel import timestep
    from . import ldvm_kernel as k

    n = kin["t"].size
    kin = warmed(kin, warm)
    warm = kin["t"].size - n
    fine = march_kinematics(kin, options, speed, chord, pivot,
                            None if sampler is None else (lambda dt: sampler(dt, warm)))
    times = fine["t"]
    xi, gk, proj = quadrature()
    yc, slope, ycint, area = camber_at_nodes(family)
    out = np.zeros((times.size, k.COLUMNS))
    wake = np.zeros((2 * times.size + 8, 4))
    k.march(fine["t"], fine["h"], fine["h_dot"], fine["theta"], fine["theta_dot"], fine["delta"],
            fine["delta_dot"], float(speed), float(chord), float(pivot), float(density), xi, gk, proj, yc, slope,
            ycint, float(lesp), options.core_over_chord * chord, options.far_wake_chords,
            options.lump_over_chord, options.drop_chords, area, out, wake)
    bad = ~np.isfinite(out).all(axis=1)
    if bad.any():
        raise RuntimeError(f"ldvm: the free wake diverged at t = {times[np.argmax(bad)]:.4g} s; a smaller step "
                           "([ldvm] step_chords, max_edge_step_chords) may hold it")
    samples = timestep.project(times, out, kin["t"])
    samples[:, [k.LEV, k.TEV]] *= (kin["t"][1] - kin["t"][0]) / (times[1] - times[0])
    return samples[warm:], wake[wake[:, 3] >= 0]


def simulate(setup, motion, polars) -> History:
    """History of the LDVM for every case of `motion` (leading axes looped)."""
    from ..forces import actuator_power, lift_drag, project
    from ..thin_airfoil import family_of
    from . import ldvm_kernel as k
    from .panel import _case_setup, _friction_coefficient

    options = setup.options if setup.options is not None else LdvmTable()
    family = family_of(setup, polars)
    shape = np.shape(motion.t)
    n_t = shape[-1]
    flat, speeds = case_rows(motion)
    loads = np.zeros((speeds.size, n_t, k.COLUMNS))
    lesps = np.zeros(speeds.size)
    wakes = [None] * speeds.size
    warm = min(options.warm_cycles * motion.steps_per_cycle, n_t)
    frequency = np.broadcast_to(motion.frequency, shape[:-1] + (1,)).reshape(-1)
    for i in range(speeds.size):
        one = _case_setup(setup, i)
        lesps[i] = lesp_crit_of(options, speeds[i] * one.chord / one.viscosity)

        def sampler(dt, lead, i=i):
            steps = max(1, math.ceil(1.0 / (frequency[i] * dt) - 1e-9))
            return resample_case(motion, i, steps, lead // motion.steps_per_cycle)

        loads[i], wakes[i] = march_case({key: v[i] for key, v in flat.items()}, family, options, speeds[i], one.chord,
                                        one.pivot, one.density, lesps[i], warm, sampler)
    col = lambda j: loads[..., j].reshape(shape) * setup.span  # noqa: E731
    normal, suction, chordwise, moment = col(k.NORMAL), col(k.SUCTION), col(k.CHORDWISE), col(k.MOMENT)
    if options.viscous_drag:
        suction = suction * options.suction_efficiency
    st, ct = np.sin(motion.theta), np.cos(motion.theta)
    tangential = chordwise - suction
    thrust_n, vertical_n = -normal * st, normal * ct
    thrust_s, vertical_s = suction * ct, -suction * st
    thrust_c, vertical_c = -chordwise * ct, chordwise * st
    U, h_dot, gamma = motion.speed, motion.h_dot, motion.gamma
    qcs = 0.5 * setup.density * (U**2 + h_dot**2) * setup.chord * setup.span
    if options.viscous_drag:
        cf = _friction_coefficient(options, polars, motion.delta, np.asarray(U) * setup.chord / setup.viscosity)
        thrust_v, vertical_v = project(0.0, qcs * cf, gamma)
    else:
        thrust_v = vertical_v = np.zeros(shape)
    thrust = -normal * st - tangential * ct + thrust_v
    vertical = normal * ct + tangential * st + vertical_v
    lift, drag = lift_drag(thrust, vertical, gamma)
    p_heave, p_pitch = actuator_power(vertical, moment, h_dot, motion.theta_dot)
    cl = lift / qcs
    cm = -moment / (qcs * setup.chord) + (setup.pivot - 0.25) * (normal / qcs)
    parts = {"thrust_normal": thrust_n, "thrust_suction": thrust_s, "thrust_camber": thrust_c,
             "thrust_viscous": np.broadcast_to(thrust_v, shape),
             "vertical_normal": vertical_n, "vertical_suction": vertical_s, "vertical_camber": vertical_c,
             "vertical_viscous": np.broadcast_to(vertical_v, shape)}
    reshape = lambda j: loads[..., j].reshape(shape)  # noqa: E731
    extra = {"lesp": reshape(k.A0), "lev_circulation": reshape(k.LEV), "tev_circulation": reshape(k.TEV),
             "circulation_shed": reshape(k.BOUND), "vortex_count": reshape(k.COUNT),
             "wake": wakes if speeds.size > 1 else wakes[0],
             "lesp_crit": lesps.reshape(shape[:-1]) if len(shape) > 1 else float(lesps[0])}
    return History(t=motion.t, alpha=motion.alpha, gamma=gamma, cl=cl, cd=drag / qcs, cm=cm,
                   lift=lift, drag=drag, thrust=thrust, vertical=vertical, moment=moment,
                   power_heave=p_heave, power_pitch=p_pitch, power_camber=col(k.POWER_CAMBER),
                   speed=U, steps_per_cycle=motion.steps_per_cycle, settle_cycles=motion.settle_cycles,
                   trust=None, parts=parts, extra=extra)
