"""Keys, seeds and provenance of sweep tasks.

A task's *key* is the hash of everything its result depends on (:func:`key_of`);
it names the task's result file, so equal inputs find the same file (resume).
:func:`derive_seed` turns a sweep seed and a point's key into the point's seed
(SHA-256, no state): a point gets the same random numbers in any order, on any
backend, in a resumed sweep and in a sweep that holds other points.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from .canonical import canonical

__all__ = ["STORE_VERSION", "key_of", "derive_seed", "git_revision", "provenance"]

#: Version of the result-file layout; part of every key.
STORE_VERSION = 1


def key_of(obj, length: int = 20) -> str:
    """Hex SHA-256 of the canonical JSON of ``obj`` (first ``length`` digits)."""
    text = json.dumps({"store": STORE_VERSION, "item": canonical(obj)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:length]


def derive_seed(sweep_seed: int, key: str, salt: str) -> int:
    """The seed of the point ``key`` in a sweep seeded with ``sweep_seed``, in [0, 2**63).

    A pure function of its arguments (SHA-256 of ``"<salt>:<sweep_seed>:<key>"``), so it
    does not depend on the order, the backend or the other points of the sweep.  ``salt``
    is the client's own prefix (a client keeps it fixed: it is part of every seed).
    """
    if isinstance(sweep_seed, bool) or not isinstance(sweep_seed, (int, np.integer)) or not 0 <= sweep_seed < 2**63:
        raise ValueError(f"seed must be an integer in [0, 2**63); got {sweep_seed!r}")
    digest = hashlib.sha256(f"{salt}:{int(sweep_seed)}:{key}".encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


def git_revision(path=None) -> str:
    """``git`` revision of the checkout holding the file ``path`` (default: this module), ``+dirty`` if modified.

    ``"unknown"`` outside a git checkout (e.g. an installed wheel).
    """
    where = Path(path or __file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=where, capture_output=True, text=True,
                             timeout=10)
        if rev.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--"], cwd=where, capture_output=True, timeout=30)
        return rev.stdout.strip() + ("+dirty" if dirty.returncode == 1 else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(versions: dict | None = None, *, source=None, extra: dict | None = None) -> dict:
    """What produced a result: ``versions`` (the client's, first), git revision, Python, numpy, numba.

    Parameters
    ----------
    versions : dict, optional
        The client's package versions, e.g. ``{"mypackage_version": "1.0"}``.
    source : path-like, optional
        A file of the client's checkout, for :func:`git_revision`.
    extra : dict, optional
        More items, last.
    """
    out = dict(versions or {})
    out.update({
        "git_revision": git_revision(source),
        "python": ".".join(str(v) for v in sys.version_info[:3]),
        "numpy": np.__version__,
    })
    try:
        import numba

        out["numba"] = numba.__version__
    except ImportError:  # pragma: no cover - numba is a dependency
        pass
    out.update(extra or {})
    return out
