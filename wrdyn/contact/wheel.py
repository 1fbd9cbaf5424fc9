"""Wheel and batch level: a wheel's contact points under its vertical load, forces on the
wheelset in track axes, and many positions x models in one compiled call (Python API over
:mod:`wheel_kernels`)."""
from dataclasses import dataclass

import numpy as np

from .. import limits
from ..errors import WrdynError, check_choice
from ..geometry import kernels as gkern
from . import point_kernels as pk
from . import wheel_kernels as wk
from .point import (GRID_MAX, MODEL_NAMES, STEEL, _cached_workspace, auto_settings,
                    check_gap_kind, check_model, grid_spacing, kernel_resolution, mat_array,
                    solve_contact)


@dataclass
class WheelContact:
    """A wheel's contact: ``points`` (ContactPoint), ``results`` (ContactResult, same order),
    ``force`` [N] and ``moment`` [N m] from the rails ON THE WHEELSET through this wheel, track
    axes, moment about the wheelset centre; ``vertical_load`` [N] as prescribed."""

    side: str
    points: list
    results: list
    force: np.ndarray
    moment: np.ndarray
    vertical_load: float


def normal_forces(points, vertical_load, material=STEEL):
    """Normal force [N] of each contact point of one wheel under the vertical wheel load [N]
    (one rigid approach of the wheel, Hertz stiffness per point; sum Fn n_z = load)."""
    q = limits.force("vertical_load", vertical_load)
    if not points:
        return np.zeros(0)
    pts = np.array([p._record for p in points])
    fn = np.zeros(len(points))
    wk.load_split(pts, len(points), q, material.E_star, np.zeros(8), fn)
    return fn


def solve_wheel(cg, side, vertical_load, creepage=None, mu=0.3, material=STEEL, model="auto",
                gap="asymmetric", dx=None, dy=None, tangential=None):
    """All contact points of one wheel (``side`` "left" | "right") of ContactGeometry ``cg``
    under the vertical wheel load [N]; other arguments as :func:`solve_contact` (creepage None:
    each point's kinematic creepages). The vertical force on the wheelset, creep forces
    included, carries the load (as :func:`wheel_kernels.solve_side`). Returns a WheelContact."""
    from ..geometry.wheelset import ContactGeometry
    if not isinstance(cg, ContactGeometry):
        raise WrdynError(f"cg must be a wrdyn.ContactGeometry, got {type(cg).__name__}")
    check_choice("side", side, ("left", "right"))
    pts = cg.left if side == "left" else cg.right
    q = limits.force("vertical_load", vertical_load)
    qn = q
    for _ in range(wk.LOAD_ITER):
        fn = normal_forces(pts, qn, material)
        results = []
        force = np.zeros(3)
        moment = np.zeros(3)
        for p, f in zip(pts, fn):
            if f <= 0:
                from .result import ContactResult
                r = ContactResult.no_contact(model)
                r.track_force, r.track_moment = np.zeros(3), np.zeros(3)
            else:
                r = solve_contact(p, normal_force=f, creepage=creepage, mu=mu,
                                  material=material, model=model, gap=gap, dx=dx, dy=dy,
                                  tangential=tangential)
            results.append(r)
            force += r.track_force
            moment += r.track_moment
        if not force[2] > 0 or abs(force[2] - q) <= wk.LOAD_TOL * q:
            break
        f = q / force[2]
        if abs(f - 1.0) <= wk.LOAD_SCALE:      # as wheel_kernels._scale_points
            for r in results:
                if r.Fn > 0:
                    r.Fn, r.Fx, r.Fy, r.Mz = r.Fn * f, r.Fx * f, r.Fy * f, r.Mz * f
                    r.area, r.penetration = r.area * f ** (2 / 3), r.penetration * f ** (2 / 3)
                    r.pmax *= f ** (1 / 3)
                    r.track_force, r.track_moment = r.track_force * f, r.track_moment * f
                    r.info["load_scaled"] = f
            force, moment = force * f, moment * f
            break
        qn *= f
    return WheelContact(side, list(pts), results, force, moment, float(vertical_load))


def _numbers(name, value, unit):
    """``value`` as a float array if it is a number or an array-like of numbers, else
    WrdynError naming it. Text is not a number: numpy would parse "1.5" and b"1" as floats."""
    msg = f"{name} must be a number or a sequence of numbers [{unit}], got {value!r}"
    if isinstance(value, (str, bytes)):
        raise WrdynError(msg)
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise WrdynError(msg) from None
    if raw.dtype.kind == "O" and all(isinstance(x, (int, float, np.integer, np.floating))
                                     and not isinstance(x, (bool, np.bool_)) for x in raw.flat):
        pass                                  # e.g. a Python int beyond int64
    elif raw.dtype.kind not in "iuf":
        raise WrdynError(msg)
    try:
        return raw.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise WrdynError(msg) from None


def _real_array(name, value, bound, unit):
    """A 1-D float array of finite values within +-bound, or WrdynError naming it."""
    a = np.atleast_1d(_numbers(name, value, unit))
    if a.ndim != 1 or a.size == 0:
        raise WrdynError(f"{name} must be a number or a 1-D sequence [{unit}], got shape {a.shape}")
    bad = ~(np.isfinite(a) & (np.abs(a) <= bound))
    if bad.any():
        raise WrdynError(f"{name} must be finite and within +-{bound:g} {unit}, got "
                         f"{a[bad][0]!r}")
    return a


def solve_contacts(wheelset, dy, yaw=0.0, vertical_load=83.3e3, models=("auto",), vx=83.3,
                   vy=0.0, yaw_rate=0.0, omega=None, mu=0.3, material=STEEL, gap="asymmetric",
                   dx=None, dy_grid=None):
    """Many wheelset positions x contact models in one compiled call (sweeps, integrators).

    dy, yaw: lateral shifts [m] and yaw angles [rad] (broadcast to one length n);
    vertical_load: wheel load [N] (scalar, or [n, 2] left/right); models: names; vx [m/s],
    vy [m/s], yaw_rate [rad/s], omega [rad/s] (default vx / nominal radius) for the kinematic
    creepages. Returns a dict of arrays, side axis 0 left, 1 right:
    ``force`` [n, m, 2, 3] and ``moment`` [n, m, 2, 3] on the wheelset (track axes, about its
    centre); ``Fn, Fx, Fy, Mz, area, pmax, penetration, nonellipticity, model``
    [n, m, 2, MAX_POINTS] per contact point (contact frame; model 1 hertz-fastsim, 2 kp,
    3 exact, 0 no point); ``n_points`` [n, m, 2]; ``status`` [n, m, 2] (0 ok, 1 not
    converged, 2 no contact (also a position beyond the rails: zero forces), 4 patch at grid
    edge, 5 derailed: touching beyond the flange tip; ``STATUS_TEXT``); ``roll`` [n].
    """
    from ..geometry.wheelset import Wheelset
    if not isinstance(wheelset, Wheelset):
        raise WrdynError(f"wheelset must be a wrdyn.Wheelset, got {type(wheelset).__name__}")
    dys = _real_array("dy", dy, limits.DY_MAX, "m")
    yaws = _real_array("yaw", yaw, limits.YAW_MAX, "rad")
    try:
        dys, yaws = np.broadcast_arrays(dys, yaws)
    except ValueError:
        raise WrdynError(f"dy and yaw must broadcast to one length, got shapes {dys.shape} "
                         f"and {yaws.shape}") from None
    dys, yaws = np.ascontiguousarray(dys), np.ascontiguousarray(yaws)
    n = dys.shape[0]
    try:
        loads = np.broadcast_to(_numbers("vertical_load", vertical_load, "N"), (n, 2)).copy()
    except ValueError:
        raise WrdynError(f"vertical_load must be a scalar or [n, 2] of numbers [N], got "
                         f"{vertical_load!r}") from None
    if not (np.isfinite(loads).all() and (loads >= limits.FORCE_MIN).all()
            and (loads <= limits.FORCE_MAX).all()):
        raise WrdynError(f"vertical_load must be in [{limits.FORCE_MIN:g}, {limits.FORCE_MAX:g}] "
                         f"N, got {vertical_load!r}")
    if isinstance(models, str) or not hasattr(models, "__iter__"):
        raise WrdynError(f"models must be a sequence of model names, got {models!r}")
    codes = np.array([check_model(m, f"models[{k}]") for k, m in enumerate(models)],
                     dtype=np.int64)
    kind = check_gap_kind(gap)
    mu = limits.friction(mu)
    vx = limits.speed("vx", vx)
    omega = vx / wheelset.nominal_radius if omega is None else limits.rate("omega", omega)
    vel = np.tile([vx, limits.velocity("vy", vy), 0.0, 0.0, limits.rate("yaw_rate", yaw_rate),
                   omega], (n, 1))
    dxy = grid_spacing(dx, dy_grid)
    ws, g, v, grids, grids2 = _cached_workspace(GRID_MAX, GRID_MAX)
    thr = auto_settings()
    m = codes.shape[0]
    geo = np.zeros((n, wk.GEO_SIZE))
    pout = np.zeros((n, m, 2, wk.MAX_POINTS, pk.PO_SIZE))
    wout = np.zeros((n, m, 2, wk.WH_SIZE))
    work = np.zeros((9, 512))
    pts = np.zeros((wk.MAX_POINTS, gkern.PT_SIZE))
    creep = np.zeros((wk.MAX_POINTS, 3))
    fn = np.zeros(wk.MAX_POINTS)
    wb = wheelset
    prof = (wb._wbp, wb._wc, wb._rbp, wb._rc, float(wb.nominal_radius), float(wb._eta0))
    wk.batch(dys, yaws, vel, loads, codes, kind, mu, mat_array(material), thr, dxy,
             kernel_resolution(), prof, float(wb.max_gap),
             float(wb.flange_tip_y), g, v, work,
             pts, creep, fn, ws, grids, grids2, geo, pout, wout)
    out = {"roll": geo[:, wk.GEO_ROLL].copy(), "force": wout[..., 0:3].copy(),
           "moment": wout[..., 3:6].copy(), "n_points": wout[..., wk.WH_NPTS].astype(int),
           "status": wout[..., wk.WH_STATUS].astype(int)}
    for key, col in (("Fn", pk.PO_FN), ("Fx", pk.PO_FX), ("Fy", pk.PO_FY), ("Mz", pk.PO_MZ),
                     ("area", pk.PO_AREA), ("pmax", pk.PO_PMAX), ("penetration", pk.PO_PEN),
                     ("nonellipticity", pk.PO_NE)):
        out[key] = pout[..., col].copy()
    out["model"] = pout[..., pk.PO_MODEL].astype(int)
    out["model_names"] = dict(MODEL_NAMES)
    return out
