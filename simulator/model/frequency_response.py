"""Frequency-domain solution, eqs. (15)-(24): response, PSD and r.m.s. of any output.

The paper computes the frame's lateral acceleration (eqs. 17-18); the same
solution gives every output of :mod:`simulator.model.outputs`: with the
coordinates' response H_q (eq. 24) and the input phasor U, an output
y = C x + D u, x = [q, q'], responds with H_y = (C_q + i omega C_v) H_q + D U;
a frame acceleration with -omega^2 P H_q (eq. 17).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from simulator.errors import InputError
from simulator.model.matrices import (
    damping_matrix,
    input_matrix,
    mass_matrix,
    output_matrix,
    stiffness_matrix,
)
from simulator.model.parameters import BogieParameters
from simulator.model.vehicle import as_model

if TYPE_CHECKING:  # the spectra live in the layer above (simulator.track); any object with their interface works
    from simulator.track.psd import TrackPSD

#: Default band of interest [Hz]: the paper integrates eq. (18) over 0-20 Hz.
DEFAULT_BAND_HZ = (0.0, 20.0)


def _frequencies(f) -> np.ndarray:
    f = np.atleast_1d(np.asarray(f, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError("frequencies must be a 1-D array of finite values >= 0 Hz")
    return f


@dataclasses.dataclass(frozen=True)
class FrequencyResponse:
    """Complex response per unit irregularity amplitude, eq. (24).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_f,)
        Frequencies f [Hz]; omega = 2 pi f.
    coordinates : ndarray of complex, shape (n_f, 6)
        H for q = [y_b, alpha_b, y_1, alpha_1, y_2, alpha_2] [m/m, rad/m].
    points : ndarray of complex, shape (n_f, 3)
        H of the frame's lateral displacement at centre, above the front and
        above the rear wheelset [m/m]; multiply by -omega^2 for acceleration.
    speed : float
        Forward speed V [m/s].
    """

    frequency_hz: np.ndarray
    coordinates: np.ndarray
    points: np.ndarray
    speed: float

    @property
    def omega(self) -> np.ndarray:
        """Angular frequency [rad/s]."""
        return 2.0 * math.pi * self.frequency_hz


def frequency_response(p: BogieParameters, V: float, f) -> FrequencyResponse:
    """Solve eq. (20) for every frequency at once (eqs. 19-24).

    The track alignment eta(x) = eta_0 exp(i Omega x) reaches the front wheelset
    a/V before the bogie centre and the rear one a/V after it, so
    u = eta_0 [exp(+i omega a/V), exp(-i omega a/V)] (eq. 22 as corrected).

    Parameters
    ----------
    p : BogieParameters
    V : float
        Forward speed [m/s].
    f : array_like
        Frequencies [Hz].

    Returns
    -------
    FrequencyResponse
    """
    f = _frequencies(f)
    w = 2.0 * math.pi * f
    model = as_model(p)
    if model is not None:
        X = vehicle_state_response(model, V, f)
        q = X[:, :model.n_q]
        return FrequencyResponse(f, q, q @ _point_matrix(model).T, float(V))
    M, C, K, E = mass_matrix(p), damping_matrix(p, V), stiffness_matrix(p), input_matrix(p)
    Z = -(w**2)[:, None, None] * M + 1j * w[:, None, None] * C + K
    u = input_phasor(w, p.a, V)  # (n_f, 2)
    F = u @ E.T  # (n_f, 6)
    q = np.linalg.solve(Z, F[..., None])[..., 0]
    return FrequencyResponse(f, q, q @ output_matrix(p).T, float(V))


def _point_matrix(model) -> np.ndarray:
    """(n_points, n_q): the lateral displacement of a vehicle's acceleration points over q."""
    from simulator.model.vehicle import coordinate_index, point_jacobian

    index = coordinate_index(model.vehicle)
    pts = model.vehicle.points
    return np.array([point_jacobian(model.vehicle, p.body, p.point, index)[1] for p in pts]).reshape(len(pts),
                                                                                                   model.n_q)


def vehicle_state_response(model, V: float, f) -> np.ndarray:
    """X (n_f, n_x): the state x = [q, q', s] of a vehicle per unit alignment amplitude at its
    reference point, X = (i w I - A)^-1 B U, U_k = exp(i w x_k / V) (wheelset k at x_k).

    Solved in A's eigenbasis (one decomposition for every frequency), or frequency by frequency
    when the eigenvectors are ill-conditioned (cond > 1e8).
    """
    f = _frequencies(f)
    w = 2.0 * math.pi * f
    A, B = model.first_order(V)
    rhs = model.input_phasor(w, V) @ B.T
    z = 1j * w
    lam, vec = np.linalg.eig(A)
    if np.isfinite(cond := np.linalg.cond(vec)) and cond < 1e8:
        return ((rhs @ np.linalg.inv(vec).T) / (z[:, None] - lam[None, :])) @ vec.T
    Z = z[:, None, None] * np.eye(A.shape[0]) - A
    return np.linalg.solve(Z, rhs[..., None])[..., 0]


def _vehicle_outputs(model, V: float, f, outputs):
    """(outputs, H_y (n_f, n_y)) of a vehicle's selected outputs: C X + D U."""
    ss = model.state_space(V, outputs)
    X = vehicle_state_response(model, V, f)
    U = model.input_phasor(2.0 * math.pi * _frequencies(f), V)
    return ss.outputs, X @ ss.C.T + U @ ss.D.T


def input_phasor(w, a: float, V: float) -> np.ndarray:
    """U = [exp(+i w a/V), exp(-i w a/V)] (n_f, 2): the two wheelsets' inputs per unit eta_0 (eq. 19).

    The alignment eta_0 exp(i w t) at the bogie centre reaches the front
    wheelset a/V earlier and the rear one a/V later (``docs/model.md``).
    """
    phase = np.asarray(w, dtype=float) * a / V
    return np.stack([np.exp(1j * phase), np.exp(-1j * phase)], axis=-1)


def input_combination_zeros(p: BogieParameters, V: float, f_max: float) -> np.ndarray:
    """Zeros f_n = (2n+1) V / (4a) of cos(omega a / V) up to f_max [Hz] (section 3).

    These are the geometric-filter minima of the symmetric part of the input.
    """
    f0 = V / (4.0 * p.a)
    n = np.arange(0, int(f_max / (2 * f0)) + 2)
    fn = (2 * n + 1) * f0
    return fn[fn <= f_max]


def acceleration_psd(p: BogieParameters, V: float, psd: TrackPSD, f) -> np.ndarray:
    """One-sided acceleration PSD per Hz [(m/s^2)^2/Hz] at centre, front, rear, shape (n_f, 3).

    Eq. (17), G_b = omega^4 G(omega) ``|H|^2``, converted to a one-sided density per
    Hz in the PSD's convention, so that the mean square is its plain integral
    over f (``psd.one_sided_per_hz``; for ``paper`` this is 2 G_b(2 pi f)).
    """
    resp = frequency_response(p, V, f)
    w4 = resp.omega**4
    return (w4 * psd.one_sided_per_hz(resp.frequency_hz, V))[:, None] * np.abs(resp.points) ** 2


def displacement_psd(p: BogieParameters, V: float, psd: TrackPSD, f) -> np.ndarray:
    """One-sided displacement PSD per Hz [m^2/Hz] at centre, front, rear, shape (n_f, 3)."""
    resp = frequency_response(p, V, f)
    return psd.one_sided_per_hz(resp.frequency_hz, V)[:, None] * np.abs(resp.points) ** 2


@dataclasses.dataclass(frozen=True)
class OutputResponse:
    """Complex response of named outputs per unit irregularity amplitude.

    Attributes
    ----------
    frequency_hz : ndarray (n_f,)
    values : ndarray of complex (n_f, n_y)
        H_y [output unit per m of alignment amplitude at the bogie centre].
    outputs : tuple of Output
    speed : float
        [m/s]
    """

    frequency_hz: np.ndarray
    values: np.ndarray
    outputs: tuple
    speed: float

    def __getitem__(self, name: str) -> np.ndarray:
        """The response (n_f,) of one output by name."""
        return self.values[:, [o.name for o in self.outputs].index(name)]


def _groups(p: BogieParameters, V: float, f, need_kinematic: bool):
    """(response, acceleration group (n_f, 3) or None, kinematic group (n_f, 12) or None).

    The frame accelerations and the other outputs are formed as two fixed
    groups (their values do not depend on the selection)."""
    from simulator.model.outputs import kinematic_rows

    resp = frequency_response(p, V, f)
    kin = None
    if need_kinematic:
        Ck, Dk = kinematic_rows(p, V)
        X = np.concatenate([resp.coordinates, 1j * resp.omega[:, None] * resp.coordinates], axis=1)
        kin = X @ Ck.T + input_phasor(resp.omega, p.a, V) @ Dk.T
    return resp, kin


def _selection(outputs):
    from simulator.model.outputs import as_outputs, output_index

    outs = as_outputs(outputs)
    idx = output_index(outs)
    return outs, idx, bool(np.any(idx >= 3))


def output_response(p: BogieParameters, V: float, f, outputs=None) -> OutputResponse:
    """Frequency response of the selected outputs (default: the three frame accelerations).

    Parameters
    ----------
    p : BogieParameters
    V : float
        Speed [m/s].
    f : array_like
        Frequencies [Hz].
    outputs : None, "all", str or sequence
        :func:`simulator.model.outputs.resolve_outputs`.
    """
    model = as_model(p)
    if model is not None:
        outs, H = _vehicle_outputs(model, V, f, outputs)
        return OutputResponse(_frequencies(f), H, outs, float(V))
    outs, idx, need_kin = _selection(outputs)
    resp, kin = _groups(p, V, f, need_kin)
    acc = -(resp.omega**2)[:, None] * resp.points
    values = np.concatenate([acc, kin], axis=1) if kin is not None else acc
    return OutputResponse(resp.frequency_hz, values[:, idx], outs, float(V))


def output_psd(p: BogieParameters, V: float, psd: TrackPSD, f, outputs=None) -> np.ndarray:
    """One-sided PSD per Hz (n_f, n_y) of the selected outputs [unit^2/Hz].

    ``|H_y|^2`` times the track's one-sided PSD per Hz in its convention; for the
    frame accelerations exactly eq. (17), omega^4 G ``|H|^2`` (as
    :func:`acceleration_psd`).
    """
    model = as_model(p)
    if model is not None:
        _, H = _vehicle_outputs(model, V, f, outputs)
        return psd.one_sided_per_hz(_frequencies(f), V)[:, None] * np.abs(H) ** 2
    outs, idx, need_kin = _selection(outputs)
    resp, kin = _groups(p, V, f, need_kin)
    S = psd.one_sided_per_hz(resp.frequency_hz, V)
    parts = [(resp.omega**4 * S)[:, None] * np.abs(resp.points) ** 2]
    if kin is not None:
        parts.append(S[:, None] * np.abs(kin) ** 2)
    return np.concatenate(parts, axis=1)[:, idx] if len(parts) > 1 else parts[0][:, idx]


def effective_band(
    V: float, band_hz=DEFAULT_BAND_HZ, wavelength_band_m=None
) -> tuple[float, float]:
    """Frequency band [Hz] that a statistics band and a track wavelength band share.

    Parameters
    ----------
    V : float
        Speed [m/s].
    band_hz : (float, float)
        Statistics band [Hz].
    wavelength_band_m : (float, float) or None
        (lambda_min, lambda_max) [m] that the synthesised track contains; a
        wavelength lambda is seen at frequency V / lambda.
    """
    lo, hi = (float(band_hz[0]), float(band_hz[1]))
    if not (0.0 <= lo < hi) or not math.isfinite(hi):
        raise InputError(f"band {band_hz!r} Hz must satisfy 0 <= low < high < inf")
    if wavelength_band_m is not None:
        lam_min, lam_max = wavelength_band_m
        lo = max(lo, V / lam_max)
        hi = min(hi, V / lam_min)
        if lo >= hi:
            raise InputError(
                f"the track's wavelengths {wavelength_band_m!r} m reach no frequency inside {band_hz!r} Hz "
                f"at {V:.4g} m/s"
            )
    return lo, hi


def _quadrature(p: BogieParameters, V: float, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Nodes [Hz] and weights for integrating a response PSD over [lo, hi].

    Gauss-Legendre (10 nodes) on sub-intervals whose breakpoints are a uniform
    grid plus a geometric ladder around every mode's damped frequency: near the
    critical speed the hunting peak's bandwidth shrinks towards zero and a
    uniform grid alone would miss it.
    """
    from simulator.model.stability import eigenvalues

    breaks = [np.linspace(lo, hi, 201)]
    ladder = np.geomspace(0.01, 100.0, 25)
    ratio = ladder[1] / ladder[0]
    spacing = (hi - lo) / 200
    for lam in eigenvalues(p, V):
        if lam.imag <= 0:
            continue
        fd, half_bw = lam.imag / (2 * math.pi), max(-lam.real / (2 * math.pi), 1e-12)
        rungs = ladder
        if 100.0 * half_bw < spacing:
            # A peak narrower than the uniform grid (very near V_c): the ladder goes on, in the same
            # ratio, until it meets the grid, or the tail between would fall on one wide panel
            # (8.9e-5 too low at 1e-5 below V_c). Elsewhere the ladder, and so every number, is as it was.
            extra = math.ceil(math.log(spacing / (100.0 * half_bw)) / math.log(ratio))
            rungs = np.concatenate([ladder, 100.0 * ratio ** np.arange(1, extra + 1)])
        breaks.append(fd + half_bw * np.concatenate([-rungs, [0.0], rungs]))
    b = np.unique(np.clip(np.concatenate(breaks), lo, hi))
    b = b[np.concatenate([[True], np.diff(b) > 1e-12 * max(hi, 1.0)])]
    x, w = np.polynomial.legendre.leggauss(10)
    mid, half = 0.5 * (b[1:] + b[:-1]), 0.5 * np.diff(b)
    nodes = (mid[:, None] + half[:, None] * x).ravel()
    weights = (half[:, None] * w).ravel()
    return nodes, weights


@dataclasses.dataclass(frozen=True)
class OutputRMS:
    """Frequency-domain r.m.s. of named outputs (eq. 18 generalised).

    Attributes
    ----------
    outputs : tuple of Output
    rms : ndarray (n_y,)
        r.m.s. of each output over the band [its unit].
    band_hz : (float, float)
        Frequency band actually integrated [Hz].
    convention : str
        PSD convention used.
    speed : float
        Speed [m/s].
    """

    outputs: tuple
    rms: np.ndarray
    band_hz: tuple[float, float]
    convention: str
    speed: float

    def as_dict(self) -> dict[str, dict]:
        """{name: {"unit": ..., "rms": ...}} (the ``outputs`` object of ``bogie predict --json``)."""
        return {o.name: {"unit": o.unit, "rms": float(v)} for o, v in zip(self.outputs, self.rms)}


def output_rms(
    p: BogieParameters,
    V: float,
    psd: TrackPSD,
    band_hz=DEFAULT_BAND_HZ,
    wavelength_band_m=None,
    outputs=None,
    weight=None,
) -> OutputRMS:
    """r.m.s. of the selected outputs over a band: sqrt(integral of the one-sided PSD per Hz).

    For the frame accelerations this is eq. (18), a_rms^2 = (1/pi) integral
    G_b d omega, in the ``paper`` convention. The quadrature is that of
    :func:`rms_acceleration` (Gauss-Legendre on breakpoints clustered around
    every mode).

    Parameters
    ----------
    p : BogieParameters
    V : float
        Speed [m/s].
    psd : TrackPSD
        Track alignment PSD (its convention is used).
    band_hz : (float, float)
        Frequency band [Hz], default 0-20 Hz as in the paper.
    wavelength_band_m : (float, float) or None
        Restrict to the wavelengths a synthesised track contains [m].
    outputs : None, "all", str or sequence
        Default: the three frame accelerations.
    weight : callable, optional
        ``weight(f)`` [1]: a power gain multiplying the PSD (a filter's ``|H(f)|^2``),
        for the r.m.s. of the filtered outputs.
    """
    model = as_model(p)
    lo, hi = effective_band(V, band_hz, wavelength_band_m)
    f, w = _quadrature(p, V, lo, hi)
    if weight is not None:
        w = w * np.asarray(weight(f), dtype=float)
    if model is not None:
        outs, H = _vehicle_outputs(model, V, f, outputs)
        ms = w @ (psd.one_sided_per_hz(f, V)[:, None] * np.abs(H) ** 2)
        return OutputRMS(outs, np.sqrt(ms), (lo, hi), psd.convention, float(V))
    outs, idx, need_kin = _selection(outputs)
    resp, kin = _groups(p, V, f, need_kin)
    S = psd.one_sided_per_hz(resp.frequency_hz, V)
    # The two groups are integrated separately (same shapes whatever the selection).
    ms = [w @ ((resp.omega**4 * S)[:, None] * np.abs(resp.points) ** 2)]
    if kin is not None:
        ms.append(w @ (S[:, None] * np.abs(kin) ** 2))
    ms = np.concatenate(ms)[idx]
    return OutputRMS(outs, np.sqrt(ms), (lo, hi), psd.convention, float(V))


@dataclasses.dataclass(frozen=True)
class RMSAcceleration:
    """Frequency-domain r.m.s. lateral acceleration, eq. (18).

    Attributes
    ----------
    rms : ndarray, shape (3,)
        r.m.s. acceleration at centre, front, rear [m/s^2].
    band_hz : (float, float)
        Frequency band actually integrated [Hz].
    convention : str
        PSD convention used.
    speed : float
        Speed [m/s].
    """

    rms: np.ndarray
    band_hz: tuple[float, float]
    convention: str
    speed: float

    def as_dict(self) -> dict[str, float]:
        """{"centre": ..., "front": ..., "rear": ...} [m/s^2]."""
        return dict(zip(("centre", "front", "rear"), map(float, self.rms)))


def rms_acceleration(
    p: BogieParameters,
    V: float,
    psd: TrackPSD,
    band_hz=DEFAULT_BAND_HZ,
    wavelength_band_m=None,
) -> RMSAcceleration:
    """r.m.s. lateral acceleration of the frame at centre, front and rear, eq. (18).

    a_rms^2 = integral over the band of the one-sided acceleration PSD per Hz,
    which for the ``paper`` convention is exactly (1/pi) integral G_b d omega.

    Parameters
    ----------
    p : BogieParameters
    V : float
        Speed [m/s].
    psd : TrackPSD
        Track alignment PSD (its convention is used).
    band_hz : (float, float)
        Frequency band [Hz], default 0-20 Hz as in the paper.
    wavelength_band_m : (float, float) or None
        Restrict to the wavelengths a synthesised track contains [m].
    """
    r = output_rms(p, V, psd, band_hz, wavelength_band_m)  # the three frame accelerations
    return RMSAcceleration(r.rms, r.band_hz, r.convention, r.speed)


def peak_frequency(p: BogieParameters, V: float, f_max: float = 20.0) -> float:
    """Frequency [Hz] of the largest ``|H|`` of the frame's lateral displacement at its centre
    (a vehicle: of its first acceleration point's, the floor above the front bogie for the coach)."""
    from scipy.optimize import minimize_scalar

    from simulator.model.stability import eigenvalues

    # A coarse grid plus every mode's damped frequency: a lightly damped peak,
    # however narrow, sits next to its mode's frequency.
    fd = np.abs(eigenvalues(p, V).imag) / (2 * math.pi)
    f = np.unique(np.concatenate([np.linspace(0.01, f_max, 2001), fd[(fd > 0.01) & (fd < f_max)]]))
    model = as_model(p)
    # a vehicle without output points: its first coordinate
    part = "points" if model is None or model.points else "coordinates"
    mag = np.abs(getattr(frequency_response(p, V, f), part)[:, 0])
    i = int(np.argmax(mag))
    a, b = f[max(i - 1, 0)], f[min(i + 1, f.size - 1)]
    res = minimize_scalar(
        lambda x: -abs(getattr(frequency_response(p, V, [x]), part)[0, 0]),
        bounds=(a, b), method="bounded", options={"xatol": 1e-9},
    )
    return float(res.x)
