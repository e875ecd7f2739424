"""The theory's values for the simulated mixture, from :func:`granvisc.shear_viscosity`.

The simulation solves the Enskog equation of the *driven* mixture (Gaussian
thermostat :math:`\\xi = \\zeta`, the paper's Section V), so the comparison is with
``granvisc.shear_viscosity(mixture, thermostat="driven", cumulants=True)``:
first Sonine approximation, with the fourth cumulants :math:`c_i` of the
homogeneous state.  All values are reduced as in the simulation
(:math:`\\eta^* = \\nu\\eta/nT`, :math:`\\zeta^* = \\zeta/\\nu`, :math:`p^* = p/nT`).

Hard disks (``mixture.dimension == 2``): the same call; a granvisc that does not (yet) have the
two-dimensional theory says so with ``NotImplementedError`` (or has no such module, ``ImportError``),
and then there are no theory values (``None``), as for a granvisc without ``shear_viscosity``: the
simulation itself never needs the theory.
"""

from __future__ import annotations

import numpy as np

KEYS = ("eta", "eta_kinetic", "eta_collisional", "gamma", "c", "zeta", "pressure")


def available() -> bool:
    """Whether granvisc provides ``shear_viscosity``."""
    import granvisc

    return hasattr(granvisc, "shear_viscosity")


def theory_values(mixture) -> dict | None:
    """The theory's ``eta, eta_kinetic, eta_collisional, gamma, c, zeta, pressure`` for ``mixture``.

    Returns ``None`` if this version of granvisc has no ``shear_viscosity``, or, for disks
    (``mixture.dimension == 2``), if it has no two-dimensional theory (``NotImplementedError``,
    ``ImportError``).  Scalars are floats, per-species values lists.
    """
    import granvisc

    fn = getattr(granvisc, "shear_viscosity", None)
    if fn is None:
        return None
    if getattr(mixture, "dimension", 3) != 3:
        try:
            r = fn(mixture, thermostat="driven", cumulants=True)
        except (NotImplementedError, ImportError):
            return None
    else:
        r = fn(mixture, thermostat="driven", cumulants=True)
    out = {}
    for k in KEYS:
        v = np.asarray(getattr(r, k), dtype=float).reshape(-1)
        out[k] = v.tolist() if k in ("gamma", "c") else float(v[0])
    return out
