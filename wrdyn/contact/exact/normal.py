"""njit kernel: the normal contact problem (seed eq. 13-16) by Polonsky & Keer's constrained
conjugate gradient method (Wear 231, 1999), with prescribed total force or penetration.

Unknown: pressure p >= 0 on the grid; gap after deformation ``g = h + u - delta`` >= 0 with
g = 0 where p > 0 (u = A p, A the normal influence kernel). Several separate patches are
handled at once (the active set is arbitrary). Convergence: the load-relative change of p per
iteration, ``sum |p_new - p_old| dA / F``, below ``tol``.

Products A q run by FFT (large grids) or as direct sums; after the first iterations the
corrections to the CG step are sparse (projections onto p >= 0, overlap points), so
``u`` is updated as ``u - tau A t + A c`` with the sparse c summed directly.
"""


from ...kernels import kernel
from ...kernels.linalg import matvec_t
from .convolution import conv_direct, conv_fft_real

from ...kernels.status import NO_CONTACT, NOT_CONVERGED, OK


@kernel
def _product(q, k, khat, rev0, tw0, rev1, tw1, buf, col, out, fft, dense, row):
    nx, ny = q.shape
    n = nx * ny
    if dense.shape[0] == n:          # small grids: the dense (symmetric) influence matrix
        matvec_t(dense, q.reshape(n), out.reshape(n), n)
    elif fft:                        # real-input FFT route (half the work of the complex one)
        conv_fft_real(q, khat, rev0, tw0, rev1, tw1, buf, col, row, out)
    else:
        conv_direct(q, k, out, False)


@kernel
def dense_matrix(k, nx, ny, out):
    """out[(i, j), (a, b)] = k[i - a + nx, j - b + ny - 1]: the normal influence matrix of a
    small grid (row-major element order; symmetric), for the loop products."""
    for i in range(nx):
        for j in range(ny):
            r = i * ny + j
            for a in range(nx):
                for b in range(ny):
                    out[r, a * ny + b] = k[i - a + nx, j - b + ny - 1]


@kernel
def polonsky_keer(h, hx, hy, k, khat, rev0, tw0, rev1, tw1, buf, col, fft, prescribe_force,
                  target, tol, maxit, p, u, g, t, r, c, po, info, dense, row, warm=False):
    """Solve the normal problem; p, u [nx, ny] outputs; g, t, r, c, po workspace.

    prescribe_force: target is the total force [N], else the penetration [m]. warm: p holds
    a previous pressure on this grid to start from (scaled to the target force).
    info = (penetration, iterations, final change). dense: the grid's dense influence matrix
    (:func:`dense_matrix`) for small grids, or a 1 x 1 dummy; row: complex [P1] FFT work
    vector. Returns a status.
    """
    nx, ny = h.shape
    da = hx * hy
    n = nx * ny
    hmin = 1e300
    for i in range(nx):
        for j in range(ny):
            if h[i, j] < hmin:
                hmin = h[i, j]
    info[1] = 0
    info[2] = 0.0
    if not prescribe_force and target <= hmin:
        for i in range(nx):
            for j in range(ny):
                p[i, j] = 0.0
                u[i, j] = 0.0
        info[0] = target
        return NO_CONTACT
    pw = 0.0
    if warm and prescribe_force:
        for i in range(nx):
            for j in range(ny):
                pw += max(p[i, j], 0.0) * da
    for i in range(nx):
        for j in range(ny):
            if pw > 0.0:
                p[i, j] = max(p[i, j], 0.0) * target / pw
            elif prescribe_force:
                p[i, j] = target / (n * da)
            else:   # start from the rigid interpenetration, scaled to a modest pressure
                p[i, j] = 1e3 * max(target - h[i, j], 0.0) / (target - hmin)
            t[i, j] = 0.0
    _product(p, k, khat, rev0, tw0, rev1, tw1, buf, col, u, fft, dense, row)
    delta_flag = 0.0
    g_old = 1.0
    change = 1.0
    status = NOT_CONVERGED
    it = 0
    for it in range(1, maxit + 1):
        na = 0
        s = 0.0
        for i in range(nx):
            for j in range(ny):
                g[i, j] = u[i, j] + h[i, j]
                if p[i, j] > 0.0:
                    na += 1
                    s += g[i, j]
        if na == 0:
            break
        gbar = s / na if prescribe_force else target
        G = 0.0
        for i in range(nx):
            for j in range(ny):
                g[i, j] -= gbar
                if p[i, j] > 0.0:
                    G += g[i, j] * g[i, j]
        for i in range(nx):
            for j in range(ny):
                if p[i, j] > 0.0:
                    t[i, j] = g[i, j] + delta_flag * (G / g_old) * t[i, j]
                else:
                    t[i, j] = 0.0
        g_old = G
        _product(t, k, khat, rev0, tw0, rev1, tw1, buf, col, r, fft, dense, row)
        rbar = 0.0
        if prescribe_force:
            for i in range(nx):
                for j in range(ny):
                    if p[i, j] > 0.0:
                        rbar += r[i, j]
            rbar /= na
        num = 0.0
        den = 0.0
        for i in range(nx):
            for j in range(ny):
                if p[i, j] > 0.0:
                    num += g[i, j] * t[i, j]
                    den += (r[i, j] - rbar) * t[i, j]
        if den == 0.0:
            status = OK
            break
        tau = num / den
        # step, projection onto p >= 0 and overlap points; c: the part beyond -tau t
        n_c = 0
        any_ol = False
        total = 0.0
        for i in range(nx):
            for j in range(ny):
                old = p[i, j]
                po[i, j] = old
                new = old - tau * t[i, j] if old > 0.0 else 0.0
                cc = 0.0
                if new < 0.0:
                    cc = -new
                    new = 0.0
                if old <= 0.0 and g[i, j] < 0.0:
                    cc = -tau * g[i, j]
                    new = cc
                    any_ol = True
                c[i, j] = cc
                if cc != 0.0:
                    n_c += 1
                p[i, j] = new
                total += new
        delta_flag = 0.0 if any_ol else 1.0
        if total <= 0.0:
            break
        scale = target / (total * da) if prescribe_force else 1.0
        # u = A p_new = scale (A p_old - tau A t + A c); refresh fully every 16 steps
        if (n_c * 20 < n or not fft) and it % 16 != 0 and dense.shape[0] != n:
            for i in range(nx):
                for j in range(ny):
                    u[i, j] = u[i, j] - tau * r[i, j]
            conv_direct(c, k, u, True)
            for i in range(nx):
                for j in range(ny):
                    u[i, j] *= scale
                    p[i, j] *= scale
        else:
            for i in range(nx):
                for j in range(ny):
                    p[i, j] *= scale
            _product(p, k, khat, rev0, tw0, rev1, tw1, buf, col, u, fft, dense, row)
        diff = 0.0
        f = 0.0
        for i in range(nx):
            for j in range(ny):
                diff += abs(p[i, j] - po[i, j])
                f += p[i, j]
        change = diff / f
        if change < tol:
            status = OK
            break
    _product(p, k, khat, rev0, tw0, rev1, tw1, buf, col, u, fft, dense, row)
    s = 0.0
    na = 0
    for i in range(nx):
        for j in range(ny):
            if p[i, j] > 0.0:
                s += u[i, j] + h[i, j]
                na += 1
    info[0] = s / na if (prescribe_force and na > 0) else target
    info[1] = it
    info[2] = change
    if na == 0:
        return NO_CONTACT
    return status
