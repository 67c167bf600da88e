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

    @property
    def is_linear(self) -> bool:
        """True for the paper's model: linear creep, no flange (the linear engine runs it)."""
        return self.creep_law == "linear" and not self.flange_contact

    @property
    def description(self) -> str:
        parts = [f"creep {self.creep_law}" + (f" (mu = {self.friction_coefficient:g})"
                                                if self.creep_law != "linear" else "")]
        if self.creep_law == "polach":
            parts[0] += f", k_A = {self.polach_k_a:g}, k_S = {self.polach_k_s:g}"
        if self.flange_contact:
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
