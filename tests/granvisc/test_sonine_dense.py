"""Beyond the first Sonine approximation: dense mixtures and the homogeneous state with a_2..a_K.

Expected values come from the literature or from independent computations, never from the code
under test: cubature of the defining integrals (the shift term (C2), the collision moments), the
first-Sonine results of the existing engine (N = 1), the one-species van Noije-Ernst state, the
exchange of identical species, and a 50-digit rendering of the order-N system.  (Moved from
tests/granvisc/test_sonine_dilute.py, which keeps the matrix elements and the dilute solver.)
"""

import math

import mpmath
import numpy as np
import pytest

import granvisc as gv
from _sonine import _elastic_sequence, _laguerre, _swap
from granvisc import sonine as GS
from granvisc._generated import sonine_enskog as FE
from granvisc._generated import sonine_enskog_mp as QE
from granvisc._generated import sonine_mp as Q

N = Q.NMAX


def _cub_grid(orders=(8, 8, 10, 16)):
    """Nodes of tests/_cubature.py (another engineer's deterministic rule, read-only): exact for the
    polynomial integrands below (degree <= 14 in y and |g|, <= 13 in u, trigonometric degree <= 13)."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[1]))  # tests/, the shared helpers
    import _cubature

    return _cubature._grid(*orders)


def _physical(grid, b_i, b_j):
    y, r, s, w = grid
    B = b_i + b_j
    g = np.zeros_like(y)
    g[:, 2] = r / np.sqrt(b_i * b_j / B)
    y = y / np.sqrt(B)
    return y + (b_j / B) * g, y - (b_i / B) * g, s, w


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def _scalar_sonine(m, x):
    """S^(m)_{1/2}(x) by its explicit sum (Chapman-Cowling 7.51,3; independent of the derivation's)."""
    return sum((-x) ** r * math.gamma(m + 1.5) / (math.factorial(r) * math.factorial(m - r) * math.gamma(r + 1.5))
               for r in range(m + 1))


def _lambda_by_cubature(b_i, b_j, mu_ji, alpha, grid):
    """T_i Lambda~^p_ij per n_j sigma^3 chi from the defining integral (C2) with psi_p = V_xV_yS_p(b_iV^2).

    Isotropy as in tests/_cubature.py (Q_{ab,c,d} = A d_ab d_cd + C (d_ac d_bd + d_ad d_bc), xyyx component
    C = (3 Q_{ab,ab} - Q_{aa,cc})/30), the gradient d f_j/dV_2x = -2 b_j V_2x f_j and the prefactor -2 b_i.
    """
    V1, V2, s, w = _physical(grid, b_i, b_j)
    sg = _dot(s, V1 - V2)
    V1p = V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s
    x1, x1p = b_i * _dot(V1, V1), b_i * _dot(V1p, V1p)
    out = []
    for p in range(N):
        Sp, Spp = _laguerre(p, x1), _laguerre(p, x1p)
        q2 = _dot(V1p, s) * _dot(V1p, V2) * Spp - _dot(V1, s) * _dot(V1, V2) * Sp
        q1 = (_dot(V1p, V1p) * Spp - _dot(V1, V1) * Sp) * _dot(s, V2)
        out.append(-2 * b_i * np.dot(w, sg * (-2 * b_j) * (3 * q2 - q1) / 30))
    return np.array(out)


@pytest.mark.parametrize("point", [(0.9, 1.2, 0.55, 0.7), (1.0, 1.0, 0.5, 0.8)])
def test_lambda_sonine_against_cubature_of_c2(point):  # ~3.5 s each (655k nodes)
    bi, bj, mji, a = point
    want = _lambda_by_cubature(bi, bj, mji, a, _cub_grid())
    mpmath.mp.dps = 50
    exact = np.array([float(v) for v in QE.lambda_sonine(*(mpmath.mpf(v) for v in point))])
    # an exact rule of a polynomial integrand vs the 50-digit twin: rounding only (the gain - loss difference of
    # the p = 5 integrand cancels in the cubature too), measured 4e-14 of the largest element
    np.testing.assert_allclose(want, exact, rtol=0, atol=1e-12 * np.max(np.abs(exact)))
    got = np.array(FE.lambda_sonine(bi, bj, mji, a))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.max(np.abs(exact)))  # as above: the cubature's
    from granvisc._generated import pairs as P

    assert got[0] == pytest.approx(P.lambda_pair(bi, bj, mji, a), rel=1e-14)  # p = 0 is (49)/(C6)


@pytest.mark.sympy
def test_lambda_p0_is_the_first_sonine_lambda_symbolically():
    import sympy as sp

    from derivations import sonine_enskog as SE
    from derivations import viscosity as V

    assert sp.simplify(SE.lambda_pair(1)[0] - V.lambda_pair()[0]) == 0


def test_lambda_closed_form_at_rational_points():
    """pi A^(p+1) w^p (u_p w + v_p), u_p = -(2/5)(-1)^p Gamma(p+5/2)/(Gamma(5/2) p!), v_p = u_p (2p+2)/(2p+3),
    w = A(1+theta)/theta - 2 (found by the derivation), against the 50-digit twin of the generated code at
    points where it is evaluated with exact rational inputs (1e-40: 50-digit arithmetic)."""
    mpmath.mp.dps = 50
    for bi, bj, mji, a in [(1, mpmath.mpf(7) / 3, mpmath.mpf(3) / 8, mpmath.mpf(3) / 5), (2, 1, mpmath.mpf(1) / 2, 1)]:
        bi, bj = mpmath.mpf(bi), mpmath.mpf(bj)
        A = mji * (1 + a)
        w = A * (1 + bj / bi) / (bj / bi) - 2
        g = QE.lambda_sonine(bi, bj, mji, mpmath.mpf(a))
        for p in range(N):
            u = -mpmath.mpf(2) / 5 * (-1) ** p * mpmath.gamma(p + 2.5) / (mpmath.gamma(2.5) * mpmath.factorial(p))
            want = mpmath.pi * A ** (p + 1) * w**p * (u * w + u * (2 * p + 2) / (2 * p + 3))
            assert abs(g[p] - want) <= mpmath.mpf(10) ** -40 * (1 + abs(want))


def test_lambda_higher_rows_vanish_for_elastic_equal_temperatures():
    """Elastic, T_i = T_j (b_j/b_i = m_j/m_i): Lambda~^p = 0 for p >= 1 (Enskog: the dense kinetic problem is
    the dilute one times 1 + (8 pi/15) sum_j n_j sigma^3 chi mu_ji, Chapman-Cowling 16.4); the row scale is lambda_0."""
    for mi, mj in [(1.0, 1.0), (1.0, 4.0), (3.0, 0.2)]:
        lam = np.array(FE.lambda_sonine(mi / 2, mj / 2, mj / (mi + mj), 1.0))
        assert np.all(np.abs(lam[1:]) < 1e-13 * abs(lam[0]))  # measured 0 to 3e-16
    lam = np.array(FE.lambda_sonine(0.5, 0.5, 0.5, 0.7))
    assert np.all(np.abs(lam[1:]) > 1e-3 * abs(lam[0]))  # inelastic: the higher rows do enter


def test_collisional_transfer_sees_only_the_leading_coefficient():
    """The f^(1) part of (22): int Theta(s.g)(s.g)^2 s_x s_y V_x V_y S_q(bV^2) f_i,M f_j,M vanishes for q >= 1
    (the derivation's claim, derivations/sonine_enskog.py), by cubature of the defining integral."""
    grid = _cub_grid((8, 8, 6, 8))  # exact to degree 15 in y and |g| (q = 5: degree 14; one node fewer is not)
    for bi, bj in [(0.9, 1.2), (1.3, 0.4)]:
        V1, V2, s, w = _physical(grid, bi, bj)
        ww = _dot(s, V1 - V2) ** 2
        for V, b in ((V1, bi), (V2, bj)):
            k = [np.dot(w, ww * (3 * _dot(s, V) ** 2 - _dot(V, V)) / 30 * _laguerre(q, b * _dot(V, V))) for q in range(N)]
            assert abs(k[0]) > 0.01
            assert max(abs(v) for v in k[1:]) < 1e-12 * abs(k[0])  # rounding of an exact rule: measured 4e-14


@pytest.mark.parametrize("bi, bj, mji, a", [(0.7, 1.9, 0.3, 0.8), (1.0, 1e-3, 0.9, 0.5), (1.0, 1e3, 1e-3, 0.2),
                                            (0.2, 0.25, 0.5, 0.999999), (1 / 2.6, 3.7 / 2.6, 3.7 / 4.7, 0.9)])
def test_enskog_float_elements_agree_with_50_digits(bi, bj, mji, a):
    mpmath.mp.dps = 50
    args = (mpmath.mpf(bi), mpmath.mpf(bj), mpmath.mpf(mji), mpmath.mpf(a))
    f, g = FE.lambda_sonine(bi, bj, mji, a), QE.lambda_sonine(*args)
    # the closed form pi A^(p+1) w^p (u_p w + v_p): per element, measured worst 1.6e-14 (alpha = 0.999999, where
    # w = A(1+theta)/theta - 2 -> 0 carries the rounding of its inputs); 1e-12 leaves room for other platforms
    for x, y in zip(f, g):
        assert abs(x - float(y)) <= 1e-12 * abs(float(y))
    f, g = FE.moments_quadratic(bi, bj, mji, a), QE.moments_quadratic(*args)
    nq = (FE.QMAX - 1) ** 2
    for k in range(FE.QMAX):  # per moment k, relative to the row's largest entry: measured 1e-14
        row = [float(v) for v in g[k * nq:(k + 1) * nq]]
        assert max(abs(x - y) for x, y in zip(f[k * nq:(k + 1) * nq], row)) < 1e-11 * max(abs(v) for v in row)
    f, g = FE.moments_sonine(bi, bj, mji, a), QE.moments_sonine(*args)
    K, width = FE.KMAX, 2 * FE.KMAX - 1
    for k in range(K):  # per moment k (the rows of one equation): relative to the row's largest entry
        row = [float(v) for v in g[k * width:(k + 1) * width]]
        sc = max(abs(v) for v in row)
        assert max(abs(x - y) for x, y in zip(f[k * width:(k + 1) * width], row)) < 1e-9 * sc  # measured 4e-12


@pytest.mark.parametrize("thermostat", ["driven", "free"])
@pytest.mark.parametrize("cumulants", [True, False])
def test_dense_order_one_is_the_first_sonine_result(thermostat, cumulants):
    mix = gv.Mixture(mass_ratio=[1.0, 4.0, 0.1, 10.0, 1.0], size_ratio=[1.0, 1.5, 0.7, 2.0, 1.0],
                     x1=[0.5, 0.3, 0.9, 0.2, 0.5], phi=[0.2, 0.2, 0.35, 0.1, 0.45], alpha=[1.0, 0.8, 0.6, 0.5, 0.9])
    ref = gv.shear_viscosity(mix, thermostat, cumulants)
    K = 2 if cumulants else 0
    out = GS._solve(mix, 1, thermostat, K, GS._state_for(mix, K, None))
    # the same derived terms in other renderings and LAPACK: measured 7e-16; asserted 1e-13 as in the issue
    np.testing.assert_allclose(out["eta_k"], ref.eta_kinetic, rtol=1e-13)
    np.testing.assert_allclose(out["etai"], ref.eta_kinetic_species, rtol=1e-13)
    np.testing.assert_allclose(out["eta_k"] + out["eta_c"], ref.eta, rtol=1e-13)
    np.testing.assert_allclose(out["pressure"], ref.pressure, rtol=1e-13)
    same = GS.shear_viscosity_sonine(mix, 1, thermostat, cumulants)  # the public order 1 delegates: same bits
    assert np.array_equal(same.eta, ref.eta)


@pytest.mark.parametrize("n", [2, 4, 6])
def test_dense_exchange_and_identical_species_change_nothing(n):
    mix = gv.Mixture(mass_ratio=[4.0, 0.3], size_ratio=[1.3, 0.8], x1=[0.4, 0.7], phi=0.25,
                     alpha_ij=[[[0.8, 0.7], [0.7, 0.9]], [[0.95, 0.6], [0.6, 0.75]]])
    r, q = GS.shear_viscosity_sonine(mix, n), GS.shear_viscosity_sonine(_swap(mix), n)
    for name in ("eta", "eta_kinetic", "eta_collisional", "pressure"):  # an exact symmetry: rounding only
        np.testing.assert_allclose(getattr(q, name), getattr(r, name), rtol=1e-12)
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.3, alpha=0.7)
    two = gv.Mixture(mass_ratio=1.0, size_ratio=1.0, x1=0.3, phi=0.3, alpha=0.7)
    a, b = GS.shear_viscosity_sonine(one, n), GS.shear_viscosity_sonine(two, n)
    for name in ("eta", "eta_kinetic", "eta_collisional", "pressure"):
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-12)


def test_dense_is_continuous_at_phi_zero():
    mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.3, x1=0.4, phi=[0.0, 1e-9], alpha=0.8)
    for n in (2, 5):
        r = GS.shear_viscosity_sonine(mix, n)
        # O(phi) = 1e-9 terms with O(1) coefficients
        assert r.eta[1] == pytest.approx(r.eta[0], rel=1e-8)
        assert r.eta_collisional[0] == 0 and 0 < r.eta_collisional[1] < 1e-8


def _table(title, cols, seq):
    print(f"\n{title}")
    for n, row in enumerate(seq, 1):
        print(f"  N = {n}: " + "  ".join(f"{v:.9f}" for v in row))
    print("  columns: " + ", ".join(cols))


def test_elastic_dense_one_species_follows_the_dilute_sequence():
    """Elastic one species: Lambda~^p>=1 = 0, so eta^k_N/eta^k_1 is the dilute (Pekeris-Alterman) sequence at any
    phi, and eta_N = eta^k_N (1 + 8 phi chi/5) + the N-independent bulk term of (57) (Chapman-Cowling 16.41)."""
    phis = [0.1, 0.2, 0.4]
    mix = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=phis, alpha=1.0)
    dil = _elastic_sequence(N)
    chi = mix.chi[..., 0, 0]
    # (57): (4/5) sqrt(mT/pi) phi n chi sigma (1 + alpha) in the units nu/(nT), nu = sqrt(pi) n sigma^2 v0,
    # v0 = 2 sqrt(T/m), n sigma^3 = 6 phi/pi: 96 phi^2 chi/(5 pi)
    bulk = 96 * np.array(phis) ** 2 * chi / (5 * np.pi)
    seq = []
    r1 = GS.shear_viscosity_sonine(mix, 1)
    for n in range(1, N + 1):
        r = GS.shear_viscosity_sonine(mix, n) if n > 1 else r1
        np.testing.assert_allclose(r.eta_kinetic / r1.eta_kinetic, float(dil[n - 1]), rtol=1e-13)  # measured 4e-16
        np.testing.assert_allclose(r.eta, r.eta_kinetic * (1 + 1.6 * np.array(phis) * chi) + bulk, rtol=1e-13)
        seq.append(r.eta / r1.eta)
    _table("elastic one species, dense: eta_N/eta_1", [f"phi = {p}" for p in phis], seq)


def test_elastic_dense_binary_converges_monotonically():
    """Elastic mixtures: eta - bulk = T sum_i eta^k_i (1/T - Lambda~_i) is the variational functional, so eta_N rises."""
    mix = gv.Mixture(mass_ratio=[4.0, 10.0], size_ratio=[1.0, 2.0], x1=[0.5, 0.2], phi=0.2, alpha=1.0)
    seq = np.array([GS.shear_viscosity_sonine(mix, n).eta for n in range(1, N + 1)])
    _table("elastic binary, phi = 0.2: eta*_N", ["(m1/m2, s1/s2, x1) = (4, 1, 0.5)", "(10, 2, 0.2)"], seq)
    d = np.diff(seq, axis=0)
    assert np.all(d > 0) and np.all(d[1:] < 0.5 * d[:-1])
    assert np.all(d[-1] / seq[-1] < 2e-5)  # measured 2.5e-6 and 8.6e-6


@pytest.mark.parametrize("thermostat", ["driven", "free"])
def test_inelastic_dense_sequences_converge(thermostat):
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.2, alpha=[0.9, 0.7])
    two = gv.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=[0.9, 0.7])
    for mix, name in ((one, "one species"), (two, "m1/m2 = 4, x1 = 1/2")):
        seq = np.array([GS.shear_viscosity_sonine(mix, n, thermostat).eta for n in range(1, N + 1)])
        _table(f"{name}, phi = 0.2, {thermostat}: eta*_N", ["alpha = 0.9", "alpha = 0.7"], seq)
        assert np.all(np.abs(np.diff(seq, axis=0))[-1] < 1e-3 * seq[-1])  # measured <= 4e-5 (see the tables)
        assert np.all(np.abs(seq[-1] / seq[0] - 1) < 0.02)  # beyond-first-Sonine corrections of a few 1e-3
    r = GS.shear_viscosity_sonine(two, "auto", thermostat, rtol=1e-4)
    assert np.all(r.ok) and np.all(r.eta_collisional > 0)


# ================================================================== homogeneous state with a_2..a_K
def _wmat(mix):
    m, x, d, chi, alpha, phi = GS._flat(mix)
    sig = 0.5 * (d[:, :, None] + d[:, None, :])
    return m, x, x[:, None, :] * sig**2 * chi, alpha, d


def test_order_two_moment_equations_give_the_first_sonine_state():
    """K = 2 through the new moment equations (own root from a perturbed start) = the library's (35) state."""
    mix = gv.Mixture(mass_ratio=[4.0, 0.1, 10.0, 1.0], size_ratio=[1.0, 0.7, 2.0, 1.3], x1=[0.5, 0.9, 0.2, 0.4],
                     phi=[0.0, 0.35, 0.1, 0.2], alpha_ij=[[[0.9, 0.8], [0.8, 0.7]]] * 4)
    ref = gv.homogeneous_state(mix)
    m, x, w, alpha, d = _wmat(mix)
    lt = np.log(ref.gamma) - np.log(ref.gamma[:, -1:]) + np.array([0.05, 0.0])
    lt, conv = GS._kstate_root(m, x, w, alpha, lt, 2, np.ones(len(lt), bool))
    g, a, z = GS._kstate_eval(m, x, w, alpha, lt, 2)
    assert np.all(conv)
    np.testing.assert_allclose(g, ref.gamma, rtol=1e-11)  # two root searches to ~1e-13; measured 2e-14
    np.testing.assert_allclose(2 * a[:, :, 0], ref.c, rtol=1e-10, atol=1e-14)  # measured 3e-13
    np.testing.assert_allclose(np.sum(x * g * z, 1) / GS._nu_ref(m, d, mix.reference), ref.zeta, rtol=1e-11)


def test_one_species_order_two_is_van_noije_ernst():
    """a_2 = 16 (1 - alpha)(1 - 2 alpha^2)/(81 - 17 alpha + 30 alpha^2 (1 - alpha)) (van Noije and Ernst,
    Granular Matter 1, 57 (1998); = c/2 of (56))."""
    al = np.array([0.95, 0.8, 0.6, 0.3])
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.0, alpha=al)
    m, x, w, alpha, d = _wmat(one)
    _, a, _ = GS._kstate_eval(m, x, w, alpha, np.zeros((4, 1)), 2)
    want = 16 * (1 - al) * (1 - 2 * al**2) / (81 - 17 * al + 30 * al**2 * (1 - al))
    np.testing.assert_allclose(a[:, 0, 0], want, rtol=1e-12)  # exact rational functions; measured 4e-15


def _one_species_moments_by_cubature(alpha, K, grid):
    """W_k = int (V^2)^k J[f, f] per n^2 sigma^2 chi at b = 1, k = 1..K, linear in a_2..a_K: (K, 1 + (K-1)) array.

    Direct integration of the defining moments of (35) with f = f_M [1 + sum_m a_m S^(m)_{1/2}(V^2)] (both
    collision partners carry the same a_m: coefficient = S_m(x_1) + S_m(x_2)); the collision rule (3).
    """
    V1, V2, s, w = _physical(grid, 1.0, 1.0)
    sg = _dot(s, V1 - V2)
    V1p = V1 - (0.5 * (1 + alpha) * sg)[:, None] * s
    x1, x2, x1p = _dot(V1, V1), _dot(V2, V2), _dot(V1p, V1p)
    out = np.zeros((K, K))
    for k in range(1, K + 1):
        d = sg * (x1p**k - x1**k)
        out[k - 1, 0] = np.dot(w, d)
        for mm in range(2, K + 1):
            out[k - 1, mm - 1] = np.dot(w, d * (_scalar_sonine(mm, x1) + _scalar_sonine(mm, x2)))
    return out


@pytest.mark.parametrize("K", [3, pytest.param(4, marks=pytest.mark.slow)])  # K = 4: ~8 s (2.2 M nodes)
def test_one_species_sonine_coefficients_against_a_direct_moment_integration(K):
    """a_2..a_K of one species (free cooling = driven: the state is the same) from the moment equations
    -k zeta <x^k> = W_k, linearized as documented (granvisc.sonine._kstate_eval), with every ingredient
    recomputed here: W_k by cubature of the defining integrals, <x^k S_m>_M = sum_r s_mr Gamma(k+r+3/2)/Gamma(3/2).
    """
    # exact rules: y, |g| to degree 13 (K = 3) / 17 (K = 4), u to 2K + 1, azimuth to 2K
    grid = _cub_grid((7, 7, 5, 8) if K == 3 else (9, 9, 6, 10))
    al = [0.9, 0.7, 0.5]
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.0, alpha=al)
    st = GS.homogeneous_state_sonine(one, K)

    def mom(k, mm):  # <x^k S_m(x)>_M
        return sum((-1) ** r * math.gamma(mm + 1.5) / (math.factorial(r) * math.factorial(mm - r) * math.gamma(r + 1.5))
                   * math.gamma(k + r + 1.5) / math.gamma(1.5) for r in range(mm + 1))

    rows = []
    for p, a_ in enumerate(al):
        W = _one_species_moments_by_cubature(a_, K, grid)
        z0, zl = -2 / 3 * W[0, 0], -2 / 3 * W[0, 1:]
        A = np.zeros((K - 1, K - 1))
        r = np.zeros(K - 1)
        for kk, k in enumerate(range(2, K + 1)):
            A[kk] = W[k - 1, 1:] + k * mom(k, 0) * zl + k * z0 * np.array([mom(k, mm) for mm in range(2, K + 1)])
            r[kk] = -(W[k - 1, 0] + k * z0 * mom(k, 0))
        want = np.linalg.solve(A, r)
        # exact rules; the linear solve of nearly cancelling moment equations: measured 2e-12 relative
        np.testing.assert_allclose(st.a[p, 0], want, rtol=1e-9, atol=1e-13)
        rows.append(want)
    print(f"\none species, K = {K}: a_2..a_{K} (alpha = {al})")
    for a_, row in zip(al, rows):
        print(f"  alpha = {a_}: " + "  ".join(f"{v:+.6f}" for v in row))


def test_sonine_coefficients_stay_near_van_noije_ernst_and_the_binary_state_is_symmetric():
    al = np.array([0.9, 0.8, 0.7, 0.6, 0.5])
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.0, alpha=al)
    print("\none species: a_2 (K = 2), a_2, a_3 (K = 3), a_2, a_3 (K = 5); van Noije-Ernst a_2")
    vne = 16 * (1 - al) * (1 - 2 * al**2) / (81 - 17 * al + 30 * al**2 * (1 - al))
    s2, s3, s5 = (GS.homogeneous_state_sonine(one, K) for K in (2, 3, 5))
    for i, a_ in enumerate(al):
        print(f"  alpha = {a_}: {s2.a[i, 0, 0]:+.6f}  {s3.a[i, 0, 0]:+.6f} {s3.a[i, 0, 1]:+.6f}  "
              f"{s5.a[i, 0, 0]:+.6f} {s5.a[i, 0, 1]:+.6f}   vNE {vne[i]:+.6f}")
    # a_3 is a correction to the a_2-only state: |a_3| < |a_2| for alpha >= 0.6 here (measured 0.1-0.25 of it ...)
    assert np.all(np.abs(s3.a[:, 0, 0] - vne) < 0.2 * np.abs(vne) + 2e-3)  # ... and a_2 moves by less than that
    # binary: exchange symmetry and the K-state feeding the viscosity
    mix = gv.Mixture(mass_ratio=[4.0, 0.3], size_ratio=[1.3, 0.8], x1=[0.4, 0.7], phi=[0.0, 0.2], alpha=0.8)
    st, sw = GS.homogeneous_state_sonine(mix, 3), GS.homogeneous_state_sonine(_swap(mix), 3)
    assert np.all(st.status == 0)
    np.testing.assert_allclose(sw.gamma[..., ::-1], st.gamma, rtol=1e-12)  # rounding of an exact symmetry
    np.testing.assert_allclose(sw.a[..., ::-1, :], st.a, rtol=1e-10, atol=1e-15)
    r = GS.shear_viscosity_sonine(mix, 3, cumulants=3, state=st)
    q = GS.shear_viscosity_sonine(mix, 3, cumulants=3)
    assert np.array_equal(r.eta, q.eta) and np.all(r.ok)
    np.testing.assert_allclose(r.c, 2 * st.a[..., 0], rtol=0)
    base = GS.shear_viscosity_sonine(mix, 3, cumulants=True)
    assert np.all(np.abs(r.eta / base.eta - 1) < 1e-2)  # a_3 moves gamma and zeta a little (measured < 1e-3)
    with pytest.raises(ValueError):
        GS.shear_viscosity_sonine(mix, 2, cumulants=4, state=st)
    with pytest.raises(ValueError):
        GS.shear_viscosity_sonine(mix, 2, cumulants=3, state=gv.homogeneous_state(mix))


def test_products_kept_variant_one_species_against_a_direct_moment_integration():
    """K = 2, products kept (linear=False): the moment equations of f_M (1 + a_2 S_2) exactly,
    W_2(a) + 2 zeta(a) <x^2>(a) = 0, zeta = -(2/3) W_1(a), W_k(a) = E[d_k] + a E[d_k (S(x1) + S(x2))]
    + a^2 E[d_k S(x1) S(x2)] (both partners carry a_2), a cubic in a_2; here every coefficient by cubature of the defining integrals and the root nearest the
    linear one by numpy.roots."""
    grid = _cub_grid((7, 7, 5, 8))  # degree <= 13 in y, |g|, <= 9 in u: exact
    al = [0.9, 0.6, 0.3]
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.0, alpha=al)
    nl = GS.homogeneous_state_sonine(one, 2, linear=False)
    lin = GS.homogeneous_state_sonine(one, 2)
    V1, V2, s, w = _physical(grid, 1.0, 1.0)
    for p, a_ in enumerate(al):
        sg = _dot(s, V1 - V2)
        V1p = V1 - (0.5 * (1 + a_) * sg)[:, None] * s
        x1, x2, x1p = _dot(V1, V1), _dot(V2, V2), _dot(V1p, V1p)
        S1, S2 = _scalar_sonine(2, x1), _scalar_sonine(2, x2)
        W = [[np.dot(w, sg * (x1p**k - x1**k) * f) for f in (1.0, S1 + S2, S1 * S2)] for k in (1, 2)]
        P1 = np.poly1d([W[0][2], W[0][1], W[0][0]]) * (-2 / 3)  # zeta(a)
        P2 = np.poly1d([W[1][2], W[1][1], W[1][0]])
        cubic = P2 + 2 * P1 * np.poly1d([15 / 4, 15 / 4])  # <x^2> = 15/4 (1 + a_2)
        roots = cubic.roots
        roots = roots[np.abs(roots.imag) < 1e-12].real
        want = roots[np.argmin(np.abs(roots - lin.a[p, 0, 0]))]
        assert nl.a[p, 0, 0] == pytest.approx(want, rel=1e-10)  # exact rules: measured 1e-13
    # the products matter only at strong inelasticity: relative change of a_2 (measured 2e-4, 0.3 %, 3 %)
    print("\none species, K = 2: a_2 linear vs products kept:", lin.a[:, 0, 0], nl.a[:, 0, 0])
    assert abs(nl.a[0, 0, 0] / lin.a[0, 0, 0] - 1) < 1e-3 and abs(nl.a[2, 0, 0] / lin.a[2, 0, 0] - 1) < 0.05


def _moments_by_cubature(b_i, b_j, mu_ji, alpha, K, grid, quadratic=False):
    """Defining integrals of moments_sonine (or moments_quadratic): E[(s.g)((b_iV_1'^2)^k - (b_iV_1^2)^k) * weight]
    with weight 1, S_m(b_iV_1^2), S_m(b_jV_2^2) (or S_m(b_iV_1^2) S_l(b_jV_2^2)), per n_i n_j sigma^2 chi."""
    V1, V2, s, w = _physical(grid, b_i, b_j)
    sg = _dot(s, V1 - V2)
    V1p = V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s
    x1, x2, x1p = b_i * _dot(V1, V1), b_j * _dot(V2, V2), b_i * _dot(V1p, V1p)
    S1 = {m: _scalar_sonine(m, x1) for m in range(2, K + 1)}
    S2 = {m: _scalar_sonine(m, x2) for m in range(2, K + 1)}
    rows = []
    for k in range(1, K + 1):
        d = w * sg * (x1p**k - x1**k)
        if quadratic:
            rows.append([np.dot(d, S1[m] * S2[l]) for m in range(2, K + 1) for l in range(2, K + 1)])
        else:
            rows.append([d.sum()] + [np.dot(d, S1[m]) for m in range(2, K + 1)] + [np.dot(d, S2[m]) for m in range(2, K + 1)])
    return np.array(rows)


@pytest.mark.parametrize("K", [4, pytest.param(5, marks=pytest.mark.slow)])  # K = 5: ~6 s (1 M nodes), kept slow
def test_homogeneous_moments_against_cubature(K):
    """Every generated homogeneous moment (k <= K, and the bilinear ones k, m, l <= QMAX) at an inelastic
    two-temperature point, against a cubature of its defining integral (exact rules: degree 4K + 1 in y, |g|)."""
    n = 2 * K + 1
    grid = _cub_grid((n, n, K + 2, 2 * K + 2))
    bi, bj, mji, a = 0.9, 1.3, 0.35, 0.75
    want = _moments_by_cubature(bi, bj, mji, a, K, grid)
    W = np.array(FE.moments_sonine(bi, bj, mji, a)).reshape(FE.KMAX, 2 * FE.KMAX - 1)[:K]
    cols = [0] + list(range(1, K)) + list(range(FE.KMAX, FE.KMAX + K - 1))
    for k in range(K):  # per moment, relative to the row's largest entry: measured 3e-14
        np.testing.assert_allclose(W[k, cols], want[k], rtol=0, atol=1e-11 * np.max(np.abs(want[k])))
    Kq = FE.QMAX
    wq = _moments_by_cubature(bi, bj, mji, a, Kq, _cub_grid((3 * Kq + 1, 3 * Kq + 1, Kq + 3, 3 * Kq + 2)),
                              quadratic=True)
    Q = np.array(FE.moments_quadratic(bi, bj, mji, a)).reshape(Kq, (Kq - 1) ** 2)
    for k in range(Kq):
        np.testing.assert_allclose(Q[k], wq[k], rtol=0, atol=1e-11 * np.max(np.abs(wq[k])))


def _mp_system(m, x, d, chi, alpha, gamma, c, zeta, kappa, n, dens):
    """The order-n system of one point at 50 digits from the _mp twins, written out here from the equations of
    granvisc.sonine's docstring (not from its code): rows (i, p), columns (j, q)."""
    from granvisc._generated import pairs_mp as PQ

    mp = mpmath.mpf
    s = len(m)
    M = mpmath.matrix(s * n, s * n)
    rhs = mpmath.matrix(s * n, 1)
    Nn = Q.NMAX
    norms, dil = Q.norms(), Q.dilation()
    for i in range(s):
        bi = mp(m[i]) / (2 * mp(gamma[i]))
        rhs[i * n] = 1 / mp(gamma[i])
        for j in range(s):
            bj = mp(m[j]) / (2 * mp(gamma[j]))
            sig = (mp(d[i]) + mp(d[j])) / 2
            wij = mp(x[j]) * sig**2 * mp(chi[i][j])
            mji = mp(m[j]) / (mp(m[i]) + mp(m[j]))
            a = mp(alpha[i][j])
            t = Q.tau_pair(bi, bj, mji, 1 - mji, a)
            for p in range(n):
                for q in range(n):
                    M[i * n + p, i * n + q] += wij * t[p * Nn + q]
                    if j != i:
                        M[i * n + p, j * n + q] += wij * t[Nn * Nn + p * Nn + q]
                    else:
                        M[i * n + p, i * n + q] += wij * t[Nn * Nn + p * Nn + q]
            f1, f2 = PQ.tau_first_slot_pair(bi, bj, mji, a), PQ.tau_second_slot_pair(bi, bj, mji, a)
            if j == i:  # c_i terms of (C7) in the leading block; first and second slot both carry c_i
                M[i * n, i * n] += wij * (f1[1] + f1[2] + f2[1] + f2[2]) * mp(c[i])
            else:
                M[i * n, i * n] += wij * f1[2] * mp(c[j])
                M[i * n, j * n] += wij * f2[1] * mp(c[i])
            lam = QE.lambda_sonine(bi, bj, mji, a)
            for p in range(n):
                rhs[i * n + p] -= mp(dens) * mp(x[j]) * sig**3 * mp(chi[i][j]) * lam[p] / mp(gamma[i])
        z = mp(zeta)
        for p in range(n):
            M[i * n + p, i * n + p] += (2 * z - z * mp(kappa) / 2) * norms[p]
            for q in range(n):
                M[i * n + p, i * n + q] += z / 2 * dil[p * Nn + q]
    return M, rhs


@pytest.mark.parametrize("n", [3, 6])
def test_dense_order_n_system_against_50_digits(n):
    """End to end at one dense inelastic binary point: the float system's eta^k_i against the same system built
    and solved at 50 digits (the homogeneous state is a common input)."""
    mpmath.mp.dps = 50
    mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.3, x1=0.4, phi=0.25, alpha=0.7)
    m, x, d, chi, alpha, phi = GS._flat(mix)
    st = gv.homogeneous_state(mix)
    gamma, c = st.gamma.reshape(1, 2), st.c.reshape(1, 2)
    zeta = np.reshape(st.zeta, (1,)) * GS._nu_ref(m, d, mix.reference)
    dens = GS._density(x, d, phi)
    Mf, rf = GS.sonine_matrix(m, x, d, chi, alpha, gamma, c, zeta, np.ones(1), n, True, dens)
    Xf = np.linalg.solve(Mf[0], rf[0])
    Mq, rq = _mp_system(m[0], x[0], d[0], chi[0], alpha[0], gamma[0], c[0], zeta[0], 1.0, n, dens[0])
    Xq = mpmath.lu_solve(Mq, rq)
    for i in range(2):  # X_{i,0} (eta^k_i): measured 3e-16 (n = 3), 6e-14 (n = 6: the tau^pq renderings)
        assert Xf[i * n] == pytest.approx(float(Xq[i * n]), rel=1e-11)
    # the matrices themselves, relative to each row's diagonal: measured 1e-15 (n = 3), 4e-12 (n = 6)
    for r in range(2 * n):
        assert max(abs(Mf[0][r, k] - float(Mq[r, k])) for k in range(2 * n)) < 1e-10 * abs(float(Mq[r, r]))
