#!/usr/bin/env python
"""Record the numbers the product printed before the architecture change (issue 11).

Run once, at commit 11347e7 (the last commit before the package was reshaped),
from the repository root::

    python scripts/record_regression.py tests/data/regression/NAME.json

It runs the command line in process and stores, for every case:

* the JSON printed by ``bogie simulate --json``, ``predict --json``,
  ``critical-speed --json`` and ``modes --json`` (wall-clock timings removed);
* for small run files, the SHA-256 of every dataset's bytes (little-endian,
  C order) with its shape and dtype, and the root attributes that describe the
  run.

``tests/test_regression.py`` recomputes the same cases with the current code and
compares them bit for bit (floats by their exact ``repr``; datasets by hash),
mapping the dataset names of run-file format 1 onto those of format 2. The
script itself targets the format-1 layout and is kept as the record of how the
baseline was made; it is not meant to be re-run after the change, except at 11347e7 on
another platform::

    git worktree add /tmp/old 11347e7
    cp scripts/record_regression.py /tmp/old/scripts/
    cd /tmp/old && PYTHONPATH=. python scripts/record_regression.py \
        /path/to/checkout/tests/data/regression/NAME.json

The last bits of LAPACK and BLAS results (eigenvalues, matrix exponentials, solves)
depend on the CPU's kernels and the library versions, so a record is exact only on the
platform it names (``platform``: versions, machine, CPU model and vector extensions).
Each dataset also carries float64 moments (``sum``, ``sum_sq``) for the bounded
comparison on other platforms.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np

#: (label, argv) of the commands whose JSON is recorded.
JSON_CASES = [
    ("simulate_default", ["simulate", "--json", "--quiet"]),
    ("simulate_default_exact", ["simulate", "--json", "--quiet", "--method", "exact"]),
    ("simulate_smoke_filter", ["simulate", "scenarios/smoke.toml", "--set", "track.method=filter", "--json",
                               "--quiet"]),
    ("simulate_smoke_random", ["simulate", "scenarios/smoke.toml", "--set", "track.amplitudes=random",
                               "--set", "track.level=high", "--json", "--quiet"]),
    ("simulate_measured_low", ["simulate", "scenarios/measured-track-example.toml", "--json", "--quiet"]),
    ("predict_default", ["predict", "--json"]),
    ("predict_high_one_sided", ["predict", "--level", "high", "--convention", "one-sided", "--speed", "150",
                                "--json"]),
    ("critical_speed", ["critical-speed", "--json"]),
    ("critical_speed_kx20", ["critical-speed", "--set", "k_x=20e6", "--json"]),
    ("modes_200", ["modes", "--json"]),
]

#: (label, argv before --out) of the run files whose datasets are recorded.
RUN_CASES = [
    ("run_smoke_all_rk4", ["simulate", "scenarios/smoke.toml", "--store", "all", "--quiet"]),
    ("run_smoke_all_exact", ["simulate", "scenarios/smoke.toml", "--store", "all", "--method", "exact", "--quiet"]),
]

RUN_ATTRS = ("realisations", "seed", "speed_m_s", "dt_s", "warm_up_s", "duration_s", "method", "convention",
             "psd", "level", "track_method", "wavelength_band_m", "band_hz", "requested_band_hz", "store")


def _main(argv):
    from simulator.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(list(argv))
    if code != 0:
        raise SystemExit(f"{argv}: exit {code}")
    return buf.getvalue()


def _plain(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray):
        return [_plain(x) for x in v.tolist()]
    if isinstance(v, np.generic):
        return v.item()
    return v


def platform_fingerprint() -> dict:
    """What the last bits of a LAPACK/BLAS result depend on: library versions, machine, CPU."""
    import numba
    import scipy

    model, flags = "", set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and not model:
                model = value.strip()
            elif key.strip() == "flags" and not flags:
                flags = set(value.split())
    except OSError:
        pass
    return {"numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__,
            "python": platform.python_version(), "machine": platform.machine(), "cpu": model,
            "vector": sorted(flags & {"avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl"})}


def dataset_digest(a: np.ndarray) -> dict:
    a = np.ascontiguousarray(a)
    out = {"shape": list(a.shape), "dtype": str(a.dtype)}
    if a.dtype.kind in "fiub":
        data = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
        x = a.astype(np.float64).ravel()
        out.update(sum=float(x.sum()), sum_sq=float(x @ x))
    else:
        data = json.dumps([_plain(x) for x in a.ravel().tolist()]).encode()
    out["sha256"] = hashlib.sha256(data).hexdigest()
    return out


def record_run(argv, tmp: Path) -> dict:
    import h5py

    out = tmp / "run.h5"
    _main(argv + ["--out", str(out), "--force"])
    datasets = {}
    with h5py.File(out, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                datasets[name] = dataset_digest(obj[()])

        f.visititems(visit)
        attrs = {k: _plain(f.attrs[k]) for k in RUN_ATTRS}
    return {"argv": argv, "attrs": attrs, "datasets": datasets}


def main(path: str) -> None:
    record = {"commit": "11347e7", "platform": platform_fingerprint(), "json": {}, "runs": {}}
    for label, argv in JSON_CASES:
        d = json.loads(_main(argv))
        d.pop("timings_s", None)
        record["json"][label] = {"argv": argv, "output": d}
    with tempfile.TemporaryDirectory() as tmp:
        for label, argv in RUN_CASES:
            record["runs"][label] = record_run(argv, Path(tmp))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    print(f"wrote {path}: {len(record['json'])} JSON cases, {len(record['runs'])} run files")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "tests/data/regression/NAME.json")
