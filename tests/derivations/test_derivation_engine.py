"""The derivation engine's building blocks against independent integration.

The hemisphere integrals and the one-dimensional Gaussian moments that every
derived collision integral rests on are compared with SciPy quadrature and
SymPy's own integration; (C5), the one angular integral the paper prints, is
compared symbolically.
"""

import numpy as np
import pytest

sp = pytest.importorskip("sympy")
from scipy import integrate  # noqa: E402

from derivations import angular, collision  # noqa: E402
from derivations import gaussian as gs  # noqa: E402
from derivations.symbols import alpha, b1, b2, mu  # noqa: E402

pytestmark = pytest.mark.sympy


@pytest.mark.parametrize("n", range(6))
def test_scalar_hemisphere_moment_is_2_pi_over_n_plus_1(n):
    assert sp.simplify(angular.scalar_moment(n) - 2 * sp.pi / (n + 1)) == 0


@pytest.mark.parametrize("n,R", [(0, 2), (1, 2), (2, 3), (3, 2), (1, 4), (4, 1)])
def test_generating_integral_against_quadrature(n, R):
    """H_{n,R}(k) at a random unit ghat and vector k against 2-d adaptive quadrature over the sphere."""
    rng = np.random.default_rng(100 * n + R)
    ghat = rng.normal(size=3)
    ghat /= np.linalg.norm(ghat)
    k = rng.normal(size=3)

    # polar axis along ghat (Theta(u) then restricts t to [0, pi/2]); the integrand itself is
    # evaluated with lab-frame vectors, so the k_par/k_perp algebra of the derivation is not reused
    e1 = np.cross(ghat, [1.0, 0.0, 0.0] if abs(ghat[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ghat, e1)

    def f(t, p):
        s = np.sin(t) * np.cos(p) * e1 + np.sin(t) * np.sin(p) * e2 + np.cos(t) * ghat
        return (s @ ghat) ** n * (s @ k) ** R * np.sin(t)

    num, err = integrate.dblquad(f, 0, 2 * np.pi, 0, np.pi / 2, epsabs=1e-12, epsrel=1e-12)
    kpar = float(ghat @ k)
    kperp2 = float(k @ k - kpar**2)
    H = float(angular.generating_integral(n, R).subs({angular.KPAR: kpar, angular.KPERP2: kperp2}))
    # smooth integrand on a rectangle: dblquad reaches its 1e-12 target; 1e-10 leaves room for its error estimate
    assert H == pytest.approx(num, rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("k", range(5))
def test_gaussian_y_moment_is_its_gamma_form(k):
    """int y^(2k) exp(-y^2/B) dy = Gamma(k+1/2) B^(k+1/2), the y-integral of (C12)."""
    y, B = sp.symbols("y B", positive=True)
    direct = sp.integrate(y ** (2 * k) * sp.exp(-(y**2) / B), (y, -sp.oo, sp.oo))
    assert sp.simplify(direct - gs._half_gamma_ratio(k) * sp.sqrt(sp.pi) * B ** sp.Rational(2 * k + 1, 2)) == 0


@pytest.mark.parametrize("q", range(-1, 6))
def test_radial_moment_is_its_gamma_form(q):
    g, lam = sp.symbols("g lambda", positive=True)
    direct = sp.integrate(g ** (q + 1) * sp.exp(-lam * g**2), (g, 0, sp.oo))
    assert sp.simplify(direct - sp.gamma(sp.Rational(q + 2, 2)) / (2 * lam ** sp.Rational(q + 2, 2))) == 0


def test_solid_angle_average_is_its_gamma_product():
    """2 prod Gamma((l+1)/2) / Gamma((L+3)/2) against the integral in spherical coordinates."""
    t, p = sp.symbols("t p")
    for lg in [(2, 0, 0), (2, 2, 0), (4, 2, 0), (2, 2, 2)]:
        x = sp.sin(t) * sp.cos(p)
        y = sp.sin(t) * sp.sin(p)
        z = sp.cos(t)
        direct = sp.integrate(sp.integrate(x ** lg[0] * y ** lg[1] * z ** lg[2] * sp.sin(t), (t, 0, sp.pi)), (p, 0, 2 * sp.pi))
        # with no y powers the factor is (solid-angle average)/pi
        ours = gs._monomial_factor((0, 0, 0), lg) * sp.pi
        assert sp.simplify(direct - ours) == 0


def _ring_to_expr(P):
    g1, g2, g3 = sp.symbols("g1 g2 g3", real=True)
    y1, y2, y3 = sp.symbols("y1 y2 y3", real=True)
    gabs = sp.sqrt(g1**2 + g2**2 + g3**2)
    names = dict(zip(gs.R.symbols, [y1, y2, y3, g1, g2, g3, gabs, 1 / gabs] + list(gs.R.symbols[8:])))
    e = P.as_expr().xreplace(names)
    return e.subs({gs.Bi: 1 / (b1 + b2), gs.PI: sp.pi}), (y1, y2, y3), (g1, g2, g3), gabs


def test_C5_angular_integral_equals_the_printed_form():
    """(C5): int dsigma Theta (sigma.g) sigma_y (V1x''V1y'' - V1xV1y), as printed."""
    ang = collision.angular_part(collision.SG * gs.sy * collision.dpsi_xy())
    derived, y, g, gabs = _ring_to_expr(ang)
    B = b1 + b2
    V1 = [(yy + b2 * gg) / B for yy, gg in zip(y, g)]
    V2 = [(yy - b1 * gg) / B for yy, gg in zip(y, g)]
    mu_ij, mu_ji = 1 - mu, mu
    G = [mu_ij * a + mu_ji * b for a, b in zip(V1, V2)]
    gx, gy = g[0], g[1]
    g2 = gabs**2
    printed = -sp.Rational(2, 15) * sp.pi * mu_ji * (1 + alpha) * (
        (2 * gy**2 + g2) * G[0] + 2 * gx * gy * G[1]
        + sp.Rational(2, 7) * mu_ji * (11 - 3 * alpha) * gx * gy**2
        + sp.Rational(1, 7) * mu_ji * (4 - 3 * alpha) * gx * g2
    )
    assert sp.simplify(derived - printed) == 0


def test_integrate_rejects_angular_variables():
    with pytest.raises(ValueError, match="angular"):
        gs.integrate(gs.u * gs.y1**2)


def test_gaussian_integral_of_g_matches_C13():
    """int e^{-b1 V1^2 - b2 V2^2} |g| = 2 pi^(5/2) (b1+b2)^(1/2)/(b1^2 b2^2) (C13 with theta = b)."""
    val = gs.integrate(gs.ga)
    assert sp.simplify(val - 2 * sp.pi ** sp.Rational(5, 2) * sp.sqrt(b1 + b2) / (b1**2 * b2**2)) == 0
