"""Fault injection and fuzzing of the esmc side: what a user can throw at ``esmc run`` / ``esmc sweep``.

Classes (each test says how many cases it draws; hypothesis is derandomized by default,
tests/conftest.py, so every run checks the same cases):

* command-line arguments of ``esmc run`` and ``esmc sweep`` (hypothesis; parsing and
  validation only: the simulation is replaced by a sentinel, so a case that passes every
  check reaches it and stops);
* checkpoint files truncated at many lengths, with random byte flips, and crafted (wrong
  shapes, dtypes, NaN/inf, huge or negative counters, zero random streams, other
  parameters, missing arrays, pickled objects, bad meta);
* SIGINT/SIGTERM/SIGKILL at seeded random moments of ``esmc run --out`` (a subprocess),
  then ``--resume`` until done: the output must equal an uninterrupted run's, bit for bit;
* two writers on one output (run and sweep);
* far-out parameters (hypothesis over the planner; a few tiny real runs at extreme mixtures).

Every case must end in a named one-line error (exit 2) or a valid result: never a
traceback, a crash, a hang (subprocess timeouts) or a silent NaN.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import warnings
import zipfile

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import granvisc
import esmc
from esmc import api as A
from esmc import driver as D
from esmc import checkpoint as C
from esmc import cli

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

MIX = granvisc.Mixture(masses=[1.0, 0.25], phi=0.2, alpha=0.8)
# shear=0.1: the one-rate run these checkpoints were crafted for (the default is two rates)
KW = dict(particles=200, replicas=2, duration=8.0, burn_in=1.0, shear=0.1, theory=False)
ENV = {**os.environ, "PYTHONWARNINGS": "ignore"}


class Reached(Exception):
    """The fuzzed input passed every check and got to the simulation (which the fuzz tests do not run)."""


@contextlib.contextmanager
def _stubbed(where):
    """Replace the simulation (``D._execute``) and the sweep engine by the sentinel."""
    from runkit import tasks as runner

    def reach(*a, **k):
        raise Reached

    saved = (D._execute, runner.run_tasks)
    D._execute = reach
    runner.run_tasks = reach
    old = os.getcwd()
    os.chdir(where)
    try:
        yield
    finally:
        os.chdir(old)
        D._execute, runner.run_tasks = saved


def _outcome(argv, where):
    """Run ``esmc ARGV`` in-process; returns 'reached', 'error' (one line, exit 2) or 'usage' (argparse)."""
    import io

    err = io.StringIO()
    with _stubbed(where), contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = cli.main(argv)
        except Reached:
            return "reached", ""
        except SystemExit as exc:  # argparse: usage line + error line, exit 2
            assert exc.code == 2, (argv, exc.code, err.getvalue())
            return "usage", err.getvalue()
    text = err.getvalue()
    assert "Traceback" not in text, (argv, text)
    lines = [ln for ln in text.splitlines() if ln.startswith("esmc:")]
    assert rc == 2 and len(lines) == 1 and lines[0].startswith("esmc: error: "), (argv, rc, text)
    return "error", lines[0]


# ------------------------------------------------------------ CLI arguments
NUM = st.sampled_from(["0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "0.5", "2", "1e9", "abc", "", "1,2",
                       "0.2", "auto", "3e-3", "10", "1e-9", "5"])
INT = st.sampled_from(["0", "-3", "1", "2", "3", "200", "10000000000000", "1.5", "x", "1e3"])
FLOAT_FLAGS = ["--mass-ratio", "--size-ratio", "--x1", "--phi", "--alpha", "--duration", "--burn-in", "--time-step",
               "--checkpoint-every"]
INT_FLAGS = ["--particles", "--replicas", "--seed", "--threads", "--max-steps"]
LIST_FLAGS = ["--masses", "--diameters", "--fractions", "--shear"]
LISTS = st.sampled_from(["1", "1,2", "0.5,0.5", "1,-1", "nan,1", "0,1", "1,2,3", ",", "a,b", "0.1,0.2"])
PATHS = ["GOOD/r.npz", "GOOD", "/proc/x.npz", "FILE/x.npz", "NOWHERE/x.npz", "GOOD/existing.npz"]


def _where():
    d = tempfile.mkdtemp(prefix="esmc-fuzz-")
    with open(os.path.join(d, "file"), "w") as fh:
        fh.write("x")
    with open(os.path.join(d, "existing.npz"), "w") as fh:
        fh.write("x")
    return d


def _path(template, d):
    return template.replace("GOOD", d).replace("FILE", os.path.join(d, "file")).replace("NOWHERE",
                                                                                       os.path.join(d, "no", "pe"))


run_args = st.lists(
    st.one_of(
        st.tuples(st.sampled_from(FLOAT_FLAGS), NUM),
        st.tuples(st.sampled_from(INT_FLAGS), INT),
        st.tuples(st.sampled_from(LIST_FLAGS), LISTS),
        st.tuples(st.sampled_from(["--out", "--checkpoint"]), st.sampled_from(PATHS)),
        st.tuples(st.sampled_from(["--estimator"]), st.sampled_from(["plateau", "extrapolate", "fit"])),
        st.tuples(st.sampled_from(["--measure"]), st.sampled_from(["eta", "eta,gamma", "viscosity", ","])),
        st.tuples(st.sampled_from(["--resume", "--overwrite", "--json", "--keep-checkpoint", "--no-theory"]),
                  st.none()),
    ),
    max_size=6,
)


@settings(max_examples=60)
@given(run_args)
def test_fuzzed_run_arguments_run_or_are_one_line_errors(pairs):  # 60 cases
    d = _where()
    argv = ["run", "--no-progress"]
    for flag, value in pairs:
        argv.append(flag)
        if value is not None:
            argv.append(_path(value, d) if flag in ("--out", "--checkpoint") else value)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        kind, line = _outcome(argv, d)
    if kind == "reached":
        # then the outputs were checked: none of the unwritable templates got through
        for flag in ("--out", "--checkpoint"):
            if flag in argv:
                p = argv[argv.index(flag) + 1]
                assert not p.startswith(("/proc", os.path.join(d, "file"))) and not os.path.isdir(p), argv
    # nothing is left behind by a refused or stubbed run but the files the case made
    assert set(os.listdir(d)) <= {"file", "existing.npz"}, (argv, os.listdir(d))


sweep_args = st.lists(
    st.one_of(
        st.tuples(st.sampled_from(["--mass-ratio", "--x1", "--phi", "--alpha", "--duration", "--burn-in",
                                   "--time-step", "--shear"]), NUM),
        st.tuples(st.sampled_from(["--particles", "--replicas", "--seed", "--workers", "--replicas-per-task",
                                   "--dask-local", "--max-steps"]), INT),
        st.tuples(st.just("--param"), st.sampled_from(["phi=0.1,0.2", "alpha=0.5:1:3", "phi=", "bogus=1", "alpha",
                                                       "particles=200,300", "particles=2.5", "phi=0.1:0.3:0",
                                                       "alpha=1e300", "duration=5,10"])),
        st.tuples(st.sampled_from(["--out", "--results"]), st.sampled_from(PATHS)),
        st.tuples(st.just("--measure"), st.sampled_from(["eta", "zeta,c", "nope"])),
    ),
    max_size=6,
)


@settings(max_examples=60)
@given(sweep_args)
def test_fuzzed_sweep_arguments_run_or_are_one_line_errors(pairs):  # 60 cases
    d = _where()
    argv = ["sweep", "--no-progress", "--no-theory"]
    for flag, value in pairs:
        argv += [flag, _path(value, d) if flag in ("--out", "--results") else value]
    if "--out" not in argv:
        argv += ["--out", os.path.join(d, "s.csv")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _outcome(argv, d)


SPECS = [
    "", "seed = -1", "seed = 1.5", "seed = 'x'", "[mixture]\nphi = '0.2'\nalpha = 0.9",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nthermostat = 'false'", "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\ntheory = 2",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nparticles = '200'", "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nbogus = 1",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nreplicas_per_task = 0", "[mixture]\nphi = 0.2\nalpha = true",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[[points]]\nparticles = true", "[grid]\nphi = [0.1, 'a']", "not toml [",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[run]\nworkers = 0", "[mixture]\nmasses = '1,2'\nphi = 0.2\nalpha = 0.9",
    "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nh = 1e-12", "[mixture]\nphi = 0.2\nalpha = 0.9\n[esmc]\nshear = [0.1]",
    "[theory]\nx = 1",
]


@pytest.mark.parametrize("text", SPECS)
def test_fuzzed_sweep_spec_files_run_or_are_one_line_errors(text, tmp_path):  # 19 cases
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _outcome(["sweep", str(spec), "--particles", "200", "--replicas", "2", "--duration", "8",
                  "--out", str(tmp_path / "s.csv")], str(tmp_path))


# -------------------------------------------------------------- checkpoints
@pytest.fixture(scope="module")
def ckpt_bytes(tmp_path_factory):
    """A real checkpoint of an unfinished run of MIX x KW (kept by an interrupt after two kernel calls)."""
    path = str(tmp_path_factory.mktemp("ck") / "c.ckpt.npz")
    real = D.run_kernel
    calls = {"n": 0}

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    D.run_kernel, old_chunk = flaky, D.CHUNK_SECONDS
    D.CHUNK_SECONDS = 0.001
    try:
        with pytest.raises(esmc.SimulationInterrupted):
            esmc.simulate(MIX, checkpoint=path, **KW)
    finally:
        D.run_kernel, D.CHUNK_SECONDS = real, old_chunk
    with open(path, "rb") as fh:
        return fh.read()


def _plan():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return A.plan(MIX, particles=KW["particles"], replicas=KW["replicas"], seed=1, shear=0.1,
                      duration=KW["duration"], burn_in=KW["burn_in"], h=3e-3, estimator="plateau", thermostat=True)


def _load_and_check(path):
    system, params, _, layout = _plan()
    state, meta = C.load(path)
    C.check_run(path, state, meta, params, system, layout["nbins"])
    return state, meta


def test_the_fixture_checkpoint_is_valid(ckpt_bytes, tmp_path):
    path = tmp_path / "c.ckpt.npz"
    path.write_bytes(ckpt_bytes)
    state, meta = _load_and_check(str(path))
    assert 0 < state.ist[:, 0].min() < meta["params"]["total_steps"]


def _cuts(n):
    return sorted({0, 1, 2, 3, 4, 10, 22, 30, 64, 100, n - 1, n - 2, n - 22, n - 100} | {n * k // 30 for k in range(1, 30)})


def test_truncated_checkpoints_are_one_line_errors_naming_the_file(ckpt_bytes, tmp_path):  # 43 cases
    path = str(tmp_path / "t.ckpt.npz")
    cuts = _cuts(len(ckpt_bytes))
    assert len(cuts) >= 40
    for cut in cuts:
        with open(path, "wb") as fh:
            fh.write(ckpt_bytes[:cut])
        with pytest.raises(esmc.CheckpointError) as info:
            _load_and_check(path)
        assert path in str(info.value) and "\n" not in str(info.value), cut


@settings(max_examples=60)
@given(st.lists(st.tuples(st.floats(0.0, 1.0, exclude_max=True), st.integers(1, 255)), min_size=1, max_size=4))
def test_byte_flipped_checkpoints_are_refused_or_load_unchanged(ckpt_bytes, flips):  # 60 cases
    data = bytearray(ckpt_bytes)
    for where, x in flips:
        data[int(where * len(data))] ^= x
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "f.ckpt.npz")
        with open(path, "wb") as fh:
            fh.write(bytes(data))
        try:
            state, meta = _load_and_check(path)
        except esmc.CheckpointError as exc:
            assert path in str(exc) and "\n" not in str(exc)
            return
        # a flip the format does not see (zip metadata such as times) must leave the state as it was
        with open(os.path.join(d, "orig.npz"), "wb") as fh:
            fh.write(ckpt_bytes)
        ref, ref_meta = C.load(os.path.join(d, "orig.npz"))
        assert meta == ref_meta
        for f in ref.FIELDS:
            assert np.array_equal(getattr(state, f), getattr(ref, f)), f


def _mutations():
    """(name, function of (arrays, meta) -> (arrays, meta), expected words of the error)."""
    def setf(field, fn):
        def m(a, meta):
            a = dict(a)
            a[field] = fn(a[field].copy())
            return a, meta
        return m

    def nan_at(x):
        x.flat[x.size // 2] = np.nan
        return x

    def inf_at(x):
        x.flat[0] = np.inf
        return x

    def set_(idx, v):
        def f(x):
            x[idx] = v
            return x
        return f

    out = [
        ("short U", setf("U", lambda x: x[:, :50].copy()), "'U' has shape"),
        ("long U", setf("U", lambda x: np.concatenate([x, x], axis=1)), "'U' has shape"),
        ("U of one replica", setf("U", lambda x: x[:1].copy()), "replicas"),
        ("extra replica everywhere", None, "the run needs"),
        ("U flat", setf("U", lambda x: x.reshape(-1)), "dimensions"),
        ("U float32", setf("U", lambda x: x.astype(np.float32)), "dtype"),
        ("ist float", setf("ist", lambda x: x.astype(np.float64)), "dtype"),
        ("rng int64", setf("rng", lambda x: x.astype(np.int64)), "dtype"),
        ("series wrong bins", setf("series", lambda x: x[:, :-1].copy()), "'series' has shape"),
        ("sums wrong width", setf("sums", lambda x: x[:, :, :-1].copy()), "'sums' has shape"),
        ("st short", setf("st", lambda x: x[:, :-1].copy()), "'st' has shape"),
        ("carry wrong species", setf("carry", lambda x: x[:, :1, :1].copy()), "'carry' has shape"),
        ("NaN velocity", setf("U", nan_at), "non-finite"),
        ("inf velocity", setf("U", inf_at), "non-finite"),
        ("NaN series", setf("series", nan_at), "non-finite"),
        ("NaN sums", setf("sums", nan_at), "non-finite"),
        ("NaN lambda", setf("st", nan_at), "non-finite"),
        ("NaN bound", setf("wmax", nan_at), "non-finite"),
        ("huge step counter", setf("ist", set_((slice(None), 0), 2**62)), "past the run's end"),
        ("step counter + 1", None, "past the run's end"),
        ("negative counter", setf("ist", set_((0, 1), -5)), "negative"),
        ("collisions > candidates", setf("ist", set_((slice(None), 2), 2**40)), "more accepted collisions"),
        ("zero rng", setf("rng", set_(0, 0)), "all zero"),
        ("lambda 0", setf("st", set_((slice(None), 0), 0.0)), "lambda"),
        ("huge bound", setf("wmax", lambda x: x * 1e12), "wmax"),
        ("zero bound", setf("wmax", lambda x: x * 0.0), "wmax"),
        ("carry 5", setf("carry", lambda x: x + 5.0), "carry"),
        ("velocities scaled", setf("U", lambda x: x * 3.0), "do not match the velocities"),
        ("huge velocities", setf("U", lambda x: x * 1e200), "do not match the velocities"),
        ("other seed", lambda a, m: (a, {**m, "params": {**m["params"], "seed": 2}}), "different run"),
        ("other replicas", lambda a, m: (a, {**m, "params": {**m["params"], "replicas": 3}}), "different run"),
        ("no params", lambda a, m: (a, {k: v for k, v in m.items() if k != "params"}), "no run parameters"),
        ("meta a list", lambda a, m: (a, [1, 2]), "unknown checkpoint format"),
        ("other format", lambda a, m: (a, {**m, "format": "esmc-checkpoint-0"}), "unknown checkpoint format"),
        ("wall NaN", lambda a, m: (a, {**m, "wall_seconds": float("nan")}), "wall_seconds"),
        ("wall string", lambda a, m: (a, {**m, "wall_seconds": "1"}), "wall_seconds"),
        ("missing rng", lambda a, m: ({k: v for k, v in a.items() if k != "rng"}, m), "no 'rng' array"),
        ("object array", lambda a, m: ({**a, "U": np.array([object()] * 3)}, m), "holds Python objects"),
    ]
    return out


@pytest.mark.parametrize("name,mutate,words", _mutations(), ids=[m[0] for m in _mutations()])
def test_crafted_checkpoints_are_refused_naming_the_problem(name, mutate, words, ckpt_bytes, tmp_path):  # 38 cases
    src = tmp_path / "orig.npz"
    src.write_bytes(ckpt_bytes)
    state, meta = C.load(str(src))
    arrays = state.arrays()
    if name == "extra replica everywhere":
        arrays = {k: np.concatenate([v, v[:1]]) for k, v in arrays.items()}
    elif name == "step counter + 1":
        arrays["ist"] = arrays["ist"].copy()
        arrays["ist"][:, 0] = meta["params"]["total_steps"] + 1
    else:
        arrays, meta = mutate(arrays, meta)
    path = str(tmp_path / "crafted.ckpt.npz")
    with open(path, "wb") as fh:
        np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)  # an object array is pickled by savez
    with pytest.raises(esmc.CheckpointError) as info:
        _load_and_check(path)
    msg = str(info.value)
    assert words in msg and path in msg and "\n" not in msg, msg


@pytest.mark.parametrize("name", ["short U", "huge bound", "huge velocities"])
def test_crafted_checkpoints_on_the_command_line_are_one_line_errors(name, ckpt_bytes, tmp_path):
    # 3 cases (subprocess: a crash would show)
    src = tmp_path / "orig.npz"
    src.write_bytes(ckpt_bytes)
    state, meta = C.load(str(src))
    mutate = {m[0]: m[1] for m in _mutations()}[name]
    arrays, meta = mutate(state.arrays(), meta)
    path = str(tmp_path / "crafted.ckpt.npz")
    with open(path, "wb") as fh:
        np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)
    p = subprocess.run([sys.executable, "-m", "esmc", "run", "--masses", "1,0.25", "--phi", "0.2", "--alpha", "0.8",
                        "--particles", "200", "--replicas", "2", "--duration", "8", "--burn-in", "1", "--no-theory",
                        "--no-progress", "--checkpoint", path, "--resume"],
                       capture_output=True, text=True, timeout=120, env=ENV)
    assert p.returncode == 2 and "Traceback" not in p.stderr, (p.returncode, p.stderr)
    assert path in p.stderr


def test_a_zip_bomb_header_is_refused_before_reading(tmp_path):  # 1 case
    """A member whose npy header claims a huge array: refused from the sizes, nothing allocated."""
    path = str(tmp_path / "bomb.ckpt.npz")
    header = b"\x93NUMPY\x01\x00" + b"v\x00" + b"{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000000,), }"
    header = header[:8] + (len(header) - 10).to_bytes(2, "little") + header[10:]
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("meta.npy", header)
    with pytest.raises(esmc.CheckpointError, match="truncated or padded"):
        C.load(path)


# ----------------------------------------------------------------- signals
SIGRUN = ["run", "--masses", "1,0.25", "--phi", "0.2", "--alpha", "0.8", "--particles", "400", "--replicas", "2",
          "--seed", "3", "--duration", "300", "--no-theory", "--no-progress", "--checkpoint-every", "0"]


def _npz(path):
    with np.load(path) as z:
        summary = json.loads(str(z["summary"]))
        arrays = {k: z[k].copy() for k in z.files if k != "summary"}
    summary.pop("wall_seconds")
    return summary, arrays


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("ref") / "ref.npz")
    p = subprocess.run([sys.executable, "-m", "esmc", *SIGRUN, "--out", out], capture_output=True, text=True,
                       timeout=300, env=ENV)
    assert p.returncode == 0, p.stderr
    return _npz(out)


def _checkpoint_id(path):
    """The identity of the checkpoint file now (a new one is a new inode: written atomically), or None."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    return st.st_ino, st.st_mtime_ns


def _signal_after_checkpoints(proc, ckpt, sig, n, timeout=240.0):
    """Send ``sig`` to ``proc`` once it has written ``n`` checkpoints of its own; False if it ended first.

    A checkpoint is written only by the run loop (``--checkpoint-every 0``: after every chunk), so the
    signal always reaches esmc's own handlers, never the interpreter's start-up, whose default SIGINT
    handler prints a traceback and exits -2 (the flaky exit of a delay measured in seconds).
    """
    seen, count = _checkpoint_id(ckpt), 0
    deadline = time.monotonic() + timeout
    while proc.poll() is None and time.monotonic() < deadline:
        now = _checkpoint_id(ckpt)
        if now is not None and now != seen:
            seen, count = now, count + 1
            if count >= n:
                proc.send_signal(sig)
                return True
        time.sleep(0.002)
    return False


def _signal_then_resume(tmp_path, plan):
    """Run, signalling as ``plan`` says ((signal, checkpoints) per attempt), resuming until done; returns the output."""
    out = str(tmp_path / "r.npz")
    ckpt = str(tmp_path / "r.ckpt.npz")
    attempts = 0
    for sig, n_ckpt in [*plan, (None, None)]:
        attempts += 1
        args = [sys.executable, "-m", "esmc", *SIGRUN, "--out", out] + (["--resume"] if attempts > 1 else [])
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
        try:
            if sig is not None:
                _signal_after_checkpoints(proc, ckpt, sig, n_ckpt)
            _, err = proc.communicate(timeout=300)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate(timeout=30)
        rc = proc.returncode
        assert "Traceback" not in err, err
        if rc == 0:
            assert not os.path.exists(ckpt) and not os.path.exists(out + ".lock")
            return out
        if rc < 0 and rc != -signal.SIGKILL and os.path.exists(out) and not os.path.exists(ckpt):
            # the signal came after the output was complete and the checkpoint removed, during the
            # interpreter's shutdown (which restores the default handlers after esmc returned): done
            return out
        assert rc in (130, 143, -signal.SIGKILL), (rc, err)
        if rc in (130, 143):
            lines = [ln for ln in err.splitlines() if ln.startswith("esmc:")]
            assert len(lines) == 1 and "--resume" in err, err
        assert not [f for f in os.listdir(tmp_path) if ".tmp-" in f], os.listdir(tmp_path)  # no torn temp files
    pytest.fail("the run did not finish after its last, unsignalled attempt")


def _plans(n, seed):
    """``n`` plans of 1 or 2 signalled attempts: (signal, checkpoints of that attempt before the signal)."""
    rnd = random.Random(seed)
    sigs = [signal.SIGINT, signal.SIGTERM, signal.SIGKILL]
    return [[(sigs[(k + j) % 3], rnd.randint(1, 3)) for j in range(rnd.randint(1, 2))] for k in range(n)]


@pytest.mark.parametrize("plan", _plans(4, seed=11), ids=lambda p: "+".join(f"{s.name}@ckpt{n}" for s, n in p))
def test_signals_then_resume_equal_the_uninterrupted_run(plan, reference, tmp_path):  # 4 cases (6 signals)
    summary, arrays = _npz(_signal_then_resume(tmp_path, plan))
    ref_summary, ref_arrays = reference
    assert summary == ref_summary
    assert arrays.keys() == ref_arrays.keys()
    for k in arrays:
        assert np.array_equal(arrays[k], ref_arrays[k], equal_nan=True), k


@pytest.mark.slow
@pytest.mark.parametrize("plan", _plans(24, seed=12), ids=lambda p: "+".join(f"{s.name}@ckpt{n}" for s, n in p))
def test_many_signal_plans_then_resume_equal_the_uninterrupted_run(plan, reference, tmp_path):  # 24 cases (slow)
    summary, arrays = _npz(_signal_then_resume(tmp_path, plan))
    assert summary == reference[0]
    for k in arrays:
        assert np.array_equal(arrays[k], reference[1][k], equal_nan=True), k


# ------------------------------------------------------------ two writers
def _run_together(args, n):
    """Start ``n`` copies of ``args`` at once; ``[(returncode, stderr), ...]`` (each killed after 300 s)."""
    procs = [subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
             for _ in range(n)]
    results = []
    for p in procs:
        try:
            _, err = p.communicate(timeout=300)
        finally:
            if p.poll() is None:
                p.kill()
                p.communicate(timeout=30)
        results.append((p.returncode, err))
    return results


def test_two_runs_on_one_output_leave_one_complete_output(tmp_path):  # 1 case (2 processes)
    out = str(tmp_path / "r.npz")
    run = list(SIGRUN)
    run[run.index("--duration") + 1] = "100"
    args = [sys.executable, "-m", "esmc", *run, "--out", out]
    results = _run_together(args, 2)
    codes = sorted(rc for rc, _ in results)
    # the second is refused by the lock; or, if the first had finished before it looked, it is a rerun of the same
    # run, which may replace its own output (runkit.outputs' rule)
    assert codes in ([0, 2], [0, 0]), results
    for rc, err in results:
        if rc == 2:
            assert "being written by another esmc process" in err, err
    summary, _ = _npz(out)  # one complete output
    assert summary["eta"] is not None


def test_two_sweeps_on_one_output_leave_one_whole_table(tmp_path):  # 1 case (2 processes)
    out = str(tmp_path / "s.csv")
    args = [sys.executable, "-m", "esmc", "sweep", "--masses", "1", "--phi", "0.2", "--param", "alpha=0.7,0.9",
            "--particles", "300", "--replicas", "2", "--duration", "40", "--no-theory", "--no-progress",
            "--workers", "1", "--out", out]
    results = _run_together(args, 2)
    for rc, err in results:
        assert "Traceback" not in err, err
        assert rc == 0 or (rc == 2 and "being written by another esmc process" in err), results
    assert any(rc == 0 for rc, _ in results)
    with open(out) as fh:
        rows = [ln for ln in fh if not ln.startswith("#")]
    assert len(rows) == 3  # header + 2 points: one whole table, not two interleaved


# ------------------------------------------------------------ far-out ranges
EXTREME = st.sampled_from([0.0, 1e-300, 1e-12, 1e-6, 1e-3, 0.05, 0.3, 1.0, 2.0, 60.0, 1e6, 1e12, 1e300,
                           float("nan"), float("inf"), -1.0])
EXTREME_INT = st.sampled_from([0, 1, 2, 3, 50, 200, 10**6, 10**9, 10**15, -1])


@settings(max_examples=60)
@given(particles=EXTREME_INT, replicas=EXTREME_INT, duration=EXTREME, burn_in=EXTREME,
       h=st.one_of(EXTREME, st.just("auto")), shear=EXTREME, bins=st.one_of(st.none(), EXTREME_INT))
def test_far_out_settings_are_refused_or_bounded(particles, replicas, duration, burn_in, h, shear, bins):  # 60
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            system, params, _, layout = A.plan(MIX, particles=particles, replicas=replicas, seed=1, shear=shear,
                                               duration=duration, burn_in=burn_in, h=h, estimator="plateau",
                                               thermostat=True, bins=bins)
            A.check_memory(system, params["replicas"], layout["nbins"])
    except ValueError as exc:
        assert "\n" not in str(exc)
        return
    # accepted: a run that can be done and measured
    assert params["total_steps"] <= A.MAX_STEPS * 1.01  # rounding up to whole bins: at most one bin more
    assert 1 <= layout["nbins"] <= A.MAX_BINS and 0 < params["h"] < float("inf")
    assert A.state_bytes(system, params["replicas"], layout["nbins"]) < 2**40


FAR_MIXTURES = [
    dict(masses=[1.0], phi=0.0, alpha=0.9),  # Boltzmann limit
    dict(masses=[1.0], phi=0.5, alpha=0.9),  # dense: h must be small
    dict(masses=[1.0], phi=0.2, alpha=0.05),  # very inelastic
    dict(mass_ratio=1e4, x1=0.5, phi=0.1, alpha=0.8),  # extreme mass ratio
    dict(mass_ratio=1.0, size_ratio=8.0, x1=0.1, phi=0.1, alpha=0.8),  # extreme size ratio
    dict(mass_ratio=2.0, x1=0.03, phi=0.1, alpha=0.9),  # a trace species
]


@pytest.mark.parametrize("mix_kw", FAR_MIXTURES, ids=[str(i) for i in range(len(FAR_MIXTURES))])
def test_far_out_mixtures_give_an_error_or_a_finite_result(mix_kw):  # 6 cases
    mix = granvisc.Mixture(**mix_kw)
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            r = esmc.simulate(mix, particles=300, replicas=2, duration=6.0, burn_in=1.0, h="auto", theory=False)
        except ValueError as exc:
            assert "\n" not in str(exc)
            return
    assert time.perf_counter() - t0 < 120
    d = r.to_dict()
    for k in ("eta", "zeta", "pressure", "collisions_per_particle"):
        assert d[k] is None or np.isfinite(d[k]), (k, d[k])
    assert all(np.isfinite(r.gamma)) and all(np.isfinite(r.c))
    # what is doubtful is said by esmc itself (EsmcWarning), never by a numpy overflow/invalid warning
    assert all(issubclass(w.category, esmc.EsmcWarning) for w in caught), [str(w.message) for w in caught]
