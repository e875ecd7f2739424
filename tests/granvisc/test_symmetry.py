"""Relabelling species changes nothing: 1 <-> 2 exchange and every permutation of three species."""

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import granvisc as gv

SCALARS = ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure")
PER_SPECIES = ("gamma", "c", "eta_kinetic_species")


def _alpha_matrix(vals, s):
    a = np.empty((s, s))
    k = 0
    for i in range(s):
        for j in range(i, s):
            a[i, j] = a[j, i] = vals[k]
            k += 1
    return a


def _assert_permuted(r, rp, order, rel):
    for key in SCALARS:
        assert float(getattr(rp, key)) == pytest.approx(float(getattr(r, key)), rel=rel, abs=1e-300), key
    for key in PER_SPECIES:
        np.testing.assert_allclose(getattr(rp, key), getattr(r, key)[..., order], rtol=rel, atol=1e-14, err_msg=key)


@given(
    m=st.lists(st.floats(0.05, 20), min_size=2, max_size=2),
    d=st.lists(st.floats(0.2, 5), min_size=2, max_size=2),
    x1=st.floats(0.0, 1.0),
    phi=st.floats(0.0, 0.5),
    a=st.lists(st.floats(0.3, 1.0), min_size=3, max_size=3),
    thermostat=st.sampled_from(["driven", "free"]),
)
def test_exchanging_species_1_and_2_permutes_every_output(m, d, x1, phi, a, thermostat):
    """Every output is symmetric under 1 <-> 2 (reference pair of the units following the species)."""
    mix = gv.Mixture(masses=m, diameters=d, fractions=[x1, 1 - x1], phi=phi, alpha_ij=_alpha_matrix(a, 2))
    r = gv.shear_viscosity(mix, thermostat=thermostat, on_failure="nan")
    rp = gv.shear_viscosity(mix.permuted([1, 0]), thermostat=thermostat, on_failure="nan")
    assert int(r.status) == int(rp.status)
    if r.status & gv.status.FATAL:
        return
    # the two solves start their root searches on opposite sides; both stop within 1e-13
    # in ln(T1/T2), so outputs agree to ~1e-13: 1e-12 is the required bound
    _assert_permuted(r, rp, [1, 0], rel=1e-12)


@given(
    m=st.lists(st.floats(0.2, 5), min_size=3, max_size=3),
    d=st.lists(st.floats(0.5, 2), min_size=3, max_size=3),
    x=st.lists(st.floats(0.05, 1.0), min_size=3, max_size=3),
    phi=st.floats(0.0, 0.4),
    a=st.lists(st.floats(0.5, 1.0), min_size=6, max_size=6),
)
def test_permuting_three_species_permutes_every_output(m, d, x, phi, a):
    x = list(np.array(x) / np.sum(x))
    mix = gv.Mixture(masses=m, diameters=d, fractions=x, phi=phi, alpha_ij=_alpha_matrix(a, 3))
    r = gv.shear_viscosity(mix, on_failure="nan")
    for order in itertools.permutations(range(3)):
        rp = gv.shear_viscosity(mix.permuted(order), on_failure="nan")
        assert int(rp.status) == int(r.status)
        if r.status & gv.status.FATAL:
            continue
        # damped Newton stops at a residual < 1e-13 from a start that depends on the order;
        # the outputs agree to ~1e-12, 1e-10 leaves a margin
        _assert_permuted(r, rp, list(order), rel=1e-10)


def test_reduced_units_follow_the_reference_pair():
    """For s = 3 the reduced numbers depend on which pair sets the units; the dimensional ones do not."""
    mix = gv.Mixture(masses=[4, 1, 2], diameters=[1, 1, 1.5], fractions=[0.2, 0.5, 0.3], phi=0.3, alpha=0.8)
    other = gv.Mixture(masses=[4, 1, 2], diameters=[1, 1, 1.5], fractions=[0.2, 0.5, 0.3], phi=0.3, alpha=0.8,
                       reference=(0, 2))
    r, ro = gv.shear_viscosity(mix), gv.shear_viscosity(other)
    # eta * n T / nu is the dimensional viscosity (T = 1)
    dim = float(r.eta) * float(mix.number_density) / float(mix.nu())
    dim_o = float(ro.eta) * float(other.number_density) / float(other.nu())
    assert dim == pytest.approx(dim_o, rel=1e-14)
    assert float(r.eta) != pytest.approx(float(ro.eta), rel=1e-3)
    np.testing.assert_allclose(r.gamma, ro.gamma, rtol=1e-14)
