"""Gather rows of ``bench_esmc_estimator.py curve`` into one error-against-time table (prints it).

Usage::

    python benchmarks/combine_esmc_curve.py REFERENCE.json OUT.json CURVE1.json CURVE2.json ...

Each row's mean and RMS error are re-expressed against REFERENCE (from the stored mean
error and RMS: spread^2 = RMS^2 - bias^2), and its wall time is the idle time on 2 cores:
measured (``IDLE_MEASURED``) or the row's particle-time over the idle throughput of its
replica size (``IDLE``, measured in one process).
"""
import datetime
import json
import os
import subprocess
import sys

import numpy as np

from runkit.files import atomic_write_text

ref_path = sys.argv[1]  # the reference the rows are measured against (recomputed from the stored mean)
ref = json.load(open(ref_path)); eta_ref = ref["eta"]; se_ref = ref["eta_stderr"]
files = sys.argv[3:]
# idle throughput, particle-time per second on 2 cores, measured in one process (speed3: duration 40)
IDLE = {2500: 25.6e6 / 7.38, 5000: 25.6e6 / 6.09, 10000: 25.6e6 / 5.35, 20000: 25.6e6 / 5.72}
IDLE_MEASURED = {(20000, 8, 100): 4.51, (10000, 64, 40): 5.35, (2500, 256, 40): 7.38, (10000, 80, 40): 8.42}
rows = []
for f in files:
    if not os.path.exists(f):
        continue
    d = json.load(open(f)); eta0 = d["eta0"]
    for r in d["rows"]:
        mean = eta0 * (1 + r["bias_rel"])
        spread2 = max((r["rms_error_rel"] * eta0) ** 2 - (r["bias_rel"] * eta0) ** 2, 0.0)
        bias = mean - eta_ref
        rms = np.sqrt(spread2 + bias ** 2)
        key = (r["particles"], r["replicas"], int(r["duration"]))
        work = r["particles"] * r["replicas"] * r["duration"]
        idle = IDLE_MEASURED.get(key, work / IDLE[r["particles"]])
        rows.append(dict(r, particle_time=work, wall_s_loaded=r["wall_s_median"], wall_s_median=idle,
                         wall_s_idle_measured=key in IDLE_MEASURED, bias_rel=bias / eta_ref,
                         rms_error_rel=rms / eta_ref, total95_rel=1.96 * rms / eta_ref, spread_rel=np.sqrt(spread2) / eta_ref,
                         bias_stderr_rel=np.hypot(np.sqrt(spread2) / np.sqrt(r["seeds"]), se_ref) / eta_ref,
                         source=os.path.basename(f)))
rows.sort(key=lambda r: r["wall_s_median"])
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
doc = dict(system=ref["mixture"], system_label="Fig. 5's point (m1/m2 = 4, x1 = 1/2, phi = 0.2, alpha = 0.9)",
           eta0=eta_ref, eta0_stderr=se_ref, reference=os.path.basename(ref_path), estimator="auto", shear=[0.1, 0.2],
           cpu_count=os.cpu_count(), date=datetime.date.today().isoformat(), commit=commit,
           wall_note=("wall_s_median: seconds on 2 idle cores, measured in one process for the rows marked "
                      "wall_s_idle_measured, else particle_time / the idle throughput of that replica size "
                      "(measured: 2500: 3.5e6, 5000: 4.2e6, 10000: 4.8e6, 20000: 4.5e6 particle-time/s); "
                      "wall_s_loaded: the median while the runs were made (2 cores shared)"),
           ci_coverage_note=("ci_coverage counts the intervals that contain the reference the rows were run against "
                             "(esmc_reference_fig5_a09.json, 1.5044 +- 0.0042); bias, spread, RMS and total95 are "
                             "against the reference named above (from the stored mean and RMS)"),
           script="benchmarks/bench_esmc_estimator.py curve --grid N:R:T --seeds 40 (rows); benchmarks/combine_esmc_curve.py", rows=rows)
atomic_write_text(sys.argv[2], json.dumps(doc, indent=1))
for r in rows:
    print(f"{r['particles']:>6} x {r['replicas']:>3} x {r['duration']:>4g}: idle {r['wall_s_median']:6.2f} s  "
          f"95% total {100*r['total95_rel']:.2f} %  spread {100*r['spread_rel']:.2f} %  bias {100*r['bias_rel']:+.2f} %  cover {r['ci_coverage']:.2f}")
