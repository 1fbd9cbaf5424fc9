"""njit kernels: undeformed distance (gap) grids in the local contact plane (seed eq. 4-12).

Contact frame of a point (right-side form; the left side runs in its mirror image):
origin O on the rail at the contact point, ``x_L`` = track x (the rail is prismatic and the
contact normal is orthogonal to x), ``n`` = rail normal (up, out of the rail), ``y_L = n x x_L``
(right-handed: x_L, y_L, n). The gap at a plane point Q = O + x x_L + y y_L is the distance
along n from the rail surface to the wheel surface, ``h = h_wheel - h_rail``.

* elliptic (eq. 4-5): ``h = g0 + A x^2 + B y^2``;
* nonelliptic (eq. 12): ``h = f(y) + A(y) x^2`` with f the lateral gap between the rail
  section and the wheel's meridian profile (placed through the contact point with the
  wheelset roll, yaw ignored) and A(y) the wheel's normal curvature along x at each strip;
* asymmetric (eq. 7-11): the yawed, rolled wheel surface of revolution intersected exactly
  with each normal line (Newton on the distance to the axle), so the longitudinal offset of
  the contact point (theta of eq. 10) and all higher-order terms are in.

Grid: ``x_i = (i - (nx-1)/2) dx``, ``y_j = (j - (ny-1)/2) dy``; out[i, j].
"""
import math

from ..kernels import kernel
from ..kernels.spline import value_d1_d2
from .kernels import PT_A, PT_B, PT_GAP, PT_NY, PT_NZ, PT_S, PT_X, PT_Y, axes

GAP_ELLIPTIC = 0
GAP_NONELLIPTIC = 1
GAP_ASYMMETRIC = 2


@kernel
def rail_height(Qy, Qz, ny_, nz_, rbp, rc, tmp):
    """h with (Qy, Qz) + h (ny, nz) on the rail curve Z = Zr(Y) (Newton)."""
    h = 0.0
    for _ in range(30):
        value_d1_d2(rbp, rc, Qy + h * ny_, tmp)
        F = Qz + h * nz_ - tmp[0]
        dF = nz_ - tmp[1] * ny_
        dh = -F / dF
        h += dh
        if abs(dh) < 1e-14:
            break
    return h


@kernel
def wheel_height(Q0, Q1, Q2, n0, n1, n2, C1, C2, e, wbp, wc, r0, eta0, h, tmp):
    """h with Q + h n on the wheel surface of revolution (axle through C along e2).

    F(h) = rho - r(eta - eta0), rho = distance to the axle, eta = axial coordinate.
    """
    for _ in range(40):
        X0 = Q0 + h * n0
        X1 = Q1 + h * n1 - C1
        X2 = Q2 + h * n2 - C2
        eta = X0 * e[0, 1] + X1 * e[1, 1] + X2 * e[2, 1]
        R0 = X0 - eta * e[0, 1]
        R1 = X1 - eta * e[1, 1]
        R2 = X2 - eta * e[2, 1]
        rho = math.sqrt(R0 * R0 + R1 * R1 + R2 * R2)
        value_d1_d2(wbp, wc, eta - eta0, tmp)
        r = r0 - tmp[0]
        rp = -tmp[1]
        deta = n0 * e[0, 1] + n1 * e[1, 1] + n2 * e[2, 1]
        drho = (R0 * n0 + R1 * n1 + R2 * n2) / rho
        F = rho - r
        dF = drho - rp * deta
        dh = -F / dF
        h += dh
        if abs(dh) < 1e-14:
            break
    # the wheel is outside (rho > r) above the surface along +n: F changes sign there
    return h


@kernel
def meridian_height(Qy, Qz, ny_, nz_, Py, Pz, s_c, roll, wbp, wc, tmp):
    """h with (Qy, Qz) + h (ny, nz) on the wheel's meridian profile through the contact point.

    The meridian (yaw ignored): W(s) = P + (s - s_c) a2 - (r(s) - r(s_c)) a3 with
    a2 = (cos roll, sin roll), a3 = (-sin roll, cos roll) in (Y, Z); r(s) = r0 - z_w(s), so
    r(s) - r(s_c) = z_w(s_c) - z_w(s).
    """
    cr = math.cos(roll)
    sr = math.sin(roll)
    value_d1_d2(wbp, wc, s_c, tmp)
    zc = tmp[0]
    yl0 = nz_           # y_L = (nz, -ny) in (Y, Z)
    yl1 = -ny_
    s = s_c + (Qy - Py) * yl0 + (Qz - Pz) * yl1   # first guess along the lateral axis
    for _ in range(40):
        value_d1_d2(wbp, wc, s, tmp)
        dr = zc - tmp[0]          # r(s) - r(s_c)
        Wy = Py + (s - s_c) * cr + dr * sr
        Wz = Pz + (s - s_c) * sr - dr * cr
        dWy = cr - tmp[1] * sr
        dWz = sr + tmp[1] * cr
        F = (Wy - Qy) * yl0 + (Wz - Qz) * yl1
        dF = dWy * yl0 + dWz * yl1
        ds = -F / dF
        s += ds
        if abs(ds) < 1e-14:
            break
    value_d1_d2(wbp, wc, s, tmp)
    dr = zc - tmp[0]
    Wy = Py + (s - s_c) * cr + dr * sr
    Wz = Pz + (s - s_c) * sr - dr * cr
    return (Wy - Qy) * ny_ + (Wz - Qz) * nz_, s


@kernel
def strip_gap(pt, roll, wbp, wc, rbp, rc, r0, y, t3):
    """(f(y), A(y)) of the nonelliptic gap (eq. 12) at lateral position y [m] from the point:
    the lateral gap between rail section and wheel meridian, and the wheel's normal curvature
    along x there (the gap is f + A x^2 on the strip)."""
    n1 = pt[PT_NY]
    n2 = pt[PT_NZ]
    O1 = pt[PT_Y]
    value_d1_d2(rbp, rc, O1, t3)
    O2 = t3[0]
    Pz = O2 + pt[PT_GAP]
    Qy = O1 + y * n2
    Qz = O2 - y * n1
    hr = rail_height(Qy, Qz, n1, n2, rbp, rc, t3)
    hw, s = meridian_height(Qy, Qz, n1, n2, O1, Pz, pt[PT_S], roll, wbp, wc, t3)
    value_d1_d2(wbp, wc, s, t3)
    r = r0 - t3[0]
    return hw - hr, 0.5 / (r * math.sqrt(1.0 + t3[1] * t3[1]))


@kernel
def gap_grid(kind, pt, dy_ws, yaw, roll, zc, wbp, wc, rbp, rc, r0, eta0,
             nx, ny, dx, dyg, y_off, out, tmp):
    """Fill out[nx, ny] with the gap of the given kind around contact point row ``pt``.

    ``dy_ws, yaw, roll, zc`` place the wheelset (right-side form); the grid's centre is
    ``y_off`` [m] from the point along y_L. Returns 0, or 3 for an unknown kind.
    """
    e = tmp[0:9].reshape((3, 3))
    t3 = tmp[9:12]
    axes(yaw, roll, e)
    n1 = pt[PT_NY]
    n2 = pt[PT_NZ]
    l1 = n2          # y_L = (0, nz, -ny)
    l2 = -n1
    O0 = pt[PT_X]
    O1 = pt[PT_Y]
    value_d1_d2(rbp, rc, O1, t3)
    O2 = t3[0]
    x0c = -(nx - 1) * 0.5 * dx
    y0c = -(ny - 1) * 0.5 * dyg + y_off
    if kind == GAP_ELLIPTIC:
        g0 = pt[PT_GAP] * n2
        for i in range(nx):
            x = x0c + i * dx
            for j in range(ny):
                y = y0c + j * dyg
                out[i, j] = g0 + pt[PT_A] * x * x + pt[PT_B] * y * y
        return 0
    if kind == GAP_NONELLIPTIC:
        for j in range(ny):
            f, a_y = strip_gap(pt, roll, wbp, wc, rbp, rc, r0, y0c + j * dyg, t3)
            for i in range(nx):
                x = x0c + i * dx
                out[i, j] = f + a_y * x * x
        return 0
    if kind == GAP_ASYMMETRIC:
        C1 = dy_ws
        C2 = zc
        for j in range(ny):
            y = y0c + j * dyg
            Qy = O1 + y * l1
            Qz = O2 + y * l2
            hr = rail_height(Qy, Qz, n1, n2, rbp, rc, t3)
            h = 0.0
            for i in range(nx):
                x = x0c + i * dx
                h = wheel_height(O0 + x, Qy, Qz, 0.0, n1, n2, C1, C2, e, wbp, wc, r0, eta0,
                                 h, t3)
                out[i, j] = h - hr
        return 0
    return 3
