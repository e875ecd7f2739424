"""The Sonine-order solver for hard disks (d = 2): granvisc.sonine with ``dimension=2``.

Reference values come from independent routes: the exact elastic Sonine results of the
Chapman-Enskog theory of disks (second approximation 1 + 1/50 of the first; Gass, J. Chem. Phys.
54, 1898 (1971): the converged viscosity 1.022 times the first approximation) and of spheres
(205/202, Chapman & Cowling), the d-dimensional closed forms of van Noije & Ernst (Granular Matter
1, 57 (1998)) for a_2 and of Brey, Dufty, Kim & Santos (PRE 58, 4638 (1998)) for the Maxwellian
first-Sonine viscosity, written out here, the first-Sonine kernel (granvisc._kernel, tested against
the literature in tests/granvisc/test_disks.py), and the ESMC of benchmarks/esmc_2d_points.json.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import granvisc as gv
from granvisc import sonine as GS


def _one(alpha=1.0, phi=0.0, dimension=2):
    return gv.Mixture(phi=phi, alpha=alpha, masses=(1.0,), diameters=(1.0,), fractions=(1.0,), dimension=dimension)


#: the binary disk point of the report: phi = 0.2, alpha = 0.8, m1/m2 = 4, equal sizes and fractions
BINARY = dict(phi=0.2, alpha=0.8, masses=(4.0, 1.0), diameters=(1.0, 1.0), fractions=(0.5, 0.5), dimension=2)


# ------------------------------------------------------------------ dilute elastic: exact Sonine results
def test_dilute_elastic_disks_second_sonine_is_51_50():
    # dilute elastic one species: eta_1* = 1 exactly in these units ((d+2)Gamma(d/2)/(4 pi^((d-2)/2)) at d = 2)
    # and the second Sonine approximation is 1 + 1/50 times the first; 1e-13: a 2 x 2 solve of O(1)
    # rational entries in float64 (rounding only)
    mix = _one()
    r1 = gv.shear_viscosity(mix, sonine=1, engine="python")
    r2 = gv.shear_viscosity(mix, sonine=2, engine="python")
    assert float(r1.eta) == pytest.approx(1.0, rel=1e-13, abs=0)
    assert float(r2.eta) == pytest.approx(51.0 / 50.0, rel=1e-13, abs=0)
    assert float(r2.eta_collisional) == 0.0


def test_dilute_elastic_spheres_second_sonine_is_205_202():
    # the same route at d = 3 (the d = 3 path of the solver is unchanged): eta_2/eta_1 = 1 + 3/202
    mix = _one(dimension=3)
    e1 = float(gv.shear_viscosity(mix, sonine=1, engine="python").eta)
    e2 = float(gv.shear_viscosity(mix, sonine=2, engine="python").eta)
    assert e1 == pytest.approx(5.0 / 8.0, rel=1e-13, abs=0)
    assert e2 / e1 == pytest.approx(205.0 / 202.0, rel=1e-13, abs=0)


def test_dilute_elastic_disks_converge_to_gass():
    mix = _one()
    eta = np.array([float(gv.shear_viscosity(mix, sonine=n, engine="python").eta) for n in range(1, GS.NMAX + 1)])
    steps = np.diff(eta)
    # monotone convergence from below, the steps shrinking (each < 1/3 of the one before: measured ratios 0.08..0.24)
    assert np.all(steps > 0)
    assert np.all(np.abs(steps[1:]) < np.abs(steps[:-1]) / 3.0)
    r = gv.shear_viscosity(mix, sonine="auto", rtol=1e-6, engine="python")
    # Gass (1971): 1.0219 times the first approximation; the order-6 value lies below the limit by about
    # the last step's geometric tail (1.1e-5 * 0.24 / 0.76 ~ 4e-6): 2e-5 covers that and the quoted digits
    assert float(r.eta) == pytest.approx(1.02197, abs=2e-5)
    assert int(r.sonine) == GS.NMAX  # rtol 1e-6 is not reached below NMAX (last step 1.1e-5)


# ------------------------------------------------------------------ first Sonine: the solver's D matrix at d = 2
@pytest.mark.parametrize("cumulants", [False, True])
@pytest.mark.parametrize("thermostat", ["free", "driven"])
def test_order_one_matches_the_first_sonine_kernel(cumulants, thermostat):
    # the order-1 system of granvisc.sonine ((d+1)/2 zeta N_0 + 1/2 zeta dil_00 - 1/2 xi = -(zeta + xi)/2)
    # against the kernel's (46) for disks, a different code path; 1e-13: rounding of two evaluations
    # unequal sizes, so that every sigma^(d-1) (collision frequencies) and sigma^d (shift term (49),
    # transfer (50), pressure (36)) is seen
    kw = dict(BINARY)
    kw["diameters"] = (1.4, 1.0)
    mix = gv.Mixture(**kw)
    ref = gv.shear_viscosity(mix, thermostat=thermostat, cumulants=cumulants, engine="python")
    ek, eks, _ = GS.kinetic_viscosity_sonine(mix, 1, thermostat, cumulants)
    assert float(ek) == pytest.approx(float(ref.eta_kinetic), rel=1e-13, abs=0)
    np.testing.assert_allclose(eks, ref.eta_kinetic_species, rtol=1e-13)
    # a SonineState makes shear_viscosity_sonine solve order 1 itself (no delegation to the kernel)
    st = GS.homogeneous_state_sonine(mix, 2 if cumulants else 0, engine="python")
    own = GS.shear_viscosity_sonine(mix, 1, thermostat, cumulants, engine="python", state=st)
    for k in ("eta", "eta_kinetic", "eta_collisional", "pressure"):
        assert float(getattr(own, k)) == pytest.approx(float(getattr(ref, k)), rel=1e-13, abs=0), k


def test_order_one_maxwellian_free_cooling_is_the_closed_form():
    # Brey-Dufty-Kim-Santos in d dimensions with a_2 = 0 (Maxwellian f0), dilute, free cooling:
    # eta/eta_0 = 1/(nu_eta* - zeta*/2), nu_eta* = 3/(4d) (1 - alpha + 2d/3)(1 + alpha),
    # zeta* = (d + 2)/(4d) (1 - alpha^2) in units of nu_0 = nT/eta_0; eta_0* = 1 at d = 2 in the library's units
    al = np.array([0.5, 0.7, 0.9, 1.0])
    d = 2
    nu = 3.0 / (4 * d) * (1 - al + 2 * d / 3.0) * (1 + al)
    zeta = (d + 2) / (4.0 * d) * (1 - al**2)
    ek, _, _ = GS.kinetic_viscosity_sonine(_one(alpha=al), 1, "free", False)
    np.testing.assert_allclose(ek, 1.0 / (nu - zeta / 2), rtol=1e-13)  # rounding only


# ------------------------------------------------------------------ symmetry and limits at every order
@pytest.mark.parametrize("n", range(2, GS.NMAX + 1))
def test_identical_species_are_one_species(n):
    one = gv.Mixture(phi=0.25, alpha=0.8, masses=(1.0,), diameters=(1.0,), fractions=(1.0,), dimension=2)
    two = gv.Mixture(phi=0.25, alpha=0.8, masses=(1.0, 1.0), diameters=(1.0, 1.0), fractions=(0.3, 0.7), dimension=2)
    for cum in (False, True):
        a = gv.shear_viscosity(one, sonine=n, cumulants=cum, engine="python")
        b = gv.shear_viscosity(two, sonine=n, cumulants=cum, engine="python")
        # the same equations split in two: rounding of a 2n x 2n vs an n x n solve (measured <= 1e-15)
        for k in ("eta", "eta_kinetic", "eta_collisional", "pressure"):
            assert float(getattr(b, k)) == pytest.approx(float(getattr(a, k)), rel=1e-11, abs=0), k


@pytest.mark.parametrize("n", range(2, GS.NMAX + 1))
def test_exchange_of_species_permutes_the_results_at_every_order(n):
    a = gv.Mixture(phi=0.2, alpha_ij=[[0.7, 0.8], [0.8, 0.9]], masses=(4.0, 1.0), diameters=(1.3, 1.0),
                   fractions=(0.3, 0.7), dimension=2)
    b = gv.Mixture(phi=0.2, alpha_ij=[[0.9, 0.8], [0.8, 0.7]], masses=(1.0, 4.0), diameters=(1.0, 1.3),
                   fractions=(0.7, 0.3), dimension=2)
    ra = gv.shear_viscosity(a, sonine=n, engine="python")
    rb = gv.shear_viscosity(b, sonine=n, engine="python")
    # the same system with its blocks permuted (nu of sigma_12, v0 of m_1, m_2 symmetric): rounding
    for k in ("eta", "eta_kinetic", "eta_collisional", "pressure", "zeta"):
        assert float(getattr(rb, k)) == pytest.approx(float(getattr(ra, k)), rel=1e-11, abs=0), k
    np.testing.assert_allclose(rb.eta_kinetic_species[::-1], ra.eta_kinetic_species, rtol=1e-11)
    np.testing.assert_allclose(rb.c[::-1], ra.c, rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("n", range(1, GS.NMAX + 1))
def test_phi_to_zero_is_continuous(n):
    kw = dict(BINARY)
    kw["phi"] = np.array([0.0, 1e-9])
    r = gv.shear_viscosity(gv.Mixture(**kw), sonine=n, cumulants=3, engine="python")
    # the dense terms are O(phi) with O(1) coefficients: 1e-7 bounds 1e-9 times them
    assert r.eta[1] == pytest.approx(r.eta[0], rel=1e-7)
    assert r.pressure[1] == pytest.approx(r.pressure[0], rel=1e-7)
    assert r.eta_collisional[0] == 0.0


def test_binary_orders_converge():
    r = [float(gv.shear_viscosity(gv.Mixture(**BINARY), sonine=n, engine="python").eta) for n in range(1, GS.NMAX + 1)]
    steps = np.abs(np.diff(r))
    # not monotone in sign (measured 1.73471, 1.73128, 1.73364, 1.73332, 1.73335, 1.73332) but in size,
    # apart from one pair of about equal steps; the last below 5e-5 relative
    assert steps[-1] < steps[0] / 50
    assert steps[-1] / r[-1] < 5e-5


# ------------------------------------------------------------------ homogeneous state with a_2..a_K
def _a2_van_noije_ernst(alpha, d):
    """a_2 of the free cooling state of one species, linear approximation (van Noije & Ernst 1998, (17))."""
    return 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * alpha**2 * (1 - alpha))


@pytest.mark.parametrize("d", [2, 3])
def test_cumulant_k2_is_van_noije_ernst(d):
    al = np.array([0.5, 0.8, 0.95])
    c = np.asarray(gv.homogeneous_state(_one(alpha=al, dimension=d), cumulants=True, engine="python").c)[..., 0]
    # the same linearized equation, solved in the kernel: rounding only
    np.testing.assert_allclose(c, 2 * _a2_van_noije_ernst(al, d), rtol=1e-12)
    if d == 2:
        assert _a2_van_noije_ernst(al, 2) == pytest.approx(
            16 * (1 - al) * (1 - 2 * al**2) / (57 - 25 * al + 30 * al**2 - 30 * al**3), rel=1e-15)


def test_cumulants_converge_in_k():
    al = np.array([0.8, 0.95])
    mix = _one(alpha=al)
    c = np.array([np.asarray(gv.homogeneous_state(mix, cumulants=K if K > 2 else True, engine="python").c)[..., 0]
                  for K in (2, 3, 4, 5)])
    steps = np.abs(np.diff(c, axis=0))
    # each step under half the one before (measured ratios 0.18..0.20 at alpha = 0.8)
    assert np.all(steps[1:] < steps[:-1] / 2)
    # the K >= 3 state at d = 2 is its own route (moment equations of _sonine_state), at K = 2 it is
    # the kernel's: the one species zeta* of K = 3 must stay near the K = 2 one (a_3 effect ~1e-3)
    z2 = np.asarray(gv.homogeneous_state(mix, cumulants=True, engine="python").zeta)
    z3 = np.asarray(gv.homogeneous_state(mix, cumulants=3, engine="python").zeta)
    np.testing.assert_allclose(z3, z2, rtol=5e-3)


def test_homogeneous_state_against_esmc():
    # benchmarks/esmc_2d_points.json (benchmarks/esmc_2d_points.py): ESMC of the binary disk point
    # phi = 0.2, alpha = 0.8, m1/m2 = 4 in the homogeneous state (Gaussian thermostat). ESMC solves
    # the Enskog equation; the K = 5 truncation changes c by < 3e-5 from K = 4, far below the error
    # bars, so the tolerance is the ESMC's: 3 standard errors (one standard error over replicas)
    data = json.loads((Path(__file__).parents[2] / "benchmarks" / "esmc_2d_points.json").read_text())
    pt = next(p for p in data["points"] if p["point"] == dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2,
                                                               alpha=0.8))
    h = pt["homogeneous"]
    st = gv.homogeneous_state(gv.Mixture(**BINARY), cumulants=5, engine="python")
    for k in ("gamma", "c"):
        np.testing.assert_array_less(np.abs(np.asarray(getattr(st, k)) - h[k]), 3 * np.asarray(h[k + "_stderr"]))


# ------------------------------------------------------------------ the compiled engine at d = 2
@pytest.mark.numba
def test_compiled_and_numpy_engines_agree_for_disks():
    kw = dict(BINARY)
    kw["phi"] = np.array([0.0, 0.1, 0.3])
    kw["alpha"] = np.array([1.0, 0.8, 0.6])
    mix = gv.Mixture(**kw)
    for sonine, cumulants in ((2, True), (6, False), ("auto", True), (4, 4)):
        # the homogeneous state from the python engine, so that only the order-N solve is compiled
        if isinstance(cumulants, bool):
            st = gv.homogeneous_state(mix, cumulants=cumulants, engine="python")
        else:
            st = GS.homogeneous_state_sonine(mix, cumulants, engine="python")
        a = GS.shear_viscosity_sonine(mix, sonine, cumulants=cumulants, engine="numba", state=st, rtol=1e-5)
        b = GS.shear_viscosity_sonine(mix, sonine, cumulants=cumulants, engine="python", state=st, rtol=1e-5)
        np.testing.assert_array_equal(a.sonine, b.sonine)
        for k in ("eta", "eta_kinetic", "eta_kinetic_species", "eta_collisional", "pressure"):
            # compiled vs NumPy pair cores and elimination vs LAPACK: rounding (measured <= 7e-15);
            # 1e-10 as in tests/granvisc/test_sonine_api.py (high-order elements cancel to ~1e-12)
            np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=1e-10, equal_nan=True)
