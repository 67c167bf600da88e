"""The nonlinear contact on every wheelset of any vehicle (:class:`VehicleNonlinearModel`).

Three independent checks:

1. the paper's bogie described as a vehicle (``y32-bogie``) through the dense kernel of any vehicle
   against the paper's own generated kernels, which ``tests/test_nonlinear.py`` checks against a
   solve_ivp reference: the same equations summed in another order;
2. the coach on two Y32 bogies, every wheelset in flange contact, against a right-hand side
   written here from the physics (the suspension from the independent assembly of
   ``tests/test_vehicle_reference.py``: Hessians of the potential and of the dissipation; the
   creep and flange forces from docs/model.md, "Nonlinear wheel-rail contact") integrated by
   scipy's DOP853;
3. the coach's two bogies alone (carbody held fixed, no secondary suspension) have the paper's
   bogie's nonlinear critical speed: each is the paper's bogie.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from simulator.analysis.bifurcation import bifurcation
from simulator.analysis.hunting import HuntingDetector, hunting_frequency
from simulator.engine.ensemble import Chunk
from simulator.engine.nonlinear import NonlinearModel, VehicleNonlinearModel, flange_stability_limit
from simulator.io.profiles import with_profiles
from simulator.model.contact import Contact
from simulator.model.outputs import resolve_outputs
from simulator.model.parameters import Y32
from simulator.model.stability import critical_speed, modes
from simulator.model.vehicle import VehicleModel
from simulator.model.vehicles import get_vehicle, y32_vehicle
from test_vehicle_reference import Reference, _package_two_bogies, reference_coach

KMH = 1.0 / 3.6
LAWS = ("linear", "vermeulen-johnson", "polach")
DELTA, K_F, MU = 0.0075, 15e6, 0.3


def _contact(law: str) -> Contact:
    # Polach with k_S = 0.4 (a saturating law whose initial slope is not the linear one)
    return Contact(creep_law=law, friction_coefficient=MU, polach_k_s=0.4, flange_contact=True,
                   flange_clearance_m=DELTA, flange_stiffness_n_m=K_F)


# =============================================================================== 1. the paper's bogie

@pytest.mark.parametrize("law", LAWS)
def test_the_paper_bogie_as_a_vehicle_runs_as_its_own_kernels(law):
    # Expected: NonlinearModel (the paper's generated kernels) on the same track. The dense kernel
    # computes the same sums in another order: rounding differences of a few 1e-16 per step, which
    # the flange's stiff episodes can amplify; 1e-11 relative over 4000 steps allows ~1e-15 per step.
    V, dt, n_a, n_steps, L = 250 * KMH, 5e-4, 8, 4000, 32
    rng = np.random.default_rng(7)
    eta = np.cumsum(rng.normal(0.0, 1e-4, (2 * n_steps + 1 + n_a, L)), axis=0)
    eta = np.ascontiguousarray(eta - eta.mean(axis=0))
    names = ["frame_acceleration_front", "wheelset_track_displacement_front", "wheelset_track_displacement_rear",
             "longitudinal_creepage_front", "guiding_force_front", "guiding_force_rear"]
    model = VehicleModel(y32_vehicle(Y32))
    assert model.input_offsets_m.tolist() == [Y32.a, -Y32.a]   # front reads n_a rows ahead, rear row 0
    x_paper, x_vehicle = np.zeros((12, L)), np.zeros((12, L))
    x_paper[[2, 4]] = x_vehicle[[2, 4]] = 0.012                 # both wheelsets start in flange contact
    paper = NonlinearModel(Y32, V, _contact(law), dt, resolve_outputs(names))
    vehicle = VehicleNonlinearModel(model, V, _contact(law), dt, tuple(model.resolve_outputs(names)), (n_a, 0))
    a = paper.advance(eta, n_a, x_paper, n_steps, out=True, vmax=np.zeros((2, L)))
    b = vehicle.advance(eta, n_a, x_vehicle, n_steps, out=True, vmax=np.zeros((2, L)))
    assert [o.name for o in paper.outputs] == [o.name for o in vehicle.outputs] == names
    assert np.max(np.abs(a.out[:, 1, :])) > DELTA and np.max(np.abs(a.out[:, 2, :])) > DELTA  # both in flange contact
    for i in range(len(names)):
        scale = np.max(np.abs(a.out[:, i, :]))
        assert scale > 0 and np.max(np.abs(a.out[:, i, :] - b.out[:, i, :])) / scale < 1e-11, names[i]
    assert np.max(np.abs(x_paper - x_vehicle)) / np.max(np.abs(x_paper)) < 1e-11


def test_the_flange_step_limit_of_a_vehicle_is_the_paper_bogie_s():
    # The same stiffened system (k_f on every wheelset's lateral equation): the same RK4 limit,
    # up to the eigenvalue solver's rounding (1e-12 relative).
    c = _contact("vermeulen-johnson")
    a, b = flange_stability_limit(Y32, 200 * KMH, c), flange_stability_limit(y32_vehicle(Y32), 200 * KMH, c)
    assert math.isfinite(a) and abs(a - b) / a < 1e-12


# =============================================================================== 2. the coach

def _saturation_ratio(u: float, law: str) -> float:
    """g(u)/u written from docs/model.md: VJ's cubic, Polach's k_A = 1, k_S = 0.4."""
    if law == "linear":
        return 1.0
    if law == "vermeulen-johnson":
        return 1.0 - u / 3.0 + u * u / 27.0 if u < 3.0 else 1.0 / u
    k_a, k_s = 1.0, 0.4
    if u == 0.0:
        return 0.5 * (k_a + k_s)
    eps = 0.25 * math.pi * u
    return (2.0 / math.pi) * (k_a * eps / (1.0 + (k_a * eps) ** 2) + math.atan(k_s * eps)) / u


def _alignment(s):
    """A smooth alignment [m] of position s [m] (three sines, 6 mm peak): the wheelsets reach the flange."""
    return (3e-3 * np.sin(2 * np.pi * s / 30.0) + 2e-3 * np.sin(2 * np.pi * s / 13.0 + 1.0)
            + 1e-3 * np.sin(2 * np.pi * s / 7.0 + 2.0))


def _reference_rhs(ref: Reference, V: float, law: str, Q: float):
    """x' of the coach: M q'' = -K q - C q' - K_qs s + contact, c s' = -dU/ds (the reference's Hessians)."""
    n = ref.n
    H, Cs, M, cm = ref.H, ref.C_s, ref.M, ref.c_maxwell
    c = ref.veh.contact
    f, e, g_r = c["f"], c["e"], c["gamma_e"] / c["r"]
    idx = ref.veh.index
    ws = [(idx[(b, "y")], idx[(b, "psi")], x) for b, x in ref.veh.wheelsets]
    x_min = min(x for _, _, x in ws)

    def forces(t, q, qd):
        out = []
        for iy, ip, x in ws:
            d = q[iy] - _alignment(V * t + x - x_min)
            xi_y = qd[iy] / V - q[ip]
            xi_x = e * qd[ip] / V + g_r * d
            h = _saturation_ratio(f * math.hypot(xi_x, xi_y) / (MU * Q), law)
            flange = K_F * max(abs(d) - DELTA, 0.0) * math.copysign(1.0, d)
            out.append((iy, ip, -2.0 * f * h * xi_y - flange, -2.0 * f * e * h * xi_x, d))
        return out

    def rhs(t, z):
        q, qd, s = z[:n], z[n:2 * n], z[2 * n:]
        F = -H[:n, :n] @ q - Cs @ qd - H[:n, n:] @ s
        for iy, ip, fy, mz, _ in forces(t, q, qd):
            F[iy] += fy
            F[ip] += mz
        return np.concatenate([qd, F / M, -(H[n:, :n] @ q + H[n:, n:] @ s) / cm])

    return rhs, forces, ws, x_min


@pytest.fixture(scope="module")
def coach():
    return get_vehicle("coach-y32")


@pytest.mark.parametrize("law", LAWS)
def test_the_coach_with_every_wheelset_in_flange_contact_against_a_reference(coach, law):
    # Expected: DOP853 (rtol 1e-10) on the right-hand side above, 1 s at 450 km/h from the
    # wheelsets displaced 9 mm (alternately) on a 6 mm alignment: every wheelset in flange contact.
    # The kernel's RK4 error is estimated by its own step halving (dt, dt/2): the distance to the
    # reference must be within twice that estimate (an RK4 of order >= 1 converging to the
    # reference), plus the reference's own error (1e-7 relative). A wrong force or a wrong
    # suspension term moves the solution by O(1), far outside.
    p = dict(coach.parameters)
    ref = Reference(reference_coach(p))
    model = VehicleModel(coach)
    assert ref.veh.names == model.coordinates
    V, T = 450 * KMH, 1.0
    rhs, forces, ws, x_min = _reference_rhs(ref, V, law, p["Q"])
    z0 = np.zeros(model.n_states)
    for j, (iy, _, _) in enumerate(ws):
        z0[iy] = 0.009 * (-1) ** j
    sol = solve_ivp(rhs, (0.0, T), z0, method="DOP853", rtol=1e-10, atol=1e-13, dense_output=True, max_step=5e-3)
    assert sol.success
    names = ["carbody_acceleration_front", "wheelset_track_displacement_3", "guiding_force_1", "guiding_force_4",
             "primary_lateral_force_2"]
    outs = tuple(model.resolve_outputs(names))
    assert [o.name for o in outs] == names      # (in the vehicle's order of outputs)
    runs = {}
    for dx in (0.01, 0.005):      # the coach's offsets are whole multiples of 0.04 m (10.78 - (-10.78) etc.)
        dt = 2 * dx / V
        n_steps = int(round(T / dt))
        offs = tuple(int(round((x - x_min) / dx)) for _, _, x in ws)
        eta = np.ascontiguousarray(_alignment(np.arange(2 * n_steps + 1 + max(offs)) * dx)[:, None])
        nl = VehicleNonlinearModel(model, V, _contact(law), dt, outs, offs)
        x = np.ascontiguousarray(z0[:, None].copy())
        r = nl.advance(eta, max(offs), x, n_steps, out=True, states=True)
        runs[dx] = (np.arange(n_steps) * dt, r.states[:, :, 0], r.out[:, :, 0])
    t, states, out = runs[0.01]
    _, states_half, out_half = runs[0.005]
    z = sol.sol(t).T
    scale = np.max(np.abs(z), axis=0)
    scale[scale == 0.0] = 1.0
    err = np.max(np.abs(states - z), axis=0) / scale
    halving = np.max(np.abs(states - states_half[::2]), axis=0) / scale
    assert np.all(err <= 2.0 * halving + 1e-7), (err.max(), halving.max())
    assert err.max() < 1e-4                    # and the error itself small (observed 1e-5 for VJ)
    # every wheelset in flange contact during the record
    for iy, _, x in ws:
        assert np.max(np.abs(z[:, iy] - _alignment(V * t + x - x_min))) > DELTA + 1e-3
    # the outputs: the carbody's lateral acceleration at its front floor point, two guiding forces
    # (creep and flange), a track displacement, a primary lateral force, against the reference
    n = ref.n
    idx = ref.veh.index
    expected = np.zeros_like(out)
    P = np.zeros(n)        # dy of the floor point (L, 0, z_floor): Y + L psi - z_floor phi
    P[idx[("carbody", "y")]] = 1.0
    P[idx[("carbody", "psi")]] = p["L"]
    P[idx[("carbody", "phi")]] = -p["z_floor"]
    for k, (tk, zk) in enumerate(zip(t, z)):
        zd = rhs(tk, zk)
        expected[k, 0] = P @ zd[n:2 * n]
        f = {iy: (fy, d) for iy, _, fy, _, d in forces(tk, zk[:n], zk[n:2 * n])}
        expected[k, 1] = f[ws[2][0]][1]
        expected[k, 2] = f[ws[0][0]][0]
        expected[k, 3] = f[ws[3][0]][0]
        # wheelset 2's primary lateral springs and dampers (two per wheelset: 2 k_y, 2 c_y) on its
        # frame at x = -a: the force on the wheelset is 2 k_y (y_f - a psi_f - y_w) + 2 c_y (...)'
        iw, jf, jp = idx[("wheelset_2", "y")], idx[("frame_1", "y")], idx[("frame_1", "psi")]
        rel = zk[jf] - p["a"] * zk[jp] - zk[iw]
        rel_d = zk[n + jf] - p["a"] * zk[n + jp] - zk[n + iw]
        expected[k, 4] = 2 * p["k_y"] * rel + 2 * p["c_y"] * rel_d
    o_scale = np.max(np.abs(expected), axis=0)
    o_err = np.max(np.abs(out - expected), axis=0) / o_scale
    o_halving = np.max(np.abs(out - out_half[::2]), axis=0) / o_scale
    assert np.all(o_err <= 2.0 * o_halving + 1e-7), dict(zip(names, o_err))


def test_a_wrong_contact_force_is_seen(coach):
    # The comparison above must fail on wrong physics: the kernel's yaw moment from the linear
    # law while the reference saturates (VJ) is outside the bound by orders of magnitude.
    p = dict(coach.parameters)
    ref = Reference(reference_coach(p))
    model = VehicleModel(coach)
    V, T, dx = 450 * KMH, 0.5, 0.01
    rhs, _, ws, x_min = _reference_rhs(ref, V, "vermeulen-johnson", p["Q"])
    z0 = np.zeros(model.n_states)
    for j, (iy, _, _) in enumerate(ws):
        z0[iy] = 0.009 * (-1) ** j
    sol = solve_ivp(rhs, (0.0, T), z0, method="DOP853", rtol=1e-10, atol=1e-13, dense_output=True, max_step=5e-3)
    dt = 2 * dx / V
    n_steps = int(round(T / dt))
    offs = tuple(int(round((x - x_min) / dx)) for _, _, x in ws)
    eta = np.ascontiguousarray(_alignment(np.arange(2 * n_steps + 1 + max(offs)) * dx)[:, None])
    wrong = VehicleNonlinearModel(model, V, _contact("linear"), dt, tuple(model.resolve_outputs(["guiding_force_1"])),
                                  offs)
    x = np.ascontiguousarray(z0[:, None].copy())
    r = wrong.advance(eta, max(offs), x, n_steps, states=True)
    z = sol.sol(np.arange(n_steps) * dt).T
    scale = np.max(np.abs(z), axis=0)
    scale[scale == 0.0] = 1.0
    assert np.max(np.abs(r.states[:, :, 0] - z) / scale) > 1e-2


# =============================================================================== 3. hunting on a vehicle

def test_the_hunting_frequency_of_a_vehicle_is_its_hunting_mode(coach):
    # At the linear critical speed the hunting mode is the one that crosses the axis: its frequency
    # is critical_speed's (the eigenvalue with zero real part), to the bisection's bracket.
    vc = critical_speed(coach)
    assert vc.found
    assert abs(hunting_frequency(coach, vc.speed) - vc.hunting_frequency_hz) / vc.hunting_frequency_hz < 1e-4
    # At 200 km/h the least damped mode above 0.5 Hz is the carbody's lateral sway (0.567 Hz), which
    # is not hunting: the wheelsets' least damped mode is (the 2.26 Hz of ``bogie modes``).
    m = modes(coach, 200 * KMH)
    sway = float(m.frequency_hz[np.argmax(np.where(m.frequency_hz > 0.5, m.eigenvalues.real, -np.inf))])
    f_h = hunting_frequency(coach, 200 * KMH)
    assert sway < 0.6 and f_h > 2.0
    i = int(np.argmin(np.abs(m.frequency_hz - f_h)))
    wheel = sum(s for c, s in zip(m.coordinates, m.shares[i]) if c.startswith("wheelset"))
    assert wheel > 0.5, wheel


def test_the_hunting_detector_scans_every_wheelset(coach):
    # A record where only the rearmost wheelset (the fourth) oscillates at 2 Hz, 9 mm, beyond the
    # 7.5 mm clearance for 8 cycles: hunting by the rule (5 cycles at f_h/2..2 f_h). A detector that
    # scanned only two wheelsets would not see it.
    model = VehicleModel(coach)
    rows = tuple((iy, name) for (iy, _), name in zip(model.wheelset_coordinates, model.inputs))
    dt, n = 0.002, 2000
    t = dt * np.arange(n)
    states = np.zeros((1, model.n_states, n))
    states[0, rows[3][0]] = 0.009 * np.sin(2 * np.pi * 2.0 * t + 0.3)
    chunk = Chunk(range(1), 0, states=states, inputs={name: np.zeros((1, n)) for _, name in rows})
    det = HuntingDetector(dt, DELTA, 2.0, 5, 1, wheelsets=rows)
    det.accept(chunk)
    det.end_block()
    assert det.hunted.tolist() == [True]
    two = HuntingDetector(dt, DELTA, 2.0, 5, 1, wheelsets=rows[:2])
    two.accept(chunk)
    assert two.hunted.tolist() == [False]


def test_the_two_bogies_alone_have_the_paper_bogie_s_nonlinear_critical_speed(coach):
    # Expected: the paper's bogie's nonlinear critical speed with the same contact and speeds
    # (its bifurcation is checked against solve_ivp in tests/test_nonlinear.py). With the carbody
    # held fixed and no secondary suspension each bogie is the paper's bogie, so the fold is the
    # same; both bisections end in brackets of 1 km/h, so they agree to within 1 km/h.
    c = Contact(creep_law="vermeulen-johnson", flange_contact=True)
    speeds = [v * KMH for v in (150, 200, 250, 300)]
    paper = bifurcation(Y32, c, speeds, resolution_km_h=1.0)
    two = bifurcation(_package_two_bogies(dict(coach.parameters)), c, speeds, resolution_km_h=1.0)
    assert math.isfinite(paper.nonlinear_critical_speed)
    assert abs(two.nonlinear_critical_speed - paper.nonlinear_critical_speed) / KMH <= 1.0, \
        (two.nonlinear_critical_speed / KMH, paper.nonlinear_critical_speed / KMH)
    top = two.branches["down"][0]
    assert top.limit_cycle and abs(top.amplitude_m - paper.branches["down"][0].amplitude_m) < 1e-4


# =============================================================================== 4. the contact table

def _reference_rhs_profiles(ref: Reference, V: float, law: str, Q: float, geometry):
    """x' of the coach with the contact of docs/model.md's profile model, written here: per wheel the
    contact angle delta_i and Delta r / 2 from the geometry's arrays (interpolated linearly, clamped);
    lateral creepage in the contact plane xi_y / cos delta_i, normal load Q / cos delta_i, each wheel
    saturated on its own; lateral force sum_i F_i cos delta_i + Q (tan delta_L - tan delta_R)."""
    n = ref.n
    H, Cs, M, cm = ref.H, ref.C_s, ref.M, ref.c_maxwell
    c = ref.veh.contact
    f, e, r0 = c["f"], c["e"], c["r"]
    idx = ref.veh.index
    ws = [(idx[(b, "y")], idx[(b, "psi")], x) for b, x in ref.veh.wheelsets]
    x_min = min(x for _, _, x in ws)
    d_tab = geometry.lateral_shift
    half_dr = 0.5 * geometry.rolling_radius_difference
    d_l, d_r = geometry.contact_angle["left"], geometry.contact_angle["right"]

    iy_all = np.array([iy for iy, _, _ in ws])
    ip_all = np.array([ip for _, ip, _ in ws])
    x_all = np.array([x for _, _, x in ws])
    cols = {"tan_l": np.tan(d_l), "tan_r": np.tan(d_r), "sec_l": 1 / np.cos(d_l), "sec_r": 1 / np.cos(d_r)}

    def forces(t, q, qd):
        d = q[iy_all] - _alignment(V * t + x_all - x_min)      # every wheelset at once
        hd = np.interp(d, d_tab, half_dr)
        tab = {k: np.interp(d, d_tab, v) for k, v in cols.items()}
        xi_y = qd[iy_all] / V - q[ip_all]
        xi_x = e * qd[ip_all] / V + hd / r0
        fy, mz = Q * (tab["tan_l"] - tab["tan_r"]), np.zeros(d.size)
        for sec, sign in ((tab["sec_l"], 1.0), (tab["sec_r"], -1.0)):
            xs = xi_y * sec                                     # lateral creepage in the contact plane
            normal = Q * sec                                    # normal load
            h = np.array([_saturation_ratio(u, law) for u in f * np.hypot(xi_x, xs) / (MU * normal)])
            fy = fy + (-f * h * xs) / sec                       # the in-plane creep force's lateral component
            mz = mz + sign * e * (-f * h * sign * xi_x)
        return [(iy, ip, fy[k], mz[k], d[k]) for k, (iy, ip) in enumerate(zip(iy_all, ip_all))]

    def rhs(t, z):
        q, qd, s = z[:n], z[n:2 * n], z[2 * n:]
        F = -H[:n, :n] @ q - Cs @ qd - H[:n, n:] @ s
        for iy, ip, fy, mz, _ in forces(t, q, qd):
            F[iy] += fy
            F[ip] += mz
        return np.concatenate([qd, F / M, -(H[n:, :n] @ q + H[n:, n:] @ s) / cm])

    return rhs, forces, ws, x_min


@pytest.mark.parametrize("law", ["linear", "vermeulen-johnson"])
def test_the_coach_on_the_contact_table_with_every_wheelset_on_its_flange(coach, law):
    # Expected: DOP853 (rtol 1e-9) on the right-hand side above (S1002 / UIC60 1:40, the benchmark's
    # set-up), 0.15 s at 300 km/h from every wheelset 9 mm (alternately) from the alignment under it:
    # each starts beyond the 6.2 mm where the flange takes over. As for the cone, within twice the
    # kernel's own step-halving error plus the reference's (1e-7: its tolerance, with the table's kinks
    # every 0.05 mm).
    c = with_profiles(Contact(creep_law=law, profiles=True))
    geometry = c.geometry()
    p = dict(coach.parameters)
    ref = Reference(reference_coach(p))
    model = VehicleModel(coach)
    V, T = 300 * KMH, 0.15
    rhs, forces, ws, x_min = _reference_rhs_profiles(ref, V, law, p["Q"], geometry)
    z0 = np.zeros(model.n_states)
    for j, (iy, _, x) in enumerate(ws):
        z0[iy] = _alignment(x - x_min) + 0.009 * (-1) ** j
    sol = solve_ivp(rhs, (0.0, T), z0, method="DOP853", rtol=1e-9, atol=1e-12, dense_output=True, max_step=1e-3)
    assert sol.success
    outs = tuple(model.resolve_outputs(["guiding_force_1", "guiding_force_4"]))
    runs = {}
    for dx in (0.005, 0.0025):
        dt = 2 * dx / V
        n_steps = int(round(T / dt))
        offs = tuple(int(round((x - x_min) / dx)) for _, _, x in ws)
        eta = np.ascontiguousarray(_alignment(np.arange(2 * n_steps + 1 + max(offs)) * dx)[:, None])
        nl = VehicleNonlinearModel(model, V, c, dt, outs, offs)
        x = np.ascontiguousarray(z0[:, None].copy())
        r = nl.advance(eta, max(offs), x, n_steps, out=True, states=True)
        runs[dx] = (np.arange(n_steps) * dt, r.states[:, :, 0], r.out[:, :, 0])
    t, states, out = runs[0.005]
    _, states_half, out_half = runs[0.0025]
    z = sol.sol(t).T
    scale = np.max(np.abs(z), axis=0)
    scale[scale == 0.0] = 1.0
    err = np.max(np.abs(states - z), axis=0) / scale
    halving = np.max(np.abs(states - states_half[::2]), axis=0) / scale
    assert np.all(err <= 2.0 * halving + 1e-7), (err.max(), halving.max())
    flange = c.clearance_m
    for iy, _, x in ws:
        assert np.max(np.abs(z[:, iy] - _alignment(V * t + x - x_min))) > flange
    expected = np.array([[f[0][2], f[3][2]] for f in (forces(tk, zk[:ref.n], zk[ref.n:2 * ref.n])
                                                       for tk, zk in zip(t, z))])
    o_scale = np.max(np.abs(expected), axis=0)
    assert np.all(np.max(np.abs(out - expected), axis=0) / o_scale
                  <= 2.0 * np.max(np.abs(out - out_half[::2]), axis=0) / o_scale + 1e-7)


@pytest.mark.parametrize("law", LAWS)
def test_the_paper_bogie_s_generated_table_kernel_is_the_dense_one(law):
    # Expected: the dense kernel of any vehicle on the same table (checked against DOP853 on the
    # coach above, every wheelset on its flange), 300 steps at 300 km/h from both wheelsets 9 mm off
    # the track on opposite sides (beyond the 6.2 mm where the flange takes over; the largest
    # displacements reached are asserted). Same equations, sums in another order and the
    # interpolation as v_k + f (v_k+1 - v_k): rounding only, measured 1e-12 relative at most (the
    # guiding forces; 1e-14 for the states); 1e-10 leaves room for another platform's FMA
    # contraction, and a wrong table (the normal forces' sign) moves them by more than 1e-2.
    from simulator.engine._vehicle_kernels import TABLE_STRUCTURES

    c = with_profiles(Contact(creep_law=law, profiles=True))
    model = VehicleModel(y32_vehicle(Y32))
    names = ["frame_acceleration_front", "wheelset_track_displacement_front", "guiding_force_front",
             "guiding_force_rear"]
    outs = tuple(model.resolve_outputs(names))
    V, dt, n_a, n_steps, L = 300 * KMH, 5e-4, 8, 300, 64
    rng = np.random.default_rng(5)
    eta = np.cumsum(rng.normal(0.0, 5e-5, (2 * n_steps + 1 + n_a, L)), axis=0)
    eta = np.ascontiguousarray(eta - eta.mean(axis=0))

    def run(generated, wrong=False):
        nl = VehicleNonlinearModel(model, V, c, dt, outs, (n_a, 0), generated_kernels=generated)
        assert nl.operands()["table_kernel"] == ("y32_bogie" if generated else "")
        if wrong:
            nl._ops["tab"][:, [1, 5]] *= -1.0
        x = np.zeros((12, L))
        x[2], x[4] = 0.009, -0.009
        vm = np.zeros((2, L))
        r = nl.advance(eta, n_a, x, n_steps, out=True, states=True, vmax=vm)
        return r.states, r.out, vm, x

    gen, dense = run(True), run(False)
    assert "y32_bogie" in TABLE_STRUCTURES
    states_scale = np.max(np.abs(dense[0]), axis=(0, 2))
    assert np.all(np.max(np.abs(gen[0] - dense[0]), axis=(0, 2)) <= 1e-10 * states_scale)
    for i in range(len(names)):
        assert np.max(np.abs(gen[1][:, i] - dense[1][:, i])) <= 1e-10 * np.max(np.abs(dense[1][:, i])), names[i]
    assert np.allclose(gen[2], dense[2], rtol=1e-10, atol=0.0) and np.allclose(gen[3], dense[3], rtol=1e-10,
                                                                               atol=1e-16)
    assert np.min(dense[2][0]) > c.clearance_m  # every lane on its flange
    bad = run(True, wrong=True)
    assert np.max(np.abs(bad[1][:, 2] - dense[1][:, 2])) > 1e-2 * np.max(np.abs(dense[1][:, 2]))


def test_a_vehicle_without_a_generated_table_kernel_runs_the_dense_one(coach):
    # the coach has no generated table kernel (TABLE_STRUCTURES), nor has the paper's bogie once its
    # suspension has a non-zero outside the generated pattern (a lateral stiffness on the yaw row)
    c = with_profiles(Contact(profiles=True))
    assert VehicleNonlinearModel(VehicleModel(coach), 300 * KMH, c, 5e-4, (), (0, 0, 0, 0)).operands()[
        "table_kernel"] == ""
    from simulator.engine.nonlinear import _table_kernel

    model = VehicleModel(y32_vehicle(Y32))
    a = model.suspension_first_order().copy()
    assert _table_kernel(model, a) == "y32_bogie"
    a[9, 0] = 1.0
    assert _table_kernel(model, a) == ""


def test_a_conical_pair_on_the_table_is_the_constant_conicity_model(tmp_path):
    # Expected: the paper's bogie with today's contact (linear creep, no flange) at gamma_e = the
    # table's equivalent conicity. A cone on a knife edge has Delta r linear in d (to the roll's second
    # order, 1e-8 m) and equal contact angles on both wheels (no net normal force), so with the linear
    # law the two models are the same equations; 1e-5 relative covers the table's deviation from a line.
    from test_contact_geometry import _cone_on_knife_edge

    from simulator.io.profiles import write_profile_csv
    from simulator.model.vehicles import y32_vehicle

    wheel, rail = _cone_on_knife_edge(0.15)
    write_profile_csv(tmp_path / "cone.csv", wheel)
    write_profile_csv(tmp_path / "knife.csv", rail)
    c = with_profiles(Contact(profiles=True, wheel_profile=str(tmp_path / "cone.csv"), rail_profile=str(tmp_path / "knife.csv")))
    gamma = c.equivalent_conicity(3e-3)
    V, dt, n_a, n_steps, L = 200 * KMH, 5e-4, 8, 4000, 32
    rng = np.random.default_rng(3)
    eta = np.cumsum(rng.normal(0.0, 3e-5, (2 * n_steps + 1 + n_a, L)), axis=0)
    eta = np.ascontiguousarray(eta - eta.mean(axis=0))
    names = ["frame_acceleration_front", "wheelset_track_displacement_front", "guiding_force_front",
             "guiding_force_rear"]
    x_a, x_b = np.zeros((12, L)), np.zeros((12, L))
    x_a[[2, 4]] = x_b[[2, 4]] = 0.004
    today = NonlinearModel(Y32.replace(gamma_e=gamma), V, Contact(), dt, resolve_outputs(names))
    model = VehicleModel(y32_vehicle(Y32))
    table = VehicleNonlinearModel(model, V, c, dt, tuple(model.resolve_outputs(names)), (n_a, 0))
    a = today.advance(eta, n_a, x_a, n_steps, out=True)
    b = table.advance(eta, n_a, x_b, n_steps, out=True)
    for i in range(len(names)):
        scale = np.max(np.abs(a.out[:, i]))
        assert np.max(np.abs(a.out[:, i] - b.out[:, i])) / scale < 1e-5, names[i]
    # and a wrong table (the cone's Delta r doubled) is far from it
    wrong = with_profiles(Contact(profiles=True, wheel_profile=str(tmp_path / "cone.csv"), rail_profile=str(tmp_path / "knife.csv")))
    far = NonlinearModel(Y32.replace(gamma_e=2 * gamma), V, Contact(), dt, resolve_outputs(names))
    x_c = np.zeros((12, L))
    x_c[[2, 4]] = 0.004
    cc = far.advance(eta, n_a, x_c, n_steps, out=True)
    assert np.max(np.abs(cc.out[:, 2] - b.out[:, 2])) / np.max(np.abs(b.out[:, 2])) > 0.1
    assert wrong == c


def test_the_bifurcation_on_the_profiles_gives_the_linear_speeds_at_their_conicity():
    # With profiles the diagram gives, beside the vehicle's own linear critical speed, the linear model's
    # at the profiles' equivalent conicity at 1 and 3 mm: critical_speed of the bogie with that gamma_e,
    # to the bit. At 280 km/h (above the flange-contact cycle's birth, 260 km/h on S1002 / UIC60 1:40)
    # the settled cycle runs on the flange: its amplitude beyond the 6.2 mm where the flange takes over.
    c = with_profiles(Contact(creep_law="vermeulen-johnson", profiles=True))
    b = bifurcation(Y32, c, [200 * KMH, 280 * KMH], resolution_km_h=5.0)
    assert [a for a, _, _ in b.linear_at_conicity] == [1e-3, 3e-3]
    for a, g, v in b.linear_at_conicity:
        assert g == c.equivalent_conicity(a)
        assert v == critical_speed(Y32.replace(gamma_e=g), v_max=900 / 3.6).speed
    assert b.linear_at_conicity[0][2] < b.linear_at_conicity[1][2]   # the larger conicity, the lower speed
    top = b.branches["down"][0]
    assert top.speed == 280 * KMH and top.flange_contact and top.amplitude_m > c.clearance_m
    d = b.as_dict()
    assert d["contact"]["profiles"] is True and len(d["linear_at_conicity"]) == 2


def test_the_linear_model_takes_the_profiles_conicity(capsys):
    # contact.conicity_amplitude_m = 3 mm: every command's linear model has gamma_e = the profiles'
    # equivalent conicity there (0.1851 for S1002 / UIC60 1:40), the critical speed that gamma_e's.
    from simulator.cli import main

    gamma = with_profiles(Contact(profiles=True)).equivalent_conicity(3e-3)
    assert main(["critical-speed", "--set", "contact.conicity_amplitude_m=0.003", "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)
    expected = critical_speed(Y32.replace(gamma_e=gamma), v_max=900 / 3.6).speed   # the command's range
    assert d["critical_speed_km_h"] == pytest.approx(expected / KMH, rel=1e-12)
    assert main(["critical-speed", "--set", "contact.conicity_amplitude_m=0.02"]) == 2
    assert "contact.conicity_amplitude_m = 0.02 is out of range; expected a number in [0, 0.012]" in capsys.readouterr().err
