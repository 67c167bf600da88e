"""Reading wheel and rail profiles: SIMPACK profile files (``.prw``, ``.prr``) and plain CSV.

A profile is a curve z(y) in its own cross-section frame: y lateral [m], + towards the field side
(away from the track centre), z vertical [m], + downwards (the SIMPACK convention; a wheel's flange
has z > 0 below its tread, a rail's head has its top at the smallest z). The readers return a
:class:`Profile` with y strictly increasing; every error is one line naming the file (and the line).

**SIMPACK** (``docs/contact-geometry.md``): the ``header.begin`` block's ``type`` (0 rail, 1
wheel); in ``spline.begin`` the ``units.len.f`` factor (length unit per metre, 1000 for mm),
``mirror.y`` / ``mirror.z`` (1: negate that coordinate), ``inversion`` (1: the points are listed in
reverse order; the reader sorts them anyway), ``shift.y``, ``shift.z`` (added, in the file's unit)
and ``rotate`` (must be 0: a rotated profile is refused, not guessed); then the points between
``point.begin`` and ``point.end``, two or three columns (y, z[, weight]), ``!`` comments.

**CSV**: ``#`` comment lines, then a header naming the unit, ``y_mm,z_mm`` or ``y_m,z_m``, then
rows y, z (any order of y; the reader sorts them).

A profile must be a function of y: after sorting, the y values are strictly increasing (a repeated
y, a vertical segment, is refused: its z would be ambiguous).
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np

from simulator.errors import InputError
from simulator.io.tabular import text_number

#: The packaged profiles of the Manchester Contact Benchmark (NOTICE.md beside them).
SHIPPED_DIR = Path(__file__).resolve().parent.parent / "data" / "profiles"
SHIPPED_WHEEL = SHIPPED_DIR / "MBench_S1002_v3.prw"
SHIPPED_RAIL = SHIPPED_DIR / "MBench_UIC60_v3.prr"
#: CSV headers and their length unit [m per unit].
CSV_HEADERS = {("y_mm", "z_mm"): 1e-3, ("y_m", "z_m"): 1.0}
#: Fewest points of a profile.
MIN_POINTS = 4


@dataclasses.dataclass(frozen=True)
class Profile:
    """A wheel or rail profile z(y) [m] (the module docstring's frame).

    Attributes
    ----------
    y, z : ndarray
        Lateral and vertical coordinates [m], y strictly increasing.
    kind : str
        ``wheel`` or ``rail``.
    source : str
        Where it was read from.
    """

    y: np.ndarray
    z: np.ndarray
    kind: str
    source: str

    def __post_init__(self) -> None:
        y, z = np.asarray(self.y, dtype=float), np.asarray(self.z, dtype=float)
        if self.kind not in ("wheel", "rail"):
            raise InputError(f"profile kind {self.kind!r} must be 'wheel' or 'rail'")
        if y.ndim != 1 or y.shape != z.shape or y.size < MIN_POINTS:
            raise InputError(f"{self.source}: a profile needs at least {MIN_POINTS} points (y, z), got {y.size}")
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
            raise InputError(f"{self.source}: profile coordinates must be finite")
        o = np.argsort(y, kind="stable")
        y, z = y[o], z[o]
        d = np.diff(y)
        if np.any(d <= 0.0):
            i = int(np.argmax(d <= 0.0))
            raise InputError(f"{self.source}: the profile is not a function of y: y = {y[i] * 1e3:.6g} mm occurs "
                             "twice (a vertical or overhanging segment); give z as a function of y")
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)


def read_profile(path, kind: str | None = None) -> Profile:
    """A wheel or rail profile from a SIMPACK file (``.prw`` wheel, ``.prr`` rail) or a CSV file.

    Parameters
    ----------
    path : str or Path
    kind : {"wheel", "rail"}, optional
        What the profile must be; a SIMPACK file's own ``type`` must agree. A CSV file needs it.

    Raises
    ------
    InputError
        A missing or unreadable file, a file that is not a profile, a profile that is not a function
        of y, or a wheel file given as a rail (one line).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(f"profile file {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"profile file {str(path)!r} cannot be read: {e}") from None
    if "point.begin" in text or "header.begin" in text:
        return _read_simpack(text, str(path), kind)
    if kind is None:
        raise InputError(f"{path}: a CSV profile does not say whether it is a wheel or a rail: give the kind")
    return _read_csv(text, str(path), kind)


def _field(block: str, name: str, source: str, default=None) -> str | None:
    m = re.search(rf"^\s*{re.escape(name)}\s*=\s*([^!\n]*)", block, re.M)
    if m is None:
        return default
    return m.group(1).strip().strip("'\"")


def _number(block: str, name: str, source: str, default: float) -> float:
    v = _field(block, name, source)
    if v is None:
        return default
    try:
        return text_number(v)
    except ValueError:
        raise InputError(f"{source}: {name} = {v!r} is not a number") from None


def _read_simpack(text: str, source: str, kind: str | None) -> Profile:
    header = text.split("header.begin", 1)[1].split("header.end", 1)[0] if "header.begin" in text else ""
    t = _field(header, "type", source)
    own = {"0": "rail", "1": "wheel"}.get(t) if t is not None else None
    if t is not None and own is None:
        raise InputError(f"{source}: header type = {t!r} is neither 0 (rail) nor 1 (wheel)")
    if own is None:
        own = kind
    if own is None:
        suffix = Path(source).suffix.lower()
        own = {".prw": "wheel", ".prr": "rail"}.get(suffix)
    if own is None:
        raise InputError(f"{source}: the file does not say whether it is a wheel or a rail profile (header type)")
    if kind is not None and own != kind:
        raise InputError(f"{source} is a {own} profile (header type {t}), not a {kind} profile")
    if "point.begin" not in text or "point.end" not in text:
        raise InputError(f"{source}: no point.begin ... point.end block: not a SIMPACK profile")
    spline = text.split("spline.begin", 1)[1] if "spline.begin" in text else text
    unit = _number(spline, "units.len.f", source, 1.0)
    if not (np.isfinite(unit) and unit > 0):
        raise InputError(f"{source}: units.len.f = {unit!r} must be > 0 (length unit per metre)")
    if _number(spline, "rotate", source, 0.0) != 0.0:
        raise InputError(f"{source}: rotate = {_field(spline, 'rotate', source)} is not supported: give the profile "
                         "unrotated (or rotated in its points)")
    mirror_y = _number(spline, "mirror.y", source, 0.0)
    mirror_z = _number(spline, "mirror.z", source, 0.0)
    shift_y = _number(spline, "shift.y", source, 0.0)
    shift_z = _number(spline, "shift.z", source, 0.0)
    body = text.split("point.begin", 1)[1].split("point.end", 1)[0]
    start = text[:text.index("point.begin")].count("\n") + 1
    rows = []
    for k, line in enumerate(body.splitlines()):
        line = line.split("!", 1)[0].strip()
        if not line:
            continue
        parts = line.replace(",", " ").split()
        try:
            values = [text_number(v) for v in parts]
        except ValueError:
            raise InputError(f"{source}, line {start + k}: {line[:40]!r} is not a row of numbers") from None
        if len(values) not in (2, 3):
            raise InputError(f"{source}, line {start + k}: a point has 2 or 3 columns (y, z[, weight]), "
                             f"got {len(values)}")
        rows.append(values[:2])
    if len(rows) < MIN_POINTS:
        raise InputError(f"{source}: {len(rows)} points between point.begin and point.end; a profile needs "
                         f"at least {MIN_POINTS}")
    a = np.array(rows)
    y, z = (a[:, 0] + shift_y) / unit, (a[:, 1] + shift_z) / unit
    if mirror_y:
        y = -y
    if mirror_z:
        z = -z
    return Profile(y, z, own, source)


def _read_csv(text: str, source: str, kind: str) -> Profile:
    lines = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines())]
    lines = [(i, ln) for i, ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise InputError(f"{source}: an empty profile file")
    i0, head = lines[0]
    cols = tuple(c.strip().lower() for c in head.split(","))
    if cols not in CSV_HEADERS:
        raise InputError(f"{source}, line {i0}: header {head[:40]!r} must be one of "
                         f"{' or '.join(','.join(h) for h in CSV_HEADERS)} (it names the unit)")
    unit = CSV_HEADERS[cols]
    rows = []
    for i, ln in lines[1:]:
        parts = ln.split(",")
        try:
            values = [text_number(v) for v in parts]
        except ValueError:
            raise InputError(f"{source}, line {i}: {ln[:40]!r} is not two numbers y, z") from None
        if len(values) != 2:
            raise InputError(f"{source}, line {i}: {len(values)} columns, expected 2 (y, z)")
        rows.append(values)
    if len(rows) < MIN_POINTS:
        raise InputError(f"{source}: {len(rows)} rows; a profile needs at least {MIN_POINTS}")
    a = np.array(rows) * unit
    return Profile(a[:, 0], a[:, 1], kind, source)


def write_profile_csv(path, profile: Profile, force: bool = True) -> None:
    """Write a profile as CSV in mm (the reader's format), with a comment naming its source and frame;
    through ``PATH.partial`` and a rename (:class:`simulator.io.files.PartialFile`; ``force``: replace
    an existing file)."""
    from simulator.io.files import PartialFile

    target = PartialFile(path, force=force, what="profile", resumable=False)
    try:
        with open(target.partial, "w", encoding="utf-8") as f:
            f.write(f"# {profile.kind} profile from {profile.source}\n")
            f.write("# frame: y + towards the field side, z + downwards\n")
            f.write("y_mm,z_mm\n")
            for y, z in zip(profile.y, profile.z):
                f.write(f"{y * 1e3:.9g},{z * 1e3:.9g}\n")
    except BaseException:
        target.abort(keep=False)
        raise
    target.commit()


def with_profiles(contact):
    """``contact`` (:class:`simulator.model.contact.Contact`) with its wheel and rail profiles read, where it
    uses them (``profiles`` or ``conicity_amplitude_m`` > 0): its ``wheel_profile`` / ``rail_profile`` files,
    or the shipped S1002 / UIC60 where they are empty."""
    if not (contact.profiles or contact.conicity_amplitude_m > 0) or (contact.wheel is not None
                                                                      and contact.rail is not None):
        return contact
    wheel = read_profile(contact.wheel_profile or SHIPPED_WHEEL, "wheel")
    rail = read_profile(contact.rail_profile or SHIPPED_RAIL, "rail")
    return dataclasses.replace(contact, wheel=wheel, rail=rail)
