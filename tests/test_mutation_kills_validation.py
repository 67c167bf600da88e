"""Tests written to kill surviving mutants of simulator/analysis/validation.py (issue 17, item 5).

``reference_psd``, ``validate``, ``ValidationReport.as_dict`` and ``run_and_validate``; at the end,
``peak_frequency`` of simulator/model/frequency_response.py. Every expected value is built outside
the code under test:

- the response from the reference model (``tests/reference_model.py``: its own assembly, solved here
  for all frequencies at once, and the brief's output formulas), times the first-order hold of the
  exact scheme, ``|H_d|^2 = |H|^2 sinc(f dt)^4``;
- the track PSD written out from eq. (15) and the convention's factor;
- the track's band from its harmonics, the decimating FIR's aliases summed here and the Hann
  spectral window summed directly from its DTFT on the grid the docstring of ``window_smoothed``
  states (16 points per bin, +-24 bins);
- the r.m.s. statistics by hand and scipy's Student t.

Only the pieces that are not under test are taken from the package: the plan (time step, band,
harmonics), the FIR's power gain (``StreamingFIRDecimator``) and ``compare_psd`` (whose own tests are
in test_spectra.py and test_mutation_kills.py).
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest
from scipy.signal import get_window
from scipy.special import roots_legendre
from scipy.stats import t as student_t

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import reference_model as R  # noqa: E402

from simulator import Y32  # noqa: E402
from simulator.analysis.validation import (THREE_SIGMA_TAIL, ChannelCheck, ValidationReport,  # noqa: E402
                                           reference_psd, run_and_validate, validate)
from simulator.engine.plan import plan_run  # noqa: E402
from simulator.errors import InputError  # noqa: E402
from simulator.signals.decimation import StreamingFIRDecimator  # noqa: E402
from simulator.signals.spectra import PSDCheck, compare_psd  # noqa: E402
from simulator.track.psd import get_psd  # noqa: E402

V200 = 200 / 3.6
#: ORE B176 alignment, low level (get_psd's default; the paper, section 2.3):
#: A [rad m], Omega_c, Omega_r [rad/m].
ORE_LOW = (2.119e-7, 0.8246, 0.0206)
ACC = ["frame_acceleration_centre", "frame_acceleration_front", "frame_acceleration_rear"]


# --------------------------------------------------------------------------- independent pieces

def _track_per_hz(f, V):
    """One-sided track PSD per Hz, ``paper`` convention: 2 G(2 pi f), G(w) = S(w / V) / V, eq. (15)."""
    A, Oc, Or = ORE_LOW
    Om = 2 * np.pi * np.asarray(f, dtype=float) / V
    return 2.0 * A * Oc**2 / ((Om**2 + Or**2) * (Om**2 + Oc**2)) / V


def _reference_q(p, V, f):
    """The reference model's coordinates per unit eta_0 (n_f, 6), solved for all f at once."""
    f = np.atleast_1d(np.asarray(f, dtype=float))
    m = R.bogie(p)
    M, C, K, E = m.mass_matrix(), m.damping_matrix(V), m.stiffness_matrix(), m.input_matrix()
    w = 2 * np.pi * f
    Z = -w[:, None, None] ** 2 * M + 1j * w[:, None, None] * C + K
    U = np.exp(1j * w[:, None] * np.asarray(m.input_positions)[None, :] / V)
    return np.linalg.solve(Z, (U @ E.T)[..., None])[..., 0]


def _reference_h2(p, V, f):
    """|H|^2 (n_f, 3) of the frame accelerations: the reference model and the brief's formulas."""
    f = np.atleast_1d(np.asarray(f, dtype=float))
    h = R.output_formulas(p, V, f, _reference_q(p, V, f))
    return np.stack([np.abs(h[n]) ** 2 for n in ACC], axis=1)


def _true_psd(plan, u, f_lo, f_hi):
    """(n_u, 5): the exact scheme's output PSDs (first-order hold: |H|^2 sinc(u dt)^4), then the
    two inputs (the track itself), inside the track's band [f_lo, f_hi], 0 outside."""
    u = np.asarray(u, dtype=float)
    S = np.where((u >= f_lo) & (u <= f_hi), _track_per_hz(u, plan.speed), 0.0)
    h2 = _reference_h2(plan.params, plan.speed, u) * np.sinc(u * plan.dt)[:, None] ** 4
    return np.concatenate([S[:, None] * h2, S[:, None], S[:, None]], axis=1)


def _expected_welch(plan, freqs, nperseg, q, f_lo, f_hi, aliases=2):
    """E[Welch] (5, n_f) at bins freqs (multiples of fs_out / nperseg), q the decimation.

    Decimated: S(f) g(f) + sum over k = 1 .. aliases of the folds at k fs_out -+ f (up to fs / 2),
    g the FIR's power gain. Smoothed: sum_j S(|f - d_j|) K(d_j) step, d_j = j step, step =
    bin / 16, |j| <= 24 x 16, K(d) = |sum_n w_n exp(-2 pi i d n / fs_out)|^2 / (fs_out sum w^2),
    w scipy's periodic Hann window; half at f = 0.
    """
    fs = 1.0 / plan.dt
    fs_out = fs / q
    step = fs_out / nperseg / 16
    j = np.arange(-24 * 16, 24 * 16 + 1)
    w = get_window("hann", nperseg)
    W = np.exp(-2j * np.pi * np.outer(j * step, np.arange(nperseg)) / fs_out) @ w
    K = np.abs(W) ** 2 / (fs_out * np.sum(w**2)) * step
    m = np.rint(np.asarray(freqs) / step).astype(int)
    np.testing.assert_allclose(m * step, freqs, rtol=1e-12, atol=1e-12)
    idx = np.abs(m[:, None] - j[None, :])             # |f - d| in steps
    grid = np.arange(idx.max() + 1) * step
    fir = StreamingFIRDecimator(q)

    def term(u):
        inside = (u >= 0) & (u <= fs / 2)
        g = np.where(inside, fir.power_gain(np.where(inside, u, 0.0), fs), 0.0) if q > 1 else 1.0
        return _true_psd(plan, np.where(inside, u, 0.0), f_lo, f_hi) * np.asarray(g)[..., None]

    S = term(grid)
    if q > 1:
        for k in range(1, aliases + 1):
            S = S + term(k * fs_out - grid) + term(k * fs_out + grid)
    out = np.einsum("fjc,j->cf", S[idx], K)
    out[:, np.asarray(freqs) == 0] *= 0.5
    return out


def _band_of_harmonics(plan):
    """The track's band: harmonics k V / period, k_lo .. k_hi, each the centre of a bin V / period wide."""
    spec = plan.track.spectral
    k_lo, k_hi = spec.k_range
    return plan.speed * (k_lo - 0.5) / spec.period_m, plan.speed * (k_hi + 0.5) / spec.period_m


@pytest.fixture(scope="module")
def plan():
    return plan_run(Y32, V200, get_psd(convention="paper"), method="exact", duration=20.0, realisations=4,
                    seed=5)


@pytest.fixture(scope="module")
def bins(plan):
    q, nperseg = plan.welch_decimation, plan.welch_nperseg
    fs_out = 1.0 / (plan.dt * q)
    return np.arange(nperseg // 2 + 1) * fs_out / nperseg, nperseg, q


@pytest.fixture(scope="module")
def expected_ref(plan, bins):
    freqs, nperseg, q = bins
    return _expected_welch(plan, freqs, nperseg, q, *_band_of_harmonics(plan))


# --------------------------------------------------------------------------- reference_psd

def test_reference_psd_is_the_smoothed_decimated_response_times_the_track(plan, bins, expected_ref):
    # Every bin 0 .. fs_out / 2 of the plan's Welch grid (q = 26, 512 points, bins 0.122 Hz), with the
    # track's band edges at 0.068 and 20.006 Hz inside it. Tolerances: the inputs are the same sums
    # (rounding, 1e-10); the outputs add the first-order hold written as sinc^4, which leaves out the
    # hold's images (relative amplitude (f dt / k)^2 < 2e-4 at 20 Hz times the response there;
    # measured 7e-6 against the discrete response up to 60 Hz): 1e-4, absolute at 1e-10 of each row's
    # largest value (rows fall by 1e10 towards fs_out / 2 outside the band).
    freqs, nperseg, q = bins
    assert q == 26 and nperseg == 512
    got = reference_psd(plan, freqs, nperseg, None, q)
    assert got.shape == (5, freqs.size)
    for row, (g, e) in enumerate(zip(got, expected_ref)):
        rtol, atol = (1e-4, 1e-10) if row < 3 else (1e-10, 1e-14)
        np.testing.assert_allclose(g, e, rtol=rtol, atol=atol * e.max(), err_msg=str(row))


def test_reference_psd_computes_only_the_bins_of_its_band(plan, bins, expected_ref):
    # f_band selects the bins f_band[0] <= f <= f_band[1] (ends included: here two bin frequencies),
    # NaN elsewhere; a band without bins gives all NaN. The values as above.
    freqs, nperseg, q = bins
    lo, hi = freqs[5], freqs[100]
    got = reference_psd(plan, freqs, nperseg, (lo, hi), q)
    inside = np.zeros(freqs.size, bool)
    inside[5:101] = True
    assert np.isnan(got[:, ~inside]).all() and np.isfinite(got[:, inside]).all()
    np.testing.assert_allclose(got[:, inside], expected_ref[:, inside], rtol=1e-4)
    none = reference_psd(plan, freqs, nperseg, (freqs[5] + 0.01, freqs[5] + 0.02), q)
    assert none.shape == (5, freqs.size) and np.isnan(none).all()


def test_reference_psd_without_decimation(plan):
    # decimation 1: the estimate at fs = 1 / dt, no FIR, no aliases; bins 0.4 Hz (4096 points) in
    # 4.8-6.0 Hz, far inside the track's band. Tolerance as above.
    fs = 1.0 / plan.dt
    nperseg = 4096
    freqs = np.arange(nperseg // 2 + 1) * fs / nperseg
    sel = (freqs >= 4.8) & (freqs <= 6.0)
    got = reference_psd(plan, freqs, nperseg, (4.8, 6.0), 1)
    exp = _expected_welch(plan, freqs[sel], nperseg, 1, *_band_of_harmonics(plan))
    np.testing.assert_allclose(got[3:, sel], exp[3:], rtol=1e-10)
    np.testing.assert_allclose(got[:3, sel], exp[:3], rtol=1e-4)
    # the default decimation is 1
    np.testing.assert_array_equal(reference_psd(plan, freqs, nperseg, (4.8, 6.0)), got)


def test_reference_psd_of_the_filter_track_has_no_band_limit():
    # The filter track contains every frequency (band 0 .. inf): the bins 0 .. 1 Hz, below the
    # spectral track's lowest harmonic, as the full spectrum smoothed. q = 26 as the plan's.
    plan = plan_run(Y32, V200, get_psd(convention="paper"), method="exact", duration=20.0, realisations=4,
                    seed=5, track_method="filter")
    assert plan.track.spectral is None
    q, nperseg = plan.welch_decimation, plan.welch_nperseg
    freqs = np.arange(nperseg // 2 + 1) * (1.0 / (plan.dt * q)) / nperseg
    got = reference_psd(plan, freqs, nperseg, (0.0, 1.0), q)
    sel = freqs <= 1.0
    exp = _expected_welch(plan, freqs[sel], nperseg, q, 0.0, math.inf)
    np.testing.assert_allclose(got[3:, sel], exp[3:], rtol=1e-10)
    np.testing.assert_allclose(got[:3, sel], exp[:3], rtol=1e-4)


# --------------------------------------------------------------------------- validate

def _expected_rms(plan):
    """sqrt(sum_k E[A_k^2] / 2 |H_d(f_k)|^2) over the spectral track's harmonics f_k = k V / period:
    E[A_k^2] / 2 = S1(Omega_k) dOmega, S1 = S / pi the one-sided PSD per rad/m of the paper convention,
    |H_d|^2 = |H|^2 sinc(f dt)^4 (the exact scheme's first-order hold)."""
    spec = plan.track.spectral
    k = np.arange(spec.k_range[0], spec.k_range[1] + 1)
    dW = 2 * np.pi / spec.period_m
    A, Oc, Or = ORE_LOW
    Om = k * dW
    power = A * Oc**2 / ((Om**2 + Or**2) * (Om**2 + Oc**2)) / np.pi * dW
    f = plan.speed * Om / (2 * np.pi)
    return np.sqrt(power @ (_reference_h2(plan.params, plan.speed, f) * np.sinc(f * plan.dt)[:, None] ** 4))


def _predicted_rms(plan):
    """eq. (18): sqrt of the band integral of |H|^2 S over the effective band, composite 10-point
    Gauss-Legendre on 4000 intervals (the peaks at 200 km/h are > 0.1 Hz wide: converged to 1e-12)."""
    lo, hi = plan.effective_band_hz
    b = np.linspace(lo, hi, 4001)
    x, w = roots_legendre(10)
    mid, half = (b[1:] + b[:-1]) / 2, np.diff(b) / 2
    f, wt = (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()
    return np.sqrt(wt @ (_reference_h2(plan.params, plan.speed, f) * _track_per_hz(f, plan.speed)[:, None]))


def _hann_edof(K):
    return 36 * K**2 / (19 * K - 1)  # Welch (1967), 50 % overlap


def _synthetic(plan, expected_ref, N):
    """Per-realisation mean squares around the expected ones and a Welch mean with known deviations."""
    ms = np.sqrt(np.abs(np.arange(1, 3 * N + 1, dtype=float).reshape(N, 3) % 5 - 2.0) * 0.01 + 1.0)
    ms = ms * _expected_rms(plan) ** 2
    factors = np.ones_like(expected_ref)
    factors[:, ::7] = 1.15
    factors[:, 3::11] = 0.85
    factors[1, 10:30] = 3.0    # front acceleration: 20 bins far outside the band
    factors[4, :] *= 1.3       # eta_rear: 30 % too high everywhere
    return ms, np.nan_to_num(expected_ref) * factors


@pytest.mark.parametrize("N", [4, 2, 1])
def test_validate_on_synthetic_statistics(plan, bins, expected_ref, N):
    # validate on hand-made inputs: every field of the report against its definition (module and
    # function docstrings), the references computed independently above and compare_psd called with
    # them. Tolerances: the predicted r.m.s. 1e-6 (two converged quadratures of the same integral;
    # measured 3e-15); the expected one 2e-5: the sum over harmonics leaves out the first-order
    # hold's images (above) and the track's band-limited interpolation (its pass-band gain and
    # images, simulator.track.interpolation, move the expected r.m.s. by 3e-6 here); the detectable
    # error likewise. The PSD checks use a reference within 4e-6 of the package's (above): the
    # level z within 1e-3 (z moves by (delta mean log) / sd, sd ~ 0.01 here: <= 4e-4; measured 1.3e-5).
    freqs, nperseg, segments = bins[0], bins[1], 9
    ms, welch_mean = _synthetic(plan, expected_ref, N)
    rep = validate(plan, ms, freqs, welch_mean, nperseg, segments, decimation=bins[2])
    assert isinstance(rep, ValidationReport)
    lo, hi = max(0.5, plan.effective_band_hz[0]), min(20.0, plan.effective_band_hz[1])
    assert (lo, hi) == (0.5, 20.0)
    nu = _hann_edof(segments) * N
    assert rep.nu == pytest.approx(nu, rel=1e-14) and type(rep.nu) is float
    assert (rep.realisations, rep.convention, rep.nperseg, rep.segments) == (N, "paper", nperseg, segments)
    assert rep.band_hz == plan.effective_band_hz and rep.psd_band_hz == (lo, hi)
    assert rep.freqs is freqs and rep.estimate is welch_mean
    assert rep.amplitudes == "deterministic"
    inside = (freqs >= lo) & (freqs <= hi)
    assert np.isnan(rep.reference[:, ~inside]).all()
    np.testing.assert_allclose(rep.reference[:, inside], expected_ref[:, inside], rtol=1e-4)

    expected, predicted = _expected_rms(plan), _predicted_rms(plan)
    rms = np.sqrt(ms.mean(axis=0))
    se = ms.std(axis=0, ddof=1) / math.sqrt(N) / (2 * rms) if N > 1 else np.full(3, np.nan)
    q = float(student_t.ppf(1 - THREE_SIGMA_TAIL / 2, N - 1)) if N > 1 else math.inf
    assert [c.name for c in rep.channels] == ACC and [c.unit for c in rep.channels] == ["m/s^2"] * 3
    for i, c in enumerate(rep.channels):
        assert isinstance(c, ChannelCheck)
        assert c.simulated == pytest.approx(rms[i], rel=1e-14)
        assert c.expected == pytest.approx(expected[i], rel=2e-5)
        assert c.predicted == pytest.approx(predicted[i], rel=1e-6)
        assert c.relative_error == pytest.approx(rms[i] / predicted[i] - 1, abs=1e-6)
        assert c.rms_limit == pytest.approx(q, rel=1e-12)
        for v in (c.simulated, c.standard_error, c.predicted, c.expected, c.relative_error,
                  c.detectable_rms_error):
            assert type(v) is float
        if N > 1:
            assert c.standard_error == pytest.approx(se[i], rel=1e-12)
            assert c.rms_passed is bool(abs(rms[i] - expected[i]) <= q * se[i])
            # an error of (q + 1) SE is detected with probability ~84 %
            assert c.detectable_rms_error == pytest.approx((q + 1) * se[i] / expected[i], rel=2e-5)
        else:
            assert math.isnan(c.standard_error) and c.rms_passed is None
            assert math.isnan(c.detectable_rms_error)
        want = compare_psd(freqs, welch_mean[i], expected_ref[i], nu, (lo, hi))
        _same_check(c.psd, want)
    assert [name for name, _ in rep.inputs] == ["eta_front", "eta_rear"]
    for (name, chk), row in zip(rep.inputs, (3, 4)):
        _same_check(chk, compare_psd(freqs, welch_mean[row], expected_ref[row], nu, (lo, hi)))
    assert not rep.inputs[1][1].passed
    assert rep.channels[1].psd.fraction_outside > 0.1 and not rep.channels[1].psd.passed
    assert rep.passed is False


def test_validate_of_the_filter_track_names_no_amplitude_law():
    # The amplitude law belongs to the spectral track: None for the filter track. Its band starts
    # below 0.5 Hz and ends at 20 Hz: the PSD check band is (0.5, 20).
    plan = plan_run(Y32, V200, get_psd(convention="paper"), method="exact", duration=20.0, realisations=4,
                    seed=5, track_method="filter")
    q, nperseg = plan.welch_decimation, plan.welch_nperseg
    freqs = np.arange(nperseg // 2 + 1) * (1.0 / (plan.dt * q)) / nperseg
    lo, hi = plan.effective_band_hz
    assert lo < 0.5 and hi >= 20.0
    rep = validate(plan, np.ones((4, 3)), freqs, np.ones((5, freqs.size)), nperseg, 9,
                   predicted=np.ones(3), decimation=q)
    assert rep.amplitudes is None and rep.psd_band_hz == (0.5, 20.0)


def _same_check(got, want):
    assert isinstance(got, PSDCheck)
    assert got.fraction_outside == want.fraction_outside
    assert got.compared_bins == want.compared_bins and got.excluded_bins == want.excluded_bins
    np.testing.assert_array_equal(got.excluded_frequencies, want.excluded_frequencies)
    assert got.log_ratio_z == pytest.approx(want.log_ratio_z, abs=1e-3)
    assert (got.nu, got.band, got.passed) == (pytest.approx(want.nu, rel=1e-14), want.band, want.passed)


def test_validate_takes_the_predicted_rms_it_is_given(plan, bins, expected_ref):
    # predicted given: used as it is (relative_error = rms / predicted - 1), not recomputed.
    freqs, nperseg, q = bins
    ms, welch_mean = _synthetic(plan, expected_ref, 4)
    given = np.array([0.5, 0.25, 2.0])
    rep = validate(plan, ms, freqs, welch_mean, nperseg, 9, predicted=given, decimation=q)
    rms = np.sqrt(ms.mean(axis=0))
    assert [c.predicted for c in rep.channels] == given.tolist()
    np.testing.assert_allclose([c.relative_error for c in rep.channels], rms / given - 1, rtol=1e-14)


def test_validate_defaults_to_an_estimate_without_decimation(plan):
    # decimation omitted: the Welch estimate was made at fs = 1 / dt (4096 points, bins 0.4 Hz), so the
    # reference is the undecimated one, computed as above (no FIR, no aliases).
    fs = 1.0 / plan.dt
    nperseg = 4096
    freqs = np.arange(nperseg // 2 + 1) * fs / nperseg
    inside = (freqs >= 0.5) & (freqs <= 20.0)
    exp = _expected_welch(plan, freqs[inside], nperseg, 1, *_band_of_harmonics(plan))
    welch_mean = np.ones((5, freqs.size))
    welch_mean[:, inside] = exp
    rep = validate(plan, np.ones((4, 3)), freqs, welch_mean, nperseg, 9, predicted=np.ones(3))
    np.testing.assert_allclose(rep.reference[3:, inside], exp[3:], rtol=1e-10)
    np.testing.assert_allclose(rep.reference[:3, inside], exp[:3], rtol=1e-4)


@pytest.mark.parametrize("ms_shape, welch_rows", [((4,), 5), ((4, 2), 5), ((4, 4), 5), ((4, 3), 4),
                                                   ((4, 3), 6), ((2, 4, 3), 5)])
def test_validate_rejects_statistics_of_the_wrong_shape(plan, bins, ms_shape, welch_rows):
    freqs = bins[0]
    with pytest.raises(InputError) as err:
        validate(plan, np.ones(ms_shape), freqs, np.ones((welch_rows, freqs.size)), bins[1], 9)
    msg = str(err.value)
    assert "validation of 3 outputs needs mean squares (N, 3) and Welch PSDs (5, n_f)" in msg
    assert f"got {np.ones(ms_shape).shape} and {(welch_rows, freqs.size)}" in msg


# --------------------------------------------------------------------------- ValidationReport.as_dict

def _check(k, passed):
    """A PSDCheck with distinct numbers (k picks them) and two excluded bins as numpy floats."""
    return PSDCheck(fraction_outside=0.01 * k, allowed_fraction=0.05, log_ratio_z=-0.5 * k, z_limit=3.0,
                    nu=70.0 + k, band=(0.5, 1.6), confidence=0.99, compared_bins=150 + k, excluded_bins=2,
                    excluded_frequencies=np.array([1.25, 2.5 + k]), passed=passed,
                    detectable_level_error=0.03 * k)


def _chan(name, unit, k, rms_passed, psd):
    return ChannelCheck(name=name, unit=unit, simulated=1.0 + k, standard_error=0.01 * k, predicted=1.1 * k,
                        expected=1.1 * k * (1.0 + 0.002 * k), relative_error=0.001 * k, rms_limit=3.0 + 0.1 * k,
                        rms_passed=rms_passed, psd=psd, detectable_rms_error=0.02 * k)


def _psd_json(chk):
    # The JSON shape of a PSD check (docs: ``bogie validate --json``), field by field.
    return {"band_fraction_outside": chk.fraction_outside, "allowed_fraction": chk.allowed_fraction,
            "log_ratio_z": chk.log_ratio_z, "z_limit": chk.z_limit, "compared_bins": chk.compared_bins,
            "excluded_bins": chk.excluded_bins,
            "excluded_frequencies_hz": [float(f) for f in chk.excluded_frequencies],
            "detectable_level_error": chk.detectable_level_error, "passed": chk.passed}


@pytest.mark.parametrize("amplitudes", ["deterministic", None])
def test_as_dict_is_the_json_of_every_field(amplitudes):
    chans = [_chan("frame_acceleration_centre", "m/s^2", 1, True, _check(1, True)),
             _chan("guiding_force_front", "N", 2, None, None),
             _chan("frame_acceleration_rear", "m/s^2", 3, False, _check(3, False))]
    inputs = [("eta_front", _check(4, True)), ("eta_rear", None)]
    rep = ValidationReport(tuple(chans), tuple(inputs), 8, "one-sided", (0.07, 20.0), (0.5, 20.0), 1024, 9,
                           150.5, np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2)), amplitudes)
    d = rep.as_dict()
    assert list(d) == ["passed", "realisations", "convention", "band_hz", "psd_check_band_hz", "welch",
                       "rms_acceleration_m_s2", "outputs", "inputs", "false_alarm_rates", "model_tolerance"]
    assert d["passed"] is False and d["realisations"] == 8 and d["convention"] == "one-sided"
    assert d["model_tolerance"] == 0.01
    assert d["band_hz"] == [0.07, 20.0] and d["psd_check_band_hz"] == [0.5, 20.0]
    assert type(d["band_hz"]) is list and type(d["psd_check_band_hz"]) is list
    assert d["welch"] == {"window": "hann", "overlap": 0.5, "nperseg": 1024, "segments": 9, "nu": 150.5}
    assert d["false_alarm_rates"] == rep.false_alarm_rates()
    assert d["inputs"] == {"eta_front": _psd_json(_check(4, True)), "eta_rear": None}
    assert type(d["inputs"]["eta_front"]["excluded_frequencies_hz"][0]) is float
    expect = {}
    for c in chans:
        e = {"simulated": c.simulated, "standard_error": c.standard_error, "predicted": c.predicted,
             "expected": c.expected, "relative_error": c.relative_error,
             "rms_limit_standard_errors": c.rms_limit, "rms_passed": c.rms_passed,
             "expected_vs_predicted": c.expected / c.predicted - 1.0, "model_passed": c.model_passed,
             "detectable_rms_error": c.detectable_rms_error, "passed": c.passed}
        p = _psd_json(c.psd) if c.psd is not None else None
        e.update({"band_fraction_outside": p and p["band_fraction_outside"],
                  "log_ratio_z": p and p["log_ratio_z"], "psd": p})
        expect[c.name] = e
    assert d["outputs"] == {name: {"unit": u, **expect[name]} for name, u in
                            (("frame_acceleration_centre", "m/s^2"), ("guiding_force_front", "N"),
                             ("frame_acceleration_rear", "m/s^2"))}
    assert list(d["outputs"]["guiding_force_front"])[0] == "unit"
    # only the frame accelerations, named by their location
    assert d["rms_acceleration_m_s2"] == {"centre": expect["frame_acceleration_centre"],
                                          "rear": expect["frame_acceleration_rear"]}
    assert d["outputs"]["guiding_force_front"]["psd"] is None
    assert d["outputs"]["guiding_force_front"]["band_fraction_outside"] is None
    assert d["outputs"]["guiding_force_front"]["log_ratio_z"] is None
    assert [v["passed"] for v in d["outputs"].values()] == [True, True, False]
    ok = ValidationReport(tuple(chans[:2]), tuple(inputs[:1]), 8, "paper", (0.07, 20.0), (0.5, 20.0), 1024, 9,
                          150.5, np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2)), amplitudes).as_dict()
    assert ok["passed"] is True


def test_as_dict_of_a_check_whose_numbers_are_zero():
    # A PSD check with every number 0 (no bin outside, z = 0, no bin excluded) is still reported as a
    # dict (not dropped as falsy), and the channel's summary numbers are those zeros, not None.
    zero = PSDCheck(0.0, 0.05, 0.0, 3.0, 70.0, (0.5, 1.6), 0.99, 150, 0, np.array([]), True, 0.0)
    rep = ValidationReport((_chan("frame_acceleration_front", "m/s^2", 1, True, zero),), (("eta_front", zero),),
                           8, "paper", (0.07, 20.0), (0.5, 20.0), 1024, 9, 150.5, np.zeros(2), np.zeros((2, 2)),
                           np.zeros((2, 2)), None)
    d = rep.as_dict()
    front = d["rms_acceleration_m_s2"]["front"]
    assert front["psd"] == _psd_json(zero) and front["band_fraction_outside"] == 0.0
    assert front["log_ratio_z"] == 0.0 and front["psd"]["excluded_frequencies_hz"] == []
    assert d["inputs"]["eta_front"] == _psd_json(zero)


# --------------------------------------------------------------------------- run_and_validate

def test_run_and_validate_returns_the_run_its_welch_estimate_and_their_validation():
    # A tiny exact run (3 realisations x 8 s; run_kwargs stop = 2: only the first two run): the
    # report must be validate() of the run's own statistics and Welch estimate, the accumulator the
    # plan's, extra consumers fed too.
    from simulator.signals.spectra import WelchAccumulator

    plan = plan_run(Y32, V200, get_psd(convention="paper"), method="exact", duration=8.0, realisations=3,
                    seed=11)

    extra = WelchAccumulator.for_plan(plan)
    result, report, acc = run_and_validate(plan, (extra,), stop=2)
    assert isinstance(acc, WelchAccumulator) and acc is not extra
    np.testing.assert_array_equal(extra.mean_psd, acc.mean_psd)
    ref_acc = WelchAccumulator.for_plan(plan)
    assert (acc.nperseg, acc.decimation) == (ref_acc.nperseg, ref_acc.decimation)
    np.testing.assert_array_equal(acc.freqs, ref_acc.freqs)
    assert result.mean_square.shape == (2, 3) and report.realisations == 2
    want = validate(plan, result.mean_square, acc.freqs, acc.mean_psd, acc.nperseg, acc.segments,
                    predicted=_predicted_rms(plan), decimation=acc.decimation)
    assert report.nu == want.nu and report.segments == want.segments == acc.segments
    np.testing.assert_array_equal(report.estimate, acc.mean_psd)
    inside = (acc.freqs >= 0.5) & (acc.freqs <= 20.0)
    np.testing.assert_array_equal(report.reference[:, inside], want.reference[:, inside])
    for c, w in zip(report.channels, want.channels):
        assert c.simulated == w.simulated and c.rms_passed == w.rms_passed
        assert c.predicted == pytest.approx(w.predicted, rel=1e-6)
        assert c.psd.log_ratio_z == w.psd.log_ratio_z



def test_run_and_validate_above_the_critical_speed_keeps_the_run_without_prediction():
    # Above V_c (300 km/h > 259 km/h; allow_unstable) the run has no stationary response: the
    # ensemble reports no prediction (NaN) and the validation must carry the run's NaN, not a
    # frequency-domain r.m.s. recomputed for a speed where it means nothing (eq. (18) assumes a
    # stable system).
    plan = plan_run(Y32, 300 / 3.6, get_psd(convention="paper"), method="exact", duration=2.0, realisations=1,
                    seed=3, allow_unstable=True, warm_up=0.5)
    assert not plan.stationary
    with np.errstate(divide="ignore", invalid="ignore"):
        result, report, _ = run_and_validate(plan)
    assert np.isnan(result.predicted).all()
    assert all(math.isnan(c.predicted) for c in report.channels)


# --------------------------------------------------------------------------- peak_frequency (model)

from scipy.optimize import minimize_scalar  # noqa: E402

from simulator.model.frequency_response import peak_frequency  # noqa: E402
from simulator.model.stability import critical_speed  # noqa: E402


def _reference_peak(p, V, lo, hi):
    """The reference model's |y_b| maximised: a 0.001 Hz grid over [lo, hi], then a bounded search
    to 1e-12 Hz between the neighbours of the grid's maximum."""
    model = R.bogie(p)
    f = np.linspace(lo, hi, int(round((hi - lo) / 1e-3)) + 1)
    i = int(np.argmax(np.abs(_reference_q(p, V, f)[:, 0])))
    res = minimize_scalar(lambda x: -abs(model.frequency_response(V, [x])[0, 0]),
                          bounds=(f[max(i - 1, 0)], f[min(i + 1, f.size - 1)]), method="bounded",
                          options={"xatol": 1e-12})
    return float(res.x), model


@pytest.mark.parametrize("p, V", [(Y32, 200 / 3.6), (Y32.replace(k_y=4e6, c_y=3e4), 30.0), (Y32, 10.0),
                                  (Y32, 1.0)])
def test_peak_frequency_to_the_accuracy_of_the_response(p, V):
    # The maximiser is known as well as |H| allows: near the maximum |H| = H* (1 - c (f - f*)^2), so
    # two evaluations of |H| with relative errors below eps have maximisers within sqrt(2 eps / c).
    # eps = 4 kappa u (u = 2.2e-16, kappa the condition number of the dynamic stiffness there, ~1e3:
    # rounding of the two models' solves), c from a central difference of the reference's |H| at its
    # maximum (its own error O(h^2) = 1e-6 relative); plus both searches' xatol (1e-9 + 1e-12).
    # This bounds the package's result to 4e-7 .. 1e-6 Hz (Y32 at 200 km/h: 5.7e-7): an optimiser
    # stopped at scipy's default xatol 1e-5 misses it by 1e-6 Hz.
    f_star, model = _reference_peak(p, V, 0.01, 20.0)
    h = 1e-3 * max(f_star, 0.05)
    m = np.abs(model.frequency_response(V, [f_star - h, f_star, f_star + h])[:, 0])
    c = -(m[0] - 2 * m[1] + m[2]) / h**2 / m[1] / 2
    kappa = np.linalg.cond(model.dynamic_stiffness(V, 2 * np.pi * f_star))
    tol = math.sqrt(2 * 4 * kappa * 2.2e-16 / c) + 1.1e-9
    assert peak_frequency(p, V) == pytest.approx(f_star, abs=tol)


def test_peak_frequency_stays_below_f_max():
    # f_max just below the narrow hunting peak (V_c (1 - 1e-4), f_h ~ 3.79 Hz; f_max = f_h - 0.5):
    # the largest |y_b| in (0.01, f_max) is on the rising flank of the hunting peak, at f_max. The
    # hunting mode lies above f_max and must not be searched.
    V = critical_speed(Y32).speed * (1 - 1e-4)
    lam = R.bogie(Y32).eigenvalues(V)
    f_h = abs(lam[np.argmax(lam.real)].imag) / (2 * math.pi)
    f_max = f_h - 0.5
    got = peak_frequency(Y32, V, f_max=f_max)
    f_star, _ = _reference_peak(Y32, V, 0.01, f_max)
    assert f_star == pytest.approx(f_max, abs=1e-6)
    assert got <= f_max and got == pytest.approx(f_star, abs=1e-6)


def test_peak_frequency_at_the_low_end_of_its_range():
    # At 0.1 m/s the kinematic mode is at ~0.005 Hz, below the searched range (0.01 Hz, f_max): |y_b|
    # falls from 0.01 Hz on (the reference model on a 0.001 Hz grid has its maximum at the first
    # point), so the largest |y_b| in the range is at 0.01 Hz. 1e-6 Hz as above (here the search
    # ends at a bound: within its xatol).
    V = 0.1
    f_star, _ = _reference_peak(Y32, V, 0.01, 20.0)
    f = np.linspace(0.01, 20.0, 19991)
    assert int(np.argmax(np.abs(_reference_q(Y32, V, f)[:, 0]))) == 0
    assert f_star == pytest.approx(0.01, abs=1e-9)
    assert peak_frequency(Y32, V) == pytest.approx(0.01, abs=1e-6)


def test_peak_frequency_default_band_is_20_hz():
    # The signature's default f_max = 20 Hz: the same search as f_max = 20.0 given, bit for bit.
    for p, V in ((Y32, 200 / 3.6), (Y32, 10.0)):
        assert peak_frequency(p, V) == peak_frequency(p, V, 20.0)
        assert peak_frequency(p, V) == peak_frequency(p, V, f_max=20.0)


def _synthetic_response(monkeypatch, f1, h1, A1=100.0, f2=10.0, h2=1.0, A2=10.0):
    """Replace the bogie by a response of two modes: a narrow tall peak at f1 (half-bandwidth h1),
    off the coarse grid, and a broad lower one at f2; eigenvalues to match. Returns |H|(f)."""
    import types

    import simulator.model.frequency_response as FR
    import simulator.model.stability as ST

    def H(f):
        f = np.asarray(f, dtype=float)
        return A1 / (1 + 1j * (f - f1) / h1) + A2 / (1 + 1j * (f - f2) / h2)

    lam = 2 * math.pi * np.array([-h1 + 1j * f1, -h1 - 1j * f1, -h2 + 1j * f2, -h2 - 1j * f2])
    monkeypatch.setattr(ST, "eigenvalues", lambda p, V: lam)
    monkeypatch.setattr(FR, "frequency_response", lambda p, V, f: types.SimpleNamespace(points=H(f)[:, None]))
    return lambda f: np.abs(H(f))


@pytest.mark.parametrize("f1, unseen", [(3.3333337, True), (0.5047531, True), (3.3285399, False), (15.0020002, False)])
def test_peak_frequency_finds_a_peak_the_grid_cannot_see_through_its_mode(monkeypatch, f1, unseen):
    # peak_frequency's contract (its comment): a lightly damped peak, however narrow, is found
    # because its mode's damped frequency is put into the grid. On a synthetic response (the
    # function's only inputs, eigenvalues and |H|, replaced) the narrow peak (height 100, half-
    # bandwidth 1e-4 Hz, off the grid 0.01 Hz apart: |H| at its grid neighbours <= 3.5, its tail 2
    # plus the broad mode) is the global maximum, and the broad one (height 10 at 10 Hz) the largest
    # value on the grid without it (checked below). f1: midway between grid points and below 1.01 Hz
    # (unseen by the grid); 2 % and 95 % of the way from one grid point to the next (seen, but a
    # bracket one point wider on the far side lets the bounded search leave the peak there). Expected: the maximum of |H| by a dense scan
    # +-20 half-bandwidths refined by bounded Brent to 1e-12. Tolerance 4 sqrt(eps) f1: scipy's
    # bounded search stops at sqrt(eps) |x| + xatol / 3 (5e-8 at 3.3 Hz, measured differences up
    # to 3e-8). A mode frequency inserted wrong (x 2 pi, / (2 / pi), / 3 pi), not below 1.01 Hz, or
    # the bracket one point wider (i - 2, i + 2) is off by 0.019 Hz or more.
    h1 = 1e-4
    mag = _synthetic_response(monkeypatch, f1, h1)
    grid = np.linspace(0.01, 20.0, 2001)
    k = np.searchsorted(grid, f1)
    if unseen:
        assert mag(grid).max() > 2 * mag(grid[k - 1:k + 1]).max()
    else:
        assert mag(grid[k - 1:k + 1]).max() == mag(grid).max()  # a grid neighbour is the grid's maximum
    fine = f1 + np.linspace(-20 * h1, 20 * h1, 200001)
    j = int(np.argmax(mag(fine)))
    want = minimize_scalar(lambda x: -mag(x), bounds=(fine[j - 1], fine[j + 1]), method="bounded",
                           options={"xatol": 1e-12}).x
    assert peak_frequency(Y32, 50.0) == pytest.approx(want, abs=4 * math.sqrt(np.finfo(float).eps) * f1)


def test_a_channel_whose_expectation_leaves_eq_18_fails():
    # the model check (issue 28): |expected / predicted - 1| <= MODEL_TOLERANCE = 1 %, on its own
    from simulator.analysis.validation import MODEL_TOLERANCE

    def chan(expected):
        return ChannelCheck(name="x", unit="1", simulated=1.0, standard_error=0.01, predicted=1.0, expected=expected,
                            relative_error=0.0, rms_limit=3.0, rms_passed=True, psd=None, detectable_rms_error=0.04)

    assert MODEL_TOLERANCE == 0.01
    assert chan(1.0099).passed and chan(0.9901).passed and chan(1.0).model_error == 0.0
    assert not chan(1.0101).passed and not chan(0.9899).passed and not chan(1.0101).model_passed
    assert chan(1.0101).model_error == pytest.approx(0.0101, rel=1e-12)
