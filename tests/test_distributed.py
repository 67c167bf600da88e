"""The Dask backend: identical numbers to in-process runs, lost workers, lost schedulers."""

import json
import os
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

from simulator.workflows import distributed as sd  # noqa: E402
from simulator.cli import main  # noqa: E402
from simulator.errors import InputError  # noqa: E402
from simulator.scenario import load_scenario  # noqa: E402
from simulator.analysis.sweep import monte_carlo_task, run_sweep  # noqa: E402

SCENARIOS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scenarios")


@pytest.fixture(scope="module")
def reference():
    """The in-process sweep (also compiles the kernels into the shared numba cache for the workers)."""
    s = load_scenario(os.path.join(SCENARIOS, "smoke-sweep.toml"))
    return s, run_sweep(s, monte_carlo=True)


@pytest.fixture(scope="module")
def client(reference):
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import this module
    cluster = sd.start_local_cluster(2)
    c = sd.connect(cluster, timeout=30)
    sd.warm_workers(c, timeout=120)
    yield c
    c.close()
    cluster.close()


def _same(a, b):
    for name in ("critical_speed", "stable", "predicted", "peak_frequency", "mc_mean_square", "mc_rms",
                 "mc_standard_error"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert a.period_m == b.period_m


def test_sweep_on_local_cluster_is_bit_identical(reference, client):
    s, ref = reference
    seen = []
    ex = sd.dask_executor(client, progress=lambda done, total: seen.append((done, total)))
    _same(run_sweep(s, monte_carlo=True, executor=ex), ref)
    assert seen[-1][0] == seen[-1][1] and ex.report.tasks == 4 + 4 and ex.report.rerun == 0
    # Completion order does not matter: each result lands at its own index.
    ex2 = sd.dask_executor(client)
    text = s.to_toml()
    got = dict(ex2.as_completed(monte_carlo_task, [(text, {}, r0, r0 + 2, None) for r0 in (0, 2, 4)]))
    assert sorted(got) == [0, 1, 2]


def _die_once(marker, fn, *args):
    """The first task to get here (on any worker) kills its worker process mid-task."""
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return fn(*args)
    os.close(fd)
    os._exit(1)


def test_lost_worker_is_rerun_without_losing_or_doubling(reference, client, tmp_path):
    import functools

    s, ref = reference
    ex = sd.dask_executor(client)
    marker = str(tmp_path / "died")

    def killing(fn, calls):
        if fn is monte_carlo_task:
            fn = functools.partial(_die_once, marker, monte_carlo_task)
        return ex(fn, calls)

    _same(run_sweep(s, monte_carlo=True, executor=killing), ref)
    assert os.path.exists(marker)
    assert ex.report.rerun_lost_worker == 1 and "re-run after a worker was lost" in ex.report.summary()
    client.wait_for_workers(2, timeout=60)  # the nanny restarts the dead worker


def test_simulate_on_cluster_matches_in_process(client, scenarios_dir, capsys):
    args = [str(scenarios_dir / "smoke.toml"), "--realisations", "5", "--json"]
    assert main(["simulate", *args]) == 0
    local = json.loads(capsys.readouterr().out)
    assert main(["simulate", *args, "--scheduler", client.scheduler.address]) == 0
    remote = json.loads(capsys.readouterr().out)
    assert remote["rms_acceleration_m_s2"] == local["rms_acceleration_m_s2"]
    assert remote["max_creepage"] == local["max_creepage"]
    assert remote["distributed"]["tasks"] == 1
    assert main(["simulate", *args, "--scheduler", client.scheduler.address, "--out", "x.h5", "--resume"]) == 2
    assert "--resume" in capsys.readouterr().err


def _datasets(path):
    import h5py

    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
        welch = {k: f["statistics/welch"].attrs[k] for k in ("count", "segments", "nu")}
    return out, welch


def test_simulate_histories_on_cluster_equal_in_process(client, scenarios_dir, tmp_path, capsys):
    """Parts written by the workers, assembled in realisation order: the in-process run file."""
    from simulator.io.runs import open_run

    smoke = str(scenarios_dir / "smoke.toml")
    local, remote = tmp_path / "local.h5", tmp_path / "remote.h5"
    assert main(["simulate", smoke, "--realisations", "5", "--json", "--out", str(local)]) == 0
    assert main(["simulate", smoke, "--realisations", "5", "--json", "--out", str(remote),
                 "--scheduler", client.scheduler.address]) == 0
    capsys.readouterr()
    # Several parts, completing in any order (2 realisations a task): the same file.
    blocks = tmp_path / "blocks.h5"
    s = load_scenario(smoke).with_overrides({"simulation.realisations": 5})
    ex = sd.dask_executor(client)
    sd.distributed_run_file(s, ex, blocks, store="histories", block=2)
    assert ex.report.tasks == 3
    ref, ref_welch = _datasets(local)
    for path in (remote, blocks):
        assert not os.path.exists(str(path) + ".parts") and not os.path.exists(str(path) + ".partial")
        with open_run(path) as run:
            assert run.complete and run.metadata["store"] == "histories"
        got, got_welch = _datasets(path)
        assert sorted(got) == sorted(ref)
        for name in ("output/frame_acceleration_centre", "output/frame_acceleration_front",
                     "output/frame_acceleration_rear", "input/eta_front",
                     "input/eta_rear", "statistics/mean_square", "statistics/rms", "statistics/standard_error",
                     "statistics/welch/psd_sum", "statistics/welch/psd", "statistics/welch/band_mean_square"):
            assert np.array_equal(got[name], ref[name]), (path, name)
        assert got_welch == ref_welch


def test_nonlinear_hunting_flags_on_cluster_equal_in_process(client, scenarios_dir, tmp_path):
    """Each task detects hunting in its own block; the client folds the flags in at the block's start.

    At 220 km/h (above the Y32's nonlinear critical speed, 195.6 km/h, docs/model.md) some but
    not necessarily all short realisations hunt: the flags and onsets must be the in-process
    ones realisation by realisation, in the JSON summary and in the run file.
    """
    from simulator.io.runs import open_run
    from simulator.workflows.runs import RunOutput, run_planned
    from simulator.engine.plan import plan_from_scenario

    s = load_scenario(str(scenarios_dir / "smoke.toml")).with_overrides({
        "contact.creep_law": "vermeulen-johnson", "contact.flange_contact": True, "speed_km_h": 220.0,
        "simulation.method": "rk4", "simulation.realisations": 5, "simulation.duration_s": 12.0})
    plan = plan_from_scenario(s)
    local, _ = run_planned(plan, output=RunOutput(tmp_path / "local.h5", store="statistics"))
    ref = local.summaries["hunting"]
    assert ref["realisations"] == 5
    ex = sd.dask_executor(client)
    remote = sd.distributed_ensemble(s, ex, block=2)
    assert ex.report.tasks == 3
    # the same flags, episodes and continuations (their cost is a timing: it differs)
    cost = lambda h: {**h, "continuation": {k: v for k, v in h["continuation"].items() if k != "cost_s"}}  # noqa: E731
    assert cost(remote.summaries["hunting"]) == cost(ref)
    assert ref["continuation"]["realisations"] == 5
    sd.distributed_run_file(s, sd.dask_executor(client), tmp_path / "remote.h5", store="statistics", block=2)
    with open_run(tmp_path / "local.h5") as a, open_run(tmp_path / "remote.h5") as b:
        sa, sb = a.statistics, b.statistics
    assert sa["hunting_hunted"].size == 5
    assert np.array_equal(sa["hunting_hunted"], sb["hunting_hunted"])
    assert np.array_equal(sa["hunting_onset_s"], sb["hunting_onset_s"], equal_nan=True)
    assert np.array_equal(sa["hunting_flange_contact_episode"], sb["hunting_flange_contact_episode"])


def test_failed_cluster_run_leaves_a_partial_that_resume_completes(client, scenarios_dir, tmp_path, capsys,
                                                                   monkeypatch):
    """The cluster fails after the first block: OUT.partial keeps it (complete False), and an
    in-process --resume completes the file to exactly the uninterrupted in-process numbers."""
    from simulator.io.runs import RunWriter, open_run

    smoke = str(scenarios_dir / "smoke.toml")
    local, broken = tmp_path / "local.h5", tmp_path / "broken.h5"
    assert main(["simulate", smoke, "--realisations", "6", "--quiet", "--out", str(local)]) == 0
    s = load_scenario(smoke).with_overrides({"simulation.realisations": 6})
    real_add = RunWriter.add_part
    calls = []

    def add_then_fail(self, path):
        if calls:
            raise sd.SchedulerLost("lost the Dask scheduler (simulated)")
        calls.append(path)
        return real_add(self, path)

    monkeypatch.setattr(RunWriter, "add_part", add_then_fail)
    with pytest.raises(InputError, match="simulated"):
        sd.distributed_run_file(s, sd.dask_executor(client), broken, store="histories", block=2)
    monkeypatch.setattr(RunWriter, "add_part", real_add)
    partial = tmp_path / "broken.h5.partial"
    assert partial.exists() and not broken.exists() and not (tmp_path / "broken.h5.parts").exists()
    with open_run(partial, allow_partial=True) as run:
        assert not run.complete and run.completed_realisations == 2
    # the stored block's validity maxima, which --resume starts from (issue 28): the first task's own
    import h5py

    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario

    first = run_ensemble(plan_from_scenario(s), stop=2)
    with h5py.File(partial) as f:
        stored = tuple(f["statistics"].attrs[a] for a in ("max_wheelset_lateral_displacement_m", "max_creepage"))
    assert stored == (first.max_wheelset_displacement, first.max_creepage)
    assert main(["simulate", smoke, "--realisations", "6", "--quiet", "--out", str(broken), "--resume"]) == 0
    capsys.readouterr()
    ref, ref_welch = _datasets(local)
    got, got_welch = _datasets(broken)
    for name in ("output/frame_acceleration_rear", "input/eta_rear", "statistics/mean_square", "statistics/rms",
                 "statistics/welch/psd_sum"):
        assert np.array_equal(got[name], ref[name]), name
    with h5py.File(local) as fa, h5py.File(broken) as fb:
        for a in ("max_wheelset_lateral_displacement_m", "max_creepage"):
            assert fb["statistics"].attrs[a] == fa["statistics"].attrs[a], a


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_unreachable_scheduler_is_one_line(capsys):
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="cannot reach the Dask scheduler"):
        sd.connect(f"tcp://127.0.0.1:{_free_port()}", timeout=2)
    assert main(["simulate", "--scheduler", f"tcp://127.0.0.1:{_free_port()}", "--scheduler-timeout", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "cannot reach the Dask scheduler" in err
    assert time.perf_counter() - t0 < 20


def test_scheduler_that_goes_away_stops_the_client():
    port = _free_port()
    sched = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                              "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        address = f"tcp://127.0.0.1:{port}"
        c = sd.connect(address, timeout=30)
        ex = sd.dask_executor(c, scheduler_timeout=5)
        # No worker: the task waits; the scheduler then dies under the client.
        killer = threading.Timer(1.0, sched.kill)
        killer.start()
        t0 = time.perf_counter()
        with pytest.raises(sd.SchedulerLost, match="lost the Dask scheduler"):
            ex(time.sleep, [(60,)])
        assert time.perf_counter() - t0 < 30
        c.close(timeout=2)
    finally:
        sched.kill()
        sched.wait()



def test_validity_maxima_of_several_tasks_equal_in_process(client, scenarios_dir):
    # Issue 27, defect 5: the largest wheelset displacement and creepage of a distributed run are the
    # largest over every task (the kernels accumulate them over every realisation in process); they were
    # the first task's only. The seed is chosen so that the largest is not in the first task's two
    # realisations (checked here first, else the test could not see the defect).
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario

    base = load_scenario(str(scenarios_dir / "smoke.toml"))
    for seed in range(1, 40):
        s = base.with_overrides({"simulation.realisations": 6, "simulation.seed": seed})
        plan = plan_from_scenario(s)
        first = run_ensemble(plan, stop=2)
        local = run_ensemble(plan)
        if first.max_wheelset_displacement < local.max_wheelset_displacement and \
                first.max_creepage < local.max_creepage:
            break
    else:  # pragma: no cover
        pytest.fail("no seed puts the largest values outside the first task")
    remote = sd.distributed_ensemble(s, sd.dask_executor(client), block=2)
    assert remote.max_wheelset_displacement == local.max_wheelset_displacement
    assert remote.max_creepage == local.max_creepage
    assert remote.warnings == local.warnings


def test_a_comfort_sweep_on_the_cluster_equals_in_process(client):
    # Issue 26: bogie sweep --comfort runs each point's comfort as a pure task: on Dask workers the
    # same numbers as in process, point by point (predicted and simulated).
    from simulator.cli.sweep import _comfort

    s = load_scenario("coach-y32-yaw-damper-sweep").with_overrides(
        {"simulation.realisations": 2, "simulation.duration_s": 10.0})
    import dataclasses

    s = dataclasses.replace(s, sweep={"vehicle.c_yd": [0.0, 250e3]})
    local = _comfort(s, None, None)
    remote = _comfort(s, sd.dask_executor(client), None)
    assert [r["overrides"] for r in local] == [{"vehicle.c_yd": 0.0}, {"vehicle.c_yd": 250e3}]
    assert json.dumps(remote, sort_keys=True) == json.dumps(local, sort_keys=True)
