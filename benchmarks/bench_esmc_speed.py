"""ESMC kernel speed: collision candidates/s per core and accepted collisions/s.

Prints figures; it is not a timed test.  Each configuration runs the
replica-parallel kernel for a fixed number of steps, repeated; the median of
the repeats is quoted (the machine may be shared).

Baseline in the same process: the same kernel with a rebase after every step,
i.e. the streaming and thermostat applied to every particle and the moments
recomputed from all particles at every step -- the O(N)-per-step cost that
the global-map design avoids.  The ratio shows what that design buys at the
paper's time step (nu*dt = 3e-3, a fraction of a percent of the particles
colliding per step).

Usage::

    python benchmarks/bench_esmc_speed.py [--repeats 5] [--seconds 1.0]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import granvisc
from esmc import _numba
from esmc.layout import CF_GREB, IS_NCAND, IS_NCOLL, IS_STEP
from esmc.api import run_kernel, plan
from esmc.state import make_config, new_state

FIG5 = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8)


def setup(N, R, baseline=False, h=3e-3):
    mix = granvisc.Mixture(**FIG5)
    system, params, shears, layout = plan(mix, particles=N, replicas=R, seed=1, shear=0.1, duration=1e4,
                                          burn_in=5.0, h=h, estimator="plateau", thermostat=True)
    cfg = np.stack([make_config(system, float(a), params["h"]) for a in shears])
    if baseline:
        cfg[:, CF_GREB] = -1.0  # |gamma| > -1 always: rebase (O(N)) after every step
    state = new_state(system, R, 1, layout["nbins"])
    run_kernel(system, cfg, state, layout, 20)  # compile / warm up
    return system, cfg, state, layout


def measure(N, R, threads, repeats, seconds, baseline=False):
    _numba.set_threads(threads)
    system, cfg, state, layout = setup(N, R, baseline)
    # steps for ~`seconds` from a short probe
    t0 = time.perf_counter()
    run_kernel(system, cfg, state, layout, 50)
    per_step = max((time.perf_counter() - t0) / 50, 1e-7)
    steps = max(10, int(seconds / per_step))
    rows = []
    for _ in range(repeats):
        c0, a0, s0 = state.ist[:, IS_NCAND].sum(), state.ist[:, IS_NCOLL].sum(), state.ist[:, IS_STEP].sum()
        t0 = time.perf_counter()
        run_kernel(system, cfg, state, layout, steps)
        el = time.perf_counter() - t0
        cand = state.ist[:, IS_NCAND].sum() - c0
        coll = state.ist[:, IS_NCOLL].sum() - a0
        nst = state.ist[:, IS_STEP].sum() - s0
        rows.append((cand / el / min(threads, R), coll / el, cand / nst, el / nst * min(threads, R) * 1e6))
    return np.median(np.array(rows), axis=0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=1.0, help="wall time of one repeat")
    args = ap.parse_args()
    top = _numba.max_threads()
    print("ESMC kernel speed at Fig. 5's point (m1/m2=4, x1=1/2, phi=0.2, alpha=0.8), a*(0)=0.1, nu*dt=3e-3")
    print(f"numba threads available: {top}; medians of {args.repeats} repeats of ~{args.seconds:g} s\n")
    print(f"{'N/replica':>10} {'replicas':>8} {'threads':>7} | {'candidates/s/core':>17} {'accepted/s':>11} "
          f"{'cand/step':>9} {'us/step/core':>12}")
    for N, R in [(5000, 2), (20000, 2), (100000, 2), (5000, 10), (20000, 10), (100000, 10)]:
        for threads in sorted({1, top}):
            if threads > 1 and R < threads:
                continue
            cps, aps, cstep, us = measure(N, R, threads, args.repeats, args.seconds)
            print(f"{N:>10} {R:>8} {threads:>7} | {cps:>17.3g} {aps:>11.3g} {cstep:>9.0f} {us:>12.1f}", flush=True)
    print("\nbaseline: O(N) work per step (streaming, thermostat and moments over all particles every step)")
    print(f"{'N/replica':>10} {'replicas':>8} {'threads':>7} | {'accepted/s':>11} {'baseline':>11} {'speed-up':>8}")
    for N, R in [(20000, 2), (100000, 2)]:
        fast = measure(N, R, 1, args.repeats, args.seconds)
        slow = measure(N, R, 1, max(3, args.repeats // 2), args.seconds, baseline=True)
        print(f"{N:>10} {R:>8} {1:>7} | {fast[1]:>11.3g} {slow[1]:>11.3g} {fast[1] / slow[1]:>8.2f}", flush=True)
    _numba.set_threads(top)


if __name__ == "__main__":
    main()
