"""The mutation harness itself (scripts/mutation.py, scripts/mutants.py): its mutants are current.

The harness run is long (every mutant runs tests in a copy of the tree); these checks are fast
and keep it usable: each mutant's search string occurs exactly once in the current tree (so an
edit elsewhere cannot make a mutant silently stale or ambiguous), every stage has mutants, and
the copy the harness tests imports its own packages, not the editable install of the checkout.
"""

import hashlib
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(f"_harness_{name}", ROOT / "scripts" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


M = _load("mutants")
H = _load("mutation")


def test_every_search_string_occurs_exactly_once():
    assert H.check(M.MUTANTS) == []


def test_enough_mutants_on_every_stage():
    assert len(M.MUTANTS) >= 40
    stages = [m["stage"] for m in M.MUTANTS]
    assert set(stages) <= set(M.STAGES)
    for stage in M.STAGES:
        assert stage in stages, stage
    for m in M.MUTANTS:
        assert m["tests"], m["name"]
        if m["file"].startswith("esmc/"):
            assert m["slow"], m["name"]  # a simulation mutant has a slow fallback
        assert m["regen"] == m["file"].startswith("derivations/"), m["name"]


def test_harness_copy_imports_its_own_packages(tmp_path):
    """The mutated copy is what the tests import (cwd first, PYTHONPATH = the copy), and mutating the
    copy leaves the checkout untouched."""
    H.copy_tree(tmp_path)
    paths = H.verify_imports(tmp_path)
    assert len(paths) == 3 and all(Path(p).resolve().is_relative_to(tmp_path.resolve()) for p in paths)
    m = next(x for x in M.MUTANTS if x["stage"] == "contact values")
    before = hashlib.sha256((ROOT / m["file"]).read_bytes()).hexdigest()
    target = tmp_path / m["file"]
    target.write_text(target.read_text().replace(m["old"], m["new"]))
    assert hashlib.sha256((ROOT / m["file"]).read_bytes()).hexdigest() == before
    assert m["new"] in target.read_text()
    # the copy's conftest disables hypothesis's shrinking (only there)
    assert "mutation" in (tmp_path / "tests" / "conftest.py").read_text()
    assert "scripts/mutation.py" not in (ROOT / "tests" / "conftest.py").read_text()


@pytest.mark.parametrize("args", [["--list"], ["--check"]])
def test_harness_cli_list_and_check_count_every_mutant(args, capsys):
    assert H.main(args) == 0
    assert f"{len(M.MUTANTS)} mutants" in capsys.readouterr().out
