"""esmc run: output, bad input, and interruption (SIGINT, SIGTERM, kill -9) with --resume.

A resumed run must end with exactly the numbers of an uninterrupted run with
the same seed: the checkpoint holds the complete state (velocities, random
streams, accumulators) and the kernels are deterministic, so anything lost or
double-counted would show up as a difference.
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

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

KEYS = ("eta", "eta_stderr", "eta_kinetic", "eta_collisional", "gamma", "c", "zeta", "pressure",
        "collisions_per_particle", "candidates", "wall_seconds", "theory")


def _cli(args, **kw):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    return subprocess.run([sys.executable, "-m", "esmc", *args], capture_output=True, text=True, env=env,
                          timeout=kw.pop("timeout", 300), **kw)


def test_run_without_parameters_runs_a_short_default_case(tmp_path):
    t0 = time.perf_counter()
    p = _cli(["run", "--no-progress"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "eta*" in p.stdout and "+-" in p.stdout
    assert time.perf_counter() - t0 < 120
    # the default checkpoint is removed after a finished run
    assert not any((tmp_path / ".esmc_checkpoints").glob("*.ckpt.npz"))


def test_json_output_and_npz_carry_the_same_summary(tmp_path):
    out = tmp_path / "run.npz"
    p = _cli(["run", "--mass-ratio", "4", "--size-ratio", "1", "--x1", "0.5", "--phi", "0.2", "--alpha", "0.8",
              "--particles", "1000", "--replicas", "2", "--seed", "1", "--duration", "10", "--json", "--no-progress",
              "--out", str(out)])
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for k in KEYS:
        assert k in d
    assert d["eta"] > 0 and d["eta_stderr"] > 0 and len(d["gamma"]) == 2
    with np.load(out) as z:
        summary = json.loads(str(z["summary"]))
        assert summary["eta"] == d["eta"]
        assert z["series_eta"].shape[0] == 2 and np.all(np.isfinite(z["series_eta"]))


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--phi", "0.7"], "phi must lie in"),
        (["--alpha", "1.5"], "alpha must lie in"),
        (["--particles", "3"], "at least 2"),
        (["--x1", "0"], "at least 2"),
        (["--duration", "3"], "too short"),
        (["--phi", "0.45", "--time-step", "0.03"], "too large for the collision rate"),
        (["--shear=-0.1"], "shear must be >= 0"),
    ],
)
def test_bad_input_exits_2_with_a_named_error(args, needle):
    p = _cli(["run", "--no-progress", *args])
    assert p.returncode == 2
    assert needle in p.stderr, p.stderr


RUN = ["run", "--masses", "1,0.25", "--phi", "0.2", "--alpha", "0.8", "--particles", "400", "--replicas", "2",
       "--seed", "9", "--shear", "0.1", "--duration", "2000", "--json", "--no-progress", "--no-theory",
       "--checkpoint-every", "0"]


def _start(ckpt, resume):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    args = [sys.executable, "-m", "esmc", *RUN, "--checkpoint", str(ckpt)] + (["--resume"] if resume else [])
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def _steps_in(ckpt):
    from esmc import checkpoint

    state, meta = checkpoint.load(ckpt)
    return int(state.ist[:, 0].min()), meta["params"]["total_steps"]


def _interrupt(ckpt, sig, resume, previous_steps):
    proc = _start(ckpt, resume)
    deadline = time.time() + 120
    # wait until this process has written a checkpoint beyond the previous one
    while time.time() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"run ended before it could be interrupted: {proc.communicate()}")
        if ckpt.exists():
            try:
                done, total = _steps_in(ckpt)
            except Exception:  # being replaced right now
                done = previous_steps
            if done > previous_steps:
                break
        time.sleep(0.05)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    done, total = _steps_in(ckpt)
    assert previous_steps < done < total
    return proc.returncode, err, done


def test_interrupted_runs_resume_to_the_uninterrupted_result(tmp_path):
    ckpt = tmp_path / "run.ckpt.npz"
    rc, err, done1 = _interrupt(ckpt, signal.SIGINT, resume=False, previous_steps=0)
    assert rc == 130 and "--resume" in err  # Ctrl-C: clean exit, finished part saved
    rc, err, done2 = _interrupt(ckpt, signal.SIGTERM, resume=True, previous_steps=done1)
    assert rc == 143 and "SIGTERM" in err
    rc, err, done3 = _interrupt(ckpt, signal.SIGKILL, resume=True, previous_steps=done2)
    assert rc == -signal.SIGKILL  # no handler: only the last checkpoint survives
    proc = _start(ckpt, resume=True)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    resumed = json.loads(out)
    assert not ckpt.exists()  # removed after the finished run

    mix = granvisc.Mixture(masses=[1.0, 0.25], phi=0.2, alpha=0.8)
    ref = esmc.simulate(mix, particles=400, replicas=2, seed=9, shear=0.1, duration=2000.0, theory=False).to_dict()
    for k in ("eta", "eta_stderr", "eta_kinetic", "eta_collisional", "gamma", "c", "zeta", "pressure",
              "collisions_per_particle", "candidates", "collisions"):
        assert resumed[k] == ref[k], k
    assert resumed["wall_seconds"] > 0


def test_resume_refuses_a_checkpoint_of_another_run(tmp_path):
    mix = granvisc.Mixture(masses=[1.0], phi=0.1, alpha=0.9)
    ckpt = str(tmp_path / "a.ckpt.npz")
    esmc.simulate(mix, particles=500, replicas=2, duration=12.0, burn_in=1.0, checkpoint=ckpt, keep_checkpoint=True,
                  theory=False)
    assert os.path.exists(ckpt)
    with pytest.raises(esmc.CheckpointError, match="different run"):
        esmc.simulate(mix, particles=500, replicas=2, duration=12.0, burn_in=1.0, seed=2, checkpoint=ckpt,
                      resume=True, theory=False)
    # a torn file is refused with a clear error, not read
    with open(ckpt, "r+b") as fh:
        fh.truncate(100)
    with pytest.raises(esmc.CheckpointError, match="not a readable"):
        esmc.simulate(mix, particles=500, replicas=2, duration=12.0, burn_in=1.0, checkpoint=ckpt, resume=True,
                      theory=False)


def test_api_interrupt_saves_and_resumes_in_process(tmp_path, monkeypatch):
    """KeyboardInterrupt between two kernel calls: checkpoint, SimulationInterrupted, exact resume."""
    from esmc import driver as S

    mix = granvisc.Mixture(masses=[1.0, 2.0], phi=0.15, alpha=0.7)
    kw = dict(particles=800, replicas=3, seed=5, shear=0.1, duration=30.0, theory=False)
    ref = esmc.simulate(mix, **kw)
    real = S.run_kernel
    calls = {"n": 0}

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    ckpt = str(tmp_path / "api.ckpt.npz")
    monkeypatch.setattr(S, "run_kernel", flaky)
    monkeypatch.setattr(S, "CHUNK_SECONDS", 0.01)
    with pytest.raises(esmc.SimulationInterrupted) as info:
        esmc.simulate(mix, checkpoint=ckpt, **kw)
    assert info.value.checkpoint == ckpt and 0 < info.value.steps_done < info.value.total_steps
    monkeypatch.setattr(S, "run_kernel", real)
    res = esmc.simulate(mix, checkpoint=ckpt, resume=True, **kw)
    assert res.eta == ref.eta and res.collisions == ref.collisions
    assert np.array_equal(res.series["pxy_kinetic"], ref.series["pxy_kinetic"])
