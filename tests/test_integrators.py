"""Time integration: rk4 and exact (FOH) kernels, their wrappers, step-size tools.

The reference solutions are scipy.signal.lsim on a much finer grid (exact
matrix exponential with a linearly interpolated input, so its own error is the
first-order hold of a sub-sampled smooth input, ~ (w h)^2 / 12 < 1e-8 here) and
the discrete schemes' own frequency response, derived independently of the
kernels from the one-step map.
"""

import dataclasses
import json
import math
import os
import pathlib
import subprocess
import sys

import numba
import numpy as np
import pytest
from scipy import signal

from simulator import InputError, Y32
from simulator.engine import integrators as I
from simulator.engine import methods, modal
from simulator.model.frequency_response import frequency_response
from simulator.model.matrices import state_space

ROOT = pathlib.Path(__file__).resolve().parents[1]
V = 200 / 3.6
A_HALF = Y32.a
SS = state_space(Y32, V)

# A smooth, band-limited alignment: three sinusoids at 1.3, 2.9 (near the
# 2.94 Hz peak) and 6.1 Hz at 200 km/h, millimetre amplitudes.
F_HZ = np.array([1.3, 2.9, 6.1])
AMP = np.array([1e-3, 5e-4, 2e-4])
PHASE = np.array([0.3, 1.1, 2.0])


def eta_of_x(x):
    """Alignment [m] at track position x [m] (bogie centre at x = V t)."""
    x = np.asarray(x, float)[..., None]
    return np.sum(AMP * np.sin(2 * np.pi * F_HZ / V * x + PHASE), axis=-1)


def grid_track(method, dt, n_a, n_steps):
    """eta on the kernel grid: row j at x = -a + j dx (rear wheelset at t = 0 is row 0)."""
    s = I.samples_per_step(method)
    dx = V * dt / s
    xg = -A_HALF + np.arange(s * n_steps + 1 + n_a) * dx
    return np.ascontiguousarray(eta_of_x(xg)[:, None])


def simulate(method, dt, n_a, n_steps):
    eta = grid_track(method, dt, n_a, n_steps)
    disc = I.discretise(SS, dt, method)
    return I.advance(disc, eta, n_a, np.zeros((12, 1)), n_steps, out=True).out[:, :, 0]


def lsim_reference(dt, n_steps, sub):
    """y at t_k = k dt from lsim on a grid dt / sub with the exact input functions."""
    tf = np.arange(n_steps * sub + 1) * (dt / sub)
    u = np.stack([eta_of_x(V * tf + A_HALF), eta_of_x(V * tf - A_HALF)], axis=1)
    _, y, _ = signal.lsim(signal.StateSpace(SS.A, SS.B, SS.C, SS.D), u, tf)
    return y[: n_steps * sub : sub]


def random_case(method, L, n_steps, seed=1):
    rng = np.random.default_rng(seed)
    dt, n_a = I.exact_grid_dt(1e-3 if method == "rk4" else 5e-4, A_HALF, V, method)
    s = I.samples_per_step(method)
    eta = 1e-3 * rng.standard_normal((s * n_steps + 1 + n_a, L))
    x0 = 1e-3 * rng.standard_normal((12, L))
    return I.discretise(SS, dt, method), eta, n_a, x0


# ----------------------------------------------------------------------------
# accuracy against lsim, between the schemes, and RK4's order
# ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def one_second():
    """Both schemes and lsim on 1 s of the smooth input, from rest."""
    out = {}
    for method, dt_max in (("rk4", 1e-3), ("exact", 5e-4)):
        dt, n_a = I.exact_grid_dt(dt_max, A_HALF, V, method)
        n = int(round(1.0 / dt))
        out[method] = (dt, simulate(method, dt, n_a, n), lsim_reference(dt, n, 20))
    return out


def test_schemes_match_lsim(one_second):
    # The errors are the schemes' discretisation errors: with dt = 0.99 ms, RK4's
    # local error on the fastest modes (|lambda| ~ 410 1/s, |lambda dt| ~ 0.4) is
    # ~ |lambda dt|^5 / 120 of their amplitude, observed 3.2e-4 of max |y|;
    # the exact scheme's only error is the first-order hold of the input,
    # (w dt)^2 / 12 ~ 4e-5 at 6.1 Hz with dt = 0.5 ms, observed 7.6e-6.
    # Tolerances: ~3x the observed value.
    for method, tol in (("rk4", 1e-3), ("exact", 3e-5)):
        dt, y, ref = one_second[method]
        assert y.shape == ref.shape
        assert np.max(np.abs(y - ref)) <= tol * np.max(np.abs(ref)), method


def test_rk4_and_exact_agree(one_second):
    # Compare at common instants: exact with dt = dt_rk / 2 has the same track
    # spacing dx = V dt_rk / 2 as rk4 (so the same n_a = 70), and its every
    # second output is at t = k dt_rk on the same track samples.
    dt_rk, y_rk, _ = one_second["rk4"]
    _, n_a_rk = I.exact_grid_dt(1e-3, A_HALF, V, "rk4")
    n = y_rk.shape[0]
    y_ex = simulate("exact", dt_rk / 2, n_a_rk, 2 * n)[::2]
    # Differences: RK4's 3.2e-4 (above) dominates the exact scheme's ~1e-5.
    assert np.max(np.abs(y_rk - y_ex)) <= 1e-3 * np.max(np.abs(y_ex))


def test_rk4_fourth_order():
    # Halving dt divides RK4's global error by 2^4.  At dt = 3.8 ms the fast
    # modes are not yet asymptotic (observed order 4.35), from 1.9 ms on they
    # are (observed 4.00, 4.00); the band 3.7-4.3 is the brief's.
    dt0, na0 = I.exact_grid_dt(2e-3, A_HALF, V, "rk4")
    errors = []
    for lev in range(3):
        dt, n_a = dt0 / 2**lev, na0 * 2**lev
        n = int(round(1.0 / dt0)) * 2**lev
        y = simulate("rk4", dt, n_a, n)[:: 2**lev]
        ref = lsim_reference(dt0, n // 2**lev, 80)
        errors.append(np.max(np.abs(y - ref)))
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((order > 3.7) & (order < 4.3)), order


# ----------------------------------------------------------------------------
# linearity and lane independence
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("method", I.METHODS)
def test_zero_input_zero_output(method):
    disc, eta, n_a, _ = random_case(method, 40, 200)
    x = np.zeros((12, 40))
    r = I.advance(disc, np.zeros_like(eta), n_a, x, 200, out=True, states=True)
    # Exactly zero: every operation is a product with a zero or a sum of zeros.
    assert not np.any(r.out) and not np.any(r.states) and not np.any(r.sumsq) and not np.any(x)


@pytest.mark.parametrize("method", I.METHODS)
def test_superposition(method):
    n = 300
    disc, eta1, n_a, x1 = random_case(method, 8, n, seed=2)
    _, eta2, _, x2 = random_case(method, 8, n, seed=3)
    y = {}
    for key, e, x in (("1", eta1, x1), ("2", eta2, x2), ("sum", eta1 + 2.5 * eta2, x1 + 2.5 * x2)):
        y[key] = I.advance(disc, e, n_a, x.copy(), n, out=True).out
    # Linear in (x0, eta) up to rounding: a few ulps of the largest value per
    # operation over 300 steps; 1e-12 relative is far above that and far below
    # any modelling error.
    scale = np.max(np.abs(y["sum"]))
    assert np.max(np.abs(y["sum"] - y["1"] - 2.5 * y["2"])) <= 1e-12 * scale


@pytest.mark.parametrize("method", I.METHODS)
def test_lane_results_bit_identical(method):
    # No arithmetic mixes lanes, so a realisation gives the same bits whatever
    # L, its column, the zero padding to blocks of LANES and the thread count.
    n = 150
    disc, eta, n_a, x0 = random_case(method, 100, n, seed=4)
    ref = I.advance(disc, eta, n_a, x0.copy(), n, out=True, states=True)
    for cols in ([0], [37], [99], list(range(31)), list(range(33)), list(range(5, 69))):
        r = I.advance(disc, np.ascontiguousarray(eta[:, cols]), n_a, np.ascontiguousarray(x0[:, cols]), n,
                      out=True, states=True)
        for name in ("x", "sumsq", "out", "states"):
            assert np.array_equal(getattr(r, name), getattr(ref, name)[..., cols]), (name, cols)
    # a non-contiguous eta (a column slice) and 1 vs 2 threads
    big = np.zeros((eta.shape[0], 256))
    big[:, 100:200] = eta
    xb = np.zeros((12, 256))
    xb[:, 100:200] = x0
    for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
        r = I.advance(disc, big, n_a, xb.copy(), n, out=True, threads=threads)
        assert np.array_equal(r.out[..., 100:200], ref.out)
        assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS
    r = I.advance(disc, big[:, 100:200], n_a, x0.copy(), n, out=True)
    assert np.array_equal(r.out, ref.out)


@pytest.mark.parametrize("method", I.METHODS)
def test_block_size_does_not_change_bits(method, tmp_path):
    # LANES is a compile-time constant: generate kernels with 8 lanes per block (another compilation of the
    # block function alone, a few seconds) and compare with LANES = 32.
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import generate_kernels
    finally:
        sys.path.pop(0)
    (tmp_path / "k8.py").write_text(generate_kernels.generate(8))
    sys.path.insert(0, str(tmp_path))
    try:
        import k8
    finally:
        sys.path.pop(0)
    n = 100
    disc, eta, n_a, x0 = random_case(method, 64, n, seed=5)
    if method == "exact":  # the dense kernel here; the modal one: test_modal_block_size_does_not_change_bits
        disc = dataclasses.replace(disc, form="dense")
    ref = I.advance(disc, eta, n_a, x0.copy(), n, out=True)
    x = x0.copy()
    acc = np.empty((n, 3, 64))
    sq = np.zeros((3, 64))
    m = disc.matrices
    e3 = np.empty((0, 12, 64))
    vm = np.zeros((2, 0))
    # the block functions one by one (the parallel driver only loops over them; compiling it took ~15 s)
    for blk in range(64 // k8.LANES):
        if method == "rk4":
            k8._rk4_block(np.int64(blk), x, eta, n_a, n, m["ka"], m["ca"], m["bv"], m["c_pad"], m["d_pad"], disc.dt,
                          acc, e3, sq, vm, True, False, False, 1.0 / disc.speed)
        else:
            k8._exact_block(np.int64(blk), x, eta, n_a, n, m["phi"], m["gw"], m["g1"], m["c_pad"], m["dw_pad"],
                            m["d_pad"], acc, e3, sq, vm, True, False, False, 1.0 / disc.speed)
    assert np.array_equal(acc, ref.out) and np.array_equal(x, ref.x) and np.array_equal(sq, ref.sumsq)


@pytest.mark.parametrize("method", I.METHODS)
def test_chunks_sumsq_and_states(method):
    # Two chunks of 100 steps continue one chunk of 200: exactly for rk4 (same
    # operations in the same order); for exact up to the rounding of the kernel's
    # x <-> w = x - Gamma1 u conversion at the chunk boundary (1e-13 relative is a
    # few hundred ulps of headroom).  sumsq is the time-ordered sum of acc^2,
    # states[0] is the initial state and acc = C x + D u at every step start.
    disc, eta, n_a, x0 = random_case(method, 5, 200, seed=6)
    s = disc.samples_per_step
    whole = I.advance(disc, eta, n_a, x0.copy(), 200, out=True, states=True)
    x = x0.copy()
    sq = np.zeros((3, 5))
    first = I.advance(disc, eta, n_a, x, 100, out=True, sumsq=sq)
    second = I.advance(disc, eta[s * 100:], n_a, x, 100, out=True, sumsq=sq)
    if method == "rk4":
        assert np.array_equal(np.concatenate([first.out, second.out]), whole.out)
        assert np.array_equal(x, whole.x) and np.array_equal(sq, whole.sumsq)
    scale = np.max(np.abs(whole.out))
    np.testing.assert_allclose(np.concatenate([first.out, second.out]), whole.out, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(x, whole.x, rtol=0, atol=1e-13 * np.max(np.abs(whole.x)))
    np.testing.assert_allclose(sq, whole.sumsq, rtol=1e-13)
    np.testing.assert_allclose(whole.sumsq, np.sum(whole.out**2, axis=0), rtol=1e-13)
    np.testing.assert_allclose(whole.states[0], x0, rtol=0, atol=1e-14 * np.max(np.abs(x0)))  # x -> w -> x
    u = np.stack([eta[n_a : s * 200 + n_a : s], eta[: s * 200 : s]], axis=1)  # (n, 2, L)
    y = np.einsum("ij,kjl->kil", SS.C, whole.states) + np.einsum("ij,kjl->kil", SS.D, u)
    np.testing.assert_allclose(whole.out, y, rtol=1e-10, atol=1e-12 * np.max(np.abs(y)))


def test_exact_kernel_matches_plain_recursion():
    # The kernel runs the FOH map on w = x - Gamma1 u; the plain recursion
    # x_{k+1} = Phi x_k + Gamma0 u_k + Gamma1 u_{k+1}, y_k = C x_k + D u_k in
    # numpy must give the same numbers up to rounding (400 steps of a contraction
    # with |Phi| ~ 1: 1e-12 relative is ample and far below any scheme error).
    n = 400
    disc, eta, n_a, x0 = random_case("exact", 3, n, seed=8)
    r = I.advance(disc, eta, n_a, x0.copy(), n, out=True, states=True)
    m = disc.matrices
    x = x0.copy()
    ys, xs = [], []
    for k in range(n):
        u, u1 = np.stack([eta[k + n_a], eta[k]]), np.stack([eta[k + 1 + n_a], eta[k + 1]])
        xs.append(x)
        ys.append(m["c"] @ x + m["d"] @ u)
        x = m["phi"] @ x + m["g0"] @ u + m["g1"] @ u1
    scale = np.max(np.abs(ys))
    np.testing.assert_allclose(r.out, np.array(ys), rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(r.states, np.array(xs), rtol=0, atol=1e-12 * np.max(np.abs(xs)))
    np.testing.assert_allclose(r.x, x, rtol=0, atol=1e-12 * np.max(np.abs(xs)))


# ----------------------------------------------------------------------------
# the exact scheme in modal (real block-diagonal) coordinates
# ----------------------------------------------------------------------------
def dense(disc):
    """The same discretisation run by the plain dense exact kernel."""
    return dataclasses.replace(disc, form="dense")


@pytest.mark.parametrize("kmh", [200.0, 255.0])
def test_modal_matches_dense_long_run(kmh):
    # 20,000 steps (10 s) of broadband random track from a random state: the
    # modal and the dense kernels compute the same linear map, so histories and
    # final states agree up to rounding.  Observed (relative to each lane's
    # largest value): 200 km/h 9e-15 (acc), 4e-14 (x), 4e-14 (sumsq); 255 km/h,
    # where the hunting mode decays at only 0.16 1/s, 8e-15, 7e-13, 4e-13.  The
    # brief asks for 1e-10.
    Vk = kmh / 3.6
    ss = state_space(Y32, Vk)
    dt, n_a = I.exact_grid_dt(5e-4, A_HALF, Vk, "exact")
    disc = I.discretise(ss, dt, "exact")
    assert disc.form == "modal" and disc.transform_cond < 1e4
    n, L = 20000, 8
    rng = np.random.default_rng(11)
    eta = 1e-3 * rng.standard_normal((n + 1 + n_a, L))
    x0 = 1e-3 * rng.standard_normal((12, L))
    m = I.advance(disc, eta, n_a, x0.copy(), n, out=True)
    d = I.advance(dense(disc), eta, n_a, x0.copy(), n, out=True)
    scale = np.max(np.abs(d.out), axis=(0, 1))  # per lane
    assert np.max(np.abs(m.out - d.out) / scale) <= 1e-10
    assert np.max(np.abs(m.x - d.x) / np.max(np.abs(d.x), axis=0)) <= 1e-10
    np.testing.assert_allclose(m.sumsq, d.sumsq, rtol=1e-10)
    # states (converted back only when asked) agree as well, on a shorter run
    ms = I.advance(disc, eta, n_a, x0.copy(), 500, states=True)
    ds = I.advance(dense(disc), eta, n_a, x0.copy(), 500, states=True)
    assert np.array_equal(ms.states[0], x0)  # the first state is x itself
    np.testing.assert_allclose(ms.states, ds.states, rtol=0, atol=1e-10 * np.max(np.abs(ds.states)))


def test_modal_form_conditioning_over_sweep_ranges():
    # The modal form is accepted over the speeds and parameter ranges of a sweep
    # (5-255 km/h, k_x 1-100 MN/m, k_y 4-10 MN/m), well inside the fallback bound.
    # Observed on a finer grid (7070 cases, dt 0.25 and 0.5 ms): cond(T) 350-7300,
    # residual median 4e-15, max 2.4e-13.
    for kx in (1e6, 20e6, 100e6):
        for ky in (4e6, 10e6):
            p = Y32.replace(k_x=kx, k_y=ky)
            for kmh in (5.0, 20.0, 60.0, 110.0, 145.0, 200.0, 255.0):
                Vk = kmh / 3.6
                dt, _ = I.exact_grid_dt(5e-4, p.a, Vk, "exact")
                disc = I.discretise(state_space(p, Vk), dt, "exact")
                assert disc.form == "modal", (kx, ky, kmh)
                assert disc.transform_cond < 2e4 and disc.transform_residual < 1e-10, (kx, ky, kmh)
                m = disc.matrices
                Lam = np.zeros((12, 12))
                for i in range(12):
                    Lam[i, 2 * (i // 2):2 * (i // 2) + 2] = m["lam"][i]
                Phi = m["phi"]
                np.testing.assert_allclose(m["t"] @ Lam @ m["tinv"], Phi, rtol=0, atol=1e-10 * np.max(np.abs(Phi)))


def test_modal_form_nearly_coincident_and_defective():
    # Eigenvalues that nearly coincide within a 2-D group (a complex pair close to
    # the real axis, two nearly equal real ones, even an exact Jordan block) keep
    # the transform well conditioned: its two columns are an orthonormal basis of
    # the invariant subspace, not two nearly parallel eigenvectors.
    rng = np.random.default_rng(3)
    Q = np.linalg.qr(rng.standard_normal((12, 12)))[0]
    blocks = [np.array([[-237.6, 2.7e-6], [-2.7e-6, -237.6]]),  # -237.6 +- 2.7e-6 i
              np.array([[-100.0, 1.0], [0.0, -100.0]]),  # Jordan block: defective
              np.array([[-50.0, 0.0], [0.0, -50.0 - 1e-9]]),  # nearly equal real eigenvalues
              np.array([[-2.0, 19.0], [-19.0, -2.0]]),
              np.array([[-30.0, 90.0], [-90.0, -30.0]]),
              np.array([[-400.0, 0.0], [0.0, -300.0]])]
    J = np.zeros((12, 12))
    for g, b in enumerate(blocks):
        J[2 * g:2 * g + 2, 2 * g:2 * g + 2] = b
    A = Q @ J @ Q.T
    import scipy.linalg
    Phi = scipy.linalg.expm(A * 5e-4)
    res = modal.modal_form(A, Phi)
    assert res is not None
    T, Tinv, Lam, cond, residual = res
    assert cond < 10 and residual < 1e-13
    # two identical defective pairs in different groups cannot be separated:
    # trsen fails or the transform is ill-conditioned -> None (dense fallback)
    J2 = J.copy()
    J2[2:4, 2:4] = J2[0:2, 0:2] = np.array([[-237.6, 2.7], [-2.7, -237.6]])
    J2[0:2, 2:4] = np.eye(2)
    A2 = Q @ J2 @ Q.T
    assert modal.modal_form(A2, scipy.linalg.expm(A2 * 5e-4)) is None


def test_dense_fallback(monkeypatch):
    # Above MODAL_COND_MAX discretise keeps the dense kernel (same results up to
    # rounding; the dense path keeps its own guarantees).
    disc, eta, n_a, x0 = random_case("exact", 40, 300, seed=12)
    assert disc.form == "modal" and np.isfinite(disc.transform_cond)
    monkeypatch.setattr(modal, "MODAL_COND_MAX", 0.5 * disc.transform_cond)
    dd = I.discretise(SS, disc.dt, "exact")
    assert dd.form == "dense" and math.isnan(dd.transform_cond) and "t" not in dd.matrices
    r_d = I.advance(dd, eta, n_a, x0.copy(), 300, out=True, states=True)
    r_m = I.advance(disc, eta, n_a, x0.copy(), 300, out=True, states=True)
    np.testing.assert_allclose(r_m.out, r_d.out, rtol=0, atol=1e-12 * np.max(np.abs(r_d.out)))
    np.testing.assert_allclose(r_m.x, r_d.x, rtol=0, atol=1e-12 * np.max(np.abs(r_d.x)))
    # the dense path: lanes bit-identical whatever L and the padding
    for cols in ([0], [37], list(range(33))):
        r = I.advance(dd, np.ascontiguousarray(eta[:, cols]), n_a, np.ascontiguousarray(x0[:, cols]), 300,
                      out=True, states=True)
        for name in ("x", "sumsq", "out", "states"):
            assert np.array_equal(getattr(r, name), getattr(r_d, name)[..., cols]), (name, cols)
    # rk4 never uses a modal form
    assert I.discretise(SS, 1e-3, "rk4").form == "dense"


def test_modal_block_size_does_not_change_bits(tmp_path):
    # As test_block_size_does_not_change_bits, for the modal exact kernel.
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import generate_kernels
    finally:
        sys.path.pop(0)
    (tmp_path / "k8m.py").write_text(generate_kernels.generate(8))
    sys.path.insert(0, str(tmp_path))
    try:
        import k8m
    finally:
        sys.path.pop(0)
    n = 100
    disc, eta, n_a, x0 = random_case("exact", 64, n, seed=5)
    assert disc.form == "modal"
    ref = I.advance(disc, eta, n_a, x0.copy(), n, out=True, states=True)
    x = x0.copy()
    acc = np.empty((n, 3, 64))
    st = np.empty((n, 12, 64))
    sq = np.zeros((3, 64))
    m = disc.matrices
    for blk in range(64 // k8m.LANES):  # the block functions (see test_block_size_does_not_change_bits)
        k8m._exact_modal_block(np.int64(blk), x, eta, n_a, n, m["lam"], m["gz"], m["t"], m["tinv"], m["g1"],
                               m["ct_pad"], m["dw_pad"], acc, st, sq, np.zeros((2, 0)), True, True, False,
                               1.0 / disc.speed)
    assert np.array_equal(acc, ref.out) and np.array_equal(x, ref.x) and np.array_equal(sq, ref.sumsq)
    assert np.array_equal(st, ref.states)


# ----------------------------------------------------------------------------
# frequency response of the discrete schemes
# ----------------------------------------------------------------------------
def test_continuous_response_matches_frequency_response():
    f = np.linspace(0.1, 20, 50)
    H = I.continuous_response(SS, f, A_HALF)
    ref = -((2 * np.pi * f) ** 2)[:, None] * frequency_response(Y32, V, f).points
    np.testing.assert_allclose(H, ref, rtol=1e-9)


@pytest.mark.parametrize("method", I.METHODS)
def test_discrete_response_matches_long_simulation(method):
    # One lane per frequency, eta(x) = cos(Omega x), from rest for 20 s: the
    # slowest mode decays as exp(-1.86 t), so the transient is < 1e-15 at the
    # end; a least-squares fit of cos/sin over the last 2 s gives the complex
    # amplitude, to be equal to discrete_response up to rounding (1e-9).
    f = np.array([0.7, 2.94, 5.0, 11.5, 17.0])
    dt, n_a = I.exact_grid_dt(1e-3 if method == "rk4" else 5e-4, A_HALF, V, method)
    s = I.samples_per_step(method)
    n = int(round(20.0 / dt))
    xg = -A_HALF + np.arange(s * n + 1 + n_a) * (V * dt / s)
    eta = np.ascontiguousarray(np.cos(2 * np.pi * f[None, :] / V * xg[:, None]))
    r = I.advance(I.discretise(SS, dt, method), eta, n_a, np.zeros((12, f.size)), n, out=True)
    t = np.arange(n) * dt
    tail = t > 18.0
    Hd = I.discrete_response(SS, dt, method, f, A_HALF)
    for j, fj in enumerate(f):
        basis = np.stack([np.cos(2 * np.pi * fj * t[tail]), -np.sin(2 * np.pi * fj * t[tail])], axis=1)
        coef, *_ = np.linalg.lstsq(basis, r.out[tail, :, j], rcond=None)
        np.testing.assert_allclose(coef[0] + 1j * coef[1], Hd[j], rtol=1e-9, atol=1e-9 * np.max(np.abs(Hd[j])))
    # and the discrete response is the continuous one to within the schemes' error
    H = I.continuous_response(SS, f, A_HALF)
    assert np.max(np.abs(np.abs(Hd) ** 2 / np.abs(H) ** 2 - 1)) < 1e-3


def test_discrete_response_tends_to_continuous():
    # Both schemes converge to H: rk4 as dt^4, exact (FOH) as dt^2.
    f = np.linspace(0.5, 20, 40)
    H = I.continuous_response(SS, f, A_HALF)
    for method, p in (("rk4", 4), ("exact", 2)):
        e = [np.max(np.abs(I.discrete_response(SS, h, method, f, A_HALF) - H)) for h in (1e-3, 5e-4)]
        assert 0.8 * p < math.log2(e[0] / e[1]) < 1.2 * p, (method, e)


@pytest.mark.parametrize("method, lo, hi", [("rk4", 0.8e-3, 1.6e-3), ("exact", 0.4e-3, 0.8e-3)])
def test_default_dt(method, lo, hi):
    # The brief expects roughly 1 ms (rk4) and 0.5 ms (exact) at 200 km/h for
    # tol = 1e-3 up to 20 Hz; found 1.33 ms and 0.62 ms.  The error criterion
    # holds at the result and fails 5 % above it (the bisection is to 1e-4).
    dt = I.default_dt(SS, A_HALF, V, method)
    assert lo < dt < hi
    f = np.linspace(0, 20, 4001)[1:]
    H2 = np.abs(I.continuous_response(SS, f, A_HALF)) ** 2

    def err(h):
        return np.max(np.abs(np.abs(I.discrete_response(SS, h, method, f, A_HALF)) ** 2 / H2 - 1))

    assert err(dt) <= 1e-3 < err(1.05 * dt)
    if method == "rk4":
        assert dt <= 0.5 * I.rk4_stability_limit(SS.A)


# ----------------------------------------------------------------------------
# stability limit, step checks, grid
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("kmh, expected, rel", [(20, 1.0e-3, 0.06), (50, 2.6e-3, 0.02), (150, 6.8e-3, 0.02),
                                                (200, 6.8e-3, 0.02), (250, 6.8e-3, 0.02)])
def test_rk4_stability_limit_values(kmh, expected, rel):
    # Values from the brief ("about 6.8 ms at 150-250 km/h, 2.6 ms at 50 km/h,
    # 1 ms at 20 km/h"); found 6.90/6.79/6.81, 2.607 and 1.040 ms.  Tolerances
    # cover the brief's rounding to two digits (one for 20 km/h).
    A = state_space(Y32, kmh / 3.6).A
    h = I.rk4_stability_limit(A)
    assert abs(h / expected - 1) < rel
    # |R(lambda h)| <= 1 for all eigenvalues at the limit, > 1 for one just beyond
    lam = np.linalg.eigvals(A)
    R = np.abs(methods._rk4_amplification(lam * h))
    assert np.all(R <= 1.0)
    assert np.max(np.abs(methods._rk4_amplification(lam * h * (1 + 1e-8)))) > 1.0


def test_check_dt():
    lim = I.rk4_stability_limit(SS.A)
    assert I.check_dt(0.5 * lim, SS, "rk4") == 0.5 * lim
    assert I.check_dt(10 * lim, SS, "exact") == 10 * lim  # exact is unconditionally stable
    with pytest.raises(InputError, match=f"{lim:.6g}") as exc:
        I.check_dt(1.01 * lim, SS, "rk4")
    assert "\n" not in str(exc.value)
    for bad in (0.0, -1e-3, float("nan"), float("inf"), "x"):
        with pytest.raises(InputError):
            I.check_dt(bad, SS, "exact")
    with pytest.raises(InputError, match="unknown integration method"):
        I.check_dt(1e-3, SS, "euler")
    with pytest.raises(InputError):
        I.discretise(SS, 2 * lim, "rk4")


@pytest.mark.parametrize("method", I.METHODS)
@pytest.mark.parametrize("dt_max", [1e-3, 4.3e-4, 2 * 2.56 / (50 * V)])
def test_exact_grid_dt(method, dt_max):
    dt, n_a = I.exact_grid_dt(dt_max, A_HALF, V, method)
    s = I.samples_per_step(method)
    assert dt <= dt_max
    assert math.isclose(n_a * V * dt / s, 2 * A_HALF, rel_tol=1e-14)
    assert s * 2 * A_HALF / ((n_a - 1) * V) > dt_max  # one sample fewer would be too coarse
    assert I.samples_per_step("rk4") == 2 and I.samples_per_step("exact") == 1


def test_advance_validates():
    disc, eta, n_a, x0 = random_case("exact", 4, 10)
    with pytest.raises(InputError, match="rows"):
        I.advance(disc, eta[:5], n_a, x0.copy(), 10)
    with pytest.raises(InputError, match="x must be"):
        I.advance(disc, eta, n_a, np.zeros((12, 3)), 10)
    with pytest.raises(InputError, match="out must be"):
        I.advance(disc, eta, n_a, x0.copy(), 10, out=np.zeros((9, 3, 4)))
    with pytest.raises(InputError, match="threads"):
        I.advance(disc, eta, n_a, x0.copy(), 10, threads=0)
    with pytest.raises(InputError, match="n_a"):
        I.advance(disc, eta, -1, x0.copy(), 10)
    with pytest.raises(InputError, match="eta"):
        I.advance(disc, eta.astype(np.float32), n_a, x0.copy(), 10)
    r = I.advance(disc, eta, n_a, x0.copy(), 0)
    assert np.array_equal(r.x, x0) and not np.any(r.sumsq)


def test_import_is_light():
    # integrators must not import numba at module level.
    code = "import sys, simulator.engine.integrators; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "False"


_PURE_PYTHON = r"""
import json, numpy as np
from simulator import Y32
from simulator.engine import integrators as I
from simulator.model.matrices import state_space
ss = state_space(Y32, 200 / 3.6)
rng = np.random.default_rng(7)
out = {}
for method in I.METHODS:
    dt, n_a = I.exact_grid_dt(1e-3, Y32.a, 200 / 3.6, method)
    s = I.samples_per_step(method)
    eta = 1e-3 * rng.standard_normal((s * 6 + 1 + n_a, 3))
    r = I.advance(I.discretise(ss, dt, method), eta, n_a, np.zeros((12, 3)), 6, out=True, states=True)
    out[method] = [eta.tolist(), r.out.tolist(), r.x.tolist(), r.sumsq.tolist()]
print(json.dumps(out))
"""


def test_kernels_in_pure_python():
    # NUMBA_DISABLE_JIT=1 runs the kernel source as Python (coverage sees it);
    # the results equal the compiled ones up to FMA contraction (1e-12).
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    res = subprocess.run([sys.executable, "-c", _PURE_PYTHON], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=120)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    for method in I.METHODS:
        eta, acc, x, sq = (np.array(v) for v in out[method])
        dt, n_a = I.exact_grid_dt(1e-3, Y32.a, V, method)
        r = I.advance(I.discretise(SS, dt, method), np.ascontiguousarray(eta), n_a, np.zeros((12, 3)), 6,
                      out=True)
        np.testing.assert_allclose(r.out, acc, rtol=1e-12, atol=1e-12 * np.max(np.abs(acc)))
        np.testing.assert_allclose(r.x, x, rtol=1e-12, atol=1e-12 * np.max(np.abs(x)))
        np.testing.assert_allclose(r.sumsq, sq, rtol=1e-12)


@pytest.mark.parametrize("kernel", ["rk4", "exact-modal", "exact-dense", "vermeulen-johnson", "polach"])
def test_validity_maxima_in_the_kernels_equal_those_of_the_states(kernel):
    """vmax (the validity warnings' maxima, accumulated in the kernels) against the same maxima
    taken by numpy from the states the kernel writes: |y_i - eta_i| exactly (the same subtraction),
    the creepage |y_i'/V - alpha_i| to rounding (FMA contraction: 1e-15 of the largest)."""
    import dataclasses

    from simulator import Y32
    from simulator.engine.nonlinear import NonlinearModel
    from simulator.model.contact import Contact
    from simulator.model.matrices import state_space
    from simulator.model.outputs import resolve_outputs

    V = 200 / 3.6
    method = "rk4" if kernel not in ("exact-modal", "exact-dense") else "exact"
    dt, n_a = I.exact_grid_dt(1e-3, Y32.a, V, method)
    s = I.samples_per_step(method)
    if kernel in ("vermeulen-johnson", "polach"):
        model = NonlinearModel(Y32, V, Contact(kernel, flange_contact=True), dt, resolve_outputs(None))
        adv = model.advance
    else:
        disc = I.discretise(state_space(Y32, V), dt, method)
        if kernel == "exact-dense":
            disc = dataclasses.replace(disc, form="dense")
        assert disc.form == ("modal" if kernel == "exact-modal" else "dense")
        adv = lambda *a, **k: I.advance(disc, *a, **k)  # noqa: E731
    m, L = 3000, 64
    eta = np.random.default_rng(0).standard_normal((s * m + 1 + n_a, L)) * 3e-3
    st, vm = np.empty((m, 12, L)), np.zeros((2, L))
    adv(eta, n_a, np.zeros((12, L)), m, states=st, vmax=vm)
    y = np.maximum(np.abs(st[:, 2] - eta[n_a:n_a + s * m:s]), np.abs(st[:, 4] - eta[0:s * m:s])).max(axis=0)
    c = np.maximum(np.abs(st[:, 8] / V - st[:, 3]), np.abs(st[:, 10] / V - st[:, 5])).max(axis=0)
    np.testing.assert_array_equal(vm[0], y)
    np.testing.assert_allclose(vm[1], c, rtol=0, atol=1e-15 * c.max())


def test_the_step_search_in_the_eigenbasis_finds_the_same_step():
    # default_dt evaluates the schemes' PSD error in A's eigenbasis (no matrix exponential per step);
    # it must agree with the direct discrete response to rounding: the two differ by about 1e-12 in
    # the error (a ratio of PSDs), so 1e-10 absolute; a comparison with the tolerance 1e-3 could flip
    # only within that of it. And it must give the same step to the last bit, for random parameter
    # sets and both methods.
    import numpy as np

    from simulator.engine import integrators as I
    from simulator.model.matrices import state_space
    from simulator.model.parameters import BogieParameters

    rng = np.random.default_rng(5)
    for _ in range(6):
        p = BogieParameters(k_x=rng.uniform(5e6, 8e7), k_y=rng.uniform(3e6, 1.2e7), c_y=rng.uniform(0, 3e4),
                            gamma_e=rng.uniform(0.05, 0.3), a=rng.uniform(1.0, 1.5), b=rng.uniform(0.9, 1.1))
        V = rng.uniform(30, 60)
        ss = state_space(p, V)
        f = I._error_grid(ss, 20.0)
        H2 = np.abs(I.continuous_response(ss, f, p.a)) ** 2
        for method in ("exact", "rk4"):
            modal = I._modal_error(ss, method, f, p.a, H2)
            for h in np.geomspace(2e-4, 4e-3, 5):
                direct = I._psd_error(ss, h, method, f, p.a, H2)
                assert abs(modal(h) - direct) <= 1e-10, (method, h, modal(h), direct)
            fast = I.default_dt(ss, p.a, V, method)
            saved = I._modal_error
            try:
                I._modal_error = lambda *a: None
                slow = I.default_dt(ss, p.a, V, method)
            finally:
                I._modal_error = saved
            assert fast == slow, (method, fast, slow)
