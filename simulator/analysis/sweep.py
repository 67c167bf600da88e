"""Parameter sweeps: the ``[sweep]`` table, its points, and the pure tasks that evaluate them.

A sweep is the Cartesian product of its axes (C order: the last axis varies
fastest). Every point is the base scenario with the axes' values as overrides.

Each evaluation is a pure function of plain data (scenario TOML text, the
point's overrides, a realisation range, the track period), so the same call
gives the same numbers bit for bit in this process, in another one, or on a
Dask worker (:func:`frequency_task`, :func:`monte_carlo_task`).

Common random numbers: every point of a Monte-Carlo sweep uses the same seeds
and the same track period, so realisation k has the same track geometry at
every point (the spectral method defines a realisation by its period and seed,
independently of the grid). Differences between points are then far more
precise than the points themselves.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Any, Callable, Iterable

import numpy as np

from simulator import interrupts
from simulator.errors import InputError
from simulator.scenario import Scenario, canonical_key, parse_scenario, _validate

#: Realisations per Monte-Carlo task: 128 (four lane blocks) keeps the numba
#: kernels busy on two cores while a task stays a few seconds long.
TASK_REALISATIONS = 128
#: Most values one axis may have, and most points a sweep may have (a typo such as
#: step = 1e-30 would otherwise hang or exhaust memory building the grid).
MAX_AXIS_VALUES = 100_000
MAX_POINTS = 1_000_000


@dataclasses.dataclass(frozen=True)
class SweepAxis:
    """One sweep axis: a canonical dotted key and its values (SI, except speed_km_h)."""

    key: str
    values: tuple

    @property
    def name(self) -> str:
        """Short name for files and tables (``k_x``, ``speed_km_h``, ``track.level``)."""
        return self.key.split(".", 1)[1] if self.key.startswith("vehicle.") else self.key

    @property
    def unit(self) -> str:
        """Unit of the values, from the schema's description (``"1"`` when dimensionless)."""
        import re

        from simulator.scenario import SCHEMA

        m = re.search(r"\[([^\]]+)\]\s*$", SCHEMA[self.key].doc)
        return m.group(1) if m and m.group(1) != "-" else "1"


def _axis_values(key: str, spec: Any, source: str) -> tuple:
    where = f"{source}: [sweep] {key}"
    if isinstance(spec, list):
        if not spec:
            raise InputError(f"{where}: the list of values is empty")
        return tuple(spec)
    if not isinstance(spec, dict):
        raise InputError(f"{where} = {spec!r}: expected a list, {{start, stop, step}} or "
                         "{start, stop, count, spacing}")
    allowed = {"start", "stop", "step", "count", "spacing"}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise InputError(f"{where}: unknown field {unknown[0]!r}; accepted: {', '.join(sorted(allowed))}")
    for field in ("start", "stop"):
        v = spec.get(field)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise InputError(f"{where}: {field} = {v!r} must be a finite number")
    start, stop = float(spec["start"]), float(spec["stop"])
    if "step" in spec and "count" in spec:
        raise InputError(f"{where}: give either step or count, not both")
    if "step" in spec:
        step = spec["step"]
        if isinstance(step, bool) or not isinstance(step, (int, float)) or not (step > 0 and math.isfinite(step)):
            raise InputError(f"{where}: step = {step!r} must be a number > 0")
        if stop < start:
            raise InputError(f"{where}: stop = {stop!r} is below start = {start!r}")
        span = (stop - start) / step
        if not math.isfinite(span) or span + 1 > MAX_AXIS_VALUES:
            raise InputError(f"{where}: step = {step!r} gives more than {MAX_AXIS_VALUES} values; "
                             "use a larger step")
        n = int(math.floor(span + 1e-9))
        return tuple(start + i * float(step) for i in range(n + 1))
    if "count" in spec:
        count = spec["count"]
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise InputError(f"{where}: count = {count!r} must be an integer >= 1")
        if count > MAX_AXIS_VALUES:
            raise InputError(f"{where}: count = {count!r} exceeds the limit of {MAX_AXIS_VALUES} values")
        spacing = spec.get("spacing", "linear")
        if spacing == "linear":
            return tuple(float(v) for v in np.linspace(start, stop, count))
        if spacing == "log":
            if start <= 0 or stop <= 0:
                raise InputError(f"{where}: log spacing needs start and stop > 0")
            return tuple(float(v) for v in np.geomspace(start, stop, count))
        raise InputError(f"{where}: spacing = {spacing!r} must be 'linear' or 'log'")
    raise InputError(f"{where}: a range needs step or count")


def parse_sweep(table: dict, base: Scenario) -> tuple[SweepAxis, ...]:
    """Validate a ``[sweep]`` table against the scenario schema.

    Keys are any scenario key by dotted name; bare names are vehicle
    parameters. Every value is checked as the key's own values are.
    """
    if not table:
        raise InputError(f"{base.source}: the scenario has no [sweep] table")
    axes = []
    seen = set()
    for raw_key, spec in table.items():
        try:
            key = canonical_key(raw_key)
        except InputError:
            raise InputError(f"{base.source}: [sweep] has unknown key {raw_key!r}; any scenario key by dotted "
                             "name, or a vehicle parameter name, is accepted") from None
        if key in seen:
            raise InputError(f"{base.source}: [sweep] names {key!r} twice")
        seen.add(key)
        values = tuple(_validate(key, v, f"{base.source}: [sweep] {raw_key}")
                       for v in _axis_values(raw_key, spec, base.source))
        axes.append(SweepAxis(key, values))
    if math.prod(len(a.values) for a in axes) > MAX_POINTS:
        raise InputError(f"{base.source}: [sweep] has {math.prod(len(a.values) for a in axes)} points; "
                         f"at most {MAX_POINTS} are accepted")
    return tuple(axes)


def sweep_points(axes: Iterable[SweepAxis]) -> list[dict[str, Any]]:
    """The Cartesian product of the axes as override dicts, C order."""
    axes = list(axes)
    return [dict(zip((a.key for a in axes), combo)) for combo in itertools.product(*(a.values for a in axes))]


# --------------------------------------------------------------------------- pure tasks


def point_scenario(scenario_text: str, overrides: dict[str, Any]) -> Scenario:
    """The scenario of one sweep point, from plain data."""
    return parse_scenario(scenario_text, "sweep task").with_overrides(overrides)


def frequency_task(scenario_text: str, overrides: dict[str, Any]) -> dict[str, Any]:
    """Frequency-domain results of one point (pure; unstable points give NaN and a flag).

    Returns a dict with ``critical_speed_m_s``, ``stable`` (bool),
    ``rms_acceleration_m_s2`` (3,) over the scenario's band, ``peak_frequency_hz``.
    """
    from simulator.model.frequency_response import peak_frequency, rms_acceleration
    from simulator.model.stability import critical_speed

    s = point_scenario(scenario_text, overrides)
    # the linear model (a nonlinear contact's linearisation in force: kappa g'(0))
    p, V = s.contact.linearised(s.vehicle_model), s.speed_m_s
    vc = critical_speed(p, v_max=900 / 3.6)
    stable = not (vc.found and V >= vc.speed)
    if stable and s.vehicle_name == "y32-bogie":
        rms = rms_acceleration(p, V, s.psd(), tuple(s["simulation.band_hz"])).rms
        f_peak = peak_frequency(p, V, s["simulation.band_hz"][1])
    elif stable:  # a vehicle: its three default accelerations (sweep_channels)
        from simulator.model.frequency_response import output_rms

        sweep_channels(s)
        rms = output_rms(p, V, s.psd(), tuple(s["simulation.band_hz"]), outputs=s.outputs).rms
        f_peak = peak_frequency(p, V, s["simulation.band_hz"][1])
    else:
        rms, f_peak = np.full(3, np.nan), math.nan
    return {"critical_speed_m_s": vc.speed, "stable": stable, "rms_acceleration_m_s2": rms,
            "peak_frequency_hz": f_peak}


#: The columns of a sweep of the paper's bogie: the frame's three points (a vehicle's: sweep_channels).
PAPER_CHANNELS = ("centre", "front", "rear")


def sweep_channels(scenario: Scenario) -> tuple[str, ...]:
    """The three columns of a sweep's accelerations: the paper's frame points, or a vehicle's three default
    acceleration outputs (the coach's carbody floor, front, centre, rear); one line when a vehicle has
    not exactly three."""
    if scenario.vehicle_name == "y32-bogie":
        return PAPER_CHANNELS
    outs = scenario.outputs
    if len(outs) != 3 or any(o.unit != "m/s^2" for o in outs):
        from simulator.errors import InputError

        raise InputError(f"{scenario.source}: a sweep takes three accelerations; vehicle {scenario.vehicle_name!r} "
                         f"computes {', '.join(o.name for o in outs)} (set simulation.outputs to three)")
    return tuple(o.name for o in outs)


def _span(plan) -> float:
    """The distance between the vehicle's first and last wheelsets [m] (2a for the paper's bogie)."""
    model = plan.vehicle_model
    if model is None:
        return 2 * plan.params.a
    x = model.input_offsets_m
    return float(x.max() - x.min())


def _half_unit(s: Scenario) -> float:
    """Half the track grid's unit [m] (the paper's a; a vehicle's common_grid_unit / 2)."""
    if s.vehicle_name == "y32-bogie":
        return s["vehicle.a"]
    from simulator.engine.integrators import common_grid_unit
    from simulator.model.vehicle import VehicleModel

    return common_grid_unit(VehicleModel(s.vehicle_model).input_offsets_m)[0] / 2


def required_length(scenario: Scenario) -> float:
    """Track length [m] one realisation of the scenario needs (the run's planned length)."""
    from simulator.engine.plan import plan_from_scenario

    plan = plan_from_scenario(scenario, period_m=None, outputs=None)
    return plan.speed * plan.dt * (plan.n_warm + plan.n_record) + _span(plan) + plan.dx


def common_period(scenario_text: str, points: list[dict[str, Any]]) -> float | None:
    """One spectral-track period [m] for every stable point (common random numbers).

    None when the half wheelbase a changes across the points (the exact grids
    then share no period) or the track is not spectral.
    """
    from simulator.model.stability import critical_speed
    from simulator.track.synthesis import default_period

    scenarios = [point_scenario(scenario_text, o) for o in points]
    if any(s["track.method"] != "spectral" or s["track.psd"] == "measured" for s in scenarios):
        return None
    if len({_half_unit(s) for s in scenarios}) != 1:
        return None
    lengths = []
    for s in scenarios:
        vc = critical_speed(s.vehicle_model, v_max=900 / 3.6)
        if s.contact.is_linear and vc.found and s.speed_m_s >= vc.speed:
            continue  # the linear model does not run there
        lengths.append(max(required_length(s), s["track.wavelength_max_m"]))
    if not lengths:
        return None
    margin = 1.0 if scenarios[0].vehicle_name == "y32-bogie" else 1 + 1e-12  # as plan_run: the unit's rounding
    return default_period(max(lengths) * margin, _half_unit(scenarios[0]))


def monte_carlo_task(scenario_text: str, overrides: dict[str, Any], start: int, stop: int,
                     period_m: float | None, threads: int | None = None) -> dict:
    """Realisations ``start`` .. ``stop`` - 1 of one point's ensemble (pure).

    Returns ``{"mean_square": (stop - start, 3), "hunted": (stop - start,) bool or None}``:
    the band mean squares of the three frame accelerations (Figs. 6-12), and
    with a nonlinear contact whether each realisation hunted
    (:mod:`simulator.analysis.hunting`). The rows are bit-identical to the same
    rows of an in-process run of the whole point. With the linear model a
    point at or above its critical speed gives NaN rows; a nonlinear contact
    runs at any speed.
    """
    from simulator.engine.ensemble import run_ensemble
    from simulator.engine.plan import plan_from_scenario
    from simulator.model.stability import critical_speed

    s = point_scenario(scenario_text, overrides)
    linear = s.contact.is_linear
    vc = critical_speed(s.vehicle_model, v_max=900 / 3.6)
    if linear and vc.found and s.speed_m_s >= vc.speed:
        return {"mean_square": np.full((stop - start, 3), np.nan), "hunted": None}
    plan = plan_from_scenario(s, period_m=period_m, outputs=None)
    consumers, detector = [], None
    if not linear:
        from simulator.analysis.hunting import HuntingDetector

        detector = HuntingDetector.for_plan(plan)
        consumers.append(detector)
    # in process a signal stops the point at its next chunk (on a Dask worker the poll is never set)
    result = run_ensemble(plan, consumers, start=start, stop=stop, threads=threads, interrupted=interrupts.requested)
    return {"mean_square": np.asarray(result.mean_square[start:stop]),
            "hunted": None if detector is None else detector.hunted[start:stop].copy()}


def task_blocks(n_realisations: int, size: int = TASK_REALISATIONS) -> list[tuple[int, int]]:
    """(start, stop) realisation ranges of the tasks of one point."""
    return [(r0, min(n_realisations, r0 + size)) for r0 in range(0, n_realisations, size)]


# --------------------------------------------------------------------------- results


@dataclasses.dataclass
class SweepResult:
    """Results on the sweep grid; arrays have the axes' shape (+ (3,) per output point).

    Attributes
    ----------
    axes : tuple of SweepAxis
    critical_speed : ndarray [m/s]
    stable : ndarray of bool
        False where the point's speed is at or above its critical speed (its
        results are NaN).
    predicted : ndarray (..., 3)
        Frequency-domain r.m.s. acceleration, eq. (18) [m/s^2].
    peak_frequency : ndarray [Hz]
    mc_rms, mc_standard_error : ndarray (..., 3) or None
        Monte-Carlo ensemble r.m.s. and its standard error [m/s^2].
    mc_mean_square : ndarray (..., N, 3) or None
        Per-realisation mean squares (common random numbers across points).
    mc_hunted : ndarray of bool (..., N) or None
        Nonlinear contact: whether each realisation hunted.
    mc_hunting_fraction : ndarray (...) or None
        The fraction of hunting realisations per point; ``mc_hunting_ci95`` (..., 2) its
        95 % Wilson interval.
    convention : str
    period_m : float or None
        The common track period [m].
    """

    axes: tuple
    critical_speed: np.ndarray
    stable: np.ndarray
    predicted: np.ndarray
    peak_frequency: np.ndarray
    convention: str
    scenario_text: str
    mc_rms: np.ndarray | None = None
    mc_standard_error: np.ndarray | None = None
    mc_mean_square: np.ndarray | None = None
    period_m: float | None = None
    mc_hunted: np.ndarray | None = None
    mc_hunting_fraction: np.ndarray | None = None
    mc_hunting_ci95: np.ndarray | None = None
    #: The three columns (the paper's frame points; a vehicle's acceleration outputs: sweep_channels).
    channels: tuple = PAPER_CHANNELS

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a.values) for a in self.axes)


Executor = Callable[[Callable, list[tuple]], list]


def _serial(fn: Callable, calls: list[tuple]) -> list:
    """The calls in process, one after another, polling for a signal after each (issue 28: the
    frequency pass of a sweep of many points never did)."""
    out = []
    for c in calls:
        out.append(fn(*c))
        interrupts.check()
    return out


def run_sweep(scenario: Scenario, *, monte_carlo: bool = False, executor: Executor | None = None,
              progress: Callable[[int, int], None] | None = None, threads: int | None = None,
              mc_done: dict | None = None, on_point: Callable | None = None,
              interrupted: Callable[[], bool] | None = None) -> SweepResult:
    """Evaluate every point of the scenario's sweep.

    Parameters
    ----------
    scenario : Scenario
        With a ``[sweep]`` table.
    monte_carlo : bool
        Also run an ensemble at every stable point (common random numbers).
    executor : callable, optional
        ``executor(fn, list_of_arg_tuples) -> list_of_results`` (default: in
        process, in order). The Dask backend supplies one; results do not
        depend on it.
    progress : callable, optional
        ``progress(done, total)`` after each point.
    mc_done : dict, optional
        {point index: {"mean_square": (N, 3), "hunted": (N,) or None}} already computed (``--resume``).
    on_point : callable, optional
        ``on_point(index, frequency_result, monte_carlo_or_None)`` after each point
        (the sweep file writer; :func:`point_statistics`).
    interrupted : callable, optional
        Polled after each Monte-Carlo point; True raises KeyboardInterrupt there,
        so that a signal handler need only set a flag.
    """
    axes = parse_sweep(scenario.sweep, scenario)
    base_text = dataclasses.replace(scenario, sweep={}).to_toml()
    points = sweep_points(axes)
    shape = tuple(len(a.values) for a in axes)
    run = executor or _serial
    freq = run(frequency_task, [(base_text, o) for o in points])
    n_pts = len(points)
    vc = np.array([r["critical_speed_m_s"] for r in freq]).reshape(shape)
    stable = np.array([r["stable"] for r in freq]).reshape(shape)
    pred = np.array([r["rms_acceleration_m_s2"] for r in freq]).reshape(shape + (3,))
    fpk = np.array([r["peak_frequency_hz"] for r in freq]).reshape(shape)
    result = SweepResult(axes, vc, stable, pred, fpk, scenario["track.convention"], base_text,
                         channels=sweep_channels(scenario))
    if not monte_carlo:
        if on_point is not None:
            for i, r in enumerate(freq):
                on_point(i, r, None)
        if progress:
            progress(n_pts, n_pts)
        return result
    from simulator.engine.ensemble import ensemble_statistics

    N = scenario["simulation.realisations"]
    nonlinear = not scenario.contact.is_linear
    period = common_period(base_text, points)
    mc_done = dict(mc_done or {})
    ms = np.full((n_pts, N, 3), np.nan)
    hunted = np.zeros((n_pts, N), dtype=bool) if nonlinear else None
    blocks = task_blocks(N)
    runs = [nonlinear or freq[i]["stable"] for i in range(n_pts)]  # a nonlinear contact runs at any speed
    todo = [i for i in range(n_pts) if i not in mc_done and runs[i]]
    for i, part in mc_done.items():
        ms[i] = part["mean_square"]
        if nonlinear and part.get("hunted") is not None:
            hunted[i] = part["hunted"]
    done = len(mc_done)

    def take(i, r0, r1, part):
        ms[i, r0:r1] = part["mean_square"]
        if nonlinear:
            hunted[i, r0:r1] = part["hunted"]

    def finish_point(i: int) -> None:
        nonlocal done
        if on_point is not None:
            on_point(i, freq[i], point_statistics(ms[i], hunted[i] if nonlinear else None))
        done += 1
        if progress:
            progress(done, n_pts)
        if interrupted is not None and interrupted():
            raise KeyboardInterrupt

    for i in range(n_pts):  # points the linear model cannot run: NaN rows, reported at once
        if i not in mc_done and not runs[i]:
            finish_point(i)
    streaming = getattr(run, "as_completed", None)
    if streaming is not None:
        # A cluster gets every (point, block) task at once, so no point waits for
        # another's slowest block; a point is written when its last block lands.
        calls = [(base_text, points[i], r0, r1, period, threads) for i in todo for r0, r1 in blocks]
        owner = [(i, b) for i in todo for b in range(len(blocks))]
        missing = {i: len(blocks) for i in todo}
        for k, part in streaming(monte_carlo_task, calls):
            i, b = owner[k]
            r0, r1 = blocks[b]
            take(i, r0, r1, part)
            missing[i] -= 1
            if missing[i] == 0:
                finish_point(i)
    else:
        for i in todo:
            parts = run(monte_carlo_task, [(base_text, points[i], r0, r1, period, threads) for r0, r1 in blocks])
            for (r0, r1), part in zip(blocks, parts):
                take(i, r0, r1, part)
            finish_point(i)
    rms = np.full((n_pts, 3), np.nan)
    se = np.full((n_pts, 3), np.nan)
    for i in range(n_pts):
        if np.all(np.isfinite(ms[i])):
            rms[i], se[i] = ensemble_statistics(ms[i])
    result.mc_rms = rms.reshape(shape + (3,))
    result.mc_standard_error = se.reshape(shape + (3,))
    result.mc_mean_square = ms.reshape(shape + (N, 3))
    result.period_m = period
    if nonlinear:
        stats = [point_statistics(ms[i], hunted[i]) for i in range(n_pts)]
        result.mc_hunted = hunted.reshape(shape + (N,))
        result.mc_hunting_fraction = np.array([s["hunting_fraction"] for s in stats]).reshape(shape)
        result.mc_hunting_ci95 = np.array([s["hunting_ci95"] for s in stats]).reshape(shape + (2,))
    return result


def point_statistics(mean_square: np.ndarray, hunted: np.ndarray | None = None) -> dict:
    """One point's Monte-Carlo figures: {"mean_square", "rms", "standard_error"} of its (N, 3) mean
    squares (NaN if any row is) and, with ``hunted`` (N,), {"hunted", "hunting_fraction", "hunting_ci95"}
    (the 95 % Wilson interval)."""
    from simulator.analysis.proportions import wilson_interval
    from simulator.engine.ensemble import ensemble_statistics

    ms = np.asarray(mean_square, dtype=float)
    if np.all(np.isfinite(ms)):
        rms, se = ensemble_statistics(ms)
    else:
        rms = se = np.full(ms.shape[-1], np.nan)
    out = {"mean_square": ms, "rms": rms, "standard_error": se}
    if hunted is not None:
        h = np.asarray(hunted, dtype=bool)
        k = int(np.count_nonzero(h))
        out.update(hunted=h, hunting_fraction=k / h.size, hunting_ci95=np.array(wilson_interval(k, h.size)))
    return out


def sweep_text(result) -> str:
    """A result's scenario text with its [sweep] table (:attr:`SweepResult.scenario_text` is without it)."""
    from simulator.scenario import toml_key, toml_value

    lines = [result.scenario_text.rstrip(), "", "[sweep]"]
    lines += [f"{toml_key(a.key)} = {toml_value(list(a.values))}" for a in result.axes]
    return "\n".join(lines) + "\n"


def write_sweep(path, result, *, attrs=None, force: bool = False):
    """Write a complete :class:`SweepResult` as a sweep file in one go."""
    from simulator.io.sweeps import SweepWriter

    mc = result.mc_mean_square is not None
    w = SweepWriter(path, result.axes, scenario_text=sweep_text(result), convention=result.convention,
                    channels=result.channels,
                    monte_carlo=mc, realisations=result.mc_mean_square.shape[-2] if mc else 0, attrs=attrs,
                    force=force)
    return w.finish(result)


def read_sweep(path, *, allow_partial: bool = False) -> SweepResult:
    """Read a sweep file (:func:`simulator.io.sweeps.read_sweep_file`) into a :class:`SweepResult`.

    ``result.units`` maps every dataset and axis name to its unit;
    ``result.scenario_text`` is the file's ``scenario`` attribute (with its
    ``[sweep]`` table, unlike ``run_sweep``'s base text); ``result.complete``.
    """
    from simulator.io.sweeps import read_sweep_file

    raw = read_sweep_file(path, allow_partial=allow_partial)
    d = raw["data"]
    result = SweepResult(
        tuple(SweepAxis(key, values) for key, values in raw["axes"]), d["critical_speed"],
        np.asarray(d["stable"], dtype=bool), d["predicted"], d["peak_frequency"], raw["convention"], raw["scenario"],
        d.get("mc_rms"), d.get("mc_standard_error"), d.get("mc_mean_square"), raw["period_m"],
        d.get("mc_hunted"), d.get("mc_hunting_fraction"), d.get("mc_hunting_ci95"),
        tuple(raw.get("channels") or PAPER_CHANNELS))
    result.units = raw["units"]
    result.complete = raw["complete"]
    return result


def difference_standard_errors(ms_a: np.ndarray, ms_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """SE of the difference of two points' ensemble mean squares: paired (CRN) and as if independent.

    Parameters
    ----------
    ms_a, ms_b : ndarray (N, 3)
        Per-realisation mean squares of the two points (same realisations).
    Returns
    -------
    (paired, independent) : ndarrays (3,) [(m/s^2)^2]
    """
    n = ms_a.shape[0]
    paired = np.std(ms_a - ms_b, axis=0, ddof=1) / math.sqrt(n)
    indep = np.sqrt(np.var(ms_a, axis=0, ddof=1) / n + np.var(ms_b, axis=0, ddof=1) / n)
    return paired, indep
