"""ESMC robustness: time steps too large for the collision rate, underestimated omega_max, extreme mass
ratios, a species with very few particles; and measuring only the diagnostics asked for.

Each hazard is detected and handled (adapted, or a clear error/warning), and
the handling is checked against something computed independently of the
code under test: the equilibrium collision frequency from the mixture's own
attributes, the theory's homogeneous state (granvisc), the Maxwellian value
c_i = 0 of an elastic gas, or the same run with everything measured.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import granvisc
import esmc
from esmc import api as A
from esmc import collide as C
from esmc import state as S

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

K = 4.0  # standard errors (false alarm ~1 in 16 000 per check)


def _rate_theory(mix):
    """sum_i x_i omega_i / nu: collisions suffered per particle per 1/nu, Maxwellian equilibrium."""
    x = mix.fractions.reshape(-1)
    n = float(mix.number_density)
    m = mix.masses.reshape(-1)
    s = len(x)
    sig = mix.sigma_ij.reshape(s, s)
    chi = mix.chi.reshape(s, s)
    gbar = np.sqrt(8.0 * (1.0 / m[:, None] + 1.0 / m[None, :]) / np.pi)
    omega = np.sum(np.pi * sig**2 * (n * x)[None, :] * chi * gbar, axis=1)
    return float(np.sum(x * omega) / float(mix.nu(1.0)))


# ------------------------------------------------------------- time step
def test_a_time_step_too_large_is_refused_with_a_step_that_works():
    mix = granvisc.Mixture(masses=[1.0], phi=0.45, alpha=0.9)
    with pytest.raises(ValueError, match="too large for the collision rate") as info:
        esmc.simulate(mix, particles=500, replicas=2, duration=10.0, h=0.05)
    h = float(re.search(r"use h <= ([0-9.e+-]+)", str(info.value)).group(1))
    r = esmc.simulate(mix, particles=500, replicas=2, duration=6.0, burn_in=2.0, h=h, shear=0.05, theory=False)
    assert r.collision_fraction <= A.AUTO_COLLISIONS_PER_STEP  # the recommended h is that of h="auto"


def test_auto_time_step_keeps_one_percent_colliding_per_step():
    dense = granvisc.Mixture(masses=[1.0], phi=0.45, alpha=0.9)  # omega/nu ~ 9: 3e-3 would be 2.8 % per step
    r = esmc.simulate(dense, particles=500, replicas=2, duration=6.0, burn_in=2.0, h="auto", shear=0.05, theory=False)
    want = A.AUTO_COLLISIONS_PER_STEP / float(A.collision_fractions(S.build_system(dense, 500), 1.0).max())
    assert r.params["h"] == pytest.approx(want, rel=1e-12) and r.params["h"] < A.DEFAULTS["h"]
    # measured: collisions per particle and step from the counters of the run
    assert r.collisions_per_particle / r.params["total_steps"] == pytest.approx(0.01, rel=0.05)  # 5 %: T drifts
    dilute = granvisc.Mixture(masses=[1.0], phi=0.0, alpha=0.9)  # omega/nu = 2: 3e-3 is 0.6 %, kept
    r = esmc.simulate(dilute, particles=500, replicas=2, duration=14.0, burn_in=2.0, h="auto", theory=False)
    assert r.params["h"] == A.DEFAULTS["h"]


def test_measured_collision_fraction_follows_the_partial_temperatures():
    mix = granvisc.Mixture(mass_ratio=4.0, x1=0.5, phi=0.2, alpha=0.8)
    system, params, shears, layout = A.plan(mix, particles=4000, replicas=2, seed=1, shear=0.1, duration=20.0,
                                            burn_in=5.0, h=3e-3, estimator="plateau", thermostat=True)
    state = S.new_state(system, 2, 1, layout["nbins"])
    # a fresh Maxwellian: the equilibrium estimate, up to the sampling of T_i from 2000 particles
    assert A.measured_fraction(system, state, 3e-3) == pytest.approx(A.collision_fractions(system, 3e-3).max(),
                                                                      rel=0.02)
    state.U[:, : system.counts[0]] *= 3.0  # species 0 nine times hotter
    T_i = system.masses * np.array([np.mean(np.sum(state.U[0, system.off[i]:system.off[i + 1]] ** 2, axis=1)) / 3
                                    for i in range(2)])
    T = float(np.sum(system.counts * T_i) / system.N)
    from esmc.measure import recompute_sums

    for r in range(2):
        recompute_sums(state.U[r], system.off, state.sums[r])
    want = A.collision_fractions(system, 3e-3, T_i / T).max()
    assert A.measured_fraction(system, state, 3e-3) == pytest.approx(want, rel=0.02)


def test_a_time_step_that_becomes_too_large_during_the_run_is_stopped(monkeypatch):
    """Defence in depth: if a too-large h got past the plan, the run stops with a clear error."""
    from esmc import driver as D

    real = D.plan

    def lax_plan(*args, **kw):
        system, params, shears, layout = real(*args, **{**kw, "h": 3e-3})
        params["h"] = 0.06  # what the kernels will use: 0.06 * omega/nu ~ 0.24 of the particles per step
        return system, params, shears, layout

    monkeypatch.setattr(D, "plan", lax_plan)
    mix = granvisc.Mixture(mass_ratio=2.0, x1=0.5, phi=0.3, alpha=0.9)
    with pytest.raises(ValueError, match="too large for the collision rate reached during the run"):
        esmc.simulate(mix, particles=500, replicas=2, duration=60.0, theory=False)


# -------------------------------------------------------------- omega_max
def test_an_underestimated_omega_max_is_raised_retuned_and_reported(monkeypatch):
    mix = granvisc.Mixture(mass_ratio=4.0, x1=0.5, phi=0.2, alpha=1.0)  # elastic, unsheared: no transient
    monkeypatch.setattr(C, "BOUND_SIGMAS", 0.5)  # initial bounds at 0.5 thermal sd: most candidates exceed them
    kw = dict(particles=4000, replicas=2, shear=0.0, theory=False)
    with pytest.warns(esmc.EsmcWarning, match="omega_max were too low during the measurement window"):
        early = esmc.simulate(mix, burn_in=0.0, duration=8.0, **kw)
    # raised on the fly within the first steps (~2e-4 of the window's collision rate lost, seen)
    assert early.bound_raises > 10 and early.clipped_fraction > A.WARN_CLIPPED
    # after the first rebase (2 collisions per particle) the bounds are back at 5 sd: what is lost in a
    # window that starts later is the rare Maxwellian excess over 5 sd (probability 3e-7 per
    # candidate, ~12 candidates per collision: < 1e-5 of the collisions, 1e-7 seen), and the
    # collision rate is the Enskog one
    r = esmc.simulate(mix, burn_in=1.5, duration=15.0, **kw)
    assert r.clipped_fraction < 1e-5 and r.bound_raises > 10
    rate = 2.0 * float(np.mean(r.replica_values["collisions"])) / (r.params["particles"] * r.params["h"])
    # ~2e5 collisions in the window: Poisson error 0.25 %; 1 % is 4 of them
    assert rate == pytest.approx(_rate_theory(mix), rel=0.01)


# -------------------------------------------------------- extreme masses
def test_mass_ratio_1e3_slow_relaxation_is_detected_and_auto_burn_in_handles_it():
    mix = granvisc.Mixture(mass_ratio=1e-3, x1=0.5, phi=0.2, alpha=0.8)
    kw = dict(particles=1000, replicas=4, shear=0.0, theory=True)
    with pytest.warns(esmc.EsmcWarning, match=r"species 1 \(m_i/m_a = 1e\+03\) relaxes its velocities in ~23"):
        esmc.simulate(mix, duration=20.0, burn_in=5.0, **kw)
    r = esmc.simulate(mix, duration=400.0, burn_in="auto", **kw)
    assert r.params["burn_in"] == pytest.approx(A.AUTO_BURN_IN_TIMES * r.relaxation_time) and r.relaxation_time > 20
    th = r.theory
    # delta: the first Sonine theory's own error at this mass ratio is not known; the light
    # species' cumulant is c = 0.05, whose higher-Sonine corrections (10-20 % of c) move
    # zeta_i by ~3c/32 x 20 % < 0.2 %.  3 % covers them with a wide margin while still
    # separating the relaxed state from the start (gamma_1 = 1 at t = 0 against 0.0126).
    for i in range(2):
        g, se, want = float(r.gamma[i]), float(r.gamma_stderr[i]), th["gamma"][i]
        assert abs(g - want) <= K * se + 0.03 * want, (i, g, se, want)
    assert abs(r.zeta - th["zeta"]) <= K * r.zeta_stderr + 0.03 * th["zeta"]
    # the bounds followed the partial temperatures (T_1/T = 0.013, T_2/T = 1.99): the heavy pairs' were
    # raised (at the start's 5 sd of T they would sit at 3.5 sd of 2T: 1e-3 of the candidates above),
    # so nothing beyond the rare Maxwellian excess is lost; and the light pairs' were lowered from
    # 9x their thermal scale, which keeps the candidates per accepted collision near 17 (seen)
    assert r.clipped_fraction < 1e-5 and r.candidates / r.collisions < 30


def test_mass_ratio_1e3_heavy_first_is_the_same_mixture():
    a = S.build_system(granvisc.Mixture(mass_ratio=1e-3, x1=0.5, phi=0.2, alpha=0.8), 1000)
    b = S.build_system(granvisc.Mixture(mass_ratio=1e3, x1=0.5, phi=0.2, alpha=0.8), 1000)
    assert A.relaxation_times(a)[::-1] == pytest.approx(A.relaxation_times(b), rel=1e-12)


# ------------------------------------------------------ few particles
def test_a_species_with_very_few_particles_is_warned_about_and_its_cumulant_is_unbiased():
    mix = granvisc.Mixture(masses=[1.0, 1.0], fractions=[0.01, 0.99], phi=0.1, alpha=1.0)  # 10 of 1000
    with pytest.warns(esmc.EsmcWarning, match="species 0 .* has only 10 particles per replica"):
        r = esmc.simulate(mix, particles=1000, replicas=8, shear=0.0, duration=250.0, burn_in=1.0, theory=False)
    # Elastic and unsheared: the Maxwellian is exact, c_0 = 0 and gamma_0 = 1.  An average of
    # per-step ratios <V^4>/<V^2>^2 over 10 particles would give c_0 = -4/(3 N_0 + 2) = -0.125.
    c0, se = float(r.c[0]), float(r.c_stderr[0])
    assert K * se < 0.06  # enough statistics to see a bias of -0.125
    assert abs(c0) <= K * se
    assert abs(float(r.gamma[0]) - 1.0) <= K * float(r.gamma_stderr[0])


# ------------------------------------------------------------ diagnostics
def test_only_the_asked_diagnostics_are_measured_and_the_dynamics_is_unchanged():
    mix = granvisc.Mixture(mass_ratio=4.0, x1=0.5, phi=0.2, alpha=0.8)
    kw = dict(particles=1000, replicas=2, seed=4, duration=12.0, burn_in=5.0, theory=False)
    full = esmc.simulate(mix, **kw)
    eta = esmc.simulate(mix, measure=["eta"], **kw)
    hom = esmc.simulate(mix, measure=("gamma", "c"), **kw)
    assert eta.eta == full.eta and eta.eta_stderr == full.eta_stderr  # bit for bit
    assert eta.zeta is None and eta.c is None and eta.pressure is None and eta.diagnostics == ("eta",)
    assert np.array_equal(hom.c, full.c) and np.array_equal(hom.gamma, full.gamma) and hom.eta is None
    assert full.candidates == eta.candidates == hom.candidates and full.collisions == hom.collisions
    assert np.all(hom.series["pxy_collisional"] == 0.0) and np.all(eta.series["zeta"] == 0.0)  # not accumulated
    assert eta.to_dict()["zeta"] is None
    with pytest.raises(ValueError, match="measure must name diagnostics among"):
        esmc.simulate(mix, measure=["viscosity"], **kw)


def test_dilute_runs_skip_the_collisional_transfer_with_the_same_numbers():
    mix = granvisc.Mixture(masses=[1.0], phi=0.0, alpha=0.9)
    system = S.build_system(mix, 500)
    names, flags = A.measure_flags(None, system)
    from esmc.layout import MEAS_PC

    assert "eta" in names and not flags & MEAS_PC  # P^c = 0 exactly at phi = 0: not computed
    r = esmc.simulate(mix, particles=500, replicas=2, duration=20.0, theory=False)
    assert r.eta_collisional == 0.0 and r.pressure_collisional == 0.0 and r.eta == r.eta_kinetic


def test_combine_refuses_blocks_that_do_not_make_one_run():
    mix = granvisc.Mixture(mass_ratio=2.0, x1=0.5, phi=0.2, alpha=0.8)
    kw = dict(particles=500, replicas=4, duration=10.0, burn_in=2.0)
    b1 = A.simulate_block(mix, block=(0, 2), **kw)
    b2 = A.simulate_block(mix, block=(2, 4), **kw)
    b3 = A.simulate_block(mix, block=(2, 4), **{**kw, "seed": 2})
    ref = esmc.simulate(mix, theory=False, **kw)
    got = A.combine(mix, [b2, b1], theory=False)
    assert got.eta == ref.eta and got.eta_stderr == ref.eta_stderr and got.candidates == ref.candidates
    with pytest.raises(ValueError, match="exactly once"):
        A.combine(mix, [b1], theory=False)
    with pytest.raises(ValueError, match="different runs"):
        A.combine(mix, [b1, b3], theory=False)
    with pytest.raises(ValueError, match="block must satisfy"):
        A.simulate_block(mix, block=(3, 6), **kw)
    assert math.isfinite(got.relaxation_time)


def test_esmc_run_command_line_takes_auto_settings_and_measure(tmp_path, monkeypatch, capsys):
    import json

    from esmc import cli

    monkeypatch.chdir(tmp_path)  # the default checkpoint folder goes here (and is emptied after the run)
    rc = cli.main(["run", "--masses", "1", "--phi", "0.45", "--alpha", "0.9", "--particles", "500", "--replicas", "2",
                   "--duration", "6", "--burn-in", "2", "--time-step", "auto", "--shear", "0.05", "--measure",
                   "eta,gamma", "--json", "--no-progress", "--no-theory"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["diagnostics"] == ["eta", "gamma"] and d["zeta"] is None and d["c"] is None and d["eta"] > 0
    assert d["params"]["h"] < A.DEFAULTS["h"] and d["collision_fraction"] <= A.AUTO_COLLISIONS_PER_STEP * 1.05
    assert cli.main(["run", "--measure", "viscosity", "--no-progress"]) == 2
    assert "measure must name diagnostics" in capsys.readouterr().err
