"""Linear stability: eigenvalues, modes and the critical speed (section 2.2 of the paper)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator.errors import InputError
from simulator.model.matrices import COORDINATES, state_space
from simulator.model.parameters import BogieParameters
from simulator.model.vehicle import as_model


def _state_matrix(p, V: float) -> np.ndarray:
    """A(V) of the paper's bogie (:class:`BogieParameters`) or of any vehicle (:mod:`simulator.model.vehicle`)."""
    model = as_model(p)
    return state_space(p, V).A if model is None else model.first_order(V)[0]


@dataclasses.dataclass(frozen=True)
class Modes:
    """Eigen-analysis of the 12-state system at one speed.

    One entry per complex-conjugate pair (the member with positive imaginary
    part) or per real eigenvalue, sorted by ascending damping ratio.

    Attributes
    ----------
    speed : float
        Forward speed [m/s].
    eigenvalues : ndarray of complex
        The eigenvalues lambda [1/s].
    frequency_hz : ndarray
        Damped frequency Im(lambda) / (2 pi) [Hz].
    natural_frequency_hz : ndarray
        Undamped natural frequency ``|lambda|`` / (2 pi) [Hz].
    damping_ratio : ndarray
        -Re(lambda) / ``|lambda|`` [-]; negative for a growing mode.
    dominant : tuple of str
        The generalised coordinate (``COORDINATES``) with the largest share of the
        displacement part of the mode shape.
    shares : ndarray, shape (n_modes, 6)
        ``|shape|^2`` per coordinate, normalised to sum to 1. Angles are scaled by
        the half wheelbase a so that they compare with lateral displacements.
    shapes : ndarray of complex, shape (n_modes, 6)
        The displacement part of each mode shape, angles scaled by a [m per m],
        normalised so that its largest component is 1 (phase 0).
    coordinates : tuple of str
        The coordinates of ``shares`` and ``shapes`` (the paper's bogie: :data:`COORDINATES`; a
        vehicle: ``<body>.<coordinate>``, angles scaled by each body's angle scale).
    mode_names : tuple of str or None
        A vehicle's modes named by body and coordinate (:func:`vehicle_mode_names`); None: the
        paper's bogie, named by :func:`mode_name`.
    """

    speed: float
    eigenvalues: np.ndarray
    frequency_hz: np.ndarray
    natural_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    dominant: tuple[str, ...]
    shares: np.ndarray
    shapes: np.ndarray | None = None
    coordinates: tuple = COORDINATES
    mode_names: tuple | None = None
    #: A vehicle's hunting mode (:func:`vehicle_hunting_mode`), None: the paper's bogie's rule below.
    hunting: int | None = None

    @property
    def hunting_index(self) -> int:
        """The hunting mode, -1 if none: a vehicle's least damped oscillatory mode in which the wheelsets
        move most; the paper's bogie's slowest-decaying oscillatory mode (the one that crosses the axis at
        V_c)."""
        if self.hunting is not None:
            return self.hunting
        osc = [i for i, f in enumerate(self.frequency_hz) if f > 0]
        return min(osc, key=lambda i: -self.eigenvalues[i].real) if osc else -1

    @property
    def names(self) -> tuple[str, ...]:
        """Each mode named by its shape (:func:`mode_name`); the slowest-decaying oscillatory one is
        the hunting mode (the one that crosses the axis at V_c)."""
        if self.mode_names is not None:
            return self.mode_names
        hunting = self.hunting_index
        return tuple(mode_name(self.shares[i], self.shapes[i] if self.shapes is not None else None,
                               hunting=i == hunting) for i in range(len(self.eigenvalues)))

    @property
    def stable(self) -> bool:
        """True when every eigenvalue has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0.0))


def eigenvalues(p: BogieParameters, V: float) -> np.ndarray:
    """All eigenvalues of the state matrix at speed V [m/s], in [1/s] (12 for the paper's bogie).

    ``p`` is the paper's :class:`BogieParameters` or any vehicle (:mod:`simulator.model.vehicle`),
    as for every function of this module.
    """
    return np.linalg.eigvals(_state_matrix(p, V))


def largest_real_part(p: BogieParameters, V: float) -> float:
    """max Re(lambda) over the eigenvalues at speed V [m/s], in [1/s]."""
    return float(eigenvalues(p, V).real.max())


def modes(p: BogieParameters, V: float) -> Modes:
    """Frequencies, damping ratios and dominant coordinates of the modes at speed V [m/s].

    A vehicle's modes (and a Maxwell element's internal states' real modes) are named by
    body and coordinate (:func:`vehicle_mode_names`); the shapes cover the coordinates q.
    """
    model = as_model(p)
    lam, vec = np.linalg.eig(_state_matrix(p, V))
    keep = lam.imag >= -1e-12 * np.abs(lam)
    n_q = 6 if model is None else model.n_q
    # A mode of a Maxwell element's strokes alone (the two yaw dampers of a bogie relaxing against
    # each other) moves no coordinate: its q and q' parts are rounding noise.
    internal = np.linalg.norm(vec[:2 * n_q], axis=0) <= 1e-8 * np.linalg.norm(vec, axis=0)
    # Real eigenvalues appear once; complex pairs keep the positive member.
    lam, vec, internal = lam[keep], vec[:n_q, keep], internal[keep]
    if model is None:
        scale = np.array([1.0, p.a, 1.0, p.a, 1.0, p.a])[:, None]
        coords = COORDINATES
    else:
        scale, coords = model.mode_scales[:, None], model.coordinates
    energy = np.abs(vec * scale) ** 2
    shares = (energy / energy.sum(axis=0)).T
    mag = np.abs(lam)
    zeta = np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 1.0)
    order = np.argsort(zeta, kind="stable")
    lam, shares, zeta, internal = lam[order], shares[order], zeta[order], internal[order]
    shapes = (vec * scale)[:, order].T
    shapes = shapes / shapes[np.arange(len(shapes)), np.abs(shapes).argmax(axis=1)][:, None]
    m = Modes(
        speed=float(V),
        eigenvalues=lam,
        frequency_hz=np.abs(lam.imag) / (2 * math.pi),
        natural_frequency_hz=np.abs(lam) / (2 * math.pi),
        damping_ratio=zeta,
        dominant=tuple(coords[i] for i in shares.argmax(axis=1)),
        shares=shares,
        shapes=shapes,
        coordinates=tuple(coords),
    )
    if model is None:
        return m
    # a mode of the strokes alone has no dominant coordinate (its shape is rounding noise)
    dominant = tuple("-" if internal[i] else d for i, d in enumerate(m.dominant))
    hunting = vehicle_hunting_mode(model, m, internal)
    return dataclasses.replace(m, mode_names=vehicle_mode_names(model, m, internal, hunting), dominant=dominant,
                               hunting=hunting)


_MOTION = {"y": "lateral", "psi": "yaw", "phi": "roll"}


def _group_shares(kinds, shares) -> dict:
    group = {}
    for j, k in enumerate(kinds):
        group[k] = group.get(k, 0.0) + shares[j]
    return group


def _body_kinds(model) -> list:
    """The kind of body (carbody, frame, wheelset) of each coordinate of a vehicle."""
    bodies = {b.name: b for b in model.vehicle.bodies}
    return [bodies[c.rsplit(".", 1)[0]].kind for c in model.coordinates]


def vehicle_hunting_mode(model, m: Modes, internal=None) -> int:
    """Index of a vehicle's hunting mode: the least damped oscillatory mode in which the wheelsets move
    most (-1: none); a carbody's low-frequency sway can be less damped at a speed without being it."""
    kinds = _body_kinds(model)
    internal = np.zeros(len(m.eigenvalues), dtype=bool) if internal is None else np.asarray(internal)
    wheel = [i for i, f in enumerate(m.frequency_hz) if f > 0 and not internal[i]
             and max((g := _group_shares(kinds, m.shares[i])), key=g.get) == "wheelset"]
    return min(wheel, key=lambda i: -m.eigenvalues[i].real) if wheel else -1


def vehicle_mode_names(model, m: Modes, internal=None, hunting: int | None = None) -> tuple[str, ...]:
    """Each mode of a vehicle named by its shape: the kind of body that moves most (carbody, frames,
    wheelsets), its motions (every coordinate kind above a quarter of that group's share), and for a
    group of several bodies whether its two largest move in phase (their dominant coordinate's phases
    within 90 degrees) or in anti-phase. "hunting: " marks the least damped oscillatory mode in
    which the wheelsets move most (the kinematic oscillation, the mode that crosses the axis at V_c;
    a carbody's low-frequency sway can be less damped at a speed without being it). A mode that
    moves no coordinate (``internal``: a Maxwell element's strokes relaxing) is named so."""
    bodies = {b.name: b for b in model.vehicle.bodies}
    owner = [c.rsplit(".", 1) for c in model.coordinates]
    kinds = _body_kinds(model)
    plural = {k: sum(1 for b in bodies.values() if b.kind == k) > 1 for k in set(kinds)}
    internal = np.zeros(len(m.eigenvalues), dtype=bool) if internal is None else np.asarray(internal)
    hunting = vehicle_hunting_mode(model, m, internal) if hunting is None else hunting
    names = []
    for i in range(len(m.eigenvalues)):
        sh, shape = m.shares[i], m.shapes[i]
        if internal[i] or not np.all(np.isfinite(sh)):
            names.append("internal: Maxwell element strokes (no coordinate moves)")
            continue
        group = _group_shares(kinds, sh)
        kind = max(group, key=group.get)
        per = {}
        for j, ((_, c), k) in enumerate(zip(owner, kinds)):
            if k == kind:
                per[c] = per.get(c, 0.0) + sh[j]
        total = sum(per.values())
        main = max(per, key=per.get)
        motion = " and ".join(_MOTION[c] for c in ("y", "psi", "phi") if per.get(c, 0.0) > 0.25 * total) or _MOTION[main]
        phase = ""
        if plural[kind]:
            cols = sorted((j for j, ((_, c), k) in enumerate(zip(owner, kinds)) if k == kind and c == main),
                          key=lambda j: -abs(shape[j]))
            if len(cols) >= 2 and abs(shape[cols[0]]) > 1e-3 and abs(shape[cols[1]]) > 1e-3:
                phase = ", in phase" if np.real(shape[cols[0]] * np.conj(shape[cols[1]])) > 0 else ", in anti-phase"
        label = kind + ("s" if plural[kind] else "")
        names.append(("hunting: " if i == hunting else "") + f"{label} {motion}{phase}")
    return tuple(names)


def mode_name(shares: np.ndarray, shape: np.ndarray | None = None, *, hunting: bool = False) -> str:
    """A mode named by its shape: the body that moves most (frame or wheelsets), lateral or yaw (or
    both, each above a quarter), and for the wheelsets whether they move in phase (their lateral
    displacements' phases within 90 degrees) or in anti-phase; "hunting: " for the hunting mode."""
    frame, wheels = shares[0] + shares[1], shares[2:].sum()
    if frame >= wheels:
        lat, yaw = shares[0], shares[1]
        body, phase = "frame", ""
    else:
        lat, yaw = shares[2] + shares[4], shares[3] + shares[5]
        body = "wheelsets"
        phase = ""
        if shape is not None:
            a, b = (shape[2], shape[4]) if lat >= yaw else (shape[3], shape[5])
            if abs(a) > 1e-3 and abs(b) > 1e-3:
                phase = ", in phase" if np.real(a * np.conj(b)) > 0 else ", in anti-phase"
    total = lat + yaw
    motion = "lateral and yaw" if min(lat, yaw) > 0.25 * total else ("lateral" if lat >= yaw else "yaw")
    return ("hunting: " if hunting else "") + f"{body} {motion}{phase}"


@dataclasses.dataclass(frozen=True)
class CriticalSpeed:
    """Result of :func:`critical_speed`.

    Attributes
    ----------
    speed : float
        Critical speed V_c [m/s]; NaN when no crossing was found in the range.
    hunting_frequency_hz : float
        Frequency of the mode that crosses the imaginary axis at V_c [Hz]; NaN
        when there is no crossing.
    found : bool
        False when every speed in the searched range is stable (or every one unstable).
    search_range : tuple of float
        The searched speeds (low, high) [m/s].
    message : str
        A human-readable account of the result.
    """

    speed: float
    hunting_frequency_hz: float
    found: bool
    search_range: tuple[float, float]
    message: str

    @property
    def speed_km_h(self) -> float:
        """Critical speed [km/h]."""
        return self.speed * 3.6


def _speed_decomposition(p: BogieParameters) -> tuple[np.ndarray, np.ndarray]:
    # The creep damping is the only speed dependence and goes as 1/V, so
    # A(V) = X + Y / V exactly; two evaluations give X and Y.
    A1, A2 = _state_matrix(p, 1.0), _state_matrix(p, 2.0)
    Y = 2.0 * (A1 - A2)
    return A1 - Y, Y


def _growth(X: np.ndarray, Y: np.ndarray, V: np.ndarray) -> np.ndarray:
    """max Re(lambda) of A = X + Y / V for stacks X, Y [n, N, N] and speeds V [n, m]."""
    A = X[:, None] + Y[:, None] / V[:, :, None, None]
    return np.linalg.eigvals(A).real.max(axis=-1)


def _critical_speeds(
    params: list[BogieParameters], v_min: float, v_max: float, n_grid: int, rtol: float
) -> list[CriticalSpeed]:
    if not (0 < v_min < v_max) or not math.isfinite(v_max):
        raise InputError(
            f"critical-speed search range ({v_min!r}, {v_max!r}) m/s must satisfy 0 < low < high"
        )
    XY = [_speed_decomposition(p) for p in params]
    X = np.stack([xy[0] for xy in XY])
    Y = np.stack([xy[1] for xy in XY])
    grid = np.geomspace(v_min, v_max, n_grid)
    growth = _growth(X, Y, np.broadcast_to(grid, (len(params), n_grid)))
    unstable = growth >= 0.0
    first = np.where(unstable.any(axis=1), unstable.argmax(axis=1), -1)
    ok = first > 0
    lo = np.where(ok, grid[np.maximum(first - 1, 0)], np.nan)
    hi = np.where(ok, grid[np.maximum(first, 0)], np.nan)
    # Vectorised bisection on every bracketed point at once: max Re(lambda) is
    # continuous but has kinks where the dominant mode changes, and bisection
    # does not mind them.
    idx = np.nonzero(ok)[0]
    while idx.size and np.any(hi[idx] - lo[idx] > rtol * lo[idx]):
        mid = 0.5 * (lo[idx] + hi[idx])
        g = _growth(X[idx], Y[idx], mid[:, None])[:, 0]
        hi[idx] = np.where(g >= 0.0, mid, hi[idx])
        lo[idx] = np.where(g >= 0.0, lo[idx], mid)
    rng = (float(v_min), float(v_max))
    out = []
    for k, p in enumerate(params):
        if first[k] == 0:
            out.append(CriticalSpeed(math.nan, math.nan, False, rng,
                                     f"unstable already at {v_min:.4g} m/s: no critical speed in the range"))
        elif first[k] < 0:
            out.append(CriticalSpeed(math.nan, math.nan, False, rng,
                                     f"stable at every speed up to {v_max:.4g} m/s ({v_max * 3.6:.4g} km/h)"))
        else:
            Vc = 0.5 * (lo[k] + hi[k])
            lam = eigenvalues(p, Vc)
            hunting = lam[np.argmax(lam.real)]
            out.append(CriticalSpeed(float(Vc), abs(hunting.imag) / (2 * math.pi), True, rng,
                                     f"critical speed {Vc:.6g} m/s ({Vc * 3.6:.6g} km/h)"))
    return out


def critical_speed(
    p: BogieParameters,
    v_min: float = 1.0,
    v_max: float = 250.0,
    n_grid: int = 60,
    rtol: float = 1e-7,
) -> CriticalSpeed:
    """Lowest speed at which the largest real part of the eigenvalues crosses zero.

    A geometric grid of ``n_grid`` speeds over [v_min, v_max] brackets the first
    sign change of max Re(lambda); bisection refines the bracket until its width
    is below ``rtol`` times V_c (the default, 1e-7, meets the 1e-6 relative
    accuracy asked of it with margin).

    Parameters
    ----------
    p : BogieParameters
    v_min, v_max : float
        Searched speed range [m/s].
    n_grid : int
        Number of bracketing speeds.
    rtol : float
        Relative width of the final bracket [-].

    Returns
    -------
    CriticalSpeed
        ``found`` is False, with NaN speed, when the whole range is stable or the
        bogie is already unstable at v_min.
    """
    return _critical_speeds([p], v_min, v_max, n_grid, rtol)[0]


def critical_speed_sweep(
    p: BogieParameters, name: str, values, **kwargs
) -> np.ndarray:
    """Critical speed [m/s] for each value of one parameter (NaN where none is found).

    Parameters
    ----------
    p : BogieParameters
        The base parameters.
    name : str
        The parameter's symbol, e.g. ``"k_x"``.
    values : array_like
        Values of the parameter, SI units.
    **kwargs
        Passed to :func:`critical_speed`.
    """
    values = np.asarray(values, dtype=float)
    params = [p.replace(**{name: float(v)}) for v in values.ravel()]
    results = _critical_speeds(params, **{**_CRITICAL_DEFAULTS, **kwargs})
    return np.array([r.speed for r in results]).reshape(values.shape)


_CRITICAL_DEFAULTS = dict(v_min=1.0, v_max=250.0, n_grid=60, rtol=1e-7)
