"""Wheel-rail contact: creep laws (saturation of the creep force) and flange contact.

The paper's bogie with only the contact changed (``docs/model.md``, "Nonlinear
wheel-rail contact"). Per wheel of wheelset i, with f = kappa Q the paper's
creep coefficient and eta_i the alignment at that wheelset:

* creepages xi_y = y_i'/V - alpha_i, xi_x = e alpha_i'/V + gamma_e (y_i - eta_i)/r
  (left wheel; the right wheel has -xi_x), resultant xi = sqrt(xi_x^2 + xi_y^2);
* saturation of the resultant: u = f xi / (mu Q), the force
  F = -mu Q g(u) (xi_x, xi_y) / xi = -f h(u) (xi_x, xi_y) with h(u) = g(u)/u;
* on wheelset i: lateral force 2 F_y minus the flange force, yaw moment 2 e F_x;
* flange contact, a dead-band spring on d = y_i - eta_i:
  F_flange = k_f (``|d|`` - delta) sign(d) for ``|d|`` > delta, 0 inside the clearance.

The creep laws (:data:`CREEP_LAWS`), g(u) of the normalised creepage u:

``linear``
    g(u) = u: the paper's linear creep forces exactly.
``vermeulen-johnson``
    g(u) = u - u^2/3 + u^3/27 for u < 3, 1 for u >= 3 (Vermeulen and Johnson's
    cubic saturation of the resultant; a recalled form, checked here for its
    continuity of value and slope at u = 3).
``polach``
    epsilon = (pi/4) u, g = (2/pi) (k_A epsilon / (1 + (k_A epsilon)^2) + arctan(k_S epsilon))
    (Polach's method, Vehicle System Dynamics 33 (1999) suppl. and Wear 258
    (2005) 992; with f = G a b c_jj, epsilon = (pi/4) f s / (mu Q), checked in a
    public port of Polach's code). k_A = k_S = 1 keeps the linear initial slope
    g'(0) = (k_A + k_S)/2 = 1.

All laws have g(0) = 0, g'(0) = 1 (with k_A = k_S = 1 for Polach) and g -> 1
as u -> infinity: small creepages give the paper's forces, large ones the
adhesion limit mu Q.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator.errors import InputError

#: Creep laws by name -> the integer the kernels are specialised on.
CREEP_LAWS = {"linear": 0, "vermeulen-johnson": 1, "polach": 2}


def saturation(u, law: str, k_a: float = 1.0, k_s: float = 1.0) -> np.ndarray:
    """g(u): the creep force over its adhesion limit mu Q at normalised creepage u = f xi / (mu Q) >= 0.

    Parameters
    ----------
    u : array_like
        Normalised resultant creepage [-], >= 0.
    law : {"linear", "vermeulen-johnson", "polach"}
    k_a, k_s : float
        Polach's reduction factors in the adhesion and slip areas [-].
    """
    u = np.asarray(u, dtype=float)
    if law == "linear":
        return u.copy()
    if law == "vermeulen-johnson":
        return np.where(u < 3.0, u - u**2 / 3.0 + u**3 / 27.0, 1.0)
    if law == "polach":
        eps = 0.25 * math.pi * u
        return (2.0 / math.pi) * (k_a * eps / (1.0 + (k_a * eps) ** 2) + np.arctan(k_s * eps))
    raise InputError(f"unknown creep law {law!r}; known: {', '.join(CREEP_LAWS)}")


def saturation_ratio(u, law: str, k_a: float = 1.0, k_s: float = 1.0) -> np.ndarray:
    """h(u) = g(u) / u, finite at u = 0 (h(0) = 1 for the linear slope): the kernels' form.

    The creep force is -f h(u) (xi_x, xi_y); h removes the 0/0 of
    g(u) / xi at a vanishing creepage.
    """
    u = np.asarray(u, dtype=float)
    if law == "linear":
        return np.ones_like(u)
    if law == "vermeulen-johnson":
        with np.errstate(divide="ignore"):
            return np.where(u < 3.0, 1.0 - u / 3.0 + u * u / 27.0, 1.0 / np.maximum(u, 3.0))
    if law == "polach":
        eps = 0.25 * math.pi * u
        za, zs = k_a * eps, k_s * eps
        # arctan(z)/z with its series below 1e-4 (error < z^4/5 = 2e-17)
        with np.errstate(divide="ignore", invalid="ignore"):
            atan_z = np.where(zs < 1e-4, 1.0 - zs * zs / 3.0, np.arctan(zs) / np.where(zs < 1e-4, 1.0, zs))
        return 0.5 * (k_a / (1.0 + za * za) + k_s * atan_z)
    raise InputError(f"unknown creep law {law!r}; known: {', '.join(CREEP_LAWS)}")


def flange_force(d, clearance: float, stiffness: float) -> np.ndarray:
    """Dead-band flange spring: k_f (``|d|`` - delta) sign(d) for ``|d|`` > delta, else 0 [N].

    Parameters
    ----------
    d : array_like
        Wheelset lateral displacement relative to the track y_i - eta_i [m].
    clearance : float
        delta [m].
    stiffness : float
        k_f [N/m].
    """
    d = np.asarray(d, dtype=float)
    return np.where(np.abs(d) > clearance, stiffness * (np.abs(d) - clearance) * np.sign(d), 0.0)


@dataclasses.dataclass(frozen=True)
class Contact:
    """The wheel-rail contact model of a run (scenario table ``[contact]``).

    Attributes
    ----------
    creep_law : str
        ``linear`` (default: the paper), ``vermeulen-johnson`` or ``polach`` (:data:`CREEP_LAWS`).
    friction_coefficient : float
        mu [-], > 0 (0.3: dry rail).
    polach_k_a, polach_k_s : float
        Polach's reduction factors [-], > 0 (1, 1: the linear initial slope).
    flange_contact : bool
        Whether the flange stops the wheelset (dead-band spring).
    flange_clearance_m : float
        delta [m], >= 0 (0.0075: the lateral play of a UIC wheel on UIC 60 rail).
    flange_stiffness_n_m : float
        k_f [N/m], >= 0 (15e6).
    profiles : bool
        Drive the contact by the contact geometry of a wheel and a rail profile
        (:mod:`simulator.model.contact_geometry`; ``docs/contact-geometry.md``): Delta r(d) in place of
        2 gamma_e d, the contact angles' normal forces in place of the dead-band flange (which is then
        not used), the creep forces in the contact planes.
    wheel_profile, rail_profile : str
        The profile files ("": the shipped S1002 and UIC60 1:40 of the Manchester Contact Benchmark),
        read by :func:`simulator.io.profiles.with_profiles` into ``wheel`` and ``rail``.
    track_gauge_m, flange_back_m : float
        Their set-up [m] (1.435, 1.360: the benchmark's), > 0.
    rail_inclination : str
        Cant applied to the rail profile as read ("0": as given; "1:40").
    conicity_amplitude_m : float
        > 0: the linear model's gamma_e is the profiles' equivalent conicity at this amplitude [m]
        (harmonic linearisation); 0: the vehicle's own gamma_e.

    Raises
    ------
    InputError
        For an unknown law or a value out of range (one line naming it).
    """

    creep_law: str = "linear"
    friction_coefficient: float = 0.3
    polach_k_a: float = 1.0
    polach_k_s: float = 1.0
    flange_contact: bool = False
    flange_clearance_m: float = 0.0075
    flange_stiffness_n_m: float = 15e6
    profiles: bool = False
    wheel_profile: str = ""
    rail_profile: str = ""
    track_gauge_m: float = 1.435
    flange_back_m: float = 1.360
    rail_inclination: str = "0"
    conicity_amplitude_m: float = 0.0
    #: The profiles themselves (:class:`simulator.io.profiles.Profile`), attached by
    #: :func:`simulator.io.profiles.with_profiles` (the model layer reads no files).
    wheel: object = dataclasses.field(default=None, compare=False, repr=False)
    rail: object = dataclasses.field(default=None, compare=False, repr=False)

    def as_dict(self) -> dict:
        """The settings (JSON, file attributes), without the profiles' points."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in ("wheel", "rail")}

    def __post_init__(self) -> None:
        if self.creep_law not in CREEP_LAWS:
            raise InputError(f"contact.creep_law = {self.creep_law!r} is not one of: {', '.join(CREEP_LAWS)}")
        for name, low, strict in (("friction_coefficient", 0.0, True), ("polach_k_a", 0.0, True),
                                  ("polach_k_s", 0.0, True), ("flange_clearance_m", 0.0, False),
                                  ("flange_stiffness_n_m", 0.0, False)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or \
                    (v <= low if strict else v < low):
                raise InputError(f"contact.{name} = {v!r} must be a finite number {'>' if strict else '>='} {low:g}")
            object.__setattr__(self, name, float(v))
        if not isinstance(self.flange_contact, bool):
            raise InputError(f"contact.flange_contact = {self.flange_contact!r} must be true or false")
        if not isinstance(self.profiles, bool):
            raise InputError(f"contact.profiles = {self.profiles!r} must be true or false")
        for name in ("wheel_profile", "rail_profile", "rail_inclination"):
            if not isinstance(getattr(self, name), str):
                raise InputError(f"contact.{name} = {getattr(self, name)!r} must be a string")
        for name, strict in (("track_gauge_m", True), ("flange_back_m", True), ("conicity_amplitude_m", False)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or \
                    (v <= 0 if strict else v < 0):
                raise InputError(f"contact.{name} = {v!r} must be a finite number {'>' if strict else '>='} 0")
            object.__setattr__(self, name, float(v))
        if self.conicity_amplitude_m > 0.012:
            raise InputError(f"contact.conicity_amplitude_m = {self.conicity_amplitude_m!r} must be at most 0.012 m "
                             "(the contact table's range)")

    @property
    def is_linear(self) -> bool:
        """True for the paper's model: linear creep, no flange, no profiles (the linear engine runs it)."""
        return self.creep_law == "linear" and not self.flange_contact and not self.profiles

    @property
    def initial_slope(self) -> float:
        """g'(0) of the creep law: what the creep coefficient f = kappa Q is multiplied by in the
        contact's linearisation (1 for linear and Vermeulen-Johnson, (k_A + k_S)/2 for Polach)."""
        if self.creep_law == "polach":
            return 0.5 * (self.polach_k_a + self.polach_k_s)
        return 1.0

    def linearised(self, vehicle):
        """The linear model of this contact's linearisation in force: ``vehicle`` (BogieParameters,
        Vehicle or VehicleModel) with kappa times g'(0) (unchanged, the same object, where g'(0) = 1).
        Everything a nonlinear run takes from "the linear model" (the critical speed, the hunting
        frequency, the warm-up, the step rule, the linear reference) uses it (issue 27, defect 2)."""
        slope = self.initial_slope
        if slope == 1.0:
            return vehicle
        from simulator.model.vehicle import Vehicle, VehicleModel

        if isinstance(vehicle, VehicleModel):
            return VehicleModel(self.linearised(vehicle.vehicle))
        if isinstance(vehicle, Vehicle):
            if vehicle.parameters is not None and "kappa" in vehicle.parameters:
                return vehicle.replace(kappa=vehicle.parameters["kappa"] * slope)
            return dataclasses.replace(vehicle, wheelsets=tuple(dataclasses.replace(w, kappa=w.kappa * slope)
                                                                 for w in vehicle.wheelsets))
        return vehicle.replace(kappa=vehicle.kappa * slope)

    @property
    def linearisation_note(self) -> str:
        """A line saying which linearisation the linear references use ("" where it is the paper's)."""
        if self.initial_slope == 1.0:
            return ""
        return (f"the linear references (critical speed, hunting frequency, warm-up, step, linear ref) are the "
                f"contact's linearisation in force: creep coefficient x g'(0) = {self.initial_slope:.4g} "
                f"({self.creep_law}, k_A = {self.polach_k_a:g}, k_S = {self.polach_k_s:g})")

    @property
    def uses_conicity_table(self) -> bool:
        """Whether the linear model's gamma_e comes from the profiles (``conicity_amplitude_m`` > 0)."""
        return self.conicity_amplitude_m > 0.0

    def geometry(self):
        """The profiles' :class:`~simulator.model.contact_geometry.ContactGeometry` (-12 to 12 mm, 0.05 mm;
        computed once per process for the same files and set-up)."""
        if self.wheel is None or self.rail is None:
            raise InputError("contact.profiles: the wheel and rail profiles are not loaded (build the contact with "
                             "simulator.io.profiles.with_profiles, as a scenario's contact is)")
        return _geometry(self.wheel, self.rail, self.track_gauge_m, self.flange_back_m, self.rail_inclination)

    def table(self):
        """The :class:`~simulator.model.contact_geometry.ContactTable` the kernels interpolate."""
        return self.geometry().table()

    def equivalent_conicity(self, amplitude_m: float | None = None) -> float:
        """The profiles' equivalent conicity at ``amplitude_m`` (default ``conicity_amplitude_m``) [-]."""
        from simulator.model.contact_geometry import equivalent_conicity

        g = self.geometry()
        a = self.conicity_amplitude_m if amplitude_m is None else amplitude_m
        return float(equivalent_conicity(g.lateral_shift, g.rolling_radius_difference, [a])[0])

    @property
    def clearance_m(self) -> float:
        """The wheelset's displacement at which the flange takes over [m]: the dead band delta, or with
        profiles the smallest shift at which a contact angle passes 0.5 rad."""
        if not self.profiles:
            return self.flange_clearance_m
        fl = [v for v in self.geometry().flange_contact_shift().values() if v is not None]
        return min(fl) if fl else 0.012

    def with_conicity(self, vehicle):
        """``vehicle`` (BogieParameters or Vehicle) with gamma_e from the profiles when
        ``conicity_amplitude_m`` > 0, else unchanged."""
        if not self.uses_conicity_table:
            return vehicle
        gamma = self.equivalent_conicity()
        from simulator.model.vehicle import Vehicle

        if isinstance(vehicle, Vehicle):
            if vehicle.parameters is not None and "gamma_e" in vehicle.parameters:
                return vehicle.replace(gamma_e=gamma)
            return dataclasses.replace(vehicle, wheelsets=tuple(dataclasses.replace(w, gamma_e=gamma)
                                                                 for w in vehicle.wheelsets))
        return vehicle.replace(gamma_e=gamma)

    @property
    def description(self) -> str:
        parts = [f"creep {self.creep_law}" + (f" (mu = {self.friction_coefficient:g})"
                                                if self.creep_law != "linear" else "")]
        if self.creep_law == "polach":
            parts[0] += f", k_A = {self.polach_k_a:g}, k_S = {self.polach_k_s:g}"
        if self.profiles:
            from pathlib import Path

            w = Path(self.wheel_profile).name if self.wheel_profile else "S1002"
            r = Path(self.rail_profile).name if self.rail_profile else "UIC60 1:40"
            parts.append(f"profiles {w} / {r} (gauge {self.track_gauge_m * 1e3:g} mm)")
        elif self.flange_contact:
            parts.append(f"flange at {self.flange_clearance_m * 1e3:.3g} mm, {self.flange_stiffness_n_m:.3g} N/m")
        return "; ".join(parts)

    def forces(self, p, V: float, q, qd, eta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contact forces on one wheelset: (lateral force, yaw moment, flange force) [N, N m, N].

        A numpy reference of what the kernel computes (for tests and the solve_ivp check).

        Parameters
        ----------
        p : BogieParameters
        V : float
            Speed [m/s].
        q, qd : (y, alpha) and their rates of the wheelset [m, rad; m/s, rad/s]
        eta : float or array
            Alignment at the wheelset [m].
        """
        y, a = q
        yd, ad = qd
        f = p.kappa * p.Q
        xi_y = np.asarray(yd) / V - a
        d = np.asarray(y) - eta
        xi_x = p.e * np.asarray(ad) / V + p.gamma_e * d / p.r
        xi = np.sqrt(xi_x**2 + xi_y**2)
        u = f * xi / (self.friction_coefficient * p.Q)
        h = saturation_ratio(u, self.creep_law, self.polach_k_a, self.polach_k_s)
        Fy, Fx = -f * h * xi_y, -f * h * xi_x
        fl = flange_force(d, self.flange_clearance_m, self.flange_stiffness_n_m) if self.flange_contact \
            else np.zeros_like(d)
        return 2.0 * Fy - fl, 2.0 * p.e * Fx, fl


#: The paper's contact: linear creep forces, no flange.
LINEAR = Contact()


#: Contact geometries computed in this process, by the profiles' points and the set-up.
_GEOMETRIES: dict = {}


def _geometry(wheel, rail, gauge: float, flange_back: float, inclination: str):
    import hashlib

    from simulator.model.contact_geometry import WheelRailSetup, contact_geometry, parse_inclination

    digest = hashlib.sha1(b"".join(np.ascontiguousarray(a).tobytes() for a in (wheel.y, wheel.z, rail.y, rail.z)))
    key = (digest.hexdigest(), gauge, flange_back, inclination)
    if key not in _GEOMETRIES:
        if len(_GEOMETRIES) >= 8:
            _GEOMETRIES.pop(next(iter(_GEOMETRIES)))
        setup = WheelRailSetup(gauge_m=gauge, flange_back_m=flange_back, rail_cant_rad=parse_inclination(inclination))
        _GEOMETRIES[key] = contact_geometry(wheel, rail, setup)
    return _GEOMETRIES[key]
