"""Quasi-static balances of a steady curving run, derived from rigid-body statics and not from
the equations of motion: the checks of the vertical load, the load transfer and the car body's
lean (:mod:`tests.test_dynamics_physics`, ``benchmarks/check_dynamics_physics.py``).

Steady curve of curvature k and cant angle c at speed V: every body feels, in its own track
frame, the lateral acceleration a_y = V^2 k cos c - g sin c and the normal one
a_n = g cos c + V^2 k sin c.
"""
import math

import numpy as np

from .equations import B_KIND, B_M, B_WS, B_X, E_J, E_K, E_P, E_RB, KIND_WHEELSET, W_BODY, W_IYY, W_R0
from .track import G_ACC


def accelerations(speed, radius, cant, cant_base=1.5):
    """(a_y, a_n) [m/s^2] of a steady curve (radius [m] > 0 to the left, cant [m])."""
    c = math.asin(cant / cant_base)
    k = 1.0 / radius
    return (speed ** 2 * k * math.cos(c) - G_ACC * math.sin(c),
            G_ACC * math.cos(c) + speed ** 2 * k * math.sin(c))


def curve_offset(X, radius):
    """Lateral position [m] of the track centre line at X [m] from the vehicle's reference
    point, in the reference point's frame (a circle: -X^2 / (2 R) to second order)."""
    return -X * X / (2.0 * radius)


def heights(model):
    """Each body's centre of gravity above rail level [m]: a wheelset's rolling radius, the
    presets' frames and car body from their parameter set."""
    P = getattr(model, "parameters", None)
    h = []
    for b, name in enumerate(model.assembly.names):
        if model.assembly.bodies[b][B_KIND] == KIND_WHEELSET:
            w = int(model.assembly.bodies[b][B_WS])
            h.append(float(model.assembly.wheelsets[w][W_R0]))
        else:
            h.append(P["frame" if name.endswith("frame") else "body"]["cg_height"])
    return np.array(h)


def roll_balance(model, means, speed, radius, cant, offsets=True):
    """Sum over bodies of m_i (a_y h_i + a_n (y_i + off_i)) + sum over wheelsets of
    I_yy (V / r0) (V / R) [N m]: the roll moment about the reference point's track centre line
    at rail level that the wheel loads carry in steady curving (means: {state name: mean}).
    off_i is the track centre line's curve offset at the body's X; the wheel loads themselves
    sit on rails that are offset too (see :func:`wheel_load_moment`). ``offsets=False``: the
    form without them, each body's y in its own track frame."""
    a_y, a_n = accelerations(speed, radius, cant)
    total = 0.0
    for b, (row, h) in enumerate(zip(model.assembly.bodies, heights(model))):
        p = model.prefixes.get(b, "")
        y = means.get(p + "y", 0.0)
        off = curve_offset(row[B_X], radius) if offsets else 0.0
        total += row[B_M] * (a_y * h + a_n * (y + off))
    for w in model.assembly.wheelsets:
        total += w[W_IYY] * (speed / w[W_R0]) * (speed / radius)
    return total


def wheel_load_moment(model, means, radius):
    """The roll moment [N m] of the wheels' contact forces about the reference point's track
    centre line at rail level: per wheelset its contact moment about its centre (``Mx``),
    moved to its own track centre at rail level (dy Fz - (r0 + z) Fy), plus its vertical load
    times its rails' curve offset."""
    total = 0.0
    for w, row in enumerate(model.assembly.wheelsets):
        p = model.wheelset_prefix(w)
        X = model.assembly.bodies[int(row[W_BODY])][B_X]
        fz = means[p + "left.Fz"] + means[p + "right.Fz"]
        fy = means[p + "left.Fy"] + means[p + "right.Fy"]
        mx = means[p + "left.Mx"] + means[p + "right.Mx"]
        dy = means[p + "dy_rail"]
        z = means.get(p + "z", 0.0)
        total += mx + dy * fz - (row[W_R0] + z) * fy + fz * curve_offset(X, radius)
    return total


def body_lean(model, means, speed, radius, cant, body="body"):
    """The car body's roll relative to its bogie frames [rad] from its quasi-static roll
    balance on the secondary springs (Knothe and Stichel, Rail Vehicle Dynamics, 2017):
    (k_phi - m g h) (phi_b - phi_f) = -m a_y h + m g h phi_f, with k_phi = sum kz d^2 over
    the secondary springs, h the centre of gravity above their tops and phi_f the frames'
    mean roll (from ``means``)."""
    a_y, _ = accelerations(speed, radius, cant)
    names = model.assembly.names
    ib = names.index(body)
    m = model.assembly.bodies[ib][B_M]
    k_phi, h, frames = 0.0, None, []
    for e in model.assembly.elements:
        if int(e[E_J]) != ib or e[E_P + 2] == 0.0:
            continue
        k_phi += e[E_K + 2] * e[E_RB + 1] ** 2
        h = -e[E_RB + 2]
        frames.append(int(e[0]))
    phi_f = float(np.mean([means[model.prefixes[f] + "roll"] for f in set(frames)]))
    mgh = m * G_ACC * h
    return (-m * a_y * h + mgh * phi_f) / (k_phi - mgh), phi_f
