"""What every HDF5 file of the package shares: stamping, datasets with units, scales, opening.

The format modules (:mod:`~simulator.io.runs`, :mod:`~simulator.io.sweeps`,
:mod:`~simulator.io.exports`, :mod:`~simulator.io.curves`) build on these
helpers; h5py is imported only inside the ``simulator.io`` package.

Attributes follow CF and the H5MD habits: every dataset has ``units`` (``"1"``
when dimensionless) and ``long_name``; files of format version 1 wrote
``unit`` and ``description``, which :func:`units_of` still reads.
"""

from __future__ import annotations

import datetime
import h5py
import numpy as np

from simulator import __version__
from simulator.errors import InputError

#: Chunk cache per dataset [bytes]: room for one block of realisations' partial chunks.
CHUNK_CACHE = 8 * 1024 * 1024
STRING = h5py.string_dtype()


def stamp(f: h5py.File, fmt: str, version: int) -> None:
    """Root attributes every file carries: format, its version, creator, creation time."""
    f.attrs["format"] = fmt
    f.attrs["format_version"] = version
    f.attrs["creator"] = "bogie-hunting"
    f.attrs["creator_version"] = __version__
    f.attrs["created"] = now()


def now() -> str:
    """UTC now, ISO 8601 to the second."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def plain(value):
    """An attribute value as a plain Python object (str, bool, int, float, list)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def one_line(exc: BaseException) -> str:
    """An exception's message on one line."""
    return " ".join(str(exc).split())


def write_failure(exc: BaseException) -> str:
    """Why a write failed, short: the OS's message when HDF5 quotes one ("No space left on device")."""
    import re

    text = one_line(exc)
    m = re.search(r"errno = (\d+), error message = '([^']*)'", text)
    return f"{m.group(2)} (errno {m.group(1)})" if m else text


def guarded(write, *args) -> str | None:
    """``write(*args)``; None, or why it failed (ENOSPC, EIO: :func:`write_failure`).

    h5py reports the failed closes of the objects such a failure frees from their
    destructors, straight to stderr: they are kept off it (the caller says it in one line).
    """
    import contextlib
    import gc
    import io

    failure = None
    with contextlib.redirect_stderr(io.StringIO()):
        try:
            write(*args)
        except (OSError, RuntimeError) as exc:
            failure = write_failure(exc)
        if failure is not None:
            gc.collect()
    return failure


def set_units(obj, units: str, long_name: str | None = None) -> None:
    """The CF attributes ``units`` and ``long_name`` of a dataset."""
    obj.attrs["units"] = units
    if long_name is not None:
        obj.attrs["long_name"] = long_name


def units_of(obj, default: str = "") -> str:
    """A dataset's ``units`` (or the ``unit`` of format-1 files)."""
    for key in ("units", "unit"):
        if key in obj.attrs:
            return plain(obj.attrs[key])
    return default


def long_name_of(obj, default: str = "") -> str:
    """A dataset's ``long_name`` (or the ``description`` of format-1 files)."""
    for key in ("long_name", "description"):
        if key in obj.attrs:
            return plain(obj.attrs[key])
    return default


def new_dataset(group, name: str, units: str, long_name: str, *, shape=None, dtype="f8", data=None,
                chunks=None, compression=None, fill=None) -> h5py.Dataset:
    """Create a dataset with ``units`` and ``long_name`` (gzip level ``compression`` + shuffle if given)."""
    kw = {}
    if compression is not None:
        kw.update(compression="gzip", compression_opts=compression, shuffle=True)
    if fill is not None:
        kw["fillvalue"] = fill
    if data is not None:
        d = group.create_dataset(name, data=data, **kw)
    else:
        d = group.create_dataset(name, shape=shape, dtype=dtype, chunks=chunks, **kw)
    set_units(d, units, long_name)
    return d


def string_dataset(group, name: str, values, long_name: str) -> h5py.Dataset:
    """A 1-D dataset of strings (a label axis), units "1"."""
    return new_dataset(group, name, "1", long_name, data=np.array(list(values), dtype=STRING))


def scale(d: h5py.Dataset, name: str) -> h5py.Dataset:
    """Make ``d`` a dimension scale called ``name``."""
    d.make_scale(name)
    return d


def attach(d: h5py.Dataset, *scales) -> None:
    """Attach dimension scales to the dimensions of ``d`` in order (None skips a dimension)."""
    for k, s in enumerate(scales):
        if s is not None:
            d.dims[k].attach_scale(s)


def check_regular_file(path) -> None:
    """Refuse, in one line, a path to read that is not a regular file: a FIFO or a device would block the
    HDF5 library's open forever (issue 28)."""
    import os
    import stat

    try:
        mode = os.stat(path).st_mode
    except OSError:
        return  # (missing: the caller's open says so)
    if not stat.S_ISREG(mode):
        kind = "a FIFO" if stat.S_ISFIFO(mode) else "a directory" if stat.S_ISDIR(mode) else \
            "a device or socket"
        raise InputError(f"{str(path)!r} is {kind}, not an HDF5 file; give a regular file")


def refuse_external_links(f: h5py.File, name: str) -> None:
    """Refuse, in one line, a file that links to another file (an HDF5 external link): reading through it
    opens whatever it names, a FIFO included, and blocks (issue 28). The package's files hold none."""
    stack = [f]
    while stack:
        g = stack.pop()
        for key in g:
            link = g.get(key, getlink=True)
            if isinstance(link, h5py.ExternalLink):
                raise InputError(f"{name!r} holds an external link {g.name.rstrip('/')}/{key} -> "
                                 f"{link.filename}:{link.path}; files of this package hold none (edited?)")
            if isinstance(link, h5py.HardLink):
                obj = g.get(key)
                if isinstance(obj, h5py.Group):
                    stack.append(obj)


def open_file(path, mode: str, hint: str = "") -> h5py.File:
    """Open an HDF5 file; any failure is one line naming the file (and ``hint``).

    Write modes run without HDF5's own file locking: the package's writers hold
    their own lock on the partial file (:class:`simulator.io.files.PartialFile`),
    taken before anything is truncated.
    """
    kw = dict(rdcc_nbytes=CHUNK_CACHE, rdcc_nslots=4093, rdcc_w0=1.0)
    if mode != "r":
        kw["locking"] = False
    else:
        check_regular_file(path)
    try:
        return h5py.File(path, mode, **kw)
    except (OSError, ValueError) as exc:
        verb = "read" if mode == "r" else "write"
        raise InputError(f"{str(path)!r} is not a {'readable' if mode == 'r' else 'writable'} HDF5 file "
                         f"(cannot {verb} it: {one_line(exc)}){hint}") from None


def scenario_body(text: str) -> str:
    """Scenario TOML without comment lines (the source line may differ between runs)."""
    return "\n".join(ln for ln in str(text).splitlines() if not ln.lstrip().startswith("#")).strip()


def write_parameters(f: h5py.File, params) -> None:
    """The model parameters as scalar datasets ``parameters/<symbol>`` (SI, ``units``, ``long_name``)."""
    from simulator.model.parameters import PARAMETER_INFO

    g = f.require_group("parameters")
    if hasattr(params, "builder"):  # a vehicle (simulator.model.vehicle): its built-in's parameters
        from simulator.model.vehicles import VEHICLES

        if params.parameters is None or params.name not in VEHICLES:
            return  # described element by element (the scenario attribute holds the description)
        table = VEHICLES[params.name].parameters
        for name, value in (params.parameters or {}).items():
            if name in g:
                del g[name]
            new_dataset(g, name, table[name][0], table[name][1], data=float(value))
        return
    for name, (unit, desc, _) in PARAMETER_INFO.items():
        if name in g:
            del g[name]
        new_dataset(g, name, unit, desc, data=float(getattr(params, name)))


def read_parameters(f: h5py.File) -> tuple[dict, dict]:
    """({symbol: value}, {symbol: units}) of ``parameters/``."""
    g = f.get("parameters")
    if g is None:
        return {}, {}
    return {k: float(g[k][()]) for k in g}, {k: units_of(g[k]) for k in g}


def check_format(f: h5py.File, name: str, fmt: str, max_version: int) -> int:
    """The file's format version; one line if it is not ``fmt`` or newer than ``max_version``."""
    have = plain(f.attrs.get("format"))
    if have is None:
        raise InputError(f"{name!r} is an HDF5 file without a 'format' attribute, not a {fmt} file")
    if have != fmt:
        raise InputError(f"{name!r} is a {have!r} file, not a {fmt} file")
    version = plain(f.attrs.get("format_version"))
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise InputError(f"{name!r} has an invalid format_version {version!r}")
    if version > max_version:
        raise InputError(f"{name!r} is {fmt} version {version}; this bogie-hunting reads versions up to "
                         f"{max_version} (upgrade bogie-hunting)")
    return version


def commit(f, target):
    """Mark a writer's file ``complete``, close it and rename its partial onto the final path (the Path)."""
    f.attrs["complete"] = True
    f.flush()
    f.close()
    return target.commit()


def release(f, target, *, keep: bool, mark_incomplete: bool = False, flush: bool = True) -> None:
    """Close a writer's open file ``f`` (None: already closed) and release ``target``, its
    :class:`~simulator.io.files.PartialFile`: the partial is kept for ``--resume`` (``keep``, first
    marked ``complete = False`` when ``mark_incomplete``) or deleted. ``flush = False`` after a
    failed write: nothing more is written."""
    try:
        if f is not None:
            try:
                if mark_incomplete:
                    f.attrs["complete"] = False
                if flush:
                    f.flush()
            except Exception:  # a failing disk must not hide the error that brought us here
                pass
            finally:
                try:
                    f.close()
                except Exception:
                    pass
    finally:
        target.abort(keep=keep)
