"""Soak of FMU states (issue 27): 1e5 cycles of fmi2Instantiate, four fmi2GetFMUstate that the
host never frees, and fmi2FreeInstance, in the C harness fmu/host/abuse.c (built without
sanitizers) on the default contact FMU. fmi2FreeInstance must free the states with the
instance: resident memory stays flat. Prints VmRSS after the first cycle, after 1e4 and at
the end, and the time per cycle.

Before the fix each state leaked (408 B; 1e5 x 4 states = 163 MB). Measured (2 shared cores):
1924 kB after the first cycle, 1932 kB after 1e4 and at the end; 5 ms of system time per
cycle (the image's pages), 10-25 min in all. The suite runs 500 cycles of 16 states
(tests/test_fmu_conformance.py) and LeakSanitizer's exact count.
Run: python benchmarks/soak_fmu_states.py [--cycles N] [--states K]
"""
import argparse
import tempfile
import time
from pathlib import Path

from wrdyn.fmu.build import build
from wrdyn.fmu.hosts import compile_abuse_host, extract, soak_states


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cycles", type=int, default=100_000)
    p.add_argument("--states", type=int, default=4)
    a = p.parse_args(argv)
    d = Path(tempfile.mkdtemp())
    fmu, _ = build(d)
    so, _, guid = extract(fmu, d / "x")
    exe = compile_abuse_host(d / "abuse", 5, 26, sanitize=False)
    t0 = time.perf_counter()
    r1, r10, r_end = soak_states(exe, so, so.parents[2] / "resources", guid, a.cycles, a.states)
    dt = time.perf_counter() - t0
    print(f"{a.cycles} cycles x {a.states} states: VmRSS {r1} kB after the first, {r10} kB "
          f"after {a.cycles // 10}, {r_end} kB at the end ({r_end - r1:+d} kB); "
          f"{dt / a.cycles * 1e3:.2f} ms per cycle")
    return 0 if r_end - r1 < 1024 else 1


if __name__ == "__main__":
    raise SystemExit(main())
