"""njit kernel: steady rolling (the problem is stated in :mod:`tangential`).

The operator ``T = D A`` over the contact area is applied either as a dense matrix (at most
``DENSE_MAX`` contact elements: formed once, loop products (kernels.linalg), float32 for Krylov steps) or as the
packed FFT product on the grid followed by the upstream differences (larger patches); the slip is
``s = w + T q``:

* adhesion set H: GMRES on ``T_HH q_H = -(w + T q_S)_H`` (dense or FFT products),
  right-preconditioned by the simplified theory (cumulative sums along the lines);
* then every contact element solves its local Coulomb problem exactly from that slip
  (Jacobi-type, slip turns relaxed by 0.85; Gauss-Seidel with the slip kept exact oscillates):
  elements of H over the bound move to S, elements of S that can adhere return to H.
* once the sets hold still, Newton's method on them (:func:`_newton_phase`): unknowns the
  adhesion tractions and the slip angles, equations s_H = 0 and d x s = 0 on S; each step a
  GMRES solve (float32 products, forcing 1e-2) preconditioned by the simplified theory on H
  and the Jacobian's diagonal on S. It converges in 1-3 steps where the relaxed fixed point
  needed 10-15 iterations; if a set condition breaks, the active-set loop resumes.
"""
import math


from ...kernels import kernel
from ...kernels.linalg import matvec_t
from ...kernels.gmres import arnoldi_step, finish_cycle, givens_update, start_cycle
from .convolution import conv_fft_pair
from .tangential import _local, prec_apply, prec_solve

from ...kernels.status import NOT_CONVERGED, OK
LOOSE_STEPS = 3       # Krylov steps per solve while the sets still change (inexact active set)
DENSE_MAX = 500       # contact elements (T: 2 n_c x 2 n_c doubles, 8 MB); measured: 4x faster
                      # than the FFT route at 20 x 20, no gain at 32 x 32


@kernel
def difference_kernels(nx, ny, hx, kxx, kyy, kxy, dxx, dyy, dxy):
    """d[di, dj] = (K[di] - K[di + 1]) / hx for the x offsets -nx..nx-1 (the steady operator's
    offset kernels: T[I, J] = d(I - J))."""
    for a in range(2 * nx):
        for b in range(2 * ny - 1):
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
    buf, col)."""
    if pk[0]:
        fft, ci, cj, hx, qxg, qyg, uxg, uyg, khx, khy, khxy, rev0, tw0, rev1, tw1, buf, col = pk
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
def _system_apply(v, out, single, T, T32, hsel, nh, ssel, ns, up_h, theta, cfac, dg, mu_p, full,
                  rbuf, v32, r32, hx, lx, ly, z, ops, pk):
    """out = J P^-1 v for the system on the fixed sets: unknowns the H tractions (2 nh) and the
    S angles (ns); ns = 0 leaves the adhesion equations T_HH alone. Products in float32 when
    single."""
    n2 = full.shape[0]
    # right preconditioner: lines for H, diagonal for S
    prec_solve(v, z, nh, up_h, hx, lx, ly)
    for j in range(ns):
        z[2 * nh + j] = v[2 * nh + j] / dg[j]
    for k in range(n2):
        full[k] = 0.0
    for k in range(nh):
        a = hsel[k]
        full[2 * a] = z[2 * k]
        full[2 * a + 1] = z[2 * k + 1]
    for j in range(ns):
        a = ssel[j]
        gb = mu_p[j]
        full[2 * a] = -gb * math.sin(theta[j]) * z[2 * nh + j]
        full[2 * a + 1] = gb * math.cos(theta[j]) * z[2 * nh + j]
    _dot(T, T32, full, rbuf, v32, r32, single, pk)
    ops[0] += 1
    for k in range(nh):
        a = hsel[k]
        out[2 * k] = rbuf[2 * a]
        out[2 * k + 1] = rbuf[2 * a + 1]
    for j in range(ns):
        a = ssel[j]
        c = math.cos(theta[j])
        sn_ = math.sin(theta[j])
        out[2 * nh + j] = c * rbuf[2 * a + 1] - sn_ * rbuf[2 * a] + cfac[j] * z[2 * nh + j]


@kernel
def _gmres(b, x, tol, abs_tol, max_steps, single, T, T32, hsel, nh, ssel, ns, up_h, theta, cfac,
           dg, mu_p, hx, lx, ly, V, H, cs, sn, g, y, z, w, full, rbuf, v32, r32, ops, pk):
    """Right-preconditioned restarted GMRES for J x = b on the fixed sets (:func:`_system_apply`;
    x: warm start in, solution out): stops at |residual| <= max(tol |b|, abs_tol) or after
    max_steps Krylov steps. Krylov steps in float32; each cycle's residual in float32 too when
    single, else in double precision (mixed-precision GMRES: the restarts refine the steps)."""
    n = 2 * nh + ns
    m = min(V.shape[0] - 1, max_steps)
    cycles = (max_steps + m - 1) // m
    bn = 0.0
    for k in range(n):
        bn += b[k] * b[k]
    bn = math.sqrt(bn)
    if bn == 0.0:
        for k in range(n):
            x[k] = 0.0
        return
    stop = max(tol * bn, abs_tol)
    prec_apply(x, y, nh, up_h, hx, lx, ly)
    for j in range(ns):
        y[2 * nh + j] = x[2 * nh + j] * dg[j]
    for _ in range(cycles):
        _system_apply(y, w, single, T, T32, hsel, nh, ssel, ns, up_h, theta, cfac, dg, mu_p, full,
                      rbuf, v32, r32, hx, lx, ly, z, ops, pk)
        for k in range(n):
            w[k] = b[k] - w[k]
        beta = start_cycle(w, V, g, n, m)
        if beta <= stop:
            break
        kk = 0
        for jj in range(m):
            _system_apply(V[jj], w, True, T, T32, hsel, nh, ssel, ns, up_h, theta, cfac, dg, mu_p,
                          full, rbuf, v32, r32, hx, lx, ly, z, ops, pk)
            hk = arnoldi_step(w, V, H, jj, n)
            res = givens_update(H, cs, sn, g, jj)
            kk = jj + 1
            if res <= stop or hk == 0.0:
                break
        finish_cycle(H, g, V, y, kk, n)
    prec_solve(y, x, nh, up_h, hx, lx, ly)
    for j in range(ns):
        x[2 * nh + j] = y[2 * nh + j] / dg[j]


@kernel
def _newton_phase(T, T32, tdiag, p, ci, cj, nc, hsel, nh, ssel, ns, up_h, q, s, xi, eta, phi, mu,
                  tol, pmax, hx, hy, lx, ly, x0, y0, V, H, cs, sn, g, R, dlt, ybuf, z, w, theta,
                  cfac, dg, mu_p, full, rbuf, v32, r32, ops, max_steps, pk):
    """Newton on the fixed sets: s_H = 0 and slip tractions antiparallel to the slip.
    Returns 0 converged, 1 a set condition broke (back to the active-set loop), 2 no progress."""
    n = 2 * nh + ns
    m = V.shape[0] - 1
    for j in range(ns):
        a = ssel[j]
        theta[j] = math.atan2(q[2 * a + 1], q[2 * a])
        mu_p[j] = mu * p[ci[a], cj[a]]
    for step in range(max_steps):
        _dot(T, T32, q, rbuf, v32, r32, False, pk)
        ops[0] += 1
        for a in range(nc):
            s[2 * a] = xi - phi * (y0 + cj[a] * hy) + rbuf[2 * a]
            s[2 * a + 1] = eta + phi * (x0 + ci[a] * hx) + rbuf[2 * a + 1]
        # residual and the S diagonal
        for k in range(nh):
            a = hsel[k]
            R[2 * k] = -s[2 * a]
            R[2 * k + 1] = -s[2 * a + 1]
        for j in range(ns):
            a = ssel[j]
            c = math.cos(theta[j])
            sn_ = math.sin(theta[j])
            ds = c * s[2 * a] + sn_ * s[2 * a + 1]
            if ds >= 0.0:
                return 1                 # slip no longer opposite to the traction
            cfac[j] = -ds
            dg[j] = -ds + mu_p[j] * (tdiag[2 * a] * sn_ * sn_ + tdiag[2 * a + 1] * c * c)
            R[2 * nh + j] = -(c * s[2 * a + 1] - sn_ * s[2 * a])
        # Newton step J dlt = R (float32 products, forcing 1e-2)
        for k in range(n):
            dlt[k] = 0.0
        _gmres(R, dlt, 1e-2, 0.0, 20 * m, True, T, T32, hsel, nh, ssel, ns, up_h, theta, cfac, dg,
               mu_p, hx, lx, ly, V, H, cs, sn, g, ybuf, z, w, full, rbuf, v32, r32, ops, pk)
        change = 0.0
        for k in range(nh):
            a = hsel[k]
            q[2 * a] += dlt[2 * k]
            q[2 * a + 1] += dlt[2 * k + 1]
            change = max(change, abs(dlt[2 * k]), abs(dlt[2 * k + 1]))
            gb = mu * p[ci[a], cj[a]]
            if q[2 * a] ** 2 + q[2 * a + 1] ** 2 > gb * gb * (1.0 + 1e-12):
                return 1                 # an adhesion element left its bound
        for j in range(ns):
            a = ssel[j]
            theta[j] += dlt[2 * nh + j]
            nx_ = mu_p[j] * math.cos(theta[j])
            ny_ = mu_p[j] * math.sin(theta[j])
            change = max(change, abs(nx_ - q[2 * a]), abs(ny_ - q[2 * a + 1]))
            q[2 * a] = nx_
            q[2 * a + 1] = ny_
        if change <= tol * mu * pmax:
            return 0
    return 2


@kernel
def steady_rolling_dense(p, hx, hy, T, T32, tdiag, v32, r32, ci, cj, nc, lx, ly, xi, eta, phi,
                         mu, tol, maxit, qx, qy, sx, sy, stick, iw, fw, V, H, sc, info, pk):
    """Dense-operator steady rolling over the nc contact elements (ci, cj sorted front first:
    i descending). T from :func:`build_operator`, T32 its float32 copy (products of the loose
    phase; v32, r32 float32 [2 nc] workspace); sc float64 [3, nc] Newton scratch (one row
    turns the Newton phase off). Outputs qx, qy, slip sx, sy, stick on the
    grid. Workspace iw int64 [4 nc + (nx+1) ny], fw float64 [20 nc + 3 (m+1)].
    info = (outer iterations, last change, products)."""
    nx, ny = p.shape
    m = V.shape[0] - 1
    state = iw[0:nc]            # 1 adhesion, 2 slip
    hsel = iw[nc:2 * nc]
    up_h = iw[2 * nc:3 * nc]
    hpos = iw[3 * nc:4 * nc]
    grid_pos = iw[4 * nc:4 * nc + (nx + 1) * ny].reshape((nx + 1, ny))
    q = fw[0:2 * nc]
    s = fw[2 * nc:4 * nc]
    b = fw[4 * nc:6 * nc]
    xh = fw[6 * nc:8 * nc]
    y = fw[8 * nc:10 * nc]
    z = fw[10 * nc:12 * nc]
    full = fw[12 * nc:14 * nc]
    w = fw[14 * nc:16 * nc]
    r = fw[16 * nc:18 * nc]
    theta = fw[18 * nc:20 * nc]   # slip angles of the Newton phase
    cs = fw[20 * nc:20 * nc + m + 1]
    sn = fw[20 * nc + m + 1:20 * nc + 2 * m + 2]
    g = fw[20 * nc + 2 * m + 2:20 * nc + 3 * m + 3]
    ops = info[2:3]
    ops[0] = 0.0
    loc = info[4:7]
    x0 = -(nx - 1) * 0.5 * hx
    y0 = -(ny - 1) * 0.5 * hy
    pmax = 0.0
    for i in range(nx + 1):
        for j in range(ny):
            grid_pos[i, j] = -1
    tmax = 0.0          # largest local stiffness (ds/dq) of an element
    for a in range(nc):
        grid_pos[ci[a], cj[a]] = a
        if p[ci[a], cj[a]] > pmax:
            pmax = p[ci[a], cj[a]]
        tmax = max(tmax, tdiag[2 * a], tdiag[2 * a + 1])
    # start: simplified theory along each line (elements sorted front first)
    for a in range(nc):
        i = ci[a]
        j = cj[a]
        u = grid_pos[i + 1, j]
        px_ = q[2 * u] if u >= 0 else 0.0
        py_ = q[2 * u + 1] if u >= 0 else 0.0
        tx = px_ - hx * (xi - phi * (y0 + j * hy)) / lx
        ty = py_ - hx * (eta + phi * (x0 + i * hx)) / ly
        gb = mu * p[i, j]
        tt = math.sqrt(tx * tx + ty * ty)
        state[a] = 1
        if tt > gb:
            tx *= gb / tt
            ty *= gb / tt
            state[a] = 2
        q[2 * a] = tx
        q[2 * a + 1] = ty
    status = NOT_CONVERGED
    lin_tol = 1e-3
    change = 0.0
    last_change = 0.0
    use_newton = sc.shape[0] >= 3
    it = 0
    for it in range(1, maxit + 1):
        # adhesion set and its upstream links
        nh = 0
        for a in range(nc):
            hpos[a] = -1
            if state[a] == 1:
                hsel[nh] = a
                hpos[a] = nh
                nh += 1
        for k in range(nh):
            a = hsel[k]
            u = grid_pos[ci[a] + 1, cj[a]]
            up_h[k] = hpos[u] if u >= 0 else -1
        if nh > 0:
            # b = -(w + T q_S)_H
            for k in range(2 * nc):
                full[k] = 0.0
            for a in range(nc):
                if state[a] == 2:
                    full[2 * a] = q[2 * a]
                    full[2 * a + 1] = q[2 * a + 1]
            _dot(T, T32, full, r, v32, r32, lin_tol >= 1e-5, pk)
            ops[0] += 1
            for k in range(nh):
                a = hsel[k]
                i = ci[a]
                j = cj[a]
                b[2 * k] = -(xi - phi * (y0 + j * hy) + r[2 * a])
                b[2 * k + 1] = -(eta + phi * (x0 + i * hx) + r[2 * a + 1])
                xh[2 * k] = q[2 * a]
                xh[2 * k + 1] = q[2 * a + 1]
            # fixed sets: slip residual worth a traction error of 1 % of the last change,
            # down to tol mu pmax (inexact-Newton-like forcing)
            abs_tol = 0.0
            if lin_tol < 1e-5:
                abs_tol = max(tol * mu * pmax, 0.01 * last_change) * tmax * math.sqrt(2.0 * nh)
            steps = 1600 if lin_tol < 1e-5 else LOOSE_STEPS
            loose = lin_tol >= 1e-5
            _gmres(b, xh, lin_tol, abs_tol, steps, loose, T, T32, hsel, nh, hpos, 0, up_h, theta, sc[0], sc[1], sc[2],
                   hx, lx, ly, V, H, cs, sn, g, y, z, w, full, r, v32, r32, ops, pk)
            for k in range(nh):
                a = hsel[k]
                q[2 * a] = xh[2 * k]
                q[2 * a + 1] = xh[2 * k + 1]
        # slip of the whole area (float64 in the tight phase)
        _dot(T, T32, q, r, v32, r32, lin_tol >= 1e-5, pk)
        ops[0] += 1
        for a in range(nc):
            s[2 * a] = xi - phi * (y0 + cj[a] * hy) + r[2 * a]
            s[2 * a + 1] = eta + phi * (x0 + ci[a] * hx) + r[2 * a + 1]
        # local Coulomb problems from this slip (Jacobi-type; element Gauss-Seidel with the slip
        # kept exact oscillates like Gauss-Seidel on T itself); slip turns relaxed by 0.85
        changes = 0
        change = 0.0
        for a in range(nc):
            gb = mu * p[ci[a], cj[a]]
            qa_x = q[2 * a]
            qa_y = q[2 * a + 1]
            if state[a] == 1 and qa_x * qa_x + qa_y * qa_y <= gb * gb * (1.0 + 1e-12):
                continue
            mxx = tdiag[2 * a]
            myy = tdiag[2 * a + 1]
            sbx = s[2 * a] - mxx * qa_x
            sby = s[2 * a + 1] - myy * qa_y
            _local(sbx, sby, mxx, myy, gb, loc)
            if state[a] == 1:
                state[a] = 2
                changes += 1
                if loc[2] == 1.0:
                    f = gb / math.sqrt(qa_x * qa_x + qa_y * qa_y)
                    loc[0] = qa_x * f
                    loc[1] = qa_y * f
            elif loc[2] == 1.0:
                state[a] = 1
                changes += 1
            else:
                nqx = qa_x + 0.85 * (loc[0] - qa_x)
                nqy = qa_y + 0.85 * (loc[1] - qa_y)
                f = math.sqrt(nqx * nqx + nqy * nqy)
                if f > 0.0:
                    loc[0] = nqx * gb / f
                    loc[1] = nqy * gb / f
            change = max(change, max(abs(loc[0] - qa_x), abs(loc[1] - qa_y)))
            q[2 * a] = loc[0]
            q[2 * a + 1] = loc[1]
        if changes == 0 and change <= tol * mu * pmax and lin_tol < 1e-5:
            status = OK          # adhesion solve was forced to 1 % of the previous change
            break
        last_change = change
        if changes == 0 and use_newton and (nh > 0 or it > 10):   # full slip: fixed point first
            # the sets hold still: Newton on them (adhesion tractions and slip angles at once)
            ns = 0
            for a in range(nc):
                if state[a] == 2:
                    hpos[ns] = a
                    ns += 1
            res_ = _newton_phase(T, T32, tdiag, p, ci, cj, nc, hsel, nh, hpos, ns, up_h, q, s, xi,
                                 eta, phi, mu, tol, pmax, hx, hy, lx, ly, x0, y0, V, H, cs, sn, g,
                                 b, xh, y, z, w, theta, sc[0], sc[1], sc[2], full, r, v32, r32,
                                 ops, 8, pk)
            if res_ == 0:
                status = OK
                change = 0.0
                break
        lin_tol = 1e-12 if changes == 0 else 1e-3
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
        if state[a] == 1:
            stick[i, j] = 1.0
        else:
            sx[i, j] = s[2 * a]
            sy[i, j] = s[2 * a + 1]
    info[0] = it
    info[1] = change
    return status
