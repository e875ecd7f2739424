"""Coverage of the ESMC error bars: do the intervals of many independent default runs contain the true eta*?

An error bar is a claim; this checks it by repetition.  Three points:

``dilute``  one species, phi = 0, alpha = 1: the exact value eta* = 5/8 x 1.016034 (Chapman-Cowling's
            hard-sphere viscosity to all Sonine orders), not produced by this code.
``fig5``    Fig. 5's point (granvisc.defaults.FIG5_MIXTURE: m1/m2 = 4, sigma1/sigma2 = 1, x1 = 1/2,
            phi = 0.2, alpha = 0.9): a long-run reference (``reference`` part).
``strong``  one species, phi = 0, alpha = 0.5 (strong dissipation, strong shear thinning): a long-run
            reference.

For each point, ``--runs`` independent runs (seeds 1000 + i) with

``before``  the old ``esmc run`` defaults: plateau estimator, a*(0) = 0.1, 5000 particles, 4 replicas,
            20 collision times, burn-in 5; interval eta +- 2 stderr (what users read off the report);
``after``   the defaults of :mod:`esmc.defaults` (``esmc.simulate(mixture, seed=...)``); interval
            ``eta_ci95`` (Student t).

It prints the fraction of intervals that contain the reference (target >= 90 %; 95 % nominal), and
the mean bias over its standard error (std of the runs / sqrt(runs), the reference's error added in
quadrature; target |z| <= 2).

Usage::

    nice -n 10 python benchmarks/bench_esmc_coverage.py reference --point fig5 --json book/data/benchmarks/esmc_reference_fig5_a09.json
    nice -n 10 python benchmarks/bench_esmc_coverage.py reference --point strong --json book/data/benchmarks/esmc_reference_strong.json
    nice -n 10 python benchmarks/bench_esmc_coverage.py coverage --runs 40 --json book/data/benchmarks/esmc_coverage.json
    nice -n 10 python benchmarks/bench_esmc_coverage.py coverage --points dilute --particles 20000 --runs 40 \
        --json book/data/benchmarks/esmc_coverage_dilute_20000.json   # 4x the particles: bias resolved to ~0.25 %

The reference is computed with the new estimator but much longer runs, and three initial shear
rates (0.05, 0.1, 0.2) instead of the default two, so that its own O(a*^4) remainder differs
from the default's; its error bar is stored with it.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import subprocess
import sys
import time
import warnings

import numpy as np

import esmc
import granvisc
from runkit.files import atomic_write_text
from granvisc.defaults import FIG5_MIXTURE

#: Exact dilute elastic eta*: 5/8 (first Sonine order) x 1.016034 (all orders; Chapman & Cowling).
ETA_DILUTE = 5.0 / 8.0 * 1.016034

POINTS = {
    "dilute": dict(masses=[1.0], phi=0.0, alpha=1.0),
    "fig5": dict(FIG5_MIXTURE),
    "strong": dict(masses=[1.0], phi=0.0, alpha=0.5),
}
REFERENCE_FILES = {"fig5": "esmc_reference_fig5_precise.json", "strong": "esmc_reference_strong.json"}
#: The long runs of a reference: 3 shear rates x 16 replicas, 4x the particles, 2.5x the duration of the default.
REFERENCE_RUN = dict(particles=20000, replicas=48, shear=(0.05, 0.1, 0.2), duration=100.0, seed=10**6)
#: The old `esmc run` defaults (before the defaults were unified).
BEFORE = dict(particles=5000, replicas=4, duration=20.0, shear=0.1, burn_in=5.0, estimator="plateau")

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "book", "data", "benchmarks")


def _commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              cwd=HERE).stdout.strip()
    except OSError:
        return ""


def _write(doc, out):
    atomic_write_text(out, json.dumps(doc, indent=1))


def _meta():
    return dict(script="benchmarks/bench_esmc_coverage.py", commit=_commit(), date=datetime.date.today().isoformat(),
                cpu_count=os.cpu_count(), load_average_1min=os.getloadavg()[0])


def reference(point, out):
    mix = granvisc.Mixture(**POINTS[point])
    t0 = time.perf_counter()
    r = esmc.simulate(mix, theory=True, **REFERENCE_RUN)
    wall = time.perf_counter() - t0
    rv = r.replica_values
    groups = []
    for a0 in REFERENCE_RUN["shear"]:
        sel = rv["shear"] == a0
        groups.append(dict(a0=a0, a_star2=float(rv["a_star2"][sel].mean()), eta=float(rv["eta"][sel].mean()),
                           stderr=float(rv["eta"][sel].std(ddof=1) / np.sqrt(sel.sum()))))
    chi2 = sum(((g["eta"] - r.eta - r.eta_slope * g["a_star2"]) / g["stderr"]) ** 2 for g in groups)
    doc = dict(point=point, mixture=POINTS[point], run=dict(REFERENCE_RUN, shear=list(REFERENCE_RUN["shear"])),
               eta=r.eta, eta_stderr=r.eta_stderr, eta_ci95=r.eta_ci95, eta_dof=r.eta_dof, slope=r.eta_slope,
               slope_stderr=r.eta_slope_stderr, chi2=chi2, chi2_dof=len(groups) - 2, groups=groups,
               theory_eta=(r.theory or {}).get("eta"), wall_seconds=wall, **_meta())
    print(json.dumps({k: doc[k] for k in ("point", "eta", "eta_stderr", "slope", "slope_stderr", "chi2",
                                          "theory_eta", "wall_seconds")}))
    for g in groups:
        print(f"  a*(0) = {g['a0']:g}: <a*^2> = {g['a_star2']:.4f}  plateau {g['eta']:.5f} +- {g['stderr']:.5f}")
    if out:
        _write(doc, out)
    return doc


def _reference_value(point):
    if point == "dilute":
        return ETA_DILUTE, 0.0, "exact: 5/8 x 1.016034"
    path = os.path.join(DATA, REFERENCE_FILES[point])
    with open(path) as fh:
        ref = json.load(fh)
    return ref["eta"], ref["eta_stderr"], f"long run ({REFERENCE_FILES[point]})"


def _runs(point, which, n, particles=None):
    mix = granvisc.Mixture(**POINTS[point])
    size = {} if particles is None else dict(particles=particles)
    rows = []
    for i in range(n):
        seed = 1000 + i
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. the short-window warning of the old defaults
            if which == "before":
                r = esmc.simulate(mix, seed=seed, theory=False, **{**BEFORE, **size})
                lo, hi = r.eta - 2 * r.eta_stderr, r.eta + 2 * r.eta_stderr
            else:
                r = esmc.simulate(mix, seed=seed, theory=False, **size)
                lo, hi = r.eta_ci95
        rows.append(dict(seed=seed, eta=r.eta, stderr=r.eta_stderr, lo=lo, hi=hi,
                         bias_removed=r.eta_bias, wall=time.perf_counter() - t0))
    return rows


def _summary(rows, ref, ref_se):
    eta = np.array([x["eta"] for x in rows])
    inside = np.array([x["lo"] <= ref <= x["hi"] for x in rows])
    n = eta.size
    bias = float(eta.mean() - ref)
    se = float(np.hypot(eta.std(ddof=1) / np.sqrt(n), ref_se))
    return dict(runs=n, coverage=float(inside.mean()), mean_eta=float(eta.mean()), bias=bias,
                bias_rel=bias / ref, bias_stderr=se, z=bias / se,
                stderr_reported_median=float(np.median([x["stderr"] for x in rows])),
                spread=float(eta.std(ddof=1)), wall_median=float(np.median([x["wall"] for x in rows])),
                bias_removed_mean=float(np.mean([x["bias_removed"] or 0.0 for x in rows])))


def coverage(n, out, points, particles=None):
    doc = dict(defaults=dict(esmc.DEFAULTS, shear=list(esmc.DEFAULTS["shear"])), before=BEFORE, points={},
               particles_override=particles, **_meta())
    print(f"{'point':<7} {'set':<7} {'reference':>9} {'mean eta':>9} {'bias %':>7} {'z':>6} {'coverage':>8} "
          f"{'stderr %':>8} {'spread %':>8} {'wall s':>6}")
    for point in points:
        ref, ref_se, how = _reference_value(point)
        entry = dict(reference=ref, reference_stderr=ref_se, reference_source=how, mixture=POINTS[point])
        for which in ("before", "after"):
            rows = _runs(point, which, n, particles)
            s = _summary(rows, ref, ref_se)
            entry[which] = dict(s, rows=rows)
            print(f"{point:<7} {which:<7} {ref:>9.5f} {s['mean_eta']:>9.5f} {100 * s['bias_rel']:>+7.2f} "
                  f"{s['z']:>+6.2f} {100 * s['coverage']:>7.0f}% {100 * s['stderr_reported_median'] / ref:>8.2f} "
                  f"{100 * s['spread'] / ref:>8.2f} {s['wall_median']:>6.2f}", flush=True)
        doc["points"][point] = entry
        if out:
            _write(doc, out)
    return doc


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("part", choices=("reference", "coverage"))
    ap.add_argument("--point", choices=sorted(POINTS), default="fig5")
    ap.add_argument("--points", default="dilute,fig5,strong")
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--json", default=None)
    ap.add_argument("--particles", type=int, default=None,
                    help="coverage: particles per replica of both sets instead of their defaults (a sharper test)")
    args = ap.parse_args()
    if args.part == "reference":
        reference(args.point, args.json)
    else:
        coverage(args.runs, args.json, [p for p in args.points.split(",") if p], args.particles)


if __name__ == "__main__":
    sys.exit(main())
