"""Discretisation, step choice and the kernel call of the linear model, for many realisations at once.

The methods (``"rk4"``, ``"exact"``) are entries of :data:`simulator.engine.methods.METHODS`;
this module is what every method shares: the step size (stability limit,
PSD-error rule, the exact grid), the discrete scheme's frequency response, the
kernel operands (:func:`discretise`) and the wrapper that validates, pads and
runs a kernel over lanes of realisations (:func:`advance`).

The outputs are always y = C x + D u of the state space's named outputs
(:mod:`simulator.model.outputs`), never differences.  The numba kernels live in
``simulator.engine._kernels`` and are imported lazily, so importing this
module is cheap.

Input layout (the contract with the track generator): ``eta`` has shape
(n_x, L), column l is realisation l, row j the alignment at
x_j = x_start + j dx with dx = V dt / s and s = :func:`samples_per_step`.
At step k the rear wheelset reads row s k and the front one row s k + n_a,
where 2a = n_a dx exactly (see :func:`exact_grid_dt`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from simulator.engine.methods import METHODS as _REGISTRY, get_method, rk4_stability_limit
from simulator.errors import InputError

#: Names of the integration methods (:data:`simulator.engine.methods.METHODS`).
METHODS = tuple(_REGISTRY)

__all__ = ["METHODS", "ChunkResult", "Discretisation", "advance", "check_dt", "continuous_response",
           "default_dt", "discrete_response", "discretise", "exact_grid_dt", "rk4_stability_limit", "run_lanes",
           "samples_per_step"]


def samples_per_step(method: str) -> int:
    """Track samples per time step: 2 for ``"rk4"`` (half steps), 1 for ``"exact"``."""
    return get_method(method).samples_per_step


# ----------------------------------------------------------------------------
# stability and step size
# ----------------------------------------------------------------------------
def check_dt(dt: float, ss, method: str) -> float:
    """Validate a time step [s] for ``method``; return it as a float.

    Raises
    ------
    InputError
        If dt is not finite or <= 0, or (rk4) above the RK4 stability limit of
        ``ss.A``; the one-line message gives the limit.
    """
    m = get_method(method)
    try:
        dt = float(dt)
    except (TypeError, ValueError):
        raise InputError(f"time step {dt!r} s must be a finite number > 0") from None
    if not math.isfinite(dt) or dt <= 0.0:
        raise InputError(f"time step {dt!r} s must be finite and > 0")
    lim = m.stability_limit(ss.A)
    if dt > lim:
        others = [n for n, x in _REGISTRY.items() if math.isinf(x.stability_limit(ss.A))]
        hint = f" or method {others[0]!r}" if others else ""
        raise InputError(
            f"time step {dt:.6g} s exceeds the {m.name.upper()} stability limit {lim:.6g} s "
            f"at V = {ss.speed:.6g} m/s; use dt <= {lim:.6g} s{hint}"
        )
    return dt


def exact_grid_dt(dt_max: float, a: float, V: float, method: str) -> tuple[float, int]:
    """Largest dt' <= dt_max [s] that puts the wheelbase 2a on the track grid.

    With dx = V dt' / s (s = :func:`samples_per_step`), the result satisfies
    2a = n_a dx: n_a = ceil(2a / (V dt_max / s)), dt' = s 2a / (n_a V).

    Parameters
    ----------
    dt_max : float
        Largest acceptable time step [s].
    a : float
        Half the wheelbase [m].
    V : float
        Speed [m/s].
    method : str

    Returns
    -------
    (float, int)
        dt' [s] and n_a [samples], the front wheelset's row offset.
    """
    s = samples_per_step(method)
    dt_max, a, V = float(dt_max), float(a), float(V)
    for name, val in (("dt_max", dt_max), ("a", a), ("V", V)):
        if not math.isfinite(val) or val <= 0.0:
            raise InputError(f"{name} = {val!r} must be finite and > 0")
    ratio = 2.0 * a * s / (V * dt_max)
    n_a = max(1, math.ceil(ratio * (1.0 - 1e-12)))
    dt = s * 2.0 * a / (n_a * V)
    if dt > dt_max:
        n_a += 1
        dt = s * 2.0 * a / (n_a * V)
    return dt, n_a


def common_grid_unit(offsets_m, *, rtol: float = 1e-9, max_denominator: int = 10_000) -> tuple[float, tuple]:
    """The largest length g [m] of which every wheelset offset is a whole multiple, and the multiples.

    ``offsets_m`` are the wheelsets' positions along the vehicle [m]; the offsets are measured
    from the rearmost one. Each offset's ratio to the shortest non-zero one is taken as a fraction
    p/q with q <= ``max_denominator`` that matches it within ``rtol``; with Q the least common
    multiple of the q's, g = d_min / Q times the greatest common divisor of the multiples. The
    coach's 0, 2a, 2L, 2L + 2a (a = 1.28, L = 9.5 m) give g = 0.04 m and (0, 64, 475, 539); two
    wheelsets give g = 2a and (0, 1).

    Raises
    ------
    InputError
        When no such g exists within ``max_denominator`` (offsets incommensurate to 1e-9): no
        common grid puts every wheelset's delay exactly on it, with the offending ratio named.
    """
    from fractions import Fraction

    x = [float(v) for v in offsets_m]
    if not x or not all(math.isfinite(v) for v in x):
        raise InputError(f"wheelset positions {offsets_m!r} m must be finite numbers")
    d = [v - min(x) for v in x]
    nonzero = sorted(v for v in d if v > 0.0)
    if not nonzero:
        return math.inf, tuple(0 for _ in d)
    ref = nonzero[0]
    fractions = []
    for v in d:
        f = Fraction(v / ref).limit_denominator(max_denominator)
        if abs(float(f) - v / ref) > rtol * max(1.0, v / ref):
            raise InputError(f"wheelset offsets {d!r} m have no common grid: {v:.12g} / {ref:.12g} = {v / ref!r} is no "
                             f"fraction with a denominator up to {max_denominator} (to {rtol:g}); every wheelset's "
                             "delay cannot be exact on one time grid")
        fractions.append(f)
    Q = math.lcm(*(f.denominator for f in fractions))
    multiples = [int(f * Q) for f in fractions]
    g = math.gcd(*multiples)
    multiples = [m // g for m in multiples]
    # the unit from the longest offset (the one differences of positions round least, relatively)
    return max(d) / max(multiples), tuple(multiples)


def exact_grid(offsets_m, V: float, dt_max: float, method: str) -> tuple[float, tuple]:
    """:func:`exact_grid_dt` for any number of wheelsets: the largest dt' <= dt_max [s] on whose track
    grid (dx = V dt' / s) every wheelset's offset from the rearmost is a whole number of samples.

    Returns (dt' [s], the offsets in samples). For two wheelsets at +-a this is
    :func:`exact_grid_dt` (the same dt' and n_a); the unit of the grid is :func:`common_grid_unit`.
    """
    g, multiples = common_grid_unit(offsets_m)
    if math.isinf(g):
        raise InputError(f"wheelset positions {offsets_m!r} m are all one: a vehicle needs its wheelsets apart")
    dt, n = exact_grid_dt(dt_max, g / 2.0, V, method)  # exact_grid_dt puts 2a = g on the grid
    return dt, tuple(m * n for m in multiples)


# ----------------------------------------------------------------------------
# one-step maps and discrete frequency response
# ----------------------------------------------------------------------------
def _step_maps(ss, dt: float, method: str):
    return get_method(method).step_maps(ss.A, ss.B, dt)


def _eigenbasis(M: np.ndarray):
    """(lam, V, V^-1) with M = V diag(lam) V^-1, or None when M is (nearly) defective: eigenvector
    condition number above 1e8 or a reconstruction error above 1e-10 (the modal form would lose
    digits)."""
    lam, V = np.linalg.eig(M)
    cond = np.linalg.cond(V)
    if not (np.isfinite(cond) and cond < 1e8):
        return None
    Vinv = np.linalg.inv(V)
    if np.linalg.norm(V @ np.diag(lam) @ Vinv - M) > 1e-10 * np.linalg.norm(M):
        return None
    return lam, V, Vinv


def _resolvent_apply(M: np.ndarray, z: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """X[k] = (z[k] I - M)^-1 rhs[k] for every k, by M's eigen-decomposition.

    O(n_f n) instead of one LU per frequency. Falls back to the batched solve
    when M is (nearly) defective: eigenvector condition number above 1e8 or a
    reconstruction error above 1e-10 (then the modal form would lose digits).
    """
    basis = _eigenbasis(M)
    if basis is not None:
        lam, V, Vinv = basis
        return ((rhs @ Vinv.T) / (z[:, None] - lam[None, :])) @ V.T
    n = M.shape[0]
    Z = z[:, None, None] * np.eye(n) - M
    return np.linalg.solve(Z, rhs[..., None])[..., 0]


def _phasor(w, a, V):
    """The inputs' phasor: the paper's bogie's two wheelsets at +-a (``a`` a float), or a vehicle's
    wheelsets at their positions (``a`` a sequence x_k [m]): exp(i w x_k / V)."""
    from simulator.model.frequency_response import input_phasor

    if np.ndim(a) == 0:
        return input_phasor(w, a, V)
    return np.exp(1j * np.asarray(w, dtype=float)[..., None] * np.asarray(a, dtype=float) / V)


def continuous_response(ss, f, a: float) -> np.ndarray:
    """Continuous response of the state space's outputs per unit alignment amplitude, shape (n_f, n_y).

    H(f) = C (i w I - A)^-1 B U + D U with U as in :func:`discrete_response`;
    for the frame accelerations equal to -w^2 times
    ``frequency_response(p, V, f).points`` [1/s^2].
    """
    f = np.atleast_1d(np.asarray(f, dtype=float))
    w = 2.0 * math.pi * f
    U = _phasor(w, a, ss.speed)
    X = _resolvent_apply(np.asarray(ss.A, float), 1j * w, U @ ss.B.T)
    return X @ ss.C.T + U @ ss.D.T


def discrete_response(ss, dt: float, method: str, f, a: float) -> np.ndarray:
    """Steady-state frequency response of the discrete scheme, shape (n_f, n_y).

    The state space's outputs [their unit per m of alignment amplitude] at the step
    instants when the inputs are eta_front = exp(i w (t + a/V)) and
    eta_rear = exp(i w (t - a/V)), sampled as the kernels sample them
    (V = ``ss.speed``, so the delay between the wheelsets is 2a/V).  With the
    scheme's one-step map x_{k+1} = Phi_d x_k + sum_m G_m u(t_k + c_m dt),
    (c = 0, 1/2, 1 for rk4; 0, 1 for exact):

        X = (e^{i w dt} I - Phi_d)^-1 sum_m G_m e^{i w c_m dt} U,
        H_d = C X + D U.

    Parameters
    ----------
    ss : StateSpace
    dt : float
        Time step [s].
    method : {"rk4", "exact"}
    f : array_like
        Frequencies [Hz].
    a : float
        Half the wheelbase [m].

    Returns
    -------
    ndarray of complex, shape (n_f, n_y)
        The outputs of ``ss`` (``ss.outputs``).
    """
    Phi, G = _step_maps(ss, float(dt), method)
    f = np.atleast_1d(np.asarray(f, dtype=float))
    w = 2.0 * math.pi * f
    U = _phasor(w, a, ss.speed)  # (n_f, n_inputs)
    n = Phi.shape[0]
    rhs = np.zeros((f.size, n), dtype=complex)
    for c, Gm in zip(get_method(method).nodes, G):
        rhs += np.exp(1j * w * c * dt)[:, None] * (U @ Gm.T)
    X = _resolvent_apply(Phi, np.exp(1j * w * dt), rhs)
    return X @ ss.C.T + U @ ss.D.T


def _psd_error(ss, dt, method, f, a, H2) -> float:
    Hd = discrete_response(ss, dt, method, f, a)
    return float(np.max(np.abs(np.abs(Hd) ** 2 / H2 - 1.0)))


def _error_grid(ss, f_max: float) -> np.ndarray:
    """Frequencies (0, f_max] [Hz]: a fine uniform grid plus the modes' damped frequencies."""
    f = np.linspace(0.0, f_max, 4001)[1:]
    lam = np.linalg.eigvals(ss.A)
    fd = np.abs(lam.imag) / (2.0 * math.pi)
    # a real double eigenvalue (a vehicle's two yaw dampers relaxing at k/c) splits in rounding into a
    # "pair" of imaginary part 1e-14 .. 1e-6 of its modulus: no damped frequency (its |H| there is noise)
    fd = fd[(fd > 0.0) & (fd <= f_max) & (np.abs(lam.imag) > 1e-6 * np.abs(lam))]
    return np.unique(np.concatenate([f, fd]))


def default_dt(ss, a: float, V: float, method: str, f_max: float = 20.0, tol: float = 1e-3) -> float:
    """Largest time step [s] whose acceleration PSD error stays below ``tol`` up to ``f_max``.

    The error is max over f in (0, f_max] [Hz] of ``| |H_d|^2 / |H|^2 - 1 |``, H_d
    from :func:`discrete_response`, H the continuous response; it is evaluated
    on a 4000-point grid plus the modes' damped frequencies.  For rk4 the step
    is also kept <= 0.5 x its stability limit (rk4: :func:`rk4_stability_limit`).  The exact scheme's
    error is the first-order hold of the input (about (w dt)^2/12 in the
    PSD), so it needs a smaller step than rk4 for the same tolerance.  The
    result is not on the track grid; see :func:`exact_grid_dt`.

    Parameters
    ----------
    ss : StateSpace
    a : float
        Half the wheelbase [m].
    V : float
        Speed [m/s]; must equal ``ss.speed``.
    method : {"rk4", "exact"}
    f_max : float
        Upper end of the band [Hz].
    tol : float
        Relative PSD tolerance [-].
    """
    m = get_method(method)
    if not math.isclose(float(V), ss.speed, rel_tol=1e-12):
        raise InputError(f"speed {V!r} m/s differs from the state space's {ss.speed!r} m/s")
    if not (math.isfinite(f_max) and f_max > 0 and math.isfinite(tol) and tol > 0):
        raise InputError(f"f_max = {f_max!r} Hz and tol = {tol!r} must be finite and > 0")
    f = _error_grid(ss, f_max)
    H2 = np.abs(continuous_response(ss, f, a)) ** 2
    error = _modal_error(ss, m.name, f, a, H2)
    if error is None:
        error = lambda h: _psd_error(ss, h, method, f, a, H2)  # noqa: E731
    hi = min(0.5 * m.stability_limit(ss.A), 0.25 / f_max)
    if error(hi) <= tol:
        return float(hi)
    lo = 0.5 * hi  # halve until a step passes: then err(hi) > tol >= err(lo)
    while error(lo) > tol:
        if lo < 1e-9:  # pragma: no cover - would need an absurd tolerance
            raise InputError(f"no time step reaches the PSD tolerance {tol!r}")
        hi, lo = lo, 0.5 * lo
    while hi - lo > 1e-4 * lo:
        mid = 0.5 * (lo + hi)
        if error(mid) <= tol:
            lo = mid
        else:
            hi = mid
    return float(lo)


def _modal_error(ss, method: str, f, a: float, H2: np.ndarray):
    """A scheme's PSD error as a function of the step, in A's eigenbasis (None: not for this method,
    or A too close to defective).

    A = V diag(lam) V^-1 once; every one-step map is then V diag(.) V^-1 (times B for the inputs),
    with z = lam h:

    * exact (first-order hold): Phi = e^z, g1 = (e^z - 1 - z) / (lam z), g0 = (e^z - 1) / lam - g1 on
      u(t), u(t + h): :func:`~simulator.engine.methods.foh_step_maps` without its matrix exponential;
    * rk4: Phi = 1 + z + z^2/2 + z^3/6 + z^4/24, and on u(t), u(t + h/2), u(t + h)
      h/6 (1 + z + z^2/2 + z^3/4), h/6 (4 + 2 z + z^2/2), h/6: the four stages of
      :func:`~simulator.engine.methods.rk4_step_maps` on a scalar mode.

    No matrix exponential or solve per step. It decides only the comparisons of the step search (the
    maps the kernels and the expectations use are still :func:`discrete_response`'s): over 40 random
    parameter sets, two bands and both methods the searched step was identical to the last bit, 4.6
    times faster (near the tolerance the two errors agree to 1e-9 relative; below 1e-7 both are
    rounding).
    """
    if method not in ("exact", "rk4"):
        return None
    basis = _eigenbasis(np.asarray(ss.A, float))
    if basis is None or np.any(basis[0] == 0):
        return None
    lam, V, Vinv = basis
    w = 2.0 * math.pi * np.asarray(f, dtype=float)
    U = _phasor(w, a, ss.speed)
    UB = U @ (Vinv @ ss.B).T  # (n_f, n) modal input
    CV = ss.C @ V
    DU = U @ ss.D.T

    def error(h: float) -> float:
        lh = lam * h
        e = np.exp(1j * w * h)[:, None]
        if method == "exact":
            em1 = np.expm1(lh)
            g1 = (em1 - lh) / (lam * lh)
            g0 = em1 / lam - g1
            X = (g0 + g1 * e) * UB / (e - (em1 + 1.0))
        else:
            phi = 1.0 + lh * (1.0 + lh * (0.5 + lh * (1.0 / 6.0 + lh / 24.0)))
            g0 = h / 6.0 * (1.0 + lh * (1.0 + lh * (0.5 + lh * 0.25)))
            gh = h / 6.0 * (4.0 + lh * (2.0 + 0.5 * lh))
            eh = np.exp(0.5j * w * h)[:, None]
            X = (g0 + gh * eh + (h / 6.0) * e) * UB / (e - phi)
        Hd = X @ CV.T + DU
        return float(np.max(np.abs(np.abs(Hd) ** 2 / H2 - 1.0)))

    return error



# ----------------------------------------------------------------------------
# discretisation and the kernel wrapper
# ----------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Discretisation:
    """What a kernel needs to advance the linear model by steps of ``dt``.

    Attributes
    ----------
    method : str
        The method's name (:data:`simulator.engine.methods.METHODS`).
    dt : float
        Time step [s].
    speed : float
        Forward speed V [m/s] of the state space.
    samples_per_step : int
        Track samples per step (2 for rk4, 1 for exact).
    matrices : dict of str to ndarray
        Kernel operands, C-contiguous float64.  rk4: ``ka`` = A[6:, :6],
        ``ca`` = A[6:, 6:], ``bv`` = B[6:, :] (A[:6] = [0, I] and B[:6] = 0 are
        checked); exact: ``phi`` = Phi (12, 12), ``g0``, ``g1`` = Gamma0,
        Gamma1 (12, 2), and for the kernel's shifted state w = x - Gamma1 u
        ``gw`` = Phi Gamma1 + Gamma0 (12, 2), ``dw`` = C Gamma1 + D (n_y, 2).
        Both: ``c`` (n_y, 12), ``d`` (n_y, 2).  Exact in the modal form, also
        ``t``, ``tinv`` = T, T^-1 (12, 12) with w = T z and T^-1 Phi T = Lambda
        block-diagonal (six 2x2 blocks), ``lam`` (12, 2) row i =
        Lambda[i, 2 (i // 2) : 2 (i // 2) + 2], ``gz`` = T^-1 gw (12, 2) and
        ``ct`` = C T (n_y, 12).
    step_maps : (ndarray, list of ndarray)
        The one-step map (Phi_d, [G_m]) of the scheme (see :func:`discrete_response`).
    form : str
        Which kernel :func:`advance` runs: ``"modal"`` (exact scheme in real
        block-diagonal coordinates, chosen whenever
        :func:`simulator.engine.modal.modal_form` accepts the transform) or
        ``"dense"`` (rk4, and exact otherwise).  Both compute the same map up
        to rounding.
    transform_cond : float
        cond(T) of the modal transform (nan if not ``"modal"``).
    transform_residual : float
        ``||T Lambda T^-1 - Phi||_F / ||Phi||_F`` of the modal form (nan if not ``"modal"``).
    outputs : tuple of Output
        The outputs of the rows of ``c`` (the state space's).
    """

    method: str
    dt: float
    speed: float
    samples_per_step: int
    matrices: dict
    step_maps: tuple
    form: str = "dense"
    transform_cond: float = math.nan
    transform_residual: float = math.nan
    outputs: tuple = ()

    @property
    def n_outputs(self) -> int:
        return int(self.matrices["c"].shape[0])


def discretise(ss, dt: float, method: str) -> Discretisation:
    """Prepare the kernel operands of ``method`` with time step ``dt`` [s] for the outputs of ``ss``.

    Raises
    ------
    InputError
        For a bad step (:func:`check_dt`) or method, or matrices of the wrong shape.
    """
    m = get_method(method)
    dt = check_dt(dt, ss, m.name)
    A, B = np.asarray(ss.A, float), np.asarray(ss.B, float)
    C, D = np.asarray(ss.C, float), np.asarray(ss.D, float)
    n_y = C.shape[0] if C.ndim == 2 else 0
    if A.shape != (12, 12) or B.shape != (12, 2) or n_y < 1 or C.shape != (n_y, 12) or D.shape != (n_y, 2):
        raise InputError(f"the kernels need A (12, 12), B (12, 2), C (n_y, 12), D (n_y, 2) with n_y >= 1; got "
                         f"{A.shape}, {B.shape}, {C.shape}, {D.shape}")
    maps = m.step_maps(A, B, dt)
    mats, form, cond, residual = m.operands(A, B, C, D, dt, maps)
    return Discretisation(m.name, dt, float(ss.speed), m.samples_per_step, mats, maps, form, cond, residual,
                          tuple(getattr(ss, "outputs", ())))


@dataclasses.dataclass
class ChunkResult:
    """Outputs of :func:`advance`.

    Attributes
    ----------
    x : ndarray, shape (12, L)
        State after the chunk (the array passed in, updated in place).
    sumsq : ndarray, shape (n_y, L)
        Running sum of y^2 of every output (the array passed in, if any).
    out : ndarray or None, shape (n_steps, n_y, L)
        The outputs y at the start of every step.
    states : ndarray or None, shape (n_steps, 12, L)
        States at the start of every step.
    """

    x: np.ndarray
    sumsq: np.ndarray
    out: Optional[np.ndarray]
    states: Optional[np.ndarray]


def _out_array(arg, shape, name):
    """None -> not wanted; True -> allocate; ndarray -> fill in place."""
    if arg is None or arg is False:
        return None
    if arg is True:
        return np.empty(shape)
    if not isinstance(arg, np.ndarray) or arg.shape != shape or arg.dtype != np.float64:
        raise InputError(f"{name} must be a float64 array of shape {shape}")
    if not arg.flags.writeable:
        raise InputError(f"{name} must be writeable")
    return arg


def advance(disc: Discretisation, eta, n_a: int, x, n_steps: int, *, out=None, states=None,
            sumsq=None, vmax=None, threads: Optional[int] = None) -> ChunkResult:
    """Advance L realisations by ``n_steps`` steps on their track profiles.

    Parameters
    ----------
    disc : Discretisation
        From :func:`discretise`.
    eta : ndarray, shape (n_x, L)
        Track alignment [m], one column per realisation, on the grid of
        ``disc.samples_per_step`` samples per step (see the module docstring);
        n_x >= s n_steps + 1 + n_a.  Row 0 is the rear wheelset at the first step.
    n_a : int
        Row offset of the front wheelset (2a = n_a dx).
    x : ndarray, shape (12, L)
        State at the start [m, rad, m/s, rad/s]; float64, updated in place.
    n_steps : int
        Number of steps.
    out : None, True or ndarray (n_steps, n_y, L), optional
        The outputs at the start of every step: None skips them, True
        allocates, an array is filled.
    states : None, True or ndarray (n_steps, 12, L), optional
        States at the start of every step, same convention.
    sumsq : ndarray (n_y, L), optional
        Accumulator of y^2 over the steps, updated in place; a zero one is
        allocated if None.
    vmax : ndarray (2, L), optional
        Running maxima, updated in place, of ``|y_i - eta_i|`` (row 0) and of the
        lateral creepage ``|y_i'/V - alpha_i|`` (row 1) over both wheelsets and the
        steps (the validity warnings); None skips them.
    threads : int, optional
        numba threads for this call (restored afterwards); default: numba's
        current setting.

    Returns
    -------
    ChunkResult

    Notes
    -----
    The kernel works on blocks of ``LANES`` (32) lanes; if L is not a multiple
    of it, ``eta`` and the outputs are copied into zero-padded arrays (pass
    L a multiple of 32, C-contiguous float64, to avoid the copies).  Results
    for a realisation do not depend on L, the padding or the thread count.
    """
    if not isinstance(disc, Discretisation):
        raise InputError("disc must come from integrators.discretise()")
    method = get_method(disc.method)

    def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
        method.run(disc.form, disc.matrices, disc.dt, x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out,
                   want_states, want_vmax, 1.0 / disc.speed)

    return run_lanes(call, disc.samples_per_step, disc.n_outputs, disc.method, eta, n_a, x, n_steps, out=out,
                     states=states, sumsq=sumsq, vmax=vmax, threads=threads)


def run_lanes(call, s: int, n_y: int, label: str, eta, n_a: int, x, n_steps: int, *, out=None, states=None,
              sumsq=None, vmax=None, threads: Optional[int] = None, n_states: int = 12) -> ChunkResult:
    """Validate, pad to whole lane blocks and run ``call`` (a kernel over lanes): what every model's advance shares.

    ``call(x, eta, n_a, n_steps, out, states, sumsq, vmax, want_out, want_states, want_vmax)``
    receives C-contiguous float64 arrays whose lane axis is a multiple of the
    kernels' ``LANES``; ``s`` is the track samples per step and ``n_y`` the
    number of outputs, ``n_states`` the number of states (12 for the paper's bogie; a vehicle's
    :attr:`~simulator.model.vehicle.VehicleModel.n_states`). The other arguments are those of
    :func:`advance`.
    """
    eta = np.asarray(eta)
    if eta.ndim != 2 or eta.dtype != np.float64:
        raise InputError(f"eta must be a 2-D float64 array (n_x, L), got {eta.dtype} {eta.shape}")
    n_x, L = eta.shape
    if isinstance(n_a, bool) or int(n_a) != n_a or n_a < 0:
        raise InputError(f"n_a = {n_a!r} must be an integer >= 0")
    if isinstance(n_steps, bool) or int(n_steps) != n_steps or n_steps < 0:
        raise InputError(f"n_steps = {n_steps!r} must be an integer >= 0")
    n_a, n_steps = int(n_a), int(n_steps)
    need = s * n_steps + 1 + n_a
    if n_steps > 0 and n_x < need:
        raise InputError(f"eta has {n_x} rows; {n_steps} {label} steps with n_a = {n_a} need {need}")
    if not isinstance(x, np.ndarray) or x.shape != (n_states, L) or x.dtype != np.float64 or not x.flags.writeable:
        raise InputError(f"x must be a writeable float64 array of shape ({n_states}, {L})")
    if sumsq is None:
        sumsq = np.zeros((n_y, L))
    elif not isinstance(sumsq, np.ndarray) or sumsq.shape != (n_y, L) or sumsq.dtype != np.float64:
        raise InputError(f"sumsq must be a float64 array of shape ({n_y}, {L})")
    if vmax is not None and (not isinstance(vmax, np.ndarray) or vmax.shape != (2, L) or vmax.dtype != np.float64):
        raise InputError(f"vmax must be a float64 array of shape (2, {L})")
    out = _out_array(out, (n_steps, n_y, L), "out")
    states = _out_array(states, (n_steps, n_states, L), "states")
    if n_steps == 0 or L == 0:
        return ChunkResult(x, sumsq, out, states)

    from simulator.engine import _kernels

    lanes = _kernels.LANES
    Lp = -(-L // lanes) * lanes
    pad = Lp != L

    def work(a, shape):  # a C-contiguous array of the padded shape for the kernel
        if a is None:
            return np.empty(shape[:-1] + (0,)) if len(shape) == 3 else None
        if not pad and a.flags.c_contiguous:
            return a
        buf = np.zeros(shape)
        buf[..., :L] = a
        return buf

    # (a read-only eta would be a different numba type, i.e. another compilation: copy it)
    direct = not pad and eta.flags.c_contiguous and eta.flags.writeable
    eta_k = eta if direct else work(eta[:need], (need, Lp))
    x_k = work(x, (n_states, Lp))
    sq_k = work(sumsq, (n_y, Lp))
    out_k = work(out, (n_steps if out is not None else 0, n_y, Lp))
    st_k = work(states, (n_steps if states is not None else 0, n_states, Lp))
    vm_k = work(vmax, (2, Lp)) if vmax is not None else np.zeros((2, 0))

    if threads is not None and (isinstance(threads, bool) or int(threads) != threads
                                or not 1 <= threads <= _kernels.max_threads()):
        raise InputError(f"threads = {threads!r} must be an integer in 1..{_kernels.max_threads()}")
    with _kernels.threads(threads):
        call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, out is not None, states is not None,
             vmax is not None)
    for dst, src in ((x, x_k), (sumsq, sq_k), (out, out_k), (states, st_k), (vmax, vm_k)):
        if dst is not None and src is not dst:
            dst[...] = src[..., :L]
    return ChunkResult(x, sumsq, out, states)
