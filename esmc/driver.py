"""The simulation driver: the chunked run loop, its signals, threads, checkpoints and progress bar.

:func:`simulate` plans a run (:func:`esmc.planner.plan`), resumes it from its
checkpoint if asked, runs the kernel (:func:`esmc.advance.advance`) in chunks of
about ``CHUNK_SECONDS`` until every replica has done the planned steps, and
assembles the estimates (``esmc.result.assemble``).  Between chunks it saves
checkpoints, updates the progress bar, acts on SIGINT/SIGTERM (checkpoint, then
:class:`SimulationInterrupted`) and checks the time step against the collision
rate at the partial temperatures reached (:func:`esmc.rates.check_time_step`).
:func:`simulate_block` runs a block of the replicas of such a run (``esmc sweep``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import signal
import sys
import threading
import time
import warnings

import numpy as np

from . import _numba
from . import checkpoint as _ckpt
from . import defaults as _defaults
from .advance import advance
from .layout import IS_NBOUND, IS_NCAND, IS_NCOLL, IS_STEP
from .planner import DEFAULTS, check_memory, number, plan, threads_arg
from .rates import WARN_COLLISIONS_PER_STEP, candidates_per_step, check_time_step, measured_fraction
from .result import SimulationResult, assemble, jsonable, window_averages
from .state import EsmcWarning, make_config, new_state

__all__ = ["simulate", "simulate_block", "SimulationInterrupted", "CHUNK_SECONDS"]

#: Target wall time of one kernel call [s] (progress, Ctrl-C latency).
CHUNK_SECONDS = 0.2
#: Fewest steps of a chunk (see :func:`_execute`): a run of many replicas has longer chunks
#: (a signal is then acted on within a few seconds) rather than cache-cold ones.
MIN_CHUNK_STEPS = 256


class SimulationInterrupted(KeyboardInterrupt):
    """Raised when a run is stopped by SIGINT or SIGTERM; the state was checkpointed.

    Attributes
    ----------
    checkpoint : str or None
        Where the state was saved (``None`` if the run had no checkpoint file).
    steps_done, total_steps : int
    """

    def __init__(self, message, checkpoint=None, steps_done=0, total_steps=0):
        super().__init__(message)
        self.checkpoint = checkpoint
        self.steps_done = steps_done
        self.total_steps = total_steps


@dataclasses.dataclass
class RunProgress:
    """What the run loop found out while running (the plan, :class:`esmc.planner.RunPlan`, stays fixed).

    Attributes
    ----------
    collision_fraction : float
        Largest fraction of a species' particles colliding in one step, planned or seen
        at the partial temperatures reached [-].
    wall_seconds : float
        Wall time of the run so far, summed over resumed sessions [s].
    """

    collision_fraction: float
    wall_seconds: float = 0.0


# --------------------------------------------------------------- threads and signals
@contextlib.contextmanager
def _threads(n):
    old = _numba.get_threads()
    _numba.set_threads(n)
    try:
        yield
    finally:
        _numba.set_threads(old)


class _Terminate(Exception):
    pass


class _NotedSignal:
    """The first SIGINT/SIGTERM noted while the kernel runs (``signum`` None until one arrives)."""

    __slots__ = ("signum",)

    def __init__(self):
        self.signum = None

    def raise_if_noted(self):
        if self.signum == signal.SIGTERM:
            raise _Terminate()
        if self.signum is not None:
            raise KeyboardInterrupt()


@contextlib.contextmanager
def _deferred_signals():
    """Note SIGINT/SIGTERM while the run loop runs and act on them between kernel chunks (main thread only).

    An exception raised from a signal handler lands at whatever bytecode runs then: while the
    first chunk compiles that is inside Numba's compiler or an llvmlite finalizer, which prints
    an "Exception ignored ... Traceback" and can lose the interrupt.  The handler only notes
    the signal; the loop raises it at the next chunk boundary (a chunk lasts about
    ``CHUNK_SECONDS``), where the state is consistent and is saved.  A second signal of the
    same kind raises at once.
    """
    noted = _NotedSignal()
    if threading.current_thread() is not threading.main_thread():
        yield noted
        return

    def handler(signum, frame):
        if noted.signum == signum:
            noted.raise_if_noted()
        noted.signum = signum

    old_int = signal.signal(signal.SIGINT, handler)
    old_term = signal.signal(signal.SIGTERM, handler)
    try:
        yield noted
    finally:
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)


@contextlib.contextmanager
def signals_ignored():
    """Block SIGINT/SIGTERM while the final checkpoint is written (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old_int = signal.signal(signal.SIGINT, signal.SIG_IGN)
    old_term = signal.signal(signal.SIGTERM, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)


# --------------------------------------------------------------- the loop
def replica_configs(system, params, shears, run):
    """The kernel constants of each replica (:func:`esmc.state.make_config`), shape (R, NCF)."""
    return np.stack([make_config(system, float(a), params["h"], params["thermostat"], run.flags) for a in shears])


def run_kernel(system, cfg, state, run, nsteps):
    """Advance every replica of ``state`` by up to ``nsteps`` steps (not past ``run.total_steps``)."""
    with _numba.dynamic_schedule():
        advance(
            state.U, system.off, system.masses, system.pair, cfg, state.st, state.ist, state.carry, state.wmax,
            state.sums, state.rng, state.series, run.bin_steps, int(nsteps), run.total_steps,
        )


def _execute(system, params, run, cfg, state, *, threads, progress, checkpoint, checkpoint_every, wall_before):
    """Run the kernel in chunks until every replica has done the run's steps; returns the :class:`RunProgress`.

    Checkpoints (if ``checkpoint``), progress bar, SIGINT/SIGTERM, and the check of
    the collision fraction per step at the partial temperatures reached.
    """
    R = state.U.shape[0]
    total = run.total_steps
    h = params["h"]
    t_start = time.perf_counter()
    seen = RunProgress(collision_fraction=run.collision_fraction)

    def save():
        if checkpoint is not None:
            meta = {"params": params, "wall_seconds": wall_before + time.perf_counter() - t_start}
            _ckpt.save(checkpoint, state, meta)

    # first chunk size from the expected candidate count; then adapted to CHUNK_SECONDS
    cand_step = candidates_per_step(system, h)
    warned = run.collision_fraction > WARN_COLLISIONS_PER_STEP
    with _threads(threads):
        nthreads = _numba.get_threads()
        # a guess of the cost of one step of all replicas: 50 ns per candidate
        # and 1 us per replica-step, shared by the threads
        step_cost = R * (5e-8 * cand_step + 1e-6) / min(nthreads, R)
        # but never fewer than MIN_CHUNK_STEPS steps (or a 20th of the run): each chunk brings
        # every replica's particles back into the cache, which costs as much as ~100 steps of
        # a 10 000-particle replica; thousands of replicas would otherwise run 3x slower
        floor = max(1, min(MIN_CHUNK_STEPS, total // 20))
        chunk = max(floor, min(int(CHUNK_SECONDS / step_cost), total // 20))
        from tqdm import tqdm

        bar = tqdm(
            total=total, initial=int(state.ist[:, IS_STEP].min()), unit="step", disable=not progress,
            desc=f"esmc {R}x{system.N}", dynamic_ncols=True, leave=True,
        )
        last_save = time.perf_counter()
        next_check = 0.0
        first = True
        try:
            with _deferred_signals() as noted:
                while int(state.ist[:, IS_STEP].min()) < total:
                    noted.raise_if_noted()
                    done = int(state.ist[:, IS_STEP].min())
                    t0 = time.perf_counter()
                    run_kernel(system, cfg, state, run, chunk)
                    el = time.perf_counter() - t0
                    noted.raise_if_noted()
                    now = int(state.ist[:, IS_STEP].min())
                    bar.update(now - done)
                    if not first and el > 0:
                        chunk = max(floor, min(int(chunk * CHUNK_SECONDS / el) + 1, 4 * chunk))
                    first = False
                    # the time step against the collision rate at the partial temperatures reached: at
                    # most 10 % of the run's time (the check is O(replicas) Python, the chunks are
                    # ~CHUNK_SECONDS each), and always after the last chunk
                    if now >= total or time.perf_counter() >= next_check:
                        t_check = time.perf_counter()
                        frac = measured_fraction(system, state, h)
                        next_check = time.perf_counter() + 10.0 * (time.perf_counter() - t_check)
                        if math.isfinite(frac):
                            seen.collision_fraction = max(seen.collision_fraction, frac)
                            try:
                                warned = check_time_step(h, frac, after_steps=now, warn=not warned,
                                                         stacklevel=3) or warned
                            except ValueError:
                                bar.close()
                                raise
                    if checkpoint is not None and time.perf_counter() - last_save >= checkpoint_every:
                        save()
                        last_save = time.perf_counter()
        except (KeyboardInterrupt, _Terminate) as exc:
            bar.close()
            with signals_ignored():
                save()
            done = int(state.ist[:, IS_STEP].min())
            where = f"; state saved to {checkpoint}" if checkpoint else " (no checkpoint file)"
            kind = "SIGTERM" if isinstance(exc, _Terminate) else "interrupt"
            raise SimulationInterrupted(
                f"{kind} after {done} of {total} steps{where}", checkpoint=checkpoint, steps_done=done,
                total_steps=total,
            ) from None
        bar.close()
    seen.wall_seconds = wall_before + time.perf_counter() - t_start
    if checkpoint is not None:
        # the finished state, so that nothing is lost if the process dies while
        # the results are assembled or written; removed afterwards unless kept
        with signals_ignored():
            save()
    return seen


# --------------------------------------------------------------- runs and blocks
def simulate(
    mixture,
    *,
    particles: int = DEFAULTS["particles"],
    replicas: int = DEFAULTS["replicas"],
    seed: int = DEFAULTS["seed"],
    shear=DEFAULTS["shear"],
    duration: float = DEFAULTS["duration"],
    burn_in=DEFAULTS["burn_in"],
    h=DEFAULTS["h"],
    estimator: str = DEFAULTS["estimator"],
    threads: int | None = None,
    progress: bool = False,
    checkpoint: str | None = None,
    checkpoint_every: float = _defaults.CHECKPOINT_EVERY,
    resume: bool = False,
    keep_checkpoint: bool = False,
    theory: bool = True,
    thermostat: bool = True,
    bins: int | None = None,
    measure=None,
    max_steps: int | None = None,
) -> SimulationResult:
    """Simulate the driven granular mixture in uniform shear flow by ESMC (Section V).

    Parameters
    ----------
    mixture : granvisc.Mixture
        One parameter point (``mixture.size == 1``); its :math:`\\chi_{ij}` are used.  Its
        ``dimension`` is that of the simulation: 2 runs hard disks in the
        plane (:mod:`esmc.state`).
    particles : int
        Particles per replica :math:`N = \\sum_i N_i`, split as :math:`N_i\\approx x_iN`;
        every species needs at least 2 (a warning below 50).
    replicas : int
        Independent replicas (run in parallel); the standard errors come from
        their spread.
    seed : int
        Seed of the replicas' random streams, in [0, 2**63).  The same seed gives
        the same run, bit for bit, for any ``threads``.
    shear : float or sequence of float
        Initial reduced shear rate :math:`a^*(0) = a/\\nu(T(0))` [-] (0: homogeneous
        state).  A sequence runs replica *r* at ``shear[r % len(shear)]``
        (for ``estimator="extrapolate"``).  Default ``(0.1, 0.2)`` (``esmc.defaults``).
    duration : float
        Run length in collision times :math:`s = \\int\\nu dt` [-].
    burn_in : float or "auto"
        Initial part of the run left out of the averages [-, in units of :math:`1/\\nu`].
        ``"auto"`` (default): 5 times the slowest relaxation time of the species
        (``relaxation_times``; long for a heavy species among light ones), at least 5.
    h : float or "auto"
        Time step :math:`\\nu\\Delta t` [-], held fixed while :math:`T` grows (the paper:
        :math:`\\Delta t = 3\\times10^{-3}\\lambda_{11}/V_{01}(0)`, i.e. h = 1.7e-3 for one species,
        5.4e-3 at Fig. 5's point).  ``"auto"``: the largest h <= 3e-3 at which no species
        has more than 1 % of its particles colliding per step (at equal temperatures
        and at the theory's stationary :math:`T_i/T`).
    estimator : {"auto", "plateau", "extrapolate"}
        See :mod:`esmc.estimate`; ``"auto"`` (default): ``"extrapolate"`` for two or more
        shear rates, else ``"plateau"``.
    threads : int, optional
        Threads for the replica loop, from 1 to the number numba may use
        (``NUMBA_NUM_THREADS``, normally the cores); default: all.
    progress : bool
        Show a tqdm progress bar with ETA.
    checkpoint : str, optional
        Checkpoint file (``.npz``); written every ``checkpoint_every`` seconds,
        on SIGINT/SIGTERM and at the end.  ``None``: no checkpoints;
        ``"auto"``: :func:`default_checkpoint_path` of the run's parameters.
    checkpoint_every : float
        Seconds between checkpoints [s].
    resume : bool
        Continue from ``checkpoint`` if it exists (its parameters must match).
    keep_checkpoint : bool
        Keep the checkpoint after a finished run (default: removed).
    theory : bool
        Add the theory's values (:func:`esmc.theory.theory_values`).
    thermostat : bool
        Gaussian thermostat :math:`\\xi = \\zeta` (the paper's driven case).  ``False``
        runs without it (:math:`\\xi = 0`); only meaningful for elastic mixtures.
    bins : int, optional
        Number of time-series bins (default ``esmc.defaults.BINS``).
    measure : str or sequence of str, optional
        Diagnostics to measure, among ``DIAGNOSTICS`` (``"eta"``, ``"pressure"``,
        ``"zeta"``, ``"gamma"``, ``"c"``, ``"literal"``); default all.  The others are
        not computed (their per-candidate or per-collision work is skipped) and are
        ``None`` in the result.  The dynamics, and so every measured number, is the
        same bit for bit whatever is measured.
    max_steps : int, optional
        Most steps the run may plan, ``duration / h`` (default ``esmc.api.MAX_STEPS``, 1e7):
        a tiny ``h`` is refused with the valid range instead of running for days.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        For bad input: the mixture's own checks (granvisc), ``mixture.size != 1``,
        fewer than 2 particles in a species, a time step too large for the
        collision rate (also when that shows only during the run, at the partial
        temperatures reached), a run too short to measure anything, a checkpoint
        that belongs to another run, an unknown diagnostic.
    SimulationInterrupted
        On SIGINT (Ctrl-C) or SIGTERM, after checkpointing the state.
    RuntimeError
        If the simulation produced a non-finite number (never returned silently).

    Warns
    -----
    EsmcWarning
        A time step near the limit, a short window, a species with few particles,
        a burn-in or window short against the slowest relaxation time, bounds
        :math:`\\omega_{\\max}` that were too low inside the measurement window, one replica.
    """
    particles = number(particles, "particles", lo=2, integer=True)
    checkpoint_every = number(checkpoint_every, "checkpoint_every", lo=0.0)
    threads = threads_arg(threads)
    for name, flag in (("progress", progress), ("resume", resume), ("keep_checkpoint", keep_checkpoint),
                       ("theory", theory)):
        if not isinstance(flag, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False; got {flag!r}")
    if checkpoint is not None and not isinstance(checkpoint, (str, os.PathLike)):
        raise ValueError(f"checkpoint must be a file name, 'auto' or None; got {checkpoint!r}")
    system, params, shears, run = plan(
        mixture, particles=particles, replicas=replicas, seed=seed, shear=shear, duration=duration,
        burn_in=burn_in, h=h, estimator=estimator, thermostat=thermostat, bins=bins, measure=measure,
        max_steps=max_steps,
    )
    R = params["replicas"]
    check_memory(system, R, run.nbins)
    if progress:  # the cost, told before the work (esmc.cost); with the progress bar, as esmc sweep does
        from . import cost as _cost

        told = _cost.run_estimate(system, R, params["duration"], run.nbins, threads_arg(threads) or _numba.max_threads())
        print(f"esmc run: {told.largest_block}, {told.text()}", file=sys.stderr)
    if checkpoint == "auto":
        checkpoint = _ckpt.default_checkpoint_path(params)
    if checkpoint is not None:
        checkpoint = os.fspath(checkpoint)
    cfg = replica_configs(system, params, shears, run)

    state = None
    wall_before = 0.0
    if checkpoint is not None and resume and os.path.exists(checkpoint):
        state, meta = _ckpt.load(checkpoint)
        _ckpt.check_run(checkpoint, state, meta, params, system, run.nbins)
        wall_before = float(meta.get("wall_seconds", 0.0))
    elif resume and checkpoint is not None:
        warnings.warn(f"no checkpoint at {checkpoint}; starting afresh", EsmcWarning, stacklevel=2)
    if state is None:
        state = new_state(system, R, params["seed"], run.nbins)
    seen = _execute(system, params, run, cfg, state, threads=threads, progress=progress, checkpoint=checkpoint,
                    checkpoint_every=checkpoint_every, wall_before=wall_before)
    result = assemble(mixture, system, params, shears, run, state, seen.wall_seconds, seen.collision_fraction, theory)
    result.checkpoint = checkpoint
    if checkpoint is not None and not keep_checkpoint:
        _ckpt.remove(checkpoint)  # and its folder, if esmc made it and it is empty now
    return result


def _block_range(block, replicas):
    try:
        a, b = (int(v) for v in block)
    except (TypeError, ValueError):
        raise ValueError(f"block must be (first, stop) replica indices; got {block!r}") from None
    if not 0 <= a < b <= replicas:
        raise ValueError(f"block must satisfy 0 <= first < stop <= replicas ({replicas}); got {block!r}")
    return a, b


def simulate_block(mixture, *, block, particles=DEFAULTS["particles"], replicas=DEFAULTS["replicas"],
                   seed=DEFAULTS["seed"], shear=DEFAULTS["shear"], duration=DEFAULTS["duration"],
                   burn_in=DEFAULTS["burn_in"], h=DEFAULTS["h"], estimator=DEFAULTS["estimator"], thermostat=True, bins=None,
                   measure=None, threads=None, max_steps=None) -> dict:
    """Run only the replicas ``block = (first, stop)`` of the run ``simulate(mixture, ...)`` would make.

    Replica *r* has the same random stream, shear rate and therefore the same
    trajectory as in the full run, so :func:`combine` of blocks that cover
    ``range(replicas)`` returns the numbers of :func:`simulate`, bit for bit.
    The unit of work of ``esmc sweep`` (points x replica blocks).

    Parameters
    ----------
    block : (int, int)
        Global replica indices ``first <= r < stop``, within ``range(replicas)``.
    particles, replicas, seed, shear, duration, burn_in, h, estimator, thermostat, bins, measure, threads, max_steps
        As for :func:`simulate` (``replicas`` is the size of the whole run).

    Returns
    -------
    dict
        JSON-ready: ``block``, ``params``, ``values`` (window averages per replica,
        :data:`esmc.estimate.AVERAGED` plus ``c`` and ``a_star2``), ``candidates``,
        ``collisions``, ``bound_raises`` (per replica), ``collision_fraction``,
        ``relaxation_time``, ``wall_seconds``.
    """
    particles = number(particles, "particles", lo=2, integer=True)
    threads = threads_arg(threads)
    system, params, shears, run = plan(
        mixture, particles=particles, replicas=replicas, seed=seed, shear=shear, duration=duration,
        burn_in=burn_in, h=h, estimator=estimator, thermostat=thermostat, bins=bins, measure=measure,
        max_steps=max_steps,
    )
    a, b = _block_range(block, params["replicas"])
    check_memory(system, b - a, run.nbins)
    cfg = replica_configs(system, params, shears[a:b], run)
    state = new_state(system, b - a, params["seed"], run.nbins, first_replica=a)
    seen = _execute(system, params, run, cfg, state, threads=threads, progress=False, checkpoint=None,
                    checkpoint_every=0.0, wall_before=0.0)
    _, rv = window_averages(state, system, run.bin_width, params["burn_in"])
    return {
        "block": [a, b],
        "params": jsonable(params),
        "values": {k: np.asarray(v, float).tolist() for k, v in rv.items()},  # NaN stays NaN (JSON NaN)
        "candidates": state.ist[:, IS_NCAND].tolist(),
        "collisions": state.ist[:, IS_NCOLL].tolist(),
        "bound_raises": state.ist[:, IS_NBOUND].tolist(),
        "collision_fraction": float(seen.collision_fraction),
        "relaxation_time": float(run.relaxation_time),
        "wall_seconds": float(seen.wall_seconds),
    }
