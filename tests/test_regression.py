"""Every number the product printed before the architecture change is printed after.

``tests/data/regression/*.json`` were recorded by ``scripts/record_regression.py``
at commit 11347e7, before the package was reshaped (issue 11): ``issue11-session.json``
on the machine of that session (its platform was not recorded), the others on the platform
each names. Issue 14 changed two things on purpose: the spectral track is interpolated from
a coarse grid (the cases of :data:`INTERPOLATED` are checked with the old whole-grid
synthesis, and through the command line within stated bounds), and the first block, whose
states give the maxima of the validity warnings, holds 64 realisations instead of 32.

On the platform a record names (library versions, machine, CPU model and vector
extensions: :func:`platform_fingerprint`), every case is compared exactly: floats by
equality (the JSON holds their exact ``repr``), run-file datasets by the SHA-256 of their
bytes. A difference of one ulp fails there: these are identities, because the arithmetic of
the default path was not allowed to change. On any other platform the last bits of LAPACK
and BLAS results (eigenvalues, matrix exponentials, solves) differ, so the comparison is
bounded instead (:data:`REL_PLATFORM`, :data:`REL_PEAK`, dataset moments). The run files
of format 1 named the accelerations ``acceleration/<point>``; format 2 names them
``output/frame_acceleration_<point>`` (:data:`RENAMED`).
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import io
import json
import math
import os
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
RECORDS = {p.stem: json.loads(p.read_text()) for p in sorted((ROOT / "tests" / "data" / "regression").glob("*.json"))}

_spec = importlib.util.spec_from_file_location("record_regression", ROOT / "scripts" / "record_regression.py")
_recorder = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_recorder)
platform_fingerprint = _recorder.platform_fingerprint

#: The record made on this platform (exact comparison), or None (bounded comparison).
EXACT = next((r for r in RECORDS.values() if r.get("platform") == platform_fingerprint()), None)
#: The record the cases are read from: this platform's, else the newest with dataset moments.
RECORD = EXACT or next(r for r in RECORDS.values() if "platform" in r)
#: Bounded comparison, other platforms: the old code run on two platforms (Intel, recorded in
#: issue 11, and AMD EPYC with numpy 2.4.6) differed by at most 6.5e-13 relative (the exact
#: expectations, through matrix exponentials and Lyapunov solves); 1e-10 leaves a factor 150
#: and is still 1e7 times below what a 0.1 % parameter change moves.
REL_PLATFORM = 1e-10
#: The frequency of a flat maximum (``peak_frequency``): located only to about sqrt(eps) = 1.5e-8
#: relative wherever the function's rounding noise is flat; measured 1.49e-8 between the platforms.
REL_PEAK = 1e-7
#: Dataset moments (sum and sum of squares of a history): the platforms' histories differ by
#: ulps of the discretisation matrices, amplified along the run; 1e-9 relative.
REL_MOMENTS = 1e-9

#: Format-1 dataset path -> format-2 path (None: a label dataset whose values changed on purpose).
RENAMED = {f"acceleration/{p}": f"output/frame_acceleration_{p}" for p in ("centre", "front", "rear")}
RENAMED.update({"acceleration/realisation": "output/realisation", "acceleration/time": "output/time",
                "statistics/channel": None, "statistics/welch/signal": None})


def _cli_json(argv):
    from simulator.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(list(argv))
    assert code == 0, argv
    return json.loads(buf.getvalue())


def _same(a, b, key: str = "") -> bool:
    """Equality, NaN equal to NaN, recursively: exact on the record's platform, else bounded."""
    if isinstance(a, float) and isinstance(b, float):
        if (math.isnan(a) and math.isnan(b)) or a == b:
            return True
        if EXACT is not None:
            return False
        rel = REL_PEAK if key.startswith("peak_frequency") else REL_PLATFORM
        return abs(a - b) <= rel * max(abs(a), abs(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return all(k in b and _same(v, b[k], k) for k, v in a.items())
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y, key) for x, y in zip(a, b))
    return a == b


def _diff(a, b, path=""):
    if isinstance(a, dict):
        for k, v in a.items():
            if k not in b:
                yield f"{path}.{k}: missing"
            else:
                yield from _diff(v, b[k], f"{path}.{k}")
    elif not _same(a, b, path.rsplit(".", 1)[-1]):
        yield f"{path}: {a!r} -> {b!r}"


@pytest.fixture(autouse=True)
def _at_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # the recorded argv name scenarios/ relative to the repository


#: Cases whose spectral track is now interpolated from a coarse grid (issue 14): printed through
#: the command line they move (bounds in :func:`test_interpolated_track_moves_within_its_bounds`);
#: with the whole fine grid synthesised at once (``coarse_track=False``) they are still bit-identical.
INTERPOLATED = {"simulate_default", "simulate_default_exact", "simulate_smoke_random"}
#: Cases whose band statistics are Welch band integrals (filter and measured tracks): now made at a
#: decimated rate (issue 14); with ``welch_decimation=1`` still bit-identical.
DECIMATED_WELCH = {"simulate_smoke_filter", "simulate_measured_low"}
#: The old path: the whole fine track at once, Welch estimates at the integration rate.
OLD_PATH = dict(coarse_track=False, welch_decimation=1)
#: Statistics over the first block's states: that block grew from 32 to 64 realisations (issue 14).
FIRST_BLOCK_MAXIMA = ("max_wheelset_lateral_displacement_m", "max_creepage")


def _planned_json(argv, **plan_changes):
    """``bogie simulate --json`` for ``argv``, run through the API with ``plan_changes`` to the plan."""
    from simulator.cli import build_parser
    from simulator.cli.common import resolved_scenario
    from simulator.engine.plan import plan_from_scenario
    from simulator.workflows.runs import run_planned

    args = build_parser().parse_args(list(argv))
    plan = plan_from_scenario(resolved_scenario(args), **plan_changes)
    result, _ = run_planned(plan)
    return json.loads(json.dumps(result.as_dict()))


def _check_maxima(old: dict, new: dict) -> None:
    """The first block's maxima: now over 64 realisations, a superset of the 32 recorded."""
    for key in FIRST_BLOCK_MAXIMA:
        assert new.pop(key) >= old[key] * (1 - 5e-5), key  # 5e-5: the interpolation's share


@pytest.mark.parametrize("label", sorted(RECORD["json"]))
def test_json_outputs_unchanged(label):
    case = RECORD["json"][label]
    if label in INTERPOLATED | DECIMATED_WELCH:
        now = _planned_json(case["argv"], **OLD_PATH)
    else:
        now = _cli_json(case["argv"])
    now.pop("timings_s", None)
    old = dict(case["output"])
    if case["argv"][0] == "simulate" and now["realisations"] > 32:
        _check_maxima(old, now)
        old = {k: v for k, v in old.items() if k not in FIRST_BLOCK_MAXIMA}
    diffs = list(_diff(old, now))
    assert not diffs, "\n".join(diffs)


@pytest.mark.parametrize("label", sorted(INTERPOLATED))
def test_interpolated_track_moves_within_its_bounds(label):
    """Through the command line, with the interpolated track, the r.m.s. values move by less than
    1.5e-5 relative: the interpolation's pass-band gain G is within 1.25e-5 of 1 below 0.3 of the
    coarse rate (simulator.track.interpolation), i.e. 2.5e-5 in power and 1.25e-5 in r.m.s. at most,
    and its images carry below 1e-9 of the power; the expected values move with them (they include
    G and the images), and the notes and other settings do not move at all."""
    case = RECORD["json"][label]
    now = _cli_json(case["argv"])
    old = dict(case["output"])
    if now["realisations"] > 32:
        _check_maxima(old, now)
    for point, rec in old["rms_acceleration_m_s2"].items():
        for key in ("simulated", "expected", "standard_error"):
            assert now["rms_acceleration_m_s2"][point][key] == pytest.approx(rec[key], rel=1.5e-5, abs=0), (point, key)
        assert now["rms_acceleration_m_s2"][point]["predicted"] == rec["predicted"]
    rest = {k: v for k, v in old.items() if k not in FIRST_BLOCK_MAXIMA + ("rms_acceleration_m_s2",)}
    diffs = list(_diff(rest, now))
    assert not diffs, "\n".join(diffs)


def _digest(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    if a.dtype.kind in "fiub":
        data = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
    else:
        data = json.dumps([x.decode() if isinstance(x, bytes) else x for x in a.ravel().tolist()]).encode()
    return hashlib.sha256(data).hexdigest()


@pytest.mark.parametrize("label", sorted(RECORD["runs"]))
def test_run_file_datasets_unchanged(label, tmp_path):
    from simulator.cli import build_parser
    from simulator.cli.common import resolved_scenario
    from simulator.engine.plan import plan_from_scenario
    from simulator.workflows.runs import RunOutput, run_planned

    case = RECORD["runs"][label]
    out = tmp_path / "run.h5"
    # The whole fine track at once, as recorded (the interpolated track moves: see above).
    args = build_parser().parse_args(case["argv"] + ["--out", str(out)])
    run_planned(plan_from_scenario(resolved_scenario(args), **OLD_PATH), RunOutput(str(out), args.store))
    with h5py.File(out, "r") as f:
        for key, value in case["attrs"].items():
            have = f.attrs[key]
            have = have.decode() if isinstance(have, bytes) else (have.tolist() if isinstance(have, np.ndarray)
                                                                 else have)
            assert _same(value, have.item() if hasattr(have, "item") else have), key
        for old, rec in case["datasets"].items():
            new = RENAMED.get(old, old)
            if new is None:
                continue
            assert new in f, f"{old} -> {new} missing"
            d = np.ascontiguousarray(f[new][()])  # as the recorder did (ndim >= 1)
            assert list(np.shape(d)) == rec["shape"] and str(d.dtype) == rec["dtype"], old
            if EXACT is not None or "sum" not in rec:
                assert _digest(d) == rec["sha256"], f"{old} -> {new}: bytes differ"
            else:
                _check_moments(d, rec, f"{old} -> {new}")


def _check_moments(d: np.ndarray, rec: dict, what: str) -> None:
    """Another platform: a dataset's sum and sum of squares within :data:`REL_MOMENTS`."""
    x = d.astype(np.float64).ravel()
    scale = float(np.sqrt(rec["sum_sq"] * x.size)) or 1.0  # |sum| <= sqrt(n * sum_sq)
    assert abs(float(x.sum()) - rec["sum"]) <= REL_MOMENTS * scale, f"{what}: sum moved"
    assert abs(float(x @ x) - rec["sum_sq"]) <= REL_MOMENTS * max(rec["sum_sq"], 1e-300), f"{what}: sum of squares moved"


def test_the_check_sees_a_one_ulp_change(monkeypatch):
    # The comparison itself must fail on the smallest change it guards against: one ulp on the
    # record's platform, 10 times its bound elsewhere.
    rec = RECORD["json"]["predict_default"]["output"]
    changed = json.loads(json.dumps(rec))
    v = changed["rms_acceleration_m_s2"]["rear"]
    monkeypatch.setattr(sys.modules[__name__], "EXACT", RECORD)
    changed["rms_acceleration_m_s2"]["rear"] = float(np.nextafter(v, 1.0))
    assert list(_diff(rec, changed))
    monkeypatch.setattr(sys.modules[__name__], "EXACT", None)
    assert not list(_diff(rec, changed))
    changed["rms_acceleration_m_s2"]["rear"] = v * (1 + 10 * REL_PLATFORM)
    assert list(_diff(rec, changed))
    a = np.arange(5.0)
    b = a.copy()
    b[3] = np.nextafter(b[3], 10.0)
    assert _digest(a) != _digest(b)
    x = np.linspace(0.0, 1.0, 1000)
    m = _recorder.dataset_digest(x)
    _check_moments(x * (1 + 0.1 * REL_MOMENTS), m, "x")
    with pytest.raises(AssertionError):
        _check_moments(x * (1 + 10 * REL_MOMENTS), m, "x")


def test_this_platform_is_recorded_or_bounded():
    # The platform difference the bounds rest on: the two records of the old code agree within them.
    records = [r for r in RECORDS.values()]
    assert len(records) >= 2
    ref = records[0]["json"]
    for other in records[1:]:
        for label, case in ref.items():
            if label in other["json"]:
                monkey = sys.modules[__name__]
                saved, monkey.EXACT = monkey.EXACT, None
                try:
                    assert not list(_diff(case["output"], other["json"][label]["output"])), label
                finally:
                    monkey.EXACT = saved


@pytest.mark.parametrize("label", sorted(DECIMATED_WELCH))
def test_decimated_welch_band_statistics_move_within_their_bounds(label):
    """Through the command line, filter and measured tracks: their band mean squares are Welch band
    integrals, now of the record decimated by q (the FIR's gain and aliases in the expectation).
    The expectation (the band integral of the expected Welch estimate) moves by less than 1e-3: the
    FIR's pass-band ripple (1e-4 in amplitude) and the bins, whose width fs / nperseg and so whose
    edges at the band's ends change with q (measured 3.6e-4 on the 4 s smoke records, whose bins are
    widest, 3.4e-5 on 40 s); each realisation's band integral is another Welch estimate of the same
    record (other segments, other bin edges): for one 30-60 s record of a process whose power sits in
    a 0.4 Hz wide peak the estimate's own scatter is about 1/sqrt(0.4 Hz x T) = 20 %, and two
    estimates of the same record differ by a fraction of that: within 3 % for the measured profile
    (measured 0.5 %); the smoke filter ensemble (short records, few segments) within 3 of its
    standard errors."""
    case = RECORD["json"][label]
    now = _cli_json(case["argv"])
    for point, rec in case["output"]["rms_acceleration_m_s2"].items():
        new = now["rms_acceleration_m_s2"][point]
        assert new["expected"] == pytest.approx(rec["expected"], rel=1e-3, abs=0), point
        if rec["standard_error"] > 0:  # an ensemble of random tracks: its own standard error
            assert abs(new["simulated"] - rec["simulated"]) < 3 * rec["standard_error"], point
        else:  # every realisation on the one measured profile
            assert new["simulated"] == pytest.approx(rec["simulated"], rel=0.03), point
