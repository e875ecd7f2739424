"""Parameter sweeps: sweep specifications (TOML or flags) and the theory sweep.

A sweep specification names fixed parameters, swept parameters (their outer
product, the first one varying slowest) and/or explicit points, and the
settings of the calculation.  The same specification format drives
``granvisc sweep`` (theory grids) and ``esmc sweep`` (simulations, see
``esmc.sweep``, which adds its table to :data:`SPEC`); both run on the
generic engine of :mod:`runkit` (:func:`runkit.tasks.run_tasks`: local process
pool, or a Dask cluster; per-task result files in a :class:`ResultStore`,
resume; one tidy table, :func:`write_table`).

Specification file (TOML)::

    out = "grid.csv"            # output table (CSV; a .parquet name: Parquet, with pyarrow)
    seed = 1                    # sweep seed (simulations)

    [mixture]                   # fixed parameters (binary shorthand or masses/diameters/fractions)
    mass_ratio = 4.0
    size_ratio = 1.0
    x1 = 0.5
    phi = 0.2
    alpha = 0.9

    [grid]                      # swept parameters: a list, or {start, stop, num}
    alpha = {start = 0.5, stop = 1.0, num = 51}
    phi = [0.0, 0.1, 0.2, 0.3]

    [[points]]                  # and/or explicit points (each overrides [mixture])
    phi = 0.45
    alpha = 0.6

    [theory]                    # granvisc sweep
    thermostat = "driven"       # or "free"
    cumulants = true            # or false, or an integer K (a_2..a_K of the homogeneous state, K <= 5)
    sonine = 1                  # Sonine order 1..6, or "auto" (then the columns sonine, truncation_error)
    rtol = 1e-4                 # tolerance of sonine = "auto"
    chunk = 20000               # grid points per task

(Other clients register their own tables, e.g. ``[esmc]``, the simulation settings of ``esmc.sweep``.)

The theory sweep (:func:`theory_sweep`) evaluates
:func:`granvisc.shear_viscosity` on chunks of the grid: a task is a chunk,
not a point, since one vectorized call costs microseconds per point.  The
Mixture arrays of the whole grid are built (and validated) once, by the
process that drives the sweep; each chunk is a slice of them; the engine
(``granvisc._engine.choose``: Numba from ``AUTO_NUMBA_MIN_COST``, 64 binary
points) is chosen once for the whole grid, so that the chunked sweep gives bit
for bit the numbers of one call on the whole grid.
"""

from __future__ import annotations

import math
import tempfile

import numpy as np

from runkit import keys as _keys
from runkit import store as _store
from runkit import tables as _tables
from runkit import tasks as _tasks
from runkit.canonical import canonical
from runkit.spec import SpecFormat

from . import __version__
from . import defaults as _defaults
from . import fields as _fields
from . import status as _st
from .mixture import Mixture
from .validate import strict_bool

parse_bool = strict_bool  #: the strict yes/no parser of spec entries (see :func:`granvisc.validate.strict_bool`)

__all__ = [
    "SpecError",
    "SHORTHAND",
    "parse_param",
    "values_of",
    "load_spec",
    "grid_points",
    "merge_mixture",
    "theory_sweep",
    "theory_grid",
    "write_table",
    "ResultStore",
    "MARKER",
    "SPEC",
    "check_output_dir",
    "provenance",
    "run_tasks",
    "INSTALL_EXTRA",
    "COLUMNS",
    "DEFAULT_CHUNK",
    "MAX_GRID_POINTS",
    "MIXTURE_KEYS",
    "strict_bool",
    "parse_bool",
    "check_grid_size",
]

#: Theory outputs in the table (:data:`granvisc.fields.COLUMNS`; per species: gamma_i, c_i, eta_kinetic_i).
COLUMNS = _fields.COLUMNS
#: Binary-shorthand parameters (always present as table columns of a binary sweep).
SHORTHAND = ("mass_ratio", "size_ratio", "x1", "phi", "alpha")
#: Parameters of the per-species form that may be held fixed.
EXPLICIT = ("masses", "diameters", "fractions")
#: Grid points per theory task (``granvisc.defaults.CHUNK``).
DEFAULT_CHUNK = _defaults.CHUNK
#: Keys a ``[run]`` table may have (where a sweep runs).
RUN_KEYS = ("workers", "scheduler", "dask_local", "results")
#: Keys a ``[mixture]`` table may have (the :class:`granvisc.Mixture` arguments a sweep takes).
MIXTURE_KEYS = ("mass_ratio", "size_ratio", "x1", "masses", "diameters", "fractions", "phi", "alpha", "alpha_ij",
                "contact", "reference", "dimension")
#: Most points one sweep may have (a grid, or one swept parameter's NUM).  The theory sweep holds
#: the whole grid in memory, ~200 bytes per binary point (parameters, chi_ij, alpha_ij, outputs):
#: 2e7 points are ~4 GB.  Larger grids are refused before anything is allocated; split them.
MAX_GRID_POINTS = 20_000_000


class SpecError(ValueError):
    """A sweep specification (file or flags) that cannot be run; the message names the entry."""


#: The file that marks a results folder of a sweep (the same for granvisc and esmc, as the folders on disk have it).
MARKER = ".granvisc-results"
#: How the errors of a missing optional dependency (Dask, pyarrow) say to install it.
INSTALL_EXTRA = "pip install 'granvisc[dask]'"


class ResultStore(_store.ResultStore):
    """The results folder of a sweep (:class:`runkit.store.ResultStore`, marked by :data:`MARKER`)."""

    MARKER = MARKER
    OWNER = "granvisc"


def check_output_dir(path, label: str = "results folder"):
    """Check, before any work, that ``path`` can serve as a results folder (:func:`runkit.store.check_output_dir`)."""
    return _store.check_output_dir(path, label, store=ResultStore)


def provenance() -> dict:
    """granvisc's version, the git revision of its checkout, Python, numpy, numba (stored with every result)."""
    return _keys.provenance({"granvisc_version": __version__}, source=__file__)


def run_tasks(tasks, store, **kw):
    """:func:`runkit.tasks.run_tasks` with granvisc's provenance and install hint (keywords as there)."""
    kw.setdefault("dask_install", INSTALL_EXTRA)
    if kw.get("provenance_info") is None:
        kw["provenance_info"] = provenance()
    return _tasks.run_tasks(tasks, store, **kw)


# -------------------------------------------------------------- values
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


def _finite(text) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"not finite: {text!r}")
    return v


def check_grid_size(n: int, what: str = "the grid") -> None:
    """Raise :class:`SpecError` if ``n`` points exceed :data:`MAX_GRID_POINTS` (before anything is allocated)."""
    if n > MAX_GRID_POINTS:
        raise SpecError(f"{what} has {n:.3g} points, more than the limit of {MAX_GRID_POINTS:.3g} "
                        "(granvisc.sweep.MAX_GRID_POINTS); split the sweep into several")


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


#: The format of a sweep specification file: its top-level entries (in the order of the messages) and checks.
#: Another client (``esmc.sweep``) extends a copy of it with its own table.
SPEC = SpecFormat(SpecError)
for _name, _kind in (("out", "any"), ("seed", "any"), ("mixture", "table"), ("grid", "table"), ("points", "any"),
                     ("theory", "table"), ("run", "table")):
    SPEC.register(_name, _kind)
del _name, _kind


@SPEC.check
def _check_spec(spec: dict, path) -> None:
    """The entries of the tables of this module (and the ``grid`` values as arrays)."""
    if "run" in spec:
        bad = set(spec["run"]) - set(RUN_KEYS)
        if bad:
            raise SpecError(f"{path}: unknown [run] entries {sorted(bad)}; allowed: {', '.join(RUN_KEYS)}")
    if "points" in spec and (not isinstance(spec["points"], list) or not all(isinstance(p, dict) for p in spec["points"])):
        raise SpecError(f"{path}: points must be an array of tables ([[points]])")
    bad = set(spec.get("mixture", {})) - set(MIXTURE_KEYS)
    if bad:
        raise SpecError(f"{path}: unknown [mixture] entries {sorted(bad)}; allowed: {', '.join(MIXTURE_KEYS)}")
    for k in ("out", "results"):
        v = spec.get(k) if k == "out" else spec.get("run", {}).get(k)
        if v is not None and (not isinstance(v, str) or not v):
            raise SpecError(f"{path}: {k} must be a file name (a non-empty string); got {v!r}")
    spec["grid"] = {k: values_of(k, v) for k, v in spec.get("grid", {}).items()}


def load_spec(path, tables=()) -> dict:
    """Read a TOML sweep specification (:data:`SPEC`); returns it as a dict (``grid`` values as arrays).

    ``tables`` names more top-level tables to accept (another program's, which the caller then
    refuses with a pointer to that program); they are placed before ``[run]``.

    Raises
    ------
    SpecError
        For a missing file, bad TOML, or unknown tables/keys (named).
    """
    return (SPEC.extended(*tables, before="run") if tables else SPEC).load(path)


PER_SPECIES = ("masses", "diameters", "fractions")
BINARY = ("mass_ratio", "size_ratio", "x1")


def merge_mixture(spec_mixture: dict, args) -> dict:
    """The fixed mixture of a sweep: a spec's ``[mixture]`` table, overridden by command-line flags.

    ``args`` is an argparse namespace; every one of its mixture attributes that is not
    None overrides the spec.  A per-species flag (masses, diameters, fractions)
    drops the spec's binary shorthand, and a shorthand flag drops the spec's
    per-species lists, so that the two forms never mix.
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


# --------------------------------------------------------- theory sweep
def _flat_mixture(base: dict, grid: dict):
    """The Mixture of the whole grid (validated once) and its flattened arrays."""
    unknown = set(base) - set(MIXTURE_KEYS)
    if unknown:
        raise SpecError(f"unknown mixture parameters {sorted(unknown)}; allowed: {', '.join(MIXTURE_KEYS)}")
    check_grid_size(_grid_size(grid))
    names = list(grid)
    for n in names:
        if n in base and n not in SHORTHAND:
            raise SpecError(f"{n} cannot be swept")
    explicit = any(k in base for k in EXPLICIT)
    allowed = ("phi", "alpha") if explicit else SHORTHAND
    for n in names:
        if n not in allowed:
            raise SpecError(
                f"sweep parameter {n!r} is not available with "
                f"{'masses/diameters/fractions' if explicit else 'the binary shorthand'}; allowed: {', '.join(allowed)}"
            )
    mesh = np.meshgrid(*[np.asarray(grid[n], float) for n in names], indexing="ij") if names else []
    kw = dict(base)
    for n, g in zip(names, mesh):
        kw[n] = g.reshape(-1)
    mix = Mixture(**kw)
    N, s = mix.size, mix.s
    arrays = dict(
        phi=np.ascontiguousarray(np.broadcast_to(mix.phi, mix.shape).reshape(N)),
        masses=np.ascontiguousarray(mix.masses.reshape(N, s)),
        diameters=np.ascontiguousarray(mix.diameters.reshape(N, s)),
        fractions=np.ascontiguousarray(mix.fractions.reshape(N, s)),
        alpha_ij=np.ascontiguousarray(mix.alpha_ij.reshape(N, s, s)),
    )
    params = {}
    if explicit:
        for k in EXPLICIT:
            a = arrays[k]
            for i in range(s):
                params[f"{k}_{i + 1}"] = a[:, i].copy()
        for k in ("phi", "alpha"):
            if k in kw:
                params[k] = np.broadcast_to(np.asarray(kw[k], float), (N,)).copy()
    else:
        for k in SHORTHAND:
            v = kw.get(k, _defaults.SHORTHAND.get(k))
            params[k] = np.broadcast_to(np.asarray(v, float), (N,)).copy()
    return mix, arrays, params


_CHUNK_ARRAYS = (*COLUMNS, "gamma", "c", "eta_kinetic_species", "status", "sonine", "truncation_error")


def _check_chunk(task, result) -> None:
    """A stored block must be the result of ``task``: every column, of the task's length and species count."""
    n = int(task.weight)
    s = task.args["masses"].shape[-1]
    for k in _CHUNK_ARRAYS:
        v = result.get(k)
        if not isinstance(v, np.ndarray):
            raise ValueError(f"column {k!r} is missing")
        want = (n, s) if k in ("gamma", "c", "eta_kinetic_species") else (n,)
        if v.shape != want or v.dtype.kind not in ("f" if k not in ("status", "sonine") else "iu"):
            raise ValueError(f"column {k!r} has shape {v.shape} and type {v.dtype}, expected {want}")


def _theory_chunk(phi, masses, diameters, fractions, alpha_ij, reference, contact, thermostat, cumulants, engine,
                  sonine=1, rtol=None, dimension=3):
    """One task of the theory sweep: :func:`granvisc.shear_viscosity` on a slice of the grid (worker side)."""
    from .viscosity import SONINE_RTOL, shear_viscosity

    mix = Mixture(phi=phi, masses=masses, diameters=diameters, fractions=fractions, alpha_ij=alpha_ij,
                  reference=tuple(reference), contact=contact, dimension=dimension)
    r = shear_viscosity(mix, thermostat=thermostat, cumulants=cumulants, engine=engine, on_failure="nan",
                        sonine=sonine, rtol=SONINE_RTOL if rtol is None else rtol)
    out = {k: np.asarray(getattr(r, k), float).reshape(-1) for k in COLUMNS}
    out["gamma"] = np.asarray(r.gamma, float).reshape(mix.size, mix.s)
    out["c"] = np.asarray(r.c, float).reshape(mix.size, mix.s)
    out["eta_kinetic_species"] = np.asarray(r.eta_kinetic_species, float).reshape(mix.size, mix.s)
    out["status"] = np.asarray(r.status, np.int64).reshape(-1)
    out["sonine"] = np.asarray(r.sonine, np.int64).reshape(-1)
    te = r.truncation_error  # None at a fixed N = 1: not estimated (NaN in the table)
    out["truncation_error"] = (np.full(mix.size, np.nan) if te is None else np.asarray(te, float).reshape(-1))
    return out


def theory_sweep(base: dict, grid: dict, *, thermostat: str = _defaults.THERMOSTAT,
                 cumulants: bool | int = _defaults.CUMULANTS, sonine=_defaults.SONINE, rtol: float | None = None,
                 chunk: int = DEFAULT_CHUNK, results_dir=None, workers: int | None = None,
                 scheduler: str | None = None, dask_local: int | None = None, progress=False):
    """Evaluate the theory on the outer product of ``grid`` (name -> values), other inputs from ``base``.

    Parameters
    ----------
    base : dict
        Fixed :class:`granvisc.Mixture` arguments (binary shorthand, or
        ``masses``/``diameters``/``fractions``; ``phi``; ``alpha``; ``contact`` as a name).
    grid : dict
        Swept parameters (``mass_ratio, size_ratio, x1, phi, alpha``; with the
        per-species form only ``phi, alpha``) -> 1-d values; the first varies slowest.
    thermostat : {"driven", "free"}
    cumulants : bool or int
        As :func:`granvisc.shear_viscosity` (an integer K: a_2..a_K of the homogeneous state).
    sonine : int or "auto"
        Sonine order (:func:`granvisc.shear_viscosity`); the table's ``sonine`` column is the
        order used per point and ``truncation_error`` the relative change from the order
        before (NaN at a fixed order 1, where it is not estimated).
    rtol : float, optional
        Tolerance of ``sonine="auto"`` (default ``granvisc.viscosity.SONINE_RTOL``).
    chunk : int
        Grid points per task (>= 1).
    results_dir : path-like, optional
        Where the per-chunk results go (a restarted sweep reuses them); default:
        a temporary directory, removed afterwards.
    workers : int, optional
        Local worker processes.  Default: the chunks run one after the other in
        this process, where the Numba kernel already uses all cores (a process
        pool only adds its start-up and the transfer of the chunks: 1e6 points
        take 3.8 s in process, 7.8 s in a pool of 2, on 2 cores).
    scheduler, dask_local, progress
        See :func:`runkit.tasks.run_tasks`.

    Returns
    -------
    table : dict
        1-d columns: the parameters, the outputs of :func:`granvisc.shear_viscosity`
        (reduced units (60)-(61); per species ``gamma_1``, ``c_1``, ``eta_kinetic_1``, ...),
        ``sonine``, ``truncation_error``, ``thermostat``, ``cumulants``, ``status``, ``status_text`` and provenance
        (``granvisc_version``, ``git_revision``).  No physical solution: NaN.
    stats : runkit.tasks.RunStats

    Raises
    ------
    ValueError
        For bad mixture input (named by :class:`granvisc.Mixture`), a parameter
        that cannot be swept, ``chunk < 1``, a bad thermostat.
    """
    from . import _engine
    from .viscosity import SONINE_RTOL, THERMOSTATS, _cumulant_order, check_sonine

    if not isinstance(thermostat, str) or thermostat not in THERMOSTATS:
        raise ValueError(f"thermostat must be one of {sorted(THERMOSTATS)}; got {thermostat!r}")
    if _cumulant_order(cumulants):
        from .sonine import _order_of

        cumulants = _order_of(cumulants)
        if cumulants == 2:
            cumulants = True
    else:
        cumulants = strict_bool(cumulants, "cumulants", strings=False)
    sonine, rtol = check_sonine(sonine, SONINE_RTOL if rtol is None else rtol)
    if isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ValueError(f"chunk must be an integer >= 1 (grid points per task); got {chunk!r}")
    contact = base.get("contact")
    if contact is not None and not isinstance(contact, str):
        raise SpecError("a sweep takes the contact model by name (e.g. 'carnahan-starling')")
    mix, arrays, params = _flat_mixture(base, grid)
    N = mix.size
    engine = _engine.choose("auto", N, mix.s)
    spec_key = canonical({
        "kind": "granvisc-theory", "version": __version__, "base": base,
        "grid": {k: np.asarray(v, float).tolist() for k, v in grid.items()},
        "thermostat": thermostat, "cumulants": cumulants, "chunk": int(chunk), "engine": engine,
        # only beyond the first Sonine approximation (the keys of first-Sonine sweeps are unchanged)
        **({"sonine": sonine, "rtol": rtol} if sonine != 1 else {}),
    })
    tasks = []
    bounds = [(lo, min(lo + chunk, N)) for lo in range(0, N, chunk)]
    for i, (lo, hi) in enumerate(bounds):
        args = {k: v[lo:hi] for k, v in arrays.items()}
        args.update(reference=list(mix.reference), contact=contact, thermostat=thermostat, cumulants=cumulants,
                    engine=engine, sonine=sonine, rtol=rtol)
        if mix.dimension != 3:  # (the tasks of 3-d sweeps are as before)
            args["dimension"] = mix.dimension
        tasks.append(_tasks.Task(key=_keys.key_of({**spec_key, "chunk_index": i}), func="granvisc.sweep:_theory_chunk",
                                 args=args, cost=hi - lo, weight=hi - lo))
    prov = provenance()
    with tempfile.TemporaryDirectory(prefix="granvisc-sweep-") as tmp:
        store = ResultStore(tmp if results_dir is None else results_dir)
        if workers is None and scheduler is None and dask_local is None:
            workers = 1  # in this process, all Numba threads
        run = dict(workers=workers, scheduler=scheduler, dask_local=dask_local, progress=progress,
                   desc="granvisc sweep", provenance_info=prov, validate=_check_chunk)
        stats = run_tasks(tasks, store, **run)
        parts = {}
        for attempt in range(2):  # a block removed or damaged meanwhile (another writer): computed once more
            missing = []
            for t in tasks:
                if t.key in parts:
                    continue
                try:
                    part = store.load(t.key)
                    _check_chunk(t, part[0])
                    parts[t.key] = part
                except Exception:  # noqa: BLE001
                    missing.append(t)
            if not missing:
                break
            if attempt == 0:
                run_tasks(missing, store, **{**run, "progress": False})
        else:
            raise RuntimeError(f"the results of {len(missing)} block(s) in {store.directory} were removed or damaged "
                               "while the sweep ran (another process writing the same results folder?)")
        parts = [parts[t.key] for t in tasks]
    res = {k: np.concatenate([p[0][k] for p in parts]) if parts else np.zeros(0) for k in _CHUNK_ARRAYS}
    revs = sorted({p[1].get("git_revision", "unknown") for p in parts})
    table = dict(params)
    if mix.dimension != 3:
        table["dimension"] = np.full(N, mix.dimension, dtype=np.int64)
    for k in COLUMNS:
        table[k] = res[k]
    for i in range(mix.s):
        table[f"gamma_{i + 1}"] = res["gamma"][:, i]
        table[f"c_{i + 1}"] = res["c"][:, i]
        table[f"eta_kinetic_{i + 1}"] = res["eta_kinetic_species"][:, i]
    table["sonine"] = res["sonine"].astype(np.int64)
    table["truncation_error"] = res["truncation_error"]
    table["thermostat"] = np.full(N, thermostat, dtype=object)
    table["cumulants"] = np.full(N, cumulants)
    table["status"] = res["status"].astype(np.int64)
    texts = {int(c): _st.describe(c) for c in np.unique(table["status"])}
    table["status_text"] = np.array([texts[c] for c in table["status"].tolist()], dtype=object)
    table["granvisc_version"] = np.full(N, __version__, dtype=object)
    table["git_revision"] = np.full(N, ";".join(revs) if revs else prov["git_revision"], dtype=object)
    return table, stats


def theory_grid(base: dict, params: dict, thermostat=_defaults.THERMOSTAT, cumulants=_defaults.CUMULANTS,
                sonine=_defaults.SONINE, rtol=None) -> dict:
    """The table of :func:`theory_sweep` computed in this process (no pool, no result files)."""
    table, _ = theory_sweep(base, params, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol,
                            chunk=max(1, _grid_size(params)), workers=1)
    return table


def _grid_size(grid) -> int:
    return int(math.prod(len(v) for v in grid.values())) if grid else 1


def write_table(table: dict, path, **kw):
    """Write a column dict as CSV (or Parquet, for a .parquet name), atomically; see :func:`runkit.tables.write_table`."""
    kw.setdefault("install", INSTALL_EXTRA)
    return _tables.write_table(table, path, **kw)
