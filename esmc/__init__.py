"""esmc: Enskog simulation Monte Carlo (ESMC) of uniform shear flow for granular mixtures.

A numba implementation of the simulation of Section V of Garzo & Montanero,
Phys. Rev. E 67, 021204 (2003): the Enskog equation of a driven
(Gaussian-thermostatted) mixture of smooth inelastic hard spheres with any
number of species, solved by an extension of Bird's DSMC in the local
Lagrangian frame of uniform shear flow, and the Navier-Stokes shear viscosity
:math:`\\eta^* = -\\lim P^*_{xy}/a^*` (64) measured from it, beside the theory of
:mod:`granvisc` for the same :class:`granvisc.Mixture`.  Hard disks too: a mixture with
``dimension=2`` is simulated in the plane (planar velocities and collision directions, the
area fraction, :math:`\\nu = \\sqrt\\pi n\\sigma_{12}v_0`; :mod:`esmc.state`).

Modules: :mod:`esmc.state` (system, particles, initial state),
:mod:`esmc.rng` (per-replica streams), :mod:`esmc.stream` (free streaming,
thermostat), :mod:`esmc.collide` (collision stage, (67)-(70)),
:mod:`esmc.measure` (O(1) measurements), :mod:`esmc.advance` (the step),
``esmc.defaults`` (the one set of defaults), :mod:`esmc.estimate` (eta* and errors), :mod:`esmc.checkpoint`,
:mod:`esmc.rates` (relaxation times, collisions per step, the time-step check),
:mod:`esmc.planner` (input checks and the run plan), :mod:`esmc.driver` (the run
loop: signals, threads, checkpoints, progress; replica blocks for sweeps),
:mod:`esmc.result` (the result and the combination of blocks),
:mod:`esmc.api` (the API: simulate and the rest, gathered), ``esmc.sweep`` (many
points x replica blocks on the local cores or a Dask cluster), :mod:`esmc.cli`
(``esmc run``, ``esmc sweep``).
"""

__all__ = ["simulate", "SimulationResult", "SimulationInterrupted", "EsmcWarning", "CheckpointError", "DEFAULTS"]

# Imported on first use (PEP 562), so that ``esmc run`` installs its Ctrl-C/SIGTERM handling before
# numpy and numba load (an interrupt during those imports is then one line, not a traceback).
_LAZY = {"simulate": "api", "SimulationResult": "api", "SimulationInterrupted": "api", "DEFAULTS": "api",
         "EsmcWarning": "state", "CheckpointError": "checkpoint"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'esmc' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
