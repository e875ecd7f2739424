"""The per-point kernel as plain Python and as Numba-compiled code.

The kernel (:mod:`granvisc._kernel` and its homogeneous-state part
:mod:`granvisc._kernel_state`) is plain Python in Numba's nopython subset, with
ordinary imports.  The ``python`` engine is those modules as imported (no
compilation, for a few points).  The ``numba`` engine executes the same source
files once more, into modules of their own (``granvisc._kernel_state_numba``,
``granvisc._kernel_numba``), and replaces every function there - the kernel's own
and the generated pair functions it imports - by its ``numba.njit(cache=True)``
compilation (compiled on first use and cached on disk), and ``prange`` by
``numba.prange``.  The one place that sets Numba options for the library.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import os
import sys
from pathlib import Path

_HERE = Path(__file__).parent
#: the kernel's modules, in import order (each imports only the ones before it)
KERNEL_MODULES = ("granvisc._kernel_state", "granvisc._kernel")
_loaded = {}

#: below this many binary points the plain-Python engine is used by ``engine="auto"``
AUTO_NUMBA_MIN_POINTS = 64
#: ``engine="auto"`` compiles (Numba) when points x s^3 reaches this (64 binary points).  The
#: python engine's cost per point grows like s^3 (a residual is O(s^2) pair terms; the
#: Newton Jacobian takes s of them), so a single 100-species point (1e6) is far above it.
AUTO_NUMBA_MIN_COST = AUTO_NUMBA_MIN_POINTS * 2**3

#: Numba options of every compiled kernel function (a kernel module's ``NUMBA_FUNCTION_OPTIONS`` adds to them)
NUMBA_OPTIONS = {"cache": True, "nogil": True, "error_model": "numpy"}


def _drop_stale_cache() -> None:
    """Remove the kernel's Numba cache files when the kernel or what it inlines changed.

    Numba re-validates a cached function against its own source file only; the
    kernel inlines the generated pair functions and the constants of
    :mod:`granvisc.status` and :mod:`granvisc.fields`, so a change there would
    otherwise leave stale machine code in the cache.
    """
    from runkit.numba_cache import drop_stale_cache

    sources = (_HERE / "_kernel.py", _HERE / "_kernel_state.py", _HERE / "_generated" / "pairs.py",
               _HERE / "_generated" / "monodisperse.py", _HERE / "_generated" / "fast.py", _HERE / "status.py",
               _HERE / "fields.py", Path(__file__))
    drop_stale_cache(sources, [_HERE / "__pycache__", _HERE / "_generated" / "__pycache__"],
                     _HERE / "__pycache__" / "granvisc-kernel.sha256")


def _compiled_modules():
    """The kernel's modules compiled by Numba: {plain module name: compiled twin}."""
    import numba

    twins = {}  # plain module name -> its twin
    compiled = {}  # (plain module name, function name) -> Numba dispatcher

    def njit(fn, plain, extra):
        key = (plain, fn.__name__)
        if key not in compiled:
            opts = dict(NUMBA_OPTIONS)
            opts.update(extra.get(fn.__name__, {}))
            compiled[key] = numba.njit(**opts)(fn)
        return compiled[key]

    for plain in KERNEL_MODULES:
        source = importlib.import_module(plain)
        name = f"{plain}_numba"
        spec = importlib.util.spec_from_file_location(name, source.__file__)
        mod = importlib.util.module_from_spec(spec)
        # registered before execution: Numba's on-disk cache re-imports the module by name
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
        extra = getattr(mod, "NUMBA_FUNCTION_OPTIONS", {})
        for attr, value in list(vars(mod).items()):
            if not inspect.isfunction(value):
                continue
            if value.__module__ == name:  # defined here: compiled with this twin's globals
                setattr(mod, attr, njit(value, plain, extra))
            elif value.__module__ in twins:  # imported from a kernel module before: that twin's function
                setattr(mod, attr, compiled[(value.__module__, value.__name__)])
            elif value.__module__.startswith("granvisc._generated."):  # a generated pair function
                setattr(mod, attr, njit(value, value.__module__, {}))
        if "prange" in vars(mod):
            mod.prange = numba.prange
        twins[plain] = mod
    return twins


def kernel(engine: str):
    """The kernel module for ``engine`` in {"python", "numba"}."""
    if engine not in _loaded:
        if engine == "python":
            _loaded[engine] = importlib.import_module(KERNEL_MODULES[-1])
        elif engine == "numba":
            _drop_stale_cache()
            _loaded[engine] = _compiled_modules()[KERNEL_MODULES[-1]]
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
