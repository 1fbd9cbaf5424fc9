"""Benchmark: warm starts of the exact solver on 100 slowly changing cases: a wheelset
oscillating on tangent track (kinematic hunting, dy = 3 mm sin(2 pi s / L), yaw from the same
motion, Klingel's wavelength L for S1002/UIC60 at its equivalent conicity), 30 m/s, 80 kN,
mu = 0.3, sampled 100 times over one wavelength.

Per step: the right wheel's main point, its kinematic creepages (with the lateral and yaw
velocities of the motion), the asymmetric gap on one fixed 28 x 28 grid (0.45 x 0.35 mm cells:
warm starts need the same grid), the exact solver cold (simplified-theory start, uniform
pressure) and warm (the previous step's pressure and tractions). Prints Newton steps, CG
iterations, influence products and time per case: medians, and the largest force difference.

Run: python benchmarks/bench_warm_start.py
"""
import time

import numpy as np

import wrdyn
from wrdyn.contact.exact.solver import exact

MAT = wrdyn.Material(E=206e9, nu=0.28)
Q, MU, V, AMP, N = 80e3, 0.3, 30.0, 3e-3, 100
NX, DX, DY = 28, 0.45e-3, 0.35e-3


def cases(ws):
    lam = ws.equivalent_conicity(AMP)
    L = 2 * np.pi * np.sqrt(ws.nominal_radius * ws.gauge / 2 / lam)
    out = []
    for k in range(N):
        s = k * L / N
        ph = 2 * np.pi * s / L
        dy = AMP * np.sin(ph)
        vy = AMP * 2 * np.pi / L * V * np.cos(ph)
        yaw = AMP * 2 * np.pi / L * np.cos(ph)            # kinematic: yaw = dy' (ds)
        yaw_rate = -AMP * (2 * np.pi / L) ** 2 * V * np.sin(ph)
        cg = ws.contact_geometry(dy, yaw)
        cg.creepages(vx=V, vy=vy, yaw_rate=yaw_rate)
        p = cg.main("right")
        x, y, gap = p.gap_grid("asymmetric", NX, NX, DX, DY)
        out.append((gap, p.creepage))
    return out, L, lam


def run(seq, warm):
    prev = None
    rows = []
    for gap, cr in seq:
        t0 = time.perf_counter()
        r = exact(gap, DX, DY, MAT, Q, None, cr, MU, warm_start=prev if warm else None)
        rows.append((time.perf_counter() - t0, r.info["normal_iterations"],
                     r.info["tangential_iterations"], r.info["products"], r.Fx, r.Fy,
                     r.status == "ok"))
        prev = r
    return np.array(rows, dtype=float)


def main():
    ws = wrdyn.Wheelset("S1002", "UIC60", gauge=1.435, back_to_back=1.360, nominal_radius=0.46)
    seq, L, lam = cases(ws)
    run(seq[:2], False)                                   # compile
    cold = np.median([run(seq, False) for _ in range(3)], axis=0)
    warm = np.median([run(seq, True) for _ in range(3)], axis=0)
    print(f"S1002/UIC60, equivalent conicity {lam:.3f}, wavelength {L:.1f} m, {N} steps, "
          f"{NX} x {NX} grid; medians per case over the sequence (3 runs):")
    print(f"{'':6} {'ms':>7} {'CG its':>7} {'Newton':>7} {'products':>9} {'ok':>4}")
    for name, a in (("cold", cold), ("warm", warm)):
        print(f"{name:6} {np.median(a[:, 0]) * 1e3:7.2f} {np.median(a[:, 1]):7.0f} "
              f"{np.median(a[:, 2]):7.1f} {np.median(a[:, 3]):9.0f} {int(a[:, 6].sum()):4d}")
    print(f"warm / cold time {np.sum(warm[:, 0]) / np.sum(cold[:, 0]):.2f}; largest force "
          f"difference {np.abs(warm[:, 4:6] - cold[:, 4:6]).max() / (MU * Q):.1e} of mu N")


if __name__ == "__main__":
    main()
