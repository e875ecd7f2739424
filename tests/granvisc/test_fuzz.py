"""Fault injection and fuzzing of the granvisc side: CLI arguments, spec files, result-store blocks,
signals to a running sweep, two writers on one output, far-out parameters.

The contract checked everywhere: a user gets either the answer or one line naming the problem
(exit status 2 for bad input, 3 for "no physical solution", 130/143 for Ctrl-C/SIGTERM) -
never a traceback, never a silently wrong or non-finite number, never a deleted or
half-written file.  Deterministic: the hypothesis profile is derandomized (tests/conftest.py),
every loop is bounded, every subprocess has a timeout.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import granvisc as gv
from granvisc import cli
from granvisc.sweep import MARKER
from runkit.files import OutputError
from runkit.store import ResultWarning
from granvisc import status as gst
from granvisc.sweep import theory_sweep

BASE = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
FUZZ = settings(max_examples=60, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
                deadline=None)


def _env():
    return {**os.environ, "PYTHONWARNINGS": "ignore"}


def _main(argv):
    """cli.main in this process: (exit status, stdout, stderr); argparse's SystemExit is an exit status."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # GranviscWarning for phi > 0.5 is expected output, not an error here
        try:
            code = cli.main(argv)
        except SystemExit as e:
            code = e.code
    return code, out.getvalue(), err.getvalue()


def _assert_clean_exit(code, err):
    assert code in (0, 2, 3), (code, err)
    assert "Traceback" not in err
    if code:
        # one line saying what is wrong (argparse: a usage block, then one "error:" line)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert lines and ("error:" in lines[-1] or "no physical solution" in lines[-1]), err
        assert sum("error:" in ln or "no physical solution" in ln for ln in lines) == 1, err


# ------------------------------------------------------------- CLI fuzz
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["0", "1", "-1", "0.5", "1e308", "1e-320", "4", "nan", "inf", "-0", "0x10", "1_0", ""]),
    st.text(alphabet="0123456789.,:-+eE abc", max_size=12),
)
FLAGS = ["--mass-ratio", "--size-ratio", "--x1", "--phi", "--alpha", "--masses", "--diameters", "--fractions"]


@st.composite
def viscosity_args(draw):
    args = ["viscosity"]
    for flag in draw(st.lists(st.sampled_from(FLAGS), max_size=5, unique=True)):
        args += [flag, draw(NUMBERS)]
    if draw(st.booleans()):
        args.append(draw(st.sampled_from(["--no-cumulants", "--json", "--thermostat=free", "--thermostat=cold",
                                          "--bogus"])))
    return args


@FUZZ
@given(args=viscosity_args())
def test_fuzzed_viscosity_arguments_exit_cleanly(args):
    code, out, err = _main(args)
    _assert_clean_exit(code, err)
    if code == 0:
        assert "nan" not in out.lower().split("status")[0] or "--json" in args


@st.composite
def param_spec(draw):
    name = draw(st.sampled_from(["phi", "alpha", "x1", "mass_ratio", "size_ratio", "eta", "PHI", ""]))
    kind = draw(st.integers(0, 2))
    if kind == 0:
        lo, hi = draw(NUMBERS), draw(NUMBERS)
        num = draw(st.sampled_from(["1", "3", "0", "-2", "2.5", "1000000000000", "x"]))
        return f"{name}={lo}:{hi}:{num}"
    if kind == 1:
        return f"{name}=" + ",".join(draw(st.lists(NUMBERS, max_size=3)))
    return draw(st.text(max_size=10))


@FUZZ
@given(params=st.lists(param_spec(), min_size=0, max_size=2), extra=st.lists(st.sampled_from(
    [["--chunk", "0"], ["--chunk", "2"], ["--workers", "0"], ["--thermostat", "free"], ["--no-cumulants"],
     ["--masses", "1,2,3"], ["--phi", "0.7"], ["--keep-results"], ["--dask-local", "0"]]), max_size=2))
def test_fuzzed_sweep_arguments_exit_cleanly(tmp_path_factory, params, extra):
    d = tmp_path_factory.mktemp("cli")
    argv = ["sweep", "--out", str(d / "o.csv"), "--no-progress", "--workers", "1"]
    for p in params:
        argv += ["--param", p]
    for e in extra:
        argv += e
    code, out, err = _main(argv)
    _assert_clean_exit(code, err)
    if code == 0:
        text = (d / "o.csv").read_text()
        assert text.count("\n") >= 2
    assert not list(d.glob(".*.tmp"))  # no temporary file left behind


# ------------------------------------------------------------ spec fuzz
KEYS = {
    None: ["out", "seed", "bogus"],
    "mixture": ["mass_ratio", "size_ratio", "x1", "phi", "alpha", "masses", "fractions", "alpha_ij", "contact",
                "colour"],
    "grid": ["phi", "alpha", "x1", "mass_ratio", "eta"],
    "theory": ["thermostat", "cumulants", "chunk", "engine"],
    "run": ["workers", "results", "hosts"],
}
VALUES = st.one_of(
    st.integers(-3, 5).map(str), st.sampled_from(["0.2", "0.9", "4.0", "1e9", "-0.5", "nan", "inf", "1e400"]),
    st.sampled_from(['"false"', '"true"', '"no"', '"maybe"', '""', '"driven"', '"free"', "true", "false",
                     '"carnahan-starling"', '"boltzmann"', '"x.csv"']),
    st.sampled_from(["[0.1, 0.2]", "[]", "[0.5, \"a\"]", "[[1, 2], [3, 4]]", "[1, 2, 3]",
                     "{start = 0.1, stop = 0.3, num = 3}", "{start = 0, stop = 1, num = 1000000000000}",
                     "{start = 0, stop = 1}", "[0.2, 0.3, 0.5]"]),
)


@st.composite
def spec_text(draw):
    lines = []
    for table, keys in KEYS.items():
        chosen = draw(st.lists(st.sampled_from(keys), max_size=3, unique=True))
        if table is not None and (chosen or draw(st.booleans())):
            lines.append(f"[{table}]")
        for k in chosen:
            lines.append(f"{k} = {draw(VALUES)}")
    if draw(st.integers(0, 9)) == 0:
        lines.append(draw(st.sampled_from(["[grid", "= 3", "phi = ", "[[points]]\nphi = 0.1", "[esmc]\nx = 1"])))
    return "\n".join(lines) + "\n"


@FUZZ
@given(text=spec_text())
def test_fuzzed_spec_files_exit_cleanly_and_are_untouched(tmp_path_factory, text):
    d = tmp_path_factory.mktemp("spec")
    spec = d / "s.toml"
    spec.write_text(text)
    old = os.getcwd()
    os.chdir(d)  # relative out/results in the spec land in the temporary folder
    try:
        code, out, err = _main(["sweep", str(spec), "--no-progress", "--workers", "1"])
    finally:
        os.chdir(old)
    _assert_clean_exit(code, err)
    assert spec.read_text() == text  # the spec itself is never touched


# ----------------------------------------------- crafted result blocks
def _crafted(kind, good: bytes):
    import zipfile

    if kind == "empty":
        return b""
    if kind.startswith("truncated"):
        return good[: int(len(good) * float(kind.split(":")[1]))]
    if kind == "garbage":
        return bytes(np.random.default_rng(0).integers(0, 256, 500, dtype=np.uint8))
    if kind == "flipped":  # one byte changed in the middle (CRC or value damage)
        b = bytearray(good)
        b[len(b) // 2] ^= 0xFF
        return bytes(b)
    buf = io.BytesIO()
    if kind == "zip_without_json":
        with zipfile.ZipFile(buf, "w") as z:
            z.writestr("eta.npy", b"junk")
    elif kind == "pickled_object":
        np.savez(buf, __json__=np.array('{"result": {}}'), eta=np.array([object()], dtype=object))
    elif kind == "json_not_a_dict":
        np.savez(buf, __json__=np.array("[1, 2]"))
    elif kind == "missing_column":
        np.savez(buf, __json__=np.array('{"result": {}, "meta": {}}'))
    elif kind == "wrong_dtype":
        with np.load(io.BytesIO(good)) as f:
            arrays = {k: f[k] for k in f.files}
        arrays["eta"] = np.array(["x"] * arrays["eta"].size)
        np.savez(buf, **arrays)
    elif kind == "meta_not_a_dict":
        with np.load(io.BytesIO(good)) as f:
            arrays = {k: f[k] for k in f.files}
        arrays["__json__"] = np.array('{"result": {}, "meta": 3}')
        np.savez(buf, **arrays)
    return buf.getvalue()


CRAFTED = ["empty", "truncated:0.1", "truncated:0.5", "truncated:0.99", "garbage", "flipped", "zip_without_json",
           "pickled_object", "json_not_a_dict", "missing_column", "wrong_dtype", "meta_not_a_dict"]


@pytest.fixture(scope="module")
def reference_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    grid = {"phi": np.linspace(0.05, 0.3, 4)}
    table, _ = theory_sweep(BASE, grid, chunk=2, results_dir=d / "r", workers=1)
    blocks = {p.name: p.read_bytes() for p in (d / "r").glob("*.npz")}
    return grid, table, blocks


@pytest.mark.parametrize("kind", CRAFTED)
def test_crafted_theory_blocks_are_recomputed(tmp_path, reference_sweep, kind):
    grid, ref, blocks = reference_sweep
    r = tmp_path / "r"
    r.mkdir()
    (r / MARKER).write_text("x")
    names = sorted(blocks)
    for n in names:
        (r / n).write_bytes(blocks[n])
    (r / names[0]).write_bytes(_crafted(kind, blocks[names[0]]))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        table, stats = theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    damaged = [w for w in rec if issubclass(w.category, ResultWarning)]
    if kind == "flipped" and not damaged:  # a flipped byte inside stored padding can be harmless
        assert stats.computed == 0
    else:
        assert len(damaged) == 1 and names[0] in str(damaged[0].message) and stats.computed == 1
    assert not [w for w in rec if not issubclass(w.category, ResultWarning)]
    for k in ("eta", "zeta", "gamma_2", "status"):
        np.testing.assert_array_equal(table[k], ref[k])


@pytest.mark.parametrize("kind", ["fifo", "directory", "dangling_symlink", "symlink_to_dev_zero"])
def test_non_files_named_like_blocks_are_missing_not_hangs(tmp_path, reference_sweep, kind):
    grid, ref, blocks = reference_sweep
    r = tmp_path / "r"
    r.mkdir()
    (r / MARKER).write_text("x")
    names = sorted(blocks)
    for n in names[1:]:
        (r / n).write_bytes(blocks[n])
    victim = r / names[0]
    if kind == "fifo":
        os.mkfifo(victim)
    elif kind == "directory":
        victim.mkdir()
    elif kind == "dangling_symlink":
        victim.symlink_to(tmp_path / "nowhere")
    else:
        victim.symlink_to("/dev/zero")
    try:
        table, stats = theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    except OutputError as e:  # a non-file is never replaced by the block: one clear error naming it
        assert kind != "dangling_symlink" and names[0] in str(e)
        return
    assert kind == "dangling_symlink"  # written through: the link's target is created
    np.testing.assert_array_equal(table["eta"], ref["eta"])


# ----------------------------------------------- signals at random moments
def _sweep_cmd(out, workers):
    return [sys.executable, "-m", "granvisc.cli", "sweep", "--masses", "1,2,3", "--param", "phi=0.01:0.4:1200",
            "--chunk", "10", "--workers", str(workers), "--no-progress", "--out", str(out)]


# the moments (seconds after start-up: the first block file) are drawn once from a fixed seed
MOMENTS = [round(float(t), 2) for t in np.random.default_rng(12).uniform(0.0, 0.8, 4)]


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("moment", MOMENTS[:2])
def test_a_sweep_signalled_at_random_moments_resumes_to_the_bit_for_bit_table(tmp_path, workers, sig, moment):
    import psutil

    out = tmp_path / "o.csv"
    parts = tmp_path / "o.csv.parts"
    p = subprocess.Popen(_sweep_cmd(out, workers), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=_env())
    try:
        deadline = time.time() + 120
        while time.time() < deadline and p.poll() is None and not list(parts.glob("*.npz")):
            time.sleep(0.02)
        time.sleep(moment)
        kids = psutil.Process(p.pid).children(recursive=True) if p.poll() is None else []
        p.send_signal(sig)
        so, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert "Traceback" not in err, err
    if p.returncode == -sig:  # the signal came after the command's work, while the interpreter exited
        assert "wrote 1200 points" in so and out.is_file()
    else:
        assert p.returncode in (0, 130 if sig == signal.SIGINT else 143), err
    time.sleep(0.3)
    assert not [k for k in kids if k.is_running() and k.status() != "zombie"]
    assert not list(parts.glob(".*.tmp")) and not list(tmp_path.glob(".*.tmp"))
    again = subprocess.run(_sweep_cmd(out, 1), capture_output=True, text=True, env=_env(), timeout=300)
    assert again.returncode == 0, again.stderr
    ref = gv.shear_viscosity(gv.Mixture(masses=[1, 2, 3], phi=np.linspace(0.01, 0.4, 1200), alpha=0.9),
                             on_failure="nan")
    rows = out.read_text().splitlines()
    header = rows[0].split(",")
    col = header.index("eta")
    eta = np.array([float(r.split(",")[col]) for r in rows[1:]])
    np.testing.assert_array_equal(eta, ref.eta)  # same engine (chosen once for the grid): bit for bit


# ------------------------------------------------- two writers, one output
def test_two_writers_on_one_output_both_finish_with_one_table(tmp_path):
    out = tmp_path / "o.csv"
    cmd = _sweep_cmd(out, 1)
    ps = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env()) for _ in range(2)]
    try:
        res = [p.communicate(timeout=300) for p in ps]
    finally:
        for p in ps:
            if p.poll() is None:
                p.kill()
                p.communicate()
    for p, (_, err) in zip(ps, res):
        assert p.returncode == 0 and "Traceback" not in err, err
    rows = out.read_text().splitlines()
    assert len(rows) == 1201
    ref = gv.shear_viscosity(gv.Mixture(masses=[1, 2, 3], phi=np.linspace(0.01, 0.4, 1200), alpha=0.9),
                             on_failure="nan")
    col = rows[0].split(",").index("eta")
    np.testing.assert_array_equal(np.array([float(r.split(",")[col]) for r in rows[1:]]), ref.eta)
    assert not list(tmp_path.glob(".*.tmp"))


# ------------------------------------------- far-out parameters, 1 <-> 2
@FUZZ
@given(lm=st.floats(-6, 6), ls=st.floats(-2, 2), x1=st.one_of(st.sampled_from([0.0, 1.0, 1e-12, 1 - 1e-12]),
                                                               st.floats(0, 1)),
       phi=st.one_of(st.sampled_from([0.0, 0.55, 0.599]), st.floats(0, 0.59)),
       a=st.one_of(st.sampled_from([1.0, 1e-3, 1 - 1e-12]), st.floats(1e-3, 1)),
       thermostat=st.sampled_from(["driven", "free"]), cumulants=st.booleans())
def test_far_out_binary_points_keep_the_exchange_symmetry_or_a_flag(lm, ls, x1, phi, a, thermostat, cumulants):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gv.GranviscWarning)  # phi > 0.5 warns by design
        mix = gv.Mixture(masses=[10**lm, 1.0], diameters=[10**ls, 1.0], fractions=[x1, 1 - x1], phi=phi, alpha=a)
        swapped = mix.permuted([1, 0])
    r = gv.shear_viscosity(mix, thermostat, cumulants, on_failure="nan")
    rp = gv.shear_viscosity(swapped, thermostat, cumulants, on_failure="nan")
    for res in (r, rp):
        if not gst.fatal(res.status):  # status 0 (or soft flags): every output finite
            for k in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
                assert np.isfinite(getattr(res, k)), (k, res.status)
            assert np.all(np.isfinite(res.gamma)) and np.all(res.gamma > 0)
        else:  # a fatal flag: NaN outputs, never inf or a number
            assert np.isnan(res.eta)
    assert int(r.status) == int(rp.status)
    if gst.fatal(r.status):
        return
    # both orders solve the same equations from opposite starts; the roots agree to the solver's
    # stop (1e-13 in ln T1/T2) times the conditioning, which for mass ratios up to 1e6 and
    # x1 -> 0 or 1 reaches ~1e-9: 1e-7 is far from any physical tolerance and above that floor
    np.testing.assert_allclose(rp.eta, r.eta, rtol=1e-7)
    np.testing.assert_allclose(rp.gamma, r.gamma[::-1], rtol=1e-7)
