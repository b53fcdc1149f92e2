"""Hydraulic articulation steering: two cylinders, a proportional valve, a pump and relief valves.

`Cylinders` is the hardware (mounts, bore and rod, pump flow, relief
pressure, oil), shipped per vehicle preset (``presets/steering/NAME.toml``);
`HydraulicSteer` is the registered steering mode (open-loop valve opening or
a servo on an angle reference). The laws are in `atvsim.core.hydraulics` and
`atvsim.core.artsteer` (docs/slopes-hydraulics.md).
"""

from __future__ import annotations

import dataclasses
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
from .registry import SteerMode, as_profile

__all__ = ["Cylinders", "HydraulicSteer"]

#: Return-line back pressure at the full pump flow that sets the default return conductance, Pa (assumed).
DEFAULT_BACK_PRESSURE = 0.5e6
#: Default relief override Q / k_relief as a fraction of the relief pressure: the largest moment moves by
#: this fraction (docs/slopes-hydraulics.md: at most 0.1 %).
DEFAULT_RELIEF_OVERRIDE = 1e-3
#: Default rate error of the incompressible lock at the largest moment, as a fraction of the flow-limited rate.
DEFAULT_LOCK_ERROR = 1e-3


def _pair(name: str, value: Any, unit: str = "m") -> tuple[float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ConfigError(f"{name} = {value!r}: expected two numbers (x, y) in {unit}")
    return v.real(f"{name}[0]", value[0], unit=unit), v.real(f"{name}[1]", value[1], unit=unit)


@dataclass(frozen=True, kw_only=True)
class Cylinders:
    """Two cross-connected double-acting steering cylinders, their valve and pump (docs/slopes-hydraulics.md).

    The left cylinder is pinned at ``front_mount`` on the front unit (front
    body frame, from the joint) and at ``rear_mount`` on the rear unit (rear
    frame, from the joint); the right cylinder mirrors both in y.

    Parameters
    ----------
    front_mount, rear_mount : (float, float)
        Mounts of the left cylinder, m.
    bore, rod : float
        Piston and rod diameters, m (rod < bore).
    pump_flow : float
        Pump flow Q, m^3/s (sets the largest articulation rate).
    relief_pressure : float
        Relief pressure p_r, Pa (sets the largest steer moment).
    articulation_limit : float
        Stroke ends expressed as the largest |alpha|, rad.
    bulk_modulus : float, optional
        Effective bulk modulus of the oil, Pa (default 1 GPa).
    line_volume : float, optional
        Oil volume of each line at alpha = 0, m^3 (default 2 L).
    return_conductance : float or None, optional
        Conductance of the valve's return path at full opening, m^3/(s Pa);
        default Q / 0.5 MPa (0.5 MPa back pressure at the full pump flow, assumed).
    relief_conductance : float or None, optional
        Conductance of the relief valves above their setting, m^3/(s Pa);
        default Q / (1e-3 p_r): the pressure rise that passes the full pump
        flow is 0.1 % of p_r, so the largest moment is within 0.1 % of p_r D.
    name, source : str, optional
    """

    front_mount: tuple[float, float]
    rear_mount: tuple[float, float]
    bore: float
    rod: float
    pump_flow: float
    relief_pressure: float
    articulation_limit: float
    bulk_modulus: float = 1.0e9
    line_volume: float = 2.0e-3
    return_conductance: float | None = None
    relief_conductance: float | None = None
    name: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        w = "steer.cylinders"
        object.__setattr__(self, "front_mount", _pair(f"{w}.front_mount", self.front_mount))
        object.__setattr__(self, "rear_mount", _pair(f"{w}.rear_mount", self.rear_mount))
        object.__setattr__(self, "bore", v.real(f"{w}.bore", self.bore, gt=0, le=2.0, unit="m"))
        object.__setattr__(self, "rod", v.real(f"{w}.rod", self.rod, gt=0, lt=self.bore, unit="m (below the bore)"))
        object.__setattr__(self, "pump_flow", v.real(f"{w}.pump_flow", self.pump_flow, gt=0, le=1.0, unit="m^3/s"))
        object.__setattr__(self, "relief_pressure", v.real(f"{w}.relief_pressure", self.relief_pressure, gt=0,
                                                           le=1e9, unit="Pa"))
        object.__setattr__(self, "articulation_limit", v.real(f"{w}.articulation_limit", self.articulation_limit,
                                                              gt=0, lt=math.pi / 2, unit="rad"))
        object.__setattr__(self, "bulk_modulus", v.real(f"{w}.bulk_modulus", self.bulk_modulus, gt=0, le=1e12,
                                                        unit="Pa"))
        object.__setattr__(self, "line_volume", v.real(f"{w}.line_volume", self.line_volume, gt=0, le=10.0,
                                                       unit="m^3"))
        for name in ("return_conductance", "relief_conductance"):
            val = getattr(self, name)
            if val is not None:
                object.__setattr__(self, name, v.real(f"{w}.{name}", val, gt=0, unit="m^3/(s Pa)"))
        v.text(f"{w}.name", self.name)
        v.text(f"{w}.source", self.source)
        ax, ay = self.front_mount
        bx, by = self.rear_mount
        from ..core import hydraulics as hy

        for a in (-self.articulation_limit, 0.0, self.articulation_limit):
            d1, d2 = hy.displacements(ax, ay, bx, by, self.piston_area, self.annulus_area, a)
            if not (d1 > 0 and d2 > 0):
                raise ConfigError(f"{w}: mounts {self.front_mount}, {self.rear_mount} give a non-positive line "
                                  f"displacement at alpha = {a:g} rad; line 1 must turn left (the left cylinder "
                                  "shortens turning left)")
        for side in (1.0, -1.0):
            lengths = [hy.cylinder_length(ax, ay, bx, by, a, side) for a in (-self.articulation_limit, 0.0,
                                                                               self.articulation_limit)]
            if min(lengths) <= 0.0:
                raise ConfigError(f"{w}: the cylinders' pins meet within the articulation limit")

    @property
    def piston_area(self) -> float:
        """Piston area A_p, m^2."""
        return math.pi * self.bore**2 / 4.0

    @property
    def annulus_area(self) -> float:
        """Annulus area A_r (piston minus rod), m^2."""
        return math.pi * (self.bore**2 - self.rod**2) / 4.0

    def displacements(self, alpha: float) -> tuple[float, float]:
        """Line displacements (D1, D2) at ``alpha`` (rad), m^3/rad (the core's law)."""
        from ..core import hydraulics as hy

        d1, d2 = hy.displacements(*self.front_mount, *self.rear_mount, self.piston_area, self.annulus_area,
                                  float(alpha))
        return float(d1), float(d2)

    def max_rate(self, alpha: float) -> tuple[float, float]:
        """Largest articulation rates (left > 0, right < 0) at ``alpha``, rad/s: Q / D1, -Q / D2."""
        d1, d2 = self.displacements(alpha)
        return self.pump_flow / d1, -self.pump_flow / d2

    def moment_limits(self, alpha: float) -> tuple[float, float]:
        """Steer-moment range (right < 0, left > 0) at the relief pressure, N m: -p_r D2, p_r D1."""
        d1, d2 = self.displacements(alpha)
        return -self.relief_pressure * d2, self.relief_pressure * d1

    @property
    def k_return(self) -> float:
        """The return conductance used, m^3/(s Pa)."""
        rc = self.return_conductance
        return self.pump_flow / DEFAULT_BACK_PRESSURE if rc is None else rc

    @property
    def k_relief(self) -> float:
        """The relief conductance used, m^3/(s Pa)."""
        rc = self.relief_conductance
        return self.pump_flow / (DEFAULT_RELIEF_OVERRIDE * self.relief_pressure) if rc is None else rc

    @classmethod
    def from_dict(cls, data: Any, *, where: str = "cylinders") -> Cylinders:
        """From a TOML table with the field names (a steering preset file's layout)."""
        keys = {f for f in cls.__dataclass_fields__}
        v.check_keys(where, data, keys, {"front_mount", "rear_mount", "bore", "rod", "pump_flow",
                                         "relief_pressure", "articulation_limit"})
        try:
            return cls(**data)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None

    @classmethod
    def preset(cls, name: str) -> Cylinders:
        """The steering data shipped for a vehicle preset (``presets/steering/NAME.toml``), or a TOML file."""
        from . import shipped

        return shipped.load(name, folder="steering", what="steering cylinders", label="steering preset",
                            reader=lambda data, where: cls.from_dict(data, where=where))

    def pack(self, pk: ControlPacker, compressible: bool, gain: float, lock_damping: float | None) -> None:
        """Write the hardware into the steering block of the control array (`atvsim.core.artsteer`)."""
        from ..core import artsteer as AS

        pk.set(AS.HY_MODEL, AS.HY_COMPRESSIBLE if compressible else AS.HY_INCOMPRESSIBLE)
        pk.set(AS.HY_GAIN, gain)
        pk.set(AS.HY_AX, self.front_mount[0])
        pk.set(AS.HY_AY, self.front_mount[1])
        pk.set(AS.HY_BX, self.rear_mount[0])
        pk.set(AS.HY_BY, self.rear_mount[1])
        pk.set_fields(self, {"piston_area": AS.HY_AP, "annulus_area": AS.HY_AR, "pump_flow": AS.HY_Q,
                             "relief_pressure": AS.HY_PR, "bulk_modulus": AS.HY_BETA, "line_volume": AS.HY_V0,
                             "k_return": AS.HY_KT, "k_relief": AS.HY_KR, "articulation_limit": AS.HY_ALPHA_MAX})
        if lock_damping is None:  # rate error M / c at the largest moment p_r D: DEFAULT_LOCK_ERROR of Q / D
            d = max(max(self.displacements(a)) for a in (-self.articulation_limit, 0.0, self.articulation_limit))
            lock_damping = self.relief_pressure * d * d / (DEFAULT_LOCK_ERROR * self.pump_flow)
        pk.set(AS.HY_LOCK, lock_damping)
        if compressible:  # the line pressures over the relief pressure
            idx = pk.add_states(AS.HY_STATE, ["p1_rel", "p2_rel"])
            if pk.head[C.STEER_STATES] < 0:
                pk.set(C.STEER_STATES, idx)
        else:
            pk.set(AS.HY_STATE, -1)


def _cylinders(value: Any, where: str) -> Cylinders:
    if isinstance(value, Cylinders):
        return value
    if isinstance(value, str):
        return Cylinders.preset(value)
    if isinstance(value, dict):
        if "preset" in value:
            base = Cylinders.preset(v.text(f"{where}.preset", value["preset"]))
            rest = {k: val for k, val in value.items() if k != "preset"}
            v.check_keys(where, rest, set(Cylinders.__dataclass_fields__))
            try:
                return dataclasses.replace(base, **rest)
            except ConfigError as exc:
                raise ConfigError(f"{where}: {exc}") from None
        return Cylinders.from_dict(value, where=where)
    raise ConfigError(f"{where} = {value!r}: expected Cylinders, a steering preset name or a table")


@dataclass(frozen=True, kw_only=True)
class HydraulicSteer(SteerMode, key="hydraulic"):
    """Hydraulic articulation steering: two cylinders, a proportional valve, a pump and relief valves.

    The command is a valve opening profile in [-1, 1] (open loop; > 0 turns
    left) or a servo on an angle reference, ``u = clip(gain (alpha_ref -
    alpha), -1, 1)``, the reference clipped to the articulation limit. The
    opening is also cut by the stroke-end cushion ``gain (-alpha_max - alpha)
    <= u <= gain (alpha_max - alpha)``. Alpha is free (moment mode); the steer
    moment comes from the line pressures. Outputs: valve opening, line
    pressures p1, p2 (Pa), cylinder forces (N), line inflows q1, q2 (m^3/s),
    hydraulic power (W).

    Parameters
    ----------
    cylinders : Cylinders or str
        The hardware, or the name of a steering preset (``"bv206-class"``, ``"paper-fig5"``).
    opening : Profile or float or None
        Valve opening u(t) in [-1, 1] (give this or ``alpha``).
    alpha : Profile or float or None
        Angle reference of the servo, rad.
    gain : float, optional
        Servo and cushion gain K, 1/rad (default 4: full opening 0.25 rad from the reference). On
        compressible oil the servo pumps the lightly damped hydraulic mode: the bv206-class preset
        following a 12 m circle at 3 m/s hunts at K = 4 (a limit cycle of a few mrad; docs/maneuvers.md).
    compressible : bool, optional
        True (default): the line pressures are states (oil stiffness, relief
        and make-up valves); an implicit method (``ros23``, ``ros4``) suits
        it. False: incompressible oil, the rate held by a stiff lock (a lag of about 1e-4 s on the
        full-size preset: accurate, but ten times slower to integrate than the compressible model).
    lock_damping : float or None, optional
        Incompressible model: the lock c, N m s/rad (default: the rate error at
        the largest moment is 0.1 % of the flow-limited rate).
    """

    cylinders: Cylinders | str
    opening: Profile | float | None = None
    alpha: Profile | float | None = None
    gain: float = 4.0
    compressible: bool = True
    lock_damping: float | None = None
    mode: ClassVar[int] = S.MODE_MOMENT
    core_kind: ClassVar[int] = C.STEER_HYDRAULIC
    units: ClassVar[Mapping[str, str]] = {"alpha": "rad"}

    def __post_init__(self) -> None:
        object.__setattr__(self, "cylinders", _cylinders(self.cylinders, "steer.cylinders"))
        if (self.opening is None) == (self.alpha is None):
            raise ConfigError("steer: give exactly one of opening (valve opening in [-1, 1]) and alpha (servo "
                              "reference, rad)")
        if self.opening is not None:
            op = as_profile("steer.opening", self.opening)
            check_range(op, "steer.opening", ge=-1, le=1, unit="")
            object.__setattr__(self, "opening", op)
        else:
            a = as_profile("steer.alpha", self.alpha)
            check_range(a, "steer.alpha", gt=-math.pi, lt=math.pi, unit="rad")
            object.__setattr__(self, "alpha", a)
        object.__setattr__(self, "gain", v.real("steer.gain", self.gain, gt=0, le=1e6, unit="1/rad"))
        if not isinstance(self.compressible, bool):
            raise ConfigError(f"steer.compressible = {self.compressible!r}: expected true or false")
        if self.lock_damping is not None:
            object.__setattr__(self, "lock_damping", v.real("steer.lock_damping", self.lock_damping, gt=0,
                                                            unit="N m s/rad"))

    @property
    def command(self) -> Profile:
        """The commanded profile (opening or angle reference)."""
        return self.opening if self.opening is not None else self.alpha  # type: ignore[return-value]

    def initial(self) -> tuple[float, float]:
        """Initial (alpha, alpha rate): the servo reference at t = 0 within the limit, else straight; at rest."""
        if self.alpha is None:
            return 0.0, 0.0
        lim = self.cylinders.articulation_limit  # type: ignore[union-attr]
        return max(-lim, min(lim, float(self.alpha.value(0.0)))), 0.0

    def initial_states(self, x: Any, c: Any, vehicle: Any) -> None:
        """Initial line pressures: tank pressure (0) in both lines."""
        from ..core import artsteer as AS

        k = int(c[AS.HY_STATE])
        if k >= 0:
            x[k + AS.HS_P1] = x[k + AS.HS_P2] = 0.0

    def pack(self, pk: ControlPacker, ctx: PackContext) -> None:
        """Write this steering into the control array."""
        from ..core import artsteer as AS

        pk.set(C.STEER_KIND, self.core_kind)
        pk.set(AS.HY_COMMAND, AS.HY_OPEN_LOOP if self.opening is not None else AS.HY_SERVO)
        self.cylinders.pack(pk, self.compressible, self.gain, self.lock_damping)  # type: ignore[union-attr]
        pk.profile(C.OFF_STEER, self.command, "steer.opening" if self.opening is not None else "steer.alpha")
        pk.add_outputs(C.STEER_N_OUTPUTS, list(AS.HYDRAULIC_OUTPUTS))
