"""Hemisphere integrals over the collision direction.

Every collision integral of the paper contains an integral over the unit vector
:math:`\\hat\\sigma` restricted to approaching pairs, :math:`\\Theta(\\hat\\sigma\\cdot g)`,
of a polynomial in :math:`u=\\hat\\sigma\\cdot\\hat g` and in projections
:math:`\\hat\\sigma\\cdot w_k` on fixed vectors (:math:`\\hat x`, :math:`\\hat y`,
:math:`V_1`, ...).  All of them follow from one generating integral,

.. math::
    H_{n,R}(k) = \\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot\\hat g)
                 (\\hat\\sigma\\cdot\\hat g)^n (\\hat\\sigma\\cdot k)^R ,

which depends on :math:`k` only through :math:`k_\\parallel = \\hat g\\cdot k` and
:math:`k_\\perp^2 = k^2 - k_\\parallel^2`.  With polar axis :math:`\\hat g`,
:math:`\\hat\\sigma\\cdot k = k_\\parallel\\cos t + k_\\perp\\sin t\\cos p`, and SymPy
does the :math:`t\\in[0,\\pi/2]`, :math:`p\\in[0,2\\pi)` integrals term by term.
Setting :math:`k=\\sum_k t_k w_k` and reading off the coefficient of
:math:`\\prod t_k^{r_k}` gives the integral of any monomial
:math:`u^n\\prod(\\hat\\sigma\\cdot w_k)^{r_k}` (divided by the multinomial
coefficient).  This is how (C5) and the angular parts of (C7)-(C8), the cooling
rates and the fourth moments are obtained; nothing is looked up.

In d dimensions the same generating integral has the closed form of
:func:`derivations.dimension.hemisphere_generating` (it equals :func:`generating_integral`
at d = 3, term by term: ``tests/derivations/test_derivations_in_d_dimensions.py``); :class:`HemisphereIntegrator`
takes either.
"""

from functools import lru_cache

import sympy as sp

_t, _p = sp.symbols("t p", real=True)
KPAR, KPERP2 = sp.symbols("k_par k_perp2", real=True)


@lru_cache(maxsize=None)
def _polar(a, b):
    """:math:`\\int_0^{\\pi/2}\\cos^a t\\,\\sin^b t\\,dt` by SymPy."""
    return sp.integrate(sp.cos(_t) ** a * sp.sin(_t) ** b, (_t, 0, sp.pi / 2))


@lru_cache(maxsize=None)
def _azimuthal(q):
    """:math:`\\int_0^{2\\pi}\\cos^q p\\,dp` by SymPy."""
    return sp.integrate(sp.cos(_p) ** q, (_p, 0, 2 * sp.pi))


@lru_cache(maxsize=None)
def generating_integral(n, R):
    """:math:`H_{n,R}` as a polynomial in ``KPAR`` and ``KPERP2`` (sympy Expr)."""
    total = sp.S.Zero
    for q in range(0, R + 1, 2):  # odd powers of cos p integrate to zero
        total += (
            sp.binomial(R, q)
            * KPAR ** (R - q)
            * KPERP2 ** (q // 2)
            * _polar(n + R - q, q + 1)
            * _azimuthal(q)
        )
    return sp.expand(total)


def scalar_moment(n):
    """:math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot\\hat g)(\\hat\\sigma\\cdot\\hat g)^n = 2\\pi/(n+1)`."""
    return generating_integral(n, 0)


class HemisphereIntegrator:
    """Integrate polynomials in u and the projections s_k over the hemisphere.

    Parameters
    ----------
    const : callable
        Converts a SymPy constant (which may contain pi) into a ring element.
    ring_gens : dict
        The ring elements of the enclosing polynomial ring: ``u``, the
        projection symbols ``s`` (list), the formal parameters ``t`` (list,
        same length), ``gai`` (1/|g|) and the vectors: ``g`` (d components)
        and ``w`` (list of d-component vectors, same length as ``s``).
    generating : callable, optional
        (n, R) -> :math:`H_{n,R}` in ``KPAR``, ``KPERP2``; default the 3-d
        :func:`generating_integral`; in d dimensions
        ``lambda n, R: derivations.dimension.hemisphere_generating(n, R, d)``.
    """

    def __init__(self, ring, u, s, t, gai, g, w, const, generating=None):
        self.ring = ring
        self.generating = generating_integral if generating is None else generating
        self.const = const
        self.u = u
        self.s = list(s)
        self.t = list(t)
        self.gai = gai
        self.g = g
        self.w = w
        dot = lambda a, b: sum(x * y for x, y in zip(a, b))  # noqa: E731
        self._kpar = sum((tk * dot(g, wk) for tk, wk in zip(self.t, w)), ring.zero) * gai
        k2 = ring.zero
        for a, (ta, wa) in enumerate(zip(self.t, w)):
            for b, (tb, wb) in enumerate(zip(self.t, w)):
                k2 += ta * tb * dot(wa, wb)
        self._kperp2 = k2 - self._kpar**2
        self._cache = {}
        self._iu = ring.gens.index(u)
        self._is = [ring.gens.index(x) for x in self.s]
        self._it = [ring.gens.index(x) for x in self.t]

    def _const(self, expr):
        return self.const(expr)

    def _monomial(self, n, r):
        key = (n, r)
        if key not in self._cache:
            R = sum(r)
            H = self.generating(n, R)
            poly = sp.Poly(H, KPAR, KPERP2)
            acc = self.ring.zero
            for (ep, eq), coeff in poly.terms():
                acc += self._const(coeff) * self._kpar**ep * self._kperp2**eq
            # coefficient of prod t_k^{r_k}
            out = self.ring.zero
            for monom, coeff in acc.terms():
                if all(monom[i] == rk for i, rk in zip(self._it, r)):
                    m = list(monom)
                    for i in self._it:
                        m[i] = 0
                    out += self.ring({tuple(m): coeff})
            multinom = sp.factorial(R)
            for rk in r:
                multinom /= sp.factorial(rk)
            self._cache[key] = out * self._const(1 / multinom)
        return self._cache[key]

    def integrate(self, expr):
        """:math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,(\\text{expr})`, expr polynomial in u, s_k."""
        out = self.ring.zero
        for monom, coeff in expr.terms():
            n = monom[self._iu]
            r = tuple(monom[i] for i in self._is)
            rest = list(monom)
            rest[self._iu] = 0
            for i in self._is:
                rest[i] = 0
            out += self.ring({tuple(rest): coeff}) * self._monomial(n, r)
        return out
