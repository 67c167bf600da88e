"""Tests written to kill the surviving mutants of ``simulator/analysis/hunting.py`` and
``simulator/analysis/bifurcation.py`` (the run and its survivors: docs/testing.md, "Mutation testing").

Every expected value comes from outside the code under test:

* the hunting detector's records are square waves built here, sample by sample, on a dyadic step
  (dt = 1/1024 s, f_h = 2 Hz: the band's half-cycle limits 1/(4 f_h) = 128 samples and 1/f_h = 512
  samples are exact in binary, so a half-cycle of exactly the limit's length is representable).
  The expected flags and onsets are counted by hand from the episode rule of the module docstring
  and its two documented edge rules: the record's first half-cycle is not counted (it may be
  partial) unless it follows a stretch of zeros ("a change away from unknown only starts the first
  half-cycle"), and the last half-cycle of a record never closes;
* the continuation's amplitude is recomputed here by stepping the plan's own model once over the
  whole continuation and taking the largest |y_i| over the last window of step starts, the
  docstring's definition (the integrator is shared, the windowing is not);
* the hunting frequency is recomputed from numpy's eigenvalues of the state matrix, the docstring's
  "slowest-decaying mode above 0.5 Hz";
* the Wilson interval is written out in closed form (Wilson 1927);
* the bifurcation's records are hand-built sinusoids of known frequency, dataclass values built by
  hand, and the input rules of ``bifurcation``'s docstring.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from simulator.analysis.hunting import (CONTINUATION_S, CONTINUATION_WINDOW_S, SUSTAINED_M, Continuation,
                                        HuntingDetector, hunting_frequency)
from simulator.engine.ensemble import Chunk

DT = 1.0 / 1024.0   # a dyadic step: every sample time and difference below is exact
F_H = 2.0           # half-cycle band: 128 .. 512 samples
DELTA = 0.0075      # the flange clearance used as the threshold
A = 0.008           # a square wave's level beyond it


def _square(lengths, level=A, lead_zeros=0, first_sign=1.0):
    """Alternating runs of +-level with the given lengths (samples), after ``lead_zeros`` zeros."""
    parts = [np.zeros(lead_zeros)]
    sign = first_sign
    for n in lengths:
        parts.append(np.full(n, sign * level))
        sign = -sign
    return np.concatenate(parts)


def _run(signals, *, chunk=None, starts=None, cycles=5, n_realisations=None, first=0, rear=None,
         continuation=None, states_rows=None):
    """A detector fed the front-wheelset signals (rear: zeros unless given), in chunks of ``chunk`` samples
    or from the chunk starts ``starts``."""
    n_r = len(signals)
    n = max(s.size for s in list(signals) + list(rear or []))
    st = np.zeros((n_r, 12, n))
    for i, s in enumerate(signals):
        st[i, 2, :s.size] = s
        if rear is not None:
            st[i, 4, :rear[i].size] = rear[i]
    if states_rows is not None:
        for row, values in states_rows.items():
            st[:, row, :] = values
    det = HuntingDetector(DT, DELTA, F_H, cycles, n_r if n_realisations is None else n_realisations,
                          continuation=continuation)
    if starts is None:
        starts = range(0, n, n if chunk is None else chunk)
    edges = list(starts) + [n]
    zero = np.zeros((n_r, n))
    for s0, s1 in zip(edges[:-1], edges[1:]):
        det.accept(Chunk(range(first, first + n_r), s0, states=st[:, :, s0:s1],
                         eta_front=zero[:, s0:s1], eta_rear=zero[:, s0:s1]))
    return det


# --------------------------------------------------------------------------- the episode rule, counted by hand


def test_ten_counted_half_cycles_make_hunting_and_nine_do_not():
    # One chunk. 12 runs of 256 samples (a 2 Hz square wave, half-cycle 0.25 s, inside 0.125..0.5 s), 8 mm
    # > 7.5 mm: run 1 is the record's first half-cycle (not counted), run 12 never closes, so runs 2..11
    # count: 10 = 2 x 5 cycles -> an episode whose onset is run 2's start, 256 samples = 0.25 s (exact).
    # 11 runs leave 9: no episode.
    det = _run([_square([256] * 12), _square([256] * 11)])
    assert det.hunted.tolist() == [True, False] and det.episode.tolist() == [True, False]
    assert det.onset[0] == 0.25 and math.isnan(det.onset[1])


@pytest.mark.parametrize("chunk, starts", [(None, None), (256, None), (100, None), (None, "changes")])
def test_the_count_does_not_depend_on_the_chunks(chunk, starts):
    # A first run of 100 samples (too short for the band: it breaks a run of qualifying half-cycles whether
    # it is counted or not), then runs of 256: with 11 of them runs 2..11 count (10) and the 12th never
    # closes -> an episode from run 2's start, sample 100; with 10 of them 9 count -> none. Fed in one chunk,
    # in chunks of 256 or 100, or in chunks that start exactly on every sign change (the carried sign meets
    # a new one at a chunk's first sample).
    sigs = [_square([100] + [256] * 11), _square([100] + [256] * 10)]
    det = _run(sigs, chunk=chunk, starts=None if starts is None else [0] + [100 + 256 * k for k in range(11)])
    assert det.hunted.tolist() == [True, False]
    assert det.onset[0] == 100 * DT and math.isnan(det.onset[1])


@pytest.mark.parametrize("chunk", [None, 256, 100, 300])
def test_the_record_s_first_half_cycle_is_not_counted_whichever_chunk_it_ends_in(chunk):
    # 11 runs of 256 samples: run 1 is the record's first half-cycle (may be partial: not counted), run 11
    # never closes, so runs 2..10 count: 9, no episode (counted by hand, as in the test above). Fed in
    # chunks of 256 or 100 the first sign change falls after the first chunk; the detector counted run 1
    # there (the carried sign was no longer "unknown"): 10 half-cycles, an episode from sample 0. The
    # flags and onsets must not depend on the chunking (the engine's chunk is 4096 steps, or the record).
    det = _run([_square([256] * 11), _square([256] * 12)], chunk=chunk)
    assert det.episode.tolist() == [False, True]
    assert det.onset[1] == 256 * DT and math.isnan(det.onset[0])


def test_a_change_away_from_unknown_on_a_chunk_s_first_sample_starts_the_first_half_cycle():
    # 256 zeros, then 11 runs of 256: as one chunk, the change away from "unknown" at sample 256 starts run
    # 1, which counts (runs 1..10: an episode from sample 256, test_after_leading_zeros_the_first_run_counts).
    # In chunks of 256 that change falls on the second chunk's first sample, where it went unregistered
    # (run 1 then began at the record's start, 512 samples, still inside the band): the same flags and
    # onset either way.
    for chunk in (None, 256, 128):
        det = _run([_square([256] * 11, lead_zeros=256)], chunk=chunk)
        assert det.episode.tolist() == [True], chunk
        assert det.onset[0] == 256 * DT, chunk


def test_after_leading_zeros_the_first_run_counts():
    # 300 zeros (sign unknown) and then 11 runs: the change away from "unknown" starts run 1, which is then
    # a whole half-cycle and counts; runs 1..10 count (run 11 never closes): 10 -> an episode from run 1's
    # start, sample 300 (300/1024 s, exact). Without the zeros the same 11 runs give only 9.
    det = _run([_square([256] * 11, lead_zeros=300), _square([256] * 11)])
    assert det.hunted.tolist() == [True, False]
    assert det.onset[0] == 300 * DT


def test_zeros_inside_a_half_cycle_keep_its_sign():
    # A first run of 100 samples (outside the band), then 12 blocks of 200 samples at the level followed by
    # 56 zeros, alternating in sign: the zeros keep the sign before them (a forward fill), so every block
    # is a half-cycle of 256 samples, as in a plain square wave: blocks 1..11 close and count -> an episode
    # with onset at block 1's start, sample 100. Were a zero a sign change of its own, the half-cycles
    # would be 200 and 56 samples, the 56 below the band's 128: no episode. In one chunk, in chunks of
    # 256, 200 and 37, and in chunks of 356 (the second starts on a sign change).
    one = np.concatenate([np.full(100, A)] + [np.concatenate([np.full(200, s * A), np.zeros(56)])
                                               for s in [-1.0, 1.0] * 6])
    for chunk in (None, 256, 200, 37, 356):
        det = _run([one], chunk=chunk)
        assert det.hunted.tolist() == [True], chunk
        assert det.onset[0] == 100 * DT, chunk


def _pieces(runs):
    """A record from (level, length) pieces, signs alternating from +; a list of levels per run (its
    samples) is allowed for a run."""
    out, sign = [], 1.0
    for r in runs:
        out.append(sign * np.asarray(r, dtype=float))
        sign = -sign
    return np.concatenate(out)


def test_chunks_that_start_just_before_at_or_on_a_zero_before_a_sign_change():
    # A first run of 100 samples (outside the band: it breaks a count whether counted or not), then runs of
    # exactly 128 samples (the band's lower edge, included): with 11 of them runs 2..11 count -> an episode
    # from sample 100. The same record in chunks that start one sample before every sign change, and in
    # chunks of one sample, must give the same: a chunk's first sample is its own, the sign before it the
    # carried one. And a record whose runs end with a zero sample (127 at the level, then 0: the zero keeps
    # the sign, so every half-cycle is still 128 samples) fed in chunks that start on those zeros.
    sig = _square([100] + [128] * 11)
    changes = [100 + 128 * k for k in range(11)]
    for starts in (None, [0] + [c - 1 for c in changes], list(range(sig.size))):
        det = _run([sig], starts=starts)
        assert det.hunted.tolist() == [True] and det.onset[0] == 100 * DT
    z = _pieces([[A] * 99 + [0.0]] + [[A] * 127 + [0.0]] * 11)
    det = _run([z], starts=[0] + [c - 1 for c in changes])
    assert det.hunted.tolist() == [True] and det.onset[0] == 100 * DT


def test_a_half_cycle_s_peak_is_its_own():
    # Runs of 256 samples at 6 mm (below the 7.5 mm threshold) except one sample at 8 mm, the 101st of each
    # run: every half-cycle peaks at 8 mm and qualifies (12 runs: an episode). Fed in chunks that start on
    # those samples, the 8 mm sample is the first of a chunk and still belongs to its half-cycle.
    run = [0.006] * 100 + [A] + [0.006] * 155
    sig = _pieces([run] * 12)
    for starts in (None, [0] + [256 * k + 100 for k in range(12)]):
        det = _run([sig], starts=starts)
        assert det.hunted.tolist() == [True]
    # Runs alternating 6 mm and 8 mm (every other half-cycle below the threshold: never 10 in a row), fed in
    # chunks that start on every sign change: the first sample of a chunk belongs to the new half-cycle, so
    # the 6 mm ones stay below: no episode.
    alt = _pieces([[0.006 if k % 2 == 0 else A] * 256 for k in range(24)])
    det = _run([alt], starts=[0] + [256 * k for k in range(1, 24)])
    assert det.hunted.tolist() == [False]


def test_empty_chunks_change_nothing():
    # Chunks with no samples between the chunks of a record: the same answer as without them, for a record
    # that hunts (8 mm) and one that does not (6 mm, below the threshold), with and without a continuation.
    sig = _square([256] * 12)
    low = _square([256] * 12, level=0.006)
    n = sig.size
    st = np.zeros((2, 12, n))
    st[0, 2], st[1, 2] = sig, low
    for cont in (None, _Stand([True, False])):
        det = HuntingDetector(DT, DELTA, F_H, 5, 2, continuation=cont)
        for s0 in range(0, n, 256):
            for a, b in ((s0, s0), (s0, s0 + 256)):
                det.accept(Chunk(range(2), a, states=st[:, :, a:b], eta_front=np.zeros((2, b - a)),
                                 eta_rear=np.zeros((2, b - a))))
        assert det.episode.tolist() == [True, False]
        det.end_block(_Block(range(2)))
        assert det.hunted.tolist() == ([True, False] if cont is None else [True, False])


def test_the_displacement_is_relative_to_the_track():
    # d = y_i - eta_i: a wheelset that follows an 8 mm square-wave alignment exactly (y = eta) has d = 0 and
    # does not hunt; one that stands still on it (y = 0) has |d| = 8 mm and does (12 runs of 256).
    eta = _square([256] * 12)
    n = eta.size
    st = np.zeros((2, 12, n))
    st[0, 2] = eta
    e = np.stack([eta, eta])
    det = HuntingDetector(DT, DELTA, F_H, 5, 2)
    det.accept(Chunk(range(2), 0, states=st, eta_front=e, eta_rear=np.zeros((2, n))))
    assert det.hunted.tolist() == [False, True]


@pytest.mark.parametrize("n, hunts", [(128, True), (127, False), (512, True), (513, False)])
def test_the_band_edges_are_inclusive(n, hunts):
    # 1/(4 f_h) <= half-cycle <= 1/f_h: at f_h = 2 Hz, 128 and 512 samples of 1/1024 s are exactly the
    # limits (included); one sample shorter or longer is outside. 12 runs: 10 counted.
    det = _run([_square([n] * 12)])
    assert det.hunted.tolist() == [hunts]
    if hunts:
        assert det.onset[0] == n * DT


@pytest.mark.parametrize("level, hunts", [(DELTA, False), (np.nextafter(DELTA, 1.0), True)])
def test_the_peak_must_exceed_the_threshold(level, hunts):
    # "whose peak |d| exceeds the threshold": a peak equal to the clearance does not; one ulp above does.
    det = _run([_square([256] * 12, level=level)])
    assert det.hunted.tolist() == [hunts]


def test_a_half_cycle_outside_the_rule_restarts_the_count():
    # runs 2..9 count (8), run 10 is 64 samples (< 128: outside the band), runs 11..19 count (9), run 20
    # never closes: at most 9 consecutive, no episode. One run more after the break (11..20, 10) is an
    # episode whose onset is run 11's start: 9 x 256 + 64 samples = 2368/1024 s.
    short = [256] * 9 + [64] + [256] * 10
    det = _run([_square(short), _square(short + [256])])
    assert det.hunted.tolist() == [False, True]
    assert det.onset[1] == (9 * 256 + 64) * DT
    # the same with a half-cycle of the right length whose peak is too small (6 mm) in place of the short one
    low = np.concatenate([_square([256] * 9), np.full(256, 0.006 * (-1) ** 9), -_square([256] * 11, first_sign=-1.0)])
    det = _run([low[:19 * 256 + 256], low])
    assert det.hunted.tolist() == [False, True]
    assert det.onset[1] == 10 * 256 * DT


def test_cycles_sets_the_number_of_half_cycles():
    # cycles = 3 -> 6 counted half-cycles: 8 runs (runs 2..7 count) hunt, 7 runs (2..6: 5) do not.
    det = _run([_square([256] * 8), _square([256] * 7)], cycles=3)
    assert det.hunted.tolist() == [True, False]
    assert det.cycles == 3


def test_the_onset_is_the_earliest_of_the_wheelsets():
    # the front wheelset's episode starts at sample 1024 (after zeros), the rear one's at 512: the rear is
    # scanned after the front, and the realisation's onset is the earlier, 0.5 s.
    front = _square([256] * 11, lead_zeros=1024)
    rear = _square([256] * 11, lead_zeros=512)
    det = _run([front], rear=[rear])
    assert det.hunted.tolist() == [True]
    assert det.onset[0] == 0.5
    # and the other way round: the front earlier, the rear later; still the earlier, 0.5 s
    det = _run([rear], rear=[front])
    assert det.onset[0] == 0.5


def test_the_arrays_grow_to_the_realisations_seen():
    # n_realisations = 0 (the default) and a chunk of realisations 3 and 4, realisation 3 with an episode
    # (onset 0.25 s), 4 without: the flags grow to the episode's realisation, 4 entries, 3 set (the
    # others' onset NaN); and then to 6 when realisation 5 has one (onset 0.25 s).
    zero = _run([_square([256] * 12)], n_realisations=0)    # realisation 0 of an empty detector
    assert zero.hunted.tolist() == [True] and zero.hunted.dtype == bool and zero.episode.dtype == bool
    two = _run([_square([256] * 12), _square([256] * 12)], n_realisations=0, first=3)   # 3 and 4 both
    assert two.hunted.tolist() == [False, False, False, True, True]
    det = _run([_square([256] * 12), _square([256] * 5)], n_realisations=0, first=3)
    assert det.hunted.dtype == bool and det.episode.dtype == bool
    assert det.hunted.tolist() == [False, False, False, True]
    assert det.episode.tolist() == [False, False, False, True]
    assert det.onset.shape == (4,) and det.onset[3] == 0.25 and np.isnan(det.onset[:3]).all()
    sig = _square([256] * 12)
    st = np.zeros((1, 12, sig.size))
    st[0, 2] = sig
    det.end_block()
    det.accept(Chunk(range(5, 6), 0, states=st, eta_front=np.zeros((1, sig.size)), eta_rear=np.zeros((1, sig.size))))
    assert det.hunted.tolist() == [False, False, False, True, False, True]
    assert det.episode.tolist() == [False, False, False, True, False, True]
    assert det.onset[5] == 0.25 and np.isnan(det.onset[4])
    # and the same from the default constructor (its n_realisations defaults to 0: a default pin, not physics)
    d = HuntingDetector(DT, DELTA, F_H)
    assert d.hunted.size == 0 and d.cycles == 5


# --------------------------------------------------------------------------- the continuation's bookkeeping


class _Stand:
    """A stand-in continuation: records the states it is given and answers with preset flags."""

    def __init__(self, answers):
        self.answers, self.given, self.realisations, self.seconds = list(answers), [], 0, 0.0
        self.duration_s, self.window_s, self.threshold_m = 15.0, 2.0, 5e-4

    def sustained(self, x0):
        self.given.append(np.array(x0))
        h = np.array(self.answers[:x0.shape[1]], dtype=bool)
        del self.answers[:x0.shape[1]]
        return h, np.where(h, 1e-2, 0.0)

    def describe(self):
        return {"duration_s": 15.0, "window_s": 2.0, "threshold_m": 5e-4, "realisations": self.realisations,
                "cost_s": self.seconds}


class _Block:
    def __init__(self, realisations):
        self.realisations = realisations


def test_the_continuation_starts_at_the_first_episode_s_end_or_at_the_record_s_end():
    # Row 0 of the state carries the sample index, so the state handed to the continuation says where it
    # was taken. Realisation 0: 14 runs of 256; the 10th counted half-cycle (run 11) closes at run 12's
    # first sample, 11 x 256 = 2816: the state there (the later runs do not move it). Realisation 1 (no
    # episode: 6 runs) continues from its last recorded sample, 14 x 256 - 1 = 3583. The stand-in says 0
    # did not sustain and 1 did: hunted follows it, the episodes follow the rule.
    n = 14 * 256
    stand = _Stand([False, True])
    det = _run([_square([256] * 14), _square([256] * 6)], chunk=500, continuation=stand,
               states_rows={0: np.arange(n, dtype=float)})
    assert det.hunted.tolist() == [False, False]   # nothing decided before the block ends
    det.end_block(_Block(range(0, 2)))
    assert len(stand.given) == 1 and stand.given[0].shape == (12, 2)
    assert stand.given[0][0].tolist() == [2816.0, n - 1.0]
    assert det.hunted.tolist() == [False, True] and det.episode.tolist() == [True, False]
    assert det.count == 2
    # a second block: only its own realisation is continued (the first block's states are gone)
    stand.answers = [True]
    det2 = det
    det2.accept(Chunk(range(2, 3), 0, states=np.zeros((1, 12, 10)), eta_front=np.zeros((1, 10)),
                      eta_rear=np.zeros((1, 10))))
    det2.end_block(_Block(range(2, 3)))
    assert len(stand.given) == 2 and stand.given[1].shape == (12, 1)
    assert det2.hunted.tolist() == [False, True, True] and det2.count == 3
    # the arrays grew to realisation 2 (no episode there, onset NaN), as booleans and floats
    assert det2.episode.tolist() == [True, False, False] and np.isnan(det2.onset[2]) and det2.onset.size == 3
    assert det2.hunted.dtype == bool and det2.episode.dtype == bool and det2.onset.dtype == np.float64
    # a block's states are continued once: ending the same blocks again continues nothing more
    det2.end_block(_Block(range(0, 3)))
    assert len(stand.given) == 2


def test_end_block_without_a_block_or_without_states_continues_nothing():
    stand = _Stand([True, True])
    det = _run([_square([256] * 12), _square([256] * 12)], continuation=stand)
    det.end_block()          # no block: nothing continued, nothing counted
    assert stand.given == [] and det.count == 0 and det.hunted.tolist() == [False, False]
    empty = HuntingDetector(DT, DELTA, F_H, 5, 2, continuation=_Stand([True, True]))
    empty.end_block(_Block(range(0, 2)))   # no chunk accepted: no state to continue from
    assert empty.continuation.given == [] and empty.count == 2 and empty.hunted.tolist() == [False, False]


def test_without_a_continuation_the_episode_is_the_verdict():
    det = _run([_square([256] * 12)])
    det.end_block(_Block(range(0, 1)))
    assert det.hunted.tolist() == [True] and det.count == 1


# --------------------------------------------------------------------------- checkpoint, restore, merge, summary


def _wilson(k, n, z=1.959963984540054):
    # Wilson (1927), the closed form; z the 97.5 % normal quantile
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def _hand_detector():
    # four realisations set by hand: 0 and 2 hunted (onsets 1.0 and 3.0 s), 1 an episode that did not sustain
    det = HuntingDetector(DT, DELTA, F_H, 5, 4)
    det.hunted[:] = [True, False, True, False]
    det.episode[:] = [True, True, True, False]
    det.onset[:] = [1.0, 2.0, 3.0, np.nan]
    det.count = 4
    return det


def test_checkpoint_and_restore_carry_every_flag():
    det = _hand_detector()
    cp = det.checkpoint()
    assert set(cp) == {"hunted", "episodes", "onset_s", "count", "threshold_m", "frequency_hz", "cycles"}
    assert cp["count"] == 4 and cp["threshold_m"] == DELTA and cp["frequency_hz"] == F_H and cp["cycles"] == 5
    back = HuntingDetector(DT, DELTA, F_H, 5, 4)
    back.restore(cp)
    assert back.hunted.tolist() == [True, False, True, False]
    assert back.episode.tolist() == [True, True, True, False]
    np.testing.assert_array_equal(back.onset, [1.0, 2.0, 3.0, np.nan])
    assert back.count == 4
    # a checkpoint written before the continuation has no "episodes": its "hunted" were the episodes
    old = {k: v for k, v in cp.items() if k != "episodes"}
    older = HuntingDetector(DT, DELTA, F_H, 5, 4)
    older.restore(old)
    assert older.episode.tolist() == [True, False, True, False]
    # a checkpoint's copy is its own
    cp["hunted"][0] = False
    assert det.hunted[0]


def test_merge_places_a_block_and_adds_its_continuation_cost():
    stand = _Stand([])
    det = HuntingDetector(DT, DELTA, F_H, 5, 6, continuation=stand)
    det.merge({"hunted": [True, False], "episodes": [True, True], "onset_s": [1.5, 2.5],
               "continuation": {"realisations": 2, "cost_s": 0.25}}, 3)
    assert det.hunted.tolist() == [False, False, False, True, False, False]
    assert det.episode.tolist() == [False, False, False, True, True, False]
    np.testing.assert_array_equal(det.onset[3:5], [1.5, 2.5])
    assert det.count == 5 and stand.realisations == 2 and stand.seconds == 0.25
    det.merge({"hunted": [True], "onset_s": [0.5], "continuation": {"realisations": 1, "cost_s": 0.5}}, 0)
    assert det.episode[0] and det.count == 5 and stand.realisations == 3 and stand.seconds == 0.75
    # a detector without a continuation takes a task's flags and ignores its continuation's cost
    plain = HuntingDetector(DT, DELTA, F_H, 5, 2)
    plain.merge({"hunted": [False, True], "onset_s": [math.nan, 1.0], "continuation": {"realisations": 2,
                                                                                   "cost_s": 0.1}}, 0)
    assert plain.hunted.tolist() == [False, True] and plain.count == 2


def test_summary_counts_hunting_and_episodes_with_their_wilson_intervals():
    det = _hand_detector()
    h = det.summary()["hunting"]
    assert h["realisations"] == 4 and h["hunted"] == 2 and h["fraction"] == 0.5
    assert h["ci95"] == pytest.approx(list(_wilson(2, 4)), rel=1e-12)
    assert h["hunted_realisations"] == [0, 2]
    assert h["median_onset_s"] == 2.0            # median of the hunted ones' onsets, 1 and 3 s
    e = h["flange_contact_episodes"]
    assert e["count"] == 3 and e["fraction"] == 0.75 and e["realisations"] == [0, 1, 2]
    assert e["ci95"] == pytest.approx(list(_wilson(3, 4)), rel=1e-12)
    # the rule's text: 7.5 mm, 5 cycles, the band f_h/2 .. 2 f_h = 1-4 Hz, f_h = 2 Hz
    assert h["rule"] == "|y_i - eta_i| beyond 7.5 mm for 5 consecutive cycles at 1-4 Hz (hunting mode 2 Hz)"
    assert e["rule"] == h["rule"] and "continuation" not in h
    assert h["threshold_m"] == DELTA and h["frequency_hz"] == F_H and h["cycles"] == 5
    # the first n only: 0 and 1 (one hunted, onset 1 s)
    h2 = det.summary(2)["hunting"]
    assert h2["hunted"] == 1 and h2["realisations"] == 2 and h2["median_onset_s"] == 1.0
    assert h2["ci95"] == pytest.approx(list(_wilson(1, 2)), rel=1e-12)
    # none: NaN fraction and interval, no onset
    h0 = HuntingDetector(DT, DELTA, F_H).summary()["hunting"]
    assert h0["realisations"] == 0 and math.isnan(h0["fraction"]) and all(math.isnan(x) for x in h0["ci95"])
    assert h0["median_onset_s"] is None and math.isnan(h0["flange_contact_episodes"]["fraction"])
    assert all(math.isnan(x) for x in h0["flange_contact_episodes"]["ci95"])


def test_summary_with_a_continuation_says_so():
    det = _hand_detector()
    det.continuation = _Stand([])
    det.continuation.realisations, det.continuation.seconds = 4, 0.5
    h = det.summary()["hunting"]
    assert h["rule"] == ("self-sustained: continued on ideal track for 15 s from the end of the first flange-"
                         "contact episode (|y_i - eta_i| beyond 7.5 mm for 5 consecutive cycles at 1-4 Hz "
                         "(hunting mode 2 Hz)), or from the record's end, the largest |y_i| of the last 2 s "
                         "beyond 0.5 mm")
    assert h["continuation"] == {"duration_s": 15.0, "window_s": 2.0, "threshold_m": 5e-4, "realisations": 4,
                                 "cost_s": 0.5}
    # a hunted realisation without a finite onset (its continuation decided from the record's end) has none
    det.onset[:] = np.nan
    assert det.summary()["hunting"]["median_onset_s"] is None


# --------------------------------------------------------------------------- the continuation on ideal track


def _smoke_plan(*overrides, scenario="smoke", **kw):
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import apply_overrides, load_scenario

    return plan_from_scenario(apply_overrides(load_scenario(scenario), list(overrides)), **kw)


def _stepped_amplitude(plan, x0, n_total, n_window):
    """The docstring's amplitude from one call of the plan's own model over the whole continuation (no
    chunks): the largest |y_i| of the wheelsets over the step starts of the last ``n_window`` steps."""
    from simulator.engine.models import build_model

    model = build_model(plan)
    x = np.array(x0, dtype=float, order="C")
    eta = np.zeros((plan.samples_per_step * n_total + 1 + plan.n_a, x.shape[1]))
    res = model.advance(eta, plan.n_a, x, n_total, states=True)
    rows = [iy for iy, _ in plan.wheelset_states]
    return np.abs(res.states[n_total - n_window:][:, rows, :]).max(axis=(0, 1))


def test_the_continuation_amplitude_is_the_last_window_s_largest_wheelset_displacement():
    # The smoke scenario's linear model at 200 km/h (stable: V_c 258.9 km/h), three lanes from three
    # states (front and rear out, rear only, a lateral velocity), continued for 5000.5 steps (-> 5001,
    # the continuation's whole steps, rounded up) with a window of 2500.5 steps (-> 2501): both loops
    # run more than one chunk of 2048 steps. Expected: the same model stepped once over 5001 steps, the
    # largest |y_1|, |y_2| over the last 2501 step starts, to 1e-12 (the same steps in the same order;
    # only the loop's chunking differs).
    plan = _smoke_plan("speed_km_h=200")
    x0 = np.zeros((12, 3))
    x0[[2, 4], 0] = 0.009
    x0[4, 1] = -0.004
    x0[8, 2] = 0.05          # y_1' [m/s]
    c = Continuation(plan, duration_s=5000.5 * plan.dt, window_s=2500.5 * plan.dt, threshold_m=1e-6)
    assert (c.n_total, c.n_window) == (5001, 2501)
    sustained, amp = c.sustained(x0)
    want = _stepped_amplitude(plan, x0, 5001, 2501)
    np.testing.assert_allclose(amp, want, rtol=1e-12, atol=0)
    assert sustained.tolist() == (want > 1e-6).tolist()
    # Above V_c (300 km/h, the linear model unstable: the motion grows) the largest displacement lies at
    # the window's end: a window that ran past its 2501 steps would see a larger one.
    up = _smoke_plan("speed_km_h=300", allow_unstable=True)
    cu = Continuation(up, duration_s=5000.5 * up.dt, window_s=2500.5 * up.dt, threshold_m=1e-6)
    np.testing.assert_allclose(cu.sustained(x0)[1], _stepped_amplitude(up, x0, 5001, 2501), rtol=1e-12, atol=0)
    # a window longer than the continuation is the whole continuation
    short = Continuation(plan, duration_s=100 * plan.dt, window_s=1.0e3)
    assert (short.n_total, short.n_window) == (100, 100)
    np.testing.assert_allclose(short.sustained(x0)[1], _stepped_amplitude(plan, x0, 100, 100), rtol=1e-12, atol=0)


def test_the_continuation_threshold_must_be_exceeded_and_a_blow_up_is_sustained():
    # The decision is amplitude > threshold: a threshold equal to a lane's amplitude (measured by the
    # stepped reference above) says "not sustained", one a part in 1e9 below says "sustained". A NaN state
    # (a lane that blew up) has an infinite amplitude: sustained. The lanes are independent (a NaN lane
    # leaves the others' numbers).
    plan = _smoke_plan("speed_km_h=200")
    x0 = np.zeros((12, 2))
    x0[[2, 4], :] = 0.009
    x0[:, 1] = np.nan
    n_total, n_window = int(math.ceil(1.0 / plan.dt)), int(math.ceil(0.25 / plan.dt))
    a0 = float(_stepped_amplitude(plan, x0[:, :1], n_total, n_window)[0])
    assert a0 > 0
    at = Continuation(plan, 1.0, 0.25, a0)
    s, amp = at.sustained(x0)
    assert amp[0] == a0 and amp[1] == math.inf   # the same steps in the same order: the same bits
    assert s.tolist() == [False, True]
    below = Continuation(plan, 1.0, 0.25, a0 * (1 - 1e-9))
    assert below.sustained(x0)[0].tolist() == [True, True]


def test_a_continuation_shorter_than_a_step_is_one_step_from_the_given_state():
    # Durations and windows below one step are one step (at least one): the window is then the start of
    # that step, the given state itself, so the amplitude is the largest |y_i| of x0 (9 and 4 mm: 9 mm),
    # exactly. States given as integers or in Fortran order are the same states.
    plan = _smoke_plan("speed_km_h=200")
    c = Continuation(plan, 0.5 * plan.dt, 0.3 * plan.dt)
    assert (c.n_total, c.n_window) == (1, 1)
    x0 = np.zeros((12, 2))
    x0[2, 0], x0[4, 0], x0[4, 1] = 0.009, -0.004, 0.002
    s, amp = c.sustained(x0)
    assert amp.tolist() == [0.009, 0.002] and s.tolist() == [True, True]
    longer = Continuation(plan, 3.5 * plan.dt, 0.3 * plan.dt)    # 4 steps, a window of 1
    assert (longer.n_total, longer.n_window) == (4, 1)
    np.testing.assert_array_equal(longer.sustained(np.asfortranarray(x0))[1], _stepped_amplitude(plan, x0, 4, 1))
    s, amp = Continuation(plan, 10 * plan.dt, 2 * plan.dt).sustained(np.zeros((12, 3), dtype=int))
    assert amp.dtype == np.float64 and amp.tolist() == [0.0, 0.0, 0.0] and not s.any()


def test_the_continuation_counts_its_realisations_and_cost():
    plan = _smoke_plan("speed_km_h=200")
    c = Continuation(plan, 0.5, 0.1)
    assert c.describe() == {"duration_s": 0.5, "window_s": 0.1, "threshold_m": SUSTAINED_M, "realisations": 0,
                            "cost_s": 0.0}
    import time

    t0 = time.perf_counter()
    c.sustained(np.zeros((12, 2)))
    first = c.seconds
    c.sustained(np.zeros((12, 3)))
    wall = time.perf_counter() - t0     # the two calls' cost, measured outside: an upper bound
    d = c.describe()
    assert d["realisations"] == 5 and 0 < first < d["cost_s"] <= wall
    # the defaults (a default pin, not physics): 15 s, the last 2 s, 0.5 mm, as the module's constants
    dflt = Continuation(plan)
    assert (dflt.duration_s, dflt.window_s, dflt.threshold_m) == (CONTINUATION_S, CONTINUATION_WINDOW_S, SUSTAINED_M)
    assert dflt.n_total == int(math.ceil(CONTINUATION_S / plan.dt))


def test_for_plan_takes_a_vehicle_s_wheelsets():
    # the coach (4 wheelsets): the detector scans the plan's wheelset rows and inputs, all four
    plan = _smoke_plan(scenario="coach-y32-200kmh")
    det = HuntingDetector.for_plan(plan)
    assert len(plan.wheelset_states) == 4 and det.wheelsets == tuple(plan.wheelset_states)


def test_the_detector_scans_the_wheelsets_it_is_given():
    # front wheelset (row 2) hunting, rear (row 4) still: a detector given only the rear sees nothing, the
    # default pair (rows 2 and 4, the paper's bogie) sees it
    sig = _square([256] * 12)
    st = np.zeros((1, 12, sig.size))
    st[0, 2] = sig
    z = np.zeros((1, sig.size))
    rear = HuntingDetector(DT, DELTA, F_H, 5, 1, wheelsets=((4, "eta_rear"),))
    rear.accept(Chunk(range(1), 0, states=st, eta_front=z, eta_rear=z))
    both = HuntingDetector(DT, DELTA, F_H, 5, 1)
    both.accept(Chunk(range(1), 0, states=st, eta_front=z, eta_rear=z))
    assert rear.hunted.tolist() == [False] and both.hunted.tolist() == [True]
    assert both.wheelsets == ((2, "eta_front"), (4, "eta_rear"))
    # the flags are booleans (they are written to the result files as such)
    assert both.hunted.dtype == bool and both.episode.dtype == bool
    cp = both.checkpoint()
    assert cp["hunted"].dtype == bool and cp["episodes"].dtype == bool


def test_for_plan_takes_the_plan_s_clearance_frequency_and_wheelsets():
    plan = _smoke_plan("speed_km_h=200", "contact.creep_law=vermeulen-johnson", "contact.flange_contact=true")
    det = HuntingDetector.for_plan(plan, cycles=4)
    assert det.threshold == plan.contact.clearance_m and det.cycles == 4
    assert det.f_h == hunting_frequency(plan.linear_params, plan.speed)
    assert det.wheelsets == tuple(plan.wheelset_states) and det.hunted.size == plan.realisations
    assert isinstance(det.continuation, Continuation) and det.continuation.dt == plan.dt


# --------------------------------------------------------------------------- the hunting frequency


@pytest.mark.parametrize("kmh", [100.0, 200.0, 300.0])
def test_the_hunting_frequency_is_the_slowest_decaying_mode_above_half_a_hertz(kmh):
    # The docstring's definition recomputed from numpy's eigenvalues of the paper's state matrix: among
    # the modes whose damped frequency Im(lambda)/2 pi exceeds 0.5 Hz, the one with the largest real part.
    # Two LAPACK decompositions of the same matrix agree to ~1e-13; 1e-9 leaves room for that.
    from simulator.model.matrices import state_space
    from simulator.model.parameters import Y32

    V = kmh / 3.6
    lam = np.linalg.eigvals(state_space(Y32, V).A)
    f = lam.imag / (2 * np.pi)
    keep = f > 0.5
    want = f[keep][np.argmax(lam.real[keep])]
    assert hunting_frequency(Y32, V) == pytest.approx(want, rel=1e-9)


# --------------------------------------------------------------------------- bifurcation: the zero crossings


def test_crossing_frequency_interpolates_each_crossing_and_needs_three():
    # A hand-built record (dt = 0.1 s): -1, 3, 2, 0, -2, -1, 1. Crossings (sign of "d < 0" changes):
    # between samples 0 and 1 at 0 + 1/4 (linear interpolation of -1 -> 3), at sample 3 exactly (0 -> -2:
    # a zero counts as non-negative, so the crossing is the step 3 -> 4, interpolated at 3 + 0/2), and
    # between 5 and 6 at 5 + 1/2. Three crossings are two half periods over 5.25 samples:
    # f = 2 / (2 x 5.25 x 0.1) = 1/0.525 Hz (exact up to rounding).
    from simulator.analysis.bifurcation import _crossing_frequency

    d = np.array([-1.0, 3.0, 2.0, 0.0, -2.0, -1.0, 1.0])
    assert _crossing_frequency(d, 0.1) == pytest.approx(1 / 0.525, rel=1e-14)
    # two crossings are not enough (NaN), and a record without one neither
    assert math.isnan(_crossing_frequency(d[:6], 0.1))
    assert math.isnan(_crossing_frequency(np.ones(10), 0.1))
    # a sampled sine (1 Hz, dt = 1 ms, crossings midway between samples): three crossings over one period give
    # 1 Hz; near a crossing the sine is straight to third order, so linear interpolation errs by
    # ~(omega dt)^2 / 6 x dt per crossing, ~7e-9 s here: 1e-6 covers it.
    t = 0.2005 + 1e-3 * np.arange(1400)   # 0.2005 .. 1.5995 s: crossings at 0.5, 1.0, 1.5 s
    s = np.sin(2 * np.pi * t)
    assert _crossing_frequency(s, 1e-3) == pytest.approx(1.0, rel=1e-6)


# --------------------------------------------------------------------------- bifurcation: the records


def test_branch_point_as_dict():
    from simulator.analysis.bifurcation import LIMIT_CYCLE_THRESHOLD_M, BranchPoint

    p = BranchPoint(50.0, math.inf, math.nan, False, True, 5.0)
    assert p.threshold_m == LIMIT_CYCLE_THRESHOLD_M   # the default threshold (a default pin, 0.5 mm)
    assert p.as_dict() == {"speed_km_h": 180.0, "amplitude_m": None, "frequency_hz": None, "flange_contact": False,
                           "settled": True, "unbounded": True}
    q = BranchPoint(25.0, 0.008, 3.5, 1, 0, 12.5)
    assert q.as_dict() == {"speed_km_h": 90.0, "amplitude_m": 0.008, "frequency_hz": 3.5, "flange_contact": True,
                           "settled": False, "unbounded": False}
    assert type(q.as_dict()["flange_contact"]) is bool and type(q.as_dict()["settled"]) is bool


def test_bifurcation_as_dict():
    from simulator.analysis.bifurcation import Bifurcation, BranchPoint
    from simulator.model.contact import Contact

    c = Contact("vermeulen-johnson", flange_contact=True)
    down = [BranchPoint(60.0, 0.008, 3.5, True, True, 10.0)]
    up = [BranchPoint(50.0, 1e-5, math.nan, False, True, 10.0), BranchPoint(60.0, 0.008, 3.5, True, True, 10.0)]
    b = Bifurcation(70.0, math.nan, math.nan, {"down": down, "up": up}, 5e-4, c, ["a note"])
    d = b.as_dict()
    assert d == {"linear_critical_speed_km_h": 252.0, "nonlinear_critical_speed_km_h": None, "resolution_km_h": None,
                 "threshold_m": 5e-4, "contact": c.as_dict(),
                 "branches": [{"direction": "down", "points": [down[0].as_dict()]},
                              {"direction": "up", "points": [up[0].as_dict(), up[1].as_dict()]}],
                 "notes": ["a note"]}
    d["notes"].append("x")
    assert b.notes == ["a note"]   # a copy
    b2 = Bifurcation(math.nan, 55.0, 0.1, {"down": [], "up": []}, 5e-4, c, [],
                     [(1e-3, 0.2, 60.0), (3e-3, 0.3, math.nan)])
    d2 = b2.as_dict()
    assert d2["linear_critical_speed_km_h"] is None and d2["nonlinear_critical_speed_km_h"] == pytest.approx(198.0)
    assert d2["resolution_km_h"] == pytest.approx(0.36)
    assert d2["linear_at_conicity"] == [{"amplitude_m": 1e-3, "conicity": 0.2, "critical_speed_km_h": 216.0},
                                        {"amplitude_m": 3e-3, "conicity": 0.3, "critical_speed_km_h": None}]


# --------------------------------------------------------------------------- bifurcation: the inputs


@pytest.mark.parametrize("speeds", [[50.0], [50.0, 50.0], [0.0, 50.0], [-1.0, 50.0]])
def test_bifurcation_needs_two_positive_speeds(speeds):
    from simulator.analysis.bifurcation import bifurcation
    from simulator.errors import InputError
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    # (a short window and time limit, so that a run past the check ends soon)
    with pytest.raises(InputError, match=r"^a bifurcation diagram needs at least two speeds > 0$"):
        bifurcation(Y32, Contact("linear"), speeds, window_s=0.1, max_time_s=0.2, perturbation_m=1e-4)


@pytest.mark.parametrize("res", [0.0, -1.0, math.nan, math.inf])
def test_bifurcation_resolution_must_be_positive_and_finite(res):
    from simulator.analysis.bifurcation import bifurcation
    from simulator.errors import InputError
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    with pytest.raises(InputError, match=rf"^resolution {re.escape(repr(res))} km/h must be > 0$"):
        bifurcation(Y32, Contact("linear"), [40.0, 50.0], resolution_km_h=res, window_s=0.1, max_time_s=0.2,
                    perturbation_m=1e-4)


@pytest.mark.parametrize("thr", [True, "0.001", 0, -1e-3, math.inf, math.nan])
def test_bifurcation_threshold_must_be_a_positive_finite_number(thr):
    from simulator.analysis.bifurcation import bifurcation
    from simulator.errors import InputError
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    with pytest.raises(InputError, match=rf"^threshold {re.escape(repr(thr))} m must be finite and > 0$"):
        bifurcation(Y32, Contact("linear"), [40.0, 50.0], threshold_m=thr, window_s=0.1, max_time_s=0.2,
                    perturbation_m=1e-4)


# --------------------------------------------------------------------------- bifurcation: settling, against a stepped reference


def _reference_settle(V, contact, x, window_s, max_time_s, threshold_m=5e-4):
    """The docstring's settling rule, written out here, on the follower's model (the paper's bogie, its
    front wheelset's y_1 - eta_1, the step rule of a run at V): (amplitude, frequency, settled, time, x).
    x is advanced in place, window by window."""
    from simulator.analysis.bifurcation import _crossing_frequency
    from simulator.engine import integrators
    from simulator.engine.nonlinear import NonlinearModel, flange_stability_limit
    from simulator.model.matrices import state_space
    from simulator.model.outputs import resolve_outputs
    from simulator.model.parameters import Y32

    dt = min(integrators.default_dt(state_space(Y32, V), Y32.a, V, "rk4"), 0.5 * flange_stability_limit(Y32, V, contact))
    model = NonlinearModel(Y32, V, contact, dt, resolve_outputs("wheelset_track_displacement_front"))
    n = max(1, int(round(window_s / dt)))
    amps, j, t = [], 0, 0.0
    while t < max_time_s:
        d = model.advance(np.zeros((2 * n + 2, 1)), 1, x, n, out=True).out[:, 0, 0]
        j += 1
        t += n * dt
        a = float(np.max(np.abs(d)))
        if not math.isfinite(a) or a > 0.1:
            x[...] = 0.0
            return math.inf, math.nan, True, t, x, amps
        f = _crossing_frequency(d, dt) if a > 0.1 * threshold_m else math.nan
        amps.append(a)
        if j >= 2:
            prev = amps[-2]
            # below the threshold: settled when not growing by 0.1 % and (below a tenth of the threshold
            # or within 1 % of the previous window); at or above it: within 1 % + 20 um, from the third on
            if a < threshold_m and a <= prev * 1.001 and (a < 0.1 * threshold_m or abs(a - prev) <= 0.01 * a):
                return a, f, True, t, x, amps
            if a >= threshold_m and abs(a - prev) <= 0.01 * a + 2e-5 and j >= 3:
                return a, f, True, t, x, amps
    return a, f, False, t, x, amps


def _same_point(p, ref, V):
    a, f, settled, t = ref[:4]
    assert p.speed == V
    assert p.amplitude_m == a           # the same steps of the same model: the same bits
    assert (math.isnan(p.frequency_hz) and math.isnan(f)) or p.frequency_hz == f
    assert p.settled == settled
    assert p.time_s == pytest.approx(t, rel=1e-12)


def test_linear_creep_below_the_critical_speed_decays_on_both_branches():
    # A linear contact at 150 and 200 km/h (below V_c = 258.853 km/h, the independent reference model's,
    # tests/test_reference_model.py): no limit cycle, so no nonlinear critical speed. Each point against the
    # rule written out above, from the documented starts: the down branch from every wheelset 0.3 mm out
    # at the top speed, then from the state it ended in; the up branch from the straight run kicked by
    # 10 um at every speed where the motion is smaller than that.
    from simulator.analysis.bifurcation import UP_KICK_M, bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    c = Contact("linear")
    v1, v2 = 150 / 3.6, 200 / 3.6
    ticks = []
    b = bifurcation(Y32, c, [v2, v1, v2], perturbation_m=3e-4, window_s=0.5, max_time_s=4.0,
                    progress=lambda done, total: ticks.append((done, total)))
    assert ticks == [(1, 4), (2, 4), (3, 4), (4, 4)]     # 2 speeds, 2 branches
    assert b.linear_critical_speed * 3.6 == pytest.approx(258.853, rel=1e-5)
    assert math.isnan(b.nonlinear_critical_speed) and math.isnan(b.resolution)
    assert b.notes == ["the top speed 200 km/h is below the linear critical speed 258.9 km/h: the down branch "
                       "starts from a perturbation, not from hunting above V_c"]
    assert b.linear_at_conicity == [] and b.threshold_m == 5e-4 and b.contact is c
    down, up = b.branches["down"], b.branches["up"]
    assert [p.speed for p in down] == [v2, v1] and [p.speed for p in up] == [v1, v2]
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 3e-4
    r = _reference_settle(v2, c, x, 0.5, 4.0)
    _same_point(down[0], r, v2)
    _same_point(down[1], _reference_settle(v1, c, r[4], 0.5, 4.0), v1)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = UP_KICK_M
    r = _reference_settle(v1, c, x, 0.5, 4.0)
    _same_point(up[0], r, v1)
    x = r[4]
    assert np.max(np.abs(x[[2, 4], 0])) < UP_KICK_M     # the motion decayed below the kick: kicked again
    x[[2, 4], 0] += UP_KICK_M
    _same_point(up[1], _reference_settle(v2, c, x, 0.5, 4.0), v2)
    assert all(not p.limit_cycle and not p.flange_contact for p in down + up)


def test_the_fold_is_bisected_from_the_lowest_speed_that_keeps_the_cycle():
    # Vermeulen-Johnson with the flange: the fold is at 195.6 km/h (tests/test_nonlinear_law_kept.py's
    # fixture, refined to 0.5 km/h), so on the way down 250 km/h keeps the cycle and 180 km/h does not.
    # With a 40 km/h resolution the bisection takes one step, by hand: mid = (250 + 180)/2 = 215 km/h,
    # above the fold (keeps it) -> bracket 180..215, 35 km/h <= 40: the nonlinear critical speed is
    # 215 km/h, the resolution 35 km/h; the refinement point sits between the two in the branch.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    # A threshold of 1 mm (not the default 0.5 mm: the ~8 mm cycle still exceeds it, the decayed motion
    # at 180 km/h does not) is carried by every point of both branches, the refinement's included.
    c = Contact("vermeulen-johnson", flange_contact=True)
    hi, lo = 250 / 3.6, 180 / 3.6
    b = bifurcation(Y32, c, [lo, hi], resolution_km_h=40.0, window_s=1.0, max_time_s=30.0, threshold_m=1e-3)
    down = b.branches["down"]
    assert all(p.threshold_m == 1e-3 for p in down + b.branches["up"]) and b.threshold_m == 1e-3
    mid = 0.5 * (hi + lo)
    assert [p.speed for p in down] == [hi, mid, lo]
    assert [p.limit_cycle for p in down] == [True, True, False]
    assert b.nonlinear_critical_speed == mid and b.resolution == pytest.approx(hi - mid, rel=1e-12)
    # the top point against the rule written out above, from every wheelset 10 mm out (the default)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 0.01
    r = _reference_settle(hi, c, x, 1.0, 30.0, 1e-3)
    _same_point(down[0], r, hi)
    # the refinement starts from the state the lowest cycle-keeping speed ended in
    _same_point(down[1], _reference_settle(mid, c, r[4].copy(), 1.0, 30.0, 1e-3), mid)
    assert down[0].flange_contact == (down[0].amplitude_m > c.clearance_m)
    assert 3.0 < down[0].frequency_hz < 5.0    # the flange-bounded hunting cycle's ~3.8 Hz (README)


def test_a_cycle_kept_down_to_the_lowest_speed_gives_no_critical_speed():
    # 240 and 250 km/h both lie above the fold (195.6 km/h): the cycle persists to the lowest speed, so the
    # critical speed is below the range: NaN, with the note that says so.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    b = bifurcation(Y32, Contact("vermeulen-johnson", flange_contact=True), [240 / 3.6, 250 / 3.6],
                    resolution_km_h=5.0, window_s=1.0, max_time_s=30.0)
    assert all(p.limit_cycle for p in b.branches["down"])
    assert math.isnan(b.nonlinear_critical_speed) and math.isnan(b.resolution)
    assert "the limit cycle persists down to the lowest speed of the range: the nonlinear critical speed is below it" \
        in b.notes


def test_a_stiff_flange_sets_the_step():
    # With a very stiff flange (1e10 N/m) the step is half the flange-stiffened model's RK4 limit, which
    # is then below the run's own step rule (checked here): the point from 0.3 mm out at 200 km/h (within
    # the 7.5 mm clearance) against the rule written out above on that step.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.engine import integrators
    from simulator.engine.nonlinear import flange_stability_limit
    from simulator.model.contact import Contact
    from simulator.model.matrices import state_space
    from simulator.model.parameters import Y32

    c = Contact("vermeulen-johnson", flange_contact=True, flange_stiffness_n_m=1e10)
    v = 200 / 3.6
    assert 0.5 * flange_stability_limit(Y32, v, c) < integrators.default_dt(state_space(Y32, v), Y32.a, v, "rk4")
    b = bifurcation(Y32, c, [150 / 3.6, v], perturbation_m=3e-4, window_s=0.5, max_time_s=2.0)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 3e-4
    _same_point(b.branches["down"][0], _reference_settle(v, c, x, 0.5, 2.0), v)


def test_linear_creep_above_the_critical_speed_grows_without_bound():
    # A linear contact at 280 and 300 km/h, above V_c (258.853 km/h): the down branch from 10 mm grows past
    # 0.1 m (unbounded: amplitude inf, frequency NaN, settled), and the state is zeroed, so the next speed
    # starts from rest and stays there (amplitude 0). The up branch from a 10 um kick grows too (by more
    # than 0.1 % and less than a factor 2 per window: still growing, so not settled while small). Each
    # point against the rule written out above.
    from simulator.analysis.bifurcation import UP_KICK_M, bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    c = Contact("linear")
    v1, v2 = 280 / 3.6, 300 / 3.6
    b = bifurcation(Y32, c, [v1, v2], window_s=1.0, max_time_s=20.0)
    down, up = b.branches["down"], b.branches["up"]
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 0.01
    r = _reference_settle(v2, c, x, 1.0, 20.0)
    assert r[0] == math.inf and r[2]
    _same_point(down[0], r, v2)
    assert down[0].as_dict()["unbounded"] and not down[0].limit_cycle
    r = _reference_settle(v1, c, np.zeros((12, 1)), 1.0, 20.0)
    assert r[0] == 0.0
    _same_point(down[1], r, v1)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = UP_KICK_M
    r = _reference_settle(v1, c, x, 1.0, 20.0)
    _same_point(up[0], r, v1)
    assert r[3] > 2.0      # it did not settle while it was small and growing
    x = r[4]
    if np.max(np.abs(x[[2, 4], 0])) < UP_KICK_M:
        x[[2, 4], 0] += UP_KICK_M
    _same_point(up[1], _reference_settle(v2, c, x, 1.0, 20.0), v2)


def test_the_time_limit_ends_a_point_unsettled():
    # max_time_s equal to one window's simulated time (n steps of the run's step): one window, not settled.
    # max_time_s = 0: no window at all: amplitude and frequency NaN, not settled, no time.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.engine import integrators
    from simulator.engine.nonlinear import flange_stability_limit
    from simulator.model.contact import Contact
    from simulator.model.matrices import state_space
    from simulator.model.parameters import Y32

    c = Contact("linear")
    v1, v2 = 150 / 3.6, 200 / 3.6
    dt = min(integrators.default_dt(state_space(Y32, v2), Y32.a, v2, "rk4"), 0.5 * flange_stability_limit(Y32, v2, c))
    one = round(0.5 / dt) * dt
    b = bifurcation(Y32, c, [v1, v2], perturbation_m=3e-4, window_s=0.5, max_time_s=one)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 3e-4
    r = _reference_settle(v2, c, x, 0.5, one)
    assert not r[2] and r[3] == one
    _same_point(b.branches["down"][0], r, v2)
    z = bifurcation(Y32, c, [v1, v2], perturbation_m=3e-4, window_s=0.5, max_time_s=0.0)
    for p in z.branches["down"] + z.branches["up"]:
        assert math.isnan(p.amplitude_m) and math.isnan(p.frequency_hz) and not p.settled and p.time_s == 0.0
        assert p.as_dict()["amplitude_m"] is None


def test_a_cycle_continued_to_a_nearby_speed_settles_from_the_third_window():
    # 249.5 km/h continued from the settled 250 km/h cycle: its windows agree at once, but a limit cycle
    # is settled from the third window on (the rule written out above). And 280 km/h (above V_c) from 1 mm:
    # the motion grows into the cycle over several windows before it settles. The flange flag of every
    # point is "amplitude beyond the clearance".
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    c = Contact("vermeulen-johnson", flange_contact=True)
    hi, near = 250 / 3.6, 249.5 / 3.6
    b = bifurcation(Y32, c, [near, hi], resolution_km_h=5.0, window_s=1.0, max_time_s=30.0)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 0.01
    r = _reference_settle(hi, c, x, 1.0, 30.0)
    r2 = _reference_settle(near, c, r[4].copy(), 1.0, 30.0)
    down = b.branches["down"]
    _same_point(down[1], r2, near)
    assert r2[2] and r2[3] > 2.5      # three windows of 1 s at least
    for p in down + b.branches["up"]:
        assert p.flange_contact == (p.amplitude_m > c.clearance_m)
    fast = 280 / 3.6
    g = bifurcation(Y32, c, [275 / 3.6, fast], resolution_km_h=10.0, perturbation_m=1e-3, window_s=1.0,
                    max_time_s=30.0)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = 1e-3
    r = _reference_settle(fast, c, x, 1.0, 30.0)
    _same_point(g.branches["down"][0], r, fast)
    for p in g.branches["down"] + g.branches["up"]:
        assert p.flange_contact == (p.amplitude_m > c.clearance_m)


def test_a_small_growing_motion_is_not_settled():
    # Linear creep at 280 km/h (above V_c): from the up branch's 10 um kick the motion grows, by more than
    # 0.1 % and less than a factor 2 per 0.2 s window, while still below a tenth of the threshold (checked
    # on the reference's windows): "not growing" is part of the rule, so the point is not settled there.
    # Both speeds above V_c: no note. Of three speeds it is the top one that the note compares with V_c
    # and names (240 km/h, not the middle 200; and none when the top one, 280 km/h, is above V_c).
    from simulator.analysis.bifurcation import UP_KICK_M, bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    c = Contact("linear")
    v = 280 / 3.6
    b = bifurcation(Y32, c, [v, 290 / 3.6], window_s=0.2, max_time_s=3.0, perturbation_m=1e-4)
    x = np.zeros((12, 1))
    x[[2, 4], 0] = UP_KICK_M
    r = _reference_settle(v, c, x, 0.2, 3.0)
    amps = r[5]
    assert amps[1] < 5e-5 and 1.001 * amps[0] < amps[1] < 2 * amps[0] and r[3] > 0.5
    _same_point(b.branches["up"][0], r, v)
    assert b.notes == []
    three = bifurcation(Y32, c, [150 / 3.6, 200 / 3.6, 240 / 3.6], window_s=0.2, max_time_s=0.4,
                        perturbation_m=1e-4)
    assert three.notes == ["the top speed 240 km/h is below the linear critical speed 258.9 km/h: the down "
                           "branch starts from a perturbation, not from hunting above V_c"]
    above = bifurcation(Y32, c, [150 / 3.6, 200 / 3.6, 280 / 3.6], window_s=0.2, max_time_s=0.4,
                        perturbation_m=1e-4)
    assert above.notes == []     # the top speed (280 km/h) is above V_c, though the middle one is not
