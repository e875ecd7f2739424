"""The generated modules are current, untouched, and exactly what the derivations produce."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from derivations import _manifest

ROOT = Path(__file__).resolve().parents[2]


def test_check_passes_on_committed_code():
    """`python -m derivations --check` (what CI and hooks run) exits 0."""
    out = subprocess.run([sys.executable, "-m", "derivations", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_check_detects_stale_and_edited_code(tmp_path, monkeypatch):
    """A changed derivation source makes every file stale; a hand edit breaks the content hash."""
    src = tmp_path / "derivations"
    shutil.copytree(ROOT / "derivations", src, ignore=shutil.ignore_patterns("__pycache__"))
    gen = tmp_path / "granvisc" / "_generated"
    shutil.copytree(ROOT / "granvisc" / "_generated", gen, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(_manifest, "HERE", src)
    monkeypatch.setattr(_manifest, "ROOT", tmp_path)
    monkeypatch.setattr(_manifest, "OUT_DIR", gen)
    assert _manifest.check() == []
    (src / "viscosity.py").write_text((src / "viscosity.py").read_text() + "\n# touched\n")
    assert len([p for p in _manifest.check() if "stale" in p]) == len(_manifest.TARGETS)
    shutil.copy(ROOT / "derivations" / "viscosity.py", src / "viscosity.py")
    target = gen / "pairs.py"
    target.write_text(target.read_text().replace("sqrt(pi)", "sqrt(pi + 0)", 1))
    assert [p for p in _manifest.check() if "edited by hand" in p] == ["granvisc/_generated/pairs.py: edited by hand (content hash mismatch)"]


@pytest.mark.sympy
def test_regeneration_reproduces_the_committed_files():
    """Re-running the derivations gives byte-identical modules (``python -m derivations --verify``)."""
    pytest.importorskip("sympy")
    from derivations import codegen

    assert codegen.verify() == []


def test_float_and_mpmath_renderings_agree():
    """The two renderings of the same expressions agree to float rounding at a generic point."""
    mpmath = pytest.importorskip("mpmath")
    from granvisc._generated import monodisperse as F
    from granvisc._generated import monodisperse_mp as Fm
    from granvisc._generated import pairs as P
    from granvisc._generated import pairs_mp as Pm

    with mpmath.workdps(50):
        for mod, mp_mod, args in ((P, Pm, (0.3, 1.7, 0.2, 0.8)), (F, Fm, None)):
            for name in mod.__all__:
                fn, fm = getattr(mod, name), getattr(mp_mod, name)
                a = args or (0.8, 0.3, 1.9, 1.0, 0.05)[: fn.__code__.co_argcount]
                x = fn(*a)
                y = fm(*[mpmath.mpf(v) for v in a])
                x = x if isinstance(x, tuple) else (x,)
                y = y if isinstance(y, tuple) else (y,)
                for u, v in zip(x, y):
                    assert abs(u - float(v)) <= 1e-14 * max(abs(float(v)), 1e-300) + 1e-300, name


@pytest.mark.sympy
def test_generated_functions_equal_their_derivations():
    """Every generated float function, at random points, against its derived SymPy expression (30 digits).

    Checks the printers and the algebraic rewriting (Horner in A, the (delta, D) forms, caller-supplied
    roots) in one go; 1e-12 relative is rounding of the float code far from any cancellation.
    """
    sp = pytest.importorskip("sympy")
    import importlib

    from derivations import emit_kernel
    from derivations.symbols import alpha, b1, b2, mu

    rng = __import__("numpy").random.default_rng(5)
    mods = {"pairs": emit_kernel.pair_functions, "fast": emit_kernel.fast_functions,
            "monodisperse": emit_kernel.monodisperse_functions}
    for modname, make in mods.items():
        gen = importlib.import_module(f"granvisc._generated.{modname}")
        for fn in make():
            for _ in range(3):
                vals = {sym: float(rng.uniform(0.2, 3.0)) for sym, _ in fn.args}
                vals[alpha] = float(rng.uniform(0.3, 0.99))
                if mu in vals:
                    vals[mu] = float(rng.uniform(0.1, 0.9))
                for sym, name in fn.args:
                    if name == "mu_ij":
                        vals[sym] = 1 - vals[mu]
                    if name == "D":
                        vals[sym] = (1 - vals[mu]) * vals[b2] - vals[mu] * vals[b1]
                    if name == "kappa":  # xi/zeta: 1 driven, 0 free
                        vals[sym] = float(rng.choice([0.0, 1.0]))
                args = [vals[sym] for sym, _ in fn.args]
                args += [float(sp.sqrt(base.subs(vals)).evalf(30)) for base, _ in fn.roots]
                got = getattr(gen, fn.name)(*args)
                got = got if isinstance(got, tuple) else (got,)
                src = fn.source if fn.source is not None else fn.outputs
                for k, (g, e) in enumerate(zip(got, src)):
                    want = float(sp.sympify(e).subs(vals).evalf(30))
                    assert abs(g - want) <= 1e-12 * abs(want) + 1e-14, (modname, fn.name, k, g, want)
