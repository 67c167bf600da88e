"""Cross-validation of an ensemble against the frequency-domain solution.

Three criteria per output (by default the three frame accelerations; any
output of :mod:`simulator.model.outputs` the run computed), each with a stated
false-alarm rate:

1. **r.m.s.**: the ensemble r.m.s. against the expectation of eq. (18) for the
   run (same band; the discrete scheme's response), within q standard errors,
   q the two-sided 99.73 % quantile of Student's t with N - 1 degrees of
   freedom (3 for large N). False-alarm rate 0.27 %.
2. **PSD bins**: the ensemble-mean Welch PSD against the window-smoothed
   reference, bin by bin in 0.5-20 Hz (within the run's band), with the
   chi-square band of nu = 36 K^2 / (19 K - 1) x N degrees of freedom; at most
   5 % of the bins may fall outside the 99 % band. Under the null hypothesis
   about 1 % do; neighbouring bins are correlated, so the false-alarm rate is
   not a binomial tail; as one (:func:`false_alarm_bins`, reported as
   ``psd_bins_if_independent``) it is 2e-4 for the 157 bins of the default run but
   0.1-0.8 % for the 40-113 bins of short records (docs/calibration.md measures the rate).
3. **PSD level**: the bias-corrected mean log ratio over those bins, as a z-score
   whose variance accounts for the correlation of neighbouring Hann bins;
   ``|z| <= 3``. False-alarm rate 0.27 %.

The stated rates are exact for a Gaussian track (random amplitudes, the filter
track). With deterministic amplitudes (the default) the process is not Gaussian;
the rates measured there (:data:`DETERMINISTIC_AMPLITUDE_RATES`, docs/calibration.md)
are reported beside the stated ones, not used to recalibrate the thresholds: they
belong to one run configuration, and are at or below the stated ones.

Bins where the reference is negligible (below 1e-3 of its median: the
geometric-filter notches and the band edges) are excluded and reported. The
inputs eta_front and eta_rear are checked with criteria 2 and 3 as well.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator.signals.spectra import PSDCheck, compare_psd, plan_inputs, window_smoothed
from simulator.engine.ensemble import expected_mean_square, input_geometry
from simulator.engine.plan import RunPlan

#: Band of the bin-by-bin PSD comparison [Hz] (issue: 0.5-20 Hz).
PSD_CHECK_BAND_HZ = (0.5, 20.0)
#: Two-sided tail probability equivalent to 3 sigma.
THREE_SIGMA_TAIL = 2 * 0.5 * math.erfc(3 / math.sqrt(2))
#: False-alarm rates per check measured with deterministic amplitudes (the default spectral track,
#: whose process is not Gaussian: the stated rates are exact for random amplitudes and the filter
#: track) on the default run (rk4, 64 x 60 s), 200 seeds, docs/calibration.md: no check failed; the
#: r.m.s. z has variance 1.11 (rate 2 Phi(-q / 1.05) = 0.3 %), the level z 0.18 (2 Phi(-3 / 0.43) =
#: 3e-12, given as its bound 1e-6), and no Welch bin of 31 400 fell outside its 99 % band.
DETERMINISTIC_AMPLITUDE_RATES = {"rms": 3e-3, "log_ratio": 1e-6, "psd_bins": 0.0}


def t_quantile(n: int) -> float:
    """Two-sided 99.73 % quantile of Student's t with n - 1 dof (3.0 for n -> inf)."""
    from scipy.stats import t

    if n < 2:
        return math.inf
    return float(t.ppf(1 - THREE_SIGMA_TAIL / 2, n - 1))


def false_alarm_bins(M: int, p: float = 0.01, allowed: float = 0.05) -> float:
    """Binomial tail P(more than allowed * M of M independent bins outside) [-]."""
    from scipy.stats import binom

    return float(binom.sf(math.floor(allowed * M), M, p))


def rms_criterion(mean_square: np.ndarray, expected: np.ndarray):
    """Criterion 1 on per-realisation mean squares (N, n_y) against the expected r.m.s. (n_y,).

    Returns (rms, standard error, limit q, passed): passed where ``|rms - expected| <= q SE``, q =
    :func:`t_quantile` (N); False where the standard error is not finite. With one realisation (a
    measured track) there is no standard error: :func:`validate` then reports the criterion as not
    applicable (``rms_passed`` None) and lets the PSD criteria decide.
    """
    from simulator.engine.ensemble import ensemble_statistics

    rms, se = ensemble_statistics(mean_square)
    q = t_quantile(np.shape(mean_square)[0])
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(se) & (np.abs(rms - np.asarray(expected, dtype=float)) <= q * se)
    return rms, se, q, ok


#: The largest relative difference between a run's exact expected r.m.s. (its discrete scheme and the
#: track's harmonics) and eq. (18)'s frequency-domain r.m.s. that a validation accepts. The automatic step
#: keeps it under 1e-4 (measured: 3e-6 at 200 km/h, 3e-5 at 250, 9e-5 on a filter track); near V_c the
#: response's peak narrows below the harmonics' spacing and they part (258 km/h, V_c = 258.85: 4.2 % with
#: a 20 s record, 0.15 % with 100 s, < 5e-5 with 400 s; a smaller step changes nothing): the ensemble
#: then validates the discretised run, not eq. (18), and the validation fails saying so.
MODEL_TOLERANCE = 0.01


@dataclasses.dataclass(frozen=True)
class ChannelCheck:
    """The validation of one output."""

    name: str
    unit: str
    simulated: float
    standard_error: float
    predicted: float
    expected: float
    relative_error: float
    rms_limit: float
    rms_passed: bool | None  # None: not applicable (one realisation, no standard error)
    psd: PSDCheck | None
    detectable_rms_error: float

    @property
    def model_error(self) -> float:
        """expected / predicted - 1: the discretised run's exact r.m.s. against eq. (18)'s."""
        return self.expected / self.predicted - 1.0 if self.predicted else math.nan

    @property
    def model_passed(self) -> bool:
        """Whether the run's discrete expectation is eq. (18)'s to :data:`MODEL_TOLERANCE` (issue 28: near
        V_c they part, and an ensemble that matches the former says nothing of the latter)."""
        return bool(abs(self.model_error) <= MODEL_TOLERANCE) or self.expected == self.predicted

    @property
    def passed(self) -> bool:
        return self.rms_passed is not False and (self.psd is None or self.psd.passed) and self.model_passed


@dataclasses.dataclass(frozen=True)
class ValidationReport:
    """Every number of a validation; ``passed`` when every criterion holds."""

    channels: tuple[ChannelCheck, ...]
    inputs: tuple[tuple[str, PSDCheck], ...]
    realisations: int
    convention: str
    band_hz: tuple[float, float]
    psd_band_hz: tuple[float, float]
    nperseg: int
    segments: int
    nu: float
    freqs: np.ndarray
    estimate: np.ndarray
    reference: np.ndarray
    #: The spectral track's amplitude law ("deterministic" or "random"); None for the filter and measured tracks.
    amplitudes: str | None = None

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.channels) and all(chk.passed for _, chk in self.inputs)

    def false_alarm_rates(self) -> dict:
        """The stated false-alarm rate per check and, for deterministic amplitudes, the measured ones."""
        d = {"rms": THREE_SIGMA_TAIL, "log_ratio": THREE_SIGMA_TAIL,
             "psd_bins_if_independent": {c.name: false_alarm_bins(c.psd.compared_bins)
                                         for c in self.channels if c.psd is not None},
             "amplitudes": self.amplitudes, "stated_rates_exact": self.amplitudes != "deterministic"}
        if self.amplitudes == "deterministic":
            d["measured_deterministic_amplitudes"] = {
                **DETERMINISTIC_AMPLITUDE_RATES,
                "measured_on": "the default run (rk4, 64 x 60 s), 200 seeds; docs/calibration.md"}
        return d

    def as_dict(self) -> dict:
        """The JSON shape of ``bogie validate --json`` (that of ``simulate --json`` extended)."""
        def psd_dict(chk: PSDCheck | None):
            if chk is None:
                return None
            return {"band_fraction_outside": chk.fraction_outside, "allowed_fraction": chk.allowed_fraction,
                    "log_ratio_z": chk.log_ratio_z, "z_limit": chk.z_limit, "compared_bins": chk.compared_bins,
                    "excluded_bins": chk.excluded_bins,
                    "excluded_frequencies_hz": [float(f) for f in chk.excluded_frequencies],
                    "detectable_level_error": chk.detectable_level_error, "passed": chk.passed}

        rms, outputs = {}, {}
        for c in self.channels:
            d = {"simulated": c.simulated, "standard_error": c.standard_error, "predicted": c.predicted,
                 "expected": c.expected, "relative_error": c.relative_error,
                 "rms_limit_standard_errors": c.rms_limit, "rms_passed": c.rms_passed,
                 "expected_vs_predicted": c.model_error, "model_passed": c.model_passed,
                 "detectable_rms_error": c.detectable_rms_error, "passed": c.passed}
            p = psd_dict(c.psd) or {}
            d.update({"band_fraction_outside": p.get("band_fraction_outside"),
                      "log_ratio_z": p.get("log_ratio_z"), "psd": p or None})
            outputs[c.name] = {"unit": c.unit, **d}
            if c.name.startswith("frame_acceleration_"):
                rms[c.name.removeprefix("frame_acceleration_")] = d
        return {
            "passed": self.passed, "realisations": self.realisations, "convention": self.convention,
            "band_hz": list(self.band_hz), "psd_check_band_hz": list(self.psd_band_hz),
            "welch": {"window": "hann", "overlap": 0.5, "nperseg": self.nperseg, "segments": self.segments,
                      "nu": self.nu},
            "rms_acceleration_m_s2": rms,
            "outputs": outputs,
            "inputs": {name: psd_dict(chk) for name, chk in self.inputs},
            "false_alarm_rates": self.false_alarm_rates(),
            "model_tolerance": MODEL_TOLERANCE,
        }


def reference_psd(plan: RunPlan, freqs: np.ndarray, nperseg: int, f_band=None, decimation: int = 1) -> np.ndarray:
    """Expected Welch PSD (n_y + n_in, n_f) of the run's outputs, then its inputs (eta_front, eta_rear, or a
    vehicle's ``eta_<wheelset>``: each the track's own PSD).

    The discrete scheme's acceleration response times the track's one-sided
    PSD per Hz in the run's convention, restricted to the band the track
    contains, through the decimating FIR (its power gain and first aliases,
    :func:`~simulator.signals.spectra.decimated_reference`) when the estimate was
    made at 1 / (``decimation`` dt), smoothed by the Hann spectral window. Only
    bins inside ``f_band`` [Hz] are computed (NaN elsewhere): the smoothing
    evaluates the response at ~800 frequencies per bin.
    """
    from simulator.engine.integrators import discrete_response
    from simulator.signals.decimation import StreamingFIRDecimator
    from simulator.signals.spectra import decimated_reference

    ss = plan.state_space
    fs = 1.0 / plan.dt
    q = int(decimation)
    fir = StreamingFIRDecimator(q)

    def gain(f):
        return fir.power_gain(f, fs)
    n_y = len(plan.outputs)
    spec = plan.track.spectral
    if spec is not None:
        k_lo, k_hi = spec.k_range
        dW = 2 * math.pi / spec.period_m
        f_lo = plan.speed * (k_lo - 0.5) * dW / (2 * math.pi)
        f_hi = plan.speed * (k_hi + 0.5) * dW / (2 * math.pi)
    else:
        f_lo, f_hi = 0.0, math.inf

    def track(f):
        return np.where((f >= f_lo) & (f <= f_hi), plan.psd.one_sided_per_hz(f, plan.speed), 0.0)

    def acc(f):
        Hd = discrete_response(ss, plan.dt, plan.method, f, input_geometry(plan))
        return track(f)[:, None] * np.abs(Hd) ** 2

    acc_d, track_d = decimated_reference(acc, fs, q, gain), decimated_reference(track, fs, q, gain)
    out = np.full((n_y + len(plan_inputs(plan)), freqs.size), np.nan)
    sel = np.ones(freqs.size, bool) if f_band is None else (freqs >= f_band[0]) & (freqs <= f_band[1])
    idx = np.nonzero(sel)[0]
    for part in np.array_split(idx, max(1, idx.size // 64)):  # bounded memory
        out[:n_y, part] = window_smoothed(acc_d, freqs[part], fs / q, nperseg).T
        out[n_y:, part] = window_smoothed(track_d, freqs[part], fs / q, nperseg)
    return out


def validate(plan: RunPlan, mean_square: np.ndarray, freqs: np.ndarray, welch_mean: np.ndarray,
             nperseg: int, segments: int, predicted: np.ndarray | None = None,
             decimation: int = 1) -> ValidationReport:
    """Validate an ensemble's statistics against the frequency-domain solution.

    Parameters
    ----------
    plan : RunPlan
        The run's plan (band, step, track, outputs).
    mean_square : ndarray (N, n_y)
        Per-realisation band mean squares of the plan's outputs [unit^2].
    freqs : ndarray (n_f,)
        Welch bin frequencies [Hz].
    welch_mean : ndarray (n_y + n_in, n_f)
        Ensemble-mean one-sided PSDs per Hz of the outputs, then the inputs (``plan.input_names``).
    nperseg, segments : int
        Welch segment length and segments per realisation.
    predicted : ndarray (n_y,), optional
        Frequency-domain r.m.s. (computed when omitted).
    decimation : int
        The Welch estimate was made at 1 / (decimation dt) after the decimating FIR.
    """
    from simulator.signals.spectra import hann_edof
    from simulator.engine.ensemble import predicted_rms

    ms = np.asarray(mean_square, dtype=float)
    N = ms.shape[0]
    n_y, n_in = len(plan.outputs), len(plan_inputs(plan))
    if ms.ndim != 2 or ms.shape[1] != n_y or np.shape(welch_mean)[0] != n_y + n_in:
        from simulator.errors import InputError

        raise InputError(f"validation of {n_y} outputs needs mean squares (N, {n_y}) and Welch PSDs "
                         f"({n_y + n_in}, n_f); got {ms.shape} and {np.shape(welch_mean)}")
    if predicted is None:
        predicted = predicted_rms(plan)
    expected = np.sqrt(expected_mean_square(plan))
    rms, se, q, rms_ok = rms_criterion(ms, expected)
    nu = float(hann_edof(segments) * N)
    lo = max(PSD_CHECK_BAND_HZ[0], plan.effective_band_hz[0])
    hi = min(PSD_CHECK_BAND_HZ[1], plan.effective_band_hz[1])
    ref = reference_psd(plan, freqs, nperseg, (lo, hi), decimation)
    channels = []
    for i, out in enumerate(plan.outputs):
        chk = compare_psd(freqs, welch_mean[i], ref[i], nu, (lo, hi))
        ok = bool(rms_ok[i]) if N >= 2 else None
        channels.append(ChannelCheck(
            name=out.name, unit=out.unit, simulated=float(rms[i]), standard_error=float(se[i]),
            predicted=float(predicted[i]),
            expected=float(expected[i]), relative_error=float(rms[i] / predicted[i] - 1.0), rms_limit=q,
            rms_passed=ok, psd=chk,
            # an error of (q + 1) SE is detected with probability ~84 %
            detectable_rms_error=float((q + 1) * se[i] / expected[i])))
    inputs = tuple((name, compare_psd(freqs, welch_mean[n_y + j], ref[n_y + j], nu, (lo, hi)))
                   for j, name in enumerate(plan_inputs(plan)))
    return ValidationReport(tuple(channels), inputs, N, plan.psd.convention, plan.effective_band_hz,
                            (lo, hi), nperseg, segments, nu, freqs, welch_mean, ref,
                            plan.track.amplitudes if plan.track.spectral is not None else None)


def run_and_validate(plan: RunPlan, consumers=(), **run_kwargs):
    """Run an ensemble with a Welch accumulator and validate it: (EnsembleResult, report, welch)."""
    from simulator.signals.spectra import WelchAccumulator
    from simulator.engine.ensemble import run_ensemble

    acc = WelchAccumulator.for_plan(plan)
    result = run_ensemble(plan, [acc, *consumers], **run_kwargs)
    report = validate(plan, result.mean_square, acc.freqs, acc.mean_psd, acc.nperseg, acc.segments,
                      predicted=result.predicted, decimation=acc.decimation)
    return result, report, acc
