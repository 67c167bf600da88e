import dataclasses
import math

import numpy as np
import pytest

from simulator import InputError, Y32
from simulator.engine import integrators
from simulator.engine.plan import plan_from_scenario, plan_run
from simulator.engine.ensemble import (Chunk, ensemble_statistics, run_ensemble,
                                steady_state)
from simulator.track.psd import get_psd
from simulator.scenario import load_scenario

PSD = get_psd()
V200 = 200 / 3.6


def _plan(**kw):
    base = dict(method="rk4", duration=30.0, realisations=64, seed=11)
    base.update(kw)
    return plan_run(Y32, V200, PSD, **base)


class Recorder:
    """A consumer that keeps everything (tests only)."""

    wants_histories = True
    wants_states = True

    def __init__(self):
        self.chunks, self.blocks = [], []

    def start(self, plan):
        self.plan = plan

    def accept(self, chunk: Chunk):
        self.chunks.append(chunk)

    def end_block(self, block):
        self.blocks.append((block.realisations, block.mean_square.copy()))

    def finish(self):
        self.finished = True

    def history(self, field):
        by_block = {}
        for c in self.chunks:
            by_block.setdefault(c.realisations.start, []).append(getattr(c, field))
        return np.concatenate([np.concatenate(v, axis=-1) for _, v in sorted(by_block.items())], axis=0)


@pytest.mark.parametrize("method", ["rk4", "exact"])
def test_ensemble_mean_square_matches_frequency_domain(method):
    # Statistical test, fixed seed: the ensemble r.m.s. of each acceleration is
    # within 3 standard errors (t-quantile, 63 dof: 3.13) of the frequency-domain
    # value of eq. (18) over the same band (the discrete scheme's expectation
    # differs from eq. (18) by < 0.1 % by the step choice; checked too).
    plan = _plan(method=method)
    r = run_ensemble(plan)
    assert np.all(np.abs(r.expected / r.predicted - 1) < 1e-3)
    z = (r.rms - r.expected) / r.standard_error
    assert np.all(np.abs(z) < 3.13), z
    assert np.all(r.standard_error / r.rms < 0.01)  # the test has power: SE below 1 %


@pytest.mark.parametrize("fault", ["gain", "delay"])
def test_ensemble_check_fails_on_wrong_physics(monkeypatch, fault):
    # Feed the engine a wrong input gain (x 1.05) or the wheelset delay with the
    # wrong sign (front and rear inputs swapped: the rear wheelset leads); the
    # same comparison must then fail for at least one output.
    real = integrators.discretise

    def faulty(ss, dt, method):
        B = ss.B * 1.05 if fault == "gain" else ss.B[:, ::-1].copy()
        return real(dataclasses.replace(ss, B=B), dt, method)

    monkeypatch.setattr(integrators, "discretise", faulty)
    r = run_ensemble(_plan())
    z = (r.rms - r.expected) / r.standard_error
    assert np.max(np.abs(z)) > 3.13, z


def test_realisation_is_identical_whatever_n_threads_block():
    # Bit for bit: realisation 5 alone, inside 70 realisations, with 1 or 2 threads,
    # with blocks of 32 or 64 realisations and chunks of 1000 or 4096 steps.
    plan70 = _plan(realisations=70, duration=3.0)
    ref = run_ensemble(plan70, threads=1).mean_square
    for kw in (dict(threads=2), dict(block_realisations=32, chunk_steps=1000, threads=2)):
        np.testing.assert_array_equal(run_ensemble(plan70, **kw).mean_square, ref)
    rec_all, rec_one = Recorder(), Recorder()
    run_ensemble(plan70, [rec_all], block_realisations=64)
    one = run_ensemble(_plan(realisations=6, duration=3.0), [rec_one], block_realisations=1)
    np.testing.assert_array_equal(one.mean_square[5], ref[5])
    np.testing.assert_array_equal(rec_one.history("outputs")[5], rec_all.history("outputs")[5])


def test_streamed_inputs_have_the_exact_delay():
    # The rear wheelset sees exactly what the front one saw 2a/V earlier: n_a steps
    # for exact (1 sample per step), n_a / 2 steps for rk4 when n_a is even.
    for method in ("exact", "rk4"):
        rec = Recorder()
        plan = _plan(method=method, realisations=3, duration=2.0)
        run_ensemble(plan, [rec])
        front, rear = rec.history("eta_front"), rec.history("eta_rear")
        s = plan.samples_per_step
        assert plan.n_a * plan.dx == pytest.approx(2 * Y32.a, rel=1e-12)
        if plan.n_a % s == 0:
            lag = plan.n_a // s
            np.testing.assert_array_equal(rear[:, lag:], front[:, :-lag])
            assert lag * plan.dt == pytest.approx(2 * Y32.a / V200, rel=1e-12)


def test_histories_match_statistics_and_no_feedthrough():
    rec = Recorder()
    r = run_ensemble(_plan(realisations=4, duration=2.0), [rec])
    acc = rec.history("outputs")
    np.testing.assert_allclose((acc**2).mean(axis=-1), r.mean_square, rtol=1e-12)
    states = rec.history("states")
    assert states.shape[1] == 12 and states.shape[2] == acc.shape[2]
    # No feedthrough: the frame is not touched by the track, so D = 0 for its accelerations and each
    # recorded output is C x of the recorded state (to rounding: 1e-12 of the largest output).
    ss = _plan(realisations=4, duration=2.0).state_space
    assert np.all(ss.D == 0.0)
    np.testing.assert_allclose(np.einsum("ij,rjk->rik", ss.C, states), acc, rtol=0, atol=1e-12 * np.abs(acc).max())


def test_start_is_the_periodic_steady_state():
    # Started in the periodic steady state, the state after a warm-up T must equal
    # the steady-state formula for the track shifted by V T (the dynamics keep the
    # steady state), up to the step's discretisation error (0.1 % in PSD, so a few
    # 1e-4 in amplitude): 2e-3 of the largest component.
    from simulator.engine.ensemble import _steady_state_basis
    from simulator.track.synthesis import realisation_seeds

    plan = _plan(realisations=1, duration=0.1, warm_up=7.0)
    amps, phases = plan.track.spectral.components(realisation_seeds(plan.seed, 1)[0])
    rec = Recorder()
    run_ensemble(plan, [rec])
    x_T = rec.history("states")[0, :, 0]
    shift = np.exp(1j * plan.track.spectral.wavenumbers * V200 * plan.warm_up)
    expected = (_steady_state_basis(plan) @ (amps * np.exp(1j * phases) * shift)).real
    np.testing.assert_allclose(x_T, expected, atol=2e-3 * np.abs(expected).max())
    assert np.abs(steady_state(plan, amps, phases)).max() > 0


def test_filter_track_uses_welch_band_statistics():
    # The ARMA track is not band-limited: the band mean square comes from each
    # realisation's Welch estimate, against the window-smoothed expectation.
    plan = _plan(realisations=32, duration=60.0, track_method="filter")
    assert "Welch" in plan.statistics_filter
    r = run_ensemble(plan)
    z = (r.rms - r.expected) / r.standard_error
    assert np.all(np.abs(z) < 3.2), z
    # The expectation (Welch band integral of the discrete scheme) against eq. (18): the step rule
    # bounds the scheme's PSD error by 1e-3, so 5e-4 in r.m.s.; the Hann window's leakage into and
    # out of the band is second order in the bin width (0.125 Hz against the 0.4 Hz wide peak) and
    # is inside what remains: measured 1.9e-5, 6.4e-5, 8.6e-5 (centre, front, rear). It was 2 %.
    assert np.all(np.abs(r.expected / r.predicted - 1) < 5e-4)


def test_unstable_speed_refused_unless_asked():
    with pytest.raises(InputError, match="critical speed 258"):
        plan_run(Y32, 265 / 3.6, PSD)
    plan = plan_run(Y32, 265 / 3.6, PSD, allow_unstable=True, warm_up=0.0, duration=20.0, realisations=4)
    r = run_ensemble(plan)
    assert np.all(np.isfinite(r.growth_stop_time))  # every realisation left the flange clearance
    assert np.all(np.isnan(r.mean_square))


@pytest.mark.parametrize("kw, fragment", [
    (dict(realisations=0), "realisations"),
    (dict(duration=0.0), "duration"),
    (dict(warm_up=-1.0), "warm-up"),
    (dict(dt=0.0), "time step"),
    (dict(dt=-1e-3), "time step"),
    (dict(dt=0.01), "stability limit 0.0067"),
    (dict(method="euler"), "method"),
])
def test_bad_input(kw, fragment):
    with pytest.raises(InputError, match=fragment):
        _plan(**kw)


def test_default_step_and_report():
    # Issue: roughly 1 ms for rk4 and 0.5 ms for exact at 200 km/h (0.1 % PSD error at 20 Hz).
    rk4, exact = _plan(), _plan(method="exact")
    assert 0.5e-3 < rk4.dt < 2e-3 and 0.3e-3 < exact.dt < 1e-3
    assert rk4.dt < 0.5 * rk4.stability_limit


def test_ensemble_statistics_closed_form():
    ms = np.array([[1.0, 4.0, 9.0], [3.0, 4.0, 7.0]])
    rms, se = ensemble_statistics(ms)
    np.testing.assert_allclose(rms, np.sqrt([2.0, 4.0, 8.0]))
    # SE(mean) = std / sqrt(n) = sqrt(2)/sqrt(2) = 1 for columns 0 and 2; delta method / (2 rms)
    np.testing.assert_allclose(se, [1 / (2 * math.sqrt(2)), 0.0, 1 / (2 * math.sqrt(8))])


def test_scenario_plan():
    plan = plan_from_scenario(load_scenario())
    assert plan.speed == pytest.approx(V200) and plan.realisations == 64 and plan.method == "rk4"
