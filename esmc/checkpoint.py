"""Atomic checkpoints: the whole :class:`esmc.state.State` plus the run's parameters.

A checkpoint is an uncompressed ``.npz`` holding every state array
(velocities, RNG states, moment sums, candidate carries, bounds, counters and
the time-series accumulators) and a JSON string ``meta`` with the run
parameters and the wall time spent so far.  It is written to a temporary file
in the same directory, flushed and fsync'ed, and moved over the old one with
:func:`os.replace`, which is atomic on POSIX: a kill at any moment (even
``kill -9`` during the write) leaves either the previous complete checkpoint
or the new complete one, never a torn file.

Since the state is complete and the kernels are deterministic, a run resumed
from a checkpoint continues exactly as the uninterrupted run would have.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
import zipfile

import numpy as np

from runkit.canonical import sorted_json
from runkit.files import atomic_open

from . import defaults as _defaults
from .state import State

FORMAT = "esmc-checkpoint-1"


class CheckpointError(ValueError):
    """A checkpoint that cannot be used for the requested run."""


def default_checkpoint_path(params: dict | None = None, out=None) -> str:
    """The checkpoint of a run that names none: next to its output file ``out``, else by its parameters.

    With ``out``: in ``out``'s folder, ``out``'s name without ``.npz`` and with
    :data:`esmc.defaults.CHECKPOINT_SUFFIX` (``res/a.npz`` -> ``res/a.ckpt.npz``), wherever the
    working directory is.  Without: ``run-<hash of params>`` with that suffix in the folder
    :data:`esmc.defaults.CHECKPOINT_DIR` of the working directory.
    """
    if out is not None:
        out = os.fspath(out)
        base = out[:-4] if out.endswith(".npz") else out
        return base + _defaults.CHECKPOINT_SUFFIX
    if params is None:
        raise ValueError("default_checkpoint_path needs the run's parameters or its output file (out=)")
    key = hashlib.sha256(sorted_json(params).encode()).hexdigest()[:16]
    return os.path.join(_defaults.CHECKPOINT_DIR, f"run-{key}{_defaults.CHECKPOINT_SUFFIX}")


def save(path: str, state: State, meta: dict) -> None:
    """Write ``state`` and ``meta`` to ``path`` atomically."""
    path = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(path))
    make_dir(directory)
    payload = {"format": FORMAT, **meta}
    with atomic_open(path, fsync_dir=True) as fh:  # streamed: a checkpoint may be half the machine's memory
        np.savez(fh, meta=np.array(sorted_json(payload)), **state.arrays())


#: A folder esmc made for checkpoints holds this (empty) file, so that esmc removes the folder when its
#: last checkpoint goes (in any later process), and never a folder it did not make.
MARKER = ".esmc-made"


def make_dir(directory: str) -> None:
    """Create ``directory`` (and missing parents) for checkpoints, each level esmc creates marked as esmc's.

    Every folder made here holds a :data:`MARKER` file, so that :func:`tidy_dir` can remove
    exactly the levels esmc made (``--checkpoint a/b/x.npz`` with neither ``a`` nor ``a/b``
    existing leaves nothing behind) and never a folder the user made.
    """
    directory = os.path.abspath(os.fspath(directory))
    if os.path.isdir(directory):
        return
    missing = []
    d = directory
    while not os.path.isdir(d):
        missing.append(d)
        parent = os.path.dirname(d)
        if parent == d:
            break
        d = parent
    for d in reversed(missing):  # outermost first
        try:
            os.mkdir(d)
        except FileExistsError:  # made meanwhile by another run: not ours to mark
            if not os.path.isdir(d):
                raise
            continue
        with open(os.path.join(d, MARKER), "wb"):
            pass


def tidy_dir(directory: str) -> None:
    """Remove ``directory`` if esmc made it (:data:`MARKER`) and nothing else is left in it; then its parents alike."""
    d = os.path.abspath(os.fspath(directory))
    while True:
        try:
            if sorted(os.listdir(d)) != [MARKER]:
                return
            os.unlink(os.path.join(d, MARKER))
            os.rmdir(d)
        except OSError:  # gone, not ours, or another run wrote into it meanwhile
            return
        parent = os.path.dirname(d)
        if parent == d:
            return
        d = parent


def remove(path: str) -> None:
    """Remove the checkpoint ``path`` (if there), and its folder if esmc made it and it is now empty."""
    path = os.fspath(path)
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass
    tidy_dir(os.path.dirname(os.path.abspath(path)))


#: dtype of each state array.
DTYPES = {"U": np.float64, "st": np.float64, "ist": np.int64, "carry": np.float64, "wmax": np.float64,
          "sums": np.float64, "rng": np.uint64, "series": np.float64}
#: Dimensions of each state array.
NDIMS = {"U": 3, "st": 2, "ist": 2, "carry": 3, "wmax": 3, "sums": 3, "rng": 2, "series": 3}


def _one_line(text) -> str:
    return " ".join(str(text).split())


def _read_member(zf, name, path):
    """One ``.npy`` member of the archive, CRC-checked (``ZipFile.read``), header checked before the data is used."""
    from numpy.lib import format as npformat

    try:
        info = zf.getinfo(name + ".npy")
    except KeyError:
        raise CheckpointError(f"{path} is not a complete esmc checkpoint: no {name!r} array") from None
    if info.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
        raise CheckpointError(f"{path}: array {name!r} uses an unsupported compression")
    if info.file_size > MAX_MEMBER_BYTES:
        raise CheckpointError(f"{path}: array {name!r} is implausibly large ({info.file_size} bytes)")
    data = zf.read(info)  # raises BadZipFile on a CRC mismatch (flipped bytes)
    fh = io.BytesIO(data)
    version = npformat.read_magic(fh)
    if version == (1, 0):
        shape, fortran, dtype = npformat.read_array_header_1_0(fh)
    else:
        shape, fortran, dtype = npformat.read_array_header_2_0(fh)
    if dtype.hasobject:
        raise CheckpointError(f"{path}: array {name!r} holds Python objects")
    need = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize if shape else dtype.itemsize
    if need != len(data) - fh.tell():
        raise CheckpointError(f"{path}: array {name!r} is truncated or padded ({len(data) - fh.tell()} bytes of data "
                              f"for shape {shape} {dtype})")
    fh.seek(0)
    return np.load(fh, allow_pickle=False)


#: No checkpoint array may be larger than this [bytes] (a crafted header cannot make load allocate more).
MAX_MEMBER_BYTES = 1 << 40


def load(path: str):
    """Read a checkpoint; returns ``(state, meta)``.

    Every array is read CRC-checked and must have its dtype and number of
    dimensions, the same number of replicas, and finite values; the counters
    must be non-negative and the random streams non-zero.  :func:`check_run`
    then checks it against the run it is to continue.

    Raises
    ------
    CheckpointError
        If the file is not a complete, valid esmc checkpoint (one line, naming the file and what is wrong).
    """
    path = os.fspath(path)
    try:
        size = os.path.getsize(path)
    except OSError as exc:
        raise CheckpointError(f"{path}: cannot read the checkpoint: {exc.strerror}") from None
    if size == 0:
        raise CheckpointError(f"{path} is an empty file, not an esmc checkpoint (remove it, or pass --overwrite)")
    try:
        with zipfile.ZipFile(path) as zf:
            meta_arr = _read_member(zf, "meta", path)
            if meta_arr.dtype.kind != "U" or meta_arr.ndim != 0:
                raise CheckpointError(f"{path}: 'meta' is not a JSON string")
            meta = json.loads(str(meta_arr))
            arrays = {f: _read_member(zf, f, path) for f in State.FIELDS}
    except CheckpointError:
        raise
    except MemoryError:
        raise CheckpointError(f"{path} is not a readable esmc checkpoint: an array is too large for memory") from None
    except Exception as exc:  # BadZipFile, bad npy headers, bad JSON, EOF, ...: never a traceback
        raise CheckpointError(
            f"{path} is not a readable esmc checkpoint ({type(exc).__name__}: {_one_line(exc)})"
        ) from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        fmt = meta.get("format") if isinstance(meta, dict) else None
        raise CheckpointError(f"{path}: unknown checkpoint format {fmt!r} (expected {FORMAT!r})")
    if not isinstance(meta.get("params"), dict):
        raise CheckpointError(f"{path}: the checkpoint's meta has no run parameters")
    wall = meta.get("wall_seconds", 0.0)
    if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not (math.isfinite(wall) and wall >= 0):
        raise CheckpointError(f"{path}: wall_seconds must be a finite number >= 0; got {wall!r}")
    R = None
    for f in State.FIELDS:
        a = arrays[f]
        if a.dtype != DTYPES[f]:
            raise CheckpointError(f"{path}: array {f!r} has dtype {a.dtype}, expected {np.dtype(DTYPES[f])}")
        if a.ndim != NDIMS[f]:
            raise CheckpointError(f"{path}: array {f!r} has {a.ndim} dimensions, expected {NDIMS[f]}")
        if R is None:
            R = a.shape[0]
        if a.shape[0] != R:
            raise CheckpointError(f"{path}: array {f!r} holds {a.shape[0]} replicas, 'U' holds {R}")
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            raise CheckpointError(f"{path}: array {f!r} holds non-finite values (NaN or inf)")
        arrays[f] = np.ascontiguousarray(a)
    if R < 1:
        raise CheckpointError(f"{path}: the checkpoint holds no replicas")
    if np.any(arrays["ist"] < 0):
        raise CheckpointError(f"{path}: negative counters in 'ist'")
    if np.any(np.all(arrays["rng"] == 0, axis=1)):
        raise CheckpointError(f"{path}: a random-number stream in 'rng' is all zero (invalid xoshiro state)")
    return State(**arrays), meta


def check_run(path: str, state: State, meta: dict, params: dict, system, nbins: int) -> None:
    """Check a loaded checkpoint against the run it is to continue (shapes, counters, parameters).

    Raises
    ------
    CheckpointError
        Naming the file and the first inconsistency.
    """
    from .layout import IS_NCAND, IS_NCOLL, IS_STEP, M_XX, M_ZZ, NIST, NSUM, NST, PR_W0, ST_LAM, n_series
    from .measure import recompute_sums

    if meta.get("params") != json.loads(sorted_json(params)):
        raise CheckpointError(
            f"checkpoint {path} belongs to a different run (parameters differ); "
            "remove it, pass --overwrite to start afresh, or run with the checkpoint's parameters"
        )
    R, N, s = int(params["replicas"]), int(system.N), int(system.s)
    want = {"U": (R, N, 3), "st": (R, NST), "ist": (R, NIST), "carry": (R, s, s), "wmax": (R, s, s),
            "sums": (R, s, NSUM), "rng": (R, 4), "series": (R, int(nbins), n_series(s))}
    for f, shape in want.items():
        got = getattr(state, f).shape
        if got != shape:
            raise CheckpointError(f"{path}: array {f!r} has shape {got}, the run needs {shape}")
    total = int(params["total_steps"])
    steps = state.ist[:, IS_STEP]
    if np.any(steps > total):
        raise CheckpointError(f"{path}: step counter {int(steps.max())} is past the run's end ({total} steps)")
    if np.any(state.ist[:, IS_NCOLL] > state.ist[:, IS_NCAND]):
        raise CheckpointError(f"{path}: more accepted collisions than candidates in 'ist'")
    if np.any(state.st[:, ST_LAM] <= 0):
        raise CheckpointError(f"{path}: the scale lambda in 'st' must be > 0")
    # the bounds are retuned to the partial temperatures: within 1e-4..1e4 of the start's (a crafted huge
    # bound would make the kernel draw astronomically many candidates per step)
    w0 = system.pair[:, :, PR_W0][None]
    if not np.all((state.wmax >= 1e-4 * w0) & (state.wmax <= 1e4 * w0)):
        raise CheckpointError(f"{path}: the bounds 'wmax' lie outside 1e-4..1e4 times their initial values")
    if np.any(state.carry < 0) or np.any(state.carry >= 1):
        raise CheckpointError(f"{path}: the candidate carries 'carry' must lie in [0, 1)")
    # the second-moment sums must be those of the velocities (recomputed exactly at every rebase and
    # updated at every collision in between: rounding of ~1e-13 relative; 1e-6 is far above it)
    fresh = np.zeros_like(state.sums)
    for r in range(R):
        recompute_sums(state.U[r], system.off, fresh[r])
    second = slice(M_XX, M_ZZ + 1)
    a, b = fresh[:, :, second].sum(axis=2), state.sums[:, :, second].sum(axis=2)
    if not (np.all(np.isfinite(a)) and np.all(a > 0) and np.allclose(a, b, rtol=1e-6, atol=0.0)):
        raise CheckpointError(f"{path}: the moment sums 'sums' do not match the velocities 'U'")
