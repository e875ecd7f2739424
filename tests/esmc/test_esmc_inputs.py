"""esmc.simulate: bad input is refused by name, doubtful input is warned about, no silent NaN."""

from __future__ import annotations

import math

import numpy as np
import pytest

import granvisc
import esmc

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

MIX = granvisc.Mixture(mass_ratio=2.0, phi=0.2, alpha=0.8)
# shear=0.1: one rate (the plateau), as these checks were written for; the default is two rates
OK = dict(particles=400, replicas=2, duration=12.0, burn_in=1.0, shear=0.1, theory=False)


def run(mix=MIX, **kw):
    return esmc.simulate(mix, **{**OK, **kw})


def test_granvisc_errors_are_the_same_named_errors():
    with pytest.raises(ValueError, match="phi must lie in"):
        granvisc.Mixture(phi=0.65, alpha=0.9)
    with pytest.raises(ValueError, match="alpha must lie in"):
        granvisc.Mixture(phi=0.1, alpha=0.0)


def test_a_grid_of_mixtures_or_a_non_mixture_is_refused():
    grid = granvisc.Mixture(phi=[0.1, 0.2], alpha=0.9)
    with pytest.raises(ValueError, match="mixture.size must be 1"):
        run(grid)
    with pytest.raises(ValueError, match="granvisc.Mixture"):
        run(object())


@pytest.mark.parametrize(
    "kw,needle",
    [
        (dict(particles=3), "at least 2"),
        (dict(particles=1), "particles must be >= 2"),
        (dict(particles=100.0), "particles must be an integer"),
        (dict(particles=True), "particles must be a number"),
        (dict(replicas=0), "replicas must be >= 1"),
        (dict(seed=-1), "seed must be >= 0"),
        (dict(shear=-0.1), "shear must be >= 0"),
        (dict(shear=float("nan")), "shear must be finite"),
        (dict(shear=[0.0, 0.1]), "all zero"),
        (dict(shear=[0.1, 0.1]), "distinct"),
        (dict(shear=[0.1, 0.2, 0.3]), "multiple of the number of shear rates"),
        (dict(duration=0.0), "duration must be > 0"),
        (dict(duration=3.0, burn_in=2.5), "too short to measure anything"),
        (dict(h=0.0), "h must be > 0"),
        (dict(h=0.2), "too large for the collision rate"),
        (dict(estimator="fit"), "estimator must be one of"),
        (dict(estimator="extrapolate"), "two or more distinct shear rates"),
    ],
)
def test_bad_input_is_refused_by_name(kw, needle):
    with pytest.raises(ValueError, match=needle):
        run(**kw)


def test_a_species_with_no_particles_is_refused():
    with pytest.raises(ValueError, match="at least 2"):
        run(granvisc.Mixture(mass_ratio=2.0, x1=0.0, phi=0.1, alpha=0.9))
    with pytest.raises(ValueError, match="species 1 .* gets 1 of"):
        run(granvisc.Mixture(mass_ratio=2.0, x1=0.999, phi=0.1, alpha=0.9), particles=1000)


def test_doubtful_input_is_warned_about():
    with pytest.warns(esmc.EsmcWarning, match="collide per step"):
        run(h=0.02)
    with pytest.warns(esmc.EsmcWarning, match="only .* collisions per particle"):
        run(duration=6.0)
    with pytest.warns(esmc.EsmcWarning, match="Navier-Stokes regime"):
        run(shear=0.8, duration=12.0)
    with pytest.warns(esmc.EsmcWarning, match="mole fractions"):
        run(granvisc.Mixture(mass_ratio=2.0, x1=1 / 3, phi=0.1, alpha=0.9), particles=400)


def test_one_replica_warns_and_has_no_error_bar():
    with pytest.warns(esmc.EsmcWarning, match="one replica"):
        r = run(replicas=1)
    assert math.isfinite(r.eta) and math.isnan(r.eta_stderr)
    assert r.to_dict()["eta_stderr"] is None  # NaN never reaches JSON as a number


def test_results_are_finite_and_complete():
    r = run(shear=0.1)
    d = r.to_dict()
    for k in ("eta", "eta_stderr", "eta_kinetic", "eta_collisional", "zeta", "pressure", "collisions_per_particle"):
        assert isinstance(d[k], float) and math.isfinite(d[k]), k
    assert r.eta == pytest.approx(r.eta_kinetic + r.eta_collisional, rel=1e-12)
    assert len(d["gamma"]) == 2 and len(d["c"]) == 2
    assert d["candidates"] > d["collisions"] > 0
    ts = r.series
    assert ts["eta"].shape == ts["a_star"].shape == (2, ts["s"].size)
    assert np.all(np.diff(ts["s"]) > 0)
    assert np.all(ts["a_star"][:, -1] < ts["a_star"][:, 0])  # the shearing work heats: a* falls
    # a homogeneous run has no viscosity, not a NaN
    h = run(shear=0.0)
    assert h.eta is None and h.to_dict()["eta"] is None


def test_extrapolate_estimator_gives_a_finite_eta_and_an_error_bar():
    r = run(shear=[0.1, 0.2], replicas=4, estimator="extrapolate")
    assert math.isfinite(r.eta) and r.eta_stderr > 0
    assert r.estimator == "extrapolate"
