"""Sweep files (format ``bogie-hunting-sweep``): per-point results on the grid of a ``[sweep]``.

Layout in ``docs/file-format.md``. One file per sweep; every per-point dataset
has the sweep's shape (+ trailing axes), with one 1-D dimension scale per sweep
axis. Written point by point to ``PATH.partial`` (``point_done`` says which
points are in) under :class:`simulator.io.files.PartialFile`, renamed to PATH by
:meth:`SweepWriter.finish`. Version 2 writes CF ``units``/``long_name``
attributes; version 1 files (``unit``) are read too.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from simulator.errors import InputError
from simulator.io import h5
from simulator.io.files import PartialFile

ACCELERATION_CHANNELS = ("centre", "front", "rear")

SWEEP_FORMAT = "bogie-hunting-sweep"
SWEEP_FORMAT_VERSION = 2
_SWEEP_POINT_DATA = {
    # name: (trailing shape, dtype, unit, description)
    "critical_speed": ((), "f8", "m/s", "critical speed V_c of the point's vehicle (NaN: none below 250 m/s)"),
    "stable": ((), "bool", "1", "True where the point's speed is below its critical speed; "
                                "False points have NaN results"),
    "predicted": ((3,), "f8", "m/s^2", "frequency-domain r.m.s. lateral acceleration, eq. (18), over band_hz "
                                       "(columns centre, front, rear)"),
    "peak_frequency": ((), "f8", "Hz", "frequency of the largest |H| of the frame centre's displacement"),
    "point_done": ((), "bool", "1", "True once the point's results are written"),
}
_SWEEP_MC_DATA = {
    "mc_rms": ((3,), "m/s^2", "Monte-Carlo ensemble r.m.s. lateral acceleration over band_hz"),
    "mc_standard_error": ((3,), "m/s^2", "Monte-Carlo standard error of mc_rms"),
}


def _sweep_attrs(scenario_text: str, axes, *, convention: str, monte_carlo: bool, realisations: int,
                 extra: Mapping[str, object] | None) -> dict:
    out = {
        "convention": str(convention), "scenario": str(scenario_text), "monte_carlo": bool(monte_carlo),
        "axes": np.array([a.name for a in axes], dtype=h5.STRING),
        "axis_keys": np.array([a.key for a in axes], dtype=h5.STRING),
        "realisations": int(realisations) if monte_carlo else 0,
    }
    for k, v in (extra or {}).items():
        out[k] = v
    return out


class SweepWriter:
    """Writes a sweep (format "bogie-hunting-sweep" v2) point by point: ``run_sweep``'s ``on_point``.

    Parameters
    ----------
    path : str or Path
        The sweep file; writing goes to ``PATH.partial``, renamed by :meth:`finish`.
    axes : sequence of SweepAxis
        The sweep axes (``name``, ``key``, ``values``, ``unit``), C order.
    scenario_text : str
        The scenario's TOML text, ``[sweep]`` table included (checked on resume).
    convention : str
        PSD convention of the results.
    monte_carlo : bool
        Whether Monte-Carlo ensembles are run at every point.
    realisations : int
        Ensemble size N (Monte Carlo).
    attrs : mapping, optional
        More root attributes (psd, level, band_hz, seed, ...).
    force, resume : bool
        As for :class:`~simulator.io.runs.RunWriter`: overwrite; or continue ``PATH.partial``
        (:meth:`mc_done` then gives the completed points).
    """

    def __init__(self, path, axes, *, scenario_text: str, convention: str, monte_carlo: bool = False,
                 realisations: int = 0, attrs: Mapping[str, object] | None = None, force: bool = False,
                 resume: bool = False, channels=ACCELERATION_CHANNELS):
        self.axes = tuple(axes)
        #: The three columns: the paper's frame points, or a vehicle's acceleration outputs.
        self.channels = tuple(channels)
        self.shape = tuple(len(a.values) for a in self.axes)
        self.monte_carlo = bool(monte_carlo)
        self.realisations = int(realisations)
        self._f = None
        self.file = PartialFile(path, force=force, resume=resume, what="sweep")
        self.path, self.partial = self.file.path, self.file.partial
        try:
            if resume:
                self._f = h5.open_file(self.partial, "r+", "; delete it or start again with --force")
                self._check_same(scenario_text)
                self._f.attrs["resumed"] = h5.now()
                self._f.flush()
                return
            self._f = f = h5.open_file(self.partial, "w")
            self._layout(f, scenario_text, convention, attrs)
        except BaseException:
            f, self._f = self._f, None
            h5.release(f, self.file, keep=resume)
            raise

    def _layout(self, f, scenario_text, convention, attrs) -> None:
        monte_carlo, realisations = self.monte_carlo, self.realisations
        h5.stamp(f, SWEEP_FORMAT, SWEEP_FORMAT_VERSION)
        f.attrs["complete"] = False
        f.attrs["completed_points"] = 0
        for k, v in _sweep_attrs(scenario_text, self.axes, convention=convention, monte_carlo=monte_carlo,
                                 realisations=realisations, extra=attrs).items():
            f.attrs[k] = v
        scales = []
        for a in self.axes:
            values = list(a.values)
            if all(isinstance(v, str) for v in values):
                d = f.create_dataset(a.name, data=np.array(values, dtype=h5.STRING))
            else:
                d = f.create_dataset(a.name, data=np.asarray(values, dtype=float))
            h5.set_units(d, a.unit, f"sweep axis: scenario key {a.key}")
            d.attrs["key"] = a.key
            d.make_scale(a.name)
            scales.append(d)
        ch = h5.scale(h5.string_dataset(f, "channel", self.channels, "output point of each column"),
                      "channel")
        fills = {"f8": np.nan, "bool": False}

        def make(name, tail, dtype, unit, desc, extra_scales=()):
            d = h5.new_dataset(f, name, unit, desc, shape=self.shape + tail, dtype=dtype,
                               fill=fills.get(dtype, np.nan))
            for k, s in enumerate(scales):
                d.dims[k].attach_scale(s)
            for k, s in enumerate(extra_scales):
                d.dims[len(scales) + k].attach_scale(s)
            return d

        for name, (tail, dtype, unit, desc) in _SWEEP_POINT_DATA.items():
            make(name, tail, dtype, unit, desc, (ch,) if tail else ())
        if self.monte_carlo:
            r = h5.scale(h5.new_dataset(f, "realisation", "1", "realisation index k (track seed: child k of "
                                        "SeedSequence(seed)); the same track at every point (common random "
                                        "numbers)", data=np.arange(self.realisations, dtype="i8")), "realisation")
            for name, (tail, unit, desc) in _SWEEP_MC_DATA.items():
                make(name, tail, "f8", unit, desc, (ch,))
            d = make("mc_mean_square", (self.realisations, 3), "f8", "(m/s^2)^2",
                     "per-realisation band mean square of the acceleration (columns: dataset channel)",
                     (r, ch))
            d.attrs["columns"] = np.array(self.channels, dtype=h5.STRING)
        f.flush()

    def _check_same(self, scenario_text: str) -> None:
        f, name = self._f, str(self.partial)
        problem = None
        if h5.plain(f.attrs.get("format")) != SWEEP_FORMAT:
            problem = f"it is not a {SWEEP_FORMAT} file"
        elif bool(f.attrs.get("complete", False)):
            problem = "it is already complete"
        elif int(h5.plain(f.attrs.get("format_version", 0))) != SWEEP_FORMAT_VERSION:
            problem = f"it is format version {h5.plain(f.attrs.get('format_version'))}; start again with --force"
        elif h5.scenario_body(h5.plain(f.attrs.get("scenario", ""))) != h5.scenario_body(scenario_text):
            problem = "it was written for another scenario (its 'scenario' attribute differs)"
        elif bool(f.attrs.get("monte_carlo", False)) != self.monte_carlo:
            problem = "it was written " + ("without" if self.monte_carlo else "with") + " --monte-carlo"
        elif self.monte_carlo and int(f.attrs.get("realisations", 0)) != self.realisations:
            problem = f"its realisations are {int(f.attrs['realisations'])}, this sweep's {self.realisations}"
        elif tuple(f["point_done"].shape) != self.shape:
            problem = f"its shape is {tuple(f['point_done'].shape)}, this sweep's {self.shape}"
        if problem:
            raise InputError(f"cannot resume {name!r}: {problem}")

    @property
    def done(self) -> np.ndarray:
        """Flat boolean array: which points are written."""
        return np.asarray(self._f["point_done"][()], dtype=bool).ravel()

    def mc_done(self) -> dict:
        """{flat point index: {"mean_square", "hunted"}} of the written points (``run_sweep(mc_done=...)``)."""
        if not self.monte_carlo:
            return {}
        ms = self._f["mc_mean_square"]
        hu = self._f.get("mc_hunted")
        out = {}
        for i in np.nonzero(self.done)[0]:
            at = np.unravel_index(int(i), self.shape)
            out[int(i)] = {"mean_square": np.asarray(ms[at], dtype=float),
                           "hunted": None if hu is None else np.asarray(hu[at], dtype=bool)}
        return out

    def _hunting_layout(self) -> None:
        """The hunting datasets, created with the first point that has them (a nonlinear contact)."""
        f = self._f
        if "mc_hunted" in f:
            return
        scales = [f[a.name] for a in self.axes]

        def make(name, tail, dtype, unit, desc, extra=()):
            d = h5.new_dataset(f, name, unit, desc, shape=self.shape + tail, dtype=dtype,
                               fill=False if dtype == "bool" else np.nan)
            h5.attach(d, *scales, *extra)
            return d

        make("mc_hunted", (self.realisations,), "bool", "1", "whether each realisation hunted (nonlinear contact; "
             "docs/model.md, Hunting)", (f["realisation"],))
        make("mc_hunting_fraction", (), "f8", "1", "fraction of the realisations that hunted")
        make("mc_hunting_ci95", (2,), "f8", "1", "95 % Wilson interval of mc_hunting_fraction (low, high)")

    def write_point(self, index: int, freq: Mapping, mc: Mapping | None = None) -> None:
        """Write one point (``run_sweep``'s ``on_point(index, frequency_result, monte_carlo)``).

        ``mc``: None, or ``{"mean_square": (N, 3), "rms": (3,), "standard_error": (3,)}``
        (the statistics arrive computed; NaN where the point is unstable).
        """
        f = self._f
        at = np.unravel_index(int(index), self.shape)
        f["critical_speed"][at] = float(freq["critical_speed_m_s"])
        f["stable"][at] = bool(freq["stable"])
        f["predicted"][at] = np.asarray(freq["rms_acceleration_m_s2"], dtype=float)
        f["peak_frequency"][at] = float(freq["peak_frequency_hz"])
        if self.monte_carlo and mc is not None:
            f["mc_mean_square"][at] = np.asarray(mc["mean_square"], dtype=float)
            f["mc_rms"][at] = np.asarray(mc["rms"], dtype=float)
            f["mc_standard_error"][at] = np.asarray(mc["standard_error"], dtype=float)
            if "hunted" in mc:
                self._hunting_layout()
                f["mc_hunted"][at] = np.asarray(mc["hunted"], dtype=bool)
                f["mc_hunting_fraction"][at] = float(mc["hunting_fraction"])
                f["mc_hunting_ci95"][at] = np.asarray(mc["hunting_ci95"], dtype=float)
        f["point_done"][at] = True
        f.attrs["completed_points"] = int(np.count_nonzero(f["point_done"][()]))
        f.flush()

    __call__ = write_point

    def finish(self, result) -> Path:
        """Write the whole ``SweepResult`` (every point), mark complete, rename PATH.partial to PATH."""
        f = self._f
        f["critical_speed"][...] = result.critical_speed
        f["stable"][...] = result.stable
        f["predicted"][...] = result.predicted
        f["peak_frequency"][...] = result.peak_frequency
        if self.monte_carlo:
            f["mc_rms"][...] = result.mc_rms
            f["mc_standard_error"][...] = result.mc_standard_error
            f["mc_mean_square"][...] = result.mc_mean_square
            if getattr(result, "mc_hunted", None) is not None:
                self._hunting_layout()
                f["mc_hunted"][...] = result.mc_hunted
                f["mc_hunting_fraction"][...] = result.mc_hunting_fraction
                f["mc_hunting_ci95"][...] = result.mc_hunting_ci95
            f.attrs["period_m"] = float("nan") if result.period_m is None else float(result.period_m)
        f["point_done"][...] = True
        f.attrs["completed_points"] = int(np.prod(self.shape))
        self._f = None
        return h5.commit(f, self.file)

    def abort(self, keep: bool = True) -> None:
        """Close, leaving PATH.partial with complete = False (continue it with resume=True); ``keep =
        False`` deletes it (nothing was computed: a failure before the first point)."""
        f, self._f = self._f, None
        h5.release(f, self.file, keep=keep)


def read_sweep_file(path, *, allow_partial: bool = False) -> dict:
    """Read a sweep file into plain data (``simulator.analysis.sweep.read_sweep`` builds the result object).

    Refuses, with one line, files that are not sweep files, of a newer version,
    or incomplete (unless ``allow_partial``: unwritten points are NaN).

    Returns
    -------
    dict
        ``axes``: [(key, values)], ``data``: {dataset: array}, ``units``:
        {name: units} (axes and datasets), ``convention``, ``scenario`` (the
        file's text, with its ``[sweep]`` table), ``period_m`` (float or None),
        ``complete`` (bool).
    """
    name = str(path)
    if not Path(path).exists():
        raise InputError(f"sweep file {name!r} does not exist")
    f = h5.open_file(Path(path), "r")
    try:
        with f:
            h5.refuse_external_links(f, name)
            h5.check_format(f, name, SWEEP_FORMAT, SWEEP_FORMAT_VERSION)
            if not bool(h5.plain(f.attrs.get("complete", False))) and not allow_partial:
                raise InputError(f"{name!r} is incomplete: {int(h5.plain(f.attrs.get('completed_points', 0)))} points "
                                 "written (an interrupted sweep); continue it with bogie sweep ... --resume")
            axes, units, data = [], {}, {}
            for axis_name, key in zip(h5.plain(f.attrs["axes"]), h5.plain(f.attrs["axis_keys"])):
                d = f[axis_name]
                axes.append((key, tuple(h5.plain(v) for v in d[()].tolist())))
                units[axis_name] = h5.units_of(d, "1")
            for k in list(_SWEEP_POINT_DATA) + list(_SWEEP_MC_DATA) + ["mc_mean_square", "mc_hunted",
                                                                         "mc_hunting_fraction", "mc_hunting_ci95"]:
                if k in f:
                    data[k] = f[k][()]
                    units[k] = h5.units_of(f[k], "1")
            period = h5.plain(f.attrs.get("period_m", float("nan")))
            return {"axes": axes, "data": data, "units": units, "convention": h5.plain(f.attrs["convention"]),
                    "scenario": h5.plain(f.attrs["scenario"]),
                    "period_m": period if isinstance(period, float) and np.isfinite(period) else None,
                    "complete": bool(h5.plain(f.attrs.get("complete", False))),
                    "channels": tuple(h5.plain(v) for v in f["channel"][()].tolist()) if "channel" in f else None}
    except InputError:
        raise
    except (OSError, KeyError, RuntimeError) as exc:
        raise InputError(f"{name!r} cannot be read (corrupted?): {h5.one_line(exc)}") from None
