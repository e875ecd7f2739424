"""The sweep specification shared by the sweep programs: the file format, swept values, points, mixture flags.

A sweep specification names fixed parameters, swept parameters (their outer product, the
first one varying slowest) and/or explicit points, and the settings of the calculation.
The theory sweep and the simulation sweep read the same format; each registers its own
settings table on a copy of :data:`SPEC` (:meth:`runkit.spec.SpecFormat.extended`).

Specification file (TOML)::

    out = "grid.csv"            # output table
    seed = 1                    # sweep seed (simulations)

    [mixture]                   # fixed parameters (binary shorthand or masses/diameters/fractions)
    mass_ratio = 4.0
    size_ratio = 1.0
    x1 = 0.5
    phi = 0.2
    alpha = 0.9                 # or alpha_ij = [[...], [...]] (one of the two)

    [grid]                      # swept parameters: a list, or {start, stop, num}
    alpha = {start = 0.5, stop = 1.0, num = 51}
    phi = [0.0, 0.1, 0.2, 0.3]

    [[points]]                  # and/or explicit points (each overrides [mixture])
    phi = 0.45
    alpha = 0.6

    [run]                       # where the sweep runs
    workers = 2                 # (and scheduler, dask_local, results)

This module holds what both programs read; the mixture itself is checked by the
client's mixture class, after the entries here have been checked for their types (a
wrong type is a :class:`SpecError` naming the entry, not a ``TypeError``).
"""

from __future__ import annotations

import math

import numpy as np

from .spec import SpecFormat

__all__ = ["SpecError", "SPEC", "MAX_GRID_POINTS", "RUN_KEYS", "MIXTURE_KEYS", "SHORTHAND", "PER_SPECIES", "BINARY",
           "parse_param", "values_of", "check_grid_size", "grid_points", "merge_mixture", "check_mixture_table"]


class SpecError(ValueError):
    """A sweep specification (file or flags) that cannot be run; the message names the entry."""


#: Binary-shorthand parameters (always present as table columns of a binary sweep).
SHORTHAND = ("mass_ratio", "size_ratio", "x1", "phi", "alpha")
#: The per-species form of a mixture (exclusive with :data:`BINARY`).
PER_SPECIES = ("masses", "diameters", "fractions")
#: The binary form of a mixture (exclusive with :data:`PER_SPECIES`).
BINARY = ("mass_ratio", "size_ratio", "x1")
#: Keys a ``[run]`` table may have (where a sweep runs).
RUN_KEYS = ("workers", "scheduler", "dask_local", "results")
#: Keys a ``[mixture]`` table may have (the mixture arguments a sweep takes).
MIXTURE_KEYS = ("mass_ratio", "size_ratio", "x1", "masses", "diameters", "fractions", "phi", "alpha", "alpha_ij",
                "contact", "reference", "dimension")
#: Most points one sweep may have (a grid, or one swept parameter's NUM).  The theory sweep holds
#: the whole grid in memory, ~200 bytes per binary point (parameters, chi_ij, alpha_ij, outputs):
#: 2e7 points are ~4 GB.  Larger grids are refused before anything is allocated; split them.
MAX_GRID_POINTS = 20_000_000


# -------------------------------------------------------------- values
def _finite(text) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"not finite: {text!r}")
    return v


def check_grid_size(n: int, what: str = "the grid") -> None:
    """Raise :class:`SpecError` if ``n`` points exceed :data:`runkit.sweepspec.MAX_GRID_POINTS` (before anything is allocated)."""
    if n > MAX_GRID_POINTS:
        raise SpecError(f"{what} has {n:.3g} points, more than the limit of {MAX_GRID_POINTS:.3g} "
                        "(runkit.sweepspec.MAX_GRID_POINTS); split the sweep into several")


def parse_param(text: str, allowed=SHORTHAND):
    """``NAME=START:STOP:NUM`` (linspace) or ``NAME=v1,v2,...`` -> ``(name, values)``.

    Raises
    ------
    SpecError
        For an unknown name or values that are not numbers (NUM must be an integer >= 1).
    """
    if "=" not in text:
        raise SpecError(f"expected NAME=START:STOP:NUM or NAME=v1,v2,...; got {text!r}")
    name, spec = text.split("=", 1)
    name = name.strip().replace("-", "_")
    if name not in allowed:
        raise SpecError(f"sweep parameter must be one of {', '.join(allowed)}; got {name!r}")
    try:
        if ":" in spec:
            lo, hi, num = spec.split(":")
            if int(num) < 1 or float(num) != int(num):
                raise ValueError
            check_grid_size(int(num), f"{name} (NUM)")
            values = np.linspace(_finite(lo), _finite(hi), int(num))
        else:
            values = np.array([_finite(v) for v in spec.split(",") if v.strip()])
    except SpecError:
        raise
    except ValueError:
        raise SpecError(f"bad values for {name}: {spec!r} (START:STOP:NUM with NUM an integer >= 1, "
                        "or comma-separated finite numbers)") from None
    if values.size == 0:
        raise SpecError(f"no values for {name}")
    return name, values


def values_of(name: str, value) -> np.ndarray:
    """The values of a swept parameter from a spec entry: a number, a list, or ``{start, stop, num}``."""
    if isinstance(value, dict):
        extra = set(value) - {"start", "stop", "num"}
        if extra or not {"start", "stop", "num"} <= set(value):
            raise SpecError(f"grid.{name}: expected {{start, stop, num}}; got {value!r}")
        num = value["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise SpecError(f"grid.{name}.num must be an integer >= 1; got {num!r}")
        check_grid_size(num, f"grid.{name}")
        try:
            if any(isinstance(value[k], (bool, str)) for k in ("start", "stop")):
                raise TypeError
            return np.linspace(_finite(value["start"]), _finite(value["stop"]), num)
        except (TypeError, ValueError):
            raise SpecError(f"grid.{name}: start and stop must be numbers; got {value!r}") from None
    if isinstance(value, (list, tuple)):
        if not value:
            raise SpecError(f"grid.{name}: no values")
        check_grid_size(len(value), f"grid.{name}")
        try:
            if any(isinstance(v, (bool, str)) for v in value):
                raise TypeError
            return np.array([_finite(v) for v in value])
        except (TypeError, ValueError):
            raise SpecError(f"grid.{name}: values must be finite numbers; got {value!r}") from None
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise SpecError(f"grid.{name}: values must be finite numbers; got {value!r}")
        return np.array([float(value)])
    raise SpecError(f"grid.{name}: expected a number, a list or {{start, stop, num}}; got {value!r}")


# -------------------------------------------------------------- the [mixture] table
def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def check_mixture_table(mixture: dict, where: str = "[mixture]") -> None:
    """The types of the entries of a ``[mixture]`` table (values and ranges are the mixture class's to check).

    A number where a number is meant, a list of numbers for ``masses``, ``diameters`` and
    ``fractions``, a square list of lists of numbers for ``alpha_ij``, two integers for
    ``reference``, an integer ``dimension``, a name for ``contact``; anything else is a
    :class:`SpecError` naming the entry (a TOML ``reference = 5`` is refused here, not by a
    ``TypeError`` deep inside).
    """
    for k, v in mixture.items():
        if k in ("mass_ratio", "size_ratio", "x1", "phi", "alpha"):
            ok = _is_number(v)
            want = "a number"
        elif k in PER_SPECIES:
            ok = isinstance(v, list) and bool(v) and all(_is_number(x) for x in v)
            want = "a list of numbers, one per species"
        elif k == "alpha_ij":
            ok = (isinstance(v, list) and bool(v) and all(isinstance(row, list) and len(row) == len(v) for row in v)
                  and all(_is_number(x) for row in v for x in row))
            want = "a square list of lists of numbers (the s x s matrix)"
        elif k == "reference":
            ok = isinstance(v, list) and len(v) == 2 and all(_is_int(x) for x in v)
            want = "two species indices, e.g. [0, 1]"
        elif k == "dimension":
            ok = _is_int(v)
            want = "an integer (2 or 3)"
        elif k == "contact":
            ok = isinstance(v, str) and bool(v)
            want = "the name of a contact model"
        else:
            continue  # unknown keys are refused by name where the table is read
        if not ok:
            raise SpecError(f"{where} {k} must be {want}; got {v!r}")


# -------------------------------------------------------------- the file format
#: The format of a sweep specification file: its top-level entries (in the order of the messages) and checks.
#: A client extends a copy of it with its own settings table (``SPEC.extended(name, before="run")``).
SPEC = SpecFormat(SpecError)
for _name, _kind in (("out", "any"), ("seed", "any"), ("mixture", "table"), ("grid", "table"), ("points", "any"),
                     ("run", "table")):
    SPEC.register(_name, _kind)
del _name, _kind


@SPEC.check
def _check_spec(spec: dict, path) -> None:
    """The entries of the shared tables (and the ``grid`` values as arrays)."""
    if "run" in spec:
        bad = set(spec["run"]) - set(RUN_KEYS)
        if bad:
            raise SpecError(f"{path}: unknown [run] entries {sorted(bad)}; allowed: {', '.join(RUN_KEYS)}")
    if "points" in spec and (not isinstance(spec["points"], list) or not all(isinstance(p, dict) for p in spec["points"])):
        raise SpecError(f"{path}: points must be an array of tables ([[points]])")
    bad = set(spec.get("mixture", {})) - set(MIXTURE_KEYS)
    if bad:
        raise SpecError(f"{path}: unknown [mixture] entries {sorted(bad)}; allowed: {', '.join(MIXTURE_KEYS)}")
    try:
        check_mixture_table(spec.get("mixture", {}))
    except SpecError as exc:
        raise SpecError(f"{path}: {exc}") from None
    for k in ("out", "results"):
        v = spec.get(k) if k == "out" else spec.get("run", {}).get(k)
        if v is not None and (not isinstance(v, str) or not v):
            raise SpecError(f"{path}: {k} must be a file name (a non-empty string); got {v!r}")
    spec["grid"] = {k: values_of(k, v) for k, v in spec.get("grid", {}).items()}


# -------------------------------------------------------------- points
def merge_mixture(spec_mixture: dict, args) -> dict:
    """The fixed mixture of a sweep: a spec's ``[mixture]`` table, overridden by command-line flags.

    ``args`` is an argparse namespace (or None); every one of its mixture attributes that is
    not None overrides the spec.  A per-species flag (masses, diameters, fractions) drops the
    spec's binary shorthand, and a shorthand flag drops the spec's per-species lists, so that
    the two forms never mix; an ``alpha`` flag drops the spec's ``alpha_ij`` (one of the two).
    """
    base = dict(spec_mixture)
    flags = {k: getattr(args, k) for k in BINARY + PER_SPECIES + ("phi", "alpha", "dimension")
             if getattr(args, k, None) is not None}
    if any(k in flags for k in PER_SPECIES):
        for k in BINARY:
            base.pop(k, None)
    if any(k in flags for k in BINARY):
        for k in PER_SPECIES:
            base.pop(k, None)
    if "alpha" in flags:
        base.pop("alpha_ij", None)
    base.update(flags)
    return base


def grid_points(base: dict, grid: dict, points=()) -> list[dict]:
    """The points of a sweep: ``base`` updated by every combination of ``grid`` (first name slowest), then ``points``."""
    out = []
    if grid:
        names = list(grid)
        mesh = np.meshgrid(*[np.asarray(grid[n], float) for n in names], indexing="ij")
        for idx in np.ndindex(mesh[0].shape):
            out.append({**base, **{n: float(m[idx]) for n, m in zip(names, mesh)}})
    for p in points:
        out.append({**base, **p})
    if not grid and not points:
        out.append(dict(base))
    return out
