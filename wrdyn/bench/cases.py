"""One benchmark case, solved on a worker: the reference and every strategy asked for.

A case is a small dict (it travels to the worker):

* ``kind="patch"``: a Hertzian bank case (wrdyn.contact.bank): shape a/b, creepages; the
  models solve it on its quadratic gap (``Strategy.cells`` elements per side); the reference is
  the exact solver on ``ref_cells`` per side. "auto" has no patch-level form (the switch reads a
  wheel-rail point's gap) and is left out of this scenario.
* ``kind="point"``: one contact point of a wheel-rail position: the setup (profiles,
  placement), dy [m], yaw [rad], the point's index on the right wheel, the wheel load [N]
  shared over its points by Hertz (wrdyn.contact.normal_forces, the same for every strategy),
  the wheelset's velocities for the kinematic creepages (vx, vy [m/s], yaw rate [rad/s]) and a
  creepage scale. Reference: the exact solver on the asymmetric gap with the patch's grid
  refined 1.75 times (about 49 cells per side).

Each solve is timed on the worker: cheap models are repeated until 2 ms have passed and the
median is kept; every model is solved once untimed per process first (numba's cache load).
Metrics per solve: Fn, Fx, Fy, Mz [N, N m], area [m^2], pmax [Pa], USFD wear rate of the patch
[ug per m rolled] (wrdyn.contact.wear), the model used, status, cost [us].
"""
import statistics
import time
from functools import lru_cache

from ..contact.wear import usfd_rate
from .strategies import Strategy

_WARM = set()
REPEAT_UNTIL = 2e-3


def metrics(res, cost_s):
    """The numbers a strategy is judged on (SI; wear in ug per metre rolled)."""
    wear = usfd_rate(res)
    return {"Fn": float(res.Fn), "Fx": float(res.Fx), "Fy": float(res.Fy), "Mz": float(res.Mz),
            "area": float(res.area), "pmax": float(res.pmax), "wear": wear,
            "model": res.model, "status": res.status, "cost_us": cost_s * 1e6}


def timed(solve, warm_key):
    """(result, cost [s]): median of repeats for cheap solves, one run for dear ones."""
    if warm_key not in _WARM:
        solve()
        _WARM.add(warm_key)
    times = []
    t_all = time.perf_counter()
    while True:
        t0 = time.perf_counter()
        res = solve()
        times.append(time.perf_counter() - t0)
        if time.perf_counter() - t_all > REPEAT_UNTIL or len(times) >= 200:
            break
    return res, statistics.median(times)


@lru_cache(maxsize=8)
def wheelset(wheel, rail, gauge, back_to_back, nominal_radius, rail_inclination):
    from ..geometry import Wheelset
    return Wheelset(wheel, rail, gauge=gauge, back_to_back=back_to_back,
                    nominal_radius=nominal_radius, rail_inclination=rail_inclination)


@lru_cache(maxsize=8)
def _bank_gap(a_over_b, n):
    from ..contact.bank import bank_gap
    return bank_gap(a_over_b, n)


def point_of(case):
    """(point, normal force [N], creepage, material) of a point case."""
    from ..contact.wheel import normal_forces
    from ..material import Material
    s = case["setup"]
    ws = wheelset(s["wheel"], s["rail"], s["gauge"], s["back_to_back"], s["nominal_radius"],
                  s["rail_inclination"])
    cg = ws.contact_geometry(case["dy"], case["yaw"])
    cg.creepages(vx=case["vx"], vy=case.get("vy", 0.0), yaw_rate=case.get("yaw_rate", 0.0))
    mat = Material(E=case["E"], nu=case["nu"])
    fn = normal_forces(cg.right, case["load"], mat)
    k = case["point"]
    if k >= len(cg.right):
        raise RuntimeError(f"position dy={case['dy']} yaw={case['yaw']} has no point {k}")
    p = cg.right[k]
    return p, float(fn[k]), tuple(case["creep_scale"] * c for c in p.creepage), mat


def _solve_point(case, strategy, p, f, cr, mat):
    return timed(lambda: strategy.solve_point(p, f, cr, case["mu"], mat),
                 ("point", strategy.model, strategy.gap, strategy.tangential))


REFINE = 1.75


def refined_exact(point, **kw):
    """(coarse, reference): the exact solver on the asymmetric gap on its automatic grid, and
    again with that grid refined REFINE times (about 49 cells per side); kw as solve_contact's
    (normal_force, creepage, mu, material)."""
    from ..contact.point import solve_contact
    coarse = solve_contact(point, model="exact", gap="asymmetric", **kw)
    g = coarse.info["grid"]
    ref = solve_contact(point, model="exact", gap="asymmetric", dx=g["dx"] / REFINE,
                        dy=g["dy"] / REFINE, **kw)
    return coarse, ref


def _reference_point(case, p, f, cr, mat):
    """The point's reference: the grid-converged exact solution (wrdyn.contact.convergence,
    Richardson over two fine grids; issue 23), as a ContactResult of its fine grid with the
    extrapolated forces."""
    from dataclasses import replace

    from ..contact.convergence import converged_exact
    t0 = time.perf_counter()
    r = converged_exact(p, f, cr, case["mu"], mat)
    ref = replace(r.fine, Fx=r.Fx, Fy=r.Fy, Mz=r.Mz)
    return ref, time.perf_counter() - t0


def _solve_patch(case, strategy):
    from ..contact.bank import MATERIAL, NORMAL_FORCE
    from ..contact.patch import solve_patch
    cells = strategy.grid_cells or strategy.cells
    gap, dx, dy, _ = _bank_gap(case["a_over_b"], cells)
    model = strategy.model
    tang = strategy.tangential_arg
    return timed(lambda: solve_patch(gap, dx, dy, MATERIAL, normal_force=NORMAL_FORCE,
                                     creepage=case["creepage"], mu=case["mu"], model=model,
                                     tangential=tang),
                 ("patch", model, cells, strategy.tangential))


def solve_case(payload):
    """Task: {"case": ..., "strategies": [Strategy fields], "ref": metrics or None} ->
    {"ref": metrics, strategy key: metrics}."""
    case = payload["case"]
    strategies = [Strategy(**s) for s in payload["strategies"]]
    out = {}
    if case["kind"] == "patch":
        if payload.get("ref") is None:
            s = Strategy("reference", "exact", cells=case["ref_cells"])
            res, t = _solve_patch(case, s)
            out["ref"] = metrics(res, t)
        for s in strategies:
            if s.model != "auto":
                out[s.key] = _guarded(lambda: metrics(*_solve_patch(case, s)))
        return out
    p, f, cr, mat = point_of(case)
    if payload.get("ref") is None:
        res, t = _reference_point(case, p, f, cr, mat)
        out["ref"] = metrics(res, t)
    for s in strategies:
        out[s.key] = _guarded(lambda: _point_metrics(case, s, p, f, cr, mat))
    return out


def _point_metrics(case, s, p, f, cr, mat):
    res, t = _solve_point(case, s, p, f, cr, mat)
    m = metrics(res, t)
    if res.nonellipticity is not None:
        m["nonellipticity"] = float(res.nonellipticity)
    return m


def _guarded(fn):
    """A strategy that raises on this case is recorded with its error; the case's other
    strategies still count."""
    try:
        return fn()
    except Exception as e:
        return {"error": f"{type(e).__name__}: {e}"}
