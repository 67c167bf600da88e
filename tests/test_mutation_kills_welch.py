"""Tests written to kill mutants of ``WelchAccumulator`` that survived mutation testing (issue 17, item 5;
docs/testing.md, "Mutation testing").

Every expected value comes from outside the class: ``scipy.signal.welch`` with every setting spelled
out (Hann, hop nperseg / 2, no detrend, density) on the whole record, ``scipy.signal.upfirdn`` with the
decimating FIR's taps for the decimated estimates, the closed forms of the Hann window (w_n = sin^2(pi n
/ N), sum w^2 = 3 N / 8), of the bin frequencies (k fs / N) and of the equivalent degrees of freedom
(nu = 36 K^2 / (19 K - 1), Welch 1967), the direct DTFT sum of the FIR's taps, and the rules stated in
the docstrings (channels, units, messages, the kernels' layout of ``KernelView``).

Tolerances: 1e-12 relative where only the summation order of the FFT sums differs from scipy's (the
streamed sums add the same segments in another order); 1e-10 where the decimated record also comes
from another implementation of the same FIR (upfirdn agrees with the streaming decimator to 1e-13
absolute on unit-variance samples, see tests/test_spectra.py).
"""

from __future__ import annotations

import re
import types

import numpy as np
import pytest
import scipy.signal

from simulator.engine.ensemble import Chunk, KernelView
from simulator.errors import InputError
from simulator.signals.decimation import Decimator, StreamingFIRDecimator
from simulator.signals.spectra import WelchAccumulator

DEFAULT_CHANNELS = ("frame_acceleration_centre", "frame_acceleration_front", "frame_acceleration_rear",
                    "eta_front", "eta_rear")


def _scipy_psd(x, fs, nperseg):
    """One-sided Welch PSD per Hz along the last axis, every setting written out."""
    return scipy.signal.welch(x, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend=False,
                              scaling="density", return_onesided=True, axis=-1)


def _exact(message):
    """A pytest ``match`` pattern for exactly this message (not a part of a longer one)."""
    return "^" + re.escape(message) + "$"


def _arrays_chunks(acc, y, front, rear, cuts, realisations=None):
    """Feed (n_r, n_y, n) outputs and (n_r, n) inputs as explicit-array chunks cut at ``cuts``."""
    n_r = y.shape[0]
    realisations = range(n_r) if realisations is None else realisations
    for a, b in zip(cuts[:-1], cuts[1:]):
        acc.accept(Chunk(realisations, a, y[:, :, a:b], front[:, a:b], rear[:, a:b], None))


class _KernelOnlyChunk(Chunk):
    """A chunk whose array attributes must not be formed: the accumulator reads the kernels' layout."""

    @property
    def outputs(self):
        raise AssertionError("the accumulator formed chunk.outputs instead of reading the kernel layout")

    @property
    def eta_front(self):
        raise AssertionError("the accumulator formed chunk.eta_front instead of reading the kernel layout")

    @property
    def eta_rear(self):
        raise AssertionError("the accumulator formed chunk.eta_rear instead of reading the kernel layout")


def _kernel_record(rng, n_r, n_y, n, lanes, s, n_a):
    """A record in the kernels' layout and the signals each channel must see.

    Y (n, n_y, lanes): outputs, lanes >= n_r padded with large garbage; R (s n + 1 + n_a, lanes): track
    rows, the rear wheelset reads row s k and the front one row s k + n_a (KernelView's docstring).
    Returns Y, R and the expected (n_ch, n_r, n) signals: the outputs, then eta_front, eta_rear.
    """
    Y = rng.standard_normal((n, n_y, lanes))
    Y[:, :, n_r:] *= 1e6
    R = rng.standard_normal((s * n + 1 + n_a, lanes))
    R[:, n_r:] *= 1e6
    k = np.arange(n)
    expected = np.concatenate([Y[:, :, :n_r].transpose(1, 2, 0), R[n_a + s * k, :n_r].T[None],
                               R[s * k, :n_r].T[None]])
    return Y, R, expected


def _kernel_chunks(acc, Y, R, cuts, s, n_a, n_r, chunk_class=_KernelOnlyChunk):
    for a, b in zip(cuts[:-1], cuts[1:]):
        view = KernelView(y=Y[a:b], rows=R[s * a:s * b + 1 + n_a], s=s, n_a=n_a, n_r=n_r)
        assert view.n_k == b - a
        acc.accept(chunk_class(range(n_r), a, kernel=view))


def _decimated(x, q):
    """The streaming decimator's output for the whole record, from scipy.signal.upfirdn with the same
    single-stage taps (output j = sum_k h_k x_{j q - k}); the first ``first`` outputs, whose history
    reaches before the record, are not produced (decimation.StreamingFIRDecimator.first)."""
    taps = Decimator(q).taps
    n = x.shape[-1]
    first = StreamingFIRDecimator(q).first
    return scipy.signal.upfirdn(taps, x, down=q, axis=-1)[..., first:(n - 1) // q + 1]


# --------------------------------------------------------------------------- construction


def test_defaults_follow_the_docstring():
    # Default channels: "the three frame accelerations and the two inputs"; their units m/s^2 and m;
    # decimation 1 (the estimate at fs); nothing accumulated yet.
    fs, N = 200.0, 64
    acc = WelchAccumulator(fs, N)
    assert acc.channels == DEFAULT_CHANNELS
    assert acc.units == ("m/s^2",) * 3 + ("m", "m")
    assert acc.psd_units == ("(m/s^2)^2/Hz",) * 3 + ("m^2/Hz", "m^2/Hz")
    assert acc.decimation == 1 and acc.fs == fs and acc.input_fs == fs and acc.nperseg == N
    assert acc.band is None and acc.count == 0 and acc.segments == 0 and acc.last_part is None
    assert acc.band_mean_square == []
    # bin k at k fs / N, k = 0 .. N / 2
    np.testing.assert_array_equal(acc.freqs, np.arange(N // 2 + 1) * (fs / N))
    np.testing.assert_array_equal(acc.psd_sum, np.zeros((5, N // 2 + 1)))
    # the periodic Hann window sin^2(pi n / N), and the density scale 1 / (fs sum w^2), sum w^2 = 3 N / 8
    np.testing.assert_allclose(acc.window, np.sin(np.pi * np.arange(N) / N) ** 2, rtol=0, atol=1e-15)
    assert acc.scale == pytest.approx(1.0 / (fs * 3 * N / 8), rel=1e-14)


def test_settings_given_are_kept():
    acc = WelchAccumulator(800.0, 32, (1.0, 5.0), channels=["y", "eta_front", "eta_rear"],
                           units=["rad", "m", "m"], decimation=4)
    assert acc.channels == ("y", "eta_front", "eta_rear") and acc.units == ("rad", "m", "m")
    assert acc.psd_units == ("rad^2/Hz", "m^2/Hz", "m^2/Hz")
    assert acc.decimation == 4 and acc.input_fs == 800.0 and acc.fs == 200.0 and acc.band == (1.0, 5.0)
    np.testing.assert_array_equal(acc.freqs, np.arange(17) * (200.0 / 32))  # at fs / q
    assert acc.scale == pytest.approx(1.0 / (200.0 * 3 * 32 / 8), rel=1e-14)
    assert acc.psd_sum.shape == (3, 17)


def test_one_unit_per_channel():
    with pytest.raises(InputError, match=_exact("WelchAccumulator: one unit per channel")):
        WelchAccumulator(100.0, 64, channels=("a", "eta_front", "eta_rear"), units=("m", "m"))
    with pytest.raises(InputError, match=_exact("WelchAccumulator: one unit per channel")):
        WelchAccumulator(100.0, 64, units=("m",) * 4)  # the five default channels


def test_for_plan_takes_the_plan_settings():
    # for_plan's docstring: the run's outputs and inputs at 1 / dt, the plan's segment length (and its
    # decimation, band and output units). A stand-in plan with only the attributes a RunPlan offers.
    outputs = (types.SimpleNamespace(name="a", unit="m/s^2"), types.SimpleNamespace(name="b", unit="rad"))
    plan = types.SimpleNamespace(dt=0.004, welch_nperseg=128, effective_band_hz=(0.5, 12.0),
                                 output_names=("a", "b"), outputs=outputs, welch_decimation=4)
    acc = WelchAccumulator.for_plan(plan)
    assert acc.input_fs == pytest.approx(250.0, rel=1e-15) and acc.fs == pytest.approx(62.5, rel=1e-15)
    assert acc.nperseg == 128 and acc.decimation == 4 and acc.band == (0.5, 12.0)
    assert acc.channels == ("a", "b", "eta_front", "eta_rear")
    assert acc.units == ("m/s^2", "rad", "m", "m")
    assert WelchAccumulator.for_plan(plan, band=(1.0, 2.0)).band == (1.0, 2.0)


def test_input_gain_is_the_power_gain_of_the_fir_at_the_input_rate():
    # |sum_k h_k exp(-2 pi i f k / fs)|^2 summed directly over the single-stage FIR of q = 2, f in Hz
    # at the input rate fs (not at fs / q); 1 everywhere without decimation. Tolerance: rounding of a
    # 103-term sum (1e-16 relative per term); atol 1e-15 for the stop band, where the power is ~1e-12
    # and the cancelling sum loses relative precision.
    fs, q = 200.0, 2
    f = np.array([0.0, 3.0, 20.0, 45.0, 49.0, 60.0, 99.0])
    taps = Decimator(q).taps
    direct = np.abs(np.exp(-2j * np.pi * np.outer(f, np.arange(taps.size)) / fs) @ taps) ** 2
    got = WelchAccumulator(fs, 64, decimation=q).input_gain(f)
    np.testing.assert_allclose(got, direct, rtol=1e-10, atol=1e-15)
    # decimation.py: pass band (to 0.8 x the new Nyquist, 40 Hz) within 4.2e-4 of 1 in power; from the
    # new Nyquist frequency (50 Hz) on at least 80 dB down (power <= 1e-8).
    assert abs(got[0] - 1) < 4.2e-4 and abs(got[2] - 1) < 4.2e-4 and np.all(got[-2:] <= 1e-8)
    np.testing.assert_array_equal(WelchAccumulator(fs, 64).input_gain(f), np.ones(f.size))


# --------------------------------------------------------------------------- streamed estimates


def test_two_blocks_each_equal_scipy_welch_and_the_band_integral_includes_both_edges():
    # Two blocks of 3 and 2 realisations with uneven chunks; bins on a 1 Hz grid (fs = N = 64) so that
    # the band (2, 5) Hz has bins exactly on both edges: bins 2, 3, 4, 5 times df = 1 Hz.
    rng = np.random.default_rng(11)
    fs, N, n = 64.0, 64, 1000
    acc = WelchAccumulator(fs, N, (2.0, 5.0))
    blocks = [rng.standard_normal((3, 3, n)), rng.standard_normal((2, 3, n))]
    etas = [rng.standard_normal((2, 3, n)), rng.standard_normal((2, 2, n))]
    cuts = [0, 1, 31, 64, 65, 300, 701, 1000]
    psds = []
    for b, (y, (front, rear)) in enumerate(zip(blocks, etas)):
        _arrays_chunks(acc, y, front, rear, cuts)
        acc.end_block()
        f, P = _scipy_psd(np.concatenate([y.transpose(1, 0, 2), front[None], rear[None]]), fs, N)  # (5, n_r, n_f)
        psds.append(P)
        np.testing.assert_allclose(acc.last_part["psd"], P.transpose(1, 0, 2), rtol=1e-12, atol=0)
        assert acc.last_part["psd"].shape == (y.shape[0], 5, N // 2 + 1)
        K = (n - N) // (N // 2) + 1  # 30 segments of 64 at a hop of 32 in 1000 samples
        assert acc.last_part["segments"] == K and acc.segments == K
    P_all = np.concatenate(psds, axis=1)
    np.testing.assert_allclose(acc.freqs, f, rtol=0, atol=0)
    np.testing.assert_allclose(acc.psd_sum, P_all.sum(axis=1), rtol=1e-12, atol=0)
    assert acc.count == 5
    expected_band = P_all[:, :, 2:6].sum(axis=-1).T * 1.0  # (n_r, n_ch), df = fs / N = 1 Hz
    np.testing.assert_allclose(np.array(acc.band_mean_square), expected_band, rtol=1e-12, atol=0)
    np.testing.assert_allclose(acc.mean_psd, P_all.mean(axis=1), rtol=1e-12, atol=0)


def test_band_integral_of_a_psd_of_any_leading_shape():
    # "Sum of a PSD over the bins inside band times the bin width", over the last axis: for one
    # channel's PSD (n_f,), for (n_ch, n_f) and for a block's (n_r, n_ch, n_f). fs = 32, N = 64: bins
    # on a 0.5 Hz grid, the band (1, 3) Hz holds bins 2 .. 6 (both edges on a bin).
    P = np.random.default_rng(13).random((4, 5, 33))
    acc = WelchAccumulator(32.0, 64, (1.0, 3.0))
    np.testing.assert_allclose(acc.band_integral(P), P[..., 2:7].sum(axis=-1) * 0.5, rtol=1e-14)
    np.testing.assert_allclose(acc.band_integral(P[1]), P[1, :, 2:7].sum(axis=-1) * 0.5, rtol=1e-14)
    assert acc.band_integral(P[1, 2]) == pytest.approx(P[1, 2, 2:7].sum() * 0.5, rel=1e-14)


def test_a_record_of_exactly_one_segment_is_its_periodogram():
    # n = N: one segment (K = 1), the Hann-windowed periodogram; bins on a 0.5 Hz grid (fs = 32, N = 64)
    # so that df = 0.5 Hz enters the band integral over (1, 3) Hz: bins 2 .. 6.
    rng = np.random.default_rng(12)
    fs, N = 32.0, 64
    y = rng.standard_normal((2, 3, N))
    acc = WelchAccumulator(fs, N, (1.0, 3.0))
    _arrays_chunks(acc, y, y[:, 0], y[:, 1], [0, N])
    acc.end_block()
    f, P = _scipy_psd(np.concatenate([y.transpose(1, 0, 2), y[:, 0][None], y[:, 1][None]]), fs, N)
    assert acc.segments == 1
    np.testing.assert_allclose(acc.psd_sum, P.sum(axis=1), rtol=1e-12, atol=0)
    np.testing.assert_allclose(np.array(acc.band_mean_square), P[:, :, 2:7].sum(axis=-1).T * 0.5, rtol=1e-12)


def test_a_record_shorter_than_one_segment_is_refused():
    acc = WelchAccumulator(64.0, 64)
    y = np.zeros((2, 3, 63))
    _arrays_chunks(acc, y, y[:, 0], y[:, 0], [0, 63])
    with pytest.raises(InputError, match=_exact("record too short for one Welch segment of 64 samples")):
        acc.end_block()


def test_the_channel_count_is_checked_in_both_layouts():
    acc = WelchAccumulator(64.0, 64)  # five channels
    y = np.zeros((3, 2, 100))  # two outputs and two inputs: four channels, three realisations
    with pytest.raises(InputError, match=_exact("WelchAccumulator of 5 channels got 4")):
        acc.accept(Chunk(range(3), 0, y, y[:, 0], y[:, 0], None))
    rng = np.random.default_rng(0)
    Y, R, _ = _kernel_record(rng, 3, 2, 100, lanes=8, s=1, n_a=2)
    with pytest.raises(InputError, match=_exact("WelchAccumulator of 5 channels got 4")):
        _kernel_chunks(acc, Y, R, [0, 100], 1, 2, 3)


@pytest.mark.parametrize("decimation", [1, 2])
def test_kernel_layout_equals_scipy_welch_of_what_each_wheelset_saw(decimation):
    # The engine's chunks hold only a KernelView: outputs (n_k, n_y, lanes) with padding lanes, and the
    # track rows read with stride s, the front wheelset n_a rows ahead. The accumulator must read it
    # without forming the chunk's arrays (_KernelOnlyChunk) and give scipy's Welch PSD of each
    # realisation's outputs and inputs (decimated by upfirdn for q = 2, at fs / 2). The cuts include
    # chunks that complete no decimated sample and chunks that complete exactly one (1 or 2 samples).
    rng = np.random.default_rng(21)
    fs, N, n, n_r, n_y, lanes, s, n_a = 100.0, 32, 1200, 3, 2, 8, 2, 3
    Y, R, x = _kernel_record(rng, n_r, n_y, n, lanes, s, n_a)
    cuts = [0, 1, 3, 100, 101, 102, 104, 105, 500, 501, 503, 1200]
    acc = WelchAccumulator(fs, N, channels=("o1", "o2", "eta_front", "eta_rear"), units=("m", "m", "m", "m"),
                           decimation=decimation)
    for _ in range(2):  # a second block: the same record again, from a fresh filter history
        _kernel_chunks(acc, Y, R, cuts, s, n_a, n_r)
        acc.end_block()
        xd = x if decimation == 1 else _decimated(x, decimation)
        f, P = _scipy_psd(xd, fs / decimation, N)
        np.testing.assert_allclose(acc.freqs, f, rtol=1e-15, atol=0)
        np.testing.assert_allclose(acc.last_part["psd"], P.transpose(1, 0, 2), rtol=1e-10, atol=0)
        assert acc.segments == (xd.shape[-1] - N) // (N // 2) + 1
    assert acc.count == 2 * n_r


def test_a_kernel_view_without_outputs_falls_back_to_the_chunk_arrays():
    # KernelView.y None ("the outputs or None"): the chunk's explicit arrays are the data.
    rng = np.random.default_rng(22)
    fs, N, n = 64.0, 64, 400
    y = rng.standard_normal((2, 3, n))
    acc = WelchAccumulator(fs, N)
    rows = np.zeros((n + 1, 2))
    for a, b in ((0, 150), (150, n)):
        view = KernelView(y=None, rows=rows[a:b + 1], s=1, n_a=0, n_r=2)
        acc.accept(Chunk(range(2), a, y[:, :, a:b], y[:, 0, a:b], y[:, 1, a:b], None, kernel=view))
    acc.end_block()
    _, P = _scipy_psd(np.concatenate([y.transpose(1, 0, 2), y[:, 0][None], y[:, 1][None]]), fs, N)
    np.testing.assert_allclose(acc.psd_sum, P.sum(axis=1), rtol=1e-12, atol=0)


def test_a_chunk_without_a_kernel_attribute_is_read_from_its_arrays():
    # accept reads ``getattr(chunk, "kernel", None)``: a chunk object without that attribute is fine.
    rng = np.random.default_rng(23)
    fs, N, n = 64.0, 64, 300
    y = rng.standard_normal((2, 3, n))
    acc = WelchAccumulator(fs, N)
    acc.accept(types.SimpleNamespace(outputs=y, eta_front=y[:, 0], eta_rear=y[:, 1]))
    acc.end_block()
    _, P = _scipy_psd(np.concatenate([y.transpose(1, 0, 2), y[:, 0][None], y[:, 1][None]]), fs, N)
    np.testing.assert_allclose(acc.psd_sum, P.sum(axis=1), rtol=1e-12, atol=0)


def test_decimated_arrays_equal_scipy_welch_of_the_upfirdn_record_in_two_blocks():
    # q = 2 (one FIR stage) on explicit arrays: per block, scipy's Welch PSD of the upfirdn-decimated
    # record at fs / 2; cuts that complete no output and exactly one; the second block starts a new
    # filter history (its first outputs are dropped again, so both blocks have the same segments).
    rng = np.random.default_rng(24)
    fs, N, n, q = 100.0, 32, 900, 2
    acc = WelchAccumulator(fs, N, channels=("o", "eta_front", "eta_rear"), units=("m", "m", "m"), decimation=q)
    cuts = [0, 1, 3, 100, 101, 102, 104, 105, 400, 900]
    sums = []
    for block in range(2):
        y = rng.standard_normal((2, 1, n))
        front, rear = rng.standard_normal((2, 2, n))
        _arrays_chunks(acc, y, front, rear, cuts)
        acc.end_block()
        xd = _decimated(np.concatenate([y.transpose(1, 0, 2), front[None], rear[None]]), q)
        _, P = _scipy_psd(xd, fs / q, N)
        np.testing.assert_allclose(acc.last_part["psd"], P.transpose(1, 0, 2), rtol=1e-10, atol=0)
        assert acc.segments == (xd.shape[-1] - N) // (N // 2) + 1
        sums.append(P.sum(axis=1))
    np.testing.assert_allclose(acc.psd_sum, sums[0] + sums[1], rtol=1e-10, atol=0)


# --------------------------------------------------------------------------- merge, checkpoint, restore


def test_merge_adds_parts_in_realisation_order_and_keeps_segments():
    rng = np.random.default_rng(31)
    fs, N = 64.0, 64
    parts = [{"psd": rng.random((3, 5, 33)), "segments": 7}, {"psd": rng.random((2, 5, 33))}]
    acc = WelchAccumulator(fs, N, (0.0, 10.0))
    for part in parts:
        acc.merge(part)
    assert acc.count == 5 and acc.segments == 7  # a part without "segments" keeps the last one
    rows = np.concatenate([p["psd"] for p in parts])
    expected = np.zeros((5, 33))
    for r in rows:  # realisation order, one at a time: the same additions, the same bits
        expected += r
    np.testing.assert_array_equal(acc.psd_sum, expected)
    # band (0, 10) Hz on the 1 Hz grid: bins 0 .. 10 times df = 1 Hz
    np.testing.assert_allclose(np.array(acc.band_mean_square), rows[:, :, :11].sum(axis=-1), rtol=1e-14)
    plain = WelchAccumulator(fs, N)  # no band: no band integrals
    plain.merge(parts[0])
    assert plain.band_mean_square == [] and plain.count == 3


def _three_blocks():
    rng = np.random.default_rng(41)
    n = 500
    return [(rng.standard_normal((r, 3, n)), rng.standard_normal((r, n)), rng.standard_normal((r, n)))
            for r in (2, 3, 2)]


def test_checkpoint_states_the_sums_and_their_settings():
    fs, N = 64.0, 64
    data = _three_blocks()
    acc = WelchAccumulator(fs, N, (2.0, 5.0))
    for y, front, rear in data[:2]:
        _arrays_chunks(acc, y, front, rear, [0, 250, 500])
        acc.end_block()
    state = acc.checkpoint()
    P = np.concatenate([_scipy_psd(np.concatenate([y.transpose(1, 0, 2), fr[None], re_[None]]), fs, N)[1]
                        for y, fr, re_ in data[:2]], axis=1)  # (5, 5 realisations, 33)
    K = (500 - 64) // 32 + 1  # 14 segments per realisation
    assert set(state) == {"psd_sum", "count", "segments", "band_mean_square", "frequency", "nperseg", "channels",
                          "psd_units", "psd", "nu", "decimation"}
    np.testing.assert_allclose(state["psd_sum"], P.sum(axis=1), rtol=1e-12, atol=0)
    assert state["psd_sum"] is not acc.psd_sum  # a copy: later blocks do not change a stored state
    assert state["count"] == 5 and state["segments"] == K and state["nperseg"] == N and state["decimation"] == 1
    np.testing.assert_allclose(state["band_mean_square"], P[:, :, 2:6].sum(axis=-1).T, rtol=1e-12)
    assert state["band_mean_square"].dtype == float and state["band_mean_square"].shape == (5, 5)
    np.testing.assert_array_equal(state["frequency"], np.arange(33) * 1.0)
    assert tuple(state["channels"]) == DEFAULT_CHANNELS
    assert tuple(state["psd_units"]) == ("(m/s^2)^2/Hz",) * 3 + ("m^2/Hz", "m^2/Hz")
    np.testing.assert_allclose(state["psd"], P.mean(axis=1), rtol=1e-12, atol=0)
    assert state["nu"] == pytest.approx(36 * K**2 / (19 * K - 1) * 5, rel=1e-14)  # Welch 1967, 5 realisations
    empty = WelchAccumulator(fs, N, channels=("a", "eta_front", "eta_rear"), units=("1", "m", "m"),
                             decimation=2).checkpoint()
    assert empty["band_mean_square"].shape == (0, 3) and empty["count"] == 0 and empty["nu"] == 0.0
    assert empty["decimation"] == 2 and empty["segments"] == 0
    np.testing.assert_array_equal(empty["psd"], np.zeros((3, 33)))


@pytest.mark.parametrize("band", [(2.0, 5.0), None])
def test_a_restored_run_gives_the_same_bits_as_an_uninterrupted_one(band):
    fs, N = 64.0, 64
    data = _three_blocks()
    whole = WelchAccumulator(fs, N, band)
    for y, front, rear in data:
        _arrays_chunks(whole, y, front, rear, [0, 100, 500])
        whole.end_block()
    first = WelchAccumulator(fs, N, band)
    for y, front, rear in data[:2]:
        _arrays_chunks(first, y, front, rear, [0, 100, 500])
        first.end_block()
    state = first.checkpoint()
    if band is None:
        del state["band_mean_square"]  # a state without band integrals (read_welch gives None then)
    resumed = WelchAccumulator(fs, N, band)
    resumed.restore(state)
    assert resumed.count == 5 and resumed.segments == first.segments
    y, front, rear = data[2]
    _arrays_chunks(resumed, y, front, rear, [0, 100, 500])
    resumed.end_block()
    np.testing.assert_array_equal(resumed.psd_sum, whole.psd_sum)
    assert resumed.count == whole.count == 7 and resumed.segments == whole.segments
    assert len(resumed.band_mean_square) == len(whole.band_mean_square) == (7 if band else 0)
    for a, b in zip(resumed.band_mean_square, whole.band_mean_square):
        np.testing.assert_array_equal(a, b)
        assert isinstance(a, np.ndarray)


def test_restore_keeps_only_the_band_integrals_of_the_counted_realisations():
    # A run file's band_mean_square dataset may hold rows beyond the count (read_welch cuts it; restore
    # cuts again): restore keeps the first ``count`` rows.
    acc = WelchAccumulator(64.0, 64, (2.0, 5.0))
    state = WelchAccumulator(64.0, 64, (2.0, 5.0)).checkpoint()
    state.update(count=2, segments=3, band_mean_square=np.arange(20.0).reshape(4, 5))
    acc.restore(state)
    assert acc.count == 2 and acc.segments == 3
    np.testing.assert_array_equal(np.array(acc.band_mean_square), np.arange(10.0).reshape(2, 5))


def test_restore_of_a_decimated_state_and_of_one_without_the_decimation_key():
    # A state of the same decimation is taken; a state without "decimation" (files before it) means 1.
    state = WelchAccumulator(400.0, 32, decimation=4).checkpoint()
    WelchAccumulator(400.0, 32, decimation=4).restore(state)
    del state["decimation"]
    with pytest.raises(InputError, match=_exact(
            "cannot resume the checkpoint: its Welch estimate was made at 1/1 of the sample rate, this run's "
            "at 1/4")):
        WelchAccumulator(400.0, 32, decimation=4).restore(state)
    plain = WelchAccumulator(100.0, 32).checkpoint()
    del plain["decimation"]
    WelchAccumulator(100.0, 32).restore(plain)


def test_restore_refuses_a_state_of_another_setting():
    base = WelchAccumulator(100.0, 64, decimation=2).checkpoint()
    with pytest.raises(InputError, match=_exact(
            "cannot resume run.h5.partial: its Welch estimate was made at 1/2 of the sample rate, this run's "
            "at 1/1")):
        WelchAccumulator(100.0, 64).restore(base, "run.h5.partial")
    other_length = WelchAccumulator(100.0, 128).checkpoint()
    message = ("cannot resume the checkpoint: its Welch frequencies differ from this run's "
               "(another segment length)")
    with pytest.raises(InputError, match=_exact(message)):
        WelchAccumulator(100.0, 64).restore(other_length)
    # The same bin count at another sample rate, by 1e-9 relative: bins up to 0.5 Hz move by 5e-10 Hz,
    # far below any absolute tolerance, yet it is another run. (Equal frequencies are equal bits here:
    # both come from rfftfreq of the same numbers.)
    other_rate = WelchAccumulator(1.0 * (1 + 1e-9), 64).checkpoint()
    with pytest.raises(InputError, match=_exact(message)):
        WelchAccumulator(1.0, 64).restore(other_rate)
    other_outputs = WelchAccumulator(100.0, 64, channels=("a", "eta_front", "eta_rear"),
                                     units=("1", "m", "m")).checkpoint()
    with pytest.raises(InputError, match=_exact(
            "cannot resume the checkpoint: its Welch sums have shape (3, 33), this run's (5, 33) (other outputs?)")):
        WelchAccumulator(100.0, 64).restore(other_outputs)


# --------------------------------------------------------------------------- found


# An odd segment length (found here: it stepped by N // 2, scipy by N - N // 2) is now refused:
# tests/test_mutation_kills.py::test_odd_or_non_integer_segment_lengths_are_refused.
