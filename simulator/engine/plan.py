"""Run planning: everything an ensemble needs, resolved once from the inputs and checked.

A :class:`RunPlan` fixes the model (vehicle, speed, outputs), the stepping (method,
step on the exact track grid, warm-up, record), the ensemble (size, seed), the
statistics band and the track (:class:`TrackPlan`). Derived quantities that cost
an eigen-decomposition or a matrix build (the state space, the eigenvalues, the
Welch segment length) are computed once per plan and cached.

Statistics band
---------------
The statistics band (default 0-20 Hz) is applied by the excitation, not by a
filter: with the ``spectral`` track the profile contains only the harmonics whose
frequency V Omega / (2 pi) lies inside the band (and inside the track's
wavelength band), so a linear time-invariant model's response has no power
outside it, and the plain mean square of each output *is* its band mean
square. The prediction integrates the PSD over exactly that band. The
``filter`` and ``measured`` tracks are not band-limited: their statistics are
the integral over the band of each realisation's Welch estimate, and the
prediction is the same integral of the window-smoothed reference
(:mod:`simulator.signals.spectra`).

Transients
----------
With the ``spectral`` track the state starts in the periodic steady state of
the realisation (the response to each harmonic, summed), so the record is
stationary from t = 0 up to the step's discretisation error; the default
warm-up is then 2 / sigma_min (sigma_min the slowest modal decay rate at the
speed), which damps that small residue by e^-2 more. Other tracks start at
rest; the default warm-up is 7 / sigma_min, which damps the start-up transient
by e^-7 (1e-3 in amplitude, 1e-6 in power).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from simulator.engine import resources
from simulator.errors import InputError
from simulator.model.contact import LINEAR, Contact
from simulator.model.frequency_response import effective_band
from simulator.model.outputs import Output, as_outputs
from simulator.model.parameters import BogieParameters
from simulator.track.psd import TrackPSD

if TYPE_CHECKING:  # pragma: no cover - types only
    from simulator.model.matrices import StateSpace
    from simulator.scenario import Scenario
    from simulator.track.measured import MeasuredProfile
    from simulator.track.synthesis import SpectralTrack

#: Track synthesis methods a run accepts.
TRACK_METHODS = ("spectral", "filter", "measured")
#: Default warm-up [s] of a nonlinear run at a speed where the linear model is unstable (no decay
#: rate to derive it from): 10 s is ~40 hunting cycles at 4 Hz, enough for the limit cycle to form.
NONLINEAR_WARM_UP_S = 10.0


@dataclasses.dataclass(frozen=True)
class TrackPlan:
    """The track of a run.

    Attributes
    ----------
    method : str
        ``"spectral"``, ``"filter"`` or ``"measured"`` (:data:`TRACK_METHODS`).
    psd : TrackPSD
        The spectrum of the synthesis, or (measured track) the one the
        prediction assumes.
    spectral : SpectralTrack or None
        The realisation family of the spectral method (period, harmonics).
    profile : MeasuredProfile or None
        The measured profile (every realisation runs on it).
    amplitudes : str
        Spectral method: ``"deterministic"`` or ``"random"``.
    wavelength_band_m : (float, float)
        The requested wavelength band [m] (the spectral track's own band is
        narrowed to the statistics band, ``spectral.wavelength_band_m``).
    """

    method: str
    psd: TrackPSD
    spectral: "SpectralTrack | None" = None
    profile: "MeasuredProfile | None" = None
    amplitudes: str = "deterministic"
    wavelength_band_m: tuple[float, float] = (0.5, 1000.0)
    coarse_factor: int = 1

    @property
    def interpolator(self):
        """Spectral method: the :class:`~simulator.track.interpolation.BandLimitedInterpolator` from the
        coarse grid (``coarse_factor`` fine samples per coarse one) onto the integration grid; None for 1."""
        return _interpolator(self.coarse_factor) if self.coarse_factor > 1 else None

    @property
    def band_limited(self) -> bool:
        """True when the excitation holds only the statistics band (the spectral method)."""
        return self.spectral is not None

    @property
    def statistics_filter(self) -> str:
        """How the statistics band is applied (reported with every result)."""
        if self.band_limited:
            return "band-limited excitation: the spectral track contains only the band's harmonics"
        return "band integral of each realisation's Welch estimate (Hann, 50 % overlap)"


#: Welch estimates are made at a rate of at least this times the top of the statistics band.
WELCH_RATE_PER_BAND_TOP = 3.0


@functools.lru_cache(maxsize=8)
def _interpolator(factor: int):
    from simulator.track.interpolation import BandLimitedInterpolator

    return BandLimitedInterpolator(factor)


@dataclasses.dataclass(frozen=True)
class RunPlan:
    """Everything a run needs, resolved from a scenario. SI units.

    Attributes
    ----------
    params : BogieParameters
    speed : float
        V [m/s].
    outputs : tuple of Output
        The outputs computed and recorded (:mod:`simulator.model.outputs`).
    method : str
        Integration method (:data:`simulator.engine.methods.METHODS`).
    dt : float
        Time step actually used [s] (on the exact grid).
    dt_requested : float or None
        The step asked for [s], None when chosen automatically.
    n_a : int
        2a / dx, the wheelbase in track samples.
    n_warm, n_record : int
        Warm-up and recorded steps.
    realisations, seed : int
    band_hz : (float, float)
        Statistics band requested [Hz].
    effective_band_hz : (float, float)
        Band the statistics and the prediction cover [Hz].
    track : TrackPlan
    critical_speed : float
        V_c [m/s] (NaN when none below 900 km/h).
    stability_limit : float
        The method's step limit [s] (inf for exact).
    sigma_min : float
        Slowest modal decay rate [1/s] (0 at an unstable speed).
    allow_unstable : bool
        Whether the run may grow (above V_c); realisations stop at a bound.
    notes : tuple of str
        What was nudged or chosen, for the user.
    scenario : Scenario or None
        The scenario the plan came from (the run file's provenance).
    contact : Contact
        The wheel-rail contact (:mod:`simulator.model.contact`); the paper's linear one by default.
    welch_q : int
        Decimation of the Welch estimates (0: automatic, :attr:`welch_decimation`).
    """

    params: BogieParameters
    speed: float
    outputs: tuple[Output, ...]
    method: str
    dt: float
    dt_requested: float | None
    n_a: int
    n_warm: int
    n_record: int
    realisations: int
    seed: int
    band_hz: tuple[float, float]
    effective_band_hz: tuple[float, float]
    track: TrackPlan
    critical_speed: float
    stability_limit: float
    sigma_min: float
    allow_unstable: bool = False
    notes: tuple[str, ...] = ()
    scenario: "Scenario | None" = None
    contact: Contact = LINEAR
    welch_q: int = 0
    #: Any vehicle but the paper's bogie: each input's row offset on the track grid (wheelset k reads
    #: row s k + input_rows[k]; the rearmost 0, the largest n_a). Empty for the paper's bogie: (n_a, 0).
    input_rows: tuple = ()

    # ---------------------------------------------------------------- derived (cheap)

    @property
    def vehicle_model(self):
        """The :class:`~simulator.model.vehicle.VehicleModel` of a vehicle, None for the paper's bogie."""
        from simulator.model.vehicle import as_model

        return as_model(self.params)

    @property
    def input_names(self) -> tuple[str, ...]:
        """The inputs, in the order of u: ``eta_front``, ``eta_rear``, or a vehicle's ``eta_<wheelset>``."""
        model = self.vehicle_model
        return ("eta_front", "eta_rear") if model is None else model.inputs

    @property
    def input_offsets(self) -> tuple[int, ...]:
        """Each input's row offset on the track grid (the paper's bogie: front n_a, rear 0)."""
        return (self.n_a, 0) if not self.input_rows else tuple(self.input_rows)

    @property
    def input_geometry(self):
        """The inputs' geometry for the frequency responses of :mod:`simulator.engine.integrators`: the
        paper's half wheelbase a [m], or a vehicle's wheelset positions x_k [m]."""
        model = self.vehicle_model
        return self.params.a if model is None else model.input_offsets_m

    @property
    def wheelset_states(self) -> tuple[tuple[int, str], ...]:
        """Per wheelset, the row of its lateral displacement in the state x and the input under it."""
        return tuple((iy, name) for (iy, _), name in zip(self.wheelset_coordinates, self.input_names))

    @property
    def wheelset_coordinates(self) -> tuple[tuple[int, int], ...]:
        """Per wheelset (in the order of the inputs), the rows of its lateral displacement and its yaw in
        q (the paper's bogie: y_1, alpha_1 and y_2, alpha_2 of section 1)."""
        model = self.vehicle_model
        return ((2, 3), (4, 5)) if model is None else model.wheelset_coordinates

    @property
    def n_states(self) -> int:
        """Length of the state x (12 for the paper's bogie)."""
        model = self.vehicle_model
        return 12 if model is None else model.n_states

    @property
    def samples_per_step(self) -> int:
        """Track samples per step s (2 for rk4, 1 for exact)."""
        from simulator.engine.methods import get_method

        return get_method(self.method).samples_per_step

    @property
    def dx(self) -> float:
        """Track grid step V dt / s [m]."""
        return self.speed * self.dt / self.samples_per_step

    @property
    def warm_up(self) -> float:
        """Warm-up [s] (= n_warm dt)."""
        return self.n_warm * self.dt

    @property
    def duration(self) -> float:
        """Recorded duration [s] (= n_record dt)."""
        return self.n_record * self.dt

    @property
    def n_samples(self) -> int:
        """Track samples one realisation needs."""
        return self.samples_per_step * (self.n_warm + self.n_record) + 1 + self.n_a

    @property
    def psd(self) -> TrackPSD:
        """The track's spectrum (``track.psd``)."""
        return self.track.psd

    @property
    def track_method(self) -> str:
        """``track.method``."""
        return self.track.method

    @property
    def statistics_filter(self) -> str:
        return self.track.statistics_filter

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.outputs)

    @property
    def stationary(self) -> bool:
        """True below the linear critical speed (the linear model has a stationary response)."""
        return not (self.critical_speed == self.critical_speed and self.speed >= self.critical_speed)

    @property
    def linear(self) -> bool:
        """True when the paper's linear model runs (linear creep, no flange)."""
        return self.contact.is_linear

    @property
    def starts_in_steady_state(self) -> bool:
        """A spectral track on the linear model starts in its periodic steady state; every other run at rest."""
        return self.track.spectral is not None and self.linear and self.stationary

    # ---------------------------------------------------------------- derived (cached)

    @functools.cached_property
    def state_space(self) -> "StateSpace":
        """The state space at the plan's speed with the plan's outputs (built once)."""
        from simulator.model.matrices import state_space

        from simulator.model.vehicle import as_model

        p = self.linear_params
        model = as_model(p)
        if model is not None:
            return model.state_space(self.speed, self.outputs)
        return state_space(p, self.speed, self.outputs)

    @functools.cached_property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the state matrix [1/s] (computed once)."""
        from simulator.model.stability import eigenvalues

        return eigenvalues(self.linear_params, self.speed)

    @property
    def linear_params(self):
        """The linear model of the plan: ``params`` itself with a linear contact, else the contact's
        linearisation in force (:meth:`simulator.model.contact.Contact.linearised`)."""
        return self.contact.linearised(self.params)

    @functools.cached_property
    def welch_decimation(self) -> int:
        """q: Welch estimates are made at 1 / (q dt), at least 3 times the band's top (the decimating
        FIR's pass band reaches 1.2 times it), so that they cost less than the integration."""
        if self.welch_q:
            return int(self.welch_q)
        q = max(1, int(math.floor(1.0 / (self.dt * WELCH_RATE_PER_BAND_TOP * self.effective_band_hz[1]))))
        return q - q % 2 if q >= 4 else q  # even: the two-stage FIR (simulator.signals.decimation)

    @functools.cached_property
    def welch_nperseg(self) -> int:
        """Welch segment length (at the decimated rate) resolving the least damped mode inside the band
        (4 bins per half-power bandwidth), capped by the record length."""
        from simulator.signals.decimation import StreamingFIRDecimator
        from simulator.signals.spectra import welch_segment_length

        lam = self.eigenvalues
        f = np.abs(lam.imag) / (2 * math.pi)
        lo, hi = self.effective_band_hz
        inside = (f >= lo) & (f <= hi) & (lam.real < 0)
        bw = float(np.min(-lam.real[inside]) / math.pi) if np.any(inside) else 1.0
        q = self.welch_decimation
        n = self.n_record // q - StreamingFIRDecimator(q).first  # the samples a realisation's estimate gets
        return welch_segment_length(1.0 / (self.dt * q), max(n, 16), bw)

    def with_outputs(self, outputs) -> "RunPlan":
        """The same plan with another output selection (the cached matrices are rebuilt)."""
        model = self.vehicle_model
        return dataclasses.replace(self, outputs=as_outputs(outputs) if model is None else
                                   model.resolve_outputs(outputs))


def _check_int(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise InputError(f"{name} = {value!r} must be an integer >= {low}")
    return int(value)


def plan_run(
    params: BogieParameters,
    speed: float,
    psd: TrackPSD,
    *,
    method: str = "rk4",
    dt: float | None = None,
    duration: float = 60.0,
    warm_up: float | None = None,
    realisations: int = 20,
    seed: int = 1,
    band_hz=(0.0, 20.0),
    track_method: str = "spectral",
    wavelength_band_m=(0.5, 1000.0),
    amplitudes: str = "deterministic",
    period_m: float | None = None,
    measured=None,
    allow_unstable: bool = False,
    outputs=None,
    scenario=None,
    contact: Contact | None = None,
    coarse_track: bool = True,
    welch_decimation: int | None = None,
    allow_large: bool = False,
) -> RunPlan:
    """Resolve a run: step on the exact grid, warm-up, track band, checks.

    Parameters
    ----------
    outputs : None, "all", str or sequence
        The outputs to compute (default: the three frame accelerations).
    measured : MeasuredProfile, optional
        The profile of ``track_method = "measured"``.
    contact : Contact, optional
        The wheel-rail contact (default the paper's linear one). A nonlinear
        contact runs on any speed (no critical-speed refusal: creep saturation
        and the flange bound the motion), with rk4 only, from rest.
    coarse_track : bool
        Spectral method: synthesise on a coarse grid and interpolate onto the
        integration grid chunk by chunk (default); False synthesises the whole
        fine grid at once (the reference the interpolation is tested against).
    welch_decimation : int, optional
        Decimation of the Welch estimates (default automatic; 1 estimates at the
        integration rate, as before the estimates were decimated).
    allow_large : bool
        Run beyond the work and memory limits of :mod:`simulator.engine.resources`.

    Raises
    ------
    InputError
        N < 1, duration <= 0, warm-up < 0, step <= 0 or beyond the stability
        limit, a speed at or above the critical speed with the linear model and
        without ``allow_unstable``, the exact method with a nonlinear contact.
    """
    from simulator.engine import integrators
    from simulator.engine.methods import get_method
    from simulator.model.matrices import state_space
    from simulator.model.stability import critical_speed, eigenvalues
    from simulator.track.interpolation import coarse_factor
    from simulator.track.synthesis import SpectralTrack, default_period

    m = get_method(method)
    if isinstance(speed, bool) or not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise InputError(f"speed {speed!r} m/s must be finite and > 0")
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"duration {duration!r} s must be > 0")
    if warm_up is not None and not (math.isfinite(warm_up) and warm_up >= 0):
        raise InputError(f"warm-up {warm_up!r} s must be >= 0")
    realisations = _check_int("realisations", realisations, 1)
    seed = _check_int("seed", seed, 0)
    if track_method not in TRACK_METHODS:
        raise InputError(f"track method {track_method!r} is not one of: {', '.join(TRACK_METHODS)}")
    if track_method == "measured" and measured is None:
        raise InputError("track method 'measured' needs a measured profile")
    if track_method == "filter" and psd.shaping_filter() is None:
        # Refused before any work: the ARMA synthesis needs the rational shaping filter.
        raise InputError(f"track.method = 'filter' needs a spectrum with a rational shaping filter; {psd.name!r} "
                         "has none: use track.method = 'spectral'")
    from simulator.model.vehicle import as_model

    vehicle = as_model(params)
    outs = as_outputs(outputs) if vehicle is None else vehicle.resolve_outputs(outputs)
    contact = LINEAR if contact is None else contact
    notes: list[str] = []
    if allow_unstable and not contact.is_linear:
        raise InputError(f"--allow-unstable does not apply to a nonlinear contact ({contact.description}): it lets "
                         "the linear model grow past its critical speed, and saturation and the flange bound a "
                         "nonlinear run at any speed; run it without --allow-unstable")
    # the geometry of the inputs: the paper's half wheelbase, or a vehicle's wheelset positions
    geometry = params.a if vehicle is None else vehicle.input_offsets_m
    from simulator.engine.nonlinear import check_method, flange_stability_limit

    check_method(m.name, contact)

    # the linear model: the contact's linearisation in force (kappa g'(0)); params itself where g'(0) = 1
    lin = contact.linearised(params)
    if lin is not params:
        notes.append(contact.linearisation_note)
    vc = critical_speed(lin, v_max=250.0).speed
    if vc != vc:  # no crossing below 900 km/h
        vc = critical_speed(lin, v_max=900 / 3.6).speed
    if vc == vc and speed >= vc and not allow_unstable and contact.is_linear:
        raise InputError(
            f"speed {speed * 3.6:.6g} km/h is at or above the critical speed {vc * 3.6:.6g} km/h: the linear "
            "model has no stationary response (use --allow-unstable to simulate the growth)")
    lin_vehicle = as_model(lin)
    ss = state_space(lin, speed) if lin_vehicle is None else lin_vehicle.state_space(speed)
    lam = eigenvalues(lin, speed)
    sigma_min = float(np.min(-lam.real)) if np.all(lam.real < 0) else 0.0
    if sigma_min <= 0 and contact.is_linear and not allow_unstable:
        # unstable below any critical speed too (a free wheelset, a suspension without stiffness): say so
        raise InputError(f"the linear model is not stable at {speed * 3.6:.6g} km/h (largest real part of its "
                         f"eigenvalues {float(lam.real.max()):.4g} 1/s >= 0): it has no stationary response (use "
                         "--allow-unstable to simulate the growth)")
    limit = m.stability_limit(ss.A)

    band = (float(band_hz[0]), float(band_hz[1]))
    flange_limit = flange_stability_limit(lin, speed, contact)
    limit = min(limit, flange_limit)
    # the highest frequency the run carries: the spectral track holds no wavelength below its lambda_min
    # (a band of [0, 1e6] Hz chose a step from 1e6 Hz for a track that stops at V / lambda_min: issue 28)
    f_top = band[1]
    if track_method == "spectral" and float(wavelength_band_m[0]) > 0:
        f_top = min(f_top, speed / float(wavelength_band_m[0]))
    if dt is None:
        dt_max = integrators.default_dt(ss, geometry, speed, m.name, f_max=f_top)
        if 0.5 * flange_limit < dt_max:
            dt_max = 0.5 * flange_limit
            notes.append(f"time step set by the flange stiffness: half the RK4 stability limit "
                         f"{flange_limit:.4g} s of the wheelsets in flange contact")
        requested = None
    else:
        integrators.check_dt(dt, ss, m.name)
        if float(dt) > flange_limit:
            raise InputError(f"time step {float(dt):.6g} s exceeds the RK4 stability limit {flange_limit:.6g} s "
                             f"of the wheelsets in flange contact (k_f = {contact.flange_stiffness_n_m:.3g} N/m)")
        dt_max, requested = float(dt), float(dt)
    input_rows: tuple = ()
    if vehicle is None:
        dt_used, n_a = integrators.exact_grid_dt(dt_max, params.a, speed, m.name)
        span, half_unit = 2 * params.a, params.a
        if requested is not None and dt_used != requested:
            notes.append(f"time step nudged from {requested:.6g} s to {dt_used:.6g} s so that 2a is "
                         f"{n_a} track samples")
    else:
        # every wheelset's delay exact on the time grid (integrators.exact_grid)
        dt_used, input_rows = integrators.exact_grid(geometry, speed, dt_max, m.name)
        n_a = max(input_rows)
        span = float(np.max(geometry) - np.min(geometry))
        half_unit = integrators.common_grid_unit(geometry)[0] / 2
        if dt_used != dt_max:
            notes.append(f"time step {'nudged from ' + format(requested, '.6g') + ' s to' if requested else 'set to'} "
                         f"{dt_used:.6g} s so that every wheelset's offset is a whole number of track samples "
                         f"({', '.join(map(str, input_rows))})")
    s = m.samples_per_step
    dx = speed * dt_used / s

    if warm_up is None:
        if sigma_min <= 0 and contact.is_linear:
            raise InputError("no default warm-up at an unstable speed; give --warm-up explicitly")
        if sigma_min <= 0:
            warm_up = NONLINEAR_WARM_UP_S
            notes.append(f"warm-up {warm_up:g} s (the linear model is unstable here: no decay rate to derive it "
                         "from; give --warm-up to change it)")
        else:
            factor = 2.0 if (track_method == "spectral" and contact.is_linear) else 7.0
            warm_up = factor / sigma_min
            notes.append(f"warm-up {warm_up:.3g} s = {factor:g} / sigma_min (slowest decay rate "
                         f"{sigma_min:.4g} 1/s" + (")" if contact.is_linear else " of the linear model)"))
    n_warm = int(math.ceil(warm_up / dt_used - 1e-9))
    n_record = int(math.ceil(duration / dt_used - 1e-9))
    if n_record < 1:  # (1e-12 s: no recorded step, NaN statistics)
        raise InputError(f"duration {duration!r} s records no step of {dt_used:.6g} s; give at least one step")
    # Before the track is planned: its grid (and the coarse-factor search) grows with the steps.
    resources.check_work(realisations, n_warm + n_record, allow_large=allow_large)

    lam_band = (float(wavelength_band_m[0]), float(wavelength_band_m[1]))
    if not (0 < lam_band[0] < lam_band[1]):
        raise InputError(f"wavelength band {wavelength_band_m!r} m must satisfy 0 < lambda_min < lambda_max")
    spectral = None
    if track_method == "spectral":
        # The track carries only the statistics band (see the module docstring).
        f_lo, f_hi = effective_band(speed, band, lam_band)
        lam_eff = (speed / f_hi, speed / f_lo if f_lo > 0 else lam_band[1])
        length = speed * dt_used * (n_warm + n_record) + span + dx
        # (a vehicle's grid unit is a float quotient: 1e-12 covers its rounding, so the period is >= both)
        period = period_m or default_period(max(length, lam_eff[1]) * (1.0 if vehicle is None else 1 + 1e-12),
                                            half_unit)
        spectral = SpectralTrack(psd, period, lam_eff, amplitudes)
        spectral.samples(dx)  # the grid must divide the period
        if spectral.samples(dx) < s * (n_warm + n_record) + 1 + n_a:
            raise InputError(f"track period {period:g} m is shorter than the run's {length:.6g} m")
        k_lo, k_hi = spectral.k_range
        # Synthesised on a grid coarse_factor times coarser, interpolated chunk by chunk (memory flat in
        # the duration); docs/architecture.md, "Track".
        coarse = coarse_factor(spectral.samples(dx), k_hi) if coarse_track else 1
        dW = 2 * math.pi / period
        eff = (speed * (k_lo - 0.5) * dW / (2 * math.pi), speed * (k_hi + 0.5) * dW / (2 * math.pi))
        eff = (max(eff[0], 0.0), eff[1])
    else:
        eff = effective_band(speed, band, None)  # the filter carries every wavelength the grid can

    if track_method != "measured":
        _check_band_power(psd, speed, eff)
    track = TrackPlan(track_method, psd, spectral, measured if track_method == "measured" else None, amplitudes,
                      lam_band, coarse if spectral is not None else 1)
    from simulator.engine._kernels import LANES
    from simulator.engine.ensemble import BLOCK_REALISATIONS

    track_samples = spectral.samples(dx) // track.coarse_factor if spectral is not None else 0
    channels = len(outs) + (2 if vehicle is None else len(vehicle.inputs))  # the outputs and the wheelset inputs
    welch_bins = int(min(n_record, 2 ** 20))
    resources.check_memory(
        resources.run_memory_bytes(realisations, channels, -(-min(realisations, BLOCK_REALISATIONS) // LANES) * LANES,
                                   track_samples,
                                   welch_bins),
        f"the run ({realisations} realisations, {track_samples:.4g} track samples per realisation)",
        allow_large=allow_large)
    return RunPlan(
        params=params, speed=float(speed), outputs=outs, method=m.name, dt=dt_used, dt_requested=requested,
        n_a=n_a, n_warm=n_warm, n_record=n_record, realisations=realisations, seed=seed,
        band_hz=band, effective_band_hz=eff, track=track, critical_speed=float(vc), stability_limit=float(limit),
        sigma_min=sigma_min, allow_unstable=allow_unstable, notes=tuple(notes), scenario=scenario,
        contact=contact, welch_q=int(welch_decimation or 0), input_rows=tuple(input_rows),
    )


#: The largest r.m.s. track alignment [m] in a run's band that a run accepts: a track's is millimetres
#: (ORE B176 high: 0.68 mm in D1, 1.1 mm in D2); a metre is far beyond any flange clearance, and beyond the
#: largest table values the statistics' sums of squares (of fourth powers, for the standard errors) overflow.
MAX_TRACK_RMS_M = 1.0


def _check_band_power(psd, speed: float, band_hz) -> None:
    """Refuse, in one line, a spectrum with no power in the run's band (every output would be zero and
    every ratio NaN) or with more than :data:`MAX_TRACK_RMS_M` r.m.s. there."""
    W = (2 * math.pi * band_hz[0] / speed, 2 * math.pi * band_hz[1] / speed)
    var = float(psd.variance(*W))
    where = (f"the run's band {band_hz[0]:.4g}-{band_hz[1]:.4g} Hz (wavelengths "
             f"{speed / band_hz[1]:.4g}-{(speed / band_hz[0]) if band_hz[0] > 0 else math.inf:.4g} m at "
             f"{speed * 3.6:.6g} km/h)")
    if not var > 0:
        raise InputError(f"track spectrum {psd.name!r} has no power in {where}: every output would be zero; "
                         "give a spectrum with power there, or another band")
    if not math.sqrt(var) <= MAX_TRACK_RMS_M:
        raise InputError(f"track spectrum {psd.name!r} has an r.m.s. alignment of {math.sqrt(var):.3g} m in "
                         f"{where}; at most {MAX_TRACK_RMS_M:g} m is accepted (a track's is millimetres)")


class UnreadProfile:
    """The measured track of a scenario that may not open files (a run file's): the statistics of the run
    are known without the profile; anything that needs its samples is refused in one line."""

    def __init__(self, path: str):
        self.path = path

    def __getattr__(self, name: str):
        if name.startswith("__"):
            raise AttributeError(name)
        raise InputError(f"the measured profile {self.path!r} named in a file's scenario is not opened")


def plan_from_scenario(scenario, *, allow_unstable: bool = False, **changes) -> RunPlan:
    """:func:`plan_run` from a :class:`~simulator.scenario.Scenario` (``changes`` override it)."""
    sim = {
        "method": scenario["simulation.method"],
        "dt": scenario["simulation.dt_s"] or None,
        "duration": scenario["simulation.duration_s"],
        "warm_up": None if scenario["simulation.warm_up_s"] == "auto" else scenario["simulation.warm_up_s"],
        "realisations": scenario["simulation.realisations"],
        "seed": scenario["simulation.seed"],
        "band_hz": tuple(scenario["simulation.band_hz"]),
        "track_method": "measured" if scenario["track.psd"] == "measured" else scenario["track.method"],
        "wavelength_band_m": (scenario["track.wavelength_min_m"], scenario["track.wavelength_max_m"]),
        "amplitudes": scenario["track.amplitudes"],
        "outputs": scenario["simulation.outputs"] if scenario.vehicle_name == "y32-bogie" else scenario.outputs,
        "contact": scenario.contact,
        "allow_large": scenario["simulation.allow_large"],
    }
    sim.update(changes)
    measured = None
    if sim["track_method"] == "measured":
        # A gap in the measurement must not hide the shortest wavelength the band
        # needs (V / f_high): at most a quarter of it.
        max_gap = scenario.speed_m_s / sim["band_hz"][1] / 4
        measured = scenario.measured_profile(max_gap_m=max_gap) if scenario.opens_files else \
            UnreadProfile(scenario["track.file"])
    return plan_run(scenario.vehicle_model, scenario.speed_m_s, scenario.psd(), measured=measured,
                    allow_unstable=allow_unstable, scenario=scenario, **sim)
