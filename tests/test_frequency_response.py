import math

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import quad

from simulator import Y32
from simulator.model.frequency_response import (acceleration_psd, frequency_response,
                                          input_combination_zeros, peak_frequency, rms_acceleration)
from simulator.model.matrices import output_matrix, state_space
from simulator.track.psd import get_psd

V200 = 200 / 3.6
PSD = get_psd("ore-alignment", "low", "paper")


def test_peak_at_2_94_hz():
    # Section 3: "The response is dominated by the frequency of 2.94 Hz".
    # ERRATA.md: a faithful implementation lands within about 1-2 %.
    assert abs(peak_frequency(Y32, V200) - 2.94) / 2.94 < 0.02


def test_input_combination_zeros_are_exact():
    # Section 3: f_n = (2n+1) V / (4a), f_0 = 10.85 Hz at 200 km/h; these are the
    # exact zeros of cos(omega a / V), the symmetric part of the input (eq. 25).
    fn = input_combination_zeros(Y32, V200, 60.0)
    assert math.isclose(fn[0], 10.85, abs_tol=0.005)
    np.testing.assert_allclose(np.cos(2 * np.pi * fn * Y32.a / V200), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.diff(fn), V200 / (2 * Y32.a), rtol=1e-12)


def test_response_minimum_near_the_geometric_filter():
    # ERRATA.md: the full model's minima lie near, not on, f_0 (11.4-11.7 Hz);
    # the issue asks for a minimum within 10 % of 10.85 Hz at every output point.
    f = np.linspace(8.0, 14.0, 6001)
    H = np.abs(frequency_response(Y32, V200, f).points)
    fmin = f[np.argmin(H, axis=0)]
    assert np.all(np.abs(fmin - 10.85) / 10.85 < 0.10)


def _state_space_reference(f):
    ss = state_space(Y32, V200)
    w = 2 * np.pi * f
    Cd = np.hstack([output_matrix(Y32), np.zeros((3, 6))])
    H = np.zeros((f.size, 3), complex)
    for j, sign in enumerate((1.0, -1.0)):
        for n, wn in enumerate(w):
            x = scipy.linalg.solve(1j * wn * np.eye(12) - ss.A, ss.B[:, j])
            H[n] += (Cd @ x) * np.exp(sign * 1j * wn * Y32.a / V200)
    return H


def test_frequency_response_matches_the_state_space_form():
    # Independent method: C (i omega I - A)^-1 B of the 12-state first-order form,
    # solved per frequency by scipy.linalg, inputs combined with exp(+-i omega a / V).
    # Both are backward-stable direct solves, each good to eps cond(i omega I - A) in norm:
    # cond <= 3.9e6 over 0.1-30 Hz, so 8.7e-10; 1e-9 relative (measured 2.4e-13).
    f = np.linspace(0.1, 30.0, 300)
    np.testing.assert_allclose(frequency_response(Y32, V200, f).points,
                               _state_space_reference(f), rtol=1e-9, atol=0)


def test_frequency_response_matches_the_modal_expansion():
    # Independent method with an a-priori error bound: the partial-fraction (modal) expansion
    # H(omega) = sum_k (C x_k)(y_k B u) / (i omega - lambda_k) of the 12-state form, A = X diag(lambda) Y,
    # Y = X^-1. Its rounding is at most ~ n eps cond(X) sum_k |term_k| (Higham, ch. 14 and 3: the
    # eigen-decomposition is backward stable, the inverse costs cond(X)); the direct solve of
    # frequency_response adds eps cond(Z(omega)) |H|. Measured: 1.2 % of that bound at worst, 6.7e-13
    # relative. (This replaces a comparison with scipy.signal's zero-pole-gain form, whose zeros come
    # from an ill-conditioned polynomial with no usable bound: 1.4e-9 measured against 1e-8 allowed.)
    f = np.linspace(0.1, 30.0, 300)
    w = 2 * np.pi * f
    ss = state_space(Y32, V200)
    lam, X = np.linalg.eig(ss.A)
    Cd = np.hstack([output_matrix(Y32), np.zeros((3, 6))])
    u = np.stack([np.exp(1j * w * Y32.a / V200), np.exp(-1j * w * Y32.a / V200)], axis=-1)
    yBu = (np.linalg.solve(X, ss.B) @ u.T).T  # (n_f, 12)
    terms = (Cd @ X)[None, :, :] * (yBu / (1j * w[:, None] - lam[None, :]))[:, None, :]  # (n_f, 3, 12)
    H = terms.sum(axis=-1)
    eps = np.finfo(float).eps
    Z = 1j * w[:, None, None] * np.eye(12) - ss.A
    bound = eps * (12 * np.linalg.cond(X) * np.abs(terms).sum(axis=-1) + np.linalg.cond(Z)[:, None] * np.abs(H))
    err = np.abs(frequency_response(Y32, V200, f).points - H)
    assert np.all(err <= bound), (err / bound).max()


def test_rms_matches_adaptive_quadrature_of_eq18():
    # eq. (18) with the paper convention: a^2 = (1/pi) int_0^{2 pi 20} omega^4 G |H|^2 d omega,
    # G(omega) from eq. (15) written out here, integrated by adaptive quadrature.
    p, V, A, Oc, Or = Y32, V200, 2.119e-7, 0.8246, 0.0206

    def G(w):
        return A * Oc**2 * V**3 / ((w**2 + (V * Oc) ** 2) * (w**2 + (V * Or) ** 2))

    def integrand(w, k):
        H = frequency_response(p, V, [w / (2 * np.pi)]).points[0, k]
        return w**4 * G(w) * abs(H) ** 2

    ref = [math.sqrt(quad(integrand, 0, 2 * np.pi * 20, args=(k,), limit=500, epsrel=1e-10,
                          points=[2 * np.pi * 2.98])[0] / np.pi) for k in range(3)]
    np.testing.assert_allclose(rms_acceleration(p, V, PSD).rms, ref, rtol=1e-6)


def test_conventions_differ_by_pi_in_mean_square():
    a_paper = rms_acceleration(Y32, V200, PSD).rms
    a_one = rms_acceleration(Y32, V200, PSD.with_convention("one-sided")).rms
    np.testing.assert_allclose(a_one**2 / a_paper**2, np.pi, rtol=1e-12)


def test_rear_front_centre_ordering_at_200():
    # Figs. 5-9: at 200 km/h rear > front > centre.
    c, f, r = rms_acceleration(Y32, V200, PSD).rms
    assert r > f > c


def test_fig6_slow_then_steep_growth():
    # Fig. 6: the r.m.s. grows slowly up to 200 km/h and steeply beyond (V_c ~ 259 km/h).
    speeds = np.array([100.0, 150.0, 200.0, 250.0])
    a = np.array([rms_acceleration(Y32, v / 3.6, PSD).rms[2] for v in speeds])
    assert np.all(np.diff(a) > 0)
    slope_low = (a[2] - a[0]) / 100.0
    slope_high = (a[3] - a[2]) / 50.0
    assert slope_high > 5 * slope_low


def _rear_rms_vs_kx(ky, speed_kmh, kx):
    out = []
    for k in kx:
        p = Y32.replace(k_x=k, k_y=ky)
        out.append(rms_acceleration(p, speed_kmh / 3.6, PSD).rms[2])
    return np.array(out)


def test_figs7_to_9_kx_trends_at_200():
    # ERRATA.md: with k_y = 4 MN/m the acceleration falls as k_x grows and levels off
    # (beyond ~20 MN/m); with k_y = 7 and 10 MN/m there is a k_x of minimum acceleration.
    kx = np.geomspace(5e6, 100e6, 14)
    a4 = _rear_rms_vs_kx(4e6, 200, kx)
    assert np.all(np.diff(a4) < 0)
    tail = a4[kx >= 20e6]
    assert (tail[0] - tail[-1]) / tail[-1] < 0.15 < (a4[0] - a4[-1]) / a4[-1]
    for ky in (7e6, 10e6):
        a = _rear_rms_vs_kx(ky, 200, kx)
        i = int(np.argmin(a))
        assert 0 < i < kx.size - 1 and a[0] > 1.2 * a[i] and a[-1] > 1.1 * a[i]


def test_figs10_to_12_influence_of_kx_smaller_at_lower_speed():
    # ERRATA.md / section 3: at lower speeds the influence of k_x between 10 and
    # 100 MN/m becomes small; measured as the relative range max/min - 1.
    kx = np.geomspace(10e6, 100e6, 8)
    for ky in (4e6, 7e6, 10e6):
        spread = [np.ptp(a) / a.min() for a in (_rear_rms_vs_kx(ky, v, kx) for v in (100, 150, 200))]
        assert spread[0] < spread[1] < spread[2]


def test_acceleration_psd_is_omega4_G_H2_in_per_hz_form():
    # eq. (17) converted to one-sided per Hz (ERRATA.md): 2 * omega^4 G(omega) |H|^2.
    f = np.array([1.0, 3.0, 7.0])
    w = 2 * np.pi * f
    H = frequency_response(Y32, V200, f).points
    G = PSD.temporal(w, V200)
    np.testing.assert_allclose(acceleration_psd(Y32, V200, PSD, f), 2 * (w**4 * G)[:, None] * np.abs(H) ** 2,
                               rtol=1e-13)
