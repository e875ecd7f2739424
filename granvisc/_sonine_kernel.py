"""The order-N Sonine solve of one parameter point, written once: plain Python in Numba's nopython subset.

Imported as it is, this module is the ``python`` engine of the Sonine-order solve
(:mod:`granvisc.sonine`); :func:`granvisc._engine.sonine_kernel` executes the same source
once more (``granvisc._sonine_kernel_numba``) and replaces every function by its
``numba.njit`` compilation, and makes the d = 2 twin (``granvisc._sonine_kernel_d2[_numba]``)
by setting ``DIM`` and binding the ``*_d2`` generated functions (same names, arguments and
``OUTPUTS``), exactly as it does for the first-Sonine kernel (:mod:`granvisc._kernel`).
So the two engines run one algorithm and cannot drift.

The system (see :mod:`granvisc.sonine` for the physics): the sN x sN Galerkin system that
generalizes (46) of Garzo & Montanero, PRE 67, 021204 (2003), with the c_i corrections of
(C7)-(C8) in the leading block, the dense right-hand side (B7) projected on
:math:`V_xV_yS_p`, and the order-N kinetic viscosities in the collisional transfer (50) and the
pressure (36).  The pair cores :math:`\\tau^{pq}` do not depend on the order, so the matrix is
assembled once at order ``NMAX`` and the order-n system is the leading n x n corner of each
species block; ``sonine="auto"`` solves order after order and stops by :func:`converged`.

Inputs and outputs are stored by name: the columns of ``point`` (``ZETA_`` ...), the rows
of ``species`` (``MASS_`` ...) and of ``pairs`` (``SIGMA_`` ...), the columns of the
output row (``ETA_C_`` ...), and status bits of :mod:`granvisc.status`.  The generated
three-output functions are unpacked into locals named after their ``OUTPUTS``; the pair cores
``tau_pair`` (``T1_p_q``, ``T2_p_q``) and ``tau_self`` (``tau_p_q``) are read at index
p * NMAX + q of their ``OUTPUTS`` (``tests/test_kernel_names.py``-style check in
``tests/test_sonine_engine.py``).
"""

from math import isfinite

import numpy as np

from ._generated.pairs import collisional_viscosity_pair, pressure_pair, tau_first_slot_pair, tau_second_slot_pair
from ._generated.sonine import NMAX, dilation, norms, tau_pair, tau_self
from ._generated.sonine_enskog import lambda_sonine
from .status import SINGULAR, SONINE_UNCONVERGED

#: ``range`` here; ``numba.prange`` in the compiled engine (granvisc._engine)
prange = range

#: The dimension d of this copy (granvisc._engine sets 2 in the d = 2 twin): sigma_ij^d in the shift
#: and transfer terms, (d + 1)/2 zeta^(0) in D (the sigma_ij^(d-1) of the frequencies is in WEIGHT_).
DIM = 3

#: Numba options beyond the library's defaults (granvisc._engine), by function
NUMBA_FUNCTION_OPTIONS = {"solve_orders_many": {"parallel": True}, "solve_stack": {"parallel": True},
                          **{name: {"inline": "always"} for name in (
                              "solve_orders_point", "order_n", "solve_linear", "converged", "collision_matrix",
                              "right_hand_side", "transfer_terms", "leading_block_cumulants")}}

#: A pivot of the row-equilibrated matrix below this fraction of the largest entry of its column
#: makes the system singular (status bit SINGULAR, outputs NaN).  The test is invariant under row
#: and column scaling (units of the equations and the unknowns: X_{i,q} of species with masses 1e2
#: apart differ by 1e3 and more); at 1e-14 the condition number exceeds ~1e14, so the solution
#: has at most two correct digits in double precision (eps = 2.2e-16) - the same threshold as
#: the first-Sonine kernel's (granvisc._kernel_state.solve_linear).
PIVOT_TOL = 1e-14
#: ``sonine="auto"`` stops at order n only when the changes from n - 1 to n and from n - 2 to
#: n - 1 are both within rtol, so the earliest stop is n = 3: a single small change from N = 1 to
#: N = 2 happens by accident (the two first orders agree to 1e-4 where N = 3 moves eta by 2e-3,
#: issue 19), two in a row are the series settling.
AUTO_MIN_ORDER = 3

# columns of ``point`` (one row per point)
ZETA_ = 0  #: zeta^(0)/n at T = 1 (the cooling rate per unit density)
KAPPA_ = 1  #: xi^(0)/zeta^(0): 1 driven, 0 free cooling
NU_REF_ = 2  #: the unit frequency per unit n, (61)
DENS_ = 3  #: the number density n (T = 1 units); 0: dilute
NPOINT = 4
# rows of ``species`` (shape (NSPECIES, s) per point)
MASS_ = 0
FRACTION_ = 1
GAMMA_ = 2  #: T_i/T
CUMULANT_ = 3  #: c_i = 2 a_{i,2} (0 with a Maxwellian reference)
B_ = 4  #: m_i/(2 gamma_i)
NSPECIES = 5
# rows of ``pairs`` (shape (NPAIRS, s, s) per point)
SIGMA_ = 0  #: sigma_ij = (sigma_i + sigma_j)/2
CHI_ = 1
ALPHA_ = 2
WEIGHT_ = 3  #: n_j sigma_ij^(d-1) chi_ij per unit n
NPAIRS = 4
# columns of the output row
ETA_C_ = 0  #: eta_c* (50) (NaN at level 1)
PRESSURE_ = 1  #: p* (36) (NaN at level 1)
ERROR_ = 2  #: the truncation error estimate (NaN at the first order solved)
ORDER_ = 3  #: the order of the returned solution
NOUT = 4


# ------------------------------------------------------------------ assembly (order NMAX)
def leading_block_cumulants(spc, prs, s, c00):
    """The c_i terms of (C7)-(C8) in the leading (p = q = 0) block, into c00 (s, s), as in (46)."""
    for i in range(s):
        for j in range(s):
            c00[i, j] = 0.0
    for i in range(s):
        bi = spc[B_, i]
        for j in range(s):
            a = prs[ALPHA_, i, j]
            w = prs[WEIGHT_, i, j]
            if i == j:
                tau1_0, tau1_ci, tau1_cj = tau_first_slot_pair(bi, bi, 0.5, a)
                tau2_0, tau2_ci, tau2_cj = tau_second_slot_pair(bi, bi, 0.5, a)
                c00[i, i] += w * (tau1_ci + tau1_cj + tau2_ci + tau2_cj) * spc[CUMULANT_, i]
            else:
                mji = spc[MASS_, j] / (spc[MASS_, i] + spc[MASS_, j])
                tau1_0, tau1_ci, tau1_cj = tau_first_slot_pair(bi, spc[B_, j], mji, a)
                tau2_0, tau2_ci, tau2_cj = tau_second_slot_pair(bi, spc[B_, j], mji, a)
                c00[i, i] += w * tau1_cj * spc[CUMULANT_, j]  # c_j in the first slot
                c00[i, j] += w * tau2_ci * spc[CUMULANT_, i]  # c_i in the second


def right_hand_side(spc, prs, pt, s, rhs):
    """Row (i, p): delta_p0/T_i - sum_j Lambda~^p_ij ((B7) projected on V_xV_yS_p; p = 0 is (49)), into rhs."""
    dens = pt[DENS_]
    for i in range(s):
        for u in range(NMAX):
            rhs[i, u] = 0.0
        rhs[i, 0] = 1.0 / spc[GAMMA_, i]
        if dens > 0.0:
            for j in range(s):
                mji = spc[MASS_, j] / (spc[MASS_, i] + spc[MASS_, j])
                lam = lambda_sonine(spc[B_, i], spc[B_, j], mji, prs[ALPHA_, i, j])
                f = dens * spc[FRACTION_, j] * prs[SIGMA_, i, j] ** DIM * prs[CHI_, i, j] / spc[GAMMA_, i]
                for u in range(NMAX):
                    rhs[i, u] -= f * lam[u]


def transfer_terms(spc, prs, pt, s, kco):
    """The order-independent parts of (50) and (36): kco (s,) into ``kco``; returns (bulk, p_c).

    :math:`\\eta^c = n\\sum_i kco_i\\eta^k_i + n^2\\,bulk\\,\\nu_{ref}` and :math:`p^* = 1 + p_c`, with
    :math:`kco_i = \\sum_j\\chi_{ij}\\sigma_{ij}^d(1+\\alpha_{ij})[x_jk_i + \\ldots]` over ordered pairs.
    """
    dens = pt[DENS_]
    bulk = 0.0
    p_c = 0.0
    for i in range(s):
        kco[i] = 0.0
    if dens > 0.0:
        for i in range(s):
            for j in range(s):
                a = prs[ALPHA_, i, j]
                mji = spc[MASS_, j] / (spc[MASS_, i] + spc[MASS_, j])
                k_i, k_j, bulk0, bulk_i, bulk_j = collisional_viscosity_pair(spc[B_, i], spc[B_, j], mji, a)
                pre = prs[CHI_, i, j] * prs[SIGMA_, i, j] ** DIM * (1.0 + a)
                xi, xj = spc[FRACTION_, i], spc[FRACTION_, j]
                kco[i] += pre * xj * k_i
                kco[j] += pre * xi * k_j
                bulk += (pre * spc[MASS_, i] * mji * prs[SIGMA_, i, j] * xi * xj
                         * (bulk0 + bulk_i * spc[CUMULANT_, i] + bulk_j * spc[CUMULANT_, j]))
                p_c += dens * pre * spc[MASS_, i] * mji * xi * xj * pressure_pair(spc[B_, i], spc[B_, j], mji, a)
    return bulk, p_c


def collision_matrix(spc, prs, pt, s, c00, M):
    """The order-NMAX matrix M (s, NMAX, s, NMAX): pair cores, the c_i terms ``c00``, and D.

    :math:`D_{pq} = (\\tfrac{d+1}2\\zeta^{(0)}-\\tfrac12\\xi^{(0)})N_p\\delta_{pq} + \\tfrac12\\zeta^{(0)}
    \\langle p|V\\cdot\\partial_V|q\\rangle` (the time derivative through T and the thermostat; d = 3: 2 zeta).
    """
    zeta = pt[ZETA_]
    xi = pt[KAPPA_] * zeta
    tz = (DIM + 1) / 2.0 * zeta  # -T d_T f^(1) on f^(1): (d+1)/2 (3-d: 2, exactly)
    nrm = norms()
    dil = dilation()
    for i in range(s):
        for u in range(NMAX):
            for j in range(s):
                for v in range(NMAX):
                    M[i, u, j, v] = 0.0
    for i in range(s):
        for j in range(s):
            a = prs[ALPHA_, i, j]
            w = prs[WEIGHT_, i, j]
            if i == j:
                t = tau_self(spc[B_, i], a)  # tau_p_q at p * NMAX + q
                for u in range(NMAX):
                    for v in range(NMAX):
                        M[i, u, i, v] += w * t[u * NMAX + v]
                continue
            mji = spc[MASS_, j] / (spc[MASS_, i] + spc[MASS_, j])
            mij = spc[MASS_, i] / (spc[MASS_, i] + spc[MASS_, j])
            t = tau_pair(spc[B_, i], spc[B_, j], mji, mij, a)  # T1_p_q at p * NMAX + q, T2_p_q after them
            for u in range(NMAX):
                for v in range(NMAX):
                    M[i, u, i, v] += w * t[u * NMAX + v]
                    M[i, u, j, v] += w * t[NMAX * NMAX + u * NMAX + v]
        for j in range(s):
            M[i, 0, j, 0] += c00[i, j]
        for u in range(NMAX):
            M[i, u, i, u] += (tz - 0.5 * xi) * nrm[u]
            for v in range(NMAX):
                M[i, u, i, v] += 0.5 * zeta * dil[u * NMAX + v]


# ------------------------------------------------------------------ the one linear solver
def solve_linear(A, r, k, colmax):
    """Solve A x = r (the leading k x k of A) in place: x is left in r; returns False when singular.

    Each row is scaled to a largest entry of 1 (species with very different collision frequencies),
    then Gaussian elimination with partial pivoting.  Singular (the one rule of the library's
    Sonine-order and homogeneous-state solves): a non-finite entry, or a pivot not above
    :data:`PIVOT_TOL` times the largest entry of its column (``colmax``: work array, k).
    """
    for col in range(k):
        colmax[col] = 0.0
    for row in range(k):
        sc = 0.0
        for col in range(k):
            sc = max(sc, abs(A[row, col]))
        if not isfinite(sc) or not isfinite(r[row]):
            return False
        if sc > 0.0:
            for col in range(k):
                A[row, col] /= sc
                colmax[col] = max(colmax[col], abs(A[row, col]))
            r[row] /= sc
    for col in range(k):
        piv = col
        for row in range(col + 1, k):
            if abs(A[row, col]) > abs(A[piv, col]):
                piv = row
        if not (abs(A[piv, col]) > PIVOT_TOL * colmax[col]):
            return False
        if piv != col:
            for cc in range(k):
                A[col, cc], A[piv, cc] = A[piv, cc], A[col, cc]
            r[col], r[piv] = r[piv], r[col]
        for row in range(col + 1, k):
            f = A[row, col] / A[col, col]
            if f != 0.0:
                for cc in range(col, k):
                    A[row, cc] -= f * A[col, cc]
                r[row] -= f * r[col]
    for row in range(k - 1, -1, -1):
        acc = r[row]
        for cc in range(row + 1, k):
            acc -= A[row, cc] * r[cc]
        r[row] = acc / A[row, row]
    return True


def solve_stack(A, r, x, nchunks):
    """:func:`solve_linear` over a stack: A (P, k, k), r (P, k) (not modified); x (P, k): NaN where singular."""
    P = A.shape[0]
    k = A.shape[1]
    per = (P + nchunks - 1) // nchunks
    for ch in prange(nchunks):
        W = np.empty((k, k))
        v = np.empty(k)
        cm = np.empty(k)
        for p in range(ch * per, min(P, ch * per + per)):
            for i in range(k):
                for j in range(k):
                    W[i, j] = A[p, i, j]
                v[i] = r[p, i]
            fine = solve_linear(W, v, k, cm)
            for i in range(k):
                x[p, i] = v[i] if fine else np.nan


# ------------------------------------------------------------------ order after order
def order_n(M, rhs, spc, pt, s, n, A, r, colmax, etai):
    """Solve the order-n system (the leading n x n corner of each block); eta^k_i = n_iT_i^2X_{i,0} into etai.

    Returns False where it is singular or an eta^k_i is not finite.
    """
    k = s * n
    for i in range(s):
        for u in range(n):
            for j in range(s):
                for v in range(n):
                    A[i * n + u, j * n + v] = M[i, u, j, v]
            r[i * n + u] = rhs[i, u]
    fine = solve_linear(A, r, k, colmax)
    for i in range(s):
        e = spc[FRACTION_, i] * spc[GAMMA_, i] ** 2 * r[i * n] * pt[NU_REF_]
        if not fine or not isfinite(e):
            fine = False
        etai[i] = e
    return fine


def converged(n, change, change_before, rtol):
    """``sonine="auto"`` stops at order n: n >= :data:`AUTO_MIN_ORDER` and the last two changes within rtol."""
    return n >= AUTO_MIN_ORDER and change <= rtol and change_before <= rtol


def solve_orders_point(spc, prs, pt, s, cumulants, level, n_lo, n_hi, auto, rtol, out_row, etai, M, rhs, c00, kco,
                       A, r, colmax):
    """Orders n_lo..n_hi of one point (auto: up to the first :func:`converged` order); returns the status bits.

    ``out_row`` (NOUT,): eta_c*, p*, the error estimate and the order at the columns above; ``etai`` (s,).
    Error estimate: the relative change of the judged value (eta*, level 2; eta_k*, level 1) from
    the order before, :math:`|\\eta_N-\\eta_{N-1}|/|\\eta_N|`; in auto the larger of the last two
    changes (the two the stop is judged on).  The rest are work arrays.
    """
    status = 0
    for col in range(NOUT):
        out_row[col] = np.nan
    if cumulants:
        leading_block_cumulants(spc, prs, s, c00)
    else:
        for i in range(s):
            for j in range(s):
                c00[i, j] = 0.0
    right_hand_side(spc, prs, pt, s, rhs)
    bulk = 0.0
    if level >= 2:
        bulk, p_c = transfer_terms(spc, prs, pt, s, kco)
        out_row[PRESSURE_] = 1.0 + p_c
    else:
        for i in range(s):
            kco[i] = 0.0
    collision_matrix(spc, prs, pt, s, c00, M)
    dens = pt[DENS_]
    nu = pt[NU_REF_]
    prev = np.nan
    change_before = np.inf
    done = False
    for n in range(n_lo, n_hi + 1):
        fine = order_n(M, rhs, spc, pt, s, n, A, r, colmax, etai)
        out_row[ORDER_] = n
        if not fine:
            status |= SINGULAR
            for i in range(s):
                etai[i] = np.nan
            out_row[ETA_C_] = np.nan
            out_row[ERROR_] = np.nan
            return status
        val = 0.0
        for i in range(s):
            val += etai[i] * (1.0 + dens * kco[i])
        val += dens**2 * bulk * nu
        ec = dens**2 * bulk * nu
        for i in range(s):
            ec += dens * kco[i] * etai[i]
        out_row[ETA_C_] = ec if level >= 2 else np.nan
        if n > n_lo:
            change = abs(val - prev) / abs(val)
            out_row[ERROR_] = max(change, change_before) if (auto and n >= AUTO_MIN_ORDER) else change
            if auto and converged(n, change, change_before, rtol):
                done = True
                break
            change_before = change
        prev = val
    if auto and not done:
        status |= SONINE_UNCONVERGED
    return status


def solve_orders_many(point, species, pairs, cumulants, level, n_lo, n_hi, auto, rtol, out_row, out_etai,
                      out_status, nchunks):
    """:func:`solve_orders_point` over P points (parallel over ``nchunks`` chunks); outputs preallocated."""
    P = point.shape[0]
    s = species.shape[2]
    S = s * NMAX
    per = (P + nchunks - 1) // nchunks
    for ch in prange(nchunks):
        M = np.empty((s, NMAX, s, NMAX))
        rhs = np.empty((s, NMAX))
        c00 = np.empty((s, s))
        kco = np.empty(s)
        A = np.empty((S, S))
        r = np.empty(S)
        colmax = np.empty(S)
        for p in range(ch * per, min(P, ch * per + per)):
            out_status[p] = solve_orders_point(species[p], pairs[p], point[p], s, cumulants, level, n_lo, n_hi, auto,
                                               rtol, out_row[p], out_etai[p], M, rhs, c00, kco, A, r, colmax)
