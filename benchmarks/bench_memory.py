"""The memory estimate of granvisc.cost against the measured peak of one shear_viscosity call.

Prints figures, and exits 1 if an estimate is not within a factor 2 of the measured peak.
For each species count, one fresh subprocess builds a mixture of that many species (random
masses and diameters, phi = 0.2, alpha = 0.9), runs the same engine once on 70 species
(so that loading or compiling it is not counted), then calls
``granvisc.shear_viscosity`` once and measures:

* ``traced``: tracemalloc's peak during the call (numpy's and Numba's allocations:
  both go through Python's allocator), the figure compared with the estimate;
* ``rss``: the growth of the resident set during the call (``VmHWM`` of /proc, reset
  through ``/proc/self/clear_refs`` before the call, less ``VmRSS`` then): a cross-check
  that counts pages, so it reads ~0 for small calls.

The first-Sonine kernel costs ~s^3 per point (1000 species: minutes); ``--time-limit``
stops a call that runs longer and reports the ``rss`` peak reached so far (the kernel
allocates its work arrays when it starts), marked as such; ``traced`` is then unknown
and ``rss`` is compared instead.

Usage::

    python benchmarks/bench_memory.py [--species 10 100 1000] [--sonine 1] [--time-limit 600]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

CHILD = r"""
import json, os, sys, time, tracemalloc
import numpy as np
import granvisc as gv
s, sonine, where = int(sys.argv[1]), (sys.argv[2] if sys.argv[2] == "auto" else int(sys.argv[2])), sys.argv[3]
rng = np.random.default_rng(0)
def mix(n):
    return gv.Mixture(masses=rng.uniform(0.5, 2, n), diameters=rng.uniform(0.8, 1.2, n), phi=0.2, alpha=0.9)
gv.shear_viscosity(mix(70), sonine=sonine)
m = mix(s)
def kb(field):
    for line in open("/proc/self/status"):
        if line.startswith(field):
            return int(line.split()[1])
try:
    with open("/proc/self/clear_refs", "w") as fh:
        fh.write("5")  # reset VmHWM to VmRSS
except OSError:
    pass
open(where + ".before", "w").write(json.dumps({"rss_before_kb": kb("VmRSS:")}))
tracemalloc.start()
t0 = time.perf_counter()
gv.shear_viscosity(m, sonine=sonine)
dt = time.perf_counter() - t0
peak = tracemalloc.get_traced_memory()[1]
tracemalloc.stop()
open(where, "w").write(json.dumps({"traced": peak, "seconds": dt, "hwm_kb": kb("VmHWM:")}))
"""


def _hwm_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        return None


def measure(s: int, sonine, time_limit: float) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-memory-") as tmp:
        where = os.path.join(tmp, "result.json")
        p = subprocess.Popen([sys.executable, "-c", CHILD, str(s), str(sonine), where])
        while p.poll() is None and not os.path.exists(where + ".before"):  # loading, warm-up, the mixture
            time.sleep(0.05)
        before = json.loads(open(where + ".before").read())["rss_before_kb"] if os.path.exists(where + ".before") else 0
        t0, hwm = time.perf_counter(), 0
        while p.poll() is None and time.perf_counter() - t0 < time_limit:
            hwm = max(hwm, _hwm_kb(p.pid) or 0)
            time.sleep(0.05)
        finished = p.poll() is not None
        if not finished:
            hwm = max(hwm, _hwm_kb(p.pid) or 0)
            p.kill()
        p.wait()
        res = {"species": s, "finished": finished and os.path.exists(where),
               "rss_bytes": max(0, hwm - before) * 1024, "traced": None, "seconds": time.perf_counter() - t0}
        if res["finished"]:
            last = json.loads(open(where).read())
            res.update(traced=last["traced"], seconds=last["seconds"],
                       rss_bytes=max(res["rss_bytes"], (last["hwm_kb"] - before) * 1024))
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--species", type=int, nargs="+", default=[10, 100, 1000])
    ap.add_argument("--sonine", default="1", help="Sonine order (1..6 or auto)")
    ap.add_argument("--time-limit", type=float, default=600.0, help="seconds one call may run (default 600)")
    a = ap.parse_args(argv)
    from granvisc import cost

    sonine = a.sonine if a.sonine == "auto" else int(a.sonine)
    print(f"{'species':>8} {'estimate MiB':>13} {'traced MiB':>11} {'rss MiB':>9} {'ratio':>6} {'seconds':>8}")
    ok = True
    for s in a.species:
        r = measure(s, sonine, a.time_limit)
        est = cost.viscosity_bytes(s, 1, sonine=sonine)
        basis = r["traced"] if r["traced"] is not None else r["rss_bytes"]
        ratio = est / basis if basis else float("inf")
        within = 0.5 <= ratio <= 2.0
        ok &= within
        traced = "-" if r["traced"] is None else f"{r['traced'] / 2**20:.3f}"
        note = "" if r["finished"] else f"  (stopped at {a.time_limit:g} s: rss peak so far, compared)"
        print(f"{s:>8} {est / 2**20:>13.3f} {traced:>11} {r['rss_bytes'] / 2**20:>9.2f} {ratio:>6.2f} "
              f"{r['seconds']:>8.2f}{'' if within else '  NOT within 2x'}{note}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
