"""``solve_patch``: one contact patch on an explicit gap grid (like CONTACT's module 3)."""
import numpy as np

from .. import limits
from ..errors import WrdynError, check_choice, check_range
from ..material import check_material
from .fastsim import check_creepage
from .hertz import hertz, hertz_from_penetration
from .kp import kp
from .tangential.api import check_tangential, settings, solve_ellipse

MODELS = ("fastsim", "hertz-fastsim", "kp", "exact")


GAP_CELLS_MAX = 512     # cells per side of an explicit gap grid (memory of the exact solver)
GAP_MAX = 1.0           # m: |gap| values


def check_gap(gap):
    try:
        g = np.asarray(gap, dtype=np.float64)
    except (TypeError, ValueError):
        raise WrdynError(f"gap must be a 2-D grid of numbers [m], got {type(gap).__name__}") from None
    if g.ndim != 2 or g.shape[0] < 3 or g.shape[1] < 3:
        raise WrdynError(f"gap must be a 2-D grid of at least 3 x 3 values [m], got shape {g.shape}")
    if max(g.shape) > GAP_CELLS_MAX:
        raise WrdynError(f"gap grid {g.shape} exceeds {GAP_CELLS_MAX} cells per side")
    if not (np.isfinite(g) & (np.abs(g) <= GAP_MAX)).all():
        i, j = np.argwhere(~(np.isfinite(g) & (np.abs(g) <= GAP_MAX)))[0]
        raise WrdynError(f"gap[{i}, {j}] is {g[i, j]!r}: the gap must be finite, within "
                         f"+-{GAP_MAX:g} m")
    return g


def gap_curvatures(gap, dx, dy):
    """A, B [1/m] of the gap at its minimum node by central differences (nan if at the edge)."""
    i, j = np.unravel_index(np.argmin(gap), gap.shape)
    if not (0 < i < gap.shape[0] - 1 and 0 < j < gap.shape[1] - 1):
        return float("nan"), float("nan")
    A = (gap[i + 1, j] + gap[i - 1, j] - 2 * gap[i, j]) / (2 * dx * dx)
    B = (gap[i, j + 1] + gap[i, j - 1] - 2 * gap[i, j]) / (2 * dy * dy)
    return float(A), float(B)


def solve_patch(gap, dx, dy, material, normal_force=None, penetration=None,
                creepage=(0.0, 0.0, 0.0), mu=0.3, model="kp", epsilon="hertz", nx=20, ny=20,
                warm_start=None, tangential=None, slope=None, discretisation="first-order"):
    """Solve one contact patch on the gap grid ``gap[i, j]`` [m] at x_i, y_j (centred grid,
    spacings dx, dy [m], x the rolling direction).

    Give ``normal_force`` [N] or ``penetration`` [m] (rigid approach beyond the gap's zero).
    creepage = (xi, eta, phi [1/m]); mu [-]. model: "kp" (Kik-Piotrowski-style, on this grid;
    ``epsilon`` "hertz" for the Hertz-consistent virtual penetration or a number such as 0.55),
    "fastsim" / "hertz-fastsim" (Hertz ellipse from the gap's curvatures at its minimum, FASTSIM
    with nx x ny elements), "exact" (Kalker's exact theory). Returns a ContactResult.
    warm_start (exact only): a previous ContactResult on a grid of the same shape to start
    the tangential solver from (sweeps, time integration).
    tangential: the tangential model of Hertz + FASTSIM and KP (wrdyn.contact.tangential:
    "fastsim" (default), "fastsim-elliptic", "fastsim-slope", "fastsim-l-slip", "fastsim-blend",
    "fastrip", "carter-strips", "carter-strips-table"; one name, or {"hertz": ..., "kp": ...}); slope: (k0, alpha_inf, beta) of "fastsim-slope".
    discretisation (exact only): the steady-rolling slip's upstream difference, "first-order"
    (CONTACT's, default) or "second-order" (wrdyn.contact.exact.steady_rolling).
    """
    check_choice("model", model, MODELS)
    check_material(material)
    g = check_gap(gap)
    dx = limits.step("dx", dx)
    dy = limits.step("dy", dy)
    mu = limits.friction(mu)
    if (normal_force is None) == (penetration is None):
        raise WrdynError("give exactly one of normal_force and penetration, got "
                         f"normal_force={normal_force!r}, penetration={penetration!r}")
    if normal_force is not None:
        normal_force = limits.force("normal_force", normal_force)
    else:
        penetration = limits.penetration("penetration", penetration)
    cr = check_creepage(creepage)
    if model == "kp":
        if isinstance(epsilon, str) and epsilon == "hertz":
            eps = None
        else:
            eps = check_range("epsilon", epsilon, 0.0, 1.0, lo_open=True)
        return kp(g, dx, dy, material, normal_force, penetration, cr, mu, eps,
                  settings(tangential, slope))
    if model in ("fastsim", "hertz-fastsim"):
        A, B = gap_curvatures(g, dx, dy)
        if not (A > 0 and B > 0):
            raise WrdynError(f"the gap is not convex at its minimum (A={A!r}, B={B!r} 1/m): "
                             "Hertz + FASTSIM needs an elliptic gap; use model='kp' or 'exact'")
        hmin = float(g.min())
        if penetration is not None:
            if penetration <= hmin:
                from .result import ContactResult
                return ContactResult.no_contact(model, penetration=penetration)
            h = hertz_from_penetration(A, B, penetration - hmin, material)
        else:
            h = hertz(A, B, normal_force, material)
        res = solve_ellipse(h.a, h.b, h.normal_force, cr, mu, material,
                            check_tangential(tangential)[0], nx, ny, slope)
        res.model = "hertz-fastsim"
        res.penetration = h.penetration + hmin
        res.pmax = h.p0
        res.info.update({"A": A, "B": B, "hertz": h})
        return res
    from .exact.solver import exact
    order = {"first-order": 1, "second-order": 2}[check_choice(
        "discretisation", discretisation, ("first-order", "second-order"))]
    return exact(g, dx, dy, material, normal_force, penetration, cr, mu, warm_start=warm_start,
                 order=order)
