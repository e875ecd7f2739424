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

from . import planner as _planner
from . import rates as _rates
from . import result as _result_module

# re-exported: the public API and the names the command line, the sweeps, the tests and the benchmarks use
from .checkpoint import default_checkpoint_path  # noqa: F401
from .driver import (  # noqa: F401
    CHUNK_SECONDS, RunProgress, SimulationInterrupted, _block_range, _configs, _deferred_signals, _execute, _run_kernel,
    _signals_ignored, _threads, simulate, simulate_block,
)
from .planner import (  # noqa: F401
    AUTO_BURN_IN_TIMES, DEFAULTS, DIAGNOSTICS, MAX_BINS, MAX_REPLICAS, MAX_STEPS, MIN_BURN_IN, TARGET_BINS, VERSION,
    WARN_WINDOW_COLLISIONS, WARN_WINDOW_TIMES, RunPlan, check_memory, plan, state_bytes, threads_arg,
)
from .rates import (  # noqa: F401
    AUTO_COLLISIONS_PER_STEP, MAX_COLLISIONS_PER_STEP, WARN_COLLISIONS_PER_STEP, check_time_step, collision_fractions,
    relaxation_times,
)
from .result import WARN_CLIPPED, SimulationResult, assemble, combine  # noqa: F401
from .state import EsmcWarning  # noqa: F401

__all__ = ["simulate", "simulate_block", "combine", "SimulationResult", "SimulationInterrupted", "DEFAULTS",
           "DIAGNOSTICS", "relaxation_times", "collision_fractions"]

# the former private names of this module, where they live now
_number = _planner.number
_shear_list = _planner.shear_list
_mixture_params = _planner.mixture_params
_measure_flags = _planner.measure_flags
_measured_fraction = _rates.measured_fraction
_stationary_gamma = _rates.stationary_gamma
_floor3 = _rates.floor3
_jsonable = _result_module.jsonable
_assemble = assemble
_result = _result_module.estimates
