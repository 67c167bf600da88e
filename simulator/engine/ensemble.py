"""Time-domain ensembles: orchestration over blocks of realisations, streaming, statistics.

A run is planned once (:mod:`simulator.engine.plan`), then executed block by
block of realisations (:func:`run_ensemble`). For each block the track profiles
are synthesised from the realisations' child seeds, the model
(:func:`simulator.engine.models.build_model`) advances all lanes through the
warm-up and then through the recorded duration in time chunks, and every chunk
is handed to the consumers. Memory holds one block's track and one chunk of
outputs, whatever the number of realisations.

Consumers
---------
A consumer receives every recorded :class:`Chunk` and every finished
:class:`Block`. Two roles, told apart by what they offer (no list order to
remember): *accumulators* (a ``checkpoint()`` method: the Welch estimate, ...)
reduce the chunks to statistics and end each block first; their checkpoints
(the state a resumed run restores) are put into the :class:`Block` that the
*sinks* (the run-file writer, ...) then receive. In a growth run (``allow_unstable``) a
realisation that left the bound is NaN from its stop step on in every chunk, or the consumer's
``stopped_fill`` if it has one (the Welch accumulator's is 0: a stopped realisation adds nothing).

One finish
----------
:func:`finish_ensemble` turns per-realisation mean squares into an
:class:`EnsembleResult` (ensemble r.m.s., standard errors, predictions,
validity warnings). In-process runs, distributed runs and resumed runs all end
through it, so their numbers agree bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Callable, Iterable, Protocol

import numpy as np

from simulator.engine.plan import RunPlan
from simulator import interrupts
from simulator.errors import InputError

#: Default flange clearance for the validity warning [m] (UIC wheel on UIC 60 rail,
#: nominal 1435 mm gauge: about +-7.5 mm of lateral play before flange contact).
FLANGE_CLEARANCE_M = 0.0075
#: Default wheel-rail friction coefficient for the adhesion-limit warning [-] (dry rail).
FRICTION_COEFFICIENT = 0.3
#: Realisations per block handed to the kernels (two lane blocks per core on 2 cores).
BLOCK_REALISATIONS = 128
#: Lane groups of the first block: 2 lets a 2-core machine run the default 64 realisations
#: (one block of 64) on both cores.
FIRST_BLOCK_LANE_GROUPS = 2
#: Steps per streamed chunk.
CHUNK_STEPS = 4096

#: The frame's output points, in the order of the three default outputs.
CHANNELS = ("centre", "front", "rear")
#: The two inputs recorded with the outputs.
INPUTS = ("eta_front", "eta_rear")


# --------------------------------------------------------------------------- streaming


@dataclasses.dataclass(frozen=True)
class KernelView:
    """A chunk in the kernels' own layout (time first, lanes contiguous), valid during ``accept`` only.

    y (n_k, n_y, L) the outputs or None; rows (s n_k + 1 + n_a, L) the track rows of the chunk
    (the rear wheelset reads row s k, the front one s k + n_a); states (n_k, 12, L) or None;
    lanes 0 .. n_r - 1 are the block's realisations (the rest padding).
    """

    y: np.ndarray | None
    rows: np.ndarray
    s: int
    n_a: int
    n_r: int
    states: np.ndarray | None = None
    #: A vehicle's inputs (``eta_<wheelset>``) and their row offsets; empty: the paper's front (n_a) and rear (0).
    inputs: tuple = ()
    offsets: tuple = ()

    @property
    def n_k(self) -> int:
        return (self.rows.shape[0] - 1 - self.n_a) // self.s

    def eta(self, wheelset: str) -> np.ndarray:
        """(n_k, n_r) the alignment a wheelset saw (a strided view): ``front``/``rear`` (``eta_front``, ...)
        or a vehicle's input name."""
        name = wheelset if wheelset.startswith("eta_") else "eta_" + wheelset
        if self.inputs:
            start = self.offsets[self.inputs.index(name)]
        else:
            start = self.n_a if name == "eta_front" else 0
        return self.rows[start:start + self.s * self.n_k:self.s, :self.n_r]


class Chunk:
    """One time chunk of recorded output for a block of realisations.

    Attributes
    ----------
    realisations : range
        Global realisation indices of the rows.
    step0 : int
        Index of the first recorded step of the chunk (time = step0 * dt).
    outputs : ndarray (n_r, n_y, n_k) or None
        The plan's outputs (``plan.outputs``, in that order), unfiltered.
    eta_front, eta_rear : ndarray (n_r, n_k) or None
        The alignment each wheelset saw [m].
    states : ndarray (n_r, 12, n_k) or None
        x = [q, q'] when kept.
    kernel : KernelView or None
        The same data in the kernels' layout. A chunk from the engine holds only this and
        forms the attributes above on first use (a copy each): consumers that can read the
        kernels' layout avoid the copies.
    """

    def __init__(self, realisations, step0, outputs=None, eta_front=None, eta_rear=None, states=None, *,
                 kernel: KernelView | None = None, inputs: dict | None = None):
        self.realisations, self.step0, self.kernel = realisations, step0, kernel
        self._outputs, self._eta_front, self._eta_rear, self._states = outputs, eta_front, eta_rear, states
        self._inputs = dict(inputs or {})  # a vehicle's inputs by name (n_r, n_k)

    @property
    def outputs(self):
        if self._outputs is None and self.kernel is not None and self.kernel.y is not None:
            k = self.kernel
            self._outputs = np.ascontiguousarray(k.y[:, :, :k.n_r].transpose(2, 1, 0))
        return self._outputs

    @property
    def eta_front(self):
        if self._eta_front is None and self.kernel is not None and self.kernel.y is not None:
            self._eta_front = np.ascontiguousarray(self.kernel.eta("front").T)
        return self._eta_front

    @property
    def eta_rear(self):
        if self._eta_rear is None and self.kernel is not None and self.kernel.y is not None:
            self._eta_rear = np.ascontiguousarray(self.kernel.eta("rear").T)
        return self._eta_rear

    def inputs_array(self, names) -> np.ndarray:
        """(n_r, n_wheelsets, n_k): the inputs ``names`` (``plan.input_names``) as one array [m]."""
        return np.stack([np.asarray(self.input(n)) for n in names], axis=1)

    def input(self, name: str) -> np.ndarray:
        """(n_r, n_k) the alignment under the wheelset of input ``name`` (``eta_front``, ``eta_3``) [m]."""
        if name == "eta_front":
            return self.eta_front
        if name == "eta_rear":
            return self.eta_rear
        cache = self._inputs
        if name not in cache and self.kernel is not None and self.kernel.y is not None:
            cache[name] = np.ascontiguousarray(self.kernel.eta(name).T)
        return cache.get(name)

    @property
    def states(self):
        if self._states is None and self.kernel is not None and self.kernel.states is not None:
            k = self.kernel
            self._states = np.ascontiguousarray(k.states[:, :, :k.n_r].transpose(2, 1, 0))
        return self._states


def _stopped_chunk(realisations, j, m, y_out, rows, s, n_a, n_r, states, stop_step, fill=np.nan,
                   inputs=None) -> "Chunk":
    """A growth run's chunk with explicit arrays, ``fill`` from each stopped realisation's stop step on.

    ``inputs``: a vehicle's ``(names, row offsets)`` (None: the paper's bogie, front at n_a, rear at 0)."""
    outputs = np.ascontiguousarray(y_out[:m, :, :n_r].transpose(2, 1, 0)) if y_out is not None else None
    names, offsets = inputs if inputs is not None else (("eta_front", "eta_rear"), (n_a, 0))
    eta = {name: np.ascontiguousarray(rows[o:o + s * m:s, :n_r].T) for name, o in zip(names, offsets)}
    st = np.ascontiguousarray(states[:m, :, :n_r].transpose(2, 1, 0)) if states is not None else None
    for lane in np.nonzero(stop_step >= 0)[0]:
        k0 = max(0, int(stop_step[lane]) - j)
        for a in (outputs, st):
            if a is not None:
                a[lane, :, k0:] = fill
        for a in eta.values():
            a[lane, k0:] = fill
    if inputs is None:
        return Chunk(realisations, j, outputs, eta["eta_front"], eta["eta_rear"], st)
    return Chunk(realisations, j, outputs, states=st, inputs=eta)


def _track_displacements(plan, st, rows, n_r: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """|y - eta| and |y'/V - psi| of every wheelset over a chunk's states (m, n_wheelsets, n_r)."""
    s = plan.samples_per_step
    model = plan.vehicle_model
    n_q = plan.n_states // 2 if model is None else model.n_q  # (the paper's bogie has no internal states)
    wheelsets = plan.wheelset_coordinates
    y = np.stack([st[:, iy, :n_r] - rows[o:o + s * m:s, :n_r] for (iy, _), o in zip(wheelsets, plan.input_offsets)],
                 axis=1)
    c = np.stack([st[:, n_q + iy, :n_r] / plan.speed - st[:, ip, :n_r] for iy, ip in wheelsets], axis=1)
    return np.abs(y), np.abs(c)


@dataclasses.dataclass
class Block:
    """A finished block of realisations, as the consumers receive it.

    Attributes
    ----------
    realisations : range
    mean_square : ndarray (n_r, n_y)
        Per-realisation band mean square of every output (NaN for a
        realisation that stopped).
    stop_time : ndarray (n_r,) or None
        Growth runs: when each realisation left the bound [s], from the end of the warm-up (the
        time of its first NaN sample; NaN: never).
    checkpoints : dict
        Accumulator name -> its resumable state after this block.
    maxima : tuple of float or None
        This block's largest wheelset lateral displacement relative to the track [m] and largest
        creepage: a writer keeps the largest over its blocks, so that a resumed run's validity
        maxima cover every realisation (issue 28), not only the resumed ones.
    """

    realisations: range
    mean_square: np.ndarray
    stop_time: np.ndarray | None = None
    checkpoints: dict = dataclasses.field(default_factory=dict)
    maxima: tuple[float, float] | None = None


class Consumer(Protocol):
    """What the engine streams into (accumulators, the HDF5 writer, ...)."""

    wants_histories: bool
    wants_states: bool

    def start(self, plan: RunPlan) -> None: ...

    def accept(self, chunk: Chunk) -> None: ...

    def end_block(self, block: Block) -> None: ...

    def finish(self) -> None: ...


def is_accumulator(consumer) -> bool:
    """True for a consumer that reduces chunks to statistics (it offers ``checkpoint()``)."""
    return callable(getattr(consumer, "checkpoint", None))


# --------------------------------------------------------------------------- results


@dataclasses.dataclass
class EnsembleResult:
    """Statistics of an ensemble run.

    Attributes
    ----------
    plan : RunPlan
        The settings actually used.
    mean_square : ndarray (n_r, n_y)
        Per-realisation band mean square of every output [unit^2].
    rms : ndarray (n_y,)
        Ensemble r.m.s., sqrt of the ensemble-mean mean square [unit].
    standard_error : ndarray (n_y,)
        Monte-Carlo standard error of ``rms`` from the spread between realisations
        (delta method: SE(mean square) / (2 rms)).
    predicted : ndarray (n_y,)
        Frequency-domain r.m.s. (eq. 18 for the accelerations) over the same band.
    expected : ndarray (n_y,)
        The exact expectation of ``rms`` for this discretised run (discrete-scheme
        response, the track's harmonics), which ``predicted`` approximates to
        within the step's 0.1 % PSD error.
    timings : dict
        Wall times [s] of the phases.
    warnings : list of str
        Validity warnings (flange clearance, adhesion limit).
    completed : int
        Realisations finished (all unless interrupted).
    max_wheelset_displacement : float
        Largest ``|y_i - eta_i|`` over the realisations whose states were kept (the
        first block, or all with --store all / --allow-unstable) [m].
    max_creepage : float
        Largest lateral creepage over the same realisations [-].
    growth_stop_time : ndarray (n_r,) or None
        Growth runs: when each realisation stopped [s].
    """

    plan: RunPlan
    mean_square: np.ndarray
    rms: np.ndarray
    standard_error: np.ndarray
    predicted: np.ndarray
    expected: np.ndarray
    timings: dict
    warnings: list
    completed: int
    max_wheelset_displacement: float = math.nan
    max_creepage: float = math.nan
    growth_stop_time: np.ndarray | None = None
    #: Accumulator name -> its summary for the JSON and the table (e.g. the hunting detection).
    summaries: dict = dataclasses.field(default_factory=dict)

    @property
    def outputs(self) -> tuple:
        return self.plan.outputs

    def as_dict(self) -> dict:
        """The JSON shape of ``bogie simulate --json``."""
        from simulator.track.quality import quality_report

        p = self.plan
        names = p.output_names
        if p.linear:
            stats = {o.name: {"unit": o.unit, "rms": {
                "simulated": float(self.rms[i]), "standard_error": float(self.standard_error[i]),
                "predicted": float(self.predicted[i]), "expected": float(self.expected[i])}}
                for i, o in enumerate(p.outputs)}
        else:  # the linear model's value is a reference beside the nonlinear result, never a validation
            stats = {o.name: {"unit": o.unit, "rms": {
                "simulated": float(self.rms[i]), "standard_error": float(self.standard_error[i]),
                "predicted": None, "expected": None, "linear_reference": _finite_or_none(self.predicted[i])}}
                for i, o in enumerate(p.outputs)}
        acc = {pt: stats[f"frame_acceleration_{pt}"]["rms"] for pt in CHANNELS
               if f"frame_acceleration_{pt}" in stats}
        if getattr(p, "vehicle_model", None) is not None:  # a vehicle's accelerations by their names
            acc = {o.name: stats[o.name]["rms"] for o in p.outputs if o.unit == "m/s^2"}
        return {
            "speed_m_s": p.speed, "speed_km_h": p.speed * 3.6, "dt_s": p.dt, "method": p.method,
            "convention": p.psd.convention, "psd": p.psd.name, "level": p.psd.level,
            "track_method": p.track_method, "realisations": int(self.completed),
            "duration_s": p.duration, "warm_up_s": p.warm_up, "seed": p.seed,
            "band_hz": list(p.effective_band_hz), "requested_band_hz": list(p.band_hz),
            "statistics_filter": p.statistics_filter,
            **quality_report(p.psd),
            "rms_acceleration_m_s2": acc,
            "outputs": stats,
            "output_names": list(names),
            "critical_speed_m_s": p.critical_speed,
            "stability_limit_s": p.stability_limit if math.isfinite(p.stability_limit) else None,
            "max_wheelset_lateral_displacement_m": _finite_or_none(self.max_wheelset_displacement),
            "max_creepage": _finite_or_none(self.max_creepage),
            **({} if self.growth_stop_time is None else
               {"stop_time_s": [_finite_or_none(float(v)) for v in self.growth_stop_time]}),
            **({} if getattr(p, "vehicle_model", None) is None else {"vehicle": p.vehicle_model.vehicle.name,
                                                   "inputs": list(p.input_names)}),
            "notes": list(p.notes), "warnings": list(self.warnings),
            **({} if p.linear else {"model": "nonlinear contact", "contact": p.contact.as_dict(),
                                    **self.summaries}),
            "timings_s": self.timings,
        }


def _finite_or_none(v: float):
    return float(v) if v == v and math.isfinite(v) else None


def ensemble_statistics(mean_square: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ensemble r.m.s. and its standard error from per-realisation mean squares (n_r, n_y).

    Sums run in realisation order (reproducible). With one realisation the
    standard error is NaN.
    """
    ms = np.asarray(mean_square, dtype=float)
    n = ms.shape[0]
    mean = ms.sum(axis=0) / n
    rms = np.sqrt(mean)
    if n < 2:
        return rms, np.full(rms.shape, np.nan)
    se_ms = np.sqrt(((ms - mean) ** 2).sum(axis=0) / (n - 1) / n)
    return rms, se_ms / (2 * rms)


# --------------------------------------------------------------------------- expectation


def input_geometry(plan):
    """The inputs' geometry (``plan.input_geometry``; the half wheelbase of a plan-like object naming none)."""
    return plan.input_geometry if hasattr(plan, "input_geometry") else plan.params.a


def predicted_rms(plan: RunPlan) -> np.ndarray:
    """Frequency-domain r.m.s. (n_y,) of the plan's outputs over its effective band (eq. 18)."""
    from simulator.model.frequency_response import output_rms

    p = plan.linear_params if hasattr(plan, "linear_params") else plan.params
    return output_rms(p, plan.speed, plan.psd, plan.effective_band_hz, outputs=plan.outputs).rms


def expected_mean_square(plan: RunPlan) -> np.ndarray:
    """Exact expected band mean square (n_y,) of this discretised run [unit^2].

    Spectral track: sum over its harmonics of E[A_k^2] / 2 ``|H_d(f_k)|^2``, with
    H_d the output response of the discrete scheme (RK4 or first-order hold)
    to the two delayed inputs; a track synthesised on a coarse grid and interpolated
    (the default) adds, per harmonic, the interpolator's gain and its images (3e-6
    below the plain sum at 200 km/h). Other tracks (statistics from Welch band
    integrals): the band integral of the window-smoothed discrete-scheme PSD
    over the same Welch bins, for the track's spectrum (a measured track: the
    spectrum, level and convention the scenario names).
    """
    from simulator.engine.integrators import discrete_response

    ss = plan.state_space
    spec = plan.track.spectral
    if spec is not None:
        W = spec.wavenumbers
        power = 0.5 * spec.base_amplitudes**2  # E[A^2]/2 for both amplitude options
        interp = plan.track.interpolator
        if interp is None:
            f = plan.speed * W / (2 * math.pi)
            Hd = discrete_response(ss, plan.dt, plan.method, f, input_geometry(plan))
            return power @ np.abs(Hd) ** 2
        # Interpolated track: each harmonic nu_k arrives as nu_k + j / dx_c with amplitude
        # G(nu_k dx_c + j) (simulator.track.interpolation): the track itself (j = 0) and its images.
        from simulator.track.interpolation import IMAGES

        dx_c = plan.dx * plan.track.coarse_factor
        phi = W / (2 * math.pi) * dx_c
        total = np.zeros(len(plan.outputs))
        for j in range(-IMAGES, IMAGES + 1):
            g = interp.gain(phi + j)
            f = plan.speed * np.abs(phi + j) / dx_c
            Hd = discrete_response(ss, plan.dt, plan.method, f, input_geometry(plan))
            total += (power * g**2) @ np.abs(Hd) ** 2
        return total
    # Welch band integral of the discrete-scheme PSD through the decimating FIR, window-smoothed.
    from simulator.signals.decimation import StreamingFIRDecimator
    from simulator.signals.spectra import decimated_reference, window_smoothed

    q, nperseg = plan.welch_decimation, plan.welch_nperseg
    fs = 1.0 / plan.dt
    fs_w = fs / q
    lo, hi = plan.effective_band_hz
    freqs = np.fft.rfftfreq(nperseg, 1.0 / fs_w)
    sel = (freqs >= lo) & (freqs <= hi)
    psd = plan.psd
    fir = StreamingFIRDecimator(q)

    def reference(f):
        Hd = discrete_response(ss, plan.dt, plan.method, f, input_geometry(plan))
        return psd.one_sided_per_hz(f, plan.speed)[:, None] * np.abs(Hd) ** 2

    ref = decimated_reference(reference, fs, q, lambda f: fir.power_gain(f, fs))
    idx = np.nonzero(sel)[0]
    total = np.zeros(len(plan.outputs))
    for part in np.array_split(idx, max(1, idx.size // 64)):  # bounded memory
        total += window_smoothed(ref, freqs[part], fs_w, nperseg).sum(axis=0)
    return total * (fs_w / nperseg)


def finish_ensemble(plan: RunPlan, mean_square: np.ndarray, completed: int, *, max_y: float = math.nan,
                    max_creep: float = math.nan, stop_time=None, timings: dict | None = None,
                    warnings: Iterable[str] = (), flange_clearance: float = FLANGE_CLEARANCE_M,
                    friction: float = FRICTION_COEFFICIENT) -> EnsembleResult:
    """The :class:`EnsembleResult` of per-realisation mean squares: the one finish of every run.

    Statistics over the finite rows (a realisation that stopped is NaN),
    predictions when the speed is stable, the validity warnings of the kept
    states' maxima, then any ``warnings`` given (a distributed run's re-runs).

    Parameters
    ----------
    mean_square : ndarray (n_r, n_y)
        Rows 0 .. completed - 1 of the ensemble.
    """
    t0 = time.perf_counter()
    ms = np.asarray(mean_square, dtype=float)
    n_y = len(plan.outputs)
    finite = ms[np.all(np.isfinite(ms), axis=1)]
    rms, se = ensemble_statistics(finite) if finite.size else (np.full(n_y, np.nan), np.full(n_y, np.nan))
    if plan.stationary:
        # For a nonlinear contact this is the linear model's value: a reference, not an expectation.
        predicted = predicted_rms(plan)
        expected = np.sqrt(expected_mean_square(plan)) if plan.linear else np.full(n_y, np.nan)
    else:
        predicted = expected = np.full(n_y, np.nan)
    all_warnings = validity_warnings(plan, max_y, max_creep, flange_clearance, friction) + list(warnings)
    timings = dict(timings or {})
    timings["prediction"] = time.perf_counter() - t0
    timings["total"] = timings.get("total", 0.0) + timings["prediction"]
    return EnsembleResult(plan, ms, rms, se, predicted, expected, timings, all_warnings, int(completed),
                          max_y, max_creep, stop_time)


def steady_state(plan: RunPlan, amps: np.ndarray, phases: np.ndarray) -> np.ndarray:
    """Initial state (12,) of one spectral realisation in its periodic steady state.

    eta(x) = sum A_k cos(Omega_k x + phi_k); at t = 0 the rear wheelset is at
    x = 0 and the front one at 2a, so x(0) = Re sum_k A_k e^{i phi_k} X_k with
    X_k = (i w_k I - A)^-1 B [e^{i Omega_k 2a}, 1]^T (continuous response).
    """
    # einsum without BLAS: a threaded BLAS product may sum in another order from
    # run to run, and realisation k must be the same bits everywhere.
    return np.einsum("ik,k->i", _steady_state_basis(plan), amps * np.exp(1j * phases), optimize=False).real


_BASIS_CACHE: dict = {}


def _steady_state_basis(plan: RunPlan) -> np.ndarray:
    spec = plan.track.spectral
    key = (plan.params, plan.speed, spec.period_m, spec.k_range)
    basis = _BASIS_CACHE.get(key)
    if basis is None:
        ss = plan.state_space
        W = spec.wavenumbers
        w = plan.speed * W
        if getattr(plan, "vehicle_model", None) is None:
            u = np.stack([np.exp(1j * W * 2 * plan.params.a), np.ones_like(W)], axis=-1)
        else:  # wheelset k at profile position x_k - x_min (row input_rows[k] at t = 0)
            x = plan.vehicle_model.input_offsets_m
            u = np.exp(1j * W[:, None] * (x - x.min()))
        rhs = (u @ ss.B.T)[..., None]
        n = ss.A.shape[0]
        basis = np.empty((n, W.size), dtype=complex)
        for k0 in range(0, W.size, 4096):  # bounded memory; each frequency is its own solve
            interrupts.check()
            sl = slice(k0, k0 + 4096)
            Z = 1j * w[sl, None, None] * np.eye(n) - ss.A
            basis[:, sl] = np.linalg.solve(Z, rhs[sl])[..., 0].T  # (n, K)
        _BASIS_CACHE.clear()
        _BASIS_CACHE[key] = basis
    return basis


# --------------------------------------------------------------------------- the run


def _block_tracks(plan: RunPlan, seeds, lanes: int):
    """The block's track source (:mod:`simulator.engine.track_source`) and initial states (12, lanes);
    lanes beyond len(seeds) are padding (zero track, zero state)."""
    from simulator.engine.track_source import block_source

    x0 = np.zeros((getattr(plan, "n_states", 12), lanes))
    on_components = None
    if plan.track.spectral is not None and plan.starts_in_steady_state:
        gain = _interpolation_gain(plan)

        def on_components(j, amps, phases):
            x0[:, j] = steady_state(plan, amps * gain, phases)

    elif plan.track.spectral is not None:
        def on_components(j, amps, phases):  # not needed: not kept
            pass

    return block_source(plan, seeds, lanes, on_components), x0


def _interpolation_gain(plan: RunPlan) -> np.ndarray:
    """The gain G(nu_k dx_c) of each synthesised harmonic through the track's interpolation (1 without)."""
    spec = plan.track.spectral
    interp = plan.track.interpolator
    if interp is None:
        return np.ones(spec.wavenumbers.size)
    dx_c = plan.dx * plan.track.coarse_factor
    return interp.gain(spec.wavenumbers / (2 * math.pi) * dx_c)


def validity_warnings(plan: RunPlan, max_y: float, max_creep: float,
                      flange_clearance: float = FLANGE_CLEARANCE_M, friction: float = FRICTION_COEFFICIENT) -> list:
    """Warnings when the linear model is stretched: flange contact, creep saturation.

    Parameters
    ----------
    max_y : float
        Largest wheelset lateral displacement relative to the track [m].
    max_creep : float
        Largest lateral creepage ``|y_i'/V - alpha_i|`` [-].
    flange_clearance : float
        [m]; friction : float, mu [-] (creep forces saturate beyond mu / kappa).
    """
    warnings = []
    contact = getattr(plan, "contact", None)
    if contact is not None and contact.flange_contact:
        flange_clearance = math.inf  # modelled, not a stretch of the model
    if contact is not None and contact.creep_law != "linear":
        friction = math.inf  # creep saturation is modelled
    if max_y > flange_clearance:
        warnings.append(f"largest wheelset lateral displacement relative to the track {max_y * 1e3:.3g} mm "
                        f"exceeds the flange clearance {flange_clearance * 1e3:.3g} mm: flange contact, "
                        "the linear model is stretched")
    model = getattr(plan, "vehicle_model", None)
    limit = friction / (plan.params.kappa if model is None else max(w.kappa for w in model.vehicle.wheelsets))
    if math.isfinite(limit) and max_creep > limit:
        warnings.append(f"largest lateral creepage {max_creep:.3g} exceeds the adhesion limit mu/kappa = "
                        f"{limit:.3g} (mu = {friction:g}): creep forces would saturate")
    warnings += record_length_warnings(plan)
    return warnings


def record_length_warnings(plan: RunPlan) -> list[str]:
    """A record shorter than half a period of its band's lowest frequency (issue 28): each realisation
    then sees less than half a cycle of the band's slowest content, and its r.m.s. scatters between
    realisations far more than a longer record's."""
    f_lo = float(plan.effective_band_hz[0])
    duration = plan.n_record * plan.dt
    if not (f_lo > 0 and duration * f_lo < 0.5):
        return []
    return [f"the record ({duration:.3g} s) is shorter than half a period of the band's lowest frequency "
            f"{f_lo:.3g} Hz ({0.5 / f_lo:.3g} s): each realisation sees less than half a cycle of the band's "
            f"slowest content and its r.m.s. scatters widely; record at least {1 / f_lo:.3g} s"]


def run_ensemble(
    plan: RunPlan,
    consumers: Iterable[Consumer] = (),
    *,
    start: int = 0,
    stop: int | None = None,
    threads: int | None = None,
    block_realisations: int = BLOCK_REALISATIONS,
    chunk_steps: int = CHUNK_STEPS,
    progress: Callable[[int], None] | None = None,
    flange_clearance: float = FLANGE_CLEARANCE_M,
    friction: float = FRICTION_COEFFICIENT,
    stop_bound: float | None = None,
    interrupted: Callable[[], bool] | None = None,
) -> EnsembleResult:
    """Run the planned ensemble (realisations ``start`` .. ``stop`` - 1) and stream it to consumers.

    ``result.mean_square`` has a row for every realisation below ``stop``; rows
    before ``start`` are NaN (a resumed run fills them from its file), and the
    ensemble statistics use the rows that ran.

    Parameters
    ----------
    plan : RunPlan
    consumers : iterable of Consumer
        Receive every recorded chunk and every finished block (accumulators
        first, then the sinks; see the module docstring).
    start, stop : int
        Realisations to run (default all; ``--resume`` continues from the completed
        count; a distributed task runs one block).
    threads : int, optional
        numba threads (default: all cores).
    block_realisations, chunk_steps : int
        Memory/speed trade-offs; the results do not depend on them.
    progress : callable, optional
        Called with the number of realisations finished so far.
    flange_clearance : float
        Bound for the wheelset lateral displacement warning [m].
    friction : float
        mu for the adhesion-limit warning: creepages beyond mu / kappa saturate.
    interrupted : callable, optional
        Polled after every chunk; when it returns True the run raises
        KeyboardInterrupt there (between writes), so a signal handler need only
        set a flag (raising inside a handler can land in a garbage-collector
        callback, where Python swallows it).
    stop_bound : float, optional
        With ``plan.allow_unstable``: a realisation stops when a wheelset's lateral
        displacement relative to the track exceeds this bound [m] (default: the
        flange clearance); its statistics are then NaN and its stop time recorded.
    """
    from simulator.signals.spectra import WelchAccumulator
    from simulator.engine._kernels import LANES, validity_maxima
    from simulator.engine.models import build_model
    from simulator.track.synthesis import realisation_seeds

    consumers = list(consumers)
    band_welch = None
    if not plan.track.band_limited:
        # Not band-limited: the band statistics come from each realisation's Welch estimate.
        band_welch = WelchAccumulator.for_plan(plan, band=plan.effective_band_hz)
    engine_consumers = consumers + ([band_welch] if band_welch is not None else [])
    accumulators = [c for c in engine_consumers if is_accumulator(c)]
    sinks = [c for c in engine_consumers if not is_accumulator(c)]
    t0 = time.perf_counter()
    model = build_model(plan)
    s, n_a = plan.samples_per_step, plan.n_a
    N = plan.realisations
    n_y = len(plan.outputs)
    want_hist = any(c.wants_histories for c in engine_consumers)
    want_states_consumer = any(c.wants_states for c in engine_consumers)
    growth = plan.allow_unstable
    bound = flange_clearance if stop_bound is None else stop_bound
    for c in engine_consumers:
        c.start(plan)
    ms_all = np.full((N, n_y), np.nan)
    stop_time = np.full(N, np.nan) if growth else None
    t_track = t_engine = t_consume = 0.0
    max_y = 0.0
    max_creep = 0.0
    completed = start

    stop = N if stop is None else int(stop)
    if not 0 <= start <= stop <= N:
        raise InputError(f"realisations {start}..{stop} are outside 0..{N}")
    # The first block holds two lane groups, one for each core of a 2-core machine, so that
    # small ensembles (the default 64) run on both; results do not depend on the blocking.
    edges = [start]
    while edges[-1] < stop:
        size = FIRST_BLOCK_LANE_GROUPS * LANES if len(edges) == 1 else block_realisations
        edges.append(min(stop, edges[-1] + size))
    for r0, r1 in zip(edges[:-1], edges[1:]):
        n_r = r1 - r0
        lanes = -(-n_r // LANES) * LANES  # padded with silent lanes (zero track, zero state)
        block_y = block_creep = 0.0  # this block's validity maxima
        seeds = realisation_seeds(plan.seed, n_r, start=r0)
        if interrupted is not None and interrupted():  # before the block's track synthesis (seconds)
            raise KeyboardInterrupt
        ta = time.perf_counter()
        source, x = _block_tracks(plan, seeds, lanes)
        t_track += time.perf_counter() - ta
        # Warm-up: advance without recording.
        scratch = np.zeros((n_y, lanes))
        k = 0
        while k < plan.n_warm:
            m = min(chunk_steps, plan.n_warm - k)
            ta = time.perf_counter()
            rows = source.rows(s * k, s * m + 1 + n_a)
            tb = time.perf_counter()
            t_track += tb - ta
            model.advance(rows, n_a, x, m, sumsq=scratch, threads=threads)
            t_engine += time.perf_counter() - tb
            k += m
            if interrupted is not None and interrupted():  # the warm-up polls too (issue 28: SIGINT for 294 s)
                raise KeyboardInterrupt
        tb = time.perf_counter()
        sumsq = np.zeros((n_y, lanes))
        # The validity maxima accumulate in the kernels, for every block; a growth run keeps the
        # states (to stop each realisation where it leaves the bound), as do consumers asking for them.
        vmax = None if growth else np.zeros((2, lanes))
        keep_states = want_states_consumer or growth
        alive = np.ones(n_r, dtype=bool)
        stop_step = np.full(n_r, -1)  # growth: the recorded step at which each realisation left the bound
        t_engine += time.perf_counter() - tb
        out_buf = np.empty((chunk_steps, n_y, lanes)) if want_hist else None
        st_buf = np.empty((chunk_steps, getattr(plan, "n_states", 12), lanes)) if keep_states else None
        for j in range(0, plan.n_record, chunk_steps):
            m = min(chunk_steps, plan.n_record - j)
            k = plan.n_warm + j
            ta = time.perf_counter()
            rows = source.rows(s * k, s * m + 1 + n_a)
            y_out = out_buf[:m] if out_buf is not None else None
            st = st_buf[:m] if st_buf is not None else None
            tb = time.perf_counter()
            t_track += tb - ta
            model.advance(rows, n_a, x, m, out=y_out, states=st, sumsq=sumsq, vmax=vmax, threads=threads)
            t_engine += time.perf_counter() - tb
            tc = time.perf_counter()
            if growth:
                # Flange contact is about the wheelset's displacement relative to its rail.
                y, creep = _track_displacements(plan, st, rows, n_r, m)
                if alive.any() and plan.vehicle_model is None:  # the paper's bogie: its generated kernel
                    y_chunk, c_chunk = validity_maxima(st, rows, n_a, s, alive, 1.0 / plan.speed)
                    block_y, block_creep = max(block_y, y_chunk), max(block_creep, c_chunk)
                elif plan.vehicle_model is not None:
                    live = alive[None, None, :] & np.isfinite(y)
                    if live.any():
                        block_y = max(block_y, float(y[live].max()))
                        block_creep = max(block_creep, float(creep[live].max()))
                over = (y.max(axis=1) > bound) & alive[None, :]
                for lane in np.nonzero(over.any(axis=0))[0]:
                    step = int(np.argmax(over[:, lane]))
                    stop_time[r0 + lane] = (j + step) * plan.dt  # on the record's time axis
                    stop_step[lane] = j + step
                    alive[lane] = False
                    x[:, lane] = 0.0
                    source.silence(lane)
            if engine_consumers and growth and not alive.all():
                # Every history of a stopped realisation ends at the step that left the bound: NaN from
                # there on, inputs, outputs and states together (docs/file-format.md).
                args = (range(r0, r1), j, m, y_out if want_hist else None, rows, s, n_a, n_r,
                        st if want_states_consumer else None, stop_step)
                inputs = (plan.input_names, plan.input_offsets) if plan.vehicle_model is not None else None
                # A consumer may ask for another fill (``stopped_fill``: the Welch sums take zeros).
                chunks = {}
                for c in engine_consumers:
                    fill = float(getattr(c, "stopped_fill", math.nan))
                    key = "nan" if math.isnan(fill) else fill
                    if key not in chunks:
                        chunks[key] = _stopped_chunk(*args, fill=fill, inputs=inputs)
                    c.accept(chunks[key])
            elif engine_consumers:
                # the kernels' buffers, handed over as they are: each consumer takes the layout it needs
                chunk = Chunk(range(r0, r1), j, kernel=KernelView(
                    y_out if want_hist else None, rows[:s * m + 1 + n_a], s, n_a, n_r,
                    st if want_states_consumer else None,
                    *((plan.input_names, plan.input_offsets) if getattr(plan, "input_rows", ()) else ())))
                for c in engine_consumers:
                    c.accept(chunk)
            t_consume += time.perf_counter() - tc
            if interrupted is not None and interrupted():
                raise KeyboardInterrupt
        tc = time.perf_counter()
        if vmax is not None:
            block_y = max(block_y, float(vmax[0, :n_r].max()))
            block_creep = max(block_creep, float(vmax[1, :n_r].max()))
        max_y, max_creep = max(max_y, block_y), max(max_creep, block_creep)
        ms = (sumsq[:, :n_r] / plan.n_record).T
        block = Block(range(r0, r1), ms, stop_time[r0:r1] if growth else None, maxima=(block_y, block_creep))
        for c in accumulators:
            c.end_block(block)
            if c is not band_welch:
                block.checkpoints[c.name] = c.checkpoint()
        if band_welch is not None:
            block.mean_square = ms = np.array(band_welch.band_mean_square[-n_r:])[:, :n_y]
        if growth:
            ms[~alive] = np.nan
        ms_all[r0:r1] = ms
        for c in sinks:
            c.end_block(block)
        t_consume += time.perf_counter() - tc
        completed = r1
        if progress is not None:
            progress(completed)

    for c in engine_consumers:
        c.finish()
    timings = {"track": t_track, "engine": t_engine, "consumers": t_consume, "total": time.perf_counter() - t0}
    return finish_ensemble(plan, ms_all[:completed], completed, max_y=max_y, max_creep=max_creep,
                           stop_time=stop_time, timings=timings, flange_clearance=flange_clearance,
                           friction=friction)
