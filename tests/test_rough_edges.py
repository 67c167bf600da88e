"""Issue 28's small rough edges, each with a test that failed before its fix (checked on the old code)."""

from __future__ import annotations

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
