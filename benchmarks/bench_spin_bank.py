"""Benchmark: the exact solver on the 3220-case Hertzian bank (wrdyn.contact.bank), cold and
warm, and 20 x 20 steady rolling without spin (target <= 3 ms) in the same process.

Cold: every case from the simplified theory's start. Warm: each case starts from the previous
one of its (shape, spin, direction) sequence (magnitude increasing), as a sweep would.
Prints convergence (status ok), ms per case (medians and totals), Newton steps and influence
products; one line per shape. Both runs share the normal solution per shape (cached once), so
the times are the tangential solver's.

Run: python benchmarks/bench_spin_bank.py [--n 24] [--quick]
"""
import argparse
import time

import numpy as np
from tqdm import tqdm

from wrdyn.contact import solve_patch
from wrdyn.contact.bank import MATERIAL, MU, NORMAL_FORCE, bank_gap, hertzian_bank
from wrdyn.contact.exact.solver import exact

from timing import median_time, reference_workload


def run(cases, gaps, warm):
    rows = []
    prev = None
    prev_key = None
    for c in tqdm(cases, desc="warm" if warm else "cold", leave=False):
        gap, dx, dy, h = gaps[c.a_over_b]
        key = (c.a_over_b, c.spin, c.direction_deg)
        start = prev if (warm and key == prev_key) else None
        t0 = time.perf_counter()
        r = exact(gap, dx, dy, MATERIAL, NORMAL_FORCE, None, c.creepage, MU, warm_start=start)
        t = time.perf_counter() - t0
        rows.append((c.a_over_b, r.status == "ok", t, r.info.get("tangential_iterations", 0),
                     r.info.get("products", 0), r.Fx, r.Fy, r.Mz))
        prev, prev_key = r, key
    return np.array(rows, dtype=float)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=24, help="elements per side of the grid")
    ap.add_argument("--quick", action="store_true", help="every 7th case")
    args = ap.parse_args()
    cases = hertzian_bank()
    if args.quick:
        cases = cases[::7]
    gaps = {s: bank_gap(s, args.n) for s in sorted({c.a_over_b for c in cases})}
    ref0 = reference_workload()
    exact(*gaps[1.0][:3], MATERIAL, NORMAL_FORCE, None, (1e-4, 0, 0), MU)   # compile
    cold = run(cases, gaps, False)
    warm = run(cases, gaps, True)
    print(f"\nHertzian bank: {len(cases)} cases, {args.n} x {args.n} elements, "
          f"N = {NORMAL_FORCE / 1e3:.0f} kN, mu = {MU}")
    print(f"{'a/b':>5} {'cases':>6} {'ok cold':>8} {'ok warm':>8} {'ms cold':>8} {'ms warm':>8} "
          f"{'steps c/w':>10} {'products c/w':>13} {'max |dF| c-w':>13}")
    for s in sorted(gaps):
        c = cold[cold[:, 0] == s]
        w = warm[warm[:, 0] == s]
        dF = np.abs(c[:, 5:7] - w[:, 5:7]).max() / (MU * NORMAL_FORCE)
        print(f"{s:5.1f} {len(c):6d} {int(c[:, 1].sum()):8d} {int(w[:, 1].sum()):8d} "
              f"{np.median(c[:, 2]) * 1e3:8.2f} {np.median(w[:, 2]) * 1e3:8.2f} "
              f"{np.mean(c[:, 3]):4.1f}/{np.mean(w[:, 3]):4.1f} "
              f"{np.mean(c[:, 4]):6.0f}/{np.mean(w[:, 4]):5.0f} {dF:13.1e}")
    print(f"{'all':>5} {len(cold):6d} {int(cold[:, 1].sum()):8d} {int(warm[:, 1].sum()):8d} "
          f"{np.median(cold[:, 2]) * 1e3:8.2f} {np.median(warm[:, 2]) * 1e3:8.2f} "
          f"{np.mean(cold[:, 3]):4.1f}/{np.mean(warm[:, 3]):4.1f} "
          f"{np.mean(cold[:, 4]):6.0f}/{np.mean(warm[:, 4]):5.0f}")
    print(f"total: cold {cold[:, 2].sum():.1f} s, warm {warm[:, 2].sum():.1f} s "
          f"(warm / cold {warm[:, 2].sum() / cold[:, 2].sum():.2f})")
    # 20 x 20 steady rolling, no spin (issue 4's target <= 3 ms), same process
    g20 = bank_gap(1.0, 20, ext=1.25)
    t_n = median_time(lambda: solve_patch(g20[0], g20[1], g20[2], MATERIAL,
                                          normal_force=NORMAL_FORCE, mu=MU, model="exact"), 9)
    t_t = median_time(lambda: solve_patch(g20[0], g20[1], g20[2], MATERIAL,
                                          normal_force=NORMAL_FORCE, creepage=(1e-3, -5e-4, 0),
                                          mu=MU, model="exact"), 9)
    print(f"20 x 20, no spin: normal + steady rolling {t_t * 1e3:.2f} ms (target <= 3 ms), "
          f"tangential alone {(t_t - t_n) * 1e3:.2f} ms; reference workload "
          f"{ref0 * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
