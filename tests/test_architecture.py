"""Who imports whom: runkit knows neither granvisc nor esmc; granvisc (the theory) knows nothing of esmc."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _imported(path: Path) -> set:
    """Top-level package names a module imports (absolute imports; relative ones stay in the package)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("path", sorted((ROOT / "runkit").glob("*.py")), ids=lambda p: p.name)
def test_runkit_imports_neither_granvisc_nor_esmc(path):
    assert not _imported(path) & {"granvisc", "esmc", "derivations"}, path


def test_runkit_engine_names_no_client():
    """The engine's modules take the client's names (marker, install hints, seed prefix) as parameters."""
    for name in ("keys", "signals", "spec", "store", "tables", "tasks"):
        text = (ROOT / "runkit" / f"{name}.py").read_text()
        assert "granvisc" not in text and "esmc" not in text, name


def _modules_loaded(code: str) -> set:
    blocker = (
        "import sys\n"
        "class Block:\n"
        "    def __init__(self, names): self.names = names\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] in self.names: raise ImportError('blocked: ' + name)\n"
        "        return None\n"
    )
    out = subprocess.run([sys.executable, "-c", blocker + code], capture_output=True, text=True, timeout=120,
                         cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return set(out.stdout.split())


def test_runkit_loads_without_granvisc_and_esmc():
    code = ("sys.meta_path.insert(0, Block({'granvisc', 'esmc', 'derivations'}))\n"
            "import runkit, runkit.files, runkit.canonical, runkit.numba_cache, runkit.keys, runkit.signals, "
            "runkit.spec, runkit.store, runkit.tables, runkit.tasks\n"
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))\n")
    loaded = _modules_loaded(code)
    assert "runkit" in loaded and not loaded & {"granvisc", "esmc", "derivations"}


def test_granvisc_loads_without_esmc():
    code = ("sys.meta_path.insert(0, Block({'esmc'}))\n"
            "import granvisc, granvisc.sweep, granvisc.cli, granvisc.cli_args, granvisc.defaults\n"
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))\n")
    loaded = _modules_loaded(code)
    assert "granvisc" in loaded and "esmc" not in loaded


@pytest.mark.parametrize("path", sorted((ROOT / "granvisc").glob("*.py")), ids=lambda p: p.name)
def test_granvisc_source_imports_no_esmc(path):
    assert "esmc" not in _imported(path), path


def test_the_command_lines_import_no_private_names():
    """esmc's and granvisc's CLIs call public API functions only (of granvisc, esmc.sweep and runkit)."""
    for path in (ROOT / "esmc" / "cli.py", ROOT / "granvisc" / "cli.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] in ("granvisc", "runkit"):
                assert not [a.name for a in node.names if a.name.startswith("_")], (path.name, node.module)
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module == "sweep":
                assert not [a.name for a in node.names if a.name.startswith("_")], (path.name, node.module)
    tree = ast.parse((ROOT / "esmc" / "cli.py").read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module == "granvisc.sweep"]
