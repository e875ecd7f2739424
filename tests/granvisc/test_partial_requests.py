"""Partial requests give the same numbers as the full calculation (compute only what is asked)."""

import numpy as np
import pytest

import granvisc as gv


def _grid(n=300, seed=11):
    rng = np.random.default_rng(seed)
    return gv.Mixture(mass_ratio=10 ** rng.uniform(-1, 1, n), size_ratio=10 ** rng.uniform(-0.3, 0.3, n),
                      x1=rng.uniform(0, 1, n), phi=np.where(rng.random(n) < 0.2, 0.0, rng.uniform(0, 0.5, n)),
                      alpha=rng.uniform(0.4, 1, n))


@pytest.mark.parametrize("engine", ["python", "numba"])
def test_partial_requests_equal_the_full_one(engine):
    mix = _grid()
    full = gv.shear_viscosity(mix, on_failure="nan", engine=engine)
    hom = gv.homogeneous_state(mix, on_failure="nan", engine=engine)
    kin = gv.kinetic_viscosity(mix, on_failure="nan", engine=engine)
    # the same kernel; the homogeneous state and the kinetic part are computed the same way
    np.testing.assert_array_equal(hom.gamma, full.gamma)
    np.testing.assert_array_equal(hom.c, full.c)
    np.testing.assert_array_equal(hom.zeta, full.zeta)
    # the kinetic-only pair functions are the same expressions as the full ones, rendered separately:
    # equal to rounding
    np.testing.assert_allclose(kin.eta_kinetic, full.eta_kinetic, rtol=1e-13)
    assert np.all(np.isnan(kin.eta_collisional)) and np.all(np.isnan(hom.eta))


@pytest.mark.parametrize("thermostat", ["driven", "free"])
def test_a_given_state_is_reused(thermostat):
    """One homogeneous state serves both thermostats ((30) is the same); results equal a fresh solve."""
    mix = _grid(seed=12)
    state = gv.homogeneous_state(mix, on_failure="nan")
    fresh = gv.shear_viscosity(mix, thermostat, on_failure="nan")
    reused = gv.shear_viscosity(mix, thermostat, on_failure="nan", state=state)
    np.testing.assert_array_equal(reused.status, fresh.status)
    for key in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure", "gamma", "c"):
        # the state is re-evaluated at the stored temperature ratios: same numbers to rounding
        np.testing.assert_allclose(getattr(reused, key), getattr(fresh, key), rtol=1e-12, atol=1e-15, err_msg=key)


def test_a_state_of_other_options_or_shape_is_refused():
    mix = _grid(n=5)
    state = gv.homogeneous_state(mix, cumulants=False)
    with pytest.raises(ValueError, match="cumulants=False"):
        gv.shear_viscosity(mix, state=state)
    with pytest.raises(ValueError, match="shape"):
        gv.shear_viscosity(mix[:3], cumulants=False, state=state)
    with pytest.raises(TypeError, match="state must be"):
        gv.shear_viscosity(mix, state={"gamma": 1})


def test_state_without_solution_propagates():
    mix = gv.Mixture(mass_ratio=9.705867942309103, size_ratio=0.5221826173288141, x1=0.0013163704517018537,
                     phi=0.17961561428552764, alpha=0.5011953669108569)  # no root with cumulants (test_stability)
    state = gv.homogeneous_state(mix, on_failure="nan")
    assert state.status & gv.status.NO_ROOT
    r = gv.shear_viscosity(mix, on_failure="nan", state=state)
    assert r.status & gv.status.NO_ROOT and np.isnan(r.eta)


def test_one_species_closed_form_equals_two_identical_species():
    """s = 1 goes through the generated closed forms (55)-(59); s = 2 through the general kernel."""
    alpha = np.linspace(0.1, 1, 19)
    phi = np.linspace(0, 0.5, 11)[:, None]
    one = gv.shear_viscosity(gv.Mixture(masses=[1.0], phi=phi, alpha=alpha), on_failure="nan")
    two = gv.shear_viscosity(gv.Mixture(masses=[1.0, 1.0], fractions=[0.3, 0.7], phi=phi, alpha=alpha), on_failure="nan")
    np.testing.assert_array_equal(one.ok, two.ok)
    for key in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
        np.testing.assert_allclose(getattr(one, key), getattr(two, key), rtol=1e-12, err_msg=key)
