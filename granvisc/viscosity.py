"""Shear viscosity and the homogeneous state: the public calculation functions.

The theory (seed paper, Secs. III-IV): the zeroth-order homogeneous state (35)
fixes the temperature ratios :math:`\\gamma_i = T_i/T`, the cumulants
:math:`c_i` (43) and the cooling rate :math:`\\zeta^{(0)}`; the kinetic
viscosities solve the s x s system (46) with the collision integrals (47)-(49);
the collisional transfer is (50) and the pressure (36).  All collision
integrals are generated from the SymPy derivations (``granvisc/_generated``);
this module only validates, dispatches and packages.

Beyond the first Sonine approximation (``sonine=N`` or ``"auto"``, ``cumulants=K``) the
calculation is ``granvisc.sonine``'s (imported on first use); ``sonine=1`` with a bool
``cumulants`` is the first-Sonine kernel, unchanged.
"""

from __future__ import annotations

import numbers
import os

import numpy as np

from . import _engine
from . import cost as _cost
from . import defaults as _defaults
from . import request as _request
from . import fields as _f
from . import status as _st
from .defaults import CUMULANTS, SONINE, THERMOSTAT
from .mixture import Mixture
from .result import Result
from .validate import strict_bool

__all__ = ["shear_viscosity", "homogeneous_state", "kinetic_viscosity", "Result", "THERMOSTATS", "SONINE_RTOL",
           "check_sonine"]

#: thermostat name -> kappa = xi^(0)/zeta^(0) in (46) (granvisc.request's, the one place)
THERMOSTATS = _request.THERMOSTATS

_LEVEL = {"homogeneous": 0, "kinetic": 1, "full": 2}

#: default relative tolerance of ``sonine="auto"`` (set in granvisc.defaults; re-exported here)
SONINE_RTOL = _defaults.SONINE_RTOL


def check_sonine(sonine, rtol=SONINE_RTOL):
    """Validate the Sonine order and the tolerance of ``sonine="auto"``; returns ``(sonine, rtol)``.

    The parser is :func:`granvisc.request.parse_sonine` (kept under this name for its callers).
    """
    return _request.parse_sonine(sonine, rtol)


def _cumulant_order(cumulants) -> bool:
    """True for an integer ``cumulants`` >= 2 (a_2..a_K: granvisc.sonine); bools, 0 and 1 are the kernel's."""
    return (isinstance(cumulants, numbers.Integral) and not isinstance(cumulants, (bool, np.bool_))
            and int(cumulants) >= 2)


def _flatten(mix: Mixture):
    """C-contiguous, writable float copies of the kernel's inputs, one row per point.

    Writable on purpose: Numba compiles a separate specialisation for every pattern of
    read-only arguments, and the Mixture's broadcast views are read-only.
    """
    N = mix.size
    s = mix.s

    def flat(a, shape):
        return np.array(np.reshape(a, shape), dtype=float, order="C", copy=True)

    return (flat(mix.masses, (N, s)), flat(mix.fractions, (N, s)), flat(mix.diameters, (N, s)),
            flat(mix.chi, (N, s, s)), flat(mix.alpha_ij, (N, s, s)), flat(mix.phi, (N,)))


def _check_state_mixture(state: Result, mix: Mixture) -> None:
    """Raise ValueError unless ``state`` belongs to ``mix`` (:func:`granvisc.request.check_state_mixture`)."""
    _request.check_state_mixture(state, mix)


def _run(mix: Mixture, thermostat, cumulants, level, engine, on_failure, state=None):
    if not isinstance(mix, Mixture):
        raise TypeError(f"mixture must be a granvisc.Mixture; got {type(mix).__name__}")
    if not isinstance(thermostat, str) or thermostat not in THERMOSTATS:
        raise ValueError(f"thermostat must be one of {sorted(THERMOSTATS)}; got {thermostat!r}")
    cumulants = strict_bool(cumulants, "cumulants", strings=False)
    if not isinstance(on_failure, str) or on_failure not in ("raise", "nan"):
        raise ValueError(f"on_failure must be 'raise' or 'nan'; got {on_failure!r}")
    kappa_val = THERMOSTATS[thermostat]
    N, s = mix.size, mix.s
    m, x, d, chi, alpha, phi = _flatten(mix)
    kappa = np.full(N, kappa_val)
    scal = np.full((N, _f.NSCALARS), np.nan)
    gam = np.full((N, s), np.nan)
    given = state is not None
    if given:
        if not isinstance(state, Result):
            raise TypeError(f"state must be a granvisc Result (from homogeneous_state); got {type(state).__name__}")
        if state.gamma.shape != mix.shape + (s,):
            raise ValueError(f"state has the shape {state.gamma.shape[:-1]} and {state.gamma.shape[-1]} species; "
                             f"the mixture {mix.shape} and {s}")
        if state.cumulants != bool(cumulants):
            raise ValueError(f"state was computed with cumulants={state.cumulants}; this call has cumulants={bool(cumulants)}")
        _check_state_mixture(state, mix)
        gam[:] = state.gamma.reshape(N, s)
    cc = np.full((N, s), np.nan)
    etai = np.full((N, s), np.nan)
    stat = np.zeros(N, dtype=np.int64)
    eng = _engine.choose(engine, N, s)
    K = _engine.kernel(eng, mix.dimension)
    if N:
        if eng == "numba":
            nchunks = max(1, min(N, 8 * (os.cpu_count() or 1)))
            K.solve_many(m, x, d, chi, alpha, phi, mix.reference[0], mix.reference[1], bool(cumulants), kappa,
                         level, scal, gam, cc, etai, stat, nchunks, given)
        else:
            W1 = np.empty((K.NW1, s))
            W2 = np.empty((K.NW2, s, s))
            for p in range(N):
                stat[p] = K.solve_point(m[p], x[p], d[p], chi[p], alpha[p], phi[p], mix.reference[0], mix.reference[1],
                                        s, bool(cumulants), kappa_val, level, scal[p], gam[p], cc[p], etai[p], W1, W2,
                                        given)
    bad = _st.fatal(stat)
    if np.any(bad) and on_failure == "raise":
        p = int(np.flatnonzero(bad)[0])
        where = mix[np.unravel_index(p, mix.shape)] if mix.shape else mix
        raise _st.NoPhysicalSolution(
            f"{_st.describe(stat[p])} at {where!r} (thermostat={thermostat!r}, cumulants={bool(cumulants)}); "
            f"{int(bad.sum())} of {N} point(s) affected. Pass on_failure='nan' to get NaN there with a status flag."
        )
    # where eta_k or eta is not positive, no viscosity output is physical
    neg = (stat & (_st.NEGATIVE_ETA_K | _st.NEGATIVE_ETA)) != 0
    scal[neg, _f.ETA] = np.nan
    scal[neg, _f.ETA_KINETIC] = np.nan
    scal[neg, _f.ETA_COLLISIONAL] = np.nan
    etai[neg] = np.nan
    shape = mix.shape
    return scal.reshape(shape + (_f.NSCALARS,)), gam.reshape(shape + (s,)), cc.reshape(shape + (s,)), etai.reshape(shape + (s,)), stat.reshape(shape)


def _scalars(scal, computed=_f.COLUMNS) -> dict:
    """The kernel's output rows as Result fields by name (granvisc.fields); names not ``computed`` are NaN."""
    return {name: scal[..., _f.index(name)] if name in computed else np.full(scal.shape[:-1], np.nan)
            for name in _f.COLUMNS}


def shear_viscosity(mixture: Mixture, thermostat: str = THERMOSTAT, cumulants: bool | int = CUMULANTS, *, sonine=SONINE,
                    rtol: float = SONINE_RTOL, engine: str = "auto", on_failure: str = "raise",
                    state: Result | None = None) -> Result:
    """Navier-Stokes shear viscosity of the mixture, first Sonine approximation (or order N).

    Parameters
    ----------
    mixture : Mixture
        The mixture (any batch shape).
    thermostat : {"driven", "free"}
        ``"driven"``: Gaussian thermostat :math:`\\xi^{(0)} = \\zeta^{(0)}` (the paper's
        simulated case); ``"free"``: free cooling, :math:`\\xi^{(0)}=0`.  Enters (46).
    cumulants : bool or int
        Keep the fourth cumulants :math:`c_i` of (43) (default).  ``False`` sets
        :math:`c_i = 0` everywhere, as CFD codes such as MFIX do.  A bool (or 0/1);
        strings are a ``ValueError``.  An integer K in [2, 5]: the homogeneous state with the
        Sonine coefficients :math:`a_{i,2}..a_{i,K}` (``granvisc.sonine.homogeneous_state_sonine``;
        K = 2 is ``True``; :math:`a_{i,3..K}` enter the viscosity through :math:`\\gamma_i` and
        :math:`\\zeta^{(0)}`).
    sonine : int or "auto"
        Sonine order N of the first-order distribution (``granvisc.sonine``): 1 (default) is
        the first Sonine approximation (46), this kernel, unchanged bit for bit; 2..NMAX (6) solves
        the sN x sN system that generalizes (46) (dilute and dense; (50) with the order-N
        :math:`\\eta^k_i`); ``"auto"``: at every point the smallest N >= 2 whose result changes
        from N - 1 by at most ``rtol`` (relative), else the N = NMAX value with the soft status
        bit :data:`granvisc.status.SONINE_UNCONVERGED`.  Anything else (other strings, bools,
        floats, integers outside [1, 6]) is a ``ValueError``.
    rtol : float
        Relative tolerance of ``sonine="auto"``, in (0, 1); default
        ``granvisc.viscosity.SONINE_RTOL`` = 1e-4.
    engine : {"auto", "python", "numba"}
        ``"auto"``: by cost, points x s^3 (plain Python below 64 binary points, or one
        point of 8 species; Numba-compiled above).  Both engines run the same algorithm
        and give the same status and, to rounding, the same numbers.  (The first-Sonine
        kernel and the homogeneous state; the order-N solve is NumPy.)
    on_failure : {"raise", "nan"}
        Where the theory has no physical solution (see :mod:`granvisc.status`):
        raise :class:`granvisc.status.NoPhysicalSolution`, or return NaN there
        with the reason in ``Result.status``.
    state : Result, optional
        A homogeneous state computed before for the same mixture and ``cumulants``
        (:func:`homogeneous_state`, or another call's result): the root search is
        skipped.  A state of another mixture (different masses, fractions, diameters,
        alpha_ij, phi or contact values) or another ``cumulants`` is a ``ValueError``.  The state does not depend on the thermostat ((30) is the same
        for both), so one state serves the driven and the free-cooling viscosity.

    Returns
    -------
    Result
        :math:`\\eta^*`, :math:`\\eta_k^*`, :math:`\\eta_c^*`, :math:`\\gamma_i`, :math:`c_i`,
        :math:`\\zeta^*`, :math:`p^*` and the status, in the units (60)-(61); ``sonine`` (the
        order used per point) and ``truncation_error`` (None at the default ``sonine=1``).

    Examples
    --------
    >>> import granvisc as gv
    >>> mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
    >>> r = gv.shear_viscosity(mix)
    >>> bool(r.eta > r.eta_kinetic > 0)
    True
    >>> r = gv.shear_viscosity(mix, sonine="auto")
    >>> int(r.sonine), bool(r.truncation_error <= 1e-4)
    (4, True)
    """
    req = _request.make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol,
                                engine=engine, on_failure=on_failure, state=state)
    sonine, rtol, cumulants = req.sonine, req.rtol, req.cumulants_value
    if isinstance(mixture, Mixture):  # the memory it needs, before any allocation (granvisc.cost)
        _cost.check_viscosity(mixture.s, mixture.size, sonine=sonine, cumulants=cumulants, what="mixture")
    if sonine != 1 or _cumulant_order(cumulants):
        from . import sonine as _sonine  # lazy: granvisc.sonine imports granvisc.viscosity

        return _sonine.shear_viscosity_sonine(mixture, sonine, thermostat, cumulants, rtol=rtol, engine=engine,
                                              on_failure=on_failure, state=state)
    scal, gam, cc, etai, stat = _run(mixture, thermostat, cumulants, _LEVEL["full"], engine, on_failure, state)
    return Result(
        **_scalars(scal), eta_kinetic_species=etai, gamma=gam, c=cc, status=stat, thermostat=thermostat,
        cumulants=bool(cumulants), mixture=mixture, sonine=np.ones(stat.shape, dtype=np.int64),
    )


def kinetic_viscosity(mixture: Mixture, thermostat: str = THERMOSTAT, cumulants: bool | int = CUMULANTS, *, sonine=SONINE,
                      rtol: float = SONINE_RTOL, engine: str = "auto", on_failure: str = "raise",
                      state: Result | None = None) -> Result:
    """Only the homogeneous state and the kinetic part (46); collisional outputs are NaN.

    Same parameters as :func:`shear_viscosity`; skips (50) and (36).  With ``sonine="auto"``
    the convergence is judged on :math:`\\eta_k^*`, and ``truncation_error`` is that of
    :math:`\\eta_k^*`.
    """
    req = _request.make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol,
                                engine=engine, on_failure=on_failure, state=state)
    sonine, rtol, cumulants = req.sonine, req.rtol, req.cumulants_value
    if sonine != 1 or _cumulant_order(cumulants):
        from . import sonine as _sonine

        return _sonine.shear_viscosity_sonine(mixture, sonine, thermostat, cumulants, rtol=rtol, engine=engine,
                                              on_failure=on_failure, state=state, level=1)
    scal, gam, cc, etai, stat = _run(mixture, thermostat, cumulants, _LEVEL["kinetic"], engine, on_failure, state)
    return Result(
        **_scalars(scal, ("eta_kinetic", "zeta")), eta_kinetic_species=etai, gamma=gam, c=cc, status=stat,
        thermostat=thermostat, cumulants=bool(cumulants), mixture=mixture, sonine=np.ones(stat.shape, dtype=np.int64),
    )


def homogeneous_state(mixture: Mixture, cumulants: bool | int = CUMULANTS, *, engine: str = "auto",
                      on_failure: str = "raise") -> Result:
    """Only the zeroth-order homogeneous state (35): :math:`\\gamma_i`, :math:`c_i`, :math:`\\zeta^*`.

    The same for the driven and the free-cooling case ((30) is formally
    identical in both).  Viscosity and pressure outputs are NaN; ``sonine`` and
    ``truncation_error`` are None.  ``cumulants``: a bool (as :func:`shear_viscosity`), or an
    integer K in [2, 5]: the state with :math:`a_{i,2}..a_{i,K}`
    (``granvisc.sonine.homogeneous_state_sonine``; ``c`` = :math:`2a_{i,2}`; K = 2 is ``True``).
    """
    cumulants = _request.make_request(mixture, cumulants=cumulants, engine=engine, on_failure=on_failure).cumulants_value
    if isinstance(mixture, Mixture):  # the memory it needs, before any allocation (granvisc.cost)
        _cost.check_viscosity(mixture.s, mixture.size, cumulants=cumulants, what="mixture")
    if _cumulant_order(cumulants):
        from . import sonine as _sonine

        K = _sonine._order_of(cumulants)
        if K > 2:
            return _sonine.homogeneous_result(mixture, K, engine=engine, on_failure=on_failure)
        cumulants = True
    scal, gam, cc, etai, stat = _run(mixture, "driven", cumulants, _LEVEL["homogeneous"], engine, on_failure)
    return Result(
        **_scalars(scal, ("zeta",)), eta_kinetic_species=np.full(gam.shape, np.nan), gamma=gam, c=cc, status=stat,
        thermostat="driven", cumulants=bool(cumulants), mixture=mixture,
    )
