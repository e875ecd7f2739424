"""Running a sweep's tasks: in this process, in a local process pool, or on a Dask cluster.

A sweep is a list of :class:`Task` objects.  Each task has a *key*, the hash
of everything its result depends on (:func:`runkit.keys.key_of`), and names a
function by import path that computes it.  :func:`run_tasks`

* skips every task whose result is already in the result store (so a
  restarted sweep resumes where it stopped),
* runs the others on the local cores in a process pool (the default), in the
  calling process (one worker or one task), or on a Dask distributed cluster
  (``scheduler="tcp://HOST:PORT"``, or ``dask_local=N`` to start a
  ``LocalCluster`` of N worker processes),
* writes each result, as it arrives, to the store (:class:`runkit.store.ResultStore`), and
* shows a tqdm progress bar (points done, ETA).

Results are written by the process that drives the sweep (the *client*), not
by the workers, so a Dask cluster needs no shared file system.

Threads.  Each task runs with ``threads_per_task`` Numba threads (1 in a
pool or on Dask, where the tasks themselves fill the cores; all threads in
the calling process).
"""

from __future__ import annotations

import dataclasses
import importlib
import os
import signal
import socket
import sys
import time
import warnings
from typing import Iterable

import numpy as np

from .keys import provenance
from .signals import check_interrupt, deferred_signals, interruptible
from .store import ResultStore, ResultWarning

__all__ = ["Task", "RunStats", "run_tasks", "execute", "DaskUnavailable", "SchedulerUnreachable",
           "DASK_CONNECT_TIMEOUT_S"]

#: Seconds to wait for a Dask scheduler to answer before giving up with one error line.
DASK_CONNECT_TIMEOUT_S = 10.0


class DaskUnavailable(ValueError):
    """``scheduler``/``dask_local`` was given but dask.distributed is not installed."""


class SchedulerUnreachable(ValueError):
    """No Dask scheduler answered at the given address within ``DASK_CONNECT_TIMEOUT_S`` (10 s)."""


@dataclasses.dataclass(frozen=True)
class Task:
    """One unit of work of a sweep.

    Attributes
    ----------
    key : str
        Hash of everything the result depends on (``key_of``); the file name.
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
        The keys of the sweep's tasks (for :meth:`runkit.store.ResultStore.discard`).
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
        threading.Thread(target=watch, name="runkit-parent-watch", daemon=True).start()


def _pool_init(threads, parent_pid=None):
    # spawned workers: warnings are printed once, not turned into errors by a parent's filter
    _die_with_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the driver, which stops the pool
    _set_threads(threads)



#: Where a local Dask cluster's scheduler serves its dashboard: a free port.  (``None`` is not "none":
#: the scheduler's HTTP server then tries 8787, and with another Dask process on it warns "Port 8787
#: is already in use", which stops a run under ``-W error``.)
LOCAL_DASHBOARD = ":0"


def _dask_client(scheduler, dask_local, install="pip install 'dask[distributed]'"):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise DaskUnavailable(
            f"--scheduler/--dask-local need dask.distributed, which is not installed: {install}"
        ) from None
    if scheduler is not None and dask_local is not None:
        raise ValueError("give either scheduler (an existing cluster) or dask_local (start one), not both")
    if dask_local is not None:
        if isinstance(dask_local, bool) or not isinstance(dask_local, (int, np.integer)) or dask_local < 1:
            raise ValueError(f"dask_local must be an integer >= 1 (workers); got {dask_local!r}")
        cluster = LocalCluster(n_workers=int(dask_local), threads_per_worker=1, processes=True,
                               dashboard_address=LOCAL_DASHBOARD, silence_logs=40)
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
    dask_install: str = "pip install 'dask[distributed]'",
) -> RunStats:
    """Compute every task whose result is not in ``store``; write each result as it finishes.

    Signals.  SIGTERM is handled like Ctrl-C while this runs (in the main thread, see
    :func:`runkit.signals.deferred_signals`): at the next safe point the pool's workers are stopped,
    finished results are kept, and ``Interrupted`` (a ``KeyboardInterrupt``) is
    raised; a task computed in this process is interrupted at once.  Pool workers also die with this process if it is
    killed outright (``_die_with_parent``).

    Parameters
    ----------
    tasks : iterable of Task
        Duplicated keys are run once.
    store : runkit.store.ResultStore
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
        Stored with every result (:func:`runkit.keys.provenance` by default).
    validate : callable, optional
        ``validate(task, result)`` raises ``ValueError`` (or any exception) if a result read
        back from ``store`` does not belong to ``task`` (wrong columns, lengths, ...).  Every
        finished file is read back before it is reused; one that cannot be read or fails this
        check counts as missing: a ``ResultWarning`` names the file and it is recomputed.
    dask_install : str
        How to install Dask, as the error of ``scheduler``/``dask_local`` without it says (the client's extra).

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
            client, cluster, stats.backend = _dask_client(scheduler, dask_local, dask_install)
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
