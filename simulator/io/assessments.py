"""Assessment files (format ``bogie-hunting-assessment``): the sliding-r.m.s. records of ``bogie assess --out``.

One group per speed (``point_<i>``) holding, per criterion, the sliding r.m.s.
of every realisation and signal with the window centres as a dimension scale;
at the root the per-speed summaries over the speeds. Layout in
``docs/file-format.md``. Written in one go under
:class:`simulator.io.files.PartialFile`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from simulator.io import h5
from simulator.io.files import PartialFile

ASSESSMENT_FORMAT, ASSESSMENT_VERSION = "bogie-hunting-assessment", 1


def write_assessment(path, points: list[dict], criteria: Mapping[str, dict], meta: Mapping[str, object], *,
                     force: bool = False) -> Path:
    """Write an assessment.

    Parameters
    ----------
    points : list of dict
        Per speed: ``speed_m_s``, ``stable``, ``f0_hz``, ``band_hz``, and per
        criterion key ``{"sliding_rms": (n_r, n_s, n_w), "window_centre_m": (n_w,),
        "outputs": [n_s names]}`` (absent where the point was not assessed; the paper's bogie
        has n_s = 2 signals, front and rear, a vehicle one per bogie side or wheelset).
    criteria : mapping criterion key -> dict
        ``unit``, ``long_name``, ``limit`` and the per-speed summaries
        ``max_sliding_rms``, ``p99_max_sliding_rms``, ``exceedance_fraction``
        (n_p,), ``exceedance_ci95`` (n_p, 2), ``predicted_rms`` (n_p, n_s) (NaN
        where not assessed or not linear).
    meta : mapping
        Root attributes (scenario text, model, window, step, ...).
    """
    target = PartialFile(path, force=force, what="output", resumable=False)
    f = None
    try:
        f = h5.open_file(target.partial, "w")
        h5.stamp(f, ASSESSMENT_FORMAT, ASSESSMENT_VERSION)
        for k, v in meta.items():
            f.attrs[k] = v
        speeds = h5.scale(h5.new_dataset(f, "speed", "m/s", "forward speed of each point",
                                         data=np.array([p["speed_m_s"] for p in points], dtype=float)), "speed")
        for name, unit, long_name, data in (
                ("stable", "1", "the linear model is stable there (else the point is not assessed)",
                 np.array([bool(p["stable"]) for p in points])),
                ("f0", "Hz", "centre frequency of the band-pass",
                 np.array([p["f0_hz"] for p in points], dtype=float)),
                ("band", "Hz", "band-pass edges (low, high)", np.array([p["band_hz"] for p in points], dtype=float))):
            h5.attach(h5.new_dataset(f, name, unit, long_name, data=data), speeds)
        for key, c in criteria.items():
            g = f.create_group(key)
            g.attrs["limit"] = float(c["limit"])
            g.attrs["limit_units"] = c["unit"]
            for name, unit, long_name in (
                    ("max_sliding_rms", c["unit"], "ensemble mean of each realisation's largest sliding r.m.s."),
                    ("p99_max_sliding_rms", c["unit"], "99th percentile of each realisation's largest sliding r.m.s."),
                    ("exceedance_fraction", "1", "fraction of the realisations whose largest sliding r.m.s. exceeds "
                                                 "the limit"),
                    ("exceedance_ci95", "1", "95 % Wilson interval of exceedance_fraction (low, high)"),
                    ("predicted_rms", c["unit"], "frequency-domain r.m.s. of the band-passed signals, "
                                                 + ("front and rear" if np.shape(c["predicted_rms"])[-1] == 2 else
                                                    "in the order of each point's signal")
                                                 + " (linear model; NaN otherwise)")):
                h5.attach(h5.new_dataset(g, name, unit, long_name, data=np.asarray(c[name], dtype=float)), speeds)
        for i, p in enumerate(points):
            g = f.create_group(f"point_{i:03d}")
            g.attrs["speed_m_s"] = float(p["speed_m_s"])
            g.attrs["stable"] = bool(p["stable"])
            for key in criteria:
                rec = p.get(key)
                if rec is None:
                    continue
                c = g.create_group(key)
                centre = h5.scale(h5.new_dataset(c, "window_centre", "m", "track position of the window's centre, "
                                                 "from the start of the assessed record",
                                                 data=np.asarray(rec["window_centre_m"], dtype=float)),
                                  "window_centre")
                h5.string_dataset(c, "signal", list(rec["outputs"]), "the two signals (front, rear wheelset)"
                                  if len(rec["outputs"]) == 2 else "the signals (every bogie's or wheelset's)")
                d = h5.new_dataset(c, "sliding_rms", criteria[key]["unit"],
                                   "sliding r.m.s. of the band-passed signal [realisation, signal, window]",
                                   data=np.asarray(rec["sliding_rms"], dtype=float))
                d.dims[0].label = "realisation"
                d.dims[1].attach_scale(h5.scale(c["signal"], "signal"))
                d.dims[2].attach_scale(centre)
        return h5.commit(f, target)
    except BaseException:
        h5.release(f, target, keep=False)
        raise
