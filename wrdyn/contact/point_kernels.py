"""njit kernel: one geometry contact point through the chosen (or switched) contact model.

:func:`solve_point` takes a contact record of :mod:`wrdyn.geometry.kernels` (right-side form)
and the wheelset pose, and

1. estimates the patch from Hertz (the point's A, B and the load or penetration);
2. samples the lateral gap line through the point (grown until the full-approach interval
   fits) and evaluates the nonellipticity measure (:mod:`switch.kernels`);
3. picks the model (``model`` 1-3, or 0 = auto: by the measure and the thresholds, with a
   blend of two neighbours inside a band);
4. Hertz + FASTSIM runs on the point's elliptic gap (A, B); KP and the exact solver run on a
   gap grid of the requested kind (0 elliptic, 1 nonelliptic, 2 asymmetric) that covers the
   full-approach interval of the line with a margin, centred on it, and is grown (same
   spacing, 1.5x the cells) while the patch touches its edge. Under auto with the asymmetric
   gap, KP runs on the nonelliptic gap (seed section 3.3.1; out[PO_KIND] the gap used).

Outputs: grids of the dominant model in ``grids`` rows (X, Y, P, TX, TY, SX, SY, STICK; each
viewed as [nx, ny], nx, ny in out), and out[PO_SIZE] (see the PO_* names).
Resolution: ``resn`` = (KP cells per side, exact cells per side) when dx = 0, FASTSIM's
elements per strip and strips (FASTSIM_N when resn has two entries), the exact tier's scheme
(SCHEME_* flags; 0 CONTACT's on the box), and, for callers that serve every model with one
resn (the dynamics, the FMU), the exact cells and scheme that auto's exact tier takes.

Frozen grids (for derivatives by differences): the grid models' grid (bounds, spacing, cell
count) follows the patch estimate of each position, so two positions a tiny step apart can
see grids a cell apart, and their difference quotient measures the jump, not the slope.
The workspace's ws[15][3] is the freeze mode: FZ_OFF (0, the default) solves as above;
FZ_RECORD (1) solves as above and keeps, per contact point (its slot ws[15][1], as the
warm-start stores count points: set the wheel's first slot in ws[15][0]), a record
ws[16][slot] of what the solve chose: the switch's models and weight, the measure, each grid
model's grid (nx, ny, dx, dy, y offset) and KP's eps, and the wheel's load path (the number
of solves of :func:`wrdyn.contact.wheel_kernels.solve_side` and whether it ended scaled);
the exact solution goes to the point's warm-start store (when there is one) without being
loaded. FZ_FROZEN (2) reuses the record of the same point: the same models and weight, the
same grids (no growth), KP's eps, the same load path, and the exact solver starts from the
recorded solution; a point without a valid record, or one that moved more than FZ_DRIFT
along the wheel profile since (another point), is solved as under FZ_OFF. So the frozen
evaluations near the recorded one are one smooth function of the inputs (the derivative
of the FMU, :mod:`wrdyn.fmu`; the dynamics' creep Jacobians can use it too). ws[15][4]:
the parts frozen, a sum of FZ_GRID_PART (models and grids), FZ_EPS_PART, FZ_WARM_PART,
FZ_LOAD_PART (FZ_ALL: all). No allocation: the records live in the workspace
(:func:`wrdyn.contact.point.point_workspace` ``freeze_slots``).
"""
import math

from numba import types
from numba.extending import overload

from ..kernels import OVERLOAD_OPTIONS, inline_kernel, kernel
from ..kernels.status import BAD_INPUT, EDGE, GRID_TOO_LARGE, NO_CONTACT, NOT_CONVERGED, OK
from ..geometry.gap_kernels import gap_grid, strip_gap
from ..geometry.kernels import PT_A, PT_B, PT_GAP, PT_NZ, PT_S
from .exact.kernel import (EX_AREA, EX_EDGE, EX_FN, EX_FX, EX_FY, EX_MZ, EX_PEN, EX_PMAX,
                           exact_solve)
from .exact.steady_rolling import SPIN_SHIFT
from .tangential.kernels import ellipse_any as tangential_ellipse, for_model
from .hertz.kernels import HZ_AX, HZ_BY, HZ_P0, HZ_PEN, hertz
from .kalker_coefficients import kalker_cij
from .kp.kernels import R_ROWS, W_ROWS, kp
from .switch.kernels import EXACT, HERTZ_FASTSIM, KP, NE_OK, NE_VALUE, NE_YL, NE_YR, \
    NE_AMIN, NE_SIZE, nonellipticity, select

(PO_FN, PO_FX, PO_FY, PO_MZ, PO_PEN, PO_AREA, PO_PMAX, PO_MODEL, PO_PARTNER, PO_WEIGHT,
 PO_NE, PO_ASYM, PO_WIDTH, PO_CURV, PO_STATUS, PO_NX, PO_NY, PO_DX, PO_DY, PO_YOFF,
 PO_GROWN, PO_KIND) = range(22)
PO_SIZE = 22
NLINE = 33              # samples of the lateral gap line
FASTSIM_N = 20          # FASTSIM elements per strip and strips
NGRID = 8               # grid rows: X, Y, P, TX, TY, SX, SY, STICK
MAX_GROW = 3
EXACT_TOL = (1e-9, 1e-6)
# frozen grids (module doc): modes in ws[15][3], parts in ws[15][4], records ws[16][slot]
FZ_OFF, FZ_RECORD, FZ_FROZEN = 0.0, 1.0, 2.0
FZ_GRID_PART, FZ_EPS_PART, FZ_WARM_PART, FZ_LOAD_PART = 1, 2, 4, 8
FZ_ALL = 15
(FZ_VALID, FZ_M1, FZ_M2, FZ_W, FZ_S, FZ_NE) = range(6)      # FZ_NE..+3: measure and parts
FZ_G1 = 9                   # m1's grid: nx, ny, dx, dy, y offset, KP's eps (FZ_GRID values)
FZ_G2 = 15                  # m2's
FZ_GRID = 6
FZ_NSOLVE, FZ_SCALED = 21, 22       # the wheel's load path (in its first point's record)
FZ_SIZE = 23
FZ_DRIFT = 1e-3             # m along the wheel profile: farther, the record is another point's


@kernel
def _start(pt, model, force_mode, load, gap0, e_star, hz, out):
    """out cleared; a point without curvatures is BAD_INPUT, one not pressed NO_CONTACT (both
    in out[PO_STATUS]; returns 0); else hz filled, returns the estimated normal force [N]."""
    for k in range(PO_SIZE):
        out[k] = 0.0
    A = pt[PT_A]
    B = pt[PT_B]
    if not (A > 0.0 and B > 0.0):
        out[PO_STATUS] = BAD_INPUT
        return 0.0
    fn_est = _hertz_estimate(A, B, force_mode, load, gap0, e_star, hz)
    if fn_est <= 0.0:
        out[PO_STATUS] = NO_CONTACT
        out[PO_PEN] = load
        out[PO_MODEL] = max(model, 1)
    return fn_est


@kernel
def _first_result(res, m1, out):
    """out from the dominant model's result res (:func:`_run`)."""
    for k in range(7):
        out[k] = res[k]
    out[PO_MODEL] = m1
    out[PO_NX] = res[8]
    out[PO_NY] = res[9]
    out[PO_GROWN] = res[10]
    out[PO_DX] = res[11]
    out[PO_DY] = res[12]
    out[PO_YOFF] = res[13]


@kernel
def _final_status(st, out):
    """The point's status: a failure or no contact is also written to out[PO_STATUS]."""
    if (st == NOT_CONVERGED or st == EDGE or st == BAD_INPUT or st == NO_CONTACT
            or st == GRID_TOO_LARGE):
        out[PO_STATUS] = st
    return st


@kernel
def _hertz_estimate(A, B, force_mode, load, gap0, e_star, hz):
    """Hertz on the point's curvatures: hz filled; returns the normal force (0: no contact)."""
    if force_mode:
        hertz(A, B, load, e_star, hz)
        return load
    pen = load - gap0
    if pen <= 0.0:
        return 0.0
    hertz(A, B, 1.0, e_star, hz)
    n = (pen / hz[HZ_PEN]) ** 1.5
    hertz(A, B, n, e_star, hz)
    return n


@kernel
def _line(pt, roll, wbp, wc, rbp, rc, r0, half, line, t3):
    for j in range(NLINE):
        y = (j - NLINE // 2) * half / (NLINE // 2)
        f, a = strip_gap(pt, roll, wbp, wc, rbp, rc, r0, y, t3)
        line[0, j] = y
        line[1, j] = f
        line[2, j] = a


@kernel
def _grid_views(grids, nx, ny, off=0):
    """The NGRID output grids as [nx, ny] views of their rows (from column off)."""
    m = nx * ny
    e = off + m
    return (grids[0][off:e].reshape((nx, ny)), grids[1][off:e].reshape((nx, ny)),
            grids[2][off:e].reshape((nx, ny)), grids[3][off:e].reshape((nx, ny)),
            grids[4][off:e].reshape((nx, ny)), grids[5][off:e].reshape((nx, ny)),
            grids[6][off:e].reshape((nx, ny)), grids[7][off:e].reshape((nx, ny)))


@inline_kernel
def _run_fastsim(pt, fn, force_mode, load, gap0, xi, eta, phi, mu, e_star, G, nu, tab_g,
                 tab_v, tang, hz, sc, grids, res, n):
    """Hertz + FASTSIM (or the tangential model of tang; n elements per strip and n strips)
    on the point's elliptic gap; res = Fn, Fx, Fy, Mz, pen, area, pmax, edge, nx, ny."""
    X, Y, P, PX, PY, SX, SY, ST = _grid_views(grids, n, n)
    a = hz[HZ_AX]
    b = hz[HZ_BY]
    c3 = sc[0:3]
    kalker_cij(a / b, nu, tab_g, tab_v, c3)
    tangential_ellipse(tang, a, b, fn, mu, G, nu, c3[0], c3[1], c3[2], xi, eta, phi,
                       X, Y, P, PX, PY, SX, SY, ST, sc[3:6], sc[6:10])
    res[0] = fn
    res[1] = sc[3]
    res[2] = sc[4]
    res[3] = sc[5]
    res[4] = hz[HZ_PEN] + gap0
    res[5] = math.pi * a * b
    res[6] = hz[HZ_P0]
    res[7] = 0.0
    res[8] = n
    res[9] = n
    return OK


WARM_SPACING = 0.1      # a stored solution starts the exact solver on a grid of the same shape
                        # whose spacings differ by at most this fraction (an initial guess only)


@kernel
def _warm_load(ws, nx, ny, dx, dy, P, PX, PY):
    """Copy the point's stored exact solution into P, PX, PY when its grid matches; True then."""
    slot = int(ws[15][1])
    store = ws[13]
    if slot < 0 or slot >= store.shape[0] or nx * ny > store.shape[2]:
        return False
    meta = ws[14][slot]
    if not (meta[4] == 1.0 and meta[0] == nx and meta[1] == ny
            and abs(meta[2] - dx) <= WARM_SPACING * dx and abs(meta[3] - dy) <= WARM_SPACING * dy):
        return False
    k = 0
    for i in range(nx):
        for j in range(ny):
            P[i, j] = store[slot, 0, k]
            PX[i, j] = store[slot, 1, k]
            PY[i, j] = store[slot, 2, k]
            k += 1
    return True


@kernel
def _warm_store(ws, nx, ny, dx, dy, P, PX, PY):
    slot = int(ws[15][1])
    store = ws[13]
    if slot < 0 or slot >= store.shape[0] or nx * ny > store.shape[2]:
        return
    k = 0
    for i in range(nx):
        for j in range(ny):
            store[slot, 0, k] = P[i, j]
            store[slot, 1, k] = PX[i, j]
            store[slot, 2, k] = PY[i, j]
            k += 1
    meta = ws[14][slot]
    meta[0] = nx
    meta[1] = ny
    meta[2] = dx
    meta[3] = dy
    meta[4] = 1.0


@kernel
def _run_grid(model, kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star, G, nu,
              tab_g, tab_v, tang, nx, ny, dx, dy, y_off, eps, ws, grids, res, aux=False,
              off=0, order=1, prestart=False):
    """KP (model 2; eps its patch parameter, <= 0 Hertz-consistent) or exact (model 3) on a
    gap grid of the given kind; res as _run_fastsim. The exact solver's warm start: loaded
    unless recording (module doc, "Frozen grids"), stored unless frozen. aux: an auxiliary
    exact solve (the fitting pre-pass, Richardson's coarse member): cold, not stored, its
    grids from column off of the grid rows. order: the exact solver's slip difference;
    prestart: P holds a starting pressure (tractions zero) for when no stored solution
    fits (:func:`_prestart`)."""
    dy_s, yaw_s, roll_s, zc = pose[0], pose[1], pose[2], pose[3]
    wbp, wc, rbp, rc, r0, eta0 = prof
    m = nx * ny
    X, Y, P, PX, PY, SX, SY, ST = _grid_views(grids, nx, ny, off)
    gap = ws[1][:m].reshape((nx, ny))
    gap_grid(kind, pt, dy_s, yaw_s, roll_s, zc, wbp, wc, rbp, rc, r0, eta0, nx, ny, dx, dy,
             y_off, gap, ws[2])
    for i in range(nx):
        for j in range(ny):
            X[i, j] = (i - (nx - 1) * 0.5) * dx
            Y[i, j] = (j - (ny - 1) * 0.5) * dy + y_off
    fn = load if force_mode else 0.0
    pen = 0.0 if force_mode else load
    # the grid is centred y_off from the point along y_L; the models take the rigid slip
    # (xi - phi y, eta + phi x) about the grid's centre, so the creepage moves there too
    xi = xi - phi * y_off
    if model == KP:
        o = ws[7]
        st = kp(gap, dx, dy, e_star, G, nu, fn, pen, eps, mu, xi, eta, phi, tab_g, tab_v, tang,
                P, PX, PY, SX, SY, ST, ws[3][:nx], ws[4][:W_ROWS * ny].reshape((W_ROWS, ny)),
                ws[5][:R_ROWS * ny].reshape((R_ROWS, ny)), ws[6], o)
        for k in range(7):
            res[k] = o[k]
        res[7] = 1.0 if st == EDGE else 0.0
        if st == EDGE:
            st = OK
    else:
        o = ws[9]
        fzm = ws[15][3]
        warm = False
        if aux:
            pass
        elif fzm == FZ_OFF or (fzm == FZ_FROZEN and (int(ws[15][4]) & FZ_WARM_PART) != 0):
            warm = _warm_load(ws, nx, ny, dx, dy, P, PX, PY)
        if prestart and not warm:
            warm = True             # the pressure in P, no tractions: exact_solve's note
        st = exact_solve(gap, dx, dy, G, nu, force_mode, fn if force_mode else pen, xi, eta,
                         phi, mu, EXACT_TOL[0], EXACT_TOL[1], 500, 500, warm, SPIN_SHIFT, ws[8], P,
                         PX, PY, SX, SY, ST, o, order)
        if st == OK and fzm != FZ_FROZEN and not aux:
            _warm_store(ws, nx, ny, dx, dy, P, PX, PY)
        res[0] = o[EX_FN]
        res[1] = o[EX_FX]
        res[2] = o[EX_FY]
        res[3] = o[EX_MZ]
        res[4] = o[EX_PEN]
        res[5] = o[EX_AREA]
        res[6] = o[EX_PMAX]
        res[7] = o[EX_EDGE]
    # Mz about the contact point (the grid is centred y_off from it)
    res[3] -= y_off * res[1]
    res[8] = nx
    res[9] = ny
    return st


@inline_kernel
def _run_hertz(pt, fn_est, force_mode, load, gap0, xi, eta, phi, mu, e_star, G, nu, tab_g,
               tab_v, tang, hz, resn, ws, grids, res):
    """Hertz + FASTSIM at resn[2] (default FASTSIM_N) elements per strip and strips."""
    nfs = resn[2] if resn.shape[0] > 2 else FASTSIM_N
    st = _run_fastsim(pt, fn_est, force_mode, load, gap0, xi, eta, phi, mu, e_star, G,
                      nu, tab_g, tab_v, tang, hz, ws[12], grids, res, nfs)
    res[10] = 0
    res[11] = 0.0
    res[12] = 0.0
    res[13] = 0.0
    return st


# the exact tier's discretisation (resn[3], a sum of flags; module doc): 0 CONTACT's on the
# estimated box; FITTED the grid fitted to the contact set; RICHARDSON the tangential forces
# extrapolated over a coarser grid; SECOND the second-order slip difference (steady_rolling)
SCHEME_FITTED, SCHEME_RICHARDSON, SCHEME_SECOND = 1, 2, 4
FIT_CELLS = 12          # cells per side of the normal pre-pass that fits the exact grid
RICH_RATIO = 1.5        # Richardson's coarse member: this many times the fine spacing


@kernel
def _prepass_grid(box, grids):
    """The fitting pre-pass's grid on the estimated box (y_l, y_r, half-length): (nx, ny, dx,
    dy, y offset, column of the grid rows where its grids start: their end)."""
    n = FIT_CELLS
    return (n + 1, n + 1, 2.0 * box[2] / n, (box[1] - box[0]) / n, 0.5 * (box[0] + box[1]),
            grids.shape[1] - (n + 1) * (n + 1))


@kernel
def _fit_box(kind, pt, pose, prof, force_mode, load, mu, e_star, G, nu, tab_g, tab_v, tang,
             box, ws, grids, res):
    """The contact-fitted box (y_l, y_r, half-length) [m] of the exact grid: the normal
    problem alone on the estimated box at FIT_CELLS cells per side, its contact set's extent
    plus one of its cells on each side (the edge of the discrete set is within a cell of the
    true one). Returns (ok, y_l, y_r, half-length); not ok (the estimated box then stays):
    no contact, not converged, or the set touches the box's edge. The pre-pass's pressure
    stays at the end of the grid rows (:func:`_prestart`)."""
    yl, yr, hl = box[0], box[1], box[2]
    nx, ny, dx, dy, y_off, off = _prepass_grid(box, grids)    # off: kept for _prestart
    st = _run_grid(EXACT, kind, pt, pose, prof, force_mode, load, 0.0, 0.0, 0.0, mu, e_star,
                   G, nu, tab_g, tab_v, tang, nx, ny, dx, dy, y_off, -1.0, ws, grids, res, True,
                   off)
    if st != OK or res[7] != 0.0:
        return False, yl, yr, hl
    P = grids[2][off:off + nx * ny].reshape((nx, ny))
    imin, imax, jmin, jmax = nx, -1, ny, -1
    for i in range(nx):
        for j in range(ny):
            if P[i, j] > 0.0:
                imin = min(imin, i)
                imax = max(imax, i)
                jmin = min(jmin, j)
                jmax = max(jmax, j)
    if imax < 0:
        return False, yl, yr, hl
    c = (nx - 1) * 0.5
    hl_f = max(abs((imin - c) * dx), abs((imax - c) * dx)) + dx
    yl_f = y_off + (jmin - c) * dy - dy
    yr_f = y_off + (jmax - c) * dy + dy
    return True, yl_f, yr_f, hl_f


@kernel
def _prestart(box, grids, nx, ny, dx, dy, y_off):
    """The main grid's starting pressure (P of the grid rows, tractions zero) interpolated
    (bilinear) from the fitting pre-pass on the estimated box (:func:`_fit_box`); False when
    the main grid would overlap the pre-pass's rows."""
    nxc, nyc, dxc, dyc, yc0, off = _prepass_grid(box, grids)
    if nx * ny > off:
        return False
    Pc = grids[2][off:off + nxc * nyc].reshape((nxc, nyc))
    P = grids[2][:nx * ny].reshape((nx, ny))
    TX = grids[3][:nx * ny].reshape((nx, ny))
    TY = grids[4][:nx * ny].reshape((nx, ny))
    for i in range(nx):
        fi = (i - (nx - 1) * 0.5) * dx / dxc + (nxc - 1) * 0.5
        i0 = min(max(int(math.floor(fi)), 0), nxc - 2)
        wi = min(max(fi - i0, 0.0), 1.0)
        for j in range(ny):
            fj = ((j - (ny - 1) * 0.5) * dy + y_off - yc0) / dyc + (nyc - 1) * 0.5
            j0 = min(max(int(math.floor(fj)), 0), nyc - 2)
            wj = min(max(fj - j0, 0.0), 1.0)
            P[i, j] = ((1.0 - wi) * ((1.0 - wj) * Pc[i0, j0] + wj * Pc[i0, j0 + 1])
                       + wi * ((1.0 - wj) * Pc[i0 + 1, j0] + wj * Pc[i0 + 1, j0 + 1]))
            TX[i, j] = 0.0
            TY[i, j] = 0.0
    return True


@kernel
def _richardson(kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star, G, nu,
                tab_g, tab_v, tang, nx, ny, dx, dy, y_off, ws, grids, res):
    """Richardson's extrapolation of the exact solution in res (grid nx x ny, dx, dy) over a
    coarse member on the same box (RICH_RATIO times the spacing, its grids beyond the fine
    ones' in the grid rows): the tangential forces F* = F(h) + (F(h) - F(H)) h / (H - h),
    the steady-rolling discretisation being first order in the spacing. res[1..3] replaced
    when the coarse member is OK and inside its grid; returns 1.0 then, else 0.0."""
    nxc = max(int(round((nx - 1) / RICH_RATIO)), 2) + 1
    nyc = max(int(round((ny - 1) / RICH_RATIO)), 2) + 1
    dxc = (nx - 1) * dx / (nxc - 1)
    dyc = (ny - 1) * dy / (nyc - 1)
    if nx * ny + nxc * nyc > grids.shape[1]:
        return 0.0
    rc = ws[11][48:62]
    st = _run_grid(EXACT, kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star,
                   G, nu, tab_g, tab_v, tang, nxc, nyc, dxc, dyc, y_off, -1.0, ws, grids, rc,
                   True, nx * ny)
    if st != OK or rc[7] != 0.0:
        return 0.0
    h = math.sqrt(dx * dy)
    k = h / (math.sqrt(dxc * dyc) - h)
    for m in range(1, 4):
        res[m] = res[m] + k * (res[m] - rc[m])
    return 1.0


@kernel
def _run(model, kind, pt, pose, prof, fn_est, force_mode, load, gap0, xi, eta, phi, mu,
         e_star, G, nu, tab_g, tab_v, tang, hz, box, dxy, resn, ws, grids, res, fz_slot, fz_at,
         auto=False):
    """One model; for the grid models the box (y_l, y_r, half-length) sets the grid, grown
    while the patch touches its edge. res[10] = growth steps, res[11..13] = dx, dy, y_off.
    auto: the switch chose the model; its exact tier then takes resn[4] cells and the scheme
    resn[5] when resn has them (the callers that serve every model with one resn: the
    dynamics and the FMU), else resn[1] and resn[3].
    fz_slot >= 0: the point's freeze record ws[16][fz_slot] (module doc), its grid at
    column fz_at: recorded (FZ_RECORD) or reused (FZ_FROZEN; no growth)."""
    if model == HERTZ_FASTSIM:
        return _run_hertz(pt, fn_est, force_mode, load, gap0, xi, eta, phi, mu, e_star, G, nu,
                          tab_g, tab_v, tang, hz, resn, ws, grids, res)
    nmax_x = ws[3].shape[0]
    nmax_y = ws[4].shape[0] // W_ROWS
    fzm = ws[15][3]
    parts = int(ws[15][4])
    scheme = resn[3] if resn.shape[0] > 3 else 0
    n_exact = resn[1]
    if auto and resn.shape[0] > 5:
        n_exact = resn[4]
        scheme = resn[5]
    order = 2 if (scheme & SCHEME_SECOND) != 0 else 1
    if fz_slot >= 0 and fzm == FZ_FROZEN and (parts & FZ_GRID_PART) != 0:
        rec = ws[16][fz_slot]
        nx = int(rec[fz_at])
        ny = int(rec[fz_at + 1])
        dx = rec[fz_at + 2]
        dy = rec[fz_at + 3]
        y_off = rec[fz_at + 4]
        eps = rec[fz_at + 5] if (model == KP and (parts & FZ_EPS_PART) != 0) else -1.0
        if nx < 2 or ny < 2 or nx > nmax_x or ny > nmax_y or nx * ny > ws[1].shape[0]:
            return GRID_TOO_LARGE
        st = _run_grid(model, kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star,
                       G, nu, tab_g, tab_v, tang, nx, ny, dx, dy, y_off, eps, ws, grids, res,
                       False, 0, order)
        res[10] = 0
        res[11] = dx
        res[12] = dy
        res[13] = y_off
        if res[7] != 0.0 and st != NO_CONTACT:
            return EDGE
        if model == EXACT and (scheme & SCHEME_RICHARDSON) != 0 and st == OK:
            _richardson(kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star, G,
                        nu, tab_g, tab_v, tang, nx, ny, dx, dy, y_off, ws, grids, res)
        return st
    yl, yr, hl = box[0], box[1], box[2]
    fitted = False
    if model == EXACT and (scheme & SCHEME_FITTED) != 0:
        fitted, yl_f, yr_f, hl_f = _fit_box(kind, pt, pose, prof, force_mode, load, mu, e_star,
                                            G, nu, tab_g, tab_v, tang, box, ws, grids, res)
        if fitted:
            yl, yr, hl = yl_f, yr_f, hl_f
    width = yr - yl
    y_off = 0.5 * (yl + yr)
    if dxy[0] > 0.0:
        dx = dxy[0]
        dy = dxy[1]
    else:
        nres = resn[0] if model == KP else n_exact
        dx = 2.0 * hl / nres
        dy = width / nres
    nx = int(math.ceil(2.0 * hl / dx)) + 1
    ny = int(math.ceil(width / dy)) + 1
    st = OK
    for grow in range(MAX_GROW + 1):
        if nx > nmax_x or ny > nmax_y or nx * ny > ws[1].shape[0]:
            return GRID_TOO_LARGE
        pre = grow == 0 and fitted and _prestart(box, grids, nx, ny, dx, dy, y_off)
        st = _run_grid(model, kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star,
                       G, nu, tab_g, tab_v, tang, nx, ny, dx, dy, y_off, -1.0, ws, grids, res,
                       False, 0, order, pre)
        res[10] = grow
        res[11] = dx
        res[12] = dy
        res[13] = y_off
        if res[7] == 0.0 or st == NO_CONTACT:
            break
        if grow == MAX_GROW:
            st = EDGE
            break
        nx = min(int(nx * 1.5) + 1, nmax_x)
        ny = min(int(ny * 1.5) + 1, nmax_y)
    if model == EXACT and (scheme & SCHEME_RICHARDSON) != 0 and st == OK:
        _richardson(kind, pt, pose, prof, force_mode, load, xi, eta, phi, mu, e_star, G, nu,
                    tab_g, tab_v, tang, nx, ny, dx, dy, y_off, ws, grids, res)
    if fz_slot >= 0 and fzm == FZ_RECORD:
        rec = ws[16][fz_slot]
        rec[fz_at] = nx
        rec[fz_at + 1] = ny
        rec[fz_at + 2] = dx
        rec[fz_at + 3] = dy
        rec[fz_at + 4] = y_off
        rec[fz_at + 5] = ws[7][7] if model == KP else 0.0
    return st


@kernel
def solve_point(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat, thr,
                dxy, resn, tab_g, tab_v, ws, grids, grids2, out):
    """Solve contact record pt (right-side form) at pose (dy, yaw, roll, zc) of the wheelset;
    prof = (wbp, wc, rbp, rc, r0, eta0); kind 0-2 (gap); model 0 auto, 1-3; force_mode:
    load is the normal force [N], else the penetration beyond the point's zero [m];
    mat = (E*, G, nu); thr = switch thresholds (t1, w1, t2, w2), optionally followed by the
    tangential settings (wrdyn.contact.tangential.kernels; none: FASTSIM); dxy = (dx, dy) [m] of the grid models
    (0: auto by resn). Workspace ws (:func:`wrdyn.contact.point.point_workspace`), grids /
    grids2: [NGRID, n] output and scratch grids. Returns the status (also out[PO_STATUS])."""
    e_star, G, nu = mat[0], mat[1], mat[2]
    tang = for_model(thr[4:], model)
    gap0 = pt[PT_GAP] * pt[PT_NZ]
    hz = ws[12][10:18]
    # the point's freeze record (module doc, "Frozen grids"): fz_slot -1 none
    fzm = ws[15][3]
    fz_slot = int(ws[15][1])
    if fzm == FZ_OFF or fz_slot < 0 or fz_slot >= ws[16].shape[0]:
        fz_slot = -1
    elif fzm == FZ_FROZEN:
        if not (ws[16][fz_slot, FZ_VALID] == 1.0
                and abs(pt[PT_S] - ws[16][fz_slot, FZ_S]) <= FZ_DRIFT):
            fz_slot = -1
    else:
        ws[16][fz_slot, FZ_VALID] = 0.0
    frozen = fz_slot >= 0 and fzm == FZ_FROZEN and (int(ws[15][4]) & FZ_GRID_PART) != 0
    fn_est = _start(pt, model, force_mode, load, gap0, e_star, hz, out)
    if fn_est <= 0.0:
        return int(out[PO_STATUS])
    B = pt[PT_B]
    delta = hz[HZ_PEN]
    box = ws[11][12:15]
    sel = ws[11][16:19]
    sel[0] = model
    sel[1] = 0
    sel[2] = 0.0
    if model == HERTZ_FASTSIM:      # no grid, no switch: the line is not needed
        out[PO_NE] = -1.0
    elif frozen:                    # the recorded measure and choice; the grids are recorded
        for k in range(4):
            out[PO_NE + k] = ws[16][fz_slot, FZ_NE + k]
        sel[0] = ws[16][fz_slot, FZ_M1]
        sel[1] = ws[16][fz_slot, FZ_M2]
        sel[2] = ws[16][fz_slot, FZ_W]
    else:
        # lateral gap line and the measure
        line = ws[10]
        ne = ws[11][:NE_SIZE]
        half = 3.0 * hz[HZ_BY]
        for _ in range(5):
            _line(pt, pose[2], prof[0], prof[1], prof[2], prof[3], prof[4], half, line, ws[2])
            nonellipticity(line[0], line[1], line[2], NLINE, B, delta, ws[11][8:10], ne)
            if ne[NE_OK] > 0.0:
                break
            half *= 2.0
        out[PO_NE] = ne[NE_VALUE]
        out[PO_ASYM] = ne[1]
        out[PO_WIDTH] = ne[2]
        out[PO_CURV] = ne[3]
        w = ne[NE_YR] - ne[NE_YL]
        box[0] = ne[NE_YL] - 0.1 * w
        box[1] = ne[NE_YR] + 0.1 * w
        box[2] = 1.1 * math.sqrt(delta / ne[NE_AMIN])
        if model == 0:
            select(ne[NE_VALUE], thr, sel)
    m1 = int(sel[0])
    m2 = int(sel[1])
    # auto: KP on the nonelliptic gap even when the asymmetric one is asked for (seed 3.3.1:
    # the nonelliptic gap suffices where KP does; the exact solver gets the asymmetric gap)
    kind1 = kind
    kind2 = kind
    if model == 0 and kind == 2:
        if m1 == KP:
            kind1 = 1
        if m2 == KP:
            kind2 = 1
    if m1 == HERTZ_FASTSIM:
        kind1 = 0
    out[PO_KIND] = kind1
    res = ws[11][20:34]
    st = _run(m1, kind1, pt, pose, prof, fn_est, force_mode, load, gap0, xi, eta, phi, mu,
              e_star, G, nu, tab_g, tab_v, tang, hz, box, dxy, resn, ws, grids, res, fz_slot,
              FZ_G1, model == 0)
    _first_result(res, m1, out)
    blended = False
    if m2 > 0 and st == OK:
        res2 = ws[11][34:48]
        st2 = _run(m2, kind2, pt, pose, prof, fn_est, force_mode, load, gap0, xi, eta, phi, mu,
                   e_star, G, nu, tab_g, tab_v, tang, hz, box, dxy, resn, ws, grids2, res2,
                   fz_slot, FZ_G2, model == 0)
        if st2 == OK:
            # weight of the dominant model
            wd = sel[2] if m1 > m2 else 1.0 - sel[2]
            for k in range(7):
                out[k] = wd * res[k] + (1.0 - wd) * res2[k]
            out[PO_PARTNER] = m2
            out[PO_WEIGHT] = 1.0 - wd
            blended = True
    if fz_slot >= 0 and fzm == FZ_RECORD and st != BAD_INPUT and st != GRID_TOO_LARGE:
        rec = ws[16][fz_slot]
        rec[FZ_M1] = m1
        rec[FZ_M2] = m2 if blended else 0       # a partner that failed was not used
        rec[FZ_W] = sel[2]
        rec[FZ_S] = pt[PT_S]
        for k in range(4):
            rec[FZ_NE + k] = out[PO_NE + k]
        rec[FZ_VALID] = 1.0
    return _final_status(st, out)


@inline_kernel
def solve_point_hertz(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat,
                      thr, dxy, resn, tab_g, tab_v, ws, grids, grids2, out):
    """:func:`solve_point` for model 1 (Hertz + FASTSIM) whatever ``model`` says, with plain
    FASTSIM whatever the tangential settings say (the caller makes sure that none apply to
    model 1: :func:`wrdyn.dynamics.simulate.model_codes`): the same results, from a chain
    that holds none of the grid models' and other tangential models' code (a lean compile)."""
    e_star, G, nu = mat[0], mat[1], mat[2]
    tang = None
    gap0 = pt[PT_GAP] * pt[PT_NZ]
    hz = ws[12][10:18]
    fn_est = _start(pt, HERTZ_FASTSIM, force_mode, load, gap0, e_star, hz, out)
    if fn_est <= 0.0:
        return int(out[PO_STATUS])
    out[PO_NE] = -1.0
    res = ws[11][20:34]
    st = _run_hertz(pt, fn_est, force_mode, load, gap0, xi, eta, phi, mu, e_star, G, nu,
                    tab_g, tab_v, tang, hz, resn, ws, grids, res)
    _first_result(res, HERTZ_FASTSIM, out)
    return _final_status(st, out)


def solve_point_any(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat, thr,
                    dxy, resn, tab_g, tab_v, ws, grids, grids2, out):
    """In compiled code the type of ``model`` picks the solver at compile time: an int8 model
    code :func:`solve_point_hertz` (a caller whose every wheel is on Hertz + FASTSIM passes
    int8 codes and compiles no grid model), any other integer :func:`solve_point`. In
    Python: :func:`solve_point`."""
    return solve_point(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat,
                       thr, dxy, resn, tab_g, tab_v, ws, grids, grids2, out)


@overload(solve_point_any, jit_options=OVERLOAD_OPTIONS, inline="always")
def _solve_point_any(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat, thr,
                     dxy, resn, tab_g, tab_v, ws, grids, grids2, out):
    lean = isinstance(model, types.Integer) and model.bitwidth == 8
    solver = solve_point_hertz if lean else solve_point

    def impl(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat, thr, dxy,
             resn, tab_g, tab_v, ws, grids, grids2, out):
        return solver(pt, pose, prof, kind, model, force_mode, load, xi, eta, phi, mu, mat,
                      thr, dxy, resn, tab_g, tab_v, ws, grids, grids2, out)
    return impl
