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


# ------------------------------------------------------------------ import circles
#: the packages whose modules may not import each other in a circle (derivations -> generated code -> granvisc)
CIRCLE_FREE_PACKAGES = ("granvisc", "derivations")


def _module_files(package: str) -> dict:
    """{dotted module name: path} of every module of ``package`` (subpackages included; a package is its __init__)."""
    files = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if "__pycache__" in parts:
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        files[".".join(parts)] = path
    return files


def _import_edges(name: str, path: Path, known: set) -> set:
    """The modules of ``known`` that module ``name`` (file ``path``) imports, anywhere in it.

    Module-level and function-level imports, absolute and relative.  ``import a.b`` and
    ``from a import b`` where ``a.b`` is a module import ``a.b``; ``from a import f`` (f not a
    module) imports ``a`` (a package: its ``__init__``).  The parent packages that Python
    initialises on the way are not counted: they are initialised before any of their modules runs.
    """
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    edges = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            edges.update(a.name for a in node.names if a.name in known)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                if sub in known:
                    edges.add(sub)
                elif source in known:
                    edges.add(source)
    edges.discard(name)
    return edges


def _import_graph() -> dict:
    files = {}
    for package in CIRCLE_FREE_PACKAGES:
        files.update(_module_files(package))
    known = set(files)
    return {name: _import_edges(name, path, known) for name, path in files.items()}


def _circles(graph: dict) -> list:
    """The import circles of ``graph``: one shortest closed path per strongly connected component (Tarjan)."""
    index, low, stack, on_stack, components = {}, {}, [], set(), []

    def visit(v):  # recursion depth <= number of modules (about 60)
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                components.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    circles = []
    for comp in components:
        inside = set(comp)
        start = comp[0]
        # breadth-first from start back to start inside the component: a shortest circle through it
        prev, frontier, found = {start: None}, [start], None
        while frontier and found is None:
            nxt = []
            for v in frontier:
                for w in sorted(graph[v] & inside):
                    if w == start:
                        found = v
                        break
                    if w not in prev:
                        prev[w] = v
                        nxt.append(w)
                if found is not None:
                    break
            frontier = nxt
        path = [start]
        v = found
        while v is not None and v != start:
            path.append(v)
            v = prev[v]
        circles.append(" -> ".join([start] + path[1:][::-1] + [start]) + f"   (component: {', '.join(comp)})")
    return circles


def test_import_circle_finder_finds_a_planted_circle():
    """The finder reports a circle of three and ignores a chain (so the test below can fail)."""
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert _circles(graph) == ["a -> b -> c -> a   (component: a, b, c)"]
    assert _circles({"a": {"b"}, "b": set()}) == []


def test_import_edges_resolve_relative_and_function_level_imports(tmp_path):
    """``from . import x``, ``from .x import f``, ``from .. import y`` and an import inside a function are edges."""
    pkg = tmp_path / "p" / "q"
    pkg.mkdir(parents=True)
    src = pkg / "m.py"
    src.write_text("from . import x\nfrom .z import f\nfrom .. import y\ndef g():\n    import p.w\n")
    known = {"p", "p.y", "p.w", "p.q", "p.q.x", "p.q.z", "p.q.m"}
    assert _import_edges("p.q.m", src, known) == {"p.q.x", "p.q.z", "p.y", "p.w"}


def test_granvisc_and_derivations_have_no_import_circles():
    """No module of granvisc/ or derivations/ imports itself through others (module- or function-level)."""
    graph = _import_graph()
    assert len(graph) > 20  # the scan found the packages' modules (about 60), not an empty folder
    circles = _circles(graph)
    assert not circles, "import circles:\n" + "\n".join(circles)
