"""Kalker's creepage and spin coefficients C11, C22, C23 of the linear theory.

Table: Kalker 1990, *Three-Dimensional Elastic Bodies in Rolling Contact*, Appendix E, Table E.3
(``models/kalker/kalker_cij_table_E3.txt``). ``g = min(a/b, b/a)``, a along the rolling
direction. Interpolation as Kalker recommends: linear in g between rows, quadratic in nu
through nu = 0, 0.25, 0.5 applied to 1/C. Below the table (g < 0.1) Kalker's asymptotic
formulas are used, scaled by a constant so that they meet the table at g = 0.1 (the value is
continuous there; the asymptotic growth law is kept).

Linear theory (forces on the wheel): Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23 phi,
c = sqrt(a b).
"""
import math
from functools import lru_cache

import numpy as np

from .. import limits
from ..errors import WrdynError, check_finite, check_range
from ..kernels import kernel
from ..profiles.standard import models_dir

NU_NODES = (0.0, 0.25, 0.5)


@lru_cache(maxsize=None)
def table():
    """(g_axis[2, 10], values[2, 10, 9]) of Table E.3: part 0 a <= b (g = a/b), part 1 a >= b."""
    rows = []
    for line in (models_dir() / "kalker" / "kalker_cij_table_E3.txt").read_text().splitlines():
        s = line.split("#", 1)[0].split()
        if len(s) == 10:
            rows.append([float(v) for v in s])
    rows = np.array(rows)
    p1 = rows[:10]                          # g = 0.1 .. 1.0, a <= b
    p2 = np.vstack([rows[9:10], rows[10:]])  # g = 1.0, 0.9 .. 0.1, a >= b
    p2 = p2[::-1]                            # increasing g: 0.1 .. 1.0
    g = np.vstack([p1[:, 0], p2[:, 0]])
    vals = np.stack([p1[:, 1:], p2[:, 1:]])
    return np.ascontiguousarray(g), np.ascontiguousarray(vals)


@kernel
def _asymptote(part, g, nu, out3):
    """Kalker's g -> 0 formulas (part 0: a << b, part 1: a >> b)."""
    if part == 0:
        out3[0] = math.pi ** 2 / (4.0 * (1.0 - nu))
        out3[1] = math.pi ** 2 / 4.0
        out3[2] = math.pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
    else:
        L = math.log(16.0 / (g * g))
        out3[0] = 2.0 * math.pi / ((L - 2.0 * nu) * g) * (1.0 + (3.0 - math.log(4.0)) / (L - 2.0 * nu))
        d = (1.0 - nu) * L + 2.0 * nu
        out3[1] = 2.0 * math.pi / g * (1.0 + (1.0 - nu) * (3.0 - math.log(4.0)) / d) / d
        out3[2] = 2.0 * math.pi / (3.0 * g ** 1.5 * ((1.0 - nu) * L - 2.0 + 4.0 * nu))


@kernel
def _table_at(part, g, nu, g_axis, vals, out3):
    """Table value at g in [0.1, 1]: linear in g, quadratic in nu on 1/C."""
    gs = g_axis[part]
    i = 0
    while i < gs.shape[0] - 2 and g > gs[i + 1]:
        i += 1
    t = (g - gs[i]) / (gs[i + 1] - gs[i])
    # Lagrange weights for nu nodes 0, 0.25, 0.5
    w0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5))
    w1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5))
    w2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25))
    for c in range(3):
        inv = 0.0
        for (j, w) in ((0, w0), (1, w1), (2, w2)):
            v = (1.0 - t) * vals[part, i, 3 * c + j] + t * vals[part, i + 1, 3 * c + j]
            inv += w / v
        out3[c] = 1.0 / inv


@kernel
def kalker_cij(a_over_b, nu, g_axis, vals, out3):
    """C11, C22, C23 into out3 for semi-axis ratio a/b (> 0) and Poisson ratio nu in [0, 0.5]."""
    if a_over_b <= 1.0:
        part = 0
        g = a_over_b
    else:
        part = 1
        g = 1.0 / a_over_b
    if g >= 0.1:
        _table_at(part, g, nu, g_axis, vals, out3)
        return 0
    _table_at(part, 0.1, nu, g_axis, vals, out3)
    c11, c22, c23 = out3[0], out3[1], out3[2]
    _asymptote(part, 0.1, nu, out3)
    s11, s22, s23 = c11 / out3[0], c22 / out3[1], c23 / out3[2]
    _asymptote(part, g, nu, out3)
    out3[0] *= s11
    out3[1] *= s22
    out3[2] *= s23
    return 0


def kalker_coefficients(a_over_b, nu):
    """(C11, C22, C23) of Kalker's linear theory for a/b [-] in [1e-6, 1e6] (the ratio of the
    documented semi-axis range, wrdyn.limits) and Poisson's ratio nu in [0, 0.5].

    Outside that ratio there is no finite answer to give: as a/b -> infinity C11 and C22 grow
    like a/b / ln(a/b) and C23 like (a/b)^1.5 / ln(a/b) (Kalker's asymptotes), and the
    asymptotes' own arithmetic (g^2, g^1.5 for g = b/a) underflows long before the
    coefficients overflow; a/b = 1e300 gave (0, 0, nan)."""
    r = check_range("a_over_b", a_over_b, limits.AXIS_RATIO_MIN, limits.AXIS_RATIO_MAX)
    nu = check_finite("nu", nu)
    if not 0.0 <= nu <= 0.5:
        raise WrdynError(f"nu must be in [0, 0.5], got {nu!r}")
    g, v = table()
    out = np.empty(3)
    kalker_cij(r, nu, g, v, out)
    return float(out[0]), float(out[1]), float(out[2])
