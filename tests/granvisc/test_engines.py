"""The plain-Python and the Numba-compiled kernels are one source and give the same numbers."""

import numpy as np
import pytest

import granvisc as gv

pytestmark = pytest.mark.numba


def _random_mixtures(n, s, seed):
    rng = np.random.default_rng(seed)
    if s == 2:
        return gv.Mixture(mass_ratio=10 ** rng.uniform(-1.5, 1.5, n), size_ratio=10 ** rng.uniform(-0.5, 0.5, n),
                          x1=rng.uniform(0, 1, n), phi=rng.uniform(0, 0.5, n), alpha=rng.uniform(0.2, 1, n))
    x = rng.uniform(0.05, 1, (n, s))
    x /= x.sum(1, keepdims=True)
    return gv.Mixture(masses=rng.uniform(0.2, 5, (n, s)), diameters=rng.uniform(0.5, 2, (n, s)), fractions=x,
                      phi=rng.uniform(0, 0.45, n), alpha=rng.uniform(0.3, 1, n))


@pytest.mark.parametrize("s", [1, 2, 3])
@pytest.mark.parametrize("thermostat", ["driven", "free"])
def test_python_and_numba_agree(s, thermostat):
    mix = _random_mixtures(200, s, seed=s) if s > 1 else gv.Mixture(masses=[1.0], phi=np.linspace(0, 0.5, 200),
                                                                      alpha=np.linspace(0.1, 1, 200))
    a = gv.shear_viscosity(mix, thermostat, engine="python", on_failure="nan")
    b = gv.shear_viscosity(mix, thermostat, engine="numba", on_failure="nan")
    np.testing.assert_array_equal(a.status, b.status)
    # same operations in the same order; LLVM may contract a*b + c (FMA) and reassociate nothing else.
    # For s = 2 the secant stops within 1e-13 (1 + |ln T1/T2|) of the root and the state is that of
    # the last point it evaluated, which a rounding difference can move inside that interval; for
    # s >= 3 the damped Newton path can fork and stop elsewhere inside its 1e-13 residual ball.
    rtol = 1e-12 if s <= 2 else 1e-11
    for key in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure", "gamma", "c", "eta_kinetic_species"):
        np.testing.assert_allclose(getattr(b, key), getattr(a, key), rtol=rtol, atol=1e-15, err_msg=key)


def test_failures_are_flagged_not_silent():
    """Points without a physical solution are NaN with a status (or raise); nothing returns garbage."""
    mix = _random_mixtures(3000, 2, seed=7)
    r = gv.shear_viscosity(mix, on_failure="nan")
    bad = ~r.ok
    assert np.all(np.isfinite(r.eta[r.ok]))
    assert np.all(np.isnan(r.eta[bad]))
    assert np.all((r.status[bad] & gv.status.FATAL) != 0)
    if bad.any():
        idx = np.flatnonzero(bad)[0]
        with pytest.raises(gv.NoPhysicalSolution, match="Pass on_failure='nan'"):
            gv.shear_viscosity(mix[idx])


def test_one_compiled_specialisation_for_every_input_layout():
    """Broadcast (read-only) and explicit inputs, s = 2 and s = 3, both thermostats: one Numba signature.

    Numba compiles a new specialisation per pattern of read-only arguments; each costs 10-20 s.
    """
    from granvisc import _engine

    gv.shear_viscosity(gv.Mixture(mass_ratio=np.linspace(1, 4, 100), phi=0.2, alpha=0.8), engine="numba")
    gv.homogeneous_state(gv.Mixture(mass_ratio=2.0, phi=np.linspace(0, 0.3, 100), alpha=0.9), engine="numba")
    gv.kinetic_viscosity(gv.Mixture(masses=[1, 2, 3], phi=np.linspace(0, 0.3, 100), alpha=0.8), "free", engine="numba")
    assert len(_engine.kernel("numba").solve_many.signatures) == 1
