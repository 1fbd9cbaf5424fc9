"""Check: the vehicle dynamics against quasi-static rigid-body balances (issue 26, item 1).

1. Steady curving of the Manchester vehicle, Hertz + FASTSIM: a left curve R = 1000 m,
   100 mm cant over 1.5 m, 40 m/s (0.94 m/s^2 cant deficiency). The run starts from
   ``dyn.quasi_static`` (so no sway transient is left) and the means are taken over its
   second half. Checked (wrdyn.dynamics.statics):
   - the sum of wheel forces against M (g cos c + V^2/R sin c)            (0.2 %)
   - the wheels' roll moment about the track centre line against the balance
     sum m_i (a_y h_i + a_n (y_i + off_i)) + sum I_yy (V/r0)(V/R)          (3 %)
   - the car body's lean against (k_phi - m g h) dphi = -m a_y h + m g h phi_f  (3 %)
   Also printed: b sum(Q_outer - Q_inner) and the balance's form without curve offsets (the
   issue's), for comparison. With --long it also runs the issue's scenario as stated (7 s from rest, means over the last
   2 s), whose car body still sways.
2. The Manchester bogie's hunting at 75 m/s (started at 5 mm): the load transfer Q_R - Q_L
   on the contact constraint against elastic contact (normal="elastic", ROS2) started in the
   same state, both averaged over 20 ms (the elastic run's undamped ~200 Hz wheel-on-rail
   vibration), over the last second; RMS and largest difference in % of the static wheel
   load, with and without the wheelset's lateral inertia in the constraint's roll balance.

Run: python benchmarks/check_dynamics_physics.py [--long] [--hunting-time 4]
"""
import argparse
import time

import numpy as np

from wrdyn import dynamics as dyn
from wrdyn.dynamics import statics as st

V, R, CANT = 40.0, 1000.0, 0.1


def means_of(r, t_from):
    sel = r.t >= t_from
    return {n: float(np.mean(r[n][sel])) for n in r.names}, sel


def steady_curve(t_end=1.5, from_rest=False):
    m = dyn.preset("manchester-vehicle", contact="hertz-fastsim")
    track = dyn.Track(radius=R, cant=CANT)
    q = None if from_rest else dyn.quasi_static(m, V, track)
    t0 = time.perf_counter()
    r = dyn.simulate(m, speed=V, t_end=t_end, track=track, initial=q, method="rk4", dt=2e-3)
    wall = time.perf_counter() - t0
    means, sel = means_of(r, t_end - (2.0 if from_rest else t_end / 2))
    a_y, a_n = st.accelerations(V, R, CANT)
    mass = sum(b[0] for b in m.assembly.bodies)
    wheels = [m.wheelset_prefix(w) for w in range(len(m.assembly.wheelsets))]
    fz = sum(means[p + s + ".Fz"] for p in wheels for s in ("left", "right"))
    moment = st.wheel_load_moment(m, means, R)
    balance = st.roll_balance(m, means, V, R, CANT)
    lean, phi_f = st.body_lean(m, means, V, R, CANT)
    b = float(m.assembly.wheelsets[0][5])
    return dict(wall=wall, fz=fz, fz_ref=mass * a_n, moment=moment, balance=balance,
                plain=st.roll_balance(m, means, V, R, CANT, offsets=False),
                b_dq=sum(b * (means[p + "right.Q"] - means[p + "left.Q"]) for p in wheels),
                lean=means["body.roll"] - phi_f, lean_ref=lean,
                sway=float(np.std(r["body.roll"][sel])), body_y=means["body.y"])


def smooth(y, n=20):
    """20-sample (20 ms) moving average: the elastic run's 200 Hz vibration averaged out."""
    return np.convolve(y, np.ones(n) / n, mode="same")


def hunting(t_end=3.0, speed=75.0, window=1.0):
    """Constraint and elastic runs of the bogie from the same state (ws1 at 5 mm; the
    elastic wheelsets at the constraint's roll and height plus their static penetration)."""
    mc = dyn.preset("manchester-bogie", contact="hertz-fastsim")
    t0 = time.perf_counter()
    rc = dyn.simulate(mc, speed=speed, t_end=t_end, initial={"ws1.y": 5e-3}, method="rk4",
                      dt=1e-3)
    wc = time.perf_counter() - t0
    me = dyn.preset("manchester-bogie", contact="hertz-fastsim", normal="elastic")
    q = dyn.quasi_static(me, speed, dyn.Track())
    for w in ("ws1.", "ws2."):
        q[w + "z"] += rc[w + "z"][0]
        q[w + "roll"] = rc[w + "roll"][0]
    q["ws1.y"] = 5e-3
    t0 = time.perf_counter()
    re = dyn.simulate(me, speed=speed, t_end=t_end, initial=q, rtol=1e-4, dt_out=1e-4)
    we = time.perf_counter() - t0
    q0 = mc.static_wheel_load_total / 4
    r0, b = mc.assembly.wheelsets[0][6], mc.assembly.wheelsets[0][5]
    sel = rc.t >= t_end - window
    rows = []
    for k, w in enumerate(("ws1.", "ws2.")):
        mass = mc.assembly.bodies[1 + k][0]
        dq = rc[w + "right.Q"] - rc[w + "left.Q"]
        ydd = np.gradient(rc[w + "vy"], rc.t)
        dq_e = np.interp(rc.t, re.t, smooth(re[w + "right.Fz"] - re[w + "left.Fz"], 200))
        new = (smooth(dq) - dq_e)[sel] / q0
        old = (smooth(dq + r0 * mass * ydd / b) - dq_e)[sel] / q0
        sel_e = re.t >= t_end - window
        dq_es = smooth(re[w + "right.Fz"] - re[w + "left.Fz"], 200)[sel_e]
        rows.append(dict(ws=w[:-1], amplitude=0.5 * float(np.ptp(rc[w + "dy_rail"][sel])),
                         amplitude_e=0.5 * float(np.ptp(re[w + "dy_rail"][sel_e])),
                         dq_amp=0.5 * float(np.ptp(smooth(dq)[sel])) / q0,
                         dq_amp_old=0.5 * float(np.ptp(smooth(dq + r0 * mass * ydd / b)[sel])) / q0,
                         dq_amp_e=0.5 * float(np.ptp(dq_es[10:-10])) / q0,
                         inertia=float(np.max(np.abs(r0 * mass * ydd[sel] / b))) / q0,
                         rms=float(np.sqrt(np.mean(new ** 2))), max=float(np.max(np.abs(new))),
                         rms_old=float(np.sqrt(np.mean(old ** 2))),
                         max_old=float(np.max(np.abs(old)))))
    return rows, wc, we


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--long", action="store_true", help="also the 7 s run from rest")
    ap.add_argument("--hunting-time", type=float, default=3.0, help="s of hunting run")
    a = ap.parse_args()
    rows = [("quasi-static start, 1.5 s", steady_curve())]
    if a.long:
        rows.append(("from rest, 7 s, last 2 s", steady_curve(7.0, from_rest=True)))
    print(f"{'steady curve':28s} {'sum Fz/ref-1':>13s} {'moment/bal-1':>13s} {'lean/ref-1':>11s}"
          f" {'bal kNm':>8s} {'b dQ kNm':>9s} {'no-off kNm':>10s} {'sway mrad':>9s} {'wall s':>7s}")
    for name, c in rows:
        print(f"{name:28s} {c['fz'] / c['fz_ref'] - 1:13.2e} {c['moment'] / c['balance'] - 1:13.4f}"
              f" {c['lean'] / c['lean_ref'] - 1:11.4f} {c['balance'] / 1e3:8.1f} {c['b_dq'] / 1e3:9.1f}"
              f" {c['plain'] / 1e3:10.1f}"
              f" {c['sway'] * 1e3:9.2f} {c['wall']:7.1f}")
    rows, wc, we = hunting(a.hunting_time)
    print(f"\nbogie at 75 m/s, last 1 s of {a.hunting_time:g} s: load transfer Q_R - Q_L on the "
          f"constraint against elastic contact (20 ms means), % of the static wheel load")
    inertia = "r0 m y''/b"
    print(f"{'wheelset':9s} {'cycle mm':>8s} {inertia:>11s} {'rms':>6s} {'max':>6s} "
          f"{'rms w/o inertia':>15s} {'max w/o':>8s}")
    for h in rows:
        print(f"{h['ws']:9s} {h['amplitude'] * 1e3:8.2f} {100 * h['inertia']:11.2f} {100 * h['rms']:6.2f}"
              f" {100 * h['max']:6.2f} {100 * h['rms_old']:15.2f} {100 * h['max_old']:8.2f}")
    print("the same cycle's amplitudes (the runs drift apart in phase, so compare amplitudes too):")
    print(f"{'wheelset':9s} {'dy mm':>6s} {'dy el. mm':>9s} {'dQ amp %':>9s} {'w/o inertia':>11s} {'elastic':>8s}")
    for h in rows:
        print(f"{h['ws']:9s} {h['amplitude'] * 1e3:6.2f} {h['amplitude_e'] * 1e3:9.2f}"
              f" {100 * h['dq_amp']:9.2f} {100 * h['dq_amp_old']:11.2f} {100 * h['dq_amp_e']:8.2f}")
    print(f"wall: constraint {wc:.1f} s, elastic {we:.1f} s")

if __name__ == "__main__":
    main()
