"""Random track alignment synthesis from a spectrum: spectral representation and shaping filter.

Conventions
-----------
* A profile is eta(x) [m] sampled at x_j = j * dx [m], j = 0 .. n-1 (x = 0 is where
  the *rear* wheelset starts).
* The bogie centre is at x_b(t) = a + V t; the rear wheelset reads eta(x_b - a),
  the front one eta(x_b + a) (``docs/model.md``, correction 4). On an exact grid
  2a is n_a samples, so the front input is the rear one shifted by n_a samples
  and the rear wheelset sees exactly what the front one saw 2a/V seconds
  earlier (:mod:`simulator.track.inputs`).
* Seeds: realisation k of a run with root seed S draws from
  ``numpy.random.SeedSequence(S).spawn(k + 1)[k]`` (the k-th child), so it is
  the same whatever the number of realisations or workers.

Two synthesis methods:

``spectral``
    Spectral representation, eta(x) = sum_k A_k cos(Omega_k x + phi_k) with
    Omega_k = 2 pi k / L_p on a period L_p, computed by one inverse real FFT.
    A realisation is defined by (L_p, seed) alone: phase k (and amplitude
    factor k) is the k-th draw of its stream whatever the band or the grid, so
    the same seed gives the same geometry on every grid, up to the wavelengths
    both carry (common random numbers). Amplitudes are sqrt(2 S1 dOmega)
    ("deterministic", S1 the one-sided PSD per rad/m), or that times a Rayleigh
    factor of unit mean square ("random": an exactly Gaussian process).
``filter``
    The ORE spectrum is rational, so the sampled profile is exactly an
    ARMA(2,1) sequence driven by one Gaussian number per sample: streamed chunk
    by chunk, no FFT of the whole length, memory independent of the length.
    Not band-limited: it carries every wavelength down to the grid's Nyquist.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Iterator

import numpy as np

from simulator import interrupts
from simulator.errors import InputError
from simulator.track.psd import OREPSD, TrackPSD

def child_seed(seed: np.random.SeedSequence, i: int) -> np.random.SeedSequence:
    """Child i of a SeedSequence, derived without mutating it (``spawn`` counts calls)."""
    return np.random.SeedSequence(seed.entropy, spawn_key=tuple(seed.spawn_key) + (i,),
                                  pool_size=seed.pool_size)


def realisation_seeds(seed: int, n: int, start: int = 0) -> list[np.random.SeedSequence]:
    """Child seeds of realisations start .. start+n-1 of root ``seed`` (identical whatever n).

    Equal to ``SeedSequence(seed).spawn(start + n)[start:]``.
    """
    if seed < 0:
        raise InputError(f"seed {seed!r} must be an integer >= 0")
    root = np.random.SeedSequence(seed)
    return [child_seed(root, k) for k in range(start, start + n)]


# --------------------------------------------------------------------------- spectral


@dataclasses.dataclass(frozen=True)
class SpectralTrack:
    """The definition of a spectral-representation realisation family.

    Attributes
    ----------
    psd : TrackPSD
        Target PSD (its convention is honoured).
    period_m : float
        Period L_p [m]; Omega_k = 2 pi k / L_p.
    wavelength_band_m : (float, float)
        (lambda_min, lambda_max) [m]: components with lambda_min <= 2 pi / Omega_k
        <= lambda_max are synthesised.
    amplitudes : {"deterministic", "random"}
    """

    psd: TrackPSD
    period_m: float
    wavelength_band_m: tuple[float, float]
    amplitudes: str = "deterministic"

    def __post_init__(self) -> None:
        lam_min, lam_max = self.wavelength_band_m
        if not (0 < lam_min < lam_max) or not math.isfinite(lam_max):
            raise InputError(f"wavelength band {self.wavelength_band_m!r} m must satisfy "
                             "0 < lambda_min < lambda_max < inf")
        if not (math.isfinite(self.period_m) and self.period_m >= lam_max):
            raise InputError(f"track period {self.period_m!r} m must be finite and >= lambda_max = {lam_max!r} m")
        if self.amplitudes not in ("deterministic", "random"):
            raise InputError(f"amplitudes {self.amplitudes!r} must be 'deterministic' or 'random'")

    @property
    def k_range(self) -> tuple[int, int]:
        """Lowest and highest harmonic index k synthesised (inclusive)."""
        lam_min, lam_max = self.wavelength_band_m
        k_lo = max(1, math.ceil(self.period_m / lam_max - 1e-9))
        k_hi = math.floor(self.period_m / lam_min + 1e-9)
        if k_hi < k_lo:
            raise InputError(f"no harmonic of period {self.period_m:g} m falls in the wavelength band "
                             f"{self.wavelength_band_m!r} m")
        return k_lo, k_hi

    @property
    def wavenumbers(self) -> np.ndarray:
        """Omega_k [rad/m] of the synthesised components."""
        k_lo, k_hi = self.k_range
        return 2 * math.pi * np.arange(k_lo, k_hi + 1) / self.period_m

    @property
    def base_amplitudes(self) -> np.ndarray:
        """sqrt(2 S1(Omega_k) dOmega) [m], S1 the one-sided PSD per rad/m."""
        dW = 2 * math.pi / self.period_m
        return np.sqrt(2.0 * self.psd.one_sided_per_rad(self.wavenumbers) * dW)

    @property
    def band_variance(self) -> float:
        """Exact variance [m^2] of the target PSD over the synthesised band (bin edges k +- 1/2)."""
        k_lo, k_hi = self.k_range
        dW = 2 * math.pi / self.period_m
        return self.psd.variance(max(0.0, (k_lo - 0.5) * dW), (k_hi + 0.5) * dW)

    def components(self, seed: np.random.SeedSequence) -> tuple[np.ndarray, np.ndarray]:
        """Amplitudes [m] and phases [rad] of one realisation, for k in ``k_range``.

        Phase k is the k-th uniform draw of the realisation's first stream, and
        the Rayleigh factor k the k-th pair of its second stream, whatever the
        band: changing the band or the grid keeps the shared components.
        """
        k_lo, k_hi = self.k_range
        phase_seed, amp_seed = child_seed(seed, 0), child_seed(seed, 1)
        phases = np.random.default_rng(phase_seed).random(k_hi)[k_lo - 1:] * (2 * math.pi)
        amps = self.base_amplitudes
        if self.amplitudes == "random":
            # |complex normal| with E|z|^2 = 1: Rayleigh amplitudes of unit mean square.
            z = np.random.default_rng(amp_seed).standard_normal((k_hi, 2))[k_lo - 1:]
            amps = amps * np.sqrt(0.5 * (z[:, 0] ** 2 + z[:, 1] ** 2))
        return amps, phases

    def samples(self, dx: float) -> int:
        """Number of grid points per period, L_p / dx, which must be an integer."""
        n = self.period_m / dx
        N = int(round(n))
        if abs(n - N) > 1e-9 * n or N < 2:
            raise InputError(f"grid step {dx!r} m does not divide the track period {self.period_m!r} m")
        k_hi = self.k_range[1]
        if 2 * k_hi >= N:
            raise InputError(f"grid step {dx:g} m is too coarse for lambda_min = {self.wavelength_band_m[0]:g} m "
                             f"(needs dx < lambda_min / 2)")
        return N

    def profile(self, seed: np.random.SeedSequence, dx: float, n: int | None = None,
                out: np.ndarray | None = None) -> np.ndarray:
        """eta(x_j), x_j = j dx, j = 0 .. n-1 [m] (n <= one period), by one inverse real FFT.

        Parameters
        ----------
        seed : SeedSequence
            The realisation's seed (:func:`realisation_seeds`).
        dx : float
            Grid step [m]; must divide the period.
        n : int, optional
            Number of samples (default: one period).
        out : ndarray, optional
            Written in place when given (a strided column is fine).
        """
        import scipy.fft

        N = self.samples(dx)
        n = N if n is None else int(n)
        if not 0 < n <= N:
            raise InputError(f"{n} samples exceed one track period ({N} samples of {dx:g} m); "
                             "use a longer period")
        amps, phases = self.components(seed)
        k_lo, k_hi = self.k_range
        X = np.zeros(N // 2 + 1, dtype=complex)
        # irfft(X)[j] = (1/N) sum_k X_k e^{2 pi i k j / N} + c.c.; X_k = N A_k e^{i phi_k} / 2
        X[k_lo:k_hi + 1] = (0.5 * N) * amps * np.exp(1j * phases)
        eta = scipy.fft.irfft(X, N, overwrite_x=True, workers=1)
        if out is None:
            return eta[:n].copy() if n < N else eta
        out[...] = eta[:n]
        return out

    def profiles(self, seeds, dx: float, n: int, out: np.ndarray, workers: int = -1,
                 batch: int = 8, on_components=None) -> list[tuple[np.ndarray, np.ndarray]] | None:
        """Several realisations at once into the columns of ``out`` (n, >= len(seeds)) [m].

        The same numbers as :meth:`profile` per realisation (each column is its
        own inverse FFT), computed ``batch`` at a time by a multi-threaded FFT
        (``workers``, scipy.fft). Returns each realisation's (amplitudes, phases);
        with ``on_components(j, amplitudes, phases)`` they are handed over batch by
        batch instead and not kept (None is returned): a long track has many.
        """
        import scipy.fft

        N = self.samples(dx)
        if not 0 < n <= N:
            raise InputError(f"{n} samples exceed one track period ({N} samples of {dx:g} m); "
                             "use a longer period")
        k_lo, k_hi = self.k_range
        seeds = list(seeds)
        comps = []
        for b0 in range(0, len(seeds), batch):
            interrupts.check()  # (hour-long records: seconds a block)
            part = [self.components(sq) for sq in seeds[b0:b0 + batch]]
            X = np.zeros((len(part), N // 2 + 1), dtype=complex)
            for j, (amps, phases) in enumerate(part):
                X[j, k_lo:k_hi + 1] = (0.5 * N) * amps * np.exp(1j * phases)
            eta = scipy.fft.irfft(X, N, axis=-1, overwrite_x=True, workers=workers)
            out[:, b0:b0 + len(part)] = eta[:, :n].T
            del X, eta
            if on_components is None:
                comps += part
            else:
                for j, (amps, phases) in enumerate(part):
                    on_components(b0 + j, amps, phases)
        return None if on_components is not None else comps


def default_period(length_m: float, a: float) -> float:
    """Smallest 2a * M [m] covering ``length_m``, M a 5-smooth integer (fast FFT sizes).

    Any multiple of 2a is divisible by every exact grid step 2a / n_a, so one
    period serves every speed and step of a sweep (common random numbers).
    """
    import scipy.fft

    if not (math.isfinite(length_m) and length_m > 0):
        raise InputError(f"track length {length_m!r} m must be finite and > 0")
    M = scipy.fft.next_fast_len(max(1, math.ceil(length_m / (2 * a) - 1e-9)), real=True)
    return 2 * a * M


# --------------------------------------------------------------------------- filter


@dataclasses.dataclass(frozen=True)
class ARMAFilter:
    """Exact sampled form of the ORE shaping filter: an ARMA(2,1) sequence.

    eta_j = phi1 eta_{j-1} + phi2 eta_{j-2} + sigma (e_j + theta e_{j-1}),
    e_j ~ N(0, 1) independent. Its autocovariance equals the continuous
    process's R(j dx) at every lag, exactly (up to rounding).

    Attributes
    ----------
    phi1, phi2, theta, sigma : float
        Coefficients (sigma in m).
    dx : float
        Grid step [m].
    variance : float
        Stationary variance R(0) [m^2].
    lag1 : float
        R(dx) [m^2].
    """

    phi1: float
    phi2: float
    theta: float
    sigma: float
    dx: float
    variance: float
    lag1: float

    def initial_covariance(self) -> np.ndarray:
        """Covariance of (eta_{-2}, eta_{-1}, e_{-1}) in the stationary state."""
        return np.array([[self.variance, self.lag1, 0.0],
                         [self.lag1, self.variance, self.sigma],
                         [0.0, self.sigma, 1.0]])


def ore_autocovariance(psd: OREPSD, xi) -> np.ndarray:
    """Autocovariance R(xi) [m^2] of an ORE process (:meth:`simulator.track.psd.OREPSD.autocovariance`)."""
    return psd.autocovariance(xi)


def arma_filter(psd: TrackPSD, dx: float) -> ARMAFilter:
    """The exact ARMA(2,1) form of ``psd``'s two-pole shaping filter sampled at dx [m].

    The continuous process is eta = c1 m1 + c2 m2 with m_i' = -lambda_i m_i + w
    (partial fractions of the shaping filter, lambda = (Omega_r, Omega_c)). Over a step,
    m_i advance by p_i = exp(-lambda_i dx) plus noise of covariance
    Q_ik = -expm1(-(lambda_i + lambda_k) dx) / (lambda_i + lambda_k) (times the noise
    intensity). By Cayley-Hamilton, w_j = eta_j - phi1 eta_{j-1} - phi2 eta_{j-2}
    (phi1 = p1 + p2, phi2 = -p1 p2) is a moving average of order one,
    w_j = a.v_{j-1} + b.v_{j-2} with a = c, b = -(c1 p2, c2 p1); its two
    autocovariances fix theta and sigma.
    """
    sf = psd.shaping_filter()
    if sf is None:
        raise InputError(f"track method 'filter' needs a spectrum with a rational shaping filter; "
                         f"{psd.name!r} has none: use track.method = 'spectral'")
    if not (math.isfinite(dx) and dx > 0):
        raise InputError(f"grid step {dx!r} m must be finite and > 0")
    g = sf.gain
    Or, Oc = sf.poles
    lam = np.array([Or, Oc])
    c = g / (Oc - Or) * np.array([1.0, -1.0])
    p = np.exp(-lam * dx)
    s = lam[:, None] + lam[None, :]
    Q = -np.expm1(-s * dx) / s
    phi1, phi2 = p[0] + p[1], -p[0] * p[1]
    av, bv = c, -np.array([c[0] * p[1], c[1] * p[0]])
    gamma0 = av @ Q @ av + bv @ Q @ bv
    gamma1 = bv @ Q @ av
    rho = gamma1 / gamma0
    theta = (1.0 - math.sqrt(1.0 - 4.0 * rho * rho)) / (2.0 * rho) if rho != 0 else 0.0
    sigma = math.sqrt(gamma0 / (1.0 + theta * theta))
    R = psd.autocovariance([0.0, dx])
    return ARMAFilter(phi1, phi2, theta, sigma, float(dx), float(R[0]), float(R[1]))


def arma_spectrum_per_hz(filt: ARMAFilter, n) -> np.ndarray:
    """One-sided PSD per cycle/m [m^2/(cycle/m)] of the ARMA sequence at spatial frequency n [cycle/m]."""
    z = np.exp(-2j * math.pi * np.asarray(n, dtype=float) * filt.dx)
    num = filt.sigma**2 * np.abs(1 + filt.theta * z) ** 2
    den = np.abs(1 - filt.phi1 * z - filt.phi2 * z * z) ** 2
    return 2.0 * filt.dx * num / den


class FilterTrackStream:
    """Streamed ARMA(2,1) profiles for a block of realisations, chunk by chunk.

    Each realisation has its own generator from its child seed; chunk boundaries
    do not change the numbers (the recursion state and the generator carry over).
    Memory is one chunk, whatever the total length.
    """

    def __init__(self, psd: TrackPSD, dx: float, seeds: list[np.random.SeedSequence]):
        self.filter = arma_filter(psd, dx)
        self.generators = [np.random.Generator(np.random.SFC64(s)) for s in seeds]
        L = np.linalg.cholesky(self.filter.initial_covariance())
        self.state = np.empty((3, len(seeds)))
        for r, g in enumerate(self.generators):
            self.state[:, r] = L @ g.standard_normal(3)

    def next(self, n: int, out: np.ndarray | None = None) -> np.ndarray:
        """The next n samples of every realisation, shape (n, n_realisations) [m]."""
        from simulator.track._kernels import arma_fill

        R = len(self.generators)
        noise = np.empty((R, n))
        for r, g in enumerate(self.generators):
            g.standard_normal(out=noise[r])
        if out is None:
            out = np.empty((n, R))
        f = self.filter
        arma_fill(f.phi1, f.phi2, f.theta, f.sigma, noise, self.state, out)
        return out


def filter_profiles(psd: TrackPSD, dx: float, n: int, seeds, chunk: int = 1 << 20) -> Iterator[np.ndarray]:
    """Yield (m, n_realisations) chunks of streamed filter profiles, n samples in all."""
    stream = FilterTrackStream(psd, dx, list(seeds))
    done = 0
    while done < n:
        m = min(chunk, n - done)
        yield stream.next(m)
        done += m
