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
from .layout import M_XX, M_XY, M_XZ, M_YY, M_YZ, M_ZZ, NSUM, P_X, P_Y, P_Z, Q_0, Q_1, Q_2, Q_3, Q_4

# The layout of the sums (indices 0-13 above), of the time-series bins (``S_*``) and the
# diagnostics bits (``MEAS_*``) is in :mod:`esmc.layout`.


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
