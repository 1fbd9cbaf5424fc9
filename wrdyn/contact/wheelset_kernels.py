"""njit kernels of a wheelset's contact, shared by the FMU kernel (:mod:`wrdyn.fmu.kernel`)
and the dynamics loop (:mod:`wrdyn.dynamics.contact`).

:func:`wheelset_geometry`: both wheels' contact points, roll and height (and their
derivatives on the constraint), from the geometry table or solved online.
:func:`wheel_outputs`: one wheel from its contact points to the FMU's outputs: kinematic creepages of every point, the wheel's solve (:func:`solve_side`: load
balance, model per point) and the FMU's per-wheel outputs (forces and moments on the
wheelset in track axes, Fn, the main point's creepages and lateral position).
"""
from ..kernels import inline_kernel, kernel
from ..kernels.status import NO_CONTACT, OK
from ..geometry.creepage_kernels import kinematic_creepage
from ..geometry.kernels import PT_GAP, PT_Y, ROLL_FD_DY as FD_DY, contact_points, solve_roll
from ..geometry.table_kernels import table_geometry
from .point_kernels import PO_FN, PO_FX, PO_FY, PO_MODEL, PO_MZ
from .wheel_kernels import WH_FN, solve_side

#: per-wheel outputs (the FMU's order): Fx, Fy, Fz, Mx, My, Mz, Fn, creep_x, creep_y, spin,
#: y_contact
WHEEL_OUT = 11


@kernel
def worse_status(worst, st):
    """The wheelset's status from its worst so far and a wheel's: an error beats "no contact",
    which beats ok."""
    if st != OK and st != NO_CONTACT:
        return max(worst, st)
    if st == NO_CONTACT and worst == OK:
        return NO_CONTACT
    return worst


@inline_kernel
def wheel_outputs(side, pts, n, place, vel, q, force_mode, model, kind, mu, prof, mat, thr, dxy,
                  resn, tab_g, tab_v, ws, grids, grids2, creep, fn, pout, wout, pose, y_tip, out,
                  extra):
    """Wheel ``side`` (0 left, 1 right) of a wheelset at place = (dy, yaw, roll, zc) with
    velocities vel = (vx, vy, vz, roll rate, yaw rate, axle spin omega) [SI]: pts[n] its
    contact records (right-side form); q its vertical load [N] (force_mode); pose[4] scratch.
    Writes out[0:WHEEL_OUT]; extra[0] = the model of the main point (smallest gap), extra[1] =
    the wear number T gamma = sum over points of |Fx xi| + |Fy eta| + |Mz phi| [N]. Returns
    the status. (An inline kernel: its callers pass 28 arguments, at most 30 inline.)"""
    dy, yaw, roll, zc = place
    vx, vy, vz, vroll, vyaw, omega = vel
    sgn = -1.0 if side == 0 else 1.0
    for i in range(n):
        kinematic_creepage(pts[i], sgn * dy, sgn * yaw, sgn * roll, zc, vx, sgn * vy, vz,
                           sgn * vroll, sgn * vyaw, omega, creep[i])
    pose[0] = sgn * dy
    pose[1] = sgn * yaw
    pose[2] = sgn * roll
    pose[3] = zc
    st = solve_side(pts, n, sgn, pose, prof, kind, model, force_mode, q, creep, mu, mat, thr,
                    dxy, resn, tab_g, tab_v, ws, grids, grids2, fn, pout, wout, y_tip)
    for k in range(6):
        out[k] = wout[k]
    out[6] = wout[WH_FN]
    for k in range(7, WHEEL_OUT):
        out[k] = 0.0
    extra[0] = 0.0
    tg = 0.0
    best = -1
    for i in range(n):
        if pout[i, PO_FN] > 0.0:
            tg += (abs(pout[i, PO_FX] * creep[i, 0]) + abs(pout[i, PO_FY] * creep[i, 1])
                   + abs(pout[i, PO_MZ] * creep[i, 2]))
        if best < 0 or pts[i, PT_GAP] < pts[best, PT_GAP]:
            best = i
    extra[1] = tg
    if best >= 0:
        out[7] = creep[best, 0]
        out[8] = creep[best, 1]
        out[9] = creep[best, 2]
        out[10] = sgn * pts[best, PT_Y]       # lateral track position, physical side
        extra[0] = pout[best, PO_MODEL]
    return st


@kernel
def wheelset_geometry(geo_mode, force_mode, dy, yaw, z, roll, dg, D, W, tspec, thead, tpts,
                      pts2, npts, geo, tmp2, ntmp):
    """Contact points of both wheels: pts2[2, max_points, PT_SIZE] (each side in its
    right-side form), npts[2]; geo[0:6] = roll, zc and, on the constraint (force_mode), their
    derivatives by dy and yaw (online: by dy only, differenced). On the constraint roll and
    height come from the geometry (the table when geo_mode is 1 and (dy, yaw) inside it);
    else from z (centre height above the centred wheelset's) and roll. dg [m]: gauge widening
    (each rail moved outward by dg / 2): the roll and height are those at the mean shift, each
    wheel's points those at its own shift from its rail (dy + dg/2 left, dy - dg/2 right).
    tmp2, ntmp: scratch like pts2, npts. Returns the status."""
    wbp, wc, rbp, rc, tab_g, tab_v, cst = D
    wgeo, pts, creep, fn, pout, wout, r2, pose, mat, dxy, thr, resn, ws, grids, grids2 = W
    r0 = cst[0]
    eta0 = cst[1]
    if force_mode:
        if geo_mode == 1 and table_geometry(tspec, thead, tpts, dy, yaw, pts2, npts, geo):
            if dg == 0.0:
                return OK
            # each wheel's points at its own shift; the table's geo[0:6] of that shift go
            # to a scratch row of six or more (r2 holds two: writing there overran it)
            for side in range(2):
                d = dy + 0.5 * dg if side == 0 else dy - 0.5 * dg
                if table_geometry(tspec, thead, tpts, d, yaw, tmp2, ntmp, wgeo[0]):
                    npts[side] = ntmp[side]
                    for i in range(ntmp[side]):
                        for f in range(pts2.shape[2]):
                            pts2[side, i, f] = tmp2[side, i, f]
            return OK
        st = solve_roll(dy, yaw, wbp, wc, rbp, rc, r0, eta0, wgeo, r2)
        if st != OK:
            npts[0] = 0
            npts[1] = 0
            return st
        for k in range(6):
            geo[k] = 0.0
        geo[0] = r2[0]
        geo[1] = r2[1]
        # d/d dy by a forward difference (the kinematic roll and vertical velocities)
        if solve_roll(dy + FD_DY, yaw, wbp, wc, rbp, rc, r0, eta0, wgeo, r2) == OK:
            geo[2] = (r2[0] - geo[0]) / FD_DY
            geo[4] = (r2[1] - geo[1]) / FD_DY
    else:
        for k in range(6):
            geo[k] = 0.0
        geo[0] = roll
        geo[1] = cst[3] + z
    for side in range(2):
        sgn = -1.0 if side == 0 else 1.0
        d = dy + 0.5 * dg if side == 0 else dy - 0.5 * dg
        npts[side] = contact_points(sgn * d, sgn * yaw, sgn * geo[0], geo[1], wbp, wc, rbp, rc,
                                    r0, eta0, cst[2], wgeo, pts2[side])
    return OK
