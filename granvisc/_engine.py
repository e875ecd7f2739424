"""Load the per-point kernel as plain Python and as Numba-compiled code.

:mod:`granvisc._kernel` is one source file written in Numba's nopython subset.
It is executed here twice, into two module objects: once with ``jit`` the
identity (``python`` engine: no compilation, for a few points) and once with
``jit = numba.njit(cache=True)`` (``numba`` engine: compiled on first use and
cached on disk).  The one place that sets Numba options for the library.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

from ._generated import fast as _fast
from ._generated import monodisperse as _mono
from ._generated import pairs as _pairs

_KERNEL_FILE = Path(__file__).with_name("_kernel.py")
_loaded = {}

#: below this many binary points the plain-Python engine is used by ``engine="auto"``
AUTO_NUMBA_MIN_POINTS = 64
#: ``engine="auto"`` compiles (Numba) when points x s^3 reaches this (64 binary points).  The
#: python engine's cost per point grows like s^3 (a residual is O(s^2) pair terms; the
#: Newton Jacobian takes s of them), so a single 100-species point (1e6) is far above it.
AUTO_NUMBA_MIN_COST = AUTO_NUMBA_MIN_POINTS * 2**3


def _identity_jit(fn=None, **_options):
    if fn is None:
        return lambda f: f
    return fn


def _drop_stale_cache() -> None:
    """Remove the kernel's Numba cache files when the kernel or the generated code changed.

    Numba re-validates a cached function against its own source file only; the
    kernel inlines the generated pair functions, so a regenerated ``pairs.py``
    would otherwise leave stale machine code in the cache.
    """
    from runkit.numba_cache import drop_stale_cache

    here = Path(__file__).parent
    sources = (_KERNEL_FILE, here / "_generated" / "pairs.py", here / "_generated" / "monodisperse.py",
               here / "_generated" / "fast.py", Path(__file__))
    drop_stale_cache(sources, [here / "__pycache__", here / "_generated" / "__pycache__"],
                     here / "__pycache__" / "granvisc-kernel.sha256")


def _numba_jit(fn=None, **options):
    import numba

    opts = {"cache": True, "nogil": True, "error_model": "numpy"}
    opts.update(options)
    if fn is None:
        return lambda f: numba.njit(**opts)(f)
    return numba.njit(**opts)(fn)


def _load(name: str, jit, prange):
    modname = f"granvisc._kernel_{name}"
    spec = importlib.util.spec_from_file_location(modname, _KERNEL_FILE)
    mod = importlib.util.module_from_spec(spec)
    # registered before execution: Numba's on-disk cache re-imports the module by name
    sys.modules[modname] = mod
    mod.jit = jit
    mod.prange = prange
    mod._pairs = _pairs
    mod._mono = _mono
    mod._fast = _fast
    spec.loader.exec_module(mod)
    return mod


def kernel(engine: str):
    """The kernel module for ``engine`` in {"python", "numba"}."""
    if engine not in _loaded:
        if engine == "python":
            _loaded[engine] = _load("python", _identity_jit, range)
        elif engine == "numba":
            import numba

            _drop_stale_cache()
            _loaded[engine] = _load("numba", _numba_jit, numba.prange)
        else:
            raise ValueError(f"engine must be 'auto', 'python' or 'numba'; got {engine!r}")
    return _loaded[engine]


def choose(engine: str, npoints: int, species: int = 2) -> str:
    """The engine that runs ``npoints`` points of ``species`` species: by cost, see :data:`AUTO_NUMBA_MIN_COST`."""
    if engine == "auto":
        if os.environ.get("GRANVISC_ENGINE") in ("python", "numba"):
            return os.environ["GRANVISC_ENGINE"]
        return "numba" if npoints * max(int(species), 1) ** 3 >= AUTO_NUMBA_MIN_COST else "python"
    if engine not in ("python", "numba"):
        raise ValueError(f"engine must be 'auto', 'python' or 'numba'; got {engine!r}")
    return engine
