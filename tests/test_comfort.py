"""Ride comfort of the coach (issue 26, items 4 and 5): Wz and a_YP95 predicted from the frequency domain
and simulated, ``bogie comfort``.

Independent references: ``bogie predict``'s r.m.s. (the PSD convention), the Wz of part 1's
``sperling_wz_from_psd`` on a dense grid, closed forms of a one-line spectrum (where the chi-square
approximation is exact and the order statistics have sums in closed form), part 1's batch weighting and
windowing, and the Monte-Carlo ensemble with its standard errors.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from simulator.analysis.comfort import (ComfortAccumulator, WindowDistribution, _autocovariance, _nodes,
                                        comfort_speed, digital_filter, exact_window_quantile, floor_points,
                                        floor_psd, floor_summary, power_gain, predict_floor, window_moments)
from simulator.analysis.validation import t_quantile
from simulator.cli import main
from simulator.errors import InputError
from simulator.scenario import apply_overrides, load_scenario

COACH = "coach-y32-200kmh"
SPEEDS = (160, 200, 250)
YAW_DAMPERS = (2.5e5, 0.0)


def _coach(*over):
    return apply_overrides(load_scenario(COACH), list(over))


# ----------------------------------------------------------------------------------------------- the PSD


@pytest.mark.parametrize("convention", ["paper", "one-sided"])
def test_the_floor_psd_integrates_to_the_square_of_predicts_rms(convention, capsys):
    # The PSD we weight is one-sided per Hz: its plain integral over the band (0-20 Hz) is the mean square
    # whose root `bogie predict` prints, in either convention of the track spectrum. Dense trapezoid
    # (1 mHz): measured 4e-12 relative, falling as h^2 (checked at 0.5 and 0.25 mHz); 1e-9 is far below a
    # factor 2 (one- vs two-sided), pi (the other convention) or 2 pi (per rad/s). And on the
    # quadrature nodes the prediction uses, the same number to rounding.
    assert main(["predict", COACH, "--convention", convention, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    s = _coach(f"track.convention={convention}")
    names = [n for _, n in floor_points(s.vehicle_model)]
    assert names == ["carbody_acceleration_front", "carbody_acceleration_centre", "carbody_acceleration_rear"]
    f = np.linspace(0.0, 20.0, 20001)
    G = floor_psd(s.vehicle_model, s.speed_m_s, s.psd(), f, names)
    rms = np.array([d["outputs"][n]["rms"] for n in names])
    np.testing.assert_allclose(np.trapezoid(G, f, axis=0), rms ** 2, rtol=1e-9)
    fq, w = _nodes(s.vehicle_model, s.speed_m_s, d["band_hz"])
    np.testing.assert_allclose(w @ floor_psd(s.vehicle_model, s.speed_m_s, s.psd(), fq, names), rms ** 2, rtol=1e-12)


def test_the_predicted_wz_is_part_1s_wz_of_the_spectrum():
    # Wz from the weighted mean square on the quadrature nodes against part 1's sperling_wz_from_psd, a
    # trapezoid of B_y^2 G on a 0.25 mHz grid (an independent path): measured 4e-15; 1e-9 as above.
    s = _coach()
    names = [n for _, n in floor_points(s.vehicle_model)]
    from simulator.signals.comfort import sperling_wz_from_psd

    f = np.linspace(0.0, 20.0, 80001)
    G = floor_psd(s.vehicle_model, s.speed_m_s, s.psd(), f, names)
    pred = predict_floor(s.vehicle_model, s.speed_m_s, s.psd(), (0.0, 20.0), names, 100, 0.01)
    for i, p in enumerate(pred):
        assert p.sperling_wz == pytest.approx(sperling_wz_from_psd(f, G[:, i]), rel=1e-9)
        assert p.mean_square == pytest.approx(np.trapezoid(G[:, i], f), rel=1e-9)


# ----------------------------------------------------------------------------------------------- distribution


def test_autocovariance_blocks_and_window_variance_against_direct_sums():
    # The block recurrence of R(k dt) against the direct cosine sum (rounding: measured 1e-15 of R(0)), and
    # Var[M] against the double sum (2/n^2) sum_i sum_j R(i - j)^2 written out (Isserlis), n = 300.
    rng = np.random.default_rng(3)
    f = np.sort(rng.uniform(0.0, 20.0, 400))
    w = rng.uniform(0.0, 0.05, 400)
    G = np.abs(rng.normal(size=(400, 2))) / (1 + f[:, None] ** 2)
    n, dt = 300, 0.0037
    R = _autocovariance(f, w, G, n, dt)
    direct = np.cos(2 * math.pi * np.outer(np.arange(n) * dt, f)) @ (w[:, None] * G)
    np.testing.assert_allclose(R, direct, rtol=0, atol=1e-13 * direct[0].max())
    mean, var = window_moments(f, w, G, n, dt)
    i = np.arange(n)
    lag = np.abs(i[:, None] - i[None, :])
    brute = 2.0 / n ** 2 * (direct[lag] ** 2).sum(axis=(0, 1))
    np.testing.assert_allclose(var, brute, rtol=1e-12)
    np.testing.assert_allclose(mean, direct[0], rtol=1e-14)


def test_one_spectral_line_is_exact_for_the_chi_square_and_its_order_statistics():
    # One line of power s2 at f0, windows of whole periods: R = s2 cos(2 pi f0 tau), Var[M] = s2^2, so
    # nu = 2 and M = s2 Exp(1) exactly (a Rayleigh amplitude): the Satterthwaite chi-square is then the
    # exact law. Its 95 % window r.m.s. is sqrt(s2 ln 20); the largest of m windows has
    # E = sqrt(s2) sum_k (-1)^(k+1) C(m, k) sqrt(pi) / (2 sqrt k) (expand 1 - (1 - e^-u^2)^m), the smallest
    # sqrt(s2 pi / (4 m)), one window sqrt(s2 pi) / 2. Tolerances: the quadratures' 1e-10 and the
    # rounding of the discrete sums (1e-12).
    s2, f0, n, dt = 0.0049, 1.25, 800, 0.01  # 8 s = 10 periods
    mean, var = window_moments(np.array([f0]), np.array([1.0]), np.array([[s2]]), n, dt)
    assert mean[0] == pytest.approx(s2, rel=1e-15) and var[0] == pytest.approx(s2 ** 2, rel=1e-12)
    d = WindowDistribution(mean[0], var[0], n * dt, n)
    assert d.dof == pytest.approx(2.0, rel=1e-12)
    assert d.quantile_rms(0.95) == pytest.approx(math.sqrt(s2 * math.log(20.0)), rel=1e-12)
    m = 12
    top = math.sqrt(s2) * sum((-1) ** (k + 1) * math.comb(m, k) * math.sqrt(math.pi) / (2 * math.sqrt(k))
                              for k in range(1, m + 1))
    assert d.expected_sample_percentile(m, 100.0) == pytest.approx(top, rel=1e-9)
    assert d.expected_sample_percentile(m, 0.0) == pytest.approx(math.sqrt(s2 * math.pi / (4 * m)), rel=1e-9)
    assert d.expected_sample_percentile(1) == pytest.approx(math.sqrt(s2 * math.pi) / 2, rel=1e-9)
    # numpy's "linear" 95th percentile of 12 values: 0.45 X_(11) + 0.55 X_(12) (h = 10.45), here against 1e5
    # sampled records (fixed seed; the SE of their mean is 0.08 %, 4e-3 is 5 SE)
    rec = np.sqrt(s2 * np.random.default_rng(1).exponential(size=(100_000, m)))
    sample = np.percentile(rec, 95, axis=1)
    assert sample.std() / math.sqrt(sample.size) / sample.mean() < 1e-3
    assert d.expected_sample_percentile(m) == pytest.approx(sample.mean(), rel=4e-3)
    # Five lines of power s2 with whole periods in 8 s: ten equal eigenvalues s2/2, M = (s2/2) chi2_10
    # exactly, which Imhof's inversion must reproduce (its truncation and panels: 1e-9 measured)
    from scipy.stats import chi2

    lines = np.array([1.0, 1.25, 1.5, 1.75, 2.0])
    q = exact_window_quantile(lines, np.ones(5), np.full(5, s2), 8.0, 0.95, dt)
    assert q == pytest.approx(math.sqrt(s2 / 2 * chi2.ppf(0.95, 10)), rel=1e-8)
    mean, var = window_moments(lines, np.ones(5), np.full((5, 1), s2), n, dt)
    assert WindowDistribution(mean[0], var[0], 8.0, n).quantile_rms(0.95) == pytest.approx(q, rel=1e-8)


def test_the_chi_square_approximation_error_on_the_coach():
    # The Satterthwaite 95 % window r.m.s. against the exact Gaussian one (Imhof), W_d-weighted floor
    # acceleration of the coach at 200 km/h, 5 s windows resampled at 10 ms for both: measured -0.28 %,
    # -0.27 %, -0.12 % (front, centre, rear; the chi-square is a little light in its upper tail). 0.5 %
    # guards the statement "within 0.3 %" of the docs with margin for the quadratures (1e-7).
    s = _coach()
    names = [n for _, n in floor_points(s.vehicle_model)]
    from simulator.engine.plan import plan_from_scenario

    plan = plan_from_scenario(s.with_overrides({"simulation.outputs": names, "simulation.realisations": 1}))
    f, w = _nodes(s.vehicle_model, plan.speed, plan.effective_band_hz)
    Gw = power_gain("wd")(f)[:, None] * floor_psd(s.vehicle_model, plan.speed, plan.psd, f, plan.outputs)
    mean, var = window_moments(f, w, Gw, 500, 0.01)
    for j in range(3):
        approx = WindowDistribution(mean[j], var[j], 5.0, 500).quantile_rms(0.95)
        exact = exact_window_quantile(f, w, Gw[:, j], 5.0, 0.95, 0.01)
        assert abs(approx / exact - 1) < 5e-3, (j, approx, exact)
        assert approx < exact


# ----------------------------------------------------------------------------------------------- streaming


class _Plan:
    def __init__(self, dt, names, n_record, realisations):
        from types import SimpleNamespace

        self.dt, self.n_record, self.realisations = dt, n_record, realisations
        self.outputs = tuple(SimpleNamespace(name=n) for n in names)


class _Chunk:
    def __init__(self, realisations, step0, outputs):
        self.realisations, self.step0, self.outputs = realisations, step0, outputs


def test_the_streaming_weighting_equals_part_1s_batch_filter_and_windows():
    # Two blocks of realisations streamed in chunks of uneven length (filter states carried across them):
    # the window mean squares equal part 1's apply_weighting on the whole record, the settling dropped,
    # then wd_rms_windows; to rounding (1e-12).
    from simulator.signals.comfort import apply_weighting, wd_rms_windows

    fs, n_w, m, settle = 500.0, 500, 4, 137
    n = settle + n_w * m + 61  # a tail after the last window is ignored
    rng = np.random.default_rng(7)
    x = rng.normal(size=(5, 3, n))
    acc = ComfortAccumulator(_Plan(1 / fs, ["a", "b", "c"], n, 5), ["c", "a"], n_w, m, settle)
    for rows in (range(0, 3), range(3, 5)):
        edges = [0, 100, 101, 1333, 2000, n]
        for a, b in zip(edges[:-1], edges[1:]):
            acc.accept(_Chunk(rows, a, x[rows.start:rows.stop, :, a:b]))
        acc.end_block(None)
    for i, key in enumerate(("sperling", "wd")):
        y = apply_weighting(digital_filter(key, fs), x[:, [2, 0], :])[..., settle:]
        ref = wd_rms_windows(y, fs, n_w / fs) ** 2
        np.testing.assert_allclose(acc.window_mean_square[i], ref, rtol=1e-12)


# ----------------------------------------------------------------------------------------------- Monte Carlo


@pytest.fixture(scope="module")
def gaussian_runs():
    # 32 realisations x 60 s (12 windows of 5 s) of the linear coach on a Gaussian track (random amplitudes:
    # the process the prediction is for), seed 1, at 160/200/250 km/h with and without yaw dampers.
    out = {}
    for c_yd in YAW_DAMPERS:
        s = _coach(f"c_yd={c_yd}", "track.amplitudes=random", "simulation.realisations=32",
                   "simulation.duration_s=60")
        for v in SPEEDS:
            out[(c_yd, v)] = comfort_speed(s, v / 3.6, keep_raw=True)
    return out


FIELDS = ("sperling_wz", "sperling_weighted_rms_m_s2", "wd_weighted_rms_m_s2", "a_yp95_m_s2")


@pytest.mark.parametrize("c_yd", YAW_DAMPERS)
@pytest.mark.parametrize("speed", SPEEDS)
def test_simulated_comfort_agrees_with_its_prediction(gaussian_runs, speed, c_yd):
    # Every floor point: the ensemble's weighted mean squares (hence the r.m.s. and Wz) and its mean a_YP95
    # within q standard errors of the prediction, q the two-sided 99.73 % Student t quantile for 32
    # realisations (3.26; false-alarm rate 0.27 % per z, as simulator.analysis.validation's r.m.s. check;
    # with this seed all 54 |z| < 1.5). The mean square's expectation is exact; a_YP95's prediction assumes
    # independent windows and the chi-square law (whose error, 0.3 % of the 95 % quantile, is a fifth of
    # a_YP95's 1.0-1.8 % standard error here).
    p = gaussian_runs[(c_yd, speed)]
    q = t_quantile(p.realisations)
    assert p.windows == 12 and p.realisations == 32 and p.dt < 1 / 200
    for key, c in p.floor.items():
        for field in FIELDS:
            z = c[field]["z"]
            assert z is not None and abs(z) < q, (key, field, c[field])
            lo, hi = c[field]["ci95"]
            assert lo < c[field]["simulated"] < hi
        # the z of Wz is that of the Sperling mean square (Wz is a monotone image of it)
        assert c["sperling_wz"]["z"] == c["sperling_weighted_rms_m_s2"]["z"]


@pytest.mark.parametrize("c_yd", YAW_DAMPERS)
@pytest.mark.parametrize("speed", SPEEDS)
def test_a_five_percent_gain_error_fails_the_comparison(gaussian_runs, speed, c_yd):
    # The same realisations with their accelerations 5 % too large: the mean squares 10.25 % too large
    # against their 1.35-2.5 % standard errors (measured), expected z 4-7.5; a_YP95 5 % too large against its
    # 1.0-1.8 %. At every floor point of every combination some index is then beyond q (measured: the
    # weakest is the centre at 250 km/h without yaw dampers, z = 3.09 for Wz and 3.52 for the W_d r.m.s.),
    # and the front and rear Wz, whose standard errors are the smallest, fail everywhere (z >= 3.6).
    p = gaussian_runs[(c_yd, speed)]
    q = t_quantile(p.realisations)
    for key, c in p.floor.items():
        r = p.raw[key]
        bad = floor_summary(r["sperling_mean_square"], r["wd_window_mean_square"], p.predictions[key], gain=1.05)
        assert max(bad[f]["z"] for f in FIELDS) > q, (key, {f: bad[f]["z"] for f in FIELDS})
        if key != "centre":
            assert bad["sperling_wz"]["z"] > q, (key, bad["sperling_wz"])
        # and the unscaled summary is what the run reported
        same = floor_summary(r["sperling_mean_square"], r["wd_window_mean_square"], p.predictions[key])
        assert same["a_yp95_m_s2"] == c["a_yp95_m_s2"]


@pytest.mark.parametrize("c_yd", YAW_DAMPERS)
def test_the_default_track_agrees_in_the_mean_squares(c_yd):
    # The default track (deterministic amplitudes, random phases) is not Gaussian, but the expectation of
    # every mean square is the same: Wz and both weighted r.m.s. within q standard errors (16 x 30 s at
    # 200 km/h; standard errors 0.5-1 % in the r.m.s., measured). Its a_YP95 is compared in the docs, not here: the
    # prediction is for a Gaussian process.
    s = _coach(f"c_yd={c_yd}", "simulation.realisations=16", "simulation.duration_s=30")
    p = comfort_speed(s, 200 / 3.6)
    q = t_quantile(16)
    for key, c in p.floor.items():
        for field in FIELDS[:3]:
            assert abs(c[field]["z"]) < q, (key, field, c[field])


# ----------------------------------------------------------------------------------------------- the command


def test_comfort_json_shape(capsys, tmp_path):
    out, fig = tmp_path / "c.h5", tmp_path / "c.png"
    assert main(["comfort", COACH, "--speeds", "200:250:50", "--realisations", "4", "--duration", "10",
                 "--json", "--quiet", "--out", str(out), "--plot", str(fig)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) >= {"points", "conventions", "settings", "vehicle", "model"}
    assert d["vehicle"] == "coach-y32" and d["model"] == "linear"
    assert [p["speed_km_h"] for p in d["points"]] == [200.0, 250.0]
    for p in d["points"]:
        assert p["stable"] and p["windows"] == 2 and p["realisations"] == 4
        assert set(p["floor"]) == {"front", "centre", "rear"}
        for c in p["floor"].values():
            for field in FIELDS:
                v = c[field]
                assert set(v) >= {"predicted", "simulated", "ci95"}
                assert v["predicted"] > 0 and v["simulated"] > 0 and len(v["ci95"]) == 2
    assert d["out"] == [str(out), str(fig)] and out.exists() and fig.stat().st_size > 0
    import h5py

    with h5py.File(out, "r") as f:
        assert f.attrs["format"] == "bogie-hunting-comfort" and f.attrs["complete"]
        assert f["sperling_wz/simulated"].shape == (2, 3) and f["a_yp95/ci95"].shape == (2, 3, 2)
        assert f["point_000/wd_window_rms"].shape == (4, 3, 2)
        np.testing.assert_allclose(f["sperling_wz/predicted"][0],
                                   [d["points"][0]["floor"][k]["sperling_wz"]["predicted"]
                                    for k in ("front", "centre", "rear")], rtol=1e-15)
        np.testing.assert_allclose(f["point_001/a_p95"][...].mean(axis=0),
                                   [d["points"][1]["floor"][k]["a_yp95_m_s2"]["simulated"]
                                    for k in ("front", "centre", "rear")], rtol=1e-12)


@pytest.mark.parametrize("argv, match", [
    (["comfort", "--speeds", "200:200:10"], "no carbody floor points"),  # the default y32-bogie
    (["comfort", COACH, "--speeds", "200:200:10", "--window", "10", "--duration", "8"], "longer than the record"),
    (["comfort", COACH, "--speeds", "20:20:10", "--method", "exact", "--dt", "0.01", "--duration", "6"],
     "needs more than 200 Hz"),
])
def test_bad_input_is_one_line_exit_2(argv, match, capsys):
    assert main(argv + ["--realisations", "2", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


def test_the_api_refuses_a_vehicle_without_carbody():
    with pytest.raises(InputError, match="no carbody floor points"):
        floor_points(load_scenario(None).vehicle_model)


def test_nonlinear_contact_has_no_prediction(capsys):
    assert main(["comfort", COACH, "--speeds", "200:200:10", "--nonlinear", "--realisations", "2", "--duration",
                 "5", "--warm-up", "1", "--json", "--quiet"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["model"] == "nonlinear contact"
    c = d["points"][0]["floor"]["front"]
    assert all(c[f]["predicted"] is None and c[f]["simulated"] > 0 for f in FIELDS)


def test_a_sweep_gives_each_point_s_comfort(capsys):
    # bogie sweep --comfort: one row per point, each that point's bogie comfort (the same numbers as
    # the command at that point's parameters, which the tests above check against the prediction)
    from simulator.cli import main

    argv = ["--set", "simulation.realisations=2", "--set", "simulation.duration_s=10", "--json", "--quiet"]
    assert main(["sweep", "coach-y32-yaw-damper-sweep", "--sweep", "c_yd=[0, 250e3]", "--comfort", *argv]) == 0
    rows = json.loads(capsys.readouterr().out)["comfort"]
    assert [r["overrides"] for r in rows] == [{"vehicle.c_yd": 0.0}, {"vehicle.c_yd": 250e3}]
    assert main(["comfort", "coach-y32-yaw-damper-sweep", "--speeds", "200:200:10", "--set", "c_yd=0", *argv]) == 0
    one = json.loads(capsys.readouterr().out)["points"][0]
    assert rows[0]["floor"] == one["floor"]
    # the yaw dampers lower the predicted Wz at the floor's centre (README: 1.80 -> 1.57 at 205 km/h)
    assert rows[1]["floor"]["centre"]["sperling_wz"]["predicted"] < rows[0]["floor"]["centre"]["sperling_wz"]["predicted"]
    # a vehicle without a carbody is refused before any run
    assert main(["sweep", "smoke-sweep", "--comfort", "--quiet"]) == 2
    assert "no carbody floor points" in capsys.readouterr().err
