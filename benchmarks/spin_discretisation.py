"""Study: where the spin's rigid slip is taken in the discrete steady-rolling equation.

The discrete slip of element I is the upstream difference over [x_I, x_I + hx]; the rigid slip
eta + phi x can be taken at x_I + f hx. f = 0 (the element centre) was wrdyn's choice until the
spin fix, f = 1/6 is CONTACT's default (Vollebregt), f = 1/2 the difference's midpoint. Every f
converges to the same limit as the grid is refined; they differ in the coarse-grid error.

For a/b in {0.2, 0.5, 1, 2, 5} and four cases each (lateral creepage alone, for the scheme's
error without spin; pure spin below and above saturation; lateral creepage with spin), the error
of Fy and Mz on 8, 12, 16 and 24 x 24 grids over +-1.1 a, b against the grid limit, in % of
mu N (Mz / (mu N c)). The limit is Richardson's extrapolation of the first-order scheme,
2 F(128) - F(64) (with f = 1/6; every f extrapolates to the same limit within 0.05 % of mu N on
the refinement test's case).

Run: python benchmarks/spin_discretisation.py
"""
import numpy as np

from wrdyn.contact.bank import MATERIAL, MU, NORMAL_FORCE, C, bank_gap
from wrdyn.contact.exact.solver import exact
from wrdyn.contact.kalker_coefficients import kalker_coefficients

SHIFTS = (0.0, 1 / 6, 1 / 3, 1 / 2)
GRIDS = (8, 12, 16, 24)
REF_N = (64, 128)


def cases(a_over_b):
    c11, c22, c23 = kalker_coefficients(a_over_b, MATERIAL.nu)
    phi1 = MU * NORMAL_FORCE / (MATERIAL.G * C ** 3 * c23)      # normalised spin 1
    eta1 = MU * NORMAL_FORCE / (MATERIAL.G * C ** 2 * c22)
    return {"eta": (0.0, -0.5 * eta1, 0.0), "spin 0.5": (0.0, 0.0, 0.5 * phi1),
            "spin 2": (0.0, 0.0, 2.0 * phi1),
            "eta+spin": (0.0, -0.5 * eta1, 1.0 * phi1)}


def forces(a_over_b, n, cr, shift):
    gap, dx, dy, h = bank_gap(a_over_b, n)
    r = exact(gap, dx, dy, MATERIAL, NORMAL_FORCE, None, cr, MU, spin_shift=shift)
    assert r.status == "ok", (a_over_b, n, cr, shift, r.status)
    return np.array([r.Fy / (MU * NORMAL_FORCE), r.Mz / (MU * NORMAL_FORCE * C)])


def main():
    print(__doc__.split("\n\n")[0])
    header = " ".join(f"f={f:.3f}".rjust(15) for f in SHIFTS)
    print(f"{'a/b':>4} {'case':>9} {'n':>3}  error of Fy / Mz [% of mu N] for {header}")
    worst = {(f, n): 0.0 for f in SHIFTS for n in GRIDS}
    rms = {(f, n): [] for f in SHIFTS for n in GRIDS}
    for s in (0.2, 0.5, 1.0, 2.0, 5.0):
        for name, cr in cases(s).items():
            ref = 2 * forces(s, REF_N[1], cr, 1 / 6) - forces(s, REF_N[0], cr, 1 / 6)
            for n in GRIDS:
                row = []
                for f in SHIFTS:
                    e = (forces(s, n, cr, f) - ref) * 100
                    if name != "eta":
                        worst[f, n] = max(worst[f, n], np.abs(e).max())
                        rms[f, n].extend(e)
                    row.append(f"{e[0]:+6.2f}/{e[1]:+6.2f}".rjust(15))
                print(f"{s:4.1f} {name:>9} {n:3d}  {' '.join(row)}")
    print("\nlargest |error| and rms error [% of mu N] over the spin cases:")
    for n in GRIDS:
        print(f"  n = {n:3d}: " + "  ".join(
            f"f={f:.3f}: {worst[f, n]:5.2f} {np.sqrt(np.mean(np.square(rms[f, n]))):5.2f}"
            for f in SHIFTS))


if __name__ == "__main__":
    main()
