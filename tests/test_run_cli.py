"""End-to-end: bogie simulate / validate / export through the command line."""

import json
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from simulator.cli import main
from simulator.io.runs import open_run

SMOKE = "scenarios/smoke.toml"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_json_shape(capsys):
    code, out, _ = run(capsys, "simulate", SMOKE, "--json", "--quiet")
    d = json.loads(out)
    assert code == 0
    for key in ("speed_m_s", "dt_s", "method", "convention", "realisations", "duration_s", "warm_up_s",
                "band_hz", "rms_acceleration_m_s2"):
        assert key in d
    assert d["realisations"] == 4 and d["convention"] == "paper"
    for name in ("centre", "front", "rear"):
        assert {"simulated", "standard_error", "predicted"} <= set(d["rms_acceleration_m_s2"][name])


@pytest.mark.parametrize("argv, fragment", [
    (["--realisations", "0"], "simulation.realisations"),
    (["--duration", "0"], "simulation.duration_s"),
    (["--duration", "-3"], "simulation.duration_s"),
    (["--warm-up", "-1"], "simulation.warm_up_s"),
    (["--dt", "0"], "--dt"),
    (["--dt", "0.02"], "stability limit"),
    (["--speed", "262"], "critical speed"),
    (["--method", "euler"], "simulation.method"),
    (["--out", "x.csv"], "must end in .h5"),
])
def test_simulate_bad_input(capsys, tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "simulate", str(os.path.join(os.path.dirname(__file__), "..", SMOKE)), *argv)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())  # nothing written


def test_simulate_out_validate_export(capsys, tmp_path):
    out = tmp_path / "run.h5"
    code, text, _ = run(capsys, "simulate", SMOKE, "--out", str(out), "--quiet", "--json")
    assert code == 0 and out.exists() and not (tmp_path / "run.h5.partial").exists()
    sim = json.loads(text)
    with open_run(out) as r:
        assert r.complete and r.metadata["convention"] == "paper"
        acc = r.read("output/frame_acceleration_rear")
        assert acc.shape[0] == 4
        # the file's statistics are the printed ones
        np.testing.assert_allclose(r.statistics["rms"][2], sim["rms_acceleration_m_s2"]["rear"]["simulated"])
        np.testing.assert_allclose(np.sqrt(np.mean(r.statistics["mean_square"][:, 2])),
                                   sim["rms_acceleration_m_s2"]["rear"]["simulated"], rtol=1e-12)
    code, text, _ = run(capsys, "validate", str(out), "--json")
    d = json.loads(text)
    # The smoke run (seed 7) is a fixed draw: it passes every criterion (each with a false-alarm rate of
    # 0.27 % or less), and its stored statistics agree with its histories; a wrong model fails here.
    assert code == 0 and d["passed"] and d["integrity_problems"] == []
    assert {"centre", "front", "rear"} == set(d["rms_acceleration_m_s2"])
    csv = tmp_path / "rear.csv"
    assert run(capsys, "export", str(out), "--channels", "rear", "--out", str(csv), "--quiet")[0] == 0
    assert csv.stat().st_size > 0
    code, _, err = run(capsys, "simulate", SMOKE, "--out", str(out), "--quiet")
    assert code == 2 and "--force" in err
    # Options that would change the scenario or a fresh run do not apply to a run file: one line,
    # exit 2 (they were silently ignored); --threads and --json are fine.
    for extra in (["--set", "simulation.realisations=3"], ["--seed", "4"], ["--speed", "150"],
                  ["--realisations", "2", "--level", "high"]):
        code, _, err = run(capsys, "validate", str(out), *extra)
        assert code == 2 and "not for a run file" in err and extra[0] in err and len(err.strip().splitlines()) == 1
    assert run(capsys, "validate", str(out), "--threads", "1", "--json")[0] == 0


def test_validate_rejects_other_and_truncated_files(capsys, tmp_path):
    track = tmp_path / "track.h5"
    assert run(capsys, "track", "--length", "50", "--out", str(track), "--quiet")[0] == 0
    code, _, err = run(capsys, "validate", str(track))
    assert code == 2 and "bogie-hunting-track" in err and len(err.strip().splitlines()) == 1
    out = tmp_path / "run.h5"
    assert run(capsys, "simulate", SMOKE, "--out", str(out), "--quiet")[0] == 0
    data = out.read_bytes()
    cut = tmp_path / "cut.h5"
    cut.write_bytes(data[: len(data) // 2])
    code, _, err = run(capsys, "validate", str(cut))
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_validate_fresh_default_smoke(capsys):
    code, out, _ = run(capsys, "validate", SMOKE, "--set", "simulation.realisations=16",
                       "--set", "simulation.duration_s=20", "--json", "--quiet")
    d = json.loads(out)
    assert code == (0 if d["passed"] else 1)
    assert d["passed"]  # a correct run with a fixed seed passes (false-alarm rate ~2 %)


def _simulate_cmd(out, *extra):
    return [sys.executable, "-m", "simulator", "simulate", SMOKE, "--set", "simulation.realisations=1280",
            "--set", "simulation.duration_s=3", "--method", "rk4", "--float32", "--out", str(out), "--quiet",
            *extra]


def test_interrupted_run_leaves_partial_and_resume_completes(tmp_path):
    # SIGINT part-way: RUN.h5.partial stays, readable, complete = False, holding every
    # finished block; --resume completes it to exactly the values of an uninterrupted run.
    root = os.path.join(os.path.dirname(__file__), "..")
    out = tmp_path / "run.h5"
    partial = tmp_path / "run.h5.partial"
    proc = subprocess.Popen(_simulate_cmd(out), cwd=root, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if partial.exists() and partial.stat().st_size > 8e6:  # the first blocks are on disk (59 MB in all)
            break
        time.sleep(0.01)
    assert proc.poll() is None, "the run finished before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130 and "interrupted" in err
    assert partial.exists() and not out.exists()
    with open_run(partial, allow_partial=True) as r:
        assert not r.complete
        done = r.completed_realisations
        assert 0 < done < 1280 and (done - 64) % 128 == 0  # blocks: 64 (validity checks), then 128
    # it says how many are safe, and how to go on (issue 28)
    assert f"{done} of 1280 realisations are stored in" in err and "--resume continues" in err
    with pytest.raises(Exception, match="--resume"):
        open_run(partial)
    subprocess.run(_simulate_cmd(out, "--resume"), cwd=root, check=True)
    ref = tmp_path / "ref.h5"
    subprocess.run(_simulate_cmd(ref), cwd=root, check=True)
    with h5py.File(out) as a, h5py.File(ref) as b:
        assert a.attrs["complete"] and a.attrs["completed_realisations"] == 1280
        for name in ("output/frame_acceleration_rear", "input/eta_front", "statistics/mean_square", "statistics/rms",
                     "statistics/welch/psd"):
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)


def test_unstable_run_stops_at_the_step_and_writes_nan_after(capsys, tmp_path):
    # Issue 16, item 1: a realisation that leaves the flange clearance stops at that step; every
    # history (inputs, outputs, states) is finite up to it and NaN from it; the stop times are
    # printed, in the JSON and stored on the record's time axis.
    out = tmp_path / "u.h5"
    code = main(["simulate", "--speed", "270", "--allow-unstable", "--warm-up", "0.5", "--realisations", "4",
                 "--duration", "20", "--store", "all", "--out", str(out), "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0
    stops = d["stop_time_s"]
    assert len(stops) == 4 and all(t is not None and 0 < t < 20 for t in stops)  # 270 km/h > V_c: all grow
    with h5py.File(out) as f:
        dt = f.attrs["dt_s"]
        np.testing.assert_array_equal(f["statistics/stop_time"][()], stops)
        for r, t in enumerate(stops):
            k = int(round(t / dt))
            for name in ("output/frame_acceleration_rear", "input/eta_front", "input/eta_rear", "state/y_1",
                         "state/alpha_2_dot"):
                row = f[name][r]
                assert np.all(np.isfinite(row[:k])) and np.all(np.isnan(row[k:])), (r, name)
            # the step it stopped at is the first with |y_i - eta_i| above the 7.5 mm clearance
            rel = np.maximum(np.abs(f["state/y_1"][r, :k + 1] - f["input/eta_front"][r, :k + 1]),
                             np.abs(f["state/y_2"][r, :k + 1] - f["input/eta_rear"][r, :k + 1]))
            assert np.all(rel[:k] <= 7.5e-3)
        # the Welch sums stay finite: a stopped realisation adds zeros there, not NaN
        assert np.all(np.isfinite(f["statistics/welch/psd"][()]))
    main(["simulate", "--speed", "270", "--allow-unstable", "--warm-up", "0.5", "--realisations", "4",
          "--duration", "20", "--quiet"])
    text = capsys.readouterr().out
    assert "stopped at the flange clearance: 4 of 4 realisations: 0 at" in text


def test_validate_report_of_a_run_file_draws_both_plots(capsys, tmp_path):
    # The README's worked example (bogie validate run.h5 --report validation/) raised a KeyError once
    # the outputs had their full names: the r.m.s. plot looked the labels up by the old short names.
    out = tmp_path / "run.h5"
    assert main(["simulate", SMOKE, "--out", str(out), "--quiet"]) == 0
    assert main(["validate", str(out), "--report", str(tmp_path / "validation")]) == 0
    capsys.readouterr()
    for name in ("psd.png", "rms.png"):
        assert (tmp_path / "validation" / name).stat().st_size > 10_000
