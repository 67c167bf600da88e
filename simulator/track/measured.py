"""Measured alignment profiles as arrays: validation and resampling (files are read by :mod:`simulator.io.measured`)."""

from __future__ import annotations

import dataclasses

import numpy as np

from simulator.errors import InputError

#: Upper limit on ``|eta|`` [m] accepted from a measured file: alignment defects are
#: millimetres to centimetres; a column in mm read as m gives tens to thousands.
MAX_PLAUSIBLE_ALIGNMENT_M = 0.1


@dataclasses.dataclass(frozen=True)
class MeasuredProfile:
    """A measured alignment profile: distance x [m] (strictly increasing) and eta [m]."""

    x: np.ndarray
    eta: np.ndarray
    source: str

    def resample(self, dx: float, n: int, x_start: float | None = None) -> np.ndarray:
        """eta on x_start + j dx, j = 0..n-1 [m], by linear interpolation (see :func:`interpolated_inputs`)."""
        x0 = float(self.x[0]) if x_start is None else float(x_start)
        xs = x0 + dx * np.arange(n)
        if xs[-1] > self.x[-1] + 1e-9:
            raise InputError(f"{self.source}: the profile ends at {self.x[-1]:.6g} m but the run needs "
                             f"{xs[-1]:.6g} m; use a shorter duration or a longer profile")
        return np.interp(xs, self.x, self.eta)


def check_measured(x: np.ndarray, eta: np.ndarray, source: str, max_gap_m: float | None = None,
                   rows: np.ndarray | None = None, row_word: str = "row") -> MeasuredProfile:
    """Validate a measured profile; errors name the offending row.

    ``rows`` labels each sample (file line numbers for CSV; default 0-based
    indices), ``row_word`` says what they are ("row", "line").
    """
    x = np.asarray(x, dtype=float)
    eta = np.asarray(eta, dtype=float)
    if x.ndim != 1 or x.shape != eta.shape or x.size < 2:
        raise InputError(f"{source}: a profile needs two columns of equal length >= 2")
    rows = np.arange(x.size) if rows is None else np.asarray(rows)

    def at(i: int) -> str:
        return f"{source}: {row_word} {int(rows[i])}:"

    for name, col in (("distance", x), ("alignment", eta)):
        bad = np.nonzero(~np.isfinite(col))[0]
        if bad.size:
            raise InputError(f"{at(bad[0])} {name} is {float(col[bad[0]])}; every value must be a finite number")
    step = np.diff(x)
    bad = np.nonzero(step <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InputError(f"{at(i)} distance {float(x[i]):.6g} m does not increase "
                         f"(previous {float(x[i - 1]):.6g} m)")
    big = np.nonzero(np.abs(eta) > MAX_PLAUSIBLE_ALIGNMENT_M)[0]
    if big.size:
        i = int(big[0])
        raise InputError(f"{at(i)} alignment {float(eta[i]):.6g} is implausible in metres "
                         f"(|eta| must be <= {MAX_PLAUSIBLE_ALIGNMENT_M} m; is the column in mm?)")
    if max_gap_m is not None:
        gap = np.nonzero(step > max_gap_m)[0]
        if gap.size:
            i = int(gap[0]) + 1
            raise InputError(f"{at(i)} gap of {float(step[i - 1]):.6g} m before x = {float(x[i]):.6g} m "
                             f"exceeds {max_gap_m:.6g} m (a quarter of the shortest wavelength the run needs)")
    return MeasuredProfile(x, eta, source)


