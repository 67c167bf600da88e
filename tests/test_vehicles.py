"""Vehicles as data (issue 24): the description, its assembly, the built-in vehicles, bad input.

The coach against an assembly written independently from the element list is in
``tests/test_vehicle_reference.py``; here: the paper's bogie described element by element
against eqs. (3)-(8) as written out in :mod:`simulator.model.matrices`, closed forms for the
element kinds the paper has not (Maxwell, gravity on roll, points off the centre plane), the
scenario and command-line seam, and every refusal.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from simulator.cli import main
from simulator.errors import InputError
from simulator.model import matrices
from simulator.model.frequency_response import output_response, output_rms, peak_frequency
from simulator.model.parameters import Y32
from simulator.model.stability import critical_speed, eigenvalues, modes
from simulator.model.vehicle import GRAVITY, Body, Element, Vehicle, VehicleModel, Wheelset
from simulator.model.vehicles import VEHICLES, get_vehicle, y32_vehicle
from simulator.track.psd import get_psd

V200 = 200 / 3.6


def _rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


# ------------------------------------------------------------------ the paper's bogie, described


@pytest.mark.parametrize("V", [1.0, 30.0, V200, 71.9])
def test_y32_description_assembles_to_the_papers_matrices(V):
    # Issue 24: "its description built from elements equals today's matrices to 1e-13". The entries are
    # correctly rounded sums of the elements' terms (math.fsum), and eqs. (3)-(8) written out sum
    # the same terms exactly (doublings are exact), so on this platform they are the same bits
    # (measured: 0); 1e-13 is the bound, kept for a platform whose libm rounds a**2 differently.
    a = y32_vehicle(Y32).assembly
    for mine, paper in ((a.M, matrices.mass_matrix(Y32)), (a.stiffness(), matrices.stiffness_matrix(Y32)),
                        (a.damping(V), matrices.damping_matrix(Y32, V)), (a.E, matrices.input_matrix(Y32))):
        assert mine.shape == paper.shape and _rel(mine, paper) <= 1e-13
    ss0 = matrices.state_space(Y32, V, "all")
    ss1 = VehicleModel(y32_vehicle(Y32)).state_space(V, "all")
    assert [o.name for o in ss1.outputs] == [o.name for o in ss0.outputs]
    for k in "ABCD":
        assert _rel(getattr(ss1, k), getattr(ss0, k)) <= 1e-13, k


def test_y32_description_gives_the_papers_numbers():
    # The same model through the vehicle path (first-order solve in A's eigenbasis) and the paper's
    # closed form (second-order solve per frequency): rounding only. Measured 6.6e-14 in the r.m.s. and
    # 1e-13 in the responses (eigenvector condition number ~1e3 times eps); 1e-11 bounds it with margin
    # and is 1e8 below a 0.1 % parameter change.
    v = y32_vehicle(Y32)
    psd = get_psd("ore-alignment", "low", "paper")
    np.testing.assert_allclose(output_rms(v, V200, psd, outputs="all").rms,
                               output_rms(Y32, V200, psd, outputs="all").rms, rtol=1e-11)
    f = np.linspace(0.1, 20.0, 60)
    h0, h1 = output_response(Y32, V200, f, "all").values, output_response(v, V200, f, "all").values
    assert np.max(np.abs(h1 - h0) / np.abs(h0).max(axis=0)) < 1e-11
    # eigenvalues: the same A bit for bit, so the same eigenvalues, names and V_c
    np.testing.assert_array_equal(np.sort_complex(eigenvalues(v, V200)), np.sort_complex(eigenvalues(Y32, V200)))
    assert critical_speed(v).speed == critical_speed(Y32).speed  # 258.8531 km/h (docs/model.md)
    assert modes(v, V200).names == modes(Y32, V200).names
    assert peak_frequency(v, V200) == pytest.approx(peak_frequency(Y32, V200), rel=1e-7)  # bounded search


def test_parameters_change_the_description_as_the_paper():
    v = y32_vehicle(Y32).replace(k_x=20e6, c_y=0.0)
    p = Y32.replace(k_x=20e6, c_y=0.0)
    assert _rel(v.assembly.stiffness(), matrices.stiffness_matrix(p)) <= 1e-13
    assert _rel(v.assembly.damping(V200), matrices.damping_matrix(p, V200)) <= 1e-13


# ------------------------------------------------------------------ closed forms of new physics


def _one_body(elements, coords=("y",), **body):
    b = Body("b", body.pop("mass", 100.0), coordinates=coords, **body)
    w = Body("w", 1.0, 1.0, coordinates=("y", "psi"), kind="wheelset")
    # a wheelset is required: a free, weightless one far from the body (its own modes do not couple)
    return Vehicle("t", (b, w), tuple(elements) + (Element("w", "spring", "ground", (0, 0, 0), "w", (0, 0, 0), "y", 1.0),),
                   (Wheelset("w", "w", 0.0, 0.75, 0.445, 0.124, 1e-9, 1.0),))


def test_maxwell_element_against_its_characteristic_polynomial():
    # A mass m on a spring k and a Maxwell element (c in series with k_s) to ground: with
    # m y'' + k y + k_s (y - s) = 0 and c s' = k_s (y - s), the eigenvalues are the roots of
    # (m l^2 + k)(c l + k_s) + k_s c l = 0 (closed form). Cubic roots to 1e-9 (conditioning ~1e4 eps).
    m, k, c, ks = 100.0, 4e4, 800.0, 2e4
    v = _one_body([Element("k", "spring", "ground", (0, 0, 0), "b", (0, 0, 0), "y", k),
                   Element("mx", "maxwell", "ground", (0, 0, 0), "b", (0, 0, 0), "y", ks, c)], mass=m)
    model = VehicleModel(v)
    assert model.internal_states == ("mx.stroke",)
    lam = np.linalg.eigvals(model.first_order(10.0)[0])
    want = np.roots([m * c, m * ks, k * c + ks * c, k * ks])
    got = [min(lam, key=lambda x: abs(x - r)) for r in want]
    np.testing.assert_allclose(got, want, rtol=1e-9)
    # the limits: k_s -> infinity is a plain damper c (roots of m l^2 + c l + k), k_s -> 0 no damper
    stiff = _one_body([Element("k", "spring", "ground", (0, 0, 0), "b", (0, 0, 0), "y", k),
                       Element("mx", "maxwell", "ground", (0, 0, 0), "b", (0, 0, 0), "y", 1e12, c)], mass=m)
    lam = np.linalg.eigvals(VehicleModel(stiff).first_order(10.0)[0])
    for r in np.roots([m, c, k]):
        assert min(abs(lam - r)) < 1e-6 * abs(r)  # O(c / k_s) = 1e-9 relative


def test_gravity_and_points_off_the_roll_axis():
    # Roll only: vertical springs k at y = +-b (dz = y phi) and gravity -m g h: I phi'' + (2 k b^2 - m g h) phi = 0.
    m, I, k, b, h = 2000.0, 500.0, 1e5, 0.9, 0.6
    els = [Element(f"v{s}", "spring", "ground", (0, s * b, 0), "b", (0, s * b, 0), "z", k) for s in (-1, 1)]
    v = _one_body(els, coords=("phi",), mass=m, roll_inertia=I, gravity_height_m=h)
    K = v.assembly.stiffness()
    assert K[0, 0] == pytest.approx(2 * k * b * b - m * GRAVITY * h, rel=1e-15)
    # A lateral spring at a point z below the centre (dy = Y - z phi): K = k [[1, -z], [-z, z^2]].
    z = 0.7
    v = _one_body([Element("l", "spring", "ground", (0, 0, z), "b", (0, 0, z), "y", k)], coords=("y", "phi"),
                  mass=m, roll_inertia=I)
    np.testing.assert_allclose(v.assembly.stiffness()[:2, :2], k * np.array([[1, -z], [-z, z * z]]), rtol=1e-15)
    # and a longitudinal one at y = b on a yawing body (dx = -y psi): k b^2 on psi
    v = _one_body([Element("x", "spring", "ground", (0, b, 0), "b", (0, b, 0), "x", k)], coords=("y", "psi"),
                  mass=m, yaw_inertia=I)
    np.testing.assert_allclose(v.assembly.stiffness()[:2, :2], [[0, 0], [0, k * b * b]], rtol=1e-15)


# ------------------------------------------------------------------ the coach


def test_coach_structure_and_yaw_dampers():
    c = VehicleModel(get_vehicle("coach-y32"))
    assert c.n_q == 15 and len(c.internal_states) == 4 and c.n_states == 34
    assert c.inputs == ("eta_1", "eta_2", "eta_3", "eta_4")
    np.testing.assert_allclose(c.input_offsets_m, [9.5 + 1.28, 9.5 - 1.28, -9.5 + 1.28, -9.5 - 1.28])
    assert c.default_outputs == ("carbody_acceleration_front", "carbody_acceleration_centre",
                                 "carbody_acceleration_rear")
    no_yd = VehicleModel(get_vehicle("coach-y32", c_yd=0.0))
    assert no_yd.n_states == 30 and not no_yd.internal_states
    # The yaw dampers are the designer's lever against hunting: they raise V_c (measured 432.4 against
    # 276.8 km/h), and both coaches are stable well above the bogie alone's 258.9 km/h only with them.
    vc, vc0 = (critical_speed(m.vehicle, v_max=900 / 3.6).speed for m in (c, no_yd))
    assert vc > vc0 * 1.2 and vc0 > 0
    m = modes(c.vehicle, V200)
    assert m.coordinates == c.coordinates and m.shapes.shape[1] == 15
    assert sum(n.startswith("hunting: ") for n in m.names) == 1
    assert sum(n.startswith("internal") for n in m.names) == 2  # each bogie's two strokes relaxing together


# ------------------------------------------------------------------ bad input


def _coach_parts():
    v = get_vehicle("coach-y32")
    return v.bodies, v.elements, v.wheelsets


@pytest.mark.parametrize("change, words", [
    (lambda b, e, w: (b, e + (Element("x", "spring", "carbody", (0, 0, 0), "bogus", (0, 0, 0), "y", 1.0),), w),
     "unknown body 'bogus'"),
    (lambda b, e, w: (b + (Body("empty", 1.0, coordinates=()),), e, w), "has no coordinates"),
    (lambda b, e, w: (b + (Body("neg", -1.0),), e, w), "mass [kg] = -1.0 must be > 0"),
    (lambda b, e, w: (b + (Body("noI", 1.0, 0.0, coordinates=("y", "psi")),), e, w), "yaw inertia"),
    (lambda b, e, w: (b, e + (Element("x", "spring", "carbody", (0, 0, 0), "frame_1", (0, 0, 0), "y", -5.0),), w),
     "stiffness [N/m] = -5.0 must be >= 0"),
    (lambda b, e, w: (b, e + (Element("x", "damper", "carbody", (0, 0, 0), "frame_1", (0, 0, 0), "y", 0.0, -1.0),), w),
     "damping [N s/m] = -1.0 must be >= 0"),
    (lambda b, e, w: (b, e + (Element("x", "maxwell", "carbody", (0, 0, 0), "frame_1", (0, 0, 0), "x", 1e7, 0.0),), w),
     "a Maxwell element needs damping > 0"),
    (lambda b, e, w: (b, e, (w[0], Wheelset("dup", w[1].body, w[0].x_m, 0.75, 0.445, 0.124, 188, 55e3)) + w[2:]),
     "at one position"),
    (lambda b, e, w: (b, e + (Element("x", "spring", "carbody", (0, 0, 0), "carbody", (0, 0, 0), "y", 1.0),), w),
     "joins body 'carbody' to itself"),
    (lambda b, e, w: (b, e + (Element("x", "spring", "carbody", (0, 0), "frame_1", (0, 0, 0), "y", 1.0),), w),
     "must be a point [x, y, z]"),
])
def test_bad_descriptions_are_refused_in_one_line(change, words):
    with pytest.raises(InputError) as exc:
        bodies, elements, wheelsets = change(*_coach_parts())
        Vehicle("bad", bodies, elements, wheelsets)
    msg = str(exc.value)
    assert words in msg and "\n" not in msg


@pytest.mark.parametrize("argv, words", [
    (["critical-speed", "--set", "vehicle.model=coach"], "vehicle.model = 'coach' is out of range"),
    (["modes", "--set", "vehicle.model=coach-y32", "--set", "m_c=0"], "vehicle.m_c = 0.0 is out of range"),
    (["predict", "--set", "vehicle.model=coach-y32", "--set", "k_sy=-1"], "vehicle.k_sy = -1.0 is out of range"),
    (["predict", "--set", "c_yd=0"], "is a parameter of coach-y32, not of vehicle.model = 'y32-bogie'"),
    (["predict", "--set", "vehicle.model=coach-y32", "--outputs", "frame_acceleration_centre"],
     "unknown output 'frame_acceleration_centre'"),
    (["figures", "--set", "vehicle.model=coach-y32", "--quiet"],
     "runs the paper's bogie (y32-bogie) only (the paper's figures are of the paper's bogie)"),
    (["vehicles", "tram"], "unknown vehicle 'tram'"),
])
def test_bad_vehicle_input_on_the_command_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1


# ------------------------------------------------------------------ commands


def test_commands_take_the_coach(capsys):
    assert main(["vehicles", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [v["name"] for v in d["vehicles"]] == list(VEHICLES) and d["default"] == "y32-bogie"
    assert {v["name"]: v["states"] for v in d["vehicles"]} == {"y32-bogie": 12, "coach-y32": 34}
    assert main(["vehicles", "coach-y32"]) == 0
    assert "frame_1.yaw_damper_left" in capsys.readouterr().out
    coach = ["--set", "vehicle.model=coach-y32"]
    assert main(["critical-speed", *coach, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["vehicle"] == "coach-y32"
    assert d["critical_speed_m_s"] == pytest.approx(critical_speed(get_vehicle("coach-y32"), v_max=250).speed)
    assert main(["modes", *coach, "--shapes", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["coordinates"]) == 15 and "carbody.phi" in d["modes"][0]["shape"]
    assert main(["predict", *coach, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    want = output_rms(get_vehicle("coach-y32"), V200, get_psd("ore-alignment", "low", "paper")).rms
    assert [d["outputs"][n]["rms"] for n in ("carbody_acceleration_front", "carbody_acceleration_centre",
                                             "carbody_acceleration_rear")] == list(want)
    assert main(["parameters", *coach, "--set", "c_yd=0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["vehicle"] == "coach-y32" and d["parameters"]["c_yd"] == {
        "value": 0.0, "unit": "N s/m", "description": "yaw damper damping per side (0: no yaw dampers)",
        "source": "--set"}
    assert d["parameters"]["k_x"]["source"].startswith("Y32")


def test_scenario_round_trip_of_a_coach():
    from simulator.scenario import apply_overrides, load_scenario, parse_scenario

    s = apply_overrides(load_scenario(), ["vehicle.model=coach-y32", "c_yd=1e5", "L=8"])
    again = parse_scenario(s.to_toml())
    assert again.vehicle_name == "coach-y32" and again.vehicle_parameters == s.vehicle_parameters
    assert again.vehicle_model.parameters["c_yd"] == 1e5
    # a paper's bogie scenario writes no coach keys
    assert "c_yd" not in load_scenario().to_toml() and 'model = "y32-bogie"' in load_scenario().to_toml()
    assert math.isclose(again.vehicle_model.wheelsets[0].x_m, 8 + 1.28)


# ------------------------------------------------------------------ the track grid of many wheelsets


@pytest.mark.parametrize("V, dt_max, method", [(55.5, 1.3e-3, "rk4"), (20.0, 5e-4, "exact"), (71.0, 2e-3, "rk4")])
def test_the_exact_grid_of_many_wheelsets(V, dt_max, method):
    from simulator.engine.integrators import common_grid_unit, exact_grid, exact_grid_dt

    # Two wheelsets at +-a: exactly today's grid (the same dt' and n_a, bit for bit).
    dt, offsets = exact_grid([1.28, -1.28], V, dt_max, method)
    assert (dt, offsets) == (exact_grid_dt(dt_max, 1.28, V, method)[0], (exact_grid_dt(dt_max, 1.28, V, method)[1], 0))
    # The coach: offsets 0, 2a, 2L, 2L + 2a from the rearmost; 2a = 2.56 = 64 x 0.04 m and 2L = 19 = 475 x 0.04 m
    # (gcd 1): the unit is 0.04 m (closed form), and every offset lands on the grid to rounding.
    x = [v.x_m for v in get_vehicle("coach-y32").wheelsets]
    g, mult = common_grid_unit(x)
    assert g == pytest.approx(0.04, rel=1e-12) and mult == (539, 475, 64, 0)
    dt, n = exact_grid(x, V, dt_max, method)
    s = 2 if method == "rk4" else 1
    dx = V * dt / s
    units = n[2] // 64  # samples per 0.04 m
    assert dt <= dt_max and (units == 1 or s * g / ((units - 1) * V) > dt_max)  # the largest such step
    np.testing.assert_allclose(np.array(n) * dx, np.array(x) - min(x), rtol=1e-12, atol=1e-12)


def test_incommensurate_wheelsets_have_no_exact_grid():
    from simulator.engine.integrators import common_grid_unit

    with pytest.raises(InputError, match="no common grid"):
        common_grid_unit([0.0, 1.0, math.pi])


# ------------------------------------------------------------------ a vehicle described in a scenario file


CUSTOM = __import__("pathlib").Path(__file__).parent / "data" / "custom-y32-bogie.toml"


def test_a_scenario_describes_its_own_vehicle(capsys):
    from simulator.scenario import load_scenario, parse_scenario

    # tests/data/custom-y32-bogie.toml writes the paper's bogie out element by element (the Y32 values,
    # section 3): it is the y32-bogie description, so the paper's critical speed to the bit
    s = load_scenario(CUSTOM)
    assert s.vehicle_name == "custom"
    mine, paper = s.vehicle_model.assembly, y32_vehicle(Y32).assembly
    for k in ("M", "K_s", "C_s", "K_c", "C_c", "E"):
        np.testing.assert_array_equal(getattr(mine, k), getattr(paper, k))  # exact sums of the same terms
    assert critical_speed(s.vehicle_model).speed == critical_speed(Y32).speed
    assert parse_scenario(s.to_toml()).vehicle_model == s.vehicle_model  # the run file's provenance round-trips
    assert main(["predict", str(CUSTOM), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["outputs"]["frame_acceleration_centre"]["rms"] == pytest.approx(0.44429, abs=5e-6)  # README, predict
    assert main(["parameters", str(CUSTOM), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["elements"][0] == "1ly"


@pytest.mark.parametrize("table, words", [
    ('bodies = [{name = "a", mass = -1.0}]', "mass [kg] = -1.0 must be > 0"),
    ('bodies = [{name = "a", masss = 1.0}]', "vehicle.bodies[0]: unknown field 'masss'"),
    ('bodies = [{mass = 1.0}]', "vehicle.bodies[0] lacks a field"),
    ('bodies = [{name = "a", mass = 1.0, coordinates = ["y"]}]\nwheelsets = []', "has no wheelsets"),
])
def test_a_bad_description_in_a_scenario_is_refused(table, words, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(f'[vehicle]\nmodel = "custom"\n{table}\n')
    assert main(["critical-speed", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1
