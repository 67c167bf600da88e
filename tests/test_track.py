import math

import numpy as np
import pytest
import scipy.linalg
from scipy import stats

from simulator import InputError
from simulator.cli import main
from simulator.track.psd import OREPSD, TabulatedPSD, get_psd
from simulator.signals.spectra import compare_psd, hann_edof, n_segments, welch, window_smoothed
from simulator.io.measured import read_measured
from simulator.track.inputs import interpolated_inputs, linear_interpolation_psd_error, wheelset_inputs
from simulator.track.measured import check_measured
from simulator.track.synthesis import (SpectralTrack, arma_filter, arma_spectrum_per_hz, default_period,
                                       filter_profiles, ore_autocovariance, realisation_seeds)

PSD = get_psd("ore-alignment", "low", "paper")
A_HALF = 1.28  # Y32 half wheelbase [m]


def _spectral(lam=(0.5, 200.0), period=None, amplitudes="deterministic", psd=PSD):
    return SpectralTrack(psd, period or default_period(4000.0, A_HALF), lam, amplitudes)


# ----------------------------------------------------------------- PSD objects

def test_ore_formula_and_conversions():
    # eq. (14) at Omega = Omega_c: S = A Oc^2 / ((Oc^2 + Or^2) 2 Oc^2).
    Oc, Or, A = 0.8246, 0.0206, 2.119e-7
    assert PSD(Oc) == pytest.approx(A / (2 * (Oc**2 + Or**2)), rel=1e-14)
    # ERRATA.md: one-sided per rad/m = S/pi (paper), per cycle/m = 2 S(2 pi n),
    # per Hz = 2 G(2 pi f), G(omega) = S(omega/V)/V (eq. 15).
    n, V, f = 0.1, 40.0, 3.0
    assert PSD.one_sided_per_rad(0.3) == pytest.approx(PSD(0.3) / math.pi, rel=1e-14)
    assert PSD.one_sided_per_cycle(n) == pytest.approx(2 * PSD(2 * math.pi * n), rel=1e-14)
    w = 2 * math.pi * f
    G15 = A * Oc**2 * V**3 / ((w**2 + (V * Oc) ** 2) * (w**2 + (V * Or) ** 2))
    assert PSD.temporal(w, V) == pytest.approx(G15, rel=1e-13)
    assert PSD.one_sided_per_hz(f, V) == pytest.approx(2 * G15, rel=1e-13)


def test_conventions_differ_by_exactly_pi_in_variance():
    one = PSD.with_convention("one-sided")
    assert one.variance() / PSD.variance() == pytest.approx(math.pi, rel=1e-15)
    assert one.variance(0.1, 2.0) / PSD.variance(0.1, 2.0) == pytest.approx(math.pi, rel=1e-15)


def test_closed_form_band_variance_against_quadrature():
    num = TabulatedPSD(function=PSD, convention="paper")
    for band in [(0.0, math.inf), (0.05, 3.0), (2 * math.pi / 200, 2 * math.pi / 0.5)]:
        assert PSD.variance(*band) == pytest.approx(num.variance(*band), rel=1e-9)


def test_tabulated_psd_and_bad_tables():
    W = np.geomspace(0.01, 10, 50)
    t = TabulatedPSD(W, PSD(W))
    assert t(0.5) == pytest.approx(PSD(0.5), rel=2e-3)  # log-log interpolation of a smooth curve
    assert t(20.0) == 0.0
    for bad in [(W[::-1], PSD(W)), (W, -PSD(W)), (W[:1], PSD(W[:1]))]:
        with pytest.raises(InputError):
            TabulatedPSD(*bad)
    with pytest.raises(InputError, match="unknown spectrum"):
        get_psd("ore-vertical")


# ----------------------------------------------------------------- spectral method

def test_period_variance_equals_half_sum_of_squared_amplitudes():
    # Exact: over one full period the cosines are orthogonal, so the sample
    # variance is sum A_k^2 / 2 up to rounding (1e-10 relative).
    tr = _spectral()
    seed = realisation_seeds(5, 1)[0]
    dx = 2 * A_HALF / 50
    eta = tr.profile(seed, dx)
    amps, _ = tr.components(seed)
    assert abs(eta.mean()) < 1e-15
    assert np.mean(eta**2) == pytest.approx(0.5 * np.sum(amps**2), rel=1e-10)


def test_band_variance_matches_exact_integral():
    # Midpoint rule for the PSD integral on the harmonic grid: 1e-3 (the bound).
    for amplitudes in ("deterministic",):
        tr = _spectral(amplitudes=amplitudes)
        assert 0.5 * np.sum(tr.base_amplitudes**2) == pytest.approx(tr.band_variance, rel=1e-3)


def test_same_seed_same_geometry_on_two_grids():
    tr = _spectral(lam=(0.5, 200.0))
    seed = realisation_seeds(11, 3)[2]
    fine = tr.profile(seed, 2 * A_HALF / 92)
    coarse = tr.profile(seed, 2 * A_HALF / 46)
    np.testing.assert_allclose(fine[::2], coarse, rtol=0, atol=1e-14 * np.abs(coarse).max())
    # A wider band on the fine grid adds only its extra components.
    wide = SpectralTrack(PSD, tr.period_m, (0.2, 200.0))
    extra = wide.profile(seed, 2 * A_HALF / 92)[::2] - coarse
    k_lo_extra = tr.k_range[1] + 1
    amps, _ = wide.components(seed)
    expected_var = 0.5 * np.sum(amps[k_lo_extra - wide.k_range[0]:] ** 2)
    # The coarse grid spans the whole period 2a with every extra wavelength above its Nyquist limit,
    # so the cosines are orthogonal on it and the mean square is sum A_k^2 / 2 exactly, as in
    # test_period_variance_equals_half_sum_of_squared_amplitudes: measured 1.1e-15; 1e-10 as there.
    # (It was 5 %, which would pass an extra component dropped or doubled.)
    assert np.mean(extra**2) == pytest.approx(expected_var, rel=1e-10)


def test_realisation_k_independent_of_count():
    a = realisation_seeds(3, 10)[7]
    b = realisation_seeds(3, 2, start=7)[0]
    tr = _spectral()
    np.testing.assert_array_equal(tr.profile(a, 0.1024), tr.profile(b, 0.1024))


def test_batched_profiles_equal_single_ones():
    # profiles() (multi-threaded FFT, batches) must give each realisation's profile() bits.
    tr = _spectral()
    seeds = realisation_seeds(8, 21)
    dx = 2 * A_HALF / 64
    n = tr.samples(dx) - 3
    out = np.zeros((n, 24))
    comps = tr.profiles(seeds, dx, n, out, batch=5)
    for j in (0, 4, 5, 20):
        np.testing.assert_array_equal(out[:, j], tr.profile(seeds[j], dx, n))
        np.testing.assert_array_equal(comps[j][1], tr.components(seeds[j])[1])
    assert np.all(out[:, 21:] == 0)


def _ensemble_psd_check(profiles, dx, reference, nperseg=4096):
    f, P = welch(profiles, 1.0 / dx, nperseg)
    P = P.mean(axis=0)
    K = n_segments(profiles.shape[1], nperseg)
    nu = hann_edof(K) * profiles.shape[0]
    expected = window_smoothed(reference, f, 1.0 / dx, nperseg)
    return compare_psd(f, P, expected, nu, (0.01, 1.5))


def _spectral_ensemble(n_real, amplitudes, psd=PSD, lam=(0.5, 200.0), seed=21):
    tr = _spectral(lam=lam, amplitudes=amplitudes, psd=psd, period=default_period(8000.0, A_HALF))
    dx = 2 * A_HALF / 32
    n = int(7000.0 / dx)
    out = np.empty((n_real, n))
    for r, s in enumerate(realisation_seeds(seed, n_real)):
        tr.profile(s, dx, n, out=out[r])
    return out, dx, tr


def _band_reference(psd, lam):
    def ref(n):
        inside = (n >= 1 / lam[1]) & (n <= 1 / lam[0])
        return np.where(inside, psd.one_sided_per_cycle(n), 0.0)
    return ref


@pytest.mark.parametrize("amplitudes", ["deterministic", "random"])
def test_ensemble_welch_inside_chi_square_band(amplitudes):
    # Statistical: 99 % chi-square band per bin (accept <= 5 % outside) and the
    # bias-corrected mean log ratio within 3 standard errors (fixed seed).
    eta, dx, tr = _spectral_ensemble(8, amplitudes)
    check = _ensemble_psd_check(eta, dx, _band_reference(PSD, tr.wavelength_band_m))
    assert check.fraction_outside <= 0.05, check
    assert abs(check.log_ratio_z) <= 3.0, check


@pytest.mark.parametrize("wrong", ["level", "corner"])
def test_psd_check_rejects_a_wrong_profile(wrong):
    # Feed the check profiles synthesised with 1.2x the level or a corner
    # wavenumber 1.5x too high; it must fail against the true target.
    bad = (OREPSD(A=1.2 * PSD.A, convention="paper") if wrong == "level"
           else OREPSD(A=PSD.A, Omega_c=1.5 * PSD.Omega_c, convention="paper"))
    eta, dx, tr = _spectral_ensemble(8, "random", psd=bad)
    check = _ensemble_psd_check(eta, dx, _band_reference(PSD, tr.wavelength_band_m))
    assert not check.passed
    assert abs(check.log_ratio_z) > 3.0


def _rho_sums(rho):
    # Two-sided sums over lags of rho^p for the variance of correlated-sample statistics.
    return {p: 1 + 2 * np.sum(rho[1:] ** p) for p in (2, 3, 4)}


def _assert_gaussian_and_uncorrelated(eta, rho):
    # Var(skewness) = 6 sum rho^3 / n, Var(excess kurtosis) = 24 sum rho^4 / n,
    # Var(correlation of independent series) = sum rho^2 / n (Bartlett), n per series;
    # pooled over the realisations; tolerance 3 standard errors.
    R, n = eta.shape
    s = _rho_sums(rho)
    z = (eta - eta.mean()) / eta.std()
    skew = stats.skew(z.ravel())
    kurt = stats.kurtosis(z.ravel())
    assert abs(skew) < 3 * math.sqrt(6 * s[3] / (n * R))
    assert abs(kurt) < 3 * math.sqrt(24 * s[4] / (n * R))
    c = np.corrcoef(eta)[np.triu_indices(R, 1)]
    # Each pair within 3.5 SE (a Bonferroni-ish allowance for the R(R-1)/2 pairs)
    # and their mean within 3 SE of zero (pairs are independent under H0).
    assert np.all(np.abs(c) < 3.5 * math.sqrt(s[2] / n)), c
    assert abs(c.mean()) < 3 * math.sqrt(s[2] / n / c.size)


def test_random_amplitude_profiles_are_gaussian_and_independent():
    eta, dx, tr = _spectral_ensemble(12, "random", seed=4)
    # rho_j = sum A_k^2 cos(Omega_k j dx) / sum A_k^2, by an inverse FFT on the period.
    amps = tr.base_amplitudes
    N = tr.samples(dx)
    X = np.zeros(N // 2 + 1)
    X[tr.k_range[0]:tr.k_range[1] + 1] = amps**2
    rho = np.fft.irfft(X, N)[: N // 2] * (N / 2) / np.sum(amps**2)
    assert rho[0] == pytest.approx(1.0)
    _assert_gaussian_and_uncorrelated(eta, rho)


# ----------------------------------------------------------------- filter method

def test_shaping_filter_lyapunov_variance_equals_closed_form():
    # Lyapunov F P + P F^T + G G^T = 0 of the continuous shaping filter: H P H^T
    # must equal the closed-form variance (1/pi) int S (paper) to 1e-10.
    for psd in (PSD, PSD.with_convention("one-sided"), get_psd(level="high")):
        F, G, H = psd.state_space_filter()
        P = scipy.linalg.solve_continuous_lyapunov(F, -np.outer(G, G))
        assert H @ P @ H == pytest.approx(psd.variance(), rel=1e-10)
        assert ore_autocovariance(psd, 0.0) == pytest.approx(psd.variance(), rel=1e-12)


def test_arma_autocovariance_equals_continuous_at_every_lag():
    # Exact discretisation: the ARMA(2,1) autocovariance (from its impulse
    # response psi, gamma_k = sigma^2 sum psi_j psi_{j+k}) equals R(k dx).
    dx = 0.0278
    f = arma_filter(PSD, dx)
    n = 400_000
    psi = np.zeros(n)
    psi[0] = 1.0
    psi[1] = f.phi1 + f.theta
    for j in range(2, n):
        psi[j] = f.phi1 * psi[j - 1] + f.phi2 * psi[j - 2]
    lags = np.array([0, 1, 2, 10, 100, 1000])
    gam = np.array([f.sigma**2 * np.dot(psi[: n - k], psi[k:]) for k in lags])
    np.testing.assert_allclose(gam, ore_autocovariance(PSD, lags * dx), rtol=1e-9)


def test_arma_spectrum_is_the_aliased_continuous_spectrum():
    # Sampling folds the continuous one-sided PSD per cycle/m onto the Nyquist band:
    # S_d(n) = sum_m S(|n + m/dx|). The sum is truncated at |m| = 2e5, whose tail
    # (S ~ n^-4) is below 1e-12 relative: 1e-8.
    dx = 0.05
    f = arma_filter(PSD, dx)
    n = np.array([0.01, 0.3, 2.0, 7.0, 9.9])
    m = np.arange(-200000, 200001)
    folded = np.array([np.sum(PSD.one_sided_per_cycle(np.abs(v + m / dx))) for v in n])
    np.testing.assert_allclose(arma_spectrum_per_hz(f, n), folded, rtol=1e-8)


def test_filter_stream_is_gaussian_with_the_right_variance_and_chunk_independent():
    dx = 0.1
    seeds = realisation_seeds(9, 6)
    whole = next(filter_profiles(PSD, dx, 100_000, seeds, chunk=100_000)).T
    pieces = np.concatenate(list(filter_profiles(PSD, dx, 100_000, seeds, chunk=33_333)), axis=0).T
    np.testing.assert_array_equal(whole, pieces)
    lags = np.arange(0, 60000)
    rho = ore_autocovariance(PSD, lags * dx) / PSD.variance()
    _assert_gaussian_and_uncorrelated(whole, rho)
    # Sample variance within 3 standard errors: Var(s^2) = 2 sigma^4 sum rho^2 / n per series.
    n, R = whole.shape[1], whole.shape[0]
    se = PSD.variance() * math.sqrt(2 * (1 + 2 * np.sum(rho[1:] ** 2)) / (n * R))
    assert abs(np.mean(whole**2) - PSD.variance()) < 3 * se


# ----------------------------------------------------------------- wheelset inputs

def test_exact_grid_delay_is_sample_exact():
    eta = np.arange(100.0)
    front, rear = wheelset_inputs(eta, 7)
    # rear(t) == front(t - 2a/V): 2a is exactly n_a samples.
    np.testing.assert_array_equal(rear[7:], front[:-7])
    with pytest.raises(InputError):
        wheelset_inputs(eta, 0)


def test_interpolated_inputs_within_documented_error():
    # A 20 Hz component at 200 km/h (lambda = V / 20 = 2.78 m) read by linear
    # interpolation off a 2.8 cm grid: the mean power loss is (1 - cos(Omega dx)) / 3.
    V, a = 200 / 3.6, A_HALF
    lam, dx = V / 20.0, 0.028
    x = np.arange(0, 400, dx)
    eta = np.cos(2 * math.pi * x / lam)
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0, 5, 200_000))
    front, rear = interpolated_inputs(x, eta, t, V, a)
    true_rear = np.cos(2 * math.pi * (V * t) / lam)
    bound = linear_interpolation_psd_error(dx, lam)
    assert bound < 1e-3
    power_loss = 1 - np.mean(rear**2) / np.mean(true_rear**2)
    assert power_loss == pytest.approx(bound, rel=0.05)
    true_front = np.cos(2 * math.pi * (V * t + 2 * a) / lam)
    assert np.max(np.abs(front - true_front)) < (2 * math.pi * dx / lam) ** 2 / 8 * 1.01


# ----------------------------------------------------------------- measured track

def test_measured_csv_round_trip_and_checks(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("# measured\nx_m,eta_m\n0,0.001\n0.25,0.002\n0.5,-0.001\n")
    prof = read_measured(p)
    np.testing.assert_allclose(prof.resample(0.125, 5), [0.001, 0.0015, 0.002, 0.0005, -0.001])
    cases = {
        "x_m,eta_m\n0,0.001\n0.25,0.002\n0.25,0.003\n": "line 4: distance 0.25 m does not increase",
        "x_m,eta_m\n0,0.001\n0.25,nan\n": "line 3: alignment is nan",
        "x_m,eta_m\n0,1.5\n0.25,2.0\n": "line 2: alignment 1.5 is implausible in metres",
        "x_m,eta_m\n0,0.001\n0.25,abc\n": "line 3",
        "x_m\n0\n": "fewer than two data rows",
    }
    for text, fragment in cases.items():
        p.write_text(text)
        with pytest.raises(InputError, match=fragment):
            read_measured(p)
    with pytest.raises(InputError, match="gap of 1 m"):
        check_measured(np.array([0.0, 0.1, 1.1]), np.zeros(3), "g", max_gap_m=0.2)


# ----------------------------------------------------------------- command line

def test_bogie_track_csv_and_h5(tmp_path, capsys):
    csv = tmp_path / "t.csv"
    assert main(["track", "--length", "100", "--dx", "0.05", "--seed", "3", "--realisations", "2",
                 "--out", str(csv), "--quiet"]) == 0
    lines = csv.read_text().splitlines()
    header = next(ln for ln in lines if not ln.startswith("#"))
    assert header == "x_m,eta_m,eta_m_1"
    prof = read_measured(csv)
    assert prof.x[-1] == pytest.approx(100.0)
    h5 = tmp_path / "t.h5"
    assert main(["track", "--length", "100", "--dx", "0.05", "--seed", "3", "--out", str(h5), "--quiet"]) == 0
    again = read_measured(h5)
    np.testing.assert_allclose(again.eta, prof.eta, rtol=1e-9)  # CSV keeps 10 significant digits


@pytest.mark.parametrize("argv, fragment", [
    (["--length", "-5"], "--length"),
    (["--set", "track.wavelength_min_m=10", "--set", "track.wavelength_max_m=5"], "wavelength_min_m"),
    (["--dx", "0.4"], "too coarse"),
    (["--psd", "ore-gauge"], "track.psd"),
])
def test_bogie_track_bad_input(tmp_path, capsys, argv, fragment):
    out = tmp_path / "x.csv"
    assert main(["track", "--out", str(out), *argv]) == 2
    assert fragment in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_bogie_track_malformed_measured_file(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("x_m,eta_m\n0,0.001\n-1,0.002\n")
    out = tmp_path / "x.csv"
    code = main(["track", "--set", "track.psd=measured", "--set", f"track.file={bad}", "--out", str(out)])
    assert code == 2 and "does not increase" in capsys.readouterr().err and not out.exists()


def test_measured_gap_too_large_for_the_run_is_rejected(tmp_path):
    # At 200 km/h the 20 Hz band needs wavelengths down to 2.78 m: gaps above
    # a quarter of that (0.69 m) are refused, naming the line.
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario

    x = np.concatenate([np.arange(0, 100, 0.25), np.arange(101.0, 3000, 0.25)])
    csv = tmp_path / "gappy.csv"
    csv.write_text("x_m,eta_m\n" + "\n".join(f"{v:.2f},0.001" for v in x) + "\n")
    s = load_scenario().with_overrides({"track.psd": "measured", "track.file": str(csv),
                                        "simulation.duration_s": 10.0})
    with pytest.raises(InputError, match="line 402: gap of 1.25 m"):
        plan_from_scenario(s)
