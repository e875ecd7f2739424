"""The one place that sets numba options for :mod:`esmc`.

Every kernel in the package is compiled through :func:`jit` (serial) or
:func:`pjit` (parallel over replicas with :data:`prange`), so cache,
fast-math and threading choices are made here and nowhere else.

Choices
-------
cache
    ``cache=True``: compiled kernels are written next to the modules
    (``__pycache__``) so a second process, or the test suite, does not pay the
    compile again.  Set ``ESMC_NUMBA_CACHE=0`` to switch it off.  Numba
    re-checks only the source file of the cached function itself, not the
    files of the functions it calls (and inlines), so an edit of
    ``collide.py`` would leave a stale ``advance`` in the cache;
    :func:`_drop_stale_cache` therefore keeps a hash of the sources of the
    modules that hold kernels (:data:`KERNEL_MODULES`) and removes the
    package's cache files when it changes.  Pure-Python modules (api, cli,
    checkpoint, sweep, ...) are not part of the hash: no kernel inlines them.
fastmath
    Off.  The kernels are bound by random memory access, branches and the
    random-number generator rather than by floating-point throughput, and
    strict IEEE semantics keep the NaN/inf checks meaningful and the
    summation order (hence the bits of a run) fixed.
error_model
    ``"numpy"``: no Python-style ZeroDivisionError checks inside kernels
    (divisions by zero cannot happen on validated input, and the check costs a
    branch per division).
threading
    Replicas are the unit of parallel work (``prange`` over replicas); each
    replica owns its random-number stream, so a run is bit-for-bit the same
    for any number of threads.  :func:`set_threads` is a thin wrapper over
    :func:`numba.set_num_threads` that clips to what is available.
    :func:`dynamic_schedule` hands the replicas to the threads one at a time
    (``numba.set_parallel_chunksize(1)``) instead of in equal static blocks, so
    that a thread slowed down by another process on a shared machine does not
    hold the others up.
"""

from __future__ import annotations

import contextlib
import os

import numba

from runkit.numba_cache import drop_stale_cache

CACHE = os.environ.get("ESMC_NUMBA_CACHE", "1") != "0"

#: The modules that define numba kernels (or constants the kernels inline); a change in any
#: of them invalidates the package's numba cache.  A new kernel module must be added here.
KERNEL_MODULES = ("_numba.py", "advance.py", "collide.py", "layout.py", "measure.py", "rng.py", "state.py", "stream.py")


def _drop_stale_cache() -> None:
    """Remove esmc's numba cache files if a kernel module's source changed since they were written."""
    here = os.path.dirname(os.path.abspath(__file__))
    drop_stale_cache([os.path.join(here, name) for name in sorted(KERNEL_MODULES)],
                     [os.path.join(here, "__pycache__")], os.path.join(here, "__pycache__", "esmc-kernels.sha256"))


if CACHE:
    _drop_stale_cache()
FASTMATH = False
_OPTS = dict(cache=CACHE, fastmath=FASTMATH, nogil=True, error_model="numpy", boundscheck=False)

prange = numba.prange


def jit(func=None, **kw):
    """``numba.njit`` with the package's options (serial kernel)."""
    opts = {**_OPTS, **kw}
    if func is None:
        return lambda f: numba.njit(**opts)(f)
    return numba.njit(**opts)(func)


def pjit(func=None, **kw):
    """``numba.njit(parallel=True)`` with the package's options (replica-parallel kernel)."""
    opts = {**_OPTS, "parallel": True, **kw}
    if func is None:
        return lambda f: numba.njit(**opts)(f)
    return numba.njit(**opts)(func)


def max_threads() -> int:
    """Number of threads numba may use (``NUMBA_NUM_THREADS``)."""
    return int(numba.config.NUMBA_NUM_THREADS)


def get_threads() -> int:
    """Number of threads the parallel kernels currently use."""
    return int(numba.get_num_threads())


def set_threads(n: int | None) -> int:
    """Use ``n`` threads (``None``: all); returns the number set."""
    top = max_threads()
    n = top if n is None else max(1, min(int(n), top))
    numba.set_num_threads(n)
    return n


@contextlib.contextmanager
def dynamic_schedule(chunk: int = 1):
    """Within the block, parallel loops hand out ``chunk`` iterations at a time."""
    old = numba.set_parallel_chunksize(chunk)
    try:
        yield
    finally:
        numba.set_parallel_chunksize(old)
