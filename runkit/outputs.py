"""Outputs of a request: planned and checked before any work, replaced only when they are the request's own.

The one rule of every command of the clients (their sweeps, runs and data scripts): an existing file or folder is replaced only when it is this same request's
own output (a rerun or a resume of the same request), or with ``--overwrite``.  Otherwise
the request is refused with one line naming the path and the flag, before the first block
is computed, so that a refusal costs nothing and nothing is half-written.

* :func:`check_path` refuses, one line each, a symlink loop, a dangling symlink, a folder
  where a file is wanted, a file where a folder is wanted, a path under a file, a place
  where nothing can be created.
* :func:`plan` checks every output of a request together: each path (:func:`check_path`),
  that no two are the same path and none lies under another's file, that each table format can be
  written (Parquet needs pyarrow), and that no existing file is replaced unless it carries
  this request's key (:func:`stored_key`) or ``overwrite`` is given.
* The key is the provenance marker a table carries: a ``# runkit-request: KEY`` comment
  line of a commented CSV file, the last column ``request_key`` of a plain one, the ``runkit_request`` entry of a Parquet file's metadata
  (:mod:`runkit.tables` writes both).  :func:`request_key` makes it from the canonical form
  of what the request asked for (:func:`runkit.keys.key_of`).
* :class:`OnDisk` records what a request has on disk as it goes, so that the message after
  SIGINT/SIGTERM tells the truth: a complete table, or the finished blocks kept and the
  exact command that resumes.
"""

from __future__ import annotations

import dataclasses
import errno
import os
import shlex
from pathlib import Path

from .files import OutputError, existing_ancestor, probe_directory
from .keys import key_of

__all__ = ["OVERWRITE", "KEY_LINE", "KEY_COLUMN", "PARQUET_KEY", "Output", "check_path", "plan", "stored_key", "request_key",
           "table_format", "OnDisk", "command_line"]

#: The flag that lets a request replace an existing output that is not its own.
OVERWRITE = "--overwrite"
#: The comment line (after ``# ``) of a CSV table that names the request that wrote it.
KEY_LINE = "runkit-request: "
#: The last column of a CSV table without comment lines: the key of the request that wrote it.
KEY_COLUMN = "request_key"
#: The Parquet metadata entry that names the request that wrote the table.
PARQUET_KEY = b"runkit_request"
#: How much of a CSV file's head is read for its key line [bytes] (the ``#`` header precedes the data).
_HEAD_BYTES = 1 << 16


@dataclasses.dataclass(frozen=True)
class Output:
    """One output of a request.

    Attributes
    ----------
    path : pathlib.Path
    flag : str
        How the user names it (``--out``, ``--results``): the messages say it.
    kind : {"file", "folder"}
        A table or other file (replaced atomically), or a folder the request owns (a results folder).
    table : bool
        A table of :mod:`runkit.tables` (its format from the suffix; it carries the request's key).
    """

    path: Path
    flag: str
    kind: str = "file"
    table: bool = False


def request_key(request: dict) -> str:
    """The key of a request: :func:`runkit.keys.key_of` of the canonical form of what it asked for."""
    return key_of({"request": request})


def command_line(program: str, argv) -> str:
    """The exact command line (shell-quoted) that repeats a request: what a resume message shows."""
    return shlex.join([program, *[os.fspath(a) for a in argv]])


def table_format(path) -> str:
    """``"parquet"`` for a ``.parquet`` name, else ``"csv"`` (the suffix of a table's name picks its format)."""
    return "parquet" if Path(path).suffix.lower() == ".parquet" else "csv"


def _stat_error(path, flag, exc: OSError) -> OutputError:
    if exc.errno == errno.ELOOP:
        return OutputError(f"{flag} {path} is a symlink loop; remove the link or give another path")
    if exc.errno == errno.ENOTDIR:
        return OutputError(f"{flag} {path}: a part of the path is a file, not a folder")
    if exc.errno == errno.ENAMETOOLONG:
        return OutputError(f"{flag} {path}: the name is too long")
    return OutputError(f"{flag} {path}: {exc.strerror or exc}")


def check_path(path, flag: str = "output", kind: str = "file") -> Path:
    """Check, before any work, that ``path`` can be written as a ``kind`` ("file" or "folder"); returns it.

    Raises
    ------
    OutputError
        One line naming ``flag`` and the path: an empty name, a symlink loop (of the path or
        of a folder above it), a dangling symlink, a folder where a file is wanted, a file
        (or a device, FIFO, socket) where a folder is wanted, a path under a file, a place
        where no file can be created.
    """
    if kind not in ("file", "folder"):
        raise ValueError(f"kind must be 'file' or 'folder'; got {kind!r}")
    text = os.fspath(path)
    if not text:
        raise OutputError(f"{flag}: empty path; give a {kind} name")
    p = Path(text)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        st = None
        if os.path.islink(p):
            raise OutputError(f"{flag} {path} is a dangling symlink (-> {os.readlink(p)}); remove it or give "
                              "another path") from None
    except OSError as exc:
        raise _stat_error(path, flag, exc) from None
    if st is not None:
        import stat as _stat

        if kind == "file" and _stat.S_ISDIR(st.st_mode):
            raise OutputError(f"{flag} {path} is a folder; give a file name")
        if kind == "file" and not _stat.S_ISREG(st.st_mode):
            raise OutputError(f"{flag} {path} is not a regular file (a device, FIFO or socket); give a file name")
        if kind == "folder" and not _stat.S_ISDIR(st.st_mode):
            raise OutputError(f"{flag} {path} is a file; give a folder name")
        if kind == "folder":
            probe_directory(Path(os.path.realpath(p)), flag, path)
            return p
    # the folder it goes in: the nearest ancestor that exists must be a folder one can create files in
    parent = Path(os.path.realpath(p)).parent if st is not None else p.absolute().parent
    for q in [parent, *parent.parents]:
        try:
            os.stat(q)
        except FileNotFoundError:
            if os.path.islink(q):
                raise OutputError(f"{flag} {path}: {q} is a dangling symlink; remove it or give another path") from None
            continue
        except OSError as exc:
            raise _stat_error(path, flag, exc) from None
        if not q.is_dir():
            raise OutputError(f"{flag} {path}: {q} is a file, not a folder")
        break
    probe_directory(existing_ancestor(parent), flag, path)
    return p


def stored_key(path) -> str | None:
    """The request key an existing table carries (``None``: none, or not a table of :mod:`runkit.tables`)."""
    p = Path(path)
    if table_format(p) == "parquet":
        try:
            import pyarrow.parquet as pq

            meta = pq.read_schema(p).metadata or {}
        except Exception:  # noqa: BLE001 - no pyarrow, or not a Parquet file: not a table of ours
            return None
        v = meta.get(PARQUET_KEY)
        return v.decode("utf-8", "replace") if v else None
    try:
        with open(p, "rb") as fh:
            head = fh.read(_HEAD_BYTES).decode("utf-8", "replace")
    except OSError:
        return None
    lines = head.splitlines()
    rows = [ln for ln in lines if not ln.startswith("#")]
    for line in lines:
        if not line.startswith("#"):
            break
        body = line[1:].strip()
        if body.startswith(KEY_LINE.strip()):
            return body[len(KEY_LINE.strip()):].strip() or None
    if len(rows) >= 2:  # a plain table: the key is its last column's value
        import csv

        header, first = next(csv.reader([rows[0]])), next(csv.reader([rows[1]]), [])
        if header and header[-1] == KEY_COLUMN and len(first) == len(header):
            return first[-1] or None
    return None


def _where(p: Path) -> Path:
    """The absolute path ``p`` names, through the links that exist."""
    return Path(os.path.realpath(p))


def plan(outputs, *, key: str | None = None, overwrite: bool = False, flag: str = OVERWRITE,
         install: str = "pip install pyarrow") -> list:
    """Check every output of a request together, before any work; returns them (:class:`Output`).

    Parameters
    ----------
    outputs : iterable of Output
    key : str, optional
        This request's key (:func:`request_key`); an existing table that carries it is the
        request's own output (a rerun) and may be replaced.
    overwrite : bool
        Existing files may be replaced (the user said ``flag``).
    flag : str
        The overwrite flag, as the messages name it.
    install : str
        How to install pyarrow (a ``.parquet`` table without it is refused here).

    Raises
    ------
    OutputError
        One line naming the path and what to do: a bad path (:func:`check_path`), two
        outputs on the same path or one under the other (a file), a Parquet table
        without pyarrow, an existing file that is not this request's own output (without
        ``overwrite``).  Folders are not replaced: a results folder is checked by its store.
    """
    outs = list(outputs)
    for o in outs:
        check_path(o.path, o.flag, o.kind)
    where = [(_where(o.path), o) for o in outs]
    for i, (a, oa) in enumerate(where):
        for b, ob in where[i + 1:]:
            if a == b:
                raise OutputError(f"{oa.flag} {oa.path} and {ob.flag} {ob.path} are the same path; give two names")
            for (x, ox), (y, oy) in (((a, oa), (b, ob)), ((b, ob), (a, oa))):
                if oy.kind == "file" and y in x.parents:  # (a file inside a results folder is fine: never touched)
                    raise OutputError(f"{ox.flag} {ox.path} is under {oy.flag} {oy.path}, which is a file; give a "
                                      "path outside it")
    for o in outs:
        if o.table and table_format(o.path) == "parquet":
            try:
                import pyarrow  # noqa: F401
                import pyarrow.parquet  # noqa: F401
            except ImportError:
                raise OutputError(f"{o.flag} {o.path}: a .parquet table needs pyarrow ({install}); or give a "
                                  ".csv name") from None
    if not overwrite:
        for o in outs:
            if o.kind != "file" or not os.path.lexists(o.path):
                continue
            if o.table and key is not None and stored_key(o.path) == key:
                continue  # this request's own table: a rerun replaces it with the same content
            raise OutputError(f"{o.flag} {o.path} exists and is not this request's output: pass {flag} to replace "
                              "it, or give another path")
    return outs


@dataclasses.dataclass
class OnDisk:
    """What a request has on disk so far: the message after SIGINT/SIGTERM is made from it (:meth:`message`).

    Attributes
    ----------
    command : str
        The exact command that repeats (resumes) the request (:func:`command_line`).
    results : pathlib.Path, optional
        The folder of the finished blocks, while they are kept there.
    blocks : callable, optional
        ``blocks() -> int``: how many finished blocks are in ``results`` now.
    tables : list of pathlib.Path
        The complete tables written (each atomically: complete or absent).
    blocks_removed : bool
        The finished blocks were removed after the table was written.
    total : int, optional
        The blocks of the whole request.
    unit : str
        What a block is, as the message says it ("blocks", "replica blocks").
    """

    command: str
    results: Path | None = None
    blocks: object = None
    tables: list = dataclasses.field(default_factory=list)
    blocks_removed: bool = False
    total: int | None = None
    unit: str = "blocks"

    def message(self, what: str) -> str:
        """``what`` (e.g. "interrupted") and what is on disk, on one line."""
        if self.tables:
            shown = " and ".join(str(t) for t in self.tables)
            kept = "" if self.blocks_removed or self.results is None else f" (its blocks are kept in {self.results})"
            return f"{what}; the table is complete in {shown}{kept}: nothing was lost, nothing to resume"
        n = 0
        if self.results is not None and self.blocks is not None:
            try:
                n = int(self.blocks())
            except OSError:
                n = 0
        if n:
            of = "" if self.total is None else f" of {self.total}"
            return (f"{what}; {n}{of} finished {self.unit} are kept in {self.results}, no table was written: "
                    f"rerun the same command to resume (only the missing ones are computed): {self.command}")
        return (f"{what} before any of the {self.unit} finished; no table was written: rerun the same command to "
                f"start again: {self.command}")
