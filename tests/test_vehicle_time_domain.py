"""The time domain of any vehicle (issue 24): the dense one-step-map kernel, the inputs at their
offsets, run files of a vehicle, and the coach's Monte-Carlo statistics against its frequency domain.

Independent references: the paper's bogie's own generated kernels (for the bogie described as data
and run through the generic path), the stated offsets of the wheelsets, and the frequency domain
with the chi-square and t bands of :mod:`simulator.analysis.validation`.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest

from simulator.analysis.validation import run_and_validate, validate
from simulator.engine import _generic_kernels, _kernels
from simulator.engine.ensemble import Chunk, run_ensemble
from simulator.engine.plan import plan_from_scenario, plan_run
from simulator.model.parameters import Y32
from simulator.model.vehicles import get_vehicle, y32_vehicle
from simulator.scenario import apply_overrides, load_scenario
from simulator.track.psd import get_psd

PSD = get_psd("ore-alignment", "low", "paper")
V200 = 200 / 3.6


def _coach(*over):
    return apply_overrides(load_scenario(), ["vehicle.model=coach-y32", *over])


def test_lane_blocks_match():
    # run_lanes pads to the generated kernels' LANES; the generic kernel blocks by its own
    assert _generic_kernels.LANES == _kernels.LANES


@pytest.mark.parametrize("method", ["rk4", "exact"])
def test_the_papers_bogie_as_data_runs_as_the_paper(method):
    # The same bogie through two independent paths: its BogieParameters (the generated, unrolled kernels,
    # RK4 stages or the modal exact map) and its element description (the dense one-step map of any
    # vehicle, its grid from exact_grid, its steady-state start from the offsets). Same seed, same
    # track: the per-realisation mean squares agree to rounding. Measured 2e-14 (rk4) and 4e-13 (exact,
    # modal against dense map) relative; 1e-9 bounds the rounding over 8000 steps and is 1e6 below
    # what a wrong offset, delay or input gain moves (percent level).
    kw = dict(method=method, duration=8.0, realisations=8, seed=5)
    a = run_ensemble(plan_run(Y32, V200, PSD, **kw))
    plan_v = plan_run(y32_vehicle(Y32), V200, PSD, **kw)
    b = run_ensemble(plan_v)
    assert plan_v.input_rows == (plan_v.n_a, 0) and plan_v.dt == a.plan.dt
    np.testing.assert_allclose(b.mean_square, a.mean_square, rtol=1e-9)
    np.testing.assert_allclose(b.expected, a.expected, rtol=1e-9)


def test_the_wheelsets_read_the_track_at_their_offsets():
    # exact method (one track sample per step): wheelset 4 (rearmost) at step k + n sees what wheelset 1 saw
    # at step k when n = its offset 539 (2L + 2a = 21.56 m = 539 x 0.04 m at dx = 0.04 m ...): every
    # input is the same profile delayed exactly by its wheelset's distance (integrators.exact_grid).
    plan = plan_from_scenario(_coach("simulation.method=exact", "simulation.duration_s=6",
                                     "simulation.realisations=2"))
    rows = plan.input_rows
    assert plan.input_names == ("eta_1", "eta_2", "eta_3", "eta_4") and rows[-1] == 0
    dx = plan.speed * plan.dt
    x = np.array([w.x_m for w in plan.params.wheelsets])
    np.testing.assert_allclose(np.array(rows) * dx, x - x.min(), rtol=1e-12)

    class Keep:
        wants_histories, wants_states = True, False
        chunks = []

        def start(self, plan): pass
        def accept(self, chunk): self.chunks.append({n: chunk.input(n).copy() for n in plan.input_names})
        def end_block(self, block): pass
        def finish(self): pass

    keep = Keep()
    run_ensemble(plan, [keep])
    eta = {n: np.concatenate([c[n] for c in keep.chunks], axis=1) for n in plan.input_names}
    for name, r in zip(plan.input_names, rows):
        lag = rows[0] - r  # wheelset 1 is rows[0] samples ahead of the rearmost
        np.testing.assert_array_equal(eta[name][:, lag:], eta["eta_1"][:, :eta["eta_1"].shape[1] - lag])


@pytest.mark.parametrize("c_yd", [2.5e5, 0.0])
def test_coach_monte_carlo_agrees_with_its_frequency_domain(c_yd):
    # 64 x 30 s of the coach at 200 km/h: the r.m.s. within t(99.73 %) standard errors of the exact
    # expectation and the Welch PSD within its chi-square band (validation's criteria, false-alarm rate
    # 0.27 % per check, docs/calibration.md). With and without yaw dampers.
    plan = plan_from_scenario(_coach(f"c_yd={c_yd}", "simulation.duration_s=30"))
    result, report, _ = run_and_validate(plan)
    assert report.passed, report.as_dict()
    assert [o.name for o in plan.outputs] == ["carbody_acceleration_front", "carbody_acceleration_centre",
                                              "carbody_acceleration_rear"]
    assert np.all(np.abs(result.rms / result.predicted - 1) < 5e-3)


def test_validation_sees_the_wrong_vehicle():
    # The same ensemble validated against the coach WITHOUT yaw dampers (its carbody acceleration is
    # 13-42 % higher at 200 km/h) must fail: the standard errors are 0.2 %.
    plan = plan_from_scenario(_coach("simulation.duration_s=30"))
    result, report, acc = run_and_validate(plan)
    assert report.passed
    wrong = plan_from_scenario(_coach("simulation.duration_s=30", "c_yd=0"))
    bad = validate(wrong, result.mean_square, acc.freqs, acc.mean_psd, acc.nperseg, acc.segments,
                   decimation=acc.decimation)
    assert not bad.passed


def test_a_vehicles_run_file(tmp_path, capsys):
    from simulator.cli import main

    out = tmp_path / "coach.h5"
    # 16 x 8 s: short records of a process with 0.5 Hz carbody modes are far from Gaussian in their mean
    # squares (4 x 4 s fails the r.m.s. check on this seed, for the paper's bogie too); the layout is the point here
    assert main(["simulate", "coach-y32-200kmh", "--realisations", "16", "--duration", "8", "--store", "all",
                 "--outputs", "carbody_acceleration,guiding_force_4", "--out", str(out), "--quiet"]) == 0
    with h5py.File(out, "r") as f:
        assert sorted(k for k in f["input"] if k.startswith("eta_")) == ["eta_1", "eta_2", "eta_3", "eta_4"]
        assert f.attrs["vehicle"] == "coach-y32"
        # units from the model, never inferred from a name
        assert f["state/carbody.phi"].attrs["units"] == "rad"
        assert f["state/frame_2.yaw_damper_right.stroke"].attrs["units"] == "m"
        assert f["state/wheelset_3.y_rate"].attrs["units"] == "m/s"
        assert len([k for k in f["state"] if k not in ("time", "realisation")]) == 34
        assert float(f["parameters/c_yd"][()]) == 2.5e5 and f["parameters/m_c"].attrs["units"] == "kg"
        assert "output/guiding_force_4" in f
    capsys.readouterr()
    assert main(["validate", str(out)]) == 0
    text = capsys.readouterr().out
    assert "statistics recomputed from the stored histories; the stored statistics agree" in text
    assert "eta_4" in text
    assert main(["export", str(out), "--channels", "eta_3,carbody.psi", "--out", str(tmp_path / "e.csv"),
                 "--quiet"]) == 0


def test_a_chunk_reads_a_vehicles_inputs_by_name():
    y = np.zeros((2, 1, 5))
    c = Chunk(range(2), 0, outputs=y, inputs={"eta_3": np.ones((2, 5))})
    assert c.input("eta_3").shape == (2, 5) and c.input("eta_9") is None


def test_the_generated_kernels_are_the_generators():
    # Issue 24, item 5: the checked-in kernels are what scripts/generate_kernels.py writes today, for the
    # paper's bogie and for the built-in vehicles' structures (read from their descriptions).
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("generate_kernels", root / "scripts" / "generate_kernels.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert gen.generate(32) == (root / "simulator" / "engine" / "_kernels.py").read_text()
    assert gen.generate_vehicles(32) == (root / "simulator" / "engine" / "_vehicle_kernels.py").read_text()


@pytest.mark.parametrize("method", ["rk4", "exact"])
@pytest.mark.parametrize("c_yd", ["2.5e5", "0"])
def test_generated_vehicle_kernels_equal_the_dense_one(method, c_yd):
    # The generated kernels (modal exact map, RK4 stages on the sparse A) against the dense one-step map of
    # any vehicle, on the same random track: the same linear maps, rounding only. Measured <= 8e-14
    # relative over 3000 steps (the modal transform's cond ~1.5e3 times eps); 1e-11 bounds it.
    import dataclasses

    from simulator.engine.models import build_model

    plan = plan_from_scenario(_coach(f"c_yd={c_yd}", f"simulation.method={method}", "simulation.outputs=all",
                                     "simulation.duration_s=4", "simulation.realisations=2"))
    fast = build_model(plan)
    assert fast.kernel == ("coach_y32" if c_yd != "0" else "coach_y32_no_yaw_dampers")
    dense = dataclasses.replace(fast, kernel="")
    L, n = 40, 1500
    eta = np.random.default_rng(3).standard_normal((plan.samples_per_step * n + 1 + plan.n_a, L)) * 1e-3
    res = []
    for model in (fast, dense):
        x, sq, vm = np.zeros((plan.n_states, L)), np.zeros((len(plan.outputs), L)), np.zeros((2, L))
        out, st = np.empty((n, len(plan.outputs), L)), np.empty((n, plan.n_states, L))
        model.advance(eta, plan.n_a, x, n, out=out, states=st, sumsq=sq, vmax=vm)
        res.append((x, sq, vm, out, st))
    for a, b in zip(*res):
        assert np.max(np.abs(a - b)) <= 1e-11 * np.max(np.abs(b))


def test_a_structure_without_a_generated_kernel_runs_the_dense_one():
    from simulator.engine.models import build_model

    # the paper's bogie described as data has 12 states and 2 inputs: no generated vehicle kernel
    plan = plan_run(y32_vehicle(Y32), V200, PSD, duration=1.0, realisations=2)
    assert build_model(plan).kernel == ""


def test_a_sweep_over_the_yaw_dampers(tmp_path):
    # Each point's critical speed is the vehicle's own (critical_speed of the coach with that c_yd, to the
    # bit: the same function on the same description); the columns are the coach's three floor
    # accelerations, in the file too; a Monte-Carlo point equals an in-process run of it (the same plan,
    # the same seeds: bit for bit).
    from simulator.analysis.sweep import read_sweep, run_sweep, write_sweep
    from simulator.model.frequency_response import output_rms
    from simulator.model.stability import critical_speed

    s = _coach("simulation.realisations=4", "simulation.duration_s=3")
    s = s.__class__(s.values, {"c_yd": [0.0, 2.5e5]}, s.source)
    r = run_sweep(s, monte_carlo=True)
    assert r.channels == ("carbody_acceleration_front", "carbody_acceleration_centre", "carbody_acceleration_rear")
    for i, c_yd in enumerate((0.0, 2.5e5)):
        v = get_vehicle("coach-y32", c_yd=c_yd)
        assert r.critical_speed[i] == critical_speed(v, v_max=900 / 3.6).speed
        np.testing.assert_array_equal(r.predicted[i], output_rms(v, V200, PSD).rms)
        point = plan_from_scenario(s.with_overrides({"vehicle.c_yd": c_yd}), period_m=r.period_m)
        np.testing.assert_array_equal(r.mc_mean_square[i], run_ensemble(point).mean_square)
    assert r.critical_speed[1] > 1.5 * r.critical_speed[0]  # 432.4 against 276.8 km/h
    out = tmp_path / "sweep.h5"
    write_sweep(out, r)
    back = read_sweep(out)
    assert back.channels == r.channels
    np.testing.assert_array_equal(back.predicted, r.predicted)


# ------------------------------------------------------------------ a reviewer's findings (each failed before its fix)


@pytest.mark.parametrize("kmh, c_yd", [(100, 2.5e5), (150, 2.5e5), (250, 2.5e5), (200, 4e5), (120, 0.0)])
def test_the_coach_plans_at_every_speed(kmh, c_yd):
    # The two yaw dampers of a bogie relax together at the double eigenvalue -k_yd/c_yd, which rounding
    # splits into a "pair" of imaginary part ~1e-14: it was taken for a damped frequency of 1e-15 Hz,
    # where |H|^2 is noise, and the step search gave up ("no time step reaches the PSD tolerance").
    plan = plan_run(get_vehicle("coach-y32", c_yd=c_yd), kmh / 3.6, PSD, duration=1.0, realisations=2)
    assert 2e-4 < plan.dt < 5e-3


def test_odd_geometries_get_a_long_enough_period():
    # a = 1.2 m: the grid unit 0.2 m came out as 0.19999999999999998 and the period 1000 m a rounding short
    plan = plan_run(get_vehicle("coach-y32", a=1.2), V200, PSD, duration=1.0, realisations=2)
    assert plan.track.spectral.period_m >= 1000.0


def test_a_custom_vehicle_writes_its_run_file_and_predicts_without_points(tmp_path, capsys):
    from simulator.cli import main

    custom = str(Path(__file__).parent / "data" / "custom-y32-bogie.toml")
    assert main(["simulate", custom, "--realisations", "2", "--duration", "2", "--out", str(tmp_path / "c.h5"),
                 "--quiet"]) == 0
    with h5py.File(tmp_path / "c.h5", "r") as f:
        assert f.attrs["vehicle"] == "custom" and "input/eta_front" in f
    text = Path(custom).read_text()
    nopoints = tmp_path / "nopoints.toml"
    nopoints.write_text(text[:text.index("points = [")].replace('default_outputs = ["frame_acceleration_centre"]',
                                                               'default_outputs = ["guiding_force_front"]'))
    capsys.readouterr()
    assert main(["predict", str(nopoints), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["peak_frequency_of"] == "frame.y" and d["outputs"]["guiding_force_front"]["rms"] > 0
    bad = tmp_path / "badpoint.toml"
    bad.write_text(text.replace("point = [0.0, 0.0, 0.0]", "point = [0.0, 0.0]"))
    assert main(["predict", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "must be a point [x, y, z]" in err and len(err.splitlines()) == 1


def test_validate_over_speeds_takes_a_vehicle(capsys):
    from simulator.cli import main

    assert main(["validate", "coach-y32-200kmh", "--speeds", "150:200:50", "--realisations", "8", "--duration",
                 "4", "--json", "--quiet"]) in (0, 1)
    d = json.loads(capsys.readouterr().out)
    assert d["critical_speed_km_h"] == pytest.approx(432.3547, abs=1e-3) and len(d["points"]) == 2


@pytest.mark.parametrize("method", ["rk4", "exact"])
def test_a_growth_run_of_the_papers_bogie_as_data_stops_where_the_paper_does(method):
    # Expected: the paper's bogie's own growth run (--allow-unstable at 300 km/h, above its 258.85
    # km/h critical speed) on the same track (same grid: dt and n_a agree, asserted): every
    # realisation leaves the 7.5 mm flange clearance at the same step, and the validity maxima
    # agree to the kernels' rounding (1e-9 relative: the dense and the generated kernels sum in
    # another order, and the growth amplifies the difference by e^(sigma t) ~ 1e3 over 1 s).
    runs = []
    for p in (Y32, y32_vehicle(Y32)):
        plan = plan_run(p, 300 / 3.6, PSD, realisations=8, duration=20.0, warm_up=0.0, allow_unstable=True,
                        method=method)
        runs.append((plan, run_ensemble(plan, [])))
    (pa, a), (pb, b) = runs
    assert (pa.dt, pa.input_offsets) == (pb.dt, pb.input_offsets)
    assert np.all(np.isfinite(a.growth_stop_time))               # every realisation stopped
    assert np.array_equal(a.growth_stop_time, b.growth_stop_time)
    assert b.max_wheelset_displacement == pytest.approx(a.max_wheelset_displacement, rel=1e-9)
    assert b.max_creepage == pytest.approx(a.max_creepage, rel=1e-9)
    assert [w for w in a.warnings] == [w for w in b.warnings]
