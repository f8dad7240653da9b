"""Linear unsteady thin-aerofoil theory: Theodorsen (1935) loads, Garrick (1936) thrust and power.

Section-frame variables (docs/theodorsen.md): plunge h_T = h (positive down in the section
frame = up in the world), pitch alpha_T = -theta, b = c/2, a = 2 x_p - 1. Theodorsen:
    L = pi rho b^2 (h_T'' + U alpha_T' - b a alpha_T'') + 2 pi rho U b C(k) Q,
    Q = h_T' + U alpha_T + b (1/2 - a) alpha_T'            (downwash at 3/4 chord)
    M = pi rho b^2 (b a h_T'' - U b (1/2 - a) alpha_T' - b^2 (1/8 + a^2) alpha_T'') + b (a + 1/2) L_c
Garrick: thrust T = S - L alpha_T with leading-edge suction S = pi rho b s^2,
    s = (sqrt(2)/2) (2 C(k) Q - b alpha_T'),  power P = L h_T' - M alpha_T'.
Time domain (`simulate`): the circulatory lift follows the effective angle alpha_e, the
quasi-steady angle
    q = h_dot/U - theta - (3/4 - x_p) c theta_dot / U - delta alpha_0 + delta_dot (c/U) r_c
lagged by the wake. `start = "periodic"` (the periodic motions sample_motion gives, whole
cycles): exact, harmonic by harmonic, alpha_e = sum_n C(n k) q_n e^{i n omega t} (FFT of one
cycle of q, C(0) = 1). `start = "rest"`: Wagner's indicial response in R.T. Jones' form
    phi(s) = 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s),   s = U t / b,
as two first-order states integrated exactly for piecewise-linear q (recursive convolution).
Camber (thin_airfoil.camber_integrals): zero-lift angle delta alpha_0, zero-lift moment
delta Cm_0, A_0 = alpha_eff - delta A_1 / 2 in the suction, and the thrust of the pressure on
the camber-line slopes, int dp dy_c/dx dx, from Glauert's loading with the unsteady A_0:
    T_camber = rho U^2 c s delta [A_0 (pi G_0 + pi A_1 / 2) + delta pi G_0 A_1 / 2]
(with it a cambered foil at constant alpha has zero inviscid thrust, d'Alembert). Optional viscous drag: the
polar's Cd at the section's zero-lift angle, along the free stream.
"""

from __future__ import annotations

import numpy as np

from ..forces import actuator_power
from ..history import History
from ..thin_airfoil import camber_integrals, family_of
from ..unsteady import non_circulatory, theodorsen_function
from .tables import TheodorsenTable

JONES = ((0.165, 0.0455), (0.335, 0.3))   # (A_i, b_i) of Wagner's function, R.T. Jones (1940)


POLAR_FREE = "[theodorsen] viscous_drag = false"


def needs_polars(options) -> bool:
    """Only the viscous drag reads the polar."""
    return (options if options is not None else TheodorsenTable()).viscous_drag


def jones_function(k):
    """Frequency response of Jones' Wagner approximation: 1 - sum A_i i k / (i k + b_i)."""
    k = np.asarray(k, dtype=float)
    return 1.0 - sum(A * 1j * k / (1j * k + b) for A, b in JONES)


def harmonic_loads(omega, speed, chord, pivot, h_hat, theta_hat, density=1.0, span=1.0,
                   lift_deficiency=theodorsen_function):
    """Complex amplitudes (x(t) = Re(x_hat e^{i omega t})) of Theodorsen's loads for world
    heave h_hat and pitch theta_hat: section lift L (world-down), world moment, and Q, s."""
    b, a, U = 0.5 * chord, 2.0 * pivot - 1.0, speed
    iw = 1j * omega
    h, al = h_hat, -theta_hat
    C = lift_deficiency(omega * b / U)
    Q = iw * h + U * al + b * (0.5 - a) * iw * al
    m = np.pi * density * b**2 * span
    lift_nc = m * (iw**2 * h + U * iw * al - b * a * iw**2 * al)
    lift_c = 2 * np.pi * density * U * b * span * C * Q
    moment_T = m * (b * a * iw**2 * h - U * b * (0.5 - a) * iw * al - b**2 * (0.125 + a**2) * iw**2 * al) \
        + b * (a + 0.5) * lift_c
    s = np.sqrt(2) / 2 * (2 * C * Q - b * iw * al)
    return {"lift": lift_c + lift_nc, "lift_circulatory": lift_c, "lift_added_mass": lift_nc,
            "moment": -moment_T, "moment_section": moment_T, "Q": Q, "suction_s": s, "C": C}


def garrick(omega, speed, chord, pivot, h_hat, theta_hat, density=1.0, span=1.0,
            lift_deficiency=theodorsen_function):
    """Garrick's (1936) mean thrust, input power and efficiency of harmonic heave + pitch:
    T = pi rho b |s|^2 / 2 - Re(L conj(alpha_T)) / 2,  P = Re(L conj(h_T') - M conj(alpha_T')) / 2."""
    r = harmonic_loads(omega, speed, chord, pivot, h_hat, theta_hat, density, span, lift_deficiency)
    b, iw, al = 0.5 * chord, 1j * omega, -theta_hat
    suction = np.pi * density * b * span * 0.5 * np.abs(r["suction_s"]) ** 2
    thrust = suction - 0.5 * np.real(r["lift"] * np.conj(al))
    power = 0.5 * np.real(r["lift"] * np.conj(iw * h_hat) - r["moment_section"] * np.conj(iw * al))
    q_ref = 0.5 * density * speed**2 * chord * span
    eff = np.where(power > 0, thrust * speed / np.where(power > 0, power, 1.0), 0.0)
    return {"mean_thrust_n": thrust, "mean_suction_n": suction, "mean_power_w": power,
            "thrust_coefficient": thrust / q_ref, "power_coefficient": power / (q_ref * speed),
            "efficiency": eff, "lift_amplitude_n": np.abs(r["lift"]), "reduced_frequency": omega * b / speed}


def first_harmonic(x, steps_per_cycle):
    """Complex amplitude of the fundamental over the last whole cycle: (2/N) sum x e^{-i phase}."""
    n = steps_per_cycle
    phase = 2 * np.pi * np.arange(n) / n
    return 2.0 / n * np.sum(x[..., -n:] * np.exp(-1j * phase), axis=-1)


def periodic_lag(q, k, steps_per_cycle, lift_deficiency=theodorsen_function):
    """Effective angle of a periodic input: alpha_e = sum_n C(n k) q_n e^{i n phase}, q_n the
    harmonics of one cycle of q (..., n_t) (rfft; n_t whole cycles of steps_per_cycle samples),
    k = omega b / U (..., 1) the reduced frequency of the fundamental, C(0) = 1. Exact for the
    sampled periodic signal (the wake of all earlier cycles included); `lift_deficiency`
    replaces C(k) (e.g. jones_function, for checks)."""
    q = np.asarray(q, dtype=float)
    n = steps_per_cycle
    cycles = q.shape[-1] // n
    if cycles * n != q.shape[-1] or not np.allclose(q.reshape(*q.shape[:-1], cycles, n), q[..., None, :n],
                                                     rtol=1e-9, atol=1e-12 * (np.max(np.abs(q)) + 1e-300)):
        raise ValueError("periodic_lag needs whole, identical cycles of the input (use start = 'rest')")
    spectrum = np.fft.rfft(q[..., :n], axis=-1)
    harmonic = np.arange(spectrum.shape[-1])
    gain = np.ones(np.broadcast_shapes(np.shape(k), spectrum.shape), dtype=complex)
    gain[..., 1:] = lift_deficiency(np.asarray(k, dtype=float) * harmonic[1:])
    cycle = np.fft.irfft(gain * spectrum, n, axis=-1)
    return np.tile(cycle, cycles)


def wagner_lag(q, ds):
    """Effective angle of a foil started from rest, alpha_e(s) = q(0) phi(s) + int q'(sigma)
    phi(s - sigma) d(sigma), for samples q (..., n) at steps ds = U dt / b (..., 1), with Jones'
    phi, as exact recursive convolution of piecewise-linear q."""
    from scipy.signal import lfilter  # heavy import, only when the model runs

    q = np.asarray(q, dtype=float)
    flat = q.reshape(-1, q.shape[-1])
    step = np.broadcast_to(ds, q.shape[:-1] + (1,)).reshape(-1)
    out = (1.0 - sum(A for A, _ in JONES)) * flat
    prev = np.concatenate([flat[:, :1], flat[:, :-1]], axis=1)
    for A, beta in JONES:
        d = beta * step[:, None]
        E = np.exp(-d)
        force = A * ((1 - E) * prev + (1 - (1 - E) / d) * (flat - prev))
        force[:, 0] = 0.0
        for e in np.unique(E):
            rows = np.flatnonzero(E[:, 0] == e)
            out[rows] += lfilter([1.0], [1.0, -e], force[rows], axis=-1)
    return out.reshape(q.shape)


def simulate(setup, motion, polars) -> History:
    opts = setup.options if setup.options is not None else TheodorsenTable()
    cam = camber_integrals(family_of(setup, polars))
    rho, c, span, xp = setup.density, setup.chord, setup.span, setup.pivot
    b, U = 0.5 * c, motion.speed
    th, th_dot, delta = motion.theta, motion.theta_dot, motion.delta
    q = (motion.h_dot / U - th - (0.75 - xp) * c * th_dot / U - delta * cam.alpha_zero
         + motion.delta_dot * c / U * cam.rate)
    if opts.start == "periodic":
        alpha_e = periodic_lag(q, 2 * np.pi * np.asarray(motion.frequency) * b / U, motion.steps_per_cycle)
    else:
        alpha_e = wagner_lag(q, U * (motion.t[..., 1:2] - motion.t[..., 0:1]) / b)
    q0 = 0.5 * rho * U**2
    lift_c = q0 * c * span * 2 * np.pi * alpha_e
    t_nc, v_nc, m_nc = non_circulatory(motion, rho, c, span, xp, linear=True)
    lift = lift_c - v_nc
    s = np.sqrt(2) * (U * (alpha_e - 0.5 * delta * cam.a1) + 0.5 * b * th_dot)
    suction = np.pi * rho * b * span * s**2
    a0 = s / (np.sqrt(2) * U)
    t_cam = 2 * q0 * c * span * delta * np.pi * (a0 * (cam.g0 + 0.5 * cam.a1) + 0.5 * delta * cam.g0 * cam.a1)
    cd = polars(delta * cam.alpha_zero, delta).cd if opts.viscous_drag else np.zeros_like(q)
    drag = q0 * c * span * cd
    t_c = lift_c * th
    thrust = t_c + t_nc + suction + t_cam - drag
    vertical = -lift_c + v_nc
    m_c = -(lift_c * (xp - 0.25) * c + q0 * c**2 * span * delta * cam.cm_zero)
    moment = m_c + m_nc
    p_heave, p_pitch = actuator_power(vertical, moment, motion.h_dot, th_dot)
    ph_c, pp_c = actuator_power(-lift_c, m_c, motion.h_dot, th_dot)
    qcs = q0 * c * span
    cl = lift / qcs
    cm = -moment / (qcs * c) - (xp - 0.25) * cl
    omega = 2 * np.pi * np.asarray(motion.frequency)[..., 0]
    rigid = garrick(omega, np.asarray(U)[..., 0], c, xp, first_harmonic(motion.h, motion.steps_per_cycle),
                    first_harmonic(th, motion.steps_per_cycle), rho, span)
    parts = {"thrust_circulatory": t_c, "thrust_suction": suction, "thrust_camber": t_cam,
             "thrust_added_mass": t_nc,
             "thrust_viscous": -drag, "vertical_circulatory": -lift_c, "vertical_added_mass": v_nc,
             "moment_circulatory": m_c, "moment_added_mass": m_nc,
             "power_heave_circulatory": ph_c, "power_heave_added_mass": p_heave - ph_c,
             "power_pitch_circulatory": pp_c, "power_pitch_added_mass": p_pitch - pp_c}
    return History(t=motion.t, alpha=motion.alpha, gamma=motion.gamma, cl=cl, cd=cd, cm=cm,
                   lift=lift, drag=drag, thrust=thrust, vertical=vertical, moment=moment,
                   power_heave=p_heave, power_pitch=p_pitch, power_camber=np.zeros_like(thrust),
                   speed=U, steps_per_cycle=motion.steps_per_cycle, settle_cycles=motion.settle_cycles,
                   parts=parts, extra={"alpha_effective": alpha_e, "garrick_rigid": rigid})
