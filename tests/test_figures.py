"""The paper's figures: their data agree with the functions they come from; the files are written."""

import json

import numpy as np
import pytest

from simulator.analysis import figures
from simulator.cli import main
from simulator.model.frequency_response import frequency_response, rms_acceleration
from simulator.scenario import load_scenario
from simulator.model.stability import critical_speed, critical_speed_sweep, eigenvalues

KX = np.array([5e6, 20e6, 50e6, 100e6])


@pytest.fixture(scope="module")
def s():
    return load_scenario()


def test_point_labels_match_plotting():
    from simulator.plotting import POINT_LABELS

    assert figures.POINT_LABELS == POINT_LABELS


def test_fig3_is_critical_speed_sweep(s):
    d = figures.fig3_critical_speed(s, KX)
    assert list(d.curves) == ["k_y = 4 MN/m", "k_y = 7 MN/m", "k_y = 10 MN/m"]
    for ky, y in zip(figures.KY_VALUES_N_M, d.curves.values()):
        np.testing.assert_array_equal(y, critical_speed_sweep(s.vehicle.replace(k_y=ky), "k_x", KX))
    assert d.x_scale == 1e-6 and d.y_scale == 3.6 and "[MN/m]" in d.x_label and "[km/h]" in d.y_label
    # the paper's value at the reference k_x = 50 MN/m, k_y = 7 MN/m (within 0.5 %: ERRATA.md)
    assert d.curves["k_y = 7 MN/m"][2] * 3.6 == pytest.approx(259.45, rel=5e-3)


def test_fig4_fig5_are_the_frequency_response(s):
    f = np.linspace(0, 20, 41)
    d = figures.fig4_frequency_response(s, f)
    H = np.abs(frequency_response(s.vehicle, 200 / 3.6, f).points)
    for i, label in enumerate(("frame centre", "above front wheelset", "above rear wheelset")):
        np.testing.assert_array_equal(d.curves[label], H[:, i])
    d5 = figures.fig5_frequency_response(s)
    assert d5.x[0] == 2.0 and d5.x[-1] == 4.0
    peak = d5.x[np.argmax(d5.curves["frame centre"])]
    assert peak == pytest.approx(2.94, rel=0.02)  # the paper's dominant frequency (ERRATA.md: 1-2 %)
    # Fig. 5's point: rear above front above centre near the peak
    i = np.argmax(d5.curves["frame centre"])
    assert d5.curves["above rear wheelset"][i] > d5.curves["above front wheelset"][i] > d5.curves["frame centre"][i]


def test_fig6_is_rms_acceleration(s):
    v = np.array([50.0, 150.0, 200.0, 250.0, 270.0])
    d = figures.fig6_rms_vs_speed(s, v)
    assert d.convention == "paper" and "convention 'paper'" in d.title
    np.testing.assert_array_equal(d.x, v / 3.6)
    for k, V in enumerate(v[:4] / 3.6):
        rms = rms_acceleration(s.vehicle, V, s.psd(), (0.0, 20.0)).rms
        assert [d.curves[lab][k] for lab in figures.POINT_LABELS.values()] == list(rms)
    assert all(np.isnan(y[4]) for y in d.curves.values())  # 270 km/h > V_c
    rear = d.curves["above rear wheelset"]
    assert np.all(np.diff(rear[:4]) > 0)  # grows with speed (Fig. 6)


def test_figs7_to_12_are_rms_acceleration(s):
    grid = figures.kx_grid(s, KX, figures.KY_VALUES_N_M, figures.FIG10_SPEEDS_KM_H)
    d7 = figures.fig7_9_rms_vs_kx(s, 4e6, 200.0, KX, grid)
    d9 = figures.fig7_9_rms_vs_kx(s, 10e6, 200.0, KX, grid)
    d11 = figures.fig10_12_rear_vs_kx(s, 7e6, figures.FIG10_SPEEDS_KM_H, KX, grid)
    assert d7.key.startswith("fig07") and d9.key.startswith("fig09") and d11.key.startswith("fig11")
    assert list(d11.curves) == ["V = 100 km/h", "V = 150 km/h", "V = 200 km/h"]
    for c, kx in enumerate(KX):
        p = s.vehicle.replace(k_x=kx, k_y=4e6)
        vc = critical_speed(p, v_max=250).speed
        if 200 / 3.6 < vc:
            rms = rms_acceleration(p, 200 / 3.6, s.psd()).rms
            assert d7.curves["above rear wheelset"][c] == rms[2] and d7.curves["frame centre"][c] == rms[0]
        else:
            assert np.isnan(d7.curves["above rear wheelset"][c])
        p = s.vehicle.replace(k_x=kx, k_y=7e6)
        assert d11.curves["V = 150 km/h"][c] == rms_acceleration(p, 150 / 3.6, s.psd()).rms[2]
    # a standalone call gives the same numbers as the shared grid
    alone = figures.fig7_9_rms_vs_kx(s, 10e6, 200.0, KX)
    for k in d9.curves:
        np.testing.assert_array_equal(alone.curves[k], d9.curves[k])


def test_root_locus_hunting_mode_crosses_at_vc(s):
    d = figures.root_locus(s, np.linspace(100, 300, 41))
    vc = critical_speed(s.vehicle, v_max=250).speed
    assert d.critical_speed == pytest.approx(vc, rel=1e-6)
    np.testing.assert_allclose(np.sort_complex(d.eigenvalues[3]), np.sort_complex(eigenvalues(s.vehicle, d.speeds[3])))
    assert np.all(d.hunting.real[d.speeds < vc * 0.99] < 0) and np.all(d.hunting.real[d.speeds > vc * 1.01] > 0)
    assert np.all(d.hunting.imag > 0)


def test_bogie_figures_writes_every_file(tmp_path, capsys, drawn):
    out = tmp_path / "figs"
    code = main(["figures", "--out", str(out), "--points", "4", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["convention"] == "paper" and not d["monte_carlo"]
    names = sorted(p.name for p in out.iterdir())
    assert len(names) == 11 and "root_locus.png" in names
    assert [n[:5] for n in names[:10]] == [f"fig{k:02d}" for k in range(3, 13)]
    for p in out.iterdir():
        assert p.read_bytes()[:4] == b"\x89PNG"
        # every figure drew data: a line of --points 4 finite values at least (a blank axes has none)
        assert any(np.isfinite(y).sum() >= 4 for _, y in drawn[p.name]), p.name


@pytest.mark.slow  # ~15-30 s: 14 Monte-Carlo points; the fast suite covers the markers below
def test_bogie_figures_monte_carlo_tiny(tmp_path, capsys):
    out = tmp_path / "mc"
    code = main(["figures", "--out", str(out), "--points", "2", "--monte-carlo", "--realisations", "2",
                 "--duration", "1", "--format", "pdf", "--quiet", "--set", "simulation.dt_s=0.002"])
    text = capsys.readouterr().out
    assert code == 0 and "Monte Carlo at 14 points" in text and "PSD convention 'paper'" in text
    files = list(out.iterdir())
    assert len(files) == 11 and all(p.suffix == ".pdf" and p.read_bytes()[:4] == b"%PDF" for p in files)


def test_monte_carlo_markers_come_from_the_sweeps(s, tmp_path, drawn):
    mc = figures.monte_carlo_scenario(s, 2, 1.0, seed=5).with_overrides(
        {"simulation.warm_up_s": 0.5, "simulation.dt_s": 0.002})
    r1, r2 = figures.monte_carlo_sweeps(mc, speeds_km_h=(150.0,), k_x=(20e6, 50e6), k_y=(7e6,),
                                        kx_speeds_km_h=(200.0,))
    figs = {"fig06_rms_vs_speed": figures.fig6_rms_vs_speed(s, [150.0]),
            "fig08": figures.fig7_9_rms_vs_kx(s, 7e6, 200.0, KX)}
    figures.add_monte_carlo(figs, r1, r2)
    x, y, se = figs["fig06_rms_vs_speed"].monte_carlo["above rear wheelset (Monte Carlo, +-2 SE)"]
    assert x[0] == pytest.approx(150 / 3.6) and y[0] == r1.mc_rms[0, 2] and se[0] == r1.mc_standard_error[0, 2]
    x, y, se = figs["fig08"].monte_carlo["frame centre (Monte Carlo, +-2 SE)"]
    np.testing.assert_array_equal(x, [20e6, 50e6])
    np.testing.assert_array_equal(y, r2.mc_rms[0, 0, :, 0])
    assert np.all(se > 0)
    from simulator.plotting import plot_figure_data

    d = figs["fig08"]
    assert plot_figure_data(tmp_path / "f.png", d).exists()
    # the drawn lines are the data in the axis units: every curve, and the markers (centre of each bar)
    lines = drawn["f.png"]
    expected = [(np.asarray(d.x) * d.x_scale, np.asarray(y) * d.y_scale) for y in d.curves.values()]
    expected += [(np.asarray(x) * d.x_scale, np.asarray(y) * d.y_scale) for x, y, _ in d.monte_carlo.values()]
    for ex, ey in expected:
        assert any(x.shape == ex.shape and np.array_equal(x, ex) and np.array_equal(y, ey) for x, y in lines)


def test_figures_axes_match_the_shipped_scenarios(scenarios_dir):
    from simulator.analysis.sweep import parse_sweep

    def axes(name):
        sc = load_scenario(scenarios_dir / name)
        return {a.name: np.array(a.values) for a in parse_sweep(sc.sweep, sc)}, sc

    a, _ = axes("y32-critical-speed-vs-kx.toml")
    np.testing.assert_allclose(a["k_x"], figures.FIG3_KX_N_M, rtol=1e-12)
    np.testing.assert_array_equal(a["k_y"], figures.KY_VALUES_N_M)
    a, _ = axes("y32-speed-sweep.toml")
    np.testing.assert_allclose(a["speed_km_h"], figures.FIG6_SPEEDS_KM_H, rtol=1e-12)
    a, sc = axes("y32-kx-sweep-200kmh.toml")
    np.testing.assert_allclose(a["k_x"], figures.KX_SWEEP_N_M, rtol=1e-12)
    assert sc["speed_km_h"] == 200.0
    a, _ = axes("y32-kx-sweep-speeds.toml")
    np.testing.assert_allclose(a["k_x"], figures.KX_SWEEP_N_M, rtol=1e-12)
    np.testing.assert_array_equal(a["speed_km_h"], figures.FIG10_SPEEDS_KM_H)


def test_figure_data_need_no_matplotlib_nor_h5py():
    import subprocess
    import sys

    code = ("import sys; from simulator.scenario import load_scenario; import simulator.analysis.figures as f; "
            "import simulator.cli.sweep, simulator.cli.figures; "
            "f.fig6_rms_vs_speed(load_scenario(), [100.0]); "
            "print(sorted(m for m in ('matplotlib', 'h5py', 'numba') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
