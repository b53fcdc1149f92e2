"""Drawbar pull against slip: the whole vehicle running straight on a soil.

All four tracks run at the same steady slip ``i = 1 - v / vt`` under their
static loads (m g / 2 per track), with the shear law of `atvsim.core.terra`
(the same general contact integral as the dynamics, not the closed form).
Per slip:

- thrust: the sum of the four tracks' Janosi-Hanamoto shear forces, N;
- compaction resistance: the sum of the four Bekker resistances, N, and the front and
  rear units' parts (two tracks each);
- bulldozing resistance: the sum of the four Bekker bulldozing resistances of the soil
  pushed ahead of the tracks (`atvsim.core.belt`), N; 0 unless ``bulldozing=True``; a track in
  a rut pushes only the layer below the rut's depth;
- drawbar pull DP = thrust - compaction resistance - bulldozing resistance, N;
- sinkage of the front and of the rear unit's tracks (Bekker, mean pressure), m;
- tractive efficiency ``DP v / P``, P the sprocket power ``sum(F_track vt)``:
  ``(DP / thrust) (1 - i)``; 0 where DP <= 0 (no useful drawbar power).

Soil memory (``ruts``, ``passes``; docs "Terramechanics", soil memory and ruts): with
``ruts="follow"`` (the default) the rear tracks run in the front tracks' ruts (fully
covered in straight running, the covered width ``min(b_front, b_rear)``) and reload
them along the soil's unloading-reloading line (`atvsim.core.compaction`); pass N > 1
runs every track in the ruts of the earlier passes. ``ruts="fresh"`` puts every track on
fresh soil (the model without memory). `track_drawbar_curve` is one track alone (the
single-track soil-bin test).

The shear strength is that of each unit's track surface (``Unit.track_surface``: the soil's
own, a rubber belt's, or steel grousers'). Sinkage beyond the track width (or the soil's
``max_sinkage``) is reported in the table's ``attrs["notes"]`` (one line per warning).

The track width is the vehicle's (``Unit.track_width``; the shipped presets
state their assumed values) unless given here. `PAPER_MODEL_TRACK_WIDTH` is the
value assumed for the seed paper's 75 kg units (the paper gives none).
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable
from typing import Any

import numpy as np
import pandas as pd

from .. import _validate as v
from ..core import belt as cb
from ..core import compaction as cc
from ..core import params as P
from ..core import terra as ct
from ..core import terradyn as td
from ..errors import ConfigError
from ..model.soil import Soil, SoilSI, load_soil
from ..model.terrain import PRESSURE_MODELS, belt_block, ruts_code, sinkage_notes
from ..model.vehicle import Vehicle, load_vehicle
from ..model.assembly import STANDARD_GRAVITY

__all__ = [
    "COLUMNS",
    "TRACK_COLUMNS",
    "PAPER_MODEL_TRACK_WIDTH",
    "PRESSURE_MODELS",
    "drawbar_curve",
    "parse_slips",
    "track_drawbar_curve",
]

#: The columns of `drawbar_curve`, in order.
COLUMNS = (
    "slip",
    "thrust_N",
    "compaction_resistance_N",
    "drawbar_pull_N",
    "sinkage_front_m",
    "sinkage_rear_m",
    "tractive_efficiency",
    "compaction_resistance_front_N",
    "compaction_resistance_rear_N",
    "bulldozing_resistance_N",
)
#: The columns of `track_drawbar_curve`, in order.
TRACK_COLUMNS = ("slip", "thrust_N", "compaction_resistance_N", "drawbar_pull_N", "sinkage_m", "tractive_efficiency")


#: Track width assumed for the seed paper's units (0.45 m gauge, 0.5 m contact, 75 kg), m.
#: An assumption: the paper gives no track width; 0.10 m gives a mean ground pressure of
#: 7.4 kPa per track, that of a light tracked vehicle.
PAPER_MODEL_TRACK_WIDTH = 0.10


def _widths(track_width: float | tuple[float, float], gauge: float) -> tuple[float, float]:
    if isinstance(track_width, numbers.Real) and not isinstance(track_width, bool):
        pair = (track_width, track_width)
    elif isinstance(track_width, tuple | list) and len(track_width) == 2:
        pair = (track_width[0], track_width[1])
    else:
        raise ConfigError(f"track_width = {track_width!r}: expected a width in m, or a (front, rear) pair")
    out = []
    for role, b in zip(("front", "rear"), pair, strict=True):
        out.append(v.real(f"track_width ({role})", b, gt=0, le=gauge, unit=f"m (at most the gauge, {gauge:g} m)"))
    return out[0], out[1]


def parse_slips(text: str) -> np.ndarray:
    """Slips from ``START:STOP:N`` (N evenly spaced values, both ends included).

    Raises `ConfigError` with the allowed form for anything else.
    """
    parts = text.split(":") if isinstance(text, str) else []
    try:
        if len(parts) != 3:
            raise ValueError
        start, stop, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise ConfigError(f"slip = {text!r}: expected START:STOP:N, e.g. 0.01:0.9:90") from None
    n = v.integer("slip N", n, ge=1, le=100000)
    return np.linspace(start, stop, n)


def _slips(slips: Iterable[float] | np.ndarray | str) -> np.ndarray:
    if isinstance(slips, str):
        arr = parse_slips(slips)
    else:
        try:
            arr = np.asarray(list(slips) if not isinstance(slips, np.ndarray) else slips, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ConfigError(f"slips = {slips!r}: expected numbers from -1 to 1") from None
    if arr.size == 0:
        raise ConfigError("slips: empty; give at least one slip from -1 to 1")
    for x in arr:
        v.real("slip", float(x), ge=-1.0, le=1.0)
    return arr


def _rut_block(veh: Vehicle, widths: tuple[float, float], si: SoilSI, kind: int, g: float, code: int) -> np.ndarray:
    """The parameter array's vehicle, gravity and soil-memory slots the core's memory laws read (`atvsim.core.terradyn`)."""
    p = np.zeros(P.MODEL_SIZE)
    p[:P.VEHICLE_SIZE] = veh.to_array()
    p[P.G] = g
    p[P.SOIL_N], p[P.SOIL_KC], p[P.SOIL_KPHI], p[P.SOIL_KU] = si.n, si.k_c, si.k_phi, si.k_u
    p[P.SOIL_PRESSURE], p[P.SOIL_RUTS] = kind, code
    p[P.TRACK_WIDTH1], p[P.TRACK_WIDTH2] = widths
    return p


def _memory_compaction(p: np.ndarray, unit: int, W: float, L: float, b: float) -> tuple[float, float]:
    """(R_c in N, sinkage in m) of one track of ``unit`` running straight at load ``W`` with soil memory."""
    cover = td.track_cover(p, unit, 1.0, 1.0, 0.0, 0.0, 0.0)
    pm, zm = td.rut_memory(p, unit)
    rc, _, z = cc.rut_compaction(W, L, b, p[P.SOIL_KC], p[P.SOIL_KPHI], p[P.SOIL_N], p[P.SOIL_KU], pm, zm, cover,
                                 td.rut_loadings(p, unit))
    return rc, z


def _rut_bulldozing(p: np.ndarray, unit: int, block: tuple[float, ...], W: float, L: float, b: float,
                    si: SoilSI) -> tuple[float, ...]:
    """``block`` (`belt_block`) with the bulldozing of one of ``unit``'s tracks running straight with soil
    memory: the part in a rut pushes only the layer below the rut's depth, by the core's law
    (`atvsim.core.terradyn.unit_bulldozing`, its slots of ``p`` filled here as `SoilGround` packs them)."""
    cover = td.track_cover(p, unit, 1.0, 1.0, 0.0, 0.0, 0.0)
    if cover == 0.0:
        return block
    c, tp, rb, rbp, cw = block
    q, r = unit * P.BELT_UNIT_STRIDE, unit * P.RUT_UNIT_STRIDE
    p[q + P.BULLDOZING_R0_1], p[q + P.BULLDOZING_SLOPE1] = rb, rbp
    p[r + P.BULLDOZING_RUT_R0_1], p[r + P.BULLDOZING_RUT_SLOPE1] = cb.bulldozing_linearised(
        W, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi, si.unit_weight, td.rut_memory(p, unit)[1])
    return c, tp, td.unit_bulldozing(p, unit, cover)[0], rbp, cw


def drawbar_curve(
    vehicle: Vehicle | str,
    soil: Soil | str,
    slips: Iterable[float] | np.ndarray | str,
    *,
    track_width: float | tuple[float, float] | None = None,
    pressure: str = "uniform",
    gravity: float = STANDARD_GRAVITY,
    order: int = ct.DEFAULT_ORDER,
    ruts: str = "follow",
    passes: int = 1,
    bulldozing: bool = False,
) -> pd.DataFrame:
    """Drawbar pull, thrust, compaction resistance, sinkage and tractive efficiency against slip.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle, or a preset name or TOML file.
    soil : Soil or str
        The soil, or a shipped soil name or TOML file.
    slips : sequence of float or str
        Slips ``1 - v / vt`` from -1 to 1 (a string ``START:STOP:N`` is parsed by `parse_slips`).
    track_width : float or (float, float), optional
        Track width b of both units, or (front, rear), m; at most the gauge. Default: the
        vehicle's ``track_width`` of each unit (an error names the unit if it is not given).
    pressure : str, optional
        Normal-pressure model: ``"uniform"`` (default), ``"linear"`` (the same at
        static loads) or ``"road-wheels"`` (friction concentrated under the road wheels).
    gravity : float, optional
        m/s^2.
    order : int, optional
        Gauss-Legendre points per piece of the contact integral (2 to 64).
    ruts : str, optional
        ``"follow"`` (default): the rear tracks in the front tracks' ruts; ``"fresh"``: every
        track on fresh soil.
    passes : int, optional
        The soil already passed ``passes - 1`` times by the same vehicle (default 1; > 1
        needs ``ruts="follow"``).
    bulldozing : bool, optional
        Subtract Bekker's bulldozing resistance at each track's sinkage (the soil must give its
        ``unit_weight``); default False (the column ``bulldozing_resistance_N`` is then 0).

    Returns
    -------
    pandas.DataFrame
        One row per slip, the columns `COLUMNS`; ``attrs["notes"]`` holds the warnings (a tuple of
        one-line strings, empty when there are none).
    """
    veh = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle)
    sl = load_soil(soil)
    arr = _slips(slips)
    code = ruts_code(ruts, passes)
    if not isinstance(pressure, str) or pressure not in PRESSURE_MODELS:
        raise ConfigError(f"pressure = {pressure!r}: expected one of {', '.join(PRESSURE_MODELS)}")
    kind = PRESSURE_MODELS[pressure]
    g = v.real("gravity", gravity, gt=0, le=100.0, unit="m/s^2")
    order = v.integer("order", order, ge=2, le=64)
    if track_width is None:
        for role in ("front", "rear"):
            if getattr(veh, role).track_width is None:
                raise ConfigError(f"vehicle {role}.track_width: not given; the drawbar curve needs "
                                  "each unit's track width (a vehicle field, or the track_width argument), m")
        track_width = (float(veh.front.track_width), float(veh.rear.track_width))  # type: ignore[arg-type]
    widths = _widths(track_width, veh.gauge)
    si = sl.si()
    for b in widths:
        sl.bekker_modulus(b)
    if not isinstance(bulldozing, bool):
        raise ConfigError(f"bulldozing = {bulldozing!r}: expected True or False")
    if bulldozing and sl.unit_weight is None:
        raise ConfigError(f"soil {sl.name or '(unnamed)'}: unit_weight not given; bulldozing needs the soil's unit "
                          "weight (kN/m^3)")
    units = ((veh.front, widths[0]), (veh.rear, widths[1]))
    belts = [belt_block(sl, unit, b, 0.5 * unit.mass * g, bulldozing, role)
             for (unit, b), role in zip(units, ("front", "rear"), strict=True)]
    s = np.empty(order)
    ws = np.empty(order)
    ct.contact_rule(order, s, ws)

    pr = _rut_block(veh, widths, si, kind, g, code) if code else None
    if pr is not None and bulldozing:
        belts = [_rut_bulldozing(pr, k, blk, 0.5 * unit.mass * g, unit.contact_length, b, si)
                 for k, ((unit, b), blk) in enumerate(zip(units, belts, strict=True))]
    comp = []  # (R_c, sinkage) of one track per unit: they do not depend on the slip
    for k, (unit, b) in enumerate(units):
        W, L = 0.5 * unit.mass * g, unit.contact_length
        comp.append(ct.compaction_resistance(W, L, b, si.k_c, si.k_phi, si.n) if pr is None
                    else _memory_compaction(pr, k, W, L, b))
    rows = [_row(float(i), units, belts, comp, kind, g, veh.gauge, si, s, ws) for i in arr]
    df = pd.DataFrame(rows, columns=list(COLUMNS))
    notes: list[str] = []
    for (unit, b), role, (_, z0) in zip(units, ("front", "rear"), comp, strict=True):
        notes += sinkage_notes(sl, role, b, z0, unit.grouser_height)
    df.attrs["notes"] = tuple(notes)
    if not np.isfinite(df.to_numpy()).all():  # pragma: no cover - guarded by the validation above
        raise ConfigError(f"drawbar_curve: non-finite result for soil {sl.name!r}; check the soil parameters")
    return df


def _row(i: float, units: tuple[tuple[Any, float], ...], belts: list[tuple[float, ...]],
         comp: list[tuple[float, float]], kind: int, g: float, gauge: float, si: Any, s: np.ndarray,
         ws: np.ndarray) -> tuple[float, ...]:
    """One row of `drawbar_curve` at slip ``i`` (the values of `COLUMNS`, in order); ``comp`` is each unit's
    (compaction resistance, sinkage) of one track."""
    vt, vx = 1.0, 1.0 - i
    thrust = dozing = 0.0
    for (unit, b), (c, tp, rb, _, _) in zip(units, belts, strict=True):
        m, L, nw = unit.mass, unit.contact_length, float(unit.road_wheels)
        for side in (1.0, -1.0):
            f = ct.track_shear_affine(kind, ct.SHEAR_BODY, m, g, L, nw, gauge, b, c, tp, si.K, vt, vx, 0.0, 0.0,
                                      side, s, ws)
            thrust += f[0]
        dozing += 2.0 * rb
    front, rear = 2.0 * comp[0][0], 2.0 * comp[1][0]
    dp = thrust - (front + rear) - dozing
    eff = dp * vx / (thrust * vt) if dp > 0.0 and thrust > 0.0 else 0.0
    return (i, thrust, front + rear, dp, comp[0][1], comp[1][1], eff, front, rear, dozing)


def track_drawbar_curve(
    load: float,
    length: float,
    width: float,
    soil: Soil | str,
    slips: Iterable[float] | np.ndarray | str,
    *,
    passes: int = 1,
    order: int = ct.DEFAULT_ORDER,
) -> pd.DataFrame:
    """Drawbar pull of one track alone against slip (the single-track soil-bin test).

    The track runs straight under uniform pressure ``load / (width length)``: Janosi-Hanamoto
    thrust integrated over its contact, Bekker compaction (pass 1 on fresh soil; pass N > 1 in
    its own rut, reloaded along the soil's unloading-reloading line, `atvsim.core.compaction`).

    Parameters
    ----------
    load : float
        Normal load of the track, N (> 0).
    length, width : float
        Contact length and track width, m (> 0).
    soil : Soil or str
        The soil, or a shipped soil name or TOML file.
    slips : sequence of float or str
        Slips from -1 to 1 (or ``START:STOP:N``).
    passes : int, optional
        The soil already passed ``passes - 1`` times by the track (default 1).
    order : int, optional
        Gauss-Legendre points per piece of the contact integral (2 to 64).

    Returns
    -------
    pandas.DataFrame
        One row per slip, the columns `TRACK_COLUMNS`.
    """
    W = v.real("load", load, gt=0, le=1e8, unit="N")
    L = v.real("length", length, gt=0, le=100.0, unit="m")
    b = v.real("width", width, gt=0, le=100.0, unit="m")
    sl = load_soil(soil)
    arr = _slips(slips)
    n_pass = v.integer("passes", passes, ge=1, le=10000)
    order = v.integer("order", order, ge=2, le=64)
    si = sl.si()
    k = sl.bekker_modulus(b)
    s = np.empty(order)
    ws = np.empty(order)
    ct.contact_rule(order, s, ws)
    pf = W / (b * L)
    zf = cc.sinkage(pf, si.k_c, si.k_phi, si.n, b)
    if n_pass == 1:
        rc, z = ct.compaction_resistance(W, L, b, si.k_c, si.k_phi, si.n)
    else:
        w, z, _ = cc.reload_work(pf, pf, zf, k, si.n, si.k_u)
        rc = b * w
    g = 9.81  # the contact's mass m = W / g enters only through the load m g
    rows = []
    for i in arr:
        i = float(i)
        vt, vx = 1.0, 1.0 - i
        f = ct.track_shear_affine(ct.PRESSURE_UNIFORM, ct.SHEAR_BODY, 2.0 * W / g, g, L, 1.0, 2.0 * b, b, si.c,
                                  si.tan_phi, si.K, vt, vx, 0.0, 0.0, 1.0, s, ws)
        thrust = f[0]
        dp = thrust - rc
        eff = dp * vx / (thrust * vt) if dp > 0.0 and thrust > 0.0 else 0.0
        rows.append((i, thrust, rc, dp, z, eff))
    return pd.DataFrame(rows, columns=list(TRACK_COLUMNS))
