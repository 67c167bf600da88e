"""Bogie model parameters in the paper's symbols, SI units.

The symbols follow section 2 of the paper and the table of ``docs/model.md`` (section 1):
``e``, ``a`` and ``b`` are *half* distances and ``Q`` is the *wheel* load
(2Q is the wheelset load).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

from simulator.errors import InputError

#: Symbol -> (unit, description, kind). ``kind`` is the validation rule:
#: "positive" (finite and > 0) or "non-negative" (finite and >= 0).
PARAMETER_INFO: dict[str, tuple[str, str, str]] = {
    "m_b": ("kg", "bogie frame mass", "positive"),
    "I_b": ("kg m^2", "bogie frame yaw inertia", "positive"),
    "m_0": ("kg", "wheelset mass", "positive"),
    "I_0": ("kg m^2", "wheelset yaw inertia", "positive"),
    "k_x": ("N/m", "longitudinal primary stiffness per axle box", "non-negative"),
    "k_y": ("N/m", "lateral primary stiffness per axle box", "non-negative"),
    "c_x": ("N s/m", "longitudinal primary damping per axle box", "non-negative"),
    "c_y": ("N s/m", "lateral primary damping per axle box", "non-negative"),
    "e": ("m", "half the distance between the wheel-rail contact points", "positive"),
    "a": ("m", "half the wheelbase", "positive"),
    "b": ("m", "half the lateral distance between axle boxes", "positive"),
    "r": ("m", "wheel rolling radius", "positive"),
    "gamma_e": ("1", "equivalent conicity", "positive"),
    "kappa": ("1", "creepage coefficient (creep force coefficient = kappa Q)", "positive"),
    "Q": ("N", "wheel load (2Q is the wheelset load)", "positive"),
}


@dataclasses.dataclass(frozen=True)
class BogieParameters:
    """Parameters of the 6-DOF bogie of eqs. (3)-(8), SI units.

    The defaults are the Y32 bogie of section 3 of the paper, in the
    equations' own terms (half distances, wheel load; see ``docs/model.md``, section 1).

    Parameters
    ----------
    m_b : float
        Bogie frame mass [kg].
    I_b : float
        Bogie frame yaw inertia [kg m^2].
    m_0 : float
        Wheelset mass [kg].
    I_0 : float
        Wheelset yaw inertia [kg m^2].
    k_x, k_y : float
        Longitudinal and lateral primary stiffness per axle box [N/m].
    c_x, c_y : float
        Longitudinal and lateral primary damping per axle box [N s/m].
    e : float
        Half the distance between the contact points [m].
    a : float
        Half the wheelbase [m].
    b : float
        Half the lateral distance between the axle boxes [m].
    r : float
        Wheel radius [m].
    gamma_e : float
        Equivalent conicity [-].
    kappa : float
        Creepage coefficient [-]; the creep force coefficient is kappa Q.
    Q : float
        Wheel load [N].

    Raises
    ------
    InputError
        If a value is not finite, or not positive (non-negative for the stiffnesses and dampings:
        k_x = k_y = c_x = c_y = 0 is Klingel's free wheelset, issue 27).
    """

    m_b: float = 3700.0
    I_b: float = 3800.0
    m_0: float = 1400.0
    I_0: float = 790.0
    k_x: float = 50e6
    k_y: float = 7e6
    c_x: float = 30e3
    c_y: float = 11e3
    e: float = 0.75
    a: float = 1.28
    b: float = 1.0
    r: float = 0.445
    gamma_e: float = 0.124
    kappa: float = 188.0
    Q: float = 55e3

    def __post_init__(self) -> None:
        for name, (unit, _, kind) in PARAMETER_INFO.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"parameter {name} = {value!r} must be a number in {unit}")
            value = float(value)
            object.__setattr__(self, name, value)
            if not math.isfinite(value):
                raise InputError(f"parameter {name} = {value!r} must be finite")
            if kind == "positive" and value <= 0.0:
                raise InputError(f"parameter {name} = {value!r} must be > 0 [{unit}]")
            if kind == "non-negative" and value < 0.0:
                raise InputError(f"parameter {name} = {value!r} must be >= 0 [{unit}]")

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> "BogieParameters":
        """Build from a mapping; omitted names take the Y32 value.

        Raises
        ------
        InputError
            For an unknown name (the message lists the known ones) or a bad value.
        """
        unknown = sorted(set(values) - set(PARAMETER_INFO))
        if unknown:
            raise InputError(
                f"unknown vehicle parameter {unknown[0]!r}; known: {', '.join(PARAMETER_INFO)}"
            )
        return cls(**dict(values))

    def replace(self, **changes: Any) -> "BogieParameters":
        """A copy with some parameters changed (validated)."""
        return BogieParameters.from_mapping({**self.as_dict(), **changes})

    def as_dict(self) -> dict[str, float]:
        """Parameters as a plain ``{symbol: value}`` dictionary, SI units."""
        return {name: getattr(self, name) for name in PARAMETER_INFO}


#: The Y32 bogie of the paper (section 3).
Y32 = BogieParameters()


#: A parameter given in a scenario or on the command line may lie this factor either side of the
#: Y32's value: wider than any bogie, far from where the eigenvalue problem (products of up to four
#: parameters) overflows or loses every digit. The API takes any finite value (limits such as
#: k_x -> 0 are tested through it).
MAGNITUDE_RANGE = 1e6


def magnitude_range(name: str) -> tuple[float, float]:
    """The (low, high) a user may give parameter ``name``: :data:`MAGNITUDE_RANGE` around the Y32's."""
    ref = float(getattr(BogieParameters, name))
    return ref / MAGNITUDE_RANGE, ref * MAGNITUDE_RANGE
