"""Tests written to kill the surviving mutants of ``simulator/model/contact.py`` (issue 28; the run and its
survivors are in docs/testing.md). Every expected value comes from outside the code under test: the
creep laws' definitions (docs/model.md, "Nonlinear wheel-rail contact"), their Taylor series, closed
forms of the linear contact and the documented ranges of ``Contact``'s fields.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulator.errors import InputError
from simulator.model.contact import Contact, flange_force, saturation, saturation_ratio
from simulator.model.parameters import Y32


def test_the_linear_law_is_the_identity():
    # g(u) = u, h(u) = g(u)/u = 1, as float arrays
    g = saturation([0, 1, 2], "linear")
    h = saturation_ratio([0, 1, 2], "linear")
    assert g.dtype == h.dtype == np.float64
    assert g.tolist() == [0.0, 1.0, 2.0] and h.tolist() == [1.0, 1.0, 1.0]


def test_vermeulen_johnson_is_saturated_from_u_3():
    # g = u - u^2/3 + u^3/27 below u = 3 (where it reaches 1 with zero slope), 1 beyond; h = g/u
    assert saturation(3.5, "vermeulen-johnson") == 1.0
    assert saturation_ratio(3.5, "vermeulen-johnson") == pytest.approx(1 / 3.5, rel=1e-15)
    u = 2.0
    assert saturation(u, "vermeulen-johnson") == pytest.approx(u - u * u / 3 + u ** 3 / 27, rel=1e-15)


@pytest.mark.parametrize("fn", [saturation, saturation_ratio])
def test_an_unknown_law_is_named_with_the_known_ones(fn):
    with pytest.raises(InputError, match=r"^unknown creep law 'coulomb'; known: linear, vermeulen-johnson, polach$"):
        fn(1.0, "coulomb")


def test_polach_near_zero_is_its_taylor_series():
    # h = (k_A/(1 + (k_A eps)^2) + k_S arctan(k_S eps)/(k_S eps)) / 2, eps = pi u / 4; with k_A = k_S = 1,
    # h = 1 - (2/3) z^2 + O(z^4), z = eps: at z = 5e-5 the z^4 term is 6e-18 (below an ulp of 1)
    z = 5e-5
    assert saturation_ratio(4 * z / math.pi, "polach") == pytest.approx(1 - 2 * z * z / 3, rel=1e-15)
    # at the series' threshold: k_S = 4/pi makes zs = k_S pi u / 4 = u, so u = 1e-4 gives zs = 1e-4; there
    # arctan(zs)/zs = 1 - zs^2/3 to 2e-17, and za = k_A pi u / 4 with k_A = 1
    k_s = 1.2732395447351628  # 4 / pi
    u = 1e-4
    za = math.pi / 4 * u
    want = 0.5 * (1 / (1 + za * za) + k_s * (1 - 1e-8 / 3))
    assert saturation_ratio(u, "polach", 1.0, k_s) == pytest.approx(want, rel=1e-14)


def test_the_flange_is_a_dead_band_spring():
    # k_f (|d| - delta) sign(d) beyond the clearance, 0 within: 15e6 N/m x 2.5 mm = 37 500 N
    f = flange_force(np.array([-0.010, -0.0075, 0.0, 0.0075, 0.010]), 0.0075, 15e6)
    assert f.tolist() == pytest.approx([-37500.0, 0.0, 0.0, 0.0, 37500.0], abs=1e-9)


def test_the_linear_contact_forces_are_the_paper_s():
    # lateral force -2 f (y'/V - alpha), yaw moment -2 e f (e alpha'/V + gamma_e (y - eta)/r), f = kappa Q;
    # with the flange (10 mm, 7.5 mm clearance, 15e6 N/m) 37 500 N more against the displacement
    V, q, qd, eta = 50.0, (0.010, 0.002), (0.05, 0.01), 0.0
    f = Y32.kappa * Y32.Q
    lat, yaw, fl = Contact().forces(Y32, V, q, qd, eta)
    assert lat == pytest.approx(-2 * f * (qd[0] / V - q[1]), rel=1e-14)
    assert yaw == pytest.approx(-2 * Y32.e * f * (Y32.e * qd[1] / V + Y32.gamma_e * q[0] / Y32.r), rel=1e-14)
    assert fl == 0.0
    c = Contact(flange_contact=True, flange_clearance_m=0.0075, flange_stiffness_n_m=15e6)
    lat_f, _, fl_f = c.forces(Y32, V, q, qd, eta)
    assert fl_f == pytest.approx(37500.0, rel=1e-12) and lat_f == pytest.approx(lat - 37500.0, rel=1e-12)


@pytest.mark.parametrize("changes", [
    {"flange_clearance_m": 0.0}, {"flange_stiffness_n_m": 0.0}, {"conicity_amplitude_m": 0.012},
    {"track_gauge_m": 1.0, "flange_back_m": 0.93},  # metre gauge
])
def test_documented_boundaries_are_accepted(changes):
    # the documented ranges (scenarios/README.md, [contact]): >= 0, >= 0, at most 0.012 m, > 0
    Contact(**changes)


@pytest.mark.parametrize("changes, key", [
    ({"polach_k_s": 0.0}, "polach_k_s"), ({"friction_coefficient": math.inf}, "friction_coefficient"),
    ({"friction_coefficient": "0.3"}, "friction_coefficient"), ({"friction_coefficient": True}, "friction_coefficient"),
    ({"friction_coefficient": 0.0}, "friction_coefficient"),
    ({"track_gauge_m": 0.0}, "track_gauge_m"), ({"track_gauge_m": -1.435}, "track_gauge_m"),
    ({"track_gauge_m": math.inf}, "track_gauge_m"), ({"track_gauge_m": True}, "track_gauge_m"),
    ({"flange_back_m": 0.0}, "flange_back_m"), ({"flange_clearance_m": -1e-3}, "flange_clearance_m"),
    ({"conicity_amplitude_m": -1e-3}, "conicity_amplitude_m"), ({"conicity_amplitude_m": 0.013}, "conicity_amplitude_m"),
    ({"wheel_profile": 1}, "wheel_profile"), ({"flange_contact": "yes"}, "flange_contact"), ({"profiles": 1}, "profiles"),
])
def test_values_outside_the_documented_ranges_are_one_line_naming_the_key(changes, key):
    with pytest.raises(InputError, match=rf"contact\.{key}") as exc:
        Contact(**changes)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("form", ["vehicle", "model", "wheelsets"])
def test_polach_is_linearised_on_any_vehicle(form):
    # g'(0) = (k_A + k_S) / 2 = 0.7: kappa x 0.7 on every wheelset, whatever the vehicle's form; the paper's
    # bogie then loses stability at 190.99 km/h (tests/test_nonlinear_law_kept.py, BogieParameters)
    import dataclasses

    from simulator.model.stability import critical_speed
    from simulator.model.vehicle import VehicleModel
    from simulator.model.vehicles import get_vehicle

    c = Contact("polach", polach_k_a=1.0, polach_k_s=0.4)
    v = get_vehicle("y32-bogie")
    if form == "vehicle":
        lin = c.linearised(v)
        assert lin.parameters["kappa"] == pytest.approx(0.7 * v.parameters["kappa"], rel=1e-15)
    elif form == "model":
        lin = c.linearised(VehicleModel(v))
        assert isinstance(lin, VehicleModel)
        lin = lin.vehicle
    else:
        bare = dataclasses.replace(v, parameters=None)
        lin = c.linearised(bare)
    assert all(w.kappa == pytest.approx(0.7 * Y32.kappa, rel=1e-15) for w in lin.wheelsets)
    assert critical_speed(lin).speed * 3.6 == pytest.approx(190.99, abs=0.01)
    assert Contact("vermeulen-johnson").linearised(v) is v


def test_a_cone_s_equivalent_conicity_is_its_cone(tmp_path):
    # a 1:20 cone on a knife edge: Delta r = 2 gamma y, so the equivalent conicity is 0.05 at any amplitude
    # (the harmonic linearisation of a line is its slope) and with_conicity sets gamma_e to it
    from test_contact_geometry import _cone_on_knife_edge

    from simulator.io.profiles import with_profiles, write_profile_csv

    wheel, rail = _cone_on_knife_edge(0.05)
    write_profile_csv(tmp_path / "cone.csv", wheel)
    write_profile_csv(tmp_path / "knife.csv", rail)
    c = with_profiles(Contact(wheel_profile=str(tmp_path / "cone.csv"), rail_profile=str(tmp_path / "knife.csv"),
                              conicity_amplitude_m=3e-3, rail_inclination="0"))
    # the cone's conicity with the roll's factor (tests/test_contact_geometry.py, derived there):
    # gamma / (1 - gamma r_a / b0), b0 = gauge/2 + 0.14 mm, r_a the radius at the apex; 1e-5 relative
    gamma, b0 = 0.05, 0.5 * 1.435 + 0.14e-3
    r_a = 0.460 + gamma * (0.5 * 1.360 + 0.070 - b0)
    want = gamma / (1 - gamma * r_a / b0)
    for amplitude in (1e-3, 3e-3, 6e-3):
        assert c.equivalent_conicity(amplitude) == pytest.approx(want, rel=1e-5)
    assert c.with_conicity(Y32).gamma_e == pytest.approx(want, rel=1e-5)
    assert c.geometry() is c.geometry()  # computed once per set-up
    with pytest.raises(InputError):
        Contact().geometry()  # no profiles
