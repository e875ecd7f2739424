"""Regenerate ``granvisc/_generated``: the stale modules only, each from its own derivations.

The modules are those of :data:`derivations._manifest.MODULES`; each is built by its
emitter (``derivations.<emitter>.module(kind, dimension)``, a
:class:`derivations.codegen.Module`) and rendered by :mod:`derivations.codegen`, with
the module's own inputs hash (:func:`derivations._manifest.inputs_hash`) in its header.
A module is stale when a file of it is missing, its inputs hash differs from that
of the current derivation sources, or its content hash shows a hand edit
(:func:`derivations._manifest.stale`).  A file is rewritten (atomically) only when
its text changes.

Import order, one way: ``generate`` -> the emitters -> ``codegen`` -> ``_manifest``.
"""

from __future__ import annotations

import importlib

from runkit.files import atomic_write_text

from . import _manifest as M
from . import codegen

_INIT = '"""Generated numeric code (see derivations/codegen.py). Do not edit."""\n'


def module_of(target: M.Target) -> codegen.Module:
    """The :class:`derivations.codegen.Module` of ``target`` (imports its emitter and so SymPy)."""
    emitter = importlib.import_module(f"{__package__}.{target.emitter}")
    mod = emitter.module(target.kind, target.dimension)
    if mod.stem != target.stem:
        raise AssertionError(f"derivations.{target.emitter}.module({target.kind!r}, {target.dimension}) "
                             f"renders {mod.stem!r}, the manifest says {target.stem!r}")
    return mod


def build(targets=None) -> dict:
    """{file name: text} of ``targets`` (default: every module); runs their derivations."""
    files = {}
    for target in M.MODULES if targets is None else targets:
        files.update(codegen.build_module(module_of(target), M.inputs_hash(target), target.about(),
                                          M.sources(target)))
    return files


def write(files: dict) -> list:
    """Write ``files`` ({name: text}) into granvisc/_generated; returns the names whose text changed."""
    M.OUT_DIR.mkdir(parents=True, exist_ok=True)
    init = M.OUT_DIR / "__init__.py"
    if not init.exists():
        atomic_write_text(init, _INIT)
    changed = []
    for name, text in files.items():
        path = M.OUT_DIR / name
        if path.exists() and path.read_text() == text:
            continue
        atomic_write_text(path, text)
        changed.append(name)
    return changed


def regenerate(everything: bool = False, build=build) -> tuple:
    """(the stale targets, the files rewritten): rebuild the stale modules (``everything``: all of them)."""
    targets = list(M.MODULES) if everything else list(M.stale())
    if not targets:
        return [], []
    return targets, write(build(targets))


def verify(targets=None) -> list:
    """Regenerate in memory and list committed files whose text differs (slow: runs SymPy)."""
    files = build(targets)
    return [name for name, text in files.items()
            if not (M.OUT_DIR / name).exists() or (M.OUT_DIR / name).read_text() != text]
