"""``wrdyn paper``: rerun the seed paper's study, write figures, summary.json and report.md."""
import json
import time
from pathlib import Path

import numpy as np
from . import cases as C


JOB = "paper"


def _solve(args):
    case, dx = args
    return C.solve_case(case, dx)


def _key(case, dx):
    return json.dumps([case, dx], sort_keys=True, default=float)


def compute(reduced=False, workers=None, dx=None, progress=True, store=None, scheduler=None):
    """Solve every case on the benchmark engine (wrdyn.bench.Engine: a Dask LocalCluster with
    ``workers`` processes, default one per core; 0 = in this process; ``scheduler`` a running
    cluster). With a ``store`` (wrdyn.bench.Store) every finished case is kept there and only
    the cases it lacks are computed. Returns the results in case order."""
    from ..bench import Store, run_all
    todo = [(c, dx) for c in C.case_list(reduced)]
    # the expensive cases first, so that the workers end evenly
    todo.sort(key=lambda a: a[0]["kind"] not in ("tangential", "curve_xi", "curve_phi"))
    tasks = {_key(*a): a for a in todo}
    if store is not None:
        return run_all(JOB, _solve, tasks, store, workers, scheduler, progress, "paper cases")
    with Store(":memory:") as own:
        return run_all(JOB, _solve, tasks, own, workers, scheduler, progress, "paper cases")


def _normal_row(r):
    return {"dy_mm": r["dy_mm"], "gap": r["gap"], "yaw_mrad": r["yaw_mrad"],
            "area_mm2": r["area"] * 1e6, "pmax_mpa": r["pmax"] / 1e6,
            "length_mm": r["length"] * 1e3, "width_mm": r["width"] * 1e3,
            "pressure_peaks": r["pressure_peaks"], "penetration_um": r["penetration"] * 1e6,
            "Fn_n": r["Fn"]}


def summary(results):
    """summary.json's content (conclusions judged from the numbers)."""
    from .conclusions import conclusions
    normal = [_normal_row(r) for r in results if r["kind"] in ("normal", "load")]
    tang = []
    for r in results:
        if r["kind"] in ("tangential", "curve_xi", "curve_phi"):
            row = {"case": r["kind"], "dy_mm": r["dy_mm"], "gap": r["gap"],
                   "yaw_mrad": r["yaw_mrad"], "creepage": list(r["creepage_used"]),
                   "Fx_n": r["Fx"], "Fy_n": r["Fy"], "Mz_nm": r["Mz"], "Fn_n": r["Fn"],
                   "area_mm2": r["area"] * 1e6}
            if r["kind"] == "tangential":
                row["stick_share"] = r["stick_share"]
                row["slip_mean_y0"] = float(np.mean(r["slip_line"][r["slip_line"] > 0])) \
                    if (r["slip_line"] > 0).any() else 0.0
            tang.append(row)
    wear = [{"dy_mm": r["dy_mm"], "gap": r["gap"], "yaw_mrad": r["yaw_mrad"],
             "max_depth_m": r["wear_max"], "total_depth_m": float(np.sum(r["wear_depth"]))}
            for r in results if r["kind"] == "tangential" and r["yaw_mrad"] in C.WEAR_YAWS]
    return {"setup": dict(C.SETUP, E_pa=206e9, nu=0.28, mu=C.MU, load_n=C.LOAD,
                          speed_m_s=C.SPEED, solver="exact (Kalker)"),
            "normal": normal, "tangential": tang, "wear": wear,
            "conclusions": conclusions(results)}


def paper(out, reduced=False, workers=None, dx=None, progress=True, resume=False,
          overwrite=True, scheduler=None):
    """Run the study into directory `out`; returns (summary dict, run time [s]).

    dx [m]: element size of the exact solver; default the paper's 0.2 mm, and for the reduced
    run the coarse grid sized from each patch (28 cells per side). Every finished case goes to
    ``out/store.sqlite``; resume: compute only the cases it lacks (an interrupted run goes on);
    otherwise its paper cases are discarded first (overwrite=False: refuse instead)."""
    if dx is None and not reduced:
        dx = C.PAPER_DX
    from ..bench import Store
    from .figures import all_figures
    from .report import write_report
    t0 = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with Store(out / "store.sqlite") as store:
        if not resume and store.count(JOB):
            if not overwrite:
                from ..errors import WrdynError
                raise WrdynError(f"{out / 'store.sqlite'} holds a previous run: resume it or overwrite it")
            store.clear(JOB)
        results = compute(reduced, workers, dx, progress, store, scheduler)
    s = summary(results)
    figs = all_figures(results, out)
    elapsed = time.perf_counter() - t0
    s["run_time_s"] = elapsed
    s["reduced"] = bool(reduced)
    with open(out / "summary.json", "w") as fh:
        json.dump(s, fh, indent=1, default=float)
    write_report(s, figs, out / "report.md")
    return s, elapsed
