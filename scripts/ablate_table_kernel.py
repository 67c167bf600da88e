#!/usr/bin/env python
"""Where the time of the generated table kernel goes (issue 25, item 5): variants of it, timed.

The kernel ``vx_table_rk4_<law>_y32_bogie`` of ``simulator/engine/_vehicle_kernels.py`` (the paper's
bogie on the S1002 / UIC60 contact table) is compiled again from its own source text with one part
taken out or written otherwise, and each variant is timed interleaved with the linear RK4 kernel on
the same track (``bench_engine.py``'s: random numbers of the right shape, x3, so that the flanges are
touched). Variants that take a part out compute wrong forces: they measure the part's cost, nothing
else. Prints M realisation-steps/s, the ratio to the linear kernel and to the kernel as generated,
and the CPU other processes used during the timings.

Variants:
  as-generated     the kernel as it is
  no-gathers       the table's rows not looked up at all (fixed rows): the cost of the lookups
  fixed-rows       the rows' loads and interpolation kept, their index arithmetic taken out
  one-sqrt         one creepage magnitude per wheelset instead of one per wheel
  no-saturation    the creep forces unsaturated (the ratio 2): the saturation's cost
  no-outputs       no output rows formed: their cost (shared with the linear kernel)
  float-index      tried: the index arithmetic in a vector pass of its own (a float index), the
                   loads in the scalar pass
  int-index        tried: the same with an int64 index array
  lane-major       tried: the gathered rows stored lane-major (tb[lane, column])
  raw-copy         tried: the scalar pass copies the two nodes, a vector pass interpolates
  flat-unsigned    tried: a flat table and an unsigned index (no wrap-around arithmetic)

Usage::

    python scripts/ablate_table_kernel.py [--law vermeulen-johnson|polach] [--variants a,b,...]
                                          [--lanes 256] [--steps 4000] [--repeat 7] [--threads 1]
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench_engine  # noqa: E402  (its track and timing helpers)

_SUFFIX = {"vermeulen-johnson": "vj", "polach": "polach"}

_PASS_BUFFERS = ("tb = np.empty((8, LANES)); fl_ = np.empty((2, LANES)); fr_ = np.empty((2, LANES)); "
                 "g_ = np.empty((16, LANES))")

#: The first pass of the "float-index" and "raw-copy" variants: each lane's interval (a float) and fraction.
_FLOAT_INDEX_PASS = """
    fk = float(kmax)
    for j in range(2):
        for l in range(LANES):
            t = (dd[j, l] - d0) * inv_h
            t = t if t > 0.0 else 0.0
            t = t if t < top else top
            fi = np.floor(t)
            fi = fi if fi < fk else fk
            fl[j, l] = fi; fr[j, l] = t - fi
"""
_HEAD = "\n@njit(**_JIT)\ndef _rows_v(dd, tab, d0, inv_h, top, kmax, tb, fl, fr, g):"

_ROWS = {
    "float-index": _HEAD + _FLOAT_INDEX_PASS + """    for j in range(2):
        for l in range(LANES):
            f = fr[j, l]; i = int(fl[j, l])
            tb[4 * j, l] = tab[i, 0] + f * tab[i, 4]
            tb[4 * j + 1, l] = tab[i, 1] + f * tab[i, 5]
            tb[4 * j + 2, l] = tab[i, 2] + f * tab[i, 6]
            tb[4 * j + 3, l] = tab[i, 3] + f * tab[i, 7]
""",
    "int-index": _HEAD + """
    fk = float(kmax)
    ix = np.empty((2, LANES), np.int64)
    for j in range(2):
        for l in range(LANES):
            t = (dd[j, l] - d0) * inv_h
            t = t if t > 0.0 else 0.0
            t = t if t < top else top
            fi = np.floor(t)
            fi = fi if fi < fk else fk
            ix[j, l] = int(fi); fr[j, l] = t - fi
    for j in range(2):
        for l in range(LANES):
            f = fr[j, l]; i = ix[j, l]
            tb[4 * j, l] = tab[i, 0] + f * tab[i, 4]
            tb[4 * j + 1, l] = tab[i, 1] + f * tab[i, 5]
            tb[4 * j + 2, l] = tab[i, 2] + f * tab[i, 6]
            tb[4 * j + 3, l] = tab[i, 3] + f * tab[i, 7]
""",
    "raw-copy": _HEAD + _FLOAT_INDEX_PASS + """    for j in range(2):
        for l in range(LANES):
            i = int(fl[j, l])
            for c in range(8):
                g[8 * j + c, l] = tab[i, c]
    for j in range(2):
        for l in range(LANES):
            f = fr[j, l]
            for c in range(4):
                tb[4 * j + c, l] = g[8 * j + c, l] + f * g[8 * j + 4 + c, l]
""",
    "fixed-rows": _HEAD + """
    for j in range(2):
        for l in range(LANES):
            f = dd[j, l]
            i = 240 + l
            tb[4 * j, l] = tab[i, 0] + f * tab[i, 4]
            tb[4 * j + 1, l] = tab[i, 1] + f * tab[i, 5]
            tb[4 * j + 2, l] = tab[i, 2] + f * tab[i, 6]
            tb[4 * j + 3, l] = tab[i, 3] + f * tab[i, 7]
""",
    "flat-unsigned": _HEAD + """
    tf = tab.ravel()
    tmax = kmax + 0.9999999999
    for j in range(2):
        for l in range(LANES):
            t = dd[j, l] * inv_h - d0 * inv_h
            t = t if t > 0.0 else 0.0
            t = t if t < tmax else tmax
            n = int(t)
            f = t - n
            i = np.uint64(n) * np.uint64(8)
            tb[4 * j, l] = tf[i] + f * tf[i + np.uint64(4)]
            tb[4 * j + 1, l] = tf[i + np.uint64(1)] + f * tf[i + np.uint64(5)]
            tb[4 * j + 2, l] = tf[i + np.uint64(2)] + f * tf[i + np.uint64(6)]
            tb[4 * j + 3, l] = tf[i + np.uint64(3)] + f * tf[i + np.uint64(7)]
""",
}


def _lane_major_rows(module_text: str) -> str:
    """The generated ``_table_rows`` itself, its rows stored lane-major (tb[lane, column])."""
    src = _source(module_text, "_table_rows")
    src = src.replace("def _table_rows(dd, tab, d0, inv_h, top, kmax, tb):",
                      "def _rows_v(dd, tab, d0, inv_h, top, kmax, tb, fl, fr, g):")
    return "\n" + re.sub(r"tb\[(4 \* j(?: \+ \d)?), l\]", r"tb[l, \1]", src) + "\n"


def _with_rows(name: str):
    """A variant whose stages call ``_rows_v`` (``_ROWS[name]``, or the generated rows lane-major) in
    place of ``_table_rows``."""
    def edit(block: str, module_text: str) -> str:
        block = block.replace("top, kmax, tb)", "top, kmax, tb, fl_, fr_, g_)").replace("_table_rows(", "_rows_v(")
        if name == "lane-major":
            block = re.sub(r"tb\[(\d), l\]", r"tb[l, \1]", block).replace("tb = np.empty((8, LANES))",
                                                                          "tb = np.empty((LANES, 8))")
        block = block.replace("tb = np.empty((8, LANES))", _PASS_BUFFERS).replace(
            "tb = np.empty((LANES, 8))", _PASS_BUFFERS.replace("(8, LANES)", "(LANES, 8)"))
        rows = _lane_major_rows(module_text) if name == "lane-major" else _ROWS[name]
        return rows + block
    return edit


VARIANTS = {
    "as-generated": lambda b, m: b,
    "no-gathers": lambda b, m: b.replace("_table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)", "pass").replace(
        "tb = np.empty((8, LANES))", "tb = np.ones((8, LANES)); tb[0] = 1e-4; tb[1] = 1e-3; tb[4] = 1e-4; "
                                     "tb[5] = 1e-3"),
    "fixed-rows": _with_rows("fixed-rows"),
    "one-sqrt": lambda b, m: re.sub(r"(cUr(\d)) = us\d \* math.sqrt\(.*", r"\1 = cUl\2", b),
    "no-saturation": lambda b, m: re.sub(r"(chs\d) = \(.*", r"\1 = 2.0", b),
    "no-outputs": lambda b, m: b.replace("        for i in range(ny):\n            for l in range(LANES):\n"
                                      "                y[l] = 0.0",
                                      "        for i in range(0):\n            for l in range(LANES):\n"
                                      "                y[l] = 0.0"),
    **{name: _with_rows(name) for name in ("float-index", "int-index", "lane-major", "raw-copy", "flat-unsigned")},
}


def _source(module_text: str, fn: str) -> str:
    m = re.search(r"@njit\(\*\*_P?JIT\)\ndef " + re.escape(fn) + r"\(.*?(?=\n@njit|\Z)", module_text, re.S)
    if m is None:
        raise SystemExit(f"{fn} not found in the generated kernels")
    return m.group(0)


def compile_variants(law: str, names):
    """name -> entry function of the variant (not cached: compiled in this process)."""
    from simulator.engine import _vehicle_kernels as vk

    text = open(vk.__file__).read()
    entry = f"vx_table_rk4_{_SUFFIX[law]}_y32_bogie"
    block, top = _source(text, f"_{entry}_block"), _source(text, entry)
    out = {}
    for name in names:
        ns = dict(vars(vk))
        ns["_JIT"] = {k: v for k, v in vk._JIT.items() if k != "cache"}
        ns["_PJIT"] = dict(ns["_JIT"], parallel=True)
        code = VARIANTS[name](block, text) + "\n\n" + top
        exec(compile(code, f"<{name}>", "exec"), ns)  # noqa: S102 - the package's own generated source
        out[name] = ns[entry]
    return entry, out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--law", choices=tuple(_SUFFIX), default="vermeulen-johnson")
    ap.add_argument("--variants", default=",".join(VARIANTS), help=f"comma-separated, of: {', '.join(VARIANTS)}")
    ap.add_argument("--lanes", type=int, default=256)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    names = [v for v in args.variants.split(",") if v]
    unknown = [v for v in names if v not in VARIANTS]
    if unknown:
        ap.error(f"unknown variant {unknown[0]!r} (known: {', '.join(VARIANTS)})")

    from simulator import Y32
    from simulator.engine import _vehicle_kernels as vk
    from simulator.engine import integrators as I
    from simulator.engine.nonlinear import VehicleNonlinearModel
    from simulator.io.profiles import with_profiles
    from simulator.model.contact import Contact
    from simulator.model.outputs import resolve_outputs
    from simulator.model.vehicle import VehicleModel
    from simulator.model.vehicles import y32_vehicle

    L, n_steps = args.lanes, args.steps
    _, disc, eta, n_a = bench_engine._setup("rk4", L, n_steps)
    eta *= 3.0  # as bench_engine --nonlinear: a few mm, the flanges touched now and then
    vehicle = VehicleModel(y32_vehicle(Y32))
    outs = tuple(vehicle.resolve_outputs([o.name for o in resolve_outputs(None)]))
    model = VehicleNonlinearModel(vehicle, bench_engine.V_KMH / 3.6, with_profiles(Contact(args.law, profiles=True)),
                                  disc.dt, outs, (n_a, 0))
    entry, kernels = compile_variants(args.law, names)
    original = getattr(vk, entry)
    try:
        for name in names:  # compile
            setattr(vk, entry, kernels[name])
            model.advance(eta, n_a, np.zeros((12, L)), 10)
        busy0, me0 = bench_engine._cpu_jiffies()
        t0 = time.perf_counter()
        lin, times = [], {n: [] for n in names}
        for _ in range(args.repeat):  # interleaved
            lin.append(bench_engine._time(lambda: I.advance(disc, eta, n_a, np.zeros((12, L)), n_steps,
                                                            threads=args.threads), 1)[0])
            for name in names:
                setattr(vk, entry, kernels[name])
                times[name].append(bench_engine._time(lambda: model.advance(eta, n_a, np.zeros((12, L)), n_steps,
                                                                            threads=args.threads), 1)[0])
        busy1, me1 = bench_engine._cpu_jiffies()
    finally:
        setattr(vk, entry, original)
    others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
    rate = L * n_steps
    print(f"{entry} ({args.law}), {L} realisations x {n_steps} steps, {args.threads} thread(s), best of "
          f"{args.repeat} interleaved; CPU used by other processes: {others:.2f} cores")
    print(f"linear RK4 kernel: {rate / min(lin) / 1e6:.1f} M realisation-steps/s")
    base = min(times[names[0]]) if names[0] == "as-generated" else None
    print(f"{'variant':16} {'M/s':>6} {'/ linear':>9}" + (f" {'/ as generated':>15}" if base else ""))
    for name in names:
        best = min(times[name])
        print(f"{name:16} {rate / best / 1e6:6.1f} {min(lin) / best:9.2f}" + (f" {base / best:15.2f}" if base else ""))


if __name__ == "__main__":
    main()
