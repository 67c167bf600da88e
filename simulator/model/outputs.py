"""Named output quantities of the bogie model: what can be computed, stored and assessed.

An output is a physical quantity of the running bogie, named once here and used
by every layer: the frequency-domain solution (:mod:`simulator.model.frequency_response`),
the kernels (rows of y = C x + D u, :func:`linear_output_rows`), the statistics,
the run files (``output/<name>``) and the command line (``--outputs``).

Wheelset ``front`` is wheelset 1 (leading, at x_b + a), ``rear`` is wheelset 2
(at x_b - a). With x = [q, q'], q = [y_b, alpha_b, y_1, alpha_1, y_2, alpha_2]
and u = [eta_front, eta_rear] (``docs/model.md``):

======================================  ======  ==========================================================
name                                    unit    definition
======================================  ======  ==========================================================
frame_acceleration_centre|front|rear    m/s^2   d^2/dt^2 of y_b, y_b + a alpha_b, y_b - a alpha_b
wheelset_track_displacement_front|rear  m       y_i - eta_i
wheelset_yaw_front|rear                 rad     alpha_i
lateral_creepage_front|rear             1       y_i'/V - alpha_i
longitudinal_creepage_front|rear        1       e alpha_i'/V + gamma_e (y_i - eta_i) / r (left wheel; right: -)
guiding_force_front|rear                N       sum of the lateral wheel-rail forces on wheelset i (Sigma Y of
                                                EN 14363), +y; linear contact: -2 f (y_i'/V - alpha_i), f = kappa Q
primary_lateral_force_front|rear        N       lateral primary-suspension force on wheelset i:
                                                -2 k_y (y_i - y_b -+ a alpha_b) - 2 c_y (y_i' - y_b' -+ a alpha_b')
======================================  ======  ==========================================================
"""

from __future__ import annotations

import dataclasses
import difflib

import numpy as np

from simulator.errors import InputError


@dataclasses.dataclass(frozen=True)
class Output:
    """One named output quantity.

    Attributes
    ----------
    name : str
        ``<quantity>_<location>``, e.g. ``guiding_force_rear``.
    unit : str
        SI unit (``"1"`` for dimensionless).
    long_name : str
        Description for files and tables.
    quantity : str
        The quantity without its location (``guiding_force``).
    location : str
        ``centre``, ``front`` or ``rear``.
    kind : str
        How a model computes it: ``"frame_acceleration"`` (from the equations of
        motion), ``"kinematic"`` (a linear function of the state and the track
        input in every contact model) or ``"contact_force"`` (from the wheel-rail
        contact law: linear here, saturated in a nonlinear contact model).
    """

    name: str
    unit: str
    long_name: str
    quantity: str
    location: str
    kind: str


def _make() -> tuple[Output, ...]:
    out = []
    for loc, where in (("centre", "at the frame centre"), ("front", "of the frame above the front wheelset"),
                       ("rear", "of the frame above the rear wheelset")):
        out.append(Output(f"frame_acceleration_{loc}", "m/s^2", f"lateral acceleration {where}",
                          "frame_acceleration", loc, "frame_acceleration"))
    table = (
        ("wheelset_track_displacement", "m", "lateral displacement of the {w} wheelset relative to the track "
         "(y_i - eta_i)", "kinematic"),
        ("wheelset_yaw", "rad", "yaw angle of the {w} wheelset", "kinematic"),
        ("lateral_creepage", "1", "lateral creepage of the {w} wheelset (y_i'/V - alpha_i)", "kinematic"),
        ("longitudinal_creepage", "1", "longitudinal creepage of the {w} wheelset's left wheel "
         "(e alpha_i'/V + gamma_e (y_i - eta_i)/r; the right wheel's is its negative)", "kinematic"),
        ("guiding_force", "N", "guiding force of the {w} wheelset: sum of its lateral wheel-rail forces "
         "(Sigma Y), positive in +y", "contact_force"),
        ("primary_lateral_force", "N", "lateral force of the primary suspension on the {w} wheelset, positive "
         "in +y", "kinematic"),
    )
    for quantity, unit, desc, kind in table:
        for loc in ("front", "rear"):
            out.append(Output(f"{quantity}_{loc}", unit, desc.format(w=loc), quantity, loc, kind))
    return tuple(out)


#: Every output, in a fixed order (the order of files and tables).
OUTPUTS: tuple[Output, ...] = _make()
#: Output name -> Output.
BY_NAME: dict[str, Output] = {o.name: o for o in OUTPUTS}
#: The default selection: the paper's three frame accelerations (eq. 18).
DEFAULT_OUTPUTS: tuple[str, ...] = ("frame_acceleration_centre", "frame_acceleration_front",
                                    "frame_acceleration_rear")
#: The two groups whose rows :func:`linear_output_rows` computes (each always whole, so that a row's
#: floating-point value does not depend on which other outputs are selected).
_ACCELERATIONS = OUTPUTS[:3]
_OTHERS = OUTPUTS[3:]


def resolve_outputs(selection=None, *, available: tuple | None = None, default: tuple | None = None
                    ) -> tuple[Output, ...]:
    """The outputs named by ``selection``, in the order of :data:`OUTPUTS` (or of ``available``).

    Parameters
    ----------
    selection : None, "all", str or sequence of str
        None: :data:`DEFAULT_OUTPUTS`; ``"all"``: every output; a comma-separated
        string or a sequence of names. A name may also be a quantity without its
        location (``guiding_force`` = both wheelsets).
    available, default : tuple, optional
        Another vehicle's outputs and default selection
        (:attr:`simulator.model.vehicle.VehicleModel.outputs`); default the paper's bogie's.

    Raises
    ------
    InputError
        An unknown name (with the closest known names), or an empty selection.
    """
    every = OUTPUTS if available is None else tuple(available)
    by_name = {o.name: o for o in every}
    if selection is None:
        names = list(DEFAULT_OUTPUTS if default is None else default)
    elif isinstance(selection, str):
        names = [s.strip() for s in selection.split(",") if s.strip()]
    else:
        names = [str(s).strip() for s in selection]
    if "all" in names:  # "all" with other names (all,all; all,guiding_force) is still every output
        return every
    if not names:
        raise InputError("the output selection is empty; give output names (comma-separated) or 'all'")
    chosen = set()
    quantities = {o.quantity for o in every}
    for n in names:
        if n in by_name:
            chosen.add(n)
        elif n in quantities:
            chosen.update(o.name for o in every if o.quantity == n)
        else:
            close = difflib.get_close_matches(n, list(by_name) + sorted(quantities), n=3, cutoff=0.6)
            hint = f"; did you mean {' or '.join(close)}?" if close else ""
            raise InputError(f"unknown output {n!r}{hint} (known: 'all', {', '.join(by_name)})")
    return tuple(o for o in every if o.name in chosen)


def output_names(outputs) -> tuple[str, ...]:
    """The names of a selection (anything :func:`as_outputs` accepts)."""
    return tuple(o.name for o in as_outputs(outputs))


def _is_resolved(outputs) -> bool:
    return isinstance(outputs, tuple) and bool(outputs) and all(isinstance(o, Output) for o in outputs)


def as_outputs(outputs) -> tuple[Output, ...]:
    """``outputs`` as a tuple of :class:`Output` (accepts what :func:`resolve_outputs` accepts, or Outputs)."""
    if _is_resolved(outputs):
        return outputs
    return resolve_outputs(outputs)


def kinematic_rows(p, V: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows (C (12, 12), D (12, 2)) of y = C x + D u for the outputs after the frame accelerations.

    The rows of :data:`OUTPUTS` [3:], in that order. Each entry is a plain
    expression of the parameters (no matrix product), so its value does not
    depend on the selection. The guiding force here is the linear contact's
    (the paper's creep force, eqs. 5 and 7).

    Parameters
    ----------
    p : BogieParameters
    V : float
        Speed [m/s].
    """
    f2 = 2.0 * p.kappa * p.Q
    ge_r = p.gamma_e / p.r
    C = np.zeros((len(_OTHERS), 12))
    D = np.zeros((len(_OTHERS), 2))
    row = {o.name: i for i, o in enumerate(_OTHERS)}
    for loc, y, al, s, u in (("front", 2, 3, 1.0, 0), ("rear", 4, 5, -1.0, 1)):
        yd, ald = y + 6, al + 6
        i = row[f"wheelset_track_displacement_{loc}"]
        C[i, y], D[i, u] = 1.0, -1.0
        C[row[f"wheelset_yaw_{loc}"], al] = 1.0
        i = row[f"lateral_creepage_{loc}"]
        C[i, yd], C[i, al] = 1.0 / V, -1.0
        i = row[f"longitudinal_creepage_{loc}"]
        C[i, ald], C[i, y], D[i, u] = p.e / V, ge_r, -ge_r
        i = row[f"guiding_force_{loc}"]
        C[i, yd], C[i, al] = -f2 / V, f2
        # -2 k_y (y_i - y_b - s a alpha_b) - 2 c_y (y_i' - y_b' - s a alpha_b')
        i = row[f"primary_lateral_force_{loc}"]
        C[i, y], C[i, 0], C[i, 1] = -2.0 * p.k_y, 2.0 * p.k_y, 2.0 * p.k_y * s * p.a
        C[i, yd], C[i, 6], C[i, 7] = -2.0 * p.c_y, 2.0 * p.c_y, 2.0 * p.c_y * s * p.a
    return C, D


def linear_output_rows(p, V: float, A: np.ndarray, B: np.ndarray, outputs=None) -> tuple[np.ndarray, np.ndarray]:
    """(C, D) of the selected outputs for the linear model x' = A x + B u [SI].

    The frame accelerations come from the equations of motion: C = P A[6:],
    D = P B[6:] with P the map from q to the frame's lateral displacement at
    centre, front and rear (no differentiation). Both groups are always formed
    whole and then selected, so a row is the same bits whatever the selection.
    """
    from simulator.model.matrices import output_matrix

    outs = as_outputs(outputs if outputs is not None else DEFAULT_OUTPUTS)
    P = output_matrix(p)
    Ca, Da = P @ A[6:, :], P @ B[6:, :]
    Ck, Dk = kinematic_rows(p, V)
    C_all, D_all = np.vstack([Ca, Ck]), np.vstack([Da, Dk])
    idx = [OUTPUTS.index(o) for o in outs]
    return np.ascontiguousarray(C_all[idx]), np.ascontiguousarray(D_all[idx])


def output_index(outputs) -> np.ndarray:
    """Positions in :data:`OUTPUTS` of a selection."""
    return np.array([OUTPUTS.index(o) for o in as_outputs(outputs)], dtype=int)
