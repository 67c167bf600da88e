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


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False)
def _load_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax):
    """A block's lanes l0 .. l0 + LANES of the state, the sums of squares and the validity maxima."""
    for i in range(xs.shape[0]):
        for l in range(LANES):
            xs[i, l] = x[i, l0 + l]
    for i in range(sq.shape[0]):
        for l in range(LANES):
            sq[i, l] = sumsq[i, l0 + l]
    if want_vmax:
        for l in range(LANES):
            vm0[l] = vmax[0, l0 + l]
            vm1[l] = vmax[1, l0 + l]


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False)
def _store_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax):
    """:func:`_load_block`'s arrays back into the lanes."""
    for i in range(xs.shape[0]):
        for l in range(LANES):
            x[i, l0 + l] = xs[i, l]
    for i in range(sq.shape[0]):
        for l in range(LANES):
            sumsq[i, l0 + l] = sq[i, l]
    if want_vmax:
        for l in range(LANES):
            vmax[0, l0 + l] = vm0[l]
            vmax[1, l0 + l] = vm1[l]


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
        _load_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax)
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
        _store_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax)


#: Columns of the per-wheelset contact operands ``cw`` of :func:`nonlinear_rk4_chunk`.
CW_F, CW_E, CW_GER, CW_U, CW_DELTA, CW_KF, CW_INV_M, CW_INV_I, CW_Q, CW_INV_R = range(10)
_JIT = dict(cache=True, nogil=True, fastmath={"contract"}, error_model="numpy", boundscheck=False)


@njit(**_JIT)
def _saturation_ratio(u, law, k_a, k_s):
    """h(u) = g(u)/u of :func:`simulator.model.contact.saturation_ratio` (law 0 linear, 1 VJ, 2 Polach)."""
    if law == 0:
        return 1.0
    if law == 1:
        return 1.0 - u / 3.0 + u * u / 27.0 if u < 3.0 else 1.0 / u
    eps = 0.25 * np.pi * u
    za = k_a * eps
    zs = k_s * eps
    atan_z = 1.0 - zs * zs / 3.0 if zs < 1e-4 else np.arctan(zs) / zs
    return 0.5 * (k_a / (1.0 + za * za) + k_s * atan_z)


@njit(**_JIT)
def _nonlinear_derivative(xt, u, a, wy, wpsi, n_q, cw, law, k_a, k_s, inv_v, dx, lat, tab, tab_d0, tab_inv_h, rows):
    """dx = A_s xt + the contact forces of every wheelset (lat: each wheelset's lateral force, Sigma Y).

    With a contact table (``tab`` non-empty: rows over d = y - eta from ``tab_d0`` every
    1 / ``tab_inv_h``, columns Delta r / 2, tan delta_L, tan delta_R, 1 / cos delta_L, 1 / cos delta_R,
    interpolated linearly, clamped at the ends): per wheel the lateral creepage in its contact
    plane (y'/V - psi) / cos delta, its normal load Q / cos delta, the longitudinal creepage
    +-(e psi'/V + (Delta r / 2) / r), each wheel saturated on its own; the lateral force
    -f xi_y (h_L + h_R) + Q (tan delta_L - tan delta_R) (creep forces projected back from the
    contact planes, and the normal forces' lateral components), the yaw moment
    -e f xi_x (h_L + h_R). ``rows`` (7, lanes): scratch for the table's values at every lane (gathered
    in a scalar pass of their own) and the wheels' saturation ratios, so that the other loops have
    no gather and no call in them (issue 25: with them inside, the loop ran scalar).
    """
    n = xt.shape[0]
    lanes = xt.shape[1]
    for i in range(n):
        for l in range(lanes):
            dx[i, l] = 0.0
        for j in range(n):
            c = a[i, j]
            if c != 0.0:
                for l in range(lanes):
                    dx[i, l] += c * xt[j, l]
    n_tab = tab.shape[0]
    if n_tab > 0:
        top = n_tab - 1.0
        for w in range(wy.size):
            iy = wy[w]
            ip = wpsi[w]
            f = cw[w, CW_F]
            e = cw[w, CW_E]
            us = cw[w, CW_U]
            q = cw[w, CW_Q]
            inv_r = cw[w, CW_INV_R]
            im = cw[w, CW_INV_M]
            ii = cw[w, CW_INV_I]
            for l in range(lanes):  # the gathers
                d = xt[iy, l] - u[w, l]
                t = (d - tab_d0) * tab_inv_h
                t = t if t > 0.0 else 0.0  # (so written, a NaN reads the first row, never outside)
                t = t if t < top else top
                k = int(t)
                k = n_tab - 2 if k > n_tab - 2 else k
                fr = t - k
                g = 1.0 - fr
                for c in range(5):
                    rows[c, l] = g * tab[k, c] + fr * tab[k + 1, c]
            for l in range(lanes):  # each wheel's normalised creepage
                xi_y = xt[n_q + iy, l] * inv_v - xt[ip, l]
                xi_x = e * xt[n_q + ip, l] * inv_v + rows[0, l] * inv_r
                s_l = xi_y * rows[3, l]
                s_r = xi_y * rows[4, l]
                rows[5, l] = us * np.sqrt(xi_x * xi_x + s_l * s_l) / rows[3, l]
                rows[6, l] = us * np.sqrt(xi_x * xi_x + s_r * s_r) / rows[4, l]
            # the saturation ratios, a loop per law (the law a constant in each: those without a libm
            # call vectorise)
            if law == 1:
                for l in range(lanes):
                    rows[5, l] = _saturation_ratio(rows[5, l], 1, k_a, k_s)
                    rows[6, l] = _saturation_ratio(rows[6, l], 1, k_a, k_s)
            elif law == 0:
                for l in range(lanes):
                    rows[5, l] = 1.0
                    rows[6, l] = 1.0
            else:
                for l in range(lanes):
                    rows[5, l] = _saturation_ratio(rows[5, l], law, k_a, k_s)
                    rows[6, l] = _saturation_ratio(rows[6, l], law, k_a, k_s)
            for l in range(lanes):  # the forces
                xi_y = xt[n_q + iy, l] * inv_v - xt[ip, l]
                xi_x = e * xt[n_q + ip, l] * inv_v + rows[0, l] * inv_r
                h = rows[5, l] + rows[6, l]
                fy = -f * xi_y * h + q * (rows[1, l] - rows[2, l])
                lat[w, l] = fy
                dx[n_q + iy, l] += im * fy
                dx[n_q + ip, l] += ii * (-e * f * xi_x * h)
        return
    for w in range(wy.size):
        iy = wy[w]
        ip = wpsi[w]
        f = cw[w, CW_F]
        e = cw[w, CW_E]
        ger = cw[w, CW_GER]
        us = cw[w, CW_U]
        delta = cw[w, CW_DELTA]
        kf = cw[w, CW_KF]
        im = cw[w, CW_INV_M]
        ii = cw[w, CW_INV_I]
        for l in range(lanes):
            xi_y = xt[n_q + iy, l] * inv_v - xt[ip, l]
            d = xt[iy, l] - u[w, l]
            xi_x = e * xt[n_q + ip, l] * inv_v + ger * d
            h = _saturation_ratio(us * np.sqrt(xi_x * xi_x + xi_y * xi_y), law, k_a, k_s)
            fl = kf * max(abs(d) - delta, 0.0)
            fl = fl if d >= 0.0 else -fl
            fy = -2.0 * f * h * xi_y - fl
            lat[w, l] = fy
            dx[n_q + iy, l] += im * fy
            dx[n_q + ip, l] += ii * (-2.0 * f * e * h * xi_x)


@njit(**_PJIT)
def nonlinear_rk4_chunk(x, eta, offs, n_steps, a, wy, wpsi, n_q, cw, law, k_a, k_s, r, dt, out, states, sumsq,
                        vmax, want_out, want_states, want_vmax, inv_v, tab, tab_d0, tab_inv_h):
    """Classical RK4 steps of any vehicle with a nonlinear contact on every wheelset.

    x' = a x + (the contact forces), a (n, n) the first-order matrix of the suspension alone
    (no creep); wheelset w is coordinates wy[w] (lateral) and wpsi[w] (yaw) and input w, read at
    rows 2 k + offs[w] (start), + 1 (half step), + 2 (end) of eta. cw (K, 10): per wheelset
    f = kappa Q, e, gamma_e / r, kappa / mu, the flange clearance and stiffness (0: none), 1/m and
    1/I of its body, Q, 1/r; law 0 linear, 1 Vermeulen-Johnson, 2 Polach (k_a, k_s); ``tab``
    (n, 5) a contact table (0 rows: the cone and the dead-band flange; see
    :func:`_nonlinear_derivative`). Outputs
    y = r z at the start of every step, z = [x (n), u (K), x' (n), Sigma Y (K)]; other arguments
    as :func:`linear_map_chunk`.
    """
    n = x.shape[0]
    K = offs.size
    ny = r.shape[0]
    h = dt
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for blk in prange(x.shape[1] // LANES):
        l0 = blk * LANES
        xs = np.empty((n, LANES))
        xt = np.empty((n, LANES))
        kk = np.empty((n, LANES))
        acc = np.empty((n, LANES))
        u0 = np.empty((K, LANES))
        uh = np.empty((K, LANES))
        u1 = np.empty((K, LANES))
        lat = np.empty((K, LANES))
        lat0 = np.empty((K, LANES))
        rows = np.empty((7, LANES))
        y = np.empty(LANES)
        sq = np.empty((ny, LANES))
        vm0 = np.zeros(LANES)
        vm1 = np.zeros(LANES)
        _load_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax)
        for k in range(n_steps):
            for j in range(K):
                r0 = 2 * k + offs[j]
                for l in range(LANES):
                    u0[j, l] = eta[r0, l0 + l]
                    uh[j, l] = eta[r0 + 1, l0 + l]
                    u1[j, l] = eta[r0 + 2, l0 + l]
            if want_states:
                for i in range(n):
                    for l in range(LANES):
                        states[k, i, l0 + l] = xs[i, l]
            if want_vmax:
                for j in range(K):
                    iy = wy[j]
                    ip = wpsi[j]
                    for l in range(LANES):
                        dv = abs(xs[iy, l] - u0[j, l])
                        vm0[l] = dv if dv > vm0[l] else vm0[l]
                        dv = abs(xs[n_q + iy, l] * inv_v - xs[ip, l])
                        vm1[l] = dv if dv > vm1[l] else vm1[l]
            # stage 1 (its derivative and forces are the outputs' x' and Sigma Y)
            _nonlinear_derivative(xs, u0, a, wy, wpsi, n_q, cw, law, k_a, k_s, inv_v, kk, lat0, tab, tab_d0, tab_inv_h, rows)
            for i in range(ny):
                for l in range(LANES):
                    y[l] = 0.0
                for jj in range(n):
                    c = r[i, jj]
                    if c != 0.0:
                        for l in range(LANES):
                            y[l] += c * xs[jj, l]
                    c = r[i, n + K + jj]
                    if c != 0.0:
                        for l in range(LANES):
                            y[l] += c * kk[jj, l]
                for j in range(K):
                    c = r[i, n + j]
                    if c != 0.0:
                        for l in range(LANES):
                            y[l] += c * u0[j, l]
                    c = r[i, 2 * n + K + j]
                    if c != 0.0:
                        for l in range(LANES):
                            y[l] += c * lat0[j, l]
                for l in range(LANES):
                    sq[i, l] += y[l] * y[l]
                if want_out:
                    for l in range(LANES):
                        out[k, i, l0 + l] = y[l]
            for i in range(n):
                for l in range(LANES):
                    acc[i, l] = kk[i, l]
                    xt[i, l] = xs[i, l] + h2 * kk[i, l]
            # stage 2
            _nonlinear_derivative(xt, uh, a, wy, wpsi, n_q, cw, law, k_a, k_s, inv_v, kk, lat, tab, tab_d0, tab_inv_h, rows)
            for i in range(n):
                for l in range(LANES):
                    acc[i, l] += 2.0 * kk[i, l]
                    xt[i, l] = xs[i, l] + h2 * kk[i, l]
            # stage 3
            _nonlinear_derivative(xt, uh, a, wy, wpsi, n_q, cw, law, k_a, k_s, inv_v, kk, lat, tab, tab_d0, tab_inv_h, rows)
            for i in range(n):
                for l in range(LANES):
                    acc[i, l] += 2.0 * kk[i, l]
                    xt[i, l] = xs[i, l] + h * kk[i, l]
            # stage 4
            _nonlinear_derivative(xt, u1, a, wy, wpsi, n_q, cw, law, k_a, k_s, inv_v, kk, lat, tab, tab_d0, tab_inv_h, rows)
            for i in range(n):
                for l in range(LANES):
                    xs[i, l] += h6 * (acc[i, l] + kk[i, l])
        _store_block(x, sumsq, vmax, l0, xs, sq, vm0, vm1, want_vmax)
