"""Strict parsing of user input shared by granvisc and esmc (spec files, flags, keyword arguments).

:func:`strict_bool` is the one place where a value given for a yes/no parameter is
read: Python's ``bool("False")`` is ``True``, so a string must never reach ``bool()``.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["strict_bool", "TRUE_WORDS", "FALSE_WORDS"]

#: Words read as true / false (case-insensitive, surrounding blanks ignored).
TRUE_WORDS = ("true", "yes", "1", "on")
FALSE_WORDS = ("false", "no", "0", "off")


def strict_bool(value, name: str, *, strings: bool = True) -> bool:
    """``value`` as a bool, or ``ValueError`` naming the parameter ``name``.

    Accepted: ``True``/``False`` (also ``numpy.bool_``), the integers 0 and 1, and - with
    ``strings=True`` (spec files, command lines, environment) - the words
    ``true/false``, ``yes/no``, ``on/off``, ``1/0`` in any case.  Everything else (other
    numbers, other words, None, lists) is an error.  The Python API passes
    ``strings=False``: there a string for a yes/no parameter is a mistake, not a spelling.

    Examples
    --------
    >>> strict_bool("No", "cumulants")
    False
    >>> strict_bool("maybe", "cumulants")
    Traceback (most recent call last):
    ...
    ValueError: cumulants must be true or false (or yes/no, on/off, 1/0); got 'maybe'
    """
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, numbers.Integral) and int(value) in (0, 1):
        return bool(int(value))
    if isinstance(value, str):
        if not strings:
            raise ValueError(f"{name} must be True or False (a bool, not the string {value!r})")
        word = value.strip().lower()
        if word in TRUE_WORDS:
            return True
        if word in FALSE_WORDS:
            return False
    raise ValueError(f"{name} must be true or false (or yes/no, on/off, 1/0); got {value!r}")
