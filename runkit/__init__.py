"""runkit: the infrastructure granvisc and esmc share and that knows neither of them.

* :mod:`runkit.files`: the one atomic file writer and the output checks;
* :mod:`runkit.canonical`: canonical JSON (equal parameters, equal text);
* :mod:`runkit.numba_cache`: dropping stale Numba caches when sources change;
* the generic sweep engine, whose clients register their own task types, spec tables and names:
  :mod:`runkit.keys` (task keys, seeds, provenance), :mod:`runkit.tasks` (tasks, run in this
  process, a process pool or on Dask), :mod:`runkit.store` (per-task result files in a folder
  the store owns), :mod:`runkit.signals` (Ctrl-C and SIGTERM at safe points),
  :mod:`runkit.tables` (one tidy table, CSV or Parquet by its suffix), :mod:`runkit.outputs` (which outputs may
  be replaced, checked before any work), :mod:`runkit.spec` (TOML
  specification files of registered tables).

Nothing here imports granvisc, esmc or the derivations.
"""
