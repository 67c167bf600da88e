"""The running-stability assessment of any vehicle: every bogie's frame accelerations, every wheelset's
guiding force, the limits from each bogie's mass and wheel load."""

from __future__ import annotations

import numpy as np
import pytest

from simulator.analysis.assessment import assess, bogie_masses, criterion_outputs, limits
from simulator.cli import main
from simulator.errors import InputError
from simulator.model.parameters import Y32
from simulator.model.vehicle import Body, Vehicle, Wheelset
from simulator.model.vehicles import get_vehicle, y32_vehicle
from simulator.scenario import load_scenario

KMH = 1.0 / 3.6


def test_limits_of_a_vehicle_are_its_bogies():
    # The coach's bogies are the paper's: m+ = m_b + 2 m_0 = 6.5 t and Q0 = 55 kN give the paper
    # bogie's limits (5.35 m/s^2, 23.333 kN: tests/test_assessment.py) to the bit.
    assert limits(y32_vehicle(Y32)) == limits(Y32)
    coach = get_vehicle("coach-y32")
    assert bogie_masses(coach) == {"frame_1": 6500.0, "frame_2": 6500.0}
    assert limits(coach) == limits(Y32)
    # heavier frames (m+ = 7.5 t) set a stricter acceleration limit: 1/2 (12 - 7.5/5) = 5.25 m/s^2
    heavy = coach.replace(m_b=4700.0)
    assert limits(heavy)["frame_acceleration_m_s2"] == pytest.approx(5.25, rel=1e-12)


def test_the_criteria_of_the_coach_are_every_bogie_and_every_wheelset():
    coach = get_vehicle("coach-y32")
    assert criterion_outputs(coach, "simplified") == ("frame_1_acceleration_front", "frame_1_acceleration_rear",
                                                      "frame_2_acceleration_front", "frame_2_acceleration_rear")
    assert criterion_outputs(coach, "normal") == tuple(f"guiding_force_{k}" for k in "1234")
    assert criterion_outputs(Y32, "normal") == ("guiding_force_front", "guiding_force_rear")


def test_a_vehicle_without_a_bogie_frame_is_refused_in_one_line():
    body = Body("wheelset", 1400.0, 700.0, coordinates=("y", "psi"), kind="wheelset")
    lone = Vehicle("lone", (body,), (), (Wheelset("1", "wheelset", 0.0, 0.75, 0.45, 0.15, 1e3, 5.5e4),))
    with pytest.raises(InputError, match="no body of kind 'frame'") as e:
        limits(lone)
    assert "\n" not in str(e.value)


@pytest.fixture(scope="module")
def coach_assessment():
    s = load_scenario(None).with_overrides({"vehicle.model": "coach-y32", "simulation.realisations": 64,
                                            "simulation.duration_s": 30.0, "simulation.seed": 5})
    return assess(s, [200 * KMH], "both")


def _z(point, scale=1.0):
    out = []
    for c in point.criteria.values():
        s = c.summary()
        for o, pred in zip(c.outputs, c.predicted_rms):
            out.append((scale * s["mean_sliding_mean_square"][o] - pred ** 2)
                       / (scale * s["mean_sliding_mean_square_se"][o]))
    return np.array(out)


def test_the_coach_s_sliding_mean_square_estimates_its_frequency_domain_value(coach_assessment):
    # As tests/test_assessment.py for the paper's bogie: the ensemble mean of the sliding mean
    # squares is the band-passed frequency-domain mean square within 3 standard errors (64
    # realisations, the SE from their spread), for the 4 frame accelerations and 4 guiding forces.
    p = coach_assessment.points[0]
    z = _z(p)
    assert z.size == 8 and np.all(np.abs(z) < 3.0), z
    assert p.f0_source == "the linear model's hunting mode (bogie modes)"
    assert p.f0_hz == pytest.approx(2.2618, abs=1e-3)   # the hunting mode of ``bogie modes`` at 200 km/h


def test_the_same_check_fails_on_wrong_data(coach_assessment):
    # records 5 % too large in mean square: |z| > 3 for every signal (the SE is about 1 % here)
    assert np.all(np.abs(_z(coach_assessment.points[0], 1.05)) > 3.0)


def test_assess_a_vehicle_on_the_command_line(tmp_path, capsys):
    out = tmp_path / "coach.h5"
    code = main(["assess", "--set", "vehicle.model=coach-y32", "--speeds", "200:200:10", "--quiet", "--json",
                 "--set", "simulation.realisations=4", "--set", "simulation.duration_s=10", "--out", str(out)])
    assert code == 0
    import json

    d = json.loads(capsys.readouterr().out.split("\nwrote")[0])
    g = d["points"][0]["guiding_force"]
    assert g["outputs"] == [f"guiding_force_{k}" for k in "1234"] and len(g["predicted_rms"]) == 4
    import h5py

    with h5py.File(out, "r") as f:
        assert f["point_000/guiding_force/sliding_rms"].shape[:2] == (4, 4)
        assert f["guiding_force/predicted_rms"].shape == (1, 4)
