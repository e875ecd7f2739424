"""Stale Numba caches: the one routine that drops on-disk machine code when its sources changed.

Numba re-validates a cached function against the timestamp of its own source
file only.  A kernel that inlines other modules (generated pair functions, the
step functions of the simulation) would keep stale machine code after those
change, so each package stamps a hash of every source its compiled code depends
on into a marker file and removes the cache files (``*.nbi``, ``*.nbc``) when
the stamp differs.
"""

from __future__ import annotations

import fnmatch
import hashlib
from pathlib import Path
from typing import Iterable

__all__ = ["sources_digest", "drop_stale_cache"]


def sources_digest(sources: Iterable) -> str:
    """SHA-256 over the names and bytes of ``sources`` (paths), in the order given."""
    h = hashlib.sha256()
    for p in sources:
        p = Path(p)
        h.update(p.name.encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


def drop_stale_cache(sources: Iterable, cache_dirs: Iterable, marker, pattern: str = "*") -> bool:
    """Remove Numba's cache files in ``cache_dirs`` unless ``marker`` holds the digest of ``sources``.

    Parameters
    ----------
    sources : iterable of path
        Every file the compiled code depends on.
    cache_dirs : iterable of path
        Folders whose ``*.nbi``/``*.nbc`` files are removed when the sources changed
        (missing folders are skipped).
    marker : path
        The stamp file (written atomically after the removal).
    pattern : str
        Only cache files whose names match this glob pattern are removed (default: all), e.g.
        ``"module.*"`` for the functions of one module when several share a folder.

    Returns
    -------
    bool
        True when cache files were dropped (the stamp was missing or different).  A
        read-only installation is left alone (Numba then caches elsewhere or not at all).
    """
    from .files import atomic_write_text

    stamp = sources_digest(sources)
    marker = Path(marker)
    try:
        if marker.read_text().strip() == stamp:
            return False
    except OSError:
        pass
    try:
        for d in cache_dirs:
            d = Path(d)
            if not d.is_dir():
                continue
            for f in d.iterdir():
                if f.suffix in (".nbi", ".nbc") and fnmatch.fnmatchcase(f.name, pattern):
                    f.unlink()
        atomic_write_text(marker, stamp + "\n")
    except OSError:
        pass
    return True
