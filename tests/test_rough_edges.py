"""Issue 28's small rough edges, each with a test that failed before its fix (checked on the old code)."""

from __future__ import annotations

import numpy as np
import pytest

from simulator.cli import main


def test_an_unknown_option_is_named_once(capsys):
    # it said "bogie: error: bogie: unrecognized arguments: ..." (the program's name twice)
    assert main(["simulate", "--bogus"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "bogie: error: unrecognized arguments: --bogus"


@pytest.mark.parametrize("opt", ["--out", "--report"])
def test_an_empty_output_name_is_refused(opt, capsys):
    # --out '' was taken for "no --out" and the command ran without writing, silently
    argv = ["predict", opt, ""] if opt == "--out" else ["validate", "smoke", opt, ""]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert f"{opt} '' is empty" in err and len(err.splitlines()) == 1


def test_all_repeated_is_every_output():
    # "all,all" said "unknown output 'all' (known: 'all', ...)"
    from simulator.model.outputs import OUTPUTS, resolve_outputs

    assert resolve_outputs("all,all") == OUTPUTS
    assert resolve_outputs(["all", "guiding_force"]) == OUTPUTS


def test_a_byte_order_mark_is_not_an_invalid_statement(tmp_path):
    # a scenario saved with a UTF-8 BOM was "not valid TOML: Invalid statement (at line 1, column 1)"
    from simulator.scenario import load_scenario

    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbfspeed_km_h = 150.0\n")
    assert load_scenario(path)["speed_km_h"] == 150.0


@pytest.mark.parametrize("argv, words", [
    # each of these ended in a traceback (exit 1) or in NaN statistics with exit 0
    (["simulate", "smoke", "--duration", "1e-12", "--quiet"], "records no step"),
    (["simulate", "smoke", "--set", "track.sigma_d1_m=1e300", "--quiet"], "the PSD factor would not be a finite"),
    # silently ignored before (issue 28): the table, JSON and file kept the frame accelerations
    (["sweep", "smoke-sweep", "--outputs", "guiding_force", "--quiet"], "--outputs 'guiding_force': a sweep computes "
                                                                         "its vehicle's three default accelerations"),
    # killed for memory before (issue 28): bounded before the work
    (["predict", "--points", "1000000000", "--out", "never.csv"], "--points 1000000000: the frequency response of 12 "
                                                                  "states at every point needs about 3.07e+03 GB"),
    (["assess", "smoke", "--speeds", "200:200:10", "--realisations", "2", "--set", "assessment.step_m=1e-6",
      "--quiet"], "assessment.step_m = 1e-06 m is finer than the records' sample spacing"),
])
def test_hostile_values_are_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1


def test_an_export_window_beyond_any_float_is_one_line(tmp_path, capsys):
    out = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--realisations", "2", "--out", str(out), "--quiet"]) == 0
    assert main(["export", str(out), "--time", "1e308:inf", "--out", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert "selects no sample" in err and len(err.splitlines()) == 1


def test_a_bad_thread_count_in_the_environment_is_one_line(monkeypatch, capsys):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "0")
    assert main(["modes"]) == 2
    err = capsys.readouterr().err.strip()
    assert "NUMBA_NUM_THREADS='0' must be an integer >= 1" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("extra", [["--threads", "0"], ["--duration", "1e-9"]])
def test_a_refused_run_leaves_no_partial(extra, tmp_path, capsys):
    # a run refused before it wrote a realisation left r.h5.partial, which the next run then took for an
    # interrupted one (issue 28): nothing is left, and the next run simply runs
    out = tmp_path / "r.h5"
    assert main(["simulate", "smoke", *extra, "--out", str(out), "--quiet"]) == 2
    assert list(tmp_path.iterdir()) == []
    capsys.readouterr()
    assert main(["simulate", "smoke", "--realisations", "2", "--out", str(out), "--quiet"]) == 0
    assert out.exists()


def test_the_bifurcation_threshold_is_used():
    # bifurcation(threshold_m=...) was recorded in the JSON while the check read the module constant
    # (issue 28). The flange-bounded hunting cycle at 300 km/h is 8-9 mm (README): a limit cycle for the
    # default 0.5 mm, none for a 50 mm threshold.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    contact = Contact("vermeulen-johnson", flange_contact=True)
    speeds = [260 / 3.6, 300 / 3.6]
    default = bifurcation(Y32, contact, speeds)
    big = bifurcation(Y32, contact, speeds, threshold_m=0.05)
    top = max(default.branches["down"], key=lambda p: p.speed)
    assert top.limit_cycle and 5e-3 < top.amplitude_m < 0.05
    assert not any(p.limit_cycle for p in big.branches["down"]) and big.as_dict()["threshold_m"] == 0.05
    with pytest.raises(Exception, match="threshold"):
        bifurcation(Y32, contact, speeds, threshold_m=0.0)


# --------------------------------------------------------------------------- physics the suite let through

@pytest.fixture(scope="module")
def two_speed_assessment():
    """A short linear assessment at two speeds (16 runs of 20 s): the window and band geometry."""
    from simulator.analysis.assessment import assess
    from simulator.scenario import load_scenario

    s = load_scenario(None).with_overrides({"simulation.realisations": 16, "simulation.duration_s": 20.0})
    return assess(s, [120 / 3.6, 200 / 3.6], "both")


def test_the_assessment_band_is_f0_plus_minus_its_half_width(two_speed_assessment):
    # docs/assessment.md: the band is f0 +- half_width (2 Hz). A Butterworth band-pass has |H|^2 = 1/2 at
    # its edges, so the forward-backward filter passes a quarter of the power there (closed form, to
    # the rounding of scipy's design, 1e-9). A band read as its full width (f0 +- 1 Hz) would put the
    # edges 1 Hz in, where the gain is near 1: both checks fail.
    # (The lower edge is held at MIN_LOW_EDGE_HZ, 0.5 Hz, where f0 - 2 Hz falls below it: at 120 km/h.)
    from simulator.signals.bandpass import MIN_LOW_EDGE_HZ, BandPass

    for p in two_speed_assessment.points:
        half = p.settings.half_width_hz
        assert half == 2.0
        assert p.band_hz == pytest.approx((max(p.f0_hz - half, MIN_LOW_EDGE_HZ), p.f0_hz + half), abs=1e-12)
        band = BandPass(*p.band_hz, fs=100.0 / 0.9, order=2)
        assert band.power_gain(list(p.band_hz)) == pytest.approx([0.25, 0.25], abs=1e-9)


def test_the_sliding_window_is_100_m_of_track_at_any_speed(two_speed_assessment):
    # EN 14363 (as recalled): windows of 100 m in 10 m steps of track, whatever the speed: at 120 and
    # 200 km/h the window is 100 m (to the record's sample, 0.01 s x V) and neighbouring windows' centres
    # lie 10 m apart (to the same sample). A window of 100 samples would be 3.3 m at 120 km/h.
    for p in two_speed_assessment.points:
        sample_m = p.speed * 0.01 * 1.0001
        assert abs(p.window_m_actual - 100.0) <= sample_m and abs(p.step_m_actual - 10.0) <= sample_m
        for c in p.criteria.values():
            assert np.allclose(np.diff(c.window_centre_m), p.step_m_actual, rtol=0, atol=1e-9)
            assert c.window_centre_m[0] >= 50.0 - sample_m   # the first window's centre half a window in
    speeds = [p.speed for p in two_speed_assessment.points]
    assert speeds[1] > 1.6 * speeds[0]   # two speeds far apart


def test_the_bifurcation_amplitude_is_the_largest_displacement_not_its_range():
    # The amplitude is max |y_1 - eta_1| over the settled window: an independent run of the same
    # model at 250 km/h on ideal track, 40 s from both wheelsets 10 mm out, its last 5 s: the cycle's
    # largest displacement; peak to peak would be twice that. Within the bifurcation's settling
    # tolerance (1 % + 20 um between windows).
    from simulator.analysis.bifurcation import bifurcation
    from simulator.engine import integrators
    from simulator.engine.nonlinear import NonlinearModel, flange_stability_limit
    from simulator.model.contact import Contact
    from simulator.model.matrices import state_space
    from simulator.model.outputs import resolve_outputs
    from simulator.model.parameters import Y32

    c = Contact(creep_law="vermeulen-johnson", flange_contact=True)
    V = 250 / 3.6
    b = bifurcation(Y32, c, [240 / 3.6, V], resolution_km_h=5.0)
    top = b.branches["down"][0]
    assert top.speed == V and top.limit_cycle
    dt = min(integrators.default_dt(state_space(Y32, V), Y32.a, V, "rk4"), 0.5 * flange_stability_limit(Y32, V, c))
    model = NonlinearModel(Y32, V, c, dt, resolve_outputs("wheelset_track_displacement_front"))
    n = int(round(40.0 / dt))
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 0.01
    res = model.advance(np.zeros((2 * n + 2, 1)), 1, x, n, out=True)
    d = res.out[-int(round(5.0 / dt)):, 0, 0]
    amplitude = float(np.max(np.abs(d)))
    assert 5e-3 < amplitude < 1.2e-2 and np.ptp(d) > 1.8 * amplitude   # a symmetric cycle
    assert abs(top.amplitude_m - amplitude) <= 0.01 * amplitude + 2e-5


# --------------------------------------------------------------------------- links

@pytest.mark.parametrize("where", ["partial", "partial-dangling", "final"])
def test_an_output_is_never_written_through_a_link(where, tmp_path, capsys):
    # Issue 28: `ln -s VICTIM r.h5.partial; bogie simulate --out r.h5 --force` overwrote VICTIM, and a
    # dangling link created its target. Refused in one line, exit 2; the victim untouched, no target made.
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "r.h5"
    link = tmp_path / ("r.h5.partial" if where.startswith("partial") else "r.h5")
    target = tmp_path / "nowhere.txt" if where == "partial-dangling" else victim
    link.symlink_to(target)
    code = main(["simulate", "smoke", "--out", str(out), "--force", "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "symbolic link" in err and len(err.splitlines()) == 1, err
    assert victim.read_text() == "precious" and not (tmp_path / "nowhere.txt").exists()
    assert link.is_symlink()


def test_the_warm_up_polls_for_signals():
    # Issue 28: the warm-up loop never polled, so a SIGINT waited for the whole warm-up (294 s in the
    # report). A run whose warm-up is 8 chunks long stops at the first poll after one chunk of it,
    # before any step is recorded (no consumer sees a chunk).
    from simulator.engine.ensemble import CHUNK_STEPS, run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import apply_overrides, load_scenario

    s = apply_overrides(load_scenario("smoke"), ["simulation.realisations=2", "simulation.dt_s=0.001"])
    plan = plan_from_scenario(s, warm_up=8 * CHUNK_STEPS * 0.001)
    assert plan.n_warm >= 8 * CHUNK_STEPS - 1
    polls, seen = [], []

    class Sink:
        wants_histories = wants_states = False
        name = "sink"

        def start(self, plan):
            pass

        def accept(self, chunk):
            seen.append(chunk.step0)

        def end_block(self, block):
            pass

        def finish(self):
            pass

    def interrupted():
        polls.append(1)
        return True

    with pytest.raises(KeyboardInterrupt):
        run_ensemble(plan, [Sink()], interrupted=interrupted)
    assert len(polls) == 1 and seen == []


def test_every_command_takes_quiet():
    # Issue 28: "--quiet on every command" (parameters and scenarios had none: an unknown option)
    from simulator.cli import COMMANDS, build_parser

    parser = build_parser()
    for name in COMMANDS:
        sub = parser._subparsers._group_actions[0].choices[name]
        assert any("--quiet" in a.option_strings for a in sub._actions), name


@pytest.mark.parametrize("desc, unit", [("realisations", "real"), ("points", "point"), ("speeds", "speed"),
                                        ("Monte-Carlo points", "point")])
def test_progress_bars_count_what_they_say(desc, unit, monkeypatch):
    # Issue 28: the sweep's bar counted points but showed "real/s"
    import argparse
    import sys

    from simulator.cli.common import progress_bar

    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    bar = progress_bar(argparse.Namespace(quiet=False, json=False), 3, desc)
    try:
        assert bar.unit == unit
    finally:
        bar.close()


def _table(path, S, wavenumbers=(0.01, 10.0)):
    path.write_text("# convention = paper\nwavenumber_rad_m,psd_m2_per_rad_m\n"
                    + "".join(f"{w},{S}\n" for w in wavenumbers))
    return str(path)


@pytest.mark.parametrize("S, wavenumbers", [
    # S = 1e300 gave NaN r.m.s., 1e150 an infinite standard error, both with exit 0 (issue 28)
    (1e300, (0.01, 10.0)),
    (1e150, (0.01, 10.0)),
    # all its power at wavelengths under 6 cm, outside the run's band: every output was 0, sim/pred NaN
    (1e-6, (100.0, 200.0)),
])
def test_a_spectrum_with_no_or_absurd_power_in_the_band_is_refused(S, wavenumbers, tmp_path, capsys):
    import math
    import re

    psd = _table(tmp_path / "t.csv", S, wavenumbers)
    argv = ["simulate", "smoke", "--set", "track.psd=tabulated", "--set", f"track.psd_file={psd}", "--quiet"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    band = re.search(r"band ([0-9.e+-]+)-([0-9.e+-]+) Hz", err)
    f_lo, f_hi = float(band.group(1)), float(band.group(2))
    if wavenumbers[0] > 2 * math.pi * f_hi / (200 / 3.6):
        assert "has no power in the run's band" in err
    else:
        # a flat table over the whole band, convention 'paper': variance = S dOmega / pi (closed form),
        # dOmega = 2 pi (f_hi - f_lo) / V; 3 significant digits printed (and the band's 4)
        rms = float(re.search(r"r.m.s. alignment of ([0-9.e+-]+) m", err).group(1))
        expected = math.sqrt(S * 2 * math.pi * (f_hi - f_lo) / (200 / 3.6) / math.pi)
        assert rms == pytest.approx(expected, rel=2e-3) and "at most 1 m is accepted" in err
    # and a table of a track's order runs (1e-7 m^2/(rad/m): about 0.8 mm r.m.s. in the band)
    _table(tmp_path / "t.csv", "1e-7")
    assert main(argv + ["--realisations", "2", "--duration", "2"]) == 0


def test_a_closed_standard_output_is_one_line():
    # `bogie simulate >&-` ended in a traceback from the final flush (issue 28)
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-c", "import sys; from simulator.cli import console_main; "
                        "sys.argv = ['bogie', 'modes']; sys.exit(console_main())"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, close_fds=True,
                       preexec_fn=lambda: __import__("os").close(1))
    assert p.returncode == 2
    assert p.stderr.strip() == ("bogie: error: standard output is closed: the results are printed there; give it "
                                "a file or /dev/null")


def test_a_threading_layer_that_does_not_load_is_one_line(monkeypatch, capsys):
    # numba raises ValueError("No threading layer could be loaded") at the first parallel kernel: a
    # traceback with exit 1, which means a failed validation (issue 28)
    import simulator.cli as cli

    def run(args):
        raise ValueError("No threading layer could be loaded.\nHINT:\nIntel TBB is required")

    monkeypatch.setenv("NUMBA_THREADING_LAYER", "tbb")
    parser = cli.build_parser()
    args = parser.parse_args(["modes"])
    monkeypatch.setattr(cli, "build_parser", lambda: type("P", (), {"parse_args": lambda self, a: args})())
    args._run = run
    assert cli.main(["modes"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("bogie: error: NUMBA_THREADING_LAYER='tbb': numba could not load") and len(err.splitlines()) == 1
    # another ValueError is not taken for it
    args._run = lambda a: (_ for _ in ()).throw(ValueError("something else"))
    with pytest.raises(ValueError, match="something else"):
        cli.main(["modes"])


def test_a_figure_interrupted_while_written_leaves_nothing_under_its_name(tmp_path, monkeypatch):
    # figures were written in place: a signal or a full disk left a truncated PNG that the next run
    # refused as existing (issue 28); now through PATH.partial and a rename, as every other output
    import matplotlib.figure

    from simulator import plotting
    from simulator.track.psd import get_psd

    target = tmp_path / "psd.png"
    real = matplotlib.figure.Figure.savefig

    def interrupted(self, fname, **kw):
        with open(fname, "wb") as fh:
            fh.write(b"\x89PNG half")
        raise KeyboardInterrupt

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", interrupted)
    eta = np.random.default_rng(1).normal(0.0, 1e-3, (4096, 2))
    with pytest.raises(KeyboardInterrupt):
        plotting.plot_track_psd(target, eta, 0.25, get_psd())
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", real)
    plotting.plot_track_psd(target, eta, 0.25, get_psd())
    assert target.read_bytes()[:4] == b"\x89PNG" and list(tmp_path.iterdir()) == [target]


@pytest.mark.parametrize("kind", ["psd", "measured", "profile"])
def test_a_number_with_an_underscore_is_not_a_number(kind, tmp_path):
    # Python's float() reads '1_0e-5' as 1e-4 (digit grouping for code); a data file's cell is refused
    # (issue 28), and the same file without the underscore reads
    from simulator.errors import InputError
    from simulator.io.measured import read_measured
    from simulator.io.profiles import read_profile
    from simulator.io.psd_table import read_psd_table

    path = tmp_path / "f.csv"
    text = {"psd": "# convention = paper\nwavenumber_rad_m,psd_m2_per_rad_m\n0.01,1_0e-7\n10,1e-7\n",
            "measured": "x_m,eta_m\n0,0\n1,1_0e-5\n2,0\n3,0\n",
            "profile": "y_mm,z_mm\n" + "".join(f"{y},{'1_0' if y == 2 else 0}\n" for y in range(-30, 31))}[kind]
    read = {"psd": read_psd_table, "measured": read_measured, "profile": lambda p: read_profile(p, "wheel")}[kind]
    path.write_text(text)
    with pytest.raises(InputError, match="1_0"):
        read(path)
    path.write_text(text.replace("1_0", "10"))
    read(path)


def test_a_second_writer_is_told_the_first_is_writing_not_that_it_was_interrupted(tmp_path):
    # the second process saw "an interrupted run" while the first still wrote (issue 28)
    from simulator.errors import InputError
    from simulator.io.files import PartialFile

    first = PartialFile(tmp_path / "r.h5", what="run")
    with pytest.raises(InputError, match="is being written by another bogie process"):
        PartialFile(tmp_path / "r.h5", what="run")
    first.abort(keep=True)  # now it is an interrupted run
    with pytest.raises(InputError, match="an interrupted run"):
        PartialFile(tmp_path / "r.h5", what="run")


def test_a_full_disk_under_stdout_names_standard_output(monkeypatch, capsys):
    # `bogie modes > /dev/full` said "cannot write: No space left on device", naming no file (issue 28)
    import errno
    import io
    import sys

    class Full(io.StringIO):
        def write(self, s):
            raise OSError(errno.ENOSPC, "No space left on device")

    capsys.readouterr()
    monkeypatch.setattr(sys, "stdout", Full())
    assert main(["modes"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "bogie: error: cannot write the results to standard output: No space left on device"


def test_a_record_shorter_than_half_a_period_of_the_band_s_lowest_frequency_warns(capsys):
    # issue 28: `--duration 0.05` ran without a word. The smoke scenario's 4 s record spans 0.96 of a
    # period of its band's lowest frequency (0.241 Hz: 200 m at 200 km/h) and does not warn; 0.05 s
    # does (the band's lowest frequency, from the shorter run's track period, is in the JSON)
    import json

    def run(*argv):
        assert main(["simulate", "smoke", "--realisations", "4", "--json", "--quiet", *argv]) == 0
        d = json.loads(capsys.readouterr().out)
        return d["band_hz"][0], d["duration_s"], [w for w in d["warnings"] if "half a period" in w]

    f_lo, T, w = run()
    assert T * f_lo > 0.5 and w == []
    f_lo, T, w = run("--duration", "0.05")
    assert T * f_lo < 0.5 and len(w) == 1
    assert f"lowest frequency {f_lo:.3g} Hz ({0.5 / f_lo:.3g} s)" in w[0] and f"at least {1 / f_lo:.3g} s" in w[0]


def test_a_validation_near_v_c_fails_where_the_expectation_leaves_eq_18(capsys):
    # issue 28: `validate --speed 258.85` passed with sim / eq. (18) = 0.023: only the discrete
    # expectation was compared. Measured at 258 km/h (V_c = 258.85): expectation / eq. (18) - 1 = -4.2 %
    # with a 20 s record (the harmonics 1/(20 s V) apart miss the peak), -0.15 % with 100 s: the
    # first fails saying so, the second passes the model check (tolerance 1 %, MODEL_TOLERANCE)
    import json

    from simulator.analysis.validation import MODEL_TOLERANCE

    def run(duration):
        code = main(["validate", "--speed", "258", "--realisations", "4", "--duration", duration, "--json",
                     "--quiet"])
        return code, json.loads(capsys.readouterr().out)

    code, d = run("20")
    gaps = [c["expected_vs_predicted"] for c in d["outputs"].values()]
    assert code == 1 and not d["passed"] and d["model_tolerance"] == MODEL_TOLERANCE == 0.01
    assert all(-0.05 < g < -0.035 for g in gaps) and not any(c["model_passed"] for c in d["outputs"].values())
    code, d = run("100")
    assert all(abs(c["expected_vs_predicted"]) < 0.005 and c["model_passed"] for c in d["outputs"].values())
    # and the text says why
    assert main(["validate", "--speed", "258", "--realisations", "4", "--duration", "20"]) == 1
    out = capsys.readouterr().out
    assert "part by -4.2 % (centre, front, rear; more than the 1 % accepted)" in out and out.rstrip().endswith("FAILED")


def test_validate_prints_one_json_shape_in_all_three_forms(tmp_path, capsys):
    # issue 28: `validate SCENARIO`, `validate RUN.h5` and `validate --speeds` printed three shapes
    import json

    run = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--realisations", "4", "--out", str(run), "--quiet"]) == 0
    capsys.readouterr()
    shapes = {}
    for kind, argv in (("scenario", ["smoke", "--realisations", "4"]), ("run_file", [str(run)]),
                       ("speeds", ["smoke", "--realisations", "4", "--speeds", "150:200:50"])):
        assert main(["validate", *argv, "--json", "--quiet"]) == 0
        shapes[kind] = json.loads(capsys.readouterr().out)
    common = {"kind", "passed", "convention", "critical_speed_km_h", "skipped_km_h", "statistics_source",
              "integrity_problems", "points"}
    point_keys = None
    for kind, d in shapes.items():
        assert common <= set(d) and d["kind"] == kind and d["passed"] is True
        assert d["critical_speed_km_h"] == pytest.approx(258.85, abs=0.01)  # the Y32's V_c (paper, section 4)
        for p in d["points"]:
            assert list(p)[0] == "speed_km_h" and p["passed"] is True
            point_keys = point_keys or set(p)
            assert set(p) == point_keys
    assert [p["speed_km_h"] for p in shapes["speeds"]["points"]] == [150.0, 200.0]
    assert [p["speed_km_h"] for p in shapes["scenario"]["points"]] == [pytest.approx(200.0)]
    assert shapes["run_file"]["statistics_source"].startswith("recomputed from the stored histories")
    assert shapes["scenario"]["statistics_source"] is None and shapes["speeds"]["integrity_problems"] == []
    # a single validation keeps its point's report at the top level too
    assert shapes["scenario"]["outputs"] == shapes["scenario"]["points"][0]["outputs"]


def test_figures_show_progress_while_they_compute_and_draw(tmp_path, monkeypatch):
    # issue 28: `bogie figures` ran 7 s without a word; now a bar while the 11 figures are computed and
    # one while they are drawn, each reaching its total (the bars' updates recorded through tqdm)
    import sys

    import tqdm

    seen = []

    class Recorder(tqdm.tqdm):
        def refresh(self, *a, **k):
            seen.append((self.desc, self.n, self.total))
            return super().refresh(*a, **k)

    monkeypatch.setattr(tqdm, "tqdm", Recorder)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    for extra in ([], ["--monte-carlo", "--realisations", "2", "--duration", "2"]):
        seen.clear()
        out = tmp_path / f"f{len(extra)}"
        assert main(["figures", "--out", str(out), "--points", "2", *extra]) == 0
        for desc in ("computing figures", "drawing figures"):
            mine = [(n, t) for d, n, t in seen if d == desc]
            assert mine and mine[-1] == (11, 11) and [n for n, _ in mine] == sorted(n for n, _ in mine), desc
        assert len(list(out.iterdir())) == 11


def test_a_distributed_run_says_when_its_workers_had_nothing_to_do():
    # issue 28: 16 realisations make one task; `simulate --local-cluster 2` said "1 tasks on 2 workers"
    from simulator.workflows.distributed import ExecutionReport

    one = ExecutionReport(tasks=1, workers=2, worker_pids={11}).summary()
    assert one.startswith("distributed: 1 task on 2 workers (1 worker process ran tasks); fewer tasks than "
                          "workers, so 1 worker had nothing to do and nothing ran in parallel")
    three = ExecutionReport(tasks=3, workers=4, worker_pids={1, 2, 3}).summary()
    assert "so 1 worker had nothing to do (a task" in three and "nothing ran in parallel" not in three
    enough = ExecutionReport(tasks=8, workers=2, worker_pids={1, 2}).summary()
    assert enough == "distributed: 8 tasks on 2 workers (2 worker processes ran tasks)"


def test_simulate_on_a_cluster_says_what_it_wrote(tmp_path, capsys):
    # issue 28: `simulate --local-cluster 2 --out r.h5` did not say what it wrote (in process it does)
    out = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--local-cluster", "2", "--realisations", "16", "--out", str(out),
                 "--quiet"]) == 0
    text = capsys.readouterr().out
    assert f"wrote {out} (16 realisations, store histories)" in text and "nothing ran in parallel" in text


def test_a_band_beyond_the_track_does_not_choose_the_step():
    # issue 28: band_hz = [0, 1e6] chose the step from 1e6 Hz (1.3e-7 s: 3e10 realisation-steps, an hour)
    # for a spectral track that carries nothing above V / lambda_min = 55.6 m/s / 0.5 m = 111 Hz; the
    # step is now the one of the band that the track carries
    from simulator import load_scenario, plan_from_scenario

    base = load_scenario()
    wide = plan_from_scenario(base.with_overrides({"simulation.band_hz": [0.0, 1e6]}))
    top = plan_from_scenario(base.with_overrides({"simulation.band_hz": [0.0, 200 / 3.6 / 0.5]}))
    assert wide.dt == top.dt > 1e-4 and wide.effective_band_hz == top.effective_band_hz
    # and the default run's step is unchanged (the regression records pin it)
    assert plan_from_scenario(base).dt == pytest.approx(0.0013165714285714284, rel=1e-15)


@pytest.mark.parametrize("command", ["validate", "export"])
def test_a_fifo_or_an_external_link_named_as_a_run_file_is_one_line(command, tmp_path, capsys):
    # issue 28: both blocked validate and export forever (HDF5 opened the FIFO, or followed the link to it)
    import os
    import shutil

    import h5py

    fifo = tmp_path / "fifo.h5"
    os.mkfifo(fifo)
    extra = ["--out", str(tmp_path / "x.csv")] if command == "export" else []
    assert main([command, str(fifo), *extra]) == 2
    assert capsys.readouterr().err.strip() == f"bogie: error: '{fifo}' is a FIFO, not an HDF5 file; give a regular file"
    run = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--realisations", "2", "--out", str(run), "--quiet"]) == 0
    linked = tmp_path / "linked.h5"
    shutil.copy(run, linked)
    with h5py.File(linked, "r+") as f:
        f["output/extra"] = h5py.ExternalLink(str(fifo), "/x")
    capsys.readouterr()
    assert main([command, str(linked), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert "holds an external link /output/extra ->" in err and len(err.splitlines()) == 1


def test_the_speed_sweep_figure_draws_the_frequency_domain_on_a_fine_grid(tmp_path, capsys, drawn):
    # issue 28: it drew the frequency domain as a polyline through the run speeds, the Monte-Carlo
    # points at +-3 SE (the others +-2), clipped its top error bar and did not mark V_c
    from simulator import Y32, load_scenario
    from simulator.model.frequency_response import rms_acceleration
    from simulator.scenario import resolve_scenario_path

    assert main(["validate", "smoke", "--speeds", "100:200:50", "--realisations", "4", "--report", str(tmp_path),
                 "--quiet"]) in (0, 1)
    capsys.readouterr()
    lines = drawn["speed_sweep.png"]
    curves = [(x, y) for x, y in lines if x.size > 100]   # the three frequency-domain curves
    assert len(curves) == 3
    x, y = curves[2]                                      # the rear: eq. (18) at every grid speed
    s = load_scenario(resolve_scenario_path("smoke"))
    lam = (s["track.wavelength_min_m"], s["track.wavelength_max_m"])
    for k in (0, 60, 120):
        want = rms_acceleration(Y32, x[k] / 3.6, s.psd(), tuple(s["simulation.band_hz"]), lam).rms[2]
        assert y[k] == pytest.approx(want, rel=1e-12)
    assert x[0] == 100.0 and x[-1] == 200.0
    vc = [x for x, y in lines if x.size == 2 and x[0] == x[1]]   # the V_c line
    assert vc and vc[0][0] == pytest.approx(258.853, abs=1e-3)


def _saved_figures(monkeypatch):
    import matplotlib.figure

    seen = {}
    real = matplotlib.figure.Figure.savefig

    def savefig(fig, fname, *a, **k):
        seen[str(fname).removesuffix(".partial").rsplit("/", 1)[-1]] = [
            (ax.get_xlim(), ax.get_ylim(), [(ln.get_xdata(), ln.get_ydata()) for ln in ax.get_lines()])
            for ax in fig.axes]
        return real(fig, fname, *a, **k)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    return seen


def test_the_root_locus_shows_every_mode(tmp_path, monkeypatch):
    # issue 28: its window (-20 1/s x 18 Hz) cut 4 of the 6 modes
    from simulator.analysis.figures import paper_figures
    from simulator.plotting import plot_root_locus
    from simulator.scenario import load_scenario

    seen = _saved_figures(monkeypatch)
    data = paper_figures(load_scenario(), points=3)["root_locus"]
    plot_root_locus(tmp_path / "rl.png", data)
    (xlim, ylim, _), = [a for a in seen["rl.png"][:1]]
    lam = data.eigenvalues
    up = lam[lam.imag >= 0]
    assert xlim[0] <= up.real.min() and xlim[1] >= up.real.max()
    assert ylim[0] <= 0.0 and ylim[1] >= (up.imag / (2 * np.pi)).max()


def test_the_bifurcation_figure_draws_no_line_across_a_jump(tmp_path, monkeypatch):
    # issue 28: the up branch was joined across its jump (straight run -> cycle) by a diagonal
    from simulator.plotting import plot_bifurcation

    seen = _saved_figures(monkeypatch)
    pts = [{"speed_km_h": v, "amplitude_m": a, "unbounded": False} for v, a in
           ((240.0, 0.0), (250.0, 0.0), (260.0, 9.5e-3), (270.0, 9.7e-3))]
    plot_bifurcation(tmp_path / "b.png", {"branches": [{"direction": "up", "points": pts}], "threshold_m": 5e-4,
                                          "linear_critical_speed_km_h": 258.9, "nonlinear_critical_speed_km_h": None})
    (_, _, lines), = seen["b.png"]
    x, y = lines[0]
    assert np.isnan(x[2]) and np.isnan(y[2])            # a gap between 250 (off the cycle) and 260 (on it)
    assert list(x[[0, 1, 3, 4]]) == [240.0, 250.0, 260.0, 270.0]


def test_one_figure_is_asked_for_one_way(tmp_path, capsys):
    # issue 28: bifurcation and assess drew FILE.png beside --out F.h5 (with --format), track, sweep,
    # comfort and contact-geometry took --plot FILE.ext: now every command that draws one figure takes
    # --plot FILE.ext, --out writes the data file alone, and --format there is refused saying so
    import h5py

    out, fig = tmp_path / "b.h5", tmp_path / "b.svg"
    assert main(["bifurcation", "--nonlinear", "--speeds", "200:220:20", "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.h5"]
    assert main(["bifurcation", "--nonlinear", "--speeds", "200:220:20", "--plot", str(fig), "--quiet"]) == 0
    assert fig.read_text().lstrip().startswith("<?xml")
    with h5py.File(out) as f:
        assert f.attrs["format"] == "bogie-hunting-bifurcation"
    capsys.readouterr()
    for argv in (["bifurcation", "--nonlinear", "--speeds", "200:220:20", "--out", str(tmp_path / "c.h5")],
                 ["assess", "smoke", "--speeds", "200:200:10", "--out", str(tmp_path / "c.h5")]):
        assert main([*argv, "--format", "pdf"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("bogie: error: --format 'pdf': the figure is --plot FILE.png|pdf|svg")
        assert not (tmp_path / "c.h5").exists()
    from simulator.cli import build_parser

    parser = build_parser()
    for name in ("track", "sweep", "bifurcation", "assess", "comfort", "contact-geometry"):
        sub = parser._subparsers._group_actions[0].choices[name]
        assert any("--plot" in a.option_strings for a in sub._actions), name
