"""The layers of the first-Sonine calculation are joined by name, and these checks tie the names together.

* every generated function lists its output names (``OUTPUTS`` of its module), as many as it returns;
* the kernel unpacks every generated function into locals named after those outputs (a common
  prefix allowed, e.g. ``p_`` for the pair (0, 1));
* the status bits exist once (:mod:`granvisc.status`): the kernel defines none of its own;
* the kernel's output row is written at the columns of :mod:`granvisc.fields` only, whose names are
  :class:`granvisc.Result` fields;
* every row of the work arrays has one name and one use.
"""

import ast
import dataclasses
import importlib
import inspect
from pathlib import Path

import numpy as np
import pytest

import granvisc as gv
from granvisc import _engine, fields, status

KERNEL = [importlib.import_module(name) for name in _engine.KERNEL_MODULES]
GENERATED = ["pairs", "fast", "monodisperse", "sonine", "sonine_enskog"]


def _tree(mod):
    return ast.parse(Path(mod.__file__).read_text())


def _generated_callee(mod, call):
    """The generated function a call in kernel module ``mod`` calls (None if it calls something else)."""
    if not isinstance(call, ast.Call) or not isinstance(call.func, ast.Name):
        return None
    fn = getattr(mod, call.func.id, None)
    if inspect.isfunction(fn) and fn.__module__.startswith("granvisc._generated."):
        return fn
    return None


def _outputs(fn):
    return importlib.import_module(fn.__module__).OUTPUTS[fn.__name__]


@pytest.mark.parametrize("name", GENERATED)
def test_every_generated_function_names_its_outputs(name):
    mod = importlib.import_module(f"granvisc._generated.{name}")
    twin = importlib.import_module(f"granvisc._generated.{name}_mp")
    assert set(mod.OUTPUTS) == set(mod.__all__) and twin.OUTPUTS == mod.OUTPUTS
    for fname in mod.__all__:
        fn = getattr(mod, fname)
        args = [0.3 + 0.1 * k for k in range(fn.__code__.co_argcount)]
        got = fn(*args)
        n = len(got) if isinstance(got, tuple) else 1
        names = mod.OUTPUTS[fname]
        assert n == len(names), (name, fname, n, names)
        assert len(set(names)) == len(names) and all(s.isidentifier() for s in names)


def test_kernel_unpacks_the_generated_outputs_by_name():
    checked = set()
    for mod in KERNEL:
        unpacked = set()
        tree = _tree(mod)
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Tuple):
                fn = _generated_callee(mod, node.value)
                if fn is None:
                    continue
                got = [t.id for t in node.targets[0].elts]
                want = _outputs(fn)
                assert len(got) == len(want), (fn.__name__, got, want)
                prefix = got[0][: len(got[0]) - len(want[0])]
                assert got == [prefix + w for w in want], (fn.__name__, got, want)
                unpacked.add(id(node.value))
                checked.add(fn.__name__)
        for node in ast.walk(tree):  # every other call is to a function with a single output
            fn = _generated_callee(mod, node)
            if fn is not None and id(node) not in unpacked:
                assert len(_outputs(fn)) == 1, (mod.__name__, fn.__name__, "called without unpacking its outputs")
    assert {"homogeneous_pair", "homogeneous_self", "viscosity_pair", "viscosity_self", "kinetic_pair",
            "kinetic_self", "reduced_viscosity"} <= checked


def test_status_bits_are_defined_once():
    bits = [n for n, v in vars(status).items() if n.isupper() and isinstance(v, (int, float))]
    assert {"OK", "NO_ROOT", "SINGULAR", "LARGE_CUMULANT", "LARGE_CUMULANT_THRESHOLD"} <= set(bits)
    for mod in KERNEL:
        assigned = {t.id for node in ast.walk(_tree(mod)) if isinstance(node, ast.Assign)
                    for t in node.targets if isinstance(t, ast.Name)}
        assert not assigned & set(bits), (mod.__name__, assigned & set(bits))
        for n in bits:
            if hasattr(mod, n):
                assert getattr(mod, n) == getattr(status, n)
    twin = _engine.kernel("numba") if _numba_available() else None
    if twin is not None:
        assert twin.NO_ROOT == status.NO_ROOT and twin.LARGE_CUMULANT_THRESHOLD == status.LARGE_CUMULANT_THRESHOLD


def _numba_available():
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def test_output_row_is_written_by_field_name():
    names = {"ETA", "ETA_KINETIC", "ETA_COLLISIONAL", "ZETA", "PRESSURE"}
    assert [getattr(fields, n) for n in ("ETA", "ETA_KINETIC", "ETA_COLLISIONAL", "ZETA", "PRESSURE")] == [
        fields.index(c) for c in fields.COLUMNS]
    result_fields = {f.name for f in dataclasses.fields(gv.Result)}
    assert set(fields.COLUMNS) <= result_fields
    k = importlib.import_module("granvisc._kernel")
    src = inspect.getsource(k.solve_point)
    stores = [node for node in ast.walk(ast.parse(src.lstrip()))
              if isinstance(node, ast.Subscript) and isinstance(node.ctx, ast.Store)
              and isinstance(node.value, ast.Name) and node.value.id == "out_scalar"]
    used = {node.slice.id for node in stores if isinstance(node.slice, ast.Name)}
    assert used - {"col"} == names  # (col: the loop that sets the row to NaN first)
    # the row the kernel writes is what Result reports
    mix = gv.Mixture(mass_ratio=4.0, size_ratio=1.5, x1=0.3, phi=0.25, alpha=0.8)
    r = gv.shear_viscosity(mix, engine="python")
    row = np.full(fields.NSCALARS, np.nan)
    m, x, d, chi, alpha, phi = (np.array(np.reshape(a, sh), dtype=float) for a, sh in (
        (mix.masses, (2,)), (mix.fractions, (2,)), (mix.diameters, (2,)), (mix.chi, (2, 2)), (mix.alpha_ij, (2, 2)),
        (mix.phi, ())))
    st = k.solve_point(m, x, d, chi, alpha, float(phi), mix.reference[0], mix.reference[1], 2, True, 1.0, 2, row,
                       np.empty(2), np.empty(2), np.empty(2), np.empty((k.NW1, 2)), np.empty((k.NW2, 2, 2)), False)
    assert st == int(r.status)
    for name in fields.COLUMNS:
        assert row[fields.index(name)] == float(getattr(r, name)), name


def test_every_work_array_row_has_one_name_and_one_use():
    state = KERNEL[0]
    for arr, n in (("W1", state.NW1), ("W2", state.NW2)):
        rows = {}
        for mod in KERNEL:
            for node in ast.walk(_tree(mod)):
                if (isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name)
                        and isinstance(node.value, ast.Subscript) and isinstance(node.value.value, ast.Name)
                        and node.value.value.id == arr and isinstance(node.value.slice, ast.Name)):
                    rows.setdefault(node.value.slice.id, set()).add(node.targets[0].id)
        for row, local in rows.items():
            assert len(local) == 1, f"{arr}[{row}] is used as {sorted(local)}"
        names = [r for r in vars(state) if r.endswith("_") and r.isupper() and isinstance(getattr(state, r), int)
                 and (arr == "W1") == (r in _W1_ROWS)]
        assert sorted(getattr(state, r) for r in names) == list(range(n)), (arr, names)


_W1_ROWS = {"G_", "C_", "ZETA_", "RHS_", "B_", "LOGT_", "F_", "FP_", "TRIAL_", "DL_", "X_", "Z0_", "SCALE_", "RB_", "LM_",
            "KCOEF_"}
