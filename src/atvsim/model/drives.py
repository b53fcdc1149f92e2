"""The drives: the track driving forces, or on soil the belts' speeds or sprocket torques.

Drives in thrust mode (the four track driving forces are inputs):

- `ThrustDrive`: four thrust time profiles (N);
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

All are frozen, keyword-only dataclasses; profiles accept a number for a constant.
Each is a registered `atvsim.model.registry.DriveMode` (its scenario name, core
kind, inputs, units and reader); it describes its law and packs it into the
control array (``pack``); the law itself (the PI controller, the split) is
evaluated only by the compiled core, ``atvsim.core.controls.inputs``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from .. import _validate as v
from ..core import controls as C
from ..core import params as P
from ..core import state as S
from ..core.kinematics import rear_velocity
from ..errors import ConfigError
from .packing import ControlPacker, PackContext
from .profiles import Profile, check_range
from .registry import MAX_GAIN, DriveMode, InputSpec, as_profile

__all__ = [
    "ThrustSplit",
    "ThrustDrive",
    "SpeedHold",
    "PowerDrive",
    "TrackSpeedDrive",
    "SprocketTorqueDrive",
]


#: Physical bounds of the inputs (far beyond any real vehicle; they keep every force finite).
MAX_THRUST = 1e8  # N, a track's (or the total) driving force
MAX_SPEED = 100.0  # m/s
MAX_POWER = 1e9  # W
#: What a `SpeedHold` acts through, by name, and the core codes.
ACTUATORS = {"thrust": C.ACTUATOR_THRUST, "belt-speed": C.ACTUATOR_BELT_SPEED, "torque": C.ACTUATOR_TORQUE}
_TRACKS = ("front_left", "front_right", "rear_left", "rear_right")
_WHERE = ("front-left", "front-right", "rear-left", "rear-right")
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
class ThrustDrive(DriveMode, key="thrust"):
    """Four track driving forces as time profiles, N (numbers mean constants).

    Scenario table: ``kind = "thrust"`` with ``front_left`` ... or ``total`` (shared by
    ``front_share``, ``differential``).

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    core_kind: ClassVar[int] = C.DRIVE_THRUST
    inputs: ClassVar[tuple[InputSpec, ...]] = tuple(
        InputSpec(f"F{tag}", "N", f"driving force of the {w} track", "drive", f, s)
        for tag, w, f, s in zip(C.TRACK_TAGS, _WHERE, _TRACKS, (C.OFF_FL, C.OFF_FR, C.OFF_RL, C.OFF_RR)))
    units: ClassVar[Mapping[str, str]] = {f: "N" for f in _TRACKS}

    front_left: Profile | float = 0.0
    front_right: Profile | float = 0.0
    rear_left: Profile | float = 0.0
    rear_right: Profile | float = 0.0

    def __post_init__(self) -> None:
        for name in ("front_left", "front_right", "rear_left", "rear_right"):
            prof = check_range(as_profile(f"drive.{name}", getattr(self, name)), f"drive.{name}", ge=-MAX_THRUST,
                               le=MAX_THRUST, unit="N")
            object.__setattr__(self, name, prof)

    @classmethod
    def equal(cls, total: float, split: ThrustSplit | None = None) -> ThrustDrive:
        """A constant total thrust (N) shared by ``split`` (default: equally)."""
        parts = (split or ThrustSplit()).split(v.real("total thrust", total, ge=-MAX_THRUST, le=MAX_THRUST, unit="N"))
        return cls(front_left=parts[0], front_right=parts[1], rear_left=parts[2], rear_right=parts[3])

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> ThrustDrive:
        """From a scenario table: the four track thrusts, or ``total`` with ``front_share``, ``differential``."""
        v.check_keys(where, data, {*_TRACKS, "total", "front_share", "differential"})
        if "total" in data:
            if set(data) & set(_TRACKS):
                raise ConfigError(f"{where}: give either 'total' or the four track thrusts, not both")
            return cls.equal(v.real(f"{where}.total", data["total"], unit="N"), _split(data))
        _no_split_without_total(data, where)
        return cls(**data)

    def hold(self, model: Any, x: Any, thrusts: tuple[float, ...], kind: str) -> dict[str, float]:
        """The four thrusts as they are."""
        return {s.name: float(t) for s, t in zip(self.inputs, thrusts)}

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        pk.set(C.DRIVE_KIND, self.core_kind)
        for slot, name in ((C.OFF_FL, "front_left"), (C.OFF_FR, "front_right"), (C.OFF_RL, "rear_left"),
                           (C.OFF_RR, "rear_right")):
            pk.profile(slot, getattr(self, name), f"drive.{name}")


@dataclass(frozen=True, kw_only=True)
class SpeedHold(DriveMode, key="speed-hold"):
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
        Thrust actuator: add the straight-running resistance c_lon (m1 + m2) g cos(a) (default True;
        a the slope angle). The grade's pull m g sin(grade) depends on the heading and is left to the
        integral action. The belt-speed command already contains v_ref; the torque actuator has no
        feedforward.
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
    core_kind: ClassVar[int] = C.DRIVE_SPEED_HOLD
    inputs: ClassVar[tuple[InputSpec, ...]] = (
        InputSpec("v_ref", "m/s", "reference forward speed of the speed hold", "drive", "speed", C.OFF_SPEED, ge=0.0),)
    units: ClassVar[Mapping[str, str]] = {"speed": "m/s", "kp": "N/(m/s)", "ki": "N/m", "max_thrust": "N",
                                          "split.front_share": "1", "split.differential": "1",
                                          "max_belt_speed": "m/s", "max_torque": "N m"}
    soil_use: ClassVar[str] = "SpeedHold(actuator='belt-speed' or 'torque')"
    speed_integral: ClassVar[bool] = True

    def __post_init__(self) -> None:
        sp = as_profile("drive.speed", self.speed)
        check_range(sp, "drive.speed", ge=0, le=MAX_SPEED, unit="m/s")
        object.__setattr__(self, "speed", sp)
        if not isinstance(self.actuator, str) or self.actuator not in ACTUATORS:
            raise ConfigError(f"drive.actuator = {self.actuator!r}: expected one of {', '.join(ACTUATORS)}")
        units = {"thrust": ("N/(m/s)", "N/m"), "belt-speed": ("(m/s)/(m/s)", "1/s"),
                 "torque": ("N m/(m/s)", "N m/m")}[self.actuator]
        if self.kp is not None:
            object.__setattr__(self, "kp", v.real("drive.kp", self.kp, ge=0, le=MAX_GAIN, unit=units[0]))
        if self.ki is not None:
            object.__setattr__(self, "ki", v.real("drive.ki", self.ki, ge=0, le=MAX_GAIN, unit=units[1]))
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

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> SpeedHold:
        """From a scenario table: the fields by name, the split as ``front_share``, ``differential``."""
        own = ("speed", "kp", "ki", "feedforward", "max_thrust", "actuator", "belt_ratios", "max_belt_speed",
               "max_torque")
        v.check_keys(where, data, {*own, "front_share", "differential"})
        return cls(split=_split(data), **{k: data[k] for k in own if k in data})

    def initial_speed(self) -> float:
        """The reference speed at t = 0, m/s."""
        return float(self.speed.value(0.0))

    def hold(self, model: Any, x: Any, thrusts: tuple[float, ...], kind: str) -> dict[str, float]:
        """The reference at the state's speed; the integral state holds the thrust the split shares."""
        total = _shared_total(self, thrusts, kind)
        _, ki = self.gains(model.vehicle)
        if ki <= 0:
            raise ConfigError("drive.ki = 0: a speed hold without integral action holds no speed exactly; "
                              "use ki > 0 or a ThrustDrive")
        ff = self.feedforward_thrust(model.vehicle, model.terrain, model.gravity)
        x[S.SPEED_ERROR_INTEGRAL] = (total - ff) / ki
        return {"v_ref": float(x[S.V1X])}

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
        """The feedforward total thrust, N: c_lon (m1 + m2) g on a built-in terrain, else 0 (``gravity``: the
        normal component on a slope; 0 on soil, whose drives act through the belts)."""
        if self.feedforward and self.actuator == "thrust" and terrain.core_kind is not None:
            return float(terrain.coefficients[1] * (vehicle.m1 + vehicle.m2) * gravity)
        return 0.0

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """Torque actuator: start the belts at the track lines' speeds (zero slip)."""
        if self.actuator == "torque":
            x[S.N_STATE:S.N_STATE + S.N_TRACKS] = _no_slip_belts(x, vehicle)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        kp, ki = self.gains(ctx.vehicle)
        pk.set(C.DRIVE_KIND, self.core_kind)
        pk.set(C.KP, kp)
        pk.set(C.KI, ki)
        gn = ctx.gravity if ctx.normal_gravity is None else ctx.normal_gravity
        pk.set(C.FEEDFORWARD, self.feedforward_thrust(ctx.vehicle, ctx.terrain, gn))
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
class PowerDrive(DriveMode, key="power"):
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
    core_kind: ClassVar[int] = C.DRIVE_POWER
    inputs: ClassVar[tuple[InputSpec, ...]] = (
        InputSpec("P", "W", "power delivered at the tracks", "drive", "power", C.OFF_POWER, ge=0.0),)
    units: ClassVar[Mapping[str, str]] = {"power": "W", "min_speed": "m/s", "max_thrust": "N",
                                          "split.front_share": "1", "split.differential": "1"}

    def __post_init__(self) -> None:
        pw = as_profile("drive.power", self.power)
        check_range(pw, "drive.power", ge=0, le=MAX_POWER, unit="W")
        object.__setattr__(self, "power", pw)
        object.__setattr__(self, "min_speed", v.real("drive.min_speed", self.min_speed, ge=1e-3, le=MAX_SPEED,
                                                     unit="m/s"))
        mt = self.max_thrust
        if not (isinstance(mt, (int, float)) and not isinstance(mt, bool) and mt > 0):
            raise ConfigError(f"drive.max_thrust = {mt!r}: expected a number > 0 N")
        if not isinstance(self.split, ThrustSplit):
            raise ConfigError(f"drive.split = {self.split!r}: expected a ThrustSplit")

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> PowerDrive:
        """From a scenario table: the fields by name, the split as ``front_share``, ``differential``."""
        v.check_keys(where, data, {"power", "min_speed", "max_thrust", "front_share", "differential"})
        return cls(split=_split(data), **{k: data[k] for k in ("power", "min_speed", "max_thrust") if k in data})

    def hold(self, model: Any, x: Any, thrusts: tuple[float, ...], kind: str) -> dict[str, float]:
        """The power that gives the total thrust at the state's speed."""
        return {"P": _shared_total(self, thrusts, kind) * max(float(x[S.V1X]), self.min_speed)}

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        pk.set(C.DRIVE_KIND, self.core_kind)
        pk.set(C.MIN_SPEED, self.min_speed)
        pk.set(C.MAX_THRUST, self.max_thrust)
        pk.set(C.FRONT_SHARE, self.split.front_share)
        pk.set(C.DIFFERENTIAL, self.split.differential)
        pk.profile(C.OFF_POWER, self.power, "drive.power")
# --8<-- [end:power-class]


@dataclass(frozen=True, kw_only=True)
class _TrackProfiles(DriveMode):
    """Four per-track profiles (front-left, front-right, rear-left, rear-right) driving the belts (soil)."""

    front_left: Profile | float = 0.0
    front_right: Profile | float = 0.0
    rear_left: Profile | float = 0.0
    rear_right: Profile | float = 0.0
    drives_belts: ClassVar[bool] = True

    def __post_init__(self) -> None:
        for name in _TRACKS:
            object.__setattr__(self, name, as_profile(f"drive.{name}", getattr(self, name)))

    @classmethod
    def _read(cls, data: dict[str, Any], where: str, one: str, what: str, equal: Any) -> Any:
        """The four profiles, or ``one`` (a number) given to ``equal``, from a scenario table."""
        extra = {"front_share", "differential"} if one == "total" else set()
        v.check_keys(where, data, {*_TRACKS, one, *extra})
        if one in data:
            if set(data) & set(_TRACKS):
                raise ConfigError(f"{where}: give either {one!r} or the four {what}, not both")
            return equal(data)
        _no_split_without_total(data, where)
        return cls(**data)

    def _pack_tracks(self, pk: ControlPacker) -> None:
        for k, name in enumerate(_TRACKS):
            pk.profile(C.OFF_TRACK_FL + k, getattr(self, name), f"drive.{name}")


def _track_inputs(prefix: str, unit: str, what: str) -> tuple[InputSpec, ...]:
    """The four per-track profiles of a soil drive as inputs: ``{prefix}_1L`` ... in the core's track order."""
    return tuple(InputSpec(f"{prefix}_{tag}", unit, f"{what} of the {w} track", "drive", f, C.OFF_TRACK_FL + k)
                 for k, (tag, w, f) in enumerate(zip(C.TRACK_TAGS, _WHERE, _TRACKS)))


@dataclass(frozen=True, kw_only=True)
class TrackSpeedDrive(_TrackProfiles, key="track-speed"):
    """The four belt speeds as time profiles, m/s (numbers mean constants); soil only.

    Each belt runs at its profile's speed relative to the body (``v_t = r omega_sprocket``;
    > 0 drives forward); the thrust is the soil's shear for the belt's slip, an output, like
    the sprocket torque ``r F_x`` that holds the speed.

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    core_kind: ClassVar[int] = C.DRIVE_TRACK_SPEED
    inputs: ClassVar[tuple[InputSpec, ...]] = _track_inputs("vt", "m/s", "belt speed")
    units: ClassVar[Mapping[str, str]] = {f: "m/s" for f in _TRACKS}
    soil_use: ClassVar[str] = "TrackSpeedDrive"

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> TrackSpeedDrive:
        """From a scenario table: the four belt speeds, or ``speed`` (all four), m/s."""
        return cls._read(data, where, "speed", "belt speeds",  # type: ignore[no-any-return]
                         lambda d: cls.equal(v.real(f"{where}.speed", d["speed"], unit="m/s")))

    @classmethod
    def equal(cls, speed: float) -> TrackSpeedDrive:
        """All four belts at one constant speed (m/s)."""
        vt = v.real("belt speed", speed, unit="m/s")
        return cls(front_left=vt, front_right=vt, rear_left=vt, rear_right=vt)

    @property
    def has_state(self) -> bool:
        return False

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        _require_soil("TrackSpeedDrive", ctx)
        pk.set(C.DRIVE_KIND, self.core_kind)
        self._pack_tracks(pk)
        pk.add_outputs(C.DRIVE_N_OUTPUTS, list(C.SOIL_OUTPUT_NAMES))


@dataclass(frozen=True, kw_only=True)
class SprocketTorqueDrive(_TrackProfiles, key="torque"):
    """The four sprocket torques as time profiles, N m (numbers mean constants); soil only.

    Each track's belt speed ``v_t`` is a state (``vt_1L`` ...):
    ``J domega/dt = T - r F_x``, ``v_t = r omega``, with the vehicle's ``sprocket_radius`` r and
    ``track_inertia`` J and the soil's shear thrust F_x at the current loads. The belts
    start at the track lines' speeds (zero slip) unless ``x0`` names them.

    Parameters
    ----------
    front_left, front_right, rear_left, rear_right : Profile or float
    """

    core_kind: ClassVar[int] = C.DRIVE_TORQUE
    inputs: ClassVar[tuple[InputSpec, ...]] = _track_inputs("torque", "N m", "sprocket torque")
    units: ClassVar[Mapping[str, str]] = {f: "N m" for f in _TRACKS}
    soil_use: ClassVar[str] = "SprocketTorqueDrive"

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> SprocketTorqueDrive:
        """From a scenario table: the four sprocket torques, or ``total`` (N m) with ``front_share``,
        ``differential``."""
        return cls._read(data, where, "total", "sprocket torques",  # type: ignore[no-any-return]
                         lambda d: cls.equal(v.real(f"{where}.total", d["total"], unit="N m"), _split(d)))

    @classmethod
    def equal(cls, total: float, split: ThrustSplit | None = None) -> SprocketTorqueDrive:
        """A constant total sprocket torque (N m) shared by ``split`` (default: equally)."""
        parts = (split or ThrustSplit()).split(v.real("total torque", total, unit="N m"))
        return cls(front_left=parts[0], front_right=parts[1], rear_left=parts[2], rear_right=parts[3])

    @property
    def has_state(self) -> bool:
        return True

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """Start the belts at the track lines' speeds (zero slip)."""
        x[S.N_STATE:S.N_STATE + S.N_TRACKS] = _no_slip_belts(x, vehicle)

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this drive into the control array."""
        _require_soil("SprocketTorqueDrive", ctx)
        _require_inertia("SprocketTorqueDrive", ctx)
        pk.set(C.DRIVE_KIND, self.core_kind)
        self._pack_tracks(pk)
        pk.add_states(C.DRIVE_STATES, list(BELT_STATES))
        pk.add_outputs(C.DRIVE_N_OUTPUTS, list(C.SOIL_OUTPUT_NAMES))


def _split(data: dict[str, Any]) -> ThrustSplit:
    """The `ThrustSplit` of a scenario table (``front_share``, ``differential``)."""
    return ThrustSplit(front_share=data.get("front_share", 0.5), differential=data.get("differential", 0.0))


def _shared_total(drive: Any, thrusts: tuple[float, ...], kind: str) -> float:
    """The total of ``thrusts``, N, checked to be shared by the drive's split (in a turn) and within its limit."""
    total = float(sum(thrusts))
    shared = drive.split.split(total)
    if kind == "turn" and max(abs(a - b) for a, b in zip(shared, thrusts)) > 1e-9 * max(1.0, abs(total)):
        raise ConfigError("steady: its thrusts are not shared by the drive's split; solve the turn with "
                          "rule = the drive's split (OperatingPoint.steady_turn does)")
    if abs(total) >= drive.max_thrust:
        raise ConfigError(f"drive.max_thrust = {drive.max_thrust:g} N: the operating point needs {total:.6g} N")
    return total


def _no_split_without_total(data: dict[str, Any], where: str) -> None:
    given = sorted(set(data) & {"front_share", "differential"})
    if given:
        raise ConfigError(f"{where}.{given[0]}: shares a 'total'; give 'total' with it, or the four tracks alone")
