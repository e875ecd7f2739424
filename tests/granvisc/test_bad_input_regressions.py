"""Regression tests of issue 19's bad-input pass: each hole gets its parameter's own ValueError.

Found: ``Mixture(phi=10**400)`` (and alpha, mass_ratio, size_ratio, x1) ended in an OverflowError traceback;
``size_ratio=1e300`` in a message about chi; ``masses=[1, nan]``, ``'1,2'``, ``[True, False]`` in messages
naming "species parameters"; ``reference=`` truncated ``(0.7, 1.2)``, ``('0', '1')``, ``'01'``,
``(True, False)`` with ``int()`` and raised TypeError for ``5`` and ``True``; ``permuted([1.5, 0])`` and
``status.describe('4')`` / ``describe(True)`` were accepted; on both command lines ``--size-ratio 1e300``
and ``--masses 1,nan`` showed the same holes.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import granvisc as gv
from esmc import cli as esmc_cli
from granvisc import cli
from granvisc import status as gst

BASE = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)


@pytest.mark.parametrize("name", ["phi", "alpha", "mass_ratio", "size_ratio", "x1"])
@pytest.mark.parametrize("huge", [10**400, -(10**400), [0.5, 10**400]])
def test_an_integer_beyond_the_float_range_is_a_value_error_naming_it(name, huge):
    with pytest.raises(ValueError, match=rf"^{name} must be finite \(no NaN or inf\); got .*beyond the float range$"):
        gv.Mixture(**{**BASE, name: huge})


@pytest.mark.parametrize("name", ["masses", "diameters", "fractions"])
def test_a_huge_integer_per_species_is_named_too(name):
    with pytest.raises(ValueError, match=rf"^{name} must be finite"):
        gv.Mixture(phi=0.2, alpha=0.9, **{name: [1, 10**400]})


@pytest.mark.parametrize("value", [1e300, 1e26, 1e-26, 1e-300, 5e-324])
def test_an_extreme_size_ratio_names_size_ratio_not_chi(value):
    with pytest.raises(ValueError, match=r"^size_ratio must lie in \[1e-25, 1e\+25\]; got "):
        gv.Mixture(**{**BASE, "size_ratio": value})


@pytest.mark.parametrize("diameters", [[1e300, 1.0], [1.0, 1e-30], [1e26, 1e26]])
def test_extreme_diameters_name_diameters(diameters):
    with pytest.raises(ValueError, match=r"^diameters must lie in \[1e-25, 1e\+25\]; got "):
        gv.Mixture(diameters=diameters, phi=0.2, alpha=0.9)


@pytest.mark.parametrize("diameters,fractions", [([1e25, 1e-25], [0.5, 0.5]), ([1e25, 1.0], [1.0, 0.0]),
                                                 ([1e-25, 1e-25], [0.5, 0.5]), ([1.0, 1e-25], [1.0, 0.0])])
def test_the_widest_diameters_allowed_still_give_finite_results(diameters, fractions):
    """The edge of DIAMETER_MAX: the first-Sonine result and the order-2 one are finite with no warning."""
    mix = gv.Mixture(diameters=diameters, fractions=fractions, phi=0.2, alpha=0.9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow inside would be a RuntimeWarning
        for sonine in (1, 2):
            r = gv.shear_viscosity(mix, sonine=sonine, engine="python")
            assert r.status == 0 and np.isfinite(r.eta) and r.eta > 0


@pytest.mark.parametrize("masses,message", [
    ([1, math.nan], r"^masses must be finite \(no NaN or inf\); got \[1, nan\]$"),
    ([1, math.inf], r"^masses must be finite"),
    ("1,2", r"^masses must be a number or an array of numbers; got '1,2'$"),
    ([True, False], r"^masses must be a number or an array of numbers; got \[True, False\] \(a bool is not a "),
])
def test_the_first_per_species_parameter_is_named(masses, message):
    with pytest.raises(ValueError, match=message):
        gv.Mixture(masses=masses, phi=0.2, alpha=0.9)
    with pytest.raises(ValueError, match=message):  # also with other lists after it
        gv.Mixture(masses=masses, diameters=[1, 1], phi=0.2, alpha=0.9)


def test_the_first_per_species_list_given_is_named_whichever_it_is():
    with pytest.raises(ValueError, match=r"^diameters must be finite"):
        gv.Mixture(diameters=[1, math.nan], phi=0.2, alpha=0.9)
    with pytest.raises(ValueError, match=r"^fractions must be a number or an array of numbers; got '0.5'$"):
        gv.Mixture(fractions="0.5", phi=0.2, alpha=0.9)


@pytest.mark.parametrize("reference", [(0.7, 1.2), ("0", "1"), "01", (True, False), 5, True, (0, None),
                                       (0,), (0, 1, 1), (0, 2), (-1, 0), np.array([[0, 1]]), b"01", 1.0])
def test_reference_takes_two_integer_indices_only(reference):
    with pytest.raises(ValueError, match=r"^reference must be two species indices \(integers\) in \[0, 1\]; got "):
        gv.Mixture(**BASE, reference=reference)


def test_reference_accepts_integers_of_any_kind():
    for ref in [(1, 0), [1, 0], np.array([1, 0]), (np.int64(1), np.int32(0))]:
        m = gv.Mixture(**BASE, reference=ref)
        assert m.reference == (1, 0) and all(type(r) is int for r in m.reference)
    assert gv.Mixture(**BASE).reference == (0, 1)
    assert gv.Mixture(masses=[1.0], phi=0.2, alpha=0.9).reference == (0, 0)


@pytest.mark.parametrize("order", [[1.5, 0], [1.0, 0.0], ["1", "0"], "10", [True, False], [0, 0], [0, 1, 2], 1,
                                   [[1, 0]]])
def test_permuted_takes_a_permutation_of_integers_only(order):
    mix = gv.Mixture(**BASE)
    with pytest.raises(ValueError, match=r"^order must be a permutation of range\(2\) \(integers\); got "):
        mix.permuted(order)


def test_permuted_still_permutes():
    mix = gv.Mixture(masses=[4.0, 1.0, 2.0], phi=0.2, alpha=0.9)
    p = mix.permuted(np.array([2, 0, 1]))
    assert p.masses.tolist() == [2.0, 4.0, 1.0] and p.reference == (1, 2)


@pytest.mark.parametrize("code", ["4", "0", True, False, np.bool_(True), 4.5, -1, math.nan, math.inf, None, [4], 4j])
def test_describe_refuses_what_is_not_a_status_code(code):
    with pytest.raises(ValueError, match=r"^status code must be a non-negative integer \(a bit set\); got "):
        gst.describe(code)


def test_describe_accepts_integers_and_integral_floats():
    text = "the kinetic shear viscosity is not positive: no physical first-Sonine solution"
    for code in (4, np.int64(4), np.uint8(4), 4.0, np.float64(4.0), np.array(4)):
        assert gst.describe(code) == text
    assert gst.describe(0) == "ok"


CLI_CASES = [
    (["--size-ratio", "1e300"], "size_ratio must lie in [1e-25, 1e+25]; got 1e+300"),
    (["--masses", "1,nan"], "masses must be finite (no NaN or inf); got [1.0, nan]"),
    (["--diameters", "1,1e300"], "diameters must lie in [1e-25, 1e+25]; got 1e+300"),
]


@pytest.mark.parametrize("argv,message", CLI_CASES, ids=[" ".join(a) for a, _ in CLI_CASES])
def test_granvisc_command_line_names_the_mixture_parameter(argv, message, capsys):
    assert cli.main(["viscosity", *argv]) == 2
    assert capsys.readouterr().err == f"granvisc: error: {message}\n"


@pytest.mark.parametrize("argv,message", CLI_CASES, ids=[" ".join(a) for a, _ in CLI_CASES])
def test_esmc_command_line_names_the_mixture_parameter(argv, message, capsys, tmp_path):
    # refused while the mixture is built, before any simulation (so the tiny settings are never used)
    code = esmc_cli.main(["run", *argv, "--particles", "10", "--out", str(tmp_path / "r.json")])
    assert code == 2
    assert capsys.readouterr().err == f"esmc: error: {message}\n"
