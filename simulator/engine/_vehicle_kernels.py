# GENERATED FILE - DO NOT EDIT BY HAND.
# Written by scripts/generate_kernels.py (LANES = 32); edit the generator and re-run it.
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

LANES = 32
OUTPUT_GROUP = 3
_JIT = dict(cache=True, nogil=True, fastmath={"contract"}, error_model="numpy", boundscheck=False)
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

#: tag -> (vehicle, n states, K inputs): the structures the kernels below were generated for.
STRUCTURES = {'coach_y32': ('coach-y32', 34, 4), 'coach_y32_no_yaw_dampers': ('coach-y32', 30, 4)}
#: tag -> (structural non-zeros of A, of B) that the rk4 kernel multiplies (any other must be zero).
PATTERNS = {'coach_y32': (((0, 15), (1, 16), (2, 17), (3, 18), (4, 19), (5, 20), (6, 21), (7, 22), (8, 23), (9, 24), (10, 25), (11, 26), (12, 27), (13, 28), (14, 29), (15, 0), (15, 2), (15, 3), (15, 5), (15, 15), (15, 17), (15, 18), (15, 20), (16, 1), (16, 3), (16, 4), (16, 5), (16, 6), (16, 16), (16, 18), (16, 20), (16, 30), (16, 31), (16, 32), (16, 33), (17, 0), (17, 2), (17, 3), (17, 5), (17, 15), (17, 17), (17, 18), (17, 20), (18, 0), (18, 1), (18, 2), (18, 3), (18, 7), (18, 9), (18, 15), (18, 16), (18, 17), (18, 18), (18, 22), (18, 24), (19, 1), (19, 4), (19, 7), (19, 8), (19, 9), (19, 10), (19, 19), (19, 22), (19, 23), (19, 24), (19, 25), (19, 30), (19, 31), (20, 0), (20, 1), (20, 2), (20, 5), (20, 11), (20, 13), (20, 15), (20, 16), (20, 17), (20, 20), (20, 26), (20, 28), (21, 1), (21, 6), (21, 11), (21, 12), (21, 13), (21, 14), (21, 21), (21, 26), (21, 27), (21, 28), (21, 29), (21, 32), (21, 33), (22, 3), (22, 4), (22, 7), (22, 8), (22, 18), (22, 19), (22, 22), (23, 4), (23, 7), (23, 8), (23, 19), (23, 23), (24, 3), (24, 4), (24, 9), (24, 10), (24, 18), (24, 19), (24, 24), (25, 4), (25, 9), (25, 10), (25, 19), (25, 25), (26, 5), (26, 6), (26, 11), (26, 12), (26, 20), (26, 21), (26, 26), (27, 6), (27, 11), (27, 12), (27, 21), (27, 27), (28, 5), (28, 6), (28, 13), (28, 14), (28, 20), (28, 21), (28, 28), (29, 6), (29, 13), (29, 14), (29, 21), (29, 29), (30, 1), (30, 4), (30, 30), (31, 1), (31, 4), (31, 31), (32, 1), (32, 6), (32, 32), (33, 1), (33, 6), (33, 33)), ((23, 0), (25, 1), (27, 2), (29, 3))), 'coach_y32_no_yaw_dampers': (((0, 15), (1, 16), (2, 17), (3, 18), (4, 19), (5, 20), (6, 21), (7, 22), (8, 23), (9, 24), (10, 25), (11, 26), (12, 27), (13, 28), (14, 29), (15, 0), (15, 2), (15, 3), (15, 5), (15, 15), (15, 17), (15, 18), (15, 20), (16, 1), (16, 3), (16, 4), (16, 5), (16, 6), (16, 16), (16, 18), (16, 20), (17, 0), (17, 2), (17, 3), (17, 5), (17, 15), (17, 17), (17, 18), (17, 20), (18, 0), (18, 1), (18, 2), (18, 3), (18, 7), (18, 9), (18, 15), (18, 16), (18, 17), (18, 18), (18, 22), (18, 24), (19, 1), (19, 4), (19, 7), (19, 8), (19, 9), (19, 10), (19, 19), (19, 22), (19, 23), (19, 24), (19, 25), (20, 0), (20, 1), (20, 2), (20, 5), (20, 11), (20, 13), (20, 15), (20, 16), (20, 17), (20, 20), (20, 26), (20, 28), (21, 1), (21, 6), (21, 11), (21, 12), (21, 13), (21, 14), (21, 21), (21, 26), (21, 27), (21, 28), (21, 29), (22, 3), (22, 4), (22, 7), (22, 8), (22, 18), (22, 19), (22, 22), (23, 4), (23, 7), (23, 8), (23, 19), (23, 23), (24, 3), (24, 4), (24, 9), (24, 10), (24, 18), (24, 19), (24, 24), (25, 4), (25, 9), (25, 10), (25, 19), (25, 25), (26, 5), (26, 6), (26, 11), (26, 12), (26, 20), (26, 21), (26, 26), (27, 6), (27, 11), (27, 12), (27, 21), (27, 27), (28, 5), (28, 6), (28, 13), (28, 14), (28, 20), (28, 21), (28, 28), (29, 6), (29, 13), (29, 14), (29, 21), (29, 29)), ((23, 0), (25, 1), (27, 2), (29, 3)))}


@njit(**_JIT)
def _vx_exact_modal_coach_y32_block(blk, x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """One block of LANES lanes of :func:`vx_exact_modal_coach_y32`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = -(-ny // 3)
    xs = np.empty((34, LANES))
    ws = np.empty((34, LANES))
    u = np.empty((4, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(34):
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
    if want_states and n_steps > 0:
        for i in range(34):
            for l in range(LANES):
                states[0, i, l0 + l] = xs[i, l]
    _read_inputs(u, eta, offs, 0, l0)
    _to_modal(xs, ws, tinv, g1, u)
    ry0 = wy[0]; rv0 = wyd[0]; rp0 = wpsi[0]; ry1 = wy[1]; rv1 = wyd[1]; rp1 = wpsi[1]; ry2 = wy[2]; rv2 = wyd[2]; rp2 = wpsi[2]; ry3 = wy[3]; rv3 = wyd[3]; rp3 = wpsi[3]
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
    p12_0 = lam[12, 0]; p12_1 = lam[12, 1]
    p13_0 = lam[13, 0]; p13_1 = lam[13, 1]
    p14_0 = lam[14, 0]; p14_1 = lam[14, 1]
    p15_0 = lam[15, 0]; p15_1 = lam[15, 1]
    p16_0 = lam[16, 0]; p16_1 = lam[16, 1]
    p17_0 = lam[17, 0]; p17_1 = lam[17, 1]
    p18_0 = lam[18, 0]; p18_1 = lam[18, 1]
    p19_0 = lam[19, 0]; p19_1 = lam[19, 1]
    p20_0 = lam[20, 0]; p20_1 = lam[20, 1]
    p21_0 = lam[21, 0]; p21_1 = lam[21, 1]
    p22_0 = lam[22, 0]; p22_1 = lam[22, 1]
    p23_0 = lam[23, 0]; p23_1 = lam[23, 1]
    p24_0 = lam[24, 0]; p24_1 = lam[24, 1]
    p25_0 = lam[25, 0]; p25_1 = lam[25, 1]
    p26_0 = lam[26, 0]; p26_1 = lam[26, 1]
    p27_0 = lam[27, 0]; p27_1 = lam[27, 1]
    p28_0 = lam[28, 0]; p28_1 = lam[28, 1]
    p29_0 = lam[29, 0]; p29_1 = lam[29, 1]
    p30_0 = lam[30, 0]; p30_1 = lam[30, 1]
    p31_0 = lam[31, 0]; p31_1 = lam[31, 1]
    p32_0 = lam[32, 0]; p32_1 = lam[32, 1]
    p33_0 = lam[33, 0]; p33_1 = lam[33, 1]
    a0_0 = gz[0, 0]; a0_1 = gz[0, 1]; a0_2 = gz[0, 2]; a0_3 = gz[0, 3]
    a1_0 = gz[1, 0]; a1_1 = gz[1, 1]; a1_2 = gz[1, 2]; a1_3 = gz[1, 3]
    a2_0 = gz[2, 0]; a2_1 = gz[2, 1]; a2_2 = gz[2, 2]; a2_3 = gz[2, 3]
    a3_0 = gz[3, 0]; a3_1 = gz[3, 1]; a3_2 = gz[3, 2]; a3_3 = gz[3, 3]
    a4_0 = gz[4, 0]; a4_1 = gz[4, 1]; a4_2 = gz[4, 2]; a4_3 = gz[4, 3]
    a5_0 = gz[5, 0]; a5_1 = gz[5, 1]; a5_2 = gz[5, 2]; a5_3 = gz[5, 3]
    a6_0 = gz[6, 0]; a6_1 = gz[6, 1]; a6_2 = gz[6, 2]; a6_3 = gz[6, 3]
    a7_0 = gz[7, 0]; a7_1 = gz[7, 1]; a7_2 = gz[7, 2]; a7_3 = gz[7, 3]
    a8_0 = gz[8, 0]; a8_1 = gz[8, 1]; a8_2 = gz[8, 2]; a8_3 = gz[8, 3]
    a9_0 = gz[9, 0]; a9_1 = gz[9, 1]; a9_2 = gz[9, 2]; a9_3 = gz[9, 3]
    a10_0 = gz[10, 0]; a10_1 = gz[10, 1]; a10_2 = gz[10, 2]; a10_3 = gz[10, 3]
    a11_0 = gz[11, 0]; a11_1 = gz[11, 1]; a11_2 = gz[11, 2]; a11_3 = gz[11, 3]
    a12_0 = gz[12, 0]; a12_1 = gz[12, 1]; a12_2 = gz[12, 2]; a12_3 = gz[12, 3]
    a13_0 = gz[13, 0]; a13_1 = gz[13, 1]; a13_2 = gz[13, 2]; a13_3 = gz[13, 3]
    a14_0 = gz[14, 0]; a14_1 = gz[14, 1]; a14_2 = gz[14, 2]; a14_3 = gz[14, 3]
    a15_0 = gz[15, 0]; a15_1 = gz[15, 1]; a15_2 = gz[15, 2]; a15_3 = gz[15, 3]
    a16_0 = gz[16, 0]; a16_1 = gz[16, 1]; a16_2 = gz[16, 2]; a16_3 = gz[16, 3]
    a17_0 = gz[17, 0]; a17_1 = gz[17, 1]; a17_2 = gz[17, 2]; a17_3 = gz[17, 3]
    a18_0 = gz[18, 0]; a18_1 = gz[18, 1]; a18_2 = gz[18, 2]; a18_3 = gz[18, 3]
    a19_0 = gz[19, 0]; a19_1 = gz[19, 1]; a19_2 = gz[19, 2]; a19_3 = gz[19, 3]
    a20_0 = gz[20, 0]; a20_1 = gz[20, 1]; a20_2 = gz[20, 2]; a20_3 = gz[20, 3]
    a21_0 = gz[21, 0]; a21_1 = gz[21, 1]; a21_2 = gz[21, 2]; a21_3 = gz[21, 3]
    a22_0 = gz[22, 0]; a22_1 = gz[22, 1]; a22_2 = gz[22, 2]; a22_3 = gz[22, 3]
    a23_0 = gz[23, 0]; a23_1 = gz[23, 1]; a23_2 = gz[23, 2]; a23_3 = gz[23, 3]
    a24_0 = gz[24, 0]; a24_1 = gz[24, 1]; a24_2 = gz[24, 2]; a24_3 = gz[24, 3]
    a25_0 = gz[25, 0]; a25_1 = gz[25, 1]; a25_2 = gz[25, 2]; a25_3 = gz[25, 3]
    a26_0 = gz[26, 0]; a26_1 = gz[26, 1]; a26_2 = gz[26, 2]; a26_3 = gz[26, 3]
    a27_0 = gz[27, 0]; a27_1 = gz[27, 1]; a27_2 = gz[27, 2]; a27_3 = gz[27, 3]
    a28_0 = gz[28, 0]; a28_1 = gz[28, 1]; a28_2 = gz[28, 2]; a28_3 = gz[28, 3]
    a29_0 = gz[29, 0]; a29_1 = gz[29, 1]; a29_2 = gz[29, 2]; a29_3 = gz[29, 3]
    a30_0 = gz[30, 0]; a30_1 = gz[30, 1]; a30_2 = gz[30, 2]; a30_3 = gz[30, 3]
    a31_0 = gz[31, 0]; a31_1 = gz[31, 1]; a31_2 = gz[31, 2]; a31_3 = gz[31, 3]
    a32_0 = gz[32, 0]; a32_1 = gz[32, 1]; a32_2 = gz[32, 2]; a32_3 = gz[32, 3]
    a33_0 = gz[33, 0]; a33_1 = gz[33, 1]; a33_2 = gz[33, 2]; a33_3 = gz[33, 3]
    c0_0 = ct[0, 0]; c0_1 = ct[0, 1]; c0_2 = ct[0, 2]; c0_3 = ct[0, 3]; c0_4 = ct[0, 4]; c0_5 = ct[0, 5]; c0_6 = ct[0, 6]; c0_7 = ct[0, 7]; c0_8 = ct[0, 8]; c0_9 = ct[0, 9]; c0_10 = ct[0, 10]; c0_11 = ct[0, 11]; c0_12 = ct[0, 12]; c0_13 = ct[0, 13]; c0_14 = ct[0, 14]; c0_15 = ct[0, 15]; c0_16 = ct[0, 16]; c0_17 = ct[0, 17]; c0_18 = ct[0, 18]; c0_19 = ct[0, 19]; c0_20 = ct[0, 20]; c0_21 = ct[0, 21]; c0_22 = ct[0, 22]; c0_23 = ct[0, 23]; c0_24 = ct[0, 24]; c0_25 = ct[0, 25]; c0_26 = ct[0, 26]; c0_27 = ct[0, 27]; c0_28 = ct[0, 28]; c0_29 = ct[0, 29]; c0_30 = ct[0, 30]; c0_31 = ct[0, 31]; c0_32 = ct[0, 32]; c0_33 = ct[0, 33]
    c1_0 = ct[1, 0]; c1_1 = ct[1, 1]; c1_2 = ct[1, 2]; c1_3 = ct[1, 3]; c1_4 = ct[1, 4]; c1_5 = ct[1, 5]; c1_6 = ct[1, 6]; c1_7 = ct[1, 7]; c1_8 = ct[1, 8]; c1_9 = ct[1, 9]; c1_10 = ct[1, 10]; c1_11 = ct[1, 11]; c1_12 = ct[1, 12]; c1_13 = ct[1, 13]; c1_14 = ct[1, 14]; c1_15 = ct[1, 15]; c1_16 = ct[1, 16]; c1_17 = ct[1, 17]; c1_18 = ct[1, 18]; c1_19 = ct[1, 19]; c1_20 = ct[1, 20]; c1_21 = ct[1, 21]; c1_22 = ct[1, 22]; c1_23 = ct[1, 23]; c1_24 = ct[1, 24]; c1_25 = ct[1, 25]; c1_26 = ct[1, 26]; c1_27 = ct[1, 27]; c1_28 = ct[1, 28]; c1_29 = ct[1, 29]; c1_30 = ct[1, 30]; c1_31 = ct[1, 31]; c1_32 = ct[1, 32]; c1_33 = ct[1, 33]
    c2_0 = ct[2, 0]; c2_1 = ct[2, 1]; c2_2 = ct[2, 2]; c2_3 = ct[2, 3]; c2_4 = ct[2, 4]; c2_5 = ct[2, 5]; c2_6 = ct[2, 6]; c2_7 = ct[2, 7]; c2_8 = ct[2, 8]; c2_9 = ct[2, 9]; c2_10 = ct[2, 10]; c2_11 = ct[2, 11]; c2_12 = ct[2, 12]; c2_13 = ct[2, 13]; c2_14 = ct[2, 14]; c2_15 = ct[2, 15]; c2_16 = ct[2, 16]; c2_17 = ct[2, 17]; c2_18 = ct[2, 18]; c2_19 = ct[2, 19]; c2_20 = ct[2, 20]; c2_21 = ct[2, 21]; c2_22 = ct[2, 22]; c2_23 = ct[2, 23]; c2_24 = ct[2, 24]; c2_25 = ct[2, 25]; c2_26 = ct[2, 26]; c2_27 = ct[2, 27]; c2_28 = ct[2, 28]; c2_29 = ct[2, 29]; c2_30 = ct[2, 30]; c2_31 = ct[2, 31]; c2_32 = ct[2, 32]; c2_33 = ct[2, 33]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]; d0_2 = dw[0, 2]; d0_3 = dw[0, 3]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]; d1_2 = dw[1, 2]; d1_3 = dw[1, 3]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]; d2_2 = dw[2, 2]; d2_3 = dw[2, 3]
    for k in range(n_steps):
        _read_inputs(u, eta, offs, k, l0)
        if want_states and k > 0:
            _from_modal(ws, xs, t, g1, u)
            for i in range(34):
                for l in range(LANES):
                    states[k, i, l0 + l] = ws[i, l]
        if want_vmax:
            for l in range(LANES):
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]; z12 = xs[12, l]; z13 = xs[13, l]; z14 = xs[14, l]; z15 = xs[15, l]; z16 = xs[16, l]; z17 = xs[17, l]; z18 = xs[18, l]; z19 = xs[19, l]; z20 = xs[20, l]; z21 = xs[21, l]; z22 = xs[22, l]; z23 = xs[23, l]; z24 = xs[24, l]; z25 = xs[25, l]; z26 = xs[26, l]; z27 = xs[27, l]; z28 = xs[28, l]; z29 = xs[29, l]; z30 = xs[30, l]; z31 = xs[31, l]; z32 = xs[32, l]; z33 = xs[33, l]
                dv = abs(t[ry0, 0] * z0 + t[ry0, 1] * z1 + t[ry0, 2] * z2 + t[ry0, 3] * z3 + t[ry0, 4] * z4 + t[ry0, 5] * z5 + t[ry0, 6] * z6 + t[ry0, 7] * z7 + t[ry0, 8] * z8 + t[ry0, 9] * z9 + t[ry0, 10] * z10 + t[ry0, 11] * z11 + t[ry0, 12] * z12 + t[ry0, 13] * z13 + t[ry0, 14] * z14 + t[ry0, 15] * z15 + t[ry0, 16] * z16 + t[ry0, 17] * z17 + t[ry0, 18] * z18 + t[ry0, 19] * z19 + t[ry0, 20] * z20 + t[ry0, 21] * z21 + t[ry0, 22] * z22 + t[ry0, 23] * z23 + t[ry0, 24] * z24 + t[ry0, 25] * z25 + t[ry0, 26] * z26 + t[ry0, 27] * z27 + t[ry0, 28] * z28 + t[ry0, 29] * z29 + t[ry0, 30] * z30 + t[ry0, 31] * z31 + t[ry0, 32] * z32 + t[ry0, 33] * z33 + g1[ry0, 0] * u[0, l] + g1[ry0, 1] * u[1, l] + g1[ry0, 2] * u[2, l] + g1[ry0, 3] * u[3, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv0, 0] * z0 + t[rv0, 1] * z1 + t[rv0, 2] * z2 + t[rv0, 3] * z3 + t[rv0, 4] * z4 + t[rv0, 5] * z5 + t[rv0, 6] * z6 + t[rv0, 7] * z7 + t[rv0, 8] * z8 + t[rv0, 9] * z9 + t[rv0, 10] * z10 + t[rv0, 11] * z11 + t[rv0, 12] * z12 + t[rv0, 13] * z13 + t[rv0, 14] * z14 + t[rv0, 15] * z15 + t[rv0, 16] * z16 + t[rv0, 17] * z17 + t[rv0, 18] * z18 + t[rv0, 19] * z19 + t[rv0, 20] * z20 + t[rv0, 21] * z21 + t[rv0, 22] * z22 + t[rv0, 23] * z23 + t[rv0, 24] * z24 + t[rv0, 25] * z25 + t[rv0, 26] * z26 + t[rv0, 27] * z27 + t[rv0, 28] * z28 + t[rv0, 29] * z29 + t[rv0, 30] * z30 + t[rv0, 31] * z31 + t[rv0, 32] * z32 + t[rv0, 33] * z33 + g1[rv0, 0] * u[0, l] + g1[rv0, 1] * u[1, l] + g1[rv0, 2] * u[2, l] + g1[rv0, 3] * u[3, l]) * inv_v - (t[rp0, 0] * z0 + t[rp0, 1] * z1 + t[rp0, 2] * z2 + t[rp0, 3] * z3 + t[rp0, 4] * z4 + t[rp0, 5] * z5 + t[rp0, 6] * z6 + t[rp0, 7] * z7 + t[rp0, 8] * z8 + t[rp0, 9] * z9 + t[rp0, 10] * z10 + t[rp0, 11] * z11 + t[rp0, 12] * z12 + t[rp0, 13] * z13 + t[rp0, 14] * z14 + t[rp0, 15] * z15 + t[rp0, 16] * z16 + t[rp0, 17] * z17 + t[rp0, 18] * z18 + t[rp0, 19] * z19 + t[rp0, 20] * z20 + t[rp0, 21] * z21 + t[rp0, 22] * z22 + t[rp0, 23] * z23 + t[rp0, 24] * z24 + t[rp0, 25] * z25 + t[rp0, 26] * z26 + t[rp0, 27] * z27 + t[rp0, 28] * z28 + t[rp0, 29] * z29 + t[rp0, 30] * z30 + t[rp0, 31] * z31 + t[rp0, 32] * z32 + t[rp0, 33] * z33 + g1[rp0, 0] * u[0, l] + g1[rp0, 1] * u[1, l] + g1[rp0, 2] * u[2, l] + g1[rp0, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry1, 0] * z0 + t[ry1, 1] * z1 + t[ry1, 2] * z2 + t[ry1, 3] * z3 + t[ry1, 4] * z4 + t[ry1, 5] * z5 + t[ry1, 6] * z6 + t[ry1, 7] * z7 + t[ry1, 8] * z8 + t[ry1, 9] * z9 + t[ry1, 10] * z10 + t[ry1, 11] * z11 + t[ry1, 12] * z12 + t[ry1, 13] * z13 + t[ry1, 14] * z14 + t[ry1, 15] * z15 + t[ry1, 16] * z16 + t[ry1, 17] * z17 + t[ry1, 18] * z18 + t[ry1, 19] * z19 + t[ry1, 20] * z20 + t[ry1, 21] * z21 + t[ry1, 22] * z22 + t[ry1, 23] * z23 + t[ry1, 24] * z24 + t[ry1, 25] * z25 + t[ry1, 26] * z26 + t[ry1, 27] * z27 + t[ry1, 28] * z28 + t[ry1, 29] * z29 + t[ry1, 30] * z30 + t[ry1, 31] * z31 + t[ry1, 32] * z32 + t[ry1, 33] * z33 + g1[ry1, 0] * u[0, l] + g1[ry1, 1] * u[1, l] + g1[ry1, 2] * u[2, l] + g1[ry1, 3] * u[3, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv1, 0] * z0 + t[rv1, 1] * z1 + t[rv1, 2] * z2 + t[rv1, 3] * z3 + t[rv1, 4] * z4 + t[rv1, 5] * z5 + t[rv1, 6] * z6 + t[rv1, 7] * z7 + t[rv1, 8] * z8 + t[rv1, 9] * z9 + t[rv1, 10] * z10 + t[rv1, 11] * z11 + t[rv1, 12] * z12 + t[rv1, 13] * z13 + t[rv1, 14] * z14 + t[rv1, 15] * z15 + t[rv1, 16] * z16 + t[rv1, 17] * z17 + t[rv1, 18] * z18 + t[rv1, 19] * z19 + t[rv1, 20] * z20 + t[rv1, 21] * z21 + t[rv1, 22] * z22 + t[rv1, 23] * z23 + t[rv1, 24] * z24 + t[rv1, 25] * z25 + t[rv1, 26] * z26 + t[rv1, 27] * z27 + t[rv1, 28] * z28 + t[rv1, 29] * z29 + t[rv1, 30] * z30 + t[rv1, 31] * z31 + t[rv1, 32] * z32 + t[rv1, 33] * z33 + g1[rv1, 0] * u[0, l] + g1[rv1, 1] * u[1, l] + g1[rv1, 2] * u[2, l] + g1[rv1, 3] * u[3, l]) * inv_v - (t[rp1, 0] * z0 + t[rp1, 1] * z1 + t[rp1, 2] * z2 + t[rp1, 3] * z3 + t[rp1, 4] * z4 + t[rp1, 5] * z5 + t[rp1, 6] * z6 + t[rp1, 7] * z7 + t[rp1, 8] * z8 + t[rp1, 9] * z9 + t[rp1, 10] * z10 + t[rp1, 11] * z11 + t[rp1, 12] * z12 + t[rp1, 13] * z13 + t[rp1, 14] * z14 + t[rp1, 15] * z15 + t[rp1, 16] * z16 + t[rp1, 17] * z17 + t[rp1, 18] * z18 + t[rp1, 19] * z19 + t[rp1, 20] * z20 + t[rp1, 21] * z21 + t[rp1, 22] * z22 + t[rp1, 23] * z23 + t[rp1, 24] * z24 + t[rp1, 25] * z25 + t[rp1, 26] * z26 + t[rp1, 27] * z27 + t[rp1, 28] * z28 + t[rp1, 29] * z29 + t[rp1, 30] * z30 + t[rp1, 31] * z31 + t[rp1, 32] * z32 + t[rp1, 33] * z33 + g1[rp1, 0] * u[0, l] + g1[rp1, 1] * u[1, l] + g1[rp1, 2] * u[2, l] + g1[rp1, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry2, 0] * z0 + t[ry2, 1] * z1 + t[ry2, 2] * z2 + t[ry2, 3] * z3 + t[ry2, 4] * z4 + t[ry2, 5] * z5 + t[ry2, 6] * z6 + t[ry2, 7] * z7 + t[ry2, 8] * z8 + t[ry2, 9] * z9 + t[ry2, 10] * z10 + t[ry2, 11] * z11 + t[ry2, 12] * z12 + t[ry2, 13] * z13 + t[ry2, 14] * z14 + t[ry2, 15] * z15 + t[ry2, 16] * z16 + t[ry2, 17] * z17 + t[ry2, 18] * z18 + t[ry2, 19] * z19 + t[ry2, 20] * z20 + t[ry2, 21] * z21 + t[ry2, 22] * z22 + t[ry2, 23] * z23 + t[ry2, 24] * z24 + t[ry2, 25] * z25 + t[ry2, 26] * z26 + t[ry2, 27] * z27 + t[ry2, 28] * z28 + t[ry2, 29] * z29 + t[ry2, 30] * z30 + t[ry2, 31] * z31 + t[ry2, 32] * z32 + t[ry2, 33] * z33 + g1[ry2, 0] * u[0, l] + g1[ry2, 1] * u[1, l] + g1[ry2, 2] * u[2, l] + g1[ry2, 3] * u[3, l] - u[2, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv2, 0] * z0 + t[rv2, 1] * z1 + t[rv2, 2] * z2 + t[rv2, 3] * z3 + t[rv2, 4] * z4 + t[rv2, 5] * z5 + t[rv2, 6] * z6 + t[rv2, 7] * z7 + t[rv2, 8] * z8 + t[rv2, 9] * z9 + t[rv2, 10] * z10 + t[rv2, 11] * z11 + t[rv2, 12] * z12 + t[rv2, 13] * z13 + t[rv2, 14] * z14 + t[rv2, 15] * z15 + t[rv2, 16] * z16 + t[rv2, 17] * z17 + t[rv2, 18] * z18 + t[rv2, 19] * z19 + t[rv2, 20] * z20 + t[rv2, 21] * z21 + t[rv2, 22] * z22 + t[rv2, 23] * z23 + t[rv2, 24] * z24 + t[rv2, 25] * z25 + t[rv2, 26] * z26 + t[rv2, 27] * z27 + t[rv2, 28] * z28 + t[rv2, 29] * z29 + t[rv2, 30] * z30 + t[rv2, 31] * z31 + t[rv2, 32] * z32 + t[rv2, 33] * z33 + g1[rv2, 0] * u[0, l] + g1[rv2, 1] * u[1, l] + g1[rv2, 2] * u[2, l] + g1[rv2, 3] * u[3, l]) * inv_v - (t[rp2, 0] * z0 + t[rp2, 1] * z1 + t[rp2, 2] * z2 + t[rp2, 3] * z3 + t[rp2, 4] * z4 + t[rp2, 5] * z5 + t[rp2, 6] * z6 + t[rp2, 7] * z7 + t[rp2, 8] * z8 + t[rp2, 9] * z9 + t[rp2, 10] * z10 + t[rp2, 11] * z11 + t[rp2, 12] * z12 + t[rp2, 13] * z13 + t[rp2, 14] * z14 + t[rp2, 15] * z15 + t[rp2, 16] * z16 + t[rp2, 17] * z17 + t[rp2, 18] * z18 + t[rp2, 19] * z19 + t[rp2, 20] * z20 + t[rp2, 21] * z21 + t[rp2, 22] * z22 + t[rp2, 23] * z23 + t[rp2, 24] * z24 + t[rp2, 25] * z25 + t[rp2, 26] * z26 + t[rp2, 27] * z27 + t[rp2, 28] * z28 + t[rp2, 29] * z29 + t[rp2, 30] * z30 + t[rp2, 31] * z31 + t[rp2, 32] * z32 + t[rp2, 33] * z33 + g1[rp2, 0] * u[0, l] + g1[rp2, 1] * u[1, l] + g1[rp2, 2] * u[2, l] + g1[rp2, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry3, 0] * z0 + t[ry3, 1] * z1 + t[ry3, 2] * z2 + t[ry3, 3] * z3 + t[ry3, 4] * z4 + t[ry3, 5] * z5 + t[ry3, 6] * z6 + t[ry3, 7] * z7 + t[ry3, 8] * z8 + t[ry3, 9] * z9 + t[ry3, 10] * z10 + t[ry3, 11] * z11 + t[ry3, 12] * z12 + t[ry3, 13] * z13 + t[ry3, 14] * z14 + t[ry3, 15] * z15 + t[ry3, 16] * z16 + t[ry3, 17] * z17 + t[ry3, 18] * z18 + t[ry3, 19] * z19 + t[ry3, 20] * z20 + t[ry3, 21] * z21 + t[ry3, 22] * z22 + t[ry3, 23] * z23 + t[ry3, 24] * z24 + t[ry3, 25] * z25 + t[ry3, 26] * z26 + t[ry3, 27] * z27 + t[ry3, 28] * z28 + t[ry3, 29] * z29 + t[ry3, 30] * z30 + t[ry3, 31] * z31 + t[ry3, 32] * z32 + t[ry3, 33] * z33 + g1[ry3, 0] * u[0, l] + g1[ry3, 1] * u[1, l] + g1[ry3, 2] * u[2, l] + g1[ry3, 3] * u[3, l] - u[3, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv3, 0] * z0 + t[rv3, 1] * z1 + t[rv3, 2] * z2 + t[rv3, 3] * z3 + t[rv3, 4] * z4 + t[rv3, 5] * z5 + t[rv3, 6] * z6 + t[rv3, 7] * z7 + t[rv3, 8] * z8 + t[rv3, 9] * z9 + t[rv3, 10] * z10 + t[rv3, 11] * z11 + t[rv3, 12] * z12 + t[rv3, 13] * z13 + t[rv3, 14] * z14 + t[rv3, 15] * z15 + t[rv3, 16] * z16 + t[rv3, 17] * z17 + t[rv3, 18] * z18 + t[rv3, 19] * z19 + t[rv3, 20] * z20 + t[rv3, 21] * z21 + t[rv3, 22] * z22 + t[rv3, 23] * z23 + t[rv3, 24] * z24 + t[rv3, 25] * z25 + t[rv3, 26] * z26 + t[rv3, 27] * z27 + t[rv3, 28] * z28 + t[rv3, 29] * z29 + t[rv3, 30] * z30 + t[rv3, 31] * z31 + t[rv3, 32] * z32 + t[rv3, 33] * z33 + g1[rv3, 0] * u[0, l] + g1[rv3, 1] * u[1, l] + g1[rv3, 2] * u[2, l] + g1[rv3, 3] * u[3, l]) * inv_v - (t[rp3, 0] * z0 + t[rp3, 1] * z1 + t[rp3, 2] * z2 + t[rp3, 3] * z3 + t[rp3, 4] * z4 + t[rp3, 5] * z5 + t[rp3, 6] * z6 + t[rp3, 7] * z7 + t[rp3, 8] * z8 + t[rp3, 9] * z9 + t[rp3, 10] * z10 + t[rp3, 11] * z11 + t[rp3, 12] * z12 + t[rp3, 13] * z13 + t[rp3, 14] * z14 + t[rp3, 15] * z15 + t[rp3, 16] * z16 + t[rp3, 17] * z17 + t[rp3, 18] * z18 + t[rp3, 19] * z19 + t[rp3, 20] * z20 + t[rp3, 21] * z21 + t[rp3, 22] * z22 + t[rp3, 23] * z23 + t[rp3, 24] * z24 + t[rp3, 25] * z25 + t[rp3, 26] * z26 + t[rp3, 27] * z27 + t[rp3, 28] * z28 + t[rp3, 29] * z29 + t[rp3, 30] * z30 + t[rp3, 31] * z31 + t[rp3, 32] * z32 + t[rp3, 33] * z33 + g1[rp3, 0] * u[0, l] + g1[rp3, 1] * u[1, l] + g1[rp3, 2] * u[2, l] + g1[rp3, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for g in range(1, ng):  # the first group is in the state update's lane loop
            r0 = 3 * g
            for l in range(LANES):
                v0 = xs[0, l]; v1 = xs[1, l]; v2 = xs[2, l]; v3 = xs[3, l]; v4 = xs[4, l]; v5 = xs[5, l]; v6 = xs[6, l]; v7 = xs[7, l]; v8 = xs[8, l]; v9 = xs[9, l]; v10 = xs[10, l]; v11 = xs[11, l]; v12 = xs[12, l]; v13 = xs[13, l]; v14 = xs[14, l]; v15 = xs[15, l]; v16 = xs[16, l]; v17 = xs[17, l]; v18 = xs[18, l]; v19 = xs[19, l]; v20 = xs[20, l]; v21 = xs[21, l]; v22 = xs[22, l]; v23 = xs[23, l]; v24 = xs[24, l]; v25 = xs[25, l]; v26 = xs[26, l]; v27 = xs[27, l]; v28 = xs[28, l]; v29 = xs[29, l]; v30 = xs[30, l]; v31 = xs[31, l]; v32 = xs[32, l]; v33 = xs[33, l]
                w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
                o0 = ct[r0 + 0, 0] * v0 + ct[r0 + 0, 1] * v1 + ct[r0 + 0, 2] * v2 + ct[r0 + 0, 3] * v3 + ct[r0 + 0, 4] * v4 + ct[r0 + 0, 5] * v5 + ct[r0 + 0, 6] * v6 + ct[r0 + 0, 7] * v7 + ct[r0 + 0, 8] * v8 + ct[r0 + 0, 9] * v9 + ct[r0 + 0, 10] * v10 + ct[r0 + 0, 11] * v11 + ct[r0 + 0, 12] * v12 + ct[r0 + 0, 13] * v13 + ct[r0 + 0, 14] * v14 + ct[r0 + 0, 15] * v15 + ct[r0 + 0, 16] * v16 + ct[r0 + 0, 17] * v17 + ct[r0 + 0, 18] * v18 + ct[r0 + 0, 19] * v19 + ct[r0 + 0, 20] * v20 + ct[r0 + 0, 21] * v21 + ct[r0 + 0, 22] * v22 + ct[r0 + 0, 23] * v23 + ct[r0 + 0, 24] * v24 + ct[r0 + 0, 25] * v25 + ct[r0 + 0, 26] * v26 + ct[r0 + 0, 27] * v27 + ct[r0 + 0, 28] * v28 + ct[r0 + 0, 29] * v29 + ct[r0 + 0, 30] * v30 + ct[r0 + 0, 31] * v31 + ct[r0 + 0, 32] * v32 + ct[r0 + 0, 33] * v33 + dw[r0 + 0, 0] * w0 + dw[r0 + 0, 1] * w1 + dw[r0 + 0, 2] * w2 + dw[r0 + 0, 3] * w3
                o1 = ct[r0 + 1, 0] * v0 + ct[r0 + 1, 1] * v1 + ct[r0 + 1, 2] * v2 + ct[r0 + 1, 3] * v3 + ct[r0 + 1, 4] * v4 + ct[r0 + 1, 5] * v5 + ct[r0 + 1, 6] * v6 + ct[r0 + 1, 7] * v7 + ct[r0 + 1, 8] * v8 + ct[r0 + 1, 9] * v9 + ct[r0 + 1, 10] * v10 + ct[r0 + 1, 11] * v11 + ct[r0 + 1, 12] * v12 + ct[r0 + 1, 13] * v13 + ct[r0 + 1, 14] * v14 + ct[r0 + 1, 15] * v15 + ct[r0 + 1, 16] * v16 + ct[r0 + 1, 17] * v17 + ct[r0 + 1, 18] * v18 + ct[r0 + 1, 19] * v19 + ct[r0 + 1, 20] * v20 + ct[r0 + 1, 21] * v21 + ct[r0 + 1, 22] * v22 + ct[r0 + 1, 23] * v23 + ct[r0 + 1, 24] * v24 + ct[r0 + 1, 25] * v25 + ct[r0 + 1, 26] * v26 + ct[r0 + 1, 27] * v27 + ct[r0 + 1, 28] * v28 + ct[r0 + 1, 29] * v29 + ct[r0 + 1, 30] * v30 + ct[r0 + 1, 31] * v31 + ct[r0 + 1, 32] * v32 + ct[r0 + 1, 33] * v33 + dw[r0 + 1, 0] * w0 + dw[r0 + 1, 1] * w1 + dw[r0 + 1, 2] * w2 + dw[r0 + 1, 3] * w3
                o2 = ct[r0 + 2, 0] * v0 + ct[r0 + 2, 1] * v1 + ct[r0 + 2, 2] * v2 + ct[r0 + 2, 3] * v3 + ct[r0 + 2, 4] * v4 + ct[r0 + 2, 5] * v5 + ct[r0 + 2, 6] * v6 + ct[r0 + 2, 7] * v7 + ct[r0 + 2, 8] * v8 + ct[r0 + 2, 9] * v9 + ct[r0 + 2, 10] * v10 + ct[r0 + 2, 11] * v11 + ct[r0 + 2, 12] * v12 + ct[r0 + 2, 13] * v13 + ct[r0 + 2, 14] * v14 + ct[r0 + 2, 15] * v15 + ct[r0 + 2, 16] * v16 + ct[r0 + 2, 17] * v17 + ct[r0 + 2, 18] * v18 + ct[r0 + 2, 19] * v19 + ct[r0 + 2, 20] * v20 + ct[r0 + 2, 21] * v21 + ct[r0 + 2, 22] * v22 + ct[r0 + 2, 23] * v23 + ct[r0 + 2, 24] * v24 + ct[r0 + 2, 25] * v25 + ct[r0 + 2, 26] * v26 + ct[r0 + 2, 27] * v27 + ct[r0 + 2, 28] * v28 + ct[r0 + 2, 29] * v29 + ct[r0 + 2, 30] * v30 + ct[r0 + 2, 31] * v31 + ct[r0 + 2, 32] * v32 + ct[r0 + 2, 33] * v33 + dw[r0 + 2, 0] * w0 + dw[r0 + 2, 1] * w1 + dw[r0 + 2, 2] * w2 + dw[r0 + 2, 3] * w3
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        for l in range(LANES):
            z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]; z12 = xs[12, l]; z13 = xs[13, l]; z14 = xs[14, l]; z15 = xs[15, l]; z16 = xs[16, l]; z17 = xs[17, l]; z18 = xs[18, l]; z19 = xs[19, l]; z20 = xs[20, l]; z21 = xs[21, l]; z22 = xs[22, l]; z23 = xs[23, l]; z24 = xs[24, l]; z25 = xs[25, l]; z26 = xs[26, l]; z27 = xs[27, l]; z28 = xs[28, l]; z29 = xs[29, l]; z30 = xs[30, l]; z31 = xs[31, l]; z32 = xs[32, l]; z33 = xs[33, l]
            w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
            y0 = c0_0 * z0 + c0_1 * z1 + c0_2 * z2 + c0_3 * z3 + c0_4 * z4 + c0_5 * z5 + c0_6 * z6 + c0_7 * z7 + c0_8 * z8 + c0_9 * z9 + c0_10 * z10 + c0_11 * z11 + c0_12 * z12 + c0_13 * z13 + c0_14 * z14 + c0_15 * z15 + c0_16 * z16 + c0_17 * z17 + c0_18 * z18 + c0_19 * z19 + c0_20 * z20 + c0_21 * z21 + c0_22 * z22 + c0_23 * z23 + c0_24 * z24 + c0_25 * z25 + c0_26 * z26 + c0_27 * z27 + c0_28 * z28 + c0_29 * z29 + c0_30 * z30 + c0_31 * z31 + c0_32 * z32 + c0_33 * z33 + d0_0 * w0 + d0_1 * w1 + d0_2 * w2 + d0_3 * w3
            y1 = c1_0 * z0 + c1_1 * z1 + c1_2 * z2 + c1_3 * z3 + c1_4 * z4 + c1_5 * z5 + c1_6 * z6 + c1_7 * z7 + c1_8 * z8 + c1_9 * z9 + c1_10 * z10 + c1_11 * z11 + c1_12 * z12 + c1_13 * z13 + c1_14 * z14 + c1_15 * z15 + c1_16 * z16 + c1_17 * z17 + c1_18 * z18 + c1_19 * z19 + c1_20 * z20 + c1_21 * z21 + c1_22 * z22 + c1_23 * z23 + c1_24 * z24 + c1_25 * z25 + c1_26 * z26 + c1_27 * z27 + c1_28 * z28 + c1_29 * z29 + c1_30 * z30 + c1_31 * z31 + c1_32 * z32 + c1_33 * z33 + d1_0 * w0 + d1_1 * w1 + d1_2 * w2 + d1_3 * w3
            y2 = c2_0 * z0 + c2_1 * z1 + c2_2 * z2 + c2_3 * z3 + c2_4 * z4 + c2_5 * z5 + c2_6 * z6 + c2_7 * z7 + c2_8 * z8 + c2_9 * z9 + c2_10 * z10 + c2_11 * z11 + c2_12 * z12 + c2_13 * z13 + c2_14 * z14 + c2_15 * z15 + c2_16 * z16 + c2_17 * z17 + c2_18 * z18 + c2_19 * z19 + c2_20 * z20 + c2_21 * z21 + c2_22 * z22 + c2_23 * z23 + c2_24 * z24 + c2_25 * z25 + c2_26 * z26 + c2_27 * z27 + c2_28 * z28 + c2_29 * z29 + c2_30 * z30 + c2_31 * z31 + c2_32 * z32 + c2_33 * z33 + d2_0 * w0 + d2_1 * w1 + d2_2 * w2 + d2_3 * w3
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * z0 + p0_1 * z1 + a0_0 * w0 + a0_1 * w1 + a0_2 * w2 + a0_3 * w3
            xs[1, l] = p1_0 * z0 + p1_1 * z1 + a1_0 * w0 + a1_1 * w1 + a1_2 * w2 + a1_3 * w3
            xs[2, l] = p2_0 * z2 + p2_1 * z3 + a2_0 * w0 + a2_1 * w1 + a2_2 * w2 + a2_3 * w3
            xs[3, l] = p3_0 * z2 + p3_1 * z3 + a3_0 * w0 + a3_1 * w1 + a3_2 * w2 + a3_3 * w3
            xs[4, l] = p4_0 * z4 + p4_1 * z5 + a4_0 * w0 + a4_1 * w1 + a4_2 * w2 + a4_3 * w3
            xs[5, l] = p5_0 * z4 + p5_1 * z5 + a5_0 * w0 + a5_1 * w1 + a5_2 * w2 + a5_3 * w3
            xs[6, l] = p6_0 * z6 + p6_1 * z7 + a6_0 * w0 + a6_1 * w1 + a6_2 * w2 + a6_3 * w3
            xs[7, l] = p7_0 * z6 + p7_1 * z7 + a7_0 * w0 + a7_1 * w1 + a7_2 * w2 + a7_3 * w3
            xs[8, l] = p8_0 * z8 + p8_1 * z9 + a8_0 * w0 + a8_1 * w1 + a8_2 * w2 + a8_3 * w3
            xs[9, l] = p9_0 * z8 + p9_1 * z9 + a9_0 * w0 + a9_1 * w1 + a9_2 * w2 + a9_3 * w3
            xs[10, l] = p10_0 * z10 + p10_1 * z11 + a10_0 * w0 + a10_1 * w1 + a10_2 * w2 + a10_3 * w3
            xs[11, l] = p11_0 * z10 + p11_1 * z11 + a11_0 * w0 + a11_1 * w1 + a11_2 * w2 + a11_3 * w3
            xs[12, l] = p12_0 * z12 + p12_1 * z13 + a12_0 * w0 + a12_1 * w1 + a12_2 * w2 + a12_3 * w3
            xs[13, l] = p13_0 * z12 + p13_1 * z13 + a13_0 * w0 + a13_1 * w1 + a13_2 * w2 + a13_3 * w3
            xs[14, l] = p14_0 * z14 + p14_1 * z15 + a14_0 * w0 + a14_1 * w1 + a14_2 * w2 + a14_3 * w3
            xs[15, l] = p15_0 * z14 + p15_1 * z15 + a15_0 * w0 + a15_1 * w1 + a15_2 * w2 + a15_3 * w3
            xs[16, l] = p16_0 * z16 + p16_1 * z17 + a16_0 * w0 + a16_1 * w1 + a16_2 * w2 + a16_3 * w3
            xs[17, l] = p17_0 * z16 + p17_1 * z17 + a17_0 * w0 + a17_1 * w1 + a17_2 * w2 + a17_3 * w3
            xs[18, l] = p18_0 * z18 + p18_1 * z19 + a18_0 * w0 + a18_1 * w1 + a18_2 * w2 + a18_3 * w3
            xs[19, l] = p19_0 * z18 + p19_1 * z19 + a19_0 * w0 + a19_1 * w1 + a19_2 * w2 + a19_3 * w3
            xs[20, l] = p20_0 * z20 + p20_1 * z21 + a20_0 * w0 + a20_1 * w1 + a20_2 * w2 + a20_3 * w3
            xs[21, l] = p21_0 * z20 + p21_1 * z21 + a21_0 * w0 + a21_1 * w1 + a21_2 * w2 + a21_3 * w3
            xs[22, l] = p22_0 * z22 + p22_1 * z23 + a22_0 * w0 + a22_1 * w1 + a22_2 * w2 + a22_3 * w3
            xs[23, l] = p23_0 * z22 + p23_1 * z23 + a23_0 * w0 + a23_1 * w1 + a23_2 * w2 + a23_3 * w3
            xs[24, l] = p24_0 * z24 + p24_1 * z25 + a24_0 * w0 + a24_1 * w1 + a24_2 * w2 + a24_3 * w3
            xs[25, l] = p25_0 * z24 + p25_1 * z25 + a25_0 * w0 + a25_1 * w1 + a25_2 * w2 + a25_3 * w3
            xs[26, l] = p26_0 * z26 + p26_1 * z27 + a26_0 * w0 + a26_1 * w1 + a26_2 * w2 + a26_3 * w3
            xs[27, l] = p27_0 * z26 + p27_1 * z27 + a27_0 * w0 + a27_1 * w1 + a27_2 * w2 + a27_3 * w3
            xs[28, l] = p28_0 * z28 + p28_1 * z29 + a28_0 * w0 + a28_1 * w1 + a28_2 * w2 + a28_3 * w3
            xs[29, l] = p29_0 * z28 + p29_1 * z29 + a29_0 * w0 + a29_1 * w1 + a29_2 * w2 + a29_3 * w3
            xs[30, l] = p30_0 * z30 + p30_1 * z31 + a30_0 * w0 + a30_1 * w1 + a30_2 * w2 + a30_3 * w3
            xs[31, l] = p31_0 * z30 + p31_1 * z31 + a31_0 * w0 + a31_1 * w1 + a31_2 * w2 + a31_3 * w3
            xs[32, l] = p32_0 * z32 + p32_1 * z33 + a32_0 * w0 + a32_1 * w1 + a32_2 * w2 + a32_3 * w3
            xs[33, l] = p33_0 * z32 + p33_1 * z33 + a33_0 * w0 + a33_1 * w1 + a33_2 * w2 + a33_3 * w3
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    _read_inputs(u, eta, offs, n_steps, l0)
    _from_modal(ws, xs, t, g1, u)
    for i in range(34):
        for l in range(LANES):
            xs[i, l] = ws[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(34):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def vx_exact_modal_coach_y32(x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """Exact (first-order-hold) steps of a vehicle of 34 states and 4 inputs in modal coordinates.

    w = x - g1 u = t z, z+ = lam z + gz u_k (lam (34, 2): row i of the 2x2 block of i), y = ct z + dw u_k,
    u_k[j] = eta[k + offs[j]]; ct, dw padded to a multiple of 3 rows. As
    :func:`simulator.engine._kernels.exact_modal_chunk` for K inputs.
    """
    for blk in prange(x.shape[1] // LANES):
        _vx_exact_modal_coach_y32_block(np.int64(blk), x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v)


@njit(**_JIT)
def _vx_rk4_coach_y32_block(blk, x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """One block of LANES lanes of :func:`vx_rk4_coach_y32`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = -(-ny // 3)
    xs = np.empty((34, LANES))
    ws = np.empty((34, LANES))
    u = np.empty((4, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(34):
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
    uh = np.empty((4, LANES))
    u1 = np.empty((4, LANES))
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    ry0 = wy[0]; rv0 = wyd[0]; rp0 = wpsi[0]; ry1 = wy[1]; rv1 = wyd[1]; rp1 = wpsi[1]; ry2 = wy[2]; rv2 = wyd[2]; rp2 = wpsi[2]; ry3 = wy[3]; rv3 = wyd[3]; rp3 = wpsi[3]
    a0_15 = a[0, 15]
    a1_16 = a[1, 16]
    a2_17 = a[2, 17]
    a3_18 = a[3, 18]
    a4_19 = a[4, 19]
    a5_20 = a[5, 20]
    a6_21 = a[6, 21]
    a7_22 = a[7, 22]
    a8_23 = a[8, 23]
    a9_24 = a[9, 24]
    a10_25 = a[10, 25]
    a11_26 = a[11, 26]
    a12_27 = a[12, 27]
    a13_28 = a[13, 28]
    a14_29 = a[14, 29]
    a15_0 = a[15, 0]; a15_2 = a[15, 2]; a15_3 = a[15, 3]; a15_5 = a[15, 5]; a15_15 = a[15, 15]; a15_17 = a[15, 17]; a15_18 = a[15, 18]; a15_20 = a[15, 20]
    a16_1 = a[16, 1]; a16_3 = a[16, 3]; a16_4 = a[16, 4]; a16_5 = a[16, 5]; a16_6 = a[16, 6]; a16_16 = a[16, 16]; a16_18 = a[16, 18]; a16_20 = a[16, 20]; a16_30 = a[16, 30]; a16_31 = a[16, 31]; a16_32 = a[16, 32]; a16_33 = a[16, 33]
    a17_0 = a[17, 0]; a17_2 = a[17, 2]; a17_3 = a[17, 3]; a17_5 = a[17, 5]; a17_15 = a[17, 15]; a17_17 = a[17, 17]; a17_18 = a[17, 18]; a17_20 = a[17, 20]
    a18_0 = a[18, 0]; a18_1 = a[18, 1]; a18_2 = a[18, 2]; a18_3 = a[18, 3]; a18_7 = a[18, 7]; a18_9 = a[18, 9]; a18_15 = a[18, 15]; a18_16 = a[18, 16]; a18_17 = a[18, 17]; a18_18 = a[18, 18]; a18_22 = a[18, 22]; a18_24 = a[18, 24]
    a19_1 = a[19, 1]; a19_4 = a[19, 4]; a19_7 = a[19, 7]; a19_8 = a[19, 8]; a19_9 = a[19, 9]; a19_10 = a[19, 10]; a19_19 = a[19, 19]; a19_22 = a[19, 22]; a19_23 = a[19, 23]; a19_24 = a[19, 24]; a19_25 = a[19, 25]; a19_30 = a[19, 30]; a19_31 = a[19, 31]
    a20_0 = a[20, 0]; a20_1 = a[20, 1]; a20_2 = a[20, 2]; a20_5 = a[20, 5]; a20_11 = a[20, 11]; a20_13 = a[20, 13]; a20_15 = a[20, 15]; a20_16 = a[20, 16]; a20_17 = a[20, 17]; a20_20 = a[20, 20]; a20_26 = a[20, 26]; a20_28 = a[20, 28]
    a21_1 = a[21, 1]; a21_6 = a[21, 6]; a21_11 = a[21, 11]; a21_12 = a[21, 12]; a21_13 = a[21, 13]; a21_14 = a[21, 14]; a21_21 = a[21, 21]; a21_26 = a[21, 26]; a21_27 = a[21, 27]; a21_28 = a[21, 28]; a21_29 = a[21, 29]; a21_32 = a[21, 32]; a21_33 = a[21, 33]
    a22_3 = a[22, 3]; a22_4 = a[22, 4]; a22_7 = a[22, 7]; a22_8 = a[22, 8]; a22_18 = a[22, 18]; a22_19 = a[22, 19]; a22_22 = a[22, 22]
    a23_4 = a[23, 4]; a23_7 = a[23, 7]; a23_8 = a[23, 8]; a23_19 = a[23, 19]; a23_23 = a[23, 23]; b23_0 = b[23, 0]
    a24_3 = a[24, 3]; a24_4 = a[24, 4]; a24_9 = a[24, 9]; a24_10 = a[24, 10]; a24_18 = a[24, 18]; a24_19 = a[24, 19]; a24_24 = a[24, 24]
    a25_4 = a[25, 4]; a25_9 = a[25, 9]; a25_10 = a[25, 10]; a25_19 = a[25, 19]; a25_25 = a[25, 25]; b25_1 = b[25, 1]
    a26_5 = a[26, 5]; a26_6 = a[26, 6]; a26_11 = a[26, 11]; a26_12 = a[26, 12]; a26_20 = a[26, 20]; a26_21 = a[26, 21]; a26_26 = a[26, 26]
    a27_6 = a[27, 6]; a27_11 = a[27, 11]; a27_12 = a[27, 12]; a27_21 = a[27, 21]; a27_27 = a[27, 27]; b27_2 = b[27, 2]
    a28_5 = a[28, 5]; a28_6 = a[28, 6]; a28_13 = a[28, 13]; a28_14 = a[28, 14]; a28_20 = a[28, 20]; a28_21 = a[28, 21]; a28_28 = a[28, 28]
    a29_6 = a[29, 6]; a29_13 = a[29, 13]; a29_14 = a[29, 14]; a29_21 = a[29, 21]; a29_29 = a[29, 29]; b29_3 = b[29, 3]
    a30_1 = a[30, 1]; a30_4 = a[30, 4]; a30_30 = a[30, 30]
    a31_1 = a[31, 1]; a31_4 = a[31, 4]; a31_31 = a[31, 31]
    a32_1 = a[32, 1]; a32_6 = a[32, 6]; a32_32 = a[32, 32]
    a33_1 = a[33, 1]; a33_6 = a[33, 6]; a33_33 = a[33, 33]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]; c0_12 = c[0, 12]; c0_13 = c[0, 13]; c0_14 = c[0, 14]; c0_15 = c[0, 15]; c0_16 = c[0, 16]; c0_17 = c[0, 17]; c0_18 = c[0, 18]; c0_19 = c[0, 19]; c0_20 = c[0, 20]; c0_21 = c[0, 21]; c0_22 = c[0, 22]; c0_23 = c[0, 23]; c0_24 = c[0, 24]; c0_25 = c[0, 25]; c0_26 = c[0, 26]; c0_27 = c[0, 27]; c0_28 = c[0, 28]; c0_29 = c[0, 29]; c0_30 = c[0, 30]; c0_31 = c[0, 31]; c0_32 = c[0, 32]; c0_33 = c[0, 33]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]; c1_12 = c[1, 12]; c1_13 = c[1, 13]; c1_14 = c[1, 14]; c1_15 = c[1, 15]; c1_16 = c[1, 16]; c1_17 = c[1, 17]; c1_18 = c[1, 18]; c1_19 = c[1, 19]; c1_20 = c[1, 20]; c1_21 = c[1, 21]; c1_22 = c[1, 22]; c1_23 = c[1, 23]; c1_24 = c[1, 24]; c1_25 = c[1, 25]; c1_26 = c[1, 26]; c1_27 = c[1, 27]; c1_28 = c[1, 28]; c1_29 = c[1, 29]; c1_30 = c[1, 30]; c1_31 = c[1, 31]; c1_32 = c[1, 32]; c1_33 = c[1, 33]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]; c2_12 = c[2, 12]; c2_13 = c[2, 13]; c2_14 = c[2, 14]; c2_15 = c[2, 15]; c2_16 = c[2, 16]; c2_17 = c[2, 17]; c2_18 = c[2, 18]; c2_19 = c[2, 19]; c2_20 = c[2, 20]; c2_21 = c[2, 21]; c2_22 = c[2, 22]; c2_23 = c[2, 23]; c2_24 = c[2, 24]; c2_25 = c[2, 25]; c2_26 = c[2, 26]; c2_27 = c[2, 27]; c2_28 = c[2, 28]; c2_29 = c[2, 29]; c2_30 = c[2, 30]; c2_31 = c[2, 31]; c2_32 = c[2, 32]; c2_33 = c[2, 33]
    d0_0 = d[0, 0]; d0_1 = d[0, 1]; d0_2 = d[0, 2]; d0_3 = d[0, 3]
    d1_0 = d[1, 0]; d1_1 = d[1, 1]; d1_2 = d[1, 2]; d1_3 = d[1, 3]
    d2_0 = d[2, 0]; d2_1 = d[2, 1]; d2_2 = d[2, 2]; d2_3 = d[2, 3]
    for k in range(n_steps):
        _read_inputs(u, eta, offs, 2 * k, l0)
        _read_inputs(uh, eta, offs, 2 * k + 1, l0)
        _read_inputs(u1, eta, offs, 2 * k + 2, l0)
        if want_states:
            for i in range(34):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        if want_vmax:
            for l in range(LANES):
                dv = abs(xs[ry0, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv0, l]) * inv_v - (xs[rp0, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry1, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv1, l]) * inv_v - (xs[rp1, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry2, l] - u[2, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv2, l]) * inv_v - (xs[rp2, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry3, l] - u[3, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv3, l]) * inv_v - (xs[rp3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for g in range(1, ng):  # the first group is in the state update's lane loop
            r0 = 3 * g
            for l in range(LANES):
                v0 = xs[0, l]; v1 = xs[1, l]; v2 = xs[2, l]; v3 = xs[3, l]; v4 = xs[4, l]; v5 = xs[5, l]; v6 = xs[6, l]; v7 = xs[7, l]; v8 = xs[8, l]; v9 = xs[9, l]; v10 = xs[10, l]; v11 = xs[11, l]; v12 = xs[12, l]; v13 = xs[13, l]; v14 = xs[14, l]; v15 = xs[15, l]; v16 = xs[16, l]; v17 = xs[17, l]; v18 = xs[18, l]; v19 = xs[19, l]; v20 = xs[20, l]; v21 = xs[21, l]; v22 = xs[22, l]; v23 = xs[23, l]; v24 = xs[24, l]; v25 = xs[25, l]; v26 = xs[26, l]; v27 = xs[27, l]; v28 = xs[28, l]; v29 = xs[29, l]; v30 = xs[30, l]; v31 = xs[31, l]; v32 = xs[32, l]; v33 = xs[33, l]
                w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
                o0 = c[r0 + 0, 0] * v0 + c[r0 + 0, 1] * v1 + c[r0 + 0, 2] * v2 + c[r0 + 0, 3] * v3 + c[r0 + 0, 4] * v4 + c[r0 + 0, 5] * v5 + c[r0 + 0, 6] * v6 + c[r0 + 0, 7] * v7 + c[r0 + 0, 8] * v8 + c[r0 + 0, 9] * v9 + c[r0 + 0, 10] * v10 + c[r0 + 0, 11] * v11 + c[r0 + 0, 12] * v12 + c[r0 + 0, 13] * v13 + c[r0 + 0, 14] * v14 + c[r0 + 0, 15] * v15 + c[r0 + 0, 16] * v16 + c[r0 + 0, 17] * v17 + c[r0 + 0, 18] * v18 + c[r0 + 0, 19] * v19 + c[r0 + 0, 20] * v20 + c[r0 + 0, 21] * v21 + c[r0 + 0, 22] * v22 + c[r0 + 0, 23] * v23 + c[r0 + 0, 24] * v24 + c[r0 + 0, 25] * v25 + c[r0 + 0, 26] * v26 + c[r0 + 0, 27] * v27 + c[r0 + 0, 28] * v28 + c[r0 + 0, 29] * v29 + c[r0 + 0, 30] * v30 + c[r0 + 0, 31] * v31 + c[r0 + 0, 32] * v32 + c[r0 + 0, 33] * v33 + d[r0 + 0, 0] * w0 + d[r0 + 0, 1] * w1 + d[r0 + 0, 2] * w2 + d[r0 + 0, 3] * w3
                o1 = c[r0 + 1, 0] * v0 + c[r0 + 1, 1] * v1 + c[r0 + 1, 2] * v2 + c[r0 + 1, 3] * v3 + c[r0 + 1, 4] * v4 + c[r0 + 1, 5] * v5 + c[r0 + 1, 6] * v6 + c[r0 + 1, 7] * v7 + c[r0 + 1, 8] * v8 + c[r0 + 1, 9] * v9 + c[r0 + 1, 10] * v10 + c[r0 + 1, 11] * v11 + c[r0 + 1, 12] * v12 + c[r0 + 1, 13] * v13 + c[r0 + 1, 14] * v14 + c[r0 + 1, 15] * v15 + c[r0 + 1, 16] * v16 + c[r0 + 1, 17] * v17 + c[r0 + 1, 18] * v18 + c[r0 + 1, 19] * v19 + c[r0 + 1, 20] * v20 + c[r0 + 1, 21] * v21 + c[r0 + 1, 22] * v22 + c[r0 + 1, 23] * v23 + c[r0 + 1, 24] * v24 + c[r0 + 1, 25] * v25 + c[r0 + 1, 26] * v26 + c[r0 + 1, 27] * v27 + c[r0 + 1, 28] * v28 + c[r0 + 1, 29] * v29 + c[r0 + 1, 30] * v30 + c[r0 + 1, 31] * v31 + c[r0 + 1, 32] * v32 + c[r0 + 1, 33] * v33 + d[r0 + 1, 0] * w0 + d[r0 + 1, 1] * w1 + d[r0 + 1, 2] * w2 + d[r0 + 1, 3] * w3
                o2 = c[r0 + 2, 0] * v0 + c[r0 + 2, 1] * v1 + c[r0 + 2, 2] * v2 + c[r0 + 2, 3] * v3 + c[r0 + 2, 4] * v4 + c[r0 + 2, 5] * v5 + c[r0 + 2, 6] * v6 + c[r0 + 2, 7] * v7 + c[r0 + 2, 8] * v8 + c[r0 + 2, 9] * v9 + c[r0 + 2, 10] * v10 + c[r0 + 2, 11] * v11 + c[r0 + 2, 12] * v12 + c[r0 + 2, 13] * v13 + c[r0 + 2, 14] * v14 + c[r0 + 2, 15] * v15 + c[r0 + 2, 16] * v16 + c[r0 + 2, 17] * v17 + c[r0 + 2, 18] * v18 + c[r0 + 2, 19] * v19 + c[r0 + 2, 20] * v20 + c[r0 + 2, 21] * v21 + c[r0 + 2, 22] * v22 + c[r0 + 2, 23] * v23 + c[r0 + 2, 24] * v24 + c[r0 + 2, 25] * v25 + c[r0 + 2, 26] * v26 + c[r0 + 2, 27] * v27 + c[r0 + 2, 28] * v28 + c[r0 + 2, 29] * v29 + c[r0 + 2, 30] * v30 + c[r0 + 2, 31] * v31 + c[r0 + 2, 32] * v32 + c[r0 + 2, 33] * v33 + d[r0 + 2, 0] * w0 + d[r0 + 2, 1] * w1 + d[r0 + 2, 2] * w2 + d[r0 + 2, 3] * w3
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]; x12 = xs[12, l]; x13 = xs[13, l]; x14 = xs[14, l]; x15 = xs[15, l]; x16 = xs[16, l]; x17 = xs[17, l]; x18 = xs[18, l]; x19 = xs[19, l]; x20 = xs[20, l]; x21 = xs[21, l]; x22 = xs[22, l]; x23 = xs[23, l]; x24 = xs[24, l]; x25 = xs[25, l]; x26 = xs[26, l]; x27 = xs[27, l]; x28 = xs[28, l]; x29 = xs[29, l]; x30 = xs[30, l]; x31 = xs[31, l]; x32 = xs[32, l]; x33 = xs[33, l]
            u0_0 = u[0, l]; u0_1 = u[1, l]; u0_2 = u[2, l]; u0_3 = u[3, l]
            uh_0 = uh[0, l]; uh_1 = uh[1, l]; uh_2 = uh[2, l]; uh_3 = uh[3, l]
            u1_0 = u1[0, l]; u1_1 = u1[1, l]; u1_2 = u1[2, l]; u1_3 = u1[3, l]
            y0 = c0_0 * x0 + c0_1 * x1 + c0_2 * x2 + c0_3 * x3 + c0_4 * x4 + c0_5 * x5 + c0_6 * x6 + c0_7 * x7 + c0_8 * x8 + c0_9 * x9 + c0_10 * x10 + c0_11 * x11 + c0_12 * x12 + c0_13 * x13 + c0_14 * x14 + c0_15 * x15 + c0_16 * x16 + c0_17 * x17 + c0_18 * x18 + c0_19 * x19 + c0_20 * x20 + c0_21 * x21 + c0_22 * x22 + c0_23 * x23 + c0_24 * x24 + c0_25 * x25 + c0_26 * x26 + c0_27 * x27 + c0_28 * x28 + c0_29 * x29 + c0_30 * x30 + c0_31 * x31 + c0_32 * x32 + c0_33 * x33 + d0_0 * u0_0 + d0_1 * u0_1 + d0_2 * u0_2 + d0_3 * u0_3
            y1 = c1_0 * x0 + c1_1 * x1 + c1_2 * x2 + c1_3 * x3 + c1_4 * x4 + c1_5 * x5 + c1_6 * x6 + c1_7 * x7 + c1_8 * x8 + c1_9 * x9 + c1_10 * x10 + c1_11 * x11 + c1_12 * x12 + c1_13 * x13 + c1_14 * x14 + c1_15 * x15 + c1_16 * x16 + c1_17 * x17 + c1_18 * x18 + c1_19 * x19 + c1_20 * x20 + c1_21 * x21 + c1_22 * x22 + c1_23 * x23 + c1_24 * x24 + c1_25 * x25 + c1_26 * x26 + c1_27 * x27 + c1_28 * x28 + c1_29 * x29 + c1_30 * x30 + c1_31 * x31 + c1_32 * x32 + c1_33 * x33 + d1_0 * u0_0 + d1_1 * u0_1 + d1_2 * u0_2 + d1_3 * u0_3
            y2 = c2_0 * x0 + c2_1 * x1 + c2_2 * x2 + c2_3 * x3 + c2_4 * x4 + c2_5 * x5 + c2_6 * x6 + c2_7 * x7 + c2_8 * x8 + c2_9 * x9 + c2_10 * x10 + c2_11 * x11 + c2_12 * x12 + c2_13 * x13 + c2_14 * x14 + c2_15 * x15 + c2_16 * x16 + c2_17 * x17 + c2_18 * x18 + c2_19 * x19 + c2_20 * x20 + c2_21 * x21 + c2_22 * x22 + c2_23 * x23 + c2_24 * x24 + c2_25 * x25 + c2_26 * x26 + c2_27 * x27 + c2_28 * x28 + c2_29 * x29 + c2_30 * x30 + c2_31 * x31 + c2_32 * x32 + c2_33 * x33 + d2_0 * u0_0 + d2_1 * u0_1 + d2_2 * u0_2 + d2_3 * u0_3
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            k1_0 = a0_15 * x15
            k1_1 = a1_16 * x16
            k1_2 = a2_17 * x17
            k1_3 = a3_18 * x18
            k1_4 = a4_19 * x19
            k1_5 = a5_20 * x20
            k1_6 = a6_21 * x21
            k1_7 = a7_22 * x22
            k1_8 = a8_23 * x23
            k1_9 = a9_24 * x24
            k1_10 = a10_25 * x25
            k1_11 = a11_26 * x26
            k1_12 = a12_27 * x27
            k1_13 = a13_28 * x28
            k1_14 = a14_29 * x29
            k1_15 = a15_0 * x0 + a15_2 * x2 + a15_3 * x3 + a15_5 * x5 + a15_15 * x15 + a15_17 * x17 + a15_18 * x18 + a15_20 * x20
            k1_16 = a16_1 * x1 + a16_3 * x3 + a16_4 * x4 + a16_5 * x5 + a16_6 * x6 + a16_16 * x16 + a16_18 * x18 + a16_20 * x20 + a16_30 * x30 + a16_31 * x31 + a16_32 * x32 + a16_33 * x33
            k1_17 = a17_0 * x0 + a17_2 * x2 + a17_3 * x3 + a17_5 * x5 + a17_15 * x15 + a17_17 * x17 + a17_18 * x18 + a17_20 * x20
            k1_18 = a18_0 * x0 + a18_1 * x1 + a18_2 * x2 + a18_3 * x3 + a18_7 * x7 + a18_9 * x9 + a18_15 * x15 + a18_16 * x16 + a18_17 * x17 + a18_18 * x18 + a18_22 * x22 + a18_24 * x24
            k1_19 = a19_1 * x1 + a19_4 * x4 + a19_7 * x7 + a19_8 * x8 + a19_9 * x9 + a19_10 * x10 + a19_19 * x19 + a19_22 * x22 + a19_23 * x23 + a19_24 * x24 + a19_25 * x25 + a19_30 * x30 + a19_31 * x31
            k1_20 = a20_0 * x0 + a20_1 * x1 + a20_2 * x2 + a20_5 * x5 + a20_11 * x11 + a20_13 * x13 + a20_15 * x15 + a20_16 * x16 + a20_17 * x17 + a20_20 * x20 + a20_26 * x26 + a20_28 * x28
            k1_21 = a21_1 * x1 + a21_6 * x6 + a21_11 * x11 + a21_12 * x12 + a21_13 * x13 + a21_14 * x14 + a21_21 * x21 + a21_26 * x26 + a21_27 * x27 + a21_28 * x28 + a21_29 * x29 + a21_32 * x32 + a21_33 * x33
            k1_22 = a22_3 * x3 + a22_4 * x4 + a22_7 * x7 + a22_8 * x8 + a22_18 * x18 + a22_19 * x19 + a22_22 * x22
            k1_23 = a23_4 * x4 + a23_7 * x7 + a23_8 * x8 + a23_19 * x19 + a23_23 * x23 + b23_0 * u0_0
            k1_24 = a24_3 * x3 + a24_4 * x4 + a24_9 * x9 + a24_10 * x10 + a24_18 * x18 + a24_19 * x19 + a24_24 * x24
            k1_25 = a25_4 * x4 + a25_9 * x9 + a25_10 * x10 + a25_19 * x19 + a25_25 * x25 + b25_1 * u0_1
            k1_26 = a26_5 * x5 + a26_6 * x6 + a26_11 * x11 + a26_12 * x12 + a26_20 * x20 + a26_21 * x21 + a26_26 * x26
            k1_27 = a27_6 * x6 + a27_11 * x11 + a27_12 * x12 + a27_21 * x21 + a27_27 * x27 + b27_2 * u0_2
            k1_28 = a28_5 * x5 + a28_6 * x6 + a28_13 * x13 + a28_14 * x14 + a28_20 * x20 + a28_21 * x21 + a28_28 * x28
            k1_29 = a29_6 * x6 + a29_13 * x13 + a29_14 * x14 + a29_21 * x21 + a29_29 * x29 + b29_3 * u0_3
            k1_30 = a30_1 * x1 + a30_4 * x4 + a30_30 * x30
            k1_31 = a31_1 * x1 + a31_4 * x4 + a31_31 * x31
            k1_32 = a32_1 * x1 + a32_6 * x6 + a32_32 * x32
            k1_33 = a33_1 * x1 + a33_6 * x6 + a33_33 * x33
            X2_0 = x0 + h2 * k1_0
            X2_1 = x1 + h2 * k1_1
            X2_2 = x2 + h2 * k1_2
            X2_3 = x3 + h2 * k1_3
            X2_4 = x4 + h2 * k1_4
            X2_5 = x5 + h2 * k1_5
            X2_6 = x6 + h2 * k1_6
            X2_7 = x7 + h2 * k1_7
            X2_8 = x8 + h2 * k1_8
            X2_9 = x9 + h2 * k1_9
            X2_10 = x10 + h2 * k1_10
            X2_11 = x11 + h2 * k1_11
            X2_12 = x12 + h2 * k1_12
            X2_13 = x13 + h2 * k1_13
            X2_14 = x14 + h2 * k1_14
            X2_15 = x15 + h2 * k1_15
            X2_16 = x16 + h2 * k1_16
            X2_17 = x17 + h2 * k1_17
            X2_18 = x18 + h2 * k1_18
            X2_19 = x19 + h2 * k1_19
            X2_20 = x20 + h2 * k1_20
            X2_21 = x21 + h2 * k1_21
            X2_22 = x22 + h2 * k1_22
            X2_23 = x23 + h2 * k1_23
            X2_24 = x24 + h2 * k1_24
            X2_25 = x25 + h2 * k1_25
            X2_26 = x26 + h2 * k1_26
            X2_27 = x27 + h2 * k1_27
            X2_28 = x28 + h2 * k1_28
            X2_29 = x29 + h2 * k1_29
            X2_30 = x30 + h2 * k1_30
            X2_31 = x31 + h2 * k1_31
            X2_32 = x32 + h2 * k1_32
            X2_33 = x33 + h2 * k1_33
            k2_0 = a0_15 * X2_15
            k2_1 = a1_16 * X2_16
            k2_2 = a2_17 * X2_17
            k2_3 = a3_18 * X2_18
            k2_4 = a4_19 * X2_19
            k2_5 = a5_20 * X2_20
            k2_6 = a6_21 * X2_21
            k2_7 = a7_22 * X2_22
            k2_8 = a8_23 * X2_23
            k2_9 = a9_24 * X2_24
            k2_10 = a10_25 * X2_25
            k2_11 = a11_26 * X2_26
            k2_12 = a12_27 * X2_27
            k2_13 = a13_28 * X2_28
            k2_14 = a14_29 * X2_29
            k2_15 = a15_0 * X2_0 + a15_2 * X2_2 + a15_3 * X2_3 + a15_5 * X2_5 + a15_15 * X2_15 + a15_17 * X2_17 + a15_18 * X2_18 + a15_20 * X2_20
            k2_16 = a16_1 * X2_1 + a16_3 * X2_3 + a16_4 * X2_4 + a16_5 * X2_5 + a16_6 * X2_6 + a16_16 * X2_16 + a16_18 * X2_18 + a16_20 * X2_20 + a16_30 * X2_30 + a16_31 * X2_31 + a16_32 * X2_32 + a16_33 * X2_33
            k2_17 = a17_0 * X2_0 + a17_2 * X2_2 + a17_3 * X2_3 + a17_5 * X2_5 + a17_15 * X2_15 + a17_17 * X2_17 + a17_18 * X2_18 + a17_20 * X2_20
            k2_18 = a18_0 * X2_0 + a18_1 * X2_1 + a18_2 * X2_2 + a18_3 * X2_3 + a18_7 * X2_7 + a18_9 * X2_9 + a18_15 * X2_15 + a18_16 * X2_16 + a18_17 * X2_17 + a18_18 * X2_18 + a18_22 * X2_22 + a18_24 * X2_24
            k2_19 = a19_1 * X2_1 + a19_4 * X2_4 + a19_7 * X2_7 + a19_8 * X2_8 + a19_9 * X2_9 + a19_10 * X2_10 + a19_19 * X2_19 + a19_22 * X2_22 + a19_23 * X2_23 + a19_24 * X2_24 + a19_25 * X2_25 + a19_30 * X2_30 + a19_31 * X2_31
            k2_20 = a20_0 * X2_0 + a20_1 * X2_1 + a20_2 * X2_2 + a20_5 * X2_5 + a20_11 * X2_11 + a20_13 * X2_13 + a20_15 * X2_15 + a20_16 * X2_16 + a20_17 * X2_17 + a20_20 * X2_20 + a20_26 * X2_26 + a20_28 * X2_28
            k2_21 = a21_1 * X2_1 + a21_6 * X2_6 + a21_11 * X2_11 + a21_12 * X2_12 + a21_13 * X2_13 + a21_14 * X2_14 + a21_21 * X2_21 + a21_26 * X2_26 + a21_27 * X2_27 + a21_28 * X2_28 + a21_29 * X2_29 + a21_32 * X2_32 + a21_33 * X2_33
            k2_22 = a22_3 * X2_3 + a22_4 * X2_4 + a22_7 * X2_7 + a22_8 * X2_8 + a22_18 * X2_18 + a22_19 * X2_19 + a22_22 * X2_22
            k2_23 = a23_4 * X2_4 + a23_7 * X2_7 + a23_8 * X2_8 + a23_19 * X2_19 + a23_23 * X2_23 + b23_0 * uh_0
            k2_24 = a24_3 * X2_3 + a24_4 * X2_4 + a24_9 * X2_9 + a24_10 * X2_10 + a24_18 * X2_18 + a24_19 * X2_19 + a24_24 * X2_24
            k2_25 = a25_4 * X2_4 + a25_9 * X2_9 + a25_10 * X2_10 + a25_19 * X2_19 + a25_25 * X2_25 + b25_1 * uh_1
            k2_26 = a26_5 * X2_5 + a26_6 * X2_6 + a26_11 * X2_11 + a26_12 * X2_12 + a26_20 * X2_20 + a26_21 * X2_21 + a26_26 * X2_26
            k2_27 = a27_6 * X2_6 + a27_11 * X2_11 + a27_12 * X2_12 + a27_21 * X2_21 + a27_27 * X2_27 + b27_2 * uh_2
            k2_28 = a28_5 * X2_5 + a28_6 * X2_6 + a28_13 * X2_13 + a28_14 * X2_14 + a28_20 * X2_20 + a28_21 * X2_21 + a28_28 * X2_28
            k2_29 = a29_6 * X2_6 + a29_13 * X2_13 + a29_14 * X2_14 + a29_21 * X2_21 + a29_29 * X2_29 + b29_3 * uh_3
            k2_30 = a30_1 * X2_1 + a30_4 * X2_4 + a30_30 * X2_30
            k2_31 = a31_1 * X2_1 + a31_4 * X2_4 + a31_31 * X2_31
            k2_32 = a32_1 * X2_1 + a32_6 * X2_6 + a32_32 * X2_32
            k2_33 = a33_1 * X2_1 + a33_6 * X2_6 + a33_33 * X2_33
            X3_0 = x0 + h2 * k2_0
            X3_1 = x1 + h2 * k2_1
            X3_2 = x2 + h2 * k2_2
            X3_3 = x3 + h2 * k2_3
            X3_4 = x4 + h2 * k2_4
            X3_5 = x5 + h2 * k2_5
            X3_6 = x6 + h2 * k2_6
            X3_7 = x7 + h2 * k2_7
            X3_8 = x8 + h2 * k2_8
            X3_9 = x9 + h2 * k2_9
            X3_10 = x10 + h2 * k2_10
            X3_11 = x11 + h2 * k2_11
            X3_12 = x12 + h2 * k2_12
            X3_13 = x13 + h2 * k2_13
            X3_14 = x14 + h2 * k2_14
            X3_15 = x15 + h2 * k2_15
            X3_16 = x16 + h2 * k2_16
            X3_17 = x17 + h2 * k2_17
            X3_18 = x18 + h2 * k2_18
            X3_19 = x19 + h2 * k2_19
            X3_20 = x20 + h2 * k2_20
            X3_21 = x21 + h2 * k2_21
            X3_22 = x22 + h2 * k2_22
            X3_23 = x23 + h2 * k2_23
            X3_24 = x24 + h2 * k2_24
            X3_25 = x25 + h2 * k2_25
            X3_26 = x26 + h2 * k2_26
            X3_27 = x27 + h2 * k2_27
            X3_28 = x28 + h2 * k2_28
            X3_29 = x29 + h2 * k2_29
            X3_30 = x30 + h2 * k2_30
            X3_31 = x31 + h2 * k2_31
            X3_32 = x32 + h2 * k2_32
            X3_33 = x33 + h2 * k2_33
            k3_0 = a0_15 * X3_15
            k3_1 = a1_16 * X3_16
            k3_2 = a2_17 * X3_17
            k3_3 = a3_18 * X3_18
            k3_4 = a4_19 * X3_19
            k3_5 = a5_20 * X3_20
            k3_6 = a6_21 * X3_21
            k3_7 = a7_22 * X3_22
            k3_8 = a8_23 * X3_23
            k3_9 = a9_24 * X3_24
            k3_10 = a10_25 * X3_25
            k3_11 = a11_26 * X3_26
            k3_12 = a12_27 * X3_27
            k3_13 = a13_28 * X3_28
            k3_14 = a14_29 * X3_29
            k3_15 = a15_0 * X3_0 + a15_2 * X3_2 + a15_3 * X3_3 + a15_5 * X3_5 + a15_15 * X3_15 + a15_17 * X3_17 + a15_18 * X3_18 + a15_20 * X3_20
            k3_16 = a16_1 * X3_1 + a16_3 * X3_3 + a16_4 * X3_4 + a16_5 * X3_5 + a16_6 * X3_6 + a16_16 * X3_16 + a16_18 * X3_18 + a16_20 * X3_20 + a16_30 * X3_30 + a16_31 * X3_31 + a16_32 * X3_32 + a16_33 * X3_33
            k3_17 = a17_0 * X3_0 + a17_2 * X3_2 + a17_3 * X3_3 + a17_5 * X3_5 + a17_15 * X3_15 + a17_17 * X3_17 + a17_18 * X3_18 + a17_20 * X3_20
            k3_18 = a18_0 * X3_0 + a18_1 * X3_1 + a18_2 * X3_2 + a18_3 * X3_3 + a18_7 * X3_7 + a18_9 * X3_9 + a18_15 * X3_15 + a18_16 * X3_16 + a18_17 * X3_17 + a18_18 * X3_18 + a18_22 * X3_22 + a18_24 * X3_24
            k3_19 = a19_1 * X3_1 + a19_4 * X3_4 + a19_7 * X3_7 + a19_8 * X3_8 + a19_9 * X3_9 + a19_10 * X3_10 + a19_19 * X3_19 + a19_22 * X3_22 + a19_23 * X3_23 + a19_24 * X3_24 + a19_25 * X3_25 + a19_30 * X3_30 + a19_31 * X3_31
            k3_20 = a20_0 * X3_0 + a20_1 * X3_1 + a20_2 * X3_2 + a20_5 * X3_5 + a20_11 * X3_11 + a20_13 * X3_13 + a20_15 * X3_15 + a20_16 * X3_16 + a20_17 * X3_17 + a20_20 * X3_20 + a20_26 * X3_26 + a20_28 * X3_28
            k3_21 = a21_1 * X3_1 + a21_6 * X3_6 + a21_11 * X3_11 + a21_12 * X3_12 + a21_13 * X3_13 + a21_14 * X3_14 + a21_21 * X3_21 + a21_26 * X3_26 + a21_27 * X3_27 + a21_28 * X3_28 + a21_29 * X3_29 + a21_32 * X3_32 + a21_33 * X3_33
            k3_22 = a22_3 * X3_3 + a22_4 * X3_4 + a22_7 * X3_7 + a22_8 * X3_8 + a22_18 * X3_18 + a22_19 * X3_19 + a22_22 * X3_22
            k3_23 = a23_4 * X3_4 + a23_7 * X3_7 + a23_8 * X3_8 + a23_19 * X3_19 + a23_23 * X3_23 + b23_0 * uh_0
            k3_24 = a24_3 * X3_3 + a24_4 * X3_4 + a24_9 * X3_9 + a24_10 * X3_10 + a24_18 * X3_18 + a24_19 * X3_19 + a24_24 * X3_24
            k3_25 = a25_4 * X3_4 + a25_9 * X3_9 + a25_10 * X3_10 + a25_19 * X3_19 + a25_25 * X3_25 + b25_1 * uh_1
            k3_26 = a26_5 * X3_5 + a26_6 * X3_6 + a26_11 * X3_11 + a26_12 * X3_12 + a26_20 * X3_20 + a26_21 * X3_21 + a26_26 * X3_26
            k3_27 = a27_6 * X3_6 + a27_11 * X3_11 + a27_12 * X3_12 + a27_21 * X3_21 + a27_27 * X3_27 + b27_2 * uh_2
            k3_28 = a28_5 * X3_5 + a28_6 * X3_6 + a28_13 * X3_13 + a28_14 * X3_14 + a28_20 * X3_20 + a28_21 * X3_21 + a28_28 * X3_28
            k3_29 = a29_6 * X3_6 + a29_13 * X3_13 + a29_14 * X3_14 + a29_21 * X3_21 + a29_29 * X3_29 + b29_3 * uh_3
            k3_30 = a30_1 * X3_1 + a30_4 * X3_4 + a30_30 * X3_30
            k3_31 = a31_1 * X3_1 + a31_4 * X3_4 + a31_31 * X3_31
            k3_32 = a32_1 * X3_1 + a32_6 * X3_6 + a32_32 * X3_32
            k3_33 = a33_1 * X3_1 + a33_6 * X3_6 + a33_33 * X3_33
            X4_0 = x0 + h * k3_0
            X4_1 = x1 + h * k3_1
            X4_2 = x2 + h * k3_2
            X4_3 = x3 + h * k3_3
            X4_4 = x4 + h * k3_4
            X4_5 = x5 + h * k3_5
            X4_6 = x6 + h * k3_6
            X4_7 = x7 + h * k3_7
            X4_8 = x8 + h * k3_8
            X4_9 = x9 + h * k3_9
            X4_10 = x10 + h * k3_10
            X4_11 = x11 + h * k3_11
            X4_12 = x12 + h * k3_12
            X4_13 = x13 + h * k3_13
            X4_14 = x14 + h * k3_14
            X4_15 = x15 + h * k3_15
            X4_16 = x16 + h * k3_16
            X4_17 = x17 + h * k3_17
            X4_18 = x18 + h * k3_18
            X4_19 = x19 + h * k3_19
            X4_20 = x20 + h * k3_20
            X4_21 = x21 + h * k3_21
            X4_22 = x22 + h * k3_22
            X4_23 = x23 + h * k3_23
            X4_24 = x24 + h * k3_24
            X4_25 = x25 + h * k3_25
            X4_26 = x26 + h * k3_26
            X4_27 = x27 + h * k3_27
            X4_28 = x28 + h * k3_28
            X4_29 = x29 + h * k3_29
            X4_30 = x30 + h * k3_30
            X4_31 = x31 + h * k3_31
            X4_32 = x32 + h * k3_32
            X4_33 = x33 + h * k3_33
            k4_0 = a0_15 * X4_15
            k4_1 = a1_16 * X4_16
            k4_2 = a2_17 * X4_17
            k4_3 = a3_18 * X4_18
            k4_4 = a4_19 * X4_19
            k4_5 = a5_20 * X4_20
            k4_6 = a6_21 * X4_21
            k4_7 = a7_22 * X4_22
            k4_8 = a8_23 * X4_23
            k4_9 = a9_24 * X4_24
            k4_10 = a10_25 * X4_25
            k4_11 = a11_26 * X4_26
            k4_12 = a12_27 * X4_27
            k4_13 = a13_28 * X4_28
            k4_14 = a14_29 * X4_29
            k4_15 = a15_0 * X4_0 + a15_2 * X4_2 + a15_3 * X4_3 + a15_5 * X4_5 + a15_15 * X4_15 + a15_17 * X4_17 + a15_18 * X4_18 + a15_20 * X4_20
            k4_16 = a16_1 * X4_1 + a16_3 * X4_3 + a16_4 * X4_4 + a16_5 * X4_5 + a16_6 * X4_6 + a16_16 * X4_16 + a16_18 * X4_18 + a16_20 * X4_20 + a16_30 * X4_30 + a16_31 * X4_31 + a16_32 * X4_32 + a16_33 * X4_33
            k4_17 = a17_0 * X4_0 + a17_2 * X4_2 + a17_3 * X4_3 + a17_5 * X4_5 + a17_15 * X4_15 + a17_17 * X4_17 + a17_18 * X4_18 + a17_20 * X4_20
            k4_18 = a18_0 * X4_0 + a18_1 * X4_1 + a18_2 * X4_2 + a18_3 * X4_3 + a18_7 * X4_7 + a18_9 * X4_9 + a18_15 * X4_15 + a18_16 * X4_16 + a18_17 * X4_17 + a18_18 * X4_18 + a18_22 * X4_22 + a18_24 * X4_24
            k4_19 = a19_1 * X4_1 + a19_4 * X4_4 + a19_7 * X4_7 + a19_8 * X4_8 + a19_9 * X4_9 + a19_10 * X4_10 + a19_19 * X4_19 + a19_22 * X4_22 + a19_23 * X4_23 + a19_24 * X4_24 + a19_25 * X4_25 + a19_30 * X4_30 + a19_31 * X4_31
            k4_20 = a20_0 * X4_0 + a20_1 * X4_1 + a20_2 * X4_2 + a20_5 * X4_5 + a20_11 * X4_11 + a20_13 * X4_13 + a20_15 * X4_15 + a20_16 * X4_16 + a20_17 * X4_17 + a20_20 * X4_20 + a20_26 * X4_26 + a20_28 * X4_28
            k4_21 = a21_1 * X4_1 + a21_6 * X4_6 + a21_11 * X4_11 + a21_12 * X4_12 + a21_13 * X4_13 + a21_14 * X4_14 + a21_21 * X4_21 + a21_26 * X4_26 + a21_27 * X4_27 + a21_28 * X4_28 + a21_29 * X4_29 + a21_32 * X4_32 + a21_33 * X4_33
            k4_22 = a22_3 * X4_3 + a22_4 * X4_4 + a22_7 * X4_7 + a22_8 * X4_8 + a22_18 * X4_18 + a22_19 * X4_19 + a22_22 * X4_22
            k4_23 = a23_4 * X4_4 + a23_7 * X4_7 + a23_8 * X4_8 + a23_19 * X4_19 + a23_23 * X4_23 + b23_0 * u1_0
            k4_24 = a24_3 * X4_3 + a24_4 * X4_4 + a24_9 * X4_9 + a24_10 * X4_10 + a24_18 * X4_18 + a24_19 * X4_19 + a24_24 * X4_24
            k4_25 = a25_4 * X4_4 + a25_9 * X4_9 + a25_10 * X4_10 + a25_19 * X4_19 + a25_25 * X4_25 + b25_1 * u1_1
            k4_26 = a26_5 * X4_5 + a26_6 * X4_6 + a26_11 * X4_11 + a26_12 * X4_12 + a26_20 * X4_20 + a26_21 * X4_21 + a26_26 * X4_26
            k4_27 = a27_6 * X4_6 + a27_11 * X4_11 + a27_12 * X4_12 + a27_21 * X4_21 + a27_27 * X4_27 + b27_2 * u1_2
            k4_28 = a28_5 * X4_5 + a28_6 * X4_6 + a28_13 * X4_13 + a28_14 * X4_14 + a28_20 * X4_20 + a28_21 * X4_21 + a28_28 * X4_28
            k4_29 = a29_6 * X4_6 + a29_13 * X4_13 + a29_14 * X4_14 + a29_21 * X4_21 + a29_29 * X4_29 + b29_3 * u1_3
            k4_30 = a30_1 * X4_1 + a30_4 * X4_4 + a30_30 * X4_30
            k4_31 = a31_1 * X4_1 + a31_4 * X4_4 + a31_31 * X4_31
            k4_32 = a32_1 * X4_1 + a32_6 * X4_6 + a32_32 * X4_32
            k4_33 = a33_1 * X4_1 + a33_6 * X4_6 + a33_33 * X4_33
            xs[0, l] = x0 + h6 * (k1_0 + 2.0 * k2_0 + 2.0 * k3_0 + k4_0)
            xs[1, l] = x1 + h6 * (k1_1 + 2.0 * k2_1 + 2.0 * k3_1 + k4_1)
            xs[2, l] = x2 + h6 * (k1_2 + 2.0 * k2_2 + 2.0 * k3_2 + k4_2)
            xs[3, l] = x3 + h6 * (k1_3 + 2.0 * k2_3 + 2.0 * k3_3 + k4_3)
            xs[4, l] = x4 + h6 * (k1_4 + 2.0 * k2_4 + 2.0 * k3_4 + k4_4)
            xs[5, l] = x5 + h6 * (k1_5 + 2.0 * k2_5 + 2.0 * k3_5 + k4_5)
            xs[6, l] = x6 + h6 * (k1_6 + 2.0 * k2_6 + 2.0 * k3_6 + k4_6)
            xs[7, l] = x7 + h6 * (k1_7 + 2.0 * k2_7 + 2.0 * k3_7 + k4_7)
            xs[8, l] = x8 + h6 * (k1_8 + 2.0 * k2_8 + 2.0 * k3_8 + k4_8)
            xs[9, l] = x9 + h6 * (k1_9 + 2.0 * k2_9 + 2.0 * k3_9 + k4_9)
            xs[10, l] = x10 + h6 * (k1_10 + 2.0 * k2_10 + 2.0 * k3_10 + k4_10)
            xs[11, l] = x11 + h6 * (k1_11 + 2.0 * k2_11 + 2.0 * k3_11 + k4_11)
            xs[12, l] = x12 + h6 * (k1_12 + 2.0 * k2_12 + 2.0 * k3_12 + k4_12)
            xs[13, l] = x13 + h6 * (k1_13 + 2.0 * k2_13 + 2.0 * k3_13 + k4_13)
            xs[14, l] = x14 + h6 * (k1_14 + 2.0 * k2_14 + 2.0 * k3_14 + k4_14)
            xs[15, l] = x15 + h6 * (k1_15 + 2.0 * k2_15 + 2.0 * k3_15 + k4_15)
            xs[16, l] = x16 + h6 * (k1_16 + 2.0 * k2_16 + 2.0 * k3_16 + k4_16)
            xs[17, l] = x17 + h6 * (k1_17 + 2.0 * k2_17 + 2.0 * k3_17 + k4_17)
            xs[18, l] = x18 + h6 * (k1_18 + 2.0 * k2_18 + 2.0 * k3_18 + k4_18)
            xs[19, l] = x19 + h6 * (k1_19 + 2.0 * k2_19 + 2.0 * k3_19 + k4_19)
            xs[20, l] = x20 + h6 * (k1_20 + 2.0 * k2_20 + 2.0 * k3_20 + k4_20)
            xs[21, l] = x21 + h6 * (k1_21 + 2.0 * k2_21 + 2.0 * k3_21 + k4_21)
            xs[22, l] = x22 + h6 * (k1_22 + 2.0 * k2_22 + 2.0 * k3_22 + k4_22)
            xs[23, l] = x23 + h6 * (k1_23 + 2.0 * k2_23 + 2.0 * k3_23 + k4_23)
            xs[24, l] = x24 + h6 * (k1_24 + 2.0 * k2_24 + 2.0 * k3_24 + k4_24)
            xs[25, l] = x25 + h6 * (k1_25 + 2.0 * k2_25 + 2.0 * k3_25 + k4_25)
            xs[26, l] = x26 + h6 * (k1_26 + 2.0 * k2_26 + 2.0 * k3_26 + k4_26)
            xs[27, l] = x27 + h6 * (k1_27 + 2.0 * k2_27 + 2.0 * k3_27 + k4_27)
            xs[28, l] = x28 + h6 * (k1_28 + 2.0 * k2_28 + 2.0 * k3_28 + k4_28)
            xs[29, l] = x29 + h6 * (k1_29 + 2.0 * k2_29 + 2.0 * k3_29 + k4_29)
            xs[30, l] = x30 + h6 * (k1_30 + 2.0 * k2_30 + 2.0 * k3_30 + k4_30)
            xs[31, l] = x31 + h6 * (k1_31 + 2.0 * k2_31 + 2.0 * k3_31 + k4_31)
            xs[32, l] = x32 + h6 * (k1_32 + 2.0 * k2_32 + 2.0 * k3_32 + k4_32)
            xs[33, l] = x33 + h6 * (k1_33 + 2.0 * k2_33 + 2.0 * k3_33 + k4_33)
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(34):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def vx_rk4_coach_y32(x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """Classical RK4 steps of x' = a x + b u for a vehicle of 34 states and 4 inputs, on the structural
    non-zeros of a and b (PATTERNS['coach_y32']); u[j] read at rows 2k, 2k + 1, 2k + 2 plus offs[j];
    y = c x + d u(t_k) (c, d padded to a multiple of 3 rows)."""
    for blk in prange(x.shape[1] // LANES):
        _vx_rk4_coach_y32_block(np.int64(blk), x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v)


@njit(**_JIT)
def _vx_exact_modal_coach_y32_no_yaw_dampers_block(blk, x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """One block of LANES lanes of :func:`vx_exact_modal_coach_y32_no_yaw_dampers`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = -(-ny // 3)
    xs = np.empty((30, LANES))
    ws = np.empty((30, LANES))
    u = np.empty((4, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(30):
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
    if want_states and n_steps > 0:
        for i in range(30):
            for l in range(LANES):
                states[0, i, l0 + l] = xs[i, l]
    _read_inputs(u, eta, offs, 0, l0)
    _to_modal(xs, ws, tinv, g1, u)
    ry0 = wy[0]; rv0 = wyd[0]; rp0 = wpsi[0]; ry1 = wy[1]; rv1 = wyd[1]; rp1 = wpsi[1]; ry2 = wy[2]; rv2 = wyd[2]; rp2 = wpsi[2]; ry3 = wy[3]; rv3 = wyd[3]; rp3 = wpsi[3]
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
    p12_0 = lam[12, 0]; p12_1 = lam[12, 1]
    p13_0 = lam[13, 0]; p13_1 = lam[13, 1]
    p14_0 = lam[14, 0]; p14_1 = lam[14, 1]
    p15_0 = lam[15, 0]; p15_1 = lam[15, 1]
    p16_0 = lam[16, 0]; p16_1 = lam[16, 1]
    p17_0 = lam[17, 0]; p17_1 = lam[17, 1]
    p18_0 = lam[18, 0]; p18_1 = lam[18, 1]
    p19_0 = lam[19, 0]; p19_1 = lam[19, 1]
    p20_0 = lam[20, 0]; p20_1 = lam[20, 1]
    p21_0 = lam[21, 0]; p21_1 = lam[21, 1]
    p22_0 = lam[22, 0]; p22_1 = lam[22, 1]
    p23_0 = lam[23, 0]; p23_1 = lam[23, 1]
    p24_0 = lam[24, 0]; p24_1 = lam[24, 1]
    p25_0 = lam[25, 0]; p25_1 = lam[25, 1]
    p26_0 = lam[26, 0]; p26_1 = lam[26, 1]
    p27_0 = lam[27, 0]; p27_1 = lam[27, 1]
    p28_0 = lam[28, 0]; p28_1 = lam[28, 1]
    p29_0 = lam[29, 0]; p29_1 = lam[29, 1]
    a0_0 = gz[0, 0]; a0_1 = gz[0, 1]; a0_2 = gz[0, 2]; a0_3 = gz[0, 3]
    a1_0 = gz[1, 0]; a1_1 = gz[1, 1]; a1_2 = gz[1, 2]; a1_3 = gz[1, 3]
    a2_0 = gz[2, 0]; a2_1 = gz[2, 1]; a2_2 = gz[2, 2]; a2_3 = gz[2, 3]
    a3_0 = gz[3, 0]; a3_1 = gz[3, 1]; a3_2 = gz[3, 2]; a3_3 = gz[3, 3]
    a4_0 = gz[4, 0]; a4_1 = gz[4, 1]; a4_2 = gz[4, 2]; a4_3 = gz[4, 3]
    a5_0 = gz[5, 0]; a5_1 = gz[5, 1]; a5_2 = gz[5, 2]; a5_3 = gz[5, 3]
    a6_0 = gz[6, 0]; a6_1 = gz[6, 1]; a6_2 = gz[6, 2]; a6_3 = gz[6, 3]
    a7_0 = gz[7, 0]; a7_1 = gz[7, 1]; a7_2 = gz[7, 2]; a7_3 = gz[7, 3]
    a8_0 = gz[8, 0]; a8_1 = gz[8, 1]; a8_2 = gz[8, 2]; a8_3 = gz[8, 3]
    a9_0 = gz[9, 0]; a9_1 = gz[9, 1]; a9_2 = gz[9, 2]; a9_3 = gz[9, 3]
    a10_0 = gz[10, 0]; a10_1 = gz[10, 1]; a10_2 = gz[10, 2]; a10_3 = gz[10, 3]
    a11_0 = gz[11, 0]; a11_1 = gz[11, 1]; a11_2 = gz[11, 2]; a11_3 = gz[11, 3]
    a12_0 = gz[12, 0]; a12_1 = gz[12, 1]; a12_2 = gz[12, 2]; a12_3 = gz[12, 3]
    a13_0 = gz[13, 0]; a13_1 = gz[13, 1]; a13_2 = gz[13, 2]; a13_3 = gz[13, 3]
    a14_0 = gz[14, 0]; a14_1 = gz[14, 1]; a14_2 = gz[14, 2]; a14_3 = gz[14, 3]
    a15_0 = gz[15, 0]; a15_1 = gz[15, 1]; a15_2 = gz[15, 2]; a15_3 = gz[15, 3]
    a16_0 = gz[16, 0]; a16_1 = gz[16, 1]; a16_2 = gz[16, 2]; a16_3 = gz[16, 3]
    a17_0 = gz[17, 0]; a17_1 = gz[17, 1]; a17_2 = gz[17, 2]; a17_3 = gz[17, 3]
    a18_0 = gz[18, 0]; a18_1 = gz[18, 1]; a18_2 = gz[18, 2]; a18_3 = gz[18, 3]
    a19_0 = gz[19, 0]; a19_1 = gz[19, 1]; a19_2 = gz[19, 2]; a19_3 = gz[19, 3]
    a20_0 = gz[20, 0]; a20_1 = gz[20, 1]; a20_2 = gz[20, 2]; a20_3 = gz[20, 3]
    a21_0 = gz[21, 0]; a21_1 = gz[21, 1]; a21_2 = gz[21, 2]; a21_3 = gz[21, 3]
    a22_0 = gz[22, 0]; a22_1 = gz[22, 1]; a22_2 = gz[22, 2]; a22_3 = gz[22, 3]
    a23_0 = gz[23, 0]; a23_1 = gz[23, 1]; a23_2 = gz[23, 2]; a23_3 = gz[23, 3]
    a24_0 = gz[24, 0]; a24_1 = gz[24, 1]; a24_2 = gz[24, 2]; a24_3 = gz[24, 3]
    a25_0 = gz[25, 0]; a25_1 = gz[25, 1]; a25_2 = gz[25, 2]; a25_3 = gz[25, 3]
    a26_0 = gz[26, 0]; a26_1 = gz[26, 1]; a26_2 = gz[26, 2]; a26_3 = gz[26, 3]
    a27_0 = gz[27, 0]; a27_1 = gz[27, 1]; a27_2 = gz[27, 2]; a27_3 = gz[27, 3]
    a28_0 = gz[28, 0]; a28_1 = gz[28, 1]; a28_2 = gz[28, 2]; a28_3 = gz[28, 3]
    a29_0 = gz[29, 0]; a29_1 = gz[29, 1]; a29_2 = gz[29, 2]; a29_3 = gz[29, 3]
    c0_0 = ct[0, 0]; c0_1 = ct[0, 1]; c0_2 = ct[0, 2]; c0_3 = ct[0, 3]; c0_4 = ct[0, 4]; c0_5 = ct[0, 5]; c0_6 = ct[0, 6]; c0_7 = ct[0, 7]; c0_8 = ct[0, 8]; c0_9 = ct[0, 9]; c0_10 = ct[0, 10]; c0_11 = ct[0, 11]; c0_12 = ct[0, 12]; c0_13 = ct[0, 13]; c0_14 = ct[0, 14]; c0_15 = ct[0, 15]; c0_16 = ct[0, 16]; c0_17 = ct[0, 17]; c0_18 = ct[0, 18]; c0_19 = ct[0, 19]; c0_20 = ct[0, 20]; c0_21 = ct[0, 21]; c0_22 = ct[0, 22]; c0_23 = ct[0, 23]; c0_24 = ct[0, 24]; c0_25 = ct[0, 25]; c0_26 = ct[0, 26]; c0_27 = ct[0, 27]; c0_28 = ct[0, 28]; c0_29 = ct[0, 29]
    c1_0 = ct[1, 0]; c1_1 = ct[1, 1]; c1_2 = ct[1, 2]; c1_3 = ct[1, 3]; c1_4 = ct[1, 4]; c1_5 = ct[1, 5]; c1_6 = ct[1, 6]; c1_7 = ct[1, 7]; c1_8 = ct[1, 8]; c1_9 = ct[1, 9]; c1_10 = ct[1, 10]; c1_11 = ct[1, 11]; c1_12 = ct[1, 12]; c1_13 = ct[1, 13]; c1_14 = ct[1, 14]; c1_15 = ct[1, 15]; c1_16 = ct[1, 16]; c1_17 = ct[1, 17]; c1_18 = ct[1, 18]; c1_19 = ct[1, 19]; c1_20 = ct[1, 20]; c1_21 = ct[1, 21]; c1_22 = ct[1, 22]; c1_23 = ct[1, 23]; c1_24 = ct[1, 24]; c1_25 = ct[1, 25]; c1_26 = ct[1, 26]; c1_27 = ct[1, 27]; c1_28 = ct[1, 28]; c1_29 = ct[1, 29]
    c2_0 = ct[2, 0]; c2_1 = ct[2, 1]; c2_2 = ct[2, 2]; c2_3 = ct[2, 3]; c2_4 = ct[2, 4]; c2_5 = ct[2, 5]; c2_6 = ct[2, 6]; c2_7 = ct[2, 7]; c2_8 = ct[2, 8]; c2_9 = ct[2, 9]; c2_10 = ct[2, 10]; c2_11 = ct[2, 11]; c2_12 = ct[2, 12]; c2_13 = ct[2, 13]; c2_14 = ct[2, 14]; c2_15 = ct[2, 15]; c2_16 = ct[2, 16]; c2_17 = ct[2, 17]; c2_18 = ct[2, 18]; c2_19 = ct[2, 19]; c2_20 = ct[2, 20]; c2_21 = ct[2, 21]; c2_22 = ct[2, 22]; c2_23 = ct[2, 23]; c2_24 = ct[2, 24]; c2_25 = ct[2, 25]; c2_26 = ct[2, 26]; c2_27 = ct[2, 27]; c2_28 = ct[2, 28]; c2_29 = ct[2, 29]
    d0_0 = dw[0, 0]; d0_1 = dw[0, 1]; d0_2 = dw[0, 2]; d0_3 = dw[0, 3]
    d1_0 = dw[1, 0]; d1_1 = dw[1, 1]; d1_2 = dw[1, 2]; d1_3 = dw[1, 3]
    d2_0 = dw[2, 0]; d2_1 = dw[2, 1]; d2_2 = dw[2, 2]; d2_3 = dw[2, 3]
    for k in range(n_steps):
        _read_inputs(u, eta, offs, k, l0)
        if want_states and k > 0:
            _from_modal(ws, xs, t, g1, u)
            for i in range(30):
                for l in range(LANES):
                    states[k, i, l0 + l] = ws[i, l]
        if want_vmax:
            for l in range(LANES):
                z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]; z12 = xs[12, l]; z13 = xs[13, l]; z14 = xs[14, l]; z15 = xs[15, l]; z16 = xs[16, l]; z17 = xs[17, l]; z18 = xs[18, l]; z19 = xs[19, l]; z20 = xs[20, l]; z21 = xs[21, l]; z22 = xs[22, l]; z23 = xs[23, l]; z24 = xs[24, l]; z25 = xs[25, l]; z26 = xs[26, l]; z27 = xs[27, l]; z28 = xs[28, l]; z29 = xs[29, l]
                dv = abs(t[ry0, 0] * z0 + t[ry0, 1] * z1 + t[ry0, 2] * z2 + t[ry0, 3] * z3 + t[ry0, 4] * z4 + t[ry0, 5] * z5 + t[ry0, 6] * z6 + t[ry0, 7] * z7 + t[ry0, 8] * z8 + t[ry0, 9] * z9 + t[ry0, 10] * z10 + t[ry0, 11] * z11 + t[ry0, 12] * z12 + t[ry0, 13] * z13 + t[ry0, 14] * z14 + t[ry0, 15] * z15 + t[ry0, 16] * z16 + t[ry0, 17] * z17 + t[ry0, 18] * z18 + t[ry0, 19] * z19 + t[ry0, 20] * z20 + t[ry0, 21] * z21 + t[ry0, 22] * z22 + t[ry0, 23] * z23 + t[ry0, 24] * z24 + t[ry0, 25] * z25 + t[ry0, 26] * z26 + t[ry0, 27] * z27 + t[ry0, 28] * z28 + t[ry0, 29] * z29 + g1[ry0, 0] * u[0, l] + g1[ry0, 1] * u[1, l] + g1[ry0, 2] * u[2, l] + g1[ry0, 3] * u[3, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv0, 0] * z0 + t[rv0, 1] * z1 + t[rv0, 2] * z2 + t[rv0, 3] * z3 + t[rv0, 4] * z4 + t[rv0, 5] * z5 + t[rv0, 6] * z6 + t[rv0, 7] * z7 + t[rv0, 8] * z8 + t[rv0, 9] * z9 + t[rv0, 10] * z10 + t[rv0, 11] * z11 + t[rv0, 12] * z12 + t[rv0, 13] * z13 + t[rv0, 14] * z14 + t[rv0, 15] * z15 + t[rv0, 16] * z16 + t[rv0, 17] * z17 + t[rv0, 18] * z18 + t[rv0, 19] * z19 + t[rv0, 20] * z20 + t[rv0, 21] * z21 + t[rv0, 22] * z22 + t[rv0, 23] * z23 + t[rv0, 24] * z24 + t[rv0, 25] * z25 + t[rv0, 26] * z26 + t[rv0, 27] * z27 + t[rv0, 28] * z28 + t[rv0, 29] * z29 + g1[rv0, 0] * u[0, l] + g1[rv0, 1] * u[1, l] + g1[rv0, 2] * u[2, l] + g1[rv0, 3] * u[3, l]) * inv_v - (t[rp0, 0] * z0 + t[rp0, 1] * z1 + t[rp0, 2] * z2 + t[rp0, 3] * z3 + t[rp0, 4] * z4 + t[rp0, 5] * z5 + t[rp0, 6] * z6 + t[rp0, 7] * z7 + t[rp0, 8] * z8 + t[rp0, 9] * z9 + t[rp0, 10] * z10 + t[rp0, 11] * z11 + t[rp0, 12] * z12 + t[rp0, 13] * z13 + t[rp0, 14] * z14 + t[rp0, 15] * z15 + t[rp0, 16] * z16 + t[rp0, 17] * z17 + t[rp0, 18] * z18 + t[rp0, 19] * z19 + t[rp0, 20] * z20 + t[rp0, 21] * z21 + t[rp0, 22] * z22 + t[rp0, 23] * z23 + t[rp0, 24] * z24 + t[rp0, 25] * z25 + t[rp0, 26] * z26 + t[rp0, 27] * z27 + t[rp0, 28] * z28 + t[rp0, 29] * z29 + g1[rp0, 0] * u[0, l] + g1[rp0, 1] * u[1, l] + g1[rp0, 2] * u[2, l] + g1[rp0, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry1, 0] * z0 + t[ry1, 1] * z1 + t[ry1, 2] * z2 + t[ry1, 3] * z3 + t[ry1, 4] * z4 + t[ry1, 5] * z5 + t[ry1, 6] * z6 + t[ry1, 7] * z7 + t[ry1, 8] * z8 + t[ry1, 9] * z9 + t[ry1, 10] * z10 + t[ry1, 11] * z11 + t[ry1, 12] * z12 + t[ry1, 13] * z13 + t[ry1, 14] * z14 + t[ry1, 15] * z15 + t[ry1, 16] * z16 + t[ry1, 17] * z17 + t[ry1, 18] * z18 + t[ry1, 19] * z19 + t[ry1, 20] * z20 + t[ry1, 21] * z21 + t[ry1, 22] * z22 + t[ry1, 23] * z23 + t[ry1, 24] * z24 + t[ry1, 25] * z25 + t[ry1, 26] * z26 + t[ry1, 27] * z27 + t[ry1, 28] * z28 + t[ry1, 29] * z29 + g1[ry1, 0] * u[0, l] + g1[ry1, 1] * u[1, l] + g1[ry1, 2] * u[2, l] + g1[ry1, 3] * u[3, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv1, 0] * z0 + t[rv1, 1] * z1 + t[rv1, 2] * z2 + t[rv1, 3] * z3 + t[rv1, 4] * z4 + t[rv1, 5] * z5 + t[rv1, 6] * z6 + t[rv1, 7] * z7 + t[rv1, 8] * z8 + t[rv1, 9] * z9 + t[rv1, 10] * z10 + t[rv1, 11] * z11 + t[rv1, 12] * z12 + t[rv1, 13] * z13 + t[rv1, 14] * z14 + t[rv1, 15] * z15 + t[rv1, 16] * z16 + t[rv1, 17] * z17 + t[rv1, 18] * z18 + t[rv1, 19] * z19 + t[rv1, 20] * z20 + t[rv1, 21] * z21 + t[rv1, 22] * z22 + t[rv1, 23] * z23 + t[rv1, 24] * z24 + t[rv1, 25] * z25 + t[rv1, 26] * z26 + t[rv1, 27] * z27 + t[rv1, 28] * z28 + t[rv1, 29] * z29 + g1[rv1, 0] * u[0, l] + g1[rv1, 1] * u[1, l] + g1[rv1, 2] * u[2, l] + g1[rv1, 3] * u[3, l]) * inv_v - (t[rp1, 0] * z0 + t[rp1, 1] * z1 + t[rp1, 2] * z2 + t[rp1, 3] * z3 + t[rp1, 4] * z4 + t[rp1, 5] * z5 + t[rp1, 6] * z6 + t[rp1, 7] * z7 + t[rp1, 8] * z8 + t[rp1, 9] * z9 + t[rp1, 10] * z10 + t[rp1, 11] * z11 + t[rp1, 12] * z12 + t[rp1, 13] * z13 + t[rp1, 14] * z14 + t[rp1, 15] * z15 + t[rp1, 16] * z16 + t[rp1, 17] * z17 + t[rp1, 18] * z18 + t[rp1, 19] * z19 + t[rp1, 20] * z20 + t[rp1, 21] * z21 + t[rp1, 22] * z22 + t[rp1, 23] * z23 + t[rp1, 24] * z24 + t[rp1, 25] * z25 + t[rp1, 26] * z26 + t[rp1, 27] * z27 + t[rp1, 28] * z28 + t[rp1, 29] * z29 + g1[rp1, 0] * u[0, l] + g1[rp1, 1] * u[1, l] + g1[rp1, 2] * u[2, l] + g1[rp1, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry2, 0] * z0 + t[ry2, 1] * z1 + t[ry2, 2] * z2 + t[ry2, 3] * z3 + t[ry2, 4] * z4 + t[ry2, 5] * z5 + t[ry2, 6] * z6 + t[ry2, 7] * z7 + t[ry2, 8] * z8 + t[ry2, 9] * z9 + t[ry2, 10] * z10 + t[ry2, 11] * z11 + t[ry2, 12] * z12 + t[ry2, 13] * z13 + t[ry2, 14] * z14 + t[ry2, 15] * z15 + t[ry2, 16] * z16 + t[ry2, 17] * z17 + t[ry2, 18] * z18 + t[ry2, 19] * z19 + t[ry2, 20] * z20 + t[ry2, 21] * z21 + t[ry2, 22] * z22 + t[ry2, 23] * z23 + t[ry2, 24] * z24 + t[ry2, 25] * z25 + t[ry2, 26] * z26 + t[ry2, 27] * z27 + t[ry2, 28] * z28 + t[ry2, 29] * z29 + g1[ry2, 0] * u[0, l] + g1[ry2, 1] * u[1, l] + g1[ry2, 2] * u[2, l] + g1[ry2, 3] * u[3, l] - u[2, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv2, 0] * z0 + t[rv2, 1] * z1 + t[rv2, 2] * z2 + t[rv2, 3] * z3 + t[rv2, 4] * z4 + t[rv2, 5] * z5 + t[rv2, 6] * z6 + t[rv2, 7] * z7 + t[rv2, 8] * z8 + t[rv2, 9] * z9 + t[rv2, 10] * z10 + t[rv2, 11] * z11 + t[rv2, 12] * z12 + t[rv2, 13] * z13 + t[rv2, 14] * z14 + t[rv2, 15] * z15 + t[rv2, 16] * z16 + t[rv2, 17] * z17 + t[rv2, 18] * z18 + t[rv2, 19] * z19 + t[rv2, 20] * z20 + t[rv2, 21] * z21 + t[rv2, 22] * z22 + t[rv2, 23] * z23 + t[rv2, 24] * z24 + t[rv2, 25] * z25 + t[rv2, 26] * z26 + t[rv2, 27] * z27 + t[rv2, 28] * z28 + t[rv2, 29] * z29 + g1[rv2, 0] * u[0, l] + g1[rv2, 1] * u[1, l] + g1[rv2, 2] * u[2, l] + g1[rv2, 3] * u[3, l]) * inv_v - (t[rp2, 0] * z0 + t[rp2, 1] * z1 + t[rp2, 2] * z2 + t[rp2, 3] * z3 + t[rp2, 4] * z4 + t[rp2, 5] * z5 + t[rp2, 6] * z6 + t[rp2, 7] * z7 + t[rp2, 8] * z8 + t[rp2, 9] * z9 + t[rp2, 10] * z10 + t[rp2, 11] * z11 + t[rp2, 12] * z12 + t[rp2, 13] * z13 + t[rp2, 14] * z14 + t[rp2, 15] * z15 + t[rp2, 16] * z16 + t[rp2, 17] * z17 + t[rp2, 18] * z18 + t[rp2, 19] * z19 + t[rp2, 20] * z20 + t[rp2, 21] * z21 + t[rp2, 22] * z22 + t[rp2, 23] * z23 + t[rp2, 24] * z24 + t[rp2, 25] * z25 + t[rp2, 26] * z26 + t[rp2, 27] * z27 + t[rp2, 28] * z28 + t[rp2, 29] * z29 + g1[rp2, 0] * u[0, l] + g1[rp2, 1] * u[1, l] + g1[rp2, 2] * u[2, l] + g1[rp2, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(t[ry3, 0] * z0 + t[ry3, 1] * z1 + t[ry3, 2] * z2 + t[ry3, 3] * z3 + t[ry3, 4] * z4 + t[ry3, 5] * z5 + t[ry3, 6] * z6 + t[ry3, 7] * z7 + t[ry3, 8] * z8 + t[ry3, 9] * z9 + t[ry3, 10] * z10 + t[ry3, 11] * z11 + t[ry3, 12] * z12 + t[ry3, 13] * z13 + t[ry3, 14] * z14 + t[ry3, 15] * z15 + t[ry3, 16] * z16 + t[ry3, 17] * z17 + t[ry3, 18] * z18 + t[ry3, 19] * z19 + t[ry3, 20] * z20 + t[ry3, 21] * z21 + t[ry3, 22] * z22 + t[ry3, 23] * z23 + t[ry3, 24] * z24 + t[ry3, 25] * z25 + t[ry3, 26] * z26 + t[ry3, 27] * z27 + t[ry3, 28] * z28 + t[ry3, 29] * z29 + g1[ry3, 0] * u[0, l] + g1[ry3, 1] * u[1, l] + g1[ry3, 2] * u[2, l] + g1[ry3, 3] * u[3, l] - u[3, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((t[rv3, 0] * z0 + t[rv3, 1] * z1 + t[rv3, 2] * z2 + t[rv3, 3] * z3 + t[rv3, 4] * z4 + t[rv3, 5] * z5 + t[rv3, 6] * z6 + t[rv3, 7] * z7 + t[rv3, 8] * z8 + t[rv3, 9] * z9 + t[rv3, 10] * z10 + t[rv3, 11] * z11 + t[rv3, 12] * z12 + t[rv3, 13] * z13 + t[rv3, 14] * z14 + t[rv3, 15] * z15 + t[rv3, 16] * z16 + t[rv3, 17] * z17 + t[rv3, 18] * z18 + t[rv3, 19] * z19 + t[rv3, 20] * z20 + t[rv3, 21] * z21 + t[rv3, 22] * z22 + t[rv3, 23] * z23 + t[rv3, 24] * z24 + t[rv3, 25] * z25 + t[rv3, 26] * z26 + t[rv3, 27] * z27 + t[rv3, 28] * z28 + t[rv3, 29] * z29 + g1[rv3, 0] * u[0, l] + g1[rv3, 1] * u[1, l] + g1[rv3, 2] * u[2, l] + g1[rv3, 3] * u[3, l]) * inv_v - (t[rp3, 0] * z0 + t[rp3, 1] * z1 + t[rp3, 2] * z2 + t[rp3, 3] * z3 + t[rp3, 4] * z4 + t[rp3, 5] * z5 + t[rp3, 6] * z6 + t[rp3, 7] * z7 + t[rp3, 8] * z8 + t[rp3, 9] * z9 + t[rp3, 10] * z10 + t[rp3, 11] * z11 + t[rp3, 12] * z12 + t[rp3, 13] * z13 + t[rp3, 14] * z14 + t[rp3, 15] * z15 + t[rp3, 16] * z16 + t[rp3, 17] * z17 + t[rp3, 18] * z18 + t[rp3, 19] * z19 + t[rp3, 20] * z20 + t[rp3, 21] * z21 + t[rp3, 22] * z22 + t[rp3, 23] * z23 + t[rp3, 24] * z24 + t[rp3, 25] * z25 + t[rp3, 26] * z26 + t[rp3, 27] * z27 + t[rp3, 28] * z28 + t[rp3, 29] * z29 + g1[rp3, 0] * u[0, l] + g1[rp3, 1] * u[1, l] + g1[rp3, 2] * u[2, l] + g1[rp3, 3] * u[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for g in range(1, ng):  # the first group is in the state update's lane loop
            r0 = 3 * g
            for l in range(LANES):
                v0 = xs[0, l]; v1 = xs[1, l]; v2 = xs[2, l]; v3 = xs[3, l]; v4 = xs[4, l]; v5 = xs[5, l]; v6 = xs[6, l]; v7 = xs[7, l]; v8 = xs[8, l]; v9 = xs[9, l]; v10 = xs[10, l]; v11 = xs[11, l]; v12 = xs[12, l]; v13 = xs[13, l]; v14 = xs[14, l]; v15 = xs[15, l]; v16 = xs[16, l]; v17 = xs[17, l]; v18 = xs[18, l]; v19 = xs[19, l]; v20 = xs[20, l]; v21 = xs[21, l]; v22 = xs[22, l]; v23 = xs[23, l]; v24 = xs[24, l]; v25 = xs[25, l]; v26 = xs[26, l]; v27 = xs[27, l]; v28 = xs[28, l]; v29 = xs[29, l]
                w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
                o0 = ct[r0 + 0, 0] * v0 + ct[r0 + 0, 1] * v1 + ct[r0 + 0, 2] * v2 + ct[r0 + 0, 3] * v3 + ct[r0 + 0, 4] * v4 + ct[r0 + 0, 5] * v5 + ct[r0 + 0, 6] * v6 + ct[r0 + 0, 7] * v7 + ct[r0 + 0, 8] * v8 + ct[r0 + 0, 9] * v9 + ct[r0 + 0, 10] * v10 + ct[r0 + 0, 11] * v11 + ct[r0 + 0, 12] * v12 + ct[r0 + 0, 13] * v13 + ct[r0 + 0, 14] * v14 + ct[r0 + 0, 15] * v15 + ct[r0 + 0, 16] * v16 + ct[r0 + 0, 17] * v17 + ct[r0 + 0, 18] * v18 + ct[r0 + 0, 19] * v19 + ct[r0 + 0, 20] * v20 + ct[r0 + 0, 21] * v21 + ct[r0 + 0, 22] * v22 + ct[r0 + 0, 23] * v23 + ct[r0 + 0, 24] * v24 + ct[r0 + 0, 25] * v25 + ct[r0 + 0, 26] * v26 + ct[r0 + 0, 27] * v27 + ct[r0 + 0, 28] * v28 + ct[r0 + 0, 29] * v29 + dw[r0 + 0, 0] * w0 + dw[r0 + 0, 1] * w1 + dw[r0 + 0, 2] * w2 + dw[r0 + 0, 3] * w3
                o1 = ct[r0 + 1, 0] * v0 + ct[r0 + 1, 1] * v1 + ct[r0 + 1, 2] * v2 + ct[r0 + 1, 3] * v3 + ct[r0 + 1, 4] * v4 + ct[r0 + 1, 5] * v5 + ct[r0 + 1, 6] * v6 + ct[r0 + 1, 7] * v7 + ct[r0 + 1, 8] * v8 + ct[r0 + 1, 9] * v9 + ct[r0 + 1, 10] * v10 + ct[r0 + 1, 11] * v11 + ct[r0 + 1, 12] * v12 + ct[r0 + 1, 13] * v13 + ct[r0 + 1, 14] * v14 + ct[r0 + 1, 15] * v15 + ct[r0 + 1, 16] * v16 + ct[r0 + 1, 17] * v17 + ct[r0 + 1, 18] * v18 + ct[r0 + 1, 19] * v19 + ct[r0 + 1, 20] * v20 + ct[r0 + 1, 21] * v21 + ct[r0 + 1, 22] * v22 + ct[r0 + 1, 23] * v23 + ct[r0 + 1, 24] * v24 + ct[r0 + 1, 25] * v25 + ct[r0 + 1, 26] * v26 + ct[r0 + 1, 27] * v27 + ct[r0 + 1, 28] * v28 + ct[r0 + 1, 29] * v29 + dw[r0 + 1, 0] * w0 + dw[r0 + 1, 1] * w1 + dw[r0 + 1, 2] * w2 + dw[r0 + 1, 3] * w3
                o2 = ct[r0 + 2, 0] * v0 + ct[r0 + 2, 1] * v1 + ct[r0 + 2, 2] * v2 + ct[r0 + 2, 3] * v3 + ct[r0 + 2, 4] * v4 + ct[r0 + 2, 5] * v5 + ct[r0 + 2, 6] * v6 + ct[r0 + 2, 7] * v7 + ct[r0 + 2, 8] * v8 + ct[r0 + 2, 9] * v9 + ct[r0 + 2, 10] * v10 + ct[r0 + 2, 11] * v11 + ct[r0 + 2, 12] * v12 + ct[r0 + 2, 13] * v13 + ct[r0 + 2, 14] * v14 + ct[r0 + 2, 15] * v15 + ct[r0 + 2, 16] * v16 + ct[r0 + 2, 17] * v17 + ct[r0 + 2, 18] * v18 + ct[r0 + 2, 19] * v19 + ct[r0 + 2, 20] * v20 + ct[r0 + 2, 21] * v21 + ct[r0 + 2, 22] * v22 + ct[r0 + 2, 23] * v23 + ct[r0 + 2, 24] * v24 + ct[r0 + 2, 25] * v25 + ct[r0 + 2, 26] * v26 + ct[r0 + 2, 27] * v27 + ct[r0 + 2, 28] * v28 + ct[r0 + 2, 29] * v29 + dw[r0 + 2, 0] * w0 + dw[r0 + 2, 1] * w1 + dw[r0 + 2, 2] * w2 + dw[r0 + 2, 3] * w3
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        for l in range(LANES):
            z0 = xs[0, l]; z1 = xs[1, l]; z2 = xs[2, l]; z3 = xs[3, l]; z4 = xs[4, l]; z5 = xs[5, l]; z6 = xs[6, l]; z7 = xs[7, l]; z8 = xs[8, l]; z9 = xs[9, l]; z10 = xs[10, l]; z11 = xs[11, l]; z12 = xs[12, l]; z13 = xs[13, l]; z14 = xs[14, l]; z15 = xs[15, l]; z16 = xs[16, l]; z17 = xs[17, l]; z18 = xs[18, l]; z19 = xs[19, l]; z20 = xs[20, l]; z21 = xs[21, l]; z22 = xs[22, l]; z23 = xs[23, l]; z24 = xs[24, l]; z25 = xs[25, l]; z26 = xs[26, l]; z27 = xs[27, l]; z28 = xs[28, l]; z29 = xs[29, l]
            w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
            y0 = c0_0 * z0 + c0_1 * z1 + c0_2 * z2 + c0_3 * z3 + c0_4 * z4 + c0_5 * z5 + c0_6 * z6 + c0_7 * z7 + c0_8 * z8 + c0_9 * z9 + c0_10 * z10 + c0_11 * z11 + c0_12 * z12 + c0_13 * z13 + c0_14 * z14 + c0_15 * z15 + c0_16 * z16 + c0_17 * z17 + c0_18 * z18 + c0_19 * z19 + c0_20 * z20 + c0_21 * z21 + c0_22 * z22 + c0_23 * z23 + c0_24 * z24 + c0_25 * z25 + c0_26 * z26 + c0_27 * z27 + c0_28 * z28 + c0_29 * z29 + d0_0 * w0 + d0_1 * w1 + d0_2 * w2 + d0_3 * w3
            y1 = c1_0 * z0 + c1_1 * z1 + c1_2 * z2 + c1_3 * z3 + c1_4 * z4 + c1_5 * z5 + c1_6 * z6 + c1_7 * z7 + c1_8 * z8 + c1_9 * z9 + c1_10 * z10 + c1_11 * z11 + c1_12 * z12 + c1_13 * z13 + c1_14 * z14 + c1_15 * z15 + c1_16 * z16 + c1_17 * z17 + c1_18 * z18 + c1_19 * z19 + c1_20 * z20 + c1_21 * z21 + c1_22 * z22 + c1_23 * z23 + c1_24 * z24 + c1_25 * z25 + c1_26 * z26 + c1_27 * z27 + c1_28 * z28 + c1_29 * z29 + d1_0 * w0 + d1_1 * w1 + d1_2 * w2 + d1_3 * w3
            y2 = c2_0 * z0 + c2_1 * z1 + c2_2 * z2 + c2_3 * z3 + c2_4 * z4 + c2_5 * z5 + c2_6 * z6 + c2_7 * z7 + c2_8 * z8 + c2_9 * z9 + c2_10 * z10 + c2_11 * z11 + c2_12 * z12 + c2_13 * z13 + c2_14 * z14 + c2_15 * z15 + c2_16 * z16 + c2_17 * z17 + c2_18 * z18 + c2_19 * z19 + c2_20 * z20 + c2_21 * z21 + c2_22 * z22 + c2_23 * z23 + c2_24 * z24 + c2_25 * z25 + c2_26 * z26 + c2_27 * z27 + c2_28 * z28 + c2_29 * z29 + d2_0 * w0 + d2_1 * w1 + d2_2 * w2 + d2_3 * w3
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            xs[0, l] = p0_0 * z0 + p0_1 * z1 + a0_0 * w0 + a0_1 * w1 + a0_2 * w2 + a0_3 * w3
            xs[1, l] = p1_0 * z0 + p1_1 * z1 + a1_0 * w0 + a1_1 * w1 + a1_2 * w2 + a1_3 * w3
            xs[2, l] = p2_0 * z2 + p2_1 * z3 + a2_0 * w0 + a2_1 * w1 + a2_2 * w2 + a2_3 * w3
            xs[3, l] = p3_0 * z2 + p3_1 * z3 + a3_0 * w0 + a3_1 * w1 + a3_2 * w2 + a3_3 * w3
            xs[4, l] = p4_0 * z4 + p4_1 * z5 + a4_0 * w0 + a4_1 * w1 + a4_2 * w2 + a4_3 * w3
            xs[5, l] = p5_0 * z4 + p5_1 * z5 + a5_0 * w0 + a5_1 * w1 + a5_2 * w2 + a5_3 * w3
            xs[6, l] = p6_0 * z6 + p6_1 * z7 + a6_0 * w0 + a6_1 * w1 + a6_2 * w2 + a6_3 * w3
            xs[7, l] = p7_0 * z6 + p7_1 * z7 + a7_0 * w0 + a7_1 * w1 + a7_2 * w2 + a7_3 * w3
            xs[8, l] = p8_0 * z8 + p8_1 * z9 + a8_0 * w0 + a8_1 * w1 + a8_2 * w2 + a8_3 * w3
            xs[9, l] = p9_0 * z8 + p9_1 * z9 + a9_0 * w0 + a9_1 * w1 + a9_2 * w2 + a9_3 * w3
            xs[10, l] = p10_0 * z10 + p10_1 * z11 + a10_0 * w0 + a10_1 * w1 + a10_2 * w2 + a10_3 * w3
            xs[11, l] = p11_0 * z10 + p11_1 * z11 + a11_0 * w0 + a11_1 * w1 + a11_2 * w2 + a11_3 * w3
            xs[12, l] = p12_0 * z12 + p12_1 * z13 + a12_0 * w0 + a12_1 * w1 + a12_2 * w2 + a12_3 * w3
            xs[13, l] = p13_0 * z12 + p13_1 * z13 + a13_0 * w0 + a13_1 * w1 + a13_2 * w2 + a13_3 * w3
            xs[14, l] = p14_0 * z14 + p14_1 * z15 + a14_0 * w0 + a14_1 * w1 + a14_2 * w2 + a14_3 * w3
            xs[15, l] = p15_0 * z14 + p15_1 * z15 + a15_0 * w0 + a15_1 * w1 + a15_2 * w2 + a15_3 * w3
            xs[16, l] = p16_0 * z16 + p16_1 * z17 + a16_0 * w0 + a16_1 * w1 + a16_2 * w2 + a16_3 * w3
            xs[17, l] = p17_0 * z16 + p17_1 * z17 + a17_0 * w0 + a17_1 * w1 + a17_2 * w2 + a17_3 * w3
            xs[18, l] = p18_0 * z18 + p18_1 * z19 + a18_0 * w0 + a18_1 * w1 + a18_2 * w2 + a18_3 * w3
            xs[19, l] = p19_0 * z18 + p19_1 * z19 + a19_0 * w0 + a19_1 * w1 + a19_2 * w2 + a19_3 * w3
            xs[20, l] = p20_0 * z20 + p20_1 * z21 + a20_0 * w0 + a20_1 * w1 + a20_2 * w2 + a20_3 * w3
            xs[21, l] = p21_0 * z20 + p21_1 * z21 + a21_0 * w0 + a21_1 * w1 + a21_2 * w2 + a21_3 * w3
            xs[22, l] = p22_0 * z22 + p22_1 * z23 + a22_0 * w0 + a22_1 * w1 + a22_2 * w2 + a22_3 * w3
            xs[23, l] = p23_0 * z22 + p23_1 * z23 + a23_0 * w0 + a23_1 * w1 + a23_2 * w2 + a23_3 * w3
            xs[24, l] = p24_0 * z24 + p24_1 * z25 + a24_0 * w0 + a24_1 * w1 + a24_2 * w2 + a24_3 * w3
            xs[25, l] = p25_0 * z24 + p25_1 * z25 + a25_0 * w0 + a25_1 * w1 + a25_2 * w2 + a25_3 * w3
            xs[26, l] = p26_0 * z26 + p26_1 * z27 + a26_0 * w0 + a26_1 * w1 + a26_2 * w2 + a26_3 * w3
            xs[27, l] = p27_0 * z26 + p27_1 * z27 + a27_0 * w0 + a27_1 * w1 + a27_2 * w2 + a27_3 * w3
            xs[28, l] = p28_0 * z28 + p28_1 * z29 + a28_0 * w0 + a28_1 * w1 + a28_2 * w2 + a28_3 * w3
            xs[29, l] = p29_0 * z28 + p29_1 * z29 + a29_0 * w0 + a29_1 * w1 + a29_2 * w2 + a29_3 * w3
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    _read_inputs(u, eta, offs, n_steps, l0)
    _from_modal(ws, xs, t, g1, u)
    for i in range(30):
        for l in range(LANES):
            xs[i, l] = ws[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(30):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def vx_exact_modal_coach_y32_no_yaw_dampers(x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """Exact (first-order-hold) steps of a vehicle of 30 states and 4 inputs in modal coordinates.

    w = x - g1 u = t z, z+ = lam z + gz u_k (lam (30, 2): row i of the 2x2 block of i), y = ct z + dw u_k,
    u_k[j] = eta[k + offs[j]]; ct, dw padded to a multiple of 3 rows. As
    :func:`simulator.engine._kernels.exact_modal_chunk` for K inputs.
    """
    for blk in prange(x.shape[1] // LANES):
        _vx_exact_modal_coach_y32_no_yaw_dampers_block(np.int64(blk), x, eta, offs, n_steps, lam, gz, t, tinv, g1, ct, dw, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v)


@njit(**_JIT)
def _vx_rk4_coach_y32_no_yaw_dampers_block(blk, x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """One block of LANES lanes of :func:`vx_rk4_coach_y32_no_yaw_dampers`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    ng = -(-ny // 3)
    xs = np.empty((30, LANES))
    ws = np.empty((30, LANES))
    u = np.empty((4, LANES))
    ys = np.empty((ng * 3, LANES))
    sq = np.zeros((ng * 3, LANES))
    for i in range(30):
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
    uh = np.empty((4, LANES))
    u1 = np.empty((4, LANES))
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    ry0 = wy[0]; rv0 = wyd[0]; rp0 = wpsi[0]; ry1 = wy[1]; rv1 = wyd[1]; rp1 = wpsi[1]; ry2 = wy[2]; rv2 = wyd[2]; rp2 = wpsi[2]; ry3 = wy[3]; rv3 = wyd[3]; rp3 = wpsi[3]
    a0_15 = a[0, 15]
    a1_16 = a[1, 16]
    a2_17 = a[2, 17]
    a3_18 = a[3, 18]
    a4_19 = a[4, 19]
    a5_20 = a[5, 20]
    a6_21 = a[6, 21]
    a7_22 = a[7, 22]
    a8_23 = a[8, 23]
    a9_24 = a[9, 24]
    a10_25 = a[10, 25]
    a11_26 = a[11, 26]
    a12_27 = a[12, 27]
    a13_28 = a[13, 28]
    a14_29 = a[14, 29]
    a15_0 = a[15, 0]; a15_2 = a[15, 2]; a15_3 = a[15, 3]; a15_5 = a[15, 5]; a15_15 = a[15, 15]; a15_17 = a[15, 17]; a15_18 = a[15, 18]; a15_20 = a[15, 20]
    a16_1 = a[16, 1]; a16_3 = a[16, 3]; a16_4 = a[16, 4]; a16_5 = a[16, 5]; a16_6 = a[16, 6]; a16_16 = a[16, 16]; a16_18 = a[16, 18]; a16_20 = a[16, 20]
    a17_0 = a[17, 0]; a17_2 = a[17, 2]; a17_3 = a[17, 3]; a17_5 = a[17, 5]; a17_15 = a[17, 15]; a17_17 = a[17, 17]; a17_18 = a[17, 18]; a17_20 = a[17, 20]
    a18_0 = a[18, 0]; a18_1 = a[18, 1]; a18_2 = a[18, 2]; a18_3 = a[18, 3]; a18_7 = a[18, 7]; a18_9 = a[18, 9]; a18_15 = a[18, 15]; a18_16 = a[18, 16]; a18_17 = a[18, 17]; a18_18 = a[18, 18]; a18_22 = a[18, 22]; a18_24 = a[18, 24]
    a19_1 = a[19, 1]; a19_4 = a[19, 4]; a19_7 = a[19, 7]; a19_8 = a[19, 8]; a19_9 = a[19, 9]; a19_10 = a[19, 10]; a19_19 = a[19, 19]; a19_22 = a[19, 22]; a19_23 = a[19, 23]; a19_24 = a[19, 24]; a19_25 = a[19, 25]
    a20_0 = a[20, 0]; a20_1 = a[20, 1]; a20_2 = a[20, 2]; a20_5 = a[20, 5]; a20_11 = a[20, 11]; a20_13 = a[20, 13]; a20_15 = a[20, 15]; a20_16 = a[20, 16]; a20_17 = a[20, 17]; a20_20 = a[20, 20]; a20_26 = a[20, 26]; a20_28 = a[20, 28]
    a21_1 = a[21, 1]; a21_6 = a[21, 6]; a21_11 = a[21, 11]; a21_12 = a[21, 12]; a21_13 = a[21, 13]; a21_14 = a[21, 14]; a21_21 = a[21, 21]; a21_26 = a[21, 26]; a21_27 = a[21, 27]; a21_28 = a[21, 28]; a21_29 = a[21, 29]
    a22_3 = a[22, 3]; a22_4 = a[22, 4]; a22_7 = a[22, 7]; a22_8 = a[22, 8]; a22_18 = a[22, 18]; a22_19 = a[22, 19]; a22_22 = a[22, 22]
    a23_4 = a[23, 4]; a23_7 = a[23, 7]; a23_8 = a[23, 8]; a23_19 = a[23, 19]; a23_23 = a[23, 23]; b23_0 = b[23, 0]
    a24_3 = a[24, 3]; a24_4 = a[24, 4]; a24_9 = a[24, 9]; a24_10 = a[24, 10]; a24_18 = a[24, 18]; a24_19 = a[24, 19]; a24_24 = a[24, 24]
    a25_4 = a[25, 4]; a25_9 = a[25, 9]; a25_10 = a[25, 10]; a25_19 = a[25, 19]; a25_25 = a[25, 25]; b25_1 = b[25, 1]
    a26_5 = a[26, 5]; a26_6 = a[26, 6]; a26_11 = a[26, 11]; a26_12 = a[26, 12]; a26_20 = a[26, 20]; a26_21 = a[26, 21]; a26_26 = a[26, 26]
    a27_6 = a[27, 6]; a27_11 = a[27, 11]; a27_12 = a[27, 12]; a27_21 = a[27, 21]; a27_27 = a[27, 27]; b27_2 = b[27, 2]
    a28_5 = a[28, 5]; a28_6 = a[28, 6]; a28_13 = a[28, 13]; a28_14 = a[28, 14]; a28_20 = a[28, 20]; a28_21 = a[28, 21]; a28_28 = a[28, 28]
    a29_6 = a[29, 6]; a29_13 = a[29, 13]; a29_14 = a[29, 14]; a29_21 = a[29, 21]; a29_29 = a[29, 29]; b29_3 = b[29, 3]
    c0_0 = c[0, 0]; c0_1 = c[0, 1]; c0_2 = c[0, 2]; c0_3 = c[0, 3]; c0_4 = c[0, 4]; c0_5 = c[0, 5]; c0_6 = c[0, 6]; c0_7 = c[0, 7]; c0_8 = c[0, 8]; c0_9 = c[0, 9]; c0_10 = c[0, 10]; c0_11 = c[0, 11]; c0_12 = c[0, 12]; c0_13 = c[0, 13]; c0_14 = c[0, 14]; c0_15 = c[0, 15]; c0_16 = c[0, 16]; c0_17 = c[0, 17]; c0_18 = c[0, 18]; c0_19 = c[0, 19]; c0_20 = c[0, 20]; c0_21 = c[0, 21]; c0_22 = c[0, 22]; c0_23 = c[0, 23]; c0_24 = c[0, 24]; c0_25 = c[0, 25]; c0_26 = c[0, 26]; c0_27 = c[0, 27]; c0_28 = c[0, 28]; c0_29 = c[0, 29]
    c1_0 = c[1, 0]; c1_1 = c[1, 1]; c1_2 = c[1, 2]; c1_3 = c[1, 3]; c1_4 = c[1, 4]; c1_5 = c[1, 5]; c1_6 = c[1, 6]; c1_7 = c[1, 7]; c1_8 = c[1, 8]; c1_9 = c[1, 9]; c1_10 = c[1, 10]; c1_11 = c[1, 11]; c1_12 = c[1, 12]; c1_13 = c[1, 13]; c1_14 = c[1, 14]; c1_15 = c[1, 15]; c1_16 = c[1, 16]; c1_17 = c[1, 17]; c1_18 = c[1, 18]; c1_19 = c[1, 19]; c1_20 = c[1, 20]; c1_21 = c[1, 21]; c1_22 = c[1, 22]; c1_23 = c[1, 23]; c1_24 = c[1, 24]; c1_25 = c[1, 25]; c1_26 = c[1, 26]; c1_27 = c[1, 27]; c1_28 = c[1, 28]; c1_29 = c[1, 29]
    c2_0 = c[2, 0]; c2_1 = c[2, 1]; c2_2 = c[2, 2]; c2_3 = c[2, 3]; c2_4 = c[2, 4]; c2_5 = c[2, 5]; c2_6 = c[2, 6]; c2_7 = c[2, 7]; c2_8 = c[2, 8]; c2_9 = c[2, 9]; c2_10 = c[2, 10]; c2_11 = c[2, 11]; c2_12 = c[2, 12]; c2_13 = c[2, 13]; c2_14 = c[2, 14]; c2_15 = c[2, 15]; c2_16 = c[2, 16]; c2_17 = c[2, 17]; c2_18 = c[2, 18]; c2_19 = c[2, 19]; c2_20 = c[2, 20]; c2_21 = c[2, 21]; c2_22 = c[2, 22]; c2_23 = c[2, 23]; c2_24 = c[2, 24]; c2_25 = c[2, 25]; c2_26 = c[2, 26]; c2_27 = c[2, 27]; c2_28 = c[2, 28]; c2_29 = c[2, 29]
    d0_0 = d[0, 0]; d0_1 = d[0, 1]; d0_2 = d[0, 2]; d0_3 = d[0, 3]
    d1_0 = d[1, 0]; d1_1 = d[1, 1]; d1_2 = d[1, 2]; d1_3 = d[1, 3]
    d2_0 = d[2, 0]; d2_1 = d[2, 1]; d2_2 = d[2, 2]; d2_3 = d[2, 3]
    for k in range(n_steps):
        _read_inputs(u, eta, offs, 2 * k, l0)
        _read_inputs(uh, eta, offs, 2 * k + 1, l0)
        _read_inputs(u1, eta, offs, 2 * k + 2, l0)
        if want_states:
            for i in range(30):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        if want_vmax:
            for l in range(LANES):
                dv = abs(xs[ry0, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv0, l]) * inv_v - (xs[rp0, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry1, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv1, l]) * inv_v - (xs[rp1, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry2, l] - u[2, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv2, l]) * inv_v - (xs[rp2, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[ry3, l] - u[3, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[rv3, l]) * inv_v - (xs[rp3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for g in range(1, ng):  # the first group is in the state update's lane loop
            r0 = 3 * g
            for l in range(LANES):
                v0 = xs[0, l]; v1 = xs[1, l]; v2 = xs[2, l]; v3 = xs[3, l]; v4 = xs[4, l]; v5 = xs[5, l]; v6 = xs[6, l]; v7 = xs[7, l]; v8 = xs[8, l]; v9 = xs[9, l]; v10 = xs[10, l]; v11 = xs[11, l]; v12 = xs[12, l]; v13 = xs[13, l]; v14 = xs[14, l]; v15 = xs[15, l]; v16 = xs[16, l]; v17 = xs[17, l]; v18 = xs[18, l]; v19 = xs[19, l]; v20 = xs[20, l]; v21 = xs[21, l]; v22 = xs[22, l]; v23 = xs[23, l]; v24 = xs[24, l]; v25 = xs[25, l]; v26 = xs[26, l]; v27 = xs[27, l]; v28 = xs[28, l]; v29 = xs[29, l]
                w0 = u[0, l]; w1 = u[1, l]; w2 = u[2, l]; w3 = u[3, l]
                o0 = c[r0 + 0, 0] * v0 + c[r0 + 0, 1] * v1 + c[r0 + 0, 2] * v2 + c[r0 + 0, 3] * v3 + c[r0 + 0, 4] * v4 + c[r0 + 0, 5] * v5 + c[r0 + 0, 6] * v6 + c[r0 + 0, 7] * v7 + c[r0 + 0, 8] * v8 + c[r0 + 0, 9] * v9 + c[r0 + 0, 10] * v10 + c[r0 + 0, 11] * v11 + c[r0 + 0, 12] * v12 + c[r0 + 0, 13] * v13 + c[r0 + 0, 14] * v14 + c[r0 + 0, 15] * v15 + c[r0 + 0, 16] * v16 + c[r0 + 0, 17] * v17 + c[r0 + 0, 18] * v18 + c[r0 + 0, 19] * v19 + c[r0 + 0, 20] * v20 + c[r0 + 0, 21] * v21 + c[r0 + 0, 22] * v22 + c[r0 + 0, 23] * v23 + c[r0 + 0, 24] * v24 + c[r0 + 0, 25] * v25 + c[r0 + 0, 26] * v26 + c[r0 + 0, 27] * v27 + c[r0 + 0, 28] * v28 + c[r0 + 0, 29] * v29 + d[r0 + 0, 0] * w0 + d[r0 + 0, 1] * w1 + d[r0 + 0, 2] * w2 + d[r0 + 0, 3] * w3
                o1 = c[r0 + 1, 0] * v0 + c[r0 + 1, 1] * v1 + c[r0 + 1, 2] * v2 + c[r0 + 1, 3] * v3 + c[r0 + 1, 4] * v4 + c[r0 + 1, 5] * v5 + c[r0 + 1, 6] * v6 + c[r0 + 1, 7] * v7 + c[r0 + 1, 8] * v8 + c[r0 + 1, 9] * v9 + c[r0 + 1, 10] * v10 + c[r0 + 1, 11] * v11 + c[r0 + 1, 12] * v12 + c[r0 + 1, 13] * v13 + c[r0 + 1, 14] * v14 + c[r0 + 1, 15] * v15 + c[r0 + 1, 16] * v16 + c[r0 + 1, 17] * v17 + c[r0 + 1, 18] * v18 + c[r0 + 1, 19] * v19 + c[r0 + 1, 20] * v20 + c[r0 + 1, 21] * v21 + c[r0 + 1, 22] * v22 + c[r0 + 1, 23] * v23 + c[r0 + 1, 24] * v24 + c[r0 + 1, 25] * v25 + c[r0 + 1, 26] * v26 + c[r0 + 1, 27] * v27 + c[r0 + 1, 28] * v28 + c[r0 + 1, 29] * v29 + d[r0 + 1, 0] * w0 + d[r0 + 1, 1] * w1 + d[r0 + 1, 2] * w2 + d[r0 + 1, 3] * w3
                o2 = c[r0 + 2, 0] * v0 + c[r0 + 2, 1] * v1 + c[r0 + 2, 2] * v2 + c[r0 + 2, 3] * v3 + c[r0 + 2, 4] * v4 + c[r0 + 2, 5] * v5 + c[r0 + 2, 6] * v6 + c[r0 + 2, 7] * v7 + c[r0 + 2, 8] * v8 + c[r0 + 2, 9] * v9 + c[r0 + 2, 10] * v10 + c[r0 + 2, 11] * v11 + c[r0 + 2, 12] * v12 + c[r0 + 2, 13] * v13 + c[r0 + 2, 14] * v14 + c[r0 + 2, 15] * v15 + c[r0 + 2, 16] * v16 + c[r0 + 2, 17] * v17 + c[r0 + 2, 18] * v18 + c[r0 + 2, 19] * v19 + c[r0 + 2, 20] * v20 + c[r0 + 2, 21] * v21 + c[r0 + 2, 22] * v22 + c[r0 + 2, 23] * v23 + c[r0 + 2, 24] * v24 + c[r0 + 2, 25] * v25 + c[r0 + 2, 26] * v26 + c[r0 + 2, 27] * v27 + c[r0 + 2, 28] * v28 + c[r0 + 2, 29] * v29 + d[r0 + 2, 0] * w0 + d[r0 + 2, 1] * w1 + d[r0 + 2, 2] * w2 + d[r0 + 2, 3] * w3
                ys[r0 + 0, l] = o0
                sq[r0 + 0, l] += o0 * o0
                ys[r0 + 1, l] = o1
                sq[r0 + 1, l] += o1 * o1
                ys[r0 + 2, l] = o2
                sq[r0 + 2, l] += o2 * o2
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]; x12 = xs[12, l]; x13 = xs[13, l]; x14 = xs[14, l]; x15 = xs[15, l]; x16 = xs[16, l]; x17 = xs[17, l]; x18 = xs[18, l]; x19 = xs[19, l]; x20 = xs[20, l]; x21 = xs[21, l]; x22 = xs[22, l]; x23 = xs[23, l]; x24 = xs[24, l]; x25 = xs[25, l]; x26 = xs[26, l]; x27 = xs[27, l]; x28 = xs[28, l]; x29 = xs[29, l]
            u0_0 = u[0, l]; u0_1 = u[1, l]; u0_2 = u[2, l]; u0_3 = u[3, l]
            uh_0 = uh[0, l]; uh_1 = uh[1, l]; uh_2 = uh[2, l]; uh_3 = uh[3, l]
            u1_0 = u1[0, l]; u1_1 = u1[1, l]; u1_2 = u1[2, l]; u1_3 = u1[3, l]
            y0 = c0_0 * x0 + c0_1 * x1 + c0_2 * x2 + c0_3 * x3 + c0_4 * x4 + c0_5 * x5 + c0_6 * x6 + c0_7 * x7 + c0_8 * x8 + c0_9 * x9 + c0_10 * x10 + c0_11 * x11 + c0_12 * x12 + c0_13 * x13 + c0_14 * x14 + c0_15 * x15 + c0_16 * x16 + c0_17 * x17 + c0_18 * x18 + c0_19 * x19 + c0_20 * x20 + c0_21 * x21 + c0_22 * x22 + c0_23 * x23 + c0_24 * x24 + c0_25 * x25 + c0_26 * x26 + c0_27 * x27 + c0_28 * x28 + c0_29 * x29 + d0_0 * u0_0 + d0_1 * u0_1 + d0_2 * u0_2 + d0_3 * u0_3
            y1 = c1_0 * x0 + c1_1 * x1 + c1_2 * x2 + c1_3 * x3 + c1_4 * x4 + c1_5 * x5 + c1_6 * x6 + c1_7 * x7 + c1_8 * x8 + c1_9 * x9 + c1_10 * x10 + c1_11 * x11 + c1_12 * x12 + c1_13 * x13 + c1_14 * x14 + c1_15 * x15 + c1_16 * x16 + c1_17 * x17 + c1_18 * x18 + c1_19 * x19 + c1_20 * x20 + c1_21 * x21 + c1_22 * x22 + c1_23 * x23 + c1_24 * x24 + c1_25 * x25 + c1_26 * x26 + c1_27 * x27 + c1_28 * x28 + c1_29 * x29 + d1_0 * u0_0 + d1_1 * u0_1 + d1_2 * u0_2 + d1_3 * u0_3
            y2 = c2_0 * x0 + c2_1 * x1 + c2_2 * x2 + c2_3 * x3 + c2_4 * x4 + c2_5 * x5 + c2_6 * x6 + c2_7 * x7 + c2_8 * x8 + c2_9 * x9 + c2_10 * x10 + c2_11 * x11 + c2_12 * x12 + c2_13 * x13 + c2_14 * x14 + c2_15 * x15 + c2_16 * x16 + c2_17 * x17 + c2_18 * x18 + c2_19 * x19 + c2_20 * x20 + c2_21 * x21 + c2_22 * x22 + c2_23 * x23 + c2_24 * x24 + c2_25 * x25 + c2_26 * x26 + c2_27 * x27 + c2_28 * x28 + c2_29 * x29 + d2_0 * u0_0 + d2_1 * u0_1 + d2_2 * u0_2 + d2_3 * u0_3
            ys[0, l] = y0
            sq[0, l] += y0 * y0
            ys[1, l] = y1
            sq[1, l] += y1 * y1
            ys[2, l] = y2
            sq[2, l] += y2 * y2
            k1_0 = a0_15 * x15
            k1_1 = a1_16 * x16
            k1_2 = a2_17 * x17
            k1_3 = a3_18 * x18
            k1_4 = a4_19 * x19
            k1_5 = a5_20 * x20
            k1_6 = a6_21 * x21
            k1_7 = a7_22 * x22
            k1_8 = a8_23 * x23
            k1_9 = a9_24 * x24
            k1_10 = a10_25 * x25
            k1_11 = a11_26 * x26
            k1_12 = a12_27 * x27
            k1_13 = a13_28 * x28
            k1_14 = a14_29 * x29
            k1_15 = a15_0 * x0 + a15_2 * x2 + a15_3 * x3 + a15_5 * x5 + a15_15 * x15 + a15_17 * x17 + a15_18 * x18 + a15_20 * x20
            k1_16 = a16_1 * x1 + a16_3 * x3 + a16_4 * x4 + a16_5 * x5 + a16_6 * x6 + a16_16 * x16 + a16_18 * x18 + a16_20 * x20
            k1_17 = a17_0 * x0 + a17_2 * x2 + a17_3 * x3 + a17_5 * x5 + a17_15 * x15 + a17_17 * x17 + a17_18 * x18 + a17_20 * x20
            k1_18 = a18_0 * x0 + a18_1 * x1 + a18_2 * x2 + a18_3 * x3 + a18_7 * x7 + a18_9 * x9 + a18_15 * x15 + a18_16 * x16 + a18_17 * x17 + a18_18 * x18 + a18_22 * x22 + a18_24 * x24
            k1_19 = a19_1 * x1 + a19_4 * x4 + a19_7 * x7 + a19_8 * x8 + a19_9 * x9 + a19_10 * x10 + a19_19 * x19 + a19_22 * x22 + a19_23 * x23 + a19_24 * x24 + a19_25 * x25
            k1_20 = a20_0 * x0 + a20_1 * x1 + a20_2 * x2 + a20_5 * x5 + a20_11 * x11 + a20_13 * x13 + a20_15 * x15 + a20_16 * x16 + a20_17 * x17 + a20_20 * x20 + a20_26 * x26 + a20_28 * x28
            k1_21 = a21_1 * x1 + a21_6 * x6 + a21_11 * x11 + a21_12 * x12 + a21_13 * x13 + a21_14 * x14 + a21_21 * x21 + a21_26 * x26 + a21_27 * x27 + a21_28 * x28 + a21_29 * x29
            k1_22 = a22_3 * x3 + a22_4 * x4 + a22_7 * x7 + a22_8 * x8 + a22_18 * x18 + a22_19 * x19 + a22_22 * x22
            k1_23 = a23_4 * x4 + a23_7 * x7 + a23_8 * x8 + a23_19 * x19 + a23_23 * x23 + b23_0 * u0_0
            k1_24 = a24_3 * x3 + a24_4 * x4 + a24_9 * x9 + a24_10 * x10 + a24_18 * x18 + a24_19 * x19 + a24_24 * x24
            k1_25 = a25_4 * x4 + a25_9 * x9 + a25_10 * x10 + a25_19 * x19 + a25_25 * x25 + b25_1 * u0_1
            k1_26 = a26_5 * x5 + a26_6 * x6 + a26_11 * x11 + a26_12 * x12 + a26_20 * x20 + a26_21 * x21 + a26_26 * x26
            k1_27 = a27_6 * x6 + a27_11 * x11 + a27_12 * x12 + a27_21 * x21 + a27_27 * x27 + b27_2 * u0_2
            k1_28 = a28_5 * x5 + a28_6 * x6 + a28_13 * x13 + a28_14 * x14 + a28_20 * x20 + a28_21 * x21 + a28_28 * x28
            k1_29 = a29_6 * x6 + a29_13 * x13 + a29_14 * x14 + a29_21 * x21 + a29_29 * x29 + b29_3 * u0_3
            X2_0 = x0 + h2 * k1_0
            X2_1 = x1 + h2 * k1_1
            X2_2 = x2 + h2 * k1_2
            X2_3 = x3 + h2 * k1_3
            X2_4 = x4 + h2 * k1_4
            X2_5 = x5 + h2 * k1_5
            X2_6 = x6 + h2 * k1_6
            X2_7 = x7 + h2 * k1_7
            X2_8 = x8 + h2 * k1_8
            X2_9 = x9 + h2 * k1_9
            X2_10 = x10 + h2 * k1_10
            X2_11 = x11 + h2 * k1_11
            X2_12 = x12 + h2 * k1_12
            X2_13 = x13 + h2 * k1_13
            X2_14 = x14 + h2 * k1_14
            X2_15 = x15 + h2 * k1_15
            X2_16 = x16 + h2 * k1_16
            X2_17 = x17 + h2 * k1_17
            X2_18 = x18 + h2 * k1_18
            X2_19 = x19 + h2 * k1_19
            X2_20 = x20 + h2 * k1_20
            X2_21 = x21 + h2 * k1_21
            X2_22 = x22 + h2 * k1_22
            X2_23 = x23 + h2 * k1_23
            X2_24 = x24 + h2 * k1_24
            X2_25 = x25 + h2 * k1_25
            X2_26 = x26 + h2 * k1_26
            X2_27 = x27 + h2 * k1_27
            X2_28 = x28 + h2 * k1_28
            X2_29 = x29 + h2 * k1_29
            k2_0 = a0_15 * X2_15
            k2_1 = a1_16 * X2_16
            k2_2 = a2_17 * X2_17
            k2_3 = a3_18 * X2_18
            k2_4 = a4_19 * X2_19
            k2_5 = a5_20 * X2_20
            k2_6 = a6_21 * X2_21
            k2_7 = a7_22 * X2_22
            k2_8 = a8_23 * X2_23
            k2_9 = a9_24 * X2_24
            k2_10 = a10_25 * X2_25
            k2_11 = a11_26 * X2_26
            k2_12 = a12_27 * X2_27
            k2_13 = a13_28 * X2_28
            k2_14 = a14_29 * X2_29
            k2_15 = a15_0 * X2_0 + a15_2 * X2_2 + a15_3 * X2_3 + a15_5 * X2_5 + a15_15 * X2_15 + a15_17 * X2_17 + a15_18 * X2_18 + a15_20 * X2_20
            k2_16 = a16_1 * X2_1 + a16_3 * X2_3 + a16_4 * X2_4 + a16_5 * X2_5 + a16_6 * X2_6 + a16_16 * X2_16 + a16_18 * X2_18 + a16_20 * X2_20
            k2_17 = a17_0 * X2_0 + a17_2 * X2_2 + a17_3 * X2_3 + a17_5 * X2_5 + a17_15 * X2_15 + a17_17 * X2_17 + a17_18 * X2_18 + a17_20 * X2_20
            k2_18 = a18_0 * X2_0 + a18_1 * X2_1 + a18_2 * X2_2 + a18_3 * X2_3 + a18_7 * X2_7 + a18_9 * X2_9 + a18_15 * X2_15 + a18_16 * X2_16 + a18_17 * X2_17 + a18_18 * X2_18 + a18_22 * X2_22 + a18_24 * X2_24
            k2_19 = a19_1 * X2_1 + a19_4 * X2_4 + a19_7 * X2_7 + a19_8 * X2_8 + a19_9 * X2_9 + a19_10 * X2_10 + a19_19 * X2_19 + a19_22 * X2_22 + a19_23 * X2_23 + a19_24 * X2_24 + a19_25 * X2_25
            k2_20 = a20_0 * X2_0 + a20_1 * X2_1 + a20_2 * X2_2 + a20_5 * X2_5 + a20_11 * X2_11 + a20_13 * X2_13 + a20_15 * X2_15 + a20_16 * X2_16 + a20_17 * X2_17 + a20_20 * X2_20 + a20_26 * X2_26 + a20_28 * X2_28
            k2_21 = a21_1 * X2_1 + a21_6 * X2_6 + a21_11 * X2_11 + a21_12 * X2_12 + a21_13 * X2_13 + a21_14 * X2_14 + a21_21 * X2_21 + a21_26 * X2_26 + a21_27 * X2_27 + a21_28 * X2_28 + a21_29 * X2_29
            k2_22 = a22_3 * X2_3 + a22_4 * X2_4 + a22_7 * X2_7 + a22_8 * X2_8 + a22_18 * X2_18 + a22_19 * X2_19 + a22_22 * X2_22
            k2_23 = a23_4 * X2_4 + a23_7 * X2_7 + a23_8 * X2_8 + a23_19 * X2_19 + a23_23 * X2_23 + b23_0 * uh_0
            k2_24 = a24_3 * X2_3 + a24_4 * X2_4 + a24_9 * X2_9 + a24_10 * X2_10 + a24_18 * X2_18 + a24_19 * X2_19 + a24_24 * X2_24
            k2_25 = a25_4 * X2_4 + a25_9 * X2_9 + a25_10 * X2_10 + a25_19 * X2_19 + a25_25 * X2_25 + b25_1 * uh_1
            k2_26 = a26_5 * X2_5 + a26_6 * X2_6 + a26_11 * X2_11 + a26_12 * X2_12 + a26_20 * X2_20 + a26_21 * X2_21 + a26_26 * X2_26
            k2_27 = a27_6 * X2_6 + a27_11 * X2_11 + a27_12 * X2_12 + a27_21 * X2_21 + a27_27 * X2_27 + b27_2 * uh_2
            k2_28 = a28_5 * X2_5 + a28_6 * X2_6 + a28_13 * X2_13 + a28_14 * X2_14 + a28_20 * X2_20 + a28_21 * X2_21 + a28_28 * X2_28
            k2_29 = a29_6 * X2_6 + a29_13 * X2_13 + a29_14 * X2_14 + a29_21 * X2_21 + a29_29 * X2_29 + b29_3 * uh_3
            X3_0 = x0 + h2 * k2_0
            X3_1 = x1 + h2 * k2_1
            X3_2 = x2 + h2 * k2_2
            X3_3 = x3 + h2 * k2_3
            X3_4 = x4 + h2 * k2_4
            X3_5 = x5 + h2 * k2_5
            X3_6 = x6 + h2 * k2_6
            X3_7 = x7 + h2 * k2_7
            X3_8 = x8 + h2 * k2_8
            X3_9 = x9 + h2 * k2_9
            X3_10 = x10 + h2 * k2_10
            X3_11 = x11 + h2 * k2_11
            X3_12 = x12 + h2 * k2_12
            X3_13 = x13 + h2 * k2_13
            X3_14 = x14 + h2 * k2_14
            X3_15 = x15 + h2 * k2_15
            X3_16 = x16 + h2 * k2_16
            X3_17 = x17 + h2 * k2_17
            X3_18 = x18 + h2 * k2_18
            X3_19 = x19 + h2 * k2_19
            X3_20 = x20 + h2 * k2_20
            X3_21 = x21 + h2 * k2_21
            X3_22 = x22 + h2 * k2_22
            X3_23 = x23 + h2 * k2_23
            X3_24 = x24 + h2 * k2_24
            X3_25 = x25 + h2 * k2_25
            X3_26 = x26 + h2 * k2_26
            X3_27 = x27 + h2 * k2_27
            X3_28 = x28 + h2 * k2_28
            X3_29 = x29 + h2 * k2_29
            k3_0 = a0_15 * X3_15
            k3_1 = a1_16 * X3_16
            k3_2 = a2_17 * X3_17
            k3_3 = a3_18 * X3_18
            k3_4 = a4_19 * X3_19
            k3_5 = a5_20 * X3_20
            k3_6 = a6_21 * X3_21
            k3_7 = a7_22 * X3_22
            k3_8 = a8_23 * X3_23
            k3_9 = a9_24 * X3_24
            k3_10 = a10_25 * X3_25
            k3_11 = a11_26 * X3_26
            k3_12 = a12_27 * X3_27
            k3_13 = a13_28 * X3_28
            k3_14 = a14_29 * X3_29
            k3_15 = a15_0 * X3_0 + a15_2 * X3_2 + a15_3 * X3_3 + a15_5 * X3_5 + a15_15 * X3_15 + a15_17 * X3_17 + a15_18 * X3_18 + a15_20 * X3_20
            k3_16 = a16_1 * X3_1 + a16_3 * X3_3 + a16_4 * X3_4 + a16_5 * X3_5 + a16_6 * X3_6 + a16_16 * X3_16 + a16_18 * X3_18 + a16_20 * X3_20
            k3_17 = a17_0 * X3_0 + a17_2 * X3_2 + a17_3 * X3_3 + a17_5 * X3_5 + a17_15 * X3_15 + a17_17 * X3_17 + a17_18 * X3_18 + a17_20 * X3_20
            k3_18 = a18_0 * X3_0 + a18_1 * X3_1 + a18_2 * X3_2 + a18_3 * X3_3 + a18_7 * X3_7 + a18_9 * X3_9 + a18_15 * X3_15 + a18_16 * X3_16 + a18_17 * X3_17 + a18_18 * X3_18 + a18_22 * X3_22 + a18_24 * X3_24
            k3_19 = a19_1 * X3_1 + a19_4 * X3_4 + a19_7 * X3_7 + a19_8 * X3_8 + a19_9 * X3_9 + a19_10 * X3_10 + a19_19 * X3_19 + a19_22 * X3_22 + a19_23 * X3_23 + a19_24 * X3_24 + a19_25 * X3_25
            k3_20 = a20_0 * X3_0 + a20_1 * X3_1 + a20_2 * X3_2 + a20_5 * X3_5 + a20_11 * X3_11 + a20_13 * X3_13 + a20_15 * X3_15 + a20_16 * X3_16 + a20_17 * X3_17 + a20_20 * X3_20 + a20_26 * X3_26 + a20_28 * X3_28
            k3_21 = a21_1 * X3_1 + a21_6 * X3_6 + a21_11 * X3_11 + a21_12 * X3_12 + a21_13 * X3_13 + a21_14 * X3_14 + a21_21 * X3_21 + a21_26 * X3_26 + a21_27 * X3_27 + a21_28 * X3_28 + a21_29 * X3_29
            k3_22 = a22_3 * X3_3 + a22_4 * X3_4 + a22_7 * X3_7 + a22_8 * X3_8 + a22_18 * X3_18 + a22_19 * X3_19 + a22_22 * X3_22
            k3_23 = a23_4 * X3_4 + a23_7 * X3_7 + a23_8 * X3_8 + a23_19 * X3_19 + a23_23 * X3_23 + b23_0 * uh_0
            k3_24 = a24_3 * X3_3 + a24_4 * X3_4 + a24_9 * X3_9 + a24_10 * X3_10 + a24_18 * X3_18 + a24_19 * X3_19 + a24_24 * X3_24
            k3_25 = a25_4 * X3_4 + a25_9 * X3_9 + a25_10 * X3_10 + a25_19 * X3_19 + a25_25 * X3_25 + b25_1 * uh_1
            k3_26 = a26_5 * X3_5 + a26_6 * X3_6 + a26_11 * X3_11 + a26_12 * X3_12 + a26_20 * X3_20 + a26_21 * X3_21 + a26_26 * X3_26
            k3_27 = a27_6 * X3_6 + a27_11 * X3_11 + a27_12 * X3_12 + a27_21 * X3_21 + a27_27 * X3_27 + b27_2 * uh_2
            k3_28 = a28_5 * X3_5 + a28_6 * X3_6 + a28_13 * X3_13 + a28_14 * X3_14 + a28_20 * X3_20 + a28_21 * X3_21 + a28_28 * X3_28
            k3_29 = a29_6 * X3_6 + a29_13 * X3_13 + a29_14 * X3_14 + a29_21 * X3_21 + a29_29 * X3_29 + b29_3 * uh_3
            X4_0 = x0 + h * k3_0
            X4_1 = x1 + h * k3_1
            X4_2 = x2 + h * k3_2
            X4_3 = x3 + h * k3_3
            X4_4 = x4 + h * k3_4
            X4_5 = x5 + h * k3_5
            X4_6 = x6 + h * k3_6
            X4_7 = x7 + h * k3_7
            X4_8 = x8 + h * k3_8
            X4_9 = x9 + h * k3_9
            X4_10 = x10 + h * k3_10
            X4_11 = x11 + h * k3_11
            X4_12 = x12 + h * k3_12
            X4_13 = x13 + h * k3_13
            X4_14 = x14 + h * k3_14
            X4_15 = x15 + h * k3_15
            X4_16 = x16 + h * k3_16
            X4_17 = x17 + h * k3_17
            X4_18 = x18 + h * k3_18
            X4_19 = x19 + h * k3_19
            X4_20 = x20 + h * k3_20
            X4_21 = x21 + h * k3_21
            X4_22 = x22 + h * k3_22
            X4_23 = x23 + h * k3_23
            X4_24 = x24 + h * k3_24
            X4_25 = x25 + h * k3_25
            X4_26 = x26 + h * k3_26
            X4_27 = x27 + h * k3_27
            X4_28 = x28 + h * k3_28
            X4_29 = x29 + h * k3_29
            k4_0 = a0_15 * X4_15
            k4_1 = a1_16 * X4_16
            k4_2 = a2_17 * X4_17
            k4_3 = a3_18 * X4_18
            k4_4 = a4_19 * X4_19
            k4_5 = a5_20 * X4_20
            k4_6 = a6_21 * X4_21
            k4_7 = a7_22 * X4_22
            k4_8 = a8_23 * X4_23
            k4_9 = a9_24 * X4_24
            k4_10 = a10_25 * X4_25
            k4_11 = a11_26 * X4_26
            k4_12 = a12_27 * X4_27
            k4_13 = a13_28 * X4_28
            k4_14 = a14_29 * X4_29
            k4_15 = a15_0 * X4_0 + a15_2 * X4_2 + a15_3 * X4_3 + a15_5 * X4_5 + a15_15 * X4_15 + a15_17 * X4_17 + a15_18 * X4_18 + a15_20 * X4_20
            k4_16 = a16_1 * X4_1 + a16_3 * X4_3 + a16_4 * X4_4 + a16_5 * X4_5 + a16_6 * X4_6 + a16_16 * X4_16 + a16_18 * X4_18 + a16_20 * X4_20
            k4_17 = a17_0 * X4_0 + a17_2 * X4_2 + a17_3 * X4_3 + a17_5 * X4_5 + a17_15 * X4_15 + a17_17 * X4_17 + a17_18 * X4_18 + a17_20 * X4_20
            k4_18 = a18_0 * X4_0 + a18_1 * X4_1 + a18_2 * X4_2 + a18_3 * X4_3 + a18_7 * X4_7 + a18_9 * X4_9 + a18_15 * X4_15 + a18_16 * X4_16 + a18_17 * X4_17 + a18_18 * X4_18 + a18_22 * X4_22 + a18_24 * X4_24
            k4_19 = a19_1 * X4_1 + a19_4 * X4_4 + a19_7 * X4_7 + a19_8 * X4_8 + a19_9 * X4_9 + a19_10 * X4_10 + a19_19 * X4_19 + a19_22 * X4_22 + a19_23 * X4_23 + a19_24 * X4_24 + a19_25 * X4_25
            k4_20 = a20_0 * X4_0 + a20_1 * X4_1 + a20_2 * X4_2 + a20_5 * X4_5 + a20_11 * X4_11 + a20_13 * X4_13 + a20_15 * X4_15 + a20_16 * X4_16 + a20_17 * X4_17 + a20_20 * X4_20 + a20_26 * X4_26 + a20_28 * X4_28
            k4_21 = a21_1 * X4_1 + a21_6 * X4_6 + a21_11 * X4_11 + a21_12 * X4_12 + a21_13 * X4_13 + a21_14 * X4_14 + a21_21 * X4_21 + a21_26 * X4_26 + a21_27 * X4_27 + a21_28 * X4_28 + a21_29 * X4_29
            k4_22 = a22_3 * X4_3 + a22_4 * X4_4 + a22_7 * X4_7 + a22_8 * X4_8 + a22_18 * X4_18 + a22_19 * X4_19 + a22_22 * X4_22
            k4_23 = a23_4 * X4_4 + a23_7 * X4_7 + a23_8 * X4_8 + a23_19 * X4_19 + a23_23 * X4_23 + b23_0 * u1_0
            k4_24 = a24_3 * X4_3 + a24_4 * X4_4 + a24_9 * X4_9 + a24_10 * X4_10 + a24_18 * X4_18 + a24_19 * X4_19 + a24_24 * X4_24
            k4_25 = a25_4 * X4_4 + a25_9 * X4_9 + a25_10 * X4_10 + a25_19 * X4_19 + a25_25 * X4_25 + b25_1 * u1_1
            k4_26 = a26_5 * X4_5 + a26_6 * X4_6 + a26_11 * X4_11 + a26_12 * X4_12 + a26_20 * X4_20 + a26_21 * X4_21 + a26_26 * X4_26
            k4_27 = a27_6 * X4_6 + a27_11 * X4_11 + a27_12 * X4_12 + a27_21 * X4_21 + a27_27 * X4_27 + b27_2 * u1_2
            k4_28 = a28_5 * X4_5 + a28_6 * X4_6 + a28_13 * X4_13 + a28_14 * X4_14 + a28_20 * X4_20 + a28_21 * X4_21 + a28_28 * X4_28
            k4_29 = a29_6 * X4_6 + a29_13 * X4_13 + a29_14 * X4_14 + a29_21 * X4_21 + a29_29 * X4_29 + b29_3 * u1_3
            xs[0, l] = x0 + h6 * (k1_0 + 2.0 * k2_0 + 2.0 * k3_0 + k4_0)
            xs[1, l] = x1 + h6 * (k1_1 + 2.0 * k2_1 + 2.0 * k3_1 + k4_1)
            xs[2, l] = x2 + h6 * (k1_2 + 2.0 * k2_2 + 2.0 * k3_2 + k4_2)
            xs[3, l] = x3 + h6 * (k1_3 + 2.0 * k2_3 + 2.0 * k3_3 + k4_3)
            xs[4, l] = x4 + h6 * (k1_4 + 2.0 * k2_4 + 2.0 * k3_4 + k4_4)
            xs[5, l] = x5 + h6 * (k1_5 + 2.0 * k2_5 + 2.0 * k3_5 + k4_5)
            xs[6, l] = x6 + h6 * (k1_6 + 2.0 * k2_6 + 2.0 * k3_6 + k4_6)
            xs[7, l] = x7 + h6 * (k1_7 + 2.0 * k2_7 + 2.0 * k3_7 + k4_7)
            xs[8, l] = x8 + h6 * (k1_8 + 2.0 * k2_8 + 2.0 * k3_8 + k4_8)
            xs[9, l] = x9 + h6 * (k1_9 + 2.0 * k2_9 + 2.0 * k3_9 + k4_9)
            xs[10, l] = x10 + h6 * (k1_10 + 2.0 * k2_10 + 2.0 * k3_10 + k4_10)
            xs[11, l] = x11 + h6 * (k1_11 + 2.0 * k2_11 + 2.0 * k3_11 + k4_11)
            xs[12, l] = x12 + h6 * (k1_12 + 2.0 * k2_12 + 2.0 * k3_12 + k4_12)
            xs[13, l] = x13 + h6 * (k1_13 + 2.0 * k2_13 + 2.0 * k3_13 + k4_13)
            xs[14, l] = x14 + h6 * (k1_14 + 2.0 * k2_14 + 2.0 * k3_14 + k4_14)
            xs[15, l] = x15 + h6 * (k1_15 + 2.0 * k2_15 + 2.0 * k3_15 + k4_15)
            xs[16, l] = x16 + h6 * (k1_16 + 2.0 * k2_16 + 2.0 * k3_16 + k4_16)
            xs[17, l] = x17 + h6 * (k1_17 + 2.0 * k2_17 + 2.0 * k3_17 + k4_17)
            xs[18, l] = x18 + h6 * (k1_18 + 2.0 * k2_18 + 2.0 * k3_18 + k4_18)
            xs[19, l] = x19 + h6 * (k1_19 + 2.0 * k2_19 + 2.0 * k3_19 + k4_19)
            xs[20, l] = x20 + h6 * (k1_20 + 2.0 * k2_20 + 2.0 * k3_20 + k4_20)
            xs[21, l] = x21 + h6 * (k1_21 + 2.0 * k2_21 + 2.0 * k3_21 + k4_21)
            xs[22, l] = x22 + h6 * (k1_22 + 2.0 * k2_22 + 2.0 * k3_22 + k4_22)
            xs[23, l] = x23 + h6 * (k1_23 + 2.0 * k2_23 + 2.0 * k3_23 + k4_23)
            xs[24, l] = x24 + h6 * (k1_24 + 2.0 * k2_24 + 2.0 * k3_24 + k4_24)
            xs[25, l] = x25 + h6 * (k1_25 + 2.0 * k2_25 + 2.0 * k3_25 + k4_25)
            xs[26, l] = x26 + h6 * (k1_26 + 2.0 * k2_26 + 2.0 * k3_26 + k4_26)
            xs[27, l] = x27 + h6 * (k1_27 + 2.0 * k2_27 + 2.0 * k3_27 + k4_27)
            xs[28, l] = x28 + h6 * (k1_28 + 2.0 * k2_28 + 2.0 * k3_28 + k4_28)
            xs[29, l] = x29 + h6 * (k1_29 + 2.0 * k2_29 + 2.0 * k3_29 + k4_29)
        if want_out:
            for i in range(ny):
                for l in range(LANES):
                    out[k, i, l0 + l] = ys[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]; vmax[1, l0 + l] = vm1[l]
    for i in range(30):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(ny):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]


@njit(**_PJIT)
def vx_rk4_coach_y32_no_yaw_dampers(x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v):
    """Classical RK4 steps of x' = a x + b u for a vehicle of 30 states and 4 inputs, on the structural
    non-zeros of a and b (PATTERNS['coach_y32_no_yaw_dampers']); u[j] read at rows 2k, 2k + 1, 2k + 2 plus offs[j];
    y = c x + d u(t_k) (c, d padded to a multiple of 3 rows)."""
    for blk in prange(x.shape[1] // LANES):
        _vx_rk4_coach_y32_no_yaw_dampers_block(np.int64(blk), x, eta, offs, n_steps, a, b, c, d, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, wy, wyd, wpsi, inv_v)


# ------------------------------------------------------------------------------
# the profiles' contact table on every wheelset (issue 25): RK4, one kernel per creep law and structure
# ------------------------------------------------------------------------------
#: tag -> (vehicle, n states, K wheelsets, wheelset (lateral, yaw) coordinates, n_q) of the table kernels.
TABLE_STRUCTURES = {'y32_bogie': ('y32-bogie', 12, 2, ((2, 3), (4, 5)), 6)}
#: tag -> the structural non-zeros of the suspension's first-order matrix the table kernels multiply.
TABLE_PATTERNS = {'y32_bogie': ((0, 6), (1, 7), (2, 8), (3, 9), (4, 10), (5, 11), (6, 0), (6, 2), (6, 4), (6, 6), (6, 8), (6, 10), (7, 1), (7, 2), (7, 3), (7, 4), (7, 5), (7, 7), (7, 8), (7, 9), (7, 10), (7, 11), (8, 0), (8, 1), (8, 2), (8, 6), (8, 7), (8, 8), (9, 1), (9, 3), (9, 7), (9, 9), (10, 0), (10, 1), (10, 4), (10, 6), (10, 7), (10, 10), (11, 1), (11, 5), (11, 7), (11, 11))}
#: creep-law suffix -> simulator.model.contact.CREEP_LAWS code.
TABLE_LAWS = {'linear': 0, 'vj': 1, 'polach': 2}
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
            tb[4 * j + 3, l] = tab[i, 3] + f * tab[i, 7]


@njit(**_JIT)
def _vx_table_rk4_linear_y32_bogie_block(blk, x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """One block of LANES lanes of :func:`vx_table_rk4_linear_y32_bogie`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    xs = np.empty((12, LANES))
    st = np.empty((12, LANES))
    acc = np.empty((12, LANES))
    zs = np.empty((28, LANES))
    u = np.empty((2, LANES))
    uh = np.empty((2, LANES))
    u1 = np.empty((2, LANES))
    dd = np.empty((2, LANES))
    tb = np.empty((8, LANES))
    y = np.empty(LANES)
    sq = np.empty((ny, LANES))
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
    a0_6 = a[0, 6]
    a1_7 = a[1, 7]
    a2_8 = a[2, 8]
    a3_9 = a[3, 9]
    a4_10 = a[4, 10]
    a5_11 = a[5, 11]
    a6_0 = a[6, 0]; a6_2 = a[6, 2]; a6_4 = a[6, 4]; a6_6 = a[6, 6]; a6_8 = a[6, 8]; a6_10 = a[6, 10]
    a7_1 = a[7, 1]; a7_2 = a[7, 2]; a7_3 = a[7, 3]; a7_4 = a[7, 4]; a7_5 = a[7, 5]; a7_7 = a[7, 7]; a7_8 = a[7, 8]; a7_9 = a[7, 9]; a7_10 = a[7, 10]; a7_11 = a[7, 11]
    a8_0 = a[8, 0]; a8_1 = a[8, 1]; a8_2 = a[8, 2]; a8_6 = a[8, 6]; a8_7 = a[8, 7]; a8_8 = a[8, 8]
    a9_1 = a[9, 1]; a9_3 = a[9, 3]; a9_7 = a[9, 7]; a9_9 = a[9, 9]
    a10_0 = a[10, 0]; a10_1 = a[10, 1]; a10_4 = a[10, 4]; a10_6 = a[10, 6]; a10_7 = a[10, 7]; a10_10 = a[10, 10]
    a11_1 = a[11, 1]; a11_5 = a[11, 5]; a11_7 = a[11, 7]; a11_11 = a[11, 11]
    f0 = cw[0, 0]; e0 = cw[0, 1]; us0 = cw[0, 3]; im0 = cw[0, 6]; ii0 = cw[0, 7]; q0 = cw[0, 8]; ir0 = cw[0, 9]
    f1 = cw[1, 0]; e1 = cw[1, 1]; us1 = cw[1, 3]; im1 = cw[1, 6]; ii1 = cw[1, 7]; q1 = cw[1, 8]; ir1 = cw[1, 9]
    iv = inv_v
    top = tab.shape[0] - 1.0; kmax = tab.shape[0] - 2
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        _read_inputs(u, eta, offs, 2 * k, l0)
        _read_inputs(uh, eta, offs, 2 * k + 1, l0)
        _read_inputs(u1, eta, offs, 2 * k + 2, l0)
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        if want_vmax:
            for l in range(LANES):
                dv = abs(xs[2, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[8, l]) * inv_v - (xs[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[4, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[10, l]) * inv_v - (xs[5, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            dd[0, l] = xs[2, l] - u[0, l]; dd[1, l] = xs[4, l] - u[1, l]
        # stage 1: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            chs0 = 2.0
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            chs1 = 2.0
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            zs[0, l] = x0
            zs[1, l] = x1
            zs[2, l] = x2
            zs[3, l] = x3
            zs[4, l] = x4
            zs[5, l] = x5
            zs[6, l] = x6
            zs[7, l] = x7
            zs[8, l] = x8
            zs[9, l] = x9
            zs[10, l] = x10
            zs[11, l] = x11
            zs[12, l] = u[0, l]
            zs[13, l] = u[1, l]
            zs[14, l] = k0
            zs[15, l] = k1
            zs[16, l] = k2
            zs[17, l] = k3
            zs[18, l] = k4
            zs[19, l] = k5
            zs[20, l] = k6
            zs[21, l] = k7
            zs[22, l] = k8
            zs[23, l] = k9
            zs[24, l] = k10
            zs[25, l] = k11
            zs[26, l] = lat0
            zs[27, l] = lat1
            acc[0, l] = k0
            acc[1, l] = k1
            acc[2, l] = k2
            acc[3, l] = k3
            acc[4, l] = k4
            acc[5, l] = k5
            acc[6, l] = k6
            acc[7, l] = k7
            acc[8, l] = k8
            acc[9, l] = k9
            acc[10, l] = k10
            acc[11, l] = k11
            st[0, l] = x0 + h2 * k0
            st[1, l] = x1 + h2 * k1
            st[2, l] = x2 + h2 * k2
            st[3, l] = x3 + h2 * k3
            st[4, l] = x4 + h2 * k4
            st[5, l] = x5 + h2 * k5
            st[6, l] = x6 + h2 * k6
            st[7, l] = x7 + h2 * k7
            st[8, l] = x8 + h2 * k8
            st[9, l] = x9 + h2 * k9
            st[10, l] = x10 + h2 * k10
            st[11, l] = x11 + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        for i in range(ny):
            for l in range(LANES):
                y[l] = 0.0
            for j in range(28):
                c = r[i, j]
                if c != 0.0:
                    for l in range(LANES):
                        y[l] += c * zs[j, l]
            for l in range(LANES):
                sq[i, l] += y[l] * y[l]
            if want_out:
                for l in range(LANES):
                    out[k, i, l0 + l] = y[l]
        # stage 2: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            chs0 = 2.0
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            chs1 = 2.0
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h2 * k0
            st[1, l] = xs[1, l] + h2 * k1
            st[2, l] = xs[2, l] + h2 * k2
            st[3, l] = xs[3, l] + h2 * k3
            st[4, l] = xs[4, l] + h2 * k4
            st[5, l] = xs[5, l] + h2 * k5
            st[6, l] = xs[6, l] + h2 * k6
            st[7, l] = xs[7, l] + h2 * k7
            st[8, l] = xs[8, l] + h2 * k8
            st[9, l] = xs[9, l] + h2 * k9
            st[10, l] = xs[10, l] + h2 * k10
            st[11, l] = xs[11, l] + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        # stage 3: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            chs0 = 2.0
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            chs1 = 2.0
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h * k0
            st[1, l] = xs[1, l] + h * k1
            st[2, l] = xs[2, l] + h * k2
            st[3, l] = xs[3, l] + h * k3
            st[4, l] = xs[4, l] + h * k4
            st[5, l] = xs[5, l] + h * k5
            st[6, l] = xs[6, l] + h * k6
            st[7, l] = xs[7, l] + h * k7
            st[8, l] = xs[8, l] + h * k8
            st[9, l] = xs[9, l] + h * k9
            st[10, l] = xs[10, l] + h * k10
            st[11, l] = xs[11, l] + h * k11
            dd[0, l] = st[2, l] - u1[0, l]; dd[1, l] = st[4, l] - u1[1, l]
        # stage 4: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            chs0 = 2.0
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            chs1 = 2.0
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            xs[0, l] += h6 * (acc[0, l] + k0)
            xs[1, l] += h6 * (acc[1, l] + k1)
            xs[2, l] += h6 * (acc[2, l] + k2)
            xs[3, l] += h6 * (acc[3, l] + k3)
            xs[4, l] += h6 * (acc[4, l] + k4)
            xs[5, l] += h6 * (acc[5, l] + k5)
            xs[6, l] += h6 * (acc[6, l] + k6)
            xs[7, l] += h6 * (acc[7, l] + k7)
            xs[8, l] += h6 * (acc[8, l] + k8)
            xs[9, l] += h6 * (acc[9, l] + k9)
            xs[10, l] += h6 * (acc[10, l] + k10)
            xs[11, l] += h6 * (acc[11, l] + k11)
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
def vx_table_rk4_linear_y32_bogie(x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """Classical RK4 steps of a vehicle of 12 states and 2 wheelsets, the contact table on every
    wheelset, creep law 'linear' (TABLE_STRUCTURES['y32_bogie']): the lines of
    :func:`simulator.engine._generic_kernels.nonlinear_rk4_chunk` on its table's path, on the
    structural non-zeros of the suspension's first-order matrix ``a``; ``tab`` (n, 8) the table's
    four columns (TABLE_COLUMNS) at its nodes and their forward differences. Outputs y = r z."""
    for blk in prange(x.shape[1] // LANES):
        _vx_table_rk4_linear_y32_bogie_block(np.int64(blk), x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h)


@njit(**_JIT)
def _vx_table_rk4_vj_y32_bogie_block(blk, x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """One block of LANES lanes of :func:`vx_table_rk4_vj_y32_bogie`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    xs = np.empty((12, LANES))
    st = np.empty((12, LANES))
    acc = np.empty((12, LANES))
    zs = np.empty((28, LANES))
    u = np.empty((2, LANES))
    uh = np.empty((2, LANES))
    u1 = np.empty((2, LANES))
    dd = np.empty((2, LANES))
    tb = np.empty((8, LANES))
    y = np.empty(LANES)
    sq = np.empty((ny, LANES))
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
    a0_6 = a[0, 6]
    a1_7 = a[1, 7]
    a2_8 = a[2, 8]
    a3_9 = a[3, 9]
    a4_10 = a[4, 10]
    a5_11 = a[5, 11]
    a6_0 = a[6, 0]; a6_2 = a[6, 2]; a6_4 = a[6, 4]; a6_6 = a[6, 6]; a6_8 = a[6, 8]; a6_10 = a[6, 10]
    a7_1 = a[7, 1]; a7_2 = a[7, 2]; a7_3 = a[7, 3]; a7_4 = a[7, 4]; a7_5 = a[7, 5]; a7_7 = a[7, 7]; a7_8 = a[7, 8]; a7_9 = a[7, 9]; a7_10 = a[7, 10]; a7_11 = a[7, 11]
    a8_0 = a[8, 0]; a8_1 = a[8, 1]; a8_2 = a[8, 2]; a8_6 = a[8, 6]; a8_7 = a[8, 7]; a8_8 = a[8, 8]
    a9_1 = a[9, 1]; a9_3 = a[9, 3]; a9_7 = a[9, 7]; a9_9 = a[9, 9]
    a10_0 = a[10, 0]; a10_1 = a[10, 1]; a10_4 = a[10, 4]; a10_6 = a[10, 6]; a10_7 = a[10, 7]; a10_10 = a[10, 10]
    a11_1 = a[11, 1]; a11_5 = a[11, 5]; a11_7 = a[11, 7]; a11_11 = a[11, 11]
    f0 = cw[0, 0]; e0 = cw[0, 1]; us0 = cw[0, 3]; im0 = cw[0, 6]; ii0 = cw[0, 7]; q0 = cw[0, 8]; ir0 = cw[0, 9]
    f1 = cw[1, 0]; e1 = cw[1, 1]; us1 = cw[1, 3]; im1 = cw[1, 6]; ii1 = cw[1, 7]; q1 = cw[1, 8]; ir1 = cw[1, 9]
    iv = inv_v
    top = tab.shape[0] - 1.0; kmax = tab.shape[0] - 2
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        _read_inputs(u, eta, offs, 2 * k, l0)
        _read_inputs(uh, eta, offs, 2 * k + 1, l0)
        _read_inputs(u1, eta, offs, 2 * k + 2, l0)
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        if want_vmax:
            for l in range(LANES):
                dv = abs(xs[2, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[8, l]) * inv_v - (xs[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[4, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[10, l]) * inv_v - (xs[5, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            dd[0, l] = xs[2, l] - u[0, l]; dd[1, l] = xs[4, l] - u[1, l]
        # stage 1: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            ccl0 = cUl0 < 3.0 * csl0
            cNl0 = csl0 * csl0 - cUl0 * csl0 * THIRD + cUl0 * cUl0 * NINTH_THIRD if ccl0 else csl0
            cDl0 = csl0 * csl0 if ccl0 else cUl0
            ccr0 = cUr0 < 3.0 * csr0
            cNr0 = csr0 * csr0 - cUr0 * csr0 * THIRD + cUr0 * cUr0 * NINTH_THIRD if ccr0 else csr0
            cDr0 = csr0 * csr0 if ccr0 else cUr0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            ccl1 = cUl1 < 3.0 * csl1
            cNl1 = csl1 * csl1 - cUl1 * csl1 * THIRD + cUl1 * cUl1 * NINTH_THIRD if ccl1 else csl1
            cDl1 = csl1 * csl1 if ccl1 else cUl1
            ccr1 = cUr1 < 3.0 * csr1
            cNr1 = csr1 * csr1 - cUr1 * csr1 * THIRD + cUr1 * cUr1 * NINTH_THIRD if ccr1 else csr1
            cDr1 = csr1 * csr1 if ccr1 else cUr1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            zs[0, l] = x0
            zs[1, l] = x1
            zs[2, l] = x2
            zs[3, l] = x3
            zs[4, l] = x4
            zs[5, l] = x5
            zs[6, l] = x6
            zs[7, l] = x7
            zs[8, l] = x8
            zs[9, l] = x9
            zs[10, l] = x10
            zs[11, l] = x11
            zs[12, l] = u[0, l]
            zs[13, l] = u[1, l]
            zs[14, l] = k0
            zs[15, l] = k1
            zs[16, l] = k2
            zs[17, l] = k3
            zs[18, l] = k4
            zs[19, l] = k5
            zs[20, l] = k6
            zs[21, l] = k7
            zs[22, l] = k8
            zs[23, l] = k9
            zs[24, l] = k10
            zs[25, l] = k11
            zs[26, l] = lat0
            zs[27, l] = lat1
            acc[0, l] = k0
            acc[1, l] = k1
            acc[2, l] = k2
            acc[3, l] = k3
            acc[4, l] = k4
            acc[5, l] = k5
            acc[6, l] = k6
            acc[7, l] = k7
            acc[8, l] = k8
            acc[9, l] = k9
            acc[10, l] = k10
            acc[11, l] = k11
            st[0, l] = x0 + h2 * k0
            st[1, l] = x1 + h2 * k1
            st[2, l] = x2 + h2 * k2
            st[3, l] = x3 + h2 * k3
            st[4, l] = x4 + h2 * k4
            st[5, l] = x5 + h2 * k5
            st[6, l] = x6 + h2 * k6
            st[7, l] = x7 + h2 * k7
            st[8, l] = x8 + h2 * k8
            st[9, l] = x9 + h2 * k9
            st[10, l] = x10 + h2 * k10
            st[11, l] = x11 + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        for i in range(ny):
            for l in range(LANES):
                y[l] = 0.0
            for j in range(28):
                c = r[i, j]
                if c != 0.0:
                    for l in range(LANES):
                        y[l] += c * zs[j, l]
            for l in range(LANES):
                sq[i, l] += y[l] * y[l]
            if want_out:
                for l in range(LANES):
                    out[k, i, l0 + l] = y[l]
        # stage 2: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            ccl0 = cUl0 < 3.0 * csl0
            cNl0 = csl0 * csl0 - cUl0 * csl0 * THIRD + cUl0 * cUl0 * NINTH_THIRD if ccl0 else csl0
            cDl0 = csl0 * csl0 if ccl0 else cUl0
            ccr0 = cUr0 < 3.0 * csr0
            cNr0 = csr0 * csr0 - cUr0 * csr0 * THIRD + cUr0 * cUr0 * NINTH_THIRD if ccr0 else csr0
            cDr0 = csr0 * csr0 if ccr0 else cUr0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            ccl1 = cUl1 < 3.0 * csl1
            cNl1 = csl1 * csl1 - cUl1 * csl1 * THIRD + cUl1 * cUl1 * NINTH_THIRD if ccl1 else csl1
            cDl1 = csl1 * csl1 if ccl1 else cUl1
            ccr1 = cUr1 < 3.0 * csr1
            cNr1 = csr1 * csr1 - cUr1 * csr1 * THIRD + cUr1 * cUr1 * NINTH_THIRD if ccr1 else csr1
            cDr1 = csr1 * csr1 if ccr1 else cUr1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h2 * k0
            st[1, l] = xs[1, l] + h2 * k1
            st[2, l] = xs[2, l] + h2 * k2
            st[3, l] = xs[3, l] + h2 * k3
            st[4, l] = xs[4, l] + h2 * k4
            st[5, l] = xs[5, l] + h2 * k5
            st[6, l] = xs[6, l] + h2 * k6
            st[7, l] = xs[7, l] + h2 * k7
            st[8, l] = xs[8, l] + h2 * k8
            st[9, l] = xs[9, l] + h2 * k9
            st[10, l] = xs[10, l] + h2 * k10
            st[11, l] = xs[11, l] + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        # stage 3: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            ccl0 = cUl0 < 3.0 * csl0
            cNl0 = csl0 * csl0 - cUl0 * csl0 * THIRD + cUl0 * cUl0 * NINTH_THIRD if ccl0 else csl0
            cDl0 = csl0 * csl0 if ccl0 else cUl0
            ccr0 = cUr0 < 3.0 * csr0
            cNr0 = csr0 * csr0 - cUr0 * csr0 * THIRD + cUr0 * cUr0 * NINTH_THIRD if ccr0 else csr0
            cDr0 = csr0 * csr0 if ccr0 else cUr0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            ccl1 = cUl1 < 3.0 * csl1
            cNl1 = csl1 * csl1 - cUl1 * csl1 * THIRD + cUl1 * cUl1 * NINTH_THIRD if ccl1 else csl1
            cDl1 = csl1 * csl1 if ccl1 else cUl1
            ccr1 = cUr1 < 3.0 * csr1
            cNr1 = csr1 * csr1 - cUr1 * csr1 * THIRD + cUr1 * cUr1 * NINTH_THIRD if ccr1 else csr1
            cDr1 = csr1 * csr1 if ccr1 else cUr1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h * k0
            st[1, l] = xs[1, l] + h * k1
            st[2, l] = xs[2, l] + h * k2
            st[3, l] = xs[3, l] + h * k3
            st[4, l] = xs[4, l] + h * k4
            st[5, l] = xs[5, l] + h * k5
            st[6, l] = xs[6, l] + h * k6
            st[7, l] = xs[7, l] + h * k7
            st[8, l] = xs[8, l] + h * k8
            st[9, l] = xs[9, l] + h * k9
            st[10, l] = xs[10, l] + h * k10
            st[11, l] = xs[11, l] + h * k11
            dd[0, l] = st[2, l] - u1[0, l]; dd[1, l] = st[4, l] - u1[1, l]
        # stage 4: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            ccl0 = cUl0 < 3.0 * csl0
            cNl0 = csl0 * csl0 - cUl0 * csl0 * THIRD + cUl0 * cUl0 * NINTH_THIRD if ccl0 else csl0
            cDl0 = csl0 * csl0 if ccl0 else cUl0
            ccr0 = cUr0 < 3.0 * csr0
            cNr0 = csr0 * csr0 - cUr0 * csr0 * THIRD + cUr0 * cUr0 * NINTH_THIRD if ccr0 else csr0
            cDr0 = csr0 * csr0 if ccr0 else cUr0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            ccl1 = cUl1 < 3.0 * csl1
            cNl1 = csl1 * csl1 - cUl1 * csl1 * THIRD + cUl1 * cUl1 * NINTH_THIRD if ccl1 else csl1
            cDl1 = csl1 * csl1 if ccl1 else cUl1
            ccr1 = cUr1 < 3.0 * csr1
            cNr1 = csr1 * csr1 - cUr1 * csr1 * THIRD + cUr1 * cUr1 * NINTH_THIRD if ccr1 else csr1
            cDr1 = csr1 * csr1 if ccr1 else cUr1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            xs[0, l] += h6 * (acc[0, l] + k0)
            xs[1, l] += h6 * (acc[1, l] + k1)
            xs[2, l] += h6 * (acc[2, l] + k2)
            xs[3, l] += h6 * (acc[3, l] + k3)
            xs[4, l] += h6 * (acc[4, l] + k4)
            xs[5, l] += h6 * (acc[5, l] + k5)
            xs[6, l] += h6 * (acc[6, l] + k6)
            xs[7, l] += h6 * (acc[7, l] + k7)
            xs[8, l] += h6 * (acc[8, l] + k8)
            xs[9, l] += h6 * (acc[9, l] + k9)
            xs[10, l] += h6 * (acc[10, l] + k10)
            xs[11, l] += h6 * (acc[11, l] + k11)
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
def vx_table_rk4_vj_y32_bogie(x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """Classical RK4 steps of a vehicle of 12 states and 2 wheelsets, the contact table on every
    wheelset, creep law 'vj' (TABLE_STRUCTURES['y32_bogie']): the lines of
    :func:`simulator.engine._generic_kernels.nonlinear_rk4_chunk` on its table's path, on the
    structural non-zeros of the suspension's first-order matrix ``a``; ``tab`` (n, 8) the table's
    four columns (TABLE_COLUMNS) at its nodes and their forward differences. Outputs y = r z."""
    for blk in prange(x.shape[1] // LANES):
        _vx_table_rk4_vj_y32_bogie_block(np.int64(blk), x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h)


@njit(**_JIT)
def _vx_table_rk4_polach_y32_bogie_block(blk, x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """One block of LANES lanes of :func:`vx_table_rk4_polach_y32_bogie`."""
    l0 = blk * LANES
    ny = sumsq.shape[0]
    xs = np.empty((12, LANES))
    st = np.empty((12, LANES))
    acc = np.empty((12, LANES))
    zs = np.empty((28, LANES))
    u = np.empty((2, LANES))
    uh = np.empty((2, LANES))
    u1 = np.empty((2, LANES))
    dd = np.empty((2, LANES))
    tb = np.empty((8, LANES))
    y = np.empty(LANES)
    sq = np.empty((ny, LANES))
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
    a0_6 = a[0, 6]
    a1_7 = a[1, 7]
    a2_8 = a[2, 8]
    a3_9 = a[3, 9]
    a4_10 = a[4, 10]
    a5_11 = a[5, 11]
    a6_0 = a[6, 0]; a6_2 = a[6, 2]; a6_4 = a[6, 4]; a6_6 = a[6, 6]; a6_8 = a[6, 8]; a6_10 = a[6, 10]
    a7_1 = a[7, 1]; a7_2 = a[7, 2]; a7_3 = a[7, 3]; a7_4 = a[7, 4]; a7_5 = a[7, 5]; a7_7 = a[7, 7]; a7_8 = a[7, 8]; a7_9 = a[7, 9]; a7_10 = a[7, 10]; a7_11 = a[7, 11]
    a8_0 = a[8, 0]; a8_1 = a[8, 1]; a8_2 = a[8, 2]; a8_6 = a[8, 6]; a8_7 = a[8, 7]; a8_8 = a[8, 8]
    a9_1 = a[9, 1]; a9_3 = a[9, 3]; a9_7 = a[9, 7]; a9_9 = a[9, 9]
    a10_0 = a[10, 0]; a10_1 = a[10, 1]; a10_4 = a[10, 4]; a10_6 = a[10, 6]; a10_7 = a[10, 7]; a10_10 = a[10, 10]
    a11_1 = a[11, 1]; a11_5 = a[11, 5]; a11_7 = a[11, 7]; a11_11 = a[11, 11]
    f0 = cw[0, 0]; e0 = cw[0, 1]; us0 = cw[0, 3]; im0 = cw[0, 6]; ii0 = cw[0, 7]; q0 = cw[0, 8]; ir0 = cw[0, 9]
    f1 = cw[1, 0]; e1 = cw[1, 1]; us1 = cw[1, 3]; im1 = cw[1, 6]; ii1 = cw[1, 7]; q1 = cw[1, 8]; ir1 = cw[1, 9]
    kza = QUARTER_PI * k_a; kzs = QUARTER_PI * k_s; hka = 0.5 * k_a; hks = 0.5 * k_s
    iv = inv_v
    top = tab.shape[0] - 1.0; kmax = tab.shape[0] - 2
    h = dt; h2 = 0.5 * dt; h6 = dt / 6.0
    for k in range(n_steps):
        _read_inputs(u, eta, offs, 2 * k, l0)
        _read_inputs(uh, eta, offs, 2 * k + 1, l0)
        _read_inputs(u1, eta, offs, 2 * k + 2, l0)
        if want_states:
            for i in range(12):
                for l in range(LANES):
                    states[k, i, l0 + l] = xs[i, l]
        if want_vmax:
            for l in range(LANES):
                dv = abs(xs[2, l] - u[0, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[8, l]) * inv_v - (xs[3, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
                dv = abs(xs[4, l] - u[1, l])
                vm0[l] = dv if dv > vm0[l] else vm0[l]
                dv = abs((xs[10, l]) * inv_v - (xs[5, l]))
                vm1[l] = dv if dv > vm1[l] else vm1[l]
        for l in range(LANES):
            dd[0, l] = xs[2, l] - u[0, l]; dd[1, l] = xs[4, l] - u[1, l]
        # stage 1: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = xs[0, l]; x1 = xs[1, l]; x2 = xs[2, l]; x3 = xs[3, l]; x4 = xs[4, l]; x5 = xs[5, l]; x6 = xs[6, l]; x7 = xs[7, l]; x8 = xs[8, l]; x9 = xs[9, l]; x10 = xs[10, l]; x11 = xs[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            cis0 = 1.0 / (csl0 * csr0)
            cul0 = cUl0 * csr0 * cis0; cur0 = cUr0 * csl0 * cis0
            cza_l0 = kza * cul0; czs_l0 = kzs * cul0
            cbig_l0 = czs_l0 > T3P8; cmid_l0 = czs_l0 > TP8
            cn_l0 = -1.0 if cbig_l0 else ((czs_l0 - 1.0) if cmid_l0 else czs_l0)
            cd_l0 = czs_l0 if cbig_l0 else ((czs_l0 + 1.0) if cmid_l0 else 1.0)
            cy0_l0 = PIO2 if cbig_l0 else (PIO4 if cmid_l0 else 0.0)
            cn1_l0 = cn_l0 if cmid_l0 else 1.0; cz1_l0 = czs_l0 if cmid_l0 else 1.0
            ct_l0 = cn_l0 * cn_l0; cs_l0 = cd_l0 * cd_l0
            ct2_l0 = ct_l0 * ct_l0; cs2_l0 = cs_l0 * cs_l0
            cpp_l0 = (ATAN_P0 * cs_l0 + ATAN_P1 * ct_l0) * cs2_l0 + (ATAN_P2 * cs_l0 + ATAN_P3 * ct_l0) * ct2_l0
            cqq_l0 = ((cs_l0 + ATAN_Q1 * ct_l0) * cs2_l0 + (ATAN_Q2 * cs_l0 + ATAN_Q3 * ct_l0) * ct2_l0) * cs_l0
            can_l0 = cy0_l0 * cd_l0 * cqq_l0 + cn1_l0 * (cqq_l0 + ct_l0 * cpp_l0)
            cad_l0 = cd_l0 * cqq_l0 * cz1_l0
            c1z_l0 = 1.0 + cza_l0 * cza_l0
            cNl0 = hka * cad_l0 + hks * can_l0 * c1z_l0; cDl0 = c1z_l0 * cad_l0
            cza_r0 = kza * cur0; czs_r0 = kzs * cur0
            cbig_r0 = czs_r0 > T3P8; cmid_r0 = czs_r0 > TP8
            cn_r0 = -1.0 if cbig_r0 else ((czs_r0 - 1.0) if cmid_r0 else czs_r0)
            cd_r0 = czs_r0 if cbig_r0 else ((czs_r0 + 1.0) if cmid_r0 else 1.0)
            cy0_r0 = PIO2 if cbig_r0 else (PIO4 if cmid_r0 else 0.0)
            cn1_r0 = cn_r0 if cmid_r0 else 1.0; cz1_r0 = czs_r0 if cmid_r0 else 1.0
            ct_r0 = cn_r0 * cn_r0; cs_r0 = cd_r0 * cd_r0
            ct2_r0 = ct_r0 * ct_r0; cs2_r0 = cs_r0 * cs_r0
            cpp_r0 = (ATAN_P0 * cs_r0 + ATAN_P1 * ct_r0) * cs2_r0 + (ATAN_P2 * cs_r0 + ATAN_P3 * ct_r0) * ct2_r0
            cqq_r0 = ((cs_r0 + ATAN_Q1 * ct_r0) * cs2_r0 + (ATAN_Q2 * cs_r0 + ATAN_Q3 * ct_r0) * ct2_r0) * cs_r0
            can_r0 = cy0_r0 * cd_r0 * cqq_r0 + cn1_r0 * (cqq_r0 + ct_r0 * cpp_r0)
            cad_r0 = cd_r0 * cqq_r0 * cz1_r0
            c1z_r0 = 1.0 + cza_r0 * cza_r0
            cNr0 = hka * cad_r0 + hks * can_r0 * c1z_r0; cDr0 = c1z_r0 * cad_r0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            cis1 = 1.0 / (csl1 * csr1)
            cul1 = cUl1 * csr1 * cis1; cur1 = cUr1 * csl1 * cis1
            cza_l1 = kza * cul1; czs_l1 = kzs * cul1
            cbig_l1 = czs_l1 > T3P8; cmid_l1 = czs_l1 > TP8
            cn_l1 = -1.0 if cbig_l1 else ((czs_l1 - 1.0) if cmid_l1 else czs_l1)
            cd_l1 = czs_l1 if cbig_l1 else ((czs_l1 + 1.0) if cmid_l1 else 1.0)
            cy0_l1 = PIO2 if cbig_l1 else (PIO4 if cmid_l1 else 0.0)
            cn1_l1 = cn_l1 if cmid_l1 else 1.0; cz1_l1 = czs_l1 if cmid_l1 else 1.0
            ct_l1 = cn_l1 * cn_l1; cs_l1 = cd_l1 * cd_l1
            ct2_l1 = ct_l1 * ct_l1; cs2_l1 = cs_l1 * cs_l1
            cpp_l1 = (ATAN_P0 * cs_l1 + ATAN_P1 * ct_l1) * cs2_l1 + (ATAN_P2 * cs_l1 + ATAN_P3 * ct_l1) * ct2_l1
            cqq_l1 = ((cs_l1 + ATAN_Q1 * ct_l1) * cs2_l1 + (ATAN_Q2 * cs_l1 + ATAN_Q3 * ct_l1) * ct2_l1) * cs_l1
            can_l1 = cy0_l1 * cd_l1 * cqq_l1 + cn1_l1 * (cqq_l1 + ct_l1 * cpp_l1)
            cad_l1 = cd_l1 * cqq_l1 * cz1_l1
            c1z_l1 = 1.0 + cza_l1 * cza_l1
            cNl1 = hka * cad_l1 + hks * can_l1 * c1z_l1; cDl1 = c1z_l1 * cad_l1
            cza_r1 = kza * cur1; czs_r1 = kzs * cur1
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
            cNr1 = hka * cad_r1 + hks * can_r1 * c1z_r1; cDr1 = c1z_r1 * cad_r1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            zs[0, l] = x0
            zs[1, l] = x1
            zs[2, l] = x2
            zs[3, l] = x3
            zs[4, l] = x4
            zs[5, l] = x5
            zs[6, l] = x6
            zs[7, l] = x7
            zs[8, l] = x8
            zs[9, l] = x9
            zs[10, l] = x10
            zs[11, l] = x11
            zs[12, l] = u[0, l]
            zs[13, l] = u[1, l]
            zs[14, l] = k0
            zs[15, l] = k1
            zs[16, l] = k2
            zs[17, l] = k3
            zs[18, l] = k4
            zs[19, l] = k5
            zs[20, l] = k6
            zs[21, l] = k7
            zs[22, l] = k8
            zs[23, l] = k9
            zs[24, l] = k10
            zs[25, l] = k11
            zs[26, l] = lat0
            zs[27, l] = lat1
            acc[0, l] = k0
            acc[1, l] = k1
            acc[2, l] = k2
            acc[3, l] = k3
            acc[4, l] = k4
            acc[5, l] = k5
            acc[6, l] = k6
            acc[7, l] = k7
            acc[8, l] = k8
            acc[9, l] = k9
            acc[10, l] = k10
            acc[11, l] = k11
            st[0, l] = x0 + h2 * k0
            st[1, l] = x1 + h2 * k1
            st[2, l] = x2 + h2 * k2
            st[3, l] = x3 + h2 * k3
            st[4, l] = x4 + h2 * k4
            st[5, l] = x5 + h2 * k5
            st[6, l] = x6 + h2 * k6
            st[7, l] = x7 + h2 * k7
            st[8, l] = x8 + h2 * k8
            st[9, l] = x9 + h2 * k9
            st[10, l] = x10 + h2 * k10
            st[11, l] = x11 + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        for i in range(ny):
            for l in range(LANES):
                y[l] = 0.0
            for j in range(28):
                c = r[i, j]
                if c != 0.0:
                    for l in range(LANES):
                        y[l] += c * zs[j, l]
            for l in range(LANES):
                sq[i, l] += y[l] * y[l]
            if want_out:
                for l in range(LANES):
                    out[k, i, l0 + l] = y[l]
        # stage 2: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            cis0 = 1.0 / (csl0 * csr0)
            cul0 = cUl0 * csr0 * cis0; cur0 = cUr0 * csl0 * cis0
            cza_l0 = kza * cul0; czs_l0 = kzs * cul0
            cbig_l0 = czs_l0 > T3P8; cmid_l0 = czs_l0 > TP8
            cn_l0 = -1.0 if cbig_l0 else ((czs_l0 - 1.0) if cmid_l0 else czs_l0)
            cd_l0 = czs_l0 if cbig_l0 else ((czs_l0 + 1.0) if cmid_l0 else 1.0)
            cy0_l0 = PIO2 if cbig_l0 else (PIO4 if cmid_l0 else 0.0)
            cn1_l0 = cn_l0 if cmid_l0 else 1.0; cz1_l0 = czs_l0 if cmid_l0 else 1.0
            ct_l0 = cn_l0 * cn_l0; cs_l0 = cd_l0 * cd_l0
            ct2_l0 = ct_l0 * ct_l0; cs2_l0 = cs_l0 * cs_l0
            cpp_l0 = (ATAN_P0 * cs_l0 + ATAN_P1 * ct_l0) * cs2_l0 + (ATAN_P2 * cs_l0 + ATAN_P3 * ct_l0) * ct2_l0
            cqq_l0 = ((cs_l0 + ATAN_Q1 * ct_l0) * cs2_l0 + (ATAN_Q2 * cs_l0 + ATAN_Q3 * ct_l0) * ct2_l0) * cs_l0
            can_l0 = cy0_l0 * cd_l0 * cqq_l0 + cn1_l0 * (cqq_l0 + ct_l0 * cpp_l0)
            cad_l0 = cd_l0 * cqq_l0 * cz1_l0
            c1z_l0 = 1.0 + cza_l0 * cza_l0
            cNl0 = hka * cad_l0 + hks * can_l0 * c1z_l0; cDl0 = c1z_l0 * cad_l0
            cza_r0 = kza * cur0; czs_r0 = kzs * cur0
            cbig_r0 = czs_r0 > T3P8; cmid_r0 = czs_r0 > TP8
            cn_r0 = -1.0 if cbig_r0 else ((czs_r0 - 1.0) if cmid_r0 else czs_r0)
            cd_r0 = czs_r0 if cbig_r0 else ((czs_r0 + 1.0) if cmid_r0 else 1.0)
            cy0_r0 = PIO2 if cbig_r0 else (PIO4 if cmid_r0 else 0.0)
            cn1_r0 = cn_r0 if cmid_r0 else 1.0; cz1_r0 = czs_r0 if cmid_r0 else 1.0
            ct_r0 = cn_r0 * cn_r0; cs_r0 = cd_r0 * cd_r0
            ct2_r0 = ct_r0 * ct_r0; cs2_r0 = cs_r0 * cs_r0
            cpp_r0 = (ATAN_P0 * cs_r0 + ATAN_P1 * ct_r0) * cs2_r0 + (ATAN_P2 * cs_r0 + ATAN_P3 * ct_r0) * ct2_r0
            cqq_r0 = ((cs_r0 + ATAN_Q1 * ct_r0) * cs2_r0 + (ATAN_Q2 * cs_r0 + ATAN_Q3 * ct_r0) * ct2_r0) * cs_r0
            can_r0 = cy0_r0 * cd_r0 * cqq_r0 + cn1_r0 * (cqq_r0 + ct_r0 * cpp_r0)
            cad_r0 = cd_r0 * cqq_r0 * cz1_r0
            c1z_r0 = 1.0 + cza_r0 * cza_r0
            cNr0 = hka * cad_r0 + hks * can_r0 * c1z_r0; cDr0 = c1z_r0 * cad_r0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            cis1 = 1.0 / (csl1 * csr1)
            cul1 = cUl1 * csr1 * cis1; cur1 = cUr1 * csl1 * cis1
            cza_l1 = kza * cul1; czs_l1 = kzs * cul1
            cbig_l1 = czs_l1 > T3P8; cmid_l1 = czs_l1 > TP8
            cn_l1 = -1.0 if cbig_l1 else ((czs_l1 - 1.0) if cmid_l1 else czs_l1)
            cd_l1 = czs_l1 if cbig_l1 else ((czs_l1 + 1.0) if cmid_l1 else 1.0)
            cy0_l1 = PIO2 if cbig_l1 else (PIO4 if cmid_l1 else 0.0)
            cn1_l1 = cn_l1 if cmid_l1 else 1.0; cz1_l1 = czs_l1 if cmid_l1 else 1.0
            ct_l1 = cn_l1 * cn_l1; cs_l1 = cd_l1 * cd_l1
            ct2_l1 = ct_l1 * ct_l1; cs2_l1 = cs_l1 * cs_l1
            cpp_l1 = (ATAN_P0 * cs_l1 + ATAN_P1 * ct_l1) * cs2_l1 + (ATAN_P2 * cs_l1 + ATAN_P3 * ct_l1) * ct2_l1
            cqq_l1 = ((cs_l1 + ATAN_Q1 * ct_l1) * cs2_l1 + (ATAN_Q2 * cs_l1 + ATAN_Q3 * ct_l1) * ct2_l1) * cs_l1
            can_l1 = cy0_l1 * cd_l1 * cqq_l1 + cn1_l1 * (cqq_l1 + ct_l1 * cpp_l1)
            cad_l1 = cd_l1 * cqq_l1 * cz1_l1
            c1z_l1 = 1.0 + cza_l1 * cza_l1
            cNl1 = hka * cad_l1 + hks * can_l1 * c1z_l1; cDl1 = c1z_l1 * cad_l1
            cza_r1 = kza * cur1; czs_r1 = kzs * cur1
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
            cNr1 = hka * cad_r1 + hks * can_r1 * c1z_r1; cDr1 = c1z_r1 * cad_r1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h2 * k0
            st[1, l] = xs[1, l] + h2 * k1
            st[2, l] = xs[2, l] + h2 * k2
            st[3, l] = xs[3, l] + h2 * k3
            st[4, l] = xs[4, l] + h2 * k4
            st[5, l] = xs[5, l] + h2 * k5
            st[6, l] = xs[6, l] + h2 * k6
            st[7, l] = xs[7, l] + h2 * k7
            st[8, l] = xs[8, l] + h2 * k8
            st[9, l] = xs[9, l] + h2 * k9
            st[10, l] = xs[10, l] + h2 * k10
            st[11, l] = xs[11, l] + h2 * k11
            dd[0, l] = st[2, l] - uh[0, l]; dd[1, l] = st[4, l] - uh[1, l]
        # stage 3: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            cis0 = 1.0 / (csl0 * csr0)
            cul0 = cUl0 * csr0 * cis0; cur0 = cUr0 * csl0 * cis0
            cza_l0 = kza * cul0; czs_l0 = kzs * cul0
            cbig_l0 = czs_l0 > T3P8; cmid_l0 = czs_l0 > TP8
            cn_l0 = -1.0 if cbig_l0 else ((czs_l0 - 1.0) if cmid_l0 else czs_l0)
            cd_l0 = czs_l0 if cbig_l0 else ((czs_l0 + 1.0) if cmid_l0 else 1.0)
            cy0_l0 = PIO2 if cbig_l0 else (PIO4 if cmid_l0 else 0.0)
            cn1_l0 = cn_l0 if cmid_l0 else 1.0; cz1_l0 = czs_l0 if cmid_l0 else 1.0
            ct_l0 = cn_l0 * cn_l0; cs_l0 = cd_l0 * cd_l0
            ct2_l0 = ct_l0 * ct_l0; cs2_l0 = cs_l0 * cs_l0
            cpp_l0 = (ATAN_P0 * cs_l0 + ATAN_P1 * ct_l0) * cs2_l0 + (ATAN_P2 * cs_l0 + ATAN_P3 * ct_l0) * ct2_l0
            cqq_l0 = ((cs_l0 + ATAN_Q1 * ct_l0) * cs2_l0 + (ATAN_Q2 * cs_l0 + ATAN_Q3 * ct_l0) * ct2_l0) * cs_l0
            can_l0 = cy0_l0 * cd_l0 * cqq_l0 + cn1_l0 * (cqq_l0 + ct_l0 * cpp_l0)
            cad_l0 = cd_l0 * cqq_l0 * cz1_l0
            c1z_l0 = 1.0 + cza_l0 * cza_l0
            cNl0 = hka * cad_l0 + hks * can_l0 * c1z_l0; cDl0 = c1z_l0 * cad_l0
            cza_r0 = kza * cur0; czs_r0 = kzs * cur0
            cbig_r0 = czs_r0 > T3P8; cmid_r0 = czs_r0 > TP8
            cn_r0 = -1.0 if cbig_r0 else ((czs_r0 - 1.0) if cmid_r0 else czs_r0)
            cd_r0 = czs_r0 if cbig_r0 else ((czs_r0 + 1.0) if cmid_r0 else 1.0)
            cy0_r0 = PIO2 if cbig_r0 else (PIO4 if cmid_r0 else 0.0)
            cn1_r0 = cn_r0 if cmid_r0 else 1.0; cz1_r0 = czs_r0 if cmid_r0 else 1.0
            ct_r0 = cn_r0 * cn_r0; cs_r0 = cd_r0 * cd_r0
            ct2_r0 = ct_r0 * ct_r0; cs2_r0 = cs_r0 * cs_r0
            cpp_r0 = (ATAN_P0 * cs_r0 + ATAN_P1 * ct_r0) * cs2_r0 + (ATAN_P2 * cs_r0 + ATAN_P3 * ct_r0) * ct2_r0
            cqq_r0 = ((cs_r0 + ATAN_Q1 * ct_r0) * cs2_r0 + (ATAN_Q2 * cs_r0 + ATAN_Q3 * ct_r0) * ct2_r0) * cs_r0
            can_r0 = cy0_r0 * cd_r0 * cqq_r0 + cn1_r0 * (cqq_r0 + ct_r0 * cpp_r0)
            cad_r0 = cd_r0 * cqq_r0 * cz1_r0
            c1z_r0 = 1.0 + cza_r0 * cza_r0
            cNr0 = hka * cad_r0 + hks * can_r0 * c1z_r0; cDr0 = c1z_r0 * cad_r0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            cis1 = 1.0 / (csl1 * csr1)
            cul1 = cUl1 * csr1 * cis1; cur1 = cUr1 * csl1 * cis1
            cza_l1 = kza * cul1; czs_l1 = kzs * cul1
            cbig_l1 = czs_l1 > T3P8; cmid_l1 = czs_l1 > TP8
            cn_l1 = -1.0 if cbig_l1 else ((czs_l1 - 1.0) if cmid_l1 else czs_l1)
            cd_l1 = czs_l1 if cbig_l1 else ((czs_l1 + 1.0) if cmid_l1 else 1.0)
            cy0_l1 = PIO2 if cbig_l1 else (PIO4 if cmid_l1 else 0.0)
            cn1_l1 = cn_l1 if cmid_l1 else 1.0; cz1_l1 = czs_l1 if cmid_l1 else 1.0
            ct_l1 = cn_l1 * cn_l1; cs_l1 = cd_l1 * cd_l1
            ct2_l1 = ct_l1 * ct_l1; cs2_l1 = cs_l1 * cs_l1
            cpp_l1 = (ATAN_P0 * cs_l1 + ATAN_P1 * ct_l1) * cs2_l1 + (ATAN_P2 * cs_l1 + ATAN_P3 * ct_l1) * ct2_l1
            cqq_l1 = ((cs_l1 + ATAN_Q1 * ct_l1) * cs2_l1 + (ATAN_Q2 * cs_l1 + ATAN_Q3 * ct_l1) * ct2_l1) * cs_l1
            can_l1 = cy0_l1 * cd_l1 * cqq_l1 + cn1_l1 * (cqq_l1 + ct_l1 * cpp_l1)
            cad_l1 = cd_l1 * cqq_l1 * cz1_l1
            c1z_l1 = 1.0 + cza_l1 * cza_l1
            cNl1 = hka * cad_l1 + hks * can_l1 * c1z_l1; cDl1 = c1z_l1 * cad_l1
            cza_r1 = kza * cur1; czs_r1 = kzs * cur1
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
            cNr1 = hka * cad_r1 + hks * can_r1 * c1z_r1; cDr1 = c1z_r1 * cad_r1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            acc[0, l] += 2.0 * k0
            acc[1, l] += 2.0 * k1
            acc[2, l] += 2.0 * k2
            acc[3, l] += 2.0 * k3
            acc[4, l] += 2.0 * k4
            acc[5, l] += 2.0 * k5
            acc[6, l] += 2.0 * k6
            acc[7, l] += 2.0 * k7
            acc[8, l] += 2.0 * k8
            acc[9, l] += 2.0 * k9
            acc[10, l] += 2.0 * k10
            acc[11, l] += 2.0 * k11
            st[0, l] = xs[0, l] + h * k0
            st[1, l] = xs[1, l] + h * k1
            st[2, l] = xs[2, l] + h * k2
            st[3, l] = xs[3, l] + h * k3
            st[4, l] = xs[4, l] + h * k4
            st[5, l] = xs[5, l] + h * k5
            st[6, l] = xs[6, l] + h * k6
            st[7, l] = xs[7, l] + h * k7
            st[8, l] = xs[8, l] + h * k8
            st[9, l] = xs[9, l] + h * k9
            st[10, l] = xs[10, l] + h * k10
            st[11, l] = xs[11, l] + h * k11
            dd[0, l] = st[2, l] - u1[0, l]; dd[1, l] = st[4, l] - u1[1, l]
        # stage 4: the table at every wheelset's d, then the forces and the update
        _table_rows(dd, tab, tab_d0, tab_inv_h, top, kmax, tb)
        for l in range(LANES):
            x0 = st[0, l]; x1 = st[1, l]; x2 = st[2, l]; x3 = st[3, l]; x4 = st[4, l]; x5 = st[5, l]; x6 = st[6, l]; x7 = st[7, l]; x8 = st[8, l]; x9 = st[9, l]; x10 = st[10, l]; x11 = st[11, l]
            cdr0 = tb[0, l]; cdt0 = tb[1, l]; csl0 = tb[2, l]; csr0 = tb[3, l]
            cxy0 = x8 * iv - x3
            cxx0 = e0 * x9 * iv + cdr0 * ir0
            csy0 = cxy0 * csl0; ccy0 = cxy0 * csr0
            cUl0 = us0 * math.sqrt(cxx0 * cxx0 + csy0 * csy0)
            cUr0 = us0 * math.sqrt(cxx0 * cxx0 + ccy0 * ccy0)
            cis0 = 1.0 / (csl0 * csr0)
            cul0 = cUl0 * csr0 * cis0; cur0 = cUr0 * csl0 * cis0
            cza_l0 = kza * cul0; czs_l0 = kzs * cul0
            cbig_l0 = czs_l0 > T3P8; cmid_l0 = czs_l0 > TP8
            cn_l0 = -1.0 if cbig_l0 else ((czs_l0 - 1.0) if cmid_l0 else czs_l0)
            cd_l0 = czs_l0 if cbig_l0 else ((czs_l0 + 1.0) if cmid_l0 else 1.0)
            cy0_l0 = PIO2 if cbig_l0 else (PIO4 if cmid_l0 else 0.0)
            cn1_l0 = cn_l0 if cmid_l0 else 1.0; cz1_l0 = czs_l0 if cmid_l0 else 1.0
            ct_l0 = cn_l0 * cn_l0; cs_l0 = cd_l0 * cd_l0
            ct2_l0 = ct_l0 * ct_l0; cs2_l0 = cs_l0 * cs_l0
            cpp_l0 = (ATAN_P0 * cs_l0 + ATAN_P1 * ct_l0) * cs2_l0 + (ATAN_P2 * cs_l0 + ATAN_P3 * ct_l0) * ct2_l0
            cqq_l0 = ((cs_l0 + ATAN_Q1 * ct_l0) * cs2_l0 + (ATAN_Q2 * cs_l0 + ATAN_Q3 * ct_l0) * ct2_l0) * cs_l0
            can_l0 = cy0_l0 * cd_l0 * cqq_l0 + cn1_l0 * (cqq_l0 + ct_l0 * cpp_l0)
            cad_l0 = cd_l0 * cqq_l0 * cz1_l0
            c1z_l0 = 1.0 + cza_l0 * cza_l0
            cNl0 = hka * cad_l0 + hks * can_l0 * c1z_l0; cDl0 = c1z_l0 * cad_l0
            cza_r0 = kza * cur0; czs_r0 = kzs * cur0
            cbig_r0 = czs_r0 > T3P8; cmid_r0 = czs_r0 > TP8
            cn_r0 = -1.0 if cbig_r0 else ((czs_r0 - 1.0) if cmid_r0 else czs_r0)
            cd_r0 = czs_r0 if cbig_r0 else ((czs_r0 + 1.0) if cmid_r0 else 1.0)
            cy0_r0 = PIO2 if cbig_r0 else (PIO4 if cmid_r0 else 0.0)
            cn1_r0 = cn_r0 if cmid_r0 else 1.0; cz1_r0 = czs_r0 if cmid_r0 else 1.0
            ct_r0 = cn_r0 * cn_r0; cs_r0 = cd_r0 * cd_r0
            ct2_r0 = ct_r0 * ct_r0; cs2_r0 = cs_r0 * cs_r0
            cpp_r0 = (ATAN_P0 * cs_r0 + ATAN_P1 * ct_r0) * cs2_r0 + (ATAN_P2 * cs_r0 + ATAN_P3 * ct_r0) * ct2_r0
            cqq_r0 = ((cs_r0 + ATAN_Q1 * ct_r0) * cs2_r0 + (ATAN_Q2 * cs_r0 + ATAN_Q3 * ct_r0) * ct2_r0) * cs_r0
            can_r0 = cy0_r0 * cd_r0 * cqq_r0 + cn1_r0 * (cqq_r0 + ct_r0 * cpp_r0)
            cad_r0 = cd_r0 * cqq_r0 * cz1_r0
            c1z_r0 = 1.0 + cza_r0 * cza_r0
            cNr0 = hka * cad_r0 + hks * can_r0 * c1z_r0; cDr0 = c1z_r0 * cad_r0
            chs0 = (cNl0 * cDr0 + cNr0 * cDl0) / (cDl0 * cDr0)
            lat0 = -f0 * cxy0 * chs0 + q0 * cdt0
            yaw0 = -e0 * f0 * cxx0 * chs0
            cdr1 = tb[4, l]; cdt1 = tb[5, l]; csl1 = tb[6, l]; csr1 = tb[7, l]
            cxy1 = x10 * iv - x5
            cxx1 = e1 * x11 * iv + cdr1 * ir1
            csy1 = cxy1 * csl1; ccy1 = cxy1 * csr1
            cUl1 = us1 * math.sqrt(cxx1 * cxx1 + csy1 * csy1)
            cUr1 = us1 * math.sqrt(cxx1 * cxx1 + ccy1 * ccy1)
            cis1 = 1.0 / (csl1 * csr1)
            cul1 = cUl1 * csr1 * cis1; cur1 = cUr1 * csl1 * cis1
            cza_l1 = kza * cul1; czs_l1 = kzs * cul1
            cbig_l1 = czs_l1 > T3P8; cmid_l1 = czs_l1 > TP8
            cn_l1 = -1.0 if cbig_l1 else ((czs_l1 - 1.0) if cmid_l1 else czs_l1)
            cd_l1 = czs_l1 if cbig_l1 else ((czs_l1 + 1.0) if cmid_l1 else 1.0)
            cy0_l1 = PIO2 if cbig_l1 else (PIO4 if cmid_l1 else 0.0)
            cn1_l1 = cn_l1 if cmid_l1 else 1.0; cz1_l1 = czs_l1 if cmid_l1 else 1.0
            ct_l1 = cn_l1 * cn_l1; cs_l1 = cd_l1 * cd_l1
            ct2_l1 = ct_l1 * ct_l1; cs2_l1 = cs_l1 * cs_l1
            cpp_l1 = (ATAN_P0 * cs_l1 + ATAN_P1 * ct_l1) * cs2_l1 + (ATAN_P2 * cs_l1 + ATAN_P3 * ct_l1) * ct2_l1
            cqq_l1 = ((cs_l1 + ATAN_Q1 * ct_l1) * cs2_l1 + (ATAN_Q2 * cs_l1 + ATAN_Q3 * ct_l1) * ct2_l1) * cs_l1
            can_l1 = cy0_l1 * cd_l1 * cqq_l1 + cn1_l1 * (cqq_l1 + ct_l1 * cpp_l1)
            cad_l1 = cd_l1 * cqq_l1 * cz1_l1
            c1z_l1 = 1.0 + cza_l1 * cza_l1
            cNl1 = hka * cad_l1 + hks * can_l1 * c1z_l1; cDl1 = c1z_l1 * cad_l1
            cza_r1 = kza * cur1; czs_r1 = kzs * cur1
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
            cNr1 = hka * cad_r1 + hks * can_r1 * c1z_r1; cDr1 = c1z_r1 * cad_r1
            chs1 = (cNl1 * cDr1 + cNr1 * cDl1) / (cDl1 * cDr1)
            lat1 = -f1 * cxy1 * chs1 + q1 * cdt1
            yaw1 = -e1 * f1 * cxx1 * chs1
            k0 = a0_6 * x6
            k1 = a1_7 * x7
            k2 = a2_8 * x8
            k3 = a3_9 * x9
            k4 = a4_10 * x10
            k5 = a5_11 * x11
            k6 = a6_0 * x0 + a6_2 * x2 + a6_4 * x4 + a6_6 * x6 + a6_8 * x8 + a6_10 * x10
            k7 = a7_1 * x1 + a7_2 * x2 + a7_3 * x3 + a7_4 * x4 + a7_5 * x5 + a7_7 * x7 + a7_8 * x8 + a7_9 * x9 + a7_10 * x10 + a7_11 * x11
            k8 = a8_0 * x0 + a8_1 * x1 + a8_2 * x2 + a8_6 * x6 + a8_7 * x7 + a8_8 * x8 + im0 * lat0
            k9 = a9_1 * x1 + a9_3 * x3 + a9_7 * x7 + a9_9 * x9 + ii0 * yaw0
            k10 = a10_0 * x0 + a10_1 * x1 + a10_4 * x4 + a10_6 * x6 + a10_7 * x7 + a10_10 * x10 + im1 * lat1
            k11 = a11_1 * x1 + a11_5 * x5 + a11_7 * x7 + a11_11 * x11 + ii1 * yaw1
            xs[0, l] += h6 * (acc[0, l] + k0)
            xs[1, l] += h6 * (acc[1, l] + k1)
            xs[2, l] += h6 * (acc[2, l] + k2)
            xs[3, l] += h6 * (acc[3, l] + k3)
            xs[4, l] += h6 * (acc[4, l] + k4)
            xs[5, l] += h6 * (acc[5, l] + k5)
            xs[6, l] += h6 * (acc[6, l] + k6)
            xs[7, l] += h6 * (acc[7, l] + k7)
            xs[8, l] += h6 * (acc[8, l] + k8)
            xs[9, l] += h6 * (acc[9, l] + k9)
            xs[10, l] += h6 * (acc[10, l] + k10)
            xs[11, l] += h6 * (acc[11, l] + k11)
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
def vx_table_rk4_polach_y32_bogie(x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """Classical RK4 steps of a vehicle of 12 states and 2 wheelsets, the contact table on every
    wheelset, creep law 'polach' (TABLE_STRUCTURES['y32_bogie']): the lines of
    :func:`simulator.engine._generic_kernels.nonlinear_rk4_chunk` on its table's path, on the
    structural non-zeros of the suspension's first-order matrix ``a``; ``tab`` (n, 8) the table's
    four columns (TABLE_COLUMNS) at its nodes and their forward differences. Outputs y = r z."""
    for blk in prange(x.shape[1] // LANES):
        _vx_table_rk4_polach_y32_bogie_block(np.int64(blk), x, eta, offs, n_steps, a, cw, k_a, k_s, r, dt, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h)
