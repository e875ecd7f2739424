"""Hard disks (``Mixture(dimension=2)``) through the public API, against independent routes.

Reference values come from the literature's closed forms for d dimensions, written out here
(not from granvisc): the dilute one-species results of Brey, Dufty, Kim & Santos, PRE 58,
4638 (1998) and van Noije & Ernst, Granular Matter 1, 57 (1998); the dense elastic Enskog
viscosity of disks of Gass, J. Chem. Phys. 54, 1898 (1971); the virial pressure of inelastic
disks.  In the library's units (``granvisc.mixture``: nu = sqrt(pi) n sigma^(d-1) v0) the
collision frequency of disks equals the nu_0 of those papers,
nu_0 = 8 pi^((d-1)/2) n sigma^(d-1) sqrt(T/m)/((d+2) Gamma(d/2)), so their reduced numbers are
ours with no conversion (the dilute elastic eta* is exactly 1).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import granvisc as gv

ALPHAS = np.array([1.0, 0.95, 0.9, 0.8, 0.7, 0.6, 0.5])
PHIS = np.array([0.0, 0.05, 0.2, 0.4, 0.6])


def one_species(**kw):
    return gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], dimension=2, **kw)


def henderson(phi):
    """Contact value of hard disks, (1 - 7 phi/16)/(1 - phi)^2 (Henderson, Mol. Phys. 30, 971 (1975))."""
    return (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2


def a2_van_noije_ernst(alpha, d=2):
    """Fourth cumulant of the homogeneous cooling state, linear in a_2 (van Noije & Ernst 1998)."""
    return 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * (1 - alpha) * alpha**2)


def zeta_bdks(alpha, a2, d=2):
    """zeta/nu_0 of the dilute gas, first Sonine (Brey, Dufty, Kim & Santos 1998)."""
    return (d + 2) / (4 * d) * (1 - alpha**2) * (1 + 3 * a2 / 16)


def nu_eta_bdks(alpha, a2, d=2):
    """nu_eta/nu_0, the shear-viscosity collision frequency, first Sonine (same source)."""
    return 3 / (4 * d) * (1 - alpha + 2 * d / 3) * (1 + alpha) * (1 - a2 / 32)


def test_dilute_elastic_disks_eta_is_one():
    # the first-Sonine Chapman-Enskog viscosity of disks, eta_0 = sqrt(mT/pi)/(2 sigma), in units
    # nT/nu: exactly 1.  Tolerance: a few roundings of the generated rational arithmetic.
    r = gv.shear_viscosity(one_species(phi=0.0, alpha=1.0))
    assert r.eta == pytest.approx(1.0, rel=1e-14, abs=0)
    assert r.pressure == pytest.approx(1.0, rel=1e-15)


@pytest.mark.parametrize("cumulants", [False, True])
@pytest.mark.parametrize("thermostat", ["free", "driven"])
def test_dilute_one_species_are_the_literature_forms(cumulants, thermostat):
    """eta*(alpha), zeta*(alpha), c(alpha) of dilute disks: eta* = 1/(nu_eta* - (1 + kappa) zeta*/2) ((58) in d = 2)."""
    mix = one_species(phi=0.0, alpha=ALPHAS)
    r = gv.shear_viscosity(mix, thermostat=thermostat, cumulants=cumulants)
    a2 = a2_van_noije_ernst(ALPHAS) if cumulants else np.zeros_like(ALPHAS)
    kappa = 1.0 if thermostat == "driven" else 0.0
    expected = 1.0 / (nu_eta_bdks(ALPHAS, a2) - 0.5 * (1 + kappa) * zeta_bdks(ALPHAS, a2))
    # tolerance: rounding of closed forms evaluated two ways (errors ~1e-16 relative)
    np.testing.assert_allclose(r.eta, expected, rtol=1e-13)
    np.testing.assert_allclose(r.zeta, zeta_bdks(ALPHAS, a2), rtol=1e-13, atol=1e-16)
    # the library's c is twice the usual a_2 (equations.md, (43))
    np.testing.assert_allclose(r.c[..., 0], 2 * a2, rtol=1e-13, atol=1e-16)


def test_dense_elastic_disks_are_gass():
    """Enskog's dense elastic disks: eta/eta_0 = 1/chi + 2 phi + (1 + 8/pi) chi phi^2 (Gass 1971)."""
    phi = PHIS
    chi = henderson(phi)
    r = gv.shear_viscosity(one_species(phi=phi, alpha=1.0))
    # tolerance: both sides are closed forms in double precision (~1e-15); 1e-13 leaves margin
    np.testing.assert_allclose(r.eta, 1.0 / chi + 2 * phi + (1 + 8 / math.pi) * chi * phi**2, rtol=1e-13)


@pytest.mark.parametrize("alpha", [1.0, 0.8, 0.5])
def test_disk_pressure_is_the_virial_of_the_transfer(alpha):
    """p/(nT) = 1 + 2^(d-2) (1 + alpha) phi chi for one species (the virial of the collisional transfer)."""
    r = gv.shear_viscosity(one_species(phi=PHIS, alpha=alpha))
    np.testing.assert_allclose(r.pressure, 1 + (1 + alpha) * PHIS * henderson(PHIS), rtol=1e-14)


def test_identical_species_are_one_species():
    # the binary kernel (pair functions, root search) against the one-species closed forms: two
    # independent code paths; tolerance: the root search's convergence (~1e-12 relative)
    phi = np.array([0.0, 0.1, 0.3, 0.5])
    for alpha in (0.9, 0.6):
        b = gv.shear_viscosity(gv.Mixture(phi=phi, alpha=alpha, dimension=2))
        o = gv.shear_viscosity(one_species(phi=phi, alpha=alpha))
        np.testing.assert_allclose(b.eta, o.eta, rtol=1e-11)
        np.testing.assert_allclose(b.pressure, o.pressure, rtol=1e-11)
        np.testing.assert_allclose(b.c[..., 0], o.c[..., 0], rtol=1e-9, atol=1e-13)


def test_exchange_of_species_permutes_the_results():
    # 1 <-> 2: the same mixture with the species listed the other way; tolerance: root search
    mix = gv.Mixture(masses=[4.0, 1.0], diameters=[1.5, 1.0], fractions=[0.3, 0.7], phi=[0.0, 0.2, 0.4],
                     alpha=0.8, dimension=2)
    a = gv.shear_viscosity(mix)
    b = gv.shear_viscosity(mix.permuted([1, 0]))
    np.testing.assert_allclose(a.eta, b.eta, rtol=1e-11)
    np.testing.assert_allclose(a.gamma, b.gamma[..., ::-1], rtol=1e-11)


def test_phi_to_zero_is_continuous():
    # dilute limit: eta*(phi) -> eta*(0) linearly; tolerance 1e-6 at phi = 1e-8 (slope ~ 1)
    mix = gv.Mixture(phi=[0.0, 1e-8], alpha=0.8, mass_ratio=4.0, dimension=2)
    r = gv.shear_viscosity(mix)
    assert r.eta[1] == pytest.approx(r.eta[0], rel=1e-6)


def test_disks_differ_from_spheres():
    # the dimension is not ignored: dilute elastic spheres give 5/8, disks 1
    s3 = gv.shear_viscosity(gv.Mixture(phi=0.0, alpha=1.0)).eta
    s2 = gv.shear_viscosity(gv.Mixture(phi=0.0, alpha=1.0, dimension=2)).eta
    assert s3 == pytest.approx(5 / 8, rel=1e-14)
    assert s2 == pytest.approx(1.0, rel=1e-14)


def test_contact_values_of_disks_are_henderson():
    mix = gv.Mixture(phi=0.3, alpha=0.9, dimension=2)
    np.testing.assert_allclose(mix.chi, henderson(0.3), rtol=1e-15)
    with pytest.raises(ValueError, match="carnahan-starling.*dimension 3"):
        gv.Mixture(phi=0.3, alpha=0.9, dimension=2, contact="carnahan-starling")
    with pytest.raises(ValueError, match="dimension must be 2"):
        gv.Mixture(phi=0.3, alpha=0.9, dimension=4)
    with pytest.raises(ValueError, match=r"area fraction of disks\) must lie in \[0, 0.8\)"):
        gv.Mixture(phi=0.85, alpha=0.9, dimension=2)
    # replace(dimension=...): a model written for both dimensions is kept, one for the old only is swapped
    assert gv.Mixture(phi=0.3, alpha=0.9, dimension=2, contact="boltzmann").replace(dimension=3).contact_model \
        is gv.contact.boltzmann
    assert mix.replace(dimension=3).contact_model is gv.contact.carnahan_starling
    # a disk mixture's area fraction: n = phi/((pi/4) sum x sigma^2)
    assert mix.number_density == pytest.approx(0.3 / (math.pi / 4), rel=1e-15)


@pytest.mark.numba
def test_numba_engine_disks_and_spheres_in_one_process():
    """The compiled d = 2 and d = 3 kernels are twins of one source: each must keep its own machine code.

    Numba's disk cache keys a function by file, name and bytecode (not by the globals that make a
    twin 2-d), so a shared name would hand one dimension the other's code.  Run both dimensions,
    compiled and plain, in a fresh process twice (so the second run loads from the cache).
    Tolerance: the two engines differ only by libm rounding (~1e-15).
    """
    import subprocess
    import sys

    code = (
        "import granvisc as gv, numpy as np\n"
        "for d in (2, 3, 2):\n"
        "    m = gv.Mixture(phi=[0.0, 0.2, 0.4], alpha=0.8, masses=[4.0, 1.0], diameters=[1.0, 1.5],"
        " fractions=[0.5, 0.5], dimension=d)\n"
        "    a = gv.shear_viscosity(m, engine='numba').eta\n"
        "    b = gv.shear_viscosity(m, engine='python').eta\n"
        "    assert np.allclose(a, b, rtol=1e-12, atol=0), (d, a, b)\n"
        "print('ok')\n"
    )
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
        assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def nu_per_n(mix):
    """nu/n of the reduced units (61) for disks, sqrt(pi) sigma_ab v0 at T = 1 (finite at phi = 0)."""
    a, b = mix.reference
    sig = 0.5 * (float(mix.diameters[a]) + float(mix.diameters[b]))
    return math.sqrt(math.pi) * sig * math.sqrt(2.0 * (1.0 / float(mix.masses[a]) + 1.0 / float(mix.masses[b])))


@pytest.mark.parametrize("sonine", [1, 2, 4, 6])
def test_tracer_limit_of_disks(sonine):
    """x1 -> 0: the mixture is pure species 2 (O(x1) corrections, x1 = 1e-9), dilute and dense.

    The reduced units differ (nu of the pair (1, 2) against nu of species 2 alone), so eta/nu
    is compared: eta = eta* T/(nu/n) at the same n and T.  Tolerance: O(x1) = 1e-9 times
    O(10) coefficients.
    """
    for phi in (0.0, 0.3):
        tr = gv.Mixture(mass_ratio=3.0, size_ratio=1.2, x1=1e-9, phi=phi, alpha=0.8, dimension=2)
        pure = gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=phi, alpha=0.8, dimension=2)
        et = float(gv.shear_viscosity(tr, sonine=sonine).eta) / nu_per_n(tr)
        ep = float(gv.shear_viscosity(pure, sonine=sonine).eta) / nu_per_n(pure)
        assert et == pytest.approx(ep, rel=1e-7), phi
        # the tracer's temperature is finite and the solvent's is the mixture's
        g = gv.homogeneous_state(tr).gamma
        assert np.all(np.isfinite(g)) and float(g[1]) == pytest.approx(1.0, abs=1e-8)


def test_a_state_of_disks_is_refused_for_spheres():
    # with chi = 1 (contact="boltzmann") every array the state check compares is equal between the
    # two mixtures; only the dimension tells that the temperatures belong to another collision rule
    disks = gv.Mixture(phi=0.2, alpha=0.8, mass_ratio=4.0, contact="boltzmann", dimension=2)
    spheres = disks.replace(dimension=3)
    state = gv.homogeneous_state(disks)
    with pytest.raises(ValueError, match="dimension 2; this mixture has dimension 3"):
        gv.shear_viscosity(spheres, state=state)
