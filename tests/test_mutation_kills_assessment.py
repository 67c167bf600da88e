"""Tests written to kill surviving mutants of ``simulator/analysis/assessment.py``'s
``CriterionResult.summary`` (issue 28; the run is in docs/testing.md). Hand-built sliding r.m.s.
records whose statistics are worked out here: counts, the Wilson interval's closed form, the
standard error of a two-value sample, where the largest value lies.

Then those of ``simulator/signals/bandpass.py`` and of assessment.py's record geometry
(``_record_geometry``, ``_settling_time``): the filters against closed forms written here (the
bilinear-transformed Butterworth prototype), hand-worked sliding windows, and every refusal at its
boundary, accepted on one side and refused on the other.
"""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

from simulator.analysis.assessment import CriterionResult, Settings, _record_geometry, _settling_time
from simulator.errors import InputError
from simulator.signals.bandpass import EDGE_DECAY, MIN_LOW_EDGE_HZ, BandPass, sliding_mean_square
from simulator.signals.decimation import StreamingDecimator


def _result(sliding, limit, predicted=None, outputs=("front", "rear")):
    sliding = np.asarray(sliding, dtype=float)
    return CriterionResult("guiding_force", "N", limit, tuple(outputs), sliding,
                           np.array([50.0, 60.0, 70.0])[:sliding.shape[2]], predicted)


def _wilson(k, n, z=1.959963984540054):
    # Wilson's score interval (the closed form, written here)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def test_exceedances_are_counted_above_the_limit_with_their_wilson_interval():
    # 4 realisations whose largest values are 1, 2, 3 and 5: one above a limit of 4
    rec = np.zeros((4, 2, 3))
    for i, m in enumerate((1.0, 2.0, 3.0, 5.0)):
        rec[i, i % 2, i % 3] = m
    s = _result(rec, 4.0).summary()
    assert s["exceedances"] == 1 and s["realisations"] == 4 and s["exceedance_fraction"] == 0.25
    assert s["exceedance_ci95"] == pytest.approx(_wilson(1, 4), rel=1e-12)
    assert s["exceedance_ci95"] == pytest.approx([0.0456, 0.6994], abs=1e-4)
    assert s["max_sliding_rms"] == pytest.approx(2.75, rel=1e-15) and s["largest_sliding_rms"] == 5.0
    # a maximum exactly at the limit is not above it
    assert _result(rec, 5.0).summary()["exceedances"] == 0


def test_a_99th_percentile_at_the_limit_passes():
    rec = np.full((3, 2, 3), 2.0)          # every realisation's largest value is 2: p99 = 2
    assert _result(rec, 2.0).summary()["passed"] is True
    assert _result(rec, 1.999).summary()["passed"] is False


def test_the_mean_square_s_standard_error_is_the_realisations_spread():
    # two realisations of one window: r.m.s. 1 and 3, mean squares 1 and 9: mean 5, SE = s / sqrt(2)
    # with s = std([1, 9], ddof=1) = 5.657: SE = 4.0; r.m.s. of the mean square sqrt(5)
    s = _result([[[1.0]], [[3.0]]], 10.0, outputs=("front",)).summary()
    assert s["mean_sliding_mean_square"]["front"] == pytest.approx(5.0, rel=1e-15)
    assert s["mean_sliding_mean_square_se"]["front"] == pytest.approx(4.0, rel=1e-15)
    assert s["mean_sliding_rms"]["front"] == pytest.approx(math.sqrt(5.0), rel=1e-15)
    one = _result([[[1.0, 2.0, 3.0], [2.0, 2.0, 2.0]]], 10.0).summary()   # one realisation: no spread
    assert all(math.isnan(v) for v in one["mean_sliding_mean_square_se"].values())


def test_the_largest_value_is_located_in_its_signal_and_window():
    rec = np.zeros((2, 2, 3))
    rec[0, 1, 2] = 7.0      # realisation 0: the rear signal, the third window (centre 70 m)
    rec[1, 0, 1] = 4.0      # realisation 1: the front signal, the second window (60 m)
    per = _result(rec, 10.0).summary()["per_realisation"]
    assert per == [{"max_sliding_rms": 7.0, "output": "rear", "window_centre_m": 70.0},
                   {"max_sliding_rms": 4.0, "output": "front", "window_centre_m": 60.0}]


def test_the_summary_names_what_docs_assessment_md_names():
    rec = np.ones((2, 2, 3))
    s = _result(rec, 2.0).summary()
    assert set(s) == {"unit", "limit", "outputs", "predicted_rms", "mean_sliding_rms", "mean_sliding_mean_square",
                      "mean_sliding_mean_square_se", "max_sliding_rms", "p99_max_sliding_rms", "largest_sliding_rms",
                      "exceedances", "realisations", "exceedance_fraction", "exceedance_ci95", "per_realisation",
                      "passed"}
    assert s["unit"] == "N" and s["outputs"] == ["front", "rear"] and s["predicted_rms"] is None
    assert _result(rec, 2.0, np.array([0.5, 0.7])).summary()["predicted_rms"] == {"front": 0.5, "rear": 0.7}


# --------------------------------------------------------------------------- the band-pass and the sliding window
# (the rest of issue 28's list: simulator/signals/bandpass.py and assessment.py's record geometry, mutated in a
# later run, docs/testing.md). The filters' expectations are closed forms written here: the bilinear transform
# of the analogue Butterworth prototype (scipy's design prewarps the band edges, t = tan(pi f / fs)), not
# scipy's sos or zpk of the code under test.


def _butter_gain2(f, f_lo, f_hi, fs, order):
    # one pass, |H|^2 = 1 / (1 + w^(2n)) with the low-pass-to-band-pass map w = (t^2 - t_lo t_hi) / (t (t_hi - t_lo))
    t, t_lo, t_hi = (np.tan(np.pi * np.asarray(v, dtype=float) / fs) for v in (f, f_lo, f_hi))
    w = (t * t - t_lo * t_hi) / (t * (t_hi - t_lo))
    return 1.0 / (1.0 + w ** (2 * order))


def _digital_poles(analogue):
    # bilinear transform with Omega = 2 tan(pi f / fs): z = (2 + s) / (2 - s)
    s = np.asarray(analogue, dtype=complex)
    return (2.0 + s) / (2.0 - s)


def _prototype(order):
    k = np.arange(order)
    return np.exp(1j * np.pi * (2 * k + order + 1) / (2 * order))   # left half-plane Butterworth poles


def _band_poles(f_lo, f_hi, fs, order):
    w_lo, w_hi = 2 * np.tan(np.pi * f_lo / fs), 2 * np.tan(np.pi * f_hi / fs)
    p, bw, w0sq = _prototype(order), w_hi - w_lo, w_lo * w_hi
    root = np.sqrt((p * bw) ** 2 - 4 * w0sq)
    return _digital_poles(np.concatenate([(p * bw + root) / 2, (p * bw - root) / 2]))


def _low_poles(fc, fs, order):
    return _digital_poles(2 * np.tan(np.pi * fc / fs) * _prototype(order))


def _settle(poles, fs):
    # the slowest pole |z| decays as |z|^k = exp(-sigma t): to 1e-3 in ln(1e3) / sigma
    return math.log(1e3) / (float(np.min(-np.log(np.abs(poles)))) * fs)


@pytest.mark.parametrize("order", [1, 2, 4])
def test_band_pass_power_gain_is_the_butterworth_closed_form_squared(order):
    # |H|^4 of the forward-backward filter against the prewarped closed form, at the edges (1/4: the
    # -6 dB of two -3 dB passes), the geometric centre (1) and outside; 1e-9 is the rounding of scipy's
    # design and of sosfreqz (a wrong order or a power 2 instead of 4 is off by > 1e-2 somewhere here).
    f_lo, f_hi, fs = 1.5, 6.0, 100.0
    bp = BandPass(f_lo, f_hi, fs, order)
    f = np.array([0.3, f_lo, 2.2, 3.0, f_hi, 9.0, 30.0])
    expect = _butter_gain2(f, f_lo, f_hi, fs, order) ** 2
    np.testing.assert_allclose(bp.power_gain(f), expect, rtol=1e-9, atol=1e-15)
    assert bp.power_gain(f_lo)[0] == pytest.approx(0.25, abs=1e-9)
    assert bp.power_gain(f_lo).shape == (1,)    # a scalar in, an array of one out


@pytest.mark.parametrize("order", [1, 2, 3])
def test_band_pass_settling_time_is_its_slowest_pole_s(order):
    # the poles of the bilinear-transformed prototype, worked out here; the slowest (largest |z|) sets the
    # time to 1e-3: EDGE_DECAY / sigma. 1e-9: the roots of scipy's second-order sections vs these.
    f_lo, f_hi, fs = 1.0, 5.0, 100.0
    expect = _settle(_band_poles(f_lo, f_hi, fs, order), fs)
    assert BandPass(f_lo, f_hi, fs, order).settling_time_s == pytest.approx(expect, rel=1e-9)
    assert EDGE_DECAY == math.log(1e3)
    # half the sample rate, the same band in samples: twice the time (a rate multiplied, not divided)
    assert BandPass(0.5 * f_lo, 0.5 * f_hi, 0.5 * fs, order).settling_time_s == pytest.approx(2 * expect, rel=1e-9)


def test_band_pass_apply_filters_along_the_given_axis():
    # scipy.signal's own zero-phase filter of the prewarped Butterworth (sosfiltfilt of butter's sos) is the
    # reference (the same algorithm: 1e-12 is rounding): along the last axis by default, along axis 0 when told;
    # an integer record as its floats.
    from scipy.signal import butter, sosfiltfilt

    rng = np.random.default_rng(11)
    x = rng.standard_normal((3, 400))
    bp = BandPass(2.0, 8.0, 50.0, 2)
    ref = sosfiltfilt(butter(2, [2.0, 8.0], btype="bandpass", fs=50.0, output="sos"), x, axis=-1)
    np.testing.assert_allclose(bp.apply(x), ref, rtol=0, atol=1e-12)
    np.testing.assert_allclose(bp.apply(x.T, axis=0), ref.T, rtol=0, atol=1e-12)
    xi = np.arange(400) % 7 - 3
    np.testing.assert_allclose(bp.apply(xi), bp.apply(xi.astype(float)), rtol=0, atol=0)


def test_band_pass_accepts_its_documented_ranges_and_refuses_the_rest():
    # 0 < f_lo < f_hi < fs / 2 and an integer order 1..8 (the class's rule); the boundaries on both sides
    fs = 100.0
    for args in [(1e-6, 49.999, fs, 2), (1.0, 1.0 + 1e-9, fs, 2), (1.0, 5.0, fs, 1), (1.0, 5.0, fs, 8)]:
        BandPass(*args)
    for args, words in [((0.0, 5.0, fs, 2), "Nyquist"), ((5.0, 5.0, fs, 2), "Nyquist"),
                        ((6.0, 5.0, fs, 2), "Nyquist"), ((1.0, 50.0, fs, 2), "Nyquist"),
                        ((1.0, 5.0, fs, 0), "order 0 must be an integer from 1 to 8"),
                        ((1.0, 5.0, fs, 9), "order 9 must be"), ((1.0, 5.0, fs, 2.0), "order 2.0 must be")]:
        with pytest.raises(InputError, match=words):
            BandPass(*args)
    with pytest.raises(InputError) as e:
        BandPass(1.0, 60.0, fs)
    assert str(e.value) == "band-pass 1-60 Hz must lie inside (0, 50) Hz, the Nyquist band at 100 Hz"


def test_band_around_f0_keeps_its_lower_edge_at_half_a_hertz():
    # f0 +- half width (the docstring), the lower edge held at MIN_LOW_EDGE_HZ = 0.5 Hz (the module's constant,
    # a default pin, not physics); fs and order passed through
    b = BandPass.around(5.0, 2.0, 80.0, 3)
    assert (b.f_lo, b.f_hi, b.fs, b.order) == (3.0, 7.0, 80.0, 3)
    b = BandPass.around(1.5, 2.0, 80.0)
    assert (b.f_lo, b.f_hi, b.order) == (MIN_LOW_EDGE_HZ, 3.5, 2) and MIN_LOW_EDGE_HZ == 0.5
    assert BandPass.around(2.5, 2.0, 80.0).f_lo == 0.5       # exactly at the floor: the floor either way
    assert BandPass.around(2.6, 2.0, 80.0).f_lo == pytest.approx(0.6, abs=1e-15)
    assert b.description == ("Butterworth band-pass 0.5-3.5 Hz, order 2 per pass, applied forward and backward "
                             "(zero phase, power gain |H|^4)")


def test_sliding_windows_that_end_at_the_record_s_last_sample():
    # T = 1000 x 0.01 = 10 s; windows of 4 s every 2 s start at 0, 2, 4, 6: (T - W) / S = 3 exactly, so four
    # windows, the last ending at T exactly (the interpolation's last interval). x = 1 up to t = 6.00 s, 3 after,
    # and 5 at the last sample: the trapezoidal intervals are 1 x dt, one of (1 + 9) / 2 dt, 9 dt, and the last
    # (9 + 25) / 2 dt = 0.17. Hand-worked mean squares: [0,4], [2,6]: 1; [4,8]: (2 + 0.05 + 1.99 x 9) / 4;
    # [6,10]: (0.05 + 3.98 x 9 + 0.17) / 4. Exact to rounding (1e-12).
    dt = 0.01
    x = np.where(np.arange(1001) <= 600, 1.0, 3.0)
    x[-1] = 5.0
    ms, starts = sliding_mean_square(x, dt, 4.0, 2.0)
    np.testing.assert_allclose(starts, [0.0, 2.0, 4.0, 6.0], rtol=0, atol=1e-15)
    w3 = (2.0 * 1.0 + 0.01 * 5.0 + 1.99 * 9.0) / 4.0
    w4 = (0.01 * 5.0 + 3.98 * 9.0 + 0.17) / 4.0
    np.testing.assert_allclose(ms, [1.0, 1.0, w3, w4], rtol=1e-12)
    # a window of the whole record is one window
    ms1, st1 = sliding_mean_square(x, dt, 10.0, 3.0)
    assert st1.tolist() == [0.0]
    np.testing.assert_allclose(ms1, [(6.0 * 1.0 + 0.01 * 5.0 + 3.98 * 9.0 + 0.17) / 10.0], rtol=1e-12)
    # an int16 record (a data logger's counts): squared as floats, 300^2 = 9e4 beyond int16's 32767
    ms16, _ = sliding_mean_square(np.full(101, 300, dtype=np.int16), dt, 0.5, 0.5)
    np.testing.assert_allclose(ms16, [9e4, 9e4], rtol=1e-12)


def test_sliding_window_refusals_at_their_boundaries():
    # window and step > 0; a window up to the record's length (to rounding, 1e-12) is accepted, beyond refused
    x = np.ones(101)            # T = 100 x 0.01 = 1 s
    for w, s in [(0.0, 0.1), (0.5, 0.0), (-0.5, 0.1), (0.5, -0.1)]:
        with pytest.raises(InputError, match="must be > 0"):
            sliding_mean_square(x, 0.01, w, s)
    for w, n_w in [(1.0, 1), (0.5, 6)]:         # (1 - 0.5) / 0.1 = 5 steps: 6 windows
        ms, starts = sliding_mean_square(x, 0.01, w, 0.1)
        assert starts.size == n_w and ms == pytest.approx(np.ones(n_w), rel=1e-12)
    for w in (1.005, 1.2):                      # half a sample beyond T, and far beyond
        with pytest.raises(InputError, match=f"window of {w:g} s is longer than the record of 1 s"):
            sliding_mean_square(x, 0.01, w, 0.1)


# --------------------------------------------------------------------------- assessment.py: the record's geometry


def _keeper(q, fs, n):
    # what _record_geometry reads of a RecordKeeper: the decimated step, the decimator, the record's length
    dec = StreamingDecimator(q, fs)
    return types.SimpleNamespace(dt=q / fs, decimator=dec, records=np.empty((1, 1, n)))


def test_settling_time_of_the_anti_alias_filter_is_its_slowest_pole_s():
    # no decimation: no filter, no edge
    assert _settling_time(StreamingDecimator(1, 1000.0)) == 0.0
    # q = 10 at 1 kHz: the order-8 Butterworth low-pass at 0.3 x 100 Hz = 30 Hz, its poles worked out here
    expect = _settle(_low_poles(30.0, 1000.0, 8), 1000.0)
    assert _settling_time(StreamingDecimator(10, 1000.0)) == pytest.approx(expect, rel=1e-9)
    assert 0.05 < expect < 0.2
    # a hand-made filter with real poles 0.5, 0.2 ((1 - 0.5/z)(1 - 0.2/z)) and -0.9, 0.3 ((1 + 0.9/z)(1 - 0.3/z)):
    # the slowest is |-0.9|,
    # ln(1e3) / (-ln 0.9 x fs); a stand-in decimator of q = 2 (any q > 1 has a filter)
    sos = np.array([[1.0, 0.0, 0.0, 1.0, -0.7, 0.1], [1.0, 0.0, 0.0, 1.0, 0.6, -0.27]])
    dec = types.SimpleNamespace(q=2, fs=1000.0, sos=sos)
    assert _settling_time(dec) == pytest.approx(math.log(1e3) / (-math.log(0.9) * 1000.0), rel=1e-12)


@pytest.mark.parametrize("speed", [20.0, 50.0])
def test_record_geometry_is_the_band_s_edges_and_the_window_in_metres(speed):
    # 30 s at 1 kHz decimated by 10 (dt = 0.01 s): the edge is the band-pass's and the anti-alias filter's
    # settling times (their poles worked out here), cut at each end in whole samples; the window and step
    # are 100 m and 10 m of track at the speed (5 s and 0.5 s at 20 m/s, 2 s and 0.2 s at 50 m/s); the
    # assessed record is what is left, n - 2 n_edge samples, (n - 2 n_edge - 1) dt long.
    n, dt = 3000, 0.01
    keeper = _keeper(10, 1000.0, n)
    band, edge, n_edge, window_s, step_s, record_s = _record_geometry(
        3.0, keeper, types.SimpleNamespace(duration=30.0), Settings(100.0, 10.0, 2.0, 2), speed)
    assert (band.f_lo, band.f_hi, band.fs, band.order) == (1.0, 5.0, pytest.approx(100.0, rel=1e-15), 2)
    expect_edge = _settle(_band_poles(1.0, 5.0, 100.0, 2), 100.0) + _settle(_low_poles(30.0, 1000.0, 8), 1000.0)
    assert edge == pytest.approx(expect_edge, rel=1e-9)
    assert n_edge == math.ceil(expect_edge / dt) and abs(expect_edge / dt - round(expect_edge / dt)) > 1e-3
    assert window_s == pytest.approx(100.0 / speed, rel=1e-15) and step_s == pytest.approx(10.0 / speed, rel=1e-15)
    assert record_s == pytest.approx((n - 2 * n_edge - 1) * dt, rel=1e-15)
    # without decimation (q = 1 at 100 Hz) only the band-pass's edge
    geo = _record_geometry(3.0, _keeper(1, 100.0, n), types.SimpleNamespace(duration=30.0),
                           Settings(100.0, 10.0, 2.0, 2), speed)
    assert geo[1] == pytest.approx(_settle(_band_poles(1.0, 5.0, 100.0, 2), 100.0), rel=1e-9)
    # the order of the settings, not the band-pass's default 2: order 4, its own poles
    geo = _record_geometry(3.0, keeper, types.SimpleNamespace(duration=30.0), Settings(100.0, 10.0, 2.0, 4), speed)
    assert geo[0].order == 4
    assert geo[1] == pytest.approx(_settle(_band_poles(1.0, 5.0, 100.0, 4), 100.0)
                                   + _settle(_low_poles(30.0, 1000.0, 8), 1000.0), rel=1e-9)


def test_record_geometry_refusals_at_their_boundaries():
    # At 100 Hz after decimation the band's top may reach BAND_TOP_FRACTION x 100 = 25 Hz, not beyond
    # (the anti-alias cut-off is 0.3 x 100 = 30 Hz). The record must keep 2 samples between the edges, and
    # the window fit in what is left: each accepted exactly at its boundary, refused one step beyond.
    n, dt, plan = 3000, 0.01, types.SimpleNamespace(duration=30.0)
    st = Settings(100.0, 10.0, 2.0, 2)
    assert _record_geometry(23.0, _keeper(10, 1000.0, n), plan, st, 20.0)[0].f_hi == 25.0
    with pytest.raises(InputError) as e:
        _record_geometry(23.5, _keeper(10, 1000.0, n), plan, st, 20.0)
    assert str(e.value) == ("the band 21.5-25.5 Hz reaches the decimated records' anti-alias filter "
                            "(cut-off 30 Hz)")
    n_edge = _record_geometry(3.0, _keeper(10, 1000.0, n), plan, st, 20.0)[2]
    # n = 2 n_edge + 2: a record of one step dt; a window of dt (0.01 m at 1 m/s) fits exactly
    tiny = Settings(0.01, 0.01, 2.0, 2)
    geo = _record_geometry(3.0, _keeper(10, 1000.0, 2 * n_edge + 2), plan, tiny, 1.0)
    assert geo[2] == n_edge and geo[5] == pytest.approx(dt, rel=1e-12) and geo[3] <= geo[5]
    edge = _settle(_band_poles(1.0, 5.0, 100.0, 2), 100.0) + _settle(_low_poles(30.0, 1000.0, 8), 1000.0)
    with pytest.raises(InputError) as e:
        _record_geometry(3.0, _keeper(10, 1000.0, 2 * n_edge + 1), plan, tiny, 1.0)
    assert str(e.value) == (f"the record of 30 s is shorter than the filter's edges 2 x {edge:.3g} s: "
                            "raise simulation.duration_s")
    # the window against the assessed record: 100 m at 20 m/s is 5 s; a record of exactly 5 s fits
    fits = 2 * n_edge + 501                     # (fits - 2 n_edge - 1) x 0.01 = 5 s
    assert _record_geometry(3.0, _keeper(10, 1000.0, fits), plan, st, 20.0)[5] == pytest.approx(5.0, rel=1e-12)
    with pytest.raises(InputError) as e:
        _record_geometry(3.0, _keeper(10, 1000.0, fits - 1), plan, st, 20.0)
    assert str(e.value) == (f"the window of 100 m (5 s at 72 km/h) is longer than the assessed record of 4.99 s "
                            f"(30 s less the filter edges 2 x {edge:.3g} s): raise simulation.duration_s or lower "
                            "assessment.window_m")


# --------------------------------------------------------------------------- assessment.py: the rest of its small functions
# (survivors of the same later run: Settings.from_scenario, dominant_frequency, bogie_masses, summary)


def test_settings_are_read_from_every_key_of_the_scenario():
    # non-default values in every [assessment] key, so that none can fall back to Settings' defaults
    from simulator.scenario import load_scenario

    s = load_scenario(None).with_overrides({"assessment.window_m": 80.0, "assessment.step_m": 5.0,
                                            "assessment.band_half_width_hz": 1.5, "assessment.filter_order": 3,
                                            "assessment.alpha": 0.85})
    assert Settings.from_scenario(s) == Settings(80.0, 5.0, 1.5, 3, 0.85)


@pytest.mark.parametrize("f_sine", [3.125, 0.5])
def test_dominant_frequency_is_a_bin_of_8_s_segments_from_half_a_hertz(f_sine):
    # Welch segments of 8 s have bins at k / 8 Hz (the docstring's 0.125 Hz): a sine on a bin is found exactly
    # (3.125 Hz is bin 25; 9 s segments would give 28 / 9 = 3.111 Hz). The search starts at MIN_F0_HZ = 0.5 Hz
    # inclusive: a sine at exactly 0.5 Hz (bin 4) is found there, not at the next bin 0.625 Hz.
    from simulator.analysis.assessment import MIN_F0_HZ, dominant_frequency

    dt = 0.01
    t = np.arange(6000) * dt
    rec = np.array([np.sin(2 * np.pi * f_sine * t + ph) for ph in (0.1, 1.3)])
    assert MIN_F0_HZ == 0.5
    assert dominant_frequency(rec, dt) == f_sine


def test_bogie_masses_do_not_depend_on_which_end_of_an_element_is_the_wheelset():
    # The coach's elements run frame -> wheelset; the same elements written wheelset -> frame join the same
    # bodies, so m+ stays m_b + 2 m_0 = 6.5 t per frame (tests/test_vehicle_assessment.py's value). Reading only
    # one end would leave frame_1 with one wheelset: 3.7 + 1.4 = 5.1 t.
    import dataclasses

    from simulator.analysis.assessment import bogie_masses
    from simulator.model.vehicles import get_vehicle

    coach = get_vehicle("coach-y32")
    flip = tuple(dataclasses.replace(e, body_a=e.body_b, point_a=e.point_b, body_b=e.body_a, point_b=e.point_a)
                 if e.body_a == "frame_1" else e for e in coach.elements)
    assert bogie_masses(dataclasses.replace(coach, elements=flip)) == {"frame_1": 6500.0, "frame_2": 6500.0}


def test_a_vehicle_without_a_bogie_frame_is_refused_with_the_reason():
    # the message in full (tests/test_vehicle_assessment.py checks its start and that it is one line)
    from simulator.analysis.assessment import bogie_masses
    from simulator.model.vehicle import Body, Vehicle, Wheelset

    body = Body("wheelset", 1400.0, 700.0, coordinates=("y", "psi"), kind="wheelset")
    lone = Vehicle("lone", (body,), (), (Wheelset("1", "wheelset", 0.0, 0.75, 0.45, 0.15, 1e3, 5.5e4),))
    with pytest.raises(InputError) as e:
        bogie_masses(lone)
    assert str(e.value) == ("vehicle 'lone' has no body of kind 'frame' joined to a wheelset: the assessment's "
                            "frame-acceleration limit needs the bogie mass m+")


def test_one_realisation_s_standard_error_is_nan_without_a_warning():
    # With one realisation there is no spread: the summary says NaN by its own branch, not by numpy's
    # std(ddof=1) of one value (which also gives NaN, but with a "Degrees of freedom <= 0" RuntimeWarning).
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = _result([[[1.0, 2.0, 3.0], [2.0, 2.0, 2.0]]], 10.0).summary()
    assert all(math.isnan(v) for v in s["mean_sliding_mean_square_se"].values())
