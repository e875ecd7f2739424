"""Limits: elastic (52)-(54), one species (55)-(59), identical species, phi -> 0, tracers."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import granvisc as gv

import _cubature as C
from _reference import chi_51, elastic_binary, one_species

alphas = st.floats(0.05, 1.0)
phis = st.floats(0.0, 0.5)
ratios = st.floats(0.05, 20.0)
fractions = st.floats(0.02, 0.98)

# The root finder stops at |d ln(T1/T2)| < 1e-13 and the linear solves are exact
# to ~1e-15, so outputs carry ~1e-13 relative error; 1e-11 is a margin of 100.
REL = 1e-11


@given(mr=ratios, sr=st.floats(0.2, 5.0), x1=fractions, phi=phis)
def test_elastic_limit_is_chapman_cowling(mr, sr, x1, phi):
    """alpha = 1: gamma_i = 1, c_i = 0 and eta* equals (52) with (46), (53), (54) (first Chapman-Cowling approximation)."""
    mix = gv.Mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=phi, alpha=1.0)
    for thermostat in ("free", "driven"):  # zeta = 0: the thermostat does nothing
        r = gv.shear_viscosity(mix, thermostat=thermostat)
        np.testing.assert_allclose(r.gamma, 1.0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(r.c, 0.0, rtol=0, atol=1e-12)
        assert abs(float(r.zeta)) < 1e-13
        ref = elastic_binary([mr, 1.0], [sr, 1.0], [x1, 1 - x1], phi, chi_51(phi, [x1, 1 - x1], [sr, 1.0]))
        assert float(r.eta) == pytest.approx(ref["eta"], rel=REL)
        assert float(r.eta_kinetic) == pytest.approx(ref["eta_kinetic"], rel=REL)


@given(alpha=alphas, phi=phis)
def test_one_species_is_55_to_59(alpha, phi):
    """s = 1 against the printed one-species forms (55)-(59) and (36) (independent numpy transcription)."""
    mix = gv.Mixture(masses=[1.0], diameters=[1.0], phi=phi, alpha=alpha)
    for thermostat in ("driven", "free"):
        for cumulants in (True, False):
            r = gv.shear_viscosity(mix, thermostat=thermostat, cumulants=cumulants, on_failure="nan")
            ref = one_species(alpha, phi, thermostat, cumulants)
            if not np.isfinite(ref["eta_kinetic"]) or ref["eta_kinetic"] <= 0:
                assert r.status & gv.status.NEGATIVE_ETA_K
                continue
            assert r.status == 0 or r.status == gv.status.LARGE_CUMULANT
            for key in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
                assert float(getattr(r, key)) == pytest.approx(ref[key], rel=1e-12, abs=1e-15), key
            assert float(r.c[0]) == pytest.approx(ref["c"], rel=1e-12, abs=1e-15)


KEYS = ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure")


@given(alpha=alphas, phi=phis, x1=fractions, m=st.floats(0.1, 10), d=st.floats(0.1, 10))
def test_two_identical_species_are_one(alpha, phi, x1, m, d):
    """Splitting one species into two identical ones (any fractions) changes nothing."""
    one = gv.shear_viscosity(gv.Mixture(masses=[m], diameters=[d], phi=phi, alpha=alpha), on_failure="nan")
    two = gv.shear_viscosity(gv.Mixture(masses=[m, m], diameters=[d, d], fractions=[x1, 1 - x1], phi=phi, alpha=alpha),
                             on_failure="nan")
    assert (one.status & gv.status.FATAL) == (two.status & gv.status.FATAL)
    if one.status & gv.status.FATAL:
        return
    for key in KEYS:
        assert float(getattr(two, key)) == pytest.approx(float(getattr(one, key)), rel=REL), key
    np.testing.assert_allclose(two.gamma, 1.0, rtol=REL)
    np.testing.assert_allclose(two.c, one.c[0], rtol=REL, atol=1e-13)
    # each species' share of eta_k is its mole fraction
    np.testing.assert_allclose(two.eta_kinetic_species / float(one.eta_kinetic), [x1, 1 - x1], rtol=REL)


@given(alpha=st.floats(0.3, 1.0), phi=phis, x=st.lists(st.floats(0.05, 1.0), min_size=3, max_size=3))
def test_three_identical_species_are_one(alpha, phi, x):
    x = np.array(x) / np.sum(x)
    one = gv.shear_viscosity(gv.Mixture(masses=[2.0], diameters=[1.5], phi=phi, alpha=alpha))
    three = gv.shear_viscosity(gv.Mixture(masses=[2.0] * 3, diameters=[1.5] * 3, fractions=list(x), phi=phi, alpha=alpha))
    for key in KEYS:
        # Newton in two dimensions with a finite-difference Jacobian: residual < 1e-13
        assert float(getattr(three, key)) == pytest.approx(float(getattr(one, key)), rel=REL), key
    np.testing.assert_allclose(three.gamma, 1.0, rtol=REL)


@given(mr=ratios, sr=st.floats(0.3, 3.0), x1=fractions, alpha=st.floats(0.4, 1.0))
def test_dilute_limit_is_continuous(mr, sr, x1, alpha):
    """phi -> 0: the dense results go over continuously into the Boltzmann (phi = 0) ones."""
    base = gv.Mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=0.0, alpha=alpha)
    near = gv.Mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=1e-9, alpha=alpha)
    r0 = gv.shear_viscosity(base, on_failure="nan")
    r1 = gv.shear_viscosity(near, on_failure="nan")
    if r0.status & gv.status.FATAL:
        return
    assert float(r0.eta_collisional) == 0.0
    assert float(r0.pressure) == 1.0
    for key in ("eta", "eta_kinetic", "zeta"):
        # every output is a smooth function of phi with O(1) slope: a change of phi = 1e-9
        # moves it by ~1e-9 relative; 1e-7 allows for slopes up to 100
        assert float(getattr(r1, key)) == pytest.approx(float(getattr(r0, key)), rel=1e-7), key


@pytest.mark.parametrize("x1", [0.0, 1.0])
def test_tracer_limits_are_finite_and_continuous(x1):
    """x1 -> 0 (species 1 a tracer) and x1 -> 1: finite, and continuous with x1 = +-1e-8."""
    eps = 1e-8 if x1 == 0.0 else -1e-8
    kw = dict(mass_ratio=4.0, size_ratio=1.5, phi=0.2, alpha=0.8)
    r0 = gv.shear_viscosity(gv.Mixture(x1=x1, **kw))
    r1 = gv.shear_viscosity(gv.Mixture(x1=x1 + eps, **kw))
    for key in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
        v0, v1 = float(getattr(r0, key)), float(getattr(r1, key))
        assert np.isfinite(v0)
        assert v1 == pytest.approx(v0, rel=1e-6), key  # smooth in x1: slope O(1), step 1e-8
    assert np.all(np.isfinite(r0.gamma)) and np.all(np.isfinite(r0.c))
    np.testing.assert_allclose(r1.gamma, r0.gamma, rtol=1e-6)
    # the tracer carries no kinetic viscosity, the solvent all of it
    tracer = 0 if x1 == 0.0 else 1
    assert float(r0.eta_kinetic_species[tracer]) == 0.0


# Partly elastic mixtures: a full alpha_ij matrix with only some pairs dissipative.  No printed limit
# covers them; the reference is the independent cubature route (tests/_cubature.py, own root search,
# own (46), (50), (36), chi from (51) as transcribed), exact to rounding: 1e-10 is a wide margin over
# the ~1e-14 measured agreement of the two routes.
PARTLY_ELASTIC = [
    # elastic self collisions, inelastic cross collisions
    dict(m=[4.0, 1.0], d=[1.2, 1.0], x=[0.4, 0.6], phi=0.25, a=[[1.0, 0.7], [0.7, 1.0]], thermostat="driven"),
    # elastic cross collisions, inelastic (and different) self collisions
    dict(m=[2.0, 1.0], d=[1.0, 2.0], x=[0.5, 0.5], phi=0.3, a=[[0.6, 1.0], [1.0, 0.85]], thermostat="free"),
]


@pytest.mark.parametrize("k", range(len(PARTLY_ELASTIC)))
def test_partly_elastic_mixtures_against_the_cubature(k):
    """(46), (50): eta* of mixtures with some alpha_ij = 1 against the cubature route."""
    p = PARTLY_ELASTIC[k]
    A = np.array(p["a"])
    mix = gv.Mixture(masses=p["m"], diameters=p["d"], fractions=p["x"], phi=p["phi"], alpha_ij=A)
    r = gv.shear_viscosity(mix, thermostat=p["thermostat"])
    ref = C.solve_binary(p["m"], p["d"], p["x"], p["phi"], A, thermostat=p["thermostat"])
    for key in KEYS:
        assert float(getattr(r, key)) == pytest.approx(ref[key], rel=1e-10), key
    np.testing.assert_allclose(r.gamma, ref["gamma"], rtol=1e-10)
    np.testing.assert_allclose(r.c, ref["c"], rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("k", range(3))
def test_nonuniform_alpha_viscosity_against_the_cubature(k):
    """(46), (50), (36): eta*, eta_k*, eta_c*, zeta*, p* with alpha_12 != alpha_11 != alpha_22 against the
    cubature route."""
    p = [dict(m=[4.0, 1.0], d=[1.0, 1.0], x=[0.5, 0.5], phi=0.2, a=[[0.9, 0.6], [0.6, 0.75]]),
         dict(m=[0.3, 1.0], d=[2.0, 1.0], x=[0.3, 0.7], phi=0.35, a=[[0.55, 0.95], [0.95, 0.8]]),
         dict(m=[1.0, 5.0], d=[0.7, 1.0], x=[0.6, 0.4], phi=0.15, a=[[0.8, 0.5], [0.5, 0.95]])][k]
    A = np.array(p["a"])
    mix = gv.Mixture(masses=p["m"], diameters=p["d"], fractions=p["x"], phi=p["phi"], alpha_ij=A)
    for thermostat in ("driven", "free"):
        r = gv.shear_viscosity(mix, thermostat=thermostat)
        ref = C.solve_binary(p["m"], p["d"], p["x"], p["phi"], A, thermostat=thermostat)
        for key in KEYS:
            assert float(getattr(r, key)) == pytest.approx(ref[key], rel=1e-10), (thermostat, key)
