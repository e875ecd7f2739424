"""Rate physics of a simulated system: relaxation times, collisions per step, and the time-step check.

The ESMC splits every step into free streaming and collisions, an :math:`O(\\Delta t)`
approximation that holds while the fraction of a species' particles colliding in
one step stays small against 1.  :func:`collision_fractions` gives that fraction
for Maxwellians at given partial temperatures, ``measured_fraction`` at the
partial temperatures a running state has reached, and :func:`check_time_step` is
the one check of the time step against it, used by the planner (before the run,
:func:`esmc.planner.plan`) and by the run loop (during it, :mod:`esmc.driver`).
:func:`relaxation_times` sets the automatic burn-in.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .layout import PR_MUIJ, PR_MUJI, PR_RATE, PR_W0, ST_GAM, ST_LAM
from .measure import species_v2
from .state import EsmcWarning, System

__all__ = ["relaxation_times", "collision_fractions", "measured_fraction", "check_time_step",
           "MAX_COLLISIONS_PER_STEP", "WARN_COLLISIONS_PER_STEP", "AUTO_COLLISIONS_PER_STEP"]

#: Fraction of the particles of a species that may collide in one step before
#: the run is refused: the ESMC splits streaming and collisions, an O(dt)
#: approximation that must stay small against the mean free time.
MAX_COLLISIONS_PER_STEP = 0.2
#: Above this a warning is issued (the paper uses ~0.005-0.01).
WARN_COLLISIONS_PER_STEP = 0.05
#: ``h="auto"``: the largest fraction of a species' particles colliding per step
#: (the paper's runs: 0.005-0.01), and never above the default h.
AUTO_COLLISIONS_PER_STEP = 0.01


def relaxation_times(system: System) -> np.ndarray:
    """Velocity relaxation time of each species, :math:`\\nu\\tau_i` [-], shape (s,).

    .. math::
        1/\\tau_i = \\sum_j 2\\mu_{ij}\\mu_{ji}\\,\\omega_{ij},
        \\qquad \\omega_{ij} = \\pi\\sigma_{ij}^2 n_j\\chi_{ij}\\sqrt{8T(1/m_i+1/m_j)/\\pi},

    the rate at which collisions with species *j* (:math:`\\omega_{ij}` per particle of
    *i*, equilibrium at :math:`T(0)`; d = 2: :math:`\\omega_{ij} = 2\\sigma_{ij}n_j\\chi_{ij}\\langle g\\rangle`,
    :meth:`esmc.state.System.pair_frequencies`) randomise the velocity of an *i* particle: each
    transfers a fraction :math:`2\\mu_{ij}\\mu_{ji}` of the pair's relative kinetic energy.
    For one species :math:`\\nu\\tau = 1` (dilute spheres; 2 for dilute disks, which collide once per
    :math:`1/\\nu` where spheres collide twice); for a heavy species among light ones
    it grows as :math:`m_i/m_j` (:math:`\\nu\\tau \\approx 23` for the heavy species at
    :math:`m_1/m_2 = 10^3`, :math:`\\phi = 0.2`), and the initial transient of its stress lasts that long.
    """
    m = system.masses
    inv = 1.0 / m[:, None] + 1.0 / m[None, :]
    omega = system.pair_frequencies(system.T0, inv)
    rate = 2.0 * system.pair[:, :, PR_MUIJ] * system.pair[:, :, PR_MUJI] * omega
    return 1.0 / rate.sum(axis=1)


def collision_fractions(system: System, h: float, gamma=None) -> np.ndarray:
    """Fraction of each species' particles that collide in one step of :math:`\\nu\\Delta t = h`, shape (s,).

    :math:`\\omega_i\\Delta t`, :math:`\\omega_i = \\sum_j \\pi\\sigma_{ij}^2n_j\\chi_{ij}
    \\sqrt{8T(\\gamma_i/m_i+\\gamma_j/m_j)/\\pi}` for Maxwellians at the partial temperatures
    :math:`T_i = \\gamma_iT` (default :math:`\\gamma_i = 1`), with :math:`\\nu(T)\\Delta t = h`
    (d = 2: the disk frequencies of :meth:`esmc.state.System.pair_frequencies`).
    """
    g = np.ones(system.s) if gamma is None else np.asarray(gamma, float)
    m = system.masses
    v = g[:, None] / m[:, None] + g[None, :] / m[None, :]
    omega = np.sum(system.pair_frequencies(system.T0, v), axis=1)
    return omega * h  # nu(T0) = 1: dt = h at T0, and omega and nu both scale with sqrt(T)


def candidates_per_step(system: System, h: float) -> float:
    """Expected collision candidates of one step of one replica at :math:`T(0)` with the initial bounds [-].

    :math:`\\sum_{ij}\\tfrac12 N_i\\,\\omega^{(ij)}_{\\max}\\Delta t` (:mod:`esmc.collide`).
    """
    gm = system.pair[:, :, PR_W0] * np.sqrt(system.T0)
    return float(np.sum(0.5 * system.counts[:, None] * system.pair[:, :, PR_RATE] * gm * h))


def measured_fraction(system: System, state, h: float) -> float:
    """Largest fraction of a species' particles colliding per step now (from the partial temperatures) [-].

    :func:`collision_fractions` at the :math:`T_i/T` of each replica of ``state``
    (an :class:`esmc.state.State`), the largest over species and replicas; NaN if no
    replica has a finite, positive temperature.
    """
    worst = 0.0
    T_all = None
    for r in range(state.U.shape[0]):
        lam, gam = float(state.st[r, ST_LAM]), float(state.st[r, ST_GAM])
        v = np.array([species_v2(state.sums[r, i], lam, gam) for i in range(system.s)]) / (
            float(system.dimension) * system.counts)
        T_i = system.masses * v
        T = float(np.sum(system.counts * T_i) / system.N)
        if not (T > 0 and np.all(np.isfinite(T_i))):
            continue
        T_all = T
        worst = max(worst, float(collision_fractions(system, h, T_i / T).max()))
    return worst if T_all is not None else float("nan")


def stationary_gamma(mixture):
    """The theory's temperature ratios of the homogeneous state (None if unavailable).

    Used only to check the time step (:func:`esmc.planner.plan`: the collision fraction at the
    stationary :math:`T_i/T` as well as at equal temperatures).  Without it (no theory, no
    solution, or no two-dimensional theory for disks) the check is made at equal temperatures
    alone, and the run loop checks again at the partial temperatures reached.
    """
    try:
        import granvisc

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            g = np.asarray(granvisc.homogeneous_state(mixture, on_failure="nan").gamma, float).reshape(-1)
    except Exception:  # no theory, or no solution: the equilibrium estimate stands alone
        return None
    return g if np.all(np.isfinite(g)) and np.all(g > 0) else None


def floor3(x: float) -> str:
    """``x`` rounded down to 3 significant digits (a recommended bound that is safe as printed)."""
    if not (x > 0 and math.isfinite(x)):
        return f"{x:.3g}"
    e = math.floor(math.log10(x)) - 2
    return f"{math.floor(x / 10.0**e) * 10.0**e:.3g}"


def check_time_step(h: float, fraction: float, *, where: str = "", after_steps: int | None = None,
                    warn: bool = True, stacklevel: int = 2) -> bool:
    """The check of the time step against the collision rate, before the run and during it.

    Parameters
    ----------
    h : float
        Time step :math:`\\nu\\Delta t` [-].
    fraction : float
        Largest fraction of a species' particles colliding in one step [-]
        (:func:`collision_fractions` before the run, ``measured_fraction`` during it).
    where : str
        Before the run: where the fraction was evaluated, for the messages (e.g.
        ``" at the stationary temperature ratios T_i/T = ..."``; empty: at equal temperatures).
    after_steps : int, optional
        During the run: the steps done when ``fraction`` was measured at the partial
        temperatures reached (``None``: the check before the run).
    warn : bool
        Warn above ``WARN_COLLISIONS_PER_STEP`` (``False`` where that was warned about already).
    stacklevel : int
        Of the warning, as for :func:`warnings.warn` called by the caller.

    Returns
    -------
    bool
        ``fraction > WARN_COLLISIONS_PER_STEP``.

    Raises
    ------
    ValueError
        ``fraction > MAX_COLLISIONS_PER_STEP``; the message gives the h that would
        put it at ``AUTO_COLLISIONS_PER_STEP`` (that of ``h="auto"``).

    Warns
    -----
    EsmcWarning
        ``fraction > WARN_COLLISIONS_PER_STEP`` (if ``warn``).
    """
    if fraction > MAX_COLLISIONS_PER_STEP:
        safe = floor3(h * AUTO_COLLISIONS_PER_STEP / fraction)
        if after_steps is None:
            raise ValueError(
                f"h = nu*dt = {h:g} is too large for the collision rate: {fraction:.3g} of the particles of a "
                f"species would collide in one step{where} (limit {MAX_COLLISIONS_PER_STEP:g}); use h <= "
                f"{safe} (or h='auto')"
            )
        raise ValueError(
            f"h = nu*dt = {h:g} is too large for the collision rate reached during the "
            f"run: {fraction:.3g} of the particles of a species collide in one step at the partial "
            f"temperatures after {after_steps} steps (limit {MAX_COLLISIONS_PER_STEP:g}); use h <= "
            f"{safe} (or h='auto')"
        )
    high = fraction > WARN_COLLISIONS_PER_STEP
    if high and warn:
        safe = floor3(h * AUTO_COLLISIONS_PER_STEP / fraction)
        if after_steps is None:
            message = (f"h = {h:g}: {fraction:.3g} of the particles collide per step{where}; the streaming/collision "
                       f"splitting error grows with it (recommended h <= {safe}, or h='auto')")
        else:
            message = (f"h = {h:g}: {fraction:.3g} of the particles of a species collide per step at "
                       f"the partial temperatures reached during the run (recommended h <= {safe})")
        warnings.warn(message, EsmcWarning, stacklevel=stacklevel + 1)
    return high
