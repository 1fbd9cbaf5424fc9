"""Benchmark: Kalker's exact theory (issue 4 targets) against Tamaas and ContactMechanics.

Targets: normal 128 x 128 <= 0.3 s; steady rolling on a 20 x 20 Hertzian grid <= 3 ms.
Normal solves at 32^2, 64^2, 128^2 on the same Hertzian gap (S1002CN/CN60-like curvatures
A = 1.163, B = 0.659 1/m, 83.3 kN) and grid for wrdyn, Tamaas (periodic FFT; also run on a
domain doubled with zero padding of the gap's far field) and ContactMechanics (free boundary,
constrained conjugate gradients); accuracy against Hertz and time ratio to wrdyn. Then the
FFT/direct crossover of the influence product and steady rolling at 20^2 and 40^2.
Peers need the ``bench`` extra: pip install -e ".[bench]". Medians of repeated runs.

Run: python benchmarks/bench_exact.py
"""
import time
import warnings

import numpy as np

import wrdyn
from wrdyn.contact import hertz, solve_patch
from wrdyn.contact.exact import convolution

MAT = wrdyn.Material(E=206e9, nu=0.28)
A, B, N = 1.163, 0.659, 83.3e3
H = hertz(A, B, N, MAT)


def grid(n, margin=1.25):
    dx, dy = 2 * H.a * margin / n, 2 * H.b * margin / n
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = (np.arange(n) - (n - 1) / 2) * dy
    X, Y = np.meshgrid(x, y, indexing="ij")
    return A * X ** 2 + B * Y ** 2, dx, dy


def median(fn, repeat):
    ts = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)), out


def errors(p, dx, dy, pen):
    return (p.max() / H.p0 - 1, (p > 0).sum() * dx * dy / H.area - 1,
            None if pen is None else pen / H.penetration - 1)


def run_wrdyn(gap, dx, dy):
    r = solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact")
    return r.pressure, r.penetration


def run_tamaas(gap, dx, dy, pad):
    import tamaas as tm
    n = gap.shape[0]
    g = gap
    if pad:
        g = np.full((2 * n, 2 * n), gap.max() * 10.0)
        g[n // 2:n // 2 + n, n // 2:n // 2 + n] = gap
    m, k = g.shape
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [m * dx, k * dy], [m, k])
    model.E = MAT.E_star          # Tamaas: one elastic body on a rigid flat, E* = E/(1-nu^2)
    model.nu = 0.0
    solver = tm.PolonskyKeerRey(model, np.ascontiguousarray(-g), 1e-9,
                                tm.PolonskyKeerRey.pressure, tm.PolonskyKeerRey.pressure)
    solver.solve(N / (m * dx * k * dy))
    p = np.array(model.traction).reshape(m, k)
    if pad:
        p = p[n // 2:n // 2 + n, n // 2:n // 2 + n]
    return p, None      # Tamaas gives no rigid approach directly: not compared


def run_cm(gap, dx, dy):
    from ContactMechanics import FreeFFTElasticHalfSpace
    from ContactMechanics.Optimization import constrained_conjugate_gradients
    n0, n1 = gap.shape
    sub = FreeFFTElasticHalfSpace((n0, n1), young=MAT.E_star, physical_sizes=(n0 * dx, n1 * dy))
    sol = constrained_conjugate_gradients(sub, -gap, external_force=N, pentol=1e-10)
    return sol.jac / (dx * dy), float(sol.offset)


def own_routes():
    """Product-route crossover and steady rolling (run before any peer is imported)."""
    # FFT / direct crossover of the normal solve
    print("\ninfluence product route (normal solve, ms): n  direct  fft  dense")
    from wrdyn.contact.exact.convolution import FFTPlan
    from wrdyn.contact.exact.influence import kernels
    from wrdyn.contact.exact.normal import dense_matrix, polonsky_keer
    for n in (16, 24, 32, 48):
        gap, dx, dy = grid(n)
        kzz = kernels(n, n, dx, dy, MAT)[0]
        plan = FFTPlan(n, n)
        hats = [plan.kernel_hat(kzz, n, n)]
        dense = np.zeros((n * n, n * n)) if n * n <= 450 else np.zeros((1, 1))
        if dense.shape[0] > 1:
            dense_matrix(kzz, n, n, dense)
        ws = [np.zeros((n, n)) for _ in range(7)]
        info = np.zeros(3)
        ts = []
        none = np.zeros((1, 1))
        for fft, dm in ((False, none), (True, none), (False, dense)):
            if dm.shape[0] == 1 and len(ts) == 2:          # grid too large for the dense matrix
                ts.append(float("nan"))
                continue
            polonsky_keer(gap, dx, dy, kzz, hats[0], *plan.arrays, fft, True, N, 1e-9, 500, *ws, info, dm,
                          plan.row)
            ts.append(median(lambda: polonsky_keer(gap, dx, dy, kzz, hats[0], *plan.arrays, fft, True, N,
                                                   1e-9, 500, *ws, info, dm, plan.row), 5)[0])
        route = "dense" if dense.shape[0] > 1 else ("fft" if convolution.use_fft(n, n) else "direct")
        print(f"   {n:3d} {ts[0]*1e3:7.2f} {ts[1]*1e3:7.2f} {ts[2]*1e3:7.2f}   (wrdyn routes {route})")
    print("\nsteady rolling, medians (total = normal + tangential; tangential = total - normal alone):")
    for n in (20, 40):
        gap, dx, dy = grid(n, 1.1)
        t_n, _ = median(lambda: solve_patch(gap, dx, dy, MAT, normal_force=N, model="exact"), 7)
        for cr in ((1e-3, 0.0, 0.0), (1e-3, -1e-3, 0.1), (0.0, 0.0, 0.3), (0.05, 0.02, 0.0)):
            solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=cr, mu=0.5, model="exact")
            t, r = median(lambda: solve_patch(gap, dx, dy, MAT, normal_force=N, creepage=cr, mu=0.5, model="exact"), 7)
            tgt = ("  target 3 ms " + ("met" if t - t_n <= 3e-3 else "NOT met")) if n == 20 else ""
            print(f"   {n}x{n} {str(cr):22s} total {t*1e3:7.1f} ms, tangential {(t - t_n)*1e3:7.1f} ms "
                  f"({r.info['tangential_route']}, {r.info['tangential_iterations']} outer iterations, "
                  f"{r.info['products']} products, stick {r.stick[r.pressure > 0].mean():.2f}){tgt}")



def main():
    own_routes()
    rows = []
    peers = []
    try:
        import tamaas  # noqa: F401  (availability only)
        tamaas_ok = True
    except ImportError:
        tamaas_ok = False
    try:
        import ContactMechanics  # noqa: F401
        cm_ok = True
    except ImportError:
        cm_ok = False
    # wrdyn first for every size: the peers' thread pools (OpenMP) keep spinning after their
    # calls and would slow whatever is timed next
    base = {}
    for n in (32, 64, 128):
        gap, dx, dy = grid(n)
        run_wrdyn(gap, dx, dy)   # warm-up / compile / kernel cache
        rep = 5 if n < 128 else 3
        t, (p, pen) = median(lambda: run_wrdyn(gap, dx, dy), rep)
        base[n] = (t, errors(p, dx, dy, pen))
    for n in (32, 64, 128):
        gap, dx, dy = grid(n)
        rep = 5 if n < 128 else 3
        t, err = base[n]
        rows.append((f"wrdyn exact normal {n}x{n}", t, err, 0.3 if n == 128 else None, t))
        if tamaas_ok:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                run_tamaas(gap, dx, dy, False)
                tt, (p2, pen2) = median(lambda: run_tamaas(gap, dx, dy, False), rep)
                peers.append((f"  Tamaas PKR {n}x{n} (periodic, same grid)", tt, errors(p2, dx, dy, pen2), None, t))
                tt, (p3, pen3) = median(lambda: run_tamaas(gap, dx, dy, True), rep)
                peers.append((f"  Tamaas PKR {2*n}x{2*n} (gap padded 2x)", tt, errors(p3, dx, dy, pen3), None, t))
        if cm_ok:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                run_cm(gap, dx, dy)
                tc, (p4, pen4) = median(lambda: run_cm(gap, dx, dy), rep)
                peers.append((f"  ContactMechanics CCG {n}x{n} (free)", tc, errors(p4, dx, dy, pen4), None, t))
        rows.extend(peers)
        peers = []
    print(f"Hertzian gap A={A}, B={B} 1/m, N={N/1e3} kN, E=206 GPa, nu=0.28 "
          f"(Hertz: a={H.a*1e3:.3f} mm, b={H.b*1e3:.3f} mm, p0={H.p0/1e6:.1f} MPa)")
    print(f"{'solver':44s} {'median':>10s} {'pmax err':>9s} {'area err':>9s} {'pen err':>9s} {'target':>8s} {'time/wrdyn':>10s}")
    for name, t, (e1, e2, e3), target, base in rows:
        tg = f"{target:.2f} s" if target else "-"
        met = "" if not target else (" met" if t <= target else " NOT met")
        e3s = "      n/a" if e3 is None else f"{e3*100:8.3f}%"
        print(f"{name:44s} {t*1e3:8.1f} ms {e1*100:8.3f}% {e2*100:8.3f}% {e3s} {tg:>8s} {t/base:10.2f}{met}")


if __name__ == "__main__":
    main()
