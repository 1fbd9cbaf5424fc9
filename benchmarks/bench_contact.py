"""Cost of the contact models per wheel over a tangent-track distribution of positions.

dy uniform in +-4 mm, yaw uniform in +-3 mrad (seeded), kinematic creepages at 83.3 m/s,
83.3 kN per wheel, mu 0.5; one compiled call per model (wrdyn.solve_contacts). The geometry
(roll, contact points, creepages) is timed alone in the same process and subtracted, so the
figures are the contact cost per wheel. Medians of 5 runs. Target (issue 5): auto <= 50 us.
Run: python benchmarks/bench_contact.py
"""
import numpy as np

import wrdyn
from timing import median_time

N_POS = 100
SETUPS = {"S1002/UIC60": dict(wheel="S1002", rail="UIC60", back_to_back=1.360, nominal_radius=0.46),
          "S1002CN/CN60": dict(wheel="S1002CN", rail="CN60", back_to_back=1.353,
                               nominal_radius=0.43)}


def main():
    rng = np.random.default_rng(2026)
    dys = rng.uniform(-4e-3, 4e-3, N_POS)
    yaws = rng.uniform(-3e-3, 3e-3, N_POS)
    print(f"{N_POS} positions, dy U(+-4 mm), yaw U(+-3 mrad); contact cost per wheel "
          "(geometry subtracted), medians")
    print(f"{'setup':14s} {'model':14s} {'us/wheel':>10s} {'ratio to exact':>15s}   chosen "
          "(hertz-fastsim, kp, exact)")
    for name, kw in SETUPS.items():
        ws = wrdyn.Wheelset(gauge=1.435, rail_inclination=1 / 40, **kw)
        run = lambda models: wrdyn.solve_contacts(ws, dys, yaws, 83.3e3, models=models, mu=0.5)
        run(("auto", "hertz-fastsim", "kp", "exact"))            # compile, warm the caches
        t_geo = median_time(lambda: run(()), 5)
        cost = {}
        for m in ("hertz-fastsim", "kp", "auto", "exact"):
            t = median_time(lambda: run((m,)), 3 if m == "exact" else 5)
            out = run((m,))
            cost[m] = (t - t_geo) / (2 * N_POS)
            chosen = np.bincount(out["model"][:, 0, :, 0].ravel(), minlength=4)[1:]
            cost[m + "_chosen"] = chosen
        for m in ("hertz-fastsim", "kp", "auto", "exact"):
            tgt = "   target 50 us " + ("met" if cost[m] <= 50e-6 else "NOT met") if m == "auto" else ""
            print(f"{name:14s} {m:14s} {cost[m]*1e6:10.1f} {cost[m]/cost['exact']:15.4f}   "
                  f"{tuple(int(v) for v in cost[m + '_chosen'])}{tgt}")
        print(f"{name:14s} {'(geometry)':14s} {t_geo/(2*N_POS)*1e6:10.1f}")


if __name__ == "__main__":
    main()
