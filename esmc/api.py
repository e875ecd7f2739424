"""The Python API: :func:`simulate` runs ESMC replicas of one mixture and returns the estimates.

Example
-------
>>> import granvisc, esmc
>>> mix = granvisc.Mixture(mass_ratio=4, size_ratio=1, x1=0.5, phi=0.2, alpha=0.8)
>>> r = esmc.simulate(mix, particles=20000, replicas=10, seed=1)   # doctest: +SKIP
>>> r.eta, r.eta_stderr, r.theory["eta"]                             # doctest: +SKIP

This module gathers the API from where each part lives: the planner
(:mod:`esmc.planner`: input checks, :func:`plan`, the warnings), the rate physics
(:mod:`esmc.rates`: :func:`relaxation_times`, :func:`collision_fractions`, the
time-step check), the driver (:mod:`esmc.driver`: :func:`simulate`,
:func:`simulate_block`, the run loop, signals, checkpoints) and the result
(:mod:`esmc.result`: :class:`SimulationResult`, :func:`combine`).
"""

from __future__ import annotations

# re-exported: the public API and the public names the command line, the sweeps, the tests and the benchmarks use
# (public names only: a private helper is imported from the module that defines it)
from .checkpoint import default_checkpoint_path  # noqa: F401
from .driver import (  # noqa: F401
    CHUNK_SECONDS, RunProgress, SimulationInterrupted, replica_configs, run_kernel, signals_ignored, simulate,
    simulate_block,
)
from .planner import (  # noqa: F401
    AUTO_BURN_IN_TIMES, DEFAULTS, DIAGNOSTICS, MAX_BINS, MAX_REPLICAS, MAX_STEPS, MIN_BURN_IN, TARGET_BINS, VERSION,
    WARN_WINDOW_COLLISIONS, WARN_WINDOW_TIMES, RunPlan, check_memory, measure_flags, mixture_params, plan, state_bytes,
    threads_arg,
)
from .rates import (  # noqa: F401
    AUTO_COLLISIONS_PER_STEP, MAX_COLLISIONS_PER_STEP, WARN_COLLISIONS_PER_STEP, check_time_step, collision_fractions,
    measured_fraction, relaxation_times,
)
from .result import WARN_CLIPPED, SimulationResult, assemble, combine  # noqa: F401
from .state import EsmcWarning  # noqa: F401

__all__ = ["simulate", "simulate_block", "combine", "SimulationResult", "SimulationInterrupted", "DEFAULTS",
           "DIAGNOSTICS", "relaxation_times", "collision_fractions"]
