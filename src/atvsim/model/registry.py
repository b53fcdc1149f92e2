"""The registry: every drive, steering mode, ground law and event class, found by the name a scenario file gives it.

A drive or a steering class derives from `DriveMode` or `SteerMode` with its
scenario name, ``class PowerDrive(DriveMode, key="power")``, and carries in
class attributes what the rest of the package needs from it:

- ``key``: its name in a scenario file (``kind = "power"`` in ``[drive]``,
  ``mode = "servo"`` in ``[steer]``);
- ``core_kind``: its code in `atvsim.core.controls` (``DRIVE_KIND`` or
  ``STEER_KIND``), which its ``pack`` writes with the header slots it needs;
- ``inputs``: its settable profiles (`InputSpec`: name, unit, field, header
  slot), the inputs of the stepper, the FMU and the linear model;
- ``units``: the units of its numeric fields and of its profiles' levels
  (the FMU's parameters);
- ``from_dict``: its reader of a scenario table (default: the fields by name);
- ``hold``: the input values that hold an operating point (the linearisation);
- its own states and outputs, declared when it packs (`ControlPacker.add_states`,
  `ControlPacker.add_outputs`).

`atvsim.model.assembly.Model`, `drive_from_dict` and `steer_from_dict`, the
stepper (`atvsim.sim.stepper`), the FMU export (`atvsim.interop.fmu`), the
linearisation (`atvsim.analysis.linearize`) and their error messages iterate
over `DRIVES` and `STEERS`; none of them names a mode. Deriving the class
registers it; the package's modes are registered when `atvsim.model` is
imported.

Ground laws and event classes register the same way, in `TERRAINS` and `EVENTS`:
``class FirmGround(Terrain, key="firm")`` (`atvsim.model.terrain`) carries its
scenario name (``kind`` in ``[terrain]``, its ``kind``), its core code
(``core_kind``, `atvsim.core.params` ``TERRAIN_*``; None for a Python law), its
reader of a ``[terrain]`` table (``from_dict``) and whether its thrusts come from
the belts (``belt_driven``); ``class Stall(Event, key="stall")``
(`atvsim.model.events`) its scenario name (a key of ``[events]``, its ``key``),
its core id (``core_id``, `atvsim.core.controls` ``EVENT_*``), its reader of that
key's value (``from_scenario``) and whether a scenario watches it when the key is
absent (``watched_by_default``). `Model`, `atvsim.model.terrain.terrain_from_dict`,
the scenario reader (`atvsim.sim.scenario`) and their error messages iterate over
`TERRAINS` and `EVENTS`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from .. import _validate as v
from ..core import state as S
from ..errors import ConfigError
from .profiles import Constant, Profile, profile_from_dict

__all__ = ["InputSpec", "DriveMode", "SteerMode", "DRIVES", "STEERS", "TERRAINS", "EVENTS", "MAX_GAIN",
           "as_profile", "register", "drive_names", "steer_names", "terrain_names", "event_names", "check_belts",
           "check_events", "drive_from_dict", "steer_from_dict"]

#: Largest gain of a drive or a servo, SI units (far beyond any real vehicle; it keeps every force finite).
MAX_GAIN = 1e10


@dataclass(frozen=True)
class InputSpec:
    """One settable input of a drive or steering: a profile held constant between steps.

    Attributes
    ----------
    name : str
        Input name (``F1L``, ``v_ref``, ``M``, ...).
    unit : str
        SI unit (``N``, ``m/s``, ``W``, ``N m``, ``rad``).
    description : str
    part : str
        ``"drive"`` or ``"steer"``: which part of the model holds the profile.
    field : str
        The profile's field of that part (``front_left``, ``speed``, ``alpha``, ...).
    slot : int
        Header slot of `atvsim.core.controls` holding the profile's offset.
    ge : float
        Smallest allowed value (``-inf``: any).
    """

    name: str
    unit: str
    description: str
    part: str
    field: str
    slot: int
    ge: float = -math.inf


#: The drive classes by scenario name (``kind`` of a ``[drive]`` table), in the order they were defined.
DRIVES: dict[str, type[DriveMode]] = {}
#: The steering classes by scenario name (``mode`` of a ``[steer]`` table).
STEERS: dict[str, type[SteerMode]] = {}
#: The ground laws by scenario name (``kind`` of a ``[terrain]`` table): `atvsim.model.terrain.Terrain` classes.
TERRAINS: dict[str, type] = {}
#: The event classes by scenario name (a key of the ``[events]`` table): `atvsim.model.events.Event` classes.
EVENTS: dict[str, type] = {}


def register(reg: dict[str, Any], part: str, key: Any, cls: type) -> None:
    """Enter ``cls`` in the registry ``reg`` under ``key``, a new non-empty name (``part`` names it in messages)."""
    if not isinstance(key, str) or not key or key in reg:
        taken = f" (taken by {reg[key].__name__})" if isinstance(key, str) and key in reg else ""
        raise ConfigError(f"{part} {cls.__name__}: key = {key!r}: expected a new non-empty name{taken}")
    reg[key] = cls


def as_profile(name: str, value: Any) -> Profile:
    """``value`` as a profile: a profile as it is, a table read by `profile_from_dict`, a number a `Constant`."""
    if isinstance(value, Profile):
        return value
    if isinstance(value, dict):
        return profile_from_dict(value, where=name)
    return Constant(level=v.real(name, value))


class _Mode:
    """What a registered mode carries (see the module docstring)."""

    #: name in a scenario file (set by the registration)
    key: ClassVar[str] = ""
    #: code of the law in `atvsim.core.controls`
    core_kind: ClassVar[int] = -1
    #: settable profiles, for the stepper, the FMU and the linearisation
    inputs: ClassVar[tuple[InputSpec, ...]] = ()
    #: units of the numeric fields and the profiles' levels (``split.front_share``: a field of a field)
    units: ClassVar[Mapping[str, str]] = {}
    _part: ClassVar[str] = ""
    _tag: ClassVar[str] = ""
    _registry: ClassVar[dict[str, Any]] = {}

    def __init_subclass__(cls, key: str | None = None, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        if key is None:  # a base shared by modes, not a mode
            return
        for spec in cls.inputs:
            if spec.part != cls._part:
                raise ConfigError(f"{cls._part} {cls.__name__}: input {spec.name} is declared for part "
                                  f"{spec.part!r}")
        register(cls._registry, cls._part, key, cls)
        cls.key = key

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> Any:
        """The mode from its scenario table (``data`` without the ``kind``/``mode`` key): the fields by name."""
        fields = {f.name for f in dataclasses.fields(cls) if f.init}  # type: ignore[arg-type]
        v.check_keys(where, data, fields)
        return cls(**data)

    def breakpoints(self) -> tuple[float, ...]:
        """Times (s) where its profiles have kinks or jumps: those of every profile field."""
        pts: set[float] = set()
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            val = getattr(self, f.name)
            if isinstance(val, Profile):
                pts.update(val.breakpoints)
        return tuple(sorted(pts))


class DriveMode(_Mode):
    """Base of the drives: ``class NewDrive(DriveMode, key="scenario-name")`` registers one in `DRIVES`."""

    _part = "drive"
    _tag = "kind"
    _registry = DRIVES
    #: whether it drives the belts (belt speeds or sprocket torques: `SoilGround` only)
    drives_belts: ClassVar[bool] = False
    #: how it is used on `SoilGround` (its name, or with the options that act through the belts; "" if not)
    soil_use: ClassVar[str] = ""
    #: whether it uses the speed-error integral state (``speed_error_integral``)
    speed_integral: ClassVar[bool] = False

    def initial_speed(self) -> float:
        """Forward speed the default initial state starts at, m/s (0: at rest)."""
        return 0.0

    def hold(self, model: Any, x: Any, thrusts: tuple[float, ...], kind: str) -> dict[str, float]:
        """The input values that give the four track thrusts ``thrusts`` (N) at state ``x`` (its own states
        set in ``x``); ``kind`` is ``"straight"`` or ``"turn"``. The linearisation's operating point."""
        raise ConfigError(f"drive {type(self).__name__}: linearize has no operating-point rule for it")


class SteerMode(_Mode):
    """Base of the steering modes: ``class NewSteer(SteerMode, key="name")`` registers one in `STEERS`."""

    _part = "steer"
    _tag = "mode"
    _registry = STEERS
    #: steering mode of the dynamics (`atvsim.core.state.MODE_PRESCRIBED` or ``MODE_MOMENT``)
    mode: ClassVar[int] = S.MODE_MOMENT

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): straight, at rest (override with ``x0``)."""
        return 0.0, 0.0

    def hold(self, x: Any, moment: float) -> dict[str, float]:
        """The input values that give the steer moment ``moment`` (N m) at the state ``x`` at rest."""
        raise ConfigError(f"steer {type(self).__name__}: linearize has no operating-point rule for it")


def drive_names() -> str:
    """The drive classes, for messages (``ThrustDrive, SpeedHold, ...``)."""
    return ", ".join(cls.__name__ for cls in DRIVES.values())


def steer_names() -> str:
    """The steering classes, for messages."""
    return ", ".join(cls.__name__ for cls in STEERS.values())


def terrain_names() -> str:
    """The ground-law classes, for messages (``FirmGround, SoftGround, SoilGround``)."""
    return ", ".join(cls.__name__ for cls in TERRAINS.values())


def event_names() -> str:
    """The event classes, for messages (``LiftOff, ArticulationLimit, Stall``)."""
    return ", ".join(cls.__name__ for cls in EVENTS.values())


def check_belts(terrain: Any, drive: DriveMode) -> None:
    """A drive through the belts on a ground law whose thrusts come from the belts (``belt_driven``), and only there."""
    belts = bool(drive.drives_belts)
    if terrain.belt_driven and not belts:
        uses = [cls.soil_use for cls in DRIVES.values() if cls.soil_use]
        raise ConfigError(f"drive = {type(drive).__name__} on {type(terrain).__name__}: on soil the thrust comes "
                          f"from the belts' slip; use {', '.join(uses[:-1])} or {uses[-1]}")
    if belts and not terrain.belt_driven:
        grounds = " or ".join(cls.__name__ for cls in TERRAINS.values() if cls.belt_driven)
        raise ConfigError(f"drive = {type(drive).__name__} drives the belts: it needs a {grounds} terrain "
                          f"(got {type(terrain).__name__}, whose thrusts are inputs)")


def check_events(events: tuple[Any, ...]) -> None:
    """Every event of a registered class (`EVENTS`), each core event (``core_id``) once."""
    seen: dict[int, type] = {}
    for ev in events:
        cls = type(ev)
        if EVENTS.get(getattr(cls, "key", None)) is not cls:  # type: ignore[arg-type]
            raise ConfigError(f"events: {ev!r} is not an atvsim event ({event_names()})")
        other = seen.get(cls.core_id)
        if other is cls:
            raise ConfigError(f"events: {cls.__name__} given twice; give each kind once")
        if other is not None:
            raise ConfigError(f"events: {cls.__name__} and {other.__name__} are the same core event "
                              f"(id {cls.core_id}); give one of them")
        seen[cls.core_id] = cls


def _from_dict(reg: Mapping[str, type[_Mode]], tag: str, data: Any, where: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with a {tag!r} key, got {v.show(data)}")
    name = data.get(tag)
    if not isinstance(name, str) or name not in reg:
        raise ConfigError(f"{where}.{tag} = {v.show(name)}: expected one of {', '.join(map(repr, reg))}")
    try:
        return reg[name].from_dict({k: val for k, val in data.items() if k != tag}, where)
    except ConfigError as exc:
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(where) else f"{where}: {msg}") from None


def drive_from_dict(data: Any, *, where: str = "drive") -> DriveMode:
    """A drive from a scenario table: ``kind`` one of `DRIVES` (``"thrust"``, ``"speed-hold"``, ...), the other
    keys as its class reads them (its ``from_dict``)."""
    return _from_dict(DRIVES, "kind", data, where)  # type: ignore[no-any-return]


def steer_from_dict(data: Any, *, where: str = "steer") -> SteerMode:
    """Steering from a scenario table: ``mode`` one of `STEERS` (``"prescribed"``, ``"moment"``, ``"servo"``,
    ...), the other keys as its class reads them."""
    return _from_dict(STEERS, "mode", data, where)  # type: ignore[no-any-return]
