"""``wrdyn simulate``: a wheelset, bogie or vehicle run on track; CSV, summary.json, PNGs."""
import json
import os

import numpy as np

from ..errors import WrdynError

PRESETS = ("wheelset", "manchester-bogie", "manchester-vehicle")
CONTACTS = ("auto", "hertz-fastsim", "kp", "exact")


def add_parser(sub, wheelset_args):
    p = sub.add_parser(
        "simulate", help="time-domain run of a wheelset, bogie or vehicle (CSV, JSON, PNG)",
        description="Time-domain simulation with the contact models in the loop, compiled end to "
                    "end. Writes DIR/timeseries.csv (t [s] and every channel in SI: m, rad, N, N m; "
                    "forces from the rails on the wheelsets in track axes), DIR/summary.json "
                    "(maxima, hunting detected, Y/Q against Nadal's limit, track shift force against "
                    "Prud'homme's, wear numbers T gamma [N], events) and DIR/*.png. The wheelset "
                    "preset is the suspended wheelset of the textbook check (1250 kg, 700 kg m^2, "
                    "ky 1 MN/m, kyaw 5 MN m/rad, 160 kN axle load) on the wheelset options below; "
                    "the Manchester presets are vehicle 1 of Iwnicki (1998) on S1002/UIC60.")
    p.add_argument("--preset", choices=PRESETS, default=None,
                   help="model (wheelset unless --vehicle is given)")
    p.add_argument("--vehicle", default=None, metavar="FILE",
                   help="a vehicle file (TOML or JSON, schema in docs/vehicles.md) instead of a preset")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="overrides",
                   help="change one parameter of the preset or vehicle file, in its units (SI), "
                        "e.g. --set primary.kx=1.5e7 --set contact.mu=0.4 (repeatable; keys in "
                        "docs/vehicles.md; a wrong key lists the valid ones)")
    p.add_argument("--speed-kmh", type=float, default=100.0, help="speed [km/h] (%(default)s)")
    p.add_argument("--speed-end-kmh", type=float, default=None,
                   help="ramp the speed linearly to this [km/h] over the run; a ramp-down also "
                        "writes bifurcation.png (amplitude relative to the rails against speed) and "
                        "the nonlinear critical speed [m/s] to summary.json")
    p.add_argument("--time", type=float, default=5.0, help="simulated time [s] (%(default)s)")
    p.add_argument("--track", choices=("tangent", "curve"), default="tangent",
                   help="layout (%(default)s)")
    p.add_argument("--curve-radius", type=float, default=1000.0,
                   help="curve radius [m], > 0 curves left (%(default)s; --track curve)")
    p.add_argument("--cant-mm", type=float, default=0.0,
                   help="cant (outer rail superelevation) [mm] (%(default)s)")
    p.add_argument("--transition", type=float, default=0.0,
                   help="clothoid length [m] after --lead [m] of tangent (%(default)s)")
    p.add_argument("--lead", type=float, default=0.0, help="tangent before the curve [m] (%(default)s)")
    p.add_argument("--irregularity", default="none",
                   help="none, a spectrum (fra1..fra6, erri-low, erri-high) or a CSV file with "
                        "columns s, alignment, vertical, cross_level, gauge [m] (%(default)s)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the irregularity (%(default)s)")
    p.add_argument("--contact", choices=CONTACTS, default=None,
                   help="contact model (default: the vehicle's [contact] model; the presets: auto)")
    p.add_argument("--geometry", choices=("table", "online"), default=None,
                   help="contact geometry from the cached dy x yaw table or solved each call "
                        "(default: the vehicle's, table)")
    p.add_argument("--mu", type=float, default=None,
                   help="friction coefficient (default: the vehicle's; the presets: 0.3)")
    p.add_argument("--method", choices=("auto", "rk4", "dopri5", "ros2", "imex"), default="auto",
                   help="integrator (%(default)s): rk4 fixed step, every stage solves the "
                        "contact; dopri5 and ros2 adaptive; imex adaptive with one contact "
                        "solve per step and the creep forces implicit (docs/dynamics.md); "
                        "summary.json's info counts the contact solves per wheel per second")
    p.add_argument("--dt", type=float, default=None,
                   help="RK4 step, or the adaptive methods' first step [s] (RK4: 2e-3 or less "
                        "at low speed; imex: 1e-3)")
    p.add_argument("--initial-y-mm", type=float, default=1.0,
                   help="initial lateral offset of the (first) wheelset [mm] (%(default)s)")
    p.add_argument("--stop-on-event", action="store_true",
                   help="end at the first wheel lift, flange climb or derailment")
    p.add_argument("--out", required=True, help="output directory")
    wheelset_args(p)
    p.set_defaults(func=cmd_simulate)
    return p


def overrides(pairs):
    """{key: value} of the ``--set KEY=VALUE`` options (values read as numbers when they are)."""
    from ..dynamics.vehicle_file import parse_value
    out = {}
    for kv in pairs:
        key, eq, value = kv.partition("=")
        if not eq or not key.strip():
            raise WrdynError(f"--set takes KEY=VALUE (e.g. primary.kx=1.5e7), got {kv!r}")
        out[key.strip()] = parse_value(value.strip())
    return out


def model(a):
    """The model of the options --preset / --vehicle, --set and the contact options."""
    from .. import dynamics as dyn
    from .common import wheelset
    if a.vehicle is not None and a.preset is not None:
        raise WrdynError(f"give --preset or --vehicle, not both (got --preset {a.preset} "
                         f"--vehicle {a.vehicle})")
    kw = dict(contact=a.contact, geometry=a.geometry, mu=a.mu, overrides=overrides(a.overrides))
    # the wheelset options, when given, replace the preset's or the file's profiles
    if wheelset_given(a):
        kw["wheelset"] = wheelset(a)
    if a.vehicle is not None:
        return dyn.load_vehicle(a.vehicle, **kw)
    return dyn.preset(a.preset or "wheelset", **kw)


def wheelset_given(a):
    """True when --pair (other than the default) or any wheelset option was given."""
    from ..geometry.pairs import DEFAULT_PAIR
    from .common import WHEELSET_OPTIONS
    return a.pair != DEFAULT_PAIR or any(getattr(a, k, None) is not None for k in WHEELSET_OPTIONS)


def build(a):
    from .. import dynamics as dyn
    m = model(a)
    irr = None
    if a.irregularity != "none":
        v = a.speed_kmh / 3.6
        length = max(v, (a.speed_end_kmh or 0) / 3.6) * a.time + 100.0
        if a.irregularity in dyn.track.SPECTRA:
            irr = dyn.Irregularity.generate(a.irregularity, length=length, seed=a.seed)
        elif os.path.isfile(a.irregularity):
            irr = dyn.Irregularity.read(a.irregularity)
        else:
            raise WrdynError(f"--irregularity must be none, one of {', '.join(dyn.track.SPECTRA)} "
                             f"or a CSV file, got {a.irregularity!r}")
    track = dyn.Track(radius=a.curve_radius if a.track == "curve" else None, cant=a.cant_mm * 1e-3,
                      lead=a.lead, transition=a.transition, irregularity=irr)
    return m, track


def _save(plt, fig, axes, path):
    for x in axes:
        x.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plots(r, m, out):
    from ..plots import _plt
    plt = _plt()
    ws = [m.wheelset_prefix(w) for w in range(len(m.assembly.wheelsets))]
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for p in ws:
        ax[0].plot(r.t, r[p + "y"] * 1e3, label=(p.rstrip(".") or "wheelset"))
        ax[1].plot(r.t, r[p + "yaw"] * 1e3)
    ax[0].set_ylabel("lateral displacement [mm]")
    ax[1].set_ylabel("yaw [mrad]")
    ax[1].set_xlabel("t [s]")
    ax[0].legend(fontsize=8)
    _save(plt, fig, ax, os.path.join(out, "displacements.png"))
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    p = ws[0]
    for side in ("left", "right"):
        ax[0].plot(r.t, r[f"{p}{side}.Fz"] * 1e-3, label=side)
        ax[1].plot(r.t, r[f"{p}{side}.YQ"], label=side)
    ax[1].axhline(r.info["nadal_limit"], ls="--", c="k", label="Nadal limit")
    ax[2].plot(r.t, r[p + "track_shift"] * 1e-3)
    ax[0].set_ylabel(f"{p}Q = Fz [kN]")
    ax[1].set_ylabel("Y/Q [-]")
    ax[2].set_ylabel("track shift force [kN]")
    ax[2].set_xlabel("t [s]")
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=8)
    _save(plt, fig, ax, os.path.join(out, "wheel_forces.png"))


def cmd_simulate(a):
    from .. import dynamics as dyn
    from ..dynamics.analysis import ramp_amplitude, ramp_png, ramp_summary
    os.makedirs(a.out, exist_ok=True)
    m, track = build(a)
    v0 = a.speed_kmh / 3.6
    speed = v0 if a.speed_end_kmh is None else (v0, a.speed_end_kmh / 3.6)
    y0 = "y" if "y" in m.state_names else "ws1.y"
    r = dyn.simulate(m, speed=speed, t_end=a.time, initial={y0: a.initial_y_mm * 1e-3},
                     track=track, method=a.method, dt=a.dt, stop_on_event=a.stop_on_event,
                     progress=True)
    names, tab = r.table()
    np.savetxt(os.path.join(a.out, "timeseries.csv"), tab, delimiter=",", header=",".join(names),
               comments="", fmt="%.9g")
    s = dyn.summary(r)
    w = m.wheelset
    s.update(preset=a.preset, vehicle=a.vehicle, overrides=overrides(a.overrides),
             wheelset=None if w is None else dict(
                 wheel=w.wheel.name, rail=w.rail.name, gauge=w.gauge, back_to_back=w.back_to_back,
                 nominal_radius=w.nominal_radius, rail_inclination=w.rail_inclination,
                 gauge_height=w.gauge_height),
             contact=m.contact_names(), geometry=m.geometry, speed=speed,
             track=dict(kind=a.track, radius=track.radius, cant=track.cant,
                        irregularity=a.irregularity))
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(s, f, indent=1, default=float)
    plots(r, m, a.out)
    extra = ""
    if a.speed_end_kmh is not None:
        name = y0.replace("y", "dy_rail")
        v, amp, crit = ramp_amplitude(r, name, speed[0], speed[1], a.time)
        ramp_png(v, amp, crit, name, os.path.join(a.out, "bifurcation.png"))
        s["ramp"] = ramp_summary(v, amp, crit, speed[0], speed[1], a.time)
        s["ramp_critical_speed"] = crit
        with open(os.path.join(a.out, "summary.json"), "w") as f:
            json.dump(s, f, indent=1, default=float)
        rs = s["ramp"]
        extra = ", bifurcation.png" + (
            f" (hunted during the ramp, up to {rs['max_amplitude_m'] * 1e3:.1f} mm; amplitude "
            f"below 0.2 mm from {crit * 3.6:.0f} km/h = {crit:.2f} m/s)" if crit else
            " (hunted during the whole ramp)" if rs["hunted_during_ramp"] else
            " (no hunting during the ramp)")
    print(f"{a.out}: timeseries.csv ({len(r.t)} rows), summary.json, displacements.png, "
          f"wheel_forces.png{extra}; {r.info['method']}, real-time factor "
          f"{r.info['realtime_factor']:.3g} ({r.info['wall_time']:.2f} s for {r.t[-1] - r.t[0]:.3g} s"
          + (f"; compiled or loaded in {r.info['compile_s']:.0f} s before" if r.info['compile_s'] > 1 else "")
          + ")")
    for name, d in s["wheelsets"].items():
        print(f"  {name}: max |dy| to the rails {d['max_abs_dy_rail'] * 1e3:.2f} mm, hunting {d['hunting']}, "
              f"max Y/Q {max(d['max_YQ_left'], d['max_YQ_right']):.3f} (Nadal {d['nadal_limit']:.2f}), "
              f"max track shift {d['max_track_shift'] * 1e-3:.1f} kN (limit {d['prudhomme_limit'] * 1e-3:.1f})")
    for k, v in r.events.items():
        if v is not None:
            print(f"  event {k} at t = {v[0]:.3f} s on {v[1]}")
    return 0
