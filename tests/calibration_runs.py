"""Helpers of the calibration tests (tests/test_calibration.py, docs/calibration.md): ensembles of the
engine validated over many seeds, with the right model and with three stated small errors.

The errors (issue 17, item 2):

* ``gain``: every output 2 % too large in amplitude (C and D of the output rows times 1.02). For a
  linear model this is exactly the right run's mean squares and output PSDs times 1.02^2 (the
  inputs unchanged), so it is applied to the right run's statistics: no second run.
* ``delay``: the front wheelset reads the track one sample too far ahead (n_a + 1 samples for the
  wheelbase 2a = n_a dx): a delay 2a / V too long by dx / V (dt / 2 with rk4, 1/70 of the delay).
* ``tilt``: the track synthesised from the PSD times (f / f_c)^beta, f_c = sqrt(0.5 x 20) Hz the
  geometric centre of the 0.5-20 Hz bin check, beta = ln(1.05) / ln(20 / f_c): 5 % too much power
  at 20 Hz, 5 % too little at 0.5 Hz, unchanged at 3.16 Hz.

Each run is validated against the prediction of the right model (``validate`` of the right plan).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import time

import numpy as np

from simulator.analysis import validation
from simulator.engine.ensemble import run_ensemble
from simulator.engine.plan import plan_from_scenario
from simulator.scenario import load_scenario
from simulator.signals.spectra import WelchAccumulator
from simulator.track.psd import TrackPSD

GAIN = 1.02
TILT_AT_EDGES = 0.05
TILT_CENTRE_HZ = math.sqrt(0.5 * 20.0)
TILT_BETA = math.log(1 + TILT_AT_EDGES) / math.log(20.0 / TILT_CENTRE_HZ)
VARIANTS = ("right", "gain", "delay", "tilt")
#: Row order of the PSD statistics: the three frame accelerations, then eta_front, eta_rear.
CHANNELS = ("centre", "front", "rear", "eta_front", "eta_rear")


@dataclasses.dataclass(frozen=True)
class TiltedPSD(TrackPSD):
    """A PSD times (f / f_c)^beta at the speed V: S(Omega) (Omega V / (2 pi f_c))^beta."""

    base: TrackPSD
    speed: float
    beta: float = TILT_BETA
    f_c: float = TILT_CENTRE_HZ

    @property
    def name(self) -> str:
        return self.base.name

    @property
    def level(self) -> str:
        return self.base.level

    @property
    def convention(self) -> str:
        return self.base.convention

    def __call__(self, Omega):
        Omega = np.asarray(Omega, dtype=float)
        tilt = (np.maximum(Omega, 1e-300) * self.speed / (2 * math.pi * self.f_c)) ** self.beta
        return np.asarray(self.base(Omega), dtype=float) * tilt


def base_plan(seed: int, amplitudes: str, **changes):
    """The default scenario's plan (``bogie validate`` with no file: rk4, 64 x 60 s, 0-20 Hz)."""
    return plan_from_scenario(load_scenario(), seed=seed, amplitudes=amplitudes, **changes)


def wrong_plan(plan, variant: str):
    """The plan the engine runs for an error variant (``right`` and ``gain``: the plan itself)."""
    if variant in ("right", "gain"):
        return plan
    if variant == "delay":
        return dataclasses.replace(plan, n_a=plan.n_a + 1)
    if variant == "tilt":
        psd = TiltedPSD(plan.track.psd, plan.speed)
        return dataclasses.replace(plan, track=dataclasses.replace(
            plan.track, psd=psd, spectral=dataclasses.replace(plan.track.spectral, psd=psd)))
    raise ValueError(variant)


@contextlib.contextmanager
def cached_reference():
    """validate() with its reference PSD computed once per configuration (it does not depend on the
    seed nor on the amplitude law: E A_k^2 is the same): 0.4 s saved per validation."""
    real = validation.reference_psd
    cache = {}

    def ref(plan, freqs, nperseg, f_band=None, decimation=1):
        key = (plan.method, plan.dt, plan.speed, plan.n_record, freqs.size, nperseg, decimation,
               None if f_band is None else tuple(f_band), plan.track.psd.name)
        if key not in cache:
            cache[key] = real(plan, freqs, nperseg, f_band, decimation)
        return cache[key]

    validation.reference_psd = ref
    try:
        yield
    finally:
        validation.reference_psd = real


def run_statistics(plan, engine_plan=None):
    """(mean squares (N, 3), Welch (5, n_f), freqs, nperseg, segments, decimation) of one ensemble."""
    engine_plan = plan if engine_plan is None else engine_plan
    acc = WelchAccumulator.for_plan(engine_plan)
    r = run_ensemble(engine_plan, [acc])
    return r.mean_square, acc.mean_psd, acc.freqs, acc.nperseg, acc.segments, acc.decimation


def summarise(plan, ms, psd, freqs, nperseg, segments, decimation) -> dict:
    """The numbers of one validation against the right plan, per criterion and channel."""
    rep = validation.validate(plan, ms, freqs, psd, nperseg, segments, decimation=decimation)
    checks = [c.psd for c in rep.channels] + [chk for _, chk in rep.inputs]
    return {
        "rms_z": [(c.simulated - c.expected) / c.standard_error for c in rep.channels],
        "rms_z_predicted": [(c.simulated - c.predicted) / c.standard_error for c in rep.channels],
        "rms_limit": rep.channels[0].rms_limit,
        "rms_passed": [c.rms_passed for c in rep.channels],
        "rms_relative_se": [c.standard_error / c.expected for c in rep.channels],
        "level_z": [c.log_ratio_z for c in checks],
        "level_passed": [abs(c.log_ratio_z) <= c.z_limit for c in checks],
        "fraction": [c.fraction_outside for c in checks],
        "bins_passed": [c.fraction_outside <= c.allowed_fraction for c in checks],
        "compared_bins": checks[0].compared_bins, "nu": rep.nu,
        "passed": rep.passed,
    }


def calibrate(seeds, amplitudes: str, variants=VARIANTS, **changes) -> dict:
    """{variant: {statistic: array (n_seeds, ...)}} over ``seeds``, and the runtime [s]."""
    t0 = time.perf_counter()
    rows = {v: [] for v in variants}
    with cached_reference():
        for seed in seeds:
            plan = base_plan(seed, amplitudes, **changes)
            right = None
            for v in variants:
                if v in ("right", "gain"):
                    if right is None:
                        right = run_statistics(plan)
                    ms, psd, *rest = right
                    if v == "gain":
                        ms = ms * GAIN**2
                        psd = psd * np.array([GAIN**2] * 3 + [1.0, 1.0])[:, None]
                    rows[v].append(summarise(plan, ms, psd, *rest))
                else:
                    rows[v].append(summarise(plan, *run_statistics(plan, wrong_plan(plan, v))))
    out = {v: {k: np.array([r[k] for r in rs]) for k in rs[0]} for v, rs in rows.items()}
    out["runtime_s"] = time.perf_counter() - t0
    return out
