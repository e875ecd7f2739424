"""Measurements at O(1) cost per step: moment sums, pressure tensor, temperatures, cumulants.

The stored velocities are :math:`U_k`; the peculiar velocities are
:math:`V_k = S U_k` with the global map (see :mod:`esmc.stream`)

.. math::
    S = \\lambda \\begin{pmatrix} 1 & -\\gamma & 0\\\\ 0 & 1 & 0\\\\ 0 & 0 & 1\\end{pmatrix},
    \\qquad V = \\lambda\\,(U_x - \\gamma U_y,\\ U_y,\\ U_z),

which accumulates the free streaming under the shear (:math:`\\gamma \\mathrel{+}= a\\Delta t`)
and the thermostat (:math:`\\lambda \\mathrel{*}= 1+\\tfrac12\\zeta\\Delta t`).  Each species
keeps running sums over its particles, updated at every collision (two
particles) and recomputed exactly at every rebase:

=====  ===========================================================
0-5    :math:`\\sum U_xU_x, U_yU_y, U_zU_z, U_xU_y, U_xU_z, U_yU_z`
6-10   :math:`\\sum A^2,\\ AB,\\ 2AC+B^2,\\ BC,\\ C^2` with :math:`A=|U|^2`,
       :math:`B=-2U_xU_y`, :math:`C=U_y^2`, so that
       :math:`|V|^2=\\lambda^2(A+\\gamma B+\\gamma^2C)` and
       :math:`\\sum|V|^4 = \\lambda^4\\sum(A+\\gamma B+\\gamma^2 C)^2`
11-13  :math:`\\sum U_x, U_y, U_z` (momentum check)
=====  ===========================================================

From them the kinetic pressure tensor (69), :math:`P^k = \\sum_i (m_in_i/N_i)\\sum_k V_kV_k`,
the partial temperatures :math:`T_i = m_i\\sum_k|V_k|^2/(dN_i)` (d = 3; d = 2 for disks, whose
:math:`U_z` is zero throughout) and the fourth moments :math:`\\langle V^4\\rangle_i` follow by
contraction with :math:`S`, at a cost independent of the number of particles.
"""

from __future__ import annotations

from ._numba import jit

# ---- layout of the per-species sums ------------------------------------
M_XX, M_YY, M_ZZ, M_XY, M_XZ, M_YZ = 0, 1, 2, 3, 4, 5
Q_0, Q_1, Q_2, Q_3, Q_4 = 6, 7, 8, 9, 10
P_X, P_Y, P_Z = 11, 12, 13
NSUM = 14

# ---- layout of a time-series bin (per replica) --------------------------
# Each entry except S_NU is the sum over the steps of the bin of a per-step
# value; divide by the number of steps in the bin (column NSTEPS).
S_NU = 0  # nu-time  s = int nu dt  at the end of the bin [-] (assigned, not summed)
S_NSTEPS = 1  # steps accumulated in the bin
S_ASTAR = 2  # reduced shear rate a* = a/nu(T) [-]
S_PK = 3  # 6 entries: kinetic pressure tensor (69) / nT, order xx yy zz xy xz yz [-]
S_PC = 9  # 6 entries: collisional transfer (70) / nT, Rao-Blackwellised estimator [-]
S_PC70 = 15  # 6 entries: collisional transfer (70) / nT, literal sum over accepted collisions [-]
S_ZETA = 21  # zeta* = zeta/nu from the dissipation, Rao-Blackwellised (eq. (23)) [-]
S_ZETA_ACC = 22  # zeta* from the energy actually dissipated in accepted collisions [-]
S_NCAND = 23  # collision candidates in the step
S_NCOLL = 24  # accepted collisions in the step
S_LNT = 25  # ln(T/T(0)) [-]
S_NBOUND = 26  # raises of a bound omega_max in the step (see esmc.collide)
S_CLIP = 27  # acceptance probability lost to too-low bounds in the step: sum of (omega/omega_max - 1) [-]
S_SPECIES = 28  # then s entries gamma_i = T_i/T, then s entries q_i = m_i^2 <V^4>_i/(d(d+2) T^2) (d = 3: 15)
# The fourth cumulant (43) is c_i = 2(<q_i>/<gamma_i>^2 - 1) from averages of q_i and gamma_i
# (esmc.estimate): a ratio of averages, not an average of per-step ratios, which would carry
# a bias of -4/(3 N_i + 2) (Maxwellian, N_i particles of species i).

#: Diagnostics switches (bit mask ``CF_MEAS`` of :mod:`esmc.advance`): what the collision
#: stage and the per-step measurement compute besides what the dynamics needs.
MEAS_PC = 1  # Rao-Blackwellised collisional transfer (70), every candidate: P^c (eta*, p*)
MEAS_ZETA = 2  # Rao-Blackwellised dissipation, every candidate: zeta* (23)
MEAS_MOM4 = 4  # fourth-moment sums, every accepted collision: c_i (43)
MEAS_LITERAL = 8  # literal (70) and dissipation sums over accepted collisions (checks)
MEAS_ALL = MEAS_PC | MEAS_ZETA | MEAS_MOM4 | MEAS_LITERAL


def n_series(s: int) -> int:
    """Number of entries of a time-series bin for ``s`` species."""
    return S_SPECIES + 2 * s


@jit
def add_particle(sums, i, ux, uy, uz, sign):
    """Add (``sign = +1``) or remove (``-1``) one particle's contribution to the sums of species ``i``."""
    xx = ux * ux
    yy = uy * uy
    xy = ux * uy
    A = xx + yy + uz * uz
    B = -2.0 * xy
    C = yy
    sums[i, M_XX] += sign * xx
    sums[i, M_YY] += sign * yy
    sums[i, M_ZZ] += sign * (uz * uz)
    sums[i, M_XY] += sign * xy
    sums[i, M_XZ] += sign * (ux * uz)
    sums[i, M_YZ] += sign * (uy * uz)
    sums[i, Q_0] += sign * (A * A)
    sums[i, Q_1] += sign * (A * B)
    sums[i, Q_2] += sign * (2.0 * A * C + B * B)
    sums[i, Q_3] += sign * (B * C)
    sums[i, Q_4] += sign * (C * C)
    sums[i, P_X] += sign * ux
    sums[i, P_Y] += sign * uy
    sums[i, P_Z] += sign * uz


@jit
def add_particle2(sums, i, ux, uy, uz, sign):
    """:func:`add_particle` without the fourth-moment sums (6-10), for runs that do not measure c_i."""
    xy = ux * uy
    sums[i, M_XX] += sign * (ux * ux)
    sums[i, M_YY] += sign * (uy * uy)
    sums[i, M_ZZ] += sign * (uz * uz)
    sums[i, M_XY] += sign * xy
    sums[i, M_XZ] += sign * (ux * uz)
    sums[i, M_YZ] += sign * (uy * uz)
    sums[i, P_X] += sign * ux
    sums[i, P_Y] += sign * uy
    sums[i, P_Z] += sign * uz


@jit
def recompute_sums(U, off, sums):
    """Exact O(N) recomputation of every species' sums (at a rebase and at start)."""
    s = off.shape[0] - 1
    for i in range(s):
        for q in range(NSUM):
            sums[i, q] = 0.0
        for k in range(off[i], off[i + 1]):
            add_particle(sums, i, U[k, 0], U[k, 1], U[k, 2], 1.0)


@jit
def species_second(sums_i, lam, gam, out):
    """:math:`\\sum_k V_kV_k` of one species from its sums; ``out`` gets xx yy zz xy xz yz."""
    l2 = lam * lam
    uxx = sums_i[M_XX]
    uyy = sums_i[M_YY]
    uxy = sums_i[M_XY]
    out[0] = l2 * (uxx - 2.0 * gam * uxy + gam * gam * uyy)
    out[1] = l2 * uyy
    out[2] = l2 * sums_i[M_ZZ]
    out[3] = l2 * (uxy - gam * uyy)
    out[4] = l2 * (sums_i[M_XZ] - gam * sums_i[M_YZ])
    out[5] = l2 * sums_i[M_YZ]


@jit
def species_v2(sums_i, lam, gam):
    """:math:`\\sum_k |V_k|^2` of one species."""
    return lam * lam * (
        sums_i[M_XX] + sums_i[M_YY] + sums_i[M_ZZ] - 2.0 * gam * sums_i[M_XY] + gam * gam * sums_i[M_YY]
    )


@jit
def species_v4(sums_i, lam, gam):
    """:math:`\\sum_k |V_k|^4` of one species."""
    l4 = (lam * lam) * (lam * lam)
    g = gam
    return l4 * (
        sums_i[Q_0]
        + g * (2.0 * sums_i[Q_1] + g * (sums_i[Q_2] + g * (2.0 * sums_i[Q_3] + g * sums_i[Q_4])))
    )


@jit
def kinetic_energy2(sums, masses, lam, gam):
    """:math:`\\sum_k m_k|V_k|^2` (twice the kinetic energy) over all species."""
    e = 0.0
    for i in range(masses.shape[0]):
        e += masses[i] * species_v2(sums[i], lam, gam)
    return e
