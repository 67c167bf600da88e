"""``bogie critical-speed`` and ``bogie modes``."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, scenario_from_args


def register(sub, name):
    if name == "critical-speed":
        p = sub.add_parser(name, help="critical speed V_c and hunting frequency (section 2.2)")
        common_options(p, speed=False, track=False, out=False)
        p.add_argument("--max-speed", type=float, default=900.0, metavar="KMH",
                       help="upper end of the searched speed range in km/h (default 900)")
    else:
        p = sub.add_parser(name, help="eigenvalues at a speed: frequency, damping ratio, the mode named by its shape")
        common_options(p, track=False, out=False)
        p.add_argument("--shapes", action="store_true",
                       help="also print each mode's shape: amplitude and phase of every coordinate, angles "
                            "times the half wheelbase a, normalised to the largest")
    return p


def run(args) -> int:
    from simulator.errors import InputError
    from simulator.model.stability import critical_speed, modes

    s = scenario_from_args(args)
    if args.command == "critical-speed":
        if not args.max_speed > 0:
            raise InputError(f"--max-speed {args.max_speed!r} km/h must be > 0")
        r = critical_speed(s.vehicle_model, v_max=args.max_speed / 3.6)
        payload = {
            "critical_speed_m_s": r.speed if r.found else None,
            "critical_speed_km_h": r.speed_km_h if r.found else None,
            "hunting_frequency_hz": r.hunting_frequency_hz if r.found else None,
            "found": r.found,
            "search_range_km_h": [r.search_range[0] * 3.6, r.search_range[1] * 3.6],
            "message": r.message,
        }
        payload["vehicle"] = s.vehicle_name
        if r.found:
            table = ("" if s.vehicle_name == "y32-bogie" else f"vehicle {s.vehicle_name}\n") + \
                    (f"critical speed   {r.speed_km_h:10.4f} km/h  ({r.speed:.4f} m/s)\n"
                     f"hunting frequency {r.hunting_frequency_hz:9.4f} Hz")
        else:
            table = f"no critical speed found: {r.message}"
        emit(args, payload, table)
        return 0
    m = modes(s.vehicle_model, s.speed_m_s)
    import numpy as np

    rows = [
        {"frequency_hz": float(f), "natural_frequency_hz": float(fn), "damping_ratio": float(z),
         "eigenvalue_real": float(lam.real), "eigenvalue_imag": float(lam.imag), "dominant": d, "name": n}
        for f, fn, z, lam, d, n in zip(m.frequency_hz, m.natural_frequency_hz, m.damping_ratio,
                                       m.eigenvalues, m.dominant, m.names)
    ]
    if args.shapes:
        for r, shape in zip(rows, m.shapes):
            r["shape"] = {c: {"amplitude": float(abs(v)), "phase_deg": float(np.degrees(np.angle(v)))}
                          for c, v in zip(m.coordinates, shape)}
    wd = max(9, *(len(d) for d in m.dominant))
    title = "" if s.vehicle_name == "y32-bogie" else f"{s.vehicle_name}: "
    lines = [f"{title}modes at {s['speed_km_h']:.6g} km/h ({m.speed:.4f} m/s), stable: {m.stable}",
             f"{'freq [Hz]':>10} {'zeta [-]':>10} {'Re [1/s]':>11} {'dominant':>{wd}}  mode"]
    for r in rows:
        lines.append(f"{r['frequency_hz']:10.4f} {r['damping_ratio']:10.4f} {r['eigenvalue_real']:11.4f} "
                     f"{r['dominant']:>{wd}}  {r['name']}")
        if args.shapes:
            lines.append("           " + "  ".join(
                f"{c} {v['amplitude']:.3f}/{v['phase_deg']:+.0f}" for c, v in r["shape"].items()))
    if args.shapes and s.vehicle_name == "y32-bogie":
        lines.append("(shape: amplitude/phase in degrees per coordinate; yaw angles times a = "
                     f"{s.vehicle.a:g} m; the largest component is 1/+0)")
    elif args.shapes:
        lines.append("(shape: amplitude/phase in degrees per coordinate; yaw angles times each body's length scale "
                     "(frames and wheelsets a, the carbody L), roll angles times 1 m; the largest component is 1/+0)")
    emit(args, {"vehicle": s.vehicle_name, "speed_m_s": m.speed, "speed_km_h": s["speed_km_h"], "stable": m.stable,
                "coordinates": list(m.coordinates), "modes": rows},
         "\n".join(lines))
    return 0
