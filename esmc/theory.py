"""The theory's values for the simulated mixture, from :func:`granvisc.shear_viscosity`.

The simulation solves the Enskog equation of the *driven* mixture (Gaussian
thermostat :math:`\\xi = \\zeta`, the paper's Section V), so the comparison is with
``granvisc.shear_viscosity(mixture, thermostat="driven", cumulants=True)``:
first Sonine approximation, with the fourth cumulants :math:`c_i` of the
homogeneous state (the options go through :func:`granvisc.request.make_request`, as in every
entry point of granvisc).  All values are reduced as in the simulation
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


#: The theory the simulation is compared with: the driven mixture (the simulation's Gaussian thermostat),
#: with the cumulants c_i, first Sonine approximation; options of :func:`theory_request` change the last two.
THEORY = dict(thermostat="driven", cumulants=True, sonine=1)


def theory_request(mixture, **options):
    """The :class:`granvisc.request.Request` of the theory column for ``mixture``.

    ``options``: ``cumulants``, ``sonine``, ``rtol``, ``engine`` of :func:`granvisc.shear_viscosity` (defaults
    :data:`THEORY`, then granvisc's).  Bad values are the ``ValueError`` of
    :func:`granvisc.request.make_request`, word for word; a valid thermostat other than ``"driven"`` (the
    simulated one) is a ``ValueError`` too.
    """
    from granvisc.request import make_request

    req = make_request(mixture, **{**THEORY, **options})
    if req.thermostat != THEORY["thermostat"]:
        raise ValueError(f"thermostat must be {THEORY['thermostat']!r} for the theory column (the simulation's "
                         f"Gaussian thermostat); got {req.thermostat!r}")
    return req


def theory_values(mixture, **options) -> dict | None:
    """The theory's ``eta, eta_kinetic, eta_collisional, gamma, c, zeta, pressure`` for ``mixture``.

    ``options``: see :func:`theory_request` (none: the first Sonine approximation with the c_i).
    Returns ``None`` if this version of granvisc has no ``shear_viscosity``, or, for disks
    (``mixture.dimension == 2``), if it has no two-dimensional theory (``NotImplementedError``,
    ``ImportError``).  Scalars are floats, per-species values lists.
    """
    import granvisc

    fn = getattr(granvisc, "shear_viscosity", None)
    if fn is None:
        return None
    req = theory_request(mixture, **options)
    if getattr(mixture, "dimension", 3) != 3:
        try:
            r = fn(**req.as_kwargs())
        except (NotImplementedError, ImportError):
            return None
    else:
        r = fn(**req.as_kwargs())
    out = {}
    for k in KEYS:
        v = np.asarray(getattr(r, k), dtype=float).reshape(-1)
        out[k] = v.tolist() if k in ("gamma", "c") else float(v[0])
    return out
