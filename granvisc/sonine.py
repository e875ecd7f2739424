"""Shear viscosity beyond the first Sonine approximation (dilute; stage 2 of the Sonine-order issue).

The first-order distribution is expanded in N Sonine polynomials
(Chapman-Cowling Ch. 7; Garzo-Dufty PRE 59, 5895 (1999))

.. math::  f_i^{(1)} = -a\\,f_{i,M}\\,m_iV_xV_y\\sum_{q<N}X_{i,q}S_q(m_iV^2/2T_i),

and the Galerkin projection on :math:`m_iV_xV_yS_p/(n_iT_i^2)` gives the sN x sN system that
generalizes (46):

.. math::
    \\sum_q\\Big[\\sum_j n_j\\sigma_{ij}^2\\chi_{ij}T^{(1)}_{ij,pq} + D_{pq}\\Big]X_{i,q}
    + \\sum_{j\\ne i}\\sum_q n_j\\sigma_{ij}^2\\chi_{ij}T^{(2)}_{ij,pq}X_{j,q} = \\frac{\\delta_{p0}}{T_i},
    \\qquad D_{pq} = (2\\zeta^{(0)}-\\tfrac12\\xi^{(0)})N_p\\delta_{pq} + \\tfrac12\\zeta^{(0)}\\langle p|V\\cdot\\partial_V|q\\rangle,

with :math:`\\eta^k_i = n_iT_i^2X_{i,0}` (orthogonality).  The pair cores T^(1), T^(2), the norms
N_p and the dilation matrix are generated (``granvisc/_generated/sonine.py``, derived in
``derivations/sonine.py``); D is the time derivative through T and the thermostat term of (1)
acting on f^(1) (its p = q = 0 element is the -(1/2)(xi + zeta) of (46)).

Conventions (stage 2):

* **Dilute only** (phi = 0): the Enskog shift terms (49) and the collisional transfer (50) at
  order N are stage 3.  A mixture with phi > 0 is refused.
* **Reference distributions.**  The homogeneous state (gamma_i, c_i, zeta) is the library's
  (:func:`granvisc.homogeneous_state`, the K = 2 convention).  With ``cumulants=True`` the
  c_i corrections of (C7)-(C8) are kept in the leading (p = q = 0) block, exactly as in (46),
  and the higher blocks use Maxwellian references (c_i = 0 there: they are O(c) corrections
  to O(N >= 2) terms).  With ``cumulants=False`` everything is at c_i = 0.  At N = 1 both are
  today's (46).

The library never imports SymPy; everything here is NumPy, vectorized over parameter points.
"""

from __future__ import annotations

import numpy as np

from . import status as _st
from ._generated import pairs as _P
from ._generated import sonine as _S
from .mixture import Mixture
from .viscosity import THERMOSTATS, Result, homogeneous_state, shear_viscosity

__all__ = ["NMAX", "kinetic_viscosity_sonine", "shear_viscosity_sonine"]

#: largest Sonine order available (the generated code's p, q < NMAX)
NMAX = _S.NMAX


def _pair_blocks(b_i, b_j, mu_ji, mu_ij, alpha, n):
    """(T1, T2), each of shape (P, n, n), from the generated pair cores."""
    t = np.array(np.broadcast_arrays(*_S.tau_pair(b_i, b_j, mu_ji, mu_ij, alpha)), dtype=float)
    N = NMAX
    T1 = np.moveaxis(t[: N * N].reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]
    T2 = np.moveaxis(t[N * N:].reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]
    return T1, T2


def _self_block(b, alpha, n):
    t = np.array(np.broadcast_arrays(*_S.tau_self(b, alpha)), dtype=float)
    N = NMAX
    return np.moveaxis(t.reshape((N, N) + t.shape[1:]), (0, 1), (-2, -1))[..., :n, :n]


def _c_terms(fn, b_i, b_j, mu_ji, alpha):
    """(value, c_i, c_j) of a first-Sonine pair term (granvisc._generated.pairs: scalar math), per point."""
    b_j, mu_ji = np.broadcast_to(b_j, b_i.shape), np.broadcast_to(mu_ji, b_i.shape)
    return np.array([fn(float(p), float(q), float(u), float(a)) for p, q, u, a in zip(b_i, b_j, mu_ji, alpha)]).T


def sonine_matrix(m, x, d, chi, alpha, gamma, c, zeta, kappa, n, cumulants=True):
    """The sN x sN matrix and right-hand side of the order-n system, per unit number density.

    Parameters
    ----------
    m, x, d : (P, s) masses, mole fractions, diameters; chi, alpha : (P, s, s);
    gamma, c : (P, s) temperature ratios and cumulants (K = 2 state); zeta : (P,) the common
    cooling rate zeta^(0)/n at T = 1; kappa : (P,) xi/zeta; n : Sonine order (1..NMAX).

    Returns
    -------
    (M, rhs) with M of shape (P, s n, s n) (index i*n + p) and rhs (P, s n).
    """
    P, s = m.shape
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    w = x[:, None, :] * sig**2 * chi  # n_j sigma_ij^2 chi_ij per n
    b = m / (2.0 * gamma)
    M = np.zeros((P, s, n, s, n))
    norms = np.array(_S.norms(), dtype=float)[:n]
    dil = np.array(_S.dilation(), dtype=float).reshape(NMAX, NMAX)[:n, :n]
    for i in range(s):
        for j in range(s):
            a = alpha[:, i, j]
            if i == j:
                T = _self_block(b[:, i], a, n)
                M[:, i, :, i, :] += w[:, i, i, None, None] * T
                if cumulants:  # the c_i terms of (C7) in the leading block, as in (46)
                    f1 = _c_terms(_P.tau_first_slot_pair, b[:, i], b[:, i], 0.5, a)
                    f2 = _c_terms(_P.tau_second_slot_pair, b[:, i], b[:, i], 0.5, a)
                    M[:, i, 0, i, 0] += w[:, i, i] * (f1[1] + f1[2] + f2[1] + f2[2]) * c[:, i]
                continue
            mu_ji = m[:, j] / (m[:, i] + m[:, j])
            mu_ij = m[:, i] / (m[:, i] + m[:, j])
            T1, T2 = _pair_blocks(b[:, i], b[:, j], mu_ji, mu_ij, a, n)
            M[:, i, :, i, :] += w[:, i, j, None, None] * T1
            M[:, i, :, j, :] += w[:, i, j, None, None] * T2
            if cumulants:  # (C7)-(C8): c_j in the first slot, c_i in the second
                f1 = _c_terms(_P.tau_first_slot_pair, b[:, i], b[:, j], mu_ji, a)
                f2 = _c_terms(_P.tau_second_slot_pair, b[:, i], b[:, j], mu_ji, a)
                M[:, i, 0, i, 0] += w[:, i, j] * f1[2] * c[:, j]
                M[:, i, 0, j, 0] += w[:, i, j] * f2[1] * c[:, i]
        # non-collisional terms D: time derivative through T, and the thermostat
        xi = kappa * zeta
        M[:, i, :, i, :] += ((2.0 * zeta - 0.5 * xi)[:, None, None] * np.diag(norms)
                             + 0.5 * zeta[:, None, None] * dil)
    rhs = np.zeros((P, s, n))
    rhs[:, :, 0] = 1.0 / gamma
    return M.reshape(P, s * n, s * n), rhs.reshape(P, s * n)


def _flat(mix):
    N, s = mix.size, mix.s

    def f(a, shape):
        return np.array(np.reshape(a, shape), dtype=float)

    return (f(mix.masses, (N, s)), f(mix.fractions, (N, s)), f(mix.diameters, (N, s)), f(mix.chi, (N, s, s)),
            f(mix.alpha_ij, (N, s, s)), f(mix.phi, (N,)))


def _nu_ref(m, d, ref):
    a, b = ref
    sig = 0.5 * (d[:, a] + d[:, b])
    v0 = np.sqrt(2.0 * (1.0 / m[:, a] + 1.0 / m[:, b]))
    return np.sqrt(np.pi) * sig * sig * v0


def kinetic_viscosity_sonine(mixture: Mixture, sonine: int = 2, thermostat: str = "driven", cumulants: bool = True,
                             *, state: Result | None = None):
    """Dilute kinetic viscosity at Sonine order ``sonine`` (this module's own solver, any N incl. 1).

    Returns
    -------
    (eta_k, eta_k_species, state): reduced :math:`\\eta_k^*` of shape ``mixture.shape``, the species
    shares (..., s), and the homogeneous state used (a :class:`granvisc.Result`).
    """
    if not isinstance(mixture, Mixture):
        raise TypeError(f"mixture must be a granvisc.Mixture; got {type(mixture).__name__}")
    n = int(sonine)
    if not 1 <= n <= NMAX or n != sonine:
        raise ValueError(f"sonine must be an integer in [1, {NMAX}]; got {sonine!r}")
    if thermostat not in THERMOSTATS:
        raise ValueError(f"thermostat must be one of {sorted(THERMOSTATS)}; got {thermostat!r}")
    m, x, d, chi, alpha, phi = _flat(mixture)
    if np.any(phi > 0):
        raise NotImplementedError("Sonine orders beyond the first are implemented for phi = 0 only (stage 2); "
                                  "the Enskog terms (49), (50) at order N are the next stage")
    if state is None:
        state = homogeneous_state(mixture, cumulants=cumulants, on_failure="nan")
    P, s = m.shape
    gamma = np.reshape(state.gamma, (P, s)).astype(float)
    c = np.reshape(state.c, (P, s)).astype(float) if cumulants else np.zeros((P, s))
    nu_ref = _nu_ref(m, d, mixture.reference)
    zeta = np.reshape(state.zeta, (P,)) * nu_ref  # zeta^(0)/n at T = 1
    kappa = np.full(P, THERMOSTATS[thermostat])
    ok = np.all(np.isfinite(gamma), axis=1) & np.isfinite(zeta)
    etai = np.full((P, s), np.nan)
    if np.any(ok):
        M, rhs = sonine_matrix(m[ok], x[ok], d[ok], chi[ok], alpha[ok], gamma[ok], c[ok], zeta[ok], kappa[ok], n,
                               cumulants)
        X = np.linalg.solve(M, rhs[..., None])[..., 0].reshape(-1, s, n)
        etai[ok] = x[ok] * gamma[ok] ** 2 * X[:, :, 0] * nu_ref[ok, None]
    eta_k = etai.sum(axis=1)
    return eta_k.reshape(mixture.shape), etai.reshape(mixture.shape + (s,)), state


def shear_viscosity_sonine(mixture: Mixture, sonine=1, thermostat: str = "driven", cumulants: bool = True, *,
                           rtol: float = 1e-6, engine: str = "auto", on_failure: str = "raise",
                           state: Result | None = None) -> Result:
    """:func:`granvisc.shear_viscosity` at Sonine order ``sonine`` (1 = today's result, bit for bit).

    Parameters
    ----------
    sonine : int or "auto"
        1 delegates to :func:`granvisc.shear_viscosity` (identical result).  2..NMAX: the order-N
        system of this module (phi = 0 only, for now).  ``"auto"``: raise the order until
        successive eta differ by at most ``rtol`` (relative) at every point, up to NMAX (points
        that have not converged by then get the ``NO_CONVERGENCE`` status bit).
    rtol : float
        Convergence tolerance of ``sonine="auto"``.

    Returns
    -------
    Result
        As :func:`granvisc.shear_viscosity`; at phi = 0, eta = eta_kinetic, eta_collisional = 0, p* = 1.
    """
    if sonine == 1 or (isinstance(sonine, (int, np.integer)) and not isinstance(sonine, bool) and int(sonine) == 1):
        return shear_viscosity(mixture, thermostat, cumulants, engine=engine, on_failure=on_failure, state=state)
    if state is None:
        state = homogeneous_state(mixture, cumulants=cumulants, engine=engine, on_failure=on_failure)
    status = np.array(state.status, copy=True)
    if sonine == "auto":
        prev, _, _ = kinetic_viscosity_sonine(mixture, 1, thermostat, cumulants, state=state)
        done = np.zeros(mixture.shape, dtype=bool)
        for n in range(2, NMAX + 1):
            eta, etai, _ = kinetic_viscosity_sonine(mixture, n, thermostat, cumulants, state=state)
            done = np.abs(eta - prev) <= rtol * np.abs(eta)
            prev = eta
            if np.all(done | ~np.isfinite(eta)):
                break
        status = np.where(done | ~np.isfinite(eta), status, status | _st.NO_CONVERGENCE)
    else:
        if isinstance(sonine, bool) or not isinstance(sonine, (int, np.integer)):
            raise ValueError(f"sonine must be an integer in [1, {NMAX}] or 'auto'; got {sonine!r}")
        eta, etai, _ = kinetic_viscosity_sonine(mixture, int(sonine), thermostat, cumulants, state=state)
    status = np.where(np.isfinite(eta) & ~(eta > 0), status | _st.NEGATIVE_ETA_K, status)
    bad = _st.fatal(status)
    if np.any(bad) and on_failure == "raise":
        raise _st.NoPhysicalSolution(f"{int(np.sum(bad))} point(s) without a physical solution at Sonine order "
                                     f"{sonine!r}; pass on_failure='nan'")
    eta = np.where(bad, np.nan, eta)
    return Result(eta=eta, eta_kinetic=eta, eta_kinetic_species=etai, eta_collisional=np.zeros_like(eta),
                  gamma=state.gamma, c=state.c, zeta=state.zeta, pressure=np.ones_like(eta), status=status,
                  thermostat=thermostat, cumulants=bool(cumulants), mixture=mixture)
