"""The benchmark's scenarios: each a list of cases (small dicts, see wrdyn.bench.cases and
wrdyn.bench.timedomain), keyed so that a resumed run finds them again.

| name | cases | source |
|---|---|---|
| hertzian | the 3220-case Hertzian bank (quick: every 20th) | wrdyn.contact.bank |
| s1002-uic60 | right-wheel contact points, dy -8..+10 mm (1 mm; quick 3 mm), yaw -25, -10, 0, 10, 25 mrad (quick 0, 25), kinematic creepages at 30 m/s scaled 1 and 0.2 (quick 0.2) | built-in profiles, 1:40 |
| s1002cn-cn60 | the same on the seed paper's pair (back-to-back 1.353 m, r0 0.43 m) | built-in profiles |
| worn | the same on the measured pair Car7216_0001r.whl on avg_HR.BAN | ../shared/profiles |
| tangent-s1002-uic60, tangent-s1002cn-cn60 | the fast-tier issue's tangent distribution: dy -4..4 mm (0.5 mm), yaw -3..3 mrad (1.5 mrad), creepages at 30 m/s unscaled | built-in profiles |
| curve-s1002-uic60, curve-s1002cn-cn60 | its curve distribution with flange contact: dy 4..10 mm (0.5 mm), yaw 2..8 mrad (2 mrad) | built-in profiles |
| tangent-recorded | positions, velocities and wheel loads recorded every 0.1 s (quick 0.3 s) from a Hertz + FASTSIM run of the S1002/UIC60 wheelset at 30 m/s on tangent track with ERRI-low irregularities | wrdyn.dynamics |
| curve-recorded | the same from the Manchester bogie's leading wheelset entering a 300 m curve with 60 mm cant at 70 km/h and ERRI-low irregularities (flange contact on the outer, right wheel: dy 5-7 mm, yaw 7-9 mrad) | wrdyn.dynamics |
| tangent-run | one simulation per strategy (wrdyn.bench.timedomain), 0.5 s (quick 0.2 s) | wrdyn.dynamics |
| critical-speed | one speed ramp 80 -> 30 m/s over 4 s per strategy (not in quick) | wrdyn.dynamics |

Point cases: wheel load 80 kN shared by Hertz over the wheel's points, mu 0.3, E 206 GPa,
nu 0.28 (the fast-tier issue's tangent-track distribution). Positions where the right wheel
has no point with at least 1 N are left out.
"""
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import WrdynError, check_choice

PAIRS = {
    "s1002-uic60": dict(wheel="S1002", rail="UIC60", gauge=1.435, back_to_back=1.360,
                        nominal_radius=0.46, rail_inclination=1 / 40),
    "s1002cn-cn60": dict(wheel="S1002CN", rail="CN60", gauge=1.435, back_to_back=1.353,
                         nominal_radius=0.43, rail_inclination=1 / 40),
    "worn": dict(wheel="Car7216_0001r.whl", rail="avg_HR.BAN", gauge=1.435, back_to_back=1.360,
                 nominal_radius=0.46, rail_inclination=1 / 40),
}
POINT = dict(load=80e3, mu=0.3, E=206e9, nu=0.28, vx=30.0)
#: the fast-tier issue's distributions on the two standard pairs: tangent track (dy +-4 mm,
#: yaw +-3 mrad) and curves with flange contact (dy 4..10 mm, yaw 2..8 mrad); kinematic
#: creepages at 30 m/s, 80 kN, mu 0.3. Grids over the ranges, not random draws, so that a
#: resumed run finds the same cases.
DISTRIBUTIONS = {"tangent": (np.arange(-4.0, 4.01, 0.5), np.arange(-3.0, 3.01, 1.5)),
                 "curve": (np.arange(4.0, 10.01, 0.5), np.arange(2.0, 8.01, 2.0))}
DIST_PAIRS = {f"{d}-{p}": (d, p) for d in DISTRIBUTIONS for p in ("s1002-uic60", "s1002cn-cn60")}
NAMES = ("hertzian", "s1002-uic60", "s1002cn-cn60", "worn", *DIST_PAIRS, "tangent-recorded",
         "curve-recorded", "tangent-run", "critical-speed")
QUICK = NAMES[:-1]


def default_shared():
    """../shared/profiles beside the checkout (the project's test data), or $WRDYN_SHARED."""
    import os
    env = os.environ.get("WRDYN_SHARED")
    if env:
        return Path(env) / "profiles"
    return Path(__file__).resolve().parents[2].parent / "shared" / "profiles"


@dataclass
class Scenario:
    name: str
    kind: str               # "patch" | "point" | "run"
    cases: dict             # key -> case dict
    note: str = ""


def _keyed(name, cases):
    out = {}
    for i, c in enumerate(cases):
        d = hashlib.sha1(json.dumps(c, sort_keys=True, default=float).encode()).hexdigest()[:8]
        out[f"{name}/{i:05d}-{d}"] = c
    return out


def hertzian(quick):
    from ..contact.bank import MU, hertzian_bank
    bank = hertzian_bank()
    if quick:
        bank = bank[::20]
    cases = [dict(kind="patch", index=c.index, a_over_b=c.a_over_b, spin=c.spin,
                  direction_deg=c.direction_deg, magnitude=c.magnitude,
                  creepage=list(c.creepage), mu=MU, ref_cells=40) for c in bank]
    return Scenario("hertzian", "patch", _keyed("hertzian", cases),
                    "3220-case Hertzian bank" + (" (every 20th)" if quick else ""))


def _points(setup, positions, scales):
    """Point cases at positions [(dy, yaw, vy, yaw_rate, load)]: every right-wheel point with
    at least 1 N of the load."""
    from ..contact.wheel import normal_forces
    from ..material import Material
    from .cases import wheelset
    ws = wheelset(setup["wheel"], setup["rail"], setup["gauge"], setup["back_to_back"],
                  setup["nominal_radius"], setup["rail_inclination"])
    mat = Material(E=POINT["E"], nu=POINT["nu"])
    out = []
    for dy, yaw, vx, vy, yaw_rate, load in positions:
        cg = ws.contact_geometry(float(dy), float(yaw))
        fn = normal_forces(cg.right, load, mat) if cg.right else []
        for k, f in enumerate(fn):
            if f < 1.0:
                continue
            for sc in scales:
                out.append(dict(kind="point", setup=setup, dy=float(dy), yaw=float(yaw), point=k,
                                vx=float(vx), vy=float(vy), yaw_rate=float(yaw_rate),
                                load=float(load), creep_scale=sc, mu=POINT["mu"], E=POINT["E"],
                                nu=POINT["nu"]))
    return out


def position_bank(name, quick, shared):
    setup = dict(PAIRS[name])
    if name == "worn":
        for key in ("wheel", "rail"):
            p = Path(shared) / setup[key]
            if not p.is_file():
                return None, f"worn: {p} is absent (../shared/profiles not beside the checkout)"
            setup[key] = str(p)
    dys = np.arange(-8, 11, 3 if quick else 1) * 1e-3
    yaws = (0.0, 25e-3) if quick else (-25e-3, -10e-3, 0.0, 10e-3, 25e-3)
    pos = [(dy, yaw, POINT["vx"], 0.0, 0.0, POINT["load"]) for dy in dys for yaw in yaws]
    cases = _points(setup, pos, (0.2,) if quick else (1.0, 0.2))
    return Scenario(name, "point", _keyed(name, cases), f"{setup['wheel']} on {setup['rail']}"), None


def distribution_bank(name, quick):
    """Right-wheel points over the fast-tier issue's tangent or curve distribution (mm, mrad
    grids; quick: every other dy and the end yaws)."""
    dist, pair = DIST_PAIRS[name]
    dys, yaws = DISTRIBUTIONS[dist]
    if quick:
        dys, yaws = dys[::4], yaws[[0, -1]]
    pos = [(dy * 1e-3, yaw * 1e-3, POINT["vx"], 0.0, 0.0, POINT["load"]) for dy in dys
           for yaw in yaws]
    cases = _points(dict(PAIRS[pair]), pos, (1.0,))
    return Scenario(name, "point", _keyed(name, cases),
                    f"{dist} distribution on {pair}: dy {dys[0]:g}..{dys[-1]:g} mm, yaw "
                    f"{yaws[0]:g}..{yaws[-1]:g} mrad")


def recorded(name, quick):
    """Positions from a Hertz + FASTSIM simulation (see the module docstring)."""
    from .. import dynamics as dyn
    from ..dynamics.track import Irregularity, Track
    from .timedomain import wheelset_model
    step = 0.3 if quick else 0.1
    if name == "tangent-recorded":
        setup = PAIRS["s1002-uic60"]
        m = wheelset_model()
        v, t_end, p = 30.0, 3.0, ""
        track = Track(irregularity=Irregularity.generate("erri-low", length=200.0, seed=3))
        initial = {"y": 2e-3}
    else:
        setup = PAIRS["s1002-uic60"]
        m = dyn.preset("manchester-bogie", contact="hertz-fastsim")
        v, t_end, p = 70 / 3.6, 4.0, "ws1."
        track = Track(radius=300.0, cant=0.06, lead=5.0, transition=30.0,
                      irregularity=Irregularity.generate("erri-low", length=200.0, seed=4))
        initial = None
    r = dyn.simulate(m, speed=v, t_end=t_end, track=track, initial=initial, dt_out=0.01)
    t = np.asarray(r.t)
    pick = np.arange(0.5, t_end + 1e-9, step)
    idx = np.searchsorted(t, pick - 1e-9)
    idx = idx[idx < t.size]
    curv = track.design(np.asarray(r["s"])[idx])[0]
    pos = [(r[p + "dy_rail"][i], r[p + "yaw_rail"][i], v, r[p + "vy"][i],
            r[p + "vyaw"][i] - v * k, r[p + "right.Fz"][i]) for i, k in zip(idx, curv)]
    pos = [q for q in pos if q[5] > 1.0]
    cases = _points(setup, pos, (1.0,))
    return Scenario(name, "point", _keyed(name, cases),
                    f"{len(pos)} recorded positions of {p or 'the wheelset'}")


def is_reference_run(strategy):
    """True when a run scenario's strategy is the always-exact reference run itself (not run
    twice)."""
    return strategy.model == "exact" and strategy.gap == "asymmetric" and strategy.dx_mm is None


def runs(name, quick, strategies):
    """One case per strategy, and the always-exact reference (key .../ref)."""
    from dataclasses import asdict
    from .strategies import Strategy
    if name == "tangent-run":
        case = dict(kind="run", run=name, t_end=0.2 if quick else 0.5)
    else:
        case = dict(kind="run", run=name, t_end=4.0, v_start=80.0, v_end=30.0)
    out = {f"{name}/ref": dict(case, strategy=asdict(Strategy("reference", "exact")))}
    for s in strategies:
        if not is_reference_run(s):
            out[f"{name}/{s.key}"] = dict(case, strategy=asdict(s))
    return Scenario(name, "run", out, f"one run per strategy, {case['t_end']} s")


def build(names=None, quick=False, strategies=(), shared=None, progress=None):
    """[(Scenario or None, note)] for the scenario names (default: all; quick: all but
    critical-speed). A scenario whose data is absent comes back as (None, reason)."""
    names = list(names or (QUICK if quick else NAMES))
    for n in names:
        check_choice("scenario", n, NAMES)
    shared = default_shared() if shared is None else Path(shared)
    out = []
    for n in names:
        if progress:
            progress(n)
        if n == "hertzian":
            out.append((hertzian(quick), None))
        elif n in PAIRS:
            out.append(position_bank(n, quick, shared))
        elif n in DIST_PAIRS:
            out.append((distribution_bank(n, quick), None))
        elif n.endswith("-recorded"):
            out.append((recorded(n, quick), None))
        else:
            out.append((runs(n, quick, strategies), None))
    if not any(s for s, _ in out):
        raise WrdynError("no scenario could be built: " + "; ".join(w for _, w in out if w))
    return out
