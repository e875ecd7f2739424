"""Shared test configuration: hypothesis profiles, per-test time limits.

Hypothesis profiles (``HYPOTHESIS_PROFILE=...``):

- ``default``: 60 examples per property, derandomized, so that every run (CI included) checks
  the same examples and a failure reproduces;
- ``explore``: 60 examples from a fresh random seed each run (to look for new counterexamples;
  ``--hypothesis-seed=N`` replays one);
- ``thorough``: 1000 random examples.

Layout: one folder per layer (``derivations/``, ``granvisc/``, ``esmc/``, ``runkit/``, ``book/``),
no ``__init__.py`` files (so a test file name must be unique across the folders); the helpers that
several layers share (``_cubature``, ``_reference``, ``_mp_reference``, ``_pair_mc``, ``_sonine``)
live here, beside this file, and are imported by name: this folder is put on ``sys.path`` below.
"""

import os
import sys

import pytest
from hypothesis import HealthCheck, settings

#: the shared helpers' folder (this one), importable from every layer's folder
HELPERS = os.path.dirname(os.path.abspath(__file__))
if HELPERS not in sys.path:
    sys.path.insert(0, HELPERS)

_common = dict(
    deadline=None,  # numba compilation and SymPy make first calls slow; time is checked by benchmarks
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("default", max_examples=60, derandomize=True, **_common)
settings.register_profile("explore", max_examples=60, **_common)
settings.register_profile("thorough", max_examples=1000, **_common)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

#: slow tests (``-m slow``) run for minutes; the ini-file limit (pyproject) is for the default run
SLOW_TIMEOUT_S = 3 * 3600


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("slow") is not None and item.get_closest_marker("timeout") is None:
            item.add_marker(pytest.mark.timeout(SLOW_TIMEOUT_S))
