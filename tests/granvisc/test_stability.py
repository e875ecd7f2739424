"""Numerical stability over the whole parameter space.

Wide ranges: alpha in [0.05, 1] (and within 1e-12 of 1), m1/m2 in [1e-3, 1e3], sigma1/sigma2 in
[0.1, 10], mole fractions in [0, 1] (and within 1e-12 of 0 and 1), phi in [0, 0.5], up to 5
species.  Checked: every output is finite or NaN with a fatal status and a reason; the float
results agree with a 50-digit evaluation of the same derived expressions (tests/_mp_reference.py)
to 1e-9 relative; neighbouring points give neighbouring results; the root search finds the
physical root wherever one exists and says so where none does.
"""

import warnings

import _mp_reference as R
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import granvisc as gv
from granvisc import _engine

SCALARS = ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure")

# alpha: uniform, or within 1e-12..1e-2 of 1 (where the c = 0 terms used to cancel)
alphas = st.one_of(st.floats(0.05, 1.0), st.floats(-12, -2).map(lambda e: 1 - 10**e))
mass_ratios = st.floats(-3, 3).map(lambda e: 10**e)
size_ratios = st.floats(-1, 1).map(lambda e: 10**e)
fractions = st.one_of(st.floats(0, 1), st.floats(-12, -1).map(lambda e: 10**e), st.floats(-12, -1).map(lambda e: 1 - 10**e))
phis = st.floats(0, 0.5)


def _quiet_mixture(**kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gv.GranviscWarning)  # phi > 0.5 is not drawn, but keep tests about numbers
        return gv.Mixture(**kw)


def _rel(a, b):
    b = float(b)
    return abs(float(a) - b) / abs(b) if b != 0 else abs(float(a))


def _assert_matches_reference(mix, r, rel=1e-9, abs_=1e-15):
    """Float outputs within 1e-9 relative of the 50-digit evaluation.

    The absolute floor 1e-15 only matters for outputs that vanish exactly (zeta* and c at
    alpha = 1, eta_c* at phi = 0), where the reference is rounding noise of 50 digits.
    """
    ref = R.solve(mix, np.asarray(r.gamma).reshape(-1), r.thermostat, r.cumulants)
    for key in SCALARS:
        a, b = float(getattr(r, key)), float(ref[key])
        assert abs(a - b) <= rel * abs(b) + abs_, (key, a, b)
    for i in range(mix.s):
        assert _rel(np.asarray(r.gamma).reshape(-1)[i], ref["gamma"][i]) < rel, ("gamma", i)
        ci, cref = float(np.asarray(r.c).reshape(-1)[i]), float(ref["c"][i])
        assert abs(ci - cref) <= rel * abs(cref) + abs_, ("c", i, ci, cref)


@given(alpha=alphas, mr=mass_ratios, sr=size_ratios, x1=fractions, phi=phis,
       thermostat=st.sampled_from(["driven", "free"]), cumulants=st.booleans())
def test_binary_agrees_with_50_digits(alpha, mr, sr, x1, phi, thermostat, cumulants):
    """The float kernel against mpmath at 50 digits: rounding error below 1e-9 everywhere it has a solution.

    1e-9 is the required bound; the measured worst case over thousands of points is ~1e-12 (c near
    alpha = 1), the rest ~1e-14.
    """
    mix = _quiet_mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=phi, alpha=alpha)
    r = gv.shear_viscosity(mix, thermostat, cumulants, on_failure="nan", engine="python")
    assume(bool(r.ok))  # points without a solution: test_root_is_found_where_it_exists
    _assert_matches_reference(mix, r)


@settings(max_examples=25)  # each example is a 50-digit Newton solve (~0.1 s)
@given(mr=st.floats(-2, 2).map(lambda e: 10**e), sr=st.floats(-0.7, 0.7).map(lambda e: 10**e),
       x1=st.floats(0.01, 0.99), phi=phis, a=st.lists(st.floats(0.1, 1.0), min_size=3, max_size=3),
       thermostat=st.sampled_from(["driven", "free"]), cumulants=st.booleans())
def test_binary_nonuniform_alpha_agrees_with_50_digits(mr, sr, x1, phi, a, thermostat, cumulants):
    """A full symmetric alpha_ij (alpha_11, alpha_22, alpha_12 drawn independently): the cross pair must
    use alpha_12 and the self pairs their own (a scalar alpha cannot tell them apart)."""
    A = np.array([[a[0], a[2]], [a[2], a[1]]])
    mix = _quiet_mixture(masses=[mr, 1.0], diameters=[sr, 1.0], fractions=[x1, 1 - x1], phi=phi, alpha_ij=A)
    r = gv.shear_viscosity(mix, thermostat, cumulants, on_failure="nan", engine="python")
    assume(bool(r.ok))
    _assert_matches_reference(mix, r)


@settings(max_examples=15)
@given(data=st.data())
def test_many_species_nonuniform_alpha_agree_with_50_digits(data):
    s = 3
    m = data.draw(st.lists(st.floats(-1, 1).map(lambda e: 10**e), min_size=s, max_size=s))
    d = data.draw(st.lists(st.floats(-0.5, 0.5).map(lambda e: 10**e), min_size=s, max_size=s))
    a = data.draw(st.lists(st.floats(0.3, 1.0), min_size=6, max_size=6))
    A = np.empty((s, s))
    A[np.triu_indices(s)] = a
    A = np.triu(A) + np.triu(A, 1).T
    mix = _quiet_mixture(masses=m, diameters=d, fractions=[0.3, 0.3, 0.4], phi=data.draw(st.floats(0, 0.4)), alpha_ij=A)
    r = gv.shear_viscosity(mix, on_failure="nan", engine="python")
    assume(bool(r.ok))
    _assert_matches_reference(mix, r)


@given(s=st.integers(3, 5), data=st.data())
def test_many_species_agree_with_50_digits(s, data):
    m = data.draw(st.lists(st.floats(-2, 2).map(lambda e: 10**e), min_size=s, max_size=s))
    d = data.draw(st.lists(st.floats(-0.5, 0.5).map(lambda e: 10**e), min_size=s, max_size=s))
    x = np.array(data.draw(st.lists(st.floats(0.01, 1), min_size=s, max_size=s)))
    alpha = data.draw(st.one_of(st.floats(0.2, 1.0), st.floats(-10, -3).map(lambda e: 1 - 10**e)))
    phi = data.draw(st.floats(0, 0.45))
    mix = _quiet_mixture(masses=m, diameters=d, fractions=list(x / x.sum()), phi=phi, alpha=alpha)
    r = gv.shear_viscosity(mix, on_failure="nan", engine="python")
    assume(bool(r.ok))
    # damped Newton stops at a residual of 1e-13 of the collision frequency: 1e-9 has a wide margin
    _assert_matches_reference(mix, r)


@pytest.mark.parametrize("s", [1, 2, 3, 5])
def test_every_output_is_finite_or_flagged(s):
    """20 000 random points per species count: finite numbers, or NaN with a fatal status and its reason."""
    rng = np.random.default_rng(100 + s)
    n = 20000
    alpha = np.where(rng.random(n) < 0.2, 1 - 10 ** rng.uniform(-12, -2, n), rng.uniform(0.05, 1, n))
    phi = rng.uniform(0, 0.5, n)
    if s == 2:
        x1 = np.where(rng.random(n) < 0.2, rng.choice([0.0, 1e-12, 1 - 1e-12, 1.0], n), rng.uniform(0, 1, n))
        mix = gv.Mixture(mass_ratio=10 ** rng.uniform(-3, 3, n), size_ratio=10 ** rng.uniform(-1, 1, n), x1=x1,
                         phi=phi, alpha=alpha)
    else:
        x = rng.uniform(0, 1, (n, s)) ** 3
        x /= x.sum(1, keepdims=True)
        mix = gv.Mixture(masses=10 ** rng.uniform(-3, 3, (n, s)) if s > 1 else np.ones((n, 1)),
                         diameters=10 ** rng.uniform(-1, 1, (n, s)), fractions=x, phi=phi, alpha=alpha)
    for thermostat in ("driven", "free"):
        r = gv.shear_viscosity(mix, thermostat, on_failure="nan")
        fatal = gv.status.fatal(r.status)
        for key in SCALARS:
            v = getattr(r, key)
            assert np.all(np.isfinite(v[~fatal])), key
        for key in ("eta", "eta_kinetic", "eta_collisional"):
            assert np.all(np.isnan(getattr(r, key)[fatal])), key
        # the homogeneous state (gamma, c, zeta) exists exactly where the root search succeeded
        hom = np.all(np.isfinite(r.gamma), axis=-1)
        assert np.array_equal(hom, (r.status & (gv.status.NO_ROOT | gv.status.NO_CONVERGENCE)) == 0) or s == 1
        assert np.array_equal(hom, np.isfinite(r.zeta)) and np.array_equal(hom, np.all(np.isfinite(r.c), axis=-1))
        reasons = r.reasons()
        assert all(reasons[fatal]) and all("no " in t or "not" in t or "singular" in t for t in reasons[fatal])
        # the physical outputs are positive where they exist
        assert np.all(r.eta[~fatal] > 0) and np.all(r.pressure[~fatal] >= 1.0)
        assert np.all(r.gamma[~fatal] > 0)


@given(alpha=alphas, mr=mass_ratios, sr=size_ratios, x1=st.floats(0, 1), phi=phis,
       which=st.sampled_from(["alpha", "mass_ratio", "size_ratio", "x1", "phi"]))
def test_no_jumps_between_neighbouring_points(alpha, mr, sr, x1, phi, which):
    """A relative step of 1e-7 in any parameter moves every output by less than 1e-4 relative + 1e-5.

    The outputs are smooth in the parameters with (logarithmic) derivatives well below 10^2 in
    these ranges; the absolute 1e-5 (100 x the step) covers outputs that vanish at the point
    (zeta* and c at alpha = 1); a jump (a different root, a different branch of the solver)
    would move them by O(1).
    """
    kw = dict(alpha=alpha, mass_ratio=mr, size_ratio=sr, x1=x1, phi=phi)
    kw2 = dict(kw)
    kw2[which] = kw[which] * (1 - 1e-7) if kw[which] > 0 else 1e-9
    mix, mix2 = _quiet_mixture(**kw), _quiet_mixture(**kw2)
    r, r2 = gv.shear_viscosity(mix, on_failure="nan", engine="python"), gv.shear_viscosity(mix2, on_failure="nan", engine="python")
    assume(bool(r.ok) and bool(r2.ok))
    for key in SCALARS:
        a, b = float(getattr(r, key)), float(getattr(r2, key))
        assert abs(a - b) <= 1e-4 * abs(a) + 1e-5, (key, a, b)
    np.testing.assert_allclose(r2.gamma, r.gamma, rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(r2.c, r.c, rtol=1e-4, atol=1e-5)


def _scan(mix, cumulants, lo, hi, n=4001):
    """The kernel's residual zeta_1 - zeta_2 on a grid of ln(T1/T2); (grid, values)."""
    K = _engine.kernel("python")
    m = mix.masses.reshape(2).copy()
    x = mix.fractions.reshape(2).copy()
    d = mix.diameters.reshape(2).copy()
    chi = mix.chi.reshape(2, 2).copy()
    al = mix.alpha_ij.reshape(2, 2).copy()
    W1 = np.zeros((K.NW1, 2))
    W2 = np.zeros((K.NW2, 2, 2))
    for i in range(2):
        for j in range(2):
            sg = 0.5 * (d[i] + d[j])
            W2[K.NU_, i, j] = x[j] * sg * sg * chi[i, j]
            W2[K.MU_, i, j] = m[i] / (m[i] + m[j])
    W1[K.SCALE_, 0] = K.frequency_scale(m, W2[K.NU_], 2)
    grid = np.linspace(lo, hi, n)
    return grid, np.array([K.residual2(v, m, x, al, cumulants, W1, W2) for v in grid])


@given(alpha=st.floats(0.05, 1.0), mr=mass_ratios, sr=size_ratios, x1=fractions, phi=phis)
def test_root_is_found_where_it_exists(alpha, mr, sr, x1, phi):
    """Against a brute-force scan of zeta_1 - zeta_2 on a fine grid.

    Maxwellian problem: a root exists iff the scan over |ln T1/T2| <= 60 changes sign; the solver
    must find it (and it is unique: the residual increases).  With cumulants: the physical root
    is the continuation of the Maxwellian one, searched within MAX_CUMULANT_SHIFT of it; the
    solver must report a root iff the scan there shows a genuine crossing (finite values of
    small magnitude on both sides, not a pole).
    """
    mix = _quiet_mixture(mass_ratio=mr, size_ratio=sr, x1=x1, phi=phi, alpha=alpha)
    r0 = gv.homogeneous_state(mix, cumulants=False, on_failure="nan", engine="python")
    grid, F = _scan(mix, False, -60, 60, 2401)
    crossing = np.any(np.sign(F[:-1]) * np.sign(F[1:]) <= 0)
    assert bool(r0.ok) == bool(crossing)
    if not r0.ok:
        return
    rm = float(np.log(r0.temperature_ratio))
    i = np.searchsorted(grid, rm)
    # the solver's root lies in the scan's bracket (1e-12: rounding of a residual that vanishes there)
    assert F[i - 1] <= 1e-12 and F[i] >= -1e-12
    reach = _engine.kernel("python").MAX_CUMULANT_SHIFT
    g, Fc = _scan(mix, True, rm - reach, rm + reach, 801)
    ok = np.isfinite(Fc)
    sign_change = ok[:-1] & ok[1:] & (np.sign(Fc[:-1]) * np.sign(Fc[1:]) <= 0)
    genuine = sign_change & (np.abs(Fc[:-1]) < 0.1) & (np.abs(Fc[1:]) < 0.1)
    rc = gv.homogeneous_state(mix, on_failure="nan", engine="python")
    if rc.ok:
        k = np.searchsorted(g, float(np.log(rc.temperature_ratio)))
        # the crossing is in the grid cell of the root or a neighbouring one (a root within rounding
        # of a node shows its sign change on either side of that node)
        assert 0 < k < len(g) and genuine[max(k - 2, 0) : k + 1].any(), "reported a root the scan does not show"
    else:
        assert not genuine.any(), "missed a root the scan shows"
