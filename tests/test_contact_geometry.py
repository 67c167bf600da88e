"""Contact geometry from wheel and rail profiles, and the equivalent conicity (issue 25).

Independent references: closed forms (a cone on a knife-edge rail; two circular arcs in internal
contact), exact integrals (the harmonic linearisation of a linear Delta r), and CONTACT's published
reference output for the Manchester Contact Benchmark's case A-2.2 (eve70a/CONTACT,
examples/mbench_a22_left.ref_out and _right.ref_out, Revision 2447 of 2023-11-04, identical in the
contact values to Revision 2707 of 2025-07-23; Apache-2.0), transcribed below.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from simulator.cli import main
from simulator.errors import InputError
from simulator.io.profiles import SHIPPED_RAIL, SHIPPED_WHEEL, Profile, read_profile
from simulator.model.contact_geometry import (ContactTable, WheelRailSetup, contact_geometry, equivalent_conicity,
                                              klingel_conicity, parse_inclination, single_wheel_contact)

GRID = 1e-5   # the wheel's grid [m] (the default)


@pytest.fixture(scope="module")
def shipped():
    return read_profile(SHIPPED_WHEEL), read_profile(SHIPPED_RAIL)


# =============================================================================== reading

def test_the_shipped_profiles_read_in_the_benchmark_frame(shipped):
    wheel, rail = shipped
    assert wheel.kind == "wheel" and rail.kind == "rail"
    # S1002 (mirrored by its header, mirror.y = 1): flange on the negative side, its tip 28.0 mm below
    # the nominal rolling circle at y = 0, the flange back's first listed point at -69.6 mm
    assert wheel.y[0] == pytest.approx(-0.069612628, abs=1e-12) and wheel.y[-1] == pytest.approx(0.060, abs=1e-12)
    assert np.max(wheel.z) == pytest.approx(0.027999518, abs=1e-12)
    assert -0.056 < wheel.y[np.argmax(wheel.z)] < -0.054
    # UIC60 (canted 1:40 in the file): its top at z = 0 near y = 0, the gauge face on the negative side
    assert np.min(rail.z) == pytest.approx(0.0, abs=1e-7) and abs(rail.y[np.argmin(rail.z)]) < 1e-3
    assert rail.y[0] < -0.043


def test_a_csv_profile_reads_in_mm_or_m(tmp_path, shipped):
    wheel, _ = shipped
    p = tmp_path / "w.csv"
    p.write_text("# a wheel\ny_mm,z_mm\n" + "\n".join(f"{y * 1e3},{z * 1e3}" for y, z in zip(wheel.y, wheel.z)))
    w = read_profile(p, "wheel")
    assert np.allclose(w.y, wheel.y, rtol=0, atol=1e-15) and np.allclose(w.z, wheel.z, rtol=0, atol=1e-15)


@pytest.mark.parametrize("text, words", [
    ("y_mm,z_mm\n0,0\n1,1\n1,2\n3,3\n", "is not a function of y"),
    ("x,z\n0,0\n1,1\n2,2\n3,3\n", "must be one of y_mm,z_mm or y_m,z_m"),
    ("y_mm,z_mm\n0,0\n1,one\n", "is not two numbers"),
    ("y_mm,z_mm\n0,0\n1,1\n", "a profile needs at least 4"),
])
def test_bad_profiles_are_refused_in_one_line(tmp_path, text, words):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(InputError, match=words) as e:
        read_profile(p, "rail")
    assert "\n" not in str(e.value)


def test_a_file_that_is_not_a_profile_or_the_wrong_kind_is_refused(tmp_path):
    p = tmp_path / "x.prw"
    p.write_text("header.begin\n type = 1\nheader.end\nnothing here\n")
    with pytest.raises(InputError, match="no point.begin"):
        read_profile(p)
    with pytest.raises(InputError, match="is a wheel profile .* not a rail profile"):
        read_profile(SHIPPED_WHEEL, "rail")


def test_inclinations_parse():
    assert parse_inclination("1:40") == pytest.approx(math.atan(1 / 40), rel=1e-15)
    assert parse_inclination(0) == 0.0
    with pytest.raises(InputError, match="must be a ratio 1:N"):
        parse_inclination("steep")


# =============================================================================== closed forms

def _cone_on_knife_edge(gamma):
    """A cone of conicity gamma (the radius falls to the field side: z_w = -gamma y) and a rail whose
    head is a knife edge (slope 100, its apex at y = 0)."""
    y = np.linspace(-0.06, 0.06, 241)
    wheel = Profile(y, -gamma * y, "wheel", "cone")
    yr = np.linspace(-0.0005, 0.0005, 201)
    rail = Profile(yr, 100.0 * np.abs(yr), "rail", "knife edge")
    return wheel, rail


def test_a_cone_on_a_knife_edge_has_delta_r_2_gamma_y_and_the_cone_s_roll():
    # Expected (derived here): the contact stays on the apex (a vertex of the rail). The wheelset
    # shifted by y rolls by phi = -Delta r / (2 b0) (the cone's roll: the radius difference over the
    # apexes' distance 2 b0 = gauge + 2 x 0.14 mm, the gauge point 14 mm below the apex), and the
    # roll moves the apex's point on each wheel by a further r_a |phi| (r_a the wheels' radius at the
    # apex), so Delta r = 2 gamma (y + r_a |phi|) = 2 gamma y / (1 - gamma r_a / b0): 2 gamma y with
    # the roll's factor 1.108 here, and a constant equivalent conicity gamma / (1 - gamma r_a / b0).
    # Tolerances: terms of second order in phi (< 0.5 mrad): r_a phi^2 ~ 1e-7 m, 1e-5 relative on the
    # conicity; phi against -Delta r / (2 b0) to 1e-8 rad.
    gamma = 0.15
    wheel, rail = _cone_on_knife_edge(gamma)
    setup = WheelRailSetup(gauge_m=1.435, flange_back_m=1.360)
    shifts = np.arange(-20, 21) * 5e-4
    g = contact_geometry(wheel, rail, setup, shifts)
    dr = g.rolling_radius_difference
    b0 = 0.5 * setup.gauge_m + 0.14e-3
    r_a = setup.rolling_radius_m + gamma * (0.5 * setup.flange_back_m - setup.flange_back_y_m - b0)
    factor = 1.0 / (1.0 - gamma * r_a / b0)
    assert np.max(np.abs(dr - 2 * gamma * shifts * factor)) < 1e-7
    assert np.max(np.abs(g.roll + dr / (2 * b0))) < 1e-8
    assert np.all(np.abs(np.array(g.rail_y["right"]) - b0) < 1e-8)   # on the apex (to the parabola on a V)
    A = np.array([1e-3, 3e-3, 6e-3, 9e-3])
    assert np.all(np.abs(equivalent_conicity(shifts, dr, A) / (gamma * factor) - 1.0) < 1e-5)


def test_two_circular_arcs_touch_as_two_circles():
    # A hollow wheel (profile circle of radius R_w, centre below its surface) on a rail head of radius
    # R_r < R_w, the wheel moved by s towards the field side, no roll. Two circles in internal contact:
    # the normal passes through both centres, so sin(delta) = s / (R_w - R_r), the wheel rises by
    # (R_w - R_r)(1 - cos delta), the contact lies at -R_r sin(delta) on the rail (from its top) and at
    # -R_w sin(delta) on the wheel, whose radius there is r0 + R_w (1 - cos delta). Tolerances: the
    # positions within the wheel grid (0.01 mm), the angle within its arc (grid / R_r), the rise and
    # the radius within the parabola's refinement of a smooth minimum (1e-9 m).
    R_w, R_r = 0.5, 0.3
    yw = np.linspace(-0.12, 0.12, 4801)
    wheel = Profile(yw, R_w - np.sqrt(R_w**2 - yw**2), "wheel", "arc R_w")
    yr = np.linspace(-0.1, 0.1, 4001)
    rail = Profile(yr, R_r - np.sqrt(R_r**2 - yr**2), "rail", "arc R_r")
    setup = WheelRailSetup()
    # the arcs' apexes face each other at the shift -offset: the wheel's y = 0 sits at 750 mm, the
    # rail's top at gauge/2 + (the gauge point's depth 14 mm on the arc: sqrt(R_r^2 - (R_r - 14 mm)^2))
    offset = 0.75 - (0.7175 + math.sqrt(R_r**2 - (R_r - 0.014) ** 2))
    base = single_wheel_contact(wheel, rail, setup, -offset)
    top = base["points"][0]["y_track_m"]
    assert abs(base["points"][0]["contact_angle_rad"]) < GRID / R_r
    for s in (0.5e-3, 2e-3, 5e-3, 10e-3):
        c = single_wheel_contact(wheel, rail, setup, s - offset)
        p = c["points"][0]
        delta = math.asin(s / (R_w - R_r))
        assert abs(p["contact_angle_rad"] - delta) <= GRID / R_r + 1e-9, (s, p["contact_angle_rad"], delta)
        assert abs((c["axle_z_m"] - base["axle_z_m"]) + (R_w - R_r) * (1 - math.cos(delta))) < 1e-9
        assert abs((p["y_track_m"] - top) - (-R_r * math.sin(delta))) <= GRID
        assert abs(p["wheel_y_m"] - (-R_w * math.sin(delta))) <= GRID
        assert abs(p["rolling_radius_m"] - (setup.rolling_radius_m + R_w * (1 - math.cos(delta)))) < 1e-9 + \
            R_w * math.sin(delta) * GRID


def test_the_harmonic_linearisation_of_a_linear_delta_r_is_its_slope():
    # (1/(pi A)) int (gamma A sin)(sin) = gamma exactly; Gauss-Legendre integrates it to rounding
    y = np.linspace(-0.012, 0.012, 481)
    for gamma in (0.05, 0.15, 0.4):
        got = equivalent_conicity(y, 2 * gamma * y, [1e-3, 5e-3, 12e-3])
        assert np.all(np.abs(got - gamma) < 1e-13)
        # Klingel's wavelength of the free wheelset y'' = -gamma y / (e r0): gamma to the ODE's 1e-10
        k = klingel_conicity(y, 2 * gamma * y, [1e-3, 5e-3], 0.75, 0.46)
        assert np.all(np.abs(k - gamma) < 1e-7 * gamma)


def test_a_wrong_delta_r_gives_another_conicity():
    # the check above must fail on wrong data: half the Delta r gives half the conicity
    y = np.linspace(-0.012, 0.012, 481)
    assert abs(equivalent_conicity(y, 0.15 * y, [3e-3])[0] - 0.15) > 0.07


# =============================================================================== the benchmark

#: CONTACT's A-2.2 reference (see the module docstring): lateral shift y [mm], the wheelset's roll
#: [mrad] (solved there so that both wheels carry 10 kN at the same height), the right and left
#: contact reference points y_tr [mm] (track frame) and the magnitudes of their contact angles
#: DELTCP [rad]; yaw 2.4 mrad per mm of shift.
A22 = [
    # y,  roll,    y_R,      delta_R, y_L,       delta_L
    (1.5, -0.0810, 741.3771, 0.0753, -755.9669, 0.0152),
    (2.0, -0.1128, 740.9147, 0.0806, -756.5056, 0.0134),
    (2.5, -0.1457, 740.4620, 0.0862, -756.9177, 0.0121),
    (3.0, -0.1803, 739.9698, 0.0923, -757.2358, 0.0110),
    (3.5, -0.2168, 739.4071, 0.0994, -757.4801, 0.0102),
    (4.0, -0.2557, 738.7381, 0.1078, -757.6645, 0.0096),
    (4.5, -0.2977, 737.8905, 0.1185, -757.7990, 0.0091),
    (5.5, -0.4777, 726.1169, 0.3363, -757.9746, 0.0085),
    (6.0, -0.6272, 725.1371, 0.4176, -758.0210, 0.0084),
    (7.0, -6.3930, 719.0445, 1.0634, -758.6092, 0.0064),
    (7.5, -7.6420, 719.4632, 1.0006, -758.4440, 0.0070),
    (8.0, -8.6060, 719.8316, 0.9501, -758.2223, 0.0077),
    (8.5, -9.4080, 720.1709, 0.9065, -757.9681, 0.0086),
    (9.0, -10.1000, 720.4903, 0.8676, -757.6922, 0.0095),
    (9.5, -10.7100, 720.7950, 0.8321, -757.4008, 0.0105),
    (10.0, -11.2600, 721.0880, 0.7992, -757.0975, 0.0115),
]


@pytest.fixture(scope="module")
def a22(shipped):
    return contact_geometry(*shipped, shifts=np.array([r[0] for r in A22]) * 1e-3)


def test_the_benchmark_s_contact_points_angles_and_roll(a22):
    # CONTACT solves an elastic contact under 10 kN per wheel with the wheelset yawed (up to 24 mrad)
    # and reports the centre of each contact patch; the package's contact is rigid, unyawed, a point.
    # Where a single smooth contact exists (the shifts above: the contact jumps at 0-0.5, 4.5-5 and
    # 6-6.5 mm are left out, where the patch spans two rigid points, and so is 1 mm, where the right
    # wheel's gap is within 0.01 mm over 3 mm of the rail: 0.33 mm apart), the patch's centre lies within
    # its half-width of the rigid point: the right wheel's contact points agree within 0.15 mm on the
    # rail (observed 0.08), the left's within 0.3 mm (observed 0.22: the wheelset yawed by up to 24 mrad
    # touches the left rail up to 18 mm ahead of the axle, where the wheel is x^2 / 2r = 0.35 mm higher,
    # and its tread contact, at 0.01 rad, moves far for a small lift). A point 0.15 mm away on a rail
    # of radius R has an angle 0.15 mm / R away: the angles agree within that, with the UIC60 head's
    # radii R = 300 mm on the crown (angles below 0.2 rad) and 13 mm on the gauge corner (observed
    # 3.2e-4 and 0.0079 rad). The roll is the difference of the two wheels' heights over 1.5 m, which
    # the two wheels' elastic approaches (absent from a rigid contact) shift: with both on the tread
    # within 5 urad (7.5 um between the approaches; observed 4.3 urad), with the right wheel on its gauge
    # corner or flange, whose approach differs most from the tread's, within 5 % (observed 3.9 %).
    ref = np.array(A22)
    y_R, y_L = a22.rail_y["right"] * 1e3, a22.rail_y["left"] * 1e3
    assert np.max(np.abs(y_R - ref[:, 2])) < 0.15 and np.max(np.abs(y_L - ref[:, 4])) < 0.3
    d_R, d_L = a22.contact_angle["right"], a22.contact_angle["left"]
    tol_R = np.where(ref[:, 3] < 0.2, 0.15 / 300, 0.15 / 13)
    assert np.all(np.abs(d_R - ref[:, 3]) < tol_R), np.abs(d_R - ref[:, 3])
    assert np.all(np.abs(d_L - ref[:, 5]) < 0.3 / 300), np.abs(d_L - ref[:, 5])   # the left's 0.3 mm
    tol_roll = np.where(ref[:, 3] < 0.2, 0.005, 0.05 * np.abs(ref[:, 1]))
    assert np.all(np.abs(a22.roll * 1e3 - ref[:, 1]) < tol_roll), np.abs(a22.roll * 1e3 - ref[:, 1])


def test_the_benchmark_s_jumps_and_flange_contact_are_where_contact_puts_them(shipped):
    # CONTACT: the right wheel's contact jumps from 737.9 mm (y = 4.5 mm) to 727.1 mm (5.0 mm) on the
    # rail and reaches the flange (1.159 rad) between 6.0 and 6.5 mm; the package's table on a 0.05 mm
    # grid must put both in the same intervals.
    g = contact_geometry(*shipped, shifts=np.arange(0, 201) * 5e-5)
    jumps = [j for j in g.jumps() if j["side"] == "right"]
    at = [j["between_shifts_m"][1] for j in jumps]
    assert any(4.5e-3 < a <= 5.0e-3 for a in at) and any(6.0e-3 < a <= 6.5e-3 for a in at)
    fl = g.flange_contact_shift()["right"]
    assert 6.0e-3 < fl <= 6.5e-3
    assert not any(1e-3 < a <= 4.5e-3 or 5.0e-3 < a <= 6.0e-3 for a in at)


def test_a_wrong_set_up_misses_the_benchmark(shipped):
    # the comparison above must fail on a wrong set-up: a gauge 3 mm wider moves the tread contacts by
    # about 1.5 mm on the rail
    g = contact_geometry(*shipped, WheelRailSetup(gauge_m=1.438), shifts=np.array([r[0] for r in A22]) * 1e-3)
    assert np.max(np.abs(g.rail_y["left"] * 1e3 - np.array(A22)[:, 4])) > 1.0


def test_the_symmetric_pair_is_odd(shipped):
    g = contact_geometry(*shipped, shifts=np.arange(-40, 41) * 1e-4)
    dr = g.rolling_radius_difference
    assert np.max(np.abs(dr + dr[::-1])) < 1e-9 and np.max(np.abs(g.roll + g.roll[::-1])) < 1e-9
    assert np.allclose(g.contact_angle["left"], g.contact_angle["right"][::-1], rtol=0, atol=1e-9)


def test_the_table_interpolates_its_rows_exactly(shipped):
    g = contact_geometry(*shipped, shifts=np.arange(-40, 41) * 1e-4)
    t = ContactTable.from_geometry(g)
    assert np.allclose(t.at(g.lateral_shift), t.values, rtol=1e-9, atol=1e-15)   # to the node index's rounding
    assert np.allclose(t.at([-1.0, 1.0]), t.values[[0, -1]])   # clamped beyond the table


def test_a_gauge_the_wheelset_does_not_fit_is_refused(shipped):
    with pytest.raises(InputError, match="must be smaller than the gauge"):
        WheelRailSetup(gauge_m=1.3)
    with pytest.raises(InputError, match="does not fit the gauge|do not touch the rails"):
        contact_geometry(*shipped, WheelRailSetup(gauge_m=1.61))


# =============================================================================== the command line

def test_contact_geometry_on_the_command_line(tmp_path, capsys):
    fig = tmp_path / "cg.png"
    assert main(["contact-geometry", "--json", "--range-mm", "8", "--step-mm", "0.5", "--plot", str(fig)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert fig.stat().st_size > 10_000
    p = d["points"][len(d["points"]) // 2]
    assert p["lateral_shift_m"] == 0.0 and p["rolling_radius_difference_m"] == 0.0
    assert set(p) >= {"lateral_shift_m", "roll_rad", "rolling_radius_difference_m", "contact_angle_left_rad",
                      "contact_angle_right_rad", "rolling_radius_left_m", "rolling_radius_right_m", "contact_points"}
    assert 6.0e-3 < d["flange_contact_shift_m"]["right"] <= 6.5e-3 + 1e-12   # (0.5 mm steps: 13 x 0.5e-3)
    assert [c["amplitude_m"] for c in d["equivalent_conicity"]][:3] == [0.5e-3, 1e-3, 1.5e-3]


@pytest.mark.parametrize("argv, words", [
    (["contact-geometry", "--gauge-mm", "1300"], "must be smaller than the gauge"),
    (["contact-geometry", "--rail-inclination", "steep"], "must be a ratio 1:N"),
    (["contact-geometry", "--wheel", "/nonexistent.prw"], "does not exist"),
    (["contact-geometry", "--step-mm", "0"], "must be a number > 0"),
])
def test_bad_contact_geometry_input_is_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1
