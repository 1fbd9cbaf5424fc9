"""``wrdyn paper``: rerun the seed paper's study, write figures, summary.json and report.md."""
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from tqdm import tqdm

from . import cases as C


def _init_worker():
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")


def _solve(args):
    case, dx = args
    return C.solve_case(case, dx)


def compute(reduced=False, workers=2, dx=None, progress=True):
    """Solve every case (spread over `workers` processes; 0 or 1 = in this process)."""
    todo = [(c, dx) for c in C.case_list(reduced)]
    # the expensive cases first, so that the pool ends evenly
    todo.sort(key=lambda a: a[0]["kind"] not in ("tangential", "curve_xi", "curve_phi"))
    bar = tqdm(total=len(todo), desc="paper cases", disable=not progress)
    out = []
    if workers and workers > 1:
        with ProcessPoolExecutor(workers, initializer=_init_worker) as pool:
            for r in pool.map(_solve, todo, chunksize=1):
                out.append(r)
                bar.update(1)
    else:
        for a in todo:
            out.append(_solve(a))
            bar.update(1)
    bar.close()
    return out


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


def paper(out, reduced=False, workers=2, dx=None, progress=True):
    """Run the study into directory `out`; returns (summary dict, run time [s]).

    dx [m]: element size of the exact solver; default the paper's 0.2 mm, and for the reduced
    run the coarse grid sized from each patch (28 cells per side)."""
    if dx is None and not reduced:
        dx = C.PAPER_DX
    from .figures import all_figures
    from .report import write_report
    t0 = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    results = compute(reduced, workers, dx, progress)
    s = summary(results)
    figs = all_figures(results, out)
    elapsed = time.perf_counter() - t0
    s["run_time_s"] = elapsed
    s["reduced"] = bool(reduced)
    with open(out / "summary.json", "w") as fh:
        json.dump(s, fh, indent=1, default=float)
    write_report(s, figs, out / "report.md")
    return s, elapsed
