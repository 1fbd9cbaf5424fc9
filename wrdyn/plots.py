"""matplotlib figures (PNG) of contact results; the Agg backend, no display needed."""


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def patch_axes(ax, res, title=""):
    """Pressure [MPa] as filled contours over the patch, the stick area outlined, the shear
    stress as arrows; axes in mm (x rolling direction, y lateral from the contact point)."""
    if res.pressure is None or res.Fn == 0:
        ax.set_title(f"{title}\nno contact")
        ax.set_axis_off()
        return None
    x, y, p = res.x * 1e3, res.y * 1e3, res.pressure / 1e6
    cs = ax.contourf(y, x, p, levels=12, cmap="viridis")
    stick = res.stick & (res.pressure > 0)
    if stick.any() and not stick[res.pressure > 0].all():
        ax.contour(y, x, stick.astype(float), levels=[0.5], colors="w", linewidths=1.2)
    step = max(1, p.shape[0] // 12), max(1, p.shape[1] // 12)
    sl = (slice(None, None, step[0]), slice(None, None, step[1]))
    on = res.pressure[sl] > 0
    if on.any():
        ax.quiver(y[sl][on], x[sl][on], res.ty[sl][on], res.tx[sl][on], color="r", width=0.004)
    ax.set_aspect("equal")
    ax.set_xlabel("y [mm]")
    ax.set_ylabel("x [mm] (rolling)")
    stick_share = stick.sum() / max((res.pressure > 0).sum(), 1)
    ax.set_title(f"{title}\n{res.model}, pmax {res.pmax/1e6:.0f} MPa, stick {stick_share:.0%}",
                 fontsize=8)
    return cs


def contact_figure(panels, path):
    """panels: list of (title, ContactResult); one subplot each, saved as PNG at path."""
    plt = _plt()
    n = max(len(panels), 1)
    cols = min(n, 4)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_axis_off()
    cs = None
    for ax, (title, res) in zip(axes.ravel(), panels):
        cs = patch_axes(ax, res, title) or cs
    if cs is not None:
        fig.colorbar(cs, ax=axes.ravel().tolist(), shrink=0.8, label="pressure [MPa]")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
