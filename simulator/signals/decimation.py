"""Anti-alias decimation of sampled histories (``bogie export --decimate``).

A zero-phase linear-phase FIR (Kaiser window), pass band to 0.8 x the new
Nyquist frequency (ripple <= 1e-4), stop band from the new Nyquist frequency on
(attenuation >= 80 dB), applied by scipy.signal.resample_poly (polyphase, the
filter's delay compensated).
"""

from __future__ import annotations

PASSBAND = 0.8
ATTENUATION_DB = 80.0


class Decimator:
    """Zero-phase anti-alias FIR + down-sampling by ``q`` (see ``PASSBAND``, ``ATTENUATION_DB``)."""

    def __init__(self, q: int):
        from scipy.signal import firwin, kaiserord

        self.q = q
        if q == 1:
            self.taps = None
            self.margin = 0
            return
        # Transition from PASSBAND x the new Nyquist to the new Nyquist (fractions of the input Nyquist).
        width = (1.0 - PASSBAND) / q
        numtaps, beta = kaiserord(ATTENUATION_DB, width)
        numtaps |= 1  # odd: a symmetric (type I) filter with an integer delay
        self.taps = firwin(numtaps, (1.0 + PASSBAND) / (2 * q), window=("kaiser", beta))
        # Samples either side of the window that the filter reaches, a multiple of q.
        half = numtaps // 2
        self.margin = -(-half // q) * q

    @property
    def description(self) -> str:
        if self.q == 1:
            return "none"
        return (f"zero-phase FIR, {self.taps.size} taps (Kaiser), pass band to {PASSBAND:g} x the new Nyquist "
                f"frequency, >= {ATTENUATION_DB:g} dB from the new Nyquist frequency; scipy.signal.resample_poly")

    def __call__(self, x, lead: int, n_out: int):
        """Decimate ``x`` whose first ``lead`` samples (a multiple of q) precede the window."""
        import numpy as np
        from scipy.signal import resample_poly

        if self.q == 1:
            return np.asarray(x[lead:lead + n_out], dtype=float)
        y = resample_poly(np.asarray(x, dtype=float), 1, self.q, window=self.taps)
        j = lead // self.q
        return y[j:j + n_out]


class StreamingDecimator:
    """A causal anti-alias low-pass and every q-th sample, chunk by chunk (the assessment's records).

    Butterworth of order :attr:`ORDER` with its cut-off at :attr:`CUTOFF` x the
    new sample rate, run by ``scipy.signal.sosfilt`` with its state carried from
    chunk to chunk and started in the steady state of the first sample; then
    the samples whose absolute index is a multiple of q. Its power gain
    (:meth:`power_gain`) enters every prediction of the decimated records; its
    group delay (:meth:`group_delay_s`) shifts them in time by a few
    hundredths of a second, which the callers subtract from their times.

    Parameters
    ----------
    q : int
        Decimation factor (1: the samples are passed through unfiltered).
    fs : float
        Input sample rate [Hz].
    """

    ORDER = 8
    CUTOFF = 0.3

    def __init__(self, q: int, fs: float):
        self.q, self.fs = int(q), float(fs)
        self._zi = None
        self._next = 0  # absolute index of the next input sample
        if self.q > 1:
            from scipy.signal import butter

            self.sos = butter(self.ORDER, self.CUTOFF * self.fs / self.q, fs=self.fs, output="sos")

    @property
    def fs_out(self) -> float:
        return self.fs / self.q

    def power_gain(self, f):
        """``|H(f)|^2`` of the anti-alias filter (1 without decimation)."""
        import numpy as np

        f = np.atleast_1d(np.asarray(f, dtype=float))
        if self.q == 1:
            return np.ones_like(f)
        from scipy.signal import sosfreqz

        return np.abs(sosfreqz(self.sos, worN=f, fs=self.fs)[1]) ** 2

    def group_delay_s(self, f: float) -> float:
        """Group delay [s] of the anti-alias filter at f [Hz] (0 without decimation)."""
        import numpy as np

        if self.q == 1:
            return 0.0
        from scipy.signal import sosfreqz

        df = 1e-3 * max(f, 1.0)
        _, h = sosfreqz(self.sos, worN=np.array([f - df, f + df]), fs=self.fs)
        return float(-(np.unwrap(np.angle(h))[1] - np.unwrap(np.angle(h))[0]) / (2 * np.pi * 2 * df))

    def __call__(self, chunk):
        """Decimate the next chunk (rows, n) of the record; (rows, m) samples at absolute indices j q."""
        import numpy as np

        x = np.asarray(chunk, dtype=float)
        n0, n = self._next, x.shape[-1]
        self._next += n
        if self.q == 1:
            return x
        from scipy.signal import sosfilt, sosfilt_zi

        if self._zi is None:
            self._zi = sosfilt_zi(self.sos)[:, None, :] * x[None, :, 0, None]
        y, self._zi = sosfilt(self.sos, x, axis=-1, zi=self._zi)
        first = (-n0) % self.q
        return y[:, first::self.q]


class _FIRStage:
    """One streaming stage y_j = sum_k h[k] x[j q - k] (j counted from the stage's first input).

    Works time-first: chunks (n, R), R signals contiguous. Outputs whose history would
    reach before the first input are never produced (``first`` of them); chunk
    boundaries do not change an output (:func:`simulator.signals._kernels.fir_decimate`).
    """

    def __init__(self, taps, q: int):
        import numpy as np

        self.taps, self.q = np.ascontiguousarray(taps, dtype=float), int(q)
        self.first = (self.taps.size - 1) // self.q + 1
        self._buf = None
        self._b0 = 0  # index of _buf[0] (a multiple of q)
        self._next = self.first

    def __call__(self, x):
        import numpy as np

        from simulator.signals._kernels import fir_decimate

        buf = x if self._buf is None else np.concatenate([self._buf, x], axis=0)
        end = self._b0 + buf.shape[0]
        last = (end - 1) // self.q  # the last output whose newest input has arrived
        if last < self._next:
            self._buf = buf
            return np.empty((0, x.shape[1]))
        out = np.empty((last + 1 - self._next, buf.shape[1]))
        fir_decimate(np.ascontiguousarray(buf), self.taps, self.q, self._next, self._b0, out)
        self._next = last + 1
        keep = max(0, (self._next * self.q - (self.taps.size - 1)) // self.q * self.q)
        self._buf = np.ascontiguousarray(buf[keep - self._b0:])
        self._b0 = keep
        return out


def _first_stage_taps(q1: int, passband: float):
    """Kaiser FIR of the first of two stages (decimation q1, then 2): pass band to ``passband`` x the
    final Nyquist frequency, stop band (80 dB) from where the second stage's alias would reach it."""
    from scipy.signal import firwin, kaiserord

    # rates in units of the input Nyquist frequency: final Nyquist 1 / (2 q1), first-stage rate 2 / q1
    f_pass = passband / (2 * q1)
    f_stop = 2.0 / q1 - f_pass
    numtaps, beta = kaiserord(ATTENUATION_DB, f_stop - f_pass)
    return firwin(numtaps | 1, 0.5 * (f_pass + f_stop), window=("kaiser", beta))


class StreamingFIRDecimator:
    """Streaming decimation by ``q`` with linear-phase FIRs (the Welch estimates' records).

    q even and >= 4: two stages, q / 2 then 2. The first is short: its transition may
    reach from the final pass band to where its alias would fold back into it (2 x the
    final rate minus the pass band), about 8 multiplications per input sample (a
    single FIR of factor q costs 50); the second is the :class:`Decimator` FIR of
    factor 2 at the intermediate rate. Otherwise one stage, the :class:`Decimator` FIR
    of factor q. The pass band reaches 0.8 x the final Nyquist frequency. Output j is a dot product of the
    same inputs whatever the chunk boundaries (bit-identical streaming); outputs whose
    history would reach before the record are never produced. Rows are independent
    signals (channels x realisations).

    :meth:`power_gain` (the cascade's, ``|H1(f)|^2 |H2(f)|^2`` with H2 at the intermediate
    rate) enters the reference of every estimate made from the output. Measured: pass band
    within 4.2e-4 of 1 in power, aliases at most 3.9e-7 (-64 dB) for q = 32.
    """

    def __init__(self, q: int):
        import numpy as np

        self.q = int(q)
        if self.q == 1:
            self.stages = []
        elif self.q % 2 == 0 and self.q >= 4:
            self.stages = [(_first_stage_taps(self.q // 2, PASSBAND), self.q // 2), (Decimator(2).taps, 2)]
        else:
            self.stages = [(Decimator(self.q).taps, self.q)]
        self._run = None
        # final-rate samples lost at the start of a record, each stage's in final-rate samples
        self.first, later = 0, 1
        for taps, q_s in reversed(self.stages):
            self.first += -(-_FIRStage(taps, q_s).first // later)
            later *= q_s

    @property
    def taps(self):
        """The single stage's taps (one stage only)."""
        if len(self.stages) != 1:
            raise AttributeError("a two-stage decimator has no single set of taps")
        return self.stages[0][0]

    def power_gain(self, f, fs: float):
        """``|H(f)|^2`` of the cascade at frequencies f [Hz] for the input rate fs [Hz]."""
        import numpy as np
        from scipy.signal import freqz

        f = np.atleast_1d(np.asarray(f, dtype=float))
        g = np.ones_like(f)
        rate = float(fs)
        for taps, q_s in self.stages:
            g = g * np.abs(freqz(taps, worN=f, fs=rate)[1]) ** 2
            rate /= q_s
        return g

    def time_first(self, chunk):
        """The outputs (m, R) that the next chunk (n, R) of the record completes (R signals)."""
        import numpy as np

        x = np.asarray(chunk, dtype=float)
        if not self.stages:
            return x
        if self._run is None:
            self._run = [_FIRStage(taps, q_s) for taps, q_s in self.stages]
        for stage in self._run:
            x = stage(x)
            if x.shape[0] == 0:
                return x
        return x

    def __call__(self, chunk):
        """The outputs (rows, m) that the next chunk (rows, n) of the record completes."""
        import numpy as np

        return np.ascontiguousarray(self.time_first(np.asarray(chunk, dtype=float).T).T)
