"""Two-temperature Gaussian velocity integrals (the change of variables (C12)-(C13)).

All velocity integrals of the first Sonine approximation have the form

.. math::
    \\int dV_1\\,dV_2\\; e^{-b_1V_1^2-b_2V_2^2}\\; P(V_1, V_2, |g|),

with :math:`P` a polynomial in the velocity components and in :math:`|g|^{\\pm1}`
(odd powers of :math:`|g|` come from the collision rate and the hemisphere
integrals).  With :math:`g = V_1-V_2` and :math:`y = b_1V_1+b_2V_2` (C12),

.. math::
    V_1 = (y + b_2 g)/B,\\quad V_2 = (y - b_1 g)/B,\\quad B = b_1+b_2,\\qquad
    b_1V_1^2 + b_2V_2^2 = y^2/B + \\lambda g^2,\\quad \\lambda = b_1b_2/B,

and :math:`dV_1dV_2 = B^{-3}\\,dy\\,dg`.  The :math:`y` integral is a product of
one-dimensional Gaussian moments, :math:`\\int y^{2k}e^{-y^2/B}dy = \\Gamma(k+\\tfrac12)B^{k+1/2}`;
the :math:`g` integral splits into the solid-angle average of the monomial in
:math:`\\hat g` components, :math:`\\int d\\Omega\\,\\hat g_x^{a}\\hat g_y^{b}\\hat g_z^{c}
= 2\\Gamma(\\frac{a+1}2)\\Gamma(\\frac{b+1}2)\\Gamma(\\frac{c+1}2)/\\Gamma(\\frac{a+b+c+3}2)`,
and a radial moment :math:`\\int_0^\\infty g^{q}e^{-\\lambda g^2}dg = \\Gamma(\\frac{q+1}2)/(2\\lambda^{(q+1)/2})`.
Both one-dimensional formulas are checked against SymPy's own integration in
the tests (``tests/derivations/test_derivation_engine.py``).

The polynomials live in a sparse SymPy ring (:data:`R`) whose coefficients are
polynomials in the pair's parameters; that keeps the expansions fast.

Dimension.  Everything above holds in d dimensions with d Cartesian components, the
Jacobian :math:`B^{-d}`, the solid-angle integral
:math:`2\\prod_a\\Gamma(\\frac{l_a+1}2)/\\Gamma(\\frac{L+d}2)` over :math:`S^{d-1}`
(:func:`derivations.dimension.sphere_monomial`), the radial weight :math:`g^{d-1}` and the
normalisation :math:`(b_1b_2/\\pi^2)^{d/2}`.  :func:`space` builds the ring and the vectors
for one dimension; the module-level names (:data:`R`, :data:`V1`, :func:`integrate`, ...) are
those of d = 3.
"""

from functools import lru_cache

import sympy as sp
from sympy.polys.rings import ring

from . import dimension as Dm
from .symbols import alpha, b1, b2, c1, c2, mu

Bi = sp.symbols("B_inv", positive=True)  # 1/(b_1 + b_2)
PI = sp.symbols("pi_", positive=True)  # stands for pi inside the ring
PARAMS = (b1, b2, Bi, mu, alpha, c1, c2, PI)
DOMAIN = sp.QQ[PARAMS]


@lru_cache(maxsize=None)
def _half_gamma_ratio(k):
    """:math:`\\Gamma(k+\\tfrac12)/\\sqrt\\pi` (a rational number)."""
    return sp.nsimplify(sp.gamma(sp.Rational(2 * k + 1, 2)) / sp.sqrt(sp.pi))


def _pi_power(d):
    """Power of pi in the y-moments times the solid-angle integral: d/2 + floor(d/2) (5/2 in 3-d, 2 in 2-d)."""
    return sp.Rational(d, 2) + d // 2


@lru_cache(maxsize=None)
def _monomial_factor(ky, lg):
    """y-moments times solid-angle integral of a monomial, divided by pi^(d/2 + floor(d/2)): a rational.

    d = len(lg).  :math:`\\prod_a\\Gamma(k_a+\\tfrac12)` (y, each :math:`\\sqrt\\pi` times a rational) times
    :math:`2\\prod_a\\Gamma(\\frac{l_a+1}2)/\\Gamma(\\frac{L+d}2)` (angles,
    :func:`derivations.dimension.sphere_monomial`; :math:`\\pi^{\\lfloor d/2\\rfloor}` times a rational).
    """
    d = len(lg)
    if d == 3:  # the 3-d form as first written (identical value, kept for the record of the derivation)
        fy = sp.Mul(*[_half_gamma_ratio(k // 2) for k in ky])
        num = sp.Mul(*[_half_gamma_ratio(l // 2) for l in lg])
        den = _half_gamma_ratio((sum(lg) + 2) // 2)  # Gamma((L+3)/2)/sqrt(pi), L even
        return sp.Rational(fy * 2 * num / den)
    fy = sp.Mul(*[_half_gamma_ratio(k // 2) for k in ky])
    ang = Dm.sphere_monomial(lg) / sp.pi ** (d // 2)
    return sp.Rational(sp.nsimplify(fy * ang))


def split_linear_in_cumulants(P, R, domain, ic):
    """(P_0, P_1, P_2) with P = P_0 + c_1P_1 + c_2P_2 for a polynomial P of the ring ``R``.

    The cumulants c_1, c_2 are generators of the coefficient ``domain`` at the indices ``ic``;
    terms of degree >= 2 in them are dropped (first Sonine, linearised).  Shared by the
    component engine (:class:`Space`) and the symbolic-d route (:mod:`derivations.symbolic_d`).
    """
    parts = [R.zero, R.zero, R.zero]
    for monom, coeff in P.terms():
        acc = [domain.zero] * 3
        for cm, cc in coeff.terms():
            k1, k2 = cm[ic[0]], cm[ic[1]]
            if k1 + k2 > 1:
                continue
            k = 1 if k1 else (2 if k2 else 0)
            cm = list(cm)
            cm[ic[0]] = cm[ic[1]] = 0
            acc[k] += domain({tuple(cm): cc})
        for k in range(3):
            if acc[k]:
                parts[k] += R({monom: acc[k]})
    return tuple(parts)


class Space:
    """The ring, the velocity vectors and the Gaussian integral of one dimension d.

    Ring generators: the d components of y and of g, ``ga`` = |g|, ``gai`` = 1/|g|,
    ``u`` = σ̂·ĝ, the projections ``sx, sy, sV`` of σ̂ on x̂, ŷ and V_1 and their formal
    parameters ``tx, ty, tV`` (:class:`derivations.angular.HemisphereIntegrator`).
    """

    def __init__(self, d):
        self.d = d
        comps = "".join(f"y{k + 1} " for k in range(d)) + "".join(f"g{k + 1} " for k in range(d))
        gens = ring(comps + "ga gai u sx sy sV tx ty tV", DOMAIN)
        self.R = gens[0]
        self.Y = tuple(gens[1 : d + 1])
        self.G = tuple(gens[d + 1 : 2 * d + 1])
        (self.ga, self.gai, self.u, self.sx, self.sy, self.sV, self.tx, self.ty, self.tV) = gens[2 * d + 1 :]
        R = self.R
        self.XHAT = (R.one,) + (R.zero,) * (d - 1)
        self.YHAT = (R.zero, R.one) + (R.zero,) * (d - 2)
        self.V1 = tuple((yy + DOMAIN.convert(b2) * gg) * DOMAIN.convert(Bi) for yy, gg in zip(self.Y, self.G))
        self.V2 = tuple((yy - DOMAIN.convert(b1) * gg) * DOMAIN.convert(Bi) for yy, gg in zip(self.Y, self.G))
        self.sonine_coefficients = Dm.sonine_coefficients(d)

    def dot(self, a, b):
        return sum((x * y for x, y in zip(a, b)), self.R.zero)

    def const(self, expr):
        """A ring constant from a SymPy expression in the parameters."""
        return self.R(DOMAIN.from_sympy(sp.sympify(expr).subs(sp.pi, PI)))

    def sonine(self, c, b, V):
        """First-Sonine factor of (43) in d dimensions: :math:`1 + \\frac{c}{4}(b^2V^4 - (d+2)bV^2 + \\frac{d(d+2)}{4})`."""
        const = self.const
        _, a2, a0 = self.sonine_coefficients
        v2 = self.dot(V, V)
        return self.R.one + const(c / 4) * (const(b**2) * v2**2 - const(-a2 * b) * v2 + const(a0))

    def sonine_pair(self):
        """Product of the two Sonine factors of (43), linearised in the cumulants.

        :math:`[1+c_1S(V_1)][1+c_2S(V_2)] \\to 1 + c_1S(V_1) + c_2S(V_2)`; the
        :math:`c_1c_2` term is dropped, as everywhere in the first Sonine approximation.
        """
        return self.sonine(c1, b1, self.V1) + self.sonine(c2, b2, self.V2) - self.R.one

    def sonine_gradient_x(self, c, b, V):
        """Polynomial part of :math:`\\partial_{V_x}\\Phi(V)` (43), with the Gaussian factored out.

        :math:`\\partial_x\\{e^{-bV^2}[1+\\tfrac c4(b^2V^4-(d+2)bV^2+\\tfrac{d(d+2)}4)]\\}
        = e^{-bV^2}\\{-2bV_x[1+\\dots] + \\tfrac c4(4b^2V^2-2(d+2)b)V_x\\}`.
        """
        const = self.const
        _, a2, _ = self.sonine_coefficients
        v2 = self.dot(V, V)
        return const(-2 * b) * V[0] * self.sonine(c, b, V) + const(c / 4) * (const(4 * b**2) * v2 - const(-2 * a2 * b)) * V[0]

    def split_cumulants(self, P):
        """Split a ring polynomial, linear in (c_1, c_2), into (P_0, P_1, P_2) with P = P_0 + c_1P_1 + c_2P_2.

        Terms of degree >= 2 in the cumulants are dropped (first Sonine, linearised).
        """
        return split_linear_in_cumulants(P, self.R, DOMAIN, (PARAMS.index(c1), PARAMS.index(c2)))

    def integrate(self, P):
        """:math:`\\int d^dV_1d^dV_2\\,e^{-b_1V_1^2-b_2V_2^2}P` for a ring polynomial P free of u, s, t.

        Returns a SymPy expression in ``b_1, b_2`` and the other parameters.
        """
        R, d = self.R, self.d
        B, lam = sp.symbols("B lambda", positive=True)
        idx_y = [R.gens.index(v) for v in self.Y]
        idx_g = [R.gens.index(v) for v in self.G]
        i_ga, i_gai = R.gens.index(self.ga), R.gens.index(self.gai)
        others = [k for k in range(R.ngens) if k not in idx_y + idx_g + [i_ga, i_gai]]
        groups = {}
        for monom, coeff in P.terms():
            if any(monom[k] for k in others):
                raise ValueError("integrand still contains angular variables")
            ky = tuple(monom[k] for k in idx_y)
            lg = tuple(monom[k] for k in idx_g)
            if any(k % 2 for k in ky) or any(l % 2 for l in lg):
                continue
            q = d - 1 + sum(lg) + monom[i_ga] - monom[i_gai]  # power of |g| in the radial integrand
            if q <= -1:
                raise ValueError("divergent radial integral")
            key = (sum(ky), q)
            groups[key] = groups.get(key, DOMAIN.zero) + coeff * DOMAIN.convert(_monomial_factor(ky, lg))
        total = sp.S.Zero
        for (K, q), c in groups.items():
            radial = sp.gamma(sp.Rational(q + 1, 2)) / (2 * lam ** sp.Rational(q + 1, 2))
            total += DOMAIN.to_sympy(c) * sp.pi ** _pi_power(d) * B ** sp.Rational(K + d, 2) * radial
        total = total * B**-d  # Jacobian of (V1, V2) -> (y, g)
        return total.subs({Bi: 1 / B, PI: sp.pi}).subs({lam: b1 * b2 / B}).subs({B: b1 + b2})

    def maxwell_normalisation(self):
        """:math:`(b_1/\\pi)^{d/2}(b_2/\\pi)^{d/2}`: the prefactor of two normalised Gaussians."""
        return (b1 / sp.pi) ** sp.Rational(self.d, 2) * (b2 / sp.pi) ** sp.Rational(self.d, 2)


@lru_cache(maxsize=None)
def space(d=3):
    """The :class:`Space` of dimension d (one per d)."""
    return Space(d)


# ------------------------------------------------------------ the 3-d names (the original module API)
_S3 = space(3)
R = _S3.R
y1, y2, y3 = _S3.Y
g1, g2, g3 = _S3.G
ga, gai, u, sx, sy, sV, tx, ty, tV = _S3.ga, _S3.gai, _S3.u, _S3.sx, _S3.sy, _S3.sV, _S3.tx, _S3.ty, _S3.tV
Y, G, XHAT, YHAT, V1, V2 = _S3.Y, _S3.G, _S3.XHAT, _S3.YHAT, _S3.V1, _S3.V2
dot = _S3.dot
const = _S3.const
sonine = _S3.sonine
sonine_pair = _S3.sonine_pair
sonine_gradient_x = _S3.sonine_gradient_x
split_cumulants = _S3.split_cumulants
integrate = _S3.integrate
maxwell_normalisation = _S3.maxwell_normalisation
