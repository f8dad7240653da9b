"""Compiled influence sums (numba, cached on disk). All elements in 2D, unit span, CCW positive.

Constant doublet panel A->B of strength mu (Katz & Plotkin eq. 10.28):
    phi(P) = -mu beta / (2 pi),   beta = angle from (A - P) to (B - P) (signed)
it jumps by +mu from its left to its right side and equals a vortex +mu at A and -mu at B.
Constant source panel of strength sigma (Katz & Plotkin eq. 10.19), local (xi, eta):
    phi(P) = sigma / (2 pi) [ (xi ln r_A^2 - (xi - L) ln r_B^2) / 2 - L + eta beta ]
    u_xi = sigma ln(r_A^2 / r_B^2) / (4 pi),   u_eta = sigma beta / (2 pi)
Vortex blob (algebraic core delta, Krasny 1986):
    u = Gamma / (2 pi) (-(y - y_v), x - x_v) / (r^2 + delta^2)

Far field. Elements at least FAR_RATIO radii R from the centre z_c of the group they act on
(or come from) are summed by truncated series in z = x + i y, w = u - i v:
  source panels on points far from the body (multipole, exact moments of each panel at angle a):
    w(z) = sum_k a_k / (z - z_c)^(k+1),  a_k = sigma e^(-i a) [(B - z_c)^(k+1) - (A - z_c)^(k+1)] / (2 pi (k+1))
    error <= Q rho^ORDER / (2 pi r (1 - rho)),  rho = R / r <= 1 / FAR_RATIO,  Q = sum |sigma| L
  doublet segments a->b far from the body on its points (local expansion, s = z - z_c):
    phi = -1/(2 pi) Im[ sum_q M_q Log(B_q / A_q) + sum_k s^k sum_q M_q (A_q^-k - B_q^-k) / k ]
    error <= sum |M_q| rho^(ORDER+1) / (2 pi (ORDER + 1)(1 - rho))
With FAR_RATIO = 1.5 and ORDER = 40 the bounds are 3e-7 Q / (2 pi r) and 5e-9 sum |M_q| / (2 pi).
"""

from __future__ import annotations

import functools
import math
import os
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi
FAR_RATIO = 1.5
ORDER = 40


@njit(cache=True, error_model="numpy")
def panel_matrices(px, py, ax, ay, bx, by, on_panel):
    """Doublet and source potential influence (n_points, n_panels) of unit panels.
    `on_panel`: point i is the midpoint of panel i (i < n_panels); its doublet term takes
    the interior limit beta = pi, i.e. -1/2."""
    n, m = px.size, ax.size
    D = np.empty((n, m))
    S = np.empty((n, m))
    for j in range(m):
        dx, dy = bx[j] - ax[j], by[j] - ay[j]
        L = math.sqrt(dx * dx + dy * dy)
        tx, ty = dx / L, dy / L
        for i in range(n):
            rx, ry = px[i] - ax[j], py[i] - ay[j]
            xi = rx * tx + ry * ty
            eta = -rx * ty + ry * tx
            if on_panel and i == j:
                beta = math.pi
                eta = 0.0
            else:
                qx, qy = bx[j] - px[i], by[j] - py[i]
                beta = math.atan2(ry * qx - rx * qy, -rx * qx - ry * qy)
            D[i, j] = -beta / TWO_PI
            r1 = xi * xi + eta * eta
            r2 = (xi - L) * (xi - L) + eta * eta
            S[i, j] = (0.5 * (xi * math.log(r1) - (xi - L) * math.log(r2)) - L + eta * beta) / TWO_PI
    return D, S


@njit(cache=True, error_model="numpy")
def _segment_distance(cx, cy, ax, ay, bx, by):
    """Distance from (cx, cy) to the segment a-b."""
    dx, dy = bx - ax, by - ay
    d2 = dx * dx + dy * dy
    s = 0.0 if d2 == 0.0 else min(max(((cx - ax) * dx + (cy - ay) * dy) / d2, 0.0), 1.0)
    ex, ey = ax + s * dx - cx, ay + s * dy - cy
    return math.sqrt(ex * ex + ey * ey)


@njit(cache=True, error_model="numpy")
def _add_segment(out, px, py, ax, ay, bx, by, m):
    """out += potential at points of the doublet segment a -> b of strength m."""
    for i in range(px.size):
        rx, ry = ax - px[i], ay - py[i]
        qx, qy = bx - px[i], by - py[i]
        out[i] -= m * math.atan2(rx * qy - ry * qx, rx * qx + ry * qy) / TWO_PI


@njit(cache=True, error_model="numpy")
def segment_potential(px, py, ax, ay, bx, by, wall, has_wall):
    """Potential at points of a unit doublet segment a -> b (and of its image about y = wall)."""
    out = np.zeros(px.size)
    _add_segment(out, px, py, ax, ay, bx, by, 1.0)
    if has_wall:
        _add_segment(out, px, py, ax, 2 * wall - ay, bx, 2 * wall - by, -1.0)
    return out


@njit(cache=True, error_model="numpy")
def chain_potential(px, py, nx, ny, mu, cx, cy, radius):
    """Potential at points of doublet segments node[q+1] -> node[q] with strengths mu[q]
    (q = 0 .. len(mu) - 1; len(nx) = len(mu) + 1). The points lie within `radius` of
    (cx, cy); segments farther than FAR_RATIO * radius from it enter by the local expansion
    (in s / radius)."""
    out = np.zeros(px.size)
    zc = complex(cx, cy)
    coef = np.zeros(ORDER + 1, dtype=np.complex128)
    far = False
    for q in range(mu.size):
        m = mu[q]
        if m == 0.0:
            continue
        ax, ay, bx, by = nx[q + 1], ny[q + 1], nx[q], ny[q]
        if _segment_distance(cx, cy, ax, ay, bx, by) >= FAR_RATIO * radius:
            far = True
            ia, ib = radius / (complex(ax, ay) - zc), radius / (complex(bx, by) - zc)
            r = ia / ib   # B / A
            coef[0] += m * math.atan2(r.imag, r.real)
            pa, pb = ia, ib
            for k in range(1, ORDER + 1):
                coef[k] += m * (pa - pb) / k
                pa *= ia
                pb *= ib
            continue
        _add_segment(out, px, py, ax, ay, bx, by, m)
    if far:
        for i in range(px.size):
            s = (complex(px[i], py[i]) - zc) / radius
            acc = coef[ORDER]
            for k in range(ORDER - 1, 0, -1):
                acc = acc * s + coef[k]
            out[i] -= (coef[0].real + (acc * s).imag) / TWO_PI
    return out


#: Interactions (targets x sources) above which the velocity sums run in parallel threads;
#: below it thread start-up costs more than it saves.
PARALLEL_WORK = 400_000


@njit(cache=True, error_model="numpy")
def source_multipole(ax, ay, bx, by, sigma, cx, cy, radius):
    """Coefficients b_k (k < ORDER) of the complex velocity sum_k b_k zeta^(k+1),
    zeta = radius / (z - z_c), of constant source panels A->B (exact moments of each panel:
    b_k = a_k / radius^(k+1))."""
    zc = complex(cx, cy)
    b = np.zeros(ORDER, dtype=np.complex128)
    for j in range(ax.size):
        A, B = (complex(ax[j], ay[j]) - zc) / radius, (complex(bx[j], by[j]) - zc) / radius
        d = B - A
        e = sigma[j] * abs(d) / d / TWO_PI   # sigma e^(-i alpha) / (2 pi)
        pa, pb = A, B
        for k in range(ORDER):
            b[k] += e * (pb - pa) / (k + 1)
            pa *= A
            pb *= B
    return b


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def _rows(lo, hi, px, py, vx, vy, g, core2, nx, ny, sigma, cx, cy, radius, coef, u, v):
    """Add to u, v (rows lo..hi-1) the velocity of blobs g / (2 pi) at (vx, vy) and of the
    source panels between the nodes (nx, ny) (closed form near, multipole `coef` far)."""
    zc = complex(cx, cy)
    for i in range(lo, hi):
        su, sv = 0.0, 0.0
        for j in range(vx.size):
            dx, dy = px[i] - vx[j], py[i] - vy[j]
            k = g[j] / (dx * dx + dy * dy + core2)
            su -= k * dy
            sv += k * dx
        z = complex(px[i], py[i]) - zc
        if abs(z) >= FAR_RATIO * radius:
            iz = radius / z
            acc = coef[ORDER - 1]
            for k in range(ORDER - 2, -1, -1):
                acc = acc * iz + coef[k]
            w = acc * iz
            su += w.real
            sv -= w.imag
        else:
            for j in range(sigma.size):
                dx, dy = nx[j + 1] - nx[j], ny[j + 1] - ny[j]
                L = math.sqrt(dx * dx + dy * dy)
                tx, ty = dx / L, dy / L
                rx, ry = px[i] - nx[j], py[i] - ny[j]
                qx, qy = nx[j + 1] - px[i], ny[j + 1] - py[i]
                r1 = rx * rx + ry * ry
                r2 = qx * qx + qy * qy
                if r1 < 1e-30 or r2 < 1e-30:
                    continue
                beta = math.atan2(ry * qx - rx * qy, -rx * qx - ry * qy)
                uxi = sigma[j] * math.log(r1 / r2) / (2.0 * TWO_PI)
                ueta = sigma[j] * beta / TWO_PI
                su += uxi * tx - ueta * ty
                sv += uxi * ty + ueta * tx
        u[i] += su
        v[i] += sv


@njit(cache=True, error_model="numpy")
def bounds(x, y):
    """Centre of the points' bounding box and their largest distance from it."""
    cx, cy = 0.5 * (x.min() + x.max()), 0.5 * (y.min() + y.max())
    return cx, cy, np.sqrt(np.max((x - cx) ** 2 + (y - cy) ** 2))


@njit(cache=True, error_model="numpy")
def _far_field(nx, ny, sigma):
    """Centre and radius of the nodes (bounds), and the panels' source multipole about it."""
    cx, cy, radius = bounds(nx, ny)
    return cx, cy, radius, source_multipole(nx[:-1], ny[:-1], nx[1:], ny[1:], sigma, cx, cy, radius)


@njit(cache=True, error_model="numpy")
def _vortices(bx, by, mu, wx, wy, wm):
    """Vortex blobs of a body and its wake: body corners 1..n-1 (Gamma = mu_j - mu_(j-1);
    the trailing-edge corner cancels with the newest wake segment) and wake nodes
    (Gamma_q = M_(q-1) - M_q), as one set: x, y, Gamma / (2 pi)."""
    nb, nw = mu.size - 1, wm.size
    x, y, g = np.empty(nb + nw), np.empty(nb + nw), np.empty(nb + nw)
    for j in range(nb):
        x[j], y[j], g[j] = bx[j + 1], by[j + 1], (mu[j + 1] - mu[j]) / TWO_PI
    prev = 0.0
    for q in range(nw):
        x[nb + q], y[nb + q], g[nb + q] = wx[q], wy[q], (prev - wm[q]) / TWO_PI
        prev = wm[q]
    return x, y, g


@njit(cache=True, error_model="numpy")
def _sets(bx, by, mu, sigma, wx, wy, wm, wall, has_wall):
    """Vortex sets and source far fields of the body (and of its mirror image about y = wall:
    vortices with opposite sign, sources with the same sign)."""
    vx, vy, g = _vortices(bx, by, mu, wx, wy, wm)
    cx, cy, radius, coef = _far_field(bx, by, sigma)
    iby = 2 * wall - by
    icx, icy, iradius, icoef = _far_field(bx, iby, sigma) if has_wall else (cx, cy, radius, coef)
    return vx, vy, g, cx, cy, radius, coef, 2 * wall - vy, -g, iby, icx, icy, iradius, icoef


@njit(cache=True, error_model="numpy", nogil=True)
def _velocity_rows(px, py, bx, by, mu, sigma, wx, wy, wm, core2, wall, has_wall, u, v):
    vx, vy, g, cx, cy, r, c, ivy, ig, iby, icx, icy, ir, ic = _sets(bx, by, mu, sigma, wx, wy, wm, wall, has_wall)
    _rows(0, px.size, px, py, vx, vy, g, core2, bx, by, sigma, cx, cy, r, c, u, v)
    if has_wall:
        _rows(0, px.size, px, py, vx, ivy, ig, core2, bx, iby, sigma, icx, icy, ir, ic, u, v)


@functools.cache
def _pool(threads: int, pid: int) -> ThreadPoolExecutor:
    """One pool per thread count and process (a forked child has none of its parent's threads)."""
    return ThreadPoolExecutor(threads, thread_name_prefix="flapfoil-velocity")


def velocity(px, py, bx, by, mu, sigma, wx, wy, wm, core2, wall=None):
    """Perturbation velocity (u, v) at points of a body (nodes bx, by; doublets mu as corner
    vortices, sources sigma: closed form near, multipole beyond FAR_RATIO radii) and its wake
    (nodes wx, wy, segment strengths wm) as blobs of core^2 = core2, and of their images
    about y = wall. Beyond PARALLEL_WORK interactions, row slices run on numba's thread count
    of threads, each through the same compiled kernel: the sums are bitwise those of one call."""
    u, v = np.zeros(px.size), np.zeros(px.size)
    sources = (bx, by, mu, sigma, wx, wy, wm, core2, 0.0 if wall is None else float(wall), wall is not None)
    threads = numba.get_num_threads()
    if threads == 1 or px.size * (mu.size + wm.size) <= PARALLEL_WORK:
        _velocity_rows(px, py, *sources, u, v)
        return u, v
    edges = np.linspace(0, px.size, threads + 1).astype(int)

    def rows(lo, hi):
        _velocity_rows(px[lo:hi], py[lo:hi], *sources, u[lo:hi], v[lo:hi])

    list(_pool(threads, os.getpid()).map(rows, edges[:-1], edges[1:]))
    return u, v
