"""Tests written to kill surviving mutants of ``simulator/analysis/assessment.py``'s
``CriterionResult.summary`` (issue 28; the run is in docs/testing.md). Hand-built sliding r.m.s.
records whose statistics are worked out here: counts, the Wilson interval's closed form, the
standard error of a two-value sample, where the largest value lies.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulator.analysis.assessment import CriterionResult


def _result(sliding, limit, predicted=None, outputs=("front", "rear")):
    sliding = np.asarray(sliding, dtype=float)
    return CriterionResult("guiding_force", "N", limit, tuple(outputs), sliding,
                           np.array([50.0, 60.0, 70.0])[:sliding.shape[2]], predicted)


def _wilson(k, n, z=1.959963984540054):
    # Wilson's score interval (the closed form, written here)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def test_exceedances_are_counted_above_the_limit_with_their_wilson_interval():
    # 4 realisations whose largest values are 1, 2, 3 and 5: one above a limit of 4
    rec = np.zeros((4, 2, 3))
    for i, m in enumerate((1.0, 2.0, 3.0, 5.0)):
        rec[i, i % 2, i % 3] = m
    s = _result(rec, 4.0).summary()
    assert s["exceedances"] == 1 and s["realisations"] == 4 and s["exceedance_fraction"] == 0.25
    assert s["exceedance_ci95"] == pytest.approx(_wilson(1, 4), rel=1e-12)
    assert s["exceedance_ci95"] == pytest.approx([0.0456, 0.6994], abs=1e-4)
    assert s["max_sliding_rms"] == pytest.approx(2.75, rel=1e-15) and s["largest_sliding_rms"] == 5.0
    # a maximum exactly at the limit is not above it
    assert _result(rec, 5.0).summary()["exceedances"] == 0


def test_a_99th_percentile_at_the_limit_passes():
    rec = np.full((3, 2, 3), 2.0)          # every realisation's largest value is 2: p99 = 2
    assert _result(rec, 2.0).summary()["passed"] is True
    assert _result(rec, 1.999).summary()["passed"] is False


def test_the_mean_square_s_standard_error_is_the_realisations_spread():
    # two realisations of one window: r.m.s. 1 and 3, mean squares 1 and 9: mean 5, SE = s / sqrt(2)
    # with s = std([1, 9], ddof=1) = 5.657: SE = 4.0; r.m.s. of the mean square sqrt(5)
    s = _result([[[1.0]], [[3.0]]], 10.0, outputs=("front",)).summary()
    assert s["mean_sliding_mean_square"]["front"] == pytest.approx(5.0, rel=1e-15)
    assert s["mean_sliding_mean_square_se"]["front"] == pytest.approx(4.0, rel=1e-15)
    assert s["mean_sliding_rms"]["front"] == pytest.approx(math.sqrt(5.0), rel=1e-15)
    one = _result([[[1.0, 2.0, 3.0], [2.0, 2.0, 2.0]]], 10.0).summary()   # one realisation: no spread
    assert all(math.isnan(v) for v in one["mean_sliding_mean_square_se"].values())


def test_the_largest_value_is_located_in_its_signal_and_window():
    rec = np.zeros((2, 2, 3))
    rec[0, 1, 2] = 7.0      # realisation 0: the rear signal, the third window (centre 70 m)
    rec[1, 0, 1] = 4.0      # realisation 1: the front signal, the second window (60 m)
    per = _result(rec, 10.0).summary()["per_realisation"]
    assert per == [{"max_sliding_rms": 7.0, "output": "rear", "window_centre_m": 70.0},
                   {"max_sliding_rms": 4.0, "output": "front", "window_centre_m": 60.0}]


def test_the_summary_names_what_docs_assessment_md_names():
    rec = np.ones((2, 2, 3))
    s = _result(rec, 2.0).summary()
    assert set(s) == {"unit", "limit", "outputs", "predicted_rms", "mean_sliding_rms", "mean_sliding_mean_square",
                      "mean_sliding_mean_square_se", "max_sliding_rms", "p99_max_sliding_rms", "largest_sliding_rms",
                      "exceedances", "realisations", "exceedance_fraction", "exceedance_ci95", "per_realisation",
                      "passed"}
    assert s["unit"] == "N" and s["outputs"] == ["front", "rear"] and s["predicted_rms"] is None
    assert _result(rec, 2.0, np.array([0.5, 0.7])).summary()["predicted_rms"] == {"front": 0.5, "rear": 0.7}
