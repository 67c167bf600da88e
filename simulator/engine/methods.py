"""The integration methods, by name: one :class:`Method` entry each.

``"rk4"``
    Classical 4-stage Runge-Kutta with the input read at the start, the
    midpoint and the end of each step (two track samples per step). Defined
    for the nonlinear contact model too.
``"exact"``
    Exact discretisation of the LTI system for a first-order-hold (piecewise
    linear) input: x_{k+1} = Phi x_k + Gamma0 u_k + Gamma1 u_{k+1},
    Phi = expm(A dt) (one track sample per step). The kernel runs it in real
    block-diagonal (modal) coordinates, Phi = T Lambda T^-1 with six 2x2 blocks
    (~2.4x fewer operations per step, :mod:`simulator.engine.modal`), and falls
    back to the dense Phi when the transform is ill-conditioned. Linear models
    only.

Each entry carries what the engine needs from it: samples of track per step
and their instants within the step, the one-step maps (for the discrete
frequency response and the automatic step), the stability limit, the kernel
operands and the kernel call. Adding a method is one entry here (and its
kernel in the generator) plus its tests; the scenario schema, ``--help`` and
the engine read :data:`METHODS`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from simulator.errors import InputError


@dataclasses.dataclass(frozen=True)
class Method:
    """An integration method of the linear kernels (and, where ``nonlinear``, of the nonlinear one).

    Attributes
    ----------
    name : str
    description : str
        One line for ``--help`` and the docs.
    samples_per_step : int
        Track samples per time step s (the track grid is dx = V dt / s).
    nodes : tuple of float
        Instants within a step, in units of dt, at which the input is read.
    nonlinear : bool
        Whether the method is defined for a nonlinear (contact) model.
    step_maps : callable
        ``step_maps(A, B, dt) -> (Phi_d, [G_m])``: the one-step map
        x+ = Phi_d x + sum_m G_m u(t + nodes[m] dt).
    stability_limit : callable
        ``stability_limit(A) -> float``: the largest stable step [s] (inf if none).
    operands : callable
        ``operands(A, B, C, D, dt, maps) -> (matrices, form, cond, residual)``:
        the kernel's operands (see :class:`simulator.engine.integrators.Discretisation`).
    run : callable
        ``run(form, matrices, dt, x, eta, n_a, n_steps, out, states, sumsq, vmax, want_out, want_states,
        want_vmax, inv_v)``: calls the compiled kernel on padded, contiguous arrays.
    """

    name: str
    description: str
    samples_per_step: int
    nodes: tuple
    nonlinear: bool
    step_maps: Callable
    stability_limit: Callable
    operands: Callable
    run: Callable


def _c(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _padded(a: np.ndarray) -> np.ndarray:
    """Output rows padded with zero rows to a multiple of the kernels' ``OUTPUT_GROUP`` (after every
    product, so the real rows keep their bits)."""
    from simulator.engine._kernels import OUTPUT_GROUP

    n = a.shape[0]
    m = -(-n // OUTPUT_GROUP) * OUTPUT_GROUP
    if m == n:
        return a
    return np.ascontiguousarray(np.vstack([a, np.zeros((m - n, a.shape[1]))]))


# --------------------------------------------------------------------------- rk4


def _rk4_amplification(z):
    return 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))


def rk4_stability_limit(A: np.ndarray) -> float:
    """Largest time step [s] for which classical RK4 is stable on x' = A x.

    The limit is the smallest, over the eigenvalues lambda of A with
    Re(lambda) < 0, of the first h > 0 at which ``|R(lambda h)|`` exceeds 1,
    R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, located by a scan and bisection
    to 1e-9 relative.  Eigenvalues with Re(lambda) >= 0 (a physically
    unstable or neutral mode, e.g. above the critical speed) are ignored: no
    step size makes the numerical solution decay there, and that is not a
    numerical instability.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix [1/s].

    Returns
    -------
    float
        The stability limit [s]; ``inf`` if no eigenvalue has Re < 0.
    """
    lam = np.linalg.eigvals(np.asarray(A, dtype=float))
    return rk4_stability_limit_of(lam)


def rk4_stability_limit_of(lam) -> float:
    """:func:`rk4_stability_limit` from the eigenvalues (or any rates lambda [1/s]) directly."""
    limit = math.inf
    # |z| along a ray never exceeds ~2.79 inside the RK4 region; scan to 3.
    s = np.linspace(0.0, 3.0, 3001)[1:]
    for lm in np.atleast_1d(lam):
        if not lm.real < 0.0:
            continue
        r = abs(lm)
        d = lm / r  # unit direction
        mag = np.abs(_rk4_amplification(s * d))
        out = np.nonzero(mag > 1.0)[0]
        if out.size == 0:  # pragma: no cover - cannot happen for Re < 0 (|R| -> inf)
            continue
        hi = s[out[0]]
        lo = s[out[0] - 1] if out[0] > 0 else 0.0
        while hi - lo > 1e-10 * hi:
            mid = 0.5 * (lo + hi)
            if abs(_rk4_amplification(mid * d)) > 1.0:
                hi = mid
            else:
                lo = mid
        limit = min(limit, lo / r)
    return float(limit)


def rk4_step_maps(A: np.ndarray, B: np.ndarray, dt: float):
    """RK4's one-step map x+ = Phi x + G0 u(t) + Gh u(t + dt/2) + G1 u(t + dt).

    Obtained by running the four stages on the basis [x | u0 | uh | u1].
    """
    n, m = B.shape
    basis_u = {c: np.zeros((m, 3 * m)) for c in range(3)}
    for c in range(3):
        basis_u[c][:, c * m:(c + 1) * m] = np.eye(m)
    X = np.hstack([np.eye(n), np.zeros((n, 3 * m))])  # x as a map of [x, u0, uh, u1]
    U0 = np.hstack([np.zeros((m, n)), basis_u[0]])
    Uh = np.hstack([np.zeros((m, n)), basis_u[1]])
    U1 = np.hstack([np.zeros((m, n)), basis_u[2]])
    k1 = A @ X + B @ U0
    k2 = A @ (X + 0.5 * dt * k1) + B @ Uh
    k3 = A @ (X + 0.5 * dt * k2) + B @ Uh
    k4 = A @ (X + dt * k3) + B @ U1
    M = X + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    Phi = M[:, :n]
    G = [M[:, n + c * m:n + (c + 1) * m] for c in range(3)]
    return Phi, G


def _rk4_operands(A, B, C, D, dt, maps):
    if np.any(A[:6, :6] != 0) or np.any(A[:6, 6:] != np.eye(6)) or np.any(B[:6] != 0):
        raise InputError("the rk4 kernel needs the second-order form A[:6] = [0, I], B[:6] = 0")
    mats = {"c": _c(C), "d": _c(D), "ka": _c(A[6:, :6]), "ca": _c(A[6:, 6:]), "bv": _c(B[6:])}
    mats.update(c_pad=_padded(mats["c"]), d_pad=_padded(mats["d"]))
    return mats, "dense", math.nan, math.nan


def _rk4_run(form, m, dt, x, eta, n_a, n_steps, out, states, sumsq, vmax, want_out, want_states, want_vmax, inv_v):
    from simulator.engine import _kernels

    wide = m["c_pad"].shape[0] > _kernels.OUTPUT_GROUP
    kernel = _kernels.rk4_chunk_wide if wide else _kernels.rk4_chunk
    kernel(x, eta, n_a, n_steps, m["ka"], m["ca"], m["bv"], m["c_pad"], m["d_pad"], dt, out, states, sumsq, vmax,
           want_out, want_states, want_vmax, inv_v)


# --------------------------------------------------------------------------- exact (FOH)


def foh_step_maps(A: np.ndarray, B: np.ndarray, dt: float):
    """Exact first-order-hold map x+ = Phi x + G0 u_k + G1 u_{k+1}.

    expm of the augmented matrix [[A dt, B dt, 0], [0, 0, I], [0, 0, 0]] gives
    [[Phi, Gu, Gd], ...] with x+ = Phi x + Gu u_k + Gd (u_{k+1} - u_k).
    """
    import scipy.linalg

    n, m = B.shape
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n] = A * dt
    M[:n, n:n + m] = B * dt
    M[n:n + m, n + m:] = np.eye(m)
    E = scipy.linalg.expm(M)
    Phi, Gu, Gd = E[:n, :n], E[:n, n:n + m], E[:n, n + m:]
    return Phi, [Gu - Gd, Gd]


def _exact_operands(A, B, C, D, dt, maps):
    from simulator.engine import modal

    Phi, (G0, G1) = maps
    C, D = _c(C), _c(D)
    mats = {"c": C, "d": D, "phi": _c(Phi), "g0": _c(G0), "g1": _c(G1), "gw": _c(Phi @ G1 + G0),
            "dw": _c(C @ G1 + D)}
    form, cond, residual = "dense", math.nan, math.nan
    found = modal.modal_form(A, Phi)
    if found is not None:
        T, Tinv, Lam, cond, residual = found
        lam = np.stack([Lam[i, 2 * (i // 2):2 * (i // 2) + 2] for i in range(12)])
        mats.update(t=_c(T), tinv=_c(Tinv), lam=_c(lam), gz=_c(Tinv @ mats["gw"]), ct=_c(C @ T))
        mats["ct_pad"] = _padded(mats["ct"])
        form = "modal"
    mats.update(c_pad=_padded(C), d_pad=_padded(D), dw_pad=_padded(mats["dw"]))
    return mats, form, cond, residual


def _exact_run(form, m, dt, x, eta, n_a, n_steps, out, states, sumsq, vmax, want_out, want_states, want_vmax,
               inv_v):
    from simulator.engine import _kernels

    # More than OUTPUT_GROUP outputs: the _wide kernels (compiled on first use; see the generator).
    wide = m["c_pad"].shape[0] > _kernels.OUTPUT_GROUP
    if form == "modal":
        kernel = _kernels.exact_modal_chunk_wide if wide else _kernels.exact_modal_chunk
        kernel(x, eta, n_a, n_steps, m["lam"], m["gz"], m["t"], m["tinv"], m["g1"], m["ct_pad"], m["dw_pad"], out,
               states, sumsq, vmax, want_out, want_states, want_vmax, inv_v)
    else:
        kernel = _kernels.exact_chunk_wide if wide else _kernels.exact_chunk
        kernel(x, eta, n_a, n_steps, m["phi"], m["gw"], m["g1"], m["c_pad"], m["dw_pad"], m["d_pad"], out, states,
               sumsq, vmax, want_out, want_states, want_vmax, inv_v)


# --------------------------------------------------------------------------- the registry

#: Integration methods by name (the order of ``--help`` and the docs).
METHODS: dict[str, Method] = {
    "rk4": Method(
        name="rk4", description="classical Runge-Kutta, 4 stages, input at t, t + dt/2, t + dt "
                                "(linear and nonlinear models)",
        samples_per_step=2, nodes=(0.0, 0.5, 1.0), nonlinear=True, step_maps=rk4_step_maps,
        stability_limit=rk4_stability_limit, operands=_rk4_operands, run=_rk4_run),
    "exact": Method(
        name="exact", description="exact discretisation for a piecewise-linear input (linear model only)",
        samples_per_step=1, nodes=(0.0, 1.0), nonlinear=False, step_maps=foh_step_maps,
        stability_limit=lambda A: math.inf, operands=_exact_operands, run=_exact_run),
}


def get_method(name: str) -> Method:
    """The :class:`Method` of a name; an unknown name is an :class:`InputError` listing the known ones."""
    if isinstance(name, Method):
        return name
    try:
        return METHODS[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown integration method {name!r}; choose one of {', '.join(METHODS)}") from None
