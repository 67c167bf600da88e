"""CSV output: a '#' metadata block, one header line naming columns with units, then rows."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from simulator.errors import InputError


def write_csv(path: str | Path, columns: Mapping[str, np.ndarray], meta: Mapping[str, object] | None = None,
              *, force: bool = False) -> Path:
    """Write equal-length columns to CSV, atomically (``PATH.partial`` renamed when done).

    Column names carry their unit as a suffix (``x_m``, ``eta_m``). ``meta`` goes
    into leading ``# key: value`` lines, which numpy.loadtxt and pandas
    (``comment='#'``) skip.
    """
    from simulator.io.files import PartialFile

    arrays = [np.asarray(v, dtype=float).ravel() for v in columns.values()]
    n = {a.size for a in arrays}
    if len(n) != 1:
        raise ValueError("CSV columns must have equal length")
    target = PartialFile(path, force=force, what="output", resumable=False)
    try:
        with open(target.partial, "w", encoding="utf-8", newline="\n") as fh:
            for key, value in (meta or {}).items():
                # one physical line per entry: a newline in a value would fake a header line
                fh.write(f"# {key}: {' '.join(str(value).split())}\n")
            fh.write(",".join(columns) + "\n")
            np.savetxt(fh, np.column_stack(arrays), delimiter=",", fmt="%.10g")
    except BaseException:
        target.abort(keep=False)
        raise
    return target.commit()


def text_number(cell: str) -> float:
    """A number of a text file (CSV, profile): Python's float() without its extensions for code.

    ``float`` reads ``1_0e-5`` as 1e-4 (digit grouping for source code, not data): a cell with an
    underscore raises ValueError, so that a reader refuses it as "not a number" (issue 28).
    """
    if "_" in cell:
        raise ValueError(f"could not convert string to float: {cell!r}")
    return float(cell)
