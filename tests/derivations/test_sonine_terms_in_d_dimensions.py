"""The Sonine-order terms in d dimensions: the hard-disk (d = 2) modules and the d = 3 specialization.

``granvisc/_generated/sonine_d2.py`` and ``sonine_enskog_d2.py`` (and their 50-digit twins) are the
derivations of ``derivations/sonine.py`` / ``sonine_enskog.py`` at d = 2.  Expected values come from
independent routes, never from the code under test:

* the defining integrals, by a deterministic tensor cubature in two dimensions with the literal
  xy components (no isotropy reduction, no hemisphere formula): Gauss-Hermite in the centre-of-mass
  variable y (exact for the polynomial integrand), the trapezoid rule in the direction of g (exact
  for the trigonometric polynomial), Gauss-Legendre in |g| on a truncated range and in the angle of
  sigma^ on the half circle; the error estimate is the change from a finer rule;
* one-dimensional quadratures (mpmath) for the norms, the dilation matrix and the Maxwell moments;
* literature: the second Sonine approximation of the viscosity of elastic disks, 1 + 1/50 times the
  first (the disk analogue of Chapman-Cowling 10.21's 1 + 3/202), and the converged ratio 1.0219...
  (A. Gass, J. Chem. Phys. 54, 1898 (1971)); the free-cooling a_2 of van Noije and Ernst
  (Granular Matter 1, 57 (1998)), a_2 = 16(1-a)(1-2a^2)/[9 + 24d - a(41 - 8d) + 30(1-a)a^2];
* the d = 3 modules of today (byte-identical bodies from the same d-general code).
"""

import math

import mpmath
import numpy as np
import pytest

from granvisc._generated import sonine_d2 as F
from granvisc._generated import sonine_d2_mp as Q
from granvisc._generated import sonine_enskog_d2 as E
from granvisc._generated import sonine_enskog_d2_mp as EQ

from _sonine import _elastic_sequence

N = F.NMAX
K = E.KMAX


def _laguerre(p, k, x):
    """Generalized Laguerre L_p^{(k)}(x) by the three-term recurrence (Abramowitz-Stegun 22.7.12).

    Independent of the derivation's explicit coefficients (derivations.sonine.sonine_coefficients).
    """
    prev, cur = 0 * x, 0 * x + 1
    for n in range(p):
        prev, cur = cur, ((2 * n + 1 + k - x) * cur - (n + k) * prev) / (n + 1)
    return cur


# d = 2: shear polynomials S_p = L_p^{(d/2+1)} = L_p^{(2)}, scalar ones S^{(m)} = L_m^{(d/2-1)} = L_m^{(0)}
def _shear(p, x):
    return _laguerre(p, 2, x)


def _scalar(m, x):
    return _laguerre(m, 0, x)


# ------------------------------------------------------------------ the two-dimensional cubature
class _Cubature:
    """(b_i b_j/pi^2) int d^2V1 d^2V2 e^{-b_i V1^2 - b_j V2^2} int_{sigma.g > 0} d sigma (sigma.g) F, d = 2.

    y = b_i V1 + b_j V2, g = V1 - V2 (Jacobian 1/B^2, B = b_i + b_j; exponent y^2/B + lam g^2,
    lam = b_i b_j/B); g = r (cos psi, sin psi), sigma^ at the angle psi + phi, |phi| < pi/2.  For an
    integrand G polynomial of degree <= ``degree`` in the velocities (then also in cos psi, sin psi)
    and of trigonometric degree <= ``phi_degree`` in phi (V1' = V1 - A r cos(phi) sigma^ has degree 2
    in phi) every rule is exact:

    * y: Gauss-Hermite per component; psi: the trapezoid rule on the full circle;
    * r: :math:`\\int_0^\\infty re^{-\\lambda r^2}G\\,dr` with G split into its even part in r (a polynomial in
      :math:`t = \\lambda r^2`: Gauss-Laguerre) and its odd part (:math:`\\sqrt t` times one: generalized
      Gauss-Laguerre, exponent 1/2), both from G(r) and G(-r);
    * phi: G is a polynomial in cos(phi), sin(phi); its part even under phi -> pi - phi integrates over
      the half circle to half its full-circle trapezoid sum, the odd part is cos(phi) times a polynomial
      in u = sin(phi): Gauss-Legendre in u.

    ``F(V1, V2, s, sg)`` returns a list of pairs (L, R) of arrays (rows, points); the outputs are
    the integrals of every product L_a R_b, flattened per pair in the order a * len(R) + b.
    """

    def __init__(self, b_i, b_j, degree, phi_degree):
        from scipy.special import roots_genlaguerre

        self.b_i, self.b_j = b_i, b_j
        B = b_i + b_j
        self.B, lam = B, b_i * b_j / B
        n_y = degree // 2 + 1  # exact to degree 2 n_y - 1
        m_trig = degree + 2  # trapezoid: exact below trigonometric degree m (even: symmetric nodes)
        m_trig += m_trig % 2
        n_t = degree // 4 + 1  # polynomials of degree degree/2 in t
        m_phi = phi_degree + 2 + phi_degree % 2
        n_u = phi_degree // 2 + 1
        ty, wy = np.polynomial.hermite.hermgauss(n_y)
        y, wy = math.sqrt(B) * ty, math.sqrt(B) * wy
        psi = 2 * np.pi * np.arange(m_trig) / m_trig
        Y1, Y2, PSI = (a.ravel() for a in np.meshgrid(y, y, psi, indexing="ij"))
        self.W = np.einsum("a,b,c->abc", wy, wy, np.full(m_trig, 2 * np.pi / m_trig)).ravel() \
            * b_i * b_j / (np.pi**2 * B**2)
        self.Y = np.stack([Y1, Y2])
        self.PSI = PSI
        # r terms: (r, weight) with sum_k weight_k G(r_k) = int_0^inf r e^{-lam r^2} G(r) dr
        t0, w0 = np.polynomial.laguerre.laggauss(n_t)
        t1, w1 = roots_genlaguerre(n_t, 0.5)
        self.rterms = []
        for t, w in zip(t0, w0):  # even part: (G(r) + G(-r))/2, dt/(2 lam)
            r = math.sqrt(t / lam)
            self.rterms += [(r, w / (4 * lam)), (-r, w / (4 * lam))]
        for t, w in zip(t1, w1):  # odd part: (G(r) - G(-r))/2 = r H(t): int t^(1/2) e^-t H dt / (2 lam^(3/2))
            r = math.sqrt(t / lam)
            c = w / (4 * lam * math.sqrt(lam) * r)
            self.rterms += [(r, c), (-r, -c)]
        # phi terms: (phi, weight) with sum weight G(phi) = int_{-pi/2}^{pi/2} G dphi
        self.pterms = [(2 * np.pi * k / m_phi, np.pi / m_phi) for k in range(m_phi)]
        tu, wu = np.polynomial.legendre.leggauss(n_u)
        for u, w in zip(tu, wu):
            ph = math.asin(u)
            c = w / (2 * math.cos(ph))
            self.pterms += [(ph, c), (np.pi - ph, -c)]

    def __call__(self, F):
        total = None
        ghat = np.stack([np.cos(self.PSI), np.sin(self.PSI)])
        for ph, wp in self.pterms:
            s = np.stack([np.cos(self.PSI + ph), np.sin(self.PSI + ph)])
            for r, wr in self.rterms:
                g = r * ghat
                V1 = (self.Y + self.b_j * g) / self.B
                V2 = (self.Y - self.b_i * g) / self.B
                sg = r * math.cos(ph)
                w = self.W * (wr * wp * sg)
                part = np.concatenate([((L * w) @ R.T).ravel() for L, R in F(V1, V2, s, sg)])
                total = part if total is None else total + part
        return total


def _cubature(F, b_i, b_j, degree, phi_degree):
    """(value, error estimate): the exact rules for the degrees and for both + 4 (their difference: rounding)."""
    lo = _Cubature(b_i, b_j, degree, phi_degree)(F)
    hi = _Cubature(b_i, b_j, degree + 4, phi_degree + 4)(F)
    return hi, np.abs(hi - lo)


def _tau_integrand(b_i, b_j, A, n, mass_ratio):
    """The defining integrands of tau_pair (p, q < n), slot 1 then slot 2, with the prefactors -4 b_i^2 (mu_ji/mu_ij)."""

    def F(V1, V2, s, sg):
        V1p = V1 - A * sg * s
        x1, x1p, x2 = b_i * np.sum(V1 * V1, 0), b_i * np.sum(V1p * V1p, 0), b_j * np.sum(V2 * V2, 0)
        D = -4 * b_i**2 * np.array([V1p[0] * V1p[1] * _shear(p, x1p) - V1[0] * V1[1] * _shear(p, x1)
                                    for p in range(n)])
        P1 = np.array([V1[0] * V1[1] * _shear(q, x1) for q in range(n)])
        P2 = np.array([V2[0] * V2[1] * _shear(q, x2) for q in range(n)])
        return [(D, P1), (D, mass_ratio * P2)]

    return F


def _mp_floats(values):
    return np.array([float(v) for v in values])


def _row_scale(t, p, q, n, slot=0):
    """sqrt(|T_pp T_qq|): the natural size of element (p, q)."""
    o = slot * n * n
    return math.sqrt(abs(t[o + p * n + p] * t[o + q * n + q]))


# ------------------------------------------------------------------ tau_pair, tau_self, elastic table
def _check_tau(point, n):
    b_i, b_j, mu_ji, alpha = point
    mpmath.mp.dps = 50
    want = _mp_floats(Q.tau_pair(*(mpmath.mpf(v) for v in (b_i, b_j, mu_ji, 1 - mu_ji, alpha))))
    got = np.array(F.tau_pair(b_i, b_j, mu_ji, 1 - mu_ji, alpha), dtype=float)
    F_ = _tau_integrand(b_i, b_j, mu_ji * (1 + alpha), n, mu_ji / (1 - mu_ji))
    # integrand: phi_q psi_p (s.g), degree (2n) + (2n) + 1 in the velocities and in phi
    cub, err = _cubature(F_, b_i, b_j, 4 * n + 1, 4 * n + 1)
    for slot in range(2):
        for p in range(n):
            for q in range(n):
                k, c = slot * N * N + p * N + q, slot * n * n + p * n + q
                scale = _row_scale(want, p, q, N, slot)
                # exact rules: what is left is the rounding of sums of cancelling terms (measured
                # <= 3e-14 of the row scale): 1e-12 of it, or 10x the change to the finer rule
                assert abs(cub[c] - want[k]) <= max(10 * err[c], 1e-12 * scale), (slot, p, q, cub[c], want[k])
                # the float rendering: as test_sonine_dilute.py::test_float_elements_agree_with_50_digits (row-scaled)
                assert abs(got[k] - want[k]) <= 1e-10 * scale, (slot, p, q, got[k], want[k])


@pytest.mark.parametrize("point", [(0.9, 1.2, 0.55, 0.7), (1.3, 0.6, 0.65, 0.55), (1.0, 1.0, 0.5, 1.0),
                                   (1.0, 7.0, 0.1, 0.3)])
def test_tau_pair_low_orders_against_cubature(point):  # p, q < 3: < 1 s each
    _check_tau(point, 3)


@pytest.mark.slow
def test_tau_pair_every_element_against_cubature():  # every p, q < 6: ~25 s
    _check_tau((1.3, 0.6, 0.65, 0.55), N)


def test_tau_self_is_the_identical_species_pair_and_the_elastic_table_its_alpha_1_value():
    """tau_self = T1 + T2 of identical species; elastic_one_species = tau_self at alpha = 1, b = 1 (p, q < N)."""
    ne = F.NMAX_ELASTIC
    tab = F.elastic_one_species()
    for b, a in [(0.5, 0.9), (2.0, 0.3), (1.0, 1.0)]:
        t = F.tau_pair(b, b, 0.5, 0.5, a)
        s = F.tau_self(b, a)
        for p in range(N):
            for q in range(N):
                scale = _row_scale(s, p, q, N)
                # two renderings of one expression (Horner in theta at theta = 1): ~1e-13 of the row scale
                assert s[p * N + q] == pytest.approx(t[p * N + q] + t[N * N + p * N + q], rel=0, abs=1e-11 * scale)
                if (b, a) == (1.0, 1.0):
                    assert s[p * N + q] == pytest.approx(tab[p * ne + q], rel=0, abs=1e-11 * scale)


def test_elastic_equal_temperature_reciprocity_and_shift():
    """Elastic, T_i = T_j: the linearized operator is symmetric (Chapman-Cowling 4.41), and the shift rows p >= 1
    vanish (A(1 + theta) = 2 theta: Enskog's dense problem is the dilute one rescaled), in d = 2 as in d = 3.

    First slot: T1^pq = T1^qp.  Second slot: T2_ij^pq (b_i, b_j, mu_ji) = T2_ji^qp (b_j, b_i, mu_ij).
    """
    mi, mj, T = 1.0, 3.7, 1.3
    bi, bj = mi / (2 * T), mj / (2 * T)
    mji, mij = mj / (mi + mj), mi / (mi + mj)
    t = F.tau_pair(bi, bj, mji, mij, 1.0)
    u = F.tau_pair(bj, bi, mij, mji, 1.0)
    for p in range(N):
        for q in range(N):
            # exact identities; the float forms lose up to ~1e-9 relative at theta = 3.7 (as in d = 3): 1e-8
            assert t[p * N + q] == pytest.approx(t[q * N + p], rel=0, abs=1e-8 * _row_scale(t, p, q, N))
            assert t[N * N + p * N + q] == pytest.approx(u[N * N + q * N + p], rel=0,
                                                         abs=1e-8 * _row_scale(t, p, q, N, 1))
    lam = E.lambda_sonine(bi, bj, mji, 1.0)
    assert lam[0] != 0 and all(abs(v) < 1e-14 * abs(lam[0]) for v in lam[1:])  # w = 0 up to rounding


@pytest.mark.slow
def test_elastic_table_against_cubature():  # ~60 s: the 8 x 8 table needs degree 33
    ne = Q.NMAX_ELASTIC
    mpmath.mp.dps = 50
    want = _mp_floats(Q.elastic_one_species())
    F_ = _tau_integrand(1.0, 1.0, 1.0, ne, 1.0)
    cub, err = _cubature(F_, 1.0, 1.0, 4 * ne + 1, 4 * ne + 1)
    tab = cub[: ne * ne] + cub[ne * ne:]
    e = err[: ne * ne] + err[ne * ne:]
    for p in range(ne):
        for q in range(ne):
            k = p * ne + q
            scale = math.sqrt(abs(want[p * ne + p] * want[q * ne + q]))
            assert abs(tab[k] - want[k]) <= max(10 * e[k], 1e-12 * scale), (p, q, tab[k], want[k])  # as above


# ------------------------------------------------------------------ norms, dilation, Maxwell moments
def test_norms_and_dilation_against_quadrature():
    """N_p and <S_p|V.d/dV|S_q> from their definitions in polar coordinates (mpmath quadrature).

    (1/(n T^2)) int d^2V m^2 V_x^2 V_y^2 S_p S_q f_M with f_M = n (b/pi) e^{-bV^2}, b = 1: the angle gives
    int cos^2 sin^2 = pi/4; the radial integral is done numerically.  The Laguerre forms (A-S 22.2.12):
    N_p = Gamma(p + 3)/(p! Gamma(3)), V.d/dV -> 2(q+1) delta_{p,q+1} - (2q+4) delta_pq times N_p.
    """
    mpmath.mp.dps = 20
    norms, dil = Q.norms(), Q.dilation()
    for p in range(N):
        want = mpmath.gamma(p + 3) / (mpmath.factorial(p) * mpmath.gamma(3))
        assert abs(norms[p] - want) < mpmath.mpf(10) ** -40  # exact rationals in the twin
        for q in range(N):
            w = (2 * (q + 1) if p == q + 1 else 0) - ((2 * q + 4) if p == q else 0)
            assert abs(_polar_dilation(p, q) - w * want) < 1e-15 * (1 + abs(w * want))  # quadrature at 20 digits
            assert abs(dil[p * N + q] - w * want) < mpmath.mpf(10) ** -40
        assert abs(_polar_norm(p) - want) < 1e-15 * want


def _polar_dilation(p, q):
    """(1/(n T^2)) int d^2V m V_x V_y S_p V.d/dV (f_M m V_x V_y S_q) at b = 1, in polar coordinates.

    V.d/dV (V_x V_y phi) = V_x V_y (2 phi + V phi'), phi = e^{-V^2} S_q(V^2), with
    d/dx L_q^{(2)}(x) = -L_{q-1}^{(3)}(x) (DLMF 18.9.23); the angle gives int cos^2 sin^2 = pi/4 and
    m^2/T^2 (b/pi) = 4/pi.
    """

    def integrand(V):
        x = V * V
        sq = _laguerre(q, 2, x)
        dsq = -_laguerre(q - 1, 3, x) if q else 0
        return V**5 * _laguerre(p, 2, x) * mpmath.exp(-x) * (2 * sq - 2 * x * sq + 2 * x * dsq)

    return 4 / mpmath.pi * mpmath.pi / 4 * mpmath.quad(integrand, [0, 3, 8, mpmath.inf])


def _polar_norm(p):
    """(1/(n T^2)) int d^2V m^2 V_x^2 V_y^2 S_p^2 f_M at b = 1, in polar coordinates."""
    return 4 / mpmath.pi * mpmath.pi / 4 * mpmath.quad(lambda V: V**5 * mpmath.exp(-V * V) * _laguerre(p, 2, V * V) ** 2,
                                                       [0, 3, 8, mpmath.inf])


def test_maxwell_moments_against_quadrature():
    """<x^k S^(m)(x)>_M with S^(m) = L_m^{(0)} and the d = 2 Maxwellian weight e^{-x} dx (x = bV^2)."""
    mpmath.mp.dps = 30
    M = EQ.maxwell_moments()
    for k in range(K + 1):
        for m in range(K + 1):
            want = mpmath.quad(lambda x, k=k, m=m: x**k * _laguerre(m, 0, x) * mpmath.exp(-x), [0, 10, 40, mpmath.inf])
            assert abs(M[k * (K + 1) + m] - want) < 1e-18 * (1 + abs(want))  # 30-digit quadrature
    assert np.allclose(E.maxwell_moments(), [float(v) for v in M], rtol=1e-15, atol=0)


# ------------------------------------------------------------------ the shift term and the homogeneous moments
@pytest.mark.parametrize("point", [(0.8, 1.7, 0.3, 0.75), (1.0, 1.0, 0.5, 0.6), (1.4, 0.9, 0.7, 1.0)])
def test_lambda_sonine_against_cubature(point):
    """T_i Lambda~^p_ij = -2 b_i int Theta (s.g) s_y f_i (-2 b_j V_2x) f_j [psi_p(V1') - psi_p(V1)] (per n_j sigma^2 chi)."""
    b_i, b_j, mu_ji, alpha = point
    A = mu_ji * (1 + alpha)

    def F_(V1, V2, s, sg):
        V1p = V1 - A * sg * s
        x1, x1p = b_i * np.sum(V1 * V1, 0), b_i * np.sum(V1p * V1p, 0)
        D = np.array([V1p[0] * V1p[1] * _shear(p, x1p) - V1[0] * V1[1] * _shear(p, x1) for p in range(N)])
        return [(-2 * b_i * (-2 * b_j * V2[0]) * s[1] * D, np.ones((1, D.shape[1])))]

    mpmath.mp.dps = 50
    want = _mp_floats(EQ.lambda_sonine(*(mpmath.mpf(v) for v in point)))
    got = np.array(E.lambda_sonine(*point), dtype=float)
    # psi_p(V1') V_2x (s.g): degree 2N + 2 in the velocities; 2 (2N) + 2 in phi (V1' and s_y, s.g)
    cub, err = _cubature(F_, b_i, b_j, 2 * N + 2, 4 * N + 2)
    scale = np.max(np.abs(want))  # the p = 0 element sets the scale; higher p vanish as w^p
    for p in range(N):
        assert abs(cub[p] - want[p]) <= max(10 * err[p], 1e-13 * scale), (p, cub[p], want[p], err[p])  # rounding
        assert abs(got[p] - want[p]) <= 1e-13 * scale  # closed form pi A^(p+1) w^p (u w + v): well conditioned


@pytest.mark.parametrize("point", [(0.9, 1.2, 0.55, 0.7), (1.0, 1.0, 0.5, 0.8)])
def test_homogeneous_moments_against_cubature(point):
    """moments_sonine and moments_quadratic: int (b_i V1^2)^k J_ij[f_i, f_j] with f = f_M [1 + sum a_m L_m(bV^2)]."""
    b_i, b_j, mu_ji, alpha = point
    A = mu_ji * (1 + alpha)
    KQ = E.QMAX

    def F_(V1, V2, s, sg):
        V1p = V1 - A * sg * s
        x1, x1p, x2 = b_i * np.sum(V1 * V1, 0), b_i * np.sum(V1p * V1p, 0), b_j * np.sum(V2 * V2, 0)
        dk = np.array([x1p**k - x1**k for k in range(1, K + 1)])
        one = np.ones((1, dk.shape[1]))
        lin = np.concatenate([one] + [_scalar(m, x1)[None] for m in range(2, K + 1)]
                             + [_scalar(m, x2)[None] for m in range(2, K + 1)])
        s1 = np.array([_scalar(m, x1) for m in range(2, KQ + 1)])
        s2 = np.array([_scalar(l, x2) for l in range(2, KQ + 1)])
        quad = (s1[:, None, :] * s2[None]).reshape((KQ - 1) ** 2, -1)
        return [(dk, lin), (dk[:KQ], quad)]

    mpmath.mp.dps = 50
    mp = [mpmath.mpf(v) for v in point]
    want = np.concatenate([_mp_floats(EQ.moments_sonine(*mp)), _mp_floats(EQ.moments_quadratic(*mp))])
    got = np.concatenate([np.array(E.moments_sonine(*point), float), np.array(E.moments_quadratic(*point), float)])
    # (x1'^k - x1^k) S_m (s.g): degree 2K + 2K + 1 in the velocities, 4K + 1 in phi
    cub, err = _cubature(F_, b_i, b_j, 4 * K + 1, 4 * K + 1)
    nlin = K * (1 + 2 * (K - 1))
    for n in range(len(want)):
        k = n // (1 + 2 * (K - 1)) + 1 if n < nlin else (n - nlin) // (KQ - 1) ** 2 + 1
        # scale of the k-th moment: its Maxwellian value W_k (the a-coefficients are of that size times O(k!))
        scale = abs(want[(k - 1) * (1 + 2 * (K - 1))]) * math.factorial(k)
        assert abs(cub[n] - want[n]) <= max(10 * err[n], 1e-12 * scale), (n, cub[n], want[n], err[n])
        assert abs(got[n] - want[n]) <= 1e-11 * scale, (n, got[n], want[n])  # rendering, as in d = 3


# ------------------------------------------------------------------ float vs 50 digits
@pytest.mark.parametrize("bi, bj, mji, a", [(0.7, 1.9, 0.3, 0.8), (1.0, 1e-3, 0.9, 0.5), (1.0, 1e3, 1e-3, 0.2),
                                            (0.2, 0.25, 0.5, 0.999999), (1 / 2.6, 3.7 / 2.6, 3.7 / 4.7, 0.9)])
def test_float_elements_agree_with_50_digits(bi, bj, mji, a):
    mpmath.mp.dps = 50
    m = [mpmath.mpf(v) for v in (bi, bj, mji, a)]
    f = F.tau_pair(bi, bj, mji, 1 - mji, a)
    g = Q.tau_pair(m[0], m[1], m[2], 1 - m[2], m[3])
    # as the d = 3 test: per element (the theta-Horner numerators cancel far from theta = 1)
    for x, y in zip(f, g):
        assert abs(x - float(y)) <= 1e-8 * abs(float(y))
    fs, gs = F.tau_self(bi, a), Q.tau_self(m[0], m[3])
    assert max(abs(x - float(y)) for x, y in zip(fs, gs)) < 1e-11 * max(abs(float(y)) for y in gs)
    for fn, tol in ((E.lambda_sonine, 1e-12), (E.moments_sonine, 1e-8), (E.moments_quadratic, 1e-8)):
        x = np.array(fn(bi, bj, mji, a), dtype=float)
        y = _mp_floats(getattr(EQ, fn.__name__)(*m))
        # lambda: closed form, 1e-12 of the largest element; moments: per element, as the tau cores
        ref = np.max(np.abs(y)) if fn is E.lambda_sonine else np.abs(y)
        assert np.all(np.abs(x - y) <= tol * ref + 1e-300), fn.__name__


def test_same_names_and_shapes_as_d3():
    """The kernel calls either module the same way: same functions, arguments, OUTPUTS and constants."""
    import inspect

    from granvisc._generated import sonine as F3
    from granvisc._generated import sonine_enskog as E3

    for m2, m3 in ((F, F3), (E, E3), (Q, F3), (EQ, E3)):
        assert m2.__all__ == m3.__all__
        assert m2.OUTPUTS == m3.OUTPUTS
        for name in m3.__all__:
            assert inspect.signature(getattr(m2, name)) == inspect.signature(getattr(m3, name))
        assert m2.DIMENSION == 2 and not hasattr(m3, "DIMENSION")
    assert (F.NMAX, F.NMAX_ELASTIC, E.KMAX, E.QMAX) == (F3.NMAX, F3.NMAX_ELASTIC, E3.KMAX, E3.QMAX)


def test_generated_d2_files_are_not_edited():
    """Header hashes of the d = 2 files: the body's content hash (the inputs hash is the manifest's)."""
    from derivations import _manifest

    for name in ("sonine_d2.py", "sonine_d2_mp.py", "sonine_enskog_d2.py", "sonine_enskog_d2_mp.py"):
        text = (_manifest.OUT_DIR / name).read_text()
        hashes = _manifest.read_hashes(text)
        assert hashes["content"] == _manifest.content_hash(_manifest.split(text)[1]), name


# ------------------------------------------------------------------ dilute elastic disks: the viscosity sequence
def test_elastic_disks_converge_to_gass():
    seq = _elastic_sequence(Q.NMAX_ELASTIC, Q)
    t00 = Q.elastic_one_species()[0]
    print("\nelastic hard disks, dilute: eta_N / eta_1")
    for n, r in enumerate(seq, 1):
        print(f"  N = {n}: {mpmath.nstr(r, 12)}" + ("" if n == 1 else f"   (+{float(r - seq[n - 2]):.2e})"))
    # first Sonine: tau^00 = sqrt(2 pi) per n sigma at b = 1, i.e. eta* = 1 in the contract's units
    # (nu = sqrt(pi) n sigma v_0, v_0 = sqrt(2) b^(-1/2) for one species): eta*_1 = nu/tau^00 = 1
    assert abs(t00 - mpmath.sqrt(2 * mpmath.pi)) < mpmath.mpf(10) ** -45
    assert abs(seq[1] - mpmath.mpf(51) / 50) < mpmath.mpf(10) ** -40  # 1 + 1/50, exact in the twin
    assert all(b > a for a, b in zip(seq, seq[1:]))  # variational: monotone from below
    d = [b - a for a, b in zip(seq, seq[1:])]
    assert all(y < 0.5 * x for x, y in zip(d, d[1:]))  # contracting (measured ratios 0.11 .. 0.31)
    # Gass (1971): 1.0219...; N = 8 gives 1.0219701 and the last increment is 1.0e-6
    assert mpmath.mpf("1.0219") < seq[-1] < mpmath.mpf("1.0220")


# ------------------------------------------------------------------ exact (SymPy) checks
@pytest.mark.sympy
def test_second_sonine_exact_in_d2_and_d3():
    """eta_2/eta_1 = 1 + 1/50 (disks) and 1 + 3/202 (spheres, Chapman-Cowling 10.21) from the same d-general code."""
    import sympy as sp

    from derivations import sonine as S

    for d, want in ((2, 1 + sp.Rational(1, 50)), (3, 1 + sp.Rational(3, 202))):
        t = sp.Matrix(S.one_species_elastic(2, d))
        ratio = sp.nsimplify(sp.simplify(t.LUsolve(sp.Matrix([1, 0]))[0] * t[0, 0]))
        assert ratio == want, (d, ratio)
    # eta*_1 of the contract: (d + 2) Gamma(d/2) / (4 pi^((d-2)/2)) = nu / tau^00 with nu/tau-units
    # sqrt(pi) n sigma^(d-1) v_0 = sqrt(2 pi) b^(-1/2) (one species)
    for d in (2, 3):
        t00 = S.one_species_elastic(1, d)[0][0]
        want = (d + 2) * sp.gamma(sp.Rational(d, 2)) / (4 * sp.pi ** sp.Rational(d - 2, 2))
        assert sp.simplify(sp.sqrt(2 * sp.pi) / t00 - want) == 0


@pytest.mark.sympy
def test_free_cooling_a2_is_van_noije_ernst_in_d2():
    """K = 2, one species, free cooling, linear convention (granvisc._sonine_state): the vNE closed form, exactly.

    Moment equations (35) x (bV^2)^k, k = 1, 2: zeta = -(2/d) W_1(a) (<x> = d/2), W_2(a) + 2 zeta <x^2>(a) = 0
    with the product zeta <x^2> linearized (zeta_0 M_22 a + M_20 delta zeta); M_20 = <x^2>_M and
    M_22 = <x^2 S_2>_M from the Laguerre integrals here, S_2 = L_2^{(d/2-1)}.  The collision moments W_k
    are the derivation's (what is tested); d = 3 is today's cumulant equation (the same formula at d = 3).
    """
    import sympy as sp

    from derivations import sonine_enskog as SE

    al = sp.Symbol("alpha", positive=True)
    x = sp.Symbol("x", positive=True)
    for d in (2, 3):
        h = sp.Rational(d, 2)
        S2 = sp.assoc_laguerre(2, h - 1, x)  # x^2/2 - (d+2)x/2 + d(d+2)/8
        def avg(f, h=h):
            return sp.integrate(f * x ** (h - 1) * sp.exp(-x), (x, 0, sp.oo)) / sp.gamma(h)

        M20, M22 = avg(x**2), avg(x**2 * S2)
        W = SE.moment_cores(2, d)
        A = (1 + al) / 2
        val = {k: [sp.simplify(c.as_expr(sp.Integer(1), A)) for c in row] for k, row in W.items()}
        W1, W1a = val[1][0], val[1][1] + val[1][2]  # a_i = a_j = a (one species)
        W2, W2a = val[2][0], val[2][1] + val[2][2]
        z0, za = -2 * W1 / d, -2 * W1a / d
        a2 = -(W2 + 2 * z0 * M20) / (W2a + 2 * z0 * M22 + 2 * M20 * za)
        vne = 16 * (1 - al) * (1 - 2 * al**2) / (9 + 24 * d - al * (41 - 8 * d) + 30 * (1 - al) * al**2)
        assert sp.simplify(a2 - vne) == 0, d


@pytest.mark.sympy
def test_y_moment_symbolic_d_specializes():
    """The y moment is derived for symbolic d (a polynomial in d); at d = 2, 3 it is the integer-d table."""
    import sympy as sp

    from derivations import sonine as S

    d = sp.Symbol("d", positive=True)
    for a, c, k in [(0, 0, 0), (1, 0, 2), (2, 1, 1), (1, 2, 2), (3, 0, 4)]:
        sym = S._y_moment(a, c, k, d)
        for dv in (2, 3, 4):
            num = S._y_moment(a, c, k, dv)
            spec = {m: sp.expand(cf.subs(d, dv)) for m, cf in sym.items()}
            assert {m: cf for m, cf in spec.items() if cf} == {m: cf for m, cf in num.items() if cf}


@pytest.mark.sympy
def test_hemisphere_and_radial_factors_against_quadrature():
    """The angular numbers against quadrature: the arc integral (d = 2) and 2 pi/(m+1) (d = 3)."""
    import sympy as sp

    from derivations import sonine as S

    mpmath.mp.dps = 30
    for m in range(8):
        arc = mpmath.quad(lambda t, m=m: mpmath.cos(t) ** m, [-mpmath.pi / 2, mpmath.pi / 2])
        assert abs(sp.N(S.hemisphere_moment(m, 2), 30) - arc) < 1e-25
        assert S.hemisphere_moment(m, 3) == 2 * sp.pi / (m + 1)
        for l in range(8):
            rad = 2 * mpmath.pi * mpmath.quad(lambda r, l=l: r ** (l + 1) * mpmath.exp(-r * r), [0, mpmath.inf])
            assert abs(sp.N(S.radial_moment(l, 2), 30) - rad) < 1e-25


@pytest.mark.slow
@pytest.mark.sympy
def test_d_general_code_at_d3_renders_the_committed_d3_modules():  # ~100 s: the d = 3 modules, d-general derivation
    """The d-general code at d = 3 renders today's generated sonine / sonine_enskog bodies byte for byte."""
    from derivations import _manifest, codegen
    from derivations import emit_sonine as ES

    mods = {m.stem: m for m in ES.sonine_modules()}
    for stem in ("sonine", "sonine_enskog"):
        files = codegen.build_module(mods[stem], "0" * 64)
        for name, text in files.items():
            committed = (_manifest.OUT_DIR / name).read_text()
            assert _manifest.split(text)[1] == _manifest.split(committed)[1], name
