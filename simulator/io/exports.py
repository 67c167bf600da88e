"""Exported selections of a run (``bogie export --out F.h5``): a smaller run file.

The result is a complete ``bogie-hunting-run`` file (version 2) of the same
layout whose ``realisation`` scale holds the source indices and whose ``time``
scale holds the selected times; root attributes ``export_of``,
``export_selection``, ``export_decimate``, ``export_filter`` say what it is. The
statistics of the source (ensemble r.m.s., Welch) are copied as they are
(attribute ``scope``); ``mean_square`` keeps the selected realisations' rows.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from simulator import interrupts
from simulator.errors import WriteError
from simulator.io import h5
from simulator.io.files import PartialFile
from simulator.io.runs import RUN_FORMAT, RUN_FORMAT_VERSION, TIME_CHUNK, Run, history_group, write_scales

_SCALE_ATTRS = ("DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME", "DIMENSION_LABELS")


def _copy_plain(src: h5py.Dataset, group, name: str, data=None) -> h5py.Dataset:
    """Copy a small dataset's values and attributes, without its dimension-scale bookkeeping.

    Format-1 ``unit``/``description`` become ``units``/``long_name``."""
    d = group.create_dataset(name, data=src[()] if data is None else data)
    for k, v in src.attrs.items():
        if k not in _SCALE_ATTRS:
            d.attrs[{"unit": "units", "description": "long_name"}.get(k, k)] = v
    return d


class SelectionWriter:
    """Writes a selection of a run (channels, realisations, a time window, decimated) as a run file.

    Parameters
    ----------
    path : str or Path
        The exported file (written as ``PATH.partial``, renamed by :meth:`close`).
    run : Run
        The source, open for reading.
    channels : list of str
        Channels of the source (``run.channels``) to copy.
    rows : list of int
        Positions of the selected realisations in the source.
    times : ndarray
        Times of the exported samples [s].
    dt : float
        Step of the exported samples [s].
    export_attrs : dict
        The ``export_*`` root attributes.
    force : bool
        Overwrite an existing output.
    """

    def __init__(self, path, run: Run, *, channels, rows, times, dt: float, export_attrs: dict,
                 force: bool = False):
        self.file = PartialFile(path, force=force, what="export", resumable=False)
        self.path, self.partial = self.file.path, self.file.partial
        self._f = None
        self._broken = False
        try:
            with interrupts.critical():
                self._check(h5.guarded(self._layout, run, channels, [int(r) for r in rows], times, dt,
                                       export_attrs))
        except BaseException:
            self.abort()
            raise

    def _layout(self, run: Run, channels, rows, times, dt, export_attrs) -> None:
        src = run.file
        self._f = f = h5.open_file(self.partial, "w")
        for k, v in src.attrs.items():
            f.attrs[k] = v
        h5.stamp(f, RUN_FORMAT, RUN_FORMAT_VERSION)
        n_r, n_t = len(rows), len(times)
        f.attrs.update({"complete": False, "completed_realisations": n_r, "realisations": n_r,
                        "dt_s": float(dt), "duration_s": float(n_t * dt),
                        "outputs": np.array(run.outputs, dtype=h5.STRING)})
        for k, v in export_attrs.items():
            f.attrs[k] = v
        params = f.create_group("parameters")
        for name in src["parameters"]:
            _copy_plain(src["parameters"][name], params, name)
        if "track_psd_table" in src:  # a tabulated spectrum: the export validates without the CSV too
            tg = f.create_group("track_psd_table")
            tg.attrs["convention"] = src["track_psd_table"].attrs["convention"]
            for name in ("wavenumber", "psd"):
                _copy_plain(src["track_psd_table"][name], tg, name)
        t, r = write_scales(f, np.asarray(times, dtype=float), run.realisations[rows])
        t.attrs["long_name"] = "time of each exported sample from the end of the warm-up"
        self._ds = {}
        for name in channels:
            spath, unit = run.channels[name]
            sd = src[spath]
            gname = "output" if spath.startswith(("acceleration/", "output/")) else spath.split("/")[0]
            dname = name if gname == "output" else spath.split("/")[1]
            g = history_group(f, gname, t, r)
            comp = sd.compression_opts if sd.compression == "gzip" else None
            d = h5.new_dataset(g, dname, unit, h5.long_name_of(sd), shape=(n_r, n_t), dtype=sd.dtype,
                               chunks=(1, max(1, min(n_t, TIME_CHUNK))), compression=comp, fill=np.nan)
            h5.attach(d, r, t)
            self._ds[name] = d
        # Statistics: the selected rows of mean_square; the ensemble figures as they are.
        sst = src["statistics"]
        st = f.create_group("statistics")
        st["realisation"] = r
        for k, v in sst.attrs.items():
            st.attrs[k] = v
        st.attrs["scope"] = ("mean_square: the exported realisations (whole record); every other figure: "
                             "the source run's whole ensemble and record")
        if "output" in sst:
            ch = h5.scale(_copy_plain(sst["output"], st, "output"), "output")
        else:  # format 1: the column labels were centre, front, rear
            ch = h5.scale(h5.string_dataset(st, "output", run.outputs, "output of each column"), "output")
        ms = _copy_plain(sst["mean_square"], st, "mean_square", sst["mean_square"][()][rows])
        h5.attach(ms, r, ch)
        for name in ("rms", "standard_error", "predicted", "expected", "stop_time"):
            if name in sst:
                d = _copy_plain(sst[name], st, name, sst[name][()][rows] if name == "stop_time" else None)
                h5.attach(d, r if name == "stop_time" else ch)
        if "welch" in sst:
            sw = sst["welch"]
            w = st.create_group("welch")
            for k, v in sw.attrs.items():
                w.attrs[k] = v
            fr = h5.scale(_copy_plain(sw["frequency"], w, "frequency"), "frequency")
            sig = h5.scale(_copy_plain(sw["signal"], w, "signal"), "signal")
            for name in ("psd_sum", "psd"):
                h5.attach(_copy_plain(sw[name], w, name), sig, fr)
            if "band_mean_square" in sw:
                d = _copy_plain(sw["band_mean_square"], w, "band_mean_square", sw["band_mean_square"][()][rows])
                h5.attach(d, r, sig)

    def write(self, channel: str, row: int, values: np.ndarray) -> None:
        """Row ``row`` (position in the selection) of ``channel``."""
        def put():
            self._ds[channel][row, :] = np.asarray(values, dtype=self._ds[channel].dtype)

        self._check(h5.guarded(put))

    def _check(self, failure: str | None) -> None:
        if failure is not None:
            self._broken = True
            raise WriteError(f"cannot write {str(self.partial)!r}: {failure}; nothing was kept (an export is "
                             "redone from its run file)")

    def close(self) -> Path:
        self._check(h5.guarded(self._f.flush))
        f, self._f = self._f, None
        return h5.commit(f, self.file)

    def abort(self) -> None:
        """Close and delete the partial output (an export is cheap to redo)."""
        f, self._f = self._f, None
        h5.release(f, self.file, keep=False, flush=not self._broken)
