"""``bogie assess``: running stability as EN 14363 assesses it, per speed, on simulated ensembles."""

from __future__ import annotations

import argparse

from simulator.cli.common import common_options, emit, parse_speeds, resolved_scenario, simulation_options


def register(sub, name):
    p = sub.add_parser(name, help="running-stability assessment (EN 14363 as recalled): band-passed sliding r.m.s. "
                                  "of the frame acceleration and the guiding force against their limits, per speed")
    common_options(p, speed=False, out=False)
    simulation_options(p, outputs=False, allow_unstable=False)
    p.add_argument("--speeds", default="100:250:10", metavar="START:STOP:STEP",
                   help="speeds in km/h, inclusive (default 100:250:10)")
    p.add_argument("--assessment", dest="assessment", choices=("simplified", "normal", "both"), default="both",
                   help="the EN 14363 method: simplified, frame acceleration above the wheelsets; normal, guiding "
                        "force Sigma Y; both (default)")
    # (the integrator is --method, as in every command; --integrator was its name here: issue 28)
    p.add_argument("--integrator", dest="old_integrator", help=argparse.SUPPRESS)
    p.add_argument("--out", metavar="FILE.h5", help="write the sliding-r.m.s. records (format bogie-hunting-assessment)")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="draw the largest sliding r.m.s. and the exceedances against speed to FILE; the suffix is "
                        "the format")
    p.add_argument("--format", help=argparse.SUPPRESS)  # (its figure was FILE.png beside --out: issue 28)
    p.add_argument("--force", action="store_true", help="with --out / --plot: overwrite existing files")
    p.add_argument("--per-realisation", action="store_true",
                   help="with --json: each realisation's largest sliding r.m.s., its signal and position")
    return p


def _fmt_num(v, scale=1.0, width=8, prec=3):
    return f"{'-':>{width}}" if v is None else f"{v * scale:{width}.{prec}f}"


def table(d: dict) -> str:
    first = next((p for p in d["points"] if p["stable"]), d["points"][0])
    st = d["settings"]
    lines = [f"running-stability assessment ({d['model']}; EN 14363 criteria as recalled, docs/assessment.md)",
             f"  band-pass f0 +- {st['band_half_width_hz']:g} Hz: Butterworth, order {st['filter_order']} per pass, "
             "forward and backward (zero phase)",
             f"  sliding r.m.s. over {st['window_m']:g} m in {st['step_m']:g} m steps; limits "
             f"{first['limits']['frame_acceleration_m_s2']:.3g} m/s^2 (frame acceleration), "
             f"{first['limits']['guiding_force_n'] / 1e3:.4g} kN (Sigma Y, alpha = {st['alpha']:g})"]
    crit = [(k, lab, sc) for k, lab, sc in (("frame_acceleration", "frame acceleration [m/s^2]", 1.0),
                                            ("guiding_force", "guiding force Sigma Y [kN]", 1e-3))
            if any(k in p for p in d["points"])]
    w = 7 + 1 + 8 + 1 + 8 + 1 + 23
    lines.append(f"{'':>14}" + "".join(f" | {lab:^{w}}" for _, lab, _ in crit))
    nonlinear = d["model"] != "linear"
    lines.append(f"{'km/h':>7} {'f0 Hz':>6}" + "".join(
        f" | {'pred':>7} {'mean max':>8} {'p99 max':>8} {'exceed [95 % interval]':>23}" for _ in crit) + " | passed"
        + (" | hunted" if nonlinear else ""))
    for p in d["points"]:
        row = f"{p['speed_km_h']:7.1f} {_fmt_num(p['f0_hz'], 1, 6, 2)}"
        if not p["stable"]:
            lines.append(row + " | not assessed: at or above the linear critical speed (not passed)")
            continue
        for k, _, sc in crit:
            c = p[k]
            pred = max(c["predicted_rms"].values()) if c["predicted_rms"] else None
            ci = c["exceedance_ci95"]
            row += (f" | {_fmt_num(pred, sc, 7)} {_fmt_num(c['max_sliding_rms'], sc)} "
                    f"{_fmt_num(c['p99_max_sliding_rms'], sc)} {100 * c['exceedance_fraction']:6.1f} % "
                    f"[{100 * ci[0]:5.1f}, {100 * ci[1]:5.1f}]")
        h = p.get("hunting")
        lines.append(row + f" | {'yes' if p['passed'] else 'NO':>6}"
                     + (f" | {100 * h['fraction']:5.1f} %" if nonlinear and h else ""))
    lines.append("(pred: frequency-domain r.m.s. of the band-passed signal at the larger wheelset, linear model "
                 "only; mean max, p99 max: ensemble mean and 99th percentile of each realisation's largest sliding "
                 "r.m.s.; exceed: realisations whose largest sliding r.m.s. is above the limit; passed: p99 max "
                 "below the limit for every criterion" + ("; hunted: realisations that hunted, docs/model.md"
                                                          if nonlinear else "") + ")")
    notes = sorted({n for p in d["points"] for n in p["notes"]})
    lines += [f"note: {n}" for n in notes]
    return "\n".join(lines)


def run(args) -> int:
    import numpy as np
    from pathlib import Path

    from simulator.analysis.assessment import CRITERIA, assess, criterion_outputs
    from simulator.cli.common import progress as bar_of, stop_on_signals
    from simulator.errors import InputError
    from simulator.io.files import check_figure_path, check_output_path

    if args.old_integrator is not None:
        raise InputError(f"--integrator {args.old_integrator!r}: the integrator is --method (rk4|exact), as in every "
                         "command; the EN 14363 method is --assessment (simplified|normal|both)")
    s = resolved_scenario(args)
    speeds = parse_speeds(args.speeds)
    if args.format is not None:
        raise InputError(f"--format {args.format!r}: the figure is --plot FILE.png|pdf|svg (its suffix is the format), "
                         "as in every command that draws one figure; --out writes the assessment file alone")
    if args.out:
        out = Path(args.out)
        if out.suffix.lower() not in (".h5", ".hdf5"):
            raise InputError(f"--out {args.out!r}: the assessment file must end in .h5")
        check_output_path(out, force=args.force)
    if args.plot:
        check_figure_path(args.plot, force=args.force, what="--plot")
    with bar_of(args, "speeds", len(speeds)) as step, stop_on_signals() as interrupted:
        result = assess(s, [v / 3.6 for v in speeds], args.assessment, threads=args.threads, progress=step,
                        interrupted=interrupted)
    d = result.as_dict(per_realisation=args.per_realisation)
    text = table(d)
    if args.out:
        from simulator.io.assessments import write_assessment

        keys = {CRITERIA[m][0]: CRITERIA[m] for m in result.methods}
        n_signals = {CRITERIA[m][0]: len(criterion_outputs(s.vehicle_model, m)) for m in result.methods}
        points, summaries = [], {}
        for key, (_, _, unit, limit_key) in keys.items():
            summaries[key] = {"unit": unit, "limit": result.points[0].limits[limit_key],
                              **{k: [] for k in ("max_sliding_rms", "p99_max_sliding_rms", "exceedance_fraction",
                                                 "exceedance_ci95", "predicted_rms")}}
        for p, pd in zip(result.points, d["points"]):
            rec = {"speed_m_s": p.speed, "stable": p.stable, "f0_hz": p.f0_hz, "band_hz": list(p.band_hz)}
            for m, c in p.criteria.items():
                rec[c.key] = {"sliding_rms": c.sliding_rms, "window_centre_m": c.window_centre_m,
                              "outputs": list(c.outputs)}
            for key, sm in summaries.items():
                c = pd.get(key)
                for k in ("max_sliding_rms", "p99_max_sliding_rms", "exceedance_fraction"):
                    sm[k].append(np.nan if c is None else c[k])
                sm["exceedance_ci95"].append([np.nan, np.nan] if c is None else c["exceedance_ci95"])
                sm["predicted_rms"].append([np.nan] * n_signals[key] if c is None or c["predicted_rms"] is None
                                           else list(c["predicted_rms"].values()))
            points.append(rec)
        st = result.points[0].settings
        write_assessment(args.out, points, summaries,
                         {"scenario": result.scenario_text, "model": result.model, "methods": list(result.methods),
                          "window_m": st.window_m, "step_m": st.step_m, "band_half_width_hz": st.half_width_hz,
                          "filter_order": st.order, "alpha": st.alpha, "speeds_km_h": list(speeds)},
                         force=args.force)
        d["out"] = str(args.out)
    if args.plot:
        from simulator.plotting import plot_assessment

        plot_assessment(args.plot, [(f"{s['track.psd']} ({s['track.level']}), {result.model}", d)])
        d["plot"] = str(args.plot)
    written = [d[k] for k in ("out", "plot") if k in d]
    if written:
        text += "\nwrote " + " and ".join(written)
    emit(args, d, text)
    return 0
