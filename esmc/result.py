"""The result of a run: :class:`SimulationResult`, its JSON summary, and the estimates from window averages.

``assemble`` turns a finished :class:`esmc.state.State` into a
:class:`SimulationResult`; :func:`combine` does the same for the replica blocks
of ``esmc.simulate_block`` (``esmc sweep``), bit for bit the numbers
:func:`esmc.simulate` gives for the whole run: both go through ``estimates``.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from . import defaults as _defaults
from .layout import IS_NBOUND, IS_NCAND, IS_NCOLL
from .estimate import eta_estimate, fit_a2, mean_stderr, replica_averages, timeseries, window_mask
from .planner import DIAGNOSTICS, mixture_params
from .state import EsmcWarning, build_system
from .theory import theory_values

__all__ = ["SimulationResult", "combine", "assemble", "estimates", "window_averages", "WARN_CLIPPED"]

#: Acceptance probability lost to too-low bounds omega_max, per accepted collision in the
#: window, above which a warning is issued.
WARN_CLIPPED = 1e-4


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
        Kinetic (69) and collisional (70) parts [-]; ``None`` when :math:`\\eta^*` is.
    a_star : float
        Mean reduced shear rate in the window [-].
    gamma, gamma_stderr : ndarray (s,)
        :math:`\\gamma_i = T_i/T` [-].
    c, c_stderr : ndarray (s,) or None
        Fourth cumulants :math:`c_i = 2(\\langle V^4\\rangle_i/[15(T_i/m_i)^2]-1)` (the theory's
        convention, (43)) [-]; ``None`` when not measured.  In d dimensions the Maxwellian
        :math:`\\langle V^4\\rangle = d(d+2)(T_i/m_i)^2` replaces the 15 (disks: 8), so that
        :math:`c_i` is twice the usual :math:`a_2` in any dimension.
    zeta, zeta_stderr : float or None
        :math:`\\zeta^* = \\zeta/\\nu` (23) [-]; ``None`` when not measured (``measure=``).
    pressure, pressure_stderr : float or None
        :math:`p^* = \\mathrm{tr}(P^k+P^c)/(dnT)` [-] (d = 3, or 2 for disks); ``None`` when not measured.
    pressure_kinetic, pressure_collisional : float or None
        Its parts [-]; ``None`` when not measured.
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
    c: np.ndarray | None
    c_stderr: np.ndarray | None
    zeta: float | None
    zeta_stderr: float | None
    pressure: float | None
    pressure_stderr: float | None
    pressure_kinetic: float | None
    pressure_collisional: float | None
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
        out = {k: jsonable(getattr(self, k)) for k in self.JSON_KEYS}
        out["theory"] = jsonable(self.theory)
        out["params"] = jsonable(self.params)
        return out


def jsonable(v):
    """``v`` with numpy scalars and arrays as Python numbers and lists, NaN and infinities as ``None``."""
    if isinstance(v, dict):
        return {k: jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return [jsonable(x) for x in v.tolist()]
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else None
    return v


def window_averages(state, system, bin_width: float, burn_in: float):
    """Time series of ``state`` and the per-replica averages over the measurement window: ``(series, averages)``."""
    ts = timeseries(state.series, system.s, system.dimension)
    return ts, replica_averages(ts, window_mask(ts["s"], bin_width, burn_in))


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
    if mixture_params(mixture) != params["mixture"]:
        raise ValueError("combine: the mixture is not the one the blocks were run for")
    system = build_system(mixture, params["particles"])
    rv = {k: np.concatenate([np.asarray(bl["values"][k], float) for bl in blocks]) for k in blocks[0]["values"]}
    shears = np.array([params["shear"][r % len(params["shear"])] for r in range(R)], float)
    cand = np.concatenate([np.asarray(bl["candidates"], np.int64) for bl in blocks])
    coll = np.concatenate([np.asarray(bl["collisions"], np.int64) for bl in blocks])
    raises = int(sum(int(x) for bl in blocks for x in bl["bound_raises"]))
    extra = dict(collision_fraction=max(float(bl["collision_fraction"]) for bl in blocks),
                 relaxation_time=float(blocks[0]["relaxation_time"]))
    wall = float(sum(float(bl["wall_seconds"]) for bl in blocks))
    return estimates(mixture, system, params, shears, rv, cand, coll, raises, wall, theory, {}, extra)


def assemble(mixture, system, params, shears, run, state, wall, collision_fraction, theory):
    """Estimates, standard errors and time series from a finished state.

    ``run`` is the :class:`esmc.planner.RunPlan`, ``collision_fraction`` the largest
    fraction of a species' particles colliding per step seen during the run [-].
    """
    ts, rv = window_averages(state, system, run.bin_width, params["burn_in"])
    extra = dict(collision_fraction=float(collision_fraction), relaxation_time=float(run.relaxation_time))
    return estimates(mixture, system, params, shears, rv, state.ist[:, IS_NCAND], state.ist[:, IS_NCOLL],
                     int(state.ist[:, IS_NBOUND].sum()), wall, theory, ts, extra)


def estimates(mixture, system, params, shears, rv, cand, coll, raises, wall, theory, ts, extra):
    """The :class:`SimulationResult` from per-replica window averages ``rv`` (shared by ``assemble`` and :func:`combine`)."""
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
            "rate and every average are biased by about that much (raise burn_in, or esmc.collide.BOUND_SIGMAS)",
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
