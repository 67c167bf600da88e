"""An ensemble with its accumulators and its run file: start, resume, finish, abort.

:func:`run_planned` is what ``bogie simulate`` and ``bogie validate`` run in
process. It builds the consumers (a Welch accumulator only when it is asked
for: a run file, a validation), opens the run file under the output-file
policy, restores a resumed run's checkpoints, runs the engine and ends through
:func:`simulator.engine.ensemble.finish_ensemble` over every realisation's
mean squares (the stored ones of a resumed run included). On any exception
the run file is left as ``PATH.partial`` (complete = False) for ``--resume``.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np


@dataclasses.dataclass
class RunOutput:
    """Where and how a run is written (``bogie simulate --out``).

    Attributes
    ----------
    path : str
        The run file (``.h5``).
    store : {"histories", "statistics", "all"}
    float32, compress, force, resume : bool
    """

    path: str
    store: str = "histories"
    float32: bool = False
    compress: bool = False
    force: bool = False
    resume: bool = False


def run_planned(plan, output: RunOutput | None = None, *, welch: bool = False, consumers=(),
                threads: int | None = None, progress: Callable[[int], None] | None = None,
                interrupted: Callable[[], bool] | None = None, on_open: Callable | None = None):
    """Run a plan in process, optionally into a run file; (EnsembleResult, WelchAccumulator or None).

    Parameters
    ----------
    plan : RunPlan
    output : RunOutput, optional
        Write the run file (its Welch statistics included).
    welch : bool
        Compute the Welch estimate of every output and input (a run file always has it).
    consumers : sequence
        More consumers (accumulators or sinks).
    threads : int, optional
        numba threads.
    progress : callable, optional
        ``progress(done)``; called once with the resumed count before the run.
    interrupted : callable, optional
        Polled between chunks (see :func:`~simulator.engine.ensemble.run_ensemble`).
    on_open : callable, optional
        ``on_open(writer)`` once the run file is open (to report its planned size).
    """
    from simulator.signals.spectra import WelchAccumulator
    from simulator.engine.ensemble import finish_ensemble, run_ensemble

    acc = WelchAccumulator.for_plan(plan) if (welch or output is not None) else None
    extra = [acc] if acc is not None else []
    detector = None
    if not plan.linear:  # a nonlinear contact: did each realisation hunt?
        from simulator.analysis.hunting import HuntingDetector

        detector = HuntingDetector.for_plan(plan)
        extra.append(detector)
    writer = None
    start = 0
    if output is not None:
        from simulator.io.runs import RunWriter

        writer = RunWriter(output.path, plan, store=output.store, float32=output.float32,
                           compression="gzip" if output.compress else None, force=output.force,
                           resume=output.resume)
        try:
            start = writer.completed
            for a in (acc, detector):
                if start and a is not None:
                    state = writer.stored_checkpoint(a.name)
                    if state is None:
                        from simulator.errors import InputError

                        raise InputError(f"cannot resume {str(writer.partial)!r}: it holds no {a.name} statistics")
                    a.restore(state, repr(str(writer.partial)))
            if on_open is not None:
                on_open(writer)
        except BaseException:
            writer.abort()
            raise
        extra.append(writer)
    if progress is not None and start:
        progress(start)
    try:
        result = run_ensemble(plan, [*extra, *consumers], start=start, threads=threads, progress=progress,
                              interrupted=interrupted)
        if writer is not None:
            if start:
                # One finish over every row: the stored ones of the interrupted run and the new ones.
                ms = np.array(result.mean_square, dtype=float, copy=True)
                ms[:start] = writer.stored_mean_square()[:start]
                # the validity maxima over every block, the stored ones too (issue 28: the resumed rows' only)
                stored_y, stored_creep = writer.stored_maxima()
                result = finish_ensemble(plan, ms, result.completed,
                                         max_y=max(stored_y, result.max_wheelset_displacement),
                                         max_creep=max(stored_creep, result.max_creepage),
                                         stop_time=result.growth_stop_time, timings=result.timings)
        if detector is not None:
            result.summaries.update(detector.summary(result.completed))
        if writer is not None:
            writer.write_summary(result)
            writer.close()
    except BaseException as exc:
        if writer is not None:
            from simulator.errors import DiskFullError, InputError, WriteError

            # refused before a realisation was written: nothing to resume (a full disk or a failed write
            # keeps its partial: the run resumes once there is room, docs/reliability.md)
            if isinstance(exc, InputError) and not isinstance(exc, (WriteError, DiskFullError)) and not start \
                    and writer.completed == 0:
                writer.discard()
            else:
                writer.abort()
        raise
    return result, acc
