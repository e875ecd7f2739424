"""What the code generator emits for the Sonine-order modules: ``sonine``, ``sonine_enskog``.

The matrix elements of :mod:`derivations.sonine` and the Enskog and homogeneous-state
terms of :mod:`derivations.sonine_enskog`, rendered by :mod:`derivations.codegen` (its
printers, CSE, the float and the 50-digit mpmath renderings, one manifest).  The float
rendering imports ``sqrt`` and ``pi`` from NumPy: every generated function accepts arrays
(the solver :mod:`granvisc.sonine` is vectorized over parameter points) as well as floats.

Dimensions.  Each module is generated for d = 3 (``sonine``, ``sonine_enskog``: hard spheres, the
seed paper) and for d = 2 (``sonine_d2``, ``sonine_enskog_d2``: hard disks) from the same
derivations (their ``d`` argument), with the same function names, arguments, ``OUTPUTS`` and
prefactor conventions; only the factors left out change: :math:`\\sigma_{ij}^2\\to\\sigma_{ij}^{d-1}`
(collision frequencies), :math:`\\sigma_{ij}^3\\to\\sigma_{ij}^d` (collisional transfer).

Numerical form.  A pair core is :math:`\\sqrt\\pi\\sqrt{1+\\theta}\\,\\theta^{-1/2}b_i^{-1/2}\\,
N(\\theta,A)/[\\theta^a(1+\\theta)^b]` (:class:`derivations.sonine.Core`), with
:math:`\\theta = b_j/b_i` and :math:`A = \\mu_{ji}(1+\\alpha_{ij})`; N is written as a Horner
polynomial in A whose coefficients are Horner polynomials in theta.
"""

from __future__ import annotations

from functools import partial

import sympy as sp

from . import sonine as S
from . import sonine_enskog as SE
from .codegen import Function, Module
from .symbols import alpha, b1, b2, mu

#: largest order of the one-species elastic table (Pekeris-Alterman check needs > NMAX)
NMAX_ELASTIC = 8

THETA, A_, OPT, PRE = sp.symbols("theta A opt pre", positive=True)
MU_IJ = sp.Symbol("mu_ij", positive=True)
#: what every pair-core function computes first: theta = b_j/b_i, A = mu_ji (1 + alpha), opt = 1 + theta and
#: the prefactor sqrt(pi) sqrt(1 + theta) theta^(-1/2) b_i^(-1/2) of a core (derivations.sonine.Core)
CORE_PRELUDE = (("theta", b2 / b1), ("A", mu * (1 + alpha)), ("opt", 1 + THETA),
                ("pre", sp.sqrt(sp.pi) * sp.sqrt(OPT / THETA) / sp.sqrt(b1)))
PAIR_ARGS = ((b1, "b_i"), (b2, "b_j"), (mu, "mu_ji"), (MU_IJ, "mu_ij"), (alpha, "alpha"))
PAIR_DOC = """
    Parameters
    ----------
    b_i, b_j : float or ndarray
        Gaussian widths :math:`b = m/(2T)` of species i and j [1/velocity^2].
    mu_ji, mu_ij : float or ndarray
        :math:`\\\\mu_{ji} = m_j/(m_i+m_j)` and :math:`\\\\mu_{ij} = 1-\\\\mu_{ji}` (passed, not subtracted) [-].
    alpha : float or ndarray
        Restitution coefficient :math:`\\\\alpha_{ij}` [-]."""


def _horner_in_a(num):
    """N(theta, A) as a Horner polynomial in A whose coefficients are Horner polynomials in theta (THETA, A_)."""
    th, a_ = sp.Symbol("theta"), sp.Symbol("A")
    poly = sp.Poly(num, a_)
    out = sp.S.Zero
    for c in poly.all_coeffs():
        c = sp.horner(sp.expand(c), wrt=th) if c.has(th) else c
        out = out * A_ + c.xreplace({th: THETA})
    return out


def _horner(core: S.Core):
    """N(theta, A)/(theta^a opt^b) with N Horner in A (coefficients Horner in theta); opt = 1 + theta."""
    den = THETA**core.a * OPT**core.b
    return PRE * _horner_in_a(core.num.as_expr()) / den


def _sigma(d, power3):
    """The docstrings' sigma_ij power: ``power3`` in d = 3 (2: frequencies, 3: transfer), d - 1 or d otherwise."""
    p = power3 - 3 + d
    return f"sigma_ij^{p}" if p != 1 else "sigma_ij"


def sonine_functions(d=3):
    """The functions of ``sonine`` (d = 3) and ``sonine_d2`` (d = 2)."""
    n = S.NMAX
    T1, T2 = S.tau_cores(n, d)
    pair_out = tuple(_horner(T1[p][q]) for p in range(n) for q in range(n))
    pair_out += tuple(_horner(T2[p][q]) * mu / MU_IJ for p in range(n) for q in range(n))
    selfm = S.tau_self(n, d)
    self_out = tuple(sp.horner(sp.expand(selfm[p][q] * sp.sqrt(b1) / sp.sqrt(2 * sp.pi)), wrt=alpha) * PRE
                     for p in range(n) for q in range(n))
    norms = S.norms(n, d)
    dil = S.dilation_matrix(n, d)
    el = S.one_species_elastic(NMAX_ELASTIC, d)
    s2, sii = _sigma(d, 2), _sigma(d, 2).replace("ij", "ii")
    el_out = tuple(sp.nsimplify(el[p][q] / sp.sqrt(2 * sp.pi)) * sp.sqrt(2 * sp.pi)
                   for p in range(NMAX_ELASTIC) for q in range(NMAX_ELASTIC))
    return _named([
        Function(
            "tau_pair", PAIR_ARGS, pair_out,
            f"Pair cores (T1, T2) of the Sonine-order shear matrix per n_j {s2} chi_ij, Maxwellian references.\n\n"
            f"    Returns a tuple of 2 N^2 values, N = {n}: T1[p][q] at index p*N + q (first slot, the\n"
            f"    J_ij[h_i, f_j] part of tau_ii^pq), then T2[p][q] at N^2 + p*N + q (second slot, tau_ij^pq);\n"
            f"    derivations.sonine.tau_first_slot_pair / tau_second_slot_pair.\n{PAIR_DOC}",
            prelude=CORE_PRELUDE,
        ),
        Function(
            "tau_self", ((b1, "b"), (alpha, "alpha")), self_out,
            f"Self-collision part of tau_ii^pq per n_i {sii} chi_ii (both slots, theta = 1, mu = 1/2).\n\n"
            f"    Returns N^2 = {n * n} values, index p*N + q (derivations.sonine.tau_self).\n\n"
            "    Parameters\n    ----------\n    b : float or ndarray\n        m/(2T) [1/velocity^2].\n"
            "    alpha : float or ndarray\n        alpha_ii [-].",
            prelude=(("pre", sp.sqrt(2 * sp.pi) / sp.sqrt(b1)),),
        ),
        Function(
            "norms", (), tuple(norms[p][p] for p in range(n)),
            "Diagonal of (1/(n T^2)) int m^2 V_x^2 V_y^2 S_p S_q f_M (orthogonal; derivations.sonine.norms).",
        ),
        Function(
            "dilation", (), tuple(dil[p][q] for p in range(n) for q in range(n)),
            "(1/(n T^2)) int m V_x V_y S_p V.d/dV (f_M m V_x V_y S_q), index p*N + q\n"
            "    (derivations.sonine.dilation_matrix).",
        ),
        Function(
            "elastic_one_species", (), el_out,
            f"tau^pq of one elastic species at b = m/(2T) = 1, per n {s2.replace('_ij', '')}, p, q < {NMAX_ELASTIC}, index\n"
            f"    p*{NMAX_ELASTIC} + q (derivations.sonine.one_species_elastic; exact numbers).",
        ),
    ], n)


MODULE_DOC = "Sonine-order matrix elements of the shear-viscosity problem (dilute, Maxwellian references)."
ENSKOG_DOC = ("Enskog shift terms at Sonine order N and the homogeneous-state moments with Sonine coefficients "
              "a_2..a_K\n(derivations/sonine_enskog.py).")


ENSKOG_PAIR_DOC = """
    Parameters
    ----------
    b_i, b_j : float or ndarray
        Gaussian widths :math:`b = m/(2T)` of species i and j [1/velocity^2].
    mu_ji : float or ndarray
        :math:`\\\\mu_{ji} = m_j/(m_i+m_j)` [-].
    alpha : float or ndarray
        Restitution coefficient :math:`\\\\alpha_{ij}` [-]."""


def _even_horner(expr):
    """pi N(theta, A)/(theta^a (1+theta)^b) of derivations.sonine_enskog as PRE * Horner(A; Horner(theta)) / den."""
    th = sp.Symbol("theta")
    e = sp.factor(expr / sp.pi)
    if e == 0:
        return sp.S.Zero
    num, den = sp.fraction(sp.together(e))
    return PRE * _horner_in_a(sp.expand(num)) / den.xreplace({th: THETA, 1 + th: OPT})


def enskog_functions(d=3):
    """The functions of ``sonine_enskog`` (d = 3) and ``sonine_enskog_d2`` (d = 2)."""
    n, K = S.NMAX, SE.KMAX
    W_ = sp.Symbol("w", real=True)
    lam = tuple(PRE * A_ ** (p + 1) * W_**p * (u * W_ + v) for p, (u, v) in enumerate(SE.lambda_closed_form(n, d)))
    k1, k2 = SE.collisional_moments(n, d)
    if any(e != 0 for e in k1[1:] + k2[1:]):  # derivations.sonine_enskog: only X_{i,0} enters (22)
        raise AssertionError(f"collisional transfer: higher Sonine moments do not vanish: {k1}, {k2}")
    W = SE.moment_cores(K, d)
    mom = tuple(_horner(c) for k in range(1, K + 1) for c in W[k])
    M = SE.maxwell_moments(K, d)
    width = 1 + 2 * (K - 1)
    Q, KQ = SE.quadratic_moment_cores(SE.QMAX, d), SE.QMAX
    s2, s3 = _sigma(d, 2), _sigma(d, 3)
    sidx = "1/2" if d == 3 else str(SE.scalar_index(d))
    quad = tuple(_horner(Q[k, mm, l]) for k in range(1, KQ + 1) for mm in range(2, KQ + 1) for l in range(2, KQ + 1))
    pair_args = ((b1, "b_i"), (b2, "b_j"), (mu, "mu_ji"), (alpha, "alpha"))
    doc_args = ENSKOG_PAIR_DOC
    return _named([
        Function(
            "lambda_sonine", pair_args, lam,
            f"T_i Lambda~^p_ij per n_j {s3} chi_ij, p < {n}: the shift term (C2) projected on V_xV_y S_p\n"
            f"    (derivations.sonine_enskog.lambda_pair; p = 0 is (49)/(C6), granvisc._generated.pairs.lambda_pair),\n"
            f"    in the closed form pi A^(p+1) w^p (u_p w + v_p), w = A (1 + theta)/theta - 2\n"
            f"    (derivations.sonine_enskog.lambda_closed_form).\n{doc_args}",
            prelude=(("A", mu * (1 + alpha)), ("w", A_ * (b1 + b2) / b2 - 2), ("pre", S.transcendental(0, d))),
        ),
        Function(
            "moments_sonine", pair_args, mom,
            f"Collision moments int (b_i V^2)^k J_ij[f_i, f_j] per n_i n_j {s2} chi_ij, k = 1..{K}, linear in\n"
            f"    the Sonine coefficients a_m of f^(0) = f_M [1 + sum_m a_m S^(m)_({sidx})(b V^2)], m = 2..{K}.\n\n"
            f"    Returns {K} x {width} values, index (k - 1)*{width} + r: r = 0 the Maxwellian value, r = m - 1\n"
            f"    the coefficient of a_(i,m), r = {K - 1} + m - 1 that of a_(j,m)\n"
            f"    (derivations.sonine_enskog.moment_cores).\n{doc_args}",
            prelude=CORE_PRELUDE,
        ),
        Function(
            "moments_quadratic", pair_args, quad,
            f"Coefficients of a_(i,m) a_(j,l) in the collision moments of moments_sonine, k = 1..{KQ}, m, l = 2..{KQ};\n"
            f"    index (k - 1)*{(KQ - 1) ** 2} + (m - 2)*{KQ - 1} + (l - 2) (derivations.sonine_enskog.quadratic_moment_cores).\n"
            f"{doc_args}",
            prelude=CORE_PRELUDE,
        ),
        Function(
            "maxwell_moments", (), tuple(M[k, m] for k in range(K + 1) for m in range(K + 1)),
            f"<x^k S^(m)_({sidx})(x)>_M, x = b V^2, k, m <= {K}, index k*{K + 1} + m\n"
            f"    (derivations.sonine_enskog.maxwell_moments; exact rationals).",
        ),
    ], n)


def _named(fns, n):
    """The functions with their output names set (the index formulas of their docstrings, as names)."""
    K, KQ = SE.KMAX, SE.QMAX
    pq = [(p, q) for p in range(n) for q in range(n)]
    names = {
        "tau_pair": tuple(f"T{slot}_{p}_{q}" for slot in (1, 2) for p, q in pq),
        "tau_self": tuple(f"tau_{p}_{q}" for p, q in pq),
        "norms": tuple(f"N_{p}" for p in range(n)),
        "dilation": tuple(f"D_{p}_{q}" for p, q in pq),
        "elastic_one_species": tuple(f"tau_{p}_{q}" for p in range(NMAX_ELASTIC) for q in range(NMAX_ELASTIC)),
        "lambda_sonine": tuple(f"lam_{p}" for p in range(n)),
        "moments_sonine": tuple(f"W{k}_" + ("maxwell" if r == 0 else f"a_i{r + 1}" if r < K else f"a_j{r - K + 2}")
                                for k in range(1, K + 1) for r in range(1 + 2 * (K - 1))),
        "moments_quadratic": tuple(f"Q{k}_a_i{m}_a_j{l}" for k in range(1, KQ + 1) for m in range(2, KQ + 1)
                                   for l in range(2, KQ + 1)),
        "maxwell_moments": tuple(f"M_{k}_{m}" for k in range(K + 1) for m in range(K + 1)),
    }
    for f in fns:
        f.names = names[f.name]
    return fns


def _dimension_constant(d):
    return "" if d == 3 else f"#: the dimension (2: hard disks)\nDIMENSION = {d}\n"


def sonine_constants(d=3) -> str:
    """Module constants of ``granvisc/_generated/sonine.py`` (``sonine_d2.py``: DIMENSION = 2 too)."""
    return (f"#: Sonine orders of tau_pair, tau_self, norms, dilation (p, q < NMAX)\nNMAX = {S.NMAX}\n"
            f"#: orders of elastic_one_species\nNMAX_ELASTIC = {NMAX_ELASTIC}\n" + _dimension_constant(d))


def enskog_constants(d=3) -> str:
    """Module constants of ``granvisc/_generated/sonine_enskog.py`` (``sonine_enskog_d2.py``: DIMENSION = 2 too)."""
    return (f"#: Sonine orders of lambda_sonine (p < NMAX)\nNMAX = {S.NMAX}\n"
            f"#: largest Sonine coefficient a_K of moments_sonine (moments k = 1..KMAX)\nKMAX = {SE.KMAX}\n"
            f"#: largest K of moments_quadratic\nQMAX = {SE.QMAX}\n" + _dimension_constant(d))


MODULE_DOC_D2 = ("Sonine-order matrix elements of the shear-viscosity problem for hard disks (d = 2; dilute, "
                 "Maxwellian references).")
ENSKOG_DOC_D2 = ("Enskog shift terms at Sonine order N and the homogeneous-state moments with Sonine coefficients "
                 "a_2..a_K\nfor hard disks, d = 2 (derivations/sonine_enskog.py).")


def module(kind: str, dimension: int) -> Module:
    """The Sonine-order :class:`derivations.codegen.Module` ``kind`` ("sonine" or "sonine_enskog") at ``dimension``.

    d = 3: ``sonine``, ``sonine_enskog``; d = 2: ``sonine_d2``, ``sonine_enskog_d2``.
    """
    d = dimension
    if kind == "sonine":
        doc = MODULE_DOC if d == 3 else MODULE_DOC_D2
        make, consts = partial(sonine_functions, d), partial(sonine_constants, d)
    elif kind == "sonine_enskog":
        doc = ENSKOG_DOC if d == 3 else ENSKOG_DOC_D2
        make, consts = partial(enskog_functions, d), partial(enskog_constants, d)
    else:
        raise ValueError(f"kind must be 'sonine' or 'sonine_enskog', got {kind!r}")
    return Module(kind if d == 3 else f"{kind}_d{d}", doc, make, "numpy", consts)
