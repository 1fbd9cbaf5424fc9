"""njit kernel of one FMU evaluation: wheelset pose and velocities in, forces per wheel out.

``fmu_step(inp, par, out, D, W, T)``: inp[N_IN], par[N_PAR], out[N_OUT] as in
:mod:`wrdyn.fmu.variables`; D the data baked at build time (profiles' splines, Kalker's table,
constants), W the workspace (:func:`wrdyn.contact.layout.workspace`), T the contact geometry
table over dy x yaw and its scratch (:func:`wrdyn.contact.layout.table_data`; parameter
``geometry`` 1 uses it in normal_mode 0, online outside its range: the dynamics' own
:func:`wrdyn.contact.wheelset_kernels.wheelset_geometry`). No allocation, no raising:
bad input returns BAD_INPUT (the wrapper answers fmi2Error), no contact is a result.
Model 1 runs the lean Hertz + FASTSIM chain (an int8 model code), the others the full one;
both are in the one compiled step. Wheel side s solves its points in the workspace's
warm-start / freeze slots s * MAX_POINTS.. (the FMU's directional derivatives freeze the
grids: :func:`wrdyn.fmu.layout.fmu_workspace`).
"""
import math

import numpy as np

from ..kernels import kernel
from ..kernels.status import BAD_INPUT, NO_CONTACT, OK
from ..contact.point_kernels import FZ_NSOLVE, FZ_RECORD, FZ_VALID
from ..contact.tangential.kernels import for_model
from ..contact.wheel_kernels import LOAD_MIN, MAX_POINTS, WH_SIZE
from ..contact.wheelset_kernels import wheel_outputs, wheelset_geometry, worse_status
from .variables import (INPUTS, OUTPUTS, REAL_PARAMETERS, ROLLING_RADIUS_MIN, WHEEL_REAL,
                        limit_vectors)


N_IN = len(INPUTS)
N_RP = len(REAL_PARAMETERS)
N_RO = len(OUTPUTS)
C_R0, C_ETA0, C_MAXGAP, C_ZC0, C_BETA, C_SY, C_SZ, C_TIP = range(8)
PER_WHEEL = len(WHEEL_REAL)         # wheel outputs per side; geo.* (4) after both sides
O_GEO = 2 * PER_WHEEL


IN_LO, IN_HI, PAR_LO, PAR_HI = (tuple(v) for v in limit_vectors())
HERTZ_CODE = np.int8(1)     # model 1 as the lean chain's code (point_kernels.solve_point_any)


@kernel
def _bad(inp, par):
    """True when an input or parameter is not finite or outside its range (variables.LIMITS)."""
    for k in range(inp.shape[0]):
        if not (math.isfinite(inp[k]) and IN_LO[k] <= inp[k] <= IN_HI[k]):
            return True
    for k in range(par.shape[0]):
        if not (math.isfinite(par[k]) and PAR_LO[k] <= par[k] <= PAR_HI[k]):
            return True
    return False


@kernel
def fmu_step(inp, par, out, D, W, T):
    """One evaluation; returns the worst status of the two wheels (0 ok)."""
    wbp, wc, rbp, rc, tab_g, tab_v, cst = D
    geo, pts, creep, fn, pout, wout, r2, pose, mat, dxy, thr, resn, ws, grids, grids2 = W
    tspec, thead, tpts, pts2, npts, tgeo, tmp2, ntmp = T
    for k in range(out.shape[0]):
        out[k] = 0.0
    if ws[15][3] == FZ_RECORD:      # this evaluation's records replace the last one's
        for k in range(ws[16].shape[0]):
            ws[16][k, FZ_VALID] = 0.0
            ws[16][k, FZ_NSOLVE] = 0.0
    nos = N_RO + 2
    if _bad(inp, par):
        out[nos] = BAD_INPUT
        return BAD_INPUT
    dy, yaw, z, roll_in, vx, vy, vyaw, vz, vroll, omega, q_left, q_right = (
        inp[0], inp[1], inp[2], inp[3], inp[4], inp[5], inp[6], inp[7], inp[8], inp[9],
        inp[10], inp[11])
    mu, E, nu, dx, r_roll = par[0], par[1], par[2], par[3], par[4]
    model = int(par[N_RP])
    kind = int(par[N_RP + 1])
    mode = int(par[N_RP + 2])
    use_table = int(par[N_RP + 3]) == 1
    if (vx <= 0.0 or mu <= 0.0 or E <= 0.0 or nu < 0.0 or nu >= 0.5 or dx < 0.0
            or abs(yaw) > 0.2 or model < 0 or model > 3 or kind < 0 or kind > 2
            or mode < 0 or mode > 1 or (0.0 < r_roll < ROLLING_RADIUS_MIN)
            or (mode == 0 and not (q_left >= LOAD_MIN and q_right >= LOAD_MIN))):
        out[nos] = BAD_INPUT
        return BAD_INPUT
    r0 = cst[C_R0]
    eta0 = cst[C_ETA0]
    if omega == 0.0:            # free rolling at the given radius, else the tape circle's
        omega = vx / (r_roll if r_roll > 0.0 else r0)
    G = E / (2.0 * (1.0 + nu))
    mat[0] = E / (2.0 * (1.0 - nu * nu))
    mat[1] = G
    mat[2] = nu
    dxy[0] = dx
    dxy[1] = dx
    prof = (wbp, wc, rbp, rc, r0, eta0)
    st = wheelset_geometry(1 if use_table else 0, mode == 0, dy, yaw, z, roll_in, 0.0, D, W,
                           tspec, thead, tpts, pts2, npts, tgeo, tmp2, ntmp)
    if st != OK:
        out[nos] = BAD_INPUT if st != NO_CONTACT else NO_CONTACT
        return out[nos]
    roll = tgeo[0]
    zc = tgeo[1]
    if mode == 0:
        # the constraint's roll and height rates (as the dynamics' wheelset on its constraint)
        vroll += tgeo[2] * vy + tgeo[3] * vyaw
        vz += tgeo[4] * vy + tgeo[5] * vyaw
    out[O_GEO] = roll
    out[O_GEO + 1] = zc - cst[C_ZC0]
    out[O_GEO + 2] = vroll
    out[O_GEO + 3] = vz
    worst = OK
    # model 1 on plain FASTSIM (the tangential settings in thr reach auto only) takes the lean
    # chain: the int8 code compiles Hertz + FASTSIM without the grid models
    # (wrdyn.contact.point_kernels.solve_point_any), the same results
    lean = model == 1 and for_model(thr[4:], 1).shape[0] == 0
    for side in range(2):
        n = npts[side]
        for i in range(n):
            for f in range(pts.shape[1]):
                pts[i, f] = pts2[side, i, f]
        q = q_left if side == 0 else q_right
        # the wheel's points' warm-start and freeze slots (point_kernels' "Frozen grids")
        ws[15][0] = side * MAX_POINTS
        if lean:
            st = wheel_outputs(side, pts, n, (dy, yaw, roll, zc), (vx, vy, vz, vroll, vyaw,
                               omega), q, mode == 0, HERTZ_CODE, kind, mu, prof, mat, thr,
                               dxy, resn, tab_g, tab_v, ws, grids, grids2, creep, fn, pout,
                               wout, pose, cst[C_TIP],
                               out[side * PER_WHEEL:(side + 1) * PER_WHEEL], r2)
        else:
            st = wheel_outputs(side, pts, n, (dy, yaw, roll, zc), (vx, vy, vz, vroll, vyaw,
                               omega), q, mode == 0, model, kind, mu, prof, mat, thr, dxy,
                               resn, tab_g, tab_v, ws, grids, grids2, creep, fn, pout, wout,
                               pose, cst[C_TIP], out[side * PER_WHEEL:(side + 1) * PER_WHEEL],
                               r2)
        ws[15][0] = -1.0
        out[N_RO + side] = r2[0]
        worst = worse_status(worst, st)
    out[nos] = worst
    for k in range(WH_SIZE):
        wout[k] = 0.0
    return worst
