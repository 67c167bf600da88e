"""Calibration of the three criteria of ``validate`` (issue 17, item 2; results in docs/calibration.md).

Each criterion on its own, on processes whose statistics are known: the false-alarm rate against
the stated one within binomial bounds, the corrections shown to matter (the test fails without
them), the rate with the default track's deterministic amplitudes measured, and the power against
three stated small errors (tests/calibration_runs.py: output gain 2 %, the wheelbase delay one
track sample long, a 5 % PSD tilt). The level-z and bin-fraction criteria on exactly Gaussian white
noise are calibrated in tests/test_spectra.py; the r.m.s. criterion here.

Fast tests: the r.m.s. criterion on Gaussian mean squares (40 000 ensembles, 0.2 s) and a small
engine version of the calibration (12 seeds of 16 x 20 s). The full calibration on the default run
(``bogie validate`` with no file: rk4, 64 x 60 s) is ``@pytest.mark.slow``: 5 to 15 minutes.
"""

import math

import numpy as np
import pytest
from scipy.stats import binom, chi2

from simulator.analysis import validation

import calibration_runs as cr

#: The stated false-alarm rate of the r.m.s. and level criteria (two-sided 3 sigma).
RATE = validation.THREE_SIGMA_TAIL


def binomial_band(n: int, p: float, tail: float = 0.0005) -> tuple[float, float]:
    """Two-sided 99.9 % band of a Binomial(n, p) count."""
    return binom.ppf(tail, n, p), binom.ppf(1 - tail, n, p)


# --------------------------------------------------------------------- the r.m.s. criterion, Gaussian

#: 40 000 ensembles of N = 8 realisations; each realisation's mean square is that of n = 64
#: independent N(0, sigma^2) samples, sigma^2 chi2(64) / 64 exactly: the expected r.m.s. is sigma.
TRIALS, N_REAL, N_SAMPLES, SIGMA = 40_000, 8, 64, 0.3


def _gaussian_failures() -> int:
    rng = np.random.default_rng(17)
    ms = SIGMA**2 * rng.chisquare(N_SAMPLES, (TRIALS, N_REAL)) / N_SAMPLES
    fails = 0
    for block in np.array_split(ms, 40):
        # rms_criterion takes (N, n_y): the trials of a block as its outputs
        fails += int(np.count_nonzero(~validation.rms_criterion(block.T, np.full(block.shape[0], SIGMA))[3]))
    return fails


def test_rms_criterion_false_alarm_rate_on_gaussian_mean_squares():
    # Stated rate 0.27 %: 108 of 40 000 expected, 99.9 % binomial band 76-144; measured 103 (0.26 %).
    # Student's t (q = 4.53 for N = 8) and the delta-method standard error d(rms) = d(ms) / (2 rms)
    # make it exact to within the band although a mean square of 64 samples is skewed (chi2(64)).
    lo, hi = binomial_band(TRIALS, RATE)
    fails = _gaussian_failures()
    assert lo <= fails <= hi, (fails, lo, hi)


def test_rms_criterion_fails_without_its_corrections(monkeypatch):
    # The same ensembles with q = 3 instead of Student's t for N = 8: 1.9 % false alarms (measured 778),
    # far above the band; with the standard error of the mean square divided by rms instead of 2 rms
    # (the delta method's factor 1/2 dropped): 0.003 % (measured 1), far below it.
    from simulator.engine import ensemble

    lo, hi = binomial_band(TRIALS, RATE)
    monkeypatch.setattr(validation, "t_quantile", lambda n: 3.0)
    assert _gaussian_failures() > hi
    monkeypatch.undo()
    real = ensemble.ensemble_statistics

    def no_half(ms):
        rms, se = real(ms)
        return rms, 2 * se

    monkeypatch.setattr(ensemble, "ensemble_statistics", no_half)
    assert _gaussian_failures() < lo


# ------------------------------------------------------------------ the engine: both amplitude laws

def _check_counts(stats, n_seeds, rate_each, label):
    """No criterion fails, on the rear output or the front input, more often than the binomial 99.9 %
    upper quantile of its stated rate over the seeds."""
    limit = binom.ppf(0.9995, n_seeds, rate_each)
    for key, rows in (("rms_passed", (2,)), ("level_passed", (2, 3)), ("bins_passed", (2, 3))):
        for j in rows:
            fails = int(np.count_nonzero(~stats[key][:, j]))
            assert fails <= limit, (label, key, j, fails, limit)


def test_report_states_the_amplitude_law_and_the_measured_rates():
    # validate reports the stated rates always and, for deterministic amplitudes (not Gaussian), the rates
    # measured on the default run (docs/calibration.md); the random law is Gaussian: stated ones exact.
    for amplitudes in ("deterministic", "random"):
        plan = cr.base_plan(5, amplitudes, realisations=4, duration=4.0)
        _, report, _ = validation.run_and_validate(plan)
        d = report.as_dict()["false_alarm_rates"]
        assert d["amplitudes"] == amplitudes and d["rms"] == d["log_ratio"] == RATE
        assert d["stated_rates_exact"] is (amplitudes == "random")
        assert ("measured_deterministic_amplitudes" in d) is (amplitudes == "deterministic")
    assert validation.DETERMINISTIC_AMPLITUDE_RATES["rms"] <= 2 * RATE  # at or near the stated rate


#: The fast engine calibration: 12 seeds of 16 x 20 s (rk4, the default scenario otherwise; nu = 93,
#: 157 bins), right and with the wheelbase delay one sample long: 24 runs, 7.5 s per law.
FAST_SEEDS = range(100, 112)


@pytest.mark.parametrize("amplitudes", ["random", "deterministic"])
def test_engine_calibration_small(amplitudes):
    # Right model: per check (r.m.s., level z, bins; rear output and front input) at most the binomial
    # 99.9 % quantile of 12 x 0.27 % = 1 failure (measured: random 1 r.m.s. failure, seed 104, z = -4.2
    # against 3.6; deterministic none). The r.m.s. and level z of the Gaussian (random) law have mean
    # 0 within 4 / sqrt(12) = 1.15 and a variance inside the chi2(11) 99.9 % band 0.14-3.0 (the
    # measured means are -0.33 and +0.74: the level z of these 12 seeds is high, a 2.6 sd draw; the slow
    # test below has the rate on 200 seeds). Power: the one-sample delay error fails the bin criterion
    # on every seed of both laws (measured 7-15 % of the bins outside against 5 % allowed); asserted at
    # least the binomial 99.9 % lower quantile of a 95 % rate, 8 of 12.
    r = cr.calibrate(FAST_SEEDS, amplitudes, ("right", "delay"), realisations=16, duration=20.0)
    S = len(FAST_SEEDS)
    _check_counts(r["right"], S, RATE, amplitudes)
    if amplitudes == "random":
        for z in (r["right"]["rms_z"][:, 2], r["right"]["level_z"][:, 3]):
            assert abs(z.mean()) < 4 / math.sqrt(S), z
            assert chi2.ppf(0.0005, S - 1) / (S - 1) < z.var(ddof=1) < chi2.ppf(0.9995, S - 1) / (S - 1), z
    detected = int(np.count_nonzero(~r["delay"]["bins_passed"][:, 2]))
    assert detected >= binom.ppf(0.0005, S, 0.95), detected


# ------------------------------------------------------------- the full calibration (slow, the default run)

#: Seeds of the false-alarm and gain runs, and of the delay and tilt runs.
SLOW_SEEDS, POWER_SEEDS = range(1000, 1200), range(2000, 2060)


@pytest.fixture(scope="module")
def default_run_calibration():
    """Both laws on the default run: 640 runs of 64 x 60 s (the gain needs none). Measured runtime on the
    shared 2-core machine: 305 s at load 3; 860 s at load 1-9 (random 430 + 249 s, deterministic 143 +
    37 s, the second figure the delay and tilt runs)."""
    out = {}
    for amplitudes in ("random", "deterministic"):
        a = cr.calibrate(SLOW_SEEDS, amplitudes, ("right", "gain"))
        b = cr.calibrate(POWER_SEEDS, amplitudes, ("delay", "tilt"))
        out[amplitudes] = {"right": a["right"], "gain": a["gain"], "delay": b["delay"], "tilt": b["tilt"]}
    return out


@pytest.mark.slow
@pytest.mark.parametrize("amplitudes", ["random", "deterministic"])
def test_false_alarm_rates_on_the_default_run(default_run_calibration, amplitudes):
    """200 seeds of the default run (rk4, 64 x 60 s; nu = 1583, 157 bins) per law: part of the 5-15 minute
    default_run_calibration.

    Random amplitudes (Gaussian): every check within the binomial 99.9 % band of its stated rate over
    200 seeds (0.27 %: at most 4; measured r.m.s. 0, level 1, bins 0); the r.m.s. and level z have
    mean 0 within 4 / sqrt(200) = 0.28 (measured +0.22, +0.14) and variance inside the chi2(199) 99.9 %
    band 0.70-1.36 (measured 0.97, 0.90); the bin fraction has mean 1 % within 4 SE (SE 0.078 % with
    the Hann correlation factor 1.94; measured 1.04-1.06 %). Deterministic amplitudes: the r.m.s. z is
    self-normalised and stays calibrated (variance 1.11, in the band: rate 2 Phi(-q / 1.05) = 0.30 %);
    the level z has variance 0.18 (below the band: its rate, 2 Phi(-3 / 0.43) = 3e-12, is bounded by
    1e-6 even at the band's upper 99.9 % limit of the variance); no Welch bin of the 31 400 fell outside
    its 99 % band. These are validation.DETERMINISTIC_AMPLITUDE_RATES.
    """
    from scipy.stats import norm

    R = default_run_calibration[amplitudes]["right"]
    S = R["rms_z"].shape[0]
    _check_counts(R, S, RATE, amplitudes)
    band = (chi2.ppf(0.0005, S - 1) / (S - 1), chi2.ppf(0.9995, S - 1) / (S - 1))
    rms_z, level_z, frac = R["rms_z"][:, 2], R["level_z"][:, 3], R["fraction"][:, 2]
    assert abs(rms_z.mean()) < 4 / math.sqrt(S) and band[0] < rms_z.var(ddof=1) < band[1]
    assert abs(level_z.mean()) < 4 / math.sqrt(S)
    M = int(R["compared_bins"][0])
    if amplitudes == "random":
        assert band[0] < level_z.var(ddof=1) < band[1]
        se = math.sqrt(0.01 * 0.99 * 1.94 / (S * M))
        assert abs(frac.mean() - 0.01) < 4 * se
        return
    rates = validation.DETERMINISTIC_AMPLITUDE_RATES
    v = rms_z.var(ddof=1)
    q = float(R["rms_limit"][0])
    lo_rate, hi_rate = (2 * norm.sf(q / math.sqrt(v * (S - 1) / chi2.ppf(p, S - 1))) for p in (0.9995, 0.0005))
    assert lo_rate <= rates["rms"] <= hi_rate, (lo_rate, rates["rms"], hi_rate)
    v_hi = level_z.var(ddof=1) * (S - 1) / chi2.ppf(0.0005, S - 1)  # the variance's upper 99.9 % limit
    assert level_z.var(ddof=1) < band[0]
    assert 2 * norm.sf((3 - abs(level_z.mean())) / math.sqrt(v_hi)) <= rates["log_ratio"]
    assert np.all(R["fraction"] == 0) and rates["psd_bins"] == 0.0  # 0 of S x M bins: rate < 2.2e-4 at 99.9 %


#: The stated power on the default run (rear output; n = 200 seeds for the gain, 60 for the delay and
#: the tilt): (law, error) -> {criterion: rate}. A rate of 1 is asserted as "at least 97 %" and a rate
#: of 0 as "at most 3 %" (the binomial 99.9 % quantiles of those rates), any other within the two-sided
#: 99.9 % binomial band of the rate. "run": any criterion of any channel failed.
POWER = {
    ("random", "gain"): {"rms": 0.685, "level": 1, "bins": 0.885, "run": 1},
    ("random", "delay"): {"rms": 0, "level": 0.95, "bins": 1, "run": 1},
    ("random", "tilt"): {"rms": 0, "level": 1, "bins": 0.63, "run": 1},
    ("deterministic", "gain"): {"rms": 1, "level": 1, "bins": 0, "run": 1},
    ("deterministic", "delay"): {"rms": 0.17, "level": 1, "bins": 1, "run": 1},
    ("deterministic", "tilt"): {"rms": 0, "level": 1, "bins": 0, "run": 1},
}


@pytest.mark.slow
@pytest.mark.parametrize("amplitudes, error", sorted(POWER))
def test_power_on_the_default_run(default_run_calibration, amplitudes, error):
    """Each criterion's detection rate of a stated small error (tests/calibration_runs.py) on the default
    run, against the stated POWER within binomial bounds; part of the 5-15 minute default_run_calibration.
    Measured (rear output, detected / seeds): random: gain r.m.s. 137/200, level 200/200, bins 177/200;
    delay r.m.s. 1/60, level 58/60, bins 60/60; tilt r.m.s. 0/60, level 60/60, bins 38/60.
    Deterministic: gain 200/200, 200/200, 0/200; delay 10/60, 60/60, 60/60; tilt 1/60, 60/60, 0/60.
    Every run failed (some criterion) under every error. The level z of a 2 % gain is expected at
    ln(1.0404) / 0.00395 = 10.0 (its sd for nu = 1583, 157 bins), measured 10.1."""
    V = default_run_calibration[amplitudes][error]
    n = V["rms_z"].shape[0]
    detected = {"rms": ~V["rms_passed"][:, 2], "level": ~V["level_passed"][:, 2], "bins": ~V["bins_passed"][:, 2],
                "run": ~V["passed"]}
    for criterion, rate in POWER[(amplitudes, error)].items():
        k = int(np.count_nonzero(detected[criterion]))
        if rate == 1:
            ok = k >= binom.ppf(0.0005, n, 0.97)
        elif rate == 0:
            ok = k <= binom.ppf(0.9995, n, 0.03)
        else:
            lo, hi = binomial_band(n, rate)
            ok = lo <= k <= hi
        assert ok, (amplitudes, error, criterion, k, n, rate)
