"""Every shipped scenario loads and runs (shortened with overrides)."""

import dataclasses
import json
import math

import numpy as np
import pytest

from conftest import SCENARIOS
from simulator.analysis import sweep
from simulator.cli import main
from simulator.analysis.figures import coarsen
from simulator.scenario import default_scenario_text, load_scenario

SHIPPED = sorted(p.name for p in SCENARIOS.glob("*.toml"))
SWEEPS = [n for n in SHIPPED if load_scenario(SCENARIOS / n).sweep]
SINGLE = [n for n in SHIPPED if n not in SWEEPS and load_scenario(SCENARIOS / n).vehicle_name == "y32-bogie"]
#: Scenarios of other vehicles: every command but the paper's figures takes them.
OTHER_VEHICLES = [n for n in SHIPPED if n not in SWEEPS and n not in SINGLE]
SHORT = ["--set", "simulation.duration_s=2.0", "--set", "simulation.warm_up_s=0.5", "--set", "simulation.dt_s=0.002"]


def test_the_expected_scenarios_are_shipped_and_documented():
    expected = {"y32-200kmh.toml", "smoke.toml", "smoke-sweep.toml", "y32-speed-sweep.toml",
                "y32-critical-speed-vs-kx.toml", "y32-kx-sweep-200kmh.toml", "y32-kx-sweep-speeds.toml",
                "y32-high-irregularity.toml", "measured-track-example.toml"}
    assert expected <= set(SHIPPED)
    readme = (SCENARIOS / "README.md").read_text()
    for name in SHIPPED:
        assert f"`{name}`" in readme, name
    assert "## `[sweep]`" in readme
    assert (SCENARIOS / "y32-200kmh.toml").read_text() == default_scenario_text()


@pytest.mark.parametrize("name", SWEEPS)
def test_sweep_scenarios_run(name):
    s = load_scenario(SCENARIOS / name)
    axes = sweep.parse_sweep(s.sweep, s)
    short = dataclasses.replace(s, sweep={a.key: list(coarsen(a.values, 2)) for a in axes})
    r = sweep.run_sweep(short)
    assert r.shape == tuple(min(2, len(a.values)) for a in axes) and r.convention == "paper"
    assert np.all(np.isfinite(r.critical_speed))
    assert np.all(np.isfinite(r.predicted[r.stable])) and np.all(np.isnan(r.predicted[~r.stable]))


def test_study_scenarios_hold_the_papers_axes():
    def values(name, key):
        s = load_scenario(SCENARIOS / name)
        return next(a.values for a in sweep.parse_sweep(s.sweep, s) if a.name == key)

    assert values("y32-speed-sweep.toml", "speed_km_h")[::40] == (50.0, 250.0)
    kx = values("y32-critical-speed-vs-kx.toml", "k_x")
    assert kx[0] == pytest.approx(1e6) and kx[-1] == pytest.approx(1e8)
    assert np.allclose(np.diff(np.log(kx)), math.log(100) / (len(kx) - 1))  # log-spaced
    for name in ("y32-critical-speed-vs-kx.toml", "y32-kx-sweep-200kmh.toml", "y32-kx-sweep-speeds.toml"):
        assert values(name, "k_y") == (4e6, 7e6, 10e6)
    assert values("y32-kx-sweep-200kmh.toml", "k_x")[::38] == (5e6, 100e6)
    assert values("y32-kx-sweep-speeds.toml", "speed_km_h") == (100.0, 150.0, 200.0)


@pytest.mark.parametrize("name", SINGLE)
def test_single_scenarios_simulate_and_predict(name, capsys):
    path = str(SCENARIOS / name)
    code = main(["simulate", path, *SHORT, "--set", "simulation.realisations=2", "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["convention"] == "paper"
    for point in ("centre", "front", "rear"):
        r = d["rms_acceleration_m_s2"][point]
        assert r["simulated"] > 0 and r["predicted"] > 0
    assert main(["predict", path, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["convention"] == "paper"


@pytest.mark.parametrize("name", OTHER_VEHICLES)
def test_other_vehicle_scenarios_predict_simulate_and_refuse_the_papers_figures(name, capsys):
    path = str(SCENARIOS / name)
    assert main(["predict", path, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["vehicle"] == load_scenario(path).vehicle_name and d["convention"] == "paper"
    assert all(v["rms"] > 0 for v in d["outputs"].values())
    code = main(["simulate", path, *SHORT, "--set", "simulation.realisations=2", "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["vehicle"] == load_scenario(path).vehicle_name
    assert all(r["simulated"] > 0 and r["predicted"] > 0 for r in d["rms_acceleration_m_s2"].values())
    # the paper's figures are the paper's bogie's: refused in one line, exit 2, before anything is written
    assert main(["figures", path, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "runs the paper's bogie (y32-bogie) only" in err and len(err.strip().splitlines()) == 1


def test_high_irregularity_scales_the_response(capsys):
    a = load_scenario(SCENARIOS / "y32-high-irregularity.toml")
    b = load_scenario(SCENARIOS / "y32-200kmh.toml")
    assert a["track.level"] == "high" and b["track.level"] == "low"
    ra = sweep.frequency_task(a.to_toml(), {})["rms_acceleration_m_s2"]
    rb = sweep.frequency_task(b.to_toml(), {})["rms_acceleration_m_s2"]
    # Linear model: the r.m.s. scales exactly with sqrt(A); the two runs differ only in the level A
    # (eq. 15), so the ratio is exact up to rounding (measured 1.8e-15); 1e-12 leaves room for the
    # summation order of another BLAS. (It was 1e-3, which a 0.1 % error in the level would pass.)
    np.testing.assert_allclose(ra / rb, math.sqrt(6.125 / 2.119), rtol=1e-12)


def test_measured_example_profile():
    from simulator.io.measured import read_measured

    s = load_scenario(SCENARIOS / "measured-track-example.toml")
    assert s["track.psd"] == "measured" and s["track.file"].endswith("measured-track-example.csv")
    csv = SCENARIOS / "measured-track-example.csv"
    head = csv.read_text().splitlines()[:6]
    assert head[0].startswith("#") and any("x_m,eta_m" == ln for ln in head)
    assert any("make_measured_track_example.py" in ln for ln in head)
    prof = read_measured(csv)
    assert np.allclose(np.diff(prof.x), 0.25) and prof.x[-1] >= 2000.0
    rms = float(np.sqrt(np.mean(prof.eta ** 2)))
    assert 2e-4 < rms < 5e-3  # millimetres: alignment in metres, as the header says


def test_every_shipped_scenario_is_installed_and_found_by_name(capsys, tmp_path, monkeypatch):
    # Issue 16, item 3: scenarios/ travels with the package (simulator/data/scenarios links to it,
    # and a wheel carries copies), and every command takes a shipped scenario by name.
    from simulator.scenario import shipped_scenarios

    shipped = shipped_scenarios()
    assert sorted(shipped) == sorted(p.stem for p in SCENARIOS.glob("*.toml"))
    for name, path in shipped.items():
        assert path.read_bytes() == (SCENARIOS / f"{name}.toml").read_bytes(), name
    monkeypatch.chdir(tmp_path)  # outside the repository
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in shipped)
    assert main(["critical-speed", "smoke", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["critical_speed_m_s"] > 0
    assert main(["simulate", "measured-track-example.toml", "--json", "--quiet", "--realisations", "2",
                 "--duration", "5"]) == 0  # its profile is found beside the installed scenario
    capsys.readouterr()


def test_scenarios_copies_a_scenario_with_its_files(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["scenarios", "tabulated-psd", "--out", "mine"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert (tmp_path / "mine" / "tabulated-psd.toml").is_file()
    assert (tmp_path / "mine" / "data" / "ore-low-tabulated.csv").is_file()
    assert main(["predict", "mine/tabulated-psd.toml", "--json"]) == 0  # the copy runs where it is
    capsys.readouterr()
    code = main(["scenarios", "tabulated-psd", "--out", "mine"])
    err = capsys.readouterr().err
    assert code == 2 and "exists; use --force" in err and len(err.strip().splitlines()) == 1
    code = main(["scenarios", "nosuch"])
    err = capsys.readouterr().err
    assert code == 2 and "no shipped scenario 'nosuch'" in err
    code = main(["simulate", "nosuch"])
    err = capsys.readouterr().err
    assert code == 2 and "nor is it a shipped scenario" in err and len(err.strip().splitlines()) == 1
