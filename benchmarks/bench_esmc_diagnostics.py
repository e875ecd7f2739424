"""What measuring fewer ESMC diagnostics saves: kernel time per step with ``measure=`` subsets.

Prints figures; it is not a timed test.  The dynamics does not depend on
what is measured (tests/esmc/test_esmc_robustness.py checks that bit for bit), so
the difference in time per step is the cost of the measurement alone:

* ``eta``/``pressure``: the Rao-Blackwellised collisional transfer (70),
  computed for every candidate;
* ``zeta``: the Rao-Blackwellised dissipation, every candidate;
* ``c``: the fourth-moment sums, at every accepted collision;
* ``literal``: the literal (70) sums, at every accepted collision.

Each configuration runs the same replica-parallel kernel from the same
state for a fixed number of steps; the configurations are interleaved and
repeated, and the median time is quoted (the machine may be shared).

Usage::

    python benchmarks/bench_esmc_diagnostics.py [--repeats 7] [--particles 20000] [--steps 2000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import granvisc
from esmc import _numba
from esmc.api import plan, replica_configs, run_kernel
from esmc.state import new_state

FIG5 = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8)

CASES = [
    ("all (default)", None),
    ("eta", ("eta",)),
    ("eta, gamma", ("eta", "gamma")),
    ("gamma, c", ("gamma", "c")),
    ("gamma", ("gamma",)),
]


def setup(N, R, shear, measure):
    mix = granvisc.Mixture(**FIG5)
    system, params, shears, layout = plan(mix, particles=N, replicas=R, seed=1, shear=shear, duration=1e4,
                                          burn_in=5.0, h=3e-3, estimator="plateau", thermostat=True, measure=measure)
    cfg = replica_configs(system, params, shears, layout)
    state = new_state(system, R, 1, layout["nbins"])
    run_kernel(system, cfg, state, layout, 200)  # compile, warm up, leave the Maxwellian start
    return system, cfg, state, layout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--particles", type=int, default=20000)
    ap.add_argument("--replicas", type=int, default=2)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    _numba.set_threads(args.threads)
    print(f"ESMC time per step by diagnostics measured, Fig. 5's point (m1/m2=4, x1=1/2, phi=0.2, alpha=0.8), "
          f"nu*dt=3e-3, {args.replicas} x {args.particles} particles, {args.threads} thread(s); "
          f"medians of {args.repeats} interleaved repeats of {args.steps} steps\n")
    for shear, label in ((0.1, "sheared, a*(0)=0.1"), (0.0, "homogeneous, a*=0")):
        runs = {name: setup(args.particles, args.replicas, shear, meas) for name, meas in CASES}
        times = {name: [] for name, _ in CASES}
        for _ in range(args.repeats):
            for name, _ in CASES:
                system, cfg, state, layout = runs[name]
                t0 = time.perf_counter()
                run_kernel(system, cfg, state, layout, args.steps)
                times[name].append((time.perf_counter() - t0) / args.steps)
        base = np.median(times[CASES[0][0]])
        print(f"{label}")
        print(f"  {'measure':<16} {'us/step':>9} {'vs all':>8}")
        for name, _ in CASES:
            t = np.median(times[name])
            print(f"  {name:<16} {t * 1e6:9.1f} {t / base:8.3f}  (saves {100 * (1 - t / base):4.1f} %)")
        print()


if __name__ == "__main__":
    main()
