"""The run planner: input checks, the time step, burn-in, steps and bins of a run, and the warnings about them.

:func:`plan` validates the inputs of :func:`esmc.simulate` (and of
``esmc.simulate_block``, ``esmc run``, ``esmc sweep``), checks the time step
against the collision rate (:func:`esmc.rates.check_time_step`), chooses
``h="auto"`` and ``burn_in="auto"``, lays the run out in steps and time-series
bins, and returns the run's parameters (the record a checkpoint and a block
carry) and a frozen :class:`RunPlan`.  Nothing here runs a kernel.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings

import numpy as np

from . import _numba
from . import defaults as _defaults
from .estimate import ESTIMATORS, resolve_estimator, window_mask
from .layout import MEAS_LITERAL, MEAS_MOM4, MEAS_PC, MEAS_ZETA
from .rates import AUTO_COLLISIONS_PER_STEP, MAX_COLLISIONS_PER_STEP, check_time_step, collision_fractions
from .rates import relaxation_times, stationary_gamma
from .state import EsmcWarning, System, build_system, mixture_dimension

__all__ = ["plan", "RunPlan", "threads_arg", "check_memory", "state_bytes", "DIAGNOSTICS", "VERSION"]

#: Version of the run record (``params["version"]``) and of the state layout a checkpoint holds.
VERSION = 2

#: Default run parameters of :func:`esmc.simulate`, ``esmc run`` and ``esmc sweep``: ``esmc.defaults.RUN``
#: (the one place they are set; the argparse defaults and help texts read it too).
DEFAULTS = _defaults.RUN
#: ``burn_in="auto"`` is never shorter than this [-, 1/nu].
MIN_BURN_IN = 5.0
#: Fewer collisions per particle than this in the measurement window: warning.
WARN_WINDOW_COLLISIONS = 20.0
#: Most steps a run may plan (``esmc.defaults.MAX_STEPS``).
MAX_STEPS = _defaults.MAX_STEPS
#: Most replicas of one run.
MAX_REPLICAS = 1_000_000
#: Most time-series bins of one run.
MAX_BINS = 1_000_000
#: Target number of time-series bins of a run.
TARGET_BINS = _defaults.BINS
#: ``burn_in="auto"``: this many of the slowest relaxation times (:func:`esmc.rates.relaxation_times`),
#: and at least MIN_BURN_IN.
AUTO_BURN_IN_TIMES = 5.0
#: A measurement window shorter than this many relaxation times: warning.
WARN_WINDOW_TIMES = 5.0
#: Largest strain per step, shear * h [-].
MAX_STRAIN_PER_STEP = 0.05

#: Diagnostics :func:`esmc.simulate` can measure (``measure=``) and the per-candidate or
#: per-collision work each needs (``MEAS_*`` of :mod:`esmc.layout`).  The kinetic
#: pressure tensor, the temperature ratios and the counters cost O(s) per step and
#: are always kept.
DIAGNOSTICS = {
    "eta": MEAS_PC,  # eta*, eta_k*, eta_c*: -P*_xy/a* (64), needs the collisional transfer (70)
    "pressure": MEAS_PC,  # p* = tr(P^k + P^c)/3nT, p^k*, p^c*
    "zeta": MEAS_ZETA,  # zeta* (23), Rao-Blackwellised over all candidates
    "gamma": 0,  # T_i/T
    "c": MEAS_MOM4,  # fourth cumulants (43): the fourth-moment sums at every collision
    "literal": MEAS_LITERAL,  # literal (70) and accepted-collision dissipation (consistency checks)
}


@dataclasses.dataclass(frozen=True)
class RunPlan:
    """The layout of a run in steps and bins, fixed by :func:`plan` (what the run loop changes is not here).

    Attributes
    ----------
    total_steps : int
        Steps of every replica, ``nbins * bin_steps``.
    bin_steps : int
        Steps per time-series bin.
    nbins : int
        Time-series bins.
    bin_width : float
        Width of a bin in collision times, ``bin_steps * h`` [-].
    flags : int
        ``MEAS_*`` bit mask of what the kernels measure (:mod:`esmc.layout`).
    relaxation_time : float
        Slowest velocity relaxation time :math:`\\nu\\tau` of the species
        (:func:`esmc.rates.relaxation_times`) [-].
    collision_fraction : float
        Largest fraction of a species' particles colliding in one step, planned (at equal
        temperatures and at the theory's stationary :math:`T_i/T`) [-].

    Fields are also read by key, ``plan["nbins"]``, as from the dict this replaces.
    """

    total_steps: int
    bin_steps: int
    nbins: int
    bin_width: float
    flags: int
    relaxation_time: float
    collision_fraction: float

    def __getitem__(self, name: str):
        if name not in self.__dataclass_fields__:
            raise KeyError(name)
        return getattr(self, name)


# --------------------------------------------------------------- validation
def number(value, name, *, lo=None, hi=None, lo_open=False, integer=False):
    """``value`` as a finite float (or an int, ``integer=True``) within the bounds, else ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_, str, bytes)) or value is None:
        raise ValueError(f"{name} must be a number; got {value!r}")
    if integer:
        if not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be an integer; got {value!r}")
        value = int(value)
    else:
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a number; got {value!r}") from None
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite; got {value!r}")
    if lo is not None and (value < lo or (lo_open and value == lo)):
        raise ValueError(f"{name} must be {'>' if lo_open else '>='} {lo:g}; got {value!r}")
    if hi is not None and value > hi:
        raise ValueError(f"{name} must be <= {hi:g}; got {value!r}")
    return value


def shear_list(shear, replicas):
    """``shear=`` -> (the distinct rates, the rate of each replica); replica *r* runs at ``values[r % m]``."""
    if np.ndim(shear) == 0:
        values = [number(shear, "shear", lo=0.0)]
    else:
        values = [number(v, f"shear[{k}]", lo=0.0) for k, v in enumerate(np.asarray(shear, dtype=object).ravel())]
        if not values:
            raise ValueError("shear must name at least one shear rate")
        if len(set(values)) != len(values):
            raise ValueError(f"shear rates must be distinct; got {values}")
    if 0.0 in values and len(values) > 1:
        raise ValueError(f"shear rates must be all zero (homogeneous state) or all positive; got {values}")
    if replicas % len(values):
        raise ValueError(f"replicas ({replicas}) must be a multiple of the number of shear rates ({len(values)})")
    for v in values:
        if v > 0.5:
            warnings.warn(
                f"shear a* = {v:g} is far outside the Navier-Stokes regime; -P_xy/a* is then a "
                "non-Newtonian viscosity, not eta* of (64)",
                EsmcWarning,
                stacklevel=4,
            )
    # replica r runs at values[r % m], so every thread gets a mix of rates
    return values, np.array([values[r % len(values)] for r in range(replicas)])


def mixture_params(mixture) -> dict:
    """The mixture's part of the run record (``params["mixture"]``): plain lists and floats.

    ``"dimension"`` is there only for disks (d = 2): the record, and so the sweep keys and
    seeds, of a 3-d mixture are those it had before disks were added."""
    out = {
        "masses": np.asarray(mixture.masses, float).ravel().tolist(),
        "diameters": np.asarray(mixture.diameters, float).ravel().tolist(),
        "fractions": np.asarray(mixture.fractions, float).ravel().tolist(),
        "phi": float(np.asarray(mixture.phi).ravel()[0]),
        "alpha_ij": np.asarray(mixture.alpha_ij, float).reshape(mixture.s, mixture.s).tolist(),
        "chi": np.asarray(mixture.chi, float).reshape(mixture.s, mixture.s).tolist(),
        "reference": list(mixture.reference),
    }
    dim = mixture_dimension(mixture)
    if dim != 3:
        out["dimension"] = dim
    return out


def measure_flags(measure, system):
    """``measure=`` -> (names measured, MEAS_* bit mask)."""
    if measure is None or (isinstance(measure, str) and measure == "all"):
        names = tuple(DIAGNOSTICS)
    else:
        if not isinstance(measure, (str, list, tuple)):
            raise ValueError(f"measure must name diagnostics among {', '.join(DIAGNOSTICS)} (a name, a list of "
                             f"names, or 'all'); got {measure!r}")
        names = (measure,) if isinstance(measure, str) else tuple(measure)
        bad = [n for n in names if not isinstance(n, str) or n not in DIAGNOSTICS]
        if bad or not names:
            raise ValueError(f"measure must name diagnostics among {', '.join(DIAGNOSTICS)} (or 'all'); got {measure!r}")
        names = tuple(n for n in DIAGNOSTICS if n in names)
    flags = 0
    for n in names:
        flags |= DIAGNOSTICS[n]
    if system.phi == 0.0:
        flags &= ~MEAS_PC  # no collisional transfer in the Boltzmann limit: P^c = 0 exactly
    return names, flags


def bool_arg(value, name):
    """``value`` if it is a bool, else ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{name} must be True or False; got {value!r}")


def threads_arg(threads):
    """``threads=``: ``None`` (all cores) or an integer from 1 to the number numba may use; else ValueError."""
    if threads is None:
        return None
    top = _numba.max_threads()
    if (isinstance(threads, (bool, np.bool_)) or not isinstance(threads, (int, np.integer))
            or not 1 <= int(threads) <= top):
        raise ValueError(f"threads (--threads) must be an integer from 1 to {top} (the threads numba may use, "
                         f"NUMBA_NUM_THREADS); got {threads!r}")
    return int(threads)


# --------------------------------------------------------------- the plan
def plan(mixture, *, particles, replicas, seed, shear, duration, burn_in, h, estimator, thermostat, bins=None,
         measure=None, max_steps=None):
    """Validate the inputs and lay out the run; returns ``(system, params, shears, plan)``.

    ``system`` is the :class:`esmc.state.System`, ``params`` the run record (a JSON-ready
    dict: what a checkpoint or a replica block belongs to), ``shears`` the shear rate of
    each replica, ``plan`` the :class:`RunPlan`.

    Raises
    ------
    ValueError
        For bad input (see :func:`esmc.simulate`).
    """
    if not all(hasattr(mixture, a) for a in ("masses", "chi", "alpha_ij", "size")):
        raise ValueError(f"mixture must be a granvisc.Mixture; got {type(mixture).__name__}")
    replicas = number(replicas, "replicas", lo=1, hi=MAX_REPLICAS, integer=True)
    thermostat = bool_arg(thermostat, "thermostat")
    max_steps = MAX_STEPS if max_steps is None else number(max_steps, "max_steps", lo=1, integer=True)
    seed = number(seed, "seed", lo=0, hi=2**63 - 1, integer=True)
    duration = number(duration, "duration", lo=0.0, lo_open=True)
    auto_burn = isinstance(burn_in, str) and burn_in == "auto"
    if not auto_burn:
        burn_in = number(burn_in, "burn_in", lo=0.0)
    auto_h = isinstance(h, str) and h == "auto"
    if not auto_h:
        h = number(h, "h", lo=0.0, lo_open=True)
    if estimator not in ESTIMATORS:
        raise ValueError(f"estimator must be one of {ESTIMATORS}; got {estimator!r}")
    system = build_system(mixture, particles)
    names, flags = measure_flags(measure, system)
    shear_values, shears = shear_list(shear, replicas)
    estimator = resolve_estimator(estimator, len(shear_values) if min(shear_values) > 0 else 1, replicas)
    if estimator == "extrapolate" and (len(shear_values) < 2 or replicas // len(shear_values) < 2):
        raise ValueError(
            "estimator='extrapolate' needs two or more distinct shear rates with at least 2 replicas each"
        )

    # time step against the collision rate: fraction of a species colliding per step, at
    # equal temperatures (the start) and at the theory's stationary T_i/T where known
    gamma_th = stationary_gamma(mixture) if system.s > 1 else None
    per_h = collision_fractions(system, 1.0)
    where = ""
    if gamma_th is not None:
        at_th = collision_fractions(system, 1.0, gamma_th)
        if at_th.max() > per_h.max():
            where = " at the stationary temperature ratios T_i/T = " + ", ".join(f"{g:.3g}" for g in gamma_th)
        per_h = np.maximum(per_h, at_th)
    if auto_h:
        h = min(DEFAULTS["h"], AUTO_COLLISIONS_PER_STEP / float(per_h.max()))
    worst = float((per_h * h).max())
    check_time_step(h, worst, where=where, stacklevel=3)
    a_max = float(np.max(shears))
    if a_max * h > MAX_STRAIN_PER_STEP:
        raise ValueError(f"shear * h = {a_max * h:g}: the strain per step is too large (limit {MAX_STRAIN_PER_STEP:g})")
    planned = duration / h
    if not (math.isfinite(planned) and planned <= max_steps):
        h_hi = MAX_COLLISIONS_PER_STEP / float(per_h.max())
        if a_max > 0:
            h_hi = min(h_hi, MAX_STRAIN_PER_STEP / a_max)
        h_lo = duration / max_steps
        rng = (f"valid h for this duration: {h_lo:.3g} to {h_hi:.3g}" if h_lo <= h_hi
               else f"no h works for duration {duration:g}: lower duration")
        raise ValueError(
            f"h = nu*dt (--time-step) = {h:g} with duration {duration:g} plans {planned:.3g} steps, more than "
            f"max_steps = {max_steps:g} (--max-steps); {rng}, or raise max_steps"
        )

    # relaxation: the run starts from Maxwellians at one temperature, which is the
    # stationary state only for an elastic, unsheared mixture
    tau = relaxation_times(system)
    tau_max = float(tau.max())
    slow = int(np.argmax(tau))
    transient = a_max > 0 or bool(np.any(system.alpha < 1.0))
    if auto_burn:
        burn_in = max(MIN_BURN_IN, AUTO_BURN_IN_TIMES * tau_max) if transient else min(MIN_BURN_IN, 1.0)
        if burn_in >= duration:
            raise ValueError(
                f"run too short for burn_in='auto': it is {burn_in:.3g} collision times ({AUTO_BURN_IN_TIMES:g} x the relaxation time "
                f"{tau_max:.3g} of species {slow}), longer than duration {duration:g}; raise duration"
            )

    # steps and bins
    want = int(math.ceil(duration / h - 1e-9))
    nbins = TARGET_BINS if bins is None else number(bins, "bins", lo=1, hi=MAX_BINS, integer=True)
    bin_steps = max(1, int(round(want / nbins)))
    nbins = max(1, int(math.ceil(want / bin_steps)))
    total_steps = nbins * bin_steps
    bin_width = bin_steps * h
    s_end = np.arange(1, nbins + 1) * bin_width
    n_window = int(window_mask(s_end, bin_width, burn_in).sum())
    if n_window < 4 or n_window * bin_width < 1.0:
        raise ValueError(
            f"run too short to measure anything: duration {duration:g} with burn_in {burn_in:g} leaves "
            f"{n_window * bin_width:.3g} collision times (nu t) in {n_window} bins; the window must hold at "
            "least 1 collision time and 4 bins (raise duration or lower burn_in)"
        )
    _warn_window(system, n_window * bin_width, burn_in, tau_max, slow, transient)
    params = {
        "version": VERSION,
        "mixture": mixture_params(mixture),
        "particles": int(system.N),
        "counts": system.counts.tolist(),
        "replicas": replicas,
        "seed": seed,
        "shear": shear_values,
        "duration": total_steps * h,
        "burn_in": burn_in,
        "h": h,
        "estimator": estimator,
        "thermostat": thermostat,
        "bin_steps": bin_steps,
        "nbins": nbins,
        "total_steps": total_steps,
        "measure": list(names),
    }
    run = RunPlan(total_steps=total_steps, bin_steps=bin_steps, nbins=nbins, bin_width=bin_width, flags=flags,
                  relaxation_time=tau_max, collision_fraction=worst)
    return system, params, shears, run


def _warn_window(system, window, burn_in, tau_max, slow, transient):
    """Warn about a measurement window with few collisions, or short against the slowest relaxation time."""
    coll_window = float(np.min(system.collision_frequency())) * window
    if coll_window < WARN_WINDOW_COLLISIONS:
        warnings.warn(
            f"the measurement window holds only {coll_window:.3g} collisions per particle; the time "
            "averages and their error bars are unreliable below ~20",
            EsmcWarning,
            stacklevel=4,
        )
    if transient and (burn_in < tau_max or window < WARN_WINDOW_TIMES * tau_max):
        m = system.masses
        parts = []
        if burn_in < tau_max:
            parts.append(f"burn_in = {burn_in:g} leaves ~{math.exp(-burn_in / tau_max):.2g} of the initial transient "
                         f"in the averages (use burn_in >= {AUTO_BURN_IN_TIMES * tau_max:.3g}, or burn_in='auto')")
        if window < WARN_WINDOW_TIMES * tau_max:
            parts.append(f"the window ({window:.3g}) holds only {window / tau_max:.2g} relaxation times (use a window "
                         f"of at least {WARN_WINDOW_TIMES * tau_max:.3g}: raise duration)")
        warnings.warn(
            f"species {slow} (m_i/m_a = {m[slow]:.3g}) relaxes its velocities in ~{tau_max:.3g} collision times "
            f"(nu t): " + "; ".join(parts),
            EsmcWarning,
            stacklevel=4,
        )


# --------------------------------------------------------------- memory
def state_bytes(system: System, replicas, nbins) -> int:
    """Memory of the state of ``replicas`` replicas [bytes] (velocities and time series dominate)."""
    from .layout import NSUM, n_series

    s = system.s
    per = system.N * 3 * 8 + nbins * n_series(s) * 8 + s * (NSUM + 2 * s) * 8 + 128
    return int(replicas) * per


def _physical_memory():
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return None


def check_memory(system: System, replicas, nbins) -> None:
    """Refuse a run whose state would not fit in this machine's memory (instead of a MemoryError, or swapping):
    more than half of its physical memory, or more than the memory available now (``granvisc.cost``)."""
    from granvisc.cost import ALWAYS_FITS, available_bytes

    need = state_bytes(system, replicas, nbins)
    what = f"the run's state needs {need / 2**30:.3g} GiB ({replicas} replicas x {system.N} particles, {nbins} " \
           "time-series bins)"
    fix = "lower particles or replicas (or bins)"
    have = _physical_memory()
    if have is not None and need > 0.5 * have:
        raise ValueError(f"{what}, more than half of this machine's memory ({have / 2**30:.3g} GiB); {fix}")
    free = available_bytes() if need > ALWAYS_FITS else None
    if free is not None and need > free:
        raise ValueError(f"{what}, more than the {free / 2**30:.3g} GiB available now; {fix}")
