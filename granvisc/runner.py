"""The sweep engine shared by ``granvisc sweep`` and ``esmc sweep``.

A sweep is a list of :class:`Task` objects.  Each task has a *key*, the hash
of everything its result depends on (parameters, settings, seed, package
version), and names a function by import path that computes it.  The engine

* skips every task whose result is already in the results directory (so a
  restarted sweep resumes where it stopped),
* runs the others on the local cores in a process pool (the default), in the
  calling process (one worker or one task), or on a Dask distributed cluster
  (``scheduler="tcp://HOST:PORT"``, or ``dask_local=N`` to start a
  ``LocalCluster`` of N worker processes),
* writes each result, as it arrives, to ``<results>/<key>.json`` (or
  ``.npz`` when it holds arrays) through a temporary file and
  :func:`os.replace`, so that a kill at any moment leaves only complete files,
* shows a tqdm progress bar (points done, ETA), and
* assembles the finished results into one tidy table (:func:`write_table`:
  CSV, and Parquet where :mod:`pyarrow` is installed), also written
  atomically.

Results are written by the process that drives the sweep (the *client*), not
by the workers, so a Dask cluster needs no shared file system.

Seeds.  :func:`derive_seed` turns the sweep seed and a point's key into the
point's seed (SHA-256, no state), so a point gets the same random numbers in
any order, on any backend, in a resumed sweep and in a sweep that contains
other points: local and Dask runs agree bit for bit.

Threads.  Each task runs with ``threads_per_task`` Numba threads (1 in a
pool or on Dask, where the tasks themselves fill the cores; all threads in
the calling process).
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import hashlib
import importlib
import io
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Iterable

import numpy as np

from runkit.canonical import canonical
from runkit.files import (OutputError, atomic_write, check_output_file, existing_ancestor, makedirs,  # noqa: F401
                          output_target, probe_directory)

__all__ = [
    "Task",
    "RunStats",
    "ResultStore",
    "canonical",
    "key_of",
    "derive_seed",
    "provenance",
    "git_revision",
    "run_tasks",
    "write_table",
    "DaskUnavailable",
    "SchedulerUnreachable",
    "ResultWarning",
    "OutputError",
    "Interrupted",
    "atomic_write",
    "check_output_file",
    "check_output_dir",
]

#: Version of the result-file layout; part of every key.
STORE_VERSION = 1


#: Seconds to wait for a Dask scheduler to answer before giving up with one error line.
DASK_CONNECT_TIMEOUT_S = 10.0


class DaskUnavailable(ValueError):
    """``scheduler``/``dask_local`` was given but dask.distributed is not installed."""


class ResultWarning(UserWarning):
    """A finished result file is damaged (unreadable, truncated, garbled) and is recomputed."""


class SchedulerUnreachable(ValueError):
    """No Dask scheduler answered at the given address within ``DASK_CONNECT_TIMEOUT_S`` (10 s)."""


# ------------------------------------------------------------------- keys
def key_of(obj, length: int = 20) -> str:
    """Hex SHA-256 of the canonical JSON of ``obj`` (first ``length`` digits)."""
    text = json.dumps({"store": STORE_VERSION, "item": canonical(obj)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:length]


def derive_seed(sweep_seed: int, key: str) -> int:
    """The seed of the point ``key`` in a sweep seeded with ``sweep_seed``, in [0, 2**63).

    A pure function of its arguments (SHA-256), so it does not depend on the
    order, the backend or the other points of the sweep.
    """
    if isinstance(sweep_seed, bool) or not isinstance(sweep_seed, (int, np.integer)) or not 0 <= sweep_seed < 2**63:
        raise ValueError(f"seed must be an integer in [0, 2**63); got {sweep_seed!r}")
    digest = hashlib.sha256(f"granvisc-sweep-seed:{int(sweep_seed)}:{key}".encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


# -------------------------------------------------------------- provenance
def git_revision(path=None) -> str:
    """``git`` revision of the checkout holding ``path`` (default: this package), ``+dirty`` if modified.

    ``"unknown"`` outside a git checkout (e.g. an installed wheel).
    """
    where = Path(path or __file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=where, capture_output=True, text=True,
                             timeout=10)
        if rev.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--"], cwd=where, capture_output=True, timeout=30)
        return rev.stdout.strip() + ("+dirty" if dirty.returncode == 1 else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(extra: dict | None = None) -> dict:
    """Package versions, git revision, Python version and host of the process that calls it."""
    from . import __version__

    out = {
        "granvisc_version": __version__,
        "git_revision": git_revision(),
        "python": ".".join(str(v) for v in sys.version_info[:3]),
        "numpy": np.__version__,
    }
    try:
        import numba

        out["numba"] = numba.__version__
    except ImportError:  # pragma: no cover - numba is a dependency
        pass
    out.update(extra or {})
    return out


# ------------------------------------------------------------------ tasks
@dataclasses.dataclass(frozen=True)
class Task:
    """One unit of work of a sweep.

    Attributes
    ----------
    key : str
        Hash of everything the result depends on (:func:`key_of`); the file name.
    func : str
        ``"package.module:function"``; called as ``function(**args)`` in a worker,
        it returns a dict of JSON-able values and/or numpy arrays.
    args : dict
        Keyword arguments (picklable).
    cost : float
        Relative cost estimate; expensive tasks are started first.
    weight : float
        Points this task stands for (the progress bar counts points; a block of
        the replicas of a point is a fraction of one).
    """

    key: str
    func: str
    args: dict
    cost: float = 1.0
    weight: float = 1


@dataclasses.dataclass
class RunStats:
    """What :func:`run_tasks` did.

    Attributes
    ----------
    total, reused, computed : int
        Tasks in the sweep, found finished in the results directory, computed now.
    wall_seconds : float
        Wall time of :func:`run_tasks` [s].
    task_seconds : float
        Sum of the wall times of the tasks computed now [s].
    backend : str
        ``"inline"``, ``"pool(N)"`` or ``"dask(<address>)"``.
    recomputed : int
        Result files found damaged (unreadable or not a result) and computed again.
    keys : list of str
        The keys of the sweep's tasks (for :meth:`ResultStore.discard`).
    """

    total: int
    reused: int
    computed: int
    wall_seconds: float
    task_seconds: float
    backend: str
    recomputed: int = 0
    keys: list = dataclasses.field(default_factory=list)


def _resolve(path: str):
    module, _, name = path.partition(":")
    if not module or not name:
        raise ValueError(f"task function must be 'module:function'; got {path!r}")
    return getattr(importlib.import_module(module), name)


def _set_threads(threads):
    if threads is None:
        return
    try:
        import numba

        numba.set_num_threads(max(1, min(int(threads), int(numba.config.NUMBA_NUM_THREADS))))
    except ImportError:  # pragma: no cover
        pass


def execute(func: str, args: dict, threads=None):
    """Run one task (in a worker): returns ``(result, meta)``, meta = wall time, host, pid."""
    _set_threads(threads)
    t0 = time.perf_counter()
    result = _resolve(func)(**args)
    meta = {"task_seconds": time.perf_counter() - t0, "host": socket.gethostname(), "pid": os.getpid()}
    return result, meta


def _die_with_parent(parent_pid):
    """Make this worker process end when the process that drives the sweep ends (even by kill -9).

    Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)``; everywhere: a daemon thread that polls the
    parent's pid once a second (the fallback, and the check for a parent that died before
    the prctl call).
    """
    import threading

    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            PR_SET_PDEATHSIG = 1
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no libc prctl
            pass
    if parent_pid is not None and os.getppid() != parent_pid:
        os._exit(1)

    def watch():
        while True:
            time.sleep(1.0)
            if os.getppid() != parent_pid:
                os._exit(1)

    if parent_pid is not None:
        threading.Thread(target=watch, name="granvisc-parent-watch", daemon=True).start()


def _pool_init(threads, parent_pid=None):
    # spawned workers: warnings are printed once, not turned into errors by a parent's filter
    _die_with_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the driver, which stops the pool
    _set_threads(threads)


# ------------------------------------------------------------------ files
class Interrupted(KeyboardInterrupt):
    """A sweep stopped by SIGINT (Ctrl-C) or SIGTERM; ``signum`` says which.  Finished blocks are kept."""

    def __init__(self, signum=None):
        super().__init__(signum)
        self.signum = signum


def check_output_dir(path, label: str = "results folder") -> Path:
    """Check, before any work, that ``path`` can serve as a results folder (see :meth:`ResultStore.claim`)."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise OutputError(f"{label} {path} exists and is not a directory")
    ResultStore(p).check_owner()
    probe_directory(p if p.is_dir() else existing_ancestor(p), label, path)
    return p


_atomic_write = atomic_write  # the name used before

#: Name of the file that marks a directory as a results folder created (owned) by granvisc.
MARKER = ".granvisc-results"
_KEY_FILE = re.compile(r"^[0-9a-f]{8,64}\.(json|npz)$")
#: temporary files of atomic_write in a results folder: of a block file, or of the marker (another
#: writer claiming the same folder at this moment)
_TMP_FILE = re.compile(r"^\.([0-9a-f]{8,64}\.(json|npz)|\.granvisc-results)\..*\.tmp$")


class ResultStore:
    """Finished task results, one file per key, in a directory the store owns.

    A result is a dict; if it holds numpy arrays it is stored as
    ``<key>.npz`` (arrays, plus the other items as JSON in ``__json__``),
    otherwise as ``<key>.json``.  Files are written atomically.  A file that cannot
    be read, or whose content is not a result (truncated, empty, garbled, crafted),
    counts as missing: :func:`run_tasks` warns, naming the file, and recomputes it.

    Ownership.  The directory is marked by a file ``.granvisc-results`` when the
    store creates it or adopts an empty one (:meth:`claim`); a non-empty directory
    without the marker (other than one holding nothing but result files) is
    refused, and :meth:`discard` deletes only result files of the store's own
    naming, never anything else.
    """

    def __init__(self, directory):
        self.directory = Path(directory)

    def _paths(self, key):
        return self.directory / f"{key}.json", self.directory / f"{key}.npz"

    # ------------------------------------------------------------ ownership
    def _foreign_entries(self) -> list:
        return sorted(p.name for p in self.directory.iterdir()
                      if not (p.name == MARKER or _KEY_FILE.match(p.name) or _TMP_FILE.match(p.name)))

    def check_owner(self) -> None:
        """Raise :class:`OutputError` unless the directory is absent, empty, marked, or holds only result files."""
        d = self.directory
        if d.is_symlink() or (d.exists() and not d.is_dir()):
            if not d.is_dir():
                raise OutputError(f"results folder {d} exists and is not a directory")
        if not d.is_dir() or (d / MARKER).is_file():
            return
        foreign = self._foreign_entries()
        if foreign:
            shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
            raise OutputError(
                f"results folder {d} is not empty and was not created by granvisc (no {MARKER} marker; it holds "
                f"{shown}); give a new or empty folder, nothing in it is touched")

    def claim(self) -> None:
        """Create the directory (and parents) and mark it as the store's, after :meth:`check_owner`."""
        self.check_owner()
        try:
            makedirs(self.directory)
            if not (self.directory / MARKER).is_file():
                atomic_write(self.directory / MARKER, b"granvisc results folder: per-block sweep results; "
                                                      b"safe to delete\n")
        except OSError as exc:
            raise OutputError(f"results folder {self.directory}: {exc.strerror or exc}") from None

    def discard(self, keys=None) -> None:
        """Delete the result files of ``keys`` (default: every result file) and stale temporary files.

        Then the marker and the directory itself, if nothing else is left in it.  Files
        the store did not write (other names) are never touched.  Only for a marked folder.
        """
        d = self.directory
        if not d.is_dir() or not (d / MARKER).is_file():
            return
        wanted = None if keys is None else {f"{k}.json" for k in keys} | {f"{k}.npz" for k in keys}
        for p in d.iterdir():
            own = _KEY_FILE.match(p.name) and (wanted is None or p.name in wanted)
            if (own or _TMP_FILE.match(p.name)) and p.is_file() and not p.is_symlink():
                try:
                    p.unlink()
                except OSError:
                    pass
        try:
            if [p.name for p in d.iterdir()] == [MARKER]:
                (d / MARKER).unlink()
                d.rmdir()
        except OSError:  # another writer, or a file appeared: leave it
            pass

    # -------------------------------------------------------------- results
    def has(self, key) -> bool:
        j, z = self._paths(key)
        return j.is_file() or z.is_file()

    def keys(self) -> set:
        if not self.directory.is_dir():
            return set()
        # regular files only: a FIFO, device or directory of a result's name is not a result (and a FIFO
        # would block the reader forever)
        return {p.stem for p in self.directory.iterdir()
                if p.suffix in (".json", ".npz") and not p.name.startswith(".") and p.is_file()}

    def file_of(self, key) -> Path:
        j, z = self._paths(key)
        return z if z.exists() else j

    def save(self, key, result: dict, meta: dict | None = None) -> None:
        arrays = {k: v for k, v in result.items() if isinstance(v, np.ndarray)}
        rest = {k: v for k, v in result.items() if k not in arrays}
        doc = {"result": rest, "meta": meta or {}}
        j, z = self._paths(key)
        if arrays:
            buf = io.BytesIO()
            np.savez(buf, __json__=np.array(json.dumps(doc)), **arrays)
            path, data, other = z, buf.getvalue(), j
        else:
            path, data, other = j, json.dumps(doc, indent=1).encode(), z
        for attempt in range(3):
            if not (self.directory / MARKER).is_file():  # removed by another sweep's cleanup: still ours
                self.claim()
            try:
                atomic_write(path, data)
                break
            except FileNotFoundError:  # the folder vanished between claim and write (another sweep's cleanup)
                if attempt == 2:
                    raise
        if other.is_file() and not other.is_symlink():  # a corrupt file of the other form would shadow this one
            try:
                other.unlink()
            except OSError:
                pass

    def load(self, key):
        """``(result, meta)`` of ``key``; raises ``KeyError`` if absent, unreadable or not a result."""
        j, z = self._paths(key)
        try:
            if z.is_file():
                # opened here, not by np.load: it leaks its handle on a file that is not a zip (empty, truncated)
                with open(z, "rb") as fh:
                    f = np.load(fh, allow_pickle=False)
                    if not isinstance(f, np.lib.npyio.NpzFile):
                        raise ValueError("not an .npz archive")
                    with f:
                        doc = json.loads(str(f["__json__"]))
                        if not isinstance(doc, dict) or not isinstance(doc.get("result"), dict):
                            raise ValueError("not a result document")
                        result = dict(doc["result"])
                        result.update({k: np.array(f[k]) for k in f.files if k != "__json__"})
            elif j.is_file():
                with open(j, "rb") as fh:
                    doc = json.loads(fh.read().decode("utf-8"))
                if not isinstance(doc, dict) or not isinstance(doc.get("result"), dict):
                    raise ValueError("not a result document")
                result = doc["result"]
            else:
                raise FileNotFoundError(f"no regular file {j.name}")
            meta = doc.get("meta", {})
            if not isinstance(meta, dict):
                raise ValueError("meta is not a table")
            return result, meta
        except Exception as exc:  # noqa: BLE001 - any damage to a file (zip, JSON, UTF-8, ...) means "missing"
            raise KeyError(f"no readable result for {key} in {self.directory}: {type(exc).__name__}: {exc}") from None


# ---------------------------------------------------------------- running
def _dask_client(scheduler, dask_local):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise DaskUnavailable(
            "--scheduler/--dask-local need dask.distributed, which is not installed: "
            "pip install 'granvisc[dask]'"
        ) from None
    if scheduler is not None and dask_local is not None:
        raise ValueError("give either scheduler (an existing cluster) or dask_local (start one), not both")
    if dask_local is not None:
        if isinstance(dask_local, bool) or not isinstance(dask_local, (int, np.integer)) or dask_local < 1:
            raise ValueError(f"dask_local must be an integer >= 1 (workers); got {dask_local!r}")
        cluster = LocalCluster(n_workers=int(dask_local), threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        return Client(cluster), cluster, f"dask(LocalCluster, {int(dask_local)} workers)"
    if not isinstance(scheduler, str) or not scheduler:
        raise ValueError(f"scheduler must be an address such as tcp://HOST:PORT; got {scheduler!r}")
    try:
        client = Client(scheduler, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SchedulerUnreachable(
            f"cannot connect to the Dask scheduler at {scheduler} within {DASK_CONNECT_TIMEOUT_S:g} s "
            f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else 'no reply'})") from None
    return client, None, f"dask({scheduler})"


def run_tasks(
    tasks: Iterable[Task],
    store: ResultStore,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    dask_local: int | None = None,
    progress: bool = True,
    desc: str = "sweep",
    provenance_info: dict | None = None,
    validate=None,
) -> RunStats:
    """Compute every task whose result is not in ``store``; write each result as it finishes.

    Signals.  SIGTERM is handled like Ctrl-C while this runs (in the main thread, see
    ``deferred_signals``): at the next safe point the pool's workers are stopped,
    finished results are kept, and :class:`Interrupted` (a ``KeyboardInterrupt``) is
    raised; a task computed in this process is interrupted at once.  Pool workers also die with this process if it is
    killed outright (``_die_with_parent``).

    Parameters
    ----------
    tasks : iterable of Task
        Duplicated keys are run once.
    store : ResultStore
    workers : int, optional
        Local worker processes (default: all cores).  1: run in this process.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://HOST:PORT``): run there.
    dask_local : int, optional
        Start a Dask ``LocalCluster`` with this many single-threaded worker processes.
    progress : bool or None
        Show a tqdm progress bar (points done, ETA); ``None``: only if stderr is a terminal.
    desc : str
        Label of the progress bar.
    provenance_info : dict, optional
        Stored with every result (:func:`provenance` by default).
    validate : callable, optional
        ``validate(task, result)`` raises ``ValueError`` (or any exception) if a result read
        back from ``store`` does not belong to ``task`` (wrong columns, lengths, ...).  Every
        finished file is read back before it is reused; one that cannot be read or fails this
        check counts as missing: a :class:`ResultWarning` names the file and it is recomputed.

    Returns
    -------
    RunStats

    Raises
    ------
    ValueError
        For bad ``workers``/``scheduler``/``dask_local``; :class:`DaskUnavailable`
        when Dask is asked for but not installed.
    Exception
        The first exception raised by a task (the results finished before it are kept).
    """
    from tqdm import tqdm

    t_start = time.perf_counter()
    unique = {}
    for t in tasks:
        unique.setdefault(t.key, t)
    tasks = list(unique.values())
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1; got {workers!r}")
    store.claim()
    done = store.keys()
    recomputed = 0
    for t in tasks:
        if t.key not in done:
            continue
        try:
            result, _ = store.load(t.key)
            if validate is not None:
                validate(t, result)
        except Exception as exc:  # noqa: BLE001 - a damaged block of any kind is recomputed
            done.discard(t.key)
            recomputed += 1
            reason = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
            warnings.warn(f"damaged result file {store.file_of(t.key)} counts as missing and is recomputed "
                          f"({reason})", ResultWarning, stacklevel=2)
    pending = [t for t in tasks if t.key not in done]
    pending.sort(key=lambda t: -t.cost)
    reused = len(tasks) - len(pending)
    prov = provenance() if provenance_info is None else provenance_info
    total_w = sum(t.weight for t in tasks)
    bar = tqdm(total=total_w, initial=total_w - sum(t.weight for t in pending), desc=desc, unit="point",
               disable=None if progress is None else not progress, dynamic_ncols=True, smoothing=0.1)
    stats = RunStats(total=len(tasks), reused=reused, computed=0, wall_seconds=0.0, task_seconds=0.0, backend="none",
                     recomputed=recomputed, keys=[t.key for t in tasks])

    def record(task, result, meta):
        store.save(task.key, result, {**prov, **meta})
        stats.computed += 1
        stats.task_seconds += float(meta.get("task_seconds", 0.0))
        bar.update(task.weight)

    guard = deferred_signals()
    guard.__enter__()
    try:
        if not pending:
            stats.backend = "none (all finished)"
        elif scheduler is not None or dask_local is not None:
            client, cluster, stats.backend = _dask_client(scheduler, dask_local)
            try:
                from dask.distributed import as_completed

                futures = {}
                for t in pending:
                    f = client.submit(execute, t.func, t.args, 1, key=f"{desc}-{t.key}", pure=False, priority=t.cost)
                    futures[f] = t
                for f in as_completed(list(futures)):
                    result, meta = f.result()
                    record(futures[f], result, meta)
                    check_interrupt()
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
        else:
            n = (os.cpu_count() or 1) if workers is None else int(workers)
            n = min(n, len(pending))
            if n <= 1:
                stats.backend = "inline"
                for t in pending:
                    with interruptible():  # a signal stops the task itself (it may run for minutes)
                        result, meta = execute(t.func, t.args, None)
                    record(t, result, meta)
                    check_interrupt()
            else:
                import concurrent.futures as cf
                import multiprocessing as mp

                stats.backend = f"pool({n})"
                ctx = mp.get_context("spawn")  # no fork of a process that may hold Numba/OpenMP threads
                pool = cf.ProcessPoolExecutor(max_workers=n, mp_context=ctx, initializer=_pool_init,
                                              initargs=(1, os.getpid()))
                try:
                    futures = {pool.submit(execute, t.func, t.args, 1): t for t in pending}
                    waiting = set(futures)
                    while waiting:  # short waits: a signal (flagged by its handler) is seen within 0.2 s
                        done_now, waiting = cf.wait(waiting, timeout=0.2, return_when=cf.FIRST_COMPLETED)
                        for f in done_now:
                            result, meta = f.result()
                            record(futures[f], result, meta)
                        check_interrupt()
                except BaseException:
                    # interrupted or a task failed: keep what finished, do not wait for the rest
                    procs = list(getattr(pool, "_processes", {}).values())
                    pool.shutdown(wait=False, cancel_futures=True)
                    for proc in procs:  # the running tasks' results would be lost anyway
                        proc.terminate()
                    for proc in procs:
                        proc.join(timeout=5)
                        if proc.is_alive():
                            proc.kill()
                    raise
                pool.shutdown(wait=True)
        check_interrupt()
    finally:
        guard.__exit__(None, None, None)
        bar.close()
        stats.wall_seconds = time.perf_counter() - t_start
    return stats


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


# Signals while a sweep runs.  Raising from a signal handler at an arbitrary moment can land in a
# finalizer (ZipFile.__del__: "Exception ignored ... KeyboardInterrupt" on stderr) or in the middle
# of writing a result; so SIGINT and SIGTERM only set a flag, and the sweep raises Interrupted at
# safe points (check_interrupt: between results, every 0.2 s while waiting).  Inside
# ``interruptible()`` (a task computed in this process) and on a second signal they raise at once.
_signal_state = {"pending": None, "now": False, "depth": 0}


def _flag_signal(signum, frame):
    if _signal_state["now"] or _signal_state["pending"] is not None:
        _signal_state["pending"] = None
        raise Interrupted(signum)
    _signal_state["pending"] = signum


def check_interrupt() -> None:
    """Raise :class:`Interrupted` if SIGINT/SIGTERM arrived since the last check (see ``deferred_signals``)."""
    signum = _signal_state["pending"]
    if signum is not None:
        _signal_state["pending"] = None
        raise Interrupted(signum)


@contextlib.contextmanager
def interruptible():
    """Within a :func:`deferred_signals` block: let a signal raise at once (for long computations)."""
    was = _signal_state["now"]
    _signal_state["now"] = True
    try:
        check_interrupt()
        yield
    finally:
        _signal_state["now"] = was


@contextlib.contextmanager
def deferred_signals():
    """SIGINT and SIGTERM set a flag that :func:`check_interrupt` turns into :class:`Interrupted`.

    Main thread only (elsewhere a no-op); nests; restores the previous handlers on exit.
    """
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    try:
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, _flag_signal)
    except (ValueError, OSError):  # pragma: no cover
        pass
    _signal_state["depth"] += 1
    try:
        yield
    finally:
        _signal_state["depth"] -= 1
        for sig, h in previous.items():
            try:
                signal.signal(sig, h)
            except (ValueError, OSError):  # pragma: no cover
                pass
        if _signal_state["depth"] == 0 and not any(h is _flag_signal for h in previous.values()):
            pending = _signal_state["pending"]
            _signal_state["pending"] = None
            if pending is not None:  # arrived after the last check: deliver it now
                raise Interrupted(pending)


def _install_sigterm():
    """SIGTERM -> :class:`Interrupted` (like Ctrl-C) in the main thread; returns the previous handler."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    try:
        return signal.signal(signal.SIGTERM, _raise_interrupted)
    except (ValueError, OSError):  # pragma: no cover
        return None


def _restore_sigterm(previous):
    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous)
        except (ValueError, OSError):  # pragma: no cover
            pass


# ------------------------------------------------------------------ table
def _cell(v):
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, np.integer):
        return str(int(v))
    return str(v)


def _column_text(col) -> list:
    """A column as CSV cell strings; floats in their shortest round-trip form."""
    a = np.asarray(col) if not isinstance(col, np.ndarray) else col
    if a.dtype.kind == "f":
        return list(map(repr, a.astype(float).tolist()))  # shortest round-trip text: float(text) == value
    if a.dtype.kind in "iu":
        return list(map(str, a.tolist()))
    if a.dtype.kind == "b":
        return ["True" if v else "False" for v in a.tolist()]
    return [v if type(v) is str else _cell(v) for v in (col.tolist() if isinstance(col, np.ndarray) else col)]


def write_table(table: dict, path, *, parquet: bool | None = None, header: Iterable[str] = ()) -> list[Path]:
    """Write a dict of equal-length columns as CSV (and Parquet), atomically.

    Parameters
    ----------
    table : dict
        Column name -> 1-d sequence.
    path : path-like
        The CSV file.  The Parquet file is the same name with ``.parquet``.
    parquet : bool, optional
        ``None`` (default): also write Parquet if :mod:`pyarrow` is importable;
        ``True``: require it; ``False``: CSV only.
    header : iterable of str
        Comment lines written before the CSV header, each prefixed with ``#`` and a space.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    path = Path(path)
    if path.suffix.lower() == ".parquet" and (parquet is None or parquet):
        raise OutputError(f"output {path}: give the CSV name (e.g. {path.with_suffix('.csv').name}); the Parquet "
                          "file is written beside it, and would overwrite the CSV of this name")
    cols = list(table)
    if not cols:
        raise ValueError("table has no columns")
    n = len(table[cols[0]])
    for c in cols:
        if len(table[c]) != n:
            raise ValueError(f"column {c!r} has {len(table[c])} rows, expected {n}")
    buf = io.StringIO(newline="")
    for line in header:
        buf.write(f"# {line}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    w.writerows(zip(*[_column_text(table[c]) for c in cols]))
    _atomic_write(path, buf.getvalue().encode())
    written = [path]
    if parquet is None or parquet:
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            if parquet:
                raise ValueError("parquet=True needs pyarrow: pip install 'granvisc[dask]'") from None
            return written
        arrays = {}
        for c in cols:
            col = table[c]
            if isinstance(col, np.ndarray) and col.dtype != object:
                arrays[c] = pa.array(col)
            else:
                arrays[c] = pa.array([None if v is None else (v.item() if isinstance(v, np.generic) else v) for v in col])
        meta = {b"comments": "\n".join(header).encode()} if header else None
        t = pa.table(arrays, metadata=meta)
        pq_path = path.with_suffix(".parquet")
        sink = pa.BufferOutputStream()
        pq.write_table(t, sink)
        _atomic_write(pq_path, sink.getvalue().to_pybytes())
        written.append(pq_path)
    return written
