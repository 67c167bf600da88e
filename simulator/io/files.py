"""The one output-file policy of every command: partial file, lock, atomic rename, abort.

Every file the package writes goes first to ``PATH.partial`` and is renamed
onto ``PATH`` only when it is complete, so a file that exists under its own name
is always whole. :class:`PartialFile` holds the policy:

* ``PATH`` exists: refused unless ``force``; a directory is always refused.
* ``PATH.partial`` exists: an interrupted run; refused unless ``resume``
  (continue it) or ``force`` (start again).
* The directory of ``PATH`` must exist and be a directory.
* An exclusive advisory lock (``flock``) on ``PATH.partial`` is taken before
  anything is truncated and held until the file is renamed or abandoned, so a
  second process (even with ``--force``) cannot empty a file another one is
  writing; it gets one line instead.
* :meth:`commit` renames atomically; :meth:`abort` keeps the partial (to be
  resumed) or deletes it (``keep=False``, for outputs that are cheap to redo).
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

from simulator.errors import InputError

try:  # POSIX; elsewhere the lock is skipped (the rest of the policy holds)
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None


def partial_path(path: str | Path) -> Path:
    """``PATH.partial`` of an output path."""
    path = Path(path)
    return path.with_name(path.name + ".partial")


def check_output_path(path: str | Path, *, force: bool = False, what: str = "output") -> Path:
    """Refuse an output path that cannot be written: a directory, a missing parent, or an existing file.

    Returns the path. Used by :class:`PartialFile` and by commands that check
    before they compute.
    """
    path = Path(path)
    if path.is_symlink():  # never write through a link (it could point anywhere): issue 28
        raise InputError(f"{what} {str(path)!r} is a symbolic link; outputs are not written through links: "
                         "remove the link or give another name")
    if path.is_dir():
        raise InputError(f"{what} {str(path)!r} is a directory; give a file name")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise InputError(f"{what} {str(path)!r}: the directory {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise InputError(f"{what} {str(path)!r}: {str(parent)!r} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{what} {str(path)!r}: the directory {str(parent)!r} is not writable")
    if path.exists() and not force:
        raise InputError(f"{what} {str(path)!r} exists; use --force to overwrite it")
    return path


#: Figure formats (:mod:`simulator.plotting` writes each by the file's suffix).
FIGURE_FORMATS = ("png", "pdf", "svg")


def check_figure_path(path: str | Path, *, force: bool = False, what: str = "figure") -> Path:
    """:func:`check_output_path` for a figure, whose suffix must name one of :data:`FIGURE_FORMATS`."""
    path = Path(path)
    if path.suffix.lower().lstrip(".") not in FIGURE_FORMATS:
        raise InputError(f"{what} {str(path)!r}: the file name must end in "
                         f"{', '.join('.' + f for f in FIGURE_FORMATS)} (the suffix chooses the format)")
    return check_output_path(path, force=force, what=what)


def check_output_dir(path: str | Path, what: str = "--out") -> Path:
    """A directory to write several files into: refused when it exists as something else.

    Created (with its parents) by the caller when it writes; returns the path.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{what} {str(path)!r} exists and is not a directory; give a directory")
    p = path
    while not p.exists():  # the nearest existing ancestor must be a writable directory
        p = p.parent
    if not p.is_dir():
        raise InputError(f"{what} {str(path)!r}: {str(p)!r} is not a directory")
    if not os.access(p, os.W_OK | os.X_OK):
        raise InputError(f"{what} {str(path)!r}: {str(p)!r} is not writable")
    return path


class PartialFile:
    """An output being written as ``PATH.partial``, locked, renamed to ``PATH`` when complete.

    Parameters
    ----------
    path : str or Path
        The final file.
    force : bool
        Overwrite an existing ``PATH`` or ``PATH.partial`` (not one being written).
    resume : bool
        Continue an existing ``PATH.partial`` (it must exist).
    what : str
        What the file is, for messages (``"run"``, ``"sweep"``, ...).
    resumable : bool
        Whether an interrupted file of this kind can be continued (the message
        for an existing partial says how).

    Attributes
    ----------
    path, partial : Path
    resumed : bool
        True when an existing partial is being continued.
    """

    def __init__(self, path, *, force: bool = False, resume: bool = False, what: str = "output",
                 resumable: bool = True):
        self.path = check_output_path(path, force=force or resume, what=what)
        if resume and self.path.exists() and not force:
            raise InputError(f"{what} {str(self.path)!r} exists; use --force to overwrite it")
        self.partial = partial_path(self.path)
        self.what = what
        self.resumed = False
        self._fd = None
        if self.partial.is_symlink():  # a link (dangling or not) in the partial's place is never followed
            raise InputError(f"{str(self.partial)!r} is a symbolic link; outputs are not written through links: "
                             "remove it first")
        if self.partial.is_dir():
            raise InputError(f"{str(self.partial)!r} is a directory; remove it first")
        if resume:
            if not self.partial.exists():
                raise InputError(f"nothing to resume: {str(self.partial)!r} does not exist")
            self._lock()
            self.resumed = True
            return
        if self.partial.exists() and not force:
            if self._held_elsewhere():  # not an interrupted run: one still being written (issue 28)
                raise InputError(f"{str(self.partial)!r} is being written by another bogie process; wait for it "
                                 "to finish or stop it first")
            how = "continue it with --resume or start again with --force" if resumable else \
                "remove it or start again with --force"
            raise InputError(f"{str(self.partial)!r} exists (an interrupted {what}); {how}")
        self._lock()

    def _held_elsewhere(self) -> bool:
        """Whether another process holds the lock of an existing PATH.partial (probed, not taken)."""
        if fcntl is None:
            return False
        try:
            fd = os.open(self.partial, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
        except OSError:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            return exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES)
        finally:
            os.close(fd)  # (releases the probe's lock, if it got one)
        return False

    def _lock(self) -> None:
        """Open (without truncating) and lock PATH.partial; refuse when another process holds it."""
        try:
            # O_NOFOLLOW: a link put in the partial's place after the checks above is not followed either
            fd = os.open(self.partial, os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o644)
        except OSError as exc:
            raise InputError(f"cannot create {str(self.partial)!r}: {os.strerror(exc.errno)}") from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                os.close(fd)
                if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise InputError(f"{str(self.partial)!r} is being written by another bogie process; wait for "
                                     "it to finish or stop it first (--force does not take over a running "
                                     "run)") from None
                raise InputError(f"cannot lock {str(self.partial)!r}: {os.strerror(exc.errno)}") from None
        self._fd = fd

    @property
    def locked(self) -> bool:
        return self._fd is not None

    def _unlock(self) -> None:
        fd, self._fd = self._fd, None
        if fd is not None:
            os.close(fd)  # closing the descriptor releases the flock

    def commit(self) -> Path:
        """Rename ``PATH.partial`` onto ``PATH`` (atomic on one filesystem) and release the lock."""
        try:
            os.replace(self.partial, self.path)
        except OSError as exc:
            self._unlock()
            raise InputError(f"cannot rename {str(self.partial)!r} to {str(self.path)!r}: "
                             f"{os.strerror(exc.errno)}") from None
        self._unlock()
        return self.path

    def abort(self, keep: bool = True) -> None:
        """Release the lock; keep ``PATH.partial`` for ``--resume`` or delete it (``keep=False``)."""
        if not keep:
            try:
                self.partial.unlink()
            except OSError:
                pass
        self._unlock()

    def __del__(self):  # a writer dropped without commit/abort still releases its lock
        try:
            self._unlock()
        except Exception:  # pragma: no cover - interpreter shutdown
            pass
