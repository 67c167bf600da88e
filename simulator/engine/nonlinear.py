"""A nonlinear wheel-rail contact: the second implementation of the model seam.

:class:`NonlinearModel` runs the paper's bogie on its generated kernels;
:class:`VehicleNonlinearModel` any vehicle of :mod:`simulator.model.vehicle`, the same
contact on every wheelset, on the dense kernel of :mod:`simulator.engine._generic_kernels`
(on the paper's bogie described as a vehicle, the two agree to 1e-13 relative:
``tests/test_vehicle_nonlinear.py``).

Only the contact changes (:mod:`simulator.model.contact`): the suspension stays
linear, q'' = -M^-1 (K_s q + C_s q') + M^-1 F_contact(q, q', eta). The numba
kernels (``nl_rk4_chunk_<law>`` of :mod:`simulator.engine._kernels`, one per
creep law, compiled on first use) run classical RK4 over lanes of
realisations with the input read as the linear RK4 kernel reads it, so a
realisation's track is the same bits in both. Outputs are rows over
z = [x (12), u (2), q'' (6), guiding forces (2)] at the start of every step:
the frame accelerations come from the actual q'' and the guiding force
includes the flange force.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from simulator.errors import InputError

#: Kernel name suffix of each creep law.
_KERNEL = {"linear": "linear", "vermeulen-johnson": "vj", "polach": "polach"}
#: Entries of the output vector z.
NZ = 22


def output_rows(p, V: float, outputs) -> np.ndarray:
    """Rows (n_y, 22) of the outputs over z = [x, u, q'', guiding front, guiding rear]."""
    from simulator.model.outputs import OUTPUTS, as_outputs, kinematic_rows

    Ck, Dk = kinematic_rows(p, V)
    kin = {o.name: i for i, o in enumerate(OUTPUTS[3:])}
    rows = []
    for o in as_outputs(outputs):
        r = np.zeros(NZ)
        if o.kind == "frame_acceleration":
            r[14] = 1.0
            r[15] = {"centre": 0.0, "front": p.a, "rear": -p.a}[o.location]
        elif o.kind == "contact_force":
            r[20 if o.location == "front" else 21] = 1.0
        else:
            i = kin[o.name]
            r[:12], r[12:14] = Ck[i], Dk[i]
        rows.append(r)
    return np.array(rows)


@dataclasses.dataclass(frozen=True)
class NonlinearModel:
    """The bogie of ``params`` at ``speed`` with the contact ``contact``, RK4 with step ``dt``.

    Attributes
    ----------
    params : BogieParameters
    speed : float
        [m/s]
    contact : Contact
    dt : float
        [s]
    outputs : tuple of Output
    """

    params: object
    speed: float
    contact: object
    dt: float
    outputs: tuple
    samples_per_step: int = 2

    @property
    def description(self) -> str:
        return f"nonlinear contact ({self.contact.description}), rk4"

    @functools.cached_property
    def _ops(self) -> dict:
        """:meth:`operands`, built on the first advance."""
        return self.operands()

    def operands(self) -> dict:
        """Kernel operands: ka, ca (6, 6), cp (12,), r (n_y padded to 3, 22)."""
        from simulator.engine.methods import _padded
        from simulator.model.matrices import mass_matrix, suspension_matrices

        p, c = self.params, self.contact
        Minv = np.diag(1.0 / np.diag(mass_matrix(p)))
        Ks, Cs = suspension_matrices(p)
        f = p.kappa * p.Q
        cp = np.array([2.0 * f, 2.0 * f * p.e, f / (c.friction_coefficient * p.Q), p.e, 1.0 / self.speed,
                       p.gamma_e / p.r, c.polach_k_a, c.polach_k_s, c.flange_clearance_m,
                       c.flange_stiffness_n_m if c.flange_contact else 0.0, 1.0 / p.m_0, 1.0 / p.I_0])
        ka, ca = -Minv @ Ks, -Minv @ Cs
        _check_suspension_pattern(ka, ca)
        return {"ka": np.ascontiguousarray(ka), "ca": np.ascontiguousarray(ca), "cp": cp,
                "r": _padded(np.ascontiguousarray(output_rows(p, self.speed, self.outputs)))}

    def advance(self, eta, n_a, x, n_steps, *, out=None, states=None, sumsq=None, vmax=None, threads=None):
        from simulator.engine import _kernels
        from simulator.engine.integrators import run_lanes

        m = self._ops
        kernel = getattr(_kernels, "nl_rk4_chunk_" + _KERNEL[self.contact.creep_law])

        def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
            kernel(x_k, eta_k, n_a, n_steps, m["ka"], m["ca"], m["cp"], m["r"], self.dt, out_k, st_k, sq_k, vm_k,
                   want_out, want_states, want_vmax, 1.0 / self.speed)

        return run_lanes(call, 2, len(self.outputs), "rk4", eta, n_a, x, n_steps, out=out, states=states,
                         sumsq=sumsq, vmax=vmax, threads=threads)


def _check_suspension_pattern(ka: np.ndarray, ca: np.ndarray) -> None:
    """The kernels multiply only the structural non-zeros of ka, ca: refuse matrices with others."""
    from simulator.engine._kernels import SUSPENSION_NONZERO

    mask = np.ones((6, 6), dtype=bool)
    mask[tuple(np.array(SUSPENSION_NONZERO).T)] = False
    if np.any(ka[mask] != 0.0) or np.any(ca[mask] != 0.0):
        raise RuntimeError("the suspension matrices have entries outside SUSPENSION_NONZERO of the generated kernels: "
                           "update scripts/generate_kernels.py and regenerate")


def flange_stability_limit(p, V: float, contact) -> float:
    """RK4's stability limit [s] of the linear model stiffened by the flange spring on every wheelset
    (with profiles: by the contact table's stiffest lateral restoring force, Q times the largest
    slope of tan delta_L - tan delta_R).

    The flange adds k_f to each wheelset's lateral stiffness while in contact;
    the step must stay stable there too (``math.inf`` without a flange).
    """
    if contact.profiles:  # the stiffest restoring force of the contact table: Q d(tan dL - tan dR)/dd
        from simulator.model.vehicle import as_model

        model = as_model(p)
        Q = p.Q if model is None else max(w.Q for w in model.vehicle.wheelsets)
        contact = dataclasses.replace(contact, profiles=False, flange_contact=True,
                                      flange_stiffness_n_m=Q * contact.table().max_gravitational_stiffness)
    if not contact.flange_contact or contact.flange_stiffness_n_m == 0.0:
        return math.inf
    from simulator.engine.methods import rk4_stability_limit
    from simulator.model.matrices import state_space
    from simulator.model.vehicle import as_model

    model = as_model(p)
    k_f = contact.flange_stiffness_n_m
    if model is None:
        A = state_space(p, V).A.copy()
        A[6 + 2, 2] -= k_f / p.m_0
        A[6 + 4, 4] -= k_f / p.m_0
        return rk4_stability_limit(A)
    A, _ = model.first_order(V)
    n, M = model.n_q, np.diag(model.assembly.M)
    for iy, _ in model.wheelset_coordinates:  # every wheelset in flange contact at once
        A[n + iy, iy] -= k_f / M[iy]
    return rk4_stability_limit(A)


def check_method(method, contact) -> None:
    """One line when the method is not defined for a nonlinear contact (``exact``)."""
    from simulator.engine.methods import METHODS, get_method

    m = get_method(method)
    if not contact.is_linear and not m.nonlinear:
        ok = [n for n, x in METHODS.items() if x.nonlinear]
        raise InputError(f"method {m.name!r} is defined for the linear model only; a nonlinear contact "
                         f"({contact.description}) needs method {' or '.join(repr(n) for n in ok)}")


@dataclasses.dataclass(frozen=True)
class VehicleNonlinearModel:
    """Any vehicle (:mod:`simulator.model.vehicle`) with the contact ``contact`` on every wheelset, RK4
    with step ``dt``: the suspension's first-order matrix plus each wheelset's creep and flange forces
    (:func:`simulator.engine._generic_kernels.nonlinear_rk4_chunk`, dense, any size; on the profiles'
    table, a built-in structure of :data:`simulator.engine._vehicle_kernels.TABLE_STRUCTURES`, the paper's
    bogie, runs its generated kernel ``vx_table_rk4_<law>_<tag>``, the same equations unrolled). Outputs
    are rows over z = [x, u, x', Sigma Y per wheelset] at the start of every step, as
    :class:`NonlinearModel`'s.

    Attributes
    ----------
    model : VehicleModel
    speed : float
        [m/s]
    contact : Contact
    dt : float
        [s]
    outputs : tuple of Output
    input_rows : tuple of int
        Each input's row offset on the track grid.
    generated_kernels : bool
        False: the dense kernel even where a generated one fits.
    """

    model: object
    speed: float
    contact: object
    dt: float
    outputs: tuple
    input_rows: tuple
    samples_per_step: int = 2
    #: Run a built-in vehicle's generated table kernel where one fits (False: the dense kernel always,
    #: as the tests and benchmarks compare them).
    generated_kernels: bool = True

    @property
    def description(self) -> str:
        return f"nonlinear contact ({self.contact.description}) on every wheelset, rk4"

    @functools.cached_property
    def _ops(self) -> dict:
        """:meth:`operands`, built on the first advance."""
        return self.operands()

    def operands(self) -> dict:
        """Kernel operands: ``a`` (n, n), ``cw`` (K, 10), ``r`` (n_y, 2 n + 2 K), ``offs``, ``wy``, ``wpsi``, the
        contact table (``tab``, ``tab_d0``, ``tab_inv_h``) and ``table_kernel``, the generated kernel's tag or ""."""
        from simulator.engine import _generic_kernels as g

        model, c = self.model, self.contact
        M = np.diag(model.assembly.M)
        rows = model.wheelset_coordinates
        cw = np.zeros((len(rows), 10))
        for k, (w, (iy, ip)) in enumerate(zip(model.vehicle.wheelsets, rows)):
            cw[k, g.CW_F], cw[k, g.CW_E], cw[k, g.CW_GER] = w.kappa * w.Q, w.e, w.gamma_e / w.r
            cw[k, g.CW_U] = w.kappa / c.friction_coefficient
            cw[k, g.CW_DELTA] = c.flange_clearance_m
            cw[k, g.CW_KF] = c.flange_stiffness_n_m if c.flange_contact else 0.0
            cw[k, g.CW_INV_M], cw[k, g.CW_INV_I] = 1.0 / M[iy], 1.0 / M[ip]
            cw[k, g.CW_Q], cw[k, g.CW_INV_R] = w.Q, 1.0 / w.r
        a = np.ascontiguousarray(model.suspension_first_order())
        tag = ""
        if c.profiles:  # the contact geometry's table replaces the cone and the dead-band flange
            t = c.table()
            cw[:, g.CW_KF] = 0.0
            tag = _table_kernel(model, a) if self.generated_kernels else ""
            values = table_kernel_operand(t.values) if tag else np.ascontiguousarray(t.values)
            tab = {"tab": values, "tab_d0": t.d0, "tab_inv_h": 1.0 / t.step}
        else:
            tab = {"tab": np.zeros((0, 5)), "tab_d0": 0.0, "tab_inv_h": 0.0}
        return {"a": a, "cw": cw, **tab, "table_kernel": tag,
                "r": np.ascontiguousarray(vehicle_output_rows(model, self.speed, self.outputs)),
                "offs": np.array(self.input_rows, dtype=np.int64),
                "wy": np.array([iy for iy, _ in rows], dtype=np.int64),
                "wpsi": np.array([ip for _, ip in rows], dtype=np.int64)}

    def advance(self, eta, n_a, x, n_steps, *, out=None, states=None, sumsq=None, vmax=None, threads=None):
        from simulator.engine import _generic_kernels
        from simulator.engine.integrators import run_lanes
        from simulator.model.contact import CREEP_LAWS

        m = self._ops
        c = self.contact
        law = CREEP_LAWS[c.creep_law]

        if m["table_kernel"]:  # a built-in vehicle's generated kernel of the contact table
            from simulator.engine import _vehicle_kernels as vk

            suffix = {code: name for name, code in vk.TABLE_LAWS.items()}[law]
            kernel = getattr(vk, f"vx_table_rk4_{suffix}_{m['table_kernel']}")

            def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
                kernel(x_k, eta_k, m["offs"], n_steps, m["a"], m["cw"], c.polach_k_a, c.polach_k_s, m["r"], self.dt,
                       out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax, 1.0 / self.speed, m["tab"],
                       m["tab_d0"], m["tab_inv_h"])
        else:
            def call(x_k, eta_k, n_a, n_steps, out_k, st_k, sq_k, vm_k, want_out, want_states, want_vmax):
                _generic_kernels.nonlinear_rk4_chunk(x_k, eta_k, m["offs"], n_steps, m["a"], m["wy"], m["wpsi"],
                                                     self.model.n_q, m["cw"], law, c.polach_k_a, c.polach_k_s,
                                                     m["r"], self.dt, out_k, st_k, sq_k, vm_k, want_out,
                                                     want_states, want_vmax, 1.0 / self.speed, m["tab"],
                                                     m["tab_d0"], m["tab_inv_h"])

        return run_lanes(call, 2, len(self.outputs), "rk4", eta, n_a, x, n_steps, out=out, states=states,
                         sumsq=sumsq, vmax=vmax, threads=threads, n_states=self.model.n_states)


def _table_kernel(model, a: np.ndarray) -> str:
    """The tag of the generated table kernel (:data:`simulator.engine._vehicle_kernels.TABLE_STRUCTURES`)
    that fits a vehicle: its sizes, its wheelsets' coordinates and no non-zero of the suspension's
    first-order matrix ``a`` outside the generated pattern; "" when none does (the dense kernel runs)."""
    from simulator.engine._vehicle_kernels import TABLE_PATTERNS, TABLE_STRUCTURES

    coords = tuple((int(iy), int(ip)) for iy, ip in model.wheelset_coordinates)
    for tag, (_, n, K, wheelsets, n_q) in TABLE_STRUCTURES.items():
        if (n, K, tuple(map(tuple, wheelsets)), n_q) != (a.shape[0], len(coords), coords, model.n_q):
            continue
        mask = np.ones(a.shape, bool)
        mask[tuple(np.array(TABLE_PATTERNS[tag]).T)] = False
        if not np.any(a[mask] != 0.0):
            return tag
    return ""


def table_kernel_operand(values: np.ndarray) -> np.ndarray:
    """The generated table kernels' table (n, 8) from a :class:`~simulator.model.contact_geometry.ContactTable`'s
    values (n, 5: Delta r / 2, tan delta_L, tan delta_R, 1 / cos delta_L, 1 / cos delta_R): Delta r / 2,
    tan delta_L - tan delta_R, 1 / cos delta_L, 1 / cos delta_R, then their forward differences to the
    next node (0 on the last), so that a node and its slope are one row."""
    v = np.asarray(values, float)
    out = np.zeros((v.shape[0], 8))
    out[:, 0], out[:, 1], out[:, 2], out[:, 3] = v[:, 0], v[:, 1] - v[:, 2], v[:, 3], v[:, 4]
    out[:-1, 4:] = out[1:, :4] - out[:-1, :4]
    return out


def contact_vehicle(params, contact):
    """The :class:`~simulator.model.vehicle.VehicleModel` a nonlinear contact runs on the dense kernel of
    any vehicle: a vehicle's own; the paper's bogie described as data (``y32-bogie``) where its contact
    needs that kernel (the profiles' tables); None: the paper's bogie on its generated kernels."""
    from simulator.model.vehicle import VehicleModel, as_model

    model = as_model(params)
    if model is None and contact.profiles:
        from simulator.model.vehicles import y32_vehicle

        model = VehicleModel(y32_vehicle(params))
    return model


def vehicle_output_rows(model, V: float, outputs) -> np.ndarray:
    """Rows (n_y, 2 n + 2 K) of a vehicle's outputs over z = [x (n), u (K), x' (n), Sigma Y (K)].

    The kinematic outputs keep their rows over x and u; an acceleration reads the actual q'' and
    a guiding force the wheelset's contact force (creep and flange), so neither assumes linear creep.
    """
    from simulator.model.vehicle import output_rows as linear_rows, point_jacobian

    A, B = model.first_order(V)
    C, D = linear_rows(model, V, A, B, outputs)
    N, K, n = model.n_states, len(model.inputs), model.n_q
    points = {p.name: p for p in model.points}
    wheelset = {w.name: k for k, w in enumerate(model.vehicle.wheelsets)}
    rows = np.zeros((len(outputs), 2 * N + 2 * K))
    for i, o in enumerate(outputs):
        if o.name in points:
            p = points[o.name]
            rows[i, N + K + n:N + K + 2 * n] = point_jacobian(model.vehicle, p.body, p.point)[1]
        elif o.kind == "contact_force":
            rows[i, 2 * N + K + wheelset[o.location]] = 1.0
        else:
            rows[i, :N], rows[i, N:N + K] = C[i], D[i]
    return rows
