"""The switch's targets (issue 23), measured in one run: per wheel, against the
grid-converged exact reference (wrdyn.contact.convergence.converged_exact: Richardson over
0.2 / 0.3 mm squares, or 96 / 64 fitted cells for a narrow flange patch),

* exact tier: within 1 % of mu Q on 99 % of wheels at a median <= 0.5 ms per wheel;
* auto: >= 95 % of wheels within 2 % of mu Q on all four distributions, at <= 0.05 of the
  28-cell exact solver's time (CONTACT's discretisation on the estimated box, "exact" below),

on the tangent-track distribution (dy -4..4 mm, yaw -3..3 mrad, kinematic creepages at
30 m/s, 80 kN, mu 0.3) on S1002/UIC60 and S1002CN/CN60, and on the curve distribution
(dy 4..10 mm, yaw 2..8 mrad, flange contact). The wheel's force is the sum of its points'
track-axis forces (lateral, longitudinal); its error is |dF| / (mu Q). Times: the njit
kernel (wrdyn.contact.point_kernels.solve_point) per point, summed per wheel, median of
repeats after a warm-up (what the integrator and the FMU pay; no Python overhead); the
exact solver's influence setup is rebuilt before each timed call (in time steps and sweeps
the grid's spacing changes every call). Also printed: the tiers alone, the exact tier auto
uses now ("exact-fitted-2nd-16"), the switch with its exact tier before issue 23 (CONTACT's
discretisation on the 28-cell box) and the switch before the earlier recalibration.

    python benchmarks/bench_switch_targets.py [--quick]
"""
import argparse
import statistics
import time

import numpy as np
from tqdm import tqdm

import wrdyn.contact.point as cp
from wrdyn.bench.cases import wheelset
from wrdyn.bench.scenarios import DISTRIBUTIONS, PAIRS, POINT
from wrdyn.contact import point_kernels as pk
from wrdyn.contact.convergence import converged_exact
from wrdyn.contact.wheel import normal_forces
from wrdyn.material import Material

OLD_SWITCH = (0.06505882599941215, 0.009758823899911822, 0.07807059119929458, 0.011710588679894185)
STRATEGIES = {   # name: (model code, gap kind, thr builder, resn)
    "auto": lambda: (0, 2, cp.switch_settings(None, None, None, 0), cp.resolution(0)),
    "auto-exact-28 (before 23)": lambda: (0, 2, cp.switch_settings(None, None, None, 0),
                                          np.array((24, 28, 20, 0), dtype=np.int64)),
    "auto-before (FASTSIM tiers)": lambda: (0, 2, cp.switch_settings(OLD_SWITCH, "fastsim", None, 0),
                                            cp.resolution(3)),
    "hertz-fastrip": lambda: (1, 0, cp.switch_settings(None, "fastrip", None, 1), cp.resolution(1)),
    "kp-fastrip-24": lambda: (2, 1, cp.switch_settings(None, "fastrip", None, 2), cp.resolution(2, 24)),
    "hertz-carter-strips-table": lambda: (1, 0, cp.switch_settings(None, "carter-strips-table", None, 1),
                                    cp.resolution(1)),
    "kp-carter-strips-table-24": lambda: (2, 1, cp.switch_settings(None, "carter-strips-table", None, 2),
                                    cp.resolution(2, 24)),
    "exact": lambda: (3, 2, cp.switch_settings(None, None, None, 3), cp.resolution(3)),
    "exact-fitted-2nd-16": lambda: (3, 2, cp.switch_settings(None, None, None, 3),
                                    cp.resolution(3, 16, "fitted", "second-order")),
}


def kernel_time(p, f, cr, mu, mat, code, kind, thr, resn, repeat_s, dx=None, cold_setup=True,
                max_repeats=200):
    """(track force (x, y) [N], median kernel time [s]) of one point; dx: the grid models'
    spacing dx = dy [m] (None: by resn); cold_setup: the exact solver's influence setup
    rebuilt before each timed call (module doc)."""
    ws, g, v, grids, grids2 = cp._cached_workspace(cp.GRID_MAX, cp.GRID_MAX)
    cg = p._geometry
    pose = np.array(cg._side_pose(p.side) + (cg.zc,))
    w = cg.wheelset
    prof = (w._wbp, w._wc, w._rbp, w._rc, float(w.nominal_radius), float(w._eta0))
    out = np.zeros(pk.PO_SIZE)
    dxy = np.array([dx or 0.0, dx or 0.0])
    args = (p._record, pose, prof, kind, code, True, f, *cr, mu, cp.mat_array(mat), thr,
            dxy, resn, g, v, ws, grids, grids2, out)
    st = pk.solve_point(*args)
    times = []
    t_end = time.perf_counter() + repeat_s
    while True:
        if cold_setup:
            ws[8][0][:] = -1.0
        t0 = time.perf_counter()
        pk.solve_point(*args)
        times.append(time.perf_counter() - t0)
        if time.perf_counter() > t_end or len(times) >= max_repeats:
            break
    res = cp.result(p, out, grids, st)
    return res.track_force[:2].copy(), statistics.median(times)


def wheels(dist, pair, dy_every=1, yaw_pick=None):
    """(dy [mm], yaw [mrad], [(point, normal force [N])], material) of the distribution's
    right wheels with a point of at least 1 N: every dy_every-th dy, the yaws at the indices
    yaw_pick (None: all)."""
    dys, yaws = DISTRIBUTIONS[dist]
    dys = dys[::dy_every]
    if yaw_pick is not None:
        yaws = yaws[list(yaw_pick)]
    s = PAIRS[pair]
    ws = wheelset(s["wheel"], s["rail"], s["gauge"], s["back_to_back"], s["nominal_radius"],
                  s["rail_inclination"])
    mat = Material(E=POINT["E"], nu=POINT["nu"])
    for dy in dys:
        for yaw in yaws:
            cg = ws.contact_geometry(float(dy) * 1e-3, float(yaw) * 1e-3)
            cg.creepages(vx=POINT["vx"])
            if not cg.right:
                continue
            fn = normal_forces(cg.right, POINT["load"], mat)
            pts = [(p, float(f)) for p, f in zip(cg.right, fn) if f >= 1.0]
            if pts:
                yield dy, yaw, pts, mat


def run(quick=False):
    rows = []
    sets = [(d, p) for d in ("tangent", "curve") for p in ("s1002-uic60", "s1002cn-cn60")]
    for dist, pair in sets:
        ws_list = list(wheels(dist, pair, 4, (0, -1)) if quick else wheels(dist, pair))
        err = {k: [] for k in STRATEGIES}
        cost = {k: [] for k in STRATEGIES}
        built = {k: b() for k, b in STRATEGIES.items()}
        for dy, yaw, pts, mat in tqdm(ws_list, desc=f"{dist} {pair}", leave=False):
            mu = POINT["mu"]
            ref = np.zeros(2)
            for p, f in pts:
                ref += converged_exact(p, f, p.creepage, mu, mat).track_force[:2]
            for k, (code, kind, thr, resn) in built.items():
                F = np.zeros(2)
                t = 0.0
                for p, f in pts:
                    fk, tk = kernel_time(p, f, p.creepage, mu, mat, code, kind, thr, resn, 0.005)
                    F += fk
                    t += tk
                err[k].append(100 * np.hypot(*(F - ref)) / (mu * POINT["load"]))
                cost[k].append(t)
        ex = np.mean(cost["exact"])
        for k in STRATEGIES:
            e = np.array(err[k])
            rows.append((f"{dist}-{pair}", k, len(e), float(np.median(e)), float(np.percentile(e, 95)),
                         float(np.mean(e < 2.0)), float(np.mean(e <= 1.0)),
                         float(np.median(cost[k]) * 1e6),
                         float(np.mean(cost[k]) / ex)))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="every 4th dy, the end yaws")
    a = ap.parse_args()
    rows = run(a.quick)
    print(f"{'distribution':26s} {'strategy':28s} {'wheels':>6s} {'p50 %':>6s} {'p95 %':>6s} "
          f"{'<=2 %':>6s} {'<=1 %':>6s} {'us/wheel':>9s} {'vs exact':>8s}")
    for r in rows:
        print(f"{r[0]:26s} {r[1]:28s} {r[2]:6d} {r[3]:6.2f} {r[4]:6.2f} {r[5]:6.3f} {r[6]:6.3f} "
              f"{r[7]:9.0f} {r[8]:8.4f}")
    print("targets: exact tier <= 1 % on >= 0.99 of wheels at <= 500 us per wheel; auto <= 2 % "
          "on >= 0.95 of wheels at <= 0.05 of the 28-cell exact solver's time")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
