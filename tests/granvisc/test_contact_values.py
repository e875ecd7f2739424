"""The contact values (51) against an independent transcription of the paper (tests/_reference.py:chi_51).

The library's `mix.chi` is what every other reference used to take; here it is checked for s >= 2
(where the size mean sigma_ij = (sigma_i + sigma_j)/2 and the weights sigma_i sigma_j / sigma_ij
matter), against the formula written out from the paper, not from granvisc.contact.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import granvisc as gv

from _reference import chi_51, cs_chi

# chi_51 and the library evaluate the same three-term closed form in a different order:
# rounding differs by a few ulp of chi (<= ~10 at phi = 0.5, where 1/(1-phi)^3 = 8)
REL = 1e-13


@given(s=st.integers(2, 5), data=st.data())
def test_chi_is_eq_51_for_mixtures(s, data):
    """(51): the library's chi_ij equals the independent transcription of (51) for random mixtures."""
    d = data.draw(st.lists(st.floats(-1, 1).map(lambda e: 10**e), min_size=s, max_size=s))
    x = np.array(data.draw(st.lists(st.floats(0.01, 1), min_size=s, max_size=s)))
    x = x / x.sum()
    phi = data.draw(st.floats(0, 0.5))
    mix = gv.Mixture(masses=[1.0] * s, diameters=d, fractions=list(x), phi=phi, alpha=0.9)
    np.testing.assert_allclose(mix.chi.reshape(s, s), chi_51(phi, x, d), rtol=REL)


def test_chi_binary_worked_value():
    """(51): A hand-checkable binary value: sigma = (2, 1), x = (1/2, 1/2), phi = 0.3.

    n = 0.3 / ((pi/6)(8 + 1)/2), beta = (pi/6) n (4 + 1)/2 = 0.3 * 2.5/4.5 = 1/6; sigma_12 = 3/2,
    sigma_1 sigma_2 / sigma_12 = 4/3, so chi_12 = 1/0.7 + 1.5 beta q/0.7^2 + 0.5 (beta q)^2/0.7^3 with q = 4/3.
    """
    beta = 0.3 * 2.5 / 4.5
    q = 2 * 1 / 1.5
    want = 1 / 0.7 + 1.5 * beta * q / 0.7**2 + 0.5 * (beta * q) ** 2 / 0.7**3
    mix = gv.Mixture(mass_ratio=1.0, size_ratio=2.0, x1=0.5, phi=0.3, alpha=1.0)
    assert float(mix.chi.reshape(2, 2)[0, 1]) == pytest.approx(want, rel=REL)
    # the geometric size mean would give q = 2/sqrt(2) = 1.414 instead of 4/3: chi_12 2 % larger
    q_geo = 2 / np.sqrt(2)
    wrong = 1 / 0.7 + 1.5 * beta * q_geo / 0.7**2 + 0.5 * (beta * q_geo) ** 2 / 0.7**3
    assert abs(wrong / want - 1) > 0.01


@pytest.mark.parametrize("phi", [0.0, 0.1, 0.3, 0.5])
def test_chi_one_species_is_carnahan_starling(phi):
    """(51): for one species chi is Carnahan-Starling's (1 - phi/2)/(1 - phi)^3."""
    mix = gv.Mixture(masses=[1.0], diameters=[1.3], phi=phi, alpha=0.9)
    assert float(mix.chi.reshape(-1)[0]) == pytest.approx(cs_chi(phi), rel=REL)
    np.testing.assert_allclose(chi_51(phi, [1.0], [1.3]), cs_chi(phi), rtol=REL)


def test_pressure_uses_eq_51():
    """p* of the library equals (36) with the independent chi_ij (a size-ratio 3 mixture, phi = 0.35)."""
    m, d, x, phi, a = np.array([2.0, 1.0]), np.array([3.0, 1.0]), np.array([0.2, 0.8]), 0.35, 1.0
    mix = gv.Mixture(masses=m, diameters=d, fractions=x, phi=phi, alpha=a)
    chi = chi_51(phi, x, d)
    n = phi / (np.pi / 6 * np.sum(x * d**3))
    sig = 0.5 * (d[:, None] + d[None, :])
    mu_ji = m[None, :] / (m[:, None] + m[None, :])
    p = 1 + 2 * np.pi / 3 * n * np.sum(sig**3 * chi * np.outer(x, x) * mu_ji * (1 + a))  # (36), gamma_i = 1
    assert float(gv.shear_viscosity(mix).pressure) == pytest.approx(p, rel=1e-13)
