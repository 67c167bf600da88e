"""Bifurcation diagram of the bogie on ideal track, and the nonlinear critical speed.

Brute-force path following (the method of True and of Polach & Kaiser's
comparison, docs/model.md "Hunting"): on ideal track (eta = 0) the straight
run is an equilibrium; its stability is the linear model's (it is lost at the
linear critical speed V_c). With a nonlinear contact a stable limit cycle
(hunting) can coexist with the stable straight run below V_c, born at a fold
of limit cycles. Its lowest speed is the **nonlinear critical speed**.

* **down**: from the top speed, starting from a perturbed state (the wheelsets
  displaced by ``perturbation_m``), each lower speed starts from the previous
  speed's final state, so the limit cycle is followed as long as it exists;
* **up**: from the lowest speed, starting from the straight run, each higher
  speed from the previous final state disturbed by 10 micrometres (an exact
  equilibrium would never leave itself): the motion stays straight until the
  straight run loses stability;
* at every speed the bogie is integrated in windows until the amplitude
  (the largest ``|y_1 - eta_1|`` of the front wheelset in a window; any other
  vehicle: of the wheelset whose is largest) settles: it
  changes by less than 1 % (+ 20 micrometres) between windows, or falls below
  a tenth of the threshold, or the time limit is reached;
* the nonlinear critical speed is the lowest speed of the down branch whose
  settled amplitude exceeds the threshold (0.5 mm), refined below it by
  bisection, each trial speed started from the last one that kept the limit
  cycle, until the bracket is at most ``resolution_km_h`` wide.

The integration is the ensemble engine's nonlinear model
(:class:`simulator.engine.nonlinear.NonlinearModel`, any other vehicle
:class:`~simulator.engine.nonlinear.VehicleNonlinearModel`) on one lane, with the
step rule of a run at that speed.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator.errors import InputError

#: Amplitude above which a settled motion is a limit cycle [m] (issue: 0.5 mm).
LIMIT_CYCLE_THRESHOLD_M = 5e-4
#: A linear (unsaturated) motion above this amplitude grows without bound [m].
UNBOUNDED_M = 0.1
#: With profiles, the amplitudes [m] at which the linear critical speed is also given (the profiles'
#: equivalent conicity there).
PROFILE_AMPLITUDES_M = (1e-3, 3e-3)
#: Lateral disturbance of the wheelsets at every speed of the up branch [m] (10 um: far below the
#: limit cycles, so that it can only grow where the straight run is unstable).
UP_KICK_M = 1e-5


@dataclasses.dataclass(frozen=True)
class BranchPoint:
    """One settled point of a branch.

    Attributes
    ----------
    speed : float
        [m/s]
    amplitude_m : float
        Largest ``|y_1 - eta_1|`` over the settled tail window [m] (inf: unbounded growth).
    frequency_hz : float
        Oscillation frequency over the tail (zero crossings of y_1) [Hz]; NaN when it decayed.
    flange_contact : bool
        Whether the amplitude exceeds the flange clearance (with a flange modelled).
    settled : bool
        False when the time limit ended the integration before the amplitude settled.
    time_s : float
        Simulated time at this speed [s].
    """

    speed: float
    amplitude_m: float
    frequency_hz: float
    flange_contact: bool
    settled: bool
    time_s: float
    #: The amplitude above which the point is a limit cycle [m] (``bifurcation(threshold_m=...)``).
    threshold_m: float = LIMIT_CYCLE_THRESHOLD_M

    @property
    def limit_cycle(self) -> bool:
        return self.amplitude_m > self.threshold_m and math.isfinite(self.amplitude_m)

    def as_dict(self) -> dict:
        return {"speed_km_h": self.speed * 3.6,
                "amplitude_m": self.amplitude_m if math.isfinite(self.amplitude_m) else None,
                "frequency_hz": self.frequency_hz if math.isfinite(self.frequency_hz) else None,
                "flange_contact": bool(self.flange_contact), "settled": bool(self.settled),
                "unbounded": not math.isfinite(self.amplitude_m)}


@dataclasses.dataclass
class Bifurcation:
    """A bifurcation diagram: both branches, both critical speeds.

    Attributes
    ----------
    linear_critical_speed : float
        V_c of the linear model [m/s] (NaN: none found).
    nonlinear_critical_speed : float
        Lowest speed with a limit cycle on the way down [m/s] (NaN: none in the range).
    resolution : float
        Width of the final bracket below it [m/s].
    branches : dict
        ``{"down": [BranchPoint...], "up": [...]}`` in the order computed (down: decreasing
        speed, its refinement points appended; up: increasing).
    threshold_m : float
    contact : Contact
    notes : list of str
    """

    linear_critical_speed: float
    nonlinear_critical_speed: float
    resolution: float
    branches: dict
    threshold_m: float
    contact: object
    notes: list
    #: With profiles: the linear critical speed [m/s] at the profiles' equivalent conicity at 1 and 3 mm,
    #: [(amplitude_m, conicity, speed)].
    linear_at_conicity: list = dataclasses.field(default_factory=list)

    def as_dict(self) -> dict:
        """The JSON of ``bogie bifurcation --json``."""
        def kmh(v):
            return v * 3.6 if math.isfinite(v) else None

        return {"linear_critical_speed_km_h": kmh(self.linear_critical_speed),
                "nonlinear_critical_speed_km_h": kmh(self.nonlinear_critical_speed),
                "resolution_km_h": kmh(self.resolution), "threshold_m": self.threshold_m,
                "contact": self.contact.as_dict(),
                "branches": [{"direction": d, "points": [p.as_dict() for p in pts]}
                             for d, pts in self.branches.items()],
                "notes": list(self.notes),
                **({"linear_at_conicity": [{"amplitude_m": a, "conicity": g, "critical_speed_km_h": kmh(v)}
                                           for a, g, v in self.linear_at_conicity]} if self.linear_at_conicity else {})}


class _Follower:
    """One bogie on ideal track, advanced at any speed from its current state (one lane of the kernel)."""

    def __init__(self, params, contact, window_s: float, max_time_s: float,
                 threshold_m: float = LIMIT_CYCLE_THRESHOLD_M):
        self.params, self.contact = params, contact
        self.window_s, self.max_time_s = float(window_s), float(max_time_s)
        self.threshold_m = float(threshold_m)
        from simulator.engine.nonlinear import contact_vehicle

        self.vehicle = contact_vehicle(params, contact)
        if self.vehicle is None:
            self.rows = [2, 4]
        else:
            self.rows = [iy for iy, _ in self.vehicle.wheelset_coordinates]
        self.x = np.zeros((12 if self.vehicle is None else self.vehicle.n_states, 1))

    def _model(self, V: float):
        from simulator.engine import integrators
        from simulator.engine.nonlinear import NonlinearModel, VehicleNonlinearModel, flange_stability_limit
        from simulator.model.matrices import state_space
        from simulator.model.outputs import resolve_outputs

        veh = self.vehicle
        # the step rule of the contact's linearisation (as a run's plan)
        lin = self.contact.linearised(self.params if veh is None else veh)
        ss = state_space(lin, V) if veh is None else lin.state_space(V)
        dt = integrators.default_dt(ss, self.params.a if veh is None else veh.input_offsets_m, V, "rk4")
        dt = min(dt, 0.5 * flange_stability_limit(self.params, V, self.contact))
        if veh is None:
            return NonlinearModel(self.params, V, self.contact, dt,
                                  resolve_outputs("wheelset_track_displacement_front"))
        # every wheelset's displacement (ideal track: every input row 0)
        outs = veh.resolve_outputs("wheelset_track_displacement")
        return VehicleNonlinearModel(veh, V, self.contact, dt, tuple(outs), (0,) * len(veh.inputs))

    def settle(self, V: float) -> BranchPoint:
        """Integrate at V [m/s] from the current state until the amplitude settles; the point.

        Settled: a limit cycle whose window amplitude changes by less than 1 % (+ 20 um)
        between windows (from the third window on); or a motion below the threshold that
        is not growing (it decays, or stays below a tenth of the threshold). A motion that
        grows past :data:`UNBOUNDED_M` is unbounded (the linear contact above V_c).
        """
        model = self._model(V)
        n = max(1, int(round(self.window_s / model.dt)))
        eta = np.zeros((2 * n + 2, 1))
        t, prev, j = 0.0, None, 0
        settled = False
        amp = freq = math.nan
        small = 0.1 * self.threshold_m
        while t < self.max_time_s:
            res = model.advance(eta, 1, self.x, n, out=True)
            t += n * model.dt
            j += 1
            # the paper's front wheelset; a vehicle's wheelset that moves most
            d = res.out[:, int(np.argmax(np.max(np.abs(res.out[:, :, 0]), axis=0))), 0]
            amp = float(np.max(np.abs(d)))
            if not math.isfinite(amp) or amp > UNBOUNDED_M:
                amp, freq = math.inf, math.nan
                self.x[...] = 0.0  # nothing to continue from
                settled = True
                break
            freq = _crossing_frequency(d, model.dt) if amp > small else math.nan
            if prev is not None:
                growing = amp > prev * (1.0 + 1e-3)
                if amp < self.threshold_m and not growing and (amp < small or abs(amp - prev) <= 0.01 * amp):
                    settled = True
                    break
                if amp >= self.threshold_m and abs(amp - prev) <= 0.01 * amp + 2e-5 and j >= 3:
                    settled = True
                    break
            prev = amp
        flange = bool((self.contact.flange_contact or self.contact.profiles) and amp > self.contact.clearance_m)
        return BranchPoint(float(V), amp, freq, flange, settled, t, self.threshold_m)

    def kick(self, size_m: float) -> None:
        """Disturb every wheelset laterally by ``size_m`` when the motion is smaller than that."""
        if float(np.max(np.abs(self.x[self.rows, 0]))) < size_m:
            self.x[self.rows, 0] += size_m


def bifurcation(params, contact, speeds, *, threshold_m: float = LIMIT_CYCLE_THRESHOLD_M,
                resolution_km_h: float = 0.5, perturbation_m: float = 0.01, window_s: float = 5.0,
                max_time_s: float = 150.0, progress=None) -> Bifurcation:
    """The down and up branches over ``speeds`` [m/s] and the nonlinear critical speed.

    Parameters
    ----------
    params : BogieParameters or Vehicle
        The paper's bogie, or any vehicle (the contact on every wheelset; the amplitude is that
        of the wheelset that moves most).
    contact : Contact
        A linear contact gives no limit cycle: below V_c the motion decays, above it
        it grows without bound (reported as unbounded).
    speeds : sequence of float
        Speeds [m/s], any order (the branches sort them).
    threshold_m : float
        Amplitude of a limit cycle [m] (default 0.5 mm).
    resolution_km_h : float
        Width of the final bracket of the nonlinear critical speed [km/h], > 0.
    perturbation_m : float
        Lateral displacement of every wheelset that starts the down branch [m].
    window_s, max_time_s : float
        Settling window and time limit per speed [s].
    progress : callable, optional
        ``progress(done, total)`` after every point.
    """
    from simulator.model.stability import critical_speed

    v = sorted({float(s) for s in speeds})
    if len(v) < 2 or v[0] <= 0:
        raise InputError("a bifurcation diagram needs at least two speeds > 0")
    if not (math.isfinite(resolution_km_h) and resolution_km_h > 0):
        raise InputError(f"resolution {resolution_km_h!r} km/h must be > 0")
    if isinstance(threshold_m, bool) or not (isinstance(threshold_m, (int, float)) and math.isfinite(threshold_m)
                                             and threshold_m > 0):
        raise InputError(f"threshold {threshold_m!r} m must be finite and > 0")
    vc = critical_speed(contact.linearised(params), v_max=900 / 3.6)
    vc_lin = vc.speed if vc.found else math.nan
    notes = [contact.linearisation_note] if contact.linearisation_note else []
    if math.isfinite(vc_lin) and v[-1] <= vc_lin:
        notes.append(f"the top speed {v[-1] * 3.6:.4g} km/h is below the linear critical speed "
                     f"{vc_lin * 3.6:.4g} km/h: the down branch starts from a perturbation, not from hunting above V_c")
    total = 2 * len(v)
    done = 0

    def tick():
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    # down from a perturbed state
    down = _Follower(params, contact, window_s, max_time_s, threshold_m)
    down.x[down.rows, 0] = perturbation_m
    branch_down, states = [], {}
    for s in reversed(v):
        pt = down.settle(s)
        branch_down.append(pt)
        states[s] = down.x.copy()
        tick()
    # up from the straight run, kicked at every speed (an exact equilibrium would never leave itself)
    up = _Follower(params, contact, window_s, max_time_s, threshold_m)
    branch_up = []
    for s in v:
        up.kick(UP_KICK_M)
        branch_up.append(up.settle(s))
        tick()
    # the fold: the lowest speed of the down branch that keeps the limit cycle, refined
    kept = [p for p in branch_down if p.limit_cycle]
    v_nl, res = math.nan, math.nan
    if kept:
        low = min(kept, key=lambda p: p.speed)
        below = [p.speed for p in branch_down if p.speed < low.speed]
        hi, lo = low.speed, (max(below) if below else math.nan)
        if math.isfinite(lo):
            state = states[hi]
            while (hi - lo) * 3.6 > resolution_km_h:
                mid = 0.5 * (hi + lo)
                f = _Follower(params, contact, window_s, max_time_s, threshold_m)
                f.x = state.copy()
                pt = f.settle(mid)
                branch_down.append(pt)
                if pt.limit_cycle:
                    hi, state = mid, f.x.copy()
                else:
                    lo = mid
            res = hi - lo
        else:
            notes.append("the limit cycle persists down to the lowest speed of the range: the nonlinear critical "
                         "speed is below it")
        v_nl = hi
        if not math.isfinite(lo):
            v_nl = math.nan
    branch_down.sort(key=lambda p: -p.speed)  # the refinement's points in their place along the branch
    at_conicity = []
    if contact.profiles:  # the linear model the profiles linearise to, at two amplitudes (issue 25)
        for a in PROFILE_AMPLITUDES_M:
            g = contact.equivalent_conicity(a)
            lin = critical_speed(contact.linearised(
                dataclasses.replace(contact, conicity_amplitude_m=a).with_conicity(params)), v_max=900 / 3.6)
            at_conicity.append((a, g, lin.speed if lin.found else math.nan))
    return Bifurcation(vc_lin, v_nl, res, {"down": branch_down, "up": branch_up}, threshold_m, contact, notes,
                       at_conicity)


def _crossing_frequency(d: np.ndarray, dt: float) -> float:
    """Frequency [Hz] of an oscillation from its zero crossings, interpolated linearly between samples.

    (k - 1) half periods between the first and the last of k crossings: no
    quantisation to the window length (a count over a 5 s window would give
    0.1 Hz steps). NaN with fewer than 3 crossings.
    """
    i = np.nonzero((d[:-1] < 0) != (d[1:] < 0))[0]
    if i.size < 3:
        return math.nan
    t = (i + d[i] / (d[i] - d[i + 1])) * dt
    return (i.size - 1) / (2.0 * (t[-1] - t[0]))
