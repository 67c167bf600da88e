"""Comfort files (format ``bogie-hunting-comfort``): the ride comfort of ``bogie comfort --out``.

At the root, per index (``sperling_wz``, ``sperling_weighted_rms``, ``wd_weighted_rms``, ``a_yp95``,
``nmv_lateral``, ``window_rms_p95``) a group with ``predicted`` and ``simulated`` [speed, floor] and, where
the results have one, ``ci95`` [speed, floor, (low, high)], with the speeds and the floor points as
dimension scales (NaN where not computed, or no prediction: a nonlinear contact). One group per speed
(``point_<i>``) holds the realisations' values: each W_d window's r.m.s., each record's Sperling-weighted
r.m.s. and a_P95. Written in one go under :class:`simulator.io.files.PartialFile`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Mapping

import numpy as np

from simulator.io import h5
from simulator.io.files import PartialFile

COMFORT_FORMAT, COMFORT_VERSION = "bogie-hunting-comfort", 1

#: (group, key in the results, units, long name).
INDICES = (
    ("sperling_wz", "sperling_wz", "1", "Sperling ride index Wz = 4.42 a_w^0.3 of the lateral floor acceleration"),
    ("sperling_weighted_rms", "sperling_weighted_rms_m_s2", "m/s^2", "r.m.s. of the Sperling (B_y) weighted "
                                                                     "lateral floor acceleration"),
    ("wd_weighted_rms", "wd_weighted_rms_m_s2", "m/s^2", "r.m.s. of the W_d-weighted lateral floor acceleration"),
    ("a_yp95", "a_yp95_m_s2", "m/s^2", "95th percentile of the record's W_d window r.m.s. values (EN 12299 a_YP95)"),
    ("nmv_lateral", "nmv_lateral", "1", "6 a_YP95: the lateral term of the simplified comfort index N_MV"),
    ("window_rms_p95", "window_rms_p95_m_s2", "m/s^2", "95th percentile of the window r.m.s. distribution "
                                                       "(simulated: all windows pooled)"),
)


def _value(v) -> float:
    return math.nan if v is None else float(v)


def write_comfort(path, results: Mapping, raw: list, meta: Mapping[str, object], *, force: bool = False) -> Path:
    """Write a comfort study.

    Parameters
    ----------
    results : mapping
        The JSON object of ``bogie comfort`` (``points``, ``settings``, ``conventions``, ...).
    raw : list of dict
        Per point: {floor key: {"sperling_mean_square": (N,), "wd_window_mean_square": (N, m)}} (empty where
        the point was not computed).
    meta : mapping
        More root attributes (the scenario text, ...).
    """
    points = list(results["points"])
    keys = []
    for p in points:
        for k in p["floor"]:
            if k not in keys:
                keys.append(k)
    target = PartialFile(path, force=force, what="output", resumable=False)
    f = None
    try:
        f = h5.open_file(target.partial, "w")
        h5.stamp(f, COMFORT_FORMAT, COMFORT_VERSION)
        for k, v in meta.items():
            f.attrs[k] = v
        f.attrs["vehicle"] = results["vehicle"]
        f.attrs["model"] = results["model"]
        f.attrs["settings"] = json.dumps(results["settings"])
        f.attrs["conventions"] = json.dumps(results["conventions"])
        speeds = h5.scale(h5.new_dataset(f, "speed", "m/s", "forward speed of each point",
                                         data=np.array([p["speed_km_h"] / 3.6 for p in points], dtype=float)),
                          "speed")
        floor = h5.scale(h5.string_dataset(f, "floor", keys, "the carbody floor points (their locations)"), "floor")
        h5.attach(h5.new_dataset(f, "stable", "1", "the point was computed (below the linear critical speed)",
                                 data=np.array([bool(p["stable"]) for p in points])), speeds)
        for name, units, long_name in (("windows", "1", "number of W_d windows in each record"),
                                       ("window_length", "s", "length of a window (a whole number of steps)"),
                                       ("time_step", "s", "time step of the run")):
            src = {"windows": "windows", "window_length": "window_s", "time_step": "dt_s"}[name]
            h5.attach(h5.new_dataset(f, name, units, long_name,
                                     data=np.array([_value(p.get(src)) for p in points], dtype=float)), speeds)
        for group, key, units, long_name in INDICES:
            g = f.create_group(group)
            g.attrs["long_name"] = long_name
            for part, what in (("predicted", "frequency-domain prediction (NaN: none)"),
                               ("simulated", "from the ensemble")):
                data = np.array([[_value(p["floor"].get(k, {}).get(key, {}).get(part)) for k in keys]
                                 for p in points], dtype=float).reshape(len(points), len(keys))
                h5.attach(h5.new_dataset(g, part, units, f"{long_name}: {what}", data=data), speeds, floor)
            if any("ci95" in p["floor"].get(k, {}).get(key, {}) for p in points for k in keys):
                data = np.array([[[_value(x) for x in p["floor"].get(k, {}).get(key, {}).get("ci95", [None, None])]
                                  for k in keys] for p in points], dtype=float).reshape(len(points), len(keys), 2)
                d = h5.new_dataset(g, "ci95", units, f"{long_name}: 95 % interval of the ensemble value (low, high)",
                                   data=data)
                h5.attach(d, speeds, floor)
        for i, (p, r) in enumerate(zip(points, raw)):
            g = f.create_group(f"point_{i:03d}")
            g.attrs["speed_m_s"] = float(p["speed_km_h"] / 3.6)
            g.attrs["stable"] = bool(p["stable"])
            if not r:
                continue
            order = [k for k in keys if k in r]
            pf = h5.scale(h5.string_dataset(g, "floor", order, "the floor points"), "floor")
            wms = np.stack([np.asarray(r[k]["wd_window_mean_square"], dtype=float) for k in order], axis=1)
            sms = np.stack([np.asarray(r[k]["sperling_mean_square"], dtype=float) for k in order], axis=1)
            d = h5.new_dataset(g, "wd_window_rms", "m/s^2",
                               "r.m.s. of the W_d-weighted acceleration in each window [realisation, floor, window]",
                               data=np.sqrt(wms))
            d.dims[0].label = "realisation"
            d.dims[1].attach_scale(pf)
            d.dims[2].label = "window"
            d = h5.new_dataset(g, "sperling_weighted_rms", "m/s^2",
                               "r.m.s. of the Sperling-weighted acceleration over the record [realisation, floor]",
                               data=np.sqrt(sms))
            d.dims[0].label = "realisation"
            d.dims[1].attach_scale(pf)
            d = h5.new_dataset(g, "a_p95", "m/s^2", "95th percentile of the record's window r.m.s. values "
                               "[realisation, floor]", data=np.percentile(np.sqrt(wms), 95.0, axis=-1))
            d.dims[0].label = "realisation"
            d.dims[1].attach_scale(pf)
        return h5.commit(f, target)
    except BaseException:
        h5.release(f, target, keep=False)
        raise
