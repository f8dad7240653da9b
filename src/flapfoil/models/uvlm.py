"""3D unsteady vortex-lattice reference: PteraSoftware's UVLM behind the model contract
(docs/finite_span.md; optional extra `pip install 'flapfoil[3d]'`).

The case's rectangular wing (chord c, span s) is meshed on the section's mean camber line
(PteraSoftware's `Airfoil` from flapfoil's own coordinates), heaves h = h0 sin(w t - Psi)
and pitches theta = theta0 sin(w t) + bias about the pivot, in a prescribed (or free) wake,
inviscid. `[foil] root = "wall"` mirrors the wing about its root: it runs as a free wing
of span 2 s and keeps half its loads. Loads come back in wind axes (x upstream, z down):
    T = F_x,   F_v = -F_z,   M_pivot = M_y + h F_x - x_p c F_z     (nose-up, about the pivot)
computed on the UVLM's own time grid ([uvlm] steps_per_cycle) and interpolated onto the
motion's samples; powers follow from the motion's exact rates (forces.actuator_power).
Camber cannot change during a PteraSoftware run, so a morphing foil runs once per camber it
holds (each half stroke's) and each sample takes the loads of the run whose camber has the
sign of delta there: the wake shed before a switch carries the other half stroke's camber
in reality but the held one here (docs/finite_span.md measures the difference in 2D).
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

from ..errors import InputError
from ..forces import actuator_power, lift_drag
from ..history import History
from ..thin_airfoil import family_of
from .tables import UvlmTable

THREE_DIMENSIONAL = True   # span_effects never applies (flapfoil.span)
#: relative error allowed between the motion's samples and the sine PteraSoftware rebuilds
SINE_TOLERANCE = 1e-9


def _ptera():
    try:
        os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
        import pterasoftware
    except ImportError:
        raise InputError("simulation.model: 'uvlm' needs PteraSoftware; install it with "
                         "pip install 'flapfoil[3d]'") from None
    return pterasoftware


def sine_of(x, t, frequency):
    """(amplitude, phase_deg, mean) with x = mean + amplitude sin(2 pi f t + phase) exactly,
    or an InputError (PteraSoftware's oscillations are sines)."""
    w = 2 * math.pi * frequency
    design = np.stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)], axis=1)
    (a, b, mean), *_ = np.linalg.lstsq(design, x, rcond=None)
    if np.max(np.abs(design @ [a, b, mean] - x)) > SINE_TOLERANCE * max(np.max(np.abs(x)), 1e-12):
        raise InputError("simulation.model: 'uvlm' needs sinusoidal heave and pitch")
    amplitude = math.hypot(a, b)
    if amplitude <= SINE_TOLERANCE * max(abs(mean), 1e-12):
        return 0.0, 0.0, float(mean)
    phase = math.degrees(math.atan2(b, a))
    return amplitude, (180.0 if phase <= -180.0 else phase), float(mean)


def _airplane(ps, coordinates, chord, span, pitch_deg, options):
    """The rectangular wing (root at y = 0, tip at y = span), pitched by `pitch_deg`."""
    ns = options.spanwise_panels or max(8, round(4 * span / chord))
    sections = [ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name="flapfoil", outline_A_lp=coordinates),
        num_spanwise_panels=ns if y == 0.0 else None, chord=chord, Lp_Wcsp_Lpp=(0.0, y, 0.0),
        spanwise_spacing="cosine" if y == 0.0 else None) for y in (0.0, span)]
    wing = ps.geometry.wing.Wing(wing_cross_sections=sections, name="foil", symmetric=False,
                                 angles_Gs_to_Wn_ixyz=(0.0, pitch_deg, 0.0),
                                 num_chordwise_panels=options.chordwise_panels, chordwise_spacing="uniform")
    return ps.geometry.airplane.Airplane(wings=[wing], name="flapfoil", Cg_GP1_CgP1=(0.0, 0.0, 0.0),
                                         s_ref=chord * span, c_ref=chord, b_ref=span)


def build_solver(coordinates, chord, span, pivot, speed, density, viscosity, frequency, heave, pitch, n_steps, options):
    """PteraSoftware's unsteady solver of the case, steps t = i dt, i < n_steps, dt = 1 / (f steps_per_cycle);
    heave and pitch are (amplitude [m | deg], phase_deg, mean)."""
    ps = _ptera()
    period = 1.0 / frequency
    (h0, h_phase, h_mean), (th0, th_phase, th_mean) = heave, pitch
    airplane = _airplane(ps, coordinates, chord, span, th_mean, options)
    wing = airplane.wings[0]
    mv = ps.movements
    wing_movement = mv.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=[mv.wing_cross_section_movement.WingCrossSectionMovement(
            base_wing_cross_section=w) for w in wing.wing_cross_sections],
        ampLer_Gs_Cgs=(0.0, 0.0, h0), periodLer_Gs_Cgs=(0.0, 0.0, period if h0 else 0.0),
        phaseLer_Gs_Cgs=(0.0, 0.0, h_phase),
        ampAngles_Gs_to_Wn_ixyz=(0.0, th0, 0.0), periodAngles_Gs_to_Wn_ixyz=(0.0, period if th0 else 0.0, 0.0),
        phaseAngles_Gs_to_Wn_ixyz=(0.0, th_phase, 0.0),
        rotationPointOffset_Gs_Ler=(pivot * chord, 0.0, 0.0))
    movement = mv.movement.Movement(
        airplane_movements=[mv.airplane_movement.AirplaneMovement(base_airplane=airplane,
                                                                  wing_movements=[wing_movement])],
        operating_point_movement=mv.operating_point_movement.OperatingPointMovement(
            base_operating_point=ps.operating_point.OperatingPoint(rho=density, vCg__E=speed, alpha=0.0, beta=0.0,
                                                                 nu=viscosity)),
        delta_time=period / options.steps_per_cycle, num_steps=n_steps)
    return ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        unsteady_problem=ps.problems.UnsteadyProblem(movement=movement))


def run_ptera(coordinates, chord, span, pivot, speed, density, viscosity, frequency, heave, pitch, n_steps, options,
              progress=False):
    """PteraSoftware's loads (thrust, vertical, moment about the pivot) at the solver's steps
    (`build_solver`'s arguments)."""
    solver = build_solver(coordinates, chord, span, pivot, speed, density, viscosity, frequency, heave, pitch, n_steps, options)
    solver.run(prescribed_wake=options.wake == "prescribed", calculate_streamlines=False, show_progress=progress)
    steps = solver.unsteady_problem.steady_problems
    f = np.array([sp.airplanes[0].forces_W for sp in steps])
    m_y = np.array([sp.airplanes[0].moments_W_CgP1[1] for sp in steps])
    (h0, h_phase, h_mean), period = heave, 1.0 / frequency
    t = np.arange(n_steps) * period / options.steps_per_cycle
    h = h_mean + h0 * np.sin(2 * np.pi * frequency * t + math.radians(h_phase))
    return f[:, 0], -f[:, 2], m_y + h * f[:, 0] - pivot * chord * f[:, 2]


def held_cambers(delta):
    """Camber each sample runs with: delta's sign held through zeros, at the largest |delta|
    of that sign (the sign schedules hold it anyway). Returns (run index per sample, cambers)."""
    sign = np.sign(delta)
    if not sign.any():
        return np.zeros(delta.size, dtype=int), np.array([0.0])
    last = np.maximum.accumulate(np.where(sign != 0, np.arange(delta.size), -1))
    held = sign[np.where(last >= 0, last, np.flatnonzero(sign)[0])]
    cambers = [s * np.max(np.abs(delta[held == s])) for s in (-1.0, 1.0) if np.any(held == s)]
    index = (held > 0).astype(int) if len(cambers) == 2 else np.zeros(delta.size, dtype=int)
    return index, np.array(cambers)


def _on_motion_grid(y, n_u, t_u, t):
    """UVLM samples y(t_u) onto t: linear, the last step continued from one cycle earlier."""
    y_ext = np.append(y, y[-n_u] if y.size >= n_u else y[-1])
    t_ext = np.append(t_u, 2 * t_u[-1] - t_u[-2])
    return np.interp(t, t_ext, y_ext)


def simulate(setup, motion, polars, progress=None) -> History:
    """History of PteraSoftware's UVLM for every case of `motion` (leading axes looped)."""
    options = setup.options if setup.options is not None else UvlmTable()
    family = family_of(setup, polars)
    shape = np.shape(motion.t)
    n_t = shape[-1]
    flat = {k: np.reshape(np.broadcast_to(getattr(motion, k), shape), (-1, n_t))
            for k in ("t", "h", "theta", "delta")}
    cases = flat["t"].shape[0]
    pick = lambda x, i: float(np.asarray(x, dtype=float).reshape(-1)[i if np.size(x) > 1 else 0])  # noqa: E731
    wall = setup.root == "wall"
    cycles = n_t // motion.steps_per_cycle
    n_u = options.steps_per_cycle
    if progress is None:
        progress = sys.stderr.isatty()
    out = np.zeros((3, cases, n_t))
    for i in range(cases):
        t, f, U = flat["t"][i], pick(motion.frequency, i), pick(motion.speed, i)
        c, s, xp, rho, nu = (pick(getattr(setup, k), i) for k in ("chord", "span", "pivot", "density", "viscosity"))
        heave = sine_of(flat["h"][i], t, f)
        a, ph, mean = sine_of(flat["theta"][i], t, f)
        pitch = (math.degrees(a), ph, math.degrees(mean))
        index, cambers = held_cambers(flat["delta"][i])
        t_u = np.arange(cycles * n_u) / (f * n_u)
        for j, d in enumerate(cambers):
            loads = run_ptera(family.coordinates(float(d)), c, 2 * s if wall else s, xp, U, rho, nu, f, heave, pitch,
                              cycles * n_u, options, progress)
            for k, y in enumerate(loads):
                y = _on_motion_grid(y * (0.5 if wall else 1.0), n_u, t_u, t)
                out[k, i] = np.where(index == j, y, out[k, i])
    thrust, vertical, moment = (x.reshape(shape) for x in out)
    lift, drag = lift_drag(thrust, vertical, motion.gamma)
    qcs = 0.5 * setup.density * (motion.speed**2 + motion.h_dot**2) * setup.chord * setup.span
    cl = lift / qcs
    p_heave, p_pitch = actuator_power(vertical, moment, motion.h_dot, motion.theta_dot)
    return History(t=motion.t, alpha=motion.alpha, gamma=motion.gamma, cl=cl, cd=drag / qcs,
                   cm=-moment / (qcs * setup.chord) - (setup.pivot - 0.25) * cl, lift=lift, drag=drag, thrust=thrust, vertical=vertical,
                   moment=moment, power_heave=p_heave, power_pitch=p_pitch, power_camber=np.zeros(shape),
                   speed=motion.speed, steps_per_cycle=motion.steps_per_cycle,
                   settle_cycles=motion.settle_cycles, extra={"held_cambers": cambers})
