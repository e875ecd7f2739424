"""The shared sweep specification (runkit.sweepspec): every entry of a spec file of the wrong type is a ValueError
naming the entry (exit 2 on both command lines), never a TypeError; documented keys work in both programs."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import granvisc as gv
from esmc import cli as esmc_cli
from esmc import sweep as esweep
from granvisc import cli as granvisc_cli
from runkit import sweepspec
from runkit.sweepspec import SpecError

BINARY = 'mass_ratio = 2.0\nsize_ratio = 1.0\nx1 = 0.5\nphi = 0.2\n'
ESMC_TINY = "[esmc]\nparticles = 200\nreplicas = 2\nduration = 2.0\nshear = 0.2\n"


def _spec(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_a_granvisc_sweep_spec_with_alpha_ij_and_no_alpha_runs(tmp_path, capsys):
    """``alpha_ij`` (a documented [mixture] key) alone is the mixture's restitution: no default alpha is added."""
    alpha_ij = [[0.9, 0.8], [0.8, 0.7]]
    spec = _spec(tmp_path, f'[mixture]\n{BINARY}alpha_ij = {alpha_ij}\n[grid]\nphi = [0.1, 0.2]\n')
    out = tmp_path / "aij.csv"
    assert granvisc_cli.main(["sweep", spec, "--out", str(out), "--workers", "1"]) == 0
    capsys.readouterr()
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    want = gv.shear_viscosity(gv.Mixture(mass_ratio=2.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha_ij=np.array(alpha_ij)))
    assert len(rows) == 2 and float(rows[1]["eta"]) == float(want.eta)  # the same function on the same point


def test_an_alpha_flag_replaces_the_specs_alpha_ij(tmp_path, capsys):
    """Flags override the spec; ``--alpha`` and the spec's ``alpha_ij`` are one of the two, not both."""
    spec = _spec(tmp_path, f'[mixture]\n{BINARY}alpha_ij = [[0.9, 0.8], [0.8, 0.7]]\n[grid]\nphi = [0.2]\n')
    out = tmp_path / "a.csv"
    assert granvisc_cli.main(["sweep", spec, "--alpha", "0.8", "--out", str(out), "--workers", "1"]) == 0
    capsys.readouterr()
    with open(out, newline="") as fh:
        row = next(csv.DictReader(fh))
    want = gv.shear_viscosity(gv.Mixture(mass_ratio=2.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8))
    assert float(row["eta"]) == float(want.eta)


#: A value of the wrong type for each [mixture] key.
BAD_MIXTURE = {
    "mass_ratio": "2", "size_ratio": True, "x1": [0.5], "phi": "0.2", "alpha": {"a": 1},
    "masses": 5, "diameters": "1,2", "fractions": [0.5, "0.5"], "alpha_ij": [[0.9, 0.8]],
    "contact": 5, "reference": 5, "dimension": 2.5,
}


def test_every_mixture_key_has_a_wrong_type_case():
    assert set(BAD_MIXTURE) == set(sweepspec.MIXTURE_KEYS)


@pytest.mark.parametrize("key", sorted(BAD_MIXTURE))
def test_a_mixture_entry_of_the_wrong_type_is_a_spec_error_naming_it(tmp_path, key):
    v = BAD_MIXTURE[key]
    text = f"{key} = {v!r}".replace("'", '"').replace("True", "true").replace("{\"a\": 1}", "{a = 1}")
    path = _spec(tmp_path, f"[mixture]\n{text}\n")
    with pytest.raises(SpecError, match=rf"\[mixture\] {key} must be"):
        sweepspec.SPEC.load(path)


@pytest.mark.parametrize("main, prog", [(granvisc_cli.main, "granvisc"), (esmc_cli.main, "esmc")])
def test_reference_5_in_a_spec_is_exit_2_naming_reference(tmp_path, capsys, main, prog):
    """``[mixture] reference = 5`` was a TypeError traceback (``int`` is not iterable) in granvisc.Mixture."""
    table = "[grid]\nx1 = [0.3, 0.5]\n" if prog == "granvisc" else ESMC_TINY
    spec = _spec(tmp_path, f"[mixture]\n{BINARY}alpha = 0.9\nreference = 5\n{table}")
    assert main(["sweep", spec, "--out", str(tmp_path / "r.csv")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "reference must be two species indices" in err[0] and "got 5" in err[0]


def test_measure_5_in_an_esmc_spec_is_exit_2_naming_measure(tmp_path, capsys):
    """``[esmc] measure = 5`` was a TypeError traceback (``list(5)``) in the sweep's point split."""
    spec = _spec(tmp_path, f"[mixture]\n{BINARY}alpha = 0.9\n{ESMC_TINY}measure = 5\n")
    assert esmc_cli.main(["sweep", spec, "--out", str(tmp_path / "m.csv")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "[esmc] measure must be" in err[0] and "got 5" in err[0]


@pytest.mark.parametrize("measure", [5, 2.5, True, [1], ["eta", None]])
def test_measure_of_the_wrong_type_is_a_value_error_everywhere(measure):
    """The API, the sweep's points and the spec's [esmc] table refuse it by name (not a TypeError)."""
    import esmc

    mix = gv.Mixture(mass_ratio=2.0, x1=0.5, phi=0.2, alpha=0.9)
    with pytest.raises(ValueError, match="measure"):
        esmc.simulate(mix, particles=100, replicas=2, duration=1.0, burn_in=0.5, measure=measure, theory=False)
    with pytest.raises(ValueError, match="measure"):
        esweep.plan_sweep([dict(mass_ratio=2.0, x1=0.5, phi=0.2, alpha=0.9)], dict(measure=measure))
    with pytest.raises(ValueError, match=r"\[esmc\] measure"):
        esweep.settings_from_spec({"measure": measure})


def test_the_spec_layer_is_shared_not_copied():
    """granvisc.sweep and esmc.sweep read one format (runkit.sweepspec), each with its own table."""
    import granvisc.sweep as gsweep

    assert gsweep.SpecError is SpecError and esweep.SpecError is SpecError
    assert gsweep.SPEC.names == ("out", "seed", "mixture", "grid", "points", "theory", "run")
    assert esweep.SPEC.names == ("out", "seed", "mixture", "grid", "points", "theory", "esmc", "run")
    assert gsweep.MARKER == esweep.ResultStore.MARKER == gsweep.ResultStore.MARKER  # the folders on disk


def test_the_spec_layer_names_no_client():
    """runkit.sweepspec, like the rest of runkit's engine, knows neither program (by import or by name)."""
    from pathlib import Path

    text = (Path(sweepspec.__file__)).read_text()
    assert "granvisc" not in text and "esmc" not in text
