"""Run files (simulator.io.runs RunWriter / open_run) and ``bogie export``.

The writer is fed synthetic ``Chunk``s of the engine's shape and a fake plan
(types.SimpleNamespace with the attributes the writer reads), so these tests do
not run the engine. Every expected number says where it comes from.
"""

from __future__ import annotations

import math
import types

import h5py
import numpy as np
import pytest

from simulator.engine.ensemble import Block, Chunk, is_accumulator
from simulator.errors import InputError
from simulator.model.outputs import resolve_outputs
from simulator.io.curves import write_profiles
from simulator.io.runs import RunWriter, open_run
from simulator.model.matrices import COORDINATES
from simulator.model.parameters import PARAMETER_INFO, Y32
from simulator.track.psd import get_psd

DT = 1e-3
N_T = 2500  # steps: not a multiple of the chunk length, so edge chunks are exercised
N_R = 5
BLOCK = 2  # realisations per engine block: blocks (0,1), (2,3), (4)
CHUNK = 1000  # engine chunk (not aligned with the HDF5 chunk of 4096)


class FakeScenario:
    def __init__(self, text="speed_km_h = 200.0\n[simulation]\nseed = 3\n"):
        self.text = text

    def to_toml(self):
        return "# bogie-hunting scenario (source: test)\n" + self.text


OUTPUTS = resolve_outputs(None)  # the three frame accelerations
ACC = [o.name for o in OUTPUTS]


def fake_plan(**changes):
    values = dict(
        params=Y32, speed=200 / 3.6, dt=DT, warm_up=0.5, duration=N_T * DT, n_record=N_T, realisations=N_R,
        seed=3, method="rk4", psd=get_psd("ore-alignment", "low", "paper"),  # the writer reads its band sigmas
        track_method="spectral",
        track=types.SimpleNamespace(spectral=types.SimpleNamespace(wavelength_band_m=(0.5, 1000.0))), dx=0.0277,
        effective_band_hz=(0.05, 20.0), band_hz=(0.0, 20.0), statistics_filter="band-limited excitation",
        scenario=FakeScenario(), outputs=OUTPUTS, output_names=tuple(ACC))
    values.update(changes)
    return types.SimpleNamespace(**values)


def signals(r: int, n_t: int = N_T, dt: float = DT):
    """Deterministic histories of realisation r: acc (3, n_t), eta (2, n_t), states (12, n_t)."""
    rng = np.random.default_rng(1000 + r)
    t = np.arange(n_t) * dt
    acc = np.stack([np.sin(2 * np.pi * (1 + r + c) * t) for c in range(3)]) + 0.01 * rng.standard_normal((3, n_t))
    eta = 1e-3 * rng.standard_normal((2, n_t))
    states = rng.standard_normal((12, n_t))
    return acc, eta, states


def mean_squares(rows):
    return np.array([[np.mean(signals(r)[0][c] ** 2) for c in range(3)] for r in rows])


def feed(consumers, start=0, stop=N_R, *, with_states=True):
    """Stream realisations start..stop-1 in engine order (blocks, then time chunks)."""
    for r0 in range(start, stop, BLOCK):
        rows = range(r0, min(stop, r0 + BLOCK))
        sig = [signals(r) for r in rows]
        for s0 in range(0, N_T, CHUNK):
            s1 = min(N_T, s0 + CHUNK)
            chunk = Chunk(rows, s0, np.stack([s[0][:, s0:s1] for s in sig]),
                          np.stack([s[1][0, s0:s1] for s in sig]), np.stack([s[1][1, s0:s1] for s in sig]),
                          np.stack([s[2][:, s0:s1] for s in sig]) if with_states else None)
            for c in consumers:
                c.accept(chunk)
        block = Block(rows, mean_squares(rows))
        for c in consumers:  # as the engine does: accumulators first, their checkpoints to the sinks
            if is_accumulator(c):
                c.end_block(block)
                block.checkpoints[c.name] = c.checkpoint()
        for c in consumers:
            if not is_accumulator(c):
                c.end_block(block)


def fake_result(rows=range(N_R)):
    ms = mean_squares(rows)
    return types.SimpleNamespace(mean_square=ms, rms=np.sqrt(ms.mean(axis=0)), standard_error=np.full(3, 0.01),
                                 predicted=np.array([1.0, 1.1, 1.2]), expected=np.array([1.01, 1.11, 1.21]),
                                 warnings=["a warning"], max_wheelset_displacement=1e-3, max_creepage=1e-4)


def write_run(path, *, store="histories", welch=None, **kw):
    w = RunWriter(path, fake_plan(), store=store, **kw)
    feed([c for c in (w, welch) if c is not None])  # any order: the roles decide
    w.finish()
    w.write_summary(fake_result())
    w.close()
    return path


# --------------------------------------------------------------------------- round trip


@pytest.mark.parametrize("store,float32,compression", [("histories", False, None), ("all", True, "gzip"),
                                                       ("statistics", False, None)])
def test_round_trip(tmp_path, store, float32, compression):
    path = write_run(tmp_path / "run.h5", store=store, float32=float32, compression=compression)
    assert not (tmp_path / "run.h5.partial").exists()  # renamed by close()
    # float32 histories round to ~6e-8 relative; float64 exactly.
    tol = 1e-6 if float32 else 0.0
    with open_run(path) as run:
        m = run.metadata
        assert m["format"] == "bogie-hunting-run" and m["format_version"] == 4
        assert m["outputs"] == ACC
        assert m["complete"] is True and m["completed_realisations"] == N_R and m["realisations"] == N_R
        assert m["seed"] == 3 and m["dt_s"] == DT and m["store"] == store and m["method"] == "rk4"
        assert m["speed_m_s"] == pytest.approx(200 / 3.6) and m["band_hz"] == [0.05, 20.0]
        assert m["wavelength_band_m"] == [0.5, 1000.0] and m["convention"] == "paper"
        assert m["duration_s"] == N_T * DT and m["warm_up_s"] == 0.5 and m["created"].endswith("+00:00")
        assert "seed = 3" in run.scenario_text
        assert run.parameters == {k: getattr(Y32, k) for k in PARAMETER_INFO}
        assert run.parameter_units["k_x"] == "N/m"
        np.testing.assert_array_equal(run.time, np.arange(N_T) * DT)  # time of step k = k dt
        np.testing.assert_array_equal(run.realisations, np.arange(N_R))
        st = run.statistics
        np.testing.assert_allclose(st["mean_square"], mean_squares(range(N_R)), rtol=1e-15)
        np.testing.assert_allclose(st["rms"], fake_result().rms, rtol=1e-15)
        np.testing.assert_array_equal(st["predicted"], [1.0, 1.1, 1.2])
        if store == "statistics":
            assert run.channels == {} and "output" not in run.file
            return
        for r in range(N_R):
            acc, eta, states = signals(r)
            for c, name in enumerate(("centre", "front", "rear")):
                np.testing.assert_allclose(run.read(name, r), acc[c], rtol=tol, atol=tol)
            np.testing.assert_allclose(run.read("eta_front", r), eta[0], rtol=tol, atol=tol * 1e-3)
            np.testing.assert_allclose(run.read("input/eta_rear", r), eta[1], rtol=tol, atol=tol * 1e-3)
            if store == "all":
                for i, c in enumerate(COORDINATES):
                    np.testing.assert_allclose(run.read(c, r), states[i], rtol=tol, atol=tol)
                    np.testing.assert_allclose(run.read(c + "_dot", r), states[6 + i], rtol=tol, atol=tol)
        # Slices and index lists (in any order).
        np.testing.assert_allclose(run.read("rear", slice(1, 3), slice(10, 20)),
                                   np.stack([signals(r)[0][2, 10:20] for r in (1, 2)]), rtol=tol, atol=tol)
        np.testing.assert_allclose(run.read("rear", [4, 0], slice(0, 5)),
                                   np.stack([signals(r)[0][2, :5] for r in (4, 0)]), rtol=tol, atol=tol)
        assert run.channel("centre").dtype == (np.float32 if float32 else np.float64)
        assert run.channel("centre").compression == ("gzip" if compression else None)
        assert run.channel("centre").chunks == (4, N_T)  # (min(n_r, 4), min(n_t, 4096))
        assert run.unit("centre") == "m/s^2" and run.unit("eta_front") == "m"
        if store == "all":
            assert run.unit("alpha_b") == "rad" and run.unit("y_1_dot") == "m/s"
            assert run.unit("alpha_2_dot") == "rad/s"
        with pytest.raises(InputError, match="unknown channel 'bogus'"):
            run.channel("bogus")


def test_every_dataset_has_a_unit(tmp_path):
    from simulator.signals.spectra import WelchAccumulator

    acc = WelchAccumulator(1 / DT, 512, (0.0, 20.0))
    path = write_run(tmp_path / "run.h5", store="all", welch=acc)
    missing = []
    with h5py.File(path, "r") as f:
        # CF attributes on every dataset: units and long_name.
        f.visititems(lambda name, obj: missing.append(name)
                     if isinstance(obj, h5py.Dataset) and not {"units", "long_name"} <= set(obj.attrs) else None)
        assert f["statistics/welch/psd"].attrs["units"] == "see column_units"
        assert list(f["statistics/welch/psd"].attrs["row_units"]) == ["(m/s^2)^2/Hz"] * 3 + ["m^2/Hz"] * 2
    assert missing == []


def test_welch_summary(tmp_path):
    from simulator.signals.spectra import WelchAccumulator

    acc = WelchAccumulator(1 / DT, 512, (0.0, 20.0))
    path = write_run(tmp_path / "run.h5", welch=acc)
    with open_run(path) as run:
        st = run.statistics
        np.testing.assert_array_equal(st["welch_frequency"], acc.freqs)
        np.testing.assert_array_equal(st["welch_psd_sum"], acc.psd_sum)
        np.testing.assert_allclose(st["welch_psd"], acc.psd_sum / N_R, rtol=1e-15)  # ensemble mean
        assert st["welch_count"] == N_R and st["welch_nperseg"] == 512
        # K = (2500 - 512) // 256 + 1 = 8 segments; nu = 36 K^2 / (19 K - 1) * N (spectra.hann_edof).
        assert st["welch_segments"] == 8
        assert st["welch_nu"] == pytest.approx(36 * 64 / (19 * 8 - 1) * N_R)
        assert st["welch_band_mean_square"].shape == (N_R, 5)


def test_xarray_opens_the_groups(tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    path = write_run(tmp_path / "run.h5", store="all")
    for group, names in (("output", set(ACC)), ("input", {"eta_front", "eta_rear"}),
                         ("state", {c for c in COORDINATES} | {c + "_dot" for c in COORDINATES})):
        with xr.open_dataset(path, group=group, engine="h5netcdf") as ds:
            assert set(ds.data_vars) == names
            assert ds[next(iter(names))].dims == ("realisation", "time")
            np.testing.assert_array_equal(ds["time"].values, np.arange(N_T) * DT)
            np.testing.assert_array_equal(ds["realisation"].values, np.arange(N_R))
            if group == "output":
                rear = ds["frame_acceleration_rear"]
                np.testing.assert_array_equal(rear.sel(realisation=3).values, signals(3)[0][2])
                assert rear.attrs["units"] == "m/s^2" and "rear wheelset" in rear.attrs["long_name"]
    with xr.open_dataset(path, group="statistics", engine="h5netcdf") as ds:
        assert ds["mean_square"].dims == ("realisation", "output")
        assert list(ds["output"].values) == ACC


def test_plain_h5py_following_the_format_doc(tmp_path):
    """Reads the file exactly as docs/file-format.md describes, with h5py only."""
    path = write_run(tmp_path / "run.h5")
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == "bogie-hunting-run" and f.attrs["format_version"] <= 4
        assert bool(f.attrs["complete"])
        dt = f.attrs["dt_s"]
        t = f["time"][:]
        assert t[7] == 7 * dt
        rear = f["output/frame_acceleration_rear"]  # [realisation, time]
        assert rear.shape == (N_R, N_T) and rear.attrs["units"] == "m/s^2"
        np.testing.assert_array_equal(rear[2, :], signals(2)[0][2])
        # The scales: the root datasets (hard-linked into the group as acceleration/time etc.).
        assert rear.dims[0][0] == f["realisation"] == f["output/realisation"]
        assert rear.dims[1][0] == f["time"] == f["output/time"]
        assert rear.dims[1].label == "" and rear.dims[1].keys() == ["time"]
        assert list(f["statistics/output"][()].astype(str)) == ACC
        assert f["parameters/k_x"][()] == Y32.k_x and f["parameters/k_x"].attrs["units"] == "N/m"
        assert f["statistics/rms"].shape == (3,)


def test_planned_size():
    # 1000 realisations x 100 s at 0.5 ms = 2e5 steps, 5 channels x 8 bytes: 8e9 bytes (+ the time scale).
    size = RunWriter.planned_size_bytes(1000, 200_000, "histories", False)
    assert size == pytest.approx(8e9, rel=1e-3)
    assert RunWriter.planned_size_bytes(1000, 200_000, "histories", True) == pytest.approx(4e9, rel=1e-3)
    # store "all": 5 + 12 channels.
    assert RunWriter.planned_size_bytes(10, 1000, "all", False) == pytest.approx(10 * 1000 * 17 * 8, rel=0.5)
    assert RunWriter.planned_size_bytes(1000, 200_000, "statistics", False) < 1e7


# --------------------------------------------------------------------------- partial files and resume


def test_abort_leaves_a_readable_partial(tmp_path):
    path = tmp_path / "run.h5"
    w = RunWriter(path, fake_plan())
    feed([w], 0, 4)  # blocks (0, 1) and (2, 3)
    # an interruption in the middle of the next block: one chunk of realisation 4
    w.accept(Chunk(range(4, 5), 0, np.ones((1, 3, 10)), np.ones((1, 10)), np.ones((1, 10)), None))
    w.abort()
    assert not path.exists() and (tmp_path / "run.h5.partial").exists()
    with pytest.raises(InputError, match="does not exist, but .*run.h5.partial.*--resume"):
        open_run(path)
    with pytest.raises(InputError, match=r"incomplete: 4 of 5 realisations written.*--resume") as exc:
        open_run(tmp_path / "run.h5.partial")
    assert "\n" not in str(exc.value)
    with open_run(tmp_path / "run.h5.partial", allow_partial=True) as run:
        assert run.complete is False and run.completed_realisations == 4
        np.testing.assert_array_equal(run.read("front", 3), signals(3)[0][1])
        np.testing.assert_allclose(run.statistics["mean_square"][:4], mean_squares(range(4)), rtol=1e-15)
        assert np.all(np.isnan(run.statistics["mean_square"][4]))  # fill value of unwritten rows
        assert np.isnan(run.read("front", 4, slice(20, 30))).all()


def test_resume_continues_to_the_same_file(tmp_path):
    from simulator.signals.spectra import WelchAccumulator

    ref = write_run(tmp_path / "ref.h5", welch=WelchAccumulator(1 / DT, 512, (0.0, 20.0)))
    path = tmp_path / "run.h5"
    acc = WelchAccumulator(1 / DT, 512, (0.0, 20.0))
    w = RunWriter(path, fake_plan())
    feed([acc, w], 0, 2)
    w.abort()
    with pytest.raises(InputError, match="exists .*an interrupted run.*--resume"):
        RunWriter(path, fake_plan())  # a fresh run does not silently discard the partial file
    acc2 = WelchAccumulator(1 / DT, 512, (0.0, 20.0))
    w = RunWriter(path, fake_plan(), resume=True)
    assert w.completed == 2
    acc2.restore(w.stored_checkpoint("welch"))
    assert acc2.count == 2 and np.array_equal(acc2.psd_sum, acc.psd_sum)
    np.testing.assert_array_equal(w.stored_mean_square(), mean_squares(range(2)))
    feed([acc2, w], w.completed, N_R)
    w.write_summary(fake_result())
    w.close()
    with h5py.File(ref, "r") as a, h5py.File(path, "r") as b:
        for name in [f"output/{n}" for n in ACC] + ["input/eta_front", "input/eta_rear", "statistics/mean_square",
                                                      "statistics/welch/psd_sum", "statistics/welch/psd",
                                                      "statistics/welch/band_mean_square"]:
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
        assert a["statistics/welch"].attrs["count"] == b["statistics/welch"].attrs["count"] == N_R
        assert bool(b.attrs["complete"]) and "resumed" in b.attrs


@pytest.mark.parametrize("change,message", [
    ({"seed": 4}, "its seed is 3 but this run's is 4"),
    ({"dt": 2e-3}, "its dt_s is 0.001 but this run's is 0.002"),
    ({"n_record": 3000}, "its number of steps is 2500 but this run's is 3000"),
    ({"realisations": 6}, "its realisations is 5 but this run's is 6"),
    ({"scenario": FakeScenario("speed_km_h = 180.0\n")}, "another scenario"),
    ({"outputs": resolve_outputs("guiding_force"), "output_names": ("guiding_force_front", "guiding_force_rear")},
     "its outputs are"),
    # the same scenario text over another spectrum (a PSD table edited between the start and the resume)
    ({"psd": get_psd("ore-alignment", "high", "paper")}, "its track D1 standard deviation"),
])
def test_resume_refuses_another_plan(tmp_path, change, message):
    path = tmp_path / "run.h5"
    w = RunWriter(path, fake_plan())
    feed([w], 0, 2)
    w.abort()
    with pytest.raises(InputError, match=message):
        RunWriter(path, fake_plan(**change), resume=True)
    # the scenario's comment lines (its source path) do not count
    w = RunWriter(path, fake_plan(scenario=FakeScenario()), resume=True)
    w.abort()


def test_resume_without_partial_and_overwrite(tmp_path):
    path = tmp_path / "run.h5"
    with pytest.raises(InputError, match="nothing to resume: .*run.h5.partial"):
        RunWriter(path, fake_plan(), resume=True)
    write_run(path)
    with pytest.raises(InputError, match=r"run .*run.h5' exists; use --force") as exc:
        RunWriter(path, fake_plan())
    assert "\n" not in str(exc.value)
    assert not (tmp_path / "run.h5.partial").exists()  # the refusal created nothing
    with open_run(path) as run:  # and left the complete file as it was
        assert run.complete and run.completed_realisations == N_R
    write_run(path, force=True)
    with open_run(path) as run:
        assert run.complete


def test_close_before_every_realisation_is_an_error(tmp_path):
    w = RunWriter(tmp_path / "run.h5", fake_plan())
    feed([w], 0, 2)
    with pytest.raises(RuntimeError, match="2 of 5 realisations"):
        w.close()
    assert (tmp_path / "run.h5.partial").exists() and not (tmp_path / "run.h5").exists()


# --------------------------------------------------------------------------- refusing other files


def _one_line_input_error(path, match):
    with pytest.raises(InputError, match=match) as exc:
        open_run(path)
    assert "\n" not in str(exc.value)


def test_truncated_file(tmp_path):
    path = write_run(tmp_path / "run.h5")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    _one_line_input_error(path, "not a readable HDF5 file")


def test_other_files(tmp_path):
    text = tmp_path / "notes.h5"
    text.write_text("not hdf5\n")
    _one_line_input_error(text, "not a readable HDF5 file")
    track = write_profiles(tmp_path / "track.h5", np.arange(10) * 0.1, np.zeros((1, 10)), {"seed": 1})
    _one_line_input_error(track, "is a 'bogie-hunting-track' file, not a bogie-hunting-run file")
    plain = tmp_path / "plain.h5"
    with h5py.File(plain, "w") as f:
        f["x"] = np.arange(3)
    _one_line_input_error(plain, "without a 'format' attribute")
    newer = write_run(tmp_path / "newer.h5")
    with h5py.File(newer, "r+") as f:
        f.attrs["format_version"] = 5
    _one_line_input_error(newer, "version 5; this bogie-hunting reads versions up to 4")
    _one_line_input_error(tmp_path / "missing.h5", "does not exist")


# --------------------------------------------------------------------------- bogie export


def export_main(*argv) -> int:
    """`bogie export ...` through simulator.cli.main once the lead wires it in, else through a local parser."""
    from simulator import cli

    if "export" in cli.COMMANDS:
        return cli.main(["export", *argv])
    from simulator.cli import export

    parser = cli._Parser(prog="bogie")
    sub = parser.add_subparsers(dest="command", parser_class=cli._Parser)
    export.register(sub, "export").set_defaults(_run=export.run)
    try:
        args = parser.parse_args(["export", *argv])
        return int(args._run(args) or 0)
    except InputError as exc:
        print(f"bogie: error: {exc}")
        return 2


def read_csv(path):
    lines = path.read_text().splitlines()
    meta = [ln for ln in lines if ln.startswith("#")]
    header = next(ln for ln in lines if not ln.startswith("#")).split(",")
    data = np.loadtxt(path, delimiter=",", comments="#", skiprows=len(meta) + 1, ndmin=2)
    return meta, header, data


def test_export_csv_selection(tmp_path, capsys):
    src = write_run(tmp_path / "run.h5", store="all")
    out = tmp_path / "sel.csv"
    code = export_main(str(src), "--out", str(out), "--channels", "rear,eta_front,alpha_b_dot",
                       "--realisations", "1:4:2", "--time", "0.5:0.6", "--quiet")
    assert code == 0
    meta, header, data = read_csv(out)
    assert header == ["time_s", "frame_acceleration_rear_r1_m_s2", "frame_acceleration_rear_r3_m_s2",
                      "eta_front_r1_m", "eta_front_r3_m",
                      "alpha_b_dot_r1_rad_s", "alpha_b_dot_r3_rad_s"]
    assert any(m.startswith("# source: ") for m in meta)
    # 0.5 s <= k dt < 0.6 s: k = 500 .. 599, 100 rows.
    assert data.shape == (100, 7)
    np.testing.assert_allclose(data[:, 0], np.arange(500, 600) * DT, rtol=1e-9)
    np.testing.assert_allclose(data[:, 1], signals(1)[0][2, 500:600], rtol=1e-9, atol=1e-12)  # 10 digits
    np.testing.assert_allclose(data[:, 4], signals(3)[1][0, 500:600], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(data[:, 6], signals(3)[2][6 + 1, 500:600], rtol=1e-9, atol=1e-12)


def test_export_hdf5_selection_is_a_run_file(tmp_path, capsys):
    src = write_run(tmp_path / "run.h5")
    out = tmp_path / "sel.h5"
    assert export_main(str(src), "--out", str(out), "--realisations", "4,0", "--channels", "centre",
                       "--time", "1:", "--json") == 0
    import json

    payload = json.loads(capsys.readouterr().out)
    assert payload["realisations"] == [4, 0] and payload["samples"] == N_T - 1000
    with open_run(out) as run:
        m = run.metadata
        assert m["complete"] and m["realisations"] == 2 and m["export_of"] == str(src)
        assert m["export_decimate"] == 1 and "realisations 4,0" in m["export_selection"]
        assert list(run.channels) == ["frame_acceleration_centre"]
        np.testing.assert_array_equal(run.realisations, [4, 0])
        np.testing.assert_allclose(run.time, np.arange(1000, N_T) * DT, rtol=1e-12)
        np.testing.assert_array_equal(run.read("centre", 0), signals(4)[0][0, 1000:])
        np.testing.assert_allclose(run.statistics["mean_square"], mean_squares([4, 0]), rtol=1e-15)
        assert "scope" in run.statistics


def test_export_decimation(tmp_path):
    """A 2 Hz sine keeps its amplitude (pass-band ripple 1e-4) and a 70 Hz component
    above the new Nyquist frequency (50 Hz after decimating 1 kHz by 10) is removed (>= 80 dB)."""
    n_t = 20_000
    t = np.arange(n_t) * DT
    low = np.sin(2 * np.pi * 2.0 * t)
    high = np.sin(2 * np.pi * 70.0 * t)
    w = RunWriter(tmp_path / "run.h5", fake_plan(realisations=1, n_record=n_t, duration=n_t * DT))
    w.accept(Chunk(range(0, 1), 0, np.stack([low + high, low, high])[None], low[None], high[None], None))
    w.end_block(Block(range(0, 1), np.ones((1, 3))))
    w.write_summary(fake_result(range(1)))
    w.close()
    out = tmp_path / "dec.csv"
    # A window inside the record: the filter reads true samples beyond it (its margin), no edge effect.
    assert export_main(str(tmp_path / "run.h5"), "--out", str(out), "--time", "5:15", "--decimate", "10",
                       "--channels", "centre,front,rear", "--quiet") == 0
    _, header, data = read_csv(out)
    assert header == ["time_s"] + [f"{n}_r0_m_s2" for n in ACC]
    tt = data[:, 0]
    np.testing.assert_allclose(tt, 5.0 + 0.01 * np.arange(1000), rtol=1e-9)  # every 10th sample of 5 s..15 s
    expect = np.sin(2 * np.pi * 2.0 * tt)
    # centre = low + high: the low part within the ripple (1e-4) + the high part's leak (1e-4) + CSV rounding.
    assert np.max(np.abs(data[:, 1] - expect)) < 3e-4
    assert np.max(np.abs(data[:, 2] - expect)) < 2e-4  # pure low: ripple only
    assert np.max(np.abs(data[:, 3])) < 2e-4  # pure 70 Hz: stop band, >= 80 dB
    # Whole record: the ends see the filter's zero padding; the interior is as good.
    out2 = tmp_path / "dec2.h5"
    assert export_main(str(tmp_path / "run.h5"), "--out", str(out2), "--decimate", "10", "--quiet") == 0
    with open_run(out2) as run:
        assert run.metadata["dt_s"] == pytest.approx(10 * DT)
        y = run.read("front", 0)
        assert y.size == n_t // 10
        inner = slice(100, -100)  # beyond the filter's half length (~ 60 output samples)
        np.testing.assert_allclose(y[inner], np.sin(2 * np.pi * 2.0 * run.time[inner]), atol=2e-4)
        assert np.max(np.abs(run.read("rear", 0)[inner])) < 2e-4


@pytest.mark.parametrize("args,message", [
    (["--channels", "centre,bogus"], "unknown channel 'bogus'"),
    (["--channels", "y_b"], "unknown channel 'y_b'"),  # states not stored with store histories
    (["--realisations", "7:9"], "selects no realisation"),
    (["--realisations", "1:x"], "is not a slice"),
    (["--realisations", "9"], "outside 0..4"),
    (["--time", "3:4"], "selects no sample"),
    (["--time", "abc"], "START:STOP"),
    (["--decimate", "0"], "must be an integer >= 1"),
])
def test_export_bad_input(tmp_path, capsys, args, message):
    src = write_run(tmp_path / "run.h5")
    out = tmp_path / "x.csv"
    assert export_main(str(src), "--out", str(out), *args) == 2
    captured = capsys.readouterr()
    err = (captured.err + captured.out).strip()
    assert message in err and len(err.splitlines()) == 1
    assert not out.exists() and not (tmp_path / "x.csv.partial").exists()


def test_export_bad_files(tmp_path, capsys):
    out = tmp_path / "x.h5"
    assert export_main(str(tmp_path / "missing.h5"), "--out", str(out)) == 2
    track = write_profiles(tmp_path / "track.h5", np.arange(10) * 0.1, np.zeros((1, 10)), {"seed": 1})
    assert export_main(str(track), "--out", str(out)) == 2
    stats = write_run(tmp_path / "stats.h5", store="statistics")
    assert export_main(str(stats), "--out", str(out)) == 2
    src = write_run(tmp_path / "run.h5")
    out.write_text("keep me")
    assert export_main(str(src), "--out", str(out)) == 2
    assert out.read_text() == "keep me"
    err = capsys.readouterr()
    text = err.err + err.out
    assert "does not exist" in text and "bogie-hunting-track" in text and "statistics only" in text
    assert "exists; use --force" in text
    assert export_main(str(src), "--out", str(out), "--force", "--quiet") == 0


def test_parse_selections():
    from simulator.cli.export import parse_index_selection, parse_time_window

    assert parse_index_selection("0:10", 5) == [0, 1, 2, 3, 4]
    assert parse_index_selection("-2:", 5) == [3, 4]
    assert parse_index_selection("::2", 5) == [0, 2, 4]
    assert parse_index_selection("3,1,-1", 5) == [3, 1, 4]
    assert parse_index_selection(None, 3) == [0, 1, 2]
    # START <= k dt < STOP with dt = 1 ms: 0.0105 s -> k = 11 (ceil), 0.02 s -> 20 exclusive.
    assert parse_time_window("0.0105:0.02", 1e-3, 100) == (11, 20)
    assert parse_time_window(":", 1e-3, 100) == (0, 100)
    assert parse_time_window("0.05:", 1e-3, 100) == (50, 100)
    assert parse_time_window(":1e9", 1e-3, 100) == (0, 100)
    # A START typed as the time of sample k that divides to just above k (0.30000000000000004 / 0.1 =
    # 3.0000000000000004) or just below it (0.003951 / 0.001317 = 2.9999999999999996) still selects k:
    # the 1e-9 guard of the ceiling; without it the first would start at sample 4.
    assert parse_time_window("0.30000000000000004:", 0.1, 10) == (3, 10)
    assert parse_time_window("0.003951:", 0.001317, 10) == (3, 10)


# --------------------------------------------------------------------------- format version 1


V1 = __import__("pathlib").Path(__file__).resolve().parent / "data" / "run_v1.h5"


def test_version_1_run_files_are_read(tmp_path, capsys):
    # tests/data/run_v1.h5: written by the release before run files named their outputs
    # (commit c8b71dc; 2 realisations x 0.6 s, tests/data/README.md). Its channels answer to
    # the version-2 names and to the old short ones, and it exports and validates as before.
    with open_run(V1) as run:
        assert run.version == 1 and run.outputs == tuple(ACC)
        assert set(run.channels) == set(ACC) | {"eta_front", "eta_rear"}
        a = run.read("frame_acceleration_rear", 1)
        np.testing.assert_array_equal(a, run.read("rear", 1))
        with h5py.File(V1, "r") as f:
            np.testing.assert_array_equal(a, f["acceleration/rear"][1])
        assert run.unit("frame_acceleration_rear") == "m/s^2"  # from the old `unit` attribute
        ms = run.statistics["mean_square"]
        assert ms.shape == (2, 3)
        # the recorded ensemble r.m.s. of that run (its --json output), exactly
        assert run.statistics["rms"][2] == 0.34932329521681427
    out = tmp_path / "e.h5"
    assert export_main(str(V1), "--out", str(out), "--channels", "rear", "--quiet") == 0
    with open_run(out) as e:
        # an export is written in the current format (4 since issue 28's whole-record mean squares) with the
        # current names
        assert e.version == 4 and list(e.channels) == ["frame_acceleration_rear"]
        np.testing.assert_array_equal(e.read("frame_acceleration_rear", 1), a)
