"""Transient rolling, marched in time: an independent check of the steady-rolling solver.

The patch's pressure is held fixed; the material moves one element (dq = hx) per step.
At step k the slip of element I is

    s_I = w_I + (u_I^k - u_{I+}^{k-1}) / hx,      u = A q   (Kalker's transient theory,
                                                  discretised as in CONTACT with dq = dx)

with u^{k-1}_{I+} the previous displacement of the particle that was one element upstream.
Each step is a convex problem: minimise q.A q / (2 hx) + q.(w - u_{I+}^{k-1} / hx) over
|q_I| <= mu p_I, whose optimality conditions are exactly Coulomb's law (its gradient is the
slip). It is solved here by an accelerated projected gradient method (FISTA with restarts,
Beck & Teboulle 2009; O'Donoghue & Candes 2015), in plain numpy, on the symmetric influence
matrix A rather than the steady operator D A. Marched over several patch lengths, the tractions
reach the steady state, so it checks the steady solver's Newton, GMRES and Coulomb pieces
along a separate code path. The rigid slip uses the same x shift of the spin term as the
steady solver (:data:`steady_rolling.SPIN_SHIFT`), so both discretise the same continuum
problem; the shift itself is checked by grid refinement.
"""
import numpy as np

from ...errors import WrdynError
from .influence import kernels
from .steady_rolling import SPIN_SHIFT


def _influence_matrix(kxx, kyy, kxy, ci, cj, ri, rj, nx, ny):
    """Rows: points (ri, rj); columns: contact elements (ci, cj); 2x2 blocks interleaved."""
    di = ri[:, None] - ci[None, :] + nx
    dj = rj[:, None] - cj[None, :] + ny - 1
    m, n = len(ri), len(ci)
    A = np.empty((2 * m, 2 * n))
    A[0::2, 0::2] = kxx[di, dj]
    A[0::2, 1::2] = kxy[di, dj]
    A[1::2, 0::2] = kxy[di, dj]
    A[1::2, 1::2] = kyy[di, dj]
    return A


def _project(z, g):
    zz = z.reshape(-1, 2)
    nz = np.hypot(zz[:, 0], zz[:, 1])
    f = np.where(nz > g, g / np.maximum(nz, 1e-300), 1.0)
    return (zz * f[:, None]).ravel()


def _step(M, b, g, q0, L, tol, max_iter):
    """min q.M q / 2 + q.b over the discs |q_I| <= g_I (FISTA with adaptive restart)."""
    q = q0.copy()
    y = q.copy()
    t = 1.0
    for _ in range(max_iter):
        grad = M @ y + b
        qn = _project(y - grad / L, g)
        if np.abs(qn - q).max() <= tol and np.abs(qn - y).max() <= tol:
            return qn
        tn = 0.5 * (1.0 + np.sqrt(1.0 + 4.0 * t * t))
        if np.dot(y - qn, qn - q) > 0.0:      # restart when the momentum points uphill
            tn = 1.0
            y = qn.copy()
        else:
            y = qn + (t - 1.0) / tn * (qn - q)
        q = qn
        t = tn
    raise WrdynError(f"transient step did not converge in {max_iter} iterations")


def transient_rolling(pressure, dx, dy, material, creepage, mu, patch_lengths=3.0,
                      tol=1e-9, max_iter=20000):
    """March transient rolling from rest (q = 0) over ``patch_lengths`` lengths of the
    contact area at fixed ``pressure`` [Pa] (grid [nx, ny], x the rolling direction,
    spacings dx, dy [m]); creepage (xi, eta, phi [1/m]); mu [-].

    Returns dict(Fx, Fy, Mz [N, N m] of the last step, history [steps, 3] of (Fx, Fy, Mz),
    tx, ty [Pa] grids). tol: traction change per iteration, relative to mu max(p).
    """
    p = np.asarray(pressure, dtype=np.float64)
    nx, ny = p.shape
    xi, eta, phi = (float(c) for c in creepage)
    ci, cj = np.nonzero(p > 0.0)
    if ci.size == 0:
        raise WrdynError("pressure has no element in contact")
    kzz, kxx, kyy, kxy = kernels(nx, ny, dx, dy, material)
    A = _influence_matrix(kxx, kyy, kxy, ci, cj, ci, cj, nx, ny)
    Aup = _influence_matrix(kxx, kyy, kxy, ci, cj, ci + 1, cj, nx, ny)  # u at the upstream point
    M = A / dx
    g = mu * p[ci, cj]
    x = (ci - (nx - 1) / 2 + SPIN_SHIFT) * dx
    y = (cj - (ny - 1) / 2) * dy
    w = np.empty(2 * ci.size)
    w[0::2] = xi - phi * y
    w[1::2] = eta + phi * x
    v = np.random.default_rng(0).standard_normal(2 * ci.size)
    for _ in range(100):                     # largest eigenvalue of M (power iteration)
        v = M @ v
        lam = np.linalg.norm(v)
        v /= lam
    L = 1.05 * lam
    length = (ci.max() - ci.min() + 1)
    steps = int(np.ceil(patch_lengths * length))
    q = np.zeros(2 * ci.size)
    gtol = tol * g.max()
    da = dx * dy
    hist = np.empty((steps, 3))
    for k in range(steps):
        b = w - (Aup @ q) / dx
        q = _step(M, b, g, q, L, gtol, max_iter)
        qx, qy = q[0::2], q[1::2]
        hist[k] = (qx.sum() * da, qy.sum() * da,
                   ((x - SPIN_SHIFT * dx) * qy - y * qx).sum() * da)
    tx = np.zeros((nx, ny))
    ty = np.zeros((nx, ny))
    tx[ci, cj] = q[0::2]
    ty[ci, cj] = q[1::2]
    return {"Fx": hist[-1, 0], "Fy": hist[-1, 1], "Mz": hist[-1, 2], "history": hist,
            "tx": tx, "ty": ty}
