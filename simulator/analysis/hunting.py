"""Did a realisation hunt? A streaming detector of sustained wheelset oscillations (an engine accumulator).

**Hunting is a self-sustained oscillation** (issue 27, defect 3): one that stays when the excitation
stops. Per realisation, from the state at the end of its first *flange-contact episode* (below), or
from its last state when it had none, the run's own model continues on ideal track (eta = 0) for
:data:`CONTINUATION_S`; the realisation hunted if the largest ``|y_i|`` of its wheelsets over the last
:data:`CONTINUATION_WINDOW_S` of that continuation exceeds :data:`SUSTAINED_M`, the bifurcation's
limit-cycle threshold (:mod:`simulator.analysis.bifurcation`): on ideal track below the nonlinear
critical speed no limit cycle exists, so no realisation hunts there, on any track. The episodes
themselves are counted beside it (``flange_contact_episodes``).

Episode rule (the project's own, ``docs/model.md``, "Hunting"): a realisation has an episode
when the lateral displacement of a wheelset relative to the track,
d = y_i - eta_i, makes at least ``2 cycles`` consecutive half-cycles (the
stretches between sign changes of d) whose peak ``|d|`` exceeds the threshold
(the flange clearance delta) and whose length corresponds to a frequency
within a factor 2 of the hunting frequency f_h (half-cycle between
1/(4 f_h) and 1/f_h). Its onset is the start of the first such run. f_h is
the damped frequency of the linear model's least-damped mode at the speed
(the hunting mode near and above the critical speed). A run of shorter,
sharper flange impacts or a single large excursion does not count: it is
the sustained oscillation at the hunting frequency that makes hunting.
"""

from __future__ import annotations

import math

import numpy as np

from simulator import interrupts
from simulator.analysis.proportions import wilson_interval

#: Default number of cycles of a hunting run.
HUNTING_CYCLES = 5
#: The continuation on ideal track that decides whether an oscillation sustains itself [s], and the
#: final window whose largest wheelset displacement decides [s].
CONTINUATION_S = 15.0
CONTINUATION_WINDOW_S = 2.0
#: A continued oscillation larger than this [m] in the final window did not decay (the bifurcation's
#: LIMIT_CYCLE_THRESHOLD_M: the same threshold as the nonlinear critical speed's).
SUSTAINED_M = 5e-4


class Continuation:
    """Continue states on ideal track with a run's own model and step; which oscillations stay.

    Parameters
    ----------
    plan : RunPlan
        The run (its model, step, wheelsets).
    duration_s, window_s, threshold_m : float
        :data:`CONTINUATION_S`, :data:`CONTINUATION_WINDOW_S`, :data:`SUSTAINED_M`.
    """

    def __init__(self, plan, duration_s: float = CONTINUATION_S, window_s: float = CONTINUATION_WINDOW_S,
                 threshold_m: float = SUSTAINED_M):
        from simulator.engine.models import build_model

        self.model = build_model(plan)
        self.dt, self.n_a, self.s = plan.dt, plan.n_a, plan.samples_per_step
        self.rows = [iy for iy, _ in plan.wheelset_states]
        self.duration_s, self.window_s, self.threshold_m = float(duration_s), float(window_s), float(threshold_m)
        self.n_total = max(1, int(math.ceil(self.duration_s / self.dt)))
        self.n_window = min(self.n_total, max(1, int(math.ceil(self.window_s / self.dt))))
        self.seconds = 0.0  # the continuations' cost so far
        self.realisations = 0

    def sustained(self, x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sustained (n,) bool, amplitude (n,) [m]) of the states x0 (n_states, n) continued on ideal track."""
        import time

        t0 = time.perf_counter()
        x = np.array(x0, dtype=float, order="C")
        n = x.shape[1]
        chunk = 2048
        eta = np.zeros((self.s * chunk + 1 + self.n_a, n))
        scratch = np.zeros((len(self.model.outputs), n))
        pre = self.n_total - self.n_window
        done = 0
        while done < pre:
            m = min(chunk, pre - done)
            self.model.advance(eta, self.n_a, x, m, sumsq=scratch)
            done += m
            interrupts.check()  # 15 s of simulated time per block: polled (issue 28)
        amplitude = np.zeros(n)
        done = 0
        while done < self.n_window:
            m = min(chunk, self.n_window - done)
            res = self.model.advance(eta, self.n_a, x, m, states=True, sumsq=scratch)
            amplitude = np.maximum(amplitude, np.abs(res.states[:, self.rows, :]).max(axis=(0, 1)))
            done += m
            interrupts.check()
        amplitude = np.where(np.isfinite(amplitude), amplitude, np.inf)
        self.seconds += time.perf_counter() - t0
        self.realisations += n
        return amplitude > self.threshold_m, amplitude

    def describe(self) -> dict:
        return {"duration_s": self.duration_s, "window_s": self.window_s, "threshold_m": self.threshold_m,
                "realisations": self.realisations, "cost_s": self.seconds}


def hunting_frequency(params, speed: float) -> float:
    """Damped frequency [Hz] of the hunting mode: the linear model's slowest-decaying mode above 0.5 Hz
    (any other vehicle: the least damped oscillatory mode in which the wheelsets move most, as
    ``bogie modes`` marks it; a carbody's sway can be less damped without being hunting).

    Slowest decay (the largest real part of the eigenvalue) is the sense in which
    the hunting mode loses its damping at the critical speed. Sorting by damping
    ratio instead picks, below about 110 km/h for the Y32, a 13.7 Hz wheelset mode
    (damping ratio 0.18, decay rate 15.7 1/s) over the 1.45 Hz kinematic mode
    (0.21, 2.0 1/s).
    """
    from simulator.model.stability import modes

    m = modes(params, speed)
    if m.hunting is not None and m.hunting >= 0:  # a vehicle's: the wheelsets move most in it
        return float(m.frequency_hz[m.hunting])
    keep = m.frequency_hz > 0.5
    if not np.any(keep):
        return float(m.frequency_hz[0])
    lam = m.eigenvalues[keep]
    return float(m.frequency_hz[keep][np.argmax(lam.real)])


class HuntingDetector:
    """Streaming hunting detection of every realisation (see the module docstring).

    Parameters
    ----------
    dt : float
        Step of the recorded chunks [s].
    threshold_m : float
        Peak ``|y_i - eta_i|`` a half-cycle must exceed [m].
    frequency_hz : float
        Hunting frequency f_h [Hz].
    cycles : int
        Consecutive cycles (2 x half-cycles) that make hunting.
    n_realisations : int
        Size of the ensemble (the per-realisation arrays).
    """

    wants_histories = True  # the inputs eta
    wants_states = True  # every wheelset's y
    name = "hunting"

    def __init__(self, dt: float, threshold_m: float, frequency_hz: float, cycles: int = HUNTING_CYCLES,
                 n_realisations: int = 0, wheelsets=None, continuation: Continuation | None = None):
        self.dt, self.threshold, self.f_h, self.cycles = float(dt), float(threshold_m), float(frequency_hz), int(cycles)
        # (state row of the wheelset's lateral displacement, the input under it): the paper's bogie by default
        self.wheelsets = tuple(wheelsets) if wheelsets is not None else ((2, "eta_front"), (4, "eta_rear"))
        self.min_half, self.max_half = 1.0 / (4.0 * self.f_h), 1.0 / self.f_h
        # hunted: self-sustained (the continuation; without one, the episode rule alone); episode: the rule
        self.hunted = np.zeros(n_realisations, dtype=bool)
        self.episode = np.zeros(n_realisations, dtype=bool)
        self.onset = np.full(n_realisations, np.nan)
        self.count = 0
        self.continuation = continuation
        self._state = None
        self._start: dict = {}  # realisation -> the state at the end of its first episode
        self._last: dict = {}  # realisation -> its last recorded state

    @classmethod
    def for_plan(cls, plan, cycles: int = HUNTING_CYCLES) -> "HuntingDetector":
        return cls(plan.dt, plan.contact.clearance_m, hunting_frequency(plan.linear_params, plan.speed), cycles,
                   plan.realisations, plan.wheelset_states, Continuation(plan))

    def start(self, plan) -> None:
        pass

    def _begin(self, n_r: int, t0: float) -> None:
        # per (realisation, wheelset): sign of d, start time of the current half-cycle, its peak,
        # consecutive qualifying half-cycles, start of that run
        n_w = len(self.wheelsets)
        # ``seen``: a sample scanned before (a chunk's first sample may then be a change); ``changed``: a
        # half-cycle began (the record's first may be partial: not counted), whatever chunk it fell in
        self._state = {"sign": np.zeros((n_r, n_w)), "t_start": np.full((n_r, n_w), t0),
                       "peak": np.zeros((n_r, n_w)), "run": np.zeros((n_r, n_w), dtype=int),
                       "run_start": np.full((n_r, n_w), np.nan), "seen": np.zeros((n_r, n_w), dtype=bool),
                       "changed": np.zeros((n_r, n_w), dtype=bool)}

    def accept(self, chunk) -> None:
        n_r = len(chunk.realisations)
        t0 = chunk.step0 * self.dt
        if self._state is None:
            self._begin(n_r, t0)
        st = self._state
        r0 = chunk.realisations.start
        t = t0 + self.dt * np.arange(chunk.states.shape[2])
        states = chunk.states
        for w, (row, name) in enumerate(self.wheelsets):
            eta = getattr(chunk, name) if name in ("eta_front", "eta_rear") else chunk.input(name)
            d = states[:, row, :] - eta
            for i in range(n_r):
                self._scan(st, i, w, d[i], t, r0 + i, states[i])
        if self.continuation is not None and states.shape[2]:
            for i in range(n_r):
                self._last[r0 + i] = states[i, :, -1].copy()

    def _scan(self, st, i, w, d, t, realisation, states=None) -> None:
        """One wheelset of one realisation over a chunk: close the half-cycles that end in it."""
        sign = np.sign(d)
        prev = st["sign"][i, w]
        # zeros keep the sign before them (forward fill), the chunk's start the carried one
        filled = np.nonzero(sign)[0]
        last = np.maximum.accumulate(np.where(sign != 0.0, np.arange(d.size), -1))
        ff = np.where(last >= 0, sign[np.maximum(last, 0)], prev)
        changes = np.nonzero(ff[1:] != ff[:-1])[0] + 1
        if d.size and st["seen"][i, w] and ff[0] != prev and ff[0] != 0.0:  # a change on the chunk's edge
            changes = np.concatenate([[0], changes])
        changes = changes[ff[changes] != 0.0]  # a change away from "unknown" only starts the first half-cycle
        bounds = np.concatenate([[0], changes])
        peaks = np.maximum.reduceat(np.abs(d), bounds) if d.size else np.zeros(0)
        for k, j in enumerate(changes):
            seg = peaks[k] if bounds[k] < j else 0.0  # the part of the half-cycle inside this chunk
            peak = max(st["peak"][i, w], seg)
            # the first half-cycle of the record may be partial: not counted, in whichever chunk it ends
            # (it was counted when it ended after the first chunk: results hung on the chunking)
            if st["changed"][i, w]:
                self._half_cycle(st, i, w, st["t_start"][i, w], t[j], peak, realisation,
                                 None if states is None else states[:, j])
            st["changed"][i, w] = True
            st["t_start"][i, w] = t[j]
            st["peak"][i, w] = 0.0
            prev = ff[j]
        st["peak"][i, w] = max(st["peak"][i, w], float(peaks[-1]) if peaks.size else 0.0)
        st["sign"][i, w] = ff[-1] if filled.size else prev
        st["seen"][i, w] = st["seen"][i, w] or d.size > 0

    def _half_cycle(self, st, i, w, t_a, t_b, peak, realisation, state=None) -> None:
        ok = peak > self.threshold and self.min_half <= (t_b - t_a) <= self.max_half
        if not ok:
            st["run"][i, w] = 0
            return
        if st["run"][i, w] == 0:
            st["run_start"][i, w] = t_a
        st["run"][i, w] += 1
        if st["run"][i, w] >= 2 * self.cycles:
            onset = st["run_start"][i, w]
            if realisation >= self.hunted.size:
                grow = realisation + 1 - self.hunted.size
                self.hunted = np.concatenate([self.hunted, np.zeros(grow, bool)])
                self.episode = np.concatenate([self.episode, np.zeros(grow, bool)])
                self.onset = np.concatenate([self.onset, np.full(grow, np.nan)])
            if not self.episode[realisation] or onset < self.onset[realisation]:
                self.onset[realisation] = onset
            if not self.episode[realisation] and state is not None:
                self._start[realisation] = state.copy()  # the continuation starts at the first episode's end
            self.episode[realisation] = True
            if self.continuation is None:
                self.hunted[realisation] = True

    def end_block(self, block=None) -> None:
        self._state = None
        if block is not None:
            if self.continuation is not None:
                self._continue(block.realisations)
            self.count = max(self.count, block.realisations.stop)

    def _continue(self, realisations) -> None:
        """Continue the block's realisations on ideal track: which oscillations sustain themselves."""
        rs = [r for r in realisations if r in self._start or r in self._last]
        if not rs:
            return
        x0 = np.stack([self._start[r] if r in self._start else self._last[r] for r in rs], axis=1)
        sustained, _ = self.continuation.sustained(x0)
        for r, h in zip(rs, sustained):
            if r >= self.hunted.size:
                grow = r + 1 - self.hunted.size
                self.hunted = np.concatenate([self.hunted, np.zeros(grow, bool)])
                self.episode = np.concatenate([self.episode, np.zeros(grow, bool)])
                self.onset = np.concatenate([self.onset, np.full(grow, np.nan)])
            self.hunted[r] = bool(h)
            self._start.pop(r, None)
            self._last.pop(r, None)

    def finish(self) -> None:
        pass

    # -------------------------------------------------------------- checkpoint / merge

    def checkpoint(self) -> dict:
        n = self.count
        return {"hunted": self.hunted[:n].copy(), "episodes": self.episode[:n].copy(),
                "onset_s": self.onset[:n].copy(), "count": n,
                "threshold_m": self.threshold, "frequency_hz": self.f_h, "cycles": self.cycles}

    def restore(self, state: dict, source: str = "the checkpoint") -> None:
        n = int(state["count"])
        self.hunted[:n] = np.asarray(state["hunted"], dtype=bool)[:n]
        # (a file written before the continuation has no episodes: its "hunted" were the episodes)
        self.episode[:n] = np.asarray(state.get("episodes", state["hunted"]), dtype=bool)[:n]
        self.onset[:n] = np.asarray(state["onset_s"], dtype=float)[:n]
        self.count = n

    def merge(self, part: dict, start: int) -> None:
        """Fold a block's flags (a distributed task's) in at realisations ``start`` ..."""
        h = np.asarray(part["hunted"], dtype=bool)
        self.hunted[start:start + h.size] = h
        self.episode[start:start + h.size] = np.asarray(part.get("episodes", h), dtype=bool)
        self.onset[start:start + h.size] = np.asarray(part["onset_s"], dtype=float)
        self.count = max(self.count, start + h.size)
        if self.continuation is not None and part.get("continuation"):  # a task's continuations
            self.continuation.realisations += int(part["continuation"]["realisations"])
            self.continuation.seconds += float(part["continuation"]["cost_s"])

    def summary(self, n: int | None = None) -> dict:
        """The ``hunting`` object of ``bogie simulate --json``."""
        n = self.count if n is None else n
        k = int(np.count_nonzero(self.hunted[:n]))
        lo, hi = wilson_interval(k, n) if n else (math.nan, math.nan)
        onsets = self.onset[:n][self.hunted[:n]]
        onsets = onsets[np.isfinite(onsets)]
        e = int(np.count_nonzero(self.episode[:n]))
        e_lo, e_hi = wilson_interval(e, n) if n else (math.nan, math.nan)
        rule = (f"|y_i - eta_i| beyond {self.threshold * 1e3:.3g} mm for {self.cycles} consecutive cycles at "
                f"{self.f_h / 2:.3g}-{2 * self.f_h:.3g} Hz (hunting mode {self.f_h:.3g} Hz)")
        c = self.continuation
        out = {
            "rule": rule if c is None else
            f"self-sustained: continued on ideal track for {c.duration_s:g} s from the end of the first flange-"
            f"contact episode ({rule}), or from the record's end, the largest |y_i| of the last {c.window_s:g} s "
            f"beyond {c.threshold_m * 1e3:.3g} mm",
            "threshold_m": self.threshold, "frequency_hz": self.f_h, "cycles": self.cycles,
            "realisations": int(n), "hunted": k, "fraction": k / n if n else math.nan, "ci95": [lo, hi],
            "hunted_realisations": [int(i) for i in np.nonzero(self.hunted[:n])[0]],
            "median_onset_s": float(np.median(onsets)) if onsets.size else None,
            "flange_contact_episodes": {"rule": rule, "count": e, "fraction": e / n if n else math.nan,
                                        "ci95": [e_lo, e_hi],
                                        "realisations": [int(i) for i in np.nonzero(self.episode[:n])[0]]}}
        if c is not None:
            out["continuation"] = c.describe()
        return {"hunting": out}
