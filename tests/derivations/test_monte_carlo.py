"""Every generated collision integral against a Monte Carlo estimate of its defining integral.

Independent of the SymPy engine: velocities are sampled from the two Maxwellians
(:math:`\\langle V_a^2\\rangle = 1/(2b)`), :math:`\\hat\\sigma` uniformly on the
sphere, the collision rule (3) is applied literally, and the Sonine factors of
(43) enter as weights (one Monte Carlo mean per cumulant coefficient).  The
tolerance is 5 standard errors of the mean (a false alarm once in ~10^6 checks);
the standard error itself is asserted to be small against the integral (see _check),
so that a wrong closed form could not pass.
"""

import mpmath
import numpy as np
import pytest

from granvisc._generated import pairs as P
from granvisc._generated import pairs_d2 as P2
from granvisc._generated import pairs_mp as Q

from _pair_mc import check as _check
from _pair_mc import dxy as _dxy
from _pair_mc import grad_weights as _grad_weights
from _pair_mc import monte_carlo

PARAMS = [
    (0.7, 1.9, 0.35, 0.8),
    (1.3, 0.6, 0.65, 0.55),
    (1.0, 1.0, 0.5, 0.95),
]
#: The pair functions of each dimension (spheres, disks), the parameter sets Monte Carlo-checked in each
#: (the disks: the first two) and the offset of their seeds (seed = 10, 20, 30 per test + k + offset).
PAIRS = {3: P, 2: P2}
CASES = [(3, k) for k in range(len(PARAMS))] + [(2, k) for k in range(2)]
SEED_OFFSET = {3: 0, 2: 200}
_ids = [f"d{d}-{k}" for d, k in CASES]


@pytest.mark.parametrize(("d", "k"), CASES, ids=_ids)
def test_cooling_and_fourth_moment_terms_equal_the_monte_carlo(d, k):
    """(35): the zeta_i pair term and the fourth-moment (cumulant equation) term against a Monte Carlo
    of their collision integrals."""
    b_i, b_j, mu_ji, alpha = PARAMS[k]
    P = PAIRS[d]

    def integrands(smp):
        V1, V1p, r = smp["V1"], smp["V1p"], smp["rate"]
        d2 = r * (np.sum(V1p**2, 1) - np.sum(V1**2, 1))
        d4 = r * (np.sum(V1p**2, 1) ** 2 - np.sum(V1**2, 1) ** 2)
        return [d2, d2 * smp["S1"], d2 * smp["S2"], d4, d4 * smp["S1"], d4 * smp["S2"]]

    mean, se = monte_carlo(integrands, b_i, b_j, mu_ji, alpha, 10 + k + SEED_OFFSET[d], d)
    # zeta_i pair term: -(m_i/(d T_i)) int V^2 J = -(2 b_i/d) x core
    z = P.cooling_rate_pair(b_i, b_j, mu_ji, alpha)
    _check("cooling_rate_pair", z, -2 * b_i / d, (mean[:3], se[:3]), abs(z[0]) + 1 / np.sqrt(b_i))
    # the fourth moment W, recovered from the cumulant-equation term e = (2 b_i)^2/(2d(d+2)) W + zeta part
    # (3-d: /30)
    e = P.cumulant_equation_pair(b_i, b_j, mu_ji, alpha)
    kk = (2 * b_i) ** 2 / (2 * d * (d + 2))
    W = ((e[0] - z[0]) / kk, (e[1] - z[0] / 2 - z[1]) / kk, (e[2] - z[2]) / kk)
    _check("fourth moment (cumulant_equation_pair)", W, 1.0, (mean[3:], se[3:]), abs(W[0]) + b_i**-1.5)


@pytest.mark.parametrize(("d", "k"), CASES, ids=_ids)
def test_tau_and_lambda_equal_the_monte_carlo(d, k):
    """(47)-(49), (C6)-(C8): the tau_ij slots and Lambda~_ij against a Monte Carlo of their collision integrals."""
    b_i, b_j, mu_ji, alpha = PARAMS[k]
    P = PAIRS[d]

    def integrands(smp):
        V1, V2, dxy = smp["V1"], smp["V2"], _dxy(smp)
        a = dxy * V1[:, 0] * V1[:, 1]  # h_i in the first slot (47)
        b = dxy * V2[:, 0] * V2[:, 1]  # h_j in the second slot (48)
        D2, D2c = _grad_weights(b_j, V2, smp["S2"], d)
        lam = dxy * smp["s"][:, 1]  # (C2): sigma_y and d f_j / dV_2x
        return [a, 0.0, a * smp["S2"], b, b * smp["S1"], 0.0, lam * D2, lam * D2 * smp["S1"], lam * D2c]

    mean, se = monte_carlo(integrands, b_i, b_j, mu_ji, alpha, 20 + k + SEED_OFFSET[d], d)
    ta = P.tau_first_slot_pair(b_i, b_j, mu_ji, alpha)
    _check("tau_first_slot_pair", ta, -4 * b_i**2, (mean[0:3], se[0:3]), abs(ta[0]))
    tb = P.tau_second_slot_pair(b_i, b_j, mu_ji, alpha)
    _check("tau_second_slot_pair", tb, -4 * b_i**2 * mu_ji / (1 - mu_ji), (mean[3:6], se[3:6]), abs(ta[0]))
    lam = P.lambda_pair(b_i, b_j, mu_ji, alpha)
    _check("lambda_pair (and its vanishing cumulant terms)", (lam, 0.0, 0.0), -2 * b_i, (mean[6:], se[6:]), abs(lam))


@pytest.mark.parametrize(("d", "k"), CASES, ids=_ids)
def test_collisional_transfer_terms_equal_the_monte_carlo(d, k):
    """(22), (36), (50): the pressure and collisional-viscosity pair terms against a Monte Carlo of the
    transfer integral."""
    b_i, b_j, mu_ji, alpha = PARAMS[k]
    P = PAIRS[d]

    def integrands(smp):
        V1, V2, s, sg = smp["V1"], smp["V2"], smp["s"], smp["sg"]
        w = np.where(sg > 0, sg * sg, 0.0)  # Theta(sigma.g) (sigma.g)^2 of (22)
        wxy = w * s[:, 0] * s[:, 1]
        D1, D1c = _grad_weights(b_i, V1, smp["S1"], d)
        wb = wxy * s[:, 1]  # the shift a sigma sigma_y x of (22)
        return [w, wxy * V1[:, 0] * V1[:, 1], wxy * V2[:, 0] * V2[:, 1], wb * D1, wb * D1c, wb * D1 * smp["S2"]]

    mean, se = monte_carlo(integrands, b_i, b_j, mu_ji, alpha, 30 + k + SEED_OFFSET[d], d)
    pp = P.pressure_pair(b_i, b_j, mu_ji, alpha)
    _check("pressure_pair", (pp,), 1 / (2 * d), (mean[0:1], se[0:1]), pp)  # 1/d of the trace, times 1/2
    ki, kj, k0, kci, kcj = P.collisional_viscosity_pair(b_i, b_j, mu_ji, alpha)
    _check("collisional_viscosity_pair[k_i]", (ki,), 2 * b_i**2 * mu_ji, (mean[1:2], se[1:2]), abs(ki) + abs(kj))
    _check("collisional_viscosity_pair[k_j]", (kj,), 2 * b_j**2 * (1 - mu_ji), (mean[2:3], se[2:3]), abs(ki) + abs(kj))
    _check("collisional_viscosity_pair[bulk]", (k0, kci, kcj), -0.5, (mean[3:], se[3:]), abs(k0))


# ------------------------------------------------------------------------------
# The cumulant coefficients, exactly: in (43) the Sonine weight of species k is
# (c_k/4)(b_k^2 V^4 - 5 b_k V^2 + 15/4) e^{-b_k V^2} = (c_k/4)(b_k^2 d^2/db_k^2 + 5 b_k d/db_k + 15/4) e^{-b_k V^2},
# the derivatives acting on the exponential only (C10).  So for any integral
# K = (b_k/pi)^{3/2} I(b_k) the coefficient of c_k is
# (b_k/pi)^{3/2} (1/4)(b_k^2 I'' + 5 b_k I' + 15 I/4): a statement about the c = 0
# term alone, checked here with mpmath's numerical derivatives at 30 digits
# (independent of how the derivation engine expands the Sonine polynomials).
def _sonine_operator(K, b):
    def I(bb):
        return K(bb) / bb ** mpmath.mpf(1.5)

    return b ** mpmath.mpf(1.5) * (b * b * mpmath.diff(I, b, 2) + 5 * b * mpmath.diff(I, b, 1) + mpmath.mpf(15) / 4 * I(b)) / 4


# (generated function, index of its c = 0 term, index of the c_i / c_j coefficient, b-independent prefactor)
def _cases():
    z = lambda bi, bj, m, a: Q.cooling_rate_pair(bi, bj, m, a)  # noqa: E731
    kk = lambda bi: (2 * bi) ** 2 / 30  # noqa: E731

    def W(bi, bj, m, a):  # the fourth-moment integral, undone from the cumulant-equation term
        e, zz = Q.cumulant_equation_pair(bi, bj, m, a), z(bi, bj, m, a)
        return ((e[0] - zz[0]) / kk(bi), (e[1] - zz[0] / 2 - zz[1]) / kk(bi), (e[2] - zz[2]) / kk(bi))

    return {
        # name: (function returning the triple, prefactor depending on b_i (divided out before differentiating))
        "cooling_rate_pair": (z, lambda bi, m: -2 * bi / 3),
        "fourth moment": (W, lambda bi, m: mpmath.mpf(1)),
        "tau_first_slot_pair": (Q.tau_first_slot_pair, lambda bi, m: -4 * bi**2),
        "tau_second_slot_pair": (Q.tau_second_slot_pair, lambda bi, m: -4 * bi**2 * m / (1 - m)),
        "collisional_viscosity_pair[bulk]": (lambda bi, bj, m, a: Q.collisional_viscosity_pair(bi, bj, m, a)[2:],
                                             lambda bi, m: mpmath.mpf(-1) / 2),
    }


@pytest.mark.parametrize("name", sorted(_cases()))
@pytest.mark.parametrize("k", range(len(PARAMS)))
def test_cumulant_terms_are_the_sonine_operator(name, k):
    fn, pre = _cases()[name]
    with mpmath.workdps(30):
        bi, bj, m, a = (mpmath.mpf(v) for v in PARAMS[k])
        val = fn(bi, bj, m, a)
        # slot 1 (species i) carries a Sonine factor except where it holds h_i or the gradient of f_i
        if name not in ("tau_first_slot_pair", "collisional_viscosity_pair[bulk]"):
            want_i = pre(bi, m) * _sonine_operator(lambda b: fn(b, bj, m, a)[0] / pre(b, m), bi)
            assert float(val[1]) == pytest.approx(float(want_i), rel=1e-12, abs=1e-14)
        # slot 2 (species j) carries a Sonine factor except where it holds h_j
        if name != "tau_second_slot_pair":
            want_j = pre(bi, m) * _sonine_operator(lambda b: fn(bi, b, m, a)[0] / pre(bi, m), bj)
            assert float(val[2]) == pytest.approx(float(want_j), rel=1e-12, abs=1e-14)
