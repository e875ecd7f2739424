"""The first-Sonine kernel (46), (50), (36) run over a mixture's points, packaged as a :class:`Result`.

The driver of :mod:`granvisc._kernel` (loaded by :mod:`granvisc._engine` as plain Python or
compiled): flattens the mixture, runs the kernel at every point and names its output rows
(:mod:`granvisc.fields`).  Below both the public functions (:mod:`granvisc.viscosity`) and the
Sonine-order solve (:mod:`granvisc.sonine`, whose homogeneous state starts from this one), so
neither imports the other's module.  Garzo & Montanero, PRE 67, 021204 (2003): the homogeneous
state (35), the kinetic system (46), the collisional transfer (50) and the pressure (36).
"""

from __future__ import annotations

import os

import numpy as np

from . import _engine
from . import fields as _f
from . import request as _request
from . import status as _st
from .mixture import Mixture
from .result import Result

__all__ = ["kernel_result", "LEVEL"]

#: what the kernel computes: 0 the homogeneous state, 1 + the kinetic part (46), 2 + (50) and (36)
LEVEL = {"homogeneous": 0, "kinetic": 1, "full": 2}


def _flatten(mix: Mixture):
    """C-contiguous, writable float copies of the kernel's inputs, one row per point.

    Writable on purpose: Numba compiles a separate specialisation for every pattern of
    read-only arguments, and the Mixture's broadcast views are read-only.
    """
    N = mix.size
    s = mix.s

    def flat(a, shape):
        return np.array(np.reshape(a, shape), dtype=float, order="C", copy=True)

    return (flat(mix.masses, (N, s)), flat(mix.fractions, (N, s)), flat(mix.diameters, (N, s)),
            flat(mix.chi, (N, s, s)), flat(mix.alpha_ij, (N, s, s)), flat(mix.phi, (N,)))


def _run(mix: Mixture, thermostat: str, cumulants: bool, level: int, engine: str, on_failure: str, state=None):
    """The kernel's outputs (rows, gamma, c, eta^k_i, status), shaped like the batch.

    The arguments as :func:`granvisc.request.make_request` parsed them (``state``: None or a
    :class:`Result` of this mixture and these cumulants; the root search is then skipped).
    """
    kappa_val = _request.THERMOSTATS[thermostat]
    N, s = mix.size, mix.s
    m, x, d, chi, alpha, phi = _flatten(mix)
    kappa = np.full(N, kappa_val)
    scal = np.full((N, _f.NSCALARS), np.nan)
    gam = np.full((N, s), np.nan)
    given = state is not None
    if given:
        gam[:] = np.reshape(state.gamma, (N, s))
    cc = np.full((N, s), np.nan)
    etai = np.full((N, s), np.nan)
    stat = np.zeros(N, dtype=np.int64)
    eng = _engine.choose(engine, N, s)
    K = _engine.kernel(eng, mix.dimension)
    if N:
        if eng == "numba":
            nchunks = max(1, min(N, 8 * (os.cpu_count() or 1)))
            K.solve_many(m, x, d, chi, alpha, phi, mix.reference[0], mix.reference[1], bool(cumulants), kappa,
                         level, scal, gam, cc, etai, stat, nchunks, given)
        else:
            W1 = np.empty((K.NW1, s))
            W2 = np.empty((K.NW2, s, s))
            for p in range(N):
                stat[p] = K.solve_point(m[p], x[p], d[p], chi[p], alpha[p], phi[p], mix.reference[0], mix.reference[1],
                                        s, bool(cumulants), kappa_val, level, scal[p], gam[p], cc[p], etai[p], W1, W2,
                                        given)
    bad = _st.fatal(stat)
    if np.any(bad) and on_failure == "raise":
        p = int(np.flatnonzero(bad)[0])
        where = mix[np.unravel_index(p, mix.shape)] if mix.shape else mix
        raise _st.NoPhysicalSolution(
            f"{_st.describe(stat[p])} at {where!r} (thermostat={thermostat!r}, cumulants={bool(cumulants)}); "
            f"{int(bad.sum())} of {N} point(s) affected. Pass on_failure='nan' to get NaN there with a status flag."
        )
    # where eta_k or eta is not positive, no viscosity output is physical
    neg = (stat & (_st.NEGATIVE_ETA_K | _st.NEGATIVE_ETA)) != 0
    scal[neg, _f.ETA] = np.nan
    scal[neg, _f.ETA_KINETIC] = np.nan
    scal[neg, _f.ETA_COLLISIONAL] = np.nan
    etai[neg] = np.nan
    shape = mix.shape
    return scal.reshape(shape + (_f.NSCALARS,)), gam.reshape(shape + (s,)), cc.reshape(shape + (s,)), etai.reshape(shape + (s,)), stat.reshape(shape)


def _scalars(scal, computed=_f.COLUMNS) -> dict:
    """The kernel's output rows as Result fields by name (granvisc.fields); names not ``computed`` are NaN."""
    return {name: scal[..., _f.index(name)] if name in computed else np.full(scal.shape[:-1], np.nan)
            for name in _f.COLUMNS}


def kernel_result(mixture: Mixture, thermostat: str, cumulants: bool, level: int, engine: str, on_failure: str,
                  state: Result | None = None) -> Result:
    """The first-Sonine kernel at every point of ``mixture`` as a :class:`Result` (``level``: :data:`LEVEL`).

    Level 2: every output; 1: the kinetic part (eta_c*, eta*, p* NaN); 0: the homogeneous state only
    (no viscosity; ``sonine`` None, ``thermostat`` "driven").
    """
    scal, gam, cc, etai, stat = _run(mixture, thermostat, cumulants, level, engine, on_failure, state)
    computed = {2: _f.COLUMNS, 1: ("eta_kinetic", "zeta"), 0: ("zeta",)}[level]
    if level == 0:
        return Result(**_scalars(scal, computed), eta_kinetic_species=np.full(gam.shape, np.nan), gamma=gam, c=cc,
                      status=stat, thermostat="driven", cumulants=bool(cumulants), mixture=mixture)
    return Result(**_scalars(scal, computed), eta_kinetic_species=etai, gamma=gam, c=cc, status=stat,
                  thermostat=thermostat, cumulants=bool(cumulants), mixture=mixture,
                  sonine=np.ones(stat.shape, dtype=np.int64))
