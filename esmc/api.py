"""The Python API: :func:`simulate` runs ESMC replicas of one mixture and returns the estimates.

Example
-------
>>> import granvisc, esmc
>>> mix = granvisc.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=0.8)
>>> r = esmc.simulate(mix, particles=20000, replicas=10, seed=1)   # doctest: +SKIP
>>> r.eta, r.eta_stderr, r.theory["eta"]                             # doctest: +SKIP
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import os
import signal
import threading
import time
import warnings

import numpy as np

from . import _numba
from . import checkpoint as _ckpt
from . import defaults as _defaults
from .advance import IS_NBOUND, IS_NCAND, IS_NCOLL, IS_STEP, ST_GAM, ST_LAM, advance
from .collide import PR_MUIJ, PR_MUJI, PR_RATE, PR_W0
from .estimate import (AVERAGED, ESTIMATORS, eta_estimate, fit_a2, mean_stderr, replica_averages, resolve_estimator,
                       timeseries, window_mask)
from .measure import MEAS_ALL, MEAS_LITERAL, MEAS_MOM4, MEAS_PC, MEAS_ZETA, species_v2
from .state import EsmcWarning, State, System, build_system, make_config, new_state
from .theory import theory_values

__all__ = ["simulate", "simulate_block", "combine", "SimulationResult", "SimulationInterrupted", "DEFAULTS",
           "DIAGNOSTICS", "relaxation_times", "collision_fractions"]

VERSION = 2

#: Default run parameters of :func:`simulate`, ``esmc run`` and ``esmc sweep``: ``esmc.defaults.RUN``
#: (the one place they are set; the argparse defaults and help texts read it too).
DEFAULTS = _defaults.RUN
#: ``burn_in="auto"`` is never shorter than this [-, 1/nu].
MIN_BURN_IN = 5.0

#: Fraction of the particles of a species that may collide in one step before
#: the run is refused: the ESMC splits streaming and collisions, an O(dt)
#: approximation that must stay small against the mean free time.
MAX_COLLISIONS_PER_STEP = 0.2
#: Above this a warning is issued (the paper uses ~0.005-0.01).
WARN_COLLISIONS_PER_STEP = 0.05
#: Fewer collisions per particle than this in the measurement window: warning.
WARN_WINDOW_COLLISIONS = 20.0
#: Most steps a run may plan (``max_steps=`` of :func:`simulate`, ``--max-steps``): duration / h above
#: this is refused with the valid range of h.  A paper-size run is ~2e4 steps, a long dense one ~2e6.
MAX_STEPS = 10_000_000
#: Most replicas of one run.
MAX_REPLICAS = 1_000_000
#: Most time-series bins of one run.
MAX_BINS = 1_000_000
#: Target number of time-series bins of a run.
TARGET_BINS = _defaults.BINS
#: Target wall time of one kernel call [s] (progress, Ctrl-C latency).
CHUNK_SECONDS = 0.2
#: ``h="auto"``: the largest fraction of a species' particles colliding per step
#: (the paper's runs: 0.005-0.01), and never above the default h.
AUTO_COLLISIONS_PER_STEP = 0.01
#: ``burn_in="auto"``: this many of the slowest relaxation times (``relaxation_times``),
#: and at least MIN_BURN_IN.
AUTO_BURN_IN_TIMES = 5.0
#: A measurement window shorter than this many relaxation times: warning.
WARN_WINDOW_TIMES = 5.0
#: Acceptance probability lost to too-low bounds omega_max, per accepted collision in the
#: window, above which a warning is issued.
WARN_CLIPPED = 1e-4

#: Diagnostics :func:`simulate` can measure (``measure=``) and the per-candidate or
#: per-collision work each needs (``MEAS_*`` of :mod:`esmc.measure`).  The kinetic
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
class SimulationResult:
    """Estimates of one ESMC run (reduced units, eqs. (60)-(64)).

    Scalars are means over replicas of the time averages over the
    measurement window; every ``*_stderr`` is the standard error over
    replicas (NaN, with a warning, for a single replica).

    Attributes
    ----------
    eta, eta_stderr : float or None
        :math:`\\eta^* = -P^*_{xy}/a^*` (64) [-] in the :math:`a^* \\to 0` limit of the estimator
        (``estimator``; :mod:`esmc.estimate`); ``None`` when the shear rate is 0.  ``eta_stderr``
        is its standard error over replicas (the spread of the replicas, propagated through
        the extrapolation for ``"extrapolate"``): an estimate from few replicas, so use
        ``eta_ci95``, not +-2 ``eta_stderr``, for an interval.
    eta_ci95 : list of float or None
        ``[lo, hi]``: 95 % confidence interval of :math:`\\eta^*`, Student t with ``eta_dof``
        degrees of freedom (NaN for one replica).
    eta_dof : float or None
        Degrees of freedom of ``eta_stderr`` (R - 1 for the plateau, Welch-Satterthwaite for
        the extrapolation).
    eta_bias : float or None
        Non-Newtonian bias the estimator removed: the plateau mean of all replicas minus
        the reported :math:`\\eta^*` (0 for ``"plateau"``, which removes nothing).
    eta_slope, eta_slope_stderr : float or None
        :math:`k` of :math:`\\eta^*(a^*) = \\eta^*(0) + k a^{*2}` (``"extrapolate"``; NaN otherwise).
    eta_kinetic, eta_kinetic_stderr, eta_collisional, eta_collisional_stderr : float or None
        Kinetic (69) and collisional (70) parts [-].
    a_star : float
        Mean reduced shear rate in the window [-].
    gamma, gamma_stderr : ndarray (s,)
        :math:`\\gamma_i = T_i/T` [-].
    c, c_stderr : ndarray (s,)
        Fourth cumulants :math:`c_i = 2(\\langle V^4\\rangle_i/[15(T_i/m_i)^2]-1)` (the theory's
        convention, (43)) [-].
    zeta, zeta_stderr : float
        :math:`\\zeta^* = \\zeta/\\nu` (23) [-].
    pressure, pressure_stderr : float
        :math:`p^* = \\mathrm{tr}(P^k+P^c)/(3nT)` [-].
    pressure_kinetic, pressure_collisional : float
        Its parts [-].
    collisions_per_particle : float
        Collisions suffered by a particle over the whole run, averaged [-].
    candidates, collisions : int
        Collision candidates and accepted collisions, all replicas.
    wall_seconds : float
        Wall time of the run (summed over resumed sessions) [s].
    theory : dict or None
        The theory's values for the same mixture (:mod:`esmc.theory`).
    series : dict
        Time series (:func:`esmc.estimate.timeseries`).
    replica_values : dict
        Per-replica window averages.
    params : dict
        The run parameters.
    estimator : str
    checkpoint : str or None
        The checkpoint file of the run (removed after it unless kept).
    diagnostics : tuple of str
        What was measured (``measure=`` of :func:`simulate`); the others are ``None``.
    bound_raises : int
        Times a bound :math:`\\omega_{\\max}` was exceeded and raised (Section V), all replicas.
    clipped_fraction : float
        Acceptance probability lost to too-low bounds per accepted collision in the
        measurement window [-] (0 when the bounds held; warned about above 1e-4).
    collision_fraction : float
        Largest fraction of a species' particles colliding in one step seen during
        the run [-] (limit 0.2, warning above 0.05).
    relaxation_time : float
        Slowest velocity relaxation time :math:`\\nu\\tau` of the species
        (``relaxation_times``) [-].
    """

    eta: float | None
    eta_stderr: float | None
    eta_kinetic: float | None
    eta_kinetic_stderr: float | None
    eta_collisional: float | None
    eta_collisional_stderr: float | None
    a_star: float
    gamma: np.ndarray
    gamma_stderr: np.ndarray
    c: np.ndarray
    c_stderr: np.ndarray
    zeta: float
    zeta_stderr: float
    pressure: float
    pressure_stderr: float
    pressure_kinetic: float
    pressure_collisional: float
    collisions_per_particle: float
    candidates: int
    collisions: int
    wall_seconds: float
    theory: dict | None
    series: dict
    replica_values: dict
    params: dict
    estimator: str
    checkpoint: str | None = None
    diagnostics: tuple = tuple(DIAGNOSTICS)
    bound_raises: int = 0
    clipped_fraction: float = 0.0
    collision_fraction: float = float("nan")
    relaxation_time: float = float("nan")
    eta_ci95: list | None = None
    eta_dof: float | None = None
    eta_bias: float | None = None
    eta_slope: float | None = None
    eta_slope_stderr: float | None = None

    JSON_KEYS = (
        "eta", "eta_stderr", "eta_ci95", "eta_dof", "eta_bias", "eta_slope", "eta_slope_stderr", "eta_kinetic", "eta_kinetic_stderr", "eta_collisional",
        "eta_collisional_stderr", "a_star", "gamma", "gamma_stderr", "c", "c_stderr", "zeta",
        "zeta_stderr", "pressure", "pressure_stderr", "pressure_kinetic", "pressure_collisional",
        "collisions_per_particle", "candidates", "collisions", "wall_seconds", "estimator",
        "diagnostics", "bound_raises", "clipped_fraction", "collision_fraction", "relaxation_time",
    )

    def to_dict(self) -> dict:
        """JSON-ready summary (no time series); NaN becomes ``None``."""
        out = {k: _jsonable(getattr(self, k)) for k in self.JSON_KEYS}
        out["theory"] = _jsonable(self.theory)
        out["params"] = _jsonable(self.params)
        return out


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return [_jsonable(x) for x in v.tolist()]
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else None
    return v


# --------------------------------------------------------------- validation
def _number(value, name, *, lo=None, hi=None, lo_open=False, integer=False):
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


def _shear_list(shear, replicas):
    if np.ndim(shear) == 0:
        values = [_number(shear, "shear", lo=0.0)]
    else:
        values = [_number(v, f"shear[{k}]", lo=0.0) for k, v in enumerate(np.asarray(shear, dtype=object).ravel())]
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


def _mixture_params(mixture) -> dict:
    return {
        "masses": np.asarray(mixture.masses, float).ravel().tolist(),
        "diameters": np.asarray(mixture.diameters, float).ravel().tolist(),
        "fractions": np.asarray(mixture.fractions, float).ravel().tolist(),
        "phi": float(np.asarray(mixture.phi).ravel()[0]),
        "alpha_ij": np.asarray(mixture.alpha_ij, float).reshape(mixture.s, mixture.s).tolist(),
        "chi": np.asarray(mixture.chi, float).reshape(mixture.s, mixture.s).tolist(),
        "reference": list(mixture.reference),
    }


def default_checkpoint_path(params: dict) -> str:
    """``.esmc_checkpoints/<hash of the parameters>.ckpt.npz`` in the working directory."""
    key = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:16]
    return os.path.join(".esmc_checkpoints", f"run-{key}.ckpt.npz")


def relaxation_times(system: System) -> np.ndarray:
    """Velocity relaxation time of each species, :math:`\\nu\\tau_i` [-], shape (s,).

    .. math::
        1/\\tau_i = \\sum_j 2\\mu_{ij}\\mu_{ji}\\,\\omega_{ij},
        \\qquad \\omega_{ij} = \\pi\\sigma_{ij}^2 n_j\\chi_{ij}\\sqrt{8T(1/m_i+1/m_j)/\\pi},

    the rate at which collisions with species *j* (:math:`\\omega_{ij}` per particle of
    *i*, equilibrium at :math:`T(0)`) randomise the velocity of an *i* particle: each
    transfers a fraction :math:`2\\mu_{ij}\\mu_{ji}` of the pair's relative kinetic energy.
    For one species :math:`\\nu\\tau = 1` (dilute); for a heavy species among light ones
    it grows as :math:`m_i/m_j` (:math:`\\nu\\tau \\approx 23` for the heavy species at
    :math:`m_1/m_2 = 10^3`, :math:`\\phi = 0.2`), and the initial transient of its stress lasts that long.
    """
    m = system.masses
    inv = 1.0 / m[:, None] + 1.0 / m[None, :]
    omega = system.pair[:, :, PR_RATE] / 4.0 * np.sqrt(8.0 * system.T0 * inv / np.pi)
    rate = 2.0 * system.pair[:, :, PR_MUIJ] * system.pair[:, :, PR_MUJI] * omega
    return 1.0 / rate.sum(axis=1)


def collision_fractions(system: System, h: float, gamma=None) -> np.ndarray:
    """Fraction of each species' particles that collide in one step of :math:`\\nu\\Delta t = h`, shape (s,).

    :math:`\\omega_i\\Delta t`, :math:`\\omega_i = \\sum_j \\pi\\sigma_{ij}^2n_j\\chi_{ij}
    \\sqrt{8T(\\gamma_i/m_i+\\gamma_j/m_j)/\\pi}` for Maxwellians at the partial temperatures
    :math:`T_i = \\gamma_iT` (default :math:`\\gamma_i = 1`), with :math:`\\nu(T)\\Delta t = h`.
    """
    g = np.ones(system.s) if gamma is None else np.asarray(gamma, float)
    m = system.masses
    v = g[:, None] / m[:, None] + g[None, :] / m[None, :]
    omega = np.sum(system.pair[:, :, PR_RATE] / 4.0 * np.sqrt(8.0 * system.T0 * v / np.pi), axis=1)
    return omega * h  # nu(T0) = 1: dt = h at T0, and omega and nu both scale with sqrt(T)


def _stationary_gamma(mixture):
    """The theory's temperature ratios of the homogeneous state (None if unavailable)."""
    try:
        import granvisc

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            g = np.asarray(granvisc.homogeneous_state(mixture, on_failure="nan").gamma, float).reshape(-1)
    except Exception:  # no theory, or no solution: the equilibrium estimate stands alone
        return None
    return g if np.all(np.isfinite(g)) and np.all(g > 0) else None


def _floor3(x: float) -> str:
    """``x`` rounded down to 3 significant digits (a recommended bound that is safe as printed)."""
    if not (x > 0 and math.isfinite(x)):
        return f"{x:.3g}"
    e = math.floor(math.log10(x)) - 2
    return f"{math.floor(x / 10.0**e) * 10.0**e:.3g}"


def _measure_flags(measure, system):
    """``measure=`` -> (names measured, MEAS_* bit mask)."""
    if measure is None or (isinstance(measure, str) and measure == "all"):
        names = tuple(DIAGNOSTICS)
    else:
        names = (measure,) if isinstance(measure, str) else tuple(measure)
        bad = [n for n in names if n not in DIAGNOSTICS]
        if bad or not names:
            raise ValueError(f"measure must name diagnostics among {', '.join(DIAGNOSTICS)} (or 'all'); got {measure!r}")
        names = tuple(n for n in DIAGNOSTICS if n in names)
    flags = 0
    for n in names:
        flags |= DIAGNOSTICS[n]
    if system.phi == 0.0:
        flags &= ~MEAS_PC  # no collisional transfer in the Boltzmann limit: P^c = 0 exactly
    return names, flags


def _thermostat_arg(thermostat):
    if isinstance(thermostat, (bool, np.bool_)):
        return bool(thermostat)
    raise ValueError(f"thermostat must be True or False; got {thermostat!r}")


def _max_steps_arg(max_steps):
    return MAX_STEPS if max_steps is None else _number(max_steps, "max_steps", lo=1, integer=True)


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


def plan(mixture, *, particles, replicas, seed, shear, duration, burn_in, h, estimator, thermostat, bins=None,
         measure=None, max_steps=None):
    """Validate the inputs and lay out the run; returns ``(system, params, shears, layout)``.

    Raises
    ------
    ValueError
        For bad input (see :func:`simulate`).
    """
    if not all(hasattr(mixture, a) for a in ("masses", "chi", "alpha_ij", "size")):
        raise ValueError(f"mixture must be a granvisc.Mixture; got {type(mixture).__name__}")
    replicas = _number(replicas, "replicas", lo=1, hi=MAX_REPLICAS, integer=True)
    thermostat = _thermostat_arg(thermostat)
    max_steps = _max_steps_arg(max_steps)
    seed = _number(seed, "seed", lo=0, hi=2**63 - 1, integer=True)
    duration = _number(duration, "duration", lo=0.0, lo_open=True)
    auto_burn = isinstance(burn_in, str) and burn_in == "auto"
    if not auto_burn:
        burn_in = _number(burn_in, "burn_in", lo=0.0)
    auto_h = isinstance(h, str) and h == "auto"
    if not auto_h:
        h = _number(h, "h", lo=0.0, lo_open=True)
    if estimator not in ESTIMATORS:
        raise ValueError(f"estimator must be one of {ESTIMATORS}; got {estimator!r}")
    system = build_system(mixture, particles)
    names, flags = _measure_flags(measure, system)
    shear_values, shears = _shear_list(shear, replicas)
    estimator = resolve_estimator(estimator, len(shear_values) if min(shear_values) > 0 else 1, replicas)
    if estimator == "extrapolate" and (len(shear_values) < 2 or replicas // len(shear_values) < 2):
        raise ValueError(
            "estimator='extrapolate' needs two or more distinct shear rates with at least 2 replicas each"
        )

    # time step against the collision rate: fraction of a species colliding per step, at
    # equal temperatures (the start) and at the theory's stationary T_i/T where known
    gamma_th = _stationary_gamma(mixture) if system.s > 1 else None
    per_h = collision_fractions(system, 1.0)
    where = ""
    if gamma_th is not None:
        at_th = collision_fractions(system, 1.0, gamma_th)
        if at_th.max() > per_h.max():
            where = " at the stationary temperature ratios T_i/T = " + ", ".join(f"{g:.3g}" for g in gamma_th)
        per_h = np.maximum(per_h, at_th)
    if auto_h:
        h = min(DEFAULTS["h"], AUTO_COLLISIONS_PER_STEP / float(per_h.max()))
    per_step = per_h * h
    worst = float(per_step.max())
    if worst > MAX_COLLISIONS_PER_STEP:
        raise ValueError(
            f"h = nu*dt = {h:g} is too large for the collision rate: {worst:.3g} of the particles of a "
            f"species would collide in one step{where} (limit {MAX_COLLISIONS_PER_STEP:g}); use h <= "
            f"{_floor3(h * AUTO_COLLISIONS_PER_STEP / worst)} (or h='auto')"
        )
    if worst > WARN_COLLISIONS_PER_STEP:
        warnings.warn(
            f"h = {h:g}: {worst:.3g} of the particles collide per step{where}; the streaming/collision "
            f"splitting error grows with it (recommended h <= {_floor3(h * AUTO_COLLISIONS_PER_STEP / worst)}, or h='auto')",
            EsmcWarning,
            stacklevel=3,
        )
    if float(np.max(shears)) * h > 0.05:
        raise ValueError(f"shear * h = {float(np.max(shears)) * h:g}: the strain per step is too large (limit 0.05)")
    planned = duration / h
    if not (math.isfinite(planned) and planned <= max_steps):
        h_hi = MAX_COLLISIONS_PER_STEP / float(per_h.max())
        if float(np.max(shears)) > 0:
            h_hi = min(h_hi, 0.05 / float(np.max(shears)))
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
    transient = float(np.max(shears)) > 0 or bool(np.any(system.alpha < 1.0))
    if auto_burn:
        burn_in = max(MIN_BURN_IN, AUTO_BURN_IN_TIMES * tau_max) if transient else min(MIN_BURN_IN, 1.0)
        if burn_in >= duration:
            raise ValueError(
                f"run too short for burn_in='auto': it is {burn_in:.3g} collision times ({AUTO_BURN_IN_TIMES:g} x the relaxation time "
                f"{tau_max:.3g} of species {slow}), longer than duration {duration:g}; raise duration"
            )

    # steps and bins
    want = int(math.ceil(duration / h - 1e-9))
    nbins = TARGET_BINS if bins is None else _number(bins, "bins", lo=1, hi=MAX_BINS, integer=True)
    bin_steps = max(1, int(round(want / nbins)))
    nbins = max(1, int(math.ceil(want / bin_steps)))
    total_steps = nbins * bin_steps
    bin_width = bin_steps * h
    s_end = np.arange(1, nbins + 1) * bin_width
    in_window = window_mask(s_end, bin_width, burn_in)
    n_window = int(in_window.sum())
    if n_window < 4 or n_window * bin_width < 1.0:
        raise ValueError(
            f"run too short to measure anything: duration {duration:g} with burn_in {burn_in:g} leaves "
            f"{n_window * bin_width:.3g} collision times (nu t) in {n_window} bins; the window must hold at "
            "least 1 collision time and 4 bins (raise duration or lower burn_in)"
        )
    coll_window = float(np.min(system.collision_frequency())) * n_window * bin_width
    if coll_window < WARN_WINDOW_COLLISIONS:
        warnings.warn(
            f"the measurement window holds only {coll_window:.3g} collisions per particle; the time "
            "averages and their error bars are unreliable below ~20",
            EsmcWarning,
            stacklevel=3,
        )
    window = n_window * bin_width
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
            stacklevel=3,
        )
    params = {
        "version": VERSION,
        "mixture": _mixture_params(mixture),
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
    layout = dict(total_steps=total_steps, bin_steps=bin_steps, nbins=nbins, bin_width=bin_width, flags=flags,
                  relaxation_time=tau_max, collision_fraction=worst)
    return system, params, shears, layout


def state_bytes(system, replicas, nbins) -> int:
    """Memory of the state of ``replicas`` replicas [bytes] (velocities and time series dominate)."""
    from .measure import NSUM, n_series

    s = system.s
    per = system.N * 3 * 8 + nbins * n_series(s) * 8 + s * (NSUM + 2 * s) * 8 + 128
    return int(replicas) * per


def _physical_memory():
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return None


def check_memory(system, replicas, nbins) -> None:
    """Refuse a run whose state would not fit in this machine's memory (instead of a MemoryError, or swapping)."""
    need = state_bytes(system, replicas, nbins)
    have = _physical_memory()
    if have is not None and need > 0.5 * have:
        raise ValueError(
            f"the run's state needs {need / 2**30:.3g} GiB ({replicas} replicas x {system.N} particles, {nbins} "
            f"time-series bins), more than half of this machine's memory ({have / 2**30:.3g} GiB); lower particles "
            "or replicas (or bins)"
        )


def _configs(system, params, shears, layout):
    return np.stack([make_config(system, float(a), params["h"], params["thermostat"], layout["flags"]) for a in shears])


def _measured_fraction(system, state, h):
    """Largest fraction of a species' particles colliding per step now (from the partial temperatures)."""
    worst = 0.0
    T_all = None
    for r in range(state.U.shape[0]):
        lam, gam = float(state.st[r, ST_LAM]), float(state.st[r, ST_GAM])
        v = np.array([species_v2(state.sums[r, i], lam, gam) for i in range(system.s)]) / (3.0 * system.counts)
        T_i = system.masses * v
        T = float(np.sum(system.counts * T_i) / system.N)
        if not (T > 0 and np.all(np.isfinite(T_i))):
            continue
        T_all = T
        worst = max(worst, float(collision_fractions(system, h, T_i / T).max()))
    return worst if T_all is not None else float("nan")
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
def _signals_ignored():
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


def _run_kernel(system, cfg, state, layout, nsteps):
    with _numba.dynamic_schedule():
        advance(
            state.U, system.off, system.masses, system.pair, cfg, state.st, state.ist, state.carry, state.wmax,
            state.sums, state.rng, state.series, layout["bin_steps"], int(nsteps), layout["total_steps"],
        )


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
        One parameter point (``mixture.size == 1``); its :math:`\\chi_{ij}` are used.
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
    particles = _number(particles, "particles", lo=2, integer=True)
    checkpoint_every = _number(checkpoint_every, "checkpoint_every", lo=0.0)
    threads = threads_arg(threads)
    for name, flag in (("progress", progress), ("resume", resume), ("keep_checkpoint", keep_checkpoint),
                       ("theory", theory)):
        if not isinstance(flag, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False; got {flag!r}")
    if checkpoint is not None and not isinstance(checkpoint, (str, os.PathLike)):
        raise ValueError(f"checkpoint must be a file name, 'auto' or None; got {checkpoint!r}")
    system, params, shears, layout = plan(
        mixture, particles=particles, replicas=replicas, seed=seed, shear=shear, duration=duration,
        burn_in=burn_in, h=h, estimator=estimator, thermostat=thermostat, bins=bins, measure=measure,
        max_steps=max_steps,
    )
    R = params["replicas"]
    check_memory(system, R, layout["nbins"])
    if checkpoint == "auto":
        checkpoint = default_checkpoint_path(params)
    if checkpoint is not None:
        checkpoint = os.fspath(checkpoint)
    cfg = _configs(system, params, shears, layout)

    state = None
    wall_before = 0.0
    if checkpoint is not None and resume and os.path.exists(checkpoint):
        state, meta = _ckpt.load(checkpoint)
        _ckpt.check_run(checkpoint, state, meta, params, system, layout["nbins"])
        wall_before = float(meta.get("wall_seconds", 0.0))
    elif resume and checkpoint is not None:
        warnings.warn(f"no checkpoint at {checkpoint}; starting afresh", EsmcWarning, stacklevel=2)
    if state is None:
        state = new_state(system, R, params["seed"], layout["nbins"])
    wall = _execute(system, params, layout, cfg, state, threads=threads, progress=progress, checkpoint=checkpoint,
                    checkpoint_every=checkpoint_every, wall_before=wall_before)
    result = _assemble(mixture, system, params, shears, layout, state, wall, theory)
    result.checkpoint = checkpoint
    if checkpoint is not None and not keep_checkpoint:
        _ckpt.remove(checkpoint)  # and its folder, if esmc made it and it is empty now
    return result


def _execute(system, params, layout, cfg, state, *, threads, progress, checkpoint, checkpoint_every, wall_before):
    """Run the kernel in chunks until every replica has done the run's steps; returns the wall time [s].

    Checkpoints (if ``checkpoint``), progress bar, SIGINT/SIGTERM, and the check of
    the collision fraction per step at the partial temperatures reached.
    """
    R = state.U.shape[0]
    total = layout["total_steps"]
    t_start = time.perf_counter()

    def save():
        if checkpoint is not None:
            meta = {"params": params, "wall_seconds": wall_before + time.perf_counter() - t_start}
            _ckpt.save(checkpoint, state, meta)

    # first chunk size from the expected candidate count; then adapted to CHUNK_SECONDS
    gm = system.pair[:, :, PR_W0] * np.sqrt(system.T0)
    cand_step = float(np.sum(0.5 * system.counts[:, None] * system.pair[:, :, PR_RATE] * gm * params["h"]))
    warned = layout["collision_fraction"] > WARN_COLLISIONS_PER_STEP
    seen = layout["collision_fraction"]
    with _threads(threads):
        nthreads = _numba.get_threads()
        # a guess of the cost of one step of all replicas: 50 ns per candidate
        # and 1 us per replica-step, shared by the threads
        step_cost = R * (5e-8 * cand_step + 1e-6) / min(nthreads, R)
        chunk = max(1, min(int(CHUNK_SECONDS / step_cost), total // 20))
        from tqdm import tqdm

        bar = tqdm(
            total=total, initial=int(state.ist[:, IS_STEP].min()), unit="step", disable=not progress,
            desc=f"esmc {R}x{system.N}", dynamic_ncols=True, leave=True,
        )
        last_save = time.perf_counter()
        first = True
        try:
            with _deferred_signals() as noted:
                while int(state.ist[:, IS_STEP].min()) < total:
                    noted.raise_if_noted()
                    done = int(state.ist[:, IS_STEP].min())
                    t0 = time.perf_counter()
                    _run_kernel(system, cfg, state, layout, chunk)
                    el = time.perf_counter() - t0
                    noted.raise_if_noted()
                    now = int(state.ist[:, IS_STEP].min())
                    bar.update(now - done)
                    if not first and el > 0:
                        chunk = max(1, min(int(chunk * CHUNK_SECONDS / el) + 1, 4 * chunk))
                    first = False
                    # the time step against the collision rate at the partial temperatures reached
                    frac = _measured_fraction(system, state, params["h"])
                    if math.isfinite(frac):
                        seen = max(seen, frac)
                        if frac > MAX_COLLISIONS_PER_STEP:
                            bar.close()
                            raise ValueError(
                                f"h = nu*dt = {params['h']:g} is too large for the collision rate reached during the "
                                f"run: {frac:.3g} of the particles of a species collide in one step at the partial "
                                f"temperatures after {now} steps (limit {MAX_COLLISIONS_PER_STEP:g}); use h <= "
                                f"{_floor3(params['h'] * AUTO_COLLISIONS_PER_STEP / frac)} (or h='auto')"
                            )
                        if frac > WARN_COLLISIONS_PER_STEP and not warned:
                            warned = True
                            warnings.warn(
                                f"h = {params['h']:g}: {frac:.3g} of the particles of a species collide per step at "
                                f"the partial temperatures reached during the run (recommended h <= "
                                f"{_floor3(params['h'] * AUTO_COLLISIONS_PER_STEP / frac)})",
                                EsmcWarning,
                                stacklevel=3,
                            )
                    if checkpoint is not None and time.perf_counter() - last_save >= checkpoint_every:
                        save()
                        last_save = time.perf_counter()
        except (KeyboardInterrupt, _Terminate) as exc:
            bar.close()
            with _signals_ignored():
                save()
            done = int(state.ist[:, IS_STEP].min())
            where = f"; state saved to {checkpoint}" if checkpoint else " (no checkpoint file)"
            kind = "SIGTERM" if isinstance(exc, _Terminate) else "interrupt"
            raise SimulationInterrupted(
                f"{kind} after {done} of {total} steps{where}", checkpoint=checkpoint, steps_done=done,
                total_steps=total,
            ) from None
        bar.close()
    layout["collision_fraction_seen"] = seen
    wall = wall_before + time.perf_counter() - t_start
    if checkpoint is not None:
        # the finished state, so that nothing is lost if the process dies while
        # the results are assembled or written; removed afterwards unless kept
        with _signals_ignored():
            save()
    return wall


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
    particles = _number(particles, "particles", lo=2, integer=True)
    threads = threads_arg(threads)
    system, params, shears, layout = plan(
        mixture, particles=particles, replicas=replicas, seed=seed, shear=shear, duration=duration,
        burn_in=burn_in, h=h, estimator=estimator, thermostat=thermostat, bins=bins, measure=measure,
        max_steps=max_steps,
    )
    a, b = _block_range(block, params["replicas"])
    check_memory(system, b - a, layout["nbins"])
    cfg = _configs(system, params, shears[a:b], layout)
    state = new_state(system, b - a, params["seed"], layout["nbins"], first_replica=a)
    wall = _execute(system, params, layout, cfg, state, threads=threads, progress=False, checkpoint=None,
                    checkpoint_every=0.0, wall_before=0.0)
    ts = timeseries(state.series, system.s)
    rv = replica_averages(ts, window_mask(ts["s"], layout["bin_width"], params["burn_in"]))
    return {
        "block": [a, b],
        "params": _jsonable(params),
        "values": {k: np.asarray(v, float).tolist() for k, v in rv.items()},  # NaN stays NaN (JSON NaN)
        "candidates": state.ist[:, IS_NCAND].tolist(),
        "collisions": state.ist[:, IS_NCOLL].tolist(),
        "bound_raises": state.ist[:, IS_NBOUND].tolist(),
        "collision_fraction": float(layout["collision_fraction_seen"]),
        "relaxation_time": float(layout["relaxation_time"]),
        "wall_seconds": float(wall),
    }


def combine(mixture, blocks, *, theory: bool = True) -> SimulationResult:
    """The :class:`SimulationResult` of replica blocks from :func:`simulate_block` (any order).

    The blocks must belong to one run (equal ``params``) and cover its replicas
    exactly once.  The estimates are those :func:`simulate` gives for the same
    run, bit for bit; ``series`` is empty (blocks keep only window averages) and
    ``wall_seconds`` is the sum over blocks.

    Raises
    ------
    ValueError
        For blocks of different runs, overlapping blocks or missing replicas.
    """
    blocks = sorted(blocks, key=lambda bl: bl["block"][0])
    if not blocks:
        raise ValueError("combine needs at least one block")
    params = blocks[0]["params"]
    for bl in blocks[1:]:
        if bl["params"] != params:
            raise ValueError("blocks belong to different runs (parameters differ)")
    R = params["replicas"]
    cover = [r for bl in blocks for r in range(*bl["block"])]
    if cover != list(range(R)):
        raise ValueError(f"blocks must cover replicas 0..{R - 1} exactly once; got {[bl['block'] for bl in blocks]}")
    system = build_system(mixture, params["particles"]) if _mixture_params(mixture) == params["mixture"] else None
    if system is None:
        raise ValueError("combine: the mixture is not the one the blocks were run for")
    rv = {k: np.concatenate([np.asarray(bl["values"][k], float) for bl in blocks]) for k in blocks[0]["values"]}
    shears = np.array([params["shear"][r % len(params["shear"])] for r in range(R)], float)
    cand = np.concatenate([np.asarray(bl["candidates"], np.int64) for bl in blocks])
    coll = np.concatenate([np.asarray(bl["collisions"], np.int64) for bl in blocks])
    raises = int(sum(int(x) for bl in blocks for x in bl["bound_raises"]))
    extra = dict(collision_fraction=max(float(bl["collision_fraction"]) for bl in blocks),
                 relaxation_time=float(blocks[0]["relaxation_time"]))
    wall = float(sum(float(bl["wall_seconds"]) for bl in blocks))
    return _result(mixture, system, params, shears, rv, cand, coll, raises, wall, theory, {}, extra)


def _assemble(mixture, system, params, shears, layout, state, wall, theory):
    """Estimates, standard errors and time series from a finished state."""
    ts = timeseries(state.series, system.s)
    rv = replica_averages(ts, window_mask(ts["s"], layout["bin_width"], params["burn_in"]))
    extra = dict(collision_fraction=float(layout.get("collision_fraction_seen", layout["collision_fraction"])),
                 relaxation_time=float(layout["relaxation_time"]))
    return _result(mixture, system, params, shears, rv, state.ist[:, IS_NCAND], state.ist[:, IS_NCOLL],
                   int(state.ist[:, IS_NBOUND].sum()), wall, theory, ts, extra)


def _result(mixture, system, params, shears, rv, cand, coll, raises, wall, theory, ts, extra):
    """The :class:`SimulationResult` from per-replica window averages ``rv`` (shared by simulate and combine)."""
    R = params["replicas"]
    rv = dict(rv)
    rv["shear"] = np.asarray(shears, float)
    names = tuple(params.get("measure", DIAGNOSTICS))
    if R < 2:
        warnings.warn("one replica: no standard errors (they come from the spread over replicas)", EsmcWarning,
                      stacklevel=3)

    def ms(key):
        m, se = mean_stderr(rv[key])
        return m, se

    sheared = bool(np.all(rv["shear"] > 0))
    eta = eta_se = etak = etak_se = etac = etac_se = None
    est = {}
    if sheared and "eta" in names:
        est = eta_estimate(rv["eta"], rv["a_star2"], rv["shear"], params["estimator"], _defaults.CONFIDENCE)
        if params["estimator"] == "extrapolate":
            a2 = rv["a_star2"]
            eta, eta_se, _, _ = fit_a2(a2, rv["eta"], rv["shear"])
            etak, etak_se, _, _ = fit_a2(a2, rv["eta_kinetic"], rv["shear"])
            etac, etac_se, _, _ = fit_a2(a2, rv["eta_collisional"], rv["shear"])
        else:
            eta, eta_se = (float(x) for x in ms("eta"))
            etak, etak_se = (float(x) for x in ms("eta_kinetic"))
            etac, etac_se = (float(x) for x in ms("eta_collisional"))
    gamma, gamma_se = ms("gamma")
    c = c_se = None
    if "c" in names:
        c, c_se = ms("c")
    zeta = zeta_se = None
    if "zeta" in names:
        zeta, zeta_se = (float(x) for x in ms("zeta"))
    p = p_se = pk = pc = None
    if "pressure" in names:
        p, p_se = (float(x) for x in ms("pressure"))
        pk = float(ms("pressure_kinetic")[0])
        pc = float(ms("pressure_collisional")[0])
    candidates = int(np.sum(cand))
    collisions = int(np.sum(coll))
    cpp = 2.0 * collisions / (system.N * R)
    window_coll = float(np.sum(rv["collisions"]))
    clipped = float(np.sum(rv["clipped"]) / window_coll) if window_coll > 0 else 0.0
    if clipped > WARN_CLIPPED:
        warnings.warn(
            f"the bounds omega_max were too low during the measurement window: {clipped:.2g} of the collision "
            f"rate per accepted collision was lost before they were raised ({raises} raises); the collision "
            "rate and every average are biased by about that much (raise burn_in, or esmc.state.W_SIGMAS)",
            EsmcWarning,
            stacklevel=3,
        )

    checked = [eta, etak, etac, float(np.mean(rv["a_star"])), zeta, p, pk, pc, cpp, *np.ravel(gamma)]
    checked += [] if c is None else list(np.ravel(c))
    if not all(x is None or math.isfinite(x) for x in checked):
        raise RuntimeError(f"the simulation produced non-finite values: {checked}")

    th = theory_values(mixture) if theory else None
    return SimulationResult(
        eta=eta, eta_stderr=eta_se, eta_kinetic=etak, eta_kinetic_stderr=etak_se, eta_collisional=etac,
        eta_collisional_stderr=etac_se, a_star=float(np.mean(rv["a_star"])), gamma=np.asarray(gamma),
        gamma_stderr=np.asarray(gamma_se), c=None if c is None else np.asarray(c),
        c_stderr=None if c_se is None else np.asarray(c_se), zeta=zeta, zeta_stderr=zeta_se, pressure=p,
        pressure_stderr=p_se, pressure_kinetic=pk, pressure_collisional=pc, collisions_per_particle=float(cpp),
        candidates=candidates, collisions=collisions, wall_seconds=float(wall), theory=th, series=ts,
        replica_values=rv, params=params, estimator=params["estimator"], diagnostics=names, bound_raises=raises,
        clipped_fraction=clipped, eta_ci95=est.get("ci"), eta_dof=est.get("dof"), eta_bias=est.get("bias"),
        eta_slope=est.get("slope"), eta_slope_stderr=est.get("slope_stderr"), **extra,
    )
