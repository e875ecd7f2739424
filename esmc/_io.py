"""Safe outputs for the command line: writability checked up front, one writer per file, strict booleans.

* :func:`check_writable` tries to create (and removes) a probe file where an
  output will go (:func:`runkit.files.probe_directory`, the probe every package
  uses), before anything is simulated, so that an unwritable place
  (``/proc/x.npz``, a directory, a path under a regular file, a read-only
  folder) is a one-line error at the start and not a traceback after the run.
* :class:`OutputLock` holds an exclusive ``fcntl.flock`` on ``PATH.lock`` while
  a run writes ``PATH``; a second writer is refused at once.  The kernel drops
  the lock when the process dies (even by ``kill -9``), so there are no stale
  locks to clean up by hand.
* :func:`strict_bool` reads true/false/yes/no/1/0 (any case) and nothing else
  (granvisc's shared :func:`granvisc.validate.strict_bool` where available).
"""

from __future__ import annotations

import contextlib
import errno
import os
from pathlib import Path

from runkit import files as _files

__all__ = ["OutputError", "check_writable", "OutputLock", "strict_bool", "one_line"]


class OutputError(_files.OutputError):
    """An output that cannot be written, or that another run is writing (a ValueError)."""


def one_line(text) -> str:
    """``text`` on one line (exception messages of libraries may hold newlines)."""
    return " ".join(str(text).split())


def _nearest_existing(directory: str) -> str:
    d = os.path.abspath(directory)
    while not os.path.exists(d):
        parent = os.path.dirname(d)
        if parent == d:
            break
        d = parent
    return d


def check_writable(path, what: str, *, create_dirs: bool = False) -> str:
    """Check that ``path`` can be written (atomically, through a temporary file next to it).

    Parameters
    ----------
    path : path-like
        The file that will be written.
    what : str
        What it is, for the message (e.g. ``"--out"``).
    create_dirs : bool
        Missing parent folders will be created when the file is written (then the
        nearest existing one must be a writable folder); otherwise the parent
        folder must exist.

    Returns
    -------
    str
        ``path`` as a string.

    Raises
    ------
    OutputError
        Naming ``what``, the path and the reason.
    """
    path = os.fspath(path)
    if not path:
        raise OutputError(f"{what}: empty file name")
    if os.path.isdir(path):
        raise OutputError(f"{what} {path} is a directory; give a file name")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        if os.path.exists(parent):
            raise OutputError(f"{what} {path}: {parent} is not a directory")
        if not create_dirs:
            raise OutputError(f"{what} {path}: the directory {parent} does not exist")
        base = _nearest_existing(parent)
        if not os.path.isdir(base):
            raise OutputError(f"{what} {path}: {base} is not a directory")
        parent = base
    try:
        _files.probe_directory(Path(parent), what, path)
    except _files.OutputError as exc:
        # the probe's OSError is the context of its OutputError: its reason, in this module's words
        cause = exc.__context__
        reason = (cause.strerror or str(cause)) if isinstance(cause, OSError) else str(exc)
        raise OutputError(f"{what} {path} cannot be written: {reason} ({parent})") from None
    if os.path.exists(path) and not os.access(path, os.W_OK) and os.geteuid() != 0:
        # os.replace over a read-only file works on POSIX, but the user meant to protect it
        raise OutputError(f"{what} {path} exists and is read-only")
    return path


class OutputLock:
    """Exclusive lock on ``PATH.lock`` for the writers of ``PATH`` (context manager).

    Raises
    ------
    OutputError
        If another process holds it (``kill -9``'ed holders release it).
    """

    def __init__(self, path, what: str):
        self.path = os.fspath(path) + ".lock"
        self.target = os.fspath(path)
        self.what = what
        self.fd = None

    def acquire(self):
        import fcntl

        for _ in range(20):  # bounded: a retry only follows a holder's unlink
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise OutputError(f"{self.what} {self.target}: cannot create the lock file {self.path}: "
                                  f"{exc.strerror}") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                holder = ""
                with contextlib.suppress(OSError, ValueError):
                    holder = os.pread(fd, 32, 0).decode().strip()
                os.close(fd)
                if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise OutputError(
                        f"{self.what} {self.target} is being written by another esmc process"
                        f"{f' (pid {holder})' if holder else ''}; wait for it or choose another file"
                    ) from None
                raise OutputError(f"{self.what} {self.target}: cannot lock {self.path}: {exc.strerror}") from None
            # the file may have been unlinked by the previous holder between open and flock
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except OSError:
                same = False
            if not same:
                os.close(fd)
                continue
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            self.fd = fd
            return self
        raise OutputError(f"{self.what} {self.target}: could not lock {self.path}")  # pragma: no cover

    def release(self):
        if self.fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)  # while holding the lock: a waiting opener sees the inode change
        os.close(self.fd)
        self.fd = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()
        return False


def strict_bool(value, name: str) -> bool:
    """``value`` as a bool (a bool, 0/1, or true/false, yes/no, on/off, 1/0 in any case), else ValueError naming ``name``.

    The one parser is granvisc's (:func:`granvisc.validate.strict_bool`); esmc's spec keys and
    flags read strings, so strings are accepted.
    """
    from granvisc.validate import strict_bool as shared

    return shared(value, name)
