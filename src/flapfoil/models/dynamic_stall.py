"""Dynamic stall: an incompressible Leishman-Beddoes model (Leishman & Beddoes 1989, "A
semi-empirical model for dynamic stall", J. AHS 34(3), 3-17; Leishman 2006, "Principles of
Helicopter Aerodynamics", 2nd ed., sec. 9.14), discrete form over the distance travelled in
half chords, ds = 2 |V| dt / c. Equations, constants and validation: docs/dynamic_stall.md;
the compiled kernel: models.dynamic_stall_kernel.

Attached flow (Wagner, R.T. Jones' two-pole form):
    eps = alpha_3/4 - a0(delta),  X_n = X_{n-1} e^{-b1 ds} + A1 d(eps) e^{-b1 ds/2} (Y: A2, b2)
    eps_E = eps - X - Y,  alpha_E = a0 + eps_E,  C_N^C = C_N_alpha eps_E
Trailing-edge separation (Kirchhoff, f fitted from the static polar, flapfoil.stall_constants):
    C_N' = C_N^C - D_p (lag T_p),  f' = f(a0 + C_N'/C_N_alpha),  f'' = f' - D_f (lag T_f')
    C_N^f = C_N^st(alpha_E) + C_N^C [K(f'') - K(f(alpha_E))],  K = ((1 + sqrt f)/2)^2
    C_C^f = C_C^st(alpha_E) + eta C_N_alpha eps_E^2 [sqrt(f'') - sqrt(f(alpha_E))] phi
    C_M^f = C_M^st(alpha_E) + xcp(f(alpha_E)) C_N^st(alpha_E) - xcp(f'') C_N^f
(increment form: with no lag the static polar is returned exactly.) T_f' = T_f separating,
2 T_f reattaching, 4 T_f reattaching with a shed vortex near the trailing edge; phi =
f''^(D_f (|C_N'| - Cn1) + f'' - f(alpha)) while the leading edge is separated, else 1.
Leading-edge vortex: separated while C_N' > Cn1 or < Cn2; tau_v counts half chords since then
(a new vortex starts after T_vl + 2 (1 - f'')/St). With onset = "lagged-angle" (Sheng, Galbraith
& Coton 2008, J. Sol. Energy Eng. 130, 031013) the lagged angle alpha' = alpha - D_alpha (lag
T_alpha) takes C_N''s place: f' = f(alpha'), separated while |alpha' - a0| > a_ss + onset_delay
min(|d alpha/ds| / r0, 1);
    C_V = C_N^C (1 - K(f'')),  C_N^v_n = C_N^v_{n-1} e^{-ds/T_v} + [dC_V e^{-ds/(2 T_v)} while fed]
    C_M^v = -x_cp (1 - cos(pi min(tau_v/T_vl, 1))) C_N^v
Loads: Cl = C_N cos(alpha) + C_C sin(alpha), Cd = C_N sin(alpha) - C_C cos(alpha) with the
polar-based part never below Cd0; added mass as in unsteady.non_circulatory;
projected with forces.project. Every state starts in its periodic steady state (the sampled
motion is periodic in steps_per_cycle): the linear lags exactly, the stall states by repeating
the first cycle.
"""

from __future__ import annotations

import numpy as np

from ..forces import actuator_power, pivot_moment_coefficient, project, projection_angle
from ..history import History
from .tables import DynamicStallTable


SCALARS = ("alpha0", "cn_alpha", "alpha1_pos", "s1_pos", "s2_pos", "alpha1_neg", "s1_neg", "s2_neg",
           "cn1", "cn2", "cd0", "k0", "k1", "k2")
OUTPUTS = ("alpha_effective", "cn_potential", "cn_prime", "f_separation", "cn_f", "cc_f", "cm_f",
           "cn_vortex", "cm_vortex", "tau_vortex", "trust", "cd0", "cn1", "cn2")


def stall_scalars(polars, options: DynamicStallTable):
    """(delta levels, constants per level (n_levels, len(SCALARS))) with the Cn overrides."""
    from ..stall_constants import family_constants

    levels, consts = family_constants(polars)
    table = np.array([[getattr(c, k) for k in SCALARS] for c in consts])
    i1, i2 = SCALARS.index("cn1"), SCALARS.index("cn2")
    if options.cn1_override is not None:  # delta >= 0, mirrored for delta <= 0 (both sides of delta = 0)
        table[levels >= 0, i1], table[levels <= 0, i2] = options.cn1_override, -options.cn1_override
    if options.cn2_override is not None:  # delta > 0, mirrored for delta < 0
        table[levels > 0, i2], table[levels < 0, i1] = options.cn2_override, -options.cn2_override
    return levels, table


def stall_loads(setup, motion, polars, o: DynamicStallTable) -> dict[str, np.ndarray]:
    """Per-sample section quantities of the model by name (OUTPUTS), shape of the motion."""
    from ..polars.interp import levels
    from .dynamic_stall_kernel import kernel

    delta_levels, table = stall_scalars(polars, o)
    c, steps = setup.chord, motion.steps_per_cycle
    shape = np.broadcast_shapes(motion.h_dot.shape, motion.theta.shape, motion.delta.shape)
    lead, n_t = shape[:-1], shape[-1]
    n_cases = int(np.prod(lead, dtype=int))
    flat = lambda x: np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float).reshape(n_cases, n_t)  # noqa: E731
    v = np.sqrt(motion.speed**2 + motion.h_dot**2)
    alpha = motion.alpha
    alpha34 = alpha - (0.75 - setup.pivot) * c * motion.theta_dot / v
    ds = 2.0 * v / (c * motion.frequency * steps)
    stack, log_re = polars.tables(False)
    out = np.empty((len(OUTPUTS), n_cases, n_t))
    kernel(flat(alpha), flat(alpha34), flat(ds), flat(motion.delta), steps, np.ascontiguousarray(table),
           float(delta_levels[0]), 1.0 / float(delta_levels[1] - delta_levels[0]), stack, levels(log_re),
           *polars.grid, o.a1, o.a2, o.b1, o.b2, o.t_p, o.t_f, o.t_v, o.t_vl, o.eta, o.d_f, o.strouhal,
           o.x_cp_vortex, o.vortex, o.onset == "lagged-angle", o.t_alpha, o.r0, np.radians(o.onset_delay_deg), out)
    return {name: out[k].reshape(shape) for k, name in enumerate(OUTPUTS)}


def simulate(setup, motion, polars) -> History:
    from ..errors import InputError
    from ..unsteady import non_circulatory

    if setup.instantaneous_reynolds:
        raise InputError("simulation.reynolds: the dynamic-stall model uses the polar at the design "
                         "Reynolds number; allowed: 'constant'")
    o = setup.options if setup.options is not None else DynamicStallTable()
    s = stall_loads(setup, motion, polars, o)
    c, U = setup.chord, motion.speed
    gamma = motion.gamma
    alpha = gamma - motion.theta
    v2 = U**2 + motion.h_dot**2
    qcs = 0.5 * setup.density * v2 * c * setup.span
    angle = projection_angle(setup.projection, gamma, motion.theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    # circulatory loads: body-frame forces -> lift/drag about the relative flow; the polar-based
    # drag (circulatory + vortex) never falls below Cd0, the friction drag (the added mass, exact
    # potential flow, is not floored)
    cn_v = s["cn_vortex"]
    cl_c = s["cn_f"] * ca + s["cc_f"] * sa
    cd_c = np.maximum(s["cn_f"] * sa - s["cc_f"] * ca, s["cd0"] - cn_v * sa)
    parts, lift, drag = {}, 0.0, 0.0
    for name, cl_k, cd_k, cm in (("circulatory", cl_c, cd_c, s["cm_f"]),
                                 ("vortex", cn_v * ca, cn_v * sa, s["cm_vortex"])):
        t_k, v_k = project(qcs * cl_k, qcs * cd_k, angle)
        m_k = -qcs * c * pivot_moment_coefficient(cl_k, cd_k, cm, alpha, setup.pivot)
        parts.update({f"thrust_{name}": t_k, f"vertical_{name}": v_k, f"moment_{name}": m_k})
        lift, drag = lift + qcs * cl_k, drag + qcs * cd_k
    t_a, v_a, m_a = non_circulatory(motion, setup.density, c, setup.span, setup.pivot)
    parts.update({"thrust_added_mass": t_a, "vertical_added_mass": v_a, "moment_added_mass": m_a})
    lift = lift + t_a * np.sin(gamma) - v_a * np.cos(gamma)
    drag = drag - t_a * np.cos(gamma) - v_a * np.sin(gamma)
    names = ("circulatory", "vortex", "added_mass")
    thrust, vertical, moment = (sum(parts[f"{k}_{n}"] for n in names) for k in ("thrust", "vertical", "moment"))
    for n in names:
        ph, pp = actuator_power(parts[f"vertical_{n}"], parts[f"moment_{n}"], motion.h_dot, motion.theta_dot)
        parts.update({f"power_heave_{n}": ph, f"power_pitch_{n}": pp})
    p_heave, p_pitch = actuator_power(vertical, moment, motion.h_dot, motion.theta_dot)
    cl, cd = lift / qcs, drag / qcs
    cm = -moment / (qcs * c) - (setup.pivot - 0.25) * (cl * ca + cd * sa)
    extra = {k: s[k] for k in ("alpha_effective", "cn_potential", "cn_prime", "f_separation", "cn_vortex",
                               "tau_vortex", "cn1", "cn2")}
    extra["cd_polar_based"] = cd_c + cn_v * sa
    return History(t=motion.t, alpha=alpha, gamma=gamma, cl=cl, cd=cd, cm=cm, lift=lift, drag=drag,
                   thrust=thrust, vertical=vertical, moment=moment, power_heave=p_heave,
                   power_pitch=p_pitch, power_camber=np.zeros_like(thrust), speed=U,
                   steps_per_cycle=motion.steps_per_cycle, settle_cycles=motion.settle_cycles,
                   trust=s["trust"], parts=parts, extra=extra)
