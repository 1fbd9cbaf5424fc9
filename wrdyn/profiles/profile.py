"""The Profile object: one wheel or rail cross-section in wrdyn's convention, with its spline.

wrdyn profile convention (every built-in and every file profile ends in it):

* metres;
* ``y`` lateral, positive toward the FIELD side (away from the flange for a wheel, away from
  the gauge face for a rail), increasing along the stored points;
* ``z`` vertical, positive UP (away from the rail for a wheel, out of the rail head for a rail);
* wheel origin: the tape (nominal rolling) circle, ``z(0) = 0``; the rolling radius at ``y`` is
  ``r0 - z(y)``, so the flange tip has ``z ~ -0.028``;
* rail origin: the highest point of the profile as loaded (the crown centre of an upright
  standard rail).

The curve is a piecewise cubic ``z(y)`` (scipy PPoly layout: breakpoints ``bp``, coefficients
``coef[4, n]``) that the njit kernels evaluate directly (:mod:`wrdyn.kernels.spline`).
"""
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PPoly, make_smoothing_spline

from ..errors import WrdynError

#: profile parts steeper than this (flange back, rail flank, vertical faces) are cut off:
#: no contact happens there and z(y) is ill-conditioned
MAX_SLOPE_DEG = 80.0
#: a step back in y larger than this [m] is a loop (error); smaller ones are measurement noise
MAX_BACKSTEP = 1.0e-3


@dataclass
class Profile:
    """A wheel or rail profile (see module docstring for the convention).

    Attributes: ``kind`` ("wheel" | "rail"), ``name``, ``source`` (definition or file),
    ``y``, ``z`` [m] (the points the spline was built from), ``bp``, ``coef`` (spline),
    ``outline`` (the points before steep faces were cut, used to find a rail's gauge point),
    ``datum`` (y, z) [m]: where the file's (or definition's) own origin lies in wrdyn's
    coordinates, so that a file coordinate is ``y_file = y - datum[0]`` (a rail file whose
    origin is not its highest point, as the Manchester benchmark's UIC60, has datum != 0).
    """

    kind: str
    name: str
    source: str
    y: np.ndarray
    z: np.ndarray
    bp: np.ndarray
    coef: np.ndarray
    outline: tuple = None     # (y, z) before steep faces were cut (rail gauge point) [m]
    datum: tuple = (0.0, 0.0)  # the source's own origin in wrdyn's coordinates [m]
    _pp: PPoly = field(init=False, repr=False)

    def __post_init__(self):
        self.bp = np.ascontiguousarray(self.bp, dtype=np.float64)
        self.coef = np.ascontiguousarray(self.coef, dtype=np.float64)
        self._pp = PPoly(self.coef, self.bp, extrapolate=True)

    @property
    def y_min(self):
        """Lowest lateral coordinate covered by the spline [m]."""
        return float(self.bp[0])

    @property
    def y_max(self):
        """Highest lateral coordinate covered by the spline [m]."""
        return float(self.bp[-1])

    def z_at(self, y):
        """Height z [m] at lateral position(s) y [m]."""
        return self._pp(y)

    def slope_at(self, y):
        """Slope dz/dy [-] at y [m]."""
        return self._pp(y, 1)

    def curvature_at(self, y):
        """Signed curvature [1/m] of the curve z(y): z'' / (1 + z'^2)^1.5 (z up).

        A rail crown of radius R gives -1/R; a wheel tread hollow (concave toward the rail)
        gives a negative value too, a convex wheel tread a positive one.
        """
        d1 = self._pp(y, 1)
        return self._pp(y, 2) / (1.0 + d1 * d1) ** 1.5


def ppoly_arrays(pp):
    """(bp, coef) of a scipy PPoly/BSpline-derived PPoly with zero-length intervals removed."""
    x = np.asarray(pp.x, dtype=np.float64)
    c = np.asarray(pp.c, dtype=np.float64)
    keep = np.diff(x) > 0.0
    bp = np.concatenate([x[:-1][keep], x[-1:]])
    return bp, np.ascontiguousarray(c[:, keep])


def profile_spline(kind, y, z, cutoff_wavelength):
    """Smoothing spline of a profile; a wheel's is shifted so that z(0) = 0 exactly."""
    bp, coef = smoothing_spline(y, z, cutoff_wavelength)
    if kind == "wheel":
        coef[3] -= PPoly(coef, bp)(0.0)
    return bp, coef


def smoothing_spline(y, z, cutoff_wavelength=1.0e-3):
    """Smoothing cubic spline of measured points, stable on worn profiles.

    Penalised least squares (scipy ``make_smoothing_spline``): minimises
    ``sum (z_i - f(y_i))^2 + lam * int f''^2 dy``. ``lam`` is set from a cutoff wavelength
    [m] (waves shorter than it are damped by more than half): ``lam = (wl/2pi)^4 / dy_med``
    ``0`` interpolates. 1 mm keeps design profiles within ~0.05 mm of their points while
    removing the point-to-point noise of measured ones. Returns ``(bp, coef)``.
    """
    cutoff_wavelength = float(cutoff_wavelength)
    if not cutoff_wavelength >= 0.0:
        raise WrdynError(f"smoothing must be a cutoff wavelength >= 0 [m], got {cutoff_wavelength!r}")
    dy = float(np.median(np.diff(y)))
    lam = (cutoff_wavelength / (2.0 * np.pi)) ** 4 / dy
    spl = make_smoothing_spline(y, z, lam=lam)
    return ppoly_arrays(PPoly.from_spline(spl))


MIN_POINTS = 5      # the smoothing spline needs five


def trim_and_check(y, z, source, lines=None):
    """Cut steep/turning-back ends (faces, flanks), then demand strictly increasing y.

    Raises WrdynError naming ``source`` and, where known, the file line of a loop.
    """
    y = np.asarray(y, dtype=np.float64)
    z = np.asarray(z, dtype=np.float64)
    if y.size < MIN_POINTS:
        raise WrdynError(f"{source}: a profile needs at least {MIN_POINTS} points, found {y.size}")
    bad = ~(np.isfinite(y) & np.isfinite(z))
    if bad.any():
        k = int(np.argmax(bad))
        where = f" line {lines[k]}" if lines is not None else f" point {k}"
        raise WrdynError(f"{source}:{where}: value is not finite (y={float(y[k])!r}, "
                         f"z={float(z[k])!r})")
    if y[-1] < y[0]:
        y, z = y[::-1], z[::-1]
        lines = None if lines is None else lines[::-1]
    tmax = np.tan(np.radians(MAX_SLOPE_DEG))
    dy = np.diff(y)
    dz = np.diff(z)
    ok = (dy > 0) & (np.abs(dz) <= tmax * dy)
    if not ok.any():
        raise WrdynError(f"{source}: no usable part (every segment is vertical or turns back)")
    first = int(np.argmax(ok))
    last = len(ok) - int(np.argmax(ok[::-1]))  # one past the last ok segment
    y, z = y[first:last + 1], z[first:last + 1]
    lines = None if lines is None else lines[first:last + 1]
    # measured profiles jitter: a small step back in y is noise and is sorted out; a larger one
    # means the curve really turns back (a loop), which no z(y) can represent
    back = np.maximum.accumulate(y) - y
    if (back > MAX_BACKSTEP).any():
        k = int(np.argmax(back > MAX_BACKSTEP))
        where = f" line {lines[k]}" if lines is not None else f" point {k}"
        raise WrdynError(f"{source}:{where}: the profile turns back on itself (loop) at "
                         f"y={y[k]:.6g} m, {back[k]*1e3:.2f} mm behind the points before it; "
                         "lateral coordinates must increase along the profile")
    order = np.argsort(y, kind="stable")
    y, z = y[order], z[order]
    uy, inv = np.unique(y, return_inverse=True)
    if uy.size < y.size:   # equal y: average
        z = np.bincount(inv, weights=z) / np.bincount(inv)
        y = uy
    if y.size < MIN_POINTS:
        raise WrdynError(f"{source}: fewer than {MIN_POINTS} usable points after cutting "
                         "vertical faces")
    return y, z


def move_to_origin(kind, y, z, raw, source):
    """Shift points and outline to wrdyn's origin: wheel z(0) = 0 at the tape circle y = 0;
    rail: its highest point at (0, 0). Returns (y, z, raw, datum): datum the source's origin
    in the new coordinates."""
    if kind == "wheel":
        if not (y[0] <= 0.0 <= y[-1]):
            raise WrdynError(f"{source}: wheel profile does not reach its tape circle y = 0 "
                             f"(covers {y[0]*1e3:.1f} .. {y[-1]*1e3:.1f} mm)")
        z0 = np.interp(0.0, y, z)
        return y, z - z0, (raw[0], raw[1] - z0), (0.0, float(-z0))
    i = int(np.argmax(z))
    return (y - y[i], z - z[i], (raw[0] - y[i], raw[1] - z[i]),
            (float(-y[i]), float(-z[i])))
