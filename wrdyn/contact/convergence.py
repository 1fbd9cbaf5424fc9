"""A grid-converged exact reference for a wheel-rail point, and every model compared with it.

The exact solver's steady rolling is first order in the grid spacing (its slip is an upstream
difference), so two fine grids h1 < h2 on the same box extrapolate (Richardson) to the grid
limit F* = F(h1) + (F(h1) - F(h2)) h1 / (h2 - h1). That is the reference the fast-tier issue
(23) asks for ("a Richardson extrapolation over two fine fixed grids, for example dx = 0.2
and 0.3 mm"; not a 1.75x refinement, whose first-order grid shares much of the coarse grid's
bias). The default is the issue's 0.2 and 0.3 mm squares; a flange patch 40 mm long and 2 mm wide, which they do not resolve (10 cells across;
200 along, beyond GRID_MAX), gets 96 and 64 cells per side instead (REFERENCE_CELLS; h2 / h1
= 1.5 as for 0.3 / 0.2 mm). On tangent S1002/UIC60 points the two references agree within
0.2 % of mu Q (measured on three points: 0.01-0.19 %). Errors are in % of mu N of the wheel: |(dFx, dFy)| of the
track-axis forces / (mu Q), as ``wrdyn bench switch`` measures them.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from .point import MODELS, STEEL, solve_contact
from .wheel import normal_forces

REFERENCE_DX = (2e-4, 3e-4)     # [m], fixed square grids of the reference (the issue's)
REFERENCE_CELLS = (96, 64)      # cells per side of the fitted grids for narrow or long patches
MIN_ACROSS = 24                 # cells across the 0.3 mm grid below which REFERENCE_CELLS is used


@dataclass
class Reference:
    """The grid-converged exact solution of one point: Fx, Fy, Mz [N, N m] in the contact
    frame, track_force [N] in track axes, Fn [N]; the two solutions it extrapolates (fine,
    coarse: ContactResult), dx [m] of each, and ``spread``: |F(h1) - F*| in % of mu Fn (the
    fine grid's own error)."""

    Fn: float
    Fx: float
    Fy: float
    Mz: float
    track_force: np.ndarray
    fine: object
    coarse: object
    dx: tuple
    spread: float
    seconds: float = 0.0


def converged_exact(point, normal_force, creepage=None, mu=0.3, material=STEEL,
                    gap="asymmetric", dx=None, cells=None):
    """The Richardson-extrapolated exact solution of a geometry contact point (CONTACT's
    first-order discretisation on two grids over the same box). dx = (h1, h2) [m]: fixed
    square grids over the estimated patch box (over the fitted one when that needs more than
    GRID_MAX cells); cells = (n1, n2), n1 > n2: that many cells per side over the box fitted
    to the contact set (a normal pre-pass finds it); neither (default): the squares of
    REFERENCE_DX (0.2, 0.3 mm), or REFERENCE_CELLS (96, 64) for a patch that the 0.3 mm grid
    spans with fewer than MIN_ACROSS cells either way (a flange patch 2 mm wide). Other arguments as
    :func:`solve_contact`. Returns a :class:`Reference`."""
    from ..errors import WrdynError
    t0 = time.perf_counter()
    kw = dict(normal_force=normal_force, creepage=creepage, mu=mu, material=material,
              model="exact", gap=gap, exact_discretisation="first-order")
    f = c = None
    if cells is None:
        h1, h2 = (float(v) for v in (dx or REFERENCE_DX))
        for grid in ("box", "fitted"):
            try:
                c = solve_contact(point, dx=h2, dy=h2, exact_grid=grid, **kw)
                f = solve_contact(point, dx=h1, dy=h1, exact_grid=grid, **kw)
                break
            except WrdynError:      # the estimated box needs more than GRID_MAX cells
                if grid == "fitted" and dx is not None:
                    raise
                c = f = None
        if c is not None and dx is None and \
                min(c.info["grid"]["nx"], c.info["grid"]["ny"]) < MIN_ACROSS:
            c = None
    if c is None:
        kw["exact_grid"] = "fitted"
        n1, n2 = (int(v) for v in (cells or REFERENCE_CELLS))
        f = solve_contact(point, cells=n1, **kw)
        c = solve_contact(point, cells=n2, **kw)
    h1 = float(np.sqrt(f.info["grid"]["dx"] * f.info["grid"]["dy"]))
    h2 = float(np.sqrt(c.info["grid"]["dx"] * c.info["grid"]["dy"]))
    k = h1 / (h2 - h1)

    def ext(a, b):
        return a + k * (a - b)
    tf = ext(f.track_force, c.track_force)
    Fx, Fy = ext(f.Fx, c.Fx), ext(f.Fy, c.Fy)
    spread = 100.0 * float(np.hypot(f.Fx - Fx, f.Fy - Fy)) / (mu * f.Fn)
    return Reference(f.Fn, Fx, Fy, ext(f.Mz, c.Mz), tf, f, c, (h1, h2), spread,
                     time.perf_counter() - t0)


@dataclass
class Comparison:
    """One model on one wheel against the reference: ``error_pct`` |(dFx, dFy)| of the
    wheel's track-axis force / (mu Q) [%], its forces [N], ``grid`` (cells nx x ny, dx [m])
    of its largest patch, ``seconds`` of one solve of the wheel's points (warm), the models
    the switch used."""

    model: str
    side: str
    error_pct: float
    force: np.ndarray
    grid: dict
    seconds: float
    used: list = field(default_factory=list)


def compare_models(cg, side, vertical_load, models=tuple(MODELS), creepage=None, mu=0.3,
                   material=STEEL, gap="asymmetric", reference_dx=None, repeats=3):
    """Every model on one wheel of ContactGeometry ``cg`` against the grid-converged exact
    reference. The wheel's load is split over its points once (one rigid approach, Hertz
    stiffness: :func:`normal_forces`) and each model solves each point at that normal force,
    as the reference does, so that only the contact model differs. Returns
    (reference wheel force [N] (track x, y, z), [Reference per point], [Comparison per model])."""
    pts = cg.left if side == "left" else cg.right
    fn = normal_forces(pts, vertical_load, material)
    loaded = [(p, float(f)) for p, f in zip(pts, fn) if f > 0]
    refs = [converged_exact(p, f, creepage, mu, material, gap, reference_dx) for p, f in loaded]
    ref_force = sum((r.track_force for r in refs), np.zeros(3))
    rows = []
    for m in models:
        best = np.inf
        for _ in range(max(1, repeats)):     # the first call may compile or size a grid
            t0 = time.perf_counter()
            res = [solve_contact(p, normal_force=f, creepage=creepage, mu=mu, material=material,
                                 model=m, gap=gap) for p, f in loaded]
            best = min(best, time.perf_counter() - t0)
        force = sum((r.track_force for r in res), np.zeros(3))
        err = 100.0 * float(np.hypot(*(force[:2] - ref_force[:2]))) / (mu * vertical_load)
        grids = [r.grid for r in res if r.grid]
        grid = max(grids, key=lambda g: g["nx"] * g["ny"]) if grids else None
        rows.append(Comparison(m, side, err, force, grid, best, [r.model for r in res]))
    return ref_force, refs, rows
