"""Shear viscosity and the homogeneous state: the public calculation functions.

The theory (seed paper, Secs. III-IV): the zeroth-order homogeneous state (35)
fixes the temperature ratios :math:`\\gamma_i = T_i/T`, the cumulants
:math:`c_i` (43) and the cooling rate :math:`\\zeta^{(0)}`; the kinetic
viscosities solve the s x s system (46) with the collision integrals (47)-(49);
the collisional transfer is (50) and the pressure (36).  All collision
integrals are generated from the SymPy derivations (``granvisc/_generated``);
this module only validates, dispatches and packages.

Every function parses its arguments into one :class:`granvisc.request.Request`; ``sonine=1`` with
a bool ``cumulants`` runs the first-Sonine kernel (:mod:`granvisc._first_sonine`), unchanged, and
beyond the first Sonine approximation (``sonine=N`` or ``"auto"``, ``cumulants=K``) the
calculation is ``granvisc.sonine``'s.  Layers (imports one way): request -> state
(:mod:`granvisc._first_sonine`, :mod:`granvisc._sonine_state`) -> engine (:mod:`granvisc.sonine`,
:mod:`granvisc._sonine_kernel`) -> this module.
"""

from __future__ import annotations

from . import cost as _cost
from . import defaults as _defaults
from . import request as _request
from . import sonine as _sonine
from ._first_sonine import LEVEL as _LEVEL
from ._first_sonine import kernel_result
from .defaults import CUMULANTS, SONINE, THERMOSTAT
from .mixture import Mixture
from .result import Result

__all__ = ["shear_viscosity", "homogeneous_state", "kinetic_viscosity", "Result", "THERMOSTATS", "SONINE_RTOL",
           "check_sonine"]

#: thermostat name -> kappa = xi^(0)/zeta^(0) in (46) (granvisc.request's, the one place)
THERMOSTATS = _request.THERMOSTATS

#: default relative tolerance of ``sonine="auto"`` (set in granvisc.defaults; re-exported here)
SONINE_RTOL = _defaults.SONINE_RTOL


def check_sonine(sonine, rtol=SONINE_RTOL):
    """Validate the Sonine order and the tolerance of ``sonine="auto"``; returns ``(sonine, rtol)``.

    The parser is :func:`granvisc.request.parse_sonine` (kept under this name for its callers).
    """
    return _request.parse_sonine(sonine, rtol)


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
        :math:`\\eta^k_i`); ``"auto"``: at every point the smallest N >= 3 whose result changes
        from N - 1, and changed from N - 2 to N - 1, by at most ``rtol`` (relative; one small change
        can be an accident of the first two orders), else the N = NMAX value with the soft status
        bit :data:`granvisc.status.SONINE_UNCONVERGED`; ``truncation_error`` is then the larger of
        the two changes.  Anything else (other strings, bools,
        floats, integers outside [1, 6]) is a ``ValueError``.
    rtol : float
        Relative tolerance of ``sonine="auto"``, in (0, 1); default
        ``granvisc.viscosity.SONINE_RTOL`` = 1e-4.
    engine : {"auto", "python", "numba"}
        ``"auto"``: by cost, points x s^3 (plain Python below 64 binary points, or one
        point of 8 species; Numba-compiled above).  Both engines run the same algorithm
        and give the same status and, to rounding, the same numbers (the first-Sonine
        kernel, :mod:`granvisc._kernel`, and the order-N solve, :mod:`granvisc._sonine_kernel`:
        each one source, run as imported or compiled).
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
    (5, True)
    """
    req = _request.make_request(mixture, thermostat=thermostat, cumulants=cumulants, sonine=sonine, rtol=rtol,
                                engine=engine, on_failure=on_failure, state=state)
    return _calculate(req, _LEVEL["full"])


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
    return _calculate(req, _LEVEL["kinetic"])


def homogeneous_state(mixture: Mixture, cumulants: bool | int = CUMULANTS, *, engine: str = "auto",
                      on_failure: str = "raise") -> Result:
    """Only the zeroth-order homogeneous state (35): :math:`\\gamma_i`, :math:`c_i`, :math:`\\zeta^*`.

    The same for the driven and the free-cooling case ((30) is formally
    identical in both).  Viscosity and pressure outputs are NaN; ``sonine`` and
    ``truncation_error`` are None.  ``cumulants``: a bool (as :func:`shear_viscosity`), or an
    integer K in [2, 5]: the state with :math:`a_{i,2}..a_{i,K}`
    (``granvisc.sonine.homogeneous_state_sonine``; ``c`` = :math:`2a_{i,2}`; K = 2 is ``True``).
    """
    req = _request.make_request(mixture, cumulants=cumulants, engine=engine, on_failure=on_failure)
    _check_memory(req)
    if req.cumulants > 2:
        return _sonine.homogeneous_result(req)
    return kernel_result(mixture, "driven", req.cumulants == 2, _LEVEL["homogeneous"], req.engine, req.on_failure)


def _calculate(req: _request.Request, level: int) -> Result:
    """The viscosity of a parsed request: the first-Sonine kernel (N = 1 with K = 0 or 2 and no SonineState)
    or the Sonine-order solve (:func:`granvisc.sonine.solve_request`)."""
    _check_memory(req)
    if req.first_sonine_kernel and not isinstance(req.state, _sonine.SonineState):
        return kernel_result(req.mixture, req.thermostat, req.cumulants == 2, level, req.engine, req.on_failure,
                             req.state)
    return _sonine.solve_request(req, level)


def _check_memory(req: _request.Request) -> None:
    """The memory the request needs, from its shape, before anything is allocated (:mod:`granvisc.cost`):
    a ValueError naming the mixture beyond the memory available (``req.mixture`` is a Mixture: make_request)."""
    mix = req.mixture
    _cost.check_viscosity(mix.s, mix.size, sonine=req.sonine, cumulants=req.cumulants_value, what="mixture")
