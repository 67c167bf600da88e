#!/usr/bin/env python
"""Generate ``simulator/_kernels.py``: the unrolled numba time-integration kernels.

The kernels advance many realisations ("lanes") of the 12-state bogie model at
once.  Every matrix-vector product is written out term by term (the 12-term
sums), so that the innermost loop runs over the lanes of a block and LLVM
vectorises it; the matrix entries stay runtime arguments (hoisted into scalars
once per call).  Writing those sums by hand would be error-prone, hence this
generator.  Run it after changing the scheme or the block size::

    python scripts/generate_kernels.py            # writes simulator/_kernels.py
    python scripts/generate_kernels.py --lanes 8 --output /tmp/k8.py

The output is committed as generated code; do not edit it by hand.
"""

from __future__ import annotations

import argparse
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_OUTPUT = ROOT / "simulator" / "engine" / "_kernels.py"
DEFAULT_VEHICLES_OUTPUT = ROOT / "simulator" / "engine" / "_vehicle_kernels.py"

N = 12  # states
NQ = 6  # generalised coordinates
NU = 2  # inputs
#: Outputs per group. The output matrix (c / ct, dw / d) arrives with its rows padded
#: to a multiple of G by zero rows; the first group is computed inside the state-update
#: lane loop from the states already in registers (for the default three outputs this is
#: the whole output code), every further group in a pass of its own before it. The
#: number of outputs n_y is a runtime size: any selection runs through the same kernel.
G = 3


class _Code:
    def __init__(self):
        self.lines: list[str] = []

    def __call__(self, text: str = "", indent: int = 0) -> None:
        for line in text.split("\n"):
            self.lines.append(("    " * indent + line) if line else "")

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def _sum(terms: list[str]) -> str:
    """Left-to-right sum; with ``contract`` LLVM fuses each step into an FMA."""
    return " + ".join(terms)


def _dot(prefix: str, row: int, names: list[str]) -> list[str]:
    return [f"{prefix}{row}_{j} * {v}" for j, v in enumerate(names)]


def _hoist(w: _Code, prefix: str, arr: str, rows: int, cols: int, indent: int) -> None:
    for i in range(rows):
        w("; ".join(f"{prefix}{i}_{j} = {arr}[{i}, {j}]" for j in range(cols)), indent)


HEADER = '''\
# GENERATED FILE - DO NOT EDIT BY HAND.
# Written by scripts/generate_kernels.py (LANES = {lanes}); edit the generator and re-run it.
"""Numba kernels of the time integration (generated, see ``scripts/generate_kernels.py``).

This is the only numba module of the linear time integration;
``simulator.engine.integrators`` wraps it (validation, padding, thread count)
and imports it lazily.

Layout
------
``x`` (12, L) is the state of L realisations ("lanes"), updated in place.
``eta`` (n_x, L) is the track alignment, one column per lane, sampled on the
grid of ``s`` samples per time step (s = 2 for rk4, 1 for exact): the rear
wheelset at step k reads row ``s*k``, the front one row ``s*k + n_a``.
``out`` (n_steps, n_y, L) and ``states`` (n_steps, 12, L) receive the outputs
y = C x + D u and x at the start of every step when ``want_out`` /
``want_states`` are set (otherwise pass 0-size arrays); ``sumsq`` (n_y, L)
accumulates y**2 in time order. n_y, the number of outputs, is a runtime size:
the output matrix (``c`` or ``ct``, with ``d`` / ``dw``) arrives with its rows
padded by zero rows to a multiple of {G}; the first {G} outputs are computed in the
state-update loop from the states in registers, every further group of {G} in a
pass of its own, and only the first n_y rows are stored.

Lanes are processed in blocks of ``LANES`` consecutive lanes (``L`` must be a
multiple of ``LANES``; the wrapper pads), blocks are spread over threads with
``prange``.  A lane's arithmetic never involves another lane, so lane l gives
bit-identical results whatever L, its position in the block, the padding and
the number of threads: the innermost loops run over the lanes of a block and
vector and scalar code paths perform the same IEEE operations (the only
fast-math flag is ``contract``, which fuses a*b + c into an FMA in both).
"""

import contextlib
import math

import numba
import numpy as np
from numba import njit, prange

# --- numba options: the one place they are set --------------------------------
#: Lanes per block (compile-time constant so that the lane loops vectorise).
LANES = {lanes}
#: Output rows per group: the output matrices arrive padded to a multiple of it.
OUTPUT_GROUP = {G}
#: Options of every kernel: cached on disk, FMA contraction only (no other fast-math).
_JIT = dict(cache=True, nogil=True, fastmath={{"contract"}}, error_model="numpy", boundscheck=False)
#: The thread-parallel drivers add ``parallel=True``.
_PJIT = dict(_JIT, parallel=True)


def max_threads() -> int:
    """The most threads the kernels may use (``NUMBA_NUM_THREADS``)."""
    return int(numba.config.NUMBA_NUM_THREADS)


@contextlib.contextmanager
def threads(n):
    """Run the kernels on ``n`` threads inside the block (None: numba's current setting), restored after."""
    old = numba.get_num_threads()
    if n is not None:
        numba.set_num_threads(int(n))
    try:
        yield
    finally:
        numba.set_num_threads(old)


@njit(parallel=True, cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath={{"contract"}})
def validity_maxima(states, eta, n_a, s, alive, inv_v):
    """(max |y_i - eta_i|, max |y_i'/V - alpha_i|) over a chunk of kept states, the lanes that are ``alive``.

    states (m, 12, L) as the kernels write them; eta the chunk's track rows (the rear
    wheelset reads row s k, the front one row s k + n_a). NaN values are skipped
    (the np.nanmax of the Python version: a comparison with NaN is false). Dead
    lanes are weighted 0 (their values turn 0 or NaN). Branch-free over the lanes
    so that the lane loop vectorises; parallel over the steps.
    """
    m = states.shape[0]
    lanes = alive.size
    w = np.zeros(lanes)
    for lane in range(lanes):
        w[lane] = 1.0 if alive[lane] else 0.0
    ys = np.zeros(m)
    cs = np.zeros(m)
    for k in prange(m):
        y_max = 0.0
        c_max = 0.0
        rf = s * k + n_a
        rr = s * k
        for lane in range(lanes):
            d1 = abs(states[k, 2, lane] - eta[rf, lane]) * w[lane]
            d2 = abs(states[k, 4, lane] - eta[rr, lane]) * w[lane]
            c1 = abs(states[k, 8, lane] * inv_v - states[k, 3, lane]) * w[lane]
            c2 = abs(states[k, 10, lane] * inv_v - states[k, 5, lane]) * w[lane]
            y_max = d1 if d1 > y_max else y_max
            y_max = d2 if d2 > y_max else y_max
            c_max = c1 if c1 > c_max else c_max
            c_max = c2 if c2 > c_max else c_max
        ys[k] = y_max
        cs[k] = c_max
    return (ys.max() if m else 0.0), (cs.max() if m else 0.0)
'''


def _block_prologue(w: _Code, args: str, doc: str, carr: str = "c", wide: bool = False) -> None:
    w("@njit(**_JIT)")
    w(f"def {args}:")
    w(f'"""{doc}"""', 1)
    w("l0 = blk * LANES", 1)
    w("ny = sumsq.shape[0]  # outputs stored", 1)
    w("xs = np.empty((12, LANES))", 1)
    if wide:
        w(f"ng = {carr}.shape[0] // {G}  # groups of {G} (the rows are padded)", 1)
        w(f"ys = np.empty((ng * {G}, LANES))", 1)
        w(f"sq = np.zeros((ng * {G}, LANES))", 1)
    else:  # at most G outputs (rows padded to G)
        w(f"ys = np.empty(({G}, LANES))", 1)
        w(f"sq = np.zeros(({G}, LANES))", 1)
    w("for i in range(12):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = x[i, l0 + l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sq[i, l] = sumsq[i, l0 + l]", 3)
    _vmax_init(w)


def _outputs(w: _Code, indent: int) -> None:
    """Output histories of step k (after the lane loop, outside the hot loop)."""
    w("if want_out:", indent)
    w("for i in range(ny):", indent + 1)
    w("for l in range(LANES):", indent + 2)
    w("out[k, i, l0 + l] = ys[i, l]", indent + 3)


def _states_out(w: _Code, indent: int) -> None:
    w("if want_states:", indent)
    w("for i in range(12):", indent + 1)
    w("for l in range(LANES):", indent + 2)
    w("states[k, i, l0 + l] = xs[i, l]", indent + 3)


def _vmax_init(w: _Code) -> None:
    """The validity maxima of the block's lanes, carried across chunks in ``vmax`` (2, L)."""
    w("vm0 = np.zeros(LANES)", 1)
    w("vm1 = np.zeros(LANES)", 1)
    w("if want_vmax:", 1)
    w("for l in range(LANES):", 2)
    w("vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]", 3)


def _vmax_update(w: _Code, x: dict, indent: int, guard: bool = True) -> None:
    """max |y_i - eta_i| and max |y_i'/V - alpha_i| of step k, from the state in registers.

    ``x`` maps the state indices 2, 3, 4, 5, 8, 10 to expressions of x_k; uf0, ur0 are
    u_k. The comparison ``d > m`` is false for NaN, so NaN never replaces a maximum
    (np.nanmax), and the select keeps the lane loop vectorisable. ``guard = False``: the
    caller has tested ``want_vmax`` outside its own lane loop.
    """
    if not guard:
        indent -= 1
    else:
        w("if want_vmax:", indent)
    w(f"dv = abs({x[2]} - uf0)", indent + 1)
    w("vm0[l] = dv if dv > vm0[l] else vm0[l]", indent + 1)
    w(f"dv = abs({x[4]} - ur0)", indent + 1)
    w("vm0[l] = dv if dv > vm0[l] else vm0[l]", indent + 1)
    w(f"dv = abs(({x[8]}) * inv_v - ({x[3]}))", indent + 1)
    w("vm1[l] = dv if dv > vm1[l] else vm1[l]", indent + 1)
    w(f"dv = abs(({x[10]}) * inv_v - ({x[5]}))", indent + 1)
    w("vm1[l] = dv if dv > vm1[l] else vm1[l]", indent + 1)


def _block_epilogue(w: _Code) -> None:
    w("if want_vmax:", 1)
    w("for l in range(LANES):", 2)
    w("vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]", 3)
    w("for i in range(12):", 1)
    w("for l in range(LANES):", 2)
    w("x[i, l0 + l] = xs[i, l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sumsq[i, l0 + l] = sq[i, l]", 3)


def _first_group(w: _Code, X: list[str], U: list[str], indent: int) -> None:
    """Outputs 0..G-1 inside the state-update lane loop, from the state in registers.

    The sums run left to right in the order of the row (the 12 state entries,
    then u_front, u_rear), with FMA contraction as everywhere; the coefficients
    ``c{i}_{j}``, ``d{i}_{j}`` are hoisted once per call.
    """
    for i in range(G):
        w(f"y{i} = " + _sum(_dot("c", i, X) + _dot("d", i, U)), indent)
    for i in range(G):
        w(f"ys[{i}, l] = y{i}", indent)
        w(f"sq[{i}, l] += y{i} * y{i}", indent)


def _hoist_first_group(w: _Code, carr: str, darr: str, indent: int) -> None:
    _hoist(w, "c", carr, G, N, indent)
    _hoist(w, "d", darr, G, NU, indent)


def _other_groups(w: _Code, carr: str, darr: str, uf: str, ur: str, indent: int, wide: bool) -> None:
    """Output groups 1..ng-1 of step k (before the state update): only in the ``_wide`` kernels.

    The kernels of at most G outputs have no such code at all: even untaken, a call
    (or an inlined loop) in the step loop cost 8-12 % of the exact kernel's speed with
    statistics only (scripts/bench_engine.py --baseline-kernels against the kernels
    before outputs were data).
    """
    if not wide:
        return
    # inlined (a call per step halved the speed of 15 outputs)
    w("for g in range(1, ng):", indent)
    w(f"r0 = {G} * g", indent + 1)
    for i in range(G):
        w("; ".join(f"e{i}_{j} = {carr}[r0 + {i}, {j}]" for j in range(N)), indent + 1)
        w(f"f{i}_0 = {darr}[r0 + {i}, 0]; f{i}_1 = {darr}[r0 + {i}, 1]", indent + 1)
    w("for l in range(LANES):", indent + 1)
    X = [f"s{j}" for j in range(N)]
    w("; ".join(f"s{j} = xs[{j}, l]" for j in range(N)), indent + 2)
    w(f"v0 = {uf}[l]; v1 = {ur}[l]", indent + 2)
    for i in range(G):
        w(f"o{i} = " + _sum([f"e{i}_{j} * {X[j]}" for j in range(N)] + [f"f{i}_0 * v0", f"f{i}_1 * v1"]),
          indent + 2)
    for i in range(G):
        w(f"ys[r0 + {i}, l] = o{i}", indent + 2)
        w(f"sq[r0 + {i}, l] += o{i} * o{i}", indent + 2)


def _wide_driver(w: _Code, name: str, block: str, args: str) -> None:
    """The ``<name>_wide`` driver: the same call with the block function of any number of outputs."""
    w(f'''

@njit(**_PJIT)
def {name}_wide({args}):
    """:func:`{name}` for more than {G} outputs (rows padded to a multiple of {G}); compiled on first use."""
    for blk in prange(x.shape[1] // LANES):
        {block}_wide(np.int64(blk), {args})''')


def gen_exact(w: _Code, wide: bool = False) -> None:
    sfx = "_wide" if wide else ""
    if not wide:
        w('''
# ------------------------------------------------------------------------------
# exact (first-order-hold) discretisation: x+ = Phi x + G0 u_k + G1 u_{k+1},
# run on w_k = x_k - G1 u_k:  w+ = Phi w + Gw u_k,  Gw = Phi G1 + G0,
#                             y_k = C x_k + D u_k = C w_k + Dw u_k,  Dw = C G1 + D
# ------------------------------------------------------------------------------''')
    _block_prologue(
        w,
        f"_exact_block{sfx}(blk, x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, "
        "want_states, want_vmax, inv_v)",
        "One block of LANES lanes of :func:`exact_chunk" + sfx + "`.", wide=wide,
    )
    _hoist(w, "p", "phi", N, N, 1)
    _hoist(w, "a", "gw", N, NU, 1)
    _hoist(w, "b", "g1", N, NU, 1)
    _hoist_first_group(w, "c", "dw", 1)
    # x -> w at the start of the chunk
    w("ef0 = eta[n_a, l0:l0 + LANES]", 1)
    w("er0 = eta[0, l0:l0 + LANES]", 1)
    w("for l in range(LANES):", 1)
    w("uf0 = ef0[l]; ur0 = er0[l]", 2)
    for i in range(N):
        w(f"xs[{i}, l] = xs[{i}, l] - b{i}_0 * uf0 - b{i}_1 * ur0", 2)
    w("for k in range(n_steps):", 1)
    w("ef0 = eta[k + n_a, l0:l0 + LANES]", 2)
    w("er0 = eta[k, l0:l0 + LANES]", 2)
    w("if want_states:", 2)
    w("for l in range(LANES):", 3)
    w("uf0 = ef0[l]; ur0 = er0[l]", 4)
    for i in range(N):
        w(f"states[k, {i}, l0 + l] = xs[{i}, l] + b{i}_0 * uf0 + b{i}_1 * ur0", 4)
    _other_groups(w, "c", "dw", "ef0", "er0", 2, wide)
    # The maxima in a lane loop of their own: a branch inside the state update's loop halved
    # the exact kernels' speed (the loop no longer vectorised), want_vmax or not.
    w("if want_vmax:", 2)
    w("for l in range(LANES):", 3)
    w("; ".join(f"x{j} = xs[{j}, l]" for j in (2, 3, 4, 5, 8, 10)), 4)
    w("uf0 = ef0[l]; ur0 = er0[l]", 4)
    _vmax_update(w, {i: f"x{i} + b{i}_0 * uf0 + b{i}_1 * ur0" for i in (2, 3, 4, 5, 8, 10)}, 4, guard=False)
    w("for l in range(LANES):", 2)
    X = [f"x{j}" for j in range(N)]
    w("; ".join(f"x{j} = xs[{j}, l]" for j in range(N)), 3)
    w("uf0 = ef0[l]; ur0 = er0[l]", 3)
    _first_group(w, X, ["uf0", "ur0"], 3)
    for i in range(N):
        terms = _dot("p", i, X) + _dot("a", i, ["uf0", "ur0"])
        w(f"xs[{i}, l] = " + _sum(terms), 3)
    _outputs(w, 2)
    # w -> x at the end of the chunk
    w("ef0 = eta[n_steps + n_a, l0:l0 + LANES]", 1)
    w("er0 = eta[n_steps, l0:l0 + LANES]", 1)
    w("for l in range(LANES):", 1)
    w("uf0 = ef0[l]; ur0 = er0[l]", 2)
    for i in range(N):
        w(f"xs[{i}, l] = xs[{i}, l] + b{i}_0 * uf0 + b{i}_1 * ur0", 2)
    _block_epilogue(w)
    if wide:
        _wide_driver(w, "exact_chunk", "_exact_block",
                     "x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v")
        return
    w('''

@njit(**_PJIT)
def exact_chunk(x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """Advance every lane by ``n_steps`` steps of the FOH exact discretisation.

    x_{k+1} = phi x_k + g0 u_k + g1 u_{k+1},  y_k = c x_k + d u_k, with
    u_k = [eta[k + n_a], eta[k]] (front, rear), evaluated on the shifted state
    w_k = x_k - g1 u_k (so that only u_k enters a step):
    w_{k+1} = phi w_k + gw u_k and y_k = c w_k + dw u_k, gw = phi g1 + g0,
    dw = c g1 + d (the same linear map; x is converted at the chunk's ends and
    for ``states``).  ``d`` is unused (kept for a uniform signature).  Shapes:
    x (12, L), eta (>= n_steps + 1 + n_a, L), phi (12, 12), gw and g1 (12, 2),
    c (n_y, 12), dw and d (n_y, 2), out (n_steps, n_y, L) or 0-size, states
    (n_steps, 12, L) or 0-size, sumsq (n_y, L); L a multiple of LANES, all
    C-contiguous float64.
    """
    for blk in prange(x.shape[1] // LANES):
        _exact_block(np.int64(blk), x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax,
                     want_out, want_states, want_vmax, inv_v)''')


def gen_exact_modal(w: _Code, wide: bool = False) -> None:
    sfx = "_wide" if wide else ""
    if not wide:
        w('''

# ------------------------------------------------------------------------------
# exact (FOH) discretisation in real block-diagonal (modal) coordinates:
# w = x - G1 u = T z,  z+ = Lambda z + Gz u_k  (Lambda: six 2x2 blocks, Gz = T^-1 Gw),
# y_k = (C T) z_k + Dw u_k;  x = T z + G1 u at the chunk's ends and for ``states``
# ------------------------------------------------------------------------------
@njit(**_JIT)
def _modal_from_x(xs, ws, tinv, g1, ef, er):
    """xs <- tinv (xs - g1 u) on the LANES lanes of xs (12, LANES), u = [ef, er]; ws is scratch."""
    for i in range(12):
        for l in range(LANES):
            ws[i, l] = xs[i, l] - g1[i, 0] * ef[l] - g1[i, 1] * er[l]
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = tinv[i, 0] * ws[0, l]
        for j in range(1, 12):
            for l in range(LANES):
                xs[i, l] += tinv[i, j] * ws[j, l]


@njit(**_JIT)
def _modal_to_x(out, xs, t, g1, ef, er):
    """out <- t xs + g1 u on the LANES lanes of xs and out (12, LANES), u = [ef, er]."""
    for i in range(12):
        for l in range(LANES):
            out[i, l] = g1[i, 0] * ef[l] + g1[i, 1] * er[l]
        for j in range(12):
            for l in range(LANES):
                out[i, l] += t[i, j] * xs[j, l]

''')
    _block_prologue(
        w,
        f"_exact_modal_block{sfx}(blk, x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, "
        "vmax, want_out, want_states, want_vmax, inv_v)",
        "One block of LANES lanes of :func:`exact_modal_chunk" + sfx + "`.", carr="ct", wide=wide,
    )
    _hoist(w, "p", "lam", N, 2, 1)
    _hoist(w, "a", "gz", N, NU, 1)
    _hoist(w, "b", "g1", N, NU, 1)
    _hoist_first_group(w, "ct", "dw", 1)
    _hoist(w, "t", "t", N, N, 1)
    Z = [f"z{j}" for j in range(N)]

    # the first state is x itself (not T T^-1 x, which would round at ~cond(T) eps)
    w("if want_states and n_steps > 0:", 1)
    w("for i in range(12):", 2)
    w("for l in range(LANES):", 3)
    w("states[0, i, l0 + l] = xs[i, l]", 4)
    # x -> w -> z at the start of the chunk (loops, not unrolled: cold code, compiles faster)
    w("ws = np.empty((12, LANES))", 1)
    w("_modal_from_x(xs, ws, tinv, g1, eta[n_a, l0:l0 + LANES], eta[0, l0:l0 + LANES])", 1)
    w("for k in range(n_steps):", 1)
    w("ef0 = eta[k + n_a, l0:l0 + LANES]", 2)
    w("er0 = eta[k, l0:l0 + LANES]", 2)
    # unrolled into the scratch ws, then copied: writing states[k] directly from the
    # unrolled sums (or using the loop helper) ran 2-4x slower (12 resp. 7 M/s vs 25)
    w("if want_states and k > 0:", 2)
    w("for l in range(LANES):", 3)
    w("uf0 = ef0[l]; ur0 = er0[l]", 4)
    w("; ".join(f"z{j} = xs[{j}, l]" for j in range(N)), 4)
    for i in range(N):
        terms = [f"t{i}_{j} * z{j}" for j in range(N)] + [f"b{i}_0 * uf0", f"b{i}_1 * ur0"]
        w(f"ws[{i}, l] = " + _sum(terms), 4)
    w("for i in range(12):", 3)
    w("for l in range(LANES):", 4)
    w("states[k, i, l0 + l] = ws[i, l]", 5)
    _other_groups(w, "ct", "dw", "ef0", "er0", 2, wide)
    # x = t z + g1 u: the six rows the validity needs, in a lane loop of their own (see above)
    w("if want_vmax:", 2)
    w("for l in range(LANES):", 3)
    w("; ".join(f"z{j} = xs[{j}, l]" for j in range(N)), 4)
    w("uf0 = ef0[l]; ur0 = er0[l]", 4)
    _vmax_update(w, {i: _sum([f"t{i}_{j} * z{j}" for j in range(N)] + [f"b{i}_0 * uf0", f"b{i}_1 * ur0"])
                     for i in (2, 3, 4, 5, 8, 10)}, 4, guard=False)
    w("for l in range(LANES):", 2)
    w("; ".join(f"z{j} = xs[{j}, l]" for j in range(N)), 3)
    w("uf0 = ef0[l]; ur0 = er0[l]", 3)
    _first_group(w, Z, ["uf0", "ur0"], 3)
    for i in range(N):
        q = 2 * (i // 2)  # first coordinate of i's 2x2 block
        terms = [f"p{i}_0 * z{q}", f"p{i}_1 * z{q + 1}"] + _dot("a", i, ["uf0", "ur0"])
        w(f"xs[{i}, l] = " + _sum(terms), 3)
    _outputs(w, 2)
    # z -> x at the end of the chunk
    w("_modal_to_x(ws, xs, t, g1, eta[n_steps + n_a, l0:l0 + LANES], eta[n_steps, l0:l0 + LANES])", 1)
    w("for i in range(12):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = ws[i, l]", 3)
    _block_epilogue(w)
    if wide:
        _wide_driver(w, "exact_modal_chunk", "_exact_modal_block",
                     "x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v")
        return
    w('''

@njit(**_PJIT)
def exact_modal_chunk(x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax,
                      want_out, want_states, want_vmax, inv_v):
    """:func:`exact_chunk` run in real block-diagonal (modal) coordinates z.

    The shifted state w_k = x_k - g1 u_k is written w = t z with
    t^-1 phi t = Lambda block-diagonal (six 2x2 blocks on the coordinate pairs
    (0, 1), (2, 3), ..., (10, 11)): z_{k+1} = Lambda z_k + gz u_k,
    y_k = ct z_k + dw u_k with gz = t^-1 gw and ct = c t.  Row i of ``lam``
    (12, 2) holds Lambda[i, 2 (i // 2) : 2 (i // 2) + 2].  x is converted
    (x = t z + g1 u) only at the chunk's ends and for ``states`` (whose first
    entry is the x passed in, unchanged); ``tinv`` is t^-1.  Shapes: t, tinv
    (12, 12), gz, g1 (12, 2), ct (n_y, 12), dw (n_y, 2), the others as in
    :func:`exact_chunk`.
    """
    for blk in prange(x.shape[1] // LANES):
        _exact_modal_block(np.int64(blk), x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states,
                           sumsq, vmax, want_out, want_states, want_vmax, inv_v)''')


def gen_rk4(w: _Code, wide: bool = False) -> None:
    sfx = "_wide" if wide else ""
    if not wide:
        w('''

# ------------------------------------------------------------------------------
# classical RK4 of x' = A x + B u with A = [[0, I], [ka, ca]], B = [[0], [bv]]
# ------------------------------------------------------------------------------''')
    _block_prologue(
        w,
        f"_rk4_block{sfx}(blk, x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, "
        "want_states, want_vmax, inv_v)",
        "One block of LANES lanes of :func:`rk4_chunk" + sfx + "`.", wide=wide,
    )
    _hoist(w, "k", "ka", NQ, NQ, 1)
    _hoist(w, "v", "ca", NQ, NQ, 1)
    _hoist(w, "b", "bv", NQ, NU, 1)
    _hoist_first_group(w, "c", "d", 1)
    w("h = dt; h2 = 0.5 * dt; h6 = dt / 6.0", 1)
    w("for k in range(n_steps):", 1)
    w("ef0 = eta[2 * k + n_a, l0:l0 + LANES]", 2)
    w("er0 = eta[2 * k, l0:l0 + LANES]", 2)
    w("efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]", 2)
    w("erh = eta[2 * k + 1, l0:l0 + LANES]", 2)
    w("ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]", 2)
    w("er1 = eta[2 * k + 2, l0:l0 + LANES]", 2)
    _states_out(w, 2)
    _other_groups(w, "c", "d", "ef0", "er0", 2, wide)
    w("for l in range(LANES):", 2)
    ind = 3
    q = [f"q{j}" for j in range(NQ)]
    v = [f"v{j}" for j in range(NQ)]
    w("; ".join(f"q{j} = xs[{j}, l]" for j in range(NQ)), ind)
    w("; ".join(f"v{j} = xs[{j + NQ}, l]" for j in range(NQ)), ind)
    w("uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]", ind)
    _vmax_update(w, {2: "q2", 3: "q3", 4: "q4", 5: "q5", 8: "v2", 10: "v4"}, ind)
    _first_group(w, q + v, ["uf0", "ur0"], ind)

    def accel(name, Q, Vv, U):
        for i in range(NQ):
            w(f"{name}{i} = " + _sum(_dot("k", i, Q) + _dot("v", i, Vv) + _dot("b", i, U)), ind)

    # stage 1: k1 = [v, a1]
    w("# stage 1", ind)
    accel("a1_", q, v, ["uf0", "ur0"])
    w("# stage 2 at x + h/2 k1", ind)
    for i in range(NQ):
        w(f"Q2_{i} = q{i} + h2 * v{i}; V2_{i} = v{i} + h2 * a1_{i}", ind)
    accel("a2_", [f"Q2_{i}" for i in range(NQ)], [f"V2_{i}" for i in range(NQ)], ["ufh", "urh"])
    w("# stage 3 at x + h/2 k2", ind)
    for i in range(NQ):
        w(f"Q3_{i} = q{i} + h2 * V2_{i}; V3_{i} = v{i} + h2 * a2_{i}", ind)
    accel("a3_", [f"Q3_{i}" for i in range(NQ)], [f"V3_{i}" for i in range(NQ)], ["ufh", "urh"])
    w("# stage 4 at x + h k3", ind)
    for i in range(NQ):
        w(f"Q4_{i} = q{i} + h * V3_{i}; V4_{i} = v{i} + h * a3_{i}", ind)
    accel("a4_", [f"Q4_{i}" for i in range(NQ)], [f"V4_{i}" for i in range(NQ)], ["uf1", "ur1"])
    w("# x + h/6 (k1 + 2 k2 + 2 k3 + k4)", ind)
    for i in range(NQ):
        w(f"xs[{i}, l] = q{i} + h6 * (v{i} + 2.0 * V2_{i} + 2.0 * V3_{i} + V4_{i})", ind)
    for i in range(NQ):
        w(f"xs[{i + NQ}, l] = v{i} + h6 * (a1_{i} + 2.0 * a2_{i} + 2.0 * a3_{i} + a4_{i})", ind)
    _outputs(w, 2)
    _block_epilogue(w)
    if wide:
        _wide_driver(w, "rk4_chunk", "_rk4_block",
                     "x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v")
        return
    w('''

@njit(**_PJIT)
def rk4_chunk(x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """Advance every lane by ``n_steps`` classical RK4 steps of length ``dt`` [s].

    The state matrix is A = [[0, I], [ka, ca]] and the input matrix
    B = [[0], [bv]] (ka, ca (6, 6), bv (6, 2)): the identity block is exploited,
    the stages are those of the classical scheme with u read at t_k (row 2k),
    t_k + dt/2 (row 2k + 1) and t_k + dt (row 2k + 2), front rows + n_a.
    y_k = c x_k + d u(t_k) (c (n_y, 12), d (n_y, 2)).  Other shapes as in
    :func:`exact_chunk`.
    """
    for blk in prange(x.shape[1] // LANES):
        _rk4_block(np.int64(blk), x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax,
                   want_out, want_states, want_vmax, inv_v)''')




#: Entries of the nonlinear kernels' output vector z (rows of ``r``): the state x (12), the inputs
#: u (2), the accelerations q'' (6) and the two guiding forces (2), all at the start of the step.
NZ = 22
#: Structural non-zeros (row, column) of the suspension's -M^-1 K_s and -M^-1 C_s
#: (simulator.model.matrices.suspension_matrices, eqs. (3)-(8) without the contact): 18 of
#: 36. The nonlinear kernels multiply only these (the linear kernels' matrices include the
#: creep terms and stay dense); written into the generated file as SUSPENSION_NONZERO.
SUSPENSION_NONZERO = ((0, 0), (0, 2), (0, 4), (1, 1), (1, 2), (1, 3), (1, 4), (1, 5), (2, 0), (2, 1), (2, 2),
                      (3, 1), (3, 3), (4, 0), (4, 1), (4, 4), (5, 1), (5, 5))
#: Creep laws of the nonlinear kernels (simulator.model.contact.CREEP_LAWS), as function-name suffixes.
LAWS = {"linear": "linear", "vermeulen-johnson": "vj", "polach": "polach"}


#: The saturation's constants, written into both generated files (the Y32's kernels and the table kernels).
SATURATION_CONSTANTS = '''THIRD = 1.0 / 3.0
NINTH_THIRD = 1.0 / 27.0
QUARTER_PI = 0.25 * math.pi
# arctan by Cephes' range reduction (tan(3 pi/8), tan(pi/8), pi/2, pi/4), then on |x| <= tan(pi/8)
# arctan x = x (1 + w P(w) / Q(w)), w = x^2: P, Q of degree 3 (Q(0) = 1), from
# scripts/fit_atan_rational.py (least squares on the relative error of arctan; 5.1e-16 on the range)
T3P8 = 2.41421356237309504880
TP8 = 0.41421356237309504880
PIO2 = 1.57079632679489661923
PIO4 = 7.85398163397448309616e-1
ATAN_P0, ATAN_P1, ATAN_P2, ATAN_P3 = (-0.3333333333331273, -0.3876873084883148, -0.09782529993088593,
                                      -0.0009281316626099974)
ATAN_Q1, ATAN_Q2, ATAN_Q3 = (1.76306192536776, 0.9227416316518791, 0.1341646050109196)
'''


def _contact(w: _Code, law: str, tag: str, y: str, a: str, yd: str, ad: str, eta: str, indent: int) -> None:
    """Lateral force ``lat{tag}`` (2 F_y minus the flange force) and yaw moment ``yaw{tag}`` (2 e F_x) of a wheelset.

    docs/model.md, "Nonlinear wheel-rail contact": creepages xi_y = y'/V - alpha,
    xi_x = e alpha'/V + gamma_e (y - eta)/r; the creep force -f h(u) (xi_x, xi_y),
    h = g(u)/u, u = f xi / (mu Q); the flange a dead-band spring on d = y - eta
    (copysign and max keep it branch-free, so the lane loop vectorises).
    """
    w(f"cxy_{tag} = {yd} * iv - {a}", indent)
    w(f"cdd_{tag} = {y} - {eta}", indent)
    w(f"cxx_{tag} = ee * {ad} * iv + ger * cdd_{tag}", indent)
    w(f"cfl_{tag} = math.copysign(kf * max(abs(cdd_{tag}) - delta, 0.0), cdd_{tag})", indent)
    if law == "linear":
        w(f"lat{tag} = -f2 * cxy_{tag} - cfl_{tag}", indent)
        w(f"yaw{tag} = -f2e * cxx_{tag}", indent)
        return
    if law == "vermeulen-johnson":
        w(f"cu_{tag} = fmq * math.sqrt(cxx_{tag} * cxx_{tag} + cxy_{tag} * cxy_{tag})", indent)
        # g = u - u^2/3 + u^3/27 below 3, 1 beyond: h = g/u
        w(f"ch_{tag} = 1.0 - cu_{tag} * THIRD + cu_{tag} * cu_{tag} * NINTH_THIRD if cu_{tag} < 3.0 else 1.0 / cu_{tag}", indent)
    else:  # polach: eps = (pi/4) u, h = (k_A / (1 + (k_A eps)^2) + k_S atan(k_S eps)/(k_S eps)) / 2
        # h = (k_A / (1 + za^2) + k_S arctan(zs)/zs) / 2 with one division: arctan by range reduction
        # to x = n/d, |x| <= tan(pi/8) (Cephes' three ranges, its middle one narrowed from 0.66), then
        # y0 + x (1 + w P(w)/Q(w)), w = x^2, P, Q of degree 3 (ATAN_P, ATAN_Q; within 4 ulp of
        # math.atan, tests/test_nonlinear.py), evaluated homogeneously in (n^2, d^2) and put over one
        # denominator with 1 + za^2 and zs; below tan(pi/8) n = zs cancels (n1 = 1, z1 = 1), so zs = 0
        # needs no branch. Branch-free (selects), so the lane loop vectorises: math.atan (a libm call)
        # kept it scalar, 0.3 x the linear kernel's speed; four divisions instead of one, 0.42 x; Cephes'
        # degrees 4/5 by Horner's scheme 0.44-0.51 x, by Estrin's 0.48-0.64 x; this form, see
        # docs/performance.md (halving the angle twice by square roots instead of selects: no faster).
        # kza, kzs: (pi/4) f/(mu Q) k_A, k_S; hka, hks: k_A/2, k_S/2.
        z = f"czs_{tag}"
        w(f"cxi_{tag} = math.sqrt(cxx_{tag} * cxx_{tag} + cxy_{tag} * cxy_{tag})", indent)
        w(f"cza_{tag} = kza * cxi_{tag}; {z} = kzs * cxi_{tag}", indent)
        _atan_over_z(w, z, tag, indent)  # arctan(zs)/zs = can/cad
        w(f"c1z_{tag} = 1.0 + cza_{tag} * cza_{tag}", indent)
        w(f"ch_{tag} = (hka * cad_{tag} + hks * can_{tag} * c1z_{tag}) / (c1z_{tag} * cad_{tag})", indent)
    w(f"lat{tag} = -f2 * ch_{tag} * cxy_{tag} - cfl_{tag}", indent)
    w(f"yaw{tag} = -f2e * ch_{tag} * cxx_{tag}", indent)


def _atan_over_z(w: _Code, z: str, tag: str, indent: int) -> None:
    """arctan(z)/z = ``can_{tag} / cad_{tag}`` for z >= 0, branch-free: the Polach kernel's lines, and
    (tag "t") those of ``vector_atan_over_z``, the copy the tests compare with math.atan.

    Cephes' range reduction to x = n/d with |x| <= tan(pi/8); arctan x = x (1 + w P(w)/Q(w)),
    w = x^2, evaluated homogeneously in (n^2, d^2); below tan(pi/8) n = z cancels with the 1/z
    (n1 = 1, z1 = 1), so z = 0 needs no branch. Finite for z < 5e25 with the kernel's 1 + za^2
    (cqq grows as z^8): beyond, a diverged state, the force vanishes, then is NaN.
    """
    w(f"cbig_{tag} = {z} > T3P8; cmid_{tag} = {z} > TP8", indent)
    w(f"cn_{tag} = -1.0 if cbig_{tag} else (({z} - 1.0) if cmid_{tag} else {z})", indent)
    w(f"cd_{tag} = {z} if cbig_{tag} else (({z} + 1.0) if cmid_{tag} else 1.0)", indent)
    w(f"cy0_{tag} = PIO2 if cbig_{tag} else (PIO4 if cmid_{tag} else 0.0)", indent)
    w(f"cn1_{tag} = cn_{tag} if cmid_{tag} else 1.0; cz1_{tag} = {z} if cmid_{tag} else 1.0", indent)
    w(f"ct_{tag} = cn_{tag} * cn_{tag}; cs_{tag} = cd_{tag} * cd_{tag}", indent)
    w(f"ct2_{tag} = ct_{tag} * ct_{tag}; cs2_{tag} = cs_{tag} * cs_{tag}", indent)
    w(f"cpp_{tag} = (ATAN_P0 * cs_{tag} + ATAN_P1 * ct_{tag}) * cs2_{tag} "
      f"+ (ATAN_P2 * cs_{tag} + ATAN_P3 * ct_{tag}) * ct2_{tag}", indent)
    w(f"cqq_{tag} = ((cs_{tag} + ATAN_Q1 * ct_{tag}) * cs2_{tag} "
      f"+ (ATAN_Q2 * cs_{tag} + ATAN_Q3 * ct_{tag}) * ct2_{tag}) * cs_{tag}", indent)
    w(f"can_{tag} = cy0_{tag} * cd_{tag} * cqq_{tag} + cn1_{tag} * (cqq_{tag} + ct_{tag} * cpp_{tag})", indent)
    w(f"cad_{tag} = cd_{tag} * cqq_{tag} * cz1_{tag}", indent)


def gen_nonlinear_rk4(w: _Code, law: str) -> None:
    name = LAWS[law]
    if law == "linear":
        w(('''

# ------------------------------------------------------------------------------
# RK4 of the bogie with a nonlinear wheel-rail contact (simulator.model.contact):
# q'' = ka q + ca q' + M^-1 F_contact(q, q', eta), ka, ca the suspension's -M^-1 K_s, -M^-1 C_s;
# one kernel per creep law (compiled on first use), outputs y = r z with
# z = [x (12), u (2), q'' (6), guiding forces (2)] at the start of every step
# ------------------------------------------------------------------------------
SUSPENSION_NONZERO = %s
%s''') % (repr(SUSPENSION_NONZERO), SATURATION_CONSTANTS))
        w("")
        w("")
        w("@njit(**_JIT)")
        w("def vector_atan_over_z(z):")
        w('"""arctan(z) / z, z >= 0, by the lines of the Polach kernel (_atan_over_z), for its test against math.atan."""', 1)
        _atan_over_z(w, "z", "t", 1)
        w("return can_t / cad_t", 1)
    w("")
    w("@njit(**_JIT)")
    w(f"def _nl_rk4_block_{name}(blk, x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, "
      "want_out, want_states, want_vmax, inv_v):")
    w(f'"""One block of LANES lanes of :func:`nl_rk4_chunk_{name}`."""', 1)
    w("l0 = blk * LANES", 1)
    w("ny = sumsq.shape[0]", 1)
    w(f"ng = r.shape[0] // {G}", 1)
    w("xs = np.empty((12, LANES))", 1)
    w(f"zs = np.empty(({NZ}, LANES))", 1)
    w(f"ys = np.empty((ng * {G}, LANES))", 1)
    w(f"sq = np.zeros((ng * {G}, LANES))", 1)
    w("for i in range(12):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = x[i, l0 + l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sq[i, l] = sumsq[i, l0 + l]", 3)
    _vmax_init(w)
    # the suspension's structural non-zeros only (the nonlinear model checks the rest are zero)
    for i in range(NQ):
        cols = [j for j in range(NQ) if (i, j) in SUSPENSION_NONZERO]
        w("; ".join(f"k{i}_{j} = ka[{i}, {j}]; v{i}_{j} = ca[{i}, {j}]" for j in cols), 1)
    w("f2 = cp[0]; f2e = cp[1]; fmq = cp[2]; ee = cp[3]; iv = cp[4]; ger = cp[5]", 1)
    w("pka = cp[6]; pks = cp[7]; delta = cp[8]; kf = cp[9]; im0 = cp[10]; ii0 = cp[11]", 1)
    if law == "polach":
        w("kza = QUARTER_PI * fmq * pka; kzs = QUARTER_PI * fmq * pks; hka = 0.5 * pka; hks = 0.5 * pks", 1)
    w("h = dt; h2 = 0.5 * dt; h6 = dt / 6.0", 1)
    w("for k in range(n_steps):", 1)
    w("ef0 = eta[2 * k + n_a, l0:l0 + LANES]", 2)
    w("er0 = eta[2 * k, l0:l0 + LANES]", 2)
    w("efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]", 2)
    w("erh = eta[2 * k + 1, l0:l0 + LANES]", 2)
    w("ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]", 2)
    w("er1 = eta[2 * k + 2, l0:l0 + LANES]", 2)
    _states_out(w, 2)
    w("for l in range(LANES):", 2)
    ind = 3
    q = [f"q{j}" for j in range(NQ)]
    v = [f"v{j}" for j in range(NQ)]
    w("; ".join(f"q{j} = xs[{j}, l]" for j in range(NQ)), ind)
    w("; ".join(f"v{j} = xs[{j + NQ}, l]" for j in range(NQ)), ind)
    w("uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]", ind)
    _vmax_update(w, {2: "q2", 3: "q3", 4: "q4", 5: "q5", 8: "v2", 10: "v4"}, ind)

    def accel(name_, Q, Vv, uf, ur, stage):
        _contact(w, law, f"f{stage}", Q[2], Q[3], Vv[2], Vv[3], uf, ind)
        _contact(w, law, f"r{stage}", Q[4], Q[5], Vv[4], Vv[5], ur, ind)
        extra = {2: f" + im0 * latf{stage}", 3: f" + ii0 * yawf{stage}", 4: f" + im0 * latr{stage}",
                 5: f" + ii0 * yawr{stage}"}
        for i in range(NQ):
            cols = [j for j in range(NQ) if (i, j) in SUSPENSION_NONZERO]
            terms = [f"k{i}_{j} * {Q[j]}" for j in cols] + [f"v{i}_{j} * {Vv[j]}" for j in cols]
            w(f"{name_}{i} = " + _sum(terms) + extra.get(i, ""), ind)

    w("# stage 1", ind)
    accel("a1_", q, v, "uf0", "ur0", 1)
    # the output vector z at the start of the step
    zvals = q + v + ["uf0", "ur0"] + [f"a1_{i}" for i in range(NQ)] + ["latf1", "latr1"]
    for j, val in enumerate(zvals):
        w(f"zs[{j}, l] = {val}", ind)
    w("# stage 2 at x + h/2 k1", ind)
    for i in range(NQ):
        w(f"Q2_{i} = q{i} + h2 * v{i}; V2_{i} = v{i} + h2 * a1_{i}", ind)
    accel("a2_", [f"Q2_{i}" for i in range(NQ)], [f"V2_{i}" for i in range(NQ)], "ufh", "urh", 2)
    w("# stage 3 at x + h/2 k2", ind)
    for i in range(NQ):
        w(f"Q3_{i} = q{i} + h2 * V2_{i}; V3_{i} = v{i} + h2 * a2_{i}", ind)
    accel("a3_", [f"Q3_{i}" for i in range(NQ)], [f"V3_{i}" for i in range(NQ)], "ufh", "urh", 3)
    w("# stage 4 at x + h k3", ind)
    for i in range(NQ):
        w(f"Q4_{i} = q{i} + h * V3_{i}; V4_{i} = v{i} + h * a3_{i}", ind)
    accel("a4_", [f"Q4_{i}" for i in range(NQ)], [f"V4_{i}" for i in range(NQ)], "uf1", "ur1", 4)
    w("# x + h/6 (k1 + 2 k2 + 2 k3 + k4)", ind)
    for i in range(NQ):
        w(f"xs[{i}, l] = q{i} + h6 * (v{i} + 2.0 * V2_{i} + 2.0 * V3_{i} + V4_{i})", ind)
    for i in range(NQ):
        w(f"xs[{i + NQ}, l] = v{i} + h6 * (a1_{i} + 2.0 * a2_{i} + 2.0 * a3_{i} + a4_{i})", ind)
    # outputs y = r z, in groups of G
    w("for g in range(ng):", 2)
    w(f"r0 = {G} * g", 3)
    for i in range(G):
        w("; ".join(f"e{i}_{j} = r[r0 + {i}, {j}]" for j in range(NZ)), 3)
    w("for l in range(LANES):", 3)
    for i in range(G):
        w(f"o{i} = " + _sum([f"e{i}_{j} * zs[{j}, l]" for j in range(NZ)]), 4)
    for i in range(G):
        w(f"ys[r0 + {i}, l] = o{i}", 4)
        w(f"sq[r0 + {i}, l] += o{i} * o{i}", 4)
    _outputs(w, 2)
    _block_epilogue(w)
    w(f'''

@njit(**_PJIT)
def nl_rk4_chunk_{name}(x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """RK4 steps of the bogie with the {law} creep law (and the flange spring of ``cp``).

    ka, ca (6, 6): -M^-1 K_s and -M^-1 C_s of the suspension alone; cp (12,):
    2f, 2fe, f/(mu Q), e, 1/V, gamma_e/r, k_A, k_S, delta, k_f, 1/m_0, 1/I_0;
    r (n_y padded to a multiple of {G}, {NZ}): output rows over z = [x, u, q'', guiding
    forces]. The input is read as in :func:`rk4_chunk`; other shapes as there.
    """
    for blk in prange(x.shape[1] // LANES):
        _nl_rk4_block_{name}(np.int64(blk), x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax,
                             want_out, want_states, want_vmax, inv_v)''')


def generate(lanes: int = 32) -> str:
    if lanes < 1:
        raise ValueError("lanes must be >= 1")
    w = _Code()
    w(HEADER.format(lanes=lanes, G=G).rstrip("\n"))
    gen_exact(w)
    gen_exact_modal(w)
    gen_rk4(w)
    w('''

# ------------------------------------------------------------------------------
# the same kernels for more than OUTPUT_GROUP outputs (compiled only when a run asks for them)
# ------------------------------------------------------------------------------''')
    gen_exact(w, wide=True)
    gen_exact_modal(w, wide=True)
    gen_rk4(w, wide=True)
    for law in LAWS:
        gen_nonlinear_rk4(w, law)
    return w.text()


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lanes", type=int, default=32, help="lanes per block (default 32)")
    ap.add_argument("--output", type=pathlib.Path, default=DEFAULT_OUTPUT)
    ap.add_argument("--vehicles-output", type=pathlib.Path, default=DEFAULT_VEHICLES_OUTPUT,
                    help="the built-in vehicles' kernels (default simulator/engine/_vehicle_kernels.py)")
    args = ap.parse_args(argv)
    args.output.write_text(generate(args.lanes))
    print(f"wrote {args.output} (LANES = {args.lanes})")
    args.vehicles_output.write_text(generate_vehicles(args.lanes))
    print(f"wrote {args.vehicles_output} (LANES = {args.lanes})")



# ==============================================================================
# Kernels of the built-in vehicles (simulator/engine/_vehicle_kernels.py)
# ==============================================================================
#: The structures the vehicle kernels are generated for: tag -> (vehicle, parameter changes). Each gives
#: sizes (n states, K inputs) and the structural non-zeros of A and B (rk4); any vehicle of those sizes
#: whose A and B have no other non-zeros runs them (simulator.engine.models.VehicleLinearModel), any
#: other the dense kernel of simulator/engine/_generic_kernels.py.
VEHICLE_STRUCTURES = {"coach_y32": ("coach-y32", {}), "coach_y32_no_yaw_dampers": ("coach-y32", {"c_yd": 0.0})}
#: Speed [m/s] at which the structures are read (the creep terms' pattern does not depend on it).
_STRUCTURE_SPEED = 55.0

VEHICLE_HEADER = '''\
# GENERATED FILE - DO NOT EDIT BY HAND.
# Written by scripts/generate_kernels.py (LANES = {lanes}); edit the generator and re-run it.
"""Numba kernels of the built-in vehicles' linear models (generated, see ``scripts/generate_kernels.py``).

One pair per structure of :data:`STRUCTURES` (sizes and the structural non-zeros of A and B, read
from the vehicle's description by the generator): the exact first-order-hold map in real
block-diagonal (modal) coordinates, ``vx_exact_modal_<tag>``, and classical RK4 on the sparse A,
``vx_rk4_<tag>``. Every sum is written out term by term (the state in registers, the lane loop
innermost, so that it vectorises); the matrices stay runtime arguments. Layout as in
:mod:`simulator.engine._kernels`, with K inputs each read at its own row offset ``offs[j]``
(rk4: rows 2k, 2k + 1, 2k + 2 plus the offset; exact: rows k, k + 1). The validity maxima take
each wheelset's lateral, lateral-rate and yaw states (``wy``, ``wyd``, ``wpsi``).

The nonlinear contact of the profiles' tables (issue 25) has RK4 kernels of its own per structure of
:data:`TABLE_STRUCTURES` and creep law, ``vx_table_rk4_<law>_<tag>``, on the same layout.
"""

import math

import numpy as np
from numba import njit, prange

LANES = {lanes}
OUTPUT_GROUP = {G}
_JIT = dict(cache=True, nogil=True, fastmath={{"contract"}}, error_model="numpy", boundscheck=False)
_PJIT = dict(_JIT, parallel=True)


@njit(**_JIT)
def _to_modal(xs, ws, tinv, g1, u):
    """xs <- tinv (xs - g1 u) on a block's lanes (u (K, LANES)); ws is scratch."""
    n = xs.shape[0]
    for i in range(n):
        for l in range(LANES):
            ws[i, l] = xs[i, l]
        for j in range(u.shape[0]):
            for l in range(LANES):
                ws[i, l] -= g1[i, j] * u[j, l]
    for i in range(n):
        for l in range(LANES):
            xs[i, l] = 0.0
        for j in range(n):
            for l in range(LANES):
                xs[i, l] += tinv[i, j] * ws[j, l]


@njit(**_JIT)
def _from_modal(out, xs, t, g1, u):
    """out <- t xs + g1 u on a block's lanes."""
    n = xs.shape[0]
    for i in range(n):
        for l in range(LANES):
            out[i, l] = 0.0
        for j in range(u.shape[0]):
            for l in range(LANES):
                out[i, l] += g1[i, j] * u[j, l]
        for j in range(n):
            for l in range(LANES):
                out[i, l] += t[i, j] * xs[j, l]


@njit(**_JIT)
def _read_inputs(u, eta, offs, row, l0):
    for j in range(offs.size):
        for l in range(LANES):
            u[j, l] = eta[row + offs[j], l0 + l]
'''


def _vehicle_structure(tag: str):
    """(n, K, A pattern [(i, j)], B pattern [(i, k)], vehicle name) of a structure of VEHICLE_STRUCTURES."""
    import sys

    sys.path.insert(0, str(ROOT))
    from simulator.model.vehicle import VehicleModel
    from simulator.model.vehicles import get_vehicle

    name, changes = VEHICLE_STRUCTURES[tag]
    A, B = VehicleModel(get_vehicle(name, **changes)).first_order(_STRUCTURE_SPEED)
    pa = [tuple(map(int, p)) for p in zip(*A.nonzero())]
    pb = [tuple(map(int, p)) for p in zip(*B.nonzero())]
    return A.shape[0], B.shape[1], pa, pb, name


def _v_outputs(w: _Code, X: list[str], U: str, K: int, carr: str, darr: str, indent: int) -> None:
    """Every output group (rows of c / ct padded to G) at step k from the lane's state X and inputs."""
    n = len(X)
    w("for g in range(1, ng):  # the first group is in the state update's lane loop", indent)
    w(f"r0 = {G} * g", indent + 1)
    w("for l in range(LANES):", indent + 1)
    w("; ".join(f"v{j} = {X[j]}" for j in range(n)), indent + 2)
    w("; ".join(f"w{j} = {U}[{j}, l]" for j in range(K)), indent + 2)
    for i in range(G):
        terms = [f"{carr}[r0 + {i}, {j}] * v{j}" for j in range(n)] + [f"{darr}[r0 + {i}, {j}] * w{j}"
                                                                       for j in range(K)]
        w(f"o{i} = " + _sum(terms), indent + 2)
    for i in range(G):
        w(f"ys[r0 + {i}, l] = o{i}", indent + 2)
        w(f"sq[r0 + {i}, l] += o{i} * o{i}", indent + 2)


def _v_first_group(w: _Code, X: list[str], U: list[str], indent: int) -> None:
    """Outputs 0..G-1 from the lane's state and inputs in registers, hoisted coefficients c{i}_{j}, d{i}_{j}."""
    for i in range(G):
        w(f"y{i} = " + _sum([f"c{i}_{j} * {X[j]}" for j in range(len(X))] + [f"d{i}_{j} * {U[j]}"
                                                                           for j in range(len(U))]), indent)
    for i in range(G):
        w(f"ys[{i}, l] = y{i}", indent)
        w(f"sq[{i}, l] += y{i} * y{i}", indent)


def _v_prologue(w: _Code, name: str, args: str, doc: str, n: int, K: int) -> None:
    w("")
    w("")
    w("@njit(**_JIT)")
    w(f"def {name}({args}):")
    w(f'"""{doc}"""', 1)
    w("l0 = blk * LANES", 1)
    w("ny = sumsq.shape[0]", 1)
    w(f"ng = -(-ny // {G})", 1)
    w(f"xs = np.empty(({n}, LANES))", 1)
    w(f"ws = np.empty(({n}, LANES))", 1)
    w(f"u = np.empty(({K}, LANES))", 1)
    w(f"ys = np.empty((ng * {G}, LANES))", 1)
    w(f"sq = np.zeros((ng * {G}, LANES))", 1)
    w(f"for i in range({n}):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = x[i, l0 + l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sq[i, l] = sumsq[i, l0 + l]", 3)
    _vmax_init(w)


def _v_vmax(w: _Code, K: int, row: dict, indent: int) -> None:
    """max |y_j - eta_j| and |y_j' inv_v - psi_j| over the wheelsets; ``row(kind, j)`` the lane's value."""
    for j in range(K):
        w(f"dv = abs({row('y', j)} - u[{j}, l])", indent)
        w("vm0[l] = dv if dv > vm0[l] else vm0[l]", indent)
        w(f"dv = abs(({row('yd', j)}) * inv_v - ({row('psi', j)}))", indent)
        w("vm1[l] = dv if dv > vm1[l] else vm1[l]", indent)


def gen_vehicle_exact_modal(w: _Code, tag: str, n: int, K: int) -> None:
    name = f"vx_exact_modal_{tag}"
    args = ("x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, "
            "want_vmax, wy, wyd, wpsi, inv_v")
    _v_prologue(w, f"_{name}_block", "blk, " + args, f"One block of LANES lanes of :func:`{name}`.", n, K)
    Z = [f"z{j}" for j in range(n)]
    w("if want_states and n_steps > 0:", 1)
    w(f"for i in range({n}):", 2)
    w("for l in range(LANES):", 3)
    w("states[0, i, l0 + l] = xs[i, l]", 4)
    w("_read_inputs(u, eta, offs, 0, l0)", 1)
    w("_to_modal(xs, ws, tinv, g1, u)", 1)
    w("; ".join(f"ry{j} = wy[{j}]; rv{j} = wyd[{j}]; rp{j} = wpsi[{j}]" for j in range(K)), 1)
    # the coefficients as scalars once per call (broadcast once: the FMAs take them as memory operands)
    _hoist(w, "p", "lam", n, 2, 1)
    _hoist(w, "a", "gz", n, K, 1)
    _hoist(w, "c", "ct", G, n, 1)
    _hoist(w, "d", "dw", G, K, 1)
    w("for k in range(n_steps):", 1)
    w("_read_inputs(u, eta, offs, k, l0)", 2)
    w("if want_states and k > 0:", 2)
    w("_from_modal(ws, xs, t, g1, u)", 3)
    w(f"for i in range({n}):", 3)
    w("for l in range(LANES):", 4)
    w("states[k, i, l0 + l] = ws[i, l]", 5)
    w("if want_vmax:", 2)
    w("for l in range(LANES):", 3)
    w("; ".join(f"z{j} = xs[{j}, l]" for j in range(n)), 4)

    def row(kind, j):
        r = {"y": f"ry{j}", "yd": f"rv{j}", "psi": f"rp{j}"}[kind]
        return _sum([f"t[{r}, {c}] * z{c}" for c in range(n)] + [f"g1[{r}, {m}] * u[{m}, l]" for m in range(K)])

    _v_vmax(w, K, row, 4)
    _v_outputs(w, [f"xs[{j}, l]" for j in range(n)], "u", K, "ct", "dw", 2)
    w("for l in range(LANES):", 2)
    w("; ".join(f"z{j} = xs[{j}, l]" for j in range(n)), 3)
    w("; ".join(f"w{j} = u[{j}, l]" for j in range(K)), 3)
    _v_first_group(w, Z, [f"w{j}" for j in range(K)], 3)
    for i in range(n):
        b = 2 * (i // 2)
        terms = [f"p{i}_0 * z{b}", f"p{i}_1 * z{b + 1}"] + [f"a{i}_{j} * w{j}" for j in range(K)]
        w(f"xs[{i}, l] = " + _sum(terms), 3)
    _outputs(w, 2)
    w("_read_inputs(u, eta, offs, n_steps, l0)", 1)
    w("_from_modal(ws, xs, t, g1, u)", 1)
    w(f"for i in range({n}):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = ws[i, l]", 3)
    _v_epilogue(w, n)
    w(f'''

@njit(**_PJIT)
def {name}({args}):
    """Exact (first-order-hold) steps of a vehicle of {n} states and {K} inputs in modal coordinates.

    w = x - g1 u = t z, z+ = lam z + gz u_k (lam ({n}, 2): row i of the 2x2 block of i), y = ct z + dw u_k,
    u_k[j] = eta[k + offs[j]]; ct, dw padded to a multiple of {G} rows. As
    :func:`simulator.engine._kernels.exact_modal_chunk` for K inputs.
    """
    for blk in prange(x.shape[1] // LANES):
        _{name}_block(np.int64(blk), {args})''')


def _v_epilogue(w: _Code, n: int) -> None:
    w("if want_vmax:", 1)
    w("for l in range(LANES):", 2)
    w("vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]", 3)
    w(f"for i in range({n}):", 1)
    w("for l in range(LANES):", 2)
    w("x[i, l0 + l] = xs[i, l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sumsq[i, l0 + l] = sq[i, l]", 3)


def gen_vehicle_rk4(w: _Code, tag: str, n: int, K: int, pa, pb) -> None:
    name = f"vx_rk4_{tag}"
    args = ("x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, "
            "wy, wyd, wpsi, inv_v")
    _v_prologue(w, f"_{name}_block", "blk, " + args, f"One block of LANES lanes of :func:`{name}`.", n, K)
    w(f"uh = np.empty(({K}, LANES))", 1)
    w(f"u1 = np.empty(({K}, LANES))", 1)
    w("h = dt; h2 = 0.5 * dt; h6 = dt / 6.0", 1)
    w("; ".join(f"ry{j} = wy[{j}]; rv{j} = wyd[{j}]; rp{j} = wpsi[{j}]" for j in range(K)), 1)
    rows_a = {i: [j for (r, j) in pa if r == i] for i in range(n)}
    rows_b = {i: [j for (r, j) in pb if r == i] for i in range(n)}
    # the structural non-zeros (and the first output group) as scalars once per call
    for i in range(n):
        if rows_a[i] or rows_b[i]:
            w("; ".join([f"a{i}_{j} = a[{i}, {j}]" for j in rows_a[i]] + [f"b{i}_{j} = b[{i}, {j}]"
                                                                          for j in rows_b[i]]), 1)
    _hoist(w, "c", "c", G, n, 1)
    _hoist(w, "d", "d", G, K, 1)
    w("for k in range(n_steps):", 1)
    w("_read_inputs(u, eta, offs, 2 * k, l0)", 2)
    w("_read_inputs(uh, eta, offs, 2 * k + 1, l0)", 2)
    w("_read_inputs(u1, eta, offs, 2 * k + 2, l0)", 2)
    w("if want_states:", 2)
    w(f"for i in range({n}):", 3)
    w("for l in range(LANES):", 4)
    w("states[k, i, l0 + l] = xs[i, l]", 5)
    w("if want_vmax:", 2)
    w("for l in range(LANES):", 3)
    _v_vmax(w, K, lambda kind, j: f"xs[{ {'y': 'ry', 'yd': 'rv', 'psi': 'rp'}[kind] }{j}, l]", 4)
    _v_outputs(w, [f"xs[{j}, l]" for j in range(n)], "u", K, "c", "d", 2)
    w("for l in range(LANES):", 2)
    ind = 3
    w("; ".join(f"x{j} = xs[{j}, l]" for j in range(n)), ind)
    for tagu, arr in (("0", "u"), ("h", "uh"), ("1", "u1")):
        w("; ".join(f"u{tagu}_{j} = {arr}[{j}, l]" for j in range(K)), ind)

    def stage(out, X, utag):
        for i in range(n):
            terms = [f"a{i}_{j} * {X[j]}" for j in rows_a[i]] + [f"b{i}_{j} * u{utag}_{j}" for j in rows_b[i]]
            w(f"{out}{i} = " + (_sum(terms) if terms else "0.0"), ind)

    X = [f"x{j}" for j in range(n)]
    _v_first_group(w, X, [f"u0_{j}" for j in range(K)], ind)
    stage("k1_", X, "0")
    for i in range(n):
        w(f"X2_{i} = x{i} + h2 * k1_{i}", ind)
    stage("k2_", [f"X2_{j}" for j in range(n)], "h")
    for i in range(n):
        w(f"X3_{i} = x{i} + h2 * k2_{i}", ind)
    stage("k3_", [f"X3_{j}" for j in range(n)], "h")
    for i in range(n):
        w(f"X4_{i} = x{i} + h * k3_{i}", ind)
    stage("k4_", [f"X4_{j}" for j in range(n)], "1")
    for i in range(n):
        w(f"xs[{i}, l] = x{i} + h6 * (k1_{i} + 2.0 * k2_{i} + 2.0 * k3_{i} + k4_{i})", ind)
    _outputs(w, 2)
    _v_epilogue(w, n)
    w(f'''

@njit(**_PJIT)
def {name}({args}):
    """Classical RK4 steps of x' = a x + b u for a vehicle of {n} states and {K} inputs, on the structural
    non-zeros of a and b (PATTERNS[{tag!r}]); u[j] read at rows 2k, 2k + 1, 2k + 2 plus offs[j];
    y = c x + d u(t_k) (c, d padded to a multiple of {G} rows)."""
    for blk in prange(x.shape[1] // LANES):
        _{name}_block(np.int64(blk), {args})''')


#: The structures the table-driven nonlinear kernels are generated for (issue 25): tag -> (vehicle,
#: parameter changes). Each gives n states, K wheelsets, the structural non-zeros of the suspension's
#: first-order matrix and every wheelset's (lateral, yaw) coordinates; a vehicle that matches runs
#: them (simulator.engine.nonlinear.VehicleNonlinearModel), any other the dense kernel.
TABLE_STRUCTURES = {"y32_bogie": ("y32-bogie", {})}
#: Creep laws of the table kernels (simulator.model.contact.CREEP_LAWS codes), as name suffixes.
TABLE_LAWS = {"linear": 0, "vj": 1, "polach": 2}
#: Columns of a table kernel's contact table: Delta r / 2, tan delta_L - tan delta_R, 1 / cos delta_L,
#: 1 / cos delta_R at the node, then the same four's forward differences to the next node.
TABLE_COLUMNS = 4

#: The table kernels' gather: the rows of every wheelset's d (clamped to the table; NaN reads row 0).
TABLE_ROWS = '''

@njit(**_JIT)
def _table_rows(dd, tab, d0, inv_h, top, kmax, tb):
    """tb[4 j + c, l] = column c of the table at dd[j, l], interpolated linearly between its nodes
    (clamped at the ends; a NaN reads the first node, so that a diverged lane never reads outside).
    One scalar loop: the index arithmetic beside the gathers ran 8 % faster than in a vector loop of
    its own (an int64 conversion has no AVX2 vector form)."""
    for j in range(dd.shape[0]):
        for l in range(LANES):
            t = (dd[j, l] - d0) * inv_h
            t = t if t > 0.0 else 0.0
            t = t if t < top else top
            i = int(t)
            i = i if i < kmax else kmax
            f = t - i
            tb[4 * j, l] = tab[i, 0] + f * tab[i, 4]
            tb[4 * j + 1, l] = tab[i, 1] + f * tab[i, 5]
            tb[4 * j + 2, l] = tab[i, 2] + f * tab[i, 6]
            tb[4 * j + 3, l] = tab[i, 3] + f * tab[i, 7]'''


def _table_structure(tag: str):
    """(n, K, suspension pattern [(i, j)], wheelset coordinates ((iy, ip), ...), n_q, vehicle name)."""
    import sys

    sys.path.insert(0, str(ROOT))
    from simulator.model.vehicle import VehicleModel
    from simulator.model.vehicles import get_vehicle

    name, changes = TABLE_STRUCTURES[tag]
    model = VehicleModel(get_vehicle(name, **changes))
    A = model.suspension_first_order()
    pa = [tuple(map(int, p)) for p in zip(*A.nonzero())]
    coords = tuple((int(iy), int(ip)) for iy, ip in model.wheelset_coordinates)
    return A.shape[0], len(coords), pa, coords, int(model.n_q), name


def _table_saturation_pair(w: _Code, law: str, j: int, indent: int) -> None:
    """``chs{j}`` = h(u_L) + h(u_R), h = g(u)/u, from ``cUl{j}`` = u_L s_L, ``cUr{j}`` = u_R s_R and the
    interpolated s = sec delta ``csl{j}``, ``csr{j}``: each h as a quotient N / D, the two over one
    division (vector division and square root set the cost of these kernels)."""
    if law == "linear":
        w(f"chs{j} = 2.0", indent)
        return
    if law == "vj":
        # u < 3: h = 1 - u/3 + u^2/27 = (s^2 - U s/3 + U^2/27) / s^2; else h = 1/u = s / U
        for side in ("l", "r"):
            U, sv = f"cU{side}{j}", f"cs{side}{j}"
            w(f"cc{side}{j} = {U} < 3.0 * {sv}", indent)
            w(f"cN{side}{j} = {sv} * {sv} - {U} * {sv} * THIRD + {U} * {U} * NINTH_THIRD if cc{side}{j} else {sv}",
              indent)
            w(f"cD{side}{j} = {sv} * {sv} if cc{side}{j} else {U}", indent)
        w(f"chs{j} = (cNl{j} * cDr{j} + cNr{j} * cDl{j}) / (cDl{j} * cDr{j})", indent)
        return
    # polach, as _contact: u from U with one division for both wheels, then each h = N / D
    # (arctan(zs)/zs = can/cad branch-free) and their sum over one division
    w(f"cis{j} = 1.0 / (csl{j} * csr{j})", indent)
    w(f"cul{j} = cUl{j} * csr{j} * cis{j}; cur{j} = cUr{j} * csl{j} * cis{j}", indent)
    for side in ("l", "r"):
        u, t = f"cu{side}{j}", f"{side}{j}"
        w(f"cza_{t} = kza * {u}; czs_{t} = kzs * {u}", indent)
        _atan_over_z(w, f"czs_{t}", t, indent)
        w(f"c1z_{t} = 1.0 + cza_{t} * cza_{t}", indent)
        w(f"cN{t} = hka * cad_{t} + hks * can_{t} * c1z_{t}; cD{t} = c1z_{t} * cad_{t}", indent)
    w(f"chs{j} = (cNl{j} * cDr{j} + cNr{j} * cDl{j}) / (cDl{j} * cDr{j})", indent)


def gen_vehicle_table_rk4(w: _Code, tag: str, n: int, K: int, pa, coords, n_q: int, law: str) -> None:
    """RK4 of a vehicle with the profiles' contact table on every wheelset (``vx_table_rk4_<law>_<tag>``).

    Each RK4 stage is two passes over the block's lanes: the table rows of every wheelset's
    d = y - eta (``_table_rows``, scalar: its loads are gathers), then the stage's forces and state
    update (no gather in its loop, so it vectorises). With the gathers in the stage's loop, the
    dense kernel's form, that loop runs scalar throughout (docs/performance.md).
    """
    name = f"vx_table_rk4_{law}_{tag}"
    args = ("x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, "
            "want_vmax, inv_v, tab, tab_d0, tab_inv_h")
    nz = 2 * n + 2 * K
    C = TABLE_COLUMNS
    w("")
    w("")
    w("@njit(**_JIT)")
    w(f"def _{name}_block(blk, {args}):")
    w(f'"""One block of LANES lanes of :func:`{name}`."""', 1)
    w("l0 = blk * LANES", 1)
    w("ny = sumsq.shape[0]", 1)
    for arr, rows in (("xs", n), ("st", n), ("acc", n), ("zs", nz), ("u", K), ("uh", K), ("u1", K), ("dd", K),
                      ("tb", K * C)):
        w(f"{arr} = np.empty(({rows}, LANES))", 1)
    w("y = np.empty(LANES)", 1)
    w("sq = np.empty((ny, LANES))", 1)
    w(f"for i in range({n}):", 1)
    w("for l in range(LANES):", 2)
    w("xs[i, l] = x[i, l0 + l]", 3)
    w("for i in range(ny):", 1)
    w("for l in range(LANES):", 2)
    w("sq[i, l] = sumsq[i, l0 + l]", 3)
    _vmax_init(w)
    rows_a = {i: [j for (r_, j) in pa if r_ == i] for i in range(n)}
    for i in range(n):
        if rows_a[i]:
            w("; ".join(f"a{i}_{j} = a[{i}, {j}]" for j in rows_a[i]), 1)
    for j in range(K):  # cw columns as simulator.engine._generic_kernels.CW_*
        w(f"f{j} = cw[{j}, 0]; e{j} = cw[{j}, 1]; us{j} = cw[{j}, 3]; im{j} = cw[{j}, 6]; ii{j} = cw[{j}, 7]; "
          f"q{j} = cw[{j}, 8]; ir{j} = cw[{j}, 9]", 1)
    if law == "polach":
        w("kza = QUARTER_PI * k_a; kzs = QUARTER_PI * k_s; hka = 0.5 * k_a; hks = 0.5 * k_s", 1)
    w("iv = inv_v", 1)
    w("top = tab.shape[0] - 1.0; kmax = tab.shape[0] - 2", 1)
    w("h = dt; h2 = 0.5 * dt; h6 = dt / 6.0", 1)
    w("for k in range(n_steps):", 1)
    w("_read_inputs(u, eta, offs, 2 * k, l0)", 2)
    w("_read_inputs(uh, eta, offs, 2 * k + 1, l0)", 2)
    w("_read_inputs(u1, eta, offs, 2 * k + 2, l0)", 2)
    w("if want_states:", 2)
    w(f"for i in range({n}):", 3)
    w("for l in range(LANES):", 4)
    w("states[k, i, l0 + l] = xs[i, l]", 5)
    w("if want_vmax:", 2)
    w("for l in range(LANES):", 3)
    _v_vmax(w, K, lambda kind, j: {"y": f"xs[{coords[j][0]}, l]", "yd": f"xs[{n_q + coords[j][0]}, l]",
                                    "psi": f"xs[{coords[j][1]}, l]"}[kind], 4)
    w("for l in range(LANES):", 2)
    w("; ".join(f"dd[{j}, l] = xs[{coords[j][0]}, l] - u[{j}, l]" for j in range(K)), 3)
    nxt = {1: ("h2", "uh"), 2: ("h2", "uh"), 3: ("h", "u1")}
    extra = {}
    for j, (iy, ip) in enumerate(coords):
        extra[n_q + iy] = f" + im{j} * lat{j}"
        extra[n_q + ip] = f" + ii{j} * yaw{j}"
    for stage in (1, 2, 3, 4):
        w(f"# stage {stage}: the table at every wheelset's d, then the forces and the update", 2)
        w("_table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)", 2)
        w("for l in range(LANES):", 2)
        ind = 3
        src = "xs" if stage == 1 else "st"
        w("; ".join(f"x{i} = {src}[{i}, l]" for i in range(n)), ind)
        for j, (iy, ip) in enumerate(coords):
            w(f"cdr{j} = tb[{C * j}, l]; cdt{j} = tb[{C * j + 1}, l]; csl{j} = tb[{C * j + 2}, l]; "
              f"csr{j} = tb[{C * j + 3}, l]", ind)
            w(f"cxy{j} = x{n_q + iy} * iv - x{ip}", ind)
            w(f"cxx{j} = e{j} * x{n_q + ip} * iv + cdr{j} * ir{j}", ind)
            w(f"csy{j} = cxy{j} * csl{j}; ccy{j} = cxy{j} * csr{j}", ind)
            # U = u sec delta per wheel: u = f |xi| / (mu N) in the contact plane, N = Q sec delta
            w(f"cUl{j} = us{j} * math.sqrt(cxx{j} * cxx{j} + csy{j} * csy{j})", ind)
            w(f"cUr{j} = us{j} * math.sqrt(cxx{j} * cxx{j} + ccy{j} * ccy{j})", ind)
            _table_saturation_pair(w, law, j, ind)
            w(f"lat{j} = -f{j} * cxy{j} * chs{j} + q{j} * cdt{j}", ind)
            w(f"yaw{j} = -e{j} * f{j} * cxx{j} * chs{j}", ind)
        for i in range(n):
            terms = [f"a{i}_{j} * x{j}" for j in rows_a[i]]
            w(f"k{i} = " + (_sum(terms) if terms else "0.0") + extra.get(i, ""), ind)
        if stage == 1:
            zvals = [f"x{i}" for i in range(n)] + [f"u[{j}, l]" for j in range(K)] + \
                [f"k{i}" for i in range(n)] + [f"lat{j}" for j in range(K)]
            for jz, val in enumerate(zvals):
                w(f"zs[{jz}, l] = {val}", ind)
            for i in range(n):
                w(f"acc[{i}, l] = k{i}", ind)
        elif stage in (2, 3):
            for i in range(n):
                w(f"acc[{i}, l] += 2.0 * k{i}", ind)
        if stage < 4:
            hh, un = nxt[stage]
            for i in range(n):
                w(f"st[{i}, l] = " + (f"x{i}" if stage == 1 else f"xs[{i}, l]") + f" + {hh} * k{i}", ind)
            w("; ".join(f"dd[{j}, l] = st[{coords[j][0]}, l] - {un}[{j}, l]" for j in range(K)), ind)
        else:
            for i in range(n):
                w(f"xs[{i}, l] += h6 * (acc[{i}, l] + k{i})", ind)
        if stage == 1:
            # outputs y = r z at the start of the step (z in zs; r's zeros skipped)
            w("for i in range(ny):", 2)
            w("for l in range(LANES):", 3)
            w("y[l] = 0.0", 4)
            w(f"for j in range({nz}):", 3)
            w("c = r[i, j]", 4)
            w("if c != 0.0:", 4)
            w("for l in range(LANES):", 5)
            w("y[l] += c * zs[j, l]", 6)
            w("for l in range(LANES):", 3)
            w("sq[i, l] += y[l] * y[l]", 4)
            w("if want_out:", 3)
            w("for l in range(LANES):", 4)
            w("out[k, i, l0 + l] = y[l]", 5)
    _v_epilogue(w, n)
    w("")
    w("")
    w("@njit(**_PJIT)")
    w(f"def {name}({args}):")
    w(f'"""Classical RK4 steps of a vehicle of {n} states and {K} wheelsets, the contact table on every', 1)
    w(f"wheelset, creep law {law!r} (TABLE_STRUCTURES[{tag!r}]): the lines of", 1)
    w(":func:`simulator.engine._generic_kernels.nonlinear_rk4_chunk` on its table's path, on the", 1)
    w("structural non-zeros of the suspension's first-order matrix ``a``; ``tab`` (n, 8) the table's", 1)
    w('four columns (TABLE_COLUMNS) at its nodes and their forward differences. Outputs y = r z."""', 1)
    w("for blk in prange(x.shape[1] // LANES):", 1)
    w(f"_{name}_block(np.int64(blk), {args})", 2)


def generate_vehicles(lanes: int = 32) -> str:
    """The text of ``simulator/engine/_vehicle_kernels.py``."""
    w = _Code()
    w(VEHICLE_HEADER.format(lanes=lanes, G=G).rstrip("\n"))
    structures = {}
    for tag in VEHICLE_STRUCTURES:
        n, K, pa, pb, name = _vehicle_structure(tag)
        structures[tag] = (n, K, pa, pb, name)
    w("")
    w("#: tag -> (vehicle, n states, K inputs): the structures the kernels below were generated for.")
    w("STRUCTURES = " + repr({t: (s[4], s[0], s[1]) for t, s in structures.items()}))
    w("#: tag -> (structural non-zeros of A, of B) that the rk4 kernel multiplies (any other must be zero).")
    w("PATTERNS = " + repr({t: (tuple(s[2]), tuple(s[3])) for t, s in structures.items()}))
    for tag, (n, K, pa, pb, _) in structures.items():
        gen_vehicle_exact_modal(w, tag, n, K)
        gen_vehicle_rk4(w, tag, n, K, pa, pb)
    tables = {tag: _table_structure(tag) for tag in TABLE_STRUCTURES}
    w("")
    w("")
    w("# " + "-" * 78)
    w("# the profiles' contact table on every wheelset (issue 25): RK4, one kernel per creep law and structure")
    w("# " + "-" * 78)
    w("#: tag -> (vehicle, n states, K wheelsets, wheelset (lateral, yaw) coordinates, n_q) of the table kernels.")
    w("TABLE_STRUCTURES = " + repr({t: (s[5], s[0], s[1], s[3], s[4]) for t, s in tables.items()}))
    w("#: tag -> the structural non-zeros of the suspension's first-order matrix the table kernels multiply.")
    w("TABLE_PATTERNS = " + repr({t: tuple(s[2]) for t, s in tables.items()}))
    w("#: creep-law suffix -> simulator.model.contact.CREEP_LAWS code.")
    w("TABLE_LAWS = " + repr(TABLE_LAWS))
    w(SATURATION_CONSTANTS.rstrip("\n"))
    w(TABLE_ROWS)
    for tag, (n, K, pa, coords, n_q, _) in tables.items():
        for law in TABLE_LAWS:
            gen_vehicle_table_rk4(w, tag, n, K, pa, coords, n_q, law)
    return w.text()


if __name__ == "__main__":
    main()
