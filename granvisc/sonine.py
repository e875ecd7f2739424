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

Dense mixtures: the right-hand side of row (i, p) is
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
:math:`\\tfrac{d+1}2\\zeta^{(0)}` for the :math:`2\\zeta^{(0)}` of D; the dimension is the mixture's
(``mixture.dimension``; its facts from :mod:`granvisc.dimensions`), the engine's d = 2 twin has
``DIM = 2`` and the ``*_d2`` generated functions bound (:func:`granvisc._engine.sonine_kernel`).

The library never imports SymPy.  The per-point work (assembly, the one linear solver, order after
order and the stop of ``sonine="auto"``) is :mod:`granvisc._sonine_kernel`, one source run as
imported (``engine="python"``) or compiled by :mod:`granvisc._engine` (``"numba"``); this module
prepares its named inputs (NumPy, vectorized over points) and packages the :class:`Result`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from . import _engine
from . import _sonine_kernel as SK
from . import status as _st
from ._first_sonine import LEVEL, kernel_result
from ._sonine_state import (KMAX, _collision_weight, _density, _flat, _nu_ref, _state_for,
                            homogeneous_state_sonine)
# the rest of the homogeneous state with a_2..a_K, under its names here (granvisc.viscosity and the tests use them)
from ._sonine_state import QMAX, _kstate_eval, _kstate_root, homogeneous_result  # noqa: F401
from .defaults import CUMULANTS, SONINE, SONINE_RTOL, THERMOSTAT
from .mixture import Mixture
from .request import THERMOSTATS, Request, make_request
from .result import Result
from .states import SonineState

__all__ = ["NMAX", "KMAX", "SONINE_RTOL", "SonineState", "homogeneous_state_sonine", "kinetic_viscosity_sonine",
           "shear_viscosity_sonine"]

#: largest Sonine order available (the generated code's p, q < NMAX)
NMAX = SK.NMAX
# (KMAX, QMAX: granvisc._sonine_state, the homogeneous state with a_2..a_K; re-exported here)


# ------------------------------------------------------------------ the order-N solve (granvisc._sonine_kernel)
@dataclass(frozen=True)
class OrderInputs:
    """The per-point inputs of the order-N engine, by name (the layouts of :mod:`granvisc._sonine_kernel`).

    ``point`` (P, NPOINT): zeta^(0)/n at T = 1, kappa = xi/zeta, nu_ref (61) and the number density at
    the columns ZETA_, KAPPA_, NU_REF_, DENS_; ``species`` (P, NSPECIES, s): masses, fractions,
    gamma_i, c_i, b_i = m_i/(2 gamma_i) at the rows MASS_ ... B_; ``pairs`` (P, NPAIRS, s, s):
    sigma_ij, chi_ij, alpha_ij and n_j sigma_ij^(d-1) chi_ij per n at SIGMA_ ... WEIGHT_; ``ok``: a
    finite homogeneous state (the other points are not solved); ``dim``: the mixture's dimension.
    """

    point: np.ndarray
    species: np.ndarray
    pairs: np.ndarray
    ok: np.ndarray
    dim: int


def _inputs(mixture, thermostat, K, st) -> OrderInputs:
    """The engine's inputs at every point of ``mixture`` with the homogeneous state ``st`` of order K."""
    dim = mixture.dimension
    m, x, d, chi, alpha, phi = _flat(mixture)
    P, s = m.shape
    gamma = np.reshape(st.gamma, (P, s)).astype(float)
    c = np.reshape(st.c, (P, s)).astype(float) if K >= 2 else np.zeros((P, s))
    nu_ref = _nu_ref(m, d, mixture.reference, dim)
    point = np.empty((P, SK.NPOINT))
    point[:, SK.ZETA_] = np.reshape(st.zeta, (P,)) * nu_ref  # zeta^(0)/n at T = 1
    point[:, SK.KAPPA_] = THERMOSTATS[thermostat]
    point[:, SK.NU_REF_] = nu_ref
    point[:, SK.DENS_] = _density(x, d, phi, dim)
    species = np.empty((P, SK.NSPECIES, s))
    species[:, SK.MASS_], species[:, SK.FRACTION_], species[:, SK.GAMMA_], species[:, SK.CUMULANT_] = m, x, gamma, c
    species[:, SK.B_] = m / (2.0 * gamma)
    pairs = np.empty((P, SK.NPAIRS, s, s))
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    pairs[:, SK.SIGMA_], pairs[:, SK.CHI_], pairs[:, SK.ALPHA_] = sig, chi, alpha
    pairs[:, SK.WEIGHT_] = _collision_weight(x, sig, chi, dim)
    ok = np.all(np.isfinite(gamma), axis=1) & np.isfinite(point[:, SK.ZETA_])
    return OrderInputs(point=point, species=species, pairs=pairs, ok=ok, dim=dim)


def _solve_orders(mixture, thermostat, K, st, sonine, rtol, level=2, engine="python"):
    """Order ``sonine`` (int) or the adaptive order (``"auto"``, tolerance ``rtol``) at every point.

    Returns a dict of (P, ...) arrays: ``eta_k``, ``etai``, ``eta_c`` (NaN at level 1), ``pressure``,
    ``singular``, ``order`` (the order used), ``error`` (the truncation estimate of
    :func:`granvisc._sonine_kernel.solve_orders_point`; NaN at order 1 or where not finite) and
    ``unconverged`` (auto: not :func:`~granvisc._sonine_kernel.converged` up to NMAX).  The
    convergence is judged on eta* (level 2) or eta_k* (level 1).  ``engine``: "python" (the kernel
    source as imported) or "numba" (the same source compiled, parallel over points).
    """
    inp = _inputs(mixture, thermostat, K, st)
    P, s = inp.species.shape[0], inp.species.shape[2]
    auto = sonine == "auto"
    n_hi = NMAX if auto else int(sonine)
    n_lo = 1 if auto else max(1, n_hi - 1)
    idx = np.flatnonzero(inp.ok)
    row = np.full((P, SK.NOUT), np.nan)
    row[:, SK.ORDER_] = 1 if auto else n_hi
    etai = np.full((P, s), np.nan)
    status = np.zeros(P, dtype=np.int64)
    if idx.size:
        kern = _engine.sonine_kernel(engine, inp.dim)  # the python or the compiled twin of one source
        every = idx.size == P  # (no copies of the inputs and outputs where every point has a state)
        pick = (lambda a: a) if every else (lambda a: np.ascontiguousarray(a[idx]))  # noqa: E731
        r_out, e_out, s_out = (row, etai, status) if every else (row[idx], etai[idx], status[idx])
        nchunks = max(1, min(idx.size, 8 * (os.cpu_count() or 1))) if engine == "numba" else 1
        with np.errstate(all="ignore"):  # the plain-Python engine: IEEE results as compiled (error_model numpy)
            kern.solve_orders_many(pick(inp.point), pick(inp.species), pick(inp.pairs), bool(K >= 2), int(level),
                                   n_lo, n_hi, auto, float(rtol if rtol is not None else 0.0), r_out, e_out, s_out,
                                   nchunks)
        if not every:
            row[idx], etai[idx], status[idx] = r_out, e_out, s_out
    error = row[:, SK.ERROR_]
    error[~np.isfinite(error)] = np.nan
    return dict(eta_k=etai.sum(axis=1), etai=etai, eta_c=row[:, SK.ETA_C_], pressure=row[:, SK.PRESSURE_],
                singular=(status & _st.SINGULAR) != 0, order=row[:, SK.ORDER_].astype(np.int64), error=error,
                unconverged=(status & _st.SONINE_UNCONVERGED) != 0, dense=inp.point[:, SK.DENS_] > 0)


def _solve(mixture, n, thermostat, K, st):
    """The order-n system at every point: dict of reduced outputs, shape (P, ...)."""
    out = _solve_orders(mixture, thermostat, K, st, n, None, level=2)
    return dict(eta_k=out["eta_k"], etai=out["etai"], eta_c=out["eta_c"], pressure=out["pressure"],
                singular=out["singular"])


def order_n_system(inp: OrderInputs, p: int, n: int):
    """The order-n matrix (s n, s n) (index i*n + q) and right-hand side (s n,) at point ``p`` (plain Python).

    The assembly of the engine (:mod:`granvisc._sonine_kernel`) before the solve, for the tests.
    """
    kern = _engine.sonine_kernel("python", inp.dim)
    s = inp.species.shape[2]
    spc, prs, pt = inp.species[p], inp.pairs[p], inp.point[p]
    M, rhs, c00 = np.empty((s, NMAX, s, NMAX)), np.empty((s, NMAX)), np.empty((s, s))
    kern.leading_block_cumulants(spc, prs, s, c00)
    kern.right_hand_side(spc, prs, pt, s, rhs)
    kern.collision_matrix(spc, prs, pt, s, c00, M)
    return M[:, :n, :, :n].reshape(s * n, s * n), rhs[:, :n].reshape(s * n)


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
        state = kernel_result(mixture, "driven", K == 2, LEVEL["homogeneous"], req.engine, "nan")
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
        ``"auto"``: at every point the smallest order n >= 3 whose eta* differs from the order
        n - 1, and the order n - 1 from n - 2, by at most ``rtol`` (relative;
        :func:`granvisc._sonine_kernel.converged`); where no order up to NMAX does, the NMAX value
        with the soft status bit :data:`granvisc.status.SONINE_UNCONVERGED`.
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
        point and ``truncation_error`` :math:`|\\eta_N-\\eta_{N-1}|/|\\eta_N|` (None at a fixed N = 1; in
        auto the larger of that and :math:`|\\eta_{N-1}-\\eta_{N-2}|/|\\eta_{N-1}|`).
    """
    req = make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol, engine=engine,
                       on_failure=on_failure, state=state)
    if level not in (1, 2):
        raise ValueError(f"level must be 1 (kinetic) or 2 (full); got {level!r}")
    if req.first_sonine_kernel and not isinstance(req.state, SonineState):
        return kernel_result(req.mixture, req.thermostat, req.cumulants == 2, level, req.engine, req.on_failure,
                             req.state)
    return solve_request(req, level)


def solve_request(req: Request, level: int) -> Result:
    """The order-N viscosity of a parsed request (level 2: full, 1: kinetic only) as a :class:`Result`.

    The homogeneous state (given, or :func:`homogeneous_state_sonine` of order K), the engine's
    solve at every point (:func:`_solve_orders`), then the status bits and NaN where they are fatal.
    """
    mixture, thermostat, sonine, rtol, K = req.mixture, req.thermostat, req.sonine, req.rtol, req.cumulants
    st = _state_for(mixture, K, req.state, engine=req.engine, on_failure=req.on_failure)
    status = np.array(np.reshape(st.status, (mixture.size,)), copy=True)
    eng = _engine.choose(req.engine, mixture.size, mixture.s)
    out = _solve_orders(mixture, thermostat, K, st, sonine, rtol, level, engine=eng)
    status = np.where(out["unconverged"], status | _st.SONINE_UNCONVERGED, status)
    eta_k = out["eta_k"]
    if level == 2:
        eta_c = np.where(out["dense"], out["eta_c"], 0.0)
        eta = eta_k + eta_c
    else:
        eta_c = eta = np.full(eta_k.shape, np.nan)
    status = np.where(out["singular"], status | _st.SINGULAR, status)
    status = np.where(np.isfinite(eta_k) & ~(eta_k > 0), status | _st.NEGATIVE_ETA_K, status)
    status = np.where(np.isfinite(eta) & (eta_k > 0) & ~(eta > 0), status | _st.NEGATIVE_ETA, status)
    bad = _st.fatal(status)
    if np.any(bad) and req.on_failure == "raise":
        p = int(np.flatnonzero(bad)[0])
        where = mixture[np.unravel_index(p, mixture.shape)] if mixture.shape else mixture
        raise _st.NoPhysicalSolution(f"{_st.describe(status[p])} at {where!r} (Sonine order {sonine!r}, "
                                     f"cumulants={req.cumulants_value!r}); {int(np.sum(bad))} of {bad.size} point(s) "
                                     "affected. Pass on_failure='nan' to get NaN there with a status flag.")
    shape, s = mixture.shape, mixture.s
    nanif = lambda v: np.where(bad, np.nan, v).reshape(shape)  # noqa: E731
    err = None if sonine == 1 else nanif(out["error"])
    pressure = out["pressure"].reshape(shape) if level == 2 else np.full(shape, np.nan)
    return Result(eta=nanif(eta), eta_kinetic=nanif(eta_k),
                  eta_kinetic_species=np.where(bad[:, None], np.nan, out["etai"]).reshape(shape + (s,)),
                  eta_collisional=nanif(eta_c), gamma=st.gamma, c=st.c, zeta=st.zeta,
                  pressure=pressure, status=status.reshape(shape), thermostat=thermostat,
                  cumulants=req.cumulants_value, mixture=mixture,
                  sonine=out["order"].reshape(shape), truncation_error=err)
