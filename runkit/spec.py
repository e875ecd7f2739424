"""TOML specification files whose tables are registered by the clients that read them.

A :class:`SpecFormat` is an ordered list of top-level entries (tables or plain
values) and of checks.  A client builds one and registers its entries; another
client may extend a copy with its own (:meth:`SpecFormat.extended`).
:meth:`SpecFormat.load` reads a file and refuses, with one message naming the
entry, a file that cannot be read, bad TOML, an unknown top-level entry, or a
table entry that is not a table; then it runs the registered checks in order.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["SpecFormat"]

KINDS = ("table", "any")


class SpecFormat:
    """The top-level entries a specification file may have, and the checks of its content.

    Parameters
    ----------
    error : type
        The exception raised for a bad file (a ``ValueError`` subclass of the client).
    """

    def __init__(self, error=ValueError):
        self.error = error
        self._entries: dict = {}
        self._checks: list = []

    @property
    def names(self) -> tuple:
        """The top-level entries, in their order (that of the messages)."""
        return tuple(self._entries)

    def register(self, name: str, kind: str = "table", *, before: str | None = None) -> None:
        """Allow the top-level entry ``name``: a ``"table"`` (refused if it is not one) or ``"any"`` value.

        ``before`` places it before an entry registered earlier (default: last).
        """
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}")
        if name in self._entries:
            raise ValueError(f"entry {name!r} is registered already")
        items = list(self._entries.items())
        at = len(items) if before is None else [n for n, _ in items].index(before)
        items.insert(at, (name, kind))
        self._entries = dict(items)

    def check(self, fn):
        """Register ``fn(spec, path)``, run by :meth:`load` after the entry checks; it may raise or edit ``spec``."""
        self._checks.append(fn)
        return fn

    def extended(self, *entries, before: str | None = None) -> "SpecFormat":
        """A copy with more entries (names, or ``(name, kind)`` pairs) and the same checks."""
        new = SpecFormat(self.error)
        new._entries = dict(self._entries)
        new._checks = list(self._checks)
        for e in entries:
            name, kind = (e, "table") if isinstance(e, str) else e
            new.register(name, kind, before=before)
        return new

    def load(self, path) -> dict:
        """Read the TOML file ``path`` and check it; returns it as a dict (as the checks left it).

        Raises
        ------
        ValueError
            The format's ``error`` class (a ``ValueError`` subclass of the client): for a
            missing file, bad TOML, unknown entries, or what a check refuses (named).
        """
        try:
            import tomllib
        except ImportError:  # Python 3.10
            try:
                import tomli as tomllib
            except ImportError:
                raise self.error("reading a TOML spec on Python 3.10 needs tomli: pip install tomli") from None
        path = Path(path)
        try:
            with open(path, "rb") as fh:
                spec = tomllib.load(fh)
        except OSError as exc:
            raise self.error(f"cannot read the spec file {path}: {exc.strerror}") from None
        except tomllib.TOMLDecodeError as exc:
            raise self.error(f"{path} is not valid TOML: {exc}") from None
        unknown = set(spec) - set(self._entries)
        if unknown:
            raise self.error(f"{path}: unknown entries {sorted(unknown)}; allowed: {', '.join(self._entries)}")
        for name, kind in self._entries.items():
            if kind == "table" and name in spec and not isinstance(spec[name], dict):
                raise self.error(f"{path}: [{name}] must be a table")
        for fn in self._checks:
            fn(spec, path)
        return spec
