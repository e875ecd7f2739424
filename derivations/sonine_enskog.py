"""Enskog terms at general Sonine order, and the homogeneous state with Sonine coefficients a_2..a_K.

The engine is :mod:`derivations.sonine`'s
(scalar invariants of :math:`y, g, \\hat\\sigma`, closed-form monomial integrals), in d dimensions
(every function takes ``d``, default 3; see :mod:`derivations.sonine`): below, 1/10 is
:math:`1/[(d-1)(d+2)]`, 1/3 and 2/3 are 1/d and (d-1)/d, :math:`\\sigma_{ij}^3` is :math:`\\sigma_{ij}^d`,
:math:`\\sigma^2` is :math:`\\sigma^{d-1}`, the shear polynomials are :math:`S^{(p)}_{d/2+1}` and the scalar ones
:math:`S^{(m)}_{d/2-1}` (:func:`scalar_index`), with :math:`\\langle x^r\\rangle_M = \\Gamma(r+d/2)/\\Gamma(d/2)`.

**Shift term at order N (stage 3).**  Projecting the first-order equation (B7) on
:math:`m_iV_xV_yS_p(b_iV^2)/(n_iT_i^2)` (the Galerkin weights of :mod:`derivations.sonine`), its
right-hand side :math:`aV_y\\partial_{V_x}f_i^{(0)} + a\\sum_j\\Lambda_{ij}` gives
:math:`-a[\\delta_{p0}/T_i - \\sum_j\\tilde\\Lambda^{p}_{ij}]` (Maxwellian :math:`f_i^{(0)}`:
:math:`\\partial_{V_x}f_{i,M} = -2b_iV_xf_{i,M}` and the norms :math:`N_p\\delta_{p0}`), with the
generalization of (49)/(C2)

.. math::
    \\tilde\\Lambda^p_{ij} = -\\frac{m_i}{n_iT_i^2}\\chi_{ij}\\sigma_{ij}^3\\int dV_1dV_2\\int d\\hat\\sigma\\,
    \\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)\\hat\\sigma_yf_i^{(0)}\\partial_{V_{2x}}f_j^{(0)}
    [\\psi_p(V_1'')-\\psi_p(V_1)],\\qquad \\psi_p = V_xV_yS_p(b_iV^2).

The change of variables that takes (C1) to (C2) does not involve the test function, so
(C2) holds for every :math:`\\psi_p`.  Isotropy: the tensor
:math:`Q_{cd,ab} = \\int\\Delta[\\psi]^\\circ_{cd}\\hat\\sigma_bV_{2a}\\cdots` is symmetric traceless in cd,
hence :math:`\\beta(\\delta_{ca}\\delta_{db}+\\delta_{cb}\\delta_{da}-\\frac23\\delta_{cd}\\delta_{ab})`; its xy,xy
component is :math:`\\beta = \\frac1{10}Q_{cd,cd}`, and
:math:`[V'V']^\\circ_{cd}V_{2c}\\hat\\sigma_d = (V'\\cdot V_2)(V'\\cdot\\hat\\sigma) - \\frac13V'^2(V_2\\cdot\\hat\\sigma)`.
The integrand has an even number of velocity factors, so the radial g moments are even
(:func:`integrate_even`): every :math:`T_i\\tilde\\Lambda^p_{ij}` is :math:`\\pi` times a rational
function of :math:`\\theta = b_j/b_i` and :math:`A = \\mu_{ji}(1+\\alpha_{ij})`.  p = 0 is
:func:`derivations.viscosity.lambda_pair` (checked exactly).

**Collisional transfer at order N.**  The f^(1) part of (22) is
:math:`\\frac12\\sum_{ij}m_i\\mu_{ji}\\chi_{ij}\\sigma_{ij}^3(1+\\alpha_{ij})\\int\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)^2
\\hat\\sigma_x\\hat\\sigma_y[f_i^{(1)}f_j^{(0)} + f_i^{(0)}f_j^{(1)}]`.  The weight is *even* in
:math:`\\hat\\sigma`, so the hemisphere integral is half the full-sphere one,
:math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)^2\\hat\\sigma_a\\hat\\sigma_b
= \\frac{2\\pi}{15}(g^2\\delta_{ab}+2g_ag_b)`, a polynomial of degree two in :math:`V_1`;
the :math:`V_2` average leaves :math:`\\frac{4\\pi}{15}[V_1V_1]^\\circ` + isotropic terms, and by the
orthogonality of the :math:`S_q` (weight :math:`x^{5/2}e^{-x}`) only :math:`X_{i,0}`, i.e.
:math:`\\eta^k_i`, survives: (50) holds at every order with the order-N :math:`\\eta^k_i`.
:func:`collisional_moments` derives :math:`K^{(1)}_q`, :math:`K^{(2)}_q` for q < NMAX with the
engine and the codegen asserts q >= 1 vanish (the shift part of (22) has only f^(0): unchanged).

**Homogeneous state with a_2..a_K (stage 4).**  :math:`f_i^{(0)} = f_{i,M}[1+\\sum_{m=2}^K a_{i,m}
S^{(m)}_{1/2}(b_iV^2)]` (so :math:`c_i = 2a_{i,2}` of (43)).  The moments :math:`(b_iV^2)^k` of (35),
k = 1..K, give :math:`-k\\,\\zeta_in_i\\langle x^k\\rangle_i = \\sum_j\\int dV(b_iV^2)^kJ_{ij}`;
:func:`moment_cores` derives the collision moments per :math:`n_in_j\\sigma_{ij}^2\\chi_{ij}`,
linear in the :math:`a`, as (value, coefficients of :math:`a_{i,m}`, of :math:`a_{j,m}`), and
:func:`maxwell_moments` :math:`\\langle x^kS^{(m)}_{1/2}\\rangle_M`.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import sonine as S
from .symbols import alpha, b1, b2, mu

NMAX = S.NMAX
#: largest Sonine coefficient index K of the homogeneous state (a_2..a_KMAX; moments k <= KMAX)
KMAX = 5
#: largest K of the quadratic (a_{i,m} a_{j,l}) collision moments, for the "products kept" variant
QMAX = 3

_TH = sp.Symbol("theta")  # the ring's symbols
_A = sp.Symbol("A")


def integrate_even(P, d=3):
    """:math:`(\\theta/\\pi^2)^{d/2}\\int d^dV_1d^dV_2e^{-V_1^2-\\theta V_2^2}\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,P` for even radial powers.

    As :func:`derivations.sonine.integrate` (same y moment, hemisphere and Jacobian,
    :func:`derivations.sonine.monomial_groups`); the monomial gives :math:`\\pi` times a rational
    times :math:`(1+\\theta)^{(K+l)/2}\\theta^{-l/2}` for even l (d = 3: :math:`\\sqrt\\pi\\,2\\Gamma(\\frac{l+3}2)`
    times the angular number).  Returns a SymPy expression in theta and A (the odd-l terms cancel: asserted).
    """
    groups = S.monomial_groups(P, d)
    terms = []
    for (K, l), cf in groups.items():
        if not cf:
            continue
        if l % 2 or (K + l) % 2:
            raise AssertionError(f"odd radial power l = {l} survived: {cf}")
        terms += S._to_r2(cf, -l // 2, (K + l) // 2)
    if not terms:
        return sp.S.Zero
    a = max(0, max(-t for _, t, _ in terms))
    b = max(0, max(-e for _, _, e in terms))
    num = S.R2.zero
    for poly, t, e in terms:
        num += poly * S.R2_TH ** (t + a) * (1 + S.R2_TH) ** (e + b)
    core = S.Core(num, a, b).reduced()
    return S.transcendental(0, d) * sp.factor(core.num.as_expr()) / (_TH**core.a * (1 + _TH) ** core.b)


def _restore(expr):
    """theta, A -> b_2/b_1, mu (1 + alpha) (dimensionless results: no b_1 power)."""
    return sp.factor(expr.xreplace({_TH: b2 / b1, _A: mu * (1 + alpha)}))


@lru_cache(maxsize=None)
def lambda_cores(nmax=NMAX, d=3):
    """:math:`T_i\\tilde\\Lambda^p_{ij}` per :math:`n_j\\sigma_{ij}^d\\chi_{ij}`, p < nmax, in (theta, A).

    :math:`-2b_i\\cdot\\frac1{10}\\int\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)f_if_j(-2b_j)
    \\{[(V_1'\\cdot V_2)(V_1'\\cdot\\hat\\sigma)-\\frac13V_1'^2(V_2\\cdot\\hat\\sigma)]S_p(V_1'^2) - (V_1\\to V_1')\\}`
    at b_i = 1 (module docstring); in d dimensions 1/10 -> :math:`1/[(d-1)(d+2)]`, 1/3 -> 1/d,
    :math:`S_p = S^{(p)}_{d/2+1}`.
    """
    v = S._vectors()
    th, A = S._c(S.TH), S._c(S.AA)
    v1s = (S.W + th * S.GG * S.U) * S._c(S.BI)
    v2s = (S.W - S.GG * S.U) * S._c(S.BI)
    v1ps = v1s - A * v["sg"]
    gain = v["v1pv2"] * v1ps - v["v1pv1p"] * v2s * S._c(sp.Rational(1, d))
    loss = v["v1v2"] * v1s - v["v1v1"] * v2s * S._c(sp.Rational(1, d))
    # (-2 b_j) gradient, -2 b_i prefactor, the isotropic 1/10 (d = 3)
    rate = v["sg"] * S._c(1 / (2 * S.shear_trace(d))) * (-2 * th) * S._c(-2)
    xp = S._powers(v["v1pv1p"], nmax - 1)
    x1 = S._powers(v["v1v1"], nmax - 1)
    E = [integrate_even(rate * (gain * xp[r] - loss * x1[r]), d) for r in range(nmax)]
    out = []
    for p in range(nmax):
        Sp = S.sonine_coefficients(p, S.shear_index(d))
        out.append(sp.factor(sum(Sp[r] * E[r] for r in range(p + 1))))
    return tuple(out)


W_SYM = sp.Symbol("w")  # A (1 + theta)/theta - 2, zero in the elastic equal-temperature limit


def lambda_leading(d=3):
    """:math:`u_0` of :func:`lambda_closed_form`: :math:`-3\\pi^{d/2}/[d(d+2)\\Gamma(d/2)]` per :func:`derivations.sonine.transcendental` (0)

    (-2/5 for d = 3, -3/8 for d = 2; found at d = 2..5 and asserted at the generated dimensions).
    """
    dd = sp.Integer(d)
    return sp.nsimplify(-3 * sp.pi ** (dd / 2) / (dd * (dd + 2) * sp.gamma(dd / 2)) / S.transcendental(0, d))


@lru_cache(maxsize=None)
def lambda_closed_form(nmax=NMAX, d=3):
    """Each :math:`T_i\\tilde\\Lambda^p_{ij}` as :math:`\\pi A^{p+1}w^p(u_pw + v_p)`, :math:`w = A(1+\\theta)/\\theta - 2`.

    Found by expanding :func:`lambda_cores` in w (asserted exact for every p < nmax):
    :math:`u_p = u_0(-1)^p\\Gamma(p+\\frac52)/(\\Gamma(\\frac52)p!)` and :math:`v_p = u_p(2p+2)/(2p+3)`, with
    :math:`u_0 = -2/5` in d = 3 and :math:`-3/8` in d = 2 (:func:`lambda_leading`; the p dependence is the
    same in both).  The pi is :func:`derivations.sonine.transcendental` (0, d) (pi for d = 2, 3).
    In the elastic equal-temperature limit :math:`A(1+\\theta) = 2\\theta` (w = 0): every p >= 1 row
    vanishes (Enskog's dense kinetic problem is the dilute one rescaled).  Numerically the form is
    well conditioned (the z = A(1+theta)/theta polynomial cancels up to 1e5 at p = 5).
    Returns ((u_p, v_p), ...).
    """
    out = []
    ref = S.transcendental(0, d)
    for p, e in enumerate(lambda_cores(nmax, d)):
        q = sp.expand(sp.cancel((e / (ref * _A ** (p + 1))).xreplace({_A: (W_SYM + 2) * _TH / (1 + _TH)})))
        poly = sp.Poly(q, W_SYM)
        if q.has(_TH) or poly.degree() != p + 1 or any(poly.coeff_monomial(W_SYM**k) != 0 for k in range(p)):
            raise AssertionError(f"lambda_{p} is not pi A^(p+1) w^p (u w + v): {q}")
        u, v = poly.coeff_monomial(W_SYM ** (p + 1)), poly.coeff_monomial(W_SYM**p)
        want_u = lambda_leading(d) * (-1) ** p * sp.gamma(p + sp.Rational(5, 2)) / (sp.gamma(sp.Rational(5, 2))
                                                                                  * sp.factorial(p))
        assert u == want_u and v == u * sp.Rational(2 * p + 2, 2 * p + 3), (p, u, v)
        out.append((u, v))
    return tuple(out)


def lambda_pair(nmax=NMAX, d=3):
    """:math:`T_i\\tilde\\Lambda^p_{ij}` per :math:`n_j\\sigma_{ij}^d\\chi_{ij}` in (b_1, b_2, mu_21, alpha), p < nmax."""
    return tuple(_restore(e) for e in lambda_cores(nmax, d))


@lru_cache(maxsize=None)
def collisional_moments(nmax=NMAX, d=3):
    """(K1_q, K2_q), q < nmax: :math:`\\int\\Theta(\\hat\\sigma\\cdot g)(\\hat\\sigma\\cdot g)^2\\hat\\sigma_x\\hat\\sigma_y\\,
    V_{kx}V_{ky}S_q(b_kV_k^2)\\,\\Phi_{1,M}\\Phi_{2,M}` for k = 1, 2, at b_1 = 1, in (theta, A).

    Isotropy: xy,xy component = :math:`\\frac1{10}[(\\hat\\sigma\\cdot V)^2 - V^2/3]` (d dimensions:
    :math:`\\frac1{(d-1)(d+2)}[(\\hat\\sigma\\cdot V)^2 - V^2/d]`, :math:`S_q = S^{(q)}_{d/2+1}`).  These are the
    coefficients of :math:`X_{i,q}` (:math:`X_{j,q}`) in the f^(1) part of (22); q = 0 gives the
    ``eta_i`` / ``eta_j`` terms of :func:`derivations.viscosity.collisional_viscosity_pair`.
    """
    v = S._vectors()
    th = S._c(S.TH)
    v1s = (S.W + th * S.GG * S.U) * S._c(S.BI)
    v2s = (S.W - S.GG * S.U) * S._c(S.BI)
    ww = v["sg"] ** 2 * S._c(1 / (2 * S.shear_trace(d)))
    k1 = ww * (v1s**2 - v["v1v1"] * S._c(sp.Rational(1, d)))
    k2 = ww * (v2s**2 - v["v2v2"] * S._c(sp.Rational(1, d)))
    x1 = S._powers(v["v1v1"], nmax - 1)
    x2 = S._powers(th * v["v2v2"], nmax - 1)
    E1 = [integrate_even(k1 * x1[r], d) for r in range(nmax)]
    E2 = [integrate_even(k2 * x2[r], d) for r in range(nmax)]
    out1, out2 = [], []
    for q in range(nmax):
        Sq = S.sonine_coefficients(q, S.shear_index(d))
        out1.append(sp.factor(sum(Sq[r] * E1[r] for r in range(q + 1))))
        out2.append(sp.factor(sum(Sq[r] * E2[r] for r in range(q + 1))))
    return tuple(out1), tuple(out2)


# ------------------------------------------------------------------ stage 4: homogeneous moments
def scalar_index(d=3):
    """Sonine index of the scalar (homogeneous-state) expansion in d dimensions, :math:`d/2 - 1` (1/2; 0 for disks).

    :math:`S^{(m)}_{d/2-1}(bV^2)` are orthogonal under the Maxwellian weight :math:`V^{d-1}dV\\,e^{-bV^2}\\propto
    x^{d/2-1}e^{-x}dx`; :math:`S^{(2)}_{d/2-1} = x^2/2 - (d+2)x/2 + d(d+2)/8` is the polynomial of the
    van Noije-Ernst :math:`a_2` (Granular Matter 1, 57 (1998)).
    """
    return sp.Rational(d, 2) - 1


@lru_cache(maxsize=None)
def scalar_sonine_coefficients(m, d=3):
    """:math:`S^{(m)}_{d/2-1}(x) = \\sum_r s_{m,r}x^r` (Chapman-Cowling (7.51,3), index 1/2 for d = 3)."""
    return S.sonine_coefficients(m, scalar_index(d))


@lru_cache(maxsize=None)
def maxwell_moments(kmax=KMAX, d=3):
    """:math:`M_{k,m} = \\langle x^kS^{(m)}_{d/2-1}(x)\\rangle_M` (x = bV^2), k <= kmax, m <= kmax; m = 0: :math:`\\Gamma(k+d/2)/\\Gamma(d/2)`.

    :math:`\\langle x^r\\rangle_M = \\Gamma(r+d/2)/\\Gamma(d/2)` (a Maxwellian's radial moments; d = 3: 3/2).
    """
    h = sp.Rational(d, 2)
    out = {}
    for k in range(kmax + 1):
        for m in range(kmax + 1):
            c = scalar_sonine_coefficients(m, d)
            out[k, m] = sp.nsimplify(sum(cr * sp.gamma(k + r + h) / sp.gamma(h) for r, cr in enumerate(c)))
    return out


@lru_cache(maxsize=None)
def moment_cores(kmax=KMAX, d=3):
    """Collision moments :math:`W_k = \\int dV_1(b_1V_1^2)^kJ_{12}[f_1^{(0)},f_2^{(0)}]` per :math:`n_1n_2\\sigma^2\\chi`, k = 1..kmax.

    Linear in the Sonine coefficients: for each k the list
    [value, d/da_{1,2}, ..., d/da_{1,kmax}, d/da_{2,2}, ..., d/da_{2,kmax}], each a
    :class:`derivations.sonine.Core` at b_1 = 1 (a frequency: times :math:`b_1^{-1/2}`).  In d
    dimensions per :math:`n_1n_2\\sigma^{d-1}\\chi`, :math:`S^{(m)}_{d/2-1}` (:func:`scalar_sonine_coefficients`).
    """
    v = S._vectors()
    th = S._c(S.TH)
    rate = v["sg"]
    xp = S._powers(v["v1pv1p"], kmax)
    x1 = S._powers(v["v1v1"], kmax)
    x2 = S._powers(th * v["v2v2"], kmax)

    def poly(xs, m):
        return sum((xs[r] * S._c(cr) for r, cr in enumerate(scalar_sonine_coefficients(m, d))), S.SR.zero)

    s1 = [None, None] + [poly(x1, m) for m in range(2, kmax + 1)]
    s2 = [None, None] + [poly(x2, m) for m in range(2, kmax + 1)]
    out = {}
    for k in range(1, kmax + 1):
        dk = rate * (xp[k] - x1[k])
        row = [S.integrate(dk, d)]
        row += [S.integrate(dk * s1[m], d) for m in range(2, kmax + 1)]
        row += [S.integrate(dk * s2[m], d) for m in range(2, kmax + 1)]
        out[k] = row
    return out


def moment_pair(kmax=KMAX, d=3):
    """:func:`moment_cores` as expressions in (b_1, b_2, mu_21, alpha) (times :math:`b_1^{-1/2}`)."""
    return {k: [S._restore(c) for c in row] for k, row in moment_cores(kmax, d).items()}


@lru_cache(maxsize=None)
def quadratic_moment_cores(kmax=QMAX, d=3):
    """Coefficients of :math:`a_{1,m}a_{2,l}` in :math:`W_k` (:func:`moment_cores`), k = 1..kmax, m, l = 2..kmax.

    :math:`f_1f_2 = f_{1,M}f_{2,M}[1+\\sum a_{1,m}S_m][1+\\sum a_{2,l}S_l]`: the moments of (35) are exactly
    quadratic in the coefficients of the truncated distributions; these are the bilinear terms that the
    linear convention drops.  {(k, m, l): Core}.
    """
    v = S._vectors()
    th = S._c(S.TH)
    xp = S._powers(v["v1pv1p"], kmax)
    x1 = S._powers(v["v1v1"], kmax)
    x2 = S._powers(th * v["v2v2"], kmax)

    def poly(xs, m):
        return sum((xs[r] * S._c(cr) for r, cr in enumerate(scalar_sonine_coefficients(m, d))), S.SR.zero)

    out = {}
    for k in range(1, kmax + 1):
        dk = v["sg"] * (xp[k] - x1[k])
        for m in range(2, kmax + 1):
            dm = dk * poly(x1, m)
            for l in range(2, kmax + 1):
                out[k, m, l] = S.integrate(dm * poly(x2, l), d)
    return out
