"""Events: conditions watched during a run (scipy's ``terminal`` / ``direction`` protocol).

Each event is a frozen, keyword-only dataclass that describes its condition
and packs it into the control array; its value is computed only by the
compiled core (``atvsim.core.controls.event_value``), for every integration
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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .. import _validate as v
from ..core import controls as C
from ..errors import ConfigError
from .packing import ControlPacker

__all__ = ["Event", "LiftOff", "ArticulationLimit", "Stall", "EVENTS", "event_by_id"]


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
class LiftOff(Event):
    """A road wheel (firm) or a track end (soft) loses ground contact: the load margin crosses ``threshold``.

    Parameters
    ----------
    threshold : float, optional
        Load margin (smallest load / mean load) at which to fire (default 0).
    """

    threshold: float = 0.0
    name: ClassVar[str] = "lift-off"
    core_id: ClassVar[int] = C.EVENT_LIFT_OFF

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "threshold", v.real("lift_off.threshold", self.threshold, ge=-10, le=1))

    def parameters(self) -> tuple[float, ...]:
        return (self.threshold,)

    def describe(self, t: float) -> str:
        return (f"lift-off at t = {t:.6g} s: a road wheel or track end carries no load; "
                "the model (no vertical dynamics) is out of its validity")


@dataclass(frozen=True, kw_only=True)
class ArticulationLimit(Event):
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

    def parameters(self) -> tuple[float, ...]:
        return (self.limit,)

    def describe(self, t: float) -> str:
        return f"articulation limit |alpha| = {self.limit:g} rad reached at t = {t:.6g} s"


@dataclass(frozen=True, kw_only=True)
class Stall(Event):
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

    def parameters(self) -> tuple[float, ...]:
        return (self.speed, self.after)

    def describe(self, t: float) -> str:
        return f"stall: forward speed below {self.speed:g} m/s at t = {t:.6g} s"


#: The event classes by name.
EVENTS: dict[str, type[Event]] = {cls.name: cls for cls in (LiftOff, ArticulationLimit, Stall)}


def event_by_id(core_id: int) -> type[Event]:
    """The event class of a core event id."""
    for cls in EVENTS.values():
        if cls.core_id == core_id:
            return cls
    raise KeyError(core_id)
