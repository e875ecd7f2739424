"""One species: the general pair results specialised, in the reduced units (60)-(61).

For one species every pair term is evaluated at :math:`b_j=b_i`,
:math:`\\mu_{ji}=1/2`, :math:`c_j=c_i`, and the sums collapse.  The result is the
closed form the library uses for s = 1 (and the tests compare with the printed
(55)-(59)).  Reduced units: :math:`\\nu = \\sqrt\\pi n\\sigma^2v_0` with
:math:`v_0=\\sqrt{4T/m}` (the binary definition (33) with two identical species),
:math:`n\\sigma^3 = 6\\phi/\\pi`.  In d dimensions (argument ``d``, default 3)
:math:`\\nu = \\sqrt\\pi n\\sigma^{d-1}v_0` and :math:`n\\sigma^d = \\phi/v_d`
(:func:`derivations.dimension.ball_volume`; :math:`4\\phi/\\pi` for disks).  The thermostat enters as
:math:`\\xi^{(0)} = \\kappa\\zeta^{(0)}` (:math:`\\kappa=1` driven, 0 free cooling).
"""

from functools import lru_cache

import sympy as sp

from . import dimension as Dm
from . import homogeneous as H
from . import viscosity as V
from .symbols import alpha, b1, b2, c1, c2, mu

phi, chi, kappa, c = sp.symbols("phi chi kappa c", real=True)
_b = sp.symbols("b", positive=True)


def _same_species(expr_coeffs):
    """Collapse (value, d/dc_i, d/dc_j) of a pair term to one species: value + (d_i + d_j) c."""
    v, di, dj = expr_coeffs
    sub = {b1: _b, b2: _b, mu: sp.Rational(1, 2)}
    return sp.sympify(v).xreplace(sub) + (sp.sympify(di) + sp.sympify(dj)).xreplace(sub) * c


# T = 1, m = 1: b = m/(2T) = 1/2, v0 = 2 (the results are dimensionless; the test
# suite re-derives them with a free b to show they do not depend on this choice)
_UNITS = {_b: sp.Rational(1, 2)}
_V0 = 2
_NSIGMA3 = 6 * phi / sp.pi  # n sigma^3


def _nsigma_d(d):
    """:math:`n\\sigma^d = \\phi/v_d` (6φ/π in 3-d, 4φ/π in 2-d)."""
    out = phi / Dm.ball_volume(d)
    assert d != 3 or out == _NSIGMA3
    return out


@lru_cache(maxsize=None)
def cumulant(d=3):
    """c(alpha) from the cumulant equation (the derivation of (56)); d dimensions."""
    eq = _same_species(H.cumulant_equation_pair(d))
    return sp.factor(sp.solve(sp.expand(eq), c)[0].xreplace(_UNITS))


@lru_cache(maxsize=None)
def reduced_cooling_rate(d=3):
    """:math:`\\zeta^*=\\zeta/\\nu` (reduced (55)), as a function of alpha, chi, c; d dimensions."""
    z = chi * _same_species(H.cooling_rate_pair(d))  # per n sigma^(d-1)
    return sp.factor((z / (sp.sqrt(sp.pi) * _V0)).xreplace(_UNITS))


@lru_cache(maxsize=None)
def reduced_viscosity(d=3):
    """(eta*, eta_k*, eta_c*, p*) of one species; functions of alpha, phi, chi, kappa, c; d dimensions.

    :math:`\\eta^k = nT(1-T\\tilde\\Lambda)/(\\tau-\\frac12(1+\\kappa)\\zeta)` from (46) with s = 1,
    :math:`\\eta^c` from the pair sum of (22), :math:`p` from (36).
    """
    nsd = _nsigma_d(d)  # n sigma^d
    zeta_nu = reduced_cooling_rate(d)  # zeta / nu
    tau_nu = chi * (
        _same_species(V.tau_first_slot_pair(d)) + _same_species(V.tau_second_slot_pair(d))
    ).xreplace(_UNITS) / (sp.sqrt(sp.pi) * _V0)
    lam_T = chi * nsd * _same_species(V.lambda_pair(d)).xreplace(_UNITS)  # T * Lambda
    eta_k = (1 - lam_T) / (tau_nu - (1 + kappa) * zeta_nu / 2)  # nu eta_k / (n T)
    ec = V.collisional_viscosity_pair(d)
    k_eta = (_same_species(ec["eta_i"]) + _same_species(ec["eta_j"])).xreplace(_UNITS)
    k_bulk = _same_species(ec["bulk"]).xreplace(_UNITS)
    # eta_c = chi sigma^d (1+alpha) [ n k_eta eta_k + (m/2) sigma n^2 k_bulk ]; times nu/(nT), T = m = 1
    nu_over_n = sp.sqrt(sp.pi) * _V0  # nu / (n sigma^(d-1))
    eta_c = chi * (1 + alpha) * (nsd * k_eta * eta_k + sp.Rational(1, 2) * nsd**2 * nu_over_n * k_bulk)
    p_c = _same_species(V.pressure_pair(d)).xreplace(_UNITS)
    p = 1 + sp.Rational(1, 2) * (1 + alpha) * chi * nsd * p_c  # (m mu_ji = 1/2)
    eta_k = sp.factor(eta_k)
    eta_c = sp.factor(eta_c)
    return sp.factor(eta_k + eta_c), eta_k, eta_c, sp.factor(p)


__all__ = ["cumulant", "reduced_cooling_rate", "reduced_viscosity", "phi", "chi", "kappa", "c", "alpha", "c1", "c2"]
