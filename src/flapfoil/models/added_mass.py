"""Quasi-steady model plus added mass and the pitch-rate circulatory term.

Circulatory part: the quasi-steady polar (models.quasi_steady.section_loads) evaluated at the
effective 3/4-chord angle of attack (Theodorsen 1935, the angle behind the Q term)
    alpha_3/4 = alpha - (3/4 - x_p) c theta_dot / |V_rel|
Non-circulatory part: the thin-plate added-mass loads of `unsteady.non_circulatory` (Theodorsen
1935; exact for the normal added mass pi rho b^2 of a flat plate at any theta).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..forces import actuator_power, project, projection_angle
from ..history import History
from ..unsteady import non_circulatory


def pitch_rate_motion(motion, chord, pivot):
    """The motion with theta shifted so that alpha becomes the 3/4-chord angle alpha_3/4."""
    v = np.sqrt(motion.speed**2 + motion.h_dot**2)
    return replace(motion, theta=motion.theta + (0.75 - pivot) * chord * motion.theta_dot / v)


def simulate(setup, motion, polars) -> History:
    from .quasi_steady import section_loads   # compiled kernels (numba), only when the model runs

    s = section_loads(setup, pitch_rate_motion(motion, setup.chord, setup.pivot), polars)
    angle = projection_angle(setup.projection, s["gamma"], motion.theta)
    t_c, v_c = project(s["lift"], s["drag"], angle)
    m_c = s["moment"]
    t_a, v_a, m_a = non_circulatory(motion, setup.density, setup.chord, setup.span, setup.pivot)
    thrust, vertical, moment = t_c + t_a, v_c + v_a, m_c + m_a
    p_heave, p_pitch = actuator_power(vertical, moment, motion.h_dot, motion.theta_dot)
    ph_c, pp_c = actuator_power(v_c, m_c, motion.h_dot, motion.theta_dot)
    parts = {"thrust_circulatory": t_c, "thrust_added_mass": t_a,
             "vertical_circulatory": v_c, "vertical_added_mass": v_a,
             "moment_circulatory": m_c, "moment_added_mass": m_a,
             "power_heave_circulatory": ph_c, "power_heave_added_mass": p_heave - ph_c,
             "power_pitch_circulatory": pp_c, "power_pitch_added_mass": p_pitch - pp_c}
    return History(t=motion.t, alpha=motion.alpha, gamma=s["gamma"], cl=s["cl"], cd=s["cd"], cm=s["cm"],
                   lift=s["lift"], drag=s["drag"], thrust=thrust, vertical=vertical, moment=moment,
                   power_heave=p_heave, power_pitch=p_pitch, power_camber=np.zeros_like(thrust),
                   speed=motion.speed, steps_per_cycle=motion.steps_per_cycle,
                   settle_cycles=motion.settle_cycles, trust=s["trust"], parts=parts,
                   extra={"alpha_effective": s["alpha"]})
