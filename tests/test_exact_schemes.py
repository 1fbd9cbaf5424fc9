"""The exact tier's cheaper discretisations (issue 23): the influence setup by corner
primitives, the second-order slip difference, the grid fitted to the contact set and
Richardson's extrapolation, against independent references (the rectangle integrals,
Kalker's linear theory, the full-slip limit, mirror symmetry, and the grid-converged
reference on wheel-rail points)."""
import math

import numpy as np
import pytest

import wrdyn
from test_exact import MAT, MU, N, hertz_grid
from wrdyn.contact import kalker_coefficients, solve_patch


def test_influence_kernels_equal_the_rectangle_integrals():
    """The corner-lattice build (primitives shared between neighbouring offsets) gives the
    four kernels of Love's rectangle integrals, evaluated here offset by offset."""
    from wrdyn.contact.exact.influence import kernels, rect_integral
    nx, ny, hx, hy = 7, 5, 0.7e-3, 1.3e-3
    k = kernels(nx, ny, hx, hy, MAT)
    c, nu = 1 / (math.pi * MAT.G), MAT.nu
    scale = abs(k[0][nx, ny - 1])
    for a in range(2 * nx + 1):
        for b in range(2 * ny - 1):
            x, y = (a - nx) * hx, (b - (ny - 1)) * hy
            i1 = rect_integral(x, y, hx, hy, 0)
            want = (c * (1 - nu) * i1, c * ((1 - nu) * i1 + nu * rect_integral(x, y, hx, hy, 1)),
                    c * ((1 - nu) * i1 + nu * rect_integral(x, y, hx, hy, 2)),
                    c * nu * rect_integral(x, y, hx, hy, 3))
            for w in range(4):
                assert abs(k[w][a, b] - want[w]) < 1e-12 * scale, (a, b, w)


@pytest.mark.slow
def test_second_order_slip_is_nearer_kalkers_linear_theory():
    """Circle, 64 x 64 elements, full stick (creepage 1e-7, spin 1e-5 1/m): C11, C22, C23 of
    the second-order difference within 0.6 / 0.6 / 1 % of Kalker's table (measured -0.23,
    -0.08, -0.56 %), CONTACT's first-order one 1.0-1.2 % high (measured +1.02, +1.23, +1.06)."""
    gap, dx, dy, h = hertz_grid(1.0, 1.0, 64, margin=1.1)
    want = kalker_coefficients(h.a / h.b, MAT.nu)
    G, c = MAT.G, math.sqrt(h.a * h.b)
    err = {}
    for d in ("first-order", "second-order"):
        kw = dict(normal_force=N, mu=MU, model="exact", discretisation=d)
        rx = solve_patch(gap, dx, dy, MAT, creepage=(1e-7, 0, 0), **kw)
        ry = solve_patch(gap, dx, dy, MAT, creepage=(0, 1e-7, 0), **kw)
        rs = solve_patch(gap, dx, dy, MAT, creepage=(0, 0, 1e-5), **kw)
        assert rx.stick[rx.pressure > 0].all()
        got = (-rx.Fx / (G * c * c * 1e-7), -ry.Fy / (G * c * c * 1e-7), -rs.Fy / (G * c ** 3 * 1e-5))
        err[d] = np.array(got) / np.array(want) - 1
    assert np.all(np.abs(err["second-order"]) < [0.006, 0.006, 0.01]), err
    assert np.all(np.abs(err["second-order"]) < np.abs(err["first-order"])), err


def test_second_order_full_slip_and_mirror():
    """Full slip gives |F| = mu N; eta -> -eta mirrors Fy (no spin), with the second order."""
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 20, margin=1.1)
    kw = dict(normal_force=N, mu=MU, model="exact", discretisation="second-order")
    r = solve_patch(gap, dx, dy, MAT, creepage=(0.05, -0.02, 0.0), **kw)
    assert r.status == "ok" and not r.stick.any()
    assert np.hypot(r.Fx, r.Fy) == pytest.approx(MU * N, rel=1e-4)
    a = solve_patch(gap, dx, dy, MAT, creepage=(1e-4, 4e-4, 0.0), **kw)
    b = solve_patch(gap, dx, dy, MAT, creepage=(1e-4, -4e-4, 0.0), **kw)
    assert a.status == b.status == "ok" and a.stick.any() and (~a.stick & (a.pressure > 0)).any()
    assert b.Fy == pytest.approx(-a.Fy, rel=1e-6) and b.Fx == pytest.approx(a.Fx, rel=1e-6)


def test_fitted_grid_spans_the_contact_set(uic_wheelset):
    """At the same spacing (0.5 mm), the fitted grid holds the same patch on under two thirds
    of the estimated box's cells (measured 0.58: the margin is a pre-pass cell): the same
    normal force, the area within a ring of cells, the forces within 1.2 % of mu N (measured
    0.72 %: the grids' alignment differs, and at 0.5 mm the first-order error is 1-2 %)."""
    cg = uic_wheelset.contact_geometry(0.002, 0.0015)
    cg.creepages(vx=30.0)
    p = cg.main("right")
    kw = dict(normal_force=80e3, mu=0.3, model="exact", dx=5e-4, dy=5e-4)
    box = wrdyn.solve_contact(p, exact_grid="box", **kw)
    fit = wrdyn.solve_contact(p, exact_grid="fitted", **kw)
    assert box.status == fit.status == "ok" and fit.info["grid"]["grown"] == 0
    gb, gf = box.info["grid"], fit.info["grid"]
    assert gf["nx"] * gf["ny"] < 0.65 * gb["nx"] * gb["ny"], (gb, gf)
    assert fit.Fn == pytest.approx(box.Fn, rel=1e-9)
    assert abs(fit.area - box.area) < 2 * (gb["nx"] + gb["ny"]) * 25e-8
    assert np.hypot(fit.Fx - box.Fx, fit.Fy - box.Fy) < 0.012 * 0.3 * 80e3


def test_cheap_tiers_against_the_converged_reference(uic_wheelset):
    """Six tangent S1002/UIC60 wheels against the grid-converged reference (Richardson over
    0.2 / 0.3 mm): the second order on the fitted 16-cell grid (auto's exact tier) has a
    smaller median error than CONTACT's discretisation on the 28-cell box (the tier before),
    and Richardson's extrapolation a smaller one than its own fine member."""
    from wrdyn.contact.convergence import converged_exact
    from wrdyn.contact.wheel import normal_forces
    runs = {"box-1st-28": ("box", "first-order", 28), "fit-2nd-16": ("fitted", "second-order", 16),
            "fit-1st-16": ("fitted", "first-order", 16), "fit-rich-16": ("fitted", "richardson", 16)}
    err = {k: [] for k in runs}
    for dy, yaw in ((-3, 0), (-1, 1.5), (0, -3), (1, 3), (2, 1.5), (3, -1.5)):
        cg = uic_wheelset.contact_geometry(dy * 1e-3, yaw * 1e-3)
        cg.creepages(vx=30.0)
        fn = normal_forces(cg.right, 80e3, MAT)
        pts = [(p, float(f)) for p, f in zip(cg.right, fn) if f >= 1.0]
        ref = sum(converged_exact(p, f, p.creepage, 0.3, MAT).track_force[:2] for p, f in pts)
        for k, (g, d, n) in runs.items():
            F = sum(wrdyn.solve_contact(p, normal_force=f, mu=0.3, material=MAT, model="exact",
                                        cells=n, exact_grid=g, exact_discretisation=d
                                        ).track_force[:2] for p, f in pts)
            err[k].append(100 * np.hypot(*(F - ref)) / (0.3 * 80e3))
    med = {k: float(np.median(v)) for k, v in err.items()}
    assert med["fit-2nd-16"] < 0.8 * med["box-1st-28"], med
    assert med["fit-rich-16"] < med["fit-1st-16"], med


def test_bad_scheme_names_are_refused(uic_wheelset):
    p = uic_wheelset.contact_geometry(0.0, 0.0).main("right")
    with pytest.raises(wrdyn.WrdynError, match="exact_grid"):
        wrdyn.solve_contact(p, normal_force=80e3, model="exact", exact_grid="tight")
    with pytest.raises(wrdyn.WrdynError, match="exact_discretisation"):
        wrdyn.solve_contact(p, normal_force=80e3, model="exact", exact_discretisation="third")
    gap, dx, dy, _ = hertz_grid(1.0, 1.0, 12, margin=1.1)
    with pytest.raises(wrdyn.WrdynError, match="discretisation"):
        solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact", discretisation="3rd")
