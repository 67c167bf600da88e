"""``bogie predict``: frequency-domain r.m.s. acceleration (eqs. 17-18) and curves."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, scenario_from_args


def register(sub, name):
    p = sub.add_parser(name, help="frequency-domain r.m.s. acceleration at centre, front, rear (eq. 18)")
    common_options(p)
    from simulator.cli.common import outputs_option

    outputs_option(p)
    p.add_argument("--points", type=int, default=2001, metavar="N",
                   help="number of frequencies written with --out (default 2001, 0-20 Hz)")
    p.add_argument("--force", action="store_true", help="with --out: overwrite an existing file")
    return p


def _suffix(unit: str) -> str:
    """A unit as a column-name suffix (``m/s^2`` -> ``m_s2``; dimensionless -> no suffix)."""
    return {"m/s^2": "m_s2", "1": ""}.get(unit, unit.replace("/", "_per_").replace("^", "").replace(" ", ""))


def run(args) -> int:
    from pathlib import Path

    import numpy as np

    from simulator.errors import InputError
    from simulator.model.frequency_response import (acceleration_psd, frequency_response, output_psd, output_response,
                                                    output_rms, peak_frequency, rms_acceleration)
    from simulator.model.outputs import resolve_outputs
    from simulator.model.stability import critical_speed
    from simulator.track.quality import quality_report, report_lines

    s = scenario_from_args(args)
    if args.outputs is not None:
        s = s.with_overrides({"simulation.outputs": args.outputs})
    if s.vehicle_name != "y32-bogie":
        return _run_vehicle(args, s)
    outputs = resolve_outputs(s["simulation.outputs"])
    if args.out:
        _check_out(args, 12)
    p, V, psd = s.vehicle, s.speed_m_s, s.psd()
    band = tuple(s["simulation.band_hz"])
    vc = critical_speed(p)
    if vc.found and V >= vc.speed:
        raise InputError(f"speed {s['speed_km_h']:.6g} km/h is at or above the critical speed "
                         f"{vc.speed_km_h:.6g} km/h: the linear model has no stationary response")
    _refuse_unstable(p, s)
    rms = rms_acceleration(p, V, psd, band)
    out_rms = output_rms(p, V, psd, band, outputs=outputs)
    f_peak = peak_frequency(p, V, band[1])
    payload = {
        "speed_m_s": V, "speed_km_h": s["speed_km_h"], "convention": psd.convention,
        "psd": psd.name, "level": psd.level, "band_hz": list(rms.band_hz),
        "rms_acceleration_m_s2": rms.as_dict(), "peak_frequency_hz": f_peak,
        "outputs": out_rms.as_dict(), **quality_report(psd),
    }
    lines = [f"frequency-domain prediction at {s['speed_km_h']:.6g} km/h, {psd.name} ({psd.level}), "
             f"convention '{psd.convention}', band {rms.band_hz[0]:g}-{rms.band_hz[1]:g} Hz",
             *(f"  {line}" for line in report_lines(psd)),
             f"  peak of |H| (frame centre) {f_peak:.4f} Hz"]
    if all(o.quantity == "frame_acceleration" for o in outputs):
        lines += [f"  r.m.s. acceleration {o.location:>6}: {v:.5f} m/s^2" for o, v in zip(outputs, out_rms.rms)]
    else:
        w = max(len(o.name) for o in outputs)
        lines += [f"  r.m.s. {o.name:>{w}}: {v:.5g} {o.unit}" for o, v in zip(outputs, out_rms.rms)]
    table = "\n".join(lines)
    if args.out:
        out = Path(args.out)
        f = np.linspace(band[0], band[1], args.points)
        H = np.abs(frequency_response(p, V, f).points)
        G = acceleration_psd(p, V, psd, f)
        columns = {"frequency_hz": f}
        units = {"frequency_hz": "Hz"}
        for i, name in enumerate(("centre", "front", "rear")):
            columns[f"H_{name}_m_per_m"] = H[:, i]
            units[f"H_{name}_m_per_m"] = "m/m"
        for i, name in enumerate(("centre", "front", "rear")):
            columns[f"acceleration_psd_{name}_m2_s4_per_hz"] = G[:, i]
            units[f"acceleration_psd_{name}_m2_s4_per_hz"] = "(m/s^2)^2/Hz"
        others = [o for o in outputs if o.quantity != "frame_acceleration"]
        if others:
            Hy = np.abs(output_response(p, V, f, others).values)
            Gy = output_psd(p, V, psd, f, others)
            _output_columns(columns, units, others, Hy, Gy)
        meta = {"convention": psd.convention, "psd_definition": "one-sided per Hz",
                "speed_m_s": V, "psd": psd.name, "level": psd.level}
        table += _write(args, out, columns, units, meta, payload)
    emit(args, payload, table)
    return 0


def _output_columns(columns: dict, units: dict, outputs, H, G) -> None:
    """Each output's ``H_<name>_<unit>_per_m`` and ``psd_<name>_<unit>2_per_hz`` (an acceleration's
    ``_m2_s4_per_hz``) columns and units, added to ``columns`` and ``units``."""
    for j, o in enumerate(outputs):
        sfx = _suffix(o.unit)
        key = f"H_{o.name}" + (f"_{sfx}_per_m" if sfx else "_per_m")
        columns[key], units[key] = H[:, j], (f"{o.unit}/m" if o.unit != "1" else "1/m")
        key = f"psd_{o.name}" + ("_m2_s4_per_hz" if o.unit == "m/s^2" else (f"_{sfx}2_per_hz" if sfx else "_per_hz"))
        columns[key] = G[:, j]
        units[key] = (f"({o.unit})^2/Hz" if "/" in o.unit else f"{o.unit}^2/Hz") if o.unit != "1" else "1/Hz"


def _write(args, out, columns: dict, units: dict, meta: dict, payload: dict) -> str:
    """The curves to ``--out`` (CSV or HDF5 by its suffix); the line saying what was written."""
    if out.suffix.lower() == ".csv":
        from simulator.io.tabular import write_csv

        write_csv(out, columns, meta, force=args.force)
    else:
        from simulator.io.curves import write_curves

        write_curves(out, columns, meta, units=units, force=args.force)
    payload["out"] = str(out)
    return f"\nwrote {len(columns) - 1} curves x {args.points} frequencies to {out}"


def _refuse_unstable(model, s) -> None:
    """One line when the model is not asymptotically stable at the scenario's speed (below any critical
    speed too: a free wheelset, a suspension without stiffness): it has no stationary response."""
    from simulator.errors import InputError
    from simulator.model.stability import largest_real_part

    growth = largest_real_part(model, s.speed_m_s)
    if not growth < 0.0:
        raise InputError(f"the model is not stable at {s['speed_km_h']:.6g} km/h (largest real part of its "
                         f"eigenvalues {growth:.4g} 1/s >= 0): it has no stationary response to predict "
                         "(bogie modes shows them)")


def _check_out(args, n_states: int) -> None:
    from pathlib import Path

    from simulator.errors import InputError
    from simulator.io.files import check_output_path

    if args.points < 2:
        raise InputError(f"--points {args.points} must be >= 2")
    # bounded before the work (--points 1e9 was killed for memory: issue 28): per frequency the response
    # solves an (n x n) complex system; 16 (n^2 + 4 n) bytes a point bounds it (the Y32, n = 12: 3.1 kB
    # estimated, 0.9 kB measured at 200000 points)
    from simulator.engine.resources import available_memory_bytes

    need, have = 16.0 * args.points * (n_states ** 2 + 4 * n_states), available_memory_bytes()
    if need > have:
        raise InputError(f"--points {args.points}: the frequency response of {n_states} states at every point needs "
                         f"about {need / 1e9:.3g} GB of memory, more than the {have / 1e9:.3g} GB available; at most "
                         f"{int(have / (need / args.points)):d} points fit")
    if Path(args.out).suffix.lower() not in (".csv", ".h5", ".hdf5"):
        raise InputError(f"--out {args.out!r}: expected a .csv or .h5 file name")
    check_output_path(args.out, force=args.force)


def _run_vehicle(args, s) -> int:
    """``bogie predict`` of any vehicle (``vehicle.model``): the r.m.s. of its outputs (eq. 18 generalised)."""
    from pathlib import Path

    import numpy as np

    from simulator.errors import InputError
    from simulator.model.frequency_response import output_psd, output_response, output_rms, peak_frequency
    from simulator.model.stability import critical_speed
    from simulator.track.quality import quality_report, report_lines

    model, outputs = s.vehicle_model, s.outputs
    if args.out:
        from simulator.model.vehicle import as_model

        _check_out(args, as_model(model).n_states)
    V, psd = s.speed_m_s, s.psd()
    band = tuple(s["simulation.band_hz"])
    vc = critical_speed(model, v_max=900 / 3.6)
    if vc.found and V >= vc.speed:
        raise InputError(f"speed {s['speed_km_h']:.6g} km/h is at or above the critical speed "
                         f"{vc.speed_km_h:.6g} km/h of {s.vehicle_name}: the linear model has no stationary response")
    _refuse_unstable(model, s)
    out_rms = output_rms(model, V, psd, band, outputs=outputs)
    f_peak = peak_frequency(model, V, band[1])
    from simulator.model.vehicle import VehicleModel

    first = model.points[0].name if model.points else VehicleModel(model).coordinates[0]
    payload = {
        "vehicle": s.vehicle_name, "speed_m_s": V, "speed_km_h": s["speed_km_h"], "convention": psd.convention,
        "psd": psd.name, "level": psd.level, "band_hz": list(out_rms.band_hz),
        "critical_speed_km_h": vc.speed_km_h if vc.found else None,
        "rms_acceleration_m_s2": {o.name: float(v) for o, v in zip(outputs, out_rms.rms) if o.unit == "m/s^2"},
        "peak_frequency_hz": f_peak, "peak_frequency_of": first,
        "outputs": out_rms.as_dict(), **quality_report(psd),
    }
    w = max(len(o.name) for o in outputs)
    lines = [f"frequency-domain prediction for {s.vehicle_name} at {s['speed_km_h']:.6g} km/h, {psd.name} "
             f"({psd.level}), convention '{psd.convention}', band {out_rms.band_hz[0]:g}-{out_rms.band_hz[1]:g} Hz",
             *(f"  {line}" for line in report_lines(psd)),
             f"  peak of |H| ({first}) {f_peak:.4f} Hz",
             *(f"  r.m.s. {o.name:>{w}}: {v:.5g} {o.unit}" for o, v in zip(outputs, out_rms.rms))]
    table = "\n".join(lines)
    if args.out:
        out = Path(args.out)
        f = np.linspace(band[0], band[1], args.points)
        H = np.abs(output_response(model, V, f, outputs).values)
        G = output_psd(model, V, psd, f, outputs)
        columns, units = {"frequency_hz": f}, {"frequency_hz": "Hz"}
        _output_columns(columns, units, outputs, H, G)
        meta = {"convention": psd.convention, "psd_definition": "one-sided per Hz", "speed_m_s": V, "psd": psd.name,
                "level": psd.level, "vehicle": s.vehicle_name}
        table += _write(args, out, columns, units, meta, payload)
    emit(args, payload, table)
    return 0
