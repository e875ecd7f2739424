"""Manifest of the Sonine-order generated code (standard library only).

Kept apart from :mod:`derivations._manifest` on purpose: the existing generated
modules hash :data:`derivations._manifest.SOURCES`, which include that manifest
itself, so registering new targets there would make every existing generated file
stale.  ``python -m derivations --check`` checks both manifests.
"""

from __future__ import annotations

import hashlib

from ._manifest import HERE, OUT_DIR, ROOT, content_hash, read_hashes, split

#: derivation sources whose content determines the Sonine-order generated code
SOURCES = (
    "symbols.py",
    "sonine.py",
    "sonine_enskog.py",
    "sonine_codegen.py",
    "codegen.py",  # the printers and render() are reused
    "_sonine_manifest.py",
)

#: generated modules (relative to OUT_DIR)
TARGETS = ("sonine.py", "sonine_mp.py", "sonine_enskog.py", "sonine_enskog_mp.py")


def inputs_hash() -> str:
    """SHA-256 over the names and contents of :data:`SOURCES`."""
    h = hashlib.sha256()
    for name in SOURCES:
        h.update(name.encode())
        h.update(b"\0")
        h.update((HERE / name).read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def check() -> list[str]:
    """Problems with the committed Sonine-order generated code (empty list: current)."""
    problems = []
    want = inputs_hash()
    for name in TARGETS:
        path = OUT_DIR / name
        if not path.exists():
            problems.append(f"{path.relative_to(ROOT)}: missing (run python -m derivations)")
            continue
        text = path.read_text()
        hashes = read_hashes(text)
        _, body = split(text)
        if hashes.get("inputs") != want:
            problems.append(f"{path.relative_to(ROOT)}: stale: derivation sources changed since it was generated "
                            "(run python -m derivations)")
        if hashes.get("content") != content_hash(body):
            problems.append(f"{path.relative_to(ROOT)}: edited by hand (content hash mismatch)")
    return problems
