"""``bogie contact-geometry``: a wheel-rail pair's contact geometry and equivalent conicity."""

from __future__ import annotations

from simulator.cli.common import emit

#: Amplitudes of the equivalent conicity table [mm].
AMPLITUDES_MM = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def register(sub, name):
    p = sub.add_parser(name, help="contact geometry of a wheelset on its rails from wheel and rail profiles, "
                                  "and the equivalent conicity (default: S1002 / UIC60 1:40)")
    p.add_argument("--wheel", metavar="FILE", help="wheel profile: SIMPACK .prw or CSV (y_mm,z_mm or y_m,z_m); "
                                                   "default the shipped S1002 of the Manchester Contact Benchmark")
    p.add_argument("--rail", metavar="FILE", help="rail profile: SIMPACK .prr or CSV; default the shipped UIC60, "
                                                  "canted 1:40 in the file")
    p.add_argument("--gauge-mm", type=float, default=1435.0, metavar="MM",
                   help="track gauge [mm], measured 14 mm below the rail top (default 1435)")
    p.add_argument("--flange-back-mm", type=float, default=1360.0, metavar="MM",
                   help="distance between the flange backs [mm] (default 1360); the wheel profile's flange back is "
                        "at its y = -70 mm")
    p.add_argument("--radius-mm", type=float, default=460.0, metavar="MM",
                   help="nominal rolling radius [mm] at the wheel profile's y = 0 (default 460)")
    p.add_argument("--rail-inclination", default="0", metavar="1:N",
                   help="cant applied to the rail profile as read (1:40, 1:20; default 0: the profile as given, "
                        "the shipped UIC60 is canted 1:40 already)")
    p.add_argument("--range-mm", type=float, default=12.0, metavar="MM",
                   help="lateral shifts from -MM to +MM (default 12)")
    p.add_argument("--step-mm", type=float, default=0.05, metavar="MM", help="step of the shifts [mm] (default 0.05)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: points (per shift: roll, Delta r, contact angles and radii, contact "
                        "points), flange_contact_shift_m, equivalent_conicity")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="draw Delta r(y), the contact angles, the roll and the equivalent conicity")
    p.add_argument("--force", action="store_true", help="overwrite an existing figure")
    p.add_argument("--quiet", action="store_true", help="no progress output (there is none)")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def geometry_payload(g, amplitudes_m) -> dict:
    """The JSON of ``bogie contact-geometry``."""
    import numpy as np

    from simulator.model.contact_geometry import equivalent_conicity

    dr = g.rolling_radius_difference
    conicity = equivalent_conicity(g.lateral_shift, dr, amplitudes_m)
    return {
        "wheel": g.wheel_source, "rail": g.rail_source,
        "setup": {"gauge_m": g.setup.gauge_m, "gauge_depth_m": g.setup.gauge_depth_m,
                  "flange_back_m": g.setup.flange_back_m, "flange_back_y_m": g.setup.flange_back_y_m,
                  "rolling_radius_m": g.setup.rolling_radius_m, "rail_cant_rad": g.setup.rail_cant_rad},
        "conventions": "track frame: y + to the right, z + down; shift + to the right; roll + moves a point at +y "
                       "down; Delta r = r_right - r_left; contact angle + when the normal force on the wheel points "
                       "to the track centre",
        "points": [{"lateral_shift_m": float(g.lateral_shift[i]), "roll_rad": float(g.roll[i]),
                    "axle_height_m": float(g.axle_height[i]),
                    "rolling_radius_difference_m": float(dr[i]),
                    "contact_angle_left_rad": float(g.contact_angle["left"][i]),
                    "contact_angle_right_rad": float(g.contact_angle["right"][i]),
                    "rolling_radius_left_m": float(g.rolling_radius["left"][i]),
                    "rolling_radius_right_m": float(g.rolling_radius["right"][i]),
                    "contact_points": g.points[i]} for i in range(g.lateral_shift.size)],
        "flange_contact_shift_m": g.flange_contact_shift(),
        "contact_point_jumps": g.jumps(),
        "two_point_contact_shifts_m": g.two_point_shifts(),
        "equivalent_conicity": [{"amplitude_m": float(a), "conicity": float(c)}
                                for a, c in zip(np.atleast_1d(amplitudes_m), conicity)],
        "equivalent_conicity_method": "harmonic linearisation of Delta r / 2 over y = A sin(theta) (docs/contact-"
                                      "geometry.md)",
    }


def table(d: dict) -> str:
    lines = [f"contact geometry: wheel {d['wheel']}, rail {d['rail']}",
             f"  gauge {d['setup']['gauge_m'] * 1e3:g} mm, flange back {d['setup']['flange_back_m'] * 1e3:g} mm, "
             f"r0 {d['setup']['rolling_radius_m'] * 1e3:g} mm, rail cant applied {d['setup']['rail_cant_rad']:.4g} rad",
             f"{'y [mm]':>8} {'Delta r [mm]':>13} {'roll [mrad]':>12} {'delta_L [rad]':>14} {'delta_R [rad]':>14}"]
    pts = d["points"]
    step = max(1, len(pts) // 24)
    for p in pts[::step]:
        lines.append(f"{p['lateral_shift_m'] * 1e3:8.2f} {p['rolling_radius_difference_m'] * 1e3:13.4f} "
                     f"{p['roll_rad'] * 1e3:12.4f} {p['contact_angle_left_rad']:14.4f} "
                     f"{p['contact_angle_right_rad']:14.4f}")
    fl = d["flange_contact_shift_m"]
    lines.append("flange contact (contact angle > 0.5 rad) from |y| = "
                 + ", ".join(f"{k} {'-' if v is None else format(v * 1e3, '.3g') + ' mm'}" for k, v in fl.items()))
    lines.append("equivalent conicity (harmonic linearisation): "
                 + ", ".join(f"{c['amplitude_m'] * 1e3:g} mm {c['conicity']:.4f}" for c in d["equivalent_conicity"]))
    jumps = d["contact_point_jumps"]
    if jumps:
        lines.append(f"contact point jumps (> 1 mm on the rail between neighbouring shifts): {len(jumps)}, first at "
                     f"y = {jumps[0]['between_shifts_m'][1] * 1e3:.3g} mm ({jumps[0]['side']} wheel)")
    return "\n".join(lines)


def run(args) -> int:
    import math

    import numpy as np

    from simulator.errors import InputError
    from simulator.io.profiles import SHIPPED_RAIL, SHIPPED_WHEEL, read_profile
    from simulator.model.contact_geometry import WheelRailSetup, contact_geometry, parse_inclination

    for opt in ("gauge_mm", "flange_back_mm", "radius_mm", "range_mm", "step_mm"):
        v = getattr(args, opt)
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"--{opt.replace('_', '-')} {v!r} must be a number > 0")
    if args.step_mm > args.range_mm:
        raise InputError(f"--step-mm {args.step_mm:g} must not exceed --range-mm {args.range_mm:g}")
    if args.plot:
        from simulator.io.files import check_figure_path

        check_figure_path(args.plot, force=args.force, what="--plot")
    wheel = read_profile(args.wheel or SHIPPED_WHEEL, "wheel")
    rail = read_profile(args.rail or SHIPPED_RAIL, "rail")
    setup = WheelRailSetup(gauge_m=args.gauge_mm * 1e-3, flange_back_m=args.flange_back_mm * 1e-3,
                           rolling_radius_m=args.radius_mm * 1e-3,
                           rail_cant_rad=parse_inclination(args.rail_inclination))
    n = int(round(args.range_mm / args.step_mm))
    shifts = np.round(np.arange(-n, n + 1) * args.step_mm * 1e-3, 12)
    g = contact_geometry(wheel, rail, setup, shifts)
    amps = [a * 1e-3 for a in AMPLITUDES_MM if a <= n * args.step_mm + 1e-12]
    d = geometry_payload(g, amps)
    text = table(d)
    if args.plot:
        from simulator.plotting import plot_contact_geometry

        plot_contact_geometry(args.plot, g, d["equivalent_conicity"])
        text += f"\nwrote {args.plot}"
    emit(args, d, text)
    return 0
