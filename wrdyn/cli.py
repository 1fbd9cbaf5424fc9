"""The ``wrdyn`` command.

Units: inputs whose names end in ``-mm`` / ``-mrad`` are in millimetres / milliradians for
convenience; everything printed as JSON is SI (m, rad, N, Pa; spin creepage 1/m).
"""
import argparse
import json
import sys

import numpy as np

from .cli_common import Parser, range_mm as _range_mm, wheelset as _wheelset, \
    wheelset_args as _wheelset_args
from .errors import WrdynError

def _point_dict(p):
    return {"y_wheel": p.y_wheel, "y_rail": p.y_rail, "z_rail": p.z_rail, "x": p.x, "y": p.y,
            "z": p.z, "contact_angle": p.contact_angle, "rolling_radius": p.rolling_radius,
            "A": p.A, "B": p.B, "gap": p.gap, "theta": p.theta}


def cmd_geometry(a):
    ws = _wheelset(a)
    dys = a.sweep_dy_mm if a.sweep_dy_mm is not None else np.array([a.dy_mm * 1e-3])
    yaw = a.yaw_mrad * 1e-3
    rows = []
    for dy in dys:
        cg = ws.contact_geometry(dy, yaw)
        rows.append({"dy": float(dy), "yaw": yaw, "roll": cg.roll, "zc": cg.zc,
                     "rolling_radius_difference": cg.rolling_radius_difference,
                     "left": [_point_dict(p) for p in cg.left],
                     "right": [_point_dict(p) for p in cg.right]})
    if a.json:
        json.dump(rows if len(rows) > 1 else rows[0], sys.stdout, indent=1)
        print()
        return 0
    print(f"{ws.wheel.name} on {ws.rail.name}, gauge {ws.gauge} m, back-to-back {ws.back_to_back} m, "
          f"r0 {ws.nominal_radius} m, inclination {ws.rail_inclination:.4f}, yaw {a.yaw_mrad} mrad")
    print(" dy[mm] roll[mrad] dr[mm] side  y_wheel[mm] y_rail[mm] angle[deg] r[mm]     A[1/m]  B[1/m]  gap[um]")
    for r in rows:
        first = True
        for side in ("left", "right"):
            for p in r[side]:
                lead = f"{r['dy']*1e3:7.2f} {r['roll']*1e3:9.4f} {r['rolling_radius_difference']*1e3:7.3f}" \
                    if first else " " * 25
                first = False
                print(f"{lead} {side:5s} {p['y_wheel']*1e3:9.2f} {p['y_rail']*1e3:10.2f} "
                      f"{np.degrees(p['contact_angle']):9.2f} {p['rolling_radius']*1e3:9.3f} "
                      f"{p['A']:8.3f} {p['B']:7.3f} {p['gap']*1e6:8.2f}")
    return 0


def cmd_conicity(a):
    ws = _wheelset(a)
    print(" amplitude[mm]  tan(gamma_e)[-]   (EN 15302 linear regression)")
    for amp in a.amplitude_mm:
        print(f" {amp:12.2f}  {ws.equivalent_conicity(amp * 1e-3):14.4f}")
    return 0


def build_parser():
    p = Parser(
        prog="wrdyn",
        description="wheel-rail rolling contact for railway vehicle dynamics.\n\n"
                    "Units: SI everywhere (m, rad, N, Pa, s; spin creepage 1/m), except options "
                    "whose names say otherwise (--dy-mm in millimetres, --yaw-mrad in milliradians). "
                    "Track axes: x forward, y right, z up; dy > 0 moves the wheelset to the right; "
                    "yaw > 0 turns its forward axis toward +y (clockwise seen from above).",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    g = sub.add_parser("geometry", help="contact points of a wheelset position (table or JSON, SI)",
                       description="Contact points of both wheels: position on wheel and rail [mm in the "
                                   "table, m in JSON], contact angle, rolling radius, curvatures A, B [1/m].")
    _wheelset_args(g)
    g.add_argument("--dy-mm", type=float, default=0.0, help="lateral shift [mm] (%(default)s)")
    g.add_argument("--sweep-dy-mm", type=_range_mm, default=None, metavar="START:STOP:STEP",
                   help="lateral shifts [mm], one row per position (e.g. -3:7:1, the seed's Figure 4)")
    g.add_argument("--yaw-mrad", type=float, default=0.0, help="yaw angle [mrad] (%(default)s)")
    g.add_argument("--json", action="store_true", help="JSON output in SI units")
    g.set_defaults(func=cmd_geometry)
    c = sub.add_parser("conicity", help="equivalent conicity for lateral amplitudes (EN 15302)")
    _wheelset_args(c)
    c.add_argument("--amplitude-mm", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0, 5.0],
                   help="lateral amplitudes [mm]")
    c.set_defaults(func=cmd_conicity)
    from .cli_contact import add_parser as add_contact
    add_contact(sub, _wheelset_args, _range_mm)
    from .cli_fmu import add_parser as add_fmu
    add_fmu(sub, _wheelset_args)
    from .cli_paper import add_parser as add_paper
    add_paper(sub)
    from .cli_simulate import add_parser as add_simulate
    add_simulate(sub, _wheelset_args)
    from .cli_bench import add_parser as add_bench
    add_bench(sub)
    return p


def _glue_ranges(argv):
    """Let ``--sweep-dy-mm -3:7:1`` through (argparse takes '-3:7:1' for an option)."""
    out = []
    it = iter(argv)
    for tok in it:
        if tok.startswith("--sweep-") and "=" not in tok:
            nxt = next(it, None)
            out.append(tok if nxt is None else f"{tok}={nxt}")
        else:
            out.append(tok)
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        args = build_parser().parse_args(_glue_ranges(argv))
        return args.func(args)
    except WrdynError as e:
        print(f"wrdyn: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
