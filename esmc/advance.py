"""One ESMC time step, and the replica-parallel kernel that runs many.

A step (Section V, in the paper's order):

1. :math:`\\Delta t = h/\\nu(T)` with :math:`\\nu = \\sqrt\\pi n\\sigma_{ab}^{d-1} v_0(T)` (61), so that
   :math:`\\nu\\Delta t = h` stays fixed while the shearing work heats the system;
2. free streaming under the shear, :math:`V_x\\to V_x - aV_y\\Delta t` (:mod:`esmc.stream`);
3. the collision stage (:mod:`esmc.collide`);
4. the Gaussian thermostat :math:`\\xi = \\zeta` (62): all velocities scaled so that the
   energy dissipated by inelasticity in this step,
   :math:`\\sum^\\dagger(1-\\alpha_{ij}^2)\\tfrac12\\frac{m_im_j}{m_i+m_j}(g\\cdot\\hat\\sigma)^2`, is restored.

   The paper takes :math:`\\zeta` "from the temperature drop in the collision stage".
   Under shear that drop also contains the collisional part of the viscous
   heating, :math:`-\\tfrac{2}{3n}aP^c_{xy}` (:math:`-\\tfrac{2}{dn}aP^c_{xy}` in d dimensions; each collision in the Lagrangian frame moves
   momentum across the velocity difference :math:`a\\sigma_{ij}\\hat\\sigma_y`), which is
   not part of :math:`\\zeta` (23) and which the energy balance (63),
   :math:`\\partial_tT = -\\tfrac{2}{3n}aP_{xy}` (d = 2: :math:`-\\tfrac1n aP_{xy}`), keeps.  Restoring only the
   dissipation makes (63) hold exactly; the two choices differ at
   :math:`O(a^{*2})`, which does not enter :math:`\\eta^*`.  At :math:`a = 0` they coincide.
5. measurements into the time-series bin (O(s) per step, :mod:`esmc.measure`);
6. a rebase (O(N)) when :math:`S` has drifted far from the identity or after about
   ``CF_CREB * N`` collisions; at a rebase the bounds :math:`\\omega_{\\max}` follow the
   partial temperatures (``retune_bounds``).

What the collision stage and step 5 measure beyond what the dynamics needs is
set by the bit mask ``CF_MEAS`` (``MEAS_*`` of :mod:`esmc.layout`); the
dynamics does not depend on it.

Dimension.  ``CF_DIM`` is d = 3 (spheres) or 2 (disks): the temperature is
:math:`T = \\sum m V^2/(dN)`, the cooling rate :math:`\\zeta = (\\text{energy lost})/(\\tfrac d2 NT\\Delta t)`,
the fourth moments are reduced by the Maxwellian :math:`\\langle V^4\\rangle = d(d+2)(T/m)^2`, and the
collision stage draws :math:`\\hat\\sigma` on the sphere or on the circle.  For d = 3 every expression
is the one it was before disks were added (``dim * ntot`` with ``dim = 3.0`` is ``3.0 * ntot``,
``dim * (dim + 2.0)`` is 15.0), so 3-d runs are bit for bit unchanged.

All per-replica state lives in arrays (see :mod:`esmc.state`; their layout: :mod:`esmc.layout`), so a run can be
stopped after any call of :func:`advance` and resumed bit-for-bit.
"""

from __future__ import annotations

import numpy as np

from ._numba import jit, pjit, prange
from .collide import BOUND_SIGMAS, collide
from .layout import (
    A_CLIP,
    A_D2,
    A_D2RB,
    A_NBOUND,
    A_NCAND,
    A_NCOLL,
    A_PC,
    A_PC70,
    CF_A,
    CF_CREB,
    CF_DIM,
    CF_GREB,
    CF_H,
    CF_LREB,
    CF_MEAS,
    CF_NTOT,
    CF_NUC,
    CF_T0,
    CF_THERMO,
    IS_NBOUND,
    IS_NCAND,
    IS_NCOLL,
    IS_NREB,
    IS_SINCE,
    IS_STEP,
    MEAS_LITERAL,
    MEAS_MOM4,
    MEAS_PC,
    MEAS_ZETA,
    NACC,
    PR_ELL,
    S_ASTAR,
    S_CLIP,
    S_LNT,
    S_NBOUND,
    S_NCAND,
    S_NCOLL,
    S_NSTEPS,
    S_NU,
    S_PC,
    S_PC70,
    S_PK,
    S_SPECIES,
    S_ZETA,
    S_ZETA_ACC,
    ST_GAM,
    ST_LAM,
    ST_SNU,
    ST_TIME,
)
from .measure import kinetic_energy2, species_second, species_v2, species_v4
from .stream import rebase, stream, thermostat_factor

# The layout of the run constants (CF_*), the per-replica scalars (ST_*) and counters (IS_*) is in
# esmc.layout.


@jit
def retune_bounds(wmax, sums, off, masses, pair, T, a, dim):
    """Let the bounds :math:`g_{\\max}` follow the partial temperatures (at a rebase).

    The initial bound of pair (i, j) is ``BOUND_SIGMAS`` thermal standard deviations
    of :math:`g\\cdot\\hat\\sigma` at :math:`T_i = T_j = T` (:mod:`esmc.state`); an
    underestimated one is raised on the fly by the collision stage and reset here.  When the
    partial temperatures :math:`T_i = \\gamma_iT` move away from *T* (mixtures of
    very different masses: :math:`\\gamma_i` from 0.01 to 2 at :math:`m_1/m_2 = 10^3`) that
    bound becomes too low (lost acceptance probability, raised on the fly) or
    far too high (wasted candidates).  Here it is set to the same number of
    standard deviations (``BOUND_SIGMAS``) of the current :math:`\\sqrt{T_i/m_i + T_j/m_j}`, plus the shear
    shift :math:`a\\sigma_{ij}/2`, whenever that is above the current bound or below
    half of it.  ``wmax`` is in units of :math:`\\sqrt T`; ``dim`` is the dimension d
    (:math:`T_i/m_i = \\sum_k|V_k|^2/(dN_i)`).
    """
    s = masses.shape[0]
    rt = np.sqrt(T)
    for i in range(s):
        ni = off[i + 1] - off[i]
        vi = species_v2(sums[i], 1.0, 0.0) / (dim * ni)  # T_i/m_i (U = V right after a rebase)
        for j in range(s):
            nj = off[j + 1] - off[j]
            vj = species_v2(sums[j], 1.0, 0.0) / (dim * nj)
            want = (BOUND_SIGMAS * np.sqrt(vi + vj) + 0.5 * a * pair[i, j, PR_ELL]) / rt
            cur = wmax[i, j]
            if want > cur or want < 0.5 * cur:
                wmax[i, j] = want


@jit
def step(U, off, masses, pair, cfg, st, ist, carry, wmax, sums, rng, acc, series, bin_steps, tmp):
    """Advance one replica by one time step (see the module docstring).

    ``series`` is this replica's ``(nbins, n_series(s))`` array; the step is
    accumulated into bin ``step // bin_steps`` (dropped past the last bin).
    ``acc`` (NACC) and ``tmp`` (6) are scratch.
    """
    s = masses.shape[0]
    ntot = cfg[CF_NTOT]
    a = cfg[CF_A]
    lam = st[ST_LAM]
    gam = st[ST_GAM]
    flags = int(cfg[CF_MEAS])
    # dimension d: T = sum m V^2/(d N); d(d+2) (T/m)^2 is the Maxwellian <V^4>
    dim = cfg[CF_DIM]
    qnorm = dim * (dim + 2.0)

    e2 = kinetic_energy2(sums, masses, lam, gam)
    T = e2 / (dim * ntot)
    sqrt_t = np.sqrt(T)
    nu = cfg[CF_NUC] * sqrt_t
    dt = cfg[CF_H] / nu

    # 2. free streaming
    gam = stream(gam, a, dt)

    # 3. collisions
    for q in range(NACC):
        acc[q] = 0.0
    collide(U, off, pair, lam, gam, a, dt, sqrt_t, carry, wmax, sums, rng, acc, flags, int(dim))

    # 4. thermostat: restore the energy dissipated by inelasticity
    e2a = kinetic_energy2(sums, masses, lam, gam)
    if cfg[CF_THERMO] != 0.0:
        lam = lam * thermostat_factor(e2a, acc[A_D2])
    # The collisions of this step happened while T fell from T to T_after
    # (by zeta dt T, the sawtooth of the split thermostat); the per-collision
    # transfer and dissipation scale with the temperature at which they
    # happen, so they are reduced with the mean of the two.  (With T at the
    # start of the step, p^c* would be low by zeta* h p^c*/2, 5e-4 at Fig. 5's
    # point: an O(dt) error made O(dt^2).)
    T_coll = 0.5 * (e2 + e2a) / (dim * ntot)

    st[ST_LAM] = lam
    st[ST_GAM] = gam
    st[ST_SNU] += cfg[CF_H]
    st[ST_TIME] += dt
    n_step = ist[IS_STEP]
    ist[IS_STEP] = n_step + 1
    ncoll = int(acc[A_NCOLL])
    ist[IS_NCAND] += int(acc[A_NCAND])
    ist[IS_NCOLL] += ncoll
    ist[IS_SINCE] += ncoll
    ist[IS_NBOUND] += int(acc[A_NBOUND])

    # 5. measurements
    b = n_step // bin_steps
    if b < series.shape[0]:
        e2e = kinetic_energy2(sums, masses, lam, gam)
        T_end = e2e / (dim * ntot)
        row = series[b]
        row[S_NU] = st[ST_SNU]
        row[S_NSTEPS] += 1.0
        row[S_ASTAR] += a / (cfg[CF_NUC] * np.sqrt(T_end))
        # kinetic pressure tensor (69) / nT: sum_i m_i sum_k V V / (N T)
        inv = 1.0 / (ntot * T_end)
        for i in range(s):
            species_second(sums[i], lam, gam, tmp)
            for q in range(6):
                row[S_PK + q] += masses[i] * tmp[q] * inv
        # collisional transfer (70) / nT = sum X / (N T dt), T and dt of the collision stage
        invc = 1.0 / (ntot * T_coll * dt)
        if flags & MEAS_PC:
            for q in range(6):
                row[S_PC + q] += acc[A_PC + q] * invc
        # zeta* = zeta/nu, zeta = (energy lost)/((d/2) N T dt)
        invz = 1.0 / (dim * ntot * T_coll * cfg[CF_H])
        if flags & MEAS_ZETA:
            row[S_ZETA] += acc[A_D2RB] * invz
        if flags & MEAS_LITERAL:
            for q in range(6):
                row[S_PC70 + q] += acc[A_PC70 + q] * invc
            row[S_ZETA_ACC] += acc[A_D2] * invz
        row[S_NCAND] += acc[A_NCAND]
        row[S_NCOLL] += acc[A_NCOLL]
        row[S_NBOUND] += acc[A_NBOUND]
        row[S_CLIP] += acc[A_CLIP]
        row[S_LNT] += np.log(T_end / cfg[CF_T0])
        for i in range(s):
            ni = off[i + 1] - off[i]
            v2 = species_v2(sums[i], lam, gam)
            ti_over_m = v2 / (dim * ni)  # T_i/m_i
            row[S_SPECIES + i] += masses[i] * ti_over_m / T_end
            if flags & MEAS_MOM4:
                # q_i = m_i^2 <V^4>_i / (d(d+2) T^2) (d = 3: 15); c_i = 2(<q_i>/<gamma_i>^2 - 1) from the averages
                v4 = species_v4(sums[i], lam, gam)
                row[S_SPECIES + s + i] += masses[i] * masses[i] * (v4 / ni) / (qnorm * T_end * T_end)

    # 6. rebase when S has drifted or enough collisions have accumulated round-off
    if (
        abs(gam) > cfg[CF_GREB]
        or abs(np.log(lam)) > cfg[CF_LREB]
        or ist[IS_SINCE] > cfg[CF_CREB] * ntot
    ):
        rebase(U, off, masses, sums, lam, gam)
        st[ST_LAM] = 1.0
        st[ST_GAM] = 0.0
        ist[IS_SINCE] = 0
        ist[IS_NREB] += 1
        retune_bounds(wmax, sums, off, masses, pair, kinetic_energy2(sums, masses, 1.0, 0.0) / (dim * ntot), a, dim)


@pjit
def advance(U, off, masses, pair, cfg, st, ist, carry, wmax, sums, rng, series, bin_steps, nsteps, stop_step):
    """Advance every replica by ``nsteps`` steps, but no replica past ``stop_step`` steps.

    ``cfg`` is ``(R, NCF)``: each replica has its own run constants (replicas
    may run at different shear rates).

    Replicas run in parallel (``prange``); each touches only its own rows of
    the state arrays and its own random stream, so the result does not depend
    on the number of threads.
    """
    R = U.shape[0]
    for r in prange(R):
        acc = np.zeros(NACC)
        tmp = np.zeros(6)
        for _ in range(nsteps):
            if ist[r, IS_STEP] >= stop_step:
                break
            step(
                U[r], off, masses, pair, cfg[r], st[r], ist[r], carry[r], wmax[r], sums[r], rng[r],
                acc, series[r], bin_steps, tmp,
            )
