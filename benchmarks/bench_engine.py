"""Benchmark: the Dask engine behind `wrdyn bench switch`, `wrdyn paper` and the calibration.

1. Scaling: the same cases (quick Hertzian bank and quick S1002/UIC60 points, strategies
   hertz-fastsim, kp, exact, auto), solved on a LocalCluster of 1 and of 2 workers, each into
   a fresh store. Wall time of the cases; the cluster's start-up time is given apart.
2. Per-task overhead: 400 trivial tasks (float negation) on 2 workers. Each task costs its
   round trip through the scheduler plus its own SQLite commit. This is compared with the
   median case cost (task wall time on its worker, from the store).

The figures are medians of --repeat runs (default 1; the machine is shared).
Run: python benchmarks/bench_engine.py [--repeat 3]
"""
import argparse
import operator
import statistics
import tempfile
import time
from pathlib import Path

from wrdyn.bench import Engine, Store
from wrdyn.bench.scenarios import build
from wrdyn.bench.strategies import select
from wrdyn.bench.switch import JOB, _tasks, task


def cases():
    strats = select()
    scen = [s for s, _ in build(["hertzian", "s1002-uic60"], quick=True, strategies=strats)]
    tasks, _ = _tasks(scen, strats, {})
    return tasks


def timed_run(workers, tasks):
    with tempfile.TemporaryDirectory() as d, Store(Path(d) / "s.sqlite") as st:
        t0 = time.perf_counter()
        with Engine(workers) as eng:
            t1 = time.perf_counter()
            eng.run(JOB, task, tasks, st, progress=False)
            t2 = time.perf_counter()
        secs = list(st.seconds(JOB).values())
    return t1 - t0, t2 - t1, statistics.median(secs), sum(secs)


def overhead(n=400):
    with tempfile.TemporaryDirectory() as d, Store(Path(d) / "s.sqlite") as st, Engine(2) as eng:
        eng.run("warm", operator.neg, {str(i): float(i) for i in range(20)}, st, progress=False)
        t0 = time.perf_counter()
        eng.run("neg", operator.neg, {str(i): float(i) for i in range(n)}, st, progress=False)
        return (time.perf_counter() - t0) / n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    tasks = cases()
    print(f"{len(tasks)} cases (quick hertzian + quick s1002-uic60, 4 strategies each)")
    rows = {}
    for w in (1, 2):
        runs = [timed_run(w, tasks) for _ in range(a.repeat)]
        rows[w] = [statistics.median(r[i] for r in runs) for i in range(4)]
    print(f"{'workers':>7s} {'start s':>8s} {'cases s':>8s} {'cases/s':>8s} {'speedup':>8s} "
          f"{'median case ms':>15s} {'sum of cases s':>15s}")
    for w, (start, wall, med, tot) in rows.items():
        print(f"{w:7d} {start:8.2f} {wall:8.2f} {len(tasks) / wall:8.2f} "
              f"{rows[1][1] / wall:8.2f} {med * 1e3:15.1f} {tot:15.1f}")
    ov = statistics.median(overhead() for _ in range(a.repeat))
    med = rows[2][2]
    print(f"per-task overhead (round trip + store commit, 2 workers): {ov * 1e3:.2f} ms "
          f"= {ov / med * 100:.1f} % of the median case ({med * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
