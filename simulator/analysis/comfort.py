"""Ride comfort of a vehicle's carbody floor, predicted from the frequency domain and simulated.

Two indices of the lateral floor acceleration (the weightings and formulas are
those of :mod:`simulator.signals.comfort`):

* **Sperling's Wz** = 4.42 a_w^0.3, a_w the r.m.s. of the acceleration weighted
  by Sperling's lateral B_y;
* **EN 12299 a_YP95**: the W_d-weighted acceleration's r.m.s. over consecutive
  windows of T = 5 s, and its 95th percentile over the record; N_MV's lateral
  term is 6 a_YP95.

Prediction (the linear model)
-----------------------------
G(f) is the one-sided acceleration PSD per Hz of a floor point
(:func:`simulator.model.frequency_response.output_psd`, the track's spectrum in
its convention), whose integral over the band is the mean square that
``bogie predict`` gives (:func:`floor_psd`; pinned by the tests). The weighted
mean square is sigma_W^2 = integral of ``|W(f)|^2`` G(f) df over the run's
effective band, on the nodes of
:func:`~simulator.model.frequency_response.output_rms` (so with W = 1 it is
``output_rms`` squared to rounding). W is the *analogue* weighting (the
standard's); the simulation filters with its bilinear transform (the measured
difference on the coach is 2e-5 to 4e-5 of the mean square: its power lies
below 3 Hz, where the warping is negligible).

A window's mean square M = (1/n) sum x_i^2 of the Gaussian weighted process
over n samples at dt has exactly E[M] = R(0) = sigma_W^2 and
Var[M] = (2/n^2) sum_i sum_j R((i - j) dt)^2
= (2/n^2) [n R(0)^2 + 2 sum_{k=1}^{n-1} (n - k) R(k dt)^2],
R(tau) = integral G_W(f) cos(2 pi f tau) df the weighted autocovariance (the
continuous form is (2/T^2) int_0^T int_0^T R(t - s)^2 ds dt). Its distribution
(a weighted sum of chi-square variables) is **approximated** by a scaled
chi-square with the same mean and variance (Satterthwaite): M ~ (sigma_W^2 / nu)
chi2_nu, nu = 2 E[M]^2 / Var[M]. The window r.m.s. is sqrt(M). The error of this
approximation is measured against the exact distribution of the Gaussian case
(:func:`exact_window_quantile`, Imhof's inversion) and against the ensemble's
windows (``window_check`` and ``window_rms_p95_m_s2`` in the results). Measured on
the coach (ORE low, 160-250 km/h, with and without yaw dampers, W_d, 5 s): the
approximate 95 % window r.m.s. is 0.10-0.56 % *below* the exact Gaussian one
(nu = 11-30; the chi-square's upper tail is a little light), and the pooled
windows of 64 x 300 s Gaussian-track ensembles lie -0.2 to +1.2 % above it
(0.3-0.8 % standard errors).

A record's a_YP95 is itself a statistic of its m windows (numpy's "linear"
percentile, position 0.95 (m - 1) among the sorted values): what is predicted is
its **expectation over records of m windows**, taking the windows as
independent draws of the approximate distribution
(:meth:`WindowDistribution.expected_sample_percentile`); adjacent windows of a
real record are weakly correlated. The 95th percentile of the window
distribution itself (an infinitely long record's a_YP95) is reported beside it
(``window_rms_p95_m_s2``).

Simulation
----------
:class:`ComfortAccumulator` streams each recorded chunk of the floor outputs
through the two digital weightings (``scipy.signal.sosfilt``, the filter state
carried across chunks), discards the first ``settling`` samples (the filters'
start transient, :func:`simulator.signals.comfort.settling_time_s`; the run's
record is lengthened by that much, so the assessed record is the requested
duration) and accumulates, per realisation, the sum of squares of every window.
Per realisation: the weighted mean square of the record (the mean of its windows'),
Wz, the window r.m.s. values and their a_P95.

Ensemble statistics: the mean over realisations with a Student-t 95 % interval
(``ci95``: mean +- t_{0.975, N-1} s / sqrt N, s the standard deviation between
realisations). The weighted r.m.s. is sqrt of the ensemble-mean mean square
(its interval the square roots of the mean square's), and Wz is 4.42 times
that r.m.s. to the 0.3 (its interval the image of the r.m.s.'s): both compare
with the prediction without the bias a mean of nonlinear per-realisation
values would carry. a_YP95 is the mean of the realisations' a_P95 with its t
interval, compared with the predicted expectation.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator import interrupts
from simulator.errors import InputError
from simulator.signals.comfort import EN12299_WINDOW_S, NMV_FACTOR

#: The weightings: key -> what it is.
WEIGHTINGS = {"sperling": "Sperling's lateral weighting B_y (Wz)", "wd": "EN 12299 / ISO 2631-1 W_d (a_YP95)"}
#: The percentile of the window r.m.s. values (EN 12299's a_P95).
PERCENTILE = 95.0
#: Residue of the filters' start transient left when the assessed record begins (amplitude).
SETTLING_RESIDUE = 1e-3
#: Two-sided confidence of the reported intervals.
CONFIDENCE = 0.95
#: ``|z|`` above which :func:`compare` calls a simulated value inconsistent with its prediction.
Z_LIMIT = 3.0
#: Sperling's ride-quality scale (Wz: label), recalled from the railway literature, not confirmed.
SPERLING_CLASSES = ((1.0, "very good"), (2.0, "good"), (2.5, "good to satisfactory"), (3.0, "satisfactory"),
                    (3.5, "satisfactory to acceptable"), (4.0, "acceptable for running"),
                    (4.5, "not acceptable for running"), (5.0, "dangerous"))
#: EN 12299 comfort classes of N_MV (upper bound: label), recalled, not confirmed.
NMV_CLASSES = ((1.5, "very comfortable"), (2.5, "comfortable"), (3.5, "medium"), (4.5, "uncomfortable"),
               (math.inf, "very uncomfortable"))
#: What the fields of the results mean (the ``conventions`` object of ``bogie comfort --json``).
CONVENTIONS = {
    "psd": "one-sided acceleration PSD per Hz, its integral over the band the mean square (bogie predict's r.m.s. "
           "squared)",
    "sperling_wz": "4.42 a_w^0.3, a_w the Sperling (B_y) weighted r.m.s. in m/s^2 (simulator.signals.comfort)",
    "wd_weighted_rms_m_s2": "r.m.s. of the W_d-weighted acceleration over the record",
    "a_yp95_m_s2": "95th percentile (numpy 'linear') of the record's window r.m.s. values of the W_d-weighted "
                   "acceleration; predicted: its expectation over records of the same number of windows, the "
                   "windows independent, each window's mean square a scaled chi-square (Satterthwaite "
                   "approximation)",
    "window_rms_p95_m_s2": "95th percentile of the window r.m.s. distribution (an infinitely long record's a_YP95); "
                           "simulated: of all windows of all realisations pooled",
    "nmv_lateral": "6 a_YP95: the lateral term of the simplified comfort index N_MV, not N_MV",
    "predicted": "the linear model's frequency domain (null with a nonlinear contact)",
    "simulated": "weighted r.m.s.: sqrt of the ensemble-mean mean square; Wz: of that r.m.s.; a_YP95 and N_MV: the "
                 "ensemble mean over realisations",
    "ci95": "95 % interval of the ensemble mean over realisations (Student t, N - 1 degrees of freedom, from the "
            "spread between realisations); for the r.m.s. and Wz the image of the mean square's interval",
    "z": "(simulated - predicted) / standard error, in the mean square for the weighted r.m.s. and Wz",
    "classes": "Sperling Wz: 1 very good, 2 good, 3 satisfactory, 4 acceptable for running, 4.5 not acceptable, "
               "5 dangerous; N_MV: < 1.5 very comfortable, 1.5-2.5 comfortable, 2.5-3.5 medium, 3.5-4.5 "
               "uncomfortable, > 4.5 very uncomfortable (both recalled, not confirmed from the standards)",
}


# ----------------------------------------------------------------------------------------------- the floor


def floor_points(model) -> tuple[tuple[str, str], ...]:
    """((floor key, output name), ...): the acceleration points of a vehicle's carbody (bodies of kind
    ``carbody``), keyed by their location (``front``, ``centre``, ``rear``).

    Raises
    ------
    InputError
        A vehicle without such points (the paper's bogie has no carbody), in one line.
    """
    from simulator.model.vehicle import as_model

    m = as_model(model)
    name = getattr(model, "name", None) or "y32-bogie"
    if m is not None:
        kinds = {b.name: b.kind for b in m.vehicle.bodies}
        pts = tuple((p.location, p.name) for p in m.points if kinds.get(p.body) == "carbody")
        keys = [k for k, _ in pts]
        if pts and len(set(keys)) == len(keys):
            return pts
        if pts:
            return tuple((n, n) for _, n in pts)  # locations repeat: the output names as keys
    raise InputError(f"vehicle {name!r} has no carbody floor points (acceleration points on a body of kind "
                     "'carbody'): ride comfort needs them; use a vehicle with a carbody, e.g. --set "
                     "vehicle.model=coach-y32")


def power_gain(weighting: str):
    """``|W(f)|^2`` of an analogue weighting (:data:`WEIGHTINGS`), f in Hz."""
    from simulator.signals.comfort import sperling_weighting, wd_weighting

    if weighting == "sperling":
        return lambda f: np.asarray(sperling_weighting(np.asarray(f, dtype=float), "lateral")) ** 2
    if weighting == "wd":
        return lambda f: np.abs(np.asarray(wd_weighting(np.asarray(f, dtype=float)))) ** 2
    raise InputError(f"weighting {weighting!r} is not one of {', '.join(WEIGHTINGS)}")


def digital_filter(weighting: str, fs: float) -> np.ndarray:
    """The weighting's digital filter (sos) at sample rate fs [Hz]; W_d needs fs > 200 Hz (refused otherwise)."""
    from simulator.signals.comfort import sperling_filter, wd_filter

    if weighting == "sperling":
        return sperling_filter(fs, "lateral")
    if weighting == "wd":
        return wd_filter(fs)
    raise InputError(f"weighting {weighting!r} is not one of {', '.join(WEIGHTINGS)}")


def floor_psd(model, V: float, psd, f, outputs) -> np.ndarray:
    """One-sided acceleration PSD per Hz (n_f, n_y) [(m/s^2)^2/Hz] of the floor outputs at frequencies f [Hz].

    :func:`simulator.model.frequency_response.output_psd`: ``|H_y|^2`` times the track's one-sided PSD per Hz
    in its convention (``paper``: 2 G(2 pi f), docs/model.md section 7), so that its integral over f is
    the mean square whose root ``bogie predict`` prints.
    """
    from simulator.model.frequency_response import output_psd

    return output_psd(model, V, psd, f, outputs)


def _nodes(model, V: float, band_hz) -> tuple[np.ndarray, np.ndarray]:
    """The quadrature of :func:`simulator.model.frequency_response.output_rms` over ``band_hz``
    (Gauss-Legendre panels clustered around every mode): the same nodes, so the same numbers."""
    from simulator.model.frequency_response import _quadrature

    lo, hi = float(band_hz[0]), float(band_hz[1])
    return _quadrature(model, V, lo, hi)


# ----------------------------------------------------------------------------------------------- distribution


@dataclasses.dataclass(frozen=True)
class WindowDistribution:
    """The (approximate) distribution of a window's mean square M of a Gaussian process.

    Attributes
    ----------
    mean_square : float
        E[M] = R(0) [(m/s^2)^2].
    variance : float
        Var[M] [(m/s^2)^4], exact for the Gaussian process sampled at the run's step.
    window_s : float
        Window length n dt [s].
    samples : int
        n.
    """

    mean_square: float
    variance: float
    window_s: float
    samples: int

    @property
    def dof(self) -> float:
        """nu = 2 E[M]^2 / Var[M] of the matching scaled chi-square (Satterthwaite)."""
        return 2.0 * self.mean_square ** 2 / self.variance if self.variance > 0 else math.inf

    def quantile_rms(self, p: float) -> float:
        """The p-quantile (0 < p < 1) of the window r.m.s. sqrt(M) [m/s^2] under the approximation."""
        from scipy.special import gammaincinv

        nu = self.dof
        if not math.isfinite(nu):
            return math.sqrt(self.mean_square)
        return math.sqrt(float(gammaincinv(0.5 * nu, p)) * 2.0 * self.mean_square / nu)

    def cdf_rms(self, a) -> np.ndarray:
        """P(sqrt(M) <= a) under the approximation: P(chi2_nu <= nu a^2 / E[M])."""
        from scipy.special import gammainc

        a = np.asarray(a, dtype=float)
        nu = self.dof
        if not math.isfinite(nu):
            return np.where(a * a >= self.mean_square, 1.0, 0.0)
        return gammainc(0.5 * nu, 0.5 * nu * a * a / self.mean_square)

    def expected_sample_percentile(self, m: int, q: float = PERCENTILE) -> float:
        """E of numpy's "linear" q-th percentile of m independent window r.m.s. values [m/s^2].

        Position h = (q/100)(m - 1) among the sorted values X_(1) <= ... <= X_(m); with j = floor(h),
        g = h - j the percentile is (1 - g) X_(j+1) + g X_(j+2). E[X_(k)] = int_0^inf [1 - I_F(x)(k, m - k + 1)] dx,
        I the regularised incomplete beta function and F the window r.m.s. distribution (order statistics of
        independent draws).
        """
        if m < 1:
            raise InputError(f"a percentile needs at least one window (got {m})")
        if not math.isfinite(self.dof):
            return math.sqrt(self.mean_square)
        h = q / 100.0 * (m - 1)
        j = int(math.floor(h + 1e-12))
        g = h - j
        out = (1 - g) * self._order_statistic(j + 1, m)
        if g > 1e-12:
            out += g * self._order_statistic(j + 2, m)
        return float(out)

    def _order_statistic(self, k: int, m: int) -> float:
        from scipy.integrate import quad
        from scipy.special import betainc

        def tail(x):
            return 1.0 - betainc(k, m - k + 1, float(self.cdf_rms(x)))

        top = self.quantile_rms(1.0 - 1e-13)
        mid = self.quantile_rms(0.5)
        a, _ = quad(tail, 0.0, mid, limit=200, epsabs=0.0, epsrel=1e-10)
        b, _ = quad(tail, mid, top, limit=200, epsabs=0.0, epsrel=1e-10)
        return a + b


def _autocovariance(f: np.ndarray, w: np.ndarray, G: np.ndarray, n: int, dt: float) -> np.ndarray:
    """R(k dt), k = 0 .. n - 1 (n, n_y): sum_j w_j G_j cos(2 pi f_j k dt), the autocovariance of a process with
    the one-sided PSD G (n_f, n_y) on quadrature nodes f [Hz] with weights w.

    By blocks of B lags, cos((k0 + k) theta) = cos(k0 theta) cos(k theta) - sin(k0 theta) sin(k theta): B + n / B
    cosines per node instead of n, and two matrix-vector products per block and output (agrees with the direct sum to 1e-15
    of R(0), measured on the coach)."""
    wg = w[:, None] * G
    out = np.empty((n, G.shape[1]))
    B = 64
    theta = 2.0 * math.pi * f * dt
    kb = np.arange(B)[:, None] * theta[None, :]
    C, S = np.cos(kb), np.sin(kb)
    for k0 in range(0, n, B):
        interrupts.check()  # (a long window: seconds)
        a = k0 * theta
        rows = min(B, n - k0)
        ca, sa = np.cos(a), np.sin(a)
        for i in range(wg.shape[1]):  # matrix-vector products: (this BLAS is slow on 3-column products)
            out[k0:k0 + rows, i] = C[:rows] @ (ca * wg[:, i]) - S[:rows] @ (sa * wg[:, i])
    return out


def window_moments(f, w, G, n: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(E[M], Var[M]) (n_y,) of the mean square M of n consecutive samples at step dt of a Gaussian process
    with the one-sided PSD G (n_f, n_y) on quadrature nodes f [Hz] with weights w.

    Var[M] = (2/n^2) [n R(0)^2 + 2 sum_{k=1}^{n-1} (n - k) R(k dt)^2] (Isserlis: Cov(x_i^2, x_j^2) = 2 R^2).
    """
    R = _autocovariance(np.asarray(f, float), np.asarray(w, float), np.asarray(G, float), int(n), float(dt))
    k = np.arange(1, n)
    var = 2.0 / n ** 2 * (n * R[0] ** 2 + 2.0 * ((n - k)[:, None] * R[1:] ** 2).sum(axis=0))
    return R[0], var


def exact_window_quantile(f, w, G, window_s: float, p: float = 0.95, dt: float = 0.01) -> float:
    """The exact p-quantile of a window's r.m.s. of a Gaussian process with one-sided PSD G (n_f,) [m/s^2].

    M = (1/n) x^T x over n = window_s / dt samples (``dt`` a resampling step for this check: 10 ms keeps
    x^2's band, twice the 20 Hz band, below its Nyquist rate) is sum_i lambda_i chi2_1 with lambda_i the
    eigenvalues of the samples' covariance (Toeplitz, R(``|i - j|`` dt)) over n; its distribution function by
    Imhof's (1961) inversion, P(M > x) = 1/2 + (1/pi) int_0^inf sin theta(u) / (u rho(u)) du,
    theta = (1/2) sum arctan(lambda_i u) - x u / 2, rho = prod (1 + lambda_i^2 u^2)^(1/4), integrated by
    Gauss-Legendre panels (16 nodes per 0.5 / E[M] in u, a quarter of the shortest period of sin theta) up to
    where the envelope 1 / (u rho) falls below 1e-13. The reference the Satterthwaite approximation is measured
    against; a law of few eigenvalues (a spectrum of one or two lines), whose envelope decays slowly, is refused.
    """
    from scipy.linalg import toeplitz
    from scipy.optimize import brentq

    n = int(round(window_s / dt))
    R = _autocovariance(np.asarray(f, float), np.asarray(w, float), np.asarray(G, float).reshape(-1, 1), n, dt)[:, 0]
    lam = np.linalg.eigvalsh(toeplitz(R)) / n
    mean = float(lam.sum())
    lam = lam[lam > 1e-12 * lam.max()] / mean  # in units of E[M]

    def log_envelope(v):
        return -math.log(v) - 0.25 * float(np.sum(np.log1p((lam * v) ** 2)))

    top = 8.0
    while log_envelope(top) > math.log(1e-13):
        top *= 2.0
        if top > 1e6:
            raise InputError(f"the window mean square has {lam.size} non-negligible eigenvalues: too few for "
                             "this inversion (its integrand decays too slowly)")
    x_gl, w_gl = np.polynomial.legendre.leggauss(16)
    edges = np.arange(0.0, top + 0.5, 0.5)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    v = (mid[:, None] + half[:, None] * x_gl).ravel()
    wv = (half[:, None] * w_gl).ravel()
    A = 0.5 * np.arctan(np.outer(v, lam)).sum(axis=1)
    env = wv / (v * np.exp(0.25 * np.log1p(np.outer(v, lam) ** 2).sum(axis=1)))

    def sf(x):  # P(M / E[M] > x)
        return 0.5 + float(np.sum(np.sin(A - 0.5 * x * v) * env)) / math.pi

    sd = math.sqrt(2.0 * float(np.sum(lam ** 2)))
    x = brentq(lambda x: sf(x) - (1.0 - p), max(1.0 - 3.0 * sd, 1e-9), 1.0 + 15.0 * sd, xtol=1e-13)
    return math.sqrt(x * mean)


# ----------------------------------------------------------------------------------------------- prediction


@dataclasses.dataclass(frozen=True)
class FloorPrediction:
    """The frequency-domain comfort of one floor point.

    Attributes
    ----------
    output : str
    mean_square : float
        Unweighted mean square over the band [(m/s^2)^2] (``bogie predict``'s r.m.s. squared).
    weighted_mean_square : dict
        {weighting: sigma_W^2} [(m/s^2)^2].
    window : WindowDistribution
        The W_d-weighted window's mean square.
    """

    output: str
    mean_square: float
    weighted_mean_square: dict
    window: WindowDistribution

    @property
    def sperling_wz(self) -> float:
        from simulator.signals.comfort import sperling_wz

        return float(sperling_wz(math.sqrt(self.weighted_mean_square["sperling"])))

    def a_yp95(self, windows: int) -> float:
        """The expected a_P95 of a record of ``windows`` windows [m/s^2]."""
        return self.window.expected_sample_percentile(windows)


def predict_floor(model, V: float, psd, band_hz, outputs, window_samples: int, dt: float) -> list[FloorPrediction]:
    """The prediction at every floor output (Output objects or names of the vehicle).

    Parameters
    ----------
    model : Vehicle
    V : float
        Speed [m/s].
    psd : TrackPSD
    band_hz : (float, float)
        The band the run's excitation holds (``plan.effective_band_hz``).
    outputs : sequence
        The floor outputs.
    window_samples, dt : int, float
        The window as the simulation forms it: n samples at step dt [s].
    """
    f, w = _nodes(model, V, band_hz)
    G = floor_psd(model, V, psd, f, outputs)
    names = [getattr(o, "name", o) for o in outputs]
    ms = w @ G
    weighted = {k: w @ (power_gain(k)(f)[:, None] * G) for k in WEIGHTINGS}
    Gw = power_gain("wd")(f)[:, None] * G
    mean, var = window_moments(f, w, Gw, window_samples, dt)
    return [FloorPrediction(n, float(ms[i]), {k: float(v[i]) for k, v in weighted.items()},
                            WindowDistribution(float(mean[i]), float(var[i]), window_samples * dt, window_samples))
            for i, n in enumerate(names)]


# ----------------------------------------------------------------------------------------------- simulation


class ComfortAccumulator:
    """A consumer of :func:`simulator.engine.ensemble.run_ensemble`: the floor outputs through both
    weightings, chunk by chunk, into per-realisation window sums of squares (filled by the run).

    Attributes
    ----------
    window_mean_square : ndarray (n_weightings, N, n_points, m)
        Each window's weighted mean square [(m/s^2)^2], weightings in the order of :data:`WEIGHTINGS`.
    """

    wants_histories = True
    wants_states = False
    name = "comfort"

    def __init__(self, plan, names, window_samples: int, windows: int, settling: int):
        self.fs = 1.0 / plan.dt
        have = [o.name for o in plan.outputs]
        self.index = [have.index(n) for n in names]
        self.sos = [digital_filter(k, self.fs) for k in WEIGHTINGS]
        self.n_w, self.m, self.settling = int(window_samples), int(windows), int(settling)
        if self.settling + self.n_w * self.m > plan.n_record:
            raise InputError(f"the record of {plan.n_record} steps is shorter than the filters' settling "
                             f"({self.settling} steps) and {self.m} windows of {self.n_w}")
        self.sums = np.zeros((len(self.sos), plan.realisations, len(self.index), self.m))
        self._zi, self._rows = None, None

    def start(self, plan) -> None:
        pass

    def accept(self, chunk) -> None:
        from scipy.signal import sosfilt

        n_r, k = len(chunk.realisations), len(self.index)
        if chunk.step0 == 0 or self._rows != chunk.realisations:
            self._zi = [np.zeros((s.shape[0], n_r * k, 2)) for s in self.sos]
            self._rows = chunk.realisations
        x = chunk.outputs[:, self.index, :].reshape(n_r * k, -1)
        n_k = x.shape[-1]
        g = chunk.step0 + np.arange(n_k) - self.settling  # sample index in the assessed record
        keep = (g >= 0) & (g < self.n_w * self.m)
        r = slice(chunk.realisations.start, chunk.realisations.stop)
        for i, sos in enumerate(self.sos):
            y, self._zi[i] = sosfilt(sos, x, axis=-1, zi=self._zi[i])
            if not keep.any():
                continue
            y2 = (y[:, keep] ** 2).reshape(n_r, k, -1)
            win = g[keep] // self.n_w
            starts = np.concatenate([[0], np.nonzero(np.diff(win))[0] + 1])
            self.sums[i, r][:, :, win[starts]] += np.add.reduceat(y2, starts, axis=-1)

    def end_block(self, block) -> None:
        self._rows = None

    def finish(self) -> None:
        pass

    @property
    def window_mean_square(self) -> np.ndarray:
        return self.sums / self.n_w


# ----------------------------------------------------------------------------------------------- statistics


def _t(n: int) -> float:
    from scipy.stats import t

    return float(t.ppf(0.5 + CONFIDENCE / 2, n - 1)) if n >= 2 else math.inf


def mean_interval(values: np.ndarray) -> tuple[float, float, tuple[float, float]]:
    """(mean, standard error, 95 % t interval) of per-realisation values (N,)."""
    v = np.asarray(values, dtype=float)
    n = v.size
    mean = float(v.mean())
    se = float(v.std(ddof=1) / math.sqrt(n)) if n >= 2 else math.nan
    h = _t(n) * se if n >= 2 else math.nan
    return mean, se, (mean - h, mean + h)


def _finite(v):
    return None if v is None or not math.isfinite(v) else float(v)


def _z(sim, pred, se):
    if pred is None or not (se > 0):
        return None
    return float((sim - pred) / se)


def floor_summary(ms_sperling: np.ndarray, window_ms: np.ndarray, pred: FloorPrediction | None,
                  gain: float = 1.0) -> dict:
    """The JSON object of one floor point from its per-realisation Sperling mean squares (N,) and W_d window
    mean squares (N, m); ``gain`` scales the simulated accelerations (1: as simulated; the tests feed a
    gain error through it)."""
    from simulator.signals.comfort import a_p95, nmv_lateral, sperling_wz

    g2 = gain * gain
    ms_s = np.asarray(ms_sperling, float) * g2
    wms = np.asarray(window_ms, float) * g2
    n, m = wms.shape
    out = {}
    # weighted r.m.s. and Wz: from the ensemble-mean mean square and its t interval
    for key, ms, weighting in (("sperling_weighted_rms_m_s2", ms_s, "sperling"),
                               ("wd_weighted_rms_m_s2", wms.mean(axis=1), "wd")):
        mean, se, (lo, hi) = mean_interval(ms)
        p = None if pred is None else pred.weighted_mean_square[weighting]
        out[key] = {"predicted": None if p is None else math.sqrt(p), "simulated": math.sqrt(mean),
                    "ci95": [math.sqrt(max(lo, 0.0)), math.sqrt(hi)] if math.isfinite(hi) else [None, None],
                    "standard_error": _finite(se / (2 * math.sqrt(mean))) if mean > 0 else None,
                    "mean_square_standard_error": _finite(se), "z": _z(mean, p, se)}
        if weighting == "sperling":
            w = out[key]
            out["sperling_wz"] = {
                "predicted": None if p is None else float(sperling_wz(math.sqrt(p))),
                "simulated": float(sperling_wz(w["simulated"])),
                "ci95": [None if v is None else float(sperling_wz(v)) for v in w["ci95"]],
                "standard_error": None if w["standard_error"] is None else
                float(0.3 * sperling_wz(w["simulated"]) * w["standard_error"] / w["simulated"]),
                "z": w["z"]}
    rms = np.sqrt(wms)
    p95 = np.asarray(a_p95(rms, axis=-1))
    mean, se, (lo, hi) = mean_interval(p95)
    p = None if pred is None else pred.a_yp95(m)
    out["a_yp95_m_s2"] = {"predicted": p, "simulated": mean, "ci95": [_finite(lo), _finite(hi)],
                          "standard_error": _finite(se), "z": _z(mean, p, se)}
    a = out["a_yp95_m_s2"]
    # (the interval's low end of a small ensemble can be negative: N_MV,y = 6 a_YP95 applied as it is)
    nmv = lambda v: None if v is None else (float(nmv_lateral(v)) if v >= 0 else NMV_FACTOR * float(v))  # noqa: E731
    out["nmv_lateral"] = {"predicted": nmv(a["predicted"]), "simulated": nmv(a["simulated"]),
                          "ci95": [nmv(v) for v in a["ci95"]]}
    # the window distribution: the chi-square approximation against the ensemble's windows
    pooled = wms.ravel()
    check = {"windows_pooled": int(pooled.size),
             "mean_square": {"predicted": None if pred is None else pred.window.mean_square,
                             "simulated": float(pooled.mean())},
             "variance_of_mean_square": {"predicted": None if pred is None else pred.window.variance,
                                         "simulated": float(pooled.var(ddof=1)) if pooled.size > 1 else None},
             "chi_square_dof": None if pred is None else pred.window.dof}
    sim_q = float(np.percentile(np.sqrt(pooled), PERCENTILE))
    out["window_rms_p95_m_s2"] = {"predicted": None if pred is None else pred.window.quantile_rms(PERCENTILE / 100),
                                  "simulated": sim_q}
    out["window_check"] = check
    return out


# ----------------------------------------------------------------------------------------------- the study


@dataclasses.dataclass
class ComfortPoint:
    """The comfort at one speed."""

    speed: float
    stable: bool
    floor: dict
    realisations: int = 0
    windows: int = 0
    window_s: float = math.nan
    record_s: float = math.nan
    settling_s: float = math.nan
    dt: float = math.nan
    raw: dict = dataclasses.field(default_factory=dict)
    predictions: dict = dataclasses.field(default_factory=dict)
    notes: list = dataclasses.field(default_factory=list)

    def as_dict(self) -> dict:
        return {"speed_km_h": round(self.speed * 3.6, 9), "stable": self.stable, "realisations": self.realisations,
                "windows": self.windows, "window_s": _finite(self.window_s), "record_s": _finite(self.record_s),
                "settling_s": _finite(self.settling_s), "dt_s": _finite(self.dt),
                "sample_rate_hz": _finite(1.0 / self.dt) if self.dt == self.dt else None,
                "floor": self.floor, "notes": list(self.notes)}


def check_window(duration_s: float, window_s: float) -> None:
    """One line when the window is not a positive number of seconds or is longer than the record."""
    if not (math.isfinite(window_s) and window_s > 0):
        raise InputError(f"--window {window_s!r} s must be finite and > 0")
    if window_s > duration_s * (1 + 1e-9):
        raise InputError(f"the window of {window_s:g} s is longer than the record of {duration_s:g} s: raise "
                         "--duration (simulation.duration_s) or shorten --window")


def record_geometry(duration_s: float, window_s: float, dt: float) -> tuple[int, int]:
    """(n, m): the window in samples at step dt (n = round(window_s / dt), its length n dt within dt/2 of
    ``window_s``) and the number m = floor(duration / window) of whole windows in the record (the assessed
    record m n dt is within m dt / 2 of m windows); refused in one line when the window is longer."""
    check_window(duration_s, window_s)
    n = max(1, int(round(window_s / dt)))
    m = int(math.floor(duration_s / window_s + 1e-9))  # whole requested windows (each n dt long)
    return n, m


@dataclasses.dataclass(frozen=True)
class SpeedSetup:
    """What a speed's run needs, resolved (and checked) before any run: the scenario at the speed, its step,
    the window (n samples), the number of windows m and the settling samples discarded."""

    scenario: object
    speed: float
    stable: bool
    dt: float = math.nan
    window_samples: int = 0
    windows: int = 0
    settling: int = 0
    note: str = ""


def setup_speed(scenario, speed_m_s: float, window_s: float = EN12299_WINDOW_S) -> SpeedSetup:
    """Check and resolve one speed (:class:`SpeedSetup`); one line when the step is too coarse for W_d or the
    window longer than the record."""
    from simulator.engine.plan import plan_from_scenario
    from simulator.model.stability import critical_speed
    from simulator.signals.comfort import WD_F2_HZ, settling_time_s

    model = scenario.vehicle_model
    names = [n for _, n in floor_points(model)]
    s = scenario.with_overrides({"speed_km_h": speed_m_s * 3.6, "simulation.outputs": names})
    if s.contact.is_linear:
        vc = critical_speed(model, v_max=900 / 3.6)
        if vc.found and speed_m_s >= vc.speed:
            return SpeedSetup(s, speed_m_s, False, note=f"at or above the linear critical speed "
                              f"{vc.speed * 3.6:.2f} km/h: the linear model has no stationary response (not computed)")
    duration = float(s["simulation.duration_s"])
    check_window(duration, window_s)  # before any planning
    dt = plan_from_scenario(s.with_overrides({"simulation.realisations": 1})).dt  # the step at this speed
    fs = 1.0 / dt
    if not fs > 2 * WD_F2_HZ:
        raise InputError(f"the run's step {dt * 1e3:.4g} ms at {speed_m_s * 3.6:.4g} km/h samples at {fs:.4g} Hz: "
                         f"W_d's {WD_F2_HZ:g} Hz band limit needs more than {2 * WD_F2_HZ:g} Hz; give --dt below "
                         f"{1e3 / (2 * WD_F2_HZ):.3g} ms")
    n_w, m = record_geometry(duration, window_s, dt)
    settle_s = max(settling_time_s(digital_filter(k, fs), fs, SETTLING_RESIDUE) for k in WEIGHTINGS)
    return SpeedSetup(s, speed_m_s, True, dt, n_w, m, int(math.ceil(settle_s / dt)))


def comfort_speed(scenario, speed_m_s: float, window_s: float = EN12299_WINDOW_S, *, threads=None, progress=None,
                  interrupted=None, keep_raw: bool = False, setup: SpeedSetup | None = None) -> ComfortPoint:
    """Simulate the scenario's ensemble at one speed and evaluate the comfort of every floor point."""
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario

    su = setup if setup is not None else setup_speed(scenario, speed_m_s, window_s)
    if not su.stable:
        return ComfortPoint(speed_m_s, False, {}, notes=[su.note])
    model = scenario.vehicle_model
    pts = floor_points(model)
    names = [n for _, n in pts]
    s, dt, n_w, m, n_settle = su.scenario, su.dt, su.window_samples, su.windows, su.settling
    linear = s.contact.is_linear
    # the record is lengthened by the filters' settling: the assessed part holds m whole windows (the
    # probe's step passed on: the automatic choice is not repeated; it is on the exact grid already)
    n_total = n_settle + m * n_w
    plan = plan_from_scenario(s, duration=n_total * dt, dt=dt)
    if plan.dt != dt or plan.n_record < n_total:  # pragma: no cover - the step is on the grid already
        raise InputError(f"the run's step {plan.dt:.6g} s is not the planned {dt:.6g} s; give --dt")
    acc = ComfortAccumulator(plan, names, n_w, m, n_settle)
    result = run_ensemble(plan, [acc], threads=threads, progress=progress, interrupted=interrupted)
    preds = {}
    if linear and plan.stationary:
        for (key, _), p in zip(pts, predict_floor(model, plan.speed, plan.psd, plan.effective_band_hz,
                                                   plan.outputs, n_w, dt)):
            preds[key] = p
    wms = acc.window_mean_square[:, :result.completed]
    floor, raw = {}, {}
    for j, (key, name) in enumerate(pts):
        ms_s = wms[0, :, j, :].mean(axis=1)
        floor[key] = {"output": name, **floor_summary(ms_s, wms[1, :, j, :], preds.get(key))}
        raw[key] = {"sperling_mean_square": ms_s, "wd_window_mean_square": wms[1, :, j, :]}
    notes = [] if linear else ["nonlinear contact: no frequency-domain prediction (predicted null)"]
    return ComfortPoint(speed_m_s, True, floor, int(result.completed), m, n_w * dt, m * n_w * dt, n_settle * dt, dt,
                        raw if keep_raw else {}, preds, notes)


@dataclasses.dataclass
class ComfortStudy:
    """The comfort over speeds (``bogie comfort``)."""

    points: list
    scenario_text: str
    model: str
    vehicle: str
    settings: dict

    def as_dict(self) -> dict:
        return {"vehicle": self.vehicle, "model": self.model, "settings": dict(self.settings),
                "conventions": dict(CONVENTIONS), "points": [p.as_dict() for p in self.points]}


def comfort_task(scenario_text: str, overrides: dict, window_s: float = EN12299_WINDOW_S,
                 threads: int | None = None, interrupted=None) -> dict:
    """One sweep point's comfort at its own speed (pure: scenario text and overrides in, the JSON of
    :meth:`ComfortPoint.as_dict` out), for ``bogie sweep --comfort`` in process or on a Dask cluster."""
    from simulator.analysis.sweep import point_scenario

    s = point_scenario(scenario_text, overrides)
    return {"overrides": dict(overrides),
            **comfort_speed(s, s.speed_m_s, window_s, threads=threads, interrupted=interrupted).as_dict()}


def comfort(scenario, speeds_m_s, window_s: float = EN12299_WINDOW_S, *, threads=None, progress=None,
            interrupted=None, keep_raw: bool = False) -> ComfortStudy:
    """The comfort at every speed [m/s].

    Raises
    ------
    InputError
        A vehicle without carbody floor points; a window longer than the record; with the linear model, no
        speed below its critical speed.
    """
    from simulator.model.stability import critical_speed

    floor_points(scenario.vehicle_model)
    speeds = [float(v) for v in speeds_m_s]
    duration = float(scenario["simulation.duration_s"])
    check_window(duration, window_s)
    if scenario.contact.is_linear:
        vc = critical_speed(scenario.vehicle_model, v_max=900 / 3.6)
        if vc.found and all(v >= vc.speed for v in speeds):
            raise InputError(f"no speed of {', '.join(f'{v * 3.6:g}' for v in speeds)} km/h is below the linear "
                             f"critical speed {vc.speed * 3.6:.2f} km/h: the linear model has no stationary "
                             "response there (lower the speeds, or use --nonlinear)")
    setups = []
    for v in speeds:  # every speed checked before any run (0.5 s a speed on the coach: polled)
        setups.append(setup_speed(scenario, v, window_s))
        interrupts.check()
    points = []
    for i, (v, su) in enumerate(zip(speeds, setups)):
        points.append(comfort_speed(scenario, v, window_s, threads=threads, interrupted=interrupted,
                                    keep_raw=keep_raw, setup=su))
        if progress is not None:
            progress(i + 1, len(speeds))
    settings = {"window_s_requested": window_s, "percentile": PERCENTILE, "confidence": CONFIDENCE,
                "duration_s": duration, "realisations": int(scenario["simulation.realisations"]),
                "seed": int(scenario["simulation.seed"]), "psd": scenario["track.psd"],
                "level": scenario.psd_level, "convention": scenario["track.convention"],
                "amplitudes": scenario["track.amplitudes"], "band_hz": list(scenario["simulation.band_hz"]),
                "settling_residue": SETTLING_RESIDUE,
                "record_note": "the assessed record is simulation.duration_s; the run records that plus the "
                               "filters' settling time, discarded. EN 12299 takes 5 min (--duration 300, 60 "
                               "windows); the default 60 s gives 12"}
    model = "linear" if scenario.contact.is_linear else "nonlinear contact"
    return ComfortStudy(points, scenario.to_toml(), model, scenario.vehicle_name, settings)
