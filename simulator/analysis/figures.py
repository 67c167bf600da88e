"""The paper's Figs. 3-12 and a root locus, as data: one function per figure, no plotting.

Each function takes a :class:`~simulator.scenario.Scenario` (its vehicle, track
PSD and statistics band; the speed and stiffnesses a figure varies are set by
the figure) and returns a small data object in SI units. ``plotting.py`` draws
them (:func:`simulator.plotting.plot_figure_data`,
:func:`simulator.plotting.plot_root_locus`); the figure is a view of these data
and is tested through them.

The axes match the shipped study scenarios (``scenarios/y32-*.toml``), so
``bogie sweep scenarios/y32-speed-sweep.toml`` gives the numbers of Fig. 6.

Monte-Carlo markers (:func:`add_monte_carlo`) come from two sweeps run with
:func:`simulator.analysis.sweep.run_sweep` (common random numbers across the points):
speeds for Fig. 6; k_y x speed x k_x for Figs. 7-12.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

#: Output points, in the order of every (..., 3) array (same labels as plotting.POINT_LABELS).
POINTS = ("centre", "front", "rear")
POINT_LABELS = {"centre": "frame centre", "front": "above front wheelset", "rear": "above rear wheelset"}

#: Lateral primary stiffnesses of Figs. 3 and 7-12 [N/m].
KY_VALUES_N_M = (4e6, 7e6, 10e6)
#: Fig. 3: k_x from 1 to 100 MN/m, log-spaced [N/m] (scenarios/y32-critical-speed-vs-kx.toml).
FIG3_KX_N_M = np.geomspace(1e6, 1e8, 41)
#: Figs. 4 and 5: frequencies [Hz] and speed [km/h].
FIG4_F_HZ = np.linspace(0.0, 20.0, 2001)
FIG5_F_HZ = np.linspace(2.0, 4.0, 801)
RESPONSE_SPEED_KM_H = 200.0
#: Fig. 6: speeds 50-250 km/h (scenarios/y32-speed-sweep.toml).
FIG6_SPEEDS_KM_H = np.arange(50.0, 250.0 + 1e-9, 5.0)
#: Figs. 7-12: k_x from 5 to 100 MN/m [N/m] (scenarios/y32-kx-sweep-200kmh.toml, y32-kx-sweep-speeds.toml).
KX_SWEEP_N_M = np.arange(5e6, 100e6 + 1.0, 2.5e6)
#: Figs. 10-12: speeds [km/h].
FIG10_SPEEDS_KM_H = (100.0, 150.0, 200.0)
#: Root locus: speeds [km/h].
ROOT_LOCUS_SPEEDS_KM_H = np.linspace(20.0, 300.0, 141)
#: Monte-Carlo points (kept few: every point is an ensemble).
MC_SPEEDS_KM_H = (50.0, 100.0, 150.0, 200.0, 250.0)
MC_KX_N_M = (10e6, 25e6, 50e6, 100e6)
#: Error bars of the Monte-Carlo markers: +- this many standard errors.
MC_ERROR_BAR_SE = 2.0


@dataclasses.dataclass
class FigureData:
    """The data of one x-y figure, SI units.

    Attributes
    ----------
    key : str
        File stem, e.g. ``"fig06_rms_vs_speed"``.
    title : str
        Figure title (names the PSD convention where a PSD enters).
    x : ndarray
        Abscissa [SI: N/m, Hz, m/s].
    curves : dict of str -> ndarray
        Legend label -> ordinate [SI], same length as ``x``; NaN where undefined
        (an unstable point).
    x_label, y_label : str
        Axis labels with the display units.
    x_scale, y_scale : float
        Display value = SI value * scale (1e-6 for MN/m, 3.6 for km/h).
    x_log, y_log : bool
    caption : str
        What the figure shows and how it was computed.
    convention : str or None
        PSD convention of the ordinate (None when no PSD enters).
    monte_carlo : dict of str -> (x, y, standard_error)
        Monte-Carlo markers, SI (empty without ``add_monte_carlo``).
    marks : list of (axis, value, label, unit)
        Reference lines: ``axis`` ``"x"`` or ``"y"``, ``value`` SI (a frequency [Hz], a speed [m/s]),
        ``label`` plain text (e.g. the geometric-filter frequency V/(4a), the critical speed V_c),
        ``unit`` the display unit of ``value`` times the axis scale.
    context : str
        What the curves depend on besides the axes (the track spectrum, level and PSD
        convention), shown in the legend so that a figure without its title still names it.
    """

    key: str
    title: str
    x: np.ndarray
    curves: dict
    x_label: str
    y_label: str
    x_scale: float = 1.0
    y_scale: float = 1.0
    x_log: bool = False
    y_log: bool = False
    caption: str = ""
    convention: str | None = None
    monte_carlo: dict = dataclasses.field(default_factory=dict)
    marks: list = dataclasses.field(default_factory=list)
    context: str = ""


@dataclasses.dataclass
class RootLocusData:
    """Eigenvalues against speed.

    Attributes
    ----------
    speeds : ndarray (n,) [m/s]
    eigenvalues : ndarray of complex (n, 12) [1/s]
    hunting : ndarray of complex (n,) [1/s]
        The hunting mode (the one that crosses the imaginary axis at V_c),
        followed by continuity from V_c; positive imaginary part.
    critical_speed : float [m/s]
        NaN when none is found in the searched range.
    hunting_frequency_hz : float
    key, title, caption : str
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    hunting: np.ndarray
    critical_speed: float
    hunting_frequency_hz: float
    key: str = "root_locus"
    title: str = ""
    caption: str = ""


def _psd_words(scenario) -> str:
    psd = scenario.psd()
    return f"{psd.name} ({psd.level}), PSD convention '{psd.convention}'"


def _band(scenario) -> tuple[float, float]:
    return tuple(float(v) for v in scenario["simulation.band_hz"])


def _mn(v: float) -> str:
    return f"{v / 1e6:g} MN/m"


def ky_label(k_y: float) -> str:
    """Legend label of a lateral stiffness."""
    return f"k_y = {_mn(k_y)}"


# --------------------------------------------------------------------------- Fig. 3


def fig3_critical_speed(scenario, k_x=FIG3_KX_N_M, k_y=KY_VALUES_N_M) -> FigureData:
    """Fig. 3: critical speed [m/s] against k_x for each k_y (``stability.critical_speed_sweep``)."""
    from simulator.model.stability import critical_speed_sweep

    p = scenario.vehicle
    k_x = np.asarray(k_x, dtype=float)
    curves = {ky_label(ky): critical_speed_sweep(p.replace(k_y=float(ky)), "k_x", k_x) for ky in k_y}
    return FigureData(
        "fig03_critical_speed_vs_kx", "Fig. 3: influence of k_x on the critical speed", k_x, curves,
        "longitudinal primary stiffness k_x [MN/m]", "critical speed V_c [km/h]", 1e-6, 3.6, x_log=True,
        caption="lowest speed at which an eigenvalue of eqs. (9)-(13) crosses the imaginary axis; "
                "independent of the track PSD")


# --------------------------------------------------------------------------- Figs. 4, 5


def _response_figure(scenario, f, speed_km_h, key, title, y_log) -> FigureData:
    from simulator.model.frequency_response import frequency_response

    f = np.asarray(f, dtype=float)
    H = np.abs(frequency_response(scenario.vehicle, speed_km_h / 3.6, f).points)
    curves = {POINT_LABELS[n]: H[:, i] for i, n in enumerate(POINTS)}
    # the geometric filter: the in-phase part of the input vanishes at (2n+1) V/(4a) (docs/model.md,
    # section 5, "Geometric filter"; the response minima lie near, not on, these)
    f_geo = speed_km_h / 3.6 / (4.0 * scenario.vehicle.a)
    marks = [("x", (2 * n + 1) * f_geo, "V/(4a)" if n == 0 else f"{2 * n + 1}V/(4a)", "Hz")
             for n in range(int(f.max() / f_geo) + 1) if f.min() <= (2 * n + 1) * f_geo <= f.max()]
    return FigureData(key, f"{title} at {speed_km_h:g} km/h", f, curves, "frequency f [Hz]",
                      "|H| of the lateral displacement [m/m]", y_log=y_log,
                      caption="modulus of eq. (24) per unit alignment amplitude (independent of the PSD "
                              "convention)", marks=marks, context=f"V = {speed_km_h:g} km/h")


def fig4_frequency_response(scenario, f=FIG4_F_HZ, speed_km_h=RESPONSE_SPEED_KM_H) -> FigureData:
    """Fig. 4: ``|H|`` of the frame's lateral displacement at centre/front/rear, 0-20 Hz (eq. 24)."""
    return _response_figure(scenario, f, speed_km_h, "fig04_frequency_response",
                            "Fig. 4: frequency response of the bogie", y_log=True)


def fig5_frequency_response(scenario, f=FIG5_F_HZ, speed_km_h=RESPONSE_SPEED_KM_H) -> FigureData:
    """Fig. 5: as Fig. 4 over 2-4 Hz (linear scale)."""
    return _response_figure(scenario, f, speed_km_h, "fig05_frequency_response_2_4hz",
                            "Fig. 5: frequency response of the bogie (2-4 Hz)", y_log=False)


# --------------------------------------------------------------------------- Fig. 6


def _rms_or_nan(p, V, psd, band, vc: float) -> np.ndarray:
    from simulator.model.frequency_response import rms_acceleration

    if math.isfinite(vc) and V >= vc:
        return np.full(3, np.nan)
    return rms_acceleration(p, V, psd, band).rms


def fig6_rms_vs_speed(scenario, speeds_km_h=FIG6_SPEEDS_KM_H) -> FigureData:
    """Fig. 6: eq. (18) r.m.s. acceleration [m/s^2] at the three points against speed.

    NaN at and above the critical speed (no stationary response).
    """
    from simulator.model.stability import critical_speed

    p, psd, band = scenario.vehicle, scenario.psd(), _band(scenario)
    vc = critical_speed(p, v_max=900 / 3.6).speed
    V = np.asarray(speeds_km_h, dtype=float) / 3.6
    rms = np.array([_rms_or_nan(p, v, psd, band, vc) for v in V]).reshape(len(V), 3)
    curves = {POINT_LABELS[n]: rms[:, i] for i, n in enumerate(POINTS)}
    return FigureData(
        "fig06_rms_vs_speed", f"Fig. 6: bogie acceleration against speed\n{_psd_words(scenario)}", V, curves,
        "speed V [km/h]", "r.m.s. lateral acceleration [m/s$^2$]", 3.6, 1.0,
        caption=f"eq. (18) over {band[0]:g}-{band[1]:g} Hz; {_psd_words(scenario)}",
        convention=psd.convention, marks=[("x", vc, "V_c", "km/h")] if math.isfinite(vc) else [],
        context=_psd_words(scenario))


# --------------------------------------------------------------------------- Figs. 7-12


@dataclasses.dataclass
class KxGrid:
    """Eq. (18) r.m.s. on a k_y x speed x k_x grid.

    Attributes
    ----------
    k_y : ndarray (n_ky,) [N/m]
    speeds : ndarray (n_v,) [m/s]
    k_x : ndarray (n_kx,) [N/m]
    critical_speed : ndarray (n_ky, n_kx) [m/s]
    rms : ndarray (n_ky, n_v, n_kx, 3) [m/s^2]; NaN where the point is unstable.
    convention : str
    """

    k_y: np.ndarray
    speeds: np.ndarray
    k_x: np.ndarray
    critical_speed: np.ndarray
    rms: np.ndarray
    convention: str


def kx_grid(scenario, k_x=KX_SWEEP_N_M, k_y=KY_VALUES_N_M, speeds_km_h=FIG10_SPEEDS_KM_H) -> KxGrid:
    """The data of Figs. 7-12 at once (``frequency_response.rms_acceleration`` at every point)."""
    from simulator.model.stability import critical_speed_sweep

    p, psd, band = scenario.vehicle, scenario.psd(), _band(scenario)
    k_x = np.asarray(k_x, dtype=float)
    k_y = np.asarray(k_y, dtype=float)
    V = np.asarray(speeds_km_h, dtype=float) / 3.6
    vc = np.array([critical_speed_sweep(p.replace(k_y=float(ky)), "k_x", k_x, v_max=900 / 3.6) for ky in k_y])
    rms = np.full((k_y.size, V.size, k_x.size, 3), np.nan)
    for a, ky in enumerate(k_y):
        for c, kx in enumerate(k_x):
            pk = p.replace(k_x=float(kx), k_y=float(ky))
            for b, v in enumerate(V):
                rms[a, b, c] = _rms_or_nan(pk, v, psd, band, vc[a, c])
    return KxGrid(k_y, V, k_x, vc, rms, psd.convention)


def fig7_9_rms_vs_kx(scenario, k_y: float, speed_km_h: float = 200.0, k_x=KX_SWEEP_N_M,
                     grid: KxGrid | None = None) -> FigureData:
    """Figs. 7 (k_y = 4), 8 (7), 9 (10 MN/m): r.m.s. at the three points against k_x at 200 km/h."""
    if grid is None:
        grid = kx_grid(scenario, k_x, (k_y,), (speed_km_h,))
    a = int(np.argmin(np.abs(grid.k_y - k_y)))
    b = int(np.argmin(np.abs(grid.speeds - speed_km_h / 3.6)))
    number = {4e6: 7, 7e6: 8, 10e6: 9}.get(float(k_y))
    fig = f"Fig. {number}: " if number else ""
    curves = {POINT_LABELS[n]: grid.rms[a, b, :, i] for i, n in enumerate(POINTS)}
    return FigureData(
        f"fig{number:02d}_rms_vs_kx_ky{k_y / 1e6:g}" if number else f"rms_vs_kx_ky{k_y / 1e6:g}",
        f"{fig}bogie acceleration against k_x at {speed_km_h:g} km/h ({ky_label(k_y)})\n"
        f"{_psd_words(scenario)}", grid.k_x, curves,
        "longitudinal primary stiffness k_x [MN/m]", "r.m.s. lateral acceleration [m/s$^2$]", 1e-6, 1.0,
        caption=f"eq. (18) over {_band(scenario)[0]:g}-{_band(scenario)[1]:g} Hz; NaN (gap) where "
                f"{speed_km_h:g} km/h is above the critical speed; {_psd_words(scenario)}",
        convention=grid.convention, context=f"V = {speed_km_h:g} km/h, {ky_label(k_y)}; {_psd_words(scenario)}")


def fig10_12_rear_vs_kx(scenario, k_y: float, speeds_km_h=FIG10_SPEEDS_KM_H, k_x=KX_SWEEP_N_M,
                        grid: KxGrid | None = None) -> FigureData:
    """Figs. 10 (k_y = 4), 11 (7), 12 (10 MN/m): rear r.m.s. against k_x for several speeds."""
    if grid is None:
        grid = kx_grid(scenario, k_x, (k_y,), speeds_km_h)
    a = int(np.argmin(np.abs(grid.k_y - k_y)))
    number = {4e6: 10, 7e6: 11, 10e6: 12}.get(float(k_y))
    curves = {}
    for v in speeds_km_h:
        b = int(np.argmin(np.abs(grid.speeds - v / 3.6)))
        curves[f"V = {v:g} km/h"] = grid.rms[a, b, :, 2]
    fig = f"Fig. {number}: " if number else ""
    return FigureData(
        f"fig{number:02d}_rear_vs_kx_speeds_ky{k_y / 1e6:g}" if number else f"rear_vs_kx_ky{k_y / 1e6:g}",
        f"{fig}acceleration {POINT_LABELS['rear']} against k_x ({ky_label(k_y)})\n{_psd_words(scenario)}",
        grid.k_x, curves, "longitudinal primary stiffness k_x [MN/m]",
        f"r.m.s. lateral acceleration {POINT_LABELS['rear']} [m/s$^2$]", 1e-6, 1.0,
        caption=f"eq. (18) over {_band(scenario)[0]:g}-{_band(scenario)[1]:g} Hz; {_psd_words(scenario)}",
        convention=grid.convention, context=f"{ky_label(k_y)}; {_psd_words(scenario)}")


# --------------------------------------------------------------------------- root locus


def root_locus(scenario, speeds_km_h=ROOT_LOCUS_SPEEDS_KM_H) -> RootLocusData:
    """Eigenvalues of the 12-state matrix against speed, the hunting mode followed from V_c."""
    from simulator.model.stability import critical_speed, eigenvalues

    p = scenario.vehicle
    V = np.asarray(speeds_km_h, dtype=float) / 3.6
    lam = np.array([np.sort_complex(eigenvalues(p, v)) for v in V])
    vc = critical_speed(p, v_max=900 / 3.6)
    hunting = np.full(V.size, np.nan + 0j)
    # Start where max Re is largest near V_c (or at the top speed) and follow the
    # branch by nearest neighbour in both directions.
    i0 = int(np.argmin(np.abs(V - vc.speed))) if vc.found else V.size - 1
    upper = [row[row.imag > 0] for row in lam]
    hunting[i0] = upper[i0][np.argmax(upper[i0].real)]
    for rng in (range(i0 + 1, V.size), range(i0 - 1, -1, -1)):
        prev = hunting[i0]
        for i in rng:
            cand = upper[i]
            if cand.size == 0:
                break
            prev = hunting[i] = cand[np.argmin(np.abs(cand - prev))]
    return RootLocusData(
        V, lam, hunting, vc.speed, vc.hunting_frequency_hz,
        title=f"Root locus, {speeds_km_h[0]:g}-{speeds_km_h[-1]:g} km/h",
        caption="eigenvalues of the 12-state matrix (eqs. 9-13) against speed; the hunting mode crosses "
                "Re = 0 at V_c; independent of the track PSD")


# --------------------------------------------------------------------------- all figures


def paper_figures(scenario, *, points: int | None = None, progress=None) -> dict:
    """Every figure's data, by key (Figs. 3-12 and the root locus).

    ``points`` (>= 2) coarsens every swept axis to that many values (quick looks, tests);
    ``progress(done, total)`` is called after each of the 11 figures.
    """
    kx3, f4, f5, v6, kx, rl = (FIG3_KX_N_M, FIG4_F_HZ, FIG5_F_HZ, FIG6_SPEEDS_KM_H, KX_SWEEP_N_M,
                               ROOT_LOCUS_SPEEDS_KM_H)
    if points is not None:
        kx3 = np.geomspace(kx3[0], kx3[-1], points)
        f4, f5 = np.linspace(f4[0], f4[-1], 10 * points + 1), np.linspace(f5[0], f5[-1], 10 * points + 1)
        v6, kx, rl = (np.linspace(a[0], a[-1], points) for a in (v6, kx, rl))
    out = {}
    total = 5 + 2 * len(KY_VALUES_N_M)

    def add(fig):
        out[fig.key] = fig
        if progress is not None:
            progress(len(out), total)

    add(fig3_critical_speed(scenario, kx3))
    add(fig4_frequency_response(scenario, f4))
    add(fig5_frequency_response(scenario, f5))
    add(fig6_rms_vs_speed(scenario, v6))
    grid = kx_grid(scenario, kx, KY_VALUES_N_M, FIG10_SPEEDS_KM_H)
    for ky in KY_VALUES_N_M:
        add(fig7_9_rms_vs_kx(scenario, ky, 200.0, kx, grid))
    for ky in KY_VALUES_N_M:
        add(fig10_12_rear_vs_kx(scenario, ky, FIG10_SPEEDS_KM_H, kx, grid))
    add(root_locus(scenario, rl))
    return out


def monte_carlo_scenario(scenario, realisations: int, duration_s: float, seed: int | None = None):
    """The base scenario with short ensembles for the figures' Monte-Carlo markers."""
    over = {"simulation.realisations": int(realisations), "simulation.duration_s": float(duration_s)}
    if seed is not None:
        over["simulation.seed"] = int(seed)
    return scenario.with_overrides(over)


def coarsen(values, n: int | None) -> tuple:
    """At most ``n`` of ``values``, evenly picked, first and last kept (all of them for None)."""
    values = tuple(values)
    if n is None or n >= len(values):
        return values
    return tuple(values[i] for i in np.unique(np.round(np.linspace(0, len(values) - 1, max(n, 1))).astype(int)))


def monte_carlo_sweeps(scenario, *, speeds_km_h=MC_SPEEDS_KM_H, k_x=MC_KX_N_M, k_y=KY_VALUES_N_M,
                       kx_speeds_km_h=FIG10_SPEEDS_KM_H, points: int | None = None, progress=None,
                       threads=None, executor=None):
    """The two Monte-Carlo sweeps of the figures: (over speed, over k_y x speed x k_x).

    ``scenario`` sets the ensembles (see :func:`monte_carlo_scenario`); ``points``
    keeps at most that many speeds and k_x values (:func:`coarsen`). Returns two
    :class:`~simulator.analysis.sweep.SweepResult` with common random numbers across
    each sweep's points.
    """
    from simulator.analysis.sweep import run_sweep

    speeds_km_h, k_x, kx_speeds_km_h = (coarsen(v, points) for v in (speeds_km_h, k_x, kx_speeds_km_h))

    s1 = dataclasses.replace(scenario, sweep={"speed_km_h": [float(v) for v in speeds_km_h]})
    s2 = dataclasses.replace(scenario, sweep={"k_y": [float(v) for v in k_y],
                                              "speed_km_h": [float(v) for v in kx_speeds_km_h],
                                              "k_x": [float(v) for v in k_x]})
    n1 = len(speeds_km_h)
    n2 = len(k_y) * len(kx_speeds_km_h) * len(k_x)

    def prog(offset):
        return None if progress is None else (lambda done, total: progress(offset + done, n1 + n2))

    r1 = run_sweep(s1, monte_carlo=True, progress=prog(0), threads=threads, executor=executor)
    r2 = run_sweep(s2, monte_carlo=True, progress=prog(n1), threads=threads, executor=executor)
    return r1, r2


def add_monte_carlo(figures: dict, speed_sweep, kx_sweep) -> dict:
    """Attach the Monte-Carlo markers of the two sweeps to Figs. 6-12 (in place; returns ``figures``)."""
    mc = f"Monte Carlo, +-{MC_ERROR_BAR_SE:g} SE"
    V = np.asarray(speed_sweep.axes[0].values, dtype=float) / 3.6
    fig6 = figures.get("fig06_rms_vs_speed")
    if fig6 is not None:
        for i, n in enumerate(POINTS):
            fig6.monte_carlo[f"{POINT_LABELS[n]} ({mc})"] = (
                V, speed_sweep.mc_rms[:, i], speed_sweep.mc_standard_error[:, i])
    ky_axis, v_axis, kx_axis = (np.asarray(a.values, dtype=float) for a in kx_sweep.axes)
    for a, ky in enumerate(ky_axis):
        b200 = np.nonzero(np.isclose(v_axis, 200.0))[0]
        for fig in figures.values():
            if not isinstance(fig, FigureData) or not fig.key.endswith(f"_ky{ky / 1e6:g}"):
                continue
            if fig.key.startswith(("fig07", "fig08", "fig09")) and b200.size:
                for i, n in enumerate(POINTS):
                    fig.monte_carlo[f"{POINT_LABELS[n]} ({mc})"] = (
                        kx_axis, kx_sweep.mc_rms[a, b200[0], :, i], kx_sweep.mc_standard_error[a, b200[0], :, i])
            elif fig.key.startswith(("fig10", "fig11", "fig12")):
                for b, v in enumerate(v_axis):
                    fig.monte_carlo[f"V = {v:g} km/h ({mc})"] = (
                        kx_axis, kx_sweep.mc_rms[a, b, :, 2], kx_sweep.mc_standard_error[a, b, :, 2])
    return figures
