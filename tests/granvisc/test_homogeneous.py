"""The homogeneous state: equal cooling rates, the cumulant equations, and known qualitative facts."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import granvisc as gv
from granvisc._generated import pairs as P

import _cubature as C


def _partial_rates_and_residuals(mix, r):
    """zeta_i and the cumulant-equation residuals recomputed from the returned gamma, c (per unit n)."""
    s = mix.s
    m = mix.masses.reshape(s)
    x = mix.fractions.reshape(s)
    sig = mix.sigma_ij.reshape(s, s)
    chi = mix.chi.reshape(s, s)
    al = mix.alpha_ij.reshape(s, s)
    g = np.asarray(r.gamma).reshape(s)
    c = np.asarray(r.c).reshape(s)
    b = 0.5 * m / g
    zeta = np.zeros(s)
    eq = np.zeros(s)
    scale = 0.0
    for i in range(s):
        for j in range(s):
            w = x[j] * sig[i, j] ** 2 * chi[i, j]
            mu_ji = m[j] / (m[i] + m[j])
            z0, zi, zj = P.cooling_rate_pair(b[i], b[j], mu_ji, al[i, j])
            e0, ei, ej = P.cumulant_equation_pair(b[i], b[j], mu_ji, al[i, j])
            zeta[i] += w * (z0 + zi * c[i] + zj * c[j])
            eq[i] += w * (e0 + ei * c[i] + ej * c[j])
            scale += w * np.sqrt(1 / m[i] + 1 / m[j])
    return zeta, eq, scale


@given(
    mr=st.floats(0.01, 100), sr=st.floats(0.2, 5), x1=st.floats(0, 1), phi=st.floats(0, 0.5), alpha=st.floats(0.1, 1),
    cumulants=st.booleans(),
)
def test_cooling_rates_are_equal_at_the_solution(mr, sr, x1, phi, alpha, cumulants):
    """(35): at the homogeneous state every species cools at the same rate, zeta_1 = zeta_2."""
    mix = gv.Mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=phi, alpha=alpha)
    r = gv.homogeneous_state(mix, cumulants=cumulants, on_failure="nan")
    if r.status & gv.status.FATAL:
        return
    zeta, eq, scale = _partial_rates_and_residuals(mix, r)
    # Brent stops at |d ln(T1/T2)| < 1e-13; d(zeta_1 - zeta_2)/d ln(T1/T2) is O(scale)
    assert abs(zeta[0] - zeta[1]) < 1e-11 * scale
    if cumulants:
        assert np.all(np.abs(eq) < 1e-11 * scale)  # the 2x2 cumulant system is solved exactly
    assert np.sum(mix.fractions.reshape(2) * np.asarray(r.gamma)) == pytest.approx(1.0, rel=1e-14)


@given(
    m=st.lists(st.floats(0.2, 5), min_size=3, max_size=5),
    phi=st.floats(0, 0.4),
    alpha=st.floats(0.3, 1),
)
def test_many_species_cooling_rates_are_equal(m, phi, alpha):
    """(35): with three and more species every zeta_i is the same at the homogeneous state."""
    s = len(m)
    mix = gv.Mixture(masses=m, diameters=list(np.linspace(1, 1.5, s)), phi=phi, alpha=alpha)
    r = gv.homogeneous_state(mix, on_failure="nan")
    assert not (r.status & gv.status.FATAL)
    zeta, eq, scale = _partial_rates_and_residuals(mix, r)
    assert np.ptp(zeta) < 1e-11 * scale  # Newton stops at a residual norm of 1e-13 scale
    assert np.all(np.abs(eq) < 1e-11 * scale)


@given(mr=st.floats(1.01, 50), x1=st.floats(0.01, 0.99), alpha=st.floats(0.2, 0.99), phi=st.floats(0, 0.5))
def test_heavier_species_is_hotter(mr, x1, alpha, phi):
    """Equal sizes and one alpha: the heavier species has the larger partial temperature (no equipartition)."""
    r = gv.homogeneous_state(gv.Mixture(mass_ratio=mr, size_ratio=1.0, x1=x1, phi=phi, alpha=alpha), on_failure="nan")
    if r.status & gv.status.FATAL:
        return
    assert float(r.temperature_ratio) > 1.0


@given(mr=st.floats(0.1, 10), x1=st.floats(0.05, 0.95), alpha=st.floats(0.3, 1), phi=st.floats(0.0, 0.5))
def test_equal_sizes_temperature_ratio_does_not_depend_on_density(mr, x1, alpha, phi):
    """With sigma_1 = sigma_2 all chi_ij are equal, so (35) scales out chi: T1/T2 is that of phi = 0."""
    kw = dict(mass_ratio=mr, size_ratio=1.0, x1=x1, alpha=alpha)
    r = gv.homogeneous_state(gv.Mixture(phi=phi, **kw))
    r0 = gv.homogeneous_state(gv.Mixture(phi=0.0, **kw))
    np.testing.assert_allclose(r.gamma, r0.gamma, rtol=1e-12)
    np.testing.assert_allclose(r.c, r0.c, rtol=1e-10, atol=1e-13)


# Independent references: the cubature of the defining integrals (tests/_cubature.py, written from
# the paper, not from derivations/) with its own root search and the independent (51).  The
# cubature is exact to rounding and its root is solved to 1e-14, so 1e-10 is a wide margin over
# both routes' rounding (measured agreement ~1e-14).
IND = 1e-10


@pytest.mark.parametrize("cumulants", [False, True])
def test_reference_point_against_an_independent_solver(cumulants):
    """(35): Fig. 5's mixture at alpha = 0.9 (m1/m2 = 4, equal sizes, x1 = 1/2, phi = 0.2): T1/T2 against the
    cubature route.  The 7-digit values once quoted here "from an independent implementation" that is
    not in the repository, 1.156641 (Maxwellian) and 1.150634 (with cumulants), are what this route
    gives (it reproduces them, so they now have a source)."""
    mix = gv.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=0.9)
    ref = C.solve_binary([4.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.2, np.full((2, 2), 0.9), cumulants=cumulants)
    r = gv.homogeneous_state(mix, cumulants=cumulants)
    assert float(r.temperature_ratio) == pytest.approx(ref["temperature_ratio"], rel=IND)
    np.testing.assert_allclose(r.c, ref["c"], rtol=IND, atol=1e-14)
    assert ref["temperature_ratio"] == pytest.approx(1.150634 if cumulants else 1.156641, abs=6e-7)


# full symmetric alpha_ij with alpha_12 != alpha_11 != alpha_22, unequal masses and sizes
NONUNIFORM = [
    dict(m=[4.0, 1.0], d=[1.0, 1.0], x=[0.5, 0.5], phi=0.2, a=[[0.9, 0.6], [0.6, 0.75]]),
    dict(m=[0.3, 1.0], d=[2.0, 1.0], x=[0.3, 0.7], phi=0.35, a=[[0.55, 0.95], [0.95, 0.8]]),
    dict(m=[10.0, 1.0], d=[1.5, 1.0], x=[0.8, 0.2], phi=0.0, a=[[0.7, 0.85], [0.85, 0.4]]),
]


@pytest.mark.parametrize("k", range(len(NONUNIFORM)))
def test_nonuniform_alpha_homogeneous_state_against_the_cubature(k):
    """(35): gamma_i, c_i, zeta* with a full alpha_ij matrix (the cross pair uses alpha_12, the self pairs
    alpha_11, alpha_22) against the independent route."""
    p = NONUNIFORM[k]
    A = np.array(p["a"])
    mix = gv.Mixture(masses=p["m"], diameters=p["d"], fractions=p["x"], phi=p["phi"], alpha_ij=A)
    for cumulants in (True, False):  # the Maxwellian (c = 0) branch has its own pair calls
        r = gv.homogeneous_state(mix, cumulants=cumulants)
        ref = C.solve_binary(p["m"], p["d"], p["x"], p["phi"], A, cumulants=cumulants)
        np.testing.assert_allclose(r.gamma, ref["gamma"], rtol=IND)
        np.testing.assert_allclose(r.c, ref["c"], rtol=IND, atol=1e-14)
        assert float(r.zeta) == pytest.approx(ref["zeta"], rel=IND)


def test_fig5_point_gammas_quoted_in_the_esmc_tests():
    """test_esmc_validation.py justifies its gamma_i tolerance with gamma_1 = 1.1457 (Maxwellian) and
    1.1422 (cumulants) at Fig. 5's point, alpha = 0.8: both from the independent cubature route, and the
    library agrees with it."""
    for cumulants, quoted in ((False, 1.1457), (True, 1.1422)):
        ref = C.solve_binary([4.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.2, np.full((2, 2), 0.8), cumulants=cumulants)
        assert ref["gamma"][0] == pytest.approx(quoted, abs=5e-5)  # quoted to 4 decimals
        r = gv.homogeneous_state(gv.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=0.8), cumulants=cumulants)
        assert float(r.gamma[0]) == pytest.approx(ref["gamma"][0], rel=IND)
