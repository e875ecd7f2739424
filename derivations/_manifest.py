"""What the generated code depends on, and how its headers are read (standard library only).

``python -m derivations --check`` must run without SymPy (it runs in hooks and
CI before anything heavy is imported), so the hashing and the header format
live here, apart from the derivations themselves.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT_DIR = ROOT / "granvisc" / "_generated"

#: derivation sources whose content determines the generated code (one list for every generated module)
SOURCES = (
    "symbols.py",
    "dimension.py",
    "angular.py",
    "gaussian.py",
    "collision.py",
    "homogeneous.py",
    "viscosity.py",
    "monodisperse.py",
    "sonine.py",
    "sonine_enskog.py",
    "codegen.py",
    "emit_kernel.py",
    "emit_sonine.py",
    "_manifest.py",
)

#: generated modules (relative to OUT_DIR): the first-Sonine kernel's and the Sonine-order ones
TARGETS = (
    "pairs.py",
    "pairs_mp.py",
    "fast.py",
    "fast_mp.py",
    "monodisperse.py",
    "monodisperse_mp.py",
    "pairs_d2.py",
    "pairs_d2_mp.py",
    "fast_d2.py",
    "fast_d2_mp.py",
    "monodisperse_d2.py",
    "monodisperse_d2_mp.py",
    "sonine.py",
    "sonine_mp.py",
    "sonine_enskog.py",
    "sonine_enskog_mp.py",
    "sonine_d2.py", "sonine_d2_mp.py", "sonine_enskog_d2.py", "sonine_enskog_d2_mp.py",
)

HEADER_RE = re.compile(r"^# (inputs|content)-sha256: ([0-9a-f]{64})$", re.M)
BODY_MARK = "# ---- end of header ----\n"


def inputs_hash() -> str:
    """SHA-256 over the names and contents of :data:`SOURCES`."""
    h = hashlib.sha256()
    for name in SOURCES:
        h.update(name.encode())
        h.update(b"\0")
        h.update((HERE / name).read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def content_hash(body: str) -> str:
    return hashlib.sha256(body.encode()).hexdigest()


def split(text: str):
    """(header, body) of a generated file; body is everything after :data:`BODY_MARK`."""
    if BODY_MARK not in text:
        return text, ""
    head, body = text.split(BODY_MARK, 1)
    return head, body


def read_hashes(text: str) -> dict:
    head, _ = split(text)
    return dict(HEADER_RE.findall(head))


def check() -> list[str]:
    """Problems with the committed generated code (empty list: current)."""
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
            problems.append(
                f"{path.relative_to(ROOT)}: stale: derivation sources changed since it was generated "
                "(run python -m derivations)"
            )
        if hashes.get("content") != content_hash(body):
            problems.append(f"{path.relative_to(ROOT)}: edited by hand (content hash mismatch)")
    return problems
