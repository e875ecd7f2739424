"""The compiled engine of the Sonine-order solve (:func:`granvisc.sonine._solve_orders`, ``engine="numba"``).

Above granvisc._engine's threshold (64 binary points) the order-N solve runs compiled: per point, the
pair cores (the same generated tau_pair/tau_self, Numba-compiled), the sN x sN matrix of
:func:`granvisc.sonine.sonine_matrix`, row equilibration and Gaussian elimination with partial
pivoting, order after order (auto: stopping at the first converged order).  The parts that do not
depend on the order (the c_i corrections of the leading block, the right-hand side with Lambda~^p, the
transfer terms of (50) and (36)) are computed once per point, in the same kernel, from the same
generated functions.  Both engines give the same numbers to rounding (tests/granvisc/test_sonine_api.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import _engine
from ._generated import sonine as _S

#: largest Sonine order available (the generated code's p, q < NMAX)
NMAX = _S.NMAX

_NB = {}


def _numba_kernel(dim=3):
    """The compiled kernel of dimension ``dim`` (3: spheres, 2: disks), one per dimension.

    Built on first use from that dimension's generated modules (``_sonine_state._generated``);
    Numba's cache on disk, invalidated with the generated code of both dimensions.  ``DIM`` is a
    closure constant of the kernel: sigma^(d-1) of the collision frequencies is computed outside
    (``w``), sigma^d of the shift and transfer terms and the (d+1)/2 zeta of D inside; the d = 3
    kernel keeps ``sig ** 3`` and ``2.0 * zeta`` literally.
    """
    dim = int(dim)
    if dim in _NB:
        return _NB[dim]
    import numba

    from runkit.numba_cache import drop_stale_cache

    from ._sonine_state import _generated

    here = Path(__file__).parent
    gen = here / "_generated"
    # Numba checks a cached function against its own file only; tau_pair and the others are inlined
    drop_stale_cache((Path(__file__),) + tuple(gen / f"{stem}{suf}.py" for suf in ("", "_d2")
                                                for stem in ("sonine", "sonine_enskog", "pairs")),
                     [here / "__pycache__"],
                     here / "__pycache__" / "granvisc-sonine-kernel.sha256", pattern=f"{Path(__file__).stem}.*")
    G = _generated(dim)
    _S, _E, _P = G.S, G.E, G.P
    DIM = dim
    TZ = 2.0 if dim == 3 else (dim + 1) / 2.0  # -T d_T f^(1) on f^(1): (d+1)/2 (3-d: 2)
    opts = dict(_engine.NUMBA_OPTIONS)
    tau_pair = numba.njit(**opts)(_S.tau_pair)
    tau_self = numba.njit(**opts)(_S.tau_self)
    first_slot = numba.njit(**opts)(_P.tau_first_slot_pair)
    second_slot = numba.njit(**opts)(_P.tau_second_slot_pair)
    lam_p = numba.njit(**opts)(_E.lambda_sonine)
    coll_pair = numba.njit(**opts)(_P.collisional_viscosity_pair)
    press_pair = numba.njit(**opts)(_P.pressure_pair)
    norms = np.array(_S.norms(), dtype=float)
    dil = np.array(_S.dilation(), dtype=float).reshape(NMAX, NMAX)
    NM = NMAX

    @numba.njit(parallel=True, **opts)
    def kernel(b, w, alpha, m, sig, chi, c, x, gamma, zeta, kappa, nu_ref, dens, cumulants, level, n_lo, n_hi, auto,
               rtol, etai, order, error, unconv, singular, p_star, eta_c):
        P, s = b.shape
        for p in numba.prange(P):
            S = s * NM
            M = np.zeros((s, NM, s, NM))
            c00 = np.zeros((s, s))
            rhs = np.zeros((s, NM))
            kco = np.zeros(s)
            bulk = 0.0
            p_c = 0.0
            for i in range(s):
                rhs[i, 0] = 1.0 / gamma[p, i]
                for j in range(s):
                    a = alpha[p, i, j]
                    mji = m[p, j] / (m[p, i] + m[p, j])
                    if cumulants:  # the c_i terms of (C7)-(C8) in the leading block (sonine_matrix)
                        if i == j:
                            f1 = first_slot(b[p, i], b[p, i], 0.5, a)
                            f2 = second_slot(b[p, i], b[p, i], 0.5, a)
                            c00[i, i] += w[p, i, i] * (f1[1] + f1[2] + f2[1] + f2[2]) * c[p, i]
                        else:
                            f1 = first_slot(b[p, i], b[p, j], mji, a)
                            f2 = second_slot(b[p, i], b[p, j], mji, a)
                            c00[i, i] += w[p, i, j] * f1[2] * c[p, j]
                            c00[i, j] += w[p, i, j] * f2[1] * c[p, i]
                    if dens[p] > 0.0:
                        lam = lam_p(b[p, i], b[p, j], mji, a)  # (B7) on V_xV_yS_p: - sum_j Lambda~^p_ij
                        if DIM == 3:
                            f = dens[p] * x[p, j] * sig[p, i, j] ** 3 * chi[p, i, j] / gamma[p, i]
                        else:
                            f = dens[p] * x[p, j] * sig[p, i, j] ** DIM * chi[p, i, j] / gamma[p, i]
                        for u in range(NM):
                            rhs[i, u] -= f * lam[u]
                        if level >= 2:  # (50), (36): the N-independent parts (_transfer_terms)
                            ki, kj, k0, kci, kcj = coll_pair(b[p, i], b[p, j], mji, a)
                            if DIM == 3:
                                pre = chi[p, i, j] * sig[p, i, j] ** 3 * (1.0 + a)
                            else:
                                pre = chi[p, i, j] * sig[p, i, j] ** DIM * (1.0 + a)
                            kco[i] += pre * x[p, j] * ki
                            kco[j] += pre * x[p, i] * kj
                            bulk += (pre * m[p, i] * mji * sig[p, i, j] * x[p, i] * x[p, j]
                                     * (k0 + kci * c[p, i] + kcj * c[p, j]))
                            p_c += dens[p] * pre * m[p, i] * mji * x[p, i] * x[p, j] * press_pair(b[p, i], b[p, j], mji, a)
            p_star[p] = 1.0 + p_c if level >= 2 else np.nan
            for i in range(s):
                for j in range(s):
                    a = alpha[p, i, j]
                    wij = w[p, i, j]
                    if i == j:
                        t = tau_self(b[p, i], a)
                        for u in range(NM):
                            for v in range(NM):
                                M[i, u, i, v] += wij * t[u * NM + v]
                        continue
                    mji = m[p, j] / (m[p, i] + m[p, j])
                    mij = m[p, i] / (m[p, i] + m[p, j])
                    t = tau_pair(b[p, i], b[p, j], mji, mij, a)
                    for u in range(NM):
                        for v in range(NM):
                            M[i, u, i, v] += wij * t[u * NM + v]
                            M[i, u, j, v] += wij * t[NM * NM + u * NM + v]
                for j in range(s):
                    M[i, 0, j, 0] += c00[i, j]
                xi = kappa[p] * zeta[p]
                for u in range(NM):
                    M[i, u, i, u] += (TZ * zeta[p] - 0.5 * xi) * norms[u]
                    for v in range(NM):
                        M[i, u, i, v] += 0.5 * zeta[p] * dil[u, v]
            prev = np.nan
            A = np.empty((S, S))
            r = np.empty(S)
            for n in range(n_lo, n_hi + 1):
                k = s * n
                for i in range(s):
                    for u in range(n):
                        for j in range(s):
                            for v in range(n):
                                A[i * n + u, j * n + v] = M[i, u, j, v]
                        r[i * n + u] = rhs[i, u]
                bad = False
                for row in range(k):  # rows equilibrated
                    sc = 0.0
                    for col in range(k):
                        sc = max(sc, abs(A[row, col]))
                    if not np.isfinite(sc) or not np.isfinite(r[row]):
                        bad = True
                    if sc > 0.0 and np.isfinite(sc):
                        for col in range(k):
                            A[row, col] /= sc
                        r[row] /= sc
                if not bad:  # Gaussian elimination, partial pivoting
                    for col in range(k):
                        piv = col
                        for row in range(col + 1, k):
                            if abs(A[row, col]) > abs(A[piv, col]):
                                piv = row
                        if not (abs(A[piv, col]) > 0.0):
                            bad = True
                            break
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
                    if not bad:
                        for row in range(k - 1, -1, -1):
                            acc = r[row]
                            for cc in range(row + 1, k):
                                acc -= A[row, cc] * r[cc]
                            r[row] = acc / A[row, row]
                val = 0.0
                for i in range(s):
                    e = x[p, i] * gamma[p, i] ** 2 * r[i * n] * nu_ref[p]
                    if bad or not np.isfinite(e):
                        bad = True
                    etai[p, i] = e
                    val += e * (1.0 + dens[p] * kco[i])
                ec = dens[p] ** 2 * bulk * nu_ref[p]
                for i in range(s):
                    ec += dens[p] * kco[i] * etai[p, i]
                val += dens[p] ** 2 * bulk * nu_ref[p]
                eta_c[p] = ec if level >= 2 else np.nan
                order[p] = n
                if bad:
                    singular[p] = True
                    eta_c[p] = np.nan
                    for i in range(s):
                        etai[p, i] = np.nan
                    error[p] = np.nan
                    break
                if n > n_lo:
                    error[p] = abs(val - prev) / abs(val)
                if auto and n >= 2 and error[p] <= rtol:
                    break
                prev = val
            if auto and not singular[p] and not (error[p] <= rtol):
                unconv[p] = True

    _NB[dim] = kernel
    return kernel


def _solve_orders_numba(m, x, d, chi, alpha, gamma, c, zeta, kappa, dens, nu_ref, sonine, rtol, cumulants, level,
                        dim=3):
    """The compiled engine of :func:`_solve_orders` on the points given (all with a finite state); ``dim``: d."""
    from ._sonine_state import _collision_weight

    P, s = m.shape
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    w = _collision_weight(x, sig, chi, dim)
    b = m / (2.0 * gamma)
    auto = sonine == "auto"
    n_hi = NMAX if auto else int(sonine)
    n_lo = 1 if auto else max(1, n_hi - 1)
    etai = np.full((P, s), np.nan)
    order = np.zeros(P, dtype=np.int64)
    error = np.full(P, np.nan)
    unconv = np.zeros(P, dtype=bool)
    singular = np.zeros(P, dtype=bool)
    p_star = np.full(P, np.nan)
    eta_c = np.full(P, np.nan)
    C = np.ascontiguousarray
    _numba_kernel(dim)(C(b), C(w), C(alpha), C(m), C(sig), C(chi), C(c), C(x), C(gamma), C(zeta), C(kappa), C(nu_ref),
                    C(dens), bool(cumulants), int(level), n_lo, n_hi, auto, float(rtol if rtol is not None else 0.0),
                    etai, order, error, unconv, singular, p_star, eta_c)
    return etai, eta_c, p_star, singular, order, error, unconv
