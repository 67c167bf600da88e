"""Band-limited interpolation of a coarse periodic profile onto the integration grid (the streamed spectral track).

A spectral track carries only the harmonics of the statistics band, so it is
synthesised on a grid R times coarser than the integration grid (one inverse
FFT per realisation, R times less memory) and interpolated chunk by chunk onto
the fine grid by a windowed sinc:

    eta(x) = sum_m eta_c[m] g(x / dx_c - m),   g(t) = sinc(t) w(t / h),  ``|t|`` <= h,

w the Kaiser window of half-width h coarse samples. g(0) = 1 and g(j) = 0 at the
other integers, so the fine samples on coarse nodes are the coarse samples
themselves. By Poisson's formula a coarse harmonic at spatial frequency nu
(``|nu dx_c|`` < 1/2) becomes the harmonics nu + j / dx_c, j = 0, +-1, ..., with the
real amplitudes G(nu dx_c + j), G the Fourier transform of g
(:meth:`BandLimitedInterpolator.gain`): j = 0 is the track itself (G within
1.3e-5 of 1 up to 0.3 / dx_c), the others are images above 0.7 / dx_c
(G below 1.4e-5). The exact expectation of a run takes both into account
(:func:`simulator.engine.ensemble.expected_mean_square`).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

#: The highest synthesised spatial frequency is at most this fraction of the coarse rate 1 / dx_c.
BAND_FRACTION = 0.3
#: Half-width h of the kernel [coarse samples]: 16 taps per fine sample.
HALF_WIDTH = 8
#: Kaiser window parameter: ``|G - 1|`` below 1.3e-5 up to 0.3 / dx_c and ``|G|`` below 1.4e-5 from 0.7 / dx_c
#: on (the transition 0.3 .. 0.7 / dx_c; measured by the tests).
KAISER_BETA = 10.06
#: Below this factor the track is synthesised on the integration grid itself (no interpolation).
MIN_FACTOR = 4
#: Images j = +-1 .. +-IMAGES enter the exact expectation (further ones are below 1e-10 in power).
IMAGES = 2


def kernel(t) -> np.ndarray:
    """g(t) = sinc(t) I0(beta sqrt(1 - (t/h)^2)) / I0(beta) for ``|t|`` <= h, else 0 (t in coarse samples)."""
    from scipy.special import i0  # numpy's i0 is 20 times slower

    t = np.asarray(t, dtype=float)
    u = np.clip(1.0 - (t / HALF_WIDTH) ** 2, 0.0, None)
    w = i0(KAISER_BETA * np.sqrt(u)) / i0(KAISER_BETA)
    return np.where(np.abs(t) <= HALF_WIDTH, np.sinc(t) * w, 0.0)


def exact_gain(phi) -> np.ndarray:
    """G(phi) by Gauss-Legendre with 24 nodes on each unit interval of [0, h] (g is even and smooth
    inside each interval: exact to rounding)."""
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    x, w = np.polynomial.legendre.leggauss(24)
    edges = np.arange(0, HALF_WIDTH)
    t = (edges[:, None] + 0.5 * (x[None, :] + 1.0)).ravel()
    gt = kernel(t) * np.tile(w, edges.size)  # 2 x (1/2 per interval): both halves of the even kernel
    out = np.empty_like(phi)
    for i0 in range(0, phi.size, 4096):  # bounded memory
        out[i0:i0 + 4096] = np.cos(2 * math.pi * np.outer(phi[i0:i0 + 4096], t)) @ gt
    return out


_SPLINE_TOP = IMAGES + 1.0


@functools.lru_cache(maxsize=1)
def _gain_spline():
    from scipy.interpolate import CubicSpline

    grid = np.linspace(0.0, _SPLINE_TOP, int(4096 * _SPLINE_TOP) + 1)
    return CubicSpline(grid, exact_gain(grid), bc_type=((1, 0.0), "not-a-knot"))  # G is even: G'(0) = 0


@dataclasses.dataclass(frozen=True)
class BandLimitedInterpolator:
    """The windowed-sinc interpolator onto a grid ``factor`` times finer.

    Attributes
    ----------
    factor : int
        R = dx_c / dx, fine samples per coarse sample.
    """

    factor: int

    @functools.cached_property
    def taps(self) -> np.ndarray:
        """(R, 2h) weights: fine sample n = m R + p is sum_t taps[p, t] eta_c[m - h + 1 + t]."""
        R, h = self.factor, HALF_WIDTH
        p = np.arange(R)[:, None] / R
        t = np.arange(2 * h)[None, :] - (h - 1)
        return np.ascontiguousarray(kernel(p - t))

    def gain(self, phi) -> np.ndarray:
        """G(phi) = integral g(t) exp(-2 pi i phi t) dt (real: g is even), phi in cycles per coarse sample.

        Below ``|phi|`` = IMAGES + 1 from a cubic spline through :func:`exact_gain` at
        steps of 1/4096 (its error, below 1e-11, is checked against the quadrature in
        the tests); beyond, the quadrature itself.
        """
        phi = np.abs(np.atleast_1d(np.asarray(phi, dtype=float)))
        out = np.empty_like(phi)
        near = phi <= _SPLINE_TOP
        out[near] = _gain_spline()(phi[near])
        if not near.all():
            out[~near] = exact_gain(phi[~near])
        return out

    def __call__(self, coarse: np.ndarray, start: int, n: int, out: np.ndarray | None = None) -> np.ndarray:
        """Fine samples start .. start + n - 1 (n, lanes) of the periodic coarse profiles ``coarse`` (N_c, lanes)."""
        from simulator.track._kernels import interpolate_rows

        if out is None:
            out = np.empty((n, coarse.shape[1]))
        interpolate_rows(coarse, self.taps, self.factor, int(start), out[:n])
        return out[:n]


def coarse_factor(fine_samples_per_period: int, k_hi: int, max_fraction: float = BAND_FRACTION) -> int:
    """The largest R dividing the fine samples per period with k_hi R / N <= max_fraction; 1 below MIN_FACTOR.

    The coarse grid must divide the period (the profile is periodic on it), and
    the highest harmonic k_hi must stay below ``max_fraction`` of the coarse rate.
    """
    N = int(fine_samples_per_period)
    r_max = int(math.floor(max_fraction * N / max(k_hi, 1) + 1e-9))
    for R in range(min(r_max, N), MIN_FACTOR - 1, -1):
        if N % R == 0:
            return R
    return 1
