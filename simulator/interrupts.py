"""SIGINT and SIGTERM for the whole life of a command: deferred while a file is inconsistent.

:func:`install` runs first thing in :func:`simulator.cli.main`, before any file
exists. A signal is recorded (:func:`received`) and then:

* inside :func:`critical` (a writer creating its layout or storing a block) it
  waits until the section ends, so a file is never left half-made;
* while a run polls (:func:`polling`: the engine checks :func:`requested` between
  chunks and stops with its partial file consistent) nothing more happens until the next poll
  (:func:`check` in every long loop), or the end of the section, which then raises (a signal after
  the last poll was lost: ``bogie sweep`` ran on and exited 0, issue 28);
* elsewhere it raises KeyboardInterrupt at once.

A second signal always raises at once. Raising inside a garbage-collector
callback is swallowed by Python, which is why the sections defer rather than
rely on the exception. The command line exits 130 after SIGINT and 143 after
SIGTERM (128 + the signal number).
"""

from __future__ import annotations

import contextlib
import signal

_received: list[int] = []
_depth = {"critical": 0, "polling": 0}
_installed = {}


def _handler(signum, frame):
    first = not _received
    _received.append(signum)
    if not first:
        raise KeyboardInterrupt
    if _depth["critical"] == 0 and _depth["polling"] == 0:
        raise KeyboardInterrupt


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def install() -> None:
    """Route SIGINT and SIGTERM to the handler (also where the shell started us with SIGINT ignored).
    A no-op off the main thread (signals are the main thread's)."""
    if not _main_thread():
        return
    _received.clear()
    for sig in (signal.SIGINT, signal.SIGTERM):
        _installed.setdefault(sig, signal.signal(sig, _handler))


def uninstall() -> None:
    """Restore the handlers :func:`install` replaced and forget any signal received (a later call in
    the same process starts clean). A no-op off the main thread."""
    if not _main_thread():
        return
    for sig, old in list(_installed.items()):
        try:
            signal.signal(sig, old)
        except (ValueError, TypeError):
            pass
        del _installed[sig]
    _received.clear()


def installed() -> bool:
    """Whether :func:`install` is in effect."""
    return bool(_installed)


def requested() -> bool:
    """Whether a signal has arrived (the engine polls this)."""
    return bool(_received)


def received() -> int | None:
    """The first signal received, or None."""
    return _received[0] if _received else None


def check() -> None:
    """Raise KeyboardInterrupt if a signal has arrived: the poll of a long loop (a no-op where no signal
    handler of :func:`install` is in place, as on a Dask worker or in a library call)."""
    if _received:
        raise KeyboardInterrupt


def exit_status() -> int:
    """128 + the first signal's number (130 for SIGINT, 143 for SIGTERM); 130 when none was recorded."""
    return 128 + int(_received[0]) if _received else 130


@contextlib.contextmanager
def critical():
    """A section a signal must not cut: the signal takes effect when it ends."""
    _depth["critical"] += 1
    try:
        yield
    finally:
        _depth["critical"] -= 1
    _raise_if_pending()


@contextlib.contextmanager
def polling():
    """A run that polls :func:`requested` between chunks; yields the poll."""
    _depth["polling"] += 1
    try:
        yield requested
    finally:
        _depth["polling"] -= 1
    _raise_if_pending()  # a signal after the section's last poll still stops the command


def _raise_if_pending() -> None:
    """At the end of a section: the signal it held back, once no section is open."""
    if _received and _installed and _depth["critical"] == 0 and _depth["polling"] == 0:
        raise KeyboardInterrupt
