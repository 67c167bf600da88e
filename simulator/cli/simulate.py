"""``bogie simulate``: a time-domain ensemble, its statistics, optionally its histories in HDF5."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, resolved_scenario, run_with_progress, simulation_options


def register(sub, name):
    p = sub.add_parser(name, help="run a time-domain ensemble and compare it with the frequency domain")
    common_options(p)
    simulation_options(p)
    p.add_argument("--store", choices=("histories", "statistics", "all"), default="histories",
                   help="with --out: the outputs and inputs in full (default), statistics only, "
                        "or also the 12 states (displacements and velocities)")
    p.add_argument("--float32", action="store_true", help="with --out: store histories in float32")
    p.add_argument("--compress", action="store_true", help="with --out: gzip + shuffle (slower)")
    p.add_argument("--resume", action="store_true", help="with --out: continue an interrupted RUN.h5.partial")
    p.add_argument("--force", action="store_true", help="with --out: overwrite an existing file")
    from simulator.cli.distributed_options import add_cluster_options

    add_cluster_options(p)
    return p


def _fmt(v: float) -> str:
    """A number in 5 significant digits (the outputs span 1e-5 to 1e4 in their units)."""
    return f"{v:.5g}" if v == v else "nan"


def _quality_lines(plan) -> list[str]:
    """The spectrum's D1/D2 standard deviations (and its scaling); a measured run names them as assumed."""
    from simulator.track.quality import report_lines

    lines = report_lines(plan.psd)
    if plan.track_method == "measured":
        lines[0] += " (of the spectrum the prediction assumes, not of the measured profile)"
    return lines


def table(result) -> str:
    d = result.as_dict()
    p = result.plan
    lines = [
        f"ensemble at {d['speed_km_h']:.6g} km/h: {d['realisations']} realisations x {d['duration_s']:g} s "
        f"(warm-up {d['warm_up_s']:.3g} s), {d['method']} dt = {d['dt_s'] * 1e3:.4g} ms, "
        f"track {p.track_method}, {d['psd']} ({d['level']}), convention '{d['convention']}'",
        f"band {d['band_hz'][0]:.4g}-{d['band_hz'][1]:.4g} Hz ({d['statistics_filter']})",
        *_quality_lines(p),
    ]
    if not p.linear:
        who = "the paper's bogie" if p.vehicle_model is None else f"vehicle {p.vehicle_model.vehicle.name}"
        lines.insert(1, f"model: {who} with a nonlinear contact ({p.contact.description}"
                        f"{' on every wheelset' if p.vehicle_model is not None else ''})")
    ref, ratio_head = ("predicted", "sim/pred") if p.linear else ("linear ref", "sim/lin")
    pred = (lambda r: r["predicted"]) if p.linear else (lambda r: r["linear_reference"] or float("nan"))
    acc_only = all(o.quantity == "frame_acceleration" for o in p.outputs)
    if acc_only:
        # The paper's table: r.m.s. acceleration at the frame's points (m/s^2).
        lines.append(f"{'r.m.s. acceleration':>22} {'simulated':>11} {'std err':>9} {ref:>11} "
                     f"{ratio_head:>9}")
        for o in p.outputs:
            r = d["outputs"][o.name]["rms"]
            ratio = r["simulated"] / pred(r) if pred(r) else float("nan")
            lines.append(f"{o.location:>22} {r['simulated']:11.5f} {r['standard_error']:9.5f} "
                         f"{pred(r):11.5f} {ratio:9.4f}")
    else:
        w = max(len(o.name) for o in p.outputs)
        lines.append(f"{'r.m.s.':>{w}} {'unit':>6} {'simulated':>11} {'std err':>10} {ref:>11} "
                     f"{ratio_head:>9}")
        for o in p.outputs:
            r = d["outputs"][o.name]["rms"]
            ratio = r["simulated"] / pred(r) if pred(r) else float("nan")
            lines.append(f"{o.name:>{w}} {o.unit:>6} {_fmt(r['simulated']):>11} {_fmt(r['standard_error']):>10} "
                         f"{_fmt(pred(r)):>11} {ratio:9.4f}")
    if p.linear:
        lines.append("(m/s^2; predicted = eq. (18) over the same band)" if acc_only else
                     "(predicted = the frequency-domain r.m.s. over the same band, eq. (18) generalised)")
    else:
        lines.append("(linear ref = the linear model's frequency-domain r.m.s.: a reference beside the nonlinear "
                     "result, not a validation)")
        h = d.get("hunting")
        if h:
            lines.append(f"hunting: {h['hunted']} of {h['realisations']} realisations ({100 * h['fraction']:.3g} %, "
                         f"95 % interval {100 * h['ci95'][0]:.3g}-{100 * h['ci95'][1]:.3g} %)"
                         + (f", median onset {h['median_onset_s']:.3g} s" if h["median_onset_s"] is not None else "")
                         + f"; {h['rule']}")
            e = h.get("flange_contact_episodes")
            if e:
                lines.append(f"flange-contact episodes: {e['count']} of {h['realisations']} realisations "
                             f"({100 * e['fraction']:.3g} %, 95 % interval {100 * e['ci95'][0]:.3g}-"
                             f"{100 * e['ci95'][1]:.3g} %); rule: {e['rule']}"
                             + (f"; the continuations took {h['continuation']['cost_s']:.3g} s"
                                if h.get("continuation") else ""))
    if d.get("stop_time_s") is not None:
        stops = d["stop_time_s"]
        stopped = [(i, t) for i, t in enumerate(stops) if t is not None]
        lines.append(f"stopped at the flange clearance: {len(stopped)} of {len(stops)} realisations"
                     + (": " + ", ".join(f"{i} at {t:.4g} s" for i, t in stopped[:20])
                        + (", ..." if len(stopped) > 20 else "") if stopped else "")
                     + " (from the end of the warm-up; their histories are NaN from there)")
    lines += [f"note: {n}" for n in d["notes"]]
    lines += [f"warning: {w}" for w in d["warnings"]]
    return "\n".join(lines)


def run(args) -> int:
    import sys
    from pathlib import Path

    from simulator.cli.distributed_options import distributed_requested
    from simulator.engine.plan import plan_from_scenario
    from simulator.errors import InputError

    s = resolved_scenario(args)
    if args.out and Path(args.out).suffix.lower() not in (".h5", ".hdf5"):
        raise InputError(f"--out {args.out!r}: a run file must end in .h5")
    if args.resume and not args.out:
        raise InputError("--resume needs --out RUN.h5")
    if distributed_requested(args):
        return _run_distributed(args, s)
    plan = plan_from_scenario(s, allow_unstable=args.allow_unstable)
    size = _planned_size(args, plan, s)
    from simulator.workflows.runs import RunOutput

    output = RunOutput(args.out, args.store, args.float32, args.compress, args.force, args.resume) \
        if args.out else None

    def on_open(writer):
        if not args.quiet and size > 1e9:
            print(f"bogie: the run file will be about {size / 1e9:.1f} GB", file=sys.stderr)

    result, _ = run_with_progress(args, plan, output, on_open=on_open)
    payload = result.as_dict()
    text = table(result)
    if args.out:
        payload["out"] = args.out
        text += f"\nwrote {args.out} ({result.completed} realisations, store {args.store}" + \
            (", float32" if args.float32 else "") + ")"
    emit(args, payload, text)
    return 0


def _planned_size(args, plan, s) -> float:
    """The run file's planned size [bytes] (0 without --out), refused before the file exists when it is
    larger than the free space where it goes."""
    if not args.out:
        return 0.0
    from simulator.engine.resources import check_disk
    from simulator.io.runs import RunWriter

    size = RunWriter.planned_size_bytes(plan.realisations, plan.n_record, args.store, args.float32, plan.outputs)
    if not args.resume:  # a resume needs only what is left: the writer's block guard sees to it
        check_disk(size, args.out, allow_large=s["simulation.allow_large"])
    return size


def _run_distributed(args, s) -> int:
    """On a Dask cluster. Histories: each task writes a part file beside --out, assembled here."""
    import sys

    from simulator.cli.distributed_options import executor_from_args
    from simulator.engine.plan import plan_from_scenario
    from simulator.errors import InputError

    if args.resume:
        raise InputError("--resume is for in-process runs; a run on --scheduler/--local-cluster starts again")
    if args.threads is not None:
        raise InputError("--threads is for in-process runs; a worker's numba threads are its "
                         "NUMBA_NUM_THREADS (docs/distributed.md)")
    plan = plan_from_scenario(s, allow_unstable=args.allow_unstable)
    size = _planned_size(args, plan, s)
    from simulator.workflows.distributed import distributed_ensemble, distributed_run_file

    with executor_from_args(args, desc="blocks") as executor:
        if args.out:
            if not args.quiet and size > 1e9:
                print(f"bogie: the run file will be about {size / 1e9:.1f} GB (its blocks pass through "
                      f"{args.out}.parts/ first)", file=sys.stderr)
            result = distributed_run_file(s, executor, args.out, plan=plan, store=args.store,
                                          float32=args.float32, compression="gzip" if args.compress else None,
                                          force=args.force, allow_unstable=args.allow_unstable)
        else:
            result = distributed_ensemble(s, executor, allow_unstable=args.allow_unstable, plan=plan)
    payload = result.as_dict()
    payload["distributed"] = executor.report.as_dict()
    text = table(result) + "\n" + executor.report.summary()
    if args.out:  # what was written, as in process (issue 28)
        payload["out"] = args.out
        text += f"\nwrote {args.out} ({result.completed} realisations, store {args.store}" + \
            (", float32" if args.float32 else "") + ")"
    emit(args, payload, text)
    return 0
