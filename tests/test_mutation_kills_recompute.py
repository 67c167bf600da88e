"""Tests written to kill mutants of ``simulator.analysis.recompute`` (issue 17, item 5; docs/testing.md,
"Mutation testing"): a run file's statistics re-estimated from its stored histories, and compared with
the stored ones (``bogie validate RUN.h5``).

Every expected value comes from outside the module: the mean square of each realisation's record
written out with numpy, ``scipy.signal.welch`` with every setting spelled out (Hann, hop nperseg / 2, no
detrending, density) on each realisation's whole record, ``scipy.signal.upfirdn`` with the decimating
FIR's taps for a decimated estimate, the band integral as its docstring defines it (the bins inside the
band times the bin width), the number of 50 %-overlapping segments in closed form, the statistics that
an earlier version of the package wrote into ``tests/data/run_v1.h5``, and the rules and messages the
docstrings and the module state (``REL_TOLERANCE``: "more than the storage precision allows").

The recomputation reads the file in blocks of ``BLOCK_ROWS`` realisations and chunks of ``CHUNK_STEPS``
steps so that memory stays flat; its result must not depend on them. The stand-in run file below is read
with small blocks and chunks (several blocks, several chunks, a short last one of each) as well as with
the module's own sizes.

Tolerances: 1e-12 relative where only the order of the sums differs from numpy's and scipy's (the
streamed sums add the same terms chunk by chunk and segment by segment); 1e-10 where the decimated record
also comes from another implementation of the same FIR (upfirdn agrees with the streaming decimator to
1e-13 absolute on unit-variance samples, tests/test_spectra.py).
"""

from __future__ import annotations

import pathlib
import re
import types
import warnings

import h5py
import numpy as np
import pytest
import scipy.signal

from simulator.analysis import recompute
from simulator.analysis.recompute import REL_TOLERANCE, compare_statistics, has_histories, statistics_from_histories
from simulator.errors import InputError
from simulator.signals.decimation import Decimator, StreamingFIRDecimator

ROOT = pathlib.Path(__file__).resolve().parents[1]
V1_FILE = ROOT / "tests" / "data" / "run_v1.h5"
KEYS = {"mean_square", "history_mean_square", "history_channels", "welch_frequency", "welch_psd",
        "welch_band_mean_square", "welch_nperseg", "welch_segments", "welch_decimation"}


def _exact(message):
    """A pytest ``match`` pattern for exactly this message."""
    return "^" + re.escape(message) + "$"


class _Run:
    """A stand-in for :class:`simulator.io.runs.Run` with the attributes the module reads: ``path``,
    ``n_realisations``, ``n_time``, ``channels`` (name -> (dataset path, unit)), ``resolve_channel`` and
    ``read(name, realisations, time)``. Histories are (n_r, n_t) arrays; ``aliases`` maps a name to the
    stored one (as version 1 files do for the accelerations); a name in ``refuse`` makes
    ``resolve_channel`` raise InputError."""

    def __init__(self, histories, aliases=None, refuse=(), path="stand-in.h5"):
        self.histories, self.aliases, self.refuse, self.path = dict(histories), dict(aliases or {}), refuse, path
        self.channels = {n: (f"output/{n}", "") for n in self.histories}
        self.n_realisations, self.n_time = next(iter(self.histories.values())).shape

    def resolve_channel(self, name):
        if name in self.refuse:
            raise InputError(f"no channel {name!r}")
        return self.aliases.get(name, name)

    def read(self, name, realisations=slice(None), time=slice(None)):
        return self.histories[self.resolve_channel(name)][realisations, time]


def _plan(output_names, units, *, n_record, dt=0.01, nperseg=32, decimation=1, band=(6.25, 31.25),
          band_limited=True):
    """A stand-in plan with RunPlan's attributes the module (and WelchAccumulator.for_plan) reads."""
    return types.SimpleNamespace(
        output_names=tuple(output_names), outputs=tuple(types.SimpleNamespace(name=n, unit=u)
                                                        for n, u in zip(output_names, units)),
        n_record=n_record, dt=dt, welch_nperseg=nperseg, welch_decimation=decimation, effective_band_hz=band,
        track=types.SimpleNamespace(band_limited=band_limited))


OUTPUTS, UNITS = ("wheelset_yaw_rear", "guiding_force_front"), ("rad", "N")


def _histories(rng, n_r, n_t, dtype=float):
    """Records of two outputs and both inputs, each on its own scale (1e-3 rad, 1e4 N, 1e-3 m), and
    coloured (a moving sum) so that the PSDs are not flat."""
    out = {}
    for name, scale, taps in [(OUTPUTS[0], 1e-3, 3), (OUTPUTS[1], 1e4, 1), ("eta_front", 1e-3, 5),
                              ("eta_rear", 2e-3, 2)]:
        x = rng.standard_normal((n_r, n_t + taps - 1))
        out[name] = (scale * scipy.signal.lfilter(np.ones(taps), 1.0, x, axis=-1)[:, taps - 1:]).astype(dtype)
    return out


def _scipy_psd(x, fs, nperseg):
    """One-sided Welch PSD per Hz of each row, every setting written out."""
    return scipy.signal.welch(x, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend=False,
                              scaling="density", return_onesided=True, axis=-1)


def _decimated(x, q):
    """The streaming decimator's output for each whole record, from scipy.signal.upfirdn with the same
    single-stage taps; the first ``first`` outputs, whose history reaches before the record, are not
    produced (decimation.StreamingFIRDecimator.first)."""
    taps = Decimator(q).taps
    n = x.shape[-1]
    return scipy.signal.upfirdn(taps, x, down=q, axis=-1)[..., StreamingFIRDecimator(q).first:(n - 1) // q + 1]


def _expected(hist, names, dt, nperseg, q, band):
    """(mean squares (n_r, n_y), freqs, per-realisation PSDs (n_r, n_ch, n_f), band integrals (n_r, n_ch),
    segments) of every realisation's whole record, outside the module."""
    chans = list(names) + ["eta_front", "eta_rear"]
    x = np.stack([np.asarray(hist[c], dtype=float) for c in chans], axis=1)  # (n_r, n_ch, n_t)
    ms = np.mean(x[:, :len(names)] ** 2, axis=-1)
    fs = 1.0 / (dt * q)
    xd = _decimated(x, q) if q > 1 else x
    f, P = _scipy_psd(xd, fs, nperseg)
    inside = (f >= band[0]) & (f <= band[1])
    band_ms = P[..., inside].sum(axis=-1) * (fs / nperseg)
    segments = (xd.shape[-1] - nperseg) // (nperseg // 2) + 1
    return ms, f, P, band_ms, segments


# --------------------------------------------------------------------------- has_histories


def test_has_histories_needs_every_output_and_both_inputs():
    # Docstring: whether the file stores every output's and both inputs' histories.
    hist = _histories(np.random.default_rng(1), 2, 40)
    plan = _plan(OUTPUTS, UNITS, n_record=40)
    assert has_histories(_Run(hist), plan) is True
    for missing in [*OUTPUTS, "eta_front", "eta_rear"]:
        assert has_histories(_Run({k: v for k, v in hist.items() if k != missing}), plan) is False, missing
    # A name the file resolves to its own (the short names of version 1) counts as stored.
    renamed = {("yaw_r" if k == OUTPUTS[0] else k): v for k, v in hist.items()}
    assert has_histories(_Run(renamed, aliases={OUTPUTS[0]: "yaw_r"}), plan) is True
    assert has_histories(_Run(renamed), plan) is False
    # A name the file cannot resolve: not stored (False), not an error.
    for refused in [OUTPUTS[1], "eta_rear"]:
        assert has_histories(_Run(hist, refuse=(refused,)), plan) is False


# --------------------------------------------------------------------------- statistics_from_histories


@pytest.mark.parametrize("block_rows, chunk_steps", [(None, None), (3, 45)])
@pytest.mark.parametrize("band_limited", [True, False])
def test_statistics_are_the_mean_squares_and_scipys_welch_of_every_record(monkeypatch, block_rows, chunk_steps,
                                                                          band_limited):
    # 7 realisations of 200 steps (float32, as a run file may store them): with blocks of 3 rows and
    # chunks of 45 steps, three blocks (3, 3, 1) and five chunks (45 x 4, 20). Expected: the band
    # statistic of each realisation is its record's mean square for a band-limited track and the band
    # integral of its Welch PSD otherwise (filter and measured tracks); the Welch PSD is the mean over
    # realisations of scipy's, at the plan's segment length and rate.
    if block_rows is not None:
        monkeypatch.setattr(recompute, "BLOCK_ROWS", block_rows)
        monkeypatch.setattr(recompute, "CHUNK_STEPS", chunk_steps)
    n_r, n_t, dt, N, band = 7, 200, 0.01, 32, (6.25, 31.25)
    hist = _histories(np.random.default_rng(2), n_r, n_t, dtype=np.float32)
    plan = _plan(OUTPUTS, UNITS, n_record=n_t, dt=dt, nperseg=N, band=band, band_limited=band_limited)
    got = statistics_from_histories(_Run(hist), plan)
    ms, f, P, band_ms, segments = _expected(hist, OUTPUTS, dt, N, 1, band)
    assert set(got) == KEYS
    # every stored history's whole-record mean square (format 4), from the float32 values as stored
    assert got["history_channels"] == [f"output/{n}" for n in hist]
    np.testing.assert_allclose(got["history_mean_square"],
                               np.stack([np.mean(h.astype(float) ** 2, axis=1) for h in hist.values()], axis=1),
                               rtol=1e-12)
    assert segments == 11  # (200 - 32) // 16 + 1
    np.testing.assert_allclose(got["welch_frequency"], np.arange(N // 2 + 1) / (N * dt), rtol=1e-15)
    np.testing.assert_allclose(got["welch_frequency"], f, rtol=1e-15)
    np.testing.assert_allclose(got["welch_psd"], P.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(got["welch_band_mean_square"], band_ms, rtol=1e-12)
    assert got["welch_band_mean_square"].dtype == np.float64
    np.testing.assert_allclose(got["mean_square"], ms if band_limited else band_ms[:, :2], rtol=1e-12)
    assert got["mean_square"].shape == (n_r, 2)
    assert (got["welch_nperseg"], got["welch_segments"], got["welch_decimation"]) == (N, segments, 1)
    # Neither the band-limited nor the band-integral statistic is the other here (different on purpose).
    assert np.all(np.abs(band_ms[:, :2] / ms - 1) > 1e-3)


@pytest.mark.parametrize("stored", [None, {}, {"mean_square": np.zeros((4, 2))}])
def test_without_stored_settings_the_plans_are_used(stored):
    # No stored welch_nperseg (a file without statistics, or without those settings): the plan's
    # segment length (16) and decimation (2).
    n_r, n_t, dt, band = 4, 300, 0.01, (3.125, 15.625)
    hist = _histories(np.random.default_rng(3), n_r, n_t)
    plan = _plan(OUTPUTS, UNITS, n_record=n_t, dt=dt, nperseg=16, decimation=2, band=band)
    got = statistics_from_histories(_Run(hist), plan) if stored is None else \
        statistics_from_histories(_Run(hist), plan, stored)
    ms, f, P, band_ms, segments = _expected(hist, OUTPUTS, dt, 16, 2, band)
    assert (got["welch_nperseg"], got["welch_decimation"], got["welch_segments"]) == (16, 2, segments)
    np.testing.assert_allclose(got["welch_frequency"], f, rtol=1e-15)
    np.testing.assert_allclose(got["welch_psd"], P.mean(axis=0), rtol=1e-10)
    np.testing.assert_allclose(got["welch_band_mean_square"], band_ms, rtol=1e-10)
    np.testing.assert_allclose(got["mean_square"], ms, rtol=1e-12)


@pytest.mark.parametrize("block_rows", [None, 2])
def test_the_stored_segment_length_and_decimation_are_the_files_own(monkeypatch, block_rows):
    # Docstring: the Welch segment length and decimation are the file's own where it states them (files
    # of earlier versions used other settings). The plan says 32 samples, no decimation; the file says 16
    # at q = 2. Non-default outputs (two, in rad and N) must be kept with their units: the estimate is
    # of these channels, not of the accumulator's default five. Two blocks of 2 rows: a fresh filter
    # history per block, which the whole-record upfirdn of each realisation equals.
    if block_rows is not None:
        monkeypatch.setattr(recompute, "BLOCK_ROWS", block_rows)
    n_r, n_t, dt, band = 4, 300, 0.01, (3.125, 15.625)
    hist = _histories(np.random.default_rng(4), n_r, n_t)
    plan = _plan(OUTPUTS, UNITS, n_record=n_t, dt=dt, nperseg=32, decimation=1, band=band, band_limited=False)
    got = statistics_from_histories(_Run(hist), plan, {"welch_nperseg": np.int64(16), "welch_decimation": 2})
    ms, f, P, band_ms, segments = _expected(hist, OUTPUTS, dt, 16, 2, band)
    assert (got["welch_nperseg"], got["welch_decimation"], got["welch_segments"]) == (16, 2, segments)
    np.testing.assert_allclose(got["welch_frequency"], np.arange(9) / (16 * 2 * dt), rtol=1e-15)
    np.testing.assert_allclose(got["welch_psd"], P.mean(axis=0), rtol=1e-10)
    np.testing.assert_allclose(got["welch_band_mean_square"], band_ms, rtol=1e-10)
    np.testing.assert_allclose(got["mean_square"], band_ms[:, :2], rtol=1e-10)


@pytest.fixture(scope="module")
def v1():
    """tests/data/run_v1.h5 (written by format version 1: Welch of 256 samples, no decimation, where
    its own scenario now plans 16 samples at q = 12), its plan and its stored statistics."""
    from simulator.engine.plan import plan_from_scenario
    from simulator.io.runs import open_run
    from simulator.scenario import parse_scenario

    with open_run(V1_FILE, require_statistics=False) as r:
        plan = plan_from_scenario(parse_scenario(r.scenario_text, "run_v1 (scenario)", opens_files=False))
        got = statistics_from_histories(r, plan, r.statistics)
        yield types.SimpleNamespace(run=r, plan=plan, stored=r.statistics, got=got)


def test_a_version_1_file_is_recomputed_with_its_own_settings(v1):
    # A stored welch_nperseg without welch_decimation (version 1 had none): decimation 1, the stored
    # segment length, and so the stored bins; the plan's own (16 at q = 12) would give other ones. The
    # statistics the old version wrote must come out again from its histories (float64: 1e-9).
    assert (v1.plan.welch_nperseg, v1.plan.welch_decimation) != (256, 1)
    assert has_histories(v1.run, v1.plan) is True
    got, st = v1.got, v1.stored
    assert (got["welch_nperseg"], got["welch_decimation"], got["welch_segments"]) == (256, 1, 2)
    np.testing.assert_array_equal(got["welch_frequency"], st["welch_frequency"])
    for key in ("mean_square", "welch_psd", "welch_band_mean_square"):
        np.testing.assert_allclose(got[key], st[key], rtol=1e-9, atol=0, err_msg=key)
    # and scipy on the histories read here with h5py (the version 1 dataset paths)
    with h5py.File(V1_FILE, "r") as h:
        hist = {f"frame_acceleration_{c}": h[f"acceleration/{c}"][()] for c in ("centre", "front", "rear")}
        hist.update({c: h[f"input/{c}"][()] for c in ("eta_front", "eta_rear")})
    ms, f, P, band_ms, segments = _expected(hist, v1.plan.output_names, v1.plan.dt, 256, 1, v1.plan.effective_band_hz)
    np.testing.assert_allclose(got["mean_square"], ms, rtol=1e-12)  # a spectral (band-limited) track
    # PSD bins against their channel's largest: outside the band the spectral track has next to no power
    # and those bins are rounding (the sums' order moves them by 1e-8 of themselves, 1e-20 of the peak).
    want = P.mean(axis=0)
    assert np.max(np.abs(got["welch_psd"] - want) / want.max(axis=-1, keepdims=True)) < 1e-12
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no deprecated call on the way (np.finfo(None) will raise one day)
        assert compare_statistics(st, got, "float64") == []


def test_a_record_of_another_length_than_planned_is_refused():
    hist = _histories(np.random.default_rng(5), 2, 100)
    with pytest.raises(InputError, match=_exact("stand-in.h5: 100 stored steps, but its scenario plans 101")):
        statistics_from_histories(_Run(hist), _plan(OUTPUTS, UNITS, n_record=101))


# --------------------------------------------------------------------------- compare_statistics


def _stats(rng, n_r=3, n_ch=4, n_f=9):
    """A recomputation's statistics: mean squares on two scales, PSDs whose channels differ by 10
    orders of magnitude (accelerations and displacements) and whose bins span 6 orders within a
    channel, band integrals, and the three settings."""
    ms = rng.uniform(0.5, 2.0, (n_r, n_ch - 2)) * np.array([1.0, 1e-6])
    psd = rng.uniform(0.5, 2.0, (n_ch, n_f)) * np.logspace(0, -6, n_f) * np.array([1.0, 1.0, 1e-10, 1e-10])[:, None]
    return {"mean_square": ms, "welch_psd": psd, "welch_band_mean_square": rng.uniform(0.5, 2.0, (n_r, n_ch)),
            "welch_frequency": np.arange(n_f, dtype=float), "welch_nperseg": 16, "welch_segments": 3,
            "welch_decimation": 2}


def _copy(d):
    return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in d.items()}


@pytest.mark.parametrize("dtype", ["float32", "float64", "float16"])
def test_statistics_equal_to_their_recomputation_agree(dtype):
    rec = _stats(np.random.default_rng(6))
    stored = _copy(rec)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no deprecated call on the way (np.finfo(None) will raise one day)
        assert compare_statistics(stored, rec, dtype) == []
    # A channel with no power at all, stored as such: agrees (0 / 0 is not a disagreement).
    rec["welch_psd"][3] = stored["welch_psd"][3] = 0.0
    rec["mean_square"][:, 1] = stored["mean_square"][:, 1] = 0.0
    assert compare_statistics(stored, rec, dtype) == []
    # Integer settings stored as numpy scalars or floats, and no realisation at all.
    stored.update(welch_nperseg=np.int64(16), welch_segments=3.0)
    assert compare_statistics(stored, rec, dtype) == []
    empty = {"mean_square": np.zeros((0, 2)), "welch_psd": rec["welch_psd"], "welch_band_mean_square": np.zeros((0, 4))}
    assert compare_statistics(_copy(empty), empty, dtype) == []


@pytest.mark.parametrize("dtype, rel", [("float64", 1e-9), ("float32", 1e-6), ("float16", 1e-6), ("", 1e-6)])
def test_the_allowed_difference_is_the_storage_precisions_and_inclusive(dtype, rel):
    # REL_TOLERANCE: 1e-9 for float64 histories, 1e-6 for float32; any other dtype is held to float32's.
    # A difference of exactly the allowance passes ("more than ... allows" fails): 1 in 1 / rel is exactly
    # rel in floating point (1 / 1e6 and 1 / 1e9 round to the literals).
    assert REL_TOLERANCE == {"float32": 1e-6, "float64": 1e-9}
    rec = _stats(np.random.default_rng(7))
    big = 1.0 / rel
    rec["mean_square"][1, 0] = big
    rec["welch_band_mean_square"][2, 3] = big
    rec["welch_psd"][1, :] *= big / rec["welch_psd"][1].max()  # the channel's largest bin is big
    k = int(np.argmax(rec["welch_psd"][1]))
    rec["welch_psd"][1, k] = big
    for delta, problems in [(1.0, 0), (2.0, 1)]:
        for key, idx in [("mean_square", (1, 0)), ("welch_band_mean_square", (2, 3)), ("welch_psd", (1, k))]:
            stored = _copy(rec)
            stored[key][idx] += delta
            got = compare_statistics(stored, rec, dtype)
            assert len(got) == problems, (key, delta, got)
            if problems:
                name = "statistics/" + key.replace("welch_", "welch/")
                assert got == [f"{name} differs from its recomputation from the histories by {2 * rel:.3g} "
                               f"relative (allowed {rel:g})"]


def test_mean_squares_are_compared_value_by_value_and_psd_bins_against_their_channels_largest():
    # The module's comment: mean squares value by value; a PSD bin against the largest bin of its
    # channel (the histories' rounding is white and dominates the bins with next to no power).
    rec = _stats(np.random.default_rng(8))
    # mean square: the small channel (1e-6 of the other) off by 1e-4 of itself (1e-10 of its row's
    # largest value): a disagreement at float64's 1e-9.
    stored = _copy(rec)
    stored["mean_square"][0, 1] *= 1 + 1e-4
    assert [p.split(" differs")[0] for p in compare_statistics(stored, rec, "float64")] == ["statistics/mean_square"]
    # PSD: the smallest bin of channel 0 (1e-6 of its largest) off by 1e-5 of itself, 1e-11 of the
    # channel's largest: agrees. A bin of channel 3 (1e-10 of channels 0 and 1) off by 1e-7 of its own
    # channel's largest: disagrees, although it is only 1e-17 of the largest bin of all (and of that bin
    # in channels 0 and 1).
    stored = _copy(rec)
    stored["welch_psd"][0, -1] *= 1 + 1e-5
    assert compare_statistics(stored, rec, "float64") == []
    stored["welch_psd"][3, 0] += 1e-7 * rec["welch_psd"][3].max()
    assert [p.split(" differs")[0] for p in compare_statistics(stored, rec, "float64")] == ["statistics/welch/psd"]
    # The band integrals: value by value like the mean squares.
    stored = _copy(rec)
    stored["welch_band_mean_square"][2, 1] *= 1 + 2e-9
    assert [p.split(" differs")[0] for p in compare_statistics(stored, rec, "float64")] == \
        ["statistics/welch/band_mean_square"]


def test_missing_and_misshapen_statistics_are_named_and_the_rest_still_checked():
    rec = _stats(np.random.default_rng(9))
    stored = _copy(rec)
    for key in ("mean_square", "welch_psd", "welch_band_mean_square"):
        del stored[key]
    assert compare_statistics(stored, rec, "float64") == ["statistics/mean_square is missing",
                                                          "statistics/welch/psd is missing",
                                                          "statistics/welch/band_mean_square is missing"]
    # One missing, one of another shape, one that differs: each on its own line, in that order.
    stored = _copy(rec)
    del stored["mean_square"]
    stored["welch_psd"] = stored["welch_psd"][:, :-1]
    stored["welch_band_mean_square"] = stored["welch_band_mean_square"] * 1.5
    got = compare_statistics(stored, rec, "float64")
    assert got[:2] == ["statistics/mean_square is missing",
                       "statistics/welch/psd has shape (4, 8), the histories give (4, 9)"]
    assert len(got) == 3 and got[2].startswith("statistics/welch/band_mean_square differs from its recomputation")
    stored = _copy(rec)
    stored["mean_square"] = stored["mean_square"][:2]
    stored["welch_psd"] *= 1.5
    got = compare_statistics(stored, rec, "float64")
    assert got[0] == "statistics/mean_square has shape (2, 2), the histories give (3, 2)"
    assert len(got) == 2
    assert got[1].startswith("statistics/welch/psd differs from its recomputation from the histories by 0.5 relative")


def test_welch_settings_that_differ_are_named():
    rec = _stats(np.random.default_rng(10))
    stored = _copy(rec)
    stored.update(welch_nperseg=32, welch_segments=np.int64(5), welch_decimation=1.0)
    assert compare_statistics(stored, rec, "float32") == [
        "statistics/welch nperseg = 32 but the histories give 16",
        "statistics/welch segments = 5 but the histories give 3",
        "statistics/welch decimation = 1.0 but the histories give 2"]
    # A setting the file does not state is not compared (files of earlier versions lack the decimation).
    for key in ("welch_nperseg", "welch_segments", "welch_decimation"):
        stored = _copy(rec)
        del stored[key]
        assert compare_statistics(stored, rec, "float32") == [], key


# --------------------------------------------------------------------------- frequency_response._quadrature
# Not recompute: three mutants of _quadrature's uniform grid that the new ladder branch (near V_c the
# ladder runs on until it meets the grid) let survive the tests of tests/test_mutation_kills.py (see the
# notes of its mutation run). Kept here until the lead moves it next to the other quadrature tests.


def test_output_rms_in_a_band_away_from_the_narrow_peaks_needs_the_uniform_grid():
    # Y32 at 1 m/s over 20-100 Hz: the modes with narrow ladders (0.05 Hz) are far below the band and
    # the one inside it (40.2 Hz) is broad, so between them the rule rests on its uniform grid of 201
    # breakpoints (the docstring: "a uniform grid plus a geometric ladder around every mode"). Expected:
    # the package's output PSD (checked against the reference model's solve in
    # test_mutation_kills.py::test_output_psd_is_the_reference_response_times_the_track_psd) integrated
    # by a much finer rule of its own, 20-point Gauss-Legendre on 2001 uniform breakpoints (4001 give
    # the same to 1.1e-15). Tolerance 1e-10: measured agreement 2.2e-15; the grid lost or cut to 50
    # points moves the r.m.s. by 1.7e-1, 1.6e-1 (np.linspace(hi, 201), np.linspace(lo, 201)) or 1.8e-4
    # (np.linspace(lo, hi)).
    from scipy.special import roots_legendre

    from simulator import Y32
    from simulator.model.frequency_response import output_psd, output_rms
    from simulator.track.psd import get_psd

    psd, V, band = get_psd("ore-alignment", "high", "paper"), 1.0, (20.0, 100.0)
    b = np.linspace(*band, 2001)
    x, w = roots_legendre(20)
    mid, half = (b[1:] + b[:-1]) / 2, np.diff(b) / 2
    nodes, weights = (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()
    expected = np.sqrt(weights @ output_psd(Y32, V, psd, nodes, outputs="all"))
    got = output_rms(Y32, V, psd, band_hz=band, outputs="all")
    assert got.band_hz == band
    np.testing.assert_allclose(got.rms, expected, rtol=1e-10)


def test_a_nan_on_one_side_only_is_a_disagreement():
    # Found by this file's mutation run: nanmax skipped NaN, so a statistic edited to NaN (or a NaN
    # recomputation) agreed. NaN rows in both (a growth run's stopped realisations) still agree.
    rec = _stats(np.random.default_rng(7))
    both = _copy(rec)
    both["mean_square"][1] = rec["mean_square"][1] = np.nan
    assert compare_statistics(both, rec, "float64") == []
    for key, where in (("mean_square", (0, 0)), ("welch_psd", (2, 5)), ("welch_band_mean_square", (2, 1))):
        for side in ("stored", "recomputed"):
            a, b = _copy(rec), _copy(rec)
            (a if side == "stored" else b)[key][where] = np.nan
            problems = compare_statistics(a, b, "float64")
            name = key.replace("welch_", "welch/")
            assert problems == [f"statistics/{name} is NaN where its recomputation from the histories is not, "
                                "or the reverse, at 1 entries"], (key, side)
