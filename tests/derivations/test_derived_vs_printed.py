"""Each derived closed form against the one printed in the seed paper: simplify(derived - printed) == 0.

The derivations (``derivations/``) integrate the defining integrals; the
printed forms (``derivations/printed.py``) are transcribed from the paper.  A
non-zero difference is either an error in our derivation or a misprint/OCR
loss in the paper; the known ones are asserted here *as disagreements* and
recorded in ``derivations/NOTES.md``.
"""

import pytest

sp = pytest.importorskip("sympy")

from derivations import homogeneous as H  # noqa: E402
from derivations import monodisperse as Mo  # noqa: E402
from derivations import printed as Pr  # noqa: E402
from derivations import viscosity as V  # noqa: E402
from derivations.binary import ALPHA, CHI, M, N, T, for_pair, linear, sigma  # noqa: E402
from derivations.symbols import alpha, c1, c2, m1, m2  # noqa: E402

pytestmark = pytest.mark.sympy

PAIRS = [(1, 2), (2, 1), (1, 1), (2, 2)]


def same(a, b):
    return sp.simplify(a - b) == 0


def per_frequency(core, i, j, power=2):
    return N[j] * sigma(i, j) ** power * CHI[(i, j)] * for_pair(core, i, j)


@pytest.mark.parametrize("i,j", PAIRS)
def test_maxwellian_cooling_rate_equals_the_notes_form(i, j):
    """(35): zeta_i pair term at c = 0 equals the Maxwellian form of the notes (GD 1999; not printed in the seed)."""
    z = for_pair(linear(H.cooling_rate_pair()), i, j).subs({c1: 0, c2: 0})
    assert same(N[j] * sigma(i, j) ** 2 * CHI[(i, j)] * z, Pr.zeta_maxwell(i, j))


def test_eq43_fourth_moment_fixes_the_cumulant_normalisation():
    """<V^4> of (43) is 15 (T/m)^2 (1 + c/2) (normalisation of the cumulant)."""
    b = sp.Symbol("b_1", positive=True)
    assert same(H.fourth_moment_of_sonine(), sp.Rational(15, 4) / b**2 * (1 + c1 / 2))


@pytest.mark.parametrize("i,j", PAIRS)
def test_C6_lambda_equals_the_printed_form(i, j):
    """(C6): the derived Lambda~_ij pair term equals the printed form."""
    lam = for_pair(linear(V.lambda_pair()), i, j)
    assert same(N[j] * sigma(i, j) ** 3 * CHI[(i, j)] * lam / T[i], Pr.C6_lambda(i, j))


def test_C6_has_no_cumulants():
    """(C6): the derived Lambda~_ij has no c_i, c_j terms (the second moments of (43) are Maxwellian)."""
    _, di, dj = V.lambda_pair()
    assert di == 0 and dj == 0


@pytest.mark.parametrize("i", [1, 2])
def test_C7_self_collision_tau_equals_the_printed_form(i):
    """(C7): the self-collision term of tau_ii (both slots, j = i) equals the printed form."""
    self_part = per_frequency(linear(V.tau_first_slot_pair()) + linear(V.tau_second_slot_pair()), i, i)
    assert same(self_part, Pr.C7_tau_self(i))


@pytest.mark.parametrize("i,j", [(1, 2), (2, 1)])
def test_C7_cross_collision_tau_equals_the_printed_form(i, j):
    """(C7): the cross-collision term of tau_ii (first slot, j != i) equals the printed form."""
    assert same(per_frequency(linear(V.tau_first_slot_pair()), i, j), Pr.C7_tau_cross(i, j))


@pytest.mark.parametrize("i,j", [(1, 2), (2, 1)])
def test_C8_tau_equals_the_printed_form(i, j):
    """(C8): the derived tau_ij (second slot, i != j) equals the printed form."""
    assert same(per_frequency(linear(V.tau_second_slot_pair()), i, j), Pr.C8_tau(i, j))


def test_C14_C16_contact_averages_equal_the_printed_forms():
    """(C14)-(C16): the derived A_ij = int f_i f_j g equals the printed A_12, A_21 and A_ii."""
    A = linear(V.contact_average_pair())
    assert same(N[1] * N[2] * for_pair(A, 1, 2), Pr.C14_A(1, 2))
    assert same(N[1] * N[2] * for_pair(A, 2, 1), Pr.C14_A(2, 1))
    for i in (1, 2):
        assert same(N[i] ** 2 * for_pair(A, i, i), Pr.C15_A(i))


def test_eq36_pressure_equals_the_printed_form():
    """(36): the pressure from the derived collisional transfer equals the printed form."""
    pc = linear(V.pressure_pair())
    p = N[1] * T[1] + N[2] * T[2] + sum(
        M[i] * M[j] / (M[i] + M[j]) * (1 + ALPHA[(i, j)]) * CHI[(i, j)] * sigma(i, j) ** 3 * N[i] * N[j] * for_pair(pc, i, j)
        for i in (1, 2)
        for j in (1, 2)
    )
    assert same(p, Pr.eq36_pressure())


def test_eq50_collisional_viscosity_equals_the_printed_form():
    """(50): the derived collisional viscosity eta^c equals the printed form."""
    ec = V.collisional_viscosity_pair()
    e1, e2 = sp.symbols("eta1 eta2")
    E = {1: e1, 2: e2}
    total = 0
    for i in (1, 2):
        for j in (1, 2):
            pre = CHI[(i, j)] * sigma(i, j) ** 3 * (1 + ALPHA[(i, j)])
            total += pre * N[j] * for_pair(linear(ec["eta_i"]), i, j) * E[i]
            total += pre * N[i] * for_pair(linear(ec["eta_j"]), i, j) * E[j]
            total += M[i] * M[j] / (M[i] + M[j]) * pre * sigma(i, j) * N[i] * N[j] * for_pair(linear(ec["bulk"]), i, j)
    assert same(total, Pr.eq50_eta_c(E))


# ------------------------------------------------------------------ elastic limits
def _elastic(expr):
    Tg = sp.Symbol("T", positive=True)
    return expr.subs({T[1]: Tg, T[2]: Tg, c1: 0, c2: 0}).subs({ALPHA[(1, 1)]: 1, ALPHA[(1, 2)]: 1, ALPHA[(2, 2)]: 1}), Tg


@pytest.mark.parametrize("i,j", [(1, 1), (1, 2), (2, 1), (2, 2)])
def test_eq53_elastic_tau_equals_the_printed_form(i, j):
    """(53): the derived tau_ij at alpha = 1, c = 0, T_i = T equals the printed elastic form."""
    ta, tb = linear(V.tau_first_slot_pair()), linear(V.tau_second_slot_pair())
    if i == j:
        k = 3 - i
        d = per_frequency(ta + tb, i, i) + per_frequency(ta, i, k)
    else:
        d = per_frequency(tb, i, j)
    d, Tg = _elastic(d)
    assert same(d, Pr.eq53_tau_elastic(i, j, Tg))


@pytest.mark.parametrize("i,j", PAIRS)
def test_eq54_elastic_lambda_equals_the_printed_form(i, j):
    """(54): the derived Lambda~_ij at alpha = 1, T_i = T equals the printed elastic form."""
    d, Tg = _elastic(N[j] * sigma(i, j) ** 3 * CHI[(i, j)] * for_pair(linear(V.lambda_pair()), i, j) / T[i])
    assert same(d, Pr.eq54_lambda_elastic(i, j, Tg))


# ------------------------------------------------------------------- one species
def test_eq56_cumulant_equals_the_printed_form():
    """(56): the derived one-species cumulant c(alpha) equals the printed form."""
    assert same(Mo.cumulant(), Pr.eq56_c(alpha))


def _reduced(expr, n, s, nu):
    return (nu * expr / n).subs({n: 6 * Mo.phi / (sp.pi * s**3)})


def test_eq55_cooling_rate_has_chi():
    """The derived one-species cooling rate carries chi; (55) as printed does not (misprint, see NOTES.md)."""
    n, s = sp.symbols("n s", positive=True)
    nu = sp.sqrt(sp.pi) * n * s**2 * 2  # (61) with m = T = 1, v0 = 2
    z = Mo.reduced_cooling_rate()
    assert same(z, Pr.eq55_zeta(n, s, 1, 1, Mo.chi, alpha, Mo.c) / nu)
    assert not same(z, Pr.eq55_zeta(n, s, 1, 1, Mo.chi, alpha, Mo.c, with_chi=False) / nu)


def test_eq57_to_59_viscosity_equals_the_printed_forms():
    """(57)-(59), (36): the derived one-species eta*, eta_k* and p* equal the printed forms."""
    n, s = sp.symbols("n s", positive=True)
    nu = sp.sqrt(sp.pi) * n * s**2 * 2
    eta, eta_k, _, p = Mo.reduced_viscosity()
    nu_eta = Pr.eq59_nu_eta(n, s, 1, 1, Mo.chi, alpha, Mo.c)
    zeta = Pr.eq55_zeta(n, s, 1, 1, Mo.chi, alpha, Mo.c)
    ek = Pr.eq58_eta_k(n, 1, nu_eta, Mo.kappa * zeta, zeta, alpha, Mo.phi, Mo.chi)
    assert same(eta_k, _reduced(ek, n, s, nu))
    assert same(eta, _reduced(Pr.eq57_eta(ek, n, s, 1, 1, Mo.chi, alpha, Mo.c, Mo.phi), n, s, nu))
    assert same(p, 1 + 2 * Mo.phi * Mo.chi * (1 + alpha))  # (36) for one species: n T (1 + 2 phi chi (1+alpha))


def test_monodisperse_forms_are_independent_of_units():
    """(55)-(56): The one-species closed forms do not depend on the choice b = 1/2 (T = m = 1) used to write them."""
    b = sp.Symbol("b", positive=True)
    eq = Mo._same_species(H.cumulant_equation_pair())
    c_free_b = sp.solve(sp.expand(eq), Mo.c)[0]
    assert same(c_free_b, Mo.cumulant())
    z = Mo.chi * Mo._same_species(H.cooling_rate_pair()) / (sp.sqrt(sp.pi) * sp.sqrt(2 / b))  # v0 = sqrt(4T/m) = sqrt(2/b)
    assert same(z, Mo.reduced_cooling_rate())


# ------------------------------------------- (C6)-(C8) against an independent route
# (C7)-(C8) are reconstructions of the most garbled lines of the OCR, made to agree with the
# derivation, so derived == printed is partly circular there.  Here the printed forms are
# evaluated numerically and compared with the deterministic cubature of the defining integrals
# (47)-(49) (tests/_cubature.py, written from the definitions, not from derivations/), with
# unequal masses, temperatures, sizes, cumulants and alpha_11 != alpha_12 != alpha_22.
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_printed_C6_to_C8_equal_the_cubature(seed):
    """(C6)-(C8): the printed Lambda~_ij and tau_ij equal a cubature of their defining integrals
    (47)-(49) at random points."""
    import numpy as np

    import _cubature as Cu
    from derivations.binary import C_, SIG
    from derivations.symbols import v0

    rng = np.random.default_rng(seed)
    val = {M[1]: rng.uniform(0.3, 3), M[2]: rng.uniform(0.3, 3), T[1]: rng.uniform(0.5, 2), T[2]: rng.uniform(0.5, 2),
           C_[1]: rng.uniform(-0.1, 0.1), C_[2]: rng.uniform(-0.1, 0.1), SIG[1]: rng.uniform(0.5, 2),
           SIG[2]: rng.uniform(0.5, 2), N[1]: rng.uniform(0.1, 1), N[2]: rng.uniform(0.1, 1), v0: 1.3}
    a = rng.uniform(0.3, 0.95, 3)
    val.update({ALPHA[(1, 1)]: a[0], ALPHA[(1, 2)]: a[1], ALPHA[(2, 2)]: a[2]})
    val.update({CHI[(1, 1)]: rng.uniform(1, 3), CHI[(1, 2)]: rng.uniform(1, 3), CHI[(2, 2)]: rng.uniform(1, 3)})
    f = {k: float(v) for k, v in val.items()}

    def num(expr):
        return float(sp.sympify(expr).xreplace(val))

    def pair(i, j):
        b = {k: f[M[k]] / (2 * f[T[k]]) for k in (1, 2)}
        return Cu.pair_functions(b[i], b[j], f[M[j]] / (f[M[i]] + f[M[j]]), f[ALPHA[(i, j)]])

    def freq(i, j, power=2):
        return f[N[j]] * ((f[SIG[i]] + f[SIG[j]]) / 2) ** power * f[CHI[(i, j)]]

    c = {1: f[C_[1]], 2: f[C_[2]]}
    for i, j in ((1, 2), (2, 1)):
        P = pair(i, j)
        t0, _, tj = P["tau_first_slot_pair"]
        assert num(Pr.C7_tau_cross(i, j)) == pytest.approx(freq(i, j) * (t0 + tj * c[j]), rel=1e-10)
        t0, ti, _ = P["tau_second_slot_pair"]
        assert num(Pr.C8_tau(i, j)) == pytest.approx(freq(i, j) * (t0 + ti * c[i]), rel=1e-10)
    for i, j in PAIRS:
        lam = pair(i, j)["lambda_pair"][0]
        assert num(Pr.C6_lambda(i, j)) == pytest.approx(freq(i, j, 3) * lam / f[T[i]], rel=1e-10)
    for i in (1, 2):
        P = pair(i, i)
        t1, t2 = P["tau_first_slot_pair"], P["tau_second_slot_pair"]
        want = freq(i, i) * (t1[0] + t2[0] + (t1[2] + t2[1]) * c[i])
        assert num(Pr.C7_tau_self(i)) == pytest.approx(want, rel=1e-10)
