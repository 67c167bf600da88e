"""Band-pass filtering and the sliding r.m.s. of running-stability assessment (EN 14363 practice).

The band-pass is a Butterworth filter applied forward and backward
(``scipy.signal.sosfiltfilt``): zero phase, power gain ``|H(f)|^4`` where ``H``
is one pass (:meth:`BandPass.power_gain`), so the mean square of a filtered
stationary signal is the integral of its one-sided PSD times that gain. The
sliding mean square integrates ``x^2`` over windows of fixed length by the
trapezoidal rule, with the window ends interpolated between samples, so that a
window is exactly its length whatever the sample spacing.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator.errors import InputError

#: Amplitude left of a filter transient when the edges are cut: e^-6.9 = 1e-3 of its start
#: (about the signal's amplitude), 1e-6 in mean square.
EDGE_DECAY = math.log(1e3)
#: Lowest lower band edge [Hz]: a band-pass needs a positive one, and below about 0.5 Hz the
#: track's long wavelengths (the quasi-static alignment) would dominate the band.
MIN_LOW_EDGE_HZ = 0.5


@dataclasses.dataclass(frozen=True)
class BandPass:
    """Zero-phase Butterworth band-pass [f_lo, f_hi] Hz at sample rate fs (``order`` per pass).

    Attributes
    ----------
    f_lo, f_hi : float
        Band edges [Hz] (-3 dB of one pass, -6 dB of the forward-backward filter).
    fs : float
        Sample rate [Hz].
    order : int
        Butterworth order of one pass (the band-pass has 2 order poles).
    """

    f_lo: float
    f_hi: float
    fs: float
    order: int = 2

    def __post_init__(self) -> None:
        if not (0 < self.f_lo < self.f_hi < 0.5 * self.fs):
            raise InputError(f"band-pass {self.f_lo:.4g}-{self.f_hi:.4g} Hz must lie inside (0, {0.5 * self.fs:.4g}) "
                             f"Hz, the Nyquist band at {self.fs:.4g} Hz")
        if not (isinstance(self.order, int) and 1 <= self.order <= 8):
            raise InputError(f"band-pass order {self.order!r} must be an integer from 1 to 8")

    @classmethod
    def around(cls, f0: float, half_width: float, fs: float, order: int = 2) -> "BandPass":
        """The band f0 +- half_width (the lower edge at least :data:`MIN_LOW_EDGE_HZ`)."""
        return cls(max(f0 - half_width, MIN_LOW_EDGE_HZ), f0 + half_width, fs, order)

    @property
    def sos(self) -> np.ndarray:
        from scipy.signal import butter

        return butter(self.order, [self.f_lo, self.f_hi], btype="bandpass", fs=self.fs, output="sos")

    def power_gain(self, f) -> np.ndarray:
        """Power gain ``|H(f)|^4`` of the forward-backward filter at frequencies f [Hz]."""
        from scipy.signal import sosfreqz

        f = np.atleast_1d(np.asarray(f, dtype=float))
        _, h = sosfreqz(self.sos, worN=f, fs=self.fs)
        return np.abs(h) ** 4

    @property
    def settling_time_s(self) -> float:
        """Time [s] for the slowest pole's transient to fall to 1e-3: the edge cut at each end of a record."""
        from scipy.signal import sos2zpk

        _, p, _ = sos2zpk(self.sos)
        sigma = (-np.log(np.abs(p))).min() * self.fs  # slowest decay rate [1/s]
        return EDGE_DECAY / sigma

    def apply(self, x, axis: int = -1) -> np.ndarray:
        """The zero-phase filtered signal (the record's ends carry transients: see :attr:`settling_time_s`)."""
        from scipy.signal import sosfiltfilt

        return sosfiltfilt(self.sos, np.asarray(x, dtype=float), axis=axis)

    @property
    def description(self) -> str:
        return (f"Butterworth band-pass {self.f_lo:.3g}-{self.f_hi:.3g} Hz, order {self.order} per pass, applied "
                f"forward and backward (zero phase, power gain |H|^4)")


def sliding_mean_square(x, dt: float, window_s: float, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Mean square of x over windows of ``window_s`` every ``step_s`` [s]; (ms (..., n_w), starts [s]).

    ``x`` (..., n) is sampled at t_k = k dt. The window [s, s + W] integrates
    x^2 by the trapezoidal rule, the cumulative integral interpolated linearly
    at s and s + W; windows start at 0, step, 2 step, ... while they fit in the
    record. For W and the step multiples of dt this is exactly the trapezoidal
    mean square of the samples inside the window.

    Raises
    ------
    InputError
        When the window is longer than the record.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[-1]
    T = (n - 1) * dt
    if not (window_s > 0 and step_s > 0):
        raise InputError(f"window {window_s!r} s and step {step_s!r} s must be > 0")
    if window_s > T * (1 + 1e-12):
        raise InputError(f"the window of {window_s:.4g} s is longer than the record of {T:.4g} s")
    n_w = int(math.floor((T - window_s) / step_s * (1 + 1e-12))) + 1
    starts = step_s * np.arange(n_w)
    sq = x * x
    cum = np.concatenate([np.zeros(x.shape[:-1] + (1,)), np.cumsum(0.5 * dt * (sq[..., 1:] + sq[..., :-1]), axis=-1)],
                         axis=-1)

    def at(t):
        u = np.clip(t / dt, 0.0, n - 1)
        i = np.minimum(np.floor(u).astype(int), n - 2)
        w = u - i
        return cum[..., i] * (1.0 - w) + cum[..., i + 1] * w

    return (at(starts + window_s) - at(starts)) / window_s, starts
