"""One tidy table (a dict of equal-length columns) as CSV or Parquet: the suffix of its name picks the format.

One file, written atomically (:func:`runkit.files.atomic_write`): a ``.parquet`` name is a
Parquet table (pyarrow), any other name a CSV table, whose floats are written in their
shortest round-trip form (``float(text) == value``).  No second file is written beside it.
A table may carry the key of the request that wrote it (:mod:`runkit.outputs`): a rerun
of the same request may replace it, nothing else may without ``--overwrite``.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Iterable

import numpy as np

from .files import OutputError, atomic_write
from .outputs import KEY_COLUMN, KEY_LINE, PARQUET_KEY, table_format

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
                install: str = "pip install pyarrow", key: str | None = None) -> list[Path]:
    """Write a dict of equal-length columns as one CSV or Parquet file, atomically.

    Parameters
    ----------
    table : dict
        Column name -> 1-d sequence.
    path : path-like
        The file: ``.parquet`` a Parquet table, any other suffix a CSV table.
    parquet : bool, optional
        ``None`` (default): the suffix decides; ``True``/``False``: the caller's expectation
        (a Parquet / CSV table), refused if the name says otherwise.
    header : iterable of str
        Comment lines: in a CSV file before the header, each prefixed with ``#`` and a space;
        in a Parquet file the ``comments`` metadata.
    install : str
        How to install pyarrow, as the error of a Parquet table without it says (the client's extra).
    key : str, optional
        The key of the request that writes the table (:func:`runkit.outputs.request_key`):
        a CSV file with ``header`` lines gets a ``# runkit-request: KEY`` line, one without them a last
        column ``request_key``; a Parquet file the ``runkit_request`` metadata.

    Returns
    -------
    list of pathlib.Path
        The file written (one).
    """
    path = Path(path)
    fmt = table_format(path)
    if parquet is not None and (fmt == "parquet") != bool(parquet):
        want = "a .parquet name" if parquet else "a name that does not end in .parquet"
        raise OutputError(f"output {path}: a {'Parquet' if parquet else 'CSV'} table needs {want}")
    cols = list(table)
    if not cols:
        raise ValueError("table has no columns")
    n = len(table[cols[0]])
    for c in cols:
        if len(table[c]) != n:
            raise ValueError(f"column {c!r} has {len(table[c])} rows, expected {n}")
    header = list(header)
    if fmt == "csv" and key:
        if header:  # a commented file: one more comment line
            header.append(f"{KEY_LINE}{key}")
        else:  # a plain CSV file stays plain (a reader needs no comment option): one more column, last
            if KEY_COLUMN in table:
                raise ValueError(f"table has a column {KEY_COLUMN!r}, the name of the request key's column")
            table = {**table, KEY_COLUMN: [key] * n}
            cols.append(KEY_COLUMN)
    if fmt == "csv":
        buf = io.StringIO(newline="")
        for line in header:
            buf.write(f"# {line}\n")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols)
        w.writerows(zip(*[_column_text(table[c]) for c in cols]))
        atomic_write(path, buf.getvalue().encode())
        return [path]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise OutputError(f"output {path}: a .parquet table needs pyarrow: {install}") from None
    arrays = {}
    for c in cols:
        col = table[c]
        if isinstance(col, np.ndarray) and col.dtype != object:
            arrays[c] = pa.array(col)
        else:
            arrays[c] = pa.array([None if v is None else (v.item() if isinstance(v, np.generic) else v) for v in col])
    meta = {}
    if header:
        meta[b"comments"] = "\n".join(header).encode()
    if key:
        meta[PARQUET_KEY] = key.encode()
    t = pa.table(arrays, metadata=meta or None)
    sink = pa.BufferOutputStream()
    pq.write_table(t, sink)
    atomic_write(path, sink.getvalue().to_pybytes())
    return [path]
