"""Ensembles and sweeps on a Dask ``distributed`` cluster (optional: ``bogie-hunting[distributed]``).

The in-process engine stays the default; this module is imported only when
``--scheduler`` or ``--local-cluster`` is given, and imports dask only inside
its functions (``import simulator`` and ``bogie --help`` never load dask).

Work is split into tasks of (parameter point, block of realisations). Every
task is a pure function of plain data -- the scenario TOML text, the point's
overrides, a realisation range (whose child seeds follow from the root seed)
and the track period -- so the results are identical, bit for bit, to an
in-process run however the tasks are spread (:func:`simulator.analysis.sweep.monte_carlo_task`,
:func:`ensemble_task`). Results are keyed by task index (point, block): a task
re-run after a worker died replaces nothing and is counted once.

Faults
------
* A worker that dies mid-task: the scheduler re-runs its tasks on another worker
  (``distributed.scheduler.allowed-failures``, default 3, for lost workers;
  ``retries=`` for exceptions). :attr:`DaskExecutor.report` counts the re-runs.
* A scheduler that goes away: the client gives up after ``scheduler_timeout``
  seconds and :class:`SchedulerLost` (an :class:`~simulator.errors.InputError`:
  one line, exit status 2) is raised instead of hanging.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import shutil
import time
import uuid
from typing import Any, Callable, Iterator

import numpy as np

from simulator import interrupts
from simulator.errors import InputError

#: Re-submissions of a task that raised (lost workers are governed by
#: ``distributed.scheduler.allowed-failures``).
DEFAULT_RETRIES = 3
#: Seconds to reach a scheduler, and to wait for a lost one to come back.
CONNECT_TIMEOUT_S = 20.0
SCHEDULER_TIMEOUT_S = 30.0
#: numba threads per worker process of :func:`start_local_cluster` (one task per
#: worker process, one core per task).
WORKER_NUMBA_THREADS = 1
#: Seconds between the client's polls for a signal while it waits for its tasks.
WAIT_POLL_S = 0.5


class SchedulerLost(InputError):
    """The Dask scheduler went away (or could not be reached): one line, exit status 2."""


def _distributed():
    try:
        import distributed
    except ImportError:  # pragma: no cover - the extra is installed in CI
        raise InputError("--scheduler / --local-cluster need Dask's distributed scheduler: "
                         "pip install 'bogie-hunting[distributed]'") from None
    return distributed


# --------------------------------------------------------------------------- cluster / client


BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def start_local_cluster(n_workers: int, *, numba_threads: int = WORKER_NUMBA_THREADS, blas_threads: int | None = None,
                        quiet: bool = True):
    """A :class:`distributed.LocalCluster` of ``n_workers`` single-threaded worker processes.

    Loopback only (host 127.0.0.1), no dashboard; every worker runs its numba
    kernels on ``numba_threads`` threads (``NUMBA_NUM_THREADS``). BLAS threads
    are inherited from this process unless ``blas_threads`` is given: the
    steady-state initial condition is a BLAS product whose rounding depends on
    the BLAS thread count, so workers with the client's BLAS setting give the
    in-process numbers bit for bit.
    """
    import logging

    if isinstance(n_workers, bool) or not isinstance(n_workers, int) or n_workers < 1:
        raise InputError(f"--local-cluster {n_workers!r} must be an integer >= 1 (worker processes)")
    distributed = _distributed()
    env = {"NUMBA_NUM_THREADS": str(int(numba_threads))}
    if blas_threads is not None:
        env.update({k: str(int(blas_threads)) for k in BLAS_THREAD_VARIABLES})
    try:
        return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=None, env=env,
                                        # no dashboard; the health routes on a free loopback port
                                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                                        silence_logs=logging.ERROR if quiet else logging.WARNING)
    except Exception as exc:  # noqa: BLE001 - one line for the user
        raise InputError(f"could not start a local Dask cluster of {n_workers} workers: {exc}") from None


def connect(address, timeout: float = CONNECT_TIMEOUT_S):
    """A :class:`distributed.Client` of the scheduler at ``address`` (``tcp://HOST:PORT``) or of a cluster.

    Raises
    ------
    SchedulerLost
        Nothing answered at ``address`` within ``timeout`` seconds.
    """
    distributed = _distributed()
    if isinstance(address, str):
        if "://" not in address:
            raise InputError(f"--scheduler {address!r}: expected tcp://HOST:PORT (the address `dask scheduler` "
                             "prints)")
        where = address
    else:
        where = getattr(address, "scheduler_address", "the local cluster")
    try:
        return distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise SchedulerLost(f"cannot reach the Dask scheduler at {where} within {timeout:g} s "
                            f"({type(exc).__name__})") from None


def _warm_up() -> float:
    """Compile (or load from the numba cache) the kernels of both integrators; seconds taken."""
    t0 = time.perf_counter()
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario

    for method in ("rk4", "exact"):
        s = load_scenario(None).with_overrides({"simulation.method": method, "simulation.duration_s": 0.5,
                                                "simulation.warm_up_s": 0.1, "simulation.realisations": 1})
        run_ensemble(plan_from_scenario(s), threads=1)
    return time.perf_counter() - t0


def warm_workers(client, timeout: float | None = None) -> dict[str, float]:
    """Run :func:`_warm_up` once on every worker (as a task, so heartbeats go on); {worker: seconds}.

    The kernels are ``cache=True``: with the numba cache on a shared disk
    (``NUMBA_CACHE_DIR``, or the package's ``__pycache__`` on one machine) a
    worker loads them in a few seconds instead of compiling them (10-20 s).
    """
    workers = list(client.scheduler_info(n_workers=-1)["workers"]) if _takes_n_workers(client) \
        else list(client.scheduler_info()["workers"])
    futures = {w: client.submit(_warm_up, key=f"bogie-warm-up-{uuid.uuid4().hex[:8]}", workers=[w],
                                allow_other_workers=False, pure=False) for w in workers}
    out = {}
    for w, f in futures.items():
        try:
            out[w] = f.result(timeout=timeout)
        except Exception:  # a worker that fails to warm up still compiles on its first task
            out[w] = math.nan
    return out


def _takes_n_workers(client) -> bool:
    import inspect

    try:
        return "n_workers" in inspect.signature(client.scheduler_info).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return False


# --------------------------------------------------------------------------- executor


def _timed(fn: Callable, args: tuple):
    """Run ``fn(*args)`` on a worker: (result, compute seconds, worker pid)."""
    t0 = time.perf_counter()
    value = fn(*args)
    return value, time.perf_counter() - t0, os.getpid()


def _task_attempts(keys, retries: int, dask_scheduler=None) -> tuple[int, int]:
    """On the scheduler: (tasks re-run after a lost worker, tasks re-submitted after an exception)."""
    lost = failed = 0
    for k in keys:
        ts = dask_scheduler.tasks.get(k)
        if ts is None:
            continue
        if getattr(ts, "suspicious", 0):
            lost += 1
        if ts.retries is not None and ts.retries < retries:
            failed += 1
    return lost, failed


@dataclasses.dataclass
class ExecutionReport:
    """What a :class:`DaskExecutor` did (for the output and the files)."""

    tasks: int = 0
    rerun_lost_worker: int = 0
    rerun_after_error: int = 0
    compute_s: float = 0.0
    wall_s: float = 0.0
    worker_pids: set = dataclasses.field(default_factory=set)
    workers: int = 0

    @property
    def rerun(self) -> int:
        return self.rerun_lost_worker + self.rerun_after_error

    def summary(self) -> str:
        """One line for the table / the file."""
        line = (f"distributed: {self.tasks} task{'s' * (self.tasks != 1)} on {self.workers} "
                f"worker{'s' * (self.workers != 1)} ({len(self.worker_pids)} worker "
                f"process{'es' * (len(self.worker_pids) != 1)} ran tasks)")
        if 0 < self.tasks < self.workers:  # (16 realisations make one task: nothing ran in parallel, issue 28)
            idle = self.workers - self.tasks
            line += (f"; fewer tasks than workers, so {idle} worker{'s' * (idle != 1)} had nothing to do"
                     + (" and nothing ran in parallel" if self.tasks == 1 else "")
                     + " (a task is a block of realisations: more realisations make more tasks)")
        if self.rerun:
            line += (f"; {self.rerun_lost_worker} task(s) re-run after a worker was lost, "
                     f"{self.rerun_after_error} after an error -- results are keyed by (point, block): "
                     "no realisation lost or counted twice")
        return line

    def as_dict(self) -> dict:
        return {"tasks": self.tasks, "workers": self.workers, "worker_processes": len(self.worker_pids),
                "rerun_after_lost_worker": self.rerun_lost_worker, "rerun_after_error": self.rerun_after_error,
                "task_compute_s": self.compute_s, "wall_s": self.wall_s}


class DaskExecutor:
    """``executor(fn, list_of_arg_tuples) -> list_of_results`` on a Dask cluster (for ``run_sweep``).

    Every call is submitted at once and gathered as the tasks finish (with
    ``progress(done, total)`` after each); results come back in the order of
    the calls. :meth:`as_completed` yields ``(index, result)`` in completion
    order instead (for writers that stream).

    Parameters
    ----------
    client : distributed.Client
    retries : int
        Re-submissions of a task that raised.
    progress : callable, optional
        ``progress(done, total)`` over the tasks of one call.
    scheduler_timeout : float
        Seconds without the scheduler before :class:`SchedulerLost` is raised.
    """

    def __init__(self, client, *, retries: int = DEFAULT_RETRIES, progress: Callable[[int, int], None] | None = None,
                 scheduler_timeout: float = SCHEDULER_TIMEOUT_S):
        self.client = client
        self.retries = int(retries)
        self.progress = progress
        self.scheduler_timeout = float(scheduler_timeout)
        self.report = ExecutionReport()
        self._batch = 0

    @property
    def address(self) -> str:
        return str(getattr(self.client, "scheduler", None) and self.client.scheduler.address)

    def _lost(self, why: str) -> SchedulerLost:
        return SchedulerLost(f"lost the Dask scheduler at {self.address} ({why}); "
                             f"{self.report.tasks} tasks had finished")

    def __call__(self, fn: Callable, calls: list[tuple]) -> list:
        out: list = [None] * len(calls)
        for i, value in self.as_completed(fn, calls):
            out[i] = value
        return out

    def as_completed(self, fn: Callable, calls: list[tuple]) -> Iterator[tuple[int, Any]]:
        """Submit every call; yield ``(index, result)`` as each finishes (each index exactly once)."""
        distributed = _distributed()
        from concurrent.futures import CancelledError

        calls = [tuple(c) for c in calls]
        if not calls:
            return
        if self.client.status not in ("running", "newly-created"):
            raise self._lost(f"client {self.client.status}")
        self._batch += 1
        token = uuid.uuid4().hex[:8]
        name = getattr(fn, "__name__", "task")
        t0 = time.perf_counter()
        try:
            n_workers = len(self.client.scheduler_info()["workers"])
            futures = {self.client.submit(_timed, fn, c, key=f"bogie-{name}-{token}-{self._batch}-{i}",
                                          pure=False, retries=self.retries): i
                       for i, c in enumerate(calls)}
        except (OSError, TimeoutError, CancelledError) as exc:
            raise self._lost(type(exc).__name__) from None
        self.report.workers = max(self.report.workers, n_workers)
        keys = [f.key for f in futures]
        done: set[int] = set()
        pending = set(futures)
        quiet_since = time.perf_counter()
        try:
            while pending:
                try:
                    with self.client.as_current():
                        finished = distributed.wait(list(pending), timeout=min(WAIT_POLL_S, self.scheduler_timeout),
                                                    return_when="FIRST_COMPLETED").done
                except (TimeoutError, distributed.TimeoutError):
                    finished = set()
                except CancelledError:  # FuturesCancelledError: the client lost the scheduler
                    raise self._lost("its tasks were cancelled") from None
                if not finished:
                    interrupts.check()  # a signal stops the wait (issue 28: it waited on, unpolled)
                    if time.perf_counter() - quiet_since >= self.scheduler_timeout:
                        # Long tasks are fine as long as the scheduler answers.
                        self._check_scheduler()
                        quiet_since = time.perf_counter()
                    continue
                quiet_since = time.perf_counter()
                for fut in finished:
                    pending.discard(fut)
                    i = futures[fut]
                    if fut.status == "cancelled":
                        raise self._lost("its tasks were cancelled")
                    try:
                        value, seconds, pid = fut.result()
                    except CancelledError:
                        raise self._lost("its tasks were cancelled") from None
                    if i in done:  # pragma: no cover - a future resolves once; belt and braces
                        continue
                    done.add(i)
                    self.report.tasks += 1
                    self.report.compute_s += seconds
                    self.report.worker_pids.add(pid)
                    if self.progress is not None:
                        self.progress(len(done), len(calls))
                    yield i, value
        finally:
            if self.client.status == "running":
                try:
                    lost, failed = self.client.run_on_scheduler(_task_attempts, keys, self.retries)
                    self.report.rerun_lost_worker += lost
                    self.report.rerun_after_error += failed
                except Exception:  # noqa: BLE001 - the report is best effort
                    pass
            for fut in futures:
                fut.release()
            self.report.wall_s += time.perf_counter() - t0

    def _check_scheduler(self) -> None:
        """Raise :class:`SchedulerLost` unless the scheduler answers within ``scheduler_timeout``."""
        if self.client.status != "running":
            raise self._lost(f"client {self.client.status}")
        try:
            self.client.sync(self.client.scheduler.identity, callback_timeout=self.scheduler_timeout)
        except Exception as exc:  # noqa: BLE001 - any failure to answer is a lost scheduler
            raise self._lost(f"no answer within {self.scheduler_timeout:g} s: {type(exc).__name__}") from None


def dask_executor(client, *, retries: int = DEFAULT_RETRIES, progress: Callable[[int, int], None] | None = None,
                  scheduler_timeout: float = SCHEDULER_TIMEOUT_S) -> DaskExecutor:
    """An executor for :func:`simulator.analysis.sweep.run_sweep` on ``client`` (see :class:`DaskExecutor`)."""
    return DaskExecutor(client, retries=retries, progress=progress, scheduler_timeout=scheduler_timeout)


@contextlib.contextmanager
def cluster_client(*, scheduler: str | None = None, local_cluster: int | None = None,
                   connect_timeout: float = CONNECT_TIMEOUT_S, warm: bool = True):
    """A client of the scheduler at ``scheduler`` or of a new local cluster; closes both on exit."""
    import logging

    if (scheduler is None) == (local_cluster is None):
        raise InputError("give exactly one of --scheduler tcp://HOST:PORT and --local-cluster N")
    _distributed()
    # Dask's own log lines (cluster start, lost connections) only with --debug: a lost
    # scheduler is reported by SchedulerLost, in one line.
    logger = logging.getLogger("distributed")
    old_level = logger.level
    if logging.getLogger().getEffectiveLevel() > logging.DEBUG:
        logger.setLevel(logging.CRITICAL)
    cluster = None
    try:
        cluster = start_local_cluster(local_cluster) if local_cluster is not None else None
        client = connect(cluster if cluster is not None else scheduler, timeout=connect_timeout)
        try:
            if warm:
                warm_workers(client, timeout=600)
            yield client
        finally:
            with contextlib.suppress(Exception):
                client.close(timeout=5)
    finally:
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close(timeout=10)
        logger.setLevel(old_level)


# --------------------------------------------------------------------------- one ensemble


def ensemble_task(scenario_text: str, start: int, stop: int, allow_unstable: bool = False,
                  threads: int | None = None) -> dict:
    """Realisations ``start`` .. ``stop`` - 1 of the scenario's ensemble (pure; statistics only).

    Returns per-realisation mean squares (stop - start, n_y), the validity
    maxima of the states this block kept, the growth stop times (with
    ``allow_unstable``), with a nonlinear contact the block's hunting flags and
    onsets (``"hunting"``, else None) and the engine timings.
    """
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import parse_scenario

    plan = plan_from_scenario(parse_scenario(scenario_text, "distributed task"), allow_unstable=allow_unstable)
    detector = _hunting_detector(plan)
    r = run_ensemble(plan, [] if detector is None else [detector], start=start, stop=stop, threads=threads)
    return _task_result(r, start, stop, detector)


def _hunting_detector(plan):
    """A nonlinear plan's :class:`~simulator.analysis.hunting.HuntingDetector` (None for the linear model)."""
    if plan.linear:
        return None
    from simulator.analysis.hunting import HuntingDetector

    return HuntingDetector.for_plan(plan)


def _checkpoints(detector, stop: int) -> dict:
    """The accumulators' checkpoints over realisations 0 .. ``stop`` - 1 (every earlier block is in)."""
    if detector is None:
        return {}
    state = detector.checkpoint()
    return {detector.name: {**state, "hunted": state["hunted"][:stop], "episodes": state["episodes"][:stop],
                            "onset_s": state["onset_s"][:stop], "count": stop}}


def _task_result(r, start: int, stop: int, detector=None) -> dict:
    hunting = None
    if detector is not None:  # this block's flags only: the client folds them in at ``start``
        state = detector.checkpoint()
        hunting = {"hunted": state["hunted"][start:stop], "episodes": state["episodes"][start:stop],
                   "onset_s": state["onset_s"][start:stop]}
        if detector.continuation is not None:  # its cost, added up by the client
            hunting["continuation"] = {"realisations": detector.continuation.realisations,
                                       "cost_s": detector.continuation.seconds}
    return {"mean_square": np.asarray(r.mean_square[start:stop]),
            "max_wheelset_displacement": r.max_wheelset_displacement, "max_creepage": r.max_creepage,
            "growth_stop_time": None if r.growth_stop_time is None else np.asarray(r.growth_stop_time[start:stop]),
            "hunting": hunting, "timings": r.timings}


class _KeepParts:
    """An accumulator wrapper that keeps each block's part (the per-realisation Welch PSDs) for a part file."""

    def __init__(self, acc):
        self.acc = acc
        self.parts = []
        self.name = acc.name
        self.wants_histories, self.wants_states = acc.wants_histories, acc.wants_states

    def start(self, plan):
        self.acc.start(plan)

    def accept(self, chunk):
        self.acc.accept(chunk)

    def end_block(self, block):
        self.acc.end_block(block)
        self.parts.append(self.acc.last_part)

    def checkpoint(self):
        return self.acc.checkpoint()

    def finish(self):
        self.acc.finish()


def part_path(parts_dir, start: int, stop: int) -> str:
    """The part file of realisations ``start`` .. ``stop`` - 1 in ``parts_dir``."""
    return os.path.join(str(parts_dir), f"{int(start):010d}-{int(stop):010d}.h5")


def ensemble_part_task(scenario_text: str, start: int, stop: int, allow_unstable: bool, threads: int | None,
                       part_file: str, store: str, float32: bool) -> dict:
    """:func:`ensemble_task` that also writes the block's histories to ``part_file`` (shared filesystem).

    The part (:class:`simulator.io.runs.RunPartWriter`) holds the histories of
    the store and each realisation's Welch PSD, computed by the same
    accumulator as an in-process ``bogie simulate --out``. Returns what
    :func:`ensemble_task` returns plus ``"part"`` (the path).
    """
    from simulator.signals.spectra import WelchAccumulator
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.io.runs import RunPartWriter
    from simulator.scenario import parse_scenario

    plan = plan_from_scenario(parse_scenario(scenario_text, "distributed task"), allow_unstable=allow_unstable)
    acc = _KeepParts(WelchAccumulator.for_plan(plan))
    detector = _hunting_detector(plan)
    writer = RunPartWriter(part_file, plan, start, stop, store=store, float32=float32)
    try:
        r = run_ensemble(plan, [acc, writer] + ([] if detector is None else [detector]), start=start, stop=stop,
                         threads=threads)
        writer.write_welch(np.concatenate([p["psd"] for p in acc.parts], axis=0), acc.acc.segments)
        writer.close()
    except BaseException:
        writer.abort()
        raise
    return {**_task_result(r, start, stop, detector), "part": part_file}


def distributed_run_file(scenario, executor, out, *, plan=None, store: str = "histories", float32: bool = False,
                         compression=None, force: bool = False, allow_unstable: bool = False,
                         block: int | None = None):
    """The scenario's ensemble on a cluster, written to the run file ``out``; the EnsembleResult.

    ``store = "statistics"``: the per-realisation mean squares only (no Welch
    group). ``"histories"`` / ``"all"``: every task writes a part file into
    ``OUT.parts/`` beside ``out`` (workers and client must share that
    filesystem); the client copies the parts into ``OUT.partial`` in realisation
    order as they complete, merges the parts' per-realisation Welch PSDs in
    realisation order (the in-process sums, bit for bit) and deletes each part
    once copied; the part directory is removed at the end, also after a
    failure (``OUT.partial`` is then left with ``complete`` False).
    """
    from pathlib import Path

    from simulator.signals.spectra import WelchAccumulator
    from simulator.engine.ensemble import Block
    from simulator.engine.plan import plan_from_scenario
    from simulator.io.runs import RunWriter

    if plan is None:
        plan = plan_from_scenario(scenario, allow_unstable=allow_unstable)
    out = Path(out)
    if store == "statistics":
        writer = RunWriter(out, plan, store="statistics", force=force)
        try:
            result = distributed_ensemble(scenario, executor, allow_unstable=allow_unstable, plan=plan,
                                          block=block, on_block=lambda r, ms, cp, mx: writer.end_block(Block(r, ms, checkpoints=cp, maxima=mx)))
            writer.write_summary(result)
            writer.close()
        except BaseException:
            writer.abort()
            raise
        return result
    parts_dir = out.with_name(out.name + ".parts").absolute()
    claim_parts_dir(parts_dir)  # before the run file exists: a refusal writes nothing
    try:
        writer = RunWriter(out, plan, store=store, float32=float32, compression=compression, force=force)
    except BaseException:
        shutil.rmtree(parts_dir, ignore_errors=True)  # ours, just made
        raise
    acc = WelchAccumulator.for_plan(plan)

    def on_block(realisations, mean_square, checkpoints, maxima):
        path = part_path(parts_dir, realisations.start, realisations.stop)
        part = writer.add_part(path)
        if part["welch"] is not None:
            acc.merge(part["welch"])  # realisation order, as in process
        writer.end_block(Block(realisations, mean_square, checkpoints={acc.name: acc.checkpoint(), **checkpoints},
                               maxima=maxima))
        os.unlink(path)

    try:
        result = distributed_ensemble(scenario, executor, allow_unstable=allow_unstable, plan=plan, block=block,
                                      on_block=on_block,
                                      histories={"parts_dir": str(parts_dir), "store": store, "float32": float32})
        writer.write_summary(result)
        writer.close()
    except BaseException:
        writer.abort()
        raise
    finally:
        shutil.rmtree(parts_dir, ignore_errors=True)
    return result


#: The file that marks a part directory as made by bogie-hunting (and so safe to remove).
PARTS_MARKER = ".bogie-hunting-parts"


def claim_parts_dir(parts_dir: Path) -> None:
    """Create ``RUN.h5.parts/`` with its marker; a leftover of ours is emptied, anything else refused.

    A directory without the marker, or a symlink, is someone else's: it is never
    deleted (one line instead).
    """
    from simulator.errors import InputError

    if parts_dir.is_symlink() or (parts_dir.exists() and not parts_dir.is_dir()):
        raise InputError(f"{str(parts_dir)!r} exists and is not a directory this program made; remove or "
                         "rename it (a distributed run keeps its part files there)")
    if parts_dir.exists():
        if not (parts_dir / PARTS_MARKER).is_file():
            raise InputError(f"{str(parts_dir)!r} exists and was not made by bogie-hunting (no {PARTS_MARKER}); "
                             "remove or rename it (a distributed run keeps its part files there)")
        shutil.rmtree(parts_dir)  # a failed earlier run's leftovers
    try:
        parts_dir.mkdir()
        (parts_dir / PARTS_MARKER).write_text("part files of a distributed bogie-hunting run; removed at its end\n")
    except OSError as exc:
        raise InputError(f"cannot create {str(parts_dir)!r}: {exc.strerror}") from None


def distributed_ensemble(scenario, executor, *, allow_unstable: bool = False, block: int | None = None,
                         plan=None, on_block: Callable[[range, np.ndarray, dict], None] | None = None,
                         histories: dict | None = None):
    """The scenario's ensemble on a cluster: an :class:`~simulator.engine.ensemble.EnsembleResult`, statistics only.

    The ensemble is split into tasks of ``block`` realisations (default
    :data:`simulator.analysis.sweep.TASK_REALISATIONS`); the per-realisation mean squares
    come back and the r.m.s. and standard error are formed here with
    :func:`~simulator.engine.ensemble.ensemble_statistics`, in realisation order: the
    same numbers, bit for bit, as ``run_ensemble`` in process.

    Parameters
    ----------
    scenario : Scenario
    executor : DaskExecutor or distributed.Client
    plan : RunPlan, optional
        ``plan_from_scenario(scenario, allow_unstable=allow_unstable)``, when already made.
    on_block : callable, optional
        ``on_block(realisations, mean_square, checkpoints, maxima)`` in realisation order, as soon as
        every earlier block is in (the run-file writer); ``checkpoints`` holds the
        hunting detector's flags up to the block's end (nonlinear contact), or is empty;
        ``maxima`` the block's largest wheelset displacement [m] and creepage (kept by the writer
        over its blocks, so that ``--resume`` of a failed cluster run covers them all).
    histories : dict, optional
        ``{"parts_dir": absolute directory, "store": "histories" | "all", "float32": bool}``:
        every task also writes its block's histories and per-realisation Welch
        PSDs to ``part_path(parts_dir, r0, r1)`` (:func:`ensemble_part_task`), for
        ``on_block`` to assemble (:func:`distributed_run_file`).
    """
    from simulator.analysis.sweep import TASK_REALISATIONS, task_blocks
    from simulator.engine.ensemble import finish_ensemble
    from simulator.engine.plan import plan_from_scenario

    if not isinstance(executor, DaskExecutor):
        executor = DaskExecutor(executor)
    t0 = time.perf_counter()
    if plan is None:
        plan = plan_from_scenario(scenario, allow_unstable=allow_unstable)  # checks the input here, once
    text = scenario.to_toml()
    N = plan.realisations
    blocks = task_blocks(N, block or TASK_REALISATIONS)
    growth = plan.allow_unstable
    ms = np.full((N, len(plan.outputs)), np.nan)
    stop_time = np.full(N, np.nan) if growth else None
    parts: dict[int, dict] = {}
    detector = _hunting_detector(plan)
    next_block = 0
    if histories is None:
        fn, calls = ensemble_task, [(text, r0, r1, allow_unstable, None) for r0, r1 in blocks]
    else:
        fn = ensemble_part_task
        calls = [(text, r0, r1, allow_unstable, None, part_path(histories["parts_dir"], r0, r1),
                  histories["store"], bool(histories.get("float32", False))) for r0, r1 in blocks]
    for i, part in executor.as_completed(fn, calls):
        parts[i] = part
        r0, r1 = blocks[i]
        ms[r0:r1] = part["mean_square"]
        if growth:
            stop_time[r0:r1] = part["growth_stop_time"]
        if detector is not None:
            detector.merge(part["hunting"], r0)
        while next_block in parts:
            if on_block is not None:
                b0, b1 = blocks[next_block]
                on_block(range(b0, b1), ms[b0:b1], _checkpoints(detector, b1),
                         (float(parts[next_block]["max_wheelset_displacement"]),
                          float(parts[next_block]["max_creepage"])))
            next_block += 1
    # In process the kernels accumulate the validity maxima over every realisation of every block (issue 14):
    # the largest over every task, the same numbers (it took the first task's only: issue 27, defect 5).
    max_y = max(float(p["max_wheelset_displacement"]) for p in parts.values())
    max_creep = max(float(p["max_creepage"]) for p in parts.values())
    report = executor.report
    extra = [report.summary().removeprefix("distributed: ")] if report.rerun else []
    timings = {k: float(sum(p["timings"][k] for p in parts.values())) for k in ("track", "engine", "consumers")}
    timings["total"] = time.perf_counter() - t0
    result = finish_ensemble(plan, ms, N, max_y=max_y, max_creep=max_creep, stop_time=stop_time, timings=timings,
                             warnings=extra)
    if detector is not None:  # as in process (simulator.workflows.runs.run_planned)
        result.summaries.update(detector.summary(N))
    return result
