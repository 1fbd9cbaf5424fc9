"""The exact tier's grid schemes against the grid-converged reference (issue 23, lever 1).

Per wheel of the targets' distributions (tangent and curve, S1002/UIC60 and S1002CN/CN60;
wrdyn.bench.scenarios): the reference is wrdyn.contact.convergence.converged_exact
(Richardson over fixed grids dx = 0.2 and 0.3 mm) per point; each scheme's error is
|(dFx, dFy)| of the wheel's track force / (mu Q) [%], its cost the njit kernel time per
wheel (median of repeats; "cold setup": the influence setup rebuilt before every call, as
in time steps and sweeps where the grid's spacing changes every call).

Schemes: ``box`` (CONTACT's discretisation on the estimated patch box, today's default),
``fitted`` (a normal pre-pass fits the grid to the contact set), ``richardson`` (fitted,
tangential forces extrapolated over a 1.5x coarser grid on the same box), at ``cells``
per side, or at a fixed spacing dx = dy.

    python benchmarks/exact_grids.py [--quick] [--pairs s1002-uic60] [--dists tangent]

References are cached in benchmarks/out/refs/ (about 1 s per point to make).
"""
import argparse
import pickle
from pathlib import Path

import numpy as np
from tqdm import tqdm

import wrdyn.contact.point as cp
from bench_switch_targets import kernel_time, wheels
from wrdyn.bench.scenarios import POINT
from wrdyn.contact.convergence import converged_exact

OUT = Path(__file__).with_name("out") / "refs"
SCHEMES = [   # (grid, discretisation, cells per side, dx = dy [m] instead)
    ("box", "first-order", 16, None), ("box", "first-order", 28, None),
    ("fitted", "first-order", 16, None), ("fitted", "first-order", 24, None),
    ("fitted", "richardson", 16, None), ("box", "second-order", 16, None),
    ("box", "second-order", 20, None), ("fitted", "second-order", 12, None),
    ("fitted", "second-order", 16, None), ("fitted", "second-order", 20, None)]


def reference(key, p, f, mat):
    """The point's converged reference track force (x, y) [N], cached by key."""
    OUT.mkdir(parents=True, exist_ok=True)
    fn = OUT / f"{key}.pkl"
    if fn.exists():
        return pickle.loads(fn.read_bytes())
    r = converged_exact(p, f, p.creepage, POINT["mu"], mat)
    tf = np.array(r.track_force[:2])
    fn.write_bytes(pickle.dumps(tf))
    return tf


def run(pairs, dists, quick, repeat_s=0.02, cold_setup=True):
    rows = []
    for pair in pairs:
        for dist in dists:
            wl = list(wheels(dist, pair, 2, (0, 2, -1)) if quick else wheels(dist, pair))
            err = {s: [] for s in SCHEMES}
            cost = {s: [] for s in SCHEMES}
            thr = cp.switch_settings(None, None, None, 3)
            for dy, yaw, pts, mat in tqdm(wl, desc=f"{dist} {pair}", leave=False):
                key = f"{pair}-{dist}-{dy:+.1f}-{yaw:+.1f}"
                ref = sum(reference(f"{key}-{i}", p, f, mat) for i, (p, f) in enumerate(pts))
                for grid, disc, cells, dx in SCHEMES:
                    sc = (grid, disc, cells, dx)
                    resn = cp.resolution(3, cells, grid, disc)
                    F = np.zeros(2)
                    t = 0.0
                    for p, f in pts:
                        fk, tk = kernel_time(p, f, p.creepage, POINT["mu"], mat, 3, 2, thr, resn,
                                             repeat_s, dx, cold_setup, 50)
                        F += fk
                        t += tk
                    err[sc].append(100 * np.hypot(*(F - ref)) / (POINT["mu"] * POINT["load"]))
                    cost[sc].append(t)
            for sc in SCHEMES:
                e = np.array(err[sc])
                rows.append((f"{dist}-{pair}", sc, len(e), float(np.median(e)),
                             float(np.percentile(e, 99)), float(np.max(e)), float(np.mean(e <= 1.0)),
                             float(np.median(cost[sc]) * 1e3)))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="every 2nd dy, three yaws")
    ap.add_argument("--pairs", nargs="+", default=["s1002-uic60", "s1002cn-cn60"])
    ap.add_argument("--dists", nargs="+", default=["tangent", "curve"])
    ap.add_argument("--warm-setup", action="store_true",
                    help="keep the influence setup between repeats (same grid every call)")
    a = ap.parse_args()
    rows = run(a.pairs, a.dists, a.quick, cold_setup=not a.warm_setup)
    print(f"{'distribution':26s} {'grid, discretisation, cells':34s} {'wheels':>6s} {'p50 %':>6s} {'p99 %':>6s} "
          f"{'max %':>6s} {'<=1 %':>6s} {'ms/wheel':>8s}")
    for r in rows:
        sc = r[1]
        name = f"{sc[0]} {sc[1]} " + (f"{sc[2]}" if sc[2] else f"{sc[3] * 1e3:.1f}mm")
        print(f"{r[0]:26s} {name:34s} {r[2]:6d} {r[3]:6.2f} {r[4]:6.2f} {r[5]:6.2f} {r[6]:6.3f} "
              f"{r[7]:8.3f}")
    print("target (exact tier): <= 1 % of mu Q on 99 % of wheels at a median <= 0.5 ms per wheel")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
