"""Where the first-Sonine theory has a physical solution: a map over the parameter space.

Writes ``book/data/stability_map.npz`` (atomically) with, for each panel, the two axes, the
status codes (granvisc.status bits) and max_i |c_i| of the driven-case calculation:

* ``one``: one species, alpha x phi;
* ``mass``: binary, alpha x m1/m2 (sigma1/sigma2 = 1, x1 = 1/2, phi = 0.2);
* ``tracer``: binary, m1/m2 x x1 (alpha = 0.5, sigma1/sigma2 = 1, phi = 0.2);
* ``size``: binary, alpha x sigma1/sigma2 (m1/m2 = 4, x1 = 1/2, phi = 0.3).

Run:  python scripts/stability_map.py [--points 241]   (about a minute on two cores)
"""

import argparse
import io
from pathlib import Path

import numpy as np

import granvisc as gv
from runkit.files import atomic_write

OUT = Path(__file__).resolve().parents[1] / "book" / "data" / "stability_map.npz"


def panel(mix, xs, ys):
    r = gv.shear_viscosity(mix, "driven", on_failure="nan")
    absc = np.abs(r.c)
    cmax = np.where(np.all(np.isfinite(absc), axis=-1), np.max(np.where(np.isfinite(absc), absc, 0), axis=-1), np.nan)
    return {"x": xs, "y": ys, "status": r.status.astype(np.int64), "cmax": cmax}


def build(n):
    alpha = np.linspace(0.05, 1.0, n)
    out = {}
    phi = np.linspace(0.0, 0.5, n)
    out["one"] = panel(gv.Mixture(masses=[1.0], phi=phi[:, None], alpha=alpha[None, :]), alpha, phi)
    mr = np.logspace(-3, 3, n)
    out["mass"] = panel(gv.Mixture(mass_ratio=mr[:, None], size_ratio=1.0, x1=0.5, phi=0.2, alpha=alpha[None, :]), alpha, mr)
    x1 = np.concatenate([np.logspace(-8, -1, n // 2), np.linspace(0.1, 1.0, n - n // 2)])
    out["tracer"] = panel(gv.Mixture(mass_ratio=mr[None, :], size_ratio=1.0, x1=x1[:, None], phi=0.2, alpha=0.5), mr, x1)
    sr = np.logspace(-1, 1, n)
    out["size"] = panel(gv.Mixture(mass_ratio=4.0, size_ratio=sr[:, None], x1=0.5, phi=0.3, alpha=alpha[None, :]), alpha, sr)
    return out


def save(maps, path=OUT):
    flat = {f"{name}_{key}": v for name, d in maps.items() for key, v in d.items()}
    flat["bits"] = np.array([gv.status.NO_ROOT, gv.status.SINGULAR, gv.status.NEGATIVE_ETA_K, gv.status.NOT_FINITE,
                             gv.status.LARGE_CUMULANT, gv.status.NO_CONVERGENCE, gv.status.NEGATIVE_ETA])
    flat["granvisc_version"] = np.array(gv.__version__)
    buf = io.BytesIO()  # a file object: np.savez would append ".npz" to a name
    np.savez_compressed(buf, **flat)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, buf.getvalue())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=241, help="grid points per axis")
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args()
    maps = build(a.points)
    save(maps, Path(a.out))
    for name, d in maps.items():
        st = d["status"]
        fatal = gv.status.fatal(st)
        large = (st & gv.status.LARGE_CUMULANT) != 0
        neg = (st & (gv.status.NEGATIVE_ETA_K | gv.status.NEGATIVE_ETA)) != 0
        noroot = (st & (gv.status.NO_ROOT | gv.status.NO_CONVERGENCE)) != 0
        print(f"{name:7s}: {st.size} points; physical {100 * np.mean(~fatal):6.2f} %, |c| > 0.5 {100 * np.mean(large & ~fatal):6.2f} %, "
              f"eta_k or eta <= 0 {100 * np.mean(neg):6.2f} %, no homogeneous root {100 * np.mean(noroot):6.2f} %")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
