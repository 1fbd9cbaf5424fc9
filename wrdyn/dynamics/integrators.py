"""Time integrators compiled with numba, on :func:`wrdyn.dynamics.equations.rhs`.

* :func:`rk4`: the classical fixed-step Runge-Kutta method (4 evaluations per step). The
  default for contact models with a grid (KP, exact, auto): their forces are smooth only to
  the solver's tolerance, which an error-controlled method would chase with small steps.
* :func:`dopri5`: Dormand and Prince's embedded 5(4) pair (Hairer, Norsett and Wanner,
  Solving ODEs I, 1993, II.5) with FSAL and the standard step control
  h_new = h min(5, max(0.2, 0.9 err^-1/5)), err the RMS of e_i / (atol_i + rtol |x_i|).
* :func:`ros2`: the two-stage Rosenbrock method ROS2 (Verwer, Spee, Blom and Hundsdorfer,
  SIAM J. Sci. Comput. 20, 1999), gamma = 1 + 1/sqrt(2), for stiff cases: low speed (the
  creep damping 2 f22 / (m V) grows as 1/V) and elastic contact (stiffness ~1e9 N/m).
  Why this one: it is L-stable, needs no Newton iteration (one linear solve per stage, so
  the non-smooth contact forces cannot make an iteration fail), and it keeps order 2 with
  any approximation of the Jacobian (a W-method), so the Jacobian, by forward differences
  of the compiled right-hand side, is refreshed only every ``jac_every`` steps and after a
  rejected step. Its embedded first-order solution x + h k1 gives the error estimate.

Every integrator records (t, x, contact records) at the start of steps at least ``dt_out``
apart, and watches two events per wheel on the record of each step: wheel lift (the wheel's
vertical force below LIFT of its static share, or no contact) and flange climb (Y/Q above
the Nadal limit, or contact beyond the flange tip). ev[0:6] = time of the first lift and its
wheel (2 w + side), first climb and its wheel, first derailment status and its wheel (-1:
none). With ``stop`` the run ends at the first event.
"""
import math

from ..kernels import inline_kernel, kernel
from ..kernels.status import DERAILED, NO_CONTACT
from ..contact.point_kernels import FZ_FROZEN, FZ_NSOLVE, FZ_OFF, FZ_RECORD, FZ_VALID
from .contact import PER_WHEEL, R_MODEL, R_ROLL, R_SL, R_STATUS, R_Z
from .track import CH_GAUGE
from .equations import (LM_LINEAR, LM_PERTURBED, LM_SOLVE, N_O, N_U, O_MY, O_MZ, U_DY, U_FY,
                        U_GAUGE, U_MX, U_OMEGA, U_Q, U_V, U_VY, U_VYAW, U_YAW, W_B, W_FREE, W_LOAD, W_MU,
                        W_R0, rhs)

LIFT = 0.01
RISE = 5e-3       # m, wheel lift above the rail that counts as flange climb (EN 14363's
                  # wheel-lift limit of the twist test)
ST_DONE, ST_FULL, ST_EVENT, ST_STEP = 0, 1, 2, 3       # integrator outcomes


@kernel
def _events(t, rec, qstat, nadal, ev, last):
    """Update ev from the records at time t; qstat[nw, 2] = (static wheel load [N], half the
    contact distance b [m]); last[nw, 3] the previous Y/Q and time. True on an event."""
    hit = False
    for w in range(rec.shape[0]):
        for side in range(2):
            o = side * PER_WHEEL
            fz = rec[w, o + 2]
            fy = rec[w, o + 1]
            st = rec[w, o + R_STATUS]
            yq = (fy if side == 0 else -fy) / fz if fz > 0.0 else 0.0
            wid = 2 * w + side
            if ev[0] < 0.0 and (st == NO_CONTACT or fz < LIFT * qstat[w, 0]):
                ev[0] = t
                ev[1] = wid
                hit = True
            # a wheel risen RISE above its rail (centred height) is climbing whatever Y/Q is
            rise = rec[w, R_Z] + (qstat[w, 1] if side == 1 else -qstat[w, 1]) * rec[w, R_ROLL]
            if ev[2] < 0.0 and rise > RISE:
                ev[2] = t
                ev[3] = wid
                hit = True
            if ev[2] < 0.0 and yq > nadal:
                # the crossing, linearly between the last record and this one
                y0 = last[w, side]
                ev[2] = t if y0 >= nadal or last[w, 2] < 0 else \
                    last[w, 2] + (t - last[w, 2]) * (nadal - y0) / (yq - y0)
                ev[3] = wid
                hit = True
            if ev[4] < 0.0 and st == DERAILED:
                ev[4] = t
                ev[5] = wid
                hit = True
            last[w, side] = yq
        last[w, 2] = t
    return hit


@kernel
def _store(n, t, x, rec, T, X, R):
    T[n] = t
    for k in range(x.shape[0]):
        X[n, k] = x[k]
    for w in range(rec.shape[0]):
        for k in range(rec.shape[1]):
            R[n, w, k] = rec[w, k]


@inline_kernel
def rk4(t0, t_end, h, x, S, dt_out, T, X, R, rec, wk, ev, qstat, nadal, stop, last):
    """Fixed step h [s] from t0 to t_end; x is advanced in place. Returns (records, outcome)."""
    n = x.shape[0]
    k1, k2, k3, k4, xt = wk[0], wk[1], wk[2], wk[3], wk[4]
    t = t0
    nrec = 0
    t_next = t0
    steps = int(math.ceil((t_end - t0) / h - 1e-9))
    for i in range(steps + 1):
        hh = min(h, t_end - t)
        rhs(t, x, S, k1, rec)
        event = _events(t, rec, qstat, nadal, ev, last)
        if t >= t_next - 1e-12 * max(1.0, abs(t)) or i == steps or (event and stop):
            if nrec >= T.shape[0]:
                return nrec, ST_FULL
            _store(nrec, t, x, rec, T, X, R)
            nrec += 1
            t_next += dt_out
        if (event and stop) or i == steps or hh <= 0.0:
            return nrec, ST_EVENT if (event and stop) else ST_DONE
        for k in range(n):
            xt[k] = x[k] + 0.5 * hh * k1[k]
        rhs(t + 0.5 * hh, xt, S, k2, rec)
        for k in range(n):
            xt[k] = x[k] + 0.5 * hh * k2[k]
        rhs(t + 0.5 * hh, xt, S, k3, rec)
        for k in range(n):
            xt[k] = x[k] + hh * k3[k]
        rhs(t + hh, xt, S, k4, rec)
        for k in range(n):
            x[k] += hh * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]) / 6.0
        t = t0 + (i + 1) * h if i + 1 < steps else t_end
    return nrec, ST_DONE


# Dormand-Prince 5(4) tableau
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, \
    -5103.0 / 18656.0
B1, B3, B4, B5, B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
E1, E3, E4, E5, E6, E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                          22.0 / 525.0, -1.0 / 40.0)


@inline_kernel
def dopri5(t0, t_end, h0, h_max, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wk, ev, qstat,
           nadal, stop, last, max_steps):
    """Adaptive 5(4) from t0 to t_end (first step h0, at most h_max [s]); atol[n] absolute
    tolerances. Returns (records, outcome, accepted steps, rejected steps)."""
    n = x.shape[0]
    k1, k2, k3, k4, k5, k6, k7, xt = wk[0], wk[1], wk[2], wk[3], wk[4], wk[5], wk[6], wk[7]
    t = t0
    h = min(h0, h_max)
    rhs(t, x, S, k1, rec)
    nrec = 0
    t_next = t0
    acc = 0
    rej = 0
    while True:
        event = _events(t, rec, qstat, nadal, ev, last)
        done = t >= t_end - 1e-12 * max(1.0, abs(t_end))
        if t >= t_next - 1e-12 * max(1.0, abs(t)) or done or (event and stop):
            if nrec >= T.shape[0]:
                return nrec, ST_FULL, acc, rej
            _store(nrec, t, x, rec, T, X, R)
            nrec += 1
            t_next = t + dt_out
        if done or (event and stop):
            return nrec, ST_EVENT if (event and stop) else ST_DONE, acc, rej
        if acc + rej >= max_steps:
            return nrec, ST_STEP, acc, rej
        h = min(h, t_end - t, h_max)
        for k in range(n):
            xt[k] = x[k] + h * A21 * k1[k]
        rhs(t + h / 5.0, xt, S, k2, rec2)
        for k in range(n):
            xt[k] = x[k] + h * (A31 * k1[k] + A32 * k2[k])
        rhs(t + 0.3 * h, xt, S, k3, rec2)
        for k in range(n):
            xt[k] = x[k] + h * (A41 * k1[k] + A42 * k2[k] + A43 * k3[k])
        rhs(t + 0.8 * h, xt, S, k4, rec2)
        for k in range(n):
            xt[k] = x[k] + h * (A51 * k1[k] + A52 * k2[k] + A53 * k3[k] + A54 * k4[k])
        rhs(t + 8.0 * h / 9.0, xt, S, k5, rec2)
        for k in range(n):
            xt[k] = x[k] + h * (A61 * k1[k] + A62 * k2[k] + A63 * k3[k] + A64 * k4[k]
                                + A65 * k5[k])
        rhs(t + h, xt, S, k6, rec2)
        for k in range(n):
            xt[k] = x[k] + h * (B1 * k1[k] + B3 * k3[k] + B4 * k4[k] + B5 * k5[k] + B6 * k6[k])
        rhs(t + h, xt, S, k7, rec2)
        err = 0.0
        for k in range(n):
            e = h * (E1 * k1[k] + E3 * k3[k] + E4 * k4[k] + E5 * k5[k] + E6 * k6[k] + E7 * k7[k])
            sc = atol[k] + rtol * max(abs(x[k]), abs(xt[k]))
            err += (e / sc) ** 2
        err = math.sqrt(err / n)
        if not math.isfinite(err):
            err = 1e10
        if err <= 1.0:
            t += h
            for k in range(n):
                x[k] = xt[k]
                k1[k] = k7[k]
            for w in range(rec.shape[0]):
                for k in range(rec.shape[1]):
                    rec[w, k] = rec2[w, k]
            acc += 1
            h *= min(5.0, max(0.2, 0.9 * err ** -0.2)) if err > 0.0 else 5.0
        else:
            rej += 1
            h *= max(0.2, 0.9 * err ** -0.2)
            if h < 1e-12:
                return nrec, ST_STEP, acc, rej
    return nrec, ST_DONE, acc, rej


@kernel
def _stage_lu(Wm, J, gh, piv, n):
    """Wm = I - gh J (gh = gamma h), LU-factored in place (:func:`_lu`); False when singular."""
    for r in range(n):
        for c in range(n):
            Wm[r, c] = -gh * J[r, c]
        Wm[r, r] += 1.0
    return _lu(Wm, piv, n)


@kernel
def _lu(A, piv, n):
    """In-place LU with partial pivoting of A[:n, :n]; False when singular."""
    for c in range(n):
        p = c
        big = abs(A[c, c])
        for r in range(c + 1, n):
            if abs(A[r, c]) > big:
                big = abs(A[r, c])
                p = r
        if big == 0.0:
            return False
        piv[c] = p
        if p != c:
            for k in range(n):
                tmp = A[c, k]
                A[c, k] = A[p, k]
                A[p, k] = tmp
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            A[r, c] = f
            for k in range(c + 1, n):
                A[r, k] -= f * A[c, k]
    return True


@kernel
def _lu_solve(A, piv, b, n):
    for c in range(n):
        p = piv[c]
        if p != c:
            tmp = b[c]
            b[c] = b[p]
            b[p] = tmp
    for r in range(n):
        for k in range(r):
            b[r] -= A[r, k] * b[k]
    for r in range(n - 1, -1, -1):
        for k in range(r + 1, n):
            b[r] -= A[r, k] * b[k]
        b[r] /= A[r, r]


GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


@kernel
def jacobian(t, x, S, f0, J, xt, ft, rec2):
    """J = df/dx by forward differences around (t, x) with f0 = f(t, x)."""
    n = x.shape[0]
    for k in range(n):
        xt[k] = x[k]
    for c in range(n):
        d = 1e-7 * max(abs(x[c]), 1e-3)
        xt[c] = x[c] + d
        rhs(t, xt, S, ft, rec2)
        for r in range(n):
            J[r, c] = (ft[r] - f0[r]) / d
        xt[c] = x[c]


@inline_kernel
def ros2(t0, t_end, h0, h_max, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wk, J, Wm, piv, ev,
         qstat, nadal, stop, last, max_steps, jac_every):
    """Adaptive ROS2 (see the module doc). Returns (records, outcome, accepted, rejected,
    Jacobians)."""
    n = x.shape[0]
    f0, k1, k2, xt, ft = wk[0], wk[1], wk[2], wk[3], wk[4]
    t = t0
    h = min(h0, h_max)
    nrec = 0
    t_next = t0
    acc = 0
    rej = 0
    njac = 0
    since = jac_every
    while True:
        rhs(t, x, S, f0, rec)
        event = _events(t, rec, qstat, nadal, ev, last)
        done = t >= t_end - 1e-12 * max(1.0, abs(t_end))
        if t >= t_next - 1e-12 * max(1.0, abs(t)) or done or (event and stop):
            if nrec >= T.shape[0]:
                return nrec, ST_FULL, acc, rej, njac
            _store(nrec, t, x, rec, T, X, R)
            nrec += 1
            t_next = t + dt_out
        if done or (event and stop):
            return nrec, ST_EVENT if (event and stop) else ST_DONE, acc, rej, njac
        if acc + rej >= max_steps:
            return nrec, ST_STEP, acc, rej, njac
        if since >= jac_every:
            jacobian(t, x, S, f0, J, xt, ft, rec2)
            njac += 1
            since = 0
        while True:
            h = min(h, t_end - t, h_max)
            if not _stage_lu(Wm, J, GAMMA * h, piv, n):
                return nrec, ST_STEP, acc, rej, njac
            for k in range(n):
                k1[k] = f0[k]
            _lu_solve(Wm, piv, k1, n)
            for k in range(n):
                xt[k] = x[k] + h * k1[k]
            rhs(t + h, xt, S, k2, rec2)
            for k in range(n):
                k2[k] -= 2.0 * k1[k]
            _lu_solve(Wm, piv, k2, n)
            err = 0.0
            for k in range(n):
                e = 0.5 * h * (k1[k] + k2[k])
                xn = x[k] + 1.5 * h * k1[k] + 0.5 * h * k2[k]
                sc = atol[k] + rtol * max(abs(x[k]), abs(xn))
                err += (e / sc) ** 2
            err = math.sqrt(err / n)
            if not math.isfinite(err):
                err = 1e10
            if err <= 1.0:
                for k in range(n):
                    x[k] += 1.5 * h * k1[k] + 0.5 * h * k2[k]
                t += h
                acc += 1
                since += 1
                h *= min(3.0, max(0.2, 0.8 * err ** -0.5)) if err > 0.0 else 3.0
                break
            rej += 1
            h *= max(0.2, 0.8 * err ** -0.5)
            if since > 0:
                jacobian(t, x, S, f0, J, xt, ft, rec2)
                njac += 1
                since = 0
            if h < 1e-12 or acc + rej >= max_steps:
                return nrec, ST_STEP, acc, rej, njac
    return nrec, ST_DONE, acc, rej, njac


# The stages: Hairer and Wanner's L-stable 4-stage Rosenbrock method of order 4 with an
# embedded order-3 solution (Solving ODEs II, 1996, IV.7, Table 7.2, gamma = 0.57282, e4 =
# -1.093502252409163), its coefficients generated from their design equations (7.15-7.22;
# tests/test_dynamics_imex.py checks their order conditions). alpha (RW_A), gamma (RW_G below
# the diagonal, RW_GAMMA on it), b, embedded b (RW_E). Why this one: on Wickens' wheelset near its critical
# speed (hunting at 62 rad/s) a 5 ms step damps the oscillation by 0.005 1/s (0.4 % of the
# growth rate there); ROS2 and the order-3 L-stable methods (ROS34PW2, RODAS3) damp 0.04-0.15
# 1/s, which is 3-10 % of it. Its fourth stage is evaluated where its third is (alpha's rows
# equal), so a step takes three evaluations of the local model, the first being the solve.
RW_GAMMA = 0.57282
RW_A = ((0.0, 0.0, 0.0), (1.14564, 0.0, 0.0), (0.5209220954472236, 0.1342947683683663, 0.0),
        (0.5209220954472236, 0.1342947683683663, 0.0))
RW_G = ((0.0, 0.0, 0.0), (-2.342013891319234, 0.0, 0.0),
        (-0.027359803566461338, 0.21380314735850942, 0.0),
        (-0.25909062216448764, -0.19059462272996697, -0.22803686381559007))
RW_B = (0.324535747628317, 0.049084292146666146, 0.0, 0.6263799602250169)
RW_E = (0.029122678834821558, -0.0945141378842402, -0.18736846140061503, 1.2527599204500337)
RW_C = (0.0, 1.14564, 0.6552168638155899, 0.6552168638155899)
RW_EXP = 0.25            # the embedded solution's order + 1 = 4


# imex: counters and state kept in cnt[N_CNT] across calls (a run in chunks keeps its model)
(C_ACC, C_REJ, C_SOLVES, C_MODELS, C_JACS, C_LINREJ, C_STAGES, C_H, C_READY, C_SINCE,
 C_ERRREJ, C_WHY) = range(12)
N_CNT = 12
#: cnt[C_WHY]: why the last step was rejected (the message of a run that cannot continue)
WHY_NONE, WHY_ERROR, WHY_STAGES_NAN, WHY_SOLVE_NAN, WHY_MODEL, WHY_SINGULAR = range(6)
#: cnt[N_CNT:] (when the caller makes it that long): the last TRACE attempted steps, TR_SIZE
#: numbers each (t, h, err, lin, jump, accepted), a ring at attempt number mod TRACE
TRACE, TR_SIZE = 16, 6
#: a contact-point jump [m] on a wheel's profile between two steps that refreshes the local
#: contact model (a new point, flange contact)
JUMP = 1e-3
H_JUMP = 1e-3    # s, the longest step accepted across a change of the contact
JUMP_RATIO = 20.0  # a model error this many times the smooth prediction is a jump
H_FLOOR = 1e-6   # s, the shortest step: accepted on a fresh model whatever its error
H_LIN = 1e-4     # s, the shortest step the local model's error alone leads to on accepted steps


@kernel
def _input_steps(wsp, V, j, w):
    """Forward-difference step of input j of wheelset w's local contact model (equations'
    U_*), small against the inputs' working ranges and within one cell of the geometry table
    for the shift and yaw (0.05 mm x 5 mrad)."""
    if j == U_DY or j == U_YAW or j == U_GAUGE:
        return 2e-5
    if j == U_VY:
        return 1e-4 * V
    if j == U_VYAW:
        return 1e-4 * V / wsp[w, W_B]
    if j == U_OMEGA:
        return 1e-4 * V / wsp[w, W_R0]
    if j == U_Q:
        return 1e-3 * wsp[w, W_LOAD]
    if j == U_FY:
        return 1e-3 * wsp[w, W_LOAD]
    if j == U_MX:
        return 1e-3 * wsp[w, W_LOAD] * wsp[w, W_B]
    return 0.0


@kernel
def _input_scale(wsp, V, j, w):
    """The scale of input j in the secant (Broyden) update's norm: a typical change over a
    step."""
    if j == U_DY or j == U_YAW or j == U_GAUGE:
        return 1e-4
    if j == U_VY:
        return 1e-3 * V
    if j == U_VYAW:
        return 1e-3 * V / wsp[w, W_B]
    if j == U_OMEGA or j == U_V:
        return 1e-3 * V / (wsp[w, W_R0] if j == U_OMEGA else 1.0)
    if j == U_Q or j == U_FY:
        return 1e-2 * wsp[w, W_LOAD]
    return 1e-2 * wsp[w, W_LOAD] * wsp[w, W_B]


@kernel
def _output_scale(wsp, w, k):
    """mu Q of the wheelset (axle load), times the half contact distance for the yaw moment
    and the rolling radius for the pitch moment [N, N m]."""
    f = max(wsp[w, W_MU], 0.05) * wsp[w, W_LOAD]
    if k == O_MZ:
        return f * wsp[w, W_B]
    if k == O_MY:
        return f * wsp[w, W_R0]
    return f


@kernel
def local_model(t, x, S, f0, rec2):
    """Fill each wheelset's local contact model B = do/du (equations' lm) at (t, x) by forward
    differences of the contact solve, one input at a time for every wheelset at once (a
    wheelset's inputs do not depend on another's); u0, o0 must hold the solve at (t, x).
    The speed's column is left to the secant updates; the spin's is filled only for free
    axles, the gauge's only on a track with a gauge irregularity. Returns the number of solves."""
    lm = S[13][15]
    mode, u0, o0, B, ucur, ocur, du = lm
    wsp = S[3]
    nw = wsp.shape[0]
    free = False
    for w in range(nw):
        if wsp[w, W_FREE] != 0.0:
            free = True
    ch = S[6]
    gauge = False
    for k in range(ch.shape[1]):
        if ch[CH_GAUGE, k] != 0.0:
            gauge = True
            break
    solves = 0
    # the grid models (KP, exact, auto) are differenced on frozen grids: a base solve records
    # each point's grids, switch choice, load path and exact solution, and the perturbed
    # solves reuse them, so that the quotients are the slopes of one smooth function and not
    # the jumps of grids resized between two positions (wrdyn.contact.point_kernels,
    # "Frozen grids"); Hertz + FASTSIM has no records (no grid to freeze)
    frozen = _set_freeze(S, FZ_RECORD)
    if frozen:
        for w in range(nw):
            for i in range(N_U):
                du[w, i] = 0.0
        mode[0] = LM_PERTURBED
        rhs(t, x, S, f0, rec2)
        mode[0] = LM_SOLVE
        solves += 1
        for w in range(nw):
            for k in range(N_O):
                du[w, N_U + k] = ocur[w, k]
        _set_freeze(S, FZ_FROZEN)
    for j in range(N_U):
        if j == U_V or (j == U_OMEGA and not free) or (j == U_GAUGE and not gauge):
            for w in range(nw):
                for k in range(N_O):
                    B[w, k, j] = 0.0
            continue
        for w in range(nw):
            for i in range(N_U):
                du[w, i] = 0.0
            du[w, j] = _input_steps(wsp, u0[w, U_V], j, w)
        mode[0] = LM_PERTURBED
        rhs(t, x, S, f0, rec2)
        mode[0] = LM_SOLVE
        solves += 1
        for w in range(nw):
            for k in range(N_O):
                base = du[w, N_U + k] if frozen else o0[w, k]
                B[w, k, j] = (ocur[w, k] - base) / du[w, j]
            du[w, j] = 0.0
    if frozen:
        _set_freeze(S, FZ_OFF)
    return solves


@kernel
def _set_freeze(S, fzm):
    """Set the contact workspace's freeze mode (FZ_RECORD clears the records first); False
    (nothing set) when the workspace has no frozen-grid records."""
    ws = S[12][12]
    if ws[16].shape[0] == 0:
        return False
    if fzm == FZ_RECORD:
        for k in range(ws[16].shape[0]):
            ws[16][k, FZ_VALID] = 0.0
            ws[16][k, FZ_NSOLVE] = 0.0
    ws[15][3] = fzm
    return True


@kernel
def _keep_point(S, f0, rec):
    """u0, o0 = the solve just made (ucur, ocur)."""
    mode, u0, o0, B, ucur, ocur, du = S[13][15]
    for w in range(u0.shape[0]):
        for j in range(N_U):
            u0[w, j] = ucur[w, j]
        for k in range(N_O):
            o0[w, k] = ocur[w, k]


@kernel
def _mismatch(S):
    """The local model's error at the solve just made, max over wheelsets and outputs of
    |o - (o0 + B (u - u0))| / (mu Q scale); and the secant update of B (Broyden's good
    update in the scaled norm of _input_scale), applied by _secant."""
    mode, u0, o0, B, ucur, ocur, du = S[13][15]
    wsp = S[3]
    worst = 0.0
    for w in range(u0.shape[0]):
        for k in range(N_O):
            pred = o0[w, k]
            for j in range(N_U):
                pred += B[w, k, j] * (ucur[w, j] - u0[w, j])
            e = abs(ocur[w, k] - pred) / _output_scale(wsp, w, k)
            worst = max(worst, e)
    return worst


@kernel
def _secant(S):
    mode, u0, o0, B, ucur, ocur, du = S[13][15]
    wsp = S[3]
    for w in range(u0.shape[0]):
        V = u0[w, U_V]
        nn = 0.0
        for j in range(N_U):
            sc = _input_scale(wsp, V, j, w)
            nn += ((ucur[w, j] - u0[w, j]) / sc) ** 2
        if nn <= 1e-30:
            continue
        for k in range(N_O):
            r = ocur[w, k] - o0[w, k]
            for j in range(N_U):
                r -= B[w, k, j] * (ucur[w, j] - u0[w, j])
            for j in range(N_U):
                sc = _input_scale(wsp, V, j, w)
                B[w, k, j] += r * (ucur[w, j] - u0[w, j]) / (sc * sc * nn)


@kernel
def _contact_changed(rec, rec2, npts, saved):
    """How the contact differs between the two records: 2 when a wheel's model (auto's
    switch) or its main contact point (a jump beyond JUMP on the profile: flange contact)
    changed, 1 when only its number of contact points did (npts against saved[2 w + side]),
    0 when neither."""
    change = 0
    for w in range(rec.shape[0]):
        for side in range(2):
            o = side * PER_WHEEL
            if rec[w, o + R_MODEL] != rec2[w, o + R_MODEL]:
                return 2
            if npts[w, side] != saved[2 * w + side] or \
                    abs(rec[w, R_SL + side] - rec2[w, R_SL + side]) > JUMP:
                change = 1
    return change


@kernel
def _save_points(npts, nw, saved):
    for w in range(nw):
        for side in range(2):
            saved[2 * w + side] = npts[w, side]


@inline_kernel
def imex(t0, t_end, h0, h_max, rtol, atol, ftol, x, S, dt_out, T, X, R, rec, rec2, wk, J, Wm,
         piv, ev, qstat, nadal, stop, last, max_steps, jac_every, cnt):
    """One contact solve per step (see the module doc): returns (records, outcome); the
    counters and the step size in cnt."""
    n = x.shape[0]
    f0, xt, ft, xn, fn, saved = wk[0], wk[1], wk[2], wk[3], wk[4], wk[5]
    ks = wk[6:10]            # the four stages
    mode = S[13][15][0]
    npts = S[13][13]
    nw = rec.shape[0]
    t = t0
    h = min(cnt[C_H] if cnt[C_H] > 0.0 else h0, h_max)
    nrec = 0
    t_next = t0
    mode[0] = LM_SOLVE
    rhs(t, x, S, f0, rec)
    cnt[C_SOLVES] += 1
    _keep_point(S, f0, rec)
    _save_points(npts, nw, saved)
    if cnt[C_READY] == 0.0:
        cnt[C_SOLVES] += local_model(t, x, S, ft, rec2)
        cnt[C_MODELS] += 1
        cnt[C_SINCE] = jac_every
        cnt[C_READY] = 1.0
    fresh = True
    lin_acc = 0.0
    h_acc = 0.0
    jumps = 0
    while True:
        event = _events(t, rec, qstat, nadal, ev, last)
        done = t >= t_end - 1e-12 * max(1.0, abs(t_end))
        if t >= t_next - 1e-12 * max(1.0, abs(t)) or done or (event and stop):
            if nrec >= T.shape[0]:
                cnt[C_H] = h
                return nrec, ST_FULL
            _store(nrec, t, x, rec, T, X, R)
            nrec += 1
            t_next = t + dt_out
        if done or (event and stop):
            cnt[C_H] = h
            return nrec, ST_EVENT if (event and stop) else ST_DONE
        if cnt[C_ACC] + cnt[C_REJ] >= max_steps:
            return nrec, ST_STEP
        if cnt[C_SINCE] >= jac_every:
            mode[0] = LM_LINEAR
            jacobian(t, x, S, f0, J, xt, ft, rec2)
            mode[0] = LM_SOLVE
            cnt[C_STAGES] += n
            cnt[C_JACS] += 1
            cnt[C_SINCE] = 0
        lin_last = -1.0
        h_last = h
        while True:
            h = min(h, t_end - t, h_max)
            if not _stage_lu(Wm, J, RW_GAMMA * h, piv, n):
                cnt[C_WHY] = WHY_SINGULAR
                return nrec, ST_STEP
            # the Rosenbrock stages on the local model: stage 1 the solve at (t, x), the others
            # the model; k_i = W^-1 (h f(x + sum_j A_ij k_j) + h J sum_j G_ij k_j),
            # W = I - h gamma J; stage 4's f is stage 3's (kept in fn)
            for i in range(4):
                if i == 0:
                    for k in range(n):
                        ft[k] = f0[k]
                elif i == 3:
                    for k in range(n):
                        ft[k] = fn[k]
                else:
                    for k in range(n):
                        acc = x[k]
                        for j in range(i):
                            acc += RW_A[i][j] * ks[j, k]
                        xt[k] = acc
                    mode[0] = LM_LINEAR
                    rhs(t + RW_C[i] * h, xt, S, ft, rec2)
                    mode[0] = LM_SOLVE
                    cnt[C_STAGES] += 1
                    if i == 2:
                        for k in range(n):
                            fn[k] = ft[k]
                if i > 0:
                    # xt = sum_j G_ij k_j, then ft += J xt
                    for k in range(n):
                        acc = 0.0
                        for j in range(i):
                            acc += RW_G[i][j] * ks[j, k]
                        xt[k] = acc
                    for r in range(n):
                        acc = 0.0
                        for c in range(n):
                            acc += J[r, c] * xt[c]
                        ft[r] += acc
                for k in range(n):
                    ks[i, k] = h * ft[k]
                _lu_solve(Wm, piv, ks[i], n)
            err = 0.0
            for k in range(n):
                e = 0.0
                xv = x[k]
                for j in range(4):
                    xv += RW_B[j] * ks[j, k]
                    e += (RW_B[j] - RW_E[j]) * ks[j, k]
                xn[k] = xv
                sc = atol[k] + rtol * max(abs(x[k]), abs(xv))
                err += (e / sc) ** 2
            err = math.sqrt(err / n)
            bad = False
            if not math.isfinite(err):
                err = 1e10
                cnt[C_WHY] = WHY_STAGES_NAN
            lin = 0.0
            if err <= 1.0:
                # the one contact solve of the step, at its end: it checks the local model
                # and is the next step's first stage
                rhs(t + h, xn, S, fn, rec2)
                cnt[C_SOLVES] += 1
                lin = _mismatch(S) / ftol
                for k in range(n):
                    if not math.isfinite(fn[k]):
                        bad = True
                if bad or not math.isfinite(lin):
                    # a solve that is not finite is no jump to step across: shorter steps
                    lin = 1e10
                    bad = True
                    cnt[C_WHY] = WHY_SOLVE_NAN
            change = 0
            jump = False
            if err <= 1.0 and not bad:
                change = _contact_changed(rec, rec2, npts, saved)
                # a model error that does not shrink with the step is a jump of the forces
                # (the geometry table's nearest-node cells, a point appearing)
                # a model error far above what the last step's predicts (errors of a smooth
                # model grow as h^2), or one that does not shrink with the step, is a jump
                # of the forces (the geometry table's nearest-node cells, a point appearing)
                pred = lin_acc * (h / h_acc) ** 2 if h_acc > 0.0 else 1.0
                jump = change > 0 or (lin > 1.0 and lin > JUMP_RATIO * max(pred, 0.05)) or \
                    (lin > 1.0 and lin_last > 1.0 and lin > 0.7 * lin_last and h < 0.5 * h_last)
                lin_last = lin
                h_last = h
            # a step across a jump of the forces is accepted once it is short (H_JUMP): the
            # creep damping forgets the jump's timing error within milliseconds
            accept = err <= 1.0 and not bad and (lin <= 1.0 or (jump and h <= H_JUMP)
                                                 or (fresh and h <= H_FLOOR))
            worst = max(err, lin)
            if cnt.shape[0] >= N_CNT + TRACE * TR_SIZE:
                o = N_CNT + TR_SIZE * (int(cnt[C_ACC] + cnt[C_REJ]) % TRACE)
                cnt[o] = t
                cnt[o + 1] = h
                cnt[o + 2] = err
                cnt[o + 3] = lin
                cnt[o + 4] = 1.0 if jump else 0.0
                cnt[o + 5] = 1.0 if accept else 0.0
            if accept:
                if lin <= 1.0:
                    _secant(S)
                    lin_acc = lin
                    h_acc = h
                    jumps = 0
                else:
                    jumps += 1
                for k in range(n):
                    x[k] = xn[k]
                    f0[k] = fn[k]
                for w in range(rec.shape[0]):
                    for k in range(rec.shape[1]):
                        rec[w, k] = rec2[w, k]
                _keep_point(S, f0, rec)
                _save_points(npts, nw, saved)
                t += h
                cnt[C_ACC] += 1
                cnt[C_SINCE] += 1
                fresh = False
                # a model that misses twice in a row is stale, not crossing jumps
                if change == 2 or jumps >= 2:
                    jumps = 0
                    cnt[C_SOLVES] += local_model(t, x, S, ft, rec2)
                    cnt[C_MODELS] += 1
                    fresh = True
                g = min(3.0, max(0.2, 0.8 * max(err, min(lin, 1.0)) ** -RW_EXP)) \
                    if worst > 0.0 else 3.0
                # the model error alone shrinks an accepted step no further than H_LIN: a
                # model error that does not fall with the step (a solve not reproducible to
                # contact_tol, seen with the exact solver) would take h to 0 step by step
                if g < 1.0 and lin > err:
                    h = max(h * g, min(h, H_LIN))
                else:
                    h *= g
                break
            cnt[C_REJ] += 1
            if err > 1.0:
                cnt[C_ERRREJ] += 1
                if err < 1e10:
                    cnt[C_WHY] = WHY_ERROR
            elif not bad:
                cnt[C_WHY] = WHY_MODEL
            if jump:
                h = min(0.5 * h, H_JUMP)
            else:
                h *= max(0.2, 0.8 * worst ** -RW_EXP)
            if lin > 1.0 and not jump and not bad:
                cnt[C_LINREJ] += 1
                # the model at (t, x) is refreshed (its solve is still in u0, o0)
                if not fresh:
                    cnt[C_SOLVES] += local_model(t, x, S, ft, rec2)
                    cnt[C_MODELS] += 1
                    fresh = True
            if h < 1e-12 or cnt[C_ACC] + cnt[C_REJ] >= max_steps:
                return nrec, ST_STEP
    return nrec, ST_DONE
