"""Helpers shared by tests/granvisc/test_sonine_dilute.py, tests/granvisc/test_sonine_dense.py and
tests/derivations/test_sonine_terms_in_d_dimensions.py (independent of the code under test)."""

import math

import mpmath

import granvisc as gv
from granvisc._generated import sonine_mp as Q


def _elastic_sequence(nmax, mod=Q):
    """eta_N/eta_1, N = 1..nmax, from the exact table of the generated module ``mod`` (spheres; disks:
    sonine_d2_mp) at 50 digits."""
    mpmath.mp.dps = 50
    ne = mod.NMAX_ELASTIC
    tab = mod.elastic_one_species()
    M = mpmath.matrix([[tab[p * ne + q] for q in range(ne)] for p in range(ne)])
    out = []
    for n in range(1, nmax + 1):
        x = mpmath.lu_solve(M[:n, :n], mpmath.matrix([1] + [0] * (n - 1)))
        out.append(x[0] * M[0, 0])
    return out


def _laguerre(p, x):
    """S_p(x) = L_p^{(5/2)}(x) by its explicit sum (independent of the derivation's coefficients)."""
    return sum((-x) ** r * math.gamma(p + 3.5) / (math.factorial(r) * math.factorial(p - r) * math.gamma(r + 3.5))
               for r in range(p + 1))


def _swap(mix):
    """The same mixture with species 1 and 2 exchanged."""
    return gv.Mixture(masses=mix.masses[..., ::-1], diameters=mix.diameters[..., ::-1],
                      fractions=mix.fractions[..., ::-1], alpha_ij=mix.alpha_ij[..., ::-1, ::-1], phi=mix.phi,
                      reference=(1, 0))
