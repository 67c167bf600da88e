"""The named outputs: definitions, frequency-domain r.m.s., time-domain statistics, files and JSON.

Independent anchors: the frequency-domain r.m.s. of every output is checked
against the reference model of ``tests/reference_model.py`` (assembled from
axle-box elements and contact creepages, solved one frequency at a time)
integrated with scipy's adaptive quadrature; the time-domain outputs against
the same formulas evaluated on the simulated states; the ensemble statistics
against the prediction within standard errors.
"""

from __future__ import annotations

import contextlib
import io
import json
import math

import h5py
import numpy as np
import pytest

import reference_model as ref
from simulator import Y32, InputError
from simulator.engine.ensemble import Chunk, run_ensemble
from simulator.engine.plan import plan_run
from simulator.model.frequency_response import output_response, output_rms
from simulator.model.outputs import DEFAULT_OUTPUTS, OUTPUTS, resolve_outputs
from simulator.track.psd import get_psd

V = 200 / 3.6
#: A parameter set whose geometry hides nothing (b, e, a, r all different from 1 and from the Y32).
ODD = Y32.replace(b=1.31, e=0.81, a=1.42, r=0.47, gamma_e=0.16, k_x=23e6, k_y=5.5e6, c_y=17e3, m_b=4100.0)


def test_selection_names_and_order():
    assert [o.name for o in resolve_outputs(None)] == list(DEFAULT_OUTPUTS)
    assert resolve_outputs("all") == OUTPUTS and len(OUTPUTS) == 15
    # A quantity names both wheelsets; the result is in the fixed order of OUTPUTS.
    got = [o.name for o in resolve_outputs(["guiding_force", "frame_acceleration_rear"])]
    assert got == ["frame_acceleration_rear", "guiding_force_front", "guiding_force_rear"]
    with pytest.raises(InputError, match="did you mean guiding_force"):
        resolve_outputs("guidng_force")
    with pytest.raises(InputError, match="empty"):
        resolve_outputs("")
    units = {o.name: o.unit for o in OUTPUTS}
    assert units["guiding_force_rear"] == "N" and units["wheelset_yaw_front"] == "rad"
    assert units["lateral_creepage_front"] == "1" and units["frame_acceleration_centre"] == "m/s^2"


def _reference_rms(p, speed, psd, band, name):
    """sqrt of the band integral of |H_ref|^2 times the track PSD, by scipy.integrate.quad.

    The integrand is evaluated through the reference model (its own matrices, one
    solve per frequency) and the output formulas; quad is told where the modes are
    (sharp peaks) so that it resolves them.
    """
    from scipy.integrate import quad

    model = ref.bogie(p)
    modes = np.abs(model.eigenvalues(speed).imag) / (2 * math.pi)
    points = sorted(f for f in modes if band[0] < f < band[1])

    def integrand(f):
        q = model.frequency_response(speed, [f])
        h = ref.output_formulas(p, speed, [f], q)[name][0]
        return abs(h) ** 2 * float(psd.one_sided_per_hz(f, speed))

    val, err = quad(integrand, band[0], band[1], points=points, limit=1000, epsabs=0.0, epsrel=1e-11)
    return math.sqrt(val)


@pytest.mark.parametrize("p, speed_km_h", [(Y32, 200.0), (ODD, 150.0)])
def test_output_rms_against_the_reference_model(p, speed_km_h):
    # The package integrates with Gauss-Legendre on breakpoints clustered at the modes;
    # the reference with adaptive quad (epsrel 1e-11) on its own response: two quadratures
    # of two implementations. Both are converged far below 1e-7 (measured: at most 2e-10),
    # so 1e-7 flags any real difference in a definition or a sign.
    psd = get_psd("ore-alignment", "high", "one-sided")
    band = (0.2, 20.0)
    speed = speed_km_h / 3.6
    got = output_rms(p, speed, psd, band, outputs="all")
    for o, value in zip(got.outputs, got.rms):
        expect = _reference_rms(p, speed, psd, band, o.name)
        assert value == pytest.approx(expect, rel=1e-7), o.name


def test_output_response_equals_reference_formulas_and_newton():
    # Per frequency, rounding only (1e-9 relative of the largest entry: 6x6 solves of
    # condition < 1e6). Newton's law for a wheelset, m_0 y_i'' = primary + guiding
    # (eqs. 5, 7), ties three outputs together with no model code in between.
    f = np.linspace(0.1, 20.0, 199)
    resp = output_response(ODD, V, f, "all")
    q = ref.bogie(ODD).frequency_response(V, f)
    formulas = ref.output_formulas(ODD, V, f, q)
    for o in OUTPUTS:
        np.testing.assert_allclose(resp[o.name], formulas[o.name], rtol=1e-9,
                                   atol=1e-9 * np.max(np.abs(formulas[o.name])), err_msg=o.name)
    w = 2 * np.pi * f
    for loc, j in (("front", 2), ("rear", 4)):
        lhs = ODD.m_0 * (-(w**2)) * q[:, j]
        rhs = resp[f"primary_lateral_force_{loc}"] + resp[f"guiding_force_{loc}"]
        np.testing.assert_allclose(lhs, rhs, rtol=1e-9, atol=1e-9 * np.max(np.abs(lhs)))


class _Keep:
    wants_histories, wants_states = True, True

    def __init__(self):
        self.chunks = []

    def start(self, plan):
        pass

    def accept(self, chunk: Chunk):
        self.chunks.append(chunk)

    def end_block(self, block):
        pass

    def finish(self):
        pass


@pytest.mark.parametrize("method", ["rk4", "exact"])
def test_time_domain_outputs_are_the_formulas_of_the_states(method):
    # The kernels compute y = C x + D u; here the same quantities come from the
    # recorded states and inputs by the written formulas (docs/model.md, section 6).
    # Rounding only: 1e-12 of each output's largest value (sums of ~14 terms).
    plan = plan_run(ODD, V, get_psd(), method=method, duration=2.0, warm_up=1.0, realisations=3, seed=4,
                    outputs="all")
    keep = _Keep()
    run_ensemble(plan, [keep])
    ch = keep.chunks[0]
    x, y = ch.states, ch.outputs  # (n_r, 12, n_k), (n_r, 15, n_k)
    names = plan.output_names
    f2, ge_r = 2 * ODD.kappa * ODD.Q, ODD.gamma_e / ODD.r
    for loc, yi, ai, eta, s in (("front", 2, 3, ch.eta_front, 1.0), ("rear", 4, 5, ch.eta_rear, -1.0)):
        yd, ad = x[:, yi + 6], x[:, ai + 6]
        expect = {
            f"wheelset_track_displacement_{loc}": x[:, yi] - eta,
            f"wheelset_yaw_{loc}": x[:, ai],
            f"lateral_creepage_{loc}": yd / V - x[:, ai],
            f"longitudinal_creepage_{loc}": ODD.e * ad / V + ge_r * (x[:, yi] - eta),
            f"guiding_force_{loc}": -f2 * (yd / V - x[:, ai]),
            f"primary_lateral_force_{loc}": (-2 * ODD.k_y * (x[:, yi] - x[:, 0] - s * ODD.a * x[:, 1])
                                             - 2 * ODD.c_y * (yd - x[:, 6] - s * ODD.a * x[:, 7])),
        }
        for name, e in expect.items():
            got = y[:, names.index(name)]
            np.testing.assert_allclose(got, e, rtol=0, atol=1e-12 * np.max(np.abs(e)), err_msg=name)


def test_ensemble_statistics_within_standard_errors_of_the_prediction():
    # 64 realisations x 30 s, all 15 outputs: |simulated - expected| <= t SE with the
    # validation's two-sided 99.73 % Student quantile (false alarm 0.27 % per output,
    # 4 % family-wise over 15; the seed is fixed). The expectation of the discretised
    # run is within the step rule's 0.1 % PSD error (0.05 % in r.m.s.) of eq. (18).
    from simulator.analysis.validation import t_quantile

    plan = plan_run(Y32, V, get_psd(), method="exact", duration=30.0, realisations=64, seed=11, outputs="all")
    res = run_ensemble(plan)
    q = t_quantile(64)
    for i, o in enumerate(plan.outputs):
        assert abs(res.rms[i] - res.expected[i]) <= q * res.standard_error[i], o.name
        # the step rule's 1e-3 PSD error is 5e-4 in r.m.s. (measured 2.8e-5 at worst over the 15)
        assert res.expected[i] == pytest.approx(res.predicted[i], rel=5e-4), o.name
    # Wrong physics is seen: the same ensemble against the prediction of a bogie whose
    # lateral primary stiffness is 20 % higher fails for several outputs (the standard
    # error is ~0.2 %: the shift is tens of standard errors).
    wrong = plan_run(Y32.replace(k_y=1.2 * Y32.k_y), V, get_psd(), method="exact", duration=30.0, realisations=64,
                     seed=11, outputs="all")
    from simulator.engine.ensemble import expected_mean_square

    exp_wrong = np.sqrt(expected_mean_square(wrong))
    failed = [o.name for i, o in enumerate(plan.outputs) if abs(res.rms[i] - exp_wrong[i]) > q * res.standard_error[i]]
    assert len(failed) >= 5, failed


def test_measured_track_expectation_uses_the_scenario_level(monkeypatch):
    # Bug of issue 11: the expectation of a measured-track run rebuilt the ORE spectrum
    # with the default level, so with track.level = "high" it was sqrt(6.125/2.119) = 1.70
    # times too small in r.m.s. The expectation (Welch band integral of the discrete
    # scheme) and the prediction (eq. 18) describe the same spectrum: within the step's
    # 0.1 % PSD error (the low-level run shows 2e-6 between them).
    from pathlib import Path

    from simulator.engine.ensemble import expected_mean_square, predicted_rms
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import load_scenario

    root = Path(__file__).resolve().parents[1]
    s = load_scenario(root / "scenarios" / "measured-track-example.toml").with_overrides({"track.level": "high"})
    plan = plan_from_scenario(s)
    # 5e-4: the step rule's 1e-3 PSD error in r.m.s. (measured 1.9e-5 to 8.6e-5); a level read from
    # the default would be off by 70 %.
    np.testing.assert_allclose(np.sqrt(expected_mean_square(plan)), predicted_rms(plan), rtol=5e-4)


def _cli(argv):
    from simulator.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(list(argv))
    return code, buf.getvalue()


def test_json_and_run_file_name_their_outputs(tmp_path):
    code, out = _cli(["predict", "--outputs", "all", "--json"])
    assert code == 0
    d = json.loads(out)
    assert set(d["outputs"]) == {o.name for o in OUTPUTS}
    assert d["outputs"]["guiding_force_rear"]["unit"] == "N" and d["outputs"]["guiding_force_rear"]["rms"] > 0
    # the paper's key stays, with the same numbers as the new one
    assert d["rms_acceleration_m_s2"]["rear"] == d["outputs"]["frame_acceleration_rear"]["rms"]
    smoke = str((__import__("pathlib").Path(__file__).resolve().parents[1] / "scenarios" / "smoke.toml"))
    run = tmp_path / "run.h5"
    code, out = _cli(["simulate", smoke, "--outputs", "guiding_force,frame_acceleration_rear", "--out", str(run),
                      "--json", "--quiet"])
    assert code == 0
    d = json.loads(out)
    assert list(d["outputs"]) == ["frame_acceleration_rear", "guiding_force_front", "guiding_force_rear"]
    g = d["outputs"]["guiding_force_front"]
    assert g["unit"] == "N" and set(g["rms"]) == {"simulated", "standard_error", "predicted", "expected"}
    assert list(d["rms_acceleration_m_s2"]) == ["rear"]
    with h5py.File(run, "r") as f:
        assert f["output/guiding_force_front"].attrs["units"] == "N"
        assert f["output/guiding_force_front"].shape[0] == 4
        assert [v.decode() for v in f["statistics/output"][()]] == list(d["outputs"])
        ms = f["statistics/mean_square"][()]
    np.testing.assert_allclose(np.sqrt(ms.mean(axis=0)), [d["outputs"][n]["rms"]["simulated"] for n in d["outputs"]],
                               rtol=1e-14)
