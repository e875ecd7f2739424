"""The result store of a sweep: one file per task key, in a folder the store owns.

A result is a dict; if it holds numpy arrays it is stored as ``<key>.npz``,
otherwise as ``<key>.json``; every file is written atomically
(:func:`runkit.files.atomic_write`), so a kill at any moment leaves only
complete files.  :func:`check_output_dir` checks a results folder before any work.
"""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np

from .files import OutputError, atomic_write, existing_ancestor, makedirs, probe_directory

__all__ = ["ResultStore", "ResultWarning", "check_output_dir"]

_KEY_FILE = re.compile(r"^[0-9a-f]{8,64}\.(json|npz)$")


class ResultWarning(UserWarning):
    """A finished result file is damaged (unreadable, truncated, garbled) and is recomputed."""


def check_output_dir(path, label: str = "results folder", store=None) -> Path:
    """Check, before any work, that ``path`` can serve as a results folder (see :meth:`runkit.store.ResultStore.claim`).

    ``store`` is the client's :class:`runkit.store.ResultStore` subclass (default: that class).
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise OutputError(f"{label} {path} exists and is not a directory")
    (store or ResultStore)(p).check_owner()
    probe_directory(p if p.is_dir() else existing_ancestor(p), label, path)
    return p


class ResultStore:
    """Finished task results, one file per key, in a directory the store owns.

    A result is a dict; if it holds numpy arrays it is stored as
    ``<key>.npz`` (arrays, plus the other items as JSON in ``__json__``),
    otherwise as ``<key>.json``.  Files are written atomically.  A file that cannot
    be read, or whose content is not a result (truncated, empty, garbled, crafted),
    counts as missing: ``run_tasks`` warns, naming the file, and recomputes it.

    Ownership.  The directory is marked by a file :attr:`MARKER` when the
    store creates it or adopts an empty one (:meth:`claim`); a non-empty directory
    without the marker (other than one holding nothing but result files) is
    refused, and :meth:`discard` deletes only result files of the store's own
    naming, never anything else.  A client names its folders by a subclass that
    sets :attr:`MARKER` and :attr:`OWNER` (what is on disk and in the messages:
    a client keeps them fixed).
    """

    #: Name of the file that marks a directory as a results folder created (owned) by the client.
    MARKER = ".runkit-results"
    #: Who created the folder, as the messages and the marker's text name it.
    OWNER = "runkit"

    def __init__(self, directory):
        self.directory = Path(directory)

    @classmethod
    def _tmp_file(cls):
        """Temporary files of ``atomic_write`` in the folder: of a result file, or of the marker
        (another writer claiming the same folder at this moment)."""
        pattern = cls.__dict__.get("_tmp_pattern")
        if pattern is None:
            pattern = re.compile(r"^\.([0-9a-f]{8,64}\.(json|npz)|" + re.escape(cls.MARKER) + r")\..*\.tmp$")
            cls._tmp_pattern = pattern
        return pattern

    def _paths(self, key):
        return self.directory / f"{key}.json", self.directory / f"{key}.npz"

    # ------------------------------------------------------------ ownership
    def _foreign_entries(self) -> list:
        return sorted(p.name for p in self.directory.iterdir()
                      if not (p.name == self.MARKER or _KEY_FILE.match(p.name) or self._tmp_file().match(p.name)))

    def check_owner(self) -> None:
        """Raise ``OutputError`` unless the directory is absent, empty, marked, or holds only result files."""
        d = self.directory
        if d.is_symlink() or (d.exists() and not d.is_dir()):
            if not d.is_dir():
                raise OutputError(f"results folder {d} exists and is not a directory")
        if not d.is_dir() or (d / self.MARKER).is_file():
            return
        foreign = self._foreign_entries()
        if foreign:
            shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
            raise OutputError(
                f"results folder {d} is not empty and was not created by {self.OWNER} (no {self.MARKER} marker; "
                f"it holds {shown}); give a new or empty folder, nothing in it is touched")

    def claim(self) -> None:
        """Create the directory (and parents) and mark it as the store's, after :meth:`check_owner`."""
        self.check_owner()
        try:
            makedirs(self.directory)
            if not (self.directory / self.MARKER).is_file():
                atomic_write(self.directory / self.MARKER,
                             f"{self.OWNER} results folder: per-block sweep results; safe to delete\n".encode())
        except OSError as exc:
            raise OutputError(f"results folder {self.directory}: {exc.strerror or exc}") from None

    def discard(self, keys=None) -> None:
        """Delete the result files of ``keys`` (default: every result file) and stale temporary files.

        Then the marker and the directory itself, if nothing else is left in it.  Files
        the store did not write (other names) are never touched.  Only for a marked folder.
        """
        d = self.directory
        if not d.is_dir() or not (d / self.MARKER).is_file():
            return
        wanted = None if keys is None else {f"{k}.json" for k in keys} | {f"{k}.npz" for k in keys}
        for p in d.iterdir():
            own = _KEY_FILE.match(p.name) and (wanted is None or p.name in wanted)
            if (own or self._tmp_file().match(p.name)) and p.is_file() and not p.is_symlink():
                try:
                    p.unlink()
                except OSError:
                    pass
        try:
            if [p.name for p in d.iterdir()] == [self.MARKER]:
                (d / self.MARKER).unlink()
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
            if not (self.directory / self.MARKER).is_file():  # removed by another sweep's cleanup: still ours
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
