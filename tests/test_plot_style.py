"""The one figure style (issue 16): every figure in PNG (300 dpi), PDF and SVG; no title unless asked;
curves told apart without colour; the reference frequencies and speeds marked; symbols typeset."""

import struct

import numpy as np
import pytest

from simulator.analysis import figures
from simulator.scenario import load_scenario

plotting = pytest.importorskip("simulator.plotting")


@pytest.fixture(scope="module")
def s():
    return load_scenario()


@pytest.fixture
def captured(monkeypatch):
    """The figures handed to the writer (still open), and the files written."""
    got = []
    save = plotting._save

    def keep(fig, path):
        got.append((fig, path))
        import matplotlib.pyplot as plt

        # save a copy without closing, so that the test can read the figure afterwards
        close = plt.close
        plt.close = lambda *a, **k: None
        try:
            return save(fig, path)
        finally:
            plt.close = close

    monkeypatch.setattr(plotting, "_save", keep)
    return got


def _png_size_and_dpi(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    i = data.find(b"pHYs")
    ppm_x = struct.unpack(">I", data[i + 4:i + 8])[0]
    return (w, h), ppm_x * 0.0254  # pixels per metre -> dots per inch


@pytest.mark.parametrize("fmt, magic", [("png", b"\x89PNG"), ("pdf", b"%PDF"), ("svg", b"<?xml")])
def test_every_figure_in_every_format(tmp_path, s, fmt, magic):
    f = np.linspace(0.0, 20.0, 81)
    figs = {"fig04": figures.fig4_frequency_response(s, f), "fig06": figures.fig6_rms_vs_speed(s, [100.0, 200.0]),
            "root_locus": figures.root_locus(s, np.linspace(100.0, 300.0, 11))}
    paths = plotting.plot_paper_figures(tmp_path, figs, fmt)
    assert [p.name for p in paths] == [f"{k}.{fmt}" for k in figs]
    for p in paths:
        assert p.read_bytes()[:len(magic)] == magic
    if fmt == "png":
        (w, h), dpi = _png_size_and_dpi(paths[0])
        assert dpi == pytest.approx(300.0, abs=0.5)  # pHYs holds whole pixels per metre: 11811 -> 299.99
        assert w > 1500  # 6.4 in at 300 dpi less the tight box's trim


def test_bad_suffix_is_refused_by_the_writer(tmp_path, s):
    with pytest.raises(ValueError, match=r"\.png, \.pdf, \.svg"):
        plotting.plot_figure_data(tmp_path / "f.jpg", figures.fig6_rms_vs_speed(s, [100.0]))


def test_no_title_unless_asked_and_the_convention_in_the_legend(tmp_path, s, captured):
    d = figures.fig6_rms_vs_speed(s, [100.0, 150.0, 200.0])
    plotting.plot_figure_data(tmp_path / "a.png", d)
    plotting.plot_figure_data(tmp_path / "b.png", d, title=True)
    (fa, _), (fb, _) = captured
    assert fa.axes[0].get_title() == "" and not fa.texts
    assert fb.axes[0].get_title() == d.title and d.caption in [t.get_text() for t in fb.texts]
    # without a title the figure still names the spectrum and the PSD convention
    assert "convention 'paper'" in fa.axes[0].get_legend().get_title().get_text()


def test_curves_differ_by_line_style_and_marker(tmp_path, s, captured):
    # greyscale print: every curve of a figure has its own line style and marker, not only a colour
    plotting.plot_figure_data(tmp_path / "a.png", figures.fig3_critical_speed(s, [5e6, 20e6, 50e6]))
    lines = [ln for ln in captured[0][0].axes[0].get_lines() if ln.get_label() and not ln.get_label().startswith("_")]
    assert len(lines) == 3
    assert len({ln.get_linestyle() for ln in lines}) == 3 and len({ln.get_marker() for ln in lines}) == 3


def test_reference_frequency_and_speed_are_marked(tmp_path, s, captured):
    # Fig. 4: the geometric filter's f_0 = V/(4a) = 10.851 Hz at 200 km/h (docs/model.md, section 5);
    # Fig. 6: V_c = 258.853 km/h (the critical-speed tests)
    plotting.plot_figure_data(tmp_path / "a.png", figures.fig4_frequency_response(s, np.linspace(0, 20, 81)))
    plotting.plot_figure_data(tmp_path / "b.png", figures.fig6_rms_vs_speed(s, [100.0, 200.0, 250.0]))
    for (fig, _), value, text in ((captured[0], 200 / 3.6 / (4 * s.vehicle.a), "$V/(4a)$ = 10.85 Hz"),
                                  (captured[1], 258.853, "$V_c$ = 258.9 km/h")):
        ax = fig.axes[0]
        verticals = [ln.get_xdata()[0] for ln in ax.get_lines() if len(set(np.atleast_1d(ln.get_xdata()))) == 1]
        assert any(abs(v - value) < 1e-3 for v in verticals), verticals
        assert text in [t.get_text() for t in ax.texts]


def test_monte_carlo_markers_at_one_abscissa_are_spread(tmp_path, s, captured):
    d = figures.fig6_rms_vs_speed(s, [100.0, 200.0])
    for label in list(d.curves):
        d.monte_carlo[f"{label} (Monte Carlo, +-2 SE)"] = (np.array([100.0, 200.0]) / 3.6, np.ones(2), 0.01 * np.ones(2))
    plotting.plot_figure_data(tmp_path / "a.png", d)
    fig = captured[0][0]
    fig.canvas.draw()
    ax = fig.axes[0]
    # the three markers of 100 km/h: same data x, display x 4 points apart (MC_SPREAD_PT)
    xs = []
    for line in ax.get_lines():
        if line.get_linestyle() == "None" and line.get_marker() in plotting.MARKERS:  # not the error bars' caps
            disp = line.get_transform().transform(np.column_stack([line.get_xdata(), line.get_ydata()]))
            xs.append(disp[0, 0])
    assert len(xs) == 3
    step_px = np.diff(sorted(xs))
    np.testing.assert_allclose(step_px, plotting.MC_SPREAD_PT * fig.dpi / 72.0, rtol=1e-9)


@pytest.mark.parametrize("plain, typeset", [
    ("longitudinal primary stiffness k_x [MN/m]", "longitudinal primary stiffness $k_x$ [MN/m]"),
    ("critical speed V_c [km/h]", "critical speed $V_c$ [km/h]"),
    ("V = 100 km/h (Monte Carlo, +-2 SE)", r"$V$ = 100 km/h (Monte Carlo, $\pm$2 SE)"),
    ("|H| of the lateral displacement [m/m]", "$|H|$ of the lateral displacement [m/m]"),
    ("3V/(4a)", "$3V/(4a)$"), ("r.m.s. [m/s^2]", "r.m.s. [m/s$^2$]"),
    ("r.m.s. [m/s$^2$]", "r.m.s. [m/s$^2$]"),  # already typeset: unchanged
])
def test_symbols_are_typeset(plain, typeset):
    assert plotting.math_label(plain) == typeset


def test_figure_formats_are_the_command_lines(capsys, tmp_path):
    from simulator.cli import main

    code = main(["track", "--length", "10", "--dx", "0.1", "--out", str(tmp_path / "t.csv"),
                 "--plot", str(tmp_path / "t.jpg")])
    err = capsys.readouterr().err
    assert code == 2 and ".png, .pdf, .svg" in err and not (tmp_path / "t.csv").exists()


def test_validation_plot_shows_the_ratio_against_the_band(tmp_path, captured, capsys):
    # right column: estimate / reference with the 99 % chi-square band [lo, hi] of nu degrees of freedom
    # (a band a few per cent wide is invisible on the PSD's log axis), the bins outside it marked
    from simulator.cli import main
    from simulator.cli.validate import file_validation
    from simulator.signals.spectra import chi2_band

    run = tmp_path / "r.h5"
    assert main(["simulate", "smoke", "--out", str(run), "--quiet"]) == 0
    report = file_validation(run)[1]
    plotting.plot_validation(tmp_path / "rep", report)
    fig = captured[0][0]
    n = len(report.channels) + len(report.inputs)
    assert len(fig.axes) == 2 * n
    lo, hi = chi2_band(report.nu)
    f = report.freqs
    sel = (f >= report.psd_band_hz[0]) & (f <= report.psd_band_hz[1])
    for row in range(n):
        ax_ratio = fig.axes[2 * row + 1]
        ratio = [ln for ln in ax_ratio.get_lines() if ln.get_linestyle() == "-" and len(ln.get_xdata()) == sel.sum()]
        np.testing.assert_allclose(ratio[0].get_ydata(), report.estimate[row][sel] / report.reference[row][sel],
                                   rtol=1e-15)
        # the bins marked outside are the check's own: as many as its fraction says
        chk = (report.channels[row].psd if row < len(report.channels) else report.inputs[row - len(report.channels)][1])
        marked = [ln for ln in ax_ratio.get_lines() if ln.get_marker() == "x"][0]
        assert len(marked.get_xdata()) == round(chk.fraction_outside * chk.compared_bins)
        span = ax_ratio.patches[0]  # axhspan: a rectangle from y = lo, of height hi - lo
        assert span.get_y() == pytest.approx(lo, rel=1e-12)
        assert span.get_y() + span.get_height() == pytest.approx(hi, rel=1e-12)
