"""Kinetic (Boltzmann) collision matrix elements of the shear problem to general Sonine order.

Beyond the leading Sonine trial function (45) the first-order distribution is
expanded as (Chapman-Cowling Ch. 7.51; Garzo-Dufty PRE 59, 5895 (1999))

.. math::
    f_i^{(1)} = -a\\sum_{q<N} X_{i,q}\\,h_{i,q},\\qquad
    h_{i,q} = f_{i,M}\\,m_iV_xV_y\\,S_q(b_iV^2),\\qquad b_i = m_i/(2T_i),

with the Sonine (generalized Laguerre) polynomials
:math:`S_q(x) = S^{(q)}_{5/2}(x) = \\sum_{k\\le q}(-x)^k\\Gamma(q+\\tfrac72)/[k!(q-k)!\\Gamma(k+\\tfrac72)]`.
The Galerkin projection on :math:`m_iV_xV_yS_p(b_iV^2)/(n_iT_i^2)` generalizes the
matrix elements (47)-(48) of the seed paper:

.. math::
    \\tau^{pq}_{ii} = \\frac{1}{n_iT_i^2}\\int dV\\,m_iV_xV_yS_p\\,L_i(h_{i,q}),\\qquad
    \\tau^{pq}_{ij} = \\frac{1}{n_iT_i^2}\\int dV\\,m_iV_xV_yS_p\\,M_i(h_{j,q}),

:math:`L_ih = -(J_{ii}[f_i^{(0)},h] + J_{ii}[h,f_i^{(0)}] + \\sum_{j\\ne i}J_{ij}[h,f_j^{(0)}])`,
:math:`M_ih_j = -J_{ij}[f_i^{(0)},h_j]` (B4)-(B5), here with Maxwellian references
(:math:`c_i = 0`).  For p = q = 0 they are
:func:`derivations.viscosity.tau_first_slot_pair` and ``tau_second_slot_pair`` at c = 0
(checked exactly, ``tests/granvisc/test_sonine_dilute.py::test_first_order_is_the_first_sonine_tau``).

**Pair cores.**  As in :mod:`derivations.viscosity` a pair (1 = i, 2 = j) has

.. math::
    T^{(1)}_{pq} = -4b_1^2\\Big(\\frac{b_1b_2}{\\pi^2}\\Big)^{3/2}\\int dV_1dV_2\\,e^{-b_1V_1^2-b_2V_2^2}
      \\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)\\,
      V_{1x}V_{1y}S_q(b_1V_1^2)\\,[\\psi_p(V_1')-\\psi_p(V_1)],

("first slot", the :math:`J_{ij}[h_i,f_j]` part of :math:`\\tau_{ii}`), and
:math:`T^{(2)}_{pq}`, the same with :math:`V_{2x}V_{2y}S_q(b_2V_2^2)` and the prefactor
:math:`-4b_1^2\\mu_{21}/\\mu_{12}` ("second slot", :math:`\\tau_{ij}`), per
:math:`n_j\\sigma_{ij}^2\\chi_{ij}`; :math:`\\psi_p(V) = V_xV_yS_p(b_1V^2)` and the direct
collision rule (3), :math:`V_1' = V_1-A(\\hat\\sigma\\cdot g)\\hat\\sigma`,
:math:`A=\\mu_{21}(1+\\alpha_{12})`.

**Method (scalar invariants).**  The linearized operator is isotropic and
:math:`V_xV_y` is the xy component of the traceless tensor :math:`[VV]^\\circ`, so
(isotropic tensors of rank four on symmetric traceless tensors are multiples of the
projector :math:`\\Delta`, :math:`\\Delta_{xyxy} = 1/2`, :math:`\\Delta_{abab} = 5`)

.. math::
    \\int\\psi_{xy}\\,\\mathcal{J}[\\varphi_{xy}] = \\frac{1}{10}\\sum_{ab}\\int\\psi_{ab}\\,\\mathcal{J}[\\varphi_{ab}],\\qquad
    [V'V']^\\circ:[VV]^\\circ = (V'\\cdot V)^2 - V'^2V^2/3,

and the integrand becomes a polynomial in five scalars of the variables (C12)
:math:`g = V_1-V_2`, :math:`y = b_1V_1+b_2V_2`: :math:`y^2`, :math:`y\\cdot\\hat g`,
:math:`|g|`, :math:`u = \\hat\\sigma\\cdot\\hat g` and :math:`w = \\hat\\sigma\\cdot y`.  Velocities
are measured in units of :math:`b_1^{-1/2}` (so :math:`b_1 = 1`, :math:`b_2 = \\theta = b_2/b_1`);
a pair core has the dimension of a frequency, :math:`T(b_1,b_2) = b_1^{-1/2}T(1,\\theta)`.
The integral of a monomial :math:`(y^2)^a(y\\cdot\\hat g)^c w^k u^n|g|^l` is done in closed
form: the y-Gaussian moment at fixed :math:`\\hat g`, :math:`\\hat\\sigma` (a polynomial in u,
:func:`_y_moment`), the hemisphere :math:`\\int d\\hat\\sigma\\,\\Theta(u)u^m = 2\\pi/(m+1)`
(:func:`derivations.angular.scalar_moment`), and the radial g moment of
:mod:`derivations.gaussian`.  The Sonine polynomials enter through the power moments
:math:`E_{rs}` (powers :math:`(V_1'^2)^r(V^2)^s` of the scalar arguments), and
:math:`T_{pq} = \\sum_{r\\le p,s\\le q}S_{p,r}S_{q,s}E_{rs}`, which keeps the expansion small
(the largest product at N = 6 has a few thousand terms).

**Dimension d.**  Every function takes the dimension ``d`` (default 3; the code is generated
for d = 3 and d = 2, :data:`DIMENSIONS`).  What depends on it: the Sonine index
:math:`5/2\\to d/2+1` (:func:`shear_index`), the projector trace :math:`5\\to(d-1)(d+2)/2`
(:func:`shear_trace`; the isotropic 1/10 becomes :math:`1/[(d-1)(d+2)]`), the traceless products
:math:`[V'V']^\\circ:[VV]^\\circ = (V'\\cdot V)^2 - V'^2V^2/d`, the y moments in d dimensions
(:func:`_y_moment`, a polynomial in d), the hemisphere
:math:`\\pi^{(d-1)/2}\\Gamma(\\frac{m+1}2)/\\Gamma(\\frac{m+d}2)` (:func:`hemisphere_moment`), the g moment
(:func:`radial_moment`) and the Maxwellian normalization :math:`(b/\\pi)^{d/2}`
(:func:`_monomial_factor`), and the norms :math:`4/[d(d+2)\\Gamma(d/2)]\\int x^{d/2+1}e^{-x}\\ldots`.
The powers of :math:`\\theta` and :math:`1+\\theta` of a monomial do not depend on d, nor does the
transcendental factor for d = 2, 3 (:func:`transcendental`), so a :class:`Core` has the same form for
disks and spheres; the cores are per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`.  The building blocks
are those of :mod:`derivations.dimension`.

**Non-collisional terms.**  With :math:`f^{(1)}\\propto T^{-2}F(V/\\sqrt T)` (hard spheres:
:math:`\\eta\\propto T^{1/2}`), the time derivative :math:`\\partial_t^{(0)}f^{(1)} =
-(\\zeta^{(0)}-\\xi^{(0)})T\\partial_Tf^{(1)}` and the thermostat term
:math:`\\frac12\\xi^{(0)}\\partial_V\\cdot(Vf^{(1)})` of (1) add to the collision operator

.. math::  \\mathcal D h = (2\\zeta^{(0)} - \\tfrac12\\xi^{(0)})h + \\tfrac12\\zeta^{(0)}V\\cdot\\partial_Vh,

whose projection on :math:`p = q = 0` is :math:`-\\frac12(\\xi^{(0)}+\\zeta^{(0)})`, the
diagonal of (46).  :func:`dilation_matrix` derives :math:`\\langle S_p|V\\cdot\\partial_V|S_q\\rangle`
(bidiagonal: :math:`2(q+1)\\delta_{p,q+1}-(2q+5)\\delta_{pq}` times the norm, from the
Laguerre recurrences; derived here by direct integration).
"""

from __future__ import annotations

import time
from functools import lru_cache

import sympy as sp
from sympy.polys.rings import ring

from . import dimension as D
from .symbols import alpha, b1, b2, mu

#: default largest Sonine order of the generated code (indices p, q < NMAX)
NMAX = 6
#: the dimensions the code is generated for (3: hard spheres, the seed paper; 2: hard disks)
DIMENSIONS = (3, 2)

TH = sp.symbols("theta", positive=True)  # b_2/b_1
BI = sp.symbols("B_inv", positive=True)  # 1/(1 + theta)
AA = sp.symbols("A", positive=True)  # mu_21 (1 + alpha_12)
DOM = sp.QQ[TH, BI, AA]
SR, Y2, YG, GG, U, W = ring("Y2 YG G u w", DOM)


# ------------------------------------------------------------------ dimension d
def shear_index(d=3):
    """Sonine index of the shear problem in d dimensions, :math:`d/2 + 1` (5/2 for spheres, 2 for disks).

    :math:`V_xV_yS^{(p)}_{d/2+1}(bV^2)` are orthogonal under the Maxwellian: the weight is
    :math:`V^4\\cdot V^{d-1}dV\\,e^{-bV^2}\\propto x^{d/2+1}e^{-x}dx`.
    """
    return sp.Rational(d, 2) + 1 if isinstance(d, int) else sp.sympify(d) / 2 + 1


def shear_trace(d=3):
    """:math:`\\Delta_{abab} = (d-1)(d+2)/2` of the projector on symmetric traceless tensors (5 for d = 3).

    :math:`\\Delta_{xyxy} = 1/2`, so the xy,xy component of an isotropic form is
    :math:`1/[(d-1)(d+2)]` times its full contraction (1/10 for d = 3, 1/4 for d = 2).
    """
    return D.traceless_norm(d)


def hemisphere_moment(m, d=3):
    """:math:`\\int d\\hat\\sigma\\,\\Theta(u)u^m = \\pi^{(d-1)/2}\\Gamma(\\frac{m+1}2)/\\Gamma(\\frac{m+d}2)`, u = sigma^.g^.

    With :math:`\\hat\\sigma = u\\hat g+\\sqrt{1-u^2}\\,\\omega`, :math:`d\\hat\\sigma = (1-u^2)^{(d-3)/2}du\\,d\\omega`
    (omega on :math:`S^{d-2}`, area :math:`2\\pi^{(d-1)/2}/\\Gamma(\\frac{d-1}2)`), a Beta integral.  d = 3:
    :math:`2\\pi/(m+1)` (:func:`derivations.angular.scalar_moment`); d = 2: the arc
    :math:`\\int_{-\\pi/2}^{\\pi/2}\\cos^m\\phi\\,d\\phi`.
    """
    return D.hemisphere_scalar_moment(m, d)


def radial_moment(l, d=3):
    """:math:`\\int d^dg\\,e^{-g^2}|g|^l = \\pi^{d/2}\\Gamma(\\frac{l+d}2)/\\Gamma(\\frac d2)` (the solid angle
    :math:`2\\pi^{d/2}/\\Gamma(d/2)` times the radial Gamma integral)."""
    d = sp.sympify(d)
    return D.solid_angle(d) * sp.gamma((l + d) / 2) / 2


def transcendental(l, d=3):
    """The power of pi in :func:`_monomial_factor` for radial power l (u power of the same parity).

    :math:`\\pi^{(d-1)/2}` times :math:`\\pi^{-1/2}` when d and l are odd, :math:`\\pi^{1/2}` when both are even:
    :math:`\\sqrt\\pi` (odd l) and :math:`\\pi` (even l) for d = 2 and 3 alike.
    """
    e = -1 if (d % 2 and l % 2) else 1 if (d % 2 == 0 and l % 2 == 0) else 0
    return sp.pi ** (sp.Rational(d - 1, 2) + sp.Rational(e, 2))


@lru_cache(maxsize=None)
def _monomial_factor(m, l, d=3):
    """:math:`\\pi^{-d/2}\\times` :func:`hemisphere_moment` (m) :math:`\\times` :func:`radial_moment` (l), over its
    transcendental part :func:`transcendental` (:math:`\\sqrt\\pi` for odd l, :math:`\\pi` for even l when
    d = 2, 3): a rational (asserted).

    The :math:`\\pi^{-d/2}` is the rest of the Maxwellian normalization :math:`(b_1b_2/\\pi^2)^{d/2}` once
    the y moment (:func:`_y_moment`, per :math:`\\pi^{d/2}`) is taken.  In the integrands of this
    module the total power m of u has the parity of l, which makes the ratio rational.
    """
    ref = transcendental(l, d)
    v = sp.simplify(hemisphere_moment(m, d) * radial_moment(l, d) / sp.pi ** (sp.Rational(d, 2)) / ref)
    if not v.is_Rational:
        raise AssertionError(f"hemisphere/radial factor not rational: m = {m}, l = {l}, d = {d}: {v}")
    return v


# ------------------------------------------------------------------ Sonine polynomials
@lru_cache(maxsize=None)
def sonine_coefficients(p, k=sp.Rational(5, 2)):
    """Coefficients :math:`S_{p,r}` of :math:`S^{(p)}_k(x) = \\sum_r S_{p,r}x^r` (Chapman-Cowling (7.51,3))."""
    return tuple(sp.Integer(-1) ** r * sp.gamma(p + k + 1) / (sp.factorial(r) * sp.factorial(p - r) * sp.gamma(r + k + 1))
                 for r in range(p + 1))


def sonine_polynomial(p, x, k=sp.Rational(5, 2)):
    return sum(c * x**r for r, c in enumerate(sonine_coefficients(p, k)))


# ------------------------------------------------------------------ the integration functional
@lru_cache(maxsize=None)
def _y_moment(a, c, k, d=3):
    """:math:`\\pi^{-d/2}B^{-(2a+c+k+d)/2}\\int d^dy\\,e^{-y^2/B}(y^2)^a(y\\cdot\\hat g)^c(y\\cdot\\hat\\sigma)^k` as a polynomial in u.

    Axes: :math:`\\hat g = \\hat z`, :math:`\\hat\\sigma = u\\hat z + \\sqrt{1-u^2}\\hat x` (two axes: any
    d >= 2); the Gaussian moment of :math:`y_x^jy_z^l(y^2)^a` is the solid-angle integral
    :math:`2\\Gamma(\\frac{j+1}2)\\Gamma(\\frac{l+1}2)\\pi^{(d-2)/2}/\\Gamma(\\frac{j+l+d}2)` times the radial moment
    :math:`\\Gamma(\\frac{2a+j+l+d}2)/2`, so per :math:`\\pi^{d/2}` it is
    :math:`\\Gamma(\\frac{j+1}2)\\Gamma(\\frac{l+1}2)/\\pi` times the rising factorial
    :math:`(\\frac{j+l+d}2)_a`: rational, a polynomial in d (``d`` may be a SymPy symbol).
    Returns {power of u: coefficient}.
    """
    uu = sp.Symbol("u")
    dd = sp.sympify(d)
    out = sp.S.Zero
    for j in range(0, k + 1, 2):  # odd powers of y_x vanish
        l = c + k - j
        if l % 2:
            continue
        ang = sp.gamma(sp.Rational(j + 1, 2)) * sp.gamma(sp.Rational(l + 1, 2)) / sp.pi
        rad = sp.expand(sp.rf((j + l + dd) / 2, a)) if dd.is_Symbol else sp.rf(sp.Rational(j + l, 2) + dd / 2, a)
        out += sp.binomial(k, j) * uu ** (k - j) * (1 - uu**2) ** (j // 2) * ang * rad
    poly = sp.Poly(sp.expand(out), uu)
    if dd.is_Symbol:
        return {m[0]: sp.expand(cf) for m, cf in poly.terms()}
    return {m[0]: sp.nsimplify(cf) for m, cf in poly.terms()}


#: the ring of the results: polynomials in theta and A over the rationals
R2, R2_TH, R2_A = ring("theta A", sp.QQ)


class Core:
    """A pair core in the exact form :math:`\\sqrt\\pi\\sqrt{1+\\theta}\\,\\theta^{-1/2}\\,N(\\theta,A)/[\\theta^a(1+\\theta)^b]`.

    ``num`` is a polynomial of :data:`R2`; (a, b) the powers of the denominator.
    Sums and rational multiples are exact and stay in this form.
    """

    __slots__ = ("num", "a", "b")

    def __init__(self, num, a=0, b=0):
        self.num, self.a, self.b = num, a, b

    def lift(self, a, b):
        return self.num * R2_TH ** (a - self.a) * (1 + R2_TH) ** (b - self.b)

    def __add__(self, other):
        a, b = max(self.a, other.a), max(self.b, other.b)
        return Core(self.lift(a, b) + other.lift(a, b), a, b).reduced()

    def scale(self, r):
        return Core(self.num * R2.domain.convert(sp.Rational(r)), self.a, self.b)

    def reduced(self):
        num, a, b = self.num, self.a, self.b
        if not num:
            return Core(R2.zero, 0, 0)
        while a > 0 and num.evaluate(R2_TH, 0) == 0:
            num, a = num.exquo(R2_TH), a - 1
        while b > 0 and num.evaluate(R2_TH, -1) == 0:
            num, b = num.exquo(1 + R2_TH), b - 1
        return Core(num, a, b)

    def value(self, theta, A):
        """Exact value at rational theta and A (a SymPy number)."""
        t, a_ = sp.Rational(theta), sp.Rational(A)
        v = self.num.as_expr().xreplace({sp.Symbol("theta"): t, sp.Symbol("A"): a_})
        return sp.sqrt(sp.pi) * sp.sqrt(1 + t) / sp.sqrt(t) * v / (t**self.a * (1 + t) ** self.b)

    def as_expr(self, theta=TH, A=AA):
        """The SymPy expression (theta, A given as SymPy expressions)."""
        th = sp.Symbol("theta")
        e = self.num.as_expr().xreplace({th: theta, sp.Symbol("A"): A})
        return sp.sqrt(sp.pi) * sp.sqrt(1 + theta) / sp.sqrt(theta) * e / (theta**self.a * (1 + theta) ** self.b)


def _to_r2(cf, e_th, e_b):
    """Terms of cf (QQ[theta, B_inv, A]) times theta^e_th (1+theta)^e_b, as [(R2 poly, theta power, (1+theta) power)]."""
    out = []
    for (i_th, i_b, i_a), c in cf.terms():
        out.append((R2({(i_th, i_a): c}), e_th, e_b - i_b))
    return out


def monomial_groups(P, d=3):
    """The monomials of ``P`` integrated over y and sigma^ and g's directions: {(K, l): coefficient in DOM}.

    For :math:`(y^2)^a(y\\cdot\\hat g)^cw^ku^n|g|^l`: the y moment :math:`\\pi^{d/2}B^{(K+d)/2}\\,\\mathrm{ym}(u)`
    (:func:`_y_moment`, K = 2a+c+k), the hemisphere :func:`hemisphere_moment` (n + m) per :math:`u^m`
    and the g moment :func:`radial_moment` (l) :math:`\\cdot\\lambda^{-(l+d)/2}`, with the
    :math:`\\pi^{-d}` of the Maxwellians: each group's coefficient is the rational
    :func:`_monomial_factor` sum, per :math:`\\sqrt\\pi` (odd l) or :math:`\\pi` (even l).
    """
    groups = {}
    for (a, c, l, n, k), coeff in P.terms():
        if (c + k) % 2:
            continue
        ym = _y_moment(a, c, k, d)
        ang = sum(cf * _monomial_factor(n + m, l, d) for m, cf in ym.items())
        key = (2 * a + c + k, l)
        groups[key] = groups.get(key, DOM.zero) + coeff * DOM.convert(sp.Rational(ang))
    return groups


def integrate(P, d=3):
    """:math:`(\\theta/\\pi^2)^{d/2}\\int d^dV_1d^dV_2e^{-V_1^2-\\theta V_2^2}\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,P` as a :class:`Core`.

    ``P`` is a ring polynomial in (y^2, y.g^, |g|, u, w).  The angular and radial numbers are
    :func:`monomial_groups`'; what is left, the Jacobian :math:`B^{-d}` (B = 1 + theta), the y
    moment's :math:`B^{(K+d)/2}`, the g moment's :math:`\\lambda^{-(l+d)/2}`, :math:`\\lambda = \\theta/B`, and the
    :math:`\\theta^{d/2}`, is :math:`(1+\\theta)^{(K+l)/2}\\theta^{-l/2}` in every dimension.  d = 3: the
    hemisphere :math:`2\\pi/(n+m+1)` and the g moment :math:`4\\pi\\Gamma(\\frac{l+3}2)/2`.  Odd l gives the
    :math:`\\sqrt\\pi\\sqrt{1+\\theta}/\\sqrt\\theta` of :class:`Core`; the even-l terms cancel (asserted).
    """
    if transcendental(1, d) != sp.sqrt(sp.pi):
        raise ValueError(f"Core's sqrt(pi) holds for d = 2, 3 (d = {d}: {transcendental(1, d)})")
    groups = monomial_groups(P, d)
    terms = []
    for (K, l), cf in groups.items():
        if not cf:
            continue
        if l % 2 == 0:
            raise AssertionError(f"even radial power l = {l} survived: {cf}")
        # (1+theta)^((K+l)/2) theta^(-l/2) = sqrt(1+theta) theta^(-1/2) * (1+theta)^((K+l-1)/2) theta^(-(l-1)/2)
        terms += _to_r2(cf, -(l - 1) // 2, (K + l - 1) // 2)
    if not terms:
        return Core(R2.zero)
    a = max(-t for _, t, _ in terms)
    b = max(-e for _, _, e in terms)
    a, b = max(a, 0), max(b, 0)
    num = R2.zero
    for poly, t, e in terms:
        num += poly * R2_TH ** (t + a) * (1 + R2_TH) ** (e + b)
    return Core(num, a, b).reduced()


# ------------------------------------------------------------------ the scalar invariants
def _c(x):
    return SR(DOM.from_sympy(sp.sympify(x)))


def _vectors():
    """Scalars of V_1, V_2, V_1' in the ring (b_1 = 1, b_2 = theta).

    V_1 = (y + theta g) B^-1, V_2 = (y - g) B^-1, V_1' = V_1 - A |g| u sigma^.
    """
    bi, th, A = _c(BI), _c(TH), _c(AA)
    v1v1 = (Y2 + 2 * th * GG * YG + th**2 * GG**2) * bi**2
    v2v2 = (Y2 - 2 * GG * YG + GG**2) * bi**2
    v1v2 = (Y2 + (th - 1) * GG * YG - th * GG**2) * bi**2
    v1s = (W + th * GG * U) * bi
    v2s = (W - GG * U) * bi
    sg = GG * U  # sigma^ . g
    v1pv1p = v1v1 - 2 * A * sg * v1s + A**2 * sg**2
    v1pv1 = v1v1 - A * sg * v1s
    v1pv2 = v1v2 - A * sg * v2s
    return dict(v1v1=v1v1, v2v2=v2v2, v1v2=v1v2, v1pv1p=v1pv1p, v1pv1=v1pv1, v1pv2=v1pv2, sg=sg)


def _powers(x, n):
    out = [SR.one]
    for _ in range(n):
        out.append(out[-1] * x)
    return out


@lru_cache(maxsize=None)
def power_moments(slot, nmax=NMAX, theta=None, A=None, d=3):
    """:math:`E_{rs}` for r, s < nmax: the pair core with :math:`S_p\\to x^r`, :math:`S_q\\to x^s`, in (theta, A).

    slot 1: :math:`\\varphi = V_{1x}V_{1y}(V_1^2)^s`; slot 2: :math:`\\varphi = V_{2x}V_{2y}(\\theta V_2^2)^s`.
    Without the prefactors :math:`-4b_1^2` (and :math:`\\mu_{21}/\\mu_{12}`).  ``theta``, ``A``:
    optional numbers substituted before the integration (fast one-species tables).  ``d``: the
    dimension (the traceless products carry 1/d, the isotropic projection :math:`1/[(d-1)(d+2)]`).
    """
    v = _vectors()
    if theta is not None or A is not None:
        sub = {}
        if theta is not None:
            sub[TH] = sp.nsimplify(theta)
            sub[BI] = 1 / (1 + sp.nsimplify(theta))
        if A is not None:
            sub[AA] = sp.nsimplify(A)
        v = {k: SR({m: DOM.from_sympy(DOM.to_sympy(cf).subs(sub)) for m, cf in e.terms()}) for k, e in v.items()}
    inv_d = _c(sp.Rational(1, d))
    if slot == 1:
        gain_c = v["v1pv1"] ** 2 - v["v1pv1p"] * v["v1v1"] * inv_d
        loss_c = v["v1v1"] ** 2 * _c(sp.Rational(d - 1, d))
        xs = v["v1v1"]
    else:
        gain_c = v["v1pv2"] ** 2 - v["v1pv1p"] * v["v2v2"] * inv_d
        loss_c = v["v1v2"] ** 2 - v["v1v1"] * v["v2v2"] * inv_d
        th = _c(TH) if theta is None else _c(sp.nsimplify(theta))
        xs = th * v["v2v2"]
    xp = _powers(v["v1pv1p"], nmax - 1)  # (b_1 V_1'^2)^r
    x1 = _powers(v["v1v1"], nmax - 1)  # (b_1 V_1^2)^r
    xq = _powers(xs, nmax - 1)
    rate = v["sg"] * _c(1 / (2 * shear_trace(d)))  # collision rate, and the isotropic 1/10 (d = 3)
    E = {}
    for s in range(nmax):
        gq = gain_c * xq[s] * rate
        lq = loss_c * xq[s] * rate
        for r in range(nmax):
            E[r, s] = integrate(gq * xp[r] - lq * x1[r], d)
    return E


def _combine(E, p, q, d=3):
    """:math:`\\sum_{r\\le p, s\\le q}S_{p,r}S_{q,s}E_{rs}` (a :class:`Core`), :math:`S = S_{d/2+1}`."""
    k = shear_index(d)
    Sp, Sq = sonine_coefficients(p, k), sonine_coefficients(q, k)
    out = Core(R2.zero)
    for r in range(p + 1):
        for s in range(q + 1):
            out = out + E[r, s].scale(Sp[r] * Sq[s])
    return out


@lru_cache(maxsize=None)
def tau_cores(nmax=NMAX, d=3):
    """(T1, T2): first- and second-slot pair cores as nmax x nmax lists of :class:`Core`.

    b_1 = 1; both include the prefactor -4 (= -4 b_1^2); T2 is *without* the mass ratio
    :math:`\\mu_{21}/\\mu_{12}`.  Restore b_1 by the factor :math:`b_1^{-1/2}` (a frequency: in
    every dimension, per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`).
    """
    out = []
    for slot in (1, 2):
        E = power_moments(slot, nmax, d=d)
        out.append([[_combine(E, p, q, d).scale(-4) for q in range(nmax)] for p in range(nmax)])
    return tuple(out)


def _restore(core, mass_ratio=False):
    """A :class:`Core` as an expression in (b_1, b_2, mu_21, alpha): theta = b_2/b_1, times b_1^(-1/2)."""
    e = core.as_expr(b2 / b1, mu * (1 + alpha)) / sp.sqrt(b1)
    return e * mu / (1 - mu) if mass_ratio else e


def tau_first_slot_pair(nmax=NMAX, d=3):
    """:math:`T^{(1)}_{pq}` in (b_1, b_2, mu_21, alpha), per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}` (module docstring)."""
    T1, _ = tau_cores(nmax, d)
    return [[_restore(e) for e in row] for row in T1]


def tau_second_slot_pair(nmax=NMAX, d=3):
    """:math:`T^{(2)}_{pq}` in (b_1, b_2, mu_21, alpha), per :math:`n_j\\sigma_{ij}^{d-1}\\chi_{ij}`."""
    _, T2 = tau_cores(nmax, d)
    return [[_restore(e, mass_ratio=True) for e in row] for row in T2]


def tau_self(nmax=NMAX, d=3):
    """Self-collision part of :math:`\\tau^{pq}_{ii}` per :math:`n_i\\sigma_i^{d-1}\\chi_{ii}`: T1 + T2 at theta = 1, mu = 1/2.

    SymPy expressions in b_1 and alpha (A = (1+alpha)/2).
    """
    T1, T2 = tau_cores(nmax, d)
    return [[sp.expand((T1[p][q] + T2[p][q]).as_expr(sp.Integer(1), (1 + alpha) / 2)) / sp.sqrt(b1)
             for q in range(nmax)] for p in range(nmax)]


# ------------------------------------------------------------------ normalisation, V.d/dV
_x = sp.Symbol("x", positive=True)


def _norm_prefactor(d=3):
    """:math:`4/[d(d+2)\\Gamma(d/2)]`: the projection weight of :func:`norms` (:math:`8/(15\\sqrt\\pi)` for d = 3, 1/2 for d = 2)."""
    return 4 / (sp.Integer(d) * (d + 2) * sp.gamma(sp.Rational(d, 2)))


@lru_cache(maxsize=None)
def norms(nmax=NMAX, d=3):
    """:math:`\\frac{1}{n_iT_i^2}\\int m_i^2V_x^2V_y^2S_pS_qf_{i,M}` for p, q < nmax (diagonal; N_00 = 1).

    With :math:`x = b_iV^2`, :math:`f_{i,M} = n_i(b_i/\\pi)^{d/2}e^{-x}`, the angular average
    :math:`V_x^2V_y^2 \\to V^4/[d(d+2)]` and :math:`d^dV\\to \\frac{\\pi^{d/2}}{\\Gamma(d/2)}b^{-d/2}x^{d/2-1}dx`:
    :math:`\\frac{4}{d(d+2)\\Gamma(d/2)}\\int_0^\\infty x^{d/2+1}e^{-x}S_pS_q\\,dx`
    (d = 3: :math:`\\frac{8}{15\\sqrt\\pi}\\int x^{5/2}\\ldots`), :math:`S = S_{d/2+1}`.
    """
    pre, k = _norm_prefactor(d), shear_index(d)
    return [[sp.nsimplify(sp.simplify(pre * sp.integrate(_x ** k * sp.exp(-_x)
                                                       * sonine_polynomial(p, _x, k) * sonine_polynomial(q, _x, k),
                                                       (_x, 0, sp.oo))))
             for q in range(nmax)] for p in range(nmax)]


@lru_cache(maxsize=None)
def dilation_matrix(nmax=NMAX, d=3):
    """:math:`\\frac{1}{n_iT_i^2}\\int m_iV_xV_yS_p\\,V\\cdot\\partial_V(f_{i,M}m_iV_xV_yS_q)` for p, q < nmax.

    :math:`V\\cdot\\partial_V[e^{-x}V_xV_yS_q(x)] = e^{-x}V_xV_y[2S_q + 2x(S_q'-S_q)]`, x = bV^2
    (any d: :math:`V\\cdot\\partial_V` is homogeneous of degree zero); projected as in :func:`norms`.
    """
    pre, k = _norm_prefactor(d), shear_index(d)
    out = []
    for p in range(nmax):
        row = []
        for q in range(nmax):
            Sq = sonine_polynomial(q, _x, k)
            dq = 2 * Sq + 2 * _x * (sp.diff(Sq, _x) - Sq)
            row.append(sp.nsimplify(sp.simplify(pre * sp.integrate(
                _x ** k * sp.exp(-_x) * sonine_polynomial(p, _x, k) * dq, (_x, 0, sp.oo)))))
        out.append(row)
    return out


def one_species_elastic(nmax, d=3):
    """tau^{pq} of one elastic species (b = 1, A = 1), exact: (T1 + T2) at theta = 1, mu = 1/2."""
    E1 = power_moments(1, nmax, theta=1, A=1, d=d)
    E2 = power_moments(2, nmax, theta=1, A=1, d=d)
    return [[sp.nsimplify(sp.expand(-4 * (_combine(E1, p, q, d) + _combine(E2, p, q, d)).value(1, 1)))
             for q in range(nmax)] for p in range(nmax)]


if __name__ == "__main__":  # timing
    t = time.perf_counter()
    tau_cores()
    print(f"tau_cores({NMAX}): {time.perf_counter() - t:.1f} s")
