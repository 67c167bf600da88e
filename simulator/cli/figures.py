"""``bogie figures``: the paper's Figs. 3-12 and a root locus, optionally with Monte-Carlo markers."""

from __future__ import annotations

from simulator.cli.common import common_options, emit
from simulator.io.files import FIGURE_FORMATS


def register(sub, name):
    p = sub.add_parser(name, help="reproduce Figs. 3-12 of the paper and a root locus (image files)")
    common_options(p, speed=False, out=False)
    p.add_argument("--out", metavar="DIR", default="figures", help="directory for the images (default: figures)")
    p.add_argument("--format", choices=FIGURE_FORMATS, default="png",
                   help="image format (default png, 300 dpi; pdf and svg are vector)")
    p.add_argument("--titles", action="store_true",
                   help="draw each figure's title and caption into the image (default: none, for a paper's "
                        "own captions; the track spectrum and PSD convention head the legend either way)")
    p.add_argument("--monte-carlo", action="store_true",
                   help="add Monte-Carlo markers with +-2 SE error bars to Figs. 6-12 (short ensembles, "
                        "common random numbers within each sweep)")
    p.add_argument("--realisations", type=int, default=16, metavar="N",
                   help="with --monte-carlo: realisations per point (default 16)")
    p.add_argument("--duration", type=float, default=10.0, metavar="SECONDS",
                   help="with --monte-carlo: recorded duration per realisation (default 10 s)")
    p.add_argument("--seed", type=int, metavar="N", help="with --monte-carlo: root seed (simulation.seed)")
    p.add_argument("--threads", type=int, metavar="N", help="numba threads (default: all cores)")
    p.add_argument("--points", type=int, metavar="N",
                   help="coarsen every swept axis to N values, and the Monte-Carlo speeds and k_x to at most N "
                        "(quick looks; default: the paper's resolution)")
    return p


def run(args) -> int:
    import time
    from pathlib import Path

    from simulator.cli.common import scenario_from_args
    from simulator.errors import InputError
    from simulator.analysis.figures import add_monte_carlo, monte_carlo_scenario, monte_carlo_sweeps, paper_figures
    from simulator.io.files import check_output_dir

    check_output_dir(args.out)  # before any work

    t0 = time.perf_counter()
    if args.points is not None and args.points < 2:
        raise InputError(f"--points {args.points} must be an integer >= 2")
    if args.monte_carlo and args.realisations < 2:
        raise InputError(f"--realisations {args.realisations} must be >= 2 (a standard error needs two)")
    if args.monte_carlo and not args.duration > 0:
        raise InputError(f"--duration {args.duration!r} s must be > 0")
    from simulator.cli.common import progress as bar_of

    s = scenario_from_args(args)
    with bar_of(args, "computing figures", 11) as step:  # (7 s silent before: issue 28)
        figs = paper_figures(s, points=args.points, progress=step)
    t_freq = time.perf_counter() - t0
    n_mc = 0
    if args.monte_carlo:
        from simulator.cli.common import progress_bar

        mc = monte_carlo_scenario(s, args.realisations, args.duration, args.seed)
        bar = progress_bar(args, 1, "Monte-Carlo points")

        def progress(done, total):
            if bar is not None:
                bar.total = total
                bar.n = done
                bar.refresh()

        try:
            r1, r2 = monte_carlo_sweeps(mc, points=args.points, progress=progress, threads=args.threads)
        finally:
            if bar is not None:
                bar.close()
        add_monte_carlo(figs, r1, r2)
        n_mc = int(r1.stable.size + r2.stable.size)
    t_mc = time.perf_counter() - t0 - t_freq
    from simulator.plotting import plot_paper_figures

    with bar_of(args, "drawing figures", len(figs)) as step:
        paths = plot_paper_figures(args.out, figs, args.format, title=args.titles, progress=step)
    wall = time.perf_counter() - t0
    psd = s.psd()
    payload = {"out": str(args.out), "files": [str(p) for p in paths], "convention": psd.convention,
               "psd": psd.name, "level": psd.level, "monte_carlo": bool(args.monte_carlo),
               "monte_carlo_points": n_mc, "realisations": args.realisations if args.monte_carlo else 0,
               "duration_s": args.duration if args.monte_carlo else 0.0,
               "wall_time_s": {"frequency_domain": t_freq, "monte_carlo": t_mc, "total": wall}}
    lines = [f"{len(paths)} figures in {str(Path(args.out))}/ ({psd.name} ({psd.level}), PSD convention "
             f"'{psd.convention}'" + (f"; Monte Carlo at {n_mc} points, {args.realisations} x "
                                      f"{args.duration:g} s" if args.monte_carlo else "") + ")"]
    lines += [f"  {p}" for p in paths]
    lines.append(f"wall time {wall:.1f} s (frequency domain {t_freq:.1f} s"
                 + (f", Monte Carlo {t_mc:.1f} s" if args.monte_carlo else "") + ")")
    emit(args, payload, "\n".join(lines))
    return 0
