"""A negative test for every validation path (issue 17, item 3): each path fed wrong physics fails.

Paths covered before this file (not repeated here): the exact scheme on the spectral track with a
wrong delay (tests/test_validation.py::test_rear_input_advanced_is_rejected: the rear wheelset fed
ahead of the front one), scaled statistics (::test_scaled_accelerations_are_rejected), the other
PSD convention (::test_track_in_the_other_convention_is_rejected), and ``bogie validate RUN.h5`` on
edited files (tests/test_reliability.py, section 8). Here: the filter track, a measured track,
``rk4``, Monte-Carlo sweep points, the figures' Monte-Carlo markers, and ``bogie validate`` on the
command line (a fresh run and a run file), each with the time-domain model wrong against the
frequency-domain prediction of the right one.

The wrong model: the engine discretises the state space of the parameters with the primary
lateral stiffness k_y halved (3.5 MN/m instead of 7; still stable, V_c 263-269 km/h), while the
prediction and the reference stay the right model's. Eq. (18) over 0.5-20 Hz gives +12 to +48 %
r.m.s. at the points used here (150 and 200 km/h, k_x = 20 and 50 MN/m), and the PSD changes shape
(its peak moves), which the bin criterion sees most. Each test first computes, from the exact
expectations of the right and the wrong model (expected_mean_square, reference_psd) and the run's
own standard errors, how far beyond its limit the wrong run's statistic is expected to fall, in
standard deviations of that statistic, and asserts that for every output at least one criterion
is expected MARGIN_SD = 5 of them past its limit (so the run passes only if a draw lands 5 sigma
off: below 3e-7 for the level z and the bin count, and for the r.m.s. z, a Student t with
N - 1 >= 7 degrees of freedom here, below 0.2 %); then it asserts that the run fails. The margins,
as measured with the fixed seeds, are in each test's comment.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from simulator import Y32
from simulator.analysis import validation
from simulator.analysis.validation import run_and_validate, t_quantile
from simulator.engine.ensemble import expected_mean_square
from simulator.engine.plan import plan_run
from simulator.track.psd import get_psd

V200 = 200 / 3.6
PSD = get_psd(convention="paper")
#: The wrong physics: k_y times this in the time-domain model only.
WRONG_KY = 0.5
#: Standard deviations between the expected statistic of the wrong run and the acceptance limit.
MARGIN_SD = 5.0


def wrong_params(params):
    """The parameters of the wrong model."""
    return dataclasses.replace(params, k_y=WRONG_KY * params.k_y)


@pytest.fixture
def wrong_engine(monkeypatch):
    """The engine builds its model from the plan with k_y halved; everything else (prediction,
    reference, track, steady-state start) is the right plan's."""
    from simulator.engine import models

    real = models.build_model
    monkeypatch.setattr(models, "build_model",
                        lambda plan: real(dataclasses.replace(plan, params=wrong_params(plan.params))))


_WRONG_REFERENCES: dict = {}


def _references(plan, report, decimation, channel):
    """The right and the wrong model's exact references on the compared bins of one channel."""
    chk = report.channels[channel].psd
    lo, hi = report.psd_band_hz
    if id(report) not in _WRONG_REFERENCES:  # every channel at once, once per report
        wrong = dataclasses.replace(plan, params=wrong_params(plan.params))
        _WRONG_REFERENCES.clear()
        _WRONG_REFERENCES[id(report)] = validation.reference_psd(wrong, report.freqs, report.nperseg, (lo, hi),
                                                                 decimation)
    ref_w = _WRONG_REFERENCES[id(report)][channel]
    ref_r = report.reference[channel]
    inside = (report.freqs >= lo) & (report.freqs <= hi)
    keep = inside & (ref_r > 1e-3 * np.median(ref_r[inside][ref_r[inside] > 0]))
    assert keep.sum() == chk.compared_bins
    return ref_r[keep], ref_w[keep], chk


def level_z_shift(plan, report, decimation, channel):
    """Expected level z of the wrong model's run checked against the right one's reference: the mean log
    ratio of the two exact references over the compared bins, over the statistic's standard deviation."""
    ref_r, ref_w, chk = _references(plan, report, decimation, channel)
    sd = math.log1p(chk.detectable_level_error) / chk.z_limit  # sqrt(psi'(nu/2) (1 + 2 sum rho) / M)
    return float(np.mean(np.log(ref_w / ref_r))) / sd


def bin_fraction_shift(plan, report, decimation, channel):
    """(fraction outside - allowed) / sd expected for the wrong model's run: bin i is outside the band
    (lo, hi) with probability p_i = P(r_i X < lo) + P(r_i X > hi), X ~ chi2(nu) / nu, r_i = ref_wrong /
    ref_right; the fraction has mean mean(p_i) and variance sum p_i (1 - p_i) / M^2 times the Hann
    correlation factor 1 + 2 sum rho = 1.94 (tests/test_spectra.py)."""
    from scipy.stats import chi2

    from simulator.signals.spectra import HANN_BIN_CORRELATION

    ref_r, ref_w, chk = _references(plan, report, decimation, channel)
    r, nu = ref_w / ref_r, chk.nu
    lo, hi = chk.band
    p = chi2.cdf(lo / r * nu, nu) + chi2.sf(hi / r * nu, nu)
    M = p.size
    sd = math.sqrt(np.sum(p * (1 - p)) * (1 + 2 * sum(HANN_BIN_CORRELATION))) / M
    return (float(p.mean()) - chk.allowed_fraction) / max(sd, 1e-300)


def rms_z_shift(plan, rms_se):
    """Expected (rms_wrong - expected_right) / SE per output, SE the run's standard error."""
    wrong = dataclasses.replace(plan, params=wrong_params(plan.params))
    return (np.sqrt(expected_mean_square(wrong)) - np.sqrt(expected_mean_square(plan))) / rms_se


def margins(plan, report, decimation, rms_se=None):
    """Per output: (level z shift beyond its limit, bin fraction shift, r.m.s. shift beyond its limit), in
    standard deviations of each statistic (the r.m.s. one in standard errors; None without rms_se)."""
    rms = (np.abs(rms_z_shift(plan, rms_se)) - t_quantile(report.realisations)) if rms_se is not None \
        else [None] * len(report.channels)
    return [(abs(level_z_shift(plan, report, decimation, i)) - report.channels[i].psd.z_limit,
             bin_fraction_shift(plan, report, decimation, i), rms[i]) for i in range(len(report.channels))]


def assert_certain_failure(plan, wrong_report, acc, rms_se=None):
    """Every output is expected to fail one PSD criterion (or the r.m.s. one) by MARGIN_SD standard
    deviations of its statistic, and fails; so does the run."""
    for c, m in zip(wrong_report.channels, margins(plan, wrong_report, acc.decimation, rms_se)):
        assert max(x for x in m if x is not None) >= MARGIN_SD, (c.name, m)
        assert not c.passed, c
    assert not wrong_report.passed


# -------------------------------------------------------------------------------------- filter track

def _filter_plan():
    # 16 x 20 s on the ARMA track, exact scheme: nu = 93 per bin, 157 bins, level z sd 1.6 % in level.
    return plan_run(Y32, V200, PSD, method="exact", track_method="filter", duration=20.0, realisations=16, seed=11)


def test_filter_track_right_model_passes():
    # The positive control of the test below (fixed seed; each criterion's false-alarm rate <= 0.27 %).
    _, report, _ = run_and_validate(_filter_plan())
    assert report.passed, report.as_dict()


def test_filter_track_wrong_model_fails(wrong_engine):
    # Expected margins past the limits (level z, bin fraction) in standard deviations: centre (8.4,
    # 47), front (49, 30), rear (19, 18); measured: level z -11 / +52 / +22, 54-82 % of the bins
    # outside their 99 % band (5 % allowed). (The r.m.s., +14 to +24 %, is 5.3-9.1 SE off against a
    # limit of 3.6: not certain by the margin, so not asserted.)
    plan = _filter_plan()
    _, report, acc = run_and_validate(plan)
    assert_certain_failure(plan, report, acc)


# ------------------------------------------------------------------------------------- measured track

def _measured_plan(seed=4):
    """A measured profile on the run's own grid (no interpolation): one realisation of the exactly
    Gaussian spectral track (Rayleigh amplitudes, wavelengths 4 dx to 5 km) of the ORE spectrum, which
    the measured path validates against. 120 s: K = 29 Welch segments, nu = 55 per bin, 157 bins."""
    from simulator.track.measured import MeasuredProfile
    from simulator.track.synthesis import SpectralTrack, default_period, realisation_seeds

    # the filter track's plan has the measured one's grid and warm-up (7 / sigma_min: both start at rest)
    probe = plan_run(Y32, V200, PSD, method="exact", duration=120.0, realisations=1, track_method="filter")
    n = probe.n_samples + 8
    dx = probe.dx
    period = default_period(max(n * dx, 5000.0), Y32.a)
    track = SpectralTrack(PSD, period, (4 * dx, 5000.0), "random")
    eta = track.profile(realisation_seeds(seed, 1)[0], dx, n)
    profile = MeasuredProfile(dx * np.arange(n), eta, "synthetic measured profile")
    return plan_run(Y32, V200, PSD, method="exact", duration=120.0, realisations=1, track_method="measured",
                    measured=profile)


def test_measured_track_right_model_passes_its_psd_criteria():
    # One realisation: the r.m.s. criterion has no standard error (N = 1) and is not applicable on a
    # measured track, so the path's validation is its PSD criteria (positive control of the next test).
    plan = _measured_plan()
    _, report, _ = run_and_validate(plan)
    assert all(c.psd.passed for c in report.channels), report.as_dict()
    assert all(chk.passed for _, chk in report.inputs)
    assert all(c.rms_passed is None for c in report.channels)  # N = 1: no standard error
    assert report.passed


def test_measured_track_wrong_model_fails(wrong_engine):
    # One realisation, nu = 53, 159 bins. Expected margins (level z, bin fraction): centre (5.6, 40),
    # front (36, 24), rear (13, 18) standard deviations; measured level z -7.3 / +40 / +18, 53-80 % of
    # the bins outside (right model: 0.6 %, level z +1.4 to +1.6).
    plan = _measured_plan()
    _, report, acc = run_and_validate(plan)
    assert_certain_failure(plan, report, acc)
    assert all(chk.passed for _, chk in report.inputs)  # the track itself is right


# ------------------------------------------------------------------------------------------------ rk4

def _rk4_plan():
    return plan_run(Y32, V200, PSD, method="rk4", duration=20.0, realisations=8, seed=12)


def test_rk4_right_model_passes():
    _, report, _ = run_and_validate(_rk4_plan())
    assert report.passed, report.as_dict()


def test_rk4_wrong_model_fails(wrong_engine):
    # Spectral track (deterministic amplitudes), rk4, 8 x 20 s, nu = 46, 157 bins. Expected margins
    # (level z, bins, r.m.s.) in standard deviations past the limits: centre (4.9, 38, 19), front (33,
    # 23, 13), rear (12, 18, 27); measured: r.m.s. +13 to +22 % = 18-31 SE (limit t = 4.53), level z
    # -7.8 / +36 / +15, 50-80 % of the bins outside.
    plan = _rk4_plan()
    result, report, acc = run_and_validate(plan)
    assert_certain_failure(plan, report, acc)
    shift = rms_z_shift(plan, result.standard_error)
    assert np.all(np.abs(shift) >= t_quantile(plan.realisations) + MARGIN_SD), shift
    assert not any(c.rms_passed for c in report.channels)


# ------------------------------------------------------------------------- sweeps and figure markers

def point_checks(result, text, base_ky=None):
    """The r.m.s. criterion of validate at every Monte-Carlo point of a sweep, against the exact
    expectation of the point's discretised run (its plan with the sweep's common track period):
    (z, limit, expected-shift-if-wrong) per point and output."""
    from simulator.analysis.sweep import point_scenario, sweep_points
    from simulator.engine.plan import plan_from_scenario

    rows = []
    ms_all = result.mc_mean_square.reshape((-1,) + result.mc_mean_square.shape[-2:])
    for i, point in enumerate(sweep_points(result.axes)):
        plan = plan_from_scenario(point_scenario(text, point), period_m=result.period_m, outputs=None)
        rms, se, q, ok = validation.rms_criterion(ms_all[i], np.sqrt(expected_mean_square(plan)))
        rows.append(((rms - np.sqrt(expected_mean_square(plan))) / se, q, ok, rms_z_shift(plan, se)))
    return rows


def _sweep_scenario():
    from simulator.scenario import load_scenario

    # smoke-sweep (exact, 2 x 2 points k_x x speed) with 6 realisations of 4 s and an explicit step.
    return load_scenario("scenarios/smoke-sweep.toml").with_overrides(
        {"simulation.dt_s": 0.002, "simulation.warm_up_s": 1.0, "simulation.realisations": 32,
         "simulation.duration_s": 20.0})


def test_sweep_points_validate_and_fail_with_the_wrong_model(monkeypatch):
    # smoke-sweep's four points (k_x 20, 50 MN/m x 150, 200 km/h), exact, 32 x 20 s. Right model: every
    # point's r.m.s. within t(99.73 %) = 3.26 SE of its expectation (fixed seed 3; each of the 12 checks
    # has a false-alarm rate of 0.27 %; measured |z| <= 1.5). Wrong model (k_y halved): expected shifts
    # 15-163 SE (the smallest at k_x = 50 MN/m, 150 km/h: +12 % against an SE of 0.6 %), at least
    # 3.26 + 5, and every point fails. 16 x 4 s would leave 3.1 SE at that point: not certain.
    import dataclasses as dc

    from simulator.analysis import sweep

    s = _sweep_scenario()
    text = dc.replace(s, sweep={}).to_toml()
    right = sweep.run_sweep(s, monte_carlo=True)
    for z, q, ok, _ in point_checks(right, text):
        assert np.all(ok), (z, q)
    from simulator.engine import models

    real = models.build_model
    monkeypatch.setattr(models, "build_model",
                        lambda plan: real(dataclasses.replace(plan, params=wrong_params(plan.params))))
    wrong = sweep.run_sweep(s, monte_carlo=True)
    for z, q, ok, shift in point_checks(wrong, text):
        assert np.all(np.abs(shift) >= q + MARGIN_SD), (shift, q)
        assert not np.any(ok), z


def marker_checks(figs, r1, r2, mc_scenario):
    """Each Monte-Carlo marker against its figure's curve: |y - curve| <= q SE + |curve - expected|, the
    last term the exactly known gap between eq. (18) (the curve: continuous model, the scenario's band)
    and the expectation of the discretised run (the band its spectral track carries)."""
    from simulator.analysis.sweep import point_scenario, sweep_points
    from simulator.engine.plan import plan_from_scenario

    N = mc_scenario["simulation.realisations"]
    q = t_quantile(N)
    expected = {}
    for r in (r1, r2):
        text = dataclasses.replace(mc_scenario, sweep={}).to_toml()
        for point in sweep_points(r.axes):
            s = point_scenario(text, point)
            plan = plan_from_scenario(s, period_m=r.period_m, outputs=None)
            wrong = dataclasses.replace(plan, params=wrong_params(plan.params))
            expected[(s["vehicle.k_y"], s["speed_km_h"], s["vehicle.k_x"])] = (
                np.sqrt(expected_mean_square(plan)), np.sqrt(expected_mean_square(wrong)))
    out = []
    for key, fig in figs.items():
        for label, (x, y, se) in fig.monte_carlo.items():
            name = label.split(" (")[0]
            j = {"frame centre": 0, "above front wheelset": 1, "above rear wheelset": 2}[name]
            for xi, yi, si in zip(x, y, se):
                if key.startswith("fig06"):
                    k = (mc_scenario["vehicle.k_y"], round(xi * 3.6, 6), mc_scenario["vehicle.k_x"])
                else:
                    k = (mc_scenario["vehicle.k_y"], 200.0, xi)
                curve = fig.curves[name][int(np.argmin(np.abs(fig.x - xi)))]
                e, e_wrong = expected[k][0][j], expected[k][1][j]
                out.append((abs(yi - curve) <= q * si + abs(curve - e), (e_wrong - e) / si, q, abs(curve / e - 1)))
    return out


def test_figure_markers_agree_and_fail_with_the_wrong_model(monkeypatch):
    # The markers of Figs. 6 and 8 (k_y = 7 MN/m; 150 km/h; k_x = 20 and 50 MN/m at 200 km/h), rk4,
    # 32 realisations of 20 s, dt = 2 ms. Right model: every marker within t(99.73 %) = 3.26 SE of its
    # curve, plus the curve's exactly known gap to the discretised run's expectation (eq. (18) over
    # the scenario's band against the run's; measured below 3e-5, asserted below 0.5 %); measured |z| <= 2.2.
    # Wrong model (k_y halved): expected shifts 21-168 SE (at least 3.26 + 5) at the 9 markers, all fail.
    from simulator.analysis import figures
    from simulator.scenario import load_scenario

    s = load_scenario()
    mc = figures.monte_carlo_scenario(s, 32, 20.0, seed=5).with_overrides(
        {"simulation.warm_up_s": 0.5, "simulation.dt_s": 0.002})

    def markers():
        r1, r2 = figures.monte_carlo_sweeps(mc, speeds_km_h=(150.0,), k_x=(20e6, 50e6), k_y=(7e6,),
                                            kx_speeds_km_h=(200.0,))
        figs = {"fig06_rms_vs_speed": figures.fig6_rms_vs_speed(s, [150.0]),
                "fig08": figures.fig7_9_rms_vs_kx(s, 7e6, 200.0, [20e6, 50e6])}
        figures.add_monte_carlo(figs, r1, r2)
        return marker_checks(figs, r1, r2, mc)

    right = markers()
    assert len(right) == 9 and all(ok for ok, *_ in right), right
    assert all(gap < 5e-3 for *_, gap in right)
    from simulator.engine import models

    real = models.build_model
    monkeypatch.setattr(models, "build_model",
                        lambda plan: real(dataclasses.replace(plan, params=wrong_params(plan.params))))
    wrong = markers()
    assert not any(ok for ok, *_ in wrong), wrong
    assert all(abs(shift) >= q + MARGIN_SD for _, shift, q, _ in wrong), wrong


# ------------------------------------------------------------------------------- bogie validate (CLI)

def _cli(capsys, *argv):
    from simulator.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


#: The smoke scenario (rk4, seed 7) with 8 realisations of 8 s instead of 4 x 4 s: the smallest ensemble at
#: which every output is certain to fail (4 x 4 s leaves the rear output 4.96 sd past its limit).
SMOKE_8X8 = ("--realisations", "8", "--duration", "8")


def smoke_margins():
    """The smoke scenario run in process (with whatever engine is installed): the expected level z of the
    wrong model per output, and the run's report."""
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario

    plan = plan_from_scenario(load_scenario("scenarios/smoke.toml").with_overrides(
        {"simulation.realisations": 8, "simulation.duration_s": 8.0}))
    _, report, acc = run_and_validate(plan)
    return [max(x for x in m if x is not None) for m in margins(plan, report, acc.decimation)], report


def test_bogie_validate_fresh_run_of_the_wrong_model_fails(capsys, wrong_engine):
    # The smoke scenario (rk4, seed 7) at 8 x 8 s: nu = 31, 78 bins. With k_y halved the expected
    # margins (level z, bins, r.m.s.) are centre (1.4, 22, 6.9), front (18, 14, 4.1), rear (5.9, 12, 12)
    # standard deviations; measured level z -4.0 / +21 / +9.3, 49-76 % of the bins outside, r.m.s.
    # +14 to +24 % (10-18 SE, limit 4.53): exit 1, FAILED, passed false in the JSON.
    shifts, _ = smoke_margins()
    assert all(z >= MARGIN_SD for z in shifts), shifts
    code, out, _ = _cli(capsys, "validate", "scenarios/smoke.toml", *SMOKE_8X8, "--json", "--quiet")
    d = json.loads(out)
    assert code == 1 and d["passed"] is False
    assert all(abs(c["log_ratio_z"]) > 3 for c in d["outputs"].values()), d["outputs"]
    code, out, _ = _cli(capsys, "validate", "scenarios/smoke.toml", *SMOKE_8X8, "--quiet")
    assert code == 1 and out.rstrip().endswith("FAILED")


def test_bogie_validate_run_file_of_the_wrong_model_fails(capsys, tmp_path, monkeypatch):
    # A run file written by the wrong model is self-consistent (its statistics agree with its
    # histories): only the physics is wrong, and validate fails on it.
    from simulator.engine import models

    real = models.build_model
    monkeypatch.setattr(models, "build_model",
                        lambda plan: real(dataclasses.replace(plan, params=wrong_params(plan.params))))
    shifts, _ = smoke_margins()
    assert all(z >= MARGIN_SD for z in shifts), shifts
    out = tmp_path / "wrong.h5"
    assert _cli(capsys, "simulate", "scenarios/smoke.toml", *SMOKE_8X8, "--out", str(out), "--quiet")[0] == 0
    monkeypatch.undo()  # validate recomputes nothing with the engine, but be sure it is the right one
    code, text, _ = _cli(capsys, "validate", str(out), "--json")
    d = json.loads(text)
    assert code == 1 and d["passed"] is False and d["integrity_problems"] == []
    assert all(abs(c["log_ratio_z"]) > 3 for c in d["outputs"].values()), d["outputs"]
