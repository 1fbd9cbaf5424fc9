"""USFD wear model (Braghin et al. 2006; seed eq. 20-23) on a contact result's grids.

Wear index per element ``I = |t| |s|`` with the tangential traction |t| in N/mm^2 and the slip
per unit rolling speed |s| [-] (the T-gamma per area of the USFD model; the running speed
cancels), wear rate k [ug / (m mm^2)] in three bands:

    k = 5.3 I            (I < 10.4, mild)
    k = 55.0             (10.4 <= I <= 77.2, severe)
    k = 55.0 + 61.9 (I - 77.2)   (I > 77.2, catastrophic)

Depth per element per passage (eq. 21) ``k dx / rho`` and per lateral strip (eq. 20) the
sum along x. ``rho`` [kg/m^3]. Stick elements do not wear (s = 0).
"""
from dataclasses import dataclass

import numpy as np

from ..errors import check_positive

MILD, SEVERE = 10.4, 77.2


def wear_rate(index):
    """USFD wear rate k [ug/(m mm^2)] of the wear index I [N/mm^2] (array)."""
    i = np.asarray(index, dtype=float)
    return np.where(i < MILD, 5.3 * i, np.where(i <= SEVERE, 55.0, 55.0 + 61.9 * (i - SEVERE)))


@dataclass
class WearResult:
    """y [m] of the lateral strips, depth [m] per strip per passage, index and rate grids,
    the share of the contact area in the mild / severe / catastrophic bands."""

    y: np.ndarray
    depth: np.ndarray
    index: np.ndarray
    rate: np.ndarray
    bands: dict


def strip_dx(result):
    """Element length along x [m] of each lateral strip (column) of a result's grid: one
    value on the uniform grids of KP and the exact solver, each strip its own on FASTSIM's
    (nx elements over the strip's own length)."""
    x = result.x
    if x.shape[0] < 2:
        return np.zeros(x.shape[1])
    return np.abs(x[1, :] - x[0, :])


def usfd_rate(result):
    """The patch's USFD wear rate: material lost per metre rolled [ug/m], the sum of
    k dA over the elements in contact."""
    if result.status != "ok" or result.pressure is None or result.slip_x is None:
        return 0.0
    index = np.hypot(result.tx, result.ty) * 1e-6 * result.slip
    y = result.y[0]
    dy = float(np.abs(y[1] - y[0])) if y.size > 1 else 0.0
    area = strip_dx(result)[None, :] * dy * 1e6                   # mm^2
    return float((wear_rate(index) * (result.pressure > 0) * area).sum())


def usfd_wear(result, density=7850.0):
    """USFD wear of a ContactResult with slip grids (exact, KP or FASTSIM)."""
    rho = check_positive("density", density)
    t = np.hypot(result.tx, result.ty) * 1e-6                 # N/mm^2
    index = t * result.slip
    rate = wear_rate(index)                                    # ug / (m mm^2)
    dx = strip_dx(result)[None, :]
    # ug/(m mm^2) * m -> ug/mm^2 -> kg/m^2 (1 ug/mm^2 = 1e-9 kg / 1e-6 m^2 = 1e-3 kg/m^2)
    depth_el = rate * dx * 1e-3 / rho                          # m per element and passage
    inside = result.pressure > 0
    n = max(int(inside.sum()), 1)
    bands = {"mild": float(((index > 0) & (index < MILD) & inside).sum() / n),
             "severe": float(((index >= MILD) & (index <= SEVERE) & inside).sum() / n),
             "catastrophic": float(((index > SEVERE) & inside).sum() / n)}
    return WearResult(result.y[0].copy(), depth_el.sum(axis=0), index, rate, bands)
