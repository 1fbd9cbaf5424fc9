"""The switch calibration's cases as engine tasks (benchmarks/calibrate_switch.py runs them on
the same Dask engine and store as ``wrdyn bench switch``).

Cases: S1002/UIC60 (1435/1360, r0 0.46) and S1002CN/CN60 (1435/1353, r0 0.43), rails 1:40,
dy -8..+10 mm (1 mm; quick 4 mm), yaw -25, 0, +25 mrad (quick 0, +25), every contact point of
the right wheel under a 83.3 kN wheel load (shared by the points), mu 0.5, E 206 GPa,
nu 0.28; creepages: the kinematic ones (vx = 83.3 m/s, free rolling at r0) and the same
scaled by 0.2. Each task recomputes its position's geometry, so a case is five numbers.
"""
import numpy as np

TOL = 0.02
MU = 0.5
Q = 83.3e3
SETUPS = {"S1002/UIC60": dict(wheel="S1002", rail="UIC60", back_to_back=1.360, nominal_radius=0.46),
          "S1002CN/CN60": dict(wheel="S1002CN", rail="CN60", back_to_back=1.353,
                               nominal_radius=0.43)}


def _geometry(name, dy, yaw):
    from ..contact.point import STEEL
    from ..contact.wheel import normal_forces
    from .cases import wheelset
    kw = SETUPS[name]
    ws = wheelset(kw["wheel"], kw["rail"], 1.435, kw["back_to_back"], kw["nominal_radius"], 1 / 40)
    cg = ws.contact_geometry(dy, yaw)
    cg.creepages(vx=83.3)
    return cg, normal_forces(cg.right, Q, STEEL)


def case_list(quick=False):
    """[(setup, dy [m], yaw [rad], point index, creepage scale)] in the calibration's order."""
    dys = np.arange(-8, 11, 4 if quick else 1) * 1e-3
    yaws = (0.0, 25e-3) if quick else (-25e-3, 0.0, 25e-3)
    out = []
    for name in SETUPS:
        for dy in dys:
            for yaw in yaws:
                _, fn = _geometry(name, float(dy), yaw)
                for k, f in enumerate(fn):
                    if f >= 1.0:
                        out += [(name, float(dy), yaw, k, s) for s in (1.0, 0.2)]
    return out


def solve(case):
    """One calibration row: the errors of Hertz + FASTSIM, KP and the exact solver on its
    automatic grid against the exact solver refined 1.75 times, and FASTSIM's own error on
    the point's elliptic gap (its "floor")."""
    from ..contact.point import STEEL, solve_contact
    from .cases import refined_exact
    name, dy, yaw, k, scale = case
    cg, fn = _geometry(name, dy, yaw)
    p, f = cg.right[k], float(fn[k])
    kw = dict(normal_force=f, creepage=tuple(scale * c for c in p.creepage), mu=MU, material=STEEL)
    coarse, ref = refined_exact(p, **kw)
    hf = solve_contact(p, model="hertz-fastsim", **kw)
    kp = solve_contact(p, model="kp", gap="nonelliptic", **kw)
    ell = solve_contact(p, model="exact", gap="elliptic", **kw)
    scale_f = MU * f

    def err(r):
        return max(abs(r.Fx - ref.Fx), abs(r.Fy - ref.Fy)) / scale_f

    return {"setup": name, "dy_mm": round(dy * 1e3, 3), "yaw_mrad": round(yaw * 1e3, 3),
            "point": k, "creep_scale": scale, "Fn_N": round(f, 1),
            "nonellipticity": kp.nonellipticity, **kp.info["nonellipticity_parts"],
            "floor": max(abs(hf.Fx - ell.Fx), abs(hf.Fy - ell.Fy)) / scale_f,
            "err_hertz_fastsim": err(hf), "err_kp": err(kp), "err_exact_auto_grid": err(coarse),
            "ref_Fx_N": ref.Fx, "ref_Fy_N": ref.Fy, "ref_status": ref.status}
