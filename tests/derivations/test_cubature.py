"""Every generated collision moment against a deterministic cubature of its defining integral.

The cubature (tests/_cubature.py) is written from the paper's definitions (weak form with the
direct collision rule (3), Sonine factors (43), the prefactors of (22), (35), (47)-(49)), not
from derivations/: Gauss-Hermite in the centre-of-mass velocity, a Gauss rule for
rho^2 exp(-rho^2) in |g|, the hemisphere Theta(sigma.g) exactly with the pole along g-hat.
Every rule is exact for the polynomial degrees that occur, so the cubature is exact up to
rounding; `test_cubature_orders_agree` measures that from two orders, and the comparisons
below are at 1e-10 relative (the required agreement is <= 1e-8; the measured one is 1e-14).
"""

import mpmath
import numpy as np
import pytest

import _cubature as C
from granvisc._generated import fast as F
from granvisc._generated import pairs as P

# Random parameter points: unequal b_i = m_i/(2T_i) (masses and temperatures), mu_ji, alpha.
_rng = np.random.default_rng(20240531)
POINTS = [(0.7, 1.9, 0.35, 0.8), (1.3, 0.6, 0.65, 0.55)] + [
    (float(_rng.uniform(0.1, 4)), float(_rng.uniform(0.1, 4)), float(_rng.uniform(0.05, 0.95)), float(_rng.uniform(0.1, 0.99)))
    for _ in range(3)
]

REL = 1e-10  # cubature exact to rounding (~1e-14 measured); the generated code's rounding is ~1e-15


def _agree(name, gen, cub):
    """Each term within REL of the function's scale (the largest |term|, so vanishing coefficients are
    compared on the scale of the function, not of themselves)."""
    gen = np.atleast_1d(np.asarray(gen, float))
    cub = np.atleast_1d(np.asarray(cub, float))[: gen.size]
    scale = np.max(np.abs(cub))
    for k, (g, c) in enumerate(zip(gen, cub)):
        assert abs(g - c) <= REL * max(abs(c), 1e-3 * scale), f"{name}[{k}]: generated {g!r}, cubature {c!r}"


def test_radial_rule_integrates_its_moments():
    """The Golub-Welsch rule for rho^2 e^{-rho^2}: n nodes integrate rho^k exactly for k < 2n."""
    for n in (6, 8, 11):
        x, w = C.radial_rule(n)
        for k in range(2 * n):
            exact = float(mpmath.gamma(mpmath.mpf(k + 3) / 2) / 2)
            assert np.dot(w, x**k) == pytest.approx(exact, rel=1e-13), (n, k)  # rounding of the float rule
        assert np.all(w > 0) and np.all(x > 0)


def test_cubature_orders_agree():
    """The error estimate from two orders: the solver's, the default and a higher order give the same
    integrals to rounding (< 1e-13 of each integral's scale) at every point; a rule one order too low
    in y, |g| or u does not (so the check can see a truncation error)."""
    worst = 0.0
    for pt in POINTS[:3]:
        lo = C.raw_moments(*pt, orders=C.SOLVER_ORDERS)
        mid = C.raw_moments(*pt, orders=C.DEFAULT_ORDERS)
        hi = C.raw_moments(*pt, orders=C.HIGHER_ORDERS)
        for key in hi:
            scale = np.max(np.abs(hi[key]))
            for a in (lo, mid):
                d = np.max(np.abs(a[key] - hi[key])) / scale
                worst = max(worst, d)
                assert d < 1e-13, (pt, key, d)
        for too_low in ((3, 5, 5, 6), (4, 4, 5, 6)):
            t = C.raw_moments(*pt, orders=too_low)
            assert max(np.max(np.abs(t[k] - hi[k])) / np.max(np.abs(hi[k])) for k in hi) > 1e-3, too_low
    print(f"largest difference between orders: {worst:.1e}")


def test_isotropy_reduction_equals_the_full_angular_cubature():
    """The tensor moments by isotropy (g-hat fixed) equal the literal xy components with g-hat integrated
    by a product rule (Gauss-Legendre x trapezoid), at one point: < 1e-12 of each integral."""
    pt = POINTS[2]
    full = C.full_angular(*pt)
    red = C.raw_moments(*pt)
    pick = {"tau1": [0, 2], "tau2": [0, 1], "lam": [0], "ki": [0], "kj": [0], "bulk": [0, 2]}
    for key, idx in pick.items():
        a, b = full[key], red[key][idx]
        assert np.max(np.abs(a - b)) < 1e-12 * np.max(np.abs(b)), (key, a, b)


@pytest.mark.parametrize("k", range(len(POINTS)))
def test_generated_pair_functions_equal_the_cubature(k):
    """granvisc._generated.pairs: zeta_i with cumulant terms, the cumulant equations, tau (C7)-(C8),
    Lambda~ (C6), pressure (36), collisional transfer (50) / A_ij (C9)-(C16): all terms."""
    pt = POINTS[k]
    cub = C.pair_functions(*pt)
    for name in P.__all__:
        gen = getattr(P, name)(*pt)
        _agree(name, gen, cub[name])
    # the terms that vanish by construction: the c_i term of h_i's slot, the c_j term of h_j's slot,
    # and the cumulant terms of Lambda~ (C6) and of the pressure (second moments only)
    assert P.tau_first_slot_pair(*pt)[1] == 0.0 and P.tau_second_slot_pair(*pt)[2] == 0.0
    for name in ("lambda_pair", "pressure_pair"):
        c = cub[name]
        assert abs(c[1]) < 1e-13 * abs(c[0]) and abs(c[2]) < 1e-13 * abs(c[0]), name


def _fast_args(b_i, b_j, mu_ji, alpha):
    mu_ij = 1 - mu_ji
    return (b_i, b_j, mu_ji, alpha, mu_ij, mu_ij * b_j - mu_ji * b_i, np.sqrt(b_i), np.sqrt(b_j), np.sqrt(b_i + b_j))


@pytest.mark.parametrize("k", range(len(POINTS)))
def test_kernel_functions_equal_the_cubature(k):
    """(35), (C6)-(C8), (36), (50): granvisc._generated.fast (what the kernel runs): the combined pair
    and self functions."""
    pt = POINTS[k]
    cub = C.pair_functions(*pt)
    args = _fast_args(*pt)
    z, e = cub["cooling_rate_pair"], cub["cumulant_equation_pair"]
    t1, t2 = cub["tau_first_slot_pair"], cub["tau_second_slot_pair"]
    cv = cub["collisional_viscosity_pair"]
    lam, pp = cub["lambda_pair"][0], cub["pressure_pair"][0]
    _agree("cooling_maxwell_pair", F.cooling_maxwell_pair(*args), [z[0]])
    _agree("homogeneous_pair", F.homogeneous_pair(*args), list(z) + list(e))
    _agree("viscosity_pair", F.viscosity_pair(*args), [t1[0], t1[2], t2[0], t2[1], lam, *cv, pp])
    _agree("kinetic_pair", F.kinetic_pair(*args), [t1[0], t1[2], t2[0], t2[1], lam])
    # self collisions: b_i = b_j = b, mu = 1/2, c_j = c_i (coefficients add)
    b, alpha = pt[0], pt[3]
    s = C.pair_functions(b, b, 0.5, alpha)
    z, e = s["cooling_rate_pair"], s["cumulant_equation_pair"]
    t1, t2 = s["tau_first_slot_pair"], s["tau_second_slot_pair"]
    cv = s["collisional_viscosity_pair"]
    rb = np.sqrt(b)
    _agree("cooling_maxwell_self", F.cooling_maxwell_self(b, alpha, rb), [z[0]])
    _agree("homogeneous_self", F.homogeneous_self(b, alpha, rb), [z[0], z[1] + z[2], e[0], e[1] + e[2]])
    tau0, tauc = t1[0] + t2[0], t1[2] + t2[1]
    _agree("kinetic_self", F.kinetic_self(b, alpha, rb), [tau0, tauc, s["lambda_pair"][0]])
    _agree("viscosity_self", F.viscosity_self(b, alpha, rb),
           [tau0, tauc, s["lambda_pair"][0], cv[0] + cv[1], cv[2], cv[3] + cv[4], s["pressure_pair"][0]])
