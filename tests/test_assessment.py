"""Running-stability assessment (bogie assess): the sliding r.m.s., the band-pass, the limits,
the linear model's stationary value, the nonlinear f0, files and bad input."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest

from simulator import Y32
from simulator.errors import InputError
from simulator.signals.bandpass import BandPass, sliding_mean_square


# --------------------------------------------------------------------------- sliding r.m.s.


def test_sliding_mean_square_equals_a_loop_over_windows():
    """Window and step whole multiples of dt: each window is the trapezoidal mean square of its samples."""
    rng = np.random.default_rng(3)
    dt = 0.01
    x = rng.standard_normal((3, 2001))
    ms, starts = sliding_mean_square(x, dt, window_s=1.5, step_s=0.2)
    n_w, n_s = 150, 20
    expect = []
    for k in range((2000 - n_w) // n_s + 1):
        seg = x[:, k * n_s:k * n_s + n_w + 1] ** 2
        expect.append((0.5 * (seg[:, 0] + seg[:, -1]) + seg[:, 1:-1].sum(axis=1)) * dt / 1.5)
    np.testing.assert_allclose(ms, np.array(expect).T, rtol=1e-12)
    np.testing.assert_allclose(starts, 0.2 * np.arange(len(expect)), rtol=0, atol=1e-12)


def test_sliding_mean_square_of_windows_between_samples():
    """A window of any length: (C(s + W) - C(s)) / W with C interpolated between samples.

    For x = a + b t (x^2 quadratic) the trapezoidal C is exact up to O(dt^2) per sample and the
    interpolation O(dt^2) at the ends, so against the exact integral the error is below
    dt^2 max|(x^2)''| / W (here 1e-6 x 2 b^2 / 1.234 < 2e-6 relative to the mean square)."""
    dt = 1e-3
    t = np.arange(5001) * dt
    a, b = 0.3, 0.7
    x = a + b * t
    W, S = 1.2345, 0.321
    ms, starts = sliding_mean_square(x, dt, W, S)
    F = lambda u: (a + b * u) ** 3 / (3 * b)  # noqa: E731  antiderivative of x^2
    exact = (F(starts + W) - F(starts)) / W
    np.testing.assert_allclose(ms, exact, rtol=2e-6)
    assert starts[-1] + W <= t[-1] < starts[-1] + W + S


def test_window_longer_than_the_record_is_refused():
    with pytest.raises(InputError, match="longer than the record"):
        sliding_mean_square(np.zeros(100), 0.01, 2.0, 0.1)


@pytest.mark.parametrize("f", [3.0, 8.5])
def test_sine_inside_and_outside_the_band(f):
    """A sine of amplitude A through the zero-phase band-pass: mean square A^2/2 |H(f)|^4.

    Windows of exactly 10 periods on whole samples make the trapezoidal mean square of the steady
    sine exact to rounding; the edges cut (the filter's transients decayed by e^-6.9 at its slowest
    pole) leave a relative error of the order of 1e-4 on the amplitude in the first window only, so
    2e-4 on its mean square, 1e-6 further in.
    Inside the band (3 Hz, band 1-5 Hz) the power gain is 0.977 (1 at the geometric centre
    2.24 Hz); outside (8.5 Hz) 1e-2: the filter, not the window, sets the value."""
    fs = 102.0  # 10 periods are 340 samples at 3 Hz, 120 at 8.5 Hz: windows on whole samples
    bp = BandPass.around(3.0, 2.0, fs, 2)
    t = np.arange(int(60 * fs)) / fs
    A = 0.7
    y = bp.apply(A * np.sin(2 * np.pi * f * t + 0.4))
    n_edge = int(math.ceil(bp.settling_time_s * fs))
    y = y[n_edge:-n_edge]
    ms, _ = sliding_mean_square(y, 1 / fs, 10.0 / f, 0.5)
    expected = 0.5 * A**2 * float(bp.power_gain(f)[0])
    np.testing.assert_allclose(ms, expected, rtol=2e-4)
    np.testing.assert_allclose(ms[5:-5], expected, rtol=1e-6)
    if f == 3.0:
        assert float(bp.power_gain(f)[0]) > 0.97
    else:
        assert float(bp.power_gain(f)[0]) < 2e-2


def test_band_pass_refuses_a_band_beyond_nyquist():
    with pytest.raises(InputError, match="Nyquist"):
        BandPass(1.0, 60.0, 100.0)


# --------------------------------------------------------------------------- limits and f0


def test_limits_of_the_y32():
    """m+ = m_b + 2 m_0 = 3700 + 2 x 1400 kg = 6.5 t: 1/2 (12 - 6.5/5) = 5.35 m/s^2.
    Q0 = 55 kN: 1/2 (10 + 2 x 55/3) = 23.333 kN; alpha = 0.85: 19.833 kN."""
    from simulator.analysis.assessment import limits

    lim = limits(Y32)
    assert lim["frame_acceleration_m_s2"] == pytest.approx(5.35, rel=1e-12)
    assert lim["guiding_force_n"] == pytest.approx(23333.333333, rel=1e-9)
    assert limits(Y32, 0.85)["guiding_force_n"] == pytest.approx(19833.333333, rel=1e-9)


def test_hunting_frequency_is_the_mode_that_goes_unstable():
    """At the critical speed the slowest-decaying mode is the one crossing the axis (3.7947 Hz,
    critical_speed's own root finding); at 100 km/h it is the 1.45 Hz kinematic mode, not the
    13.7 Hz wheelset mode that has the smaller damping ratio."""
    from simulator.analysis.hunting import hunting_frequency
    from simulator.model.stability import critical_speed

    vc = critical_speed(Y32)
    assert hunting_frequency(Y32, vc.speed * (1 - 1e-6)) == pytest.approx(vc.hunting_frequency_hz, rel=1e-4)
    assert 1.3 < hunting_frequency(Y32, 100 / 3.6) < 1.6


# --------------------------------------------------------------------------- the linear model


@pytest.fixture(scope="module")
def linear_assessment():
    from simulator.analysis.assessment import assess
    from simulator.scenario import load_scenario

    s = load_scenario(None).with_overrides({"simulation.realisations": 64, "simulation.duration_s": 30.0,
                                            "simulation.seed": 5})
    return assess(s, [120 / 3.6, 180 / 3.6, 240 / 3.6], "both")


def _z_scores(point, scale: float = 1.0):
    """(mean sliding mean square x scale - predicted^2) / standard error, per criterion and signal."""
    out = []
    for c in point.criteria.values():
        s = c.summary()
        for o, pred in zip(c.outputs, c.predicted_rms):
            out.append((scale * s["mean_sliding_mean_square"][o] - pred**2) / (scale * s["mean_sliding_mean_square_se"][o]))
    return np.array(out)


def test_sliding_mean_square_estimates_the_frequency_domain_value(linear_assessment):
    """The ensemble mean of the sliding mean squares equals the square of the band-passed
    frequency-domain r.m.s. (output PSD x |H|^4 of the band-pass x |H|^2 of the anti-alias filter,
    integrated) within 3 standard errors (64 independent realisations; the SE from their spread),
    for both criteria at three speeds."""
    for p in linear_assessment.points:
        z = _z_scores(p)
        assert z.size == 4 and np.all(np.abs(z) < 3.0), (p.speed * 3.6, z)


def test_the_same_check_fails_on_wrong_data(linear_assessment):
    """Records 5 % too large in mean square (a wrong level, a lost factor): |z| > 3 everywhere
    (the standard error is about 0.5-1 % of the mean square here)."""
    for p in linear_assessment.points:
        assert np.all(np.abs(_z_scores(p, 1.05)) > 3.0)


def test_assessment_summary_is_consistent(linear_assessment):
    d = linear_assessment.as_dict(per_realisation=True)
    for p in d["points"]:
        assert p["window_m"] == 100 and p["step_m"] == 10
        for key in ("frame_acceleration", "guiding_force"):
            c = p[key]
            mx = np.array([r["max_sliding_rms"] for r in c["per_realisation"]])
            assert c["max_sliding_rms"] == pytest.approx(mx.mean(), rel=1e-12)
            assert c["largest_sliding_rms"] == mx.max()
            assert c["exceedance_fraction"] == np.mean(mx > c["limit"])
            lo, hi = c["exceedance_ci95"]
            assert lo <= c["exceedance_fraction"] <= hi
            # the largest of a realisation is above the stationary value it estimates
            assert c["max_sliding_rms"] > max(c["predicted_rms"].values())
        assert p["passed"] == all(p[k]["p99_max_sliding_rms"] <= p[k]["limit"]
                                  for k in ("frame_acceleration", "guiding_force"))


# --------------------------------------------------------------------------- nonlinear contact


def test_nonlinear_f0_is_the_measured_hunting_frequency():
    """At 250 km/h every realisation hunts; f0 is the Welch peak of their frame acceleration
    (0.125 Hz bins), which must agree with the limit cycle's frequency on ideal track from the
    bifurcation follower (3.77 Hz, zero crossings) to a bin and a half."""
    from simulator.analysis.assessment import assess
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.scenario import load_scenario

    s = load_scenario(None).with_overrides({"simulation.realisations": 8, "simulation.duration_s": 30.0,
                                            "contact.creep_law": "vermeulen-johnson", "contact.flange_contact": True})
    p = assess(s, [250 / 3.6], "simplified").points[0]
    assert p.f0_source.startswith("measured") and p.hunting["hunted"] == 8
    b = bifurcation(Y32, Contact("vermeulen-johnson", flange_contact=True), [250 / 3.6, 260 / 3.6]).as_dict()
    f_lc = next(q["frequency_hz"] for q in b["branches"][0]["points"] if round(q["speed_km_h"]) == 250)
    assert p.f0_hz == pytest.approx(f_lc, abs=0.19)
    assert p.criteria["simplified"].predicted_rms is None


# --------------------------------------------------------------------------- command line and file


def _cli(*argv):
    from simulator.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def test_assess_json_and_file(tmp_path, drawn):
    import h5py

    out = tmp_path / "a.h5"
    code, text, err = _cli("assess", "--speeds", "150:270:60", "--realisations", "4", "--duration", "20",
                           "--assessment", "normal", "--json", "--out", str(out), "--plot", str(tmp_path / "a.png"))
    assert code == 0, err
    d = json.loads(text)
    p150, p210, p270 = d["points"]
    assert p150["stable"] and p210["stable"] and not p270["stable"] and not p270["passed"]
    assert set(p150["limits"]) == {"frame_acceleration_m_s2", "guiding_force_n"}
    assert "guiding_force" in p150 and "frame_acceleration" not in p150
    for k in ("predicted_rms", "mean_sliding_rms", "max_sliding_rms", "p99_max_sliding_rms", "exceedance_fraction",
              "exceedance_ci95"):
        assert k in p150["guiding_force"]
    with h5py.File(out) as f:
        assert f.attrs["format"] == "bogie-hunting-assessment" and f.attrs["complete"]
        np.testing.assert_allclose(f["speed"][()] * 3.6, [150, 210, 270])
        rec = f["point_000/guiding_force/sliding_rms"]
        assert rec.shape[:2] == (4, 2) and rec.attrs["units"] == "N"
        np.testing.assert_allclose(rec[()].max(axis=(1, 2)).mean(), p150["guiding_force"]["max_sliding_rms"],
                                   rtol=1e-12)
        assert "guiding_force" not in f["point_002"]
        assert np.isnan(f["guiding_force/exceedance_fraction"][2])
    # the plot drew the stable speeds' statistics: the guiding force's 99th percentile in kN
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"
    p99 = np.array([p150["guiding_force"]["p99_max_sliding_rms"], p210["guiding_force"]["p99_max_sliding_rms"]])
    assert any(np.array_equal(x, [150.0, 210.0]) and np.allclose(y, p99 / 1e3, rtol=1e-12)
               for x, y in drawn["a.png"]), drawn["a.png"]


@pytest.mark.parametrize("argv, fragment", [
    (["--set", "assessment.window_m=5000", "--duration", "20"], "longer than the record of 20 s"),  # before work
    (["--speeds", "100:100:10", "--duration", "9"], "longer than the assessed record"),  # after the run: edges
    (["--speeds", "260:300:10"], "below the linear critical speed"),
    (["--set", "assessment.alpha=1.5"], "assessment.alpha"),
    (["--assessment", "fast"], "invalid choice"),
    (["--method", "fast"], "simulation.method = 'fast' is out of range; expected one of rk4, exact"),
    # the integrator's old name here (issue 28: --method is the integrator in every command)
    (["--integrator", "exact"], "the integrator is --method (rk4|exact), as in every command"),
    (["--speeds", "200:100:10"], "does not lead from"),
    (["--out", "a.csv"], "must end in .h5"),
])
def test_bad_assessment_input_is_one_line(tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    code, _, err = _cli("assess", "--speeds", "200:200:10", "--realisations", "2", "--duration", "5", *argv)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err
    assert not list(tmp_path.iterdir())
