"""Failure modes of the esmc side: outputs and checkpoints that are not overwritten, locks, damaged
checkpoints, unwritable outputs, signals, time steps and threads out of range, strict bools.

One regression test per defect of the esmc half of the reliability review (its items 3, 10, 11, 12, 14
and the smaller ones head the sections below); each test's name says the behaviour it pins down.
Runs are tiny (200 particles, 2 replicas, a few collision times: well under a second of simulation);
anything that could crash the interpreter (a crafted checkpoint that reaches the kernels) runs in a subprocess.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import granvisc
import esmc
from esmc import api as A
from esmc import driver as D
from esmc import checkpoint as C
from esmc import cli
from esmc._io import OutputLock, strict_bool

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

TINY = ["--masses", "1", "--phi", "0.2", "--alpha", "0.9", "--particles", "200", "--replicas", "2",
        "--duration", "8", "--burn-in", "1", "--no-theory", "--no-progress"]
MIX = granvisc.Mixture(masses=[1.0], phi=0.2, alpha=0.9)
KW = dict(particles=200, replicas=2, duration=8.0, burn_in=1.0, theory=False)


def _cli(args, timeout=120, **kw):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    return subprocess.run([sys.executable, "-m", "esmc", *args], capture_output=True, text=True, env=env,
                          timeout=timeout, **kw)


def _read(path) -> bytes:
    with open(path, "rb") as fh:
        return fh.read()


def _one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.startswith("esmc:")]
    assert "Traceback" not in err, err
    assert len(lines) == 1, err
    return lines[0]


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if a simulation starts (for checks that must come before it)."""
    def refuse(*a, **k):
        raise AssertionError("the simulation started before the bad input was refused")

    monkeypatch.setattr(D, "_execute", refuse)
    from runkit import tasks as runner

    monkeypatch.setattr(runner, "run_tasks", refuse)


def _checkpoint(tmp_path, name="c.ckpt.npz"):
    """A finished run's checkpoint (kept)."""
    path = str(tmp_path / name)
    esmc.simulate(MIX, checkpoint=path, keep_checkpoint=True, **KW)
    return path


# ------------------------------------------------------------------ item 3
def test_existing_out_is_not_overwritten_without_overwrite(tmp_path, capsys):
    out = tmp_path / "r.npz"
    out.write_bytes(b"precious")
    assert cli.main(["run", *TINY, "--out", str(out)]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "--overwrite" in line and str(out) in line
    assert out.read_bytes() == b"precious"
    assert cli.main(["run", *TINY, "--out", str(out), "--overwrite", "--json"]) == 0
    with np.load(out) as z:
        assert json.loads(str(z["summary"]))["eta"] == json.loads(capsys.readouterr().out)["eta"]


def test_a_rerun_replaces_its_own_output_and_no_other_run_does(tmp_path, capsys):
    """The one rule of every output (runkit.outputs): a rerun of the same run may replace its own --out; a run with
    other parameters (another seed), or with the theory column where the file has none, is refused."""
    out = tmp_path / "r.npz"
    assert cli.main(["run", *TINY, "--out", str(out)]) == 0
    assert cli.main(["run", *TINY, "--out", str(out)]) == 0  # the same run: its own output, replaced
    first = out.read_bytes()
    capsys.readouterr()
    for other in (["--seed", "7"], ["--particles", "300"]):
        assert cli.main(["run", *TINY, *other, "--out", str(out)]) == 2
        line = _one_error_line(capsys.readouterr().err)
        assert "is not this run's output" in line and "--overwrite" in line and str(out) in line
        assert out.read_bytes() == first
    with_theory = [a for a in TINY if a != "--no-theory"]
    assert cli.main(["run", *with_theory, "--out", str(out)]) == 2
    assert "is not this run's output" in _one_error_line(capsys.readouterr().err)


def test_existing_checkpoint_is_not_overwritten_without_resume(tmp_path, capsys):
    """The reported loss: a rerun without --resume restarted over the checkpoint (72,762 steps lost)."""
    ckpt = _checkpoint(tmp_path, "r.ckpt.npz")
    before = _read(ckpt)
    out = str(tmp_path / "r.npz")
    assert cli.main(["run", *TINY, "--out", out]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "--resume" in line and "--overwrite" in line and ckpt in line
    assert _read(ckpt) == before and not os.path.exists(out)
    # --resume continues it (here: the finished state) to the same numbers as a fresh run
    assert cli.main(["run", *TINY, "--out", out, "--resume", "--json"]) == 0
    resumed = json.loads(capsys.readouterr().out)
    ref = esmc.simulate(MIX, **KW).to_dict()
    assert resumed["eta"] == ref["eta"] and resumed["collisions"] == ref["collisions"]
    assert not os.path.exists(ckpt)


def _interrupt_the_second_chunk(monkeypatch):
    """A Ctrl-C during the run's second kernel chunk (chunks made tiny); returns the real kernel to restore."""
    real = D.run_kernel
    calls = {"n": 0}

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(D, "run_kernel", flaky)
    monkeypatch.setattr(D, "CHUNK_SECONDS", 0.001)
    return real


def test_default_checkpoint_of_an_interrupted_run_is_not_restarted(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    real = _interrupt_the_second_chunk(monkeypatch)
    assert cli.main(["run", *TINY]) == 130
    err = capsys.readouterr().err
    assert "--resume" in _one_error_line(err)
    kept = list((tmp_path / ".esmc_checkpoints").glob("*.ckpt.npz"))
    assert len(kept) == 1
    monkeypatch.setattr(D, "run_kernel", real)
    assert cli.main(["run", *TINY]) == 2  # not silently restarted
    assert "--resume" in _one_error_line(capsys.readouterr().err)
    assert cli.main(["run", *TINY, "--resume"]) == 0
    assert not (tmp_path / ".esmc_checkpoints").exists()  # emptied and removed


def test_default_checkpoint_of_a_run_with_out_is_next_to_out_not_in_the_working_directory(tmp_path, monkeypatch,
                                                                                          capsys):
    """``esmc run --out DIR/r.npz`` run from elsewhere checkpoints to ``DIR/r.ckpt.npz`` (esmc.defaults)."""
    work, outdir = tmp_path / "work", tmp_path / "results"
    work.mkdir()
    outdir.mkdir()
    monkeypatch.chdir(work)
    real = _interrupt_the_second_chunk(monkeypatch)
    out = str(outdir / "r.npz")
    assert cli.main(["run", *TINY, "--out", "../results/r.npz"]) == 130
    capsys.readouterr()
    assert sorted(os.listdir(outdir)) == ["r" + esmc.defaults.CHECKPOINT_SUFFIX]
    assert os.listdir(work) == []  # nothing in the working directory
    assert C.default_checkpoint_path(out=out) == str(outdir / "r.ckpt.npz")
    monkeypatch.setattr(D, "run_kernel", real)
    assert cli.main(["run", *TINY, "--out", out, "--resume"]) == 0
    assert sorted(os.listdir(outdir)) == ["r.npz"]


def test_two_writers_on_one_output_are_refused(tmp_path, capsys):
    out = str(tmp_path / "r.npz")
    with OutputLock(out, "--out"):
        assert cli.main(["run", *TINY, "--out", out]) == 2
        assert "being written by another esmc process" in _one_error_line(capsys.readouterr().err)
    assert not os.path.exists(out)
    assert cli.main(["run", *TINY, "--out", out]) == 0  # the lock went with its holder
    assert not os.path.exists(out + ".lock")


def test_lock_survives_its_holder_being_killed(tmp_path):
    target = str(tmp_path / "r.npz")
    code = ("import sys, time; from esmc._io import OutputLock; OutputLock(sys.argv[1], 'x').acquire(); "
            "print('locked', flush=True); time.sleep(60)")
    proc = subprocess.Popen([sys.executable, "-c", code, target], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "locked"
        with pytest.raises(ValueError, match=r"being written by another esmc process \(pid \d+\)"):
            OutputLock(target, "--out").acquire()
    finally:
        proc.kill()
        proc.communicate(timeout=30)
    with OutputLock(target, "--out"):  # kill -9 released it
        pass


# ----------------------------------------------------------------- item 10
def test_zero_byte_checkpoint_is_a_one_line_error(tmp_path, capsys):
    ckpt = tmp_path / "z.ckpt.npz"
    ckpt.write_bytes(b"")
    assert cli.main(["run", *TINY, "--checkpoint", str(ckpt), "--resume"]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert str(ckpt) in line and "empty" in line


def _rewrite(path, **changes):
    state, meta = C.load(path)
    arrays = state.arrays()
    meta = changes.pop("meta", meta)
    arrays.update(changes)
    with open(path, "wb") as fh:
        np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)


def test_short_particle_array_is_refused_not_a_segfault(tmp_path):
    ckpt = _checkpoint(tmp_path)
    state, _ = C.load(ckpt)
    _rewrite(ckpt, U=np.ascontiguousarray(state.U[:, :50]))
    p = _cli(["run", *TINY, "--checkpoint", ckpt, "--resume"])
    assert p.returncode == 2, (p.returncode, p.stderr)  # was -11 (SIGSEGV, exit 139 from a shell)
    line = _one_error_line(p.stderr)
    assert ckpt in line and "'U' has shape" in line


def test_step_counter_past_the_end_and_nan_velocities_are_refused(tmp_path):
    ckpt = _checkpoint(tmp_path)
    state, meta = C.load(ckpt)
    ist = state.ist.copy()
    ist[:, 0] = meta["params"]["total_steps"] + 1
    _rewrite(ckpt, ist=ist)
    with pytest.raises(esmc.CheckpointError, match="past the run's end"):
        esmc.simulate(MIX, checkpoint=ckpt, resume=True, **KW)
    U = state.U.copy()
    U[1, 7, 2] = np.nan
    _rewrite(ckpt, ist=state.ist, U=U)
    with pytest.raises(esmc.CheckpointError, match="'U' holds non-finite values"):
        esmc.simulate(MIX, checkpoint=ckpt, resume=True, **KW)


def test_checkpoint_errors_name_the_file_and_are_one_line(tmp_path):
    ckpt = _checkpoint(tmp_path)
    data = _read(ckpt)
    with open(ckpt, "wb") as fh:
        fh.write(data[: len(data) // 2])
    with pytest.raises(esmc.CheckpointError) as info:
        C.load(ckpt)
    assert ckpt in str(info.value) and "\n" not in str(info.value)


# ----------------------------------------------------------------- item 11
@pytest.mark.parametrize("where", ["proc", "dir", "under_file", "missing_dir"])
def test_unwritable_run_outputs_are_refused_before_simulating(where, tmp_path, no_simulation, capsys):
    (tmp_path / "file.csv").write_text("x")
    out = {"proc": "/proc/x.npz", "dir": str(tmp_path), "under_file": str(tmp_path / "file.csv" / "x.npz"),
           "missing_dir": str(tmp_path / "nowhere" / "x.npz")}[where]
    assert cli.main(["run", *TINY, "--out", out]) == 2
    assert out in _one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize("flag,value", [("--out", "/proc/s.csv"), ("--out", "DIR"), ("--out", "FILE/s.csv"),
                                        ("--results", "/proc/parts"), ("--results", "FILE/parts")])
def test_unwritable_sweep_outputs_are_refused_before_running(flag, value, tmp_path, no_simulation, capsys):
    (tmp_path / "file.csv").write_text("x")
    value = value.replace("DIR", str(tmp_path)).replace("FILE", str(tmp_path / "file.csv"))
    args = ["sweep", *TINY, "--workers", "1", "--out", str(tmp_path / "s.csv")]
    assert cli.main([*args, flag, value]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert flag in line


def test_json_to_a_full_stdout_is_a_one_line_error(tmp_path):
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "esmc", "run", *TINY, "--json", "--out", str(tmp_path / "r.npz")],
                           stdout=full, stderr=subprocess.PIPE, text=True, timeout=120,
                           env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert p.returncode == 2
    assert "cannot write to stdout" in _one_error_line(p.stderr)
    assert (tmp_path / "r.npz").exists()  # what was on disk is complete


# ----------------------------------------------------------------- item 12
def test_sweep_without_phi_is_a_one_line_error(tmp_path, no_simulation, capsys):
    assert cli.main(["sweep", "--alpha", "0.9", "--particles", "200", "--out", str(tmp_path / "s.csv")]) == 2
    assert "no phi" in _one_error_line(capsys.readouterr().err)  # was a TypeError traceback
    assert cli.main(["sweep", "--phi", "0.2", "--particles", "200", "--out", str(tmp_path / "s.csv")]) == 2
    assert "no alpha" in _one_error_line(capsys.readouterr().err)


def _wait_for(pred, timeout=60.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if pred():
            return True
        time.sleep(0.02)
    return False


@pytest.mark.parametrize("sig,rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signals_before_the_run_are_one_line(sig, rc, tmp_path):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.Popen([sys.executable, "-m", "esmc", "run", *TINY, "--out", str(tmp_path / "r.npz")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    time.sleep(0.3)  # importing numpy/numba/granvisc: nothing has started
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    if proc.returncode == 0:  # the machine was fast enough to finish: nothing to check
        pytest.skip("the run finished before the signal")
    assert "Traceback" not in err, err
    # a signal during the interpreter's own start-up (before esmc.cli is imported) ends it like Python does
    assert proc.returncode in (rc, -sig, 1), (proc.returncode, err)


@pytest.mark.parametrize("sig,rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_sweep_interrupt_is_one_line_and_leaves_no_workers(sig, rc, tmp_path):
    psutil = pytest.importorskip("psutil")
    out = tmp_path / "s.csv"
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    args = ["sweep", "--masses", "1", "--phi", "0.2", "--param", "alpha=0.5,0.6,0.7,0.8", "--particles", "300",
            "--replicas", "2", "--duration", "3000", "--no-theory", "--no-progress", "--workers", "2",
            "--out", str(out)]
    proc = subprocess.Popen([sys.executable, "-m", "esmc", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env)
    parent = psutil.Process(proc.pid)
    children = []
    try:
        assert _wait_for(lambda: len(parent.children(recursive=True)) >= 1, 60), "no pool workers started"
        time.sleep(0.5)
        children = parent.children(recursive=True)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=30)
    assert proc.returncode == rc, err
    line = _one_error_line(err)
    # what is on disk (issue 23): the blocks kept, or none finished yet; either way the command that resumes
    assert ("replica blocks are kept" in line or "before any of the replica blocks finished" in line)
    assert "rerun the same command" in line and "esmc sweep" in line
    gone, alive = psutil.wait_procs(children, timeout=30)
    for c in alive:
        c.kill()
    assert not alive, f"pool workers left running: {alive}"


# ----------------------------------------------------------------- item 14
def test_a_tiny_time_step_is_refused_with_the_valid_range(capsys, no_simulation):
    assert cli.main(["run", *TINY, "--time-step", "1e-9"]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "--time-step" in line and "--max-steps" in line and "valid h for this duration" in line
    lo = float(line.split("valid h for this duration: ")[1].split()[0])
    assert lo == pytest.approx(8.0 / A.MAX_STEPS, rel=1e-2)  # printed to 3 digits
    # the override: allowed when asked for (only planned here)
    _, params, _, _ = A.plan(MIX, particles=200, replicas=2, seed=1, shear=0.1, duration=8.0, burn_in=1.0, h=1e-6,
                             estimator="plateau", thermostat=True, max_steps=10**8)
    assert params["total_steps"] >= 8e6
    for bad in (float("inf"),):
        with pytest.raises(ValueError, match="duration must be finite"):
            esmc.simulate(MIX, **{**KW, "duration": bad})
    with pytest.raises(ValueError, match="plans .* steps"):
        esmc.simulate(MIX, **{**KW, "h": 5e-324})


@pytest.mark.parametrize("threads", [0, -1, 10**6, 1.0, True, "2"])
def test_threads_outside_one_to_the_cores_are_refused(threads):
    with pytest.raises(ValueError, match="threads .* must be an integer from 1 to"):
        esmc.simulate(MIX, threads=threads, **KW)


def test_threads_zero_on_the_command_line_is_a_one_line_error(capsys, no_simulation):
    assert cli.main(["run", *TINY, "--threads", "0"]) == 2
    assert "--threads" in _one_error_line(capsys.readouterr().err)


# --------------------------------------------------------------- smaller
def test_no_empty_checkpoint_folder_is_left(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["run", *TINY]) == 0
    esmc.simulate(MIX, checkpoint="auto", **KW)
    assert not (tmp_path / ".esmc_checkpoints").exists()
    # a folder that was there before is left alone
    (tmp_path / ".esmc_checkpoints").mkdir()
    assert cli.main(["run", *TINY]) == 0
    assert (tmp_path / ".esmc_checkpoints").is_dir()


def test_progress_bar_only_on_a_terminal_unless_forced(tmp_path):
    args = [a for a in TINY if a != "--no-progress"]
    p = _cli(["run", *args], cwd=tmp_path)
    assert p.returncode == 0 and "step/s" not in p.stderr and "esmc 2x200" not in p.stderr
    p = _cli(["run", *args, "--progress"], cwd=tmp_path)
    assert p.returncode == 0 and "esmc 2x200" in p.stderr


@pytest.mark.parametrize("word,value", [("true", True), ("False", False), ("YES", True), ("no", False),
                                        ("1", True), ("0", False), (True, True), (0, False)])
def test_strict_bools_read_the_words(word, value):
    assert strict_bool(word, "theory") is value


@pytest.mark.parametrize("word", ["maybe", "", "2", 2, 0.5, None, [True]])
def test_strict_bools_refuse_anything_else_naming_the_key(word):
    from esmc.sweep import settings_from_spec

    with pytest.raises(ValueError, match=r"\[esmc\] thermostat must be true or false"):
        settings_from_spec({"thermostat": word})
    with pytest.raises(ValueError, match=r"\[esmc\] theory must be true or false"):
        settings_from_spec({"theory": word})


def test_spec_false_strings_mean_false(tmp_path):
    from esmc.sweep import settings_from_spec

    sim, opts = settings_from_spec({"thermostat": "false", "theory": "no"})
    assert sim["thermostat"] is False and opts["theory"] is False  # both were True (non-empty strings)


@pytest.mark.parametrize("kw", [dict(particles="200"), dict(replicas="2"), dict(duration="8"), dict(shear="0.1"),
                                dict(h="0.003"), dict(burn_in="1"), dict(seed="1"), dict(bins="100"),
                                dict(duration=True), dict(h=False), dict(shear=[0.1, "0.2"]),
                                dict(thermostat="false"), dict(theory="no"), dict(resume="yes"),
                                dict(checkpoint_every="5"), dict(max_steps="100")])
def test_strings_and_bools_for_numbers_are_refused_by_name(kw):
    name = next(iter(kw))
    with pytest.raises(ValueError, match=name):
        esmc.simulate(MIX, **{**KW, **kw})


@pytest.mark.parametrize("point", [dict(phi="0.2", alpha=0.9), dict(phi=0.2, alpha=True),
                                   dict(phi=0.2, alpha=0.9, masses=[1, "2"]), dict(phi=0.2, alpha=0.9, masses="1,2")])
def test_sweep_points_refuse_strings_and_bools(point):
    from esmc.sweep import esmc_sweep

    with pytest.raises(ValueError, match="must be a (number|list of numbers)"):
        esmc_sweep([point], settings=dict(particles=200, replicas=2, duration=8.0, burn_in=1.0))


def test_far_out_sizes_are_refused_before_allocating():
    with pytest.raises(ValueError, match="more than half of this machine's memory"):
        esmc.simulate(MIX, **{**KW, "particles": 10**12})
    with pytest.raises(ValueError, match="replicas must be <="):
        esmc.simulate(MIX, **{**KW, "replicas": 10**9})
    with pytest.raises(ValueError, match="bins must be <="):
        esmc.simulate(MIX, **{**KW, "bins": 10**9})
