"""Run files (format ``bogie-hunting-run``): the histories and statistics of an ensemble.

Layout in ``docs/file-format.md``. Version 2 stores every selected output as
``output/<name>`` (``units``, ``long_name``); version 1 files (three
``acceleration/<point>`` datasets, ``unit`` attributes) are still read, their
channels named as in version 2.

Writing goes to ``PATH.partial`` under the policy of
:class:`simulator.io.files.PartialFile` (locked, renamed when complete). The
histories are chunked (:data:`CHUNK_ROWS`, :data:`TIME_CHUNK`): the engine
streams chunks of 4096 steps for blocks of 128 realisations, so every engine
write covers whole HDF5 chunks and nothing is read back
(``scripts/bench_hdf5.py``: 4 rows per chunk writes ~20 % faster than 1 row).
The writers only store: statistics arrive computed (the engine's
:class:`~simulator.engine.ensemble.Block`, its accumulators' checkpoints, the
finished :class:`~simulator.engine.ensemble.EnsembleResult`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import gc
import io
import math
import os
import uuid
from pathlib import Path

import h5py
import numpy as np

from simulator import interrupts
from simulator.engine.resources import free_bytes  # module-level: the tests inject a full disk here
from simulator.errors import DiskFullError, InputError, WriteError
from simulator.io import h5
from simulator.io.files import PartialFile, partial_path

RUN_FORMAT = "bogie-hunting-run"
RUN_FORMAT_VERSION = 4
#: Steps per HDF5 chunk of a history (one realisation per chunk row); see scripts/bench_hdf5.py.
TIME_CHUNK = 4096
#: Realisations per HDF5 chunk of a history (a divisor of ensemble.BLOCK_REALISATIONS).
CHUNK_ROWS = 4
STORES = ("histories", "statistics", "all")
#: ``statistics`` dataset (format version 4): every stored history's per-realisation mean square over
#: its whole record, so that validate covers every stored sample (issue 28: samples outside every Welch
#: segment could be changed unseen).
HISTORY_MEAN_SQUARE = "history_mean_square"
#: Its column scale: each column's dataset path.
HISTORY_SCALE = "history"
#: Attributes of ``statistics``: the validity maxima (largest wheelset lateral displacement relative to
#: the track [m], largest creepage), the largest over the blocks stored so far while the run goes on.
MAXIMA_ATTRS = ("max_wheelset_lateral_displacement_m", "max_creepage")
INPUT_CHANNELS = ("eta_front", "eta_rear")
_INPUT_DESC = {"eta_front": "track alignment under the front wheelset (wheelset 1)",
               "eta_rear": "track alignment under the rear wheelset (wheelset 2)"}
#: Version-1 channels and their version-2 names.
V1_ACCELERATIONS = {"centre": "frame_acceleration_centre", "front": "frame_acceleration_front",
                    "rear": "frame_acceleration_rear"}
#: Format of the temporary part files of a distributed run (not a run file; see RunPartWriter).
PART_FORMAT = "bogie-hunting-run-part"


def state_names() -> list[tuple[str, int, str, str]]:
    """(name, state index, units, long_name) of the 12 states, in the order of x = [q, q']."""
    from simulator.model.matrices import COORDINATES

    out = []
    for i, c in enumerate(COORDINATES):
        unit = "rad" if c.startswith("alpha") else "m"
        out.append((c, i, unit, f"{c} ({'yaw angle' if unit == 'rad' else 'lateral displacement'})"))
    for i, c in enumerate(COORDINATES):
        unit = "rad/s" if c.startswith("alpha") else "m/s"
        out.append((c + "_dot", 6 + i, unit, f"time derivative of {c}"))
    return out


def plan_layout(plan) -> dict:
    """The inputs and states of a run's layout: the paper's bogie's (``eta_front``, ``eta_rear``, the 12
    states of :func:`state_names`), or a vehicle's (``eta_<wheelset>``; states named and with units from
    its :class:`~simulator.model.vehicle.VehicleModel`, never inferred from a name)."""
    model = getattr(plan, "vehicle_model", None)
    if model is None:
        return {"inputs": INPUT_CHANNELS, "states": None}
    return {"inputs": tuple(model.inputs),
            "states": tuple((n, i, u, f"{n} (state of {model.vehicle.name})")
                            for i, (n, u) in enumerate(zip(model.state_names, model.state_units)))}


def metadata_layout(metadata: dict) -> dict:
    """:func:`plan_layout` from a run file's root attributes (``inputs``, ``state_names``, ``state_units``:
    written for vehicles; a file without them is the paper's bogie's)."""
    inputs = metadata.get("inputs")
    if not inputs:
        return {"inputs": INPUT_CHANNELS, "states": None}
    names, units = list(metadata.get("state_names") or []), list(metadata.get("state_units") or [])
    return {"inputs": tuple(inputs), "states": tuple((n, i, u, n) for i, (n, u) in enumerate(zip(names, units)))}


#: The groups of a run file that hold histories (:func:`channel_paths`): version 1's accelerations, then
#: the outputs, the wheelset inputs and the states.
HISTORY_GROUPS = ("acceleration", "output", "input", "state")


def channel_paths(store: str, outputs=None, version: int = RUN_FORMAT_VERSION, *, inputs=INPUT_CHANNELS,
                  states=None) -> dict[str, tuple[str, str]]:
    """Channel name -> (dataset path, units) of the histories a run file of this store holds.

    ``outputs``: the run's outputs (Output objects or names; default the three
    frame accelerations). ``inputs``, ``states``: a vehicle's (:func:`plan_layout`); default the paper's
    bogie's.
    """
    from simulator.model.outputs import Output, as_outputs

    if store == "statistics":
        return {}
    if isinstance(outputs, (tuple, list)) and outputs and all(isinstance(o, Output) for o in outputs):
        outs = tuple(outputs)
    elif inputs is not INPUT_CHANNELS and outputs is not None:  # a vehicle's outputs by name: units unknown here
        outs = tuple(Output(str(o), "", "", "", "", "") for o in outputs)
    else:
        outs = as_outputs(outputs)
    if version == 1:
        back = {v: k for k, v in V1_ACCELERATIONS.items()}
        out = {o.name: (f"acceleration/{back[o.name]}", o.unit) for o in outs}
    else:
        out = {o.name: (f"output/{o.name}", o.unit) for o in outs}
    out.update({c: (f"input/{c}", "m") for c in inputs})
    if store == "all":
        out.update({n: (f"state/{n}", u) for n, _, u, _ in (state_names() if states is None else states)})
    return out


def _unit_squared(u: str) -> str:
    if u == "1":
        return "1"
    return f"({u})^2" if ("/" in u or "^" in u) else f"{u}^2"


def _common(units) -> str:
    units = list(units)
    return units[0] if len(set(units)) == 1 else "see column_units"


def _track_quality_attrs(psd) -> dict:
    """The track-quality attributes of a run's spectrum (D1/D2 sigma, bands, scaling; docs/file-format.md)."""
    from simulator.track.psd import ScaledPSD
    from simulator.track.quality import track_quality

    q = track_quality(psd)
    scaled = isinstance(psd, ScaledPSD)
    return {"track_sigma_d1_m": float(q.d1_m), "track_sigma_d2_m": float(q.d2_m),
            "track_band_d1_m": np.asarray(q.bands_m["d1"], dtype=float),
            "track_band_d2_m": np.asarray(q.bands_m["d2"], dtype=float),
            "track_psd_factor": float(psd.factor) if scaled else 1.0,
            "track_sigma_d1_target_m": float(psd.sigma_target_m) if scaled else 0.0}


def _plan_attrs(plan, store: str, float32: bool) -> dict:
    """The root attributes a plan determines (see docs/file-format.md)."""
    psd = plan.psd
    spec = plan.track.spectral
    if spec is not None:
        lam = [float(v) for v in spec.wavelength_band_m]
    else:  # filter / measured tracks carry every wavelength the grid resolves
        lam = [2.0 * float(plan.dx), float("inf")]
    scenario = plan.scenario
    return {
        **_track_quality_attrs(psd),
        "realisations": int(plan.realisations), "seed": int(plan.seed),
        "speed_m_s": float(plan.speed), "dt_s": float(plan.dt), "warm_up_s": float(plan.warm_up),
        "duration_s": float(plan.duration), "method": str(plan.method),
        "convention": str(psd.convention), "psd": str(psd.name), "level": str(psd.level),
        "track_method": str(plan.track_method),
        "wavelength_band_m": np.asarray(lam, dtype=float),
        "band_hz": np.asarray(plan.effective_band_hz, dtype=float),
        "requested_band_hz": np.asarray(plan.band_hz, dtype=float),
        "statistics_filter": str(plan.statistics_filter), "store": store,
        "outputs": np.array(plan.output_names, dtype=h5.STRING),
        "history_dtype": "float32" if float32 else "float64",
        "scenario": scenario.to_toml() if scenario is not None else "",
    }


def tabulated_base(psd):
    """The :class:`~simulator.track.psd.TabulatedPSD` table under ``psd`` (scaled or not), or None."""
    from simulator.track.psd import ScaledPSD, TabulatedPSD

    base = psd.base if isinstance(psd, ScaledPSD) else psd
    return base if isinstance(base, TabulatedPSD) and base.function is None else None


def _write_psd_table(f: h5py.File, psd) -> None:
    """A tabulated spectrum's table (``track_psd_table/``), so that the file validates without the CSV."""
    table = tabulated_base(psd)
    if table is None:
        return
    g = f.create_group("track_psd_table")
    g.attrs["convention"] = str(table.convention)
    h5.new_dataset(g, "wavenumber", "rad/m", "wavenumber Omega of the table's points", data=table.Omega)
    h5.new_dataset(g, "psd", "m^2/(rad/m)", f"track PSD S(Omega) at the points, convention {table.convention!r}",
                   data=table.S)


def read_psd_table_group(f, source: str):
    """The stored table of a tabulated spectrum (``track_psd_table/`` of an open run file), or None.

    Returns a :class:`~simulator.io.psd_table.PSDTable`, checked as a table is (one line naming
    ``source`` if the group is damaged).
    """
    from simulator.io.psd_table import PSDTable
    from simulator.track.psd import TabulatedPSD

    g = f.get("track_psd_table")
    if g is None:
        return None
    try:
        table = PSDTable(np.asarray(g["wavenumber"][()], dtype=float), np.asarray(g["psd"][()], dtype=float),
                         str(h5.plain(g.attrs["convention"])), f"{source} (track_psd_table)")
        TabulatedPSD(table.wavenumber, table.psd, convention=table.convention)  # the checks of a table
    except (KeyError, OSError, ValueError, TypeError, InputError) as exc:
        raise InputError(f"{source!r}: its track_psd_table is damaged ({h5.one_line(exc)})") from None
    return table


class _TimeAxis:
    """k * dt for k in [k0, k0 + n), sliceable without materialising it."""

    def __init__(self, n: int, dt: float, k0: int = 0, step: int = 1):
        self.n, self.dt, self.k0, self.step = n, dt, k0, step

    def __len__(self):
        return self.n

    def __getitem__(self, s: slice):
        i = np.arange(self.n)[s]
        return (self.k0 + i * self.step) * self.dt


def write_scales(f: h5py.File, time_values, realisation_values) -> tuple[h5py.Dataset, h5py.Dataset]:
    """Root ``time`` and ``realisation`` dimension scales (time written in pieces)."""
    n_t = len(time_values)
    t = h5.new_dataset(f, "time", "s", "time of recorded step k, k dt, measured from the end of the warm-up",
                       shape=(n_t,), dtype="f8")
    for k in range(0, n_t, 65536):
        t[k:k + 65536] = time_values[k:k + 65536]
    h5.scale(t, "time")
    r = h5.new_dataset(f, "realisation", "1", "realisation index k (track seed: child k of SeedSequence(seed))",
                       data=np.asarray(realisation_values, dtype="i8"))
    h5.scale(r, "realisation")
    return t, r


def history_group(f, gname, t, r):
    """A history group with hard links to the root scales (h5netcdf/xarray find the dimensions there)."""
    g = f.require_group(gname)
    if "time" not in g:
        g["time"] = t
    if "realisation" not in g:
        g["realisation"] = r
    return g


def _long_name(name: str, outputs, states=None) -> str:
    from simulator.model.outputs import BY_NAME

    own = {o.name: o.long_name for o in outputs if hasattr(o, "long_name")}
    if name in own:
        return own[name]
    if name in BY_NAME:
        return BY_NAME[name].long_name
    if name in _INPUT_DESC:
        return _INPUT_DESC[name]
    if name.startswith("eta_"):
        return f"track alignment under wheelset {name[4:]}"
    return dict((n, d) for n, _, _, d in (state_names() if states is None else states))[name]


def _create_layout(f, *, n_r, time_axis, realisations, store, outputs, dtype, compression, time_chunk,
                   chunk_rows=1, inputs=INPUT_CHANNELS, states=None):
    """Scales, history datasets and the per-realisation statistics of a run file."""
    t, r = write_scales(f, time_axis, realisations)
    n_t = len(time_axis)
    chunks = (max(1, min(n_r, chunk_rows)), max(1, min(n_t, time_chunk)))
    groups = {}
    for name, (path, unit) in channel_paths(store, outputs, inputs=inputs, states=states).items():
        gname, dname = path.split("/")
        if gname not in groups:
            groups[gname] = history_group(f, gname, t, r)
        d = h5.new_dataset(groups[gname], dname, unit, _long_name(name, outputs, states), shape=(n_r, n_t), dtype=dtype,
                           chunks=chunks, compression=compression, fill=np.nan)
        h5.attach(d, r, t)
    st = f.require_group("statistics")
    st["realisation"] = r
    ch = h5.scale(h5.string_dataset(st, "output", [o.name for o in outputs], "output of each column"), "output")
    units = [_unit_squared(o.unit) for o in outputs]
    ms = h5.new_dataset(st, "mean_square", _common(units),
                        "per-realisation band mean square of each output (columns: statistics/output); NaN for "
                        "realisations not yet written", shape=(n_r, len(outputs)), fill=np.nan)
    ms.attrs["column_units"] = np.array(units, dtype=h5.STRING)
    h5.attach(ms, r, ch)
    paths = channel_paths(store, outputs, inputs=inputs, states=states)
    if paths:  # every stored sample enters one check (issue 28): each history's whole-record mean square
        hunits = [_unit_squared(u) for _, u in paths.values()]
        hs = h5.scale(h5.string_dataset(st, HISTORY_SCALE, [p for p, _ in paths.values()],
                                        "dataset path of each column of history_mean_square"), HISTORY_SCALE)
        d = h5.new_dataset(st, HISTORY_MEAN_SQUARE, _common(hunits),
                           "per-realisation mean square of each stored history over its whole record, as stored "
                           "(columns: statistics/history); NaN for realisations not yet written",
                           shape=(n_r, len(paths)), fill=np.nan)
        d.attrs["column_units"] = np.array(hunits, dtype=h5.STRING)
        h5.attach(d, r, hs)


def stored_history_paths(f: h5py.File) -> list[str] | None:
    """The dataset paths of the columns of ``statistics/history_mean_square`` (its scale
    ``statistics/history``); None where the file has neither (format versions before 4, exports,
    statistics-only files)."""
    d = f.get(f"statistics/{HISTORY_MEAN_SQUARE}")
    labels = f.get(f"statistics/{HISTORY_SCALE}")
    if d is None or not isinstance(labels, h5py.Dataset):
        return None
    return [str(h5.plain(p)) for p in np.atleast_1d(labels[()])]


def _write_chunk(f: h5py.File, chunk, rows: slice, names: list[str], states: bool, layout=None) -> dict:
    """Write an engine chunk's histories into rows ``rows`` of a run (or part) file's datasets.

    Returns dataset path -> the rows' sums of squares of the values as stored (for
    :data:`HISTORY_MEAN_SQUARE`)."""
    layout = layout or {"inputs": INPUT_CHANNELS, "states": None}
    ts = slice(chunk.step0, chunk.step0 + chunk.outputs.shape[2])
    sums = {}
    for i, name in enumerate(names):
        sums["output/" + name] = _put(f["output/" + name], rows, ts, chunk.outputs[:, i, :])
    if layout["inputs"] is INPUT_CHANNELS:
        sums["input/eta_front"] = _put(f["input/eta_front"], rows, ts, chunk.eta_front)
        sums["input/eta_rear"] = _put(f["input/eta_rear"], rows, ts, chunk.eta_rear)
    else:
        for name in layout["inputs"]:
            sums["input/" + name] = _put(f["input/" + name], rows, ts, chunk.input(name))
    if states and chunk.states is not None:
        for name, i, _, _ in (state_names() if layout["states"] is None else layout["states"]):
            sums["state/" + name] = _put(f["state/" + name], rows, ts, chunk.states[:, i, :])
    return sums


def _put(d, rs, ts, values) -> np.ndarray:
    """Store ``values`` in ``d[rs, ts]``; the sums of squares of its rows as stored (float64)."""
    v = np.ascontiguousarray(values, dtype=d.dtype)
    d[rs, ts] = v
    return np.einsum("rk,rk->r", v, v, dtype=float)


def write_welch(st, state: dict, n_realisations: int) -> None:
    """The Welch accumulator's checkpoint as ``statistics/welch`` (created on first use)."""
    if "welch" not in st:
        w = st.create_group("welch")
        fr = h5.scale(h5.new_dataset(w, "frequency", "Hz", "Welch bin frequencies",
                                     data=np.asarray(state["frequency"], dtype=float)), "frequency")
        sig = h5.scale(h5.string_dataset(w, "signal", state["channels"], "signal of each row"), "signal")
        row_units = list(state["psd_units"])
        for name, desc in (("psd_sum", "sum over the realisations of their one-sided Welch PSDs"),
                           ("psd", "ensemble-mean one-sided Welch PSD per Hz (psd_sum / count)")):
            d = h5.new_dataset(w, name, _common(row_units), desc, shape=(len(row_units), fr.shape[0]), fill=np.nan)
            d.attrs["row_units"] = np.array(row_units, dtype=h5.STRING)
            h5.attach(d, sig, fr)
        bms_units = [u.removesuffix("/Hz") for u in row_units]
        d = h5.new_dataset(w, "band_mean_square", _common(bms_units),
                           "per-realisation integral of the Welch PSD over band_hz",
                           shape=(n_realisations, len(row_units)), fill=np.nan)
        d.attrs["column_units"] = np.array(bms_units, dtype=h5.STRING)
        h5.attach(d, st["realisation"], sig)
        w.attrs["nperseg"] = int(state["nperseg"])
        w.attrs["decimation"] = int(state.get("decimation", 1))
        w.attrs["window"] = "hann, 50 % overlap, no detrending"
    w = st["welch"]
    if w["psd_sum"].shape != np.shape(state["psd_sum"]):
        raise InputError(f"the Welch sums have shape {np.shape(state['psd_sum'])}, the file's "
                         f"{w['psd_sum'].shape}")
    w["psd_sum"][...] = state["psd_sum"]
    w["psd"][...] = state["psd"]
    bms = np.asarray(state["band_mean_square"], dtype=float)
    if bms.size:
        w["band_mean_square"][: bms.shape[0]] = bms
    w.attrs["count"] = int(state["count"])
    w.attrs["segments"] = int(state["segments"])
    w.attrs["nu"] = float(state["nu"])


def read_welch(st) -> dict | None:
    """``statistics/welch`` as the dict :meth:`WelchAccumulator.restore` takes (None if absent)."""
    if st is None or "welch" not in st or "psd_sum" not in st["welch"]:
        return None
    w = st["welch"]
    count = int(h5.plain(w.attrs.get("count", 0)))
    state = {"frequency": w["frequency"][()], "psd_sum": w["psd_sum"][()], "psd": w["psd"][()],
             "count": count, "segments": int(h5.plain(w.attrs.get("segments", 0))),
             "nperseg": int(h5.plain(w.attrs.get("nperseg", 0))),
             "channels": [h5.plain(v) for v in w["signal"][()]],
             "nu": float(h5.plain(w.attrs.get("nu", 0.0))),
             "decimation": int(h5.plain(w.attrs.get("decimation", 1)))}  # files before it: 1
    state["band_mean_square"] = w["band_mean_square"][:count] if "band_mean_square" in w else None
    return state


def write_hunting(st, state: dict, n_realisations: int) -> None:
    """The hunting detector's checkpoint as ``statistics/hunting`` (created on first use)."""
    if "hunting" not in st:
        g = st.create_group("hunting")
        d = h5.new_dataset(g, "hunted", "1", "whether the realisation hunted (docs/model.md, Hunting)",
                           shape=(n_realisations,), dtype="bool", fill=False)
        h5.attach(d, st["realisation"])
        d = h5.new_dataset(g, "onset_s", "s", "start of the realisation's first hunting run (NaN: none)",
                           shape=(n_realisations,), fill=np.nan)
        h5.attach(d, st["realisation"])
        for k in ("threshold_m", "frequency_hz", "cycles"):
            g.attrs[k] = state[k]
    g = st["hunting"]
    if "flange_contact_episode" not in g and "episodes" in state:
        d = h5.new_dataset(g, "flange_contact_episode", "1", "whether the realisation had a flange-contact episode "
                           "(the rule of docs/model.md, Hunting; 'hunted' is the self-sustained oscillation)",
                           shape=(n_realisations,), dtype="bool", fill=False)
        h5.attach(d, st["realisation"])
    n = int(state["count"])
    g["hunted"][:n] = np.asarray(state["hunted"], dtype=bool)
    g["onset_s"][:n] = np.asarray(state["onset_s"], dtype=float)
    if "episodes" in state:
        g["flange_contact_episode"][:n] = np.asarray(state["episodes"], dtype=bool)
    g.attrs["count"] = n


def read_hunting(st) -> dict | None:
    """``statistics/hunting`` as the detector's checkpoint (None if absent)."""
    if st is None or "hunting" not in st:
        return None
    g = st["hunting"]
    n = int(h5.plain(g.attrs.get("count", 0)))
    return {"hunted": g["hunted"][:n], "onset_s": g["onset_s"][:n], "count": n,
            **({"episodes": g["flange_contact_episode"][:n]} if "flange_contact_episode" in g else {}),
            **{k: h5.plain(g.attrs[k]) for k in ("threshold_m", "frequency_hz", "cycles")}}


#: Room kept free beyond a block's histories: its statistics, checkpoints and HDF5 metadata.
SPACE_MARGIN_BYTES = 16e6


def _check_chunk_indexes(f) -> None:
    """Walk every chunked dataset's index: a file whose last flush failed points beyond its end
    (HDF5: "addr overflow") and raises here, before anything is appended to it."""
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.chunks is not None:
            obj.id.get_num_chunks()

    f.visititems(visit)


class RunWriter:
    """Streams an ensemble into a run file (format "bogie-hunting-run" v2): an engine sink.

    Parameters
    ----------
    path : str or Path
        The run file. Writing goes to ``PATH.partial``; :meth:`close` renames it.
    plan : RunPlan
        The run (its outputs, stepping, track, scenario; see :func:`_plan_attrs`).
    store : {"histories", "statistics", "all"}
        Outputs and inputs in full; statistics only; or also the 12 states.
    float32 : bool
        Store the histories in float32 (statistics stay float64).
    compression : None, "gzip" or int 1-9
        gzip (level 4 for "gzip") with the shuffle filter; off by default.
    force : bool
        Overwrite an existing PATH (or an abandoned PATH.partial).
    resume : bool
        Continue the existing PATH.partial of the same plan; :attr:`completed` tells
        where the engine starts and :meth:`stored_checkpoint` gives the accumulators' state.

    Raises
    ------
    InputError
        As :class:`~simulator.io.files.PartialFile` (exists, interrupted, being
        written); ``resume`` with a partial of another plan.
    """

    def __init__(self, path, plan, *, store: str = "histories", float32: bool = False, compression=None,
                 force: bool = False, resume: bool = False, time_chunk: int = TIME_CHUNK,
                 chunk_rows: int = CHUNK_ROWS):
        if store not in STORES:
            raise InputError(f"store {store!r} is not one of: {', '.join(STORES)}")
        if compression == "gzip":
            compression = 4
        if compression is not None and (isinstance(compression, bool) or not isinstance(compression, int)
                                        or not 1 <= compression <= 9):
            raise InputError(f"compression {compression!r} must be None, 'gzip' or a gzip level 1-9")
        self.plan = plan
        self.store = store
        self.float32 = bool(float32)
        self.names = list(plan.output_names)
        self.layout = plan_layout(plan)
        self.wants_histories = store != "statistics"
        self.wants_states = store == "all"
        self.completed = 0
        self._checked_to = 0
        self._broken = False
        self._sums = {}  # history dataset path -> per-realisation sum of squares of the stored values
        self._compressed = compression is not None
        self._f = None
        with interrupts.critical():  # a signal waits until the layout is whole (or removed)
            self.file = PartialFile(path, force=force, resume=resume, what="run")
            self.path, self.partial = self.file.path, self.file.partial
            self._open(plan, store, compression, resume, time_chunk, chunk_rows)

    def _open(self, plan, store, compression, resume, time_chunk, chunk_rows) -> None:
        try:
            if resume:
                self._f = h5.open_file(self.partial, "r+", "; delete it or start again with --force")
                try:
                    self._check_same_plan()
                    self.completed = int(self._f.attrs["completed_realisations"])
                    self._f["statistics/mean_square"][: self.completed]  # readable up to what it claims
                    _check_chunk_indexes(self._f)
                    self._f.attrs["resumed"] = h5.now()
                    self._f.flush()
                except InputError:
                    raise
                except (KeyError, OSError, RuntimeError, ValueError, TypeError) as exc:
                    raise InputError(f"cannot resume {str(self.partial)!r}: it is damaged ({h5.one_line(exc)}); "
                                     "start again with --force") from None
                return
            self._f = f = h5.open_file(self.partial, "w")
            h5.stamp(f, RUN_FORMAT, RUN_FORMAT_VERSION)
            f.attrs["complete"] = False
            f.attrs["completed_realisations"] = 0
            contact = getattr(plan, "contact", None)
            f.attrs["model"] = "linear" if contact is None or contact.is_linear else "nonlinear contact"
            if contact is not None:
                for k, v in contact.as_dict().items():
                    f.attrs[f"contact_{k}"] = v
            for k, v in _plan_attrs(plan, store, self.float32).items():
                f.attrs[k] = v
            h5.write_parameters(f, plan.params)
            if self.layout["inputs"] is not INPUT_CHANNELS:  # a vehicle: its name, inputs and states
                f.attrs["vehicle"] = plan.vehicle_model.vehicle.name
                f.attrs["inputs"] = np.array(self.layout["inputs"], dtype=h5.STRING)
                f.attrs["input_offsets_m"] = np.asarray(plan.vehicle_model.input_offsets_m, dtype=float)
                f.attrs["state_names"] = np.array([n for n, _, _, _ in self.layout["states"]], dtype=h5.STRING)
                f.attrs["state_units"] = np.array([u for _, _, u, _ in self.layout["states"]], dtype=h5.STRING)
            _write_psd_table(f, plan.psd)
            _create_layout(f, n_r=int(plan.realisations), time_axis=_TimeAxis(int(plan.n_record), float(plan.dt)),
                           realisations=np.arange(int(plan.realisations)), store=store, outputs=plan.outputs,
                           dtype="f4" if self.float32 else "f8", compression=compression, time_chunk=int(time_chunk),
                           chunk_rows=int(chunk_rows), **self.layout)
            f.flush()
        except BaseException:
            # A refused resume leaves the partial as it was; a new file that failed
            # before its layout was complete is of no use and is removed.
            f, self._f = self._f, None
            h5.release(f, self.file, keep=resume)
            raise

    # ------------------------------------------------------------------ resume

    def _check_same_plan(self) -> None:
        f = self._f
        name = str(self.partial)
        if h5.plain(f.attrs.get("format")) != RUN_FORMAT:
            raise InputError(f"cannot resume {name!r}: it is not a {RUN_FORMAT} file")
        if int(h5.plain(f.attrs.get("format_version", 0))) != RUN_FORMAT_VERSION:
            raise InputError(f"cannot resume {name!r}: it is format version "
                             f"{h5.plain(f.attrs.get('format_version'))}, this bogie-hunting writes "
                             f"{RUN_FORMAT_VERSION}; start again with --force")
        if bool(f.attrs.get("complete", False)):
            raise InputError(f"cannot resume {name!r}: it is already complete")
        want = _plan_attrs(self.plan, self.store, self.float32)
        checks = [
            ("scenario", h5.scenario_body(h5.plain(f.attrs.get("scenario", ""))), h5.scenario_body(want["scenario"])),
            ("seed", h5.plain(f.attrs.get("seed")), want["seed"]),
            ("dt_s", h5.plain(f.attrs.get("dt_s")), want["dt_s"]),
            ("number of steps", int(f["time"].shape[0]) if "time" in f else None, int(self.plan.n_record)),
            ("realisations", h5.plain(f.attrs.get("realisations")), want["realisations"]),
            ("store", h5.plain(f.attrs.get("store")), want["store"]),
            ("outputs", h5.plain(f.attrs.get("outputs")), list(self.plan.output_names)),
            ("history dtype", h5.plain(f.attrs.get("history_dtype", "float64")), want["history_dtype"]),
        ]
        if "track_sigma_d1_m" in f.attrs:  # same scenario text, but a PSD table may have changed since
            checks.append(("track D1 standard deviation [m]", float(h5.plain(f.attrs["track_sigma_d1_m"])),
                           want["track_sigma_d1_m"]))
            checks.append(("track PSD factor", float(h5.plain(f.attrs.get("track_psd_factor", 1.0))),
                           want["track_psd_factor"]))
        table = tabulated_base(self.plan.psd)
        if table is not None:  # the table itself, point by point: a change anywhere splits the run in two
            stored = read_psd_table_group(f, name)
            if stored is None:
                raise InputError(f"cannot resume {name!r}: it stores no PSD table (written before run files "
                                 "did), so the table cannot be checked; start again with --force")
            same = (stored.convention == table.convention and np.array_equal(stored.wavenumber, table.Omega)
                    and np.array_equal(stored.psd, table.S))
            if not same:
                src = self.plan.scenario["track.psd_file"] if self.plan.scenario is not None else "this run's"
                raise InputError(f"cannot resume {name!r}: the PSD table ({src}) differs from the one the run "
                                 "began with (its track_psd_table); start again with --force")
        for what, have, new in checks:
            same = (abs(have - new) <= 1e-12 * abs(new)) if isinstance(new, float) and isinstance(have, float) \
                else have == new
            if not same:
                if what == "scenario":
                    raise InputError(f"cannot resume {name!r}: it was written for another scenario "
                                     "(its 'scenario' attribute differs from this run's)")
                if what == "history dtype":
                    flag = "with" if have == "float32" else "without"
                    raise InputError(f"cannot resume {name!r}: its histories are {have}; resume {flag} --float32")
                verb = "are" if what == "outputs" else "is"
                raise InputError(f"cannot resume {name!r}: its {what} {verb} {have!r} but this run's {verb} {new!r}")
        for required in ("time", "realisation", "statistics/mean_square"):
            if required not in f:
                raise InputError(f"cannot resume {name!r}: it lacks {required!r} (interrupted before its layout "
                                 "was written); start again with --force")

    def stored_checkpoint(self, name: str) -> dict | None:
        """The stored state of accumulator ``name`` (``"welch"``, ``"hunting"``) for its ``restore``, or None."""
        if name == "hunting":
            return read_hunting(self._f.get("statistics"))
        if name != "welch":
            return None
        state = read_welch(self._f.get("statistics"))
        if state is not None and state["count"] != self.completed:
            raise InputError(f"cannot resume {str(self.partial)!r}: its Welch sums cover {state['count']} "
                             f"realisations but {self.completed} are complete")
        return state

    def stored_maxima(self) -> tuple[float, float]:
        """The validity maxima (largest wheelset lateral displacement [m], largest creepage) over the
        stored blocks; 0 where none is stored (a partial of an earlier version: its resumed run's
        maxima cover the resumed rows only)."""
        st = self._f["statistics"]
        return tuple(float(st.attrs.get(attr, 0.0)) for attr in MAXIMA_ATTRS)

    def stored_mean_square(self) -> np.ndarray:
        """Per-realisation mean squares (completed, n_y) written so far."""
        return self._f["statistics/mean_square"][: self.completed]

    # ------------------------------------------------------------------ sink protocol

    def start(self, plan) -> None:
        pass

    def _block_bytes(self, rows: int) -> float:
        """Upper estimate of what one block of ``rows`` realisations adds to the file: every history
        dataset's chunks (whole chunks, uncompressed)."""
        if not self.wants_histories or self._compressed:
            return 0.0  # compressed: its size is not known beforehand; the margin and the write checks remain
        per_sample = 4 if self.float32 else 8
        channels = len(channel_paths(self.store, self.plan.outputs, **self.layout))
        n_t = -(-int(self.plan.n_record) // TIME_CHUNK) * TIME_CHUNK
        rows = -(-int(rows) // CHUNK_ROWS) * CHUNK_ROWS + CHUNK_ROWS  # a chunk shared with the next block
        return float(rows) * n_t * channels * per_sample

    def _check_space(self, rows: slice) -> None:
        """Before a block writes anything: stop, with the partial consistent, when the disk cannot take it.

        The previous block ended with a flush that succeeded, so the partial holds
        ``completed`` whole realisations and ``--resume`` continues it once there is room.
        """
        need = self._block_bytes(rows.stop - rows.start) + SPACE_MARGIN_BYTES
        free = free_bytes(self.partial)
        if free < need:
            raise DiskFullError(f"not enough space for realisations {rows.start}..{rows.stop - 1}: they need about "
                                f"{need / 1e6:.4g} MB, {free / 1e6:.4g} MB are free for {str(self.partial)!r}; "
                                f"{self.completed} realisations are safe in it: free space and continue with "
                                "--resume")

    def _guarded(self, doing: str, write, *args) -> None:
        """``write(*args)``; a failure (ENOSPC, EIO) becomes :meth:`_failed`."""
        failure = h5.guarded(write, *args)
        if failure is not None:
            self._failed(failure, doing)

    def _failed(self, reason: str, doing: str):
        """A write that failed (ENOSPC, EIO): one line; the file is not flushed again (HDF5 may have
        half-written its metadata), and ``--resume`` checks it before continuing."""
        self._broken = True
        raise WriteError(f"cannot write {str(self.partial)!r} ({doing}): {reason}; "
                         f"{self.completed} realisations were stored before it; free space and try --resume "
                         "(it refuses a damaged file in one line) or start again with --force") from None

    def accept(self, chunk) -> None:
        rows = chunk.realisations
        if chunk.step0 == 0 and rows.start >= self._checked_to:  # a new block begins
            self._checked_to = rows.stop
            self._check_space(rows)
        if not self.wants_histories or chunk.outputs is None:
            return
        f = self._f
        rs = slice(rows.start, rows.stop)
        n_k = chunk.outputs.shape[2]
        if chunk.step0 + n_k > f["time"].shape[0]:
            raise ValueError(f"chunk steps {chunk.step0}:{chunk.step0 + n_k} beyond the planned "
                             f"{f['time'].shape[0]}")
        self._guarded("histories", self._write_histories, f, chunk, rs)

    def _write_histories(self, f, chunk, rs: slice) -> None:
        sums = _write_chunk(f, chunk, rs, self.names, self.wants_states, self.layout)
        self._add_sums(rs, sums, chunk.step0 == 0)

    def _add_sums(self, rs: slice, sums: dict, first: bool) -> None:
        """Add rows' sums of squares per history (dataset path -> (rows,)) to the block's; ``first``:
        the rows' first steps (their sums start again: a block re-run after a failure counts once)."""
        for path, v in sums.items():
            acc = self._sums.setdefault(path, np.zeros(int(self.plan.realisations)))
            if first:
                acc[rs] = 0.0
            acc[rs] += v

    def end_block(self, block) -> None:
        """Store a finished block: its mean squares, the accumulators' checkpoints, the count."""
        with interrupts.critical():
            self._guarded("end of a block", self._end_block, block)

    def _end_block(self, block) -> None:
        f = self._f
        rows = slice(block.realisations.start, block.realisations.stop)
        f["statistics/mean_square"][rows] = np.asarray(block.mean_square, dtype=float)
        if self.wants_histories:
            d = f["statistics/" + HISTORY_MEAN_SQUARE]
            paths = stored_history_paths(f)
            n_t = int(f["time"].shape[0])
            d[rows] = np.stack([self._sums.get(p, np.full(int(self.plan.realisations), np.nan))[rows] / n_t
                                for p in paths], axis=1)
        if block.stop_time is not None:
            st = f["statistics"]
            if "stop_time" not in st:
                d = h5.new_dataset(st, "stop_time", "s", "time at which a growing realisation left the bound "
                                   "(NaN: it never did)", shape=(int(f.attrs["realisations"]),), fill=np.nan)
                h5.attach(d, st["realisation"])
            st["stop_time"][rows] = block.stop_time
        if block.maxima is not None:  # the largest over the stored blocks: what a resumed run starts from
            st = f["statistics"]
            for attr, value in zip(MAXIMA_ATTRS, block.maxima):
                st.attrs[attr] = max(float(st.attrs.get(attr, 0.0)), float(value))
        for name, state in block.checkpoints.items():
            if name == "welch":
                write_welch(f["statistics"], state, int(f.attrs["realisations"]))
            elif name == "hunting":
                write_hunting(f["statistics"], state, int(f.attrs["realisations"]))
        self.completed = max(self.completed, int(block.realisations.stop))
        f.attrs["completed_realisations"] = self.completed
        f.flush()

    def finish(self) -> None:
        if self._f is not None:
            self._f.flush()

    def write_summary(self, result) -> None:
        """Store the ensemble statistics of a finished :class:`~simulator.engine.ensemble.EnsembleResult`."""
        with interrupts.critical():
            self._guarded("summary", self._write_summary, result)

    def _write_summary(self, result) -> None:
        st = self._f["statistics"]
        n = int(self._f.attrs["realisations"])
        ms = np.asarray(result.mean_square, dtype=float)
        if ms.shape == (n, len(self.names)):  # the final per-realisation values (e.g. merged after --resume)
            st["mean_square"][...] = ms
        units = [o.unit for o in self.plan.outputs]
        linear = getattr(self.plan, "linear", True)
        columns = [("rms", "ensemble r.m.s. of each output over band_hz", result.rms),
                   ("standard_error", "Monte-Carlo standard error of rms", result.standard_error)]
        if linear:
            columns += [("predicted", "frequency-domain r.m.s. (eq. 18 for the accelerations) over band_hz",
                         result.predicted),
                        ("expected", "exact expectation of rms for this discretised run", result.expected)]
        else:  # no prediction exists for the nonlinear contact; the linear one is a labelled reference
            nan = np.full(len(self.names), np.nan)
            columns += [("predicted", "none for a nonlinear contact (NaN): see linear_reference", nan),
                        ("expected", "none for a nonlinear contact (NaN)", nan),
                        ("linear_reference", "the linear model's frequency-domain r.m.s. over band_hz: a reference "
                                             "beside this nonlinear run, not its prediction", result.predicted)]
        for name, desc, values in columns:
            if name in st:
                del st[name]
            d = h5.new_dataset(st, name, _common(units), desc,
                               data=np.asarray(values, dtype=float).reshape(len(self.names)))
            d.attrs["column_units"] = np.array(units, dtype=h5.STRING)
            h5.attach(d, st["output"])
        st.attrs["realisations_used"] = int(np.all(np.isfinite(st["mean_square"][()]), axis=1).sum())
        st.attrs["warnings"] = "\n".join(getattr(result, "warnings", []) or [])
        for key, attr in zip(("max_wheelset_displacement", "max_creepage"), MAXIMA_ATTRS):
            value = getattr(result, key, None)
            if value is not None:
                st.attrs[attr] = float(value)
        self._f.flush()

    def close(self) -> Path:
        """Mark the file complete, close it and rename PATH.partial to PATH."""
        f = self._f
        if f is None:
            return self.path
        planned = int(f.attrs["realisations"])
        if self.completed < planned:
            self.abort()
            raise RuntimeError(f"run file closed with {self.completed} of {planned} realisations written; "
                               f"left {str(self.partial)!r} (complete = False)")
        def mark():
            f.attrs["completed_realisations"] = self.completed
            f.attrs["complete"] = True
            f.flush()

        self._guarded("closing", mark)
        self._f = None
        return h5.commit(f, self.file)

    def abort(self) -> None:
        """Flush and close, leaving PATH.partial with complete = False (Ctrl-C, SIGTERM); after a
        failed write, close without flushing again."""
        f, self._f = self._f, None
        with contextlib.redirect_stderr(io.StringIO()) if self._broken else contextlib.nullcontext():
            h5.release(f, self.file, keep=True, mark_incomplete=not self._broken, flush=not self._broken)
            f = None
            if self._broken:
                gc.collect()

    def discard(self) -> None:
        """Close and delete PATH.partial: a run refused before it wrote a realisation leaves nothing to
        resume (it left a partial that the next run took for an interrupted one: issue 28)."""
        f, self._f = self._f, None
        with contextlib.redirect_stderr(io.StringIO()):
            h5.release(f, self.file, keep=False, flush=False)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close()
        else:
            self.abort()

    def add_part(self, path) -> dict:
        """Copy a part file's histories into their rows (a distributed run's assembly).

        ``path`` is a complete file of :class:`RunPartWriter` for this plan and
        store; its rows go to realisations ``start`` .. ``stop`` - 1, in pieces of
        :data:`TIME_CHUNK` steps. Returns the part's accumulator data:
        ``{"start", "stop", "welch": {"psd": (n, n_ch, n_f), "segments"} or None}``.
        """
        f = self._f
        with h5.open_file(Path(path), "r") as p:
            if h5.plain(p.attrs.get("format")) != PART_FORMAT or not bool(p.attrs.get("complete", False)):
                raise InputError(f"{str(path)!r} is not a complete {PART_FORMAT} file")
            r0, r1 = int(p.attrs["start"]), int(p.attrs["stop"])
            n_t = int(f["time"].shape[0])
            for name, (dpath, _) in channel_paths(self.store, self.plan.outputs, **self.layout).items():
                src, dst = p[dpath], f[dpath]
                if src.shape != (r1 - r0, n_t):
                    raise InputError(f"{str(path)!r}: {dpath} has shape {src.shape}, expected {(r1 - r0, n_t)}")
                sq = np.zeros(r1 - r0)
                for k in range(0, n_t, TIME_CHUNK):
                    piece = np.ascontiguousarray(src[:, k:k + TIME_CHUNK], dtype=dst.dtype)
                    dst[r0:r1, k:k + TIME_CHUNK] = piece
                    sq += np.einsum("rk,rk->r", piece, piece, dtype=float)
                self._add_sums(slice(r0, r1), {dpath: sq}, True)
            welch = None
            if "welch/psd" in p:
                welch = {"psd": p["welch/psd"][()], "segments": int(p.attrs.get("welch_segments", 0))}
        return {"start": r0, "stop": r1, "welch": welch}

    @staticmethod
    def planned_size_bytes(n_realisations: int, n_steps: int, store: str = "histories", float32: bool = False,
                           outputs=None) -> int:
        """Approximate uncompressed size of a run file [bytes] (for the message before a large run)."""
        n_ch = len(channel_paths(store, outputs))
        item = 4 if float32 else 8
        return int(n_realisations) * int(n_steps) * item * n_ch + 8 * int(n_steps) + 64 * 1024


class RunPartWriter:
    """The histories of realisations ``start`` .. ``stop`` - 1 of a run, for one distributed task (a sink).

    A temporary file, assembled by the client into the run file with
    :meth:`RunWriter.add_part` and then deleted (docs/distributed.md). Layout:
    root attributes ``format`` = :data:`PART_FORMAT`, ``start``, ``stop``,
    ``store``, ``complete``, ``welch_segments``; the history datasets of
    :func:`channel_paths` (``output/<name>`` ...), [stop - start, n_t], row
    i = realisation start + i, uncompressed; optionally ``welch/psd``
    [n, n_ch, n_f] (each realisation's one-sided Welch PSD). Written to a
    uniquely named ``PATH.<token>.partial`` and renamed to PATH by
    :meth:`close` (a task re-run after a lost worker replaces the file whole).
    """

    wants_states = False

    def __init__(self, path, plan, start: int, stop: int, *, store: str = "histories", float32: bool = False):
        if store not in ("histories", "all"):
            raise InputError(f"a part file holds histories; store {store!r} is not histories or all")
        self.path = Path(path)
        self.partial = self.path.with_name(f"{self.path.name}.{uuid.uuid4().hex[:8]}.partial")
        self.r0, self.r1, self.store = int(start), int(stop), store
        self.names = list(plan.output_names)
        self.layout = plan_layout(plan)
        self.wants_histories = True
        self.wants_states = store == "all"
        n, n_t = self.r1 - self.r0, int(plan.n_record)
        self._f = f = h5.open_file(self.partial, "w")
        f.attrs["format"] = PART_FORMAT
        f.attrs["start"], f.attrs["stop"], f.attrs["store"] = self.r0, self.r1, store
        f.attrs["complete"] = False
        chunks = (max(1, min(n, CHUNK_ROWS)), max(1, min(n_t, TIME_CHUNK)))
        for _, (dpath, unit) in channel_paths(store, plan.outputs, **self.layout).items():
            d = f.create_dataset(dpath, shape=(n, n_t), dtype="f4" if float32 else "f8", chunks=chunks,
                                 fillvalue=np.nan)
            h5.set_units(d, unit)

    def start(self, plan) -> None:
        pass

    def accept(self, chunk) -> None:
        if chunk.outputs is None:
            return
        rs = slice(chunk.realisations.start - self.r0, chunk.realisations.stop - self.r0)
        _write_chunk(self._f, chunk, rs, self.names, self.wants_states, self.layout)

    def end_block(self, block) -> None:
        self._f.flush()

    def finish(self) -> None:
        pass

    def write_welch(self, psd, segments: int) -> None:
        """Each realisation's Welch PSD (n, n_ch, n_f)."""
        f = self._f
        f.create_dataset("welch/psd", data=np.asarray(psd, dtype=float))
        f.attrs["welch_segments"] = int(segments)

    def close(self) -> Path:
        f, self._f = self._f, None
        f.attrs["complete"] = True
        f.close()
        os.replace(self.partial, self.path)
        return self.path

    def abort(self) -> None:
        f, self._f = self._f, None
        if f is not None:
            f.close()
            with contextlib.suppress(OSError):
                self.partial.unlink()


# --------------------------------------------------------------------------- reading


class Run:
    """A run file opened for reading (lazily: datasets are read on demand).

    Use :func:`open_run`. A context manager; :meth:`close` releases the file.

    Attributes
    ----------
    path : Path
    version : int
        The file's format version (1 or 2).
    metadata : dict
        Root attributes as plain Python values.
    outputs : tuple of str
        The run's output names (version 1: the three frame accelerations).
    parameters : dict
        Model parameter name -> value (SI; units in ``parameter_units``).
    channels : dict
        Channel name (every output, ``eta_front``, ``eta_rear``, and the state names
        with store "all") -> (dataset path, units), for the histories stored.
    """

    def __init__(self, path: Path, f: h5py.File):
        self.path = path
        self.file = f
        self.metadata = {k: h5.plain(v) for k, v in f.attrs.items()}
        self.version = int(self.metadata.get("format_version", 1))
        self.parameters, self.parameter_units = h5.read_parameters(f)
        self.outputs = tuple(self.metadata.get("outputs") or V1_ACCELERATIONS.values())
        store = self.metadata.get("store", "histories")
        self.layout = metadata_layout(self.metadata)
        declared = channel_paths(store, list(self.outputs), self.version, **self.layout)
        self.channels = {n: (p, h5.units_of(f[p], u)) for n, (p, u) in declared.items() if p in f}
        self._check_layout({p for p, _ in declared.values()})

    def _check_layout(self, declared: set) -> None:
        """The histories present against those the attributes (format_version, store, outputs) name: an
        attribute that decides what validate checks is itself checked against the data (issue 28: an
        edited ``store = "statistics"`` or ``format_version = 1`` hid the histories from the check)."""
        present = set()
        for group in HISTORY_GROUPS:
            g = self.file.get(group)
            if isinstance(g, h5py.Group):
                present |= {f"{group}/{k}" for k, v in g.items()
                            if isinstance(v, h5py.Dataset) and k not in ("time", "realisation")}  # (its scales)
        extra = sorted(present - declared)
        if extra:
            raise InputError(f"{str(self.path)!r} contradicts itself: it holds histories ({', '.join(extra[:3])}"
                             f"{', ...' if len(extra) > 3 else ''}) that its attributes (format_version "
                             f"{self.version}, store {self.metadata.get('store', 'histories')!r}) do not name "
                             "(edited or corrupted?)")
        if self.version >= 4 and present and "export_of" not in self.metadata and "statistics" in self.file:
            # (without a statistics group nothing stored is trusted: validate works from the histories)
            d = self.file.get("statistics/" + HISTORY_MEAN_SQUARE)
            names = set(stored_history_paths(self.file) or ())
            if names != present:  # (version 4: every stored sample is in one check, docs/file-format.md)
                raise InputError(f"{str(self.path)!r} contradicts itself: format_version {self.version} with "
                                 f"histories, but statistics/{HISTORY_MEAN_SQUARE} "
                                 f"{'is missing' if d is None else 'does not name the same histories'} "
                                 "(edited or corrupted?)")
        missing = sorted(declared - present)
        if missing and "export_of" not in self.metadata:  # (an export holds the channels it selected)
            raise InputError(f"{str(self.path)!r} contradicts itself: its attributes (format_version {self.version}, "
                             f"store {self.metadata.get('store', 'histories')!r}) name histories it does not hold "
                             f"({', '.join(missing[:3])}{', ...' if len(missing) > 3 else ''}) (edited or corrupted?)")

    # -------------------------------------------------------------- access

    @property
    def complete(self) -> bool:
        return bool(self.metadata.get("complete", False))

    @property
    def completed_realisations(self) -> int:
        return int(self.metadata.get("completed_realisations", 0))

    @property
    def dt(self) -> float:
        return float(self.metadata["dt_s"])

    @property
    def scenario_text(self) -> str:
        return str(self.metadata.get("scenario", ""))

    @property
    def psd_table(self):
        """The stored table of a tabulated spectrum (:class:`~simulator.io.psd_table.PSDTable`), or None."""
        return read_psd_table_group(self.file, str(self.path))

    @property
    def time(self) -> np.ndarray:
        """Times of the recorded steps [s] (n_t,)."""
        return self._get("time")[()]

    @property
    def realisations(self) -> np.ndarray:
        """Realisation indices (n_r,)."""
        return self._get("realisation")[()]

    @property
    def n_time(self) -> int:
        return int(self.file["time"].shape[0])

    @property
    def n_realisations(self) -> int:
        return int(self.file["realisation"].shape[0])

    def _get(self, path: str):
        try:
            return self.file[path]
        except KeyError:
            raise InputError(f"{str(self.path)!r} has no dataset {path!r}") from None

    def resolve_channel(self, name: str) -> str:
        """A channel name, with the short names of version 1 (``rear``) accepted for the accelerations."""
        if name in self.channels:
            return name
        if name in V1_ACCELERATIONS and V1_ACCELERATIONS[name] in self.channels:
            return V1_ACCELERATIONS[name]
        return name

    def channel(self, name: str) -> h5py.Dataset:
        """The h5py dataset [n_r, n_t] of a channel (``frame_acceleration_rear``, ``rear``, ``eta_front``, a path)."""
        key = self.resolve_channel(name)
        if key in self.channels:
            return self._get(self.channels[key][0])
        if "/" in name and name in self.file and isinstance(self.file[name], h5py.Dataset):
            return self.file[name]
        known = ", ".join(self.channels) or "none (the run stored statistics only)"
        raise InputError(f"unknown channel {name!r} in {str(self.path)!r}; stored: {known}")

    def unit(self, name: str) -> str:
        return h5.units_of(self.channel(name))

    def read(self, name: str, realisations=slice(None), time=slice(None)) -> np.ndarray:
        """A numpy array of ``channel(name)[realisations, time]`` (slices or index arrays)."""
        d = self.channel(name)
        try:
            if isinstance(realisations, (slice, int, np.integer)):
                return d[realisations, time]
            idx = np.asarray(realisations, dtype=int)
            out = np.empty((idx.size, len(range(*time.indices(d.shape[1]))) if isinstance(time, slice)
                            else np.asarray(time).size), dtype=d.dtype)
            for j, i in enumerate(idx):  # h5py fancy indexing needs increasing indices
                out[j] = d[int(i), time]
            return out
        except OSError as exc:
            raise InputError(f"{str(self.path)!r}: cannot read {name!r} (corrupted file?): {h5.one_line(exc)}") \
                from None

    @property
    def statistics(self) -> dict:
        """Every dataset of ``statistics/`` as an array (``welch/psd`` as ``welch_psd``), plus attributes."""
        out: dict = {}
        st = self.file.get("statistics")
        if st is None:
            return out

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name not in ("realisation", "channel", "output", "welch/signal",
                                                                HISTORY_SCALE):
                v = obj[()]
                if v.dtype.kind == "O":
                    v = [h5.plain(x) for x in v]
                out[name.replace("/", "_")] = v

        st.visititems(visit)
        out.update({k: h5.plain(v) for k, v in st.attrs.items()})
        if "welch" in st:
            out.update({f"welch_{k}": h5.plain(v) for k, v in st["welch"].attrs.items()})
        return out

    def welch_state(self) -> dict | None:
        """``statistics/welch`` as an accumulator checkpoint (None if absent)."""
        return read_welch(self.file.get("statistics"))

    def close(self) -> None:
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _check_self(f: h5py.File, name: str, require_statistics: bool) -> None:
    """A run file against itself: counts, step, shapes; one line for the first contradiction."""
    def bad(what: str):
        raise InputError(f"{name!r} contradicts itself: {what} (edited or corrupted?)")

    for required in ("time", "realisation") + (("statistics/mean_square",) if require_statistics else ()):
        if required not in f:
            raise InputError(f"{name!r} lacks the dataset {required!r} of a {RUN_FORMAT} file (corrupted?)")
    n_r = h5.plain(f.attrs.get("realisations"))
    if isinstance(n_r, bool) or not isinstance(n_r, int) or n_r < 1:
        bad(f"realisations = {n_r!r} is not an integer >= 1")
    if f["realisation"].shape != (n_r,):
        bad(f"realisations = {n_r} but the realisation axis has {f['realisation'].shape[0]} entries")
    done = h5.plain(f.attrs.get("completed_realisations", n_r))
    if isinstance(done, bool) or not isinstance(done, int) or not 0 <= done <= n_r:
        bad(f"completed_realisations = {done!r} is not an integer in 0..{n_r}")
    if bool(h5.plain(f.attrs.get("complete", False))) and done != n_r:
        bad(f"complete, but {done} of {n_r} realisations written")
    dt = h5.plain(f.attrs.get("dt_s"))
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (math.isfinite(dt) and dt > 0):
        bad(f"dt_s = {dt!r} is not a finite step > 0")
    n_t = f["time"].shape[0] if f["time"].ndim == 1 else -1
    if n_t < 1:
        bad(f"the time axis has shape {f['time'].shape}")
    if n_t >= 2:
        t01 = f["time"][:2]
        if not abs(float(t01[1] - t01[0]) - dt) <= 1e-6 * dt:
            bad(f"dt_s = {dt!r} but the time axis steps by {float(t01[1] - t01[0])!r}")
    speed = h5.plain(f.attrs.get("speed_m_s", 1.0))
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not (math.isfinite(speed) and speed > 0):
        bad(f"speed_m_s = {speed!r} is not a finite speed > 0")

    def visit(path, obj):
        top = path.split("/")[0]
        if isinstance(obj, h5py.Dataset) and top in ("output", "input", "state", "acceleration") \
                and path.count("/") == 1 and path.split("/")[1] not in ("time", "realisation"):
            if obj.shape != (n_r, n_t):
                bad(f"{path} has shape {obj.shape}, the axes ({n_r}, {n_t})")
            if obj.dtype.kind != "f":  # (a history of strings ended in a traceback: issue 28)
                bad(f"{path} holds {obj.dtype} values, not floating-point numbers")

    f.visititems(visit)
    if "statistics/mean_square" in f and f["statistics/mean_square"].shape[0] != n_r:
        bad(f"statistics/mean_square has {f['statistics/mean_square'].shape[0]} rows for {n_r} realisations")
    welch = f.get("statistics/welch")
    if isinstance(welch, h5py.Group):  # the recomputation divides by them (0 or text: a traceback, issue 28)
        for key, least in (("nperseg", 2), ("segments", 1), ("decimation", 1), ("count", 0)):
            if key in welch.attrs:
                v = h5.plain(welch.attrs[key])
                if isinstance(v, bool) or not isinstance(v, int) or v < least:
                    bad(f"statistics/welch {key} = {v!r} is not an integer >= {least}")


def open_run(path, *, allow_partial: bool = False, require_statistics: bool = True) -> Run:
    """Open a run file for reading.

    Raises
    ------
    InputError
        (one line) the file is missing, not HDF5 or truncated/corrupted, not a
        "bogie-hunting-run" file, of a newer format version than this reader, or
        incomplete (``complete`` False) without ``allow_partial``.
    """
    path = Path(path)
    name = str(path)
    if not path.exists():
        partial = partial_path(path)
        if partial.exists():
            raise InputError(f"run file {name!r} does not exist, but {str(partial)!r} does: an interrupted run "
                             "(continue it with bogie simulate ... --resume, or open it with allow_partial)")
        raise InputError(f"run file {name!r} does not exist")
    if path.is_dir():
        raise InputError(f"run file {name!r} is a directory")
    h5.check_regular_file(path)
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise InputError(f"{name!r} is not a readable HDF5 file (not HDF5, truncated or corrupted): "
                         f"{h5.one_line(exc)}") from None
    try:
        h5.refuse_external_links(f, name)
        h5.check_format(f, name, RUN_FORMAT, RUN_FORMAT_VERSION)
        _check_self(f, name, require_statistics)
        if not bool(h5.plain(f.attrs.get("complete", False))) and not allow_partial:
            done = int(h5.plain(f.attrs.get("completed_realisations", 0)))
            total = h5.plain(f.attrs.get("realisations", "?"))
            raise InputError(f"{name!r} is incomplete: {done} of {total} realisations written (an interrupted "
                             "run); continue it with bogie simulate ... --resume")
        return Run(path, f)
    except InputError:
        f.close()
        raise
    except (OSError, KeyError, RuntimeError) as exc:
        f.close()
        raise InputError(f"{name!r} cannot be read (corrupted?): {h5.one_line(exc)}") from None
