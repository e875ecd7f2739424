"""First order in the shear rate: the collision integrals of (46) and the pressure tensor.

With the leading Sonine approximation (45),
:math:`f_i^{(1)} = -a\\,\\frac{m_i\\eta^k_i}{n_iT_i^2}\\,f_{i,M}V_xV_y`, the kinetic
viscosities solve the linear system (46), whose entries are

* :math:`\\tau_{ii} = \\frac{1}{n_iT_i^2}\\int m_iV_xV_y\\,L_i(h_i)` (47) and
  :math:`\\tau_{ij} = \\frac{1}{n_iT_i^2}\\int m_iV_xV_y\\,M_i(h_j)` (48), with
  :math:`h_i = f_{i,M}\\,m_iV_xV_y`, :math:`L_ih = -(J_{ii}[f_i^{(0)},h]+\\sum_jJ_{ij}[h,f_j^{(0)}])`
  and :math:`M_ih_j = -J_{ij}[f_i^{(0)},h_j]` (B4)-(B5);
* :math:`\\tilde\\Lambda_{ij}` (49), the first-order (shift) part of the Enskog
  operator (B2), in the form (C2) reached by the change to restituting variables.

The pair *cores* returned here are per unit :math:`n_j\\sigma_{ij}^2\\chi_{ij}`
(collision frequencies) or :math:`n_j\\sigma_{ij}^3\\chi_{ij}` (:math:`T_i\\tilde\\Lambda_{ij}`).

Collisional transfer.  To first order in :math:`a`, (22) has two sources: the
first-order distributions :math:`f_i^{(1)}` inside the unshifted product, and the
shift :math:`f_i(V_1+a\\sigma_{ij}\\hat\\sigma_y\\hat x)\\approx f_i+a\\sigma_{ij}\\hat\\sigma_y\\partial_{V_{1x}}f_i`
of the zeroth-order product.  :func:`collisional_viscosity_pair` derives both;
summed over pairs they give (50), and at zeroth order the trace of (22) gives the
pressure (36).

Dimension.  Every function takes ``d`` (default 3): the integrals are those of
:func:`derivations.collision.engine` (d Cartesian components, d-dimensional hemisphere
and Gaussians); the cores are per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}` (collision
frequencies) or :math:`\\sigma_{ij}^d` (collisional transfer, :math:`\\sigma_{ij}^{d+1}` for
the bulk term), and the pressure is 1/d of the trace.
"""

from functools import lru_cache

import sympy as sp

from . import collision as C
from .symbols import b1, b2, c1, c2, mu


@lru_cache(maxsize=None)
def tau_first_slot_pair(d=3):
    """:math:`-\\frac{1}{n_iT_i^2}\\int m_iV_xV_y J_{ij}[h_i, f_j^{(0)}]` per :math:`n_j\\sigma_{ij}^2\\chi_{ij}`.

    The part of :math:`\\tau_{ii}` from collisions with species *j* (for *j* = *i*
    half of the self-collision term).  (value, d/dc_i, d/dc_j).
    """
    E = C.engine(d)
    s = E.space
    P = s.V1[0] * s.V1[1] * s.sonine(c2, b2, s.V2)
    core = E.weak_form(E.dpsi_xy(), P)
    return C.scaled(core, -4 * b1**2)  # m_i^2/T_i^2 = 4 b_i^2


@lru_cache(maxsize=None)
def tau_second_slot_pair(d=3):
    """:math:`-\\frac{1}{n_iT_i^2}\\int m_iV_xV_y J_{ij}[f_i^{(0)}, h_j]` per :math:`n_j\\sigma_{ij}^2\\chi_{ij}`.

    This is :math:`\\tau_{ij}` (48) for *j* != *i*, and the other half of the
    self-collision part of :math:`\\tau_{ii}` for *j* = *i*.  (value, d/dc_i, d/dc_j).
    """
    E = C.engine(d)
    s = E.space
    P = s.sonine(c1, b1, s.V1) * s.V2[0] * s.V2[1]
    core = E.weak_form(E.dpsi_xy(), P)
    return C.scaled(core, -4 * b1**2 * mu / (1 - mu))  # m_i m_j/T_i^2 = 4 b_i^2 m_j/m_i


@lru_cache(maxsize=None)
def lambda_pair(d=3):
    """:math:`T_i\\tilde\\Lambda_{ij}` per :math:`n_j\\sigma_{ij}^3\\chi_{ij}`, from (C2).

    :math:`\\tilde\\Lambda_{ij} = -\\frac{m_i}{n_iT_i^2}\\chi_{ij}\\sigma_{ij}^3\\int dV_1dV_2\\int d\\hat\\sigma\\,
    \\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)\\hat\\sigma_y f_i\\,\\partial_{V_{2x}}f_j\\,(V_{1x}'V_{1y}'-V_{1x}V_{1y})`;
    the cumulants are kept and drop out by themselves.  (value, d/dc_i, d/dc_j).
    """
    E = C.engine(d)
    s = E.space
    P = s.sonine(c1, b1, s.V1) * s.sonine_gradient_x(c2, b2, s.V2)
    core = E.weak_form(E.dpsi_xy(), P, extra=s.sy)
    return C.scaled(core, -2 * b1)  # T_i m_i / T_i^2 = 2 b_i


@lru_cache(maxsize=None)
def contact_average_pair(d=3):
    """:math:`A_{ij}/(n_in_j) = \\int\\Phi_i\\Phi_j\\,g` (C9), linearised in the cumulants. (value, d/dc_i, d/dc_j)."""
    E = C.engine(d)
    return C.scaled(E.average(E.space.ga * E.space.sonine_pair()), 1)


@lru_cache(maxsize=None)
def pressure_pair(d=3):
    """Collisional pressure of the pair per unit :math:`m_i\\mu_{ji}(1+\\alpha_{ij})\\chi_{ij}\\sigma_{ij}^dn_in_j`.

    1/d of the trace of (22) at zeroth order (one third in 3-d):
    :math:`\\frac1{2d}\\int\\!\\!\\int\\Phi_i\\Phi_j\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)^2`.
    """
    E = C.engine(d)
    return C.scaled(E.collisional(E.SG**2, E.space.sonine_pair()), sp.Rational(1, 2 * d))


@lru_cache(maxsize=None)
def collisional_viscosity_pair(d=3):
    """Pair term of :math:`\\eta^c` from (22) to first order in the shear rate.

    .. math::
        \\eta^c = \\sum_{ij}\\frac{m_i\\mu_{ji}}{2}\\chi_{ij}\\sigma_{ij}^3(1+\\alpha_{ij})
        \\Big[\\frac{m_i}{T_i^2}n_jK^{(1)}_{ij}\\eta^k_i + \\frac{m_j}{T_j^2}n_iK^{(2)}_{ij}\\eta^k_j
        - \\sigma_{ij}n_in_jK^{(3)}_{ij}\\Big],

    :math:`K^{(1)} = \\int\\Theta(\\hat\\sigma\\cdot g)^2\\hat\\sigma_x\\hat\\sigma_y\\,\\Phi_{i,M}V_{1x}V_{1y}\\Phi_j`,
    :math:`K^{(2)}` the same with the :math:`V_xV_y` on species *j*, and
    :math:`K^{(3)} = \\int\\Theta(\\hat\\sigma\\cdot g)^2\\hat\\sigma_x\\hat\\sigma_y^2\\,\\partial_{V_{1x}}\\Phi_i\\Phi_j`.

    Returns
    -------
    dict
        ``"eta_i"``: coefficient of :math:`\\eta^k_i` per :math:`\\chi\\sigma^3(1+\\alpha)n_j`;
        ``"eta_j"``: coefficient of :math:`\\eta^k_j` per :math:`\\chi\\sigma^3(1+\\alpha)n_i`;
        ``"bulk"``: the rest per :math:`m_i\\mu_{ji}\\chi\\sigma^4(1+\\alpha)n_in_j`;
        each a tuple (value, d/dc_i, d/dc_j).
    """
    E = C.engine(d)
    s = E.space
    V1, V2 = s.V1, s.V2
    w = E.SG**2 * s.sx * s.sy
    k1 = E.collisional(w, V1[0] * V1[1] * s.sonine(c2, b2, V2))
    k2 = E.collisional(w, s.sonine(c1, b1, V1) * V2[0] * V2[1])
    k3 = E.collisional(w * s.sy, s.sonine_gradient_x(c1, b1, V1) * s.sonine(c2, b2, V2))
    return {
        # (m_i mu_ji / 2) (m_i / T_i^2) = 2 b_i^2 mu_ji
        "eta_i": C.scaled(k1, 2 * b1**2 * mu),
        # (m_i mu_ji / 2) (m_j / T_j^2) = (m_j mu_ij / 2) (m_j/T_j^2) = 2 b_j^2 mu_ij
        "eta_j": C.scaled(k2, 2 * b2**2 * (1 - mu)),
        "bulk": C.scaled(k3, sp.Rational(-1, 2)),
    }
