"""ESMC against the theory: equilibrium pressure, elastic viscosities, driven homogeneous state, Figs. 3, 5, 6.

The expected values are computed here from the printed equations of the
seed paper (one species: (55)-(59); the pressure (36)) or, for mixtures,
from ``granvisc.shear_viscosity`` (the theory under comparison); never from
esmc.

Every tolerance is ``K * stderr + delta``: the standard error over
independent replicas times K = 4 (a false alarm once in ~16 000 checks),
plus ``delta``, the known size of the difference between what the
simulation computes (the Enskog equation, solved exactly up to statistical
error) and what the theory computes (its first Sonine approximation), with
its reason next to it.  The simulations' own systematic errors: the
non-Newtonian O(a*^2) bias of the plateau estimator is added to delta
(:func:`bias`); the time step nu*dt = 3e-3 and finite N are below 0.3 %
and 0.2 % (``benchmarks/bench_esmc_estimator.py systematics``: no change
beyond the error bars between nu*dt = 1e-3 and 3e-3, nor between 1000 and
10000 particles per replica) and are covered by the deltas of the viscosity
checks; for the pressures and the homogeneous state, the exact (36) is
matched within 0.05 %.

Fast versions run in the default suite (a few seconds each); ``-m slow``
runs the same checks with ~10x the statistics (minutes).
"""

from __future__ import annotations

import numpy as np
import pytest

import granvisc
import esmc
from esmc import estimate as esmc_estimate
from esmc import theory as esmc_theory

from _reference import chi_51

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

K = 4.0  # standard errors


# ----------------------------------------------------------- closed forms
def one_species_theory(alpha, phi):
    """First-Sonine Enskog results for one driven species, eqs. (55)-(59), reduced (60)-(61).

    nu = sqrt(pi) n sigma^2 v0, v0 = 2 sqrt(T/m)  ->  nu = 2 sqrt(pi) n sigma^2 sqrt(T/m).
    """
    chi = (1.0 - phi / 2.0) / (1.0 - phi) ** 3  # (51) for one species (Carnahan-Starling)
    c = 32.0 * (1 - alpha) * (1 - 2 * alpha**2) / (81 - 17 * alpha + 30 * alpha**2 * (1 - alpha))  # (56)
    nu_eta = 1.6 * chi * (1 - 0.25 * (1 - alpha) ** 2) * (1 - c / 64)  # (59) / nu
    zeta = (2.0 / 3.0) * chi * (1 - alpha**2) * (1 + 3 * c / 32)  # (55) / nu
    eta_k = (1 - 0.4 * (1 + alpha) * (1 - 3 * alpha) * phi * chi) / (nu_eta - zeta)  # (58), xi = zeta
    # (57): second term nu/(nT) (4/5) sqrt(mT/pi) phi n chi sigma (1+alpha)(1-c/32), n sigma^3 = 6 phi/pi
    eta_c_bulk = 48.0 / (5.0 * np.pi) * phi**2 * chi * (1 + alpha) * (1 - c / 32)
    eta = eta_k * (1 + 0.8 * phi * chi * (1 + alpha)) + eta_c_bulk
    return dict(eta=eta, eta_kinetic=eta_k, c=c, zeta=zeta, pressure=1 + 2 * phi * chi * (1 + alpha), chi=chi)


def pressure_36(mix, gamma=None, chi=None):
    """(36): p/(nT) = sum_i x_i gamma_i + (2 pi/3) n sum_ij sigma_ij^3 chi_ij x_i x_j mu_ji (1+alpha_ij) gamma_i.

    ``chi``: the contact values to use (default the mixture's; the equilibrium checks pass the
    independent transcription of (51), tests/_reference.py)."""
    s = mix.s
    x = mix.fractions.reshape(s)
    g = np.ones(s) if gamma is None else np.asarray(gamma)
    n = float(mix.number_density)
    sig = mix.sigma_ij.reshape(s, s)
    chi = mix.chi.reshape(s, s) if chi is None else np.asarray(chi).reshape(s, s)
    a = mix.alpha_ij.reshape(s, s)
    mu_ji = mix.mu_ij.reshape(s, s).T
    return float(np.sum(x * g) + 2 * np.pi / 3 * n * np.sum(sig**3 * chi * np.outer(x, x) * mu_ji * (1 + a) * g[:, None]))


def _sim(mix, **kw):
    kw.setdefault("seed", 2024)
    kw.setdefault("theory", False)
    return esmc.simulate(mix, **kw)


#: Relative bias of the plateau estimator per a*^2: eta*(a*) = eta*(0)(1 - k a*^2),
#: measured with long runs at several a* (benchmarks/bench_esmc_estimator.py):
#: k = 0.54 +- 0.12 (one species, dilute, elastic), 0.32 +- 0.13 (Fig. 5's
#: point).  0.8 bounds both.
K_BIAS = 0.8


def bias(r):
    """Upper bound of the non-Newtonian bias of a run's plateau estimate (relative)."""
    return K_BIAS * float(np.mean(r.replica_values["a_star2"]))


def _close(sim, se, want, delta, what):
    tol = K * se + delta
    line = f"{what}: simulated {sim:.5g} +- {se:.2g}, theory {want:.5g}, tolerance {tol:.3g}"
    print(line)  # the numbers of the closing note: python -m pytest -s tests/esmc/test_esmc_validation.py
    assert abs(sim - want) <= tol, line


# ------------------------------------------------------------ equilibrium
EQUILIBRIUM = [
    dict(masses=[1.0], phi=0.1),
    dict(masses=[1.0], phi=0.35),
    dict(mass_ratio=4.0, size_ratio=2.0, x1=0.3, phi=0.25),
    dict(masses=[1.0, 3.0, 0.5], diameters=[1.0, 1.5, 0.8], fractions=[0.4, 0.35, 0.25], phi=0.2),
]


def _equilibrium(kw, particles, replicas, duration):
    mix = granvisc.Mixture(alpha=1.0, **kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=1.0)
    want = pressure_36(mix, chi=chi_51(float(mix.phi), mix.fractions.reshape(-1), mix.diameters.reshape(-1)))
    # the statistics resolve 0.3 % of the collisional part (so that a 1 % error in the
    # collisional transfer (70) or the acceptance fails by > 3 standard errors)
    assert K * r.pressure_stderr <= 0.003 * (want - 1.0), (r.pressure_stderr, want)
    # The collisional pressure is exact for any isotropic distribution (its
    # integrand is quadratic in the velocities), so delta covers only the
    # finite-N effect: zero total momentum makes pairs anticorrelated,
    # <|V_k - V_l|^2> = 2<V^2> N/(N-1): a relative 1/N of p^c.
    delta = (want - 1.0) / particles * 2
    _close(r.pressure, r.pressure_stderr, want, delta, f"p* {kw}")
    # kinetic part: p^k* = sum m V^2/(3NT) = 1 by the definition of T
    assert abs(r.pressure_kinetic - 1.0) < 1e-12
    # the literal sum (70) over accepted collisions estimates the same thing
    lit = r.replica_values["pressure_collisional_accepted"] + 1.0
    m, se = lit.mean(), lit.std(ddof=1) / np.sqrt(lit.size)
    _close(m, se, want, delta, f"p* from literal (70) {kw}")


@pytest.mark.parametrize("kw", EQUILIBRIUM)
def test_equilibrium_pressure_is_eq_36_to_0_3_percent_of_its_collisional_part(kw):
    """(36), (69)-(70): the simulated P^k + P^c at a = 0, alpha = 1 equals (36)."""
    _equilibrium(kw, particles=4000, replicas=8, duration=40.0)


@pytest.mark.slow
@pytest.mark.parametrize("kw", EQUILIBRIUM + [dict(masses=[1.0], phi=0.45), dict(mass_ratio=10.0, x1=0.7, phi=0.3)])
def test_equilibrium_pressure_is_eq_36_slow(kw):
    """(36), (69)-(70): the simulated P^k + P^c at a = 0, alpha = 1 equals (36) (more mixtures, longer runs)."""
    _equilibrium(kw, particles=10000, replicas=8, duration=40.0)


# ------------------------------------------------------ elastic viscosity
def _dilute_elastic(particles, replicas, duration, shear):
    mix = granvisc.Mixture(masses=[1.0], phi=0.0, alpha=1.0)
    r = _sim(mix, particles=particles, replicas=replicas, shear=shear, duration=duration)
    # The simulation solves the Boltzmann equation; its exact Chapman-Enskog
    # viscosity is 1.016 x the first-Sonine 5/8 (Chapman & Cowling).  delta:
    # the next digit of that factor (1.0160 +- 0.0005) and the O(a*^2) bias.
    want = 1.016 * 5.0 / 8.0
    _close(r.eta, r.eta_stderr, want, (0.0005 + bias(r)) * want, "dilute elastic eta*")
    return r


def test_dilute_elastic_viscosity_smoke_check_within_5_percent_of_chapman_enskog():
    """A smoke check only: 4 stderr here is ~5 %, which cannot tell 5/8 from 1.016 x 5/8 (the slow
    version can).  The stage checks below (energy balance, collision frequency, pressure, energy
    loss per collision, estimator) are what a 1 % error in the simulation fails."""
    _dilute_elastic(particles=4000, replicas=8, duration=60.0, shear=0.1)


@pytest.mark.slow
def test_dilute_elastic_viscosity_is_the_exact_chapman_enskog_value_not_first_sonine_slow():
    # a* ~ 0.065 (bias ~ -0.2 %, bounded by 0.35 %) and enough statistics that
    # 4 stderr comes below 1 %, so that this also rules out the first Sonine 5/8
    r = _dilute_elastic(particles=20000, replicas=16, duration=1000.0, shear=0.08)
    assert K * r.eta_stderr < 0.01 * r.eta
    assert abs(r.eta - 5.0 / 8.0) > K * r.eta_stderr


def _dense_elastic(phi, particles, replicas, duration, shear):
    mix = granvisc.Mixture(masses=[1.0], phi=phi, alpha=1.0)
    r = _sim(mix, particles=particles, replicas=replicas, shear=shear, duration=duration)
    th = one_species_theory(1.0, phi)
    # Enskog's first Sonine value (57)-(59) at alpha = 1.  delta: the higher
    # Sonine corrections multiply the part carried by eta^k (the kinetic part and
    # the 4/5 phi chi (1+alpha) eta^k of (57)) by at most the dilute 1.016
    # (they fall with density); the bulk term is exact.  Plus 0.3 % for the
    # time step and finite N, and the O(a*^2) bias.
    delta = 0.016 * th["eta_kinetic"] * (1 + 1.6 * phi * th["chi"]) + (0.003 + bias(r)) * th["eta"]
    _close(r.eta, r.eta_stderr, th["eta"], delta, f"dense elastic eta* phi={phi}")
    _close(r.pressure, r.pressure_stderr, th["pressure"], 0.01 * th["pressure"] * 0.5,
           f"sheared p* phi={phi} (O(a*^2) from (36))")


def test_dense_elastic_viscosity_is_the_enskog_value():
    """(57)-(59) at alpha = 1: the simulated dense elastic eta* is Enskog's (within the higher-Sonine margin)."""
    _dense_elastic(0.2, particles=4000, replicas=8, duration=50.0, shear=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("phi", [0.2, 0.4])
def test_dense_elastic_viscosity_is_the_enskog_value_slow(phi):
    """(57)-(59) at alpha = 1: the simulated dense elastic eta* is Enskog's (longer runs)."""
    _dense_elastic(phi, particles=10000, replicas=10, duration=150.0, shear=0.06 if phi == 0.4 else 0.1)


# -------------------------------------------- driven homogeneous state
def _homogeneous_one(alpha, phi, particles, replicas, duration):
    mix = granvisc.Mixture(masses=[1.0], phi=phi, alpha=alpha)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=2.0)
    th = one_species_theory(alpha, phi)
    # c: the first Sonine value (56) neglects the higher Sonine terms, which
    # change c by 10-20 % of itself for 0.6 <= alpha <= 0.9 (DSMC of the
    # homogeneous states: Brey, Ruiz-Montero & Cubero, PRE 54, 3664 (1996);
    # Montanero & Santos, Granular Matter 2, 53 (2000)).  delta = 25 % of |c|
    # + 0.002 (|c| itself is only 0.025-0.05 here).
    _close(float(r.c[0]), float(r.c_stderr[0]), th["c"], 0.25 * abs(th["c"]) + 0.002, f"c alpha={alpha}")
    # zeta depends on c only through (1 + 3c/32): the c error above moves it
    # by 3/32 * 0.25|c| < 0.2 %.
    _close(r.zeta, r.zeta_stderr, th["zeta"], 0.002 * th["zeta"], f"zeta* alpha={alpha}")
    _close(r.pressure, r.pressure_stderr, th["pressure"], 2.0 * (th["pressure"] - 1) / particles, "p*")
    assert r.eta is None


def test_driven_homogeneous_state_one_species_is_eqs_55_56_36():
    """(55), (56), (36): c, zeta* and p* of the simulated driven homogeneous state of one species."""
    _homogeneous_one(0.8, 0.2, particles=4000, replicas=4, duration=20.0)


@pytest.mark.slow
@pytest.mark.parametrize("alpha,phi", [(0.9, 0.1), (0.8, 0.2), (0.6, 0.0), (0.6, 0.4)])
def test_driven_homogeneous_state_one_species_is_eqs_55_56_36_slow(alpha, phi):
    """(55), (56), (36): c, zeta* and p* of the simulated driven homogeneous state of one species (longer runs)."""
    _homogeneous_one(alpha, phi, particles=10000, replicas=8, duration=60.0)


def _homogeneous_binary(kw, particles, replicas, duration):
    if not esmc_theory.available():
        pytest.skip("granvisc.shear_viscosity is not available")
    mix = granvisc.Mixture(**kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=2.0, theory=True)
    th = r.theory
    for i in range(2):
        # c_i: first Sonine values; delta as for one species (25 % of |c_i| + 0.003)
        _close(float(r.c[i]), float(r.c_stderr[i]), th["c"][i], 0.25 * abs(th["c"][i]) + 0.003, f"c_{i + 1} {kw}")
        # gamma_i: they move with the c_i through the O(c) terms of the cooling
        # rates zeta_i; a 25 % error of c ~ 0.03 changes zeta_i by ~0.1 %, and
        # gamma_i by less; delta = 0.2 %.  (The Maxwellian gamma_1 = 1.1457 at
        # Fig. 5's point is 0.3 % off the cumulant theory's 1.1422.)
        _close(float(r.gamma[i]), float(r.gamma_stderr[i]), th["gamma"][i], 0.002 * th["gamma"][i],
               f"gamma_{i + 1} {kw}")
    _close(r.zeta, r.zeta_stderr, th["zeta"], 0.002 * th["zeta"], f"zeta* {kw}")
    # (36) is exact given the gamma_i (quadratic integrand), so it is checked
    # with the simulated gamma_i; delta: the finite-N 1/N of p^c
    want = pressure_36(mix, r.gamma)
    _close(r.pressure, r.pressure_stderr, want, 2.0 * (want - 1) / particles, "p* (36) with the simulated gamma_i")


HOMOGENEOUS = [
    dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8),
    dict(mass_ratio=2.0, size_ratio=2.0, x1=0.3, phi=0.1, alpha=0.7),
]


@pytest.mark.parametrize("kw", HOMOGENEOUS[:1])
def test_driven_homogeneous_state_binary_is_the_theorys(kw):
    """(35), (43): c_i, gamma_i and zeta* of the simulated driven binary state against granvisc's."""
    _homogeneous_binary(kw, particles=10000, replicas=8, duration=30.0)


@pytest.mark.slow
@pytest.mark.parametrize("kw", HOMOGENEOUS + [dict(mass_ratio=10.0, x1=0.5, phi=0.2, alpha=0.7)])
def test_driven_homogeneous_state_binary_is_the_theorys_slow(kw):
    """(35), (43): c_i, gamma_i and zeta* of the simulated driven binary state against granvisc's (longer runs)."""
    _homogeneous_binary(kw, particles=10000, replicas=8, duration=60.0)


# ------------------------------------------------------------- Fig. 3
# Fig. 3: one species, eta* vs alpha at phi = 0, 0.2, 0.4.  The paper reports
# agreement except "perhaps at phi = 0.4 for strong dissipation (alpha = 0.6)".
# delta: the first Sonine approximation of the kinetic part is off by 1.6 % at
# alpha = 1 and the error grows as alpha decreases (the seed, Sec. VI: "the
# discrepancies tend to increase as alpha decreases"); measured here, -3.2 % at
# phi = 0, alpha = 0.6 (after the O(a*^2) bias).  The collisional bulk term is
# exact.  So delta = 4 % of the part carried by eta^k, plus 0.3 % for time step
# and finite N, plus the O(a*^2) bias.
FIG3 = [(0.0, 0.6), (0.2, 0.8), (0.4, 0.9), (0.0, 0.8), (0.2, 0.6), (0.4, 0.6)]


def _fig3(phi, alpha, particles, replicas, duration):
    mix = granvisc.Mixture(masses=[1.0], phi=phi, alpha=alpha)
    # a* is held where a*.eta* <~ 0.3 (dense gases have large eta* in units of 1/nu)
    shear = 0.1 if phi < 0.3 else 0.05
    r = _sim(mix, particles=particles, replicas=replicas, shear=shear, duration=duration)
    th = one_species_theory(alpha, phi)
    kin_part = th["eta_kinetic"] * (1 + 0.8 * phi * th["chi"] * (1 + alpha))
    _close(r.eta, r.eta_stderr, th["eta"], 0.04 * kin_part + (0.003 + bias(r)) * th["eta"],
           f"Fig. 3 eta* phi={phi} alpha={alpha}")


@pytest.mark.parametrize("phi,alpha", FIG3[:2])
def test_fig3_one_species_viscosity_is_eqs_57_to_59(phi, alpha):
    """(57)-(59): the simulated one-species eta* of Fig. 3 against the first Sonine theory."""
    _fig3(phi, alpha, particles=4000, replicas=8, duration=40.0)


@pytest.mark.slow
@pytest.mark.parametrize("phi,alpha", FIG3)
def test_fig3_one_species_viscosity_is_eqs_57_to_59_slow(phi, alpha):
    """(57)-(59): the simulated one-species eta* of Fig. 3 against the first Sonine theory (more points)."""
    _fig3(phi, alpha, particles=10000, replicas=10, duration=150.0)


# -------------------------------------------------------- Figs. 5 and 6
# Binary: m1/m2 = 4 (Fig. 5: eta* vs phi) and m1/m2 varied (Fig. 6, phi = 0.2);
# sigma1/sigma2 = 1, x1 = 1/2.  The paper finds "good agreement", with the
# discrepancies growing as alpha decreases (Fig. 6).  delta = 3 % at
# alpha >= 0.8 and 5 % at alpha = 0.7: the first Sonine error of the kinetic
# part (1.6 % elastic, ~3-4 % at alpha = 0.6-0.7 for one species, measured by
# test_fig3_*), which carries most of eta* at phi <= 0.3.
FIG5 = [(0.1, 0.8), (0.2, 0.8), (0.3, 0.7), (0.2, 0.9)]
FIG6 = [(2.0, 0.8), (8.0, 0.7)]


def _binary_vs_theory(kw, alpha, particles, replicas, duration):
    if not esmc_theory.available():
        pytest.skip("granvisc.shear_viscosity is not available yet")
    mix = granvisc.Mixture(size_ratio=1.0, x1=0.5, alpha=alpha, **kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.1 if kw.get("phi", 0.2) < 0.3 else 0.06,
             duration=duration, theory=True)
    want = r.theory["eta"]
    delta = (0.03 if alpha >= 0.8 else 0.05) * want + bias(r) * want
    _close(r.eta, r.eta_stderr, want, delta, f"eta* {kw} alpha={alpha}")


@pytest.mark.parametrize("phi,alpha", FIG5[1:2])
def test_fig5_binary_viscosity_vs_density_is_the_theorys(phi, alpha):
    """(46), (50): the simulated binary eta* of Fig. 5 against granvisc's first Sonine value."""
    _binary_vs_theory(dict(mass_ratio=4.0, phi=phi), alpha, particles=4000, replicas=8, duration=40.0)


@pytest.mark.parametrize("mass_ratio,alpha", FIG6[:1])
def test_fig6_binary_viscosity_vs_mass_ratio_is_the_theorys(mass_ratio, alpha):
    """(46), (50): the simulated binary eta* of Fig. 6 against granvisc's first Sonine value."""
    _binary_vs_theory(dict(mass_ratio=mass_ratio, phi=0.2), alpha, particles=4000, replicas=8, duration=40.0)


@pytest.mark.slow
@pytest.mark.parametrize("phi,alpha", FIG5)
def test_fig5_binary_viscosity_vs_density_is_the_theorys_slow(phi, alpha):
    """(46), (50): the simulated binary eta* of Fig. 5 against granvisc's first Sonine value (more points)."""
    _binary_vs_theory(dict(mass_ratio=4.0, phi=phi), alpha, particles=10000, replicas=10, duration=150.0)


@pytest.mark.slow
@pytest.mark.parametrize("mass_ratio,alpha", FIG6 + [(1.0, 0.7), (6.0, 0.9)])
def test_fig6_binary_viscosity_vs_mass_ratio_is_the_theorys_slow(mass_ratio, alpha):
    """(46), (50): the simulated binary eta* of Fig. 6 against granvisc's first Sonine value (more points)."""
    _binary_vs_theory(dict(mass_ratio=mass_ratio, phi=0.2), alpha, particles=10000, replicas=10, duration=150.0)


# ============================================================================
# Stage checks: each stage of the simulation against an exact (or exactly known)
# property, independent of the plateau estimator and of the first Sonine theory.
# A 1 % error in the collision rule, the acceptance, the collisional transfer, the
# streaming/thermostat, the measurement or the estimator fails at least one of them.
# ============================================================================
def _nu_reduced(mix):
    """nu / n of (61) at T = 1, in the mixture's units: sqrt(pi) sigma_ab^2 sqrt(2 (1/m_a + 1/m_b))."""
    a, b = mix.reference if mix.s > 1 else (0, 0)
    m = mix.masses.reshape(-1)
    sig = mix.sigma_ij.reshape(mix.s, mix.s)
    return np.sqrt(np.pi) * sig[a, b] ** 2 * np.sqrt(2 * (1 / m[a] + 1 / m[b]))


STAGE_MIXTURES = [
    dict(masses=[1.0], phi=0.3, alpha=1.0),
    dict(mass_ratio=4.0, size_ratio=2.0, x1=0.3, phi=0.25, alpha=0.7),
    dict(masses=[1.0, 3.0, 0.5], diameters=[1.0, 1.5, 0.8], fractions=[0.4, 0.35, 0.25], phi=0.2,
         alpha_ij=[[0.9, 0.6, 0.8], [0.6, 0.7, 0.95], [0.8, 0.95, 1.0]]),
]


@pytest.mark.parametrize("kw", STAGE_MIXTURES)
def test_unsheared_runs_conserve_energy_exactly(kw):
    """Collision rule (67)-(68), the dissipation bookkeeping (1 - alpha^2) and the thermostat: without
    shear, elastic collisions conserve sum m V^2 and the thermostat restores exactly what the inelastic
    ones lose, so T is constant to rounding over the whole run (T is measured from the particles'
    moment sums, which the collisions update).  Measured: 1e-14 over 400 bins; 1e-11 allows for
    the accumulation of rounding over longer runs.  A collision rule that is off by 1e-6 fails."""
    mix = granvisc.Mixture(**kw)
    r = _sim(mix, particles=2000, replicas=2, shear=0.0, duration=12.0, burn_in=1.0, measure=("gamma",))
    assert np.all(np.ptp(r.series["ln_T"], axis=1) < 1e-11), np.ptp(r.series["ln_T"], axis=1)


def _heating_balance(kw, particles, replicas, duration, shear):
    """Energy balance of a sheared driven run: d ln T / ds = -(2/3) a* P*_xy + (1/3) a*^2 h P^k*_yy.

    With the thermostat restoring the dissipated energy, only the viscous work heats the system.
    The first term is the work of the full pressure tensor, kinetic (69) plus collisional with the
    *literal* transfer (70) (the momentum that accepted collisions carried over sigma_ij: it is the
    collisional work exactly, collision by collision); the second is the O(dt) part of the discrete
    streaming step V_x -> V_x - a V_y dt, which adds (a dt)^2 sum m V_y^2 / 2.  Both sides from the
    per-bin series: bin means at the bin centres, the right side integrated by the trapezoidal rule.
    Returns per-replica relative differences.
    """
    mix = granvisc.Mixture(**kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=shear, duration=duration, burn_in=1.0,
             measure=("eta", "pressure", "literal", "gamma"))
    ts = r.series
    h = r.params["h"]
    ds = np.diff(np.concatenate([[0.0], ts["s"]]))
    a = ts["a_star"]
    rate = (-(2 / 3) * a * (ts["pxy_kinetic"] + ts["pxy_collisional_accepted"])
            + (1 / 3) * a**2 * h * ts["pressure_tensor_kinetic"][..., 1])
    heat = np.sum(0.5 * (rate[:, 1:] + rate[:, :-1]) * 0.5 * (ds[1:] + ds[:-1]), axis=1)
    dlnT = ts["ln_T"][:, -1] - ts["ln_T"][:, 0]
    collisional_share = np.mean(np.sum(-a * ts["pxy_collisional_accepted"] * ds, 1) / np.sum(-a * (
        ts["pxy_kinetic"] + ts["pxy_collisional_accepted"]) * ds, 1))
    return heat / dlnT - 1, collisional_share, r


HEATING = [
    (dict(masses=[1.0], phi=0.2, alpha=1.0), 0.1),
    (dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8), 0.1),
]


@pytest.mark.parametrize("kw,shear", HEATING)
def test_sheared_heating_is_the_work_of_the_measured_pressure_tensor(kw, shear):
    """Streaming, the shift a sigma_ij sigma_y of g (21), the literal transfer (70) and a*: the
    measured heating equals the viscous work to 0.1 % (measured: |mean| < 0.05 %, spread 0.03 % per
    replica; the remainder is the time discretization within bins, O(h^2)).  The collisional part
    carries ~50 % of the work, so 1 % wrong in (70)'s xy component moves the balance by 0.5 %,
    1 % wrong in the streaming shear by ~0.5 %."""
    d, share, r = _heating_balance(kw, particles=4000, replicas=4, duration=20.0, shear=shear)
    se = d.std(ddof=1) / np.sqrt(d.size)
    print(f"energy balance {kw}: {d.mean():+.2e} +- {se:.1e} (collisional share {share:.2f})")
    assert share > 0.4  # the check sees the collisional transfer
    assert abs(d.mean()) <= K * se + 1e-3, d


def _collision_rate(kw, particles, replicas, duration):
    """Accepted collisions per step at equilibrium against the Enskog rate (exact for a Maxwellian).

    Per particle of species i, the (i, j) collisions happen at omega_ij = pi sigma_ij^2 chi_ij n_j <|g|>,
    <|g|> = sqrt(8 (T/m_i + T/m_j) / pi) (a Gaussian relative velocity); per step (dt = h/nu) the run has
    (1/2) sum_ij N_i omega_ij h / nu collisions.  chi_ij from the independent (51).
    """
    mix = granvisc.Mixture(alpha=1.0, **kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=1.0,
             measure=("gamma",))
    s = mix.s
    counts = np.asarray(r.params["counts"], float)
    x = counts / counts.sum()
    m = mix.masses.reshape(-1)
    d = mix.diameters.reshape(-1)
    sig = 0.5 * (d[:, None] + d[None, :])
    phi = float(mix.phi)
    n = phi / (np.pi / 6 * np.sum(x * d**3))
    chi = chi_51(phi, x, d)
    g = np.sqrt(8 * (1 / m[:, None] + 1 / m[None, :]) / np.pi)
    omega = np.pi * sig**2 * chi * (n * x)[None, :] * g  # (s, s), T = 1
    nu = n * _nu_reduced(mix)
    want = 0.5 * np.sum(counts[:, None] * omega) * r.params["h"] / nu
    per = r.replica_values["collisions"]
    # standard error: the larger of the replicas' spread and the binomial bound (each candidate is a
    # Bernoulli trial, so the variance of a step's count is at most its mean); the spread of a few
    # replicas alone can be several times too small by chance
    width = r.series["s"][1] - r.series["s"][0]
    steps = np.sum(r.series["s"] - width >= 1.0 - 1e-9) * width / r.params["h"]  # steps in the window
    se = max(per.std(ddof=1) / np.sqrt(per.size), np.sqrt(per.mean() / (steps * per.size)))
    return per.mean(), se, want, s


@pytest.mark.parametrize("kw", EQUILIBRIUM)
def test_equilibrium_collision_frequency_is_enskog(kw):
    """Acceptance Theta(g.sigma) omega/omega_max with omega = 4 pi sigma_ij^2 n_j chi_ij |g.sigma|:
    the number of collisions per step within K stderr (~0.4 % here; asserted below 0.5 % so that a 1 %
    error in the rate or the acceptance fails) plus 1/N for the finite-N anticorrelation of the
    velocities (zero total momentum raises <|g|^2> by a factor N/(N-1))."""
    particles = 4000
    got, se, want, s = _collision_rate(kw, particles=particles, replicas=8, duration=20.0)
    print(f"collisions per step {kw}: {got:.5g} +- {se:.2g}, Enskog {want:.5g}")
    assert K * se < 0.005 * want
    assert abs(got - want) <= K * se + want / particles


def _energy_loss(alpha, phi, particles, replicas, duration):
    mix = granvisc.Mixture(masses=[1.0], phi=phi, alpha=alpha)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=2.0,
             measure=("zeta", "gamma", "c", "literal"))
    rv = r.replica_values
    h = r.params["h"]
    # energy lost per accepted collision over T: zeta* = lost / ((3/2) N T h / nu) per unit nu-time
    per_coll = 1.5 * rv["zeta_accepted"] * particles * h / rv["collisions"]
    c = rv["c"][:, 0]
    return per_coll, c, rv


@pytest.mark.parametrize("alpha", [0.9, 0.7])
def test_energy_loss_per_collision_is_1_minus_alpha_squared(alpha):
    """Dissipation per collision (1 - alpha^2)(m/4)(g.sigma)^2, averaged over the collisions of the
    driven homogeneous state: (1 - alpha^2) T (1 + c/8), c the measured cumulant (the 1 + c/8 is the
    first Sonine correction of <(g.sigma)^3>/<g.sigma>, computed by tests/_cubature.py's rules: +3/32
    and -1/32).  Tolerance: K stderr (~0.2 %) plus 30 % of the c/8 correction for the higher Sonine
    terms (0.1 % at alpha = 0.9, 0.3 % at 0.7).  The Rao-Blackwellised dissipation (what zeta* reports)
    must equal the literal one over accepted collisions (same expectation) within K stderr."""
    per_coll, c, rv = _energy_loss(alpha, 0.2, particles=4000, replicas=8, duration=60.0)
    want = (1 - alpha**2) * (1 + c / 8)
    d = per_coll / want - 1
    se = d.std(ddof=1) / np.sqrt(d.size)
    print(f"energy loss per collision alpha={alpha}: {d.mean():+.2e} +- {se:.1e}")
    assert K * se < 0.005
    assert abs(d.mean()) <= K * se + 0.3 * abs(c.mean()) / 8
    q = rv["zeta"] / rv["zeta_accepted"] - 1
    assert abs(q.mean()) <= K * q.std(ddof=1) / np.sqrt(q.size), q


def test_plateau_estimator_is_the_window_mean_of_minus_pxy_over_a_star():
    """(64): The estimator stage: eta* (and its parts) reported by a run equal the mean over replicas of the
    time average over the window of -P*_xy/a*, recomputed here from the raw per-bin series
    (kinetic and collisional P*_xy, a*), bins starting after the burn-in.  Rounding only: 1e-12."""
    mix = granvisc.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8)
    burn = 2.02  # not on a bin edge (bins of 0.03 here), and past the middle of its bin: the bin that
    # straddles it must be left out, whichever way a window rule rounds
    r = _sim(mix, particles=1000, replicas=3, shear=0.1, duration=12.0, burn_in=burn)
    ts = r.series
    width = ts["s"][1] - ts["s"][0]
    win = ts["s"] - width >= burn - 1e-9
    a = ts["a_star"][:, win]
    for key, p in (("eta", ts["pxy_kinetic"] + ts["pxy_collisional"]), ("eta_kinetic", ts["pxy_kinetic"]),
                   ("eta_collisional", ts["pxy_collisional"])):
        per = np.mean(-p[:, win] / a, axis=1)
        assert getattr(r, key) == pytest.approx(per.mean(), rel=1e-12), key
        assert getattr(r, key + "_stderr") == pytest.approx(per.std(ddof=1) / np.sqrt(per.size), rel=1e-9), key


def _wls_line(x, y, se):
    """Weighted least squares y = e0 + k x (weights 1/se^2), written out: the normal equations."""
    w = 1 / np.asarray(se) ** 2
    S, Sx, Sxx = w.sum(), (w * x).sum(), (w * x * x).sum()
    Sy, Sxy = (w * y).sum(), (w * x * y).sum()
    det = S * Sxx - Sx**2
    return (Sxx * Sy - Sx * Sxy) / det, np.sqrt(Sxx / det), (S * Sxy - Sx * Sy) / det


def test_extrapolate_fit_recovers_a_known_intercept():
    """fit_a2 on synthetic per-replica data lying on eta = eta0 + k a*^2 (eta0 = 1.5, k = -0.7):
    exact data give eta0 and k to rounding; noisy data (seeded) give eta0 within 4 of the fit's own
    standard errors of the truth, and the same numbers as an independent weighted fit."""
    eta0, k = 1.5, -0.7
    groups = np.repeat([0.05, 0.1, 0.2], 4)
    a2 = groups**2 * np.tile([0.9, 1.0, 1.05, 1.1], 3)  # a* varies a little within a shear group
    exact = eta0 + k * a2
    # the fit uses group means of a2 and eta, which lie on the line too
    e0, e0_se, kk, kk_se = esmc_estimate.fit_a2(a2, exact + np.tile([1e-3, -1e-3, 2e-3, -2e-3], 3), groups)
    assert e0 == pytest.approx(eta0, abs=1e-12) and kk == pytest.approx(k, abs=1e-9)
    rng = np.random.default_rng(5)
    noisy = exact + rng.normal(0, 0.01, exact.size)
    e0, e0_se, kk, kk_se = esmc_estimate.fit_a2(a2, noisy, groups)
    assert abs(e0 - eta0) < 4 * e0_se and abs(kk - k) < 4 * kk_se
    xs = np.array([a2[groups == g].mean() for g in np.unique(groups)])
    ys = np.array([noisy[groups == g].mean() for g in np.unique(groups)])
    ses = np.array([noisy[groups == g].std(ddof=1) / 2 for g in np.unique(groups)])
    w0, w0_se, wk = _wls_line(xs, ys, ses)
    assert (e0, e0_se, kk) == pytest.approx((w0, w0_se, wk), rel=1e-10)


def test_extrapolate_estimator_reports_the_intercept_of_its_replicas():
    """(64): A run with estimator='extrapolate' reports the intercept eta0 of the weighted line through its
    own per-shear-group (mean a*^2, mean eta*), not eta0 + k or a plateau value (rounding: 1e-10)."""
    mix = granvisc.Mixture(masses=[1.0], phi=0.1, alpha=0.9)
    r = _sim(mix, particles=1000, replicas=6, shear=[0.05, 0.15], duration=12.0, burn_in=2.0, estimator="extrapolate")
    rv = r.replica_values
    g = np.asarray(rv["shear"])
    for key in ("eta", "eta_kinetic", "eta_collisional"):
        xs = np.array([rv["a_star2"][g == u].mean() for u in np.unique(g)])
        ys = np.array([rv[key][g == u].mean() for u in np.unique(g)])
        ses = np.array([rv[key][g == u].std(ddof=1) / np.sqrt((g == u).sum()) for u in np.unique(g)])
        w0, w0_se, wk = _wls_line(xs, ys, ses)
        assert getattr(r, key) == pytest.approx(w0, rel=1e-10), key
        assert getattr(r, key + "_stderr") == pytest.approx(w0_se, rel=1e-8), key
        assert abs(w0 - (w0 + wk * xs.mean())) > 1e-6 * abs(w0)  # eta0 and eta0 + k a*^2 are distinguishable


def _binary_cumulant_signs(particles, replicas, duration):
    kw = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.7)
    mix = granvisc.Mixture(**kw)
    r = _sim(mix, particles=particles, replicas=replicas, shear=0.0, duration=duration, burn_in=2.0,
             measure=("gamma", "c"))
    th = granvisc.homogeneous_state(mix)
    for i in range(2):
        ci, se, want = float(r.c[i]), float(r.c_stderr[i]), float(th.c[i])
        print(f"c_{i + 1}: simulated {ci:+.4f} +- {se:.4f}, first Sonine {want:+.4f}")
        # the sign of each cumulant is resolved (|c| > K stderr) and is the theory's
        assert abs(ci) > K * se and np.sign(ci) == np.sign(want), (i, ci, se, want)
        # and the size: the first Sonine c_i of a mixture differs from the simulated one by much more
        # than for one species (measured: here c_2 -0.023 +- 0.0007 against -0.0141, +63 %; at Fig. 5's
        # point alpha = 0.8, c_1 +0.0034 +- 0.0013 against +0.0071 and c_2 -0.039 against -0.031).
        # 75 % of |c_i| + K stderr; a 1 % error in <V^4> (c moves by 0.02) still fails it.
        assert abs(ci - want) <= K * se + 0.75 * abs(want), (i, ci, se, want)


def test_binary_cumulants_have_the_theory_signs():
    """Fig. 5's mixture at alpha = 0.7: c_1 = +0.049, c_2 = -0.014 (first Sonine); both signs resolved."""
    _binary_cumulant_signs(particles=10000, replicas=8, duration=30.0)


def test_rao_blackwellised_transfer_xy_equals_the_literal_one_in_a_dense_sheared_run():
    """The xy component of the Rao-Blackwellised transfer (what eta_c* uses) against the literal (70), fast.

    Same expectation (the acceptance averaged out, :mod:`esmc.collide`).  Dense (phi = 0.4) and
    strongly sheared (a*(0) = 0.5, 0.22 at the end), where P^c_xy is large beside its noise: 8 x 2000
    particles over 10 collision times (6e5 collisions, ~3 s) resolve the ratio to 0.46 % (one standard
    error, measured; K stderr, asserted < 2.5 %), so an error of 5 % in the xy component alone (the
    audit's mutant) is ~10 standard errors off.  The slow twin below resolves 1-2 % at phi = 0.2.
    """
    mix = granvisc.Mixture(masses=[1.0], phi=0.4, alpha=0.9)
    r = _sim(mix, particles=2000, replicas=8, shear=0.5, duration=10.0, burn_in=1.0, seed=5,
             measure=["eta", "literal"])
    ts = r.series
    ds = np.diff(np.concatenate([[0.0], ts["s"]]))
    q = np.sum(ts["pxy_collisional"] * ds, 1) / np.sum(ts["pxy_collisional_accepted"] * ds, 1) - 1
    se = q.std(ddof=1) / np.sqrt(q.size)
    assert K * se < 0.025
    assert abs(q.mean()) <= K * se, q


def _exact_line_replicas(eta0, k, rates, per_group=4):
    """Per-replica (a*^2, eta, group) on eta = eta0 + k a*^2, with a zero-mean spread within each group."""
    a2, eta, groups = [], [], []
    spread = np.array([1.0, -1.0, 2.0, -2.0])[:per_group] * 0.01
    jitter = np.array([0.0, 0.02, -0.01, -0.01])[:per_group]  # a* varies between the replicas of a rate
    for g, rate in enumerate(rates):
        x = (rate * (1.0 + jitter)) ** 2
        a2.extend(x)
        eta.extend(eta0 + k * x + spread * (1 + g))
        groups.extend([g] * per_group)
    return np.array(a2), np.array(eta), np.array(groups)


def test_extrapolate_fit_recovers_an_exact_line_in_a_star_squared():
    """eta*(a*) = eta0 + k a*^2: group means on the line give eta0 and k exactly (whatever the weights).

    Tolerance 1e-12 relative: the rounding of sums of a dozen O(1) numbers and a 2 x 2 inverse.
    """
    a2, eta, groups = _exact_line_replicas(2.5, -4.0, rates=(0.05, 0.1, 0.2))
    eta0, eta0_se, k, k_se = esmc_estimate.fit_a2(a2, eta, groups)
    assert eta0 == pytest.approx(2.5, rel=1e-12)
    assert k == pytest.approx(-4.0, rel=1e-12)
    assert eta0_se > 0 and k_se > 0


def test_extrapolate_fit_is_least_squares_with_inverse_variance_weights_of_the_group_means():
    """Against numpy.polyfit of the group means with weights 1/se (polyfit squares them: 1/se^2).

    Groups of different sizes and spreads (so that the weights matter); se is the standard error of
    each group's mean (ddof = 1), computed here.  Tolerance 1e-9 relative: two solvers of the same
    2 x 2 normal equations (lstsq and an inverse), condition number ~1e4 here.
    """
    rnd = np.random.default_rng(7)
    a2, eta, groups = [], [], []
    for g, (rate, n, sd) in enumerate(((0.05, 3, 0.02), (0.1, 5, 0.05), (0.15, 4, 0.01), (0.2, 6, 0.08))):
        x = (rate * (1 + 0.02 * rnd.standard_normal(n))) ** 2
        a2.extend(x)
        eta.extend(1.7 - 3.0 * x + sd * rnd.standard_normal(n))
        groups.extend([g] * n)
    a2, eta, groups = np.array(a2), np.array(eta), np.array(groups)
    xs, ys, ses = [], [], []
    for g in np.unique(groups):
        sel = groups == g
        xs.append(a2[sel].mean())
        ys.append(eta[sel].mean())
        ses.append(eta[sel].std(ddof=1) / np.sqrt(sel.sum()))
    (k_want, eta0_want), cov = np.polyfit(xs, ys, 1, w=1.0 / np.array(ses), cov="unscaled")
    eta0, eta0_se, k, k_se = esmc_estimate.fit_a2(a2, eta, groups)
    assert eta0 == pytest.approx(eta0_want, rel=1e-9)
    assert k == pytest.approx(k_want, rel=1e-9)
    assert eta0_se == pytest.approx(np.sqrt(cov[1, 1]), rel=1e-9)
    assert k_se == pytest.approx(np.sqrt(cov[0, 0]), rel=1e-9)


# ---------------------------------------------------------------- slow stage checks
@pytest.mark.slow
@pytest.mark.parametrize("kw,shear", HEATING)
def test_rao_blackwellised_transfer_xy_equals_the_literal_one_slow(kw, shear):
    """The xy component of the Rao-Blackwellised transfer (what eta_c* uses) against the literal (70)
    (whose work closes the energy balance exactly, above): same expectation.  The literal sum over
    accepted collisions is noisy (~2.5 % per replica here), so with 32 x 4000 particles over 100
    collision times the comparison resolves 1-2 % (K stderr, asserted < 2 %): it kills an error of
    the audit's size (5 %) in the xy component alone; an error shared by all components is what the
    pressure (36) check resolves to 0.3 %."""
    d, share, r = _heating_balance(kw, particles=4000, replicas=32, duration=100.0, shear=shear)
    assert abs(d.mean()) <= K * d.std(ddof=1) / np.sqrt(d.size) + 1e-3
    ts = r.series
    ds = np.diff(np.concatenate([[0.0], ts["s"]]))
    q = np.sum(ts["pxy_collisional"] * ds, 1) / np.sum(ts["pxy_collisional_accepted"] * ds, 1) - 1
    se = q.std(ddof=1) / np.sqrt(q.size)
    print(f"RB / literal P^c_xy - 1 = {q.mean():+.2e} +- {se:.1e}")
    assert K * se < 0.02
    assert abs(q.mean()) <= K * se, q


@pytest.mark.slow
@pytest.mark.parametrize("kw", EQUILIBRIUM + [dict(masses=[1.0], phi=0.45)])
def test_equilibrium_collision_frequency_is_enskog_slow(kw):
    got, se, want, s = _collision_rate(kw, particles=10000, replicas=8, duration=40.0)
    assert K * se < 0.0025 * want  # 0.25 %: binomial noise of ~2e6 collisions per species pair
    assert abs(got - want) <= K * se + want / 10000


@pytest.mark.slow
def test_binary_cumulants_have_the_theory_signs_slow():
    _binary_cumulant_signs(particles=20000, replicas=16, duration=60.0)
