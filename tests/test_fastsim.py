"""FASTSIM: linear theory, full slip, the simplified theory's continuum solution, signs."""
import numpy as np
import pytest

import wrdyn
from wrdyn import reference
from wrdyn.contact import fastsim, hertz, solve_ellipse
from conftest import KALKER_E3, SHARED, ellipse, kalker_e3

MAT = wrdyn.Material(E=206e9, nu=0.28)
N, MU = 83.3e3, 0.5


def test_table_literals_match_the_shared_reference():
    ref = SHARED / "reference" / "kalker_cij.txt"
    if not ref.is_file():
        pytest.skip(f"{ref} is absent (the ../shared folder is not beside this checkout)")
    rows = [[float(v) for v in ln.split("#")[0].split()] for ln in ref.read_text().splitlines()
            if len(ln.split("#")[0].split()) == 10]
    part1, part2 = rows[:10], rows[10:]
    got = {0.5: next(r for r in part1 if r[0] == 0.5), 1.0: part1[-1],
           2.0: next(r for r in part2 if r[0] == 0.5)}
    for k, row in got.items():
        assert tuple(row[1:]) == sum(KALKER_E3[k], ()), k


@pytest.mark.parametrize("model", ["fastsim", "fastrip"])
@pytest.mark.parametrize("a_over_b", [0.5, 1.0, 2.0])
@pytest.mark.parametrize("creepage", [(1e-6, 0, 0), (0, 1e-6, 0), (0, 0, 1e-5)])
def test_small_creepage_gives_kalker_linear_theory(model, a_over_b, creepage):
    """FASTSIM and the FaStrip-type strip theory reproduce Kalker's linear theory
    Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23 phi with Table E.3's coefficients."""
    a, b = ellipse(a_over_b)
    r = solve_ellipse(a, b, N, creepage, MU, MAT, model, 20, 20)
    c11, c22, c23 = kalker_e3(a_over_b, MAT.nu)
    c = np.sqrt(a * b)
    xi, eta, phi = creepage
    fx, fy = -MAT.G * c ** 2 * c11 * xi, -MAT.G * c ** 2 * c22 * eta - MAT.G * c ** 3 * c23 * phi
    assert r.stick.all()
    # measured on 20 x 20: within 0.15 % (FASTSIM), 0.34 % (FaStrip) of the table's values
    assert r.Fx == pytest.approx(fx, rel=0.007, abs=1e-9 * N)
    assert r.Fy == pytest.approx(fy, rel=0.007, abs=1e-9 * N)


@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_full_slip_gives_mu_n_along_creepage(bound):
    a, b = ellipse(0.7)
    xi, eta = 0.02, -0.015
    r = fastsim(a, b, N, (xi, eta, 0.0), MU, MAT, 20, 20, bound=bound)
    if bound == "parabolic":
        assert not r.stick.any()
        assert np.hypot(r.Fx, r.Fy) == pytest.approx(MU * N, rel=1e-12)
        assert np.arctan2(r.Fy, r.Fx) == pytest.approx(np.arctan2(-eta, -xi), abs=1e-12)
    else:   # the elliptic bound's infinite slope keeps the first element of each strip stuck
        assert 0.995 * MU * N < np.hypot(r.Fx, r.Fy) <= MU * N
        assert np.arctan2(r.Fy, r.Fx) == pytest.approx(np.arctan2(-eta, -xi), abs=1e-2)
    assert r.Fn == N


def test_converges_to_simplified_theory_continuum_solution():
    """Pure longitudinal creepage, parabolic bound: FASTSIM discretises Kalker's simplified
    theory, whose continuum solution is known in closed form per strip (wrdyn.reference)."""
    a, b = ellipse(0.7)
    for xi in (2e-4, 1e-3, 2e-3):
        errs = []
        for n in (10, 20, 40, 80):
            r = fastsim(a, b, N, (xi, 0, 0), MU, MAT, n, n)
            exact = reference.fastsim_continuum_longitudinal(a, b, N, MU, r.info["flexibility"][0], xi)
            errs.append(abs(-r.Fx - exact) / exact)
        assert errs[-1] < 2e-3
        assert errs[-1] < errs[0]


def test_signs_and_stick_slip_layout():
    a, b = ellipse(1.0)
    r = fastsim(a, b, N, (1e-3, 1e-3, 0.0), MU, MAT, 20, 20)
    assert r.Fx < 0 and r.Fy < 0                       # forces on the wheel oppose creepage
    j = 10
    stick = r.stick[:, j]
    assert stick[0] and not stick[-1]                  # adhesion at the leading edge (x > 0)
    assert np.all(np.diff(stick.astype(int)) <= 0)
    spin = fastsim(a, b, N, (0, 0, 0.1), MU, MAT, 20, 20)
    assert spin.Fy < 0                                 # Fy = -G c^3 C23 phi
    lat = fastsim(a, b, N, (0, 1e-5, 0), MU, MAT, 20, 20)
    assert lat.Mz > 0                                  # Mz = +G c^3 C23 eta (C32 = -C23)
    assert np.all(r.power_density >= -1e-9) and np.all(r.power_density[r.stick] == 0)


def test_single_flexibility_option():
    a, b = ellipse(1.5)
    r3 = fastsim(a, b, N, (1e-3, 0, 0), MU, MAT, 20, 20)
    r1 = fastsim(a, b, N, (1e-3, 0, 0), MU, MAT, 20, 20, single_flexibility=True)
    assert r1.Fx == pytest.approx(r3.Fx, rel=1e-12)     # pure xi: L = L1
    m3 = fastsim(a, b, N, (1e-4, 1e-4, 0.5), MU, MAT, 20, 20)
    m1 = fastsim(a, b, N, (1e-4, 1e-4, 0.5), MU, MAT, 20, 20, single_flexibility=True)
    assert m1.Fy != pytest.approx(m3.Fy, rel=1e-3)


def test_seed_patch_runs():
    h = hertz(1.163, 0.659, N, MAT)
    r = fastsim(h.a, h.b, N, (-1e-3, 2e-3, -0.18), MU, MAT)
    assert 0 < np.hypot(r.Fx, r.Fy) < MU * N
    assert r.penetration == pytest.approx(h.penetration, rel=1e-9)   # Hertz approach, not NaN


@pytest.mark.parametrize("kw,name", [({"mu": 0.0}, "mu"), ({"creepage": (np.nan, 0, 0)}, "creepage xi"),
                                     ({"normal_force": -1.0}, "normal_force"), ({"a": 0.0}, "a"),
                                     ({"creepage": (1, 2)}, "creepage"), ({"bound": "flat"}, "bound")])
def test_bad_input(kw, name):
    args = dict(a=5e-3, b=5e-3, normal_force=N, creepage=(0, 0, 0), mu=MU, material=MAT) | kw
    with pytest.raises(wrdyn.WrdynError, match=name):
        fastsim(**args)
