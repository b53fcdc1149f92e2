"""The ideal steering modes: alpha prescribed, a steer moment, an articulation servo.

- `PrescribedSteer`: alpha(t) prescribed (the paper's assumption); the
  steer moment M(t) is an output;
- `SteerMoment`: M(t) given, alpha free;
- `SteerServo`: M from a PD law on alpha with moment and angle limits.

The steering of the real vehicle is in `atvsim.model.hydraulics` (cylinders,
valve and pump) and `atvsim.model.pathfollowing` (pure pursuit of a path).
Each is a registered `atvsim.model.registry.SteerMode`; it describes its law
and packs it; the law is evaluated only by the compiled core
(``atvsim.core.controls.inputs``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from .. import _validate as v
from ..core import controls as C
from ..core import state as S
from ..errors import ConfigError
from .packing import ControlPacker, PackContext
from .profiles import Profile, check_range
from .registry import MAX_GAIN, InputSpec, SteerMode, as_profile

__all__ = ["PrescribedSteer", "SteerMoment", "SteerServo"]

#: Largest steer moment, N m (far beyond any real vehicle; it keeps every force finite).
MAX_MOMENT = 1e8
#: The servo's fields and their header slots (`atvsim.core.controls`), for every steering that packs a servo.
SERVO_SLOTS = {"kp": C.SERVO_KP, "kd": C.SERVO_KD, "max_moment": C.SERVO_MAX_MOMENT, "max_angle": C.SERVO_MAX_ANGLE}


@dataclass(frozen=True, kw_only=True)
class PrescribedSteer(SteerMode, key="prescribed"):
    """Articulation angle prescribed as a profile alpha(t), rad (the paper's assumption).

    The steer moment that realises it is solved and reported.
    """

    alpha: Profile | float = 0.0
    mode: ClassVar[int] = S.MODE_PRESCRIBED
    core_kind: ClassVar[int] = C.STEER_PRESCRIBED
    units: ClassVar[Mapping[str, str]] = {"alpha": "rad"}

    def __post_init__(self) -> None:
        a = as_profile("steer.alpha", self.alpha)
        check_range(a, "steer.alpha", gt=-math.pi, lt=math.pi, unit="rad")
        object.__setattr__(self, "alpha", a)

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): the profile's at t = 0."""
        return float(self.alpha.value(0.0)), float(self.alpha.rate(0.0))

    def hold(self, x: Any, moment: float) -> dict[str, float]:
        """No inputs: alpha follows its profile (the linear model's input is the articulation acceleration)."""
        return {}

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, self.core_kind)
        pk.profile(C.OFF_STEER, self.alpha, "steer.alpha")


@dataclass(frozen=True, kw_only=True)
class SteerMoment(SteerMode, key="moment"):
    """Steer moment M(t) about the joint, N m (+M on the front unit, -M on the rear); alpha free."""

    moment: Profile | float = 0.0
    mode: ClassVar[int] = S.MODE_MOMENT
    core_kind: ClassVar[int] = C.STEER_MOMENT
    inputs: ClassVar[tuple[InputSpec, ...]] = (
        InputSpec("M", "N m", "steer moment (+ on the front unit)", "steer", "moment", C.OFF_STEER),)
    units: ClassVar[Mapping[str, str]] = {"moment": "N m"}

    def __post_init__(self) -> None:
        object.__setattr__(self, "moment", check_range(as_profile("steer.moment", self.moment), "steer.moment",
                                                       ge=-MAX_MOMENT, le=MAX_MOMENT, unit="N m"))

    def hold(self, x: Any, moment: float) -> dict[str, float]:
        """The moment itself."""
        return {"M": moment}

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, self.core_kind)
        pk.profile(C.OFF_STEER, self.moment, "steer.moment")


@dataclass(frozen=True, kw_only=True)
class SteerServo(SteerMode, key="servo"):
    """Articulation servo: M = clip(kp (a_ref - alpha) + kd (da_ref - dalpha), +-max_moment).

    Parameters
    ----------
    alpha : Profile or float
        Reference angle, rad; clipped to +-max_angle.
    kp : float
        Stiffness, N m/rad (> 0).
    kd : float
        Damping, N m s/rad (>= 0).
    max_moment : float, optional
        Moment limit, N m (default: none).
    max_angle : float, optional
        Limit of the reference angle, rad, in (0, pi) (default 1.2).
    """

    alpha: Profile | float = 0.0
    kp: float = 2000.0
    kd: float = 200.0
    max_moment: float = math.inf
    max_angle: float = 1.2
    mode: ClassVar[int] = S.MODE_MOMENT
    core_kind: ClassVar[int] = C.STEER_SERVO
    inputs: ClassVar[tuple[InputSpec, ...]] = (
        InputSpec("alpha_ref", "rad", "reference articulation angle of the servo", "steer", "alpha", C.OFF_STEER),)
    units: ClassVar[Mapping[str, str]] = {"alpha": "rad", "kp": "N m/rad", "kd": "N m s/rad", "max_moment": "N m",
                                          "max_angle": "rad"}

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", as_profile("steer.alpha", self.alpha))
        object.__setattr__(self, "kp", v.real("steer.kp", self.kp, gt=0, le=MAX_GAIN, unit="N m/rad"))
        object.__setattr__(self, "kd", v.real("steer.kd", self.kd, ge=0, le=MAX_GAIN, unit="N m s/rad"))
        mm = self.max_moment
        if not (isinstance(mm, (int, float)) and not isinstance(mm, bool) and mm > 0):
            raise ConfigError(f"steer.max_moment = {mm!r}: expected a number > 0 N m")
        object.__setattr__(self, "max_angle", v.real("steer.max_angle", self.max_angle, gt=0, lt=math.pi, unit="rad"))

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): the reference at t = 0 within +-max_angle, at rest."""
        a0 = float(self.alpha.value(0.0))
        return max(-self.max_angle, min(self.max_angle, a0)), 0.0

    def hold(self, x: Any, moment: float) -> dict[str, float]:
        """The reference that gives ``moment`` at rest: ``M = kp (ref - alpha)``."""
        if abs(moment) >= self.max_moment:
            raise ConfigError(f"steer.max_moment = {self.max_moment:g} N m: the operating point needs "
                              f"{moment:.6g} N m")
        ref = float(x[S.ALPHA]) + moment / self.kp
        if abs(ref) >= self.max_angle:
            raise ConfigError(f"steer.max_angle = {self.max_angle:g} rad: the operating point needs a reference "
                              f"of {ref:.6g} rad")
        return {"alpha_ref": ref}

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, self.core_kind)
        pk.set_fields(self, SERVO_SLOTS)
        pk.profile(C.OFF_STEER, self.alpha, "steer.alpha")
