"""Path following: articulated pure pursuit of a reference path, on the servo or the hydraulic steering.

The law is in `atvsim.core.pathfollow` and `atvsim.core.artsteer`
(docs/slopes-hydraulics.md); `PathFollower` is the registered steering mode
that describes and packs it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar

from .. import _validate as v
from ..core import controls as C
from ..core import state as S
from ..errors import ConfigError
from .hydraulics import HydraulicSteer
from .packing import ControlPacker, PackContext
from .registry import SteerMode, steer_from_dict
from .steering import SERVO_SLOTS, SteerServo

__all__ = ["PathFollower"]


@dataclass(frozen=True, kw_only=True)
class PathFollower(SteerMode, key="path"):
    """Follows a reference path by articulated pure pursuit (docs/slopes-hydraulics.md).

    The lookahead point lies ``max(lookahead_min, lookahead_time |v1x|)``
    ahead of the front CG's projection on the path; the circle through it
    gives a curvature, the closed-form inverse of R1(alpha) the angle
    ``alpha_ref`` (within the actuator's limit), which drives the actuator.
    With ``lateral_acceleration`` the path caps a `SpeedHold`'s reference at
    ``sqrt(a_lat / |kappa|)`` of the path at the projection and ``preview``
    ahead. Outputs: cross-track error (m, + left of the path), heading error
    (rad), alpha_ref (rad), the projection's arc length (m), the speed cap
    (m/s), and with hydraulic steering its outputs.

    Parameters
    ----------
    path : ReferencePath
    actuator : SteerServo or HydraulicSteer
        The ideal servo (its gains and limits) or the hydraulic steering (its
        cylinders, gain and oil model); its own reference or opening is not used.
    lookahead_min : float, optional
        Smallest lookahead distance, m (default 4).
    lookahead_time : float, optional
        Lookahead time, s (default 1.0).
    lateral_acceleration : float or None, optional
        Lateral-acceleration limit of the speed cap, m/s^2 (default: no cap).
    preview : float, optional
        How far ahead the speed cap looks, m (default 10).
    window : float, optional
        Half-width of the projection's search window around the arc-length
        state, m (default 10; shorter than the distance between two passes
        of the path near one place).
    s_gain : float, optional
        Pull of the arc-length state towards the projection, 1/s (default 2).
    """

    path: Any
    actuator: SteerServo | HydraulicSteer
    lookahead_min: float = 4.0
    lookahead_time: float = 1.0
    lateral_acceleration: float | None = None
    preview: float = 10.0
    window: float = 10.0
    s_gain: float = 2.0
    mode: ClassVar[int] = S.MODE_MOMENT
    core_kind: ClassVar[int] = C.STEER_PATH

    def __post_init__(self) -> None:
        from .paths import ReferencePath

        if not isinstance(self.path, ReferencePath):
            raise ConfigError(f"steer.path = {self.path!r}: expected a ReferencePath")
        if not isinstance(self.actuator, (SteerServo, HydraulicSteer)):
            raise ConfigError(f"steer.actuator = {self.actuator!r}: expected SteerServo or HydraulicSteer")
        object.__setattr__(self, "lookahead_min", v.real("steer.lookahead_min", self.lookahead_min, gt=0, le=1e4,
                                                         unit="m"))
        object.__setattr__(self, "lookahead_time", v.real("steer.lookahead_time", self.lookahead_time, ge=0,
                                                          le=100, unit="s"))
        if self.lateral_acceleration is not None:
            object.__setattr__(self, "lateral_acceleration", v.real("steer.lateral_acceleration",
                                                                    self.lateral_acceleration, gt=0, le=100,
                                                                    unit="m/s^2"))
        object.__setattr__(self, "preview", v.real("steer.preview", self.preview, ge=0, le=1e4, unit="m"))
        object.__setattr__(self, "window", v.real("steer.window", self.window, gt=0, le=1e6, unit="m"))
        object.__setattr__(self, "s_gain", v.real("steer.s_gain", self.s_gain, gt=0, le=1e4, unit="1/s"))

    @property
    def articulation_limit(self) -> float:
        """Limit of the commanded angle, rad (the actuator's)."""
        if isinstance(self.actuator, HydraulicSteer):
            return float(self.actuator.cylinders.articulation_limit)  # type: ignore[union-attr]
        return float(self.actuator.max_angle)

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> PathFollower:
        """From a scenario table: ``path`` (a path table), ``actuator`` (a servo or hydraulic steering table
        without its reference), the other fields by name."""
        fields = {f.name for f in dataclasses.fields(cls) if f.init}
        v.check_keys(where, data, fields)
        if "path" not in data or "actuator" not in data:
            raise ConfigError(f"{where}: mode 'path' needs 'path' and 'actuator'")
        from .paths import path_from_dict

        args = dict(data)
        args["path"] = path_from_dict(args["path"], where=f"{where}.path")
        act = steer_from_dict({"alpha": 0.0, **args["actuator"]} if isinstance(args["actuator"], dict)
                              else args["actuator"], where=f"{where}.actuator")
        if not isinstance(act, (SteerServo, HydraulicSteer)):
            raise ConfigError(f"{where}.actuator.mode: expected 'servo' or 'hydraulic'")
        args["actuator"] = act
        return cls(**args)

    def speed_caps(self) -> Any:
        """The speed cap at each waypoint, m/s (the core's `curvature_speed` of the Menger curvature)."""
        import numpy as np

        from ..core import pathfollow as pf

        kappa = self.path.curvature()
        if self.lateral_acceleration is None:
            return np.full(kappa.size, 1e6)
        return np.array([pf.curvature_speed(float(k), 1e6, self.lateral_acceleration) for k in kappa])

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """The arc-length state: the projection of the initial front CG on the whole path."""
        from ..core import artsteer as AS
        from ..core import pathfollow as pf

        pth = self.path
        _, sp, _, _ = pf.project(pth.x, pth.y, pth.s, float(x[S.X1]), float(x[S.Y1]), 1, pth.x.size)
        x[int(c[AS.PF_STATE])] = sp
        if isinstance(self.actuator, HydraulicSteer):
            self.actuator.initial_states(x, c, vehicle)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        from ..core import artsteer as AS

        pk.set(C.STEER_KIND, self.core_kind)
        pk.set(AS.PF_ON, 1.0)
        pk.set(C.STEER_STATES, pk.add_states(AS.PF_STATE, ["path_s_hat"]))
        act = self.actuator
        labels = list(AS.PATH_OUTPUTS)
        if isinstance(act, HydraulicSteer):
            pk.set(AS.PF_ACTUATOR, AS.PF_HYDRAULIC)
            pk.set(AS.HY_COMMAND, AS.HY_SERVO)
            act.cylinders.pack(pk, act.compressible, act.gain, act.lock_damping)  # type: ignore[union-attr]
            labels += list(AS.HYDRAULIC_OUTPUTS)
        else:
            pk.set(AS.PF_ACTUATOR, AS.PF_SERVO)
            pk.set_fields(act, SERVO_SLOTS)
        pk.set_fields(self, {"articulation_limit": AS.PF_ALPHA_MAX, "lookahead_min": AS.PF_LD_MIN,
                             "lookahead_time": AS.PF_LD_TIME, "window": AS.PF_WINDOW, "s_gain": AS.PF_S_GAIN})
        pk.set(AS.PF_SPEED_ON, 0.0 if self.lateral_acceleration is None else 1.0)
        pk.set(AS.PF_PREVIEW, self.preview)
        pth = self.path
        pk.set(AS.PF_N, pth.x.size)
        pk.set(AS.PF_OFF, float(C.HEADER_SIZE + len(pk.tail)))
        for arr in (pth.x, pth.y, pth.s, self.speed_caps()):
            pk.tail.extend(float(a) for a in arr)
        pk.add_outputs(C.STEER_N_OUTPUTS, labels)
