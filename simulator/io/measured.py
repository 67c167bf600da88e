"""Reading measured alignment profiles: CSV (``x_m,eta_m``) and HDF5; errors name the offending line.

The arrays are validated by :func:`simulator.track.measured.check_measured`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from simulator.errors import InputError
from simulator.io import h5
from simulator.io.tabular import text_number
from simulator.track.measured import MeasuredProfile, check_measured


def read_measured(path: str | Path, dataset: str | None = None, max_gap_m: float | None = None) -> MeasuredProfile:
    """Read a measured alignment profile.

    CSV: '#' comment lines, one header line, then columns distance [m] and
    alignment [m] (``x_m,eta_m``, as ``bogie track`` writes; extra columns are
    ignored). HDF5: a file written by ``bogie track`` (datasets ``x`` and
    ``eta``), or any file with a dataset named by ``dataset`` of shape (n, 2)
    or a 1-D dataset with an ``x`` dataset beside it.
    """
    path = Path(path)
    src = str(path)
    if not path.exists():
        raise InputError(f"measured track file {src!r} does not exist")
    if not path.is_file():
        raise InputError(f"measured track file {src!r} is not a regular file")
    if path.suffix.lower() in (".h5", ".hdf5"):
        x, eta = read_profile(path, dataset)
        return check_measured(x, eta, src, max_gap_m)
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    rows: list[tuple[int, list[str]]] = []
    header_seen = False
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if not header_seen:
            header_seen = True
            try:
                [text_number(v) for v in s.split(",")[:2]]
            except ValueError:
                continue  # the header line
        rows.append((n, s.split(",")))
    if len(rows) < 2:
        raise InputError(f"{src}: fewer than two data rows (expected a header, then x_m,eta_m rows)")
    xs, es = np.empty(len(rows)), np.empty(len(rows))
    for i, (n, cells) in enumerate(rows):
        if len(cells) < 2:
            raise InputError(f"{src}: line {n}: expected two comma-separated columns x_m,eta_m")
        try:
            xs[i], es[i] = text_number(cells[0]), text_number(cells[1])
        except ValueError:
            raise InputError(f"{src}: line {n}: {','.join(cells[:2])!r} is not two numbers") from None
    lines_of_rows = np.array([n for n, _ in rows])
    return check_measured(xs, es, src, max_gap_m, rows=lines_of_rows, row_word="line")


def read_profile(path: str | Path, dataset: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Read one alignment profile (x [m], eta [m]) from an HDF5 file.

    Accepts what ``bogie track`` writes (``x`` and ``eta``; the first realisation),
    a named dataset of shape (n, 2) (columns x, eta), or a named 1-D dataset
    with an ``x`` dataset beside it.
    """
    src = str(path)
    f = h5.open_file(path, "r")
    with f:
        name = dataset or "eta"
        if name not in f:
            raise InputError(f"{src}: no dataset {name!r}; datasets: {', '.join(f.keys())}")
        d = np.asarray(f[name][()], dtype=float)
        if d.ndim == 2 and d.shape[1] == 2 and "x" not in f:
            return d[:, 0], d[:, 1]
        if "x" not in f:
            raise InputError(f"{src}: dataset {name!r} needs an 'x' dataset (distance in m) beside it")
        x = np.asarray(f["x"][()], dtype=float)
        eta = d[0] if d.ndim == 2 else d
        if eta.shape != x.shape:
            raise InputError(f"{src}: 'x' has {x.size} samples but {name!r} has {eta.size}")
        return x, eta
