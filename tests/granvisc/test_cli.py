"""The granvisc command line."""

import csv
import json
import subprocess
import sys

import pytest

import granvisc as gv
from granvisc import cli


def run(*args):
    return subprocess.run([sys.executable, "-m", "granvisc.cli", *args], capture_output=True, text=True)


def test_no_arguments_prints_the_default_mixture(capsys):
    assert cli.main([]) == 0
    out = capsys.readouterr().out
    r = gv.shear_viscosity(gv.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=0.9))
    assert f"{float(r.eta): .6f}" in out and "status     ok" in out
    assert "m1/m2 = 4, sigma1/sigma2 = 1, x1 = 0.5, phi = 0.2, alpha = 0.9" in out


def test_viscosity_json_matches_the_api(capsys):
    args = ["viscosity", "--mass-ratio", "2", "--size-ratio", "1.5", "--x1", "0.3", "--phi", "0.25", "--alpha", "0.7",
            "--thermostat", "free", "--no-cumulants", "--json"]
    assert cli.main(args) == 0
    d = json.loads(capsys.readouterr().out)
    r = gv.shear_viscosity(gv.Mixture(mass_ratio=2, size_ratio=1.5, x1=0.3, phi=0.25, alpha=0.7), "free", False)
    assert d["eta"] == float(r.eta) and d["gamma"] == r.gamma.tolist() and d["c"] == [0.0, 0.0]
    assert d["thermostat"] == "free" and d["cumulants"] is False


def test_many_species_json_has_one_gamma_per_species(capsys):
    assert cli.main(["viscosity", "--masses", "4,1,2", "--diameters", "1,1,1.5", "--fractions", ".2,.5,.3",
                     "--phi", "0.3", "--alpha", "0.8", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["gamma"]) == 3


@pytest.mark.parametrize(
    "args, message",
    [
        (["viscosity", "--alpha", "1.5"], "alpha must lie in (0, 1]"),
        (["viscosity", "--phi", "0.7"], "phi must lie in [0, 0.6)"),
        (["viscosity", "--mass-ratio", "-1"], "mass_ratio must lie in (0, inf)"),
        (["viscosity", "--masses", "1,2", "--fractions", "0.5,0.6"], "fractions must sum to 1"),
        (["sweep", "--out", "x.csv"], "needs at least one --param"),
    ],
)
def test_bad_input_is_one_clear_line(args, message):
    out = run(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("granvisc: error:")


def test_no_physical_solution_exits_3():
    # very strong dissipation, dense: eta_k < 0 in the first Sonine approximation
    out = run("viscosity", "--masses", "1", "--phi", "0.5", "--alpha", "0.05", "--thermostat", "driven")
    r = gv.shear_viscosity(gv.Mixture(masses=[1], phi=0.5, alpha=0.05), on_failure="nan")
    assert r.status & gv.status.NEGATIVE_ETA_K  # (58): 1 - (2/5)(1+alpha)(1-3 alpha) phi chi < 0 here
    assert out.returncode == 3 and "no physical solution" in out.stderr


def test_sweep_writes_the_grid(tmp_path):
    path = tmp_path / "s.csv"
    assert cli.main(["sweep", "--param", "alpha=0.6:1:3", "--param", "phi=0,0.2", "--out", str(path)]) == 0
    with path.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 6
    row = rows[-1]
    r = gv.shear_viscosity(gv.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=1.0))
    assert float(row["eta"]) == float(r.eta) and float(row["alpha"]) == 1.0 and row["status_text"] == "ok"
