"""A run file's statistics recomputed from its stored histories, and compared with the stored ones.

``bogie validate RUN.h5`` does not trust the ``statistics`` group: where the
file holds the histories of every output and both wheelset inputs, the
per-realisation band mean squares and the ensemble-mean Welch PSDs are formed
again from them, by the same estimators the engine streams into (the Welch
accumulator with the run's decimation), block by block and chunk by chunk so
that memory stays flat. A stored statistic that differs from its recomputation
by more than the storage precision allows means the file was changed after it
was written; a file without a ``statistics`` group is validated from its
histories alone.
"""

from __future__ import annotations

import numpy as np

from simulator.errors import InputError

#: Relative agreement asked of a recomputed statistic: the histories' own rounding (float32:
#: 2^-24 = 6e-8 per sample, float64: 1.1e-16) averaged over a record, with room for the sum order:
#: 1e-6 for float32 histories (measured up to 1.0e-8 on 1280 x 3 s), 1e-9 for float64. Mean squares
#: are compared value by value; a PSD bin against the largest bin of its channel, because the
#: histories' rounding is white and dominates the bins where the signal has next to no power
#: (measured 3.9e-5 value by value in such a bin, 6e-11 against the channel's largest).
REL_TOLERANCE = {"float32": 1e-6, "float64": 1e-9}
#: Rows of one recomputation block and steps of one chunk read from the file.
BLOCK_ROWS, CHUNK_STEPS = 64, 16384


def has_histories(run, plan) -> bool:
    """Whether the file stores every output's and both inputs' histories (all the statistics need)."""
    names = list(plan.output_names) + list(getattr(plan, "input_names", ("eta_front", "eta_rear")))
    try:
        return all(run.resolve_channel(n) in run.channels for n in names)
    except InputError:
        return False


def history_channels(run) -> list[str] | None:
    """The dataset paths of ``statistics/history_mean_square``'s columns; None where the file has no
    such dataset (format versions before 4, exports, statistics-only files)."""
    from simulator.io.runs import stored_history_paths

    f = getattr(run, "file", None)
    return None if f is None else stored_history_paths(f)


def statistics_from_histories(run, plan, stored: dict | None = None) -> dict:
    """The statistics of :attr:`simulator.io.runs.Run.statistics` that validation reads, recomputed.

    The Welch segment length and decimation are the file's own (``stored``, its statistics) where
    it states its segment length (files of earlier versions used other settings; one that states no
    decimation was not decimated: 1), else the plan's.

    Returns ``mean_square`` (N, n_y), ``history_mean_square`` (N, n_ch: every stored history's mean
    square over the whole record, columns ``history_channels``, the file's order where it has them),
    ``welch_frequency``, ``welch_psd`` (n_y + 2, n_f),
    ``welch_band_mean_square`` (N, n_y + 2), ``welch_nperseg``, ``welch_segments``,
    ``welch_decimation``.
    """
    from simulator.engine.ensemble import Block, Chunk
    from simulator.signals.spectra import WelchAccumulator

    n_r, n_t = run.n_realisations, run.n_time
    if n_t != plan.n_record:
        raise InputError(f"{run.path}: {n_t} stored steps, but its scenario plans {plan.n_record}")
    names = list(plan.output_names)
    acc = WelchAccumulator.for_plan(plan)
    stored = stored or {}
    if "welch_nperseg" in stored:
        acc = WelchAccumulator(1.0 / plan.dt, int(stored["welch_nperseg"]), plan.effective_band_hz,
                               channels=acc.channels, units=acc.units,
                               decimation=int(stored.get("welch_decimation", 1)))
    ms = np.empty((n_r, len(names)))
    # every stored history's whole-record mean square, in the stored dataset's column order
    by_path = {path: n for n, (path, _) in run.channels.items()}
    stored_paths = history_channels(run)
    paths = stored_paths if stored_paths is not None else list(by_path)
    unknown = [p for p in paths if p not in by_path]
    if unknown:
        raise InputError(f"{run.path}: statistics/history_mean_square names histories it does not hold "
                         f"({', '.join(unknown[:3])})")
    hist = [by_path[p] for p in paths]
    others = [n for n in hist if n not in names]  # the outputs' sums are the band statistic's own
    order = [(list(names) + others).index(n) for n in hist]  # hist's columns in [outputs, others]
    hms = np.empty((n_r, len(hist)))
    for r0 in range(0, n_r, BLOCK_ROWS):
        r1 = min(n_r, r0 + BLOCK_ROWS)
        sumsq = np.zeros((r1 - r0, len(names)))
        osq = np.zeros((r1 - r0, len(others)))
        for k0 in range(0, n_t, CHUNK_STEPS):
            k1 = min(n_t, k0 + CHUNK_STEPS)
            y = np.stack([run.read(n, slice(r0, r1), slice(k0, k1)) for n in names], axis=1).astype(float)
            inputs = {n: run.read(n, slice(r0, r1), slice(k0, k1)).astype(float) for n in acc.inputs}
            sumsq += np.einsum("rck,rck->rc", y, y)
            for c, n in enumerate(others):
                v = inputs[n] if n in inputs else run.read(n, slice(r0, r1), slice(k0, k1)).astype(float)
                osq[:, c] += np.einsum("rk,rk->r", v, v)
            acc.accept(Chunk(range(r0, r1), k0, outputs=y, eta_front=inputs.get("eta_front"),
                             eta_rear=inputs.get("eta_rear"), inputs=inputs))
        hms[r0:r1] = np.concatenate([sumsq, osq], axis=1)[:, order] / n_t
        acc.end_block(Block(range(r0, r1), sumsq / n_t))
        if plan.track.band_limited:
            ms[r0:r1] = sumsq / n_t
        else:  # filter and measured tracks: the band statistic is the Welch band integral
            ms[r0:r1] = np.asarray(acc.band_mean_square[-(r1 - r0):])[:, :len(names)]
    return {"mean_square": ms, "history_mean_square": hms, "history_channels": paths,
            "welch_frequency": acc.freqs, "welch_psd": acc.mean_psd,
            "welch_band_mean_square": np.asarray(acc.band_mean_square, dtype=float),
            "welch_nperseg": acc.nperseg, "welch_segments": acc.segments, "welch_decimation": acc.decimation}


def compare_statistics(stored: dict, recomputed: dict, dtype: str) -> list[str]:
    """The stored statistics that differ from their recomputation (one line each; empty: they agree)."""
    rel = REL_TOLERANCE.get(dtype, REL_TOLERANCE["float32"])
    problems = []
    keys = ("mean_square", "welch_psd", "welch_band_mean_square")
    if "history_mean_square" in stored:  # format 4: every stored sample is in one check
        keys += ("history_mean_square",)
    for key in keys:
        if key not in stored:
            problems.append(f"statistics/{key.replace('welch_', 'welch/')} is missing")
            continue
        a, b = np.asarray(stored[key], dtype=float), np.asarray(recomputed[key], dtype=float)
        if a.shape != b.shape:
            problems.append(f"statistics/{key.replace('welch_', 'welch/')} has shape {a.shape}, the histories "
                            f"give {b.shape}")
            continue
        apart = np.isnan(a) != np.isnan(b)
        nan_apart = int(np.count_nonzero(apart))
        if nan_apart:  # NaN rows (stopped or unwritten realisations) must be NaN in both
            problems.append(f"statistics/{key.replace('welch_', 'welch/')} is NaN where its recomputation from "
                            f"the histories is not, or the reverse, at {nan_apart} entries"
                            f"{_history_at(recomputed, key, apart)}")
            continue
        scale = np.abs(b) if key != "welch_psd" else np.abs(b).max(axis=-1, keepdims=True)
        scale = np.maximum(scale, np.finfo(float).tiny)
        err = np.abs(a - b) / scale
        worst = float(np.nanmax(err)) if a.size else 0.0
        if not worst <= rel:
            problems.append(f"statistics/{key.replace('welch_', 'welch/')} differs from its recomputation from "
                            f"the histories by {worst:.3g} relative{_history_at(recomputed, key, err)} "
                            f"(allowed {rel:g})")
    for key in ("welch_nperseg", "welch_segments", "welch_decimation"):
        if key in stored and int(stored[key]) != int(recomputed[key]):
            problems.append(f"statistics/welch {key[6:]} = {stored[key]} but the histories give {recomputed[key]}")
    return problems


def _history_at(recomputed: dict, key: str, where: np.ndarray) -> str:
    """" (HISTORY, realisation R)" of the worst (or first True) entry of ``history_mean_square``; "" else."""
    if key != "history_mean_square":
        return ""
    w = np.where(np.isnan(where), -np.inf, where.astype(float))
    r, c = np.unravel_index(int(np.argmax(w)), w.shape)
    return f" ({recomputed['history_channels'][c]}, realisation {r})"


#: Relative agreement asked of a stored figure that the plan determines (expected, predicted), derived
#: again by this version's code: files of earlier versions computed them otherwise (the interpolated
#: track's gain and images moved the expected r.m.s. by 3e-6, issue 14; tests/data/run_v1.h5 differs by
#: 2.3e-6), so 1e-4; an edit that changes what a reader concludes (x2, +10 %) is far beyond it.
PLAN_TOLERANCE = 1e-4


def compare_derived(stored: dict, mean_square: np.ndarray, plan) -> list[str]:
    """The stored ensemble figures (``rms``, ``standard_error`` from the mean squares; ``expected``,
    ``predicted`` from the plan) that differ from their derivation (one line each; issue 28: a file's
    ``statistics/rms`` or ``predicted`` x2 still "agreed", since nothing compared them)."""
    from simulator.engine.ensemble import ensemble_statistics, expected_mean_square, predicted_rms

    rms, se = ensemble_statistics(np.asarray(mean_square, dtype=float))
    derived = {"rms": (rms, REL_TOLERANCE["float64"]), "standard_error": (se, REL_TOLERANCE["float64"]),
               "expected": (np.sqrt(expected_mean_square(plan)), PLAN_TOLERANCE),
               "predicted": (predicted_rms(plan), PLAN_TOLERANCE)}
    problems = []
    for key, (want, rel) in derived.items():
        if key not in stored:
            continue  # (files of earlier versions lack some)
        have, want = np.asarray(stored[key], dtype=float), np.asarray(want, dtype=float)
        if have.shape != want.shape:
            problems.append(f"statistics/{key} has shape {have.shape}, expected {want.shape}")
            continue
        both = np.isfinite(have) & np.isfinite(want)
        if np.any(np.isfinite(have) != np.isfinite(want)):
            problems.append(f"statistics/{key} is not finite where its derivation is, or the reverse")
            continue
        worst = float(np.max(np.abs(have[both] - want[both]) / np.maximum(np.abs(want[both]), np.finfo(float).tiny),
                             initial=0.0))
        if not worst <= rel:
            what = "the mean squares" if key in ("rms", "standard_error") else "the file's scenario"
            problems.append(f"statistics/{key} differs from its derivation from {what} by {worst:.3g} relative "
                            f"(allowed {rel:g})")
    return problems
