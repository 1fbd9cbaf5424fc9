"""Influence products u_I = sum_J K[I - J] q_J on the grid: zero-padded FFT (linear, not
circular, convolution) or a direct sum over the nonzero q_J, whichever is cheaper.

The FFT route: K is placed on a (P0, P1) grid (powers of two >= 2 n) at offsets modulo P; its
transform is computed once (``FFTPlan.kernel_hat``); a product costs about one forward and one
inverse 2-D FFT of the padded field (:func:`conv_fft_real` for one real field,
:func:`conv_fft_pair` for the two tangential components packed as one complex field).
"""
import numpy as np

from ...kernels import kernel
from ...kernels.fft import fft1, fft2, fft2_sparse_rows, next_pow2, plan


@kernel
def place_kernel(k, nx, ny, khat):
    """Write the offset kernel k[(2nx+1), (2ny-1)] into khat (not yet transformed): x offsets
    -(nx-1)..nx (+nx serves the upstream row of the tangential problem; P0 >= 2 nx keeps all
    of them apart), y offsets -(ny-1)..(ny-1)."""
    p0, p1 = khat.shape
    for a in range(p0):
        for b in range(p1):
            khat[a, b] = 0.0
    for di in range(-(nx - 1), nx + 1):
        for dj in range(-(ny - 1), ny):
            khat[di % p0, dj % p1] = k[di + nx, dj + ny - 1]


class FFTPlan:
    """Caller-side allocation of everything the FFT product needs for an nx x ny grid."""

    def __init__(self, nx, ny):
        self.p0, self.p1 = next_pow2(2 * nx), next_pow2(2 * ny)
        self.rev0, self.tw0 = plan(self.p0)
        self.rev1, self.tw1 = plan(self.p1)
        self.buf = np.zeros((self.p0, self.p1), dtype=np.complex128)
        self.col = np.zeros(self.p0, dtype=np.complex128)
        self.row = np.zeros(self.p1, dtype=np.complex128)

    def kernel_hat(self, k, nx, ny):
        kh = np.zeros((self.p0, self.p1), dtype=np.complex128)
        place_kernel(k, nx, ny, kh)
        fft2(kh, self.rev0, self.tw0, self.rev1, self.tw1, False, self.col)
        return kh

    @property
    def arrays(self):
        return self.rev0, self.tw0, self.rev1, self.tw1, self.buf, self.col


@kernel
def conv_direct(q, k, out, add):
    """out (+)= K * q summing over the nonzero q only (offset kernel k as in influence.py)."""
    nx, ny = q.shape
    if not add:
        for i in range(nx):
            for j in range(ny):
                out[i, j] = 0.0
    for jx in range(nx):
        for jy in range(ny):
            v = q[jx, jy]
            if v == 0.0:
                continue
            for i in range(nx):
                a = i - jx + nx
                for j in range(ny):
                    out[i, j] += k[a, j - jy + ny - 1] * v


FFT_MIN = 256     # grid elements from which influence products go by FFT


def use_fft(nx, ny):
    """Route by measured cost (benchmarks/bench_exact.py): the real-input FFT beats direct sums
    from 16 x 16 elements on (0.42 vs 0.63 ms per normal solve there, 1.9 vs 3.1 ms at 24^2)."""
    return nx * ny >= FFT_MIN


@kernel
def conv_fft_pair(qx, qy, kxx_h, kyy_h, kxy_h, rev0, tw0, rev1, tw1, buf, col, ux, uy):
    """(ux, uy) = (Kxx*qx + Kxy*qy, Kxy*qx + Kyy*qy) on rows 0..nx of ux, uy (nx+1 rows: the
    extra row is the upstream neighbour of the front row). One packed forward FFT of
    qx + i qy, split by Hermitian symmetry, and one inverse FFT of ux + i uy."""
    nx, ny = qx.shape
    p0, p1 = buf.shape
    for a in range(p0):
        for b in range(p1):
            buf[a, b] = 0.0
    for i in range(nx):
        for j in range(ny):
            buf[i, j] = complex(qx[i, j], qy[i, j])
    fft2_sparse_rows(buf, nx, nx + 1, rev0, tw0, rev1, tw1, False, col)
    # split and multiply; process each (k, -k) pair once
    for a in range(p0):
        am = (p0 - a) % p0
        for b in range(p1):
            bm = (p1 - b) % p1
            if (a, b) > (am, bm):
                continue
            z = buf[a, b]
            zm = buf[am, bm]
            zc = zm.conjugate()
            qxk = 0.5 * (z + zc)
            qyk = -0.5j * (z - zc)
            w = (kxx_h[a, b] * qxk + kxy_h[a, b] * qyk) + 1j * (kxy_h[a, b] * qxk + kyy_h[a, b] * qyk)
            if (a, b) == (am, bm):
                buf[a, b] = w
                continue
            zcj = z.conjugate()
            qxm = 0.5 * (zm + zcj)
            qym = -0.5j * (zm - zcj)
            wm = (kxx_h[am, bm] * qxm + kxy_h[am, bm] * qym) + 1j * (kxy_h[am, bm] * qxm + kyy_h[am, bm] * qym)
            buf[a, b] = w
            buf[am, bm] = wm
    fft2_sparse_rows(buf, nx, nx + 1, rev0, tw0, rev1, tw1, True, col)
    for i in range(nx + 1):
        for j in range(ny):
            ux[i, j] = buf[i, j].real
            uy[i, j] = buf[i, j].imag


@kernel
def conv_fft_real(q, khat, rev0, tw0, rev1, tw1, buf, col, row, out):
    """out = K * q (linear convolution over the grid) by zero-padded FFT, using that q and the
    result are real: rows are
    transformed two at a time (q_r + i q_r+1, split by Hermitian symmetry) and only the
    columns 0..P1/2 of the half spectrum are transformed and multiplied. About half the work
    of the complex route. row: complex work vector of length P1."""
    nx, ny = q.shape
    p0, p1 = buf.shape
    h1 = p1 // 2
    for a in range(p0):
        for b in range(h1 + 1):
            buf[a, b] = 0.0
    # forward rows, two real rows per complex transform
    for r in range(0, nx, 2):
        for c in range(p1):
            row[c] = 0.0
        for c in range(ny):
            im = q[r + 1, c] if r + 1 < nx else 0.0
            row[c] = complex(q[r, c], im)
        fft1(row, rev1, tw1, False)
        for k in range(h1 + 1):
            z = row[k]
            zc = row[(p1 - k) % p1].conjugate()
            buf[r, k] = 0.5 * (z + zc)
            if r + 1 < p0:
                buf[r + 1, k] = -0.5j * (z - zc)
    # columns of the half spectrum, product, inverse columns
    for k in range(h1 + 1):
        for a in range(p0):
            col[a] = buf[a, k]
        fft1(col, rev0, tw0, False)
        for a in range(p0):
            col[a] *= khat[a, k]
        fft1(col, rev0, tw0, True)
        for a in range(p0):
            buf[a, k] = col[a]
    # inverse rows, two real output rows per complex transform
    for r in range(0, nx, 2):
        r2 = r + 1
        for k in range(h1 + 1):
            y1 = buf[r, k]
            y2 = buf[r2, k] if r2 < p0 else 0.0
            row[k] = y1 + 1j * y2
            if 0 < k < p1 - k:
                row[p1 - k] = y1.conjugate() + 1j * (y2.conjugate() if r2 < p0 else 0.0)
        fft1(row, rev1, tw1, True)
        for c in range(ny):
            out[r, c] = row[c].real
            if r2 < nx:
                out[r2, c] = row[c].imag
