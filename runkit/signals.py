"""Signals while a sweep runs: SIGINT and SIGTERM stop it at a safe point, as :class:`Interrupted`.

Raising from a signal handler at an arbitrary moment can land in a finalizer
(ZipFile.__del__: "Exception ignored ... KeyboardInterrupt" on stderr) or in the
middle of writing a result; so inside :func:`deferred_signals` SIGINT and SIGTERM
only set a flag, and the sweep raises :class:`Interrupted` at safe points
(:func:`check_interrupt`: between results, every 0.2 s while waiting).  Inside
:func:`interruptible` (a task computed in this process) and on a second signal
they raise at once.
"""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["Interrupted", "check_interrupt", "interruptible", "deferred_signals", "install_sigterm",
           "restore_sigterm"]


class Interrupted(KeyboardInterrupt):
    """A sweep stopped by SIGINT (Ctrl-C) or SIGTERM; ``signum`` says which.  Finished blocks are kept."""

    def __init__(self, signum=None):
        super().__init__(signum)
        self.signum = signum


_signal_state = {"pending": None, "now": False, "depth": 0}


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


def _flag_signal(signum, frame):
    if _signal_state["now"] or _signal_state["pending"] is not None:
        _signal_state["pending"] = None
        raise Interrupted(signum)
    _signal_state["pending"] = signum


def check_interrupt() -> None:
    """Raise :class:`Interrupted` if SIGINT/SIGTERM arrived since the last check (see :func:`deferred_signals`)."""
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


def install_sigterm():
    """SIGTERM -> :class:`Interrupted` (like Ctrl-C) in the main thread; returns the previous handler."""
    if threading.current_thread() is not threading.main_thread():
        return None
    try:
        return signal.signal(signal.SIGTERM, _raise_interrupted)
    except (ValueError, OSError):  # pragma: no cover
        return None


def restore_sigterm(previous) -> None:
    """Put back the SIGTERM handler :func:`install_sigterm` returned."""
    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous)
        except (ValueError, OSError):  # pragma: no cover
            pass
