"""simulate(): a model on a track, compiled end to end (no Python per step)."""
import math
import time
from functools import lru_cache

import numpy as np

from ..errors import WrdynError, check_choice, check_range
from ..geometry import kernels as gk
from ..contact import wheel_kernels as wk
from .contact import LINEAR, PER_WHEELSET
from .equations import W_B, W_CONTACT, W_ELASTIC, W_F22, W_LOAD, W_MODEL, W_MU
from . import checks
from . import equations as eq
from . import integrators as it
from . import firstrun, views
from .results import Result
from .track import Track

METHODS = ("auto", "rk4", "dopri5", "ros2", "imex")
NADAL_FLANGE_ANGLE = 70.0      # deg, S1002 / P8 flange


def nadal_limit(mu, flange_angle_deg=NADAL_FLANGE_ANGLE):
    """Nadal's limit of Y/Q for flange climb: (tan g - mu) / (1 + mu tan g)."""
    t = math.tan(math.radians(flange_angle_deg))
    return (t - mu) / (1.0 + mu * t)


@lru_cache(maxsize=4)
def _default_wheelset():
    from ..geometry import Wheelset
    return Wheelset("S1002", "UIC60")


def contact_arrays(model, warm_start=True):
    """(D, W) of the compiled contact (the FMU's data and workspace layout), material set;
    with warm_start and a grid model, W holds exact-solver warm-start stores and frozen-grid
    records per point."""
    from ..contact.layout import data, workspace
    ws = model.wheelset if model.wheelset is not None else _default_wheelset()
    D = data(ws)
    nw = len(model.assembly.wheelsets)
    # a grid model's points get warm-start stores and frozen-grid records (the imex local
    # models' differences: wrdyn.contact.point_kernels, "Frozen grids")
    slots = nw * 2 * wk.MAX_POINTS if warm_start and _grid_model(model) else 0
    W = workspace(warm_slots=slots, freeze_slots=slots)
    E, nu = model.E, model.nu
    W[8][0] = E / (2.0 * (1.0 - nu * nu))
    W[8][1] = E / (2.0 * (1.0 + nu))
    W[8][2] = nu
    W[9][0] = W[9][1] = model.dx
    W[11][2] = model.fastsim_cells
    if model.switch_thresholds is not None:
        W[10][:4] = model.switch_thresholds
    return D, W


def _no_table(gmode):
    """Table arrays with no node (the online solve everywhere), of a real table's types."""
    return gmode, np.array([0.0, 1.0, 2.0, 0.0, 1.0, 2.0]), -np.ones((2, 2, 4)), \
        np.zeros((2, 2, 2, wk.MAX_POINTS, gk.PT_SIZE))


def table_arrays(model, table=None):
    """(geometry mode, spec, head, pts) of the model's geometry table (``table``: that
    GeometryTable, else the cached or built one; "placeholder": none yet, the types only)."""
    if model.geometry == "table":
        if isinstance(table, str) and table == "placeholder":
            return _no_table(1)
        from ..geometry.table import geometry_table
        t = geometry_table(model.wheelset) if table is None else table
        return 1, t.spec, t.head, t.pts
    return _no_table(0)


def _table_in_background(model):
    """A future of the model's geometry table when it is not cached yet (it is built on a
    thread while the integrator compiles: the geometry kernels release the GIL), else None."""
    if model.geometry != "table":
        return None
    from ..geometry.table import cached, geometry_table
    if cached(model.wheelset):
        return None
    from concurrent.futures import ThreadPoolExecutor
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="wrdyn-geometry-table")
    future = pool.submit(geometry_table, model.wheelset)
    pool.shutdown(wait=False)
    return future


def speed_profile(speed, t_end):
    """vt[2, k] from a speed [m/s], a (start, end) ramp over the run, or rows (t, v)."""
    if np.ndim(speed) == 0:
        v = check_range("speed", speed, 0.1, 200.0, "m/s")
        return np.array([[0.0], [v]])
    try:
        a = np.asarray(speed, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise WrdynError(f"speed must be a number, (start, end) or rows (t, v); got {speed!r}") from None
    if a.shape == (2,):
        for v in a:
            check_range("speed", v, 0.1, 200.0, "m/s")
        return np.array([[0.0, t_end], [a[0], a[1]]])
    if a.ndim == 2 and a.shape[1] == 2 and a.shape[0] >= 1:
        if not np.all(np.isfinite(a)) or np.any(np.diff(a[:, 0]) <= 0) or np.any(a[:, 1] < 0.1):
            raise WrdynError("speed rows (t, v) must have increasing t and v >= 0.1 m/s")
        return np.ascontiguousarray(a.T)
    raise WrdynError(f"speed must be a number, (start, end) or rows (t, v); got {speed!r}")


def model_codes(model, thr, lean=True):
    """The wheelsets' contact model codes as the equations take them (``rhs``'s mcode): int8
    when ``lean``, no wheelset uses a grid model (KP, exact, auto) and the tangential settings
    in thr (the contact workspace's W[10]) leave model 1 on plain FASTSIM, so that the
    compiled chain is the lean Hertz + FASTSIM one
    (:func:`wrdyn.contact.point_kernels.solve_point_hertz`); int64 otherwise (the full
    chain: ``lean=False`` forces it, for comparisons)."""
    from ..contact.tangential.kernels import for_model
    # the kernel's own rule (run as Python: nothing to compile) for the settings model 1 gets
    plain = for_model.py_func(np.asarray(thr)[4:], 1).shape[0] == 0
    codes = [int(w[W_MODEL]) for w in model.assembly.wheelsets]
    lean = lean and plain and not _grid_model(model)
    return np.array(codes, dtype=np.int8 if lean else np.int64)


_WHY = {it.WHY_ERROR: "the stages' error estimate", it.WHY_STAGES_NAN: "the stages were not finite",
        it.WHY_SOLVE_NAN: "the contact solve at the step's end was not finite",
        it.WHY_MODEL: "the local contact model's error", it.WHY_SINGULAR: "a singular stage matrix"}


def _trace(cnt, last=6):
    """The imex integrator's last attempted steps (integrators.TRACE), oldest first."""
    n = int(cnt[it.C_ACC] + cnt[it.C_REJ])
    rows = []
    for a in range(max(0, n - last), n):
        o = it.N_CNT + it.TR_SIZE * (a % it.TRACE)
        t, h, e, lin, j, acc = cnt[o:o + it.TR_SIZE]
        rows.append(f"({t:.6g}, {h:.3g}, {e:.3g}, {lin:.3g}, {int(j)}, {int(acc)})")
    return " ".join(rows)


def local_models(nw):
    """The equations' lm: (mode[1], u0, o0, B, ucur, ocur, du) of the wheelsets' local
    contact models (equations' U_* inputs, O_* outputs; the imex integrator's). du's first
    N_U columns are the inputs' steps of LM_PERTURBED, its last N_O the outputs of the
    recorded base solve of a frozen-grid local model (integrators.local_model)."""
    return (np.zeros(1, dtype=np.int64), np.zeros((nw, eq.N_U)), np.zeros((nw, eq.N_O)),
            np.zeros((nw, eq.N_O, eq.N_U)), np.zeros((nw, eq.N_U)), np.zeros((nw, eq.N_O)),
            np.zeros((nw, eq.N_U + eq.N_O)))


def system(model, speed, t_end, track, warm_start=True, table=None):
    """The tuple S of arrays the compiled equations take, and the state size (``table``: see
    :func:`table_arrays`)."""
    body, dof, elem, wsp, names = model.assembly.arrays()
    D, W = contact_arrays(model, warm_start)
    gmode, tspec_g, thead, tpts = table_arrays(model, table)
    vt = speed_profile(speed, t_end)
    length = float(np.trapezoid(vt[1], vt[0]) if vt.shape[1] > 1 else 0.0) + \
        float(vt[1, -1]) * max(t_end - vt[0, -1], 0.0)
    tspec, ch = track.sampled(length + 1.0)
    nb, nw = body.shape[0], wsp.shape[0]
    dw = (np.zeros((nb, 5)), np.zeros((nb, 5)), np.zeros((nb, 5)), np.zeros((nb, 5)),
          np.zeros((nb, 5)), np.zeros(6), np.zeros(6), np.zeros(6), np.zeros(6),
          np.zeros((5, 3)), np.zeros((3, 3)), np.zeros((nw, 6)),
          np.zeros((nw + 1, 2, wk.MAX_POINTS, gk.PT_SIZE)), np.zeros((nw + 1, 2), dtype=np.int64),
          np.ones((nw, 2)), local_models(nw), model_codes(model, W[10]))
    S = (body, dof, elem, wsp, vt, tspec, ch, gmode, tspec_g, thead, tpts, D, W, dw)
    return S, 2 * len(names) + 1


def initial_state(model, initial):
    names = model.state_names
    x = np.zeros(len(names))
    for k, v in checks.initial(initial, names).items():
        x[names.index(k)] = v
    return x


def _grid_model(model):
    return any(w[W_CONTACT] != LINEAR and w[W_MODEL] != 1 for w in model.assembly.wheelsets)


def creep_rate(model, v_min):
    """Estimate of the fastest creep-damping eigenvalue 2 f22 / (m V) [1/s] at the lowest
    speed, f22 from the linear model or Kalker's theory at the wheel load (G c^2 C22 with
    c^2 ~ 1e-4 m^2 (Q / 80 kN)^(2/3), C22 ~ 3.5, G = 80 GPa)."""
    body = np.array(model.assembly.bodies)
    rate = 0.0
    for w in model.assembly.wheelsets:
        m = body[int(w[0]), 0]
        f22 = w[W_F22] if w[W_CONTACT] == LINEAR else \
            8e10 * 1e-4 * (0.5 * w[W_LOAD] / 80e3) ** (2.0 / 3.0) * 3.5
        rate = max(rate, 2.0 * f22 / (m * v_min))
    return rate


STIFF_RATE = 2000.0      # 1/s: above this creep-damping rate explicit methods need dt < ~1 ms


def choose_method(model, vt, method):
    method = check_choice("method", method, METHODS)
    if method != "auto":
        return method
    elastic = any(w[W_ELASTIC] for w in model.assembly.wheelsets)
    if elastic or creep_rate(model, float(np.min(vt[1]))) > STIFF_RATE:
        return "ros2"
    linear = all(w[W_CONTACT] == LINEAR for w in model.assembly.wheelsets)
    return "dopri5" if linear else "rk4"


IMEX_DT = 1e-3       # s, imex's first step
IMEX_DT_MAX = 0.02   # s, imex's largest step
IMEX_RTOL = 1e-3     # imex's relative tolerance of the state (ROS2's error estimate)
IMEX_ATOL = (1e-6, 1e-4, 1e-2)   # m or rad, m/s or rad/s, m: imex's absolute tolerances
IMEX_CONTACT_TOL = 1e-2          # the local contact model's error at a step's end, of mu Q
RK4_DT = 2e-3        # s, the default RK4 step (within 0.3 % of a tight reference on the
                     # wheelset benchmark), reduced to 2 / creep_rate for stability


def _chunk_args(method, a, b, h, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wkk, J, Wm, piv,
                ev, qstat, nadal, stop, last, max_steps, jac_every, h_max=0.05, ftol=1e-3,
                cnt=None):
    """(integrator name, its arguments over [a, b], the position of S in them)."""
    if method == "rk4":
        return "rk4", (a, b, h, x, S, dt_out, T, X, R, rec, wkk, ev, qstat, nadal, stop, last), 4
    if method == "dopri5":
        return "dopri5", (a, b, h, 0.05, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wkk, ev,
                          qstat, nadal, stop, last, max_steps), 7
    if method == "imex":
        return "imex", (a, b, h, h_max, rtol, atol, ftol, x, S, dt_out, T, X, R, rec, rec2, wkk,
                        J, Wm, piv, ev, qstat, nadal, stop, last, max_steps, jac_every, cnt), 8
    return "ros2", (a, b, h, 0.05, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wkk, J, Wm, piv,
                    ev, qstat, nadal, stop, last, max_steps, jac_every), 7


def simulate(model, speed=30.0, t_end=5.0, initial=None, track=None, dt=None, method="auto",
             rtol=None, atol=None, dt_out=None, stop_on_event=False, progress=False,
             max_steps=10_000_000, jac_every=10, warm_start=True, unowned=True, dt_max=None,
             contact_tol=None):
    """Run ``model`` at ``speed`` [m/s] (a number, a (start, end) ramp over the run, or rows
    (t, v)) for t_end [s] on ``track`` (default tangent, no irregularity) from ``initial``
    {state name: value} (SI; states as ``model.state_names``: y, yaw, vy, vyaw, ...).

    method: "rk4" (fixed dt, default RK4_DT = 2 ms or 2 / creep_rate if smaller), "dopri5"
    (adaptive, rtol, atol), "ros2" (stiff, adaptive), "imex" (adaptive, one contact solve per
    step: each wheelset's contact as a local linear model in the stages of an L-stable
    order-4 Rosenbrock method, docs/dynamics.md; dt its first step, dt_max [s] its largest
    (IMEX_DT_MAX), rtol default IMEX_RTOL, contact_tol the local model's error allowed at a
    step's end as a fraction of mu Q, default IMEX_CONTACT_TOL) or "auto": ros2 with elastic contact or
    when the creep damping is stiff (:func:`creep_rate` above STIFF_RATE: low speed), else
    dopri5 for the linear model and rk4 for the contact models on profiles (their forces are
    only piecewise smooth -- FASTSIM's stick/slip cells, the solvers' tolerances, the
    geometry table's cells and contact-point jumps -- and error control stalls on the
    kinks: on the wheelset benchmark dopri5 rejects 40 % of its steps). A run whose state stops being finite
    or whose displacements pass 1 m or 1 rad (an explicit step beyond its stability) raises
    WrdynError. dt_out [s]: record spacing (default
    dt, or 1 ms for the adaptive methods). stop_on_event: end at the first wheel lift, flange
    climb or derailment. warm_start: the exact solver (exact and auto models) starts from each
    point's previous solution. unowned: run on unowned views of the contact data
    (:mod:`wrdyn.dynamics.views`: no reference counting in the contact chain; the same
    numbers). Returns a :class:`Result`."""
    checks.model(model)
    t_end = check_range("t_end", t_end, 1e-4, 1e5, "s")
    track = Track() if track is None else checks.track(track)
    x0 = initial_state(model, initial)
    max_steps, jac_every = checks.max_steps(max_steps), checks.jac_every(jac_every)
    stop_on_event, progress, warm_start, unowned = (
        checks.flag(k, v) for k, v in (("stop_on_event", stop_on_event), ("progress", progress),
                                       ("warm_start", warm_start), ("unowned", unowned)))
    # a geometry table not cached yet is built beside the compile (on the first run both
    # take long); the compile needs only the table's types
    pending = _table_in_background(model)
    S, n = system(model, speed, t_end, track, warm_start,
                  table=None if pending is None else "placeholder")
    vt = S[4]
    method = choose_method(model, vt, method)
    rtol = checks.rtol((IMEX_RTOL if method == "imex" else 1e-6) if rtol is None else rtol)
    if dt is None:
        dt = IMEX_DT if method == "imex" else \
            min(RK4_DT, 2.0 / max(creep_rate(model, float(np.min(vt[1]))), 1e-9))
    else:
        dt = check_range("dt", dt, 1e-6, 0.05, "s")
    dt_max = IMEX_DT_MAX if dt_max is None else check_range("dt_max", dt_max, 1e-5, 0.1, "s")
    ftol = IMEX_CONTACT_TOL if contact_tol is None else \
        check_range("contact_tol", contact_tol, 1e-7, 0.5, "")
    dt_out = (dt if method == "rk4" else 1e-3) if dt_out is None else \
        check_range("dt_out", dt_out, 1e-6, 10.0, "s")
    x = np.concatenate([x0[:-1], [0.0]])
    nq = (n - 1) // 2
    if atol is None and method == "imex":
        atol = np.concatenate([np.full(nq, IMEX_ATOL[0]), np.full(nq, IMEX_ATOL[1]),
                               [IMEX_ATOL[2]]])
    elif atol is None:
        atol = np.concatenate([np.full(nq, 1e-8), np.full(nq, 1e-6), [1e-3]])
    atol = checks.atol(atol, n)
    nw = S[3].shape[0]
    cap = int(t_end / dt_out) + 16
    T, X, R = np.zeros(cap), np.zeros((cap, n)), np.zeros((cap, nw, PER_WHEELSET))
    rec, rec2 = np.zeros((nw, PER_WHEELSET)), np.zeros((nw, PER_WHEELSET))
    wkk = np.zeros((10, n))
    ev = -np.ones(6)
    last = np.zeros((nw, 3))
    last[:, 2] = -1.0
    qstat = np.array([[0.5 * w[W_LOAD], w[W_B]] for w in model.assembly.wheelsets])
    mu = float(max([w[W_MU] for w in model.assembly.wheelsets] + [0.0])) or 0.3
    nadal = nadal_limit(mu)
    J, Wm, piv = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n, dtype=np.int64)
    cnt = np.zeros(it.N_CNT + it.TRACE * it.TR_SIZE)
    extra = dict(h_max=dt_max, ftol=ftol, cnt=cnt)
    chunks = 1 if not progress else max(1, min(100, int(t_end / max(dt, 1e-3) / 50)))
    edges = np.linspace(0.0, t_end, chunks + 1)
    if method == "rk4":         # chunk edges on the step grid
        edges = np.round(edges / dt) * dt
        edges[-1] = t_end
    def run(method_name, args, s_at):
        if unowned:
            return views.call(method_name, args, args[s_at], s_at)
        return getattr(it, method_name)(*args)

    # compile (or load from the cache) before the clock starts: a zero-length run on copies
    first = _chunk_args(method, 0.0, 0.0, dt, rtol, atol, x, S, dt_out, T, X, R, rec, rec2, wkk, J,
                        Wm, piv, ev, qstat, nadal, stop_on_event, last, max_steps, jac_every,
                        dt_max, ftol, np.zeros(it.N_CNT))
    compile_s = firstrun.prepare(run, *first, what=f"the {method} integrator with "
                                 f"{model.contact_names()} contact",
                                 small=(id(T), id(X), id(R)),
                                 key=(method, unowned, views._layout((S[11], S[12]))))
    if pending is not None:          # the built table in place of the placeholder
        S = S[:7] + table_arrays(model, pending.result()) + S[11:]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=t_end, unit="s", desc=f"simulate ({method})",
                   bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]")
    t0 = time.perf_counter()
    nrec = 0
    acc = rej = njac = solves = 0
    outcome = it.ST_DONE
    h = dt
    for c in range(chunks):
        a, b = edges[c], edges[c + 1]
        if b <= a:
            continue
        sl = slice(nrec, None)
        got = run(*_chunk_args(method, a, b, h, rtol, atol, x, S, dt_out, T[sl], X[sl], R[sl],
                               rec, rec2, wkk, J, Wm, piv, ev, qstat, nadal, stop_on_event, last,
                               max_steps, jac_every, **extra))
        k, outcome = got[0], got[1]
        if method == "rk4":
            solves += 4 * int(math.ceil((b - a) / h - 1e-9)) + 1
        elif method != "imex":
            acc += got[2]
            rej += got[3]
            solves += 1 + 6 * (got[2] + got[3]) if method == "dopri5" else \
                1 + 2 * got[2] + got[3] + n * got[4]
        if method == "ros2":
            njac += got[4]
        # a chunk's last record is the next chunk's first: keep one
        nrec += k
        if c < chunks - 1 and outcome == it.ST_DONE and k > 0:
            nrec -= 1
        if bar is not None:
            bar.update(b - a)
        if outcome != it.ST_DONE:
            break
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - t0
    sane = np.all(np.isfinite(X[:nrec]), axis=1) & np.all(np.abs(X[:nrec, :nq]) <= 1.0, axis=1)
    if not np.all(sane):
        bad = int(np.argmax(~sane))
        raise WrdynError(f"the {method} integration diverged at t = {T[bad]:.4g} s: the state "
                         f"left finite values within 1 m / 1 rad (an unstable linear model run "
                         f"too long, or a step beyond the explicit method's stability: the creep "
                         f"damping is about {creep_rate(model, float(np.min(vt[1]))):.0f} 1/s, "
                         f"dt = {dt:g} s; use method='ros2' or 'auto', or a smaller dt)")
    if outcome == it.ST_STEP:
        more = "" if method != "imex" else (
            f"; imex: {int(cnt[it.C_ACC])} steps, {int(cnt[it.C_REJ])} rejected "
            f"({int(cnt[it.C_ERRREJ])} by the stages' error, {int(cnt[it.C_LINREJ])} by the "
            f"local model's), {int(cnt[it.C_MODELS])} local models; the last rejection: "
            f"{_WHY.get(int(cnt[it.C_WHY]), 'none')}; the last attempts (t, h [s], stage error, "
            f"model error, jump, accepted): {_trace(cnt)}")
        raise WrdynError(f"the {method} integrator could not continue at t = {T[max(nrec - 1, 0)]:.4g} s "
                         f"(step size underflow or max_steps {max_steps}{more}); try "
                         f"method='ros2' or a smaller dt")
    names = [f"{model.wheelset_prefix(int(v) // 2)}{'left' if int(v) % 2 == 0 else 'right'}"
             for v in ev[1::2]]
    events = {key: (None if ev[2 * k] < 0 else (float(ev[2 * k]), names[k]))
              for k, key in enumerate(("wheel_lift", "flange_climb", "derailment"))}
    if method == "imex":
        acc, rej, njac = int(cnt[it.C_ACC]), int(cnt[it.C_REJ]), int(cnt[it.C_JACS])
        solves = int(cnt[it.C_SOLVES])
    steps = int(round(t_end / dt)) if method == "rk4" else acc
    span = T[nrec - 1] - T[0] if nrec > 1 else float("nan")
    info = dict(method=method, dt=dt if method == "rk4" else None, steps=steps, rejected=rej,
                jacobians=njac, contact_solves=solves,
                solves_per_wheel_s=float(solves / span) if span > 0 else float("nan"),
                contact_models=int(cnt[it.C_MODELS]) if method == "imex" else None,
                model_rejections=int(cnt[it.C_LINREJ]) if method == "imex" else None,
                stage_rejections=int(cnt[it.C_ERRREJ]) if method == "imex" else None,
                wall_time=wall, compile_s=compile_s,
                realtime_factor=(T[nrec - 1] - T[0]) / wall if nrec > 1 and wall > 0
                else float("nan"), nadal_limit=nadal,
                stopped_on_event=outcome == it.ST_EVENT, buffer_full=outcome == it.ST_FULL)
    return Result(model, T[:nrec].copy(), X[:nrec].copy(), R[:nrec].copy(), events, info)
