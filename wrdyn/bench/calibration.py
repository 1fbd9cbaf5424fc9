"""The switch's calibration on the benchmark's wheel-rail banks (benchmarks/calibrate_switch.py).

Data: the bank's point cases of the calibration scenarios (S1002/UIC60 and S1002CN/CN60,
dy -8..+10 mm, yaw -25..+25 mrad, kinematic creepages at 30 m/s and 0.2 of them, 80 kN,
mu 0.3; wrdyn.bench.scenarios), each solved by the candidate tiers (TIERS) and by the
reference (the grid-converged exact solution, wrdyn.contact.convergence; before issue 23 the
exact solver refined 1.75 times). The tangent and curve distributions are kept out of the
calibration: they are where the targets are measured. The exact tier is auto's: the second
order on the fitted 16-cell grid (chosen with benchmarks/exact_grids.py).

Rule (the accuracy rule: within TOL = 2 % of mu N of the exact solver): t1 is 0.9 times the
largest measure below which the Hertz tier is within TOL on at least SHARE of the cases;
the KP tier gets the band [t1, t2) only if it is within TOL on at least SHARE of the cases in
a band of at least MIN_BAND cases above t1 (t2 = 0.9 times the band's upper end), else
t2 = t1 (no KP tier: Hertz and the exact solver blend at t1). Blend half-widths: 15 %.
"""
import numpy as np

from .report import force_error
from .strategies import BUILTIN

TOL = 2.0           # % of mu N
SHARE = 0.97        # of the cases a tier must be within TOL on
MIN_BAND = 10
SCENARIOS = ("s1002-uic60", "s1002cn-cn60")
TIERS = {"hertz": "hertz-carter-strips-table", "kp": "kp-carter-strips-table-24",
         "exact": "exact-fitted-2nd-16"}
TANGENTIAL = {"hertz": "carter-strips-table", "kp": "carter-strips-table"}
RESOLUTION = {"kp": 24, "exact": 16, "exact_grid": "fitted",   # the exact tier: issue 23,
              "exact_discretisation": "second-order"}          # benchmarks/exact_grids.py


def rows(scenarios, stored):
    """One row per calibration case with a converged reference: measure, each tier's force
    error [% of mu N] and cost [us]."""
    keys = {t: BUILTIN[n].key for t, n in TIERS.items()}
    out = []
    for sc in scenarios:
        for k, c in sc.cases.items():
            v = stored.get(k)
            if not v or v.get("ref", {}).get("status") != "ok":
                continue
            ms = {t: v.get(key) for t, key in keys.items()}
            if any(m is None or "error" in m or m["status"] != "ok" for m in ms.values()):
                continue
            r = {"case": k, "dy_mm": round(c["dy"] * 1e3, 3), "yaw_mrad": round(c["yaw"] * 1e3, 3),
                 "point": c["point"], "creep_scale": c["creep_scale"],
                 "nonellipticity": ms["kp"].get("nonellipticity")}
            for t, m in ms.items():
                r[f"err_{t}"] = force_error(m, v["ref"], c["mu"])
                r[f"cost_{t}_us"] = m["cost_us"]
            out.append(r)
    return out


def _largest_good(ne, err, lo=-np.inf):
    """The largest t > lo such that err < TOL on >= SHARE of the cases with lo <= ne < t
    (None if no such band of MIN_BAND cases)."""
    order = np.argsort(ne)
    ne, err = ne[order], err[order]
    sel = ne >= lo
    ne, err = ne[sel], err[sel]
    best = None
    for n in range(MIN_BAND, len(ne) + 1):
        if np.mean(err[:n] < TOL) >= SHARE:
            best = ne[n] if n < len(ne) else ne[-1] * 1.1
    return best


def choose(table):
    """(t1, w1, t2, w2) by the rule of the module docstring."""
    ne = np.array([r["nonellipticity"] for r in table])
    top = _largest_good(ne, np.array([r["err_hertz"] for r in table]))
    t1 = 0.9 * top if top is not None else 0.0
    band = _largest_good(ne, np.array([r["err_kp"] for r in table]), lo=t1)
    t2 = max(0.9 * band, t1) if band is not None else t1
    return t1, 0.15 * t1, t2, 0.15 * t2


def tier_of(ne, thr):
    t1, _, t2, _ = thr
    return np.where(ne < t1, "hertz", np.where(ne < t2, "kp", "exact"))
