"""No run lost or corrupted, no input that escapes the one-line contract (issue 15).

One test (or a few) per class of the hostile cases of the issue, numbered as there:
the contract is one line on stderr and exit 2 for bad input, nothing written; an
interrupted or failed run leaves a partial file that --resume completes
bit-identically or refuses in one line; a file that says it is complete is complete;
nothing a file contains makes the program open, run or allocate what the user did not
ask for. docs/reliability.md states the promises and points here.
"""

from __future__ import annotations

import errno
import os
import random
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simulator.cli import main

ROOT = Path(__file__).resolve().parents[1]
SMOKE = str(ROOT / "scenarios" / "smoke.toml")
#: A run long enough to be caught part-way: 1280 realisations x 3 s in blocks of 64 then 128.
LONG = ["--set", "simulation.realisations=1280", "--set", "simulation.duration_s=3", "--float32", "--quiet"]


def cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, fragment=None, status=2):
    lines = err.strip().splitlines()
    assert code == status, (code, err)
    assert len(lines) == 1 and lines[0].startswith("bogie: error:"), err
    assert "Traceback" not in err
    if fragment is not None:
        assert fragment in err, err


def proc(*argv, **kw):
    return subprocess.Popen([sys.executable, "-m", "simulator", *map(str, argv)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def wait_for(path: Path, min_size: int = 0, timeout: float = 120.0, p=None) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if path.exists() and path.stat().st_size >= min_size:
            return
        if p is not None and p.poll() is not None:
            return
        time.sleep(0.002)


def same_datasets(a: Path, b: Path, names=("output/frame_acceleration_rear", "input/eta_front",
                                          "statistics/mean_square", "statistics/rms", "statistics/welch/psd")):
    with h5py.File(a) as fa, h5py.File(b) as fb:
        assert fa.attrs["complete"] and fa.attrs["completed_realisations"] == fb.attrs["realisations"]
        for name in names:
            np.testing.assert_array_equal(fa[name][()], fb[name][()], err_msg=name)


@pytest.fixture(scope="module")
def reference_long(tmp_path_factory):
    """The uninterrupted LONG run, the reference every resumed one must equal bit for bit."""
    out = tmp_path_factory.mktemp("ref") / "ref.h5"
    assert main(["simulate", SMOKE, *LONG, "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("small") / "run.h5"
    assert main(["simulate", SMOKE, "--out", str(out), "--quiet"]) == 0
    return out


# 1. --force on a running run ----------------------------------------------------------------------------

def test_1_force_cannot_take_over_a_running_run(tmp_path):
    out = tmp_path / "r.h5"
    first = proc("simulate", SMOKE, *LONG, "--out", out)
    wait_for(tmp_path / "r.h5.partial", 4e6, p=first)
    assert first.poll() is None, "the first run ended before the second could try"
    first.send_signal(signal.SIGSTOP)  # frozen mid-run, holding its lock, for as long as the test needs
    second = proc("simulate", SMOKE, *LONG, "--out", out, "--force")
    _, err = second.communicate(timeout=120)
    assert second.returncode == 2 and "being written by another bogie process" in err, err
    assert len(err.strip().splitlines()) == 1
    resume = proc("simulate", SMOKE, *LONG, "--out", out, "--resume")
    _, err_r = resume.communicate(timeout=120)
    assert resume.returncode == 2 and "being written" in err_r and "--force does not take over" in err_r
    first.send_signal(signal.SIGCONT)
    _, err1 = first.communicate(timeout=300)
    assert first.returncode == 0, err1
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        main(["validate", str(out)])  # readable and complete; its statistics are its histories'
    assert "the stored statistics agree" in buf.getvalue() and "INTEGRITY" not in buf.getvalue()
    with h5py.File(out) as f:
        assert f.attrs["complete"] and f.attrs["completed_realisations"] == 1280


# 2. A Dask run and a directory it did not create --------------------------------------------------------

def test_2_parts_directory_of_someone_else_is_never_deleted(tmp_path):
    from simulator.errors import InputError
    from simulator.workflows.distributed import PARTS_MARKER, claim_parts_dir

    parts = tmp_path / "r.h5.parts"
    (parts / "x").mkdir(parents=True)
    (parts / "x" / "f").write_text("data")
    with pytest.raises(InputError, match="not made by bogie-hunting"):
        claim_parts_dir(parts)
    assert (parts / "x" / "f").read_text() == "data"
    link = tmp_path / "s.h5.parts"
    link.symlink_to(tmp_path / "x_target", target_is_directory=True)
    (tmp_path / "x_target").mkdir()
    with pytest.raises(InputError, match="not a directory this program made"):
        claim_parts_dir(link)
    assert link.is_symlink() and (tmp_path / "x_target").is_dir()
    ours = tmp_path / "o.h5.parts"
    claim_parts_dir(ours)
    (ours / "leftover").write_text("x")
    claim_parts_dir(ours)  # a failed earlier run of ours: emptied and claimed again
    assert sorted(p.name for p in ours.iterdir()) == [PARTS_MARKER]


def test_2_refusal_comes_before_the_run_file(tmp_path, monkeypatch):
    # distributed_run_file claims the directory before the RunWriter exists: nothing is written.
    from simulator.errors import InputError
    from simulator.scenario import load_scenario
    from simulator.workflows import distributed

    (tmp_path / "r.h5.parts").mkdir()
    with pytest.raises(InputError, match="not made by bogie-hunting"):
        distributed.distributed_run_file(load_scenario(SMOKE), executor=None, out=str(tmp_path / "r.h5"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.h5.parts"]


# 3. Disk full --------------------------------------------------------------------------------------------

def test_3_a_block_the_disk_cannot_take_stops_the_run_resumably(tmp_path, monkeypatch, capsys, reference_long):
    import simulator.io.runs as runs

    out = tmp_path / "r.h5"
    calls = []

    def free(path):  # room for the first block only: the second check finds the disk nearly full
        calls.append(1)
        return float("inf") if len(calls) == 1 else 1e6

    monkeypatch.setattr(runs, "free_bytes", free)
    code, _, err = cli(capsys, "simulate", SMOKE, *LONG, "--out", out)
    one_line_error(code, err, "not enough space for realisations 64..191")
    assert "64 realisations are safe" in err and "--resume" in err
    monkeypatch.undo()
    code, _, err = cli(capsys, "simulate", SMOKE, *LONG, "--out", out, "--resume")
    assert code == 0, err
    same_datasets(out, reference_long)


def test_3_a_failed_write_is_one_line_and_the_partial_resumes_or_is_refused(tmp_path, monkeypatch, capsys,
                                                                             reference_long):
    import simulator.io.runs as runs

    out = tmp_path / "r.h5"
    real = runs._write_chunk
    n = []

    def failing(*a, **k):  # the disk fills in the middle of the second block
        n.append(1)
        if len(n) == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(*a, **k)

    monkeypatch.setattr(runs, "_write_chunk", failing)
    code, _, err = cli(capsys, "simulate", SMOKE, *LONG, "--out", out)
    one_line_error(code, err, "No space left on device")
    assert (tmp_path / "r.h5.partial").exists() and not out.exists()
    monkeypatch.undo()
    code, _, err = cli(capsys, "simulate", SMOKE, *LONG, "--out", out, "--resume")
    if code == 0:
        same_datasets(out, reference_long)
    else:
        one_line_error(code, err, "cannot resume")


def _small_tmpfs(path: Path, size: str = "5m") -> bool:
    path.mkdir()
    if os.geteuid() != 0:
        return False
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    return r.returncode == 0


def test_3_a_real_full_disk(tmp_path, small_run):
    disk = tmp_path / "disk"
    if not _small_tmpfs(disk):
        pytest.skip("no small tmpfs can be mounted here (needs root); the fault injections above cover the writer")
    try:
        # refused before the file exists: the estimate against the free space
        p = proc("simulate", SMOKE, "--store", "all", "--set", "simulation.realisations=64", "--out", disk / "a.h5")
        _, err = p.communicate(timeout=120)
        assert p.returncode == 2 and "free" in err and len(err.strip().splitlines()) == 1, err
        assert not list(disk.iterdir())
        # past the estimate (--allow-large): the block guard stops it, one line, no crash
        p = proc("simulate", SMOKE, "--store", "all", "--set", "simulation.realisations=256", "--duration", "10",
                 "--out", disk / "b.h5", "--allow-large")
        _, err = p.communicate(timeout=300)
        assert p.returncode == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
        # an export that does not fit: one line, no partial left (an export is cheap to redo)
        os.unlink(disk / "b.h5.partial")
        import shutil

        (disk / "fill").write_bytes(b"\0" * int(shutil.disk_usage(disk).free - 64 * 1024))
        p = proc("export", small_run, "--out", disk / "e.h5")
        _, err = p.communicate(timeout=120)
        assert p.returncode == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
        assert not (disk / "e.h5.partial").exists() and not (disk / "e.h5").exists()
        p = proc("track", "--length", "20000", "--out", disk / "t.csv")
        _, err = p.communicate(timeout=120)
        assert p.returncode == 2 and len(err.strip().splitlines()) == 1, err
        assert not (disk / "t.csv.partial").exists()
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)


# 4. Signals at any time: every partial resumes bit-identically or is refused in one line ------------------

@pytest.mark.parametrize("sig, at_bytes", [(signal.SIGINT, 0), (signal.SIGTERM, 0), (signal.SIGINT, 3e6),
                                           (signal.SIGTERM, 6e6), (signal.SIGKILL, 0), (signal.SIGKILL, 5e6)])
def test_4_signal_at_any_time(tmp_path, reference_long, sig, at_bytes):
    out = tmp_path / "r.h5"
    partial = tmp_path / "r.h5.partial"
    p = proc("simulate", SMOKE, *LONG, "--out", out)
    wait_for(partial, at_bytes, p=p)
    if at_bytes == 0:
        time.sleep(random.Random(int(sig) * 7).uniform(0.0, 0.02))  # just after the partial appears
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    if sig == signal.SIGKILL:
        assert p.returncode == -signal.SIGKILL
    elif p.returncode != 0:  # a run that finished before the signal is fine too
        assert p.returncode == {signal.SIGINT: 130, signal.SIGTERM: 143}[sig], err
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    if out.exists():
        same_datasets(out, reference_long)
        return
    if not partial.exists():  # stopped before its layout was whole: nothing is left, nothing to resume
        return
    r = proc("simulate", SMOKE, *LONG, "--out", out, "--resume")
    _, err = r.communicate(timeout=300)
    if r.returncode == 0:
        same_datasets(out, reference_long)
    else:
        assert r.returncode == 2 and len(err.strip().splitlines()) == 1 and "--force" in err, err


def test_4_signals_are_deferred_inside_a_critical_section():
    from simulator import interrupts

    interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts.critical():
                os.kill(os.getpid(), signal.SIGINT)
                done = True  # the section runs to its end
        assert done and interrupts.exit_status() == 130
    finally:
        interrupts.uninstall()
    interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt):  # a signal after the last poll still stops (issue 28)
            with interrupts.polling() as poll:
                os.kill(os.getpid(), signal.SIGTERM)
                assert poll()  # a polling run sees it and stops at its next chunk
        assert interrupts.exit_status() == 143
    finally:
        interrupts.uninstall()


def test_4_a_sweep_s_frequency_pass_stops_on_a_signal():
    # Issue 28: the frequency pass of `bogie sweep` never polled, and the signal, recorded inside the
    # polling section, was dropped at its end: the sweep ran on, printed its table and exited 0. 390
    # points of about 16 ms each (the helper's measurement): SIGINT after the first table line would
    # appear must end the command with 130 and no table.
    p = proc("sweep", ROOT / "scenarios" / "smoke-sweep.toml", "--sweep", "k_x={start=1e6,stop=40e6,step=0.1e6}",
             "--quiet")
    time.sleep(3.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, (p.returncode, err[-500:])
    assert "interrupted" in err and "k_x" not in out


@pytest.mark.parametrize("where", ["contact geometry", "continuation", "serial tasks"])
def test_4_long_loops_poll_for_a_signal(monkeypatch, where):
    # Issue 28: loops of seconds that never polled (inside a polling section a signal only sets a flag):
    # with a signal pending, each stops at its first poll instead of running to its end.
    from simulator import interrupts

    monkeypatch.setattr(interrupts, "_received", [signal.SIGINT])
    with pytest.raises(KeyboardInterrupt):
        if where == "contact geometry":
            from simulator.io.profiles import SHIPPED_RAIL, SHIPPED_WHEEL, read_profile
            from simulator.model.contact_geometry import contact_geometry

            contact_geometry(read_profile(SHIPPED_WHEEL), read_profile(SHIPPED_RAIL),
                             shifts=np.linspace(-1e-3, 1e-3, 5))
        elif where == "continuation":
            from simulator.analysis.hunting import Continuation
            from simulator.engine.plan import plan_from_scenario
            from simulator.scenario import load_scenario

            plan = plan_from_scenario(load_scenario(SMOKE).with_overrides({"contact.creep_law": "vermeulen-johnson",
                                                                           "contact.flange_contact": True}))
            Continuation(plan).sustained(np.zeros((12, 1)))
        else:
            from simulator.analysis.sweep import _serial

            _serial(lambda: None, [(), ()])


# 5. A run file's embedded scenario may not make the program open files -----------------------------------

@pytest.mark.parametrize("target", ["fifo", "/dev/zero", "/etc/passwd"])
def test_5_embedded_scenario_files_are_not_opened(tmp_path, small_run, target):
    import shutil

    run = tmp_path / "run.h5"
    shutil.copy(small_run, run)
    if target == "fifo":
        target = str(tmp_path / "fifo")
        os.mkfifo(target)
    with h5py.File(run, "r+") as f:
        text = f.attrs["scenario"]
        text = text.decode() if isinstance(text, bytes) else text
        edited = text.replace('psd = "ore-alignment"', 'psd = "measured"').replace('\nfile = ""', f'\nfile = "{target}"')
        assert edited.count(target) == 1 and 'psd = "measured"' in edited
        f.attrs["scenario"] = edited
    def at_most_4_gb():  # a regression that reads /dev/zero must not take the machine with it
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))

    p = proc("validate", run, preexec_fn=at_most_4_gb)
    _, err = p.communicate(timeout=60)  # a FIFO opened would hang here; /dev/zero would eat memory
    # Not opened: it fails (its statistics are a spectral track's, not a measured one's) or is refused,
    # in one line, without hanging on the FIFO or running out of memory on /dev/zero.
    assert p.returncode in (1, 2), err
    assert "out of memory" not in err and "Traceback" not in err, err
    if p.returncode == 2:
        assert len(err.strip().splitlines()) == 1 and "not opened" in err, err


def test_5_the_reader_of_measured_profiles_is_never_called(tmp_path, small_run, monkeypatch, capsys):
    import shutil

    import simulator.io.measured as measured
    import simulator.io.psd_table as psd_table

    def opened(*a, **k):
        raise AssertionError(f"a file named by a run file's scenario was opened: {a}")

    monkeypatch.setattr(measured, "read_measured", opened)
    monkeypatch.setattr(psd_table, "read_psd_table", opened)
    for psd, key in (("measured", "file"), ("tabulated", "psd_file")):
        run = tmp_path / f"{psd}.h5"
        shutil.copy(small_run, run)
        with h5py.File(run, "r+") as f:
            text = f.attrs["scenario"]
            text = text.decode() if isinstance(text, bytes) else text
            f.attrs["scenario"] = text.replace('psd = "ore-alignment"', f'psd = "{psd}"').replace(
                f'\n{key} = ""', f'\n{key} = "/etc/passwd"')
        code, _, err = cli(capsys, "validate", run)
        assert code in (1, 2) and "Traceback" not in err, err


# 6. A resource estimate before any large allocation or file -----------------------------------------------

@pytest.mark.parametrize("argv, fragment", [
    (["--realisations", "1000000000"], "realisation-steps"),
    (["--dt", "1e-12"], "realisation-steps"),
    (["--duration", "1e12"], "realisation-steps"),
    (["--duration", "1e7"], "of memory"),
])
def test_6_runs_beyond_the_limits_are_refused_before_anything(tmp_path, capsys, argv, fragment):
    t0 = time.perf_counter()
    code, _, err = cli(capsys, "simulate", SMOKE, *argv, "--out", tmp_path / "r.h5")
    one_line_error(code, err, fragment)
    assert "--allow-large" in err and not list(tmp_path.iterdir())
    assert time.perf_counter() - t0 < 30  # refused, not attempted (a generous bound on a shared machine)


def test_6_allow_large_lifts_the_limit(capsys, monkeypatch):
    from simulator.engine import resources

    monkeypatch.setattr(resources, "WORK_LIMIT_STEPS", 10.0)
    code, _, err = cli(capsys, "simulate", SMOKE, "--quiet")
    one_line_error(code, err, "realisation-steps")
    code, _, err = cli(capsys, "simulate", SMOKE, "--quiet", "--allow-large")
    assert code == 0, err


def test_6_memory_and_disk_checks():
    from simulator.engine import resources
    from simulator.errors import InputError

    est = resources.run_memory_bytes(1000, 5, 64, 10**6)
    assert est == pytest.approx(250e6 + 1000 * 5 * 64 + 64 * 10**6 * 24)
    with pytest.raises(InputError, match="more than the 1 GB available"):
        resources.check_memory(2e9, "the run", available=1e9)
    resources.check_memory(2e9, "the run", available=1e9, allow_large=True)
    with pytest.raises(InputError, match="free"):
        resources.check_disk(1e18, ROOT / "x.h5")


def test_6_export_decimation_beyond_the_record(capsys, tmp_path, small_run):
    code, _, err = cli(capsys, "export", small_run, "--decimate", "1000000000", "--out", tmp_path / "e.csv")
    one_line_error(code, err, "--decimate 1000000000 exceeds")
    assert not list(tmp_path.iterdir())


# 7. Parsing with bounded depth; hypothesis-generated scenarios and command lines ---------------------------

@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(depth=st.integers(33, 100_000), where=st.sampled_from(["file", "set"]))
def test_7_deep_nesting_is_one_line(tmp_path, capsys, depth, where):
    value = "[" * depth + "1" + "]" * depth
    if where == "file":
        path = tmp_path / "deep.toml"
        path.write_text(f"x = {value}\n")
        code, _, err = cli(capsys, "critical-speed", path)
    else:
        code, _, err = cli(capsys, "critical-speed", "--set", f"k_x={value}")
    one_line_error(code, err, "nest")


def test_7_deep_nesting_in_a_run_file_attribute(tmp_path, small_run, capsys):
    import shutil

    run = tmp_path / "run.h5"
    shutil.copy(small_run, run)
    with h5py.File(run, "r+") as f:
        f.attrs["scenario"] = "x = " + "[" * 100_000 + "]" * 100_000
    code, _, err = cli(capsys, "validate", run)
    one_line_error(code, err, "nest")


KEYS = ["speed_km_h", "[vehicle]", "k_x", "m_b", "[track]", "psd", "level", "[simulation]", "realisations",
        "duration_s", "dt_s", "[contact]", "creep_law", "[vehicel]", "[[x]]", "x.y"]
VALUES = ["1", "-1", "0", "1e300", "-1e-300", "nan", "inf", '"high"', '"x"', "true", "[1, 2]", "{a = 1}", "'''",
          "[[1]]", '"\\u0000"', "1979-05-27", ""]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(lines=st.lists(st.tuples(st.sampled_from(KEYS), st.sampled_from(VALUES)), max_size=6))
def test_7_generated_scenario_files(tmp_path, capsys, lines):
    text = "\n".join(k if k.startswith("[") else f"{k} = {v}" for k, v in lines)
    path = tmp_path / "s.toml"
    path.write_text(text)
    code, _, err = cli(capsys, "critical-speed", path, "--json")
    assert code in (0, 2), err
    if code == 2:
        one_line_error(code, err)
    else:
        assert not err.strip() or "Traceback" not in err


TOKENS = ["--speed", "200", "-5", "1e400", "nan", "--level", "high", "bogus", "--set", "k_x=1e7", "k_x=",
          "=3", "track.level=x", "--convention", "one-sided", "--json", "--outputs", "all", "nope", "--psd",
          "tabulated", "measured", "--debugx", "\x00", "é", ""]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(argv=st.lists(st.sampled_from(TOKENS), max_size=6), command=st.sampled_from(["predict", "critical-speed",
                                                                                   "modes"]))
def test_7_generated_command_lines(capsys, command, argv):
    code, _, err = cli(capsys, command, *argv)
    assert code in (0, 2), err
    if code == 2:
        one_line_error(code, err)


# 8. validate checks the file against itself and its histories ---------------------------------------------

def _edited(tmp_path, small_run, edit) -> Path:
    import shutil

    run = tmp_path / "edited.h5"
    shutil.copy(small_run, run)
    with h5py.File(run, "r+") as f:
        edit(f)
    return run


def _scale_histories(f, factor=1.1):
    for name in ("frame_acceleration_centre", "frame_acceleration_front", "frame_acceleration_rear"):
        f["output/" + name][...] = f["output/" + name][()] * factor


def test_8_an_unchanged_file_passes(capsys, small_run):
    code, out, _ = cli(capsys, "validate", small_run)
    assert code == 0 and "the stored statistics agree" in out


def test_8_an_unchanged_float32_file_passes(capsys, tmp_path):
    # The stored r.m.s. and SE were derived again from the mean squares recomputed from the float32
    # histories, which differ from the engine's float64 sums by ~1e-8 relative: beyond the derivation's
    # 1e-9, an unchanged --float32 file "was changed after it was written" (5.9e-9 measured on the smoke
    # run with --store all). They are derived from the stored mean squares, which are themselves
    # compared with the histories' at float32's 1e-6 (recompute.REL_TOLERANCE).
    out = tmp_path / "f32.h5"
    assert main(["simulate", SMOKE, "--store", "all", "--float32", "--quiet", "--out", str(out)]) == 0
    capsys.readouterr()
    code, out_text, err = cli(capsys, "validate", out)
    assert code == 0 and "the stored statistics agree" in out_text, out_text + err


def test_8_changed_histories_under_intact_statistics_fail(capsys, tmp_path, small_run):
    run = _edited(tmp_path, small_run, _scale_histories)
    code, out, _ = cli(capsys, "validate", run)
    assert code == 1 and "INTEGRITY" in out and "differs from its recomputation" in out


def test_8_without_statistics_the_histories_are_validated(capsys, tmp_path, small_run):
    run = _edited(tmp_path, small_run, lambda f: f.__delitem__("statistics"))
    code, out, _ = cli(capsys, "validate", run)
    assert code == 0 and "no statistics group" in out  # the histories are right: it passes
    run = _edited(tmp_path, small_run, lambda f: (f.__delitem__("statistics"), _scale_histories(f)))
    code, out, _ = cli(capsys, "validate", run)
    assert code == 1 and "FAILED" in out  # 10 % too much r.m.s. against the expectation


@pytest.mark.parametrize("edit, fragment", [
    (lambda f: f.attrs.__setitem__("speed_m_s", 60.0), "speed_m_s = 60.0"),
    (lambda f: f.attrs.__setitem__("scenario", f.attrs["scenario"].replace("realisations = 4",
                                                                           "realisations = 1000")),
     "realisations = 4, but the run's own scenario gives 1000"),
    (lambda f: f.attrs.__setitem__("realisations", 1000), "contradicts itself"),
    (lambda f: f.attrs.__setitem__("dt_s", 0.0), "dt_s = 0.0"),
    # tracebacks before (issue 28): the recomputation divided by them, or read the strings as numbers
    (lambda f: f["statistics/welch"].attrs.__setitem__("nperseg", 0), "statistics/welch nperseg = 0 is not an integer >= 2"),
    (lambda f: f["statistics/welch"].attrs.__setitem__("nperseg", "abc"), "nperseg = 'abc' is not an integer"),
    (lambda f: f["statistics/welch"].attrs.__setitem__("decimation", 0), "decimation = 0 is not an integer >= 1"),
    (lambda f: f["statistics/welch"].attrs.__setitem__("decimation", 2.5), "decimation = 2.5 is not an integer"),
    (lambda f: (f["output"].__delitem__("frame_acceleration_rear"), f["output"].create_dataset(
        "frame_acceleration_rear", data=np.full(f["output/frame_acceleration_front"].shape, b"x", dtype="S1"))),
     "output/frame_acceleration_rear holds |S1 values, not floating-point numbers"),
])
def test_8_edited_attributes_are_refused(capsys, tmp_path, small_run, edit, fragment):
    run = _edited(tmp_path, small_run, edit)
    code, _, err = cli(capsys, "validate", run)
    one_line_error(code, err, fragment)


@pytest.mark.parametrize("edit, fragment", [
    # issue 28: each of these turned the recomputation off while the histories were x1.5 (or were
    # simply not compared); now the attribute is checked against the data, each with the histories x1.5
    (lambda f: f.attrs.__setitem__("store", "statistics"), "that its attributes (format_version 4, store 'statistics') do not name"),
    (lambda f: f.attrs.__setitem__("format_version", 1), "that its attributes (format_version 1, store 'histories') do not name"),
    (lambda f: f.attrs.__setitem__("export_of", "other.h5"), "export_of is set, but not export_selection"),
])
def test_8_an_attribute_that_decides_what_is_checked_is_checked(capsys, tmp_path, small_run, edit, fragment):
    run = _edited(tmp_path, small_run, lambda f: (_scale_histories(f, 1.5), edit(f)))
    code, _, err = cli(capsys, "validate", run)
    one_line_error(code, err, fragment)


def _set_last_samples(name, value):
    def edit(f):
        d = f[name]
        d[:, -1] = value if value is not None else 1000.0 * d[:, -1]
    return edit


@pytest.mark.parametrize("name", ["input/eta_front", "input/eta_rear", "output/frame_acceleration_rear"])
@pytest.mark.parametrize("value", [None, np.nan, 0.0], ids=["x1000", "nan", "zero"])
def test_8_every_stored_sample_is_checked(capsys, tmp_path, small_run, name, value):
    # Issue 28: the last sample of an input lies after the last Welch segment, where nothing compared it
    # (x1000, NaN or zeros there passed). Format 4 stores every history's whole-record mean square, and
    # validate recomputes it: one changed sample of one realisation changes its channel's mean square by
    # far more than the 1e-9 relative the float64 histories' rounding allows (recompute.REL_TOLERANCE).
    run = _edited(tmp_path, small_run, _set_last_samples(name, value))
    code, out, err = cli(capsys, "validate", run)
    assert code == 1 and "INTEGRITY: statistics/history_mean_square" in out and f"({name}, realisation" in out, \
        out + err


@pytest.fixture(scope="module")
def filter_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("filter") / "run.h5"
    assert main(["simulate", SMOKE, "--set", "track.method=filter", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.mark.parametrize("name", ["output/frame_acceleration_rear", "input/eta_front"])
def test_8_every_stored_sample_of_a_filter_track_run_is_checked(capsys, tmp_path, filter_run, name):
    # Issue 28: a filter track's band statistic is the Welch band integral, so an output sample after the
    # last Welch segment was compared by nothing either; the whole-record mean square sees it.
    code, out, _ = cli(capsys, "validate", filter_run)
    assert "the stored statistics agree" in out, out
    run = _edited(tmp_path, filter_run, _set_last_samples(name, None))
    code, out, _ = cli(capsys, "validate", run)
    assert code == 1 and "INTEGRITY: statistics/history_mean_square" in out and f"({name}, realisation" in out, out


@pytest.mark.parametrize("edit, fragment", [
    (lambda f: f["statistics"].__delitem__("history_mean_square"), "history_mean_square is missing"),
    (lambda f: f["statistics/history"].__setitem__(0, "output/frame_acceleration_rear"),
     "does not name the same histories"),
])
def test_8_a_format_4_file_without_its_whole_record_check_is_refused(capsys, tmp_path, small_run, edit, fragment):
    run = _edited(tmp_path, small_run, edit)
    code, _, err = cli(capsys, "validate", run)
    one_line_error(code, err, fragment)


@pytest.mark.parametrize("key", ["rms", "standard_error", "expected", "predicted"])
def test_8_a_stored_figure_is_derived_again(capsys, tmp_path, small_run, key):
    # statistics/rms or predicted x2 still "agreed" (issue 28): nothing compared them
    run = _edited(tmp_path, small_run, lambda f: f["statistics/" + key].__setitem__(
        Ellipsis, 2 * f["statistics/" + key][()]))
    code, out, _ = cli(capsys, "validate", run)
    assert code == 1 and f"INTEGRITY: statistics/{key} differs from its derivation" in out


def test_8_an_export_of_the_whole_run_is_recomputed_and_a_selection_is_checked(capsys, tmp_path, small_run):
    whole, part = tmp_path / "whole.h5", tmp_path / "part.h5"
    assert main(["export", str(small_run), "--out", str(whole)]) == 0
    assert main(["export", str(small_run), "--realisations", "0:2", "--out", str(part)]) == 0
    capsys.readouterr()
    code, out, _ = cli(capsys, "validate", whole)
    assert code == 0 and "recomputed from the stored histories; the stored statistics agree" in out
    code, out, _ = cli(capsys, "validate", part)
    assert code == 0 and "as stored (an export" in out
    with h5py.File(whole, "r+") as f:  # the whole export's histories changed: seen
        _scale_histories(f, 1.5)
    code, out, _ = cli(capsys, "validate", whole)
    assert code == 1 and "INTEGRITY" in out
    with h5py.File(part, "r+") as f:  # a selection claiming another step
        f.attrs["export_decimate"] = 3
    code, _, err = cli(capsys, "validate", part)
    one_line_error(code, err, "is not export_decimate x the source run's step")


# 9. One line instead of a traceback ----------------------------------------------------------------------

def test_9_output_paths(capsys, tmp_path):
    (tmp_path / "adir.csv").mkdir()
    (tmp_path / "file.png").write_text("x")
    cases = [
        (["predict", "--out", tmp_path / "adir.csv"], "is a directory"),
        (["predict", "--out", tmp_path / "missing" / "p.csv"], "does not exist"),
        (["track", "--out", tmp_path / "adir.csv" / "x.d" / "t.csv"], "does not exist"),
        (["figures", "--out", tmp_path / "file.png"], "is not a directory"),
        (["validate", SMOKE, "--report", tmp_path / "file.png"], "is not a directory"),
    ]
    (tmp_path / "r.h5").mkdir()
    cases.append((["simulate", SMOKE, "--out", tmp_path / "r.h5", "--force"], "is a directory"))
    for argv, fragment in cases:
        code, _, err = cli(capsys, *argv)
        one_line_error(code, err, fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir.csv", "file.png", "r.h5"]
    assert not list((tmp_path / "r.h5").iterdir())


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_9_read_only_directory(capsys, tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        code, _, err = cli(capsys, "predict", "--out", ro / "p.csv")
        one_line_error(code, err, "not writable")
    finally:
        ro.chmod(stat.S_IRWXU)


@pytest.mark.parametrize("override, fragment", [("k_y=1e300", "vehicle.k_y = 1e+300 is out of range"), ("m_b=1e-300", "vehicle.m_b = 1e-300 is out of range")])
def test_9_absurd_parameters(capsys, override, fragment):
    code, _, err = cli(capsys, "simulate", SMOKE, "--set", override)
    one_line_error(code, err, fragment)  # one line: no RuntimeWarning, no LinAlgError


def test_9_closed_pipe_is_a_normal_end():
    r = subprocess.run(f"{sys.executable} -m simulator modes | head -1", shell=True, cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.stdout.startswith("modes at") and r.stderr == "", r.stderr


# 10. Wrong or misleading answers -------------------------------------------------------------------------

def test_10_misleading_messages(capsys, tmp_path, small_run):
    import shutil

    code, _, err = cli(capsys, "simulate", SMOKE, "--out", tmp_path / "missing" / "r.h5")
    one_line_error(code, err, "does not exist")
    shutil.copy(small_run, tmp_path / "r.h5.partial")
    code, _, err = cli(capsys, "validate", tmp_path / "r.h5.partial")
    one_line_error(code, err, "partial")
    bad = tmp_path / "bad.toml"
    bad.write_text('speed_km_h = 200\n\n[vehicel]\nk_x = 1\n')
    code, _, err = cli(capsys, "critical-speed", bad)
    one_line_error(code, err, "line 3")
    (tmp_path / "p.csv").write_text("x")
    code, _, err = cli(capsys, "predict", "--out", tmp_path / "p.csv")
    one_line_error(code, err, "--force")
    assert cli(capsys, "predict", "--out", tmp_path / "p.csv", "--force")[0] == 0


def test_10_newline_in_an_attribute_stays_in_its_comment_line(capsys, tmp_path, small_run):
    run = _edited(tmp_path, small_run, lambda f: f.attrs.__setitem__("method", "rk4\ntime_s,fake"))
    code, _, err = cli(capsys, "export", run, "--out", tmp_path / "e.csv")
    assert code == 0, err
    lines = (tmp_path / "e.csv").read_text().splitlines()
    header = [ln for ln in lines if not ln.startswith("#")][0]
    assert header.startswith("time_s,") and "fake" not in header
    assert not any(ln.startswith("time_s,fake") for ln in lines)


def test_10_resume_with_another_precision_is_refused(capsys, tmp_path, monkeypatch):
    import simulator.io.runs as runs

    out = tmp_path / "r.h5"
    monkeypatch.setattr(runs, "free_bytes", lambda p: 0.0)  # stop before the first block: a float32 partial
    code, _, err = cli(capsys, "simulate", SMOKE, "--float32", "--quiet", "--out", out)
    one_line_error(code, err, "not enough space")
    monkeypatch.undo()
    code, _, err = cli(capsys, "simulate", SMOKE, "--quiet", "--out", out, "--resume")
    one_line_error(code, err, "resume with --float32")


def test_10_unreachable_scheduler_leaves_nothing(capsys, tmp_path, monkeypatch):
    from simulator.cli import distributed_options

    def unreachable(*a, **k):
        from simulator.errors import InputError

        raise InputError("cannot reach the Dask scheduler at tcp://127.0.0.1:1 within 20 s (OSError)")

    monkeypatch.setattr(distributed_options, "executor_from_args", unreachable)
    out = tmp_path / "s.h5"
    code, _, err = cli(capsys, "sweep", ROOT / "scenarios" / "smoke-sweep.toml", "--monte-carlo", "--scheduler",
                       "tcp://127.0.0.1:1", "--out", out)
    one_line_error(code, err, "cannot reach")
    assert not list(tmp_path.iterdir())


# Found in review ------------------------------------------------------------------------------------------

def test_validate_reads_older_files_and_exports_as_they_were_written(capsys, tmp_path, small_run):
    # A format-1 file (its own Welch settings) is recomputed with them; an export (a selection whose
    # scenario describes the source run) is validated as stored, not refused as "edited".
    code, out, err = cli(capsys, "validate", ROOT / "tests" / "data" / "run_v1.h5")
    assert code == 0 and "the stored statistics agree" in out, err
    ex = tmp_path / "ex.h5"
    assert main(["export", str(small_run), "--realisations", "0:2", "--time", "1:3", "--decimate", "2",
                 "--out", str(ex)]) == 0
    capsys.readouterr()
    code, out, err = cli(capsys, "validate", ex)
    assert code == 0 and "an export" in out, err


def test_signal_state_does_not_outlive_the_command():
    import threading

    from simulator import interrupts

    interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt):  # raised at the end of the polling section (issue 28)
            with interrupts.polling():  # a run polling: the signal is recorded, not raised
                os.kill(os.getpid(), signal.SIGTERM)
                assert interrupts.requested()
        assert interrupts.requested()
    finally:
        interrupts.uninstall()
    assert not interrupts.requested()  # a later call in the same process starts clean
    with interrupts.critical():
        pass  # nothing installed, nothing pending: no KeyboardInterrupt
    before = signal.getsignal(signal.SIGINT)
    t = threading.Thread(target=lambda: (interrupts.install(), interrupts.uninstall()))
    t.start()
    t.join()
    assert signal.getsignal(signal.SIGINT) is before  # a worker thread touches nothing


def test_2_a_refused_distributed_run_leaves_no_parts_directory(tmp_path):
    from simulator.errors import InputError
    from simulator.scenario import load_scenario
    from simulator.workflows import distributed

    (tmp_path / "r.h5").write_text("x")  # exists, no --force: the writer refuses
    with pytest.raises(InputError, match="exists"):
        distributed.distributed_run_file(load_scenario(SMOKE), executor=None, out=str(tmp_path / "r.h5"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.h5"]


def test_4_a_resumed_run_s_validity_maxima_cover_every_realisation(tmp_path):
    # Issue 28 ("results that depend on how the run was made"): the largest wheelset displacement and
    # creepage of a --resume'd run, and the warnings made from them, covered only the resumed rows. The
    # expected numbers are an uninterrupted run's, bit for bit; the seed puts the largest values in the
    # stored first block (checked first: the resumed rows alone have smaller ones, else the test could
    # not see the defect).
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario
    from simulator.workflows.runs import RunOutput, run_planned

    plan = plan_from_scenario(load_scenario(SMOKE).with_overrides({"simulation.realisations": 96,
                                                                   "simulation.seed": 1}))
    ref, out = tmp_path / "ref.h5", tmp_path / "run.h5"
    full, _ = run_planned(plan, RunOutput(str(ref), "statistics"))
    rest = run_ensemble(plan, start=64)  # the rows a resume after the first block (64) recomputes
    assert rest.max_wheelset_displacement < full.max_wheelset_displacement
    assert rest.max_creepage < full.max_creepage
    from simulator.io.runs import RunWriter

    stored = []
    end_block = RunWriter.end_block

    def count_blocks(self, block):
        end_block(self, block)
        stored.append(block.realisations)

    with pytest.MonkeyPatch.context() as mp:  # the next poll after the first block is stored stops the run
        mp.setattr(RunWriter, "end_block", count_blocks)
        with pytest.raises(KeyboardInterrupt):
            run_planned(plan, RunOutput(str(out), "statistics"), interrupted=lambda: bool(stored))
    with h5py.File(f"{out}.partial") as f:
        assert f.attrs["completed_realisations"] == 64
    resumed, _ = run_planned(plan, RunOutput(str(out), "statistics", resume=True))
    assert (resumed.max_wheelset_displacement, resumed.max_creepage) == \
        (full.max_wheelset_displacement, full.max_creepage)
    assert resumed.warnings == full.warnings
    with h5py.File(ref) as a, h5py.File(out) as b:
        for attr in ("max_wheelset_lateral_displacement_m", "max_creepage"):  # docs/file-format.md
            assert b["statistics"].attrs[attr] == a["statistics"].attrs[attr], attr
