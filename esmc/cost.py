"""What a simulation sweep costs, memory and time, told from its plan before anything is simulated.

Memory: each worker holds the state of one replica block at a time
(:func:`esmc.planner.state_bytes`: velocities, time series, sums), so a sweep's peak is the
largest block's state times the blocks that run at once.  Time: the work of a block is
proportional to particles x replicas x duration x the mean collision frequency (the
sweep's task cost, ``esmc.sweep._cost``); :data:`SECONDS_PER_UNIT` is that cost's price on one
core (measured on the project's 2-core development machine: 3.1e-7 s for 5000 particles, 2
replicas, 20 collision times at Fig. 5's point; a rough figure, good to a factor 2 or so).

:func:`check_sweep` refuses a sweep whose blocks do not fit in the available memory
(``ValueError`` naming the setting, the need in GiB and what to change); :func:`estimate`
returns both figures (``esmc sweep`` prints them with its progress bar).
"""

from __future__ import annotations

import dataclasses
import os
import warnings

__all__ = ["SECONDS_PER_UNIT", "SweepCost", "estimate", "check_sweep", "run_estimate"]

#: Seconds of one core per unit of the sweep's task cost (particles x replicas x duration x mean collision
#: frequency): 3.1e-7 measured (see the module docstring), rounded up.
SECONDS_PER_UNIT = 4e-7


@dataclasses.dataclass(frozen=True)
class SweepCost:
    """Peak memory [bytes] and wall time [s] of a sweep's blocks still to run, on ``workers`` cores."""

    bytes: int
    seconds: float
    workers: int
    largest_block: str

    def text(self) -> str:
        return (f"about {self.bytes / 2**30:.3g} GiB of memory and {self.seconds:.3g} s on {self.workers} "
                f"worker(s)")


def _block_bytes(task, max_steps=None) -> int:
    from . import api as _api
    from .planner import state_bytes

    import granvisc

    a, b = task.args["block"]
    sim = task.args["settings"]
    mixture = granvisc.Mixture(**task.args["mixture"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # issued once by the sweep's planning
        system, _, _, run = _api.plan(mixture, particles=sim["particles"], replicas=sim["replicas"], seed=0,
                                      shear=sim["shear"], duration=sim["duration"], burn_in=sim["burn_in"],
                                      h=sim["h"], estimator=sim["estimator"], thermostat=sim["thermostat"],
                                      bins=sim["bins"], measure=sim["measure"], max_steps=max_steps)
    return state_bytes(system, b - a, run.nbins)


def estimate(tasks, workers=None) -> SweepCost:
    """The memory and time of running ``tasks`` (``runkit.tasks.Task`` of ``esmc.sweep``) on ``workers`` processes."""
    tasks = list(tasks)
    n = (os.cpu_count() or 1) if workers is None else int(workers)
    n = max(1, min(n, len(tasks) or 1))
    sizes, per_task = {}, []
    for t in tasks:  # one plan per distinct block shape (points share them)
        shape = (repr(t.args["mixture"]), repr(t.args["settings"]), t.args["block"][1] - t.args["block"][0])
        if shape not in sizes:
            sizes[shape] = _block_bytes(t, t.args.get("max_steps"))
        per_task.append((sizes[shape], t))
    ranked = sorted(per_task, key=lambda v: -v[0])
    need = sum(b for b, _ in ranked[:n])  # the n largest blocks at once
    seconds = sum(t.cost for t in tasks) * SECONDS_PER_UNIT / n
    big = ranked[0][1] if ranked else None
    what = ("" if big is None else f"{big.args['block'][1] - big.args['block'][0]} replicas x "
            f"{big.args['settings']['particles']} particles")
    return SweepCost(int(need), float(seconds), n, what)


def check_sweep(tasks, workers=None, have=None) -> SweepCost:
    """:func:`estimate`, refused (``ValueError``) where the blocks that run at once need more than the available memory."""
    from granvisc.cost import available_bytes

    c = estimate(tasks, workers)
    have = available_bytes() if have is None else have
    if have is not None and c.bytes > have:
        raise ValueError(f"the sweep needs {c.text()} (its largest block: {c.largest_block}), more than the "
                         f"{have / 2**30:.3g} GiB available; give a smaller --replicas-per-task, fewer --workers "
                         "or fewer --particles")
    return c


def run_estimate(system, replicas, duration, nbins, threads=1) -> SweepCost:
    """The memory and time of one run (``esmc run``, :func:`esmc.simulate`) from its plan: the replicas' state
    (:func:`esmc.planner.state_bytes`) and particles x replicas x duration x mean collision frequency x
    :data:`SECONDS_PER_UNIT` on ``threads`` cores (the sweep's price of a block, :func:`estimate`)."""
    import numpy as np

    from .planner import state_bytes

    n = max(1, int(threads))
    units = float(system.N) * int(replicas) * float(duration) * float(np.mean(system.collision_frequency()))
    return SweepCost(int(state_bytes(system, replicas, nbins)), units * SECONDS_PER_UNIT / n, n,
                     f"{int(replicas)} replicas x {system.N} particles")
