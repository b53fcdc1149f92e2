"""Soils for terramechanics: Bekker pressure-sinkage and Janosi-Hanamoto shear parameters.

A `Soil` is a frozen, keyword-only dataclass validated at construction, with
the units of the soil tables (kN, kPa, degrees); `Soil.si` converts them to the
SI floats the compiled core (`atvsim.core.terra`) takes. Shipped soils are TOML
files in ``atvsim/presets/soils``, each citing its source; values that are not
in the source are listed under ``[assumed]`` with the reason for the value.

Laws (see the documentation page "Terramechanics"):

- Bekker pressure-sinkage: ``p = (k_c / b + k_phi) z^n``, b the track width;
- Mohr-Coulomb shear strength: ``tau_max = c + p tan(phi)``;
- Janosi-Hanamoto: ``tau = tau_max (1 - exp(-j / K))``, j the shear displacement;
- soil memory: reloaded below the largest pressure it has carried, the soil follows the
  unloading-reloading line of stiffness ``k_u`` (optional field, ``inf`` the rigid limit).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from .. import _validate as v
from ..errors import ConfigError
from . import shipped
from ..io import write_text_atomic

__all__ = ["ALIASES", "OPTIONAL_PARAMETERS", "Soil", "SoilSI", "list_soils", "load_soil", "soil_aliases", "soil_from_dict"]

#: The soil parameters, in file order, with their units.
PARAMETERS: dict[str, str] = {
    "n": "-",
    "k_c": "kN/m^(n+1)",
    "k_phi": "kN/m^(n+2)",
    "c": "kPa",
    "phi": "deg",
    "K": "m",
}

#: Optional soil parameters, in file order, with their units: the unloading-reloading stiffness (absent: inf,
#: rigid), the belt-soil interface of a rubber belt, the unit weight for bulldozing and the largest sinkage the
#: plate tests reached (absent: None, not given).
OPTIONAL_PARAMETERS: dict[str, str] = {
    "k_u": "kN/m^3",
    "belt_adhesion": "kPa",
    "belt_friction_angle": "deg",
    "unit_weight": "kN/m^3",
    "max_sinkage": "m",
}

_MEANING = {
    "k_u": "unloading-reloading stiffness (inf: rigid)",
    "n": "sinkage exponent",
    "k_c": "cohesive modulus of deformation",
    "k_phi": "frictional modulus of deformation",
    "c": "cohesion",
    "phi": "angle of internal shearing resistance",
    "K": "shear deformation modulus (Janosi-Hanamoto)",
    "belt_adhesion": "rubber belt-soil adhesion c_a",
    "belt_friction_angle": "rubber belt-soil friction angle delta",
    "unit_weight": "unit weight gamma_s (bulldozing)",
    "max_sinkage": "largest sinkage of the plate tests",
}


class SoilSI(NamedTuple):
    """Soil parameters in SI units, as the compiled core takes them."""

    n: float
    """Sinkage exponent, -."""
    k_c: float
    """Cohesive modulus, N/m^(n+1)."""
    k_phi: float
    """Frictional modulus, N/m^(n+2)."""
    c: float
    """Cohesion, Pa."""
    tan_phi: float
    """tan of the angle of internal shearing resistance, -."""
    K: float
    """Shear deformation modulus, m."""
    k_u: float = math.inf
    """Unloading-reloading stiffness, Pa/m (inf: rigid)."""
    belt_adhesion: float = math.nan
    """Rubber belt-soil adhesion c_a, Pa (NaN: not given)."""
    tan_delta: float = math.nan
    """tan of the rubber belt-soil friction angle, - (NaN: not given)."""
    unit_weight: float = math.nan
    """Unit weight gamma_s, N/m^3 (NaN: not given)."""


@dataclass(frozen=True, kw_only=True)
class Soil:
    """A soil: Bekker and Janosi-Hanamoto parameters, with their source.

    Parameters
    ----------
    n : float
        Sinkage exponent, -. > 0 and <= 5.
    k_c : float
        Cohesive modulus of deformation, kN/m^(n+1). From -1e5 to 1e6 (a few soil
        tables list small negative values); ``k_c / b + k_phi`` must be > 0 for the
        track width b it is used with.
    k_phi : float
        Frictional modulus of deformation, kN/m^(n+2). From 0 to 1e7.
    c : float
        Cohesion, kPa. From 0 to 1000.
    phi : float
        Angle of internal shearing resistance, degrees. From 0 to below 90.
    K : float
        Shear deformation modulus, m. > 0 and <= 1.
    k_u : float, optional
        Stiffness of the unloading-reloading line ``p = p_m - k_u (z_m - z)`` of soil reloaded
        below the largest pressure p_m it has carried (sinkage z_m then), kN/m^3; > 0, ``inf``
        (the default) is the rigid limit: no sinkage and no compaction work below p_m.
    name : str, optional
        Short name (shipped soils use their file name).
    description : str, optional
        What soil it is (type, moisture content, where measured).
    source : str, optional
        Where the numbers come from (book, edition, table).
    belt_adhesion : float or None, optional
        Adhesion c_a between a rubber belt and this soil, kPa, from 0 to 1000 (for
        ``track_surface = "rubber-belt"``; None: not given).
    belt_friction_angle : float or None, optional
        Friction angle delta between a rubber belt and this soil, degrees, from 0 to below 90
        (None: not given).
    unit_weight : float or None, optional
        Unit weight gamma_s of the soil, kN/m^3, > 0 and <= 100 (for Bekker's bulldozing
        resistance; None: not given).
    max_sinkage : float or None, optional
        Largest sinkage of the plate tests the parameters were measured with, m (> 0): results
        that sink deeper carry a warning (None: not known; the warning then uses the track width).
    assumed : mapping of str to str, optional
        Parameters that are not in the source, each with the reason for its value.
        Keys must be parameter names (``n``, ``k_c``, ``k_phi``, ``c``, ``phi``, ``K`` or one of the
        optional ones above, ``k_u`` included).
        Stored as a tuple of (parameter, reason) pairs; `Soil.assumptions` gives a dict.

    Examples
    --------
    >>> from atvsim.model.soil import load_soil
    >>> soil = load_soil("dry-sand")
    >>> soil.phi, soil.si().c
    (28.0, 1040.0)
    """

    n: float
    k_c: float
    k_phi: float
    c: float
    phi: float
    K: float
    k_u: float = math.inf
    name: str = ""
    description: str = ""
    source: str = ""
    belt_adhesion: float | None = None
    belt_friction_angle: float | None = None
    unit_weight: float | None = None
    max_sinkage: float | None = None
    assumed: Mapping[str, str] | tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        s = object.__setattr__
        s(self, "n", v.real("n", self.n, gt=0, le=5.0, unit="(sinkage exponent)"))
        s(self, "k_c", v.real("k_c", self.k_c, ge=-1e5, le=1e6, unit="kN/m^(n+1)"))
        s(self, "k_phi", v.real("k_phi", self.k_phi, ge=0, le=1e7, unit="kN/m^(n+2)"))
        s(self, "c", v.real("c", self.c, ge=0, le=1000.0, unit="kPa"))
        s(self, "phi", v.real("phi", self.phi, ge=0, lt=90.0, unit="deg"))
        s(self, "K", v.real("K", self.K, gt=0, le=1.0, unit="m"))
        if not (isinstance(self.k_u, float | int) and not isinstance(self.k_u, bool) and self.k_u == math.inf):
            s(self, "k_u", v.real("k_u", self.k_u, gt=0, le=1e12, unit="kN/m^3 (or inf, the rigid limit)"))
        else:
            s(self, "k_u", math.inf)
        for key in ("name", "description", "source"):
            v.text(key, getattr(self, key))
        for key, kw in (("belt_adhesion", dict(ge=0, le=1000.0, unit="kPa")),
                        ("belt_friction_angle", dict(ge=0, lt=90.0, unit="deg")),
                        ("unit_weight", dict(gt=0, le=100.0, unit="kN/m^3")),
                        ("max_sinkage", dict(gt=0, le=100.0, unit="m"))):
            if getattr(self, key) is not None:
                s(self, key, v.real(key, getattr(self, key), **kw))  # type: ignore[arg-type]
        s(self, "assumed", _assumed_pairs(self.assumed))

    @property
    def assumptions(self) -> dict[str, str]:
        """Assumed parameters and the reason for each value."""
        return dict(self.assumed)

    def si(self) -> SoilSI:
        """The parameters in SI units (N, m, Pa; tan(phi)) for the compiled core."""
        return SoilSI(
            n=self.n,
            k_c=self.k_c * 1e3,
            k_phi=self.k_phi * 1e3,
            c=self.c * 1e3,
            tan_phi=math.tan(math.radians(self.phi)),
            K=self.K,
            k_u=self.k_u * 1e3,
            belt_adhesion=math.nan if self.belt_adhesion is None else self.belt_adhesion * 1e3,
            tan_delta=math.nan if self.belt_friction_angle is None else math.tan(math.radians(self.belt_friction_angle)),
            unit_weight=math.nan if self.unit_weight is None else self.unit_weight * 1e3,
        )

    def bekker_modulus(self, track_width: float) -> float:
        """``k = k_c / b + k_phi`` in SI (N/m^(n+2)) for a track of width ``track_width`` (m).

        Raises `ConfigError` if it is not positive (no sinkage law for that width).
        """
        b = v.real("track_width", track_width, gt=0, le=100.0, unit="m")
        si = self.si()
        k = si.k_c / b + si.k_phi
        if not k > 0.0:
            raise ConfigError(
                f"soil {self.name or '(unnamed)'}: k_c / b + k_phi = {k / 1e3:g} kN/m^(n+2) at track_width = {b!r} m; "
                f"the Bekker modulus must be > 0 (use a wider track or another soil)"
            )
        return k

    def replace(self, **changes: Any) -> Soil:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ text
    def describe(self) -> str:
        """A few lines: name, description, every parameter with its unit, the source and the assumptions."""
        lines = [self.name or "(unnamed soil)"]
        if self.description:
            lines.append(self.description)
        assumed = self.assumptions
        for key, unit in (PARAMETERS | {"k_u": OPTIONAL_PARAMETERS["k_u"]}).items():
            mark = "  (assumed)" if key in assumed else ""
            lines.append(f"  {key:<6} = {getattr(self, key):<10g} {unit:<11} {_MEANING[key]}{mark}")
        for key, unit in OPTIONAL_PARAMETERS.items():
            if key != "k_u" and getattr(self, key) is not None:
                mark = "  (assumed)" if key in assumed else ""
                lines.append(f"  {key} = {getattr(self, key):g} {unit} {_MEANING[key]}{mark}")
        lines.append(f"source: {self.source or '(none given)'}")
        for key, why in assumed.items():
            lines.append(f"assumed {key}: {why}")
        return "\n".join(lines)

    # ------------------------------------------------------------------ TOML
    def to_dict(self) -> dict[str, Any]:
        """The soil as a dict in the TOML layout (``[assumed]`` a sub-table)."""
        d: dict[str, Any] = {}
        for key in ("name", "description", "source"):
            if getattr(self, key):
                d[key] = getattr(self, key)
        for key in PARAMETERS:
            d[key] = getattr(self, key)
        if self.k_u != math.inf:
            d["k_u"] = self.k_u
        for key in OPTIONAL_PARAMETERS:
            if key != "k_u" and getattr(self, key) is not None:
                d[key] = getattr(self, key)
        if self.assumed:
            d["assumed"] = dict(self.assumed)
        return d

    def to_toml(self) -> str:
        """The soil as TOML text (readable by `load_soil`)."""
        d = self.to_dict()
        lines = []
        for key in ("name", "description", "source"):
            if key in d:
                lines.append(f"{key} = {json.dumps(d[key])}")
        for key, unit in (PARAMETERS | OPTIONAL_PARAMETERS).items():
            if key in d:
                lines.append(f"{key} = {d[key]!r}  # {unit}")
        if "assumed" in d:
            lines.append("")
            lines.append("[assumed]")
            for key, why in d["assumed"].items():
                lines.append(f"{key} = {json.dumps(why)}")
        return "\n".join(lines) + "\n"

    def save(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Write the soil to a TOML file atomically (refuses to overwrite unless ``force``)."""
        return write_text_atomic(path, self.to_toml(), force=force)


def _assumed_pairs(value: Any) -> tuple[tuple[str, str], ...]:
    if isinstance(value, Mapping):
        items = list(value.items())
    elif isinstance(value, tuple | list):
        items = []
        for item in value:
            if not (isinstance(item, tuple | list) and len(item) == 2):
                raise ConfigError(f"assumed = {value!r}: expected a table of parameter = reason")
            items.append((item[0], item[1]))
    else:
        raise ConfigError(f"assumed = {value!r}: expected a table of parameter = reason")
    out = []
    for key, why in items:
        if key not in PARAMETERS and key not in OPTIONAL_PARAMETERS:
            raise ConfigError(f"assumed.{key} = {why!r}: {key!r} is not a soil parameter; "
                              f"allowed are {', '.join([*PARAMETERS, *OPTIONAL_PARAMETERS])}")
        if not isinstance(why, str) or not why.strip():
            raise ConfigError(f"assumed.{key} = {why!r}: expected a non-empty string giving the reason")
        out.append((key, why))
    order = [*PARAMETERS, *OPTIONAL_PARAMETERS]
    return tuple(sorted(out, key=lambda kv: order.index(kv[0])))


_KEYS = {"name", "description", "source", "assumed", *PARAMETERS, *OPTIONAL_PARAMETERS}


def soil_from_dict(data: Any, *, where: str = "soil") -> Soil:
    """Build a soil from a TOML table (the layout of `Soil.to_dict`)."""
    v.check_keys(where, data, _KEYS, required=set(PARAMETERS))
    try:
        return Soil(**data)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


#: Other names of the shipped soils, each with the shipped soil it stands for. A name is matched after
#: normalising case, spaces and ``_`` to ``-``, so the names of Wong's Table 2.3 work as written ("dry sand",
#: "sandy loam", "clayey soil", "heavy clay"). "loose sand" is the LLL dry sand (k_phi 1528 kN/m^(n+2), the
#: loosest sand of the table; Project Chrono's SCM test calls the same values loose sand); "snow" is the
#: U.S. snow, the first of the table's two snows.
ALIASES: dict[str, str] = {
    "loose sand": "dry-sand", "lll sand": "dry-sand", "lete": "lete-sand",
    "snow": "snow-us", "us snow": "snow-us", "swedish snow": "snow-sweden",
}


def soil_aliases(name: str) -> list[str]:
    """The other names (`ALIASES`) that stand for the shipped soil ``name``."""
    return [alias for alias, target in ALIASES.items() if target == name]


def list_soils() -> list[str]:
    """Names of the shipped soils."""
    return shipped.names("soils")


def load_soil(name_or_path: str | os.PathLike[str] | Soil) -> Soil:
    """A shipped soil by name (see `list_soils`), or a soil from a TOML file.

    A file may hold the soil at its top level or in a ``[soil]`` table. A `Soil`
    is returned as is.
    """
    if isinstance(name_or_path, Soil):
        return name_or_path
    return shipped.load(name_or_path, folder="soils", what="soil", table="soil", aliases=ALIASES,
                        reader=lambda data, where: soil_from_dict(data, where=where))
