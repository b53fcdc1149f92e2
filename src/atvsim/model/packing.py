"""Packing of the model's control laws into the core's flat control array.

Drives, steering and events describe their law and write it here with
`ControlPacker`; the layout (header positions, profile encoding) is defined
once in ``atvsim.core.controls`` and evaluated only there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core import controls as C
from ..core import state as S
from ..errors import ConfigError

if TYPE_CHECKING:  # pragma: no cover
    from .profiles import Profile
    from .terrain import Terrain
    from .vehicle import Vehicle

__all__ = ["ControlPacker", "PackContext"]


@dataclass(frozen=True)
class PackContext:
    """What a law may need to know when it is packed (defaults that depend on the vehicle).

    Attributes
    ----------
    vehicle : Vehicle
    terrain : Terrain
    gravity : float
        m/s^2.
    normal_gravity : float or None
        g cos(a) on a slope of angle a, m/s^2 (None: ``gravity``).
    """

    vehicle: Vehicle
    terrain: Terrain
    gravity: float
    #: the component of gravity normal to the terrain plane, m/s^2 (g cos(a) on a slope; ``gravity`` on level ground)
    normal_gravity: float | None = None


class ControlPacker:
    """Collects the header slots and the profiles of one control array."""

    def __init__(self) -> None:
        self.head = [0.0] * C.HEADER_SIZE
        self.head[C.DRIVE_STATES] = -1.0
        self.head[C.STEER_STATES] = -1.0
        self.tail: list[float] = []
        #: size of the state so far (the base state, then the blocks added by `add_states`)
        self.n_state = S.N_STATE
        #: labels of the added states, in order
        self.state_labels: list[str] = []
        #: labels of the drive's and the steering's own outputs, in order
        self.output_labels: list[str] = []

    def add_states(self, slot: int, labels: list[str]) -> int:
        """Append a block of states (one per label) to the state; store its index in header slot ``slot``."""
        index = self.n_state
        self.head[slot] = float(index)
        self.n_state += len(labels)
        self.state_labels.extend(labels)
        return index

    def set(self, slot: int, value: Any) -> None:
        """Write a number into header slot ``slot`` (a name of ``atvsim.core.controls``)."""
        self.head[slot] = float(value)

    def set_fields(self, obj: Any, slots: dict[str, int]) -> None:
        """Write the numeric fields of ``obj`` named by ``slots`` (field name -> header slot)."""
        for field, slot in slots.items():
            self.set(slot, getattr(obj, field))

    def profile(self, slot: int, prof: Profile, where: str = "") -> None:
        """Append a profile and store its offset in header slot ``slot``."""
        try:
            data = [float(x) for x in prof.pack()]
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}" if where else str(exc)) from None
        self.head[slot] = float(C.HEADER_SIZE + len(self.tail))
        self.tail.extend(data)

    def add_outputs(self, slot: int, labels: list[str]) -> None:
        """Declare the outputs a drive (``slot = DRIVE_N_OUTPUTS``) or steering (``STEER_N_OUTPUTS``) writes.

        The drive's must be declared before the steering's (the core writes them in that order).
        """
        self.head[slot] = float(len(labels))
        self.output_labels.extend(labels)

    def array(self) -> np.ndarray:
        """The control array."""
        return np.array(self.head + self.tail, dtype=float)
