"""Benchmark of the Sonine order: run time against error, N = 1..NMAX and ``sonine="auto"``.

Prints a table and writes JSON; it is not a test.  Run::

    python benchmarks/bench_sonine.py [--points 100000] [--repeats 5] [--json book/data/benchmarks/sonine_runtime.json]
    python benchmarks/bench_sonine.py --speed [--points 100000] [--repeats 5]   # the speed lines only

The speed lines (always printed first): binary points/s at N = 1 (the first-Sonine kernel) and at
``sonine="auto"`` (the order-N engine, default rtol), each the median of ``--repeats`` over the
batch, against a naive per-point loop (one ``Mixture`` and one call per point, over
``--naive-points`` of them) in the same run, and the same per point single-threaded
(``numba.set_num_threads(1)``), in microseconds.  The machine may be shared: compare the ratios.

For every setting (N = 1 .. NMAX fixed, ``auto`` at rtol = 1e-3 and 1e-4):

* **points/s**: ``granvisc.shear_viscosity(mix, sonine=...)`` on ``--points`` random binary
  points (the distribution of ``bench_theory.py``: m1/m2 in [0.1, 10], sigma1/sigma2 in
  [0.5, 2], x1 in [0, 1], phi in [0, 0.5], alpha in [0.5, 1]; driven, cumulants kept),
  homogeneous state included, median of ``--repeats`` after a warm-up (Numba compiled and
  cached before timing); N = 1 (the first-Sonine kernel) is the baseline, timed in the same
  process, alternating with the others (the machine is shared: the ratios matter);
* **error against the converged value**: relative |eta_setting - eta_ref|/eta_ref, eta_ref =
  ``sonine="auto"`` at rtol = 1e-6 (the N = 6 value where that is not reached); median, 99th
  percentile and max over the points where the reference is converged to 1e-4 (its
  truncation error <= 1e-4), and the share of points where it is not: there (strong dissipation
  with a dilute heavy or light species) the series does not converge and no order is "the" value;
* **error against the ESMC**: RMS and largest relative deviation of eta* from the simulations
  of the book (``book/data/fig*.csv``: Figs. 2-8, driven; 110 rows, 73 distinct points), and the share of rows
  within one and two of the ESMC's standard errors.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import granvisc as gv
from granvisc import sonine as GS
from granvisc import status as gst
from runkit.files import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]


def random_points(n, seed=2026):
    """The benchmark's parameter distribution (as benchmarks/bench_theory.py: binary, one alpha)."""
    rng = np.random.default_rng(seed)
    return dict(mass_ratio=10 ** rng.uniform(-1, 1, n), size_ratio=10 ** rng.uniform(-0.3, 0.3, n),
                x1=rng.uniform(0, 1, n), phi=rng.uniform(0, 0.5, n), alpha=rng.uniform(0.5, 1, n))


SETTINGS = [(n, None) for n in range(1, GS.NMAX + 1)] + [("auto", 1e-3), ("auto", 1e-4)]


def label(sonine, rtol):
    return f"N = {sonine}" if sonine != "auto" else f"auto, rtol = {rtol:g}"


def esmc_rows():
    """All ESMC rows of the book (dict of arrays), one per simulated point (duplicates across figures removed)."""
    sys.path.insert(0, str(ROOT / "book"))
    import bookdata as bd

    cols = ("phi", "mass_ratio", "size_ratio", "x1", "alpha", "eta", "eta_err", "eta_kinetic", "eta_kinetic_err",
            "gamma_1", "gamma_1_err", "gamma_2", "gamma_2_err", "c_1", "c_1_err", "c_2", "c_2_err")
    rows, seen = {k: [] for k in cols}, set()
    for name in bd.esmc_files():
        d = bd.load_esmc(name)
        for i in range(len(d["eta"])):
            key = tuple(round(float(d[k][i]), 9) for k in cols[:5])
            if key in seen:
                continue
            seen.add(key)
            for k in cols:
                rows[k].append(float(d[k][i]))
    return {k: np.array(v) for k, v in rows.items()}


def esmc_deviation(rows, sonine, rtol, quantity="eta"):
    """Relative deviation (theory - ESMC)/ESMC of ``quantity`` at every ESMC row, the status, and the
    deviation in units of the ESMC standard error."""
    mix = gv.Mixture(mass_ratio=rows["mass_ratio"], size_ratio=rows["size_ratio"], x1=rows["x1"], phi=rows["phi"],
                     alpha=rows["alpha"])
    kw = {} if rtol is None else {"rtol": rtol}
    r = gv.shear_viscosity(mix, sonine=sonine, on_failure="nan", **kw)
    th = np.asarray(getattr(r, quantity))
    dev = (th - rows[quantity]) / rows[quantity]
    z = (th - rows[quantity]) / rows[quantity + "_err"]
    return dev, z, np.asarray(r.status)


def timed(fn, repeats):
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), ts


def speed(P, repeats, naive_points):
    """The speed lines: (batch points/s, naive loop points/s, single-thread us/point) at N = 1 and auto."""
    import numba

    pts = random_points(P)
    mix = gv.Mixture(**pts)
    one = [gv.Mixture(**{k: float(v[i]) for k, v in pts.items()}) for i in range(naive_points)]
    out = {}
    for name, kw in (("N = 1", {}), ("auto", {"sonine": "auto"})):
        gv.shear_viscosity(gv.Mixture(**random_points(200, seed=1)), on_failure="nan", **kw)  # compile / load cache
        gv.shear_viscosity(one[0], on_failure="nan", **kw)
        t, _ = timed(lambda: gv.shear_viscosity(mix, on_failure="nan", **kw), repeats)

        def naive():
            for m in one:
                gv.shear_viscosity(m, on_failure="nan", **kw)

        tn, _ = timed(naive, max(1, repeats // 2))
        threads = numba.get_num_threads()
        numba.set_num_threads(1)
        try:
            t1, _ = timed(lambda: gv.shear_viscosity(mix, on_failure="nan", **kw), max(1, repeats // 2))
        finally:
            numba.set_num_threads(threads)
        out[name] = dict(points_per_s=P / t, naive_points_per_s=naive_points / tn, ratio=(P / t) / (naive_points / tn),
                         us_per_point_1_thread=1e6 * t1 / P, threads=threads)
        o = out[name]
        print(f"speed {name:<6}: {o['points_per_s']:.3g} points/s ({threads} threads, median of {repeats}); naive "
              f"per-point loop {o['naive_points_per_s']:.3g} points/s (x{o['ratio']:.0f}); single thread "
              f"{o['us_per_point_1_thread']:.2f} us/point", flush=True)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--naive-points", type=int, default=300, help="points of the naive per-point loop")
    ap.add_argument("--speed", action="store_true", help="print the speed lines only")
    ap.add_argument("--json", default=str(ROOT / "book" / "data" / "benchmarks" / "sonine_runtime.json"),
                    help="write the figures here ('' for none)")
    a = ap.parse_args()
    P = a.points
    speed_lines = speed(P, a.repeats, a.naive_points)
    if a.speed:
        return
    mix = gv.Mixture(**random_points(P))
    warm = gv.Mixture(**random_points(200, seed=1))
    for s, r in SETTINGS:  # compile (or load from the cache) every engine before timing
        gv.shear_viscosity(warm, sonine=s, rtol=r or gv.viscosity.SONINE_RTOL, on_failure="nan")
    ref = gv.shear_viscosity(mix, sonine="auto", rtol=1e-6, on_failure="nan")
    ref_unconv = float(np.mean((ref.status & gst.SONINE_UNCONVERGED) != 0))
    good = np.asarray(ref.truncation_error <= 1e-4)  # the reference is converged to 1e-4 here
    ref_divergent = float(np.mean(~(ref.truncation_error <= 1e-2)))  # changes above 1 % at N = 6: no convergence
    base_times = []
    out = []
    rows = esmc_rows()
    print(f"{P} random binary points; reference converged to 1e-4 at {100 * np.mean(good):.1f} % of them, "
          f"changes above 1 % at N = 6 (no convergence) at {100 * ref_divergent:.1f} %")
    for s, rt in SETTINGS:
        kw = {} if rt is None else {"rtol": rt}
        holder = {}

        def run():
            holder["r"] = gv.shear_viscosity(mix, sonine=s, on_failure="nan", **kw)

        def base():
            gv.shear_viscosity(mix, on_failure="nan")

        tb, _ = timed(base, a.repeats)  # the baseline beside every setting (shared machine)
        t, ts = timed(run, a.repeats)
        base_times.append(tb)
        r = holder["r"]
        ok = np.isfinite(r.eta) & np.isfinite(ref.eta) & good
        err = np.abs(r.eta[ok] - ref.eta[ok]) / np.abs(ref.eta[ok])
        dev, z, st = esmc_deviation(rows, s, rt)
        fin = np.isfinite(dev)
        dk, zk, _ = esmc_deviation(rows, s, rt, "eta_kinetic")
        out.append(dict(
            setting=label(s, rt), sonine=s, rtol=rt, seconds=t, seconds_all=ts, points_per_s=P / t,
            baseline_points_per_s=P / tb, speed_ratio_to_n1=tb / t,
            orders_used={str(k): int(v) for k, v in enumerate(np.bincount(np.asarray(r.sonine).ravel(),
                                                                           minlength=GS.NMAX + 1)) if v},
            unconverged_share=float(np.mean((r.status & gst.SONINE_UNCONVERGED) != 0)),
            err_vs_converged=dict(median=float(np.median(err)), p99=float(np.quantile(err, 0.99)),
                                  max=float(np.max(err))),
            esmc=dict(rows=int(fin.sum()), rms=float(np.sqrt(np.mean(dev[fin] ** 2))),
                      max_abs=float(np.max(np.abs(dev[fin]))), mean=float(np.mean(dev[fin])),
                      within_1se=float(np.mean(np.abs(z[fin]) <= 1)), within_2se=float(np.mean(np.abs(z[fin]) <= 2)),
                      unconverged_rows=int(np.sum((st & gst.SONINE_UNCONVERGED) != 0)),
                      eta_kinetic_rms=float(np.sqrt(np.nanmean(dk ** 2))),
                      eta_kinetic_max_abs=float(np.nanmax(np.abs(dk)))),
        ))
        o = out[-1]
        print(f"{o['setting']:<20} {o['points_per_s']:>11.3g} pts/s  (N = 1: {o['baseline_points_per_s']:.3g}/s, "
              f"x{1 / o['speed_ratio_to_n1']:.1f} slower)   err vs converged: median {o['err_vs_converged']['median']:.1e}"
              f"  max {o['err_vs_converged']['max']:.1e}   ESMC: RMS {100 * o['esmc']['rms']:.2f} %  "
              f"max {100 * o['esmc']['max_abs']:.2f} %  within 2 s.e. {100 * o['esmc']['within_2se']:.0f} %",
              flush=True)
    figures = dict(
        benchmark="bench_sonine", points=P, repeats=a.repeats, distribution=(
            "binary: m1/m2 = 10^U(-1,1), sigma1/sigma2 = 10^U(-0.3,0.3), x1 = U(0,1), phi = U(0,0.5), "
            "alpha = U(0.5,1); driven, cumulants kept"),
        reference="sonine='auto', rtol=1e-6 (N = 6 where unconverged)", reference_unconverged_share=ref_unconv,
        reference_converged_1e4_share=float(np.mean(good)), reference_divergent_share=ref_divergent,
        esmc_rows=int(len(rows["eta"])), cpu_count=os.cpu_count(),
        numba_threads=int(__import__("numba").get_num_threads()), machine=platform.machine(),
        python=platform.python_version(), date=time.strftime("%Y-%m-%d %H:%M"), results=out, speed=speed_lines,
    )
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(a.json, json.dumps(figures, indent=2))
        print(f"wrote {a.json}")


if __name__ == "__main__":
    main()
