"""runkit: the infrastructure granvisc and esmc share and that knows neither of them.

* :mod:`runkit.files`: the one atomic file writer and the output checks;
* :mod:`runkit.canonical`: canonical JSON (equal parameters, equal text);
* :mod:`runkit.numba_cache`: dropping stale Numba caches when sources change.

Nothing here imports granvisc, esmc or the derivations.
"""
