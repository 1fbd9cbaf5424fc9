"""njit kernel: the equations of motion of a vehicle on track, x' = f(t, x).

A vehicle is rigid bodies joined by linear spring-damper elements, running at the speed V(t)
along the track; wheelsets touch the rails through :mod:`wrdyn.dynamics.contact`.

Coordinates. Every body has five small coordinates (y, z, roll, pitch, yaw) in the track
frame that follows the design centre line at its own position s_b = s + X_b (X_b its
longitudinal place in the vehicle, s the vehicle's travelled distance). Which of them are
free is the body's DOF row; the state is x = (free coordinates q, their rates q', s).
A wheelset's pitch coordinate is its axle rotation relative to free rolling (a state only when
the axle is free; driven axles spin at V / r0). A wheelset on the contact constraint has its
roll and vertical position from the contact geometry (plus the cross level and vertical
irregularity), not as states; on elastic contact they are states.

Kinematics (small angles; rotation vector (roll, pitch, yaw), yaw turning +x toward +y, the
geometry's convention). A suspension element joins point r_A of body i to r_B of body j
(j = -1: the track frame at the element's X); a point's displacement is
u = (0, y, z) + (pitch r_z - yaw r_y, yaw r_x - roll r_z, roll r_y - pitch r_x), after adding to
each body its track frame's offset from the vehicle's reference frame at s: lateral
-X^2 (2 k(s) + k(s+X)) / 6 and yaw -X (k(s) + k(s+X)) / 2 for curvature k (exact for a
curvature linear over X), roll = cant angle difference. Element force on body i:
-(K (u_i - u_j) + C (u_i' - u_j')), moment r_A x F, plus rotational springs/dampers on the
relative rotation; the opposite on body j.

Frame forces. The track frame of a body turns at Omega = -V k (a curve to the left turns the
heading toward -y): in it a body of mass m feels m (V^2 k cos(c) - g sin(c)) along +y (cant
angle c) and -Izz Omega' about z; along the canted normal weight and curving press it into
the track with m (g cos(c) + V^2 k sin(c)), of which the static preload carries m g, so the
net force along +z is m (g - g cos(c) - V^2 k sin(c)) (coordinates are from static
equilibrium).

Weight of displaced bodies. Each element carries its static preload (the weight it supports,
``Assembly.element(preload=)``); it acts on both bodies at the displaced attachment point of
the body it supports, so a rolled body's weight leans on its arms (the destabilising -m g h
of its roll stiffness, Knothe and Stichel, Rail Vehicle Dynamics, 2017) and a body's lateral
shift moves its weight onto the body below (the moment g sum m_i y_i). The load a wheelset
carries from a track-following body (W_PG: the bogie preset's car body, the suspended
wheelset's frame) acts at the design centre line. Second-order terms of the dynamic element
forces are left out.

Gyroscopics. A wheelset's spin I_yy omega times its roll and yaw rates against the ground:
yaw rate - V k, roll rate + V dc/ds.

Warm starts: when the contact workspace has exact-solver stores (``simulate(warm_start=
True)``), every wheelset's points start the exact solver from their last solution on a grid
of the same shape (stage to stage and step to step: the solution only is the initial guess).

Wheel loads on the constraint (Q_left, Q_right): their sum is the axle load minus the
suspension's and frame forces' vertical part; their split is the roll balance about the
wheelset centre with the contact's own roll moment, M_x,contact + M_x,other = 0
(:func:`_constraint_forces`), so the wheelset's lateral inertia (F_y,contact = m y'' -
F_y,other) and the contact points' true arms are in it.
"""
import math

from ..kernels import inline_kernel, kernel
from ..contact.wheel_kernels import MAX_POINTS
from ..contact.wheelset_kernels import wheelset_geometry
from .contact import LINEAR, PER_WHEEL, R_DY, R_SL, R_YAW, linear_contact, wheelset_forces
from ..geometry.kernels import PT_GAP, PT_S, PT_Y
from .track import CH_ALIGN, CH_CANT, CH_CROSS, CH_CURV, CH_GAUGE, CH_VERT, G_ACC, N_CH

B_M, B_IXX, B_IYY, B_IZZ, B_X, B_KIND, B_WS = range(7)
N_B = 7
KIND_BODY, KIND_WHEELSET = 0, 1
C_Y, C_Z, C_ROLL, C_PITCH, C_YAW = range(5)
E_I, E_J, E_XT = 0, 1, 2
E_RA, E_RB, E_K, E_C, E_P = 3, 6, 9, 15, 21
N_E = 24
(W_BODY, W_CONTACT, W_ELASTIC, W_FREE, W_LOAD, W_B, W_R0, W_LAM, W_F11, W_F22, W_MODEL,
 W_GAP, W_MU, W_IYY, W_TORQUE, W_PG) = range(16)
N_W = 16
FD_S = 0.05          # m, difference of the track offsets for their rates
#: the roll balance on the contact constraint is iterated until its residual moment is below
#: this fraction of the axle load times the half contact distance (0.5 % of a wheel's static
#: load), at most ROLL_ITER extra contact solves
ROLL_TOL = 2.5e-3
ROLL_ITER = 3
#: the local contact model of a wheelset on the contact constraint (dw's lm, used by the
#: imex integrator): its inputs u (lateral shift and yaw against the rails [m, rad], their
#: rates [m/s, rad/s], the wheel spin [rad/s], the speed [m/s], the vertical load carried
#: [N], the lateral force and roll moment of everything else [N, N m], the gauge widening
#: [m]; on the constraint, the roll and vertical rates follow from the shift and yaw rates
#: through the geometry) and its outputs o
#: (the contact's lateral force, yaw and pitch moments on the wheelset [N, N m, N m])
U_DY, U_YAW, U_VY, U_VYAW, U_OMEGA, U_V, U_Q, U_FY, U_MX, U_GAUGE = range(10)
N_U = 10
O_FY, O_MZ, O_MY = range(3)
N_O = 3
#: lm's mode: every contact solved; the local model in place of the solve; solved with the
#: inputs moved by du (difference quotients)
LM_SOLVE, LM_LINEAR, LM_PERTURBED = 0, 1, 2


@kernel
def speed_at(vt, t):
    """(V, dV/dt) of the piecewise linear speed profile vt[2, k] (times, speeds)."""
    n = vt.shape[1]
    if n == 1 or t <= vt[0, 0]:
        return vt[1, 0], 0.0
    if t >= vt[0, n - 1]:
        return vt[1, n - 1], 0.0
    for k in range(n - 1):
        if t <= vt[0, k + 1]:
            a = (vt[1, k + 1] - vt[1, k]) / (vt[0, k + 1] - vt[0, k])
            return vt[1, k] + a * (t - vt[0, k]), a
    return vt[1, n - 1], 0.0


@kernel
def track_at(tspec, ch, s, val, der):
    """Channels at distance s (val) and their slopes d/ds (der): cubic Hermite interpolation
    with Catmull-Rom tangents, so values and slopes are continuous (a piecewise linear track
    would kick the lateral and yaw creepages at every sample, and an error-controlled
    integrator would stop at each). Constant beyond the ends."""
    h = tspec[1]
    n = int(tspec[2])
    u = (s - tspec[0]) / h
    i = int(math.floor(u))
    if i < 0:
        i = 0
        u = 0.0
    if i > n - 2:
        i = n - 2
        u = n - 1.0
    w = u - i
    w2 = w * w
    w3 = w2 * w
    h00 = 2.0 * w3 - 3.0 * w2 + 1.0
    h10 = w3 - 2.0 * w2 + w
    h01 = -2.0 * w3 + 3.0 * w2
    h11 = w3 - w2
    d00 = 6.0 * w2 - 6.0 * w
    d10 = 3.0 * w2 - 4.0 * w + 1.0
    d01 = -6.0 * w2 + 6.0 * w
    d11 = 3.0 * w2 - 2.0 * w
    im = max(i - 1, 0)
    ip = min(i + 2, n - 1)
    for c in range(N_CH):
        a = ch[c, i]
        b = ch[c, i + 1]
        ma = 0.5 * (b - ch[c, im]) if i > 0 else b - a
        mb = 0.5 * (ch[c, ip] - a) if i + 2 <= n - 1 else b - a
        val[c] = h00 * a + h10 * ma + h01 * b + h11 * mb
        der[c] = (d00 * a + d10 * ma + d01 * b + d11 * mb) / h


@kernel
def _offsets(tspec, ch, s, X, k0, cant0, val, der, off):
    track_at(tspec, ch, s + X, val, der)
    kx = val[CH_CURV]
    off[C_Y] = -X * X * (2.0 * k0 + kx) / 6.0
    off[C_Z] = 0.0
    off[C_ROLL] = val[CH_CANT] - cant0
    off[C_PITCH] = 0.0
    off[C_YAW] = -X * (k0 + kx) / 2.0


@kernel
def _point_disp(p, r0, r1, r2, u):
    """Displacement u[3] of point r of a body with pose p[5] (y, z, roll, pitch, yaw)."""
    u[0] = p[C_PITCH] * r2 - p[C_YAW] * r1
    u[1] = p[C_Y] + p[C_YAW] * r0 - p[C_ROLL] * r2
    u[2] = p[C_Z] + p[C_ROLL] * r1 - p[C_PITCH] * r0


@kernel
def _body_end(body, pose, vel, off, offr, b, p, pd):
    """p, pd[5] = absolute pose and velocity of body b (its coordinates plus its track frame's
    offset); a wheelset's pitch (its spin) is not seen by the suspension."""
    for c in range(5):
        p[c] = pose[b, c] + off[b, c]
        pd[c] = vel[b, c] + offr[b, c]
    if body[b, B_KIND] == KIND_WHEELSET:
        p[C_PITCH] = 0.0
        pd[C_PITCH] = 0.0


@kernel
def _preload_moments(body, pose, off, P, i, j, u, gf):
    """Second-order moments of an element's static preload P[3] (its force on body i, track
    axes; -P on body j): it acts on both bodies at the displaced attachment point of the
    body it supports (the one it pushes up; for an element to the track frame pressing body i
    down, the track frame's point), so a rolled body's weight leans on its arms (the
    destabilising m g h of Knothe and Stichel, Rail Vehicle Dynamics, 2017) and a body's
    lateral shift moves its weight on the body below (g sum m y). u[0], u[1]: the
    displacements of the two attachment points. A wheelset's spin takes no preload moment
    (the axle boxes' bearings)."""
    q = 0 if P[2] > 0.0 else 1
    for k in range(2):
        b = i if k == 0 else j
        if b < 0:
            continue
        sg = 1.0 if k == 0 else -1.0
        d0 = u[q, 0]
        d1 = u[q, 1] - (pose[b, C_Y] + off[b, C_Y])
        d2 = u[q, 2] - (pose[b, C_Z] + off[b, C_Z])
        gf[b, C_ROLL] += sg * (d1 * P[2] - d2 * P[1])
        if body[b, B_KIND] != KIND_WHEELSET:
            gf[b, C_PITCH] += sg * (d2 * P[0] - d0 * P[2])
        gf[b, C_YAW] += sg * (d0 * P[1] - d1 * P[0])


@kernel
def _main_point(pts2, npts, side):
    """Index of wheel ``side``'s main contact point (its smallest gap); -1 when it has none."""
    best = -1
    for i in range(npts[side]):
        if best < 0 or pts2[side, i, PT_GAP] < pts2[side, best, PT_GAP]:
            best = i
    return best


@kernel
def _main_arm(pts2, npts, side, d):
    """Lateral arm [m] from the wheelset centre to wheel ``side``'s main contact point, the
    wheel solved at shift d from its rail; -1 when it has no point."""
    best = _main_point(pts2, npts, side)
    if best < 0:
        return -1.0
    return pts2[side, best, PT_Y] + (d if side == 0 else -d)


@inline_kernel
def _constraint_forces(wsp, w, pts2, npts, geo, dy, dg, yaw, V, vy, vz, vroll, vyaw, omega,
                       q_tot, fy_other, mx, D, W, r, slot, qrat, model):
    """Contact forces of wheelset w on the contact constraint, carrying the total vertical
    load q_tot [N]. Its split between the wheels is the roll balance about the wheelset
    centre, M_x,contact + mx = 0 (mx: every other roll moment [N m]), with the contact's own
    roll moment, so the wheelset's lateral inertia (m y'' = F_y,contact + fy_other) and the
    contact points' true arms and heights are in it. The first split takes the lateral contact
    force quasi-statically (-fy_other, at height r0) on the main points' arms; then a secant
    iteration on the contact's residual moment (at most ROLL_ITER more solves) brings it below
    ROLL_TOL. The wheelset's roll inertia on the constraint is left out."""
    bw = wsp[w, W_B]
    r0 = wsp[w, W_R0]
    qmin = 1e-3 * wsp[w, W_LOAD]
    aL = _main_arm(pts2[w], npts[w], 0, dy + 0.5 * dg)
    aR = _main_arm(pts2[w], npts[w], 1, dy - 0.5 * dg)
    if aL <= 0.0 or aR <= 0.0 or aL + aR < bw:
        aL = bw + dy
        aR = bw - dy
    # Q_R aR - Q_L aL + r0 F_y,contact + mx = 0, F_y,contact = -fy_other
    x = (r0 * fy_other - mx + q_tot * aL) / (aL + aR)
    tol = ROLL_TOL * wsp[w, W_LOAD] * bw
    slope = aL + aR
    xp = 0.0
    rp = 0.0
    st = 0
    for it in range(ROLL_ITER + 1):
        x = min(max(x, qmin), max(q_tot - qmin, qmin))
        st = wheelset_forces(True, pts2[w], npts[w], geo[w], dy, dg, yaw, V, vy, vz, vroll,
                             vyaw, omega, max(q_tot - x, qmin), x, model,
                             int(wsp[w, W_GAP]), wsp[w, W_MU], D, W, r, slot, qrat[w])
        res = r[3] + r[PER_WHEEL + 3] + mx
        if abs(res) <= tol or it == ROLL_ITER:
            break
        if it > 0 and x != xp:
            s_new = (res - rp) / (x - xp)
            # the moment grows with the right wheel's load (by about 2 b); a secant slope
            # far from it (non-smooth forces, a clamped load) is not trusted
            if 0.25 * (aL + aR) < s_new < 4.0 * (aL + aR):
                slope = s_new
        xp = x
        rp = res
        x = x - res / slope
    return st


@kernel
def rhs(t, x, S, dx, rec):
    """dx = f(t, x); rec[n_wheelsets, PER_WHEELSET]: the wheelsets' contact records.
    Returns the worst contact status. The workspace dw ends with mcode[n_wheelsets], the
    wheelsets' contact model codes (wsp's W_MODEL column), whose dtype picks the compiled
    contact chain: int8 when every wheelset is on Hertz + FASTSIM (or linear), the lean chain
    that holds no grid model; int64 for every model
    (:func:`wrdyn.contact.point_kernels.solve_point_any`)."""
    (body, dof, elem, wsp, vt, tspec, ch, gmode, tabspec, tabhead, tabpts, D, W, dw) = S
    zc0 = D[6][3]        # the centred wheelset's height (the FMU data's constants)
    pose, vel, off, offr, gf, tv, td, tv2, td2, u, ud, geo, pts2, npts, qrat, lm, mcode = dw
    mode, u0, o0, B, ucur, ocur, du = lm
    lmode = mode[0]
    nb = body.shape[0]
    nq = (x.shape[0] - 1) // 2
    V, Vdot = speed_at(vt, t)
    s = x[2 * nq]
    track_at(tspec, ch, s, tv, td)
    k0 = tv[CH_CURV]
    c0 = tv[CH_CANT]
    track_at(tspec, ch, s + FD_S, tv2, td2)
    k0b = tv2[CH_CURV]
    c0b = tv2[CH_CANT]
    # poses, velocities (free coordinates) and track offsets of every body
    for b in range(nb):
        for c in range(5):
            k = dof[b, c]
            pose[b, c] = x[k] if k >= 0 else 0.0
            vel[b, c] = x[nq + k] if k >= 0 else 0.0
            gf[b, c] = 0.0
        X = body[b, B_X]
        _offsets(tspec, ch, s + FD_S, X, k0b, c0b, tv2, td2, offr[b])
        _offsets(tspec, ch, s, X, k0, c0, tv2, td2, off[b])
        for c in range(5):
            offr[b, c] = (offr[b, c] - off[b, c]) * V / FD_S
    # wheelsets: contact geometry first (on the constraint it places the wheelset's roll
    # and height, which the suspension sees)
    nw = wsp.shape[0]
    worst = 0
    for w in range(nw):
        b = int(wsp[w, W_BODY])
        if wsp[w, W_CONTACT] == LINEAR:
            continue
        track_at(tspec, ch, s + body[b, B_X], tv, td)
        dy = pose[b, C_Y] - tv[CH_ALIGN]
        yaw = pose[b, C_YAW] - td[CH_ALIGN]
        elastic = wsp[w, W_ELASTIC] != 0.0
        st = wheelset_geometry(gmode, not elastic, dy, yaw, pose[b, C_Z] - tv[CH_VERT],
                               pose[b, C_ROLL] - tv[CH_CROSS], tv[CH_GAUGE], D, W, tabspec,
                               tabhead, tabpts, pts2[w], npts[w], geo[w], pts2[nw], npts[nw])
        worst = max(worst, st)
        if not elastic:
            g = geo[w]
            vy = vel[b, C_Y] - V * td[CH_ALIGN]
            vyr = vel[b, C_YAW]
            pose[b, C_ROLL] = g[0] + tv[CH_CROSS]
            pose[b, C_Z] = g[1] - zc0 + tv[CH_VERT]
            vel[b, C_ROLL] = g[2] * vy + g[3] * vyr + V * td[CH_CROSS]
            vel[b, C_Z] = g[4] * vy + g[5] * vyr + V * td[CH_VERT]
    # suspension elements
    ne = elem.shape[0]
    for e in range(ne):
        i = int(elem[e, E_I])
        j = int(elem[e, E_J])
        ra = elem[e, E_RA:E_RA + 3]
        rb = elem[e, E_RB:E_RB + 3]
        # absolute pose of the two ends
        _body_end(body, pose, vel, off, offr, i, tv, td)
        _point_disp(tv, ra[0], ra[1], ra[2], u[0])
        _point_disp(td, ra[0], ra[1], ra[2], ud[0])
        for c in range(3):
            u[2, c] = tv[2 + c]
            ud[2, c] = td[2 + c]
        if j >= 0:
            _body_end(body, pose, vel, off, offr, j, tv2, td2)
        else:
            _offsets(tspec, ch, s, elem[e, E_XT], k0, c0, tv, td, tv2)
            _offsets(tspec, ch, s + FD_S, elem[e, E_XT], k0b, c0b, tv, td, td2)
            for c in range(5):
                td2[c] = (td2[c] - tv2[c]) * V / FD_S
        _point_disp(tv2, rb[0], rb[1], rb[2], u[1])
        _point_disp(td2, rb[0], rb[1], rb[2], ud[1])
        for c in range(3):
            f = -(elem[e, E_K + c] * (u[0, c] - u[1, c]) + elem[e, E_C + c] * (ud[0, c] - ud[1, c]))
            m = -(elem[e, E_K + 3 + c] * (u[2, c] - tv2[2 + c])
                  + elem[e, E_C + 3 + c] * (ud[2, c] - td2[2 + c]))
            u[3, c] = f          # force on i
            u[4, c] = m          # rotational moment on i
        F = u[3]
        M = u[4]
        if elem[e, E_P] != 0.0 or elem[e, E_P + 1] != 0.0 or elem[e, E_P + 2] != 0.0:
            _preload_moments(body, pose, off, elem[e, E_P:E_P + 3], i, j, u, gf)
        # on body i: force and moment about its centre
        gf[i, C_Y] += F[1]
        gf[i, C_Z] += F[2]
        gf[i, C_ROLL] += ra[1] * F[2] - ra[2] * F[1] + M[0]
        gf[i, C_PITCH] += ra[2] * F[0] - ra[0] * F[2] + M[1]
        gf[i, C_YAW] += ra[0] * F[1] - ra[1] * F[0] + M[2]
        if j >= 0:
            gf[j, C_Y] -= F[1]
            gf[j, C_Z] -= F[2]
            gf[j, C_ROLL] -= rb[1] * F[2] - rb[2] * F[1] + M[0]
            gf[j, C_PITCH] -= rb[2] * F[0] - rb[0] * F[2] + M[1]
            gf[j, C_YAW] -= rb[0] * F[1] - rb[1] * F[0] + M[2]
    # frame (inertial) forces of the track frames
    for b in range(nb):
        track_at(tspec, ch, s + body[b, B_X], tv, td)
        kb = tv[CH_CURV]
        cb = tv[CH_CANT]
        m = body[b, B_M]
        gf[b, C_Y] += m * (V * V * kb * math.cos(cb) - G_ACC * math.sin(cb))
        # along the canted normal, weight and curving press the body into the track with
        # m (g cos c + V^2 k sin c); the static preload carries m g
        gf[b, C_Z] += m * (G_ACC - G_ACC * math.cos(cb) - V * V * kb * math.sin(cb))
        # Omega = -V k  ->  -Izz Omega' = Izz (V' k + V^2 dk/ds)
        gf[b, C_YAW] += body[b, B_IZZ] * (Vdot * kb + V * V * td[CH_CURV])
        w = int(body[b, B_WS])
        if body[b, B_KIND] == KIND_WHEELSET and w >= 0:
            # the load carried from a body that follows the track (the bogie preset's car
            # body, the suspended wheelset's frame) acts at the design centre line
            gf[b, C_ROLL] += wsp[w, W_PG] * pose[b, C_Y]
    # wheel-rail contact
    for w in range(nw):
        b = int(wsp[w, W_BODY])
        track_at(tspec, ch, s + body[b, B_X], tv, td)
        r0 = wsp[w, W_R0]
        omega = V / r0 + vel[b, C_PITCH]
        hy = wsp[w, W_IYY] * omega
        # the rates against the ground (the contact's yaw rate, the gyroscopic moments): the
        # track frame turns at -V k in yaw and V dc/ds in roll
        vyaw = vel[b, C_YAW] - V * tv[CH_CURV]
        roll_rate = vel[b, C_ROLL] + V * td[CH_CANT]
        dy = pose[b, C_Y] - tv[CH_ALIGN]
        yaw = pose[b, C_YAW] - td[CH_ALIGN]
        vy = vel[b, C_Y] - V * td[CH_ALIGN]
        r = rec[w]
        slot = w * 2 * MAX_POINTS if W[12][13].shape[0] >= (w + 1) * 2 * MAX_POINTS else -1
        vroll = vel[b, C_ROLL] - V * td[CH_CROSS]
        if wsp[w, W_CONTACT] == LINEAR:
            st = linear_contact(dy, yaw, vy, vyaw, V, wsp[w, W_LAM], r0, wsp[w, W_B],
                                wsp[w, W_F11], wsp[w, W_F22], r)
        elif wsp[w, W_ELASTIC] != 0.0:
            vz = vel[b, C_Z] - V * td[CH_VERT]
            st = wheelset_forces(False, pts2[w], npts[w], geo[w], dy, tv[CH_GAUGE], yaw, V, vy, vz, vroll,
                                 vyaw, omega, 0.0, 0.0, mcode[w],
                                 int(wsp[w, W_GAP]), wsp[w, W_MU], D, W, r, slot, qrat[w])
            gf[b, C_Z] += r[2] + r[PER_WHEEL + 2] - wsp[w, W_LOAD]
            gf[b, C_ROLL] += r[3] + r[PER_WHEEL + 3] + vyaw * hy
        else:
            vz = vel[b, C_Z] - V * td[CH_VERT]
            uc = ucur[w]
            uc[U_DY] = dy
            uc[U_YAW] = yaw
            uc[U_VY] = vy
            uc[U_VYAW] = vyaw
            uc[U_OMEGA] = omega
            uc[U_V] = V
            uc[U_Q] = wsp[w, W_LOAD] - gf[b, C_Z]
            uc[U_FY] = gf[b, C_Y]
            uc[U_MX] = gf[b, C_ROLL] + vyaw * hy
            uc[U_GAUGE] = tv[CH_GAUGE]
            if lmode == LM_LINEAR:
                # the step's local model of this wheelset's contact (the imex integrator's
                # stages): o = o0 + B (u - u0), no contact solve
                for k in range(N_O):
                    acc = o0[w, k]
                    for j in range(N_U):
                        acc += B[w, k, j] * (uc[j] - u0[w, j])
                    ocur[w, k] = acc
                gf[b, C_Y] += ocur[w, O_FY]
                gf[b, C_YAW] += ocur[w, O_MZ] - roll_rate * hy
                gf[b, C_PITCH] += ocur[w, O_MY] + wsp[w, W_TORQUE]
                continue
            if lmode == LM_PERTURBED:
                # a difference quotient's evaluation: the inputs moved by du[w]
                for j in range(N_U):
                    uc[j] += du[w, j]
                if du[w, U_DY] != 0.0 or du[w, U_YAW] != 0.0 or du[w, U_GAUGE] != 0.0:
                    wheelset_geometry(gmode, True, uc[U_DY], uc[U_YAW],
                                      pose[b, C_Z] - tv[CH_VERT],
                                      pose[b, C_ROLL] - tv[CH_CROSS], uc[U_GAUGE], D, W, tabspec,
                                      tabhead, tabpts, pts2[w], npts[w], geo[w], pts2[nw],
                                      npts[nw])
                # the constraint's roll and vertical rates (as in the geometry loop above)
                g = geo[w]
                vyr = vel[b, C_YAW] + du[w, U_VYAW]
                vroll = g[2] * uc[U_VY] + g[3] * vyr
                vz = g[4] * uc[U_VY] + g[5] * vyr
            st = _constraint_forces(wsp, w, pts2, npts, geo, uc[U_DY], uc[U_GAUGE], uc[U_YAW],
                                    uc[U_V], uc[U_VY], vz, vroll, uc[U_VYAW], uc[U_OMEGA],
                                    uc[U_Q], uc[U_FY], uc[U_MX], D, W, r, slot, qrat, mcode[w])
            ocur[w, O_FY] = r[1] + r[PER_WHEEL + 1]
            ocur[w, O_MZ] = r[5] + r[PER_WHEEL + 5]
            ocur[w, O_MY] = r[4] + r[PER_WHEEL + 4]
        worst = max(worst, st)
        r[R_DY] = dy
        r[R_YAW] = yaw
        if wsp[w, W_CONTACT] != LINEAR:
            for side in range(2):
                best = _main_point(pts2[w], npts[w], side)
                r[R_SL + side] = pts2[w, side, best, PT_S] if best >= 0 else 0.0
        gf[b, C_Y] += r[1] + r[PER_WHEEL + 1]
        gf[b, C_YAW] += r[5] + r[PER_WHEEL + 5] - roll_rate * hy
        gf[b, C_PITCH] += r[4] + r[PER_WHEEL + 4] + wsp[w, W_TORQUE]
    # accelerations
    for b in range(nb):
        for c in range(5):
            k = dof[b, c]
            if k < 0:
                continue
            if c == C_Y or c == C_Z:
                inertia = body[b, B_M]
            elif c == C_ROLL:
                inertia = body[b, B_IXX]
            elif c == C_PITCH:
                inertia = body[b, B_IYY]
            else:
                inertia = body[b, B_IZZ]
            dx[k] = x[nq + k]
            dx[nq + k] = gf[b, c] / inertia
    dx[2 * nq] = V
    return worst
