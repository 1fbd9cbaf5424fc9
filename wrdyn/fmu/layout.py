"""The FMU kernel's data and workspace as ONE memory block.

The C wrapper knows nothing of numpy: it allocates one block of doubles per instance, fills it
with the image baked into ``resources/`` at build time (profiles, Kalker's table, constants;
zeros for the workspace) and passes its address. :func:`block_step` is an njit function,
generated from the layout, that carves the arrays out of the block and calls
:func:`wrdyn.fmu.kernel.fmu_step`; the FMU's cfunc and :func:`wrdyn.fmu.evaluate` both call it,
so the FMU and its Python twin run the same compiled code. The arrays themselves
(:func:`data`, :func:`workspace`, :func:`table_data`) live in :mod:`wrdyn.contact.layout` and
the block packing (:func:`image`) in :mod:`wrdyn.kernels.block`: below both the FMU and
:mod:`wrdyn.dynamics`, which uses the arrays too.
"""
import numpy as np
from numba import njit

from ..contact.layout import FMU_GRID_MAX, data, table_data, workspace  # noqa: F401 (re-exported)
from ..contact.point_kernels import FZ_FROZEN, FZ_RECORD  # noqa: F401 (re-exported)
from ..contact.wheel_kernels import MAX_POINTS
from ..kernels.block import expr, image, leaf_lines  # noqa: F401 (re-exported)
from .kernel import fmu_step

#: W's point workspace and, in it, the freeze mode's leaf and index (ws[15][3])
W_POINT, WS_SLOTS, FZ_MODE_AT = 12, 15, 3


def fmu_workspace():
    """W of the FMU: :func:`workspace` with a warm-start store and a freeze record per contact
    point (2 x MAX_POINTS), freeze mode FZ_RECORD: every evaluation records its grids, and
    the directional derivatives' perturbed evaluations run frozen on them
    (:func:`freeze_offset`; wrdyn.contact.point_kernels, "Frozen grids")."""
    W = workspace(warm_slots=2 * MAX_POINTS, freeze_slots=2 * MAX_POINTS)
    W[W_POINT][WS_SLOTS][FZ_MODE_AT] = FZ_RECORD
    return W


def freeze_offset(specs, template):
    """Offset (in doubles) of the freeze mode in the memory block of layout (specs,
    template) of (D, W, T): the C wrapper and :func:`wrdyn.fmu.evaluate` set it to FZ_FROZEN
    around the perturbed evaluations of a directional derivative, and back to FZ_RECORD."""
    leaf = template[1][W_POINT][WS_SLOTS]
    if tuple(specs[leaf][2]) != (5,) or specs[leaf][1] != "float64":
        from ..errors import WrdynError
        raise WrdynError("the memory block's layout has no freeze mode where this wrdyn keeps "
                         "it: an FMU of another version (rebuild it with `wrdyn fmu build`)")
    return int(specs[leaf][0]) + FZ_MODE_AT


def _source(specs, template):
    lines = ["def block_step(inp, par, out, mem):"] + leaf_lines(specs)
    lines.append("    return fmu_step(inp, par, out, " + ", ".join(expr(t) for t in template) + ")")
    return "\n".join(lines) + "\n"


def block_step_function(specs, template):
    """The njit function block_step(inp, par, out, mem) for this layout."""
    ns = {"np": np, "fmu_step": fmu_step}
    exec(compile(_source(specs, template), "<wrdyn.fmu.block_step>", "exec"), ns)
    return njit(error_model="numpy", nogil=True)(ns["block_step"])
