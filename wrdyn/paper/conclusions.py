"""The seed paper's five conclusions and its section 3.1 findings, each judged from our numbers.

Every claim becomes {"claim", "holds", "evidence"}: ``holds`` is computed from the results by
the test written beside it (thresholds named there), or None when this run lacks the cases.
"""
import numpy as np

from . import cases as C

TREAD_DY = (-2, 0, 3)
SMALL = 0.05       # "almost the same", "negligible": within 5 %
AGREE_MU = 0.05    # forces "agree": within 5 % of mu N


def _get(results, kind, **kw):
    for r in results:
        if r["kind"] == kind and all(r[k] == v for k, v in kw.items()):
            return r
    return None


def _rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def _claim(text, holds, evidence):
    return {"claim": text, "holds": None if holds is None else bool(holds), "evidence": evidence}


def _missing(text):
    return _claim(text, None, "the cases are not in this (reduced) run")


def c1_yaw_shape(results):
    text = ("(1) For tread / rail-top contact the yaw angle's effect on contact shape and pressure "
            "is negligible; for flange / gauge contact it is evident, especially at a large yaw.")
    ch = {}
    for dy in (-2, 0, 3, 6):
        a = _get(results, "normal", dy_mm=dy, gap="nonelliptic", yaw_mrad=0.0)
        b = _get(results, "normal", dy_mm=dy, gap="asymmetric", yaw_mrad=25.0)
        if a and b:
            ch[dy] = max(_rel(b["area"], a["area"]), _rel(b["pmax"], a["pmax"]))
    if 6 not in ch or not any(d in ch for d in TREAD_DY):
        return _missing(text)
    tread = max(v for d, v in ch.items() if d in TREAD_DY)
    holds = tread < SMALL and ch[6] > max(SMALL, 2 * tread)
    ev = ", ".join(f"dy {d:+d} mm: {v:.1%}" for d, v in sorted(ch.items()))
    return _claim(text, holds, f"largest change of area or pmax from yaw 0 (nonelliptic) to 25 mrad "
                               f"(asymmetric): {ev}; test: tread < 5 % and dy 6 mm > max(5 %, 2 x tread)")


def c2_yaw_tangential(results):
    text = ("(2) The yaw angle matters for the tangential solution and the wear distribution, even "
            "once full slip is reached.")
    parts, ok = [], True
    for dy in C.TANG_DY_MM:
        rs = sorted([r for r in results if r["kind"] == "tangential" and r["dy_mm"] == dy
                     and r["gap"] == "asymmetric"], key=lambda r: r["yaw_mrad"])
        if len(rs) < 2:
            return _missing(text)
        wear = [r["wear_max"] for r in rs]
        stick = [r["stick_share"] for r in rs]
        ok &= all(np.diff(wear) > 0) and all(np.diff(stick) <= 1e-9)
        parts.append(f"dy {dy:+d} mm, yaw {[r['yaw_mrad'] for r in rs]} mrad: stick "
                     f"{[round(s, 3) for s in stick]}, max wear {[f'{w:.3g}' for w in wear]} m")
    return _claim(text, ok, "; ".join(parts) + "; test: wear grows with every yaw step and the "
                                               "stick share never grows")


def c3_slip_shape(results):
    text = ("(3) The slip along the running direction is hardly affected by the contact shape; "
            "creepage and spin dominate it.")
    diffs = []
    for dy in C.TANG_DY_MM:
        for yaw in sorted({r["yaw_mrad"] for r in results if r["kind"] == "tangential"}):
            a = _get(results, "tangential", dy_mm=dy, gap="elliptic", yaw_mrad=yaw)
            b = _get(results, "tangential", dy_mm=dy, gap="asymmetric", yaw_mrad=yaw)
            if a and b and (b["slip_line"] > 0).any() and (a["slip_line"] > 0).any():
                ma = np.mean(a["slip_line"][a["slip_line"] > 0])
                mb = np.mean(b["slip_line"][b["slip_line"] > 0])
                diffs.append((dy, yaw, _rel(ma, mb)))
    if not diffs:
        return _missing(text)
    worst = max(d[2] for d in diffs)
    ev = ", ".join(f"dy {d:+d}/{y:g} mrad {v:.1%}" for d, y, v in diffs)
    return _claim(text, worst < 0.10, f"mean slip along y = 0, elliptic vs asymmetric gap: {ev}; "
                                      "test: all within 10 %")


def c4_elliptic(results):
    text = ("(4) The elliptic gap gives an inaccurate local solution for a nonelliptic case, but an "
            "acceptable resultant normal / creep force.")
    local, force = [], []
    for dy in (0, 6, -2):
        e = _get(results, "normal", dy_mm=dy, gap="elliptic", yaw_mrad=0.0)
        n = _get(results, "normal", dy_mm=dy, gap="nonelliptic", yaw_mrad=0.0)
        if e and n:
            local.append((dy, max(_rel(e["area"], n["area"]), _rel(e["pmax"], n["pmax"]))))
            force.append((dy, "penetration", _rel(e["penetration"], n["penetration"])))
    for r in results:
        if r["kind"] == "tangential" and r["gap"] == "elliptic":
            b = _get(results, "tangential", dy_mm=r["dy_mm"], gap="asymmetric", yaw_mrad=r["yaw_mrad"])
            if b:
                d = np.hypot(r["Fx"] - b["Fx"], r["Fy"] - b["Fy"]) / (C.MU * b["Fn"])
                force.append((r["dy_mm"], f"creep force {r['yaw_mrad']:g} mrad", d))
    if not local or not force:
        return _missing(text)
    loc = max(v for _, v in local)
    fmax = max(v for *_, v in force)
    ev = ("local (area or pmax, elliptic vs nonelliptic): " +
          ", ".join(f"dy {d:+d} {v:.1%}" for d, v in local) +
          "; resultant: " + ", ".join(f"dy {d:+d} {k} {v:.1%}" for d, k, v in force))
    return _claim(text, loc > 0.10 and fmax < 0.10,
                  ev + "; test: some local difference > 10 % and every resultant within 10 % "
                       "(penetration relative, creep force of mu N)")


def c5_nonelliptic(results):
    text = ("(5) The nonelliptic gap agrees with the true (asymmetric) solution in most cases with "
            "yaw; a highly nonelliptic case with a large yaw or spin needs the asymmetric gap.")
    d, wear = {}, {}
    for r in results:
        if r["kind"] == "tangential" and r["gap"] == "nonelliptic":
            b = _get(results, "tangential", dy_mm=r["dy_mm"], gap="asymmetric", yaw_mrad=r["yaw_mrad"])
            if b:
                key = (r["dy_mm"], r["yaw_mrad"])
                d[key] = np.hypot(r["Fx"] - b["Fx"], r["Fy"] - b["Fy"]) / (C.MU * b["Fn"])
                wear[key] = _rel(r["wear_max"], b["wear_max"])
    if (6, 25.0) not in d or (-2, 25.0) not in d:
        return _missing(text)
    agree = max(d.values()) < AGREE_MU
    needs = wear[(6, 25.0)] > SMALL and wear[(6, 25.0)] > wear[(-2, 25.0)]
    ev = ("creep force difference nonelliptic vs asymmetric, of mu N: " +
          ", ".join(f"dy {k[0]:+d}/{k[1]:g} mrad {v:.1%}" for k, v in sorted(d.items())) +
          "; max wear depth difference: " +
          ", ".join(f"dy {k[0]:+d}/{k[1]:g} mrad {v:.1%}" for k, v in sorted(wear.items())))
    return _claim(text, agree and needs,
                  ev + "; test: creep forces within 5 % of mu N, and the wear difference at dy 6 mm "
                       "/ 25 mrad over 5 % and larger than at dy -2 mm / 25 mrad")


def findings_31(results):
    out = []
    rs = sorted([r for r in results if r["kind"] == "normal" and r["gap"] == "nonelliptic"
                 and r["yaw_mrad"] == 0.0], key=lambda r: r["dy_mm"])
    text = "(3.1) With growing lateral shift the patch moves toward the rail gauge (Fig. 4)."
    if len(rs) >= 2:
        yr = [r["y_rail"] for r in rs]
        out.append(_claim(text, all(np.diff(yr) <= 5e-5),
                          "contact point on the rail profile y [mm]: " +
                          ", ".join(f"{r['dy_mm']:+d}: {r['y_rail']*1e3:.2f}" for r in rs) +
                          " (gauge side is negative y); test: non-increasing"))
    else:
        out.append(_missing(text))

    def four(dy):
        return [_get(results, "normal", dy_mm=dy, gap=g, yaw_mrad=y) for g, y in C.FIG5_GAPS]

    text = "(3.1.1) dy = -2 mm: the four gaps give almost the same patch length."
    f = four(-2)
    if all(f):
        ls = [r["length"] for r in f]
        out.append(_claim(text, (max(ls) - min(ls)) / max(ls) < SMALL,
                          "lengths [mm] " + ", ".join(f"{v*1e3:.2f}" for v in ls) + "; test: spread < 5 %"))
    else:
        out.append(_missing(text))
    text = "(3.1.1) dy = 0: the elliptic gap gives the higher pressure (smaller area)."
    f = four(0)
    if all(f):
        e, n = f[0], f[1]
        out.append(_claim(text, e["pmax"] > n["pmax"] and e["area"] < n["area"],
                          f"elliptic pmax {e['pmax']/1e6:.0f} MPa, area {e['area']*1e6:.1f} mm2; "
                          f"nonelliptic {n['pmax']/1e6:.0f} MPa, {n['area']*1e6:.1f} mm2"))
    else:
        out.append(_missing(text))
    text = "(3.1.1) dy = 3 mm: the four gaps agree (elliptic-like patch)."
    f = four(3)
    if all(f):
        a = [r["area"] for r in f]
        p = [r["pmax"] for r in f]
        spread = max((max(a) - min(a)) / max(a), (max(p) - min(p)) / max(p))
        out.append(_claim(text, spread < SMALL, f"area/pmax spread {spread:.1%}; test: < 5 %"))
    else:
        out.append(_missing(text))
    text = ("(3.1.1) dy = 6 mm: the patch is two merging ellipses with two pressure peaks; the "
            "elliptic gap fails to predict it.")
    f = four(6)
    if all(f):
        peaks = f[1]["pressure_peaks"]
        diff = _rel(f[0]["area"], f[1]["area"])
        out.append(_claim(text, peaks >= 2 and diff > 0.10,
                          f"pressure peaks at x = 0 (nonelliptic) {peaks}, elliptic vs nonelliptic area "
                          f"{diff:.1%}; test: >= 2 peaks and > 10 %"))
    else:
        out.append(_missing(text))
    text = ("(3.1.2) Penetration-force curves of the gaps coincide at dy = -2 and 3 mm and differ at "
            "0 and 6 mm; at 6 mm the elliptic curve is the less stiff.")
    res = {}
    for dy in C.FIG5_DY_MM:
        curves = {}
        for g, y in C.FIG6_GAPS:
            pts = sorted([(r["load"], r["penetration"]) for r in results if r["kind"] == "load"
                          and r["dy_mm"] == dy and r["gap"] == g and r["yaw_mrad"] == y])
            if len(pts) >= 2:
                curves[g] = np.array(pts)
        if len(curves) == 3:
            pe = np.array([c[:, 1] for c in curves.values()])
            res[dy] = (float(np.max(np.ptp(pe, axis=0) / pe.mean(axis=0))), curves)
    if all(d in res for d in (-2, 3, 0, 6)):
        def stiff(c):
            q, d = c[:, 0], c[:, 1]
            i = int(np.argmin(np.abs(q - C.LOAD)))
            j = i - 1 if i > 0 else i + 1
            return abs(q[i] - q[j]) / abs(d[i] - d[j])
        s6 = {g: stiff(c) for g, c in res[6][1].items()}
        holds = (res[-2][0] < 0.03 and res[3][0] < 0.03 and res[0][0] > 0.03 and res[6][0] > 0.03
                 and s6["elliptic"] < min(s6["nonelliptic"], s6["asymmetric"]))
        out.append(_claim(text, holds, "largest penetration spread across gaps: " +
                          ", ".join(f"dy {d:+d} {v[0]:.1%}" for d, v in sorted(res.items())) +
                          "; dy 6 stiffness at 83.3 kN [kN/um]: " +
                          ", ".join(f"{g} {v/1e9:.2f}" for g, v in s6.items()) +
                          "; test: < 3 % at -2, 3; > 3 % at 0, 6; elliptic least stiff at 6"))
    else:
        out.append(_missing(text))
    return out


def conclusions(results):
    return [c1_yaw_shape(results), c2_yaw_tangential(results), c3_slip_shape(results),
            c4_elliptic(results), c5_nonelliptic(results)] + findings_31(results)
