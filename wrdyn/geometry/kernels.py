"""njit kernels of the wheelset-on-track contact geometry (seed eq. 1-3, 6-12).

Geometry of one side, written for the RIGHT wheel on the RIGHT rail in track axes
(x forward, y right, z up). The left side is the mirror image: it is computed by the same
kernels with ``(dy, yaw, roll) -> (-dy, -yaw, -roll)``, so the left results are given in the
mirrored frame (lateral axes toward the field side) and ``dy -> -dy`` swaps sides exactly.

Wheelset axes (seed eq. 6/8): ``R = Rz(yaw) Rx(roll)``, columns ``e1`` (wheel forward),
``e2`` (axle, to the right), ``e3``. A wheel surface point at profile abscissa ``s`` (wrdyn wheel
convention, field side positive) and circle angle ``t`` (0 = lowest point) is
``P = C + (eta0 + s) e2 + r(s) (sin t e1 - cos t e3)``, ``C = (0, dy, zc)``,
``r(s) = r0 - z_w(s)``. The rail is prismatic along x: the placed, canted rail is a curve
``Z = Zr(Y)`` (a spline in track coordinates built by :mod:`wrdyn.geometry.wheelset`).

Contact trace (seed eq. 1): for each ``s`` the circle angle ``t(s)`` at which the wheel normal
``rho - r' e2`` is orthogonal to the track x axis; the vertical distance to the rail along the
trace, ``g(s) = P_z - Zr(P_y)``, has its minima at the contact points. The roll angle is
iterated until both sides' minima are equal (seed section 2.1); ``zc`` then brings them to 0.

Point record (``PT_*`` indices into a float64 row): see the constants below.
"""
import math


from ..kernels import kernel
from ..kernels.spline import value, value_d1_d2

# --- point record layout ---------------------------------------------------------------
PT_S, PT_T, PT_X, PT_Y, PT_Z, PT_GAP, PT_DELTA, PT_R, PT_A, PT_B = range(10)
PT_NY, PT_NZ, PT_KW_M, PT_KW_P, PT_KR, PT_COSB, PT_RPRIME = range(10, 17)
PT_SIZE = 17

# status codes
from ..kernels.status import NO_CONTACT, NOT_CONVERGED, OK

SCAN_STEP = 0.5e-3   # m, trace sampling when listing every contact point
ROLL_SCAN_STEP = 1.0e-3   # m, coarser sampling inside the roll iteration (global minimum only)
ROLL_FD_DY = 1e-6    # m, forward-difference step of the roll and height rates d/d dy (online)


@kernel
def axes(yaw, roll, e):
    """e[:, 0..2] = e1, e2, e3 of the wheelset in track axes (R = Rz(yaw) Rx(roll))."""
    cp = math.cos(yaw)
    sp = math.sin(yaw)
    cr = math.cos(roll)
    sr = math.sin(roll)
    e[0, 0] = cp
    e[1, 0] = sp
    e[2, 0] = 0.0
    e[0, 1] = -sp * cr
    e[1, 1] = cp * cr
    e[2, 1] = sr
    e[0, 2] = sp * sr
    e[1, 2] = -cp * sr
    e[2, 2] = cr


@kernel
def trace_point(s, dy, zc, e, wbp, wc, r0, eta0, tmp, out3):
    """Contact-trace point of profile abscissa s: writes P into out3, returns the angle t."""
    value_d1_d2(wbp, wc, s, tmp)
    r = r0 - tmp[0]
    rp = -tmp[1]
    a = e[0, 0]
    b = -e[0, 2]
    rhs = rp * e[0, 1]
    # a sin t + b cos t = rhs   (normal orthogonal to track x)
    h = math.sqrt(a * a + b * b)
    q = rhs / h
    if q > 1.0:
        q = 1.0
    elif q < -1.0:
        q = -1.0
    t = math.asin(q) - math.atan2(b, a)
    st = math.sin(t)
    ct = math.cos(t)
    eta = eta0 + s
    for k in range(3):
        out3[k] = eta * e[k, 1] + r * (st * e[k, 0] - ct * e[k, 2])
    out3[1] += dy
    out3[2] += zc
    return t


@kernel
def trace_gap(s, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3):
    """Vertical distance g(s) between the trace point and the rail [m]."""
    trace_point(s, dy, zc, e, wbp, wc, r0, eta0, tmp, p3)
    y = p3[1]
    if y < rbp[0] or y > rbp[rbp.shape[0] - 1]:
        return 1.0   # beyond the rail head: far
    return p3[2] - value(rbp, rc, y)


@kernel
def refine_min(s0, lo, hi, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3):
    """Local minimum of g(s) near s0 within [lo, hi]: safeguarded Newton on g'(s)."""
    s = s0
    h = 2e-6
    for _ in range(30):
        gm = trace_gap(s - h, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
        g0 = trace_gap(s, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
        gp = trace_gap(s + h, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
        d1 = (gp - gm) / (2.0 * h)
        d2 = (gp - 2.0 * g0 + gm) / (h * h)
        if d2 > 0.0:
            step = -d1 / d2
        else:
            step = -math.copysign(0.25 * (hi - lo), d1)
        lim = 0.5 * (hi - lo)
        if step > lim:
            step = lim
        elif step < -lim:
            step = -lim
        sn = s + step
        if sn < lo:
            sn = 0.5 * (s + lo)
        elif sn > hi:
            sn = 0.5 * (s + hi)
        if abs(sn - s) < 1e-10:
            s = sn
            break
        s = sn
    return s


@kernel
def scan_minima(dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3, s_min, g_min, max_n, scan_step):
    """All local minima of g along the trace: s in s_min[:n], g in g_min[:n]; returns n.

    The trace is sampled every scan_step [m], each sampled minimum refined by Newton.
    """
    s_lo = wbp[0] + 1e-6
    s_hi = wbp[wbp.shape[0] - 1] - 1e-6
    n_s = int((s_hi - s_lo) / scan_step) + 1
    step = (s_hi - s_lo) / (n_s - 1)
    gprev2 = 2.0
    gprev = trace_gap(s_lo, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
    n = 0
    for i in range(1, n_s + 1):
        if i < n_s:
            g = trace_gap(s_lo + i * step, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
        else:
            g = 2.0
        # sample i-1 is a local minimum (ends included)
        if gprev <= gprev2 and gprev < g and gprev < 0.5:
            sc = s_lo + (i - 1) * step
            lo = max(s_lo, sc - step)
            hi = min(s_hi, sc + step)
            s = refine_min(sc, lo, hi, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
            gs = trace_gap(s, dy, zc, e, wbp, wc, rbp, rc, r0, eta0, tmp, p3)
            if gs > gprev:
                s = sc
                gs = gprev
            if n < max_n:
                s_min[n] = s
                g_min[n] = gs
                n += 1
        gprev2 = gprev
        gprev = g
    return n


@kernel
def scan_side(dy, yaw, roll, zc, wbp, wc, rbp, rc, r0, eta0, work, scan_step):
    """Set the wheelset axes in work[0:3, 0:3] and list the trace minima in work rows 5, 6."""
    e = work[0:3, 0:3]
    axes(yaw, roll, e)
    return scan_minima(dy, zc, e, wbp, wc, rbp, rc, r0, eta0, work[3, 0:3], work[4, 0:3],
                       work[5, :], work[6, :], work.shape[1], scan_step)


@kernel
def side_min(dy, yaw, roll, wbp, wc, rbp, rc, r0, eta0, work):
    """Smallest trace gap of one side at zc = r0 (right side for the given signs); 1e9 if none."""
    n = scan_side(dy, yaw, roll, r0, wbp, wc, rbp, rc, r0, eta0, work, ROLL_SCAN_STEP)
    best = 1e9
    for k in range(n):
        if work[6, k] < best:
            best = work[6, k]
    return best


@kernel
def roll_residual(roll, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2):
    """g_right - g_left at this roll; g2[0], g2[1] = the two sides' smallest trace gaps."""
    g2[0] = side_min(dy, yaw, roll, wbp, wc, rbp, rc, r0, eta0, work)
    g2[1] = side_min(-dy, -yaw, -roll, wbp, wc, rbp, rc, r0, eta0, work)
    return g2[0] - g2[1]


@kernel
def solve_roll(dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, result):
    """Roll angle and centre height so that both wheels touch (seed section 2.1).

    result[0] = roll [rad], result[1] = zc [m] (wheelset centre height above the rail tops).
    Illinois regula falsi on f(roll) = g_right(roll) - g_left(roll) (increasing in roll).
    Returns a status (OK, NOT_CONVERGED, NO_CONTACT).
    """
    g2 = work[7, 0:2]
    a = -0.02
    b = 0.02
    fa = roll_residual(a, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2)
    if g2[0] > 1e8 or g2[1] > 1e8:
        return NO_CONTACT
    fb = roll_residual(b, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2)
    if g2[0] > 1e8 or g2[1] > 1e8:
        return NO_CONTACT
    k = 0
    while fa * fb > 0.0 and k < 6:
        a *= 2.0
        b *= 2.0
        fa = roll_residual(a, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2)
        if g2[0] > 1e8 or g2[1] > 1e8:
            return NO_CONTACT
        fb = roll_residual(b, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2)
        if g2[0] > 1e8 or g2[1] > 1e8:
            return NO_CONTACT
        k += 1
    if fa * fb > 0.0:
        return NOT_CONVERGED
    side = 0
    c = 0.0
    gr = 0.0
    for _ in range(100):
        c = (a * fb - b * fa) / (fb - fa)
        fc = roll_residual(c, dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, g2)
        if g2[0] > 1e8 or g2[1] > 1e8:
            return NO_CONTACT
        gr = g2[0]
        if abs(fc) < 1e-13 or abs(b - a) < 1e-15:
            result[0] = c
            result[1] = r0 - gr
            return OK
        if fc * fb > 0.0:
            b = c
            fb = fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a = c
            fa = fc
            if side == 1:
                fb *= 0.5
            side = 1
    result[0] = c
    result[1] = r0 - gr
    return NOT_CONVERGED


@kernel
def contact_points(dy, yaw, roll, zc, wbp, wc, rbp, rc, r0, eta0, max_gap, work, pts):
    """Every contact point of the (right, for these signs) side whose trace gap <= max_gap.

    Fills rows of pts (PT_* layout) ordered by lateral wheel position, field side first
    (tread before flange); returns the number of points.
    """
    n = scan_side(dy, yaw, roll, zc, wbp, wc, rbp, rc, r0, eta0, work, SCAN_STEP)
    e = work[0:3, 0:3]
    tmp = work[3, 0:3]
    p3 = work[4, 0:3]
    s_min = work[5, :]
    g_min = work[6, :]
    m = 0
    for k in range(n - 1, -1, -1):      # from the field side (large s) to the flange
        if g_min[k] > max_gap or m >= pts.shape[0]:
            continue
        s = s_min[k]
        row = pts[m]
        t = trace_point(s, dy, zc, e, wbp, wc, r0, eta0, tmp, p3)
        row[PT_S] = s
        row[PT_T] = t
        row[PT_X] = p3[0]
        row[PT_Y] = p3[1]
        row[PT_Z] = p3[2]
        row[PT_GAP] = g_min[k]
        value_d1_d2(rbp, rc, p3[1], tmp)
        zr1 = tmp[1]
        zr2 = tmp[2]
        w = math.sqrt(1.0 + zr1 * zr1)
        row[PT_NY] = -zr1 / w       # rail normal (up, out of the rail)
        row[PT_NZ] = 1.0 / w
        row[PT_DELTA] = math.atan(zr1)
        row[PT_KR] = -zr2 / (w * w * w)          # rail profile, convex positive
        value_d1_d2(wbp, wc, s, tmp)
        r = r0 - tmp[0]
        rp = -tmp[1]
        ww = math.sqrt(1.0 + tmp[1] * tmp[1])
        row[PT_R] = r
        row[PT_RPRIME] = rp
        row[PT_KW_M] = tmp[2] / (ww * ww * ww)    # wheel meridian, convex toward the rail positive
        row[PT_KW_P] = 1.0 / (r * ww)             # parallel circle (Meusnier)
        # angle between track x and the wheel's circumferential direction
        cb = math.cos(t) * e[0, 0] + math.sin(t) * e[0, 2]
        row[PT_COSB] = cb
        c2 = cb * cb
        s2 = 1.0 - c2
        row[PT_A] = 0.5 * (row[PT_KW_P] * c2 + row[PT_KW_M] * s2)
        row[PT_B] = 0.5 * (row[PT_KW_P] * s2 + row[PT_KW_M] * c2 + row[PT_KR])
        m += 1
    return m
