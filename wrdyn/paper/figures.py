"""Figures 4-10 of the seed paper from our results (matplotlib, PNG)."""
import numpy as np

from . import cases as C

GAP_STYLE = {("elliptic", 0.0): ("C0", "--", "elliptic"),
             ("nonelliptic", 0.0): ("C1", "-", "nonelliptic"),
             ("asymmetric", 5.0): ("C2", "-.", "asymmetric 5 mrad"),
             ("asymmetric", 25.0): ("C3", ":", "asymmetric 25 mrad")}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def pick(results, kind, **kw):
    out = [r for r in results if r["kind"] == kind and all(r[k] == v for k, v in kw.items())]
    return out


def one(results, kind, **kw):
    found = pick(results, kind, **kw)
    return found[0] if found else None


def fig4(results, path):
    plt = _plt()
    rs = sorted(pick(results, "normal", gap="nonelliptic", yaw_mrad=0.0), key=lambda r: r["dy_mm"])
    rs = [r for r in rs if r["dy_mm"] in C.FIG4_DY_MM]
    fig, axes = plt.subplots(1, len(rs), figsize=(1.6 * len(rs) + 1, 3.4), sharey=True, squeeze=False)
    cs = None
    vmax = max(r["pmax"] for r in rs) / 1e6
    for ax, r in zip(axes[0], rs):
        yy = (r["y_rail"] + r["y"]) * 1e3
        cs = ax.contourf(yy, r["x"] * 1e3, r["pressure"] / 1e6, levels=np.linspace(1, vmax, 12),
                         cmap="viridis")
        ax.set_title(f"{r['dy_mm']:+d} mm", fontsize=8)
        ax.set_xlabel("y rail [mm]", fontsize=7)
        ax.tick_params(labelsize=6)
    axes[0, 0].set_ylabel("x [mm]")
    fig.colorbar(cs, ax=axes[0].tolist(), label="pressure [MPa]", shrink=0.8)
    fig.suptitle("Fig. 4: nonelliptic gap, contact shape and pressure, dy = -3 .. 7 mm")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig5(results, path):
    plt = _plt()
    dys = sorted({r["dy_mm"] for r in pick(results, "normal", gap="elliptic")})
    fig, axes = plt.subplots(len(dys), 3, figsize=(12, 2.8 * len(dys)), squeeze=False)
    for row, dy in zip(axes, dys):
        for (gap, yaw), (col, ls, label) in GAP_STYLE.items():
            r = one(results, "normal", dy_mm=dy, gap=gap, yaw_mrad=yaw)
            if r is None:
                continue
            on = (r["pressure"] > 0).astype(float)
            row[0].contour(r["y"] * 1e3, r["x"] * 1e3, on, levels=[0.5], colors=col,
                           linestyles=ls)
            row[0].plot([], [], color=col, ls=ls, label=label)
            row[1].plot(r["gap_y"] * 1e3, r["gap_h"] * 1e6, color=col, ls=ls, label=label)
            row[2].plot(r["y"] * 1e3, r["p_line"] / 1e6, color=col, ls=ls, label=label)
        row[0].set_aspect("equal")
        row[0].set_ylabel(f"dy {dy:+d} mm\nx [mm]")
        row[1].set_ylim(0, 200)
        row[1].set_ylabel("gap at x = 0 [um]")
        row[2].set_ylabel("pressure at x = 0 [MPa]")
        for ax in row:
            ax.set_xlabel("y [mm]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Fig. 5: contact shape, gap at x = 0, pressure at x = 0")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fig6(results, path):
    plt = _plt()
    dys = sorted({r["dy_mm"] for r in pick(results, "load")})
    fig, axes = plt.subplots(1, len(dys), figsize=(3.4 * len(dys), 3.2), squeeze=False)
    for ax, dy in zip(axes[0], dys):
        for gap, yaw in C.FIG6_GAPS:
            rs = sorted(pick(results, "load", dy_mm=dy, gap=gap, yaw_mrad=yaw), key=lambda r: r["load"])
            col, ls, label = GAP_STYLE[(gap, yaw)]
            ax.plot([r["penetration"] * 1e6 for r in rs], [r["Fn"] / 1e3 for r in rs], marker="o",
                    ms=3, color=col, ls=ls, label=label)
        ax.set_title(f"dy {dy:+d} mm", fontsize=9)
        ax.set_xlabel("penetration [um]")
        ax.set_ylabel("normal force [kN]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Fig. 6: penetration against normal force")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fig7(results, path):
    plt = _plt()
    yaws = sorted({r["yaw_mrad"] for r in pick(results, "tangential")})
    rows = [(dy, gap) for dy in C.TANG_DY_MM for gap in ("elliptic", "asymmetric")]
    fig, axes = plt.subplots(len(rows), len(yaws), figsize=(3.0 * len(yaws), 2.6 * len(rows)),
                             squeeze=False)
    for (dy, gap), axrow in zip(rows, axes):
        for ax, yaw in zip(axrow, yaws):
            r = one(results, "tangential", dy_mm=dy, gap=gap, yaw_mrad=yaw)
            if r is None:
                ax.set_axis_off()
                continue
            on = r["pressure"] > 0
            ax.contour(r["y"] * 1e3, r["x"] * 1e3, on.astype(float), levels=[0.5], colors="k")
            slip = on & ~r["stick"]
            if slip.any():
                ax.contour(r["y"] * 1e3, r["x"] * 1e3, slip.astype(float), levels=[0.5], colors="r")
            s = (slice(None, None, max(1, on.shape[0] // 14)), slice(None, None, max(1, on.shape[1] // 14)))
            Y, X = np.meshgrid(r["y"], r["x"])
            m = on[s]
            ax.quiver(Y[s][m] * 1e3, X[s][m] * 1e3, r["ty"][s][m], r["tx"][s][m], width=0.004)
            ax.set_title(f"dy {dy:+d}, {gap}, {yaw:g} mrad\nstick {r['stick_share']:.0%}", fontsize=7)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
    fig.suptitle("Fig. 7: shear stress (arrows) and slip zone (red) as yaw grows")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _per_shift(results, path, title, xlabel, ylabel, draw):
    """One panel per tangential shift; draw(ax, dy) plots the lines."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(C.TANG_DY_MM), figsize=(10, 3.4), squeeze=False)
    for ax, dy in zip(axes[0], C.TANG_DY_MM):
        draw(ax, dy)
        ax.set_title(f"dy {dy:+d} mm")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fig8(results, path):
    yaws = sorted(set(C.TANG_YAWS))

    def draw(ax, dy):
        for r in sorted(pick(results, "tangential", dy_mm=dy), key=lambda r: r["yaw_mrad"]):
            if r["gap"] == "nonelliptic":
                continue
            col = f"C{yaws.index(r['yaw_mrad'])}" if r["yaw_mrad"] in yaws else "k"
            ax.plot(r["x"] * 1e3, r["slip_line"], color=col,
                    ls="--" if r["gap"] == "elliptic" else "-",
                    label=f"{r['gap']} {r['yaw_mrad']:g} mrad")
    _per_shift(results, path, "Fig. 8: relative slip along y = 0", "x [mm] (y = 0)",
               "relative slip [-]", draw)


def fig9(results, path):
    styles = {"elliptic": "--", "nonelliptic": "-.", "asymmetric": "-"}

    def draw(ax, dy):
        for r in pick(results, "tangential", dy_mm=dy):
            if r["yaw_mrad"] in C.WEAR_YAWS:
                ax.plot(r["wear_y"] * 1e3, r["wear_depth"] * 1e9,
                        color=f"C{C.WEAR_YAWS.index(r['yaw_mrad'])}", ls=styles[r["gap"]],
                        label=f"{r['gap']} {r['yaw_mrad']:g} mrad")
    _per_shift(results, path, "Fig. 9: USFD wear distribution (300 km/h)", "y [mm]",
               "wear depth per passage [nm]", draw)


def fig10(results, path):
    plt = _plt()
    fig, axes = plt.subplots(2, len(C.TANG_DY_MM), figsize=(10, 6.4), squeeze=False)
    for j, dy in enumerate(C.TANG_DY_MM):
        for gap, yaw in C.FIG6_GAPS:
            col, ls, label = GAP_STYLE[(gap, yaw)]
            xs = sorted(pick(results, "curve_xi", dy_mm=dy, gap=gap, yaw_mrad=yaw),
                        key=lambda r: r["creepage_used"][0])
            axes[0, j].plot([0] + [r["creepage_used"][0] for r in xs],
                            [0] + [-r["Fx"] / r["Fn"] for r in xs], color=col, ls=ls, marker="o",
                            ms=3, label=label)
            ps = sorted(pick(results, "curve_phi", dy_mm=dy, gap=gap, yaw_mrad=yaw),
                        key=lambda r: r["creepage_used"][2])
            phi = [r["creepage_used"][2] for r in ps]
            axes[1, j].plot(phi, [r["Fx"] / r["Fn"] for r in ps], color=col, ls=ls, marker="o", ms=3,
                            label=f"Fx {label}")
            axes[1, j].plot(phi, [-r["Fy"] / r["Fn"] for r in ps], color=col, ls=ls, marker="s",
                            ms=3, alpha=0.6, label=f"-Fy {label}")
        axes[0, j].set_title(f"dy {dy:+d} mm: pure longitudinal creepage")
        axes[0, j].set_xlabel("xi [-]")
        axes[0, j].set_ylabel("-Fx / Fn")
        axes[1, j].set_title(f"dy {dy:+d} mm: pure spin")
        axes[1, j].set_xlabel("spin [1/m]")
        axes[1, j].set_ylabel("F / Fn")
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=6)
    fig.suptitle("Fig. 10: creep curves")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def all_figures(results, out):
    """Write fig4.png .. fig10.png into out; returns {name: path}."""
    figs = {}
    for name, fn in (("fig4", fig4), ("fig5", fig5), ("fig6", fig6), ("fig7", fig7),
                     ("fig8", fig8), ("fig9", fig9), ("fig10", fig10)):
        path = out / f"{name}.png"
        fn(results, path)
        figs[name] = path
    return figs
