"""Figures: the only module that imports matplotlib (Agg backend, files only).

Each function takes computed data (result objects or arrays) and draws it;
nothing here computes physics beyond what a plot needs to be read.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.transforms import offset_copy  # noqa: E402

from simulator.io.files import FIGURE_FORMATS  # noqa: E402

#: The one figure style (line styles and grey levels that survive greyscale, STIX mathtext, 300 dpi).
STYLE = Path(__file__).parent / "data" / "bogie.mplstyle"
#: Formats every figure is written in, chosen by the file's suffix.
FORMATS = FIGURE_FORMATS
#: Markers of successive data series (with the style's line styles: told apart without colour).
MARKERS = ("o", "s", "^", "D", "v", "P")
#: Horizontal spread [points] of the Monte-Carlo markers that share an abscissa.
MC_SPREAD_PT = 4.0


def styled(draw):
    """Draw and save under :data:`STYLE` (text and save settings are read at both times)."""
    @functools.wraps(draw)
    def wrapper(*args, **kwargs):
        with plt.style.context(STYLE):
            return draw(*args, **kwargs)
    return wrapper


def _save(fig, path) -> Path:
    """Write ``fig`` to ``path`` through ``PATH.partial`` and a rename (:class:`simulator.io.files.PartialFile`),
    so that a signal or a full disk never leaves a truncated figure under its name (issue 28)."""
    from simulator.io.files import PartialFile

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in FORMATS:  # the command line checks this before any work; here for the API
        raise ValueError(f"figure {str(path)!r}: the suffix must be one of {', '.join('.' + f for f in FORMATS)}")
    # (whether an existing figure may be replaced is the caller's check, made before any work)
    out = PartialFile(path, force=True, what="figure", resumable=False)
    try:
        fig.savefig(out.partial, format=fmt)
    except BaseException:
        out.abort(keep=False)
        raise
    finally:
        plt.close(fig)
    out.commit()
    return path


# Plain-text symbols of the data's labels (kept plain there: JSON and tables show them) typeset here.
_SYMBOLS = [(r"\bk_([xy])\b", r"$k_\1$"), (r"\bV_c\b", r"$V_c$"),
            (r"\|H\|", r"$|H|$"), (r"(?<![\w$])V = ", r"$V$ = "), (r"speed V\b", r"speed $V$"),
            (r"frequency f\b", r"frequency $f$"), (r"(\d?)V/\(4a\)", r"$\1V/(4a)$"),
            (r"m/s\^2", r"m/s$^2$"), (r"\bnu = ", r"$\\nu$ = "), (r"\+-", r"$\\pm$")]


def math_label(text: str) -> str:
    """``text`` with its plain symbols (``k_x``, ``V_c``, ``|H|``, ``V/(4a)``, ``m/s^2``, ``+-``) as mathtext; text that
    already holds mathtext (a ``$``) is left as it is."""
    if "$" in text:
        return text
    for pattern, repl in _SYMBOLS:
        text = re.sub(pattern, repl, text)
    return text


def _mark(ax, axis: str, value: float, label: str, j: int = 0, side: str = "right") -> None:
    """A reference line (a frequency, a speed) with its symbol written beside it (``side`` of a vertical
    line; ``j``-th such label, one line lower each)."""
    line = ax.axvline if axis == "x" else ax.axhline
    line(value, color="0.4", lw=0.8, ls=(0, (6, 2, 1, 2)), zorder=1)
    if axis == "x":  # inset from the frame, on a white ground so that no curve or marker runs through it
        ax.annotate(math_label(label), (value, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(4 if side == "right" else -4, -7 - 13 * j), textcoords="offset points",
                    ha="left" if side == "right" else "right", va="top", fontsize=8, color="0.2",
                    bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.9), zorder=5)
    else:
        ax.annotate(math_label(label), (1.0, value), xycoords=("axes fraction", "data"), xytext=(-4, 3),
                    textcoords="offset points", ha="right", va="bottom", fontsize=8, color="0.2")


@styled
def plot_track_psd(path, eta: np.ndarray, dx: float, psd, wavelength_band=None, nperseg: int | None = None,
                   title: bool = False) -> Path:
    """Welch PSD of profiles (rows of ``eta``) over the target one-sided PSD per cycle/m.

    The spectrum and its convention head the legend; ``title`` also writes them above the axes.
    """
    from simulator.signals.spectra import chi2_band, hann_edof, n_segments, welch

    eta = np.atleast_2d(eta)
    n = eta.shape[1]
    nperseg = nperseg or min(n, 2 ** int(np.floor(np.log2(max(n // 8, 16)))))
    nu_spatial, P = welch(eta, 1.0 / dx, nperseg)
    P = P.mean(axis=0)
    nu = hann_edof(n_segments(n, nperseg)) * eta.shape[0]
    lo, hi = chi2_band(nu)
    target = psd.one_sided_per_cycle(nu_spatial)
    if wavelength_band is not None:
        lam_min, lam_max = wavelength_band
        target = np.where((nu_spatial >= 1 / lam_max) & (nu_spatial <= 1 / lam_min), target, np.nan)
    fig, ax = plt.subplots()
    ax.fill_between(nu_spatial[1:], lo * target[1:], hi * target[1:], color="0.82", lw=0,
                    label="99 % chi-square band")
    ax.loglog(nu_spatial[1:], target[1:], "-", color="0.0", lw=1.0, label="target PSD")
    ax.loglog(nu_spatial[1:], P[1:], "--", color="0.35", lw=1.1, zorder=3,
              label=f"Welch estimate ({eta.shape[0]} profile(s))")
    if wavelength_band is not None:
        _mark(ax, "x", 1.0 / wavelength_band[1], "$1/\\lambda_{max}$")
        _mark(ax, "x", 1.0 / wavelength_band[0], "$1/\\lambda_{min}$")
    # The useful range: down to 1e-3 of the target's smallest value in the band (the estimate's leakage
    # floor outside the band, down to 1e-27, would squash it).
    finite = target[1:][np.isfinite(target[1:]) & (target[1:] > 0)]
    if finite.size:
        ax.set_ylim(1e-3 * finite.min(), 10 * max(finite.max(), np.nanmax(P[1:])))
    ax.set_xlabel(r"spatial frequency $\nu$ [cycle/m]")
    ax.set_ylabel("one-sided PSD [m$^2$/(cycle/m)]")
    words = f"{psd.name} ({psd.level}), convention '{psd.convention}'"
    if title:
        ax.set_title(words)
    ax.legend(title=words, title_fontsize=7.5, loc="lower left")
    return _save(fig, path)


POINT_LABELS = {"centre": "frame centre", "front": "above front wheelset", "rear": "above rear wheelset"}


def _label(name: str) -> str:
    """A channel's label: the frame's points by where they are, any other output by its name."""
    return POINT_LABELS.get(name.removeprefix("frame_acceleration_"), name)


@styled
def plot_validation(directory, report, fmt: str = "png", title: bool = False) -> list[Path]:
    """Plots of a validation report (``psd.FMT``, ``rms.FMT``): each channel's ensemble Welch PSD with its
    99 % chi-square band over the window-smoothed prediction (left) and their ratio against the band, the
    bins outside it marked, with the check's numbers (right); the r.m.s. with error bars. The convention,
    ensemble size and degrees of freedom head the legend."""
    from simulator.signals.spectra import chi2_band

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    f = report.freqs
    sel = (f >= report.psd_band_hz[0]) & (f <= report.psd_band_hz[1])
    names = [c.name for c in report.channels] + [n for n, _ in report.inputs]
    checks = [c.psd for c in report.channels] + [chk for _, chk in report.inputs]
    # left: each PSD (band, reference, the estimate dashed on top); right: estimate / reference
    # against the band, where the check itself (and the band, narrow on a log scale) can be seen
    fig, axes = plt.subplots(len(names), 2, figsize=(8.4, 1.55 * len(names) + 0.9), sharex=True,
                             gridspec_kw={"width_ratios": [1.6, 1.0]}, squeeze=False)
    words = (f"one-sided PSD per Hz, convention '{report.convention}', {report.realisations} realisations, "
             f"$\\nu$ = {report.nu:.0f} degrees of freedom per bin")
    for row, (name, chk) in enumerate(zip(names, checks)):
        ax, axr = axes[row]
        ref = report.reference[row][sel]
        est = report.estimate[row][sel]
        # the check's own band and its bins (the notch bins it excludes are not marked)
        lo, hi = chk.band if chk is not None else chi2_band(report.nu)
        compared = ~np.isin(f[sel], chk.excluded_frequencies) if chk is not None else np.ones(sel.sum(), bool)
        ax.fill_between(f[sel], lo * ref, hi * ref, color="0.8", lw=0, label="99 % chi-square band")
        ax.semilogy(f[sel], ref, "-", color="0.0", lw=0.9, label="frequency domain (window-smoothed)")
        ax.semilogy(f[sel], est, "--", color="0.45", lw=1.1, zorder=3, label="ensemble Welch estimate")
        axr.axhspan(lo, hi, color="0.8", lw=0)
        axr.axhline(1.0, color="0.0", lw=0.9)
        axr.plot(f[sel], est / ref, "-", color="0.3", lw=0.7, zorder=3)
        outside = compared & ((est < lo * ref) | (est > hi * ref))
        axr.plot(f[sel][outside], (est / ref)[outside], "x", color="0.0", ms=3.5, zorder=4,
                 label="bins outside the band")
        axr.set_ylim(min(0.8 * lo, 0.95), max(1.2 * hi, 1.05))
        if chk is not None:
            axr.annotate(f"{100 * chk.fraction_outside:.2f} % outside (allowed {100 * chk.allowed_fraction:.3g} %), "
                         f"z = {chk.log_ratio_z:+.2f}", (0.02, 0.04), xycoords="axes fraction", fontsize=6.5,
                         va="bottom", ha="left", color="0.15")
        unit = "(m/s$^2$)$^2$/Hz" if row < len(report.channels) else "m$^2$/Hz"
        ax.set_ylabel(f"{_label(name)}\n[{unit}]", fontsize=8)
        axr.set_ylabel("estimate / reference", fontsize=7)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=7,
               title=words, title_fontsize=7.5, frameon=False)
    if title:
        fig.suptitle(words, y=1.06)
    for ax in axes[-1]:
        ax.set_xlabel("frequency $f$ [Hz]")
    fig.align_ylabels(axes[:, 0])
    fig.tight_layout()
    paths = [_save(fig, out / f"psd.{fmt}")]
    fig, ax = plt.subplots(figsize=(4.8, 3.4))
    x = np.arange(len(report.channels))
    ax.errorbar(x, [c.simulated for c in report.channels],
                yerr=[c.rms_limit * c.standard_error for c in report.channels], fmt="o", color="0.0", ms=5,
                label="ensemble r.m.s. $\\pm\\, t$ SE")
    ax.plot(x, [c.predicted for c in report.channels], "s", color="0.35", mfc="none", ms=8, label="eq. (18)")
    ax.set_xticks(x, [_label(c.name) for c in report.channels])
    ax.set_ylabel("r.m.s. lateral acceleration [m/s$^2$]")
    words = f"band {report.band_hz[0]:.3g}-{report.band_hz[1]:.3g} Hz, convention '{report.convention}'"
    if title:
        ax.set_title(words)
    ax.legend(title=words, title_fontsize=7)
    ax.margins(x=0.2)
    paths.append(_save(fig, out / f"rms.{fmt}"))
    return paths


@styled
def plot_speed_validation(directory, rows, scenario, fmt: str = "png", title: bool = False, curve=None,
                          critical_speed_km_h: float | None = None) -> Path:
    """Fig. 6 with Monte-Carlo points (``speed_sweep.FMT``): r.m.s. of each output against speed, the
    frequency-domain curve (``curve`` = (speeds [km/h], {output: r.m.s.}) on a fine grid; else a line
    through the points' predictions), the Monte-Carlo markers +- 2 SE (as every figure) spread
    MC_SPREAD_PT apart at each speed (said in the legend), and V_c marked where given."""
    from simulator.analysis.figures import MC_ERROR_BAR_SE

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots()
    v = np.array([r["speed_km_h"] for r in rows])
    names = list(rows[0]["outputs"]) if rows else []
    short = {n: POINT_LABELS.get(n.removeprefix("frame_acceleration_"), n) for n in names}
    top = 0.0
    for k, name in enumerate(names):
        sim = np.array([r["outputs"][name]["simulated"] for r in rows])
        se = np.array([r["outputs"][name]["standard_error"] for r in rows])
        if curve is not None:
            line, = ax.plot(curve[0], curve[1][name], label=f"{short[name]} (frequency domain)")
            top = max(top, float(np.nanmax(curve[1][name])))
        else:
            pred = np.array([r["outputs"][name]["predicted"] for r in rows])
            line, = ax.plot(v, pred, label=f"{short[name]} (frequency domain, at the run speeds)")
        shift = offset_copy(ax.transData, fig=fig, x=(k - (len(names) - 1) / 2) * MC_SPREAD_PT, units="points")
        ax.errorbar(v, sim, yerr=MC_ERROR_BAR_SE * se, fmt=MARKERS[k % len(MARKERS)], ls="none",
                    color=line.get_color(), mfc="white" if k else line.get_color(), transform=shift,
                    label=f"{short[name]} (Monte Carlo, $\\pm${MC_ERROR_BAR_SE:g} SE)")
        top = max(top, float(np.nanmax(sim + MC_ERROR_BAR_SE * se)) if sim.size else 0.0)
    if critical_speed_km_h is not None and np.isfinite(critical_speed_km_h):
        _mark(ax, "x", critical_speed_km_h, f"V_c = {critical_speed_km_h:.1f} km/h", side="left")
    ax.set_ylim(0.0, 1.15 * top if top > 0 else None)  # every error bar whole (the top one was clipped)
    ax.set_xlabel("speed $V$ [km/h]")
    unit = rows[0]["outputs"][names[0]]["unit"] if rows and names else ""
    ax.set_ylabel(f"r.m.s. [{unit}]" if not all(n.startswith("frame_acceleration_") for n in names)
                  else "r.m.s. lateral acceleration [m/s$^2$]")
    words = f"convention '{scenario['track.convention']}', {scenario['track.level']} irregularity"
    if title:
        ax.set_title(words)
    ax.legend(title=words + f"; markers {MC_SPREAD_PT:g} pt apart where they share a speed", title_fontsize=6.5,
              fontsize=7, loc="upper left")
    return _save(fig, out / f"speed_sweep.{fmt}")


# --------------------------------------------------------------------------- the paper's figures


@styled
def plot_figure_data(path, data, title: bool = False) -> Path:
    """Draw a :class:`simulator.analysis.figures.FigureData`: its curves (line style, grey level and a few
    markers tell them apart), its reference marks, and its Monte-Carlo markers with error bars
    (``monte_carlo``: label -> (x, y, standard error), drawn +- 2 SE), the markers of the series that
    share an abscissa spread a few points apart. ``title``: also the data's title and caption."""
    from simulator.analysis.figures import MC_ERROR_BAR_SE

    fig, ax = plt.subplots()
    styles = {}
    for j, (label, y) in enumerate(data.curves.items()):
        x = np.asarray(data.x) * data.x_scale
        line, = ax.plot(x, np.asarray(y) * data.y_scale, marker=MARKERS[j % len(MARKERS)], ms=3.5,
                        markevery=max(1, len(x) // 9), mfc="white", label=math_label(label))
        styles[label] = (line.get_color(), MARKERS[j % len(MARKERS)])
    n_mc = len(data.monte_carlo)
    for j, (label, (x, y, se)) in enumerate(data.monte_carlo.items()):
        colour, marker = styles.get(label.split(" (Monte Carlo")[0], ("0.0", MARKERS[j % len(MARKERS)]))
        shift = offset_copy(ax.transData, fig=fig, x=(j - (n_mc - 1) / 2) * MC_SPREAD_PT, units="points")
        ax.errorbar(np.asarray(x) * data.x_scale, np.asarray(y) * data.y_scale,
                    yerr=MC_ERROR_BAR_SE * np.asarray(se) * data.y_scale, fmt=marker, ls="none", ms=4.5,
                    color=colour, mfc=colour, mec="0.0", mew=0.6, transform=shift, zorder=4,
                    label=math_label(label))
    if data.x_log:
        ax.set_xscale("log")
    if data.y_log:
        ax.set_yscale("log")
    x_all = np.asarray(data.x, dtype=float) * data.x_scale
    if any(axis == "x" for axis, *_ in data.marks):  # headroom above the data for the lines' labels
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi * (hi / lo) ** 0.12 if data.y_log and lo > 0 else hi + 0.1 * (hi - lo))
    for j, (axis, value, label, unit) in enumerate(data.marks):
        v = value * (data.x_scale if axis == "x" else data.y_scale)
        # the label inside the axes: left of a line in the right part of the range
        side = "left" if axis == "x" and v > 0.5 * (x_all.min() + x_all.max()) else "right"
        _mark(ax, axis, v, f"{label} = {v:.4g} {unit}", j, side)
    ax.set_xlabel(math_label(data.x_label))
    ax.set_ylabel(math_label(data.y_label))
    if title:
        ax.set_title(data.title)
        if data.caption:
            fig.text(0.01, -0.02, data.caption, fontsize=7, ha="left", va="top", wrap=True)
    context = math_label(data.context) or ""
    if n_mc > 1:  # the spread is drawn, so it is said (issue 28)
        context += ("\n" if context else "") + f"Monte-Carlo markers {MC_SPREAD_PT:g} pt apart where they share an abscissa"
    ax.legend(title=context or None, title_fontsize=7, fontsize=7)
    return _save(fig, path)


@styled
def plot_root_locus(path, data, title: bool = False) -> Path:
    """Draw a :class:`simulator.analysis.figures.RootLocusData`: the eigenvalues shaded by speed (left),
    the hunting mode's real part against speed with V_c marked (right)."""
    kmh = data.speeds * 3.6
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9.0, 3.8))
    lam = data.eigenvalues
    upper = lam.imag >= 0
    vv = np.broadcast_to(kmh[:, None], lam.shape)
    sc = ax.scatter(lam.real[upper], lam.imag[upper] / (2 * np.pi), c=vv[upper], s=3, cmap="viridis",
                    label="eigenvalues")
    fig.colorbar(sc, ax=ax, label="speed $V$ [km/h]")
    ax.plot(data.hunting.real, data.hunting.imag / (2 * np.pi), "-", color="0.0", lw=1.6, label="hunting mode")
    ax.axvline(0.0, color="0.0", lw=0.8, ls="-")
    ax.set_xlabel("Re $\\lambda$ [1/s]")
    ax.set_ylabel("Im $\\lambda\\,/\\,2\\pi$ [Hz]")
    # Every mode (a window of -20 1/s x 18 Hz cut 4 of the 6: issue 28): the real axis linear within
    # 20 1/s of the imaginary axis, where the hunting mode lives, logarithmic beyond
    ax.set_xscale("symlog", linthresh=20.0, linscale=3.0)
    ax.set_xlim(1.15 * float(np.nanmin(lam.real)), max(2.0, 1.2 * float(np.nanmax(data.hunting.real))))
    ax.set_ylim(0.0, 1.08 * float(np.nanmax(lam.imag[upper] / (2 * np.pi))))
    ax.legend(fontsize=7, loc="upper left")
    ax2.plot(kmh, data.hunting.real, "-", color="0.0", label="hunting mode, Re $\\lambda$")
    ax2.plot(kmh, lam.real.max(axis=1), ":", color="0.35", lw=1.2, label="largest Re $\\lambda$ of all modes")
    ax2.axhline(0.0, color="0.0", lw=0.8, ls="-")
    if np.isfinite(data.critical_speed):
        vc = data.critical_speed * 3.6
        _mark(ax2, "x", vc, f"$V_c$ = {vc:.1f} km/h ({data.hunting_frequency_hz:.2f} Hz)", side="left")
        i = int(np.nanargmin(np.abs(kmh - vc)))
        ax.plot(data.hunting.real[i], data.hunting.imag[i] / (2 * np.pi), "*", color="0.0", ms=9)
        ax.annotate(f"$V_c$ = {vc:.1f} km/h", (data.hunting.real[i], data.hunting.imag[i] / (2 * np.pi)),
                    xytext=(-80, 14), textcoords="offset points", fontsize=8)
    ax2.set_xlabel("speed $V$ [km/h]")
    ax2.set_ylabel("Re $\\lambda$ [1/s]")
    ax2.legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(data.title)
        if data.caption:
            fig.text(0.01, -0.02, data.caption, fontsize=7, ha="left", va="top")
    fig.tight_layout()
    return _save(fig, path)


def plot_paper_figures(directory, figures: dict, fmt: str = "png", title: bool = False, progress=None) -> list[Path]:
    """Draw every figure of :func:`simulator.analysis.figures.paper_figures` into ``directory`` as KEY.FMT
    (``fmt`` one of :data:`FORMATS`; ``title``: with the titles and captions; ``progress(done, total)``
    after each file)."""
    from simulator.analysis.figures import RootLocusData

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for key, data in figures.items():
        draw = plot_root_locus if isinstance(data, RootLocusData) else plot_figure_data
        paths.append(draw(out / f"{key}.{fmt}", data, title=title))
        if progress is not None:
            progress(len(paths), len(figures))
    return paths


@styled
def plot_bifurcation(path, diagram: dict) -> Path:
    """Amplitude of the front wheelset against speed, both branches, both critical speeds marked.

    ``diagram`` is the JSON of ``bogie bifurcation`` (:meth:`simulator.analysis.bifurcation.Bifurcation.as_dict`).
    """
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {"down": dict(marker="o", ls="-", color="0.1", mfc="0.1", label="down, from hunting"),
              "up": dict(marker="s", ls="--", color="0.45", mfc="white", label="up, from the straight run")}
    top = 0.0
    for br in diagram["branches"]:
        pts = sorted(br["points"], key=lambda p: p["speed_km_h"])
        v = np.array([p["speed_km_h"] for p in pts])
        a = np.array([np.nan if p["amplitude_m"] is None else p["amplitude_m"] * 1e3 for p in pts])
        unb = np.array([p.get("unbounded", False) for p in pts])
        st = styles.get(br["direction"], {})
        # no line across a jump (between a point on the limit cycle and one off it: issue 28)
        thr_mm = 1e3 * float(diagram.get("threshold_m") or 0.0)
        vb, ab = v[~unb], a[~unb]
        on = ab >= thr_mm
        cut = np.nonzero(on[1:] != on[:-1])[0] + 1
        ax.plot(np.insert(vb, cut, np.nan), np.insert(ab, cut, np.nan), ms=4, lw=1.0, **st)
        if unb.any():
            ax.plot(v[unb], np.full(unb.sum(), np.nan), ls="none")
        top = max(top, np.nanmax(a[~unb]) if (~unb).any() and np.isfinite(a[~unb]).any() else 0.0)
        if unb.any():
            ax.plot(v[unb], np.zeros(unb.sum()), "x", color=st.get("color", "k"), ms=6,
                    label=f"{br['direction']}: unbounded growth (linear contact)")
    thr = diagram.get("threshold_m")
    if thr:
        ax.axhline(thr * 1e3, color="0.6", lw=0.7, ls=":", label=f"limit-cycle threshold {thr * 1e3:g} mm")
    for key, label, ls in (("linear_critical_speed_km_h", "linear $V_c$", "-."),
                           ("nonlinear_critical_speed_km_h", "nonlinear $V_{c,nl}$", "--")):
        vc = diagram.get(key)
        if vc is not None:
            ax.axvline(vc, color="k", lw=0.9, ls=ls)
            ax.annotate(f"{label} = {vc:.1f} km/h", (vc, 0.0), xytext=(4, 8 if ls == "-." else 24),
                        textcoords="offset points", fontsize=8, rotation=90, va="bottom")
    ax.set_xlabel("speed $V$ [km/h]")
    ax.set_ylabel("amplitude max $|y_1 - \\eta_1|$ [mm]")
    ax.set_ylim(bottom=0.0, top=max(1.0, 1.15 * top))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    return _save(fig, path)


@styled
def plot_hunting_probability(path, speeds_km_h, fraction, ci95, vc_linear_km_h, vc_nonlinear_km_h, label: str,
                             series=None) -> Path:
    """The fraction of realisations that hunted against speed, with 95 % Wilson intervals and the critical speeds.

    ``series``: more curves, a list of (speeds, fraction, ci95, label) (e.g. another track level).
    """
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    markers = ["o", "s", "^", "D"]
    curves = [(speeds_km_h, fraction, ci95, label)] + list(series or [])
    for j, (v, f, ci, lab) in enumerate(curves):
        v, f, ci = np.asarray(v, float), np.asarray(f, float), np.asarray(ci, float)
        err = np.vstack([f - ci[:, 0], ci[:, 1] - f])
        ax.errorbar(v, 100 * f, yerr=100 * err, fmt=markers[j % 4] + ("-" if j == 0 else "--"), ms=4, capsize=3,
                    color=str(0.1 + 0.35 * j), mfc=("white" if j else None), lw=1.0, label=lab)
    for vc, lab, ls, dx, ha in ((vc_linear_km_h, "linear $V_c$", "-.", 4, "left"),
                                (vc_nonlinear_km_h, "nonlinear $V_{c,nl}$", "--", -4, "right")):
        if vc is not None:
            ax.axvline(vc, color="k", lw=0.9, ls=ls)
            ax.annotate(f"{lab} = {vc:.1f} km/h", (vc, 60), xytext=(dx, 0), textcoords="offset points",
                        rotation=90, fontsize=8, va="center", ha=ha)
    ax.set_xlabel("speed $V$ [km/h]")
    ax.set_ylabel("realisations that hunted [%]")
    ax.set_ylim(-3, 103)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right", bbox_to_anchor=(0.99, 0.06))
    return _save(fig, path)


@styled
def plot_assessment(path, results) -> Path:
    """The running-stability criteria against speed: values, limit, exceedance fraction.

    ``results``: a list of (label, d) with d the JSON of ``bogie assess``
    (:meth:`simulator.analysis.assessment.Assessment.as_dict`); several results
    (another track level, the nonlinear contact) are drawn side by side in grey levels.
    One row per criterion: left the ensemble mean and the 99th percentile of each
    realisation's largest sliding r.m.s. (the linear prediction dashed) with the
    limit; right the fraction of realisations above the limit with its 95 % interval.
    """
    keys = [k for k in ("frame_acceleration", "guiding_force")
            if any(k in p for _, d in results for p in d["points"])]
    titles = {"frame_acceleration": ("simplified method: frame acceleration", "m/s$^2$", 1.0),
              "guiding_force": ("normal method: guiding force $\\Sigma Y$", "kN", 1e-3)}
    fig, axes = plt.subplots(len(keys), 2, figsize=(9.0, 3.3 * len(keys)), squeeze=False)
    markers = "osD^v"
    for row, key in enumerate(keys):
        ax, ax2 = axes[row]
        title, unit, scale = titles[key]
        limit = None
        for j, (label, d) in enumerate(results):
            pts = [p for p in d["points"] if key in p]
            if not pts:
                continue
            v = np.array([p["speed_km_h"] for p in pts])
            c = [p[key] for p in pts]
            limit = c[0]["limit"] * scale
            grey = str(0.1 + 0.3 * j)
            label = f"{label}: " if len(results) > 1 else ""
            mk = markers[j % len(markers)]
            ax.plot(v, [x["max_sliding_rms"] * scale for x in c], mk + "-", color=grey, ms=4, lw=1.0,
                    mfc=grey if j == 0 else "white", label=f"{label}mean of the largest")
            ax.plot(v, [x["p99_max_sliding_rms"] * scale for x in c], mk + ":", color=grey, ms=3, lw=1.0,
                    mfc="white", label=f"{label}99th percentile")
            pred = [max(x["predicted_rms"].values()) * scale if x["predicted_rms"] else np.nan for x in c]
            if np.isfinite(pred).any():
                ax.plot(v, pred, "--", color=grey, lw=0.8, label=f"{label}predicted r.m.s. (linear)")
            frac = np.array([x["exceedance_fraction"] for x in c])
            ci = np.array([x["exceedance_ci95"] for x in c])
            ax2.errorbar(v, 100 * frac, yerr=100 * np.vstack([frac - ci[:, 0], ci[:, 1] - frac]), fmt=mk + "-",
                         color=grey, ms=4, capsize=3, lw=1.0, mfc=grey if j == 0 else "white",
                         label=label.rstrip(": ") or "realisations above the limit")
        if limit is not None:
            ax.axhline(limit, color="k", lw=1.0, ls="-.", label=f"limit {limit:.3g} {unit}")
        speeds = sorted({p["speed_km_h"] for _, d in results for p in d["points"]})
        skipped = sorted({p["speed_km_h"] for _, d in results for p in d["points"] if not p["stable"]})
        if skipped:
            below = [v for v in speeds if v < skipped[0]]
            half = 0.5 * (skipped[0] - below[-1]) if below else 0.5
            for a in (ax, ax2):
                a.axvspan(skipped[0] - half, skipped[-1] + half, color="0.9", lw=0,
                          label="not assessed: linear model unstable" if a is ax else None)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(f"largest sliding r.m.s. [{unit}]")
        ys = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()]
        top = max([limit or 0.0] + [float(np.nanmax(y)) for y in ys if y.size and np.isfinite(y).any()])
        ax.set_ylim(0, 1.6 * top)
        ax2.set_ylabel("realisations above the limit [%]")
        ax2.set_ylim(-3, 103)
        for a in (ax, ax2):
            a.set_xlabel("speed $V$ [km/h]")
            a.grid(True, alpha=0.3)
        ax.legend(fontsize=6, loc="upper left", ncol=2 if len(results) == 1 else 1)
        ax2.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    return _save(fig, path)


@styled
def plot_contact_geometry(path, g, conicity) -> Path:
    """A wheel-rail pair's contact geometry (:class:`simulator.model.contact_geometry.ContactGeometry`):
    Delta r(y) with the cone's 2 gamma y for comparison, both contact angles, the wheelset's roll, and the
    equivalent conicity against amplitude (``conicity``: the JSON's list of {amplitude_m, conicity})."""
    y = g.lateral_shift * 1e3
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.4))
    ax = axes[0, 0]
    ax.plot(y, g.rolling_radius_difference * 1e3, "k-", lw=1.2, label=r"$\Delta r = r_R - r_L$")
    ax.set_xlabel("lateral shift $y$ [mm]")
    ax.set_ylabel(r"$\Delta r$ [mm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax = axes[0, 1]
    ax.plot(y, g.contact_angle["left"], "k-", lw=1.1, label="left wheel")
    ax.plot(y, g.contact_angle["right"], "k--", lw=1.1, label="right wheel")
    ax.axhline(0.5, color="0.5", lw=0.8, ls=":", label="flange contact, 0.5 rad")
    ax.set_xlabel("lateral shift $y$ [mm]")
    ax.set_ylabel(r"contact angle $\delta$ [rad]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper center")
    ax = axes[1, 0]
    ax.plot(y, g.roll * 1e3, "k-", lw=1.1)
    ax.set_xlabel("lateral shift $y$ [mm]")
    ax.set_ylabel(r"wheelset roll $\varphi$ [mrad]")
    ax.grid(True, alpha=0.3)
    ax = axes[1, 1]
    a = [c["amplitude_m"] * 1e3 for c in conicity]
    ax.plot(a, [c["conicity"] for c in conicity], "ko-", ms=4, lw=1.1)
    ax.set_xlabel("amplitude $A$ [mm]")
    ax.set_ylabel(r"equivalent conicity $\gamma_e$ [-]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    fig.suptitle(f"wheel {Path(g.wheel_source).name}, rail {Path(g.rail_source).name}; gauge "
                 f"{g.setup.gauge_m * 1e3:g} mm, flange back {g.setup.flange_back_m * 1e3:g} mm", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


@styled
def plot_comfort(path, results) -> Path:
    """Ride comfort against speed (``bogie comfort``): Sperling's Wz and the EN 12299 a_YP95 of every floor point,
    predicted (lines) and simulated (markers with their 95 % intervals), with the comfort classes marked.

    ``results``: a list of (label, the ``bogie comfort --json`` object); one series of curves each (e.g. with and
    without yaw dampers). The classes are those of :mod:`simulator.analysis.comfort` (recalled, not confirmed):
    Sperling's ride-quality scale on the Wz axis, the N_MV classes on a second axis N_MV,y = 6 a_YP95.
    """
    from simulator.analysis.comfort import NMV_CLASSES, SPERLING_CLASSES

    wz_classes = [(v, f"{v:g} {text}") for v, text in SPERLING_CLASSES]
    nmv_classes = [(None if not np.isfinite(b) else b, text) for b, text in NMV_CLASSES]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.0, 5.0))
    styles = ("-", "--", ":", "-.")
    greys = ("0.0", "0.35", "0.6")
    n_series = len(results)
    spread = offset_copy
    keys = []
    for _, d in results:
        for p in d["points"]:
            for k in p["floor"]:
                if k not in keys:
                    keys.append(k)
    for j, (label, d) in enumerate(results):
        pts = [p for p in d["points"] if p["stable"]]
        v = np.array([p["speed_km_h"] for p in pts], dtype=float)
        for i, key in enumerate(keys):
            colour = greys[i % len(greys)]
            mk = MARKERS[(j * len(keys) + i) % len(MARKERS)]
            name = f"{label}: {key}" if n_series > 1 else key
            for ax, field in ((ax1, "sperling_wz"), (ax2, "a_yp95_m_s2")):
                c = [p["floor"].get(key, {}).get(field, {}) for p in pts]
                pred = np.array([np.nan if x.get("predicted") is None else x["predicted"] for x in c], dtype=float)
                sim = np.array([np.nan if x.get("simulated") is None else x["simulated"] for x in c], dtype=float)
                ci = np.array([[np.nan if y is None else y for y in x.get("ci95", [None, None])] for x in c],
                              dtype=float).reshape(-1, 2)
                if np.isfinite(pred).any():
                    ax.plot(v, pred, styles[j % len(styles)], color=colour, lw=1.0,
                            label=f"{name}, predicted")
                k, n_all = j * len(keys) + i, n_series * len(keys)  # markers side by side, centred on V
                shift = spread(ax.transData, fig=fig, x=0.6 * MC_SPREAD_PT * (k - 0.5 * (n_all - 1)), units="points")
                ax.errorbar(v, sim, yerr=np.vstack([sim - ci[:, 0], ci[:, 1] - sim]), fmt=mk, color=colour, ms=3.5,
                            capsize=2, lw=0.8, mfc="white" if j else colour, transform=shift,
                            label=f"{name}, simulated (95 % interval)")
    # Sperling's classes on the Wz axis
    lo, hi = ax1.get_ylim()
    top = max(hi, 2.6)
    bottom = min(lo, 1.0)
    for value, text in wz_classes:
        if bottom - 0.05 <= value <= top + 0.05:
            ax1.axhline(value, color="0.5", lw=0.7, ls=(0, (4, 3)), zorder=0)
            ax1.annotate(text, (1.0, value), xycoords=("axes fraction", "data"), xytext=(-3, 2),
                         textcoords="offset points", ha="right", va="bottom", fontsize=7, color="0.3")
    ax1.set_ylim(bottom - 0.05, top + 0.1)
    ax1.set_ylabel("Sperling ride index $W_z$ (lateral)")
    ax1.set_title("Sperling $W_z$; classes recalled, not confirmed", fontsize=9)
    # N_MV classes: boundaries at N_MV,y = 6 a_YP95
    lo, hi = ax2.get_ylim()
    top = max(hi, 1.5 / 6.0 * 1.15)
    ax2.set_ylim(0.0, top)
    edges = [0.0] + [b for b, _ in nmv_classes if b is not None]
    for k, (b, text) in enumerate(nmv_classes):
        a0 = edges[k] / 6.0
        a1 = (b if b is not None else 1e9) / 6.0
        if a0 >= top:
            break
        ax2.axhspan(a0, min(a1, top), color=str(0.97 - 0.06 * (k % 2)), lw=0, zorder=0)
        ax2.annotate(f"$N_{{MV,y}}$ {text}", (0.0, min(0.5 * (a0 + min(a1, top)), a0 + 0.9 * (top - a0))),
                     xycoords=("axes fraction", "data"), xytext=(3, 0), textcoords="offset points", ha="left",
                     va="center", fontsize=7, color="0.3")
        if b is not None and b / 6.0 < top:
            ax2.axhline(b / 6.0, color="0.5", lw=0.7, ls=(0, (4, 3)), zorder=0)
    ax2.set_ylabel("$a_{YP95}$ (EN 12299, $W_d$) [m/s$^2$]")
    ax2.set_title("EN 12299 $a_{YP95}$; $N_{MV,y}$ = 6 $a_{YP95}$ (lateral term only), classes recalled",
                  fontsize=9)
    right = ax2.secondary_yaxis("right", functions=(lambda a: 6.0 * a, lambda n: n / 6.0))
    right.set_ylabel("$N_{MV,y}$ = 6 $a_{YP95}$")
    for ax in (ax1, ax2):
        ax.set_xlabel("speed $V$ [km/h]")
        ax.grid(True, alpha=0.3)
    handles, labels = ax1.get_legend_handles_labels()
    rows = -(-len(handles) // 3)
    fig.legend(handles, labels, fontsize=6, loc="lower center", ncol=3, frameon=False)
    fig.tight_layout(rect=(0.0, 0.035 * rows + 0.01, 1.0, 1.0))
    return _save(fig, path)
