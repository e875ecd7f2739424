"""Files: the one atomic writer and the output checks every package uses.

:func:`atomic_write` is how granvisc, esmc, the derivations' code generator, the
scripts and the benchmarks write files: a temporary file beside the target,
flushed and fsynced, renamed over it (:func:`os.replace`), removed on any
failure.  :func:`check_output_file` checks an output before any work is done.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

__all__ = ["OutputError", "atomic_open", "atomic_write", "atomic_write_text", "check_output_file", "output_target",
           "existing_ancestor", "probe_directory", "makedirs", "umask"]


class OutputError(ValueError):
    """An output path that cannot or must not be written (the message names it and says why)."""


def umask() -> int:
    """The process umask (read without changing it where /proc allows; else set and restored at once)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def output_target(path, label: str = "output") -> Path:
    """The regular file that writing ``path`` replaces: ``path`` itself, or a symlink's final target.

    Raises
    ------
    OutputError
        If ``path`` (or the symlink's target) exists and is a directory, a device, a FIFO
        or a socket: such a thing is never replaced by a file.
    """
    p = Path(path)
    if p.is_symlink():
        p = Path(os.path.realpath(p))  # write through the link (a dangling link: create its target)
    if p.exists() and not p.is_file():
        what = "a directory" if p.is_dir() else "not a regular file (a device, FIFO or socket)"
        shown = f"{path} (-> {p})" if str(p) != str(path) else str(path)
        raise OutputError(f"{label} {shown} is {what}; refusing to replace it with a file")
    return p


def existing_ancestor(p: Path) -> Path:
    q = p
    while not q.exists() and not q.is_symlink():
        if q.parent == q:
            break
        q = q.parent
    return q


def probe_directory(d: Path, label: str, shown) -> None:
    """Raise OutputError unless a file can be created (and removed) in the existing directory ``d``."""
    if not d.is_dir():
        raise OutputError(f"{label} {shown}: {d} is not a directory")
    try:
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".runkit-probe-", suffix=".tmp")
    except OSError as exc:
        raise OutputError(f"{label} {shown}: cannot create files in {d}: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        os.unlink(tmp)
    except OSError:  # pragma: no cover - created a moment ago
        pass


def makedirs(d: Path) -> None:
    """``mkdir -p`` that survives a concurrent remove of the same folder (another sweep's cleanup)."""
    for _ in range(20):
        try:
            d.mkdir(parents=True, exist_ok=True)
            return
        except FileExistsError:  # it existed at mkdir and was gone at the re-check: try again
            if d.exists() and not d.is_dir():
                raise OutputError(f"{d} exists and is not a directory") from None
            time.sleep(0.005)
    d.mkdir(parents=True, exist_ok=True)


def check_output_file(path, label: str = "output") -> Path:
    """Check, before any work, that ``path`` can be written as a file; returns the file that will be replaced.

    The path must be a new name or a regular file (or a symlink to one); its nearest
    existing ancestor must be a directory in which a file can be created.

    Raises
    ------
    OutputError
        Naming ``label``, the path and the reason.
    """
    target = output_target(path, label)
    probe_directory(existing_ancestor(target.parent), label, path)
    return target


@contextlib.contextmanager
def atomic_open(path, *, fsync_dir: bool = False):
    """Open ``path`` for an atomic binary write: ``with atomic_open(p) as fh: fh.write(...)``.

    The file object is a temporary file in the target's directory; on a normal exit of
    the block it is flushed, fsynced, given the mode a normal new file would get
    (``0o666 & ~umask``, or the mode of the file it replaces) and renamed over the target
    (:func:`os.replace`); on any exception it is removed and the target is untouched.  A
    symlink is written through (its target is replaced, the link kept); a directory,
    device, FIFO or socket is refused (:class:`OutputError`).  Missing parent directories
    are created.  With ``fsync_dir`` the directory is fsynced after the rename (the
    rename itself made durable).  For data that is streamed (large arrays) rather than
    held in memory; :func:`atomic_write` is this with one ``write``.
    """
    target = output_target(path)
    makedirs(target.parent)
    try:
        mode = target.stat().st_mode & 0o7777
    except FileNotFoundError:
        mode = 0o666 & ~umask()
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fchmod(fh.fileno(), mode)
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    if fsync_dir:
        try:
            dfd = os.open(target.parent, os.O_RDONLY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)
        except OSError:  # pragma: no cover - e.g. directories that cannot be opened
            pass


def atomic_write(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; the one writer of every file granvisc, esmc and the derivations produce.

    :func:`atomic_open` with one write: a temporary file beside the target, flushed,
    fsynced, renamed over it; on any failure removed and the target untouched.  Returns
    the file written.
    """
    with atomic_open(path) as fh:
        fh.write(data)
    return output_target(path)


def atomic_write_text(path, text: str) -> Path:
    """:func:`atomic_write` of ``text`` encoded as UTF-8."""
    return atomic_write(path, text.encode("utf-8"))
