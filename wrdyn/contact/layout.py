"""The compiled contact's arrays: D (data baked per wheelset), W (workspace), T (geometry table).

The same tuples feed the FMU's kernel (:func:`wrdyn.fmu.kernel.fmu_step`, packed into one
memory block by :func:`wrdyn.kernels.block.image`) and the integrator's compiled contact
(:func:`wrdyn.dynamics.simulate.contact_arrays`), so both layers below the FMU take them from
here and neither imports the other.
"""
import numpy as np

from . import point_kernels as pk
from . import wheel_kernels as wk
from .kalker_coefficients import table
from .point import auto_settings, kernel_resolution, point_workspace
from ..geometry import kernels as gkern

FMU_GRID_MAX = 64        # cells per side of the KP / exact grids inside the FMU


def rolling_radius(wheelset):
    """The centred wheelset's contact rolling radius [m], the mean of its two wheels' main
    points (a driven axle spinning at V / this rolls the centred wheelset without
    longitudinal creepage at the main points; a wheel's other contact points, e.g. the
    second point of S1002/UIC60 centred, creep; the tape-circle radius differs by the
    profile's height there)."""
    cg = wheelset.contact_geometry(0.0, 0.0)
    if cg.status != 0:
        raise RuntimeError("the centred wheelset has no contact")
    return 0.5 * (cg.main("left").rolling_radius + cg.main("right").rolling_radius)


def data(wheelset):
    """D: the arrays the kernel reads (baked at build time); its constants cst = (nominal
    radius, eta0, max gap, centred height, rail pose beta, sy, sz, flange tip y)."""
    w = wheelset
    res = np.zeros(2)
    st = gkern.solve_roll(0.0, 0.0, w._wbp, w._wc, w._rbp, w._rc, w.nominal_radius, w._eta0,
                          np.zeros((8, 512)), res)
    if st != 0:
        raise RuntimeError("the centred wheelset has no contact")
    beta, sy, sz = w._rail_pose
    cst = np.array([w.nominal_radius, w._eta0, w.max_gap, res[1], beta, sy, sz, w.flange_tip_y])
    g, v = table()
    return (np.ascontiguousarray(w._wbp), np.ascontiguousarray(w._wc),
            np.ascontiguousarray(w._rbp), np.ascontiguousarray(w._rc), g.copy(), v.copy(), cst)


def workspace(grid_max=FMU_GRID_MAX, warm_slots=0, freeze_slots=0):
    """W: scratch arrays of one evaluation (thresholds and auto resolution included);
    warm_slots: exact-solver warm-start stores, freeze_slots: frozen-grid records (see
    :func:`wrdyn.contact.point.point_workspace`)."""
    ws, _, _ = point_workspace(grid_max, grid_max, warm_slots, freeze_slots)
    n = grid_max * grid_max
    return (np.zeros((9, 512)), np.zeros((wk.MAX_POINTS, gkern.PT_SIZE)),
            np.zeros((wk.MAX_POINTS, 3)), np.zeros(wk.MAX_POINTS),
            np.zeros((wk.MAX_POINTS, pk.PO_SIZE)), np.zeros(wk.WH_SIZE), np.zeros(2),
            np.zeros(4), np.zeros(3), np.zeros(2), auto_settings(),
            kernel_resolution(), ws, np.zeros((pk.NGRID, n)),
            np.zeros((pk.NGRID, n)))


def table_data(wheelset):
    """T: the contact geometry table over dy x yaw (wrdyn.geometry.table, cached on disk) and
    the scratch of :func:`wrdyn.contact.wheelset_kernels.wheelset_geometry` (points of both
    sides and their counts, roll / height and their derivatives, and a second points/counts
    pair)."""
    from ..geometry.table import geometry_table
    t = geometry_table(wheelset)
    pts2 = (np.zeros((2, wk.MAX_POINTS, gkern.PT_SIZE)), np.zeros(2, dtype=np.int64))
    return (np.ascontiguousarray(t.spec), np.ascontiguousarray(t.head),
            np.ascontiguousarray(t.pts), *pts2, np.zeros(6), *(a.copy() for a in pts2))
