"""Per-step cost of the FMU: in a plain C host (dlopen) and in fmpy, for each model and for
the geometry table (parameter geometry = 1, the default) and the online solve (0), against
the same kernel called in-process from compiled code (wrdyn.fmu's block_step in an njit loop).

Positions: ws.y on 101 values in +-4 mm (ws.yaw = ws.y / 2), changed every step; the "cached"
row keeps the inputs (the wrapper returns its outputs without a kernel call: what an FMI call
costs by itself). Medians of 3 runs. Targets: <= 1 us wrapper overhead beyond the kernel
(issue 7); with the table, C host, inputs changing every step: Hertz + FASTSIM <= 20 us, KP
<= 100 us, auto <= 200 us (issue 14).
Run: python benchmarks/bench_fmu.py
"""
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from wrdyn.fmu import default_vectors, model
from wrdyn.fmu import variables as V
from wrdyn.fmu.build import build
from wrdyn.fmu.hosts import compile_c_host, extract, run_c_host

STEPS = {0: 400, 1: 4000, 2: 1000, 3: 100}
TARGET_US = {0: 200.0, 1: 20.0, 2: 100.0}
NAMES = {0: "auto", 1: "hertz-fastsim", 2: "kp", 3: "exact"}


def kernel_loop(step):
    @njit
    def loop(inp, par, out, mem, n):
        for k in range(n):
            y = -4e-3 + 8e-5 * (k % 101)
            inp[0] = y
            inp[1] = 0.5 * y
            step(inp, par, out, mem)
    return loop


def main():
    d = Path(tempfile.mkdtemp())
    fmu, facts = build(d)
    so, res, guid = extract(fmu, d / "x")
    exe = compile_c_host(d / "c_host")
    block, _, _, step = model()
    loop = kernel_loop(step)
    inp, par = default_vectors()
    out = np.zeros(V.N_OUT)
    mem = block.copy()
    loop(inp, par, out, mem, 2)
    print(f"{'model':14s} {'geometry':8s} {'kernel in-process':>18s} {'C host':>10s} "
          f"{'C - kernel':>11s} {'fmpy':>10s} {'target':>8s}   [us per step, medians of 3]")
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    g_par = len(V.REAL_PARAMETERS) + [v[0] for v in V.INTEGER_PARAMETERS].index("geometry")
    for m, n in STEPS.items():
        for geo in (1, 0):
            par[len(V.REAL_PARAMETERS)] = m
            par[g_par] = geo
            nn = n if geo == 1 else max(n // 10, 50)
            tk = []
            for _ in range(3):
                t0 = time.perf_counter()
                loop(inp, par, out, mem, nn)
                tk.append((time.perf_counter() - t0) / nn)
            tc = [run_c_host(exe, so, res, guid, nn, m, 1, geo)[1] * 1e-9 for _ in range(3)]
            s = FMU2Slave(guid=md.guid, unzipDirectory=str(d / "x"),
                          modelIdentifier="wrdyn_contact", instanceName="bench")
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.setInteger([vr["model"], vr["geometry"]], [m, geo])
            s.exitInitializationMode()
            outs = [vr[name] for name, *_ in V.OUTPUTS]
            tf = []
            t_comm = 0      # communication points run on across the repetitions
            for _ in range(3):
                t0 = time.perf_counter()
                for k in range(nn):
                    y = -4e-3 + 8e-5 * (k % 101)
                    s.setReal([vr["ws.y"], vr["ws.yaw"]], [y, 0.5 * y])
                    s.doStep(t_comm * 1e-3, 1e-3)
                    t_comm += 1
                    s.getReal(outs)
                tf.append((time.perf_counter() - t0) / nn)
            s.terminate()
            s.freeInstance()
            k_, c_, f_ = np.median(tk), np.median(tc), np.median(tf)
            tgt = TARGET_US.get(m) if geo == 1 else None
            verdict = "-" if tgt is None else (f"{tgt:.0f} " + ("met" if c_ * 1e6 <= tgt else "NOT met"))
            print(f"{NAMES[m]:14s} {'table' if geo else 'online':8s} {k_*1e6:18.1f} {c_*1e6:10.1f} "
                  f"{(c_ - k_)*1e6:11.2f} {f_*1e6:10.1f} {verdict:>12s}")
    cached = [run_c_host(exe, so, res, guid, 1_000_000, 1, 10_000_000)[1] for _ in range(3)]
    print(f"{'cached (no kernel call)':27s} C host {np.median(cached):.1f} ns per doStep + getReal "
          f"(target overhead <= 1 us: {'met' if np.median(cached) <= 1000 else 'NOT met'})")
    _, ns, (r0, r1) = run_c_host(exe, so, res, guid, 1_000_000, 1, 1, 1, rss=True)
    print(f"soak: 1e6 steps, Hertz + FASTSIM on the table, inputs changed every step: "
          f"{ns / 1e3:.1f} us per step, resident memory {r0 / 1e3:.1f} MB after the first step, "
          f"{r1 / 1e3:.1f} MB at the end ({r1 - r0:+d} kB)")
    print(f"binary {facts['binary_bytes'] / 1e3:.0f} kB, memory block {facts['memory_block_bytes'] / 1e6:.1f} MB "
          f"per instance; win64: {facts['win64']}")


if __name__ == "__main__":
    main()
