"""The public API of the Sonine order.

``gv.shear_viscosity(mix, sonine=N | "auto", rtol=...)``, ``cumulants=K``, the ``Result``
fields ``sonine`` and ``truncation_error``, the status bit ``SONINE_UNCONVERGED``, the same
in ``kinetic_viscosity`` / ``homogeneous_state``, the CLI (``--sonine``, ``--rtol``,
``--cumulants``) and the sweeps (``[theory] sonine``; columns ``sonine``, ``truncation_error``).
The physics of the order-N system is tested in ``tests/granvisc/test_sonine_dilute.py``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import granvisc as gv
from granvisc import cli
from granvisc import sonine as GS
from granvisc import status as gst
from granvisc.sweep import theory_grid

FIELDS = ("eta", "eta_kinetic", "eta_kinetic_species", "eta_collisional", "gamma", "c", "zeta", "pressure", "status")


def _batch():
    # binary, dilute and dense, weak and moderate dissipation, both mass ratios' sides
    return gv.Mixture(mass_ratio=[4.0, 0.5, 1.0, 10.0], size_ratio=[1.0, 1.5, 1.0, 2.0], x1=[0.5, 0.3, 0.5, 0.2],
                      phi=[0.2, 0.0, 0.3, 0.1], alpha=[0.9, 0.8, 0.7, 0.95])


def _one_species(phi=0.0, alpha=1.0):
    return gv.Mixture(masses=[1.0], diameters=[1.0], fractions=[1.0], phi=phi, alpha=alpha)


# ------------------------------------------------------------------ sonine = 1 is today's result
@pytest.mark.parametrize("fn", [gv.shear_viscosity, gv.kinetic_viscosity])
@pytest.mark.parametrize("cumulants", [True, False])
def test_sonine_1_is_bit_for_bit_the_default(fn, cumulants):
    mix = _batch()
    ref = fn(mix, "driven", cumulants)
    for r in (fn(mix, "driven", cumulants, sonine=1), fn(mix, "driven", cumulants, sonine=np.int64(1), rtol=1e-3)):
        for k in FIELDS:
            assert np.array_equal(getattr(r, k), getattr(ref, k), equal_nan=True), k  # identical: the same kernel
        assert r.truncation_error is None and ref.truncation_error is None  # not estimated at N = 1 (documented)
        assert np.array_equal(r.sonine, np.ones(mix.shape, dtype=int))


def test_integer_cumulants_2_is_true():
    mix = _batch()
    ref = gv.shear_viscosity(mix)
    r = gv.shear_viscosity(mix, cumulants=2)
    for k in FIELDS:
        assert np.array_equal(getattr(r, k), getattr(ref, k)), k  # K = 2 is a_2 only: the same kernel call
    assert r.cumulants is True


def test_rtol_default_is_one_constant():
    import inspect

    from granvisc import viscosity as V

    assert V.SONINE_RTOL == 1e-4 and GS.SONINE_RTOL is V.SONINE_RTOL  # the documented default, defined once
    for fn in (gv.shear_viscosity, gv.kinetic_viscosity, GS.shear_viscosity_sonine):
        assert inspect.signature(fn).parameters["rtol"].default is V.SONINE_RTOL


# ------------------------------------------------------------------ fixed N and the exact elastic values
def test_elastic_one_species_second_order_is_the_exact_rational():
    # Chapman-Cowling: eta_2/eta_1 = 205/202 for elastic hard spheres (one species, dilute)
    mix = _one_species()
    e1 = gv.shear_viscosity(mix, cumulants=False)
    e2 = gv.shear_viscosity(mix, cumulants=False, sonine=2)
    assert e2.eta / e1.eta == pytest.approx(205 / 202, rel=1e-12)  # rounding of the 2x2 solve only
    assert int(e2.sonine) == 2
    assert float(e2.truncation_error) == pytest.approx(3 / 205, rel=1e-10)  # |205/202 - 1|/(205/202) = 3/205
    e6 = gv.shear_viscosity(mix, cumulants=False, sonine=6)
    # Pekeris & Alterman (PNAS 43, 998 (1957)): eta/eta_1 = 1.016034; N = 6 is 1.6e-6 below (book/sonine.md)
    assert abs(e6.eta / e1.eta - 1.016034) < 3e-6


def test_fixed_order_truncation_error_is_the_change_from_the_order_before():
    mix = _batch()
    seq = [gv.shear_viscosity(mix, sonine=n).eta for n in range(1, GS.NMAX + 1)]
    for n in range(2, GS.NMAX + 1):
        r = gv.shear_viscosity(mix, sonine=n)
        np.testing.assert_allclose(r.truncation_error, np.abs(seq[n - 1] - seq[n - 2]) / np.abs(seq[n - 1]),
                                   rtol=1e-9)  # a difference of two solves: relative rounding ~1e-16/1e-4
        assert np.all(r.sonine == n)


# ------------------------------------------------------------------ auto
@pytest.mark.parametrize("rtol", [1e-3, 1e-4, 1e-5])
def test_auto_picks_the_smallest_converged_order(rtol):
    mix = _batch()
    seq = np.array([gv.shear_viscosity(mix, sonine=n).eta for n in range(1, GS.NMAX + 1)])
    r = gv.shear_viscosity(mix, sonine="auto", rtol=rtol)
    for p in range(mix.size):
        change = np.abs(np.diff(seq[:, p])) / np.abs(seq[1:, p])  # change[n - 2]: order n against n - 1
        conv = np.flatnonzero(change <= rtol)
        want = int(conv[0]) + 2 if conv.size else GS.NMAX
        assert int(r.sonine[p]) == want
        assert r.eta[p] == pytest.approx(seq[want - 1, p], rel=1e-13)  # the same order-N solve, other batch
        assert r.truncation_error[p] == pytest.approx(change[want - 2], rel=1e-8)
        assert bool(r.status[p] & gst.SONINE_UNCONVERGED) == (conv.size == 0)
        if conv.size:
            assert r.truncation_error[p] <= rtol


def test_auto_unconverged_sets_the_soft_bit():
    mix = _batch()
    r = gv.shear_viscosity(mix, sonine="auto", rtol=1e-12)  # not reachable with N <= 6 (changes ~1e-6 at N = 6)
    assert np.all(r.status & gst.SONINE_UNCONVERGED) and np.all(r.sonine == GS.NMAX)
    assert np.all(r.ok) and np.all(np.isfinite(r.eta))  # soft: the N_max value is returned and flagged
    np.testing.assert_array_equal(r.eta, gv.shear_viscosity(mix, sonine=GS.NMAX).eta)
    assert "not converged" in gst.describe(int(r.status[0]))
    # strong dissipation: the series is only asymptotic (book/sonine.md), flagged at the default rtol
    strong = gv.Mixture(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.3)
    s = gv.shear_viscosity(strong, sonine="auto")
    assert s.status & gst.SONINE_UNCONVERGED and s.truncation_error > 1e-4


def test_sonine_unconverged_is_a_soft_bit_of_its_own():
    b = gst.SONINE_UNCONVERGED
    assert b & (b - 1) == 0  # one bit
    assert b & gst.KNOWN and not b & gst.FATAL
    others = [v for k, v in vars(gst).items() if k.isupper() and isinstance(v, int) and k not in
              ("KNOWN", "FATAL", "OK", "SONINE_UNCONVERGED")]
    assert all(not (b & v) for v in others)


def test_kinetic_viscosity_auto_converges_on_eta_k():
    mix = _batch()
    r = gv.kinetic_viscosity(mix, sonine="auto", rtol=1e-4)
    assert np.all(np.isnan(r.eta)) and np.all(np.isnan(r.pressure))
    seq = np.array([gv.kinetic_viscosity(mix, sonine=n).eta_kinetic for n in range(1, GS.NMAX + 1)])
    for p in range(mix.size):
        n = int(r.sonine[p])
        assert r.eta_kinetic[p] == pytest.approx(seq[n - 1, p], rel=1e-13)
        assert abs(seq[n - 1, p] - seq[n - 2, p]) <= 1e-4 * abs(seq[n - 1, p]) or r.status[p] & gst.SONINE_UNCONVERGED


# ------------------------------------------------------------------ cumulants = K
def test_integer_cumulants_in_every_function():
    mix = _batch()
    h = gv.homogeneous_state(mix, cumulants=3)
    st = GS.homogeneous_state_sonine(mix, 3)
    assert h.cumulants == 3 and h.sonine is None and h.truncation_error is None
    np.testing.assert_array_equal(h.gamma, st.gamma)
    np.testing.assert_array_equal(h.c, st.c)
    assert np.all(np.isnan(h.eta))
    k = gv.kinetic_viscosity(mix, cumulants=3, sonine=2)
    f = gv.shear_viscosity(mix, cumulants=3, sonine=2)
    np.testing.assert_allclose(k.eta_kinetic, f.eta_kinetic, rtol=1e-14)  # the same system; rounding only
    np.testing.assert_array_equal(f.gamma, st.gamma)
    # sonine = 1 with K = 3: the first-order system with the K = 3 state (granvisc.sonine), not the kernel
    r1 = gv.shear_viscosity(mix, cumulants=3)
    assert np.all(r1.sonine == 1) and r1.truncation_error is None and r1.cumulants == 3
    assert not np.array_equal(r1.gamma, gv.shear_viscosity(mix).gamma)
    # a state computed before, and the checks on it
    again = gv.shear_viscosity(mix, cumulants=3, sonine=2, state=h)
    np.testing.assert_allclose(again.eta, f.eta, rtol=1e-14)
    with pytest.raises(ValueError, match="cumulants"):
        gv.shear_viscosity(mix, cumulants=3, sonine=2, state=gv.homogeneous_state(mix))
    with pytest.raises(ValueError, match="cumulants"):
        gv.shear_viscosity(mix, cumulants=True, sonine=2, state=h)
    other = gv.Mixture(mass_ratio=[4.0, 0.5, 1.0, 9.0], size_ratio=[1.0, 1.5, 1.0, 2.0], x1=[0.5, 0.3, 0.5, 0.2],
                       phi=[0.2, 0.0, 0.3, 0.1], alpha=[0.9, 0.8, 0.7, 0.95])
    with pytest.raises(ValueError, match="different mixture"):
        gv.shear_viscosity(other, cumulants=3, sonine=2, state=h)
    with pytest.raises(ValueError, match="different mixture"):
        gv.shear_viscosity(other, sonine=2, state=gv.homogeneous_state(mix))


def test_the_mixture_is_not_modified():
    mix = _batch()
    before = {k: np.array(getattr(mix, k), copy=True) for k in ("masses", "fractions", "diameters", "phi", "chi")}
    gv.shear_viscosity(mix, sonine="auto", cumulants=3)
    for k, v in before.items():
        assert np.array_equal(getattr(mix, k), v)


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("bad", ["2", "Auto", "AUTO", " auto", "", True, False, np.bool_(True), 2.0, 0, 7, -1, None,
                                 [2]])
def test_bad_sonine_is_refused_naming_it(bad):
    for fn in (gv.shear_viscosity, gv.kinetic_viscosity):
        with pytest.raises(ValueError, match=r"sonine must be an integer in \[1, 6\] or 'auto'"):
            fn(_batch(), sonine=bad)


@pytest.mark.parametrize("bad", [0, 0.0, 1, 1.0, -1e-3, math.nan, math.inf, True, "1e-3", None, 1j])
def test_bad_rtol_is_refused_naming_it(bad):
    with pytest.raises(ValueError, match=r"rtol must be a number in \(0, 1\)"):
        gv.shear_viscosity(_batch(), sonine="auto", rtol=bad)
    with pytest.raises(ValueError, match="rtol"):  # also at a fixed order: a bad value is never ignored
        gv.shear_viscosity(_batch(), rtol=bad)


@pytest.mark.parametrize("bad", [6, -1, 2.5, "3", "true", None])
def test_bad_cumulants_are_refused_naming_them(bad):
    with pytest.raises(ValueError, match="cumulants"):
        gv.shear_viscosity(_batch(), cumulants=bad, sonine=2)
    with pytest.raises(ValueError, match="cumulants"):
        gv.shear_viscosity(_batch(), cumulants=bad)


def test_numpy_integers_are_accepted():
    mix = _batch()
    a = gv.shear_viscosity(mix, sonine=np.int32(3), cumulants=np.int64(3))
    b = gv.shear_viscosity(mix, sonine=3, cumulants=3)
    np.testing.assert_array_equal(a.eta, b.eta)


def test_no_physical_solution_still_raises_or_flags():
    # alpha_ij = 0.1 with a large mass ratio: no first-Sonine solution (status NEGATIVE_ETA_K or NO_ROOT somewhere)
    mix = gv.Mixture(mass_ratio=[4.0, 50.0], size_ratio=1.0, x1=0.5, phi=[0.2, 0.5], alpha=[0.9, 0.05])
    r = gv.shear_viscosity(mix, sonine="auto", on_failure="nan")
    bad = gst.fatal(r.status)
    if np.any(bad):
        assert np.all(np.isnan(r.eta[bad])) and np.all(np.isnan(r.truncation_error[bad]))
        with pytest.raises(gv.NoPhysicalSolution):
            gv.shear_viscosity(mix, sonine="auto")
    assert r.ok[0] and np.isfinite(r.eta[0])


def test_as_dict_is_json_serialisable():
    d = gv.shear_viscosity(_batch(), sonine="auto").as_dict()
    assert d["sonine"] and all(isinstance(v, int) for v in d["sonine"])
    assert len(d["truncation_error"]) == 4
    json.dumps(d)
    assert gv.shear_viscosity(_batch()).as_dict()["truncation_error"] is None


# ------------------------------------------------------------------ CLI
def test_cli_sonine_auto_json_is_the_api_result(capsys):
    assert cli.main(["--sonine", "auto", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = gv.shear_viscosity(gv.Mixture(**cli.DEFAULTS), sonine="auto")
    assert d["sonine"] == int(ref.sonine) and d["eta"] == float(ref.eta)
    assert d["truncation_error"] <= 1e-4


def test_cli_text_output_states_the_sonine_order_and_options(capsys):
    assert cli.main(["--sonine", "3", "--cumulants", "3"]) == 0
    out = capsys.readouterr().out
    assert "sonine     N = 3; truncation error estimate" in out and "a_2..a_3" in out
    assert cli.main(["--sonine", "auto", "--rtol", "1e-3"]) == 0
    assert "auto (rtol 0.001): N = " in capsys.readouterr().out
    assert cli.main([]) == 0
    assert "sonine " not in capsys.readouterr().out  # the first-Sonine output is as before


@pytest.mark.parametrize("argv,word", [(["--sonine", "7"], "--sonine"), (["--sonine", "auto", "--rtol", "2"], "--rtol"),
                                       (["--cumulants", "9"], "--cumulants"),
                                       (["--cumulants", "3", "--no-cumulants"], "--no-cumulants")])
def test_cli_bad_sonine_options_exit_2(argv, word, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and err.count("\n") == 1


def test_cli_sonine_not_a_number_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--sonine", "two"])
    assert e.value.code == 2 and "--sonine" in capsys.readouterr().err


# ------------------------------------------------------------------ sweeps
def test_sweep_columns_order_and_truncation_error_are_the_api_values():
    base = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2)
    t = theory_grid(base, {"alpha": [0.5, 0.9, 1.0]}, sonine="auto", rtol=1e-3)
    mix = gv.Mixture(**base, alpha=np.array([0.5, 0.9, 1.0]))
    r = gv.shear_viscosity(mix, sonine="auto", rtol=1e-3, on_failure="nan")
    np.testing.assert_array_equal(t["sonine"], r.sonine)
    np.testing.assert_allclose(t["truncation_error"], r.truncation_error, rtol=1e-13)  # other engine choice only
    np.testing.assert_allclose(t["eta"], r.eta, rtol=1e-13)
    d = theory_grid(base, {"alpha": [0.5, 0.9]})
    assert np.all(d["sonine"] == 1) and np.all(np.isnan(d["truncation_error"]))  # N = 1: not estimated


def test_cli_sweep_spec_sonine_auto_converges_and_a_bad_value_is_named(tmp_path, capsys):
    import csv

    spec = tmp_path / "s.toml"
    spec.write_text('[theory]\nsonine = "auto"\nrtol = 1e-3\ncumulants = 3\n[grid]\nalpha = [0.7, 0.9]\n')
    out = tmp_path / "g.csv"
    assert cli.main(["sweep", str(spec), "--out", str(out), "--no-progress"]) == 0
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [int(r["sonine"]) for r in rows] and all(2 <= int(r["sonine"]) <= 6 for r in rows)
    assert all(float(r["truncation_error"]) <= 1e-3 or int(r["status"]) & gst.SONINE_UNCONVERGED for r in rows)
    bad = tmp_path / "b.toml"
    bad.write_text('[theory]\nsonine = "often"\n[grid]\nalpha = [0.7]\n')
    assert cli.main(["sweep", str(bad), "--out", str(tmp_path / "b.csv"), "--no-progress"]) == 2
    assert "[theory] sonine" in capsys.readouterr().err


# ------------------------------------------------------------------ the two engines of the order-N solve
def test_compiled_and_numpy_engines_agree():
    rng = np.random.default_rng(7)
    n = 80  # above the python engine's 64 points: "auto" compiles
    mix = gv.Mixture(mass_ratio=10 ** rng.uniform(-1, 1, n), size_ratio=10 ** rng.uniform(-0.3, 0.3, n),
                     x1=rng.uniform(0, 1, n), phi=rng.uniform(0, 0.5, n), alpha=rng.uniform(0.5, 1, n))
    for sonine, level in (("auto", 2), (3, 2), ("auto", 1), (1, 2)):
        kw = dict(sonine=sonine, rtol=1e-3, on_failure="nan", level=level)
        if sonine == 1:
            kw["cumulants"] = 3  # N = 1 through granvisc.sonine (not the kernel)
        a = GS.shear_viscosity_sonine(mix, engine="numba", **kw)
        b = GS.shear_viscosity_sonine(mix, engine="python", **kw)
        np.testing.assert_array_equal(a.sonine, b.sonine)
        np.testing.assert_array_equal(a.status, b.status)
        for k in ("eta", "eta_kinetic", "eta_kinetic_species", "eta_collisional", "pressure"):
            # tau^pq compiled vs NumPy: the high-order elements cancel (book/sonine.md: <= 2e-9 per element),
            # eta to ~1e-12 (measured 2e-12); elimination vs LAPACK: rounding
            np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=1e-10, equal_nan=True)
        if sonine != 1:
            np.testing.assert_allclose(a.truncation_error, b.truncation_error, rtol=1e-5, atol=1e-12, equal_nan=True)
