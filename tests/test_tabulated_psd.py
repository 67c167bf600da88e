"""Tabulated track spectra: the CSV reader, the table as a PSD, and every command on a table."""

import contextlib
import io
import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from conftest import SCENARIOS
from simulator import InputError
from simulator.cli import main
from simulator.io.psd_table import read_psd_table, write_psd_table
from simulator.scenario import load_scenario
from simulator.track.psd import ORE_OMEGA_C, ORE_OMEGA_R, TabulatedPSD, get_psd
from simulator.track.quality import D1_BAND_M, track_quality, wavenumber_band

SHIPPED = SCENARIOS / "data" / "ore-low-tabulated.csv"
TABULATED = SCENARIOS / "tabulated-psd.toml"
ORE = get_psd("ore-alignment", "low", "paper")
GOOD = "# convention = paper\nwavenumber_rad_m,psd_m2_per_rad_m\n0.1,1e-4\n0.2,5e-5\n0.4,1e-5\n"


def _interpolation_bound() -> float:
    """Largest relative amount by which the shipped table lies below the ORE formula.

    Log-log interpolation is linear interpolation of f(u) = ln S(e^u); its error is at most
    h^2/8 max|f''| with h the log spacing, and since f'' < 0 everywhere (concave) the
    interpolant lies below: S_tab in [S exp(-h^2/8 max|f''|), S]. For the ORE form
    f''(u) = -4 Or^2 W^2/(W^2+Or^2)^2 - 4 Oc^2 W^2/(W^2+Oc^2)^2 (W = e^u), |f''| <= 1.0025,
    here maximised on a fine grid (the grid's own error is < 1e-9 of the value).
    """
    W = np.geomspace(1e-6, 1e4, 2_000_001)
    f2 = -4 * ORE_OMEGA_R**2 * W**2 / (W**2 + ORE_OMEGA_R**2) ** 2 - 4 * ORE_OMEGA_C**2 * W**2 / (
        W**2 + ORE_OMEGA_C**2) ** 2
    assert np.all(f2 < 0)
    h = math.log(10) / 200  # 200 rows per decade (scripts/make_tabulated_psd_example.py)
    return -math.expm1(-h**2 / 8 * float(np.max(-f2)))


EPS = _interpolation_bound()  # about 1.66e-5
#: Values at the table's rows are the formula's to the last bit, through exp(log(.)): a few ulp.
ROUNDING = 1e-14


def _cli(*argv):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(list(argv))
    return code, buf.getvalue()


# ----------------------------------------------------------------- the reader

def test_good_file_and_round_trip(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("# a comment\n\n" + GOOD)
    t = read_psd_table(p)
    assert t.convention == "paper" and list(t.wavenumber) == [0.1, 0.2, 0.4] and list(t.psd) == [1e-4, 5e-5, 1e-5]
    # write_psd_table writes repr() of each double: read back bit for bit
    W = np.geomspace(1e-3, 10, 37)
    q = tmp_path / "w.csv"
    write_psd_table(q, W, ORE(W), "one-sided", ["made here"])
    back = read_psd_table(q)
    assert back.convention == "one-sided"
    np.testing.assert_array_equal(back.wavenumber, W)
    np.testing.assert_array_equal(back.psd, ORE(W))


HEAD = "wavenumber_rad_m,psd_m2_per_rad_m\n"


@pytest.mark.parametrize("text, fragment", [
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n0.2,abc\n", "line 4: '0.2,abc' is not two numbers"),
    ("# convention = paper\nomega,S\n0.1,1e-4\n0.2,1e-5\n", "line 2: header 'omega,S' must be"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n0.2,1e-5\n0.2,1e-6\n", "line 5: wavenumber 0.2 rad/m does not increase"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n0.05,1e-5\n", "line 4: wavenumber 0.05 rad/m does not increase"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n0.2,0\n", "line 4: PSD 0 m^2/(rad/m) must be a finite number > 0"),
    ("# convention = paper\n" + HEAD + "0.1,-1e-4\n0.2,1e-5\n", "line 3: PSD -1e-4"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n0.2,nan\n", "line 4: PSD nan"),
    ("# convention = paper\n" + HEAD + "0,1e-4\n0.2,1e-5\n", "line 3: wavenumber 0 rad/m must be"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4,7\n0.2,1e-5\n", "line 3: expected two comma-separated columns"),
    ("# convention = paper\n" + HEAD + "0.1,1e-4\n", "line 3: 1 data row(s); a table needs at least 2"),
    ("# convention = paper\n" + HEAD, "line 2: 0 data row(s)"),
    (HEAD + "0.1,1e-4\n0.2,1e-5\n", "line 1: the table has no '# convention = paper|one-sided' comment line"),
    ("# convention = two-sided\n" + HEAD + "0.1,1e-4\n0.2,1e-5\n", "line 1: convention 'two-sided' is not one of"),
    ("# convention = paper\n# convention: one-sided\n" + HEAD + "0.1,1e-4\n0.2,1e-5\n",
     "line 2: convention 'one-sided' contradicts 'paper' on line 1"),
    ("# convention = paper\n# only comments\n", "no header line"),
])
def test_malformed_files_name_the_file_and_line(tmp_path, text, fragment):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        read_psd_table(p)
    msg = str(err.value)
    assert msg.startswith(str(p)) and fragment in msg and "\n" not in msg


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        read_psd_table(tmp_path / "none.csv")
    with pytest.raises(InputError, match="is not a regular file"):
        read_psd_table(tmp_path)


def test_cli_malformed_table_exit_2_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("# convention = paper\n" + HEAD + "0.1,1e-4\n0.2,x\n")
    for cmd in (["predict"], ["simulate", "--realisations", "1", "--duration", "1"], ["track", "--quality"]):
        code = main([*cmd, "--set", "track.psd=tabulated", "--set", f"track.psd_file={bad}"])
        err = capsys.readouterr().err
        assert code == 2 and str(bad) in err and "line 4" in err, cmd
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_tabulated_needs_a_file(capsys):
    code = main(["predict", "--psd", "tabulated"])
    err = capsys.readouterr().err
    assert code == 2 and "track.psd_file" in err and len(err.strip().splitlines()) == 1


# ----------------------------------------------------------------- the table as a PSD

def test_band_integral_is_exact_for_the_interpolated_table():
    # The closed form (power law per segment) against quad of the same interpolant, segment
    # edges given as break points; quad at epsrel 1e-12 on smooth pieces: 1e-10 is safe.
    W = np.geomspace(0.01, 10, 41)
    t = TabulatedPSD(W, ORE(W))
    for lo, hi in [(0.0, math.inf), (0.05, 3.0), wavenumber_band(D1_BAND_M), (0.011, 0.0112), (20.0, 30.0)]:
        pts = W[(W > lo) & (W < min(hi, W[-1]))]
        ref = sum(quad(t, a, b, epsrel=1e-12, epsabs=0)[0] for a, b in
                  zip(np.r_[max(lo, W[0]), pts], np.r_[pts, min(hi, W[-1])]) if b > a)
        assert t.band_integral(lo, hi) == pytest.approx(ref, rel=1e-10, abs=1e-30)
    # a segment with S proportional to 1/Omega (q = 0 exactly) integrates to S_i W_i ln(b/a)
    t = TabulatedPSD(np.array([1.0, 2.0]), np.array([1.0, 0.5]))
    assert t.band_integral(1.0, 2.0) == pytest.approx(math.log(2.0), rel=1e-15)


def test_table_convention_is_converted_not_reread():
    # A table says how its numbers are read; in another scenario convention it is the same
    # physical spectrum: variance unchanged (a factor pi, not 1, would be the classic slip).
    W = np.geomspace(0.01, 10, 41)
    paper = TabulatedPSD.from_table(W, ORE(W), "paper", "paper")
    as_one = TabulatedPSD.from_table(W, ORE(W), "paper", "one-sided")
    assert as_one.convention == "one-sided" and as_one.variance() == pytest.approx(paper.variance(), rel=1e-14)
    np.testing.assert_allclose(as_one(W), ORE(W) / math.pi, rtol=ROUNDING)  # at the rows, through exp(log(.))
    # re-reading instead (with_convention) changes the variance by pi: what the conversion avoids
    assert paper.with_convention("one-sided").variance() == pytest.approx(math.pi * paper.variance(), rel=1e-14)


def test_shipped_table_is_the_script_output_and_below_the_formula_by_at_most_the_bound():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make", SCENARIOS.parent / "scripts" / "make_tabulated_psd_example.py")
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    t = read_psd_table(SHIPPED)
    W, S = make.table()
    # The same numbers, up to the last bits of np.geomspace and the ORE formula's powers, which depend
    # on the CPU's vector kernels (measured on an AMD EPYC against the Intel-made table: 1 ulp on 78
    # of 1401 wavenumbers, up to 9e-16 relative on 3 PSD values); 4 ulp, and 1e-14 (45 ulp) for the
    # PSD's chain of powers and products.
    np.testing.assert_allclose(t.wavenumber, W, rtol=4 * np.finfo(float).eps, atol=0)
    np.testing.assert_allclose(t.psd, S, rtol=1e-14, atol=0)
    assert t.convention == "paper"
    assert any("make_tabulated_psd_example.py" in ln for ln in SHIPPED.read_text().splitlines()[:5])
    psd = load_scenario(TABULATED).psd()
    x = np.geomspace(W[0], W[-1], 200_001)
    r = psd(x) / ORE(x) - 1
    assert r.min() >= -EPS and r.max() <= ROUNDING
    assert r.min() < -0.9 * EPS  # the bound is attained (mid-segment near the corners): it is not loose


def test_scenario_reports_level_tabulated_and_ignores_track_level():
    s = load_scenario(TABULATED)
    assert s["track.psd_file"] == str(SHIPPED)  # relative to the scenario file
    psd = s.psd()
    assert (psd.name, psd.level, psd.convention) == ("tabulated", "tabulated", "paper")
    assert s.psd_level == "tabulated"
    high = s.with_overrides({"track.level": "high"}).psd()
    np.testing.assert_array_equal(high.S, psd.S)


# ----------------------------------------------------------------- predictions equal the closed form

def _within_bound(tab, ore, eps=EPS):
    """tab / ore - 1 in [sqrt(1 - eps) - 1, ROUNDING] (an r.m.s. is the root of a positive sum)."""
    r = np.asarray(tab) / np.asarray(ore) - 1
    return bool(np.all(r >= math.sqrt(1 - eps) - 1 - ROUNDING) and np.all(r <= ROUNDING)), r


@pytest.mark.parametrize("speed", ["50", "200", "250"])
def test_predictions_equal_the_closed_form_to_the_interpolation_error(speed):
    # Every prediction is a Gauss-Legendre sum with positive weights, on nodes that depend only on
    # the vehicle, speed and band, of |H|^2 times the PSD: with S_tab in [(1 - EPS) S, S] at every
    # node, the mean square is within the same factors and the r.m.s. within sqrt(1 - EPS)
    # (about -8.3e-6) and 1. Nodes below the table's 1e-5 rad/m (f < 1e-4 Hz) get zero instead of
    # the ORE value, but every output vanishes there (accelerations as f^2, the others are
    # relative to the track), so their share is far below the rounding allowance.
    _, a = _cli("predict", str(TABULATED), "--speed", speed, "--outputs", "all", "--json")
    _, b = _cli("predict", "--speed", speed, "--outputs", "all", "--json")
    a, b = json.loads(a), json.loads(b)
    names = list(b["outputs"])
    ok, r = _within_bound([a["outputs"][n]["rms"] for n in names], [b["outputs"][n]["rms"] for n in names])
    assert ok, r
    assert a["level"] == "tabulated" and a["track_quality"]["d1_m"] == pytest.approx(b["track_quality"]["d1_m"],
                                                                                     rel=EPS)


def test_quality_of_the_table_equals_the_closed_form():
    # Band variances: the exact integral of S_tab in [(1 - EPS) S, S], so relative error in [-EPS, 0].
    t, o = track_quality(load_scenario(TABULATED).psd()), track_quality(ORE)
    for tab, ore in ((t.d1_m, o.d1_m), (t.d2_m, o.d2_m)):
        assert -EPS <= (tab / ore) ** 2 - 1 <= ROUNDING


def test_one_sided_scenario_convention_keeps_the_tables_physics():
    # The table is read in its own convention: changing track.convention relabels, it does not
    # change the track (unlike the ORE formula, whose r.m.s. scales by sqrt(pi)). The conversion
    # is one multiplication per value: 1e-13.
    _, a = _cli("predict", str(TABULATED), "--json")
    _, b = _cli("predict", str(TABULATED), "--convention", "one-sided", "--json")
    a, b = json.loads(a), json.loads(b)
    assert b["convention"] == "one-sided"
    for p in ("centre", "front", "rear"):
        assert b["rms_acceleration_m_s2"][p] == pytest.approx(a["rms_acceleration_m_s2"][p], rel=1e-13)


def test_scaled_table():
    # track.sigma_d1_m works on a table too: its D1 sigma becomes the target.
    s = load_scenario(TABULATED).with_overrides({"track.sigma_d1_m": 1e-3})
    assert track_quality(s.psd()).d1_m == pytest.approx(1e-3, rel=1e-14)


# ----------------------------------------------------------------- every command

def test_simulate_spectral_on_the_table():
    # Expected values are the discretised run's exact expectations from the same PSD: within the
    # same interpolation bound of the closed-form ones. The harmonics' amplitudes are sqrt(S_tab):
    # relative to the ORE ones within [sqrt(1 - EPS), 1], and so (linear model, same seeds and
    # phases) is every simulated r.m.s.
    argv = ["simulate", "--json", "--quiet", "--set", "simulation.realisations=2", "--set", "simulation.duration_s=2",
            "--set", "simulation.warm_up_s=0.5"]
    _, a = _cli(*argv, str(TABULATED))
    _, b = _cli(*argv)
    a, b = json.loads(a), json.loads(b)
    assert a["level"] == "tabulated" and a["track_quality"]["d1_m"] > 0
    for p in ("centre", "front", "rear"):
        ra, rb = a["rms_acceleration_m_s2"][p], b["rms_acceleration_m_s2"][p]
        for key in ("expected", "predicted", "simulated"):
            ok, r = _within_bound(ra[key], rb[key], eps=EPS + 1e-9)  # 1e-9: sums over ~3000 steps
            assert ok, (p, key, r)


def test_filter_method_refuses_a_table(capsys, tmp_path):
    from simulator.engine.plan import plan_from_scenario

    s = load_scenario(TABULATED).with_overrides({"track.method": "filter"})
    with pytest.raises(InputError, match="track.method = 'filter' needs a spectrum with a rational shaping filter"):
        plan_from_scenario(s)
    for argv in (["simulate", str(TABULATED), "--set", "track.method=filter"],
                 ["validate", str(TABULATED), "--set", "track.method=filter"],
                 ["track", str(TABULATED), "--method", "filter", "--out", str(tmp_path / "x.csv")]):
        code = main(argv)
        err = capsys.readouterr().err
        assert code == 2 and "filter" in err and "tabulated" in err and len(err.strip().splitlines()) == 1, argv
    assert not list(tmp_path.iterdir())


def test_bogie_track_spectral_on_the_table(tmp_path):
    from simulator.io.measured import read_measured

    out = tmp_path / "t.csv"
    code, _ = _cli("track", str(TABULATED), "--length", "200", "--out", str(out), "--quiet")
    assert code == 0 and read_measured(out).eta.std() > 0


def test_sweep_on_the_table():
    # Frequency task and a Monte-Carlo task of a sweep point: the same bound against the formula.
    from simulator.analysis import sweep

    text = load_scenario(TABULATED).to_toml()
    ore_text = load_scenario().to_toml()
    a = sweep.frequency_task(text, {"vehicle.k_x": 20e6})["rms_acceleration_m_s2"]
    b = sweep.frequency_task(ore_text, {"vehicle.k_x": 20e6})["rms_acceleration_m_s2"]
    ok, r = _within_bound(a, b)
    assert ok, r
    over = {"simulation.duration_s": 1.0, "simulation.warm_up_s": 0.5}
    ma = sweep.monte_carlo_task(text, over, 0, 2, None)["mean_square"]
    mb = sweep.monte_carlo_task(ore_text, over, 0, 2, None)["mean_square"]
    ok, r = _within_bound(np.sqrt(ma), np.sqrt(mb), eps=EPS + 1e-9)
    assert ok, r


def test_validate_on_the_table(capsys):
    # A fresh validation (fixed seed) of the spectral run on the table against its own prediction.
    code = main(["validate", str(TABULATED), "--realisations", "8", "--duration", "10", "--quiet", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["passed"] is True and d["convention"] == "paper"


def test_a_run_file_on_the_table_validates_from_the_file_alone(tmp_path, capsys):
    # The run file stores the table (track_psd_table/): `bogie validate RUN.h5` needs no CSV, and
    # its scenario still opens no file. Controls: the stored PSD scaled by 1.5 contradicts the
    # file's own track_sigma_d1_m (exit 2, one line); scaled together with it (a consistent edit)
    # the validation must FAIL - the expected r.m.s. grows by sqrt(1.5) = 1.22 (the model is
    # linear), from 0.444 to 0.544 m/s^2 at the centre, 7.9 of its standard errors at 8
    # realisations x 10 s (SE / rms = 3.8 %), and the Welch level z is about -9.
    import h5py

    from simulator.io.runs import open_run

    run = tmp_path / "run.h5"
    assert main(["simulate", str(TABULATED), "--realisations", "8", "--duration", "10", "--quiet",
                 "--out", str(run)]) == 0
    table = read_psd_table(SCENARIOS / "data" / "ore-low-tabulated.csv")
    with open_run(run) as f:
        stored = f.psd_table
        assert stored.convention == "paper"  # the scenario's; the CSV's values converted to it (identity here)
        assert table.convention == "paper"
        np.testing.assert_array_equal(stored.wavenumber, table.wavenumber)
        np.testing.assert_array_equal(stored.psd, table.psd)
    capsys.readouterr()
    assert main(["validate", str(run), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["passed"] is True
    sub = tmp_path / "sub.h5"  # an export carries the table with it
    assert main(["export", str(run), "--out", str(sub), "--realisations", "0:4", "--quiet"]) == 0
    with open_run(sub) as f:
        np.testing.assert_array_equal(f.psd_table.psd, table.psd)
    capsys.readouterr()
    assert main(["validate", str(sub), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["passed"] is True
    with h5py.File(run, "r+") as f:
        f["track_psd_table/psd"][...] *= 1.5
    code = main(["validate", str(run)])
    err = capsys.readouterr().err
    assert code == 2 and "track_sigma_d1_m" in err and "edited?" in err and len(err.strip().splitlines()) == 1
    with h5py.File(run, "r+") as f:
        f.attrs["track_sigma_d1_m"] *= math.sqrt(1.5)
    assert main(["validate", str(run), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["passed"] is False
    with h5py.File(run, "r+") as f:
        del f["track_psd_table/psd"]
    code = main(["validate", str(run)])
    err = capsys.readouterr().err
    assert code == 2 and "track_psd_table is damaged" in err and len(err.strip().splitlines()) == 1


def test_a_one_sided_scaled_run_on_the_table_stores_its_table_as_used(tmp_path, capsys):
    # Scenario convention one-sided, CSV paper, a D1 target: the file holds the table in the
    # scenario's convention (the CSV's values times 1/pi: variance = (1/pi) int S_paper = int
    # S_one-sided, convert_density), unscaled, with the factor beside it; it validates from the file.
    import h5py

    from simulator.io.runs import open_run

    run = tmp_path / "run.h5"
    assert main(["simulate", str(TABULATED), "--realisations", "8", "--duration", "10", "--quiet", "--out", str(run),
                 "--set", "track.convention=one-sided", "--set", "track.sigma_d1_m=0.002"]) == 0
    table = read_psd_table(SCENARIOS / "data" / "ore-low-tabulated.csv")
    with open_run(run) as f:
        assert f.psd_table.convention == "one-sided" and table.convention == "paper"
        np.testing.assert_allclose(f.psd_table.psd, table.psd / math.pi, rtol=1e-15)  # one rounding
    with h5py.File(run, "r") as f:
        assert f.attrs["track_psd_factor"] > 1.0 and f.attrs["track_sigma_d1_m"] == pytest.approx(0.002, rel=1e-9)
    capsys.readouterr()
    assert main(["validate", str(run), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["passed"] is True


def test_resume_refuses_a_table_changed_since_the_run_began(tmp_path):
    # The partial stores the table it began with; a resume compares it point by point. The edit
    # doubles the PSD below 0.2 rad/m (wavelengths beyond 31 m: the D2 band, which the D1 check
    # cannot see) under a D1 target, so the scenario text, the factor and sigma D1 all stay equal.
    from simulator.engine.plan import plan_from_scenario
    from simulator.io.runs import RunWriter

    assert main(["scenarios", "tabulated-psd", "--out", str(tmp_path)]) == 0
    scen = tmp_path / "tabulated-psd.toml"
    over = {"track.sigma_d1_m": 2e-3, "simulation.realisations": 4, "simulation.duration_s": 2.0}
    path = tmp_path / "run.h5"
    w = RunWriter(path, plan_from_scenario(load_scenario(scen).with_overrides(over)))
    w.abort()  # a partial, as an interrupted run leaves it
    RunWriter(path, plan_from_scenario(load_scenario(scen).with_overrides(over)), resume=True).abort()  # unchanged
    csv = next((tmp_path / "data").glob("*.csv"))
    t = read_psd_table(csv)
    write_psd_table(csv, t.wavenumber, np.where(t.wavenumber < 0.2, 2.0, 1.0) * t.psd, t.convention, force=True)
    with pytest.raises(InputError, match="the PSD table .* differs from the one the run began with"):
        RunWriter(path, plan_from_scenario(load_scenario(scen).with_overrides(over)), resume=True)


def test_figure_data_on_the_table():
    # Fig. 6 (eq. 18 against speed) is meaningful for any spectrum: the same bound.
    from simulator.analysis import figures

    speeds = [100.0, 200.0]
    a = figures.fig6_rms_vs_speed(load_scenario(TABULATED), speeds)
    b = figures.fig6_rms_vs_speed(load_scenario(), speeds)
    for k in b.curves:
        ok, r = _within_bound(a.curves[k], b.curves[k])
        assert ok, (k, r)
    assert "tabulated (tabulated)" in a.title
