"""Failure modes of the granvisc side: results folders and atomic writes, engine agreement on far-out
points, strict bools, states and mixtures that cannot be mixed up or changed, damaged result blocks,
unwritable outputs, signals, limits and the engine choice.

One regression test per defect of the reliability review (its items 1-14 and the smaller ones head
the sections below); each test's name says the behaviour it pins down.  Expected values come from independent sources
(another API path, the 50-digit reference, the definition of a file mode), never from
a number printed by the code under test.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import stat
import subprocess
import sys
import time

import numpy as np
import pytest

import granvisc as gv
from granvisc import _engine, cli
from granvisc.sweep import MARKER, ResultStore
from runkit import tasks as engine
from runkit.files import OutputError, atomic_write
from runkit.keys import key_of
from runkit.store import ResultWarning
from granvisc import status as gst
from granvisc.sweep import MAX_GRID_POINTS, SpecError, load_spec, theory_sweep
from granvisc.validate import strict_bool

BASE = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
SWEEP = ["sweep", "--param", "phi=0.1,0.2", "--workers", "1", "--no-progress"]


def _env():
    return {**os.environ, "PYTHONWARNINGS": "ignore"}


# ------------------------------------------------------------ 1. data loss
def test_a_foreign_results_folder_is_refused_and_untouched(tmp_path, capsys, monkeypatch):
    keep = tmp_path / "keep"
    keep.mkdir()
    (keep / "thesis.txt").write_text("x")
    monkeypatch.chdir(tmp_path)
    assert cli.main([*SWEEP, "--out", "p.csv", "--results", "keep"]) == 2
    err = capsys.readouterr().err
    assert "keep" in err and "not created by granvisc" in err and err.count("\n") == 1
    assert (keep / "thesis.txt").read_text() == "x" and not (tmp_path / "p.csv").exists()
    # "--results ." (the working directory) is refused the same way and nothing is removed
    assert cli.main([*SWEEP, "--out", "p.csv", "--results", "."]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep"]


def test_the_table_inside_its_results_folder_survives(tmp_path, capsys):
    d = tmp_path / "d"
    assert cli.main([*SWEEP, "--out", str(d / "t.csv"), "--results", str(d)]) == 0
    rows = (d / "t.csv").read_text().splitlines()
    assert len(rows) == 3  # header + 2 points
    # only the store's own block files are removed
    assert not [p for p in d.iterdir() if p.suffix in (".json", ".npz")]


def test_discard_deletes_only_the_store_files(tmp_path):
    store = ResultStore(tmp_path / "r")
    store.claim()
    store.save("0123456789abcdef0123", {"v": 1})
    (tmp_path / "r" / "notes.txt").write_text("mine")
    (tmp_path / "r" / "0123456789abcdef0123.json.bak").write_text("mine too")
    store.discard()
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == [MARKER, "0123456789abcdef0123.json.bak",
                                                                   "notes.txt"]


# ------------------------------------------------- 2. atomic write targets
def test_a_device_or_fifo_is_never_replaced(tmp_path, capsys):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    assert cli.main([*SWEEP, "--out", str(fifo)]) == 2
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert "not a regular file" in capsys.readouterr().err
    if os.path.exists("/dev/full"):
        assert cli.main([*SWEEP, "--out", "/dev/full", "--results", str(tmp_path / "r")]) == 2
        assert stat.S_ISCHR(os.lstat("/dev/full").st_mode)
    with pytest.raises(OutputError, match="not a regular file"):
        atomic_write(fifo, b"x")


def test_a_symlink_is_written_through(tmp_path, capsys):
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    assert cli.main([*SWEEP, "--out", str(link)]) == 2  # "old" is not this sweep's table (issue 23)
    assert target.read_text() == "old"
    assert cli.main([*SWEEP, "--out", str(link), "--overwrite"]) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().splitlines()[0].startswith("mass_ratio")


def test_a_failed_write_leaves_the_target_and_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "t.csv"
    target.write_text("old")

    def boom(*a):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError):
        atomic_write(target, b"new")
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_created_files_follow_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        atomic_write(tmp_path / "f.csv", b"x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "f.csv").st_mode) == 0o666 & ~mask  # what open(..., "w") would give


def test_a_replaced_file_keeps_its_mode(tmp_path):
    f = tmp_path / "f.csv"
    f.write_text("old")
    os.chmod(f, 0o640)
    atomic_write(f, b"new")
    assert stat.S_IMODE(os.stat(f).st_mode) == 0o640


# ------------------------------------------------------ 4. engines agree
def _far_out(n, s, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.01, 1, (n, s))
    return gv.Mixture(masses=10 ** rng.uniform(-3, 3, (n, s)), diameters=10 ** rng.uniform(-1, 1, (n, s)),
                      fractions=x / x.sum(1, keepdims=True), phi=rng.uniform(0, 0.45, n), alpha=rng.uniform(0.2, 1, n))


def _assert_engines_agree(mix):
    rp = gv.shear_viscosity(mix, engine="python", on_failure="nan")
    rn = gv.shear_viscosity(mix, engine="numba", on_failure="nan")
    np.testing.assert_array_equal(rp.status, rn.status)
    ok = ~gst.fatal(rp.status)
    # same iterates up to libm rounding (exp, pow differ in the last bit); the Newton stops at the
    # rounding floor, where 1e-16 differences in F move the root by cond(J) * 1e-16 ~ 1e-13: 1e-10
    # leaves three decades of margin, and is far below any physical tolerance
    np.testing.assert_allclose(rp.eta[ok], rn.eta[ok], rtol=1e-10)
    # gamma_i = T_i/T are fractions of T = 1: at the far-out points a light, rare species can have
    # gamma_i ~ 1e-5, where the 1e-15 absolute rounding floor of the root is 1e-10 relative; the
    # absolute floor 1e-13 (the Newton's stopping level) covers that and nothing larger
    np.testing.assert_allclose(rp.gamma[ok], rn.gamma[ok], rtol=1e-10, atol=1e-13)
    return ok


@pytest.mark.numba
@pytest.mark.parametrize("s", [3, 4, 5])
def test_python_and_numba_agree_on_far_out_points(s):
    """150 random points per s with masses over 6 decades: same status, same value (was 2-5 % disagreement)."""
    ok = _assert_engines_agree(_far_out(150, s, seed=100 + s))
    assert ok.mean() > 0.9  # the far-out range mostly has solutions (the 50-digit Newton confirms them)


@pytest.mark.numba
@pytest.mark.slow
@pytest.mark.parametrize("s", [3, 4, 5])
def test_python_and_numba_agree_on_many_far_out_points(s):
    _assert_engines_agree(_far_out(3000, s, seed=200 + s))


@pytest.mark.numba
def test_the_answer_does_not_depend_on_the_batch_size():
    """One point alone (python engine) and 64 copies (numba): the same status and eta."""
    mix1 = _far_out(40, 3, seed=7)
    for p in range(mix1.size):
        one = gv.shear_viscosity(mix1[p:p + 1], on_failure="nan")
        many = gv.shear_viscosity(gv.Mixture(phi=np.repeat(mix1.phi[p], 64), masses=np.repeat(mix1.masses[p:p + 1], 64, 0),
                                             diameters=np.repeat(mix1.diameters[p:p + 1], 64, 0),
                                             fractions=np.repeat(mix1.fractions[p:p + 1], 64, 0),
                                             alpha_ij=np.repeat(mix1.alpha_ij[p:p + 1], 64, 0)), on_failure="nan")
        assert set(many.status.tolist()) == {int(one.status[0])}
        if not gst.fatal(one.status[0]):
            # rounding-level differences of libm between the engines (see above)
            np.testing.assert_allclose(many.eta, one.eta[0], rtol=1e-10)


@pytest.mark.numba
def test_roots_below_a_residual_cut_of_the_rates_are_real_at_50_digits():
    """Points where the old residual cut (1e-10 of the rates) said 'no root': the 50-digit Newton finds it."""
    sys.path.insert(0, os.path.dirname(os.path.dirname(__file__)))  # tests/, the shared helpers
    import _mp_reference as R

    # found by the agreement scan (seed 0, s = 3: points 23, 52, 218 had NO_ROOT in one engine only)
    rng = np.random.default_rng(0)
    n, s = 300, 3
    m = 10 ** rng.uniform(-3, 3, (n, s))
    d = 10 ** rng.uniform(-1, 1, (n, s))
    x = rng.uniform(0.01, 1, (n, s))
    x /= x.sum(1, keepdims=True)
    phi = rng.uniform(0, 0.45, n)
    a = rng.uniform(0.2, 1, n)
    for p in (23, 52, 218):
        mix = gv.Mixture(masses=m[p], diameters=d[p], fractions=x[p], phi=phi[p], alpha=a[p])
        r = gv.shear_viscosity(mix, on_failure="nan", engine="python")
        assert not gst.fatal(r.status)
        ref = R.solve(mix, np.asarray(r.gamma), "driven", True)
        # 1e-9: the stress tests' bound for float vs 50 digits (measured here ~1e-13)
        assert abs(float(r.eta) - float(ref["eta"])) <= 1e-9 * abs(float(ref["eta"]))


# -------------------------------------------------------- 5. strict bools
@pytest.mark.parametrize("text,value", [("true", True), ("False", False), ("YES", True), ("no", False), ("1", True),
                                        ("0", False), (" off ", False), (True, True), (0, False)])
def test_strict_bool_accepts_the_documented_words(text, value):
    assert strict_bool(text, "x") is value


@pytest.mark.parametrize("bad", ["maybe", "", "2", 2, -1, 0.5, None, [], "nein"])
def test_strict_bool_rejects_everything_else_naming_the_parameter(bad):
    with pytest.raises(ValueError, match="cumulants"):
        strict_bool(bad, "cumulants")


def test_a_cumulants_string_in_the_api_is_an_error():
    mix = gv.Mixture(**BASE)
    for bad in ("False", "false", "yes", None, 2.0):
        with pytest.raises(ValueError, match="cumulants"):
            gv.shear_viscosity(mix, cumulants=bad)
    with pytest.raises(ValueError, match="cumulants"):
        theory_sweep(BASE, {"phi": [0.1]}, cumulants="False", workers=1)


def test_spec_cumulants_false_string_means_false(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[grid]\nphi = [0.1, 0.2]\n[theory]\ncumulants = "false"\n')
    out = tmp_path / "o.csv"
    assert cli.main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 0
    text = out.read_text()
    assert ",False," in text and ",True," not in text
    ref = gv.shear_viscosity(gv.Mixture(**{**BASE, "phi": 0.2}), cumulants=False)
    assert repr(float(ref.eta)) in text
    spec.write_text('[grid]\nphi = [0.1]\n[theory]\ncumulants = "nope"\n')
    assert cli.main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 2
    assert "[theory] cumulants" in capsys.readouterr().err


# ----------------------------------------------------- 6. state of another mixture
def test_a_state_of_another_mixture_is_refused():
    a = gv.Mixture(**BASE)
    b = gv.Mixture(**{**BASE, "mass_ratio": 1.5})
    with pytest.raises(ValueError, match="different mixture"):
        gv.shear_viscosity(a, state=gv.homogeneous_state(b))
    with pytest.raises(ValueError, match="different mixture"):
        gv.shear_viscosity(a, state=gv.homogeneous_state(a.replace(phi=0.3)))  # chi differs
    with pytest.raises(ValueError, match="cumulants"):
        gv.shear_viscosity(a, cumulants=False, state=gv.homogeneous_state(a))
    # the same mixture, rebuilt: accepted, and the same numbers as without a state
    again = gv.Mixture(**BASE)
    assert float(gv.shear_viscosity(a, state=gv.homogeneous_state(again)).eta) == float(gv.shear_viscosity(a).eta)
    # a free-cooling viscosity from the driven state: (30) is the same for both thermostats
    assert float(gv.shear_viscosity(a, "free", state=gv.homogeneous_state(a)).eta) == float(
        gv.shear_viscosity(a, "free").eta)


# ------------------------------------------------------ 7. immutability
def test_a_mixture_cannot_be_changed_after_construction():
    m = gv.Mixture(**BASE)
    first = float(gv.shear_viscosity(m).eta)
    for name, value in (("phi", 0.4), ("alpha_ij", 5.0), ("masses", [1, 2]), ("_chi", None)):
        with pytest.raises(AttributeError, match="immutable"):
            setattr(m, name, value)
    with pytest.raises(ValueError):
        m.phi[...] = 0.4  # read-only arrays
    assert float(gv.shear_viscosity(m).eta) == first
    new = m.replace(phi=0.4)
    assert float(gv.shear_viscosity(new).eta) == float(gv.shear_viscosity(gv.Mixture(**{**BASE, "phi": 0.4})).eta)
    with pytest.raises(ValueError, match="alpha"):
        m.replace(alpha=5.0)


def test_changing_the_callers_array_does_not_reach_the_mixture():
    masses = np.array([4.0, 1.0])
    m = gv.Mixture(masses=masses, phi=0.2, alpha=0.9)
    eta = float(gv.shear_viscosity(m).eta)
    masses[0] = 100.0
    assert float(gv.shear_viscosity(m).eta) == eta


def test_a_pickled_mixture_gives_the_same_viscosity():
    import pickle

    m = gv.Mixture(**BASE)
    assert float(gv.shear_viscosity(pickle.loads(pickle.dumps(m))).eta) == float(gv.shear_viscosity(m).eta)


# -------------------------------------------------- 8. lists mean arrays
def test_nested_lists_and_arrays_mean_the_same():
    nested = [[1.0, 2.0], [3.0, 4.0]]
    a = gv.Mixture(masses=nested, phi=0.2, alpha=0.9)
    b = gv.Mixture(masses=np.array(nested), phi=0.2, alpha=0.9)
    np.testing.assert_array_equal(a.masses, b.masses)
    assert a.shape == (2,) and a.masses[1].tolist() == [3.0, 4.0]  # species on the last axis
    with pytest.raises(ValueError, match="ragged"):
        gv.Mixture(masses=[[1.0, 2.0], 3.0], phi=0.2, alpha=0.9)


# ------------------------------------------------ smaller: numeric inputs
@pytest.mark.parametrize("name,bad", [("phi", "0.2"), ("phi", True), ("alpha", "0.9"), ("x1", False), ("phi", None),
                                      ("mass_ratio", 2 + 0j), ("phi", ["0.1"]), ("alpha", np.array([True]))])
def test_non_numbers_are_refused_naming_the_parameter(name, bad):
    kw = {**BASE, name: bad}
    with pytest.raises(ValueError, match=name):
        gv.Mixture(**kw)


def test_describe_names_unknown_bits():
    assert gst.describe(128) == "unknown status bit 128"
    assert "unknown status bit 256" in gst.describe(1 | 256) and gst.REASONS[1] in gst.describe(1 | 256)


# ------------------------------------------------------ 9. damaged blocks
def _corrupt_all(results):
    files = sorted(p for p in results.iterdir() if p.suffix == ".npz")
    assert files
    files[0].write_bytes(files[0].read_bytes()[:50])  # truncated
    if len(files) > 1:
        files[1].write_bytes(b"")  # empty
    return files


def test_damaged_blocks_count_as_missing_with_a_warning(tmp_path):
    grid = {"phi": np.linspace(0.05, 0.3, 6)}
    ref, _ = theory_sweep(BASE, grid, chunk=2, workers=1)
    r = tmp_path / "r"
    theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    damaged = _corrupt_all(r)
    with pytest.warns(ResultWarning) as rec:
        table, stats = theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    assert sorted(f.name for f in damaged[:2]) == sorted(
        next(f.name for f in damaged if f.name in str(w.message)) for w in rec)  # each warning names its file
    assert stats.recomputed == 2 and stats.computed == 2 and stats.reused == 1
    for k in ("eta", "gamma_1", "status"):
        np.testing.assert_array_equal(table[k], ref[k])


def test_a_block_of_the_wrong_shape_is_recomputed(tmp_path):
    grid = {"phi": np.linspace(0.05, 0.3, 4)}
    r = tmp_path / "r"
    ref, _ = theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    f = sorted(r.glob("*.npz"))[0]
    with np.load(f) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["eta"] = arrays["eta"][:1]  # a crafted, loadable block with one row missing
    with open(f, "wb") as fh:
        np.savez(fh, **arrays)
    with pytest.warns(ResultWarning, match="eta"):
        table, stats = theory_sweep(BASE, grid, chunk=2, results_dir=r, workers=1)
    np.testing.assert_array_equal(table["eta"], ref["eta"])


def test_the_generic_runner_recomputes_damaged_json_blocks(tmp_path):
    """The ESMC sweep's blocks are JSON documents in the same store: the runner handles them alike."""
    store = ResultStore(tmp_path / "r")
    tasks = [engine.Task(key=key_of({"i": i}), func="json:loads", args={"s": json.dumps({"v": i})})
             for i in range(3)]
    engine.run_tasks(tasks, store, workers=1, progress=False)
    (tmp_path / "r" / f"{tasks[0].key}.json").write_text('{"result": {"v"')
    (tmp_path / "r" / f"{tasks[1].key}.json").write_bytes(b"\xff\xfe garbage")
    with pytest.warns(ResultWarning) as rec:
        stats = engine.run_tasks(tasks, store, workers=1, progress=False)
    assert stats.computed == 2 and len(rec) == 2
    assert [store.load(t.key)[0]["v"] for t in tasks] == [0, 1, 2]


# ---------------------------------------------- 11. unwritable outputs
@pytest.mark.parametrize("case", ["proc", "directory", "under_a_file", "results_is_a_file"])
def test_unwritable_outputs_are_one_line_before_any_work(tmp_path, capsys, case, monkeypatch):
    f = tmp_path / "file.csv"
    f.write_text("x")
    args = {"proc": ["--out", "/proc/x.csv"], "directory": ["--out", str(tmp_path)],
            "under_a_file": ["--out", str(f / "x.csv")],
            "results_is_a_file": ["--out", str(tmp_path / "o.csv"), "--results", str(f)]}[case]
    called = []
    monkeypatch.setattr("granvisc.sweep._flat_mixture", lambda *a: called.append(1))
    assert cli.main([*SWEEP, *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("granvisc: error:") and err.count("\n") == 1
    assert not called  # refused before any computing


def test_viscosity_on_a_full_stdout_is_one_line():
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "granvisc.cli", "viscosity"], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=120, env=_env())
    assert p.returncode == 2 and "Traceback" not in p.stderr and p.stderr.count("\n") == 1


# ------------------------------------------------- 12/13. signals, limits
def _children(pid):
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _slow_sweep_cmd(tmp_path, workers):
    # many-species python-engine chunks: each chunk takes ~0.1 s, the whole sweep several seconds
    return [sys.executable, "-m", "granvisc.cli", "sweep", "--masses", "1,2,3", "--param", "phi=0.01:0.4:4000",
            "--chunk", "8", "--workers", str(workers), "--no-progress", "--out", str(tmp_path / "o.csv")]


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_is_one_line_and_keeps_finished_blocks(tmp_path, sig, code):
    cmd = _slow_sweep_cmd(tmp_path, 2)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    parts = tmp_path / "o.csv.parts"
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not (parts.is_dir() and len(list(parts.glob("*.npz"))) >= 2):
            time.sleep(0.05)
        workers = _children(p.pid)
        p.send_signal(sig)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert p.returncode == code, err
    assert "Traceback" not in err and "rerun the same command to resume" in err
    kept = len(list(parts.glob("*.npz")))
    assert kept >= 2
    time.sleep(0.5)
    assert not [w for w in workers if w.is_running() and w.status() != "zombie"]


def _subreaper(on: bool) -> bool:
    """Make this process the subreaper of its descendants (Linux prctl): orphans are then its children to reap."""
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_CHILD_SUBREAPER = 36
        return libc.prctl(PR_SET_CHILD_SUBREAPER, int(on), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _reap(pids, timeout):
    """Wait (``waitpid``) for the processes ``pids``, children of this one, to exit; returns those still running."""
    pending = set(pids)
    deadline = time.monotonic() + timeout
    while pending:
        for pid in list(pending):
            try:
                done, _ = os.waitpid(pid, os.WNOHANG)
            except ChildProcessError:  # not a child of this process (or reaped already): gone or elsewhere
                done = pid
            if done:
                pending.discard(pid)
        if not pending or time.monotonic() >= deadline:
            break
        time.sleep(0.05)
    return pending


def test_pool_workers_die_with_a_killed_parent(tmp_path):
    """Killed with SIGKILL, the sweep's parent takes its pool workers with it (runkit.tasks: PDEATHSIG).

    This test process is the subreaper of the sweep's processes while it runs, so the orphaned
    workers become its children: it waits for their exit itself (``waitpid``), and leaves no zombie
    behind for the next test, whatever the machine's init does with orphans.
    """
    if not _subreaper(True):
        pytest.skip("needs prctl(PR_SET_CHILD_SUBREAPER) (Linux)")
    pending = set()
    try:
        p = subprocess.Popen(_slow_sweep_cmd(tmp_path, 2), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             env=_env())
        try:
            deadline = time.time() + 120
            workers = []
            while time.time() < deadline:
                workers = [c for c in _children(p.pid) if "resource_tracker" not in " ".join(c.cmdline())]
                if len(workers) >= 2 and len(list((tmp_path / "o.csv.parts").glob("*.npz"))) >= 1:
                    break
                time.sleep(0.05)
            descendants = [c.pid for c in _children(p.pid)]  # the workers and multiprocessing's resource tracker
        finally:
            p.kill()  # SIGKILL: no handler runs in the parent
            p.wait(timeout=30)
        assert len(workers) >= 2
        # the workers poll their parent once a second; prctl is immediate
        pending = _reap(descendants, timeout=15)
        alive = [w.pid for w in workers if w.pid in pending]
    finally:
        for pid in pending:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        _reap(pending, timeout=10)
        _subreaper(False)
    assert not alive


def test_a_huge_grid_is_refused_before_allocating(capsys):
    with pytest.raises(SystemExit) as e:  # argparse reports a bad --param value with exit status 2
        cli.main(["sweep", "--param", "phi=0:0.4:1000000000000", "--out", "x.csv"])
    assert e.value.code == 2
    assert "limit" in capsys.readouterr().err
    with pytest.raises(SpecError, match="limit"):
        theory_sweep(BASE, {"phi": np.linspace(0, 0.4, 10000), "alpha": np.linspace(0.5, 1, 10000)})
    assert MAX_GRID_POINTS >= 10**6


def test_an_unreachable_scheduler_is_one_line_within_the_timeout(tmp_path, capsys, monkeypatch):
    pytest.importorskip("dask.distributed")
    monkeypatch.setattr(engine, "DASK_CONNECT_TIMEOUT_S", 1.0)
    t0 = time.perf_counter()
    assert cli.main([*SWEEP, "--out", str(tmp_path / "x.csv"), "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert time.perf_counter() - t0 < 30  # 1 s connect timeout plus Dask's start-up
    err = capsys.readouterr().err
    assert "tcp://127.0.0.1:1" in err and err.count("\n") == 1


def test_an_unknown_mixture_key_in_a_spec_is_named(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[mixture]\nmass_ratoi = 2.0\n[grid]\nphi = [0.1]\n')
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "o.csv")]) == 2
    assert "mass_ratoi" in capsys.readouterr().err
    with pytest.raises(SpecError, match="mass_ratoi"):
        load_spec(spec)


# ------------------------------------------------------- 14. engine by cost
def test_auto_engine_is_chosen_by_cost():
    assert _engine.choose("auto", 1, 100) == "numba"
    assert _engine.choose("auto", 1, 2) == "python" and _engine.choose("auto", 64, 2) == "numba"
    assert _engine.choose("auto", 10, 3) == "python" and _engine.choose("auto", 19, 3) == "numba"


@pytest.mark.numba
def test_many_species_single_point_is_fast_and_the_same_on_both_engines():
    rng = np.random.default_rng(3)
    s = 12
    mix = gv.Mixture(masses=rng.uniform(0.5, 2, s), diameters=rng.uniform(0.8, 1.2, s), phi=0.2, alpha=0.9)
    rp = gv.shear_viscosity(mix, engine="python")
    rn = gv.shear_viscosity(mix, engine="numba")
    # libm rounding differences only (see test_4)
    assert abs(float(rp.eta) - float(rn.eta)) <= 1e-10 * abs(float(rn.eta))
    gv.shear_viscosity(mix)  # compiled once
    t0 = time.perf_counter()
    gv.shear_viscosity(gv.Mixture(masses=rng.uniform(0.5, 2, 60), phi=0.2, alpha=0.9))
    # the python engine takes ~10 s for 60 species (s^3 from 0.37 s at s = 20); compiled ~0.05 s
    assert time.perf_counter() - t0 < 5.0


def test_a_parquet_out_name_is_one_parquet_table_and_no_csv(tmp_path, capsys):
    # issue 23: the suffix picks the format, one file and no CSV beside it (without pyarrow: refused up front)
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        assert cli.main([*SWEEP, "--out", str(tmp_path / "g.parquet")]) == 2
        assert "needs pyarrow" in capsys.readouterr().err and not list(tmp_path.iterdir())
        return
    assert cli.main([*SWEEP, "--out", str(tmp_path / "g.parquet")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.parquet"]
