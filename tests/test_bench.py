"""wrdyn bench switch on a real Dask LocalCluster: identical numbers in and out of the cluster,
a killed run resumed to the same table without duplicates, failing cases recorded, the
reference checks that a wrong benchmark would fail."""
import json
import math
import os
import signal
import sqlite3
import subprocess
import sys
import time

import numpy as np
import pytest

import wrdyn
from wrdyn.bench import Engine, Store, Strategy, bench_switch, load_toml
from wrdyn.bench.strategies import select

QUIET = dict(progress=False, echo=lambda *a: None)
FORCE_KEYS = ("Fn", "Fx", "Fy", "Mz", "area", "pmax", "wear", "model", "status")


def _forces(out):
    """{case key: {strategy: (forces...)}} without the costs (timings differ run to run)."""
    with Store(out / "store.sqlite") as s:
        return {k: {st: (tuple(m[f] for f in FORCE_KEYS) if "error" not in m else m["error"])
                    for st, m in v.items()} for k, v in s.results("switch").items()}


def _errors_only(stats):
    return {n: {sc: {k: v for k, v in s.items() if "cost" not in k}
                for sc, s in per.items()} for n, per in stats.items()}


@pytest.fixture(scope="module")
def cluster_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench_cluster")
    s = bench_switch(out, scenarios=["hertzian", "s1002-uic60"], quick=True, limit=8,
                     workers=2, **QUIET)
    return out, s


def test_cluster_summary_and_figures(cluster_run):
    out, s = cluster_run
    assert s["engine"] == "dask" and s["scheduler"].startswith("tcp://127.0.0.1")
    assert s["workers"] == 2
    assert s["cases_total"] == 16 and s["cases_computed_this_run"] == 16
    assert set(s["strategies"]) == {"hertz-fastsim", "kp", "exact", "auto"}
    for name, per in s["strategies"].items():
        assert set(per) == ({"s1002-uic60"} if name == "auto" else {"hertzian", "s1002-uic60"})
        for st in per.values():
            assert {"p50", "p95", "max", "mean_cost_us"} <= set(st)
            assert 0 <= st["p50"] <= st["p95"] <= st["max"] and st["mean_cost_us"] > 0
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["cases_total"] == 16
    for png in ("pareto.png", "errors_hertzian.png", "errors_s1002-uic60.png"):
        assert (out / png).stat().st_size > 15_000, png


def test_reference_checks(cluster_run):
    """The exact solver on its automatic grid against the refined one: mesh convergence within
    the 2 % rule; the cheap models cost a small fraction of it; FASTSIM is not exact (a bench
    that compared a model with itself would give 0)."""
    _, s = cluster_run
    ex = s["strategies"]["exact"]
    assert ex["hertzian"]["max"] < 2.0 and ex["s1002-uic60"]["max"] < 2.0
    hf = s["strategies"]["hertz-fastsim"]["hertzian"]
    # Hertz + FASTSIM against the refined exact solver on the 8 quick Hertzian cases: median
    # 0.45 % of mu N (measured from the full bank's store; 0.63 % with the former FASTSIM,
    # now fastsim-l-slip); within the factor-2 band around 0.63
    assert 0.32 < hf["p50"] < 1.3
    # an ordering only (about 0.03 measured alone, 0.19 once on a loaded machine): the cost
    # targets are measured in benchmarks/bench_switch_targets.py, not in timed tests
    assert hf["mean_cost_us"] < 0.5 * ex["hertzian"]["mean_cost_us"]
    assert s["strategies"]["auto"]["s1002-uic60"]["cost_vs_exact"] <= 1.5


def test_in_process_gives_identical_numbers(cluster_run, tmp_path):
    out, s = cluster_run
    s0 = bench_switch(tmp_path, scenarios=["hertzian", "s1002-uic60"], quick=True, limit=8,
                      workers=0, **QUIET)
    assert s0["engine"] == "in-process"
    assert _forces(tmp_path) == _forces(out)
    assert _errors_only(s0["strategies"]) == _errors_only(s["strategies"])


def test_resume_computes_only_missing_and_adds_strategies(cluster_run, tmp_path):
    out, _ = cluster_run
    with pytest.raises(wrdyn.WrdynError, match="--resume"):
        bench_switch(out, scenarios=["hertzian"], quick=True, limit=8, workers=0, **QUIET)
    s = bench_switch(out, scenarios=["hertzian", "s1002-uic60"], quick=True, limit=8,
                     workers=0, resume=True, **QUIET)
    assert s["cases_computed_this_run"] == 0 and s["cases_total"] == 16
    # a new strategy on a resumed store: only it is computed, the reference is kept
    s = bench_switch(out, scenarios=["s1002-uic60"], quick=True, limit=8, workers=0, resume=True,
                     thresholds="0.0,0.0,0.0,0.0", **QUIET)
    assert s["cases_computed_this_run"] == 8
    user, ex = s["strategies"]["auto-user"]["s1002-uic60"], s["strategies"]["exact"]["s1002-uic60"]
    assert user["models"] == {"exact": 8}          # every measure >= t2 + w2 = 0: exact
    # auto's exact tier is the second order on the fitted 16-cell grid, not the "exact"
    # strategy's 28-cell CONTACT discretisation (issue 23): both within the accuracy rule
    assert user["p95"] < 2.0 and ex["p95"] < 2.0 and user["p95"] != ex["p95"]


def _wrdyn(*args):
    return [sys.executable, "-m", "wrdyn.cli", *args]


def test_killed_run_resumes_to_the_same_table(tmp_path):
    out = tmp_path / "killed"
    args = ["bench", "switch", "--out", str(out), "--quick", "--scenarios", "hertzian",
            "--limit", "60", "--strategies", "hertz-fastsim,exact", "--workers", "2"]
    proc = subprocess.Popen(_wrdyn(*args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    db = out / "store.sqlite"
    t0 = time.time()
    n = 0
    while time.time() - t0 < 240 and proc.poll() is None:
        time.sleep(0.2)
        if db.exists():
            try:
                with sqlite3.connect(db, timeout=5) as c:
                    n = c.execute("SELECT COUNT(*) FROM results").fetchone()[0]
            except sqlite3.OperationalError:
                continue
            if n >= 15:
                break
    assert proc.poll() is None, "the run ended before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)              # the client, the scheduler and the workers
    proc.wait()
    with Store(db) as s:
        kept = s.count("switch")
    assert 15 <= kept < 60
    res = subprocess.run(_wrdyn(*args, "--resume"), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    s1 = json.loads((out / "summary.json").read_text())
    assert s1["cases_total"] == 60 and s1["cases_computed_this_run"] == 60 - kept
    with sqlite3.connect(db) as c:
        rows = c.execute("SELECT job, key, COUNT(*) FROM results GROUP BY job, key").fetchall()
    assert len(rows) == 60 and all(r[2] == 1 for r in rows)
    ref = tmp_path / "uninterrupted"
    s2 = bench_switch(ref, strategies=["hertz-fastsim", "exact"], scenarios=["hertzian"],
                      quick=True, limit=60, workers=0, **QUIET)
    assert _errors_only(s1["strategies"]) == _errors_only(s2["strategies"])
    assert _forces(out) == _forces(ref)


def test_failing_cases_are_recorded_and_the_run_goes_on(tmp_path):
    # a whole task that raises, on the cluster
    with Store(tmp_path / "s.sqlite") as st, Engine(workers=2) as eng:
        n = eng.run("sqrt", math.sqrt, {str(i): float(i - 2) for i in range(6)}, st, progress=False)
        assert n == 6
        assert sorted(st.results("sqrt")) == ["2", "3", "4", "5"]
        errs = st.errors("sqrt")
        assert set(errs) == {"0", "1"} and all("math domain error" in e for e in errs.values())
        assert eng.run("sqrt", math.sqrt, {str(i): float(i - 2) for i in range(6)}, st,
                       progress=False) == 0
    # a strategy that fails on real cases (its grid exceeds the solver's limit)
    toml = tmp_path / "s.toml"
    toml.write_text('[[strategy]]\nname = "too-fine"\nmodel = "exact"\ndx_mm = 0.01\n')
    s = bench_switch(tmp_path / "b", strategies=["hertz-fastsim"], strategy_file=toml,
                     scenarios=["s1002-uic60"], quick=True, limit=3, workers=0, **QUIET)
    assert "too-fine" not in s["strategies"] or s["strategies"]["too-fine"] == {}
    assert s["strategies"]["hertz-fastsim"]["s1002-uic60"]["cases"] == 3
    with Store(tmp_path / "b" / "store.sqlite") as st:
        vals = st.results("switch").values()
    fine = Strategy("too-fine", "exact", dx_mm=0.01).key
    assert all("exceeds" in v[fine]["error"] for v in vals)


def test_strategy_definitions(tmp_path):
    toml = tmp_path / "s.toml"
    toml.write_text('[[strategy]]\nname = "a"\nmodel = "auto"\nthresholds = [0.03, 0.005, 0.2, 0.02]\n'
                    '[[strategy]]\nname = "b"\nmodel = "exact"\ndx_mm = 0.8\n')
    a, b = load_toml(toml)
    assert a.thresholds == (0.03, 0.005, 0.2, 0.02) and b.dx_mm == 0.8 and a.key != b.key
    assert Strategy("a", "auto", (0.03, 0.005, 0.2, 0.02)).key == a.key
    assert Strategy("a", "auto", (0.03, 0.005, 0.21, 0.02)).key != a.key
    bad = {"model = \"fastsim2\"": "model", "thresholds = [0.1, 0.5, 0.2, 0.0]": "thresholds",
           "colour = 1": "unknown keys", "cells = 4": "cells"}
    for line, word in bad.items():
        toml.write_text(f'[[strategy]]\nname = "x"\nmodel = "auto"\n{line}\n'.replace(
            'model = "auto"\nmodel', 'model'))
        with pytest.raises(wrdyn.WrdynError, match=word):
            load_toml(toml)
    with pytest.raises(wrdyn.WrdynError, match="twice"):
        select(["kp"], toml=None, thresholds=None) + select(["kp", "kp"])
    with pytest.raises(wrdyn.WrdynError, match="strategy"):
        select(["fastest"])
    with pytest.raises(wrdyn.WrdynError, match="scenario"):
        bench_switch(tmp_path / "x", scenarios=["moon"], workers=0, **QUIET)


def test_time_domain_scenario_in_process(tmp_path):
    """A whole simulation per strategy against the always-exact run (short). The stored
    trajectories are checked against direct runs of wrdyn.dynamics.simulate (their first 40
    ms, on the same irregularity), and the deviation is computed here from them, not taken
    from the bench's report."""
    from wrdyn import dynamics as dyn
    from wrdyn.bench.timedomain import wheelset_model
    s = bench_switch(tmp_path, strategies=["hertz-fastsim", "exact"], scenarios=["tangent-run"],
                     quick=True, workers=0, **QUIET)
    ex = s["strategies"]["exact"]["tangent-run"]
    hf = s["strategies"]["hertz-fastsim"]["tangent-run"]
    with Store(tmp_path / "store.sqlite") as st:
        runs = st.results("switch")
    ref = runs["tangent-run/ref"]
    fast = next(v for k, v in runs.items() if k.startswith("tangent-run/hertz-fastsim@"))
    irr = dyn.Irregularity.generate("erri-low", length=30.0 * 0.2 + 100.0, seed=1)
    for run, model in ((ref, "exact"), (fast, "hertz-fastsim")):
        r = dyn.simulate(wheelset_model().with_contact(model, gap="asymmetric", dx=0.0),
                         speed=30.0, t_end=0.04, initial={"y": 2e-3},
                         track=dyn.Track(irregularity=irr), dt_out=2e-3)
        n = len(r.t) - 1                         # the last record is the truncated step's
        assert n > 10 and np.allclose(run["t"][:n], r.t[:n], rtol=0, atol=1e-12)
        assert np.allclose(run["y"][:n], r["y"][:n], rtol=1e-9, atol=1e-15), model
    assert ref["t"][-1] == pytest.approx(0.2) and np.ptp(ref["y"]) > 1e-4   # it moved
    dev = np.max(np.abs(np.interp(ref["t"], fast["t"], fast["y"]) - ref["y"])) / np.max(
        np.abs(ref["y"]))
    assert hf["trajectory_deviation"] == pytest.approx(dev, rel=1e-12)
    # Hertz + FASTSIM against the exact solver over 0.2 s: 0.14 of the lateral amplitude
    # (measured); within a factor 2 of it
    assert 0.07 < dev < 0.28
    assert hf["wall_s_per_simulated_s"] < ex["wall_s_per_simulated_s"]


def test_existing_scheduler(tmp_path):
    """--scheduler: the cases go to a cluster that was running before the command."""
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as c:
        s = bench_switch(tmp_path, strategies=["hertz-fastsim"], scenarios=["s1002-uic60"],
                         quick=True, limit=3, scheduler=c.scheduler_address, **QUIET)
        assert s["engine"] == "dask" and s["scheduler"] == c.scheduler_address
        assert s["workers"] == 2 and s["cases_computed_this_run"] == 3
        assert len(c.scheduler_info["workers"]) == 2            # still running: not ours to close


def test_calibration_rule_on_synthetic_tiers():
    """The switch's calibration rule: t1 below where the Hertz tier stops being within 2 % on
    97 % of cases; a KP band only where KP is; otherwise t2 = t1."""
    from wrdyn.bench import calibration as cal
    ne = np.linspace(0.0, 1.0, 201)
    rows = [{"nonellipticity": v, "err_hertz": 0.5 if v < 0.3 else 5.0,
             "err_kp": 0.5 if v < 0.6 else 5.0} for v in ne]
    t1, w1, t2, w2 = cal.choose(rows)
    assert t1 == pytest.approx(0.9 * 0.3, abs=0.02) and w1 == pytest.approx(0.15 * t1)
    assert t2 == pytest.approx(0.9 * 0.6, abs=0.02)
    for r in rows:
        r["err_kp"] = 5.0
    t1b, _, t2b, _ = cal.choose(rows)
    assert t1b == pytest.approx(t1) and t2b == t1b
    assert list(cal.tier_of(np.array([0.1, 0.5]), (t1, w1, t2, w2))) == ["hertz", "kp"]
