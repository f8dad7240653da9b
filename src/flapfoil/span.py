"""Finite span: an unsteady lifting-line correction that wraps every 2D model (docs/finite_span.md).

The rectangular foil (aspect ratio A = s / c, doubled by a wall or end plate at the root) is
a lifting line whose elliptic loading Gamma(y) = Gamma_0 sqrt(1 - (2 y / s_e)^2) oscillates
at omega and sheds a flat wake (trailing vorticity -dGamma/dy, shed vorticity -(1/U) dGamma/dt)
convected at U. Each section is the 2D model's section in the span-averaged downwash that this
wake induces beyond the 2D shed wake already inside the section model (Sclavounos 1987):
    w = kappa(nu) U C_Lc / (pi A),     nu = omega s_e / (2 U) = k A,     kappa(0) = 1 (Prandtl),
    kappa = <w_trailing + w_shed - w_shed,2D>_y / w_Prandtl      (`downwash_factor`)
with C_Lc the coefficient of rho U Gamma_b s, Gamma_b the section's bound circulation: per harmonic
Gamma_b = R(k) L_c / (rho U) (`bound_circulation_ratio`, thin-aerofoil theory), L_c the vertical
part of the section's Kutta-Joukowski force (`circulatory_lift`). Harmonic by harmonic over the run (FFT). The model is rerun
with the heave rate the section sees relative to the induced flow, h_dot - w (so its loads
tilt with the induced angle: induced drag), by Newton steps preconditioned with thin-aerofoil
theory, w <- w + (w(L_c) - w) / (1 + 2 kappa C(k) / A) (halved while the residual grows), until
|w(L_c) - w| < TOLERANCE U; the first HARMONICS harmonics of the flapping frequency carry downwash. U above is `wake_speed`.
The actuators' powers use the true heave rate.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache, wraps

import numpy as np

#: converged when the downwash changes by less than this fraction of U (rad of induced angle)
TOLERANCE = 2e-4
MAX_ITERATIONS = 12
#: harmonics of the flapping frequency that the downwash keeps (higher ones: loads noise, kappa -> 0)
HARMONICS = 16
#: aspect ratio below which a 2D run says that it ignores the tips
LOW_ASPECT_RATIO = 4.0


def aspect_ratio(chord, span, root: str = "free"):
    """Effective aspect ratio s_e / c: the span, or twice it with a wall at the root (image foil)."""
    return (2.0 if root == "wall" else 1.0) * np.asarray(span, dtype=float) / np.asarray(chord, dtype=float)


# --- the downwash factor kappa(nu) of an oscillating elliptic lifting line -------------------

def _struve_gaps(z):
    """(I_0 - L_0, I_1 - L_-1) of modified Bessel and Struve functions, asymptotic for z > 12."""
    from scipy import special

    z = np.asarray(z, dtype=float)
    small = z <= 12.0
    zs = np.where(small, z, 1.0)
    zl = np.where(small, 12.0, z)
    g0 = np.where(small, special.i0(zs) - special.modstruve(0, zs),
                  2 / (np.pi * zl) * (1 + 1 / zl**2 + 9 / zl**4 + 225 / zl**6))
    g1 = np.where(small, special.i1(zs) - special.modstruve(-1, zs),
                  -2 / (np.pi * zl**2) * (1 + 3 / zl**2 + 45 / zl**4 + 1575 / zl**6))
    return g0, g1


def _filament(z):
    """F(z) = int_0^inf e^{-i z u} (1 + u^2)^{-3/2} du: a trailing filament's downwash / steady."""
    from scipy import special

    _, g1 = _struve_gaps(z)
    return z * special.k1(np.maximum(z, 1e-300)) + 1j * np.pi * z / 2 * g1


def _shed_kernel(z):
    """H(z) = int_0^inf e^{-i z u} u (1 + u^2)^{-3/2} du (shed vorticity at spanwise distance)."""
    from scipy import special

    g0, _ = _struve_gaps(z)
    return 1 - np.pi * z / 2 * g0 - 1j * z * special.k0(np.maximum(z, 1e-300))


@lru_cache(maxsize=1)
def _tip_table():
    """Re M(z) of `_tip` on a log grid, z <= 12: Re M = Re M(12) - int_z^12 (1/t - pi/2 (I_0 - L_0)) dt."""
    from scipy import integrate

    z = np.geomspace(1e-9, 12.0, 3000)
    g0, _ = _struve_gaps(z)
    f = 1.0 - np.pi * z / 2 * g0                      # t (1/t - pi/2 (I0 - L0)), smooth in ln t
    at_12 = 1 / (2 * 12.0**2) + 9 / (4 * 12.0**4)     # int_12^inf (1/t^3 + 9/t^5) dt
    return np.log(z), at_12 - integrate.cumulative_trapezoid(f[::-1], -np.log(z[::-1]), initial=0.0)[::-1]


def _tip(z):
    """M(z) = int_0^inf e^{-i z u} ((1 + u^2)^{-1/2} - 1) / u du (the shed sheet's spanwise ends);
    Im M = int_z^inf K_0 dt = pi/2 - (pi z / 2) (K_0 L_-1 + K_1 L_0)."""
    from scipy import special

    z = np.asarray(z, dtype=float)
    zs = np.clip(z, 1e-9, 12.0)
    big = z > 12.0
    zl = np.maximum(z, 12.0)
    log_z, re = _tip_table()
    re_v = np.where(big, 1 / (2 * zl**2) + 9 / (4 * zl**4), np.interp(np.log(zs), log_z, re))
    im_small = np.pi / 2 - np.pi * zs / 2 * (special.k0(zs) * special.modstruve(-1, zs)
                                             + special.k1(zs) * special.modstruve(0, zs))
    im_v = np.where(big, np.sqrt(np.pi / (2 * zl)) * np.exp(-np.minimum(zl, 700.0)) * (1 - 5 / (8 * zl)), im_small)
    return re_v + 1j * im_v


def _kappa_direct(nu, n_y=32, n_phi=96):
    """kappa(nu) by quadrature: Gauss-Legendre in y and, split at y, in phi (eta = cos phi)."""
    if nu == 0.0:
        return 1.0 + 0.0j
    y, wy = np.polynomial.legendre.leggauss(n_y)
    x, wx = np.polynomial.legendre.leggauss(n_phi)
    phi_y = np.arccos(y)[:, None]
    halves = [(0.5 * phi_y * (x + 1), 0.5 * phi_y * wx),
              (phi_y + 0.5 * (np.pi - phi_y) * (x + 1), 0.5 * (np.pi - phi_y) * wx)]
    yy = y[:, None]
    trailing = np.zeros(n_y, complex)
    shed = np.zeros(n_y, complex)
    for phi, w in halves:
        eta = np.cos(phi)
        d = yy - eta
        z = nu * np.abs(d)
        trailing += np.sum(w * np.cos(phi) * (_filament(z) - 1.0) / d, axis=1)
        g_y = np.sqrt(1 - yy**2)
        shed += np.sum(w * np.sin(phi) * (np.sin(phi) - g_y) * _shed_kernel(z) / np.abs(d), axis=1)
    g_y = np.sqrt(1 - y**2)
    shed += g_y * (_tip(nu * (1 - y)) + _tip(nu * (1 + y)))
    w_y = (trailing - np.pi) / (4 * np.pi) - 1j * nu / (4 * np.pi) * shed
    return complex(np.sum(wy * w_y) / 2 / (-0.25))


TABLE = "downwash_factor.csv"
TABLE_NU = np.concatenate([[0.0], np.geomspace(1e-3, 200.0, 150)])


def write_table(path):
    """Tabulate `_kappa_direct` on TABLE_NU (`python -m flapfoil.span` refreshes the shipped table)."""
    rows = [f"{nu:.10g},{k.real:.8f},{k.imag:.8f}" for nu, k in ((v, _kappa_direct(float(v))) for v in TABLE_NU)]
    path.write_text("nu,kappa_re,kappa_im\n" + "\n".join(rows) + "\n")


@lru_cache(maxsize=1)
def _kappa_table():
    from importlib.resources import files

    with files("flapfoil").joinpath(f"data/{TABLE}").open() as fh:
        data = np.loadtxt(fh, delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1] + 1j * data[:, 2]


def downwash_factor(nu):
    """kappa(nu): span-averaged downwash of the oscillating elliptic lifting line over Prandtl's
    (complex, e^{i omega t}); interpolated in log(1 + nu) from the shipped table of
    `_kappa_direct`, kappa(200) sqrt(200 / nu) beyond (the measured decay)."""
    grid, table = _kappa_table()
    nu = np.asarray(nu, dtype=float)
    x = np.log1p(grid)
    k = np.interp(np.log1p(nu), x, table.real) + 1j * np.interp(np.log1p(nu), x, table.imag)
    return np.where(nu > grid[-1], table[-1] * np.sqrt(grid[-1] / np.maximum(nu, grid[-1])), k)


# --- the correction around a 2D model ---------------------------------------------------------

def bound_circulation_ratio(k):
    """Gamma_b / (L_c / rho U): a harmonically moving plate's bound circulation over its circulatory
    lift's Kutta-Joukowski circulation, 2 i e^{-ik} / (pi k H_1^(2)(k)) (Theodorsen's wake integrals)."""
    from scipy import special

    k = np.asarray(k, dtype=float)
    ks = np.maximum(k, 1e-12)
    return np.where(k > 0, 2j * np.exp(-1j * ks) / (np.pi * ks * special.hankel2(1, ks)), 1.0)


def wake_speed(motion):
    """Speed the wake convects at: U, or the r.m.s. heave rate where that is larger (bollard pull)."""
    speed = np.mean(np.broadcast_to(motion.speed, np.shape(motion.t)), axis=-1, keepdims=True)
    return np.maximum(speed, np.sqrt(np.mean(np.square(motion.h_dot), axis=-1, keepdims=True)))


def _spectra(motion, setup, ar, speed):
    """Per harmonic of the run: the downwash factor kappa(k A) Gamma_b / Gamma_c, C(k) and omega."""
    from .unsteady import theodorsen_function

    n = np.shape(motion.t)[-1]
    dt = np.asarray(motion.t)[..., 1:2] - np.asarray(motion.t)[..., 0:1]
    omega = 2 * np.pi * np.fft.rfftfreq(n) / dt
    k = omega * 0.5 * np.asarray(setup.chord) / speed
    factor = downwash_factor(k * ar) * bound_circulation_ratio(k)
    c_k = np.where(k > 0, theodorsen_function(np.maximum(k, 1e-12)), 1.0)
    return factor, c_k, omega


def circulatory_lift(history, motion, setup, added_mass_in_loads: bool):
    """rho U Gamma s, the vertical part of the Kutta-Joukowski force (|V| cos(gamma) = U):
    -(F_v - F_v,added mass) - D sin(gamma). The added-mass part comes from the model's parts when
    it splits them, from thin-plate theory (`unsteady.non_circulatory`) when its loads hold it
    unsplit, and is zero for a model without added mass."""
    from .unsteady import non_circulatory

    if "vertical_added_mass" in history.parts:
        v_a = history.parts["vertical_added_mass"]
    elif added_mass_in_loads:
        v_a = non_circulatory(motion, setup.density, setup.chord, setup.span, setup.pivot)[1]
    else:
        v_a = 0.0
    return -(history.vertical - v_a) - history.drag * np.sin(history.gamma)


def _relative_motion(motion, v, omega):
    """The motion relative to the induced flow: heave rate h_dot - v (and h, h_ddot to match)."""
    n = np.shape(v)[-1]
    V = np.fft.rfft(v, axis=-1)
    v_dot = np.fft.irfft(1j * omega * V, n, axis=-1)
    integral = np.fft.irfft(np.where(omega > 0, V / np.where(omega > 0, 1j * omega, 1.0), 0.0), n, axis=-1)
    integral = integral + V[..., :1].real / n * (motion.t - motion.t[..., :1])
    return replace(motion, h=motion.h - integral, h_dot=motion.h_dot - v, h_ddot=motion.h_ddot - v_dot)


def lifting_line(simulate, setup, motion, polars, added_mass_in_loads=False):
    """The 2D model's History with the foil's finite span (module docstring)."""
    from .forces import actuator_power

    ar = aspect_ratio(setup.chord, setup.span, setup.root)
    speed = wake_speed(motion)
    kappa, c_k, omega = _spectra(motion, setup, ar, speed)
    gain = kappa * 2.0 / (setup.density * speed * setup.chord * setup.span * np.pi * ar)
    kept = omega <= 2 * np.pi * np.asarray(motion.frequency) * (HARMONICS + 0.5)
    gain = np.where(kept, gain, 0.0)
    precondition = 1.0 / (1.0 + 2.0 * kappa * c_k / ar)
    n = np.shape(motion.t)[-1]
    v = np.zeros(np.shape(motion.t))
    relax, last = 1.0, np.inf
    for iteration in range(1, MAX_ITERATIONS + 1):
        seen = _relative_motion(motion, v, omega)
        history = simulate(setup, seen, polars)
        lift_c = circulatory_lift(history, seen, setup, added_mass_in_loads)
        residual = np.fft.irfft(gain * np.fft.rfft(lift_c, axis=-1), n, axis=-1) - v
        if not np.all(np.isfinite(residual)):
            raise FloatingPointError("span_effects: the lifting-line iteration produced non-finite loads")
        change = float(np.max(np.abs(residual / speed)))
        if change < TOLERANCE:
            break
        relax = relax * 0.5 if change > last else relax     # hysteretic (stalling) sections
        last = change
        v = v + relax * np.fft.irfft(precondition * np.fft.rfft(residual, axis=-1), n, axis=-1)
    else:
        import warnings

        warnings.warn(f"span_effects: the lifting line did not converge in {MAX_ITERATIONS} model runs "
                      f"(induced angle still changing by {change:.2g} rad)", RuntimeWarning, stacklevel=3)
    parts = dict(history.parts)
    for key in [k for k in parts if k.startswith("power_heave_")]:
        name = key.removeprefix("power_heave_")
        if f"vertical_{name}" in parts:
            parts[key] = -parts[f"vertical_{name}"] * motion.h_dot
        else:
            del parts[key]
    p_heave, _ = actuator_power(history.vertical, history.moment, motion.h_dot, motion.theta_dot)
    extra = {**history.extra, "induced_angle": v / speed, "aspect_ratio": ar,
             "span_iterations": iteration, "span_residual": change}
    return replace(history, power_heave=p_heave, parts=parts, extra=extra)


def with_span_effects(model):
    """The `simulate` of a model's descriptor (models.Model), applying `lifting_line` when the
    setup asks for it (not to a 3D model; a model whose loads hold unsplit added mass declares it)."""
    simulate = model.simulate
    if model.three_dimensional:
        return simulate
    inside = model.added_mass_in_loads

    @wraps(simulate)
    def run(setup, motion, polars, *args, **kwargs):
        if getattr(setup, "span_effects", "none") != "lifting-line":
            return simulate(setup, motion, polars, *args, **kwargs)
        return lifting_line(lambda s, m, p: simulate(s, m, p, *args, **kwargs), setup, motion, polars, inside)

    return run


def with_span_effects_on_metrics(cycle_metrics, simulate):
    """A model's batch `cycle_metrics(setup, params, polars, steps_per_cycle, cycles, settle_cycles)`
    that goes through `simulate` (corrected) and `metrics.cycle_metrics` when the setup asks for
    the lifting line."""
    @wraps(cycle_metrics)
    def run(setup, params, polars, steps_per_cycle, cycles, settle_cycles, *args, **kwargs):
        if getattr(setup, "span_effects", "none") != "lifting-line":
            return cycle_metrics(setup, params, polars, steps_per_cycle, cycles, settle_cycles, *args, **kwargs)
        from . import kinematics, metrics

        motion = kinematics.sample_motion(params, steps_per_cycle, cycles, settle_cycles)
        return metrics.cycle_metrics(simulate(setup, motion, polars), setup.density, setup.chord, setup.span)

    return run


def note(case, model_is_3d: bool) -> str:
    """What a run says about the span: the aspect ratio, and a warning for 2D at A < 4."""
    ar = float(aspect_ratio(case.foil.chord, case.foil.span, case.foil.root))
    head = f"aspect ratio {case.foil.span / case.foil.chord:.3g}" + (
        f" (effective {ar:.3g}: wall at the root)" if case.foil.root == "wall" else "")
    if model_is_3d:
        return f"{head}; 3D model (span_effects not applied)"
    if case.simulation.span_effects == "lifting-line":
        return f"{head}; finite span: unsteady lifting line (docs/finite_span.md)"
    if ar < LOW_ASPECT_RATIO:
        return (f"{head}: 2D model at AR < {LOW_ASPECT_RATIO:g}, tip losses ignored; "
                'set [simulation] span_effects = "lifting-line" (docs/finite_span.md)')
    return f"{head}; 2D model"


__all__ = ["aspect_ratio", "downwash_factor", "lifting_line", "with_span_effects", "circulatory_lift", "note"]


if __name__ == "__main__":
    from pathlib import Path

    write_table(Path(__file__).parent / "data" / TABLE)
