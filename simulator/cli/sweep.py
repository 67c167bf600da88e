"""``bogie sweep``: every point of a scenario's ``[sweep]`` table, optionally with ensembles, into one file."""

from __future__ import annotations

from simulator.cli.common import common_options, emit
from simulator.cli.common import progress_bar, resolved_scenario, simulation_options, stop_on_signals


def register(sub, name):
    p = sub.add_parser(name, help="evaluate the points of a scenario's [sweep] table (frequency domain; "
                                  "--monte-carlo: ensembles with common random numbers)")
    common_options(p, out=False)
    simulation_options(p)
    p.add_argument("--sweep", dest="sweep_items", action="append", default=[], metavar="KEY=VALUES",
                   help="replace or add a sweep axis, VALUES as in the [sweep] table: a TOML list "
                        "(k_x=[20e6,50e6]) or inline table (speed_km_h={start=50,stop=250,step=50}); repeatable")
    p.add_argument("--monte-carlo", action="store_true",
                   help="also run an ensemble (simulation.realisations) at every point the model can run: "
                        "below the linear critical speed, or anywhere with a nonlinear contact")
    p.add_argument("--comfort", action="store_true",
                   help="also the ride comfort of a vehicle's carbody floor at every point (bogie comfort: Wz and "
                        "a_YP95 predicted and simulated, 5 s windows); printed and in the JSON, not in the sweep file")
    p.add_argument("--out", metavar="SWEEP.h5", help="write the sweep file (format bogie-hunting-sweep)")
    p.add_argument("--resume", action="store_true", help="with --out: complete an interrupted SWEEP.h5.partial")
    p.add_argument("--force", action="store_true", help="with --out: overwrite an existing file")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="with --monte-carlo and a nonlinear contact over a speed axis: the probability of hunting "
                        "against speed, with the linear and the nonlinear critical speed (a bifurcation run)")
    try:  # the Dask options (--scheduler, --local-cluster), when the distributed backend is present
        from simulator.cli.distributed_options import add_cluster_options
    except ImportError:  # pragma: no cover
        pass
    else:
        add_cluster_options(p)
    return p


def _executor(args):
    """The Dask executor the options name (a context manager yielding None for in-process)."""
    import contextlib

    try:
        from simulator.cli.distributed_options import executor_from_args
    except ImportError:  # pragma: no cover
        return contextlib.nullcontext(None)
    return executor_from_args(args, desc="sweep tasks")


def sweep_overrides(scenario, items: list[str]):
    """The scenario with ``--sweep KEY=VALUES`` axes replacing (or added to) its [sweep] table."""
    import dataclasses
    import tomllib

    from simulator.errors import InputError

    if not items:
        return scenario
    table = dict(scenario.sweep)
    for item in items:
        key, sep, raw = item.partition("=")
        key, raw = key.strip(), raw.strip()
        if not sep or not key or not raw:
            raise InputError(f"--sweep {item!r} is malformed; expected KEY=VALUES, e.g. k_x=[20e6,50e6]")
        try:
            value = tomllib.loads(f"v = {raw}")["v"]
        except tomllib.TOMLDecodeError:
            raise InputError(f"--sweep {item!r}: {raw!r} is not a TOML list or inline table, e.g. [20e6, 50e6] "
                             "or {start = 50, stop = 250, step = 50}") from None
        for old in [k for k in table if k == key or _same_key(k, key)]:
            del table[old]
        table[key] = value
    return dataclasses.replace(scenario, sweep=table)


def _same_key(a: str, b: str) -> bool:
    from simulator.scenario import canonical_key

    try:
        return canonical_key(a) == canonical_key(b)
    except Exception:
        return False


def _fmt(v) -> str:
    return v if isinstance(v, str) else f"{v:.6g}"


def table(result, monte_carlo: bool, scenario) -> str:
    import numpy as np

    from simulator.analysis.sweep import sweep_points

    names = [a.name for a in result.axes]
    units = [a.unit for a in result.axes]
    shown = ["speed" if n == "speed_km_h" else n for n in names]  # its unit is in the brackets
    w = [max(12, len(f"{n} [{u}]")) for n, u in zip(shown, units)]
    head = [f"sweep of {int(np.prod(result.shape))} points over {' x '.join(names)} "
            f"({', '.join(str(n) for n in result.shape)}), {scenario['track.psd']} ({scenario.psd_level}), "
            f"PSD convention '{result.convention}', band {scenario['simulation.band_hz'][0]:g}-"
            f"{scenario['simulation.band_hz'][1]:g} Hz"]
    if monte_carlo:
        head.append(f"Monte Carlo: {scenario['simulation.realisations']} realisations x "
                    f"{scenario['simulation.duration_s']:g} s per point, seed {scenario['simulation.seed']}, "
                    "common random numbers")
    cols = " ".join(f"{n + ' [' + u + ']':>{k}}" for n, u, k in zip(shown, units, w))
    linear = scenario.contact.is_linear
    lin = "" if linear else "lin "  # a nonlinear contact: the frequency-domain columns are the linear model's
    # one output order everywhere: centre, front, rear (as predict and simulate); a vehicle's its own
    c0, c1, c2 = _labels(result)
    cols += (f" {lin + 'V_c km/h':>13} {lin + 'stable':>10} {lin + c0:>10} {lin + c1:>9}"
             f" {lin + c2:>9}") if not linear else \
        f" {'V_c km/h':>9} {'stable':>6} {c0:>9} {c1:>9} {c2:>9}"
    hunting = monte_carlo and result.mc_hunting_fraction is not None
    if monte_carlo:
        cols += f" {'MC ' + c0:>17} {'MC ' + c1:>17} {'MC ' + c2:>17}"
    if hunting:
        cols += f" {'hunting [95 % interval]':>24}"
    head.append(cols)
    lines = head
    flat_vc = result.critical_speed.ravel()
    flat_st = result.stable.ravel()
    flat_pr = result.predicted.reshape(-1, 3)
    mc = result.mc_rms.reshape(-1, 3) if monte_carlo else None
    se = result.mc_standard_error.reshape(-1, 3) if monte_carlo else None
    for i, point in enumerate(sweep_points(result.axes)):
        row = " ".join(f"{_fmt(v):>{k}}" for v, k in zip(point.values(), w))
        if linear:
            row += f" {flat_vc[i] * 3.6:9.2f} {'yes' if flat_st[i] else 'NO':>6}"
            row += "".join(f" {flat_pr[i, j]:9.5f}" for j in (0, 1, 2))
        else:
            row += f" {flat_vc[i] * 3.6:13.2f} {'yes' if flat_st[i] else 'NO':>10}"
            row += "".join(f" {flat_pr[i, j]:{k}.5f}" for j, k in ((0, 10), (1, 9), (2, 9)))
        if monte_carlo:
            row += "".join(f" {mc[i, j]:8.5f}+-{se[i, j]:7.5f}" for j in (0, 1, 2))
        if hunting:
            fr, ci = result.mc_hunting_fraction.ravel()[i], result.mc_hunting_ci95.reshape(-1, 2)[i]
            row += f" {100 * fr:6.1f} % [{100 * ci[0]:5.1f}, {100 * ci[1]:5.1f}]"
        lines.append(row)
    mc_note = "; MC = ensemble r.m.s. +- standard error" if monte_carlo else ""
    if tuple(result.channels) != ("centre", "front", "rear"):
        lines.append(f"(r.m.s. lateral acceleration in m/s^2 of {', '.join(result.channels)}; predicted = the "
                     f"frequency-domain r.m.s. (eq. (18) generalised){mc_note}; unstable points: NaN)")
    elif linear:
        lines.append("(r.m.s. lateral acceleration in m/s^2 at the frame centre, above the front wheelset, above "
                     f"the rear one; predicted = eq. (18){mc_note}; unstable points: NaN)")
    else:
        lines.append("(r.m.s. lateral acceleration in m/s^2 at the frame centre, above the front wheelset, above "
                     "the rear one; lin = the linear model (its critical speed, its stability, eq. (18)), a "
                     f"reference only, not a prediction of the nonlinear contact{mc_note}"
                     + ("; hunting = realisations that hunted, docs/model.md" if hunting else
                        "; only --monte-carlo runs the nonlinear contact") + ")")
    return "\n".join(lines)


def _labels(result) -> tuple[str, str, str]:
    """Column labels: the paper's frame points, or a vehicle's outputs by their location (``front``)."""
    ch = tuple(result.channels)
    return ch if ch == ("centre", "front", "rear") else tuple(c.rsplit("_", 1)[-1] for c in ch)


def payload(result, monte_carlo: bool, scenario) -> dict:
    import numpy as np

    from simulator.analysis.sweep import sweep_points

    def num(x):
        x = float(x)
        return x if np.isfinite(x) else None

    points = []
    for i, point in enumerate(sweep_points(result.axes)):
        at = np.unravel_index(i, result.shape)
        d = {"point": i, "values": {result.axes[k].name: v for k, v in enumerate(point.values())},
             "critical_speed_m_s": num(result.critical_speed[at]),
             "critical_speed_km_h": num(result.critical_speed[at] * 3.6), "stable": bool(result.stable[at]),
             "predicted_m_s2": {n: num(result.predicted[at][j]) for j, n in enumerate(result.channels)},
             "peak_frequency_hz": num(result.peak_frequency[at])}
        if monte_carlo:
            d["monte_carlo_m_s2"] = {n: {"rms": num(result.mc_rms[at][j]),
                                         "standard_error": num(result.mc_standard_error[at][j])}
                                     for j, n in enumerate(result.channels)}
        if monte_carlo and result.mc_hunting_fraction is not None:
            d["hunting"] = {"fraction": num(result.mc_hunting_fraction[at]),
                            "ci95": [num(v) for v in result.mc_hunting_ci95[at]]}
        points.append(d)
    model = {} if scenario.contact.is_linear else {
        "model": "nonlinear contact",
        "note": "critical_speed_*, stable and predicted_m_s2 are the linear model's, a reference only"}
    return {**model,
            "axes": [{"name": a.name, "key": a.key, "unit": a.unit, "values": list(a.values)} for a in result.axes],
            "shape": list(result.shape), "convention": result.convention, "psd": scenario["track.psd"],
            "level": scenario.psd_level, "band_hz": list(scenario["simulation.band_hz"]),
            "monte_carlo": monte_carlo,
            "realisations": scenario["simulation.realisations"] if monte_carlo else 0,
            "period_m": result.period_m, "points": points}


def run(args) -> int:
    from pathlib import Path

    from simulator.errors import InputError
    from simulator.analysis.sweep import parse_sweep, run_sweep, sweep_channels

    if getattr(args, "outputs", None) is not None:  # (it was silently ignored: issue 28)
        raise InputError(f"--outputs {args.outputs!r}: a sweep computes its vehicle's three default accelerations "
                         "(the sweep file's layout); --outputs is for predict, simulate, validate and export")
    s = sweep_overrides(resolved_scenario(args), args.sweep_items)
    axes = parse_sweep(s.sweep, s)
    if args.monte_carlo and any(a.key == "simulation.realisations" for a in axes):
        raise InputError("[sweep] simulation.realisations cannot vary in a --monte-carlo sweep (every point "
                         "holds the same realisations); set it with --realisations")
    if args.resume and not args.out:
        raise InputError("--resume needs --out SWEEP.h5")
    if args.comfort:
        from simulator.analysis.comfort import floor_points

        floor_points(s.vehicle_model)  # a vehicle with a carbody floor, refused in one line before any run
        if args.resume:
            raise InputError("--comfort is not stored in the sweep file: it cannot be resumed (drop --resume)")
    if args.plot:
        if not args.monte_carlo or s.contact.is_linear or not any(a.key == "speed_km_h" for a in axes):
            raise InputError("--plot draws the probability of hunting: it needs --monte-carlo, a nonlinear contact "
                             "(--nonlinear) and a speed_km_h axis in [sweep]")
        from simulator.io.files import check_figure_path

        check_figure_path(args.plot, force=args.force, what="--plot")
    writer = None
    mc_done = None
    if args.out:
        if Path(args.out).suffix.lower() not in (".h5", ".hdf5"):
            raise InputError(f"--out {args.out!r}: a sweep file must end in .h5")
        from simulator.io.sweeps import SweepWriter

        writer = SweepWriter(
            args.out, axes, scenario_text=s.to_toml(), convention=s["track.convention"],
            monte_carlo=args.monte_carlo, realisations=s["simulation.realisations"],
            attrs={"psd": s["track.psd"], "level": s.psd_level, "band_hz": list(s["simulation.band_hz"]),
                   "seed": s["simulation.seed"], "speed_unit": "km/h (axis speed_km_h); m/s elsewhere"},
            force=args.force, resume=args.resume, channels=sweep_channels(s))
        if args.resume:
            mc_done = writer.mc_done()
    total = 1
    for a in axes:
        total *= len(a.values)
    bar = progress_bar(args, total, "points")
    if bar is not None:
        bar.unit = "point"

    def progress(done, n):
        if bar is not None:
            bar.n = done
            bar.refresh()

    points_written = []

    def on_point(*a):
        writer.write_point(*a)
        points_written.append(1)

    try:
        with stop_on_signals() as interrupted, _executor(args) as executor:
            if executor is not None and args.threads is not None:
                raise InputError("--threads is for in-process runs; a worker's numba threads are its "
                                 "NUMBA_NUM_THREADS (docs/distributed.md)")
            result = run_sweep(s, monte_carlo=args.monte_carlo, executor=executor, progress=progress,
                               threads=args.threads, mc_done=mc_done,
                               on_point=on_point if writer is not None else None,
                               interrupted=interrupted)
            comfort_rows = _comfort(s, executor, args.threads) if args.comfort else None
        if writer is not None:
            writer.finish(result)
    except BaseException:
        if writer is not None:
            # A failure before any point (an unreachable scheduler, bad input) leaves nothing to resume.
            writer.abort(keep=bool(points_written) or bool(args.resume))
        raise
    finally:
        if bar is not None:
            bar.close()
    out = payload(result, args.monte_carlo, s)
    text = table(result, args.monte_carlo, s)
    if comfort_rows is not None:
        out["comfort"] = comfort_rows
        text += "\n" + comfort_table(comfort_rows)
    if executor is not None:
        out["distributed"] = executor.report.as_dict()
        text += "\n" + executor.report.summary()
    if args.out:
        out["out"] = args.out
        text += f"\nwrote {args.out}"
    if args.plot:
        out["plot"] = _hunting_plot(args.plot, result, s, args)
        text += f"\nwrote {args.plot}"
    emit(args, out, text)
    return 0


def _comfort(scenario, executor, threads) -> list:
    """Every point's comfort (:func:`simulator.analysis.comfort.comfort_task`), in process or by the executor."""
    import dataclasses

    from simulator.analysis.comfort import comfort_task
    from simulator.analysis.sweep import _serial, parse_sweep, sweep_points

    base = dataclasses.replace(scenario, sweep={}).to_toml()
    calls = [(base, o) for o in sweep_points(parse_sweep(scenario.sweep, scenario))]
    if executor is None:  # in process, each point polls for a signal between its chunks, and after it
        import functools

        from simulator import interrupts

        return _serial(functools.partial(comfort_task, threads=threads, interrupted=interrupts.requested), calls)
    return executor(comfort_task, calls)


def comfort_table(rows: list) -> str:
    """Wz and a_YP95 of every sweep point and floor point, predicted / simulated."""
    lines = ["ride comfort (bogie comfort; Wz = 4.42 a_w^0.3 of the Sperling-weighted r.m.s., a_YP95 of the W_d-"
             "weighted 5 s windows; predicted / simulated)",
             f"{'point':>30} {'floor':>7} | {'Wz pred':>8} {'sim':>7} | {'aYP95 pred':>10} {'sim':>8} m/s^2"]

    def num(x, fmt):
        return "-" if x is None else format(x, fmt)

    for r in rows:
        where = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                          for k, v in r["overrides"].items())
        if not r["stable"]:
            lines.append(f"{where:>30} not run: {'; '.join(r['notes'])}")
            continue
        for loc, f in r["floor"].items():
            wz, ap = f["sperling_wz"], f["a_yp95_m_s2"]
            lines.append(f"{where:>30} {loc:>7} | {num(wz['predicted'], '8.3f')} {num(wz['simulated'], '7.3f')} | "
                         f"{num(ap['predicted'], '10.4f')} {num(ap['simulated'], '8.4f')}")
    return "\n".join(lines)


def _hunting_plot(path, result, scenario, args=None) -> dict:
    """The probability of hunting against speed (every other axis at its first value), both critical speeds."""
    import numpy as np

    from simulator.analysis.bifurcation import bifurcation
    from simulator.plotting import plot_hunting_probability

    k = [a.key for a in result.axes].index("speed_km_h")
    sel = tuple(slice(None) if j == k else 0 for j in range(len(result.axes)))
    speeds = np.asarray(result.axes[k].values, dtype=float)
    frac, ci = result.mc_hunting_fraction[sel], result.mc_hunting_ci95[sel]
    first = {a.key: a.values[0] for j, a in enumerate(result.axes) if j != k}
    s = scenario.with_overrides(first) if first else scenario
    vc = result.critical_speed[sel][0] * 3.6
    top = max(float(speeds.max()), 1.1 * vc if np.isfinite(vc) else float(speeds.max()))
    grid = np.arange(max(20.0, 0.5 * float(speeds.min())), top + 5.0, 5.0)
    from simulator.cli.common import progress

    with progress(args, "bifurcation speeds", 2 * len(grid)) as step:  # (5 s silent after the sweep: issue 28)
        b = bifurcation(s.vehicle_model, s.contact, grid / 3.6, progress=step).as_dict()
    label = f"{s['track.psd']} ({s.psd_level}), {s['simulation.realisations']} x {s['simulation.duration_s']:g} s"
    plot_hunting_probability(path, speeds, frac, ci, b["linear_critical_speed_km_h"],
                             b["nonlinear_critical_speed_km_h"], label)
    return {"file": str(path), "linear_critical_speed_km_h": b["linear_critical_speed_km_h"],
            "nonlinear_critical_speed_km_h": b["nonlinear_critical_speed_km_h"]}
