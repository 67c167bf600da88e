"""Ride-comfort frequency weightings and indices: Sperling's Wz and the EN 12299 lateral comfort (W_d).

Two families of plain functions on sampled or spectral acceleration [m/s^2]:

* **Sperling** (Wz): the amplitude weighting B(f) (:func:`sperling_weighting`), an
  analogue transfer function realising it exactly (:func:`sperling_analogue`) and
  its digital filter (:func:`sperling_filter`); Wz from a weighted r.m.s.
  (:func:`sperling_wz`), from a one-sided PSD (:func:`sperling_wz_from_psd`) and
  the classic single-sine formula (:func:`sperling_wz_sine`).
* **EN 12299 / ISO 2631-1 W_d** (horizontal): the analogue weighting
  (:func:`wd_weighting`, :func:`wd_analogue`) and its digital filter
  (:func:`wd_filter`); 5 s window r.m.s. values, their 95th percentile, the
  lateral term of the simplified comfort index N_MV and the continuous comfort
  Cc_y(t).

Conventions: frequencies f in Hz, angular frequencies and the Laplace variable
s in rad/s; polynomials highest power first (numpy / scipy order); digital
filters are second-order sections (``scipy.signal`` ``sos`` arrays) applied
causally along the last axis (:func:`apply_weighting`), so a filtered record
starts with a transient (:func:`settling_time_s`).

Digital filters are the bilinear transform of the analogue ones. A bilinear
filter with constant c = 2 fs' gives at frequency f exactly the analogue
response at f_a = (fs'/pi) tan(pi f / fs) (:func:`warped_frequency`); fs' = fs
without pre-warping, fs' = pi f_m / tan(pi f_m / fs) when pre-warped to match at
f_m. So at f the relative frequency error is ln(tan x / x) ~ x^2/3,
x = pi f / fs, and the magnitude error in dB is at most 8.69 times that times
the largest log-log slope of the response between f and f_a.

Sources (the standards' texts were not available; see each function):
the "Ride comfort" section of ``references.md`` (quoted from public code: the
comfpy package, tobias-bettinger/comfpy, ``comfpy/filters.py``; a Sperling
module citing Forstberg, "Ride comfort and motion sickness in tilting trains");
the ISO 8041 parameter table of the weightings as reproduced in the Larson Davis
HVM200 Reference Manual, Table 3.1 (stored copy at
manualshive.com/en/manual/larson-davis/hvm200/3698114?page=33; W_d: f1 0.4 Hz, Q1 1/sqrt2, f2 100 Hz,
Q2 1/sqrt2, f3 = f4 = 2 Hz, Q4 0.63, no upward step, K 1), and the ISO 8041-1:2017
Annex B design-goal factors of W_d (Table B.3, 4 significant figures) as
transcribed in jmrplens/phonometry, ``tests/reference_data/vibration.py``
(third-party transcriptions: the tests compare with them).
"""

from __future__ import annotations

import math

import numpy as np

from simulator.errors import InputError

# --- W_d (ISO 2631-1 Annex A form; the parameters as quoted in references.md and in the ISO 8041 table) ---
#: Band-limiting high-pass corner [Hz] and quality factor (2nd-order Butterworth).
WD_F1_HZ = 0.4
WD_Q1 = 1.0 / math.sqrt(2.0)
#: Band-limiting low-pass corner [Hz] and quality factor (2nd-order Butterworth).
WD_F2_HZ = 100.0
WD_Q2 = 1.0 / math.sqrt(2.0)
#: a-v transition: zero frequency f3, pole frequency f4 [Hz], pole quality factor Q4.
WD_F3_HZ = 2.0
WD_F4_HZ = 2.0
WD_Q4 = 0.63
#: Overall gain K of W_d.
WD_GAIN = 1.0

# --- Sperling (references.md: B_z(f) = 0.588 sqrt[(1.911 f^2 + (0.25 f^2)^2) / ((1 - 0.277 f^2)^2
#     + (1.563 f - 0.0368 f^3)^2)], f in Hz; B_y = 1.25 B_z) ---
SPERLING_GAIN = 0.588
#: Numerator N(p) = n1 p + n2 p^2 with p = j f: ``|N(j f)|^2`` = 1.911 f^2 + (0.25 f^2)^2.
SPERLING_N1 = math.sqrt(1.911)
SPERLING_N2 = 0.25
#: Denominator D(p) = d0 + d1 p + d2 p^2 + d3 p^3 (ascending): D(j f) = (1 - 0.277 f^2) + j (1.563 f - 0.0368 f^3).
SPERLING_D = (1.0, 1.563, 0.277, 0.0368)
#: B_y / B_z.
SPERLING_LATERAL_FACTOR = 1.25
#: Wz = 4.42 a_w^0.3, a_w the Sperling-weighted r.m.s. [m/s^2] (quoted, citing Forstberg).
WZ_COEFFICIENT = 4.42
WZ_EXPONENT = 0.3
#: Classic single sine: Wz = 0.896 (b^3 F(f) / f)^0.1, b the amplitude in cm/s^2 (recalled).
WZ_SINE_COEFFICIENT = 0.896
#: Lowest frequency of the classic correction factor F(f) [Hz] (recalled).
WZ_SINE_MIN_HZ = 0.5

#: EN 12299 window of the r.m.s. values and of the continuous comfort [s] (quoted: 5 s).
EN12299_WINDOW_S = 5.0
#: Factor of the simplified comfort index N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2) (quoted).
NMV_FACTOR = 6.0

_DIRECTIONS = ("lateral", "vertical")


# ----------------------------------------------------------------------------------------------- checks


def _frequencies(f, what: str = "frequency") -> np.ndarray:
    f = np.asarray(f, dtype=float)
    bad = f[~(np.isfinite(f) & (f >= 0))]
    if bad.size:
        raise InputError(f"{what} {bad.flat[0]!r} Hz must be finite and >= 0")
    return f


def _sample_rate(fs) -> float:
    try:
        fs = float(fs)
    except (TypeError, ValueError):
        raise InputError(f"sample rate {fs!r} must be a number of Hz > 0") from None
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"sample rate {fs!r} Hz must be finite and > 0")
    return fs


def _direction_factor(direction: str) -> float:
    if direction not in _DIRECTIONS:
        raise InputError(f"direction {direction!r} is not one of {', '.join(_DIRECTIONS)}")
    return SPERLING_LATERAL_FACTOR if direction == "lateral" else 1.0


def _nonnegative(x, what: str) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    bad = x[~(np.isfinite(x) & (x >= 0))]
    if bad.size:
        raise InputError(f"{what} {bad.flat[0]!r} must be finite and >= 0")
    return x


def _scalar_or_array(x: np.ndarray):
    return float(x) if x.ndim == 0 else x


def _record_and_window(x_weighted, fs: float, window_s: float) -> tuple[np.ndarray, int]:
    """(the record as floats, the window's samples), refused in one line when the window is longer."""
    x = np.asarray(x_weighted, dtype=float)
    n = _window_samples(fs, window_s)
    if x.ndim == 0 or n > x.shape[-1]:
        length = 0 if x.ndim == 0 else x.shape[-1]
        raise InputError(f"the window of {window_s:.6g} s ({n} samples) is longer than the record of "
                         f"{length / fs:.6g} s ({length} samples)")
    return x, n


def _window_samples(fs: float, window_s: float) -> int:
    if not (math.isfinite(window_s) and window_s > 0):
        raise InputError(f"window {window_s!r} s must be finite and > 0")
    exact = window_s * fs
    n = int(round(exact))
    if n < 1 or abs(n - exact) > 1e-9 * max(n, 1):
        raise InputError(f"the window of {window_s:.6g} s is {exact:.6g} samples at {fs:.6g} Hz: "
                         f"window_s * fs must be a whole number of samples")
    return n


# ----------------------------------------------------------------------------------------------- bilinear


def warped_frequency(f, fs: float, f_match: float | None = None) -> np.ndarray:
    """Analogue frequency [Hz] whose response a bilinear-transformed filter gives at frequency f [Hz].

    f_a = (fs'/pi) tan(pi f / fs), with fs' = fs (plain bilinear transform,
    ``scipy.signal.bilinear_zpk(..., fs)``) or fs' = pi f_m / tan(pi f_m / fs) when
    pre-warped to match at ``f_match`` = f_m (then f_a(f_m) = f_m). Exact
    property of the bilinear map s = 2 fs' (z - 1)/(z + 1) on z = exp(j 2 pi f / fs).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], 0 <= f < fs/2.
    fs : float
        Sample rate [Hz].
    f_match : float, optional
        Pre-warping frequency [Hz], 0 < f_match < fs/2.
    """
    fs = _sample_rate(fs)
    f = _frequencies(f)
    if np.any(f >= 0.5 * fs):
        raise InputError(f"frequency {f.max():.6g} Hz must lie below the Nyquist frequency {0.5 * fs:.6g} Hz")
    fs_eff = fs if f_match is None else _prewarped_rate(f_match, fs)
    return fs_eff / math.pi * np.tan(math.pi * f / fs)


def _prewarped_rate(f_match: float, fs: float) -> float:
    """fs' of a bilinear transform pre-warped to match at f_match: pi f_m / tan(pi f_m / fs)."""
    if not (0 < f_match < 0.5 * fs):
        raise InputError(f"pre-warping frequency {f_match!r} Hz must lie in (0, {0.5 * fs:.6g}) Hz")
    return math.pi * f_match / math.tan(math.pi * f_match / fs)


def _bilinear_sos(factors, fs: float) -> np.ndarray:
    """sos of the product of analogue factors (z, p, k, fs') [rad/s], each mapped by bilinear_zpk at fs'."""
    from scipy.signal import bilinear_zpk, zpk2sos

    zd, pd, kd = [], [], 1.0
    for z, p, k, fs_eff in factors:
        z_, p_, k_ = bilinear_zpk(np.asarray(z, complex), np.asarray(p, complex), k, fs_eff)
        zd.append(z_)
        pd.append(p_)
        kd *= k_
    return zpk2sos(np.concatenate(zd), np.concatenate(pd), float(np.real(kd)))


def apply_weighting(sos, x, axis: int = -1) -> np.ndarray:
    """The causally filtered history (``scipy.signal.sosfilt``, zero initial state).

    The output starts with the filter's transient: discard the first
    :func:`settling_time_s` seconds before taking r.m.s. values of a record
    that does not start at rest.

    Parameters
    ----------
    sos : array_like (n_sections, 6)
        Second-order sections (:func:`wd_filter`, :func:`sperling_filter`).
    x : array_like
        Acceleration history [m/s^2], time along ``axis``.
    axis : int
        Time axis.
    """
    from scipy.signal import sosfilt

    return sosfilt(np.asarray(sos, dtype=float), np.asarray(x, dtype=float), axis=axis)


def settling_time_s(sos, fs: float, residue: float = 1e-3) -> float:
    """Time [s] for the slowest pole's transient to fall to ``residue`` of its start: ln(1/residue) / sigma_min.

    sigma_min = -max ``ln|p|`` fs over the digital poles p (the slowest decay rate
    [1/s]). The start of a causally filtered record carries such a transient.
    """
    from scipy.signal import sos2zpk

    fs = _sample_rate(fs)
    if not (0 < residue < 1):
        raise InputError(f"residue {residue!r} must lie in (0, 1)")
    _, p, _ = sos2zpk(np.asarray(sos, dtype=float))
    p = p[np.abs(p) > 0]  # poles at z = 0 (padding of odd orders) have no transient beyond one sample
    if p.size == 0:
        return 0.0
    sigma = float((-np.log(np.abs(p))).min()) * fs
    if not sigma > 0:
        raise InputError("the filter has a pole on or outside the unit circle: it does not settle")
    return math.log(1.0 / residue) / sigma


# ----------------------------------------------------------------------------------------------- Sperling


def sperling_weighting(f, direction: str = "lateral"):
    """Sperling's amplitude weighting B(f) (dimensionless) at frequencies f [Hz].

    B_z(f) = 0.588 sqrt[(1.911 f^2 + (0.25 f^2)^2) / ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2)]
    (vertical), B_y = 1.25 B_z (lateral), f in Hz.

    Unit convention: B multiplies an acceleration spectrum whatever its unit
    (it is a ratio); the unit enters only the Wz formulas: :func:`sperling_wz`
    takes the weighted r.m.s. in m/s^2, :func:`sperling_wz_sine` the amplitude in
    cm/s^2. (4.42 = (2 x 100^2)^0.15 to 0.06 %, so 4.42 a_w^0.3 is (b B)^0.3 for
    a sine of amplitude b [cm/s^2]: derived here, not a source's statement.)

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], >= 0.
    direction : {"lateral", "vertical"}
        B_y or B_z.

    Returns
    -------
    float or ndarray
        B(f), the shape of ``f``.

    Notes
    -----
    Source: references.md, "Ride comfort" (quoted from public code: comfpy,
    ``comfpy/filters.py`` functions ``Bz``, ``By``; the same in a Sperling module
    citing Forstberg and Gangadharan). One public copy writes 0.2777 for 0.277;
    0.277 is used. Sperling's original publication and the DB/UIC texts were not
    available: not confirmed.
    """
    factor = _direction_factor(direction)
    f = _frequencies(f)
    d0, d1, d2, d3 = SPERLING_D
    num = (SPERLING_N1 * f) ** 2 + (SPERLING_N2 * f * f) ** 2
    den = (d0 - d2 * f * f) ** 2 + (d1 * f - d3 * f ** 3) ** 2
    return _scalar_or_array(factor * SPERLING_GAIN * np.sqrt(num / den))


def sperling_analogue(direction: str = "lateral") -> tuple[np.ndarray, np.ndarray]:
    """(b, a): polynomials in s [rad/s] of G(s) with ``|G(j 2 pi f)|`` = B(f) exactly; stable and minimum phase.

    With p = j f (f in Hz), B_z(f)^2 = 0.588^2 ``|N(p)|^2`` / ``|D(p)|^2`` for
    N(p) = sqrt(1.911) p + 0.25 p^2 and D(p) = 1 + 1.563 p + 0.277 p^2 + 0.0368 p^3:
    N(j f) = -0.25 f^2 + j sqrt(1.911) f and D(j f) = (1 - 0.277 f^2) +
    j (1.563 f - 0.0368 f^3), whose squared moduli are the formula's numerator
    and denominator term by term. D is Hurwitz (all coefficients > 0 and
    1.563 x 0.277 > 0.0368 x 1) and N has its zeros at p = 0 and
    p = -sqrt(1.911)/0.25 = -5.53 Hz, so G is the stable minimum-phase
    factorisation (the only one, up to the sign of the gain). Then
    G(s) = 0.588 N(s / 2 pi) / D(s / 2 pi), times 1.25 for the lateral direction.
    """
    factor = _direction_factor(direction)
    two_pi = 2.0 * math.pi
    d0, d1, d2, d3 = SPERLING_D
    b = factor * SPERLING_GAIN * np.array([SPERLING_N2 / two_pi ** 2, SPERLING_N1 / two_pi, 0.0])
    a = np.array([d3 / two_pi ** 3, d2 / two_pi ** 2, d1 / two_pi, d0])
    return b, a


def sperling_filter(fs: float, direction: str = "lateral") -> np.ndarray:
    """Digital Sperling weighting at sample rate fs [Hz]: the bilinear transform of :func:`sperling_analogue`.

    No pre-warping: the error then grows from zero at 0 Hz. At frequency f the
    filter gives B at :func:`warped_frequency` (fs/pi) tan(pi f / fs); since
    ``|d ln B / d ln f|`` <= 1.26 (computed from the closed form), the magnitude
    error is at most 8.69 x 1.26 x ln(tan x / x) dB, x = pi f / fs: 0.13 dB up
    to 30 Hz at fs = 500 Hz (0.11 dB measured), 0.032 dB at fs = 1 kHz
    (0.027 dB measured). B has no band limit,
    so any fs > 0 is accepted; choose fs against that error.

    Returns
    -------
    ndarray (n_sections, 6)
        Second-order sections for ``scipy.signal.sosfilt`` (:func:`apply_weighting`).
    """
    from scipy.signal import tf2zpk

    fs = _sample_rate(fs)
    b, a = sperling_analogue(direction)
    z, p, k = tf2zpk(b, a)
    return _bilinear_sos([(z, p, k, fs)], fs)


def sperling_wz(weighted_rms):
    """Sperling's ride index Wz = 4.42 a_w^0.3 from the Sperling-weighted r.m.s. a_w [m/s^2].

    Source: references.md, "Ride comfort" (quoted from public code citing
    Forstberg, "Ride comfort and motion sickness in tilting trains", eq. 3.1;
    comfpy's ``calculate_Wz`` computes (2 int (100 B)^2 G df)^0.15, which is
    (2 x 100^2)^0.15 a_w^0.3 = 4.4173 a_w^0.3). Forstberg's text was not
    available: not confirmed.
    """
    return _scalar_or_array(WZ_COEFFICIENT * _nonnegative(weighted_rms, "weighted r.m.s. [m/s^2]") ** WZ_EXPONENT)


def sperling_correction_factor(f, direction: str = "lateral"):
    """The classic frequency correction F(f) of Sperling's single-sine formula (recalled, not confirmed).

    Vertical: 0.325 f^2 (0.5-5.9 Hz), 400 / f^2 (5.9-20 Hz), 1 (above 20 Hz);
    lateral: 0.8 f^2 (0.5-5.4 Hz), 650 / f^2 (5.4-26 Hz), 1 (above 26 Hz).
    Recalled from the railway literature; no source could be checked. F is
    *not* B^2: for 0.896 (b^3 F / f)^0.1 to equal 4.42 (b B / sqrt2)^0.3 on
    every sine it would have to be F = f B^3 (4.42 / 20000^0.15 / 0.896)^10 =
    3.017 f B^3; with the recalled F the two Wz agree within 6 % below 20 Hz
    (vertical) and 26 Hz (lateral), less well above (see :func:`sperling_wz_sine`).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], >= 0.5.
    """
    _direction_factor(direction)
    f = _frequencies(f)
    if np.any(f < WZ_SINE_MIN_HZ):
        raise InputError(f"frequency {f.min():.6g} Hz is below {WZ_SINE_MIN_HZ} Hz, where the classic "
                         f"Sperling correction factor starts")
    f1, c1, f2, c2 = (5.4, 0.8, 26.0, 650.0) if direction == "lateral" else (5.9, 0.325, 20.0, 400.0)
    return _scalar_or_array(np.where(f < f1, c1 * f * f, np.where(f < f2, c2 / (f * f), 1.0)))


def sperling_wz_sine(amplitude_m_s2, f_hz, direction: str = "lateral"):
    """Classic single-sine Wz = 0.896 (b^3 F(f) / f)^0.1, b the amplitude in cm/s^2 (recalled).

    ``amplitude_m_s2`` [m/s^2] is converted to b = 100 amplitude [cm/s^2]; F is
    :func:`sperling_correction_factor`. The formula (references.md: recalled,
    not confirmed) follows from Sperling's displacement form
    2.7 (z^3 f^5 F)^0.1, z [cm], since b = (2 pi f)^2 z and 2.7 (2 pi)^-0.6 = 0.8964
    (derived here).

    Agreement with the weighted form on a single sine, 4.42 (b B(f) / sqrt2)^0.3
    with b in m/s^2 (see the tests): the ratio classic / weighted is not a
    constant but (F / (3.017 f B^3))^0.1; with the recalled F it lies in
    [0.990, 1.054] vertically over 0.5-20 Hz and in [0.981, 1.059] laterally
    over 0.5-26 Hz (within 3.2 % from 1 to 10 Hz in both directions), and
    reaches 1.156 (vertical) and 1.081 (lateral) at 30 Hz, where F = 1.
    Reading F = B^2 instead would make the ratio run from 0.74 to 1.07 over
    0.5-30 Hz: that reading is refuted.

    Parameters
    ----------
    amplitude_m_s2 : array_like
        Amplitude of the sine [m/s^2], >= 0.
    f_hz : array_like
        Its frequency [Hz], >= 0.5.
    direction : {"lateral", "vertical"}
    """
    b_cm = 100.0 * _nonnegative(amplitude_m_s2, "amplitude [m/s^2]")
    f = _frequencies(f_hz)
    F = np.asarray(sperling_correction_factor(f, direction))
    return _scalar_or_array(WZ_SINE_COEFFICIENT * (b_cm ** 3 * F / f) ** 0.1)


def sperling_wz_from_psd(f, psd_one_sided_per_hz, direction: str = "lateral") -> float:
    """Wz = 4.42 a_w^0.3 with a_w^2 = integral of B(f)^2 G(f) df (trapezoidal rule on the given grid).

    G is the **one-sided** acceleration PSD per Hz [(m/s^2)^2/Hz], so that the
    integral of G over f >= 0 is the mean square; a two-sided PSD must be
    doubled first, a PSD per rad/s multiplied by 2 pi. The integral covers only
    the grid [f[0], f[-1]].

    Parameters
    ----------
    f : array_like (n,)
        Increasing frequencies [Hz], >= 0, n >= 2.
    psd_one_sided_per_hz : array_like (n,)
        One-sided acceleration PSD [(m/s^2)^2/Hz], >= 0.
    direction : {"lateral", "vertical"}
    """
    f = _frequencies(f)
    g = _nonnegative(psd_one_sided_per_hz, "PSD value [(m/s^2)^2/Hz]")
    if f.ndim != 1 or f.size < 2 or g.shape != f.shape:
        raise InputError(f"frequencies (shape {f.shape}) and PSD (shape {g.shape}) must be two 1-D arrays of "
                         f"the same length >= 2")
    if np.any(np.diff(f) <= 0):
        raise InputError("frequencies must be strictly increasing")
    weighted = np.asarray(sperling_weighting(f, direction)) ** 2 * g
    mean_square = float(np.sum(0.5 * (weighted[1:] + weighted[:-1]) * np.diff(f)))
    return sperling_wz(math.sqrt(mean_square))


# ----------------------------------------------------------------------------------------------- W_d


def wd_weighting(f, low_pass: bool = True):
    """W_d (EN 12299 / ISO 2631-1, horizontal) as the complex response H(j 2 pi f) at f [Hz].

    H = K H_h H_l H_t (ISO 2631-1 Annex A form), w_i = 2 pi f_i:
    H_h(s) = s^2 / (s^2 + w1 s / Q1 + w1^2), band-limiting high-pass;
    H_l(s) = w2^2 / (s^2 + w2 s / Q2 + w2^2), band-limiting low-pass;
    H_t(s) = (1 + s / w3) / (1 + s / (w4 Q4) + (s / w4)^2), a-v transition;
    f1 = 0.4 Hz, Q1 = Q2 = 1/sqrt2, f2 = 100 Hz, f3 = f4 = 2 Hz, Q4 = 0.63, K = 1.

    Sources: references.md, "Ride comfort" (quoted from comfpy,
    ``comfpy/filters.py`` ``Wd``); the same parameters in the ISO 8041 table
    reproduced by the Larson Davis HVM200 Reference Manual, Table 3.1. The
    standards' texts were not available. The modulus agrees with all 37 ISO
    8041-1:2017 Table B.3 factors (0.1-400 Hz, one-third octaves) as transcribed
    in jmrplens/phonometry to their printed 4 significant figures, and with
    0.1261 at 100 rad/s (ISO 8041-1 Table 1, same transcription).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], >= 0.
    low_pass : bool
        Include the 100 Hz band-limiting low-pass (False: ``|H|`` larger by
        1/``|H_l|`` = sqrt(1 + (f/100)^4), +0.035 dB at 30 Hz).

    Returns
    -------
    complex or ndarray of complex
    """
    f = _frequencies(f)
    s = 2j * math.pi * f
    w1, w2, w3, w4 = (2.0 * math.pi * x for x in (WD_F1_HZ, WD_F2_HZ, WD_F3_HZ, WD_F4_HZ))
    h = WD_GAIN * s * s / (s * s + w1 / WD_Q1 * s + w1 * w1)
    h = h * (1.0 + s / w3) / (1.0 + s / (w4 * WD_Q4) + (s / w4) ** 2)
    if low_pass:
        h = h * w2 * w2 / (s * s + w2 / WD_Q2 * s + w2 * w2)
    return complex(h) if h.ndim == 0 else h


def _wd_factors(low_pass: bool):
    """(name, zeros, poles, gain) of the analogue W_d factors [rad/s]."""
    w1, w2, w3, w4 = (2.0 * math.pi * x for x in (WD_F1_HZ, WD_F2_HZ, WD_F3_HZ, WD_F4_HZ))
    factors = [("high-pass", [0.0, 0.0], np.roots([1.0, w1 / WD_Q1, w1 * w1]), WD_GAIN),
               ("transition", [-w3], np.roots([1.0, w4 / WD_Q4, w4 * w4]), w4 * w4 / w3)]
    if low_pass:
        factors.append(("low-pass", [], np.roots([1.0, w2 / WD_Q2, w2 * w2]), w2 * w2))
    return factors


def wd_analogue(low_pass: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(b, a): polynomials in s [rad/s] of W_d (highest power first; ``scipy.signal.freqs`` order).

    The product of the factors of :func:`wd_weighting`:
    b = K w2^2 (w4^2 / w3) s^2 (s + w3), a = (s^2 + w1 s/Q1 + w1^2)
    (s^2 + w2 s/Q2 + w2^2) (s^2 + w4 s/Q4 + w4^2); without the low-pass, drop
    w2^2 and its quadratic.
    """
    b, a = np.array([1.0]), np.array([1.0])
    for _, z, p, k in _wd_factors(low_pass):
        b = np.polymul(b, k * np.real(np.poly(z)) if len(z) else np.array([k]))
        a = np.polymul(a, np.real(np.poly(p)))
    return b, a


def wd_filter(fs: float, low_pass: bool = True) -> np.ndarray:
    """Digital W_d at sample rate fs [Hz]: each analogue factor by the bilinear transform; sos.

    The high-pass (0.4 Hz) and the a-v transition (2 Hz) are transformed
    without pre-warping (their error grows from 0 at 0 Hz, as ln(tan x / x),
    x = pi f / fs, times their log-slope); the 100 Hz low-pass is pre-warped to
    match at 100 Hz, so the band limit stays at 100 Hz. That needs 100 Hz below
    the Nyquist frequency: **fs > 200 Hz** is required with the low-pass, and a
    lower fs is refused. ``low_pass=False`` omits the low-pass (any fs > 0):
    ``|W_d|`` then changes by +0.007 dB at 20 Hz and +0.035 dB at 30 Hz, but the
    warping of the other factors grows as fs falls (1.26 dB at 30 Hz for
    fs = 150 Hz, 0.10 dB for fs = 500 Hz): check it with :func:`warped_frequency`.

    The digital response at f is exactly the product of each factor's
    analogue response at its :func:`warped_frequency`; the error against the
    analogue W_d over 0.1-30 Hz is 0.022 dB at fs = 1 kHz and 0.090 dB at
    fs = 500 Hz (0.026 and 0.104 dB without the low-pass), inside the bound the
    tests derive from the warping.

    Returns
    -------
    ndarray (n_sections, 6)
        Second-order sections for ``scipy.signal.sosfilt`` (:func:`apply_weighting`).
    """
    fs = _sample_rate(fs)
    if low_pass and not fs > 2.0 * WD_F2_HZ:
        raise InputError(f"sample rate {fs:.6g} Hz is too low for W_d's {WD_F2_HZ:g} Hz band-limiting "
                         f"low-pass: fs > {2 * WD_F2_HZ:g} Hz is needed, or pass low_pass=False to omit it")
    factors = []
    for name, z, p, k in _wd_factors(low_pass):
        fs_eff = _prewarped_rate(WD_F2_HZ, fs) if name == "low-pass" else fs
        factors.append((z, p, k, fs_eff))
    return _bilinear_sos(factors, fs)


# ----------------------------------------------------------------------------------------------- EN 12299


def wd_rms_windows(x_weighted, fs: float, window_s: float = EN12299_WINDOW_S) -> np.ndarray:
    """r.m.s. [m/s^2] of consecutive non-overlapping windows of ``window_s`` along the last axis.

    Window m holds samples [m n, (m + 1) n), n = window_s fs (which must be a
    whole number); its value is sqrt(mean of x^2) over those n samples
    (rectangular rule). An incomplete last window is dropped. EN 12299 takes
    5 s windows of W_d-weighted (horizontal) accelerations (references.md,
    quoted); its exact discretisation was not available.

    Parameters
    ----------
    x_weighted : array_like (..., n_samples)
        Weighted acceleration [m/s^2] (e.g. :func:`apply_weighting` with :func:`wd_filter`).
    fs : float
        Sample rate [Hz].
    window_s : float
        Window length [s].

    Returns
    -------
    ndarray (..., n_windows)

    Raises
    ------
    InputError
        When the window is longer than the record or not a whole number of samples.
    """
    fs = _sample_rate(fs)
    x, n = _record_and_window(x_weighted, fs, window_s)
    m = x.shape[-1] // n
    blocks = x[..., : m * n].reshape(x.shape[:-1] + (m, n))
    return np.sqrt(np.mean(blocks * blocks, axis=-1))


def a_p95(window_rms, axis: int = -1):
    """95th percentile of window r.m.s. values [m/s^2] (``numpy.percentile``, method "linear").

    "linear" (numpy's default; Hyndman and Fan type 7) interpolates between
    order statistics: for sorted values v_0..v_{m-1}, position 0.95 (m - 1).
    EN 12299 takes a_P95 over the 60 values of 5 minutes (references.md,
    quoted); whether its percentile interpolates the same way was not confirmed.
    """
    v = _nonnegative(window_rms, "window r.m.s. [m/s^2]")
    if v.ndim == 0 or v.shape[axis] == 0:
        raise InputError("a_p95 needs at least one window r.m.s. value")
    return _scalar_or_array(np.asarray(np.percentile(v, 95.0, axis=axis, method="linear")))


def nmv_lateral(a_yp95):
    """The lateral term 6 a_YP95 of the simplified comfort index N_MV (dimensionless; a_YP95 in m/s^2).

    N_MV = 6 sqrt((a_XP95^Wd)^2 + (a_YP95^Wd)^2 + (a_ZP95^Wb)^2) (references.md,
    quoted); this is its value with the longitudinal and vertical terms zero,
    i.e. the lateral contribution alone, not N_MV. The comfort classes are
    recalled only and not given here.
    """
    return _scalar_or_array(NMV_FACTOR * _nonnegative(a_yp95, "a_YP95 [m/s^2]"))


def continuous_comfort(x_weighted, fs: float, window_s: float = EN12299_WINDOW_S) -> np.ndarray:
    """Continuous comfort Cc_y(t_k) [m/s^2]: the r.m.s. over the preceding ``window_s`` at every sample.

    Definition used: Cc(t_k) = sqrt((1/n) sum_{i=k-n+1}^{k} x_i^2), n = window_s fs
    (a whole number), the discrete form of sqrt((1/T) int_{t-T}^{t} a_w^2 dt),
    T = 5 s; NaN for the first n - 1 samples (less than a window of history).
    Then Cc at the last sample of window m equals :func:`wd_rms_windows` value m.
    Computed from cumulative sums of x^2 (rounding about 1e-16 times the
    record's length over the window's, relative to the record's mean square).
    EN 12299's own definition (recalled as this running r.m.s. of the W_d-weighted
    lateral acceleration) was not available.

    Parameters
    ----------
    x_weighted : array_like (..., n_samples)
        W_d-weighted lateral acceleration [m/s^2].
    fs : float
        Sample rate [Hz].
    window_s : float
        Window length [s].

    Returns
    -------
    ndarray, the shape of ``x_weighted``
    """
    fs = _sample_rate(fs)
    x, n = _record_and_window(x_weighted, fs, window_s)
    cum = np.concatenate([np.zeros(x.shape[:-1] + (1,)), np.cumsum(x * x, axis=-1)], axis=-1)
    out = np.full(x.shape, np.nan)
    ms = (cum[..., n:] - cum[..., :-n]) / n
    out[..., n - 1:] = np.sqrt(np.maximum(ms, 0.0))
    return out
