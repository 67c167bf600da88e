"""Reading tabulated track spectra (CSV); every error names the file and the line.

The format (``docs/file-format.md``, "Tabulated PSD files")::

    # any comment lines
    # convention = paper
    wavenumber_rad_m,psd_m2_per_rad_m
    0.001,5.0e-04
    ...

* ``#`` lines are comments, blank lines are skipped;
* exactly one convention line, ``# convention = paper`` or ``# convention = one-sided``
  (``:`` in place of ``=`` too, as ``bogie``'s CSV metadata writes it), is required:
  the two readings of the same numbers differ by pi in variance, so a table that
  does not say which it is would be misread silently;
* the first other line is the header, exactly ``wavenumber_rad_m,psd_m2_per_rad_m``;
* then at least two rows: wavenumber Omega [rad/m] > 0, strictly increasing, and
  PSD S [m^2/(rad/m)] > 0 (log-log interpolation), both finite.

The arrays go to :meth:`simulator.track.psd.TabulatedPSD.from_table`.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np

from simulator.errors import InputError
from simulator.io.tabular import text_number
from simulator.track.psd import CONVENTIONS

#: The header line the file must have.
HEADER = ("wavenumber_rad_m", "psd_m2_per_rad_m")
#: Fewest data rows: one log-log segment needs two points.
MIN_ROWS = 2
_CONVENTION_LINE = re.compile(r"#\s*convention\s*[=:]\s*(.*?)\s*$", re.IGNORECASE)


@dataclasses.dataclass(frozen=True)
class PSDTable:
    """A tabulated spectrum as read: wavenumbers [rad/m], PSD [m^2/(rad/m)] in ``convention``."""

    wavenumber: np.ndarray
    psd: np.ndarray
    convention: str
    source: str


def _convention(line: str, n: int, src: str, found: tuple[str, int] | None) -> tuple[str, int] | None:
    """The convention a comment line declares (or ``found`` unchanged when it declares none)."""
    m = _CONVENTION_LINE.match(line)
    if m is None:
        return found
    value = m.group(1).strip("'\"")
    if value not in CONVENTIONS:
        raise InputError(f"{src}: line {n}: convention {value!r} is not one of: {', '.join(CONVENTIONS)}")
    if found is not None and found[0] != value:
        raise InputError(f"{src}: line {n}: convention {value!r} contradicts {found[0]!r} on line {found[1]}")
    return value, n


def _row(cells: list[str], n: int, src: str) -> tuple[float, float]:
    """One data row as (Omega, S), checked on its own."""
    if len(cells) != 2:
        raise InputError(f"{src}: line {n}: expected two comma-separated columns {','.join(HEADER)}, "
                         f"found {len(cells)}")
    try:
        W, S = text_number(cells[0]), text_number(cells[1])
    except ValueError:
        raise InputError(f"{src}: line {n}: {','.join(cells)!r} is not two numbers") from None
    if not (math.isfinite(W) and W > 0):
        raise InputError(f"{src}: line {n}: wavenumber {cells[0]} rad/m must be a finite number > 0")
    if not (math.isfinite(S) and S > 0):
        raise InputError(f"{src}: line {n}: PSD {cells[1]} m^2/(rad/m) must be a finite number > 0 "
                         "(log-log interpolation)")
    return W, S


def read_psd_table(path: str | Path) -> PSDTable:
    """Read a tabulated PSD file (module docstring); :class:`InputError` naming the file and line."""
    path = Path(path)
    src = str(path)
    if not path.is_file():
        raise InputError(f"tabulated PSD file {src!r} " + ("is not a regular file" if path.exists()
                                                           else "does not exist"))
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"tabulated PSD file {src!r} cannot be read: {exc}") from None
    convention, header, rows = None, None, []
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            convention = _convention(s, n, src, convention)
            continue
        cells = [c.strip() for c in s.split(",")]
        if header is None:
            if tuple(cells) != HEADER:
                raise InputError(f"{src}: line {n}: header {s!r} must be {','.join(HEADER)}")
            header = n
            continue
        W, S = _row(cells, n, src)
        if rows and W <= rows[-1][1]:
            raise InputError(f"{src}: line {n}: wavenumber {cells[0]} rad/m does not increase "
                             f"(previous {rows[-1][1]:.10g} on line {rows[-1][0]})")
        rows.append((n, W, S))
    if header is None:
        raise InputError(f"{src}: no header line; expected {','.join(HEADER)} after the '#' comments")
    if len(rows) < MIN_ROWS:
        last = rows[-1][0] if rows else header
        raise InputError(f"{src}: line {last}: {len(rows)} data row(s); a table needs at least {MIN_ROWS}")
    if convention is None:
        raise InputError(f"{src}: line {header}: the table has no '# convention = paper|one-sided' comment line; "
                         "the file must say how its PSD is read (the two readings differ by a factor pi)")
    W = np.array([r[1] for r in rows])
    S = np.array([r[2] for r in rows])
    return PSDTable(W, S, convention[0], src)


def write_psd_table(path: str | Path, wavenumber, psd, convention: str, comments=(), *,
                    force: bool = False) -> Path:
    """Write a tabulated PSD file that :func:`read_psd_table` reads back bit for bit (17 digits).

    ``comments`` are written first, one ``#`` line each, then the convention line.
    """
    from simulator.io.files import PartialFile

    W, S = np.asarray(wavenumber, dtype=float), np.asarray(psd, dtype=float)
    if convention not in CONVENTIONS:
        raise InputError(f"convention {convention!r} is not one of: {', '.join(CONVENTIONS)}")
    target = PartialFile(path, force=force, what="output", resumable=False)
    try:
        with open(target.partial, "w", encoding="utf-8", newline="\n") as fh:
            for c in comments:
                fh.write(f"# {' '.join(str(c).split())}\n")
            fh.write(f"# convention = {convention}\n{','.join(HEADER)}\n")
            for w, s in zip(W, S):
                # repr: the shortest text that reads back as the same float
                fh.write(f"{float(w)!r},{float(s)!r}\n")
    except BaseException:
        target.abort(keep=False)
        raise
    return target.commit()
