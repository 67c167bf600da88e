"""A vehicle described as data: rigid bodies, linear suspension elements and wheelsets.

The description (``docs/model.md``, "Vehicles as data") is three lists:

* **bodies**, each with a mass, inertias and the coordinates it has among the lateral
  displacement ``y``, the yaw ``psi`` and the roll ``phi``;
* **elements** between a point of one body and a point of another (or of the ground),
  acting along one axis ``x``, ``y`` or ``z``: springs, dampers, Kelvin-Voigt pairs and
  Maxwell elements (a damper in series with a stiffness: a yaw damper on its bushes);
* **wheelsets**, each a body with its position along the vehicle and its linear
  contact (the paper's creep forces, eqs. 5-8).

For small angles a point at body coordinates (x, y, z) (x forward, y right, z down)
of a body with coordinates Y, psi, phi moves by

    dx = -y psi,   dy = Y + x psi - z phi,   dz = y phi,

and an element from point P of body A to point R of body B along the unit axis d
deforms by delta = d . (u_B(R) - u_A(P)) = g q, g a row over the coordinates q. A
spring adds k delta^2 / 2 to the potential, a damper c delta'^2 / 2 to the
dissipation; a Maxwell element has one internal state s, its damper's stroke, with
force F = k_s (delta - s) = c s'. A body with a roll coordinate and a gravity height
h (its centre of gravity h above the plane it rolls on) adds -m g h to its roll
stiffness.

:func:`assemble` turns a :class:`Vehicle` into the matrices of
M q'' + C(V) q' + K q + K_qs s = E u,  s' = S_q q + S_s s, and
:class:`VehicleModel` into the first-order state space x = [q, q', s] with named
coordinates, internal states, inputs (one per wheelset, with its position) and
outputs. The built-in vehicles are in :mod:`simulator.model.vehicles`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, Callable, Mapping

import numpy as np

from simulator.errors import InputError

#: Coordinates a body may have: lateral displacement [m], yaw [rad], roll [rad], in this order.
COORDINATE_KINDS = ("y", "psi", "phi")
#: Element kinds: stiffness only, damping only, both in parallel, damping in series with a stiffness.
ELEMENT_KINDS = ("spring", "damper", "kelvin-voigt", "maxwell")
#: Element axes.
AXES = {"x": 0, "y": 1, "z": 2}
#: The name of the fixed reference an element may join a body to.
GROUND = "ground"
#: Acceleration of gravity [m/s^2] (standard gravity).
GRAVITY = 9.80665


def _number(where: str, value, *, low: float | None = None, strict: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputError(f"{where} = {value!r} must be a number")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{where} = {value!r} must be finite")
    if low is not None and (value <= low if strict else value < low):
        raise InputError(f"{where} = {value!r} must be {'>' if strict else '>='} {low:g}")
    return value


def _point(where: str, value) -> tuple[float, float, float]:
    if not isinstance(value, (tuple, list)) or len(value) != 3:
        raise InputError(f"{where} = {value!r} must be a point [x, y, z] in m (body coordinates)")
    return tuple(_number(f"{where}[{i}]", v) for i, v in enumerate(value))


@dataclasses.dataclass(frozen=True)
class Body:
    """A rigid body of the vehicle.

    Attributes
    ----------
    name : str
    mass : float
        [kg], > 0.
    yaw_inertia : float
        I_z [kg m^2], > 0 when the body has ``psi``.
    roll_inertia : float
        I_x [kg m^2], > 0 when the body has ``phi``.
    coordinates : tuple of str
        Among ``y``, ``psi``, ``phi`` (:data:`COORDINATE_KINDS`), at least one.
    gravity_height_m : float
        h [m]: with ``phi``, -m g h is added to the roll stiffness (the centre of gravity
        h above the plane the body rolls on).
    kind : str
        What the body is (``carbody``, ``frame``, ``wheelset``): the modes are named by it.
    angle_scale_m : float
        Length [m] that a yaw angle of this body is multiplied by where mode shapes compare
        angles with displacements (the frame's and wheelsets' half wheelbase a, the carbody's L).
    roll_scale_m : float
        The same for a roll angle (1 m: the lateral displacement a metre above the roll axis).
    """

    name: str
    mass: float
    yaw_inertia: float = 0.0
    roll_inertia: float = 0.0
    coordinates: tuple = ("y", "psi")
    gravity_height_m: float = 0.0
    kind: str = "body"
    angle_scale_m: float = 1.0
    roll_scale_m: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or self.name == GROUND:
            raise InputError(f"body name {self.name!r} must be a non-empty string other than {GROUND!r}")
        coords = tuple(self.coordinates) if isinstance(self.coordinates, (list, tuple)) else (self.coordinates,)
        if not coords:
            raise InputError(f"body {self.name!r} has no coordinates; give some of {', '.join(COORDINATE_KINDS)}")
        for c in coords:
            if c not in COORDINATE_KINDS:
                raise InputError(f"body {self.name!r}: coordinate {c!r} is not one of {', '.join(COORDINATE_KINDS)}")
        if len(set(coords)) != len(coords):
            raise InputError(f"body {self.name!r}: coordinates {list(coords)!r} repeat one")
        object.__setattr__(self, "coordinates", tuple(c for c in COORDINATE_KINDS if c in coords))
        object.__setattr__(self, "mass", _number(f"body {self.name!r} mass [kg]", self.mass, low=0.0, strict=True))
        for attr, coord, what in (("yaw_inertia", "psi", "yaw inertia"), ("roll_inertia", "phi", "roll inertia")):
            needed = coord in self.coordinates
            v = _number(f"body {self.name!r} {what} [kg m^2]", getattr(self, attr), low=0.0, strict=needed)
            object.__setattr__(self, attr, v)
        object.__setattr__(self, "gravity_height_m",
                           _number(f"body {self.name!r} gravity height [m]", self.gravity_height_m))
        for attr in ("angle_scale_m", "roll_scale_m"):
            object.__setattr__(self, attr, _number(f"body {self.name!r} {attr}", getattr(self, attr), low=0.0,
                                                   strict=True))

    def inertia(self, coordinate: str) -> float:
        """The mass [kg] or inertia [kg m^2] of one of its coordinates."""
        return {"y": self.mass, "psi": self.yaw_inertia, "phi": self.roll_inertia}[coordinate]


@dataclasses.dataclass(frozen=True)
class Element:
    """A linear suspension element between point P of body A and point R of body B along one axis.

    Attributes
    ----------
    name : str
    kind : str
        ``spring`` (k), ``damper`` (c), ``kelvin-voigt`` (k and c in parallel) or ``maxwell``
        (c in series with the stiffness k: one internal state, the damper's stroke).
    body_a, body_b : str
        Body names, or ``ground``.
    point_a, point_b : (x, y, z)
        The points in their bodies' coordinates [m] (x forward, y right, z down).
    axis : str
        ``x``, ``y`` or ``z``: the deformation is delta = d . (u_B(R) - u_A(P)).
    stiffness : float
        k [N/m], >= 0 (> 0 for a Maxwell element: its series stiffness).
    damping : float
        c [N s/m], >= 0 (> 0 for a Maxwell element).
    """

    name: str
    kind: str
    body_a: str
    point_a: tuple
    body_b: str
    point_b: tuple
    axis: str
    stiffness: float = 0.0
    damping: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"element name {self.name!r} must be a non-empty string")
        w = f"element {self.name!r}"
        if self.kind not in ELEMENT_KINDS:
            raise InputError(f"{w}: kind {self.kind!r} is not one of {', '.join(ELEMENT_KINDS)}")
        if self.axis not in AXES:
            raise InputError(f"{w}: axis {self.axis!r} is not one of {', '.join(AXES)}")
        object.__setattr__(self, "point_a", _point(f"{w} point_a", self.point_a))
        object.__setattr__(self, "point_b", _point(f"{w} point_b", self.point_b))
        k = _number(f"{w} stiffness [N/m]", self.stiffness, low=0.0)
        c = _number(f"{w} damping [N s/m]", self.damping, low=0.0)
        if self.kind == "maxwell" and not c > 0:
            raise InputError(f"{w}: a Maxwell element needs damping > 0 (got {c!r} N s/m); remove the element "
                             "instead of giving it no damping")
        if self.kind == "maxwell" and not k > 0:
            raise InputError(f"{w}: a Maxwell element needs a series stiffness > 0 (got {k!r} N/m)")
        if self.kind == "spring" and c != 0.0:
            raise InputError(f"{w}: a spring has no damping (got {c!r} N s/m); use kind 'kelvin-voigt'")
        if self.kind == "damper" and k != 0.0:
            raise InputError(f"{w}: a damper has no stiffness (got {k!r} N/m); use kind 'kelvin-voigt'")
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "damping", c)
        if self.body_a == self.body_b:
            raise InputError(f"{w} joins body {self.body_a!r} to itself")


@dataclasses.dataclass(frozen=True)
class Wheelset:
    """A wheelset: a body with ``y`` and ``psi``, its position along the vehicle and its linear contact.

    Attributes
    ----------
    name : str
        Names its outputs (``guiding_force_<name>``) and its input (``eta_<name>``).
    body : str
        The body that is the wheelset.
    x_m : float
        Position along the vehicle [m], + forward: the wheelset reads eta(x_vehicle + x_m).
    e, r, gamma_e, kappa, Q : float
        Half the distance between the contact points [m], rolling radius [m], equivalent
        conicity [-], creepage coefficient [-] (creep force coefficient kappa Q) and wheel
        load [N] (``docs/model.md``, section 1), all > 0.
    """

    name: str
    body: str
    x_m: float
    e: float
    r: float
    gamma_e: float
    kappa: float
    Q: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"wheelset name {self.name!r} must be a non-empty string")
        w = f"wheelset {self.name!r}"
        object.__setattr__(self, "x_m", _number(f"{w} position x [m]", self.x_m))
        for attr, unit in (("e", "m"), ("r", "m"), ("gamma_e", "1"), ("kappa", "1"), ("Q", "N")):
            object.__setattr__(self, attr, _number(f"{w} {attr} [{unit}]", getattr(self, attr), low=0.0,
                                                   strict=True))


@dataclasses.dataclass(frozen=True)
class AccelerationPoint:
    """An output: the lateral acceleration [m/s^2] of a point of a body.

    Attributes
    ----------
    name : str
        The output's name (``carbody_acceleration_front``).
    body : str
    point : (x, y, z)
        Body coordinates [m].
    location : str
        Where, for tables (``front``, ``centre``, ``rear``).
    long_name : str
    """

    name: str
    body: str
    point: tuple
    location: str
    long_name: str

    def __post_init__(self) -> None:
        for attr in ("name", "body", "location", "long_name"):
            v = getattr(self, attr)
            if not isinstance(v, str) or (attr != "long_name" and not v):
                raise InputError(f"output point {self.name!r}: {attr} = {v!r} must be a non-empty string")
        object.__setattr__(self, "point", _point(f"output point {self.name!r} point", self.point))


@dataclasses.dataclass(frozen=True)
class Vehicle:
    """A vehicle described as data (the module docstring); validated on construction.

    Attributes
    ----------
    name : str
    bodies : tuple of Body
    elements : tuple of Element
    wheelsets : tuple of Wheelset
    points : tuple of AccelerationPoint
        The body points whose lateral accelerations are outputs.
    default_outputs : tuple of str
        The outputs computed when none are asked for.
    parameters : mapping or None
        A built-in vehicle's parameter values (:mod:`simulator.model.vehicles`), for :meth:`replace`.
    builder : callable or None
        ``builder(parameters) -> Vehicle``: how a built-in vehicle is made from its parameters.
    description : str
    """

    name: str
    bodies: tuple
    elements: tuple
    wheelsets: tuple
    points: tuple = ()
    default_outputs: tuple = ()
    # (the description is the bodies, elements and wheelsets: the parameters it was made from add nothing
    # to its equality or hash)
    parameters: Mapping | None = dataclasses.field(default=None, compare=False)
    builder: Callable | None = dataclasses.field(default=None, compare=False, repr=False)
    description: str = dataclasses.field(default="", compare=False)

    def __post_init__(self) -> None:
        for attr in ("bodies", "elements", "wheelsets", "points", "default_outputs"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        if not self.bodies:
            raise InputError(f"vehicle {self.name!r} has no bodies")
        names = [b.name for b in self.bodies]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise InputError(f"vehicle {self.name!r}: body name {dup[0]!r} is used twice")
        known = set(names) | {GROUND}
        by_name = {b.name: b for b in self.bodies}
        enames = [e.name for e in self.elements]
        dup = sorted({n for n in enames if enames.count(n) > 1})
        if dup:
            raise InputError(f"vehicle {self.name!r}: element name {dup[0]!r} is used twice")
        for e in self.elements:
            for side in (e.body_a, e.body_b):
                if side not in known:
                    raise InputError(f"element {e.name!r} joins unknown body {side!r}; known: {', '.join(sorted(known))}")
        if not self.wheelsets:
            raise InputError(f"vehicle {self.name!r} has no wheelsets")
        seen_body, seen_name = {}, set()
        for w in self.wheelsets:
            if w.body not in by_name:
                raise InputError(f"wheelset {w.name!r} is unknown body {w.body!r}; known: {', '.join(names)}")
            if not {"y", "psi"} <= set(by_name[w.body].coordinates):
                raise InputError(f"wheelset {w.name!r}: body {w.body!r} needs coordinates y and psi")
            if w.body in seen_body:
                raise InputError(f"wheelsets {seen_body[w.body]!r} and {w.name!r} are the same body {w.body!r}")
            if w.name in seen_name:
                raise InputError(f"vehicle {self.name!r}: wheelset name {w.name!r} is used twice")
            seen_body[w.body], _ = w.name, seen_name.add(w.name)
        xs = sorted(self.wheelsets, key=lambda w: w.x_m)
        for w0, w1 in zip(xs[:-1], xs[1:]):
            if abs(w1.x_m - w0.x_m) <= 1e-9 * max(1.0, abs(w1.x_m)):
                raise InputError(f"wheelsets {w0.name!r} and {w1.name!r} are at one position x = {w1.x_m!r} m")
        for pt in self.points:
            if pt.body not in by_name:
                raise InputError(f"output {pt.name!r}: unknown body {pt.body!r}")
            if "y" not in by_name[pt.body].coordinates:
                raise InputError(f"output {pt.name!r}: body {pt.body!r} has no lateral coordinate y")

    # ------------------------------------------------------------------ derived

    @functools.cached_property
    def assembly(self) -> "Assembly":
        """The assembled matrices (:func:`assemble`, once)."""
        return assemble(self)

    def replace(self, **changes: Any) -> "Vehicle":
        """A built-in vehicle with some parameters changed (validated by its builder)."""
        if self.builder is None or self.parameters is None:
            raise InputError(f"vehicle {self.name!r} is described element by element: it has no parameters to change")
        unknown = sorted(set(changes) - set(self.parameters))
        if unknown:
            raise InputError(f"unknown parameter {unknown[0]!r} of vehicle {self.name!r}; known: "
                             f"{', '.join(self.parameters)}")
        return self.builder({**self.parameters, **changes})

    def state_space(self, V: float, outputs=None):
        """:meth:`VehicleModel.state_space` of this vehicle."""
        return VehicleModel(self).state_space(V, outputs)

    @property
    def model(self) -> "VehicleModel":
        return VehicleModel(self)


@dataclasses.dataclass(frozen=True)
class Assembly:
    """The assembled second-order matrices of a vehicle (SI).

    M q'' + (C_s + C_c / V) q' + (K_s + K_c) q + K_qs s = E u,   s' = S_q q + S_s s.

    Attributes
    ----------
    coordinates : tuple of str
        ``<body>.<coordinate>``, in the order of q (bodies in order, each y, psi, phi).
    M : ndarray (n, n)
        Diagonal mass matrix.
    K_s, C_s : ndarray (n, n)
        Suspension stiffness (with the Maxwell elements' series stiffness and gravity) and damping.
    K_c : ndarray (n, n)
        Contact stiffness: creep coupling -2 kappa Q of each wheelset's lateral equation, conicity
        2 kappa Q e gamma_e / r of its yaw equation.
    C_c : ndarray (n, n)
        Contact damping times V: 2 kappa Q (lateral) and 2 kappa Q e^2 (yaw) of each wheelset.
    E : ndarray (n, n_w)
        Input matrix of the wheelsets' alignments.
    K_qs : ndarray (n, n_s)
        Generalised force on q per unit stroke of each Maxwell element is -K_qs[:, j] = k_s g^T
        (the element's force k_s (g q - s) acts along -g^T; its k_s g^T g is in K_s).
    S_q, S_s : ndarray (n_s, n), (n_s, n_s)
        The strokes' equation s' = (k_s / c) (g q - s).
    internal_states : tuple of str
        ``<element>.stroke`` for every Maxwell element.
    """

    coordinates: tuple
    M: np.ndarray
    K_s: np.ndarray
    C_s: np.ndarray
    K_c: np.ndarray
    C_c: np.ndarray
    E: np.ndarray
    K_qs: np.ndarray
    S_q: np.ndarray
    S_s: np.ndarray
    internal_states: tuple
    G: np.ndarray  # (n_el, n) every element's deformation row g

    @property
    def n(self) -> int:
        return len(self.coordinates)

    def damping(self, V: float) -> np.ndarray:
        """C(V) = C_s + C_c / V (n, n)."""
        return _sum_matrices([self.C_s, self.C_c / V])

    def stiffness(self) -> np.ndarray:
        """K = K_s + K_c (n, n)."""
        return _sum_matrices([self.K_s, self.K_c])


def _sum_matrices(parts):
    out = np.zeros_like(parts[0])
    for i, j in zip(*np.nonzero(np.any([p != 0 for p in parts], axis=0))):
        out[i, j] = math.fsum(p[i, j] for p in parts)
    return out


def coordinate_index(vehicle: Vehicle) -> dict[tuple[str, str], int]:
    """(body, coordinate) -> its position in q."""
    idx, n = {}, 0
    for b in vehicle.bodies:
        for c in b.coordinates:
            idx[(b.name, c)] = n
            n += 1
    return idx


def point_jacobian(vehicle: Vehicle, body: str, point, index=None) -> np.ndarray:
    """(3, n): the displacement (dx, dy, dz) of a body point per unit coordinate (small angles).

    dx = -y psi, dy = Y + x psi - z phi, dz = y phi; the ground's points do not move.
    """
    index = coordinate_index(vehicle) if index is None else index
    n = len(index)
    J = np.zeros((3, n))
    if body == GROUND:
        return J
    x, y, z = point
    if (body, "y") in index:
        J[1, index[(body, "y")]] = 1.0
    if (body, "psi") in index:
        J[0, index[(body, "psi")]] = -y
        J[1, index[(body, "psi")]] = x
    if (body, "phi") in index:
        J[1, index[(body, "phi")]] = -z
        J[2, index[(body, "phi")]] = y
    return J


def element_row(vehicle: Vehicle, e: Element, index=None) -> np.ndarray:
    """g (n,): the element's deformation delta = g q."""
    index = coordinate_index(vehicle) if index is None else index
    a = AXES[e.axis]
    return point_jacobian(vehicle, e.body_b, e.point_b, index)[a] - point_jacobian(vehicle, e.body_a, e.point_a, index)[a]


def _add(terms: dict, i: int, j: int, value: float) -> None:
    if value != 0.0:
        terms.setdefault((i, j), []).append(value)


def _matrix(terms: dict, shape) -> np.ndarray:
    # Each entry is the correctly rounded sum of its terms (math.fsum): independent of the order the
    # elements are listed in, and for the paper's bogie the same bits as eqs. (3)-(8) written out.
    out = np.zeros(shape)
    for (i, j), values in terms.items():
        out[i, j] = math.fsum(values)
    return out


def assemble(vehicle: Vehicle) -> Assembly:
    """The matrices of a vehicle (:class:`Assembly`) from its bodies, elements and wheelsets."""
    index = coordinate_index(vehicle)
    n = len(index)
    coords = tuple(f"{b}.{c}" for (b, c) in index)
    M = np.zeros((n, n))
    ks, cs = {}, {}
    for b in vehicle.bodies:
        for c in b.coordinates:
            M[index[(b.name, c)], index[(b.name, c)]] = b.inertia(c)
        if "phi" in b.coordinates and b.gravity_height_m != 0.0:
            i = index[(b.name, "phi")]
            _add(ks, i, i, -b.mass * GRAVITY * b.gravity_height_m)
    maxwell = [e for e in vehicle.elements if e.kind == "maxwell"]
    G = np.array([element_row(vehicle, e, index) for e in vehicle.elements]).reshape(len(vehicle.elements), n)
    n_s = len(maxwell)
    K_qs = np.zeros((n, n_s))
    S_q = np.zeros((n_s, n))
    S_s = np.zeros((n_s, n_s))
    j = 0
    for e, g in zip(vehicle.elements, G):
        nz = np.nonzero(g)[0]
        k = e.stiffness
        c = e.damping if e.kind != "maxwell" else 0.0
        for p in nz:
            for q in nz:
                gg = g[p] * g[q]
                _add(ks, p, q, k * gg)
                _add(cs, p, q, c * gg)
        if e.kind == "maxwell":
            # F = k_s (g q - s) = c s': the force on q is -F g^T, so K_qs = -k_s g^T, and s' = (k_s/c)(g q - s)
            rate = e.stiffness / e.damping
            K_qs[:, j] = -e.stiffness * g
            S_q[j] = rate * g
            S_s[j, j] = -rate
            j += 1
    kc, cc = {}, {}
    E = np.zeros((n, len(vehicle.wheelsets)))
    for k, w in enumerate(vehicle.wheelsets):
        iy, ip = index[(w.body, "y")], index[(w.body, "psi")]
        creep = 2.0 * w.kappa * w.Q
        conic = 2.0 * w.kappa * w.Q * w.e * w.gamma_e / w.r
        _add(kc, iy, ip, -creep)  # eqs. (5), (7): -2 f alpha_i
        _add(kc, ip, iy, conic)  # eqs. (6), (8): 2 f e gamma_e / r y_i
        _add(cc, iy, iy, creep)  # 2 f / V y_i' (times V here)
        _add(cc, ip, ip, creep * w.e**2)
        E[ip, k] = conic
    return Assembly(coords, M, _matrix(ks, (n, n)), _matrix(cs, (n, n)), _matrix(kc, (n, n)), _matrix(cc, (n, n)),
                    E, K_qs, S_q, S_s, tuple(f"{e.name}.stroke" for e in maxwell), G)


@dataclasses.dataclass(frozen=True)
class VehicleModel:
    """The model assembled from a :class:`Vehicle`: coordinates, states, inputs, outputs, state space.

    The state is x = [q, q', s]: the coordinates, their rates and the Maxwell elements'
    strokes. Input k is the alignment under wheelset k, eta(x_vehicle + x_k), whose phasor
    per unit alignment at the vehicle's reference point is exp(i w x_k / V).
    """

    vehicle: Vehicle

    @property
    def assembly(self) -> Assembly:
        return self.vehicle.assembly

    @property
    def coordinates(self) -> tuple[str, ...]:
        return self.assembly.coordinates

    @property
    def n_q(self) -> int:
        return self.assembly.n

    @property
    def internal_states(self) -> tuple[str, ...]:
        return self.assembly.internal_states

    @property
    def n_states(self) -> int:
        return 2 * self.n_q + len(self.internal_states)

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.coordinates + tuple(c + "_rate" for c in self.coordinates) + self.internal_states

    @property
    def state_units(self) -> tuple[str, ...]:
        unit = {"y": "m", "psi": "rad", "phi": "rad"}
        rate = {"y": "m/s", "psi": "rad/s", "phi": "rad/s"}
        kinds = [c.rsplit(".", 1)[1] for c in self.coordinates]
        return tuple(unit[k] for k in kinds) + tuple(rate[k] for k in kinds) + ("m",) * len(self.internal_states)

    @property
    def inputs(self) -> tuple[str, ...]:
        return tuple(f"eta_{w.name}" for w in self.vehicle.wheelsets)

    @property
    def input_offsets_m(self) -> np.ndarray:
        """x_k [m] of each input (its wheelset's position along the vehicle)."""
        return np.array([w.x_m for w in self.vehicle.wheelsets])

    @property
    def wheelset_coordinates(self) -> tuple[tuple[int, int], ...]:
        """Per wheelset (in the order of the inputs), the indices in q of its lateral and yaw coordinates."""
        index = coordinate_index(self.vehicle)
        return tuple((index[(w.body, "y")], index[(w.body, "psi")]) for w in self.vehicle.wheelsets)

    def input_phasor(self, w, V: float) -> np.ndarray:
        """U (n_f, n_w) = exp(i w x_k / V): each wheelset's input per unit alignment at the reference point."""
        phase = np.asarray(w, dtype=float)[..., None] * self.input_offsets_m / V
        return np.exp(1j * phase)

    @functools.cached_property
    def outputs(self) -> tuple:
        """Every output of the vehicle (:class:`simulator.model.outputs.Output`), in a fixed order."""
        return vehicle_outputs(self.vehicle)

    @property
    def points(self) -> tuple:
        """The vehicle's acceleration points (:class:`AccelerationPoint`)."""
        return self.vehicle.points

    @property
    def default_outputs(self) -> tuple[str, ...]:
        return self.vehicle.default_outputs or tuple(o.name for o in self.outputs[:3])

    def resolve_outputs(self, selection=None) -> tuple:
        """A selection of this vehicle's outputs (names, quantities, "all", or Outputs already resolved)."""
        from simulator.model.outputs import Output, resolve_outputs

        if isinstance(selection, (tuple, list)) and selection and all(isinstance(o, Output) for o in selection):
            selection = [o.name for o in selection]
        return resolve_outputs(selection, available=self.outputs, default=self.default_outputs)

    def first_order(self, V: float) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of x' = A x + B u at speed V [m/s]."""
        V = _check_speed(V)
        return self._first_order(self.assembly.stiffness(), self.assembly.damping(V), self.assembly.E)

    def suspension_first_order(self) -> np.ndarray:
        """A of x' = A x with the suspension alone (no creep forces): what a nonlinear contact adds its
        forces to (:mod:`simulator.engine.nonlinear`)."""
        a = self.assembly
        return self._first_order(a.K_s, a.C_s, np.zeros_like(a.E))[0]

    def _first_order(self, K, C, E) -> tuple[np.ndarray, np.ndarray]:
        a = self.assembly
        n, n_s = a.n, len(a.internal_states)
        Minv = np.diag(1.0 / np.diag(a.M))
        N = 2 * n + n_s
        A = np.zeros((N, N))
        A[:n, n:2 * n] = np.eye(n)
        A[n:2 * n, :n] = -Minv @ K
        A[n:2 * n, n:2 * n] = -Minv @ C
        if n_s:
            A[n:2 * n, 2 * n:] = -Minv @ a.K_qs
            A[2 * n:, :n] = a.S_q
            A[2 * n:, 2 * n:] = a.S_s
        B = np.zeros((N, E.shape[1]))
        B[n:2 * n] = Minv @ E
        return A, B

    def state_space(self, V: float, outputs=None):
        """The :class:`~simulator.model.matrices.StateSpace` at speed V [m/s] with the selected outputs."""
        from simulator.model.matrices import StateSpace

        A, B = self.first_order(V)
        outs = self.resolve_outputs(outputs)
        C, D = output_rows(self, V, A, B, outs)
        return StateSpace(A=A, B=B, C=C, D=D, speed=float(V), outputs=outs)

    def replace(self, **changes) -> "VehicleModel":
        return VehicleModel(self.vehicle.replace(**changes))

    @property
    def mode_scales(self) -> np.ndarray:
        """Per coordinate, what a mode shape multiplies it by (1 for y, the body's angle scale for angles)."""
        by = {b.name: b for b in self.vehicle.bodies}
        out = []
        for c in self.coordinates:
            body, kind = c.rsplit(".", 1)
            out.append({"y": 1.0, "psi": by[body].angle_scale_m, "phi": by[body].roll_scale_m}[kind])
        return np.array(out)


def _check_speed(V: float) -> float:
    if isinstance(V, bool):
        raise InputError(f"speed {V!r} m/s must be finite and > 0")
    V = float(V)
    if not np.isfinite(V) or V <= 0.0:
        raise InputError(f"speed {V!r} m/s must be finite and > 0")
    return V


#: Wheelset outputs, in the order of the table of :mod:`simulator.model.outputs`: quantity, unit,
#: description ({w}: the wheelset's name), kind.
_WHEELSET_QUANTITIES = (
    ("wheelset_track_displacement", "m", "lateral displacement of wheelset {w} relative to the track (y_i - eta_i)",
     "kinematic"),
    ("wheelset_yaw", "rad", "yaw angle of wheelset {w}", "kinematic"),
    ("lateral_creepage", "1", "lateral creepage of wheelset {w} (y_i'/V - alpha_i)", "kinematic"),
    ("longitudinal_creepage", "1", "longitudinal creepage of wheelset {w}'s left wheel "
     "(e alpha_i'/V + gamma_e (y_i - eta_i)/r; the right wheel's is its negative)", "kinematic"),
    ("guiding_force", "N", "guiding force of wheelset {w}: sum of its lateral wheel-rail forces (Sigma Y), "
     "positive in +y", "contact_force"),
    ("primary_lateral_force", "N", "lateral force of the suspension elements on wheelset {w}, positive in +y",
     "kinematic"),
)


def vehicle_outputs(vehicle: Vehicle) -> tuple:
    """The outputs of a vehicle: its acceleration points, then each wheelset quantity for every wheelset."""
    from simulator.model.outputs import Output

    out = [Output(p.name, "m/s^2", p.long_name, p.name.removesuffix("_" + p.location), p.location,
                  "frame_acceleration") for p in vehicle.points]
    for quantity, unit, desc, kind in _WHEELSET_QUANTITIES:
        for w in vehicle.wheelsets:
            out.append(Output(f"{quantity}_{w.name}", unit, desc.format(w=w.name), quantity, w.name, kind))
    names = [o.name for o in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError(f"vehicle {vehicle.name!r}: output name {dup[0]!r} is used twice")
    return tuple(out)


def output_rows(model: VehicleModel, V: float, A: np.ndarray, B: np.ndarray, outputs) -> tuple[np.ndarray, np.ndarray]:
    """(C, D) of the selected outputs over x = [q, q', s] and u [SI].

    Accelerations from the equations of motion (rows of q'' = A[n:2n] x + B[n:2n] u), so no
    differentiation is needed; the other outputs are written out per wheelset.
    """
    veh = model.vehicle
    index = coordinate_index(veh)
    n, N = model.n_q, A.shape[0]
    n_w = B.shape[1]
    points = {p.name: p for p in veh.points}
    wheelsets = {w.name: (k, w) for k, w in enumerate(veh.wheelsets)}
    # every acceleration point in one product (a row's bits do not depend on the selection)
    P = np.array([point_jacobian(veh, p.body, p.point, index)[1] for p in veh.points]).reshape(len(veh.points), n)
    Ca, Da = P @ A[n:2 * n, :], P @ B[n:2 * n, :]
    row = {p.name: i for i, p in enumerate(veh.points)}
    rows_c, rows_d = [], []
    for o in outputs:
        c, d = np.zeros(N), np.zeros(n_w)
        if o.name in points:
            c, d = Ca[row[o.name]], Da[row[o.name]]
        else:
            k, w = wheelsets[o.location]
            iy, ip = index[(w.body, "y")], index[(w.body, "psi")]
            f2 = 2.0 * w.kappa * w.Q
            if o.quantity == "wheelset_track_displacement":
                c[iy], d[k] = 1.0, -1.0
            elif o.quantity == "wheelset_yaw":
                c[ip] = 1.0
            elif o.quantity == "lateral_creepage":
                c[n + iy], c[ip] = 1.0 / V, -1.0
            elif o.quantity == "longitudinal_creepage":
                ge_r = w.gamma_e / w.r
                c[n + ip], c[iy], d[k] = w.e / V, ge_r, -ge_r
            elif o.quantity == "guiding_force":
                c[n + iy], c[ip] = -f2 / V, f2
            elif o.quantity == "primary_lateral_force":
                c = _suspension_lateral_force(model, w.body, index, N)
            else:  # pragma: no cover - every quantity of _WHEELSET_QUANTITIES is handled
                raise AssertionError(o.quantity)
        rows_c.append(c)
        rows_d.append(d)
    return np.ascontiguousarray(np.array(rows_c)), np.ascontiguousarray(np.array(rows_d))


def _suspension_lateral_force(model: VehicleModel, body: str, index, N: int) -> np.ndarray:
    """Row over x of the lateral force of every y-axis element on ``body`` (+y)."""
    veh, a = model.vehicle, model.assembly
    n = model.n_q
    terms: dict[int, list] = {}
    j = 0
    for e, g in zip(veh.elements, a.G):
        sign = 1.0 if e.body_a == body else (-1.0 if e.body_b == body else 0.0)
        if e.kind == "maxwell":
            s_col = 2 * n + j
            j += 1
        if sign == 0.0 or e.axis != "y":
            continue
        # the element pulls body B by -F and body A by +F along +y, F = k delta + c delta' (Maxwell: k_s (delta - s))
        if e.kind == "maxwell":
            for p in np.nonzero(g)[0]:
                terms.setdefault(p, []).append(sign * e.stiffness * g[p])
            terms.setdefault(s_col, []).append(-sign * e.stiffness)
            continue
        for p in np.nonzero(g)[0]:
            if e.stiffness:
                terms.setdefault(p, []).append(sign * e.stiffness * g[p])
            if e.damping:
                terms.setdefault(n + p, []).append(sign * e.damping * g[p])
    c = np.zeros(N)
    for p, values in terms.items():
        c[p] = math.fsum(values)
    return c


def as_model(p) -> "VehicleModel | None":
    """The :class:`VehicleModel` of a vehicle or model, None for the paper's
    :class:`~simulator.model.parameters.BogieParameters` (whose closed-form matrices,
    :mod:`simulator.model.matrices`, the functions of the model layer keep using)."""
    if isinstance(p, VehicleModel):
        return p
    if isinstance(p, Vehicle):
        return VehicleModel(p)
    return None
