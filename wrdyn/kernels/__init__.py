"""Allocation-free numba kernels shared by the Python API, the integrator and the FMU.

Rules (architecture.md): ``@njit(cache=True, error_model="numpy")``, float64/int64 arrays and
scalars in, results written into caller-allocated arrays, an integer status returned
(0 = ok), no raising, printing or Python objects.
"""
import hashlib
from pathlib import Path

from numba import njit


def _sources_digest():
    """Digest of the package's kernel sources (path, size, mtime of every module that holds
    numba code). numba's cache checks only the stamp of a function's own file, so a kernel
    whose callee changed in another file would load its stale compiled code (an editable
    install after an edit or a pull): each kernel's cache stamp carries this digest too."""
    h = hashlib.sha256()
    root = Path(__file__).resolve().parents[1]
    for f in sorted(root.rglob("*.py")):
        try:
            text = f.read_bytes()
            st = f.stat()
        except OSError:
            continue
        if b"kernel" in text or b"njit" in text:
            h.update(f"{f.relative_to(root)}:{st.st_size}:{st.st_mtime_ns}".encode())
    return h.hexdigest()[:16]


SOURCES_DIGEST = _sources_digest()
_njit = njit(cache=True, error_model="numpy", nogil=True)


def kernel(func):
    """Decorator of every wrdyn kernel: ``njit(cache=True, error_model="numpy",
    nogil=True)``, its on-disk cache stamped with :data:`SOURCES_DIGEST`."""
    disp = _njit(func)
    cache_file = getattr(getattr(disp, "_cache", None), "_cache_file", None)
    if cache_file is not None and hasattr(cache_file, "_source_stamp"):
        cache_file._source_stamp = (cache_file._source_stamp, SOURCES_DIGEST)
    return disp
