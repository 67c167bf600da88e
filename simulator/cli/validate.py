"""``bogie validate``: check a run (file or fresh) against the frequency-domain solution."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, parse_speeds, simulation_options
from simulator.io.files import FIGURE_FORMATS


def register(sub, name):
    p = sub.add_parser(name, help="cross-validate an ensemble (RUN.h5 or a fresh run) against eq. (18)")
    common_options(p)
    simulation_options(p)
    p.add_argument("--report", metavar="DIR",
                   help="write plots to DIR: psd (each PSD with its 99 %% chi-square band, and estimate / reference "
                        "against the band), rms; with --speeds speed_sweep")
    p.add_argument("--format", choices=FIGURE_FORMATS, default="png",
                   help="format of the --report plots (default png, 300 dpi)")
    p.add_argument("--speeds", metavar="START:STOP:STEP",
                   help="km/h, inclusive: validate at each speed (points at or above V_c are skipped)")
    return p


def _linear_only(scenario) -> None:
    from simulator.errors import InputError

    if not scenario.contact.is_linear:
        raise InputError(f"bogie validate checks the linear model against its frequency-domain solution; a nonlinear "
                         f"contact ({scenario.contact.description}) has none: run it with bogie simulate, whose "
                         "table shows the linear model's values as a reference")


def fresh_validation(args, scenario, out=None):
    from simulator.analysis.validation import validate
    from simulator.cli.common import run_with_progress
    from simulator.engine.plan import plan_from_scenario
    from simulator.workflows.runs import RunOutput

    _linear_only(scenario)
    plan = plan_from_scenario(scenario)
    output = RunOutput(out, getattr(args, "store", "histories")) if out else None
    result, acc = run_with_progress(args, plan, output, welch=True)
    report = validate(plan, result.mean_square, acc.freqs, acc.mean_psd, acc.nperseg, acc.segments,
                      predicted=result.predicted, decimation=acc.decimation)
    return plan, result, report


def file_validation(path):
    """(plan, report, integrity problems) of a run file: checked against itself and its scenario, its
    statistics recomputed from its histories where it stores them (simulator.analysis.recompute)."""
    import dataclasses

    import numpy as np

    from simulator.analysis.recompute import (compare_derived, compare_statistics, has_histories,
                                              statistics_from_histories)
    from simulator.analysis.validation import validate
    from simulator.engine.plan import plan_from_scenario
    from simulator.errors import InputError
    from simulator.io.runs import open_run
    from simulator.scenario import parse_scenario

    with open_run(path, require_statistics=False) as runf:
        scenario = parse_scenario(runf.scenario_text, f"{path} (scenario)", opens_files=False)
        table = runf.psd_table  # read (and checked) once
        if table is not None:  # a tabulated spectrum: the table stored with the run
            scenario = dataclasses.replace(scenario, psd_table=table)
        _linear_only(scenario)
        plan = plan_from_scenario(scenario)
        export = "export_of" in runf.metadata  # a selection of a run: its scenario describes the source
        if export:
            export = _check_export(path, runf, plan)
        if not export:
            _check_against_scenario(path, runf, plan)
        stored = runf.statistics
        problems: list[str] = []
        stats, why = None, ""
        if has_histories(runf, plan) and not export:
            try:
                stats = statistics_from_histories(runf, plan, stored)
            except InputError as exc:
                why = f" (its histories could not be re-estimated: {exc})"
        if stats is not None:
            if "mean_square" in stored:
                problems = compare_statistics(stored, stats, str(runf.metadata.get("history_dtype", "float64")))
                # every stored figure validate could be taken to vouch for: derived again, from the stored
                # mean squares (just compared with the histories' own; a float32 file's recomputed ones
                # differ from the engine's float64 sums by ~1e-8, beyond rms's 1e-9)
                problems += compare_derived(stored, np.asarray(stored["mean_square"], dtype=float), plan)
            source = "recomputed from the stored histories" + (" (no statistics group)" if "mean_square" not in stored
                                                               else "; the stored statistics agree" if not problems
                                                               else "; the stored statistics DISAGREE")
        else:
            stats = stored
            if "welch_psd" not in stats:
                raise InputError(f"{path}: the run file holds neither histories nor Welch statistics to validate")
            if not export and "mean_square" in stored:
                problems = compare_derived(stored, stored["mean_square"], plan)
            source = "as stored " + (why or ("(an export: the source run's statistics)" if export else
                                            "(the file holds no histories to recompute them from)"))
        report = validate(plan, stats["mean_square"], stats["welch_frequency"], stats["welch_psd"],
                          int(stats["welch_nperseg"]), int(stats["welch_segments"]),
                          decimation=int(stats.get("welch_decimation", 1)))
    return plan, report, problems, source


#: Options that change a scenario or a fresh run: a run file is validated as it was run.
_RUN_OPTIONS = (("overrides", "--set"), ("speed", "--speed"), ("psd", "--psd"), ("level", "--level"),
                ("convention", "--convention"), ("realisations", "--realisations"), ("duration", "--duration"),
                ("seed", "--seed"), ("integrator", "--method"), ("dt", "--dt"), ("warm_up", "--warm-up"),
                ("outputs", "--outputs"), ("nonlinear", "--nonlinear"), ("allow_large", "--allow-large"),
                ("allow_unstable", "--allow-unstable"), ("speeds", "--speeds"), ("out", "--out"))


def _refuse_run_options(args) -> None:
    """One line for scenario or run options given with a run file (they were silently ignored)."""
    from simulator.errors import InputError

    given = [flag for dest, flag in _RUN_OPTIONS if getattr(args, dest, None) not in (None, False, [], ())]
    if given:
        raise InputError(f"{', '.join(given)}: not for a run file ({args.scenario}), which is validated as it was "
                         "run from the scenario stored in it; give a scenario to validate a fresh run")


def _check_export(path, runf, plan) -> bool:
    """An export's attributes against its data and its source's plan (an added ``export_of`` turned the
    recomputation off: issue 28). True for a selection; False for an export of the whole run (every
    realisation, step and channel, undecimated): validated as the run it equals."""
    from simulator.analysis.recompute import has_histories
    from simulator.errors import InputError

    meta = runf.metadata

    def bad(what):
        raise InputError(f"{path!r} contradicts itself: {what} (edited or corrupted?)")

    for key in ("export_selection", "export_decimate", "export_time_offset_s"):
        if key not in meta:
            bad(f"export_of is set, but not {key}, which every export states")
    q = meta["export_decimate"]
    if isinstance(q, bool) or not isinstance(q, int) or q < 1:
        bad(f"export_decimate = {q!r} is not an integer >= 1")
    if not abs(runf.dt - q * plan.dt) <= 1e-9 * q * plan.dt:
        bad(f"dt_s = {runf.dt!r} is not export_decimate x the source run's step {plan.dt!r}")
    if runf.n_realisations > plan.realisations or runf.n_time > -(-plan.n_record // q):
        bad(f"{runf.n_realisations} realisations x {runf.n_time} steps: more than its source run's "
            f"{plan.realisations} x {-(-plan.n_record // q)}")
    whole = (q == 1 and runf.n_realisations == plan.realisations and runf.n_time == plan.n_record
             and float(meta["export_time_offset_s"]) == float(runf.time[0]) == 0.0 and has_histories(runf, plan))
    return not whole


def _check_against_scenario(path, runf, plan) -> None:
    """The attributes a run file states against what its own scenario plans: one line for a contradiction."""
    from simulator.errors import InputError

    meta = runf.metadata
    checks = [("speed_m_s", meta.get("speed_m_s"), plan.speed), ("dt_s", meta.get("dt_s"), plan.dt),
              ("realisations", meta.get("realisations"), plan.realisations),
              ("stored steps", runf.n_time, plan.n_record), ("seed", meta.get("seed"), plan.seed)]
    if "track_sigma_d1_m" in meta:  # the spectrum replanned (a stored table, a D1 target) is the run's
        from simulator.track.quality import track_quality

        checks += [("track_sigma_d1_m", meta.get("track_sigma_d1_m"), float(track_quality(plan.psd).d1_m)),
                   ("track_psd_factor", meta.get("track_psd_factor"), float(getattr(plan.psd, "factor", 1.0)))]
    for what, have, want in checks:
        if have is None:
            continue
        same = abs(float(have) - float(want)) <= 1e-9 * abs(float(want)) if isinstance(want, float) else have == want
        if not same:
            raise InputError(f"{path}: {what} = {have!r}, but the run's own scenario gives {want!r} (edited?)")


def table(report) -> str:
    d = report.as_dict()
    names = list(d["outputs"])
    short = all(n.startswith("frame_acceleration_") for n in names)
    label = {n: (n.removeprefix("frame_acceleration_") if short else n) for n in names}
    w = max([10] + [len(v) for v in label.values()])
    lines = [f"validation: {d['realisations']} realisations, convention '{d['convention']}', band "
             f"{d['band_hz'][0]:.3g}-{d['band_hz'][1]:.3g} Hz; Welch nperseg {d['welch']['nperseg']}, "
             f"K = {d['welch']['segments']}, nu = {d['welch']['nu']:.0f}",
             f"{'output':>{w}} {'simulated':>10} {'std err':>9} {'expected':>10} {'predicted':>10} {'rel.err':>8} "
             f"{'rms ok':>6} {'bins out':>8} {'log z':>7} {'pass':>5}"]
    for name, c in d["outputs"].items():
        lines.append(f"{label[name]:>{w}} {c['simulated']:10.5g} {c['standard_error']:9.3g} {c['expected']:10.5g} "
                     f"{c['predicted']:10.5g} {c['relative_error']:+8.4f} "
                     f"{'n/a' if c['rms_passed'] is None else str(c['rms_passed']):>6} "
                     f"{c['band_fraction_outside']:8.3f} {c['log_ratio_z']:+7.2f} {str(c['passed']):>5}")
    for name, c in d["inputs"].items():
        lines.append(f"{name:>{w}} {'':10} {'':9} {'':10} {'':10} {'':8} {'':>6} "
                     f"{c['band_fraction_outside']:8.3f} {c['log_ratio_z']:+7.2f} {str(c['passed']):>5}")
    if not short:
        lines.append("(each output in its unit: " + ", ".join(f"{n} [{c['unit']}]" for n, c in d["outputs"].items())
                     + ")")
    lines.append("criteria: |sim - expected| <= t(99.73 %) SE; <= 5 % of 0.5-20 Hz bins outside the 99 % "
                 "chi-square band; |log-ratio z| <= 3")
    if d["realisations"] < 2:
        lines.append("r.m.s. criterion not applicable: one realisation has no standard error (a measured track); "
                     "the PSD criteria decide")
    parted = {label[n]: c["expected_vs_predicted"] for n, c in d["outputs"].items() if not c["model_passed"]}
    if parted:  # near V_c: the ensemble matches its discretised run, which is no longer eq. (18)
        worst = max(parted.values(), key=abs)
        lines.append(f"the run's exact expectation and eq. (18) part by {100 * worst:+.2g} % ({', '.join(parted)}; "
                     f"more than the {100 * d['model_tolerance']:g} % accepted): near V_c the response's peak is "
                     "narrower than the spacing of the track's harmonics, so the ensemble validates the discretised "
                     "run, not eq. (18); a longer record (closer harmonics) brings them together")
    rates = d["false_alarm_rates"]
    if rates.get("measured_deterministic_amplitudes"):
        m = rates["measured_deterministic_amplitudes"]
        lines.append(f"false alarms per check: stated {100 * rates['rms']:.2g} % (r.m.s., level; exact for a Gaussian "
                     f"track); measured with deterministic amplitudes, this track (default run): r.m.s. "
                     f"{100 * m['rms']:.2g} %, level < {m['log_ratio']:.0e}, bins {100 * m['psd_bins']:g} % "
                     "(docs/calibration.md)")
    lines.append("PASSED" if d["passed"] else "FAILED")
    return "\n".join(lines)


def validation_json(kind: str, points: list, *, passed: bool, convention: str, critical_speed_km_h: float,
                    skipped_km_h=(), statistics_source=None, integrity_problems=()) -> dict:
    """The one JSON shape of ``bogie validate`` (issue 28: a scenario, a run file and ``--speeds`` printed three):
    ``kind`` ("scenario", "run_file", "speeds"), ``passed``, ``convention``, ``critical_speed_km_h``,
    ``skipped_km_h``, ``statistics_source`` and ``integrity_problems`` (a run file's; null and [] otherwise)
    and ``points``, one validation report per speed (``speed_km_h`` first). A single validation also
    keeps its one point's report, and its run's summary, at the top level."""
    return {"kind": kind, "passed": bool(passed), "convention": convention,
            "critical_speed_km_h": float(critical_speed_km_h), "skipped_km_h": list(skipped_km_h),
            "statistics_source": statistics_source, "integrity_problems": list(integrity_problems),
            "points": points}


def _point(speed_km_h: float, report) -> dict:
    return {"speed_km_h": float(speed_km_h), **report.as_dict()}


def run(args) -> int:
    from pathlib import Path

    from simulator.cli.common import resolved_scenario
    from simulator.io.files import check_output_dir

    if args.report:
        check_output_dir(args.report, "--report")  # before any work
    if args.scenario and Path(args.scenario).suffix.lower() in (".h5", ".hdf5"):
        _refuse_run_options(args)
        plan, report, problems, source = file_validation(args.scenario)
        payload = {**report.as_dict(), **validation_json(
            "run_file", [_point(plan.speed * 3.6, report)], passed=report.passed and not problems,
            convention=report.convention, critical_speed_km_h=plan.critical_speed * 3.6,
            statistics_source=source, integrity_problems=problems)}
        text = table(report) + f"\nstatistics {source}"
        if args.report:
            from simulator.plotting import plot_validation

            payload["report"] = [str(p) for p in plot_validation(args.report, report, args.format)]
            text += "\nwrote " + ", ".join(payload["report"])
        if problems:
            text += "\n" + "\n".join(f"INTEGRITY: {p}" for p in problems) + "\nFAILED (the file was changed after it " \
                "was written)"
        emit(args, payload, text)
        return 0 if report.passed and not problems else 1
    if args.speeds:
        return _speed_sweep(args)
    scenario = resolved_scenario(args)
    plan, result, report = fresh_validation(args, scenario, getattr(args, "out", None))
    payload = {**result.as_dict(), **report.as_dict(), **validation_json(
        "scenario", [_point(plan.speed * 3.6, report)], passed=report.passed, convention=report.convention,
        critical_speed_km_h=plan.critical_speed * 3.6)}
    text = table(report)
    if args.report:
        from simulator.plotting import plot_validation

        payload["report"] = [str(p) for p in plot_validation(args.report, report, args.format)]
        text += "\nwrote " + ", ".join(payload["report"])
    emit(args, payload, text)
    return 0 if report.passed else 1


def _speed_sweep(args) -> int:
    from simulator.cli.common import resolved_scenario
    from simulator.model.stability import critical_speed

    base = resolved_scenario(args)
    vc = critical_speed(base.vehicle_model, v_max=900 / 3.6).speed_km_h
    rows, skipped = [], []
    all_passed = True
    speeds = parse_speeds(args.speeds)
    if any(b <= a for a, b in zip(speeds, speeds[1:])):
        from simulator.errors import InputError

        raise InputError(f"--speeds {args.speeds!r} must increase (0 < START <= STOP, STEP > 0)")
    for v in speeds:
        if v >= vc:
            skipped.append(v)
            continue
        s = base.with_overrides({"speed_km_h": v})
        _, result, report = fresh_validation(args, s)
        all_passed &= report.passed
        rows.append(_point(v, report))
    payload = validation_json("speeds", rows, passed=all_passed, convention=base["track.convention"],
                              critical_speed_km_h=vc, skipped_km_h=skipped)
    if args.report:
        import numpy as np

        from simulator.model.frequency_response import output_rms
        from simulator.plotting import plot_speed_validation

        # the frequency domain on a fine grid (it was a polyline through the run speeds: issue 28), over the
        # band and wavelengths the runs use
        names = list(rows[0]["outputs"]) if rows else []
        grid = np.linspace(min(r["speed_km_h"] for r in rows), max(r["speed_km_h"] for r in rows), 121) if rows \
            else np.array([])
        band = tuple(base["simulation.band_hz"])
        lam = (base["track.wavelength_min_m"], base["track.wavelength_max_m"])
        psd = base.psd()
        values = np.array([output_rms(base.vehicle_model, v / 3.6, psd, band, lam, names).rms for v in grid])
        curve = (grid, {n: values[:, i] for i, n in enumerate(names)})
        payload["report"] = [str(plot_speed_validation(args.report, rows, base, args.format, curve=curve,
                                                       critical_speed_km_h=vc))]
    names = list(rows[0]["outputs"]) if rows else []
    label = {n: n.removeprefix("frame_acceleration_") for n in names}
    w = max([11] + [len(v) + 5 for v in label.values()])
    lines = [f"speed sweep, convention '{base['track.convention']}' (V_c = {vc:.5g} km/h; skipped: {skipped})",
             f"{'km/h':>6} " + " ".join(f"{label[n] + ' sim':>{w}} {label[n] + ' pred':>{w}}" for n in names)
             + "  pass"]
    for r in rows:
        cells = " ".join(f"{r['outputs'][n]['simulated']:{w}.5g} {r['outputs'][n]['predicted']:{w}.5g}"
                         for n in names)
        lines.append(f"{r['speed_km_h']:6.1f} {cells}  {r['passed']}")
    if args.report:
        lines.append("wrote " + payload["report"][0])
    emit(args, payload, "\n".join(lines))
    return 0 if all_passed else 1
