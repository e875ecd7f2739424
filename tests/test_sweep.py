"""Sweeps (runkit engine, granvisc sweep, esmc sweep): chunks, keys and seeds, resume, Dask, the table.

What is checked against what:

* a chunked theory sweep against one :func:`granvisc.shear_viscosity` call on the
  whole grid (bit for bit: the chunks are slices of the same arrays, the engine
  is chosen once);
* an ESMC sweep's points against :func:`esmc.simulate` with the point's seed
  (bit for bit: replica *r* has the same stream in any block);
* a sweep on a 2-worker Dask ``LocalCluster`` against the same sweep run
  locally (bit for bit, every result column);
* a sweep killed (SIGKILL, the whole process group) half way and restarted:
  the result files written before the kill are not rewritten, only the missing
  blocks are computed, and the table equals that of an uninterrupted sweep.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import granvisc as gv
from esmc.sweep import derive_seed
from granvisc import cli
from runkit.keys import key_of
from runkit.tasks import DaskUnavailable
from granvisc.sweep import SpecError, load_spec, parse_param, theory_sweep

BASE = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
RESULT_COLUMNS = ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure", "gamma_1", "gamma_2", "c_1", "c_2",
                  "status")
ESMC_SETTINGS = dict(particles=600, replicas=4, duration=14.0, burn_in=2.0)
ESMC_POINTS = [dict(mass_ratio=4.0, x1=0.5, phi=phi, alpha=alpha) for phi in (0.1, 0.25) for alpha in (0.9, 0.7)]
ESMC_COLUMNS = ("eta", "eta_err", "eta_kinetic", "eta_collisional", "gamma_1", "gamma_1_err", "c_1", "c_2", "zeta",
                "zeta_err", "pressure", "pressure_err", "collisions_per_particle", "seed", "key")


def _env():
    return {**os.environ, "PYTHONWARNINGS": "ignore"}


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


# ------------------------------------------------------------ keys, seeds
def test_keys_and_seeds_are_pure_functions_of_the_parameters():
    a = key_of({"x": 1.0, "y": [1, 2], "z": {"b": 2, "a": 1}})
    b = key_of({"z": {"a": 1, "b": 2}, "y": (1, 2), "x": np.float64(1.0)})
    assert a == b  # order of keys, tuple vs list, numpy scalars do not matter
    assert key_of({"x": 1.0 + 1e-15}) != key_of({"x": 1.0})
    assert key_of({"x": -0.0}) == key_of({"x": 0.0})
    s1 = derive_seed(7, a)
    assert s1 == derive_seed(7, a) and 0 <= s1 < 2**63
    assert len({derive_seed(7, k) for k in ("p1", "p2", "p3")} | {derive_seed(8, "p1")}) == 4
    with pytest.raises(ValueError, match="seed must be an integer in"):
        derive_seed(-1, a)


def test_spec_values_and_errors(tmp_path):
    assert parse_param("alpha=0.5:1:3")[1].tolist() == [0.5, 0.75, 1.0]
    assert parse_param("phi=0,0.2")[1].tolist() == [0.0, 0.2]
    for bad, needle in [("alpha", "expected NAME="), ("beta=1", "must be one of"), ("phi=0:1:x", "bad values for phi"),
                        ("phi=0:1:0", "bad values for phi")]:
        with pytest.raises(SpecError, match=needle):
            parse_param(bad)
    spec = tmp_path / "s.toml"
    spec.write_text('[grid]\nalpha = {start = 0.5, stop = 1.0, num = 3}\nphi = [0.1]\n[mixture]\nmass_ratio = 2.0\n')
    d = load_spec(spec)
    assert d["grid"]["alpha"].tolist() == [0.5, 0.75, 1.0] and d["mixture"] == {"mass_ratio": 2.0}
    spec.write_text("[grid]\nalpha = {start = 0.5, stop = 1.0}\n")
    with pytest.raises(SpecError, match=r"grid.alpha: expected \{start, stop, num\}"):
        load_spec(spec)
    spec.write_text("[gird]\nalpha = [1]\n")
    with pytest.raises(SpecError, match="unknown entries"):
        load_spec(spec)
    spec.write_text("alpha = [\n")
    with pytest.raises(SpecError, match="not valid TOML"):
        load_spec(spec)


# ---------------------------------------------------------- theory sweep
def test_theory_sweep_in_chunks_is_the_one_call_result_bit_for_bit(tmp_path):
    alpha = np.linspace(0.5, 1.0, 13)
    phi = np.linspace(0.0, 0.45, 11)
    table, stats = theory_sweep(BASE, {"alpha": alpha, "phi": phi}, chunk=20, results_dir=tmp_path / "r", workers=1)
    assert stats.total == stats.computed == 8  # ceil(143 / 20)
    A, P = np.meshgrid(alpha, phi, indexing="ij")
    r = gv.shear_viscosity(gv.Mixture(**{**BASE, "alpha": A.ravel(), "phi": P.ravel()}), on_failure="nan")
    for k in ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure"):
        assert np.array_equal(table[k], getattr(r, k), equal_nan=True), k
    assert np.array_equal(table["gamma_2"], r.gamma[:, 1]) and np.array_equal(table["c_1"], r.c[:, 0])
    assert np.array_equal(table["alpha"], A.ravel()) and np.array_equal(table["phi"], P.ravel())
    # a restarted sweep reuses the chunks it finds, and computes the missing ones
    files = sorted((tmp_path / "r").glob("*.npz"))
    assert len(files) == 8
    for f in files[:3]:
        f.unlink()
    again, stats = theory_sweep(BASE, {"alpha": alpha, "phi": phi}, chunk=20, results_dir=tmp_path / "r", workers=1)
    assert (stats.computed, stats.reused) == (3, 5)
    for k in RESULT_COLUMNS:
        assert np.array_equal(again[k], table[k], equal_nan=True), k


def test_theory_sweep_process_pool_equals_inline(tmp_path):
    grid = {"alpha": np.linspace(0.6, 1.0, 9), "x1": np.linspace(0.0, 1.0, 9)}
    inline, _ = theory_sweep(BASE, grid, chunk=27, workers=1)
    pooled, stats = theory_sweep(BASE, grid, chunk=27, workers=2)
    assert stats.backend == "pool(2)" and stats.computed == 3
    for k in RESULT_COLUMNS:
        assert np.array_equal(pooled[k], inline[k], equal_nan=True), k


def test_theory_sweep_per_species_form_and_bad_parameters():
    t, _ = theory_sweep(dict(masses=[4, 1, 2], diameters=[1, 1, 1.5], fractions=[0.2, 0.5, 0.3], phi=0.3, alpha=0.8),
                        {"alpha": [0.7, 0.9]}, workers=1)
    assert t["masses_3"].tolist() == [2.0, 2.0] and "gamma_3" in t and t["alpha"].tolist() == [0.7, 0.9]
    with pytest.raises(SpecError, match="not available with masses/diameters/fractions"):
        theory_sweep(dict(masses=[4, 1], phi=0.3, alpha=0.8), {"x1": [0.5]}, workers=1)
    with pytest.raises(ValueError, match="alpha must lie in"):
        theory_sweep(BASE, {"alpha": [0.5, 1.2]}, workers=1)  # the whole grid is validated before any work
    with pytest.raises(ValueError, match="chunk must be an integer >= 1"):
        theory_sweep(BASE, {"alpha": [0.5]}, chunk=0)


def test_granvisc_sweep_cli_with_a_spec_file_and_flags(tmp_path, capsys):
    spec = tmp_path / "grid.toml"
    spec.write_text(
        'out = "grid.csv"\n[mixture]\nmass_ratio = 2.0\nx1 = 0.3\n[grid]\nalpha = [0.7, 0.9]\nphi = [0.1, 0.2, 0.3]\n'
        '[theory]\nthermostat = "free"\nchunk = 4\n'
    )
    out = tmp_path / "g.csv"
    assert cli.main(["sweep", str(spec), "--size-ratio", "1.5", "--out", str(out), "--workers", "1"]) == 0
    msg = capsys.readouterr().out
    assert "wrote 6 points" in msg and "2 chunks computed" in msg
    rows = _rows(out)
    assert len(rows) == 6 and {r["thermostat"] for r in rows} == {"free"}
    r = gv.shear_viscosity(gv.Mixture(mass_ratio=2.0, size_ratio=1.5, x1=0.3, phi=0.3, alpha=0.9), "free")
    assert float(rows[-1]["eta"]) == float(r.eta) and float(rows[-1]["size_ratio"]) == 1.5
    assert rows[0]["git_revision"] and rows[0]["granvisc_version"] == gv.__version__
    assert not (tmp_path / "g.csv.parts").exists()  # theory chunks are removed once the table is written
    assert not out.with_suffix(".parquet").exists()  # no side file (issue 23): the suffix of --out picks the format
    pq = pytest.importorskip("pyarrow.parquet")
    assert cli.main(["sweep", str(spec), "--size-ratio", "1.5", "--out", str(out.with_suffix(".parquet")),
                     "--workers", "1"]) == 0
    t = pq.read_table(out.with_suffix(".parquet"))
    assert t.num_rows == 6 and t.column("eta").to_pylist()[-1] == float(r.eta)


def test_dask_options_without_dask_are_one_clear_error(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import fails as if not installed
    with pytest.raises(DaskUnavailable, match=r"pip install 'granvisc\[dask\]'"):
        theory_sweep(BASE, {"alpha": [0.5, 0.6]}, dask_local=2)
    assert cli.main(["sweep", "--param", "alpha=0.5:1:3", "--out", str(tmp_path / "x.csv"), "--scheduler",
                     "tcp://127.0.0.1:1"]) == 2


# -------------------------------------------------------------- esmc sweep
@pytest.mark.esmc
@pytest.mark.numba
def test_esmc_sweep_points_are_simulate_bit_for_bit(tmp_path):
    import esmc
    from esmc.sweep import esmc_sweep

    pts = ESMC_POINTS[:2] + ESMC_POINTS[:1]  # a duplicate is simulated once
    table, stats = esmc_sweep(pts, settings=ESMC_SETTINGS, seed=3, replicas_per_task=3, results_dir=tmp_path / "r",
                              workers=1, theory=False)
    assert len(table["eta"]) == 2 and stats.computed == 4  # 2 points x blocks of 3 + 1 replicas
    for k, p in enumerate(ESMC_POINTS[:2]):
        ref = esmc.simulate(gv.Mixture(**p), seed=table["seed"][k], theory=False, **ESMC_SETTINGS)
        assert table["eta"][k] == ref.eta and table["eta_err"][k] == ref.eta_stderr
        assert table["c_2"][k] == ref.c[1] and table["zeta_err"][k] == ref.zeta_stderr
        assert table["collisions_per_particle"][k] == ref.collisions_per_particle
    # the seed of a point does not depend on the other points of the sweep
    alone, _ = esmc_sweep(ESMC_POINTS[1:2], settings=ESMC_SETTINGS, seed=3, results_dir=tmp_path / "s", workers=1,
                          theory=False)
    assert alone["seed"] == table["seed"][1:] and alone["eta"] == table["eta"][1:]
    with pytest.raises(ValueError, match="a sweep point may give mixture parameters"):
        esmc_sweep([dict(phi=0.1, alpha=0.9, colour=1)], settings=ESMC_SETTINGS)
    with pytest.raises(ValueError, match="unknown simulation setting"):
        esmc_sweep(ESMC_POINTS[:1], settings=dict(particle=10))
    with pytest.raises(ValueError, match="alpha must lie in"):
        esmc_sweep([dict(phi=0.1, alpha=1.5)], settings=ESMC_SETTINGS)


@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                       silence_logs=40)
    try:
        yield cluster
    finally:
        cluster.close()


@pytest.mark.esmc
@pytest.mark.numba
def test_a_2_worker_dask_cluster_gives_the_local_results(dask_cluster, tmp_path):
    from esmc.sweep import esmc_sweep

    address = dask_cluster.scheduler_address
    grid = {"alpha": np.linspace(0.5, 1.0, 7), "phi": np.linspace(0.0, 0.4, 5)}
    local, _ = theory_sweep(BASE, grid, chunk=8, workers=2)
    remote, stats = theory_sweep(BASE, grid, chunk=8, scheduler=address)
    assert stats.backend == f"dask({address})" and stats.computed == 5
    for k in RESULT_COLUMNS:
        assert np.array_equal(remote[k], local[k], equal_nan=True), k

    kw = dict(settings=ESMC_SETTINGS, seed=11, replicas_per_task=2, theory=False)
    local, lstats = esmc_sweep(ESMC_POINTS, workers=2, **kw)
    remote, rstats = esmc_sweep(ESMC_POINTS, scheduler=address, **kw)
    assert lstats.backend == "pool(2)" and rstats.backend.startswith("dask(") and rstats.computed == 8
    for k in ESMC_COLUMNS:
        assert remote[k] == local[k], k


@pytest.mark.esmc
@pytest.mark.numba
def test_esmc_sweep_cli_dask_local_and_spec(tmp_path):
    pytest.importorskip("dask.distributed")
    spec = tmp_path / "s.toml"
    spec.write_text(
        "seed = 5\n[mixture]\nmass_ratio = 4.0\nx1 = 0.5\nalpha = 0.8\n[grid]\nphi = [0.1, 0.2]\n"
        "[esmc]\nparticles = 600\nreplicas = 2\nduration = 14.0\nburn_in = 2.0\ntheory = false\n"
    )
    outs = {}
    for name, extra in (("local", ["--workers", "1"]), ("dask", ["--dask-local", "2"])):
        out = tmp_path / f"{name}.csv"
        p = subprocess.run([sys.executable, "-m", "esmc", "sweep", str(spec), "--out", str(out), *extra],
                           capture_output=True, text=True, env=_env(), timeout=300)
        assert p.returncode == 0, p.stderr
        assert "wrote 2 points" in p.stdout and "2 replica blocks computed" in p.stdout
        outs[name] = _rows(out)
    assert "dask(LocalCluster, 2 workers)" in p.stdout
    for a, b in zip(outs["local"], outs["dask"]):
        for k in ESMC_COLUMNS:
            assert a[k] == b[k], k


RESUME = ["sweep", "--mass-ratio", "4", "--x1", "0.5", "--param", "phi=0.1,0.2,0.3", "--param", "alpha=0.9,0.7",
          "--particles", "1000", "--replicas", "4", "--duration", "20", "--replicas-per-task", "1", "--seed", "2",
          "--no-theory", "--workers", "2"]


@pytest.mark.esmc
@pytest.mark.numba
def test_a_killed_sweep_resumes_without_recomputing_finished_blocks(tmp_path):
    out = tmp_path / "s.csv"
    parts = tmp_path / "s.csv.parts"
    cmd = [sys.executable, "-m", "esmc", *RESUME, "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), start_new_session=True)
    deadline = time.time() + 240
    while time.time() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"the sweep ended before it could be killed: {proc.communicate()}")
        if parts.is_dir() and len(list(parts.glob("*.json"))) >= 6:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the driver and its workers, as in a crash
    proc.communicate(timeout=60)
    before = {p.name: p.stat().st_mtime_ns for p in parts.glob("*.json")}
    assert 6 <= len(before) < 24 and not out.exists()
    for name in before:  # only complete files: each parses
        json.loads((parts / name).read_text())

    p = subprocess.run(cmd, capture_output=True, text=True, env=_env(), timeout=300)
    assert p.returncode == 0, p.stderr
    assert f"{24 - len(before)} replica blocks computed, {len(before)} reused" in p.stdout
    after = {q.name: q.stat().st_mtime_ns for q in parts.glob("*.json")}
    assert len(after) == 24 and all(after[n] == t for n, t in before.items())  # finished blocks untouched

    # the table equals that of a sweep that was never interrupted
    from esmc.sweep import esmc_sweep

    pts = [dict(mass_ratio=4.0, x1=0.5, phi=phi, alpha=alpha) for phi in (0.1, 0.2, 0.3) for alpha in (0.9, 0.7)]
    ref, _ = esmc_sweep(pts, settings=dict(particles=1000, replicas=4, duration=20.0), seed=2, replicas_per_task=1,
                        workers=1, theory=False)
    rows = _rows(out)
    assert len(rows) == 6
    for row, k in zip(rows, range(6)):
        assert float(row["eta"]) == ref["eta"][k] and float(row["gamma_1_err"]) == ref["gamma_1_err"][k]
        assert int(row["seed"]) == ref["seed"][k]
