"""Running-stability assessment as EN 14363 does it (recalled; ``docs/assessment.md``).

Per speed, an ensemble is simulated and two criteria are evaluated on it:

``simplified``
    the bogie-frame lateral acceleration above each wheelset
    (``frame_acceleration_front|rear``) against (y'')_lim = 1/2 (12 - m+/5) m/s^2,
    m+ the bogie mass m_b + 2 m_0 in tonnes;
``normal``
    the guiding force Sigma Y of each wheelset (``guiding_force_front|rear``)
    against (Sigma Y)_lim = 1/2 alpha (10 + 2 Q0/3) kN, Q0 the static wheel
    force in kN, alpha 1 for passenger vehicles (0.85 freight wagons).

Each signal is band-passed around f0 (:class:`simulator.signals.bandpass.BandPass`,
f0 +- 2 Hz by default) and its sliding r.m.s. over 100 m of track in 10 m steps
is formed. f0 is the frequency of the linear model's slowest-decaying mode at the
speed (:func:`simulator.analysis.hunting.hunting_frequency`), or, with a nonlinear
contact whose realisations hunt, the measured dominant frequency of those
realisations. A realisation exceeds a criterion when the largest sliding r.m.s.
of either wheelset's signal exceeds the limit; over the ensemble the exceedance
fraction has a 95 % Wilson interval. For the linear model the frequency-domain
r.m.s. of every band-passed signal is the stationary value that every sliding
mean square estimates (its ensemble mean equals that value squared).

The standard's text could not be checked: the limits, the window and the band are
the recalled EN 14363 / UIC 518 practice, every one a scenario key (``[assessment]``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from simulator import interrupts
from simulator.errors import InputError

#: The criteria by method: (criterion key, its two outputs, unit, limit key).
CRITERIA = {
    "simplified": ("frame_acceleration", ("frame_acceleration_front", "frame_acceleration_rear"), "m/s^2",
                   "frame_acceleration_m_s2"),
    "normal": ("guiding_force", ("guiding_force_front", "guiding_force_rear"), "N", "guiding_force_n"),
}
#: ``--method`` -> the methods it evaluates.
METHOD_CHOICES = {"simplified": ("simplified",), "normal": ("normal",), "both": ("simplified", "normal")}
#: Sample rate the records are decimated to before filtering [Hz] (at least; an integer factor).
RECORD_RATE_HZ = 100.0
#: The band's top must stay below this fraction of the decimated rate (the anti-alias cut-off is 0.3 of it).
BAND_TOP_FRACTION = 0.25
#: The percentile of the per-realisation largest sliding r.m.s. that ``passed`` compares with the limit.
PASS_PERCENTILE = 99.0
#: A nonlinear realisation's dominant frequency is searched above this [Hz].
MIN_F0_HZ = 0.5


def limits(params, alpha: float = 1.0) -> dict:
    """The two limits of a bogie: {"frame_acceleration_m_s2", "guiding_force_n"}.

    (y'')_lim = 1/2 (12 - m+/5) m/s^2 with m+ = m_b + 2 m_0 in tonnes, and
    (Sigma Y)_lim = 1/2 alpha (10 + 2 Q0/3) kN with Q0 = Q, the static wheel
    force, in kN (EN 14363 as recalled; the r.m.s. limits are half the peak
    limits of UIC 518 and Prud'homme's 10 + P/3, P = 2 Q0 the axle load).
    Any other vehicle: m+ of each frame (its mass and those of the wheelsets its
    elements join it to) and Q0 of each wheelset, the strictest limit of each
    (the heaviest bogie, the lightest wheel load).

    Parameters
    ----------
    params : BogieParameters or Vehicle
    alpha : float
        1 for passenger vehicles and locomotives, 0.85 for freight wagons.
    """
    from simulator.model.vehicle import as_model

    model = as_model(params)
    if model is None:
        m_plus_t = (params.m_b + 2.0 * params.m_0) / 1000.0
        q0_kn = params.Q / 1000.0
    else:
        m_plus_t = max(bogie_masses(model.vehicle).values()) / 1000.0
        q0_kn = min(w.Q for w in model.vehicle.wheelsets) / 1000.0
    return {"frame_acceleration_m_s2": 0.5 * (12.0 - m_plus_t / 5.0),
            "guiding_force_n": 0.5 * alpha * (10.0 + 2.0 * q0_kn / 3.0) * 1000.0}


def bogie_masses(vehicle) -> dict:
    """{frame: m+} [kg] of a vehicle: each body of kind ``frame`` with the wheelsets its elements join.

    Raises
    ------
    InputError
        A vehicle without a frame body that carries a wheelset (no bogie to assess).
    """
    wheel_bodies = {w.body for w in vehicle.wheelsets}
    mass = {b.name: b.mass for b in vehicle.bodies}
    out = {}
    for b in vehicle.bodies:
        if b.kind != "frame":
            continue
        joined = {e.body_b if e.body_a == b.name else e.body_a for e in vehicle.elements
                  if b.name in (e.body_a, e.body_b)} & wheel_bodies
        if joined:
            out[b.name] = b.mass + sum(mass[w] for w in joined)
    if not out:
        raise InputError(f"vehicle {vehicle.name!r} has no body of kind 'frame' joined to a wheelset: the "
                         "assessment's frame-acceleration limit needs the bogie mass m+")
    return out


def criterion_outputs(params, method: str) -> tuple:
    """The signals of a criterion (``simplified`` or ``normal``) for the paper's bogie or any vehicle:
    the lateral acceleration of every frame above its front and rear wheelsets, or the guiding force of
    every wheelset."""
    from simulator.model.vehicle import as_model

    model = as_model(params)
    if model is None:
        return CRITERIA[method][1]
    if method == "normal":
        return tuple(f"guiding_force_{w.name}" for w in model.vehicle.wheelsets)
    kinds = {b.name: b.kind for b in model.vehicle.bodies}
    names = tuple(p.name for p in model.points if kinds.get(p.body) == "frame" and p.location in ("front", "rear"))
    if not names:
        raise InputError(f"vehicle {model.vehicle.name!r} has no frame acceleration points located 'front' or "
                         "'rear': the simplified method has no signal (use --assessment normal)")
    return names


@dataclasses.dataclass(frozen=True)
class Settings:
    """The assessment's settings (the scenario's ``[assessment]`` table)."""

    window_m: float = 100.0
    step_m: float = 10.0
    half_width_hz: float = 2.0
    order: int = 2
    alpha: float = 1.0

    @classmethod
    def from_scenario(cls, s) -> "Settings":
        return cls(s["assessment.window_m"], s["assessment.step_m"], s["assessment.band_half_width_hz"],
                   s["assessment.filter_order"], s["assessment.alpha"])


class RecordKeeper:
    """A sink that keeps the decimated histories of some outputs for every realisation.

    Memory: realisations x outputs x samples at about :data:`RECORD_RATE_HZ`
    (64 realisations x 4 outputs x 60 s: 14 MB).
    """

    wants_histories = True
    wants_states = False
    name = "records"

    def __init__(self, plan, names):
        from simulator.signals.decimation import StreamingDecimator

        self.fs = 1.0 / plan.dt
        self.q = max(1, int(self.fs // RECORD_RATE_HZ))
        self.decimator = StreamingDecimator(self.q, self.fs)  # its gain and delay; each block runs its own copy
        have = [o.name for o in plan.outputs]
        self.index = [have.index(n) for n in names]
        n_dec = -(-plan.n_record // self.q)
        self.dt = plan.dt * self.q
        self.records = np.full((plan.realisations, len(self.index), n_dec), np.nan)
        self._dec, self._rows, self._filled = None, None, 0

    def start(self, plan) -> None:
        pass

    def accept(self, chunk) -> None:
        from simulator.signals.decimation import StreamingDecimator

        if chunk.step0 == 0 or self._rows != chunk.realisations:
            self._dec, self._rows, self._filled = StreamingDecimator(self.q, self.fs), chunk.realisations, 0
        n_r, k = len(chunk.realisations), len(self.index)
        x = chunk.outputs[:, self.index, :].reshape(n_r * k, -1)
        y = self._dec(x).reshape(n_r, k, -1)
        r = slice(chunk.realisations.start, chunk.realisations.stop)
        self.records[r, :, self._filled:self._filled + y.shape[-1]] = y
        self._filled += y.shape[-1]

    def end_block(self, block) -> None:
        self._rows = None

    def finish(self) -> None:
        pass


def dominant_frequency(records: np.ndarray, dt: float) -> float:
    """Frequency [Hz] of the peak of the ensemble-mean Welch PSD of ``records`` (n_r, n) above :data:`MIN_F0_HZ`."""
    from scipy.signal import welch

    nper = min(records.shape[-1], int(round(8.0 / dt)))  # 8 s segments: 0.125 Hz bins
    f, p = welch(records, fs=1.0 / dt, nperseg=nper, axis=-1)
    p = p.reshape(-1, f.size).mean(axis=0)
    keep = f >= MIN_F0_HZ
    return float(f[keep][np.argmax(p[keep])])


@dataclasses.dataclass
class CriterionResult:
    """One criterion at one speed.

    Attributes
    ----------
    key, unit : str
        ``frame_acceleration`` [m/s^2] or ``guiding_force`` [N].
    limit : float
    outputs : tuple of str
        The signals (the paper's bogie: front and rear wheelset; a vehicle: every bogie's or wheelset's).
    sliding_rms : ndarray (n_r, n_s, n_w)
        Sliding r.m.s. of each realisation and signal.
    window_centre_m : ndarray (n_w,)
        Track position of every window's centre, from the start of the record [m].
    predicted_rms : ndarray (n_s,) or None
        Linear model: frequency-domain r.m.s. of each band-passed signal.
    """

    key: str
    unit: str
    limit: float
    outputs: tuple
    sliding_rms: np.ndarray
    window_centre_m: np.ndarray
    predicted_rms: np.ndarray | None

    @property
    def max_per_realisation(self) -> np.ndarray:
        """(n_r,) the largest sliding r.m.s. of either signal."""
        return self.sliding_rms.max(axis=(1, 2))

    def summary(self) -> dict:
        from simulator.analysis.proportions import wilson_interval

        mx = self.max_per_realisation
        n = mx.size
        k = int(np.count_nonzero(mx > self.limit))
        n_s = len(self.outputs)
        flat = self.sliding_rms.reshape(n, n_s, -1)
        ms = flat**2
        # the stationary value each window estimates: per signal, the mean over windows and realisations
        mean_ms = ms.mean(axis=(0, 2))
        se_ms = ms.mean(axis=2).std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(n_s, np.nan)
        where = [np.unravel_index(int(np.argmax(flat[i])), flat[i].shape) for i in range(n)]
        out = {
            "unit": self.unit, "limit": self.limit, "outputs": list(self.outputs),
            "predicted_rms": None if self.predicted_rms is None else
            {o: float(v) for o, v in zip(self.outputs, self.predicted_rms)},
            "mean_sliding_rms": {o: float(math.sqrt(v)) for o, v in zip(self.outputs, mean_ms)},
            "mean_sliding_mean_square": {o: float(v) for o, v in zip(self.outputs, mean_ms)},
            "mean_sliding_mean_square_se": {o: float(v) for o, v in zip(self.outputs, se_ms)},
            "max_sliding_rms": float(mx.mean()),
            "p99_max_sliding_rms": float(np.percentile(mx, PASS_PERCENTILE)),
            "largest_sliding_rms": float(mx.max()),
            "exceedances": k, "realisations": int(n),
            "exceedance_fraction": k / n,
            "exceedance_ci95": list(wilson_interval(k, n)),
            "per_realisation": [{"max_sliding_rms": float(mx[i]), "output": self.outputs[int(w[0])],
                                 "window_centre_m": float(self.window_centre_m[int(w[1])])}
                                for i, w in enumerate(where)],
        }
        out["passed"] = out["p99_max_sliding_rms"] <= self.limit
        return out


@dataclasses.dataclass
class AssessmentPoint:
    """The assessment at one speed (``stable`` False: the linear model cannot run there)."""

    speed: float
    stable: bool
    f0_hz: float
    f0_source: str
    band_hz: tuple
    filter: str
    settings: Settings
    limits: dict
    criteria: dict
    window_m_actual: float
    step_m_actual: float
    edge_s: float
    record_s: float
    hunting: dict | None = None
    notes: list = dataclasses.field(default_factory=list)

    @property
    def passed(self) -> bool:
        return self.stable and all(c.summary()["passed"] for c in self.criteria.values())

    def as_dict(self, per_realisation: bool = False) -> dict:
        d = {"speed_km_h": round(self.speed * 3.6, 9), "stable": self.stable,
             "f0_hz": None if not math.isfinite(self.f0_hz) else self.f0_hz, "f0_source": self.f0_source,
             "band_hz": list(self.band_hz), "filter": self.filter,
             "window_m": self.settings.window_m, "step_m": self.settings.step_m,
             "edge_cut_s": self.edge_s, "assessed_record_s": self.record_s,
             "limits": dict(self.limits), "passed": self.passed, "notes": list(self.notes)}
        for method, c in self.criteria.items():
            s = {"method": method, **c.summary()}
            if not per_realisation:
                s.pop("per_realisation")
            d[c.key] = s
        if self.hunting is not None:
            d["hunting"] = self.hunting
        return d


def _check_total_work(scenario, runnable) -> None:
    """Before any run, for the speeds that will run: each window against the record, and the work of
    all of them together against the limit of :mod:`simulator.engine.resources` (each speed's plan
    checks its own), from the steps of the fastest, whose step is the finest."""
    from simulator.engine import resources
    from simulator.engine.plan import plan_from_scenario

    st = Settings.from_scenario(scenario)
    duration = scenario["simulation.duration_s"]
    for v in runnable:  # necessary, before any work (the filter edges are checked after the run)
        if st.window_m / v >= duration:
            raise InputError(f"the window of {st.window_m:g} m ({st.window_m / v:.3g} s at {v * 3.6:.4g} km/h) is "
                             f"longer than the record of {duration:g} s: raise simulation.duration_s, lower "
                             "assessment.window_m or the lowest speed")
    if len(runnable) < 2:
        return
    plan = plan_from_scenario(scenario.with_overrides({"speed_km_h": max(runnable) * 3.6}))
    resources.check_work(len(runnable) * plan.realisations, plan.n_warm + plan.n_record,
                         allow_large=scenario["simulation.allow_large"])


def assess_speed(scenario, speed_m_s: float, methods=("simplified", "normal"), *, threads=None,
                 progress=None, interrupted=None) -> AssessmentPoint:
    """Simulate the scenario's ensemble at one speed and evaluate the criteria of ``methods``."""
    from simulator.analysis.hunting import HuntingDetector, hunting_frequency
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.model.stability import critical_speed
    from simulator.signals.bandpass import BandPass, sliding_mean_square

    st = Settings.from_scenario(scenario)
    vehicle = scenario.vehicle_model
    lim = limits(vehicle, st.alpha)
    signals = {m: criterion_outputs(vehicle, m) for m in methods}
    names = [o for m in methods for o in signals[m]]
    s = scenario.with_overrides({"speed_km_h": speed_m_s * 3.6, "simulation.outputs": names})
    linear = s.contact.is_linear
    if linear:
        vc = critical_speed(vehicle)
        if vc.found and speed_m_s >= vc.speed:
            return AssessmentPoint(speed_m_s, False, math.nan, "", (math.nan, math.nan), "", st, lim, {}, math.nan,
                                   math.nan, math.nan, math.nan,
                                   notes=[f"at or above the linear critical speed {vc.speed * 3.6:.2f} km/h: the "
                                          "linear model hunts without bound (not assessed, not passed)"])
    plan = plan_from_scenario(s)
    keeper = RecordKeeper(plan, names)
    if st.step_m < speed_m_s * keeper.dt * (1 - 1e-9):  # bounded before the run (1e-6 m: 8e8 windows, issue 28)
        raise InputError(f"assessment.step_m = {st.step_m!r} m is finer than the records' sample spacing "
                         f"{speed_m_s * keeper.dt:.4g} m at {speed_m_s * 3.6:.4g} km/h (a window between two samples "
                         "adds nothing); give at least that")
    consumers = [keeper]
    detector = None
    if not linear:  # did each realisation hunt (and at what frequency)?
        detector = HuntingDetector.for_plan(plan)
        consumers.append(detector)
    f0, source = hunting_frequency(s.contact.linearised(vehicle), speed_m_s), ("the linear model's slowest-decaying mode"
                                                         if plan.vehicle_model is None else
                                                         "the linear model's hunting mode (bogie modes)")
    # the linear model's band is known now: a record too short for it is refused before the run
    geometry = _record_geometry(f0, keeper, plan, st, speed_m_s) if linear else None
    result = run_ensemble(plan, consumers, threads=threads, progress=progress, interrupted=interrupted)
    dt = keeper.dt
    hunting = detector.summary(result.completed)["hunting"] if detector is not None else None
    if hunting is not None and hunting["hunted"] > 0:
        rows = hunting["hunted_realisations"]
        f0 = dominant_frequency(keeper.records[rows, 0, :], dt)
        source = f"measured: peak of the Welch PSD of {names[0]} over the {len(rows)} realisations that hunted"
    if geometry is None:  # nonlinear: the band around the frequency found
        geometry = _record_geometry(f0, keeper, plan, st, speed_m_s)
    band, edge, n_edge, window_s, step_s, record_s = geometry
    n = keeper.records.shape[-1]
    gain = lambda f: band.power_gain(f) * keeper.decimator.power_gain(f)  # noqa: E731
    criteria = {}
    delay = keeper.decimator.group_delay_s(f0)
    first = 0
    for m in methods:
        key, _, unit, limit_key = CRITERIA[m]
        outs = signals[m]
        x = keeper.records[:, first:first + len(outs), :]
        first += len(outs)
        y = band.apply(x)[..., n_edge:n - n_edge]
        ms, starts = sliding_mean_square(y, dt, window_s, step_s)
        # window centres on the track: from the record's start, less the anti-alias filter's delay
        centre = (n_edge * dt + starts + 0.5 * window_s - delay) * speed_m_s
        pred = None
        if linear:
            from simulator.model.frequency_response import output_rms

            pred = output_rms(plan.params, plan.speed, plan.psd, plan.effective_band_hz,
                              outputs=list(outs) if plan.vehicle_model is None else
                              plan.vehicle_model.resolve_outputs(list(outs)), weight=gain).rms
        criteria[m] = CriterionResult(key, unit, lim[limit_key], outs, np.sqrt(ms), centre, pred)
    notes = []
    if not linear:
        notes.append("nonlinear contact: no frequency-domain prediction (predicted_rms null)")
    return AssessmentPoint(speed_m_s, True, f0, source, (band.f_lo, band.f_hi), band.description, st, lim, criteria,
                           window_s * speed_m_s, step_s * speed_m_s, edge, record_s, hunting, notes)


def _record_geometry(f0, keeper, plan, st, speed_m_s):
    """The band around ``f0``, its edges and the sliding window on the decimated record; refused in one line
    when the record is too short (checked before the run where ``f0`` is known beforehand)."""
    from simulator.signals.bandpass import BandPass

    dt = keeper.dt
    band = BandPass.around(f0, st.half_width_hz, 1.0 / dt, st.order)
    if band.f_hi > BAND_TOP_FRACTION * keeper.decimator.fs_out:
        raise InputError(f"the band {band.f_lo:.3g}-{band.f_hi:.3g} Hz reaches the decimated records' anti-alias "
                         f"filter (cut-off {keeper.decimator.CUTOFF * keeper.decimator.fs_out:.3g} Hz)")
    aa_settle = _settling_time(keeper.decimator)
    edge = band.settling_time_s + aa_settle
    n_edge = int(math.ceil(edge / dt))
    n = keeper.records.shape[-1]
    if n - 2 * n_edge < 2:
        raise InputError(f"the record of {plan.duration:.4g} s is shorter than the filter's edges 2 x {edge:.3g} s: "
                         "raise simulation.duration_s")
    window_s, step_s = st.window_m / speed_m_s, st.step_m / speed_m_s
    record_s = (n - 2 * n_edge - 1) * dt
    if window_s > record_s:
        raise InputError(f"the window of {st.window_m:g} m ({window_s:.3g} s at {speed_m_s * 3.6:.4g} km/h) is longer "
                         f"than the assessed record of {record_s:.3g} s ({plan.duration:g} s less the filter edges "
                         f"2 x {edge:.3g} s): raise simulation.duration_s or lower assessment.window_m")
    return band, edge, n_edge, window_s, step_s, record_s


def _settling_time(decimator) -> float:
    """Time [s] for the anti-alias filter's start transient to fall to 1e-3 (0 without decimation)."""
    from simulator.signals.bandpass import EDGE_DECAY

    if decimator.q == 1:
        return 0.0
    from scipy.signal import sos2zpk

    _, p, _ = sos2zpk(decimator.sos)
    return EDGE_DECAY / ((-np.log(np.abs(p))).min() * decimator.fs)


@dataclasses.dataclass
class Assessment:
    """The assessment over speeds (``bogie assess``)."""

    points: list
    methods: tuple
    scenario_text: str
    model: str

    def as_dict(self, per_realisation: bool = False) -> dict:
        st = self.points[0].settings
        return {"model": self.model, "methods": list(self.methods),
                "settings": {"window_m": st.window_m, "step_m": st.step_m, "band_half_width_hz": st.half_width_hz,
                             "filter_order": st.order, "alpha": st.alpha},
                "points": [p.as_dict(per_realisation) for p in self.points]}


def assess(scenario, speeds_m_s, method: str = "both", *, threads=None, progress=None, interrupted=None) -> Assessment:
    """The assessment at every speed [m/s] (``method`` a key of :data:`METHOD_CHOICES`).

    Raises
    ------
    InputError
        An unknown method; with the linear model, no speed below its critical speed.
    """
    from simulator.model.stability import critical_speed

    if method not in METHOD_CHOICES:
        raise InputError(f"method {method!r} is not one of: {', '.join(METHOD_CHOICES)}")
    methods = METHOD_CHOICES[method]
    speeds = [float(v) for v in speeds_m_s]
    limit = math.inf  # the speeds at or above it are reported, not run
    if scenario.contact.is_linear:
        vc = critical_speed(scenario.vehicle_model)
        if vc.found and all(v >= vc.speed for v in speeds):
            raise InputError(f"no speed of {', '.join(f'{v * 3.6:g}' for v in speeds)} km/h is below the linear "
                             f"critical speed {vc.speed * 3.6:.2f} km/h: the linear model has nothing to assess "
                             "(lower the speeds, or use a nonlinear contact: --nonlinear)")
        limit = vc.speed if vc.found else math.inf
    _check_total_work(scenario, [v for v in speeds if v < limit])
    points = []
    for i, v in enumerate(speeds):
        points.append(assess_speed(scenario, v, methods, threads=threads, interrupted=interrupted))
        interrupts.check()  # (a speed's filtering and sliding windows after its run's last poll)
        if progress is not None:
            progress(i + 1, len(speeds))
    model = "linear" if scenario.contact.is_linear else "nonlinear contact"
    return Assessment(points, methods, scenario.to_toml(), model)
