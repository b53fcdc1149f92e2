"""Vehicle parameters: two tracked units and the articulation joint.

The parameters are frozen dataclasses, validated at construction. Names are
spelled out; the paper's symbols (m1, L1H, B, ...) are available as
properties of `Vehicle` and as keywords of `Vehicle.from_symbols`
and `Vehicle.replace`.

Yaw inertias that are not given default to a uniform box over the track
contact length and the gauge, ``I = m (L**2 + B**2) / 12`` (an assumption: the
paper gives no inertias; see ``docs/theory.md``).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import belt as cb
from ..core import params as P
from ..errors import ConfigError
from . import shipped
from ..io import read_toml, resolve_input, write_text_atomic

__all__ = [
    "TRACK_SURFACES",
    "Unit",
    "Vehicle",
    "load_vehicle",
    "list_presets",
    "preset",
    "vehicle_from_dict",
]

#: Largest number of road wheels per side accepted.
MAX_ROAD_WHEELS = 64


#: Largest unit mass accepted as physical, kg (1000 t).
MAX_MASS = 1.0e6
#: Largest length, height or gauge accepted as physical, m.
MAX_LENGTH = 100.0
#: Smallest unit mass accepted as physical, kg (a toy-scale model).
MIN_MASS = 1.0
#: Smallest contact length, joint distance or gauge accepted as physical, m.
MIN_LENGTH = 0.01
#: Smallest grouser height accepted, m (1 mm).
MIN_GROUSER_HEIGHT = 0.001
#: Track surfaces (`Unit.track_surface`) and their codes in the compiled core (`atvsim.core.belt`).
TRACK_SURFACES = {"soil": cb.SURFACE_SOIL, "rubber-belt": cb.SURFACE_RUBBER, "steel-grousers": cb.SURFACE_GROUSERS}


@dataclass(frozen=True, kw_only=True)
class Unit:
    """One tracked unit (front or rear body) of an articulated tracked vehicle.

    Parameters
    ----------
    mass : float
        Mass of the unit, kg (paper: m_i). From 1 kg (`MIN_MASS`) to 1e6 kg.
    contact_length : float
        Ground-contact length of each track, m (paper: L_i). From 0.01 m (`MIN_LENGTH`) to 100 m.
    cg_height : float
        Height of the centre of gravity above the ground, m (paper: h_ic). Must be >= 0.
    joint_distance : float
        Longitudinal distance from the CG to the articulation joint, m
        (paper: L_1H for the front unit, measured rearward; L_2H for the rear
        unit, measured forward). From 0.01 m to 100 m.
    road_wheels : int
        Road wheels per side, evenly spaced over the contact length with the
        first and last at +-L/2 (paper: n_i). From 2 to 64.
    yaw_inertia : float or None, optional
        Yaw moment of inertia about the CG, kg m^2 (paper: I_iz). ``None``
        means "not given": `Vehicle.yaw_inertia` then uses the uniform-box
        assumption ``m (L**2 + B**2) / 12``.
    track_width : float or None, optional
        Width b of each track's ground contact, m (> 0, at most the gauge). Needed by the
        soil model (`atvsim.model.terrain.SoilGround`: Bekker sinkage, cohesion over the
        area b L); ``None``: not given.
    sprocket_radius : float or None, optional
        Pitch radius of the drive sprocket, m (> 0): belt speed = radius x sprocket rate,
        sprocket torque = radius x thrust. Needed on soil; ``None``: not given.
    track_inertia : float or None, optional
        Rotary inertia of sprocket, belt and running gear of one track referred to the
        sprocket axis, kg m^2 (> 0). Needed by the sprocket-torque drives; ``None``: not given.
    track_surface : str, optional
        What shears the soil on soil (`TRACK_SURFACES`; docs "Terramechanics", "Shear at the
        belt"): ``"soil"`` (default: the shear plane in the soil, the soil's own cohesion and
        friction), ``"rubber-belt"`` (the belt-soil adhesion and friction angle of the soil's
        ``belt_adhesion``, ``belt_friction_angle``; the weaker of the belt and soil strengths
        governs) or ``"steel-grousers"`` (Bekker's tip and side shear of grousers of
        ``grouser_height``).
    grouser_height : float or None, optional
        Grouser height h, m (> 0), for ``track_surface = "steel-grousers"`` (required there,
        refused for the other surfaces).
    """

    mass: float
    contact_length: float
    cg_height: float
    joint_distance: float
    road_wheels: int = 5
    yaw_inertia: float | None = None
    track_width: float | None = None
    sprocket_radius: float | None = None
    track_inertia: float | None = None
    track_surface: str = "soil"
    grouser_height: float | None = None

    def __post_init__(self) -> None:
        s = object.__setattr__
        s(self, "mass", v.real("mass", self.mass, ge=MIN_MASS, le=MAX_MASS, unit="kg"))
        s(self, "contact_length", v.real("contact_length", self.contact_length, ge=MIN_LENGTH, le=MAX_LENGTH, unit="m"))
        s(self, "cg_height", v.real("cg_height", self.cg_height, ge=0, le=MAX_LENGTH, unit="m"))
        s(self, "joint_distance", v.real("joint_distance", self.joint_distance, ge=MIN_LENGTH, le=MAX_LENGTH,
                                         unit="m"))
        s(self, "road_wheels", v.integer("road_wheels", self.road_wheels, ge=2, le=MAX_ROAD_WHEELS))
        if self.yaw_inertia is not None:
            s(self, "yaw_inertia", v.real("yaw_inertia", self.yaw_inertia, ge=MIN_MASS * MIN_LENGTH**2,
                                          le=MAX_MASS * MAX_LENGTH**2, unit="kg m^2"))
        if self.track_width is not None:
            s(self, "track_width", v.real("track_width", self.track_width, ge=MIN_LENGTH, le=MAX_LENGTH, unit="m"))
        if self.sprocket_radius is not None:
            s(self, "sprocket_radius", v.real("sprocket_radius", self.sprocket_radius, ge=MIN_LENGTH,
                                              le=MAX_LENGTH, unit="m"))
        if self.track_inertia is not None:
            s(self, "track_inertia", v.real("track_inertia", self.track_inertia, ge=1e-6,
                                            le=MAX_MASS * MAX_LENGTH**2, unit="kg m^2"))
        if not isinstance(self.track_surface, str) or self.track_surface not in TRACK_SURFACES:
            raise ConfigError(f"track_surface = {self.track_surface!r}: expected one of {', '.join(TRACK_SURFACES)}")
        if self.track_surface == "steel-grousers":
            if self.grouser_height is None:
                raise ConfigError("grouser_height = None: track_surface 'steel-grousers' needs the grouser height, "
                                  f"m (from {MIN_GROUSER_HEIGHT:g} to {MAX_LENGTH:g})")
            s(self, "grouser_height", v.real("grouser_height", self.grouser_height, ge=MIN_GROUSER_HEIGHT,
                                             le=MAX_LENGTH, unit="m"))
        elif self.grouser_height is not None:
            raise ConfigError(f"grouser_height = {self.grouser_height!r}: only with track_surface = 'steel-grousers' "
                              f"(track_surface is {self.track_surface!r})")

    def road_wheel_positions(self) -> np.ndarray:
        """Longitudinal positions x_k of the road wheels in the body frame, m.

        Returns
        -------
        numpy.ndarray
            ``road_wheels`` values from +L/2 (k = 1, front) to -L/2 (k = n, rear).
        """
        return np.linspace(self.contact_length / 2, -self.contact_length / 2, self.road_wheels)


_UNIT_FIELDS = [f.name for f in dataclasses.fields(Unit)]

#: Largest CG or joint height, in gauges, accepted as physical.
MAX_HEIGHT_OVER_GAUGE = 4.0

#: paper symbol -> (unit attribute or None for vehicle-level, field name)
_SYMBOLS: dict[str, tuple[str | None, str]] = {
    "m1": ("front", "mass"),
    "m2": ("rear", "mass"),
    "I1z": ("front", "yaw_inertia"),
    "I2z": ("rear", "yaw_inertia"),
    "L1H": ("front", "joint_distance"),
    "L2H": ("rear", "joint_distance"),
    "L1": ("front", "contact_length"),
    "L2": ("rear", "contact_length"),
    "h1c": ("front", "cg_height"),
    "h2c": ("rear", "cg_height"),
    "n1": ("front", "road_wheels"),
    "n2": ("rear", "road_wheels"),
    "B": (None, "gauge"),
    "hH": (None, "joint_height"),
    "b1": ("front", "track_width"),
    "b2": ("rear", "track_width"),
    "rs1": ("front", "sprocket_radius"),
    "rs2": ("rear", "sprocket_radius"),
    "Jt1": ("front", "track_inertia"),
    "Jt2": ("rear", "track_inertia"),
}
#: Symbols that may be left out (not given: None, or a default).
_OPTIONAL_SYMBOLS = {"n1", "n2", "I1z", "I2z", "b1", "b2", "rs1", "rs2", "Jt1", "Jt2"}
_SYMBOL_OF = {(u, f): s for s, (u, f) in _SYMBOLS.items()}


@dataclass(frozen=True, kw_only=True)
class Vehicle:
    """An articulated tracked vehicle: front unit, rear unit, joint and gauge.

    Parameters
    ----------
    front, rear : Unit
        The front (1) and rear (2) units.
    gauge : float
        Distance between the centre lines of the left and right tracks, m
        (paper: B). From 0.01 m to 100 m.
    joint_height : float
        Height of the articulation joint above the ground, m (paper: h_H). Must be >= 0.
    name : str, optional
        Short name (presets use their file name).
    source : str, optional
        Where the numbers come from (citation).
    notes : str, optional
        Assumptions and remarks.

    Examples
    --------
    >>> from atvsim import preset
    >>> veh = preset("paper-fig5")
    >>> veh.L2H
    0.6
    >>> veh.replace(L2H=0.5).L2H
    0.5
    """

    front: Unit
    rear: Unit
    gauge: float
    joint_height: float
    name: str = ""
    source: str = ""
    notes: str = ""

    def __post_init__(self) -> None:
        for role in ("front", "rear"):
            if not isinstance(getattr(self, role), Unit):
                raise ConfigError(f"{role} = {getattr(self, role)!r}: expected an atvsim.Unit")
        object.__setattr__(self, "gauge", v.real("gauge (B)", self.gauge, ge=MIN_LENGTH, le=MAX_LENGTH, unit="m"))
        object.__setattr__(
            self, "joint_height", v.real("joint_height (hH)", self.joint_height, ge=0, le=MAX_LENGTH, unit="m")
        )
        for name in ("name", "source", "notes"):
            v.text(name, getattr(self, name))
        # beyond physical sense: a height above MAX_HEIGHT_OVER_GAUGE gauges tips over at a lateral
        # acceleration below g B / (2 h) = g / 8 (rigid-vehicle estimate)
        for role in ("front", "rear"):
            b = getattr(self, role).track_width
            if b is not None and b > self.gauge:
                raise ConfigError(f"{role}.track_width = {b!r} m is wider than the gauge B = {self.gauge!r} m "
                                  f"(the left and right tracks would overlap); allowed: up to {self.gauge:g} m")
        limit = MAX_HEIGHT_OVER_GAUGE * self.gauge
        for label, h in (("front.cg_height (h1c)", self.front.cg_height), ("rear.cg_height (h2c)", self.rear.cg_height),
                         ("joint_height (hH)", self.joint_height)):
            if h > limit:
                raise ConfigError(f"{label} = {h!r} m is more than {MAX_HEIGHT_OVER_GAUGE:g} x the gauge B = "
                                  f"{self.gauge!r} m (it would tip over at a lateral acceleration below g/8); "
                                  f"allowed: 0 to {limit:g} m")

    # ------------------------------------------------------------------ symbols
    @classmethod
    def from_symbols(cls, *, name: str = "", source: str = "", notes: str = "", **symbols: Any) -> Vehicle:
        """Build a vehicle from the paper's symbols.

        Parameters
        ----------
        **symbols
            ``m1, m2, L1H, L2H, L1, L2, h1c, h2c, hH, B`` (required) and
            ``n1, n2, I1z, I2z`` and the track geometry ``b1, b2`` (track widths),
            ``rs1, rs2`` (sprocket radii), ``Jt1, Jt2`` (track inertias) (optional), in SI units.

        Returns
        -------
        Vehicle
        """
        unknown = sorted(set(symbols) - set(_SYMBOLS))
        if unknown:
            raise ConfigError(
                f"unknown vehicle symbol {unknown[0]!r}; allowed are {', '.join(_SYMBOLS)}"
            )
        optional = _OPTIONAL_SYMBOLS
        missing = [s for s in _SYMBOLS if s not in symbols and s not in optional]
        if missing:
            raise ConfigError(f"missing vehicle symbol {missing[0]!r}")
        units: dict[str, dict[str, Any]] = {"front": {}, "rear": {}}
        top: dict[str, Any] = {}
        for sym, value in symbols.items():
            role, fname = _SYMBOLS[sym]
            (units[role] if role else top)[fname] = value
        return vehicle_from_dict(
            {"name": name, "source": source, "notes": notes, **top, **units}, where="symbols"
        )

    def replace(self, **changes: Any) -> Vehicle:
        """Return a copy with some parameters changed (paper symbols or field names).

        Parameters
        ----------
        **changes
            Paper symbols (``L2H=0.6``, ``n1=4``, ``I1z=None``) or the
            vehicle-level fields ``gauge``, ``joint_height``, ``name``,
            ``source``, ``notes``; ``front``/``rear`` take a `Unit`.

        Returns
        -------
        Vehicle
        """
        top: dict[str, Any] = {}
        unit_changes: dict[str, dict[str, Any]] = {"front": {}, "rear": {}}
        vehicle_fields = {f.name for f in dataclasses.fields(Vehicle)}
        for key, value in changes.items():
            if key in _SYMBOLS:
                role, fname = _SYMBOLS[key]
                if role is None:
                    top[fname] = value
                else:
                    unit_changes[role][fname] = value
            elif key in vehicle_fields:
                top[key] = value
            else:
                raise ConfigError(
                    f"unknown vehicle parameter {key!r}; allowed are {', '.join(_SYMBOLS)}, "
                    f"{', '.join(sorted(vehicle_fields))}"
                )
        for role, ch in unit_changes.items():
            if ch:
                base = top.get(role, getattr(self, role))
                try:
                    top[role] = dataclasses.replace(base, **ch)
                except ConfigError as exc:
                    bad = str(exc).split(" ", 1)[0]
                    sym = _SYMBOL_OF.get((role, bad))
                    raise ConfigError(f"{sym + ': ' if sym else ''}{role}.{exc}") from None
        return dataclasses.replace(self, **top)

    def yaw_inertia(self, unit: str) -> float:
        """Yaw inertia of ``unit`` ('front' or 'rear'), kg m^2, default applied."""
        u: Unit = getattr(self, unit)
        if u.yaw_inertia is not None:
            return u.yaw_inertia
        return u.mass * (u.contact_length**2 + self.gauge**2) / 12.0

    m1 = property(lambda self: self.front.mass, doc="Front-unit mass m1, kg.")
    m2 = property(lambda self: self.rear.mass, doc="Rear-unit mass m2, kg.")
    I1z = property(lambda self: self.yaw_inertia("front"), doc="Front yaw inertia I1z, kg m^2.")
    I2z = property(lambda self: self.yaw_inertia("rear"), doc="Rear yaw inertia I2z, kg m^2.")
    L1H = property(lambda self: self.front.joint_distance, doc="Front CG to joint L1H, m.")
    L2H = property(lambda self: self.rear.joint_distance, doc="Rear CG to joint L2H, m.")
    L1 = property(lambda self: self.front.contact_length, doc="Front track contact length L1, m.")
    L2 = property(lambda self: self.rear.contact_length, doc="Rear track contact length L2, m.")
    h1c = property(lambda self: self.front.cg_height, doc="Front CG height h1c, m.")
    h2c = property(lambda self: self.rear.cg_height, doc="Rear CG height h2c, m.")
    n1 = property(lambda self: self.front.road_wheels, doc="Front road wheels per side n1.")
    n2 = property(lambda self: self.rear.road_wheels, doc="Rear road wheels per side n2.")
    B = property(lambda self: self.gauge, doc="Track gauge B, m.")
    hH = property(lambda self: self.joint_height, doc="Joint height hH, m.")
    b1 = property(lambda self: self.front.track_width, doc="Front track width b1, m (None: not given).")
    b2 = property(lambda self: self.rear.track_width, doc="Rear track width b2, m (None: not given).")
    rs1 = property(lambda self: self.front.sprocket_radius, doc="Front sprocket radius, m (None: not given).")
    rs2 = property(lambda self: self.rear.sprocket_radius, doc="Rear sprocket radius, m (None: not given).")
    Jt1 = property(lambda self: self.front.track_inertia, doc="Front track rotary inertia, kg m^2 (None: not given).")
    Jt2 = property(lambda self: self.rear.track_inertia, doc="Rear track rotary inertia, kg m^2 (None: not given).")

    def symbols(self) -> dict[str, float]:
        """All paper symbols with their values (defaults applied), SI units; track geometry only where given."""
        out: dict[str, float] = {}
        for s in _SYMBOLS:
            val = getattr(self, s)
            if val is None:
                continue
            out[s] = val if s in ("n1", "n2") else float(val)
        return out

    def to_array(self) -> np.ndarray:
        """Pack the vehicle into the flat float64 array read by `atvsim.core`."""
        p = np.empty(P.VEHICLE_SIZE)
        p[P.M1], p[P.I1Z], p[P.L1H], p[P.L1] = self.m1, self.I1z, self.L1H, self.L1
        p[P.H1C], p[P.N1] = self.h1c, self.n1
        p[P.M2], p[P.I2Z], p[P.L2H], p[P.L2] = self.m2, self.I2z, self.L2H, self.L2
        p[P.H2C], p[P.N2] = self.h2c, self.n2
        p[P.B], p[P.HH] = self.B, self.hH
        return p

    # ------------------------------------------------------------------ TOML
    def to_dict(self) -> dict[str, Any]:
        """The vehicle as a plain dict in the TOML file layout."""
        d: dict[str, Any] = {}
        for key in ("name", "source", "notes"):
            if getattr(self, key):
                d[key] = getattr(self, key)
        d["gauge"] = self.gauge
        d["joint_height"] = self.joint_height
        for role in ("front", "rear"):
            u = getattr(self, role)
            d[role] = {f: getattr(u, f) for f in _UNIT_FIELDS if getattr(u, f) is not None
                       and not (f == "track_surface" and u.track_surface == "soil")}
        return d

    def to_toml(self) -> str:
        """The vehicle as TOML text (readable by `load_vehicle`)."""
        d = self.to_dict()
        lines = []
        for key in ("name", "source", "notes"):
            if key in d:
                lines.append(f"{key} = {_toml_str(d[key])}")
        lines.append(f"gauge = {d['gauge']!r}  # B, m")
        lines.append(f"joint_height = {d['joint_height']!r}  # hH, m")
        for role in ("front", "rear"):
            lines.append("")
            lines.append(f"[{role}]")
            for fname, value in d[role].items():
                sym = _SYMBOL_OF.get((role, fname), "")
                lines.append(f"{fname} = {value!r}  # {sym}")
        return "\n".join(lines) + "\n"

    def save(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Write the vehicle to a TOML file atomically.

        Parameters
        ----------
        path : path-like
            Destination file.
        force : bool, optional
            Overwrite an existing file (default: refuse).
        """
        return write_text_atomic(path, self.to_toml(), force=force)


def _toml_str(s: str) -> str:
    if "\n" in s:
        return '"""\n' + s.replace("\\", "\\\\").replace('"""', '\\"\\"\\"') + '"""'
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


_TOP_KEYS = {"name", "source", "notes", "gauge", "joint_height", "front", "rear"}


def vehicle_from_dict(data: dict[str, Any], *, where: str = "vehicle") -> Vehicle:
    """Build a `Vehicle` from a dict in the TOML file layout.

    Parameters
    ----------
    data : dict
        Keys ``gauge``, ``joint_height``, tables ``front`` and ``rear`` (keys:
        the fields of `Unit`), optional ``name``, ``source``, ``notes``.
    where : str, optional
        Prefix for error messages (e.g. the file name).

    Raises
    ------
    ConfigError
        Naming the key, the value and what is allowed.
    """
    v.check_keys(where, data, _TOP_KEYS, {"gauge", "joint_height", "front", "rear"})
    units = {}
    for role in ("front", "rear"):
        table = v.check_keys(f"{where}: [{role}]", data[role], set(_UNIT_FIELDS),
                             {"mass", "contact_length", "cg_height", "joint_distance"})
        try:
            units[role] = Unit(**table)
        except ConfigError as exc:
            key = str(exc).split(" ", 1)[0]
            sym = _SYMBOL_OF.get((role, key))
            label = f"{role}.{key}" + (f" ({sym})" if sym else "")
            raise ConfigError(f"{where}: {label}{str(exc)[len(key):]}") from None
    try:
        return Vehicle(
            front=units["front"],
            rear=units["rear"],
            gauge=data["gauge"],
            joint_height=data["joint_height"],
            name=data.get("name", ""),
            source=data.get("source", ""),
            notes=data.get("notes", ""),
        )
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def list_presets() -> list[str]:
    """Names of the vehicle presets shipped with atvsim."""
    return shipped.names()


def preset(name: str) -> Vehicle:
    """Load a shipped vehicle preset by name (see `list_presets`)."""
    if not isinstance(name, str) or name not in list_presets():
        resolve_input(name if isinstance(name, str) else repr(name), names=list_presets(), what="vehicle preset")
        raise ConfigError(f"unknown vehicle preset {v.show(name)}; available: {', '.join(list_presets())}")
    ref = resources.files("atvsim.presets").joinpath(f"{name}.toml")
    with resources.as_file(ref) as p:
        return load_vehicle(p)


def load_vehicle(path_or_name: str | os.PathLike[str]) -> Vehicle:
    """Load a vehicle from a TOML file, or a preset by name.

    Parameters
    ----------
    path_or_name : str or path-like
        A path to a TOML file, or the name of a shipped preset
        (``paper-table1``, ``paper-fig5``, ...).

    Returns
    -------
    Vehicle

    Raises
    ------
    ConfigError
        For a missing or malformed file, an unknown key (named), a value out of
        range (named, with the allowed range) or an unknown preset.
    """
    ref = resolve_input(path_or_name, names=list_presets(), what="vehicle preset")
    if isinstance(ref, str):
        return preset(ref)
    p = ref
    data = read_toml(p)
    if "vehicle" in data and isinstance(data["vehicle"], dict) and len(data) == 1:
        data = data["vehicle"]
    return vehicle_from_dict(data, where=str(p))
