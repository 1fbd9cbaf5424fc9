"""Influence coefficients of uniform tractions on rectangular elements (Love 1929, the
Boussinesq-Cerruti solutions integrated over a rectangle), for two quasi-identical bodies.

Relative displacement (body 1 minus body 2) at the centre of element I due to a unit traction
on element J (traction on body 1, the opposite on body 2), offset (x, y) = centre_I - centre_J:

    A_zz = (1 - nu) / (pi G) * I_1,       A_xx = [(1 - nu) I_1 + nu I_xx] / (pi G),
    A_yy = [(1 - nu) I_1 + nu I_yy] / (pi G),   A_xy = A_yx = nu I_xy / (pi G),

with the rectangle integrals (element centred at the origin, evaluated at (x, y)):
    I_1 = int 1/r,  I_xx = int x^2/r^3,  I_yy = int y^2/r^3,  I_xy = int x y / r^3,
whose primitives (d2F/dxdy = integrand) are x asinh(y/|x|) + y asinh(x/|y|), y asinh(x/|y|),
x asinh(y/|x|) and -r. Normal and tangential problems decouple for quasi-identical bodies.
The coefficients depend on the offset only: they are stored as offset kernels
K[dx_index + (nx-1), dy_index + (ny-1)], never as a dense N x N matrix.
"""
import math

import numpy as np

from ...kernels import kernel


@kernel
def _asinh_ratio(a, b):
    """a asinh(b/|a|), 0 for a = 0."""
    if a == 0.0:
        return 0.0
    return a * math.asinh(b / abs(a))


@kernel
def _corner(x, y, which):
    if which == 0:      # 1/r
        return _asinh_ratio(x, y) + _asinh_ratio(y, x)
    if which == 1:      # x^2/r^3
        return _asinh_ratio(y, x)
    if which == 2:      # y^2/r^3
        return _asinh_ratio(x, y)
    return -math.sqrt(x * x + y * y)   # x y / r^3


@kernel
def rect_integral(x, y, hx, hy, which):
    """Integral over the element [-hx/2, hx/2] x [-hy/2, hy/2] of the integrand seen from (x, y)."""
    x1 = x - 0.5 * hx
    x2 = x + 0.5 * hx
    y1 = y - 0.5 * hy
    y2 = y + 0.5 * hy
    return (_corner(x2, y2, which) - _corner(x1, y2, which)
            - _corner(x2, y1, which) + _corner(x1, y1, which))


@kernel
def _corner_row(x, ny, hy, out):
    """The four primitives at the element corners (x, y_d), y_d = (d - ny + 1/2) hy,
    d = 0..2ny-1: out[which, d]."""
    for d in range(2 * ny):
        y = (d - ny + 0.5) * hy
        for w in range(4):
            out[w, d] = _corner(x, y, w)


@kernel
def build_kernels(nx, ny, hx, hy, G, nu, kzz, kxx, kyy, kxy, corners):
    """Offset kernels [(2nx+1), (2ny-1)] (x offsets -nx..nx, one extra row for the upstream
    neighbour of the front row): index [di + nx, dj + ny - 1]. The rectangle integrals are
    differences of the primitives at the element corners, which neighbouring offsets share:
    the primitives are evaluated once per corner of the (2nx+2) x 2ny corner lattice (two
    rows at a time in corners[2, 4, >= 2ny], scratch), not four times per offset."""
    c = 1.0 / (math.pi * G)
    _corner_row((-nx - 0.5) * hx, ny, hy, corners[0])
    for a in range(2 * nx + 1):
        lo = corners[a % 2]
        hi = corners[(a + 1) % 2]
        _corner_row((a - nx + 0.5) * hx, ny, hy, hi)
        for b in range(2 * ny - 1):
            i1 = hi[0, b + 1] - lo[0, b + 1] - hi[0, b] + lo[0, b]
            ixx = hi[1, b + 1] - lo[1, b + 1] - hi[1, b] + lo[1, b]
            iyy = hi[2, b + 1] - lo[2, b + 1] - hi[2, b] + lo[2, b]
            ixy = hi[3, b + 1] - lo[3, b + 1] - hi[3, b] + lo[3, b]
            kzz[a, b] = c * (1.0 - nu) * i1
            kxx[a, b] = c * ((1.0 - nu) * i1 + nu * ixx)
            kyy[a, b] = c * ((1.0 - nu) * i1 + nu * iyy)
            kxy[a, b] = c * nu * ixy


def kernels(nx, ny, hx, hy, material):
    """The four offset kernels for an nx x ny grid of hx x hy elements."""
    shape = (2 * nx + 1, 2 * ny - 1)
    k = [np.empty(shape) for _ in range(4)]
    build_kernels(nx, ny, hx, hy, material.G, material.nu, *k, np.empty((2, 4, 2 * ny)))
    return k
