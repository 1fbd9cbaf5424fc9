"""njit kernels: a wheel's contact points together, forces on the wheelset, and batches.

* :func:`load_split`: a wheel's normal load shared by its contact points through one rigid
  vertical approach d of the wheel: point i (vertical gap g_i, normal component n_z,i) carries
  Fn_i = K_i ((d - g_i) n_z,i)^1.5 (Hertz on its A, B), and sum Fn_i n_z,i = Q (Newton from the
  right on the convex, increasing sum: monotone convergence).
* :func:`track_load`: the contact-frame forces of a point as the force and the moment about the
  wheelset centre ON THE WHEELSET, in track axes (mirror image for the left wheel).
* :func:`solve_side` and :func:`batch`: positions x models in one compiled call.
"""
import math

from ..kernels import inline_kernel, kernel
from ..kernels.status import BAD_INPUT, DERAILED, GRID_TOO_LARGE, NO_CONTACT, OK
from ..geometry.creepage_kernels import kinematic_creepage
from ..geometry.kernels import PT_A, PT_B, PT_GAP, PT_NY, PT_NZ, PT_S, PT_X, PT_Y, PT_Z, \
    contact_points, solve_roll
from .hertz.kernels import HZ_PEN, hertz
from .point_kernels import (FZ_FROZEN, FZ_LOAD_PART, FZ_NSOLVE, FZ_OFF, FZ_RECORD, FZ_SCALED,
                            PO_AREA, PO_FN, PO_FX, PO_FY, PO_MZ, PO_PEN, PO_PMAX, PO_SIZE,
                            PO_STATUS, solve_point_any)

WH_FX, WH_FY, WH_FZ, WH_MX, WH_MY, WH_MZ, WH_NPTS, WH_STATUS, WH_FN, WH_QN = range(10)
WH_SIZE = 10
GEO_ROLL, GEO_ZC, GEO_STATUS = range(3)
GEO_SIZE = 3
MAX_POINTS = 4


@kernel
def load_split(pts, n, Q, e_star, hz, fn):
    """Normal forces fn[n] [N] of a wheel's points under the vertical load Q [N]."""
    gmin = 1e300
    for i in range(n):
        gmin = min(gmin, pts[i, PT_GAP])
    # Hertz approach of each point under 1 N: Fn = (delta / d1)^1.5
    d = 0.0
    for i in range(n):
        hertz(pts[i, PT_A], pts[i, PT_B], 1.0, e_star, hz)
        fn[i] = hz[HZ_PEN]
        if pts[i, PT_GAP] == gmin:
            nz = pts[i, PT_NZ]
            d = gmin + (Q / nz) ** (2.0 / 3.0) * fn[i] / nz
    d1 = fn
    for _ in range(60):
        s = 0.0
        ds = 0.0
        for i in range(n):
            nz = pts[i, PT_NZ]
            a = (d - pts[i, PT_GAP]) * nz
            if a > 0.0:
                s += (a / d1[i]) ** 1.5 * nz
                ds += 1.5 * math.sqrt(a / d1[i]) / d1[i] * nz * nz
        step = (s - Q) / ds
        d -= step
        if abs(step) <= 1e-15 + 1e-13 * abs(d):
            break
    for i in range(n):
        nz = pts[i, PT_NZ]
        a = (d - pts[i, PT_GAP]) * nz
        fn[i] = (a / d1[i]) ** 1.5 if a > 0.0 else 0.0
    return d


@kernel
def track_load(pt, sgn, dy_s, zc, fn, fx, fy, mz, out6):
    """Force (0:3) and moment about the wheelset centre (3:6) from the rail ON THE WHEELSET,
    track axes, physical side (sgn -1 left: mirror image of the right-side form, where
    x_L = (1, 0, 0), y_L = (0, n_z, -n_y), n = (0, n_y, n_z)). The spin moment mz acts
    about n."""
    ny_ = pt[PT_NY]
    nz_ = pt[PT_NZ]
    Fx = fx
    Fy = fy * nz_ + fn * ny_
    Fz = -fy * ny_ + fn * nz_
    rx = pt[PT_X]
    ry = pt[PT_Y] - dy_s
    rz = pt[PT_Z] - zc
    out6[0] = Fx
    out6[1] = sgn * Fy
    out6[2] = Fz
    out6[3] = sgn * (ry * Fz - rz * Fy)
    out6[4] = rz * Fx - rx * Fz + mz * ny_
    out6[5] = sgn * (rx * Fy - ry * Fx + mz * nz_)


LOAD_TOL = 1e-4      # |Fz - Q| / Q at which the vertical balance of a wheel is accepted
LOAD_ITER = 6        # load updates at most (one solve suffices on the tread, two at the flange)
LOAD_SCALE = 0.01    # a load correction up to this fraction scales the solved points instead
                     # of solving again: the creep forces go with Fn^(2/3) .. Fn, so scaling by
                     # f misses them by at most about |f - 1| / 3 of F (0.33 % at the limit)
LOAD_MIN = 1e-3      # N: a smaller vertical load is none (no contact, zero forces); a load of
                     # 1e-300 N gave NaN forces with status ok (its patch underflows)


@inline_kernel
def _solve_points(pts, n, sgn, pose, prof, kind, model, force_mode, creep, mu, mat, thr, dxy,
                  resn, tab_g, tab_v, ws, grids, grids2, fn, pout, wout):
    """Every point of a wheel at its normal force fn[i] (force_mode) or interpenetration;
    sums the wheel's totals into wout. Returns the worst point status."""
    for k in range(WH_SIZE):
        wout[k] = 0.0
    six = ws[11][56:62]
    st = OK
    warm = ws[15]
    for i in range(n):
        warm[1] = warm[0] + i if warm[0] >= 0.0 else -1.0
        if fn[i] <= 0.0:
            for k in range(PO_SIZE):
                pout[i, k] = 0.0
            pout[i, PO_STATUS] = NO_CONTACT
            continue
        load = fn[i] if force_mode else 0.0
        s = solve_point_any(pts[i], pose, prof, kind, model, force_mode, load, creep[i, 0],
                        creep[i, 1], creep[i, 2], mu, mat, thr, dxy, resn, tab_g, tab_v, ws, grids,
                        grids2, pout[i])
        if s != OK:
            st = max(st, s)
            if s == BAD_INPUT or s == GRID_TOO_LARGE:
                continue
        track_load(pts[i], sgn, pose[0], pose[3], pout[i, PO_FN], pout[i, PO_FX],
                   pout[i, PO_FY], pout[i, PO_MZ], six)
        for k in range(6):
            wout[k] += six[k]
        wout[WH_FN] += pout[i, PO_FN]
    return st


@kernel
def _scale_points(pts, n, sgn, pose, f, ws, pout, wout):
    """Scale every solved point's load by f (forces and spin moment by f; Hertz's laws for
    area and penetration, f^(2/3), and pmax, f^(1/3)) and sum the wheel's totals again (its
    vertical force becomes f times what it was). The pressure and traction grids stay those
    of the solve."""
    for k in range(WH_SIZE):
        if k != WH_STATUS and k != WH_NPTS:
            wout[k] = 0.0
    six = ws[11][56:62]
    f23 = f ** (2.0 / 3.0)
    for i in range(n):
        if pout[i, PO_FN] <= 0.0:
            continue
        pout[i, PO_FN] *= f
        pout[i, PO_FX] *= f
        pout[i, PO_FY] *= f
        pout[i, PO_MZ] *= f
        pout[i, PO_AREA] *= f23
        pout[i, PO_PEN] *= f23
        pout[i, PO_PMAX] *= f ** (1.0 / 3.0)
        track_load(pts[i], sgn, pose[0], pose[3], pout[i, PO_FN], pout[i, PO_FX],
                   pout[i, PO_FY], pout[i, PO_MZ], six)
        for k in range(6):
            wout[k] += six[k]
        wout[WH_FN] += pout[i, PO_FN]


@inline_kernel
def solve_side(pts, n, sgn, pose, prof, kind, model, force_mode, Q, creep, mu, mat, thr, dxy,
               resn, tab_g, tab_v, ws, grids, grids2, fn, pout, wout, y_tip):
    """All points of one wheel: under its vertical load Q [N] (force_mode), else each point
    pressed by its own interpenetration (the pose's negative gap); creepages creep[n, 3];
    per-point results pout[n, PO_SIZE], wheel totals wout[WH_SIZE] (wout[WH_QN]: the normal
    load the points shared at the end [N]). A wheel none of whose
    points touches has status NO_CONTACT; one touching beyond its flange tip y_tip [m, wheel
    profile] is DERAILED (its forces those of that contact); a load below LOAD_MIN is none.

    Under a load, the vertical force on the wheelset, normal AND tangential parts, carries Q:
    the normal load Qn shared by :func:`load_split` is updated as Qn <- Qn Q / Fz until
    |Fz - Q| <= LOAD_TOL Q (exact when the creep forces scale with the normal force; at flange
    contact the lateral creep force's vertical part is a third of Q and more). A last update
    within LOAD_SCALE scales the solved points (:func:`_scale_points`) instead of solving
    again: one solve on the tread, two at the flange."""
    if n == 0 or (force_mode and not Q >= LOAD_MIN):
        for k in range(WH_SIZE):
            wout[k] = 0.0
        for i in range(n):
            for k in range(pout.shape[1]):
                pout[i, k] = 0.0
        wout[WH_STATUS] = NO_CONTACT
        return NO_CONTACT
    # the normal load starts at Q, or at Q times a caller's guess of the ratio Qn / Q left
    # in ws[15][2] (a time integrator passes the wheel's last one; consumed here)
    guess = ws[15][2]
    ws[15][2] = 0.0
    qn = Q * guess if 0.5 < guess < 2.0 else Q
    st = OK
    # the load path's freeze record (point_kernels' "Frozen grids"): in the record of the
    # wheel's first slot; frozen, the same number of solves and the same ending (scaled or
    # not) as recorded, whatever the tolerances say
    fzm = ws[15][3]
    fz_slot = int(ws[15][0])
    if fzm == FZ_OFF or fz_slot < 0 or fz_slot >= ws[16].shape[0] or not force_mode:
        fz_slot = -1
    replay = (fz_slot >= 0 and fzm == FZ_FROZEN and (int(ws[15][4]) & FZ_LOAD_PART) != 0
              and ws[16][fz_slot, FZ_NSOLVE] >= 1.0)
    n_iter = int(ws[16][fz_slot, FZ_NSOLVE]) if replay else (LOAD_ITER if force_mode else 1)
    solves = 0
    scaled = 0.0
    # one call site of _solve_points (inlined): the load updates, or one elastic solve
    for it in range(n_iter):
        if force_mode:
            load_split(pts, n, qn, mat[0], ws[12][10:18], fn)
        else:
            for i in range(n):
                fn[i] = 1.0 if pts[i, PT_GAP] < 0.0 else 0.0
        st = _solve_points(pts, n, sgn, pose, prof, kind, model, force_mode, creep, mu, mat,
                           thr, dxy, resn, tab_g, tab_v, ws, grids, grids2, fn, pout, wout)
        solves += 1
        if not force_mode:
            break
        fz = wout[WH_FZ]
        if st == BAD_INPUT or st == GRID_TOO_LARGE or not (fz > 0.0):
            break
        if replay:
            f = Q / fz
            if it == n_iter - 1:
                if ws[16][fz_slot, FZ_SCALED] > 0.0:
                    _scale_points(pts, n, sgn, pose, f, ws, pout, wout)
                    qn *= f
                break
            qn *= f
            continue
        if abs(fz - Q) <= LOAD_TOL * Q:
            break
        f = Q / fz
        if abs(f - 1.0) <= LOAD_SCALE:
            _scale_points(pts, n, sgn, pose, f, ws, pout, wout)
            qn *= f
            scaled = 1.0
            break
        qn *= f
    if fz_slot >= 0 and fzm == FZ_RECORD:
        ws[16][fz_slot, FZ_NSOLVE] = solves
        ws[16][fz_slot, FZ_SCALED] = scaled
    if force_mode:
        wout[WH_QN] = qn
    wout[WH_NPTS] = n
    if wout[WH_FN] == 0.0 and st == OK:
        st = NO_CONTACT
    for i in range(n):
        if pts[i, PT_S] < y_tip and st != BAD_INPUT and st != GRID_TOO_LARGE:
            st = DERAILED
    wout[WH_STATUS] = st
    return st


@kernel
def batch(dys, yaws, vel, loads, models, kind, mu, mat, thr, dxy, resn, prof, max_gap, y_tip,
          tab_g, tab_v, work, pts, creep, fn, ws, grids, grids2, geo, pout, wout):
    """work: geometry workspace [9, 512]. Positions x models in one call. dys, yaws [n]; vel[n, 6] = (vx, vy, vz, roll_rate,
    yaw_rate, omega) for the kinematic creepages; loads[n, 2] vertical wheel loads (left,
    right) [N]; models[m] (0 auto, 1-3). Outputs geo[n, GEO_SIZE], pout[n, m, 2, MAX_POINTS,
    PO_SIZE], wout[n, m, 2, WH_SIZE] (side 0 left, 1 right). A position whose geometry has no
    contact (the wheelset beyond its rails) gives both wheels that status and zero forces; a
    wheel touching beyond its flange tip y_tip [m, wheel profile] is DERAILED. Returns the
    worst status."""
    wbp, wc, rbp, rc, r0, eta0 = prof
    npos = dys.shape[0]
    worst = OK
    res2 = work[8, 0:2]       # rows 0-7 belong to the geometry kernels
    pose = work[8, 2:6]
    for p in range(npos):
        dy = dys[p]
        yaw = yaws[p]
        st = solve_roll(dy, yaw, wbp, wc, rbp, rc, r0, eta0, work, res2)
        geo[p, GEO_STATUS] = st
        if st != OK:
            for m in range(models.shape[0]):
                for side in range(2):
                    for k in range(WH_SIZE):
                        wout[p, m, side, k] = 0.0
                    wout[p, m, side, WH_STATUS] = st
            worst = max(worst, st)
            continue
        roll = res2[0]
        zc = res2[1]
        geo[p, GEO_ROLL] = roll
        geo[p, GEO_ZC] = zc
        for side in range(2):
            sgn = -1.0 if side == 0 else 1.0
            n = contact_points(sgn * dy, sgn * yaw, sgn * roll, zc, wbp, wc, rbp, rc, r0, eta0,
                               max_gap, work, pts)
            for i in range(n):
                kinematic_creepage(pts[i], sgn * dy, sgn * yaw, sgn * roll, zc, vel[p, 0],
                                   sgn * vel[p, 1], vel[p, 2], sgn * vel[p, 3], sgn * vel[p, 4],
                                   vel[p, 5], creep[i])
            pose[0] = sgn * dy
            pose[1] = sgn * yaw
            pose[2] = sgn * roll
            pose[3] = zc
            for m in range(models.shape[0]):
                s = solve_side(pts, n, sgn, pose, prof, kind, models[m], True, loads[p, side], creep,
                               mu, mat, thr, dxy, resn, tab_g, tab_v, ws, grids, grids2, fn,
                               pout[p, m, side], wout[p, m, side], y_tip)
                worst = max(worst, s)
    return worst
