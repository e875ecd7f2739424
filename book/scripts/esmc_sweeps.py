#!/usr/bin/env python
"""Run the ESMC sweeps behind the book's Results chapter and write book/data/<fig>.csv.

    python book/scripts/esmc_sweeps.py                  # every figure (~15 min on 2 cores)
    python book/scripts/esmc_sweeps.py --figures fig5   # one
    python book/scripts/esmc_sweeps.py --particles 100000 --replicas 10   # the paper's run size (hours)
    python book/scripts/esmc_sweeps.py --dask-local 4   # or --scheduler tcp://HOST:PORT

The book build never calls this; ``bash book/build.sh --rerun-esmc`` does, before building.
The sweeps (parameters of the paper's Figs. 2-8) are in ``book/bookdata.py``; this script
turns them into points and runs them with the ESMC sweep machinery (:mod:`esmc.sweep`:
replica blocks on all local cores or on Dask, per-block results kept in
``book/data/.sweep-results/`` so that an interrupted run resumes, points shared by
several figures simulated once).  Each file is written atomically, with the settings,
versions, git revision, seeds and wall time in its ``#`` header (format:
``book/data/README.md``).

Settings.  The defaults (20 000 particles, 8 replicas, 65 collision times after a
burn-in of 5, nu*dt = 3e-3) with esmc's default estimator (``extrapolate``, as
:mod:`esmc.defaults`): half of the replicas of a point start at a*(0) = 0.1 and half at
0.2 below phi = 0.3 (0.05 and 0.1 from there on, where eta* is large and a* eta*, the
departure from Navier-Stokes, must stay small); eta* is the a* -> 0 intercept of
eta0 + k a*^2 through the two plateaus, its error the propagated standard error
(Student-t 95 % intervals in eta_ci95_lo/hi, the bias it removed in eta_bias_removed).
"""

from __future__ import annotations

import argparse
import datetime
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import bookdata  # noqa: E402

#: Initial reduced shear rates a*(0) of a point (half of the replicas each; extrapolated to a* -> 0):
#: 0.1 and 0.2, or 0.05 and 0.1 for dense gases, where eta* is large and a* eta* (the departure from
#: Navier-Stokes) must stay small.
SHEAR_DILUTE, SHEAR_DENSE, PHI_DENSE = (0.1, 0.2), (0.05, 0.1), 0.3
#: Figures whose quantity is eta*(alpha)/eta*(1): the elastic points are simulated too.
RATIO_FIGURES = ("fig2",)
#: Columns of every file (book/data/README.md).
COLUMNS = ("phi", "mass_ratio", "size_ratio", "x1", "alpha", "eta", "eta_err", "eta_kinetic", "eta_kinetic_err",
           "eta_collisional", "eta_collisional_err", "replicas")
EXTRA = ("shear", "a_star", "gamma_1", "gamma_1_err", "gamma_2", "gamma_2_err", "c_1", "c_1_err", "c_2", "c_2_err",
         "zeta", "zeta_err", "pressure", "pressure_err", "eta_theory", "eta_kinetic_theory", "wall_seconds", "seed",
         "eta_ci95_lo", "eta_ci95_hi", "eta_bias_removed")


def figure_points(name: str) -> list[dict]:
    """The ESMC points of figure ``name`` (bookdata.FIGURES): mixture parameters and the shear rate."""
    spec = bookdata.ALL_FIGURES[name]
    fixed = dict(spec["fixed"])
    if spec.get("phis"):  # Fig. 3: one curve per phi, x = alpha
        curves = [{"phi": phi} for phi in spec["phis"]]
    else:
        alphas = list(spec["alphas"])
        if name in RATIO_FIGURES and 1.0 not in alphas:
            alphas.append(1.0)
        curves = [{"alpha": a} for a in alphas]
    out = []
    for curve in curves:
        for x in spec["points"]:
            p = {**fixed, **curve}
            if spec["x"] == "x1_over_x2":
                p["x1"] = x / (1.0 + x)
            else:
                p[spec["x"]] = float(x)
            p = {k: int(v) if k == "dimension" else float(v) for k, v in p.items()}
            p["shear"] = list(SHEAR_DENSE if p["phi"] >= PHI_DENSE else SHEAR_DILUTE)
            out.append(p)
    return out


def _rows(name, points, table, keys):
    """The data file's columns for ``points`` from the sweep table (rows found by point key)."""
    index = {k: i for i, k in enumerate(table["key"])}
    rows = [index[k] for k in keys]
    cols = {c: [table[c][i] for i in rows] for c in COLUMNS + EXTRA}
    if bookdata.ALL_FIGURES[name]["x"] == "x1_over_x2":
        cols["x1_over_x2"] = [x1 / (1.0 - x1) for x1 in cols["x1"]]
    if name in RATIO_FIGURES:
        # eta*(alpha, phi)/eta*(1, phi) from independent runs: errors add in quadrature
        elastic = {round(p["phi"], 12): i for i, p in enumerate(points) if p["alpha"] == 1.0}
        ratio, err = [], []
        for p, eta, e in zip(points, cols["eta"], cols["eta_err"]):
            j = elastic[round(p["phi"], 12)]
            e1, s1 = cols["eta"][j], cols["eta_err"][j]
            ratio.append(eta / e1)
            err.append(0.0 if p["alpha"] == 1.0 else eta / e1 * ((e / eta) ** 2 + (s1 / e1) ** 2) ** 0.5)
        cols["eta_ratio"], cols["eta_ratio_err"] = ratio, err
    return cols


def _burn_in(text: str):
    """``--burn-in``: a number of collision times, or ``auto``."""
    return text if text == "auto" else float(text)


def _fmt(value) -> str:
    return value if isinstance(value, str) else f"{value:g}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--figures", nargs="+", default=[f for f, s in bookdata.FIGURES.items() if s["points"]],
                   choices=sorted(bookdata.ALL_FIGURES),
                   help="figures to (re)compute (default: the paper's, all with ESMC points; the disk figures "
                        "disks_fig3 disks_fig5 when named)")
    p.add_argument("--particles", type=int, default=10_000, help="N = N1 + N2 per replica (default 10000; paper 1e5)")
    p.add_argument("--replicas", type=int, default=160, help="independent replicas per point (default 160; paper 10)")
    p.add_argument("--duration", type=float, default=40.0, help="run length in collision times nu*t (default 40)")
    p.add_argument("--burn-in", type=_burn_in, default="auto",
                   help="left out of the averages, nu*t, or auto (default auto: 5 relaxation times of the slowest species)")
    p.add_argument("--h", type=float, default=3e-3, help="time step nu*dt (default 3e-3; the paper's 3e-3 "
                   "lambda_11/V_01(0) is h = 1.7e-3 for one species, 5.4e-3 at Fig. 5's point)")
    p.add_argument("--seed", type=int, default=2003, help="sweep seed (default 2003); point seeds derive from it")
    p.add_argument("--replicas-per-task", type=int, default=20, help="replicas per task (default 20)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler tcp://HOST:PORT")
    p.add_argument("--dask-local", type=int, default=None, help="start a Dask LocalCluster of N workers")
    p.add_argument("--out", type=Path, default=bookdata.DATA_DIR, help="output folder (default: book/data)")
    p.add_argument("--results", type=Path, default=None,
                   help="per-block results, for resuming (default: OUT/.sweep-results)")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--overwrite", action="store_true",
                   help="replace data files that another run (other settings, or none recorded) wrote; without it "
                   "they are refused before anything runs (a rerun of the same settings replaces its own files)")
    args = p.parse_args(argv)

    try:
        from esmc.sweep import esmc_sweep, point_keys
        from granvisc.sweep import write_table
        from runkit import outputs
    except ImportError as exc:
        print(f"esmc_sweeps: esmc/granvisc are not importable ({exc}); nothing was run", file=sys.stderr)
        return 2
    import granvisc

    settings = dict(particles=args.particles, replicas=args.replicas, duration=args.duration, burn_in=args.burn_in,
                    h=args.h)
    figs = {name: figure_points(name) for name in args.figures if bookdata.ALL_FIGURES[name]["points"]}
    every = [pt for pts in figs.values() for pt in pts]
    results = args.results or args.out / ".sweep-results"
    # every data file is checked before anything runs (runkit.outputs): replaced only when this same request
    # (figure, points, settings, seed) wrote it, or with --overwrite
    keys = {name: outputs.request_key({"command": "book esmc_sweeps", "figure": name, "seed": args.seed,
                                       "points": point_keys(pts, settings)}) for name, pts in figs.items()}
    try:
        for name in figs:
            outputs.plan([outputs.Output(args.out / f"{name}.csv", "--out", table=True),
                          outputs.Output(results, "--results", "folder")], key=keys[name], overwrite=args.overwrite)
    except ValueError as exc:
        print(f"esmc_sweeps: error: {exc}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    table, stats = esmc_sweep(every, settings=settings, seed=args.seed, replicas_per_task=args.replicas_per_task,
                              results_dir=results, workers=args.workers, scheduler=args.scheduler,
                              dask_local=args.dask_local, progress=None if not args.no_progress else False)
    wall = time.perf_counter() - t0
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    revs = sorted(set(table["git_revision"]))
    for name, pts in figs.items():
        cols = _rows(name, pts, table, point_keys(pts, settings))
        order = ["x1_over_x2"] if "x1_over_x2" in cols else []
        order += list(COLUMNS) + (["eta_ratio", "eta_ratio_err"] if "eta_ratio" in cols else []) + list(EXTRA)
        cols = {c: cols[c] for c in order}
        errs = [e / v for e, v in zip(cols["eta_err"], cols["eta"])]
        header = [
            f"figure: {name}",
            f"quantity: {bookdata.ALL_FIGURES[name]['quantity']} (x = {bookdata.ALL_FIGURES[name]['x']})",
            f"dimension: {bookdata.dimension_of(name)} ({'hard disks, phi the area fraction' if bookdata.dimension_of(name) == 2 else 'hard spheres'})",
            f"esmc: {table['esmc_version'][0]}",
            f"granvisc: {granvisc.__version__}",
            f"commit: {';'.join(revs)}",
            f"particles: {args.particles}",
            f"replicas: {args.replicas}",
            f"duration: {args.duration:g} (nu t, run length)",
            f"burn_in: {_fmt(args.burn_in)} (nu t)",
            f"h: {args.h:g} (nu dt)",
            f"shear: a*(0) = {', '.join(map(str, SHEAR_DILUTE))} for phi < {PHI_DENSE:g}, "
            f"{', '.join(map(str, SHEAR_DENSE))} from there on (half of the replicas each)",
            "estimator: extrapolate (eta0 + k a*^2 through the two plateaus, a* -> 0); *_err are standard errors "
            "over the replicas propagated through the fit; eta_ci95_lo/hi Student-t 95 % intervals",
            f"seed: {args.seed} (sweep seed; each point's seed is in the seed column)",
            f"eta_rel_err: max {max(errs):.4f}, median {sorted(errs)[len(errs) // 2]:.4f}",
            f"command: python book/scripts/esmc_sweeps.py --particles {args.particles} --replicas {args.replicas} "
            f"--duration {args.duration:g} --burn-in {_fmt(args.burn_in)} --h {args.h:g} --seed {args.seed}",
            f"date: {date}",
            f"wall_s: {sum(cols['wall_seconds']):.1f} (this figure's points, summed over tasks); sweep {wall:.1f} "
            f"({stats.backend}, {stats.computed} blocks computed, {stats.reused} reused)",
        ]
        path = args.out / f"{name}.csv"
        write_table(cols, path, parquet=False, header=header, key=keys[name])
        print(f"{path}: {len(pts)} points, eta relative errors {min(errs):.4f}-{max(errs):.4f}")
    print(f"esmc_sweeps: {len(table['key'])} distinct points, {stats.computed} replica blocks computed, "
          f"{stats.reused} reused, {stats.backend}, {wall:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
