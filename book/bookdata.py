"""Data for the book: the ESMC results under ``book/data/`` and the figure specifications.

The book never runs simulations. ``scripts/esmc_sweeps.py`` runs the sweeps listed in
:data:`FIGURES` and writes one CSV file per figure to ``data/`` (format in
``data/README.md``); the chapters read them with :func:`load_esmc`.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

#: Where the ESMC files are read from: ``book/data``, or the folder named by the
#: environment variable ``GRANVISC_BOOK_DATA`` (to try the figures on other data).
DATA_DIR = Path(os.environ.get("GRANVISC_BOOK_DATA") or Path(__file__).resolve().parent / "data")

#: The paper's figures (Garzo & Montanero, PRE 67, 021204 (2003), Figs. 1-8): the
#: parameter swept ("x"), its values for the ESMC points, the fixed parameters, and the
#: restitution coefficients (one curve each; alpha_11 = alpha_22 = alpha_12 = alpha).
#: One species is mass_ratio = size_ratio = 1 (two identical species).
FIGURES = {
    "fig1": dict(x="alpha", points=(), fixed=dict(phi=0.0, x1=0.5, size_ratio=1.0, mass_ratio=4.0),
                 alphas=None, thermostats=("free", "driven"), quantity="eta"),
    "fig2": dict(x="phi", points=(0.0, 0.1, 0.2, 0.3, 0.4, 0.5),
                 fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=1.0),
                 alphas=(0.9, 0.8), thermostats=("driven",), quantity="eta_ratio"),
    "fig3": dict(x="alpha", points=(0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
                 fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=1.0),
                 alphas=None, phis=(0.0, 0.2, 0.4), thermostats=("driven",), quantity="eta"),
    "fig4": dict(x="phi", points=(0.0, 0.1, 0.2, 0.3, 0.4, 0.5),
                 fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=4.0),
                 alphas=(0.9, 0.8, 0.7), thermostats=("driven",), quantity="eta_kinetic"),
    "fig5": dict(x="phi", points=(0.0, 0.1, 0.2, 0.3, 0.4, 0.5),
                 fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=4.0),
                 alphas=(0.9, 0.8, 0.7), thermostats=("driven",), quantity="eta"),
    "fig6": dict(x="mass_ratio", points=(1.0, 2.0, 4.0, 6.0, 8.0, 10.0),
                 fixed=dict(phi=0.2, x1=0.5, size_ratio=1.0),
                 alphas=(0.9, 0.8, 0.7), thermostats=("driven",), quantity="eta"),
    "fig7": dict(x="size_ratio", points=(1.0, 1.5, 2.0, 2.5, 3.0),
                 fixed=dict(phi=0.2, x1=0.5, mass_ratio=4.0),
                 alphas=(0.9, 0.7), thermostats=("driven",), quantity="eta"),
    "fig8": dict(x="x1_over_x2", points=(0.25, 0.5, 1.0, 2.0, 4.0),
                 fixed=dict(phi=0.2, size_ratio=1.0, mass_ratio=4.0),
                 alphas=(0.9, 0.7), thermostats=("driven",), quantity="eta"),
}

#: The d = 2 analogues (hard disks, ``Mixture(dimension=2)``, phi the area fraction) of Figs. 3 and 5,
#: simulated by the same script (``--figures disks_fig3 disks_fig5``) into ``data/disks_fig*.csv``.
DISK_FIGURES = {
    "disks_fig3": dict(x="alpha", points=(0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
                       fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=1.0, dimension=2),
                       alphas=None, phis=(0.0, 0.2, 0.4), thermostats=("driven",), quantity="eta"),
    "disks_fig5": dict(x="phi", points=(0.0, 0.1, 0.2, 0.3, 0.4, 0.5),
                       fixed=dict(x1=0.5, size_ratio=1.0, mass_ratio=4.0, dimension=2),
                       alphas=(0.9, 0.8, 0.7), thermostats=("driven",), quantity="eta"),
}
#: Every figure the ESMC script knows, spheres and disks.
ALL_FIGURES = {**FIGURES, **DISK_FIGURES}


def dimension_of(name: str) -> int:
    """The dimension of figure ``name``: 2 for the disk figures, else 3."""
    return int(ALL_FIGURES[name]["fixed"].get("dimension", 3))


def esmc_files() -> dict[str, Path]:
    """The ESMC data files of the paper's figures present, by name (``{"fig2": Path(...), ...}``; spheres only)."""
    return {p.stem: p for p in sorted(DATA_DIR.glob("fig*.csv"))}


def load_esmc(name: str) -> dict[str, np.ndarray]:
    """Read ``data/<name>.csv`` into a dict of 1-d arrays, one per column.

    Lines starting with ``#`` are metadata (how the data were made, :func:`metadata`) and
    are skipped.  Numeric columns become float arrays, any other column an array of str.
    """
    import csv

    path = DATA_DIR / f"{name}.csv"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} is missing: run  python book/scripts/esmc_sweeps.py --figures {name}"
        )
    with path.open(newline="") as f:
        rows = list(csv.DictReader(line for line in f if line.strip() and not line.startswith("#")))
    if not rows:
        raise ValueError(f"{path} holds no data rows")
    out = {}
    for col in rows[0]:
        values = [row[col] for row in rows]
        try:
            out[col] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            out[col] = np.array(values)
    return out


def metadata(name: str) -> dict[str, str]:
    """The ``# key: value`` header lines of ``data/<name>.csv``.

    A line may hold several pairs separated by two or more spaces
    (``# esmc: 0.1  granvisc: 0.1  commit: abc123``).
    """
    import re

    meta = {}
    for line in (DATA_DIR / f"{name}.csv").read_text().splitlines():
        if not line.startswith("#"):
            break
        for item in re.split(r"\s{2,}", line[1:].strip()):
            key, sep, value = item.partition(":")
            if sep:
                meta[key.strip()] = value.strip()
    return meta


#: Axis labels of the swept parameters.
X_LABELS = {
    "alpha": r"restitution coefficient $\alpha$",
    "phi": r"solid fraction $\phi$",
    "mass_ratio": r"mass ratio $m_1/m_2$",
    "size_ratio": r"size ratio $\sigma_1/\sigma_2$",
    "x1_over_x2": r"composition $x_1/x_2$",
}


#: One colour per curve value (alpha, or phi for Fig. 3), the same in every chapter.
COLORS = {1.0: "0.45", 0.9: "C0", 0.8: "C1", 0.7: "C2", 0.0: "C0", 0.2: "C1", 0.4: "C2"}


def color(value: float) -> str:
    """The colour of the curve for ``value`` (:data:`COLORS`; black if it has none)."""
    return COLORS.get(round(float(value), 3), "k")


def curve_parameter(name: str) -> str:
    """The parameter that labels the curves of figure ``name``: ``phi`` for Fig. 3, else ``alpha``."""
    return "phi" if "phis" in ALL_FIGURES[name] else "alpha"


def x_values(name: str, data: dict[str, np.ndarray]) -> np.ndarray:
    """The x coordinate of each ESMC point of figure ``name`` (``x1/x2`` from ``x1`` for Fig. 8)."""
    x = ALL_FIGURES[name]["x"]
    if x == "x1_over_x2":
        return data["x1"] / (1 - data["x1"])
    return data[x]


def theory_at(data: dict[str, np.ndarray], quantity: str = "eta", thermostat: str = "driven", dimension: int = 3,
              sonine=1) -> np.ndarray:
    """The theory (granvisc, cumulants kept; first Sonine unless ``sonine``) at every point of an ESMC table.

    NaN where the theory has no physical solution.
    """
    import granvisc as gv

    mix = gv.Mixture(mass_ratio=data["mass_ratio"], size_ratio=data["size_ratio"], x1=data["x1"],
                     phi=data["phi"], alpha=data["alpha"], dimension=dimension)
    r = gv.shear_viscosity(mix, thermostat=thermostat, on_failure="nan", sonine=sonine)
    return np.asarray(getattr(r, quantity))
