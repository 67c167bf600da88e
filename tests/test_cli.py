import json
import subprocess
import sys

import numpy as np
import pytest

from simulator.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_critical_speed_json(capsys):
    code, out, _ = run(capsys, "critical-speed", "--json")
    data = json.loads(out)
    assert code == 0
    assert abs(data["critical_speed_km_h"] - 259.45) / 259.45 < 0.005
    assert data["critical_speed_m_s"] * 3.6 == pytest.approx(data["critical_speed_km_h"])
    assert data["hunting_frequency_hz"] > 0


def test_modes_json(capsys):
    code, out, _ = run(capsys, "modes", "--speed", "200", "--json")
    data = json.loads(out)
    assert code == 0 and data["stable"] and len(data["modes"]) >= 6
    assert {"frequency_hz", "damping_ratio", "dominant"} <= set(data["modes"][0])


def test_predict_json_and_conventions(capsys):
    code, out, _ = run(capsys, "predict", "--speed", "200", "--json")
    a = json.loads(out)
    assert code == 0 and a["convention"] == "paper" and a["band_hz"] == [0.0, 20.0]
    assert set(a["rms_acceleration_m_s2"]) == {"centre", "front", "rear"}
    assert abs(a["peak_frequency_hz"] - 2.94) / 2.94 < 0.02
    code, out, _ = run(capsys, "predict", "--speed", "200", "--convention", "one-sided", "--json")
    b = json.loads(out)
    assert b["convention"] == "one-sided"
    ratio = b["rms_acceleration_m_s2"]["rear"] ** 2 / a["rms_acceleration_m_s2"]["rear"] ** 2
    assert ratio == pytest.approx(3.141592653589793, rel=1e-12)


def test_predict_writes_curves(tmp_path, capsys):
    import h5py
    import numpy as np

    out = tmp_path / "curves.csv"
    assert run(capsys, "predict", "--out", str(out), "--points", "11")[0] == 0
    lines = out.read_text().splitlines()
    assert "# convention: paper" in lines
    header = next(ln for ln in lines if not ln.startswith("#"))
    assert header.startswith("frequency_hz,H_centre_m_per_m")
    rows = np.loadtxt([ln for ln in lines if not ln.startswith("#")][1:], delimiter=",")
    assert rows.shape == (11, 7)
    np.testing.assert_allclose(rows[:, 0], np.linspace(0, 20, 11))
    h5 = tmp_path / "curves.h5"
    assert run(capsys, "predict", "--out", str(h5), "--points", "11")[0] == 0
    with h5py.File(h5) as f:
        assert f.attrs["format"] == "bogie-hunting-curves"
        assert all("units" in f[k].attrs for k in f)
        np.testing.assert_allclose(f["acceleration_psd_rear_m2_s4_per_hz"][:], rows[:, 6], rtol=1e-9)


@pytest.mark.parametrize("argv, fragment", [
    # k_x = 0 is accepted (issue 27: zero is unusual, not unphysical); the model is then unstable at 200 km/h
    (["predict", "--set", "k_x=0"], "the model is not stable at 200 km/h"),
    (["predict", "--set", "k_x=-1e6"], "vehicle.k_x"),
    (["predict", "--set", "k_x=nan"], "vehicle.k_x"),
    (["predict", "--set", "kx=1"], "unknown scenario key 'kx'"),
    (["predict", "--set", "oops"], "malformed"),
    (["predict", "--speed", "0"], "speed_km_h = 0.0"),
    (["predict", "--speed", "-5"], "speed_km_h"),
    (["predict", "--speed", "300"], "critical speed"),
    (["predict", "--level", "huge"], "track.level"),
    (["predict", "--convention", "two-sided"], "track.convention"),
    (["predict", "no-such-file.toml"], "does not exist"),
    (["modes", "--speed", "abc"], "invalid float value"),
    (["frobnicate"], "unknown command 'frobnicate'"),
])
def test_bad_input_one_line_exit_2(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert fragment in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_broken_scenario_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle]\nk_x = 'soft'\n")
    code, _, err = run(capsys, "predict", str(bad))
    assert code == 2 and "bad.toml" in err and "line 2" in err and "vehicle.k_x" in err


def test_debug_shows_traceback():
    r = subprocess.run([sys.executable, "-m", "simulator", "predict", "--speed", "0", "--debug"],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "Traceback" in r.stderr
    r = subprocess.run([sys.executable, "-m", "simulator", "predict", "--speed", "0"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_help_and_version(capsys):
    assert run(capsys, "--help")[0] == 0
    code, out, _ = run(capsys, "--version")
    assert code == 0 and "bogie-hunting" in out


# Issue 16: a command line that helps ------------------------------------------------------------------

def test_misspelt_keys_and_commands_get_a_suggestion(capsys, tmp_path):
    from simulator.cli import main

    cases = [(["critical-speed", "--set", "kx=20e6"], "(did you mean 'k_x'?)"),
             (["simulat"], "(did you mean 'simulate'?)"),
             (["critical-speed", "--set", "track.levl=high"], "(did you mean 'track.level'?)")]
    bad = tmp_path / "v.toml"
    bad.write_text("[vehicel]\nk_x = 1\n")
    cases.append((["critical-speed", str(bad)], "(did you mean 'vehicle'?)"))
    for argv, fragment in cases:
        code = main(argv)
        err = capsys.readouterr().err
        assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, (argv, err)
    assert main(["critical-speed", "--set", "zzzz=1"]) == 2
    assert "did you mean" not in capsys.readouterr().err  # nothing close: no guess


def test_modes_shapes_are_the_eigenvectors_normalised(capsys):
    # The printed shape of each mode against an independent eigen-decomposition of A (scipy): the
    # displacement part, angles times a, divided by its largest component. 1e-8: eigenvectors of a
    # non-symmetric 12x12 matrix agree to about cond * eps between the two solvers.
    import scipy.linalg

    from simulator.cli import main
    from simulator.model.matrices import COORDINATES, state_space
    from simulator.model.parameters import BogieParameters

    assert main(["modes", "--shapes", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    p = BogieParameters()
    lam, vec = scipy.linalg.eig(state_space(p, 200 / 3.6).A)
    scale = np.array([1.0, p.a, 1.0, p.a, 1.0, p.a])
    for m in d["modes"]:
        k = int(np.argmin(np.abs(lam - complex(m["eigenvalue_real"], m["eigenvalue_imag"]))))
        v = vec[:6, k] * scale
        v = v / v[np.argmax(np.abs(v))]
        got = np.array([m["shape"][c]["amplitude"] * np.exp(1j * np.radians(m["shape"][c]["phase_deg"]))
                        for c in COORDINATES])
        np.testing.assert_allclose(got, v, atol=1e-8)
        assert max(s["amplitude"] for s in m["shape"].values()) == pytest.approx(1.0)
    names = [m["name"] for m in d["modes"]]
    assert sum(n.startswith("hunting:") for n in names) == 1
    hunting = next(m for m in d["modes"] if m["name"].startswith("hunting:"))
    # the hunting mode is the slowest-decaying oscillatory one: the one that crosses the axis at V_c
    assert hunting["eigenvalue_real"] == max(m["eigenvalue_real"] for m in d["modes"] if m["frequency_hz"] > 0)


def test_parameters_names_each_value_and_its_source(capsys):
    from simulator.cli import main

    assert main(["parameters", "y32-high-irregularity", "--set", "k_x=20e6", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)["parameters"]
    assert d["k_x"] == {"value": 20e6, "unit": "N/m", "description": d["k_x"]["description"], "source": "--set"}
    assert d["m_b"]["source"].startswith("Y32") and d["m_b"]["value"] == 3700.0
    assert set(d) == {"m_b", "I_b", "m_0", "I_0", "k_x", "k_y", "c_x", "c_y", "e", "a", "b", "r", "gamma_e",
                      "kappa", "Q"}


def test_writes_say_what_they_wrote(capsys, tmp_path):
    from simulator.cli import main

    out = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--out", str(out), "--quiet"]) == 0
    assert f"wrote {out} (4 realisations, store histories)" in capsys.readouterr().out


def test_sweep_table_orders_outputs_as_predict_does(capsys):
    # One output order everywhere (centre, front, rear, as predict and simulate) and one header style.
    from simulator.cli import main

    assert main(["sweep", "smoke-sweep"]) == 0
    lines = capsys.readouterr().out.splitlines()
    header = lines[1].split()
    assert header[header.index("stable") + 1:header.index("stable") + 4] == ["centre", "front", "rear"]
    assert "speed [km/h]" in lines[1] and "speed_km_h [km/h]" not in lines[1]
    # the last row is the Y32 at 200 km/h: its values in predict's order
    assert main(["predict", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)["rms_acceleration_m_s2"]
    row = lines[-2].split()
    assert [float(v) for v in row[4:7]] == pytest.approx([d["centre"], d["front"], d["rear"]], abs=5e-6)


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "r.h5"
    assert main(["simulate", "smoke", "--store", "all", "--out", str(path), "--quiet"]) == 0
    return path


@pytest.mark.parametrize("argv", [
    ["critical-speed"], ["modes"], ["parameters"], ["predict"], ["scenarios"], ["sweep", "smoke-sweep"],
    ["simulate", "smoke"], ["validate", "RUN"], ["export", "RUN", "--time", "0:0.05"],
    ["track", "--length", "2", "--dx", "0.1"], ["bifurcation", "--nonlinear", "--speeds", "200:210:10"],
    ["assess", "smoke", "--duration", "12"],
], ids=lambda a: a[0])
def test_json_alone_prints_one_object_for_every_command(capsys, smoke_run, argv):
    # issue 16: "--json works on its own wherever a result can be printed" (track and export refused it
    # without --out); stdout must be exactly one JSON object, nothing else around it
    argv = [str(smoke_run) if a == "RUN" else a for a in argv]
    code, out, _ = run(capsys, *argv, "--json")
    assert code == 0
    assert isinstance(json.loads(out), dict)


def test_track_and_export_json_alone_carry_the_values_a_file_would(capsys, tmp_path, smoke_run):
    from simulator.io.runs import open_run

    # track: the profiles printed equal those written to HDF5 with the same seed (same code path after
    # synthesis, float64 both ways: exact)
    code, out, _ = run(capsys, "track", "--length", "3", "--dx", "0.1", "--realisations", "2", "--json")
    d = json.loads(out)
    assert code == 0 and d["profiles"] == 2 and d["samples"] == 31 and d["units"]["eta_m"] == "m"
    assert main(["track", "--length", "3", "--dx", "0.1", "--realisations", "2", "--out", str(tmp_path / "t.h5"),
                 "--quiet"]) == 0
    import h5py

    with h5py.File(tmp_path / "t.h5") as f:
        names = [k for k in f if isinstance(f[k], h5py.Dataset) and f[k].ndim == 2]
        assert names, list(f)
        np.testing.assert_array_equal(np.asarray(d["eta_m"]), f[names[0]][()])
    np.testing.assert_allclose(d["x_m"], 0.1 * np.arange(31), rtol=0, atol=1e-15)
    # export: every printed value is the stored one (repr of float64 round-trips exactly)
    code, out, _ = run(capsys, "export", str(smoke_run), "--channels", "eta_front,frame_acceleration_rear",
                       "--realisations", "1,3", "--time", "0:0.2", "--json")
    d = json.loads(out)
    assert code == 0 and d["realisations"] == [1, 3]
    with open_run(smoke_run) as r:
        n = len(d["time_s"])
        assert d["time_s"][1] == pytest.approx(r.dt, rel=1e-15) and (n - 1) * r.dt < 0.2 <= n * r.dt
        for c in ("eta_front", "frame_acceleration_rear"):
            assert d["channels"][c]["unit"] == r.channels[c][1]
            for j, k in enumerate((1, 3)):
                np.testing.assert_array_equal(d["channels"][c]["values"][j], r.read(c, k, slice(0, n)))
    # without --out or --json both still refuse, in one line naming the way out
    for argv in (["track", "--length", "3"], ["export", str(smoke_run)]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and "--json" in err and len(err.strip().splitlines()) == 1


def test_assess_refuses_a_short_record_before_running(capsys, monkeypatch):
    # the linear model's band is known beforehand: a record shorter than the filter edges is refused
    # before any ensemble runs (it used to run 9 s first)
    import simulator.engine.ensemble as ensemble

    def no_run(*a, **k):
        raise AssertionError("ran an ensemble")

    monkeypatch.setattr(ensemble, "run_ensemble", no_run)
    code, _, err = run(capsys, "assess", "smoke")
    assert code == 2 and "shorter than the filter's edges" in err


def test_validate_of_a_measured_track_lets_the_psd_criteria_decide(capsys):
    # One measured profile is one realisation: the r.m.s. criterion has no standard error and used to
    # fail every such run, right physics or not. It is now "not applicable" (null); the level z and bin
    # criteria decide (their failure on wrong physics: tests/test_negative_validation.py, measured track).
    code, out, _ = run(capsys, "validate", "measured-track-example", "--json")
    d = json.loads(out)
    assert d["realisations"] == 1
    assert all(c["rms_passed"] is None for c in d["outputs"].values())
    assert code == 0 and d["passed"] is True
    code, out, _ = run(capsys, "validate", "measured-track-example")
    assert code == 0 and "r.m.s. criterion not applicable" in out and " n/a " in out


def test_validate_report_says_what_it_wrote(capsys, tmp_path, smoke_run):
    # issue 16: "every write says what it wrote" (validate --report wrote its plots silently)
    rep = tmp_path / "rep"
    code, out, _ = run(capsys, "validate", str(smoke_run), "--report", str(rep), "--format", "svg")
    assert f"wrote {rep / 'psd.svg'}, {rep / 'rms.svg'}" in out
    assert (rep / "psd.svg").exists() and (rep / "rms.svg").exists()
    code, out, _ = run(capsys, "validate", str(smoke_run), "--report", str(rep), "--json")
    assert json.loads(out)["report"] == [str(rep / "psd.png"), str(rep / "rms.png")]
