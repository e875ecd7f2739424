"""ESMC sweeps: many parameter points x replicas, on the local cores or a Dask cluster.

The unit of work is a *block* of the replicas of one point
(:func:`esmc.api.simulate_block`): replica *r* of a point has the same random
stream, and so the same trajectory, whichever block or worker runs it, so the
point's estimates (:func:`esmc.api.combine`) are those of one
:func:`esmc.simulate` call with the same seed, bit for bit.  The engine is
:mod:`runkit` (:func:`runkit.tasks.run_tasks`): finished blocks are written as
they arrive to the results folder (one JSON file per block, keyed by a hash of
the point's mixture, the run settings, its seed and the block), a restarted
sweep skips them, and the points are assembled into one tidy table.  A sweep is
planned (:func:`plan_sweep`: every point validated, its blocks as tasks), run
(:func:`run_plan`) and assembled (:func:`assemble`); :func:`esmc_sweep` does the three.

Seeds.  Each point's seed is :func:`derive_seed` of the sweep seed and the
point's key (mixture and settings), so a point gets the same numbers in any
sweep that contains it, on any backend.

Specification (TOML, :data:`SPEC`: that of :mod:`runkit.sweepspec` for ``[mixture]``,
``[grid]``, ``[[points]]`` and ``[run]``, with the table ``[esmc]``)::

    seed = 1
    out = "esmc.csv"

    [mixture]
    mass_ratio = 4.0
    x1 = 0.5

    [grid]
    phi = [0.1, 0.2, 0.3]
    alpha = [0.9, 0.7]

    [esmc]                      # simulation settings (esmc.simulate's arguments)
    particles = 20000
    replicas = 8
    duration = 60.0
    burn_in = 5.0               # or "auto"
    h = 3e-3                    # or "auto"
    shear = 0.1                 # may also be swept ([grid] or [[points]])
    replicas_per_task = 2       # replicas per block (default: all of a point's)
    measure = ["eta", "gamma"]  # default: all diagnostics
    theory = true               # add the theory's values (granvisc) to the table

Example (Python)::

    from esmc.sweep import esmc_sweep
    table, stats = esmc_sweep([dict(mass_ratio=4, x1=0.5, phi=p, alpha=0.8) for p in (0.1, 0.2)],
                              settings=dict(particles=4000, replicas=4, duration=30), seed=1,
                              results_dir="sweep.parts")
"""

from __future__ import annotations

import dataclasses
import tempfile
import warnings

import numpy as np

import granvisc
from granvisc import defaults as _gdefaults
from runkit import keys as _keys
from runkit import store as _store
from runkit import sweepspec as _spec
from runkit import tables as _tables
from runkit import tasks as _tasks
from runkit.sweepspec import SpecError

from . import api as _api
from . import defaults as _defaults
from ._io import strict_bool

__all__ = ["esmc_sweep", "SETTINGS", "MIXTURE_KEYS", "point_key", "point_keys", "point_tasks", "assemble",
           "DEFAULT_SETTINGS", "SPEC", "SWEEPABLE", "SpecError", "ResultStore", "load_spec", "spec_points",
           "derive_seed", "SweepPlan", "plan_sweep", "run_plan", "write_table"]

#: Mixture arguments a point may give (granvisc.Mixture).
MIXTURE_KEYS = ("mass_ratio", "size_ratio", "x1", "masses", "diameters", "fractions", "phi", "alpha", "contact",
                "dimension")
#: Simulation settings (esmc.simulate's arguments); the first six may differ between points.
SETTINGS = ("shear", "particles", "replicas", "duration", "burn_in", "h", "estimator", "thermostat", "bins", "measure")
PER_POINT = ("shear", "particles", "replicas", "duration", "burn_in", "h")
#: Settings of a sweep unless given (esmc.simulate's defaults, ``esmc.defaults.RUN``).
DEFAULT_SETTINGS = dict(
    particles=_defaults.RUN["particles"], replicas=_defaults.RUN["replicas"], duration=_defaults.RUN["duration"],
    burn_in=_defaults.RUN["burn_in"], h=_defaults.RUN["h"], shear=list(_defaults.RUN["shear"]),
    estimator=_defaults.RUN["estimator"], thermostat=True, bins=None, measure=None,
)
#: The ``[esmc]`` table may also hold these (how the sweep runs, not what a point is).
SWEEP_OPTIONS = ("replicas_per_task", "theory")
#: Parameters a sweep may vary (``--param``, ``[grid]``): the binary shorthand, phi, alpha and per-point settings.
SWEEPABLE = _spec.SHORTHAND + ("shear", "particles", "duration", "replicas", "burn_in", "h")
#: The specification format of ``esmc sweep``: :data:`runkit.sweepspec.SPEC` with the ``[esmc]`` table (and
#: ``granvisc sweep``'s ``[theory]``, accepted here so that the command line can refuse it with a pointer).
SPEC = _spec.SPEC.extended("theory", "esmc", before="run")
#: Prefix of the text hashed into a point's seed (:func:`derive_seed`; fixed: part of every seed).
SEED_SALT = "granvisc-sweep-seed"


def load_spec(path) -> dict:
    """Read a TOML sweep specification (:data:`SPEC`, :mod:`runkit.sweepspec`)."""
    return SPEC.load(path)


class ResultStore(_store.ResultStore):
    """The results folder of a sweep (:class:`runkit.store.ResultStore`, marked as granvisc sweep's are)."""

    MARKER = _gdefaults.RESULTS_MARKER
    OWNER = "granvisc"


def write_table(table: dict, path, **kw):
    """Write a column dict as CSV (and Parquet where pyarrow is installed), atomically (:func:`runkit.tables.write_table`)."""
    kw.setdefault("install", _gdefaults.INSTALL_EXTRA)
    return _tables.write_table(table, path, **kw)


def _provenance() -> dict:
    """granvisc's version, the git revision of the checkout, Python, numpy, numba (stored with every block)."""
    return _keys.provenance({"granvisc_version": granvisc.__version__}, source=__file__)


def derive_seed(sweep_seed: int, key: str) -> int:
    """The seed of the point ``key`` in a sweep seeded with ``sweep_seed``, in [0, 2**63).

    :func:`runkit.keys.derive_seed` with ``SEED_SALT``: the seeds of existing sweeps are unchanged.
    """
    return _keys.derive_seed(sweep_seed, key, SEED_SALT)


def spec_points(spec: dict, flags=None, params=()) -> list[dict]:
    """The points of a sweep: ``[mixture]`` overridden by ``flags``; ``[grid]`` and ``params``; ``[[points]]``.

    Parameters
    ----------
    spec : dict
        A specification (:func:`load_spec`; ``{}`` for none).
    flags : argparse.Namespace, optional
        Mixture flags (those not None override the spec, :func:`runkit.sweepspec.merge_mixture`).
    params : iterable of str
        ``NAME=START:STOP:NUM`` or ``NAME=v1,v2,...`` (NAME in :data:`SWEEPABLE`), each at most once.

    Raises
    ------
    ValueError
        For a bad parameter (named); ``particles``/``replicas`` that are not integers.
    """
    base = _spec.merge_mixture(spec.get("mixture", {}), flags)
    grid = dict(spec.get("grid", {}))
    parsed = [_spec.parse_param(text, SWEEPABLE) for text in params or []]
    names = [n for n, _ in parsed]
    if len(set(names)) != len(names):
        raise ValueError("each --param may appear once")
    grid.update(dict(parsed))
    points = _spec.grid_points(base, grid, spec.get("points", ()))
    for p in points:
        for k in ("particles", "replicas"):
            if k in p:
                v = p[k]
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not float(v).is_integer():
                    raise ValueError(f"{k} must be an integer; got {v!r}")
                p[k] = int(v)
    return points


def _real(v, name):
    if isinstance(v, (bool, np.bool_, str, bytes)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number; got {v!r}")
    return v


def _check_mixture_value(k, v):
    """Numbers where numbers are meant (a string "0.2" or a bool is an error naming the parameter)."""
    if k == "contact":
        return
    if k in ("masses", "diameters", "fractions"):
        if isinstance(v, (str, bytes)) or not hasattr(v, "__len__"):
            raise ValueError(f"{k} must be a list of numbers; got {v!r}")
        for i, x in enumerate(v):
            _real(x, f"{k}[{i}]")
    else:
        _real(v, k)


def _split(point: dict, settings: dict):
    """A point -> (mixture kwargs, simulation settings)."""
    mix, sim = {}, dict(settings)
    for k, v in point.items():
        if k in MIXTURE_KEYS:
            _check_mixture_value(k, v)
            mix[k] = v
        elif k in PER_POINT:
            sim[k] = v
        else:
            raise ValueError(
                f"a sweep point may give mixture parameters ({', '.join(MIXTURE_KEYS)}) or per-point settings "
                f"({', '.join(PER_POINT)}); got {k!r}"
            )
    if "measure" in sim and sim["measure"] is not None and not isinstance(sim["measure"], str):
        if not isinstance(sim["measure"], (list, tuple)):
            raise ValueError(f"measure must be a diagnostic's name or a list of names (esmc.DIAGNOSTICS); "
                             f"got {sim['measure']!r}")
        sim["measure"] = list(sim["measure"])
    for k in ("phi", "alpha"):
        if k not in mix:
            raise ValueError(
                f"a sweep point has no {k}: give --{k}, {k} in the spec's [mixture], or sweep it (--param {k}=...)"
            )
    if "thermostat" in sim:
        sim["thermostat"] = strict_bool(sim["thermostat"], "thermostat")
    return mix, sim


def _mixture(mix_kw):
    import granvisc

    return granvisc.Mixture(**mix_kw)


def point_key(mixture, sim: dict) -> str:
    """Hash of what a point's result depends on: the mixture (with its chi_ij), the settings, esmc's version."""
    return _keys.key_of({"kind": "esmc-point", "esmc": _api.VERSION, "mixture": _api.mixture_params(mixture),
                           "settings": sim})


def point_keys(points, settings=None) -> list[str]:
    """The keys (``key`` column of :func:`esmc_sweep`'s table) of ``points`` under ``settings``."""
    sim_settings = {**DEFAULT_SETTINGS, **(settings or {})}
    out = []
    for p in points:
        mix_kw, sim = _split(p, sim_settings)
        out.append(point_key(_mixture(mix_kw), sim))
    return out


def _cost(mixture, sim, nrep):
    """Relative cost of a block: particles x replicas x collisions per particle (dearest first)."""
    from .state import build_system

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = build_system(mixture, int(sim["particles"]))
    return float(sim["particles"]) * nrep * float(sim["duration"]) * float(np.mean(system.collision_frequency()))


def point_tasks(point: dict, settings: dict, sweep_seed: int, replicas_per_task=None, max_steps=None):
    """The tasks (replica blocks) of one point; returns ``(key, seed, mixture kwargs, settings, tasks)``.

    The point's inputs are validated here, in the process that drives the sweep
    (:func:`esmc.api.plan`; its warnings are issued here once).
    """
    mix_kw, sim = _split(point, settings)
    mixture = _mixture(mix_kw)
    _api.plan(mixture, particles=sim["particles"], replicas=sim["replicas"], seed=0, shear=sim["shear"],
              duration=sim["duration"], burn_in=sim["burn_in"], h=sim["h"], estimator=sim["estimator"],
              thermostat=sim["thermostat"], bins=sim["bins"], measure=sim["measure"], max_steps=max_steps)
    key = point_key(mixture, sim)
    seed = derive_seed(sweep_seed, key)
    R = int(sim["replicas"])
    if replicas_per_task is not None and (isinstance(replicas_per_task, bool) or not isinstance(
            replicas_per_task, (int, np.integer)) or replicas_per_task < 1):
        raise ValueError(f"replicas_per_task must be an integer >= 1; got {replicas_per_task!r}")
    k = R if replicas_per_task is None else int(replicas_per_task)
    extra = {} if max_steps is None else {"max_steps": int(max_steps)}  # not part of the keys: it changes no number
    tasks = []
    for a in range(0, R, k):
        b = min(a + k, R)
        tasks.append(_tasks.Task(
            key=_keys.key_of({"point": key, "seed": seed, "block": [a, b]}),
            func="esmc.sweep:_run_block",
            args={"mixture": mix_kw, "settings": sim, "seed": seed, "block": [a, b], **extra},
            cost=_cost(mixture, sim, b - a),
            weight=(b - a) / R,
        ))
    return key, seed, mix_kw, sim, tasks


def _run_block(mixture, settings, seed, block, max_steps=None):
    """Worker side: one replica block (inputs were validated, and warned about, by the client)."""
    mix = _mixture(mixture)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", _api.EsmcWarning)
        return _api.simulate_block(mix, block=block, seed=seed, max_steps=max_steps, **settings)


def _err(x):
    return float("nan") if x is None else float(x)


def assemble(points_info, store, *, sweep_seed, theory=True) -> tuple[dict, list]:
    """The tidy table of finished points (one row each) and their :class:`esmc.SimulationResult`."""
    import granvisc

    rows, results = [], []
    for key, seed, mix_kw, sim, tasks in points_info:
        mixture = _mixture(mix_kw)
        loaded = [store.load(t.key) for t in tasks]
        blocks = [r for r, _ in loaded]
        metas = [m for _, m in loaded]
        th_ok = theory
        try:
            res = _api.combine(mixture, blocks, theory=theory)
        except granvisc.NoPhysicalSolution:
            res = _api.combine(mixture, blocks, theory=False)
            th_ok = False
        results.append(res)
        row = {}
        s = mixture.s
        if "masses" in mix_kw or "diameters" in mix_kw or "fractions" in mix_kw:
            for name, arr in (("masses", mixture.masses), ("diameters", mixture.diameters),
                              ("fractions", mixture.fractions)):
                for i in range(s):
                    row[f"{name}_{i + 1}"] = float(np.asarray(arr).reshape(-1)[i])
        else:
            for k in ("mass_ratio", "size_ratio", "x1"):  # granvisc.Mixture's values where a point gives none
                row[k] = float(mix_kw.get(k, _gdefaults.SHORTHAND[k]))
        dim = getattr(mixture, "dimension", 3)
        if dim != 3:  # a column for disks only: the tables of 3-d sweeps are unchanged
            row["dimension"] = int(dim)
        row["phi"] = float(np.asarray(mixture.phi).reshape(-1)[0])
        row["alpha"] = float(mix_kw["alpha"]) if "alpha" in mix_kw else float("nan")
        p = res.params
        row["shear"] = float(p["shear"][0]) if len(p["shear"]) == 1 else float("nan")
        row["particles"] = int(p["particles"])
        row["replicas"] = int(p["replicas"])
        row["duration"] = float(p["duration"])
        row["burn_in"] = float(p["burn_in"])
        row["h"] = float(p["h"])
        for name in ("eta", "eta_kinetic", "eta_collisional"):
            row[name] = _err(getattr(res, name))
            row[f"{name}_err"] = _err(getattr(res, f"{name}_stderr"))
        ci = res.eta_ci95 or [None, None]
        row["eta_ci95_lo"], row["eta_ci95_hi"] = _err(ci[0]), _err(ci[1])
        row["eta_bias_removed"] = _err(res.eta_bias)
        row["estimator"] = res.estimator
        row["a_star"] = res.a_star
        for i in range(s):
            row[f"gamma_{i + 1}"] = float(res.gamma[i])
            row[f"gamma_{i + 1}_err"] = float(res.gamma_stderr[i])
        for i in range(s):
            row[f"c_{i + 1}"] = float("nan") if res.c is None else float(res.c[i])
            row[f"c_{i + 1}_err"] = float("nan") if res.c_stderr is None else float(res.c_stderr[i])
        for name in ("zeta", "pressure"):
            row[name] = _err(getattr(res, name))
            row[f"{name}_err"] = _err(getattr(res, f"{name}_stderr"))
        row["collisions_per_particle"] = res.collisions_per_particle
        row["bound_raises"] = res.bound_raises
        row["clipped_fraction"] = res.clipped_fraction
        row["collision_fraction"] = res.collision_fraction
        row["relaxation_time"] = res.relaxation_time
        th = res.theory if th_ok and res.theory else {}
        for name in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
            row[f"{name}_theory"] = float(th.get(name, float("nan")))
        for i in range(s):
            row[f"gamma_{i + 1}_theory"] = float(th["gamma"][i]) if "gamma" in th else float("nan")
            row[f"c_{i + 1}_theory"] = float(th["c"][i]) if "c" in th else float("nan")
        row["wall_seconds"] = res.wall_seconds
        row["seed"] = int(seed)
        row["sweep_seed"] = int(sweep_seed)
        row["key"] = key
        row["esmc_version"] = f"{granvisc.__version__} (state layout {_api.VERSION})"
        row["granvisc_version"] = metas[0].get("granvisc_version", granvisc.__version__)
        row["git_revision"] = ";".join(sorted({m.get("git_revision", "unknown") for m in metas}))
        rows.append(row)
    cols = []
    for r in rows:
        for c in r:
            if c not in cols:
                cols.append(c)
    table = {c: [r.get(c) for r in rows] for c in cols}
    return table, results


def esmc_sweep(points, *, settings=None, seed: int = _defaults.SWEEP_SEED, replicas_per_task=None, results_dir=None, workers=None,
               scheduler=None, dask_local=None, progress=False, theory: bool = True):
    """Simulate every point (replica blocks as tasks) and return the tidy table.

    Parameters
    ----------
    points : list of dict
        Each: :class:`granvisc.Mixture` arguments (binary shorthand or
        ``masses``/``diameters``/``fractions``, ``phi``, ``alpha``), and optionally
        per-point settings (``shear``, ``particles``, ``replicas``, ``duration``,
        ``burn_in``, ``h``).  Equal points are simulated once.
    settings : dict, optional
        :func:`esmc.simulate` arguments for every point (:data:`DEFAULT_SETTINGS`
        for the rest): ``particles, replicas, duration, burn_in, h, shear,
        estimator, thermostat, bins, measure``.
    seed : int
        Sweep seed; each point's seed is derived from it and the point's key.
    replicas_per_task : int, optional
        Replicas per task (default: all replicas of a point in one task).
    results_dir : path-like, optional
        Per-block results (kept; a restarted sweep reuses them); default: a
        temporary folder, removed afterwards.
    workers, scheduler, dask_local, progress
        See :func:`runkit.tasks.run_tasks`.
    theory : bool
        Add the theory's values (``*_theory`` columns; NaN where it has no solution).

    Returns
    -------
    table : dict
        Columns (one row per point, in the order of ``points``, duplicates once):
        parameters (``mass_ratio, size_ratio, x1`` or ``masses_i, diameters_i,
        fractions_i``; ``phi, alpha``), settings (``shear`` = a*(0), ``particles``,
        ``replicas``, ``duration``, ``burn_in``, ``h`` = nu dt), results with standard
        errors over replicas (``eta, eta_err, eta_kinetic, ..., gamma_i, gamma_i_err,
        c_i, c_i_err, zeta, zeta_err, pressure, pressure_err``), run diagnostics
        (``a_star``, ``collisions_per_particle``, ``bound_raises``, ``clipped_fraction``,
        ``collision_fraction``, ``relaxation_time``), theory (``*_theory``) and
        provenance (``wall_seconds``, ``seed``, ``sweep_seed``, ``key``, versions,
        ``git_revision``).  Reduced units (60)-(64).
    stats : runkit.tasks.RunStats

    Raises
    ------
    ValueError
        For a bad point or setting (named), before anything runs.
    """
    plan = plan_sweep(points, settings, seed=seed, replicas_per_task=replicas_per_task)
    with tempfile.TemporaryDirectory(prefix="esmc-sweep-") as tmp:
        store = ResultStore(tmp if results_dir is None else results_dir)
        stats = run_plan(plan, store, workers=workers, scheduler=scheduler, dask_local=dask_local, progress=progress)
        table, _ = assemble(plan.points, store, sweep_seed=seed, theory=theory)
    return table, stats


@dataclasses.dataclass
class SweepPlan:
    """The work of a sweep, validated (:func:`plan_sweep`).

    Attributes
    ----------
    points : list of tuple
        Per distinct point, in order: ``(key, seed, mixture kwargs, settings, tasks)`` (:func:`point_tasks`).
    tasks : list of runkit.tasks.Task
        The replica blocks of all points.
    seed : int
        The sweep seed.
    """

    points: list
    tasks: list
    seed: int

    def blocks_done(self, store) -> int:
        """How many of the plan's replica blocks are finished in ``store``."""
        return sum(1 for t in self.tasks if store.has(t.key))


def plan_sweep(points, settings=None, *, seed: int = _defaults.SWEEP_SEED, replicas_per_task=None,
               max_steps=None) -> SweepPlan:
    """Validate every point and setting and make the replica blocks (tasks) of a sweep; nothing runs.

    Parameters as :func:`esmc_sweep`; ``max_steps`` as :func:`esmc.simulate` (not part of the keys).
    Equal points are planned once.

    Raises
    ------
    ValueError
        For an unknown setting, a bad point (named), no points.
    """
    sim_settings = dict(DEFAULT_SETTINGS)
    for k, v in (settings or {}).items():
        if k not in SETTINGS:
            raise ValueError(f"unknown simulation setting {k!r}; allowed: {', '.join(SETTINGS)}")
        sim_settings[k] = v
    info, seen, tasks = [], set(), []
    for p in points:
        key, pseed, mix_kw, sim, ptasks = point_tasks(p, sim_settings, seed, replicas_per_task, max_steps=max_steps)
        if key in seen:
            continue
        seen.add(key)
        info.append((key, pseed, mix_kw, sim, ptasks))
        tasks.extend(ptasks)
    if not info:
        raise ValueError("the sweep has no points")
    return SweepPlan(info, tasks, seed)


def run_plan(plan: SweepPlan, store, *, workers=None, scheduler=None, dask_local=None, progress=False):
    """Compute the plan's blocks not yet in ``store`` (a :class:`ResultStore`); returns :class:`runkit.tasks.RunStats`.

    ``workers, scheduler, dask_local, progress``: see :func:`runkit.tasks.run_tasks`.  An interrupt keeps
    the finished blocks (:meth:`SweepPlan.blocks_done`).
    """
    return _tasks.run_tasks(plan.tasks, store, workers=workers, scheduler=scheduler, dask_local=dask_local,
                            progress=progress, desc="esmc sweep", dask_install=_gdefaults.INSTALL_EXTRA,
                            provenance_info=_provenance())


def settings_from_spec(table: dict) -> tuple[dict, dict]:
    """Split a spec's ``[esmc]`` table into (simulation settings, sweep options); unknown keys are errors."""
    sim, opts = {}, {}
    for k, v in table.items():
        if k in SETTINGS:
            if k == "measure" and not (isinstance(v, str) or (isinstance(v, list) and all(isinstance(n, str) for n in v))):
                raise ValueError(f"[esmc] measure must be a diagnostic's name or a list of names (esmc.DIAGNOSTICS); "
                                 f"got {v!r}")
            sim[k] = strict_bool(v, f"[esmc] {k}") if k == "thermostat" else v
        elif k in SWEEP_OPTIONS:
            opts[k] = strict_bool(v, f"[esmc] {k}") if k == "theory" else v
        else:
            raise ValueError(f"unknown [esmc] entry {k!r}; allowed: {', '.join(SETTINGS + SWEEP_OPTIONS)}")
    return sim, opts

