"""Ride-comfort weightings (simulator.signals.comfort): W_d, Sperling's B(f) and Wz, the EN 12299 windows.

Expected numbers come from (a) closed forms worked by hand here, (b) the ISO
8041-1:2017 Table B.3 / Table 1 factors of W_d as transcribed in
jmrplens/phonometry ``tests/reference_data/vibration.py`` (third party; the
standard's text was not available), (c) the bilinear transform's exact
frequency warping, from which every digital-filter tolerance is derived.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import freqs, sosfreqz

from simulator.errors import InputError
from simulator.signals import comfort as cf

DB = 20.0 / math.log(10.0)  # dB per neper: 20 log10(e^u) = DB u
TWO_PI = 2.0 * math.pi


def _b_z_formula(f):
    """references.md, "Ride comfort", typed in again independently of the module."""
    f = np.asarray(f, float)
    return 0.588 * np.sqrt((1.911 * f**2 + (0.25 * f**2) ** 2)
                           / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2))


# Analogue W_d factors, typed in from the ISO 2631-1 Annex A form with the quoted parameters.
def _h_hp(f):
    s = 1j * TWO_PI * np.asarray(f, float)
    w1 = TWO_PI * 0.4
    return s**2 / (s**2 + math.sqrt(2) * w1 * s + w1**2)


def _h_lp(f):
    s = 1j * TWO_PI * np.asarray(f, float)
    w2 = TWO_PI * 100.0
    return w2**2 / (s**2 + math.sqrt(2) * w2 * s + w2**2)


def _h_t(f):
    u = 1j * np.asarray(f, float) / 2.0  # s / w3 = s / w4, f3 = f4 = 2 Hz
    return (1 + u) / (1 + u / 0.63 + u**2)


def _max_abs_log_slope(fn):
    """sup over f of |d ln|fn| / d ln f|, central differences on 400 001 log-spaced points 1e-3..1e5 Hz.

    Step 4.6e-5 in ln f: the difference error (step^2 times the third derivative) is below 1e-8."""
    f = np.geomspace(1e-3, 1e5, 400_001)
    return float(np.abs(np.gradient(np.log(np.abs(fn(f))), np.log(f))).max())


S_T = _max_abs_log_slope(_h_t)  # 1.0232 at 6.3 Hz
S_B = _max_abs_log_slope(_b_z_formula)  # 1.2506 at 11.1 Hz (the same for B_y = 1.25 B_z)


def _eps_plain(f, fs):
    """ln(f_a / f) of the plain bilinear transform: f_a = (fs/pi) tan(pi f/fs)."""
    x = math.pi * np.asarray(f, float) / fs
    return np.log(np.tan(x) / x)


def _fs_prewarped(f_m, fs):
    return math.pi * f_m / math.tan(math.pi * f_m / fs)


# ------------------------------------------------------------------------------------------ W_d closed form


def test_wd_at_f3_f4_is_sqrt2_q4_times_the_band_limits():
    # At f = f3 = f4 = 2 Hz, s/w4 = j: H_t = (1 + j) / (1 + j/Q4 - 1) = Q4 (1 - j), |H_t| = sqrt2 Q4.
    # The Butterworth band limits there: |H_h| = 1/sqrt(1 + (0.4/2)^4), |H_l| = 1/sqrt(1 + (2/100)^4).
    expected = math.sqrt(2) * 0.63 / math.sqrt(1 + 0.2**4) / math.sqrt(1 + 0.02**4)
    assert abs(cf.wd_weighting(2.0)) == pytest.approx(expected, rel=1e-13)  # rounding only
    assert cf.wd_weighting(2.0, low_pass=False) / cf.wd_weighting(2.0) == pytest.approx(1 / _h_lp(2.0), rel=1e-13)


def test_wd_high_pass_corner_is_minus_3_db_of_the_other_factors():
    # |H_h(f1)| = 1/sqrt2 exactly (2nd-order Butterworth at its corner); at 0.4 Hz, u = f/f4 = 0.2:
    # |H_t|^2 = (1 + 0.04) / ((1 - 0.04)^2 + 0.04 / 0.63^2) = 1.04 / 1.022381..., |H_l|^2 = 1/(1 + 0.004^4).
    ht2 = 1.04 / (0.96**2 + 0.04 / 0.63**2)
    expected = math.sqrt(0.5 * ht2 / (1 + 0.004**4))
    assert abs(cf.wd_weighting(0.4)) == pytest.approx(expected, rel=1e-13)
    assert expected == pytest.approx(0.713174, abs=5e-7)  # -2.936 dB: the 2 Hz factor lifts the corner 0.074 dB


def test_wd_asymptotes():
    # f -> 0: H = (s/w1)^2 (1 + O(s)); the O(s) terms are imaginary, so |H| / (f/f1)^2 - 1 is O((f/f1)^2)
    # = 6e-6 at 1 mHz; 1e-4 leaves room for a coefficient of 16.
    assert abs(cf.wd_weighting(1e-3)) / (1e-3 / 0.4) ** 2 == pytest.approx(1.0, abs=1e-4)
    # f >> f2: H -> K (w4^2/w3) w2^2 / s^3, |H| -> 2 x 100^2 / f^3 (f in Hz); deviation O((f2/f)^2) = 1e-6.
    assert abs(cf.wd_weighting(1e5)) * 1e15 / (2 * 100.0**2) == pytest.approx(1.0, abs=1e-4)


def test_wd_analogue_polynomials_equal_the_factored_form():
    f = np.geomspace(0.01, 1000, 301)
    for low_pass in (True, False):
        b, a = cf.wd_analogue(low_pass)
        _, h = freqs(b, a, worN=TWO_PI * f)
        ref = _h_hp(f) * _h_t(f) * (_h_lp(f) if low_pass else 1.0)
        np.testing.assert_allclose(h, ref, rtol=1e-12)  # polynomial evaluation rounding
        np.testing.assert_allclose(cf.wd_weighting(f, low_pass), ref, rtol=1e-13)
    assert len(cf.wd_analogue()[0]) == 4 and len(cf.wd_analogue()[1]) == 7  # s^2 (s + w3) over a sextic


# ISO 8041-1:2017 Annex B Table B.3 (W_d), band n -> factor at 10^(n/10) Hz, 4 significant figures, as transcribed
# in jmrplens/phonometry tests/reference_data/vibration.py (ISO8041_1_ANNEX_B_FACTORS["Wd"]).
WD_TABLE_B3 = [(-10, 0.06242), (-9, 0.09867), (-8, 0.1553), (-7, 0.242), (-6, 0.3682), (-5, 0.533), (-4, 0.7097),
               (-3, 0.854), (-2, 0.9443), (-1, 0.9914), (0, 1.011), (1, 1.007), (2, 0.9707), (3, 0.8913),
               (4, 0.7733), (5, 0.6398), (6, 0.5143), (7, 0.4081), (8, 0.3226), (9, 0.255), (10, 0.2017),
               (11, 0.1597), (12, 0.1266), (13, 0.1004), (14, 0.07958), (15, 0.06299), (16, 0.04965),
               (17, 0.03872), (18, 0.02946), (19, 0.0213), (20, 0.01414), (21, 0.008478), (22, 0.004668),
               (23, 0.002442), (24, 0.001246), (25, 0.0006293), (26, 0.0003164)]


def _table_mismatches():
    bad = []
    for n, factor in WD_TABLE_B3:
        half_unit = 0.5 * 10.0 ** (math.floor(math.log10(factor)) - 3)  # half the last printed digit
        value = abs(cf.wd_weighting(10.0 ** (n / 10.0)))
        if abs(value - factor) > half_unit * (1 + 1e-9):
            bad.append((n, factor, value))
    return bad


def test_wd_matches_iso_8041_table_b3_to_its_rounding():
    # Tolerance: the table's own rounding (half a unit in the 4th significant figure). The closest
    # row uses 0.998 of it (n = 7, 5.01 Hz: 0.408150 against 0.4081).
    assert _table_mismatches() == []
    # ISO 8041-1 Table 1 (same transcription; also on a vendor's page): W_d = 0.1261 at 100 rad/s.
    assert abs(cf.wd_weighting(100.0 / TWO_PI)) == pytest.approx(0.1261, abs=0.00005)


def test_wd_with_a_wrong_q4_fails_the_table(monkeypatch):
    # Wrong data: Q4 = 0.707 instead of 0.63 must not pass the table comparison.
    monkeypatch.setattr(cf, "WD_Q4", 0.707)
    assert len(_table_mismatches()) > 10


def test_wd_low_pass_omission_is_the_butterworth_modulus():
    # Without the low-pass |H| grows by 1/|H_l| = sqrt(1 + (f/100)^4): +0.0069 dB at 20 Hz, +0.0350 dB at 30 Hz.
    for f, db in ((20.0, 0.0069), (30.0, 0.0350)):
        ratio = abs(cf.wd_weighting(f, low_pass=False)) / abs(cf.wd_weighting(f))
        assert ratio == pytest.approx(math.sqrt(1 + (f / 100) ** 4), rel=1e-13)
        assert DB * math.log(ratio) == pytest.approx(db, abs=5e-5)  # the docstring's rounding


# ------------------------------------------------------------------------------------------ W_d digital


def _wd_warped(f, fs, low_pass):
    """The bilinear filter's exact response: each factor's analogue response at its warped frequency."""
    fa = fs / math.pi * np.tan(math.pi * f / fs)
    h = _h_hp(fa) * _h_t(fa)
    if low_pass:
        h = h * _h_lp(_fs_prewarped(100.0, fs) / math.pi * np.tan(math.pi * f / fs))
    return h


def _wd_bound_db(f, fs, low_pass):
    """Mean-value bound of |20 log10 |H_digital / H_analogue||, term by factor.

    ln|H_k(f_a)| - ln|H_k(f)| = s_k(xi) ln(f_a/f), xi between f and f_a. High-pass: f_a > f and
    |s_hp| = 2/(1 + (f/f1)^4) decreases, so its max is at f. Transition: sup |s_t| = S_T. Low-pass
    (pre-warped at 100 Hz): f_a < f below 100 Hz and |s_lp| = 2 (f/f2)^4 / (1 + (f/f2)^4) increases,
    so its max is again at f. Plus 1e-9 dB for rounding."""
    eps = _eps_plain(f, fs)
    bound = (2 / (1 + (f / 0.4) ** 4) + S_T) * eps
    if low_pass:
        u4 = (f / 100.0) ** 4
        eps_lp = np.log(_fs_prewarped(100.0, fs) / fs * np.tan(math.pi * f / fs) / (math.pi * f / fs))
        bound = bound + 2 * u4 / (1 + u4) * np.abs(eps_lp)
    return DB * bound + 1e-9


def _check_against_analogue(sos, fs, analogue, bound_db, f):
    _, h = sosfreqz(sos, worN=f, fs=fs)
    err = DB * np.log(np.abs(h) / np.abs(analogue(f)))
    assert np.all(np.abs(err) <= bound_db(f)), f"max error {np.abs(err).max():.4f} dB exceeds the warping bound"
    return float(np.abs(err).max())


F_BAND = np.geomspace(0.1, 30.0, 400)


@pytest.mark.parametrize("fs, low_pass, measured_db", [(1000.0, True, 0.0218), (500.0, True, 0.0895),
                                                        (1000.0, False, 0.0258), (500.0, False, 0.1039),
                                                        (150.0, False, 1.2639)])
def test_wd_filter_is_the_warped_analogue(fs, low_pass, measured_db):
    sos = cf.wd_filter(fs, low_pass=low_pass)
    _, h = sosfreqz(sos, worN=F_BAND, fs=fs)
    # Exact property of the bilinear map: 1e-8 covers coefficient rounding of sections whose poles
    # lie 2 pi 0.4 / fs from z = 1 (relative 1e-16 over (2.5e-3)^2, about 1e-10).
    np.testing.assert_allclose(h, _wd_warped(F_BAND, fs, low_pass), rtol=1e-8)
    worst = _check_against_analogue(sos, fs, lambda f: cf.wd_weighting(f, low_pass),
                                    lambda f: _wd_bound_db(f, fs, low_pass), F_BAND)
    # The measured maximum (at 30 Hz), pinned to the 4 decimals stated in the module's docstring.
    assert worst == pytest.approx(measured_db, abs=5e-5)


def test_wd_filter_with_a_5_percent_gain_error_fails_the_comparison():
    # Wrong data: 5 % is 0.42 dB, above the 0.03 dB warping bound at 1 kHz.
    fs = 1000.0
    sos = cf.wd_filter(fs).copy()
    sos[0, :3] *= 1.05
    with pytest.raises(AssertionError, match="exceeds the warping bound"):
        _check_against_analogue(sos, fs, cf.wd_weighting, lambda f: _wd_bound_db(f, fs, True), F_BAND)


def test_warped_frequency():
    # (fs/pi) tan(pi f/fs), and pre-warped at f_m it returns f_m itself (rounding only).
    assert cf.warped_frequency(30.0, 500.0) == pytest.approx(500.0 / math.pi * math.tan(math.pi * 30.0 / 500.0),
                                                             rel=1e-15)
    assert cf.warped_frequency(100.0, 500.0, f_match=100.0) == pytest.approx(100.0, rel=1e-14)
    with pytest.raises(InputError, match="Nyquist"):
        cf.warped_frequency(250.0, 500.0)


def test_wd_settling_time_is_the_high_pass_decay():
    # Slowest analogue pole: the 0.4 Hz high-pass, sigma = w1 / (2 Q1) = 2 pi 0.4 / sqrt2 = 1.7772 1/s;
    # to 1e-3: ln(1e3) / sigma = 3.887 s. Bilinear pole mapping changes sigma by O((sigma/fs)^2) ~ 1e-6.
    expected = math.log(1e3) / (TWO_PI * 0.4 / math.sqrt(2))
    assert cf.settling_time_s(cf.wd_filter(1000.0), 1000.0) == pytest.approx(expected, rel=1e-5)


# ------------------------------------------------------------------------------------------ Sperling


def test_sperling_rational_form_equals_the_formula():
    f = np.concatenate([[0.0], np.geomspace(1e-3, 1e3, 997)])
    np.testing.assert_allclose(cf.sperling_weighting(f, "vertical"), _b_z_formula(f), rtol=1e-12, atol=0)
    np.testing.assert_allclose(cf.sperling_weighting(f, "lateral"), 1.25 * _b_z_formula(f), rtol=1e-12, atol=0)
    for direction, factor in (("vertical", 1.0), ("lateral", 1.25)):
        b, a = cf.sperling_analogue(direction)
        _, h = freqs(b, a, worN=TWO_PI * f)
        np.testing.assert_allclose(np.abs(h), factor * _b_z_formula(f), rtol=1e-12, atol=1e-300)
        # Stable and minimum phase: poles in the open left half-plane, zeros at 0 and -2 pi 5.53 rad/s.
        assert np.all(np.roots(a).real < 0)
        np.testing.assert_allclose(np.sort(np.roots(b).real), [-TWO_PI * math.sqrt(1.911) / 0.25, 0.0], atol=1e-9)


def test_sperling_lateral_is_1_25_vertical():
    f = np.linspace(0.0, 100.0, 1001)
    np.testing.assert_allclose(cf.sperling_weighting(f, "lateral"), 1.25 * cf.sperling_weighting(f, "vertical"),
                               rtol=1e-15)
    assert cf.sperling_weighting(0.0) == 0.0  # N has a zero at p = 0


def _sperling_bound_db(f, fs):
    """Plain bilinear: ln|B(f_a)| - ln|B(f)| = s(xi) ln(f_a/f), |s| <= S_B; plus 1e-9 dB rounding."""
    return DB * S_B * _eps_plain(f, fs) + 1e-9


@pytest.mark.parametrize("fs, measured_db", [(1000.0, 0.0274), (500.0, 0.1101)])
@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_sperling_filter_is_the_warped_analogue(fs, measured_db, direction):
    sos = cf.sperling_filter(fs, direction)
    _, h = sosfreqz(sos, worN=F_BAND, fs=fs)
    b, a = cf.sperling_analogue(direction)
    _, exact = freqs(b, a, worN=2 * fs * np.tan(math.pi * F_BAND / fs))  # the analogue at the warped frequency
    np.testing.assert_allclose(h, exact, rtol=1e-9)  # rounding of three well-separated poles
    worst = _check_against_analogue(sos, fs, lambda f: cf.sperling_weighting(f, direction),
                                    lambda f: _sperling_bound_db(f, fs), F_BAND)
    assert worst == pytest.approx(measured_db, abs=5e-5)  # pinned measured maximum (at 30 Hz)


def test_sperling_filter_with_a_5_percent_gain_error_fails_the_comparison():
    fs = 1000.0
    sos = cf.sperling_filter(fs, "lateral").copy()
    sos[-1, :3] *= 1.05
    with pytest.raises(AssertionError, match="exceeds the warping bound"):
        _check_against_analogue(sos, fs, lambda f: cf.sperling_weighting(f, "lateral"),
                                lambda f: _sperling_bound_db(f, fs), F_BAND)


@pytest.mark.parametrize("f0", [1.0, 2.0, 5.0, 10.0])
def test_wz_of_a_filtered_sine_equals_the_weighted_formula(f0):
    # A sine of amplitude b through the digital filter: after the transient its r.m.s. over whole
    # periods is b |G_d(f0)| / sqrt2 exactly (fs/f0 samples per period, an integer >= 3).
    fs, b, direction = 500.0, 0.3, "lateral"
    sos = cf.sperling_filter(fs, direction)
    per = int(round(fs / f0))
    skip = math.ceil(cf.settling_time_s(sos, fs, residue=1e-10) * f0) * per  # transient below 1e-10
    t = np.arange(skip + 20 * per) / fs
    y = cf.apply_weighting(sos, b * np.sin(TWO_PI * f0 * t))[skip:]
    a_w = math.sqrt(np.mean(y * y))
    wz = cf.sperling_wz(a_w)
    expected = 4.42 * (b * _b_z_formula(f0) * 1.25 / math.sqrt(2)) ** 0.3
    # Tolerance: the filter's warping bound at f0, through the exponent 0.3, plus 1e-8 for the transient.
    rel = 10 ** (0.3 * _sperling_bound_db(f0, fs) / 20) - 1 + 1e-8
    assert wz == pytest.approx(expected, rel=rel)
    # And exactly the warped analogue's amplitude: G(j 2 fs tan(pi f0 / fs)).
    _, g = freqs(*cf.sperling_analogue(direction), worN=[2 * fs * math.tan(math.pi * f0 / fs)])
    assert a_w == pytest.approx(b * abs(g[0]) / math.sqrt(2), rel=1e-8)


def test_wz_coefficient_is_the_cm_peak_form():
    # Derived: 4.42 (b B / sqrt2)^0.3 [b in m/s^2] = c (100 b B)^0.3 with c = 4.42 / (2 x 100^2)^0.15.
    c = 4.42 / 20000**0.15
    assert c == pytest.approx(1.000617, abs=5e-7)
    b, f = 0.25, 3.0
    B = 1.25 * _b_z_formula(f)
    assert cf.sperling_wz(b * B / math.sqrt(2)) == pytest.approx(c * (100 * b * B) ** 0.3, rel=1e-14)


def test_classic_single_sine_formula_against_the_weighted_form():
    # sperling_wz_sine: 0.896 (b^3 F/f)^0.1 [b in cm/s^2] with the recalled F; against 4.42 (b B/sqrt2)^0.3.
    # The ratio is independent of b: (F / (3.017 f B^3))^0.1. Not a constant factor. The numbers below are
    # the agreement found (pinned to the 3 decimals the docstring states): a regression check of two
    # independently sourced formulas (B quoted, F recalled), not a confirmation of either.
    def ratio(b, f, direction):
        return cf.sperling_wz_sine(b, f, direction) / cf.sperling_wz(
            np.asarray(cf.sperling_weighting(f, direction)) * b / math.sqrt(2))

    np.testing.assert_allclose(ratio(0.1, 4.0, "vertical"), ratio(2.0, 4.0, "vertical"), rtol=1e-13)
    f = np.geomspace(0.5, 30.0, 30001)
    for direction, top, lo, hi, lo_1_10, hi_1_10, at_30 in (("vertical", 20.0, 0.990, 1.054, 0.990, 1.025, 1.156),
                                                            ("lateral", 26.0, 0.981, 1.059, 0.981, 1.032, 1.081)):
        r = ratio(1.0, f, direction)
        band, mid = f <= top, (f >= 1.0) & (f <= 10.0)
        assert r[band].min() == pytest.approx(lo, abs=5e-4) and r[band].max() == pytest.approx(hi, abs=5e-4)
        assert r[mid].min() == pytest.approx(lo_1_10, abs=5e-4) and r[mid].max() == pytest.approx(hi_1_10, abs=5e-4)
        assert r[-1] == pytest.approx(at_30, abs=5e-4)
        # The reading F = B^2 is refuted: its ratio to the weighted form spans 0.74..1.07, not a constant.
        B = np.asarray(cf.sperling_weighting(f, direction))
        rb = 0.896 * (100.0**3 * B**2 / f) ** 0.1 / cf.sperling_wz(B / math.sqrt(2))
        assert rb.max() - rb.min() > 0.3


def test_classic_formula_from_sperlings_displacement_form():
    # 2.7 (z^3 f^5 F)^0.1 with z = b / (2 pi f)^2 is 2.7 (2 pi)^-0.6 (b^3 F / f)^0.1: 2.7 (2 pi)^-0.6 = 0.8964,
    # the 0.896 of the recalled formula (both recalled: this checks their mutual consistency only).
    assert 2.7 * TWO_PI ** -0.6 == pytest.approx(0.896, abs=5e-4)
    b_cm, f = 30.0, 3.0
    F = cf.sperling_correction_factor(f, "vertical")
    assert F == pytest.approx(0.325 * 9.0, rel=1e-15)
    assert cf.sperling_wz_sine(b_cm / 100, f, "vertical") == pytest.approx(0.896 * (b_cm**3 * F / f) ** 0.1,
                                                                           rel=1e-14)


def test_wz_from_a_flat_psd_is_the_integral_of_b_squared():
    # One-sided PSD G0 on [0, 40] Hz: a_w^2 = G0 int B^2 df. Reference: scipy quad (1e-12). Trapezoid on a
    # 1 mHz grid: error ~ h^2/12 |B^2''| ~ 1e-7 relative (B^2 varies over >= 0.7 Hz); 1e-6 on a_w^2,
    # i.e. 1.5e-7 on Wz.
    g0 = 0.01
    f = np.linspace(0.0, 40.0, 40001)
    ms = g0 * 1.25**2 * quad(lambda x: _b_z_formula(x) ** 2, 0.0, 40.0, limit=200, epsabs=0, epsrel=1e-12)[0]
    wz = cf.sperling_wz_from_psd(f, np.full_like(f, g0), "lateral")
    assert wz == pytest.approx(4.42 * ms**0.15, rel=1.5e-7)


def test_wz_from_a_narrow_band_psd_is_bracketed_by_the_sine():
    # Mean square b^2/2 spread over [f0 - 0.01, f0 + 0.01] Hz: a_w^2 lies between (b^2/2) min B^2 and
    # (b^2/2) max B^2 over the band (mean-value bracket).
    b, f0, d = 0.2, 4.0, 0.01
    f = np.linspace(f0 - d, f0 + d, 201)
    wz = cf.sperling_wz_from_psd(f, np.full_like(f, b * b / 2 / (2 * d)), "vertical")
    B = _b_z_formula(f)
    assert 4.42 * (b * B.min() / math.sqrt(2)) ** 0.3 <= wz <= 4.42 * (b * B.max() / math.sqrt(2)) ** 0.3


# ------------------------------------------------------------------------------------------ EN 12299 windows


def test_window_rms_of_a_sine_with_whole_periods():
    # fs = 100 Hz, 2 Hz sine: a 5 s window is 500 samples, 10 periods of 50 samples, so its mean square is
    # A^2/2 exactly (sum of sin^2 over whole periods of >= 3 samples is N/2); rounding only (1e-13).
    fs, A = 100.0, 0.7
    t = np.arange(2300) / fs  # 23 s: 4 whole windows, the last 3 s dropped
    x = A * np.sin(TWO_PI * 2.0 * t + 0.3)
    rms = cf.wd_rms_windows(x, fs)
    assert rms.shape == (4,)
    np.testing.assert_allclose(rms, A / math.sqrt(2), rtol=1e-13)
    two = cf.wd_rms_windows(np.stack([x, 2 * x]), fs)
    np.testing.assert_allclose(two, [rms, 2 * rms], rtol=1e-13)


def test_p95_uses_numpys_linear_percentile():
    # Sorted v_0..v_19 = 1..20: position 0.95 x 19 = 18.05, so v_18 + 0.05 (v_19 - v_18) = 19.05.
    v = np.arange(20.0, 0.0, -1.0)
    assert cf.a_p95(v) == pytest.approx(19.05, abs=1e-12)
    # 60 windows (5 minutes of 5 s): position 56.05.
    v60 = np.linspace(0.01, 0.60, 60)
    assert cf.a_p95(v60) == pytest.approx(v60[56] + 0.05 * (v60[57] - v60[56]), rel=1e-13)


def test_nmv_lateral_is_six_times_a_yp95():
    assert cf.nmv_lateral(0.2) == pytest.approx(1.2, rel=1e-15)
    np.testing.assert_allclose(cf.nmv_lateral(np.array([0.0, 0.05])), [0.0, 0.3], rtol=1e-15)


def test_continuous_comfort_is_the_running_window_rms():
    fs, n = 100.0, 500
    rng = np.random.default_rng(3)
    x = rng.normal(scale=0.1, size=3000)
    cc = cf.continuous_comfort(x, fs)
    assert cc.shape == x.shape and np.all(np.isnan(cc[: n - 1])) and not np.any(np.isnan(cc[n - 1:]))
    # At the last sample of window m, Cc is that window's r.m.s.; elsewhere a direct mean (cumsum rounding 1e-12).
    np.testing.assert_allclose(cc[n - 1::n], cf.wd_rms_windows(x, fs), rtol=1e-12)
    k = 1234
    assert cc[k] == pytest.approx(math.sqrt(np.mean(x[k - n + 1: k + 1] ** 2)), rel=1e-12)
    # A steady sine with whole periods per window: A/sqrt2 at every sample from n - 1.
    s = 0.4 * np.sin(TWO_PI * 2.0 * np.arange(3000) / fs)
    np.testing.assert_allclose(cf.continuous_comfort(s, fs)[n - 1:], 0.4 / math.sqrt(2), rtol=1e-12)


def test_apply_weighting_axis():
    sos = cf.wd_filter(500.0)
    x = np.random.default_rng(4).normal(size=(3, 2000))
    np.testing.assert_array_equal(cf.apply_weighting(sos, x.T, axis=0).T, cf.apply_weighting(sos, x))


# ------------------------------------------------------------------------------------------ bad input


def _one_line_error(fn, *args, contains, **kwargs):
    with pytest.raises(InputError) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert "\n" not in message and contains in message, message
    return message


def test_bad_input_is_refused_in_one_line():
    _one_line_error(cf.sperling_weighting, [1.0, -2.0], contains="-2.0")
    _one_line_error(cf.wd_weighting, -0.5, contains="-0.5")
    _one_line_error(cf.sperling_weighting, 1.0, "sideways", contains="'sideways'")
    # fs too low for the 100 Hz low-pass: refused, naming what is needed and the way out.
    message = _one_line_error(cf.wd_filter, 200.0, contains="fs > 200 Hz")
    assert "low_pass=False" in message
    _one_line_error(cf.wd_filter, 150.0, contains="150")
    assert cf.wd_filter(150.0, low_pass=False).shape == (2, 6)
    _one_line_error(cf.sperling_filter, 0.0, contains="0.0")
    # Window longer than the record, or not a whole number of samples.
    _one_line_error(cf.wd_rms_windows, np.zeros(300), 100.0, contains="longer than the record")
    _one_line_error(cf.continuous_comfort, np.zeros(300), 100.0, contains="longer than the record")
    _one_line_error(cf.wd_rms_windows, np.zeros(3000), 100.0, window_s=5.005, contains="whole number")
    _one_line_error(cf.sperling_wz, -0.1, contains="-0.1")
    _one_line_error(cf.sperling_wz_sine, 0.1, 0.3, contains="0.3 Hz")
    _one_line_error(cf.sperling_wz_from_psd, [0.0, 2.0, 1.0], [1.0, 1.0, 1.0], contains="increasing")
    _one_line_error(cf.a_p95, [0.1, -0.2], contains="-0.2")
    _one_line_error(cf.nmv_lateral, float("nan"), contains="nan")
