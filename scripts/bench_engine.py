#!/usr/bin/env python
"""Benchmark of the time-integration engine (``simulator.engine.integrators``).

Prints realisation-steps per second for each method with 1 and 2 threads,
statistics only (sum of squares) and with the full acceleration histories kept
in memory, against scipy.signal.lsim doing the same work (same system, same
sampled inputs, outputs at the same instants) in the same run, plus the
first-call compile time with a cold and with a warm numba cache.

"Engine alone": the track is random numbers of the right shape.  "End to end":
``simulator.engine.plan.plan_run(Y32, 200 km/h, get_psd(), method=..., duration=60,
realisations=256)`` and ``run_ensemble(plan)`` (track synthesis included,
statistics only), rated from ``plan.n_warm + plan.n_record`` steps per
realisation and the run's total time, with ``result.timings`` split into
track / engine / total.  The exact method reports which kernel form
``discretise`` chose (``modal`` or the ``dense`` fallback) and cond(T).
``--nonlinear`` also times the nonlinear kernels against the linear RK4 kernel (flange on; the
contact table of S1002 / UIC60 on the paper's bogie, generated and dense) and the coach on the table
(the dense kernel) against the coach's own linear RK4 kernel.
``--outputs all`` adds rows with all 15 outputs of ``simulator.model.outputs``
(the default rows have the three frame accelerations). ``--baseline-kernels
FILE`` also times the kernels of another generated ``_kernels.py`` (e.g. an
earlier commit's: ``git show COMMIT:simulator/engine/_kernels.py > /tmp/k0.py``)
on the same operands, interleaved with the current ones, and prints the ratio.
``--c-reference`` times the kernels against the same algorithms hand-written in C
(``scripts/c_reference/kernels.c``, built with gcc in the run), interleaved, after checking
that both give the same sums of squares, and prints the flop per step and the fraction of
the FP64 peak measured in the same run by an FMA loop (docs/performance.md).
Usage::

    python scripts/bench_engine.py [--lanes 256] [--steps 4000] [--repeat 7] [--e2e-repeat 3]
                                   [--outputs all] [--baseline-kernels /tmp/k0.py] [--c-reference]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

V_KMH = 200.0


def _setup(method: str, L: int, n_steps: int, seed: int = 0, outputs=None):
    from simulator import Y32
    from simulator.engine import integrators as I
    from simulator.model.matrices import state_space

    V = V_KMH / 3.6
    ss = state_space(Y32, V, outputs)
    dt, n_a = I.exact_grid_dt(1e-3 if method == "rk4" else 5e-4, Y32.a, V, method)
    s = I.samples_per_step(method)
    rng = np.random.default_rng(seed)
    eta = 1e-3 * rng.standard_normal((s * n_steps + 1 + n_a, L))
    return ss, I.discretise(ss, dt, method), eta, n_a


def _time(fn, repeat: int) -> tuple[float, float]:
    """(best, median) wall time [s] of ``fn()`` over ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times), statistics.median(times)


def _lsim_rate(ss, eta, n_a, n_steps, s, dt, n_real: int, keep: bool) -> float:
    """Realisation-steps/s of scipy.signal.lsim on the first ``n_real`` realisations.

    lsim gets the inputs at the step instants (u_k = [eta[s k + n_a], eta[s k]])
    and, with its default linear interpolation, solves the first-order-hold
    problem exactly: the same work as the ``exact`` method.
    """
    from scipy import signal

    sysc = signal.StateSpace(ss.A, ss.B, ss.C, ss.D)
    t = np.arange(n_steps + 1) * dt
    sumsq = np.zeros((ss.C.shape[0], n_real))
    hist = []
    t0 = time.perf_counter()
    for l in range(n_real):
        u = np.stack([eta[n_a : s * n_steps + 1 + n_a : s, l], eta[: s * n_steps + 1 : s, l]], axis=1)
        _, y, _ = signal.lsim(sysc, u, t)
        sumsq[:, l] = np.sum(y[:-1] ** 2, axis=0)
        if keep:
            hist.append(y[:-1])
    return n_real * n_steps / (time.perf_counter() - t0)


def _load_kernels(path):
    """A generated kernel module from a file (its numba cache beside it)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("baseline_kernels", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["baseline_kernels"] = mod  # numba's cache finds the module by name
    spec.loader.exec_module(mod)
    return mod


def _call(kmod, disc, eta, n_a, x, n_steps, out, sumsq, threads):
    """One kernel call of module ``kmod`` on the operands of ``disc`` (same positional signature)."""
    import numba

    m = disc.matrices
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        keep = out is not None
        o = out if keep else np.empty((0, m["c"].shape[0], x.shape[1]))
        st = np.empty((0, 12, x.shape[1]))
        pad = hasattr(kmod, "OUTPUT_GROUP")  # kernels that take padded output rows
        c, d = (m["c_pad"], m["d_pad"]) if pad else (m["c"], m["d"])
        sfx = "_wide" if pad and c.shape[0] > kmod.OUTPUT_GROUP else ""
        # kernels since the validity maxima moved into them take (vmax, ..., want_vmax, inv_v); off here
        vm = hasattr(kmod, "validity_maxima")
        tail = ((sumsq, np.zeros((2, 0)), keep, False, False, 0.0) if vm else (sumsq, keep, False))
        if disc.method == "rk4":
            getattr(kmod, "rk4_chunk" + sfx)(x, eta, n_a, n_steps, m["ka"], m["ca"], m["bv"], c, d, disc.dt, o, st,
                                             *tail)
        elif disc.form == "modal":
            getattr(kmod, "exact_modal_chunk" + sfx)(x, eta, n_a, n_steps, m["lam"], m["gz"], m["t"], m["tinv"],
                                                     m["g1"], m["ct_pad"] if pad else m["ct"],
                                                     m["dw_pad"] if pad else m["dw"], o, st, *tail)
        else:
            getattr(kmod, "exact_chunk" + sfx)(x, eta, n_a, n_steps, m["phi"], m["gw"], m["g1"], c,
                                               m["dw_pad"] if pad else m["dw"], d, o, st, *tail)
    finally:
        numba.set_num_threads(old)


def bench_engine_alone(L: int = 256, n_steps: int = 4000, repeat: int = 7, n_lsim: int = 16,
                       methods=None, output_sets=(None,), baseline=None) -> list[dict]:
    """Engine-alone throughput for every method, output set, thread count and output mode.

    Returns a list of rows (dicts) with the best and median realisation-steps/s,
    the ratio to scipy.signal.lsim in the same run, and (with ``baseline``, a
    kernel module) the baseline kernels' best on the same operands, timed
    interleaved with the current ones (default outputs only).
    """
    import numba

    from simulator.engine import _kernels
    from simulator.engine import integrators as I

    rows = []
    max_threads = numba.config.NUMBA_NUM_THREADS
    for method in methods or I.METHODS:
        for outputs in output_sets:
            ss, disc, eta, n_a = _setup(method, L, n_steps, outputs=outputs)
            n_y = disc.n_outputs
            s = disc.samples_per_step
            # warm-up (compiles or loads the cache)
            I.advance(disc, eta, n_a, np.zeros((12, L)), 10)
            use_base = baseline is not None and n_y == 3
            if use_base:
                _call(baseline, disc, eta, n_a, np.zeros((12, L)), 10, None, np.zeros((3, L)), 1)
            out_buf = np.empty((n_steps, n_y, L))
            lsim = {keep: _lsim_rate(ss, eta, n_a, n_steps, s, disc.dt, n_lsim, keep) for keep in (False, True)} \
                if outputs is None else {False: float("nan"), True: float("nan")}
            for threads in sorted({1, min(2, max_threads)}):
                for keep in (False, True):
                    x = np.zeros((12, L))
                    sq = np.zeros((n_y, L))

                    def run():
                        x[...] = 0.0
                        sq[...] = 0.0
                        _call(_kernels, disc, eta, n_a, x, n_steps, out_buf if keep else None, sq, threads)

                    def run_base():
                        x[...] = 0.0
                        sq[...] = 0.0
                        _call(baseline, disc, eta, n_a, x, n_steps, out_buf if keep else None, sq, threads)

                    times, base_times = [], []
                    for _ in range(repeat):  # interleaved: both see the same machine state
                        times.append(_time(run, 1)[0])
                        if use_base:
                            base_times.append(_time(run_base, 1)[0])
                    best, med = min(times), statistics.median(times)
                    label = ("history" if keep else "stats only") + (f" ({n_y} outputs)" if n_y != 3 else "")
                    rows.append(dict(method=method, threads=threads, outputs=label, n_outputs=n_y,
                                     best=L * n_steps / best, median=L * n_steps / med, lsim=lsim[keep],
                                     baseline=L * n_steps / min(base_times) if base_times else None))
    return rows


def bench_nonlinear(L: int = 256, n_steps: int = 4000, repeat: int = 7, laws=("vermeulen-johnson", "polach"),
                    reference: dict | None = None) -> list[dict]:
    """Nonlinear RK4 kernels (flange on; and the contact table of S1002 / UIC60 on the bogie described as
    data, by its generated kernel and by the dense one) against the linear RK4 kernel on the same track,
    interleaved.

    Statistics only and with the default outputs' histories, 1 and 2 threads.
    Returns rows with ``ratio`` = nonlinear / linear realisation-steps per second.
    """
    import numba

    from simulator import Y32
    from simulator.engine import integrators as I
    from simulator.engine.nonlinear import NonlinearModel
    from simulator.model.contact import Contact
    from simulator.model.outputs import resolve_outputs

    ss, disc, eta, n_a = _setup("rk4", L, n_steps)
    eta *= 3.0  # a few mm: the flange is touched now and then
    rows = []
    max_threads = numba.config.NUMBA_NUM_THREADS
    from simulator.engine.nonlinear import VehicleNonlinearModel
    from simulator.io.profiles import with_profiles
    from simulator.model.vehicle import VehicleModel
    from simulator.model.vehicles import y32_vehicle

    vehicle = VehicleModel(y32_vehicle(Y32))
    outs = tuple(vehicle.resolve_outputs([o.name for o in resolve_outputs(None)]))
    cases = [(law, NonlinearModel(Y32, V_KMH / 3.6, Contact(law, flange_contact=True), disc.dt, resolve_outputs(None)))
             for law in laws]
    # the contact table of S1002 / UIC60 1:40 (issue 25): the generated table kernel of the paper's bogie
    # (what a run takes), and the dense kernel of any vehicle on the same table (what the coach takes)
    for law in laws:
        table = with_profiles(Contact(law, profiles=True))
        cases.append((f"profiles ({law})", VehicleNonlinearModel(vehicle, V_KMH / 3.6, table, disc.dt, outs, (n_a, 0))))
    cases.append(("profiles, dense (vermeulen-johnson)", VehicleNonlinearModel(
        vehicle, V_KMH / 3.6, with_profiles(Contact("vermeulen-johnson", profiles=True)), disc.dt, outs, (n_a, 0),
        generated_kernels=False)))
    for law, model in cases:
        model.advance(eta, n_a, np.zeros((12, L)), 10)  # compile / load
        for threads in sorted({1, min(2, max_threads)}):
            for keep in (False, True):
                buf = np.empty((n_steps, 3, L))
                x = np.zeros((12, L))
                lin, nl = [], []
                for _ in range(repeat):  # interleaved
                    lin.append(_time(lambda: I.advance(disc, eta, n_a, np.zeros((12, L)), n_steps,
                                                       out=buf if keep else None, threads=threads), 1)[0])
                    nl.append(_time(lambda: model.advance(eta, n_a, np.zeros((12, L)), n_steps,
                                                          out=buf if keep else None, threads=threads), 1)[0])
                rows.append(dict(law=law, threads=threads, outputs="history" if keep else "stats only",
                                 linear=L * n_steps / min(lin), nonlinear=L * n_steps / min(nl),
                                 ratio=min(lin) / min(nl)))
    rows += _bench_coach_on_profiles(L, n_steps, repeat, sorted({1, min(2, max_threads)}))
    return rows


def _bench_coach_on_profiles(L: int, n_steps: int, repeat: int, thread_counts) -> list[dict]:
    """The coach on S1002 / UIC60 (the dense kernel of any vehicle, Vermeulen-Johnson) against the coach's
    own linear RK4 kernel (generated), each on random numbers of its plan's shape (x 3 mm), interleaved."""
    from simulator.engine.models import build_model
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario

    base = load_scenario("coach-y32-200kmh").with_overrides({"simulation.realisations": 2,
                                                             "simulation.duration_s": 1.0,
                                                             "simulation.method": "rk4"})
    cases = {}
    for label, s in (("linear", base), ("table", base.with_overrides({"contact.creep_law": "vermeulen-johnson",
                                                                      "contact.profiles": True}))):
        plan = plan_from_scenario(s)
        model = build_model(plan)
        n = getattr(plan, "n_states", 12)
        eta = 3e-3 * np.random.default_rng(0).standard_normal((plan.samples_per_step * n_steps + 1 + plan.n_a, L))
        model.advance(eta, plan.n_a, np.zeros((n, L)), 10)  # compile / load
        cases[label] = (model, plan, eta, n)
    rows = []
    for threads in thread_counts:
        for keep in (False, True):
            times = {"linear": [], "table": []}
            for _ in range(repeat):
                for label, (model, plan, eta, n) in cases.items():
                    buf = np.empty((n_steps, len(plan.outputs), L)) if keep else None
                    times[label].append(_time(lambda: model.advance(eta, plan.n_a, np.zeros((n, L)), n_steps, out=buf,
                                                                    threads=threads), 1)[0])
            rows.append(dict(law="coach, profiles, dense (vermeulen-johnson) vs the coach's linear",
                             threads=threads, outputs="history" if keep else "stats only",
                             linear=L * n_steps / min(times["linear"]), nonlinear=L * n_steps / min(times["table"]),
                             ratio=min(times["linear"]) / min(times["table"])))
    return rows


C_SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "c_reference", "kernels.c")
#: Flop per realisation-step (mul and add apart), from the loops of c_reference/kernels.c (its header).
FLOP_PER_STEP = {"exact": 171, "exact dense": 411, "rk4": 891}
C_VECTOR_WIDTH = 4  # doubles per vector: AVX2 (the widest this machine has; the kernels' LANES are 32)


def build_c_reference(vw: int = C_VECTOR_WIDTH):
    """Compile c_reference/kernels.c (gcc -O3 -march=native -ffp-contract=fast -fopenmp) and load it."""
    import ctypes

    out = os.path.join(tempfile.mkdtemp(prefix="bogie-c-"), "kernels.so")
    cmd = ["gcc", "-O3", "-march=native", "-ffp-contract=fast", "-fopenmp", f"-DVW={vw}", "-shared", "-fPIC",
           "-o", out, C_SOURCE]
    subprocess.run(cmd, check=True)
    lib = ctypes.CDLL(out)
    P, I64, INT, DBL = ctypes.c_void_p, ctypes.c_int64, ctypes.c_int, ctypes.c_double
    lib.exact_modal.argtypes = [I64, I64, I64, P, P, P, P, P, P, P, P, INT]
    lib.exact_dense.argtypes = [I64, I64, I64, P, P, P, P, P, P, P, P, INT]
    lib.rk4.argtypes = [I64, I64, I64, P, P, P, P, P, P, P, DBL, P, P, INT]
    lib.fma_peak.argtypes = [I64, INT]
    lib.fma_peak.restype = DBL
    return lib, " ".join(cmd[:6])


def fp64_peak(lib, threads: int, repeat: int = 5, n: int = 20_000_000) -> float:
    """Flop/s of the C FMA loop (12 independent vector chains per thread), best of ``repeat``."""
    flop = 2 * C_VECTOR_WIDTH * 12 * n * threads
    return flop / _time(lambda: lib.fma_peak(n, threads), repeat)[0]


def bench_c_reference(L: int = 256, n_steps: int = 4000, repeat: int = 7) -> tuple[list[dict], dict, str]:
    """The numba kernels against the same algorithms in C (``c_reference/kernels.c``), interleaved.

    Both methods (exact: the modal form and the dense fallback), statistics only and with the default outputs' histories,
    1 and 2 threads, and the nonlinear Vermeulen-Johnson kernel (flange on) against C's linear RK4.
    Checks first that C and numba give the same sums of squares (to 1e-12 relative: the same
    arithmetic up to FMA contraction). Returns (rows, peaks {threads: flop/s}, compiler line).
    """
    import numba

    from simulator import Y32
    from simulator.engine import _kernels
    from simulator.engine.nonlinear import NonlinearModel
    from simulator.model.contact import Contact
    from simulator.model.outputs import resolve_outputs

    lib, compiler = build_c_reference()
    ptr = lambda a: None if a is None else a.ctypes.data  # noqa: E731
    thread_counts = sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)})
    peaks = {t: fp64_peak(lib, t) for t in thread_counts}
    rows = []

    def interleaved(label, run_c, run_nb, agreement):
        """Rows of C against numba (both ``run(threads, out, sumsq)``), best of ``repeat`` interleaved calls."""
        found = []
        for threads in thread_counts:
            for keep in (False, True):
                out = np.empty((n_steps, 3, L)) if keep else None
                tc, tn = [], []
                for _ in range(repeat):
                    tc.append(_time(lambda: run_c(threads, out, np.zeros((3, L))), 1)[0])
                    tn.append(_time(lambda: run_nb(threads, out, np.zeros((3, L))), 1)[0])
                found.append(dict(method=label, threads=threads, outputs="history" if keep else "stats only",
                                  c=L * n_steps / min(tc), numba=L * n_steps / min(tn), agreement=agreement))
        return found

    import dataclasses

    for method in ("exact", "exact dense", "rk4"):
        ss, disc, eta, n_a = _setup(method.split()[0], L, n_steps)
        m = disc.matrices
        if method == "exact" and disc.form != "modal":
            raise SystemExit("the Y32's exact step should take the modal form; discretise chose " + disc.form)
        if method == "exact dense":  # the fallback kernel on the same operands (as tests/test_integrators.py does)
            disc = dataclasses.replace(disc, form="dense")
        _call(_kernels, disc, eta, n_a, np.zeros((12, L)), 10, None, np.zeros((3, L)), 1)  # compile / load
        x0 = 1e-4 * np.random.default_rng(1).standard_normal((12, L))
        if method == "exact":  # C works in the modal coordinates throughout: z = t^-1 (x - g1 u_0)
            u0 = np.stack([eta[n_a], eta[0]])
            z0 = np.ascontiguousarray(m["tinv"] @ (x0 - m["g1"] @ u0))
            ops = [np.ascontiguousarray(m[k], dtype=float) for k in ("lam", "gz", "ct", "dw")]

            def run_c(threads, out, sq):
                z = z0.copy()
                lib.exact_modal(L, n_steps, n_a, ptr(eta), ptr(z), *map(ptr, ops), ptr(out), ptr(sq), threads)
        elif method == "exact dense":  # C advances w = x - g1 u
            w0 = np.ascontiguousarray(x0 - m["g1"] @ np.stack([eta[n_a], eta[0]]))
            ops = [np.ascontiguousarray(m[k], dtype=float) for k in ("phi", "gw", "c", "dw")]

            def run_c(threads, out, sq):
                w = w0.copy()
                lib.exact_dense(L, n_steps, n_a, ptr(eta), ptr(w), *map(ptr, ops), ptr(out), ptr(sq), threads)
        else:
            ops = [np.ascontiguousarray(m[k], dtype=float) for k in ("ka", "ca", "bv", "c", "d")]

            def run_c(threads, out, sq):
                x = x0.copy()
                lib.rk4(L, n_steps, n_a, ptr(eta), ptr(x), *map(ptr, ops), disc.dt, ptr(out), ptr(sq), threads)

        def run_nb(threads, out, sq):
            _call(_kernels, disc, eta, n_a, x0.copy(), n_steps, out, sq, threads)

        sq_c, sq_nb = np.zeros((3, L)), np.zeros((3, L))
        run_c(1, None, sq_c)
        run_nb(1, None, sq_nb)
        err = float(np.max(np.abs(sq_c / sq_nb - 1.0)))
        if not err < 1e-12:
            raise SystemExit(f"{method}: C and numba disagree ({err:.3g} relative): not the same algorithm")
        rows += interleaved(method, run_c, run_nb, err)
        if method == "rk4":
            eta3 = 3.0 * eta
            model = NonlinearModel(Y32, V_KMH / 3.6, Contact("vermeulen-johnson", flange_contact=True), disc.dt,
                                   resolve_outputs(None))
            model.advance(eta3, n_a, np.zeros((12, L)), 10)

            def run_vj(threads, out, sq):
                model.advance(eta3, n_a, np.zeros((12, L)), n_steps, out=out, threads=threads)

            rows += interleaved("rk4 nonlinear (vj)", run_c, run_vj, None)
    return rows, peaks, compiler


def bench_end_to_end(repeat: int = 3, realisations: int = 256, duration: float = 60.0, methods=None) -> list[dict]:
    """End-to-end throughput (track synthesis + engine, statistics only) per method and thread count.

    Each row holds the best and median realisation-steps/s over ``repeat`` runs,
    counting ``plan.n_warm + plan.n_record`` steps per realisation against
    ``result.timings["total"]``, and the track / engine / total times [s] of the
    fastest run.
    """
    import numba

    from simulator import Y32
    from simulator.engine import integrators as I
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_run
    from simulator.track.psd import get_psd

    rows = []
    max_threads = numba.config.NUMBA_NUM_THREADS
    for method in methods or I.METHODS:
        plan = plan_run(Y32, V_KMH / 3.6, get_psd(), method=method, duration=duration, realisations=realisations)
        work = plan.realisations * (plan.n_warm + plan.n_record)
        run_ensemble(plan, stop=min(32, realisations))  # warm-up: compile or load the caches
        for threads in sorted({1, min(2, max_threads)}):
            runs = [run_ensemble(plan, threads=threads).timings for _ in range(repeat)]
            totals = [t["total"] for t in runs]
            fastest = runs[totals.index(min(totals))]
            rows.append(dict(method=method, threads=threads, outputs="stats only", best=work / min(totals),
                             median=work / statistics.median(totals), dt=plan.dt,
                             steps=plan.n_warm + plan.n_record,
                             **{k: fastest[k] for k in ("track", "engine", "total")}))
    return rows


#: The runs of ``bogie simulate`` a user makes (--user-runs): (realisations, duration [s], dt [s] or None).
USER_RUNS = ((64, 60.0, None), (64, 1000.0, 0.0005))


def bench_user_runs(repeat: int = 2, methods=None, cases=USER_RUNS) -> list[dict]:
    """``bogie simulate`` as a user runs it, in process, against the engine alone on the same plan.

    End to end: ``main(["simulate", ..., "--json"])`` (the scenario, the plan, the streamed
    track, the kernels with the statistics and validity maxima, the finish with its
    expectation, the JSON), best of ``repeat`` wall times, 2 threads (numba's default
    here), the kernels' cache warm. Engine alone: the same plan's model advanced over
    the same steps (warm-up and record, 64 lanes, chunks of 4096, statistics only)
    on a random track already in memory, interleaved with the end-to-end runs.
    The interpreter's start (imports, kernel cache loads: the ``compile`` rows) is
    not in either. Returns rows with the realisation-steps per second of both and
    their ratio.
    """
    import contextlib
    import io

    from simulator.cli import main
    from simulator.cli.common import resolved_scenario
    from simulator.cli import build_parser
    from simulator.engine.models import build_model
    from simulator.engine.plan import plan_from_scenario

    rows = []
    for method in methods or ("exact", "rk4"):
        for n, duration, dt in cases:
            argv = ["simulate", "--realisations", str(n), "--duration", str(duration), "--method", method,
                    "--json"] + (["--dt", str(dt)] if dt else [])
            plan = plan_from_scenario(resolved_scenario(build_parser().parse_args(argv)))
            model = build_model(plan)
            steps = plan.n_warm + plan.n_record
            s, n_a, lanes = plan.samples_per_step, plan.n_a, -(-n // 32) * 32
            eta = np.random.default_rng(0).standard_normal((s * 4096 + 1 + n_a, lanes)) * 1e-3

            def engine():
                x, sq, vm = np.zeros((12, lanes)), np.zeros((len(plan.outputs), lanes)), np.zeros((2, lanes))
                t = time.perf_counter()
                for k in range(0, steps, 4096):
                    model.advance(eta, n_a, x, min(4096, steps - k), sumsq=sq, vmax=vm)
                return time.perf_counter() - t

            def user():
                t = time.perf_counter()
                with contextlib.redirect_stdout(io.StringIO()):
                    assert main(argv) == 0
                return time.perf_counter() - t

            user()  # warm: the caches of this run's kernels
            e_times, u_times = [], []
            for _ in range(repeat):
                e_times.append(engine())
                u_times.append(user())
            work = n * steps
            rows.append(dict(method=method, realisations=n, duration=duration, dt=plan.dt, steps=steps,
                             engine=work / min(e_times), user=work / min(u_times),
                             ratio=min(e_times) / min(u_times), user_s=min(u_times), engine_s=min(e_times)))
    return rows


def _kernel_forms(methods=None) -> dict:
    """Kernel form and cond(T) that discretise() picks for the engine-alone setup of each method."""
    from simulator.engine import integrators as I

    out = {}
    for method in methods or I.METHODS:
        _, disc, _, _ = _setup(method, 32, 1)
        out[method] = (disc.form, disc.transform_cond)
    return out


_COMPILE_PROBE = r"""
import json, time
import numpy as np
t0 = time.perf_counter()
import numba
from simulator import Y32
from simulator.engine import integrators as I, _kernels
out = {"import": time.perf_counter() - t0}
from simulator.model.matrices import state_space
ss = state_space(Y32, 200 / 3.6)
for method in I.METHODS:
    dt, n_a = I.exact_grid_dt(1e-3, Y32.a, 200 / 3.6, method)
    disc = I.discretise(ss, dt, method)
    eta = np.zeros((I.samples_per_step(method) * 4 + 1 + n_a, 32))
    t = time.perf_counter()
    I.advance(disc, eta, n_a, np.zeros((12, 32)), 4)
    out[method] = time.perf_counter() - t
out["total"] = time.perf_counter() - t0
print(json.dumps(out))
"""


def compile_times() -> dict:
    """First-call times [s] in fresh interpreters: cold cache, then warm cache (same dir)."""
    res = {}
    with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold", "warm"):
            p = subprocess.run([sys.executable, "-c", _COMPILE_PROBE], env=env, capture_output=True, text=True,
                               check=True)
            res[label] = json.loads(p.stdout)
    return res


def _cpu_jiffies() -> tuple[int, int]:
    """(busy jiffies of the whole machine, jiffies of this process) from /proc (Linux), else (0, 0)."""
    try:
        with open("/proc/stat") as fh:
            f = [int(v) for v in fh.readline().split()[1:]]
        with open("/proc/self/stat") as fh:
            me = fh.read().rsplit(")", 1)[1].split()
        return sum(f) - f[3] - f[4], int(me[11]) + int(me[12])
    except (OSError, ValueError, IndexError):  # pragma: no cover - not Linux
        return 0, 0


def _fmt(v: float) -> str:
    return f"{v / 1e6:8.1f}" if v >= 1e6 else f"{v / 1e6:8.3f}"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lanes", type=int, default=256, help="realisations (default 256)")
    ap.add_argument("--steps", type=int, default=4000, help="steps per call (default 4000)")
    ap.add_argument("--repeat", type=int, default=7, help="timed calls per case (default 7)")
    ap.add_argument("--method", choices=("rk4", "exact"), action="append", help="only this method (repeatable)")
    ap.add_argument("--no-compile", action="store_true", help="skip the compile-time probes")
    ap.add_argument("--e2e-repeat", type=int, default=3, help="end-to-end runs per case (default 3; 0 skips them)")
    ap.add_argument("--outputs", choices=("default", "all"), default="default",
                    help="also time all 15 outputs (default: the three frame accelerations only)")
    ap.add_argument("--baseline-kernels", metavar="FILE", help="a generated _kernels.py to time beside the current")
    ap.add_argument("--user-runs", action="store_true",
                    help="also time bogie simulate as a user runs it (64 x 60 s and 64 x 1000 s at dt 0.5 ms) against "
                         "the engine alone on the same plan")
    ap.add_argument("--nonlinear", action="store_true",
                    help="also time the nonlinear RK4 kernels (Vermeulen-Johnson, Polach; flange on) against linear rk4")
    ap.add_argument("--c-reference", action="store_true",
                    help="also time the kernels against the same algorithms hand-written in C (scripts/c_reference/"
                         "kernels.c, built with gcc), interleaved, with the flop per step and the fraction of the "
                         "FP64 peak (measured in the same run by an FMA loop)")
    args = ap.parse_args(argv)

    import numba

    print(f"engine alone: {args.lanes} realisations x {args.steps} steps, V = {V_KMH:g} km/h, "
          f"numba {numba.__version__}, {numba.config.NUMBA_NUM_THREADS} threads available, "
          f"layer {numba.config.THREADING_LAYER}")
    for method, (form, cond) in _kernel_forms(args.method).items():
        print(f"  {method}: {form} kernel" + (f" (cond(T) = {cond:.3g})" if form == "modal" else ""))
    busy0, me0 = _cpu_jiffies()
    t0 = time.perf_counter()
    baseline = _load_kernels(args.baseline_kernels) if args.baseline_kernels else None
    output_sets = (None, "all") if args.outputs == "all" else (None,)
    rows = bench_engine_alone(args.lanes, args.steps, args.repeat, methods=args.method, output_sets=output_sets,
                              baseline=baseline)
    busy1, me1 = _cpu_jiffies()
    others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
    print("realisation-steps per second [M/s] (best / median of the timed calls; lsim on 16 realisations)")
    print(f"CPU used by other processes during the timings: {others:.2f} cores (numbers are only clean near 0)")
    print(f"{'case':12} {'method':6} {'thr':>3} {'outputs':24} {'best':>8} {'median':>8} {'lsim':>8} {'x lsim':>8}"
          + (f" {'baseline':>9} {'/ base':>7}" if baseline is not None else ""))
    one = {}
    for r in rows:
        line = (f"{'engine alone':12} {r['method']:6} {r['threads']:3d} {r['outputs']:24} {_fmt(r['best'])} "
                f"{_fmt(r['median'])} {_fmt(r['lsim'])} {r['best'] / r['lsim']:8.0f}")
        if r.get("baseline"):
            line += f" {_fmt(r['baseline'])} {r['best'] / r['baseline']:7.3f}"
        print(line)
        if r["threads"] == 1:
            one[(r["method"], r["outputs"])] = r["best"]
    if args.nonlinear:
        print("nonlinear contact kernels (flange on) against the linear rk4 kernel, same track, interleaved [M/s]")
        for r in bench_nonlinear(args.lanes, args.steps, args.repeat):
            print(f"  {r['law']:18} {r['threads']} thr {r['outputs']:10}  linear {_fmt(r['linear'])}  "
                  f"nonlinear {_fmt(r['nonlinear'])}  ratio {r['ratio']:.2f}  (target >= 0.5)")
    if args.c_reference:
        busy0, me0 = _cpu_jiffies()
        t0 = time.perf_counter()
        crows, peaks, compiler = bench_c_reference(args.lanes, args.steps, args.repeat)
        busy1, me1 = _cpu_jiffies()
        others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
        print(f"against hand-written C ({compiler}, {C_VECTOR_WIDTH} doubles per vector), interleaved, best of "
              f"{args.repeat} [M realisation-steps/s]; CPU used by other processes: {others:.2f} cores")
        print("  FP64 peak (FMA loop): " + ", ".join(f"{t} thr {p / 1e9:.1f} GFlop/s" for t, p in peaks.items()))
        for r in crows:
            flop = FLOP_PER_STEP["rk4" if r["method"].startswith("rk4") else r["method"]]
            peak = peaks[r["threads"]]
            print(f"  {r['method']:18} {r['threads']} thr {r['outputs']:10}  C {_fmt(r['c'])}  numba "
                  f"{_fmt(r['numba'])}  numba / C {r['numba'] / r['c']:.2f} (target >= 0.9)  "
                  f"{flop} flop/step: C {100 * r['c'] * flop / peak:4.1f} %, numba {100 * r['numba'] * flop / peak:4.1f} %"
                  " of peak")
    if args.user_runs:
        busy0, me0 = _cpu_jiffies()
        t0 = time.perf_counter()
        user = bench_user_runs(methods=args.method)
        busy1, me1 = _cpu_jiffies()
        others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
        print("bogie simulate as a user runs it (in process, warm caches, 2 threads) against the engine alone on "
              f"the same plan [M realisation-steps/s]; CPU used by other processes: {others:.2f} cores")
        for r in user:
            print(f"  {r['method']:5} {r['realisations']:3d} x {r['duration']:6g} s  dt {r['dt'] * 1e3:.3f} ms  "
                  f"engine alone {_fmt(r['engine'])}  end to end {_fmt(r['user'])} ({r['user_s']:6.2f} s)  "
                  f"ratio {r['ratio']:.2f}  (target >= 0.5)")
    e2e = []
    if args.e2e_repeat > 0:
        busy0, me0 = _cpu_jiffies()
        t0 = time.perf_counter()
        e2e = bench_end_to_end(args.e2e_repeat, methods=args.method)
        busy1, me1 = _cpu_jiffies()
        others = (busy1 - busy0 - (me1 - me0)) / os.sysconf("SC_CLK_TCK") / (time.perf_counter() - t0)
        for r in e2e:
            print(f"{'end to end':12} {r['method']:6} {r['threads']:3d} {r['outputs']:12} {_fmt(r['best'])} "
                  f"{_fmt(r['median'])}   track {r['track']:5.2f} s  engine {r['engine']:5.2f} s  "
                  f"total {r['total']:5.2f} s")
        print(f"end to end: 256 realisations, 60 s + warm-up at the plan's dt "
              + ", ".join(f"{r['method']} {r['dt'] * 1e3:.3f} ms ({r['steps']} steps)" for r in e2e
                          if r["threads"] == 1)
              + f"; CPU used by other processes: {others:.2f} cores")
    for r in rows:
        if r["threads"] > 1:
            print(f"  {r['method']} {r['outputs']}: {r['threads']} threads = "
                  f"{r['best'] / one[(r['method'], r['outputs'])]:.2f} x 1 thread")
    if not args.no_compile:
        ct = compile_times()
        print("fresh interpreter [s]: the first call compiles (cold) or loads (warm) the kernel; "
          "the first call of all also starts numba's thread pool")
        for label in ("cold", "warm"):
            c = ct[label]
            print(f"  {label} cache: import numba+kernels {c['import']:5.2f}  first rk4 call {c['rk4']:6.2f}  "
                  f"first exact call {c['exact']:6.2f}  total {c['total']:6.2f}")


if __name__ == "__main__":
    main()
