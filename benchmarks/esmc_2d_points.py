"""ESMC of hard-disk mixtures (d = 2) at a few inelastic binary points, for the comparison with the d = 2 theory.

Usage::

    python benchmarks/esmc_2d_points.py [OUT.json] [--replicas R] [--points 0,2]

For each point (:data:`POINTS`: area fractions 0.1-0.2, mass ratios 2-4, alpha 0.8-0.9) two runs:

``sheared``
    The default protocol of ``esmc.simulate`` (10 000 particles per replica, initial rates
    a*(0) = 0.1 and 0.2, eta* extrapolated to a* -> 0, 40 collision times, burn-in "auto"),
    with ``R`` replicas (default :data:`REPLICAS`): eta* and its parts, with the standard errors
    over replicas and the 95 % interval.  gamma_i, c_i, zeta* and p* of this run are those of
    the sheared state (O(a*^2) away from the homogeneous ones) and are recorded for reference.
``homogeneous``
    The driven homogeneous state (a = 0, Gaussian thermostat xi = zeta): gamma_i = T_i/T, the
    fourth cumulants c_i = 2(<V^4>_i/[8(T_i/m_i)^2] - 1) (twice a_2, the 2-d normalisation of
    (43)), zeta* and p*, what the theory's homogeneous state gives.

The time step is fixed (h = nu dt = 3e-3), so nothing here depends on the theory (esmc uses the
theory's T_i/T only to check the time step).  Reduced units of the contract: nu = sqrt(pi) n
sigma_12 v0, eta* = nu eta/(nT), zeta* = zeta/nu, p* = p/(nT); phi is the area fraction, chi_ij
Jenkins-Mancini (granvisc.contact, recorded per point).  Each run stays under about 60 s on two
cores.  The JSON (default ``benchmarks/esmc_2d_points.json``) is written through
runkit.files after every point, so a stopped run keeps what it finished.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
import warnings

import numpy as np

import esmc
import granvisc
from runkit.files import atomic_write_text

#: The points: binary disk mixtures (keyword arguments of granvisc.Mixture, dimension=2 added).
POINTS = [
    dict(mass_ratio=2.0, size_ratio=1.0, x1=0.5, phi=0.1, alpha=0.9),
    dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9),
    dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.8),
    dict(mass_ratio=2.0, size_ratio=1.5, x1=0.3, phi=0.15, alpha=0.8),
]
#: Replicas of the sheared run of each point (half at each initial rate).
REPLICAS = 200
#: The homogeneous run: particles x replicas x duration (collision times), burn-in ("auto": 5 velocity
#: relaxation times of the slowest species, 10-11 collision times here).
HOMOGENEOUS = dict(particles=10000, replicas=64, duration=40.0, burn_in="auto")
#: Seeds: point k uses SEED + k (sheared) and SEED + 100 + k (homogeneous).
SEED = 20_261_215
#: The time step nu dt of every run (esmc's default, given explicitly).
H = 3e-3


def _git_revision() -> str:
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _vec(x):
    return None if x is None else [float(v) for v in np.ravel(x)]


def _num(x):
    return None if x is None else float(x)


def run_point(k: int, kw: dict, replicas: int) -> dict:
    """The sheared and homogeneous runs of point ``k``; a JSON-ready dict."""
    mix = granvisc.Mixture(dimension=2, **kw)
    out = {"point": kw, "dimension": 2, "chi": np.asarray(mix.chi).reshape(2, 2).tolist(),
           "number_density": float(mix.number_density)}
    t = time.perf_counter()
    r = esmc.simulate(mix, particles=10000, replicas=replicas, duration=40.0, h=H, seed=SEED + k, theory=False,
                      progress=False)
    out["sheared"] = dict(
        settings=dict(particles=10000, replicas=replicas, shear=list(r.params["shear"]), duration=r.params["duration"],
                      burn_in=r.params["burn_in"], h=H, seed=SEED + k, estimator=r.estimator),
        eta=r.eta, eta_stderr=r.eta_stderr, eta_ci95=_vec(r.eta_ci95), eta_dof=_num(r.eta_dof),
        eta_kinetic=r.eta_kinetic, eta_kinetic_stderr=r.eta_kinetic_stderr,
        eta_collisional=r.eta_collisional, eta_collisional_stderr=r.eta_collisional_stderr,
        eta_bias_removed=_num(r.eta_bias), eta_slope=_num(r.eta_slope), eta_slope_stderr=_num(r.eta_slope_stderr),
        a_star=r.a_star, gamma=_vec(r.gamma), gamma_stderr=_vec(r.gamma_stderr), c=_vec(r.c), c_stderr=_vec(r.c_stderr),
        zeta=r.zeta, zeta_stderr=r.zeta_stderr, pressure=r.pressure, pressure_stderr=r.pressure_stderr,
        collisions_per_particle=r.collisions_per_particle, collision_fraction=r.collision_fraction,
        relaxation_time=r.relaxation_time, wall_seconds=time.perf_counter() - t,
    )
    t = time.perf_counter()
    h = esmc.simulate(mix, shear=0.0, h=H, seed=SEED + 100 + k, theory=False, progress=False, **HOMOGENEOUS)
    out["homogeneous"] = dict(
        settings=dict(HOMOGENEOUS, burn_in=h.params["burn_in"], shear=0.0, h=H, seed=SEED + 100 + k),
        gamma=_vec(h.gamma), gamma_stderr=_vec(h.gamma_stderr), c=_vec(h.c), c_stderr=_vec(h.c_stderr),
        zeta=h.zeta, zeta_stderr=h.zeta_stderr, pressure=h.pressure, pressure_stderr=h.pressure_stderr,
        collisions_per_particle=h.collisions_per_particle, wall_seconds=time.perf_counter() - t,
    )
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out", nargs="?", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                          "esmc_2d_points.json"))
    p.add_argument("--replicas", type=int, default=REPLICAS, help=f"replicas of each sheared run (default {REPLICAS})")
    p.add_argument("--points", default=None, help="comma-separated point indices (default: all)")
    args = p.parse_args(argv)
    which = range(len(POINTS)) if args.points is None else [int(v) for v in args.points.split(",")]
    doc = {
        "what": "ESMC of binary hard-disk mixtures (d = 2), reduced units nu = sqrt(pi) n sigma_12 v0",
        "script": "benchmarks/esmc_2d_points.py", "git_revision": _git_revision(),
        "granvisc_version": granvisc.__version__, "python": platform.python_version(), "cpu_count": os.cpu_count(),
        "notes": ("sheared: eta* extrapolated to a* -> 0 (two initial rates); its gamma, c, zeta, pressure are "
                  "those of the sheared state. homogeneous: a = 0, Gaussian thermostat; compare gamma, c "
                  "(= 2 a_2, <V^4> = 8 (T_i/m_i)^2 (1 + c_i/2)), zeta with the theory's homogeneous state. "
                  "All error bars: one standard error over independent replicas."),
        "points": [],
    }
    warnings.simplefilter("ignore")
    for k in which:
        row = run_point(k, POINTS[k], args.replicas)
        doc["points"].append(row)
        doc["load_average_1min"] = os.getloadavg()[0]
        sh, ho = row["sheared"], row["homogeneous"]
        print(f"point {k} {POINTS[k]}: eta* = {sh['eta']:.4f} +- {sh['eta_stderr']:.4f} ({sh['wall_seconds']:.0f} s); "
              f"homogeneous gamma = {ho['gamma']}, c = {ho['c']}, zeta* = {ho['zeta']:.4f} +- {ho['zeta_stderr']:.1e} "
              f"({ho['wall_seconds']:.0f} s)", flush=True)
        atomic_write_text(args.out, json.dumps(doc, indent=1, sort_keys=False) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
