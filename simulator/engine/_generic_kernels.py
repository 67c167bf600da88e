"""Numba kernel of any vehicle's linear model: its one-step map, dense, over lanes of realisations.

The paper's bogie runs the generated, unrolled kernels of :mod:`simulator.engine._kernels`; any
other vehicle (:mod:`simulator.model.vehicle`) runs this one, whose sizes are runtime values:
n states, K inputs (one per wheelset, each read at its own row offset), M input nodes per step.
Both methods are linear one-step maps (:func:`simulator.engine.methods.foh_step_maps`,
:func:`~simulator.engine.methods.rk4_step_maps`):

    x_{k+1} = Phi x_k + sum_m G_m u(t_k + c_m dt),   u_j(t_k + c_m dt) = eta[s k + m + offs[j]]

(exact: M = 2, s = 1; rk4: M = 3, s = 2, the half step at row s k + 1). Outputs
y_k = C x_k + D u(t_k) at the start of every step. Lanes are processed in blocks of ``LANES``
with the lane loop innermost (it vectorises); a lane's arithmetic involves no other lane, so a
realisation's numbers do not depend on the blocking, the padding or the threads.
"""

import numpy as np
from numba import njit, prange

#: Lanes per block (as the generated kernels).
LANES = 32
_PJIT = dict(parallel=True, cache=True, nogil=True, fastmath={"contract"}, error_model="numpy", boundscheck=False)


@njit(**_PJIT)
def linear_map_chunk(x, eta, offs, s, n_steps, phi, g, c, d, out, states, sumsq, vmax, want_out, want_states,
                     want_vmax, wy, wpsi, n_q, inv_v):
    """Advance every lane by ``n_steps`` steps of x+ = phi x + sum_m g[m] u_m.

    x (n, L) updated in place; eta (n_x, L) the track rows; offs (K,) int64 row offset of each
    input; s samples per step; phi (n, n); g (M, n, K); c (n_y, n), d (n_y, K); out
    (n_steps, n_y, L) and states (n_steps, n, L) filled when wanted (else 0-size); sumsq (n_y, L)
    accumulates y^2; vmax (2, L): running max over the wheelsets of ``|x[wy] - u|`` and of
    ``|x[n_q + wy] inv_v - x[wpsi]|`` (wheelset j is input j).
    """
    n = x.shape[0]
    K = offs.size
    M = g.shape[0]
    ny = c.shape[0]
    for blk in prange(x.shape[1] // LANES):
        l0 = blk * LANES
        xs = np.empty((n, LANES))
        xn = np.empty((n, LANES))
        u = np.empty((M, K, LANES))
        y = np.empty(LANES)
        sq = np.empty((ny, LANES))
        vm0 = np.zeros(LANES)
        vm1 = np.zeros(LANES)
        for i in range(n):
            for l in range(LANES):
                xs[i, l] = x[i, l0 + l]
        for i in range(ny):
            for l in range(LANES):
                sq[i, l] = sumsq[i, l0 + l]
        if want_vmax:
            for l in range(LANES):
                vm0[l] = vmax[0, l0 + l]
                vm1[l] = vmax[1, l0 + l]
        for k in range(n_steps):
            for m in range(M):
                for j in range(K):
                    r = s * k + m + offs[j]
                    for l in range(LANES):
                        u[m, j, l] = eta[r, l0 + l]
            if want_states:
                for i in range(n):
                    for l in range(LANES):
                        states[k, i, l0 + l] = xs[i, l]
            if want_vmax:
                for j in range(K):
                    iy = wy[j]
                    ip = wpsi[j]
                    for l in range(LANES):
                        dv = abs(xs[iy, l] - u[0, j, l])
                        vm0[l] = dv if dv > vm0[l] else vm0[l]
                        dv = abs(xs[n_q + iy, l] * inv_v - xs[ip, l])
                        vm1[l] = dv if dv > vm1[l] else vm1[l]
            for i in range(ny):
                for l in range(LANES):
                    y[l] = 0.0
                for jj in range(n):
                    a = c[i, jj]
                    if a != 0.0:
                        for l in range(LANES):
                            y[l] += a * xs[jj, l]
                for j in range(K):
                    a = d[i, j]
                    if a != 0.0:
                        for l in range(LANES):
                            y[l] += a * u[0, j, l]
                for l in range(LANES):
                    sq[i, l] += y[l] * y[l]
                if want_out:
                    for l in range(LANES):
                        out[k, i, l0 + l] = y[l]
            for i in range(n):
                for l in range(LANES):
                    xn[i, l] = 0.0
                for jj in range(n):
                    a = phi[i, jj]
                    if a != 0.0:
                        for l in range(LANES):
                            xn[i, l] += a * xs[jj, l]
                for m in range(M):
                    for j in range(K):
                        a = g[m, i, j]
                        if a != 0.0:
                            for l in range(LANES):
                                xn[i, l] += a * u[m, j, l]
            for i in range(n):
                for l in range(LANES):
                    xs[i, l] = xn[i, l]
        for i in range(n):
            for l in range(LANES):
                x[i, l0 + l] = xs[i, l]
        for i in range(ny):
            for l in range(LANES):
                sumsq[i, l0 + l] = sq[i, l]
        if want_vmax:
            for l in range(LANES):
                vmax[0, l0 + l] = vm0[l]
                vmax[1, l0 + l] = vm1[l]
