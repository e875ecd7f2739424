"""Input validation: every bad parameter gets a ValueError that names it and its valid range."""

import numpy as np
import pytest

import granvisc as gv


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(alpha=1.1), r"alpha must lie in \(0, 1\]"),
        (dict(alpha=0.0), r"alpha must lie in \(0, 1\]"),
        (dict(alpha=np.nan), r"alpha must be finite"),
        (dict(phi=-0.1, alpha=0.9), r"phi must lie in \[0, 0.6\)"),
        (dict(phi=0.6, alpha=0.9), r"phi must lie in \[0, 0.6\)"),
        (dict(mass_ratio=0.0, alpha=0.9), r"mass_ratio must lie in \(0, inf\)"),
        (dict(size_ratio=-2.0, alpha=0.9), r"size_ratio must lie in \[1e-25, 1e\+25\]"),
        (dict(x1=1.5, alpha=0.9), r"x1 must lie in \[0, 1\]"),
        (dict(masses=[1, -1], alpha=0.9), r"masses must lie in \(0, inf\)"),
        (dict(diameters=[1, 0], alpha=0.9), r"diameters must lie in \[1e-25, 1e\+25\]"),
        (dict(fractions=[0.5, 0.6], alpha=0.9), r"fractions must sum to 1"),
        (dict(fractions=[1.2, -0.2], alpha=0.9), r"fractions must lie in \[0, 1\]"),
        (dict(masses=[1, 2], alpha_ij=[[0.9, 0.8], [0.7, 0.9]]), r"alpha_ij must be symmetric"),
        (dict(masses=[1, 2], alpha_ij=[[0.9, 1.2], [1.2, 0.9]]), r"alpha_ij must lie in \(0, 1\]"),
        (dict(masses=[1, 2, 3], alpha_ij=[[0.9, 0.8], [0.8, 0.9]]), r"alpha_ij must have shape"),
        (dict(masses=[1, 2], diameters=[1, 2, 3], alpha=0.9), r"different numbers of species"),
        (dict(mass_ratio=2, masses=[1, 2], alpha=0.9), r"either the binary shorthand"),
        (dict(), r"exactly one of alpha"),
        (dict(alpha=0.9, alpha_ij=[[1.0]]), r"exactly one of alpha"),
        (dict(alpha=0.9, contact="nope"), r"contact must be one of"),
        (dict(alpha=[0.9, 0.8], phi=[0.1, 0.2, 0.3]), r"do not broadcast"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, pattern):
    kw = dict(phi=0.2)
    kw.update(kwargs)
    with pytest.raises(ValueError, match=pattern):
        gv.Mixture(**kw)


def test_phi_above_one_half_warns():
    with pytest.warns(gv.GranviscWarning, match="phi > 0.5"):
        gv.Mixture(phi=0.55, alpha=0.9)


def test_bad_calculation_options_are_refused_naming_them():
    mix = gv.Mixture(phi=0.2, alpha=0.9)
    with pytest.raises(ValueError, match="thermostat must be one of"):
        gv.shear_viscosity(mix, thermostat="hot")
    with pytest.raises(ValueError, match="engine must be"):
        gv.shear_viscosity(mix, engine="gpu")
    with pytest.raises(ValueError, match="on_failure must be"):
        gv.shear_viscosity(mix, on_failure="ignore")
    with pytest.raises(TypeError, match="granvisc.Mixture"):
        gv.shear_viscosity({"phi": 0.2})


def test_bad_contact_model_output_is_refused():
    with pytest.raises(ValueError, match="not symmetric"):
        gv.Mixture(phi=0.2, alpha=0.9, masses=[1, 2], contact=lambda p, x, d: np.array([[1.0, 2.0], [3.0, 1.0]])).chi
    with pytest.raises(ValueError, match=r"outside \(0, inf\)"):
        gv.Mixture(phi=0.2, alpha=0.9, contact=lambda p, x, d: -np.ones((2, 2))).chi


def test_a_user_contact_model_is_used_as_given():
    """A user contact model is used as given: chi = 1 at phi = 0.2 equals the 'boltzmann' model."""
    mine = gv.Mixture(phi=0.2, alpha=0.9, mass_ratio=3.0, contact=lambda p, x, d: np.ones(np.shape(p) + (2, 2)))
    named = gv.Mixture(phi=0.2, alpha=0.9, mass_ratio=3.0, contact="boltzmann")
    assert float(gv.shear_viscosity(mine).eta) == float(gv.shear_viscosity(named).eta)
    np.testing.assert_array_equal(mine.chi, 1.0)


def test_one_species_chi_is_carnahan_starling():
    phi = np.linspace(0, 0.5, 11)
    chi = gv.Mixture(masses=[1.0], phi=phi, alpha=1.0).chi[..., 0, 0]
    np.testing.assert_allclose(chi, (1 - phi / 2) / (1 - phi) ** 3, rtol=1e-14)


def test_a_broadcast_grid_equals_point_by_point_calls():
    """Parameters broadcast: a (3, 4) grid in one call equals point-by-point calls."""
    mr = np.array([1.0, 2.0, 4.0, 8.0])
    phi = np.array([[0.0], [0.2], [0.4]])
    mix = gv.Mixture(mass_ratio=mr, phi=phi, alpha=0.8)
    assert mix.shape == (3, 4)
    r = gv.shear_viscosity(mix)
    assert r.eta.shape == (3, 4) and r.gamma.shape == (3, 4, 2)
    for i in range(3):
        for j in range(4):
            rp = gv.shear_viscosity(gv.Mixture(mass_ratio=mr[j], phi=phi[i, 0], alpha=0.8))
            assert float(rp.eta) == float(r.eta[i, j])
