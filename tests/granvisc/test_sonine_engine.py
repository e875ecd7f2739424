"""The engine of the Sonine-order solve (granvisc._sonine_kernel): one source run plain or compiled,
its one linear solver and its rule for singular systems, the names it reads the generated code by,
and the stop of ``sonine="auto"`` (its stated truncation error is an honest bound)."""

from __future__ import annotations

import ast
import importlib
import inspect
from pathlib import Path

import numpy as np
import pytest

import granvisc as gv
from granvisc import _engine
from granvisc import _sonine_kernel as SK
from granvisc import sonine as GS
from granvisc import status as gst

ROOT = Path(__file__).resolve().parents[2]


def _random_mixture(n, seed, dim):
    """Binary points: m1/m2 in [0.1, 10], sigma1/sigma2 in [0.5, 2], x1 in [0.05, 0.95], alpha in [0.5, 1],
    phi up to 0.4 (spheres) / 0.55 (disks): inside both fluid ranges."""
    rng = np.random.default_rng(seed)
    return gv.Mixture(mass_ratio=10 ** rng.uniform(-1, 1, n), size_ratio=10 ** rng.uniform(-0.3, 0.3, n),
                      x1=rng.uniform(0.05, 0.95, n), phi=rng.uniform(0, 0.4 if dim == 3 else 0.55, n),
                      alpha=rng.uniform(0.5, 1, n), dimension=dim)


# ------------------------------------------------------------------ one source, two engines
@pytest.mark.parametrize("dim", [3, 2])
def test_plain_and_compiled_engines_run_one_source(dim):
    """Both engines are the same file (the compiled twin executes the plain module's source), and give the
    same numbers at every order and in auto."""
    plain, compiled = _engine.sonine_kernel("python", dim), _engine.sonine_kernel("numba", dim)
    assert Path(plain.__file__) == Path(compiled.__file__) == Path(SK.__file__)
    assert plain.DIM == compiled.DIM == dim
    mix = _random_mixture(12, 5 + dim, dim)
    for sonine in (1, 3, 6, "auto"):
        kw = dict(sonine=sonine, cumulants=3 if sonine == 1 else True, rtol=1e-3, on_failure="nan")
        a = GS.shear_viscosity_sonine(mix, engine="numba", **kw)
        b = GS.shear_viscosity_sonine(mix, engine="python", **kw)
        np.testing.assert_array_equal(a.sonine, b.sonine)
        np.testing.assert_array_equal(a.status, b.status)
        for k in ("eta", "eta_kinetic", "eta_collisional", "pressure"):
            # one algorithm, the same operations; compiled x**k (repeated products) vs libm pow leaves an
            # ulp in a pair core, which the cancelling high-order tau^pq (book/sonine.md) amplify: measured
            # <= 1e-14 (d = 3), 3.4e-13 (d = 2, N = 6) on 80 points
            np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=1e-12, equal_nan=True)


def test_the_d2_twin_has_names_of_its_own():
    """Numba's disk cache keys functions by file and qualified name: the d = 2 twin's carry the suffix."""
    k2 = _engine.sonine_kernel("python", 2)
    assert k2.solve_orders_point.__qualname__.endswith("_d2")
    assert _engine.sonine_kernel("python", 3).solve_orders_point.__qualname__ == "solve_orders_point"


# ------------------------------------------------------------------ names, not positions
@pytest.mark.parametrize("suffix", ["", "_d2"])
def test_the_engine_reads_the_generated_outputs_by_their_names(suffix):
    """tau_pair's T1_p_q / T2_p_q, tau_self's tau_p_q, the norms N_p, the dilation D_p_q and lambda_sonine's lam_p
    are read at p * NMAX + q (T2 after T1); the three-output pair functions are unpacked into their OUTPUTS names."""
    S = importlib.import_module("granvisc._generated.sonine" + suffix)
    E = importlib.import_module("granvisc._generated.sonine_enskog" + suffix)
    P = importlib.import_module("granvisc._generated.pairs" + suffix)
    N = SK.NMAX
    assert S.NMAX == E.NMAX == N
    pq = [(p, q) for p in range(N) for q in range(N)]
    assert S.OUTPUTS["tau_pair"] == tuple(f"T{k}_{p}_{q}" for k in (1, 2) for p, q in pq)
    assert S.OUTPUTS["tau_self"] == tuple(f"tau_{p}_{q}" for p, q in pq)
    assert S.OUTPUTS["norms"] == tuple(f"N_{p}" for p in range(N))
    assert S.OUTPUTS["dilation"] == tuple(f"D_{p}_{q}" for p, q in pq)
    assert E.OUTPUTS["lambda_sonine"] == tuple(f"lam_{p}" for p in range(N))
    tree = ast.parse(inspect.getsource(SK))
    seen = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) and isinstance(node.targets[0], ast.Tuple):
            fn = getattr(node.value.func, "id", None)
            if fn in P.OUTPUTS:
                assert tuple(t.id for t in node.targets[0].elts) == P.OUTPUTS[fn], fn
                seen.add(fn)
    assert seen == {"tau_first_slot_pair", "tau_second_slot_pair", "collisional_viscosity_pair"}


def test_no_source_rewriting_or_exec_in_granvisc():
    """No module of granvisc runs code it built from text (exec, eval, compile) or reads its own source."""
    for path in sorted((ROOT / "granvisc").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.id if isinstance(f, ast.Name) else (f.attr if isinstance(f, ast.Attribute) else None)
                assert name not in ("exec", "eval", "compile", "getsource"), f"{path.name}: {name}"


# ------------------------------------------------------------------ the one linear solver
@pytest.mark.parametrize("engine", ["python", "numba"])
def test_one_linear_solver_and_its_singular_rule(engine):
    """Singular: a non-finite entry, or a pivot not above PIVOT_TOL (1e-14) of its column's largest entry;
    the rule does not depend on the scale of a row or of a column (units of equations and unknowns)."""
    k = _engine.sonine_kernel(engine, 3)
    cases = [  # (A, expected fine)
        (np.array([[2.0, 1.0], [1.0, 3.0]]), True),
        (np.array([[1.0, 2.0], [2.0, 4.0]]), False),  # rank 1
        (np.array([[1.0, 1.0], [1.0, 1.0 + 2e-15]]), False),  # pivot 2e-15 of 1: below the tolerance
        (np.array([[1.0, 1.0], [1.0, 1.0 + 4e-14]]), True),  # pivot 4e-14: above it
        (np.array([[1.0, 1.0e-20], [1.0, 1.0e-20 * (1.0 + 4e-14)]]), True),  # the same, column scaled by 1e-20
        (np.array([[1.0e30, 1.0e30], [1.0, 1.0 + 2e-15]]), False),  # the singular one, row scaled by 1e30
        (np.array([[1.0, np.inf], [0.0, 1.0]]), False),
        (np.array([[1.0, 0.0], [0.0, np.nan]]), False),
    ]
    A = np.stack([a for a, _ in cases])
    r = np.tile([1.0, 2.0], (len(cases), 1))
    x = np.full(r.shape, -1.0)
    with np.errstate(all="ignore"):
        k.solve_stack(A, r, x, 2)
    for (a, fine), xp in zip(cases, x):
        if fine:
            np.testing.assert_allclose(a @ xp, [1.0, 2.0], rtol=1e-12)  # residual: cond <= 1e14, measured 1e-16
        else:
            assert np.all(np.isnan(xp)), a
    assert k.PIVOT_TOL == 1e-14


@pytest.mark.parametrize("engine", ["python", "numba"])
def test_a_singular_order_n_system_sets_the_status_bit(engine):
    """One species without collisions (weight 0) and without cooling (zeta = 0): the order-N matrix is zero.
    The engine reports it with the SINGULAR bit (fatal) and NaN outputs at the order where it fails, never a
    raise; the same point with collisions is regular."""
    k = _engine.sonine_kernel(engine, 3)
    point = np.zeros((2, SK.NPOINT))
    point[:, SK.NU_REF_] = 1.0
    species = np.ones((2, SK.NSPECIES, 1))
    species[:, SK.CUMULANT_] = 0.0
    species[:, SK.B_] = 0.5
    pairs = np.ones((2, SK.NPAIRS, 1, 1))
    pairs[0, SK.WEIGHT_] = 0.0  # point 0: no collisions
    row, etai, status = np.zeros((2, SK.NOUT)), np.zeros((2, 1)), np.zeros(2, dtype=np.int64)
    with np.errstate(all="ignore"):
        k.solve_orders_many(point, species, pairs, False, 2, 1, SK.NMAX, True, 1e-3, row, etai, status, 1)
    assert status[0] & gst.SINGULAR and gst.fatal(status[0])
    assert np.isnan(etai[0, 0]) and np.isnan(row[0, SK.ETA_C_]) and row[0, SK.ORDER_] == 1
    assert not status[1] & gst.SINGULAR and etai[1, 0] > 0


# ------------------------------------------------------------------ the stop of sonine="auto"
@pytest.mark.parametrize("dim", [3, 2])
@pytest.mark.parametrize("rtol", [1e-2, 1e-3, 1e-4])
def test_auto_truncation_error_bounds_the_distance_to_the_converged_value(dim, rtol):
    """|eta_auto - eta_6| <= max(stated truncation_error, rtol) eta_6 wherever N = 6 is converged (its last
    two changes, 4 -> 5 and 5 -> 6, within rtol/10), on a seeded random grid of 300 binary points."""
    mix = _random_mixture(300, 100 + dim, dim)
    seq = np.array([gv.shear_viscosity(mix, sonine=n, on_failure="nan").eta for n in range(1, GS.NMAX + 1)])
    change = np.abs(np.diff(seq, axis=0)) / np.abs(seq[1:])  # change[n - 2]: order n against n - 1
    converged6 = (change[-1] <= rtol / 10) & (change[-2] <= rtol / 10)
    assert converged6.sum() > 25  # the grid tests something (measured 38-237 of 300)
    r = gv.shear_viscosity(mix, sonine="auto", rtol=rtol, on_failure="nan")
    true = np.abs(r.eta - seq[-1]) / np.abs(seq[-1])
    bound = np.maximum(r.truncation_error, rtol)
    assert np.all(true[converged6] <= bound[converged6])  # measured: at most 0.28 of the bound
    assert np.all(r.sonine[np.isfinite(r.eta)] >= SK.AUTO_MIN_ORDER)


@pytest.mark.parametrize("kw, rtol", [
    (dict(mass_ratio=0.1239, size_ratio=1.257, x1=0.2134, phi=0.3655, alpha=0.6314), 1e-4),
    (dict(mass_ratio=0.7528, size_ratio=0.706, x1=0.9304, phi=0.5807, alpha=0.537, dimension=2), 1e-3),
])
def test_auto_does_not_stop_where_the_first_two_orders_agree_by_accident(kw, rtol):
    """The points of issue 19: N = 1 and 2 agree within rtol, N = 3 moves eta by 2e-3 / 7e-3.  The stop was
    N = 2 with a stated error of 9e-5 / 7e-4 (true 2.2e-3 / 5.5e-3); now the stated error is at least the
    change of the last order, and the point is flagged where no two successive changes are within rtol."""
    mix = gv.Mixture(**kw)
    seq = np.array([float(gv.shear_viscosity(mix, sonine=n).eta) for n in range(1, GS.NMAX + 1)])
    change = np.abs(np.diff(seq)) / np.abs(seq[1:])
    assert change[0] <= rtol < change[1]  # the accident
    r = gv.shear_viscosity(mix, sonine="auto", rtol=rtol, on_failure="nan")
    n = int(r.sonine)
    assert n >= 3
    assert float(r.truncation_error) >= change[n - 2]
    assert bool(r.status & gst.SONINE_UNCONVERGED) == (float(r.truncation_error) > rtol)
