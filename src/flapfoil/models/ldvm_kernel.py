"""Compiled march of the LESP-modulated discrete-vortex method (models.ldvm, docs/ldvm.md).

Frame: moving with the foil's mean forward speed, the water streams at +U in x, y up; the
pivot sits at (0, h). Chord unit vectors e_t = (cos theta, -sin theta) (leading to trailing
edge) and e_n = (sin theta, cos theta). The bound vortex sheet of unsteady thin-aerofoil
theory, gamma d(xi) = U c [A_0 (1 + cos t) + sum A_n sin t sin n t] dt with xi = c (1 - cos t) / 2,
is carried at Gauss nodes t_j; free vortices (TEVs, LEVs, far-wake lumps) are Vatistas (n = 2)
cores, circulation counter-clockwise positive. Each step:
  1. the free vortices move one forward-Euler step with the velocity of the previous step;
     those past `far` chords downstream join a lump of their sign (circulation and its centroid
     conserved), lumps past `drop` chords join one far lump per sign (likewise: nothing leaves
     the field, so no load jumps when the wake thins out);
  2. a TEV is placed a third of the way from the trailing edge to the last one (ditto LEV);
  3. the normal wash W = eta' (U cos + h_dot sin + u_t) - U sin + h_dot cos - theta_dot (xi - x_p c)
     + eta_dot - w_n, linear in the new vortices' strengths, gives A_0..A_n by quadrature;
     Kelvin (bound + shed = 0) fixes the TEV; if |A_0| > LESP_crit, A_0 = +-LESP_crit fixes the
     LEV too (two linear equations: the Newton iteration of Ramesh et al. 2014 in one step);
  4. loads from the pressure jump dp = rho (Q_t gamma + d/dt (int_0^xi gamma - L)), Q_t = U cos + h_dot sin
     + u_t, L the LEV circulation shed so far (the potential jump at a shedding leading edge):
     normal force, chordwise force on the camber slopes, suction rho pi c U^2 A_0^2, moment,
     camber power; IMPULSE_X/Y hold rho sum Gamma (y, -x) of every vortex (force = -its rate: a check).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: columns of the per-step output
NORMAL, SUCTION, CHORDWISE, MOMENT, POWER_CAMBER, A0, LEV, BOUND, TEV, COUNT, IMPULSE_X, IMPULSE_Y = range(12)
COLUMNS = 12
TWO_PI = 2.0 * math.pi


@njit(cache=True, fastmath=True, error_model="numpy")
def _induced(x, y, xs, ys, gs, r4, n, u, v):
    """Velocity (u, v) at (x, y) of n Vatistas cores: Gamma (-dy, dx) / (2 pi sqrt(r^4 + r_c^4))."""
    su = 0.0
    sv = 0.0
    for k in range(n):
        dx = x - xs[k]
        dy = y - ys[k]
        r2 = dx * dx + dy * dy
        f = gs[k] / math.sqrt(r2 * r2 + r4[k])
        su -= f * dy
        sv += f * dx
    return u + su / TWO_PI, v + sv / TWO_PI


@njit(cache=True, fastmath=True, error_model="numpy")
def _free_velocities(xs, ys, gs, r4, n, U, us, vs):
    """Velocities of n free cores in one another's field plus the free stream, with the pair core
    (r_i^4 + r_j^4) / 2: symmetric, so each pair's mutual velocities conserve impulse (a core's own
    term is zero: dx = dy = 0). Each core gathers over all n, a loop the compiler vectorises
    (twice the pairs of a loop over each pair once, 3.7x faster)."""
    for k in range(n):
        xk = xs[k]
        yk = ys[k]
        rk = r4[k]
        su = 0.0
        sv = 0.0
        for m in range(n):
            dx = xk - xs[m]
            dy = yk - ys[m]
            r2 = dx * dx + dy * dy
            f = gs[m] / math.sqrt(r2 * r2 + 0.5 * (rk + r4[m]))
            su -= f * dy
            sv += f * dx
        us[k] = U + su / TWO_PI
        vs[k] = sv / TWO_PI


@njit(cache=True, error_model="numpy")
def _absorb(L, k, xs, ys, gs, r4, spread, core):
    """Core k joins lump L (same sign): circulation, its centroid and second moment kept, the
    lump's core sqrt(r_c^2 + spread)."""
    G = gs[L] + gs[k]
    if G == 0.0:   # both without circulation (a foil that sheds none): nothing moves
        return
    px = (gs[L] * xs[L] + gs[k] * xs[k]) / G
    py = (gs[L] * ys[L] + gs[k] * ys[k]) / G
    spread[L] = (gs[L] * (spread[L] + (xs[L] - px) ** 2 + (ys[L] - py) ** 2)
                 + gs[k] * ((xs[k] - px) ** 2 + (ys[k] - py) ** 2)) / G
    xs[L] = px
    ys[L] = py
    gs[L] = G
    r4[L] = (core * core + spread[L]) ** 2


@njit(cache=True, fastmath=True, error_model="numpy")
def _unit(x, y, xv, yv, r4):
    dx = x - xv
    dy = y - yv
    r2 = dx * dx + dy * dy
    f = 1.0 / (TWO_PI * math.sqrt(r2 * r2 + r4))
    return -f * dy, f * dx


@njit(cache=True, error_model="numpy")
def march(t, h, hd, th, thd, dl, dld, U, c, xp, rho, xi, gk, proj, yc, slope, ycint,
          lesp, core, far, lump_radius, drop, yc_area, out, wake):
    """March all samples of one case; per-step loads into out (n_t, COLUMNS). xi: node
    positions / c; gk[k, j] = g_k(t_j) w_j; proj: A_k = sum_j proj[k, j] W_j / U; yc, slope,
    ycint = int_x^1 y_c: the delta = +1 camber line (section frame) at the nodes, yc_area =
    int_0^1 y_c dx. The free
    vortices at the end go into wake (2 n_t + 8, 4): x, y, Gamma, kind (0 TEV, 1 LEV, 2 lump, 3 far
    lump; -1 unused)."""
    n_t = t.size
    nq = xi.size
    nf = gk.shape[0]
    cap = 2 * n_t + 8
    xs = np.empty(cap)
    ys = np.empty(cap)
    gs = np.empty(cap)
    r4 = np.empty(cap)
    kind = np.empty(cap, np.int64)          # 0 TEV, 1 LEV, 2 lump, 3 far lump (one per sign)
    spread = np.zeros(cap)                  # lumps: circulation-weighted second moment / Gamma
    us = np.zeros(cap)
    vs = np.zeros(cap)
    n = 0
    open_lump = np.array([-1, -1])
    far_lump = np.array([-1, -1])
    shed = 0.0
    core4 = core ** 4
    bx = np.empty(nq)
    by = np.empty(nq)
    bg = np.empty(nq)
    bg_prev = np.zeros(nq)
    bg_old = np.zeros(nq)
    bc4 = np.empty(nq)
    ut0 = np.empty(nq)
    wn0 = np.empty(nq)
    utt = np.empty(nq)
    wnt = np.empty(nq)
    utl = np.empty(nq)
    wnl = np.empty(nq)
    w0 = np.empty(nq)
    wt = np.empty(nq)
    wl = np.empty(nq)
    q = np.empty(nq)
    i1_prev = 0.0
    i2_prev = 0.0
    i1_old = 0.0
    i2_old = 0.0
    lev_total = 0.0
    lev_old = 0.0
    lev_last = False
    dt = t[1] - t[0] if n_t > 1 else 1.0
    for s in range(n_t):
        ct = math.cos(th[s])
        st = math.sin(th[s])
        # 1. convect and lump
        if s > 0:
            for k in range(n):
                xs[k] += dt * us[k]
                ys[k] += dt * vs[k]
            m = 0
            for k in range(n):
                if kind[k] < 2 and xs[k] > far * c:
                    side = 0 if gs[k] > 0.0 else 1
                    L = open_lump[side]
                    if L < 0 or spread[L] > (lump_radius * c) ** 2:
                        L = -1
                    if L < 0:
                        kind[k] = 2
                        spread[k] = 0.0
                        open_lump[side] = m
                    else:
                        _absorb(L, k, xs, ys, gs, r4, spread, core)
                        continue
                elif kind[k] == 2 and xs[k] > drop * c:
                    for side in range(2):
                        if open_lump[side] == k:
                            open_lump[side] = -1
                    side = 0 if gs[k] > 0.0 else 1
                    F = far_lump[side]
                    if F < 0:
                        kind[k] = 3
                        far_lump[side] = m
                    else:
                        _absorb(F, k, xs, ys, gs, r4, spread, core)
                        continue
                if m != k:
                    for side in range(2):
                        if open_lump[side] == k:
                            open_lump[side] = m
                        if far_lump[side] == k:
                            far_lump[side] = m
                    xs[m] = xs[k]
                    ys[m] = ys[k]
                    gs[m] = gs[k]
                    r4[m] = r4[k]
                    kind[m] = kind[k]
                    spread[m] = spread[k]
                m += 1
            n = m
        # 2. new vortex positions
        lex = -xp * c * ct
        ley = h[s] + xp * c * st
        tex = (1.0 - xp) * c * ct
        tey = h[s] - (1.0 - xp) * c * st
        last_t = -1
        last_l = -1
        for k in range(n - 1, -1, -1):
            if last_t < 0 and kind[k] == 0:
                last_t = k
            if last_l < 0 and kind[k] == 1:
                last_l = k
            if last_t >= 0 and last_l >= 0:
                break
        if last_t >= 0:
            txv = tex + (xs[last_t] - tex) / 3.0
            tyv = tey + (ys[last_t] - tey) / 3.0
        else:
            txv = tex + 0.5 * U * dt
            tyv = tey
        if lev_last and last_l >= 0:
            lxv = lex + (xs[last_l] - lex) / 3.0
            lyv = ley + (ys[last_l] - ley) / 3.0
        else:                               # at the edge, upstream of every node
            lxv = lex
            lyv = ley
        # 3. normal wash at the nodes, Fourier coefficients, Kelvin and the LESP
        d = dl[s]
        for j in range(nq):
            a = (xi[j] - xp) * c
            bx[j] = a * ct
            by[j] = h[s] - a * st
            u, v = _induced(bx[j], by[j], xs, ys, gs, r4, n, 0.0, 0.0)
            ut0[j] = u * ct - v * st
            wn0[j] = u * st + v * ct
            u, v = _unit(bx[j], by[j], txv, tyv, core4)
            utt[j] = u * ct - v * st
            wnt[j] = u * st + v * ct
            u, v = _unit(bx[j], by[j], lxv, lyv, core4)
            utl[j] = u * ct - v * st
            wnl[j] = u * st + v * ct
            ep = -d * slope[j]
            w0[j] = (ep * (U * ct + hd[s] * st + ut0[j]) - U * st + hd[s] * ct - thd[s] * a
                     - c * dld[s] * yc[j] - wn0[j])
            wt[j] = ep * utt[j] - wnt[j]
            wl[j] = ep * utl[j] - wnl[j]
        a00 = 0.0
        a0t = 0.0
        a0l = 0.0
        a10 = 0.0
        a1t = 0.0
        a1l = 0.0
        for j in range(nq):
            a00 += proj[0, j] * w0[j]
            a0t += proj[0, j] * wt[j]
            a0l += proj[0, j] * wl[j]
            a10 += proj[1, j] * w0[j]
            a1t += proj[1, j] * wt[j]
            a1l += proj[1, j] * wl[j]
        k_b = math.pi * c             # Gamma_b = pi U c (A_0 + A_1 / 2), W / U folded into U
        b0 = k_b * (a00 + 0.5 * a10)
        bt = k_b * (a0t + 0.5 * a1t)
        bl = k_b * (a0l + 0.5 * a1l)
        g_t = (shed - b0) / (bt - 1.0)
        g_l = 0.0
        a_0 = (a00 + g_t * a0t) / U
        if abs(a_0) > lesp:
            target = (lesp if a_0 > 0.0 else -lesp) * U
            # a00 + g_t a0t + g_l a0l = target;  b0 + g_t bt + g_l bl = shed + g_t + g_l
            det = a0t * (bl - 1.0) - a0l * (bt - 1.0)
            g_t = ((target - a00) * (bl - 1.0) - a0l * (shed - b0)) / det
            g_l = (a0t * (shed - b0) - (bt - 1.0) * (target - a00)) / det
            a_0 = target / U
        lev_last = g_l != 0.0
        # 4. bound vortices and loads
        i1 = 0.0
        i2 = 0.0
        sq = 0.0
        sm = 0.0
        sc = 0.0
        sp = 0.0
        ft_dot = 0.0
        pc_dot = 0.0
        for j in range(nq):
            bg[j] = 0.0
        for k in range(nf):
            ak = 0.0
            for j in range(nq):
                ak += proj[k, j] * (w0[j] + g_t * wt[j] + g_l * wl[j])
            for j in range(nq):
                bg[j] += c * ak * gk[k, j]
        ap = xp * c
        for j in range(nq):
            x = xi[j] * c
            q[j] = U * ct + hd[s] * st + ut0[j] + g_t * utt[j] + g_l * utl[j]
            i1 += (c - x) * bg[j]
            i2 += 0.5 * ((c - ap) ** 2 - (x - ap) ** 2) * bg[j]
            sq += q[j] * bg[j]
            sm += (x - ap) * q[j] * bg[j]
            sc += q[j] * (-d * slope[j]) * bg[j]
            sp += q[j] * (-c * dld[s] * yc[j]) * bg[j]
            if s > 1:
                rate = (1.5 * bg[j] - 2.0 * bg_prev[j] + 0.5 * bg_old[j]) / dt
            elif s == 1:
                rate = (bg[j] - bg_prev[j]) / dt
            else:
                rate = 0.0
            if rate != 0.0:
                ft_dot += rate * (-c * d * yc[j])
                pc_dot += rate * (-c * c * dld[s] * ycint[j])
        lev_shed = lev_total + g_l
        if s > 1:                         # second-order backward differences (BDF2)
            d1 = (1.5 * i1 - 2.0 * i1_prev + 0.5 * i1_old) / dt
            d2 = (1.5 * i2 - 2.0 * i2_prev + 0.5 * i2_old) / dt
            dL = (1.5 * lev_shed - 2.0 * lev_total + 0.5 * lev_old) / dt
        elif s == 1:
            d1 = (i1 - i1_prev) / dt
            d2 = (i2 - i2_prev) / dt
            dL = g_l / dt
        else:
            d1 = 0.0
            d2 = 0.0
            dL = 0.0
        # the potential jump at the leading edge is -L (L: the LEV circulation shed so far), so
        # dp gains -rho dL/dt along the whole chord
        out[s, NORMAL] = rho * (sq + d1 - c * dL)
        out[s, SUCTION] = rho * math.pi * c * U * U * a_0 * a_0
        out[s, CHORDWISE] = rho * (-sc + ft_dot)
        out[s, MOMENT] = -rho * (sm + d2 - dL * (0.5 * c * c - ap * c))
        out[s, POWER_CAMBER] = -rho * (sp + pc_dot + dL * c * c * dld[s] * yc_area)
        lev_old = lev_total
        lev_total = lev_shed
        out[s, A0] = a_0
        out[s, LEV] = g_l
        out[s, TEV] = g_t
        i1_old = i1_prev
        i2_old = i2_prev
        i1_prev = i1
        i2_prev = i2
        # the new vortices join the field
        xs[n] = txv
        ys[n] = tyv
        gs[n] = g_t
        r4[n] = core4
        kind[n] = 0
        n += 1
        shed += g_t
        if g_l != 0.0:
            xs[n] = lxv
            ys[n] = lyv
            gs[n] = g_l
            r4[n] = core4
            kind[n] = 1
            n += 1
            shed += g_l
        out[s, BOUND] = shed
        out[s, COUNT] = n
        px = 0.0
        py = 0.0
        for m in range(n):
            px += gs[m] * ys[m]
            py -= gs[m] * xs[m]
        for j in range(nq):
            px -= bg[j] * by[j]
            py += bg[j] * bx[j]
        out[s, IMPULSE_X] = rho * px
        out[s, IMPULSE_Y] = rho * py
        # 5. velocities of the free vortices (free stream + free vortices + bound sheet)
        for j in range(nq):
            bg[j] = -bg[j]                  # counter-clockwise, for the induced velocity
            bc4[j] = core4
        _free_velocities(xs, ys, gs, r4, n, U, us, vs)
        for k in range(n):
            us[k], vs[k] = _induced(xs[k], ys[k], bx, by, bg, bc4, nq, us[k], vs[k])
        for j in range(nq):
            bg_old[j] = bg_prev[j]
            bg_prev[j] = -bg[j]
    for k in range(wake.shape[0]):
        wake[k, 3] = -1.0
    for k in range(n):
        wake[k, 0] = xs[k]
        wake[k, 1] = ys[k]
        wake[k, 2] = gs[k]
        wake[k, 3] = kind[k]
