"""Benchmark: wheelset contact geometry per position (issue 2 targets).

Targets: all contact points with A, B of one wheelset position <= 1 ms; with the
asymmetric 64 x 64 gap of every point <= 5 ms. Prints medians over repeated runs, from njit
code (the kernels called in a compiled loop, as the integrator and FMU call them) and from the
Python API, plus a fixed numpy reference workload measured in the same process so runs on a
busy machine can be compared (ratio column).

Run: python benchmarks/bench_geometry.py
"""

import numpy as np
from numba import njit

import wrdyn
from timing import median_time, reference_workload
from wrdyn.geometry import gap_kernels as gk
from wrdyn.geometry import kernels as k


@njit(cache=True)
def positions_loop(dys, yaws, wbp, wc, rbp, rc, r0, eta0, max_gap, work, res, pts, with_gap, gap, tmp):
    n_total = 0
    for i in range(dys.shape[0]):
        st = k.solve_roll(dys[i], yaws[i], wbp, wc, rbp, rc, r0, eta0, work, res)
        if st != 0:
            continue
        for sgn in (-1.0, 1.0):
            n = k.contact_points(sgn * dys[i], sgn * yaws[i], sgn * res[0], res[1], wbp, wc, rbp, rc,
                                 r0, eta0, max_gap, work, pts)
            n_total += n
            if with_gap:
                for j in range(n):
                    gk.gap_grid(gk.GAP_ASYMMETRIC, pts[j], sgn * dys[i], sgn * yaws[i], sgn * res[0],
                                res[1], wbp, wc, rbp, rc, r0, eta0, 64, 64, 2e-4, 2e-4, 0.0, gap, tmp)
    return n_total


def main():
    ws = wrdyn.Wheelset("S1002CN", "CN60", back_to_back=1.353, nominal_radius=0.43)
    rng = np.random.default_rng(1)
    n = 200
    dys = rng.uniform(-0.008, 0.008, n)
    yaws = rng.uniform(-0.025, 0.025, n)
    args = ws.kernel_args
    work = np.zeros((8, 512))
    res = np.zeros(2)
    pts = np.zeros((4, k.PT_SIZE))
    gap = np.zeros((64, 64))
    tmp = np.zeros(16)
    for flag in (False, True):   # compile / load cache
        positions_loop(dys[:2], yaws[:2], *args, ws.max_gap, work, res, pts, flag, gap, tmp)
    npts = positions_loop(dys, yaws, *args, ws.max_gap, work, res, pts, False, gap, tmp)
    ref = reference_workload()
    rows = []
    t = median_time(lambda: positions_loop(dys, yaws, *args, ws.max_gap, work, res, pts, False, gap, tmp)) / n
    rows.append(("contact points + A, B (njit)", t, 1e-3))
    t = median_time(lambda: positions_loop(dys, yaws, *args, ws.max_gap, work, res, pts, True, gap, tmp), 3) / n
    rows.append(("... + asymmetric 64x64 gap per point (njit)", t, 5e-3))
    ws.contact_geometry(0.0, 0.0)
    t = median_time(lambda: [ws.contact_geometry(a, b) for a, b in zip(dys, yaws)]) / n
    rows.append(("contact_geometry() from Python", t, 1e-3))

    def py_with_gap():
        for a, b in zip(dys[:50], yaws[:50]):
            cg = ws.contact_geometry(a, b)
            for p in cg.left + cg.right:
                p.gap_grid("asymmetric", 64, 64, 2e-4)
    py_with_gap()   # warm-up (dispatch, cache load)
    t = median_time(py_with_gap, 5) / 50
    rows.append(("... + gap_grid('asymmetric', 64, 64) from Python", t, 5e-3))
    print(f"wheelset positions: {n} (S1002CN/CN60 1:40, dy in +-8 mm, yaw in +-25 mrad), "
          f"{npts / n:.2f} contact points per position")
    print(f"reference workload (20 numpy 200x200 matmuls): {ref*1e3:.2f} ms")
    print(f"{'case':52s} {'median/position':>16s} {'target':>9s} {'met':>4s} {'ratio to ref':>12s}")
    for name, t, target in rows:
        print(f"{name:52s} {t*1e3:13.3f} ms {target*1e3:6.1f} ms {'yes' if t <= target else 'NO':>4s} {t/ref:12.4f}")


if __name__ == "__main__":
    main()
