"""Events: conditions watched during a run (scipy's ``terminal`` / ``direction`` protocol).

Each event is a frozen, keyword-only dataclass that describes its condition
and packs it into the control array; its value is computed only by the
compiled core (``atvsim.core.events.event_value``), for every integration
method alike.

The rule (the same for every method, ``atvsim.core.events``): an event's
value ``g`` is watched for entering its event side: ``g <= 0`` for
``direction = -1`` (falling), ``g >= 0`` for ``direction = +1`` (rising), a
pass between ``g > 0`` and ``g <= 0`` either way for ``direction = 0``. It
fires where ``g`` reaches its event side inside a step (located on the dense
output to 1e-13 of the step), at a breakpoint of the inputs where ``g`` jumps
onto its event side (left limit vs right limit), and at the start time if
``g`` is already on its event side there (``direction`` -1 or +1). Within a
step events are recorded in time order up to the first terminal one, which
stops the run at its time.

Each event class is registered under its scenario name (a key of the ``[events]``
table, ``class Stall(Event, key="stall")``) in `atvsim.model.registry.EVENTS`, with
its reader of that key's value (`Event.from_scenario`); the scenario reader and
`atvsim.model.assembly.Model` take the classes from there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from .. import _validate as v
from ..core import controls as C
from ..errors import ConfigError
from .packing import ControlPacker
from .registry import EVENTS, register

__all__ = ["Event", "LiftOff", "ArticulationLimit", "Stall", "event_by_id"]


@dataclass(frozen=True, kw_only=True)
class Event:
    """Base of the events.

    Parameters
    ----------
    terminal : bool, optional
        Stop the run when the event fires (default True).
    direction : float, optional
        -1 (default): fires when the value becomes negative; +1: positive; 0: either sign change.
    """

    terminal: bool = True
    direction: float = -1.0
    #: Name used in results and messages.
    name: ClassVar[str] = "event"
    #: Core event id (``atvsim.core.controls.EVENT_*``).
    core_id: ClassVar[int] = -1
    #: Name in a scenario file (a key of ``[events]``; set by the registration, ``key=``).
    key: ClassVar[str] = ""
    #: Whether a scenario watches the event when its key is absent.
    watched_by_default: ClassVar[bool] = False

    def __init_subclass__(cls, key: str | None = None, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        if key is not None:  # an event with a scenario name (without: a base shared by events)
            register(EVENTS, "event", key, cls)
            cls.key = key

    @classmethod
    def from_scenario(cls, value: Any, where: str) -> Event | None:
        """The event from the value of its ``[events]`` key (``where`` names it): true (watched with its
        defaults) or false (None: not watched)."""
        if not isinstance(value, bool):
            raise ConfigError(f"{where} = {value!r}: expected true or false")
        return cls() if value else None

    def __post_init__(self) -> None:
        if not isinstance(self.terminal, bool):
            raise ConfigError(f"{self.name}.terminal = {self.terminal!r}: expected true or false")
        if self.direction not in (-1, 0, 1, -1.0, 0.0, 1.0) or isinstance(self.direction, bool):
            raise ConfigError(f"{self.name}.direction = {self.direction!r}: expected -1, 0 or +1")
        object.__setattr__(self, "direction", float(self.direction))

    def parameters(self) -> tuple[float, ...]:
        """The event's parameters in the core's slot order."""
        return ()

    def pack(self, pk: ControlPacker) -> None:
        """Write this event into the control array."""
        base = C.EVENT_BASE[self.core_id]
        pk.set(base + C.EVENT_ON, 1.0)
        pk.set(base + C.EVENT_TERMINAL, 1.0 if self.terminal else 0.0)
        pk.set(base + C.EVENT_DIRECTION, self.direction)
        for k, val in enumerate(self.parameters()):
            pk.set(base + C.EVENT_PARAMETERS + k, val)

    def describe(self, t: float) -> str:
        """What happened at time ``t``, in words."""
        return f"{self.name} at t = {t:.6g} s"


@dataclass(frozen=True, kw_only=True)
class LiftOff(Event, key="lift_off"):
    """A road wheel (firm) or a track end (soft) loses ground contact: the load margin crosses ``threshold``.

    Parameters
    ----------
    threshold : float, optional
        Load margin (smallest load / mean load) at which to fire (default 0).
    """

    threshold: float = 0.0
    name: ClassVar[str] = "lift-off"
    core_id: ClassVar[int] = C.EVENT_LIFT_OFF
    watched_by_default: ClassVar[bool] = True

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "threshold", v.real("lift_off.threshold", self.threshold, ge=-10, le=1))

    def parameters(self) -> tuple[float, ...]:
        return (self.threshold,)

    def describe(self, t: float) -> str:
        return (f"lift-off at t = {t:.6g} s: a road wheel or track end carries no load; "
                "the model (no vertical dynamics) is out of its validity")


@dataclass(frozen=True, kw_only=True)
class ArticulationLimit(Event, key="articulation_limit"):
    """|alpha| reaches ``limit``.

    Parameters
    ----------
    limit : float, optional
        rad, in (0, pi) (default 1.2).
    """

    limit: float = 1.2
    name: ClassVar[str] = "articulation-limit"
    core_id: ClassVar[int] = C.EVENT_ARTICULATION_LIMIT

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "limit", v.real("articulation_limit", self.limit, gt=0, lt=3.141592653589793,
                                                 unit="rad"))

    @classmethod
    def from_scenario(cls, value: Any, where: str) -> Event | None:
        """From the limit (rad) or false."""
        if value is False:
            return None
        return cls(limit=v.real(where, value, gt=0, lt=3.141592653589793, unit="rad (or false)"))

    def parameters(self) -> tuple[float, ...]:
        return (self.limit,)

    def describe(self, t: float) -> str:
        return f"articulation limit |alpha| = {self.limit:g} rad reached at t = {t:.6g} s"


@dataclass(frozen=True, kw_only=True)
class Stall(Event, key="stall"):
    """The front unit's forward speed drops below ``speed`` after ``after`` s.

    Parameters
    ----------
    speed : float, optional
        m/s (default 0.01).
    after : float, optional
        s; the event is not watched before (default 0.5).
    """

    speed: float = 0.01
    after: float = 0.5
    name: ClassVar[str] = "stall"
    core_id: ClassVar[int] = C.EVENT_STALL

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "speed", v.real("stall.speed", self.speed, ge=0, le=100, unit="m/s"))
        object.__setattr__(self, "after", v.real("stall.after", self.after, ge=0, unit="s"))

    @classmethod
    def from_scenario(cls, value: Any, where: str) -> Event | None:
        """From the speed (m/s) or false."""
        if value is False:
            return None
        return cls(speed=v.real(where, value, gt=0, unit="m/s (or false)"))

    def parameters(self) -> tuple[float, ...]:
        return (self.speed, self.after)

    def describe(self, t: float) -> str:
        return f"stall: forward speed below {self.speed:g} m/s at t = {t:.6g} s"


def event_by_id(core_id: int) -> type[Event]:
    """The event class of a core event id."""
    for cls in EVENTS.values():
        if cls.core_id == core_id:
            return cls
    raise KeyError(core_id)
