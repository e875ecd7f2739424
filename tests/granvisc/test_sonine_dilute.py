"""Beyond the first Sonine approximation: matrix elements and the dilute solver.

Expected values come from the literature or from independent computations, never from
the code under test: the first-Sonine tau terms of the existing engine (C7)-(C8), the
second Sonine approximation of Chapman-Cowling (Sec. 10.21: eta_2/eta_1 = 1 + 3/202 for
elastic hard spheres), the Pekeris-Alterman value eta/eta_1 = 1.016034 (C. L. Pekeris and
Z. Alterman, PNAS 43, 998 (1957)), the Laguerre recurrences for the non-collisional terms,
a Monte Carlo estimate of each defining integral, and the 50-digit rendering.
"""

import math

import mpmath
import numpy as np
import pytest

from _sonine import _elastic_sequence, _laguerre, _swap
from granvisc._generated import sonine as F
from granvisc._generated import sonine_mp as Q

N = F.NMAX


# ------------------------------------------------------------------ staleness, structure
def test_generated_sonine_code_is_current():
    from derivations import _manifest  # one manifest for every generated module, the Sonine ones included

    assert _manifest.check() == []


def test_norms_and_dilation_follow_the_laguerre_recurrences():
    """N_p = Gamma(p+7/2)/(p! Gamma(7/2)) and V.d/dV -> 2(q+1) delta_{p,q+1} - (2q+5) delta_pq, times N_p.

    From x L_q'(x) = q L_q - (q+k) L_{q-1} and the three-term recurrence of L^{(k)}, k = 5/2
    (Abramowitz-Stegun 22.8.6, 22.7.12); the generated tables are direct integrations.
    """
    mpmath.mp.dps = 50
    norms = Q.norms()
    dil = Q.dilation()
    for p in range(N):
        want = mpmath.gamma(p + mpmath.mpf(7) / 2) / (mpmath.factorial(p) * mpmath.gamma(mpmath.mpf(7) / 2))
        assert abs(norms[p] - want) < mpmath.mpf(10) ** -40  # exact rationals in the mp twin
        for q in range(N):
            w = (2 * (q + 1) if p == q + 1 else 0) - ((2 * q + 5) if p == q else 0)
            assert abs(dil[p * N + q] - w * want) < mpmath.mpf(10) ** -40


# ------------------------------------------------------------------ N = 1 is today's tau
@pytest.mark.sympy
def test_first_order_is_the_first_sonine_tau():
    """p = q = 0 of both slots equals the existing engine's (C7)-(C8) pair terms at c = 0, symbolically."""
    import sympy as sp

    from derivations import sonine as S
    from derivations import viscosity as V

    assert sp.simplify(S.tau_first_slot_pair(1)[0][0] - V.tau_first_slot_pair()[0]) == 0
    assert sp.simplify(S.tau_second_slot_pair(1)[0][0] - V.tau_second_slot_pair()[0]) == 0


def test_first_order_generated_equals_the_generated_first_sonine_tau():
    """The float renderings agree too (different expression forms: 1e-14 relative, a few roundings)."""
    from granvisc._generated import pairs as P

    for bi, bj, mji, a in [(0.7, 1.9, 0.3, 0.8), (1.3, 0.6, 0.65, 0.55), (1.0, 1.0, 0.5, 1.0)]:
        t = F.tau_pair(bi, bj, mji, 1 - mji, a)
        assert t[0] == pytest.approx(P.tau_first_slot_pair(bi, bj, mji, a)[0], rel=1e-14)
        assert t[N * N] == pytest.approx(P.tau_second_slot_pair(bi, bj, mji, a)[0], rel=1e-14)


# ------------------------------------------------------------------ elastic one species
@pytest.mark.sympy
def test_second_sonine_is_chapman_cowling_exactly():
    """eta_2/eta_1 = 1 + 3/202 as an exact SymPy rational (Chapman-Cowling 10.21)."""
    import sympy as sp

    from derivations import sonine as S

    t = sp.Matrix(S.one_species_elastic(2))
    eta1 = 1 / t[0, 0]
    eta2 = t.LUsolve(sp.Matrix([1, 0]))[0]
    ratio = sp.nsimplify(sp.simplify(eta2 / eta1))
    assert ratio == 1 + sp.Rational(3, 202)


def test_elastic_one_species_converges_to_pekeris_alterman():
    seq = _elastic_sequence(Q.NMAX_ELASTIC)
    print("\nelastic one species, dilute: eta_N / eta_1")
    for n, r in enumerate(seq, 1):
        print(f"  N = {n}: {mpmath.nstr(r, 10)}   (1.016034 - it = {float(1.016034 - r):+.2e})")
    assert seq[1] == pytest.approx(1 + 3 / 202, rel=1e-15)  # Chapman-Cowling, exact rational
    assert all(b > a for a, b in zip(seq, seq[1:]))  # variational: monotone from below
    # Pekeris-Alterman 1.016034 is quoted to 6 decimals: reached to 1e-6 at N = 7 (measured 5.3e-7)
    first = next(n for n, r in enumerate(seq, 1) if abs(r - mpmath.mpf("1.016034")) < 1e-6)
    assert first == 7
    assert abs(seq[-1] - mpmath.mpf("1.016034")) < 5e-7  # within the rounding of the quoted digits
    # the generated symbolic pair cores at one species reproduce the table (theta = 1, A = 1)
    t = F.tau_pair(1.0, 1.0, 0.5, 0.5, 1.0)
    ne = Q.NMAX_ELASTIC
    tab = F.elastic_one_species()
    for p in range(N):
        for q in range(N):
            assert t[p * N + q] + t[N * N + p * N + q] == pytest.approx(tab[p * ne + q], rel=1e-12, abs=1e-13)
            assert F.tau_self(1.0, 1.0)[p * N + q] == pytest.approx(tab[p * ne + q], rel=1e-12, abs=1e-13)


# ------------------------------------------------------------------ symmetries
def _row_scale(t, p, q, slot=0):
    """sqrt(|T_pp T_qq|): the natural size of element (p, q) (tolerances are relative to it)."""
    o = slot * N * N
    return math.sqrt(abs(t[o + p * N + p] * t[o + q * N + q]))


def test_self_collisions_are_the_pair_cores_of_identical_species():
    for b, a in [(0.5, 0.9), (2.0, 0.3)]:
        t = F.tau_pair(b, b, 0.5, 0.5, a)
        s = F.tau_self(b, a)
        for p in range(N):
            for q in range(N):
                # two renderings of one expression; the theta-Horner form of tau_pair loses up to
                # ~5e-13 of the row scale at theta = 1 (measured against 50 digits)
                assert s[p * N + q] == pytest.approx(t[p * N + q] + t[N * N + p * N + q], rel=0,
                                                     abs=1e-11 * _row_scale(s, p, q))


def test_elastic_equal_temperature_reciprocity():
    """Elastic, T_i = T_j: the linearized operator is symmetric (Chapman-Cowling 4.41).

    First slot: T1^pq = T1^qp.  Second slot: T2_ij^pq (b_i, b_j, mu_ji) = T2_ji^qp (b_j, b_i, mu_ij)
    (n_i T^2 tau_ij^pq = n_j T^2 tau_ji^qp).
    """
    mi, mj, T = 1.0, 3.7, 1.3
    bi, bj = mi / (2 * T), mj / (2 * T)
    mji, mij = mj / (mi + mj), mi / (mi + mj)
    t = F.tau_pair(bi, bj, mji, mij, 1.0)
    u = F.tau_pair(bj, bi, mij, mji, 1.0)
    for p in range(N):
        for q in range(N):
            # exact identities; the float forms lose up to 2e-9 relative on some elements at theta = 3.7
            # (measured against 50 digits, element (5, 0)); 1e-8 of the row scale
            assert t[p * N + q] == pytest.approx(t[q * N + p], rel=0, abs=1e-8 * _row_scale(t, p, q))
            assert t[N * N + p * N + q] == pytest.approx(u[N * N + q * N + p], rel=0,
                                                         abs=1e-8 * _row_scale(t, p, q, 1))


# ------------------------------------------------------------------ float vs 50 digits
@pytest.mark.parametrize("bi, bj, mji, a", [(0.7, 1.9, 0.3, 0.8), (1.0, 1e-3, 0.9, 0.5), (1.0, 1e3, 1e-3, 0.2),
                                            (0.2, 0.25, 0.5, 0.999999), (1 / 2.6, 3.7 / 2.6, 3.7 / 4.7, 0.9)])
def test_float_elements_agree_with_50_digits(bi, bj, mji, a):
    mpmath.mp.dps = 50
    f = F.tau_pair(bi, bj, mji, 1 - mji, a)
    g = Q.tau_pair(mpmath.mpf(bi), mpmath.mpf(bj), mpmath.mpf(mji), 1 - mpmath.mpf(mji), mpmath.mpf(a))
    # per element: measured worst 2.0e-9 relative (element (5, 0) at theta = 3.7, where the
    # theta-Horner numerators cancel; 3.6e-10 at theta = 1); 1e-8 leaves room for other platforms
    for x, y in zip(f, g):
        assert abs(x - float(y)) <= 1e-8 * abs(float(y))
    if 0.1 <= bj / bi <= 10:  # row-scaled (what the linear solve sees): measured 5e-13
        for k in range(2 * N * N):
            slot, pq = divmod(k, N * N)
            p, q = divmod(pq, N)
            assert abs(f[k] - float(g[k])) < 1e-10 * _row_scale([float(y) for y in g], p, q, slot)
    fs = F.tau_self(bi, a)
    gs = Q.tau_self(mpmath.mpf(bi), mpmath.mpf(a))
    assert max(abs(x - float(y)) for x, y in zip(fs, gs)) < 1e-11 * max(abs(float(y)) for y in gs)


# ------------------------------------------------------------------ Monte Carlo of the defining integrals
def _mc_pair(b_i, b_j, mu_ji, alpha, pq, seed, n=2_000_000, chunk=250_000):
    """4 pi <Theta(s.g)(s.g) phi_q [psi_p(V1') - psi_p(V1)]> over Maxwellian V1, V2 and uniform s,

    times -4 b_i^2 (first slot) and -4 b_i^2 mu_ji/mu_ij (second slot): the definitions of
    derivations.sonine, with the xy components used literally (no isotropy reduction).
    """
    rng = np.random.default_rng(seed)
    sums = np.zeros((2, len(pq)))
    sums2 = np.zeros((2, len(pq)))
    done = 0
    while done < n:
        V1 = rng.normal(scale=np.sqrt(0.5 / b_i), size=(chunk, 3))
        V2 = rng.normal(scale=np.sqrt(0.5 / b_j), size=(chunk, 3))
        s = rng.normal(size=(chunk, 3))
        s /= np.linalg.norm(s, axis=1, keepdims=True)
        sg = np.sum(s * (V1 - V2), axis=1)
        rate = np.where(sg > 0, sg, 0.0)
        V1p = V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s
        x1, x1p, x2 = b_i * np.sum(V1 * V1, 1), b_i * np.sum(V1p * V1p, 1), b_j * np.sum(V2 * V2, 1)
        for k, (p, q) in enumerate(pq):
            d = V1p[:, 0] * V1p[:, 1] * _laguerre(p, x1p) - V1[:, 0] * V1[:, 1] * _laguerre(p, x1)
            for slot, phi in enumerate((V1[:, 0] * V1[:, 1] * _laguerre(q, x1), V2[:, 0] * V2[:, 1] * _laguerre(q, x2))):
                v = 4 * np.pi * rate * phi * d
                sums[slot, k] += v.sum()
                sums2[slot, k] += (v * v).sum()
        done += chunk
    mean = sums / done
    se = np.sqrt((sums2 / done - mean**2) / (done - 1))
    pref = np.array([[-4 * b_i**2], [-4 * b_i**2 * mu_ji / (1 - mu_ji)]])
    return mean * pref, se * np.abs(pref)


@pytest.mark.parametrize("point, seed", [((0.9, 1.2, 0.55, 0.7), 11), ((1.3, 0.6, 0.65, 0.55), 12)])
def test_matrix_elements_against_monte_carlo(point, seed):
    """A few (p, q) at random inelastic two-temperature points; 5 standard errors (false alarm ~1e-6 per check).

    The standard error is also asserted below 15 % of the element's row scale sqrt(|T_pp T_qq|), so a
    wrong element could not pass unnoticed.
    """
    bi, bj, mji, a = point
    pq = [(0, 1), (1, 0), (1, 1), (0, 2), (1, 2)]
    mean, se = _mc_pair(bi, bj, mji, a, pq, seed)
    t = F.tau_pair(bi, bj, mji, 1 - mji, a)
    for k, (p, q) in enumerate(pq):
        for slot in range(2):
            want = t[slot * N * N + p * N + q]
            assert se[slot, k] < 0.15 * _row_scale(t, p, q, slot), (p, q, slot, se[slot, k], want)
            assert abs(mean[slot, k] - want) < 5 * se[slot, k], (p, q, slot, mean[slot, k], want, se[slot, k])


@pytest.mark.slow
@pytest.mark.sympy
def test_generated_equals_the_derivation_at_a_rational_point():  # ~20 s (SymPy derivation at N = 6)
    """Every rendered element (float and 50-digit) equals the exact derived Core at theta = 7/3, A = 3/5 ... (b_i = 1)."""
    from derivations import sonine as S

    mpmath.mp.dps = 50
    T1, T2 = S.tau_cores(N)
    th, mji, a = mpmath.mpf(7) / 3, mpmath.mpf(3) / 8, mpmath.mpf(3) / 5
    g = Q.tau_pair(mpmath.mpf(1), th, mji, 1 - mji, a)
    f = F.tau_pair(1.0, float(th), float(mji), float(1 - mji), float(a))
    import sympy as sp

    A = sp.Rational(3, 8) * (1 + sp.Rational(3, 5))
    for p in range(N):
        for q in range(N):
            for slot, T, mass in ((0, T1, 1), (1, T2, sp.Rational(3, 5))):  # mu_ji/mu_ij = 3/5
                exact = mpmath.mpf(sp.N(T[p][q].value(sp.Rational(7, 3), A) * mass, 60))
                k = slot * N * N + p * N + q
                assert abs(g[k] - exact) < mpmath.mpf(10) ** -40 * abs(exact)  # the twin is exact to ~50 digits
                assert abs(f[k] - float(exact)) < 1e-8 * abs(float(exact))  # as test_float_elements_agree_with_50_digits


# ================================================================== the dilute solver
import granvisc as gv  # noqa: E402
from granvisc import sonine as GS  # noqa: E402


def _binary(**kw):
    base = dict(mass_ratio=4.0, size_ratio=1.3, x1=0.4, phi=0.0, alpha=0.8)
    base.update(kw)
    return gv.Mixture(**base)


@pytest.mark.parametrize("thermostat", ["driven", "free"])
@pytest.mark.parametrize("cumulants", [True, False])
def test_order_one_is_the_first_sonine_result(thermostat, cumulants):
    mix = gv.Mixture(mass_ratio=[1.0, 4.0, 0.1], size_ratio=[1.0, 1.5, 0.7], x1=[0.5, 0.3, 0.9], phi=0.0,
                     alpha=[1.0, 0.8, 0.6])
    ref = gv.shear_viscosity(mix, thermostat, cumulants)
    # the public order-1 entry point delegates: identical bits
    same = GS.shear_viscosity_sonine(mix, sonine=1, thermostat=thermostat, cumulants=cumulants)
    assert np.array_equal(same.eta, ref.eta) and np.array_equal(same.eta_kinetic_species, ref.eta_kinetic_species)
    # this module's own order-1 system: the same derived terms in other renderings (numpy vs the kernel's
    # Horner/stable forms) and LAPACK instead of the kernel's elimination; measured 4e-16, asserted 1e-13
    eta, etai, _ = GS.kinetic_viscosity_sonine(mix, 1, thermostat, cumulants)
    np.testing.assert_allclose(eta, ref.eta_kinetic, rtol=1e-13)
    np.testing.assert_allclose(etai, ref.eta_kinetic_species, rtol=1e-13)


@pytest.mark.parametrize("n", range(1, GS.NMAX + 1))
def test_exchange_identical_species_and_tracer_limits_hold_at_every_order(n):
    mix = gv.Mixture(mass_ratio=[4.0, 0.3], size_ratio=[1.3, 0.8], x1=[0.4, 0.7], phi=0.0,
                     alpha_ij=[[[0.8, 0.7], [0.7, 0.9]], [[0.95, 0.6], [0.6, 0.75]]])
    e, ei, _ = GS.kinetic_viscosity_sonine(mix, n)
    f, fi, _ = GS.kinetic_viscosity_sonine(_swap(mix), n)
    np.testing.assert_allclose(f, e, rtol=1e-12)  # an exact symmetry; rounding only
    np.testing.assert_allclose(fi[..., ::-1], ei, rtol=1e-12)
    # identical species = one species (in units of the same sigma_ab v0)
    one = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=0.0, alpha=0.7)
    two = gv.Mixture(mass_ratio=1.0, size_ratio=1.0, x1=0.3, phi=0.0, alpha=0.7)
    e1, _, _ = GS.kinetic_viscosity_sonine(one, n)
    e2, _, _ = GS.kinetic_viscosity_sonine(two, n)
    np.testing.assert_allclose(e2, e1, rtol=1e-12)
    # tracer limit: x_1 -> 0 gives the pure species 2 (O(x_1) corrections; x_1 = 1e-9)
    tr = gv.Mixture(mass_ratio=3.0, size_ratio=1.2, x1=1e-9, phi=0.0, alpha=0.8)
    pure = gv.Mixture(masses=[tr.masses[1]], diameters=[tr.diameters[1]], fractions=[1.0], phi=0.0, alpha=0.8)
    et, _, _ = GS.kinetic_viscosity_sonine(tr, n)
    ep, _, _ = GS.kinetic_viscosity_sonine(pure, n)
    # the reduced units differ (nu of the pair (1, 2) vs of species 2 alone): compare eta/nu_ref
    nu_t = GS._nu_ref(np.array([tr.masses]), np.array([tr.diameters]), (0, 1))[0]
    nu_p = GS._nu_ref(np.array([pure.masses]), np.array([pure.diameters]), (0, 0))[0]
    assert et / nu_t == pytest.approx(ep / nu_p, rel=1e-7)  # O(x_1) = 1e-9 times O(10) coefficients


def test_elastic_mixtures_converge_monotonically_from_below():
    mix = gv.Mixture(mass_ratio=[1.0, 4.0, 10.0], size_ratio=[1.0, 1.0, 2.0], x1=[0.5, 0.5, 0.2], phi=0.0, alpha=1.0)
    seq = np.array([GS.kinetic_viscosity_sonine(mix, n)[0] for n in range(1, GS.NMAX + 1)])
    ratio = seq / seq[0]
    print("\nelastic binary mixtures, dilute: eta_N/eta_1 (columns: (m1/m2, s1/s2, x1) = (1,1,.5), (4,1,.5), (10,2,.2))")
    for n, r in enumerate(ratio, 1):
        print(f"  N = {n}: " + "  ".join(f"{v:.9f}" for v in r)
              + ("" if n == 1 else "   diff " + "  ".join(f"{v:+.1e}" for v in ratio[n - 1] - ratio[n - 2])))
    d = np.diff(seq, axis=0)
    assert np.all(d > 0)  # elastic: variational (Chapman-Cowling 7.51), monotone from below
    assert np.all(d[1:] < 0.5 * d[:-1])  # contracting: each correction less than half the previous
    assert np.all(d[-1] / seq[-1] < 5e-5)  # measured 6e-6 (m1/m2 = 4), 2.7e-5 (m1/m2 = 10, s1/s2 = 2)


def test_inelastic_sequences_converge_and_auto_stops():
    mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.0, alpha=[0.9, 0.7])
    for thermostat in ("driven", "free"):
        seq = np.array([GS.kinetic_viscosity_sonine(mix, n, thermostat)[0] for n in range(1, GS.NMAX + 1)])
        print(f"\nm1/m2 = 4, x1 = 1/2, {thermostat}: eta*_N (alpha = 0.9, 0.7)")
        for n, r in enumerate(seq, 1):
            print(f"  N = {n}: " + "  ".join(f"{v:.9f}" for v in r))
        assert np.all(np.abs(np.diff(seq, axis=0))[-1] < 2e-3 * seq[-1])  # measured 1e-4 (alpha = 0.7, driven)
    r = GS.shear_viscosity_sonine(mix, sonine="auto", rtol=1e-3)
    assert np.all(r.ok)
    r = GS.shear_viscosity_sonine(mix, sonine="auto", rtol=1e-12, on_failure="nan")
    assert np.all(r.status & gv.status.SONINE_UNCONVERGED) and np.all(r.ok)  # not reachable with N <= 6 (a soft bit)


def test_invalid_orders_are_refused():
    with pytest.raises(ValueError):
        GS.kinetic_viscosity_sonine(_binary(), GS.NMAX + 1)
    for bad in (GS.KMAX + 1, -1, 2.0, "2", None):
        with pytest.raises(ValueError):
            GS.shear_viscosity_sonine(_binary(), sonine=2, cumulants=bad)
