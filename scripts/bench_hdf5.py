"""Benchmark of the run-file writer (simulator.io.runs.RunWriter).

1. Write throughput of full histories (3 accelerations + 2 inputs, float64)
   through RunWriter, uncompressed and gzip+shuffle, against a plain sequential
   write of the same bytes to a raw binary file, in the same run. Every case is
   fsync'ed before the clock stops (raw: os.fsync on its descriptor; HDF5: the
   writer flushes and closes, then the file is fsync'ed through a descriptor of
   its own, which on Linux flushes the file's dirty pages whichever descriptor
   wrote them). Target: RunWriter uncompressed >= 0.5 x raw.
2. Peak resident memory (resource.getrusage ru_maxrss, in a fresh subprocess per
   case) for 20 and 500 realisations x 100 s at a 1 ms step (100 000 steps),
   histories, fed synthetic chunks of the engine's shape (blocks of 128
   realisations, chunks of 4096 steps). Targets: the two differ by < 50 MB and
   both are < 500 MB.

The synthetic signals are band-limited noise (one chunk generated once and
reused: compression cannot exploit that, it works chunk by chunk), so gzip sees
data with the entropy of real records rather than white noise.

Usage:  python scripts/bench_hdf5.py [--quick] [--dir DIR] [--json]
Default run ~1-2 minutes (3 interleaved repetitions, median; 512 MB per throughput case, 2 GB for the 500-realisation
memory case); --quick: 128 MB per throughput case, memory cases of 20 and 100
realisations x 20 s.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import numpy as np

BLOCK = 128
CHUNK = 4096


def fake_plan(n_r: int, n_t: int, dt: float):
    from simulator.model.outputs import resolve_outputs
    from simulator.model.parameters import Y32
    from simulator.track.psd import get_psd

    outs = resolve_outputs(None)
    return types.SimpleNamespace(
        params=Y32, speed=200 / 3.6, dt=dt, warm_up=1.0, duration=n_t * dt, n_record=n_t, realisations=n_r,
        seed=1, method="rk4", psd=get_psd("ore-alignment", "low", "paper"),  # (the writer reads its band sigmas)
        track_method="spectral", track=types.SimpleNamespace(spectral=types.SimpleNamespace(
            wavelength_band_m=(0.5, 1000.0))), dx=0.01,
        effective_band_hz=(0.0, 20.0), band_hz=(0.0, 20.0), statistics_filter="benchmark", scenario=None,
        outputs=outs, output_names=tuple(o.name for o in outs))


def synthetic_chunk(n_r: int, n_k: int, seed: int = 0):
    """(acc (n_r,3,n_k), eta_front, eta_rear (n_r,n_k)) of band-limited noise."""
    from scipy.signal import lfilter

    rng = np.random.default_rng(seed)
    b, a = [0.02], [1.0, -0.98]  # first-order low-pass: smooth, correlated samples
    acc = lfilter(b, a, rng.standard_normal((n_r, 3, n_k)), axis=-1) * 3.0
    eta = lfilter(b, a, rng.standard_normal((2, n_r, n_k)), axis=-1) * 1e-3
    return np.ascontiguousarray(acc), np.ascontiguousarray(eta[0]), np.ascontiguousarray(eta[1])


def feed(writer, n_r: int, n_t: int, data) -> None:
    """Stream synthetic chunks of the engine's shape into a consumer."""
    from simulator.engine.ensemble import Block, Chunk

    acc, ef, er = data
    for r0 in range(0, n_r, BLOCK):
        r1 = min(n_r, r0 + BLOCK)
        m = r1 - r0
        for s0 in range(0, n_t, CHUNK):
            k = min(CHUNK, n_t - s0)
            writer.accept(Chunk(range(r0, r1), s0, acc[:m, :, :k], ef[:m, :k], er[:m, :k], None))
        writer.end_block(Block(range(r0, r1), np.ones((m, 3))))


def fsync_path(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def bench_raw(path: Path, n_r: int, n_t: int, data) -> float:
    acc, ef, er = data
    t0 = time.perf_counter()
    with open(path, "wb", buffering=0) as fh:
        for r0 in range(0, n_r, BLOCK):
            m = min(n_r, r0 + BLOCK) - r0
            for s0 in range(0, n_t, CHUNK):
                k = min(CHUNK, n_t - s0)
                for i in range(3):
                    fh.write(np.ascontiguousarray(acc[:m, i, :k]).data)
                fh.write(np.ascontiguousarray(ef[:m, :k]).data)
                fh.write(np.ascontiguousarray(er[:m, :k]).data)
        os.fsync(fh.fileno())
    return time.perf_counter() - t0


def bench_writer(path: Path, n_r: int, n_t: int, data, compression, float32=False, chunks=None) -> float:
    from simulator.io.runs import CHUNK_ROWS, TIME_CHUNK, RunWriter

    plan = fake_plan(n_r, n_t, 1e-3)
    t0 = time.perf_counter()
    w = RunWriter(path, plan, compression=compression, float32=float32, force=True,
                  chunk_rows=(chunks or (CHUNK_ROWS, 0))[0], time_chunk=(chunks or (0, TIME_CHUNK))[1])
    feed(w, n_r, n_t, data)
    w.finish()
    w.write_summary(types.SimpleNamespace(mean_square=np.ones((n_r, 3)), rms=np.ones(3),
                                          standard_error=np.zeros(3), predicted=np.ones(3),
                                          expected=np.ones(3), warnings=[]))
    w.close()
    fsync_path(path)
    return time.perf_counter() - t0


def memory_case(directory: str, n_r: int, duration: float, dt: float) -> None:
    """Run in a fresh subprocess: write n_r x duration of histories, print the peak RSS [MB]."""
    n_t = int(round(duration / dt))
    path = Path(directory) / f"mem_{n_r}.h5"
    data = synthetic_chunk(min(n_r, BLOCK), CHUNK)
    t = bench_writer(path, n_r, n_t, data, None)
    size = path.stat().st_size
    path.unlink()
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: kB
    print(json.dumps({"realisations": n_r, "steps": n_t, "peak_rss_mb": peak_mb, "seconds": t,
                      "file_mb": size / 1e6}))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller cases (~20 s)")
    ap.add_argument("--dir", default=None, help="directory for the scratch files (default: a temp dir)")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    ap.add_argument("--chunks", action="store_true", help="also compare HDF5 time-chunk lengths")
    ap.add_argument("--_memcase", nargs=3, metavar=("N", "DURATION", "DT"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args._memcase:
        memory_case(args.dir, int(args._memcase[0]), float(args._memcase[1]), float(args._memcase[2]))
        return 0
    tmp = tempfile.TemporaryDirectory(dir=args.dir)
    d = Path(tmp.name)
    n_r, n_t = BLOCK, (25_000 if args.quick else 100_000)
    data = synthetic_chunk(n_r, CHUNK)
    mb = n_r * n_t * 5 * 8 / 1e6
    out: dict = {"throughput": {}, "memory": []}
    say = (lambda *a: None) if args.json else print
    say(f"throughput: {n_r} realisations x {n_t} steps x 5 channels float64 = {mb:.0f} MB per case, fsync'ed")
    cases = [("raw binary", lambda p: bench_raw(p, n_r, n_t, data)),
             ("RunWriter uncompressed", lambda p: bench_writer(p, n_r, n_t, data, None)),
             ("RunWriter gzip+shuffle", lambda p: bench_writer(p, n_r, n_t, data, "gzip")),
             ("RunWriter float32", lambda p: bench_writer(p, n_r, n_t, data, None, float32=True))]
    if args.chunks:
        for ch in ((1, 8192), (2, 4096), (4, 4096), (8, 4096), (16, 4096)):
            cases.append((f"RunWriter chunk {ch}", lambda p, ch=ch: bench_writer(p, n_r, n_t, data, None, chunks=ch)))
    # Interleaved repetitions (median) of the fast cases: the disk and the CPU are shared and noisy.
    reps = 3
    times: dict = {name: [] for name, _ in cases}
    for rep in range(reps):
        for name, fn in cases:
            if rep and name == "RunWriter gzip+shuffle":
                continue  # slow and CPU-bound: once is enough
            p = d / "case.bin"
            times[name].append(fn(p))
            sizes = out.setdefault("_sizes", {})
            sizes[name] = p.stat().st_size
            p.unlink()
    sizes = out.pop("_sizes")
    raw = mb / float(np.median(times["raw binary"]))
    for name, _ in cases:
        t = float(np.median(times[name]))
        rate = mb / t  # MB of float64 histories delivered per second
        out["throughput"][name] = {"seconds": t, "runs": times[name], "mb_per_s": rate,
                                   "ratio_to_raw": rate / raw, "file_mb": sizes[name] / 1e6}
        say(f"  {name:28s} {t:7.2f} s  {rate:8.1f} MB/s  ratio {rate / raw:5.2f}  file {sizes[name] / 1e6:7.1f} MB"
            f"  (runs: {', '.join(f'{x:.2f}' for x in times[name])} s)")
    ratio = out["throughput"]["RunWriter uncompressed"]["ratio_to_raw"]
    say(f"  uncompressed / raw = {ratio:.2f} (target >= 0.5): {'ok' if ratio >= 0.5 else 'MISSED'}")

    mem_cases = [(20, 20.0), (100, 20.0)] if args.quick else [(20, 100.0), (500, 100.0)]
    say(f"peak resident memory (fresh subprocess each, 1 ms step, histories):")
    for n, dur in mem_cases:
        res = subprocess.run([sys.executable, __file__, "--dir", str(d), "--_memcase", str(n), str(dur), "1e-3"],
                             capture_output=True, text=True, check=True)
        m = json.loads(res.stdout.strip().splitlines()[-1])
        out["memory"].append(m)
        say(f"  {n:4d} realisations x {dur:g} s: peak RSS {m['peak_rss_mb']:6.1f} MB "
            f"({m['file_mb']:.0f} MB file in {m['seconds']:.1f} s)")
    a, b = out["memory"][0]["peak_rss_mb"], out["memory"][1]["peak_rss_mb"]
    ok = abs(b - a) < 50 and max(a, b) < 500
    out["memory_ok"] = ok
    out["throughput_ok"] = ratio >= 0.5
    say(f"  difference {b - a:+.1f} MB (target < 50 MB, both < 500 MB): {'ok' if ok else 'MISSED'}")
    if args.json:
        print(json.dumps(out, indent=2))
    tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    raise SystemExit(main())
