"""Building blocks of the collision integrals in d dimensions (closed forms with Gamma functions).

Every function takes the dimension ``d`` as an integer or as a SymPy symbol; with an
integer the Gamma functions of half-integers evaluate to rationals times powers of
:math:`\\sqrt\\pi`.  These are the only places where the dimension enters the
first-Sonine engine (:mod:`derivations.gaussian`, :mod:`derivations.angular`,
:mod:`derivations.collision`); d = 3 reproduces the 3-d forms exactly
(``tests/derivations/test_derivations_in_d_dimensions.py``).

Geometry.  Hard spheres (d = 3) or disks (d = 2) of diameter :math:`\\sigma`:
volume (area) :math:`v_d\\sigma^d` with :func:`ball_volume` :math:`v_d = \\pi^{d/2}/(2^d\\Gamma(d/2+1))`
(:math:`v_2=\\pi/4`, :math:`v_3=\\pi/6`); the collision frequencies carry
:math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}` and the collisional transfer :math:`\\sigma_{ij}^d`.

Hemisphere.  With polar axis :math:`\\hat g`, :math:`\\hat\\sigma = u\\hat g + \\sqrt{1-u^2}\\,\\omega`,
:math:`\\omega\\in S^{d-2}` (for d = 2 the two points :math:`\\pm1`), and
:math:`d\\hat\\sigma = (1-u^2)^{(d-3)/2}du\\,d\\omega`.  The generating integral
(:func:`hemisphere_generating`, the d-dimensional :func:`derivations.angular.generating_integral`)

.. math::
    H_{n,R}(k) = \\int d\\hat\\sigma\\,\\Theta(u)\\,u^n(\\hat\\sigma\\cdot k)^R
    = \\sum_{q\\ \\mathrm{even}}\\binom Rq k_\\parallel^{R-q}k_\\perp^{q}\\,
      \\int_0^1du\\,u^{n+R-q}(1-u^2)^{(q+d-3)/2}\\int_{S^{d-2}}d\\omega\\,(\\omega\\cdot e)^q

with :math:`\\int_0^1u^a(1-u^2)^bdu = \\Gamma(\\frac{a+1}2)\\Gamma(b+1)/[2\\Gamma(\\frac{a+1}2+b+1)]` and
:math:`\\int_{S^{d-2}}(\\omega\\cdot e)^qd\\omega = \\Omega_{d-1}\\Gamma(\\frac{q+1}2)\\Gamma(\\frac{d-1}2)/[\\sqrt\\pi\\,\\Gamma(\\frac{q+d-1}2)]
= 2\\pi^{(d-2)/2}\\Gamma(\\frac{q+1}2)/\\Gamma(\\frac{q+d-1}2)` (:math:`\\Omega_d` = :func:`solid_angle`), so that

.. math::
    H_{n,R} = \\pi^{(d-2)/2}\\sum_{q\\ \\mathrm{even}}\\binom Rq k_\\parallel^{R-q}(k_\\perp^2)^{q/2}
      \\frac{\\Gamma(\\frac{n+R-q+1}2)\\Gamma(\\frac{q+1}2)}{\\Gamma(\\frac{n+R+d}2)},\\qquad
    H_{n,0} = \\pi^{(d-1)/2}\\frac{\\Gamma(\\frac{n+1}2)}{\\Gamma(\\frac{n+d}2)}

(d = 3: :math:`2\\pi/(n+1)`; d = 2: :math:`\\int_{-\\pi/2}^{\\pi/2}\\cos^n t\\,dt`).

Gaussian moments.  :math:`\\int y^{2k}e^{-y^2/B}dy = \\Gamma(k+\\frac12)B^{k+1/2}` per Cartesian
component (:func:`gaussian_moment_1d`), the solid-angle integral of a monomial in the
components of a unit vector of :math:`\\mathbb R^d` (:func:`sphere_monomial`), and the radial
moment :math:`\\int_0^\\infty g^qe^{-\\lambda g^2}dg = \\Gamma(\\frac{q+1}2)/(2\\lambda^{(q+1)/2})`
(:func:`gaussian_radial`).

Sonine polynomial.  The first-Sonine factor of (43) in d dimensions is
:math:`1+\\frac c2L^{(d/2-1)}_2(bV^2) = 1+\\frac c4[b^2V^4-(d+2)bV^2+\\frac{d(d+2)}4]`
(:func:`sonine_coefficients`), with :math:`\\langle V^4\\rangle = \\frac{d(d+2)}{4b^2}(1+\\frac c2)`
(so c = 2 a_2 of van Noije-Ernst).

Shear projection (for scalar-invariant routes, :mod:`derivations.sonine`):
:func:`traceless_norm` :math:`N_d = \\Delta_{abab} = (d-1)(d+2)/2`.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

#: the two invariants of the vector k of the generating integral (the same symbols as derivations.angular)
KPAR, KPERP2 = sp.symbols("k_par k_perp2", real=True)


def _d(d):
    return sp.Integer(d) if isinstance(d, int) else sp.sympify(d)


def solid_angle(d):
    """Surface area of the unit sphere :math:`S^{d-1}`: :math:`\\Omega_d = 2\\pi^{d/2}/\\Gamma(d/2)` (2π for d = 2, 4π for d = 3)."""
    d = _d(d)
    return 2 * sp.pi ** (d / 2) / sp.gamma(d / 2)


def ball_volume(d):
    """:math:`v_d = \\pi^{d/2}/(2^d\\Gamma(d/2+1))`: volume (area) of a sphere (disk) of unit diameter; φ = Σ n_i v_d σ_i^d."""
    d = _d(d)
    return sp.pi ** (d / 2) / (2**d * sp.gamma(d / 2 + 1))


def traceless_norm(d):
    """:math:`N_d = \\Delta_{abab} = (d-1)(d+2)/2`, the trace of the projector on symmetric traceless tensors (5 in 3-d)."""
    d = _d(d)
    return (d - 1) * (d + 2) / 2


def hemisphere_scalar_moment(n, d):
    """:math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot\\hat g)(\\hat\\sigma\\cdot\\hat g)^n = \\pi^{(d-1)/2}\\Gamma(\\frac{n+1}2)/\\Gamma(\\frac{n+d}2)`."""
    d = _d(d)
    return sp.pi ** ((d - 1) / 2) * sp.gamma(sp.Rational(n + 1, 2)) / sp.gamma((n + d) / 2)


def sphere_subsphere_moment(q, d):
    """:math:`\\int_{S^{d-2}}d\\omega\\,(\\omega\\cdot e)^q` for a unit vector e orthogonal to the polar axis.

    :math:`2\\pi^{(d-2)/2}\\Gamma(\\frac{q+1}2)/\\Gamma(\\frac{q+d-1}2)` for even q, 0 for odd q
    (d = 2: the two points ±1 of :math:`S^0`, value 2).
    """
    if q % 2:
        return sp.S.Zero
    d = _d(d)
    return 2 * sp.pi ** ((d - 2) / 2) * sp.gamma(sp.Rational(q + 1, 2)) / sp.gamma((q + d - 1) / 2)


def polar_moment(a, b):
    """:math:`\\int_0^1u^a(1-u^2)^b\\,du = \\Gamma(\\frac{a+1}2)\\Gamma(b+1)/[2\\Gamma(\\frac{a+1}2+b+1)]` (b may be symbolic)."""
    a1 = sp.Rational(a + 1, 2)
    b = sp.sympify(b)
    return sp.gamma(a1) * sp.gamma(b + 1) / (2 * sp.gamma(a1 + b + 1))


@lru_cache(maxsize=None)
def hemisphere_generating(n, R, d):
    """:math:`H_{n,R}(k)` in d dimensions as a polynomial in ``KPAR`` and ``KPERP2`` (see the module docstring).

    Parameters
    ----------
    n, R : int
        Powers of :math:`u=\\hat\\sigma\\cdot\\hat g` and of :math:`\\hat\\sigma\\cdot k`.
    d : int or sympy.Symbol
        Dimension (d >= 2).

    Returns
    -------
    sympy.Expr
        Expanded polynomial in :data:`KPAR`, :data:`KPERP2` (coefficients: rationals times
        powers of π for integer d, Gamma functions of d otherwise).
    """
    d = _d(d)
    total = sp.S.Zero
    for q in range(0, R + 1, 2):
        total += (
            sp.binomial(R, q)
            * KPAR ** (R - q)
            * KPERP2 ** (q // 2)
            * polar_moment(n + R - q, (q + d - 3) / 2)
            * sphere_subsphere_moment(q, d)
        )
    return sp.expand(sp.gammasimp(total) if not d.is_Integer else total)


def sphere_monomial(ls):
    """:math:`\\int_{S^{d-1}}d\\Omega\\,\\prod_a\\hat g_a^{l_a} = 2\\prod_a\\Gamma(\\frac{l_a+1}2)/\\Gamma(\\frac{L+d}2)`, d = len(ls).

    Zero if any :math:`l_a` is odd; L = Σ l_a.
    """
    if any(l % 2 for l in ls):
        return sp.S.Zero
    d = len(ls)
    return 2 * sp.Mul(*[sp.gamma(sp.Rational(l + 1, 2)) for l in ls]) / sp.gamma(sp.Rational(sum(ls) + d, 2))


def gaussian_moment_1d(k, B):
    """:math:`\\int_{-\\infty}^\\infty y^{2k}e^{-y^2/B}dy = \\Gamma(k+\\frac12)B^{k+1/2}`."""
    return sp.gamma(sp.Rational(2 * k + 1, 2)) * sp.sympify(B) ** sp.Rational(2 * k + 1, 2)


def gaussian_radial(q, lam):
    """:math:`\\int_0^\\infty g^qe^{-\\lambda g^2}dg = \\Gamma(\\frac{q+1}2)/(2\\lambda^{(q+1)/2})` (q > -1)."""
    return sp.gamma(sp.Rational(q + 1, 2)) / (2 * sp.sympify(lam) ** sp.Rational(q + 1, 2))


def gaussian_isotropic_moment(p, b, d):
    """:math:`(b/\\pi)^{d/2}\\int d^dV\\,V^{p}e^{-bV^2} = \\Gamma(\\frac{p+d}2)/(\\Gamma(\\frac d2)b^{p/2})` (normalised Maxwellian)."""
    d = _d(d)
    return sp.gamma((p + d) / 2) / (sp.gamma(d / 2) * sp.sympify(b) ** sp.Rational(p, 2))


def sonine_coefficients(d):
    """(a_4, a_2, a_0) of the first-Sonine factor :math:`\\frac c4(a_4x^2 + a_2x + a_0)`, x = bV²: (1, -(d+2), d(d+2)/4).

    In 3-d (1, -5, 15/4), eq. (43); in general :math:`2L^{(d/2-1)}_2(x)`.
    """
    d = _d(d)
    return sp.S.One, -(d + 2), d * (d + 2) / 4


__all__ = [
    "KPAR", "KPERP2", "solid_angle", "ball_volume", "traceless_norm", "hemisphere_scalar_moment",
    "sphere_subsphere_moment", "polar_moment", "hemisphere_generating", "sphere_monomial", "gaussian_moment_1d",
    "gaussian_radial", "gaussian_isotropic_moment", "sonine_coefficients",
]
