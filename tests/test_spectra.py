import math

import numpy as np
import pytest
from scipy.signal import get_window

from simulator.engine.ensemble import Chunk
from simulator.signals.spectra import (WelchAccumulator, chi2_band, compare_psd, hann_edof, n_segments,
                               welch, welch_segment_length, window_smoothed)


def test_accumulator_equals_scipy_welch_for_any_chunking():
    # Streaming must not change the estimate: same numbers as scipy.signal.welch
    # on the whole record (rounding only: 1e-13).
    rng = np.random.default_rng(0)
    n = 20_000
    acc, ef, er = rng.normal(size=(4, 3, n)), rng.normal(size=(4, n)), rng.normal(size=(4, n))
    for chunk in (3000, 1024, 777):
        W = WelchAccumulator(100.0, 1024, (0.0, 20.0))
        for j in range(0, n, chunk):
            W.accept(Chunk(range(4), j, acc[:, :, j:j + chunk], ef[:, j:j + chunk], er[:, j:j + chunk], None))
        W.end_block()
        for i, x in enumerate([acc[:, 0], acc[:, 1], acc[:, 2], ef, er]):
            f, P = welch(x, 100.0, 1024)
            np.testing.assert_allclose(W.psd_sum[i], P.sum(axis=0), rtol=1e-12)
            np.testing.assert_allclose(np.array(W.band_mean_square)[:, i],
                                       P[:, f <= 20.0].sum(axis=1) * (100.0 / 1024), rtol=1e-12)
        assert W.segments == n_segments(n, 1024) and W.count == 4


def test_window_smoothed_against_direct_convolution():
    # Independent: the DTFT of the Hann window summed directly, the reference
    # convolved with it by a fine trapezoid rule; the kernel integrates to 1.
    fs, N = 50.0, 256
    ref = lambda f: 1.0 / (1.0 + (f - 3.0) ** 2 / 0.04)  # a sharp peak at 3 Hz
    f = np.fft.rfftfreq(N, 1 / fs)[:40]
    ours = window_smoothed(ref, f, fs, N)
    w = get_window("hann", N)
    d = np.linspace(-24 * fs / N, 24 * fs / N, 24 * 64 * 2 + 1)
    W2 = np.abs(np.exp(-2j * np.pi * np.outer(d, np.arange(N)) / fs) @ w) ** 2 / (fs * np.sum(w**2))
    direct = np.array([np.trapezoid(ref(np.abs(fm - d)) * W2, d) for fm in f])
    direct[0] *= 0.5
    np.testing.assert_allclose(ours, direct, rtol=2e-3)  # 16 vs 64 points per bin
    np.testing.assert_allclose(window_smoothed(lambda x: np.ones_like(x), f[1:], fs, N), 1.0, rtol=1e-6)


def test_edof_and_bands():
    assert hann_edof(1) == 2.0
    lo, hi = chi2_band(2.0, 0.99)
    # chi2(2) / 2 is Exp(1): its quantile at probability a is -ln(1 - a).
    assert lo == pytest.approx(-np.log(0.995), rel=1e-9)
    assert hi == pytest.approx(-np.log(0.005), rel=1e-9)
    assert welch_segment_length(1000.0, 10**6, 0.6) == 8192  # 4 bins per 0.6 Hz -> df <= 0.15 Hz


def test_compare_psd_detects_a_level_error():
    rng = np.random.default_rng(1)
    f = np.linspace(0.5, 20, 300)
    ref = np.exp(-f / 5)
    est = ref * rng.chisquare(100, f.size) / 100
    assert compare_psd(f, est, ref, 100.0, (0.5, 20)).passed
    bad = compare_psd(f, 1.1 * est, ref, 100.0, (0.5, 20))
    assert not bad.passed and bad.log_ratio_z > 3


def test_streaming_fir_decimator_equals_one_pass_for_any_chunking():
    """Each output is the same dot product of the same inputs whatever the chunk boundaries: equal,
    bit for bit, to the same decimator fed the whole record at once (one stage, q = 7; two stages,
    q = 12), and to scipy.signal.upfirdn over the whole record from the first output whose history
    lies inside the record to rounding (another summation order: 1e-13)."""
    from scipy.signal import upfirdn

    from simulator.signals.decimation import StreamingFIRDecimator

    x = np.random.default_rng(0).standard_normal((3, 20000))
    cuts = ((0, 100), (100, 4196), (4196, 4197), (4197, 12000), (12000, 20000))
    q = 7
    whole = upfirdn(StreamingFIRDecimator(q).taps, x, down=q, axis=1)
    d = StreamingFIRDecimator(q)
    got = np.concatenate([d(x[:, a:b]) for a, b in cuts], axis=1)
    assert got.shape[1] == (20000 - 1) // q + 1 - d.first
    np.testing.assert_array_equal(got, StreamingFIRDecimator(q)(x))
    np.testing.assert_allclose(got, whole[:, d.first:d.first + got.shape[1]], rtol=0, atol=1e-13)
    d2 = StreamingFIRDecimator(12)
    assert len(d2.stages) == 2
    got = np.concatenate([d2(x[:, a:b]) for a, b in cuts], axis=1)
    np.testing.assert_array_equal(got, StreamingFIRDecimator(12)(x))


def test_decimated_accumulator_equals_welch_of_the_decimated_record():
    """decimation = q: the accumulator's PSD is scipy.signal.welch of the FIR-decimated record at fs / q
    (to rounding: the segments' FFTs are summed in another order); its reference is the decimated one."""
    from simulator.signals.decimation import StreamingFIRDecimator
    from simulator.signals.spectra import decimated_reference

    rng = np.random.default_rng(1)
    fs, q, nperseg = 800.0, 8, 64
    n_r, n = 3, 40000
    y = rng.standard_normal((n_r, 1, n))
    acc = WelchAccumulator(fs, nperseg, channels=("y", "eta_front", "eta_rear"), units=("1", "m", "m"),
                           decimation=q)
    for s0 in range(0, n, 4096):
        acc.accept(Chunk(range(n_r), s0, y[:, :, s0:s0 + 4096], y[:, 0, s0:s0 + 4096], y[:, 0, s0:s0 + 4096], None))
    acc.end_block()
    fir = StreamingFIRDecimator(q)
    yd = StreamingFIRDecimator(q)(y[:, 0])  # the whole record at once
    f, P = welch(yd, fs / q, nperseg)
    np.testing.assert_allclose(acc.freqs, f)
    np.testing.assert_allclose(acc.mean_psd[0], P.mean(axis=0), rtol=1e-12)
    # white noise of variance 1: one-sided PSD 2 / fs, through the FIR's gain plus its aliases. In
    # the pass band (up to 0.8 of the new Nyquist frequency) the gain is 1 within 5e-4 in power and
    # the aliases are 64 dB down; the estimate agrees with the reference there within 3 standard
    # errors of the mean over the bins (nu per bin from the Hann/50 % formula, 3 realisations;
    # neighbouring bins are correlated, which the 4 / 9 factor of HANN_BIN_CORRELATION bounds).
    ref = decimated_reference(lambda u: np.full(np.shape(u), 2.0 / fs), fs, q, lambda u: fir.power_gain(u, fs))
    band = (f > 0) & (f <= 0.8 * 0.5 * fs / q)
    r = ref(f[band])
    assert np.all(np.abs(r / (2.0 / fs) - 1) < 5e-4)
    ratio = acc.mean_psd[0][band] / r
    nu = hann_edof(acc.segments) * n_r
    se = np.sqrt(2.0 / nu) * np.sqrt((1 + 2 * 4 / 9) / band.sum())
    assert abs(ratio.mean() - 1) < 3 * se
    assert r[-1] > 0.99 * 2.0 / fs and ref(np.array([0.49 * fs / q]))[0] < 0.9 * 2.0 / fs  # the transition


# Calibration of the level and bin criteria on an exactly Gaussian process (issue 17, item 2) --------------

def _white_noise_checks(seeds, n_real=4, K=8, nperseg=256, fs=100.0, sigma=0.3):
    """compare_psd of the ensemble-mean Welch PSD of Gaussian white noise against its true one-sided PSD
    2 sigma^2 / fs, for each seed: the (log-ratio z, fraction outside) pairs."""
    from simulator.signals import spectra

    n = nperseg // 2 * (K + 1)
    nu = n_real * spectra.hann_edof(spectra.n_segments(n, nperseg))
    out = []
    for seed in seeds:
        x = np.random.default_rng(seed).normal(0.0, sigma, (n_real, n))
        f, P = spectra.welch(x, fs, nperseg)
        est = P.mean(axis=0)
        ref = np.full_like(est, 2 * sigma**2 / fs)
        # inside 1 Hz .. 0.45 fs: away from DC and Nyquist, whose bins are not chi-square(nu)
        chk = spectra.compare_psd(f, est, ref, nu, (1.0, 0.45 * fs))
        out.append((chk.log_ratio_z, chk.fraction_outside, chk.compared_bins, nu))
    return np.array(out)


def test_level_z_is_standard_normal_on_a_gaussian_process():
    # 300 seeds of Gaussian white noise: the level z must have mean 0 and variance 1. Bounds from the
    # statistics of 300 samples: the mean within 4 SE (4 / sqrt(300) = 0.23); the variance inside the
    # chi-square(299) 99.9 % band (0.74-1.29); measured: mean -0.08, variance 0.92 (nu = 61, M = 113
    # bins). Fails when the Hann bin correlation is dropped (the statistic's variance is then taken
    # 1 + 2 (4/9 + 1/36) = 1.94 times too small: measured z variance 1.78) or the log bias
    # psi(nu/2) - log(nu/2) is left out (measured mean -0.77, 13 SE).
    from scipy.stats import chi2

    r = _white_noise_checks(range(300))
    z = r[:, 0]
    S = z.size
    assert abs(z.mean()) < 4 / math.sqrt(S), z.mean()
    lo, hi = chi2.ppf(0.0005, S - 1) / (S - 1), chi2.ppf(0.9995, S - 1) / (S - 1)
    assert lo < z.var(ddof=1) < hi, z.var(ddof=1)


def test_level_z_fails_without_its_corrections(monkeypatch):
    # The calibration above must be able to fail: the same seeds with either correction removed.
    from scipy.special import digamma, polygamma
    from scipy.stats import chi2

    from simulator.signals import spectra

    monkeypatch.setattr(spectra, "HANN_BIN_CORRELATION", (0.0, 0.0))
    z = _white_noise_checks(range(300))[:, 0]
    assert z.var(ddof=1) > chi2.ppf(0.9995, 299) / 299  # the variance test rejects it
    monkeypatch.undo()
    r = _white_noise_checks(range(300))
    z, M, nu = r[:, 0], r[0, 2], r[0, 3]
    bias = digamma(nu / 2) - math.log(nu / 2)
    sd = math.sqrt(polygamma(1, nu / 2) * (1 + 2 * sum(spectra.HANN_BIN_CORRELATION)) / M)
    z_no_bias = z + bias / sd  # the statistic without the bias correction
    assert abs(z_no_bias.mean()) > 4 / math.sqrt(z.size)


def test_bin_fraction_matches_the_stated_rate_on_a_gaussian_process():
    # 99 % chi-square band: 1 % of the bins outside on average. Over 300 seeds x M bins the mean fraction
    # has SE sqrt(p (1 - p) / (S M)) inflated by the bin correlation (1 + 2 sum rho = 1.94, a
    # variance factor): within 4 such SE of 0.01. The chi-square(nu) law of a Welch bin is itself an
    # approximation (Welch's edof), which this bound also checks.
    r = _white_noise_checks(range(300))
    frac, M = r[:, 1], r[0, 2]
    se = math.sqrt(0.01 * 0.99 * 1.94 / (frac.size * M))
    assert abs(frac.mean() - 0.01) < 4 * se, (frac.mean(), se)
