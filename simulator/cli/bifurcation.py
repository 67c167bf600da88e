"""``bogie bifurcation``: the bifurcation diagram on ideal track and the nonlinear critical speed."""

from __future__ import annotations

import argparse

from simulator.cli.common import common_options, emit, parse_speeds, resolved_scenario


def register(sub, name):
    p = sub.add_parser(name, help="bifurcation diagram on ideal track: limit cycles against speed, the linear "
                                  "and the nonlinear critical speed (use with --nonlinear)")
    common_options(p, speed=False, track=False, out=False)
    p.add_argument("--speeds", default="100:300:10", metavar="START:STOP:STEP",
                   help="speeds in km/h, inclusive (default 100:300:10); both branches run over them")
    p.add_argument("--nonlinear", action="store_true",
                   help="contact.creep_law = vermeulen-johnson and contact.flange_contact = true (without a "
                        "nonlinear contact there is no limit cycle: the straight run decays below V_c and grows "
                        "without bound above it)")
    p.add_argument("--resolution", type=float, default=0.5, metavar="KMH",
                   help="width of the final bracket of the nonlinear critical speed in km/h (default 0.5)")
    p.add_argument("--out", metavar="FILE.h5", help="write the diagram (format bogie-hunting-bifurcation)")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="draw the diagram (both branches, both critical speeds) to FILE; the suffix is the format")
    p.add_argument("--format", help=argparse.SUPPRESS)  # (its figure was FILE.png beside --out: issue 28)
    p.add_argument("--force", action="store_true", help="with --out / --plot: overwrite existing files")
    return p


def table(d: dict) -> str:
    def kmh(v):
        return "none" if v is None else f"{v:.2f} km/h"

    keys = ("creep_law", "profiles") if d["contact"].get("profiles") else ("creep_law", "flange_contact")
    lines = [f"bifurcation diagram on ideal track ({', '.join(f'{k} = {v}' for k, v in d['contact'].items() if k in keys)})",
             f"  linear critical speed     {kmh(d['linear_critical_speed_km_h'])}"
             + (" (the vehicle's gamma_e)" if d.get("linear_at_conicity") else ""),
             *[f"  linear critical speed     {kmh(c['critical_speed_km_h'])} at the profiles' equivalent conicity "
               f"{c['conicity']:.4f} ({c['amplitude_m'] * 1e3:g} mm)" for c in d.get("linear_at_conicity") or []],
             f"  nonlinear critical speed  {kmh(d['nonlinear_critical_speed_km_h'])}"
             + (f" (lowest speed with a limit cycle on the way down; resolution {d['resolution_km_h']:.2g} km/h)"
                if d["nonlinear_critical_speed_km_h"] is not None else "")]
    for br in d["branches"]:
        lines.append(f"{br['direction']} branch: {'km/h':>7} {'amplitude':>10} {'freq':>6} flange settled")
        for p in br["points"]:
            amp = "unbounded" if p["unbounded"] else f"{p['amplitude_m'] * 1e3:7.3f} mm"
            f = "" if p["frequency_hz"] is None else f"{p['frequency_hz']:.2f}"
            lines.append(f"{'':13}{p['speed_km_h']:7.2f} {amp:>10} {f:>6} {'yes' if p['flange_contact'] else 'no':>6} "
                         f"{'yes' if p['settled'] else 'NO':>7}")
    lines += [f"note: {n}" for n in d["notes"]]
    return "\n".join(lines)


def run(args) -> int:
    from pathlib import Path

    from simulator.analysis.bifurcation import bifurcation
    from simulator.errors import InputError
    from simulator.io.files import check_figure_path, check_output_path

    s = resolved_scenario(args)  # with --nonlinear's contact (common.nonlinear_overrides)
    speeds = parse_speeds(args.speeds)
    if not (args.resolution > 0) or args.resolution > 10:
        raise InputError(f"--resolution {args.resolution!r} km/h must be > 0 and at most 10")
    if args.format is not None:
        raise InputError(f"--format {args.format!r}: the figure is --plot FILE.png|pdf|svg (its suffix is the format), "
                         "as in every command that draws one figure; --out writes the diagram file alone")
    if args.out:
        out = Path(args.out)
        if out.suffix.lower() not in (".h5", ".hdf5"):
            raise InputError(f"--out {args.out!r}: the diagram file must end in .h5")
        check_output_path(out, force=args.force)
    if args.plot:
        check_figure_path(args.plot, force=args.force, what="--plot")
    from simulator.cli.common import progress as bar_of

    with bar_of(args, "speeds", 2 * len(speeds)) as step:
        result = bifurcation(s.vehicle_model, s.contact, [v / 3.6 for v in speeds], resolution_km_h=args.resolution,
                             progress=step)
    d = result.as_dict()
    text = table(d)
    written = []
    if args.out:
        from simulator.io.curves import write_bifurcation

        write_bifurcation(args.out, d, {"scenario": s.to_toml(), "speeds_km_h": list(speeds)}, force=args.force)
        written.append(str(args.out))
        d["out"] = str(args.out)
    if args.plot:
        from simulator.plotting import plot_bifurcation

        plot_bifurcation(args.plot, d)
        written.append(str(args.plot))
        d["plot"] = str(args.plot)
    if written:
        text += "\nwrote " + " and ".join(written)
    emit(args, d, text)
    return 0
