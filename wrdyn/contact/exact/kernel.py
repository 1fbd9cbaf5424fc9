"""njit kernel: Kalker's exact theory for one gap grid in a single compiled call.

:func:`exact_solve` runs the whole exact solution (influence kernels, FFT plan, normal problem
by Polonsky-Keer, steady rolling by the active-set solver of :mod:`steady_rolling`) on
caller-allocated workspace (:func:`workspace`, sized for the largest grid), so that Python, the
wheelset kernel and compiled batch loops call the same code. The grid's influence setup is kept
in the workspace and rebuilt only when the grid (nx, ny, dx, dy, G, nu) changes.

Outputs: grids p, qx, qy, sx, sy, stick [nx, ny] (views the caller passes), and
out[EX_SIZE]: Fn, Fx, Fy, Mz, penetration, area, pmax, normal iterations, tangential
iterations, products, edge flag (patch touches the grid edge), dense route flag.
"""
import math

import numpy as np

from ...kernels import kernel
from ...kernels.fft import fft2, next_pow2, next_pow2_k, plan_into
from ...kernels.status import BAD_INPUT, NO_CONTACT
from ..kalker_coefficients import kalker_cij, table
from .convolution import FFT_MIN, place_kernel
from .influence import build_kernels
from .normal import dense_matrix, polonsky_keer
from .steady_rolling import (DENSE_MAX, NEWTON_MAX, build_operator, difference_kernels,
                             steady_rolling)

EX_FN, EX_FX, EX_FY, EX_MZ, EX_PEN, EX_AREA, EX_PMAX, EX_NIT, EX_TIT, EX_OPS, EX_EDGE, \
    EX_DENSE = range(12)
EX_SIZE = 12
GMRES_M = 40
DENSE_NORMAL_MAX = 450    # grid elements: dense normal influence matrix below this (measured:
                          # faster than direct sums at 16^2 and 20^2, slower from 24^2)


def workspace(nx_max, ny_max):
    """Arrays for :func:`exact_solve` on grids up to nx_max x ny_max (a tuple; reusable)."""
    nx_max, ny_max = int(nx_max), int(ny_max)
    nk = (2 * nx_max + 1) * (2 * ny_max - 1)
    p0, p1 = next_pow2(2 * nx_max), next_pow2(2 * ny_max)
    pm = max(p0, p1)
    n = nx_max * ny_max
    cap = n
    capd = min(cap, DENSE_MAX)
    nd = min(n, DENSE_NORMAL_MAX)
    return (np.full(8, -1.0),                                   # 0 key of the built grid
            np.zeros((4, nk)),                                   # 1 offset kernels
            np.zeros((4, p0 * p1), np.complex128),               # 2 kernel transforms
            np.zeros((3, 2 * nx_max * (2 * ny_max - 1))),        # 3 difference kernels
            np.zeros((2, pm), np.int64),                         # 4 bit reversal
            np.zeros((2, pm // 2 + 1), np.complex128),           # 5 twiddles
            np.zeros(p0 * p1, np.complex128),                    # 6 FFT buffer
            np.zeros(pm, np.complex128),                         # 7 column buffer
            np.zeros(pm, np.complex128),                         # 8 row buffer
            np.zeros(nd * nd),                                   # 9 dense normal matrix
            np.zeros((7, n)),                                    # 10 normal grids
            np.zeros((2, n)), np.zeros((2, (nx_max + 1) * ny_max)),   # 11, 12 tangential grids
            np.zeros(4 * capd * capd), np.zeros(4 * capd * capd, np.float32),  # 13, 14 T, T32
            np.zeros(2 * cap), np.zeros(2 * cap, np.float32), np.zeros(2 * cap, np.float32),  # 15-17
            np.zeros(cap + (nx_max + 1) * ny_max, np.int64),     # 18 iw
            np.zeros(33 * cap + 3 * (GMRES_M + 1)),               # 19 fw
            np.zeros((GMRES_M + 1) * 2 * cap),                    # 20 Krylov basis
            np.zeros((GMRES_M + 1, GMRES_M)),                     # 21 Hessenberg
            np.zeros((2, cap), np.int64),                         # 22 contact element indices
            np.zeros(16),                                         # 23 info scratch
            *table())                                             # 24, 25 Kalker's Table E.3


@kernel
def _setup(nx, ny, dx, dy, G, nu, ws, order=1, need_fft=True):
    """Build kernels, the difference kernels of the slip's order (steady_rolling) and the
    dense normal matrix unless already built for this grid; the FFT plan and the kernels'
    transforms too when need_fft (a route by FFT is possible on this grid: building them
    costs more than a small grid's whole solve). key[7]: transforms built for the key."""
    key = ws[0]
    nk = (2 * nx + 1) * (2 * ny - 1)
    kb = ws[1]
    if not (key[0] == nx and key[1] == ny and key[2] == dx and key[3] == dy and key[4] == G
            and key[5] == nu and key[6] == order):
        kzz = kb[0][:nk].reshape((2 * nx + 1, 2 * ny - 1))
        kxx = kb[1][:nk].reshape((2 * nx + 1, 2 * ny - 1))
        kyy = kb[2][:nk].reshape((2 * nx + 1, 2 * ny - 1))
        kxy = kb[3][:nk].reshape((2 * nx + 1, 2 * ny - 1))
        build_kernels(nx, ny, dx, dy, G, nu, kzz, kxx, kyy, kxy,
                      ws[19][:16 * ny].reshape((2, 4, 2 * ny)))
        nd = 2 * nx * (2 * ny - 1)
        difference_kernels(nx, ny, dx, kxx, kyy, kxy,
                           ws[3][0][:nd].reshape((2 * nx, 2 * ny - 1)),
                           ws[3][1][:nd].reshape((2 * nx, 2 * ny - 1)),
                           ws[3][2][:nd].reshape((2 * nx, 2 * ny - 1)), order)
        n = nx * ny
        if n <= DENSE_NORMAL_MAX:
            dense_matrix(kzz, nx, ny, ws[9][:n * n].reshape((n, n)))
        key[0] = nx
        key[1] = ny
        key[2] = dx
        key[3] = dy
        key[4] = G
        key[5] = nu
        key[6] = order
        key[7] = 0.0
    if need_fft and key[7] != 1.0:
        p0 = next_pow2_k(2 * nx)
        p1 = next_pow2_k(2 * ny)
        rev0 = ws[4][0][:p0]
        rev1 = ws[4][1][:p1]
        tw0 = ws[5][0][:max(p0 // 2, 1)]
        tw1 = ws[5][1][:max(p1 // 2, 1)]
        plan_into(p0, rev0, tw0)
        plan_into(p1, rev1, tw1)
        col = ws[7][:p0]
        for m in range(4):
            kh = ws[2][m][:p0 * p1].reshape((p0, p1))
            src = kb[m][:nk].reshape((2 * nx + 1, 2 * ny - 1))
            place_kernel(src, nx, ny, kh)
            fft2(kh, rev0, tw0, rev1, tw1, False, col)
        key[7] = 1.0


@kernel
def exact_solve(gap, dx, dy, G, nu, force_mode, target, xi, eta, phi, mu, normal_tol,
                tangential_tol, max_iter, dense_max, warm, spin_shift, ws, p, qx, qy, sx, sy,
                stick, out, order=1):
    """Exact solution on gap[nx, ny] [m] (spacings dx, dy [m]); G [Pa], nu [-];
    force_mode: target is the normal force [N], else the penetration [m]; dense_max: largest
    contact-element count for the dense steady-rolling operator (0: always FFT); warm: p and
    qx, qy hold a previous solution on this grid to start the normal and tangential problems
    from (tractions all zero: a pressure only; the tangential problem then starts cold);
    spin_shift: see :data:`steady_rolling.SPIN_SHIFT`; order: the slip's upstream difference,
    1 (CONTACT's) or 2 (second order, :mod:`steady_rolling`; the spin shift is then 0).
    Writes the grids and out (see the module doc); returns the status of the worse of the two
    problems."""
    nx, ny = gap.shape
    for k in range(EX_SIZE):
        out[k] = 0.0
    if nx * ny > ws[10].shape[1] or nx < 2 or ny < 2:
        return BAD_INPUT
    n = nx * ny
    # an FFT route is possible: the normal problem above the dense matrix's size, steady
    # rolling when the contact set may exceed the dense operator's
    need_fft = n > DENSE_NORMAL_MAX or n > min(dense_max, DENSE_MAX)
    _setup(nx, ny, dx, dy, G, nu, ws, order, need_fft)
    nk = (2 * nx + 1) * (2 * ny - 1)
    p0 = next_pow2_k(2 * nx)
    p1 = next_pow2_k(2 * ny)
    kzz = ws[1][0][:nk].reshape((2 * nx + 1, 2 * ny - 1))
    kxx = ws[1][1][:nk].reshape((2 * nx + 1, 2 * ny - 1))
    kyy = ws[1][2][:nk].reshape((2 * nx + 1, 2 * ny - 1))
    hzz = ws[2][0][:p0 * p1].reshape((p0, p1))
    hxx = ws[2][1][:p0 * p1].reshape((p0, p1))
    hyy = ws[2][2][:p0 * p1].reshape((p0, p1))
    hxy = ws[2][3][:p0 * p1].reshape((p0, p1))
    nd = 2 * nx * (2 * ny - 1)
    dxx = ws[3][0][:nd].reshape((2 * nx, 2 * ny - 1))
    dyy = ws[3][1][:nd].reshape((2 * nx, 2 * ny - 1))
    dxy = ws[3][2][:nd].reshape((2 * nx, 2 * ny - 1))
    rev0 = ws[4][0][:p0]
    rev1 = ws[4][1][:p1]
    tw0 = ws[5][0][:max(p0 // 2, 1)]
    tw1 = ws[5][1][:max(p1 // 2, 1)]
    buf = ws[6][:p0 * p1].reshape((p0, p1))
    col = ws[7][:p0]
    row = ws[8][:p1]
    if n <= DENSE_NORMAL_MAX:
        dense = ws[9][:n * n].reshape((n, n))
    else:
        dense = ws[9][:1].reshape((1, 1))
    fft = n >= FFT_MIN
    ng = ws[10]
    u = ng[0][:n].reshape((nx, ny))
    g = ng[1][:n].reshape((nx, ny))
    t = ng[2][:n].reshape((nx, ny))
    r = ng[3][:n].reshape((nx, ny))
    c = ng[4][:n].reshape((nx, ny))
    po = ng[5][:n].reshape((nx, ny))
    ninfo = ws[23][:3]
    st = polonsky_keer(gap, dx, dy, kzz, hzz, rev0, tw0, rev1, tw1, buf, col, fft, force_mode,
                       target, normal_tol, max_iter, p, u, g, t, r, c, po, ninfo, dense, row,
                       warm)
    out[EX_PEN] = ninfo[0]
    out[EX_NIT] = ninfo[1]
    if warm:                    # a start without tractions is a pressure start only
        warm = False
        for i in range(nx):
            for j in range(ny):
                if qx[i, j] != 0.0 or qy[i, j] != 0.0:
                    warm = True
    for i in range(nx):
        for j in range(ny):
            if not warm:
                qx[i, j] = 0.0
                qy[i, j] = 0.0
            sx[i, j] = 0.0
            sy[i, j] = 0.0
            stick[i, j] = 0.0
    da = dx * dy
    nc = 0
    fn = 0.0
    pmax = 0.0
    for i in range(nx):
        for j in range(ny):
            if p[i, j] > 0.0:
                nc += 1
                fn += p[i, j]
                pmax = max(pmax, p[i, j])
    if st == NO_CONTACT or nc == 0:
        return NO_CONTACT
    out[EX_FN] = fn * da
    out[EX_AREA] = nc * da
    out[EX_PMAX] = pmax
    edge = 0.0
    for i in range(nx):
        if p[i, 0] > 0.0 or p[i, ny - 1] > 0.0:
            edge = 1.0
    for j in range(ny):
        if p[0, j] > 0.0 or p[nx - 1, j] > 0.0:
            edge = 1.0
    out[EX_EDGE] = edge
    x0 = -(nx - 1) * 0.5 * dx
    y0 = -(ny - 1) * 0.5 * dy
    if xi == 0.0 and eta == 0.0 and phi == 0.0:
        for i in range(nx):
            for j in range(ny):
                qx[i, j] = 0.0
                qy[i, j] = 0.0
                if p[i, j] > 0.0:
                    stick[i, j] = 1.0
        return st
    # contact elements, front (large x) first; preconditioner flexibilities: FASTSIM's for
    # the contact set's equivalent ellipse
    ci = ws[22][0][:nc]
    cj = ws[22][1][:nc]
    a = 0
    for i in range(nx - 1, -1, -1):
        for j in range(ny):
            if p[i, j] > 0.0:
                ci[a] = i
                cj[a] = j
                a += 1
    colmax = 0
    for j in range(ny):
        m = 0
        for i in range(nx):
            if p[i, j] > 0.0:
                m += 1
        colmax = max(colmax, m)
    a_e = 0.5 * dx * colmax
    b_e = nc * da / (math.pi * a_e)
    c3 = ws[23][3:6]
    kalker_cij(a_e / b_e, nu, ws[24], ws[25], c3)
    lx = 8.0 * a_e / (3.0 * G * c3[0])
    ly = 8.0 * a_e / (3.0 * G * c3[1])
    n2 = 2 * nc
    dense_t = nc <= min(dense_max, DENSE_MAX)
    tg = ws[11]
    tu = ws[12]
    gq0 = tg[0][:n].reshape((nx, ny))
    gq1 = tg[1][:n].reshape((nx, ny))
    gu0 = tu[0][:(nx + 1) * ny].reshape((nx + 1, ny))
    gu1 = tu[1][:(nx + 1) * ny].reshape((nx + 1, ny))
    tdiag = ws[15][:n2]
    if dense_t:
        T = ws[13][:n2 * n2].reshape((n2, n2))
        T32 = ws[14][:n2 * n2].reshape((n2, n2))
        build_operator(ci, cj, nc, nx, ny, dxx, dyy, dxy, T, T32)
        for k in range(n2):
            tdiag[k] = T[k, k]
    else:
        T = ws[13][:1].reshape((1, 1))
        T32 = ws[14][:1].reshape((1, 1))
        cx = nx
        cy = ny - 1
        dgx = dxx[cx, cy]
        dgy = dyy[cx, cy]
        for k in range(nc):
            tdiag[2 * k] = dgx
            tdiag[2 * k + 1] = dgy
    pk = (not dense_t, ci, cj, dx, gq0, gq1, gu0, gu1, hxx, hyy, hxy, rev0, tw0, rev1, tw1,
          buf, col, order)
    tinfo = ws[23][8:16]
    m1 = GMRES_M + 1
    shift = spin_shift if order == 1 else 0.0
    nmax = min(max_iter, NEWTON_MAX)
    st_t = steady_rolling(
        p, dx, dy, T, T32, tdiag, ws[16][:n2], ws[17][:n2], ci, cj, nc, lx, ly, xi, eta, phi,
        mu, shift, tangential_tol, nmax, warm, qx, qy, sx, sy, stick, ws[18], ws[19],
        ws[20][:m1 * n2].reshape((m1, n2)), ws[21], tinfo, pk, order)
    out[EX_TIT] = tinfo[0]
    out[EX_OPS] = tinfo[2]
    out[EX_DENSE] = 1.0 if dense_t else 0.0
    fx = 0.0
    fy = 0.0
    mz = 0.0
    for i in range(nx):
        x = x0 + i * dx
        for j in range(ny):
            y = y0 + j * dy
            fx += qx[i, j]
            fy += qy[i, j]
            mz += x * qy[i, j] - y * qx[i, j]
    out[EX_FX] = fx * da
    out[EX_FY] = fy * da
    out[EX_MZ] = mz * da
    return max(st, st_t)
