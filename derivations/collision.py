"""Collision integrals of the Boltzmann-Enskog operator in weak form.

For a pair of species (1, 2) and any test function :math:`\\psi(V_1)`,

.. math::
    \\int dV_1\\,\\psi(V_1)\\,J_{12}[F_1,F_2]
    = \\chi_{12}\\sigma_{12}^2 \\int dV_1dV_2\\int d\\hat\\sigma\\,
      \\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)\\,F_1(V_1)F_2(V_2)\\,
      [\\psi(V_1') - \\psi(V_1)],

with the direct collision rule (3), :math:`V_1' = V_1 - \\mu_{21}(1+\\alpha_{12})(\\hat\\sigma\\cdot g)\\hat\\sigma`
(the change of variables from restituting to direct collisions has Jacobian
:math:`\\alpha_{12}` and :math:`\\hat\\sigma\\cdot g'' = -\\hat\\sigma\\cdot g/\\alpha_{12}`;
the factor :math:`\\alpha^{-2}` of (21) cancels both).  :func:`weak_form`
returns the *core* of this integral, without :math:`\\chi_{12}\\sigma_{12}^2`
and without the densities: :math:`F_i = (b_i/\\pi)^{3/2}e^{-b_iV^2}P_i(V)`.

In d dimensions the prefactor is :math:`\\chi_{12}\\sigma_{12}^{d-1}`, the Gaussians
:math:`(b_i/\\pi)^{d/2}e^{-b_iV^2}` and the hemisphere that of
:func:`derivations.dimension.hemisphere_generating`; :func:`engine` returns the
:class:`Collisions` of one dimension, and the module-level functions are those of d = 3.
"""

import sympy as sp

from . import dimension as Dm
from . import gaussian as gs
from .angular import HemisphereIntegrator
from .symbols import alpha, mu


class Collisions:
    """Weak-form collision integrals in the :class:`derivations.gaussian.Space` of one dimension."""

    def __init__(self, space):
        self.space = sp_ = space
        self.d = space.d
        #: :math:`\\mu_{21}(1+\\alpha_{12})`, the momentum transfer factor of species 1
        self.A1 = sp_.const(mu * (1 + alpha))
        #: :math:`\\hat\\sigma\\cdot g` written as |g| u
        self.SG = sp_.ga * sp_.u
        d = self.d
        self._hemi = HemisphereIntegrator(
            sp_.R, sp_.u, [sp_.sx, sp_.sy, sp_.sV], [sp_.tx, sp_.ty, sp_.tV], sp_.gai, sp_.G,
            [sp_.XHAT, sp_.YHAT, sp_.V1], sp_.const, generating=lambda n, R: Dm.hemisphere_generating(n, R, d),
        )

    # ------------------------------------------------------------- test functions
    def dpsi_energy(self):
        """:math:`V_1'^2 - V_1^2` (per unit mass)."""
        return -2 * self.A1 * self.SG * self.space.sV + self.A1**2 * self.SG**2

    def dpsi_fourth(self):
        """:math:`V_1'^4 - V_1^4`."""
        d = self.dpsi_energy()
        V1 = self.space.V1
        return 2 * self.space.dot(V1, V1) * d + d**2

    def dpsi_xy(self):
        """:math:`V_{1x}'V_{1y}' - V_{1x}V_{1y}` (C4)."""
        s = self.space
        vx, vy = s.V1[0], s.V1[1]
        A1, SG = self.A1, self.SG
        return (vx - A1 * SG * s.sx) * (vy - A1 * SG * s.sy) - vx * vy

    # --------------------------------------------------------------------- engine
    def angular_part(self, integrand):
        """:math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,(\\text{integrand})` (u, s -> ring of velocities)."""
        return self._hemi.integrate(integrand)

    def collisional(self, integrand, P=None):
        """:math:`\\int dV_1dV_2F_1F_2\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,(\\text{integrand})`.

        ``integrand`` is a polynomial in u, the projections s and the velocities;
        ``P`` the product of the polynomial factors of the two distributions.
        Products of cumulants are dropped before the velocity integration.
        """
        ang = self.angular_part(integrand)
        if P is not None:
            ang = ang * P
        return self._integrate_split(ang)

    def _integrate_split(self, P):
        """Gaussian integral of P split into (value, d/dc_1, d/dc_2), each normalised."""
        s = self.space
        norm = s.maxwell_normalisation()
        return tuple(norm * s.integrate(part) for part in s.split_cumulants(P))

    def weak_form(self, dpsi, P=None, extra=None):
        """Core of :math:`\\int\\psi J_{12}[F_1,F_2]`: the rate :math:`(\\hat\\sigma\\cdot g)` times dpsi.

        Parameters
        ----------
        dpsi : ring element
            :math:`\\psi(V_1')-\\psi(V_1)` as a polynomial in u, s and velocities.
        P : ring element, optional
            Product of the polynomial factors of the two distributions (default 1).
        extra : ring element, optional
            Further :math:`\\hat\\sigma`-dependent factor (e.g. :math:`\\hat\\sigma_y` for (C1)).
        """
        integrand = self.SG * dpsi
        if extra is not None:
            integrand = integrand * extra
        return self.collisional(integrand, P)

    def average(self, P):
        """:math:`\\int dV_1dV_2 F_1F_2` of a polynomial without angular variables: (value, d/dc_1, d/dc_2)."""
        return self._integrate_split(P)


_ENGINES = {}


def engine(d=3):
    """The :class:`Collisions` of dimension d (one per d)."""
    if d not in _ENGINES:
        _ENGINES[d] = Collisions(gs.space(d))
    return _ENGINES[d]


def simplify(expr):
    """Canonical form of a derived result: SymPy's ``factor`` (fast, and unique for these rational forms)."""
    return sp.factor(expr)


def scaled(parts, factor):
    """Multiply each of (value, d/dc_1, d/dc_2) by ``factor`` and simplify."""
    return tuple(simplify(factor * p) for p in parts)


# ------------------------------------------------------------ the 3-d names (the original module API)
_C3 = engine(3)
A1 = _C3.A1
SG = _C3.SG
dpsi_energy = _C3.dpsi_energy
dpsi_fourth = _C3.dpsi_fourth
dpsi_xy = _C3.dpsi_xy
angular_part = _C3.angular_part
collisional = _C3.collisional
weak_form = _C3.weak_form
average = _C3.average
