"""Statements of the seed paper (Sec. VI) that the theory must reproduce."""

import pytest
from scipy.optimize import brentq

import granvisc as gv


def _crossing(which, alpha, **mixture):
    """phi_0 where X*(alpha, phi)/X*(1, phi) = 1 (X = eta, eta_kinetic or eta_collisional), driven case."""

    def f(phi):
        r = gv.shear_viscosity(gv.Mixture(phi=phi, alpha=alpha, **mixture))
        r1 = gv.shear_viscosity(gv.Mixture(phi=phi, alpha=1.0, **mixture))
        return float(getattr(r, which) / getattr(r1, which)) - 1.0

    return brentq(f, 0.01, 0.45, xtol=1e-6)


@pytest.mark.parametrize("alpha", [0.8, 0.9, 0.99])
def test_fig2_one_species_crossing_is_at_phi_0_16(alpha):
    """'phi_0(alpha) ~ 0.16, while the corresponding values for the kinetic and collisional parts are
    0.23 and 0.05', practically independent of alpha in 0.8 <= alpha <= 1.

    The paper quotes two significant digits; we find 0.155-0.162 (eta), 0.229-0.238 (kinetic) and
    0.051-0.054 (collisional) over this range, so the tolerances are half a unit in the last quoted
    digit plus the spread over alpha.
    """
    one = dict(masses=[1.0], diameters=[1.0])
    assert _crossing("eta", alpha, **one) == pytest.approx(0.16, abs=0.006)
    assert _crossing("eta_kinetic", alpha, **one) == pytest.approx(0.23, abs=0.009)
    assert _crossing("eta_collisional", alpha, **one) == pytest.approx(0.05, abs=0.005)


@pytest.mark.parametrize("alpha", [0.7, 0.8, 0.9])
def test_fig5_mixture_crossing_is_at_phi_0_22(alpha):
    """Fig. 5 (m1/m2 = 4, sigma1/sigma2 = 1, x1 = 1/2): 'phi_0(alpha) ~ 0.22' (two digits, +-0.005)."""
    assert _crossing("eta", alpha, mass_ratio=4.0, size_ratio=1.0, x1=0.5) == pytest.approx(0.22, abs=0.005)


def test_fig1_driving_is_not_neutral():
    """Fig. 1 (phi = 0): the driven and free-cooling viscosities differ, 'the discrepancy increasing as
    the restitution coefficient decreases'.  In (46) the thermostat lowers the effective frequency
    tau - (xi + zeta)/2, so the driven value is the larger one."""
    gaps = []
    for alpha in (0.95, 0.8, 0.6):
        mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.0, alpha=alpha)
        gaps.append(float(gv.shear_viscosity(mix, "driven").eta - gv.shear_viscosity(mix, "free").eta))
    assert 0 < gaps[0] < gaps[1] < gaps[2]
