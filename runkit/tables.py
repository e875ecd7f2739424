"""One tidy table (a dict of equal-length columns) as CSV, and Parquet where pyarrow is installed.

Both files are written atomically (:func:`runkit.files.atomic_write`); floats are
written in their shortest round-trip form (``float(text) == value``).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Iterable

import numpy as np

from .files import OutputError, atomic_write

__all__ = ["write_table"]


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


def write_table(table: dict, path, *, parquet: bool | None = None, header: Iterable[str] = (),
                install: str = "pip install pyarrow") -> list[Path]:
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
    install : str
        How to install pyarrow, as the error of ``parquet=True`` without it says (the client's extra).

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
    atomic_write(path, buf.getvalue().encode())
    written = [path]
    if parquet is None or parquet:
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            if parquet:
                raise ValueError(f"parquet=True needs pyarrow: {install}") from None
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
        atomic_write(pq_path, sink.getvalue().to_pybytes())
        written.append(pq_path)
    return written
