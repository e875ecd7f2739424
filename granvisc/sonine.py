"""Shear viscosity beyond the first Sonine approximation: the Chapman-Enskog solution to Sonine order N.

The first-order distribution is expanded in N Sonine polynomials
(Chapman-Cowling Ch. 7; Garzo-Dufty PRE 59, 5895 (1999))

.. math::  f_i^{(1)} = -a\\,f_{i,M}\\,m_iV_xV_y\\sum_{q<N}X_{i,q}S_q(m_iV^2/2T_i),

and the Galerkin projection on :math:`m_iV_xV_yS_p/(n_iT_i^2)` gives the sN x sN system that
generalizes (46):

.. math::
    \\sum_q\\Big[\\sum_j n_j\\sigma_{ij}^2\\chi_{ij}T^{(1)}_{ij,pq} + D_{pq}\\Big]X_{i,q}
    + \\sum_{j\\ne i}\\sum_q n_j\\sigma_{ij}^2\\chi_{ij}T^{(2)}_{ij,pq}X_{j,q} = \\frac{\\delta_{p0}}{T_i}
    - \\sum_j\\tilde\\Lambda^p_{ij},
    \\qquad D_{pq} = (2\\zeta^{(0)}-\\tfrac12\\xi^{(0)})N_p\\delta_{pq} + \\tfrac12\\zeta^{(0)}\\langle p|V\\cdot\\partial_V|q\\rangle,

with :math:`\\eta^k_i = n_iT_i^2X_{i,0}` (orthogonality).  The pair cores T^(1), T^(2), the norms
N_p and the dilation matrix are generated (``granvisc/_generated/sonine.py``, derived in
``derivations/sonine.py``); D is the time derivative through T and the thermostat term of (1)
acting on f^(1) (its p = q = 0 element is the -(1/2)(xi + zeta) of (46)).

Dense mixtures (stage 3): the right-hand side of row (i, p) is
:math:`\\delta_{p0}/T_i - \\sum_j\\tilde\\Lambda^p_{ij}`, the shift term (C2) projected on
:math:`V_xV_yS_p` (``granvisc/_generated/sonine_enskog.py``; p = 0 is (49)), and the collisional
transfer is (50) with the order-N :math:`\\eta^k_i`: the f^(1) part of (22) has the weight
:math:`\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)^2\\hat\\sigma_x\\hat\\sigma_y`, even in
:math:`\\hat\\sigma`, whose hemisphere integral is a polynomial of degree two in g, so only
:math:`X_{i,0}` enters (derived in ``derivations/sonine_enskog.py``; the codegen asserts the
q >= 1 moments vanish).  The pressure is (36).

Conventions:

* **Reference distributions.**  ``cumulants=False``: Maxwellian f^(0) everywhere.
  ``cumulants=True`` (= 2): the homogeneous state (gamma_i, c_i, zeta) is the library's
  (:func:`granvisc.homogeneous_state`, linear in c_i = 2 a_{i,2}).  ``cumulants=K`` (3..KMAX):
  the homogeneous state with a_{i,2}..a_{i,K} of :func:`homogeneous_state_sonine` (gamma_i and
  zeta^(0) from it).  In every case the c_i = 2a_{i,2} corrections of (C7)-(C8) and of (50)
  are kept in the leading (p = q = 0) block only, exactly as in (46); the higher blocks,
  the p >= 1 rows of the right-hand side (Lambda~^p and the streaming term, whose p >= 1
  projections would carry O(c_i) fourth-moment terms) use Maxwellian references, and
  a_{i,3..K} enter only through gamma_i and zeta^(0).  At N = 1 with a bool, today's (46).

Hard disks (``Mixture(..., dimension=2)``, issue 12): the same system with the d = 2 generated
modules (``sonine_d2``, ``sonine_enskog_d2``, ``pairs_d2``; the same names, arguments and outputs),
:math:`\\sigma_{ij}^{d-1}` for :math:`\\sigma_{ij}^2` in the collision frequencies,
:math:`\\sigma_{ij}^d` for :math:`\\sigma_{ij}^3` in the shift and transfer terms, and
:math:`\\tfrac{d+1}2\\zeta^{(0)}` for the :math:`2\\zeta^{(0)}` of D; the dimension is passed down
explicitly (``dim``, from ``mixture.dimension``), and the d = 3 path performs the same floating-point
operations as before.

The library never imports SymPy; everything here is NumPy, vectorized over parameter points.
"""

from __future__ import annotations

import numpy as np

from . import status as _st
from .defaults import CUMULANTS, SONINE, THERMOSTAT
from ._generated import pairs as _P
from ._generated import sonine as _S
from ._sonine_numba import _solve_orders_numba
from ._sonine_state import (KMAX, SonineState, _collision_weight, _density, _dimension, _flat, _generated, _nu_ref,
                            _order_of, _state_for, homogeneous_state_sonine)
# the rest of the homogeneous state with a_2..a_K, under its names here (granvisc.viscosity and the tests use them)
from ._sonine_state import QMAX, _kstate_eval, _kstate_root, homogeneous_result  # noqa: F401
from .mixture import Mixture
from .request import make_request
from .viscosity import SONINE_RTOL, THERMOSTATS, Result, check_sonine, homogeneous_state, shear_viscosity

__all__ = ["NMAX", "KMAX", "SONINE_RTOL", "SonineState", "homogeneous_state_sonine", "kinetic_viscosity_sonine",
           "shear_viscosity_sonine"]

#: largest Sonine order available (the generated code's p, q < NMAX)
NMAX = _S.NMAX
# (KMAX, QMAX: granvisc._sonine_state, the homogeneous state with a_2..a_K; re-exported here)


def _pair_blocks(b_i, b_j, mu_ji, mu_ij, alpha, n, S=_S):
    """(T1, T2), each of shape (P, n, n), from the generated pair cores (``S``: sonine[_d2])."""
    t = np.array(np.broadcast_arrays(*S.tau_pair(b_i, b_j, mu_ji, mu_ij, alpha)), dtype=float)
    N = NMAX
    T1 = np.moveaxis(t[: N * N].reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]
    T2 = np.moveaxis(t[N * N:].reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]
    return T1, T2


def _self_block(b, alpha, n, S=_S):
    t = np.array(np.broadcast_arrays(*S.tau_self(b, alpha)), dtype=float)
    N = NMAX
    return np.moveaxis(t.reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]


def _c_terms(fn, b_i, b_j, mu_ji, alpha, PV):
    """(value, c_i, c_j) of a first-Sonine pair term, shape (3, P): ``fn``'s namesake in ``PV``, the pairs
    module of the mixture's dimension vectorized over points (``_sonine_state._generated(dim).PV``)."""
    b_j, mu_ji = np.broadcast_to(b_j, b_i.shape), np.broadcast_to(mu_ji, b_i.shape)
    f = getattr(PV, fn.__name__)
    return np.array(np.broadcast_arrays(*f(b_i, b_j, mu_ji, alpha)), dtype=float)


def sonine_matrix(m, x, d, chi, alpha, gamma, c, zeta, kappa, n, cumulants=True, dens=None, dim=3):
    """The sN x sN matrix and right-hand side of the order-n system, per unit number density.

    Parameters
    ----------
    m, x, d : (P, s) masses, mole fractions, diameters; chi, alpha : (P, s, s);
    gamma, c : (P, s) temperature ratios and cumulants c_i = 2 a_{i,2}; zeta : (P,) the common
    cooling rate zeta^(0)/n at T = 1; kappa : (P,) xi/zeta; n : Sonine order (1..NMAX);
    dens : (P,) number density n (T = 1 units; None or 0: dilute, no shift term);
    dim : the dimension d (3: spheres, 2: disks): its generated cores, :math:`\\sigma_{ij}^{d-1}` in the
    collision frequencies, :math:`\\sigma_{ij}^d` in the shift term, and
    :math:`D_{pq} = (\\tfrac{d+1}2\\zeta^{(0)} - \\tfrac12\\xi^{(0)})N_p\\delta_{pq} + \\ldots` (from
    :math:`T\\partial_Tf^{(1)} = -\\tfrac{d+1}2f^{(1)} - \\tfrac12V\\cdot\\partial_Vf^{(1)}`; 3-d: 2 zeta).

    Returns
    -------
    (M, rhs) with M of shape (P, s n, s n) (index i*n + p) and rhs (P, s n).
    """
    P, s = m.shape
    G = _generated(dim)
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    w = _collision_weight(x, sig, chi, dim)  # n_j sigma_ij^(d-1) chi_ij per n
    b = m / (2.0 * gamma)
    M = np.zeros((P, s, n, s, n))
    norms = np.array(G.S.norms(), dtype=float)[:n]
    dil = np.array(G.S.dilation(), dtype=float).reshape(NMAX, NMAX)[:n, :n]
    for i in range(s):
        for j in range(s):
            a = alpha[:, i, j]
            if i == j:
                T = _self_block(b[:, i], a, n, G.S)
                M[:, i, :, i, :] += w[:, i, i, None, None] * T
                if cumulants:  # the c_i terms of (C7) in the leading block, as in (46)
                    f1 = _c_terms(_P.tau_first_slot_pair, b[:, i], b[:, i], 0.5, a, G.PV)
                    f2 = _c_terms(_P.tau_second_slot_pair, b[:, i], b[:, i], 0.5, a, G.PV)
                    M[:, i, 0, i, 0] += w[:, i, i] * (f1[1] + f1[2] + f2[1] + f2[2]) * c[:, i]
                continue
            mu_ji = m[:, j] / (m[:, i] + m[:, j])
            mu_ij = m[:, i] / (m[:, i] + m[:, j])
            T1, T2 = _pair_blocks(b[:, i], b[:, j], mu_ji, mu_ij, a, n, G.S)
            M[:, i, :, i, :] += w[:, i, j, None, None] * T1
            M[:, i, :, j, :] += w[:, i, j, None, None] * T2
            if cumulants:  # (C7)-(C8): c_j in the first slot, c_i in the second
                f1 = _c_terms(_P.tau_first_slot_pair, b[:, i], b[:, j], mu_ji, a, G.PV)
                f2 = _c_terms(_P.tau_second_slot_pair, b[:, i], b[:, j], mu_ji, a, G.PV)
                M[:, i, 0, i, 0] += w[:, i, j] * f1[2] * c[:, j]
                M[:, i, 0, j, 0] += w[:, i, j] * f2[1] * c[:, i]
        # non-collisional terms D: time derivative through T, and the thermostat
        xi = kappa * zeta
        tz = 2.0 * zeta if dim == 3 else (dim + 1) / 2.0 * zeta  # -T d_T f^(1) on f^(1): (d+1)/2
        M[:, i, :, i, :] += ((tz - 0.5 * xi)[:, None, None] * np.diag(norms)
                             + 0.5 * zeta[:, None, None] * dil)
    rhs = np.zeros((P, s, n))
    rhs[:, :, 0] = 1.0 / gamma
    if dens is not None and np.any(dens > 0):
        # (B7) projected on V_xV_yS_p: - sum_j Lambda~^p_ij, T_i Lambda~^p_ij = n_j sigma^d chi lambda_p
        for i in range(s):
            for j in range(s):
                mu_ji = m[:, j] / (m[:, i] + m[:, j])
                lam = np.array(np.broadcast_arrays(*G.E.lambda_sonine(b[:, i], b[:, j], mu_ji, alpha[:, i, j])),
                               dtype=float)[:n].T  # (P, n)
                rhs[:, i, :] -= (dens * x[:, j] * sig[:, i, j] ** dim * chi[:, i, j] / gamma[:, i])[:, None] * lam
    return M.reshape(P, s * n, s * n), rhs.reshape(P, s * n)


# ------------------------------------------------------------------ the order-N solve, dense
#: points per block of the order-N solve (bounds the memory: ~1.2 kB per binary point at N = 6)
BLOCK = 16384


def _transfer_terms(m, x, d, chi, alpha, gamma, c, dens, dim=3):
    """The N-independent parts of (50) and (36), vectorized over points.

    Returns (kco, bulk, p_star): :math:`\\eta^c = n\\sum_i kco_i\\eta^k_i + n^2\\,bulk\\,\\nu_{ref}` with
    :math:`kco_i = \\sum_j\\chi_{ij}\\sigma_{ij}^3(1+\\alpha_{ij})[x_jk_i + \\ldots]` over all ordered pairs
    (``collisional_viscosity_pair``'s docstring); only X_{i,0} enters at any order.  Zero where n = 0.
    ``dim``: the dimension d (sigma_ij^d, and its generated pairs module).
    """
    P, s = m.shape
    PV = _generated(dim).PV
    b = m / (2.0 * gamma)
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    kco = np.zeros((P, s))
    bulk = np.zeros(P)
    p_c = np.zeros(P)
    dense = dens > 0
    for i in range(s):
        for j in range(s):
            mu_ji = m[:, j] / (m[:, i] + m[:, j])
            a = alpha[:, i, j]
            ki, kj, k0, kci, kcj = np.broadcast_arrays(*PV.collisional_viscosity_pair(b[:, i], b[:, j], mu_ji, a))
            pre = chi[:, i, j] * sig[:, i, j] ** dim * (1.0 + a)
            kco[:, i] += pre * x[:, j] * ki
            kco[:, j] += pre * x[:, i] * kj
            bulk += pre * m[:, i] * mu_ji * sig[:, i, j] * x[:, i] * x[:, j] * (k0 + kci * c[:, i] + kcj * c[:, j])
            pp = np.broadcast_to(PV.pressure_pair(b[:, i], b[:, j], mu_ji, a), (P,))
            p_c += dens * pre * m[:, i] * mu_ji * x[:, i] * x[:, j] * pp
    kco = np.where(dense[:, None], kco, 0.0)
    bulk = np.where(dense, bulk, 0.0)
    return kco, bulk, 1.0 + np.where(dense, p_c, 0.0)


def _transfer(m, x, d, chi, alpha, gamma, c, dens, etai, nu_ref, dim=3):
    """(eta_c*, p*) of (50), (36) at every point, for the species' kinetic viscosities ``etai``."""
    kco, bulk, p_star = _transfer_terms(m, x, d, chi, alpha, gamma, c, dens, dim)
    return dens * np.sum(kco * etai, axis=1) + dens**2 * bulk * nu_ref, p_star


class _System:
    """The order-NMAX system of a block of points, assembled once; any order n <= nmax is its leading block.

    The pair cores tau^pq do not depend on the order, so the order-n matrix (p, q < n) is the
    top-left n x n corner of every (i, j) block of the order-nmax one, and the right-hand side
    its first n rows: ``sonine="auto"`` assembles once and solves order after order.
    """

    def __init__(self, m, x, d, chi, alpha, gamma, c, zeta, kappa, dens, nu_ref, nmax, cumulants, level, dim=3):
        P, s = m.shape
        self.s, self.nmax, self.x, self.gamma, self.nu_ref, self.dens = s, nmax, x, gamma, nu_ref, dens
        M, r = sonine_matrix(m, x, d, chi, alpha, gamma, c, zeta, kappa, nmax, cumulants, dens, dim)
        self.M = M.reshape(P, s, nmax, s, nmax)
        self.r = r.reshape(P, s, nmax)
        self.transfer = _transfer_terms(m, x, d, chi, alpha, gamma, c, dens, dim) if level >= 2 else None

    def solve(self, n, rows=None):
        """(eta_k_i (R, s), eta_c (R,) or None, singular (R,)) at order n for the points ``rows`` (default all)."""
        s = self.s
        sel = slice(None) if rows is None else rows
        A = self.M[sel][:, :, :n, :, :n].reshape(-1, s * n, s * n)
        b = self.r[sel][:, :, :n].reshape(-1, s * n)
        R = A.shape[0]
        # rows equilibrated (species with very different collision frequencies); a non-finite or
        # singular system is flagged (NaN), never raised
        fin = np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(b), axis=1)
        scale = np.max(np.abs(A), axis=2, keepdims=True)
        scale[~(scale > 0) | ~fin[:, None, None]] = 1.0
        A, b = A / scale, b / scale[..., 0]
        A[~fin], b[~fin] = np.eye(s * n), 0.0
        X = np.full((R, s * n), np.nan)
        try:
            X[:] = np.linalg.solve(A, b[..., None])[..., 0]
        except np.linalg.LinAlgError:
            for p in range(R):
                try:
                    X[p] = np.linalg.solve(A[p], b[p])
                except np.linalg.LinAlgError:
                    pass
        X0 = X.reshape(R, s, n)[:, :, 0]
        sing = ~fin | ~np.all(np.isfinite(X), axis=1)
        x, g, nu = self.x[sel], self.gamma[sel], self.nu_ref[sel]
        e = x * g**2 * X0 * nu[:, None]
        e[sing] = np.nan
        ec = None
        if self.transfer is not None:
            kco, bulk, _ = self.transfer
            dens = self.dens[sel]
            ec = dens * np.sum(kco[sel] * e, axis=1) + dens**2 * bulk[sel] * nu
        return e, ec, sing


def _inputs(mixture, thermostat, K, st):
    """The solver's arrays at every point, and ``dim`` (the mixture's dimension), last."""
    dim = _dimension(mixture)
    m, x, d, chi, alpha, phi = _flat(mixture)
    P, s = m.shape
    gamma = np.reshape(st.gamma, (P, s)).astype(float)
    c = np.reshape(st.c, (P, s)).astype(float) if K >= 2 else np.zeros((P, s))
    nu_ref = _nu_ref(m, d, mixture.reference, dim)
    zeta = np.reshape(st.zeta, (P,)) * nu_ref  # zeta^(0)/n at T = 1
    kappa = np.full(P, THERMOSTATS[thermostat])
    dens = _density(x, d, phi, dim)
    ok = np.all(np.isfinite(gamma), axis=1) & np.isfinite(zeta)
    return m, x, d, chi, alpha, gamma, c, zeta, kappa, dens, nu_ref, ok, dim


def _solve(mixture, n, thermostat, K, st):
    """The order-n system at every point: dict of reduced outputs, shape (P, ...)."""
    out = _solve_orders(mixture, thermostat, K, st, n, None, level=2)
    return dict(eta_k=out["eta_k"], etai=out["etai"], eta_c=out["eta_c"], pressure=out["pressure"],
                singular=out["singular"])


def _solve_orders(mixture, thermostat, K, st, sonine, rtol, level=2, engine="python"):
    """Order ``sonine`` (int) or the adaptive order (``"auto"``, tolerance ``rtol``) at every point.

    Returns a dict of (P, ...) arrays: ``eta_k``, ``etai``, ``eta_c`` (NaN at level 1), ``pressure``,
    ``singular``, ``order`` (the order used), ``error`` (relative change from the order before, NaN
    at order 1 or where not finite) and ``unconverged`` (auto: no change below ``rtol`` up to NMAX).
    The convergence is judged on eta* (level 2) or eta_k* (level 1).  In auto, a point is solved
    again at the next order only while it has not converged.  ``engine``: "python" (NumPy, stacked
    solves) or "numba" (compiled, per point: :mod:`granvisc._sonine_numba`).
    """
    m, x, d, chi, alpha, gamma, c, zeta, kappa, dens, nu_ref, ok, dim = _inputs(mixture, thermostat, K, st)
    P, s = m.shape
    if engine == "numba":
        idx = np.flatnonzero(ok)
        etai = np.full((P, s), np.nan)
        eta_c = np.full(P, np.nan)
        p_star = np.full(P, np.nan)
        singular = np.zeros(P, dtype=bool)
        order = np.full(P, 1 if sonine == "auto" else int(sonine), dtype=np.int64)
        error = np.full(P, np.nan)
        unconverged = np.zeros(P, dtype=bool)
        if idx.size:
            out = _solve_orders_numba(m[idx], x[idx], d[idx], chi[idx], alpha[idx], gamma[idx], c[idx], zeta[idx],
                                      kappa[idx], dens[idx], nu_ref[idx], sonine, rtol, K >= 2, level, dim)
            for arr, v in zip((etai, eta_c, p_star, singular, order, error, unconverged), out):
                arr[idx] = v
        error[~np.isfinite(error)] = np.nan
        return dict(eta_k=etai.sum(axis=1), etai=etai, eta_c=eta_c, pressure=p_star, singular=singular,
                    order=order, error=error, unconverged=unconverged)
    auto = sonine == "auto"
    nmax = NMAX if auto else int(sonine)
    etai = np.full((P, s), np.nan)
    eta_c = np.full(P, np.nan)
    p_star = np.full(P, np.nan)
    singular = np.zeros(P, dtype=bool)
    order = np.full(P, nmax if not auto else 1, dtype=np.int64)
    error = np.full(P, np.nan)
    unconverged = np.zeros(P, dtype=bool)
    idx = np.flatnonzero(ok)
    for lo in range(0, idx.size, BLOCK):
        blk = idx[lo:lo + BLOCK]
        sysm = _System(m[blk], x[blk], d[blk], chi[blk], alpha[blk], gamma[blk], c[blk], zeta[blk], kappa[blk],
                       dens[blk], nu_ref[blk], nmax, K >= 2, level, dim)
        if sysm.transfer is not None:
            p_star[blk] = sysm.transfer[2]

        def value(e, ec):
            return np.sum(e, axis=1) + (ec if ec is not None else 0.0)

        if not auto:
            e, ec, sing = sysm.solve(nmax)
            etai[blk], singular[blk] = e, sing
            if ec is not None:
                eta_c[blk] = ec
            if nmax >= 2:
                e1, ec1, _ = sysm.solve(nmax - 1)
                v, v1 = value(e, ec), value(e1, ec1)
                error[blk] = np.abs(v - v1) / np.abs(v)
            continue
        e, ec, sing = sysm.solve(1)
        etai[blk], singular[blk] = e, sing
        if ec is not None:
            eta_c[blk] = ec
        prev = value(e, ec)
        active = np.isfinite(prev)
        for n in range(2, NMAX + 1):
            rows = np.flatnonzero(active)
            if rows.size == 0:
                break
            e, ec, sing = sysm.solve(n, rows)
            v = value(e, ec)
            where = blk[rows]
            etai[where], singular[where], order[where] = e, singular[where] | sing, n
            if ec is not None:
                eta_c[where] = ec
            with np.errstate(invalid="ignore", divide="ignore"):
                err = np.abs(v - prev[rows]) / np.abs(v)
            error[where] = err
            prev[rows] = v
            active[rows[(err <= rtol) | ~np.isfinite(v)]] = False
        unconverged[blk[active]] = True
    error[~np.isfinite(error)] = np.nan
    return dict(eta_k=etai.sum(axis=1), etai=etai, eta_c=eta_c, pressure=p_star, singular=singular, order=order,
                error=error, unconverged=unconverged)


def kinetic_viscosity_sonine(mixture: Mixture, sonine: int = 2, thermostat: str = THERMOSTAT, cumulants=CUMULANTS,
                             *, state=None):
    """Kinetic viscosity at Sonine order ``sonine`` (this module's own solver, any N incl. 1; dense too).

    Returns
    -------
    (eta_k, eta_k_species, state): reduced :math:`\\eta_k^*` [-] of shape ``mixture.shape``, the species
    shares (..., s) [-], and the homogeneous state used (a :class:`granvisc.Result` for a bool
    ``cumulants`` computed here, else a :class:`SonineState`).  See :func:`granvisc.kinetic_viscosity`
    for the packaged form (``sonine="auto"`` too).
    """
    req = make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, state=state)
    n = _check_order(req.sonine)
    K = req.cumulants
    if state is None and K <= 2:
        state = homogeneous_state(mixture, cumulants=K == 2, on_failure="nan")
    st = _state_for(mixture, K, state, on_failure="nan")
    out = _solve_orders(mixture, thermostat, K, st, n, None, level=1)
    s = mixture.s
    return out["eta_k"].reshape(mixture.shape), out["etai"].reshape(mixture.shape + (s,)), state if state is not None else st


def _check_order(sonine):
    """A fixed order (already parsed by :func:`granvisc.request.parse_sonine`): ``"auto"`` is not one."""
    if sonine == "auto":
        raise ValueError(f"sonine must be an integer in [1, {NMAX}] here (kinetic_viscosity_sonine solves one "
                         "fixed order; sonine='auto' is granvisc.kinetic_viscosity's); got 'auto'")
    return sonine


def shear_viscosity_sonine(mixture: Mixture, sonine=SONINE, thermostat: str = THERMOSTAT, cumulants=CUMULANTS, *,
                           rtol: float = SONINE_RTOL, engine: str = "auto", on_failure: str = "raise",
                           state=None, level: int = 2) -> Result:
    """:func:`granvisc.shear_viscosity` at Sonine order ``sonine`` (1 with a bool ``cumulants`` = today's result, bit for bit).

    Parameters
    ----------
    sonine : int or "auto"
        1 with ``cumulants`` False/True (or 0, 1, 2) delegates to :func:`granvisc.shear_viscosity`
        (identical result).  2..NMAX: the order-N system of this module (dilute and dense).
        ``"auto"``: at every point the smallest order n >= 2 whose eta* differs from the order
        n - 1 by at most ``rtol`` (relative); where no order up to NMAX does, the NMAX value with the
        soft status bit :data:`granvisc.status.SONINE_UNCONVERGED`.
    cumulants : bool or int
        False: Maxwellian f^(0); True (= 2): a_2 only, the library's state; K in 3..KMAX: the
        homogeneous state with a_2..a_K (:func:`homogeneous_state_sonine`; see the module
        docstring for what enters the viscosity).
    rtol : float
        Relative tolerance of ``sonine="auto"``, in (0, 1) (default ``SONINE_RTOL`` = 1e-4).
    state : Result or SonineState, optional
        A homogeneous state computed before for this mixture and ``cumulants``.
    level : {1, 2}
        2: eta*, eta_k*, eta_c*, p* (:func:`granvisc.shear_viscosity`); 1: the kinetic part only
        (:func:`granvisc.kinetic_viscosity`; eta*, eta_c*, p* NaN; auto judged on eta_k*).

    Returns
    -------
    Result
        As :func:`granvisc.shear_viscosity` (``c`` = 2 a_{i,2}), with ``sonine`` the order used per
        point and ``truncation_error`` :math:`|\\eta_N-\\eta_{N-1}|/|\\eta_N|` (None at a fixed N = 1).
    """
    req = make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol, engine=engine,
                       on_failure=on_failure, state=state)
    sonine, rtol, K = req.sonine, req.rtol, req.cumulants
    if level not in (1, 2):
        raise ValueError(f"level must be 1 (kinetic) or 2 (full); got {level!r}")
    if sonine == 1 and K <= 2 and not isinstance(state, SonineState):
        from .viscosity import kinetic_viscosity
        fn = shear_viscosity if level == 2 else kinetic_viscosity
        return fn(mixture, thermostat, K == 2, engine=engine, on_failure=on_failure, state=state)
    st = _state_for(mixture, K, state, engine=engine, on_failure=on_failure)
    status = np.array(np.reshape(st.status, (mixture.size,)), copy=True)
    from . import _engine

    eng = _engine.choose(engine, mixture.size, mixture.s)
    out = _solve_orders(mixture, thermostat, K, st, sonine, rtol, level, engine=eng)
    status = np.where(out["unconverged"], status | _st.SONINE_UNCONVERGED, status)
    eta_k = out["eta_k"]
    if level == 2:
        fl = _flat(mixture)
        eta_c = np.where(_density(fl[1], fl[2], fl[5], _dimension(mixture)) > 0, out["eta_c"], 0.0)
        eta = eta_k + eta_c
    else:
        eta_c = eta = np.full(eta_k.shape, np.nan)
    status = np.where(out["singular"], status | _st.SINGULAR, status)
    status = np.where(np.isfinite(eta_k) & ~(eta_k > 0), status | _st.NEGATIVE_ETA_K, status)
    status = np.where(np.isfinite(eta) & (eta_k > 0) & ~(eta > 0), status | _st.NEGATIVE_ETA, status)
    bad = _st.fatal(status)
    if np.any(bad) and on_failure == "raise":
        p = int(np.flatnonzero(bad)[0])
        where = mixture[np.unravel_index(p, mixture.shape)] if mixture.shape else mixture
        raise _st.NoPhysicalSolution(f"{_st.describe(status[p])} at {where!r} (Sonine order {sonine!r}, "
                                     f"cumulants={cumulants!r}); {int(np.sum(bad))} of {bad.size} point(s) "
                                     "affected. Pass on_failure='nan' to get NaN there with a status flag.")
    shape, s = mixture.shape, mixture.s
    nanif = lambda v: np.where(bad, np.nan, v).reshape(shape)  # noqa: E731
    err = None if sonine == 1 else nanif(out["error"])
    pressure = out["pressure"].reshape(shape) if level == 2 else np.full(shape, np.nan)
    return Result(eta=nanif(eta), eta_kinetic=nanif(eta_k),
                  eta_kinetic_species=np.where(bad[:, None], np.nan, out["etai"]).reshape(shape + (s,)),
                  eta_collisional=nanif(eta_c), gamma=st.gamma, c=st.c, zeta=st.zeta,
                  pressure=pressure, status=status.reshape(shape), thermostat=thermostat,
                  cumulants=K if K > 2 else K == 2, mixture=mixture,
                  sonine=out["order"].reshape(shape), truncation_error=err)
