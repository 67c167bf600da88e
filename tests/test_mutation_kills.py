"""Tests written to kill mutants that survived mutation testing (issue 17; docs/testing.md).

Each test's expected values come from outside the code under test: an independent assembly of
the model (``tests/reference_model.py``) decomposed by another eigen-solver (scipy.linalg.eig),
the definitions in the docstrings, and identities that hold for any complex number.
"""

from __future__ import annotations

import math
import pathlib
import re
import sys

import numpy as np
import pytest
import scipy.linalg
from scipy.stats import chi2

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import reference_model as R  # noqa: E402

from simulator import Y32  # noqa: E402
from simulator.errors import InputError  # noqa: E402
from simulator.model.frequency_response import (frequency_response, input_combination_zeros,  # noqa: E402
                                                output_response, peak_frequency)
from simulator.model.matrices import COORDINATES  # noqa: E402
from simulator.model.stability import (critical_speed, critical_speed_sweep, mode_name,  # noqa: E402
                                       modes)
from simulator.signals.spectra import (chi2_band, compare_psd, decimated_reference,  # noqa: E402
                                       n_segments, welch, welch_segment_length, window_smoothed)

# Y32 at 1 m/s: the creep damping f/V is so large that four modes are real (overdamped) and one
# mode has |lambda| = 0.33 1/s < 1; at 70 m/s every mode oscillates; with b = 0.8 m, a = 1.1 m
# at 20 m/s six are real. Y32's a = 1.28 m, so scaling the angles by a is visible.
CASES = [(Y32, 1.0), (Y32, 70.0), (Y32.replace(b=0.8, a=1.1), 20.0)]


def _reference_modes(p, V):
    """(eigenvalue, displacement part of the eigenvector with angles times a) of every mode of
    the reference model: real eigenvalues once, complex pairs by their Im > 0 member."""
    A, _ = R.bogie(p).state_matrix(V)  # per-body order [q_0, q_0', q_1, q_1', ...]
    lam, vec = scipy.linalg.eig(A)
    disp = vec[0::2, :] * np.array([1.0, p.a, 1.0, p.a, 1.0, p.a])[:, None]
    keep = (lam.imag > 0) | (lam.imag == 0)  # LAPACK returns real eigenvalues with Im exactly 0
    return lam[keep], disp[:, keep].T


@pytest.mark.parametrize("p, V", CASES, ids=["Y32-1mps", "Y32-70mps", "b0.8-a1.1-20mps"])
def test_modes_against_an_independent_eigen_decomposition(p, V):
    # Expected: the reference model's A decomposed by scipy (LAPACK zgeev/dgeev, another assembly
    # and another driver than modes' numpy.linalg.eig on the package's A). The two agree to
    # ~1e-12 relative in the eigenvalues here (checked: at most 1.6e-12); the tolerances, 1e-9 for
    # eigenvalues and 1e-7 for mode shapes (the closest pair, 0.13 1/s apart at |lambda| = 1.5e4,
    # amplifies eigenvector rounding by ~1e5), bound that solver-to-solver difference only.
    m = modes(p, V)
    lam_ref, shape_ref = _reference_modes(p, V)
    assert m.speed == V
    # One entry per real eigenvalue or conjugate pair: 12 = n_real + 2 n_pairs.
    assert len(m.eigenvalues) == len(lam_ref)
    assert np.sum(m.eigenvalues.imag == 0) + 2 * np.sum(m.eigenvalues.imag != 0) == 12
    assert np.all(m.eigenvalues.imag >= 0)
    for arr in (m.frequency_hz, m.natural_frequency_hz, m.damping_ratio, m.shares):
        assert arr.dtype == np.float64  # a float array, not an object array with None in it
    for i, lam in enumerate(m.eigenvalues):
        k = int(np.argmin(np.abs(lam_ref - lam)))
        assert abs(lam_ref[k] - lam) <= 1e-9 * abs(lam)
        # Definitions of the Modes docstring, evaluated on the reference eigenvalue.
        # (Errors are relative to |lambda|: Im of the nearly real pair at 1 m/s, 3.4e-3 of 1.5e4,
        # carries the solvers' absolute rounding ~eps |lambda|.)
        f_n = abs(lam_ref[k]) / (2 * math.pi)
        assert m.natural_frequency_hz[i] == pytest.approx(f_n, rel=1e-9)
        assert m.frequency_hz[i] == pytest.approx(abs(lam_ref[k].imag) / (2 * math.pi), abs=1e-9 * f_n)
        assert m.damping_ratio[i] == pytest.approx(-lam_ref[k].real / abs(lam_ref[k]), abs=1e-9)
        # Shape: collinear with the reference eigenvector (any complex multiple is an eigenvector),
        # normalised so that its largest component is 1 with phase 0.
        s, e = m.shapes[i], shape_ref[k]
        assert abs(np.vdot(e, s)) == pytest.approx(np.linalg.norm(e) * np.linalg.norm(s), rel=1e-7)
        j = int(np.argmax(np.abs(s)))
        assert s[j] == pytest.approx(1.0, abs=1e-12)
        assert np.abs(s).max() == pytest.approx(1.0, abs=1e-12)
        # Shares: |component|^2 of the scaled shape over the sum (the Modes docstring).
        expected_shares = np.abs(e) ** 2 / np.sum(np.abs(e) ** 2)
        np.testing.assert_allclose(m.shares[i], expected_shares, atol=1e-7)
        assert m.dominant[i] == COORDINATES[int(np.argmax(expected_shares))]
    # Identities for any complex lambda: f_d = f_n sqrt(1 - zeta^2), |zeta| <= 1; sorted by zeta.
    damped = m.natural_frequency_hz * np.sqrt(np.clip(1 - m.damping_ratio**2, 0, None))
    np.testing.assert_allclose(m.frequency_hz, damped, rtol=0, atol=1e-6 * m.natural_frequency_hz.max())
    assert np.all(np.abs(m.damping_ratio) <= 1.0 + 1e-15)
    assert np.all(np.diff(m.damping_ratio) >= 0)
    np.testing.assert_allclose(m.shares.sum(axis=1), 1.0, rtol=1e-12)


def test_sweep_keeps_the_shape_of_its_values():
    # critical_speed_sweep's docstring: "Critical speed for each value"; a 2-D array of values
    # gives a 2-D array of speeds, element by element equal to critical_speed at that value.
    kx = np.array([[5e6, 20e6], [50e6, 10e6]])
    vc = critical_speed_sweep(Y32, "k_x", kx)
    assert vc.shape == (2, 2)
    for idx in np.ndindex(kx.shape):
        assert vc[idx] == critical_speed(Y32.replace(k_x=float(kx[idx]))).speed


# --------------------------------------------------------------------------- critical_speed

# V_c of the Y32 bogie: 258.853 km/h = 71.9036 m/s, reproduced to the last digit shown by the
# independent reference model (tests/test_reference_model.py::test_critical_speed_of_the_y32;
# the paper's 259.45 km/h differs by the rounding of its inputs, ERRATA.md). 5e-4 km/h is that
# last digit; the search's own error is rtol = 1e-7 relative (7e-6 m/s).
VC_Y32_KM_H = 258.853


def _numbers(message):
    """The m/s and km/h values written in a CriticalSpeed message."""
    ms = float(re.search(r"([0-9.eE+-]+) m/s", message).group(1))
    kmh = float(re.search(r"\(([0-9.eE+-]+) km/h\)", message).group(1))
    return ms, kmh


@pytest.mark.parametrize("v_min, v_max, n_grid", [(60.0, 100.0, 2), (60.0, 100.0, 3), (1.0, 250.0, 60),
                                                  (71.0, 250.0, 2), (30.0, 72.0, 5)])
def test_critical_speed_does_not_depend_on_the_bracketing_grid(v_min, v_max, n_grid):
    # Any grid whose range contains the single crossing brackets it; with n_grid = 2 the crossing
    # lies between the first two grid points (the bracket is the whole range).
    r = critical_speed(Y32, v_min=v_min, v_max=v_max, n_grid=n_grid)
    assert r.found is True
    assert abs(r.speed_km_h - VC_Y32_KM_H) < 5e-4
    assert r.search_range == (v_min, v_max)
    ms, kmh = _numbers(r.message)
    assert ms == pytest.approx(r.speed, rel=1e-5) and kmh == pytest.approx(r.speed * 3.6, rel=1e-5)
    assert math.isfinite(r.hunting_frequency_hz) and r.hunting_frequency_hz > 0


def test_unstable_already_at_the_lowest_speed():
    # Above V_c the bogie is unstable at every searched speed: no crossing, reported as such.
    r = critical_speed(Y32, v_min=100.0, v_max=200.0)
    assert r.found is False
    assert math.isnan(r.speed) and math.isnan(r.hunting_frequency_hz)
    assert r.search_range == (100.0, 200.0)
    assert r.message.startswith("unstable already at 100 m/s")


def test_stable_in_the_whole_range():
    r = critical_speed(Y32, v_min=1.0, v_max=50.0)
    assert r.found is False
    assert math.isnan(r.speed) and math.isnan(r.hunting_frequency_hz)
    assert r.search_range == (1.0, 50.0)
    ms, kmh = _numbers(r.message)
    assert ms == 50.0 and kmh == pytest.approx(50.0 * 3.6, rel=1e-4)  # 180 km/h


@pytest.mark.parametrize("v_min, v_max", [(0.0, 100.0), (-1.0, 100.0), (100.0, 100.0), (150.0, 100.0),
                                          (1.0, math.inf)])
def test_search_range_must_satisfy_0_lt_low_lt_high(v_min, v_max):
    # The docstring's rule; InputError (a ValueError subclass) with the range in the message, not
    # numpy's ValueError from geomspace nor a silent result.
    with pytest.raises(InputError, match="must satisfy 0 < low < high"):
        critical_speed(Y32, v_min=v_min, v_max=v_max)


# --------------------------------------------------------------------------- compare_psd

def _scattered(n_high, n_low, n=200, c=0.5):
    """Reference 1 on 201 bins 0..20 Hz, 200 of them in (0.1, 20) Hz; the estimate equal to it except
    n_high bins times exp(c) and n_low bins times exp(-c), spread over the band."""
    freqs = np.arange(201) / 10.0
    ref = np.ones_like(freqs)
    est = ref.copy()
    idx = np.arange(1, 201)[:: 200 // max(n_high + n_low, 1)][: n_high + n_low]
    est[idx[:n_high]] *= math.exp(c)
    est[idx[n_high:]] *= math.exp(-c)
    return freqs, est, ref


def test_bin_criterion_alone_fails_a_scattered_estimate():
    # The mutant (d), the bin criterion disabled (fraction <= 1): an estimate right in level
    # (mean log ratio 0) but with every bin outside the 99 % chi-square(100)/100 band must fail, and
    # must fail on the bins, not on the level. Band from scipy's chi2 (0.70, 1.36 for nu = 100):
    # exp(+-0.5) = 1.65 / 0.61 is outside it.
    nu = 100.0
    lo, hi = chi2.ppf(0.005, nu) / nu, chi2.ppf(0.995, nu) / nu
    assert math.exp(-0.5) < lo and math.exp(0.5) > hi
    freqs, est, ref = _scattered(100, 100)
    chk = compare_psd(freqs, est, ref, nu, (0.1, 20.0))
    assert chk.compared_bins == 200
    assert chk.fraction_outside == 1.0
    assert abs(chk.log_ratio_z) <= chk.z_limit  # the level test alone would pass
    assert chk.passed is False


@pytest.mark.parametrize("n_outside, passed", [(0, True), (10, True), (11, False), (40, False)])
def test_bin_criterion_threshold_is_inclusive(n_outside, passed):
    # allowed_fraction = 0.05 of 200 bins: 10 outside (exactly 5 %) pass, 11 fail ("<= allowed").
    freqs, est, ref = _scattered((n_outside + 1) // 2, n_outside // 2)
    chk = compare_psd(freqs, est, ref, 100.0, (0.1, 20.0))
    assert chk.fraction_outside == n_outside / 200
    assert abs(chk.log_ratio_z) <= chk.z_limit
    assert chk.passed is passed


# --------------------------------------------------------------------------- mode_name

def _shape(y1=0.0, a1=0.0, y2=0.0, a2=0.0):
    return np.array([0.0, 0.0, y1, a1, y2, a2], dtype=complex)


@pytest.mark.parametrize("shares, shape, hunting, name", [
    # The rules of mode_name's docstring on hand-made shares (each row sums to 1):
    # the body that moves most; lateral or yaw, or both when each is above a quarter of the total.
    ([0.9, 0.1, 0, 0, 0, 0], None, False, "frame lateral"),
    ([0.1, 0.9, 0, 0, 0, 0], None, False, "frame yaw"),
    ([0.6, 0.4, 0, 0, 0, 0], None, False, "frame lateral and yaw"),
    ([0.75, 0.25, 0, 0, 0, 0], None, False, "frame lateral"),  # a quarter exactly is not above it
    ([0.25, 0.75, 0, 0, 0, 0], None, False, "frame yaw"),
    ([0.26, 0.74, 0, 0, 0, 0], None, False, "frame lateral and yaw"),
    ([0.3, 0.2, 0.25, 0, 0.25, 0], None, False, "frame lateral and yaw"),  # frame = wheelsets: frame
    ([0.1, 0.0, 0.4, 0.05, 0.4, 0.05], None, False, "wheelsets lateral"),
    ([0.0, 0.1, 0.05, 0.4, 0.05, 0.4], None, False, "wheelsets yaw"),
    ([0.0, 0.0, 0.3, 0.2, 0.3, 0.2], None, False, "wheelsets lateral and yaw"),
    ([0.0, 0.0, 0.1, 0.6, 0.1, 0.2], None, False, "wheelsets yaw"),  # lateral 0.2 < a quarter
    ([0.05, 0.0, 0.1, 0.3, 0.35, 0.2], None, False, "wheelsets lateral and yaw"),
    # In phase / anti-phase: the lateral displacements' phases within 90 degrees or not; the yaw
    # angles when yaw dominates; no verdict when either amplitude is below 1e-3.
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=0.8), False, "wheelsets lateral, in phase"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=-0.8), False, "wheelsets lateral, in anti-phase"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=np.exp(1j * np.radians(80))), False,
     "wheelsets lateral, in phase"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=np.exp(1j * np.radians(100))), False,
     "wheelsets lateral, in anti-phase"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=2e-3, a1=1, a2=-1), False,
     "wheelsets lateral, in phase"),  # lateral dominates: the yaw angles are not looked at
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=5e-4), False, "wheelsets lateral"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=5e-4, y2=1), False, "wheelsets lateral"),
    ([0, 0, 0.05, 0.45, 0.05, 0.45], _shape(y1=1, y2=1, a1=1, a2=-0.9), False,
     "wheelsets yaw, in anti-phase"),
    ([0, 0, 0.05, 0.45, 0.05, 0.45], _shape(y1=1, y2=-1, a1=1, a2=0.9), False, "wheelsets yaw, in phase"),
    ([0, 0, 0.25, 0.25, 0.25, 0.25], _shape(y1=1, y2=0.5, a1=1, a2=-1), False,
     "wheelsets lateral and yaw, in phase"),  # lat = yaw: the lateral displacements decide
    ([0.25, 0.3, 0.05, 0.1, 0.2, 0.1], None, False, "frame lateral and yaw"),  # frame 0.55 > 0.45
    ([0.3, 0.1, 0.5, 0.05, 0.0, 0.05], None, False, "wheelsets lateral"),  # wheelsets 0.6 > 0.4
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=0.9 * np.exp(1j * np.radians(60)),
                                            y2=0.9 * np.exp(-1j * np.radians(60))),
     False, "wheelsets lateral, in anti-phase"),  # 120 degrees apart
    ([0.9, 0.1, 0, 0, 0, 0], None, True, "hunting: frame lateral"),
    ([0, 0, 0.45, 0.05, 0.45, 0.05], _shape(y1=1, y2=-1), True, "hunting: wheelsets lateral, in anti-phase"),
])
def test_mode_name_follows_its_rules(shares, shape, hunting, name):
    assert mode_name(np.array(shares, dtype=float), shape, hunting=hunting) == name


def test_names_mark_the_least_damped_oscillatory_mode_as_hunting():
    # Modes.names: exactly one "hunting: ", the oscillatory mode with the largest real part (the one
    # that crosses the axis at V_c; at 1 m/s three real modes have a larger real part than some).
    for V in (1.0, 70.0):
        m = modes(Y32, V)
        names = m.names
        assert len(names) == len(m.eigenvalues)
        hunting = [i for i, n in enumerate(names) if n.startswith("hunting: ")]
        osc = np.nonzero(m.frequency_hz > 0)[0]
        assert hunting == [int(osc[np.argmax(m.eigenvalues[osc].real)])]
        for i, n in enumerate(names):
            assert n.removeprefix("hunting: ") == mode_name(m.shares[i], m.shapes[i])


# --------------------------------------------------------------------------- n_segments, welch

def _count_segments(n, nperseg):
    """Segments of length nperseg starting every nperseg // 2 samples that fit in n, counted."""
    step, count, start = nperseg // 2, 0, 0
    while start + nperseg <= n:
        count, start = count + 1, start + step
    return count


@pytest.mark.parametrize("n, nperseg", [(2, 2), (3, 2), (64, 64), (65, 64), (100, 5), (1000, 7), (4096, 256)])
def test_n_segments_counts_the_50_percent_overlapping_segments(n, nperseg):
    K = n_segments(n, nperseg)
    assert type(K) is int and K == _count_segments(n, nperseg)


@pytest.mark.parametrize("n, nperseg", [(100, 1), (100, 0), (63, 64), (1, 2)])
def test_n_segments_rejects_too_few_samples(n, nperseg):
    with pytest.raises(InputError, match="need at least"):
        n_segments(n, nperseg)


def test_welch_along_either_axis_is_scipys_hann_50_percent_density_estimate():
    # The docstring's settings, spelled out to scipy: Hann, noverlap = nperseg // 2, no detrend,
    # density scaling; along axis 0 and along the last axis of a (1000, 3) record (nonzero mean, so
    # that a detrend would show).
    from scipy.signal import welch as scipy_welch

    x = np.random.default_rng(7).standard_normal((1000, 3)) + 2.0
    for axis in (0, -1):
        f, p = welch(x if axis == 0 else x.T, 50.0, 128, axis=axis)
        f_ref, p_ref = scipy_welch(x, fs=50.0, window="hann", nperseg=128, noverlap=64, detrend=False,
                                   scaling="density", axis=0)
        np.testing.assert_array_equal(f, f_ref)
        np.testing.assert_allclose(p, p_ref if axis == 0 else p_ref.T, rtol=1e-12)


# --------------------------------------------------------------------------- decimated_reference

def test_decimated_reference_of_white_noise_without_a_filter():
    # Keeping every q-th sample of white noise keeps its variance: the one-sided PSD level on
    # [0, fs / 2q] is q times the original one. With no filter (gain 1) and aliases = q / 2 the folds
    # k fs/q -+ f, k = 1 .. q/2, of f in (0, fs / 2q) cover [0, fs / 2] once each: total q.
    fs, f = 100.0, np.array([0.5, 3.0, 7.7, 12.0])
    white, flat = (lambda u: np.ones_like(u)), (lambda u: np.ones_like(u))
    np.testing.assert_allclose(decimated_reference(white, fs, 4, flat, aliases=2)(f), 4.0)
    np.testing.assert_allclose(decimated_reference(white, fs, 2, flat, aliases=1)(f[:2]), 2.0)
    assert decimated_reference(white, fs, 1, flat) is white
    # The docstring's default: the two nearest pairs (k = 1, 2) only. For q = 8 (fs/q = 12.5 Hz,
    # f < 6.25 Hz) that is f, 12.5 -+ f, 25 -+ f: 5 terms of the 8.
    np.testing.assert_allclose(decimated_reference(white, fs, 8, flat)(f[:2]), 5.0)
    # A ramp S(u) = u tells the folds apart: f + (25 - f) + (25 + f) + (50 - f) = 100 for q = 4.
    ramp = decimated_reference(lambda u: np.asarray(u, dtype=float), fs, 4, flat)
    np.testing.assert_allclose(ramp(f), 100.0)


# --------------------------------------------------------------------------- welch_segment_length

@pytest.mark.parametrize("fs, n_available, bandwidth, expected", [
    # The docstring: bin spacing fs / nperseg <= bandwidth / 4, nperseg the next power of two
    # (need = 4 fs / bandwidth), halved while it does not fit in n_available.
    (100.0, 10_000, 40.0, 16),    # need 10 -> 16
    (100.0, 10_000, 1.5625, 256),  # need 256 exactly -> 256
    (100.0, 256, 1.5625, 256),     # exactly one segment fits: not halved
    (100.0, 300, 0.390625, 256),   # need 1024, only 300 samples: 512, 256
    (100.0, 10_000, 0.3, 2048),    # need 1333.3 -> 2048
])
def test_welch_segment_length_is_the_next_power_of_two_that_fits(fs, n_available, bandwidth, expected):
    n = welch_segment_length(fs, n_available, bandwidth)
    assert type(n) is int and n == expected


@pytest.mark.parametrize("bandwidth", [0.0, -1.0, math.nan])
def test_welch_segment_length_rejects_a_bandwidth_that_is_not_positive(bandwidth):
    with pytest.raises(InputError, match="must be > 0"):
        welch_segment_length(100.0, 1000, bandwidth)


def test_window_smoothed_at_frequencies_off_the_fine_grid():
    # window_smoothed evaluates the reference once per distinct |f - d| when every bin sits on its
    # fine grid (a shortcut); off the grid it must evaluate it at |f - d| itself. Expected: the Hann
    # window's DTFT summed directly and a 64-points-per-bin trapezoid rule, as in test_spectra.py's
    # on-grid test; 2e-3 bounds the difference of 16 and 64 points per bin on this sharp peak.
    from scipy.signal import get_window

    fs, N = 50.0, 256
    ref = lambda f: 1.0 / (1.0 + (f - 3.0) ** 2 / 0.04)  # noqa: E731
    f = np.fft.rfftfreq(N, 1 / fs)[1:40] + 0.37 * fs / N / 16
    w = get_window("hann", N)
    d = np.linspace(-24 * fs / N, 24 * fs / N, 24 * 64 * 2 + 1)
    W2 = np.abs(np.exp(-2j * np.pi * np.outer(d, np.arange(N)) / fs) @ w) ** 2 / (fs * np.sum(w**2))
    direct = np.array([np.trapezoid(ref(np.abs(fm - d)) * W2, d) for fm in f])
    np.testing.assert_allclose(window_smoothed(ref, f, fs, N), direct, rtol=2e-3)


def test_compare_psd_reports_its_settings_and_the_excluded_bins():
    # The band from scipy's chi2 at the confidence asked for (0.9 here, not the default 0.99); the
    # PSDCheck fields as passed; the default z_limit 3, whose false-alarm rate 2 Phi(-3) = 0.27 % the
    # docstring states; bins of the reference below 1e-3 of its median in the band excluded and
    # reported (3 notch bins), bins outside the band neither compared nor excluded.
    from scipy.stats import norm

    freqs = np.arange(201) / 10.0
    ref = np.ones_like(freqs)
    ref[[50, 51, 120]] = 1e-6
    chk = compare_psd(freqs, ref.copy(), ref, 100.0, (0.1, 15.0), confidence=0.9)
    assert chk.band == pytest.approx((chi2.ppf(0.05, 100) / 100, chi2.ppf(0.95, 100) / 100), rel=1e-12)
    assert (chk.allowed_fraction, chk.nu, chk.confidence) == (0.05, 100.0, 0.9)
    assert chk.z_limit == 3.0 and 2 * norm.sf(chk.z_limit) == pytest.approx(0.0027, abs=1e-4)
    assert chk.excluded_bins == 3 and chk.compared_bins == 150 - 3
    np.testing.assert_array_equal(chk.excluded_frequencies, freqs[[50, 51, 120]])
    assert chk.fraction_outside == 0.0 and chk.passed is True
    with pytest.raises(InputError, match="no Welch bin inside"):
        compare_psd(freqs, ref, ref, 100.0, (30.0, 40.0))


def test_detectable_level_error_moves_the_level_z_by_its_limit():
    # "The relative level error the log-ratio test detects half the time": a level error e with
    # ln(1 + e) = z_limit sd moves z by exactly z_limit (then |z| > z_limit about half the time).
    # Shown without the test's bias or variance: z(ref (1 + e)) - z(ref) = z_limit.
    freqs = np.arange(201) / 10.0
    ref = 1.0 + 0.5 * np.sin(freqs)
    for nu, z_limit in ((100.0, 3.0), (40.0, 2.0)):
        base = compare_psd(freqs, ref, ref, nu, (0.1, 20.0), z_limit=z_limit)
        e = base.detectable_level_error
        moved = compare_psd(freqs, ref * (1 + e), ref, nu, (0.1, 20.0), z_limit=z_limit)
        assert moved.log_ratio_z - base.log_ratio_z == pytest.approx(z_limit, rel=1e-9)


def test_chi2_band_default_confidence_is_99_percent():
    # chi2(2)/2 is Exp(1), whose quantile at probability p is -ln(1 - p): the default band is the
    # central 99 % (what compare_psd's default asks for).
    lo, hi = chi2_band(2.0)
    assert lo == pytest.approx(-math.log(0.995), rel=1e-9) and hi == pytest.approx(-math.log(0.005), rel=1e-9)


# --------------------------------------------------------------------------- peak_frequency

@pytest.mark.parametrize("p, V", [(Y32, 200 / 3.6), (Y32.replace(k_y=4e6, c_y=3e4), 30.0)])
def test_peak_frequency_is_the_maximum_of_the_reference_response(p, V):
    # Expected: |y_b| of the reference model (tests/reference_model.py, one numpy.linalg.solve per
    # frequency) on a 0.01 Hz grid over (0.01, 20) Hz, refined by a bounded scalar search to 1e-10
    # Hz. 1e-5 Hz bounds how far two maximisers of the same smooth peak can disagree when |H| is
    # known to ~1e-14 relative (the peak is ~1 Hz wide: sqrt(1e-14) x 1 Hz = 1e-7 Hz, with margin).
    from scipy.optimize import minimize_scalar

    model = R.bogie(p)
    f = np.arange(0.01, 20.0, 0.01)
    mag = np.abs(model.frequency_response(V, f)[:, 0])
    i = int(np.argmax(mag))
    res = minimize_scalar(lambda x: -abs(model.frequency_response(V, [x])[0, 0]),
                          bounds=(f[i - 1], f[i + 1]), method="bounded", options={"xatol": 1e-10})
    assert peak_frequency(p, V) == pytest.approx(res.x, abs=1e-5)


def test_peak_frequency_finds_a_narrow_peak_next_to_its_mode():
    # Just below V_c the hunting mode is barely damped (zeta ~ 1e-5) and its peak far narrower than
    # a 0.01 Hz grid. Expected: the reference model's |y_b| maximised around the reference model's
    # own least-damped mode frequency (scipy bounded search to 1e-12 Hz); 1e-6 Hz, as above, bounds
    # two maximisers of one peak, here a much sharper one.
    from scipy.optimize import minimize_scalar

    V = critical_speed(Y32).speed * (1 - 1e-4)
    model = R.bogie(Y32)
    lam = model.eigenvalues(V)
    f_h = abs(lam[np.argmax(lam.real)].imag) / (2 * math.pi)
    width = 4 * abs(lam[np.argmax(lam.real)].real) / (2 * math.pi)  # a few half-power bandwidths
    res = minimize_scalar(lambda x: -abs(model.frequency_response(V, [x])[0, 0]),
                          bounds=(f_h - width, f_h + width), method="bounded", options={"xatol": 1e-12})
    grid = np.abs(model.frequency_response(V, np.arange(0.01, 20.0, 0.01))[:, 0]).max()
    assert abs(model.frequency_response(V, [res.x])[0, 0]) > 10 * grid  # the peak is the narrow one
    assert peak_frequency(Y32, V) == pytest.approx(res.x, abs=1e-6)


# --------------------------------------------------------------------------- frequency_response

@pytest.mark.parametrize("f_max_over_f0", [3.0, 61.0, 62.5])
def test_input_combination_zeros_are_every_zero_of_the_cosine(f_max_over_f0):
    # cos(omega a / V) = 0 at f = (2n + 1) V / (4 a); all of them up to f_max, f_max included
    # (3 f0: two zeros; 61 f0: 31 zeros; 62.5 f0: 31).
    V, a = 200 / 3.6, Y32.a
    f0 = V / (4 * a)
    fn = input_combination_zeros(Y32, V, f_max_over_f0 * f0)
    n_expected = int((f_max_over_f0 + 1) // 2)
    assert fn.size == n_expected
    np.testing.assert_allclose(fn, (2 * np.arange(n_expected) + 1) * f0, rtol=1e-15)
    np.testing.assert_allclose(np.cos(2 * np.pi * fn * a / V), 0.0, atol=1e-12)


def test_output_response_default_is_the_frame_accelerations_of_the_reference():
    # Default outputs: the three frame accelerations; the centre one is -omega^2 y_b, y_b from the
    # reference model's solve (tests/reference_model.py). The frequencies and speed as passed.
    V, f = 40.0, np.array([0.5, 2.9, 7.0, 15.0])
    r = output_response(Y32, V, f)
    assert r.speed == V
    np.testing.assert_array_equal(r.frequency_hz, f)
    assert r.values.shape == (4, 3)
    y_b = R.bogie(Y32).frequency_response(V, f)[:, 0]
    np.testing.assert_allclose(r["frame_acceleration_centre"], -(2 * np.pi * f) ** 2 * y_b, rtol=1e-9)


def test_output_response_of_the_first_kinematic_output_alone():
    # Output index 3 (the first after the three accelerations) selected alone needs the kinematic
    # group; expected from the reference model's output formulas on its own solve.
    V, f = 40.0, np.array([0.5, 2.9, 7.0])
    name = "wheelset_track_displacement_front"
    r = output_response(Y32, V, f, outputs=[name])
    expected = R.output_formulas(Y32, V, f, R.bogie(Y32).frequency_response(V, f))[name]
    np.testing.assert_allclose(r[name], expected, rtol=1e-9)


@pytest.mark.parametrize("f", [[-1.0, 2.0], [np.nan], [[1.0, 2.0]], [np.inf]])
def test_frequency_response_rejects_bad_frequencies(f):
    with pytest.raises(InputError, match="frequencies must be a 1-D array of finite values >= 0 Hz"):
        frequency_response(Y32, 40.0, f)


def test_frequency_response_keeps_its_speed():
    r = frequency_response(Y32, 40.0, [1.0, 2.0])
    assert r.speed == 40.0 and type(r.speed) is float
