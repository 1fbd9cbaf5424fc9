"""Dense products for njit kernels by plain loops (no BLAS: the FMU binary links without it).

Matrices are stored transposed (row k holds column k), so the product is a sum of contiguous
axpy updates that the compiler vectorises, four columns per pass over r; zero entries of v are
skipped (the normal problem's pressure is zero outside the contact area)."""
from . import kernel


@kernel
def matvec_t(MT, v, r, n):
    """r[:n] = M v with MT = M^T stored row-major (MT[k, :] is column k of M)."""
    for i in range(n):
        r[i] = 0.0
    k = 0
    while k < n:
        # gather up to four nonzero columns, then one pass over r
        c0 = -1
        c1 = -1
        c2 = -1
        c3 = -1
        while k < n and c3 < 0:
            if v[k] != 0.0:
                if c0 < 0:
                    c0 = k
                elif c1 < 0:
                    c1 = k
                elif c2 < 0:
                    c2 = k
                else:
                    c3 = k
            k += 1
        if c3 >= 0:
            a0 = MT[c0]
            a1 = MT[c1]
            a2 = MT[c2]
            a3 = MT[c3]
            v0 = v[c0]
            v1 = v[c1]
            v2 = v[c2]
            v3 = v[c3]
            for i in range(n):
                r[i] += v0 * a0[i] + v1 * a1[i] + v2 * a2[i] + v3 * a3[i]
        else:
            for c in (c0, c1, c2):
                if c >= 0:
                    vc = v[c]
                    a = MT[c]
                    for i in range(n):
                        r[i] += vc * a[i]
