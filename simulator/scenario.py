"""Scenario files: TOML in, validated settings out.

The schema is :data:`SCHEMA`, documented for users in ``scenarios/README.md``.
Every key has a dotted name (``track.level``); a bare vehicle-parameter name is
shorthand for ``vehicle.NAME`` in overrides (``--set k_x=10e6``).
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Callable

from simulator.engine.methods import METHODS
from simulator.errors import InputError
from simulator.model.outputs import DEFAULT_OUTPUTS, resolve_outputs
from simulator.model.parameters import MAGNITUDE_RANGE, PARAMETER_INFO, BogieParameters, magnitude_range
from simulator.model.vehicles import DEFAULT_VEHICLE, VEHICLES
from simulator.track.psd import CONVENTIONS, SPECTRA

#: Name of the built-in default scenario (package data, same text as scenarios/y32-200kmh.toml).
DEFAULT_SCENARIO = "y32-200kmh.toml"


def _positive(v: float) -> bool:
    return math.isfinite(v) and v > 0


def _non_negative(v: float) -> bool:
    return math.isfinite(v) and v >= 0


@dataclasses.dataclass(frozen=True)
class Key:
    """One scenario key: its type, default, check and description."""

    type: type | tuple
    default: Any
    check: Callable[[Any], bool] | None = None
    accepted: str = ""
    doc: str = ""


def _choice(options) -> tuple[Callable[[Any], bool], str]:
    return (lambda v: v in options), "one of " + ", ".join(map(str, options))


def _outputs_ok(v) -> bool:
    # The names are checked against the chosen vehicle's outputs once the scenario is complete (_finish).
    return isinstance(v, str) or all(isinstance(x, str) for x in v)


def _all_levels() -> tuple[str, ...]:
    out = []
    for spec in SPECTRA.values():
        out += [lvl for lvl in spec.levels if lvl not in out]
    return tuple(out)


def _band(v) -> bool:
    return (isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
            for x in v) and 0 <= v[0] < v[1] and math.isfinite(v[1]))


_num = (int, float)

#: The scenario schema: dotted key -> Key. ``None`` defaults mean "derived at run time".
SCHEMA: dict[str, Key] = {
    "speed_km_h": Key(_num, 200.0, _positive, "a number > 0", "forward speed [km/h]"),
    "track.psd": Key(str, "ore-alignment", *_choice(tuple(SPECTRA) + ("measured", "tabulated")),
                     "spectrum name (measured: a profile file, track.file; the prediction assumes ore-alignment; "
                     "tabulated: a PSD table, track.psd_file)"),
    "track.level": Key(str, "low", *_choice(_all_levels()),
                       "irregularity level of the spectrum (ignored by a tabulated one)"),
    "track.convention": Key(str, "paper", *_choice(CONVENTIONS), "PSD convention"),
    "track.method": Key(str, "spectral", *_choice(("spectral", "filter")),
                        "synthesis: FFT spectral representation or shaping filter"),
    "track.amplitudes": Key(str, "deterministic", *_choice(("deterministic", "random")),
                            "spectral method: sqrt(2 S dOmega) amplitudes, or Rayleigh (exactly Gaussian)"),
    "track.wavelength_min_m": Key(_num, 0.5, _positive, "a number > 0", "shortest wavelength synthesised [m]"),
    "track.wavelength_max_m": Key(_num, 1000.0, _positive, "a number > 0", "longest wavelength synthesised [m]"),
    "track.file": Key(str, "", None, "a path", "measured profile (CSV x_m,eta_m or HDF5) when psd = 'measured'"),
    "track.psd_file": Key(str, "", None, "a path",
                          "PSD table (CSV wavenumber_rad_m,psd_m2_per_rad_m with a '# convention = ...' line) "
                          "when psd = 'tabulated'"),
    "track.sigma_d1_m": Key(_num, 0.0, _non_negative, "a number >= 0 (0: not set)",
                            "target alignment standard deviation in the D1 band (3-25 m): the PSD is scaled to "
                            "it; 0 leaves it as it is [m]"),
    "simulation.method": Key(str, "rk4", *_choice(tuple(METHODS)), "time integrator"),
    "simulation.outputs": Key((str, list), list(DEFAULT_OUTPUTS), _outputs_ok,
                              'output names (a list or comma-separated), or "all"',
                              "outputs computed and stored (simulator.model.outputs)"),
    "simulation.dt_s": Key(_num, 0.0, _non_negative, "a number >= 0 (0: automatic)", "time step [s]"),
    "simulation.duration_s": Key(_num, 60.0, _positive, "a number > 0", "recorded duration [s]"),
    "simulation.warm_up_s": Key((str, int, float), "auto",
                                lambda v: v == "auto" if isinstance(v, str) else (math.isfinite(v) and v >= 0),
                                'a number >= 0, or "auto"', "transient discarded before recording [s]"),
    "simulation.realisations": Key(int, 64, lambda v: v >= 1, "an integer >= 1", "ensemble size"),
    "simulation.seed": Key(int, 1, lambda v: v >= 0, "an integer >= 0", "root seed (numpy SeedSequence)"),
    "simulation.band_hz": Key(list, [0.0, 20.0], _band, "[low, high] with 0 <= low < high", "statistics band [Hz]"),
    "simulation.allow_large": Key(bool, False, None, "true or false",
                                  "run beyond the work, memory and disk limits (simulator.engine.resources)"),
}
_CONTACT = {
    "contact.creep_law": Key(str, "linear", *_choice(("linear", "vermeulen-johnson", "polach")),
                             "creep-force law: linear (the paper), or saturated at mu Q (docs/model.md)"),
    "contact.friction_coefficient": Key(_num, 0.3, _positive, "a number > 0", "wheel-rail friction coefficient mu [1]"),
    "contact.polach_k_a": Key(_num, 1.0, _positive, "a number > 0", "Polach's reduction factor in the adhesion area [1]"),
    "contact.polach_k_s": Key(_num, 1.0, _positive, "a number > 0", "Polach's reduction factor in the slip area [1]"),
    "contact.flange_contact": Key(bool, False, None, "true or false", "flange contact: a dead-band spring"),
    "contact.flange_clearance_m": Key(_num, 0.0075, _non_negative, "a number >= 0",
                                      "flange clearance delta [m]"),
    "contact.flange_stiffness_n_m": Key(_num, 15e6, _non_negative, "a number >= 0", "flange stiffness k_f [N/m]"),
    "contact.profiles": Key(bool, False, None, "true or false",
                            "drive the nonlinear contact by wheel and rail profiles' contact geometry "
                            "(docs/contact-geometry.md) instead of a cone and a dead-band flange"),
    "contact.wheel_profile": Key(str, "", None, "a path",
                                 'wheel profile file, SIMPACK .prw or CSV ("": the shipped S1002)'),
    "contact.rail_profile": Key(str, "", None, "a path",
                                'rail profile file, SIMPACK .prr or CSV ("": the shipped UIC60, canted 1:40)'),
    "contact.track_gauge_m": Key(_num, 1.435, _positive, "a number > 0",
                                 "track gauge of the profiles' set-up [m], 14 mm below the rail top"),
    "contact.flange_back_m": Key(_num, 1.360, _positive, "a number > 0",
                                 "distance between the wheels' flange backs [m]"),
    "contact.rail_inclination": Key(str, "0", None, 'a ratio "1:N" or "0"',
                                    'cant applied to the rail profile as read ("0": as given)'),
    "contact.conicity_amplitude_m": Key(_num, 0.0, lambda v: 0 <= v <= 0.012, "a number in [0, 0.012]",
                                        "> 0: the linear model's gamma_e is the profiles' equivalent conicity at "
                                        "this amplitude [m]; 0: the vehicle's gamma_e"),
}
SCHEMA.update(_CONTACT)
_ASSESSMENT = {
    "assessment.alpha": Key(_num, 1.0, lambda v: 0 < v <= 1, "a number in (0, 1]",
                            "alpha of the Sigma Y limit: 1 passenger vehicles and locomotives, 0.85 freight wagons"),
    "assessment.window_m": Key(_num, 100.0, _positive, "a number > 0", "sliding r.m.s. window length [m]"),
    "assessment.step_m": Key(_num, 10.0, _positive, "a number > 0", "step between sliding windows [m]"),
    "assessment.band_half_width_hz": Key(_num, 2.0, _positive, "a number > 0",
                                         "half width of the band-pass around f0 [Hz]"),
    "assessment.filter_order": Key(int, 2, lambda v: 1 <= v <= 8, "an integer from 1 to 8",
                                   "Butterworth band-pass order per pass (applied forward and backward)"),
}
SCHEMA.update(_ASSESSMENT)
def _parameter_key(name: str, unit: str, doc: str, kind: str) -> Key:
    lo, hi = magnitude_range(name)
    zero = kind != "positive"
    return Key(_num, getattr(BogieParameters(), name),
               lambda v: math.isfinite(v) and (lo <= v <= hi or (zero and v == 0.0)),
               f"a number from {lo:.3g} to {hi:.3g} {unit}" + (" or 0" if zero else "")
               + f" (a factor {MAGNITUDE_RANGE:.0e} around the Y32's)", f"{doc} [{unit}]")


#: ``vehicle.model = "custom"``: the scenario describes the vehicle itself (``[[vehicle.bodies]]``,
#: ``[[vehicle.elements]]``, ``[[vehicle.wheelsets]]``, ``[[vehicle.points]]``; scenarios/README.md).
CUSTOM_VEHICLE = "custom"
SCHEMA["vehicle.model"] = Key(str, DEFAULT_VEHICLE, *_choice(tuple(VEHICLES) + (CUSTOM_VEHICLE,)),
                              "the built-in vehicle (bogie vehicles lists them; its parameters are vehicle.NAME), "
                              "or custom: the scenario's own bodies, elements, wheelsets and points")


def _tables(v) -> bool:
    return isinstance(v, list) and all(isinstance(x, dict) for x in v)


for _key, _doc in (("bodies", "bodies: name, mass, yaw_inertia, roll_inertia, coordinates, gravity_height_m, kind"),
                   ("elements", "elements: name, kind, body_a, point_a, body_b, point_b, axis, stiffness, damping"),
                   ("wheelsets", "wheelsets: name, body, x_m, e, r, gamma_e, kappa, Q"),
                   ("points", "acceleration outputs: name, body, point, location, long_name")):
    SCHEMA[f"vehicle.{_key}"] = Key(list, [], _tables, "an array of tables", f"(model = custom) the {_doc}")
SCHEMA["vehicle.default_outputs"] = Key(list, [], lambda v: all(isinstance(x, str) for x in v),
                                        "a list of output names", "(model = custom) the outputs computed by default")
_CUSTOM_KEYS = {f"vehicle.{k}" for k in ("bodies", "elements", "wheelsets", "points", "default_outputs")}
for _name, (_unit, _doc, _kind) in PARAMETER_INFO.items():
    SCHEMA[f"vehicle.{_name}"] = _parameter_key(_name, _unit, _doc, _kind)


def _vehicle_key(unit: str, doc: str, kind: str, default: float) -> Key:
    check, accepted = {"positive": (_positive, "a number > 0"), "non-negative": (_non_negative, "a number >= 0"),
                       "finite": (math.isfinite, "a finite number")}[kind]
    return Key(_num, default, check, f"{accepted} [{unit}]", f"{doc} [{unit}]")


#: Parameters of the other built-in vehicles (the coach's carbody and secondary suspension).
VEHICLE_KEYS: dict[str, set] = {name: {f"vehicle.{k}" for k in vt.parameters} for name, vt in VEHICLES.items()}
VEHICLE_KEYS[CUSTOM_VEHICLE] = _CUSTOM_KEYS
for _vt in VEHICLES.values():
    for _name, (_unit, _doc, _kind, _default) in _vt.parameters.items():
        if f"vehicle.{_name}" not in SCHEMA:
            SCHEMA[f"vehicle.{_name}"] = _vehicle_key(_unit, _doc, _kind, _default)
#: Every bare parameter name (``--set c_yd=0`` means ``vehicle.c_yd``).
VEHICLE_PARAMETERS = tuple(k.split(".", 1)[1] for k in SCHEMA if k.startswith("vehicle.") and k != "vehicle.model"
                           and k not in _CUSTOM_KEYS)

TABLES = ("vehicle", "track", "simulation", "contact", "assessment", "sweep")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    values : dict
        Every schema key (dotted) with its value, defaults filled in.
    sweep : dict
        The raw ``[sweep]`` table (validated by the sweep module), or empty.
    source : str
        Where it came from (a path, or "built-in").
    """

    values: dict[str, Any]
    sweep: dict[str, Any] = dataclasses.field(default_factory=dict)
    source: str = "built-in"
    #: False for a scenario read from a file's attributes (a run file's): it may not open the
    #: files it names (track.file, track.psd_file), which could be anything on this machine.
    opens_files: bool = True
    #: The table of a tabulated spectrum stored with the scenario (a run file's ``track_psd_table``):
    #: used instead of ``track.psd_file``, which a file's scenario may not open.
    psd_table: Any = None

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    @property
    def vehicle_name(self) -> str:
        """``vehicle.model``: the built-in vehicle's name."""
        return self.values.get("vehicle.model", DEFAULT_VEHICLE)

    @property
    def vehicle(self) -> BogieParameters:
        """The paper's bogie parameters (``vehicle.model = "y32-bogie"``).

        Raises
        ------
        InputError
            For another vehicle: the commands that read this run the paper's bogie only
            (:attr:`vehicle_model` is any vehicle's).
        """
        if self.vehicle_name != DEFAULT_VEHICLE:
            raise InputError(f"{self.source}: vehicle.model = {self.vehicle_name!r}: this command runs the paper's "
                             f"bogie ({DEFAULT_VEHICLE}) only (the paper's figures are of the paper's bogie); "
                             "every other command takes any vehicle")
        p = BogieParameters.from_mapping(
            {k.split(".", 1)[1]: v for k, v in self.values.items() if k in VEHICLE_KEYS[DEFAULT_VEHICLE]})
        # contact.conicity_amplitude_m > 0: gamma_e from the profiles' equivalent conicity
        return self.contact.with_conicity(p) if self.values.get("contact.conicity_amplitude_m") else p

    @property
    def vehicle_model(self):
        """The vehicle of the model layer: the paper's :class:`BogieParameters` for ``y32-bogie`` (its
        closed-form matrices, the paper's numbers to the bit), else the built-in
        :class:`~simulator.model.vehicle.Vehicle` with the scenario's parameters."""
        if self.vehicle_name == DEFAULT_VEHICLE:
            return self.vehicle
        if self.vehicle_name == CUSTOM_VEHICLE:
            v = custom_vehicle(self.values, self.source)
        else:
            v = VEHICLES[self.vehicle_name].make(self.vehicle_parameters)
        return self.contact.with_conicity(v) if self.values.get("contact.conicity_amplitude_m") else v

    @property
    def outputs(self) -> tuple:
        """``simulation.outputs`` resolved against the vehicle's outputs (:class:`~simulator.model.outputs.Output`);
        another vehicle than the paper's bogie, with the paper's default selection, gets its own default."""
        value = self.values["simulation.outputs"]
        if self.vehicle_name == DEFAULT_VEHICLE:
            return resolve_outputs(value)
        from simulator.model.vehicle import VehicleModel

        model = VehicleModel(self.vehicle_model)
        return model.resolve_outputs(None if value == list(DEFAULT_OUTPUTS) else value)

    @property
    def vehicle_parameters(self) -> dict:
        """``{symbol: value}`` of the chosen vehicle's parameters."""
        keys = VEHICLE_KEYS[self.vehicle_name]
        return {k.split(".", 1)[1]: v for k, v in self.values.items() if k in keys}

    @property
    def contact(self):
        """The wheel-rail contact (:class:`simulator.model.contact.Contact`) of ``[contact]``."""
        from simulator.model.contact import Contact

        from simulator.io.profiles import with_profiles

        for key in ("contact.wheel_profile", "contact.rail_profile"):
            if self.values.get(key) and (self.values["contact.profiles"] or self.values["contact.conicity_amplitude_m"]):
                self._may_open(key)
        return with_profiles(Contact(**{k.split(".", 1)[1]: v for k, v in self.values.items()
                                        if k.startswith("contact.")}))

    @property
    def speed_m_s(self) -> float:
        """Forward speed [m/s]."""
        return self.values["speed_km_h"] / 3.6

    def psd(self):
        """The track PSD object of this scenario (a measured track: the spectrum its prediction assumes).

        A tabulated spectrum is read from ``track.psd_file``; with ``track.sigma_d1_m`` > 0
        the spectrum is scaled (:class:`~simulator.track.psd.ScaledPSD`) so that its D1
        standard deviation is that target.
        """
        from simulator.track.psd import get_psd

        name = self.values["track.psd"]
        if name == "tabulated":
            base = self.tabulated_psd()
        else:
            base = get_psd("ore-alignment" if name == "measured" else name,
                           self.values["track.level"], self.values["track.convention"])
        target = self.values["track.sigma_d1_m"]
        if target > 0:
            from simulator.track.quality import D1_BAND_M, scale_to_sigma

            return scale_to_sigma(base, target, D1_BAND_M)
        return base  # unscaled: the very object of the registry (the default path's numbers unchanged)

    @property
    def psd_level(self) -> str:
        """The level label of the spectrum: ``track.level``, or "tabulated" (a table has no level)."""
        return "tabulated" if self.values["track.psd"] == "tabulated" else self.values["track.level"]

    def tabulated_psd(self):
        """The :class:`~simulator.track.psd.TabulatedPSD` of ``track.psd_file``, in ``track.convention``.

        The file states the convention of its numbers; they are converted to the
        scenario's (the variance is the file's whatever ``track.convention`` says).
        """
        from simulator.io.psd_table import read_psd_table
        from simulator.track.psd import TabulatedPSD

        if self.psd_table is not None:
            table = self.psd_table
        else:
            self._may_open("track.psd_file")
            table = read_psd_table(self.values["track.psd_file"])
        return TabulatedPSD.from_table(table.wavenumber, table.psd, table.convention, self.values["track.convention"])

    def measured_profile(self, max_gap_m: float | None = None):
        """The measured profile of ``track.file`` (:func:`simulator.io.measured.read_measured`)."""
        from simulator.io.measured import read_measured

        self._may_open("track.file")
        return read_measured(self.values["track.file"], max_gap_m=max_gap_m)

    def _may_open(self, key: str) -> None:
        if not self.opens_files:
            raise InputError(f"{self.source}: {key} = {self.values[key]!r} is not opened: a scenario stored in a "
                             "file may not make this program open other files; use the scenario file itself")

    def with_overrides(self, overrides: dict[str, Any]) -> "Scenario":
        """A copy with some dotted keys replaced (validated)."""
        values = dict(self.values)
        table = self.psd_table
        for key, value in overrides.items():
            key = canonical_key(key)
            values[key] = _validate(key, value, "override")
            if key == "track.psd_file":
                table = None  # another file: the stored table is not its
        return _finish(Scenario(values, dict(self.sweep), self.source, self.opens_files, table))

    def to_toml(self) -> str:
        """The full scenario as TOML text, every key written (the file's provenance)."""
        lines = [f"# bogie-hunting scenario (source: {self.source})",
                 f"speed_km_h = {toml_value(self.values['speed_km_h'])}"]
        own = VEHICLE_KEYS[self.vehicle_name] | {"vehicle.model"}
        for table in TABLES[:-1]:
            lines.append(f"\n[{table}]")
            for key, value in self.values.items():
                if key.startswith(table + ".") and (table != "vehicle" or key in own):
                    lines.append(f"{key.split('.', 1)[1]} = {toml_value(value)}")
        if self.sweep:
            lines.append("\n[sweep]")
            for key, value in self.sweep.items():
                lines.append(f"{toml_key(key)} = {toml_value(value)}")
        return "\n".join(lines) + "\n"


_CUSTOM_FIELDS = {
    "bodies": ("name", "mass", "yaw_inertia", "roll_inertia", "coordinates", "gravity_height_m", "kind",
               "angle_scale_m", "roll_scale_m"),
    "elements": ("name", "kind", "body_a", "point_a", "body_b", "point_b", "axis", "stiffness", "damping"),
    "wheelsets": ("name", "body", "x_m", "e", "r", "gamma_e", "kappa", "Q"),
    "points": ("name", "body", "point", "location", "long_name"),
}


def custom_vehicle(values: dict, source: str):
    """The :class:`~simulator.model.vehicle.Vehicle` a scenario describes (``vehicle.model = "custom"``).

    Raises
    ------
    InputError
        An unknown or missing field (naming the table and its entry), or what the description's own
        checks refuse.
    """
    from simulator.model.vehicle import AccelerationPoint, Body, Element, Vehicle, Wheelset

    made = {}
    for key, cls in (("bodies", Body), ("elements", Element), ("wheelsets", Wheelset), ("points", AccelerationPoint)):
        items = []
        for i, entry in enumerate(values[f"vehicle.{key}"]):
            unknown = sorted(set(entry) - set(_CUSTOM_FIELDS[key]))
            if unknown:
                raise InputError(f"{source}: vehicle.{key}[{i}]: unknown field {unknown[0]!r}; known: "
                                 f"{', '.join(_CUSTOM_FIELDS[key])}")
            fields = {k: (tuple(v) if isinstance(v, list) else v) for k, v in entry.items()}
            if key == "points" and "long_name" not in fields:
                fields["long_name"] = f"lateral acceleration of {fields.get('body', '?')} at {fields.get('point', '?')}"
            try:
                items.append(cls(**fields))
            except TypeError as exc:
                missing = str(exc).split(":")[-1].strip()
                raise InputError(f"{source}: vehicle.{key}[{i}] lacks a field: {missing}") from None
        made[key] = tuple(items)
    return Vehicle("custom", made["bodies"], made["elements"], made["wheelsets"], made["points"],
                   tuple(values["vehicle.default_outputs"]), description=f"described in {source}")


def toml_key(key: str) -> str:
    """A TOML key, quoted when it is not bare."""
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else '"' + key + '"'


def toml_value(v: Any) -> str:
    """A Python value as TOML text."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {v!r} as TOML")


def canonical_key(key: str) -> str:
    """Full dotted name of a key; bare vehicle parameters expand to ``vehicle.NAME``."""
    if key in VEHICLE_PARAMETERS:
        return f"vehicle.{key}"
    if key not in SCHEMA:
        raise InputError(f"unknown scenario key {key!r}{did_you_mean(key, [*SCHEMA, *VEHICLE_PARAMETERS])}; known: "
                         f"{', '.join(SCHEMA)}")
    return key


def did_you_mean(word: str, choices) -> str:
    """``" (did you mean 'k_x'?)"`` for the closest of ``choices``, or ``""``; case and underscores
    ignored, so ``kx`` finds ``k_x`` and ``KAPPA`` finds ``kappa``."""
    import difflib

    norm = {c.lower().replace("_", "").replace("-", ""): c for c in choices}
    key = str(word).lower().replace("_", "").replace("-", "")
    if key in norm:
        return f" (did you mean {norm[key]!r}?)"
    close = difflib.get_close_matches(key, list(norm), n=1, cutoff=0.75)
    return f" (did you mean {norm[close[0]]!r}?)" if close else ""


def _type_name(t) -> str:
    if t == _num:
        return "a number"
    if t == (str, int, float):
        return 'a number or "auto"'
    if t == (str, list):
        return "a string or a list of strings"
    return {str: "a string", int: "an integer", list: "a list", bool: "true or false"}.get(t, str(t))


def _validate(key: str, value: Any, where: str, line: int | None = None) -> Any:
    spec = SCHEMA[key]
    at = f"{where}: " + (f"line {line}: " if line else "")
    ok_type = isinstance(value, spec.type) and (spec.type is bool or not isinstance(value, bool))
    if not ok_type:
        raise InputError(f"{at}{key} = {value!r} has the wrong type; expected {_type_name(spec.type)}")
    if isinstance(value, int) and spec.type in (_num, (str, int, float)):
        value = float(value)
    if isinstance(value, list):
        value = [float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else x for x in value]
    if spec.check is not None and not spec.check(value):
        raise InputError(f"{at}{key} = {value!r} is out of range; expected {spec.accepted}")
    return value


#: Deepest nesting of arrays and inline tables a scenario may hold (the schema needs 2; tomllib
#: recurses once per level, so an unbounded depth ends in a RecursionError).
MAX_NESTING = 32
#: Longest scenario text read [characters] (the shipped ones are below 4 kB).
MAX_SCENARIO_CHARS = 1_000_000


def check_nesting(text: str, source: str) -> None:
    """Refuse TOML text nested deeper than :data:`MAX_NESTING` (scanned before parsing: strings and
    comments skipped), with one line naming the line where the limit is passed."""
    depth, line, i, n = 0, 1, 0, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
        elif c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        elif c in "\"'":
            quote = text[i:i + 3] if text[i:i + 3] in ('"""', "'''") else c
            j = i + len(quote)
            while j < n:
                if text[j] == "\\" and quote[0] == '"':
                    j += 2
                    continue
                if text.startswith(quote, j):
                    break
                if text[j] == "\n":
                    line += 1
                    if len(quote) == 1:
                        break
                j += 1
            i = j + len(quote)
            continue
        elif c in "[{":
            depth += 1
            if depth > MAX_NESTING:
                raise InputError(f"{source}: line {line}: arrays or tables nested deeper than {MAX_NESTING} levels")
        elif c in "]}":
            depth = max(0, depth - 1)
        i += 1


def _line_of(text: str, table: str | None, key: str) -> int | None:
    # tomllib gives no positions for valid documents; find the key's line so the
    # message can point at it.
    in_table = table is None
    for n, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if s.startswith("["):
            if table is None and s.strip("[] ").split(".")[0].strip() == key:
                return n  # the key is a table header: [key]
            in_table = table is not None and s.strip("[] ") == table
            continue
        if in_table and re.match(rf'["\']?{re.escape(key)}["\']?\s*=', s):
            return n
    return None


def _finish(s: Scenario) -> Scenario:
    own = VEHICLE_KEYS[s.vehicle_name]
    for key, value in s.values.items():
        if key.startswith("vehicle.") and key != "vehicle.model" and key not in own and value != SCHEMA[key].default:
            users = [n for n, keys in VEHICLE_KEYS.items() if key in keys]
            raise InputError(f"{s.source}: {key} = {value!r} is a parameter of {', '.join(users)}, not of "
                             f"vehicle.model = {s.vehicle_name!r}")
    if s.vehicle_name == CUSTOM_VEHICLE:
        s.vehicle_model  # the description's own checks (one line each)
    elif s.vehicle_name != DEFAULT_VEHICLE:
        VEHICLES[s.vehicle_name].make(s.vehicle_parameters)  # the description's own checks (one line each)
    s.outputs  # every output name known to the vehicle (one line naming an unknown one, with suggestions)
    lam_min, lam_max = s.values["track.wavelength_min_m"], s.values["track.wavelength_max_m"]
    if lam_min >= lam_max:
        raise InputError(f"{s.source}: track.wavelength_min_m = {lam_min!r} must be below "
                         f"track.wavelength_max_m = {lam_max!r}")
    psd = s.values["track.psd"]
    if psd == "measured" and not s.values["track.file"]:
        raise InputError(f"{s.source}: track.psd = 'measured' needs track.file")
    if psd == "tabulated" and not s.values["track.psd_file"]:
        raise InputError(f"{s.source}: track.psd = 'tabulated' needs track.psd_file (a CSV table)")
    if psd == "measured" and s.values["track.sigma_d1_m"] > 0:
        raise InputError(f"{s.source}: track.sigma_d1_m = {s.values['track.sigma_d1_m']!r} scales a spectrum, "
                         "but a measured profile is not synthesised; expected 0 with track.psd = 'measured'")
    if psd == "tabulated":
        return s  # a table has no levels: track.level is ignored
    name = "ore-alignment" if psd == "measured" else psd
    levels = SPECTRA[name].levels
    if s.values["track.level"] not in levels:
        raise InputError(f"{s.source}: track.level = {s.values['track.level']!r} is not a level of {name}; "
                         f"expected one of {', '.join(levels)}")
    return s


def parse_scenario(text: str, source: str = "<string>", *, opens_files: bool = True) -> Scenario:
    """Parse and validate scenario TOML text (``opens_files = False``: text read from a file's
    attributes, whose ``track.file`` and ``track.psd_file`` are never opened).

    Raises
    ------
    InputError
        Naming the source, the key and, where known, the line.
    """
    if len(text) > MAX_SCENARIO_CHARS:
        raise InputError(f"{source}: {len(text)} characters; a scenario holds at most {MAX_SCENARIO_CHARS}")
    check_nesting(text, source)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{source}: not valid TOML: {exc}") from None
    values = {k: spec.default for k, spec in SCHEMA.items()}
    sweep: dict[str, Any] = {}
    for top, item in doc.items():
        if top in TABLES:
            if not isinstance(item, dict):
                raise InputError(f"{source}: line {_line_of(text, None, top)}: {top} must be a table [{top}]")
            if top == "sweep":
                sweep = dict(item)
                continue
            for key, value in item.items():
                dotted = f"{top}.{key}"
                if dotted not in SCHEMA:
                    known = [k.split(".", 1)[1] for k in SCHEMA if k.startswith(top + ".")]
                    raise InputError(f"{source}: line {_line_of(text, top, key)}: unknown key {key!r} "
                                     f"in [{top}]{did_you_mean(key, known)}; known: {', '.join(known)}")
                values[dotted] = _validate(dotted, value, source, _line_of(text, top, key))
        elif top in SCHEMA:
            values[top] = _validate(top, item, source, _line_of(text, None, top))
        else:
            raise InputError(f"{source}: line {_line_of(text, None, top)}: unknown key {top!r}"
                             f"{did_you_mean(top, ['speed_km_h', *TABLES])}; "
                             f"known top-level keys: speed_km_h and tables {', '.join(TABLES)}")
    return _finish(Scenario(values, sweep, source, opens_files))


def load_scenario(path: str | Path | None = None) -> Scenario:
    """Load a scenario file, or the built-in default when ``path`` is None."""
    if path is None:
        text = default_scenario_text()
        return parse_scenario(text, "built-in " + DEFAULT_SCENARIO)
    path = resolve_scenario_path(path)
    text = read_text_file(path, "scenario file", MAX_SCENARIO_CHARS)
    scenario = parse_scenario(text, str(path))
    for key in ("track.file", "track.psd_file"):
        file = scenario.values[key]
        if file and not Path(file).is_absolute():
            # A measured profile or a PSD table is found relative to the scenario file.
            scenario = dataclasses.replace(scenario, values={**scenario.values, key: str(path.parent / file)})
    return scenario


def read_text_file(path: Path, what: str, max_chars: int) -> str:
    """The UTF-8 text of a regular file of at most ``max_chars`` bytes, or one line saying why not.

    A FIFO, a device or a directory is refused before it is opened for reading (it
    could block or never end); an HDF5 file (a run file given where a scenario is
    expected) is named as such.
    """
    import os
    import stat

    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{what} {str(path)!r} does not exist") from None
    except OSError as exc:
        raise InputError(f"{what} {str(path)!r} cannot be read: {os.strerror(exc.errno)}") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{what} {str(path)!r} is not a regular file")
    if st.st_size > max_chars:
        raise InputError(f"{what} {str(path)!r} has {st.st_size} bytes; at most {max_chars} are read")
    try:
        with open(path, "rb") as fh:
            data = fh.read(max_chars + 1)
    except OSError as exc:
        raise InputError(f"{what} {str(path)!r} cannot be read: {os.strerror(exc.errno)}") from None
    if data.startswith(b"\x89HDF"):
        hint = (" (an interrupted run: complete it with bogie simulate --resume)" if path.name.endswith(".partial")
                else " (a run file? bogie validate RUN.h5 reads those)")
        raise InputError(f"{what} {str(path)!r} is an HDF5 file, not TOML text{hint}")
    try:
        return data.decode("utf-8-sig")  # a UTF-8 byte-order mark is not TOML: dropped (issue 28)
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {str(path)!r} is not UTF-8 text (byte {exc.start})") from None


def shipped_scenarios() -> dict[str, Path]:
    """The scenarios installed with the package (``scenarios/`` of the repository): name -> path."""
    root = Path(str(resources.files("simulator").joinpath("data", "scenarios")))
    return {p.stem: p for p in sorted(root.glob("*.toml"))} if root.is_dir() else {}


def shipped_name(name: str) -> str:
    """A shipped scenario's name as typed (``smoke`` or ``smoke.toml``) without its suffix."""
    return name.removesuffix(".toml")


def resolve_scenario_path(path: str | Path) -> Path:
    """A scenario file: ``path`` itself when it exists, else the shipped scenario of that name
    (``smoke``, ``smoke.toml``); one line listing the shipped names when neither exists."""
    text = str(path)
    path = Path(path)
    if path.exists() or path.is_symlink() or len(path.parts) > 1 or "/" in text or "\\" in text:
        return path  # a path ("./smoke" too) is a path: only a bare name is looked up
    shipped = shipped_scenarios()
    name = shipped_name(path.name)
    if name in shipped:
        return shipped[name]
    raise InputError(f"scenario file {str(path)!r} does not exist, nor is it a shipped scenario "
                     f"({', '.join(shipped) or 'none installed'}; bogie scenarios lists them)")


def default_scenario_text() -> str:
    """Text of the built-in default scenario (package data)."""
    return resources.files("simulator").joinpath("data", DEFAULT_SCENARIO).read_text(encoding="utf-8")


def parse_override(item: str) -> tuple[str, Any]:
    """Parse one ``KEY=VALUE`` override; VALUE is read as a TOML value, else a string."""
    if "=" not in item:
        raise InputError(f"--set {item!r} is malformed; expected KEY=VALUE, e.g. k_x=10e6 or track.level=high")
    key, _, raw = item.partition("=")
    key, raw = key.strip(), raw.strip()
    if not key or not raw:
        raise InputError(f"--set {item!r} is malformed; expected KEY=VALUE with both parts non-empty")
    key = canonical_key(key)
    check_nesting(raw, f"--set {key}")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def apply_overrides(scenario: Scenario, items: list[str]) -> Scenario:
    """Apply ``--set KEY=VALUE`` strings in order."""
    if not items:
        return scenario
    return scenario.with_overrides(dict(parse_override(i) for i in items))
