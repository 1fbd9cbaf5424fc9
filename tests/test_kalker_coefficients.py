"""Kalker's Cij: table rows returned exactly, continuity, asymptotes, bundled copy = reference."""
import numpy as np
import pytest

import wrdyn
from wrdyn.contact import kalker_coefficients
from wrdyn.profiles.standard import models_dir
from conftest import SHARED


def rows():
    out = []
    for line in (models_dir() / "kalker" / "kalker_cij_table_E3.txt").read_text().splitlines():
        s = line.split("#", 1)[0].split()
        if len(s) == 10:
            out.append([float(v) for v in s])
    return out


def test_bundled_table_equals_shared_reference():
    ref = SHARED / "reference" / "kalker_cij.txt"
    if not ref.is_file():
        pytest.skip(f"{ref} absent (../shared not beside the checkout)")
    strip = lambda t: [ln for ln in t.splitlines() if ln.strip() and not ln.startswith("# Copy")]
    assert strip((models_dir() / "kalker" / "kalker_cij_table_E3.txt").read_text()) == strip(ref.read_text())


@pytest.mark.parametrize("k", range(19))
def test_table_rows_come_back_exactly(k):
    r = rows()[k]
    g = r[0]
    a_over_b = g if k < 10 else 1 / g
    for j, nu in enumerate((0.0, 0.25, 0.5)):
        c = kalker_coefficients(a_over_b, nu)
        assert c == pytest.approx((r[1 + j], r[4 + j], r[7 + j]), rel=1e-12)


@pytest.mark.parametrize("nu", [0.0, 0.28, 0.5])
def test_continuous_across_circle_and_table_ends(nu):
    for x in (1.0, 0.1, 10.0):
        lo = np.array(kalker_coefficients(x * (1 - 1e-9), nu))
        hi = np.array(kalker_coefficients(x * (1 + 1e-9), nu))
        assert np.allclose(lo, hi, rtol=1e-6)


def test_asymptotic_growth_below_table():
    """a >> b: C11 ~ 1/(g ln) grows; a << b: C11 -> pi^2/(4(1-nu)) shape kept (scaled)."""
    c_10 = kalker_coefficients(10, 0.25)
    c_100 = kalker_coefficients(100, 0.25)
    assert c_100[0] > 5 * c_10[0] and c_100[2] > 10 * c_10[2]
    small = kalker_coefficients(0.001, 0.25)
    assert small[0] == pytest.approx(kalker_coefficients(0.1, 0.25)[0], rel=1e-9)  # constant law
    assert small[2] < kalker_coefficients(0.01, 0.25)[2] < kalker_coefficients(0.1, 0.25)[2]


def test_nu_interpolation_between_nodes():
    c25, c28, c50 = (kalker_coefficients(0.5, nu)[0] for nu in (0.25, 0.28, 0.5))
    assert c25 < c28 < c50


def test_bad_input():
    with pytest.raises(wrdyn.WrdynError, match="a_over_b"):
        kalker_coefficients(0.0, 0.25)
    with pytest.raises(wrdyn.WrdynError, match="nu"):
        kalker_coefficients(1.0, 0.7)
    # beyond the semi-axes' ratio (wrdyn.limits): no finite answer (1e300 gave (0, 0, nan))
    for r in (1e300, 1e-300, 1.01e6, 0.99e-6):
        with pytest.raises(wrdyn.WrdynError, match=r"a_over_b must be in \[1e-06, 1e\+06\]"):
            kalker_coefficients(r, 0.28)
    for r in (1e6, 1e-6):
        assert np.isfinite(kalker_coefficients(r, 0.28)).all() and min(kalker_coefficients(r, 0.28)) > 0
