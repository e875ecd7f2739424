#!/usr/bin/env python
"""The homogeneous states of the ESMC (a = 0, driven and free cooling) against the theory's at K = 2..5.

    python benchmarks/bench_esmc_homogeneous.py [--replicas 64] [--out book/data/benchmarks/esmc_homogeneous.json]

For a handful of hard-sphere mixtures (one species at strong and weak dissipation, the binary
mixtures of Figs. 5 and 6, a size-asymmetric one) the ESMC simulates the homogeneous state
twice: driven (Gaussian thermostat, xi = zeta: a steady state) and free cooling (no thermostat:
the homogeneous cooling state, whose T_i/T and cumulants are stationary while T decays).  The
Chapman-Enskog reference state of both is the same ((30): the Gaussian thermostat does not
change the scaled distribution), so one theory column serves both.  Recorded per run:
gamma_i = T_i/T and c_i = 2 a_{i,2} (fourth cumulants, (43)) with their standard errors over
the replicas, and zeta*.  The theory: ``granvisc.homogeneous_state(mixture, cumulants=K)``
for K = 2 (a_2 only, the library's default) to 5 (a_2..a_5).

Writes the JSON atomically (runkit.files); the book's Sonine chapter reads it.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import esmc  # noqa: E402
import granvisc as gv  # noqa: E402
from runkit.files import atomic_write_text  # noqa: E402

#: The mixtures (granvisc.Mixture keywords): dilute one species (the cumulant does not depend on
#: phi for one species, only the rate does), the binary mixtures of Figs. 5-6, a size-asymmetric one.
POINTS = (
    dict(mass_ratio=1.0, size_ratio=1.0, x1=0.5, phi=0.0, alpha=0.9),
    dict(mass_ratio=1.0, size_ratio=1.0, x1=0.5, phi=0.0, alpha=0.7),
    dict(mass_ratio=1.0, size_ratio=1.0, x1=0.5, phi=0.0, alpha=0.5),
    dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9),
    dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.7),
    dict(mass_ratio=10.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.7),
    dict(mass_ratio=4.0, size_ratio=2.0, x1=0.5, phi=0.2, alpha=0.8),
)
KS = (2, 3, 4, 5)
SEED = 20_261_216


def _git_revision() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _vec(x):
    return [float(v) for v in np.asarray(x, float).reshape(-1)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--replicas", type=int, default=64, help="replicas of each run (default 64)")
    p.add_argument("--out", type=Path, default=ROOT / "book" / "data" / "benchmarks" / "esmc_homogeneous.json")
    args = p.parse_args(argv)
    rows = []
    for k, kw in enumerate(POINTS):
        mix = gv.Mixture(**kw)
        row = {"point": kw, "theory": {}}
        for K in KS:
            h = gv.homogeneous_state(mix, cumulants=K if K > 2 else True, on_failure="nan")
            row["theory"][str(K)] = dict(gamma=_vec(h.gamma), c=_vec(h.c), zeta=float(h.zeta))
        for name, thermostat in (("driven", True), ("free", False)):
            t = time.perf_counter()
            r = esmc.simulate(mix, particles=10000, replicas=args.replicas, duration=40.0, shear=0.0,
                              thermostat=thermostat, seed=SEED + 10 * k + thermostat, theory=False)
            row[name] = dict(gamma=_vec(r.gamma), gamma_stderr=_vec(r.gamma_stderr), c=_vec(r.c),
                             c_stderr=_vec(r.c_stderr), zeta=float(r.zeta), zeta_stderr=float(r.zeta_stderr),
                             seed=SEED + 10 * k + thermostat, wall_seconds=time.perf_counter() - t)
            th = row["theory"]["5"]
            print(f"{kw} {name}: gamma_1 {r.gamma[0]:.5f} +- {r.gamma_stderr[0]:.5f} (K=5 {th['gamma'][0]:.5f}), "
                  f"c {np.round(r.c, 4).tolist()} +- {np.round(r.c_stderr, 4).tolist()} "
                  f"(K=2 {np.round(row['theory']['2']['c'], 4).tolist()}, K=5 {np.round(th['c'], 4).tolist()})",
                  flush=True)
        rows.append(row)
    doc = {"script": "benchmarks/bench_esmc_homogeneous.py", "git_revision": _git_revision(),
           "granvisc_version": gv.__version__, "python": platform.python_version(), "cpu_count": os.cpu_count(),
           "settings": dict(particles=10000, replicas=args.replicas, duration=40.0, burn_in="auto", shear=0.0),
           "rows": rows}
    atomic_write_text(args.out, json.dumps(doc, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
