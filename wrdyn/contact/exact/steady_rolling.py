"""njit kernel: steady rolling with Coulomb friction on the half-space (seed eq. 17-19),
Kalker's exact theory discretised as in CONTACT, by a damped semismooth Newton method.

Unknown: traction q = (qx, qy) on the wheel in every element of the contact area (p > 0).
Slip per unit rolling speed (material flows from the leading edge at large x toward -x):

    s_I = w_I + (u_I - u_I+) / hx,     w = (xi - phi y, eta + phi x),

with I+ the element upstream of I (x + hx) and u = A q the tangential displacement difference
(offset kernels of :mod:`influence`), i.e. s = w + T q with T = D A. Conditions: adhesion
s_I = 0 with |q_I| <= mu p_I, or slip |q_I| = mu p_I with q_I opposite to s_I.

The operator ``T = D A`` over the contact area is applied either as a dense matrix (at most
``DENSE_MAX`` contact elements: formed once, loop products (kernels.linalg), float32 for Krylov
steps) or as the packed FFT product on the grid followed by the upstream differences (larger
patches); the slip is ``s = w + T q``.

The Coulomb conditions of all elements at once are the fixed point of a projection,

    F(q) = q - Proj_g(q - rho s(q)) = 0,     g_I = mu p_I,  rho_I = 2 / (T_xx,II + T_yy,II)

(adhesion where |q - rho s| <= g, i.e. s = 0; slip elsewhere, q on the bound and opposite to
s; rho must be one scalar per element, or the projection turns q away from -s). F is semismooth; each Newton step solves ``J d = -F`` with its generalised Jacobian
``J v = v - dP (v - rho T v)`` (dP = I in adhesion, g/|z| (I - z z^T/|z|^2) in slip) by GMRES
(float32 products, forcing 1e-2), right-preconditioned by the same Jacobian with T replaced
by its self and upstream coefficients (T_{I,I+} = -T_{I,I}, both taken as 1/rho), a forward
substitution along the rolling lines: x_I = r_I + dP_I x_{I+}. A backtracking line search on
|F| makes it converge from any start (measured: 4-9 steps from the simplified theory's start,
large slip areas with spin included); the slip and adhesion sets follow from F, so no
active-set loop can cycle.

The earlier active-set solver (GMRES on the adhesion set, Jacobi-type local Coulomb updates,
Newton once the sets held still) cycled between sets when spin made the slip area large
(40 x 40, phi = 0.625 1/m: not converged, Fy half the converged value).

Rigid slip of the spin term: the discrete slip of element I is the upstream difference over
[x_I, x_I + hx]; the rigid slip eta + phi x is taken at x_I + hx / 6 (``SPIN_SHIFT``, the
default of CONTACT, Vollebregt, whose source calls its factor facphi). At the element centre (what was done
before) the spin-induced Fy of an 11 x 11 grid was 10-12 % small and converged only slowly;
benchmarks/spin_discretisation.py measures the coarse-grid error against the refined limit
for shifts 0, 1/6, 1/2.

Second order (``order=2``, SECOND_ORDER): the upstream difference above is CONTACT's, and it
makes the forces first order in hx (the slip is the difference quotient at x_I + hx/2, the
traction bound at x_I). The option replaces it by the second-order upstream difference at
x_I, s_I = w_I + (3 u_I - 4 u_I+ + u_I++) / (2 hx) (BDF2: steady rolling is the transient
problem at the time step hx / V, and this is that problem's two-step backward difference
formula), with the rigid slip at x_I (no spin shift). The contact set never reaches the grid's
first and last rows (an edge patch is flagged and the grid grown), so I++ is on the grid.
"""
import math

from ...kernels import kernel
from ...kernels.linalg import matvec_t
from ...kernels.gmres import arnoldi_step, finish_cycle, givens_update, start_cycle
from .convolution import conv_fft_pair

from ...kernels.status import NOT_CONVERGED, OK

DENSE_MAX = 500       # contact elements (T: 2 n_c x 2 n_c doubles, 8 MB); measured: 4x faster
                      # than the FFT route at 20 x 20, no gain at 32 x 32
SPIN_SHIFT = 1.0 / 6.0   # upstream shift of x in the spin's rigid slip, in elements
SECOND_ORDER = 2      # ``order`` of the second-order slip difference (module doc)
FORCING = 1e-2        # relative GMRES tolerance per Newton step
LINE_SEARCH = 30      # halvings of the Newton step at most
NEWTON_MAX = 60       # Newton steps at most


@kernel
def difference_kernels(nx, ny, hx, kxx, kyy, kxy, dxx, dyy, dxy, order=1):
    """d[di, dj] = (K[di] - K[di + 1]) / hx for the x offsets -nx..nx-1 (the steady operator's
    offset kernels: T[I, J] = d(I - J)); order 2: the second-order upstream difference
    (3 K[di] - 4 K[di + 1] + K[di + 2]) / (2 hx) (see SECOND_ORDER), first order at the
    last offset (only reached by a patch at the grid's edge)."""
    for a in range(2 * nx):
        second = order == 2 and a + 2 <= 2 * nx
        for b in range(2 * ny - 1):
            if second:
                dxx[a, b] = (3.0 * kxx[a, b] - 4.0 * kxx[a + 1, b] + kxx[a + 2, b]) / (2.0 * hx)
                dyy[a, b] = (3.0 * kyy[a, b] - 4.0 * kyy[a + 1, b] + kyy[a + 2, b]) / (2.0 * hx)
                dxy[a, b] = (3.0 * kxy[a, b] - 4.0 * kxy[a + 1, b] + kxy[a + 2, b]) / (2.0 * hx)
            else:
                dxx[a, b] = (kxx[a, b] - kxx[a + 1, b]) / hx
                dyy[a, b] = (kyy[a, b] - kyy[a + 1, b]) / hx
                dxy[a, b] = (kxy[a, b] - kxy[a + 1, b]) / hx


@kernel
def build_operator(ci, cj, nc, nx, ny, dxx, dyy, dxy, T, T32):
    """The operator over the nc contact elements, stored TRANSPOSED for the loop products:
    T[2b+d, 2a+c] = d_cd(I_a - J_b); and its float32 copy."""
    for a in range(nc):
        ia = ci[a] + nx
        ja = cj[a] + ny - 1
        for b in range(nc):
            di = ia - ci[b]
            dj = ja - cj[b]
            vxx = dxx[di, dj]
            vxy = dxy[di, dj]
            vyy = dyy[di, dj]
            T[2 * b, 2 * a] = vxx
            T[2 * b + 1, 2 * a] = vxy
            T[2 * b, 2 * a + 1] = vxy
            T[2 * b + 1, 2 * a + 1] = vyy
            T32[2 * b, 2 * a] = vxx
            T32[2 * b + 1, 2 * a] = vxy
            T32[2 * b, 2 * a + 1] = vxy
            T32[2 * b + 1, 2 * a + 1] = vyy


@kernel
def _dot(T, T32, v, r, v32, r32, single, pk):
    """r = T v over the contact elements: the dense operator (float32 when single is set), or,
    on the FFT route (pk[0] set), the packed FFT product on the grid and its upstream
    differences. pk = (fft, ci, cj, hx, qx, qy, ux, uy, khx, khy, khxy, rev0, tw0, rev1, tw1,
    buf, col, order)."""
    if pk[0]:
        fft, ci, cj, hx, qxg, qyg, uxg, uyg, khx, khy, khxy, rev0, tw0, rev1, tw1, buf, col, \
            order = pk
        nx, ny = qxg.shape
        for i in range(nx):
            for j in range(ny):
                qxg[i, j] = 0.0
                qyg[i, j] = 0.0
        nc = ci.shape[0]
        for a in range(nc):
            qxg[ci[a], cj[a]] = v[2 * a]
            qyg[ci[a], cj[a]] = v[2 * a + 1]
        conv_fft_pair(qxg, qyg, khx, khy, khxy, rev0, tw0, rev1, tw1, buf, col, uxg, uyg)
        for a in range(nc):
            i = ci[a]
            j = cj[a]
            if order == 2 and i + 2 <= nx:
                r[2 * a] = (3.0 * uxg[i, j] - 4.0 * uxg[i + 1, j] + uxg[i + 2, j]) / (2.0 * hx)
                r[2 * a + 1] = (3.0 * uyg[i, j] - 4.0 * uyg[i + 1, j] + uyg[i + 2, j]) / (2.0 * hx)
            else:
                r[2 * a] = (uxg[i, j] - uxg[i + 1, j]) / hx
                r[2 * a + 1] = (uyg[i, j] - uyg[i + 1, j]) / hx
    elif single:
        for k in range(v.shape[0]):
            v32[k] = v[k]
        matvec_t(T32, v32, r32, v.shape[0])
        for k in range(v.shape[0]):
            r[k] = r32[k]
    else:
        matvec_t(T, v, r, v.shape[0])


@kernel
def _residual(T, T32, q, wr, rho, gb, nc, F, s, z, rbuf, v32, r32, pk):
    """s = w + T q (double precision), z = q - rho s, F = q - Proj_g(z).
    Returns (|F|_2^2, max |F_c|)."""
    _dot(T, T32, q, rbuf, v32, r32, False, pk)
    f2 = 0.0
    fm = 0.0
    for a in range(nc):
        sx = wr[2 * a] + rbuf[2 * a]
        sy = wr[2 * a + 1] + rbuf[2 * a + 1]
        s[2 * a] = sx
        s[2 * a + 1] = sy
        zx = q[2 * a] - rho[a] * sx
        zy = q[2 * a + 1] - rho[a] * sy
        z[2 * a] = zx
        z[2 * a + 1] = zy
        nz = math.sqrt(zx * zx + zy * zy)
        if nz > gb[a]:
            f = gb[a] / nz
            zx *= f
            zy *= f
        fx = q[2 * a] - zx
        fy = q[2 * a + 1] - zy
        F[2 * a] = fx
        F[2 * a + 1] = fy
        f2 += fx * fx + fy * fy
        fm = max(fm, abs(fx), abs(fy))
    return f2, fm


@kernel
def _jacobian_parts(z, gb, nc, dP):
    """dP[3a:3a+3] = (xx, xy, yy) of the projection's derivative at z_a (identity in adhesion)."""
    for a in range(nc):
        zx = z[2 * a]
        zy = z[2 * a + 1]
        nz = math.sqrt(zx * zx + zy * zy)
        if nz <= gb[a]:
            dP[3 * a] = 1.0
            dP[3 * a + 1] = 0.0
            dP[3 * a + 2] = 1.0
        else:
            f = gb[a] / nz
            ex = zx / nz
            ey = zy / nz
            dP[3 * a] = f * (1.0 - ex * ex)
            dP[3 * a + 1] = -f * ex * ey
            dP[3 * a + 2] = f * (1.0 - ey * ey)


@kernel
def _prec_solve(r, x, nc, up, dP, order):
    """x = M^-1 r, M the Jacobian with T replaced by its self and upstream coefficients:
    forward substitution front first, x_a = r_a + dP_a x_up(a); second order (the
    difference's weights 3/2, -2, 1/2 relative to the self one): x_a = r_a +
    dP_a (4/3 x_up(a) - 1/3 x_up(up(a)))."""
    for a in range(nc):
        xx = r[2 * a]
        xy = r[2 * a + 1]
        u = up[a]
        if u >= 0:
            ux = x[2 * u]
            uy = x[2 * u + 1]
            if order == 2:
                ux *= 4.0 / 3.0
                uy *= 4.0 / 3.0
                u2 = up[u]
                if u2 >= 0:
                    ux -= x[2 * u2] / 3.0
                    uy -= x[2 * u2 + 1] / 3.0
            xx += dP[3 * a] * ux + dP[3 * a + 1] * uy
            xy += dP[3 * a + 1] * ux + dP[3 * a + 2] * uy
        x[2 * a] = xx
        x[2 * a + 1] = xy


@kernel
def _jacobian_apply(v, out, nc, rho, dP, T, T32, rbuf, v32, r32, pk):
    """out = J v = v - dP (v - rho T v), products in float32 on the dense route."""
    _dot(T, T32, v, rbuf, v32, r32, True, pk)
    for a in range(nc):
        rx = v[2 * a] - rho[a] * rbuf[2 * a]
        ry = v[2 * a + 1] - rho[a] * rbuf[2 * a + 1]
        out[2 * a] = v[2 * a] - (dP[3 * a] * rx + dP[3 * a + 1] * ry)
        out[2 * a + 1] = v[2 * a + 1] - (dP[3 * a + 1] * rx + dP[3 * a + 2] * ry)


@kernel
def _newton_direction(F, d, nc, up, rho, dP, T, T32, V, H, cs, sn, g, y, zb, w, rbuf, v32,
                      r32, ops, max_steps, pk, order):
    """d = -J^-1 F by right-preconditioned restarted GMRES to |residual| <= FORCING |F|."""
    n = 2 * nc
    m = V.shape[0] - 1
    for k in range(n):
        y[k] = 0.0
        w[k] = -F[k]
    bn = start_cycle(w, V, g, n, m)
    stop = FORCING * bn
    steps = 0
    while steps < max_steps:
        kk = 0
        for jj in range(m):
            _prec_solve(V[jj], zb, nc, up, dP, order)
            _jacobian_apply(zb, w, nc, rho, dP, T, T32, rbuf, v32, r32, pk)
            ops[0] += 1
            hk = arnoldi_step(w, V, H, jj, n)
            res = givens_update(H, cs, sn, g, jj)
            kk = jj + 1
            steps += 1
            if res <= stop or hk == 0.0 or steps >= max_steps:
                break
        finish_cycle(H, g, V, y, kk, n)
        if res <= stop or hk == 0.0 or steps >= max_steps:
            break
        # restart: residual of the preconditioned system at y
        _prec_solve(y, zb, nc, up, dP, order)
        _jacobian_apply(zb, w, nc, rho, dP, T, T32, rbuf, v32, r32, pk)
        ops[0] += 1
        for k in range(n):
            w[k] = -F[k] - w[k]
        if start_cycle(w, V, g, n, m) <= stop:
            break
    _prec_solve(y, d, nc, up, dP, order)


@kernel
def steady_rolling(p, hx, hy, T, T32, tdiag, v32, r32, ci, cj, nc, lx, ly, xi, eta, phi, mu,
                   spin_shift, tol, maxit, warm, qx, qy, sx, sy, stick, iw, fw, V, H, info, pk,
                   order=1):
    """Steady rolling over the nc contact elements (ci, cj sorted front first: i descending).
    T from :func:`build_operator` (T32 its float32 copy; v32, r32 float32 [2 nc]), tdiag its
    diagonal [2 nc]; lx, ly the simplified theory's flexibilities of the cold start;
    spin_shift: x of the spin's rigid slip taken that many elements upstream (SPIN_SHIFT).
    warm: start from the tractions in qx, qy (a previous solution; clipped to the bound), else
    from the simplified theory. Outputs qx, qy, slip sx, sy, stick on the grid.
    order: the slip's upstream difference, 1 (CONTACT's) or 2 (SECOND_ORDER).
    Converged when max |F| <= tol mu max(p). Workspace iw int64 [2 nc + (nx+1) ny],
    fw float64 [33 nc + 3 (m+1)]. info = (Newton steps, max |F| / (mu max p), products,
    line-search halvings)."""
    nx, ny = p.shape
    m = V.shape[0] - 1
    up = iw[0:nc]
    grid_pos = iw[nc:nc + (nx + 1) * ny].reshape((nx + 1, ny))
    q = fw[0:2 * nc]
    s = fw[2 * nc:4 * nc]
    F = fw[4 * nc:6 * nc]
    z = fw[6 * nc:8 * nc]
    d = fw[8 * nc:10 * nc]
    qt = fw[10 * nc:12 * nc]
    Ft = fw[12 * nc:14 * nc]
    st_ = fw[14 * nc:16 * nc]
    zt = fw[16 * nc:18 * nc]
    y = fw[18 * nc:20 * nc]
    zb = fw[20 * nc:22 * nc]
    w = fw[22 * nc:24 * nc]
    rbuf = fw[24 * nc:26 * nc]
    wr = fw[26 * nc:28 * nc]
    dP = fw[28 * nc:31 * nc]
    gb = fw[31 * nc:32 * nc]
    rho = fw[32 * nc:33 * nc]
    cs = fw[33 * nc:33 * nc + m + 1]
    sn = fw[33 * nc + m + 1:33 * nc + 2 * m + 2]
    g = fw[33 * nc + 2 * m + 2:33 * nc + 3 * m + 3]
    ops = info[2:3]
    ops[0] = 0.0
    info[3] = 0.0
    x0 = -(nx - 1) * 0.5 * hx
    y0 = -(ny - 1) * 0.5 * hy
    pmax = 0.0
    for i in range(nx + 1):
        for j in range(ny):
            grid_pos[i, j] = -1
    for a in range(nc):
        grid_pos[ci[a], cj[a]] = a
        gb[a] = mu * p[ci[a], cj[a]]
        rho[a] = 2.0 / (tdiag[2 * a] + tdiag[2 * a + 1])
        pmax = max(pmax, p[ci[a], cj[a]])
        wr[2 * a] = xi - phi * (y0 + cj[a] * hy)
        wr[2 * a + 1] = eta + phi * (x0 + (ci[a] + spin_shift) * hx)
    for a in range(nc):
        up[a] = grid_pos[ci[a] + 1, cj[a]]
    # start: the previous solution, or the simplified theory along each line (front first)
    for a in range(nc):
        if warm:
            tx = qx[ci[a], cj[a]]
            ty = qy[ci[a], cj[a]]
        else:
            u = up[a]
            tx = (q[2 * u] if u >= 0 else 0.0) - hx * wr[2 * a] / lx
            ty = (q[2 * u + 1] if u >= 0 else 0.0) - hx * wr[2 * a + 1] / ly
        tt = math.sqrt(tx * tx + ty * ty)
        if tt > gb[a]:
            tx *= gb[a] / tt
            ty *= gb[a] / tt
        q[2 * a] = tx
        q[2 * a + 1] = ty
    f2, fm = _residual(T, T32, q, wr, rho, gb, nc, F, s, z, rbuf, v32, r32, pk)
    ops[0] += 1
    status = NOT_CONVERGED
    it = 0
    stop = tol * mu * pmax
    while True:
        if fm <= stop:
            status = OK
            break
        if it >= maxit:
            break
        it += 1
        _jacobian_parts(z, gb, nc, dP)
        _newton_direction(F, d, nc, up, rho, dP, T, T32, V, H, cs, sn, g, y, zb, w, rbuf,
                          v32, r32, ops, 4 * m, pk, order)
        # backtracking on |F|_2
        t = 1.0
        for _ in range(LINE_SEARCH):
            for k in range(2 * nc):
                qt[k] = q[k] + t * d[k]
            f2t, fmt = _residual(T, T32, qt, wr, rho, gb, nc, Ft, st_, zt, rbuf, v32, r32, pk)
            ops[0] += 1
            if f2t <= (1.0 - 1e-4 * t) ** 2 * f2:
                break
            t *= 0.5
            info[3] += 1.0
        for k in range(2 * nc):
            q[k] = qt[k]
            F[k] = Ft[k]
            s[k] = st_[k]
            z[k] = zt[k]
        f2 = f2t
        fm = fmt
    for i in range(nx):
        for j in range(ny):
            qx[i, j] = 0.0
            qy[i, j] = 0.0
            sx[i, j] = 0.0
            sy[i, j] = 0.0
            stick[i, j] = 0.0
    for a in range(nc):
        i = ci[a]
        j = cj[a]
        qx[i, j] = q[2 * a]
        qy[i, j] = q[2 * a + 1]
        zx = z[2 * a]
        zy = z[2 * a + 1]
        if zx * zx + zy * zy <= gb[a] * gb[a]:
            stick[i, j] = 1.0
        else:
            sx[i, j] = s[2 * a]
            sy[i, j] = s[2 * a + 1]
    info[0] = it
    info[1] = fm / (mu * pmax) if pmax > 0.0 else 0.0
    return status
