"""``solve_contact``: a geometry contact point through Hertz + FASTSIM, KP, the exact solver,
or the nonellipticity switch ("auto"); the Python API over :mod:`point_kernels`."""
import json
from functools import lru_cache

import numpy as np

from .. import limits
from ..errors import WrdynError, check_choice
from ..kernels.status import STATUS_TEXT
from ..material import Material, check_material
from ..profiles.standard import models_dir
from . import point_kernels as pk
from .exact import kernel as ek
from .fastsim import check_creepage
from .kalker_coefficients import table
from .kp.kernels import R_ROWS, W_ROWS
from .result import ContactResult

MODELS = {"auto": 0, "hertz-fastsim": 1, "kp": 2, "exact": 3}
MODEL_NAMES = {1: "hertz-fastsim", 2: "kp", 3: "exact"}
GAPS = {"elliptic": 0, "nonelliptic": 1, "asymmetric": 2}
GAP_NAMES = {v: k for k, v in GAPS.items()}
STEEL = Material(E=206e9, nu=0.28)     # the seed's wheel and rail steel
GRID_MAX = 192                         # cells per side of the KP / exact grids
AUTO_RESOLUTION = (40, 28, 20)         # cells per side (KP, exact) when dx is not given, and
                                       # FASTSIM's elements per strip and strips


@lru_cache(maxsize=None)
def thresholds():
    """The switch's thresholds (t1, w1, t2, w2) and their record, models/switch/thresholds.json."""
    with open(models_dir() / "switch" / "thresholds.json") as fh:
        rec = json.load(fh)
    t = rec["thresholds"]
    return np.array([t["t1"], t["w1"], t["t2"], t["w2"]], dtype=np.float64), rec


def check_thresholds(value):
    """The switch thresholds as float64[4] (t1, w1, t2, w2); None = the calibrated ones."""
    if value is None:
        return thresholds()[0]
    try:
        t = [float(v) for v in value]
    except (TypeError, ValueError):
        raise WrdynError(f"thresholds must be (t1, w1, t2, w2), got {value!r}") from None
    if len(t) != 4 or not all(np.isfinite(t)) or min(t) < 0 or t[0] > t[2] or \
            t[1] > t[0] or t[3] > t[2]:
        raise WrdynError("thresholds must be four finite numbers (t1, w1, t2, w2) with "
                         f"0 <= w1 <= t1 <= t2 and 0 <= w2 <= t2, got {value!r}")
    return np.array(t)


def default_tangential(model):
    """The tangential models of a model's tiers when none is given: FASTSIM, and for auto
    the switch's calibrated choice (models/switch/thresholds.json "tangential")."""
    if model in (0, "auto"):
        return thresholds()[1].get("tangential", "fastsim")
    return "fastsim"


EXACT_GRIDS = {"box": 0, "fitted": 1}          # point_kernels SCHEME_FITTED
EXACT_DISCRETISATIONS = {"first-order": 0, "richardson": 2, "second-order": 4}


def resolution(model, cells=None, exact_grid=None, exact_discretisation=None):
    """resn of the kernels: (KP cells, exact cells, FASTSIM elements) per side and the exact
    tier's scheme (the sum of EXACT_GRIDS's and EXACT_DISCRETISATIONS's flags), int64.
    None: "box" and "first-order" (CONTACT's), for "auto" the calibrated models/switch/
    thresholds.json "resolution" choice."""
    r = thresholds()[1].get("resolution") if model in (0, "auto") else None
    if exact_grid is None:
        exact_grid = (r or {}).get("exact_grid", "box")
    if exact_discretisation is None:
        exact_discretisation = (r or {}).get("exact_discretisation", "first-order")
    scheme = EXACT_GRIDS[check_choice("exact_grid", exact_grid, EXACT_GRIDS)] + \
        EXACT_DISCRETISATIONS[check_choice("exact_discretisation", exact_discretisation,
                                           EXACT_DISCRETISATIONS)]
    if cells is not None:
        if isinstance(cells, bool) or not isinstance(cells, (int, np.integer)) or not 6 <= cells <= GRID_MAX // 2:
            raise WrdynError(f"cells must be an integer in [6, {GRID_MAX // 2}], got {cells!r}")
        return np.array((cells, cells, AUTO_RESOLUTION[2], scheme), dtype=np.int64)
    if r:
        return np.array((r["kp"], r["exact"], AUTO_RESOLUTION[2], scheme), dtype=np.int64)
    return np.array((*AUTO_RESOLUTION, scheme), dtype=np.int64)


def kernel_resolution():
    """resn of the callers that serve every model with one array (the dynamics, the FMU,
    batches): AUTO_RESOLUTION for an explicitly chosen model (CONTACT's discretisation for the
    exact solver), then auto's exact tier, the calibrated cells and scheme
    (models/switch/thresholds.json "resolution"), int64[6]."""
    a = resolution(0)
    return np.array((*AUTO_RESOLUTION, 0, a[1], a[3]), dtype=np.int64)


def auto_settings():
    """thr of the kernels for batches, the dynamics and the FMU: the calibrated thresholds and
    the calibrated tiers' tangential settings (applied under auto only)."""
    from .tangential.api import settings
    t, rec = thresholds()
    return np.concatenate([t, settings(rec.get("tangential", "fastsim"), auto_only=True)])


def switch_settings(thresholds_, tangential, slope, model):
    """The kernels' thr array: the switch thresholds and the tangential settings."""
    from .tangential.api import settings
    return np.concatenate([check_thresholds(thresholds_),
                           settings(tangential, slope, default_tangential(model))])


def point_workspace(nx_max=GRID_MAX, ny_max=GRID_MAX, warm_slots=0, freeze_slots=0):
    """Workspace tuple of :func:`point_kernels.solve_point` for grids up to nx_max x ny_max.

    warm_slots: stores for warm starts of the exact solver (one per contact point the caller
    follows through time, e.g. wheelsets x 2 sides x MAX_POINTS in the dynamics): ws[13] the
    last pressure and tractions, ws[14] their grid (nx, ny, dx, dy, valid), ws[15] = (first
    slot of the wheel being solved, slot of the point: set by the wheel kernels; -1 none;
    a guess of the wheel's normal-load ratio Qn / Q for :func:`solve_side`, 0 none; the
    freeze mode, :data:`point_kernels.FZ_OFF` (0) unless the caller sets it).
    freeze_slots: records of the frozen-grid mechanism, ws[16][slot, FZ_SIZE], one per
    contact point as the warm-start slots count them (see :mod:`point_kernels`, "Frozen
    grids": a caller differencing the contact records each point's grid, switch choice and
    load path in one evaluation and reuses them in its perturbed ones)."""
    n = nx_max * ny_max
    g, v = table()
    return (np.zeros(1), np.zeros(n), np.zeros(16), np.zeros(nx_max),
            np.zeros(W_ROWS * ny_max), np.zeros(R_ROWS * ny_max), np.zeros(16), np.zeros(10),
            ek.workspace(nx_max, ny_max), np.zeros(ek.EX_SIZE), np.zeros((3, pk.NLINE)),
            np.zeros(64), np.zeros(32), np.zeros((warm_slots, 3, n if warm_slots else 1)),
            np.zeros((warm_slots, 5)), np.array([-1.0, -1.0, 0.0, pk.FZ_OFF, pk.FZ_ALL]),
            np.zeros((freeze_slots, pk.FZ_SIZE))), g, v


@lru_cache(maxsize=2)
def _cached_workspace(nx_max, ny_max):
    ws, g, v = point_workspace(nx_max, ny_max)
    n = nx_max * ny_max
    return ws, g, v, np.zeros((pk.NGRID, n)), np.zeros((pk.NGRID, n))


def check_model(model, name="model"):
    return MODELS[check_choice(name, model, MODELS)]


def check_gap_kind(gap):
    return GAPS[check_choice("gap", gap, GAPS)]


def grid_spacing(dx, dy):
    """(dx, dy) [m] for the kernels: (0, 0) = auto."""
    if dx is None:
        if dy is not None:
            raise WrdynError(f"give dx with dy, got dx=None, dy={dy!r}")
        return np.zeros(2)
    dx = limits.step("dx", dx)
    dy = dx if dy is None else limits.step("dy", dy)
    return np.array([dx, dy])


def mat_array(material):
    check_material(material)
    return np.array([material.E_star, material.G, material.nu])


def solve_contact(point, normal_force=None, penetration=None, creepage=None, mu=0.3,
                  material=STEEL, model="auto", gap="asymmetric", dx=None, dy=None,
                  thresholds=None, tangential=None, slope=None, cells=None,
                  error_estimate=False, exact_grid=None, exact_discretisation=None):
    """Solve the contact patch of a geometry contact point (SI units).

    point: a :class:`wrdyn.ContactPoint` (from ``Wheelset.contact_geometry``);
    normal_force [N] or penetration [m] (rigid approach beyond the point's zero: a second,
    not yet touching point has a positive gap to close first); creepage: None for the
    kinematic creepages of the point (``ContactGeometry.creepages``; free rolling at the
    nominal radius when they were not computed) or (xi, eta, phi [1/m]); mu [-];
    material (default: steel, E = 206 GPa, nu = 0.28); model: "auto" (the nonellipticity
    switch), "hertz-fastsim" (always the point's elliptic gap A x^2 + B y^2), "kp", "exact";
    gap: "elliptic" | "nonelliptic" | "asymmetric", the gap grid of KP and the exact solver;
    dx, dy [m]: their grid spacing (default: 40 (KP) and 28 (exact) cells over the estimated
    patch box, which is grown while the patch touches its edge); thresholds: the switch's
    (t1, w1, t2, w2) for model="auto" (default the calibrated ones, models/switch/): below
    t1 - w1 Hertz + FASTSIM, from t1 + w1 to t2 - w2 KP, beyond t2 + w2 exact, blended
    inside the bands; tangential: the tangential model of the Hertz and KP tiers
    (wrdyn.contact.tangential: "fastsim", "fastsim-elliptic", "fastsim-slope",
    "fastsim-l-slip", "fastsim-blend", "fastrip", "carter-strips", "carter-strips-table"; one
    name or {"hertz": ..., "kp": ...}; default "fastsim",
    and for "auto" the calibrated choice of models/switch/thresholds.json); slope:
    (k0, alpha_inf, beta) of "fastsim-slope"; cells: elements per side of the automatic
    KP and exact grids (default 40 for KP, 28 for the exact solver, and for "auto" the
    calibrated tiers' models/switch/thresholds.json "resolution"); error_estimate: when the
    exact solver gave the result, solve it again on a grid 1.5 times coarser and put
    Richardson's estimate of the fine grid's discretisation error (first order:
    2 |F(1.5 h) - F(h)|) in ``res.discretisation_error`` (costs about 40 % more);
    exact_grid: the exact solver's grid, "box" (the estimated patch box, as above) or
    "fitted" (a normal pre-pass on a 12-cell grid finds the contact set; ``cells`` then span
    it plus one pre-pass cell per side); exact_discretisation: "first-order" (CONTACT's
    steady-rolling slip difference; with "box" it reproduces CONTACT), "richardson" (the
    tangential forces extrapolated over a second grid 1.5 times coarser on the same box:
    the first-order error cancelled; the grids hold the fine solution) or "second-order"
    (the slip's second-order upstream difference, wrdyn.contact.exact.steady_rolling);
    None: "box", "first-order", for "auto" the calibrated choice (thresholds.json
    "resolution").

    Returns a ContactResult: forces ON THE WHEEL in the point's contact frame, Mz about the
    contact point, grids with x, y from the contact point; ``model`` the model that was used
    (the dominant one when two are blended: ``info["blend"]``), ``nonellipticity`` the
    switch's measure (``info["nonellipticity_parts"]``), ``track_force`` and
    ``track_moment`` the load on the wheelset in track axes [N], [N m] about its centre.
    """
    from ..geometry.wheelset import ContactPoint
    if not isinstance(point, ContactPoint):
        raise WrdynError(f"point must be a wrdyn.ContactPoint, got {type(point).__name__}")
    m = check_model(model)
    kind = check_gap_kind(gap)
    mu = limits.friction(mu)
    mat = mat_array(material)
    if (normal_force is None) == (penetration is None):
        raise WrdynError("give exactly one of normal_force and penetration, got "
                         f"normal_force={normal_force!r}, penetration={penetration!r}")
    force_mode = normal_force is not None
    load = limits.force("normal_force", normal_force) if force_mode else \
        limits.penetration("penetration", penetration)
    if creepage is None:
        if point.creepage is None:
            point._geometry.creepages(vx=1.0)
        creepage = point.creepage
    xi, eta, phi = check_creepage(creepage)
    dxy = grid_spacing(dx, dy)
    if not (point.A > 0 and point.B > 0):
        raise WrdynError(f"the point's curvatures must be positive (A={point.A!r}, B={point.B!r} "
                         "1/m): a concave gap has no Hertz estimate to size the patch from")
    ws, g, v, grids, grids2 = _cached_workspace(GRID_MAX, GRID_MAX)
    cg = point._geometry
    pose = np.array(cg._side_pose(point.side) + (cg.zc,))
    wsd = cg.wheelset
    prof = (wsd._wbp, wsd._wc, wsd._rbp, wsd._rc, float(wsd.nominal_radius), float(wsd._eta0))
    out = np.zeros(pk.PO_SIZE)
    thr = switch_settings(thresholds, tangential, slope, m)
    st = pk.solve_point(point._record, pose, prof, kind, m, force_mode, load, xi, eta, phi, mu,
                        mat, thr, dxy, resolution(m, cells, exact_grid, exact_discretisation), g,
                        v, ws, grids, grids2, out)
    if st in (3, 6):                 # BAD_INPUT, GRID_TOO_LARGE
        raise WrdynError(f"the grid needed for this patch exceeds {GRID_MAX} x {GRID_MAX} cells "
                         f"at dx={dx!r} m: give a coarser dx")
    res = result(point, out, grids, st)
    if error_estimate and res.model == "exact" and res.status == "ok" and "blend" not in res.info:
        g = res.info["grid"]
        coarse = solve_contact(point, normal_force=normal_force, penetration=penetration,
                               creepage=(xi, eta, phi), mu=mu, material=material,
                               model="exact", gap=gap, dx=1.5 * g["dx"], dy=1.5 * g["dy"])
        res.info["discretisation_error"] = discretisation_error(res, coarse, mu)
    return res


def discretisation_error(fine, coarse, mu, ratio=1.5):
    """Richardson's estimate of the fine grid's error from a grid ``ratio`` times coarser,
    for a first-order scheme (F(h) = F* + c h): |F(h) - F*| = |F(ratio h) - F(h)| / (ratio - 1).
    Returns {"Fx", "Fy", "Mz": [N], [N m], "force_pct_mu_N": |(dFx, dFy)| / (mu Fn) [%],
    "coarse_grid"}."""
    k = 1.0 / (ratio - 1.0)
    ex, ey = k * abs(coarse.Fx - fine.Fx), k * abs(coarse.Fy - fine.Fy)
    return {"Fx": ex, "Fy": ey, "Mz": k * abs(coarse.Mz - fine.Mz),
            "force_pct_mu_N": 100.0 * float(np.hypot(ex, ey)) / (mu * fine.Fn),
            "coarse_grid": coarse.grid}


def result(point, out, grids, st):
    """ContactResult from solve_point's outputs (grids copied)."""
    nx, ny = int(out[pk.PO_NX]), int(out[pk.PO_NY])
    name = MODEL_NAMES.get(int(out[pk.PO_MODEL]), "hertz-fastsim")
    parts = {"asym": float(out[pk.PO_ASYM]), "width": float(out[pk.PO_WIDTH]),
             "curv": float(out[pk.PO_CURV])}
    if st == 2 or nx == 0:
        res = ContactResult.no_contact(name, penetration=float(out[pk.PO_PEN]))
        res.nonellipticity = None if out[pk.PO_NE] < 0 else float(out[pk.PO_NE])
        res.track_force = np.zeros(3)
        res.track_moment = np.zeros(3)
        return res
    g = [grids[k][:nx * ny].reshape(nx, ny).copy() for k in range(pk.NGRID)]
    nonell = None if out[pk.PO_NE] < 0 else float(out[pk.PO_NE])   # forced hertz-fastsim: no measure
    if nonell is None:
        parts = None
    info = {"nonellipticity_parts": parts, "gap": GAP_NAMES[int(out[pk.PO_KIND])], "grid": {"nx": nx, "ny": ny, "dx": float(out[pk.PO_DX]),
                                                    "dy": float(out[pk.PO_DY]),
                                                    "y_offset": float(out[pk.PO_YOFF]),
                                                    "grown": int(out[pk.PO_GROWN])}}
    if out[pk.PO_PARTNER] > 0:
        info["blend"] = {"with": MODEL_NAMES[int(out[pk.PO_PARTNER])],
                         "weight": float(out[pk.PO_WEIGHT])}
    if name == "hertz-fastsim":
        # FASTSIM's n strips of n elements over the ellipse: the middle strip's element length
        dxs = np.abs(np.diff(g[0], axis=0)).max() if nx > 1 else 0.0
        dys = float(abs(g[1][0, 1] - g[1][0, 0])) if ny > 1 else 0.0
        info["grid"] = {"nx": nx, "ny": ny, "dx": float(dxs), "dy": dys, "y_offset": 0.0,
                        "grown": 0, "kind": "FASTSIM strips (dx: the middle strip's)"}
    status = "ok" if st == 0 else STATUS_TEXT.get(int(st), str(st))
    res = ContactResult(float(out[pk.PO_FN]), float(out[pk.PO_FX]), float(out[pk.PO_FY]),
                        float(out[pk.PO_MZ]), float(out[pk.PO_PEN]), float(out[pk.PO_AREA]),
                        float(out[pk.PO_PMAX]), name, status, nonell, g[0], g[1],
                        g[2], g[3], g[4], g[7] > 0.5, g[5], g[6], info=info)
    from .wheel_kernels import track_load
    six = np.zeros(6)
    sgn = 1.0 if point.side == "right" else -1.0
    cg = point._geometry
    track_load(point._record, sgn, sgn * cg.dy, cg.zc, res.Fn, res.Fx, res.Fy, res.Mz, six)
    res.track_force = six[:3].copy()
    res.track_moment = six[3:].copy()
    return res
