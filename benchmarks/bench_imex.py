"""Benchmark: the imex integrator (one contact solve per step) against the RK4 default, per
contact model and vehicle, in one process (issue 22's matrix).

Scenarios: the S1002/UIC60 wheelset (bench_dynamics' wheelset) on tangent track with ERRI-low
irregularities (seed 1) at 30 m/s from a 2 mm offset; the Manchester bogie entering a 600 m
curve with 100 mm cant at 120 km/h (20 m of tangent, 40 m transition: flange contact); the
Manchester vehicle on tangent ERRI-low track at 55 m/s. Hertz + FASTSIM runs 2 s (vehicle 1 s),
KP, exact and auto 0.2 s (the bogie 0.3 s on a curve whose 5 m transition starts at once). Each row: wall time and real-time factor (median of 3 for Hertz +
FASTSIM, else 1 run), contact solves per wheel per simulated second, and the deviation against
the reference, RK4 at 0.5 ms with every stage solved (same model and geometry table): the
largest lateral and yaw difference over the largest lateral and yaw displacement, and the
largest Y/Q against the reference's (the worst wheel's maxima, relative to the largest).

Run: python benchmarks/bench_imex.py [--models hertz-fastsim,kp,exact,auto] [--cases wheelset,bogie,vehicle] [--ramp]
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from timing import reference_workload  # noqa: E402

import wrdyn  # noqa: E402
from wrdyn import dynamics as dyn  # noqa: E402

TARGET_RTF = {("wheelset", "hertz-fastsim"): 200.0, ("bogie", "hertz-fastsim"): 50.0,
              ("vehicle", "hertz-fastsim"): 20.0, ("wheelset", "auto"): 0.25,
              ("bogie", "auto"): 0.1}


def case(name, contact):
    """(model, speed [m/s], track, t_end [s], initial state, lateral and yaw channels)."""
    short = contact != "hertz-fastsim"
    if name == "wheelset":
        ws = wrdyn.Wheelset("S1002", "UIC60", nominal_radius=0.46)
        m = dyn.WheelsetModel(wheelset=ws, mass=1250.0, yaw_inertia=700.0, ky=1e6, kyaw=5e6,
                              axle_load=160e3, contact=contact, mu=0.3, geometry="table",
                              fastsim_cells=20)
        t_end = 0.2 if short else 2.0
        irr = dyn.Irregularity.generate("erri-low", length=30.0 * t_end + 100.0, seed=1)
        return m, 30.0, dyn.Track(irregularity=irr), t_end, {"y": 2e-3}, "y", "yaw"
    if name == "bogie":
        m = dyn.preset("manchester-bogie", contact=contact)
        t_end = 0.3 if short else 2.0
        # the short runs: a 5 m transition from the start (the curve reached in 0.15 s)
        tr = dyn.Track(radius=600.0, cant=0.1, lead=0.0 if short else 20.0,
                       transition=5.0 if short else 40.0)
        return m, 120 / 3.6, tr, t_end, {}, "ws1.y", "ws1.yaw"
    m = dyn.preset("manchester-vehicle", contact=contact)
    t_end = 0.2 if short else 1.0
    irr = dyn.Irregularity.generate("erri-low", length=55.0 * t_end + 100.0, seed=1)
    return m, 55.0, dyn.Track(irregularity=irr), t_end, {"ws1.y": 2e-3}, "ws1.y", "ws1.yaw"


def deviation(a, b, name):
    t = np.linspace(0.0, min(a.t[-1], b.t[-1]), 4001)
    ya, yb = np.interp(t, a.t, a[name]), np.interp(t, b.t, b[name])
    return float(np.max(np.abs(ya - yb)) / max(np.max(np.abs(yb)), 1e-12))


def sliding_mean(r, key, V, window=2.0):
    """Y/Q as EN 14363 assesses it: the sliding mean over 2 m of track (window [m], V [m/s]),
    on a 0.25 ms resampling of the records. The raw signal's largest value is not converged
    at the reference's step: on the Manchester vehicle (55 m/s) RK4 at 0.5 and 0.25 ms give
    maxima 11.6 % apart (spikes where the table's contact points jump); their 2 m means agree."""
    t = np.arange(0.0, r.t[-1], 2.5e-4)
    x = np.interp(t, r.t, r[key])
    n = max(1, int(round(window / V / 2.5e-4)))
    return np.convolve(x, np.ones(n) / n, mode="valid") if len(x) >= n else x


def yq_deviation(a, b, V=None):
    """The largest Y/Q of the run against the reference's, per wheel: the worst relative
    difference of the maxima (the 2 m sliding mean's with V [m/s], else the raw signal's)."""
    keys = [k for k in b.names if k.endswith(".YQ")]
    f = (lambda r, k: r[k]) if V is None else (lambda r, k: sliding_mean(r, k, V))
    big = max(float(np.max(f(b, k))) for k in keys)
    return max(abs(float(np.max(f(a, k))) - float(np.max(f(b, k)))) for k in keys) / max(big, 1e-12)


def timed(m, V, tr, t_end, init, repeat, **kw):
    dyn.simulate(m, speed=V, t_end=min(t_end, 0.01), track=tr, initial=init, **kw)   # compile
    walls, r = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = dyn.simulate(m, speed=V, t_end=t_end, track=tr, initial=init, **kw)
        walls.append(time.perf_counter() - t0)
    return float(np.median(walls)), r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="hertz-fastsim,kp,exact,auto")
    ap.add_argument("--cases", default="wheelset,bogie,vehicle")
    ap.add_argument("--ramp", action="store_true",
                    help="also the Manchester bogie's nonlinear critical speed by the speed ramp "
                         "(110 -> 20 m/s over 20 s, Hertz + FASTSIM), RK4 against imex")
    a = ap.parse_args()
    print(f"reference workload (20 numpy 200x200 products): {reference_workload() * 1e3:.1f} ms")
    print(f"{'case':9s} {'model':14s} {'method':6s} {'sim s':>6s} {'wall s':>8s} {'RTF':>8s} "
          f"{'target':>7s} {'solves/s':>9s} {'steps':>6s} {'rej':>5s} {'dev y':>7s} "
          f"{'dev yaw':>8s} {'dev Y/Q':>8s} {'Y/Q 2 m':>8s}", flush=True)
    for name in a.cases.split(","):
        for contact in a.models.split(","):
            m, V, tr, t_end, init, cy, cyaw = case(name, contact)
            rep = 3 if contact == "hertz-fastsim" else 1
            _, ref = timed(m, V, tr, t_end, init, 1, method="rk4", dt=5e-4)
            for method in ("rk4", "imex"):
                wall, r = timed(m, V, tr, t_end, init, rep, method=method)
                tgt = TARGET_RTF.get((name, contact)) if method == "imex" else None
                print(f"{name:9s} {contact:14s} {method:6s} {t_end:6.2f} {wall:8.3f} "
                      f"{t_end / wall:8.2f} {'' if tgt is None else f'{tgt:7.2f}':>7s} "
                      f"{r.info['solves_per_wheel_s']:9.0f} {r.info['steps']:6d} "
                      f"{r.info['rejected']:5d} {deviation(r, ref, cy):7.2%} "
                      f"{deviation(r, ref, cyaw):8.2%} {yq_deviation(r, ref):8.2%} "
                      f"{yq_deviation(r, ref, V):8.2%}", flush=True)
    if a.ramp:
        m = dyn.preset("manchester-bogie", contact="hertz-fastsim")
        out = {}
        for method in ("rk4", "imex"):
            t0 = time.perf_counter()
            b = dyn.bifurcation(m, v_start=110.0, v_end=20.0, duration=20.0, y0=5e-3,
                                method=method)
            out[method] = b["critical_speed"]
            print(f"bogie ramp critical speed, {method}: {b['critical_speed']:.2f} m/s "
                  f"({time.perf_counter() - t0:.1f} s wall)", flush=True)
        print(f"imex / rk4 = {out['imex'] / out['rk4']:.4f}")


if __name__ == "__main__":
    main()
