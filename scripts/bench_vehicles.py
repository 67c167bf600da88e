#!/usr/bin/env python
"""Benchmark of the built-in vehicles' kernels against the same algorithms in C (issue 24, item 6).

For each structure of ``simulator/engine/_vehicle_kernels.py`` (the coach with and without yaw
dampers) and each method, the generated numba kernel is timed against C written for the same
structure, interleaved in one process, 1 and 2 threads, statistics only (sums of squares of the
three default outputs) and with the outputs' histories: realisation-steps per second [M/s] and
numba / C. The C is emitted here from the same operands and the same pattern as the generator's
numba (the exact map in modal coordinates: 2x2 blocks, the K inputs, three outputs; RK4: four stages
on the structural non-zeros of A and B), with GCC vector extensions (4 doubles per vector), the
state of a vector of realisations in registers over the whole chunk, OpenMP over vectors, built
with ``gcc -O3 -march=native -ffp-contract=fast -fopenmp`` (FMA contraction only) as
``scripts/c_reference/kernels.c`` is. Both are checked to give the same sums of squares (1e-12)
before anything is timed. Also the paper's bogie's rk4 and exact kernels for scale (same run).
The validity maxima are off in both (the C has none).

Usage::

    python scripts/bench_vehicles.py [--lanes 256] [--steps 4000] [--repeat 7]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_engine import _cpu_jiffies, _time  # noqa: E402

V_KMH = 200.0
VW = 4


def _c_source(tag: str, n: int, K: int, pa, pb) -> str:
    """C of the structure ``tag``: vx_modal_<tag> and vx_rk4_<tag> (three outputs)."""
    ny = 3
    L = []
    w = L.append
    w("#include <stdint.h>\n#include <string.h>")
    w(f"typedef double vd __attribute__((vector_size({VW} * 8), aligned(8)));")
    w("static inline vd load(const double *p) { vd v; memcpy(&v, p, sizeof v); return v; }")
    w("static inline void store(double *p, vd v) { memcpy(p, &v, sizeof v); }")
    # exact modal
    w("void vx_modal(int64_t L, int64_t n_steps, const int64_t *offs, const double *eta, double *z, "
      "const double *lam, const double *gz, const double *ct, const double *dw, double *out, double *sumsq, "
      "int threads) {")
    w(f"  vd LAM[{2 * n}], GZ[{n * K}], CT[{ny * n}], DW[{ny * K}];")
    w(f"  for (int i = 0; i < {2 * n}; i++) LAM[i] = (vd){{}} + lam[i];")
    w(f"  for (int i = 0; i < {n * K}; i++) GZ[i] = (vd){{}} + gz[i];")
    w(f"  for (int i = 0; i < {ny * n}; i++) CT[i] = (vd){{}} + ct[i];")
    w(f"  for (int i = 0; i < {ny * K}; i++) DW[i] = (vd){{}} + dw[i];")
    w("  #pragma omp parallel for schedule(static) num_threads(threads)")
    w(f"  for (int64_t v = 0; v < L / {VW}; v++) {{")
    w(f"    const int64_t o = v * {VW};")
    w(f"    vd s[{n}], t[{n}], u[{K}], y[{ny}], q[{ny}];")
    w(f"    for (int i = 0; i < {n}; i++) s[i] = load(z + i * L + o);")
    w(f"    for (int j = 0; j < {ny}; j++) q[j] = load(sumsq + j * L + o);")
    w("    for (int64_t k = 0; k < n_steps; k++) {")
    w(f"      for (int j = 0; j < {K}; j++) u[j] = load(eta + (k + offs[j]) * L + o);")
    w(f"      for (int j = 0; j < {ny}; j++) {{")
    w(f"        vd a = CT[j * {n}] * s[0];")
    w(f"        for (int i = 1; i < {n}; i++) a += CT[j * {n} + i] * s[i];")
    w(f"        for (int i = 0; i < {K}; i++) a += DW[j * {K} + i] * u[i];")
    w("        y[j] = a; q[j] += a * a;")
    w(f"        if (out) store(out + (k * {ny} + j) * L + o, a);")
    w("      }")
    w(f"      for (int i = 0; i < {n}; i++) {{")
    w("        const int b = i & ~1;")
    w("        vd a = LAM[i * 2] * s[b] + LAM[i * 2 + 1] * s[b + 1];")
    w(f"        for (int j = 0; j < {K}; j++) a += GZ[i * {K} + j] * u[j];")
    w("        t[i] = a;")
    w("      }")
    w(f"      for (int i = 0; i < {n}; i++) s[i] = t[i];")
    w("    }")
    w(f"    for (int i = 0; i < {n}; i++) store(z + i * L + o, s[i]);")
    w(f"    for (int j = 0; j < {ny}; j++) store(sumsq + j * L + o, q[j]);")
    w("  }\n}")
    # rk4 on the pattern, unrolled
    rows_a = {i: [j for (r, j) in pa if r == i] for i in range(n)}
    rows_b = {i: [j for (r, j) in pb if r == i] for i in range(n)}
    w("void vx_rk4(int64_t L, int64_t n_steps, const int64_t *offs, const double *eta, double *x, const double *a, "
      "const double *b, const double *c, const double *d, double dt, double *out, double *sumsq, int threads) {")
    w(f"  vd A[{n * n}], B[{n * K}], C[{ny * n}], D[{ny * K}];")
    w(f"  for (int i = 0; i < {n * n}; i++) A[i] = (vd){{}} + a[i];")
    w(f"  for (int i = 0; i < {n * K}; i++) B[i] = (vd){{}} + b[i];")
    w(f"  for (int i = 0; i < {ny * n}; i++) C[i] = (vd){{}} + c[i];")
    w(f"  for (int i = 0; i < {ny * K}; i++) D[i] = (vd){{}} + d[i];")
    w("  const vd h = (vd){} + dt, h2 = (vd){} + 0.5 * dt, h6 = (vd){} + dt / 6.0;")
    w("  #pragma omp parallel for schedule(static) num_threads(threads)")
    w(f"  for (int64_t v = 0; v < L / {VW}; v++) {{")
    w(f"    const int64_t o = v * {VW};")
    w(f"    vd s[{n}], k1[{n}], k2[{n}], k3[{n}], k4[{n}], X[{n}], u0[{K}], uh[{K}], u1[{K}], q[{ny}];")
    w(f"    for (int i = 0; i < {n}; i++) s[i] = load(x + i * L + o);")
    w(f"    for (int j = 0; j < {ny}; j++) q[j] = load(sumsq + j * L + o);")
    w("    for (int64_t k = 0; k < n_steps; k++) {")
    w(f"      for (int j = 0; j < {K}; j++) {{ u0[j] = load(eta + (2 * k + offs[j]) * L + o); "
      f"uh[j] = load(eta + (2 * k + 1 + offs[j]) * L + o); u1[j] = load(eta + (2 * k + 2 + offs[j]) * L + o); }}")
    w(f"      for (int j = 0; j < {ny}; j++) {{")
    w(f"        vd y = C[j * {n}] * s[0];")
    w(f"        for (int i = 1; i < {n}; i++) y += C[j * {n} + i] * s[i];")
    w(f"        for (int i = 0; i < {K}; i++) y += D[j * {K} + i] * u0[i];")
    w("        q[j] += y * y;")
    w(f"        if (out) store(out + (k * {ny} + j) * L + o, y);")
    w("      }")

    def stage(dst, src, uu):
        for i in range(n):
            terms = [f"A[{i * n + j}] * {src}[{j}]" for j in rows_a[i]] + [f"B[{i * K + j}] * {uu}[{j}]"
                                                                         for j in rows_b[i]]
            w(f"      {dst}[{i}] = " + (" + ".join(terms) if terms else "(vd){}") + ";")

    stage("k1", "s", "u0")
    w(f"      for (int i = 0; i < {n}; i++) X[i] = s[i] + h2 * k1[i];")
    stage("k2", "X", "uh")
    w(f"      for (int i = 0; i < {n}; i++) X[i] = s[i] + h2 * k2[i];")
    stage("k3", "X", "uh")
    w(f"      for (int i = 0; i < {n}; i++) X[i] = s[i] + h * k3[i];")
    stage("k4", "X", "u1")
    w(f"      for (int i = 0; i < {n}; i++) s[i] = s[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);")
    w("    }")
    w(f"    for (int i = 0; i < {n}; i++) store(x + i * L + o, s[i]);")
    w(f"    for (int j = 0; j < {ny}; j++) store(sumsq + j * L + o, q[j]);")
    w("  }\n}")
    return "\n".join(L) + "\n"


def _build(tag, n, K, pa, pb):
    d = tempfile.mkdtemp(prefix="bogie-cv-")
    src, lib = os.path.join(d, f"{tag}.c"), os.path.join(d, f"{tag}.so")
    with open(src, "w") as fh:
        fh.write(_c_source(tag, n, K, pa, pb))
    subprocess.run(["gcc", "-O3", "-march=native", "-ffp-contract=fast", "-fopenmp", "-shared", "-fPIC", "-o", lib,
                    src], check=True)
    so = ctypes.CDLL(lib)
    P, I64, INT, DBL = ctypes.c_void_p, ctypes.c_int64, ctypes.c_int, ctypes.c_double
    so.vx_modal.argtypes = [I64, I64, P, P, P, P, P, P, P, P, P, INT]
    so.vx_rk4.argtypes = [I64, I64, P, P, P, P, P, P, P, DBL, P, P, INT]
    return so


def bench(L: int, n_steps: int, repeat: int) -> list[dict]:
    import numba

    from simulator.engine import _vehicle_kernels as vk
    from simulator.engine.models import build_model
    from simulator.engine.plan import plan_run
    from simulator.model.vehicles import get_vehicle
    from simulator.track.psd import get_psd

    ptr = lambda a: None if a is None else a.ctypes.data  # noqa: E731
    psd = get_psd("ore-alignment", "low", "paper")
    threads = sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)})
    rows = []
    for tag, (name, n, K) in vk.STRUCTURES.items():
        changes = {"c_yd": 0.0} if "no_yaw" in tag else {}
        pa, pb = vk.PATTERNS[tag]
        so = _build(tag, n, K, pa, pb)
        for method in ("exact", "rk4"):
            plan = plan_run(get_vehicle(name, **changes), V_KMH / 3.6, psd, method=method, duration=1.0,
                            realisations=2)
            model = build_model(plan)
            assert model.kernel == tag, (tag, model.kernel)
            o = model.operands
            s = plan.samples_per_step
            rng = np.random.default_rng(0)
            eta = 1e-3 * rng.standard_normal((s * n_steps + 1 + plan.n_a, L))
            offs = np.ascontiguousarray(o["offs"])
            x0 = 1e-4 * rng.standard_normal((n, L))
            if method == "exact":  # C works in modal coordinates throughout: z = tinv (x - g1 u_0)
                u0 = np.stack([eta[r] for r in offs])
                z0 = np.ascontiguousarray(o["tinv"] @ (x0 - o["g1"] @ u0))
                ops = [np.ascontiguousarray(o[k][:3]) if k in ("ct_pad", "dw_pad") else np.ascontiguousarray(o[k])
                       for k in ("lam", "gz", "ct_pad", "dw_pad")]

                def run_c(th, out, sq):
                    z = z0.copy()
                    so.vx_modal(L, n_steps, ptr(offs), ptr(eta), ptr(z), *map(ptr, ops), ptr(out), ptr(sq), th)
            else:
                ops = [np.ascontiguousarray(o["a"]), np.ascontiguousarray(o["b"]),
                       np.ascontiguousarray(o["c_pad"][:3]), np.ascontiguousarray(o["d_pad"][:3])]

                def run_c(th, out, sq):
                    x = x0.copy()
                    so.vx_rk4(L, n_steps, ptr(offs), ptr(eta), ptr(x), *map(ptr, ops), plan.dt, ptr(out), ptr(sq), th)

            def run_nb(th, out, sq):
                model.advance(eta, plan.n_a, x0.copy(), n_steps, out=out, sumsq=sq, threads=th)

            sq_c, sq_nb = np.zeros((3, L)), np.zeros((3, L))
            run_c(1, None, sq_c)
            run_nb(1, None, sq_nb)
            err = float(np.max(np.abs(sq_c / sq_nb - 1.0)))
            if not err < 1e-12:
                raise SystemExit(f"{tag} {method}: C and numba disagree ({err:.3g}): not the same algorithm")
            for th in threads:
                for keep in (False, True):
                    tc, tn = [], []
                    for _ in range(repeat):
                        oc = np.empty((n_steps, 3, L)) if keep else None
                        on = np.empty((n_steps, 3, L)) if keep else None
                        tc.append(_time(lambda: run_c(th, oc, np.zeros((3, L))), 1)[0])
                        tn.append(_time(lambda: run_nb(th, on, np.zeros((3, L))), 1)[0])
                    rows.append(dict(tag=tag, method=method, threads=th, outputs="history" if keep else "stats only",
                                     c=L * n_steps / min(tc), numba=L * n_steps / min(tn), agreement=err))
    return rows


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lanes", type=int, default=256, help="realisations (default 256)")
    ap.add_argument("--steps", type=int, default=4000, help="steps per call (default 4000)")
    ap.add_argument("--repeat", type=int, default=7, help="interleaved timed calls per case (default 7)")
    args = ap.parse_args(argv)
    busy0, me0 = _cpu_jiffies()
    t0 = time.perf_counter()
    rows = bench(args.lanes, args.steps, args.repeat)
    busy1, me1 = _cpu_jiffies()
    others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
    print(f"vehicle kernels against the same algorithms in C (gcc -O3 -march=native -ffp-contract=fast, {VW} doubles "
          f"per vector), {args.lanes} realisations x {args.steps} steps, best of {args.repeat} interleaved "
          f"[M realisation-steps/s]; CPU used by other processes: {others:.2f} cores")
    for r in rows:
        print(f"  {r['tag']:26} {r['method']:5} {r['threads']} thr {r['outputs']:10}  C {r['c'] / 1e6:7.2f}  numba "
              f"{r['numba'] / 1e6:7.2f}  numba / C {r['numba'] / r['c']:.2f} (target >= 0.9)  "
              f"sums agree to {r['agreement']:.1e}")


if __name__ == "__main__":
    main()
