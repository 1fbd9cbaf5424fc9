"""Kalker's exact theory for one gap grid: the Python API over :func:`kernel.exact_solve`
(``solve_patch(..., model="exact")``)."""
from functools import lru_cache

import numpy as np

from ...errors import WrdynError
from ...kernels.status import NO_CONTACT, STATUS_TEXT
from ..result import ContactResult
from . import kernel as ek
from .steady_rolling import SPIN_SHIFT

NORMAL_TOL = 1e-9       # load-relative change of the pressure per CG iteration
TANGENTIAL_TOL = 1e-6   # largest traction change, relative to mu max(p)


@lru_cache(maxsize=8)
def _workspace(nx, ny):
    """Workspace per grid shape (cached: the influence setup inside is reused while the grid's
    spacing and material stay the same)."""
    return ek.workspace(nx, ny)


def exact(gap, dx, dy, material, normal_force, penetration, creepage, mu,
          normal_tol=NORMAL_TOL, tangential_tol=TANGENTIAL_TOL, max_iter=500,
          dense_max=ek.DENSE_MAX, warm_start=None, spin_shift=SPIN_SHIFT, order=1):
    """Normal problem (Polonsky-Keer, prescribed load or penetration), then steady rolling.

    The workspace is cached per grid shape and reused between calls: call it from one
    thread per process (Dask workers are processes; run parallel sweeps that way).
    dense_max: contact elements up to which steady rolling forms the dense operator.
    warm_start: a previous ContactResult on a grid of the same shape; the normal solver starts
    from its pressure (prescribed load), the tangential one from its tractions (its slip and
    adhesion sets follow from them).
    spin_shift: elements upstream at which the spin's rigid slip is taken (a discretisation
    choice, benchmarks/spin_discretisation.py); order: the slip's upstream difference, 1
    (CONTACT's) or 2 (second order; the spin shift is then 0: :mod:`steady_rolling`).
    """
    nx, ny = gap.shape
    ws = _workspace(nx, ny)
    p, qx, qy, sx, sy, stick = (np.zeros((nx, ny)) for _ in range(6))
    if warm_start is not None and not isinstance(warm_start, ContactResult):
        raise WrdynError(f"warm_start must be a ContactResult, got {type(warm_start).__name__}")
    warm = warm_start is not None and warm_start.tx is not None
    if warm:
        if np.shape(warm_start.tx) != (nx, ny):
            raise WrdynError(f"warm_start has a {np.shape(warm_start.tx)} grid, the gap is "
                             f"{(nx, ny)}: warm starts need the same grid")
        qx[:] = warm_start.tx
        qy[:] = warm_start.ty
        if warm_start.pressure is not None:
            p[:] = warm_start.pressure
    out = np.zeros(ek.EX_SIZE)
    force_mode = normal_force is not None
    xi, eta, phi = creepage
    st = ek.exact_solve(np.ascontiguousarray(gap, dtype=np.float64), float(dx), float(dy),
                        float(material.G), float(material.nu), force_mode,
                        float(normal_force if force_mode else penetration), float(xi),
                        float(eta), float(phi), float(mu), normal_tol, tangential_tol,
                        int(max_iter), int(dense_max), warm, float(spin_shift), ws, p, qx,
                        qy, sx, sy, stick, out, int(order))
    return result_from_kernel("exact", st, out, nx, ny, dx, dy, p, qx, qy, sx, sy, stick)


def result_from_kernel(model, st, out, nx, ny, dx, dy, p, qx, qy, sx, sy, stick):
    """ContactResult from exact_solve's outputs."""
    x = (np.arange(nx) - (nx - 1) / 2) * dx
    y = (np.arange(ny) - (ny - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    if st == NO_CONTACT:
        return ContactResult.no_contact(model, X, Y, penetration=float(out[ek.EX_PEN]))
    info = {"normal_iterations": int(out[ek.EX_NIT]),
            "tangential_iterations": int(out[ek.EX_TIT]), "products": int(out[ek.EX_OPS]),
            "tangential_route": "dense" if out[ek.EX_DENSE] else "fft",
            "patch_at_grid_edge": bool(out[ek.EX_EDGE])}
    return ContactResult(float(out[ek.EX_FN]), float(out[ek.EX_FX]), float(out[ek.EX_FY]),
                         float(out[ek.EX_MZ]), float(out[ek.EX_PEN]), float(out[ek.EX_AREA]),
                         float(out[ek.EX_PMAX]), model,
                         "ok" if st == 0 else STATUS_TEXT.get(int(st), str(st)), None, X, Y, p,
                         qx, qy, stick.astype(bool), sx, sy, info=info)
