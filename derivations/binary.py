"""Evaluate pair cores for an ordered pair (i, j) of a binary mixture, in the paper's symbols.

The cores of :mod:`derivations.homogeneous` and :mod:`derivations.viscosity`
are written for a generic pair (1 = i, 2 = j) with ``b_1, b_2, mu_21, alpha,
c_1, c_2``.  :func:`for_pair` rewrites one for species (i, j) of a binary
mixture with masses ``m_1, m_2``, temperatures ``T_1, T_2``, cumulants
``c_1, c_2`` and restitution coefficients ``alpha_11, alpha_12, alpha_22``, so that
sums over pairs can be compared with the printed formulas.
"""

import sympy as sp

from .symbols import T1, T2, alpha, b1, b2, c1, c2, m1, m2, mu

M = {1: m1, 2: m2}
T = {1: T1, 2: T2}
C_ = {1: c1, 2: c2}
a11, a12, a22 = sp.symbols("alpha_11 alpha_12 alpha_22", positive=True)
ALPHA = {(1, 1): a11, (1, 2): a12, (2, 1): a12, (2, 2): a22}
s1, s2 = sp.symbols("sigma_1 sigma_2", positive=True)
SIG = {1: s1, 2: s2}
n1, n2 = sp.symbols("n_1 n_2", positive=True)
N = {1: n1, 2: n2}
x11, x12, x22 = sp.symbols("chi_11 chi_12 chi_22", positive=True)
CHI = {(1, 1): x11, (1, 2): x12, (2, 1): x12, (2, 2): x22}


def sigma(i, j):
    return (SIG[i] + SIG[j]) / 2


def for_pair(expr, i, j):
    """Rewrite a pair core for the ordered pair (i, j) (a simultaneous substitution)."""
    return sp.sympify(expr).xreplace(
        {
            b1: M[i] / (2 * T[i]),
            b2: M[j] / (2 * T[j]),
            mu: M[j] / (M[i] + M[j]),
            alpha: ALPHA[(i, j)],
            c1: C_[i],
            c2: C_[j],
        }
    )


def linear(coeffs):
    """Turn (value, d/dc_i, d/dc_j) into one expression linear in (c_1, c_2) of the *pair*."""
    v, di, dj = coeffs
    return v + di * c1 + dj * c2
