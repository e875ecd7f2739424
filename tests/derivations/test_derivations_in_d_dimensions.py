"""The derivations in d dimensions and the generated hard-disk (d = 2) modules.

* the d-dimensional building blocks of :mod:`derivations.dimension` against numerical
  quadrature at d = 2, 3, 4, and their d = 3 values against the 3-d engine;
* every d = 2 generated pair function against a Monte Carlo estimate of its defining
  integral (written here from the definitions, with planar velocities and collision
  directions, not from derivations/), and its cumulant coefficients exactly through the
  d-dimensional Sonine operator;
* the float modules against their 50-digit twins, the combined (fast) functions against
  the pair functions, and the d = 2 modules' interface against the d = 3 one;
* one species, dilute, first Sonine, free cooling: the d-dimensional closed forms of the
  literature (a_2, zeta*, eta*), and for dense elastic disks Gass's Enskog viscosity and
  the Henderson-type equation of state.
"""

import math

import mpmath
import numpy as np
import pytest

from granvisc._generated import fast as F3
from granvisc._generated import fast_d2 as F
from granvisc._generated import fast_d2_mp as Fm
from granvisc._generated import monodisperse as M3
from granvisc._generated import monodisperse_d2 as M
from granvisc._generated import monodisperse_d2_mp as Mm
from granvisc._generated import pairs as P3
from granvisc._generated import pairs_d2 as P
from granvisc._generated import pairs_d2_mp as Q


D = 2  # the dimension of the generated modules under test


# ------------------------------------------------------------------------------ quadrature helpers
def _gl(n, a, b):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def _hemisphere_rule(d, n=24):
    """Points sigma (rows) and weights of a product Gauss rule on the hemisphere sigma_1 > 0 of S^{d-1}.

    Polar axis e_1 (= g-hat): d = 2 sigma = (cos t, sin t), t in (-pi/2, pi/2); d = 3 adds an azimuth;
    d = 4 hyperspherical angles with the measure sin^2 t sin p.  The integrands are trigonometric
    polynomials of low degree, for which 24 Gauss points per angle are exact to rounding.
    """
    if d == 2:
        t, w = _gl(n, -np.pi / 2, np.pi / 2)
        return np.stack([np.cos(t), np.sin(t)], 1), w
    t, wt = _gl(n, 0, np.pi / 2)
    if d == 3:
        p, wp = _gl(n, 0, 2 * np.pi)
        T, Pp = np.meshgrid(t, p, indexing="ij")
        W = np.outer(wt * np.sin(t), wp)
        s = np.stack([np.cos(T), np.sin(T) * np.cos(Pp), np.sin(T) * np.sin(Pp)], -1)
        return s.reshape(-1, 3), W.ravel()
    assert d == 4
    p, wp = _gl(n, 0, np.pi)
    r, wr = _gl(n, 0, 2 * np.pi)
    T, Pp, Rr = np.meshgrid(t, p, r, indexing="ij")
    W = (wt * np.sin(t) ** 2)[:, None, None] * (wp * np.sin(p))[None, :, None] * wr[None, None, :]
    st, sp_ = np.sin(T), np.sin(Pp)
    s = np.stack([np.cos(T), st * np.cos(Pp), st * sp_ * np.cos(Rr), st * sp_ * np.sin(Rr)], -1)
    return s.reshape(-1, 4), W.ravel()


def _sphere_rule(d, n=24):
    """The whole sphere S^{d-1}: the hemisphere rule and its mirror image."""
    s, w = _hemisphere_rule(d, n)
    return np.concatenate([s, -s]), np.concatenate([w, w])


# ------------------------------------------------------------------------------ building blocks
@pytest.mark.sympy
@pytest.mark.parametrize("d", [2, 3, 4])
@pytest.mark.parametrize("n,R", [(0, 0), (1, 0), (4, 0), (0, 2), (1, 2), (2, 3), (3, 2), (1, 4), (4, 1)])
def test_hemisphere_generating_against_quadrature(d, n, R):
    """H_{n,R}(k) in d dimensions at a random vector k, against a product Gauss rule on the hemisphere."""
    from derivations import dimension as Dm

    rng = np.random.default_rng(1000 * d + 10 * n + R)
    k = rng.normal(size=d)
    s, w = _hemisphere_rule(d)
    num = np.sum(w * s[:, 0] ** n * (s @ k) ** R)
    H = float(Dm.hemisphere_generating(n, R, d).subs({Dm.KPAR: k[0], Dm.KPERP2: float(k @ k - k[0] ** 2)}))
    # Gauss rules exact for these trigonometric polynomials: only rounding (1e-15) remains; 1e-12 leaves room
    assert H == pytest.approx(num, rel=1e-12, abs=1e-13)
    if R == 0:
        assert float(Dm.hemisphere_scalar_moment(n, d)) == pytest.approx(num, rel=1e-12)


@pytest.mark.sympy
def test_hemisphere_closed_form_is_the_3d_engine():
    """At d = 3 the closed form equals the SymPy-integrated generating integral exactly, and the symbolic-d
    form reduces to the integer-d one at d = 2, 3, 4."""
    import sympy as sp

    from derivations import angular
    from derivations import dimension as Dm

    dd = sp.Symbol("d", positive=True)
    for n in range(7):
        for R in range(7):
            assert sp.expand(Dm.hemisphere_generating(n, R, 3) - angular.generating_integral(n, R)) == 0
    for n, R in [(0, 0), (1, 2), (2, 3), (3, 4)]:
        sym = Dm.hemisphere_generating(n, R, dd)
        for d in (2, 3, 4):
            assert sp.simplify(sp.gammasimp(sym.subs(dd, d)) - Dm.hemisphere_generating(n, R, d)) == 0
    assert Dm.hemisphere_scalar_moment(5, 3) == sp.Rational(2, 6) * sp.pi  # 2 pi / (n + 1)


@pytest.mark.sympy
@pytest.mark.parametrize("d", [2, 3, 4])
def test_sphere_monomial_against_quadrature(d):
    from derivations import dimension as Dm

    s, w = _sphere_rule(d)
    for ls in [(0,) * d, (2,) + (0,) * (d - 1), (2, 2) + (0,) * (d - 2), (4, 2) + (0,) * (d - 2), (2,) * d, (1,) + (0,) * (d - 1)]:
        num = np.sum(w * np.prod(s ** np.array(ls), axis=1))
        # exact Gauss rule for trigonometric polynomials: rounding only
        assert float(Dm.sphere_monomial(ls)) == pytest.approx(num, rel=1e-12, abs=1e-13)
    assert float(Dm.solid_angle(d)) == pytest.approx(np.sum(w), rel=1e-12)


@pytest.mark.sympy
@pytest.mark.parametrize("d", [2, 3, 4])
def test_gaussian_moments_against_quadrature(d):
    """y-moments, radial moments and isotropic Maxwellian moments (mpmath.quad at 30 digits)."""
    from derivations import dimension as Dm

    with mpmath.workdps(30):
        B, lam, b = mpmath.mpf("0.7"), mpmath.mpf("1.9"), mpmath.mpf("1.3")
        for k in range(4):
            num = mpmath.quad(lambda y, k=k: y ** (2 * k) * mpmath.exp(-(y**2) / B), [-mpmath.inf, mpmath.inf])
            assert float(Dm.gaussian_moment_1d(k, 0.7)) == pytest.approx(float(num), rel=1e-13)
        for q in range(6):
            num = mpmath.quad(lambda g, q=q: g**q * mpmath.exp(-lam * g**2), [0, mpmath.inf])
            assert float(Dm.gaussian_radial(q, 1.9)) == pytest.approx(float(num), rel=1e-13)
        omega = float(Dm.solid_angle(d))
        for p in (0, 2, 4, 1):
            # (b/pi)^{d/2} Omega_d int_0^inf V^{p+d-1} e^{-bV^2} dV
            num = (b / mpmath.pi) ** (mpmath.mpf(d) / 2) * omega * mpmath.quad(
                lambda v, p=p: v ** (p + d - 1) * mpmath.exp(-b * v * v), [0, mpmath.inf])
            assert float(Dm.gaussian_isotropic_moment(p, 1.3, d)) == pytest.approx(float(num), rel=1e-13)
    # the disk and sphere volumes of the contract, and N_d of the shear projection
    assert float(Dm.ball_volume(2)) == pytest.approx(math.pi / 4, rel=1e-15)
    assert float(Dm.ball_volume(3)) == pytest.approx(math.pi / 6, rel=1e-15)
    assert [int(Dm.traceless_norm(k)) for k in (2, 3)] == [2, 5]


@pytest.mark.sympy
@pytest.mark.parametrize("d", [2, 3, 4])
def test_sonine_fourth_moment_in_d_dimensions(d):
    """<V^4> of the d-dimensional first-Sonine distribution: d(d+2)/(4 b^2) (1 + c/2) (so c = 2 a_2)."""
    import sympy as sp

    from derivations import homogeneous as H
    from derivations.symbols import b1, c1

    got = H.fourth_moment_of_sonine(d)
    assert sp.simplify(got - sp.Rational(d * (d + 2), 4) / b1**2 * (1 + c1 / 2)) == 0


@pytest.mark.sympy
def test_d3_engine_is_the_module_api():
    """The 3-d names of derivations.gaussian / collision are the d = 3 engine (what the 3-d code was derived with)."""
    from derivations import collision as C
    from derivations import gaussian as gs

    assert gs.R is gs.space(3).R and gs.V1 is gs.space(3).V1
    assert C.engine(3).SG == C.SG
    assert gs.space(2).R.ngens == gs.R.ngens - 2


# ------------------------------------------------------------------------------ interface
@pytest.mark.parametrize("pair", [(P, P3), (F, F3), (M, M3)])
def test_d2_modules_have_the_3d_interface(pair):
    """Same functions, argument lists and OUTPUTS as the 3-d modules (the kernel calls either the same way)."""
    m2, m3 = pair
    assert m2.__all__ == m3.__all__
    assert m2.OUTPUTS == m3.OUTPUTS
    for name in m3.__all__:
        c2, c3 = getattr(m2, name).__code__, getattr(m3, name).__code__
        assert c2.co_varnames[: c2.co_argcount] == c3.co_varnames[: c3.co_argcount], name


# ------------------------------------------------------------------------------ Monte Carlo of the definitions
# The d = 2 pair functions against a planar Monte Carlo of their defining integrals: the d-parametrized
# tests of tests/derivations/test_monte_carlo.py (test_cooling_and_fourth_moment_terms_equal_the_monte_carlo,
# test_tau_and_lambda_equal_the_monte_carlo, test_collisional_transfer_terms_equal_the_monte_carlo, ids d2-*).  The parameter sets are theirs (its first two).
PARAMS = [
    (0.7, 1.9, 0.35, 0.8),
    (1.3, 0.6, 0.65, 0.55),
]


# ------------------------------------------------------------------------------ cumulant terms, exactly
# In d dimensions the Sonine weight of species k is
# (c_k/4)(b^2V^4 - (d+2) bV^2 + d(d+2)/4) e^{-bV^2} = (c_k/4)(b^2 d^2/db^2 + (d+2) b d/db + d(d+2)/4) e^{-bV^2};
# for K = (b/pi)^{d/2} I(b) the c_k coefficient is (b/pi)^{d/2} (1/4)(b^2 I'' + (d+2) b I' + d(d+2) I/4),
# evaluated with mpmath's numerical derivatives of the c = 0 term at 30 digits.
def _sonine_operator(K, b):
    h = mpmath.mpf(D) / 2

    def I(bb):
        return K(bb) / bb**h

    return b**h * (b * b * mpmath.diff(I, b, 2) + (D + 2) * b * mpmath.diff(I, b, 1) + mpmath.mpf(D * (D + 2)) / 4 * I(b)) / 4


def _cases():
    z = lambda bi, bj, m, a: Q.cooling_rate_pair(bi, bj, m, a)  # noqa: E731
    kk = lambda bi: (2 * bi) ** 2 / (2 * D * (D + 2))  # noqa: E731

    def W(bi, bj, m, a):  # the fourth-moment integral, undone from the cumulant-equation term
        e, zz = Q.cumulant_equation_pair(bi, bj, m, a), z(bi, bj, m, a)
        return ((e[0] - zz[0]) / kk(bi), (e[1] - zz[0] / 2 - zz[1]) / kk(bi), (e[2] - zz[2]) / kk(bi))

    return {
        "cooling_rate_pair": (z, lambda bi, m: -2 * bi / D),
        "fourth moment": (W, lambda bi, m: mpmath.mpf(1)),
        "tau_first_slot_pair": (Q.tau_first_slot_pair, lambda bi, m: -4 * bi**2),
        "tau_second_slot_pair": (Q.tau_second_slot_pair, lambda bi, m: -4 * bi**2 * m / (1 - m)),
        "collisional_viscosity_pair[bulk]": (lambda bi, bj, m, a: Q.collisional_viscosity_pair(bi, bj, m, a)[2:],
                                             lambda bi, m: mpmath.mpf(-1) / 2),
    }


@pytest.mark.parametrize("name", sorted(_cases()))
@pytest.mark.parametrize("k", range(len(PARAMS)))
def test_cumulant_terms_are_the_sonine_operator(name, k):
    fn, pre = _cases()[name]
    with mpmath.workdps(30):
        bi, bj, m, a = (mpmath.mpf(v) for v in PARAMS[k])
        val = fn(bi, bj, m, a)
        # 30-digit arithmetic, numerical derivatives good to ~1e-20: 1e-12 is far above both
        if name not in ("tau_first_slot_pair", "collisional_viscosity_pair[bulk]"):
            want_i = pre(bi, m) * _sonine_operator(lambda b: fn(b, bj, m, a)[0] / pre(b, m), bi)
            assert float(val[1]) == pytest.approx(float(want_i), rel=1e-12, abs=1e-14)
        if name != "tau_second_slot_pair":
            want_j = _sonine_operator(lambda b: fn(bi, b, m, a)[0], bj)
            assert float(val[2]) == pytest.approx(float(want_j), rel=1e-12, abs=1e-14)


# ------------------------------------------------------------------------------ renderings and combinations
def _fast_args(b_i, b_j, mu_ji, alpha):
    mu_ij = 1 - mu_ji
    return (b_i, b_j, mu_ji, alpha, mu_ij, mu_ij * b_j - mu_ji * b_i, math.sqrt(b_i), math.sqrt(b_j), math.sqrt(b_i + b_j))


def _self_args(b, alpha):
    return (b, alpha, math.sqrt(b))


def _as_tuple(x):
    return x if isinstance(x, tuple) else (x,)


@pytest.mark.parametrize("mod,mp_mod", [(P, Q), (F, Fm), (M, Mm)])
def test_float_and_mpmath_renderings_agree(mod, mp_mod):
    """Float code against its 50-digit twin at generic points: rounding only (1e-13 relative).

    Points away from the elastic, equal-temperature limit, where no output is a small difference.
    """
    rng = np.random.default_rng(7)
    with mpmath.workdps(50):
        for name in mod.__all__:
            fn, fm = getattr(mod, name), getattr(mp_mod, name)
            for _ in range(4):
                bi, bj, mu, al = rng.uniform(0.3, 2.5), rng.uniform(0.3, 2.5), rng.uniform(0.1, 0.9), rng.uniform(0.2, 0.95)
                nargs = fn.__code__.co_argcount
                if mod is M:
                    args = (al, 0.3, 1.9, float(rng.choice([0.0, 1.0])), 0.05)[:nargs]
                    if name == "reduced_cooling_rate":
                        args = (al, 1.9, 0.05)
                elif name.endswith("_self"):
                    args = _self_args(bi, al)
                elif mod is F:
                    args = _fast_args(bi, bj, mu, al)
                else:
                    args = (bi, bj, mu, al)
                x, y = _as_tuple(fn(*args)), _as_tuple(fm(*[mpmath.mpf(v) for v in args]))
                assert len(x) == len(y)
                for u, v in zip(x, y):
                    # a few hundred float operations: relative rounding ~1e-15, 1e-13 leaves room
                    assert abs(u - float(v)) <= 1e-13 * abs(float(v)) + 1e-15, (name, args)


def test_fast_functions_are_the_pair_functions():
    """The combined d = 2 functions against the d = 2 pair functions (same derivations, rewritten)."""
    rng = np.random.default_rng(8)
    for _ in range(5):
        bi, bj, mu, al = rng.uniform(0.3, 2.5), rng.uniform(0.3, 2.5), rng.uniform(0.1, 0.9), rng.uniform(0.2, 0.95)
        fa = _fast_args(bi, bj, mu, al)
        z, e = P.cooling_rate_pair(bi, bj, mu, al), P.cumulant_equation_pair(bi, bj, mu, al)
        ta, tb = P.tau_first_slot_pair(bi, bj, mu, al), P.tau_second_slot_pair(bi, bj, mu, al)
        lam, pres = P.lambda_pair(bi, bj, mu, al), P.pressure_pair(bi, bj, mu, al)
        cv = P.collisional_viscosity_pair(bi, bj, mu, al)
        # float rewritings (Horner in A, (delta, D) forms) of the same expressions: 1e-12 relative
        approx = lambda v: pytest.approx(v, rel=1e-12, abs=1e-13)  # noqa: E731
        assert F.cooling_maxwell_pair(*fa) == approx(z[0])
        assert F.homogeneous_pair(*fa) == approx(tuple(z) + tuple(e))
        assert F.viscosity_pair(*fa) == approx((ta[0], ta[2], tb[0], tb[1], lam) + tuple(cv) + (pres,))
        assert F.kinetic_pair(*fa) == approx((ta[0], ta[2], tb[0], tb[1], lam))
        # self collisions: b_j = b_i, mu_ji = 1/2, c_j = c_i
        sa = _self_args(bi, al)
        zs, es = P.cooling_rate_pair(bi, bi, 0.5, al), P.cumulant_equation_pair(bi, bi, 0.5, al)
        tas, tbs = P.tau_first_slot_pair(bi, bi, 0.5, al), P.tau_second_slot_pair(bi, bi, 0.5, al)
        cvs = P.collisional_viscosity_pair(bi, bi, 0.5, al)
        assert F.cooling_maxwell_self(*sa) == approx(zs[0])
        assert F.homogeneous_self(*sa) == approx((zs[0], zs[1] + zs[2], es[0], es[1] + es[2]))
        want = (tas[0] + tbs[0], tas[2] + tbs[1], P.lambda_pair(bi, bi, 0.5, al), cvs[0] + cvs[1], cvs[2],
                cvs[3] + cvs[4], P.pressure_pair(bi, bi, 0.5, al))
        assert F.viscosity_self(*sa) == approx(want)
        assert F.kinetic_self(*sa) == approx(want[:3])


# ------------------------------------------------------------------------------ one species, the literature
def _a2(alpha, d):
    """a_2(alpha) of the homogeneous cooling state, first Sonine (van Noije & Ernst, Granular Matter 1, 57 (1998))."""
    return 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * (1 - alpha) * alpha**2)


def _eta0_in_our_units(d):
    """eta_0 (dilute elastic, first Sonine) = (d+2) Gamma(d/2) sqrt(mT) / (8 pi^{(d-1)/2} sigma^{d-1}),
    in the reduced units nu eta/(nT), nu = sqrt(pi) n sigma^{d-1} v0, v0 = sqrt(4T/m):
    (d+2) Gamma(d/2) / (4 pi^{(d-2)/2}) (5/8 for spheres, 1 for disks)."""
    return (d + 2) * math.gamma(d / 2) / (4 * math.pi ** ((d - 2) / 2))


def _dilute_literature(alpha, d):
    """(a_2, zeta*, eta*) of one dilute species, first Sonine, free cooling, in the library's reduced units.

    Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998) / Garzo, Santos & Montanero, Physica A 376, 94 (2007),
    in units of nu_0 = p/eta_0: zeta*_0 = (d+2)/(4d) (1-alpha^2)(1 + 3 a_2/16),
    nu*_eta = 3/(4d) (1 - alpha + 2d/3)(1+alpha)(1 - a_2/32), eta*_0 = 1/(nu*_eta - zeta*_0/2).
    Converted: zeta/nu = zeta*_0 nu_0/nu = zeta*_0 / eta0*, eta nu/(nT) = eta*_0 eta0* (eta0* of _eta0_in_our_units).
    """
    a2 = _a2(alpha, d)
    z0 = (d + 2) / (4 * d) * (1 - alpha**2) * (1 + 3 * a2 / 16)
    nu_eta = 3 / (4 * d) * (1 - alpha + 2 * d / 3) * (1 + alpha) * (1 - a2 / 32)
    e0 = _eta0_in_our_units(d)
    return a2, z0 / e0, e0 / (nu_eta - z0 / 2)


@pytest.mark.parametrize("d,mod", [(2, M), (3, M3)])
@pytest.mark.parametrize("alpha", [1.0, 0.95, 0.8, 0.6, 0.3, 0.1])
def test_dilute_one_species_against_the_literature(d, mod, alpha):
    a2, zeta, eta = _dilute_literature(alpha, d)
    c = mod.cumulant(alpha)
    # the same rational functions evaluated two ways: rounding only
    assert c / 2 == pytest.approx(a2, rel=1e-12, abs=1e-15)
    assert mod.reduced_cooling_rate(alpha, 1.0, c) == pytest.approx(zeta, rel=1e-12, abs=1e-15)
    got = mod.reduced_viscosity(alpha, 0.0, 1.0, 0.0, c)
    assert got[0] == pytest.approx(eta, rel=1e-12)
    assert got[2] == 0.0 and got[3] == 1.0  # no collisional transfer at phi = 0


def test_dilute_elastic_disks_first_sonine_is_one():
    """The contract: with nu = sqrt(pi) n sigma v0 the dilute elastic first-Sonine eta* of disks is exactly 1."""
    assert M.reduced_viscosity(1.0, 0.0, 1.0, 0.0, 0.0)[0] == pytest.approx(1.0, rel=1e-15)
    assert M.cumulant(1.0) == 0.0


@pytest.mark.parametrize("phi,chi", [(0.05, 1.1), (0.3, 2.2), (0.6, 5.0)])
def test_dense_elastic_disks_are_gass(phi, chi):
    """Enskog viscosity of elastic disks, first Sonine (Gass, J. Chem. Phys. 54, 1898 (1971)):
    eta/eta_0 = 1/chi + 2 phi + (1 + 8/pi) chi phi^2, and the pressure p/(nT) = 1 + 2 phi chi."""
    eta, eta_k, _, p = M.reduced_viscosity(1.0, phi, chi, 0.0, 0.0)
    assert eta == pytest.approx(1 / chi + 2 * phi + (1 + 8 / math.pi) * chi * phi**2, rel=1e-13)  # rounding only
    assert eta_k == pytest.approx((1 + phi * chi) / chi, rel=1e-13)  # kinetic part (1 + phi chi)/chi
    assert p == pytest.approx(1 + 2 * phi * chi, rel=1e-14)


@pytest.mark.parametrize("alpha", [0.9, 0.5])
def test_inelastic_disk_pressure_is_jenkins_richman(alpha):
    """p/(nT) = 1 + (1 + alpha) phi chi for inelastic disks (Jenkins & Richman, Phys. Fluids 28, 3485 (1985))."""
    c = M.cumulant(alpha)
    assert M.reduced_viscosity(alpha, 0.25, 1.7, 0.0, c)[3] == pytest.approx(1 + (1 + alpha) * 0.25 * 1.7, rel=1e-14)


# ------------------------------------------------------------------------------ symbolic d
@pytest.mark.sympy
@pytest.mark.parametrize("dim", [2, 3, pytest.param(4, marks=pytest.mark.slow)])
def test_symbolic_d_route_equals_the_component_engine(dim):
    """Every first-Sonine pair core derived once for symbolic d (scalar invariants, derivations.symbolic_d)
    equals the component engine (which generates pairs*.py / fast*.py) exactly at d = 2, 3 (and 4)."""
    import sympy as sp

    from derivations import symbolic_d as S

    sym, eng = S.symbolic_results(), S.engine_results(dim)
    assert sorted(sym) == sorted(eng)
    for name in sym:
        assert len(sym[name]) == len(eng[name])
        for k, (a, b) in enumerate(zip(sym[name], eng[name])):
            assert sp.simplify(S.at(a, dim) - b) == 0, (dim, name, k)
    # not vacuous: the cores are nonzero
    assert sp.simplify(S.at(sym["tau_first_slot_pair"][0], dim)) != 0


@pytest.mark.sympy
def test_symbolic_d_one_species_identities():
    """Dilute, one species, first Sonine, free cooling, for symbolic d: the derived c/2, zeta*, eta* are
    identically the literature forms (a_2 of van Noije & Ernst 1998; zeta*, nu*_eta of Brey, Dufty, Kim &
    Santos 1998, converted to the library's units), and p* = 1 + 2^{d-2}(1+alpha) phi chi."""
    import sympy as sp

    from derivations import symbolic_d as S

    cval, zeta, eta, p, (phi, chi, kappa, c) = S.monodisperse()
    d, al = S.d, S.alpha
    a2 = 16 * (1 - al) * (1 - 2 * al**2) / (9 + 24 * d - al * (41 - 8 * d) + 30 * (1 - al) * al**2)
    assert sp.simplify(cval / 2 - a2) == 0
    e0 = (d + 2) * sp.gamma(d / 2) / (4 * sp.pi ** ((d - 2) / 2))  # eta_0 in nu eta/(nT)
    z_lit = (d + 2) / (4 * d) * (1 - al**2) * (1 + sp.Rational(3, 16) * c / 2)  # zeta/nu_0, a_2 = c/2
    nu_eta = sp.Rational(3, 4) / d * (1 - al + 2 * d / 3) * (1 + al) * (1 - c / 2 / 32)
    assert sp.simplify(sp.gammasimp(zeta.subs(chi, 1) - z_lit / e0)) == 0
    assert sp.simplify(sp.gammasimp(eta.subs({phi: 0, chi: 1, kappa: 0}) - e0 / (nu_eta - z_lit / 2))) == 0
    assert sp.simplify(sp.gammasimp(p - 1 - 2 ** (d - 2) * (1 + al) * phi * chi)) == 0
    # dense elastic disks: Gass's Enskog viscosity (see test_dense_elastic_disks_are_gass)
    gass = e0.subs(d, 2) * (1 / chi + 2 * phi + (1 + 8 / sp.pi) * chi * phi**2)
    assert sp.simplify(sp.gammasimp(S.at(eta.subs({al: 1, c: 0, kappa: 0}) / S.PREFACTOR, 2) - gass)) == 0


@pytest.mark.parametrize("b_i,mu_ji", [(0.8, 0.3), (1.7, 0.77)])
@pytest.mark.parametrize("delta", [1e-3, 1e-7, 1e-11])
def test_fast_d2_is_stable_near_the_elastic_equal_temperature_limit(b_i, mu_ji, delta):
    """Near alpha = 1, T_i = T_j the c = 0 cooling and cumulant terms are small differences; the float
    (delta, D) forms of fast_d2 against the plain derived forms of pairs_d2_mp at 50 digits (the plain
    float forms of pairs_d2 lose up to 6e-6 relative at delta = 1e-11, 1e-10 at 1e-7; fast_d2 stays at 1e-15)."""
    with mpmath.workdps(50):
        # equal temperatures up to a relative offset delta: b_j = (mu_ji/mu_ij) b_i (1 + delta), alpha = 1 - delta;
        # D = mu_ij b_j - mu_ji b_i from the float inputs exactly (the caller computes it from T_i - T_j)
        mu_ij = 1 - mpmath.mpf(mu_ji)
        bj = float(mpmath.mpf(mu_ji) / mu_ij * b_i * (1 + mpmath.mpf(delta)))
        al = float(1 - mpmath.mpf(delta))
        D_ = float(mu_ij * bj - mpmath.mpf(mu_ji) * b_i)
        args = (b_i, bj, mu_ji, al, float(mu_ij), D_, math.sqrt(b_i), math.sqrt(bj), math.sqrt(b_i + bj))
        got = F.homogeneous_pair(*args)
        # the exact values at the rounded float inputs (alpha, b_j, D as passed)
        ex = [mpmath.mpf(v) for v in args[:4]]
        want = tuple(Q.cooling_rate_pair(*ex)) + tuple(Q.cumulant_equation_pair(*ex))
        for k in (0, 3):  # z0 and e0, the two that vanish in the limit
            # the stable form keeps ~15 digits though z0, e0 ~ delta; 1e-13 is 100 roundings
            assert abs(got[k] - float(want[k])) <= 1e-13 * abs(float(want[k])), (k, got[k], float(want[k]))


@pytest.mark.sympy
def test_generated_d2_functions_equal_their_derivations():
    """Every generated d = 2 float function, at random points, against its derived SymPy expression (30 digits).

    The printers and rewritings (Horner in A, the (delta, D) forms, caller-supplied roots) at d = 2;
    1e-12 relative is rounding of the float code far from any cancellation.
    """
    import importlib

    import sympy as sp

    from derivations import emit_kernel
    from derivations.symbols import alpha, b1, b2, mu

    rng = np.random.default_rng(15)
    mods = {"pairs_d2": emit_kernel.pair_functions, "fast_d2": emit_kernel.fast_functions,
            "monodisperse_d2": emit_kernel.monodisperse_functions}
    for modname, make in mods.items():
        gen = importlib.import_module(f"granvisc._generated.{modname}")
        for fn in make(2):
            for _ in range(3):
                vals = {sym: float(rng.uniform(0.2, 3.0)) for sym, _ in fn.args}
                vals[alpha] = float(rng.uniform(0.3, 0.99))
                if mu in vals:
                    vals[mu] = float(rng.uniform(0.1, 0.9))
                for sym, name in fn.args:
                    if name == "mu_ij":
                        vals[sym] = 1 - vals[mu]
                    if name == "D":
                        vals[sym] = (1 - vals[mu]) * vals[b2] - vals[mu] * vals[b1]
                    if name == "kappa":  # xi/zeta: 1 driven, 0 free
                        vals[sym] = float(rng.choice([0.0, 1.0]))
                args = [vals[sym] for sym, _ in fn.args]
                args += [float(sp.sqrt(base.subs(vals)).evalf(30)) for base, _ in fn.roots]
                got = _as_tuple(getattr(gen, fn.name)(*args))
                src = fn.source if fn.source is not None else fn.outputs
                assert len(got) == len(src) == len(gen.OUTPUTS[fn.name])
                for k, (g, e) in enumerate(zip(got, src)):
                    want = float(sp.sympify(e).subs(vals).evalf(30))
                    assert abs(g - want) <= 1e-12 * abs(want) + 1e-14, (modname, fn.name, k, g, want)


def _enskog_literature(alpha, phi, chi, d, c):
    """(eta_k*, eta*) of one dense species, first Sonine, free cooling, in the library's units.

    The d-dimensional Enskog forms (Garzo & Dufty, PRE 59, 5895 (1999) for d = 3; written for any d in
    Garzo & Montanero, Physica A 313, 336 (2002)), in units of eta_0 with a_2 = c/2:
    eta_k* = [1 - 2^{d-2}/(d+2) (1+alpha)(1-3alpha) phi chi] / (nu*_eta - zeta*/2),
    eta* = eta_k* [1 + 2^{d-1}/(d+2) phi chi (1+alpha)] + d/(d+2) gamma*,
    gamma* = 2^{2d+1}/(pi (d+2)) phi^2 chi (1+alpha)(1 - a_2/16), nu*_eta and zeta* those of
    _dilute_literature times chi.
    """
    a2 = c / 2
    z = chi * (d + 2) / (4 * d) * (1 - alpha**2) * (1 + 3 * a2 / 16)
    nu = chi * 3 / (4 * d) * (1 - alpha + 2 * d / 3) * (1 + alpha) * (1 - a2 / 32)
    ek = (1 - 2 ** (d - 2) / (d + 2) * (1 + alpha) * (1 - 3 * alpha) * phi * chi) / (nu - z / 2)
    gam = 2 ** (2 * d + 1) / (math.pi * (d + 2)) * phi**2 * chi * (1 + alpha) * (1 - a2 / 16)
    e = ek * (1 + 2 ** (d - 1) / (d + 2) * phi * chi * (1 + alpha)) + d / (d + 2) * gam
    e0 = _eta0_in_our_units(d)
    return e0 * ek, e0 * e


@pytest.mark.parametrize("d,mod", [(2, M), (3, M3)])
@pytest.mark.parametrize("alpha,phi,chi", [(1.0, 0.3, 2.0), (0.8, 0.2, 1.5), (0.5, 0.4, 3.0), (0.2, 0.1, 1.2)])
def test_dense_one_species_against_the_d_dimensional_enskog_forms(d, mod, alpha, phi, chi):
    c = mod.cumulant(alpha)
    got = mod.reduced_viscosity(alpha, phi, chi, 0.0, c)
    ek, e = _enskog_literature(alpha, phi, chi, d, c)
    # the same rational functions evaluated two ways: rounding only
    assert got[1] == pytest.approx(ek, rel=1e-12)
    assert got[0] == pytest.approx(e, rel=1e-12)

