"""``bogie comfort``: ride comfort of the carbody floor (Sperling's Wz, EN 12299 a_YP95), predicted and simulated."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, parse_speeds, resolved_scenario, simulation_options


def register(sub, name):
    p = sub.add_parser(name, help="ride comfort of the carbody floor per speed: Sperling's Wz and the EN 12299 "
                                  "a_YP95 (W_d), predicted from the frequency domain and simulated")
    common_options(p, speed=False, out=False)
    simulation_options(p, outputs=False, allow_unstable=False)
    p.add_argument("--speeds", default="100:250:10", metavar="START:STOP:STEP",
                   help="speeds in km/h, inclusive (default 100:250:10)")
    p.add_argument("--window", type=float, default=5.0, metavar="SECONDS",
                   help="EN 12299 window of the W_d r.m.s. values (default 5 s); the record is --duration "
                        "(simulation.duration_s; EN 12299 takes 300 s)")
    p.add_argument("--out", metavar="FILE.h5", help="write the comfort file (format bogie-hunting-comfort)")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="Wz and a_YP95 against speed, predicted and simulated, with the comfort classes")
    p.add_argument("--force", action="store_true", help="with --out, --plot: overwrite existing files")
    return p


def _num(v, width=7, prec=3):
    return f"{'-':>{width}}" if v is None else f"{v:{width}.{prec}f}"


def table(d: dict) -> str:
    st = d["settings"]
    first = next((p for p in d["points"] if p["stable"]), None)
    lines = [f"ride comfort of the carbody floor ({d['vehicle']}, {d['model']}), {st['psd']} ({st['level']}), "
             f"convention '{st['convention']}', {st['realisations']} realisations x {st['duration_s']:g} s, "
             f"seed {st['seed']}"]
    if first is not None:
        lines.append(f"  windows of {first['window_s']:.4g} s ({first['windows']} per record; the filters' "
                     f"{first['settling_s']:.3g} s settling simulated before the record and discarded)")
    lines.append(f"{'km/h':>7} {'floor':>7} | {'Wz pred':>7} {'Wz sim':>7} {'[95 % interval]':>15} | "
                 f"{'aYP95 pred':>10} {'sim':>7} {'[95 % interval]':>15} m/s^2 | {'N_MV,y':>6}")
    for p in d["points"]:
        if not p["stable"]:
            lines.append(f"{p['speed_km_h']:7.1f} not computed: {'; '.join(p['notes'])}")
            continue
        for key, c in p["floor"].items():
            wz, a = c["sperling_wz"], c["a_yp95_m_s2"]
            lines.append(f"{p['speed_km_h']:7.1f} {key:>7} | {_num(wz['predicted'])} {_num(wz['simulated'])} "
                         f"[{_num(wz['ci95'][0], 6)}, {_num(wz['ci95'][1], 6)}] | {_num(a['predicted'], 10, 4)} "
                         f"{_num(a['simulated'], 7, 4)} [{_num(a['ci95'][0], 6, 4)}, {_num(a['ci95'][1], 6, 4)}]"
                         f"       | {_num(c['nmv_lateral']['simulated'], 6, 2)}")
    lines.append("(Wz = 4.42 a_w^0.3 of the Sperling-weighted r.m.s.; aYP95 = 95th percentile of the W_d-weighted "
                 "window r.m.s. values, predicted as its expectation for the record's windows (chi-square "
                 "approximation); N_MV,y = 6 aYP95, the lateral term of N_MV only; intervals: Student t over the "
                 "realisations)")
    lines.append("classes (recalled, not confirmed): Sperling Wz 1 very good, 2 good, 3 satisfactory, 4 acceptable "
                 "for running, 4.5 not acceptable; N_MV < 1.5 very comfortable, 1.5-2.5 comfortable, 2.5-3.5 "
                 "medium, 3.5-4.5 uncomfortable, > 4.5 very uncomfortable")
    notes = sorted({n for p in d["points"] for n in p["notes"] if p["stable"]})
    lines += [f"note: {n}" for n in notes]
    return "\n".join(lines)


def run(args) -> int:
    from pathlib import Path

    from simulator.analysis.comfort import comfort, floor_points
    from simulator.cli.common import progress as bar_of, stop_on_signals
    from simulator.errors import InputError
    from simulator.io.files import check_figure_path, check_output_path

    s = resolved_scenario(args)
    speeds = parse_speeds(args.speeds)
    floor_points(s.vehicle_model)  # a vehicle without a carbody: one line before anything else
    if args.out:
        if Path(args.out).suffix.lower() not in (".h5", ".hdf5"):
            raise InputError(f"--out {args.out!r}: the comfort file must end in .h5")
        check_output_path(args.out, force=args.force)
    if args.plot:
        check_figure_path(args.plot, force=args.force)
    with bar_of(args, "speeds", len(speeds)) as step, stop_on_signals() as interrupted:
        study = comfort(s, [v / 3.6 for v in speeds], args.window, threads=args.threads, progress=step,
                        interrupted=interrupted, keep_raw=bool(args.out))
    d = study.as_dict()
    text = table(d)
    written = []
    if args.out:
        from simulator.io.comfort_files import write_comfort

        write_comfort(args.out, d, [p.raw for p in study.points], {"scenario": study.scenario_text},
                      force=args.force)
        written.append(str(args.out))
    if args.plot:
        from simulator.plotting import plot_comfort

        plot_comfort(args.plot, [(f"{d['vehicle']}, {d['settings']['psd']} ({d['settings']['level']}), "
                                  f"{d['model']}", d)])
        written.append(str(args.plot))
    if written:
        d["out"] = written
        text += "\nwrote " + " and ".join(written)
    emit(args, d, text)
    return 0
