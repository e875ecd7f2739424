"""The seed paper's printed formulas, transcribed, for the derived-vs-printed checks.

Transcribed from the OCR text of Garzo & Montanero, PRE 67, 021204 (2003)
(``shared/seeds``) as cleaned in ``shared/notes/equations.md``.  They are
*not* used by the library; :mod:`tests.test_derived_vs_printed` compares each
with its derivation (``simplify(derived - printed) == 0``), and
``derivations/NOTES.md`` records where they disagree and why.

Binary-mixture symbols come from :mod:`derivations.binary`; :math:`\\theta_i`
is written :math:`m_iv_0^2/(2T_i)` with :math:`v_0` left free (it must cancel).
"""

import sympy as sp

from .binary import ALPHA, CHI, C_, M, N, T, sigma
from .symbols import T1, T2, c1, c2, m1, m2, v0

pi = sp.pi


def theta(i):
    return M[i] * v0**2 / (2 * T[i])


def mu(i, j):
    """:math:`\\mu_{ij} = m_i/(m_i+m_j)`."""
    return M[i] / (M[i] + M[j])


def C6_lambda(i, j):
    """(C6) :math:`\\tilde\\Lambda_{ij}`."""
    a = ALPHA[(i, j)]
    return (
        -sp.Rational(2, 15) * pi * M[i] * N[j] / T[i] ** 2 * CHI[(i, j)] * sigma(i, j) ** 3 * mu(j, i) * (1 + a)
        * (mu(j, i) * (3 * a - 1) * (T[i] / M[i] + T[j] / M[j]) - 4 * (T[i] - T[j]) / (M[i] + M[j]))
    )


def C7_tau_self(i):
    """First term of (C7): the self-collision part of :math:`\\tau_{ii}`."""
    a = ALPHA[(i, i)]
    return (
        sp.Rational(16, 5) * sp.sqrt(pi * T[i] / M[i]) * N[i] * sigma(i, i) ** 2 * CHI[(i, i)]
        * (1 - (1 - a) ** 2 / 4) * (1 - C_[i] / 64)
    )


def C7_tau_cross(i, j):
    """Second term of (C7): the part of :math:`\\tau_{ii}` from collisions with species j."""
    a = ALPHA[(i, j)]
    ti, tj = theta(i), theta(j)
    s = ti + tj
    bracket = (
        6 * ti**-2 * (mu(i, j) * tj - mu(j, i) * ti) * s ** sp.Rational(-1, 2)
        + sp.Rational(3, 2) * mu(j, i) * ti**-2 * sp.sqrt(s) * (3 - a)
        + 5 * ti**-1 * s ** sp.Rational(-1, 2)
        + C_[j] / 16
        * (2 * tj * (12 * mu(j, i) + 9 * mu(i, j) - 10) - ti * (5 - 6 * mu(j, i)) - sp.Rational(3, 2) * mu(j, i) * (3 - a) * s)
        / s ** sp.Rational(5, 2)
    )
    return (
        sp.Rational(8, 15) * sp.sqrt(pi) * N[j] * sigma(i, j) ** 2 * mu(j, i) * CHI[(i, j)] * v0 * (1 + a)
        * ti ** sp.Rational(3, 2) * tj ** sp.Rational(-1, 2) * bracket
    )


def C8_tau(i, j):
    """(C8) :math:`\\tau_{ij}`, i != j."""
    a = ALPHA[(i, j)]
    ti, tj = theta(i), theta(j)
    s = ti + tj
    bracket = (
        6 * tj**-2 * (mu(i, j) * tj - mu(j, i) * ti) * s ** sp.Rational(-1, 2)
        + sp.Rational(3, 2) * mu(j, i) * tj**-2 * sp.sqrt(s) * (3 - a)
        - 5 * tj**-1 * s ** sp.Rational(-1, 2)
        + C_[i] / 16
        * (2 * ti * (10 - 12 * mu(i, j) - 9 * mu(j, i)) + tj * (5 - 6 * mu(i, j)) - sp.Rational(3, 2) * mu(j, i) * (3 - a) * s)
        / s ** sp.Rational(5, 2)
    )
    return (
        sp.Rational(8, 15) * sp.sqrt(pi) * N[j] * sigma(i, j) ** 2 * mu(j, i) ** 2 / mu(i, j) * CHI[(i, j)] * v0 * (1 + a)
        * ti ** sp.Rational(3, 2) * tj ** sp.Rational(-1, 2) * bracket
    )


def C14_A(i, j):
    """(C14) :math:`A_{ij}`, i != j."""
    ti, tj = theta(i), theta(j)
    s = ti + tj
    return (
        2 / sp.sqrt(pi) * N[i] * N[j] * v0 * sp.sqrt(s / (ti * tj))
        * (1 - C_[i] / 16 * (tj / s) ** 2 - C_[j] / 16 * (ti / s) ** 2)
    )


def C15_A(i):
    """(C15)-(C16) :math:`A_{ii}`."""
    return 4 / sp.sqrt(pi) * N[i] ** 2 * sp.sqrt(T[i] / M[i]) * (1 - C_[i] / 32)


def eq36_pressure():
    """(36) the pressure of the binary mixture."""
    kin = N[1] * T[1] + N[2] * T[2]
    col = sum(
        sp.Rational(2, 3) * pi * sigma(i, j) ** 3 * CHI[(i, j)] * N[i] * N[j] * mu(j, i) * (1 + ALPHA[(i, j)]) * T[i]
        for i in (1, 2)
        for j in (1, 2)
    )
    return kin + col


def eq50_eta_c(eta_k):
    """(50) :math:`\\eta^c` given the partial kinetic viscosities ``eta_k = {1: ..., 2: ...}``."""
    out = 0
    for i in (1, 2):
        for j in (1, 2):
            mi, mj, Ti, Tj = M[i], M[j], T[i], T[j]
            out += (
                sp.Rational(4, 15) * pi * sigma(i, j) ** 3 * CHI[(i, j)] * (1 + ALPHA[(i, j)]) * N[j] * mu(j, i)
                * (
                    eta_k[i]
                    + mi * N[i] * sigma(i, j) * sp.sqrt((mi * Tj + mj * Ti) / (2 * pi * mi * mj))
                    * (1 - C_[i] / 8 * (mj * Ti / (mi * Tj + mj * Ti)) ** 2)
                )
            )
    return out


def zeta_maxwell(i, j):
    """Pair term of :math:`\\zeta_i` with Maxwellians (c = 0), per ``shared/notes/equations.md``.

    Not printed in the seed (cited from Garzo & Dufty 1999); the notes' form,
    checked there by Monte Carlo.
    """
    a = ALPHA[(i, j)]
    ti, tj = theta(i), theta(j)
    return (
        sp.Rational(4, 3) * sp.sqrt(pi) * v0 * N[j] * sigma(i, j) ** 2 * CHI[(i, j)] * mu(j, i) * (1 + a)
        * sp.sqrt((ti + tj) / (ti * tj)) * (2 - mu(j, i) * (1 + a) * (1 + ti / tj))
    )


# --------------------------------------------------------------------------- limits
def eq53_tau_elastic(i, j, Tg):
    """(53) elastic collision frequencies :math:`\\tau_{ij}` (all T_i = T)."""
    out = 0
    for l in (1, 2):
        out += (
            sp.Rational(16, 15) * N[l] * sigma(i, l) ** 2 * CHI[(i, l)] / (M[i] + M[l]) ** sp.Rational(3, 2)
            * sp.sqrt(2 * pi * Tg * M[l] / M[i])
            * (5 * M[i] * sp.KroneckerDelta(i, j) + 3 * M[l] * sp.KroneckerDelta(i, j) - 2 * M[i] * sp.KroneckerDelta(j, l))
        )
    return out


def eq54_lambda_elastic(i, j, Tg):
    """(54) elastic :math:`\\tilde\\Lambda_{ij}`."""
    return -sp.Rational(8, 15) * pi * N[j] * sigma(i, j) ** 3 / Tg * mu(j, i) * CHI[(i, j)]


def eq55_zeta(n, s, m, Tg, chi, a, c, with_chi=True):
    """(55) one-species cooling rate; ``with_chi=False`` is the form as printed (no chi)."""
    return sp.Rational(4, 3) * n * s**2 * sp.sqrt(pi * Tg / m) * (chi if with_chi else 1) * (1 - a**2) * (1 + 3 * c / 32)


def eq56_c(a):
    """(56) one-species cumulant."""
    return 32 * (1 - a) * (1 - 2 * a**2) / (81 - 17 * a + 30 * a**2 * (1 - a))


def eq57_eta(eta_k, n, s, m, Tg, chi, a, c, phi):
    """(57) one-species shear viscosity."""
    return eta_k * (1 + sp.Rational(4, 5) * phi * chi * (1 + a)) + sp.Rational(4, 5) * sp.sqrt(m * Tg / pi) * phi * n * chi * s * (1 + a) * (1 - c / 32)


def eq58_eta_k(n, Tg, nu_eta, xi, zeta, a, phi, chi):
    """(58) one-species kinetic viscosity."""
    return n * Tg / (nu_eta - (xi + zeta) / 2) * (1 - sp.Rational(2, 5) * (1 + a) * (1 - 3 * a) * phi * chi)


def eq59_nu_eta(n, s, m, Tg, chi, a, c):
    """(59) one-species viscosity collision frequency."""
    return sp.Rational(16, 5) * n * s**2 * sp.sqrt(pi * Tg / m) * chi * (1 - (1 - a) ** 2 / 4) * (1 - c / 64)


def eq52_eta_elastic(eta_k, Tg):
    """(52) elastic viscosity of the binary mixture given the kinetic parts."""
    out = 0
    for i in (1, 2):
        out += (1 + sp.Rational(8, 15) * pi * sum(sigma(i, j) ** 3 * CHI[(i, j)] * N[j] * mu(j, i) for j in (1, 2))) * eta_k[i]
    for i in (1, 2):
        for j in (1, 2):
            out += sp.Rational(4, 15) * sp.sqrt(2 * pi * M[i] * M[j] * Tg / (M[i] + M[j])) * N[i] * N[j] * sigma(i, j) ** 4 * CHI[(i, j)]
    return out


__all__ = [name for name in dir() if name[0] != "_"] + ["T1", "T2", "c1", "c2", "m1", "m2"]
