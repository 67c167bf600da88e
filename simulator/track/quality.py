"""Track quality: the alignment standard deviation in wavelength bands, and scaling a PSD to a target.

EN 13848 grades track geometry by the standard deviation of each parameter in
wavelength bands; for the alignment the bands are (as recalled, the standard's
text could not be checked here)

====  ==============  ================================
band  wavelength [m]  wavenumber Omega = 2 pi / lambda
====  ==============  ================================
D1    3 - 25          0.2513 - 2.094 rad/m
D2    25 - 70         0.08976 - 0.2513 rad/m
====  ==============  ================================

The band edges live only in :data:`D1_BAND_M` and :data:`D2_BAND_M`, and every
function takes the band as an argument. The standard deviation of a spectrum
in a band is

    sigma^2 = integral over the band of S1(Omega) dOmega,

S1 the one-sided PSD per rad/m of the spectrum's convention
(:meth:`simulator.track.psd.TrackPSD.variance`): a ``paper`` and a
``one-sided`` reading of the same formula differ by pi in sigma^2.

Pure functions of PSD objects; no file, plot or kernel here.
"""

from __future__ import annotations

import dataclasses
import math

from simulator.errors import InputError
from simulator.track.psd import ScaledPSD, TrackPSD

#: EN 13848 alignment wavelength band D1 [m], as recalled (not checked against the standard's text).
D1_BAND_M = (3.0, 25.0)
#: EN 13848 alignment wavelength band D2 [m], as recalled (not checked against the standard's text).
D2_BAND_M = (25.0, 70.0)
#: The bands reported by :func:`track_quality`, by name.
QUALITY_BANDS_M = {"d1": D1_BAND_M, "d2": D2_BAND_M}
#: Where the band edges come from (printed beside every quality figure).
BANDS_SOURCE = "EN 13848 wavelength bands as recalled (the standard's text was not checked)"


def wavenumber_band(band_m) -> tuple[float, float]:
    """The wavenumber band [rad/m] of a wavelength band [m]: (2 pi / lambda_max, 2 pi / lambda_min).

    Parameters
    ----------
    band_m : (float, float)
        (lambda_min, lambda_max) [m], 0 < lambda_min < lambda_max < inf.
    """
    try:
        lo, hi = (float(v) for v in band_m)
    except (TypeError, ValueError):
        raise InputError(f"wavelength band {band_m!r} m must be two numbers (lambda_min, lambda_max)") from None
    if not (0 < lo < hi and math.isfinite(hi)):
        raise InputError(f"wavelength band {band_m!r} m must satisfy 0 < lambda_min < lambda_max < inf")
    return 2 * math.pi / hi, 2 * math.pi / lo


def band_sigma(psd: TrackPSD, band_m) -> float:
    """Standard deviation [m] of the alignment restricted to a wavelength band [m].

    Parameters
    ----------
    psd : TrackPSD
        The spectrum (its own convention is honoured).
    band_m : (float, float)
        (lambda_min, lambda_max) [m].
    """
    return math.sqrt(psd.variance(*wavenumber_band(band_m)))


@dataclasses.dataclass(frozen=True)
class TrackQuality:
    """Band standard deviations of a spectrum.

    Attributes
    ----------
    d1_m, d2_m : float
        Standard deviation [m] in the D1 and D2 bands.
    convention : str
        The spectrum's convention (the numbers depend on it).
    bands_m : dict
        {"d1": (lambda_min, lambda_max), "d2": (...)} [m].
    """

    d1_m: float
    d2_m: float
    convention: str
    bands_m: dict

    def as_dict(self) -> dict:
        """The ``quality`` / ``track_quality`` object of the JSON outputs (SI: metres)."""
        return {"d1_m": self.d1_m, "d2_m": self.d2_m,
                "bands_m": {k: [float(v) for v in b] for k, b in self.bands_m.items()},
                "convention": self.convention, "bands_source": BANDS_SOURCE}

    def summary(self) -> str:
        """One line in millimetres for the tables."""
        d1, d2 = self.bands_m["d1"], self.bands_m["d2"]
        return (f"track quality: sigma D1 ({d1[0]:g}-{d1[1]:g} m) {self.d1_m * 1e3:.4g} mm, "
                f"D2 ({d2[0]:g}-{d2[1]:g} m) {self.d2_m * 1e3:.4g} mm, convention '{self.convention}' "
                "(EN 13848 bands as recalled)")


def track_quality(psd: TrackPSD, d1_band_m=D1_BAND_M, d2_band_m=D2_BAND_M) -> TrackQuality:
    """The D1 and D2 standard deviations [m] of a spectrum (bands default to :data:`QUALITY_BANDS_M`)."""
    return TrackQuality(band_sigma(psd, d1_band_m), band_sigma(psd, d2_band_m), psd.convention,
                        {"d1": tuple(d1_band_m), "d2": tuple(d2_band_m)})


def scale_to_sigma(psd: TrackPSD, sigma_target_m: float, band_m=D1_BAND_M) -> ScaledPSD:
    """``psd`` scaled by a constant factor so that its standard deviation in ``band_m`` is the target.

    factor = (sigma_target / sigma_band(psd))^2 multiplies the PSD (every
    standard deviation, in any band, then scales by sqrt(factor)).

    Parameters
    ----------
    psd : TrackPSD
    sigma_target_m : float
        Target standard deviation [m], > 0.
    band_m : (float, float)
        The wavelength band of the target [m] (default D1).

    Raises
    ------
    InputError
        A target that is not finite and > 0, or a spectrum without power in the band.
    """
    if isinstance(sigma_target_m, bool) or not (isinstance(sigma_target_m, (int, float))
                                                and math.isfinite(sigma_target_m) and sigma_target_m > 0):
        raise InputError(f"target standard deviation {sigma_target_m!r} m must be finite and > 0")
    sigma = band_sigma(psd, band_m)
    if not sigma > 0:
        raise InputError(f"spectrum {psd.name!r} has no power in the wavelength band {tuple(band_m)!r} m: "
                         "it cannot be scaled to a standard deviation there")
    ratio = float(sigma_target_m) / sigma
    if not (ratio < 1e150 and ratio > 1e-150):  # its square, the PSD factor, must stay a finite number
        raise InputError(f"target standard deviation {sigma_target_m!r} m is {ratio:.3g} times the spectrum's "
                         f"{sigma:.3g} m in {tuple(band_m)!r} m: the PSD factor would not be a finite number")
    return ScaledPSD(psd, ratio ** 2, float(sigma_target_m), tuple(band_m))


def track_scale(psd: TrackPSD) -> dict | None:
    """The ``track_scale`` object of the JSON outputs: target [m] and PSD factor, or None when unscaled."""
    if not isinstance(psd, ScaledPSD):
        return None
    return {"sigma_d1_target_m": psd.sigma_target_m or None, "psd_factor": psd.factor,
            "band_m": [float(v) for v in psd.target_band_m]}


def quality_report(psd: TrackPSD) -> dict:
    """``{"track_quality": ..., "track_scale": ...}`` for the predict and simulate JSON."""
    return {"track_quality": track_quality(psd).as_dict(), "track_scale": track_scale(psd)}


def report_lines(psd: TrackPSD) -> list[str]:
    """The table lines of :func:`quality_report` (millimetres)."""
    lines = [track_quality(psd).summary()]
    if isinstance(psd, ScaledPSD):
        lines.append(f"track PSD scaled by {psd.factor:.6g} to sigma D1 = {psd.sigma_target_m * 1e3:.4g} mm "
                     "(track.sigma_d1_m)")
    return lines
