"""The layout of esmc's sources: a public facade, one module for the array layouts, a collision stage split by
step, and no use of granvisc's sweep internals (esmc builds on runkit's spec layer and granvisc's public API)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ESMC = sorted((ROOT / "esmc").glob("*.py"))
LAYOUT = re.compile(r"^(CF|ST|IS|PR|A|M|Q|P|S|MEAS)_[A-Z0-9_]+$|^N(CF|ST|IST|PAIR|ACC|SUM)$")


def _tree(path):
    return ast.parse(path.read_text(), str(path))


def test_the_api_facade_imports_and_defines_public_names_only():
    tree = _tree(ROOT / "esmc" / "api.py")
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert not [a.name for a in node.names if a.name.startswith("_")], node.module
            assert not [a.asname for a in node.names if a.asname and a.asname.startswith("_")], node.module
        if isinstance(node, ast.Import):
            assert not [a.asname for a in node.names if a.asname and a.asname.startswith("_")]
    private = [t.id for node in tree.body if isinstance(node, ast.Assign) for t in node.targets
               if isinstance(t, ast.Name) and t.id.startswith("_") and not t.id.startswith("__")]
    assert not private, private


def test_no_esmc_module_imports_a_private_name_of_another():
    for path in ESMC:
        for node in ast.walk(_tree(path)):
            if isinstance(node, ast.ImportFrom) and (node.level == 1 or (node.module or "").startswith("esmc")):
                # private modules (from . import _numba) are fine; private names from a module are not
                if node.module is not None:
                    assert not [a.name for a in node.names if a.name.startswith("_")], (path.name, node.module)


def test_the_array_layouts_are_defined_in_esmc_layout_only():
    owners = {}
    for path in ESMC:
        for node in _tree(path).body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            for t in targets:
                names = [e.id for e in t.elts] if isinstance(t, ast.Tuple) else [getattr(t, "id", "")]
                for n in names:
                    if LAYOUT.match(n):
                        owners.setdefault(n, []).append(path.name)
    assert owners and all(v == ["layout.py"] for v in owners.values()), {k: v for k, v in owners.items()
                                                                          if v != ["layout.py"]}
    assert {"CF_A", "ST_LAM", "IS_STEP", "PR_RATE", "A_PC", "M_XX", "S_PC", "MEAS_PC"} <= set(owners)


def test_the_collision_stage_is_split_by_step():
    """collide() calls one function per step; none of the stage's functions is long (271 lines before)."""
    tree = _tree(ROOT / "esmc" / "collide.py")
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    called = {c.func.id for c in ast.walk(funcs["collide"]) if isinstance(c, ast.Call) and isinstance(c.func, ast.Name)}
    steps = {"pair_draws", "draw_candidates", "approach_speeds", "rao_blackwell_transfer", "rao_blackwell_dissipation",
             "accepted_candidate", "scatter", "literal_transfer"}
    assert steps <= called
    for name, f in funcs.items():
        code_lines = f.end_lineno - f.body[0].end_lineno  # after the docstring
        assert code_lines <= 90, (name, code_lines)


def test_esmc_uses_no_granvisc_sweep_internals():
    for path in ESMC:
        for node in ast.walk(_tree(path)):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert node.module != "granvisc.sweep", path.name
                if node.module == "granvisc":
                    assert "sweep" not in [a.name for a in node.names], path.name
            if isinstance(node, ast.Import):
                assert "granvisc.sweep" not in [a.name for a in node.names], path.name
