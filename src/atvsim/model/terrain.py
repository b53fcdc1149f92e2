"""Terrain models: firm ground (loads under road wheels, Coulomb friction), soft
ground (uniform pressure, resistance coefficients), soils (Janosi-Hanamoto shear and
Bekker compaction from the belt speeds, `SoilGround`), and how to add your own.

Each terrain is a frozen, keyword-only dataclass, validated at construction,
with TOML I/O (``kind = "firm"``, ``"soft"`` or ``"soil"``: its key in the registry,
`atvsim.model.registry.TERRAINS`). The friction law of both is
that of `atvsim.core.ground`: lateral resistance ``c_lat dN sign(s_y)``
against the local lateral sliding velocity and longitudinal resistance
``c_lon dN sign(v_x - w y)`` along the track line, with ``sign`` regularised as
``clip(s / regularisation_speed, -1, 1)``.

Adding a terrain model
----------------------
Subclass `Terrain` and implement `Terrain.unit_forces` (and
`Terrain.load_margin` if its loads are not uniform); give it a scenario name,
``class Ice(Terrain, key="ice")`` (or call `register_terrain`), to make it loadable
from TOML. Built-in models run in compiled code; a user model runs in the Python
reference path of `atvsim.simulate`.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .. import _validate as v
from ..core import compaction as cc
from ..core import belt as cb
from ..core import ground as cg
from ..core import params as P
from ..core import terra as ct
from ..core import terradyn as td
from ..errors import ConfigError
from . import shipped
from ..io import write_text_atomic
from .registry import TERRAINS, register
from .soil import OPTIONAL_PARAMETERS, Soil, load_soil, soil_from_dict
from .vehicle import TRACK_SURFACES, Unit

if TYPE_CHECKING:  # pragma: no cover
    from .vehicle import Vehicle

__all__ = [
    "Terrain",
    "FirmGround",
    "SoftGround",
    "SoilGround",
    "PRESSURE_MODELS",
    "SHEAR_FORMS",
    "RUTS",
    "ruts_code",
    "UnitContact",
    "register_terrain",
    "terrain_from_dict",
    "load_terrain",
    "list_terrain_presets",
    "DEFAULT_REGULARISATION_SPEED",
    "belt_block",
    "sinkage_notes",
]

#: Smallest friction or resistance coefficient accepted as physical (mu, eps_steer).
MIN_COEFFICIENT = 1e-3

#: Default half-width of the viscous zone of the regularised sign, m/s. Converged: halving it moves the
#: steady R1, D1, M (alpha 0.1 and 0.5 rad, 1 m/s, firm and soft ground) and the end point of the Fig. 7
#: manoeuvre by less than 0.1 % (docs/theory.md, "Convergence of the friction smoothing";
#: tests/core/test_regularisation.py; benchmarks/study_regularisation.py).
DEFAULT_REGULARISATION_SPEED = 2e-5


@dataclass(frozen=True)
class UnitContact:
    """What a terrain model needs to know about one unit's contact.

    Attributes
    ----------
    mass : float
        kg.
    contact_length : float
        m.
    road_wheels : int
        Per side.
    gauge : float
        m.
    gravity : float
        m/s^2.
    """

    mass: float
    contact_length: float
    road_wheels: int
    gauge: float
    gravity: float


@dataclass(frozen=True, kw_only=True)
class Terrain:
    """Base class of the terrain models.

    Parameters
    ----------
    regularisation_speed : float, optional
        Half-width (m/s) of the linear zone that replaces sign() near zero
        sliding velocity: ``sign(s) -> clip(s / regularisation_speed, -1, 1)``.
        >= 0; 0 is the hard sign (not usable in time simulation). Default 2e-5 m/s
        (`DEFAULT_REGULARISATION_SPEED`): halving it moves steady radii, ICR offsets
        and steer moments by less than 0.1 %. A wider zone makes explicit methods
        faster but acts as viscous friction at small sliding speeds.
    name, source : str, optional
        Label and citation.
    """

    regularisation_speed: float = DEFAULT_REGULARISATION_SPEED
    name: str = ""
    source: str = ""

    #: name in a scenario file (``kind`` of ``[terrain]``; set by the registration, ``key=``).
    kind: ClassVar[str] = ""
    #: core code (`atvsim.core.params.TERRAIN_FIRM`, ``TERRAIN_SOFT``, ``TERRAIN_SOIL``), or None for a Python model.
    core_kind: ClassVar[int | None] = None
    #: whether the track thrusts come from the belts' slip (then the drive acts through the belts).
    belt_driven: ClassVar[bool] = False
    #: the fields holding the (lateral, longitudinal) resistance coefficients of a coefficient law (firm, soft):
    #: validated here (lateral from `MIN_COEFFICIENT`, longitudinal from 0, both at most 5) and `coefficients`.
    coefficient_fields: ClassVar[tuple[str, str] | None] = None

    def __init_subclass__(cls, key: str | None = None, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        if key is not None:  # a ground law with a scenario name (without: a base or an unnamed user model)
            register(TERRAINS, "terrain", key, cls)
            cls.kind = key

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str) -> Terrain:
        """The ground law from its scenario table (``data`` without ``kind``): the fields by name."""
        v.check_keys(where, data, {f.name for f in dataclasses.fields(cls)} | {"kind"})
        return cls(**data)

    def __post_init__(self) -> None:
        object.__setattr__(
            self,
            "regularisation_speed",
            v.real("regularisation_speed", self.regularisation_speed, ge=0, le=1000.0, unit="m/s"),
        )
        v.text("name", self.name)
        v.text("source", self.source)
        if self.coefficient_fields is not None:
            for name, low in zip(self.coefficient_fields, (MIN_COEFFICIENT, 0.0)):
                object.__setattr__(self, name, v.real(name, getattr(self, name), ge=low, le=5.0))

    @property
    def coefficients(self) -> tuple[float, float]:
        """(lateral, longitudinal) resistance coefficients."""
        if self.coefficient_fields is None:
            raise NotImplementedError(f"{type(self).__name__} must implement coefficients")  # pragma: no cover
        lat, lon = self.coefficient_fields
        return getattr(self, lat), getattr(self, lon)

    def unit_forces(
        self, unit: UnitContact, vx: float, vy: float, w: float, Mx: float, My: float
    ) -> tuple[float, float, float]:
        """Ground resistance (Fx, Fy in N, Mz in N m about the CG) on one unit, body frame.

        Must be affine in ``(Mx, My)`` (the roll and pitch moments that set the
        loads): the dynamics relies on it for its one linear solve.
        """
        if self.core_kind is None:
            raise NotImplementedError(f"{type(self).__name__} must implement unit_forces")  # pragma: no cover
        cl, cn = self.coefficients
        return cg.unit_forces(
            self.core_kind, unit.mass, unit.gravity, unit.contact_length, float(unit.road_wheels),
            unit.gauge, cl, cn, self.regularisation_speed, vx, vy, w, Mx, My,
        )

    def load_margin(self, unit: UnitContact, Mx: float, My: float) -> float:
        """Smallest normal load over the contact divided by the mean load (< 0: lift-off)."""
        kind = P.TERRAIN_SOFT if self.core_kind is None else self.core_kind
        return float(cg.unit_min_load_margin(
            kind, unit.mass, unit.gravity, unit.contact_length, float(unit.road_wheels), unit.gauge, Mx, My
        ))

    def to_dict(self) -> dict[str, Any]:
        """The terrain as a dict in the TOML layout (with ``kind``)."""
        d: dict[str, Any] = {"kind": self.kind}
        for f in dataclasses.fields(self):
            val = getattr(self, f.name)
            if f.name in ("name", "source") and not val:
                continue
            d[f.name] = val
        return d

    def to_toml(self) -> str:
        """The terrain as TOML text."""
        lines = []
        for key, val in self.to_dict().items():
            lines.append(f"{key} = {val!r}" if not isinstance(val, str) else f'{key} = "{val}"')
        return "\n".join(lines) + "\n"

    def save(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Write the terrain to a TOML file atomically (refuses to overwrite unless ``force``)."""
        return write_text_atomic(path, self.to_toml(), force=force)


@dataclass(frozen=True, kw_only=True)
class FirmGround(Terrain, key="firm"):
    """Firm ground: loads concentrated under the road wheels, Coulomb friction (paper (16)-(20)).

    Parameters
    ----------
    mu : float
        Coefficient of lateral friction between track and ground, from 0.001 (`MIN_COEFFICIENT`) to 5.
    f_r : float
        Coefficient of longitudinal (motion) resistance, >= 0 (<= 5).
    regularisation_speed, name, source : optional
        As for every `Terrain`: the regularised sign's viscous half-width (m/s), label, citation.
    """

    mu: float = 0.6
    f_r: float = 0.06
    core_kind: ClassVar[int | None] = P.TERRAIN_FIRM
    coefficient_fields: ClassVar[tuple[str, str] | None] = ("mu", "f_r")


@dataclass(frozen=True, kw_only=True)
class SoftGround(Terrain, key="soft"):
    """Soft ground: uniform pressure plus load transfer, resistance coefficients (paper (15), (21)-(25)).

    Parameters
    ----------
    eps_steer : float
        Steer (lateral) resistance coefficient (paper: epsilon_s), from 0.001 to 5.
    eps_long : float
        Longitudinal resistance coefficient (paper: epsilon_r), >= 0 (<= 5).
    regularisation_speed, name, source : optional
        As for every `Terrain`: the regularised sign's viscous half-width (m/s), label, citation.
    """

    eps_steer: float = 0.6
    eps_long: float = 0.06
    core_kind: ClassVar[int | None] = P.TERRAIN_SOFT
    coefficient_fields: ClassVar[tuple[str, str] | None] = ("eps_steer", "eps_long")


#: Normal-load models of `SoilGround` by name, and their core codes.
PRESSURE_MODELS = {
    "uniform": ct.PRESSURE_UNIFORM,
    "linear": ct.PRESSURE_LINEAR,
    "road-wheels": ct.PRESSURE_ROAD_WHEELS,
}
#: Shear-displacement forms of `SoilGround` by name, and their core codes.
SHEAR_FORMS = {"body": ct.SHEAR_BODY, "ground": ct.SHEAR_GROUND}
#: Soil memory of `SoilGround` by name: every track on fresh soil, or the rear tracks in the front ruts.
RUTS = ("follow", "fresh")
#: Most passes of `SoilGround.passes`.
MAX_PASSES = 10000


def ruts_code(ruts: str, passes: int) -> int:
    """The core's ``SOIL_RUTS`` code of a soil memory: 0 fresh, 1 follow (first pass), 2 a later pass.

    Raises `ConfigError` for an unknown ``ruts``, ``passes`` outside 1 to `MAX_PASSES`, or
    ``passes > 1`` on fresh soil.
    """
    if not isinstance(ruts, str) or ruts not in RUTS:
        raise ConfigError(f"ruts = {ruts!r}: expected one of {', '.join(RUTS)}")
    n = v.integer("passes", passes, ge=1, le=MAX_PASSES)
    if ruts == "fresh":
        if n > 1:
            raise ConfigError(f"passes = {n}: a later pass runs in the ruts of the earlier ones; "
                              "it needs ruts = 'follow' (ruts = 'fresh' allows passes = 1 only)")
        return 0
    return 1 if n == 1 else 2


@dataclass(frozen=True, kw_only=True)
class SoilGround(Terrain, key="soil"):
    """A soil: each track's thrust and resistance from its belt speed (Janosi-Hanamoto, Bekker).

    The ground force of every track is the shear stress of the soil integrated over its
    contact, against the sliding of the belt over the ground, plus the Bekker compaction
    resistance (`atvsim.core.terra`, docs "Terramechanics"). The tracks are driven through
    their belts: use it with `TrackSpeedDrive`, `SprocketTorqueDrive` or a `SpeedHold`
    acting through the belt speeds or the sprocket torques. The vehicle must give each
    unit's ``track_width`` and ``sprocket_radius`` (and ``track_inertia`` for torque drives).

    Parameters
    ----------
    soil : Soil, str or dict
        The soil, a shipped soil name (`atvsim.model.soil.list_soils`), a soil TOML file or a
        table in the soil file layout.
    pressure : str, optional
        Normal-load model: ``"uniform"`` (default; lateral load transfer only),
        ``"linear"`` (lateral and pitch transfer, the soft-ground load model) or
        ``"road-wheels"`` (friction under the road wheels with the firm-ground loads).
    shear : str, optional
        Shear displacement in ``"body"`` axes (default) or ``"ground"``-fixed axes (Wong and Chiang).
    order : int, optional
        Gauss-Legendre points per piece of the contact integral, 2 to 32 (default 12:
        halving it moves the forces by less than 0.03 %).
    bulldozing : bool, optional
        Add Bekker's bulldozing resistance of the soil pushed ahead of each track at its
        sinkage (`atvsim.core.belt.bulldozing_resistance`, linearised about the static load like
        the compaction resistance; the soil must give ``unit_weight``). Default False.
    regularisation_speed : float, optional
        Half-width (m/s) of the linear zone of the compaction resistance's direction
        (default `DEFAULT_REGULARISATION_SPEED`, 2e-5; the shear law itself needs none).
    ruts : str, optional
        Soil memory (docs "Terramechanics", soil memory and ruts): ``"follow"`` (default) runs
        the rear tracks in the front tracks' ruts, covered as the current motion sets it (full
        in straight running, partial by off-tracking in a turn); ``"fresh"`` puts every track
        on fresh soil (the model without memory).
    passes : int, optional
        The pass of the vehicle over its own path (default 1); pass N > 1 runs every track in
        the ruts of the N - 1 earlier passes (needs ``ruts="follow"``).
    name, source : str, optional
        Label and citation (default: the soil's).
    """

    soil: Soil
    pressure: str = "uniform"
    shear: str = "body"
    order: int = ct.DEFAULT_ORDER
    ruts: str = "follow"
    passes: int = 1
    bulldozing: bool = False
    core_kind: ClassVar[int | None] = P.TERRAIN_SOIL
    belt_driven: ClassVar[bool] = True

    def __post_init__(self) -> None:
        super().__post_init__()
        sl = self.soil
        if isinstance(sl, dict):
            sl = soil_from_dict(sl, where="soil")
        elif isinstance(sl, (str, os.PathLike)):
            sl = load_soil(sl)
        elif not isinstance(sl, Soil):
            raise ConfigError(f"soil = {sl!r}: expected a Soil, a shipped soil name, a soil TOML file or a table")
        object.__setattr__(self, "soil", sl)
        if not isinstance(self.pressure, str) or self.pressure not in PRESSURE_MODELS:
            raise ConfigError(f"pressure = {self.pressure!r}: expected one of {', '.join(PRESSURE_MODELS)}")
        if not isinstance(self.shear, str) or self.shear not in SHEAR_FORMS:
            raise ConfigError(f"shear = {self.shear!r}: expected one of {', '.join(SHEAR_FORMS)}")
        object.__setattr__(self, "order", v.integer("order", self.order, ge=2, le=ct.MAX_ORDER))
        ruts_code(self.ruts, self.passes)
        object.__setattr__(self, "passes", int(self.passes))
        if not isinstance(self.bulldozing, bool):
            raise ConfigError(f"bulldozing = {self.bulldozing!r}: expected true or false")
        if self.bulldozing and sl.unit_weight is None:
            raise ConfigError(f"soil {sl.name or '(unnamed)'}: unit_weight not given; bulldozing = true needs the "
                              "soil's unit weight (kN/m^3)")
        if not self.name:
            object.__setattr__(self, "name", sl.name)
        if not self.source:
            object.__setattr__(self, "source", sl.source)

    @property
    def coefficients(self) -> tuple[float, float]:
        """(0, 0): a soil has no resistance coefficients (its forces come from the belt speeds)."""
        return 0.0, 0.0

    def unit_forces(
        self, unit: UnitContact, vx: float, vy: float, w: float, Mx: float, My: float
    ) -> tuple[float, float, float]:
        """Not available: the soil force depends on the belt speeds (the compiled core evaluates it)."""
        raise ConfigError("SoilGround: the track forces depend on the belt speeds; they are evaluated by the "
                          "compiled core (atvsim.core.terradyn), not by unit_forces")

    def load_margin(self, unit: UnitContact, Mx: float, My: float) -> float:
        """Smallest normal load over the contact divided by the mean load, for this load model."""
        return float(ct.min_pressure_margin(PRESSURE_MODELS[self.pressure], unit.mass, unit.gravity,
                                            unit.contact_length, float(unit.road_wheels), unit.gauge, Mx, My))

    def pack_soil(self, p: np.ndarray, vehicle: Vehicle) -> None:
        """Write the soil block of the parameter array (`atvsim.core.params`, ``SOIL_*``).

        ``p`` must already hold the vehicle, gravity and the slope (the compaction resistance is
        linearised about the static track loads under the normal part of gravity).
        """
        si = self.soil.si()
        p[P.SOIL_N], p[P.SOIL_KC], p[P.SOIL_KPHI] = si.n, si.k_c, si.k_phi
        p[P.SOIL_C], p[P.SOIL_TANPHI], p[P.SOIL_K] = si.c, si.tan_phi, si.K
        p[P.SOIL_PRESSURE] = PRESSURE_MODELS[self.pressure]
        p[P.SOIL_SHEAR] = SHEAR_FORMS[self.shear]
        p[P.SOIL_ORDER] = self.order
        gn = float(p[P.G]) * math.cos(float(p[P.SLOPE_ANGLE]))
        p[P.SOIL_RUTS] = ruts_code(self.ruts, self.passes)
        p[P.SOIL_KU] = si.k_u
        for unit, role in enumerate(("front", "rear")):
            u = getattr(vehicle, role)
            for fname, why in (("track_width", "the soil's contact area and sinkage"),
                               ("sprocket_radius", "the sprocket torques")):
                if getattr(u, fname) is None:
                    raise ConfigError(f"vehicle {role}.{fname}: not given; SoilGround needs it for {why} "
                                      "(a vehicle field, m)")
            b = float(u.track_width)
            self.soil.bekker_modulus(b)
            q = unit * P.SOIL_UNIT_STRIDE
            p[q + P.TRACK_WIDTH1] = b
            p[q + P.SPROCKET_RADIUS1] = float(u.sprocket_radius)
            p[q + P.TRACK_INERTIA1] = float(u.track_inertia) if u.track_inertia is not None else 0.0
            rc, rp, _ = ct.compaction_linearised(0.5 * u.mass * gn, u.contact_length, b, si.k_c, si.k_phi, si.n)
            p[q + P.COMPACTION_R0_1] = rc
            p[q + P.COMPACTION_SLOPE1] = rp
            r = unit * P.BELT_UNIT_STRIDE
            (p[r + P.SHEAR_C1], p[r + P.SHEAR_TANPHI1], p[r + P.BULLDOZING_R0_1], p[r + P.BULLDOZING_SLOPE1],
             p[P.WALL1 + unit]) = belt_block(self.soil, u, b, 0.5 * u.mass * gn, self.bulldozing, role)
        if p[P.SOIL_RUTS] > 0.0:
            self._pack_ruts(p, vehicle, gn)

    def _pack_ruts(self, p: np.ndarray, vehicle: Vehicle, gn: float) -> None:
        """The linearisations of soil memory: each unit's compaction on fresh soil and in a full rut
        (`atvsim.core.compaction`), and with bulldozing on its bulldozing in a full rut (`atvsim.core.belt`)."""
        si = self.soil.si()
        for unit, role in enumerate(("front", "rear")):
            u = getattr(vehicle, role)
            b, L, W0 = float(u.track_width), u.contact_length, 0.5 * u.mass * gn
            nw = td.rut_loadings(p, unit)
            pm, zm = td.rut_memory(p, unit)
            rc, rp, _ = cc.rut_compaction(W0, L, b, si.k_c, si.k_phi, si.n, si.k_u, 0.0, 0.0, 0.0, nw)
            q = unit * P.SOIL_UNIT_STRIDE
            p[q + P.COMPACTION_R0_1], p[q + P.COMPACTION_SLOPE1] = rc, rp
            rc, rp, _ = cc.rut_compaction(W0, L, b, si.k_c, si.k_phi, si.n, si.k_u, pm, zm, 1.0, nw)
            r = unit * P.RUT_UNIT_STRIDE
            p[r + P.COMPACTION_RUT_R0_1], p[r + P.COMPACTION_RUT_SLOPE1] = rc, rp
            if self.bulldozing:  # in the rut only the layer below its depth zm is pushed ahead
                p[r + P.BULLDOZING_RUT_R0_1], p[r + P.BULLDOZING_RUT_SLOPE1] = cb.bulldozing_linearised(
                    W0, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi, si.unit_weight, zm)

    def to_dict(self) -> dict[str, Any]:
        """The terrain as a dict in the TOML layout: the soil by name if it is a shipped one, else a table."""
        from .soil import list_soils

        shipped = self.soil.name in list_soils() and load_soil(self.soil.name) == self.soil
        d: dict[str, Any] = {"kind": self.kind, "soil": self.soil.name if shipped else self.soil.to_dict(),
                             "pressure": self.pressure, "shear": self.shear, "order": self.order,
                             "ruts": self.ruts, "passes": self.passes,
                             "regularisation_speed": self.regularisation_speed}
        if self.bulldozing:
            d["bulldozing"] = True
        if self.name and self.name != self.soil.name:
            d["name"] = self.name
        if self.source and self.source != self.soil.source:
            d["source"] = self.source
        return d

    def to_toml(self) -> str:
        """The terrain as TOML text (a user soil as a ``[soil]`` table)."""
        d = self.to_dict()
        lines, tail = [], []
        for key, val in d.items():
            if isinstance(val, dict):
                tail += ["", f"[{key}]"]
                for k2, v2 in val.items():
                    if isinstance(v2, dict):
                        continue
                    tail.append(f"{k2} = {json.dumps(v2)}")
                for k2, v2 in val.items():
                    if isinstance(v2, dict):
                        tail += ["", f"[{key}.{k2}]"] + [f"{k3} = {json.dumps(v3)}" for k3, v3 in v2.items()]
            else:
                lines.append(f"{key} = {json.dumps(val)}")
        return "\n".join(lines + tail) + "\n"


def belt_block(soil: Soil, unit: Unit, track_width: float, static_load: float, bulldozing: bool,
               role: str = "unit") -> tuple[float, float, float, float, float]:
    """The shear strength of a unit's track surface and its bulldozing resistance, SI, for the core.

    Parameters
    ----------
    soil : Soil
    unit : Unit
        Its ``track_surface`` and ``grouser_height`` (`atvsim.model.vehicle.Unit`).
    track_width : float
        m.
    static_load : float
        Normal load of one track, N (the static pressure picks the governing strength of a rubber
        belt; the bulldozing resistance is linearised about it).
    bulldozing : bool
        Whether to compute the bulldozing resistance (else 0, 0).
    role : str, optional
        ``"front"`` or ``"rear"``, for the error messages.

    Returns
    -------
    c, tan_phi, R_b, dR_b/dW, c_wall : float
        Cohesion or adhesion (Pa) and tangent of the shear law (`atvsim.core.belt.shear_strength`),
        the bulldozing resistance of one track at the static load (N) and its load slope (-), and the
        wall coefficient: Bekker's resistance of one side wall (the contact length L in place of the
        width) at the static sinkage over the static load (-), the lateral resistance of the walls in
        a turn (`atvsim.core.terradyn.wall_affine`).
    """
    si = soil.si()
    surface = TRACK_SURFACES[unit.track_surface]
    if surface == cb.SURFACE_RUBBER:
        for key in ("belt_adhesion", "belt_friction_angle"):
            if getattr(soil, key) is None:
                raise ConfigError(f"soil {soil.name or '(unnamed)'}: {key} not given; the {role} unit's "
                                  f"track_surface 'rubber-belt' needs the belt-soil {key.split('_')[1]} "
                                  f"({OPTIONAL_PARAMETERS[key]})")
    h = float(unit.grouser_height) if unit.grouser_height is not None else 0.0
    b, L = float(track_width), unit.contact_length
    c, tp = cb.shear_strength(surface, si.c, si.tan_phi, si.belt_adhesion, si.tan_delta, h, b,
                              static_load / (b * L))
    rb = rbp = cw = 0.0
    if bulldozing:
        rb, rbp = cb.bulldozing_linearised(static_load, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi,
                                           si.unit_weight)
        z0 = ct.sinkage(static_load / (b * L), si.k_c, si.k_phi, si.n, b)
        cw = cb.bulldozing_resistance(L, z0, si.c, si.tan_phi, si.unit_weight) / static_load
    return float(c), float(tp), float(rb), float(rbp), float(cw)


def sinkage_notes(soil: Soil, role: str, track_width: float, sinkage: float,
                  grouser_height: float | None = None) -> list[str]:
    """Warnings (one line each) for a track sinking beyond the range the soil's parameters hold for.

    A plate law measured with plates of a given size holds for sinkages of the order of the plate's
    width: warns when the sinkage exceeds the track width, and the soil's ``max_sinkage`` (the
    largest sinkage of its plate tests) where the soil gives one. With ``grouser_height``, also
    when the track sinks less than its grousers are high (Bekker's grouser thrust assumes them
    embedded in the soil).
    """
    out = []
    if grouser_height is not None and sinkage < grouser_height:
        out.append(f"{role} tracks on {soil.name or 'the soil'}: sinkage {1e3 * sinkage:.3g} mm is less than the "
                   f"grouser height {1e3 * grouser_height:.3g} mm; the grouser thrust assumes the grousers embedded")
    where = f"{role} tracks on {soil.name or 'the soil'}"
    if sinkage > track_width:
        out.append(f"{where}: sinkage {1e3 * sinkage:.0f} mm exceeds the track width {1e3 * track_width:.0f} mm, "
                   "beyond where the Bekker plate law (and the bulldozing formula) hold; treat the result as "
                   "outside the model's range")
    if soil.max_sinkage is not None and sinkage > soil.max_sinkage:
        out.append(f"{where}: sinkage {1e3 * sinkage:.0f} mm exceeds the {1e3 * soil.max_sinkage:.0f} mm the "
                   "soil's parameters were measured over (max_sinkage)")
    return out


def register_terrain(kind: str, cls: type[Terrain]) -> None:
    """Make a terrain class loadable from TOML as ``kind = "<kind>"``, a new name (`atvsim.model.registry.TERRAINS`;
    a class defined with ``key=``, ``class Ice(Terrain, key="ice")``, is registered already)."""
    if not (isinstance(cls, type) and issubclass(cls, Terrain)):
        raise ConfigError(f"register_terrain: {cls!r} is not a Terrain subclass")
    register(TERRAINS, "terrain", v.text("kind", kind), cls)


def terrain_from_dict(data: Any, *, where: str = "terrain") -> Terrain:
    """Build a terrain from a TOML table with a ``kind`` key: one of `atvsim.model.registry.TERRAINS`, the other
    keys as its class reads them (its ``from_dict``)."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with a 'kind' key, got {data!r}")
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in TERRAINS:
        raise ConfigError(f"{where}.kind = {kind!r}: expected one of {', '.join(TERRAINS)}")
    try:
        return TERRAINS[kind].from_dict({k: val for k, val in data.items() if k != "kind"}, where)  # type: ignore[no-any-return]
    except ConfigError as exc:
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(where) else f"{where}: {msg}") from None


def list_terrain_presets() -> list[str]:
    """Names of the shipped terrain presets."""
    return shipped.names("terrain")


def load_terrain(path_or_name: str | os.PathLike[str]) -> Terrain:
    """Load a terrain from a TOML file or a shipped preset (``firm``, ``soft``, ``paper-soft``)."""
    return shipped.load(path_or_name, folder="terrain", what="terrain preset", table="terrain",
                        reader=lambda data, where: terrain_from_dict(data, where=where))
