"""Time-domain scenarios: a whole simulation per strategy, against an always-exact run.

* ``tangent-run``: the S1002/UIC60 suspended wheelset of the dynamics tests (1250 kg,
  700 kg m^2, ky 1 MN/m, kyaw 5 MN m/rad, 160 kN axle load, mu 0.3) at 30 m/s on tangent
  track with ERRI-low irregularities (seed 1), started 2 mm off centre. Metric: the largest
  difference of the lateral displacement y from the exact run's, as a fraction of the exact
  run's largest |y| (``trajectory``).
* ``critical-speed``: the same wheelset ramped down from 80 to 30 m/s over the run from
  5 mm; the nonlinear critical speed where the limit cycle dies
  (wrdyn.dynamics.analysis.ramp_amplitude). Metric: its relative difference from the exact
  run's (``critical``).

Each run's cost is its wall time per simulated second, after an untimed 4 ms run of the same
model in the worker (numba's cache load on the first call). A strategy is applied to the model
with ``Model.with_contact(model, gap, dx, thresholds)``.
"""
import time
from functools import lru_cache

import numpy as np

from ..dynamics.equations import W_MODEL
from .strategies import Strategy

_WARM = set()


@lru_cache(maxsize=2)
def wheelset_model():
    """The suspended wheelset (``dyn.preset("wheelset")``) on S1002/UIC60, Hertz + FASTSIM on
    the geometry table, mu 0.3."""
    from .. import dynamics as dyn
    from ..geometry import Wheelset
    return dyn.preset("wheelset", wheelset=Wheelset("S1002", "UIC60"), contact="hertz-fastsim",
                      geometry="table", mu=0.3)


def model_for(strategy):
    dx = 0.0 if strategy.dx_mm is None else strategy.dx_mm * 1e-3
    return wheelset_model().with_contact(strategy.model, gap=strategy.gap, dx=dx,
                                 thresholds=strategy.thresholds)


def run_case(payload):
    """Task: {"case": {"kind": "run", "run": "tangent-run" | "critical-speed", "t_end": s,
    "strategy": Strategy fields}} -> {"t", "y" (arrays), "critical" (m/s or None),
    "cost_s_per_s"}."""
    from .. import dynamics as dyn
    from ..dynamics.analysis import ramp_amplitude
    case = payload["case"]
    m = model_for(Strategy(**case["strategy"]))
    t_end = case["t_end"]
    warm = (m.assembly.wheelsets[0][W_MODEL], m.dx, m.switch_thresholds)
    if warm not in _WARM:
        dyn.simulate(m, speed=30.0, t_end=4e-3)
        _WARM.add(warm)
    t0 = time.perf_counter()
    if case["run"] == "tangent-run":
        irr = dyn.Irregularity.generate("erri-low", length=30.0 * t_end + 100.0, seed=1)
        r = dyn.simulate(m, speed=30.0, t_end=t_end, initial={"y": 2e-3},
                         track=dyn.Track(irregularity=irr), dt_out=2e-3)
        crit = None
    else:
        v0, v1 = case["v_start"], case["v_end"]
        r = dyn.simulate(m, speed=(v0, v1), t_end=t_end, initial={"y": 5e-3}, dt_out=2e-3)
        _, _, crit = ramp_amplitude(r, "y", v0, v1, t_end)
    wall = time.perf_counter() - t0
    return {"t": np.asarray(r.t), "y": np.asarray(r["y"]), "critical": crit,
            "cost_s_per_s": wall / t_end}
