"""The vehicle on snow: the seed paper's vehicle and the Bv 206 class on the shipped snows and sands.

``reproduce_snow(out_dir)`` writes, for both shipped vehicles (`VEHICLES`) on the two snows and
the two sands (`SOILS`), each on fresh soil and with the rear tracks in the front tracks' ruts
(`RUTS`, `atvsim.model.terrain.SoilGround` ``ruts=``):

- ``drawbar.csv/.png``: drawbar pull and tractive efficiency against slip, straight, static
  loads, with the sinkage and the compaction (motion) resistance of the front and rear units;
- ``turns.csv/.png``: steady turns at 1 m/s over the articulation angle with equal belt speeds
  (a rigid drive line): sprocket power, compaction power and the largest track sinkage;
- ``skid.csv/.png``: articulated against skid steering (the joint locked straight) on the same
  soil at the same front-CG radius and speed: sprocket power;
- ``SNOW.md``: the vehicles, the soils, spot values, fresh against followed ruts on U.S. snow in
  numbers, the turns without a steady state and what the model leaves out.

`atvsim reproduce soils` writes it into ``OUT/snow`` (``reproduce_soils(..., snow=True)``).
Every number is at a point of the grids (`SLIPS`, `alphas`): nothing is interpolated.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.drawbar import drawbar_curve
from ..analysis.steady import skid_comparison, steady_sweep
from ..errors import ConfigError
from ..io import check_writable, write_text_atomic
from ..model.assembly import STANDARD_GRAVITY
from ..model.terrain import SoilGround
from ..model.vehicle import Vehicle, preset
from ..plot import legend_outside, new_figure, plain_log_axis, save_png
from .soilcommon import SPEED, soil_colours, soil_key, soil_table

__all__ = ["VEHICLES", "SOILS", "RUTS", "SLIPS", "SPOT_SLIP", "SPOT_ALPHA", "OUTPUTS", "alphas", "drawbar_data",
           "turns_data", "skid_data", "snow_data", "us_snow_summary", "report_tables", "snow_markdown", "snow_files",
           "reproduce_snow"]

#: The vehicles compared (shipped presets).
VEHICLES = ("paper-fig5", "bv206-class")
#: The soils: the two shipped snows and two sands.
SOILS = ("snow-us", "snow-sweden", "dry-sand", "lete-sand")
#: Soil memory: every track on fresh soil, and the rear tracks in the front tracks' ruts.
RUTS = ("fresh", "follow")
#: Slips of the drawbar curves (0.01 to 0.9 every 0.01).
SLIPS = tuple(float(x) for x in np.round(np.linspace(0.01, 0.9, 90), 4))
#: The slip and the articulation angle (rad) of the spot values (points of the grids).
SPOT_SLIP = 0.2
SPOT_ALPHA = 0.4
#: The belt rule of the articulated turns: equal belt speeds (a rigid drive line).
RULE = "equal"
#: Largest articulation angle of the turns per vehicle, rad (the Bv 206's assumed limit is 0.60 rad).
ALPHA_MAX = {"paper-fig5": 0.8, "bv206-class": 0.6}
#: Between two warnings in the ``note`` column of `drawbar_data`.
NOTE_SEPARATOR = " | "
#: The labels of the ruts in figures and tables.
RUT_LABELS = {"fresh": "fresh soil", "follow": "followed ruts"}


def alphas(vehicle: str) -> tuple[float, ...]:
    """Articulation angles (rad) of the steady turns of ``vehicle`` (a preset): 0.1 to its `ALPHA_MAX`, step 0.05."""
    top = ALPHA_MAX.get(vehicle, 0.6)
    return tuple(float(x) for x in np.round(np.arange(0.1, top + 1e-9, 0.05), 4))


def _vehicles(names: Sequence[str] | None) -> list[tuple[str, Vehicle]]:
    return [(n, preset(n)) for n in (names or VEHICLES)]


def _weight(veh: Vehicle) -> float:
    return (veh.m1 + veh.m2) * STANDARD_GRAVITY


def drawbar_data(vehicles: Sequence[str] | None = None, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Drawbar curves (`atvsim.analysis.drawbar.drawbar_curve` at `SLIPS`) per vehicle, soil and `RUTS`, long format.

    Besides `atvsim.analysis.drawbar.COLUMNS`: ``vehicle``, ``soil``, ``ruts``, ``weight_N`` and ``note``
    (the curve's warnings, e.g. a sinkage beyond the track width, joined by `NOTE_SEPARATOR`).
    """
    def run(vname: str, veh: Vehicle, soil: str, ruts: str) -> pd.DataFrame:
        df = drawbar_curve(veh, soil, list(SLIPS), ruts=ruts)
        return df.assign(weight_N=_weight(veh), note=NOTE_SEPARATOR.join(df.attrs.get("notes", ())))

    return _per_case(vehicles, soils, run)


def turns_data(vehicles: Sequence[str] | None = None, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Steady turns at `SPEED` over `alphas` with equal belt speeds (`steady_sweep`) per vehicle, soil and `RUTS`."""
    return _per_case(vehicles, soils, lambda vname, veh, soil, ruts: steady_sweep(
        veh, SoilGround(soil=soil, ruts=ruts), alphas(vname), [SPEED], rule=RULE))


def _per_case(vehicles: Sequence[str] | None, soils: Sequence[str] | None,
              run: Callable[[str, Vehicle, str, str], pd.DataFrame]) -> pd.DataFrame:
    """``run(preset name, vehicle, soil, ruts)`` per vehicle, soil and `RUTS`, labelled with those three columns, in one table."""
    frames = []
    for vname, veh in _vehicles(vehicles):
        for soil in soils or SOILS:
            for ruts in RUTS:
                df = run(vname, veh, soil, ruts)
                for k, (col, val) in enumerate((("vehicle", vname), ("soil", soil), ("ruts", ruts))):
                    df.insert(k, col, val)
                frames.append(df)
    return pd.concat(frames, ignore_index=True)


def skid_data(vehicles: Sequence[str] | None = None, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Articulated (equal belt speeds) against skid steering at the same radius (`skid_comparison`), ruts followed."""
    frames = []
    for vname, veh in _vehicles(vehicles):
        for soil in soils or SOILS:
            df = skid_comparison(veh, SoilGround(soil=soil), alphas(vname), SPEED, rule=RULE)
            df.insert(0, "soil", soil)
            df.insert(0, "vehicle", vname)
            frames.append(df)
    return pd.concat(frames, ignore_index=True)


def snow_data(vehicles: Sequence[str] | None = None, soils: Sequence[str] | None = None) -> dict[str, pd.DataFrame]:
    """The three tables of the snow case.

    Parameters
    ----------
    vehicles : sequence of str, optional
        Preset names (default `VEHICLES`).
    soils : sequence of str, optional
        Shipped soil names (default `SOILS`).

    Returns
    -------
    dict of str to pandas.DataFrame
        ``"drawbar"`` (`drawbar_data`: forces in N, sinkages in m), ``"turns"`` (`turns_data`: powers in W,
        radii in m, sinkages in m) and ``"skid"`` (`skid_data`: powers in W, radii in m).
    """
    return {name: fn(vehicles, soils) for name, fn, _ in OUTPUTS}


# ------------------------------------------------------------------------------------------ plots
def _units(vname: str) -> tuple[str, str, float]:
    """(force unit, power unit, scale from N and W) of a vehicle's panels: kN and kW above 20 kN of weight."""
    return ("kN", "kW", 1e-3) if _weight(preset(vname)) > 2e4 else ("N", "W", 1.0)


def _rut_styles() -> list[tuple[str, dict[str, Any]]]:
    return [(RUT_LABELS["follow"], {"ls": "-"}), (RUT_LABELS["fresh"], {"ls": "--"})]


def _plot_drawbar(df: pd.DataFrame) -> Any:
    names = list(dict.fromkeys(df.vehicle))
    fig, axes = new_figure(len(names), 2, figsize=(11, 3.8 * len(names)))
    axes = np.atleast_2d(axes)
    colours = soil_colours(df.soil)
    for row, vname in zip(axes, names, strict=True):
        block = df[df.vehicle == vname]
        force, _, scale = _units(vname)
        for (soil, ruts), b in block.groupby(["soil", "ruts"], sort=False):
            kw = {"color": colours[str(soil)], "ls": "-" if ruts == "follow" else "--"}
            row[0].plot(b.slip, scale * b.drawbar_pull_N, **kw)
            row[1].plot(b.slip, b.tractive_efficiency, **kw)
        row[0].set_ylabel(f"drawbar pull / {force}")
        row[1].set_ylabel("tractive efficiency / 1")
        row[0].set_title(f"{vname}: drawbar pull", fontsize="medium")
        row[1].set_title(f"{vname}: tractive efficiency", fontsize="medium")
        for ax in row:
            ax.set_xlabel("slip $i = 1 - v/v_t$ / 1")
            ax.grid(True, lw=0.3)
    soil_key(axes[0][1], colours, _rut_styles(), "soil; ruts")
    fig.suptitle("straight running, static loads: fresh soil against the rear tracks in the front ruts",
                 fontsize="medium")
    return fig


def _plot_turns(df: pd.DataFrame) -> Any:
    names = list(dict.fromkeys(df.vehicle))
    fig, axes = new_figure(len(names), 3, figsize=(14, 3.8 * len(names)))
    axes = np.atleast_2d(axes)
    colours = soil_colours(df.soil)
    for row, vname in zip(axes, names, strict=True):
        block = df[(df.vehicle == vname) & df.converged.astype(bool)]
        _, power, scale = _units(vname)
        for (soil, ruts), b in block.groupby(["soil", "ruts"], sort=False):
            kw = {"color": colours[str(soil)], "ls": "-" if ruts == "follow" else "--"}
            sink = b[[f"sinkage_{k}_m" for k in ("11", "12", "21", "22")]].max(axis=1)
            row[0].plot(b.alpha_rad, scale * b.power_W, **kw)
            row[1].plot(b.alpha_rad, scale * b.compaction_power_W, **kw)
            row[2].plot(b.alpha_rad, 1e3 * sink, **kw)
        row[0].set_ylabel(f"sprocket power / {power}")
        row[1].set_ylabel(f"compaction power / {power}")
        row[2].set_ylabel("largest track sinkage / mm")
        for ax, what in zip(row, ("sprocket power", "compaction power", "sinkage"), strict=True):
            ax.set_title(f"{vname}: {what}", fontsize="medium")
            ax.set_xlabel(r"articulation angle $\alpha$ / rad")
            ax.grid(True, lw=0.3)
    soil_key(axes[0][2], colours, _rut_styles(), "soil; ruts")
    fig.suptitle(f"steady turns at {SPEED:g} m/s, equal belt speeds", fontsize="medium")
    return fig


def _plot_skid(df: pd.DataFrame) -> Any:
    names = list(dict.fromkeys(df.vehicle))
    fig, axes = new_figure(1, len(names), figsize=(5.6 * len(names) + 1.6, 4.2))
    axes = np.atleast_1d(axes)
    colours = soil_colours(df.soil)
    for ax, vname in zip(axes, names, strict=True):
        block = df[(df.vehicle == vname) & df.converged_articulated & df.converged_skid]
        _, power, scale = _units(vname)
        for soil, b in block.groupby("soil", sort=False):
            c = colours[str(soil)]
            ax.plot(b.R1_m, scale * b.power_skid_W, "o-", ms=3, color=c)
            ax.plot(b.R1_m, scale * b.power_articulated_W, "-", lw=1, color=c)
        ax.set_ylabel(f"sprocket power / {power}")
        ax.set_xlabel("front-CG turning radius $R_1$ / m")
        ax.set_title(vname, fontsize="medium")
        plain_log_axis(ax, "x")
        plain_log_axis(ax, "y")  # skid steering needs several times the power: a ratio reads as a distance
        ax.grid(True, lw=0.3)
    soil_key(axes[-1], colours, [("skid steering", {"ls": "-", "marker": "o", "ms": 3}),
                                 ("articulated", {"ls": "-", "lw": 1})], "soil; steering")
    fig.suptitle(f"articulated against skid steering at {SPEED:g} m/s on the same soil, ruts followed",
                 fontsize="medium")
    return fig


# ------------------------------------------------------------------------------------------ numbers
def _at(df: pd.DataFrame, col: str, x: float) -> pd.Series:
    """The row of ``df`` whose ``col`` is the grid point ``x`` (an error if ``x`` is not on the grid)."""
    hit = df[np.isclose(df[col].to_numpy(dtype=float), x, rtol=0, atol=1e-9)]
    if len(hit) != 1:
        raise ConfigError(f"{col} = {x:g}: not a point of the grid ({len(hit)} rows)")
    return hit.iloc[0]


def us_snow_summary(data: dict[str, pd.DataFrame], soil: str = "snow-us") -> dict[str, dict[str, float]]:
    """Fresh against followed ruts on ``soil`` per vehicle: the numbers SNOW.md and the docs state.

    Parameters
    ----------
    data : dict of str to pandas.DataFrame
        The tables of `snow_data` (or read back from the CSV files of `reproduce_snow`).
    soil : str, optional
        A soil of the tables (default ``"snow-us"``).

    Returns
    -------
    dict of str to dict of str to float
        Per vehicle name: ``dp`` the drawbar pull at `SPOT_SLIP` (N), ``compaction`` and ``compaction_rear``
        the compaction resistance of the four tracks and of the rear unit's two at static loads (N),
        ``sinkage_front`` and ``sinkage_rear`` (m), ``turn_power`` and ``turn_compaction_power`` the sprocket
        and compaction power of the steady turn at `SPOT_ALPHA` (W, NaN without a steady state) and
        ``turn_R1`` its front-CG radius (m), each with the suffix ``_fresh`` or ``_follow``; ``weight`` (N).
    """
    out: dict[str, dict[str, float]] = {}
    db, tu = data["drawbar"], data["turns"]
    for vname in dict.fromkeys(db.vehicle):
        d: dict[str, float] = {}
        for ruts in RUTS:
            r = _at(db[(db.vehicle == vname) & (db.soil == soil) & (db.ruts == ruts)], "slip", SPOT_SLIP)
            d[f"dp_{ruts}"] = float(r.drawbar_pull_N)
            d[f"compaction_{ruts}"] = float(r.compaction_resistance_N)
            d[f"compaction_rear_{ruts}"] = float(r.compaction_resistance_rear_N)
            d[f"sinkage_front_{ruts}"] = float(r.sinkage_front_m)
            d[f"sinkage_rear_{ruts}"] = float(r.sinkage_rear_m)
            d["weight"] = float(r.weight_N)
            t = _at(tu[(tu.vehicle == vname) & (tu.soil == soil) & (tu.ruts == ruts)], "alpha_rad", SPOT_ALPHA)
            d[f"turn_power_{ruts}"] = float(t.power_W) if bool(t.converged) else float("nan")
            d[f"turn_compaction_power_{ruts}"] = float(t.compaction_power_W) if bool(t.converged) else float("nan")
            d[f"turn_R1_{ruts}"] = float(t.R1_m)
        out[str(vname)] = d
    return out


def _g4(x: float) -> str:
    """Four significant digits, never in exponent form (0.1586, 64.03, 1212, 19513)."""
    return f"{x:.0f}" if abs(x) >= 1e3 else f"{float(f'{x:.4g}'):g}"


def _drawbar_table(db: pd.DataFrame) -> str:
    lines = [f"| vehicle | soil | DP at i = {SPOT_SLIP:g}, fresh / followed | sinkage front / rear | "
             "compaction front | compaction rear, fresh / followed | "
             "compaction resistance / weight, fresh / followed |",
             "|---|---|---|---|---|---|---|"]
    for (vname, soil), b in db.groupby(["vehicle", "soil"], sort=False):
        fr = _at(b[b.ruts == "fresh"], "slip", SPOT_SLIP)
        fo = _at(b[b.ruts == "follow"], "slip", SPOT_SLIP)
        lines.append(f"| {vname} | {soil} | {fr.drawbar_pull_N:.0f} / {fo.drawbar_pull_N:.0f} N | "
                     f"{1e3 * fr.sinkage_front_m:.1f} / {1e3 * fr.sinkage_rear_m:.1f} mm | "
                     f"{_g4(fr.compaction_resistance_front_N)} N | {_g4(fr.compaction_resistance_rear_N)} / "
                     f"{_g4(fo.compaction_resistance_rear_N)} N | {fr.compaction_resistance_N / fr.weight_N:.4f} / "
                     f"{fo.compaction_resistance_N / fo.weight_N:.4f} |")
    return "\n".join(lines) + "\n"


def _turns_table(tu: pd.DataFrame) -> str:
    lines = [f"| vehicle | soil | R1 at alpha = {SPOT_ALPHA:g} rad | sprocket power, fresh / followed | "
             "compaction power, fresh / followed | largest slip, fresh / followed |", "|---|---|---|---|---|---|"]
    for (vname, soil), b in tu.groupby(["vehicle", "soil"], sort=False):
        rows = [_at(b[b.ruts == r], "alpha_rad", SPOT_ALPHA) for r in RUTS]
        if not all(bool(r.converged) for r in rows):
            why = ", ".join(str(r.reason) for r in rows)
            lines.append(f"| {vname} | {soil} | no steady state: {why} | | | |")
            continue
        fr, fo = rows
        lines.append(f"| {vname} | {soil} | {fr.R1_m:.2f} / {fo.R1_m:.2f} m | "
                     f"{_g4(fr.power_W)} / {_g4(fo.power_W)} W | "
                     f"{_g4(fr.compaction_power_W)} / {_g4(fo.compaction_power_W)} W | "
                     f"{fr.max_abs_slip:.3f} / {fo.max_abs_slip:.3f} |")
    return "\n".join(lines) + "\n"


def _skid_table(sk: pd.DataFrame) -> str:
    lines = [f"| vehicle | soil | R1 at alpha = {SPOT_ALPHA:g} rad | sprocket power, articulated / skid | ratio | "
             "skid needs more power in |", "|---|---|---|---|---|---|"]
    for (vname, soil), b in sk.groupby(["vehicle", "soil"], sort=False):
        ok = b[b.converged_articulated & b.converged_skid]
        more = f"{int((ok.power_skid_W > ok.power_articulated_W).sum())} of {len(ok)} radii"
        r = _at(b, "alpha_rad", SPOT_ALPHA)
        if not (r.converged_articulated and r.converged_skid):
            lines.append(f"| {vname} | {soil} | no steady state both ways | | | {more} |")
            continue
        lines.append(f"| {vname} | {soil} | {r.R1_m:.2f} m | {_g4(r.power_articulated_W)} / {_g4(r.power_skid_W)} W | "
                     f"{r.power_ratio_skid_over_articulated:.2f} | {more} |")
    return "\n".join(lines) + "\n"


def report_tables(data: dict[str, pd.DataFrame]) -> dict[str, str]:
    """The Markdown tables of SNOW.md (spot values at `SPOT_SLIP` and `SPOT_ALPHA`): drawbar, turns and skid."""
    return {"drawbar": _drawbar_table(data["drawbar"]), "turns": _turns_table(data["turns"]),
            "skid": _skid_table(data["skid"])}


def _failures(data: dict[str, pd.DataFrame]) -> str:
    tu, sk = data["turns"], data["skid"]
    bad = [f"{r.vehicle} on {r.soil} ({r.ruts}) at alpha {r.alpha_rad:g} rad: {r.reason}"
           for _, r in tu[~tu.converged.astype(bool)].iterrows()]
    bad += [f"{r.vehicle} on {r.soil} at alpha {r.alpha_rad:g} rad, skid steering" for _, r in
            sk[sk.converged_articulated & ~sk.converged_skid].iterrows()]
    return ("Turns without a steady state (left out of the figures): " + "; ".join(bad) + ".") if bad else \
        "Every turn of the grids has a steady state (the solver's residual test; none is left out)."


def _notes(db: pd.DataFrame) -> str:
    notes = sorted({(str(r.vehicle), n) for _, r in db.iterrows() if isinstance(r.note, str)
                    for n in r.note.split(NOTE_SEPARATOR) if n})
    return "\n".join(f"- {v}: {n}" for v, n in notes) + "\n" if notes else "None.\n"


def _us_paragraph(s: dict[str, dict[str, float]]) -> str:
    parts = []
    for vname, d in s.items():
        gain = d["dp_follow"] - d["dp_fresh"]
        pct = {r: 100 * d[f"compaction_{r}"] / d["weight"] for r in RUTS}
        parts.append(
            f"- `{vname}`: drawbar pull at slip {SPOT_SLIP:g} {d['dp_fresh']:.1f} N on fresh snow, "
            f"{d['dp_follow']:.1f} N with the rear tracks in the front ruts (+{gain:.1f} N, "
            f"+{100 * gain / d['dp_fresh']:.1f} %); compaction (motion) resistance of the four tracks "
            f"{d['compaction_fresh']:.1f} N against {d['compaction_follow']:.1f} N ({pct['fresh']:.2f} % and "
            f"{pct['follow']:.2f} % of the weight), the rear unit's part {d['compaction_rear_fresh']:.1f} N against "
            f"{d['compaction_rear_follow']:.1f} N; sprocket power in the steady turn at alpha {SPOT_ALPHA:g} rad and "
            f"{SPEED:g} m/s (R1 {d['turn_R1_fresh']:.2f} m and {d['turn_R1_follow']:.2f} m) "
            f"{d['turn_power_fresh']:.1f} W against {d['turn_power_follow']:.1f} W.")
    return "\n".join(parts) + "\n"


def _pressure_kpa(v: Vehicle) -> float:
    """Mean ground pressure of a front track at its static load, kPa."""
    return v.m1 * STANDARD_GRAVITY / (2e3 * v.front.track_width * v.front.contact_length)


def snow_markdown(data: dict[str, pd.DataFrame], written: Sequence[str]) -> str:
    """The text of SNOW.md."""
    db = data["drawbar"]
    tables = report_tables(data)
    vehicles = "\n".join(
        f"- `{n}`: {v.m1 + v.m2:.0f} kg, track width {v.front.track_width:g} m, contact {v.front.contact_length:g} m, "
        f"mean ground pressure {_pressure_kpa(v):.1f} kPa "
        f"(front track). Source: {v.source}." for n, v in _vehicles(list(dict.fromkeys(db.vehicle))))
    return f"""# atvsim on snow: two vehicles on snows and sands, fresh soil against followed ruts

Files written: {', '.join(written)}.

Model (docs "Terramechanics" and "The vehicle on snow"): Janosi-Hanamoto shear over each track's contact
against the belt's sliding, Bekker compaction resistance linearised about the static track load, soil memory
with the rigid unloading-reloading line (`k_u = inf` for every shipped soil); "fresh": every track on fresh
soil; "followed": the rear tracks reload the front tracks' ruts (covered as the motion sets it). Bulldozing off.

## Vehicles

{vehicles}

## Soils

{soil_table(list(dict.fromkeys(db.soil)))}
## Straight running (drawbar.csv/.png)

All four tracks at one slip, static loads, slips {SLIPS[0]:g} to {SLIPS[-1]:g} every 0.01. Sinkages at static load
(Bekker, mean pressure); the compaction resistance does not depend on the slip.

{tables["drawbar"]}
## Steady turns (turns.csv/.png)

Equal belt speeds (a rigid drive line), front CG at {SPEED:g} m/s, alpha from 0.1 rad every 0.05 rad to
{', '.join(f'{a:g} rad ({n})' for n, a in ALPHA_MAX.items())}.

{tables["turns"]}
## Articulated against skid steering (skid.csv/.png)

The same vehicle with the joint locked straight, skid-steered onto the articulated turn's front-CG radius at
the same speed, on the same soil with the ruts followed.

{tables["skid"]}
{_failures(data)}

## Fresh against followed ruts on U.S. snow

{_us_paragraph(us_snow_summary(data))}
## Warnings of the drawbar curves

{_notes(db)}
## What the model leaves out

- Bulldozing is off: Bekker's passive-failure formula overpredicts it on snow, which compacts ahead of a wide
  track (docs "Terramechanics", bulldozing); with it on, the paper vehicle stops on U.S. snow.
- The reloading line is rigid (`k_u = inf`, no measured value for these soils): a followed rut adds no
  sinkage below the pressure it has carried; an elastic line would give a part of the saving back.
- No rut history (the rear track's cover comes from the current motion), no snow densification by the
  passage, no track-side shear, no grouser effect; the shear state is quasi-steady.
- The paper vehicle sinks deeper than its 0.10 m track width in both snows: outside the Bekker plate law's
  range (the warnings above).
"""


# ------------------------------------------------------------------------------------------ entry point
#: The outputs, in order: (name, data function, plot function).
OUTPUTS = (("drawbar", drawbar_data, _plot_drawbar), ("turns", turns_data, _plot_turns),
           ("skid", skid_data, _plot_skid))
#: The report's file name.
REPORT = "SNOW.md"


def snow_files(out_dir: str | os.PathLike[str]) -> list[Path]:
    """The files `reproduce_snow` writes into ``out_dir``."""
    out = Path(out_dir)
    return [out / f"{n}.{ext}" for n, _, _ in OUTPUTS for ext in ("csv", "png")] + [out / REPORT]


def reproduce_snow(out_dir: str | os.PathLike[str], *, force: bool = True, resume: bool = False) -> list[Path]:
    """Write the snow case's CSV and PNG files and its SNOW.md into ``out_dir``.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created if missing).
    force : bool, optional
        Overwrite existing files (default True); with False an existing file is refused before
        anything is written.
    resume : bool, optional
        Finish an interrupted run into ``out_dir``: an output whose CSV and PNG are both there is kept
        and its CSV read back for SNOW.md.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"out = {str(out)!r}: exists and is not a directory")
    done = {n for n, _, _ in OUTPUTS if resume and (out / f"{n}.csv").is_file() and (out / f"{n}.png").is_file()}
    force = force or resume
    if not force:
        for t in snow_files(out):
            check_writable(t, force=False)
    out.mkdir(parents=True, exist_ok=True)
    data: dict[str, pd.DataFrame] = {}
    written: list[Path] = []
    for name, data_fn, plot_fn in OUTPUTS:
        if name in done:
            data[name] = pd.read_csv(out / f"{name}.csv")
            continue
        df = data_fn(None, None)
        data[name] = df
        write_text_atomic(out / f"{name}.csv", df.to_csv(index=False, float_format="%.10g"), force=force)
        save_png(plot_fn(df), out / f"{name}.png", dpi=150, force=force)
        written += [out / f"{name}.csv", out / f"{name}.png"]
    text = snow_markdown(data, [p.name for p in snow_files(out)[:-1]])
    write_text_atomic(out / REPORT, text, force=force)
    written.append(out / REPORT)
    return written
