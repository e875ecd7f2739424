"""The layout of every array the simulation kernels share: the one place for each index.

A run's state is plain arrays (:mod:`esmc.state`, what a checkpoint stores); the kernels
(:mod:`esmc.collide`, :mod:`esmc.measure`, :mod:`esmc.advance`) and the Python layers
(:mod:`esmc.state`, :mod:`esmc.rates`, :mod:`esmc.estimate`, :mod:`esmc.result`,
:mod:`esmc.checkpoint`, :mod:`esmc.driver`) index them by the names below, which Numba
inlines as constants.  A change here changes the checkpoint format (``VERSION`` of
:mod:`esmc.planner`).

=================  ==========================  ============================================
prefix             array                       shape
=================  ==========================  ============================================
``CF_*``           run constants               ``(R, NCF)`` float
``ST_*``           per-replica float scalars   ``(R, NST)``
``IS_*``           per-replica counters        ``(R, NIST)`` int64
``PR_*``           per ordered pair constants  ``(s, s, NPAIR)``
``A_*``            per-step accumulators       ``(NACC,)`` (scratch of one replica)
``M_*, Q_*, P_*``  per-species moment sums     ``(R, s, NSUM)``
``S_*``            time-series bins            ``(R, nbins, n_series(s))``
``MEAS_*``         diagnostics bits            the bit mask ``CF_MEAS``
=================  ==========================  ============================================
"""

from __future__ import annotations

# ---- run constants, array (NCF,) per replica -----------------------------
CF_A = 0  # shear rate a [1/time]
CF_H = 1  # h = nu dt [-]
CF_NUC = 2  # nu(T) = CF_NUC sqrt(T) [1/(time sqrt(energy))]
CF_NTOT = 3  # N, particles per replica
CF_GREB = 4  # rebase when |gamma| exceeds this [-]
CF_LREB = 5  # rebase when |ln lambda| exceeds this [-]
CF_CREB = 6  # rebase after this many collisions per particle since the last one [-]
CF_T0 = 7  # initial temperature [energy]
CF_THERMO = 8  # 1: Gaussian thermostat xi = zeta (driven); 0: none (xi = 0)
CF_MEAS = 9  # diagnostics bit mask (MEAS_* below)
CF_DIM = 10  # dimension d: 3 (spheres) or 2 (disks, velocities in the x-y plane)
NCF = 11

# ---- per-replica float scalars, array (R, NST) ---------------------------
ST_LAM = 0  # lambda of S [-]
ST_GAM = 1  # gamma of S [-]
ST_SNU = 2  # nu-time s = int nu dt [-]
ST_TIME = 3  # physical time [time]
NST = 4

# ---- per-replica counters, array (R, NIST) int64 -------------------------
IS_STEP = 0  # steps done
IS_NCAND = 1  # candidates
IS_NCOLL = 2  # accepted collisions
IS_SINCE = 3  # accepted collisions since the last rebase
IS_NREB = 4  # rebases
IS_NBOUND = 5  # raises of omega_max
NIST = 6

# ---- per ordered pair parameters, array (s, s, NPAIR) --------------------
PR_ELL = 0  # transfer length: sigma_ij (0 in the Boltzmann limit phi = 0) [length]
PR_RATE = 1  # S_d sigma_ij^(d-1) n_j chi_ij (d = 3: 4 pi sigma_ij^2; d = 2: 2 pi sigma_ij): omega = PR_RATE |g.sigma| [1/length]
PR_MUJI = 2  # mu_ji = m_j/(m_i+m_j) [-]
PR_MUIJ = 3  # mu_ij = m_i/(m_i+m_j) [-]
PR_OPA = 4  # 1 + alpha_ij [-]
PR_MRED = 5  # m_i m_j/(m_i+m_j) [mass]
PR_DISS = 6  # (1 - alpha_ij^2) m_i m_j/(m_i+m_j): loss of sum m V^2 per (g.sigma)^2 [mass]
PR_W0 = 7  # initial bound of g.sigma in units of sqrt(T) [sqrt(1/mass)]
NPAIR = 8

# ---- per-step accumulators of one replica, array (NACC,) ----------------
A_PC = 0  # 6: sum over candidates of p * transfer (Rao-Blackwellised (70)) [mass length velocity]
A_PC70 = 6  # 6: sum over accepted collisions of the transfer (literal (70))
A_D2 = 12  # sum m V^2 lost in accepted collisions
A_D2RB = 13  # sum over candidates of p * (sum m V^2 lost)
A_NCAND = 14  # candidates
A_NCOLL = 15  # accepted collisions
A_NBOUND = 16  # times omega_max was raised
A_TOUCH = 17  # sum of the first-touch loads (kept so that they are not optimised away)
A_CLIP = 18  # acceptance probability lost to too-low bounds: sum over raises of (g.sigma/g_max - 1)
NACC = 19

# ---- per-species moment sums, array (s, NSUM) per replica (esmc.measure) --
M_XX, M_YY, M_ZZ, M_XY, M_XZ, M_YZ = 0, 1, 2, 3, 4, 5  # sum U_a U_b
Q_0, Q_1, Q_2, Q_3, Q_4 = 6, 7, 8, 9, 10  # sum A^2, AB, 2AC+B^2, BC, C^2 (A = |U|^2, B = -2 U_x U_y, C = U_y^2)
P_X, P_Y, P_Z = 11, 12, 13  # sum U (momentum check)
NSUM = 14

# ---- a time-series bin (per replica) -------------------------------------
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


def n_series(s: int) -> int:
    """Number of entries of a time-series bin for ``s`` species."""
    return S_SPECIES + 2 * s


# ---- diagnostics switches, the bit mask CF_MEAS --------------------------
# What the collision stage and the per-step measurement compute besides what the dynamics needs.
MEAS_PC = 1  # Rao-Blackwellised collisional transfer (70), every candidate: P^c (eta*, p*)
MEAS_ZETA = 2  # Rao-Blackwellised dissipation, every candidate: zeta* (23)
MEAS_MOM4 = 4  # fourth-moment sums, every accepted collision: c_i (43)
MEAS_LITERAL = 8  # literal (70) and dissipation sums over accepted collisions (checks)
MEAS_ALL = MEAS_PC | MEAS_ZETA | MEAS_MOM4 | MEAS_LITERAL
