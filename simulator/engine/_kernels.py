# GENERATED FILE - DO NOT EDIT BY HAND.
# Written by scripts/generate_kernels.py (LANES = 32); edit the generator and re-run it.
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
padded by zero rows to a multiple of 3; the first 3 outputs are computed in the
state-update loop from the states in registers, every further group of 3 in a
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
LANES = 32
#: Output rows per group: the output matrices arrive padded to a multiple of it.
OUTPUT_GROUP = 3
#: Options of every kernel: cached on disk, FMA contraction only (no other fast-math).
_JIT = dict(cache=True, nogil=True, fastmath={"contract"}, error_model="numpy", boundscheck=False)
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


@njit(parallel=True, cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath={"contract"})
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

# ------------------------------------------------------------------------------
# exact (first-order-hold) discretisation: x+ = Phi x + G0 u_k + G1 u_{k+1},
# run on w_k = x_k - G1 u_k:  w+ = Phi w + Gw u_k,  Gw = Phi G1 + G0,
#                             y_k = C x_k + D u_k = C w_k + Dw u_k,  Dw = C G1 + D
# ------------------------------------------------------------------------------
@njit(**_JIT)
def _exact_block(blk, x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`exact_chunk`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ys = np.empty((3, LANES))
    sq = np.zeros((3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    p0_0 = phi[0, 0]; p0_1 = phi[0, 1]; p0_2 = phi[0, 2]; p0_3 = phi[0, 3]; p0_4 = phi[0, 4]; p0_5 = phi[0, 5]; p0_6 = phi[0, 6]; p0_7 = phi[0, 7]; p0_8 = phi[0, 8]; p0_9 = phi[0, 9]; p0_10 = phi[0, 10]; p0_11 = phi[0, 11]
    p1_0 = phi[1, 0]; p1_1 = phi[1, 1]; p1_2 = phi[1, 2]; p1_3 = phi[1, 3]; p1_4 = phi[1, 4]; p1_5 = phi[1, 5]; p1_6 = phi[1, 6]; p1_7 = phi[1, 7]; p1_8 = phi[1, 8]; p1_9 = phi[1, 9]; p1_10 = phi[1, 10]; p1_11 = phi[1, 11]
    p2_0 = phi[2, 0]; p2_1 = phi[2, 1]; p2_2 = phi[2, 2]; p2_3 = phi[2, 3]; p2_4 = phi[2, 4]; p2_5 = phi[2, 5]; p2_6 = phi[2, 6]; p2_7 = phi[2, 7]; p2_8 = phi[2, 8]; p2_9 = phi[2, 9]; p2_10 = phi[2, 10]; p2_11 = phi[2, 11]
    p3_0 = phi[3, 0]; p3_1 = phi[3, 1]; p3_2 = phi[3, 2]; p3_3 = phi[3, 3]; p3_4 = phi[3, 4]; p3_5 = phi[3, 5]; p3_6 = phi[3, 6]; p3_7 = phi[3, 7]; p3_8 = phi[3, 8]; p3_9 = phi[3, 9]; p3_10 = phi[3, 10]; p3_11 = phi[3, 11]
    p4_0 = phi[4, 0]; p4_1 = phi[4, 1]; p4_2 = phi[4, 2]; p4_3 = phi[4, 3]; p4_4 = phi[4, 4]; p4_5 = phi[4, 5]; p4_6 = phi[4, 6]; p4_7 = phi[4, 7]; p4_8 = phi[4, 8]; p4_9 = phi[4, 9]; p4_10 = phi[4, 10]; p4_11 = phi[4, 11]
    p5_0 = phi[5, 0]; p5_1 = phi[5, 1]; p5_2 = phi[5, 2]; p5_3 = phi[5, 3]; p5_4 = phi[5, 4]; p5_5 = phi[5, 5]; p5_6 = phi[5, 6]; p5_7 = phi[5, 7]; p5_8 = phi[5, 8]; p5_9 = phi[5, 9]; p5_10 = phi[5, 10]; p5_11 = phi[5, 11]
    p6_0 = phi[6, 0]; p6_1 = phi[6, 1]; p6_2 = phi[6, 2]; p6_3 = phi[6, 3]; p6_4 = phi[6, 4]; p6_5 = phi[6, 5]; p6_6 = phi[6, 6]; p6_7 = phi[6, 7]; p6_8 = phi[6, 8]; p6_9 = phi[6, 9]; p6_10 = phi[6, 10]; p6_11 = phi[6, 11]
    p7_0 = phi[7, 0]; p7_1 = phi[7, 1]; p7_2 = phi[7, 2]; p7_3 = phi[7, 3]; p7_4 = phi[7, 4]; p7_5 = phi[7, 5]; p7_6 = phi[7, 6]; p7_7 = phi[7, 7]; p7_8 = phi[7, 8]; p7_9 = phi[7, 9]; p7_10 = phi[7, 10]; p7_11 = phi[7, 11]
    p8_0 = phi[8, 0]; p8_1 = phi[8, 1]; p8_2 = phi[8, 2]; p8_3 = phi[8, 3]; p8_4 = phi[8, 4]; p8_5 = phi[8, 5]; p8_6 = phi[8, 6]; p8_7 = phi[8, 7]; p8_8 = phi[8, 8]; p8_9 = phi[8, 9]; p8_10 = phi[8, 10]; p8_11 = phi[8, 11]
    p9_0 = phi[9, 0]; p9_1 = phi[9, 1]; p9_2 = phi[9, 2]; p9_3 = phi[9, 3]; p9_4 = phi[9, 4]; p9_5 = phi[9, 5]; p9_6 = phi[9, 6]; p9_7 = phi[9, 7]; p9_8 = phi[9, 8]; p9_9 = phi[9, 9]; p9_10 = phi[9, 10]; p9_11 = phi[9, 11]
    p10_0 = phi[10, 0]; p10_1 = phi[10, 1]; p10_2 = phi[10, 2]; p10_3 = phi[10, 3]; p10_4 = phi[10, 4]; p10_5 = phi[10, 5]; p10_6 = phi[10, 6]; p10_7 = phi[10, 7]; p10_8 = phi[10, 8]; p10_9 = phi[10, 9]; p10_10 = phi[10, 10]; p10_11 = phi[10, 11]
    p11_0 = phi[11, 0]; p11_1 = phi[11, 1]; p11_2 = phi[11, 2]; p11_3 = phi[11, 3]; p11_4 = phi[11, 4]; p11_5 = phi[11, 5]; p11_6 = phi[11, 6]; p11_7 = phi[11, 7]; p11_8 = phi[11, 8]; p11_9 = phi[11, 9]; p11_10 = phi[11, 10]; p11_11 = phi[11, 11]
    a0_0 = gw[0, 0]; a0_1 = gw[0, 1]
    a1_0 = gw[1, 0]; a1_1 = gw[1, 1]
    a2_0 = gw[2, 0]; a2_1 = gw[2, 1]
    a3_0 = gw[3, 0]; a3_1 = gw[3, 1]
    a4_0 = gw[4, 0]; a4_1 = gw[4, 1]
    a5_0 = gw[5, 0]; a5_1 = gw[5, 1]
    a6_0 = gw[6, 0]; a6_1 = gw[6, 1]
    a7_0 = gw[7, 0]; a7_1 = gw[7, 1]
    a8_0 = gw[8, 0]; a8_1 = gw[8, 1]
    a9_0 = gw[9, 0]; a9_1 = gw[9, 1]
    a10_0 = gw[10, 0]; a10_1 = gw[10, 1]
    a11_0 = gw[11, 0]; a11_1 = gw[11, 1]
    b0_0 = g1[0, 0]; b0_1 = g1[0, 1]
    b1_0 = g1[1, 0]; b1_1 = g1[1, 1]
    b2_0 = g1[2, 0]; b2_1 = g1[2, 1]
    b3_0 = g1[3, 0]; b3_1 = g1[3, 1]
    b4_0 = g1[4, 0]; b4_1 = g1[4, 1]
    b5_0 = g1[5, 0]; b5_1 = g1[5, 1]
    b6_0 = g1[6, 0]; b6_1 = g1[6, 1]
    b7_0 = g1[7, 0]; b7_1 = g1[7, 1]
    b8_0 = g1[8, 0]; b8_1 = g1[8, 1]
    b9_0 = g1[9, 0]; b9_1 = g1[9, 1]
    b10_0 = g1[10, 0]; b10_1 = g1[10, 1]
    b11_0 = g1[11, 0]; b11_1 = g1[11, 1]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]
    ef0 = eta[n_a, l0:l0 + LANES]
    er0 = eta[0, l0:l0 + LANES]
    for l in range(LANES):
        uf0 = ef0[l]; ur0 = er0[l]
        xs[0, l] = xs[0, l] - b0_0 * uf0 - b0_1 * ur0
        xs[1, l] = xs[1, l] - b1_0 * uf0 - b1_1 * ur0
        xs[2, l] = xs[2, l] - b2_0 * uf0 - b2_1 * ur0
        xs[3, l] = xs[3, l] - b3_0 * uf0 - b3_1 * ur0
        xs[4, l] = xs[4, l] - b4_0 * uf0 - b4_1 * ur0
        xs[5, l] = xs[5, l] - b5_0 * uf0 - b5_1 * ur0
        xs[6, l] = xs[6, l] - b6_0 * uf0 - b6_1 * ur0
        xs[7, l] = xs[7, l] - b7_0 * uf0 - b7_1 * ur0
        xs[8, l] = xs[8, l] - b8_0 * uf0 - b8_1 * ur0
        xs[9, l] = xs[9, l] - b9_0 * uf0 - b9_1 * ur0
        xs[10, l] = xs[10, l] - b10_0 * uf0 - b10_1 * ur0
        xs[11, l] = xs[11, l] - b11_0 * uf0 - b11_1 * ur0
    for k in range(n_steps):
        ef0 = eta[k + n_a, l0:l0 + LANES]
        er0 = eta[k, l0:l0 + LANES]
        if want_states:
            for l in range(LANES):
                uf0 = ef0[l]; ur0 = er0[l]
                states[k, 0, l0 + l] = xs[0, l] + b0_0 * uf0 + b0_1 * ur0
                states[k, 1, l0 + l] = xs[1, l] + b1_0 * uf0 + b1_1 * ur0
                states[k, 2, l0 + l] = xs[2, l] + b2_0 * uf0 + b2_1 * ur0
                states[k, 3, l0 + l] = xs[3, l] + b3_0 * uf0 + b3_1 * ur0
                states[k, 4, l0 + l] = xs[4, l] + b4_0 * uf0 + b4_1 * ur0
                states[k, 5, l0 + l] = xs[5, l] + b5_0 * uf0 + b5_1 * ur0
                states[k, 6, l0 + l] = xs[6, l] + b6_0 * uf0 + b6_1 * ur0
                states[k, 7, l0 + l] = xs[7, l] + b7_0 * uf0 + b7_1 * ur0
                states[k, 8, l0 + l] = xs[8, l] + b8_0 * uf0 + b8_1 * ur0
                states[k, 9, l0 + l] = xs[9, l] + b9_0 * uf0 + b9_1 * ur0
                states[k, 10, l0 + l] = xs[10, l] + b10_0 * uf0 + b10_1 * ur0
                states[k, 11, l0 + l] = xs[11, l] + b11_0 * uf0 + b11_1 * ur0
        if want_vmax:
            for l in range(LANES):
                x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x8 = xs[8, l]; x10 = xs[10, l]
                uf0 = ef0[l]; ur0 = er0[l]
                dv = abs(x2 + b2_0 * uf0 + b2_1 * ur0 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(x4 + b4_0 * uf0 + b4_1 * ur0 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((x8 + b8_0 * uf0 + b8_1 * ur0) * inv_v - (x3 + b3_0 * uf0 + b3_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((x10 + b10_0 * uf0 + b10_1 * ur0) * inv_v - (x5 + b5_0 * uf0 + b5_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]
            y0 = c0_0 * x0 + c0_1 * x1 + c0_2 * x2 + c0_3 * x3 + c0_4 * x4 + c0_5 * x5 + c0_6 * x6 + c0_7 * x7 + c0_8 * x8 + c0_9 * x9 + c0_10 * x10 + c0_11 * x11 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * x0 + c1_1 * x1 + c1_2 * x2 + c1_3 * x3 + c1_4 * x4 + c1_5 * x5 + c1_6 * x6 + c1_7 * x7 + c1_8 * x8 + c1_9 * x9 + c1_10 * x10 + c1_11 * x11 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * x0 + c2_1 * x1 + c2_2 * x2 + c2_3 * x3 + c2_4 * x4 + c2_5 * x5 + c2_6 * x6 + c2_7 * x7 + c2_8 * x8 + c2_9 * x9 + c2_10 * x10 + c2_11 * x11 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * x0 + p0_1 * x1 + p0_2 * x2 + p0_3 * x3 + p0_4 * x4 + p0_5 * x5 + p0_6 * x6 + p0_7 * x7 + p0_8 * x8 + p0_9 * x9 + p0_10 * x10 + p0_11 * x11 + a0_0 * uf0 + a0_1 * ur0
            xs[1, l] = p1_0 * x0 + p1_1 * x1 + p1_2 * x2 + p1_3 * x3 + p1_4 * x4 + p1_5 * x5 + p1_6 * x6 + p1_7 * x7 + p1_8 * x8 + p1_9 * x9 + p1_10 * x10 + p1_11 * x11 + a1_0 * uf0 + a1_1 * ur0
            xs[2, l] = p2_0 * x0 + p2_1 * x1 + p2_2 * x2 + p2_3 * x3 + p2_4 * x4 + p2_5 * x5 + p2_6 * x6 + p2_7 * x7 + p2_8 * x8 + p2_9 * x9 + p2_10 * x10 + p2_11 * x11 + a2_0 * uf0 + a2_1 * ur0
            xs[3, l] = p3_0 * x0 + p3_1 * x1 + p3_2 * x2 + p3_3 * x3 + p3_4 * x4 + p3_5 * x5 + p3_6 * x6 + p3_7 * x7 + p3_8 * x8 + p3_9 * x9 + p3_10 * x10 + p3_11 * x11 + a3_0 * uf0 + a3_1 * ur0
            xs[4, l] = p4_0 * x0 + p4_1 * x1 + p4_2 * x2 + p4_3 * x3 + p4_4 * x4 + p4_5 * x5 + p4_6 * x6 + p4_7 * x7 + p4_8 * x8 + p4_9 * x9 + p4_10 * x10 + p4_11 * x11 + a4_0 * uf0 + a4_1 * ur0
            xs[5, l] = p5_0 * x0 + p5_1 * x1 + p5_2 * x2 + p5_3 * x3 + p5_4 * x4 + p5_5 * x5 + p5_6 * x6 + p5_7 * x7 + p5_8 * x8 + p5_9 * x9 + p5_10 * x10 + p5_11 * x11 + a5_0 * uf0 + a5_1 * ur0
            xs[6, l] = p6_0 * x0 + p6_1 * x1 + p6_2 * x2 + p6_3 * x3 + p6_4 * x4 + p6_5 * x5 + p6_6 * x6 + p6_7 * x7 + p6_8 * x8 + p6_9 * x9 + p6_10 * x10 + p6_11 * x11 + a6_0 * uf0 + a6_1 * ur0
            xs[7, l] = p7_0 * x0 + p7_1 * x1 + p7_2 * x2 + p7_3 * x3 + p7_4 * x4 + p7_5 * x5 + p7_6 * x6 + p7_7 * x7 + p7_8 * x8 + p7_9 * x9 + p7_10 * x10 + p7_11 * x11 + a7_0 * uf0 + a7_1 * ur0
            xs[8, l] = p8_0 * x0 + p8_1 * x1 + p8_2 * x2 + p8_3 * x3 + p8_4 * x4 + p8_5 * x5 + p8_6 * x6 + p8_7 * x7 + p8_8 * x8 + p8_9 * x9 + p8_10 * x10 + p8_11 * x11 + a8_0 * uf0 + a8_1 * ur0
            xs[9, l] = p9_0 * x0 + p9_1 * x1 + p9_2 * x2 + p9_3 * x3 + p9_4 * x4 + p9_5 * x5 + p9_6 * x6 + p9_7 * x7 + p9_8 * x8 + p9_9 * x9 + p9_10 * x10 + p9_11 * x11 + a9_0 * uf0 + a9_1 * ur0
            xs[10, l] = p10_0 * x0 + p10_1 * x1 + p10_2 * x2 + p10_3 * x3 + p10_4 * x4 + p10_5 * x5 + p10_6 * x6 + p10_7 * x7 + p10_8 * x8 + p10_9 * x9 + p10_10 * x10 + p10_11 * x11 + a10_0 * uf0 + a10_1 * ur0
            xs[11, l] = p11_0 * x0 + p11_1 * x1 + p11_2 * x2 + p11_3 * x3 + p11_4 * x4 + p11_5 * x5 + p11_6 * x6 + p11_7 * x7 + p11_8 * x8 + p11_9 * x9 + p11_10 * x10 + p11_11 * x11 + a11_0 * uf0 + a11_1 * ur0
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    ef0 = eta[n_steps + n_a, l0:l0 + LANES]
    er0 = eta[n_steps, l0:l0 + LANES]
    for l in range(LANES):
        uf0 = ef0[l]; ur0 = er0[l]
        xs[0, l] = xs[0, l] + b0_0 * uf0 + b0_1 * ur0
        xs[1, l] = xs[1, l] + b1_0 * uf0 + b1_1 * ur0
        xs[2, l] = xs[2, l] + b2_0 * uf0 + b2_1 * ur0
        xs[3, l] = xs[3, l] + b3_0 * uf0 + b3_1 * ur0
        xs[4, l] = xs[4, l] + b4_0 * uf0 + b4_1 * ur0
        xs[5, l] = xs[5, l] + b5_0 * uf0 + b5_1 * ur0
        xs[6, l] = xs[6, l] + b6_0 * uf0 + b6_1 * ur0
        xs[7, l] = xs[7, l] + b7_0 * uf0 + b7_1 * ur0
        xs[8, l] = xs[8, l] + b8_0 * uf0 + b8_1 * ur0
        xs[9, l] = xs[9, l] + b9_0 * uf0 + b9_1 * ur0
        xs[10, l] = xs[10, l] + b10_0 * uf0 + b10_1 * ur0
        xs[11, l] = xs[11, l] + b11_0 * uf0 + b11_1 * ur0
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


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
                     want_out, want_states, want_vmax, inv_v)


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


@njit(**_JIT)
def _exact_modal_block(blk, x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`exact_modal_chunk`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ys = np.empty((3, LANES))
    sq = np.zeros((3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    p0_0 = lam[0, 0]; p0_1 = lam[0, 1]
    p1_0 = lam[1, 0]; p1_1 = lam[1, 1]
    p2_0 = lam[2, 0]; p2_1 = lam[2, 1]
    p3_0 = lam[3, 0]; p3_1 = lam[3, 1]
    p4_0 = lam[4, 0]; p4_1 = lam[4, 1]
    p5_0 = lam[5, 0]; p5_1 = lam[5, 1]
    p6_0 = lam[6, 0]; p6_1 = lam[6, 1]
    p7_0 = lam[7, 0]; p7_1 = lam[7, 1]
    p8_0 = lam[8, 0]; p8_1 = lam[8, 1]
    p9_0 = lam[9, 0]; p9_1 = lam[9, 1]
    p10_0 = lam[10, 0]; p10_1 = lam[10, 1]
    p11_0 = lam[11, 0]; p11_1 = lam[11, 1]
    a0_0 = gz[0, 0]; a0_1 = gz[0, 1]
    a1_0 = gz[1, 0]; a1_1 = gz[1, 1]
    a2_0 = gz[2, 0]; a2_1 = gz[2, 1]
    a3_0 = gz[3, 0]; a3_1 = gz[3, 1]
    a4_0 = gz[4, 0]; a4_1 = gz[4, 1]
    a5_0 = gz[5, 0]; a5_1 = gz[5, 1]
    a6_0 = gz[6, 0]; a6_1 = gz[6, 1]
    a7_0 = gz[7, 0]; a7_1 = gz[7, 1]
    a8_0 = gz[8, 0]; a8_1 = gz[8, 1]
    a9_0 = gz[9, 0]; a9_1 = gz[9, 1]
    a10_0 = gz[10, 0]; a10_1 = gz[10, 1]
    a11_0 = gz[11, 0]; a11_1 = gz[11, 1]
    b0_0 = g1[0, 0]; b0_1 = g1[0, 1]
    b1_0 = g1[1, 0]; b1_1 = g1[1, 1]
    b2_0 = g1[2, 0]; b2_1 = g1[2, 1]
    b3_0 = g1[3, 0]; b3_1 = g1[3, 1]
    b4_0 = g1[4, 0]; b4_1 = g1[4, 1]
    b5_0 = g1[5, 0]; b5_1 = g1[5, 1]
    b6_0 = g1[6, 0]; b6_1 = g1[6, 1]
    b7_0 = g1[7, 0]; b7_1 = g1[7, 1]
    b8_0 = g1[8, 0]; b8_1 = g1[8, 1]
    b9_0 = g1[9, 0]; b9_1 = g1[9, 1]
    b10_0 = g1[10, 0]; b10_1 = g1[10, 1]
    b11_0 = g1[11, 0]; b11_1 = g1[11, 1]
    c0_0 = ct[0, 0]; c0_1 = ct[0, 1]; c0_2 = ct[0, 2]; c0_3 = ct[0, 3]; c0_4 = ct[0, 4]; c0_5 = ct[0, 5]; c0_6 = ct[0, 6]; c0_7 = ct[0, 7]; c0_8 = ct[0, 8]; c0_9 = ct[0, 9]; c0_10 = ct[0, 10]; c0_11 = ct[0, 11]
    c1_0 = ct[1, 0]; c1_1 = ct[1, 1]; c1_2 = ct[1, 2]; c1_3 = ct[1, 3]; c1_4 = ct[1, 4]; c1_5 = ct[1, 5]; c1_6 = ct[1, 6]; c1_7 = ct[1, 7]; c1_8 = ct[1, 8]; c1_9 = ct[1, 9]; c1_10 = ct[1, 10]; c1_11 = ct[1, 11]
    c2_0 = ct[2, 0]; c2_1 = ct[2, 1]; c2_2 = ct[2, 2]; c2_3 = ct[2, 3]; c2_4 = ct[2, 4]; c2_5 = ct[2, 5]; c2_6 = ct[2, 6]; c2_7 = ct[2, 7]; c2_8 = ct[2, 8]; c2_9 = ct[2, 9]; c2_10 = ct[2, 10]; c2_11 = ct[2, 11]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]
    t0_0 = t[0, 0]; t0_1 = t[0, 1]; t0_2 = t[0, 2]; t0_3 = t[0, 3]; t0_4 = t[0, 4]; t0_5 = t[0, 5]; t0_6 = t[0, 6]; t0_7 = t[0, 7]; t0_8 = t[0, 8]; t0_9 = t[0, 9]; t0_10 = t[0, 10]; t0_11 = t[0, 11]
    t1_0 = t[1, 0]; t1_1 = t[1, 1]; t1_2 = t[1, 2]; t1_3 = t[1, 3]; t1_4 = t[1, 4]; t1_5 = t[1, 5]; t1_6 = t[1, 6]; t1_7 = t[1, 7]; t1_8 = t[1, 8]; t1_9 = t[1, 9]; t1_10 = t[1, 10]; t1_11 = t[1, 11]
    t2_0 = t[2, 0]; t2_1 = t[2, 1]; t2_2 = t[2, 2]; t2_3 = t[2, 3]; t2_4 = t[2, 4]; t2_5 = t[2, 5]; t2_6 = t[2, 6]; t2_7 = t[2, 7]; t2_8 = t[2, 8]; t2_9 = t[2, 9]; t2_10 = t[2, 10]; t2_11 = t[2, 11]
    t3_0 = t[3, 0]; t3_1 = t[3, 1]; t3_2 = t[3, 2]; t3_3 = t[3, 3]; t3_4 = t[3, 4]; t3_5 = t[3, 5]; t3_6 = t[3, 6]; t3_7 = t[3, 7]; t3_8 = t[3, 8]; t3_9 = t[3, 9]; t3_10 = t[3, 10]; t3_11 = t[3, 11]
    t4_0 = t[4, 0]; t4_1 = t[4, 1]; t4_2 = t[4, 2]; t4_3 = t[4, 3]; t4_4 = t[4, 4]; t4_5 = t[4, 5]; t4_6 = t[4, 6]; t4_7 = t[4, 7]; t4_8 = t[4, 8]; t4_9 = t[4, 9]; t4_10 = t[4, 10]; t4_11 = t[4, 11]
    t5_0 = t[5, 0]; t5_1 = t[5, 1]; t5_2 = t[5, 2]; t5_3 = t[5, 3]; t5_4 = t[5, 4]; t5_5 = t[5, 5]; t5_6 = t[5, 6]; t5_7 = t[5, 7]; t5_8 = t[5, 8]; t5_9 = t[5, 9]; t5_10 = t[5, 10]; t5_11 = t[5, 11]
    t6_0 = t[6, 0]; t6_1 = t[6, 1]; t6_2 = t[6, 2]; t6_3 = t[6, 3]; t6_4 = t[6, 4]; t6_5 = t[6, 5]; t6_6 = t[6, 6]; t6_7 = t[6, 7]; t6_8 = t[6, 8]; t6_9 = t[6, 9]; t6_10 = t[6, 10]; t6_11 = t[6, 11]
    t7_0 = t[7, 0]; t7_1 = t[7, 1]; t7_2 = t[7, 2]; t7_3 = t[7, 3]; t7_4 = t[7, 4]; t7_5 = t[7, 5]; t7_6 = t[7, 6]; t7_7 = t[7, 7]; t7_8 = t[7, 8]; t7_9 = t[7, 9]; t7_10 = t[7, 10]; t7_11 = t[7, 11]
    t8_0 = t[8, 0]; t8_1 = t[8, 1]; t8_2 = t[8, 2]; t8_3 = t[8, 3]; t8_4 = t[8, 4]; t8_5 = t[8, 5]; t8_6 = t[8, 6]; t8_7 = t[8, 7]; t8_8 = t[8, 8]; t8_9 = t[8, 9]; t8_10 = t[8, 10]; t8_11 = t[8, 11]
    t9_0 = t[9, 0]; t9_1 = t[9, 1]; t9_2 = t[9, 2]; t9_3 = t[9, 3]; t9_4 = t[9, 4]; t9_5 = t[9, 5]; t9_6 = t[9, 6]; t9_7 = t[9, 7]; t9_8 = t[9, 8]; t9_9 = t[9, 9]; t9_10 = t[9, 10]; t9_11 = t[9, 11]
    t10_0 = t[10, 0]; t10_1 = t[10, 1]; t10_2 = t[10, 2]; t10_3 = t[10, 3]; t10_4 = t[10, 4]; t10_5 = t[10, 5]; t10_6 = t[10, 6]; t10_7 = t[10, 7]; t10_8 = t[10, 8]; t10_9 = t[10, 9]; t10_10 = t[10, 10]; t10_11 = t[10, 11]
    t11_0 = t[11, 0]; t11_1 = t[11, 1]; t11_2 = t[11, 2]; t11_3 = t[11, 3]; t11_4 = t[11, 4]; t11_5 = t[11, 5]; t11_6 = t[11, 6]; t11_7 = t[11, 7]; t11_8 = t[11, 8]; t11_9 = t[11, 9]; t11_10 = t[11, 10]; t11_11 = t[11, 11]
    if want_states and n_steps > 0:
        for i in range(12):
            for l in range(LANES):
                states[0, i, l0 + l] = xs[i, l]
    ws = np.empty((12, LANES))
    _modal_from_x(xs, ws, tinv, g1, eta[n_a, l0:l0 + LANES], eta[0, l0:l0 + LANES])
    for k in range(n_steps):
        ef0 = eta[k + n_a, l0:l0 + LANES]
        er0 = eta[k, l0:l0 + LANES]
        if want_states and k > 0:
            for l in range(LANES):
                uf0 = ef0[l]; ur0 = er0[l]
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
                ws[0, l] = t0_0 * z0 + t0_1 * z1 + t0_2 * z2 + t0_3 * z3 + t0_4 * z4 + t0_5 * z5 + t0_6 * z6 + t0_7 * z7 + t0_8 * z8 + t0_9 * z9 + t0_10 * z10 + t0_11 * z11 + b0_0 * uf0 + b0_1 * ur0
                ws[1, l] = t1_0 * z0 + t1_1 * z1 + t1_2 * z2 + t1_3 * z3 + t1_4 * z4 + t1_5 * z5 + t1_6 * z6 + t1_7 * z7 + t1_8 * z8 + t1_9 * z9 + t1_10 * z10 + t1_11 * z11 + b1_0 * uf0 + b1_1 * ur0
                ws[2, l] = t2_0 * z0 + t2_1 * z1 + t2_2 * z2 + t2_3 * z3 + t2_4 * z4 + t2_5 * z5 + t2_6 * z6 + t2_7 * z7 + t2_8 * z8 + t2_9 * z9 + t2_10 * z10 + t2_11 * z11 + b2_0 * uf0 + b2_1 * ur0
                ws[3, l] = t3_0 * z0 + t3_1 * z1 + t3_2 * z2 + t3_3 * z3 + t3_4 * z4 + t3_5 * z5 + t3_6 * z6 + t3_7 * z7 + t3_8 * z8 + t3_9 * z9 + t3_10 * z10 + t3_11 * z11 + b3_0 * uf0 + b3_1 * ur0
                ws[4, l] = t4_0 * z0 + t4_1 * z1 + t4_2 * z2 + t4_3 * z3 + t4_4 * z4 + t4_5 * z5 + t4_6 * z6 + t4_7 * z7 + t4_8 * z8 + t4_9 * z9 + t4_10 * z10 + t4_11 * z11 + b4_0 * uf0 + b4_1 * ur0
                ws[5, l] = t5_0 * z0 + t5_1 * z1 + t5_2 * z2 + t5_3 * z3 + t5_4 * z4 + t5_5 * z5 + t5_6 * z6 + t5_7 * z7 + t5_8 * z8 + t5_9 * z9 + t5_10 * z10 + t5_11 * z11 + b5_0 * uf0 + b5_1 * ur0
                ws[6, l] = t6_0 * z0 + t6_1 * z1 + t6_2 * z2 + t6_3 * z3 + t6_4 * z4 + t6_5 * z5 + t6_6 * z6 + t6_7 * z7 + t6_8 * z8 + t6_9 * z9 + t6_10 * z10 + t6_11 * z11 + b6_0 * uf0 + b6_1 * ur0
                ws[7, l] = t7_0 * z0 + t7_1 * z1 + t7_2 * z2 + t7_3 * z3 + t7_4 * z4 + t7_5 * z5 + t7_6 * z6 + t7_7 * z7 + t7_8 * z8 + t7_9 * z9 + t7_10 * z10 + t7_11 * z11 + b7_0 * uf0 + b7_1 * ur0
                ws[8, l] = t8_0 * z0 + t8_1 * z1 + t8_2 * z2 + t8_3 * z3 + t8_4 * z4 + t8_5 * z5 + t8_6 * z6 + t8_7 * z7 + t8_8 * z8 + t8_9 * z9 + t8_10 * z10 + t8_11 * z11 + b8_0 * uf0 + b8_1 * ur0
                ws[9, l] = t9_0 * z0 + t9_1 * z1 + t9_2 * z2 + t9_3 * z3 + t9_4 * z4 + t9_5 * z5 + t9_6 * z6 + t9_7 * z7 + t9_8 * z8 + t9_9 * z9 + t9_10 * z10 + t9_11 * z11 + b9_0 * uf0 + b9_1 * ur0
                ws[10, l] = t10_0 * z0 + t10_1 * z1 + t10_2 * z2 + t10_3 * z3 + t10_4 * z4 + t10_5 * z5 + t10_6 * z6 + t10_7 * z7 + t10_8 * z8 + t10_9 * z9 + t10_10 * z10 + t10_11 * z11 + b10_0 * uf0 + b10_1 * ur0
                ws[11, l] = t11_0 * z0 + t11_1 * z1 + t11_2 * z2 + t11_3 * z3 + t11_4 * z4 + t11_5 * z5 + t11_6 * z6 + t11_7 * z7 + t11_8 * z8 + t11_9 * z9 + t11_10 * z10 + t11_11 * z11 + b11_0 * uf0 + b11_1 * ur0
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = ws[i, l]
        if want_vmax:
            for l in range(LANES):
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
                uf0 = ef0[l]; ur0 = er0[l]
                dv = abs(t2_0 * z0 + t2_1 * z1 + t2_2 * z2 + t2_3 * z3 + t2_4 * z4 + t2_5 * z5 + t2_6 * z6 + t2_7 * z7 + t2_8 * z8 + t2_9 * z9 + t2_10 * z10 + t2_11 * z11 + b2_0 * uf0 + b2_1 * ur0 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(t4_0 * z0 + t4_1 * z1 + t4_2 * z2 + t4_3 * z3 + t4_4 * z4 + t4_5 * z5 + t4_6 * z6 + t4_7 * z7 + t4_8 * z8 + t4_9 * z9 + t4_10 * z10 + t4_11 * z11 + b4_0 * uf0 + b4_1 * ur0 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t8_0 * z0 + t8_1 * z1 + t8_2 * z2 + t8_3 * z3 + t8_4 * z4 + t8_5 * z5 + t8_6 * z6 + t8_7 * z7 + t8_8 * z8 + t8_9 * z9 + t8_10 * z10 + t8_11 * z11 + b8_0 * uf0 + b8_1 * ur0) * inv_v - (t3_0 * z0 + t3_1 * z1 + t3_2 * z2 + t3_3 * z3 + t3_4 * z4 + t3_5 * z5 + t3_6 * z6 + t3_7 * z7 + t3_8 * z8 + t3_9 * z9 + t3_10 * z10 + t3_11 * z11 + b3_0 * uf0 + b3_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((t10_0 * z0 + t10_1 * z1 + t10_2 * z2 + t10_3 * z3 + t10_4 * z4 + t10_5 * z5 + t10_6 * z6 + t10_7 * z7 + t10_8 * z8 + t10_9 * z9 + t10_10 * z10 + t10_11 * z11 + b10_0 * uf0 + b10_1 * ur0) * inv_v - (t5_0 * z0 + t5_1 * z1 + t5_2 * z2 + t5_3 * z3 + t5_4 * z4 + t5_5 * z5 + t5_6 * z6 + t5_7 * z7 + t5_8 * z8 + t5_9 * z9 + t5_10 * z10 + t5_11 * z11 + b5_0 * uf0 + b5_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]
            y0 = c0_0 * z0 + c0_1 * z1 + c0_2 * z2 + c0_3 * z3 + c0_4 * z4 + c0_5 * z5 + c0_6 * z6 + c0_7 * z7 + c0_8 * z8 + c0_9 * z9 + c0_10 * z10 + c0_11 * z11 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * z0 + c1_1 * z1 + c1_2 * z2 + c1_3 * z3 + c1_4 * z4 + c1_5 * z5 + c1_6 * z6 + c1_7 * z7 + c1_8 * z8 + c1_9 * z9 + c1_10 * z10 + c1_11 * z11 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * z0 + c2_1 * z1 + c2_2 * z2 + c2_3 * z3 + c2_4 * z4 + c2_5 * z5 + c2_6 * z6 + c2_7 * z7 + c2_8 * z8 + c2_9 * z9 + c2_10 * z10 + c2_11 * z11 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * z0 + p0_1 * z1 + a0_0 * uf0 + a0_1 * ur0
            xs[1, l] = p1_0 * z0 + p1_1 * z1 + a1_0 * uf0 + a1_1 * ur0
            xs[2, l] = p2_0 * z2 + p2_1 * z3 + a2_0 * uf0 + a2_1 * ur0
            xs[3, l] = p3_0 * z2 + p3_1 * z3 + a3_0 * uf0 + a3_1 * ur0
            xs[4, l] = p4_0 * z4 + p4_1 * z5 + a4_0 * uf0 + a4_1 * ur0
            xs[5, l] = p5_0 * z4 + p5_1 * z5 + a5_0 * uf0 + a5_1 * ur0
            xs[6, l] = p6_0 * z6 + p6_1 * z7 + a6_0 * uf0 + a6_1 * ur0
            xs[7, l] = p7_0 * z6 + p7_1 * z7 + a7_0 * uf0 + a7_1 * ur0
            xs[8, l] = p8_0 * z8 + p8_1 * z9 + a8_0 * uf0 + a8_1 * ur0
            xs[9, l] = p9_0 * z8 + p9_1 * z9 + a9_0 * uf0 + a9_1 * ur0
            xs[10, l] = p10_0 * z10 + p10_1 * z11 + a10_0 * uf0 + a10_1 * ur0
            xs[11, l] = p11_0 * z10 + p11_1 * z11 + a11_0 * uf0 + a11_1 * ur0
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    _modal_to_x(ws, xs, t, g1, eta[n_steps + n_a, l0:l0 + LANES], eta[n_steps, l0:l0 + LANES])
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = ws[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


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
                           sumsq, vmax, want_out, want_states, want_vmax, inv_v)


# ------------------------------------------------------------------------------
# classical RK4 of x' = A x + B u with A = [[0, I], [ka, ca]], B = [[0], [bv]]
# ------------------------------------------------------------------------------
@njit(**_JIT)
def _rk4_block(blk, x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`rk4_chunk`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ys = np.empty((3, LANES))
    sq = np.zeros((3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    k0_0 = ka[0, 0]; k0_1 = ka[0, 1]; k0_2 = ka[0, 2]; k0_3 = ka[0, 3]; k0_4 = ka[0, 4]; k0_5 = ka[0, 5]
    k1_0 = ka[1, 0]; k1_1 = ka[1, 1]; k1_2 = ka[1, 2]; k1_3 = ka[1, 3]; k1_4 = ka[1, 4]; k1_5 = ka[1, 5]
    k2_0 = ka[2, 0]; k2_1 = ka[2, 1]; k2_2 = ka[2, 2]; k2_3 = ka[2, 3]; k2_4 = ka[2, 4]; k2_5 = ka[2, 5]
    k3_0 = ka[3, 0]; k3_1 = ka[3, 1]; k3_2 = ka[3, 2]; k3_3 = ka[3, 3]; k3_4 = ka[3, 4]; k3_5 = ka[3, 5]
    k4_0 = ka[4, 0]; k4_1 = ka[4, 1]; k4_2 = ka[4, 2]; k4_3 = ka[4, 3]; k4_4 = ka[4, 4]; k4_5 = ka[4, 5]
    k5_0 = ka[5, 0]; k5_1 = ka[5, 1]; k5_2 = ka[5, 2]; k5_3 = ka[5, 3]; k5_4 = ka[5, 4]; k5_5 = ka[5, 5]
    v0_0 = ca[0, 0]; v0_1 = ca[0, 1]; v0_2 = ca[0, 2]; v0_3 = ca[0, 3]; v0_4 = ca[0, 4]; v0_5 = ca[0, 5]
    v1_0 = ca[1, 0]; v1_1 = ca[1, 1]; v1_2 = ca[1, 2]; v1_3 = ca[1, 3]; v1_4 = ca[1, 4]; v1_5 = ca[1, 5]
    v2_0 = ca[2, 0]; v2_1 = ca[2, 1]; v2_2 = ca[2, 2]; v2_3 = ca[2, 3]; v2_4 = ca[2, 4]; v2_5 = ca[2, 5]
    v3_0 = ca[3, 0]; v3_1 = ca[3, 1]; v3_2 = ca[3, 2]; v3_3 = ca[3, 3]; v3_4 = ca[3, 4]; v3_5 = ca[3, 5]
    v4_0 = ca[4, 0]; v4_1 = ca[4, 1]; v4_2 = ca[4, 2]; v4_3 = ca[4, 3]; v4_4 = ca[4, 4]; v4_5 = ca[4, 5]
    v5_0 = ca[5, 0]; v5_1 = ca[5, 1]; v5_2 = ca[5, 2]; v5_3 = ca[5, 3]; v5_4 = ca[5, 4]; v5_5 = ca[5, 5]
    b0_0 = bv[0, 0]; b0_1 = bv[0, 1]
    b1_0 = bv[1, 0]; b1_1 = bv[1, 1]
    b2_0 = bv[2, 0]; b2_1 = bv[2, 1]
    b3_0 = bv[3, 0]; b3_1 = bv[3, 1]
    b4_0 = bv[4, 0]; b4_1 = bv[4, 1]
    b5_0 = bv[5, 0]; b5_1 = bv[5, 1]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]
    d0_0 = d[0, 0]; d0_1 = d[0, 1]
    d1_0 = d[1, 0]; d1_1 = d[1, 1]
    d2_0 = d[2, 0]; d2_1 = d[2, 1]
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        ef0 = eta[2 * k + n_a, l0:l0 + LANES]
        er0 = eta[2 * k, l0:l0 + LANES]
        efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]
        erh = eta[2 * k + 1, l0:l0 + LANES]
        ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]
        er1 = eta[2 * k + 2, l0:l0 + LANES]
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        for l in range(LANES):
            q0 = xs[0, l]; q1 = xs[1, l]; q2 = xs[2, l]; q3 = xs[3, l]; q4 = xs[4, l]; q5 = xs[5, l]
            v0 = xs[6, l]; v1 = xs[7, l]; v2 = xs[8, l]; v3 = xs[9, l]; v4 = xs[10, l]; v5 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]
            if want_vmax:
                dv = abs(q2 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(q4 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((v2) * inv_v - (q3))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((v4) * inv_v - (q5))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
            y0 = c0_0 * q0 + c0_1 * q1 + c0_2 * q2 + c0_3 * q3 + c0_4 * q4 + c0_5 * q5 + c0_6 * v0 + c0_7 * v1 + c0_8 * v2 + c0_9 * v3 + c0_10 * v4 + c0_11 * v5 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * q0 + c1_1 * q1 + c1_2 * q2 + c1_3 * q3 + c1_4 * q4 + c1_5 * q5 + c1_6 * v0 + c1_7 * v1 + c1_8 * v2 + c1_9 * v3 + c1_10 * v4 + c1_11 * v5 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * q0 + c2_1 * q1 + c2_2 * q2 + c2_3 * q3 + c2_4 * q4 + c2_5 * q5 + c2_6 * v0 + c2_7 * v1 + c2_8 * v2 + c2_9 * v3 + c2_10 * v4 + c2_11 * v5 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            # stage 1
            a1_0 = k0_0 * q0 + k0_1 * q1 + k0_2 * q2 + k0_3 * q3 + k0_4 * q4 + k0_5 * q5 + v0_0 * v0 + v0_1 * v1 + v0_2 * v2 + v0_3 * v3 + v0_4 * v4 + v0_5 * v5 + b0_0 * uf0 + b0_1 * ur0
            a1_1 = k1_0 * q0 + k1_1 * q1 + k1_2 * q2 + k1_3 * q3 + k1_4 * q4 + k1_5 * q5 + v1_0 * v0 + v1_1 * v1 + v1_2 * v2 + v1_3 * v3 + v1_4 * v4 + v1_5 * v5 + b1_0 * uf0 + b1_1 * ur0
            a1_2 = k2_0 * q0 + k2_1 * q1 + k2_2 * q2 + k2_3 * q3 + k2_4 * q4 + k2_5 * q5 + v2_0 * v0 + v2_1 * v1 + v2_2 * v2 + v2_3 * v3 + v2_4 * v4 + v2_5 * v5 + b2_0 * uf0 + b2_1 * ur0
            a1_3 = k3_0 * q0 + k3_1 * q1 + k3_2 * q2 + k3_3 * q3 + k3_4 * q4 + k3_5 * q5 + v3_0 * v0 + v3_1 * v1 + v3_2 * v2 + v3_3 * v3 + v3_4 * v4 + v3_5 * v5 + b3_0 * uf0 + b3_1 * ur0
            a1_4 = k4_0 * q0 + k4_1 * q1 + k4_2 * q2 + k4_3 * q3 + k4_4 * q4 + k4_5 * q5 + v4_0 * v0 + v4_1 * v1 + v4_2 * v2 + v4_3 * v3 + v4_4 * v4 + v4_5 * v5 + b4_0 * uf0 + b4_1 * ur0
            a1_5 = k5_0 * q0 + k5_1 * q1 + k5_2 * q2 + k5_3 * q3 + k5_4 * q4 + k5_5 * q5 + v5_0 * v0 + v5_1 * v1 + v5_2 * v2 + v5_3 * v3 + v5_4 * v4 + v5_5 * v5 + b5_0 * uf0 + b5_1 * ur0
            # stage 2 at x + h/2 k1
            Q2_0 = q0 + h2 * v0; V2_0 = v0 + h2 * a1_0
            Q2_1 = q1 + h2 * v1; V2_1 = v1 + h2 * a1_1
            Q2_2 = q2 + h2 * v2; V2_2 = v2 + h2 * a1_2
            Q2_3 = q3 + h2 * v3; V2_3 = v3 + h2 * a1_3
            Q2_4 = q4 + h2 * v4; V2_4 = v4 + h2 * a1_4
            Q2_5 = q5 + h2 * v5; V2_5 = v5 + h2 * a1_5
            a2_0 = k0_0 * Q2_0 + k0_1 * Q2_1 + k0_2 * Q2_2 + k0_3 * Q2_3 + k0_4 * Q2_4 + k0_5 * Q2_5 + v0_0 * V2_0 + v0_1 * V2_1 + v0_2 * V2_2 + v0_3 * V2_3 + v0_4 * V2_4 + v0_5 * V2_5 + b0_0 * ufh + b0_1 * urh
            a2_1 = k1_0 * Q2_0 + k1_1 * Q2_1 + k1_2 * Q2_2 + k1_3 * Q2_3 + k1_4 * Q2_4 + k1_5 * Q2_5 + v1_0 * V2_0 + v1_1 * V2_1 + v1_2 * V2_2 + v1_3 * V2_3 + v1_4 * V2_4 + v1_5 * V2_5 + b1_0 * ufh + b1_1 * urh
            a2_2 = k2_0 * Q2_0 + k2_1 * Q2_1 + k2_2 * Q2_2 + k2_3 * Q2_3 + k2_4 * Q2_4 + k2_5 * Q2_5 + v2_0 * V2_0 + v2_1 * V2_1 + v2_2 * V2_2 + v2_3 * V2_3 + v2_4 * V2_4 + v2_5 * V2_5 + b2_0 * ufh + b2_1 * urh
            a2_3 = k3_0 * Q2_0 + k3_1 * Q2_1 + k3_2 * Q2_2 + k3_3 * Q2_3 + k3_4 * Q2_4 + k3_5 * Q2_5 + v3_0 * V2_0 + v3_1 * V2_1 + v3_2 * V2_2 + v3_3 * V2_3 + v3_4 * V2_4 + v3_5 * V2_5 + b3_0 * ufh + b3_1 * urh
            a2_4 = k4_0 * Q2_0 + k4_1 * Q2_1 + k4_2 * Q2_2 + k4_3 * Q2_3 + k4_4 * Q2_4 + k4_5 * Q2_5 + v4_0 * V2_0 + v4_1 * V2_1 + v4_2 * V2_2 + v4_3 * V2_3 + v4_4 * V2_4 + v4_5 * V2_5 + b4_0 * ufh + b4_1 * urh
            a2_5 = k5_0 * Q2_0 + k5_1 * Q2_1 + k5_2 * Q2_2 + k5_3 * Q2_3 + k5_4 * Q2_4 + k5_5 * Q2_5 + v5_0 * V2_0 + v5_1 * V2_1 + v5_2 * V2_2 + v5_3 * V2_3 + v5_4 * V2_4 + v5_5 * V2_5 + b5_0 * ufh + b5_1 * urh
            # stage 3 at x + h/2 k2
            Q3_0 = q0 + h2 * V2_0; V3_0 = v0 + h2 * a2_0
            Q3_1 = q1 + h2 * V2_1; V3_1 = v1 + h2 * a2_1
            Q3_2 = q2 + h2 * V2_2; V3_2 = v2 + h2 * a2_2
            Q3_3 = q3 + h2 * V2_3; V3_3 = v3 + h2 * a2_3
            Q3_4 = q4 + h2 * V2_4; V3_4 = v4 + h2 * a2_4
            Q3_5 = q5 + h2 * V2_5; V3_5 = v5 + h2 * a2_5
            a3_0 = k0_0 * Q3_0 + k0_1 * Q3_1 + k0_2 * Q3_2 + k0_3 * Q3_3 + k0_4 * Q3_4 + k0_5 * Q3_5 + v0_0 * V3_0 + v0_1 * V3_1 + v0_2 * V3_2 + v0_3 * V3_3 + v0_4 * V3_4 + v0_5 * V3_5 + b0_0 * ufh + b0_1 * urh
            a3_1 = k1_0 * Q3_0 + k1_1 * Q3_1 + k1_2 * Q3_2 + k1_3 * Q3_3 + k1_4 * Q3_4 + k1_5 * Q3_5 + v1_0 * V3_0 + v1_1 * V3_1 + v1_2 * V3_2 + v1_3 * V3_3 + v1_4 * V3_4 + v1_5 * V3_5 + b1_0 * ufh + b1_1 * urh
            a3_2 = k2_0 * Q3_0 + k2_1 * Q3_1 + k2_2 * Q3_2 + k2_3 * Q3_3 + k2_4 * Q3_4 + k2_5 * Q3_5 + v2_0 * V3_0 + v2_1 * V3_1 + v2_2 * V3_2 + v2_3 * V3_3 + v2_4 * V3_4 + v2_5 * V3_5 + b2_0 * ufh + b2_1 * urh
            a3_3 = k3_0 * Q3_0 + k3_1 * Q3_1 + k3_2 * Q3_2 + k3_3 * Q3_3 + k3_4 * Q3_4 + k3_5 * Q3_5 + v3_0 * V3_0 + v3_1 * V3_1 + v3_2 * V3_2 + v3_3 * V3_3 + v3_4 * V3_4 + v3_5 * V3_5 + b3_0 * ufh + b3_1 * urh
            a3_4 = k4_0 * Q3_0 + k4_1 * Q3_1 + k4_2 * Q3_2 + k4_3 * Q3_3 + k4_4 * Q3_4 + k4_5 * Q3_5 + v4_0 * V3_0 + v4_1 * V3_1 + v4_2 * V3_2 + v4_3 * V3_3 + v4_4 * V3_4 + v4_5 * V3_5 + b4_0 * ufh + b4_1 * urh
            a3_5 = k5_0 * Q3_0 + k5_1 * Q3_1 + k5_2 * Q3_2 + k5_3 * Q3_3 + k5_4 * Q3_4 + k5_5 * Q3_5 + v5_0 * V3_0 + v5_1 * V3_1 + v5_2 * V3_2 + v5_3 * V3_3 + v5_4 * V3_4 + v5_5 * V3_5 + b5_0 * ufh + b5_1 * urh
            # stage 4 at x + h k3
            Q4_0 = q0 + h * V3_0; V4_0 = v0 + h * a3_0
            Q4_1 = q1 + h * V3_1; V4_1 = v1 + h * a3_1
            Q4_2 = q2 + h * V3_2; V4_2 = v2 + h * a3_2
            Q4_3 = q3 + h * V3_3; V4_3 = v3 + h * a3_3
            Q4_4 = q4 + h * V3_4; V4_4 = v4 + h * a3_4
            Q4_5 = q5 + h * V3_5; V4_5 = v5 + h * a3_5
            a4_0 = k0_0 * Q4_0 + k0_1 * Q4_1 + k0_2 * Q4_2 + k0_3 * Q4_3 + k0_4 * Q4_4 + k0_5 * Q4_5 + v0_0 * V4_0 + v0_1 * V4_1 + v0_2 * V4_2 + v0_3 * V4_3 + v0_4 * V4_4 + v0_5 * V4_5 + b0_0 * uf1 + b0_1 * ur1
            a4_1 = k1_0 * Q4_0 + k1_1 * Q4_1 + k1_2 * Q4_2 + k1_3 * Q4_3 + k1_4 * Q4_4 + k1_5 * Q4_5 + v1_0 * V4_0 + v1_1 * V4_1 + v1_2 * V4_2 + v1_3 * V4_3 + v1_4 * V4_4 + v1_5 * V4_5 + b1_0 * uf1 + b1_1 * ur1
            a4_2 = k2_0 * Q4_0 + k2_1 * Q4_1 + k2_2 * Q4_2 + k2_3 * Q4_3 + k2_4 * Q4_4 + k2_5 * Q4_5 + v2_0 * V4_0 + v2_1 * V4_1 + v2_2 * V4_2 + v2_3 * V4_3 + v2_4 * V4_4 + v2_5 * V4_5 + b2_0 * uf1 + b2_1 * ur1
            a4_3 = k3_0 * Q4_0 + k3_1 * Q4_1 + k3_2 * Q4_2 + k3_3 * Q4_3 + k3_4 * Q4_4 + k3_5 * Q4_5 + v3_0 * V4_0 + v3_1 * V4_1 + v3_2 * V4_2 + v3_3 * V4_3 + v3_4 * V4_4 + v3_5 * V4_5 + b3_0 * uf1 + b3_1 * ur1
            a4_4 = k4_0 * Q4_0 + k4_1 * Q4_1 + k4_2 * Q4_2 + k4_3 * Q4_3 + k4_4 * Q4_4 + k4_5 * Q4_5 + v4_0 * V4_0 + v4_1 * V4_1 + v4_2 * V4_2 + v4_3 * V4_3 + v4_4 * V4_4 + v4_5 * V4_5 + b4_0 * uf1 + b4_1 * ur1
            a4_5 = k5_0 * Q4_0 + k5_1 * Q4_1 + k5_2 * Q4_2 + k5_3 * Q4_3 + k5_4 * Q4_4 + k5_5 * Q4_5 + v5_0 * V4_0 + v5_1 * V4_1 + v5_2 * V4_2 + v5_3 * V4_3 + v5_4 * V4_4 + v5_5 * V4_5 + b5_0 * uf1 + b5_1 * ur1
            # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
            xs[0, l] = q0 + h6 * (v0 + 2.0 * V2_0 + 2.0 * V3_0 + V4_0)
            xs[1, l] = q1 + h6 * (v1 + 2.0 * V2_1 + 2.0 * V3_1 + V4_1)
            xs[2, l] = q2 + h6 * (v2 + 2.0 * V2_2 + 2.0 * V3_2 + V4_2)
            xs[3, l] = q3 + h6 * (v3 + 2.0 * V2_3 + 2.0 * V3_3 + V4_3)
            xs[4, l] = q4 + h6 * (v4 + 2.0 * V2_4 + 2.0 * V3_4 + V4_4)
            xs[5, l] = q5 + h6 * (v5 + 2.0 * V2_5 + 2.0 * V3_5 + V4_5)
            xs[6, l] = v0 + h6 * (a1_0 + 2.0 * a2_0 + 2.0 * a3_0 + a4_0)
            xs[7, l] = v1 + h6 * (a1_1 + 2.0 * a2_1 + 2.0 * a3_1 + a4_1)
            xs[8, l] = v2 + h6 * (a1_2 + 2.0 * a2_2 + 2.0 * a3_2 + a4_2)
            xs[9, l] = v3 + h6 * (a1_3 + 2.0 * a2_3 + 2.0 * a3_3 + a4_3)
            xs[10, l] = v4 + h6 * (a1_4 + 2.0 * a2_4 + 2.0 * a3_4 + a4_4)
            xs[11, l] = v5 + h6 * (a1_5 + 2.0 * a2_5 + 2.0 * a3_5 + a4_5)
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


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
                   want_out, want_states, want_vmax, inv_v)


# ------------------------------------------------------------------------------
# the same kernels for more than OUTPUT_GROUP outputs (compiled only when a run asks for them)
# ------------------------------------------------------------------------------
@njit(**_JIT)
def _exact_block_wide(blk, x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`exact_chunk_wide`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ng = c.shape[0] // 3  # groups of 3 (the rows are padded)
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    p0_0 = phi[0, 0]; p0_1 = phi[0, 1]; p0_2 = phi[0, 2]; p0_3 = phi[0, 3]; p0_4 = phi[0, 4]; p0_5 = phi[0, 5]; p0_6 = phi[0, 6]; p0_7 = phi[0, 7]; p0_8 = phi[0, 8]; p0_9 = phi[0, 9]; p0_10 = phi[0, 10]; p0_11 = phi[0, 11]
    p1_0 = phi[1, 0]; p1_1 = phi[1, 1]; p1_2 = phi[1, 2]; p1_3 = phi[1, 3]; p1_4 = phi[1, 4]; p1_5 = phi[1, 5]; p1_6 = phi[1, 6]; p1_7 = phi[1, 7]; p1_8 = phi[1, 8]; p1_9 = phi[1, 9]; p1_10 = phi[1, 10]; p1_11 = phi[1, 11]
    p2_0 = phi[2, 0]; p2_1 = phi[2, 1]; p2_2 = phi[2, 2]; p2_3 = phi[2, 3]; p2_4 = phi[2, 4]; p2_5 = phi[2, 5]; p2_6 = phi[2, 6]; p2_7 = phi[2, 7]; p2_8 = phi[2, 8]; p2_9 = phi[2, 9]; p2_10 = phi[2, 10]; p2_11 = phi[2, 11]
    p3_0 = phi[3, 0]; p3_1 = phi[3, 1]; p3_2 = phi[3, 2]; p3_3 = phi[3, 3]; p3_4 = phi[3, 4]; p3_5 = phi[3, 5]; p3_6 = phi[3, 6]; p3_7 = phi[3, 7]; p3_8 = phi[3, 8]; p3_9 = phi[3, 9]; p3_10 = phi[3, 10]; p3_11 = phi[3, 11]
    p4_0 = phi[4, 0]; p4_1 = phi[4, 1]; p4_2 = phi[4, 2]; p4_3 = phi[4, 3]; p4_4 = phi[4, 4]; p4_5 = phi[4, 5]; p4_6 = phi[4, 6]; p4_7 = phi[4, 7]; p4_8 = phi[4, 8]; p4_9 = phi[4, 9]; p4_10 = phi[4, 10]; p4_11 = phi[4, 11]
    p5_0 = phi[5, 0]; p5_1 = phi[5, 1]; p5_2 = phi[5, 2]; p5_3 = phi[5, 3]; p5_4 = phi[5, 4]; p5_5 = phi[5, 5]; p5_6 = phi[5, 6]; p5_7 = phi[5, 7]; p5_8 = phi[5, 8]; p5_9 = phi[5, 9]; p5_10 = phi[5, 10]; p5_11 = phi[5, 11]
    p6_0 = phi[6, 0]; p6_1 = phi[6, 1]; p6_2 = phi[6, 2]; p6_3 = phi[6, 3]; p6_4 = phi[6, 4]; p6_5 = phi[6, 5]; p6_6 = phi[6, 6]; p6_7 = phi[6, 7]; p6_8 = phi[6, 8]; p6_9 = phi[6, 9]; p6_10 = phi[6, 10]; p6_11 = phi[6, 11]
    p7_0 = phi[7, 0]; p7_1 = phi[7, 1]; p7_2 = phi[7, 2]; p7_3 = phi[7, 3]; p7_4 = phi[7, 4]; p7_5 = phi[7, 5]; p7_6 = phi[7, 6]; p7_7 = phi[7, 7]; p7_8 = phi[7, 8]; p7_9 = phi[7, 9]; p7_10 = phi[7, 10]; p7_11 = phi[7, 11]
    p8_0 = phi[8, 0]; p8_1 = phi[8, 1]; p8_2 = phi[8, 2]; p8_3 = phi[8, 3]; p8_4 = phi[8, 4]; p8_5 = phi[8, 5]; p8_6 = phi[8, 6]; p8_7 = phi[8, 7]; p8_8 = phi[8, 8]; p8_9 = phi[8, 9]; p8_10 = phi[8, 10]; p8_11 = phi[8, 11]
    p9_0 = phi[9, 0]; p9_1 = phi[9, 1]; p9_2 = phi[9, 2]; p9_3 = phi[9, 3]; p9_4 = phi[9, 4]; p9_5 = phi[9, 5]; p9_6 = phi[9, 6]; p9_7 = phi[9, 7]; p9_8 = phi[9, 8]; p9_9 = phi[9, 9]; p9_10 = phi[9, 10]; p9_11 = phi[9, 11]
    p10_0 = phi[10, 0]; p10_1 = phi[10, 1]; p10_2 = phi[10, 2]; p10_3 = phi[10, 3]; p10_4 = phi[10, 4]; p10_5 = phi[10, 5]; p10_6 = phi[10, 6]; p10_7 = phi[10, 7]; p10_8 = phi[10, 8]; p10_9 = phi[10, 9]; p10_10 = phi[10, 10]; p10_11 = phi[10, 11]
    p11_0 = phi[11, 0]; p11_1 = phi[11, 1]; p11_2 = phi[11, 2]; p11_3 = phi[11, 3]; p11_4 = phi[11, 4]; p11_5 = phi[11, 5]; p11_6 = phi[11, 6]; p11_7 = phi[11, 7]; p11_8 = phi[11, 8]; p11_9 = phi[11, 9]; p11_10 = phi[11, 10]; p11_11 = phi[11, 11]
    a0_0 = gw[0, 0]; a0_1 = gw[0, 1]
    a1_0 = gw[1, 0]; a1_1 = gw[1, 1]
    a2_0 = gw[2, 0]; a2_1 = gw[2, 1]
    a3_0 = gw[3, 0]; a3_1 = gw[3, 1]
    a4_0 = gw[4, 0]; a4_1 = gw[4, 1]
    a5_0 = gw[5, 0]; a5_1 = gw[5, 1]
    a6_0 = gw[6, 0]; a6_1 = gw[6, 1]
    a7_0 = gw[7, 0]; a7_1 = gw[7, 1]
    a8_0 = gw[8, 0]; a8_1 = gw[8, 1]
    a9_0 = gw[9, 0]; a9_1 = gw[9, 1]
    a10_0 = gw[10, 0]; a10_1 = gw[10, 1]
    a11_0 = gw[11, 0]; a11_1 = gw[11, 1]
    b0_0 = g1[0, 0]; b0_1 = g1[0, 1]
    b1_0 = g1[1, 0]; b1_1 = g1[1, 1]
    b2_0 = g1[2, 0]; b2_1 = g1[2, 1]
    b3_0 = g1[3, 0]; b3_1 = g1[3, 1]
    b4_0 = g1[4, 0]; b4_1 = g1[4, 1]
    b5_0 = g1[5, 0]; b5_1 = g1[5, 1]
    b6_0 = g1[6, 0]; b6_1 = g1[6, 1]
    b7_0 = g1[7, 0]; b7_1 = g1[7, 1]
    b8_0 = g1[8, 0]; b8_1 = g1[8, 1]
    b9_0 = g1[9, 0]; b9_1 = g1[9, 1]
    b10_0 = g1[10, 0]; b10_1 = g1[10, 1]
    b11_0 = g1[11, 0]; b11_1 = g1[11, 1]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]
    ef0 = eta[n_a, l0:l0 + LANES]
    er0 = eta[0, l0:l0 + LANES]
    for l in range(LANES):
        uf0 = ef0[l]; ur0 = er0[l]
        xs[0, l] = xs[0, l] - b0_0 * uf0 - b0_1 * ur0
        xs[1, l] = xs[1, l] - b1_0 * uf0 - b1_1 * ur0
        xs[2, l] = xs[2, l] - b2_0 * uf0 - b2_1 * ur0
        xs[3, l] = xs[3, l] - b3_0 * uf0 - b3_1 * ur0
        xs[4, l] = xs[4, l] - b4_0 * uf0 - b4_1 * ur0
        xs[5, l] = xs[5, l] - b5_0 * uf0 - b5_1 * ur0
        xs[6, l] = xs[6, l] - b6_0 * uf0 - b6_1 * ur0
        xs[7, l] = xs[7, l] - b7_0 * uf0 - b7_1 * ur0
        xs[8, l] = xs[8, l] - b8_0 * uf0 - b8_1 * ur0
        xs[9, l] = xs[9, l] - b9_0 * uf0 - b9_1 * ur0
        xs[10, l] = xs[10, l] - b10_0 * uf0 - b10_1 * ur0
        xs[11, l] = xs[11, l] - b11_0 * uf0 - b11_1 * ur0
    for k in range(n_steps):
        ef0 = eta[k + n_a, l0:l0 + LANES]
        er0 = eta[k, l0:l0 + LANES]
        if want_states:
            for l in range(LANES):
                uf0 = ef0[l]; ur0 = er0[l]
                states[k, 0, l0 + l] = xs[0, l] + b0_0 * uf0 + b0_1 * ur0
                states[k, 1, l0 + l] = xs[1, l] + b1_0 * uf0 + b1_1 * ur0
                states[k, 2, l0 + l] = xs[2, l] + b2_0 * uf0 + b2_1 * ur0
                states[k, 3, l0 + l] = xs[3, l] + b3_0 * uf0 + b3_1 * ur0
                states[k, 4, l0 + l] = xs[4, l] + b4_0 * uf0 + b4_1 * ur0
                states[k, 5, l0 + l] = xs[5, l] + b5_0 * uf0 + b5_1 * ur0
                states[k, 6, l0 + l] = xs[6, l] + b6_0 * uf0 + b6_1 * ur0
                states[k, 7, l0 + l] = xs[7, l] + b7_0 * uf0 + b7_1 * ur0
                states[k, 8, l0 + l] = xs[8, l] + b8_0 * uf0 + b8_1 * ur0
                states[k, 9, l0 + l] = xs[9, l] + b9_0 * uf0 + b9_1 * ur0
                states[k, 10, l0 + l] = xs[10, l] + b10_0 * uf0 + b10_1 * ur0
                states[k, 11, l0 + l] = xs[11, l] + b11_0 * uf0 + b11_1 * ur0
        for g in range(1, ng):
            r0 = 3 * g
            e0_0 = c[r0 + 0, 0]; e0_1 = c[r0 + 0, 1]; e0_2 = c[r0 + 0, 2]; e0_3 = c[r0 + 0, 3]; e0_4 = c[r0 + 0, 4]; e0_5 = c[r0 + 0, 5]; e0_6 = c[r0 + 0, 6]; e0_7 = c[r0 + 0, 7]; e0_8 = c[r0 + 0, 8]; e0_9 = c[r0 + 0, 9]; e0_10 = c[r0 + 0, 10]; e0_11 = c[r0 + 0, 11]
            f0_0 = dw[r0 + 0, 0]; f0_1 = dw[r0 + 0, 1]
            e1_0 = c[r0 + 1, 0]; e1_1 = c[r0 + 1, 1]; e1_2 = c[r0 + 1, 2]; e1_3 = c[r0 + 1, 3]; e1_4 = c[r0 + 1, 4]; e1_5 = c[r0 + 1, 5]; e1_6 = c[r0 + 1, 6]; e1_7 = c[r0 + 1, 7]; e1_8 = c[r0 + 1, 8]; e1_9 = c[r0 + 1, 9]; e1_10 = c[r0 + 1, 10]; e1_11 = c[r0 + 1, 11]
            f1_0 = dw[r0 + 1, 0]; f1_1 = dw[r0 + 1, 1]
            e2_0 = c[r0 + 2, 0]; e2_1 = c[r0 + 2, 1]; e2_2 = c[r0 + 2, 2]; e2_3 = c[r0 + 2, 3]; e2_4 = c[r0 + 2, 4]; e2_5 = c[r0 + 2, 5]; e2_6 = c[r0 + 2, 6]; e2_7 = c[r0 + 2, 7]; e2_8 = c[r0 + 2, 8]; e2_9 = c[r0 + 2, 9]; e2_10 = c[r0 + 2, 10]; e2_11 = c[r0 + 2, 11]
            f2_0 = dw[r0 + 2, 0]; f2_1 = dw[r0 + 2, 1]
            for l in range(LANES):
                s0 = xs[0, l]; s1 = xs[1, l]; s2 = xs[2, l]; s3 = xs[3, l]; s4 = xs[4, l]; s5 = xs[5, l]; s6 = xs[6, l]; s7 = xs[7, l]; s8 = xs[8, l]; s9 = xs[9, l]; s10 = xs[10, l]; s11 = xs[11, l]
                v0 = ef0[l]; v1 = er0[l]
                o0 = e0_0 * s0 + e0_1 * s1 + e0_2 * s2 + e0_3 * s3 + e0_4 * s4 + e0_5 * s5 + e0_6 * s6 + e0_7 * s7 + e0_8 * s8 + e0_9 * s9 + e0_10 * s10 + e0_11 * s11 + f0_0 * v0 + f0_1 * v1
                o1 = e1_0 * s0 + e1_1 * s1 + e1_2 * s2 + e1_3 * s3 + e1_4 * s4 + e1_5 * s5 + e1_6 * s6 + e1_7 * s7 + e1_8 * s8 + e1_9 * s9 + e1_10 * s10 + e1_11 * s11 + f1_0 * v0 + f1_1 * v1
                o2 = e2_0 * s0 + e2_1 * s1 + e2_2 * s2 + e2_3 * s3 + e2_4 * s4 + e2_5 * s5 + e2_6 * s6 + e2_7 * s7 + e2_8 * s8 + e2_9 * s9 + e2_10 * s10 + e2_11 * s11 + f2_0 * v0 + f2_1 * v1
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        if want_vmax:
            for l in range(LANES):
                x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x8 = xs[8, l]; x10 = xs[10, l]
                uf0 = ef0[l]; ur0 = er0[l]
                dv = abs(x2 + b2_0 * uf0 + b2_1 * ur0 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(x4 + b4_0 * uf0 + b4_1 * ur0 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((x8 + b8_0 * uf0 + b8_1 * ur0) * inv_v - (x3 + b3_0 * uf0 + b3_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((x10 + b10_0 * uf0 + b10_1 * ur0) * inv_v - (x5 + b5_0 * uf0 + b5_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]
            y0 = c0_0 * x0 + c0_1 * x1 + c0_2 * x2 + c0_3 * x3 + c0_4 * x4 + c0_5 * x5 + c0_6 * x6 + c0_7 * x7 + c0_8 * x8 + c0_9 * x9 + c0_10 * x10 + c0_11 * x11 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * x0 + c1_1 * x1 + c1_2 * x2 + c1_3 * x3 + c1_4 * x4 + c1_5 * x5 + c1_6 * x6 + c1_7 * x7 + c1_8 * x8 + c1_9 * x9 + c1_10 * x10 + c1_11 * x11 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * x0 + c2_1 * x1 + c2_2 * x2 + c2_3 * x3 + c2_4 * x4 + c2_5 * x5 + c2_6 * x6 + c2_7 * x7 + c2_8 * x8 + c2_9 * x9 + c2_10 * x10 + c2_11 * x11 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * x0 + p0_1 * x1 + p0_2 * x2 + p0_3 * x3 + p0_4 * x4 + p0_5 * x5 + p0_6 * x6 + p0_7 * x7 + p0_8 * x8 + p0_9 * x9 + p0_10 * x10 + p0_11 * x11 + a0_0 * uf0 + a0_1 * ur0
            xs[1, l] = p1_0 * x0 + p1_1 * x1 + p1_2 * x2 + p1_3 * x3 + p1_4 * x4 + p1_5 * x5 + p1_6 * x6 + p1_7 * x7 + p1_8 * x8 + p1_9 * x9 + p1_10 * x10 + p1_11 * x11 + a1_0 * uf0 + a1_1 * ur0
            xs[2, l] = p2_0 * x0 + p2_1 * x1 + p2_2 * x2 + p2_3 * x3 + p2_4 * x4 + p2_5 * x5 + p2_6 * x6 + p2_7 * x7 + p2_8 * x8 + p2_9 * x9 + p2_10 * x10 + p2_11 * x11 + a2_0 * uf0 + a2_1 * ur0
            xs[3, l] = p3_0 * x0 + p3_1 * x1 + p3_2 * x2 + p3_3 * x3 + p3_4 * x4 + p3_5 * x5 + p3_6 * x6 + p3_7 * x7 + p3_8 * x8 + p3_9 * x9 + p3_10 * x10 + p3_11 * x11 + a3_0 * uf0 + a3_1 * ur0
            xs[4, l] = p4_0 * x0 + p4_1 * x1 + p4_2 * x2 + p4_3 * x3 + p4_4 * x4 + p4_5 * x5 + p4_6 * x6 + p4_7 * x7 + p4_8 * x8 + p4_9 * x9 + p4_10 * x10 + p4_11 * x11 + a4_0 * uf0 + a4_1 * ur0
            xs[5, l] = p5_0 * x0 + p5_1 * x1 + p5_2 * x2 + p5_3 * x3 + p5_4 * x4 + p5_5 * x5 + p5_6 * x6 + p5_7 * x7 + p5_8 * x8 + p5_9 * x9 + p5_10 * x10 + p5_11 * x11 + a5_0 * uf0 + a5_1 * ur0
            xs[6, l] = p6_0 * x0 + p6_1 * x1 + p6_2 * x2 + p6_3 * x3 + p6_4 * x4 + p6_5 * x5 + p6_6 * x6 + p6_7 * x7 + p6_8 * x8 + p6_9 * x9 + p6_10 * x10 + p6_11 * x11 + a6_0 * uf0 + a6_1 * ur0
            xs[7, l] = p7_0 * x0 + p7_1 * x1 + p7_2 * x2 + p7_3 * x3 + p7_4 * x4 + p7_5 * x5 + p7_6 * x6 + p7_7 * x7 + p7_8 * x8 + p7_9 * x9 + p7_10 * x10 + p7_11 * x11 + a7_0 * uf0 + a7_1 * ur0
            xs[8, l] = p8_0 * x0 + p8_1 * x1 + p8_2 * x2 + p8_3 * x3 + p8_4 * x4 + p8_5 * x5 + p8_6 * x6 + p8_7 * x7 + p8_8 * x8 + p8_9 * x9 + p8_10 * x10 + p8_11 * x11 + a8_0 * uf0 + a8_1 * ur0
            xs[9, l] = p9_0 * x0 + p9_1 * x1 + p9_2 * x2 + p9_3 * x3 + p9_4 * x4 + p9_5 * x5 + p9_6 * x6 + p9_7 * x7 + p9_8 * x8 + p9_9 * x9 + p9_10 * x10 + p9_11 * x11 + a9_0 * uf0 + a9_1 * ur0
            xs[10, l] = p10_0 * x0 + p10_1 * x1 + p10_2 * x2 + p10_3 * x3 + p10_4 * x4 + p10_5 * x5 + p10_6 * x6 + p10_7 * x7 + p10_8 * x8 + p10_9 * x9 + p10_10 * x10 + p10_11 * x11 + a10_0 * uf0 + a10_1 * ur0
            xs[11, l] = p11_0 * x0 + p11_1 * x1 + p11_2 * x2 + p11_3 * x3 + p11_4 * x4 + p11_5 * x5 + p11_6 * x6 + p11_7 * x7 + p11_8 * x8 + p11_9 * x9 + p11_10 * x10 + p11_11 * x11 + a11_0 * uf0 + a11_1 * ur0
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    ef0 = eta[n_steps + n_a, l0:l0 + LANES]
    er0 = eta[n_steps, l0:l0 + LANES]
    for l in range(LANES):
        uf0 = ef0[l]; ur0 = er0[l]
        xs[0, l] = xs[0, l] + b0_0 * uf0 + b0_1 * ur0
        xs[1, l] = xs[1, l] + b1_0 * uf0 + b1_1 * ur0
        xs[2, l] = xs[2, l] + b2_0 * uf0 + b2_1 * ur0
        xs[3, l] = xs[3, l] + b3_0 * uf0 + b3_1 * ur0
        xs[4, l] = xs[4, l] + b4_0 * uf0 + b4_1 * ur0
        xs[5, l] = xs[5, l] + b5_0 * uf0 + b5_1 * ur0
        xs[6, l] = xs[6, l] + b6_0 * uf0 + b6_1 * ur0
        xs[7, l] = xs[7, l] + b7_0 * uf0 + b7_1 * ur0
        xs[8, l] = xs[8, l] + b8_0 * uf0 + b8_1 * ur0
        xs[9, l] = xs[9, l] + b9_0 * uf0 + b9_1 * ur0
        xs[10, l] = xs[10, l] + b10_0 * uf0 + b10_1 * ur0
        xs[11, l] = xs[11, l] + b11_0 * uf0 + b11_1 * ur0
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def exact_chunk_wide(x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """:func:`exact_chunk` for more than 3 outputs (rows padded to a multiple of 3); compiled on first use."""
    for blk in prange(x.shape[1] // LANES):
        _exact_block_wide(np.int64(blk), x, eta, n_a, n_steps, phi, gw, g1, c, dw, d, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v)
@njit(**_JIT)
def _exact_modal_block_wide(blk, x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`exact_modal_chunk_wide`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ng = ct.shape[0] // 3  # groups of 3 (the rows are padded)
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    p0_0 = lam[0, 0]; p0_1 = lam[0, 1]
    p1_0 = lam[1, 0]; p1_1 = lam[1, 1]
    p2_0 = lam[2, 0]; p2_1 = lam[2, 1]
    p3_0 = lam[3, 0]; p3_1 = lam[3, 1]
    p4_0 = lam[4, 0]; p4_1 = lam[4, 1]
    p5_0 = lam[5, 0]; p5_1 = lam[5, 1]
    p6_0 = lam[6, 0]; p6_1 = lam[6, 1]
    p7_0 = lam[7, 0]; p7_1 = lam[7, 1]
    p8_0 = lam[8, 0]; p8_1 = lam[8, 1]
    p9_0 = lam[9, 0]; p9_1 = lam[9, 1]
    p10_0 = lam[10, 0]; p10_1 = lam[10, 1]
    p11_0 = lam[11, 0]; p11_1 = lam[11, 1]
    a0_0 = gz[0, 0]; a0_1 = gz[0, 1]
    a1_0 = gz[1, 0]; a1_1 = gz[1, 1]
    a2_0 = gz[2, 0]; a2_1 = gz[2, 1]
    a3_0 = gz[3, 0]; a3_1 = gz[3, 1]
    a4_0 = gz[4, 0]; a4_1 = gz[4, 1]
    a5_0 = gz[5, 0]; a5_1 = gz[5, 1]
    a6_0 = gz[6, 0]; a6_1 = gz[6, 1]
    a7_0 = gz[7, 0]; a7_1 = gz[7, 1]
    a8_0 = gz[8, 0]; a8_1 = gz[8, 1]
    a9_0 = gz[9, 0]; a9_1 = gz[9, 1]
    a10_0 = gz[10, 0]; a10_1 = gz[10, 1]
    a11_0 = gz[11, 0]; a11_1 = gz[11, 1]
    b0_0 = g1[0, 0]; b0_1 = g1[0, 1]
    b1_0 = g1[1, 0]; b1_1 = g1[1, 1]
    b2_0 = g1[2, 0]; b2_1 = g1[2, 1]
    b3_0 = g1[3, 0]; b3_1 = g1[3, 1]
    b4_0 = g1[4, 0]; b4_1 = g1[4, 1]
    b5_0 = g1[5, 0]; b5_1 = g1[5, 1]
    b6_0 = g1[6, 0]; b6_1 = g1[6, 1]
    b7_0 = g1[7, 0]; b7_1 = g1[7, 1]
    b8_0 = g1[8, 0]; b8_1 = g1[8, 1]
    b9_0 = g1[9, 0]; b9_1 = g1[9, 1]
    b10_0 = g1[10, 0]; b10_1 = g1[10, 1]
    b11_0 = g1[11, 0]; b11_1 = g1[11, 1]
    c0_0 = ct[0, 0]; c0_1 = ct[0, 1]; c0_2 = ct[0, 2]; c0_3 = ct[0, 3]; c0_4 = ct[0, 4]; c0_5 = ct[0, 5]; c0_6 = ct[0, 6]; c0_7 = ct[0, 7]; c0_8 = ct[0, 8]; c0_9 = ct[0, 9]; c0_10 = ct[0, 10]; c0_11 = ct[0, 11]
    c1_0 = ct[1, 0]; c1_1 = ct[1, 1]; c1_2 = ct[1, 2]; c1_3 = ct[1, 3]; c1_4 = ct[1, 4]; c1_5 = ct[1, 5]; c1_6 = ct[1, 6]; c1_7 = ct[1, 7]; c1_8 = ct[1, 8]; c1_9 = ct[1, 9]; c1_10 = ct[1, 10]; c1_11 = ct[1, 11]
    c2_0 = ct[2, 0]; c2_1 = ct[2, 1]; c2_2 = ct[2, 2]; c2_3 = ct[2, 3]; c2_4 = ct[2, 4]; c2_5 = ct[2, 5]; c2_6 = ct[2, 6]; c2_7 = ct[2, 7]; c2_8 = ct[2, 8]; c2_9 = ct[2, 9]; c2_10 = ct[2, 10]; c2_11 = ct[2, 11]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]
    t0_0 = t[0, 0]; t0_1 = t[0, 1]; t0_2 = t[0, 2]; t0_3 = t[0, 3]; t0_4 = t[0, 4]; t0_5 = t[0, 5]; t0_6 = t[0, 6]; t0_7 = t[0, 7]; t0_8 = t[0, 8]; t0_9 = t[0, 9]; t0_10 = t[0, 10]; t0_11 = t[0, 11]
    t1_0 = t[1, 0]; t1_1 = t[1, 1]; t1_2 = t[1, 2]; t1_3 = t[1, 3]; t1_4 = t[1, 4]; t1_5 = t[1, 5]; t1_6 = t[1, 6]; t1_7 = t[1, 7]; t1_8 = t[1, 8]; t1_9 = t[1, 9]; t1_10 = t[1, 10]; t1_11 = t[1, 11]
    t2_0 = t[2, 0]; t2_1 = t[2, 1]; t2_2 = t[2, 2]; t2_3 = t[2, 3]; t2_4 = t[2, 4]; t2_5 = t[2, 5]; t2_6 = t[2, 6]; t2_7 = t[2, 7]; t2_8 = t[2, 8]; t2_9 = t[2, 9]; t2_10 = t[2, 10]; t2_11 = t[2, 11]
    t3_0 = t[3, 0]; t3_1 = t[3, 1]; t3_2 = t[3, 2]; t3_3 = t[3, 3]; t3_4 = t[3, 4]; t3_5 = t[3, 5]; t3_6 = t[3, 6]; t3_7 = t[3, 7]; t3_8 = t[3, 8]; t3_9 = t[3, 9]; t3_10 = t[3, 10]; t3_11 = t[3, 11]
    t4_0 = t[4, 0]; t4_1 = t[4, 1]; t4_2 = t[4, 2]; t4_3 = t[4, 3]; t4_4 = t[4, 4]; t4_5 = t[4, 5]; t4_6 = t[4, 6]; t4_7 = t[4, 7]; t4_8 = t[4, 8]; t4_9 = t[4, 9]; t4_10 = t[4, 10]; t4_11 = t[4, 11]
    t5_0 = t[5, 0]; t5_1 = t[5, 1]; t5_2 = t[5, 2]; t5_3 = t[5, 3]; t5_4 = t[5, 4]; t5_5 = t[5, 5]; t5_6 = t[5, 6]; t5_7 = t[5, 7]; t5_8 = t[5, 8]; t5_9 = t[5, 9]; t5_10 = t[5, 10]; t5_11 = t[5, 11]
    t6_0 = t[6, 0]; t6_1 = t[6, 1]; t6_2 = t[6, 2]; t6_3 = t[6, 3]; t6_4 = t[6, 4]; t6_5 = t[6, 5]; t6_6 = t[6, 6]; t6_7 = t[6, 7]; t6_8 = t[6, 8]; t6_9 = t[6, 9]; t6_10 = t[6, 10]; t6_11 = t[6, 11]
    t7_0 = t[7, 0]; t7_1 = t[7, 1]; t7_2 = t[7, 2]; t7_3 = t[7, 3]; t7_4 = t[7, 4]; t7_5 = t[7, 5]; t7_6 = t[7, 6]; t7_7 = t[7, 7]; t7_8 = t[7, 8]; t7_9 = t[7, 9]; t7_10 = t[7, 10]; t7_11 = t[7, 11]
    t8_0 = t[8, 0]; t8_1 = t[8, 1]; t8_2 = t[8, 2]; t8_3 = t[8, 3]; t8_4 = t[8, 4]; t8_5 = t[8, 5]; t8_6 = t[8, 6]; t8_7 = t[8, 7]; t8_8 = t[8, 8]; t8_9 = t[8, 9]; t8_10 = t[8, 10]; t8_11 = t[8, 11]
    t9_0 = t[9, 0]; t9_1 = t[9, 1]; t9_2 = t[9, 2]; t9_3 = t[9, 3]; t9_4 = t[9, 4]; t9_5 = t[9, 5]; t9_6 = t[9, 6]; t9_7 = t[9, 7]; t9_8 = t[9, 8]; t9_9 = t[9, 9]; t9_10 = t[9, 10]; t9_11 = t[9, 11]
    t10_0 = t[10, 0]; t10_1 = t[10, 1]; t10_2 = t[10, 2]; t10_3 = t[10, 3]; t10_4 = t[10, 4]; t10_5 = t[10, 5]; t10_6 = t[10, 6]; t10_7 = t[10, 7]; t10_8 = t[10, 8]; t10_9 = t[10, 9]; t10_10 = t[10, 10]; t10_11 = t[10, 11]
    t11_0 = t[11, 0]; t11_1 = t[11, 1]; t11_2 = t[11, 2]; t11_3 = t[11, 3]; t11_4 = t[11, 4]; t11_5 = t[11, 5]; t11_6 = t[11, 6]; t11_7 = t[11, 7]; t11_8 = t[11, 8]; t11_9 = t[11, 9]; t11_10 = t[11, 10]; t11_11 = t[11, 11]
    if want_states and n_steps > 0:
        for i in range(12):
            for l in range(LANES):
                states[0, i, l0 + l] = xs[i, l]
    ws = np.empty((12, LANES))
    _modal_from_x(xs, ws, tinv, g1, eta[n_a, l0:l0 + LANES], eta[0, l0:l0 + LANES])
    for k in range(n_steps):
        ef0 = eta[k + n_a, l0:l0 + LANES]
        er0 = eta[k, l0:l0 + LANES]
        if want_states and k > 0:
            for l in range(LANES):
                uf0 = ef0[l]; ur0 = er0[l]
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
                ws[0, l] = t0_0 * z0 + t0_1 * z1 + t0_2 * z2 + t0_3 * z3 + t0_4 * z4 + t0_5 * z5 + t0_6 * z6 + t0_7 * z7 + t0_8 * z8 + t0_9 * z9 + t0_10 * z10 + t0_11 * z11 + b0_0 * uf0 + b0_1 * ur0
                ws[1, l] = t1_0 * z0 + t1_1 * z1 + t1_2 * z2 + t1_3 * z3 + t1_4 * z4 + t1_5 * z5 + t1_6 * z6 + t1_7 * z7 + t1_8 * z8 + t1_9 * z9 + t1_10 * z10 + t1_11 * z11 + b1_0 * uf0 + b1_1 * ur0
                ws[2, l] = t2_0 * z0 + t2_1 * z1 + t2_2 * z2 + t2_3 * z3 + t2_4 * z4 + t2_5 * z5 + t2_6 * z6 + t2_7 * z7 + t2_8 * z8 + t2_9 * z9 + t2_10 * z10 + t2_11 * z11 + b2_0 * uf0 + b2_1 * ur0
                ws[3, l] = t3_0 * z0 + t3_1 * z1 + t3_2 * z2 + t3_3 * z3 + t3_4 * z4 + t3_5 * z5 + t3_6 * z6 + t3_7 * z7 + t3_8 * z8 + t3_9 * z9 + t3_10 * z10 + t3_11 * z11 + b3_0 * uf0 + b3_1 * ur0
                ws[4, l] = t4_0 * z0 + t4_1 * z1 + t4_2 * z2 + t4_3 * z3 + t4_4 * z4 + t4_5 * z5 + t4_6 * z6 + t4_7 * z7 + t4_8 * z8 + t4_9 * z9 + t4_10 * z10 + t4_11 * z11 + b4_0 * uf0 + b4_1 * ur0
                ws[5, l] = t5_0 * z0 + t5_1 * z1 + t5_2 * z2 + t5_3 * z3 + t5_4 * z4 + t5_5 * z5 + t5_6 * z6 + t5_7 * z7 + t5_8 * z8 + t5_9 * z9 + t5_10 * z10 + t5_11 * z11 + b5_0 * uf0 + b5_1 * ur0
                ws[6, l] = t6_0 * z0 + t6_1 * z1 + t6_2 * z2 + t6_3 * z3 + t6_4 * z4 + t6_5 * z5 + t6_6 * z6 + t6_7 * z7 + t6_8 * z8 + t6_9 * z9 + t6_10 * z10 + t6_11 * z11 + b6_0 * uf0 + b6_1 * ur0
                ws[7, l] = t7_0 * z0 + t7_1 * z1 + t7_2 * z2 + t7_3 * z3 + t7_4 * z4 + t7_5 * z5 + t7_6 * z6 + t7_7 * z7 + t7_8 * z8 + t7_9 * z9 + t7_10 * z10 + t7_11 * z11 + b7_0 * uf0 + b7_1 * ur0
                ws[8, l] = t8_0 * z0 + t8_1 * z1 + t8_2 * z2 + t8_3 * z3 + t8_4 * z4 + t8_5 * z5 + t8_6 * z6 + t8_7 * z7 + t8_8 * z8 + t8_9 * z9 + t8_10 * z10 + t8_11 * z11 + b8_0 * uf0 + b8_1 * ur0
                ws[9, l] = t9_0 * z0 + t9_1 * z1 + t9_2 * z2 + t9_3 * z3 + t9_4 * z4 + t9_5 * z5 + t9_6 * z6 + t9_7 * z7 + t9_8 * z8 + t9_9 * z9 + t9_10 * z10 + t9_11 * z11 + b9_0 * uf0 + b9_1 * ur0
                ws[10, l] = t10_0 * z0 + t10_1 * z1 + t10_2 * z2 + t10_3 * z3 + t10_4 * z4 + t10_5 * z5 + t10_6 * z6 + t10_7 * z7 + t10_8 * z8 + t10_9 * z9 + t10_10 * z10 + t10_11 * z11 + b10_0 * uf0 + b10_1 * ur0
                ws[11, l] = t11_0 * z0 + t11_1 * z1 + t11_2 * z2 + t11_3 * z3 + t11_4 * z4 + t11_5 * z5 + t11_6 * z6 + t11_7 * z7 + t11_8 * z8 + t11_9 * z9 + t11_10 * z10 + t11_11 * z11 + b11_0 * uf0 + b11_1 * ur0
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = ws[i, l]
        for g in range(1, ng):
            r0 = 3 * g
            e0_0 = ct[r0 + 0, 0]; e0_1 = ct[r0 + 0, 1]; e0_2 = ct[r0 + 0, 2]; e0_3 = ct[r0 + 0, 3]; e0_4 = ct[r0 + 0, 4]; e0_5 = ct[r0 + 0, 5]; e0_6 = ct[r0 + 0, 6]; e0_7 = ct[r0 + 0, 7]; e0_8 = ct[r0 + 0, 8]; e0_9 = ct[r0 + 0, 9]; e0_10 = ct[r0 + 0, 10]; e0_11 = ct[r0 + 0, 11]
            f0_0 = dw[r0 + 0, 0]; f0_1 = dw[r0 + 0, 1]
            e1_0 = ct[r0 + 1, 0]; e1_1 = ct[r0 + 1, 1]; e1_2 = ct[r0 + 1, 2]; e1_3 = ct[r0 + 1, 3]; e1_4 = ct[r0 + 1, 4]; e1_5 = ct[r0 + 1, 5]; e1_6 = ct[r0 + 1, 6]; e1_7 = ct[r0 + 1, 7]; e1_8 = ct[r0 + 1, 8]; e1_9 = ct[r0 + 1, 9]; e1_10 = ct[r0 + 1, 10]; e1_11 = ct[r0 + 1, 11]
            f1_0 = dw[r0 + 1, 0]; f1_1 = dw[r0 + 1, 1]
            e2_0 = ct[r0 + 2, 0]; e2_1 = ct[r0 + 2, 1]; e2_2 = ct[r0 + 2, 2]; e2_3 = ct[r0 + 2, 3]; e2_4 = ct[r0 + 2, 4]; e2_5 = ct[r0 + 2, 5]; e2_6 = ct[r0 + 2, 6]; e2_7 = ct[r0 + 2, 7]; e2_8 = ct[r0 + 2, 8]; e2_9 = ct[r0 + 2, 9]; e2_10 = ct[r0 + 2, 10]; e2_11 = ct[r0 + 2, 11]
            f2_0 = dw[r0 + 2, 0]; f2_1 = dw[r0 + 2, 1]
            for l in range(LANES):
                s0 = xs[0, l]; s1 = xs[1, l]; s2 = xs[2, l]; s3 = xs[3, l]; s4 = xs[4, l]; s5 = xs[5, l]; s6 = xs[6, l]; s7 = xs[7, l]; s8 = xs[8, l]; s9 = xs[9, l]; s10 = xs[10, l]; s11 = xs[11, l]
                v0 = ef0[l]; v1 = er0[l]
                o0 = e0_0 * s0 + e0_1 * s1 + e0_2 * s2 + e0_3 * s3 + e0_4 * s4 + e0_5 * s5 + e0_6 * s6 + e0_7 * s7 + e0_8 * s8 + e0_9 * s9 + e0_10 * s10 + e0_11 * s11 + f0_0 * v0 + f0_1 * v1
                o1 = e1_0 * s0 + e1_1 * s1 + e1_2 * s2 + e1_3 * s3 + e1_4 * s4 + e1_5 * s5 + e1_6 * s6 + e1_7 * s7 + e1_8 * s8 + e1_9 * s9 + e1_10 * s10 + e1_11 * s11 + f1_0 * v0 + f1_1 * v1
                o2 = e2_0 * s0 + e2_1 * s1 + e2_2 * s2 + e2_3 * s3 + e2_4 * s4 + e2_5 * s5 + e2_6 * s6 + e2_7 * s7 + e2_8 * s8 + e2_9 * s9 + e2_10 * s10 + e2_11 * s11 + f2_0 * v0 + f2_1 * v1
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        if want_vmax:
            for l in range(LANES):
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
                uf0 = ef0[l]; ur0 = er0[l]
                dv = abs(t2_0 * z0 + t2_1 * z1 + t2_2 * z2 + t2_3 * z3 + t2_4 * z4 + t2_5 * z5 + t2_6 * z6 + t2_7 * z7 + t2_8 * z8 + t2_9 * z9 + t2_10 * z10 + t2_11 * z11 + b2_0 * uf0 + b2_1 * ur0 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(t4_0 * z0 + t4_1 * z1 + t4_2 * z2 + t4_3 * z3 + t4_4 * z4 + t4_5 * z5 + t4_6 * z6 + t4_7 * z7 + t4_8 * z8 + t4_9 * z9 + t4_10 * z10 + t4_11 * z11 + b4_0 * uf0 + b4_1 * ur0 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t8_0 * z0 + t8_1 * z1 + t8_2 * z2 + t8_3 * z3 + t8_4 * z4 + t8_5 * z5 + t8_6 * z6 + t8_7 * z7 + t8_8 * z8 + t8_9 * z9 + t8_10 * z10 + t8_11 * z11 + b8_0 * uf0 + b8_1 * ur0) * inv_v - (t3_0 * z0 + t3_1 * z1 + t3_2 * z2 + t3_3 * z3 + t3_4 * z4 + t3_5 * z5 + t3_6 * z6 + t3_7 * z7 + t3_8 * z8 + t3_9 * z9 + t3_10 * z10 + t3_11 * z11 + b3_0 * uf0 + b3_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((t10_0 * z0 + t10_1 * z1 + t10_2 * z2 + t10_3 * z3 + t10_4 * z4 + t10_5 * z5 + t10_6 * z6 + t10_7 * z7 + t10_8 * z8 + t10_9 * z9 + t10_10 * z10 + t10_11 * z11 + b10_0 * uf0 + b10_1 * ur0) * inv_v - (t5_0 * z0 + t5_1 * z1 + t5_2 * z2 + t5_3 * z3 + t5_4 * z4 + t5_5 * z5 + t5_6 * z6 + t5_7 * z7 + t5_8 * z8 + t5_9 * z9 + t5_10 * z10 + t5_11 * z11 + b5_0 * uf0 + b5_1 * ur0))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]
            y0 = c0_0 * z0 + c0_1 * z1 + c0_2 * z2 + c0_3 * z3 + c0_4 * z4 + c0_5 * z5 + c0_6 * z6 + c0_7 * z7 + c0_8 * z8 + c0_9 * z9 + c0_10 * z10 + c0_11 * z11 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * z0 + c1_1 * z1 + c1_2 * z2 + c1_3 * z3 + c1_4 * z4 + c1_5 * z5 + c1_6 * z6 + c1_7 * z7 + c1_8 * z8 + c1_9 * z9 + c1_10 * z10 + c1_11 * z11 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * z0 + c2_1 * z1 + c2_2 * z2 + c2_3 * z3 + c2_4 * z4 + c2_5 * z5 + c2_6 * z6 + c2_7 * z7 + c2_8 * z8 + c2_9 * z9 + c2_10 * z10 + c2_11 * z11 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * z0 + p0_1 * z1 + a0_0 * uf0 + a0_1 * ur0
            xs[1, l] = p1_0 * z0 + p1_1 * z1 + a1_0 * uf0 + a1_1 * ur0
            xs[2, l] = p2_0 * z2 + p2_1 * z3 + a2_0 * uf0 + a2_1 * ur0
            xs[3, l] = p3_0 * z2 + p3_1 * z3 + a3_0 * uf0 + a3_1 * ur0
            xs[4, l] = p4_0 * z4 + p4_1 * z5 + a4_0 * uf0 + a4_1 * ur0
            xs[5, l] = p5_0 * z4 + p5_1 * z5 + a5_0 * uf0 + a5_1 * ur0
            xs[6, l] = p6_0 * z6 + p6_1 * z7 + a6_0 * uf0 + a6_1 * ur0
            xs[7, l] = p7_0 * z6 + p7_1 * z7 + a7_0 * uf0 + a7_1 * ur0
            xs[8, l] = p8_0 * z8 + p8_1 * z9 + a8_0 * uf0 + a8_1 * ur0
            xs[9, l] = p9_0 * z8 + p9_1 * z9 + a9_0 * uf0 + a9_1 * ur0
            xs[10, l] = p10_0 * z10 + p10_1 * z11 + a10_0 * uf0 + a10_1 * ur0
            xs[11, l] = p11_0 * z10 + p11_1 * z11 + a11_0 * uf0 + a11_1 * ur0
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    _modal_to_x(ws, xs, t, g1, eta[n_steps + n_a, l0:l0 + LANES], eta[n_steps, l0:l0 + LANES])
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = ws[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def exact_modal_chunk_wide(x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """:func:`exact_modal_chunk` for more than 3 outputs (rows padded to a multiple of 3); compiled on first use."""
    for blk in prange(x.shape[1] // LANES):
        _exact_modal_block_wide(np.int64(blk), x, eta, n_a, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v)
@njit(**_JIT)
def _rk4_block_wide(blk, x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`rk4_chunk_wide`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]  # outputs stored
    xs = np.empty((12, LANES))
    ng = c.shape[0] // 3  # groups of 3 (the rows are padded)
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    k0_0 = ka[0, 0]; k0_1 = ka[0, 1]; k0_2 = ka[0, 2]; k0_3 = ka[0, 3]; k0_4 = ka[0, 4]; k0_5 = ka[0, 5]
    k1_0 = ka[1, 0]; k1_1 = ka[1, 1]; k1_2 = ka[1, 2]; k1_3 = ka[1, 3]; k1_4 = ka[1, 4]; k1_5 = ka[1, 5]
    k2_0 = ka[2, 0]; k2_1 = ka[2, 1]; k2_2 = ka[2, 2]; k2_3 = ka[2, 3]; k2_4 = ka[2, 4]; k2_5 = ka[2, 5]
    k3_0 = ka[3, 0]; k3_1 = ka[3, 1]; k3_2 = ka[3, 2]; k3_3 = ka[3, 3]; k3_4 = ka[3, 4]; k3_5 = ka[3, 5]
    k4_0 = ka[4, 0]; k4_1 = ka[4, 1]; k4_2 = ka[4, 2]; k4_3 = ka[4, 3]; k4_4 = ka[4, 4]; k4_5 = ka[4, 5]
    k5_0 = ka[5, 0]; k5_1 = ka[5, 1]; k5_2 = ka[5, 2]; k5_3 = ka[5, 3]; k5_4 = ka[5, 4]; k5_5 = ka[5, 5]
    v0_0 = ca[0, 0]; v0_1 = ca[0, 1]; v0_2 = ca[0, 2]; v0_3 = ca[0, 3]; v0_4 = ca[0, 4]; v0_5 = ca[0, 5]
    v1_0 = ca[1, 0]; v1_1 = ca[1, 1]; v1_2 = ca[1, 2]; v1_3 = ca[1, 3]; v1_4 = ca[1, 4]; v1_5 = ca[1, 5]
    v2_0 = ca[2, 0]; v2_1 = ca[2, 1]; v2_2 = ca[2, 2]; v2_3 = ca[2, 3]; v2_4 = ca[2, 4]; v2_5 = ca[2, 5]
    v3_0 = ca[3, 0]; v3_1 = ca[3, 1]; v3_2 = ca[3, 2]; v3_3 = ca[3, 3]; v3_4 = ca[3, 4]; v3_5 = ca[3, 5]
    v4_0 = ca[4, 0]; v4_1 = ca[4, 1]; v4_2 = ca[4, 2]; v4_3 = ca[4, 3]; v4_4 = ca[4, 4]; v4_5 = ca[4, 5]
    v5_0 = ca[5, 0]; v5_1 = ca[5, 1]; v5_2 = ca[5, 2]; v5_3 = ca[5, 3]; v5_4 = ca[5, 4]; v5_5 = ca[5, 5]
    b0_0 = bv[0, 0]; b0_1 = bv[0, 1]
    b1_0 = bv[1, 0]; b1_1 = bv[1, 1]
    b2_0 = bv[2, 0]; b2_1 = bv[2, 1]
    b3_0 = bv[3, 0]; b3_1 = bv[3, 1]
    b4_0 = bv[4, 0]; b4_1 = bv[4, 1]
    b5_0 = bv[5, 0]; b5_1 = bv[5, 1]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]
    d0_0 = d[0, 0]; d0_1 = d[0, 1]
    d1_0 = d[1, 0]; d1_1 = d[1, 1]
    d2_0 = d[2, 0]; d2_1 = d[2, 1]
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        ef0 = eta[2 * k + n_a, l0:l0 + LANES]
        er0 = eta[2 * k, l0:l0 + LANES]
        efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]
        erh = eta[2 * k + 1, l0:l0 + LANES]
        ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]
        er1 = eta[2 * k + 2, l0:l0 + LANES]
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        for g in range(1, ng):
            r0 = 3 * g
            e0_0 = c[r0 + 0, 0]; e0_1 = c[r0 + 0, 1]; e0_2 = c[r0 + 0, 2]; e0_3 = c[r0 + 0, 3]; e0_4 = c[r0 + 0, 4]; e0_5 = c[r0 + 0, 5]; e0_6 = c[r0 + 0, 6]; e0_7 = c[r0 + 0, 7]; e0_8 = c[r0 + 0, 8]; e0_9 = c[r0 + 0, 9]; e0_10 = c[r0 + 0, 10]; e0_11 = c[r0 + 0, 11]
            f0_0 = d[r0 + 0, 0]; f0_1 = d[r0 + 0, 1]
            e1_0 = c[r0 + 1, 0]; e1_1 = c[r0 + 1, 1]; e1_2 = c[r0 + 1, 2]; e1_3 = c[r0 + 1, 3]; e1_4 = c[r0 + 1, 4]; e1_5 = c[r0 + 1, 5]; e1_6 = c[r0 + 1, 6]; e1_7 = c[r0 + 1, 7]; e1_8 = c[r0 + 1, 8]; e1_9 = c[r0 + 1, 9]; e1_10 = c[r0 + 1, 10]; e1_11 = c[r0 + 1, 11]
            f1_0 = d[r0 + 1, 0]; f1_1 = d[r0 + 1, 1]
            e2_0 = c[r0 + 2, 0]; e2_1 = c[r0 + 2, 1]; e2_2 = c[r0 + 2, 2]; e2_3 = c[r0 + 2, 3]; e2_4 = c[r0 + 2, 4]; e2_5 = c[r0 + 2, 5]; e2_6 = c[r0 + 2, 6]; e2_7 = c[r0 + 2, 7]; e2_8 = c[r0 + 2, 8]; e2_9 = c[r0 + 2, 9]; e2_10 = c[r0 + 2, 10]; e2_11 = c[r0 + 2, 11]
            f2_0 = d[r0 + 2, 0]; f2_1 = d[r0 + 2, 1]
            for l in range(LANES):
                s0 = xs[0, l]; s1 = xs[1, l]; s2 = xs[2, l]; s3 = xs[3, l]; s4 = xs[4, l]; s5 = xs[5, l]; s6 = xs[6, l]; s7 = xs[7, l]; s8 = xs[8, l]; s9 = xs[9, l]; s10 = xs[10, l]; s11 = xs[11, l]
                v0 = ef0[l]; v1 = er0[l]
                o0 = e0_0 * s0 + e0_1 * s1 + e0_2 * s2 + e0_3 * s3 + e0_4 * s4 + e0_5 * s5 + e0_6 * s6 + e0_7 * s7 + e0_8 * s8 + e0_9 * s9 + e0_10 * s10 + e0_11 * s11 + f0_0 * v0 + f0_1 * v1
                o1 = e1_0 * s0 + e1_1 * s1 + e1_2 * s2 + e1_3 * s3 + e1_4 * s4 + e1_5 * s5 + e1_6 * s6 + e1_7 * s7 + e1_8 * s8 + e1_9 * s9 + e1_10 * s10 + e1_11 * s11 + f1_0 * v0 + f1_1 * v1
                o2 = e2_0 * s0 + e2_1 * s1 + e2_2 * s2 + e2_3 * s3 + e2_4 * s4 + e2_5 * s5 + e2_6 * s6 + e2_7 * s7 + e2_8 * s8 + e2_9 * s9 + e2_10 * s10 + e2_11 * s11 + f2_0 * v0 + f2_1 * v1
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        for l in range(LANES):
            q0 = xs[0, l]; q1 = xs[1, l]; q2 = xs[2, l]; q3 = xs[3, l]; q4 = xs[4, l]; q5 = xs[5, l]
            v0 = xs[6, l]; v1 = xs[7, l]; v2 = xs[8, l]; v3 = xs[9, l]; v4 = xs[10, l]; v5 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]
            if want_vmax:
                dv = abs(q2 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(q4 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((v2) * inv_v - (q3))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((v4) * inv_v - (q5))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
            y0 = c0_0 * q0 + c0_1 * q1 + c0_2 * q2 + c0_3 * q3 + c0_4 * q4 + c0_5 * q5 + c0_6 * v0 + c0_7 * v1 + c0_8 * v2 + c0_9 * v3 + c0_10 * v4 + c0_11 * v5 + d0_0 * uf0 + d0_1 * ur0
            y1 = c1_0 * q0 + c1_1 * q1 + c1_2 * q2 + c1_3 * q3 + c1_4 * q4 + c1_5 * q5 + c1_6 * v0 + c1_7 * v1 + c1_8 * v2 + c1_9 * v3 + c1_10 * v4 + c1_11 * v5 + d1_0 * uf0 + d1_1 * ur0
            y2 = c2_0 * q0 + c2_1 * q1 + c2_2 * q2 + c2_3 * q3 + c2_4 * q4 + c2_5 * q5 + c2_6 * v0 + c2_7 * v1 + c2_8 * v2 + c2_9 * v3 + c2_10 * v4 + c2_11 * v5 + d2_0 * uf0 + d2_1 * ur0
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            # stage 1
            a1_0 = k0_0 * q0 + k0_1 * q1 + k0_2 * q2 + k0_3 * q3 + k0_4 * q4 + k0_5 * q5 + v0_0 * v0 + v0_1 * v1 + v0_2 * v2 + v0_3 * v3 + v0_4 * v4 + v0_5 * v5 + b0_0 * uf0 + b0_1 * ur0
            a1_1 = k1_0 * q0 + k1_1 * q1 + k1_2 * q2 + k1_3 * q3 + k1_4 * q4 + k1_5 * q5 + v1_0 * v0 + v1_1 * v1 + v1_2 * v2 + v1_3 * v3 + v1_4 * v4 + v1_5 * v5 + b1_0 * uf0 + b1_1 * ur0
            a1_2 = k2_0 * q0 + k2_1 * q1 + k2_2 * q2 + k2_3 * q3 + k2_4 * q4 + k2_5 * q5 + v2_0 * v0 + v2_1 * v1 + v2_2 * v2 + v2_3 * v3 + v2_4 * v4 + v2_5 * v5 + b2_0 * uf0 + b2_1 * ur0
            a1_3 = k3_0 * q0 + k3_1 * q1 + k3_2 * q2 + k3_3 * q3 + k3_4 * q4 + k3_5 * q5 + v3_0 * v0 + v3_1 * v1 + v3_2 * v2 + v3_3 * v3 + v3_4 * v4 + v3_5 * v5 + b3_0 * uf0 + b3_1 * ur0
            a1_4 = k4_0 * q0 + k4_1 * q1 + k4_2 * q2 + k4_3 * q3 + k4_4 * q4 + k4_5 * q5 + v4_0 * v0 + v4_1 * v1 + v4_2 * v2 + v4_3 * v3 + v4_4 * v4 + v4_5 * v5 + b4_0 * uf0 + b4_1 * ur0
            a1_5 = k5_0 * q0 + k5_1 * q1 + k5_2 * q2 + k5_3 * q3 + k5_4 * q4 + k5_5 * q5 + v5_0 * v0 + v5_1 * v1 + v5_2 * v2 + v5_3 * v3 + v5_4 * v4 + v5_5 * v5 + b5_0 * uf0 + b5_1 * ur0
            # stage 2 at x + h/2 k1
            Q2_0 = q0 + h2 * v0; V2_0 = v0 + h2 * a1_0
            Q2_1 = q1 + h2 * v1; V2_1 = v1 + h2 * a1_1
            Q2_2 = q2 + h2 * v2; V2_2 = v2 + h2 * a1_2
            Q2_3 = q3 + h2 * v3; V2_3 = v3 + h2 * a1_3
            Q2_4 = q4 + h2 * v4; V2_4 = v4 + h2 * a1_4
            Q2_5 = q5 + h2 * v5; V2_5 = v5 + h2 * a1_5
            a2_0 = k0_0 * Q2_0 + k0_1 * Q2_1 + k0_2 * Q2_2 + k0_3 * Q2_3 + k0_4 * Q2_4 + k0_5 * Q2_5 + v0_0 * V2_0 + v0_1 * V2_1 + v0_2 * V2_2 + v0_3 * V2_3 + v0_4 * V2_4 + v0_5 * V2_5 + b0_0 * ufh + b0_1 * urh
            a2_1 = k1_0 * Q2_0 + k1_1 * Q2_1 + k1_2 * Q2_2 + k1_3 * Q2_3 + k1_4 * Q2_4 + k1_5 * Q2_5 + v1_0 * V2_0 + v1_1 * V2_1 + v1_2 * V2_2 + v1_3 * V2_3 + v1_4 * V2_4 + v1_5 * V2_5 + b1_0 * ufh + b1_1 * urh
            a2_2 = k2_0 * Q2_0 + k2_1 * Q2_1 + k2_2 * Q2_2 + k2_3 * Q2_3 + k2_4 * Q2_4 + k2_5 * Q2_5 + v2_0 * V2_0 + v2_1 * V2_1 + v2_2 * V2_2 + v2_3 * V2_3 + v2_4 * V2_4 + v2_5 * V2_5 + b2_0 * ufh + b2_1 * urh
            a2_3 = k3_0 * Q2_0 + k3_1 * Q2_1 + k3_2 * Q2_2 + k3_3 * Q2_3 + k3_4 * Q2_4 + k3_5 * Q2_5 + v3_0 * V2_0 + v3_1 * V2_1 + v3_2 * V2_2 + v3_3 * V2_3 + v3_4 * V2_4 + v3_5 * V2_5 + b3_0 * ufh + b3_1 * urh
            a2_4 = k4_0 * Q2_0 + k4_1 * Q2_1 + k4_2 * Q2_2 + k4_3 * Q2_3 + k4_4 * Q2_4 + k4_5 * Q2_5 + v4_0 * V2_0 + v4_1 * V2_1 + v4_2 * V2_2 + v4_3 * V2_3 + v4_4 * V2_4 + v4_5 * V2_5 + b4_0 * ufh + b4_1 * urh
            a2_5 = k5_0 * Q2_0 + k5_1 * Q2_1 + k5_2 * Q2_2 + k5_3 * Q2_3 + k5_4 * Q2_4 + k5_5 * Q2_5 + v5_0 * V2_0 + v5_1 * V2_1 + v5_2 * V2_2 + v5_3 * V2_3 + v5_4 * V2_4 + v5_5 * V2_5 + b5_0 * ufh + b5_1 * urh
            # stage 3 at x + h/2 k2
            Q3_0 = q0 + h2 * V2_0; V3_0 = v0 + h2 * a2_0
            Q3_1 = q1 + h2 * V2_1; V3_1 = v1 + h2 * a2_1
            Q3_2 = q2 + h2 * V2_2; V3_2 = v2 + h2 * a2_2
            Q3_3 = q3 + h2 * V2_3; V3_3 = v3 + h2 * a2_3
            Q3_4 = q4 + h2 * V2_4; V3_4 = v4 + h2 * a2_4
            Q3_5 = q5 + h2 * V2_5; V3_5 = v5 + h2 * a2_5
            a3_0 = k0_0 * Q3_0 + k0_1 * Q3_1 + k0_2 * Q3_2 + k0_3 * Q3_3 + k0_4 * Q3_4 + k0_5 * Q3_5 + v0_0 * V3_0 + v0_1 * V3_1 + v0_2 * V3_2 + v0_3 * V3_3 + v0_4 * V3_4 + v0_5 * V3_5 + b0_0 * ufh + b0_1 * urh
            a3_1 = k1_0 * Q3_0 + k1_1 * Q3_1 + k1_2 * Q3_2 + k1_3 * Q3_3 + k1_4 * Q3_4 + k1_5 * Q3_5 + v1_0 * V3_0 + v1_1 * V3_1 + v1_2 * V3_2 + v1_3 * V3_3 + v1_4 * V3_4 + v1_5 * V3_5 + b1_0 * ufh + b1_1 * urh
            a3_2 = k2_0 * Q3_0 + k2_1 * Q3_1 + k2_2 * Q3_2 + k2_3 * Q3_3 + k2_4 * Q3_4 + k2_5 * Q3_5 + v2_0 * V3_0 + v2_1 * V3_1 + v2_2 * V3_2 + v2_3 * V3_3 + v2_4 * V3_4 + v2_5 * V3_5 + b2_0 * ufh + b2_1 * urh
            a3_3 = k3_0 * Q3_0 + k3_1 * Q3_1 + k3_2 * Q3_2 + k3_3 * Q3_3 + k3_4 * Q3_4 + k3_5 * Q3_5 + v3_0 * V3_0 + v3_1 * V3_1 + v3_2 * V3_2 + v3_3 * V3_3 + v3_4 * V3_4 + v3_5 * V3_5 + b3_0 * ufh + b3_1 * urh
            a3_4 = k4_0 * Q3_0 + k4_1 * Q3_1 + k4_2 * Q3_2 + k4_3 * Q3_3 + k4_4 * Q3_4 + k4_5 * Q3_5 + v4_0 * V3_0 + v4_1 * V3_1 + v4_2 * V3_2 + v4_3 * V3_3 + v4_4 * V3_4 + v4_5 * V3_5 + b4_0 * ufh + b4_1 * urh
            a3_5 = k5_0 * Q3_0 + k5_1 * Q3_1 + k5_2 * Q3_2 + k5_3 * Q3_3 + k5_4 * Q3_4 + k5_5 * Q3_5 + v5_0 * V3_0 + v5_1 * V3_1 + v5_2 * V3_2 + v5_3 * V3_3 + v5_4 * V3_4 + v5_5 * V3_5 + b5_0 * ufh + b5_1 * urh
            # stage 4 at x + h k3
            Q4_0 = q0 + h * V3_0; V4_0 = v0 + h * a3_0
            Q4_1 = q1 + h * V3_1; V4_1 = v1 + h * a3_1
            Q4_2 = q2 + h * V3_2; V4_2 = v2 + h * a3_2
            Q4_3 = q3 + h * V3_3; V4_3 = v3 + h * a3_3
            Q4_4 = q4 + h * V3_4; V4_4 = v4 + h * a3_4
            Q4_5 = q5 + h * V3_5; V4_5 = v5 + h * a3_5
            a4_0 = k0_0 * Q4_0 + k0_1 * Q4_1 + k0_2 * Q4_2 + k0_3 * Q4_3 + k0_4 * Q4_4 + k0_5 * Q4_5 + v0_0 * V4_0 + v0_1 * V4_1 + v0_2 * V4_2 + v0_3 * V4_3 + v0_4 * V4_4 + v0_5 * V4_5 + b0_0 * uf1 + b0_1 * ur1
            a4_1 = k1_0 * Q4_0 + k1_1 * Q4_1 + k1_2 * Q4_2 + k1_3 * Q4_3 + k1_4 * Q4_4 + k1_5 * Q4_5 + v1_0 * V4_0 + v1_1 * V4_1 + v1_2 * V4_2 + v1_3 * V4_3 + v1_4 * V4_4 + v1_5 * V4_5 + b1_0 * uf1 + b1_1 * ur1
            a4_2 = k2_0 * Q4_0 + k2_1 * Q4_1 + k2_2 * Q4_2 + k2_3 * Q4_3 + k2_4 * Q4_4 + k2_5 * Q4_5 + v2_0 * V4_0 + v2_1 * V4_1 + v2_2 * V4_2 + v2_3 * V4_3 + v2_4 * V4_4 + v2_5 * V4_5 + b2_0 * uf1 + b2_1 * ur1
            a4_3 = k3_0 * Q4_0 + k3_1 * Q4_1 + k3_2 * Q4_2 + k3_3 * Q4_3 + k3_4 * Q4_4 + k3_5 * Q4_5 + v3_0 * V4_0 + v3_1 * V4_1 + v3_2 * V4_2 + v3_3 * V4_3 + v3_4 * V4_4 + v3_5 * V4_5 + b3_0 * uf1 + b3_1 * ur1
            a4_4 = k4_0 * Q4_0 + k4_1 * Q4_1 + k4_2 * Q4_2 + k4_3 * Q4_3 + k4_4 * Q4_4 + k4_5 * Q4_5 + v4_0 * V4_0 + v4_1 * V4_1 + v4_2 * V4_2 + v4_3 * V4_3 + v4_4 * V4_4 + v4_5 * V4_5 + b4_0 * uf1 + b4_1 * ur1
            a4_5 = k5_0 * Q4_0 + k5_1 * Q4_1 + k5_2 * Q4_2 + k5_3 * Q4_3 + k5_4 * Q4_4 + k5_5 * Q4_5 + v5_0 * V4_0 + v5_1 * V4_1 + v5_2 * V4_2 + v5_3 * V4_3 + v5_4 * V4_4 + v5_5 * V4_5 + b5_0 * uf1 + b5_1 * ur1
            # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
            xs[0, l] = q0 + h6 * (v0 + 2.0 * V2_0 + 2.0 * V3_0 + V4_0)
            xs[1, l] = q1 + h6 * (v1 + 2.0 * V2_1 + 2.0 * V3_1 + V4_1)
            xs[2, l] = q2 + h6 * (v2 + 2.0 * V2_2 + 2.0 * V3_2 + V4_2)
            xs[3, l] = q3 + h6 * (v3 + 2.0 * V2_3 + 2.0 * V3_3 + V4_3)
            xs[4, l] = q4 + h6 * (v4 + 2.0 * V2_4 + 2.0 * V3_4 + V4_4)
            xs[5, l] = q5 + h6 * (v5 + 2.0 * V2_5 + 2.0 * V3_5 + V4_5)
            xs[6, l] = v0 + h6 * (a1_0 + 2.0 * a2_0 + 2.0 * a3_0 + a4_0)
            xs[7, l] = v1 + h6 * (a1_1 + 2.0 * a2_1 + 2.0 * a3_1 + a4_1)
            xs[8, l] = v2 + h6 * (a1_2 + 2.0 * a2_2 + 2.0 * a3_2 + a4_2)
            xs[9, l] = v3 + h6 * (a1_3 + 2.0 * a2_3 + 2.0 * a3_3 + a4_3)
            xs[10, l] = v4 + h6 * (a1_4 + 2.0 * a2_4 + 2.0 * a3_4 + a4_4)
            xs[11, l] = v5 + h6 * (a1_5 + 2.0 * a2_5 + 2.0 * a3_5 + a4_5)
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def rk4_chunk_wide(x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """:func:`rk4_chunk` for more than 3 outputs (rows padded to a multiple of 3); compiled on first use."""
    for blk in prange(x.shape[1] // LANES):
        _rk4_block_wide(np.int64(blk), x, eta, n_a, n_steps, ka, ca, bv, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v)


# ------------------------------------------------------------------------------
# RK4 of the bogie with a nonlinear wheel-rail contact (simulator.model.contact):
# q'' = ka q + ca q' + M^-1 F_contact(q, q', eta), ka, ca the suspension's -M^-1 K_s, -M^-1 C_s;
# one kernel per creep law (compiled on first use), outputs y = r z with
# z = [x (12), u (2), q'' (6), guiding forces (2)] at the start of every step
# ------------------------------------------------------------------------------
SUSPENSION_NONZERO = ((0, 0), (0, 2), (0, 4), (1, 1), (1, 2), (1, 3), (1, 4), (1, 5), (2, 0), (2, 1), (2, 2), (3, 1), (3, 3), (4, 0), (4, 1), (4, 4), (5, 1), (5, 5))
THIRD = 1.0 / 3.0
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



@njit(**_JIT)
def vector_atan_over_z(z):
    """arctan(z) / z, z >= 0, by the lines of the Polach kernel (_atan_over_z), for its test against math.atan."""
    cbig_t = z > T3P8; cmid_t = z > TP8
    cn_t = -1.0 if cbig_t else ((z - 1.0) if cmid_t else z)
    cd_t = z if cbig_t else ((z + 1.0) if cmid_t else 1.0)
    cy0_t = PIO2 if cbig_t else (PIO4 if cmid_t else 0.0)
    cn1_t = cn_t if cmid_t else 1.0; cz1_t = z if cmid_t else 1.0
    ct_t = cn_t * cn_t; cs_t = cd_t * cd_t
    ct2_t = ct_t * ct_t; cs2_t = cs_t * cs_t
    cpp_t = (ATAN_P0 * cs_t + ATAN_P1 * ct_t) * cs2_t + (ATAN_P2 * cs_t + ATAN_P3 * ct_t) * ct2_t
    cqq_t = ((cs_t + ATAN_Q1 * ct_t) * cs2_t + (ATAN_Q2 * cs_t + ATAN_Q3 * ct_t) * ct2_t) * cs_t
    can_t = cy0_t * cd_t * cqq_t + cn1_t * (cqq_t + ct_t * cpp_t)
    cad_t = cd_t * cqq_t * cz1_t
    return can_t / cad_t

@njit(**_JIT)
def _nl_rk4_block_linear(blk, x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`nl_rk4_chunk_linear`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = r.shape[0] // 3
    xs = np.empty((12, LANES))
    zs = np.empty((22, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    k0_0 = ka[0, 0]; v0_0 = ca[0, 0]; k0_2 = ka[0, 2]; v0_2 = ca[0, 2]; k0_4 = ka[0, 4]; v0_4 = ca[0, 4]
    k1_1 = ka[1, 1]; v1_1 = ca[1, 1]; k1_2 = ka[1, 2]; v1_2 = ca[1, 2]; k1_3 = ka[1, 3]; v1_3 = ca[1, 3]; k1_4 = ka[1, 4]; v1_4 = ca[1, 4]; k1_5 = ka[1, 5]; v1_5 = ca[1, 5]
    k2_0 = ka[2, 0]; v2_0 = ca[2, 0]; k2_1 = ka[2, 1]; v2_1 = ca[2, 1]; k2_2 = ka[2, 2]; v2_2 = ca[2, 2]
    k3_1 = ka[3, 1]; v3_1 = ca[3, 1]; k3_3 = ka[3, 3]; v3_3 = ca[3, 3]
    k4_0 = ka[4, 0]; v4_0 = ca[4, 0]; k4_1 = ka[4, 1]; v4_1 = ca[4, 1]; k4_4 = ka[4, 4]; v4_4 = ca[4, 4]
    k5_1 = ka[5, 1]; v5_1 = ca[5, 1]; k5_5 = ka[5, 5]; v5_5 = ca[5, 5]
    f2 = cp[0]; f2e = cp[1]; fmq = cp[2]; ee = cp[3]; iv = cp[4]; ger = cp[5]
    pka = cp[6]; pks = cp[7]; delta = cp[8]; kf = cp[9]; im0 = cp[10]; ii0 = cp[11]
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        ef0 = eta[2 * k + n_a, l0:l0 + LANES]
        er0 = eta[2 * k, l0:l0 + LANES]
        efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]
        erh = eta[2 * k + 1, l0:l0 + LANES]
        ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]
        er1 = eta[2 * k + 2, l0:l0 + LANES]
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        for l in range(LANES):
            q0 = xs[0, l]; q1 = xs[1, l]; q2 = xs[2, l]; q3 = xs[3, l]; q4 = xs[4, l]; q5 = xs[5, l]
            v0 = xs[6, l]; v1 = xs[7, l]; v2 = xs[8, l]; v3 = xs[9, l]; v4 = xs[10, l]; v5 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]
            if want_vmax:
                dv = abs(q2 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(q4 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((v2) * inv_v - (q3))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((v4) * inv_v - (q5))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
            # stage 1
            cxy_f1 = v2 * iv - q3
            cdd_f1 = q2 - uf0
            cxx_f1 = ee * v3 * iv + ger * cdd_f1
            cfl_f1 = math.copysign(kf * max(abs(cdd_f1) - delta, 0.0), cdd_f1)
            latf1 = -f2 * cxy_f1 - cfl_f1
            yawf1 = -f2e * cxx_f1
            cxy_r1 = v4 * iv - q5
            cdd_r1 = q4 - ur0
            cxx_r1 = ee * v5 * iv + ger * cdd_r1
            cfl_r1 = math.copysign(kf * max(abs(cdd_r1) - delta, 0.0), cdd_r1)
            latr1 = -f2 * cxy_r1 - cfl_r1
            yawr1 = -f2e * cxx_r1
            a1_0 = k0_0 * q0 + k0_2 * q2 + k0_4 * q4 + v0_0 * v0 + v0_2 * v2 + v0_4 * v4
            a1_1 = k1_1 * q1 + k1_2 * q2 + k1_3 * q3 + k1_4 * q4 + k1_5 * q5 + v1_1 * v1 + v1_2 * v2 + v1_3 * v3 + v1_4 * v4 + v1_5 * v5
            a1_2 = k2_0 * q0 + k2_1 * q1 + k2_2 * q2 + v2_0 * v0 + v2_1 * v1 + v2_2 * v2 + im0 * latf1
            a1_3 = k3_1 * q1 + k3_3 * q3 + v3_1 * v1 + v3_3 * v3 + ii0 * yawf1
            a1_4 = k4_0 * q0 + k4_1 * q1 + k4_4 * q4 + v4_0 * v0 + v4_1 * v1 + v4_4 * v4 + im0 * latr1
            a1_5 = k5_1 * q1 + k5_5 * q5 + v5_1 * v1 + v5_5 * v5 + ii0 * yawr1
            zs[0, l] = q0
            zs[1, l] = q1
            zs[2, l] = q2
            zs[3, l] = q3
            zs[4, l] = q4
            zs[5, l] = q5
            zs[6, l] = v0
            zs[7, l] = v1
            zs[8, l] = v2
            zs[9, l] = v3
            zs[10, l] = v4
            zs[11, l] = v5
            zs[12, l] = uf0
            zs[13, l] = ur0
            zs[14, l] = a1_0
            zs[15, l] = a1_1
            zs[16, l] = a1_2
            zs[17, l] = a1_3
            zs[18, l] = a1_4
            zs[19, l] = a1_5
            zs[20, l] = latf1
            zs[21, l] = latr1
            # stage 2 at x + h/2 k1
            Q2_0 = q0 + h2 * v0; V2_0 = v0 + h2 * a1_0
            Q2_1 = q1 + h2 * v1; V2_1 = v1 + h2 * a1_1
            Q2_2 = q2 + h2 * v2; V2_2 = v2 + h2 * a1_2
            Q2_3 = q3 + h2 * v3; V2_3 = v3 + h2 * a1_3
            Q2_4 = q4 + h2 * v4; V2_4 = v4 + h2 * a1_4
            Q2_5 = q5 + h2 * v5; V2_5 = v5 + h2 * a1_5
            cxy_f2 = V2_2 * iv - Q2_3
            cdd_f2 = Q2_2 - ufh
            cxx_f2 = ee * V2_3 * iv + ger * cdd_f2
            cfl_f2 = math.copysign(kf * max(abs(cdd_f2) - delta, 0.0), cdd_f2)
            latf2 = -f2 * cxy_f2 - cfl_f2
            yawf2 = -f2e * cxx_f2
            cxy_r2 = V2_4 * iv - Q2_5
            cdd_r2 = Q2_4 - urh
            cxx_r2 = ee * V2_5 * iv + ger * cdd_r2
            cfl_r2 = math.copysign(kf * max(abs(cdd_r2) - delta, 0.0), cdd_r2)
            latr2 = -f2 * cxy_r2 - cfl_r2
            yawr2 = -f2e * cxx_r2
            a2_0 = k0_0 * Q2_0 + k0_2 * Q2_2 + k0_4 * Q2_4 + v0_0 * V2_0 + v0_2 * V2_2 + v0_4 * V2_4
            a2_1 = k1_1 * Q2_1 + k1_2 * Q2_2 + k1_3 * Q2_3 + k1_4 * Q2_4 + k1_5 * Q2_5 + v1_1 * V2_1 + v1_2 * V2_2 + v1_3 * V2_3 + v1_4 * V2_4 + v1_5 * V2_5
            a2_2 = k2_0 * Q2_0 + k2_1 * Q2_1 + k2_2 * Q2_2 + v2_0 * V2_0 + v2_1 * V2_1 + v2_2 * V2_2 + im0 * latf2
            a2_3 = k3_1 * Q2_1 + k3_3 * Q2_3 + v3_1 * V2_1 + v3_3 * V2_3 + ii0 * yawf2
            a2_4 = k4_0 * Q2_0 + k4_1 * Q2_1 + k4_4 * Q2_4 + v4_0 * V2_0 + v4_1 * V2_1 + v4_4 * V2_4 + im0 * latr2
            a2_5 = k5_1 * Q2_1 + k5_5 * Q2_5 + v5_1 * V2_1 + v5_5 * V2_5 + ii0 * yawr2
            # stage 3 at x + h/2 k2
            Q3_0 = q0 + h2 * V2_0; V3_0 = v0 + h2 * a2_0
            Q3_1 = q1 + h2 * V2_1; V3_1 = v1 + h2 * a2_1
            Q3_2 = q2 + h2 * V2_2; V3_2 = v2 + h2 * a2_2
            Q3_3 = q3 + h2 * V2_3; V3_3 = v3 + h2 * a2_3
            Q3_4 = q4 + h2 * V2_4; V3_4 = v4 + h2 * a2_4
            Q3_5 = q5 + h2 * V2_5; V3_5 = v5 + h2 * a2_5
            cxy_f3 = V3_2 * iv - Q3_3
            cdd_f3 = Q3_2 - ufh
            cxx_f3 = ee * V3_3 * iv + ger * cdd_f3
            cfl_f3 = math.copysign(kf * max(abs(cdd_f3) - delta, 0.0), cdd_f3)
            latf3 = -f2 * cxy_f3 - cfl_f3
            yawf3 = -f2e * cxx_f3
            cxy_r3 = V3_4 * iv - Q3_5
            cdd_r3 = Q3_4 - urh
            cxx_r3 = ee * V3_5 * iv + ger * cdd_r3
            cfl_r3 = math.copysign(kf * max(abs(cdd_r3) - delta, 0.0), cdd_r3)
            latr3 = -f2 * cxy_r3 - cfl_r3
            yawr3 = -f2e * cxx_r3
            a3_0 = k0_0 * Q3_0 + k0_2 * Q3_2 + k0_4 * Q3_4 + v0_0 * V3_0 + v0_2 * V3_2 + v0_4 * V3_4
            a3_1 = k1_1 * Q3_1 + k1_2 * Q3_2 + k1_3 * Q3_3 + k1_4 * Q3_4 + k1_5 * Q3_5 + v1_1 * V3_1 + v1_2 * V3_2 + v1_3 * V3_3 + v1_4 * V3_4 + v1_5 * V3_5
            a3_2 = k2_0 * Q3_0 + k2_1 * Q3_1 + k2_2 * Q3_2 + v2_0 * V3_0 + v2_1 * V3_1 + v2_2 * V3_2 + im0 * latf3
            a3_3 = k3_1 * Q3_1 + k3_3 * Q3_3 + v3_1 * V3_1 + v3_3 * V3_3 + ii0 * yawf3
            a3_4 = k4_0 * Q3_0 + k4_1 * Q3_1 + k4_4 * Q3_4 + v4_0 * V3_0 + v4_1 * V3_1 + v4_4 * V3_4 + im0 * latr3
            a3_5 = k5_1 * Q3_1 + k5_5 * Q3_5 + v5_1 * V3_1 + v5_5 * V3_5 + ii0 * yawr3
            # stage 4 at x + h k3
            Q4_0 = q0 + h * V3_0; V4_0 = v0 + h * a3_0
            Q4_1 = q1 + h * V3_1; V4_1 = v1 + h * a3_1
            Q4_2 = q2 + h * V3_2; V4_2 = v2 + h * a3_2
            Q4_3 = q3 + h * V3_3; V4_3 = v3 + h * a3_3
            Q4_4 = q4 + h * V3_4; V4_4 = v4 + h * a3_4
            Q4_5 = q5 + h * V3_5; V4_5 = v5 + h * a3_5
            cxy_f4 = V4_2 * iv - Q4_3
            cdd_f4 = Q4_2 - uf1
            cxx_f4 = ee * V4_3 * iv + ger * cdd_f4
            cfl_f4 = math.copysign(kf * max(abs(cdd_f4) - delta, 0.0), cdd_f4)
            latf4 = -f2 * cxy_f4 - cfl_f4
            yawf4 = -f2e * cxx_f4
            cxy_r4 = V4_4 * iv - Q4_5
            cdd_r4 = Q4_4 - ur1
            cxx_r4 = ee * V4_5 * iv + ger * cdd_r4
            cfl_r4 = math.copysign(kf * max(abs(cdd_r4) - delta, 0.0), cdd_r4)
            latr4 = -f2 * cxy_r4 - cfl_r4
            yawr4 = -f2e * cxx_r4
            a4_0 = k0_0 * Q4_0 + k0_2 * Q4_2 + k0_4 * Q4_4 + v0_0 * V4_0 + v0_2 * V4_2 + v0_4 * V4_4
            a4_1 = k1_1 * Q4_1 + k1_2 * Q4_2 + k1_3 * Q4_3 + k1_4 * Q4_4 + k1_5 * Q4_5 + v1_1 * V4_1 + v1_2 * V4_2 + v1_3 * V4_3 + v1_4 * V4_4 + v1_5 * V4_5
            a4_2 = k2_0 * Q4_0 + k2_1 * Q4_1 + k2_2 * Q4_2 + v2_0 * V4_0 + v2_1 * V4_1 + v2_2 * V4_2 + im0 * latf4
            a4_3 = k3_1 * Q4_1 + k3_3 * Q4_3 + v3_1 * V4_1 + v3_3 * V4_3 + ii0 * yawf4
            a4_4 = k4_0 * Q4_0 + k4_1 * Q4_1 + k4_4 * Q4_4 + v4_0 * V4_0 + v4_1 * V4_1 + v4_4 * V4_4 + im0 * latr4
            a4_5 = k5_1 * Q4_1 + k5_5 * Q4_5 + v5_1 * V4_1 + v5_5 * V4_5 + ii0 * yawr4
            # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
            xs[0, l] = q0 + h6 * (v0 + 2.0 * V2_0 + 2.0 * V3_0 + V4_0)
            xs[1, l] = q1 + h6 * (v1 + 2.0 * V2_1 + 2.0 * V3_1 + V4_1)
            xs[2, l] = q2 + h6 * (v2 + 2.0 * V2_2 + 2.0 * V3_2 + V4_2)
            xs[3, l] = q3 + h6 * (v3 + 2.0 * V2_3 + 2.0 * V3_3 + V4_3)
            xs[4, l] = q4 + h6 * (v4 + 2.0 * V2_4 + 2.0 * V3_4 + V4_4)
            xs[5, l] = q5 + h6 * (v5 + 2.0 * V2_5 + 2.0 * V3_5 + V4_5)
            xs[6, l] = v0 + h6 * (a1_0 + 2.0 * a2_0 + 2.0 * a3_0 + a4_0)
            xs[7, l] = v1 + h6 * (a1_1 + 2.0 * a2_1 + 2.0 * a3_1 + a4_1)
            xs[8, l] = v2 + h6 * (a1_2 + 2.0 * a2_2 + 2.0 * a3_2 + a4_2)
            xs[9, l] = v3 + h6 * (a1_3 + 2.0 * a2_3 + 2.0 * a3_3 + a4_3)
            xs[10, l] = v4 + h6 * (a1_4 + 2.0 * a2_4 + 2.0 * a3_4 + a4_4)
            xs[11, l] = v5 + h6 * (a1_5 + 2.0 * a2_5 + 2.0 * a3_5 + a4_5)
        for g in range(ng):
            r0 = 3 * g
            e0_0 = r[r0 + 0, 0]; e0_1 = r[r0 + 0, 1]; e0_2 = r[r0 + 0, 2]; e0_3 = r[r0 + 0, 3]; e0_4 = r[r0 + 0, 4]; e0_5 = r[r0 + 0, 5]; e0_6 = r[r0 + 0, 6]; e0_7 = r[r0 + 0, 7]; e0_8 = r[r0 + 0, 8]; e0_9 = r[r0 + 0, 9]; e0_10 = r[r0 + 0, 10]; e0_11 = r[r0 + 0, 11]; e0_12 = r[r0 + 0, 12]; e0_13 = r[r0 + 0, 13]; e0_14 = r[r0 + 0, 14]; e0_15 = r[r0 + 0, 15]; e0_16 = r[r0 + 0, 16]; e0_17 = r[r0 + 0, 17]; e0_18 = r[r0 + 0, 18]; e0_19 = r[r0 + 0, 19]; e0_20 = r[r0 + 0, 20]; e0_21 = r[r0 + 0, 21]
            e1_0 = r[r0 + 1, 0]; e1_1 = r[r0 + 1, 1]; e1_2 = r[r0 + 1, 2]; e1_3 = r[r0 + 1, 3]; e1_4 = r[r0 + 1, 4]; e1_5 = r[r0 + 1, 5]; e1_6 = r[r0 + 1, 6]; e1_7 = r[r0 + 1, 7]; e1_8 = r[r0 + 1, 8]; e1_9 = r[r0 + 1, 9]; e1_10 = r[r0 + 1, 10]; e1_11 = r[r0 + 1, 11]; e1_12 = r[r0 + 1, 12]; e1_13 = r[r0 + 1, 13]; e1_14 = r[r0 + 1, 14]; e1_15 = r[r0 + 1, 15]; e1_16 = r[r0 + 1, 16]; e1_17 = r[r0 + 1, 17]; e1_18 = r[r0 + 1, 18]; e1_19 = r[r0 + 1, 19]; e1_20 = r[r0 + 1, 20]; e1_21 = r[r0 + 1, 21]
            e2_0 = r[r0 + 2, 0]; e2_1 = r[r0 + 2, 1]; e2_2 = r[r0 + 2, 2]; e2_3 = r[r0 + 2, 3]; e2_4 = r[r0 + 2, 4]; e2_5 = r[r0 + 2, 5]; e2_6 = r[r0 + 2, 6]; e2_7 = r[r0 + 2, 7]; e2_8 = r[r0 + 2, 8]; e2_9 = r[r0 + 2, 9]; e2_10 = r[r0 + 2, 10]; e2_11 = r[r0 + 2, 11]; e2_12 = r[r0 + 2, 12]; e2_13 = r[r0 + 2, 13]; e2_14 = r[r0 + 2, 14]; e2_15 = r[r0 + 2, 15]; e2_16 = r[r0 + 2, 16]; e2_17 = r[r0 + 2, 17]; e2_18 = r[r0 + 2, 18]; e2_19 = r[r0 + 2, 19]; e2_20 = r[r0 + 2, 20]; e2_21 = r[r0 + 2, 21]
            for l in range(LANES):
                o0 = e0_0 * zs[0, l] + e0_1 * zs[1, l] + e0_2 * zs[2, l] + e0_3 * zs[3, l] + e0_4 * zs[4, l] + e0_5 * zs[5, l] + e0_6 * zs[6, l] + e0_7 * zs[7, l] + e0_8 * zs[8, l] + e0_9 * zs[9, l] + e0_10 * zs[10, l] + e0_11 * zs[11, l] + e0_12 * zs[12, l] + e0_13 * zs[13, l] + e0_14 * zs[14, l] + e0_15 * zs[15, l] + e0_16 * zs[16, l] + e0_17 * zs[17, l] + e0_18 * zs[18, l] + e0_19 * zs[19, l] + e0_20 * zs[20, l] + e0_21 * zs[21, l]
                o1 = e1_0 * zs[0, l] + e1_1 * zs[1, l] + e1_2 * zs[2, l] + e1_3 * zs[3, l] + e1_4 * zs[4, l] + e1_5 * zs[5, l] + e1_6 * zs[6, l] + e1_7 * zs[7, l] + e1_8 * zs[8, l] + e1_9 * zs[9, l] + e1_10 * zs[10, l] + e1_11 * zs[11, l] + e1_12 * zs[12, l] + e1_13 * zs[13, l] + e1_14 * zs[14, l] + e1_15 * zs[15, l] + e1_16 * zs[16, l] + e1_17 * zs[17, l] + e1_18 * zs[18, l] + e1_19 * zs[19, l] + e1_20 * zs[20, l] + e1_21 * zs[21, l]
                o2 = e2_0 * zs[0, l] + e2_1 * zs[1, l] + e2_2 * zs[2, l] + e2_3 * zs[3, l] + e2_4 * zs[4, l] + e2_5 * zs[5, l] + e2_6 * zs[6, l] + e2_7 * zs[7, l] + e2_8 * zs[8, l] + e2_9 * zs[9, l] + e2_10 * zs[10, l] + e2_11 * zs[11, l] + e2_12 * zs[12, l] + e2_13 * zs[13, l] + e2_14 * zs[14, l] + e2_15 * zs[15, l] + e2_16 * zs[16, l] + e2_17 * zs[17, l] + e2_18 * zs[18, l] + e2_19 * zs[19, l] + e2_20 * zs[20, l] + e2_21 * zs[21, l]
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def nl_rk4_chunk_linear(x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """RK4 steps of the bogie with the linear creep law (and the flange spring of ``cp``).

    ka, ca (6, 6): -M^-1 K_s and -M^-1 C_s of the suspension alone; cp (12,):
    2f, 2fe, f/(mu Q), e, 1/V, gamma_e/r, k_A, k_S, delta, k_f, 1/m_0, 1/I_0;
    r (n_y padded to a multiple of 3, 22): output rows over z = [x, u, q'', guiding
    forces]. The input is read as in :func:`rk4_chunk`; other shapes as there.
    """
    for blk in prange(x.shape[1] // LANES):
        _nl_rk4_block_linear(np.int64(blk), x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax,
                             want_out, want_states, want_vmax, inv_v)

@njit(**_JIT)
def _nl_rk4_block_vj(blk, x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`nl_rk4_chunk_vj`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = r.shape[0] // 3
    xs = np.empty((12, LANES))
    zs = np.empty((22, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    k0_0 = ka[0, 0]; v0_0 = ca[0, 0]; k0_2 = ka[0, 2]; v0_2 = ca[0, 2]; k0_4 = ka[0, 4]; v0_4 = ca[0, 4]
    k1_1 = ka[1, 1]; v1_1 = ca[1, 1]; k1_2 = ka[1, 2]; v1_2 = ca[1, 2]; k1_3 = ka[1, 3]; v1_3 = ca[1, 3]; k1_4 = ka[1, 4]; v1_4 = ca[1, 4]; k1_5 = ka[1, 5]; v1_5 = ca[1, 5]
    k2_0 = ka[2, 0]; v2_0 = ca[2, 0]; k2_1 = ka[2, 1]; v2_1 = ca[2, 1]; k2_2 = ka[2, 2]; v2_2 = ca[2, 2]
    k3_1 = ka[3, 1]; v3_1 = ca[3, 1]; k3_3 = ka[3, 3]; v3_3 = ca[3, 3]
    k4_0 = ka[4, 0]; v4_0 = ca[4, 0]; k4_1 = ka[4, 1]; v4_1 = ca[4, 1]; k4_4 = ka[4, 4]; v4_4 = ca[4, 4]
    k5_1 = ka[5, 1]; v5_1 = ca[5, 1]; k5_5 = ka[5, 5]; v5_5 = ca[5, 5]
    f2 = cp[0]; f2e = cp[1]; fmq = cp[2]; ee = cp[3]; iv = cp[4]; ger = cp[5]
    pka = cp[6]; pks = cp[7]; delta = cp[8]; kf = cp[9]; im0 = cp[10]; ii0 = cp[11]
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        ef0 = eta[2 * k + n_a, l0:l0 + LANES]
        er0 = eta[2 * k, l0:l0 + LANES]
        efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]
        erh = eta[2 * k + 1, l0:l0 + LANES]
        ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]
        er1 = eta[2 * k + 2, l0:l0 + LANES]
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        for l in range(LANES):
            q0 = xs[0, l]; q1 = xs[1, l]; q2 = xs[2, l]; q3 = xs[3, l]; q4 = xs[4, l]; q5 = xs[5, l]
            v0 = xs[6, l]; v1 = xs[7, l]; v2 = xs[8, l]; v3 = xs[9, l]; v4 = xs[10, l]; v5 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]
            if want_vmax:
                dv = abs(q2 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(q4 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((v2) * inv_v - (q3))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((v4) * inv_v - (q5))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
            # stage 1
            cxy_f1 = v2 * iv - q3
            cdd_f1 = q2 - uf0
            cxx_f1 = ee * v3 * iv + ger * cdd_f1
            cfl_f1 = math.copysign(kf * max(abs(cdd_f1) - delta, 0.0), cdd_f1)
            cu_f1 = fmq * math.sqrt(cxx_f1 * cxx_f1 + cxy_f1 * cxy_f1)
            ch_f1 = 1.0 - cu_f1 * THIRD + cu_f1 * cu_f1 * NINTH_THIRD if cu_f1 < 3.0 else 1.0 / cu_f1
            latf1 = -f2 * ch_f1 * cxy_f1 - cfl_f1
            yawf1 = -f2e * ch_f1 * cxx_f1
            cxy_r1 = v4 * iv - q5
            cdd_r1 = q4 - ur0
            cxx_r1 = ee * v5 * iv + ger * cdd_r1
            cfl_r1 = math.copysign(kf * max(abs(cdd_r1) - delta, 0.0), cdd_r1)
            cu_r1 = fmq * math.sqrt(cxx_r1 * cxx_r1 + cxy_r1 * cxy_r1)
            ch_r1 = 1.0 - cu_r1 * THIRD + cu_r1 * cu_r1 * NINTH_THIRD if cu_r1 < 3.0 else 1.0 / cu_r1
            latr1 = -f2 * ch_r1 * cxy_r1 - cfl_r1
            yawr1 = -f2e * ch_r1 * cxx_r1
            a1_0 = k0_0 * q0 + k0_2 * q2 + k0_4 * q4 + v0_0 * v0 + v0_2 * v2 + v0_4 * v4
            a1_1 = k1_1 * q1 + k1_2 * q2 + k1_3 * q3 + k1_4 * q4 + k1_5 * q5 + v1_1 * v1 + v1_2 * v2 + v1_3 * v3 + v1_4 * v4 + v1_5 * v5
            a1_2 = k2_0 * q0 + k2_1 * q1 + k2_2 * q2 + v2_0 * v0 + v2_1 * v1 + v2_2 * v2 + im0 * latf1
            a1_3 = k3_1 * q1 + k3_3 * q3 + v3_1 * v1 + v3_3 * v3 + ii0 * yawf1
            a1_4 = k4_0 * q0 + k4_1 * q1 + k4_4 * q4 + v4_0 * v0 + v4_1 * v1 + v4_4 * v4 + im0 * latr1
            a1_5 = k5_1 * q1 + k5_5 * q5 + v5_1 * v1 + v5_5 * v5 + ii0 * yawr1
            zs[0, l] = q0
            zs[1, l] = q1
            zs[2, l] = q2
            zs[3, l] = q3
            zs[4, l] = q4
            zs[5, l] = q5
            zs[6, l] = v0
            zs[7, l] = v1
            zs[8, l] = v2
            zs[9, l] = v3
            zs[10, l] = v4
            zs[11, l] = v5
            zs[12, l] = uf0
            zs[13, l] = ur0
            zs[14, l] = a1_0
            zs[15, l] = a1_1
            zs[16, l] = a1_2
            zs[17, l] = a1_3
            zs[18, l] = a1_4
            zs[19, l] = a1_5
            zs[20, l] = latf1
            zs[21, l] = latr1
            # stage 2 at x + h/2 k1
            Q2_0 = q0 + h2 * v0; V2_0 = v0 + h2 * a1_0
            Q2_1 = q1 + h2 * v1; V2_1 = v1 + h2 * a1_1
            Q2_2 = q2 + h2 * v2; V2_2 = v2 + h2 * a1_2
            Q2_3 = q3 + h2 * v3; V2_3 = v3 + h2 * a1_3
            Q2_4 = q4 + h2 * v4; V2_4 = v4 + h2 * a1_4
            Q2_5 = q5 + h2 * v5; V2_5 = v5 + h2 * a1_5
            cxy_f2 = V2_2 * iv - Q2_3
            cdd_f2 = Q2_2 - ufh
            cxx_f2 = ee * V2_3 * iv + ger * cdd_f2
            cfl_f2 = math.copysign(kf * max(abs(cdd_f2) - delta, 0.0), cdd_f2)
            cu_f2 = fmq * math.sqrt(cxx_f2 * cxx_f2 + cxy_f2 * cxy_f2)
            ch_f2 = 1.0 - cu_f2 * THIRD + cu_f2 * cu_f2 * NINTH_THIRD if cu_f2 < 3.0 else 1.0 / cu_f2
            latf2 = -f2 * ch_f2 * cxy_f2 - cfl_f2
            yawf2 = -f2e * ch_f2 * cxx_f2
            cxy_r2 = V2_4 * iv - Q2_5
            cdd_r2 = Q2_4 - urh
            cxx_r2 = ee * V2_5 * iv + ger * cdd_r2
            cfl_r2 = math.copysign(kf * max(abs(cdd_r2) - delta, 0.0), cdd_r2)
            cu_r2 = fmq * math.sqrt(cxx_r2 * cxx_r2 + cxy_r2 * cxy_r2)
            ch_r2 = 1.0 - cu_r2 * THIRD + cu_r2 * cu_r2 * NINTH_THIRD if cu_r2 < 3.0 else 1.0 / cu_r2
            latr2 = -f2 * ch_r2 * cxy_r2 - cfl_r2
            yawr2 = -f2e * ch_r2 * cxx_r2
            a2_0 = k0_0 * Q2_0 + k0_2 * Q2_2 + k0_4 * Q2_4 + v0_0 * V2_0 + v0_2 * V2_2 + v0_4 * V2_4
            a2_1 = k1_1 * Q2_1 + k1_2 * Q2_2 + k1_3 * Q2_3 + k1_4 * Q2_4 + k1_5 * Q2_5 + v1_1 * V2_1 + v1_2 * V2_2 + v1_3 * V2_3 + v1_4 * V2_4 + v1_5 * V2_5
            a2_2 = k2_0 * Q2_0 + k2_1 * Q2_1 + k2_2 * Q2_2 + v2_0 * V2_0 + v2_1 * V2_1 + v2_2 * V2_2 + im0 * latf2
            a2_3 = k3_1 * Q2_1 + k3_3 * Q2_3 + v3_1 * V2_1 + v3_3 * V2_3 + ii0 * yawf2
            a2_4 = k4_0 * Q2_0 + k4_1 * Q2_1 + k4_4 * Q2_4 + v4_0 * V2_0 + v4_1 * V2_1 + v4_4 * V2_4 + im0 * latr2
            a2_5 = k5_1 * Q2_1 + k5_5 * Q2_5 + v5_1 * V2_1 + v5_5 * V2_5 + ii0 * yawr2
            # stage 3 at x + h/2 k2
            Q3_0 = q0 + h2 * V2_0; V3_0 = v0 + h2 * a2_0
            Q3_1 = q1 + h2 * V2_1; V3_1 = v1 + h2 * a2_1
            Q3_2 = q2 + h2 * V2_2; V3_2 = v2 + h2 * a2_2
            Q3_3 = q3 + h2 * V2_3; V3_3 = v3 + h2 * a2_3
            Q3_4 = q4 + h2 * V2_4; V3_4 = v4 + h2 * a2_4
            Q3_5 = q5 + h2 * V2_5; V3_5 = v5 + h2 * a2_5
            cxy_f3 = V3_2 * iv - Q3_3
            cdd_f3 = Q3_2 - ufh
            cxx_f3 = ee * V3_3 * iv + ger * cdd_f3
            cfl_f3 = math.copysign(kf * max(abs(cdd_f3) - delta, 0.0), cdd_f3)
            cu_f3 = fmq * math.sqrt(cxx_f3 * cxx_f3 + cxy_f3 * cxy_f3)
            ch_f3 = 1.0 - cu_f3 * THIRD + cu_f3 * cu_f3 * NINTH_THIRD if cu_f3 < 3.0 else 1.0 / cu_f3
            latf3 = -f2 * ch_f3 * cxy_f3 - cfl_f3
            yawf3 = -f2e * ch_f3 * cxx_f3
            cxy_r3 = V3_4 * iv - Q3_5
            cdd_r3 = Q3_4 - urh
            cxx_r3 = ee * V3_5 * iv + ger * cdd_r3
            cfl_r3 = math.copysign(kf * max(abs(cdd_r3) - delta, 0.0), cdd_r3)
            cu_r3 = fmq * math.sqrt(cxx_r3 * cxx_r3 + cxy_r3 * cxy_r3)
            ch_r3 = 1.0 - cu_r3 * THIRD + cu_r3 * cu_r3 * NINTH_THIRD if cu_r3 < 3.0 else 1.0 / cu_r3
            latr3 = -f2 * ch_r3 * cxy_r3 - cfl_r3
            yawr3 = -f2e * ch_r3 * cxx_r3
            a3_0 = k0_0 * Q3_0 + k0_2 * Q3_2 + k0_4 * Q3_4 + v0_0 * V3_0 + v0_2 * V3_2 + v0_4 * V3_4
            a3_1 = k1_1 * Q3_1 + k1_2 * Q3_2 + k1_3 * Q3_3 + k1_4 * Q3_4 + k1_5 * Q3_5 + v1_1 * V3_1 + v1_2 * V3_2 + v1_3 * V3_3 + v1_4 * V3_4 + v1_5 * V3_5
            a3_2 = k2_0 * Q3_0 + k2_1 * Q3_1 + k2_2 * Q3_2 + v2_0 * V3_0 + v2_1 * V3_1 + v2_2 * V3_2 + im0 * latf3
            a3_3 = k3_1 * Q3_1 + k3_3 * Q3_3 + v3_1 * V3_1 + v3_3 * V3_3 + ii0 * yawf3
            a3_4 = k4_0 * Q3_0 + k4_1 * Q3_1 + k4_4 * Q3_4 + v4_0 * V3_0 + v4_1 * V3_1 + v4_4 * V3_4 + im0 * latr3
            a3_5 = k5_1 * Q3_1 + k5_5 * Q3_5 + v5_1 * V3_1 + v5_5 * V3_5 + ii0 * yawr3
            # stage 4 at x + h k3
            Q4_0 = q0 + h * V3_0; V4_0 = v0 + h * a3_0
            Q4_1 = q1 + h * V3_1; V4_1 = v1 + h * a3_1
            Q4_2 = q2 + h * V3_2; V4_2 = v2 + h * a3_2
            Q4_3 = q3 + h * V3_3; V4_3 = v3 + h * a3_3
            Q4_4 = q4 + h * V3_4; V4_4 = v4 + h * a3_4
            Q4_5 = q5 + h * V3_5; V4_5 = v5 + h * a3_5
            cxy_f4 = V4_2 * iv - Q4_3
            cdd_f4 = Q4_2 - uf1
            cxx_f4 = ee * V4_3 * iv + ger * cdd_f4
            cfl_f4 = math.copysign(kf * max(abs(cdd_f4) - delta, 0.0), cdd_f4)
            cu_f4 = fmq * math.sqrt(cxx_f4 * cxx_f4 + cxy_f4 * cxy_f4)
            ch_f4 = 1.0 - cu_f4 * THIRD + cu_f4 * cu_f4 * NINTH_THIRD if cu_f4 < 3.0 else 1.0 / cu_f4
            latf4 = -f2 * ch_f4 * cxy_f4 - cfl_f4
            yawf4 = -f2e * ch_f4 * cxx_f4
            cxy_r4 = V4_4 * iv - Q4_5
            cdd_r4 = Q4_4 - ur1
            cxx_r4 = ee * V4_5 * iv + ger * cdd_r4
            cfl_r4 = math.copysign(kf * max(abs(cdd_r4) - delta, 0.0), cdd_r4)
            cu_r4 = fmq * math.sqrt(cxx_r4 * cxx_r4 + cxy_r4 * cxy_r4)
            ch_r4 = 1.0 - cu_r4 * THIRD + cu_r4 * cu_r4 * NINTH_THIRD if cu_r4 < 3.0 else 1.0 / cu_r4
            latr4 = -f2 * ch_r4 * cxy_r4 - cfl_r4
            yawr4 = -f2e * ch_r4 * cxx_r4
            a4_0 = k0_0 * Q4_0 + k0_2 * Q4_2 + k0_4 * Q4_4 + v0_0 * V4_0 + v0_2 * V4_2 + v0_4 * V4_4
            a4_1 = k1_1 * Q4_1 + k1_2 * Q4_2 + k1_3 * Q4_3 + k1_4 * Q4_4 + k1_5 * Q4_5 + v1_1 * V4_1 + v1_2 * V4_2 + v1_3 * V4_3 + v1_4 * V4_4 + v1_5 * V4_5
            a4_2 = k2_0 * Q4_0 + k2_1 * Q4_1 + k2_2 * Q4_2 + v2_0 * V4_0 + v2_1 * V4_1 + v2_2 * V4_2 + im0 * latf4
            a4_3 = k3_1 * Q4_1 + k3_3 * Q4_3 + v3_1 * V4_1 + v3_3 * V4_3 + ii0 * yawf4
            a4_4 = k4_0 * Q4_0 + k4_1 * Q4_1 + k4_4 * Q4_4 + v4_0 * V4_0 + v4_1 * V4_1 + v4_4 * V4_4 + im0 * latr4
            a4_5 = k5_1 * Q4_1 + k5_5 * Q4_5 + v5_1 * V4_1 + v5_5 * V4_5 + ii0 * yawr4
            # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
            xs[0, l] = q0 + h6 * (v0 + 2.0 * V2_0 + 2.0 * V3_0 + V4_0)
            xs[1, l] = q1 + h6 * (v1 + 2.0 * V2_1 + 2.0 * V3_1 + V4_1)
            xs[2, l] = q2 + h6 * (v2 + 2.0 * V2_2 + 2.0 * V3_2 + V4_2)
            xs[3, l] = q3 + h6 * (v3 + 2.0 * V2_3 + 2.0 * V3_3 + V4_3)
            xs[4, l] = q4 + h6 * (v4 + 2.0 * V2_4 + 2.0 * V3_4 + V4_4)
            xs[5, l] = q5 + h6 * (v5 + 2.0 * V2_5 + 2.0 * V3_5 + V4_5)
            xs[6, l] = v0 + h6 * (a1_0 + 2.0 * a2_0 + 2.0 * a3_0 + a4_0)
            xs[7, l] = v1 + h6 * (a1_1 + 2.0 * a2_1 + 2.0 * a3_1 + a4_1)
            xs[8, l] = v2 + h6 * (a1_2 + 2.0 * a2_2 + 2.0 * a3_2 + a4_2)
            xs[9, l] = v3 + h6 * (a1_3 + 2.0 * a2_3 + 2.0 * a3_3 + a4_3)
            xs[10, l] = v4 + h6 * (a1_4 + 2.0 * a2_4 + 2.0 * a3_4 + a4_4)
            xs[11, l] = v5 + h6 * (a1_5 + 2.0 * a2_5 + 2.0 * a3_5 + a4_5)
        for g in range(ng):
            r0 = 3 * g
            e0_0 = r[r0 + 0, 0]; e0_1 = r[r0 + 0, 1]; e0_2 = r[r0 + 0, 2]; e0_3 = r[r0 + 0, 3]; e0_4 = r[r0 + 0, 4]; e0_5 = r[r0 + 0, 5]; e0_6 = r[r0 + 0, 6]; e0_7 = r[r0 + 0, 7]; e0_8 = r[r0 + 0, 8]; e0_9 = r[r0 + 0, 9]; e0_10 = r[r0 + 0, 10]; e0_11 = r[r0 + 0, 11]; e0_12 = r[r0 + 0, 12]; e0_13 = r[r0 + 0, 13]; e0_14 = r[r0 + 0, 14]; e0_15 = r[r0 + 0, 15]; e0_16 = r[r0 + 0, 16]; e0_17 = r[r0 + 0, 17]; e0_18 = r[r0 + 0, 18]; e0_19 = r[r0 + 0, 19]; e0_20 = r[r0 + 0, 20]; e0_21 = r[r0 + 0, 21]
            e1_0 = r[r0 + 1, 0]; e1_1 = r[r0 + 1, 1]; e1_2 = r[r0 + 1, 2]; e1_3 = r[r0 + 1, 3]; e1_4 = r[r0 + 1, 4]; e1_5 = r[r0 + 1, 5]; e1_6 = r[r0 + 1, 6]; e1_7 = r[r0 + 1, 7]; e1_8 = r[r0 + 1, 8]; e1_9 = r[r0 + 1, 9]; e1_10 = r[r0 + 1, 10]; e1_11 = r[r0 + 1, 11]; e1_12 = r[r0 + 1, 12]; e1_13 = r[r0 + 1, 13]; e1_14 = r[r0 + 1, 14]; e1_15 = r[r0 + 1, 15]; e1_16 = r[r0 + 1, 16]; e1_17 = r[r0 + 1, 17]; e1_18 = r[r0 + 1, 18]; e1_19 = r[r0 + 1, 19]; e1_20 = r[r0 + 1, 20]; e1_21 = r[r0 + 1, 21]
            e2_0 = r[r0 + 2, 0]; e2_1 = r[r0 + 2, 1]; e2_2 = r[r0 + 2, 2]; e2_3 = r[r0 + 2, 3]; e2_4 = r[r0 + 2, 4]; e2_5 = r[r0 + 2, 5]; e2_6 = r[r0 + 2, 6]; e2_7 = r[r0 + 2, 7]; e2_8 = r[r0 + 2, 8]; e2_9 = r[r0 + 2, 9]; e2_10 = r[r0 + 2, 10]; e2_11 = r[r0 + 2, 11]; e2_12 = r[r0 + 2, 12]; e2_13 = r[r0 + 2, 13]; e2_14 = r[r0 + 2, 14]; e2_15 = r[r0 + 2, 15]; e2_16 = r[r0 + 2, 16]; e2_17 = r[r0 + 2, 17]; e2_18 = r[r0 + 2, 18]; e2_19 = r[r0 + 2, 19]; e2_20 = r[r0 + 2, 20]; e2_21 = r[r0 + 2, 21]
            for l in range(LANES):
                o0 = e0_0 * zs[0, l] + e0_1 * zs[1, l] + e0_2 * zs[2, l] + e0_3 * zs[3, l] + e0_4 * zs[4, l] + e0_5 * zs[5, l] + e0_6 * zs[6, l] + e0_7 * zs[7, l] + e0_8 * zs[8, l] + e0_9 * zs[9, l] + e0_10 * zs[10, l] + e0_11 * zs[11, l] + e0_12 * zs[12, l] + e0_13 * zs[13, l] + e0_14 * zs[14, l] + e0_15 * zs[15, l] + e0_16 * zs[16, l] + e0_17 * zs[17, l] + e0_18 * zs[18, l] + e0_19 * zs[19, l] + e0_20 * zs[20, l] + e0_21 * zs[21, l]
                o1 = e1_0 * zs[0, l] + e1_1 * zs[1, l] + e1_2 * zs[2, l] + e1_3 * zs[3, l] + e1_4 * zs[4, l] + e1_5 * zs[5, l] + e1_6 * zs[6, l] + e1_7 * zs[7, l] + e1_8 * zs[8, l] + e1_9 * zs[9, l] + e1_10 * zs[10, l] + e1_11 * zs[11, l] + e1_12 * zs[12, l] + e1_13 * zs[13, l] + e1_14 * zs[14, l] + e1_15 * zs[15, l] + e1_16 * zs[16, l] + e1_17 * zs[17, l] + e1_18 * zs[18, l] + e1_19 * zs[19, l] + e1_20 * zs[20, l] + e1_21 * zs[21, l]
                o2 = e2_0 * zs[0, l] + e2_1 * zs[1, l] + e2_2 * zs[2, l] + e2_3 * zs[3, l] + e2_4 * zs[4, l] + e2_5 * zs[5, l] + e2_6 * zs[6, l] + e2_7 * zs[7, l] + e2_8 * zs[8, l] + e2_9 * zs[9, l] + e2_10 * zs[10, l] + e2_11 * zs[11, l] + e2_12 * zs[12, l] + e2_13 * zs[13, l] + e2_14 * zs[14, l] + e2_15 * zs[15, l] + e2_16 * zs[16, l] + e2_17 * zs[17, l] + e2_18 * zs[18, l] + e2_19 * zs[19, l] + e2_20 * zs[20, l] + e2_21 * zs[21, l]
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def nl_rk4_chunk_vj(x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """RK4 steps of the bogie with the vermeulen-johnson creep law (and the flange spring of ``cp``).

    ka, ca (6, 6): -M^-1 K_s and -M^-1 C_s of the suspension alone; cp (12,):
    2f, 2fe, f/(mu Q), e, 1/V, gamma_e/r, k_A, k_S, delta, k_f, 1/m_0, 1/I_0;
    r (n_y padded to a multiple of 3, 22): output rows over z = [x, u, q'', guiding
    forces]. The input is read as in :func:`rk4_chunk`; other shapes as there.
    """
    for blk in prange(x.shape[1] // LANES):
        _nl_rk4_block_vj(np.int64(blk), x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax,
                             want_out, want_states, want_vmax, inv_v)

@njit(**_JIT)
def _nl_rk4_block_polach(blk, x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """One block of LANES lanes of :func:`nl_rk4_chunk_polach`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = r.shape[0] // 3
    xs = np.empty((12, LANES))
    zs = np.empty((22, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(12):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(ny):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    vm0 = np.zeros(LANES)
    vm1 = np.zeros(LANES)
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]; vm1[l] = vmax[1, l0 + l]
    k0_0 = ka[0, 0]; v0_0 = ca[0, 0]; k0_2 = ka[0, 2]; v0_2 = ca[0, 2]; k0_4 = ka[0, 4]; v0_4 = ca[0, 4]
    k1_1 = ka[1, 1]; v1_1 = ca[1, 1]; k1_2 = ka[1, 2]; v1_2 = ca[1, 2]; k1_3 = ka[1, 3]; v1_3 = ca[1, 3]; k1_4 = ka[1, 4]; v1_4 = ca[1, 4]; k1_5 = ka[1, 5]; v1_5 = ca[1, 5]
    k2_0 = ka[2, 0]; v2_0 = ca[2, 0]; k2_1 = ka[2, 1]; v2_1 = ca[2, 1]; k2_2 = ka[2, 2]; v2_2 = ca[2, 2]
    k3_1 = ka[3, 1]; v3_1 = ca[3, 1]; k3_3 = ka[3, 3]; v3_3 = ca[3, 3]
    k4_0 = ka[4, 0]; v4_0 = ca[4, 0]; k4_1 = ka[4, 1]; v4_1 = ca[4, 1]; k4_4 = ka[4, 4]; v4_4 = ca[4, 4]
    k5_1 = ka[5, 1]; v5_1 = ca[5, 1]; k5_5 = ka[5, 5]; v5_5 = ca[5, 5]
    f2 = cp[0]; f2e = cp[1]; fmq = cp[2]; ee = cp[3]; iv = cp[4]; ger = cp[5]
    pka = cp[6]; pks = cp[7]; delta = cp[8]; kf = cp[9]; im0 = cp[10]; ii0 = cp[11]
    kza = QUARTER_PI * fmq * pka; kzs = QUARTER_PI * fmq * pks; hka = 0.5 * pka; hks = 0.5 * pks
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        ef0 = eta[2 * k + n_a, l0:l0 + LANES]
        er0 = eta[2 * k, l0:l0 + LANES]
        efh = eta[2 * k + 1 + n_a, l0:l0 + LANES]
        erh = eta[2 * k + 1, l0:l0 + LANES]
        ef1 = eta[2 * k + 2 + n_a, l0:l0 + LANES]
        er1 = eta[2 * k + 2, l0:l0 + LANES]
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        for l in range(LANES):
            q0 = xs[0, l]; q1 = xs[1, l]; q2 = xs[2, l]; q3 = xs[3, l]; q4 = xs[4, l]; q5 = xs[5, l]
            v0 = xs[6, l]; v1 = xs[7, l]; v2 = xs[8, l]; v3 = xs[9, l]; v4 = xs[10, l]; v5 = xs[11, l]
            uf0 = ef0[l]; ur0 = er0[l]; ufh = efh[l]; urh = erh[l]; uf1 = ef1[l]; ur1 = er1[l]
            if want_vmax:
                dv = abs(q2 - uf0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs(q4 - ur0)
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((v2) * inv_v - (q3))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs((v4) * inv_v - (q5))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
            # stage 1
            cxy_f1 = v2 * iv - q3
            cdd_f1 = q2 - uf0
            cxx_f1 = ee * v3 * iv + ger * cdd_f1
            cfl_f1 = math.copysign(kf * max(abs(cdd_f1) - delta, 0.0), cdd_f1)
            cxi_f1 = math.sqrt(cxx_f1 * cxx_f1 + cxy_f1 * cxy_f1)
            cza_f1 = kza * cxi_f1; czs_f1 = kzs * cxi_f1
            cbig_f1 = czs_f1 > T3P8; cmid_f1 = czs_f1 > TP8
            cn_f1 = -1.0 if cbig_f1 else ((czs_f1 - 1.0) if cmid_f1 else czs_f1)
            cd_f1 = czs_f1 if cbig_f1 else ((czs_f1 + 1.0) if cmid_f1 else 1.0)
            cy0_f1 = PIO2 if cbig_f1 else (PIO4 if cmid_f1 else 0.0)
            cn1_f1 = cn_f1 if cmid_f1 else 1.0; cz1_f1 = czs_f1 if cmid_f1 else 1.0
            ct_f1 = cn_f1 * cn_f1; cs_f1 = cd_f1 * cd_f1
            ct2_f1 = ct_f1 * ct_f1; cs2_f1 = cs_f1 * cs_f1
            cpp_f1 = (ATAN_P0 * cs_f1 + ATAN_P1 * ct_f1) * cs2_f1 + (ATAN_P2 * cs_f1 + ATAN_P3 * ct_f1) * ct2_f1
            cqq_f1 = ((cs_f1 + ATAN_Q1 * ct_f1) * cs2_f1 + (ATAN_Q2 * cs_f1 + ATAN_Q3 * ct_f1) * ct2_f1) * cs_f1
            can_f1 = cy0_f1 * cd_f1 * cqq_f1 + cn1_f1 * (cqq_f1 + ct_f1 * cpp_f1)
            cad_f1 = cd_f1 * cqq_f1 * cz1_f1
            c1z_f1 = 1.0 + cza_f1 * cza_f1
            ch_f1 = (hka * cad_f1 + hks * can_f1 * c1z_f1) / (c1z_f1 * cad_f1)
            latf1 = -f2 * ch_f1 * cxy_f1 - cfl_f1
            yawf1 = -f2e * ch_f1 * cxx_f1
            cxy_r1 = v4 * iv - q5
            cdd_r1 = q4 - ur0
            cxx_r1 = ee * v5 * iv + ger * cdd_r1
            cfl_r1 = math.copysign(kf * max(abs(cdd_r1) - delta, 0.0), cdd_r1)
            cxi_r1 = math.sqrt(cxx_r1 * cxx_r1 + cxy_r1 * cxy_r1)
            cza_r1 = kza * cxi_r1; czs_r1 = kzs * cxi_r1
            cbig_r1 = czs_r1 > T3P8; cmid_r1 = czs_r1 > TP8
            cn_r1 = -1.0 if cbig_r1 else ((czs_r1 - 1.0) if cmid_r1 else czs_r1)
            cd_r1 = czs_r1 if cbig_r1 else ((czs_r1 + 1.0) if cmid_r1 else 1.0)
            cy0_r1 = PIO2 if cbig_r1 else (PIO4 if cmid_r1 else 0.0)
            cn1_r1 = cn_r1 if cmid_r1 else 1.0; cz1_r1 = czs_r1 if cmid_r1 else 1.0
            ct_r1 = cn_r1 * cn_r1; cs_r1 = cd_r1 * cd_r1
            ct2_r1 = ct_r1 * ct_r1; cs2_r1 = cs_r1 * cs_r1
            cpp_r1 = (ATAN_P0 * cs_r1 + ATAN_P1 * ct_r1) * cs2_r1 + (ATAN_P2 * cs_r1 + ATAN_P3 * ct_r1) * ct2_r1
            cqq_r1 = ((cs_r1 + ATAN_Q1 * ct_r1) * cs2_r1 + (ATAN_Q2 * cs_r1 + ATAN_Q3 * ct_r1) * ct2_r1) * cs_r1
            can_r1 = cy0_r1 * cd_r1 * cqq_r1 + cn1_r1 * (cqq_r1 + ct_r1 * cpp_r1)
            cad_r1 = cd_r1 * cqq_r1 * cz1_r1
            c1z_r1 = 1.0 + cza_r1 * cza_r1
            ch_r1 = (hka * cad_r1 + hks * can_r1 * c1z_r1) / (c1z_r1 * cad_r1)
            latr1 = -f2 * ch_r1 * cxy_r1 - cfl_r1
            yawr1 = -f2e * ch_r1 * cxx_r1
            a1_0 = k0_0 * q0 + k0_2 * q2 + k0_4 * q4 + v0_0 * v0 + v0_2 * v2 + v0_4 * v4
            a1_1 = k1_1 * q1 + k1_2 * q2 + k1_3 * q3 + k1_4 * q4 + k1_5 * q5 + v1_1 * v1 + v1_2 * v2 + v1_3 * v3 + v1_4 * v4 + v1_5 * v5
            a1_2 = k2_0 * q0 + k2_1 * q1 + k2_2 * q2 + v2_0 * v0 + v2_1 * v1 + v2_2 * v2 + im0 * latf1
            a1_3 = k3_1 * q1 + k3_3 * q3 + v3_1 * v1 + v3_3 * v3 + ii0 * yawf1
            a1_4 = k4_0 * q0 + k4_1 * q1 + k4_4 * q4 + v4_0 * v0 + v4_1 * v1 + v4_4 * v4 + im0 * latr1
            a1_5 = k5_1 * q1 + k5_5 * q5 + v5_1 * v1 + v5_5 * v5 + ii0 * yawr1
            zs[0, l] = q0
            zs[1, l] = q1
            zs[2, l] = q2
            zs[3, l] = q3
            zs[4, l] = q4
            zs[5, l] = q5
            zs[6, l] = v0
            zs[7, l] = v1
            zs[8, l] = v2
            zs[9, l] = v3
            zs[10, l] = v4
            zs[11, l] = v5
            zs[12, l] = uf0
            zs[13, l] = ur0
            zs[14, l] = a1_0
            zs[15, l] = a1_1
            zs[16, l] = a1_2
            zs[17, l] = a1_3
            zs[18, l] = a1_4
            zs[19, l] = a1_5
            zs[20, l] = latf1
            zs[21, l] = latr1
            # stage 2 at x + h/2 k1
            Q2_0 = q0 + h2 * v0; V2_0 = v0 + h2 * a1_0
            Q2_1 = q1 + h2 * v1; V2_1 = v1 + h2 * a1_1
            Q2_2 = q2 + h2 * v2; V2_2 = v2 + h2 * a1_2
            Q2_3 = q3 + h2 * v3; V2_3 = v3 + h2 * a1_3
            Q2_4 = q4 + h2 * v4; V2_4 = v4 + h2 * a1_4
            Q2_5 = q5 + h2 * v5; V2_5 = v5 + h2 * a1_5
            cxy_f2 = V2_2 * iv - Q2_3
            cdd_f2 = Q2_2 - ufh
            cxx_f2 = ee * V2_3 * iv + ger * cdd_f2
            cfl_f2 = math.copysign(kf * max(abs(cdd_f2) - delta, 0.0), cdd_f2)
            cxi_f2 = math.sqrt(cxx_f2 * cxx_f2 + cxy_f2 * cxy_f2)
            cza_f2 = kza * cxi_f2; czs_f2 = kzs * cxi_f2
            cbig_f2 = czs_f2 > T3P8; cmid_f2 = czs_f2 > TP8
            cn_f2 = -1.0 if cbig_f2 else ((czs_f2 - 1.0) if cmid_f2 else czs_f2)
            cd_f2 = czs_f2 if cbig_f2 else ((czs_f2 + 1.0) if cmid_f2 else 1.0)
            cy0_f2 = PIO2 if cbig_f2 else (PIO4 if cmid_f2 else 0.0)
            cn1_f2 = cn_f2 if cmid_f2 else 1.0; cz1_f2 = czs_f2 if cmid_f2 else 1.0
            ct_f2 = cn_f2 * cn_f2; cs_f2 = cd_f2 * cd_f2
            ct2_f2 = ct_f2 * ct_f2; cs2_f2 = cs_f2 * cs_f2
            cpp_f2 = (ATAN_P0 * cs_f2 + ATAN_P1 * ct_f2) * cs2_f2 + (ATAN_P2 * cs_f2 + ATAN_P3 * ct_f2) * ct2_f2
            cqq_f2 = ((cs_f2 + ATAN_Q1 * ct_f2) * cs2_f2 + (ATAN_Q2 * cs_f2 + ATAN_Q3 * ct_f2) * ct2_f2) * cs_f2
            can_f2 = cy0_f2 * cd_f2 * cqq_f2 + cn1_f2 * (cqq_f2 + ct_f2 * cpp_f2)
            cad_f2 = cd_f2 * cqq_f2 * cz1_f2
            c1z_f2 = 1.0 + cza_f2 * cza_f2
            ch_f2 = (hka * cad_f2 + hks * can_f2 * c1z_f2) / (c1z_f2 * cad_f2)
            latf2 = -f2 * ch_f2 * cxy_f2 - cfl_f2
            yawf2 = -f2e * ch_f2 * cxx_f2
            cxy_r2 = V2_4 * iv - Q2_5
            cdd_r2 = Q2_4 - urh
            cxx_r2 = ee * V2_5 * iv + ger * cdd_r2
            cfl_r2 = math.copysign(kf * max(abs(cdd_r2) - delta, 0.0), cdd_r2)
            cxi_r2 = math.sqrt(cxx_r2 * cxx_r2 + cxy_r2 * cxy_r2)
            cza_r2 = kza * cxi_r2; czs_r2 = kzs * cxi_r2
            cbig_r2 = czs_r2 > T3P8; cmid_r2 = czs_r2 > TP8
            cn_r2 = -1.0 if cbig_r2 else ((czs_r2 - 1.0) if cmid_r2 else czs_r2)
            cd_r2 = czs_r2 if cbig_r2 else ((czs_r2 + 1.0) if cmid_r2 else 1.0)
            cy0_r2 = PIO2 if cbig_r2 else (PIO4 if cmid_r2 else 0.0)
            cn1_r2 = cn_r2 if cmid_r2 else 1.0; cz1_r2 = czs_r2 if cmid_r2 else 1.0
            ct_r2 = cn_r2 * cn_r2; cs_r2 = cd_r2 * cd_r2
            ct2_r2 = ct_r2 * ct_r2; cs2_r2 = cs_r2 * cs_r2
            cpp_r2 = (ATAN_P0 * cs_r2 + ATAN_P1 * ct_r2) * cs2_r2 + (ATAN_P2 * cs_r2 + ATAN_P3 * ct_r2) * ct2_r2
            cqq_r2 = ((cs_r2 + ATAN_Q1 * ct_r2) * cs2_r2 + (ATAN_Q2 * cs_r2 + ATAN_Q3 * ct_r2) * ct2_r2) * cs_r2
            can_r2 = cy0_r2 * cd_r2 * cqq_r2 + cn1_r2 * (cqq_r2 + ct_r2 * cpp_r2)
            cad_r2 = cd_r2 * cqq_r2 * cz1_r2
            c1z_r2 = 1.0 + cza_r2 * cza_r2
            ch_r2 = (hka * cad_r2 + hks * can_r2 * c1z_r2) / (c1z_r2 * cad_r2)
            latr2 = -f2 * ch_r2 * cxy_r2 - cfl_r2
            yawr2 = -f2e * ch_r2 * cxx_r2
            a2_0 = k0_0 * Q2_0 + k0_2 * Q2_2 + k0_4 * Q2_4 + v0_0 * V2_0 + v0_2 * V2_2 + v0_4 * V2_4
            a2_1 = k1_1 * Q2_1 + k1_2 * Q2_2 + k1_3 * Q2_3 + k1_4 * Q2_4 + k1_5 * Q2_5 + v1_1 * V2_1 + v1_2 * V2_2 + v1_3 * V2_3 + v1_4 * V2_4 + v1_5 * V2_5
            a2_2 = k2_0 * Q2_0 + k2_1 * Q2_1 + k2_2 * Q2_2 + v2_0 * V2_0 + v2_1 * V2_1 + v2_2 * V2_2 + im0 * latf2
            a2_3 = k3_1 * Q2_1 + k3_3 * Q2_3 + v3_1 * V2_1 + v3_3 * V2_3 + ii0 * yawf2
            a2_4 = k4_0 * Q2_0 + k4_1 * Q2_1 + k4_4 * Q2_4 + v4_0 * V2_0 + v4_1 * V2_1 + v4_4 * V2_4 + im0 * latr2
            a2_5 = k5_1 * Q2_1 + k5_5 * Q2_5 + v5_1 * V2_1 + v5_5 * V2_5 + ii0 * yawr2
            # stage 3 at x + h/2 k2
            Q3_0 = q0 + h2 * V2_0; V3_0 = v0 + h2 * a2_0
            Q3_1 = q1 + h2 * V2_1; V3_1 = v1 + h2 * a2_1
            Q3_2 = q2 + h2 * V2_2; V3_2 = v2 + h2 * a2_2
            Q3_3 = q3 + h2 * V2_3; V3_3 = v3 + h2 * a2_3
            Q3_4 = q4 + h2 * V2_4; V3_4 = v4 + h2 * a2_4
            Q3_5 = q5 + h2 * V2_5; V3_5 = v5 + h2 * a2_5
            cxy_f3 = V3_2 * iv - Q3_3
            cdd_f3 = Q3_2 - ufh
            cxx_f3 = ee * V3_3 * iv + ger * cdd_f3
            cfl_f3 = math.copysign(kf * max(abs(cdd_f3) - delta, 0.0), cdd_f3)
            cxi_f3 = math.sqrt(cxx_f3 * cxx_f3 + cxy_f3 * cxy_f3)
            cza_f3 = kza * cxi_f3; czs_f3 = kzs * cxi_f3
            cbig_f3 = czs_f3 > T3P8; cmid_f3 = czs_f3 > TP8
            cn_f3 = -1.0 if cbig_f3 else ((czs_f3 - 1.0) if cmid_f3 else czs_f3)
            cd_f3 = czs_f3 if cbig_f3 else ((czs_f3 + 1.0) if cmid_f3 else 1.0)
            cy0_f3 = PIO2 if cbig_f3 else (PIO4 if cmid_f3 else 0.0)
            cn1_f3 = cn_f3 if cmid_f3 else 1.0; cz1_f3 = czs_f3 if cmid_f3 else 1.0
            ct_f3 = cn_f3 * cn_f3; cs_f3 = cd_f3 * cd_f3
            ct2_f3 = ct_f3 * ct_f3; cs2_f3 = cs_f3 * cs_f3
            cpp_f3 = (ATAN_P0 * cs_f3 + ATAN_P1 * ct_f3) * cs2_f3 + (ATAN_P2 * cs_f3 + ATAN_P3 * ct_f3) * ct2_f3
            cqq_f3 = ((cs_f3 + ATAN_Q1 * ct_f3) * cs2_f3 + (ATAN_Q2 * cs_f3 + ATAN_Q3 * ct_f3) * ct2_f3) * cs_f3
            can_f3 = cy0_f3 * cd_f3 * cqq_f3 + cn1_f3 * (cqq_f3 + ct_f3 * cpp_f3)
            cad_f3 = cd_f3 * cqq_f3 * cz1_f3
            c1z_f3 = 1.0 + cza_f3 * cza_f3
            ch_f3 = (hka * cad_f3 + hks * can_f3 * c1z_f3) / (c1z_f3 * cad_f3)
            latf3 = -f2 * ch_f3 * cxy_f3 - cfl_f3
            yawf3 = -f2e * ch_f3 * cxx_f3
            cxy_r3 = V3_4 * iv - Q3_5
            cdd_r3 = Q3_4 - urh
            cxx_r3 = ee * V3_5 * iv + ger * cdd_r3
            cfl_r3 = math.copysign(kf * max(abs(cdd_r3) - delta, 0.0), cdd_r3)
            cxi_r3 = math.sqrt(cxx_r3 * cxx_r3 + cxy_r3 * cxy_r3)
            cza_r3 = kza * cxi_r3; czs_r3 = kzs * cxi_r3
            cbig_r3 = czs_r3 > T3P8; cmid_r3 = czs_r3 > TP8
            cn_r3 = -1.0 if cbig_r3 else ((czs_r3 - 1.0) if cmid_r3 else czs_r3)
            cd_r3 = czs_r3 if cbig_r3 else ((czs_r3 + 1.0) if cmid_r3 else 1.0)
            cy0_r3 = PIO2 if cbig_r3 else (PIO4 if cmid_r3 else 0.0)
            cn1_r3 = cn_r3 if cmid_r3 else 1.0; cz1_r3 = czs_r3 if cmid_r3 else 1.0
            ct_r3 = cn_r3 * cn_r3; cs_r3 = cd_r3 * cd_r3
            ct2_r3 = ct_r3 * ct_r3; cs2_r3 = cs_r3 * cs_r3
            cpp_r3 = (ATAN_P0 * cs_r3 + ATAN_P1 * ct_r3) * cs2_r3 + (ATAN_P2 * cs_r3 + ATAN_P3 * ct_r3) * ct2_r3
            cqq_r3 = ((cs_r3 + ATAN_Q1 * ct_r3) * cs2_r3 + (ATAN_Q2 * cs_r3 + ATAN_Q3 * ct_r3) * ct2_r3) * cs_r3
            can_r3 = cy0_r3 * cd_r3 * cqq_r3 + cn1_r3 * (cqq_r3 + ct_r3 * cpp_r3)
            cad_r3 = cd_r3 * cqq_r3 * cz1_r3
            c1z_r3 = 1.0 + cza_r3 * cza_r3
            ch_r3 = (hka * cad_r3 + hks * can_r3 * c1z_r3) / (c1z_r3 * cad_r3)
            latr3 = -f2 * ch_r3 * cxy_r3 - cfl_r3
            yawr3 = -f2e * ch_r3 * cxx_r3
            a3_0 = k0_0 * Q3_0 + k0_2 * Q3_2 + k0_4 * Q3_4 + v0_0 * V3_0 + v0_2 * V3_2 + v0_4 * V3_4
            a3_1 = k1_1 * Q3_1 + k1_2 * Q3_2 + k1_3 * Q3_3 + k1_4 * Q3_4 + k1_5 * Q3_5 + v1_1 * V3_1 + v1_2 * V3_2 + v1_3 * V3_3 + v1_4 * V3_4 + v1_5 * V3_5
            a3_2 = k2_0 * Q3_0 + k2_1 * Q3_1 + k2_2 * Q3_2 + v2_0 * V3_0 + v2_1 * V3_1 + v2_2 * V3_2 + im0 * latf3
            a3_3 = k3_1 * Q3_1 + k3_3 * Q3_3 + v3_1 * V3_1 + v3_3 * V3_3 + ii0 * yawf3
            a3_4 = k4_0 * Q3_0 + k4_1 * Q3_1 + k4_4 * Q3_4 + v4_0 * V3_0 + v4_1 * V3_1 + v4_4 * V3_4 + im0 * latr3
            a3_5 = k5_1 * Q3_1 + k5_5 * Q3_5 + v5_1 * V3_1 + v5_5 * V3_5 + ii0 * yawr3
            # stage 4 at x + h k3
            Q4_0 = q0 + h * V3_0; V4_0 = v0 + h * a3_0
            Q4_1 = q1 + h * V3_1; V4_1 = v1 + h * a3_1
            Q4_2 = q2 + h * V3_2; V4_2 = v2 + h * a3_2
            Q4_3 = q3 + h * V3_3; V4_3 = v3 + h * a3_3
            Q4_4 = q4 + h * V3_4; V4_4 = v4 + h * a3_4
            Q4_5 = q5 + h * V3_5; V4_5 = v5 + h * a3_5
            cxy_f4 = V4_2 * iv - Q4_3
            cdd_f4 = Q4_2 - uf1
            cxx_f4 = ee * V4_3 * iv + ger * cdd_f4
            cfl_f4 = math.copysign(kf * max(abs(cdd_f4) - delta, 0.0), cdd_f4)
            cxi_f4 = math.sqrt(cxx_f4 * cxx_f4 + cxy_f4 * cxy_f4)
            cza_f4 = kza * cxi_f4; czs_f4 = kzs * cxi_f4
            cbig_f4 = czs_f4 > T3P8; cmid_f4 = czs_f4 > TP8
            cn_f4 = -1.0 if cbig_f4 else ((czs_f4 - 1.0) if cmid_f4 else czs_f4)
            cd_f4 = czs_f4 if cbig_f4 else ((czs_f4 + 1.0) if cmid_f4 else 1.0)
            cy0_f4 = PIO2 if cbig_f4 else (PIO4 if cmid_f4 else 0.0)
            cn1_f4 = cn_f4 if cmid_f4 else 1.0; cz1_f4 = czs_f4 if cmid_f4 else 1.0
            ct_f4 = cn_f4 * cn_f4; cs_f4 = cd_f4 * cd_f4
            ct2_f4 = ct_f4 * ct_f4; cs2_f4 = cs_f4 * cs_f4
            cpp_f4 = (ATAN_P0 * cs_f4 + ATAN_P1 * ct_f4) * cs2_f4 + (ATAN_P2 * cs_f4 + ATAN_P3 * ct_f4) * ct2_f4
            cqq_f4 = ((cs_f4 + ATAN_Q1 * ct_f4) * cs2_f4 + (ATAN_Q2 * cs_f4 + ATAN_Q3 * ct_f4) * ct2_f4) * cs_f4
            can_f4 = cy0_f4 * cd_f4 * cqq_f4 + cn1_f4 * (cqq_f4 + ct_f4 * cpp_f4)
            cad_f4 = cd_f4 * cqq_f4 * cz1_f4
            c1z_f4 = 1.0 + cza_f4 * cza_f4
            ch_f4 = (hka * cad_f4 + hks * can_f4 * c1z_f4) / (c1z_f4 * cad_f4)
            latf4 = -f2 * ch_f4 * cxy_f4 - cfl_f4
            yawf4 = -f2e * ch_f4 * cxx_f4
            cxy_r4 = V4_4 * iv - Q4_5
            cdd_r4 = Q4_4 - ur1
            cxx_r4 = ee * V4_5 * iv + ger * cdd_r4
            cfl_r4 = math.copysign(kf * max(abs(cdd_r4) - delta, 0.0), cdd_r4)
            cxi_r4 = math.sqrt(cxx_r4 * cxx_r4 + cxy_r4 * cxy_r4)
            cza_r4 = kza * cxi_r4; czs_r4 = kzs * cxi_r4
            cbig_r4 = czs_r4 > T3P8; cmid_r4 = czs_r4 > TP8
            cn_r4 = -1.0 if cbig_r4 else ((czs_r4 - 1.0) if cmid_r4 else czs_r4)
            cd_r4 = czs_r4 if cbig_r4 else ((czs_r4 + 1.0) if cmid_r4 else 1.0)
            cy0_r4 = PIO2 if cbig_r4 else (PIO4 if cmid_r4 else 0.0)
            cn1_r4 = cn_r4 if cmid_r4 else 1.0; cz1_r4 = czs_r4 if cmid_r4 else 1.0
            ct_r4 = cn_r4 * cn_r4; cs_r4 = cd_r4 * cd_r4
            ct2_r4 = ct_r4 * ct_r4; cs2_r4 = cs_r4 * cs_r4
            cpp_r4 = (ATAN_P0 * cs_r4 + ATAN_P1 * ct_r4) * cs2_r4 + (ATAN_P2 * cs_r4 + ATAN_P3 * ct_r4) * ct2_r4
            cqq_r4 = ((cs_r4 + ATAN_Q1 * ct_r4) * cs2_r4 + (ATAN_Q2 * cs_r4 + ATAN_Q3 * ct_r4) * ct2_r4) * cs_r4
            can_r4 = cy0_r4 * cd_r4 * cqq_r4 + cn1_r4 * (cqq_r4 + ct_r4 * cpp_r4)
            cad_r4 = cd_r4 * cqq_r4 * cz1_r4
            c1z_r4 = 1.0 + cza_r4 * cza_r4
            ch_r4 = (hka * cad_r4 + hks * can_r4 * c1z_r4) / (c1z_r4 * cad_r4)
            latr4 = -f2 * ch_r4 * cxy_r4 - cfl_r4
            yawr4 = -f2e * ch_r4 * cxx_r4
            a4_0 = k0_0 * Q4_0 + k0_2 * Q4_2 + k0_4 * Q4_4 + v0_0 * V4_0 + v0_2 * V4_2 + v0_4 * V4_4
            a4_1 = k1_1 * Q4_1 + k1_2 * Q4_2 + k1_3 * Q4_3 + k1_4 * Q4_4 + k1_5 * Q4_5 + v1_1 * V4_1 + v1_2 * V4_2 + v1_3 * V4_3 + v1_4 * V4_4 + v1_5 * V4_5
            a4_2 = k2_0 * Q4_0 + k2_1 * Q4_1 + k2_2 * Q4_2 + v2_0 * V4_0 + v2_1 * V4_1 + v2_2 * V4_2 + im0 * latf4
            a4_3 = k3_1 * Q4_1 + k3_3 * Q4_3 + v3_1 * V4_1 + v3_3 * V4_3 + ii0 * yawf4
            a4_4 = k4_0 * Q4_0 + k4_1 * Q4_1 + k4_4 * Q4_4 + v4_0 * V4_0 + v4_1 * V4_1 + v4_4 * V4_4 + im0 * latr4
            a4_5 = k5_1 * Q4_1 + k5_5 * Q4_5 + v5_1 * V4_1 + v5_5 * V4_5 + ii0 * yawr4
            # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
            xs[0, l] = q0 + h6 * (v0 + 2.0 * V2_0 + 2.0 * V3_0 + V4_0)
            xs[1, l] = q1 + h6 * (v1 + 2.0 * V2_1 + 2.0 * V3_1 + V4_1)
            xs[2, l] = q2 + h6 * (v2 + 2.0 * V2_2 + 2.0 * V3_2 + V4_2)
            xs[3, l] = q3 + h6 * (v3 + 2.0 * V2_3 + 2.0 * V3_3 + V4_3)
            xs[4, l] = q4 + h6 * (v4 + 2.0 * V2_4 + 2.0 * V3_4 + V4_4)
            xs[5, l] = q5 + h6 * (v5 + 2.0 * V2_5 + 2.0 * V3_5 + V4_5)
            xs[6, l] = v0 + h6 * (a1_0 + 2.0 * a2_0 + 2.0 * a3_0 + a4_0)
            xs[7, l] = v1 + h6 * (a1_1 + 2.0 * a2_1 + 2.0 * a3_1 + a4_1)
            xs[8, l] = v2 + h6 * (a1_2 + 2.0 * a2_2 + 2.0 * a3_2 + a4_2)
            xs[9, l] = v3 + h6 * (a1_3 + 2.0 * a2_3 + 2.0 * a3_3 + a4_3)
            xs[10, l] = v4 + h6 * (a1_4 + 2.0 * a2_4 + 2.0 * a3_4 + a4_4)
            xs[11, l] = v5 + h6 * (a1_5 + 2.0 * a2_5 + 2.0 * a3_5 + a4_5)
        for g in range(ng):
            r0 = 3 * g
            e0_0 = r[r0 + 0, 0]; e0_1 = r[r0 + 0, 1]; e0_2 = r[r0 + 0, 2]; e0_3 = r[r0 + 0, 3]; e0_4 = r[r0 + 0, 4]; e0_5 = r[r0 + 0, 5]; e0_6 = r[r0 + 0, 6]; e0_7 = r[r0 + 0, 7]; e0_8 = r[r0 + 0, 8]; e0_9 = r[r0 + 0, 9]; e0_10 = r[r0 + 0, 10]; e0_11 = r[r0 + 0, 11]; e0_12 = r[r0 + 0, 12]; e0_13 = r[r0 + 0, 13]; e0_14 = r[r0 + 0, 14]; e0_15 = r[r0 + 0, 15]; e0_16 = r[r0 + 0, 16]; e0_17 = r[r0 + 0, 17]; e0_18 = r[r0 + 0, 18]; e0_19 = r[r0 + 0, 19]; e0_20 = r[r0 + 0, 20]; e0_21 = r[r0 + 0, 21]
            e1_0 = r[r0 + 1, 0]; e1_1 = r[r0 + 1, 1]; e1_2 = r[r0 + 1, 2]; e1_3 = r[r0 + 1, 3]; e1_4 = r[r0 + 1, 4]; e1_5 = r[r0 + 1, 5]; e1_6 = r[r0 + 1, 6]; e1_7 = r[r0 + 1, 7]; e1_8 = r[r0 + 1, 8]; e1_9 = r[r0 + 1, 9]; e1_10 = r[r0 + 1, 10]; e1_11 = r[r0 + 1, 11]; e1_12 = r[r0 + 1, 12]; e1_13 = r[r0 + 1, 13]; e1_14 = r[r0 + 1, 14]; e1_15 = r[r0 + 1, 15]; e1_16 = r[r0 + 1, 16]; e1_17 = r[r0 + 1, 17]; e1_18 = r[r0 + 1, 18]; e1_19 = r[r0 + 1, 19]; e1_20 = r[r0 + 1, 20]; e1_21 = r[r0 + 1, 21]
            e2_0 = r[r0 + 2, 0]; e2_1 = r[r0 + 2, 1]; e2_2 = r[r0 + 2, 2]; e2_3 = r[r0 + 2, 3]; e2_4 = r[r0 + 2, 4]; e2_5 = r[r0 + 2, 5]; e2_6 = r[r0 + 2, 6]; e2_7 = r[r0 + 2, 7]; e2_8 = r[r0 + 2, 8]; e2_9 = r[r0 + 2, 9]; e2_10 = r[r0 + 2, 10]; e2_11 = r[r0 + 2, 11]; e2_12 = r[r0 + 2, 12]; e2_13 = r[r0 + 2, 13]; e2_14 = r[r0 + 2, 14]; e2_15 = r[r0 + 2, 15]; e2_16 = r[r0 + 2, 16]; e2_17 = r[r0 + 2, 17]; e2_18 = r[r0 + 2, 18]; e2_19 = r[r0 + 2, 19]; e2_20 = r[r0 + 2, 20]; e2_21 = r[r0 + 2, 21]
            for l in range(LANES):
                o0 = e0_0 * zs[0, l] + e0_1 * zs[1, l] + e0_2 * zs[2, l] + e0_3 * zs[3, l] + e0_4 * zs[4, l] + e0_5 * zs[5, l] + e0_6 * zs[6, l] + e0_7 * zs[7, l] + e0_8 * zs[8, l] + e0_9 * zs[9, l] + e0_10 * zs[10, l] + e0_11 * zs[11, l] + e0_12 * zs[12, l] + e0_13 * zs[13, l] + e0_14 * zs[14, l] + e0_15 * zs[15, l] + e0_16 * zs[16, l] + e0_17 * zs[17, l] + e0_18 * zs[18, l] + e0_19 * zs[19, l] + e0_20 * zs[20, l] + e0_21 * zs[21, l]
                o1 = e1_0 * zs[0, l] + e1_1 * zs[1, l] + e1_2 * zs[2, l] + e1_3 * zs[3, l] + e1_4 * zs[4, l] + e1_5 * zs[5, l] + e1_6 * zs[6, l] + e1_7 * zs[7, l] + e1_8 * zs[8, l] + e1_9 * zs[9, l] + e1_10 * zs[10, l] + e1_11 * zs[11, l] + e1_12 * zs[12, l] + e1_13 * zs[13, l] + e1_14 * zs[14, l] + e1_15 * zs[15, l] + e1_16 * zs[16, l] + e1_17 * zs[17, l] + e1_18 * zs[18, l] + e1_19 * zs[19, l] + e1_20 * zs[20, l] + e1_21 * zs[21, l]
                o2 = e2_0 * zs[0, l] + e2_1 * zs[1, l] + e2_2 * zs[2, l] + e2_3 * zs[3, l] + e2_4 * zs[4, l] + e2_5 * zs[5, l] + e2_6 * zs[6, l] + e2_7 * zs[7, l] + e2_8 * zs[8, l] + e2_9 * zs[9, l] + e2_10 * zs[10, l] + e2_11 * zs[11, l] + e2_12 * zs[12, l] + e2_13 * zs[13, l] + e2_14 * zs[14, l] + e2_15 * zs[15, l] + e2_16 * zs[16, l] + e2_17 * zs[17, l] + e2_18 * zs[18, l] + e2_19 * zs[19, l] + e2_20 * zs[20, l] + e2_21 * zs[21, l]
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(12):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def nl_rk4_chunk_polach(x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    """RK4 steps of the bogie with the polach creep law (and the flange spring of ``cp``).

    ka, ca (6, 6): -M^-1 K_s and -M^-1 C_s of the suspension alone; cp (12,):
    2f, 2fe, f/(mu Q), e, 1/V, gamma_e/r, k_A, k_S, delta, k_f, 1/m_0, 1/I_0;
    r (n_y padded to a multiple of 3, 22): output rows over z = [x, u, q'', guiding
    forces]. The input is read as in :func:`rk4_chunk`; other shapes as there.
    """
    for blk in prange(x.shape[1] // LANES):
        _nl_rk4_block_polach(np.int64(blk), x, eta, n_a, n_steps, ka, ca, cp, r, dt, out, states, sumsq, vmax,
                             want_out, want_states, want_vmax, inv_v)
