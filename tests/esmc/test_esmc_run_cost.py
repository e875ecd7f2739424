"""The cost of one simulation told before it runs (esmc.cost.run_estimate) and refused beyond the free memory."""

from __future__ import annotations

import pytest

import esmc
import granvisc
import granvisc.cost
from esmc import cost as ecost
from esmc.planner import plan, state_bytes

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

MIX = granvisc.Mixture(masses=[1.0], phi=0.2, alpha=0.9)
KW = dict(particles=200, replicas=2, duration=8.0, burn_in=1.0, theory=False)


def _plan():
    from esmc.defaults import RUN

    return plan(MIX, **{**RUN, "particles": 200, "replicas": 2, "duration": 8.0, "burn_in": 1.0}, thermostat=True)


def test_the_run_estimate_is_the_state_and_the_priced_collision_work():
    system, params, _, run = _plan()
    c = ecost.run_estimate(system, 2, params["duration"], run.nbins, threads=2)
    assert c.bytes == state_bytes(system, 2, run.nbins)
    # the price of the sweep's blocks (esmc.cost.SECONDS_PER_UNIT per particle x replica x nu t x frequency)
    units = system.N * 2 * params["duration"] * float(system.collision_frequency().mean())
    assert c.seconds == pytest.approx(units * ecost.SECONDS_PER_UNIT / 2, rel=1e-12)
    # twice the replicas: twice the memory of the replicas' state (plus the fixed part) and twice the time
    c2 = ecost.run_estimate(system, 4, params["duration"], run.nbins, threads=2)
    assert c2.seconds == pytest.approx(2 * c.seconds, rel=1e-12) and c2.bytes > c.bytes


def test_a_run_with_progress_tells_its_cost_before_it_starts(capsys):
    esmc.simulate(MIX, seed=3, progress=True, **KW)
    err = capsys.readouterr().err
    first = err.lstrip("\r").splitlines()[0]
    assert first.startswith("esmc run: 2 replicas x 200 particles, about ") and " GiB of memory and " in first


def test_a_run_beyond_the_available_memory_is_refused_before_allocating(monkeypatch):
    # 3e7 particles x 2 replicas: ~1.4 GiB of state, under half of the CI machine's 24 GiB, over a pretended 1 GiB
    monkeypatch.setattr(granvisc.cost, "available_bytes", lambda: 2**30)
    with pytest.raises(ValueError, match=r"more than the 1 GiB available now; lower particles or replicas"):
        esmc.simulate(MIX, **{**KW, "particles": 30_000_000})
