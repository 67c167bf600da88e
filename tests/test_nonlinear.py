"""The nonlinear wheel-rail contact: kernels, the reference ODE, small-amplitude limits, bifurcation, hunting.

Independent anchors: scipy's implicit Radau solver on equations assembled in
this file from the suspension of ``tests/reference_model.py`` (its axle-box
elements, no contact) and the contact law written out from the issue's
definitions (not from ``simulator.model.contact``); closed-form Wilson
intervals; synthetic signals of known amplitude and frequency for the
hunting detector.
"""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest

import reference_model as ref
from simulator import Y32, InputError
from simulator.engine import integrators as I
from simulator.engine.nonlinear import NonlinearModel
from simulator.model.contact import Contact, flange_force, saturation, saturation_ratio
from simulator.model.outputs import resolve_outputs

V = 200 / 3.6
VJ = Contact("vermeulen-johnson")
ALL = resolve_outputs("all")


# --------------------------------------------------------------------------- the laws


def test_creep_laws_have_the_linear_slope_and_the_adhesion_limit():
    # g(0) = 0, g'(0) = 1, g -> 1 (the definitions in the module docstring); h = g/u is finite at 0.
    u = np.array([0.0, 1e-8, 0.5, 2.999, 3.0, 10.0, 1e4])
    for law in ("vermeulen-johnson", "polach"):
        g = saturation(u, law)
        assert g[0] == 0.0 and g[1] == pytest.approx(1e-8, rel=1e-7)
        assert g[-1] == pytest.approx(1.0, abs=1e-4)  # Polach: (2/pi)(1/eps + pi/2 - 1/eps) -> 1 as 1/u^2
        np.testing.assert_allclose(saturation_ratio(u[1:], law) * u[1:], g[1:], rtol=1e-14)
        assert saturation_ratio(0.0, law) == pytest.approx(1.0)
    # Vermeulen-Johnson: value and slope continuous at u = 3 (1 and 0)
    assert saturation(3.0 - 1e-9, "vermeulen-johnson") == pytest.approx(1.0, abs=1e-12)
    # Polach with reduction factors: initial slope (k_A + k_S)/2
    s = saturation(1e-6, "polach", 0.3, 0.1) / 1e-6
    assert s == pytest.approx(0.2, rel=1e-6)
    # flange dead band
    # (|d| - delta) in floating point: 0.01 - 0.0075 is 0.0025 to 1 ulp
    np.testing.assert_allclose(flange_force([-0.01, -0.0075, 0.0, 0.008], 0.0075, 1e7), [-25000.0, 0.0, 0.0, 5000.0],
                               rtol=1e-14)

def test_the_polach_kernels_arctan_agrees_with_libm():
    # The Polach kernel's arctan(z)/z (its own range reduction and rational fit: the lines
    # _atan_over_z of the generator writes into the kernel, emitted once more as
    # vector_atan_over_z) against math.atan, which shares no code with it, over 0 and 1e-10..1e25
    # (all three reduction ranges and both sides of their edges tan(pi/8), tan(3 pi/8)). Bound:
    # the fit's 5.1e-16 on the reduced range plus the roundings of about 25 operations, which
    # mostly cancel in the ratio: 2e-15; measured 8.9e-16 with FMA contraction, 6.7e-16 without.
    # Any coefficient of P or Q off by 1e-7 relative fails it (by 6.4e-14 for ATAN_P3, the least
    # sensitive; checked).
    from simulator.engine._kernels import TP8, T3P8, vector_atan_over_z

    z = np.r_[np.logspace(-10, 25, 4001), np.linspace(1e-3, 5.0, 4001),
              np.nextafter(TP8, [0, 1]), np.nextafter(T3P8, [0, 10])]
    got = np.array([vector_atan_over_z(v) for v in z]) * z
    want = np.array([math.atan(v) for v in z])
    assert np.max(np.abs(got / want - 1.0)) < 2e-15
    assert vector_atan_over_z(0.0) == 1.0  # the limit, without a branch for it


def test_the_kernels_arctan_coefficients_are_as_good_as_their_fit(monkeypatch):
    # ATAN_P, ATAN_Q come from scripts/fit_atan_rational.py. Its coefficients are not unique (other
    # iteration counts or LAPACK drivers move them by ~1e-6 at the same error), so what is pinned
    # is the quality: the kernels' rational and a fresh fit both within 6e-16 of
    # (arctan x - x)/x^3 on |x| <= tan(pi/8), relative to arctan (the fit's 5.1e-16 plus rounding).
    import pathlib
    import sys

    from simulator.engine import _kernels as K

    monkeypatch.syspath_prepend(str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))
    from fit_atan_rational import cubic_remainder, fit

    x = math.tan(math.pi / 8) * np.sin(np.linspace(1e-6, np.pi / 2, 20001))
    w = x * x
    scale = w / (np.arctan(x) / x)
    f = cubic_remainder(x)
    kernel = (np.polyval([K.ATAN_P3, K.ATAN_P2, K.ATAN_P1, K.ATAN_P0], w)
              / np.polyval([K.ATAN_Q3, K.ATAN_Q2, K.ATAN_Q1, 1.0], w))
    assert np.max(np.abs(scale * (kernel - f))) < 6e-16
    a, b, err = fit(3, 3)
    fresh = np.polyval(a[::-1], w) / np.polyval(np.r_[b[::-1], 1.0], w)
    assert np.max(np.abs(scale * (fresh - f))) < 6e-16 and err < 6e-16
    sys.modules.pop("fit_atan_rational", None)



@pytest.mark.parametrize("kwargs, fragment", [
    ({"friction_coefficient": 0.0}, "friction_coefficient"),
    ({"friction_coefficient": -0.3}, "friction_coefficient"),
    ({"flange_clearance_m": -1e-3}, "flange_clearance_m"),
    ({"flange_stiffness_n_m": -1.0}, "flange_stiffness_n_m"),
    ({"creep_law": "coulomb"}, "creep_law"),
    ({"polach_k_a": 0.0}, "polach_k_a"),
])
def test_bad_contact_values_are_one_line(kwargs, fragment):
    with pytest.raises(InputError, match=fragment) as exc:
        Contact(**kwargs)
    assert "\n" not in str(exc.value)


# --------------------------------------------------------------------------- the kernels


def _track(n_steps, n_a, L, amplitude=2e-5, seed=3):
    rng = np.random.default_rng(seed)
    eta = np.cumsum(rng.standard_normal((2 * n_steps + 1 + n_a, L)), axis=0) * amplitude
    return eta - eta.mean(axis=0)


def test_kernels_skip_only_the_suspensions_structural_zeros():
    """The nonlinear kernels multiply the 18 entries of SUSPENSION_NONZERO; every other entry of
    -M^-1 K_s and -M^-1 C_s must be zero for any parameter set (here random ones), and a matrix
    with an entry outside the pattern is refused rather than silently mis-integrated."""
    import dataclasses

    from simulator.engine._kernels import SUSPENSION_NONZERO
    from simulator.engine.nonlinear import _check_suspension_pattern
    from simulator.model.matrices import mass_matrix, suspension_matrices

    rng = np.random.default_rng(5)
    pattern = np.zeros((6, 6), dtype=bool)
    for _ in range(5):
        p = dataclasses.replace(Y32, **{k: getattr(Y32, k) * rng.uniform(0.5, 2.0)
                                        for k in ("m_b", "I_b", "m_0", "I_0", "k_x", "k_y", "c_x", "c_y", "a", "b")})
        Minv = np.diag(1.0 / np.diag(mass_matrix(p)))
        for m in suspension_matrices(p):
            pattern |= (Minv @ m) != 0.0
    expected = np.zeros((6, 6), dtype=bool)
    expected[tuple(np.array(SUSPENSION_NONZERO).T)] = True
    assert np.array_equal(pattern, expected)
    ka = np.where(expected, 1.0, 0.0)
    _check_suspension_pattern(ka, ka)
    ka[0, 1] = 1e-30
    with pytest.raises(RuntimeError, match="SUSPENSION_NONZERO"):
        _check_suspension_pattern(ka, np.where(expected, 1.0, 0.0))


@pytest.mark.parametrize("outputs", [None, "all"])
def test_linear_law_equals_the_linear_rk4_engine(outputs):
    # The nonlinear kernel with g(u) = u and no flange computes the paper's model through
    # a different arithmetic (suspension matrices + contact forces); to rounding: 1e-12
    # relative over 5000 steps (measured 8e-15).
    from simulator.model.matrices import state_space

    outs = resolve_outputs(outputs)
    dt, n_a = I.exact_grid_dt(1.3e-3, Y32.a, V, "rk4")
    n = 5000
    eta = _track(n, n_a, 64)
    lin = I.advance(I.discretise(state_space(Y32, V, outs), dt, "rk4"), eta, n_a, np.zeros((12, 64)), n, out=True)
    nl = NonlinearModel(Y32, V, Contact("linear"), dt, outs).advance(eta, n_a, np.zeros((12, 64)), n, out=True)
    scale = np.max(np.abs(lin.out), axis=(0, 2))[None, :, None]
    assert np.max(np.abs(lin.out - nl.out) / scale) < 1e-12
    assert np.max(np.abs(lin.x - nl.x)) < 1e-12 * np.max(np.abs(lin.x))


def _reference_rhs(p, contact, V, eta_front, eta_rear):
    """x' of the nonlinear bogie, assembled here (suspension: tests/reference_model; contact: the definitions)."""
    model = ref.bogie(p, modify_contacts=lambda cs: [])  # the axle boxes alone
    M = model.mass_matrix()
    Ks, Cs = model.stiffness_matrix(), model.damping_matrix(V)
    perm = ref.permutation_to_q_qdot(6)
    f = p.kappa * p.Q
    mu_q = contact.friction_coefficient * p.Q

    def g(u):  # the issue's laws, from their definitions (math.atan: not the kernels' arctan)
        if contact.creep_law == "polach":
            eps = math.pi / 4 * u
            ka, ks = contact.polach_k_a * eps, contact.polach_k_s * eps
            return 2 / math.pi * (ka / (1 + ka * ka) + math.atan(ks))
        return u - u * u / 3 + u**3 / 27 if u < 3 else 1.0

    def rhs(t, x):
        q, v = x[:6], x[6:]
        F = -(Ks @ q) - (Cs @ v)
        for (iy, ia), eta in (((2, 3), eta_front(t)), ((4, 5), eta_rear(t))):
            xi_y = v[iy] / V - q[ia]
            d = q[iy] - eta
            xi_x = p.e * v[ia] / V + p.gamma_e * d / p.r
            xi = math.hypot(xi_x, xi_y)
            u = f * xi / mu_q
            scale = mu_q * g(u) / xi if xi > 0 else f
            Fy, Fx = -scale * xi_y, -scale * xi_x
            flange = (contact.flange_stiffness_n_m * (abs(d) - contact.flange_clearance_m) * math.copysign(1, d)
                      if contact.flange_contact and abs(d) > contact.flange_clearance_m else 0.0)
            F[iy] += 2 * Fy - flange
            F[ia] += 2 * p.e * Fx
        return np.concatenate([v, np.linalg.solve(M, F)])

    assert np.array_equal(perm, np.r_[0:12:2, 1:12:2])  # the reference's per-body order is not used here
    return rhs


def _smooth_track(seed=2, amplitude=4e-3):
    """eta(x) = sum of 6 harmonics of wavelengths 4-40 m (analytic, for the ODE solver)."""
    rng = np.random.default_rng(seed)
    lam = rng.uniform(4.0, 40.0, 6)
    ph = rng.uniform(0, 2 * np.pi, 6)
    amp = amplitude * rng.uniform(0.3, 1.0, 6) / 6

    def eta(x):
        return float(np.sum(amp * np.cos(2 * np.pi * np.asarray(x)[..., None] / lam + ph), axis=-1)) \
            if np.ndim(x) == 0 else np.sum(amp * np.cos(2 * np.pi * np.asarray(x)[..., None] / lam + ph), axis=-1)

    return eta


@pytest.mark.parametrize("contact, u_least", [
    # mu low enough that u passes 3 (Vermeulen-Johnson's two branches) and, for Polach, that
    # k_S eps = k_S (pi/4) u passes tan(3 pi/8) = 2.414: all three ranges of the kernels'
    # arctan are used; k_A != k_S so that swapping them is an error
    (Contact("polach", friction_coefficient=0.03, polach_k_a=0.6, polach_k_s=0.4), 2.414 / (0.4 * math.pi / 4)),
    (Contact("vermeulen-johnson", friction_coefficient=0.03), 3.0),
], ids=["polach", "vermeulen-johnson"])
def test_against_an_implicit_ode_solver_and_rk4_order_four(contact, u_least):
    # Radau at rtol 1e-10 on the same equations and input is the exact solution for this
    # purpose. RK4's global error is C dt^4: halving dt divides it by 16 (12-20 accepted:
    # the higher-order terms at these steps move the ratio by a few per cent; a scheme of
    # order 3 would give 8). The flange is off and the saturation active (u up to u_least or
    # beyond, checked on the reference solution).
    from scipy.integrate import solve_ivp

    p = Y32
    eta = _smooth_track()
    T = 1.0
    errors = []
    for dt_max in (4e-3, 2e-3, 1e-3):
        dt, n_a = I.exact_grid_dt(dt_max, p.a, V, "rk4")
        n = int(round(T / dt))
        dx = V * dt / 2
        rows = eta(np.arange(2 * n + 1 + n_a) * dx)  # rear at x = V t, front at V t + 2a = row + n_a
        x = np.zeros((12, 1))
        model = NonlinearModel(p, V, contact, dt, resolve_outputs(None))
        model.advance(np.ascontiguousarray(rows[:, None]), n_a, x, n)
        rhs = _reference_rhs(p, contact, V, lambda t: eta(V * t + 2 * p.a), lambda t: eta(V * t))
        sol = solve_ivp(rhs, (0.0, n * dt), np.zeros(12), method="Radau", rtol=1e-10, atol=1e-15, dense_output=True)
        errors.append(np.max(np.abs(x[:, 0] - sol.y[:, -1]) / np.max(np.abs(sol.y), axis=1).clip(1e-30)))
    # the largest u of the reference motion, front wheelset (q 2, 3; q' 8, 9)
    t = np.linspace(0.0, n * dt, 2001)
    y = sol.sol(t)
    xi = np.hypot(p.e * y[9] / V + p.gamma_e * (y[2] - eta(V * t + 2 * p.a)) / p.r, y[8] / V - y[3])
    assert np.max(p.kappa * xi / contact.friction_coefficient) > u_least
    assert errors[-1] < 1e-6
    r1, r2 = errors[0] / errors[1], errors[1] / errors[2]
    assert 12 < r1 < 20 and 12 < r2 < 20, errors


def test_saturated_laws_tend_to_the_linear_model_at_small_amplitude():
    # Vermeulen-Johnson's g = u - u^2/3 + ...: the relative force deficit is u/3, so the
    # r.m.s. departs from the linear model's in proportion to the track amplitude; Polach's
    # g = u (1 - O(u^2)) departs in proportion to its square. Ratios over a factor 2 of
    # amplitude: 2 and 4 within 10 % (the next terms). The departure itself is bounded by
    # the largest neglected term, u_max/3 with u = f xi / (mu Q) from the linear run's
    # creepages (the response's relative change is that of the forces, amplified by at
    # most the ratio of the forces' to the damping's share near resonance: a factor 3 is
    # allowed).
    from simulator.model.matrices import state_space

    dt, n_a = I.exact_grid_dt(1.3e-3, Y32.a, V, "rk4")
    n = 6000
    base = _track(n, n_a, 32, amplitude=1e-6)
    creep = resolve_outputs(["lateral_creepage", "longitudinal_creepage"])
    lin_c = I.advance(I.discretise(state_space(Y32, V, creep), dt, "rk4"), base, n_a, np.zeros((12, 32)), n, out=True)
    xi = np.hypot(lin_c.out[:, 0:2], lin_c.out[:, 2:4])  # front, rear: |(xi_y, xi_x)|
    u_max = float(np.max(xi)) * Y32.kappa / 0.3
    lin = I.advance(I.discretise(state_space(Y32, V), dt, "rk4"), base, n_a, np.zeros((12, 32)), n)
    for law, power in (("vermeulen-johnson", 1), ("polach", 2)):
        dev = []
        for k in (1.0, 2.0):
            nl = NonlinearModel(Y32, V, Contact(law), dt, resolve_outputs(None))
            r = nl.advance(base * k, n_a, np.zeros((12, 32)), n)
            dev.append(np.max(np.abs(np.sqrt(r.sumsq / (k * k)) / np.sqrt(lin.sumsq) - 1.0)))
        assert dev[0] < 3 * (u_max / 3) ** power, (law, dev, u_max)
        assert dev[1] / dev[0] == pytest.approx(2.0**power, rel=0.1), (law, dev)


# --------------------------------------------------------------------------- bifurcation


def test_bifurcation_fold_below_the_linear_critical_speed_and_none_for_linear_creep():
    from simulator.analysis.bifurcation import bifurcation

    speeds = np.arange(170.0, 281.0, 20.0) / 3.6
    b = bifurcation(Y32, Contact("vermeulen-johnson", flange_contact=True), speeds, resolution_km_h=2.0)
    d = b.as_dict()
    vc, vnl = d["linear_critical_speed_km_h"], d["nonlinear_critical_speed_km_h"]
    assert vc == pytest.approx(258.853, rel=1e-5)
    assert vnl is not None and vnl < vc and d["resolution_km_h"] <= 2.0
    up = {round(p["speed_km_h"]): p for p in d["branches"][1]["points"]}
    assert up[250]["amplitude_m"] < 5e-4 and up[270]["amplitude_m"] > 5e-3  # the jump past V_c
    lin = bifurcation(Y32, Contact("linear"), speeds, resolution_km_h=2.0).as_dict()
    assert lin["nonlinear_critical_speed_km_h"] is None
    for br in lin["branches"]:
        for p in br["points"]:
            if p["speed_km_h"] < vc:
                assert p["amplitude_m"] < 5e-4  # no limit cycle below V_c with linear creep
            else:
                assert p["unbounded"] or not p["settled"]  # it grows


def test_limit_cycle_frequency_from_interpolated_zero_crossings():
    """A sine of known frequency over a 5 s window (the follower's): its frequency to 1e-5.

    Linear interpolation of the crossings errs by O((omega dt)^2 / 24) per crossing time, ~1e-6
    relative here; a bare count of crossings over 5 s could only resolve 0.1 Hz (2 % at 4.37 Hz).
    """
    from simulator.analysis.bifurcation import _crossing_frequency

    dt = 1.3e-3
    t = np.arange(int(5.0 / dt)) * dt
    for f in (2.73, 4.37):
        assert _crossing_frequency(0.008 * np.sin(2 * np.pi * f * t + 0.3), dt) == pytest.approx(f, rel=1e-5)
    assert math.isnan(_crossing_frequency(np.full(100, 1e-6), dt))


# --------------------------------------------------------------------------- hunting


class _Chunk:
    def __init__(self, realisations, step0, states, eta_front, eta_rear):
        self.realisations, self.step0, self.states = realisations, step0, states
        self.eta_front, self.eta_rear = eta_front, eta_rear


def _detect(signals, dt=1e-3, f_h=4.0, chunk=700):
    from simulator.analysis.hunting import HuntingDetector

    n_r, n = len(signals), signals[0].size
    st = np.zeros((n_r, 12, n))
    for i, s in enumerate(signals):
        st[i, 2] = s
    zero = np.zeros((n_r, n))
    det = HuntingDetector(dt, 0.0075, f_h, 5, n_r)
    for s0 in range(0, n, chunk):
        det.accept(_Chunk(range(n_r), s0, st[:, :, s0:s0 + chunk], zero[:, s0:s0 + chunk], zero[:, s0:s0 + chunk]))
    det.end_block()
    return det


def test_hunting_detector_on_known_signals():
    t = np.arange(10_000) * 1e-3
    sig = [
        np.where(t >= 4.0, 0.010 * np.sin(2 * np.pi * 4.0 * (t - 4.0)), 0.002 * np.sin(2 * np.pi * 4 * t)),  # hunts at 4 s
        0.006 * np.sin(2 * np.pi * 4.0 * t),  # below the threshold
        0.010 * np.sin(2 * np.pi * 20.0 * t),  # far above the hunting band
        np.where((t > 2.0) & (t < 2.9), 0.010 * np.sin(2 * np.pi * 4.0 * (t - 2.0)), 0.0),  # 3.6 cycles only
    ]
    det = _detect(sig)
    assert det.hunted.tolist() == [True, False, False, False]
    assert det.onset[0] == pytest.approx(4.0, abs=2e-3)  # the first qualifying half-cycle's start
    # the chunk boundaries do not change the result
    again = _detect(sig, chunk=4096)
    assert np.array_equal(again.hunted, det.hunted) and np.array_equal(again.onset, det.onset, equal_nan=True)


def test_wilson_interval_published_values():
    from simulator.analysis.proportions import wilson_interval

    # Newcombe, Statistics in Medicine 17 (1998) 857, table I (95 %): 0/10 -> 0-0.2775, 1/29 -> 0.0061-0.1718,
    # 81/263 -> 0.2553-0.3662.
    for (k, n), (lo, hi) in (((0, 10), (0.0, 0.2775)), ((1, 29), (0.0061, 0.1718)), ((81, 263), (0.2553, 0.3662))):
        a, b = wilson_interval(k, n)
        assert a == pytest.approx(lo, abs=6e-5) and b == pytest.approx(hi, abs=6e-5)
    with pytest.raises(InputError):
        wilson_interval(3, 2)


# --------------------------------------------------------------------------- the command line


def _cli(*argv):
    from simulator.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("argv, fragment", [
    (["simulate", "--set", "contact.friction_coefficient=0", "--nonlinear"], "friction_coefficient"),
    (["simulate", "--set", "contact.flange_clearance_m=-0.001", "--nonlinear"], "flange_clearance_m"),
    (["simulate", "--set", "contact.flange_stiffness_n_m=-5", "--nonlinear"], "flange_stiffness_n_m"),
    (["simulate", "--set", "contact.creep_law=kalker"], "creep_law"),
    (["simulate", "--nonlinear", "--method", "exact"], "defined for the linear model only"),
    (["bifurcation", "--nonlinear", "--speeds", "300:150:10"], "does not lead from"),
    (["validate", "--nonlinear"], "nonlinear"),
])
def test_bad_nonlinear_input_is_one_line(tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    code, _, err = _cli(*argv)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


def test_nonlinear_run_file_resumes_to_the_same_numbers(tmp_path):
    # An interrupted nonlinear run resumed: its mean squares and hunting flags equal an
    # uninterrupted run's bit for bit (the checkpoints of both accumulators restored).
    import h5py

    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario
    from simulator.workflows.runs import RunOutput, run_planned

    s = load_scenario(None).with_overrides({
        "contact.creep_law": "vermeulen-johnson", "contact.flange_contact": True, "speed_km_h": 215.0,
        "simulation.realisations": 96, "simulation.duration_s": 6.0, "simulation.warm_up_s": 2.0})
    plan = plan_from_scenario(s)
    ref_path, path = tmp_path / "ref.h5", tmp_path / "run.h5"
    ref_result, _ = run_planned(plan, RunOutput(str(ref_path), "statistics"))
    from simulator.io.runs import RunWriter

    stored = []
    end_block = RunWriter.end_block

    def count_blocks(self, block):
        end_block(self, block)
        stored.append(block.realisations)

    with pytest.MonkeyPatch.context() as mp:  # the next poll after the first block (64) is stored stops
        mp.setattr(RunWriter, "end_block", count_blocks)
        with pytest.raises(KeyboardInterrupt):
            run_planned(plan, RunOutput(str(path), "statistics"), interrupted=lambda: bool(stored))
    with h5py.File(f"{path}.partial") as f:
        assert f.attrs["completed_realisations"] == 64  # the resume below restores a stored block
    result, _ = run_planned(plan, RunOutput(str(path), "statistics", resume=True))
    with h5py.File(ref_path) as a, h5py.File(path) as b:
        for name in ("statistics/mean_square", "statistics/hunting/hunted", "statistics/hunting/onset_s"):
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
        assert b.attrs["model"] == "nonlinear contact" and b.attrs["contact_creep_law"] == "vermeulen-johnson"
        # No prediction is stored for the nonlinear contact; the linear r.m.s. only as a labelled reference.
        assert np.isnan(b["statistics/predicted"][()]).all() and np.isnan(b["statistics/expected"][()]).all()
        np.testing.assert_array_equal(b["statistics/linear_reference"][()], result.predicted)
    assert result.summaries["hunting"]["hunted"] == ref_result.summaries["hunting"]["hunted"]
    assert 0 < ref_result.summaries["hunting"]["hunted"] < 96  # 215 km/h: some hunt, some do not
