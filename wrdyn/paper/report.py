"""report.md: the figures, with a paragraph per figure comparing our numbers with the paper's
text (every verdict comes from summary["conclusions"], never written in by hand)."""

PAPER = {
    "fig4": "The paper: with growing lateral shift the nonelliptic patch moves toward the rail gauge.",
    "fig5": ("The paper: at dy = -2 mm the four gaps give almost the same length; at 0 the elliptic "
             "gap gives a smaller patch and higher pressure; at 3 mm all agree; at 6 mm the patch is "
             "two merging ellipses with two pressure peaks and yaw matters."),
    "fig6": ("The paper: the penetration-force curves coincide at dy = -2 and 3 mm and differ at 0 and "
             "6 mm, where the elliptic gap is the less stiff."),
    "fig7": ("The paper: growing yaw makes the slip zone dominate and turns the shear stress from "
             "longitudinal to lateral, for elliptic and asymmetric shapes alike."),
    "fig8": ("The paper: the relative slip along y = 0 agrees between the shape assumptions; yaw "
             "keeps enlarging it even at full slip."),
    "fig9": ("The paper: wear differs between the elliptic and the other gaps, grows with yaw, and "
             "nonelliptic vs asymmetric differ at dy = 6 mm / 25 mrad."),
    "fig10": ("The paper: under pure longitudinal creepage the nonelliptic curve agrees with the "
              "reference while the elliptic one has a lower initial slope at the second shift; under "
              "pure spin both simplified gaps deviate, most at dy = 6 mm."),
}
CLAIMS_FOR = {"fig4": [5], "fig5": [0, 6, 7, 8, 9], "fig6": [10], "fig7": [1], "fig8": [2],
              "fig9": [1, 4], "fig10": [3, 4]}


def _verdict(c):
    return {True: "holds", False: "does NOT hold", None: "not judged"}[c["holds"]]


def _curve_text(s):
    rows = [t for t in s["tangential"] if t["case"] == "curve_xi"]
    if not rows:
        return ""
    out = []
    for dy in sorted({t["dy_mm"] for t in rows}):
        first = {}
        for t in rows:
            if t["dy_mm"] == dy:
                xi = t["creepage"][0]
                if t["gap"] not in first or xi < first[t["gap"]][0]:
                    first[t["gap"]] = (xi, -t["Fx_n"] / t["Fn_n"] / xi)
        out.append(f"dy {dy:+d} mm initial slope (Fx/Fn per unit xi): " +
                   ", ".join(f"{g} {v[1]:.0f}" for g, v in first.items()))
    return " Ours: " + "; ".join(out) + "."


def write_report(s, figs, path):
    cl = s["conclusions"]
    lines = ["# Reproduction of An et al. (2019) with wrdyn", "",
             f"Setup: {s['setup']['wheel']} on {s['setup']['rail']} at 1:40, E = 206 GPa, "
             f"nu = 0.28, mu = {s['setup']['mu']}, {s['setup']['load_n']/1e3:.1f} kN per patch, "
             f"{s['setup']['speed_m_s']*3.6:.0f} km/h; reference: Kalker's exact theory on each gap. "
             f"Run time {s['run_time_s']:.0f} s{' (reduced run)' if s['reduced'] else ''}.", "",
             "Our S1002CN and CN60 follow their published radii; where the drawings were not "
             "available (models/profiles/*.json) our flange contact begins near dy = 9 mm, not 6 mm "
             "as in the paper, so our dy = 6 mm patch is a gauge-corner tread patch, not a flange "
             "patch. That difference runs through every comparison at dy = 6 mm below.", ""]
    for name, path_png in figs.items():
        lines += [f"## {name}", "", f"![{name}]({path_png.name})", "", PAPER[name]]
        for k in CLAIMS_FOR[name]:
            if k < len(cl):
                lines.append(f"- {cl[k]['claim']} — **{_verdict(cl[k])}**: {cl[k]['evidence']}")
        if name == "fig10":
            lines.append(_curve_text(s))
        lines.append("")
    lines += ["## Conclusions", ""]
    for c in cl:
        lines.append(f"- {c['claim']} — **{_verdict(c)}**")
    path.write_text("\n".join(lines) + "\n")
    return path
