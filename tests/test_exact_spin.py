"""Kalker's exact theory under spin: convergence, grid refinement, symmetry, the transient march,
Kalker's linear theory (C23 and its reciprocal in the spin moment), the full-slip spin moment,
and warm starts."""
import numpy as np
import pytest

import wrdyn
from wrdyn.contact import hertz, solve_patch
from wrdyn.contact.exact.transient import transient_rolling
from conftest import kalker_e3

# the spin cases: G = 82 GPa, nu = 0.28, FN = 82 kN, mu = 0.3
MAT = wrdyn.Material(G=82e9, nu=0.28)
N, MU = 82e3, 0.3


def ellipse_grid(a, b, n, ext=1.1):
    """Quadratic gap whose Hertz patch under N has semi-axes a, b [m]; n x n elements over
    +-ext a, +-ext b."""
    from scipy.optimize import brentq
    ratio = brentq(lambda A: hertz(A, 1.0, N, MAT).a / hertz(A, 1.0, N, MAT).b - a / b, 1e-3, 1e3)
    k = brentq(lambda k: hertz(ratio * k, k, N, MAT).a - a, 1e-4, 1e4)
    h = hertz(ratio * k, k, N, MAT)
    dx, dy = 2 * ext * a / n, 2 * ext * b / n
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = (np.arange(n) - (n - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    return ratio * k * X ** 2 + k * Y ** 2, dx, dy, h


def solve(gap, dx, dy, creepage, **kw):
    return solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=creepage, mu=MU,
                       model="exact", **kw)


# CONTACT (E.A.H. Vollebregt; github.com/eve70a/CONTACT, Apache-2.0), examples/fastsim.inp,
# first case: this Hertzian patch (AA = 8, BB = 4 mm, FN = 82 kN, mu 0.3, G = 82 GPa, nu 0.28,
# CETA = -6.25e-4, CPHI = 6.25e-4 1/mm) solved with Kalker's exact theory on 44 x 44
# elements over +-1.1 a, +-1.1 b; examples/fastsim.ref_out (commit d431cdb) prints
# FY/FSTAT/FN -0.6074, MZ -4.821E+04 N mm, APPROACH 9.266E-02 mm, PMAX 1223 N/mm2.
CONTACT_FASTSIM_CASE1 = {"Fy_muN": -0.6074, "Mz": -48.21, "penetration": 92.66e-6,
                         "pmax": 1223e6}


def test_large_spin_matches_contact_on_its_grid():
    """The issue's failing case (was 'not converged', Fy = -6.8 kN, Fx = +394 N) on CONTACT's
    own grid: wrdyn's exact solver gives CONTACT's printed numbers to their last digit
    (measured: -0.60743, -48.21 N m, 92.656 um, 1223 MPa); tolerances are twice the print
    resolution."""
    gap, dx, dy, h = ellipse_grid(8e-3, 4e-3, 44, ext=1.1)
    assert (dx, dy) == pytest.approx((0.4e-3, 0.2e-3), rel=1e-12)     # CONTACT's DQ, DY
    r = solve(gap, dx, dy, (0.0, -6.25e-4, 0.625))
    assert r.status == "ok"
    assert abs(r.Fx) < 1e-5 * MU * N                 # symmetric in y: no Fx
    ref = CONTACT_FASTSIM_CASE1
    assert r.Fy / (MU * N) == pytest.approx(ref["Fy_muN"], abs=1e-4)
    assert r.Mz == pytest.approx(ref["Mz"], abs=0.01)
    assert r.penetration == pytest.approx(ref["penetration"], abs=1e-8)
    assert r.pmax == pytest.approx(ref["pmax"], abs=1e6)
    r = solve(gap, dx, dy, (0.0, 0.0, 0.625))
    assert r.status == "ok" and r.Fy < 0


@pytest.mark.slow
def test_grid_refinement_under_spin():
    """Forces converge with the grid (first order): the three finest of 16..96 elements across
    agree within 1 % of mu N (Fy and Mz / a), and 16 elements are within 5 % of 96."""
    f = []
    for n in (16, 48, 64, 96):
        gap, dx, dy, h = ellipse_grid(8e-3, 4e-3, n)
        r = solve(gap, dx, dy, (0.0, -6.25e-4, 0.625))
        assert r.status == "ok"
        f.append((r.Fy / (MU * N), r.Mz / (MU * N * 8e-3)))
    f = np.array(f)
    assert np.ptp(f[1:, 0]) < 0.01 and np.ptp(f[1:, 1]) < 0.01
    assert np.all(np.diff(f[:, 0]) < 0)          # monotone approach from below
    assert abs(f[0, 0] - f[-1, 0]) < 0.05


def test_coarse_grid_spin_force():
    """The issue's pure-spin case on its 11 x 11 grid over +-1.57 a (circle a = 9 mm,
    phi = 0.111 1/m; it was 4 % of mu N low) against the same problem on 121 x 121 elements,
    computed here; that reference is itself converged: 101 x 101 agrees within 1e-4 of mu N
    (measured: -0.37947 coarse, -0.37646 and -0.37648 fine; 161 x 161 gives -0.37653). The
    tolerance, 0.6 % of mu N, is twice the coarse grid's measured 0.30 %."""
    def circle(n):
        G, nu = MAT.G, MAT.nu
        R = 4 * (G / (1 - nu)) * (9e-3) ** 3 / (3 * N)
        dx = 2 * 1.57 * 9e-3 / n
        x = (np.arange(n) - (n - 1) / 2) * dx
        X, Y = np.meshgrid(x, x, indexing="ij")
        return solve((X ** 2 + Y ** 2) / (2 * R), dx, dx, (0.0, 0.0, 0.111))
    coarse, fine, check = circle(11), circle(121), circle(101)
    assert coarse.status == fine.status == check.status == "ok"
    assert check.Fy / (MU * N) == pytest.approx(fine.Fy / (MU * N), abs=1e-4)
    assert coarse.Fy / (MU * N) == pytest.approx(fine.Fy / (MU * N), abs=0.006)


@pytest.mark.parametrize("cr", [(0.0, -3e-4, 0.6), (2e-4, 5e-4, -0.3), (-1e-3, 0.0, 1.5)])
def test_symmetry_under_spin(cr):
    """Fx(xi, eta, phi) = Fx(xi, -eta, -phi); Fy and Mz odd (the y mirror of the problem)."""
    gap, dx, dy, h = ellipse_grid(8e-3, 4e-3, 20)
    a = solve(gap, dx, dy, cr)
    b = solve(gap, dx, dy, (cr[0], -cr[1], -cr[2]))
    assert a.status == b.status == "ok"
    tol = 1e-6 * MU * N
    assert b.Fx == pytest.approx(a.Fx, abs=tol)
    assert b.Fy == pytest.approx(-a.Fy, abs=tol)
    assert b.Mz == pytest.approx(-a.Mz, abs=tol * 8e-3)


SPIN_CASES = [(xi, eta, phi) for phi in (0.2, 0.6, 1.2, -0.8)
              for xi, eta in ((0.0, 0.0), (0.0, -3e-4), (2e-4, 0.0), (-3e-4, 4e-4), (5e-4, -5e-4))]


def test_transient_march_reaches_the_steady_solution():
    """20 spin cases: marching the instationary problem over 3 patch lengths (its own convex
    solver on the influence matrix, not the steady operator) reaches the steady solver's
    forces within 0.5 % of mu N."""
    gap, dx, dy, h = ellipse_grid(8e-3, 4e-3, 14)
    worst = 0.0
    for cr in SPIN_CASES:
        r = solve(gap, dx, dy, cr)
        assert r.status == "ok"
        t = transient_rolling(r.pressure, dx, dy, MAT, cr, MU, patch_lengths=3.0)
        worst = max(worst, abs(t["Fx"] - r.Fx), abs(t["Fy"] - r.Fy),
                    abs(t["Mz"] - r.Mz) / h.a)
    assert worst < 0.005 * MU * N


@pytest.mark.parametrize("a_over_b", [0.5, 2.0])
def test_small_spin_limit_and_reciprocity(a_over_b):
    """Small spin: -Fy / (G c^3 phi) is Kalker's C23; small lateral creepage: the spin moment
    Mz / (G c^3 eta) is C23 too (Kalker's reciprocity C32 = -C23). Within 3 % on 36 elements
    across the patch."""
    b = 5e-3
    gap, dx, dy, h = ellipse_grid(a_over_b * b, b, 40, ext=1.1)
    c = np.sqrt(h.a * h.b)
    assert h.a / h.b == pytest.approx(a_over_b, rel=1e-6)
    _, _, c23 = kalker_e3(a_over_b, MAT.nu)         # Kalker's Table E.3, not the package's lookup
    rs = solve(gap, dx, dy, (0.0, 0.0, 1e-5))
    re = solve(gap, dx, dy, (0.0, 1e-8, 0.0))
    assert rs.stick[rs.pressure > 0].all() and re.stick[re.pressure > 0].all()
    assert -rs.Fy / (MAT.G * c ** 3 * 1e-5) == pytest.approx(c23, rel=0.03)
    assert re.Mz / (MAT.G * c ** 3 * 1e-8) == pytest.approx(c23, rel=0.03)


def test_full_slip_spin_moment():
    """Large pure spin on a circle: every element slides around the spin centre, so
    |Mz| -> mu sum p r dA (3 pi / 16 mu N a for Hertz) and Fy -> 0 as 1 / phi."""
    gap, dx, dy, h = ellipse_grid(6e-3, 6e-3, 30)
    r = solve(gap, dx, dy, (0.0, 0.0, 60.0))
    assert r.status == "ok" and not r.stick.any()
    x = r.x + dx / 6                # the rigid rotation's centre sits hx/6 behind the centre
    bound = MU * (r.pressure * np.hypot(x, r.y)).sum() * dx * dy
    assert -r.Mz == pytest.approx(bound, rel=0.01)
    assert -r.Mz / (MU * N * h.a) == pytest.approx(3 * np.pi / 16, rel=0.03)
    assert abs(r.Fy) < 0.05 * MU * N


def test_warm_start_gives_the_same_solution_with_fewer_products():
    gap, dx, dy, h = ellipse_grid(8e-3, 4e-3, 24)
    a = solve(gap, dx, dy, (1e-4, -3e-4, 0.5))
    cold = solve(gap, dx, dy, (1.05e-4, -3.1e-4, 0.52))
    warm = solve(gap, dx, dy, (1.05e-4, -3.1e-4, 0.52), warm_start=a)
    assert cold.status == warm.status == "ok"
    assert warm.Fy == pytest.approx(cold.Fy, abs=1e-5 * MU * N)
    assert warm.Fx == pytest.approx(cold.Fx, abs=1e-5 * MU * N)
    assert warm.info["products"] < cold.info["products"]
    with pytest.raises(wrdyn.WrdynError, match="warm_start"):
        solve(gap[:-1], dx, dy, (1e-4, 0, 0), warm_start=a)


def test_hertzian_bank_design_and_a_sample_converges():
    """The 3220-case design (5 shapes x 4 spins x 7 directions x 23 magnitudes up to 12 times
    saturation); every 23rd case on a 16 x 16 grid converges (benchmarks/bench_spin_bank.py
    runs all 3220)."""
    from wrdyn.contact.bank import bank_gap, hertzian_bank
    cases = hertzian_bank()
    assert len(cases) == 3220
    assert {c.a_over_b for c in cases} == {0.2, 0.5, 1.0, 2.0, 5.0}
    assert max(c.magnitude for c in cases) == pytest.approx(12.0)
    gaps = {}
    for c in cases[::23]:
        if c.a_over_b not in gaps:
            gaps[c.a_over_b] = bank_gap(c.a_over_b, 16)
        gap, dx, dy, h = gaps[c.a_over_b]
        assert h.a / h.b == pytest.approx(c.a_over_b, rel=1e-6)
        r = solve_patch(gap, dx, dy, MAT, normal_force=82e3, creepage=c.creepage, mu=0.3,
                        model="exact")
        assert r.status == "ok", c
        assert np.hypot(r.Fx, r.Fy) <= 0.3 * 82e3 * (1 + 1e-9)
