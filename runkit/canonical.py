"""Canonical JSON: one order-independent text for equal parameters (sweep keys, checkpoint and run identities).

:func:`canonical_json` is the text of new identities; :func:`sorted_json` is the
plain sorted-keys text of identities and records already stored in files (esmc's
checkpoint names and metadata), which must not change.
"""

from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["canonical", "canonical_json", "sorted_json"]


def canonical(obj):
    """A JSON-ready, order-independent form of ``obj`` (dict keys sorted, numpy scalars/arrays to Python).

    Floats are kept as Python floats (their JSON text is the shortest repr, which
    round-trips exactly), so equal parameters give equal keys.
    """
    if isinstance(obj, dict):
        return {str(k): canonical(obj[k]) for k in sorted(obj, key=str)}
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return canonical(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if v == 0.0:
            return 0.0  # -0.0 and 0.0 are the same parameter
        if not math.isfinite(v):
            return repr(v)
        return v
    if obj is None or isinstance(obj, str):
        return obj
    raise TypeError(f"cannot hash a {type(obj).__name__} into a sweep key: {obj!r}")


def canonical_json(obj) -> str:
    """The canonical JSON text of ``obj``: :func:`canonical`, keys sorted, no spaces."""
    return json.dumps(canonical(obj), sort_keys=True, separators=(",", ":"))


def sorted_json(obj) -> str:
    """``json.dumps(obj, sort_keys=True)``: the JSON text of ``obj`` with keys sorted, Python's default separators.

    Unlike :func:`canonical_json` nothing is normalised (``-0.0`` stays, NaN is written
    as ``NaN``): the text of identities and records that already name or fill files
    (esmc's default checkpoint names and checkpoint metadata), so that a file written
    before is still found and read the same.
    """
    return json.dumps(obj, sort_keys=True)
