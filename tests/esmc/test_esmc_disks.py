"""ESMC of hard disks (d = 2): collision rule, collision rate, equilibrium pressure, energy balance,
driven homogeneous state and the dilute elastic viscosity.

Every expected value is derived here, independently of esmc and of granvisc's kernels:

* the conservation laws of one collision (momentum; energy for alpha = 1; for alpha < 1 the
  loss :math:`(1-\\alpha^2)\\mu_{ij}m_j(g\\cdot\\hat\\sigma)^2/2` read off the velocity change itself);
* the Enskog collision frequency of disks, :math:`\\omega_{ij} = n_j\\chi_{ij}\\sigma_{ij}
  \\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot g)\\,\\hat\\sigma\\cdot g = 2n_j\\chi_{ij}\\sigma_{ij}g`,
  averaged over a Maxwellian relative velocity (a Rayleigh speed,
  :math:`\\langle g\\rangle = \\sqrt{\\pi T(1/m_i+1/m_j)/2}`);
* the equilibrium pressure from the virial (collisional-transfer) integral, derived in
  :func:`pressure_2d`;
* the contact values by a transcription of Jenkins & Mancini (:func:`chi_jm`), not granvisc.contact;
* the dilute one-species cooling rate and cumulant in d dimensions (van Noije & Ernst), written
  out in :func:`one_species_2d`;
* the dilute elastic viscosity of disks: the first Sonine value is :math:`\\eta^* = 1` exactly in
  the reduced units :math:`\\nu = \\sqrt\\pi n\\sigma v_0`, :math:`v_0 = 2\\sqrt{T/m}` (Chapman-Enskog
  :math:`\\eta_1 = (1/2\\sigma)\\sqrt{mT/\\pi}`, so :math:`\\nu\\eta_1/nT = 1`), and the converged
  Chapman-Enskog value is 1.0219 times that (Gass, J. Chem. Phys. 54, 1898 (1971)).

Reduced units as for spheres, with :math:`\\sigma^2 \\to \\sigma^{d-1}` in (61); :math:`T = \\sum mV^2/(dN)`.

Every tolerance is ``K * stderr + delta`` as in tests/esmc/test_esmc_validation.py: K = 4 standard
errors over independent replicas, plus ``delta``, the known size of what the comparison leaves out,
with its reason next to it.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import granvisc
import esmc
from esmc.collide import collide
from esmc.layout import A_NCOLL, MEAS_ALL, NACC, PR_MUJI, PR_RATE
from esmc.state import EsmcWarning, build_system, new_state

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

K = 4.0  # standard errors


# ----------------------------------------------------------- closed forms
def disks(**kw):
    """A hard-disk mixture (``granvisc.Mixture(..., dimension=2)``)."""
    return granvisc.Mixture(dimension=2, **kw)


def chi_jm(phi, x, d):
    """Jenkins & Mancini, J. Appl. Mech. 54, 27 (1987), transcribed here (not granvisc.contact):

    chi_ij = 1/(1-phi) + (9/16) phi/(1-phi)^2 sigma_i sigma_j M_1/(sigma_ij M_2),  M_n = sum_k x_k sigma_k^n,

    phi the area fraction, sigma_ij = (sigma_i + sigma_j)/2.  One species: Henderson's (1 - 7 phi/16)/(1-phi)^2.
    """
    x = np.asarray(x, float)
    d = np.asarray(d, float)
    m1, m2 = np.sum(x * d), np.sum(x * d**2)
    sij = 0.5 * (d[:, None] + d[None, :])
    return 1.0 / (1.0 - phi) + 9.0 / 16.0 * phi / (1.0 - phi) ** 2 * np.outer(d, d) * m1 / (sij * m2)


def number_density_2d(phi, x, d):
    """n = phi / ((pi/4) sum_k x_k sigma_k^2) (the area fraction of disks)."""
    return phi / (np.pi / 4.0 * np.sum(np.asarray(x) * np.asarray(d) ** 2))


def pressure_2d(phi, x, d, chi):
    """Equilibrium pressure of an elastic disk mixture, p/(nT) = 1 + (pi/2) n sum_ij x_i x_j sigma_ij^2 chi_ij.

    Derivation (the virial, i.e. the collisional transfer (70) averaged over the equilibrium state).
    Per unit area, pairs (i, j) with the direction sigma-hat in d sigma-hat collide at the rate
    n_i n_j chi_ij sigma_ij Theta(g.s) (g.s) d sigma-hat, and each moves the momentum
    Delta p = 2 m_ij (g.s) s (alpha = 1, m_ij the reduced mass) across the distance sigma_ij s.
    Summing over ordered pairs (i, j) counts each collision twice, so

        tr P^c = (1/2) sum_ij n_i n_j chi_ij sigma_ij^2 2 m_ij < int ds Theta(g.s) (g.s)^2 >,

    with int ds Theta(g.s)(g.s)^2 = g^2 int_{-pi/2}^{pi/2} cos^2 t dt = (pi/2) g^2 and, for
    Maxwellians at one temperature, <g^2> = 2 T / m_ij (two components).  So
    tr P^c = pi T sum_ij n_i n_j chi_ij sigma_ij^2 and p^c = tr P^c / 2.  One species:
    (pi/2) n sigma^2 chi = 2 phi chi (3-d: the same steps give (2 pi/3) n sum x x sigma^3 chi, i.e. (36)).
    """
    x = np.asarray(x, float)
    d = np.asarray(d, float)
    sij = 0.5 * (d[:, None] + d[None, :])
    n = number_density_2d(phi, x, d)
    return 1.0 + np.pi / 2.0 * n * float(np.sum(np.outer(x, x) * sij**2 * chi))


def one_species_2d(alpha, phi):
    """One species of disks in the driven (Gaussian thermostat) homogeneous state, first Sonine order.

    a_2: van Noije & Ernst, Granular Matter 1, 57 (1998), for d dimensions,
    a_2 = 16(1-alpha)(1-2 alpha^2)/(9 + 24 d - alpha(41 - 8 d) + 30(1 - alpha) alpha^2) (d = 3 is (56) with
    c = 2 a_2); the Gaussian thermostat leaves the scaled distribution of the free cooling state, so the
    same a_2.  The cooling rate zeta = (2 pi^((d-1)/2)/(d Gamma(d/2))) (1-alpha^2) n chi sigma^(d-1)
    sqrt(T/m) (1 + 3 a_2/16); with nu = sqrt(pi) n sigma^(d-1) 2 sqrt(T/m):
    zeta* = pi^((d-2)/2)/(d Gamma(d/2)) (1-alpha^2) chi (1 + 3 a_2/16)  (d = 3: (2/3), (55); d = 2: 1/2).
    Pressure: the transfer of (36) carries (1+alpha)/2 of the elastic one, p* = 1 + (1+alpha) phi chi.
    """
    d = 2
    chi = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
    a2 = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * (1 - alpha) * alpha**2)
    zeta = math.pi ** ((d - 2) / 2) / (d * math.gamma(d / 2)) * (1 - alpha**2) * chi * (1 + 3 * a2 / 16)
    return dict(c=2 * a2, zeta=zeta, pressure=1 + (1 + alpha) * phi * chi, chi=chi)


#: First Sonine eta* of dilute elastic disks in the reduced units (contract: (d+2)Gamma(d/2)/(4 pi^((d-2)/2)) = 1).
ETA_FIRST_SONINE = 1.0
#: The converged Chapman-Enskog viscosity of hard disks over the first Sonine one (Gass 1971: 1.0219).
GASS_FACTOR = 1.0219


def _sim(mix, **kw):
    kw.setdefault("seed", 2026)
    kw.setdefault("theory", False)
    return esmc.simulate(mix, **kw)


def _close(sim, se, want, delta, what):
    tol = K * se + delta
    line = f"{what}: simulated {sim:.5g} +- {se:.2g}, expected {want:.5g}, tolerance {tol:.3g}"
    print(line)
    assert abs(sim - want) <= tol, line


# ------------------------------------------------------- one collision
def _peculiar(U, lam, gam):
    return lam * np.stack([U[:, 0] - gam * U[:, 1], U[:, 1], U[:, 2]], axis=1)


@pytest.mark.parametrize("alpha,shear", [(1.0, 0.0), (0.7, 0.0), (0.7, 0.5)])
def test_one_collision_conserves_momentum_and_energy_in_the_plane(alpha, shear):
    """The collision stage called directly, a few candidates at a time, on a binary disk mixture with
    the map S(lambda, gamma) away from the identity.  After every call that accepted exactly one
    collision: two particles changed, both along one direction of the plane (z stays 0); the total
    momentum is unchanged; for alpha = 1 and no shear the energy is unchanged; for alpha < 1 it falls by
    (1 - alpha^2) m_ij (g.s)^2 (as sum m V^2), g.s read off the change of V_k = mu_ji (1 + alpha) g.s.
    Tolerances: 1e-13 relative to the momentum and energy scales, ~500 roundings of 1e-16 (exact
    arithmetic gives 0; a wrong factor anywhere gives O(1))."""
    mix = disks(mass_ratio=3.0, size_ratio=1.5, x1=0.4, phi=0.2, alpha=alpha)
    system = build_system(mix, 200)
    state = new_state(system, 1, 17, 1)
    U, sums, carry, wmax, rng = state.U[0], state.sums[0], state.carry[0], state.wmax[0], state.rng[0]
    assert np.all(U[:, 2] == 0.0)
    m = np.repeat(system.masses, system.counts)
    species = np.repeat(np.arange(system.s), system.counts)
    lam, gam = 1.2, 0.3
    sqrt_t = math.sqrt(system.T0)
    acc = np.zeros(NACC)
    # ~2 draws per call (an acceptance of ~8 %): most calls accept none, some one
    draws_per_dt = float(np.sum(0.25 * system.counts[:, None] * system.pair[:, :, PR_RATE] * wmax * sqrt_t))
    dt = 2.0 / draws_per_dt
    single = 0
    for _ in range(4000):
        before = U.copy()
        n0 = acc[A_NCOLL]
        collide(U, system.off, system.pair, lam, gam, shear, dt, sqrt_t, carry, wmax, sums, rng, acc, MEAS_ALL, 2)
        if acc[A_NCOLL] - n0 != 1:
            continue
        single += 1
        V0, V1 = _peculiar(before, lam, gam), _peculiar(U, lam, gam)
        changed = np.flatnonzero(np.any(V1 != V0, axis=1))
        assert changed.size == 2 and np.all(U[:, 2] == 0.0)
        k, l = changed
        dk, dl = V1[k] - V0[k], V1[l] - V0[l]
        p_scale = math.sqrt(np.sum(m[:, None] * V0**2) * np.sum(m))
        assert np.all(np.abs(m[k] * dk + m[l] * dl) <= 1e-13 * p_scale)
        assert abs(dk[0] * dl[1] - dk[1] * dl[0]) <= 1e-13 * np.sum(dk**2) ** 0.5 * np.sum(dl**2) ** 0.5
        e0, e1 = np.sum(m[:, None] * V0**2), np.sum(m[:, None] * V1**2)
        if shear == 0.0:
            i, j = species[k], species[l]
            gs = np.sqrt(np.sum(dk**2)) / (system.pair[i, j, PR_MUJI] * (1.0 + alpha))
            mij = m[k] * m[l] / (m[k] + m[l])
            assert abs((e0 - e1) - (1.0 - alpha**2) * mij * gs**2) <= 1e-13 * e0
    assert single >= 200, single


# ------------------------------------------------------- collision rate
RATE_MIXTURES = [
    dict(masses=[1.0], phi=0.3),
    dict(mass_ratio=8.0, size_ratio=2.0, x1=0.25, phi=0.2),
    dict(masses=[1.0, 2.0, 5.0], diameters=[1.0, 1.3, 0.7], fractions=[0.5, 0.3, 0.2], phi=0.15),
]


@pytest.mark.parametrize("kw", RATE_MIXTURES)
def test_equilibrium_collision_frequency_is_the_enskog_rate_of_disks(kw):
    """Collisions per particle per 1/nu at equilibrium against sum_i x_i sum_j 2 sigma_ij n_j chi_ij <g>_ij / nu,
    <g>_ij = sqrt(pi T (1/m_i + 1/m_j)/2), nu = sqrt(pi) n sigma_ab v0 (the contract's (61) for d = 2),
    n and chi_ij from the area fraction and Jenkins-Mancini (this file).  A 3-d rate (pi sigma^2 ...)
    or a double counting of unlike pairs is off by tens of percent; the statistical error is the
    Poisson error of ~3e5 collisions, 0.2 %, so 1 % is 5 standard errors."""
    mix = disks(alpha=1.0, **kw)
    # 40/nu: disks collide about once per 1/nu (spheres twice), so ~20 collisions per particle in the window
    r = _sim(mix, particles=4000, replicas=2, shear=0.0, duration=40.0, burn_in=0.5, measure=("gamma",))
    counts = np.asarray(r.params["counts"], float)
    x = counts / counts.sum()
    m = mix.masses.reshape(-1)
    d = mix.diameters.reshape(-1)
    phi = float(mix.phi)
    n = number_density_2d(phi, x, d)
    sij = 0.5 * (d[:, None] + d[None, :])
    chi = chi_jm(phi, x, d)
    T = 1.0
    g = np.sqrt(np.pi * T * (1.0 / m[:, None] + 1.0 / m[None, :]) / 2.0)
    omega = np.sum(2.0 * sij * (n * x)[None, :] * chi * g, axis=1)
    a, b = mix.reference if mix.s > 1 else (0, 0)
    nu = np.sqrt(np.pi) * n * sij[a, b] * np.sqrt(2.0 * T * (m[a] + m[b]) / (m[a] * m[b]))
    want = float(np.sum(x * omega) / nu)
    got = r.collisions_per_particle / r.params["duration"]
    print(f"collisions per particle per 1/nu {kw}: {got:.5g}, Enskog (disks) {want:.5g}")
    assert abs(got / want - 1.0) < 0.01


# ------------------------------------------------------------ equilibrium
EQUILIBRIUM = [
    dict(masses=[1.0], phi=0.1),
    dict(masses=[1.0], phi=0.35),
    dict(mass_ratio=4.0, size_ratio=2.0, x1=0.3, phi=0.25),
    dict(masses=[1.0, 3.0, 0.5], diameters=[1.0, 1.5, 0.8], fractions=[0.4, 0.35, 0.25], phi=0.2),
]


@pytest.mark.parametrize("kw", EQUILIBRIUM)
def test_equilibrium_pressure_is_the_2d_virial(kw):
    """p* of elastic disks at a = 0 against :func:`pressure_2d` (for one species 1 + 2 phi chi).

    The collisional pressure is exact for any isotropic distribution (its integrand is quadratic in the
    velocities), so delta covers only the finite-N effect: zero total momentum makes the pairs
    anticorrelated, <|V_k - V_l|^2> = 2<V^2> N/(N-1), a relative 1/N (bounded by 2/N) of p^c.  The
    statistics resolve 0.5 % of the collisional part (a 2 % error in (70) or in the rate fails by
    > 4 standard errors).  The kinetic part is 1 by the definition T = sum m V^2/(2N), and P_zz = 0
    exactly (planar velocities)."""
    mix = disks(alpha=1.0, **kw)
    particles = 4000
    r = _sim(mix, particles=particles, replicas=8, shear=0.0, duration=40.0, burn_in=1.0)
    x, d = mix.fractions.reshape(-1), mix.diameters.reshape(-1)
    phi = float(mix.phi)
    want = pressure_2d(phi, x, d, chi_jm(phi, x, d))
    if mix.s == 1:
        assert abs(want - (1.0 + 2.0 * phi * chi_jm(phi, x, d)[0, 0])) < 1e-12
    assert K * r.pressure_stderr <= 0.005 * (want - 1.0), (r.pressure_stderr, want)
    delta = 2.0 * (want - 1.0) / particles
    _close(r.pressure, r.pressure_stderr, want, delta, f"p* disks {kw}")
    assert abs(r.pressure_kinetic - 1.0) < 1e-12
    assert np.all(r.series["pressure_tensor_kinetic"][..., 2] == 0.0)
    assert np.all(r.series["pressure_tensor_collisional"][..., 2] == 0.0)
    # isotropy of the collision directions: the trace does not see their distribution on the circle (the
    # velocities are isotropic), the diagonal elements do: P^c_xx = P^c_yy and P^c_xy = 0 (a density of
    # directions 1 + eps cos 2t would give P^c_xx - P^c_yy = eps p^c); per-replica window means, K stderr
    ts = r.series
    window = ts["s"] - (ts["s"][1] - ts["s"][0]) >= 1.0 - 1e-9
    pc = ts["pressure_tensor_collisional"][:, window].mean(axis=1)
    for what, v in (("P^c_xx - P^c_yy", pc[:, 0] - pc[:, 1]), ("P^c_xy", pc[:, 3])):
        _close(v.mean(), v.std(ddof=1) / np.sqrt(v.size), 0.0, 0.0, f"{what} disks {kw}")
    lit = r.replica_values["pressure_collisional_accepted"] + 1.0
    _close(lit.mean(), lit.std(ddof=1) / np.sqrt(lit.size), want, delta, f"p* disks from literal (70) {kw}")
    # elastic equilibrium is Maxwellian: c_i = 0 with the 2-d normalisation <V^4> = 8 (T_i/m_i)^2 (the 3-d
    # 15 would give 2(8/15 - 1) = -0.93); delta 4/N_i, the size of the finite-N bias of a per-step ratio,
    # which bounds the O(1/N_i) that the ratio of averages leaves
    for i in range(mix.s):
        n_i = r.params["counts"][i]
        _close(float(r.c[i]), float(r.c_stderr[i]), 0.0, 4.0 / n_i, f"c_{i + 1} disks {kw}")


# ------------------------------------------------------- energy balance
def test_sheared_heating_of_disks_is_the_work_of_the_measured_pressure_tensor():
    """Streaming, the shift a sigma_ij s_y of g, the literal transfer (70) and T in two dimensions:
    d ln T/ds = -(2/d) a* P*_xy + (1/d) a*^2 h P^k*_yy with d = 2 (the work of the pressure tensor on
    the energy (d/2) n T, plus the O(dt) part of the streaming step), integrated over the run.  Measured:
    |mean| ~ 1e-4; tolerance K stderr + 1e-3 as for spheres (bin discretisation, O(h^2)).  A 3-d
    temperature (d = 3 in T) or a missing shift moves the balance by tens of percent."""
    mix = disks(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.25, alpha=0.8)
    # burn_in 2.5: beyond the velocity relaxation time (nu tau ~ 2 for disks), which the planner asks for
    r = _sim(mix, particles=4000, replicas=4, shear=0.1, duration=20.0, burn_in=2.5,
             measure=("eta", "pressure", "literal", "gamma"))
    ts = r.series
    h = r.params["h"]
    ds = np.diff(np.concatenate([[0.0], ts["s"]]))
    a = ts["a_star"]
    rate = -a * (ts["pxy_kinetic"] + ts["pxy_collisional_accepted"]) + 0.5 * a**2 * h * ts["pressure_tensor_kinetic"][..., 1]
    heat = np.sum(0.5 * (rate[:, 1:] + rate[:, :-1]) * 0.5 * (ds[1:] + ds[:-1]), axis=1)
    dlnT = ts["ln_T"][:, -1] - ts["ln_T"][:, 0]
    share = np.mean(np.sum(-a * ts["pxy_collisional_accepted"] * ds, 1)
                    / np.sum(-a * (ts["pxy_kinetic"] + ts["pxy_collisional_accepted"]) * ds, 1))
    dev = heat / dlnT - 1.0
    se = dev.std(ddof=1) / np.sqrt(dev.size)
    print(f"energy balance (disks): {dev.mean():+.2e} +- {se:.1e} (collisional share {share:.2f})")
    assert share > 0.2  # the check sees the collisional transfer
    assert abs(dev.mean()) <= K * se + 1e-3, dev


# ------------------------------------------- driven homogeneous state
def test_driven_homogeneous_state_of_one_species_of_disks():
    """c = 2 a_2 (van Noije-Ernst in d = 2), zeta* and p* of :func:`one_species_2d`.  This checks the 2-d
    normalisations: T = sum mV^2/(2N), zeta = (energy lost)/(N T dt) and the Maxwellian <V^4> = 8 (T/m)^2
    in c.  delta: for c, 25 % of |c| + 0.002 (the first Sonine a_2 neglects the higher Sonine terms,
    10-20 % of a_2 at these alpha, as for spheres: Brey, Ruiz-Montero & Cubero, PRE 54, 3664 (1996));
    for zeta, the c error enters as 3/32 * 0.25 |c| < 0.2 %; for p*, the finite-N 2/N of p^c.
    Measured: c = -0.0536 +- 0.0012 (first Sonine -0.0439), zeta* = 0.2553 against 0.2556.  The difference
    in c is the higher Sonine terms: the 2-d moment equations of granvisc/_generated/sonine_enskog_d2.py
    solved to K = 3, 4, 5 (the linear scheme of granvisc._sonine_state with zeta = -(2/d) sum w W_1, d = 2)
    give c = 2 a_2 = -0.0510, -0.0523, -0.0525 (a cross-check, not used here: the d = 2 theory is not
    wired into granvisc's API yet)."""
    alpha, phi = 0.8, 0.2
    th = one_species_2d(alpha, phi)
    particles = 10000
    r = _sim(disks(masses=[1.0], phi=phi, alpha=alpha), particles=particles, replicas=16, shear=0.0,
             duration=40.0, burn_in=4.0)
    _close(float(r.c[0]), float(r.c_stderr[0]), th["c"], 0.25 * abs(th["c"]) + 0.002, f"c disks alpha={alpha}")
    _close(r.zeta, r.zeta_stderr, th["zeta"], 0.002 * th["zeta"], f"zeta* disks alpha={alpha}")
    _close(r.pressure, r.pressure_stderr, th["pressure"], 2.0 * (th["pressure"] - 1) / particles, "p* disks")
    assert r.eta is None


def pressure_36_2d(mix, gamma):
    """The d = 2 form of (36): p* = sum_i x_i gamma_i + (pi/2) n sum_ij x_i x_j sigma_ij^2 chi_ij mu_ji (1+alpha_ij) gamma_i.

    The steps of :func:`pressure_2d` with the transfer mu_ij m_j (1 + alpha_ij)(g.s) s and, for the
    partial temperatures, m_ij <g^2> = 2 (mu_ji T_i + mu_ij T_j) (exact for any distribution with these
    T_i: the integrand is quadratic); at alpha = 1 and equal temperatures it is :func:`pressure_2d`."""
    s = mix.s
    x = mix.fractions.reshape(s)
    d = mix.diameters.reshape(s)
    m = mix.masses.reshape(s)
    phi = float(mix.phi)
    sij = 0.5 * (d[:, None] + d[None, :])
    mu_ji = m[None, :] / (m[:, None] + m[None, :])
    a = mix.alpha_ij.reshape(s, s)
    n = number_density_2d(phi, x, d)
    g = np.asarray(gamma, float)
    chi = chi_jm(phi, x, d)
    return float(np.sum(x * g) + np.pi / 2 * n * np.sum(np.outer(x, x) * sij**2 * chi * mu_ji * (1 + a) * g[:, None]))


def _theory_or_skip(r):
    if r.theory is None:
        pytest.skip("this granvisc has no theory for hard disks")
    return r.theory


def test_driven_homogeneous_state_of_binary_disks_is_the_theorys():
    """gamma_i, c_i and zeta* of a binary disk mixture against granvisc's first Sonine theory for d = 2 (the
    theory under comparison), p* against :func:`pressure_36_2d` with the simulated gamma_i.  deltas as for
    spheres (tests/esmc/test_esmc_validation.py): c_i 25 % of |c_i| + 0.003 (the higher Sonine terms; here they
    are 10-25 %: the K = 5 solution of the d = 2 moment equations gives c = 0.0074, -0.0569 where the first
    Sonine gives 0.0091, -0.0448), gamma_i and zeta* 0.2 % (what that c error moves), p* 2/N of p^c.
    Measured (10000 x 64 x 40, benchmarks/esmc_2d_points.json): gamma_1 = 1.13933 +- 0.00038 (theory
    1.14066), zeta* = 0.22557 +- 0.00008 (0.22576)."""
    mix = disks(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8)
    particles = 10000
    r = _sim(mix, particles=particles, replicas=16, shear=0.0, duration=40.0, burn_in="auto", theory=True)
    th = _theory_or_skip(r)
    for i in range(2):
        _close(float(r.c[i]), float(r.c_stderr[i]), th["c"][i], 0.25 * abs(th["c"][i]) + 0.003, f"c_{i + 1} disks")
        _close(float(r.gamma[i]), float(r.gamma_stderr[i]), th["gamma"][i], 0.002 * th["gamma"][i],
               f"gamma_{i + 1} disks")
    _close(r.zeta, r.zeta_stderr, th["zeta"], 0.002 * th["zeta"], "zeta* binary disks")
    want = pressure_36_2d(mix, r.gamma)
    _close(r.pressure, r.pressure_stderr, want, 2.0 * (want - 1) / particles, "p* binary disks (36) in 2-d")


def test_binary_disks_viscosity_is_the_theorys():
    """eta* of a binary disk mixture (the 2-d Fig. 5 point m1/m2 = 4, phi = 0.2, alpha = 0.9) against granvisc's
    first Sonine theory for d = 2.  delta 3 % as for spheres at alpha >= 0.8 (the first Sonine error of the
    kinetic part; 2.2 % for dilute elastic disks) plus 0.3 % (time step, finite N).  Measured (10000 x 200
    x 40, benchmarks/esmc_2d_points.json): 1.6357 +- 0.0070 against 1.6206 (+0.9 %)."""
    mix = disks(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
    r = _sim(mix, particles=4000, replicas=32, duration=40.0, theory=True)
    th = _theory_or_skip(r)
    _close(r.eta, r.eta_stderr, th["eta"], 0.033 * th["eta"], "eta* binary disks")


# ------------------------------------------------------ dilute viscosity
def _dilute_elastic(particles, replicas, duration):
    r = _sim(disks(masses=[1.0], phi=0.0, alpha=1.0), particles=particles, replicas=replicas, duration=duration)
    assert r.estimator == "extrapolate"  # the default shear rates (0.1, 0.2): the O(a*^2) bias is removed
    want = GASS_FACTOR * ETA_FIRST_SONINE
    # delta: the last digit of Gass's factor (1.0219 +- 0.0005) and the time step and finite N
    # (below 0.3 % for spheres at these settings, benchmarks/bench_esmc_estimator.py systematics)
    _close(r.eta, r.eta_stderr, want, (0.0005 + 0.003) * want, "dilute elastic disks eta*")
    return r


def test_dilute_elastic_disks_viscosity_is_gass_within_4_stderr():
    """A smoke check: 4 stderr is ~10 % here (measured 0.995 +- 0.024), which cannot tell 1 from 1.022 (the
    slow version can), but does catch a wrong unit (the 3-d nu, 5/8, a factor 2 in the rate)."""
    _dilute_elastic(particles=4000, replicas=16, duration=40.0)


@pytest.mark.slow
def test_dilute_elastic_disks_viscosity_is_gass_not_first_sonine_slow():
    """Enough statistics that 4 stderr is below 2 %: the run then also rules out the first Sonine value 1.
    Measured (seed 2026, ~1 min on 2 busy cores): 1.0211 +- 0.0027 against Gass's 1.0219, 7.8 standard
    errors above 1."""
    r = _dilute_elastic(particles=10000, replicas=640, duration=40.0)
    assert K * r.eta_stderr < 0.02 * r.eta
    assert abs(r.eta - ETA_FIRST_SONINE) > K * r.eta_stderr


def enskog_disks_elastic(phi):
    """Enskog's viscosity of elastic hard disks, first Sonine, in the reduced units (eta_0* = 1):

    eta* = (1 + phi chi)^2 / chi + (8/pi) phi^2 chi  (Gass, J. Chem. Phys. 54, 1898 (1971):
    eta/eta_0 = [1 + 2 phi chi + (1 + 8/pi)(phi chi)^2]/chi), the d = 2 case of the d-dimensional form
    eta_k* (1 + 2^(d-1) phi chi (1+alpha)/(d+2)) + (d/(d+2)) kappa*, eta_k* = (1 + 2^d phi chi/(d+2))/chi,
    kappa* = 2^(2d+1) phi^2 chi (1+alpha)/(pi (d+2)) at alpha = 1 (Garzo & Dufty, PRE 59, 5895 (1999); d = 3 gives
    (57)-(59)).  Returns (eta*, the part carried by eta_k*, chi), chi Henderson's."""
    chi = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
    kinetic_part = (1.0 + phi * chi) ** 2 / chi
    return kinetic_part + 8.0 / np.pi * phi**2 * chi, kinetic_part, chi


def _dense_elastic(phi, particles, replicas, duration):
    eta, kinetic_part, chi = enskog_disks_elastic(phi)
    assert abs(eta - (1 + 2 * phi * chi + (1 + 8 / np.pi) * (phi * chi) ** 2) / chi) < 1e-12  # Gass's form
    r = _sim(disks(masses=[1.0], phi=phi, alpha=1.0), particles=particles, replicas=replicas, duration=duration)
    # delta: the higher Sonine corrections multiply the part carried by eta_k by at most the dilute
    # 1.0219 (they fall with density, as for spheres); the bulk term is exact.  Plus 0.3 % for the
    # time step and finite N (the extrapolation to a* -> 0 leaves no O(a*^2) bias).
    _close(r.eta, r.eta_stderr, eta, (GASS_FACTOR - 1.0) * kinetic_part + 0.003 * eta, f"dense elastic disks eta* phi={phi}")
    return r


def test_dense_elastic_disks_viscosity_is_enskogs():
    """Measured: 1.791 +- 0.028 against Enskog's first Sonine 1.730 (phi = 0.3; the bulk term alone is 23 % of it)."""
    _dense_elastic(0.3, particles=4000, replicas=32, duration=40.0)


@pytest.mark.slow
@pytest.mark.parametrize("phi", [0.3, 0.5])
def test_dense_elastic_disks_viscosity_is_enskogs_slow(phi):
    """Measured (~30 s each): 1.7573 +- 0.0074 (phi = 0.3; Enskog first Sonine 1.7299, +1.6 %, the higher Sonine
    terms of the kinetic part allow up to +1.7 %) and 4.096 +- 0.015 (phi = 0.5; 4.091)."""
    _dense_elastic(phi, particles=10000, replicas=160, duration=40.0)


# ------------------------------------------------------------ records
def test_run_record_names_the_dimension_of_disks_only():
    """The run record (and so checkpoints, sweep keys and seeds) carries ``dimension`` for disks only:
    a 3-d mixture's record is what it was before disks were added."""
    from esmc.planner import mixture_params

    assert mixture_params(disks(masses=[1.0], phi=0.1, alpha=0.9))["dimension"] == 2
    assert "dimension" not in mixture_params(granvisc.Mixture(masses=[1.0], phi=0.1, alpha=0.9))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EsmcWarning)
        system = build_system(disks(masses=[1.0], phi=0.1, alpha=0.9), 100)
    assert system.dimension == 2
    # n = phi / (pi/4) for sigma = 1; nu(T0) = sqrt(pi) n v0(T0) = 1
    assert abs(system.n - 0.1 / (np.pi / 4)) < 1e-15
    assert abs(np.sqrt(np.pi) * system.n * 2.0 * np.sqrt(system.T0) - 1.0) < 1e-14


def test_replica_blocks_of_disks_combine_to_the_whole_run_bit_for_bit():
    """``esmc sweep``'s unit of work in 2-d: blocks of replicas (``simulate_block``) combine to the numbers of
    one ``simulate`` call with the same seed, exactly (every replica keeps its stream), and the
    combination refuses the blocks for the same point as spheres (the run record names the dimension)."""
    from esmc.api import combine, simulate_block

    mix = disks(mass_ratio=2.0, x1=0.5, phi=0.15, alpha=0.8)
    kw = dict(particles=500, replicas=4, seed=9, duration=20.0, burn_in=3.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EsmcWarning)
        whole = esmc.simulate(mix, theory=False, **kw)
        blocks = [simulate_block(mix, block=b, **kw) for b in ((0, 1), (1, 4))]
        parts = combine(mix, blocks, theory=False)
    for name in ("eta", "eta_stderr", "zeta", "pressure"):
        assert getattr(parts, name) == getattr(whole, name), name
    assert np.array_equal(parts.gamma, whole.gamma) and np.array_equal(parts.c, whole.c)
    with pytest.raises(ValueError, match="not the one"):
        combine(granvisc.Mixture(mass_ratio=2.0, x1=0.5, phi=0.15, alpha=0.8), blocks, theory=False)


def test_sweep_points_take_the_dimension_flag_and_keys_tell_disks_from_spheres():
    """``esmc sweep --dimension 2``: every point is a disk mixture, and its key (hence its seed and its
    stored blocks) differs from the same point's for spheres."""
    import argparse

    from esmc.sweep import DEFAULT_SETTINGS, point_keys, spec_points

    flags = argparse.Namespace(mass_ratio=2.0, size_ratio=None, x1=0.5, masses=None, diameters=None, fractions=None,
                               phi=None, alpha=0.9, dimension=2)
    points = spec_points({}, flags, ["phi=0.1,0.2"])
    assert [p["dimension"] for p in points] == [2, 2]
    spheres = [{k: v for k, v in p.items() if k != "dimension"} for p in points]
    settings = {**DEFAULT_SETTINGS, "particles": 2000, "replicas": 4}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EsmcWarning)
        k2, k3 = point_keys(points, settings), point_keys(spheres, settings)
    assert len(set(k2 + k3)) == 4
