"""Manchester contact benchmark, case A-2.2, end to end against CONTACT's reference outputs.

S1002 on UIC60 canted 1:40 in the profile (the benchmark's own profile files, from
../shared/profiles), gauge 1435 mm at 14 mm, back-to-back 1360 mm, r0 = 460 mm, 10 kN per
wheel, mu = 0.3, G = 82 GPa, nu = 0.28, V = 2 m/s; dy 0..10 mm with 1.2 mrad yaw per 0.5 mm and
CONTACT's axle rotation per case (models/benchmarks/manchester_a22.json, transcribed from
CONTACT's examples with their source). wrdyn runs its own geometry (roll from the contact
constraint), its own kinematic creepages and the exact solver, and the table compares, per
wheel: contact position on the rail, contact angle, rolling radius, creepages, forces.

What differs by definition (see ``compare``):
* CONTACT's one combined patch per wheel where two interpenetration areas lie within 4 mm
  (D_COMB) against wrdyn's separate points, and its "contact reference point" (the patch's
  weighted centre, where its creepages are taken) against wrdyn's point of first touch. Where
  CONTACT's patch covers two of wrdyn's points, where wrdyn has two points, or where the patch
  is so lopsided that its centre lies more than 1 mm from the first touch, positions and
  creepages are not comparable; those rows are marked and left out of the targets.
* CONTACT's creepage sign (rail relative to wheel): compared as -CKSI, -CETA, -CPHI.
* CONTACT gives rail positions in the file's own coordinates; this UIC60 file's origin is
  0.184 mm beside its highest point, wrdyn's rail origin (``Profile.datum`` converts).
* CONTACT's contact reference point is the patch's weighted centre, wrdyn's point the first
  touch: the table gives wrdyn's position and angle at both, and its creepages moved to the
  patch's pressure centroid (xi - phi y_c); the targets are judged at the centroid.
* wrdyn's rolling radius is r0 - z_wheel(y_wheel); CONTACT prints none, so its column is that
  of wrdyn's wheel profile at CONTACT's y_wheel.

Run: python benchmarks/manchester_a22.py [--json FILE] [--model exact]
"""
import argparse
import json
from pathlib import Path

import numpy as np

import wrdyn

ROOT = Path(__file__).resolve().parents[1]
REF = ROOT / "models" / "benchmarks" / "manchester_a22.json"
PROFILES = ROOT.parent / "shared" / "profiles"
TARGETS = {"position": 0.5e-3, "angle": 0.05, "creepage": 0.05, "force": 0.03}


def wheelset(profiles=PROFILES):
    ref = json.loads(REF.read_text())["setup"]
    return wrdyn.Wheelset(str(profiles / "MBench_S1002_v3.prw"),
                          str(profiles / "MBench_UIC60_v3.prr"), gauge=ref["gauge"],
                          back_to_back=ref["back_to_back"], nominal_radius=ref["nominal_radius"],
                          rail_inclination=0.0, gauge_height=ref["gauge_height"])


def run(ws, cases=None, model="exact"):
    """wrdyn's rows: one dict per case and wheel."""
    ref = json.loads(REF.read_text())
    su = ref["setup"]
    mat = wrdyn.Material(G=su["G"], nu=su["nu"])
    rows = []
    for c in ref["cases"]:
        if cases is not None and c["case"] not in cases:
            continue
        cg = ws.contact_geometry(c["dy"], c["yaw"])
        cg.creepages(vx=su["speed"], omega=c["omega"])
        for side in ("right", "left"):
            w = wrdyn.solve_wheel(cg, side, su["wheel_load"], mu=su["mu"], material=mat,
                                  model=model, dx=su["dx"], dy=su["dx"])
            pts = []
            for p, r in zip(w.points, w.results):
                # the patch's pressure centroid along y_L (r.y is measured from the point)
                yc = r.pressure_centroid[1] if r.pressure_centroid else 0.0
                pts.append({"y_rail": p.y_rail, "y_wheel": p.y_wheel, "y_centroid": yc,
                            "contact_angle": p.contact_angle, "rolling_radius": p.rolling_radius,
                            "xi": p.creepage[0], "eta": p.creepage[1], "phi": p.creepage[2],
                            "Fn": r.Fn, "Fx": r.Fx, "Fy": r.Fy, "Mz": r.Mz, "area": r.area,
                            "status": r.status})
            rows.append({"case": c["case"], "dy": c["dy"], "yaw": c["yaw"], "side": side,
                         "roll": cg.roll, "roll_ref": c["roll"], "points": pts,
                         "force": w.force.tolist(), "ref": c[side]})
    return rows


def rail_angle(ws, y_rail):
    """Contact angle [rad] (positive toward the flange) of a rigid rail point at y_rail [m]
    (rail profile coordinates): the surface slope plus the rail's cant."""
    return float(np.arctan(ws.rail.slope_at(y_rail)) + ws._rail_pose[0])


def compare(row, ws):
    """The comparison of one wheel: wrdyn's touching point (largest Fn) against CONTACT's patch
    of largest FN, twice: at wrdyn's point of first touch, and at its patch's pressure
    centroid (CONTACT's contact reference point is the patch's weighted centre; its creepages
    are taken there). ``defined`` is False where the two contacts differ by definition."""
    ref_pts = row["ref"]["patches"]
    rp = max(ref_pts, key=lambda p: p["Fn"])
    wp = max(row["points"], key=lambda p: p["Fn"])
    r0 = ws.nominal_radius
    mu_n = 0.3 * rp["Fn"]
    ref_creep = (-rp["cksi"], -rp["ceta"], -rp["cphi"])
    xi, eta, phi = wp["xi"], wp["eta"], wp["phi"]
    yc = wp["y_centroid"]
    y_c = wp["y_rail"] + yc * np.cos(wp["contact_angle"])
    y_ref = rp["y_rail"] + ws.rail.datum[0]
    # CONTACT's forces act on the rail; the wheel's are opposite
    d = {"case": row["case"], "dy": row["dy"], "side": row["side"],
         "n_points": len(row["points"]), "n_patches": len(ref_pts),
         "y_rail": wp["y_rail"], "y_rail_c": y_c, "y_rail_ref": y_ref,
         "angle": wp["contact_angle"], "angle_c": rail_angle(ws, y_c),
         "angle_ref": rp["contact_angle"],
         "r": wp["rolling_radius"], "r_ref": r0 - float(ws.wheel.z_at(rp["y_wheel"])),
         "creep": (xi, eta, phi), "creep_c": (xi - phi * yc, eta, phi), "creep_ref": ref_creep,
         "F": (wp["Fn"], wp["Fx"], wp["Fy"]), "F_ref": (rp["Fn"], -rp["Fx"], -rp["Fs"]),
         "force_err": max(abs(wp["Fx"] + rp["Fx"]), abs(wp["Fy"] + rp["Fs"])) / mu_n,
         # spin moment about CONTACT's reference point (y_L offset from wrdyn's point)
         "Mz": wp["Mz"] + (y_ref - wp["y_rail"]) / np.cos(wp["contact_angle"]) * wp["Fx"],
         "Mz_ref": -rp["Mn"],
         "status": wp["status"]}
    # well defined: one compact patch on both sides, its centre within 1 mm of the first touch
    # (farther, the patch spans the tread-to-gauge jump of S1002/UIC60 and the linear transfer
    # of the creepages across it no longer holds)
    d["defined"] = len(row["points"]) == 1 and len(ref_pts) == 1 and abs(yc) < 1e-3
    d["creep_err"] = creep_err(d["creep_c"], ref_creep)
    d["creep_err_point"] = creep_err(d["creep"], ref_creep)
    return d


def creep_err(w, r):
    """Largest creepage difference, relative to the reference's largest creepage (|xi|, |eta|
    and |phi| times the contact half-width 5 mm)."""
    w, r = np.array(w), np.array(r)
    scale = np.array([1.0, 1.0, 5e-3])
    ref = np.abs(r * scale).max()
    return float(np.abs((w - r) * scale).max() / ref) if ref > 0 else 0.0


def table(rows, ws):
    out = []
    print(f"{'dy':>5} {'side':>5} {'pts':>3} {'y_rail mm: point centroid CONTACT':>33} "
          f"{'angle rad: point centroid CONTACT':>33} {'r mm':>17} {'xi e-3 (centroid)':>17} "
          f"{'eta e-3':>15} {'phi 1/m':>13} {'Fx kN':>13} {'Fy kN':>13} {'dF/muN':>7} {'def':>3}")
    for row in rows:
        d = compare(row, ws)
        out.append(d)
        c, cr = d["creep_c"], d["creep_ref"]
        print(f"{d['dy'] * 1e3:5.1f} {d['side']:>5} {d['n_points']}/{d['n_patches']} "
              f"{d['y_rail'] * 1e3:9.2f} {d['y_rail_c'] * 1e3:9.2f} {d['y_rail_ref'] * 1e3:9.2f}    "
              f"{d['angle']:9.4f} {d['angle_c']:9.4f} {d['angle_ref']:9.4f}    "
              f"{d['r'] * 1e3:8.3f}/{d['r_ref'] * 1e3:8.3f} "
              f"{c[0] * 1e3:8.3f}/{cr[0] * 1e3:8.3f} {c[1] * 1e3:7.3f}/{cr[1] * 1e3:7.3f} "
              f"{c[2]:6.3f}/{cr[2]:6.3f} "
              f"{d['F'][1] / 1e3:6.3f}/{d['F_ref'][1] / 1e3:6.3f} "
              f"{d['F'][2] / 1e3:6.3f}/{d['F_ref'][2] / 1e3:6.3f} {d['force_err']:7.3f} "
              f"{'yes' if d['defined'] else 'no':>3}")
    good = [d for d in out if d["defined"]]
    if good:
        s = summary(good)
        print(f"\nwell-defined rows ({len(good)} of {len(out)}), at wrdyn's patch centroid: "
              f"largest |d position| {s['position'] * 1e3:.2f} mm, |d angle| / angle "
              f"{s['angle']:.3f}, creepage {s['creepage']:.3f}, force {s['force']:.3f} of mu N "
              f"(targets 0.5 mm, 0.05, 0.05, 0.03); at the point of first touch: "
              f"{s['position_point'] * 1e3:.2f} mm, {s['angle_point']:.3f}, "
              f"{s['creepage_point']:.3f}")
    return out


def summary(good):
    """The largest differences over the well-defined rows."""
    return {"position": max(abs(d["y_rail_c"] - d["y_rail_ref"]) for d in good),
            "angle": max(abs(d["angle_c"] / d["angle_ref"] - 1) for d in good),
            "creepage": max(d["creep_err"] for d in good),
            "force": max(d["force_err"] for d in good),
            "position_point": max(abs(d["y_rail"] - d["y_rail_ref"]) for d in good),
            "angle_point": max(abs(d["angle"] / d["angle_ref"] - 1) for d in good),
            "creepage_point": max(d["creep_err_point"] for d in good)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default="exact")
    ap.add_argument("--json", help="write the comparison rows to this file")
    args = ap.parse_args()
    if not PROFILES.exists():
        raise SystemExit(f"needs the benchmark profiles in {PROFILES}")
    ws = wheelset()
    rows = run(ws, model=args.model)
    print("Manchester benchmark A-2.2: wrdyn / CONTACT per wheel (wrdyn's touching point, "
          "CONTACT's patch)")
    out = table(rows, ws)
    print("roll [rad] wrdyn / CONTACT: " + ", ".join(
        f"{r['dy'] * 1e3:.1f}: {r['roll']:.2e}/{r['roll_ref']:.2e}" for r in rows[::2]))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1, default=float))


if __name__ == "__main__":
    main()
