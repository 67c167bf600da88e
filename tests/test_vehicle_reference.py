"""The coach-y32 vehicle assembly against an independent reference written here from the physics.

The reference below shares no code with :mod:`simulator.model.vehicle`: it has its own small
description of the coach (its own ``Link`` records, not the package's ``Element``), its own
kinematics of a body point (dx = -y psi, dy = Y + x psi - z phi, dz = y phi), and it gets the
stiffness and damping matrices as the Hessians of the potential energy and of the dissipation
function, each written as a plain function of the coordinates (and of the Maxwell strokes):
for a quadratic form f(z) = z^T H z / 2 the polarisation

    H_ii = 2 f(e_i),   H_ij = f(e_i + e_j) - f(e_i) - f(e_j)

is exact (step 1, no truncation error; only the rounding of sums of terms up to ~1e8). The
contact terms are added from the paper's linear creep law, the first-order system
x = [q, q', s] is written out by hand, the frequency response is solved one frequency at a
time and the critical speed is found by a bisection of its own.

Only the package's public results are compared with: ``VehicleModel(v).first_order``,
``.coordinates``, ``.internal_states``, ``.inputs``, ``.state_space``, ``stability.eigenvalues``,
``stability.critical_speed``, ``frequency_response.output_response`` and ``v.parameters``.

Every comparison returns a relative difference; the tests assert it is below a tolerance
derived from the rounding it has to absorb, and ``test_wrong_physics_is_seen`` shows that the
same comparisons reject a deliberately wrong model by orders of magnitude.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from simulator.model.frequency_response import output_response
from simulator.model.parameters import Y32
from simulator.model.stability import critical_speed, eigenvalues
from simulator.model.vehicle import Body, Element, Vehicle, VehicleModel, Wheelset
from simulator.model.vehicles import get_vehicle

GRAVITY = 9.80665
KMH = 1.0 / 3.6
V200 = 200.0 * KMH
V120 = 120.0 * KMH
AXIS = {"x": 0, "y": 1, "z": 2}

#: The coach's coordinates, in the order the physics fixes for q.
COACH_COORDINATES = (
    "carbody.y", "carbody.psi", "carbody.phi",
    "frame_1.y", "frame_1.psi", "frame_2.y", "frame_2.psi",
    "wheelset_1.y", "wheelset_1.psi", "wheelset_2.y", "wheelset_2.psi",
    "wheelset_3.y", "wheelset_3.psi", "wheelset_4.y", "wheelset_4.psi",
)
OUTPUTS = ("carbody_acceleration_front", "carbody_acceleration_centre", "carbody_acceleration_rear",
           "guiding_force_1")

# Tolerances (each explained where it is used).
TOL_MATRIX = 1e-12
TOL_EIG = 1e-9
TOL_VC = 1e-6
TOL_H = 1e-9


# =============================================================================== the reference

@dataclasses.dataclass(frozen=True)
class Link:
    """A suspension element of the reference: ``kv`` (stiffness k and damping c in parallel, either
    may be 0) or ``maxwell`` (damping c in series with stiffness k), from point_a of body_a to
    point_b of body_b along axis (``ground`` is a body that does not move)."""

    kind: str
    body_a: str
    point_a: tuple
    body_b: str
    point_b: tuple
    axis: str
    k: float
    c: float = 0.0


@dataclasses.dataclass
class RefVehicle:
    coordinates: list          # [(body, kind)], kind in y, psi, phi
    inertia: list              # the mass or inertia of each coordinate
    links: list                # [Link]
    gravity: list              # [(body, roll stiffness -m g h)]
    wheelsets: list            # [(body, x_k)] in input order
    points: dict               # output name -> (body, point) of the lateral acceleration outputs
    contact: dict              # f = kappa Q, e, r, gamma_e

    @property
    def index(self) -> dict:
        return {c: i for i, c in enumerate(self.coordinates)}

    @property
    def names(self) -> tuple:
        return tuple(f"{b}.{k}" for b, k in self.coordinates)


def reference_coach(p, *, carbody_fixed: bool = False, secondary: bool = True, yaw_damper: str = "maxwell",
                    z_secondary_lateral: float | None = None) -> RefVehicle:
    """The coach of the physics, from the parameter values ``p`` (a dict).

    ``carbody_fixed``: the carbody is the ground (it has no coordinates). ``secondary=False``
    removes every secondary element. ``yaw_damper`` = ``maxwell`` (the physics), ``plain`` (a
    wrong model: the series stiffness ignored) ; ``z_secondary_lateral`` overrides the height of
    the secondary lateral element's carbody point (a wrong model when not h_c).
    """
    a, L, hc, b = p["a"], p["L"], p["h_c"], p["b"]
    coords, inertia = [], []

    def body(name, items):
        for kind, value in items:
            coords.append((name, kind))
            inertia.append(value)

    if not carbody_fixed:
        body("carbody", [("y", p["m_c"]), ("psi", p["I_cz"]), ("phi", p["I_cx"])])
    for j in (1, 2):
        body(f"frame_{j}", [("y", p["m_b"]), ("psi", p["I_b"])])
    for k in (1, 2, 3, 4):
        body(f"wheelset_{k}", [("y", p["m_0"]), ("psi", p["I_0"])])
    cb = "ground" if carbody_fixed else "carbody"
    zl = hc if z_secondary_lateral is None else z_secondary_lateral

    links = []
    bogies = (("frame_1", +L, (("wheelset_1", +a), ("wheelset_2", -a))),
              ("frame_2", -L, (("wheelset_3", +a), ("wheelset_4", -a))))
    for frame, xb, axles in bogies:
        for ws, xw in axles:
            for s in (-1.0, 1.0):
                links.append(Link("kv", frame, (xw, s * b, 0.0), ws, (0.0, s * b, 0.0), "y", p["k_y"], p["c_y"]))
                links.append(Link("kv", frame, (xw, s * b, 0.0), ws, (0.0, s * b, 0.0), "x", p["k_x"], p["c_x"]))
        if not secondary:
            continue
        for s in (-1.0, 1.0):
            links.append(Link("kv", cb, (xb, 0.0, zl), frame, (0.0, 0.0, 0.0), "y", p["k_sy"], p["c_sy"]))
            y = s * p["b_sx"]
            links.append(Link("kv", cb, (xb, y, hc), frame, (0.0, y, 0.0), "x", p["k_sx"], 0.0))
            y = s * p["b_sz"]
            links.append(Link("kv", cb, (xb, y, hc), frame, (0.0, y, 0.0), "z", p["k_sz"], p["c_sz"]))
        # yaw dampers after the other elements of the bogie: left then right (the strokes' order)
        if p["c_yd"] > 0.0:
            for s in (-1.0, 1.0):
                y = s * p["b_yd"]
                if yaw_damper == "maxwell":
                    links.append(Link("maxwell", cb, (xb, y, hc), frame, (0.0, y, 0.0), "x", p["k_yd"], p["c_yd"]))
                elif yaw_damper == "plain":
                    links.append(Link("kv", cb, (xb, y, hc), frame, (0.0, y, 0.0), "x", 0.0, p["c_yd"]))
                else:
                    raise ValueError(yaw_damper)
    gravity = [] if carbody_fixed else [("carbody", -p["m_c"] * GRAVITY * hc)]
    wheelsets = [("wheelset_1", L + a), ("wheelset_2", L - a), ("wheelset_3", -L + a), ("wheelset_4", -L - a)]
    points = {} if carbody_fixed else {
        "carbody_acceleration_front": ("carbody", (L, 0.0, p["z_floor"])),
        "carbody_acceleration_centre": ("carbody", (0.0, 0.0, p["z_floor"])),
        "carbody_acceleration_rear": ("carbody", (-L, 0.0, p["z_floor"])),
    }
    contact = {"f": p["kappa"] * p["Q"], "e": p["e"], "r": p["r"], "gamma_e": p["gamma_e"]}
    return RefVehicle(coords, inertia, links, gravity, wheelsets, points, contact)


def displacement(q, index, body, point):
    """(dx, dy, dz) of a body point for coordinates q (small angles; a missing coordinate is 0)."""
    if body == "ground":
        return (0.0, 0.0, 0.0)

    def coord(kind):
        i = index.get((body, kind))
        return 0.0 if i is None else q[i]

    Y, psi, phi = coord("y"), coord("psi"), coord("phi")
    x, y, z = point
    return (-y * psi, Y + x * psi - z * phi, y * phi)


def deformation(q, index, link: Link) -> float:
    """delta = d . (u_B(R) - u_A(P))."""
    i = AXIS[link.axis]
    return displacement(q, index, link.body_b, link.point_b)[i] - displacement(q, index, link.body_a, link.point_a)[i]


def potential(veh: RefVehicle, z) -> float:
    """Potential energy for z = [q, s]: springs k delta^2/2, Maxwell k (delta - s)^2/2, gravity."""
    index, n = veh.index, len(veh.coordinates)
    q, s = z[:n], z[n:]
    U, j = 0.0, 0
    for link in veh.links:
        d = deformation(q, index, link)
        if link.kind == "maxwell":
            U += 0.5 * link.k * (d - s[j]) ** 2
            j += 1
        else:
            U += 0.5 * link.k * d ** 2
    for body, k_phi in veh.gravity:
        U += 0.5 * k_phi * q[index[(body, "phi")]] ** 2
    return U


def dissipation(veh: RefVehicle, qd) -> float:
    """Dissipation function c delta'^2/2 of the dampers in parallel (the Maxwell dampers act on s')."""
    index = veh.index
    return sum(0.5 * link.c * deformation(qd, index, link) ** 2 for link in veh.links if link.kind == "kv")


def hessian(f, n: int) -> np.ndarray:
    """The exact Hessian of a quadratic form f on R^n by polarisation (step 1)."""
    E = np.eye(n)
    fi = [f(E[i]) for i in range(n)]
    H = np.empty((n, n))
    for i in range(n):
        H[i, i] = 2.0 * fi[i]
        for j in range(i + 1, n):
            H[i, j] = H[j, i] = f(E[i] + E[j]) - fi[i] - fi[j]
    return H


class Reference:
    """The reference's matrices of M q'' + C(V) q' + K q + K_qs s = E u and c_j s_j' = -dU/ds_j."""

    def __init__(self, veh: RefVehicle):
        self.veh = veh
        n = self.n = len(veh.coordinates)
        maxwell = [link for link in veh.links if link.kind == "maxwell"]
        self.n_s = len(maxwell)
        self.c_maxwell = np.array([link.c for link in maxwell])
        self.M = np.array(veh.inertia, dtype=float)
        self.H = hessian(lambda z: potential(veh, z), n + self.n_s)       # over [q, s]
        self.C_s = hessian(lambda qd: dissipation(veh, qd), n)
        # contact (linear creep, f = kappa Q): lateral force -2 f (y'/V - psi),
        # yaw moment -2 f e (e psi'/V + gamma_e (y - eta)/r)
        c = veh.contact
        f, e, g_r = c["f"], c["e"], c["gamma_e"] / c["r"]
        self.K_c = np.zeros((n, n))
        self.C_cV = np.zeros((n, n))     # times 1/V
        self.E = np.zeros((n, len(veh.wheelsets)))
        index = veh.index
        for k, (body, _) in enumerate(veh.wheelsets):
            iy, ip = index[(body, "y")], index[(body, "psi")]
            self.C_cV[iy, iy] += 2.0 * f
            self.K_c[iy, ip] += -2.0 * f
            self.C_cV[ip, ip] += 2.0 * f * e ** 2
            self.K_c[ip, iy] += 2.0 * f * e * g_r
            self.E[ip, k] = 2.0 * f * e * g_r
        self.x_k = np.array([x for _, x in veh.wheelsets])

    def first_order(self, V: float) -> tuple[np.ndarray, np.ndarray]:
        n, ns = self.n, self.n_s
        K = self.H[:n, :n] + self.K_c
        C = self.C_s + self.C_cV / V
        m = self.M[:, None]
        A = np.zeros((2 * n + ns, 2 * n + ns))
        A[:n, n:2 * n] = np.eye(n)
        A[n:2 * n, :n] = -K / m
        A[n:2 * n, n:2 * n] = -C / m
        if ns:
            A[n:2 * n, 2 * n:] = -self.H[:n, n:] / m
            cm = self.c_maxwell[:, None]
            A[2 * n:, :n] = -self.H[n:, :n] / cm
            A[2 * n:, 2 * n:] = -self.H[n:, n:] / cm
        B = np.zeros((2 * n + ns, self.E.shape[1]))
        B[n:2 * n] = self.E / m
        return A, B

    def output_rows(self, V: float, A, B, names) -> tuple[np.ndarray, np.ndarray]:
        """C, D of the outputs: point accelerations P q'' with q'' from the equations of motion
        (rows n..2n of A and B), guiding_force_k = -2 f (y_k'/V - psi_k)."""
        n, index, f = self.n, self.veh.index, self.veh.contact["f"]
        E = np.eye(n)
        rows_c, rows_d = [], []
        for name in names:
            if name in self.veh.points:
                body, point = self.veh.points[name]
                P = np.array([displacement(E[i], index, body, point)[1] for i in range(n)])
                rows_c.append(P @ A[n:2 * n])
                rows_d.append(P @ B[n:2 * n])
            elif name.startswith("guiding_force_"):
                k = int(name.rsplit("_", 1)[1]) - 1
                body = self.veh.wheelsets[k][0]
                c = np.zeros(A.shape[0])
                c[n + index[(body, "y")]] = -2.0 * f / V
                c[index[(body, "psi")]] = 2.0 * f
                rows_c.append(c)
                rows_d.append(np.zeros(B.shape[1]))
            else:
                raise KeyError(name)
        return np.array(rows_c), np.array(rows_d)

    def response(self, V: float, f, names) -> np.ndarray:
        """H (n_f, n_y) = C (i w I - A)^-1 B U + D U, U_k = exp(i w x_k / V), one solve per frequency."""
        A, B = self.first_order(V)
        C, D = self.output_rows(V, A, B, names)
        I = np.eye(A.shape[0])
        out = []
        for w in 2.0 * math.pi * np.asarray(f, dtype=float):
            U = np.exp(1j * w * self.x_k / V)
            X = np.linalg.solve(1j * w * I - A, B @ U)
            out.append(C @ X + D @ U)
        return np.array(out)

    def growth(self, V: float) -> float:
        return float(np.linalg.eigvals(self.first_order(V)[0]).real.max())

    def critical_speed(self, v_lo=50.0 * KMH, v_hi=900.0 * KMH, n_grid=80, rtol=1e-8) -> float:
        """First zero crossing of max Re(lambda) over a geometric grid, refined by bisection to rtol."""
        grid = np.geomspace(v_lo, v_hi, n_grid)
        g = [self.growth(V) for V in grid]
        assert g[0] < 0.0, "the reference is unstable already at the bottom of the range"
        first = next(i for i, gi in enumerate(g) if gi >= 0.0)
        lo, hi = grid[first - 1], grid[first]
        while hi - lo > rtol * lo:
            mid = 0.5 * (lo + hi)
            if self.growth(mid) >= 0.0:
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)


# =============================================================================== comparisons

def matrix_difference(ref: Reference, model: VehicleModel, V: float) -> tuple[float, float]:
    """(max|dA| / max|A|, max|dB| / max|B|) between the reference and the package."""
    A, B = ref.first_order(V)
    Ap, Bp = model.first_order(V)
    if A.shape != Ap.shape or B.shape != Bp.shape:
        return math.inf, math.inf
    return float(np.abs(Ap - A).max() / np.abs(A).max()), float(np.abs(Bp - B).max() / np.abs(B).max())


def response_difference(ref: Reference, vehicle, V: float, f, names) -> np.ndarray:
    """Per output, max|dH| / max|H| between the reference and the package's output_response."""
    H = ref.response(V, f, names)
    res = output_response(vehicle, V, f, list(names))
    assert [o.name for o in res.outputs] == list(names)
    Hp = res.values
    return np.abs(Hp - H).max(axis=0) / np.abs(H).max(axis=0)


@pytest.fixture(scope="module")
def coach():
    return get_vehicle("coach-y32")


@pytest.fixture(scope="module")
def ref(coach):
    return Reference(reference_coach(dict(coach.parameters)))


@pytest.fixture(scope="module")
def coach_undamped():
    return get_vehicle("coach-y32", c_yd=0.0)


@pytest.fixture(scope="module")
def ref_undamped(coach_undamped):
    return Reference(reference_coach(dict(coach_undamped.parameters)))


# =============================================================================== 1. matrices

def test_parameters_are_the_stated_defaults(coach):
    # The physics above is written for these values; if the defaults change, the comparison
    # still holds (the reference reads them), but the critical-speed claims would need a look.
    p = coach.parameters
    expected = dict(m_b=3700, I_b=3800, m_0=1400, I_0=790, k_x=50e6, c_x=30e3, k_y=7e6, c_y=11e3, e=0.75,
                    a=1.28, b=1.0, r=0.445, gamma_e=0.124, kappa=188, Q=55e3, m_c=32000, I_cz=1.97e6,
                    I_cx=5.68e4, h_c=0.8, L=9.5, z_floor=0.6, k_sy=1.6e5, c_sy=1.5e4, k_sx=1.6e5, b_sx=1.0,
                    k_sz=4.3e5, c_sz=2.0e4, b_sz=1.0, c_yd=2.5e5, k_yd=1.0e7, b_yd=1.3)
    assert {k: float(p[k]) for k in expected} == {k: float(v) for k, v in expected.items()}


def test_coordinates_states_inputs(coach, ref):
    model = VehicleModel(coach)
    assert ref.veh.names == COACH_COORDINATES
    assert tuple(model.coordinates) == COACH_COORDINATES
    # the strokes: frame_1 yaw damper left, right, frame_2 left, right
    states = tuple(model.internal_states)
    assert len(states) == 4 == ref.n_s
    for s, (frame, side) in zip(states, [("frame_1", "left"), ("frame_1", "right"),
                                         ("frame_2", "left"), ("frame_2", "right")]):
        assert s.startswith(frame + ".") and side in s
    assert tuple(model.inputs) == ("eta_1", "eta_2", "eta_3", "eta_4")
    np.testing.assert_array_equal(model.input_offsets_m, ref.x_k)


@pytest.mark.parametrize("V", [V200, V120], ids=["200kmh", "120kmh"])
def test_first_order_matrices(coach, ref, V):
    # Expected: the reference's A (34 x 34) and B (34 x 4) from the Hessians of its own energy
    # functions. Tolerance 1e-12 of max|A| (resp. max|B|): both sides sum terms of up to ~1e8
    # (k_x b^2, k_yd b_yd^2, k_sy L^2 ...) before dividing by the inertias, so their rounding is
    # ~1e-16 of the largest term; 1e-12 leaves four orders of margin and is still ~1e7 times
    # smaller than the smallest physical term compared (test_wrong_physics_is_seen).
    A, B = ref.first_order(V)
    assert A.shape == (34, 34) and B.shape == (34, 4)
    dA, dB = matrix_difference(ref, VehicleModel(coach), V)
    assert dA < TOL_MATRIX, dA
    assert dB < TOL_MATRIX, dB


def test_first_order_matrices_without_yaw_dampers(coach_undamped, ref_undamped):
    # c_yd = 0 removes the Maxwell elements: 30 states. Same tolerance as above.
    assert ref_undamped.n_s == 0
    assert VehicleModel(coach_undamped).internal_states == ()
    dA, dB = matrix_difference(ref_undamped, VehicleModel(coach_undamped), V200)
    assert ref_undamped.first_order(V200)[0].shape == (30, 30)
    assert dA < TOL_MATRIX, dA
    assert dB < TOL_MATRIX, dB


# =============================================================================== 2. eigenvalues

def test_eigenvalues_200kmh(coach, ref):
    # Expected: eig of the reference's A. The two bogies' modes come in close pairs (the bogies
    # are identical, coupled only through the carbody), so a plain lexicographic sort could pair
    # a mode of one bogie with its twin of the other; the two sorted lists are matched by the
    # assignment that minimises the total distance instead (the same pairing a sort gives when
    # it is unambiguous). Tolerance 1e-9 of max|lambda|: A agrees to ~1e-17 of max|A|
    # (test_first_order_matrices), and an eigenvalue moves by its condition number times that;
    # the eigenvector matrix's condition number is ~2e3 here, so ~1e-13 at worst (observed 2e-15).
    lam_ref = np.sort_complex(np.linalg.eigvals(ref.first_order(V200)[0]))
    lam_pkg = np.sort_complex(np.asarray(eigenvalues(get_vehicle("coach-y32"), V200)))
    assert lam_pkg.shape == lam_ref.shape == (34,)
    rows, cols = linear_sum_assignment(np.abs(lam_ref[:, None] - lam_pkg[None, :]))
    rel = np.abs(lam_ref[rows] - lam_pkg[cols]).max() / np.abs(lam_ref).max()
    assert rel < TOL_EIG, rel


# =============================================================================== 3. critical speed

def test_critical_speed(coach, ref, coach_undamped, ref_undamped):
    # Expected: the reference's own bisection (80-point geometric grid over 50-900 km/h, bracket
    # refined to 1e-8 relative). The package bisects to 1e-7 relative, so the two agree to
    # ~1e-7 plus the (negligible, ~1e-15) difference of their matrices: 1e-6 has margin.
    vc_ref = ref.critical_speed()
    res = critical_speed(coach, v_max=900.0 * KMH)
    assert res.found
    assert abs(res.speed - vc_ref) / vc_ref < TOL_VC, (res.speed, vc_ref)

    vc0_ref = ref_undamped.critical_speed()
    res0 = critical_speed(coach_undamped, v_max=900.0 * KMH)
    assert res0.found
    assert abs(res0.speed - vc0_ref) / vc0_ref < TOL_VC, (res0.speed, vc0_ref)

    # the yaw dampers raise the critical speed (in both models)
    assert vc_ref > vc0_ref
    assert res.speed > res0.speed


# =============================================================================== 4. frequency response

def test_frequency_response_200kmh(coach, ref):
    # Expected: the reference's H = C (i w I - A)^-1 B U + D U, solved frequency by frequency,
    # its C, D rows from its own equations of motion. Tolerance 1e-9 of each column's maximum:
    # the package solves in A's eigenbasis (accurate to ~cond(eigenvectors) x 1e-16; cond is ~2e3
    # here, and the package's own rule allows up to 1e8 before it switches to direct solves), the
    # reference solves directly (~cond(i w I - A) x 1e-16). Observed: ~3e-13.
    f = np.geomspace(0.2, 20.0, 40)
    rel = response_difference(ref, coach, V200, f, OUTPUTS)
    assert np.all(rel < TOL_H), dict(zip(OUTPUTS, rel))


def test_output_rows_200kmh(coach, ref):
    # The package's C, D of these outputs against the reference's (same origin and tolerance as
    # test_first_order_matrices: rows of A and B times point rows of size <= L).
    ss = VehicleModel(coach).state_space(V200, list(OUTPUTS))
    A, B = ref.first_order(V200)
    C, D = ref.output_rows(V200, A, B, OUTPUTS)
    assert [o.name for o in ss.outputs] == list(OUTPUTS)
    relC = np.abs(ss.C - C).max(axis=1) / np.abs(C).max(axis=1)
    assert np.all(relC < TOL_MATRIX), relC
    # No input acts on the carbody directly (E has entries only in the wheelsets' yaw rows) and
    # the guiding force has no feed-through: D is exactly zero on both sides.
    assert not np.any(D) and not np.any(ss.D), (D, ss.D)


# =============================================================================== 5. the bogies alone

def _package_two_bogies(p) -> Vehicle:
    """The coach's two bogies with the carbody held fixed and no secondary suspension, built from
    the package's data classes (nothing joins the frames to the ground)."""
    a, L, b = p["a"], p["L"], p["b"]
    bodies = [Body(f"frame_{j}", p["m_b"], p["I_b"], coordinates=("y", "psi"), kind="frame") for j in (1, 2)]
    bodies += [Body(f"wheelset_{k}", p["m_0"], p["I_0"], coordinates=("y", "psi"), kind="wheelset")
               for k in (1, 2, 3, 4)]
    elements, wheelsets = [], []
    for frame, xb, axles in (("frame_1", L, (("1", a), ("2", -a))), ("frame_2", -L, (("3", a), ("4", -a)))):
        for k, xw in axles:
            ws = f"wheelset_{k}"
            for side, s in (("left", -1.0), ("right", 1.0)):
                y = s * b
                elements.append(Element(f"{ws}.lat_{side}", "kelvin-voigt", frame, (xw, y, 0.0), ws, (0.0, y, 0.0),
                                        "y", p["k_y"], p["c_y"]))
                elements.append(Element(f"{ws}.lon_{side}", "kelvin-voigt", frame, (xw, y, 0.0), ws, (0.0, y, 0.0),
                                        "x", p["k_x"], p["c_x"]))
            wheelsets.append(Wheelset(k, ws, xb + xw, p["e"], p["r"], p["gamma_e"], p["kappa"], p["Q"]))
    return Vehicle("two-y32-bogies", tuple(bodies), tuple(elements), tuple(wheelsets))


def test_fixed_carbody_gives_the_paper_bogie(coach):
    # Expected: the paper's bogie's critical speed from the package's closed-form Y32 matrices,
    # critical_speed(Y32, v_max=250 m/s) = 258.8531 km/h. With the carbody fixed and no
    # secondary suspension the coach is two identical, uncoupled Y32 bogies, whose eigenvalues
    # are the bogie's (twice), so its critical speed is exactly the bogie's. Tolerance 1e-6: the
    # bisections' brackets (1e-7 package, 1e-8 reference).
    p = dict(coach.parameters)
    y32 = critical_speed(Y32, v_max=250.0)
    assert y32.found
    assert abs(y32.speed / KMH - 258.8531) < 1e-3   # the documented value, to its printed digits

    ref = Reference(reference_coach(p, carbody_fixed=True, secondary=False))
    assert ref.n == 12 and ref.n_s == 0
    vc_ref = ref.critical_speed()
    assert abs(vc_ref - y32.speed) / y32.speed < TOL_VC, (vc_ref / KMH, y32.speed / KMH)

    vehicle = _package_two_bogies(p)
    res = critical_speed(vehicle, v_max=250.0)
    assert res.found
    assert abs(res.speed - y32.speed) / y32.speed < TOL_VC, (res.speed / KMH, y32.speed / KMH)
    # and the package assembles that vehicle as the reference does
    dA, dB = matrix_difference(ref, VehicleModel(vehicle), V200)
    assert dA < TOL_MATRIX and dB < TOL_MATRIX, (dA, dB)


# =============================================================================== 6. wrong physics is seen

def test_wrong_physics_is_seen(coach):
    p = dict(coach.parameters)
    model = VehicleModel(coach)
    f = np.geomspace(0.2, 20.0, 40)

    # (a) the secondary lateral element's carbody point at z = 0 instead of h_c: A keeps its shape,
    # the carbody's roll coupling changes by ~2 k_sy h_c / I_cx ~ 5 s^-2 (of max|A| ~ 1.3e5).
    wrong = Reference(reference_coach(p, z_secondary_lateral=0.0))
    dA, _ = matrix_difference(wrong, model, V200)
    assert dA > 1e4 * TOL_MATRIX, dA
    rel = response_difference(wrong, coach, V200, f, OUTPUTS[:3])
    assert rel.max() > 1e4 * TOL_H, rel

    # (b) the yaw dampers as plain dampers (their series stiffness ignored): 30 states instead of
    # 34, so test 1 cannot even be made; the frequency response shows it.
    wrong = Reference(reference_coach(p, yaw_damper="plain"))
    assert matrix_difference(wrong, model, V200) == (math.inf, math.inf)
    rel = response_difference(wrong, coach, V200, f, OUTPUTS)
    assert rel.max() > 1e4 * TOL_H, rel

    # (c) a smaller slip: gravity's roll stiffness forgotten. The difference is one entry of A,
    # m_c g h_c / I_cx ~ 44 s^-2.
    veh = reference_coach(p)
    veh.gravity = []
    dA, _ = matrix_difference(Reference(veh), model, V200)
    assert dA > 1e4 * TOL_MATRIX, dA
