"""Compiled kernel of the dynamic-stall model (models.dynamic_stall): the Leishman-Beddoes
states and loads of every sample of every case, parallel over cases (numba). Imported when a
dynamic-stall simulation runs, so that the case table stays light."""

from __future__ import annotations

import math

import numba
import numpy as np

from ..polars.interp import lookup

MAX_WARM_CYCLES = 40      # repetitions of the first cycle that settle the stall states
WARM_TOLERANCE = 1e-10


@numba.njit(inline="always")
def _separation(x, a1, s1, s2):
    """L&B separation point f(x), x = |a - a0| (stall_constants.separation_point)."""
    if x <= a1:
        return 1.0 - 0.3 * math.exp((x - a1) / s1)
    return 0.04 + 0.66 * math.exp((a1 - x) / s2)


@numba.njit(inline="always")
def _f_side(x, k):
    """Static f at x = a - a0 on its side of a0."""
    if x >= 0.0:
        return _separation(x, k[2], k[3], k[4])
    return _separation(-x, k[5], k[6], k[7])


@numba.njit(inline="always")
def _kirchhoff(f):
    r = 1.0 + math.sqrt(min(max(f, 0.0), 1.0))
    return 0.25 * r * r


@numba.njit(inline="always")
def _xcp(f, k):
    return k[11] + k[12] * (1.0 - f) + k[13] * math.sin(math.pi * f * f)


@numba.njit(inline="always")
def _collapse(crit, f, lag, k, d_f):
    """Suction collapse f^(D_f (|crit| - Cn1) + lag) while the onset measure crit (C_N' in L&B) is
    past the critical value (L&B 1989; lag = f'' - f(alpha)), else 1."""
    excess = crit - k[8] if crit > 0.0 else k[9] - crit
    if excess <= 0.0:
        return 1.0
    return min(max(f, 1e-6) ** (d_f * excess + lag), 1.0)


@numba.njit(inline="always")
def _constants(table, lev0, inv_dl, d, k):
    """Row of the constants table at camber d (linear between the uniform levels) into k."""
    n = table.shape[0]
    y = (d - lev0) * inv_dl
    j = min(max(int(math.floor(y)), 0), n - 2)
    w = y - j
    for i in range(table.shape[1]):
        k[i] = (1.0 - w) * table[j, i] + w * table[j + 1, i]


@numba.njit(inline="always")
def _lag(y, du, ds, tau):
    """Deficiency of a first-order lag (time constant tau half chords) after an input step du."""
    return y * math.exp(-ds / tau) + du * math.exp(-0.5 * ds / tau)


@numba.njit(inline="always")
def _stall_step(s, cnc, crit, x_lag, ds, k, t_f, t_v, t_vl, strouhal, vortex):
    """One step of the separation and vortex states s (in place); returns (f'', tau_v, C_N^v,
    separated). The leading edge is separated while crit > Cn1 or crit < Cn2; f' = f(x_lag).
    s = [D_f, f'_prev, f''_prev, C_N^v, tau_v, C_V_prev]."""
    separated = crit > k[8] or crit < k[9]
    tau = s[4]
    f1 = _f_side(x_lag, k)
    # reattachment is slower than separation (T_f x 2), slowest while the shed vortex is still
    # near the trailing edge (x 4) (L&B 1989)
    tf = t_f
    if f1 > s[2]:
        tf = 4.0 * t_f if separated and 0.0 < tau < 2.0 * t_vl else 2.0 * t_f
    s[0] = _lag(s[0], f1 - s[1], ds, tf)
    f2 = min(max(f1 - s[0], 0.0), 1.0)
    # leading-edge vortex age; a new vortex is shed T_vl + 2 (1 - f'')/St after the last
    if separated:
        if tau > t_vl + 2.0 * (1.0 - f2) / strouhal:
            tau = 0.0
        tau += ds
    else:
        tau = 0.0
    cv = cnc * (1.0 - _kirchhoff(f2))
    dcv = cv - s[5]
    fed = vortex and separated and tau <= t_vl and cv * dcv >= 0.0   # while |C_V| grows
    s[3] = s[3] * math.exp(-ds / t_v) + (dcv * math.exp(-0.5 * ds / t_v) if fed else 0.0)
    s[1], s[2], s[4], s[5] = f1, f2, tau, cv
    return f2, tau, s[3], separated


@numba.njit(inline="always")
def _periodic_lag(u, ds, steps, tau, amplitude, out):
    """out += deficiency of the lag (tau half chords) of amplitude * u, started in its periodic
    steady state: y_{-1} = r / (1 - exp(-s_cycle / tau)), r the response over one cycle from 0."""
    s_cycle = 0.0
    y = 0.0
    for i in range(steps):
        s_cycle += ds[i]
        y = _lag(y, amplitude * (u[i] - u[i - 1 if i > 0 else steps - 1]), ds[i], tau)
    y = y / (1.0 - math.exp(-s_cycle / tau))
    for i in range(u.size):
        y = _lag(y, amplitude * (u[i] - u[i - 1 if i > 0 else steps - 1]), ds[i], tau)
        out[i] += y


@numba.njit(inline="always")
def _onset(alpha, ds, steps, ks, cnp, lagged_angle, t_alpha, r0, d_alpha_ds):
    """(crit, x_lag) per sample: the leading edge separates while crit passes Cn1 (Cn2), and f' = f(x_lag).
    L&B 1989: crit = C_N', x_lag = C_N' / C_N_alpha. Sheng, Galbraith & Coton 2008 (low Mach): the angle
    lagged by t_alpha half chords, alpha' - a0 = x_lag, against the critical angle a_ss + d_alpha_ds
    min(|r| / r0, 1), r = d alpha / ds the reduced pitch rate: crit = C_N_alpha (x_lag -+ that offset)."""
    n_t = alpha.size
    if not lagged_angle:
        return cnp, cnp / ks[:, 1]
    x_lag = alpha - ks[:, 0]
    _periodic_lag(alpha, ds, steps, t_alpha, -1.0, x_lag)
    crit = np.empty(n_t)
    for i in range(n_t):
        rate = abs(alpha[i] - alpha[i - 1 if i > 0 else steps - 1]) / ds[i]
        offset = d_alpha_ds * min(rate / r0, 1.0)
        crit[i] = ks[i, 1] * (x_lag[i] - offset if x_lag[i] > 0.0 else x_lag[i] + offset)
    return crit, x_lag


@numba.njit(parallel=True, cache=True)
def kernel(alpha, alpha34, ds, delta, steps, table, lev0, inv_dl, stack, log_re, n_alpha, n_delta,
            alpha_deg0, inv_da, delta0, inv_dd, a1, a2, b1, b2, t_p, t_f, t_v, t_vl, eta, d_f, strouhal,
            x_cp, vortex, lagged_angle, t_alpha, r0, d_alpha_ds, out):
    """All samples of all cases; out[k, case, i] in the order of models.dynamic_stall.OUTPUTS.
    lagged_angle: Sheng et al.'s onset (t_alpha, r0, d_alpha_ds) instead of C_N' > Cn1."""
    n_cases, n_t = alpha.shape
    for c in numba.prange(n_cases):
        ks = np.empty((n_t, table.shape[1]))      # the section's constants at every sample
        eps = np.empty(n_t)
        for i in range(n_t):
            _constants(table, lev0, inv_dl, delta[c, i], ks[i])
            eps[i] = alpha34[c, i] - ks[i, 0]
        # attached flow: Wagner lags of eps (sum in lag), then the pressure lag of C_N^C
        lag = np.zeros(n_t)
        _periodic_lag(eps, ds[c], steps, 1.0 / b1, a1, lag)
        _periodic_lag(eps, ds[c], steps, 1.0 / b2, a2, lag)
        eps_e = eps - lag
        cnc = ks[:, 1] * eps_e
        cnp = cnc.copy()
        _periodic_lag(cnc, ds[c], steps, t_p, -1.0, cnp)
        crit, x_lag = _onset(alpha[c], ds[c], steps, ks, cnp, lagged_angle, t_alpha, r0, d_alpha_ds)
        # stall states: repeat the first cycle until they come back to themselves
        s = np.zeros(6)
        s[1] = s[2] = _f_side(x_lag[0], ks[0])
        s[5] = cnc[0] * (1.0 - _kirchhoff(s[2]))
        before = s.copy()
        for rep in range(MAX_WARM_CYCLES):
            for i in range(steps):
                _stall_step(s, cnc[i], crit[i], x_lag[i], ds[c, i], ks[i], t_f, t_v, t_vl, strouhal, vortex)
            change = np.max(np.abs(s - before))
            before[:] = s
            if change < WARM_TOLERANCE:
                break
        for i in range(n_t):
            k = ks[i]
            x_alpha = alpha[c, i] - k[0]
            f2, tau, cnv, separated = _stall_step(s, cnc[i], crit[i], x_lag[i], ds[c, i], k, t_f, t_v, t_vl, strouhal, vortex)
            ae = k[0] + eps_e[i]
            cl, cd, cm, trust = lookup(stack, log_re, n_alpha, n_delta, alpha_deg0, inv_da, delta0, inv_dd,
                                       ae, delta[c, i], 0.0)
            sa, ca = math.sin(ae), math.cos(ae)
            cn_st, cc_st = cl * ca + cd * sa, cl * sa - cd * ca
            f_st = _f_side(eps_e[i], k)
            cn_f = cn_st + cnc[i] * (_kirchhoff(f2) - _kirchhoff(f_st))
            # dynamic suction (lagged separation) over the static value; it collapses while the
            # leading edge is separated (L&B 1989)
            phi = _collapse(crit[i], f2, f2 - _f_side(x_alpha, k), k, d_f)
            cc_f = cc_st + eta * k[1] * eps_e[i] ** 2 * (math.sqrt(f2) - math.sqrt(f_st)) * phi
            cm_f = cm + _xcp(f_st, k) * cn_st - _xcp(f2, k) * cn_f
            cp_v = x_cp * (1.0 - math.cos(math.pi * min(tau / t_vl, 1.0)))
            out[0, c, i], out[1, c, i], out[2, c, i], out[3, c, i] = ae, cnc[i], cnp[i], f2
            out[4, c, i], out[5, c, i], out[6, c, i] = cn_f, cc_f, cm_f
            out[7, c, i], out[8, c, i], out[9, c, i] = cnv, -cp_v * cnv, tau
            out[10, c, i], out[11, c, i], out[12, c, i], out[13, c, i] = trust, k[10], k[8], k[9]


