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


@pytest.mark.parametrize("n, nperseg", [(2, 2), (3, 2), (64, 64), (65, 64), (100, 6), (1000, 14), (4096, 256)])
def test_n_segments_counts_the_50_percent_overlapping_segments(n, nperseg):
    K = n_segments(n, nperseg)
    assert type(K) is int and K == _count_segments(n, nperseg)


@pytest.mark.parametrize("n, nperseg", [(63, 64), (1, 2)])
def test_n_segments_rejects_too_few_samples(n, nperseg):
    with pytest.raises(InputError, match="need at least"):
        n_segments(n, nperseg)


@pytest.mark.parametrize("nperseg", [1, 0, -2, 5, 101, 64.5, True, float("nan"), float("inf"), "64", None])
def test_odd_or_non_integer_segment_lengths_are_refused(nperseg):
    # 50 % overlap is exact only for an even length (an odd one: scipy steps by N - N // 2, which
    # is not N / 2, and hann_edof's overlap correlation 1/18 no longer holds). Found by mutation
    # testing: the accumulator stepped by N // 2 and differed from scipy by 16 % in a bin at N = 101.
    from simulator.signals.spectra import WelchAccumulator

    for make in (lambda: n_segments(1000, nperseg), lambda: WelchAccumulator(100.0, nperseg)):
        with pytest.raises(InputError, match=r"nperseg = .* must be an even integer >= 2"):
            make()


def test_an_integral_float_segment_length_counts_as_an_integer():
    # 64.0 (a length read back from a file's float attribute) is 64: the count is an int.
    K = n_segments(1000, 64.0)
    assert type(K) is int and K == n_segments(1000, 64) == _count_segments(1000, 64)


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


# --------------------------------------------------------------------------- frequency_response: PSDs, r.m.s.

from scipy.integrate import quad_vec  # noqa: E402
from scipy.special import roots_legendre  # noqa: E402

from simulator.model.frequency_response import (_quadrature, displacement_psd, effective_band,  # noqa: E402
                                                output_psd, output_rms, rms_acceleration)
from simulator.model.outputs import OUTPUTS  # noqa: E402
from simulator.track.psd import get_psd  # noqa: E402

#: ORE B176 alignment, high level (the paper, section 2.3): A [rad m], Omega_c, Omega_r [rad/m].
ORE_HIGH = (6.125e-7, 0.8246, 0.0206)
#: A parameter set whose geometry hides nothing (b, e, a, r all different from 1 and from the Y32).
ODD = Y32.replace(b=1.31, e=0.81, a=1.42, r=0.47, gamma_e=0.16, k_x=23e6, k_y=5.5e6, c_y=17e3, m_b=4100.0)
NAMES = [o.name for o in OUTPUTS]


def _track_per_hz(f, V, convention):
    """The track's one-sided PSD per Hz written out from eq. (15) and the two conventions.

    S(Omega) = A Oc^2 / ((Omega^2 + Or^2)(Omega^2 + Oc^2)), G(omega) = S(omega / V) / V. In the
    ``paper`` convention the variance is (1/pi) int_0^inf S dOmega, so the one-sided density per Hz
    is 2 G(2 pi f) (= 2 pi G / pi); in ``one-sided`` it is int S dOmega, so 2 pi G(2 pi f).
    """
    A, Oc, Or = ORE_HIGH
    Om = 2 * np.pi * np.asarray(f, dtype=float) / V
    G = A * Oc**2 / ((Om**2 + Or**2) * (Om**2 + Oc**2)) / V
    return {"paper": 2.0, "one-sided": 2 * np.pi}[convention] * G


def _reference_h2(p, V, f, names):
    """|H|^2 (n_f, n_names) of named outputs: the reference model's solve and output formulas."""
    h = R.output_formulas(p, V, f, R.bogie(p).frequency_response(V, f))
    return np.stack([np.abs(h[n]) ** 2 for n in names], axis=1)


@pytest.mark.parametrize("convention", ["paper", "one-sided"])
@pytest.mark.parametrize("outputs, names", [
    (None, NAMES[:3]),                                     # default: the three frame accelerations
    ("all", NAMES),
    (["wheelset_yaw_rear"], ["wheelset_yaw_rear"]),        # one kinematic output alone
    (["guiding_force", "frame_acceleration_rear"],         # both groups, in the order of OUTPUTS
     ["frame_acceleration_rear", "guiding_force_front", "guiding_force_rear"]),
])
def test_output_psd_is_the_reference_response_times_the_track_psd(convention, outputs, names):
    # Expected: |H|^2 of the reference model (tests/reference_model.py: its own assembly, one solve
    # per frequency, the brief's output formulas) times the track PSD written out above, which pins
    # the convention factors 2 and 2 pi. Tolerance: rounding of two 6x6 solves of condition < 1e6
    # (1e-9 relative, as in test_outputs.py), absolute at 1e-9 of each column's largest value.
    V, f = 150 / 3.6, np.array([0.3, 1.7, 2.9, 6.1, 13.0, 19.5])
    psd = get_psd("ore-alignment", "high", convention)
    got = output_psd(ODD, V, psd, f, outputs)
    expected = _reference_h2(ODD, V, f, names) * _track_per_hz(f, V, convention)[:, None]
    assert got.shape == expected.shape
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * expected.max(axis=0).min())


@pytest.mark.parametrize("convention", ["paper", "one-sided"])
def test_displacement_psd_is_the_frame_displacement_response_times_the_track_psd(convention):
    # The frame's lateral displacement at centre, front, rear is the reference model's frame
    # acceleration divided by -omega^2 (f > 0 here); PSD = |H|^2 times the track PSD written out.
    # Tolerance: rounding, as above.
    V, f = 150 / 3.6, np.array([0.3, 2.9, 8.0, 19.5])
    psd = get_psd("ore-alignment", "high", convention)
    w4 = (2 * np.pi * f) ** 4
    expected = _reference_h2(ODD, V, f, NAMES[:3]) / w4[:, None] * _track_per_hz(f, V, convention)[:, None]
    got = displacement_psd(ODD, V, psd, f)
    assert got.shape == (4, 3)
    np.testing.assert_allclose(got, expected, rtol=1e-9)


def _reference_mean_square(p, V, band, convention, names, weight=None, extra_points=()):
    """Band integral of |H_ref|^2 S_track (times weight) by adaptive quadrature (scipy quad_vec).

    Split at every mode frequency of the reference model in the band (and extra_points) so that
    each piece is smooth; epsrel 1e-12 per piece.
    """
    model = R.bogie(p)
    fd = np.abs(model.eigenvalues(V).imag) / (2 * np.pi)
    cuts = sorted({float(x) for x in list(fd) + list(extra_points) if band[0] < x < band[1]})
    edges = [band[0], *cuts, band[1]]

    def g(f):
        v = _reference_h2(p, V, [f], names)[0] * _track_per_hz(f, V, convention)
        return v * (weight(f) if weight is not None else 1.0)

    return sum(quad_vec(g, a, b, epsrel=1e-12, epsabs=0.0, limit=2000)[0] for a, b in zip(edges[:-1], edges[1:]))


def _filter_gain(f):
    """A first-order low-pass power gain |H|^2 = 1 / (1 + (f / 5 Hz)^2)."""
    return 1.0 / (1.0 + (np.asarray(f, dtype=float) / 5.0) ** 2)


def test_output_rms_of_every_output_with_a_filter_and_a_wavelength_band():
    # Every output (both groups), a power weight, a wavelength band narrower than the statistics
    # band, the one-sided convention. Expected: the effective band from its definition (a
    # wavelength lambda is seen at V / lambda: (V / 100 m, V / 3 m) inside (0.2, 20) Hz) and the
    # adaptive quadrature above of the reference model. Tolerance 1e-7: both quadratures are
    # converged far below it (measured: 2e-15 here), so it flags any difference in a definition,
    # the weight, the band or a factor.
    V = 200 / 3.6
    psd = get_psd("ore-alignment", "high", "one-sided")
    got = output_rms(Y32, V, psd, (0.2, 20.0), (3.0, 100.0), "all", _filter_gain)
    band = (V / 100.0, V / 3.0)
    assert got.band_hz == pytest.approx(band, rel=1e-15)
    assert [o.name for o in got.outputs] == NAMES
    assert got.convention == "one-sided" and got.speed == V and type(got.speed) is float
    expected = np.sqrt(_reference_mean_square(Y32, V, band, "one-sided", NAMES, _filter_gain))
    np.testing.assert_allclose(got.rms, expected, rtol=1e-7)
    d = got.as_dict()
    assert list(d) == NAMES
    for o, value in zip(OUTPUTS, got.rms):
        assert d[o.name] == {"unit": o.unit, "rms": float(value)} and type(d[o.name]["rms"]) is float


def test_rms_acceleration_with_a_wavelength_band():
    # The three frame accelerations over the band the track's wavelengths (2, 60) m reach at
    # 150 km/h inside 0-20 Hz: (V / 60, min(20, V / 2)) = (0.694, 20) Hz; paper convention.
    # Expected and tolerance as above.
    V = 150 / 3.6
    psd = get_psd("ore-alignment", "high", "paper")
    got = rms_acceleration(ODD, V, psd, (0.0, 20.0), (2.0, 60.0))
    band = (V / 60.0, 20.0)
    assert got.band_hz == pytest.approx(band, rel=1e-15)
    assert got.convention == "paper" and got.speed == V
    expected = np.sqrt(_reference_mean_square(ODD, V, band, "paper", NAMES[:3]))
    np.testing.assert_allclose(got.rms, expected, rtol=1e-7)
    d = got.as_dict()
    assert list(d) == ["centre", "front", "rear"]
    assert all(type(v) is float for v in d.values())
    np.testing.assert_array_equal(list(d.values()), got.rms)


@pytest.mark.parametrize("eps", [1e-3, 1e-4])
def test_rms_acceleration_just_below_the_critical_speed(eps):
    # Just below V_c the hunting peak's half-power bandwidth is 1.7e-3 Hz (eps = 1e-3) or 1.7e-4 Hz
    # (1e-4), far narrower than a uniform grid over 0-20 Hz: the quadrature must find it. Expected:
    # the reference model's adaptive quadrature with extra cuts at the reference model's own hunting
    # frequency +- 1, 10, 100 half-bandwidths. Tolerance 1e-7: measured agreement 4e-14 and 2e-9
    # (the narrower peak is the harder one for both quadratures).
    Vc = critical_speed(Y32).speed
    V = Vc * (1 - eps)
    lam = R.bogie(Y32).eigenvalues(V)
    k = np.argmax(lam.real)
    fd, hbw = abs(lam[k].imag) / (2 * np.pi), -lam[k].real / (2 * np.pi)
    cuts = [fd + s * hbw for s in (-100, -10, -1, 1, 10, 100)]
    got = rms_acceleration(Y32, V, get_psd("ore-alignment", "high", "paper")).rms
    expected = np.sqrt(_reference_mean_square(Y32, V, (0.0, 20.0), "paper", NAMES[:3], extra_points=cuts))
    np.testing.assert_allclose(got, expected, rtol=1e-7)


def test_effective_band_follows_its_definition():
    # Docstring: a wavelength lambda is seen at V / lambda; the band shared by (lo, hi) and
    # (V / lambda_max, V / lambda_min); 0 <= low < high < inf required.
    assert effective_band(50.0, (0.0, 20.0), (5.0, 100.0)) == (0.5, 10.0)
    assert effective_band(50.0, (1.0, 20.0), (1.0, 100.0)) == (1.0, 20.0)
    assert effective_band(10.0, (0.0, 20.0)) == (0.0, 20.0)
    for band in [(5.0, 1.0), (2.0, 2.0), (0.0, math.inf), (-1.0, 3.0), (1.0, math.nan)]:
        with pytest.raises(InputError, match=r"must satisfy 0 <= low < high < inf"):
            effective_band(10.0, band)
    # Wavelengths (1, 2) m at 10 m/s are seen at 5-10 Hz: they touch (0, 5) Hz in one point only.
    for band, wl in [((0.0, 5.0), (1.0, 2.0)), ((12.0, 20.0), (1.0, 2.0))]:
        with pytest.raises(InputError, match=r"reach no frequency inside"):
            effective_band(10.0, band, wl)


def _intervals(nodes, n=10):
    """(a, b) of each sub-interval of a composite n-point Gauss-Legendre rule, from its nodes."""
    x = roots_legendre(n)[0]  # scipy's roots of P_10, ascending
    g = np.sort(nodes.reshape(-1, n), axis=1)
    half = (g[:, -1] - g[:, 0]) / (x[-1] - x[0])
    mid = g.mean(axis=1)
    return g, mid - half, mid + half, x


@pytest.mark.parametrize("p, V, lo, hi", [(Y32, 1.0, 0.0, 20.0), (Y32, 70.0, 0.0, 20.0),
                                          (ODD, 150 / 3.6, 0.7, 9.0), (Y32, 72.0, 2.0, 5.0)])
def test_quadrature_is_composite_10_point_gauss_legendre_with_every_mode_a_breakpoint(p, V, lo, hi):
    # Docstring of _quadrature: Gauss-Legendre with 10 nodes on sub-intervals of [lo, hi] whose
    # breakpoints include a ladder around every mode's damped frequency. Checked against that
    # definition: the nodes come in tens that are scipy's roots of P_10 mapped onto contiguous
    # sub-intervals covering exactly [lo, hi], with scipy's weights; the rule then integrates
    # f^19 exactly (rounding: 1e-13 relative; interval widths recovered from nodes near f carry an
    # absolute rounding of ~1e-15 f, hence the absolute tolerances); every damped frequency of the reference model in
    # (lo, hi) is a breakpoint (1e-9 Hz: the eigenvalues of the two assemblies agree to ~1e-12).
    nodes, weights = _quadrature(p, V, lo, hi)
    assert nodes.shape == weights.shape and nodes.size % 10 == 0
    g, a, b, x = _intervals(nodes)
    assert a[0] == pytest.approx(lo, abs=1e-12) and b[-1] == pytest.approx(hi, rel=1e-13)
    np.testing.assert_allclose(a[1:], b[:-1], rtol=1e-12, atol=1e-12)
    assert np.all(b > a)
    np.testing.assert_allclose(g, (a + b)[:, None] / 2 + (b - a)[:, None] / 2 * x, rtol=1e-13, atol=1e-13)
    w_ref = roots_legendre(10)[1]
    order = np.argsort(nodes.reshape(-1, 10), axis=1)
    np.testing.assert_allclose(np.take_along_axis(weights.reshape(-1, 10), order, axis=1),
                               (b - a)[:, None] / 2 * w_ref, rtol=1e-12, atol=1e-14 * max(hi, 1.0))
    assert weights.sum() == pytest.approx(hi - lo, rel=1e-13)
    assert weights @ nodes**19 == pytest.approx((hi**20 - lo**20) / 20, rel=1e-12)
    breaks = np.concatenate([a, b[-1:]])
    fd = np.abs(R.bogie(p).eigenvalues(V).imag) / (2 * np.pi)
    fd = fd[(fd > lo) & (fd < hi)]
    assert fd.size > 0
    for f in fd:
        assert np.min(np.abs(breaks - f)) < 1e-9 * max(f, 1.0), f


# --------------------------------------------------------------------------- analysis.validation criteria

from simulator.analysis.validation import (THREE_SIGMA_TAIL, ChannelCheck, ValidationReport,  # noqa: E402
                                           false_alarm_bins, rms_criterion, t_quantile)


def test_three_sigma_tail_and_t_quantile_closed_forms():
    # The two-sided 3-sigma tail: 2 Phi(-3) = erfc(3 / sqrt 2) = 0.0026998. Student's t has closed
    # quantiles for 1 and 2 dof: Q(P) = tan(pi (P - 1/2)) (Cauchy) and (2P - 1) / sqrt(2 P (1 - P)),
    # here at P = 1 - tail / 2; n realisations give n - 1 dof; fewer than 2: no quantile (inf);
    # n -> inf: the normal quantile 3. Tolerances: rounding of scipy's t.ppf (1e-12 relative); the
    # t(10^7 - 1) quantile exceeds 3 by ~(3^3 + 3) / (4 x 10^7) = 7.5e-7.
    assert THREE_SIGMA_TAIL == pytest.approx(math.erfc(3 / math.sqrt(2)), rel=1e-15)
    assert THREE_SIGMA_TAIL == pytest.approx(0.0026998, rel=1e-4)
    P = 1 - THREE_SIGMA_TAIL / 2
    assert t_quantile(2) == pytest.approx(math.tan(math.pi * (P - 0.5)), rel=1e-10)
    assert t_quantile(3) == pytest.approx((2 * P - 1) / math.sqrt(2 * P * (1 - P)), rel=1e-10)
    assert t_quantile(1) == math.inf and t_quantile(0) == math.inf
    assert type(t_quantile(10)) is float
    assert t_quantile(10**7) == pytest.approx(3.0 + 30 / 4e7, abs=1e-7)


@pytest.mark.parametrize("M, p, allowed", [(157, 0.01, 0.05), (40, 0.01, 0.05), (100, 0.03, 0.1),
                                           (20, 0.2, 0.25)])
def test_false_alarm_bins_is_the_binomial_tail_summed_by_hand(M, p, allowed):
    # P(more than allowed x M of M independent bins outside) = sum over k > floor(allowed M) of
    # C(M, k) p^k (1 - p)^(M - k), summed here with exact binomial coefficients (math.comb);
    # tolerance 1e-10: rounding of the sum against scipy's binom.sf. The docstring's 2e-4 at 157 bins.
    k0 = math.floor(allowed * M)
    expected = sum(math.comb(M, k) * p**k * (1 - p) ** (M - k) for k in range(k0 + 1, M + 1))
    if (p, allowed) == (0.01, 0.05):
        assert false_alarm_bins(M) == pytest.approx(expected, rel=1e-10)
    assert false_alarm_bins(M, p, allowed) == pytest.approx(expected, rel=1e-10)
    assert false_alarm_bins(M, p=p, allowed=allowed) == pytest.approx(expected, rel=1e-10)
    if M == 157:
        assert expected == pytest.approx(2e-4, rel=0.25)


def test_rms_criterion_on_hand_made_mean_squares():
    # Docstring: rms = sqrt(mean of the mean squares), SE its standard error (delta method:
    # SE(ms) / (2 rms), SE(ms) = sample std / sqrt N), q = t_quantile(N), passed where
    # |rms - expected| <= q SE, False where SE is not finite. Written out here for N = 4.
    ms = np.array([[1.0, 4.0, 9.0], [1.2, 4.4, 8.0], [0.8, 3.6, 10.0], [1.0, 4.0, 9.0]])
    mean = ms.mean(axis=0)
    rms_ref = np.sqrt(mean)
    se_ref = ms.std(axis=0, ddof=1) / math.sqrt(4) / (2 * rms_ref)
    q_ref = t_quantile(4)
    assert q_ref > 3
    # Expected values just inside, just outside, and inside on the other side (as a list of ints
    # where possible: converted to float).
    expected = [rms_ref[0] + 0.999 * q_ref * se_ref[0], rms_ref[1] - 1.001 * q_ref * se_ref[1],
                rms_ref[2] - 0.5 * q_ref * se_ref[2]]
    rms, se, q, ok = rms_criterion(ms, expected)
    np.testing.assert_allclose(rms, rms_ref, rtol=1e-15)
    np.testing.assert_allclose(se, se_ref, rtol=1e-13)
    assert q == q_ref
    assert ok.tolist() == [True, False, True]
    rms, se, q, ok = rms_criterion(ms[:, :1], [1])
    assert ok.tolist() == [True]  # the expected value as an int list
    # Zero spread: SE = 0 and rms == expected exactly: |0| <= 0 passes (the inclusive boundary).
    rms, se, q, ok = rms_criterion(np.full((3, 1), 4.0), [2])
    assert se.tolist() == [0.0] and ok.tolist() == [True]
    rms, se, q, ok = rms_criterion(np.full((3, 1), 4.0), [2.0000001])
    assert ok.tolist() == [False]
    # One realisation: no standard error, q = inf, not passed (validate reports "not applicable").
    rms, se, q, ok = rms_criterion(ms[:1], rms_ref)
    assert np.isnan(se).all() and q == math.inf and ok.tolist() == [False, False, False]


class _Chk:
    """A stand-in for a PSDCheck: only ``passed`` and ``compared_bins`` are read here."""

    def __init__(self, passed, compared_bins=157):
        self.passed, self.compared_bins = passed, compared_bins


def _channel(name, rms_passed, psd):
    return ChannelCheck(name=name, unit="m/s^2", simulated=1.0, standard_error=0.1, predicted=1.0,
                        expected=1.0, relative_error=0.0, rms_limit=3.0, rms_passed=rms_passed, psd=psd,
                        detectable_rms_error=0.4)


@pytest.mark.parametrize("rms_passed, psd, passed", [
    (True, None, True), (None, None, True), (False, None, False),
    (True, _Chk(True), True), (None, _Chk(True), True), (True, _Chk(False), False),
    (None, _Chk(False), False), (False, _Chk(True), False),
])
def test_a_channel_passes_when_no_applicable_criterion_fails(rms_passed, psd, passed):
    # ChannelCheck: rms_passed None means "not applicable" (one realisation), psd None "not checked".
    assert _channel("c", rms_passed, psd).passed is passed


def _report(channels, inputs, amplitudes=None):
    return ValidationReport(tuple(channels), tuple(inputs), 8, "paper", (0.0, 20.0), (0.5, 20.0), 1024, 9,
                            150.0, np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2)), amplitudes)


def test_a_report_passes_when_every_channel_and_every_input_passes():
    good, bad = _channel("a", True, _Chk(True)), _channel("b", True, _Chk(False))
    ok_in, bad_in = ("eta_front", _Chk(True)), ("eta_rear", _Chk(False))
    assert _report([good, good], [ok_in, ok_in]).passed is True
    assert _report([good, bad], [ok_in, ok_in]).passed is False
    assert _report([bad, good], [ok_in, ok_in]).passed is False
    assert _report([good, good], [ok_in, bad_in]).passed is False
    assert _report([good, good], [bad_in, ok_in]).passed is False


def test_false_alarm_rates_state_the_rates_and_the_measured_ones_for_deterministic_amplitudes():
    # The module docstring's rates: 0.27 % for the r.m.s. and level tests, the binomial tail per
    # channel's compared bins (summed by hand as above), and for deterministic amplitudes the
    # measured rates of docs/calibration.md beside them.
    chans = [_channel("a", True, _Chk(True, 157)), _channel("b", True, None), _channel("c", True, _Chk(True, 40))]
    tail40 = sum(math.comb(40, k) * 0.01**k * 0.99 ** (40 - k) for k in range(3, 41))
    for amplitudes in ("deterministic", "random", None):
        d = _report(chans, [], amplitudes).false_alarm_rates()
        assert d["rms"] == d["log_ratio"] == THREE_SIGMA_TAIL
        assert set(d["psd_bins_if_independent"]) == {"a", "c"}
        assert d["psd_bins_if_independent"]["c"] == pytest.approx(tail40, rel=1e-10)
        assert d["amplitudes"] == amplitudes
        assert d["stated_rates_exact"] is (amplitudes != "deterministic")
        if amplitudes == "deterministic":
            m = d["measured_deterministic_amplitudes"]
            assert (m["rms"], m["log_ratio"], m["psd_bins"]) == (3e-3, 1e-6, 0.0)
            assert m["measured_on"] == "the default run (rk4, 64 x 60 s), 200 seeds; docs/calibration.md"
        else:
            assert "measured_deterministic_amplitudes" not in d


@pytest.mark.parametrize("eps", [1e-5, 3e-6])
def test_rms_acceleration_very_close_to_the_critical_speed(eps):
    # At V_c (1 - 1e-5) the hunting half-bandwidth is 1.7e-5 Hz (found by mutation testing: the
    # quadrature's ladder ended at 100 half-bandwidths and the r.m.s. was 8.9e-5 low there, 5.6e-4
    # at 1 - 3e-6; it now runs on until it meets the uniform grid). Expected: the package's own
    # acceleration PSD (checked against the reference model above) integrated by a much finer
    # composite rule, 20-point Gauss-Legendre on 4001 uniform breakpoints plus a 400-point ladder
    # out to 1e6 half-bandwidths around the reference model's hunting frequency (converged:
    # 8001 / 800 points give the same to 1e-12; the reference model's adaptive quadrature agrees).
    # Tolerance 1e-9: the package's rule is within 9e-12 (1 - 1e-5) and 1.1e-11 (1 - 3e-6) of this
    # one (measured); a ladder with half its extra rungs errs by 6e-8, the old one by 8.9e-5.
    from simulator.model.frequency_response import acceleration_psd

    psd = get_psd("ore-alignment", "high", "paper")
    V = critical_speed(Y32).speed * (1 - eps)
    lam = R.bogie(Y32).eigenvalues(V)
    k = np.argmax(lam.real)
    fd, hbw = abs(lam[k].imag) / (2 * np.pi), -lam[k].real / (2 * np.pi)
    ladder = np.geomspace(1e-3, 1e6, 400)
    b = np.unique(np.clip(np.concatenate([np.linspace(0.0, 20.0, 4001),
                                          fd + hbw * np.concatenate([-ladder, [0.0], ladder])]), 0.0, 20.0))
    x, w = roots_legendre(20)
    mid, half = (b[1:] + b[:-1]) / 2, np.diff(b) / 2
    nodes, weights = (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()
    expected = np.sqrt(weights @ acceleration_psd(Y32, V, psd, nodes))
    np.testing.assert_allclose(rms_acceleration(Y32, V, psd).rms, expected, rtol=1e-9)
