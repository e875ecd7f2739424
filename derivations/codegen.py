"""Write the numeric modules of ``granvisc/_generated`` from the derivations: the one code generator.

Each generated function is a straight-line translation of derived SymPy
expressions after common-subexpression elimination.  Two renderings of the same
expressions are written:

* ``<name>.py`` - floats; plain Python that Numba compiles in nopython mode (the
  library's kernels) and that also runs as is (``math`` functions), or that NumPy
  evaluates on arrays (``numpy`` functions, the Sonine-order modules);
* ``<name>_mp.py`` - the same statements with exact rational constants for
  ``mpmath`` (the tests evaluate it at 50 digits to measure the float code's
  rounding error).

What is emitted is listed in :data:`MODULES`: the first-Sonine modules
(:mod:`derivations.emit_kernel`) and the Sonine-order modules
(:mod:`derivations.emit_sonine`).  Every generated function carries the names of
its outputs (:attr:`Function.names`), written into the module as ``OUTPUTS``
(function name -> output names, in return order); the kernels unpack by those
names (``tests/granvisc/test_kernel_names.py`` ties them).

Half-integer powers are rewritten as integer powers of square roots computed
once at the top of the function (``sqrt`` is far cheaper than ``pow``).  A file
is rewritten only when its content changes; its header holds the SHA-256 of
the derivation sources (:data:`derivations._manifest.SOURCES`) and of its own
body, which ``python -m derivations --check`` verifies without SymPy.
"""

from __future__ import annotations

import inspect
import textwrap
from dataclasses import dataclass
from typing import Callable

import sympy as sp
from sympy.printing.pycode import MpmathPrinter, PythonCodePrinter

from runkit.files import atomic_write_text

from . import _manifest as M


@dataclass
class Function:
    name: str
    args: tuple  # (sympy symbol, python name)
    outputs: tuple  # sympy expressions
    doc: str
    #: square roots the caller passes in: ((base expression, python argument name), ...)
    roots: tuple = ()
    #: named quantities computed first: ((python name, expression of the arguments), ...)
    prelude: tuple = ()
    #: the derived expressions before any rewriting (None: ``outputs`` are those)
    source: tuple = None
    #: a name (a Python identifier) for each output, in return order
    names: tuple = ()


@dataclass
class Module:
    """One generated module (and its ``_mp`` twin)."""

    stem: str
    doc: str
    #: () -> list of :class:`Function` (runs the derivations)
    make: Callable
    #: where the floats' ``pi`` and ``sqrt`` come from: "math" (scalars, Numba) or "numpy" (arrays)
    backend: str = "math"
    #: () -> text of module-level constants written before the functions ("" for none)
    constants: Callable = lambda: ""


# -------------------------------------------------------------------- printing
class _FloatPrinter(PythonCodePrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": False, "standard": "python3"})

    def _print_Rational(self, expr):
        return f"({expr.p}.0/{expr.q}.0)" if expr.q != 1 else f"{expr.p}.0"

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Pow(self, expr, rational=False):
        b, e = expr.as_base_exp()
        if e.is_Integer and e > 0:
            return "(" + "*".join([self.parenthesize(b, 100)] * int(e)) + ")" if int(e) <= 4 else f"{self.parenthesize(b, 100)}**{int(e)}"
        if e.is_Integer and e < 0:
            return f"(1.0/({self._print(b ** (-e))}))"
        return super()._print_Pow(expr, rational=rational)


class _MpPrinter(MpmathPrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": False})

    def _print_Integer(self, expr):
        return f"mpf({int(expr)})"

    def _print_Pow(self, expr, rational=False):
        b, e = expr.as_base_exp()
        if e.is_Integer and e < 0:
            return f"(mpf(1)/({self._print(b ** (-e))}))"
        return super()._print_Pow(expr, rational=rational)


def _sqrt_atoms(exprs, given=()):
    """Replace every half-integer power base**(k/2) by sq**k with sq = sqrt(base).

    ``given`` maps bases to symbols the caller supplies (arguments); other
    bases get a new symbol computed at the top of the function.
    """
    table = {}
    given = {sp.sympify(b): s for b, s in given}

    def rep(e):
        base, ex = e.as_base_exp()
        key = sp.sympify(base)
        if key in given:
            return given[key] ** ex.p
        if key not in table:
            table[key] = sp.Symbol(f"sq{len(table)}", positive=True)
        return table[key] ** ex.p

    is_half = lambda e: e.is_Pow and e.exp.is_Rational and e.exp.q == 2  # noqa: E731
    out = [sp.sympify(e).replace(is_half, rep) for e in exprs]
    return out, [(sym, base) for base, sym in table.items()]


def render(fn: Function, printer) -> str:
    root_syms = [(base, sp.Symbol(py, positive=True)) for base, py in fn.roots]
    outs, sqrts = _sqrt_atoms(fn.outputs, root_syms)
    repl, reduced = sp.cse(outs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    args = ", ".join([py for _, py in fn.args] + [py for _, py in fn.roots])
    rename = {sym: sp.Symbol(py) for sym, py in fn.args}
    lines = [f"def {fn.name}({args}):", textwrap.indent('"""' + inspect.cleandoc(fn.doc) + '\n"""', "    ")]
    for name, e in fn.prelude:
        lines.append(f"    {name} = {printer.doprint(sp.sympify(e).xreplace(rename))}")
    for sym, base in sqrts:
        lines.append(f"    {sym} = sqrt({printer.doprint(base.xreplace(rename))})")
    for sym, e in repl:
        lines.append(f"    {sym} = {printer.doprint(e.xreplace(rename))}")
    if len(reduced) == 1:
        lines.append(f"    return {printer.doprint(reduced[0].xreplace(rename))}")
    else:
        body = ",\n        ".join(printer.doprint(e.xreplace(rename)) for e in reduced)
        lines.append(f"    return (\n        {body},\n    )")
    return "\n".join(lines) + "\n"


def _outputs_table(fns) -> str:
    """The module's ``OUTPUTS`` constant: function name -> the names of its outputs, in return order."""
    for f in fns:
        if len(f.names) != len(f.outputs) or not all(n.isidentifier() for n in f.names):
            raise AssertionError(f"{f.name}: need one identifier per output, got {f.names} for {len(f.outputs)}")
        if len(set(f.names)) != len(f.names):
            raise AssertionError(f"{f.name}: output names repeat: {f.names}")
    rows = []
    for f in fns:
        names = textwrap.fill(", ".join(repr(n) for n in f.names) + ("," if len(f.names) == 1 else ""), 100,
                              initial_indent=" " * 8, subsequent_indent=" " * 8, break_on_hyphens=False)
        rows.append(f"    {f.name!r}: (\n{names}\n    ),")
    return "#: output names of every function, in return order\nOUTPUTS = {\n" + "\n".join(rows) + "\n}\n"


# ----------------------------------------------------------------- what to emit
def modules() -> list:
    """Every generated module (imports the derivations)."""
    from . import emit_kernel as K
    from . import emit_sonine as S

    return [
        Module("pairs", "Pair collision integrals of the homogeneous state and of the shear viscosity.",
               K.pair_functions),
        Module("fast", "Combined pair functions used by the kernel (same integrals, shared subexpressions).",
               K.fast_functions),
        Module("monodisperse", "Closed forms for one species (reduced units (60)-(61)).", K.monodisperse_functions),
        # hard disks (d = 2): the same derivations at d = 2, same function names and outputs
        Module("pairs_d2", "Pair collision integrals of hard disks (d = 2): homogeneous state and shear viscosity.",
               lambda: K.pair_functions(2)),
        Module("fast_d2", "Combined pair functions of hard disks (d = 2) used by the kernel.",
               lambda: K.fast_functions(2)),
        Module("monodisperse_d2", "Closed forms for one species of hard disks (d = 2).",
               lambda: K.monodisperse_functions(2)),
        *S.sonine_modules(),  # sonine, sonine_enskog (d = 3), sonine_d2, sonine_enskog_d2 (d = 2)
    ]


_RENDERED_FOR = {"math": "float64 (plain Python / Numba nopython)", "numpy": "float64 (NumPy; floats or arrays)"}


def _header(inputs, body, rendered_for):
    return (
        "# " + "-" * 76 + "\n"
        "# GENERATED by `python -m derivations` -- do not edit by hand.\n"
        "# derivation sources: " + ", ".join(f"derivations/{s}" for s in M.SOURCES) + "\n"
        f"# inputs-sha256: {inputs}\n"
        f"# content-sha256: {M.content_hash(body)}\n"
        f"# rendered for: {rendered_for}\n"
        "# " + "-" * 76 + "\n" + M.BODY_MARK
    )


def build_module(mod: Module, inputs: str) -> dict:
    """{file name: text} of one module and its ``_mp`` twin."""
    fns = mod.make()
    files = {}
    consts = mod.constants()
    for mp in (False, True):
        printer = _MpPrinter() if mp else _FloatPrinter()
        imports = "from mpmath import mpf, pi, sqrt\n" if mp else f"from {mod.backend} import pi, sqrt\n"
        names = ", ".join(repr(f.name) for f in fns)
        body = (
            f'"""{mod.doc}\n\nGenerated from the SymPy derivations; see derivations/codegen.py.\n"""\n\n'
            f"{imports}\n__all__ = [{names}]\n\n" + (f"{consts}\n" if consts else "") + _outputs_table(fns) + "\n\n"
            + "\n\n".join(render(f, printer) for f in fns)
        )
        rendered_for = "mpmath (exact rational constants)" if mp else _RENDERED_FOR[mod.backend]
        files[f"{mod.stem}{'_mp' if mp else ''}.py"] = _header(inputs, body, rendered_for) + body
    return files


def build() -> dict:
    """{file name: text} of every generated module (runs the derivations)."""
    inputs = M.inputs_hash()
    files = {}
    for mod in modules():
        files.update(build_module(mod, inputs))
    if sorted(files) != sorted(M.TARGETS):
        raise AssertionError(f"derivations._manifest.TARGETS {sorted(M.TARGETS)} != the generated files {sorted(files)}")
    return files


def write(files=None) -> list:
    """Write the generated modules; returns the names of files that changed."""
    files = build() if files is None else files
    M.OUT_DIR.mkdir(parents=True, exist_ok=True)
    init = M.OUT_DIR / "__init__.py"
    if not init.exists():
        atomic_write_text(init, '"""Generated numeric code (see derivations/codegen.py). Do not edit."""\n')
    changed = []
    for name, text in files.items():
        path = M.OUT_DIR / name
        if path.exists() and path.read_text() == text:
            continue
        atomic_write_text(path, text)
        changed.append(name)
    return changed


def verify() -> list:
    """Regenerate in memory and list committed files whose text differs (slow: runs SymPy)."""
    files = build()
    return [name for name, text in files.items() if not (M.OUT_DIR / name).exists() or (M.OUT_DIR / name).read_text() != text]
