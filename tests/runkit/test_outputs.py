"""Issue 23: nothing that the user did not name is replaced, and every limit is told before the work starts.

One test (or parametrized set) per case of the issue.  The expected contents are what the
test itself wrote (a user's file) or an independent reading of the file written; the
memory estimate is compared with tracemalloc's measured peak.
"""

from __future__ import annotations

import csv
import os
import signal
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import granvisc as gv
from granvisc import cli, cost
from runkit import outputs
from runkit.files import OutputError
from runkit.tables import write_table

SWEEP = ["sweep", "--param", "phi=0.1,0.2", "--workers", "1", "--no-progress"]
USER = "my own measurements\n1,2,3\n"
ESMC = ["sweep", "--masses", "1", "--phi", "0.1", "--param", "alpha=0.9", "--particles", "200", "--replicas", "2",
        "--duration", "10", "--burn-in", "2", "--no-theory", "--no-progress", "--workers", "1"]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _data_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))


# ------------------------------------------------ 1. a user's file, another sweep's table
def test_1_granvisc_sweep_never_replaces_a_users_file(tmp_path, capsys):
    mine = tmp_path / "mine.csv"
    mine.write_text(USER)
    assert cli.main([*SWEEP, "--out", str(mine)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert str(mine) in line and "--overwrite" in line
    assert mine.read_text() == USER and sorted(p.name for p in tmp_path.iterdir()) == ["mine.csv"]  # nothing ran
    assert cli.main([*SWEEP, "--out", str(mine), "--overwrite"]) == 0
    assert len(_data_rows(mine)) == 2


def test_1_a_rerun_replaces_its_own_table_another_sweep_does_not(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert cli.main([*SWEEP, "--out", str(out)]) == 0
    first = out.read_text()
    assert cli.main([*SWEEP, "--out", str(out)]) == 0  # the same request: its own output
    assert out.read_text().splitlines()[1:] == first.splitlines()[1:]
    capsys.readouterr()
    other = ["sweep", "--param", "phi=0.1,0.3", "--workers", "1", "--no-progress", "--out", str(out)]
    assert cli.main(other) == 2
    assert "--overwrite" in _one_line(capsys.readouterr().err) and out.read_text() == first


def test_1_the_request_key_is_in_the_table_and_read_back(tmp_path):
    table = {"a": np.array([1.0, 2.0]), "b": ["x", "y"]}
    plain, commented = tmp_path / "p.csv", tmp_path / "c.csv"
    write_table(table, plain, key="k123")
    write_table(table, commented, header=["made by a test"], key="k456")
    assert plain.read_text().splitlines()[0] == "a,b,request_key"  # a plain CSV stays plain: one more column
    assert commented.read_text().splitlines()[1] == "# runkit-request: k456"
    assert outputs.stored_key(plain) == "k123" and outputs.stored_key(commented) == "k456"
    (tmp_path / "u.csv").write_text(USER)
    assert outputs.stored_key(tmp_path / "u.csv") is None
    pytest.importorskip("pyarrow")
    write_table(table, tmp_path / "t.parquet", key="k789")
    assert outputs.stored_key(tmp_path / "t.parquet") == "k789"


@pytest.mark.esmc
@pytest.mark.numba
def test_1_esmc_sweep_never_replaces_a_users_file(tmp_path, capsys):
    from esmc import cli as ecli

    mine = tmp_path / "mine.csv"
    mine.write_text(USER)
    assert ecli.main([*ESMC, "--out", str(mine)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert str(mine) in line and "--overwrite" in line and mine.read_text() == USER
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.csv"]  # nothing simulated, no results folder
    out = tmp_path / "e.csv"
    assert ecli.main([*ESMC, "--out", str(out)]) == 0
    assert ecli.main([*ESMC, "--out", str(out)]) == 0  # a rerun: all blocks reused, its own table replaced
    assert "1 reused" in capsys.readouterr().out
    assert ecli.main([*ESMC, "--out", str(out), "--seed", "5"]) == 2  # another sweep
    assert "--overwrite" in _one_line(capsys.readouterr().err) and len(_data_rows(out)) == 1


# ------------------------------------------------------------ 2. no Parquet side file
@pytest.mark.parametrize("name", ["results.csv", "table.tsv"])
def test_2_a_parquet_file_beside_the_table_is_never_touched(tmp_path, name):
    out = tmp_path / name
    theirs = out.with_suffix(".parquet")
    theirs.write_bytes(b"a user's parquet file")
    assert cli.main([*SWEEP, "--out", str(out)]) == 0
    assert theirs.read_bytes() == b"a user's parquet file" and len(_data_rows(out)) == 2


def test_2_a_parquet_table_is_a_named_output_under_the_same_rule(tmp_path, capsys):
    out = tmp_path / "t.parquet"
    out.write_bytes(b"a user's parquet file")
    assert cli.main([*SWEEP, "--out", str(out)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert out.read_bytes() == b"a user's parquet file" and ("--overwrite" in line or "needs pyarrow" in line)


# ------------------------------------------------------------ 3. nothing half-written
def test_3_out_and_results_named_alike_write_one_whole_table(tmp_path, capsys):
    out, results = tmp_path / "x.csv", tmp_path / "x.parquet"
    assert cli.main([*SWEEP, "--out", str(out), "--results", str(results)]) == 0
    assert len(_data_rows(out)) == 2 and not results.exists()  # no side file to collide with: one table
    capsys.readouterr()
    same = tmp_path / "y.parquet"
    assert cli.main([*SWEEP, "--out", str(same), "--results", str(same)]) == 2
    assert "same path" in _one_line(capsys.readouterr().err) and not same.exists()


# ------------------------------------------------------------ 4. paths
def _loop(p):
    p.symlink_to(p.name)


def _dangling(p):
    p.symlink_to("nowhere.csv")


def _folder(p):
    p.mkdir()


@pytest.mark.parametrize("make,flag,words", [
    (_loop, "--out", "symlink loop"),
    (_dangling, "--out", "dangling symlink"),
    (_folder, "--out", "is a folder"),
    (lambda p: p.write_text("x"), "--results", "is a file"),
    (lambda p: p.write_text("x"), "--out-under", "is a file, not a folder"),
], ids=["loop", "dangling", "folder-for-file", "file-for-folder", "under-a-file"])
def test_4_bad_paths_are_one_line_before_any_work(tmp_path, capsys, make, flag, words):
    p = tmp_path / "o.csv"
    make(p)
    before = sorted(x.name for x in tmp_path.iterdir())
    if flag == "--out-under":
        args = ["--out", str(p / "t.csv")]
    elif flag == "--results":
        args = ["--out", str(tmp_path / "t.csv"), "--results", str(p)]
    else:
        args = ["--out", str(p)]
    assert cli.main([*SWEEP, *args]) == 2
    line = _one_line(capsys.readouterr().err)
    assert words in line and str(p) in line
    assert sorted(x.name for x in tmp_path.iterdir()) == before  # nothing written, no results folder


def test_4_esmc_run_refuses_a_symlink_loop_in_one_line(tmp_path, capsys):
    from esmc import cli as ecli

    p = tmp_path / "r.npz"
    _loop(p)
    assert ecli.main(["run", "--particles", "200", "--replicas", "2", "--out", str(p)]) == 2
    assert "symlink loop" in _one_line(capsys.readouterr().err)


def test_4_check_path_directly():
    with pytest.raises(OutputError, match="empty path"):
        outputs.check_path("", "--out")
    with pytest.raises(ValueError, match="kind must be"):
        outputs.check_path("x", "--out", "pipe")


# ------------------------------------------------------------ 5. signals tell the truth
def _interrupt_during(monkeypatch, module, name):
    real = getattr(module, name)

    def wrapped(*a, **k):
        os.kill(os.getpid(), signal.SIGINT)  # flagged by the sweep's deferred handler: acted on at a safe point
        return real(*a, **k)

    monkeypatch.setattr(module, name, wrapped)


def test_5_a_signal_while_the_table_is_written_says_the_table_is_complete(tmp_path, capsys, monkeypatch):
    import granvisc.sweep as gsweep

    out = tmp_path / "t.csv"
    _interrupt_during(monkeypatch, gsweep, "write_table")
    assert cli.main([*SWEEP, "--out", str(out)]) == 130
    line = _one_line(capsys.readouterr().err)
    assert "table is complete" in line and str(out) in line and "kept" not in line
    assert len(_data_rows(out)) == 2 and not (tmp_path / "t.csv.parts").exists()  # what the line says


def test_5_a_signal_before_the_table_names_the_blocks_kept_and_the_command(tmp_path, capsys, monkeypatch):
    import granvisc.sweep as gsweep

    out = tmp_path / "t.csv"
    argv = [*SWEEP, "--chunk", "1", "--out", str(out)]
    _interrupt_during(monkeypatch, gsweep, "write_table")
    monkeypatch.setattr(cli, "_signals", type("S", (), {"check_interrupt": staticmethod(
        lambda: (_ for _ in ()).throw(KeyboardInterrupt()))}))  # the check after the blocks: interrupted there
    assert cli.main(argv) == 130
    line = _one_line(capsys.readouterr().err)
    assert "2 finished blocks are kept" in line and str(tmp_path / "t.csv.parts") in line
    assert outputs.command_line("granvisc", argv) in line and not out.exists()
    monkeypatch.undo()
    assert cli.main(argv) == 0  # the command the line shows resumes
    assert "0 chunks computed, 2 reused" in capsys.readouterr().out


def test_5_on_disk_messages():
    d = outputs.OnDisk("prog sweep --out t.csv", results=Path("t.csv.parts"), blocks=lambda: 0)
    assert "before any of the blocks finished" in d.message("interrupted")
    d.blocks = lambda: 3
    assert "3 finished blocks are kept in t.csv.parts" in d.message("interrupted")
    d.tables = [Path("t.csv")]
    d.blocks_removed = True
    assert d.message("interrupted") == ("interrupted; the table is complete in t.csv: nothing was lost, nothing "
                                        "to resume")


# ------------------------------------------------------------ 6. cost told up front
def test_6_twenty_thousand_species_are_refused_before_any_allocation(monkeypatch, capsys):
    monkeypatch.setattr(cost, "available_bytes", lambda: 2**30)  # a 1 GiB machine: deterministic
    masses = ",".join(["1.0"] * 20000)
    tracemalloc.start()
    assert cli.main(["viscosity", "--masses", masses]) == 2
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    line = _one_line(capsys.readouterr().err)
    assert "--masses" in line and "20000 species" in line and "GiB" in line and "fewer species" in line
    # refused before any 20000 x 20000 array (3.2 GB): what was allocated is the parsing of the list
    assert peak < 100 * 2**20


def test_6_the_library_refuses_too(monkeypatch):
    monkeypatch.setattr(cost, "available_bytes", lambda: 10**6)
    monkeypatch.setattr(cost, "ALWAYS_FITS", 0)  # (small needs are not checked: no /proc read per call)
    mix = gv.Mixture(masses=np.linspace(1, 2, 400), phi=0.2, alpha=0.9)  # 400 species: ~15 MB needed
    with pytest.raises(ValueError, match=r"mixture with 400 species .* GiB"):
        gv.shear_viscosity(mix)


def test_6_a_sweep_is_refused_with_what_to_change():
    with pytest.raises(ValueError, match="split the grid"):
        cost.check_sweep({"masses": [1.0] * 50}, {"phi": np.linspace(0.1, 0.2, 10**6)}, have=2**30)
    assert cost.check_sweep({"mass_ratio": 2.0}, {"phi": [0.1, 0.2]}, have=2**30) < 2**20


def test_6_the_estimate_is_within_2x_of_the_measured_peak():
    rng = np.random.default_rng(0)
    s = 100

    def mix(n):
        return gv.Mixture(masses=rng.uniform(0.5, 2, n), diameters=rng.uniform(0.8, 1.2, n), phi=0.2, alpha=0.9)

    gv.shear_viscosity(mix(70))  # the same engine compiled/loaded first (its start-up is not the call's)
    m = mix(s)
    tracemalloc.start()
    gv.shear_viscosity(m)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    est = cost.viscosity_bytes(s, 1)
    assert 0.5 <= est / peak <= 2.0, (est, peak)  # the bound: within a factor 2


# ------------------------------------------------------------ book data script
def test_book_script_refuses_a_data_file_it_did_not_write(tmp_path, capsys):
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "book" / "scripts"))
    try:
        import esmc_sweeps
    finally:
        sys.path.pop(0)
    (tmp_path / "fig5.csv").write_text(USER)
    assert esmc_sweeps.main(["--figures", "fig5", "--out", str(tmp_path), "--no-progress"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "fig5.csv" in line and "--overwrite" in line
    assert (tmp_path / "fig5.csv").read_text() == USER and sorted(p.name for p in tmp_path.iterdir()) == ["fig5.csv"]


@pytest.mark.esmc
def test_6_an_esmc_sweep_is_refused_before_it_simulates():
    from esmc import cost as ecost
    from esmc.sweep import plan_sweep

    plan = plan_sweep([dict(masses=[1.0], phi=0.1, alpha=0.9)],
                      dict(particles=20000, replicas=8, duration=10, burn_in=2), seed=1, replicas_per_task=4)
    c = ecost.estimate(plan.tasks, workers=2)
    # two blocks of 4 replicas at once, each at least its velocities (4 x 20000 x 3 float64 = 1.92 MB)
    assert c.bytes >= 2 * 4 * 20000 * 3 * 8 and c.seconds > 0 and c.workers == 2
    with pytest.raises(ValueError, match=r"GiB .*--replicas-per-task"):
        ecost.check_sweep(plan.tasks, workers=2, have=10**6)


@pytest.mark.esmc
@pytest.mark.numba
def test_5_esmc_sweep_a_signal_while_the_table_is_written(tmp_path, capsys, monkeypatch):
    import esmc.sweep as esweep
    from esmc import cli as ecli

    out = tmp_path / "e.csv"
    _interrupt_during(monkeypatch, esweep, "write_table")  # esmc.cli imports it from esmc.sweep when it runs
    assert ecli.main([*ESMC, "--out", str(out)]) == 130
    line = _one_line(capsys.readouterr().err)
    assert "table is complete" in line and str(out) in line and len(_data_rows(out)) == 1
