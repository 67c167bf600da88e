"""Did a realisation hunt? A streaming detector of sustained wheelset oscillations (an engine accumulator).

Rule (the project's own, ``docs/model.md``, "Hunting"): a realisation hunts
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

from simulator.analysis.proportions import wilson_interval

#: Default number of cycles of a hunting run.
HUNTING_CYCLES = 5


def hunting_frequency(params, speed: float) -> float:
    """Damped frequency [Hz] of the hunting mode: the linear model's slowest-decaying mode above 0.5 Hz.

    Slowest decay (the largest real part of the eigenvalue) is the sense in which
    the hunting mode loses its damping at the critical speed. Sorting by damping
    ratio instead picks, below about 110 km/h for the Y32, a 13.7 Hz wheelset mode
    (damping ratio 0.18, decay rate 15.7 1/s) over the 1.45 Hz kinematic mode
    (0.21, 2.0 1/s).
    """
    from simulator.model.stability import modes

    m = modes(params, speed)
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
    wants_states = True  # y_1, y_2
    name = "hunting"

    def __init__(self, dt: float, threshold_m: float, frequency_hz: float, cycles: int = HUNTING_CYCLES,
                 n_realisations: int = 0):
        self.dt, self.threshold, self.f_h, self.cycles = float(dt), float(threshold_m), float(frequency_hz), int(cycles)
        self.min_half, self.max_half = 1.0 / (4.0 * self.f_h), 1.0 / self.f_h
        self.hunted = np.zeros(n_realisations, dtype=bool)
        self.onset = np.full(n_realisations, np.nan)
        self.count = 0
        self._state = None

    @classmethod
    def for_plan(cls, plan, cycles: int = HUNTING_CYCLES) -> "HuntingDetector":
        return cls(plan.dt, plan.contact.flange_clearance_m, hunting_frequency(plan.params, plan.speed), cycles,
                   plan.realisations)

    def start(self, plan) -> None:
        pass

    def _begin(self, n_r: int, t0: float) -> None:
        # per (realisation, wheelset): sign of d, start time of the current half-cycle, its peak,
        # consecutive qualifying half-cycles, start of that run
        self._state = {"sign": np.zeros((n_r, 2)), "t_start": np.full((n_r, 2), t0), "peak": np.zeros((n_r, 2)),
                       "run": np.zeros((n_r, 2), dtype=int), "run_start": np.full((n_r, 2), np.nan)}

    def accept(self, chunk) -> None:
        n_r = len(chunk.realisations)
        t0 = chunk.step0 * self.dt
        if self._state is None:
            self._begin(n_r, t0)
        st = self._state
        r0 = chunk.realisations.start
        t = t0 + self.dt * np.arange(chunk.states.shape[2])
        for w, (row, eta) in enumerate(((2, chunk.eta_front), (4, chunk.eta_rear))):
            d = chunk.states[:, row, :] - eta
            for i in range(n_r):
                self._scan(st, i, w, d[i], t, r0 + i)

    def _scan(self, st, i, w, d, t, realisation) -> None:
        """One wheelset of one realisation over a chunk: close the half-cycles that end in it."""
        sign = np.sign(d)
        prev = st["sign"][i, w]
        # zeros keep the sign before them (forward fill), the chunk's start the carried one
        filled = np.nonzero(sign)[0]
        last = np.maximum.accumulate(np.where(sign != 0.0, np.arange(d.size), -1))
        ff = np.where(last >= 0, sign[np.maximum(last, 0)], prev)
        changes = np.nonzero(ff[1:] != ff[:-1])[0] + 1
        if d.size and prev != 0.0 and ff[0] != prev and ff[0] != 0.0:
            changes = np.concatenate([[0], changes])
        changes = changes[ff[changes] != 0.0]  # a change away from "unknown" only starts the first half-cycle
        bounds = np.concatenate([[0], changes])
        peaks = np.maximum.reduceat(np.abs(d), bounds) if d.size else np.zeros(0)
        for k, j in enumerate(changes):
            seg = peaks[k] if bounds[k] < j else 0.0  # the part of the half-cycle inside this chunk
            peak = max(st["peak"][i, w], seg)
            if prev != 0.0 or k > 0:  # the first half-cycle of the record may be partial: not counted
                self._half_cycle(st, i, w, st["t_start"][i, w], t[j], peak, realisation)
            st["t_start"][i, w] = t[j]
            st["peak"][i, w] = 0.0
            prev = ff[j]
        st["peak"][i, w] = max(st["peak"][i, w], float(peaks[-1]) if peaks.size else 0.0)
        st["sign"][i, w] = ff[-1] if filled.size else prev

    def _half_cycle(self, st, i, w, t_a, t_b, peak, realisation) -> None:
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
                self.onset = np.concatenate([self.onset, np.full(grow, np.nan)])
            if not self.hunted[realisation] or onset < self.onset[realisation]:
                self.onset[realisation] = onset
            self.hunted[realisation] = True

    def end_block(self, block=None) -> None:
        self._state = None
        if block is not None:
            self.count = max(self.count, block.realisations.stop)

    def finish(self) -> None:
        pass

    # -------------------------------------------------------------- checkpoint / merge

    def checkpoint(self) -> dict:
        n = self.count
        return {"hunted": self.hunted[:n].copy(), "onset_s": self.onset[:n].copy(), "count": n,
                "threshold_m": self.threshold, "frequency_hz": self.f_h, "cycles": self.cycles}

    def restore(self, state: dict, source: str = "the checkpoint") -> None:
        n = int(state["count"])
        self.hunted[:n] = np.asarray(state["hunted"], dtype=bool)[:n]
        self.onset[:n] = np.asarray(state["onset_s"], dtype=float)[:n]
        self.count = n

    def merge(self, part: dict, start: int) -> None:
        """Fold a block's flags (a distributed task's) in at realisations ``start`` ..."""
        h = np.asarray(part["hunted"], dtype=bool)
        self.hunted[start:start + h.size] = h
        self.onset[start:start + h.size] = np.asarray(part["onset_s"], dtype=float)
        self.count = max(self.count, start + h.size)

    def summary(self, n: int | None = None) -> dict:
        """The ``hunting`` object of ``bogie simulate --json``."""
        n = self.count if n is None else n
        k = int(np.count_nonzero(self.hunted[:n]))
        lo, hi = wilson_interval(k, n) if n else (math.nan, math.nan)
        onsets = self.onset[:n][self.hunted[:n]]
        return {"hunting": {
            "rule": f"|y_i - eta_i| beyond {self.threshold * 1e3:.3g} mm for {self.cycles} consecutive cycles "
                    f"at {self.f_h / 2:.3g}-{2 * self.f_h:.3g} Hz (hunting mode {self.f_h:.3g} Hz)",
            "threshold_m": self.threshold, "frequency_hz": self.f_h, "cycles": self.cycles,
            "realisations": int(n), "hunted": k, "fraction": k / n if n else math.nan, "ci95": [lo, hi],
            "hunted_realisations": [int(i) for i in np.nonzero(self.hunted[:n])[0]],
            "median_onset_s": float(np.median(onsets)) if onsets.size else None}}
