"""``bogie export``: a selection of a run file's histories, to CSV or to a smaller run file."""

from __future__ import annotations

from simulator.cli.common import common_options, set_help

from simulator.signals.decimation import ATTENUATION_DB


def register(sub, name):
    p = sub.add_parser(
        name, help="export channels / realisations / a time window of a run file to CSV or HDF5, "
                   "optionally decimated")
    p.add_argument("run", metavar="RUN.h5", help="a run file written by bogie simulate --out")
    common_options(p, scenario=False, speed=False, track=False)
    set_help(p, "--out", "write the selection to FILE.csv or FILE.h5 (a smaller run file)")
    set_help(p, "--json", "print one JSON object: with --out, what was written; without, the selected "
                          "histories themselves (time_s, and per channel its unit and one list per realisation)")
    p.add_argument("--channels", metavar="LIST",
                   help="comma-separated channels (default: every stored one): the run's outputs "
                        "(frame_acceleration_rear, ...; centre, front, rear name the frame accelerations), "
                        "eta_front, eta_rear, and with --store all the states y_b, alpha_b, y_1, alpha_1, "
                        "y_2, alpha_2 and their velocities y_b_dot, ...; another vehicle's run: its outputs, "
                        "its inputs eta_<wheelset> and its states by name (carbody.phi, ...; bogie export "
                        "RUN.h5 --json without --channels lists what is stored)")
    p.add_argument("--realisations", metavar="SEL",
                   help="realisation indices: a Python slice (0:10, ::2, -5:) or a comma list (0,3,7); "
                        "default all")
    p.add_argument("--time", metavar="START:STOP",
                   help="time window [s] from the end of the warm-up, start inclusive, stop exclusive; "
                        "either may be omitted (2:, :10.5); default the whole record")
    p.add_argument("--decimate", type=int, default=1, metavar="N",
                   help="keep every N-th sample after an anti-alias low-pass: zero-phase FIR "
                        "(Kaiser window, pass band to 0.8 x the new Nyquist frequency with ripple <= 1e-4, "
                        f"stop band >= {ATTENUATION_DB:g} dB from the new Nyquist frequency) applied by "
                        "scipy.signal.resample_poly; samples beyond the window are used as filter margin "
                        "where the record has them (default 1: no filtering)")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    return p


# --------------------------------------------------------------------------- selections

def parse_index_selection(text: str | None, n: int, what: str = "--realisations") -> list[int]:
    """Indices 0..n-1 selected by a Python slice ("0:10", "::2", "-3:") or a comma list ("0,3,7")."""
    from simulator.errors import InputError

    if text is None or text.strip() == "":
        return list(range(n))
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) > 3:
                raise ValueError
            vals = [int(p) if p.strip() else None for p in parts]
            if len(vals) == 3 and vals[2] == 0:
                raise InputError(f"{what} {text!r}: the slice step must not be 0")
            idx = list(range(n))[slice(*vals)]
        else:
            idx = []
            for p in text.split(","):
                i = int(p)
                if not -n <= i < n:
                    raise InputError(f"{what} {text!r}: index {i} is outside 0..{n - 1}")
                idx.append(i % n)
    except InputError:
        raise
    except ValueError:
        raise InputError(f"{what} {text!r} is not a slice (START:STOP[:STEP]) or a comma list of "
                         "integers") from None
    if not idx:
        raise InputError(f"{what} {text!r} selects no realisation (the run has {n}: 0..{n - 1})")
    if len(set(idx)) != len(idx):
        raise InputError(f"{what} {text!r} selects an index twice")
    return idx


def parse_time_window(text: str | None, dt: float, n_t: int) -> tuple[int, int]:
    """Steps [k0, k1) with START <= k dt < STOP."""
    import math

    from simulator.errors import InputError

    if text is None or text.strip() == "":
        return 0, n_t
    parts = text.split(":")
    if len(parts) != 2:
        raise InputError(f"--time {text!r} must be START:STOP in seconds (either may be omitted)")
    try:
        lo = float(parts[0]) if parts[0].strip() else 0.0
        hi = float(parts[1]) if parts[1].strip() else math.inf
    except ValueError:
        raise InputError(f"--time {text!r} must be START:STOP in seconds (numbers)") from None
    if not (math.isfinite(lo) and lo >= 0) or math.isnan(hi):
        raise InputError(f"--time {text!r}: START must be a finite number >= 0")
    if lo / dt >= n_t:  # beyond the record (also where lo / dt overflows to inf)
        raise InputError(f"--time {text!r} selects no sample (the record is 0 to {(n_t - 1) * dt:.6g} s, "
                         f"step {dt:.6g} s)")
    k0 = max(0, math.ceil(lo / dt - 1e-9))
    k1 = n_t if hi == math.inf else min(n_t, max(0, math.ceil(hi / dt - 1e-9)))
    if k1 <= k0:
        raise InputError(f"--time {text!r} selects no sample (the record is 0 to {(n_t - 1) * dt:.6g} s, "
                         f"step {dt:.6g} s)")
    return k0, k1


def _unit_suffix(unit: str) -> str:
    return {"m/s^2": "m_s2", "m": "m", "rad": "rad", "m/s": "m_s", "rad/s": "rad_s", "1": ""}.get(
        unit, unit.replace("/", "_").replace("^", ""))


# --------------------------------------------------------------------------- the command

def run(args) -> int:
    import json
    from pathlib import Path

    import numpy as np

    from simulator.errors import InputError
    from simulator.signals.decimation import Decimator
    from simulator.io.runs import open_run

    if not args.out and not args.json:
        raise InputError("--out FILE.h5|FILE.csv is required (or --json to print the selection)")
    out = Path(args.out) if args.out else None
    kind = out.suffix.lower() if out is not None else "json"
    if out is not None and kind not in (".csv", ".h5", ".hdf5"):
        raise InputError(f"--out {args.out!r}: expected a .csv or .h5 file name")
    if out is not None and out.exists() and not args.force:
        raise InputError(f"output {str(out)!r} exists; use --force to overwrite it")
    if isinstance(args.decimate, bool) or args.decimate < 1:
        raise InputError(f"--decimate {args.decimate!r} must be an integer >= 1")
    src = Path(args.run)
    if out is not None and out.resolve() == src.resolve():
        raise InputError(f"--out {args.out!r} is the run file itself")

    with open_run(src) as run_file:
        stored = list(run_file.channels)
        if not stored:
            raise InputError(f"{str(src)!r} holds statistics only (store 'statistics'): no history to export")
        if args.channels:
            # the short names of format 1 (centre, front, rear) still name the frame accelerations
            channels = [run_file.resolve_channel(c.strip()) for c in args.channels.split(",") if c.strip()]
            for c in channels:
                if c not in run_file.channels:
                    raise InputError(f"--channels: unknown channel {c!r}; {str(src)!r} stores: {', '.join(stored)}")
            if len(set(channels)) != len(channels):
                raise InputError(f"--channels {args.channels!r} names a channel twice")
            if not channels:
                raise InputError("--channels selects no channel")
        else:
            channels = stored
        n_r, n_t, dt = run_file.n_realisations, run_file.n_time, run_file.dt
        rows = parse_index_selection(args.realisations, n_r)
        k0, k1 = parse_time_window(args.time, dt, n_t)
        q = int(args.decimate)
        if q > k1 - k0:  # its anti-alias filter (length about 20 q) would outgrow the selection itself
            raise InputError(f"--decimate {q} exceeds the {k1 - k0} samples selected; accepted 1 to {k1 - k0}")
        dec = Decimator(q)
        n_out = -(-(k1 - k0) // q)
        if n_out < 1:
            raise InputError("the selection holds no sample after decimation")
        lead = min(dec.margin, (k0 // q) * q)
        tail = min(dec.margin, n_t - k1)
        rstart = k0 - lead
        times = (k0 + q * np.arange(n_out)) * dt
        realisation_index = run_file.realisations[rows]
        selection = (f"channels {','.join(channels)}; realisations {args.realisations or 'all'}; "
                     f"time {times[0]:.9g} to {times[-1]:.9g} s; decimate {q}")
        meta = run_file.metadata

        def rows_of(channel):
            for j, r in enumerate(rows):
                x = run_file.read(channel, int(r), slice(rstart, k1 + tail))
                yield j, dec(x, lead, n_out)

        if kind == "json":  # --json alone: the selection itself on stdout
            data = {c: {"unit": run_file.channels[c][1],
                        "values": [[float(v) for v in y] for _, y in rows_of(c)]} for c in channels}
            print(json.dumps({"source": str(src), "selection": selection, "decimation_filter": dec.description,
                              "dt_s": dt * q, "realisations": [int(v) for v in realisation_index],
                              "time_s": times.tolist(), "channels": data,
                              "layout": "channels[NAME].values[j][k]: realisation realisations[j] at time_s[k]"},
                             indent=2, allow_nan=True))
            return 0
        if kind == ".csv":
            from simulator.io.tabular import write_csv

            cols = {"time_s": times}
            for c in channels:
                suffix = _unit_suffix(run_file.channels[c][1])
                for j, y in rows_of(c):
                    cols[f"{c}_r{int(realisation_index[j])}" + (f"_{suffix}" if suffix else "")] = y
            info = {"format": "bogie-hunting-export-csv", "source": str(src),
                    "source_format": f"{meta.get('format')} v{meta.get('format_version')}",
                    "selection": selection, "decimation_filter": dec.description,
                    "dt_s": dt * q, "speed_m_s": meta.get("speed_m_s"), "method": meta.get("method"),
                    "seed": meta.get("seed"), "psd": meta.get("psd"), "level": meta.get("level"),
                    "convention": meta.get("convention"), "track_method": meta.get("track_method"),
                    "columns": "time_s, then CHANNEL_rK_UNIT for channel CHANNEL of realisation K "
                               "(m_s2 = m/s^2, m, rad, m_s = m/s, rad_s = rad/s)"}
            write_csv(out, cols, info, force=True)
        else:
            from simulator.io.exports import SelectionWriter

            w = SelectionWriter(out, run_file, channels=channels, rows=rows, times=times, dt=dt * q,
                                export_attrs={"export_of": str(src), "export_selection": selection,
                                              "export_decimate": q, "export_filter": dec.description,
                                              "export_time_offset_s": float(times[0])}, force=args.force)
            try:
                for c in channels:
                    for j, y in rows_of(c):
                        w.write(c, j, y)
                w.close()
            except BaseException:
                w.abort()
                raise

    payload = {"out": str(out), "source": str(src), "format": "csv" if kind == ".csv" else "bogie-hunting-run",
               "channels": channels, "realisations": [int(v) for v in realisation_index],
               "time_s": [float(times[0]), float(times[-1])], "samples": int(n_out), "dt_s": dt * q,
               "decimate": q, "filter": dec.description}
    if args.json:
        print(json.dumps(payload, indent=2))
    elif not args.quiet:
        print(f"wrote {len(channels)} channel(s) x {len(rows)} realisation(s) x {n_out} samples "
              f"({times[0]:.6g} to {times[-1]:.6g} s, dt = {dt * q:.6g} s"
              + (f", decimated by {q}" if q > 1 else "") + f") to {out}")
    return 0
