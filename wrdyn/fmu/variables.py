"""The FMU's variables: one list for the model description, the C wrapper's tables and
:func:`wrdyn.fmu.evaluate` (value references are the positions in their array)."""

# (name, unit, description, start) -- Real inputs, index = position in the input array
INPUTS = [
    ("ws.y", "m", "lateral shift of the wheelset from the track centre line (> 0 to the right)", 0.0),
    ("ws.yaw", "rad", "yaw angle (> 0 turns the forward axis toward +y: clockwise seen from above)", 0.0),
    ("ws.z", "m", "vertical displacement of the wheelset centre from its nominal height "
                  "(normal_mode 1 only)", 0.0),
    ("ws.roll", "rad", "roll angle (normal_mode 1 only; mode 0 finds it from the contact)", 0.0),
    ("ws.vx", "m/s", "forward speed (the rolling speed the creepages are divided by)", 83.3),
    ("ws.vy", "m/s", "lateral velocity", 0.0),
    ("ws.vyaw", "rad/s", "yaw rate", 0.0),
    ("ws.vz", "m/s", "vertical velocity (normal_mode 0: added to the rate of the height the "
                     "contact constraint gives from ws.vy and ws.vyaw)", 0.0),
    ("ws.vroll", "rad/s", "roll rate (normal_mode 0: added to the rate of the roll the contact "
                          "constraint gives from ws.vy and ws.vyaw; 0 unless the track adds one)", 0.0),
    ("ws.omega", "rad/s", "spin about the axle (0: free rolling, ws.vx / rolling_radius)", 0.0),
    ("load.left", "N", "vertical load on the left wheel (normal_mode 0)", 83.3e3),
    ("load.right", "N", "vertical load on the right wheel (normal_mode 0)", 83.3e3),
]

# Real parameters (tunable between steps), index = position in the parameter array
REAL_PARAMETERS = [
    ("mu", "1", "friction coefficient", 0.5),
    ("E", "Pa", "Young's modulus of wheel and rail", 206e9),
    ("nu", "1", "Poisson's ratio", 0.28),
    ("dx", "m", "grid spacing of KP / exact (0: sized from the patch estimate)", 0.0),
    ("rolling_radius", "m", "rolling radius of free rolling: ws.omega = 0 spins the axle at "
                            "ws.vx / rolling_radius (0: the nominal tape-circle radius, as "
                            "wrdyn.solve_contacts; the centred wheelset's contact rolling radius, "
                            "the build's facts' rolling_radius_centred, rolls it without "
                            "longitudinal creepage at each wheel's main contact point only: a "
                            "wheel with a second point, as S1002/UIC60 centred at r 0.459907 m "
                            "and 0.460345 m, has the other point creep longitudinally); else "
                            "within [0.05, 5] m", 0.0),
]
# Integer parameters, stored after the Real ones in the same parameter array
INTEGER_PARAMETERS = [
    ("model", "contact model: 0 auto, 1 hertz-fastsim, 2 kp, 3 exact", 0),
    ("gap", "gap of KP / exact: 0 elliptic, 1 nonelliptic, 2 asymmetric", 2),
    ("normal_mode", "0: prescribed wheel loads, 1: normal force from penetration (ws.z, ws.roll)", 0),
    ("geometry", "contact geometry in normal_mode 0: 1 the dy x yaw table baked into resources/ at "
                 "build time (dy +-12 mm, yaw +-30 mrad; solved online outside it), 0 solved "
                 "online every step", 1),
]

WHEEL_REAL = [("Fx", "N"), ("Fy", "N"), ("Fz", "N"), ("Mx", "N.m"), ("My", "N.m"), ("Mz", "N.m"),
              ("Fn", "N"), ("creep_x", "1"), ("creep_y", "1"), ("spin", "1/m"), ("y_contact", "m")]
WHEEL_TEXT = {"Fx": "force from the rail on the wheelset, track x", "Fy": "force, track y",
              "Fz": "force, track z", "Mx": "moment about the wheelset centre, track x",
              "My": "moment, track y", "Mz": "moment, track z",
              "Fn": "sum of the normal forces of the wheel's contact points",
              "creep_x": "longitudinal creepage of the main contact point",
              "creep_y": "lateral creepage of the main contact point",
              "spin": "spin creepage of the main contact point",
              "y_contact": "lateral track position (y) of the main contact point"}
# the wheelset's pose on its contact constraint, for the host's body kinematics
WHEELSET_REAL = [("geo.roll", "rad", "wheelset roll angle (normal_mode 0: from the contact "
                                     "geometry; 1: ws.roll)"),
                 ("geo.z", "m", "wheelset centre height from its centred position (normal_mode 0: "
                                "from the contact geometry; 1: ws.z)"),
                 ("geo.vroll", "rad/s", "roll rate: ws.vroll plus, in normal_mode 0, the "
                                        "constraint's d roll/d y ws.vy + d roll/d yaw ws.vyaw"),
                 ("geo.vz", "m/s", "vertical velocity: ws.vz plus, in normal_mode 0, the "
                                   "constraint's d z/d y ws.vy + d z/d yaw ws.vyaw")]
# Real outputs: left.* then right.*, then geo.*; Integer outputs: left.model, right.model, status
OUTPUTS = [(f"{side}.{name}", unit, f"{side} wheel: {WHEEL_TEXT[name]}")
           for side in ("left", "right") for name, unit in WHEEL_REAL] + WHEELSET_REAL
INTEGER_OUTPUTS = [("left.model", "model of the left main point: 1 hertz-fastsim, 2 kp, 3 exact"),
                   ("right.model", "model of the right main point"),
                   ("status", "0 ok, 1 not converged, 2 no contact, 3 bad input, 4 patch at grid "
                              "edge, 5 derailed (a wheel touches beyond its flange tip), 6 grid "
                              "too large (a fixed dx too fine for the 64 x 64 KP / exact grid)")]

# The range each input and parameter is valid in (inclusive; the kernel answers BAD_INPUT
# outside it, the wrapper logs which one): wide, physical, and safe from overflow.
LIMITS = {
    "ws.y": (-0.1, 0.1), "ws.yaw": (-0.2, 0.2), "ws.z": (-0.05, 0.05), "ws.roll": (-0.2, 0.2),
    "ws.vx": (1e-3, 1e3), "ws.vy": (-1e3, 1e3), "ws.vyaw": (-1e4, 1e4), "ws.vz": (-1e3, 1e3),
    "ws.vroll": (-1e4, 1e4), "ws.omega": (-1e4, 1e4), "load.left": (0.0, 1e8),
    "load.right": (0.0, 1e8),
    "mu": (1e-6, 10.0), "E": (1e6, 1e13), "nu": (0.0, 0.4999), "dx": (0.0, 0.05),
    "rolling_radius": (0.0, 5.0),           # and not within (0, ROLLING_RADIUS_MIN)
    "model": (0, 3), "gap": (0, 2), "normal_mode": (0, 1), "geometry": (0, 1),
}

#: the smallest rolling radius other than 0 (the one below would spin the axle past RATE_MAX)
ROLLING_RADIUS_MIN = 0.05

# Central-difference steps of the directional derivatives (fmi2GetDirectionalDerivative and
# evaluate(jacobian=True)): small against the inputs' working ranges, large against the
# solvers' tolerances (the exact solver converges to about 1e-9 of mu N), and, for ws.y and
# ws.yaw, well inside one cell of the geometry table (0.05 mm x 5 mrad: bilinear there). A
# direction dv moves the inputs by eps dv with eps = 1 / max_k(|dv_k| / step_k).
FD_STEP = {"ws.y": 1e-5, "ws.yaw": 1e-5, "ws.z": 1e-7, "ws.roll": 1e-5, "ws.vx": 1e-3,
           "ws.vy": 1e-4, "ws.vyaw": 1e-4, "ws.vz": 1e-4, "ws.vroll": 1e-4, "ws.omega": 1e-3,
           "load.left": 10.0, "load.right": 10.0}
#: the inputs whose Jacobian evaluate(jacobian=True) returns
JACOBIAN_INPUTS = ("ws.y", "ws.yaw", "ws.vy", "ws.vyaw", "load.left", "load.right")

N_IN = len(INPUTS)
N_PAR = len(REAL_PARAMETERS) + len(INTEGER_PARAMETERS)
N_OUT = len(OUTPUTS) + len(INTEGER_OUTPUTS)     # integer outputs stored as doubles at the end


def value_references():
    """({Real name: vr}, {Integer name: vr}): inputs, Real parameters, Real outputs in that
    order; Integer parameters, then Integer outputs (the C wrapper's numbering)."""
    reals = [n for n, *_ in INPUTS] + [n for n, *_ in REAL_PARAMETERS] + [n for n, *_ in OUTPUTS]
    ints = [n for n, *_ in INTEGER_PARAMETERS] + [n for n, _ in INTEGER_OUTPUTS]
    return {n: k for k, n in enumerate(reals)}, {n: k for k, n in enumerate(ints)}


def limit_vectors():
    """(lo[N_IN], hi[N_IN], lo[N_PAR], hi[N_PAR]) of :data:`LIMITS` in array order."""
    ins = [n for n, *_ in INPUTS]
    pars = [n for n, *_ in REAL_PARAMETERS] + [n for n, *_ in INTEGER_PARAMETERS]
    return ([float(LIMITS[n][0]) for n in ins], [float(LIMITS[n][1]) for n in ins],
            [float(LIMITS[n][0]) for n in pars], [float(LIMITS[n][1]) for n in pars])
