"""Welch PSD estimates, their confidence bands, and comparisons with a reference PSD.

All PSDs here are one-sided densities per Hz (or per cycle/m for profiles), the
form ``scipy.signal.welch(..., scaling="density")`` returns: the variance is the
plain integral over [0, fs/2]. Conversions from the paper's convention are in
:mod:`simulator.track.psd`.

Welch settings: Hann window, 50 % overlap, no detrending (the processes are
zero-mean and detrending would bias the lowest bins).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable

import numpy as np

from simulator.errors import InputError

#: Correlation coefficients between the squared magnitudes of Hann-windowed DFT
#: bins one and two bins apart (white-noise values: ``|(-1/4)/(3/8)|^2 = 4/9`` and
#: ``|(1/16)/(3/8)|^2 = 1/36`` from the DFT of w^2 for the Hann window).
HANN_BIN_CORRELATION = (4.0 / 9.0, 1.0 / 36.0)


def n_segments(n: int, nperseg: int) -> int:
    """Number K of 50 %-overlapping segments of length nperseg (even) in n samples."""
    nperseg = _check_even(nperseg)
    if n < nperseg:
        raise InputError(f"Welch segments of {nperseg} samples need at least that many samples (have {n})")
    step = nperseg // 2
    return (n - nperseg) // step + 1


def _check_even(nperseg) -> int:
    # 50 % overlap exactly (and so scipy.signal.welch's segments, and hann_edof's correlation 1/18)
    # only for an even length: an odd one would step by nperseg // 2 here and nperseg - nperseg // 2 there
    try:
        ok = not isinstance(nperseg, bool) and float(nperseg).is_integer() and nperseg >= 2 and int(nperseg) % 2 == 0
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise InputError(f"Welch segment length nperseg = {nperseg!r} must be an even integer >= 2 (50 % overlap)")
    return int(nperseg)


def hann_edof(K: int) -> float:
    """Equivalent degrees of freedom of a Hann/50 % Welch average of K segments.

    nu = 36 K^2 / (19 K - 1) (Welch 1967, via the overlap correlation 1/18 of
    Hann segments at 50 % overlap). Sums over independent realisations.
    """
    K = np.asarray(K, dtype=float)
    return 36.0 * K**2 / (19.0 * K - 1.0)


def chi2_band(nu: float, confidence: float = 0.99) -> tuple[float, float]:
    """Two-sided band (lo, hi) of estimate / true PSD for a chi-square(nu)/nu estimate."""
    from scipy.stats import chi2

    a = 0.5 * (1 - confidence)
    return float(chi2.ppf(a, nu) / nu), float(chi2.ppf(1 - a, nu) / nu)


def welch(x: np.ndarray, fs: float, nperseg: int, axis: int = -1) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD (one-sided, per unit of fs) along ``axis``: Hann, 50 % overlap, no detrend."""
    from scipy.signal import welch as _welch

    return _welch(x, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                  detrend=False, scaling="density", axis=axis)


@functools.lru_cache(maxsize=16)
def _hann_kernel(nperseg: int, oversample: int, half_width_bins: int) -> np.ndarray:
    """``|W(d)|^2`` / sum w^2 of the periodic Hann window at d = k fs / (nperseg oversample),
    k = -half_width_bins oversample .. +half_width_bins oversample (a zero-padded FFT
    evaluates the DTFT exactly on that grid)."""
    from scipy.signal import get_window

    w = get_window("hann", nperseg)
    W2 = np.abs(np.fft.fft(w, nperseg * oversample)) ** 2 / np.sum(w**2)
    k = np.arange(-half_width_bins * oversample, half_width_bins * oversample + 1)
    return W2[k % W2.size]


def decimated_reference(reference: Callable, fs: float, q: int, gain: Callable, aliases: int = 2) -> Callable:
    """The one-sided PSD [unit/Hz] after a decimating filter: what a Welch estimate at fs / q estimates.

    A signal of one-sided PSD ``reference(u)`` sampled at ``fs`` passes a filter of
    power gain ``gain(u)`` and every q-th sample is kept: at f in [0, fs / 2q] the
    the result has gain(f) reference(f) plus the aliases gain(u) reference(u) of
    u = k fs / q - f and k fs / q + f, k = 1 .. ``aliases`` (u up to fs / 2). With
    :class:`simulator.signals.decimation.StreamingFIRDecimator` the aliases of the
    band's bins lie in its stop band (at least 64 dB down); the two nearest pairs
    are kept, the others are below 4e-7 of their PSD.
    """
    if q == 1:
        return reference
    fs_out = fs / q

    def ref(f):
        f = np.asarray(f, dtype=float)

        def term(u):
            inside = (u >= 0) & (u <= 0.5 * fs)
            r = np.asarray(reference(np.where(inside, u, 0.0)), dtype=float)
            g = np.where(inside, gain(np.where(inside, u, 0.0)), 0.0)
            return r * (g[:, None] if r.ndim == 2 else g)

        total = term(f)
        for k in range(1, aliases + 1):
            total = total + term(k * fs_out - f) + term(k * fs_out + f)
        return total

    return ref


def window_smoothed(reference: Callable[[np.ndarray], np.ndarray], freqs: np.ndarray, fs: float,
                    nperseg: int, oversample: int = 16, half_width_bins: int = 24) -> np.ndarray:
    """Expected Welch estimate of a process with one-sided PSD ``reference(f)`` [unit/Hz].

    E[welch](f) = integral S1(``|f - d|``) K(d) dd for f > 0 (half that at f = 0, which
    scipy does not double), with K(d) = ``|W(d)|^2`` / (fs sum w^2) the Hann
    window's spectral window, which integrates to 1: the resolution bias a true
    PSD picks up. The ``|.|`` folds the negative-frequency lobe onto positive
    frequencies, as the one-sided estimate does. K is applied over
    +-``half_width_bins`` bins (Hann sidelobes fall as 1/f^3: the neglected tail
    holds < 1e-6 of K's mass) on a grid ``oversample`` times finer than the bins.

    Parameters
    ----------
    reference : callable
        f [Hz] (1-D) -> one-sided PSD [unit/Hz] (0 where the process has no
        power), shape (n,) or (n, m) for m channels at once.
    freqs : ndarray
        Bin frequencies of the estimate [Hz].
    fs : float
        Sampling frequency [Hz].
    nperseg : int
        Segment length.

    Returns
    -------
    ndarray, shape (n_f,) or (n_f, m)
    """
    step = fs / nperseg / oversample
    d = np.arange(-half_width_bins * oversample, half_width_bins * oversample + 1) * step
    kernel = _hann_kernel(nperseg, oversample, half_width_bins) / fs * step
    freqs = np.asarray(freqs, dtype=float)
    nu = np.abs(freqs[:, None] - d[None, :]).ravel()
    q = nu / step
    iq = np.round(q)
    if np.all(np.abs(q - iq) < 1e-6):
        # Bin frequencies sit on the fine grid, so every |f - d| is a multiple of
        # the step: evaluate the reference once per distinct value.
        uniq, inverse = np.unique(iq.astype(np.int64), return_inverse=True)
        S = np.asarray(reference(uniq * step))[inverse.ravel()]
    else:
        S = np.asarray(reference(nu))
    S = S.reshape((freqs.size, d.size) + S.shape[1:])
    out = np.einsum("fd...,d->f...", S, kernel)
    half = (freqs == 0).reshape((-1,) + (1,) * (out.ndim - 1))
    return np.where(half, 0.5 * out, out)


@dataclasses.dataclass(frozen=True)
class PSDCheck:
    """Comparison of a Welch estimate with a reference, and its error rates.

    Attributes
    ----------
    fraction_outside : float
        Share of compared bins outside the chi-square band of the reference.
    allowed_fraction : float
        Acceptance limit on ``fraction_outside``.
    log_ratio_z : float
        z-score of the mean log(estimate / reference), bias-corrected, with a
        variance that accounts for the correlation of neighbouring Hann bins.
    z_limit : float
        Acceptance limit on ``|log_ratio_z|``.
    nu : float
        Equivalent degrees of freedom per bin.
    band : (float, float)
        The chi-square band (ratio lo, hi) at ``confidence``.
    confidence : float
    compared_bins, excluded_bins : int
        Bins compared; bins excluded because the reference is negligible there.
    excluded_frequencies : ndarray
        The excluded bins' frequencies.
    passed : bool
    detectable_level_error : float
        Relative level error the log-ratio test detects half the time at this size.
    """

    fraction_outside: float
    allowed_fraction: float
    log_ratio_z: float
    z_limit: float
    nu: float
    band: tuple[float, float]
    confidence: float
    compared_bins: int
    excluded_bins: int
    excluded_frequencies: np.ndarray
    passed: bool
    detectable_level_error: float


def compare_psd(freqs: np.ndarray, estimate: np.ndarray, reference: np.ndarray, nu: float,
                f_band: tuple[float, float], confidence: float = 0.99, allowed_fraction: float = 0.05,
                z_limit: float = 3.0, negligible: float = 1e-3) -> PSDCheck:
    """Check a Welch estimate against its expected value, bin by bin and in level.

    Bins inside ``f_band`` where the reference is below ``negligible`` times its
    median there (geometric-filter notches, band edges) are excluded and reported.

    The bin test: each bin's ratio estimate/reference is chi-square(nu)/nu; the
    share outside the two-sided ``confidence`` band must be <= allowed_fraction.
    The level test: the mean of log(ratio) over M bins has expectation
    psi(nu/2) - log(nu/2) and variance psi'(nu/2) (1 + 2 sum rho_k) / M, rho_k
    the correlations of neighbouring Hann bins (:data:`HANN_BIN_CORRELATION`).
    Its false-alarm rate is 2 Phi(-z_limit) (0.27 % at 3).
    """
    from scipy.special import digamma, polygamma

    freqs, estimate, reference = map(np.asarray, (freqs, estimate, reference))
    inside = (freqs >= f_band[0]) & (freqs <= f_band[1])
    if not np.any(inside):
        raise InputError(f"no Welch bin inside {f_band!r} Hz")
    ref_in = reference[inside]
    floor = negligible * np.median(ref_in[ref_in > 0]) if np.any(ref_in > 0) else np.inf
    keep = inside & (reference > floor)
    excluded = inside & ~keep
    ratio = estimate[keep] / reference[keep]
    lo, hi = chi2_band(nu, confidence)
    frac = float(np.mean((ratio < lo) | (ratio > hi)))
    M = int(keep.sum())
    with np.errstate(divide="ignore"):  # a zero estimate (a stopped run): log -inf, z -inf, failed, no warning
        mean_log = float(np.mean(np.log(ratio)))
    bias = float(digamma(nu / 2) - math.log(nu / 2))
    var = float(polygamma(1, nu / 2)) * (1 + 2 * sum(HANN_BIN_CORRELATION)) / M
    z = (mean_log - bias) / math.sqrt(var)
    passed = frac <= allowed_fraction and abs(z) <= z_limit
    return PSDCheck(frac, allowed_fraction, float(z), z_limit, float(nu), (lo, hi), confidence, M,
                    int(excluded.sum()), freqs[excluded], passed, float(math.expm1(z_limit * math.sqrt(var))))


def welch_segment_length(fs: float, n_available: int, bandwidth_hz: float, bins_per_bandwidth: float = 4.0) -> int:
    """Segment length for a Welch estimate that resolves a peak of the given half-power bandwidth.

    The bin spacing fs / nperseg is at most ``bandwidth_hz / bins_per_bandwidth``;
    nperseg is the next power of two, capped so that at least one segment fits.
    """
    if not bandwidth_hz > 0:
        raise InputError(f"bandwidth {bandwidth_hz!r} Hz must be > 0")
    need = fs * bins_per_bandwidth / bandwidth_hz
    nperseg = 1 << max(4, math.ceil(math.log2(need)))
    while nperseg > n_available and nperseg > 16:
        nperseg //= 2
    return int(nperseg)


def plan_inputs(plan) -> tuple:
    """The run's inputs (``plan.input_names``; the paper's two where a plan-like object names none)."""
    return tuple(getattr(plan, "input_names", ("eta_front", "eta_rear")))


def _chunk_input(chunk, name: str):
    """A chunk's input history by name (any object with ``eta_front``/``eta_rear`` for the paper's two)."""
    if name in ("eta_front", "eta_rear") and hasattr(chunk, name):
        return getattr(chunk, name)
    return chunk.input(name)


class WelchAccumulator:
    """Per-realisation Welch PSDs, accumulated from streamed chunks (an engine accumulator).

    For every channel (the run's outputs, then the two inputs eta_front and
    eta_rear) and every realisation it sums ``|FFT|^2`` of Hann-windowed,
    50 %-overlapping segments as the chunks arrive, so nothing longer than a
    segment is kept. At the end of each block of realisations the
    per-realisation PSDs are formed (one-sided, per Hz, exactly what
    scipy.signal.welch returns for the same record) and merged, in realisation
    order, into the ensemble sum; their band integrals are kept per realisation.

    The same merge serves a distributed run (:meth:`merge` of the blocks'
    :attr:`last_part`, in realisation order) and a resumed one (:meth:`restore`
    of a :meth:`checkpoint`): the sums are the same bits in every case.

    With ``decimation`` q > 1 every channel first passes the streaming FIR decimator
    (:class:`simulator.signals.decimation.StreamingFIRDecimator`): the estimate is made at
    fs / q, R times cheaper, of the filtered signal; its reference must carry the FIR's
    power gain and the aliases (:func:`decimated_reference`).

    Parameters
    ----------
    fs : float
        Sampling frequency [Hz] of the recorded chunks.
    nperseg : int
        Segment length, in samples at fs / decimation; even (50 % overlap exactly: an odd length
        is refused).
    band : (float, float), optional
        Band [Hz] of the per-realisation band integrals.
    channels : sequence of str, optional
        Channel names, in the order of the rows (default: the three frame
        accelerations and the two inputs).
    units : sequence of str, optional
        Each channel's unit (the PSD's unit is its square per Hz).
    decimation : int
        q: the estimate is made at fs / q.

    Attributes
    ----------
    freqs : ndarray (n_f,)
        Bin frequencies [Hz] of the estimate (the attributes below hold their values after the run).
    psd_sum : ndarray (n_channels, n_f)
        Sum over realisations of the per-realisation PSDs.
    count : int
        Realisations accumulated.
    band_mean_square : list of ndarray (n_channels,)
        Per realisation: sum of the PSD over the bins inside ``band`` times df.
    segments : int
        Segments K per realisation.
    last_part : dict or None
        The last block's per-realisation PSDs ``{"psd": (n_r, n_ch, n_f)}``.
    """

    wants_histories = True
    wants_states = False
    #: Name of the accumulator's checkpoint in a run file (``statistics/welch``).
    name = "welch"
    #: A growth run's stopped realisation reaches the sums as zeros (engine.ensemble), not NaN.
    stopped_fill = 0.0
    CHANNELS = ("frame_acceleration_centre", "frame_acceleration_front", "frame_acceleration_rear",
                "eta_front", "eta_rear")

    def __init__(self, fs: float, nperseg: int, band: tuple[float, float] | None = None, channels=None,
                 units=None, decimation: int = 1):
        from scipy.signal import get_window

        _check_even(nperseg)
        self.decimation = int(decimation)
        self.input_fs = float(fs)
        self.fs, self.nperseg, self.band = float(fs) / self.decimation, int(nperseg), band
        self._dec = None
        self.channels = tuple(channels) if channels is not None else self.CHANNELS
        #: The input channels (``eta_...``: the wheelsets' alignments), after the outputs.
        self.inputs = tuple(c for c in self.channels if c.startswith("eta_"))
        self.units = tuple(units) if units is not None else ("m/s^2",) * 3 + ("m", "m")
        if len(self.units) != len(self.channels):
            raise InputError("WelchAccumulator: one unit per channel")
        self.window = get_window("hann", self.nperseg)
        self.scale = 1.0 / (self.fs * np.sum(self.window**2))
        self.freqs = np.fft.rfftfreq(self.nperseg, 1.0 / self.fs)
        self.psd_sum = np.zeros((len(self.channels), self.freqs.size))
        self.count = 0
        self.band_mean_square: list[np.ndarray] = []
        self.segments = 0
        self.last_part = None
        self._buf = None
        self._acc = None

    @classmethod
    def for_plan(cls, plan, band=None) -> "WelchAccumulator":
        """The accumulator of a run: its outputs and inputs at 1/dt, the plan's segment length."""
        return cls(1.0 / plan.dt, plan.welch_nperseg, plan.effective_band_hz if band is None else band,
                   channels=plan.output_names + plan_inputs(plan),
                   units=tuple(o.unit for o in plan.outputs) + ("m",) * len(plan_inputs(plan)),
                   decimation=plan.welch_decimation)

    def input_gain(self, f) -> np.ndarray:
        """Power gain of the decimating FIR at f [Hz] (1 without decimation)."""
        from simulator.signals.decimation import StreamingFIRDecimator

        return StreamingFIRDecimator(self.decimation).power_gain(f, self.input_fs)

    @property
    def psd_units(self) -> tuple[str, ...]:
        """Unit of each channel's PSD (one-sided, per Hz)."""
        return tuple(f"({u})^2/Hz" if ("/" in u or "^" in u) else (f"{u}^2/Hz" if u != "1" else "1/Hz")
                     for u in self.units)

    def start(self, plan) -> None:
        pass

    def _push(self, data: np.ndarray) -> None:
        # data (n_ch, n_r, n_k); keep at most a segment of leftover samples.
        import scipy.fft

        buf = data if self._buf is None else np.concatenate([self._buf, data], axis=2)
        step = self.nperseg // 2
        n_seg = 0 if buf.shape[2] < self.nperseg else (buf.shape[2] - self.nperseg) // step + 1
        if n_seg:
            view = np.lib.stride_tricks.sliding_window_view(buf, self.nperseg, axis=2)
            seg = view[:, :, : (n_seg - 1) * step + 1: step] * self.window  # (n_ch, n_r, n_seg, nperseg)
            X = scipy.fft.rfft(seg, axis=-1, workers=-1)
            p = (X.real**2 + X.imag**2).sum(axis=2)
            self._acc = p if self._acc is None else self._acc + p
            self._nseg += n_seg
            buf = buf[:, :, n_seg * step:]
        self._buf = np.ascontiguousarray(buf)

    def accept(self, chunk) -> None:
        if self._buf is None and self._acc is None and self._dec is None:
            self._nseg = 0
        if getattr(chunk, "kernel", None) is not None and chunk.kernel.y is not None:
            self._accept_kernel(chunk.kernel)
            return
        data = np.concatenate([np.asarray(chunk.outputs).transpose(1, 0, 2)]
                              + [np.asarray(_chunk_input(chunk, name))[None] for name in self.inputs])
        if data.shape[0] != len(self.channels):
            raise InputError(f"WelchAccumulator of {len(self.channels)} channels got {data.shape[0]}")
        self._push_decimated(data)

    def _accept_kernel(self, k) -> None:
        """A chunk in the kernels' layout: time first, decimated before any transpose."""
        n_y, n_in = k.y.shape[1], len(self.inputs)
        if n_y + n_in != len(self.channels):
            raise InputError(f"WelchAccumulator of {len(self.channels)} channels got {n_y + n_in}")
        x = np.empty((k.n_k, n_y + n_in, k.n_r))
        x[:, :n_y] = k.y[:, :, :k.n_r]
        for j, name in enumerate(self.inputs):
            x[:, n_y + j] = k.eta(name)
        if self.decimation > 1:
            from simulator.signals.decimation import StreamingFIRDecimator

            if self._dec is None:  # a new block: its own filter history
                self._dec = StreamingFIRDecimator(self.decimation)
            x = self._dec.time_first(x.reshape(k.n_k, -1)).reshape(-1, n_y + n_in, k.n_r)
            if x.shape[0] == 0:
                return
        self._push(np.ascontiguousarray(x.transpose(1, 2, 0)))

    def _push_decimated(self, data) -> None:
        if self.decimation > 1:
            from simulator.signals.decimation import StreamingFIRDecimator

            if self._dec is None:  # a new block: its own filter history
                self._dec = StreamingFIRDecimator(self.decimation)
            n_ch, n_r, n_k = data.shape
            data = self._dec(data.reshape(n_ch * n_r, n_k)).reshape(n_ch, n_r, -1)
            if data.shape[2] == 0:
                return
        self._push(data)

    def block_psd(self) -> np.ndarray:
        """The current block's per-realisation one-sided PSDs, (n_channels, n_r, n_f)."""
        if self._acc is None:
            raise InputError(f"record too short for one Welch segment of {self.nperseg} samples")
        P = self._acc * (self.scale / self._nseg)
        P[..., 1:] *= 2.0
        if self.nperseg % 2 == 0:
            P[..., -1] /= 2.0
        return P

    def end_block(self, block=None) -> None:
        """Form the block's per-realisation PSDs and merge them (``block`` is not needed)."""
        P = self.block_psd()
        self.segments = self._nseg
        self.last_part = {"psd": np.ascontiguousarray(P.transpose(1, 0, 2)), "segments": self.segments}
        self.merge(self.last_part)
        self._buf = None
        self._acc = None
        self._dec = None

    def merge(self, part: dict) -> None:
        """Add a block's per-realisation PSDs ``part["psd"]`` (n_r, n_ch, n_f), in realisation order."""
        psd = np.asarray(part["psd"], dtype=float)
        for r in range(psd.shape[0]):  # realisation order: reproducible sums
            self.psd_sum += psd[r]
            self.count += 1
            if self.band is not None:
                self.band_mean_square.append(self.band_integral(psd[r]))
        self.segments = int(part.get("segments", self.segments))

    def checkpoint(self) -> dict:
        """The resumable state: sums, counts, band integrals, and the bins and channels they refer to."""
        return {"psd_sum": self.psd_sum.copy(), "count": int(self.count), "segments": int(self.segments),
                "band_mean_square": (np.asarray(self.band_mean_square, dtype=float) if self.band_mean_square
                                     else np.zeros((0, len(self.channels)))),
                "frequency": self.freqs, "nperseg": int(self.nperseg), "channels": self.channels,
                "psd_units": self.psd_units, "psd": self.mean_psd, "nu": self.nu,
                "decimation": int(self.decimation)}

    def restore(self, state: dict, source: str = "the checkpoint") -> None:
        """Continue from a :meth:`checkpoint` (``--resume``); refuses one of another setting."""
        freqs = np.asarray(state["frequency"], dtype=float)
        if int(state.get("decimation", 1)) != self.decimation:
            raise InputError(f"cannot resume {source}: its Welch estimate was made at 1/{state.get('decimation', 1)} "
                             f"of the sample rate, this run's at 1/{self.decimation}")
        if freqs.shape != self.freqs.shape or not np.allclose(freqs, self.freqs, rtol=1e-12, atol=0):
            raise InputError(f"cannot resume {source}: its Welch frequencies differ from this run's "
                             "(another segment length)")
        psd_sum = np.asarray(state["psd_sum"], dtype=float)
        if psd_sum.shape != self.psd_sum.shape:
            raise InputError(f"cannot resume {source}: its Welch sums have shape {psd_sum.shape}, this run's "
                             f"{self.psd_sum.shape} (other outputs?)")
        self.psd_sum = psd_sum.copy()
        self.count = int(state["count"])
        self.segments = int(state["segments"])
        bms = state.get("band_mean_square")
        self.band_mean_square = [np.asarray(row, dtype=float) for row in bms[: self.count]] if bms is not None \
            else []

    def band_integral(self, P: np.ndarray) -> np.ndarray:
        """Sum of a PSD over the bins inside ``band`` times the bin width [unit^2]."""
        lo, hi = self.band
        sel = (self.freqs >= lo) & (self.freqs <= hi)
        return P[..., sel].sum(axis=-1) * (self.fs / self.nperseg)

    def finish(self) -> None:
        pass

    @property
    def mean_psd(self) -> np.ndarray:
        """Ensemble-mean one-sided PSD per Hz, (n_channels, n_f)."""
        return self.psd_sum / max(self.count, 1)

    @property
    def nu(self) -> float:
        """Equivalent degrees of freedom of the ensemble mean per bin."""
        return float(hann_edof(self.segments) * self.count) if self.segments else 0.0
