"""``bogie track``: write synthetic (or resampled measured) alignment profiles; ``--quality``: D1/D2 sigma."""

from __future__ import annotations

from simulator.cli.common import common_options, emit, scenario_from_args, set_help


def register(sub, name):
    p = sub.add_parser(name, help="write synthetic or resampled alignment profiles (CSV or HDF5)")
    common_options(p, speed=False)
    set_help(p, "--out", "write the profiles to FILE.csv or FILE.h5")
    set_help(p, "--json", "print one JSON object: with --out, what was written; without, the profiles "
                          "themselves (x_m, eta_m [m], one list per profile) and their metadata")
    p.add_argument("--length", type=float, default=1000.0, metavar="METRES", help="profile length [m] (default 1000)")
    p.add_argument("--dx", type=float, default=0.05, metavar="METRES", help="grid step [m] (default 0.05)")
    p.add_argument("--seed", type=int, metavar="N", help="root seed (default: simulation.seed)")
    p.add_argument("--realisations", type=int, default=1, metavar="N", help="number of profiles (default 1)")
    p.add_argument("--method", choices=("spectral", "filter"), help="synthesis method (default: track.method)")
    p.add_argument("--plot", metavar="FILE.png|pdf|svg",
                   help="also plot the Welch PSD over the target PSD (the suffix chooses the format)")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    p.add_argument("--allow-large", action="store_true",
                   help="synthesise even when the estimate exceeds the memory available")
    p.add_argument("--quality", action="store_true",
                   help="print the spectrum's alignment standard deviation in the EN 13848 bands D1 (3-25 m) "
                        "and D2 (25-70 m); alone (without --out) nothing is synthesised")
    return p


def _quality(psd) -> tuple[dict, list[str]]:
    """``--quality``: the spectrum's band standard deviations (JSON in metres, table in mm)."""
    from simulator.track.quality import quality_report, report_lines

    report = quality_report(psd)
    payload = {"psd": psd.name, "level": psd.level, "convention": psd.convention,
               "quality": report["track_quality"], "track_scale": report["track_scale"]}
    return payload, [f"{psd.name} ({psd.level}), convention '{psd.convention}'", *report_lines(psd)]


def run(args) -> int:
    import math
    from pathlib import Path

    import numpy as np
    import scipy.fft

    from simulator.errors import InputError
    from simulator.track.synthesis import SpectralTrack, filter_profiles, realisation_seeds

    s = scenario_from_args(args)
    if args.quality and not args.out:
        # Alone, --quality needs only the spectrum: nothing is synthesised or written.
        payload, lines = _quality(s.psd())
        if s["track.psd"] == "measured":
            lines[0] += " (the spectrum a measured track's prediction assumes, not the profile's)"
        emit(args, payload, "\n".join(lines))
        return 0
    if not (math.isfinite(args.length) and args.length > 0):
        raise InputError(f"--length {args.length!r} m must be > 0")
    if not (math.isfinite(args.dx) and args.dx > 0):
        raise InputError(f"--dx {args.dx!r} m must be > 0")
    if args.realisations < 1:
        raise InputError(f"--realisations {args.realisations} must be >= 1")
    if not args.out and not args.json:
        raise InputError("--out FILE.csv|FILE.h5 is required (or --json to print the profiles, "
                         "or --quality alone, which writes nothing)")
    out = Path(args.out) if args.out else None
    if out is not None and out.suffix.lower() not in (".csv", ".h5", ".hdf5"):
        raise InputError(f"--out {args.out!r}: expected a .csv or .h5 file name")
    if out is not None and out.exists() and not args.force:
        raise InputError(f"output {str(out)!r} exists; use --force to overwrite it")
    if args.plot:
        from simulator.io.files import check_figure_path

        check_figure_path(args.plot, force=args.force, what="--plot")
    seed = s["simulation.seed"] if args.seed is None else args.seed
    method = args.method or s["track.method"]
    n_float = args.length / args.dx + 1
    from simulator.engine.resources import check_memory, run_memory_bytes

    # the profiles and their spectra: 2 x 24 bytes per sample and profile (measured: 20 profiles of 1e6
    # samples peak at 0.26 GB spectral, 0.50 GB filter; this estimates 1.2 GB)
    check_memory(run_memory_bytes(0, 0, 2 * args.realisations, n_float), f"{args.realisations} profiles of "
                 f"{n_float:.4g} samples", allow_large=args.allow_large)
    n = int(math.floor(args.length / args.dx + 1e-9)) + 1
    x = args.dx * np.arange(n)
    lam = (s["track.wavelength_min_m"], s["track.wavelength_max_m"])
    psd = s.psd()
    meta = {"psd": psd.name, "level": psd.level, "convention": psd.convention, "dx_m": args.dx,
            "seed": seed, "method": method, "wavelength_band_m": list(lam) if method == "spectral" else "grid"}
    if s["track.sigma_d1_m"] > 0:
        meta.update(sigma_d1_target_m=s["track.sigma_d1_m"], psd_factor=psd.factor)
    if s["track.psd"] == "measured":
        prof = s.measured_profile(max_gap_m=None)
        eta = prof.resample(args.dx, n)[None, :]
        meta.update(method="measured", source=prof.source)
    elif method == "spectral":
        if args.dx >= lam[0] / 2:
            raise InputError(f"--dx {args.dx:g} m is too coarse for track.wavelength_min_m = {lam[0]:g} m "
                             "(needs dx < lambda_min / 2)")
        period = scipy.fft.next_fast_len(max(n, math.ceil(lam[1] / args.dx))) * args.dx
        track = SpectralTrack(psd, period, lam, s["track.amplitudes"])
        eta = np.empty((args.realisations, n))
        for r, seq in enumerate(realisation_seeds(seed, args.realisations)):
            track.profile(seq, args.dx, n, out=eta[r])
        meta.update(period_m=period, amplitudes=s["track.amplitudes"])
    else:
        eta = np.concatenate(list(filter_profiles(psd, args.dx, n, realisation_seeds(seed, args.realisations))),
                             axis=0).T
    if args.plot:
        from simulator.plotting import plot_track_psd

        plot_track_psd(args.plot, eta, args.dx, psd, lam if method == "spectral" else None)
    if out is None:  # --json alone: the profiles on stdout
        payload = dict(meta, x_m=x.tolist(), eta_m=eta.tolist(), profiles=int(eta.shape[0]), samples=n,
                       units={"x_m": "m", "eta_m": "m"}, plot=args.plot)
        if args.quality:
            payload.update(_quality(psd)[0])
        emit(args, payload, "")
        return 0
    if out.suffix.lower() == ".csv":
        from simulator.io.tabular import write_csv

        cols = {"x_m": x, "eta_m": eta[0]}
        cols.update({f"eta_m_{r}": eta[r] for r in range(1, eta.shape[0])})
        write_csv(out, cols, meta, force=args.force)
    else:
        from simulator.io.curves import write_profiles

        write_profiles(out, x, eta, meta, force=args.force)
    written = (f"wrote {eta.shape[0]} profile(s) of {n} samples ({args.length:g} m, dx = {args.dx:g} m, "
               f"{method}, {psd.name} {psd.level}, convention '{psd.convention}') to {out}"
               + (f", and their PSD plot to {args.plot}" if args.plot else ""))
    if args.quality or args.json:
        payload, lines = _quality(psd) if args.quality else (dict(meta), [])
        payload.update(out=str(out), profiles=int(eta.shape[0]), samples=n, plot=args.plot)
        emit(args, payload, "\n".join(lines + [written]))
    elif not args.quiet:
        print(written)
    return 0
