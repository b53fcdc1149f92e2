"""Drives (track driving forces) and steering (articulation) inputs.

Drives, in thrust mode (the four track driving forces are inputs):

- :class:`ThrustDrive`: four thrust time profiles (N);
- `SpeedHold`: a PI controller on the front unit's forward speed, its
  total thrust shared among the tracks by a `ThrustSplit`;
- `PowerDrive`: the tracks deliver a given power (an engine at full throttle):
  total thrust P / v, limited at low speed.

Drives on soil (`atvsim.model.terrain.SoilGround`: the thrust is what the soil gives
back for the belts' slip, an output):

- `TrackSpeedDrive`: the four belt speeds as time profiles (m/s);
- `SprocketTorqueDrive`: the four sprocket torques as time profiles (N m), each belt's
  speed a state driven by its torque against the soil's shear thrust through the
  rotary inertia of sprocket and belt;
- `SpeedHold` with ``actuator="belt-speed"`` or ``"torque"``: the PI speed hold acting
  through the belt speeds or the sprocket torques.

Steering:

- :class:`PrescribedSteer`: alpha(t) prescribed (the paper's assumption); the
  steer moment M(t) is an output;
- :class:`SteerMoment`: M(t) given, alpha free;
- :class:`SteerServo`: M from a PD law on alpha with moment and angle limits.

All are frozen, keyword-only dataclasses; profiles accept a number for a constant.
Each describes its law and packs it into the control array (``pack``); the
law itself (the PI controller, the servo, the split) is evaluated only by the
compiled core, ``atvsim.core.controls.inputs``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from typing import ClassVar

from .. import _validate as v
from ..core import controls as C
from ..core import state as S
from ..core.kinematics import rear_velocity
from ..errors import ConfigError
from ..core import params as P
from .packing import ControlPacker, PackContext
from .profiles import Constant, Profile, check_range, profile_from_dict

__all__ = [
    "ThrustSplit",
    "ThrustDrive",
    "SpeedHold",
    "PowerDrive",
    "TrackSpeedDrive",
    "SprocketTorqueDrive",
    "ACTUATORS",
    "PrescribedSteer",
    "SteerMoment",
    "SteerServo",
    "Drive",
    "Steer",
    "drive_from_dict",
    "steer_from_dict",
]


#: What a `SpeedHold` acts through, by name, and the core codes.
ACTUATORS = {"thrust": C.ACTUATOR_THRUST, "belt-speed": C.ACTUATOR_BELT_SPEED, "torque": C.ACTUATOR_TORQUE}
_TRACKS = ("front_left", "front_right", "rear_left", "rear_right")
#: Labels of the belt-speed states of the sprocket-torque drives (front-left, front-right, rear-left, rear-right).
BELT_STATES = tuple(f"vt_{t}" for t in C.TRACK_TAGS)


def _require_soil(name: str, ctx: PackContext) -> None:
    if ctx.terrain.core_kind != P.TERRAIN_SOIL:
        raise ConfigError(f"drive = {name}: drives the belts and needs a SoilGround terrain "
                          f"(got {type(ctx.terrain).__name__})")


def _require_inertia(name: str, ctx: PackContext) -> None:
    for role in ("front", "rear"):
        if getattr(ctx.vehicle, role).track_inertia is None:
            raise ConfigError(f"vehicle {role}.track_inertia: not given; {name} needs the rotary inertia of "
                              "sprocket and belt (a vehicle field, kg m^2)")


def _no_slip_belts(x: Any, vehicle: Any) -> tuple[float, float, float, float]:
    """The four track lines' forward speeds at state ``x`` (belt speeds of zero slip), m/s."""
    hb = 0.5 * vehicle.B
    v1x, w1 = float(x[S.V1X]), float(x[S.W1])
    v2x, _, w2 = rear_velocity(v1x, float(x[S.V1Y]), w1, float(x[S.ALPHA]), float(x[S.DALPHA]), vehicle.L1H,
                               vehicle.L2H)
    return (v1x - w1 * hb, v1x + w1 * hb, float(v2x) - float(w2) * hb, float(v2x) + float(w2) * hb)


def _profile(name: str, value: Any) -> Profile:
    if isinstance(value, Profile):
        return value
    if isinstance(value, dict):
        return profile_from_dict(value, where=name)
    return Constant(level=v.real(name, value))


@dataclass(frozen=True, kw_only=True)
class ThrustSplit:
    """How a total thrust is shared among the four tracks.

    Parameters
    ----------
    front_share : float, optional
        Fraction of the total thrust on the front unit, in [0, 1] (default 0.5).
    differential : float, optional
        Left/right split on each unit, in [-1, 1]: the right track gets
        ``(1 + d)/2`` and the left ``(1 - d)/2`` of its unit's thrust
        (default 0: equal; d > 0 helps a left turn).
    """

    front_share: float = 0.5
    differential: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "front_share", v.real("front_share", self.front_share, ge=0, le=1))
        object.__setattr__(self, "differential", v.real("differential", self.differential, ge=-1, le=1))

    def split(self, total: float) -> tuple[float, float, float, float]:
        """(front-left, front-right, rear-left, rear-right) thrusts, N (the core's law)."""
        parts = C.split_thrust(float(total), self.front_share, self.differential)
        return float(parts[0]), float(parts[1]), float(parts[2]), float(parts[3])


@dataclass(frozen=True, kw_only=True)
class ThrustDrive:
    """Four track driving forces as time profiles, N (numbers mean constants).

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    front_left: Profile | float = 0.0
    front_right: Profile | float = 0.0
    rear_left: Profile | float = 0.0
    rear_right: Profile | float = 0.0

    def __post_init__(self) -> None:
        for name in ("front_left", "front_right", "rear_left", "rear_right"):
            object.__setattr__(self, name, _profile(f"drive.{name}", getattr(self, name)))

    @classmethod
    def equal(cls, total: float, split: ThrustSplit | None = None) -> ThrustDrive:
        """A constant total thrust (N) shared by ``split`` (default: equally)."""
        parts = (split or ThrustSplit()).split(v.real("total thrust", total, unit="N"))
        return cls(front_left=parts[0], front_right=parts[1], rear_left=parts[2], rear_right=parts[3])

    @property
    def has_state(self) -> bool:
        return False

    def breakpoints(self) -> tuple[float, ...]:
        pts: set[float] = set()
        for name in ("front_left", "front_right", "rear_left", "rear_right"):
            pts.update(getattr(self, name).breakpoints)
        return tuple(sorted(pts))

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        pk.set(C.DRIVE_KIND, C.DRIVE_THRUST)
        for slot, name in ((C.OFF_FL, "front_left"), (C.OFF_FR, "front_right"), (C.OFF_RL, "rear_left"),
                           (C.OFF_RR, "rear_right")):
            pk.profile(slot, getattr(self, name), f"drive.{name}")


@dataclass(frozen=True, kw_only=True)
class SpeedHold:
    """PI speed hold on the front unit's forward speed v1x, through the thrusts, belt speeds or torques.

    ``e = v_ref(t) - v1x``, ``PI = kp e + ki integral(e)``. By ``actuator``:

    - ``"thrust"`` (firm and soft ground): total thrust = feedforward + PI, clipped to
      +-max_thrust, shared by ``split``;
    - ``"belt-speed"`` (soil): every belt runs at ``belt_ratios[k] (v_ref + PI)``, the command
      clipped to +-max_belt_speed (the integral supplies the slip);
    - ``"torque"`` (soil): total sprocket torque = PI, clipped to +-max_torque, shared by
      ``split``; the belt speeds are states (`SprocketTorqueDrive`).

    Parameters
    ----------
    speed : Profile or float
        Reference forward speed, m/s (>= 0).
    kp : float or None, optional
        Proportional gain: N/(m/s) (thrust; default 4 (m1 + m2) per second), - (belt speed;
        default 1), N m/(m/s) (torque; default 4 (m1 + m2) r per second, r the mean sprocket radius).
    ki : float or None, optional
        Integral gain: N/m (thrust; default 4 (m1 + m2) per second squared), 1/s (belt speed;
        default 2), N m/m (torque; default 4 (m1 + m2) r per second squared).
    feedforward : bool, optional
        Thrust actuator: add the straight-running resistance c_lon (m1 + m2) g (default True).
        The belt-speed command already contains v_ref; the torque actuator has no feedforward.
    max_thrust : float, optional
        Limit of the total thrust, N (default: none).
    split : ThrustSplit, optional
        How the total thrust or torque is shared (default: equally).
    actuator : str, optional
        ``"thrust"`` (default), ``"belt-speed"`` or ``"torque"``.
    belt_ratios : tuple of 4 floats, optional
        Belt-speed actuator: each belt's factor (front-left, front-right, rear-left, rear-right)
        on the command, in [-10, 10] (default 1, 1, 1, 1: equal belt speeds).
    max_belt_speed : float, optional
        Limit of the commanded belt speed, m/s (default: none).
    max_torque : float, optional
        Limit of the total sprocket torque, N m (default: none).
    """

    speed: Profile | float = 1.0
    kp: float | None = None
    ki: float | None = None
    feedforward: bool = True
    max_thrust: float = math.inf
    split: ThrustSplit = field(default_factory=ThrustSplit)
    actuator: str = "thrust"
    belt_ratios: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    max_belt_speed: float = math.inf
    max_torque: float = math.inf

    def __post_init__(self) -> None:
        sp = _profile("drive.speed", self.speed)
        check_range(sp, "drive.speed", ge=0, unit="m/s")
        object.__setattr__(self, "speed", sp)
        if not isinstance(self.actuator, str) or self.actuator not in ACTUATORS:
            raise ConfigError(f"drive.actuator = {self.actuator!r}: expected one of {', '.join(ACTUATORS)}")
        units = {"thrust": ("N/(m/s)", "N/m"), "belt-speed": ("(m/s)/(m/s)", "1/s"),
                 "torque": ("N m/(m/s)", "N m/m")}[self.actuator]
        if self.kp is not None:
            object.__setattr__(self, "kp", v.real("drive.kp", self.kp, ge=0, unit=units[0]))
        if self.ki is not None:
            object.__setattr__(self, "ki", v.real("drive.ki", self.ki, ge=0, unit=units[1]))
        br = self.belt_ratios
        if not (isinstance(br, tuple | list) and len(br) == 4):
            raise ConfigError(f"drive.belt_ratios = {br!r}: expected four numbers (front-left, front-right, "
                              "rear-left, rear-right)")
        object.__setattr__(self, "belt_ratios", tuple(v.real(f"drive.belt_ratios[{k}]", x, ge=-10, le=10)
                                                      for k, x in enumerate(br)))
        for name, unit in (("max_belt_speed", "m/s"), ("max_torque", "N m")):
            lim = getattr(self, name)
            if not (isinstance(lim, (int, float)) and not isinstance(lim, bool) and lim > 0):
                raise ConfigError(f"drive.{name} = {lim!r}: expected a number > 0 {unit}")
        if not isinstance(self.feedforward, bool):
            raise ConfigError(f"drive.feedforward = {self.feedforward!r}: expected true or false")
        mt = self.max_thrust
        if not (isinstance(mt, (int, float)) and not isinstance(mt, bool) and mt > 0):
            raise ConfigError(f"drive.max_thrust = {mt!r}: expected a number > 0 N")
        if not isinstance(self.split, ThrustSplit):
            raise ConfigError(f"drive.split = {self.split!r}: expected a ThrustSplit")

    @property
    def has_state(self) -> bool:
        return True

    @property
    def drives_belts(self) -> bool:
        """Whether it acts through the belts (belt speeds or sprocket torques: soil only)."""
        return self.actuator != "thrust"

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(self.speed.breakpoints)

    def gains(self, vehicle: Any) -> tuple[float, float]:
        """(kp, ki) for ``vehicle``: the given gains, or the defaults of the actuator (class docstring)."""
        mass = vehicle.m1 + vehicle.m2
        if self.actuator == "belt-speed":
            dkp, dki = 1.0, 2.0
        elif self.actuator == "torque":
            radii = [u.sprocket_radius for u in (vehicle.front, vehicle.rear) if u.sprocket_radius is not None]
            r = sum(radii) / len(radii) if radii else 1.0
            dkp = dki = 4.0 * mass * r
        else:
            dkp = dki = 4.0 * mass
        return (dkp if self.kp is None else self.kp, dki if self.ki is None else self.ki)

    def feedforward_thrust(self, vehicle: Any, terrain: Any, gravity: float) -> float:
        """The feedforward total thrust, N: c_lon (m1 + m2) g on a built-in terrain, else 0 (and 0 on soil)."""
        if self.feedforward and self.actuator == "thrust" and terrain.core_kind is not None:
            return float(terrain.coefficients[1] * (vehicle.m1 + vehicle.m2) * gravity)
        return 0.0

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """Torque actuator: start the belts at the track lines' speeds (zero slip)."""
        if self.actuator == "torque":
            x[S.N_STATE:S.N_STATE + 4] = _no_slip_belts(x, vehicle)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        kp, ki = self.gains(ctx.vehicle)
        pk.set(C.DRIVE_KIND, C.DRIVE_SPEED_HOLD)
        pk.set(C.KP, kp)
        pk.set(C.KI, ki)
        pk.set(C.FEEDFORWARD, self.feedforward_thrust(ctx.vehicle, ctx.terrain, ctx.gravity))
        pk.set(C.MAX_THRUST, self.max_thrust)
        pk.set(C.FRONT_SHARE, self.split.front_share)
        pk.set(C.DIFFERENTIAL, self.split.differential)
        pk.set(C.ACTUATOR, ACTUATORS[self.actuator])
        pk.profile(C.OFF_SPEED, self.speed, "drive.speed")
        if self.drives_belts:
            _require_soil(f"SpeedHold(actuator={self.actuator!r})", ctx)
            for k, ratio in enumerate(self.belt_ratios):
                pk.set(C.BELT_RATIO_FL + k, ratio)
            pk.set(C.MAX_BELT_SPEED, self.max_belt_speed)
            pk.set(C.MAX_TORQUE, self.max_torque)
            if self.actuator == "torque":
                _require_inertia("SpeedHold(actuator='torque')", ctx)
                pk.add_states(C.DRIVE_STATES, list(BELT_STATES))
            pk.add_outputs(C.DRIVE_N_OUTPUTS, list(C.SOIL_OUTPUT_NAMES))


# --8<-- [start:power-class]
@dataclass(frozen=True, kw_only=True)
class PowerDrive:
    """The tracks deliver the power ``power`` (an engine at full throttle): total thrust P / v.

    Total thrust = min(P(t) / max(v1x, min_speed), max_thrust), shared by ``split``.

    Parameters
    ----------
    power : Profile or float
        Power delivered at the tracks, W (>= 0).
    min_speed : float, optional
        Below this front forward speed the thrust stops rising, m/s (> 0, default 0.1).
    max_thrust : float, optional
        Limit of the total thrust (adhesion, gearing), N (default: none).
    split : ThrustSplit, optional
        How the total is shared (default: equally).
    """

    power: Profile | float = 0.0
    min_speed: float = 0.1
    max_thrust: float = math.inf
    split: ThrustSplit = field(default_factory=ThrustSplit)

    def __post_init__(self) -> None:
        pw = _profile("drive.power", self.power)
        check_range(pw, "drive.power", ge=0, unit="W")
        object.__setattr__(self, "power", pw)
        object.__setattr__(self, "min_speed", v.real("drive.min_speed", self.min_speed, gt=0, le=100, unit="m/s"))
        mt = self.max_thrust
        if not (isinstance(mt, (int, float)) and not isinstance(mt, bool) and mt > 0):
            raise ConfigError(f"drive.max_thrust = {mt!r}: expected a number > 0 N")
        if not isinstance(self.split, ThrustSplit):
            raise ConfigError(f"drive.split = {self.split!r}: expected a ThrustSplit")

    @property
    def has_state(self) -> bool:
        return False

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(self.power.breakpoints)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        pk.set(C.DRIVE_KIND, C.DRIVE_POWER)
        pk.set(C.MIN_SPEED, self.min_speed)
        pk.set(C.MAX_THRUST, self.max_thrust)
        pk.set(C.FRONT_SHARE, self.split.front_share)
        pk.set(C.DIFFERENTIAL, self.split.differential)
        pk.profile(C.OFF_POWER, self.power, "drive.power")
# --8<-- [end:power-class]


@dataclass(frozen=True, kw_only=True)
class TrackSpeedDrive:
    """The four belt speeds as time profiles, m/s (numbers mean constants); soil only.

    Each belt runs at its profile's speed relative to the body (``v_t = r omega_sprocket``;
    > 0 drives forward); the thrust is the soil's shear for the belt's slip, an output, like
    the sprocket torque ``r F_x`` that holds the speed.

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    front_left: Profile | float = 0.0
    front_right: Profile | float = 0.0
    rear_left: Profile | float = 0.0
    rear_right: Profile | float = 0.0

    def __post_init__(self) -> None:
        for name in _TRACKS:
            object.__setattr__(self, name, _profile(f"drive.{name}", getattr(self, name)))

    @classmethod
    def equal(cls, speed: float) -> TrackSpeedDrive:
        """All four belts at one constant speed (m/s)."""
        vt = v.real("belt speed", speed, unit="m/s")
        return cls(front_left=vt, front_right=vt, rear_left=vt, rear_right=vt)

    @property
    def has_state(self) -> bool:
        return False

    @property
    def drives_belts(self) -> bool:
        return True

    def breakpoints(self) -> tuple[float, ...]:
        pts: set[float] = set()
        for name in _TRACKS:
            pts.update(getattr(self, name).breakpoints)
        return tuple(sorted(pts))

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        _require_soil("TrackSpeedDrive", ctx)
        pk.set(C.DRIVE_KIND, C.DRIVE_TRACK_SPEED)
        for k, name in enumerate(_TRACKS):
            pk.profile(C.OFF_TRACK_FL + k, getattr(self, name), f"drive.{name}")
        pk.add_outputs(C.DRIVE_N_OUTPUTS, list(C.SOIL_OUTPUT_NAMES))


@dataclass(frozen=True, kw_only=True)
class SprocketTorqueDrive:
    """The four sprocket torques as time profiles, N m (numbers mean constants); soil only.

    Each track's belt speed ``v_t`` is a state (``vt_1L`` ...):
    ``J domega/dt = T - r F_x``, ``v_t = r omega``, with the vehicle's ``sprocket_radius`` r and
    ``track_inertia`` J and the soil's shear thrust F_x at the current loads. The belts
    start at the track lines' speeds (zero slip) unless ``x0`` names them.

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    front_left: Profile | float = 0.0
    front_right: Profile | float = 0.0
    rear_left: Profile | float = 0.0
    rear_right: Profile | float = 0.0

    def __post_init__(self) -> None:
        for name in _TRACKS:
            object.__setattr__(self, name, _profile(f"drive.{name}", getattr(self, name)))

    @classmethod
    def equal(cls, total: float, split: ThrustSplit | None = None) -> SprocketTorqueDrive:
        """A constant total sprocket torque (N m) shared by ``split`` (default: equally)."""
        parts = (split or ThrustSplit()).split(v.real("total torque", total, unit="N m"))
        return cls(front_left=parts[0], front_right=parts[1], rear_left=parts[2], rear_right=parts[3])

    @property
    def has_state(self) -> bool:
        return True

    @property
    def drives_belts(self) -> bool:
        return True

    def breakpoints(self) -> tuple[float, ...]:
        pts: set[float] = set()
        for name in _TRACKS:
            pts.update(getattr(self, name).breakpoints)
        return tuple(sorted(pts))

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """Start the belts at the track lines' speeds (zero slip)."""
        x[S.N_STATE:S.N_STATE + 4] = _no_slip_belts(x, vehicle)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        _require_soil("SprocketTorqueDrive", ctx)
        _require_inertia("SprocketTorqueDrive", ctx)
        pk.set(C.DRIVE_KIND, C.DRIVE_TORQUE)
        for k, name in enumerate(_TRACKS):
            pk.profile(C.OFF_TRACK_FL + k, getattr(self, name), f"drive.{name}")
        pk.add_states(C.DRIVE_STATES, list(BELT_STATES))
        pk.add_outputs(C.DRIVE_N_OUTPUTS, list(C.SOIL_OUTPUT_NAMES))


@dataclass(frozen=True, kw_only=True)
class PrescribedSteer:
    """Articulation angle prescribed as a profile alpha(t), rad (the paper's assumption).

    The steer moment that realises it is solved and reported.
    """

    alpha: Profile | float = 0.0
    mode: ClassVar[int] = S.MODE_PRESCRIBED

    def __post_init__(self) -> None:
        a = _profile("steer.alpha", self.alpha)
        check_range(a, "steer.alpha", gt=-math.pi, lt=math.pi, unit="rad")
        object.__setattr__(self, "alpha", a)

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(self.alpha.breakpoints)

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): the profile's at t = 0."""
        return float(self.alpha.value(0.0)), float(self.alpha.rate(0.0))

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, C.STEER_PRESCRIBED)
        pk.profile(C.OFF_STEER, self.alpha, "steer.alpha")


@dataclass(frozen=True, kw_only=True)
class SteerMoment:
    """Steer moment M(t) about the joint, N m (+M on the front unit, -M on the rear); alpha free."""

    moment: Profile | float = 0.0
    mode: ClassVar[int] = S.MODE_MOMENT

    def __post_init__(self) -> None:
        object.__setattr__(self, "moment", _profile("steer.moment", self.moment))

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(self.moment.breakpoints)

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): straight, at rest (override with ``x0``)."""
        return 0.0, 0.0

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, C.STEER_MOMENT)
        pk.profile(C.OFF_STEER, self.moment, "steer.moment")


@dataclass(frozen=True, kw_only=True)
class SteerServo:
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

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", _profile("steer.alpha", self.alpha))
        object.__setattr__(self, "kp", v.real("steer.kp", self.kp, gt=0, unit="N m/rad"))
        object.__setattr__(self, "kd", v.real("steer.kd", self.kd, ge=0, unit="N m s/rad"))
        mm = self.max_moment
        if not (isinstance(mm, (int, float)) and not isinstance(mm, bool) and mm > 0):
            raise ConfigError(f"steer.max_moment = {mm!r}: expected a number > 0 N m")
        object.__setattr__(self, "max_angle", v.real("steer.max_angle", self.max_angle, gt=0, lt=math.pi, unit="rad"))

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(self.alpha.breakpoints)

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): the reference at t = 0 within +-max_angle, at rest."""
        a0 = float(self.alpha.value(0.0))
        return max(-self.max_angle, min(self.max_angle, a0)), 0.0

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        pk.set(C.STEER_KIND, C.STEER_SERVO)
        pk.set(C.SERVO_KP, self.kp)
        pk.set(C.SERVO_KD, self.kd)
        pk.set(C.SERVO_MAX_MOMENT, self.max_moment)
        pk.set(C.SERVO_MAX_ANGLE, self.max_angle)
        pk.profile(C.OFF_STEER, self.alpha, "steer.alpha")


Drive = ThrustDrive | SpeedHold | PowerDrive | TrackSpeedDrive | SprocketTorqueDrive
Steer = PrescribedSteer | SteerMoment | SteerServo


def drive_from_dict(data: Any, *, where: str = "drive") -> Drive:
    """A drive from a TOML table: ``kind = "thrust"``, ``"speed-hold"``, ``"power"``, ``"track-speed"`` or ``"torque"``.

    ``track-speed``: ``front_left`` ... (belt speeds, m/s) or ``speed`` (all four);
    ``torque``: ``front_left`` ... (sprocket torques, N m) or ``total`` (shared by
    ``front_share``, ``differential``); ``speed-hold`` takes ``actuator`` (``thrust``,
    ``belt-speed``, ``torque``), ``belt_ratios``, ``max_belt_speed``, ``max_torque``.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with a 'kind' key, got {data!r}")
    kind = data.get("kind")
    try:
        if kind == "thrust":
            keys = {"front_left", "front_right", "rear_left", "rear_right", "total", "front_share", "differential"}
            v.check_keys(where, data, keys | {"kind"})
            if "total" in data:
                if set(data) & {"front_left", "front_right", "rear_left", "rear_right"}:
                    raise ConfigError(f"{where}: give either 'total' or the four track thrusts, not both")
                split = ThrustSplit(front_share=data.get("front_share", 0.5), differential=data.get("differential", 0.0))
                return ThrustDrive.equal(v.real(f"{where}.total", data["total"], unit="N"), split)
            return ThrustDrive(**{k: data[k] for k in data if k != "kind"})
        if kind == "speed-hold":
            own = ("speed", "kp", "ki", "feedforward", "max_thrust", "actuator", "belt_ratios", "max_belt_speed",
                   "max_torque")
            keys = {*own, "front_share", "differential"}
            v.check_keys(where, data, keys | {"kind"})
            split = ThrustSplit(front_share=data.get("front_share", 0.5), differential=data.get("differential", 0.0))
            args = {k: data[k] for k in own if k in data}
            return SpeedHold(split=split, **args)
        if kind == "track-speed":
            v.check_keys(where, data, {*_TRACKS, "speed", "kind"})
            if "speed" in data:
                if set(data) & set(_TRACKS):
                    raise ConfigError(f"{where}: give either 'speed' or the four belt speeds, not both")
                return TrackSpeedDrive.equal(v.real(f"{where}.speed", data["speed"], unit="m/s"))
            return TrackSpeedDrive(**{k: data[k] for k in data if k != "kind"})
        if kind == "torque":
            v.check_keys(where, data, {*_TRACKS, "total", "front_share", "differential", "kind"})
            if "total" in data:
                if set(data) & set(_TRACKS):
                    raise ConfigError(f"{where}: give either 'total' or the four sprocket torques, not both")
                split = ThrustSplit(front_share=data.get("front_share", 0.5), differential=data.get("differential", 0.0))
                return SprocketTorqueDrive.equal(v.real(f"{where}.total", data["total"], unit="N m"), split)
            return SprocketTorqueDrive(**{k: data[k] for k in data if k != "kind"})
        if kind == "power":
            keys = {"power", "min_speed", "max_thrust", "front_share", "differential"}
            v.check_keys(where, data, keys | {"kind"})
            split = ThrustSplit(front_share=data.get("front_share", 0.5), differential=data.get("differential", 0.0))
            return PowerDrive(split=split, **{k: data[k] for k in ("power", "min_speed", "max_thrust") if k in data})
    except ConfigError as exc:
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(where) else f"{where}: {msg}") from None
    raise ConfigError(f"{where}.kind = {kind!r}: expected 'thrust', 'speed-hold', 'power', 'track-speed' or 'torque'")


def steer_from_dict(data: Any, *, where: str = "steer") -> Steer:
    """Steering from a TOML table: ``mode = "prescribed"``, ``"moment"`` or ``"servo"``."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with a 'mode' key, got {data!r}")
    mode = data.get("mode")
    table = {"prescribed": (PrescribedSteer, {"alpha"}), "moment": (SteerMoment, {"moment"}),
             "servo": (SteerServo, {"alpha", "kp", "kd", "max_moment", "max_angle"})}
    if not isinstance(mode, str) or mode not in table:
        raise ConfigError(f"{where}.mode = {mode!r}: expected one of {', '.join(table)}")
    cls, keys = table[mode]
    v.check_keys(where, data, keys | {"mode"})
    try:
        return cls(**{k: data[k] for k in keys if k in data})  # type: ignore[no-any-return]
    except ConfigError as exc:
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(where) else f"{where}: {msg}") from None
