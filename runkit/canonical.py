"""Canonical JSON: one order-independent text for equal parameters (sweep keys, checkpoint and run identities)."""

from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["canonical", "canonical_json"]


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
