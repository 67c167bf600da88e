"""Figures: the only module that imports matplotlib (Agg backend, files only).

Each function takes computed data (result objects or arrays) and draws it;
nothing here computes physics beyond what a plot needs to be read.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_track_psd(path, eta: np.ndarray, dx: float, psd, wavelength_band=None, nperseg: int | None = None) -> Path:
    """Welch PSD of profiles (rows of ``eta``) over the target one-sided PSD per cycle/m."""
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
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.fill_between(nu_spatial[1:], lo * target[1:], hi * target[1:], color="0.75", label="99 % chi-square band")
    ax.loglog(nu_spatial[1:], target[1:], "k", lw=1.0, label="target PSD")
    ax.loglog(nu_spatial[1:], P[1:], "--", color="C0", lw=1.2, zorder=3,
              label=f"Welch estimate ({eta.shape[0]} profile(s))")
    # The useful range: down to 1e-3 of the target's smallest value in the band (the estimate's leakage
    # floor outside the band, down to 1e-27, would squash it).
    finite = target[1:][np.isfinite(target[1:]) & (target[1:] > 0)]
    if finite.size:
        ax.set_ylim(1e-3 * finite.min(), 10 * max(finite.max(), np.nanmax(P[1:])))
    ax.set_xlabel("spatial frequency [cycle/m]")
    ax.set_ylabel("one-sided PSD [m$^2$/(cycle/m)]")
    ax.set_title(f"{psd.name} ({psd.level}), convention '{psd.convention}'")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return _save(fig, path)


POINT_LABELS = {"centre": "frame centre", "front": "above front wheelset", "rear": "above rear wheelset"}


def _label(name: str) -> str:
    """A channel's label: the frame's points by where they are, any other output by its name."""
    return POINT_LABELS.get(name.removeprefix("frame_acceleration_"), name)


def plot_validation(directory, report) -> list[Path]:
    """PNG plots of a validation report: each output's ensemble Welch PSD with its 99 %
    chi-square band over the window-smoothed prediction, and the r.m.s. with error bars."""
    from simulator.signals.spectra import chi2_band

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    lo, hi = chi2_band(report.nu)
    f = report.freqs
    sel = (f >= report.psd_band_hz[0]) & (f <= report.psd_band_hz[1])
    names = [c.name for c in report.channels] + [n for n, _ in report.inputs]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.6 * len(names)), sharex=True)
    for ax, i, name in zip(axes, range(len(names)), names):
        ref = report.reference[i][sel]
        # band, then the reference, then the estimate on top, dashed: readable in greyscale too
        ax.fill_between(f[sel], lo * ref, hi * ref, color="0.75", label="99 % chi-square band")
        ax.semilogy(f[sel], ref, "k", lw=0.8, label="frequency domain (window-smoothed)")
        ax.semilogy(f[sel], report.estimate[i][sel], "--", color="C0", lw=1.2, zorder=3,
                    label="ensemble Welch estimate")
        unit = "(m/s$^2$)$^2$/Hz" if i < 3 else "m$^2$/Hz"
        ax.set_ylabel(f"{_label(name)}\n[{unit}]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"one-sided PSD per Hz, convention '{report.convention}', {report.realisations} "
                      f"realisations, nu = {report.nu:.0f}")
    axes[-1].set_xlabel("frequency [Hz]")
    paths = [_save(fig, out / "psd.png")]
    fig, ax = plt.subplots(figsize=(6, 4))
    x = np.arange(len(report.channels))
    ax.errorbar(x, [c.simulated for c in report.channels],
                yerr=[c.rms_limit * c.standard_error for c in report.channels], fmt="o", capsize=4,
                label="ensemble r.m.s. +- t SE")
    ax.plot(x, [c.predicted for c in report.channels], "ks", mfc="none", label="eq. (18)")
    ax.set_xticks(x, [_label(c.name) for c in report.channels])
    ax.set_ylabel("r.m.s. lateral acceleration [m/s$^2$]")
    ax.set_title(f"band {report.band_hz[0]:.3g}-{report.band_hz[1]:.3g} Hz, convention '{report.convention}'")
    ax.legend()
    ax.grid(True, alpha=0.3)
    paths.append(_save(fig, out / "rms.png"))
    return paths


def plot_speed_validation(directory, rows, scenario) -> Path:
    """Fig. 6 with Monte-Carlo points: r.m.s. against speed, frequency-domain curves."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    v = np.array([r["speed_km_h"] for r in rows])
    for k, name in enumerate(("centre", "front", "rear")):
        sim = np.array([r["rms_acceleration_m_s2"][name]["simulated"] for r in rows])
        se = np.array([r["rms_acceleration_m_s2"][name]["standard_error"] for r in rows])
        pred = np.array([r["rms_acceleration_m_s2"][name]["predicted"] for r in rows])
        line, = ax.plot(v, pred, "-", label=f"{POINT_LABELS[name]} (frequency domain)")
        ax.errorbar(v, sim, yerr=3 * se, fmt="o", color=line.get_color(), capsize=3,
                    label=f"{POINT_LABELS[name]} (Monte Carlo, +-3 SE)")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("r.m.s. lateral acceleration [m/s$^2$]")
    ax.set_title(f"convention '{scenario['track.convention']}', {scenario['track.level']} irregularity")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return _save(fig, out / "speed_sweep.png")


# --------------------------------------------------------------------------- the paper's figures


def plot_figure_data(path, data) -> Path:
    """Draw a :class:`simulator.analysis.figures.FigureData`: its curves, and its Monte-Carlo markers
    with error bars (``monte_carlo``: label -> (x, y, standard error), drawn +- 2 SE)."""
    from simulator.analysis.figures import MC_ERROR_BAR_SE

    fig, ax = plt.subplots(figsize=(7, 4.6))
    colours = {}
    for label, y in data.curves.items():
        line, = ax.plot(np.asarray(data.x) * data.x_scale, np.asarray(y) * data.y_scale, "-", lw=1.3,
                        label=label)
        colours[label] = line.get_color()
    for label, (x, y, se) in data.monte_carlo.items():
        base = label.split(" (Monte Carlo")[0]
        ax.errorbar(np.asarray(x) * data.x_scale, np.asarray(y) * data.y_scale,
                    yerr=MC_ERROR_BAR_SE * np.asarray(se) * data.y_scale, fmt="o", ms=4, capsize=3,
                    color=colours.get(base), label=label)
    if data.x_log:
        ax.set_xscale("log")
    if data.y_log:
        ax.set_yscale("log")
    ax.set_xlabel(data.x_label)
    ax.set_ylabel(data.y_label)
    ax.set_title(data.title, fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    if data.caption:
        fig.text(0.01, -0.02, data.caption, fontsize=7, ha="left", va="top", wrap=True)
    return _save(fig, path)


def plot_root_locus(path, data) -> Path:
    """Draw a :class:`simulator.analysis.figures.RootLocusData`: the eigenvalues coloured by speed (left),
    the hunting mode's real part against speed with V_c marked (right)."""
    kmh = data.speeds * 3.6
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.6))
    lam = data.eigenvalues
    upper = lam.imag >= 0
    vv = np.broadcast_to(kmh[:, None], lam.shape)
    sc = ax.scatter(lam.real[upper], lam.imag[upper] / (2 * np.pi), c=vv[upper], s=4, cmap="viridis",
                    label="eigenvalues")
    fig.colorbar(sc, ax=ax, label="speed [km/h]")
    ax.plot(data.hunting.real, data.hunting.imag / (2 * np.pi), "r-", lw=1.5, label="hunting mode")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Re $\\lambda$ [1/s]")
    ax.set_ylabel("Im $\\lambda$ / 2$\\pi$ [Hz]")
    # The hunting mode lives near the imaginary axis: show the slow, low-frequency modes.
    ax.set_xlim(-20.0, max(2.0, 1.2 * np.nanmax(data.hunting.real)))
    ax.set_ylim(0.0, 18.0)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, alpha=0.3)
    ax2.plot(kmh, data.hunting.real, "r-", label="hunting mode Re $\\lambda$")
    ax2.plot(kmh, lam.real.max(axis=1), "k:", lw=1, label="max Re $\\lambda$ (all modes)")
    ax2.axhline(0.0, color="k", lw=0.8)
    if np.isfinite(data.critical_speed):
        vc = data.critical_speed * 3.6
        ax2.axvline(vc, color="r", ls="--", lw=0.8)
        ax2.annotate(f"V_c = {vc:.1f} km/h\n({data.hunting_frequency_hz:.2f} Hz)", (vc, 0.0),
                     xytext=(-110, 30), textcoords="offset points", arrowprops={"arrowstyle": "->"},
                     fontsize=8)
        i = int(np.nanargmin(np.abs(kmh - vc)))
        ax.plot(data.hunting.real[i], data.hunting.imag[i] / (2 * np.pi), "r*", ms=10)
        ax.annotate(f"V_c = {vc:.1f} km/h", (data.hunting.real[i], data.hunting.imag[i] / (2 * np.pi)),
                    xytext=(-90, 20), textcoords="offset points", fontsize=8, color="r")
    ax2.set_xlabel("speed V [km/h]")
    ax2.set_ylabel("Re $\\lambda$ [1/s]")
    ax2.legend(fontsize=7)
    ax2.grid(True, alpha=0.3)
    fig.suptitle(data.title, fontsize=10)
    if data.caption:
        fig.text(0.01, -0.02, data.caption, fontsize=7, ha="left", va="top")
    return _save(fig, path)


def plot_paper_figures(directory, figures: dict, fmt: str = "png") -> list[Path]:
    """Draw every figure of :func:`simulator.analysis.figures.paper_figures` into ``directory`` as KEY.FMT."""
    from simulator.analysis.figures import RootLocusData

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for key, data in figures.items():
        draw = plot_root_locus if isinstance(data, RootLocusData) else plot_figure_data
        paths.append(draw(out / f"{key}.{fmt}", data))
    return paths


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
        ax.plot(v[~unb], a[~unb], ms=4, lw=1.0, **st)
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
            ax.axhline(limit, color="k", lw=1.0, ls="-.", label=f"limit {limit:.3g} {unit.replace('$', '')}")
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
