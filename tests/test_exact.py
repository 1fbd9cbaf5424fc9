"""Kalker's exact theory: Hertz, grid convergence, Kalker's Cij, full slip, Carter, symmetry."""
import numpy as np
import pytest

import wrdyn
from wrdyn import reference
from wrdyn.contact import hertz, kalker_coefficients, solve_patch, usfd_wear
from wrdyn.contact.wear import wear_rate

MAT = wrdyn.Material(E=206e9, nu=0.28)
N, MU = 83.3e3, 0.5


def hertz_grid(A, B, n, margin=1.25):
    h = hertz(A, B, N, MAT)
    dx, dy = 2 * h.a * margin / n, 2 * h.b * margin / n
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = (np.arange(n) - (n - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    return A * X ** 2 + B * Y ** 2, dx, dy, h


@pytest.mark.parametrize("A,B", [(1.163, 0.659), (1.0, 1.0), (0.5, 3.0)])
def test_hertz_pressure_area_approach(A, B):
    gap, dx, dy, h = hertz_grid(A, B, 40)          # 32 elements across the patch
    r = solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact")
    assert r.status == "ok" and not r.info["patch_at_grid_edge"]
    assert r.Fn == pytest.approx(N, rel=1e-9)
    assert r.pmax == pytest.approx(h.p0, rel=0.01)
    assert r.area == pytest.approx(h.area, rel=0.02)
    assert r.penetration == pytest.approx(h.penetration, rel=0.01)


def test_prescribed_penetration_gives_hertz_load():
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 40)
    r = solve_patch(gap, dx, dy, MAT, penetration=h.penetration, model="exact")
    assert r.Fn == pytest.approx(N, rel=0.01)


def test_grid_refinement_converges():
    errs = []
    for n in (16, 32, 64):
        gap, dx, dy, h = hertz_grid(1.163, 0.659, n)
        r = solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact")
        errs.append((abs(r.penetration / h.penetration - 1), abs(r.area / h.area - 1)))
    errs = np.array(errs)
    assert np.all(np.diff(errs[:, 0]) < 0) and np.all(np.diff(errs[:, 1]) < 0)
    assert errs[-1, 0] < 2e-4 and errs[-1, 1] < 0.015   # area counts whole elements: O(1/n)


@pytest.mark.slow
@pytest.mark.parametrize("a_over_b", [0.5, 1.0, 2.0])
def test_kalker_coefficients_from_small_creepage(a_over_b):
    """Linear theory: C11, C22, C23 within 3 % of Kalker's table (40 x 40 elements)."""
    # curvatures giving a/b: A / B = (b/a)^(2/0.6366) approximately; compute the Hertz ratio
    B = 1.0
    lo, hi = 0.01, 100.0
    for _ in range(60):
        A = np.sqrt(lo * hi)
        h = hertz(A, B, N, MAT)
        if h.a / h.b > a_over_b:
            lo = A
        else:
            hi = A
    gap, dx, dy, h = hertz_grid(A, B, 40, margin=1.1)
    c11, c22, c23 = kalker_coefficients(h.a / h.b, MAT.nu)
    G, c = MAT.G, np.sqrt(h.a * h.b)
    rx = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(1e-7, 0, 0), mu=MU, model="exact")
    ry = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(0, 1e-7, 0), mu=MU, model="exact")
    rs = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(0, 0, 1e-5), mu=MU, model="exact")
    assert rx.stick[rx.pressure > 0].all()
    assert -rx.Fx / (G * c * c * 1e-7) == pytest.approx(c11, rel=0.03)
    assert -ry.Fy / (G * c * c * 1e-7) == pytest.approx(c22, rel=0.03)
    assert -rs.Fy / (G * c ** 3 * 1e-5) == pytest.approx(c23, rel=0.03)


def test_full_slip_gives_mu_n():
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 24)
    r = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(0.05, -0.02, 0.0), mu=MU, model="exact")
    assert r.status == "ok" and not r.stick.any()
    # every element on the bound; the elastic part of the slip turns the directions slightly
    assert np.hypot(r.Fx, r.Fy) == pytest.approx(MU * N, rel=1e-4)
    assert np.hypot(r.Fx, r.Fy) <= MU * N * (1 + 1e-12)
    assert np.arctan2(r.Fy, r.Fx) == pytest.approx(np.arctan2(0.02, -0.05), abs=2e-3)


def test_pure_spin_converges():
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 24)
    for phi in (0.3, 2.0):
        r = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(0, 0, phi), mu=MU, model="exact")
        assert r.status == "ok"
        assert r.Fy < 0 and abs(r.Fx) < 1e-6 * N and np.hypot(r.Fx, r.Fy) < MU * N


@pytest.mark.slow
def test_carter_two_dimensional_rolling():
    """A long strip contact (gap A x^2, uniform along y) behaves like Carter's cylinders on its
    centre line: creep force per length and adhesion length within 2 %."""
    R = 0.5 / 1.163
    A = 1 / (2 * R)
    nx, ny = 64, 24
    dx = 2 * 2.1e-3 / nx                      # ~57 elements across the 1.9 mm half-width
    dy = 2.0e-3                               # a 48 mm long strip: plane strain at its centre
    x = (np.arange(nx) - (nx - 1) / 2) * dx
    gap = np.repeat((A * x ** 2)[:, None], ny, axis=1)
    delta = (4e-3) ** 2 / (2 * R)
    jc = ny // 2
    for frac in (0.3, 0.7):
        r0 = solve_patch(gap, dx, dy, MAT, penetration=delta, creepage=(1e-9, 0, 0), mu=MU, model="exact")
        line_load = r0.pressure[:, jc].sum() * dx
        car = reference.carter(line_load, R, MAT.E_star, MU, 1.0)
        xi_sat = MU * car["a"] / R
        r = solve_patch(gap, dx, dy, MAT, penetration=delta, creepage=(frac * xi_sat, 0, 0), mu=MU, model="exact")
        ref = reference.carter(r.pressure[:, jc].sum() * dx, R, MAT.E_star, MU, frac * xi_sat)
        force = r.tx[:, jc].sum() * dx
        stick_len = r.stick[:, jc].sum() * dx
        assert force == pytest.approx(ref["force"], rel=0.02)
        assert stick_len == pytest.approx(ref["stick_length"], rel=0.02, abs=1.5 * dx)


def test_symmetry_eta_and_mirror():
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 20)
    a = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(1e-4, 3e-4, 0.0), mu=MU, model="exact")
    b = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(1e-4, -3e-4, 0.0), mu=MU, model="exact")
    assert b.Fy == pytest.approx(-a.Fy, rel=1e-8) and b.Fx == pytest.approx(a.Fx, rel=1e-8)
    assert b.Mz == pytest.approx(-a.Mz, rel=1e-6, abs=1e-9)
    # a gap without y-symmetry and its mirror image y -> -y
    gap2 = gap + 2e-3 * np.maximum(0, np.linspace(-1, 1, 20))[None, :] ** 3 * 1e-2
    c = solve_patch(gap2, dx, dy, MAT, normal_force=N, creepage=(2e-4, 1e-4, 0.2), mu=MU, model="exact")
    d = solve_patch(gap2[:, ::-1], dx, dy, MAT, normal_force=N, creepage=(2e-4, -1e-4, -0.2), mu=MU, model="exact")
    assert np.allclose(d.pressure, c.pressure[:, ::-1], rtol=1e-8, atol=1e-6 * c.pmax)
    assert np.allclose(d.tx, c.tx[:, ::-1], atol=1e-6 * MU * c.pmax)
    assert np.allclose(d.ty, -c.ty[:, ::-1], atol=1e-6 * MU * c.pmax)


def test_no_contact_status():
    gap, dx, dy, h = hertz_grid(1.0, 1.0, 16)
    r = solve_patch(gap + 1e-3, dx, dy, MAT, penetration=1e-4, creepage=(1e-3, 0, 0), model="exact")
    assert r.status == "no contact" and r.Fn == 0 and r.Fx == 0 and not r.pressure.any()


def test_two_patches_at_once():
    n, dx, dy = 24, 0.4e-3, 0.8e-3
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = (np.arange(2 * n) - (2 * n - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    gap = np.minimum(X ** 2 + 2 * (Y + 0.009) ** 2, X ** 2 + 3 * (Y - 0.008) ** 2 + 2e-5)
    r = solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact")
    left = r.pressure[:, Y[0] < 0].sum() * dx * dy
    right = r.pressure[:, Y[0] > 0].sum() * dx * dy
    assert left + right == pytest.approx(N, rel=1e-9) and left > right > 0


def test_usfd_wear_bands_and_depth():
    assert wear_rate([5.0, 20.0, 100.0]) == pytest.approx([26.5, 55.0, 55.0 + 61.9 * 22.8])
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 24)
    r = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=(2e-3, 0, 0), mu=MU, model="exact")
    w = usfd_wear(r)
    assert w.depth.shape == (24,) and (w.depth >= 0).all() and w.depth.max() > 0
    slip_cells = (~r.stick) & (r.pressure > 0)
    assert np.all(w.index[r.stick] == 0) and np.all(w.index[slip_cells] > 0)
    # depth of one strip by hand: sum k dx / rho
    j = 12
    k = wear_rate(np.hypot(r.tx[:, j], r.ty[:, j]) * 1e-6 * r.slip[:, j])
    assert w.depth[j] == pytest.approx((k * dx * 1e-3 / 7850.0).sum(), rel=1e-12)


def test_dense_and_fft_routes_agree():
    from wrdyn.contact.exact.solver import exact
    gap, dx, dy, h = hertz_grid(1.163, 0.659, 20)
    cr = (1e-3, -5e-4, 0.2)
    a = solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=cr, mu=MU, model="exact")
    b = exact(gap, dx, dy, MAT, N, None, cr, MU, dense_max=0)
    assert a.info["tangential_route"] == "dense" and b.info["tangential_route"] != "dense"
    assert np.allclose(a.tx, b.tx, atol=1e-5 * MU * a.pmax)
    assert np.allclose(a.ty, b.ty, atol=1e-5 * MU * a.pmax)
    assert (a.stick == b.stick).all()
