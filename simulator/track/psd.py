"""Track-irregularity power spectral densities and their conventions.

Two readings of the same formula are in use, and a factor pi separates them
(``docs/model.md``, "PSD conventions"):

``paper``
    The reading of eq. (18): a track with PSD S(Omega) has variance
    (1/pi) * integral_0^inf S(Omega) dOmega. Equivalently S is the Fourier
    transform of the autocorrelation, integral R(xi) exp(-i Omega xi) dxi.
``one-sided``
    The common engineering reading: variance = integral_0^inf S(Omega) dOmega,
    i.e. S is already a one-sided PSD per rad/m.

Every PSD object carries its convention, and converts to the unambiguous forms:

=======================================  ===========================  ===================
quantity                                 ``paper``                    ``one-sided``
=======================================  ===========================  ===================
one-sided per rad/m  [m^2/(rad/m)]       S / pi                       S
one-sided per cycle/m [m^2/(cycle/m)]    2 S(2 pi n)                  2 pi S(2 pi n)
time PSD G(omega), eq. (15) [m^2 s/rad]  S(omega/V) / V               S(omega/V) / V
one-sided per Hz (welch) [m^2/Hz]        2 G(2 pi f)                  2 pi G(2 pi f)
=======================================  ===========================  ===================
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from simulator.errors import InputError

CONVENTIONS = ("paper", "one-sided")

#: Factor c in variance = (1 / c) * integral_0^inf S dOmega, per convention.
_VARIANCE_DIVISOR = {"paper": math.pi, "one-sided": 1.0}

#: ORE B176 alignment spectrum, eq. (14) of the paper: corner wavenumbers
#: Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m; A [rad m] for low and high
#: irregularity (section 2.3 of the paper).
ORE_OMEGA_C = 0.8246
ORE_OMEGA_R = 0.0206
ORE_ALIGNMENT_A = {"low": 2.119e-7, "high": 6.125e-7}


def check_convention(convention: str) -> str:
    """Return ``convention`` if it is known, else raise :class:`InputError`."""
    if convention not in CONVENTIONS:
        raise InputError(f"convention {convention!r} is not one of: {', '.join(CONVENTIONS)}")
    return convention


def convert_density(S, from_convention: str, to_convention: str) -> np.ndarray:
    """The density values of one physical spectrum rewritten from one convention into another.

    Not :meth:`TrackPSD.with_convention` (which re-reads the same numbers and so
    changes the variance by pi): here the variance is kept, S_to = S_from c_to / c_from.

    Parameters
    ----------
    S : array_like
        PSD values [m^2/(rad/m)] read in ``from_convention``.
    from_convention, to_convention : {"paper", "one-sided"}
    """
    c_from = _VARIANCE_DIVISOR[check_convention(from_convention)]
    c_to = _VARIANCE_DIVISOR[check_convention(to_convention)]
    S = np.asarray(S, dtype=float)
    return S if c_from == c_to else S * (c_to / c_from)


class TrackPSD:
    """A spatial PSD S(Omega) [m^2/(rad/m)] in a named convention.

    Subclasses implement :meth:`__call__` and, where it has a closed form,
    :meth:`band_integral`.
    """

    name: str = "psd"
    convention: str = "paper"
    unit = "m^2/(rad/m)"

    def __call__(self, Omega):  # pragma: no cover - abstract
        raise NotImplementedError

    def band_integral(self, Omega_lo: float, Omega_hi: float) -> float:
        """integral_{Omega_lo}^{Omega_hi} S dOmega [m^2], numerically (quad)."""
        from scipy.integrate import quad

        return float(quad(self, Omega_lo, Omega_hi, limit=400, epsrel=1e-12)[0])

    def variance(self, Omega_lo: float = 0.0, Omega_hi: float = math.inf) -> float:
        """Exact variance [m^2] of the alignment restricted to a wavenumber band [rad/m]."""
        if not (0.0 <= Omega_lo < Omega_hi):
            raise InputError(f"wavenumber band ({Omega_lo!r}, {Omega_hi!r}) rad/m must satisfy 0 <= low < high")
        return self.band_integral(Omega_lo, Omega_hi) / _VARIANCE_DIVISOR[self.convention]

    def one_sided_per_rad(self, Omega):
        """One-sided PSD per rad/m [m^2/(rad/m)]: integrates over [0, inf) to the variance."""
        return np.asarray(self(Omega)) / _VARIANCE_DIVISOR[self.convention]

    def one_sided_per_cycle(self, n):
        """One-sided PSD per cycle/m [m^2/(cycle/m)] at spatial frequency n [cycle/m]."""
        n = np.asarray(n, dtype=float)
        return 2.0 * math.pi * self.one_sided_per_rad(2.0 * math.pi * n)

    def temporal(self, omega, V: float):
        """Time PSD G(omega) = S(omega / V) / V of eq. (15), same convention [m^2 s/rad].

        Parameters
        ----------
        omega : array_like
            Angular frequency [rad/s].
        V : float
            Speed [m/s].
        """
        return np.asarray(self(np.asarray(omega, dtype=float) / V)) / V

    def one_sided_per_hz(self, f, V: float):
        """One-sided PSD per Hz [m^2/Hz] of the alignment seen at speed V: what welch estimates."""
        f = np.asarray(f, dtype=float)
        return 2.0 * math.pi * self.one_sided_per_rad(2.0 * math.pi * f / V) / V

    def with_convention(self, convention: str) -> "TrackPSD":
        """The same formula read in another convention (variance changes by pi)."""
        return dataclasses.replace(self, convention=check_convention(convention))

    def autocovariance(self, xi) -> np.ndarray:
        """Autocovariance R(xi) = int_0^inf S1(Omega) cos(Omega xi) dOmega [m^2] (numerical quadrature)."""
        from scipy.integrate import quad

        xi = np.atleast_1d(np.abs(np.asarray(xi, dtype=float)))
        f = lambda W, x: float(self.one_sided_per_rad(W)) * np.cos(W * x)  # noqa: E731
        return np.array([quad(f, 0.0, np.inf, args=(x,), limit=400)[0] for x in xi])

    def shaping_filter(self):
        """The spectrum's rational shaping filter (:class:`ShapingFilter`), or None if it has none.

        The ``filter`` synthesis needs one; a spectrum without it is synthesised
        by the ``spectral`` method only.
        """
        return None


@dataclasses.dataclass(frozen=True)
class ShapingFilter:
    """A two-real-pole spatial shaping filter h(s) = g / ((s + p_1)(s + p_2)) driven by unit white noise.

    With w of one-sided PSD 1/pi per rad/m (E[w(x) w(x')] = delta(x - x')) the
    output has the one-sided PSD ``|h(i Omega)|^2`` / pi per rad/m.

    Attributes
    ----------
    poles : (float, float)
        p_1 < p_2 [rad/m].
    gain : float
        g [m^(1/2) rad^2/m^2].
    """

    poles: tuple[float, float]
    gain: float


@dataclasses.dataclass(frozen=True)
class OREPSD(TrackPSD):
    """ORE B176 form, eq. (14): S = A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)).

    Parameters
    ----------
    A : float
        Level coefficient [rad m] (m^2/(rad/m) once multiplied by the dimensionless ratio).
    Omega_c, Omega_r : float
        Corner wavenumbers [rad/m].
    convention : {"paper", "one-sided"}
        How the variance is read from S (module docstring).
    name, level : str
        Labels for output files.
    """

    A: float = ORE_ALIGNMENT_A["low"]
    Omega_c: float = ORE_OMEGA_C
    Omega_r: float = ORE_OMEGA_R
    convention: str = "paper"
    name: str = "ore-alignment"
    level: str = "low"

    def __post_init__(self) -> None:
        check_convention(self.convention)
        for key in ("A", "Omega_c", "Omega_r"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"PSD parameter {key} = {v!r} must be finite and > 0")
        if self.Omega_r >= self.Omega_c:
            raise InputError(f"Omega_r = {self.Omega_r!r} must be below Omega_c = {self.Omega_c!r} rad/m")

    def __call__(self, Omega):
        W2 = np.square(np.asarray(Omega, dtype=float))
        return self.A * self.Omega_c**2 / ((W2 + self.Omega_r**2) * (W2 + self.Omega_c**2))

    def band_integral(self, Omega_lo: float, Omega_hi: float) -> float:
        """Closed form: A Oc^2/(Oc^2-Or^2) [atan(W/Or)/Or - atan(W/Oc)/Oc] between the limits."""
        Oc, Or = self.Omega_c, self.Omega_r

        def F(W: float) -> float:
            return (math.atan(W / Or) / Or - math.atan(W / Oc) / Oc) if math.isfinite(W) else \
                (math.pi / 2) * (1 / Or - 1 / Oc)

        return self.A * Oc**2 / (Oc**2 - Or**2) * (F(Omega_hi) - F(Omega_lo))

    def autocovariance(self, xi) -> np.ndarray:
        """Autocovariance R(xi) [m^2] in the PSD's convention, closed form.

        ::

            R(xi) = int_0^inf S1(Omega) cos(Omega xi) dOmega
                  = (A_eff Oc^2 / (Oc^2 - Or^2)) (pi/2) [exp(-Or |xi|)/Or - exp(-Oc |xi|)/Oc].
        """
        xi = np.abs(np.asarray(xi, dtype=float))
        Oc, Or = self.Omega_c, self.Omega_r
        A1 = float(self.one_sided_per_rad(0.0)) * Or**2  # = A_eff with S1(0) = A_eff / Or^2
        return A1 * Oc**2 / (Oc**2 - Or**2) * (math.pi / 2) * (np.exp(-Or * xi) / Or - np.exp(-Oc * xi) / Oc)

    def shaping_filter(self) -> ShapingFilter:
        """The spatial shaping filter h(s) = g / ((s + Omega_r)(s + Omega_c)) of this PSD.

        w is unit-intensity white noise, E[w(x) w(x')] = delta(x - x'), whose
        one-sided PSD per rad/m is 1/pi; eta = h * w then has the one-sided PSD
        ``|h|^2`` / pi, which equals :meth:`one_sided_per_rad` when
        g^2 = pi A Omega_c^2 / c (c = pi for ``paper``, 1 for ``one-sided``).
        """
        Oc, Or = self.Omega_c, self.Omega_r
        g = math.sqrt(math.pi * self.A * Oc**2 / _VARIANCE_DIVISOR[self.convention])
        return ShapingFilter((Or, Oc), g)

    def state_space_filter(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The shaping filter as dz/dx = F z + G w(x), eta = H z: (F (2, 2) [1/m], G (2,), H (2,))."""
        sf = self.shaping_filter()
        Or, Oc = sf.poles
        return np.array([[-Or, 0.0], [1.0, -Oc]]), np.array([sf.gain, 0.0]), np.array([0.0, 1.0])


@dataclasses.dataclass(frozen=True)
class TabulatedPSD(TrackPSD):
    """A user-defined PSD from a function or a two-column table (Omega [rad/m], S).

    Between table points S is interpolated log-log; outside the table it is zero.
    """

    Omega: np.ndarray | None = None
    S: np.ndarray | None = None
    function: Callable | None = None
    convention: str = "paper"
    name: str = "user"
    level: str = "user"

    def __post_init__(self) -> None:
        check_convention(self.convention)
        if self.function is None:
            if self.Omega is None or self.S is None:
                raise InputError("a tabulated PSD needs both Omega and S columns, or a function")
            W, S = np.asarray(self.Omega, float), np.asarray(self.S, float)
            if W.ndim != 1 or W.shape != S.shape or W.size < 2:
                raise InputError("a tabulated PSD needs two columns of equal length >= 2")
            if not np.all(np.isfinite(W)) or not np.all(np.isfinite(S)):
                raise InputError("a tabulated PSD has a non-finite value")
            if np.any(W <= 0) or np.any(np.diff(W) <= 0):
                raise InputError("tabulated PSD wavenumbers must be > 0 and strictly increasing")
            if np.any(S <= 0):
                raise InputError("tabulated PSD values must be > 0 (log-log interpolation)")
            object.__setattr__(self, "Omega", W)
            object.__setattr__(self, "S", S)

    def __call__(self, Omega):
        W = np.asarray(Omega, dtype=float)
        if self.function is not None:
            return np.asarray(self.function(W), dtype=float)
        out = np.exp(np.interp(np.log(np.maximum(W, 1e-300)), np.log(self.Omega), np.log(self.S)))
        return np.where((W >= self.Omega[0]) & (W <= self.Omega[-1]), out, 0.0)

    @classmethod
    def from_table(cls, Omega, S, table_convention: str, convention: str, name: str = "tabulated",
                   level: str = "tabulated") -> "TabulatedPSD":
        """A table whose values are read in ``table_convention``, as a PSD in ``convention``.

        The values are converted (:func:`convert_density`), so the variance is
        the table's whatever ``convention`` is: a file that says how it is read
        cannot lose a factor pi to the scenario's convention.
        """
        return cls(np.asarray(Omega, dtype=float), convert_density(S, table_convention, convention),
                   convention=check_convention(convention), name=name, level=level)

    def band_integral(self, Omega_lo: float, Omega_hi: float) -> float:
        """integral S dOmega over a band [m^2]: exact for the log-log interpolated table.

        Between two points S is a power law S_i (Omega / Omega_i)^p, whose integral
        from a to b is S(a) a (exp(q L) - 1) / q, q = p + 1, L = ln(b / a)
        (L when q = 0). A PSD given as a function is integrated numerically.
        """
        if self.function is not None:
            return super().band_integral(Omega_lo, Omega_hi)
        W, S = self.Omega, self.S
        a = np.clip(W[:-1], Omega_lo, Omega_hi)  # each segment clipped to the band
        b = np.clip(W[1:], Omega_lo, Omega_hi)
        k = b > a  # segments outside the band contribute nothing (and must not overflow)
        W0, S0, a, b = W[:-1][k], S[:-1][k], a[k], b[k]
        p = np.log(S[1:][k] / S0) / np.log(W[1:][k] / W0)
        q, L = p + 1.0, np.log(b / a)
        growth = np.where(q == 0.0, L, np.expm1(q * L) / np.where(q == 0.0, 1.0, q))
        return float(np.sum(S0 * (a / W0) ** p * a * growth))


@dataclasses.dataclass(frozen=True)
class ScaledPSD(TrackPSD):
    """A PSD multiplied by a constant factor: S(Omega) = factor * S_base(Omega).

    Every variance scales by ``factor``, every standard deviation by
    sqrt(factor); name, level and convention are the base's. Made by
    :func:`simulator.track.quality.scale_to_sigma` (``track.sigma_d1_m``).

    Attributes
    ----------
    base : TrackPSD
        The unscaled spectrum.
    factor : float
        PSD factor [1], finite and > 0.
    sigma_target_m : float
        The band standard deviation [m] the factor was chosen for (0: none).
    target_band_m : tuple of float
        (lambda_min, lambda_max) [m] of that band (empty when none).
    """

    base: TrackPSD
    factor: float
    sigma_target_m: float = 0.0
    target_band_m: tuple = ()

    def __post_init__(self) -> None:
        if not isinstance(self.base, TrackPSD):
            raise InputError(f"a scaled PSD needs a TrackPSD to scale, not {self.base!r}")
        f = self.factor
        if isinstance(f, bool) or not isinstance(f, (int, float)) or not (math.isfinite(f) and f > 0):
            raise InputError(f"PSD scale factor {f!r} must be finite and > 0")

    @property
    def name(self) -> str:
        return self.base.name

    @property
    def level(self) -> str:
        return self.base.level

    @property
    def convention(self) -> str:
        return self.base.convention

    def __call__(self, Omega):
        return self.factor * np.asarray(self.base(Omega), dtype=float)

    def band_integral(self, Omega_lo: float, Omega_hi: float) -> float:
        """factor times the base's band integral [m^2] (closed form where the base has one)."""
        return self.factor * self.base.band_integral(Omega_lo, Omega_hi)

    def autocovariance(self, xi) -> np.ndarray:
        """factor times the base's autocovariance R(xi) [m^2]."""
        return self.factor * np.asarray(self.base.autocovariance(xi))

    def shaping_filter(self) -> ShapingFilter | None:
        """The base's filter with its gain times sqrt(factor) (``|h|^2`` scales as the PSD), or None."""
        sf = self.base.shaping_filter()
        return None if sf is None else ShapingFilter(sf.poles, sf.gain * math.sqrt(self.factor))

    def with_convention(self, convention: str) -> "ScaledPSD":
        """The base re-read in another convention, same factor (the target no longer holds: dropped)."""
        return ScaledPSD(self.base.with_convention(convention), self.factor)


@dataclasses.dataclass(frozen=True)
class Spectrum:
    """A shipped track spectrum: its name, levels and how to build its PSD.

    Attributes
    ----------
    name : str
        ``track.psd`` / ``--psd``.
    description, source : str
        For ``--help`` and the docs; ``source`` is where the constants come from.
    levels : dict of str to dict
        Level name -> keyword arguments of ``factory`` (the level table).
    factory : callable
        ``factory(convention=..., name=..., level=..., **levels[level]) -> TrackPSD``.
    """

    name: str
    description: str
    source: str
    levels: dict
    factory: Callable

    def psd(self, level: str, convention: str) -> TrackPSD:
        if level not in self.levels:
            raise InputError(f"unknown level {level!r} for spectrum {self.name}; known: {', '.join(self.levels)}")
        return self.factory(convention=check_convention(convention), name=self.name, level=level,
                            **self.levels[level])


#: The shipped spectra by name (``track.psd``). Adding one is one entry here plus its tests.
SPECTRA: dict[str, Spectrum] = {
    "ore-alignment": Spectrum(
        name="ore-alignment",
        description="ORE B176 lateral alignment, eq. (14): A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))",
        source="the paper, section 2.3 (ORE B176): Omega_c = 0.8246, Omega_r = 0.0206 rad/m, "
               "A = 2.119e-7 (low) or 6.125e-7 (high) rad m",
        levels={lvl: {"A": a} for lvl, a in ORE_ALIGNMENT_A.items()},
        factory=lambda **kw: OREPSD(**kw)),
}


def get_spectrum(name: str) -> Spectrum:
    """The :class:`Spectrum` of a name; an unknown one is an :class:`InputError` listing the known ones."""
    try:
        return SPECTRA[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown spectrum {name!r}; known: {', '.join(SPECTRA)}") from None


def get_psd(name: str = "ore-alignment", level: str = "low", convention: str = "paper") -> TrackPSD:
    """A shipped spectrum by name (``--psd``), level and convention.

    Parameters
    ----------
    name : str
        One of :data:`SPECTRA`.
    level : str
        A level of the spectrum's table; for the ORE alignment "low" or "high",
        A = 2.119e-7 or 6.125e-7 rad m (section 2.3 of the paper).
    convention : {"paper", "one-sided"}
    """
    check_convention(convention)
    return get_spectrum(name).psd(level, convention)
