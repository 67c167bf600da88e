"""Contact geometry of a rigid wheelset on rigid rails from wheel and rail profiles, and the
equivalent conicity (``docs/contact-geometry.md``).

Frames. The track: y lateral (+ to the right), z vertical (+ down), origin at the track centre on
the rails' tops. Each profile (:mod:`simulator.io.profiles`) is given in its own frame with y + to
the field side: the right wheel and rail are placed with y_track = offset + y_profile, the left ones
mirrored (y_track = -(offset + y_profile)). Set-up (:class:`WheelRailSetup`):

* the rails: their gauge points (the gauge face's point ``gauge_depth_m`` below the rail's top, its
  smallest z) at y_track = +-gauge/2, the tops at z = 0;
* the wheels: their flange backs (profile y = ``flange_back_y_m``) at y_track = +-flange_back/2
  relative to the axle centre; the rolling radius r(y_p) = r_0 + z_w(y_p) - z_w(0) (the nominal
  rolling circle at the wheel profile's y = 0).

For a lateral shift y of the wheelset (+ to the right) the wheelset rolls by phi (a point at +y
moves down for phi > 0; ``docs/model.md``'s sign) and drops until both wheels touch their rails.
On each side the gap is the vertical distance between rail and wheel surface, on a fine grid of
the wheel profile (spacing ``grid_m``, default 0.01 mm, profiles interpolated by PCHIP: no
overshoot at the rails' steep gauge faces); its minimum is refined by a parabola through the
three samples around it. The roll is the root of z_c,right(phi) = z_c,left(phi) (Brent, to
1e-12 rad). Contact points are the minima of the gap: every local minimum within ``two_point_m``
(default 0.01 mm) of the smallest is reported, so a tread and a flange point together are a
two-point contact.

Per wheel: the contact point on the rail (track frame) and on the wheel (its profile's y), the
rolling radius, the contact angle delta (the rail surface's slope there, + when the normal force on
the wheel points to the track centre: a flange contact has delta of 0.8-1.2 rad). The wheelset:
roll phi, the axle centre's height change, Delta r = r_right - r_left (2 gamma y for cones of
conicity gamma).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator import interrupts
from simulator.errors import InputError

#: Contact angle [rad] above which a wheel is in flange contact (the issue's 0.5 rad).
FLANGE_ANGLE_RAD = 0.5
#: A jump of the contact point: it moves by more than this [m] between neighbouring shifts.
JUMP_M = 1e-3


def parse_inclination(value) -> float:
    """A rail inclination ``"1:40"``, ``1/40`` or an angle-free ratio 0.025 -> its angle [rad] (0 for 0 or "0")."""
    if isinstance(value, bool):
        raise InputError(f"rail inclination {value!r} must be a ratio 1:N or a number")
    if isinstance(value, (int, float)):
        ratio = float(value)
    else:
        text = str(value).strip()
        try:
            if ":" in text:
                a, b = text.split(":", 1)
                ratio = float(a) / float(b)
            else:
                ratio = float(text)
        except (ValueError, ZeroDivisionError):
            raise InputError(f"rail inclination {value!r} must be a ratio 1:N (1:40, 1:20) or 0") from None
    if not (math.isfinite(ratio) and 0.0 <= ratio < 1.0):
        raise InputError(f"rail inclination {value!r} must be a ratio between 0 and 1 (1:40 = 0.025)")
    return math.atan(ratio)


@dataclasses.dataclass(frozen=True)
class WheelRailSetup:
    """Where the profiles sit: the Manchester Contact Benchmark's set-up by default (NOTICE.md).

    Attributes
    ----------
    gauge_m : float
        Track gauge [m] (1.435), measured ``gauge_depth_m`` (0.014) below the rails' tops.
    flange_back_m : float
        Distance between the wheels' flange backs [m] (1.360), the wheel profile's flange back at its
        y = ``flange_back_y_m`` (-0.070).
    rolling_radius_m : float
        Nominal rolling radius r_0 [m] (0.460), at the wheel profile's y = 0.
    rail_cant_rad : float
        A cant [rad] applied to the rail profile as read, rotating it about its origin towards the
        track centre (0: the profile is used as given; the shipped UIC60 is canted 1:40 already).
    """

    gauge_m: float = 1.435
    gauge_depth_m: float = 0.014
    flange_back_m: float = 1.360
    flange_back_y_m: float = -0.070
    rolling_radius_m: float = 0.460
    rail_cant_rad: float = 0.0

    def __post_init__(self) -> None:
        for name, low in (("gauge_m", 0.0), ("gauge_depth_m", 0.0), ("flange_back_m", 0.0),
                          ("rolling_radius_m", 0.0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= low:
                raise InputError(f"{name} = {v!r} must be a finite number > {low:g}")
        for name in ("flange_back_y_m", "rail_cant_rad"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"{name} = {v!r} must be a finite number")
        if self.flange_back_m >= self.gauge_m:
            raise InputError(f"flange-back distance {self.flange_back_m * 1e3:g} mm must be smaller than the gauge "
                             f"{self.gauge_m * 1e3:g} mm")


class _Curve:
    """z(y) by PCHIP over the profile's points; +inf outside them (no surface there)."""

    def __init__(self, y, z):
        from scipy.interpolate import PchipInterpolator

        self.y, self.z = np.asarray(y, float), np.asarray(z, float)
        self._f = PchipInterpolator(self.y, self.z, extrapolate=False)
        self._d = self._f.derivative()

    def __call__(self, y):
        v = self._f(y)
        return np.where(np.isnan(v), np.inf, v)

    def slope(self, y):
        return self._d(y)


def _rotate(y, z, angle):
    """Rotate a profile's points by ``angle`` [rad] about its origin (y towards z for angle > 0)."""
    c, s = math.cos(angle), math.sin(angle)
    return c * y - s * z, s * y + c * z


@dataclasses.dataclass
class _Side:
    """One wheel on its rail, in the right-hand side's frame (the left side mirrored)."""

    wheel_y: np.ndarray      # wheel profile y on the fine grid [m]
    wheel_lat: np.ndarray    # lateral position of those points from the axle centre [m]
    wheel_r: np.ndarray      # their rolling radius [m]
    rail: _Curve             # rail surface z(y_track) [m], top at 0
    rail_offset: float       # y_track of the rail profile's origin [m]

    def gap(self, shift: float, roll: float):
        """(Y, gap) on the wheel's grid: the rail's z minus the wheel's z, with the axle centre at z = 0."""
        c, s = math.cos(roll), math.sin(roll)
        Y = shift + c * self.wheel_lat - s * self.wheel_r
        Z = s * self.wheel_lat + c * self.wheel_r
        return Y, self.rail(Y) - Z

    def drop(self, shift: float, roll: float) -> float:
        """The axle centre's z at which this wheel touches its rail (the gap's smallest value)."""
        Y, g = self.gap(shift, roll)
        i = int(np.argmin(g))
        return min(float(_refine(g, i)[1]), self.vertex_gap(Y, roll)[0])

    def vertex_gap(self, Y, roll: float):
        """(smallest gap, its Y, its wheel-grid fractional index) at the rail's own points: a kink of the
        rail (a knife edge) is a vertex, where the wheel grid's parabola would not find its minimum."""
        ry, rz = self.rail.y, self.rail.z
        inside = (ry > Y[0]) & (ry < Y[-1])
        if not np.any(inside):
            return math.inf, math.nan, math.nan
        yv = ry[inside]
        t = np.interp(yv, Y, np.arange(Y.size, dtype=float))  # Y increases along the wheel's grid
        k = np.minimum(np.floor(t).astype(int), Y.size - 2)
        f = t - k
        c, s = math.cos(roll), math.sin(roll)
        lat = self.wheel_lat[k] * (1 - f) + self.wheel_lat[k + 1] * f
        rad = self.wheel_r[k] * (1 - f) + self.wheel_r[k + 1] * f
        gv = rz[inside] - (s * lat + c * rad)
        j = int(np.argmin(gv))
        return float(gv[j]), float(yv[j]), float(t[j])


def _refine(g, i):
    """(fractional index, value) of the minimum of samples g near index i, by a parabola."""
    if 0 < i < g.size - 1 and np.isfinite(g[i - 1]) and np.isfinite(g[i + 1]):
        a, b, c = g[i - 1], g[i], g[i + 1]
        den = a - 2.0 * b + c
        if den > 0.0:
            t = 0.5 * (a - c) / den
            return i + t, b - 0.25 * (a - c) * t
    return float(i), float(g[i])


@dataclasses.dataclass
class ContactGeometry:
    """The contact geometry over lateral shifts (:func:`contact_geometry`); arrays over the shifts, SI.

    Attributes
    ----------
    lateral_shift : ndarray (n,)
        Wheelset lateral shift relative to the track [m], + to the right.
    roll : ndarray (n,)
        Wheelset roll angle [rad] (a point at +y moves down for roll > 0).
    axle_height : ndarray (n,)
        Change of the axle centre's z from the centred position [m] (+ down).
    contact_angle, rolling_radius, rail_y, rail_z, wheel_y : dict
        Per wheel (``left``, ``right``), arrays (n,): the main contact point's angle [rad], rolling
        radius [m], its position on the rail (track frame) [m] and on the wheel (the wheel profile's
        y) [m].
    points : list of dict
        Per shift and side, every contact point (more than one: a two-point contact).
    setup : WheelRailSetup
    wheel_source, rail_source : str
    """

    lateral_shift: np.ndarray
    roll: np.ndarray
    axle_height: np.ndarray
    contact_angle: dict
    rolling_radius: dict
    rail_y: dict
    rail_z: dict
    wheel_y: dict
    points: list
    setup: WheelRailSetup
    wheel_source: str = ""
    rail_source: str = ""

    @property
    def rolling_radius_difference(self) -> np.ndarray:
        """Delta r = r_right - r_left [m]."""
        return self.rolling_radius["right"] - self.rolling_radius["left"]

    def flange_contact_shift(self) -> dict:
        """Per side, the smallest ``|y|`` [m] at which its contact angle passes 0.5 rad (None: not in the table)."""
        out = {}
        for side, sign in (("right", 1.0), ("left", -1.0)):
            y = self.lateral_shift
            mask = (sign * y >= 0.0) & (self.contact_angle[side] > FLANGE_ANGLE_RAD)
            out[side] = float(np.min(np.abs(y[mask]))) if np.any(mask) else None
        return out

    def jumps(self) -> list:
        """Where a wheel's main contact point jumps (moves by more than 1 mm on the rail between neighbours)."""
        out = []
        for side in ("left", "right"):
            d = np.abs(np.diff(self.rail_y[side]))
            for i in np.nonzero(d > JUMP_M)[0]:
                out.append({"side": side, "between_shifts_m": [float(self.lateral_shift[i]),
                                                               float(self.lateral_shift[i + 1])],
                            "rail_y_from_m": float(self.rail_y[side][i]),
                            "rail_y_to_m": float(self.rail_y[side][i + 1])})
        return out

    def two_point_shifts(self) -> dict:
        """Per side, the shifts [m] at which the wheel touches its rail at more than one point."""
        out = {"left": [], "right": []}
        for i, row in enumerate(self.points):
            for side in ("left", "right"):
                if len(row[side]) > 1:
                    out[side].append(float(self.lateral_shift[i]))
        return out

    def table(self):
        """The :class:`ContactTable` the nonlinear kernels interpolate (a uniform grid of shifts)."""
        return ContactTable.from_geometry(self)


def _sides(wheel, rail, setup: WheelRailSetup, grid_m: float):
    if wheel.kind != "wheel" or rail.kind != "rail":
        raise InputError(f"contact geometry needs a wheel and a rail profile, got a {wheel.kind} ({wheel.source}) "
                         f"and a {rail.kind} ({rail.source})")
    # rail: optional cant (about the profile's origin, the gauge side (y < 0) down), top at z = 0
    ry, rz = (_rotate(rail.y, rail.z, -setup.rail_cant_rad) if setup.rail_cant_rad else (rail.y, rail.z))
    if np.any(np.diff(ry) <= 0.0):
        raise InputError(f"{rail.source}: the rail canted by {setup.rail_cant_rad:.4g} rad is no longer a function "
                         "of y")
    top = float(np.min(rz))
    it = int(np.argmin(rz))
    # the gauge point: going from the top to the gauge side (y < y_top), where z passes top + depth
    below = np.nonzero(rz[:it + 1] >= top + setup.gauge_depth_m)[0]
    if below.size == 0:
        raise InputError(f"{rail.source}: the rail's gauge side does not reach {setup.gauge_depth_m * 1e3:g} mm below "
                         "its top: no gauge point")
    j = int(below[-1])
    zg = top + setup.gauge_depth_m
    yg = float(ry[j] + (zg - rz[j]) * (ry[j + 1] - ry[j]) / (rz[j + 1] - rz[j]))
    rail_offset = setup.gauge_m / 2.0 - yg
    rail_curve = _Curve(ry + rail_offset, rz - top)
    # wheel on its fine grid
    wc = _Curve(wheel.y, wheel.z)
    if not (wheel.y[0] < 0.0 < wheel.y[-1]):
        raise InputError(f"{wheel.source}: the wheel profile does not contain its nominal rolling circle (y = 0)")
    n = int(math.ceil((wheel.y[-1] - wheel.y[0]) / grid_m)) + 1
    wy = np.linspace(wheel.y[0], wheel.y[-1], n)
    wz = wc(wy)
    z0 = float(wc(np.array([0.0]))[0])
    wheel_offset = setup.flange_back_m / 2.0 - setup.flange_back_y_m
    side = _Side(wy, wheel_offset + wy, setup.rolling_radius_m + (wz - z0), rail_curve, rail_offset)
    return side, rail_offset, wheel_offset


def contact_geometry(wheel, rail, setup: WheelRailSetup | None = None, shifts=None, *, grid_m: float = 1e-5,
                     two_point_m: float = 1e-5) -> ContactGeometry:
    """The contact geometry of a symmetric wheelset (the same wheel profile both sides, mirrored) over
    lateral shifts (default -12 to +12 mm in 0.05 mm steps).

    Parameters
    ----------
    wheel, rail : Profile
        :func:`simulator.io.profiles.read_profile`.
    setup : WheelRailSetup, optional
    shifts : array_like, optional
        Lateral shifts [m].
    grid_m : float
        Spacing of the wheel's grid [m] (1e-5: 0.01 mm).
    two_point_m : float
        A second local minimum of the gap within this of the smallest is a second contact point [m].

    Raises
    ------
    InputError
        Profiles of the wrong kind, a wheelset that does not fit the gauge, wheels that do not touch the
        rails at y = 0 (one line).
    """
    from scipy.optimize import brentq

    setup = setup or WheelRailSetup()
    shifts = np.round(np.arange(-240, 241) * 5e-5, 12) if shifts is None else np.asarray(shifts, dtype=float)
    if shifts.ndim != 1 or shifts.size < 1 or not np.all(np.isfinite(shifts)):
        raise InputError("lateral shifts must be a 1-D array of finite numbers [m]")
    side, rail_offset, wheel_offset = _sides(wheel, rail, setup, grid_m)
    # wheels touching at y = 0: the centred wheel's gap must have a finite minimum on the rail head
    _, g0 = side.gap(0.0, 0.0)
    if not np.any(np.isfinite(g0)):
        raise InputError(f"the wheels do not touch the rails at y = 0 (wheel {wheel.source} at "
                         f"{wheel_offset * 1e3:.6g} mm, rail {rail.source} at {rail_offset * 1e3:.6g} mm from the "
                         "track centre): check the gauge and the flange-back distance")
    # the flange back must clear the rail's gauge face: at y = 0 the wheel's flange back lies inside the gauge
    base = side.drop(0.0, 0.0)
    rows = {"roll": [], "height": []}
    per = {k: {"left": [], "right": []} for k in ("angle", "radius", "rail_y", "rail_z", "wheel_y")}
    points = []

    def mismatch(phi, y):
        return side.drop(y, phi) - side.drop(-y, -phi)

    for y in shifts:
        interrupts.check()  # ~15 s for the default table: polled where a command is (issue 28)
        # the bracket grows from +-2.5 mrad to +-51 mrad (wider, a wheel can leave its rail's points)
        half = 2.5e-3
        while True:
            f_lo, f_hi = mismatch(-half, y), mismatch(half, y)
            if np.isfinite(f_lo) and np.isfinite(f_hi) and f_lo * f_hi <= 0:
                break
            half *= 2.0
            if half > 0.052:
                raise InputError(f"lateral shift {y * 1e3:.6g} mm: no roll angle within +-50 mrad puts both wheels "
                                 "on their rails (the wheelset does not fit the gauge there)")
        phi = brentq(mismatch, -half, half, args=(y,), xtol=1e-13, rtol=1e-14, maxiter=200)
        rows["roll"].append(phi)
        rows["height"].append(side.drop(y, phi) - base)
        row = {}
        for name, shift, roll, sign in (("right", y, phi, 1.0), ("left", -y, -phi, -1.0)):
            Y, g = side.gap(shift, roll)
            pts = _contact_points(side, Y, g, two_point_m, roll)
            main = pts[0]
            per["angle"][name].append(main["contact_angle_rad"])
            per["radius"][name].append(main["rolling_radius_m"])
            per["rail_y"][name].append(sign * main["y_track_m"])
            per["rail_z"][name].append(main["z_track_m"])
            per["wheel_y"][name].append(main["wheel_y_m"])
            row[name] = [{**p, "y_track_m": sign * p["y_track_m"]} for p in pts]
        points.append(row)
    arr = {k: {s: np.array(v) for s, v in d.items()} for k, d in per.items()}
    return ContactGeometry(shifts, np.array(rows["roll"]), np.array(rows["height"]), arr["angle"], arr["radius"],
                           arr["rail_y"], arr["rail_z"], arr["wheel_y"], points, setup, wheel.source, rail.source)


def single_wheel_contact(wheel, rail, setup: WheelRailSetup | None = None, shift: float = 0.0, roll: float = 0.0,
                         *, grid_m: float = 1e-5, two_point_m: float = 1e-5) -> dict:
    """One wheel on its rail (the right-hand side's frame): the axle centre's z at contact and the points.

    ``shift`` moves the wheelset towards the field side [m], ``roll`` turns it (a point at +y down) [rad].
    Returns ``{"axle_z_m", "points"}`` with the points as :func:`contact_geometry` reports them.
    """
    setup = setup or WheelRailSetup()
    side, _, _ = _sides(wheel, rail, setup, grid_m)
    Y, g = side.gap(float(shift), float(roll))
    if not np.any(np.isfinite(g)):
        raise InputError(f"the wheel does not reach the rail at shift {shift * 1e3:.6g} mm")
    return {"axle_z_m": side.drop(float(shift), float(roll)),
            "points": _contact_points(side, Y, g, two_point_m, float(roll))}


def _contact_points(side: _Side, Y, g, two_point_m: float, roll: float) -> list:
    """Every local minimum of the gap within ``two_point_m`` of the smallest, the smallest first."""
    finite = np.isfinite(g)
    i0 = int(np.argmin(np.where(finite, g, np.inf)))
    g_min = float(_refine(g, i0)[1])
    gv, yv, tv = side.vertex_gap(Y, roll)
    if gv < g_min - 1e-12:  # the contact is at a kink of the rail (a vertex): no parabola there
        k = min(int(math.floor(tv)), Y.size - 2)
        frac = tv - k
        slope = float(side.rail.slope(yv))
        return [{"y_track_m": yv, "z_track_m": float(side.rail(np.array([yv]))[0]),
                 "wheel_y_m": float(side.wheel_y[k] + frac * (side.wheel_y[k + 1] - side.wheel_y[k])),
                 "rolling_radius_m": float(side.wheel_r[k] + frac * (side.wheel_r[k + 1] - side.wheel_r[k])),
                 "contact_angle_rad": float(-math.atan(slope)), "gap_m": 0.0}]
    gg = np.where(finite, g, np.inf)
    local = np.nonzero((gg[1:-1] <= gg[:-2]) & (gg[1:-1] < gg[2:]) & (gg[1:-1] - g_min <= two_point_m))[0] + 1
    idx = sorted(set(local.tolist()) | {i0}, key=lambda i: gg[i])
    out, taken = [], []
    for i in idx:
        if any(abs(Y[i] - Y[j]) < 2e-3 for j in taken):  # the same contact patch
            continue
        taken.append(i)
        t, gv = _refine(g, i)
        k = int(math.floor(t))
        frac = t - k
        k1 = min(k + 1, Y.size - 1)
        yc = float(Y[k] + frac * (Y[k1] - Y[k]))
        slope = float(side.rail.slope(yc))
        out.append({"y_track_m": yc, "z_track_m": float(side.rail(np.array([yc]))[0]),
                    "wheel_y_m": float(side.wheel_y[k] + frac * (side.wheel_y[k1] - side.wheel_y[k])),
                    "rolling_radius_m": float(side.wheel_r[k] + frac * (side.wheel_r[k1] - side.wheel_r[k])),
                    "contact_angle_rad": float(-math.atan(slope)), "gap_m": float(gv - g_min)})
    return out


# ------------------------------------------------------------------------ equivalent conicity

def equivalent_conicity(shift, delta_r, amplitudes, method: str = "harmonic") -> np.ndarray:
    """The equivalent conicity gamma_e(A) [-] of a rolling-radius-difference function Delta r(y).

    ``harmonic``: the describing-function (harmonic) linearisation of Delta r / 2 over y = A sin(theta),
    gamma_e = (1 / (pi A)) int_0^{2 pi} (Delta r(A sin theta) / 2) sin theta d theta (Gauss-Legendre,
    256 nodes per quarter period, Delta r interpolated linearly in the table). It is the same number
    as the least-squares line through Delta r = 2 gamma y weighted by the time a sinusoidal motion spends
    at each y, 1 / sqrt(A^2 - y^2): the regression reading of EN 15302, as recalled (its text was not
    available). ``wavelength``: the kinematic (Klingel) reading, gamma_e = e r_0 (2 pi / lambda)^2 with
    lambda the wavelength of a free wheelset's kinematic oscillation of amplitude A, y'' = -Delta r(y) /
    (2 e r_0) along the track, here with e and r_0 of the set-up (:func:`klingel_conicity`).

    Parameters
    ----------
    shift, delta_r : array_like
        The table: lateral shifts [m] (increasing) and Delta r = r_right - r_left [m] there.
    amplitudes : array_like
        Amplitudes A [m], > 0 and within the table.
    """
    shift, delta_r = np.asarray(shift, float), np.asarray(delta_r, float)
    A = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    if np.any(~np.isfinite(A)) or np.any(A <= 0) or np.any(A > min(-shift[0], shift[-1]) + 1e-15):
        raise InputError(f"amplitudes {A.tolist()} m must be > 0 and within the table's shifts "
                         f"({shift[0] * 1e3:.4g} to {shift[-1] * 1e3:.4g} mm)")
    if method != "harmonic":
        raise InputError(f"equivalent conicity method {method!r} is not 'harmonic' (use klingel_conicity)")
    x, w = np.polynomial.legendre.leggauss(256)
    # over theta in [-pi/2, pi/2] both halves of the swing: (1/(pi A)) int_{-pi/2}^{pi/2} (Dr(A s) - Dr(-A s)) / 2 ... s
    th = 0.25 * math.pi * (x + 1.0) - 0.0  # [0, pi/2]
    wt = 0.25 * math.pi * w
    s = np.sin(th)
    out = []
    for a in A:
        dr_p = np.interp(a * s, shift, delta_r)
        dr_m = np.interp(-a * s, shift, delta_r)
        # int_0^{2pi} f(A sin) sin = 2 int_0^{pi/2} (f(A s) - f(-A s)) s (both quarter periods of each half)
        integral = 2.0 * np.sum(wt * 0.5 * (dr_p - dr_m) * s)
        out.append(integral / (math.pi * a))
    return np.array(out)


def klingel_conicity(shift, delta_r, amplitudes, e_m: float, r0_m: float) -> np.ndarray:
    """gamma_e(A) from the wavelength of a free wheelset's kinematic oscillation (Klingel).

    y'' = -Delta r(y) / (2 e r_0) along the track (' = d/dx), from y = A, y' = 0: lambda is the distance
    to the next maximum, gamma_e = e r_0 (2 pi / lambda)^2 (exact for a linear Delta r = 2 gamma y).
    Integrated by scipy's DOP853 (rtol 1e-10) with the table interpolated linearly.
    """
    from scipy.integrate import solve_ivp

    shift, delta_r = np.asarray(shift, float), np.asarray(delta_r, float)
    out = []
    k = 1.0 / (2.0 * e_m * r0_m)
    for a in np.atleast_1d(np.asarray(amplitudes, dtype=float)):
        def rhs(x, z):
            return [z[1], -k * np.interp(z[0], shift, delta_r)]

        def top(x, z):  # y' = 0 going down (a maximum)
            return z[1]
        top.direction = -1.0
        lam0 = 2 * math.pi * math.sqrt(max(a / max(abs(np.interp(a, shift, delta_r)) * k, 1e-30), 1e-30))
        sol = solve_ivp(rhs, (0.0, 10.0 * lam0), [a, 0.0], method="DOP853", rtol=1e-10, atol=1e-14,
                        events=top, max_step=lam0 / 50)
        ev = sol.t_events[0]
        ev = ev[ev > 1e-9 * lam0]
        if ev.size == 0:
            out.append(math.nan)
            continue
        lam = float(ev[0])
        out.append(e_m * r0_m * (2 * math.pi / lam) ** 2)
    return np.array(out)


# ------------------------------------------------------------------------ tables for the kernels

@dataclasses.dataclass(frozen=True)
class ContactTable:
    """What the nonlinear kernels interpolate, on a uniform grid of the wheelset's shift d = y - eta.

    Attributes
    ----------
    d0, step : float
        First shift and spacing [m].
    values : ndarray (n, 5)
        Columns: Delta r / 2 [m], tan delta_left, tan delta_right, 1 / cos delta_left, 1 / cos delta_right.
    max_gravitational_stiffness : float
        The largest d(tan delta_left - tan delta_right)/dd [1/m] (times Q: the stiffest lateral
        restoring force per metre, for the step's stability limit).
    """

    d0: float
    step: float
    values: np.ndarray
    max_gravitational_stiffness: float

    @property
    def d_max(self) -> float:
        return self.d0 + self.step * (self.values.shape[0] - 1)

    @classmethod
    def from_geometry(cls, g: ContactGeometry) -> "ContactTable":
        y = g.lateral_shift
        h = np.diff(y)
        if y.size < 3 or np.any(np.abs(h - h[0]) > 1e-9 * abs(h[0])) or h[0] <= 0:
            raise InputError("the contact table needs shifts on a uniform increasing grid")
        dl, dr = g.contact_angle["left"], g.contact_angle["right"]
        vals = np.column_stack([0.5 * g.rolling_radius_difference, np.tan(dl), np.tan(dr), 1.0 / np.cos(dl),
                                1.0 / np.cos(dr)])
        stiff = float(np.max(np.abs(np.diff(vals[:, 1] - vals[:, 2]) / h)))
        return cls(float(y[0]), float(h[0]), np.ascontiguousarray(vals), stiff)

    def at(self, d):
        """The columns interpolated linearly at shifts d [m] (clamped to the table), as the kernels do."""
        d = np.asarray(d, dtype=float)
        t = np.clip((d - self.d0) / self.step, 0.0, self.values.shape[0] - 1.0)
        i = np.minimum(np.floor(t).astype(int), self.values.shape[0] - 2)
        f = (t - i)[..., None]
        return self.values[i] * (1.0 - f) + self.values[i + 1] * f
