"""Calibrate the nonellipticity switch against the exact solver; writes
models/switch/thresholds.json and models/switch/calibration.csv.

Cases: S1002/UIC60 (1435/1360, r0 0.46) and S1002CN/CN60 (1435/1353, r0 0.43), rails 1:40,
dy -8..+10 mm (1 mm), yaw -25, 0, +25 mrad, every contact point of the right wheel under a
83.3 kN wheel load (shared by the points), mu 0.5, E 206 GPa, nu 0.28; creepages: the
kinematic ones (vx = 83.3 m/s, free rolling at r0) and the same scaled by 0.2 (the partial-slip
range, where the patch shape matters most). Reference: the exact solver on the asymmetric gap
with about 49 cells per side. Error of a model: max(|dFx|, |dFy|) / (mu Fn).

The simplified theory's own error (its "floor": Hertz + FASTSIM against the exact solver on
the point's ELLIPTIC gap, same load and creepages) does not depend on the patch shape, so no
shape switch can remove it; the switch is calibrated on the error a model adds beyond it:
t1 = 0.9 x the smallest measure at which Hertz + FASTSIM exceeds floor + 2 %, t2 = 0.9 x the
smallest (above t1) at which KP does; blend half-widths 15 % of each. Cases whose reference did
not converge are listed but not used.
The cases run on the benchmark engine (wrdyn.bench: a Dask LocalCluster, or --scheduler,
--workers 0) and are kept in benchmarks/out/calibration.sqlite as they finish (--resume).
Run: python benchmarks/calibrate_switch.py   (about 15 s on 2 cores, warm numba cache)
"""
import argparse
import csv
import json
from pathlib import Path

import numpy as np

from wrdyn.bench import Store, run_all
from wrdyn.bench.calibration import TOL, case_list, solve

ROOT = Path(__file__).resolve().parents[1]
JOB = "calibration"


def run(quick=False, workers=None, scheduler=None, resume=False):
    """Every case on the benchmark engine (Dask LocalCluster by default), kept in
    benchmarks/out/calibration.sqlite as it finishes (resume: only the missing ones)."""
    cases = case_list(quick)
    tasks = {json.dumps(c): c for c in cases}
    with Store(ROOT / "benchmarks" / "out" / "calibration.sqlite") as store:
        if not resume:
            store.clear(JOB)
        return run_all(JOB, solve, tasks, store, workers, scheduler, desc="calibration cases")


def usable(rows):
    """Cases whose reference converged."""
    return [r for r in rows if r["ref_status"] == "ok"]


def choose(rows):
    rows = usable(rows)
    nu = np.array([r["nonellipticity"] for r in rows])
    fl = np.array([r["floor"] for r in rows])
    e_hf = np.array([r["err_hertz_fastsim"] for r in rows]) - fl
    e_kp = np.array([r["err_kp"] for r in rows]) - fl
    bad_hf = nu[e_hf > TOL]
    t1 = 0.9 * bad_hf.min() if bad_hf.size else nu.max()
    bad_kp = nu[(e_kp > TOL) & (nu >= t1)]
    t2 = 0.9 * bad_kp.min() if bad_kp.size else max(nu.max() * 1.1, t1 * 1.5)
    t2 = max(t2, t1 * 1.2)
    return t1, 0.15 * t1, t2, 0.15 * t2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="4 mm steps, two yaws")
    ap.add_argument("--workers", type=int, default=None, help="Dask workers (default one per core; 0 = here)")
    ap.add_argument("--scheduler", default=None, help="a running Dask scheduler's address")
    ap.add_argument("--resume", action="store_true", help="keep the cases already stored")
    a = ap.parse_args()
    quick = a.quick
    rows = run(quick, a.workers, a.scheduler, a.resume)
    t1, w1, t2, w2 = choose(rows)
    out = ROOT / "models" / "switch"
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "calibration.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    rows_all = rows
    rows = usable(rows)
    nu = np.array([r["nonellipticity"] for r in rows])
    chosen = np.where(nu < t1, "hertz-fastsim", np.where(nu < t2, "kp", "exact"))
    err = np.array([r["err_hertz_fastsim"] if c == "hertz-fastsim" else
                    (r["err_kp"] if c == "kp" else r["err_exact_auto_grid"])
                    for r, c in zip(rows, chosen)])
    summary = {c: int((chosen == c).sum()) for c in ("hertz-fastsim", "kp", "exact")}
    fl = np.array([r["floor"] for r in rows])
    rec = {"thresholds": {"t1": t1, "w1": w1, "t2": t2, "w2": w2},
           "source": "benchmarks/calibrate_switch.py" + (" --quick" if quick else ""),
           "method": __doc__.strip(),
           "cases": len(rows), "chosen": summary,
           "cases_reference_not_converged": len(rows_all) - len(rows),
           "max_error_of_chosen_model_mu_N": float(err.max()),
           "max_error_beyond_floor_mu_N": float((err - fl).max()),
           "max_floor_mu_N": float(fl.max()),
           "cases_over_2pct": int((err > TOL).sum()),
           "cases_over_floor_plus_2pct": int((err - fl > TOL).sum()),
           "table": "models/switch/calibration.csv"}
    with open(out / "thresholds.json", "w") as fh:
        json.dump(rec, fh, indent=1)
    print(f"{len(rows_all)} cases, {len(rows)} with a converged reference; floor up to "
          f"{fl.max()*100:.2f} %; beyond the floor: max {(err - fl).max()*100:.2f} %, "
          f"{(err - fl > TOL).sum()} over 2 %")
    print(f"{len(rows)} cases; t1 = {t1:.4f} (+-{w1:.4f}), t2 = {t2:.4f} (+-{w2:.4f}); chosen "
          f"{summary}; max error of the chosen model {err.max()*100:.2f} % of mu N; "
          f"{(err > TOL).sum()} cases over 2 %")
    print(f"{'setup':14s} {'dy':>5s} {'yaw':>5s} pt  sc  {'nonell':>7s} {'asym':>6s} {'width':>6s} "
          f"{'curv':>6s}  err%: {'floor':>6s} {'HF':>6s} {'KP':>6s} {'EX28':>6s}  ref")
    for r in rows_all:
        print(f"{r['setup']:14s} {r['dy_mm']:5.0f} {r['yaw_mrad']:5.0f} {r['point']:2d} "
              f"{r['creep_scale']:3.1f} {r['nonellipticity']:7.3f} {r['asym']:6.3f} {r['width']:6.3f} "
              f"{r['curv']:6.3f}        {r['floor']*100:6.2f} {r['err_hertz_fastsim']*100:6.2f} {r['err_kp']*100:6.2f} "
              f"{r['err_exact_auto_grid']*100:6.2f}  {r['ref_status']}")


if __name__ == "__main__":
    main()
