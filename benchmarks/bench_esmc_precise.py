"""The +-0.2 % target at Fig. 5's point: a precise reference and long default-protocol runs (prints figures).

Usage::

    python benchmarks/bench_esmc_precise.py reference 33 32 book/data/benchmarks/esmc_reference_fig5_precise.json
    python benchmarks/bench_esmc_precise.py runs 1600 10 book/data/benchmarks/esmc_precise_runs.json

``reference``: a long reference at Fig. 5's point with a protocol other than the default's
(20 000 particles per replica instead of 10 000, three initial rates 0.05, 0.1, 0.2 instead of
two), in chunks of 3 x ``per`` replicas; the replicas of all chunks are fitted together.
``runs``: independent runs of the default protocol (10 000 particles x R replicas x 40, rates
0.1 and 0.2 extrapolated) with R large enough for +-0.2 %.  Both write JSON.
"""

from __future__ import annotations

import json
import os
import sys
import time
import warnings

import numpy as np

import esmc
import granvisc
from esmc.estimate import eta_estimate
from granvisc.defaults import FIG5_MIXTURE
from runkit.files import atomic_write_text
mix = granvisc.Mixture(**FIG5_MIXTURE)
warnings.simplefilter("ignore")
part = sys.argv[1]
if part == "reference":
    chunks = int(sys.argv[2]); per = int(sys.argv[3])  # replicas per rate per chunk
    vals, a2s, gs = [], [], []
    t0 = time.perf_counter()
    for c in range(chunks):
        r = esmc.simulate(mix, particles=20000, replicas=3 * per, shear=(0.05, 0.1, 0.2), duration=40.0,
                          seed=7_000_000 + c, theory=False, estimator="extrapolate")
        vals.append(r.replica_values["eta"]); a2s.append(r.replica_values["a_star2"])
        gs.append(np.asarray(r.replica_values["shear"]) if "shear" in r.replica_values else np.tile([0.05, 0.1, 0.2], per))
        print("chunk", c, r.eta, r.eta_stderr, time.perf_counter() - t0, flush=True)
    v, a2, g = np.concatenate(vals), np.concatenate(a2s), np.concatenate(gs)
    e = eta_estimate(v, a2, g, "extrapolate")
    groups = [dict(a0=float(x), n=int((g == x).sum()), a_star2=float(a2[g == x].mean()), eta=float(v[g == x].mean()),
                   stderr=float(v[g == x].std(ddof=1) / np.sqrt((g == x).sum()))) for x in np.unique(g)]
    # chi^2 of the straight line eta0 + k a*^2 through the three groups
    x = np.array([q["a_star2"] for q in groups]); y = np.array([q["eta"] for q in groups]); w = 1 / np.array([q["stderr"] for q in groups]) ** 2
    A = np.stack([np.ones_like(x), x], 1); cov = np.linalg.inv(A.T @ (w[:, None] * A)); coef = cov @ (A.T @ (w * y))
    chi2 = float(np.sum(w * (y - A @ coef) ** 2))
    doc = dict(point="fig5", mixture=FIG5_MIXTURE, run=dict(particles=20000, replicas=int(v.size), shear=[0.05, 0.1, 0.2], duration=40.0,
               seed=7_000_000, chunks=chunks), eta=e["eta"], eta_stderr=e["stderr"], eta_ci95=e["ci"], eta_dof=e["dof"],
               slope=e["slope"], slope_stderr=e["slope_stderr"], chi2=chi2, chi2_dof=1, groups=groups,
               wall_seconds=time.perf_counter() - t0, cpu_count=os.cpu_count(), load_average_1min=os.getloadavg()[0],
               script="benchmarks/bench_esmc_precise.py reference")
    print(json.dumps(doc, indent=1))
    atomic_write_text(sys.argv[4], json.dumps(doc, indent=1))
else:
    R = int(sys.argv[2]); n = int(sys.argv[3])
    rows = []
    for i in range(n):
        t = time.perf_counter()
        r = esmc.simulate(mix, particles=10000, replicas=R, duration=40.0, seed=8_000_000 + i, theory=False)
        rows.append(dict(seed=8_000_000 + i, eta=r.eta, stderr=r.eta_stderr, lo=r.eta_ci95[0], hi=r.eta_ci95[1],
                         bias_removed=r.eta_bias, wall=time.perf_counter() - t))
        print(rows[-1], flush=True)
        # after every run: a stopped benchmark keeps what it finished
        atomic_write_text(sys.argv[4], json.dumps(dict(replicas=R, particles=10000, duration=40.0, rows=rows,
                                                       load_average_1min=os.getloadavg()[0]), indent=1))
