"""The model seam: what the ensemble engine advances.

The engine (:func:`simulator.engine.ensemble.run_ensemble`) knows nothing of
matrices or contact laws. It asks :func:`build_model` for a :class:`Model` of
the plan and calls :meth:`Model.advance` on lanes of realisations, chunk by
chunk of track input; the model fills the requested outputs and accumulates
their sums of squares. The linear model (:class:`LinearModel`) runs the
state-space kernels of :mod:`simulator.engine.methods`; a nonlinear contact
model is a second implementation of the same interface.
"""

from __future__ import annotations

import dataclasses
from typing import Optional, Protocol

import numpy as np


class Model(Protocol):
    """A model the engine can advance over lanes of realisations.

    Attributes
    ----------
    outputs : tuple of Output
        The outputs it fills, in the order of the ``out`` and ``sumsq`` rows.
    samples_per_step : int
        Track samples per time step (the grid is dx = V dt / s).
    dt : float
        Time step [s].
    """

    outputs: tuple
    samples_per_step: int
    dt: float

    def advance(self, eta: np.ndarray, n_a: int, x: np.ndarray, n_steps: int, *, out=None, states=None,
                sumsq=None, vmax=None, threads: Optional[int] = None):
        """Advance the lanes of ``x`` (12, L) by ``n_steps`` steps on the track rows ``eta`` (n_x, L).

        ``out`` (n_steps, n_y, L) and ``states`` (n_steps, 12, L) receive the
        outputs and states at the start of every step (None: not wanted);
        ``sumsq`` (n_y, L) accumulates the squares of the outputs; ``vmax``
        (2, L) the running maxima of ``|y_i - eta_i|`` and ``|y_i'/V - alpha_i|`` (the
        validity warnings). Realisation l's numbers depend on nothing but its own lane.
        """


@dataclasses.dataclass(frozen=True)
class LinearModel:
    """The paper's linear model, discretised (:func:`simulator.engine.integrators.discretise`)."""

    discretisation: object

    @property
    def outputs(self) -> tuple:
        return self.discretisation.outputs

    @property
    def samples_per_step(self) -> int:
        return self.discretisation.samples_per_step

    @property
    def dt(self) -> float:
        return self.discretisation.dt

    @property
    def description(self) -> str:
        d = self.discretisation
        return f"linear, {d.method}" + (f" ({d.form} kernel)" if d.method == "exact" else "")

    def advance(self, eta, n_a, x, n_steps, *, out=None, states=None, sumsq=None, vmax=None, threads=None):
        from simulator.engine.integrators import advance

        return advance(self.discretisation, eta, n_a, x, n_steps, out=out, states=states, sumsq=sumsq, vmax=vmax,
                       threads=threads)


@dataclasses.dataclass(frozen=True)
class VehicleLinearModel:
    """Any vehicle's linear model (:mod:`simulator.model.vehicle`), discretised by its method's one-step
    map and run by the dense kernel of :mod:`simulator.engine._generic_kernels` (the paper's bogie
    runs :class:`LinearModel`'s generated kernels).

    Attributes
    ----------
    method : str
    dt : float
        [s]
    speed : float
        [m/s]
    outputs : tuple of Output
    samples_per_step : int
    operands : dict
        ``phi`` (n, n), ``g`` (M, n, K), ``c`` (n_y, n), ``d`` (n_y, K), ``offs`` (K,) the inputs'
        row offsets, ``wy``, ``wpsi`` (K,) each wheelset's lateral and yaw state, ``n_q``.
    """

    method: str
    dt: float
    speed: float
    outputs: tuple
    samples_per_step: int
    operands: dict

    #: The generated kernel's structure (:data:`simulator.engine._vehicle_kernels.STRUCTURES`), or "" (the
    #: dense kernel of any vehicle).
    kernel: str = ""

    @property
    def description(self) -> str:
        if self.kernel:
            return f"linear, {self.method} (the generated kernel of {self.kernel})"
        return f"linear, {self.method} (dense one-step map of any vehicle)"

    @classmethod
    def from_plan(cls, plan) -> "VehicleLinearModel":
        from simulator.engine.integrators import check_dt
        from simulator.engine.methods import get_method
        from simulator.model.vehicle import coordinate_index

        ss = plan.state_space
        m = get_method(plan.method)
        check_dt(plan.dt, ss, m.name)
        Phi, G = m.step_maps(ss.A, ss.B, plan.dt)
        model = plan.vehicle_model
        index = coordinate_index(model.vehicle)
        wheelsets = model.vehicle.wheelsets
        ops = {"phi": np.ascontiguousarray(Phi), "g": np.ascontiguousarray(np.stack(G)),
               "c": np.ascontiguousarray(ss.C), "d": np.ascontiguousarray(ss.D),
               "offs": np.array(plan.input_rows, dtype=np.int64),
               "wy": np.array([index[(w.body, "y")] for w in wheelsets], dtype=np.int64),
               "wpsi": np.array([index[(w.body, "psi")] for w in wheelsets], dtype=np.int64), "n_q": model.n_q}
        ops["wyd"] = ops["wy"] + model.n_q
        tag = _generated_operands(m.name, ss, Phi, G, ops)
        return cls(m.name, float(plan.dt), float(plan.speed), tuple(plan.outputs), m.samples_per_step, ops, tag)

    def advance(self, eta, n_a, x, n_steps, *, out=None, states=None, sumsq=None, vmax=None, threads=None):
        from simulator.engine import _generic_kernels
        from simulator.engine.integrators import run_lanes

        o = self.operands
        s = self.samples_per_step
        if self.kernel:
            from simulator.engine import _vehicle_kernels

            kernel = getattr(_vehicle_kernels, f"vx_{'exact_modal' if self.method == 'exact' else 'rk4'}_{self.kernel}")
            if self.method == "exact":
                mats = (o["lam"], o["gz"], o["t"], o["tinv"], o["g1"], o["ct_pad"], o["dw_pad"])
            else:
                mats = (o["a"], o["b"], o["c_pad"], o["d_pad"], self.dt)

            def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
                kernel(x_k, eta_k, o["offs"], n_steps, *mats, out_k, st_k, sq_k, vm_k, want_out, want_states,
                       want_vmax, o["wy"], o["wyd"], o["wpsi"], 1.0 / self.speed)

            return run_lanes(call, s, len(self.outputs), self.method, eta, n_a, x, n_steps, out=out, states=states,
                             sumsq=sumsq, vmax=vmax, threads=threads, n_states=o["phi"].shape[0])

        def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
            _generic_kernels.linear_map_chunk(x_k, eta_k, o["offs"], s, n_steps, o["phi"], o["g"], o["c"], o["d"],
                                              out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax, o["wy"],
                                              o["wpsi"], o["n_q"], 1.0 / self.speed)

        return run_lanes(call, s, len(self.outputs), self.method, eta, n_a, x, n_steps, out=out, states=states,
                         sumsq=sumsq, vmax=vmax, threads=threads, n_states=o["phi"].shape[0])


def _generated_operands(method: str, ss, Phi, G, ops: dict) -> str:
    """The generated kernel of a vehicle's structure (:mod:`simulator.engine._vehicle_kernels`) and its
    operands, added to ``ops``; "" when none fits (the sizes differ, A or B has a non-zero outside the
    generated pattern, or the modal transform is ill-conditioned: the dense kernel runs)."""
    from simulator.engine import modal
    from simulator.engine._vehicle_kernels import PATTERNS, STRUCTURES
    from simulator.engine.methods import _padded

    A, B = np.asarray(ss.A, float), np.asarray(ss.B, float)
    n, K = B.shape
    for tag, (_, n_t, K_t) in STRUCTURES.items():
        if (n_t, K_t) != (n, K):
            continue
        if method == "exact":
            found = modal.modal_form(A, Phi)
            if found is None:
                return ""
            T, Tinv, Lam, _, _ = found
            G0, G1 = G
            gw = Phi @ G1 + G0
            ops.update(lam=np.ascontiguousarray(np.stack([Lam[i, 2 * (i // 2):2 * (i // 2) + 2] for i in range(n)])),
                       gz=np.ascontiguousarray(Tinv @ gw), t=np.ascontiguousarray(T), tinv=np.ascontiguousarray(Tinv),
                       g1=np.ascontiguousarray(G1), ct_pad=_padded(np.ascontiguousarray(ss.C @ T)),
                       dw_pad=_padded(np.ascontiguousarray(ss.C @ G1 + ss.D)))
            return tag
        pa, pb = PATTERNS[tag]
        mask_a, mask_b = np.ones(A.shape, bool), np.ones(B.shape, bool)
        mask_a[tuple(np.array(pa).T)] = False
        mask_b[tuple(np.array(pb).T)] = False
        if np.any(A[mask_a] != 0.0) or np.any(B[mask_b] != 0.0):
            continue
        ops.update(a=np.ascontiguousarray(A), b=np.ascontiguousarray(B), c_pad=_padded(np.ascontiguousarray(ss.C)),
                   d_pad=_padded(np.ascontiguousarray(ss.D)))
        return tag
    return ""


def build_model(plan) -> Model:
    """The :class:`Model` of a :class:`~simulator.engine.plan.RunPlan`: linear unless its contact is not;
    any vehicle but the paper's bogie runs :class:`VehicleLinearModel` or, with a nonlinear contact,
    :class:`~simulator.engine.nonlinear.VehicleNonlinearModel`."""
    contact = getattr(plan, "contact", None)
    if contact is not None and not contact.is_linear:
        from simulator.engine.nonlinear import NonlinearModel, VehicleNonlinearModel, contact_vehicle

        model = contact_vehicle(plan.params, contact)
        if model is None:
            return NonlinearModel(plan.params, plan.speed, contact, plan.dt, plan.outputs)
        # (the paper's bogie as data: its outputs by name; either way the inputs at the plan's row offsets)
        outs = tuple(plan.outputs) if plan.vehicle_model is not None else \
            tuple(model.resolve_outputs([o.name for o in plan.outputs]))
        rows = tuple(plan.input_offsets)
        return VehicleNonlinearModel(model, plan.speed, contact, plan.dt, outs, rows)
    if getattr(plan, "vehicle_model", None) is not None:
        return VehicleLinearModel.from_plan(plan)
    from simulator.engine.integrators import discretise

    return LinearModel(discretise(plan.state_space, plan.dt, plan.method))
