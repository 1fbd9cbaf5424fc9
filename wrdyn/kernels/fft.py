"""A radix-2 complex FFT for njit code (numpy.fft is not available in nopython mode).

Iterative Cooley-Tukey, in place, on complex128 arrays whose length is a power of two;
twiddle factors and the bit-reversal permutation come from :func:`plan` (caller-owned
arrays, computed once per size). 2-D transforms run over rows, then columns (through a
column buffer).
"""

import math

import numpy as np

from . import kernel


def next_pow2(n):
    """Smallest power of two >= n."""
    return 1 << max(int(n - 1).bit_length(), 0)


def plan(n):
    """(bitrev[n] int64, twiddle[n//2] complex128) for transforms of length n (power of 2)."""
    if n & (n - 1):
        raise ValueError(f"FFT length must be a power of two, got {n}")
    rev = np.zeros(n, dtype=np.int64)
    tw = np.zeros(max(n // 2, 1), dtype=np.complex128)
    plan_into(n, rev, tw)
    return rev, tw


@kernel
def plan_into(n, rev, tw):
    """Fill rev[n] (bit reversal) and tw[n // 2] (twiddles exp(-2 pi i k / n)) in njit code."""
    bits = 0
    while (1 << bits) < n:
        bits += 1
    for i in range(n):
        r = 0
        v = i
        for _ in range(bits):
            r = (r << 1) | (v & 1)
            v >>= 1
        rev[i] = r
    for k in range(max(n // 2, 1)):
        tw[k] = complex(math.cos(-2.0 * math.pi * k / n), math.sin(-2.0 * math.pi * k / n))


@kernel
def next_pow2_k(n):
    """next_pow2 for njit code."""
    p = 1
    while p < n:
        p <<= 1
    return p


@kernel
def fft1(a, rev, tw, inverse):
    """In-place FFT of a[n] (inverse: conjugate twiddles and 1/n scaling)."""
    n = a.shape[0]
    for i in range(n):
        j = rev[i]
        if j > i:
            t = a[i]
            a[i] = a[j]
            a[j] = t
    size = 2
    while size <= n:
        half = size >> 1
        step = n // size
        for start in range(0, n, size):
            for k in range(half):
                w = tw[k * step]
                if inverse:
                    w = w.conjugate()
                u = a[start + k]
                v = a[start + k + half] * w
                a[start + k] = u + v
                a[start + k + half] = u - v
        size <<= 1
    if inverse:
        s = 1.0 / n
        for i in range(n):
            a[i] *= s


@kernel
def fft2_sparse_rows(a, n_rows_in, n_rows_out, rev0, tw0, rev1, tw1, inverse, colbuf):
    """2-D FFT of a[n0, n1] when only rows < n_rows_in are nonzero (forward: rows first, the
    zero rows skipped) or only rows < n_rows_out are needed (inverse: columns first, then the
    needed rows). Saves a quarter of the work of a zero-padded convolution."""
    n0, n1 = a.shape
    if not inverse:
        for i in range(n_rows_in):
            fft1(a[i], rev1, tw1, False)
    for j in range(n1):
        for i in range(n0):
            colbuf[i] = a[i, j]
        fft1(colbuf, rev0, tw0, inverse)
        for i in range(n0):
            a[i, j] = colbuf[i]
    if inverse:
        for i in range(n_rows_out):
            fft1(a[i], rev1, tw1, True)


@kernel
def fft2(a, rev0, tw0, rev1, tw1, inverse, colbuf):
    """In-place 2-D FFT of a[n0, n1]; colbuf[n0] workspace."""
    n0 = a.shape[0]
    fft2_sparse_rows(a, n0, n0, rev0, tw0, rev1, tw1, inverse, colbuf)
