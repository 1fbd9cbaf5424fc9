"""The Hertzian test bank of tangential contact cases (a statistical design over shape,
creepage direction and magnitude, and spin), for the exact solver's convergence check and the
fast models' error statistics.

Design (as asked for in the project's exact-solver issue, after the statistical design of
Vollebregt's creep-force studies): a/b in {0.2, 0.5, 1, 2, 5}; normalised spin in
{0, 0.5, 1, 2}; 7 creepage directions from -90 to 90 deg; 23 creepage magnitudes from 0 to 12
times the saturation creepage: 5 x 4 x 7 x 23 = 3220 cases.

Normalisation (Kalker's linear theory, c = sqrt(a b)): the saturation creepages are
xi_s = mu N / (G c^2 C11) and eta_s = mu N / (G c^2 C22), the creepages at which the linear
force alone reaches mu N; a case of direction theta and magnitude m has
(xi, eta) = m (cos theta xi_s, sin theta eta_s). Normalised spin s gives
phi = s mu N / (G c^3 C23): s = 1 is the spin whose linear lateral force alone reaches mu N.
Magnitudes: 0 and 22 values geometrically spaced from 0.05 to 12 (denser where the creep curve
bends). The load case is the issue's: N = 82 kN, mu = 0.3, G = 82 GPa, nu = 0.28, c = 6 mm.
"""
from dataclasses import dataclass

import numpy as np

from ..material import Material
from .hertz import hertz
from .kalker_coefficients import kalker_coefficients

SHAPES = (0.2, 0.5, 1.0, 2.0, 5.0)
SPINS = (0.0, 0.5, 1.0, 2.0)
DIRECTIONS_DEG = tuple(np.linspace(-90.0, 90.0, 7))
MAGNITUDES = tuple(np.concatenate([[0.0], np.geomspace(0.05, 12.0, 22)]))
NORMAL_FORCE = 82e3
MU = 0.3
MATERIAL = Material(G=82e9, nu=0.28)
C = 6e-3


@dataclass(frozen=True)
class BankCase:
    """One case: its design coordinates and its creepages (xi, eta [-], phi [1/m])."""
    index: int
    a_over_b: float
    spin: float
    direction_deg: float
    magnitude: float
    xi: float
    eta: float
    phi: float

    @property
    def creepage(self):
        return (self.xi, self.eta, self.phi)


def _curvatures(a_over_b, material=MATERIAL, normal_force=NORMAL_FORCE, c=C):
    """Gap curvatures A, B [1/m] whose Hertz patch has a/b = a_over_b and sqrt(ab) = c."""
    from scipy.optimize import brentq
    ratio = brentq(lambda r: hertz(r, 1.0, normal_force, material).a
                   / hertz(r, 1.0, normal_force, material).b - a_over_b, 1e-3, 1e3)
    k = brentq(lambda k: np.sqrt(hertz(ratio * k, k, normal_force, material).a
                                 * hertz(ratio * k, k, normal_force, material).b) - c,
               1e-3, 1e3)
    return ratio * k, k


def hertzian_bank(shapes=SHAPES, spins=SPINS, directions_deg=DIRECTIONS_DEG,
                  magnitudes=MAGNITUDES, mu=MU, normal_force=NORMAL_FORCE, material=MATERIAL,
                  c=C):
    """The bank's cases, ordered shape, spin, direction, magnitude (magnitude fastest: a
    slowly changing sequence for warm starts)."""
    cases = []
    G = material.G
    for s_ab in shapes:
        c11, c22, c23 = kalker_coefficients(s_ab, material.nu)
        xi_s = mu * normal_force / (G * c * c * c11)
        eta_s = mu * normal_force / (G * c * c * c22)
        for spin in spins:
            phi = spin * mu * normal_force / (G * c ** 3 * c23)
            for th in directions_deg:
                t = np.radians(th)
                for m in magnitudes:
                    cases.append(BankCase(len(cases), s_ab, spin, float(th), float(m),
                                          float(m * np.cos(t) * xi_s),
                                          float(m * np.sin(t) * eta_s), float(phi)))
    return cases


def bank_gap(a_over_b, n=24, ext=1.1, material=MATERIAL, normal_force=NORMAL_FORCE, c=C):
    """Quadratic gap [m] for a bank shape on an n x n grid over +-ext a, +-ext b.
    Returns (gap, dx, dy, hertz result)."""
    A, B = _curvatures(a_over_b, material, normal_force, c)
    h = hertz(A, B, normal_force, material)
    dx, dy = 2 * ext * h.a / n, 2 * ext * h.b / n
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = (np.arange(n) - (n - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    return A * X ** 2 + B * Y ** 2, dx, dy, h
