"""Zeroth order: the homogeneous state (35) in the first Sonine approximation (43).

The seed paper cites these from Garzo & Dufty, PRE 60, 5706 (1999) without
printing them; here they are derived from their defining integrals.

Cooling rates.  Multiplying (35) by :math:`m_iV^2` and integrating,

.. math::
    \\zeta_i = -\\frac{1}{3n_iT_i}\\sum_j\\int dV\\,m_iV^2 J^{(0)}_{ij}[f_i^{(0)},f_j^{(0)}],

and every species cools at the same rate, :math:`\\zeta_1=\\dots=\\zeta_s=\\zeta^{(0)}`.

Cumulants.  Multiplying (35) by :math:`V^4` gives
:math:`-2\\zeta_i n_i\\langle V^4\\rangle_i = \\Omega_i \\equiv \\sum_j\\int dV\\,V^4J^{(0)}_{ij}`
with :math:`\\langle V^4\\rangle_i = 15(T_i/m_i)^2(1+c_i/2)` (derived below from (43)).
Linearised in the cumulants (the product :math:`\\zeta_i c_i` keeps
:math:`\\zeta_i^{(0)}c_i/2` and drops :math:`\\zeta_i^{(k)}c_kc_i`),

.. math::
    0 = \\frac{(m_i/T_i)^2}{30}\\frac{\\Omega_i}{n_i}
        + \\zeta_i^{(0)}\\big(1+\\tfrac{c_i}{2}\\big) + \\sum_k\\zeta_i^{(k)}c_k ,

which is linear in the :math:`c_k` at fixed temperature ratios.  For one species
it gives (56) and (55) exactly (checked in ``tests/derivations/test_derived_vs_printed.py``).

Every quantity is a sum over partner species *j* of a pair term; the functions
here return the pair cores, per unit :math:`n_j\\sigma_{ij}^2\\chi_{ij}`, in the
pair variables of :mod:`derivations.symbols` (1 = i, 2 = j).

Dimension.  Every function takes ``d`` (default 3).  In d dimensions the 1/3 of the
cooling rate is 1/d, :math:`\\langle V^4\\rangle_i = d(d+2)(T_i/m_i)^2(1+c_i/2)`, the 1/30 of
the cumulant equation is :math:`1/[2d(d+2)]`, and the cores are per unit
:math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`.
"""

from functools import lru_cache

from . import collision as C
from .symbols import b1, c1


@lru_cache(maxsize=None)
def cooling_rate_pair(d=3):
    """Pair term of :math:`\\zeta_i` per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`: :math:`-\\frac{m_i}{dT_i}\\int V_1^2J_{ij}`.

    Returns
    -------
    tuple of sympy.Expr
        (value at c = 0, coefficient of c_i, coefficient of c_j).
    """
    E = C.engine(d)
    core = E.weak_form(E.dpsi_energy(), E.space.sonine_pair())
    return C.scaled(core, -2 * b1 / d)  # m_i/(d T_i) = 2 b_i / d


@lru_cache(maxsize=None)
def fourth_moment_pair(d=3):
    """Pair term of :math:`\\Omega_i/n_i` per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`: (value, d/dc_i, d/dc_j)."""
    E = C.engine(d)
    return C.scaled(E.weak_form(E.dpsi_fourth(), E.space.sonine_pair()), 1)


@lru_cache(maxsize=None)
def fourth_moment_of_sonine(d=3):
    """:math:`\\langle V^4\\rangle` of the first-Sonine distribution (43), derived: :math:`\\frac{d(d+2)}{4b^2}(1+c/2)`."""
    E = C.engine(d)
    s = E.space
    P = s.dot(s.V1, s.V1) ** 2 * s.sonine(c1, b1, s.V1)
    v, d1, _ = E.average(P)
    return C.simplify(v + c1 * d1)


@lru_cache(maxsize=None)
def cumulant_equation_pair(d=3):
    """Pair term of the cumulant equation of species i (see module docstring).

    :math:`\\frac{(2b_i)^2}{2d(d+2)}W_{ij} + Z_{ij}^{(0)}(1+c_i/2) + Z_{ij}^{(i)}c_i + Z_{ij}^{(j)}c_j`
    (3-d: 1/30), linearised; returns (value at c = 0, coefficient of c_i, coefficient of c_j).
    The equation is :math:`\\sum_j n_j\\sigma_{ij}^{d-1}\\chi_{ij}\\,[\\dots] = 0`.
    """
    z0, zi, zj = cooling_rate_pair(d)
    w0, wi, wj = fourth_moment_pair(d)
    k = (2 * b1) ** 2 / (2 * d * (d + 2))
    return (
        C.simplify(k * w0 + z0),
        C.simplify(k * wi + z0 / 2 + zi),
        C.simplify(k * wj + zj),
    )
