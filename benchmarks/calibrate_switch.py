"""Calibrate the nonellipticity switch on the benchmark's wheel-rail banks; writes
models/switch/thresholds.json and models/switch/calibration.csv.

The tiers: Hertz + the strip theory, KP (nonelliptic gap, 24 cells) + the strip theory per
strip, the exact solver as auto runs it (issue 23: the second order on the fitted 16-cell grid;
CONTACT's discretisation needed 28 cells, its 16 and 20 failed the accuracy rule on the bank). Cases, reference and rule:
wrdyn.bench.calibration. The cases run on the benchmark engine (a Dask LocalCluster, or
--scheduler, --workers 0) and are kept in benchmarks/out/calibration/store.sqlite (--resume).

    python benchmarks/calibrate_switch.py [--resume]     (about 2 min on 2 cores)
"""
import argparse
import csv
import json
from pathlib import Path

import numpy as np

from wrdyn.bench import calibration as cal
from wrdyn.bench.scenarios import build
from wrdyn.bench.store import Store
from wrdyn.bench.strategies import BUILTIN
from wrdyn.bench.switch import JOB, bench_switch

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "calibration"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workers", type=int, default=None, help="Dask workers (default one per core; 0 = here)")
    ap.add_argument("--scheduler", default=None, help="a running Dask scheduler's address")
    ap.add_argument("--resume", action="store_true", help="keep the cases already stored")
    a = ap.parse_args()
    bench_switch(OUT, strategies=list(cal.TIERS.values()), scenarios=list(cal.SCENARIOS),
                 workers=a.workers, scheduler=a.scheduler, resume=a.resume,
                 overwrite=not a.resume, echo=lambda *_: None)
    scen = [sc for sc, _ in build(list(cal.SCENARIOS), False, [BUILTIN[n] for n in cal.TIERS.values()])]
    with Store(OUT / "store.sqlite") as store:
        table = cal.rows(scen, store.results(JOB))
    thr = cal.choose(table)
    ne = np.array([r["nonellipticity"] for r in table])
    tier = cal.tier_of(ne, thr)
    err = np.array([r[f"err_{t}"] for r, t in zip(table, tier)])
    cost = np.array([r[f"cost_{t}_us"] for r, t in zip(table, tier)])
    cost_exact = np.array([r["cost_exact_us"] for r in table])
    out = ROOT / "models" / "switch"
    with open(out / "calibration.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]) + ["tier"])
        w.writeheader()
        for r, t in zip(table, tier):
            w.writerow({**{k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()},
                        "tier": t})
    t1, w1, t2, w2 = thr
    rec = {"thresholds": {"t1": t1, "w1": w1, "t2": t2, "w2": w2},
           "tangential": dict(cal.TANGENTIAL), "resolution": dict(cal.RESOLUTION),
           "source": "benchmarks/calibrate_switch.py",
           "exact_tier": "the second order on a grid fitted to the contact set, 16 cells per side "
                         "(issue 23; benchmarks/exact_grids.py measures it against the "
                         "grid-converged reference on the targets' distributions)",
           "method": cal.__doc__.strip(),
           "cases": len(table), "chosen": {t: int((tier == t).sum()) for t in ("hertz", "kp", "exact")},
           "within_2pct_of_mu_N": float(np.mean(err < cal.TOL)),
           "max_error_of_chosen_tier_mu_N_pct": float(err.max()),
           "cost_vs_exact": float(cost.sum() / cost_exact.sum()),
           "table": "models/switch/calibration.csv"}
    with open(out / "thresholds.json", "w") as fh:
        json.dump(rec, fh, indent=1)
    print(f"{len(table)} cases; t1 = {t1:.4f} (+-{w1:.4f}), t2 = {t2:.4f} (+-{w2:.4f}); "
          f"chosen {rec['chosen']}; within 2 % of mu N: {rec['within_2pct_of_mu_N']:.3f}; "
          f"max {err.max():.2f} %; cost {rec['cost_vs_exact']:.3f} of the exact solver's")
    for lo, hi in ((0, 0.03), (0.03, 0.05), (0.05, 0.1), (0.1, 0.2), (0.2, 0.5), (0.5, 1), (1, np.inf)):
        m = (ne >= lo) & (ne < hi)
        if m.any():
            e = {t: np.mean(np.array([r[f"err_{t}"] for r in table])[m] < cal.TOL) for t in cal.TIERS}
            print(f"  measure {lo:g}-{hi:g}: {m.sum():3d} cases, within 2 %: "
                  + ", ".join(f"{t} {v:.2f}" for t, v in e.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
