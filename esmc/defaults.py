"""The one set of defaults of esmc: :func:`esmc.simulate`, ``esmc run``, ``esmc sweep`` and their help texts read them here.

Why these values (measured: ``benchmarks/bench_esmc_coverage.py``, ``benchmarks/bench_esmc_estimator.py``):

``shear = (0.1, 0.2)`` with ``estimator = "auto"`` (= ``"extrapolate"`` for two or more rates)
    Half of the replicas start at :math:`a^*(0) = 0.1`, half at 0.2; the window averages of
    :math:`-P^*_{xy}/a^*` are fitted to :math:`\\eta_0 + k\\,a^{*2}` and :math:`\\eta_0` is
    reported.  The plateau at one rate carries the non-Newtonian bias :math:`k a^{*2}`,
    -0.7 % at :math:`a^* \\approx 0.1` for one dilute elastic species and several times more
    at strong dissipation; the two-rate line removes it (and reports what it removed,
    ``eta_bias``) at the price of ~2x the noise of the plateau at 0.1.
``burn_in = "auto"``
    5 relaxation times of the slowest species (``esmc.api.relaxation_times``), at least 5.
``particles = 10000, replicas = 80, duration = 40``
    Many replicas, short runs: at Fig. 5's point a 95 % total error (bias included) of about
    1 % in about 8 s on 2 idle cores (``book/data/benchmarks/esmc_error_curve.json``).  Short
    runs, because the shear heats the system and :math:`a^*(t)` decays, so the late part of a
    long run adds noise but little signal: 2500 particles x 64 replicas x 40 had the error of
    20000 x 8 x 100, 2.5 times the particle-time.  10000 particles per replica, because
    that size runs fastest per particle-time on 2 cores (smaller replicas pay the per-step
    overhead more often, larger ones miss the cache).  The error falls as
    1/sqrt(particles x replicas) at a fixed duration.
"""

from __future__ import annotations

__all__ = ["RUN", "MAX_STEPS", "CHECKPOINT_SUFFIX", "CHECKPOINT_DIR", "CHECKPOINT_EVERY", "BINS", "CONFIDENCE", "MIXTURE", "MIXTURE_LABEL", "SWEEP_SEED", "SWEEP_OUT",
           "RESULTS_SUFFIX"]

try:  # the mixture shared with granvisc (granvisc.defaults), named after its figure
    from granvisc.defaults import FIG5_MIXTURE as _FIG5
except ImportError:  # pragma: no cover - a granvisc without the defaults module
    _FIG5 = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)

#: Default mixture of ``esmc run`` (keyword arguments of granvisc.Mixture).
MIXTURE = dict(_FIG5)
#: How the help texts name it.
MIXTURE_LABEL = "Fig. 5's point"

#: Run parameters of :func:`esmc.simulate`, ``esmc run`` and ``esmc sweep`` (per point).
RUN = dict(
    particles=10000,
    replicas=80,
    seed=1,
    shear=(0.1, 0.2),
    duration=40.0,
    burn_in="auto",
    h=3e-3,
    estimator="auto",
)
#: Most steps a run may plan (``max_steps=`` of :func:`esmc.simulate`, ``--max-steps``): duration / h above
#: this is refused with the valid range of h.  A paper-size run is ~2e4 steps, a long dense one ~2e6.
MAX_STEPS = 10_000_000
#: The checkpoint of a run with an output file (``esmc run --out OUT`` without ``--checkpoint``) is next to
#: OUT, in OUT's folder: OUT's name without ``.npz``, then this suffix (``res/a.npz`` -> ``res/a.ckpt.npz``).
CHECKPOINT_SUFFIX = ".ckpt.npz"
#: The checkpoint of a run without an output file (``esmc run`` without ``--out``,
#: ``simulate(checkpoint="auto")``) is in this folder of the working directory:
#: ``run-<hash of the run's parameters>`` then :data:`CHECKPOINT_SUFFIX`.
CHECKPOINT_DIR = ".esmc_checkpoints"
#: Seconds between checkpoints (``checkpoint_every=``, ``--checkpoint-every``).
CHECKPOINT_EVERY = 60.0
#: Time-series bins of a run.
BINS = 400
#: Level of the confidence interval ``eta_ci95``.
CONFIDENCE = 0.95
#: Seed of ``esmc sweep`` and :func:`esmc.sweep.esmc_sweep` (each point's seed derives from it).
SWEEP_SEED = 1
#: The table ``esmc sweep`` writes unless told (``--out``, the spec's ``out``).
SWEEP_OUT = "esmc-sweep.csv"
#: The per-block results folder of a sweep is its table's name with this appended (``--results``).
RESULTS_SUFFIX = ".parts"
