"""The eta* estimator at Fig. 5's point: its bias against long runs, and total error vs wall time.

Prints figures (not a timed test).  Three parts:

``reference``
    Long runs at several initial shear rates a*(0); the per-rate plateau
    values eta*(a*) are fitted to eta0 + k a*^2 (weighted least squares).
    eta0 is the a* -> 0 reference; k a*^2 is the bias of the plateau
    estimator at a*.
``systematics``
    The other systematic errors at the default a*(0): time step nu*dt and
    particles per replica.
``curve``
    Runs over particles x replicas x run length with the default estimator
    (esmc.defaults: two shear rates, extrapolated), each with several seeds:
    wall time, the reported standard error, and the total error against the
    exact value (``--system dilute``) or a long-run reference
    (``--reference``, e.g. book/data/benchmarks/esmc_reference_fig5_a09.json
    from bench_esmc_coverage.py): mean error (bias), RMS error (bias + noise),
    the 95 % total error 1.96 x RMS, and the coverage of ``eta_ci95``.

Usage::

    python benchmarks/bench_esmc_estimator.py reference [--system fig5|dilute] [--scale 1] [--json ref.json]
    python benchmarks/bench_esmc_estimator.py systematics
    python benchmarks/bench_esmc_estimator.py curve [--system fig5] --reference ref.json [--json curve.json]
    python benchmarks/bench_esmc_estimator.py curve --system dilute [--json curve.json]   # against the exact value
    python benchmarks/bench_esmc_estimator.py curve --reference ref.json --grid 20000:8:100 --seeds 40

``--scale`` multiplies every run length (0.25 for a quick look).
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

import granvisc
import esmc
from esmc.estimate import fit_a2
from granvisc.defaults import FIG5_MIXTURE
from runkit.files import atomic_write_text

#: Exact dilute elastic eta* (Chapman & Cowling: 5/8 x 1.016034).
ETA_DILUTE = 5.0 / 8.0 * 1.016034
SYSTEMS = {
    "fig5": dict(FIG5_MIXTURE),
    "dilute": dict(masses=[1.0], phi=0.0, alpha=1.0),  # exact eta* = 1.016 x 5/8
}
SYSTEM = "fig5"


def mixture():
    return granvisc.Mixture(**SYSTEMS[SYSTEM])


def run(**kw):
    kw.setdefault("theory", False)
    t0 = time.perf_counter()
    r = esmc.simulate(mixture(), **kw)
    return r, time.perf_counter() - t0


def reference(scale, out):
    print(f"reference runs: plateau eta*(a*), system {SYSTEM}: {SYSTEMS[SYSTEM]}")
    print(f"{'a*(0)':>6} {'<a*>':>7} {'eta*':>9} {'stderr':>8} {'collisions':>11} {'wall s':>7}")
    plan = [(0.3, 8, 60), (0.2, 8, 100), (0.1, 16, 200), (0.05, 16, 400), (0.025, 16, 800)]
    rows = []
    for a0, R, dur in plan:
        r, wall = run(particles=20000, replicas=R, seed=100 + int(1000 * a0), shear=a0, duration=dur * scale)
        rows.append(dict(a0=a0, a=r.a_star, a2=float(np.mean(r.replica_values["a_star2"])), eta=r.eta,
                         se=r.eta_stderr, eta_r=r.replica_values["eta"].tolist(),
                         a2_r=r.replica_values["a_star2"].tolist(), collisions=r.collisions, wall=wall))
        print(f"{a0:>6g} {r.a_star:>7.4f} {r.eta:>9.5f} {r.eta_stderr:>8.5f} {r.collisions:>11.3g} {wall:>7.1f}",
              flush=True)
    eta = np.concatenate([np.array(x["eta_r"]) for x in rows])
    a2 = np.concatenate([np.array(x["a2_r"]) for x in rows])
    groups = np.concatenate([np.full(len(x["eta_r"]), i) for i, x in enumerate(rows)])
    eta0, se0, k, sek = fit_a2(a2, eta, groups)
    chi2 = sum(((x["eta"] - eta0 - k * x["a2"]) / x["se"]) ** 2 for x in rows)
    print(f"\nfit eta*(a*) = eta0 + k a*^2: eta0 = {eta0:.5f} +- {se0:.5f}, k = {k:.3g} +- {sek:.2g} "
          f"(chi2 = {chi2:.2f} for {len(rows) - 2} dof)")
    print("bias of the plateau estimator, k a*^2 / eta0:")
    for x in rows:
        print(f"  a* = {x['a']:.4f}: {100 * k * x['a2'] / eta0:+.2f} % +- {100 * sek * x['a2'] / eta0:.2f} %")
    res = dict(rows=rows, eta0=eta0, eta0_stderr=se0, k=k, k_stderr=sek, chi2=chi2)
    if out:
        with open(out, "w") as fh:
            json.dump(res, fh, indent=1)
    return res


def systematics(scale):
    print("systematic errors at a*(0) = default, Fig. 5's point (same total particles x time)")
    print(f"{'nu*dt':>7} {'N':>7} {'R':>4} {'eta*':>9} {'stderr':>8} {'wall s':>7}")
    base = dict(shear=esmc.DEFAULTS["shear"], duration=150 * scale)
    for h, N, R in [(3e-3, 10000, 16), (1e-3, 10000, 16), (1e-2, 10000, 16), (3e-3, 1000, 160)]:
        r, wall = run(particles=N, replicas=R, seed=7, h=h, **base)
        print(f"{h:>7g} {N:>7} {R:>4} {r.eta:>9.5f} {r.eta_stderr:>8.5f} {wall:>7.1f}", flush=True)


GRID = [(2000, 8, 30), (5000, 8, 40), (10000, 8, 80), (20000, 8, 100), (20000, 16, 100)]


def curve(ref_path, seeds, out=None, grid=None):
    if ref_path:
        with open(ref_path) as fh:
            ref = json.load(fh)
        eta0 = ref.get("eta", ref.get("eta0"))
        eta0_se = ref.get("eta_stderr", ref.get("eta0_stderr"))
        source = os.path.basename(ref_path)
    elif SYSTEM == "dilute":
        eta0, eta0_se, source = ETA_DILUTE, 0.0, "exact: 5/8 x 1.016034"
    else:
        raise SystemExit("curve needs --reference for this system")
    table = []
    print(f"total error of eta* (default estimator {esmc.DEFAULTS['estimator']}, shear {esmc.DEFAULTS['shear']}) "
          f"vs wall time, {SYSTEM}; reference {eta0:.5f} +- {eta0_se:.5f} ({source})")
    print(f"{'N':>6} {'R':>3} {'dur':>5} | {'wall s':>7} {'stderr %':>8} {'bias %':>7} {'RMS %':>6} "
          f"{'95% tot %':>9} {'CI cover':>8}")
    for N, R, dur in grid or GRID:
        walls, errs, ses, inside = [], [], [], []
        for sd in range(1, seeds + 1):
            r, wall = run(particles=N, replicas=R, seed=sd, duration=dur)
            walls.append(wall)
            errs.append(r.eta - eta0)
            ses.append(r.eta_stderr)
            inside.append(r.eta_ci95[0] <= eta0 <= r.eta_ci95[1])
        se = float(np.median(ses))
        rms = float(np.sqrt(np.mean(np.square(errs))))
        row = dict(particles=N, replicas=R, duration=dur, seeds=seeds, wall_s_median=float(np.median(walls)),
                   stderr_rel=se / eta0, bias_rel=float(np.mean(errs)) / eta0,
                   bias_stderr_rel=float(np.std(errs, ddof=1) / np.sqrt(len(errs))) / eta0,
                   rms_error_rel=rms / eta0, total95_rel=1.96 * rms / eta0, ci_coverage=float(np.mean(inside)))
        table.append(row)
        print(f"{N:>6} {R:>3} {dur:>5} | {row['wall_s_median']:>7.2f} {100 * row['stderr_rel']:>8.2f} "
              f"{100 * row['bias_rel']:>+7.2f} {100 * row['rms_error_rel']:>6.2f} {100 * row['total95_rel']:>9.2f} "
              f"{row['ci_coverage']:>8.2f}", flush=True)
    if out:
        import datetime
        import subprocess

        try:
            commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                    cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
        except OSError:
            commit = ""
        doc = dict(system=SYSTEMS[SYSTEM], system_label=f"{SYSTEM}: {SYSTEMS[SYSTEM]}", eta0=eta0,
                   eta0_stderr=eta0_se, reference=source, estimator=esmc.DEFAULTS["estimator"],
                   shear=list(esmc.DEFAULTS["shear"]), cpu_count=os.cpu_count(),
                   load_average_1min=os.getloadavg()[0], date=datetime.date.today().isoformat(), commit=commit,
                   script="benchmarks/bench_esmc_estimator.py curve", rows=table)
        atomic_write_text(out, json.dumps(doc, indent=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("part", choices=("reference", "systematics", "curve"))
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--json", default=None, help="reference: write the fit here; curve: write the table here")
    ap.add_argument("--reference", default=None, help="curve: the JSON written by the reference part")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--system", choices=sorted(SYSTEMS), default="fig5")
    ap.add_argument("--grid", default=None,
                    help="curve: the runs as N:R:duration,... (default: the GRID of this script)")
    args = ap.parse_args()
    global SYSTEM
    SYSTEM = args.system
    if args.part == "reference":
        reference(args.scale, args.json)
    elif args.part == "systematics":
        systematics(args.scale)
    else:
        if not args.reference and SYSTEM != "dilute":
            ap.error("curve needs --reference (a long-run reference JSON) unless --system dilute")
        grid = None
        if args.grid:
            grid = [tuple(int(float(v)) for v in item.split(":")) for item in args.grid.split(",")]
        curve(args.reference, args.seeds, args.json, grid)


if __name__ == "__main__":
    main()
