"""The named scalar outputs of a calculation: one list for the kernel, :class:`~granvisc.Result` and the tables.

The per-point kernel (``granvisc._kernel``) writes one row of :data:`NSCALARS`
floats per parameter point, at the column indices below; ``granvisc.viscosity``
reads the row back by the same names into the :class:`~granvisc.Result` attributes of
the same names, and the sweep tables (:mod:`granvisc.sweep`) have one column per name.
All are in the reduced units (60)-(61).
"""

from __future__ import annotations

__all__ = ["COLUMNS", "NSCALARS", "ETA", "ETA_KINETIC", "ETA_COLLISIONAL", "ZETA", "PRESSURE", "index"]

#: the scalar outputs, in the order of the kernel's output row: eta* (57), eta_k* (41)/(46), eta_c* (50),
#: zeta* (23)/(55) and p* (36)
COLUMNS = ("eta", "eta_kinetic", "eta_collisional", "zeta", "pressure")
#: length of the kernel's output row
NSCALARS = len(COLUMNS)

#: column of eta* = nu eta/(n T) [-]
ETA = 0
#: column of eta_k* [-]
ETA_KINETIC = 1
#: column of eta_c* [-]
ETA_COLLISIONAL = 2
#: column of zeta* = zeta^(0)/nu [-]
ZETA = 3
#: column of p* = p/(n T) [-]
PRESSURE = 4


def index(name: str) -> int:
    """Column of the scalar output ``name`` (one of :data:`COLUMNS`) in the kernel's output row."""
    return COLUMNS.index(name)


# the constants are the positions of the names (a module-level check: they cannot drift apart)
assert (ETA, ETA_KINETIC, ETA_COLLISIONAL, ZETA, PRESSURE) == tuple(range(NSCALARS)), "granvisc.fields: columns"
