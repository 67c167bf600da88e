"""The built-in vehicles, each a description (:mod:`simulator.model.vehicle`) made from named parameters.

``y32-bogie``
    The paper's bogie (section 2): a free frame on two wheelsets, the Y32 values of
    section 3 (:data:`simulator.model.parameters.Y32`). Its description, assembled, gives
    the matrices of eqs. (3)-(8) (:mod:`simulator.model.matrices`).
``coach-y32``
    A carbody (lateral, yaw, roll) on two Y32 bogies: the paper's frame, wheelsets, primary
    suspension and creep under each, the bogie centres at x = +L and -L, the wheelsets at
    +L + a, +L - a, -L + a, -L - a (front to rear: ``1`` to ``4``). Per bogie and side a
    secondary lateral spring and damper (at the centre line), a longitudinal spring and a
    vertical spring and damper at offsets +-b_sx and +-b_sz, and a yaw damper (a Maxwell
    element: damping c_yd in series with the stiffness k_yd of its bushes) at +-b_yd. The
    secondary elements join the carbody's point h_c below its centre of gravity to the frame's
    centre plane; gravity acts on the carbody's roll (-m_c g h_c). ``c_yd = 0`` removes the
    yaw dampers.

    **An example vehicle, not a real one.** Its values are those of the issue that asked for
    it (the project's issue 24): of the order of a 26 m passenger coach of about 45 t
    (a 32 t carbody, bogie pivots 19 m apart, air-spring secondary suspension of
    0.16-0.43 MN/m per side, yaw dampers of 250 kN s/m on 10 MN/m bushes), chosen to be
    plausible, not measured on any vehicle.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Mapping

from simulator.errors import InputError
from simulator.model.parameters import PARAMETER_INFO, BogieParameters
from simulator.model.vehicle import AccelerationPoint, Body, Element, Vehicle, Wheelset

#: The coach's own parameters (beyond its bogies'): symbol -> (unit, description, kind, default).
#: ``kind``: "positive" (> 0), "non-negative" (>= 0) or "finite".
COACH_PARAMETERS: dict[str, tuple[str, str, str, float]] = {
    "m_c": ("kg", "carbody mass", "positive", 32000.0),
    "I_cz": ("kg m^2", "carbody yaw inertia", "positive", 1.97e6),
    "I_cx": ("kg m^2", "carbody roll inertia", "positive", 5.68e4),
    "h_c": ("m", "carbody centre of gravity above the secondary suspension's plane", "non-negative", 0.8),
    "L": ("m", "half the distance between the bogie centres", "positive", 9.5),
    "z_floor": ("m", "floor below the carbody's centre of gravity (where comfort is measured)", "finite", 0.6),
    "k_sy": ("N/m", "secondary lateral stiffness per side (at the centre line)", "non-negative", 1.6e5),
    "c_sy": ("N s/m", "secondary lateral damping per side (at the centre line)", "non-negative", 1.5e4),
    "k_sx": ("N/m", "secondary longitudinal stiffness per side", "non-negative", 1.6e5),
    "b_sx": ("m", "lateral offset of the secondary longitudinal springs", "positive", 1.0),
    "k_sz": ("N/m", "secondary vertical stiffness per side", "non-negative", 4.3e5),
    "c_sz": ("N s/m", "secondary vertical damping per side", "non-negative", 2.0e4),
    "b_sz": ("m", "lateral offset of the secondary vertical springs and dampers", "positive", 1.0),
    "c_yd": ("N s/m", "yaw damper damping per side (0: no yaw dampers)", "non-negative", 2.5e5),
    "k_yd": ("N/m", "yaw damper series stiffness per side (its bushes)", "positive", 1.0e7),
    "b_yd": ("m", "lateral offset of the yaw dampers", "positive", 1.3),
}


def _bogie_table() -> dict[str, tuple[str, str, str, float]]:
    y32 = BogieParameters()
    return {name: (unit, doc, kind, getattr(y32, name)) for name, (unit, doc, kind) in PARAMETER_INFO.items()}


@dataclasses.dataclass(frozen=True)
class VehicleType:
    """A built-in vehicle: its parameters and how its description is made from them.

    Attributes
    ----------
    name : str
    summary : str
        One line for ``bogie vehicles``.
    parameters : dict
        symbol -> (unit, description, kind, default).
    build : callable
        ``build(values) -> Vehicle`` from a complete, validated ``{symbol: value}``.
    source : str
        Where the default values come from.
    """

    name: str
    summary: str
    parameters: dict
    build: Callable[[Mapping[str, float]], Vehicle]
    source: str

    @property
    def defaults(self) -> dict[str, float]:
        return {k: v[3] for k, v in self.parameters.items()}

    def check(self, values: Mapping[str, Any]) -> dict[str, float]:
        """``values`` completed with the defaults and validated: one line naming a bad or unknown one."""
        unknown = sorted(set(values) - set(self.parameters))
        if unknown:
            raise InputError(f"unknown parameter {unknown[0]!r} of vehicle {self.name!r}; known: "
                             f"{', '.join(self.parameters)}")
        out = {}
        for name, (unit, _, kind, default) in self.parameters.items():
            v = values.get(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise InputError(f"parameter {name} = {v!r} of vehicle {self.name!r} must be a number in {unit}")
            v = float(v)
            if not math.isfinite(v):
                raise InputError(f"parameter {name} = {v!r} of vehicle {self.name!r} must be finite [{unit}]")
            if kind == "positive" and v <= 0.0:
                raise InputError(f"parameter {name} = {v!r} of vehicle {self.name!r} must be > 0 [{unit}]")
            if kind == "non-negative" and v < 0.0:
                raise InputError(f"parameter {name} = {v!r} of vehicle {self.name!r} must be >= 0 [{unit}]")
            out[name] = v
        return out

    def make(self, values: Mapping[str, Any] | None = None) -> Vehicle:
        """The vehicle with ``values`` (the defaults for the rest)."""
        full = self.check(dict(values or {}))
        return dataclasses.replace(self.build(full), parameters=full, builder=self.make)


def _primary(frame: str, wheelsets: list[tuple[str, float]], p: Mapping[str, float]) -> list[Element]:
    """The primary suspension of one bogie: per wheelset (name, x from the frame centre) and side,
    a lateral and a longitudinal Kelvin-Voigt element between the frame's axle-box point and the
    wheelset's (``docs/model.md``, section 1)."""
    out = []
    for ws, x in wheelsets:
        for side, s in (("left", -1.0), ("right", 1.0)):
            y = s * p["b"]
            out.append(Element(f"{ws}.primary_lateral_{side}", "kelvin-voigt", frame, (x, y, 0.0), ws, (0.0, y, 0.0),
                               "y", p["k_y"], p["c_y"]))
            out.append(Element(f"{ws}.primary_longitudinal_{side}", "kelvin-voigt", frame, (x, y, 0.0), ws,
                               (0.0, y, 0.0), "x", p["k_x"], p["c_x"]))
    return out


def _wheelset_body(name: str, p: Mapping[str, float]) -> Body:
    return Body(name, p["m_0"], p["I_0"], coordinates=("y", "psi"), kind="wheelset", angle_scale_m=p["a"])


def _wheelset(name: str, body: str, x: float, p: Mapping[str, float]) -> Wheelset:
    return Wheelset(name, body, x, p["e"], p["r"], p["gamma_e"], p["kappa"], p["Q"])


def _frame_points(frame: str, prefix: str, a: float, where: str) -> list[AccelerationPoint]:
    return [AccelerationPoint(f"{prefix}_centre", frame, (0.0, 0.0, 0.0), "centre", f"lateral acceleration at the {where} centre"),
            AccelerationPoint(f"{prefix}_front", frame, (a, 0.0, 0.0), "front",
                              f"lateral acceleration of the {where} above its front wheelset"),
            AccelerationPoint(f"{prefix}_rear", frame, (-a, 0.0, 0.0), "rear",
                              f"lateral acceleration of the {where} above its rear wheelset")]


def build_y32_bogie(p: Mapping[str, float]) -> Vehicle:
    """The paper's bogie from its parameters (:data:`simulator.model.parameters.PARAMETER_INFO`)."""
    a = p["a"]
    bodies = [Body("frame", p["m_b"], p["I_b"], coordinates=("y", "psi"), kind="frame", angle_scale_m=a),
              _wheelset_body("wheelset_front", p), _wheelset_body("wheelset_rear", p)]
    elements = _primary("frame", [("wheelset_front", a), ("wheelset_rear", -a)], p)
    wheelsets = [_wheelset("front", "wheelset_front", a, p), _wheelset("rear", "wheelset_rear", -a, p)]
    points = _frame_points("frame", "frame_acceleration", a, "frame")
    return Vehicle("y32-bogie", tuple(bodies), tuple(elements), tuple(wheelsets), tuple(points),
                   ("frame_acceleration_centre", "frame_acceleration_front", "frame_acceleration_rear"),
                   description="the paper's bogie: a free frame on two wheelsets (Y32 values, section 3)")


def build_coach_y32(p: Mapping[str, float]) -> Vehicle:
    """The example coach: a carbody on two Y32 bogies (the module docstring)."""
    a, L, hc = p["a"], p["L"], p["h_c"]
    bodies = [Body("carbody", p["m_c"], p["I_cz"], p["I_cx"], coordinates=("y", "psi", "phi"),
                   gravity_height_m=hc, kind="carbody", angle_scale_m=L)]
    elements, wheelsets, points = [], [], []
    points += [AccelerationPoint(f"carbody_acceleration_{loc}", "carbody", (x, 0.0, p["z_floor"]), loc,
                                 f"lateral acceleration of the carbody floor {where}")
               for loc, x, where in (("front", L, "above the front bogie centre"), ("centre", 0.0, "at the centre"),
                                     ("rear", -L, "above the rear bogie centre"))]
    for bogie, xb in (("1", L), ("2", -L)):
        frame = f"frame_{bogie}"
        bodies.append(Body(frame, p["m_b"], p["I_b"], coordinates=("y", "psi"), kind="frame", angle_scale_m=a))
    numbers = iter("1234")
    for bogie, xb in (("1", L), ("2", -L)):
        frame = f"frame_{bogie}"
        ws = []
        for dx in (a, -a):
            k = next(numbers)
            bodies.append(_wheelset_body(f"wheelset_{k}", p))
            wheelsets.append(_wheelset(k, f"wheelset_{k}", xb + dx, p))
            ws.append((f"wheelset_{k}", dx))
        elements += _primary(frame, ws, p)
        for side, s in (("left", -1.0), ("right", 1.0)):
            # carbody points h_c below its centre of gravity (z down), frame points in its centre plane
            elements.append(Element(f"{frame}.secondary_lateral_{side}", "kelvin-voigt", "carbody", (xb, 0.0, hc),
                                    frame, (0.0, 0.0, 0.0), "y", p["k_sy"], p["c_sy"]))
            y = s * p["b_sx"]
            elements.append(Element(f"{frame}.secondary_longitudinal_{side}", "spring", "carbody", (xb, y, hc), frame,
                                    (0.0, y, 0.0), "x", p["k_sx"]))
            y = s * p["b_sz"]
            elements.append(Element(f"{frame}.secondary_vertical_{side}", "kelvin-voigt", "carbody", (xb, y, hc),
                                    frame, (0.0, y, 0.0), "z", p["k_sz"], p["c_sz"]))
            if p["c_yd"] > 0.0:
                y = s * p["b_yd"]
                elements.append(Element(f"{frame}.yaw_damper_{side}", "maxwell", "carbody", (xb, y, hc), frame,
                                        (0.0, y, 0.0), "x", p["k_yd"], p["c_yd"]))
        points += _frame_points(frame, f"frame_{bogie}_acceleration", a, f"bogie {bogie} frame")
    return Vehicle("coach-y32", tuple(bodies), tuple(elements), tuple(wheelsets), tuple(points),
                   ("carbody_acceleration_front", "carbody_acceleration_centre", "carbody_acceleration_rear"),
                   description="example coach: a carbody (lateral, yaw, roll) on two Y32 bogies, secondary "
                               "suspension and yaw dampers (values of issue 24, not a real vehicle)")


#: The built-in vehicles by name (``vehicle.model`` of a scenario; ``bogie vehicles``).
VEHICLES: dict[str, VehicleType] = {
    "y32-bogie": VehicleType("y32-bogie", "the paper's bogie: a free frame on two wheelsets (6 coordinates)",
                             _bogie_table(), build_y32_bogie, "the paper, section 3 (Y32)"),
    "coach-y32": VehicleType("coach-y32", "example coach: carbody (y, psi, phi) on two Y32 bogies, secondary "
                                          "suspension, yaw dampers (15 coordinates)",
                             {**_bogie_table(), **COACH_PARAMETERS}, build_coach_y32,
                             "bogies: the paper (Y32); carbody and secondary: example values (issue 24)"),
}
#: The default vehicle.
DEFAULT_VEHICLE = "y32-bogie"


def get_vehicle_type(name: str) -> VehicleType:
    """A built-in vehicle by name; one line listing the known ones otherwise."""
    try:
        return VEHICLES[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown vehicle {name!r}; built-in: {', '.join(VEHICLES)} (bogie vehicles lists them)") \
            from None


def get_vehicle(name: str = DEFAULT_VEHICLE, **parameters: Any) -> Vehicle:
    """A built-in vehicle with some parameters changed: ``get_vehicle("coach-y32", c_yd=0.0)``."""
    return get_vehicle_type(name).make(parameters)


def y32_vehicle(p: BogieParameters) -> Vehicle:
    """The ``y32-bogie`` description of a :class:`~simulator.model.parameters.BogieParameters`."""
    return VEHICLES["y32-bogie"].make(p.as_dict())
