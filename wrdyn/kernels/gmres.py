"""The pieces of restarted GMRES (Saad & Schultz 1986) for njit solvers that bring their own
(matrix-free, preconditioned) products: Arnoldi step with modified Gram-Schmidt, Givens update
of the least-squares problem, and the solution update. Vectors have length n <= V.shape[1]."""
import math

from . import kernel


@kernel
def vdot(a, b, n):
    """sum a[:n] b[:n] by a plain loop (no BLAS: the kernels must link without it, FMU)."""
    s = 0.0
    for t in range(n):
        s += a[t] * b[t]
    return s


@kernel
def arnoldi_step(w, V, H, jj, n):
    """Orthogonalise w against V[0..jj], store the coefficients in H[:, jj]; V[jj+1] = w/|w|.
    Returns |w| (0 when the Krylov space is exhausted)."""
    wn = w[:n]
    for k in range(jj + 1):
        vk = V[k, :n]
        hk = vdot(wn, vk, n)
        H[k, jj] = hk
        for t in range(n):
            w[t] -= hk * vk[t]
    hk = math.sqrt(vdot(wn, wn, n))
    H[jj + 1, jj] = hk
    if hk > 0.0:
        for t in range(n):
            V[jj + 1, t] = w[t] / hk
    return hk


@kernel
def givens_update(H, cs, sn, g, jj):
    """Apply the previous rotations to column jj, make the new one; returns |residual|."""
    for k in range(jj):
        tmp = cs[k] * H[k, jj] + sn[k] * H[k + 1, jj]
        H[k + 1, jj] = -sn[k] * H[k, jj] + cs[k] * H[k + 1, jj]
        H[k, jj] = tmp
    rr = math.hypot(H[jj, jj], H[jj + 1, jj])
    cs[jj] = H[jj, jj] / rr
    sn[jj] = H[jj + 1, jj] / rr
    H[jj, jj] = rr
    H[jj + 1, jj] = 0.0
    g[jj + 1] = -sn[jj] * g[jj]
    g[jj] = cs[jj] * g[jj]
    return abs(g[jj + 1])


@kernel
def start_cycle(r, V, g, n, m):
    """V[0] = r / |r|, g = (|r|, 0, ...); returns |r|."""
    beta = 0.0
    for k in range(n):
        beta += r[k] * r[k]
    beta = math.sqrt(beta)
    if beta > 0.0:
        for k in range(n):
            V[0, k] = r[k] / beta
    for k in range(m + 1):
        g[k] = 0.0
    g[0] = beta
    return beta


@kernel
def finish_cycle(H, g, V, y, kk, n):
    """Back-substitute the kk x kk triangle and add the correction to y."""
    for k in range(kk - 1, -1, -1):
        s = g[k]
        for t in range(k + 1, kk):
            s -= H[k, t] * g[t]
        g[k] = s / H[k, k]
    for k in range(kk):
        for t in range(n):
            y[t] += g[k] * V[k, t]
