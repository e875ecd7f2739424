"""The first-Sonine collision integrals for a symbolic dimension d (scalar invariants).

:mod:`derivations.collision` integrates with explicit Cartesian components, one
dimension at a time (that is what generates the d = 2 and d = 3 modules).  Here the
same pair cores are derived once for a *symbolic* d, and their specializations are
checked to equal the component engine exactly at d = 2, 3 (and 4)
(``tests/derivations/test_derivations_in_d_dimensions.py``).

Variables.  With :math:`g = V_1-V_2`, :math:`y = b_1V_1+b_2V_2` (C12), every integrand is
a polynomial in the invariants :math:`y^2`, :math:`y\\cdot\\hat g`, :math:`|g|`,
:math:`u=\\hat\\sigma\\cdot\\hat g` and :math:`w=\\hat\\sigma\\cdot y`:
:math:`V_1 = (y+b_2g)/B`, :math:`\\hat\\sigma\\cdot V_1 = (w+b_2|g|u)/B`, etc.

Integration of a monomial :math:`(y^2)^A(y\\cdot\\hat g)^Cw^Ku^n|g|^p`, in four closed-form steps:

1. y at fixed :math:`\\hat g`, :math:`\\hat\\sigma`: in the frame :math:`e_1=\\hat g`,
   :math:`e_2 = (\\hat\\sigma-u\\hat g)/\\sqrt{1-u^2}` and the d-2 others,
   :math:`y^2 = y_1^2+y_2^2+r^2`, :math:`y\\cdot\\hat g = y_1`, :math:`w = uy_1+\\sqrt{1-u^2}\\,y_2`;
   one-dimensional Gaussian moments for :math:`y_1, y_2` and
   :math:`\\int d^{d-2}y_\\perp r^{2m}e^{-r^2/B} = (\\pi B)^{(d-2)/2}B^m((d-2)/2)_m` (a polynomial in d)
   leave a polynomial in u (only even powers of :math:`\\sqrt{1-u^2}` survive);
2. the hemisphere, :math:`\\int d\\hat\\sigma\\,\\Theta(u)u^n = \\pi^{(d-1)/2}\\Gamma(\\frac{n+1}2)/\\Gamma(\\frac{n+d}2)`
   (:func:`derivations.dimension.hemisphere_scalar_moment`);
3. the direction of g, :math:`\\Omega_d = 2\\pi^{d/2}/\\Gamma(d/2)`;
4. the radial moment :math:`\\int_0^\\infty g^{d-1+p}e^{-\\lambda g^2}dg = \\Gamma(\\frac{p+d}2)/(2\\lambda^{(p+d)/2})`.

With the Jacobian :math:`B^{-d}` and the normalisation :math:`(b_1b_2/\\pi^2)^{d/2}` every
d-th power cancels; what is left is :math:`\\pi^{(d-1)/2}/\\Gamma(d/2)` times a sum whose Gamma
ratios are written with :math:`\\Gamma(\\frac{d+k}2)/\\Gamma(\\frac d2)` = a rising factorial in d,
times :data:`GR` :math:`=\\Gamma(\\frac{d+1}2)/\\Gamma(\\frac d2)` for odd k.

Shear components.  The isotropic rank-4 integrals are reduced to scalars:
:math:`\\int\\varphi_{xy}\\psi_{xy} = \\frac1{2N_d}\\int[\\varphi:\\psi-\\frac1d\\mathrm{tr}\\varphi\\,\\mathrm{tr}\\psi]`
for symmetric :math:`\\varphi,\\psi` (:math:`N_d=(d-1)(d+2)/2`; the :math:`\\tau` and the
:math:`K^{(1)}, K^{(2)}` of (50));
for :math:`\\tilde\\Lambda` (C2), with :math:`\\hat\\sigma_yV_{2x}\\psi_{xy}`, the same combination of
:math:`\\hat\\sigma\\cdot\\psi\\cdot V_2` and :math:`(\\hat\\sigma\\cdot V_2)\\mathrm{tr}\\psi`; and for the
bulk term :math:`K^{(3)}` (:math:`\\hat\\sigma_x\\hat\\sigma_y^2V_{1x}`, symmetric in three indices)
:math:`\\frac1{d(d+2)}\\int\\hat\\sigma\\cdot V_1`.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp
from sympy.polys.rings import ring

from .gaussian import Bi, split_linear_in_cumulants
from .symbols import alpha, b1, b2, c1, c2, mu

#: the dimension, symbolic
d = sp.Symbol("d", positive=True)
#: :math:`\\Gamma(\\frac{d+1}2)/\\Gamma(\\frac d2)` (at d = 3: :math:`2/\\sqrt\\pi`; at d = 2: :math:`\\sqrt\\pi/2`)
GR = sp.Symbol("G_d", positive=True)
PARAMS = (b1, b2, Bi, mu, alpha, c1, c2, d)
DOMAIN = sp.QQ[PARAMS]
R, Y2, YG, GA, U, W = ring("Y2 YG GA U W", DOMAIN)


def _c(e):
    return R(DOMAIN.from_sympy(sp.sympify(e)))


# ------------------------------------------------------------------------- vectors as invariants
_B2, _B1, _BI = _c(b2), _c(b1), _c(Bi)
SV1 = (W + _B2 * GA * U) * _BI  # sigma . V_1
SV2 = (W - _B1 * GA * U) * _BI  # sigma . V_2
V1SQ = (Y2 + 2 * _B2 * GA * YG + _B2**2 * GA**2) * _BI**2
V2SQ = (Y2 - 2 * _B1 * GA * YG + _B1**2 * GA**2) * _BI**2
V1V2 = (Y2 + (_B2 - _B1) * GA * YG - _B1 * _B2 * GA**2) * _BI**2
SG = GA * U  # sigma . g
A1 = _c(mu * (1 + alpha))


def sonine(c, b, v2):
    """First-Sonine factor in d dimensions, :math:`1+\\frac c4[b^2V^4-(d+2)bV^2+\\frac{d(d+2)}4]`, of :math:`V^2` = ``v2``."""
    return R.one + _c(c / 4) * (_c(b**2) * v2**2 - _c((d + 2) * b) * v2 + _c(d * (d + 2) / 4))


def gradient_scalar(c, b, v2):
    """:math:`\\partial_{V_x}\\Phi = e^{-bV^2}V_x\\,q(V^2)`: q, with :math:`q = -2b[1+\\dots]+\\frac c4(4b^2V^2-2(d+2)b)`."""
    return _c(-2 * b) * sonine(c, b, v2) + _c(c / 4) * (_c(4 * b**2) * v2 - _c(2 * (d + 2) * b))


# --------------------------------------------------------------------------------- integration
def _gamma_ratio(k):
    """:math:`\\Gamma(\\frac{d+k}2)/\\Gamma(\\frac d2)` for an integer k >= 0, in d and :data:`GR`."""
    if k % 2 == 0:
        return sp.rf(d / 2, k // 2)
    return GR * sp.rf((d + 1) / 2, (k - 1) // 2)


@lru_cache(maxsize=None)
def _y_moment(A, C, K):
    """y-moment of :math:`(y^2)^A(y\\cdot\\hat g)^Cw^K` at fixed frame, per :math:`\\pi^{d/2}B^{(2A+C+K+d)/2}`.

    Returns {power of u: coefficient (a polynomial in d)}.
    """
    out = {}
    uu = sp.Symbol("uu")
    for a1 in range(A + 1):
        for a2 in range(A - a1 + 1):
            m = A - a1 - a2
            mult = sp.factorial(A) / (sp.factorial(a1) * sp.factorial(a2) * sp.factorial(m))
            for k1 in range(K + 1):
                k2 = K - k1
                e1, e2 = 2 * a1 + C + k1, 2 * a2 + k2
                if e1 % 2 or e2 % 2:
                    continue
                # Gamma((e+1)/2)/sqrt(pi) for y_1 and y_2; perpendicular: ((d-2)/2)_m
                mom = (sp.gamma(sp.Rational(e1 + 1, 2)) * sp.gamma(sp.Rational(e2 + 1, 2)) / sp.pi) * sp.rf((d - 2) / 2, m)
                poly = sp.expand(mult * sp.binomial(K, k1) * mom * uu**k1 * (1 - uu**2) ** (k2 // 2))
                for (j,), cf in sp.Poly(poly, uu).terms():
                    out[j] = out.get(j, 0) + cf
    return {j: sp.expand(v) for j, v in out.items() if v != 0}


def integrate(P):
    """Normalised :math:`\\int d^dV_1d^dV_2\\,(b_1b_2/\\pi^2)^{d/2}e^{-b_1V_1^2-b_2V_2^2}\\int d\\hat\\sigma\\,\\Theta(u)\\,P`.

    P is a ring polynomial in the invariants.  Returns a SymPy expression in b_1, b_2, d, GR
    and the other parameters: :math:`\\pi^{(d-1)/2}/\\Gamma(d/2)` times a sum of rational terms
    (with :math:`\\sqrt\\pi` where the hemisphere moment has an even power).
    """
    iA, iC, iP, iN, iK = (R.gens.index(v) for v in (Y2, YG, GA, U, W))
    B, lam = sp.symbols("B lambda", positive=True)
    groups = {}
    for monom, coeff in P.terms():
        A, C, p, n, K = monom[iA], monom[iC], monom[iP], monom[iN], monom[iK]
        ym = _y_moment(A, C, K)
        if not ym:
            continue
        fac = sp.S.Zero
        for j, cf in ym.items():
            nn = n + j
            # hemisphere Gamma((nn+1)/2)/Gamma((nn+d)/2) times radial Gamma((p+d)/2), per 1/Gamma(d/2)
            fac += cf * sp.gamma(sp.Rational(nn + 1, 2)) * _gamma_ratio(p) / _gamma_ratio(nn)
        key = (2 * A + C + K, p)
        groups[key] = groups.get(key, 0) + DOMAIN.to_sympy(coeff) * fac
    total = sp.S.Zero
    for (kb, p), c in groups.items():
        total += c * B ** sp.Rational(kb, 2) * lam ** sp.Rational(-p, 2)
    total = total.subs({Bi: 1 / B}).subs({lam: b1 * b2 / B}).subs({B: b1 + b2})
    return total  # times PREFACTOR


#: the common factor of every integral: pi^{(d-1)/2}/Gamma(d/2) (1/2 from the radial moment times 2 of Omega_d)
PREFACTOR = sp.pi ** ((d - 1) / 2) / sp.gamma(d / 2)


def split_cumulants(P):
    """(P_0, P_1, P_2) with P = P_0 + c_1P_1 + c_2P_2, products of cumulants dropped."""
    return split_linear_in_cumulants(P, R, DOMAIN, (PARAMS.index(c1), PARAMS.index(c2)))


def _triple(P, factor):
    """(value, d/dc_1, d/dc_2) of the normalised integral of P, times ``factor`` (PREFACTOR left out)."""
    return tuple(sp.factor(sp.together(factor * integrate(part))) for part in split_cumulants(P))


# ------------------------------------------------------------------------------------- the pair cores
ND2 = (d - 1) * (d + 2)  # 2 N_d
S1, S2 = sonine(c1, b1, V1SQ), sonine(c2, b2, V2SQ)
SONINE_PAIR = S1 + S2 - R.one
DE = -2 * A1 * SG * SV1 + A1**2 * SG**2  # V_1'^2 - V_1^2


@lru_cache(maxsize=None)
def cooling_rate_pair():
    """:func:`derivations.homogeneous.cooling_rate_pair` for symbolic d, per :data:`PREFACTOR`."""
    return _triple(SG * DE * SONINE_PAIR, -2 * b1 / d)


@lru_cache(maxsize=None)
def fourth_moment_pair():
    """:func:`derivations.homogeneous.fourth_moment_pair` for symbolic d, per :data:`PREFACTOR`."""
    return _triple(SG * (2 * V1SQ * DE + DE**2) * SONINE_PAIR, 1)


@lru_cache(maxsize=None)
def cumulant_equation_pair():
    """:func:`derivations.homogeneous.cumulant_equation_pair` for symbolic d, per :data:`PREFACTOR`."""
    z0, zi, zj = cooling_rate_pair()
    w0, wi, wj = fourth_moment_pair()
    k = (2 * b1) ** 2 / (2 * d * (d + 2))
    return tuple(sp.factor(sp.together(e)) for e in (k * w0 + z0, k * wi + z0 / 2 + zi, k * wj + zj))


_D = _c(d)


def _psi_contractions(phi_dot_v1, phi_dot_v1p_sq, vsq):
    """d times [phi:psi - tr(phi) tr(psi)/d] for phi = vv and psi = V_1'V_1' - V_1V_1 (the ring has no 1/d).

    ``phi_dot_v1`` = v.V_1, ``phi_dot_v1p_sq`` = (v.V_1')^2, ``vsq`` = v^2.
    """
    return _D * (phi_dot_v1p_sq - phi_dot_v1**2) - vsq * DE


@lru_cache(maxsize=None)
def tau_first_slot_pair():
    """:func:`derivations.viscosity.tau_first_slot_pair` for symbolic d, per :data:`PREFACTOR`."""
    v1v1p = V1SQ - A1 * SG * SV1  # V_1 . V_1'
    core = SG * _psi_contractions(V1SQ, v1v1p**2, V1SQ) * S2
    return _triple(core, -4 * b1**2 / (d * ND2))


@lru_cache(maxsize=None)
def tau_second_slot_pair():
    """:func:`derivations.viscosity.tau_second_slot_pair` for symbolic d, per :data:`PREFACTOR`."""
    v2v1p = V1V2 - A1 * SG * SV2  # V_2 . V_1'
    core = SG * _psi_contractions(V1V2, v2v1p**2, V2SQ) * S1
    return _triple(core, -4 * b1**2 * mu / (1 - mu) / (d * ND2))


@lru_cache(maxsize=None)
def lambda_pair():
    """:func:`derivations.viscosity.lambda_pair` for symbolic d, per :data:`PREFACTOR`."""
    s_v1p = SV1 - A1 * SG  # sigma . V_1'
    v1p_v2 = V1V2 - A1 * SG * SV2  # V_1' . V_2
    j2 = s_v1p * v1p_v2 - SV1 * V1V2  # sigma . psi . V_2
    j1 = SV2 * DE  # (sigma . V_2) tr psi
    core = SG * (_D * j2 - j1) * S1 * gradient_scalar(c2, b2, V2SQ)
    return _triple(core, -2 * b1 / (d * ND2))


@lru_cache(maxsize=None)
def pressure_pair():
    """:func:`derivations.viscosity.pressure_pair` for symbolic d, per :data:`PREFACTOR`."""
    return _triple(SG**2 * SONINE_PAIR, 1 / (2 * d))


@lru_cache(maxsize=None)
def contact_average_pair():
    """:func:`derivations.viscosity.contact_average_pair` (C9) for symbolic d, per :data:`PREFACTOR`.

    No collision direction here: :func:`integrate` includes :math:`\\int d\\hat\\sigma\\,\\Theta(u) = \\pi^{d/2}/\\Gamma(d/2)`,
    divided out.
    """
    return _triple(GA * SONINE_PAIR, sp.gamma(d / 2) / sp.pi ** (d / 2))


@lru_cache(maxsize=None)
def collisional_viscosity_pair():
    """:func:`derivations.viscosity.collisional_viscosity_pair` for symbolic d, per :data:`PREFACTOR`."""
    w = SG**2
    k1 = _triple(w * (_D * SV1**2 - V1SQ) * S2, 2 * b1**2 * mu / (d * ND2))
    k2 = _triple(w * (_D * SV2**2 - V2SQ) * S1, 2 * b2**2 * (1 - mu) / (d * ND2))
    k3 = _triple(w * SV1 * gradient_scalar(c1, b1, V1SQ) * S2, sp.Rational(-1, 2) / (d * (d + 2)))
    return {"eta_i": k1, "eta_j": k2, "bulk": k3}


def at(expr, dim):
    """A symbolic-d result (times :data:`PREFACTOR`) at an integer dimension."""
    dim = sp.Integer(dim)
    gr = sp.gamma((dim + 1) / 2) / sp.gamma(dim / 2)
    return (PREFACTOR * sp.sympify(expr)).subs({GR: gr}).subs(d, dim)


# ------------------------------------------------------------------------------- one species, any d
def _same(coeffs, c):
    v, di, dj = coeffs
    sub = {b1: sp.Rational(1, 2), b2: sp.Rational(1, 2), mu: sp.Rational(1, 2)}  # T = m = 1
    return (sp.sympify(v) + (sp.sympify(di) + sp.sympify(dj)) * c).xreplace(sub)


@lru_cache(maxsize=None)
def monodisperse():
    """One species, any d: (c(alpha), zeta*(alpha, chi, c), eta*(alpha, phi, chi, kappa, c), p*(alpha, phi, chi)).

    The same combination as :func:`derivations.monodisperse.reduced_viscosity`, with
    :math:`\\nu = \\sqrt\\pi n\\sigma^{d-1}v_0`, :math:`v_0 = 2` (T = m = 1) and :math:`n\\sigma^d = \\phi/v_d`.
    Expressions in d and :data:`GR` (PREFACTOR included).
    """
    phi, chi, kappa, c = sp.symbols("phi chi kappa c", real=True)
    pre = PREFACTOR
    vd = sp.pi ** (d / 2) / (2**d * sp.gamma(d / 2 + 1))
    nsd = phi / vd
    eq = _same(cumulant_equation_pair(), c)
    cval = sp.factor(sp.solve(sp.expand(eq), c)[0])
    nu_n = 2 * sp.sqrt(sp.pi)
    zeta = chi * pre * _same(cooling_rate_pair(), c) / nu_n
    tau = chi * pre * (_same(tau_first_slot_pair(), c) + _same(tau_second_slot_pair(), c)) / nu_n
    lam = chi * nsd * pre * _same(lambda_pair(), c)
    eta_k = (1 - lam) / (tau - (1 + kappa) * zeta / 2)
    ec = collisional_viscosity_pair()
    k_eta = pre * (_same(ec["eta_i"], c) + _same(ec["eta_j"], c))
    k_bulk = pre * _same(ec["bulk"], c)
    eta_c = chi * (1 + alpha) * (nsd * k_eta * eta_k + sp.Rational(1, 2) * nsd**2 * nu_n * k_bulk)
    p = 1 + sp.Rational(1, 2) * (1 + alpha) * chi * nsd * pre * _same(pressure_pair(), c)
    return cval, zeta, eta_k + eta_c, p, (phi, chi, kappa, c)


def engine_results(dim):
    """The component engine's pair cores at an integer dimension: {name: (value, d/dc_i, d/dc_j)} (the reference)."""
    from . import homogeneous as H
    from . import viscosity as V

    ec = V.collisional_viscosity_pair(dim)
    return {
        "cooling_rate_pair": H.cooling_rate_pair(dim),
        "fourth_moment_pair": H.fourth_moment_pair(dim),
        "cumulant_equation_pair": H.cumulant_equation_pair(dim),
        "tau_first_slot_pair": V.tau_first_slot_pair(dim),
        "tau_second_slot_pair": V.tau_second_slot_pair(dim),
        "lambda_pair": V.lambda_pair(dim),
        "pressure_pair": V.pressure_pair(dim),
        "contact_average_pair": V.contact_average_pair(dim),
        "eta_i": ec["eta_i"], "eta_j": ec["eta_j"], "bulk": ec["bulk"],
    }


def symbolic_results():
    """The symbolic-d pair cores (per :data:`PREFACTOR`), keyed as :func:`engine_results`."""
    ec = collisional_viscosity_pair()
    return {
        "cooling_rate_pair": cooling_rate_pair(),
        "fourth_moment_pair": fourth_moment_pair(),
        "cumulant_equation_pair": cumulant_equation_pair(),
        "tau_first_slot_pair": tau_first_slot_pair(),
        "tau_second_slot_pair": tau_second_slot_pair(),
        "lambda_pair": lambda_pair(),
        "pressure_pair": pressure_pair(),
        "contact_average_pair": contact_average_pair(),
        "eta_i": ec["eta_i"], "eta_j": ec["eta_j"], "bulk": ec["bulk"],
    }

