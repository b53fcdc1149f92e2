"""The vehicle on soils: drawbar pull, steady turning, articulated vs skid steering, the Fig. 7 manoeuvre.

``reproduce_soils(out_dir)`` writes, for the seed paper's vehicle (or another) on shipped
soils (`SOILS`):

- ``drawbar.csv/.png``: drawbar pull, tractive efficiency and thrust against slip (the
  whole vehicle straight at a slip shared by the four tracks, static loads);
- ``steady.csv/.png``: steady turns at 1 m/s over alpha: R1 beside the no-slip radius,
  the largest track slip and the sprocket power, with equal belt speeds (a rigid drive
  line) and with equal sprocket torques (open differentials);
- ``skid.csv/.png``: articulated against skid steering (the joint locked straight, left
  and right belts at two speeds) at the same front-unit radius and speed: sprocket power,
  largest sprocket torque and mean track slip; the check of Watanabe and Kitano's claim;
- ``fig7_soil.csv/.png``: the seed paper's Fig. 7 manoeuvre on dry sand with the belt
  speeds as inputs: path beside the no-slip path, slips, sinkage, sprocket power;
- ``REPORT.md``: parameters and sources, spot values, the comparison in numbers;
- with ``snow=True`` (as `atvsim reproduce soils`): the snow case of `atvsim.paper.snow` in ``snow/``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.drawbar import drawbar_curve
from ..analysis.path import simulate_path
from ..analysis.steadybelt import kinematic_radii
from ..analysis.steady import skid_comparison, steady_sweep
from ..errors import ConfigError
from ..io import check_writable, write_text_atomic
from ..model.drives import TrackSpeedDrive
from ..model.steering import PrescribedSteer
from ..model.profiles import Ramp
from ..model.terrain import SoilGround
from ..model.vehicle import Vehicle, preset
from ..plot import legend_outside, new_figure, plain_log_axis, save_png
from ..model.assembly import Model
from ..sim.simulation import simulate
from .figures import parameter_rows
from .soilcommon import SPEED, soil_colours, soil_key, soil_table

__all__ = ["SOILS", "RULES", "reproduce_soils", "drawbar_data", "steady_data", "skid_data", "fig7_soil_data",
           "report_markdown", "WATANABE_KITANO"]

#: The soils of the study (shipped names).
SOILS = ("dry-sand", "lete-sand", "clayey-soil", "snow-us")
#: Belt rules of the articulated turns: a rigid drive line and open differentials.
RULES = ("equal", "equal-torque")
#: Articulation angles of the steady turns, rad.
ALPHAS = tuple(np.round(np.linspace(0.1, 0.8, 15), 4))
#: Belt speed of the Fig. 7 run on dry sand, m/s (all four belts).
FIG7_BELT_SPEED = 1.05
#: The claim checked (Watanabe and Kitano 1986, summary).
WATANABE_KITANO = (
    "K. Watanabe and M. Kitano, \"Study on steerability of articulated tracked vehicles - Part 1. Theoretical "
    "and experimental analysis\", Journal of Terramechanics 23(2), 69-83, 1986: from simulation and scale-model "
    "tests on level ground, \"steerability was significantly improved and required sprocket torques for steering "
    "and track slippage were considerably decreased in articulated tracked vehicles when compared with a single "
    "and coupled tracked vehicles\" (summary).")


def drawbar_data(vehicle: Vehicle, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Drawbar curves (`atvsim.analysis.drawbar.drawbar_curve`, slips 0.01-0.9) on each soil, long format."""
    frames = []
    for name in soils or SOILS:
        df = drawbar_curve(vehicle, name, np.linspace(0.01, 0.9, 90))
        df.insert(0, "soil", name)
        frames.append(df)
    return pd.concat(frames, ignore_index=True)


def steady_data(vehicle: Vehicle, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Steady turns at `SPEED` over `ALPHAS` on each soil with each rule of `RULES`, long format."""
    frames = []
    for name in soils or SOILS:
        for rule in RULES:
            df = steady_sweep(vehicle, SoilGround(soil=name), ALPHAS, [SPEED], rule=rule)
            df.insert(0, "rule", rule)
            df.insert(0, "soil", name)
            frames.append(df)
    return pd.concat(frames, ignore_index=True)


def skid_data(vehicle: Vehicle, soils: Sequence[str] | None = None) -> pd.DataFrame:
    """Articulated (each rule) vs skid steering at the same radius on each soil (`skid_comparison`)."""
    frames = []
    for name in soils or SOILS:
        for rule in RULES:
            df = skid_comparison(vehicle, SoilGround(soil=name), ALPHAS[::2], SPEED, rule=rule)
            df.insert(0, "rule", rule)
            df.insert(0, "soil", name)
            frames.append(df)
    return pd.concat(frames, ignore_index=True)


def fig7_soil_data(vehicle: Vehicle, t_end: float = 50.0, dt: float = 0.1) -> pd.DataFrame:
    """The Fig. 7 manoeuvre (alpha from pi/12 to pi/4 in 10 s) on dry sand, belts at `FIG7_BELT_SPEED`."""
    ramp = Ramp(start=math.pi / 12, stop=math.pi / 4, duration=10.0)
    model = Model(vehicle, SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(FIG7_BELT_SPEED),
                  PrescribedSteer(alpha=ramp))
    res = simulate(model, t_end, method="ros4", dt=dt, rtol=1e-7, atol=1e-9, x0={"v1x": SPEED})
    if res.status != "completed":
        raise ConfigError(f"fig7 on dry sand: the run did not complete ({res.message})")
    cols = ["t_s", "x1_m", "y1_m", "v1x_m_s", "R1_m", "alpha_rad"]
    tracks = ("1L", "1R", "2L", "2R")
    cols += [f"slip_{t}" for t in tracks] + [f"sinkage_{t}_m" for t in tracks] + [f"sprocket_power_{t}_W" for t in tracks]
    cols += ["sprocket_power_W", "sliding_power_W", "compaction_power_W"]
    df = res.to_pandas()[cols]
    kin = simulate_path(vehicle, ramp, SPEED, t_end, dt=dt).to_pandas()
    df = df.assign(x1_no_slip_m=kin["x1_m"].to_numpy()[: len(df)], y1_no_slip_m=kin["y1_m"].to_numpy()[: len(df)])
    return df


# ------------------------------------------------------------------------------------------ plots
def _plot_drawbar(df: pd.DataFrame, vehicle: Vehicle) -> Any:
    fig, axes = new_figure(1, 2, figsize=(11, 4.2))
    for name, block in df.groupby("soil", sort=False):
        axes[0].plot(block.slip, block.drawbar_pull_N, label=str(name))
        axes[1].plot(block.slip, block.tractive_efficiency, label=str(name))
    axes[0].set_ylabel("drawbar pull / N")
    axes[1].set_ylabel("tractive efficiency / 1")
    for ax in axes:
        ax.set_xlabel("slip $i = 1 - v/v_t$ / 1")
        ax.grid(True, lw=0.3)
    legend_outside(axes[1], title="soil")
    fig.suptitle(f"{vehicle.name}: drawbar pull vs slip, straight, static loads, uniform pressure",
                 fontsize="medium")
    return fig


def _plot_steady(df: pd.DataFrame, vehicle: Vehicle) -> Any:
    fig, axes = new_figure(1, 3, figsize=(14, 4.2))
    style = {"equal": "-", "equal-torque": "--"}
    colours = soil_colours(df.soil)
    for (name, rule), block in df.groupby(["soil", "rule"], sort=False):
        ok = block[block.converged.astype(bool)]
        kw: dict[str, Any] = {"ls": style[str(rule)], "color": colours[str(name)]}
        axes[0].plot(ok.alpha_rad, ok.R1_m, **kw)
        axes[1].plot(ok.alpha_rad, ok.max_abs_slip, **kw)
        axes[2].plot(ok.alpha_rad, ok.power_W, **kw)
    first = df[(df.soil == df.soil.iloc[0]) & (df.rule == df.rule.iloc[0])]
    axes[0].plot(first.alpha_rad, first.R1_kin_m, "k:", lw=1)
    axes[0].set_ylabel("front-CG radius $R_1$ / m")
    plain_log_axis(axes[0], "y")
    axes[1].set_ylabel("largest |track slip| / 1")
    axes[2].set_ylabel("sprocket power / W")
    for ax in axes:
        ax.set_xlabel(r"articulation angle $\alpha$ / rad")
        ax.grid(True, lw=0.3)
    soil_key(axes[2], colours, [("equal belt speeds", {"ls": "-"}), ("equal sprocket torques", {"ls": "--"}),
                                ("no slip ($R_1$)", {"ls": ":", "color": "k"})], "soil; belt rule")
    fig.suptitle(f"{vehicle.name}: steady turns at {SPEED:g} m/s on soils", fontsize="medium")
    return fig


def _plot_skid(df: pd.DataFrame, vehicle: Vehicle) -> Any:
    fig, axes = new_figure(1, 3, figsize=(14, 4.2))
    colours = soil_colours(df.soil)
    for (name, rule), block in df.groupby(["soil", "rule"], sort=False):
        ok = block[block.converged_articulated & block.converged_skid]
        c = colours[str(name)]
        if rule == RULES[0]:
            axes[0].plot(ok.R1_m, ok.power_skid_W, "o-", ms=3, color=c)
            axes[1].plot(ok.R1_m, ok.max_abs_torque_skid_Nm, "o-", ms=3, color=c)
            axes[2].plot(ok.R1_m, ok.mean_abs_slip_skid, "o-", ms=3, color=c)
        ls = "-" if rule == "equal" else "--"
        axes[0].plot(ok.R1_m, ok.power_articulated_W, ls, color=c, lw=1)
        axes[1].plot(ok.R1_m, ok.max_abs_torque_articulated_Nm, ls, color=c, lw=1)
        axes[2].plot(ok.R1_m, ok.mean_abs_slip_articulated, ls, color=c, lw=1)
    axes[0].set_ylabel("sprocket power / W")
    axes[1].set_ylabel("largest |sprocket torque| / (N m)")
    axes[2].set_ylabel("mean |track slip| / 1")
    for ax in axes:
        ax.set_xlabel("front-CG turning radius $R_1$ / m")
        plain_log_axis(ax, "x")
        ax.grid(True, lw=0.3)
    soil_key(axes[2], colours, [("skid steering", {"ls": "-", "marker": "o", "ms": 3}),
                                ("articulated, equal belt speeds", {"ls": "-", "lw": 1}),
                                ("articulated, equal torques", {"ls": "--", "lw": 1})], "soil; steering")
    fig.suptitle(f"{vehicle.name}: articulated vs skid steering at {SPEED:g} m/s, same front-CG radius",
                 fontsize="medium")
    return fig


def _plot_fig7(df: pd.DataFrame, vehicle: Vehicle) -> Any:
    fig, axes = new_figure(2, 2, figsize=(12, 8))
    ax = axes[0][0]
    # the no-slip path closes on one circle lap after lap: a thin solid line (a dotted one fills in to solid)
    ax.plot(df.x1_no_slip_m, df.y1_no_slip_m, color="0.45", lw=0.8, label="no slip (Fig. 7)")
    ax.plot(df.x1_m, df.y1_m, color="C0", label="dry sand")
    ax.plot([df.x1_m.iloc[0]], [df.y1_m.iloc[0]], "ko", ms=4, label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("$x_1$ / m")
    ax.set_ylabel("$y_1$ / m")
    ax.set_title("(a) front-CG path", fontsize="medium")
    legend_outside(ax)
    names = {"1L": "front left", "1R": "front right", "2L": "rear left", "2R": "rear right"}
    for t, lab in names.items():
        axes[0][1].plot(df.t_s, df[f"slip_{t}"], label=lab)
        axes[1][0].plot(df.t_s, 1e3 * df[f"sinkage_{t}_m"], label=lab)
    axes[0][1].set_ylabel("track slip / 1")
    axes[0][1].set_title("(b) track slips", fontsize="medium")
    axes[1][0].set_ylabel("sinkage / mm")
    axes[1][0].set_title("(c) track sinkage", fontsize="medium")
    legend_outside(axes[0][1], title="track")
    legend_outside(axes[1][0], title="track")
    for col, lab in (("sprocket_power_W", "sprocket"), ("sliding_power_W", "sliding"),
                     ("compaction_power_W", "compaction")):
        axes[1][1].plot(df.t_s, df[col], label=lab)
    axes[1][1].set_ylabel("power / W")
    axes[1][1].set_title("(d) power", fontsize="medium")
    legend_outside(axes[1][1])
    for a in (axes[0][1], axes[1][0], axes[1][1]):
        a.set_xlabel("t / s")
    for row in axes:
        for a in row:
            a.grid(True, lw=0.3)
    fig.suptitle(f"{vehicle.name}: Fig. 7 manoeuvre on dry sand, all belts at {FIG7_BELT_SPEED:g} m/s",
                 fontsize="medium")
    return fig


# ------------------------------------------------------------------------------------------ report
def _vehicle_table(vehicle: Vehicle) -> str:
    return "| symbol | value | unit |\n|---|---|---|\n" + parameter_rows(vehicle) + "\n"


def _drawbar_spots(df: pd.DataFrame) -> str:
    lines = ["| soil | DP at i = 0.05 | 0.1 | 0.2 | 0.5 | eta at 0.1 | compaction resistance | sinkage |",
             "|---|---|---|---|---|---|---|---|"]
    for name, b in df.groupby("soil", sort=False):
        def at(i: float, col: str) -> float:
            return float(np.interp(i, b.slip, b[col]))
        lines.append(f"| {name} | {at(0.05, 'drawbar_pull_N'):.0f} N | {at(0.1, 'drawbar_pull_N'):.0f} N | "
                     f"{at(0.2, 'drawbar_pull_N'):.0f} N | {at(0.5, 'drawbar_pull_N'):.0f} N | "
                     f"{at(0.1, 'tractive_efficiency'):.2f} | {b.compaction_resistance_N.iloc[0]:.1f} N | "
                     f"{1e3 * b.sinkage_front_m.iloc[0]:.1f} mm |")
    return "\n".join(lines) + "\n"


def _steady_spots(df: pd.DataFrame) -> str:
    lines = ["| soil | rule | alpha (rad) | R1 (m) | R1 no slip (m) | slips 11 / 12 / 21 / 22 | sprocket torques (N m) | "
             "sprocket power (W) | steer moment (N m) |", "|---|---|---|---|---|---|---|---|---|"]
    for (name, rule), b in df.groupby(["soil", "rule"], sort=False):
        for a in (0.3, 0.8):
            r = b.iloc[int(np.argmin(np.abs(b.alpha_rad - a)))]
            if not r.converged:
                lines.append(f"| {name} | {rule} | {r.alpha_rad:.2f} | no steady state: {r.reason} | | | | | |")
                continue
            slips = " / ".join(f"{r[f'slip_{k}']:.3f}" for k in ("11", "12", "21", "22"))
            tq = " / ".join(f"{r[f'sprocket_torque_{k}_Nm']:.2f}" for k in ("11", "12", "21", "22"))
            lines.append(f"| {name} | {rule} | {r.alpha_rad:.2f} | {r.R1_m:.3f} | {r.R1_kin_m:.3f} | {slips} | {tq} | "
                         f"{r.power_W:.1f} | {r.M_Nm:.2f} |")
    return "\n".join(lines) + "\n"


def _skid_check(df: pd.DataFrame) -> tuple[str, str]:
    lines = ["| soil | articulated rule | R1 (m) | sprocket power art. / skid (W) | largest torque art. / skid (N m) | "
             "mean slip art. / skid | largest slip art. / skid |", "|---|---|---|---|---|---|---|"]
    for (name, rule), b in df.groupby(["soil", "rule"], sort=False):
        ok = b[b.converged_articulated & b.converged_skid]
        for a in (0.3, 0.7):
            if ok.empty:
                continue
            r = ok.iloc[int(np.argmin(np.abs(ok.alpha_rad - a)))]
            lines.append(f"| {name} | {rule} | {r.R1_m:.2f} | {r.power_articulated_W:.1f} / {r.power_skid_W:.1f} | "
                         f"{r.max_abs_torque_articulated_Nm:.2f} / {r.max_abs_torque_skid_Nm:.2f} | "
                         f"{r.mean_abs_slip_articulated:.3f} / {r.mean_abs_slip_skid:.3f} | "
                         f"{r.max_abs_slip_articulated:.3f} / {r.max_abs_slip_skid:.3f} |")
    parts = []
    for rule, b in df.groupby("rule", sort=False):
        ok = b[b.converged_articulated & b.converged_skid]
        if ok.empty:
            parts.append(f"With {rule}: no turn was solved both ways.")
            continue
        tq = ok.max_abs_torque_skid_Nm / ok.max_abs_torque_articulated_Nm
        sl = ok.mean_abs_slip_skid / ok.mean_abs_slip_articulated
        pw = ok.power_skid_W / ok.power_articulated_W
        parts.append(
            f"Articulated with {rule}: {len(ok)} turns solved both ways on {ok.soil.nunique()} soils (R1 "
            f"{ok.R1_m.min():.1f} to {ok.R1_m.max():.1f} m); skid steering needs the larger largest sprocket torque "
            f"in {int((tq > 1).sum())}, the larger mean |slip| in {int((sl > 1).sum())} and the larger sprocket power "
            f"in {int((pw > 1).sum())} of them; ratios skid / articulated: largest torque {tq.min():.2g} to "
            f"{tq.max():.3g}, mean slip {sl.min():.2g} to {sl.max():.3g}, power {pw.min():.2g} to {pw.max():.3g}.")
    failed = b_fail = df[~(df.converged_articulated & df.converged_skid)]
    if len(failed):
        parts.append("Pairs without a steady state (left out): " + "; ".join(
            f"{r.soil} {r.rule} alpha {r.alpha_rad:g} (skid: {'solved' if r.converged_skid else 'none'})"
            for _, r in b_fail.iterrows()) + ".")
    return "\n".join(lines) + "\n", "\n\n".join(parts)


def report_markdown(vehicle: Vehicle, drawbar: pd.DataFrame, steady: pd.DataFrame, skid: pd.DataFrame,
                    fig7: pd.DataFrame, written: Sequence[str]) -> str:
    """The text of the soils REPORT.md."""
    table, summary = _skid_check(skid)
    last = fig7.iloc[-1]
    r_kin = kinematic_radii(vehicle, math.pi / 4)[0]
    return f"""# atvsim on soils: drawbar pull, steady turning, articulated vs skid steering

Vehicle: `{vehicle.name}`. Source: {vehicle.source}.
{vehicle.notes}

Files written: {', '.join(written)}.

Model (docs "Terramechanics"): each track's ground force is the Janosi-Hanamoto shear stress integrated
over its contact against the belt's sliding velocity (shear displacement in body axes, quasi-steady,
Gauss-Legendre order 12 per piece), with the normal load uniform along the track plus the lateral
load transfer, plus the Bekker compaction resistance linearised about the static track load, the rear
tracks reloading the front tracks' ruts where they overlap (soil memory, rigid reloading line). The
tracks are driven through their belts: belt speeds (rigid drive line, "equal"), or sprocket torques
("equal-torque": open differentials). Consistent Newton-Euler dynamics, level ground, {SPEED:g} m/s.

## Vehicle parameters

{_vehicle_table(vehicle)}
## Soils

Bekker and Mohr-Coulomb values from the table of terrain values in Wong, Theory of Ground Vehicles
(4th ed., 2008, ch. 2, Table 2.3); the shear deformation modulus K is in no such table.

{soil_table(sorted(set(drawbar.soil)))}
## Drawbar pull (drawbar.csv/.png)

The whole vehicle straight at one slip for all four tracks, static loads. Tractive efficiency
`DP v / (sum F v_t)`.

{_drawbar_spots(drawbar)}
## Steady turning (steady.csv/.png)

Rows at alpha = 0.3 and 0.8 rad; slips in the paper's naming (11 front inside, 12 front outside,
21 rear inside, 22 rear outside). With equal belt speeds the inside tracks drive and the outside
tracks brake (negative torque, circulating power); with equal torques every track drives and the
turn is close to the no-slip one.

{_steady_spots(steady)}
## Articulated vs skid steering (skid.csv/.png): the Watanabe-Kitano claim

{WATANABE_KITANO}

Here the skid-steered comparison vehicle is the same vehicle with the joint locked straight (their
"coupled" vehicle): its two left belts run at one speed and its two right belts at another, found
with v1y and the yaw rate so that the front CG runs steadily on the articulated turn's radius R1 at
the same speed. Powers are sprocket powers (a braking sprocket's power counts negative: ideal
regeneration).

{table}
{summary}

## The Fig. 7 manoeuvre on dry sand (fig7_soil.csv/.png)

Alpha from pi/12 to pi/4 in 10 s, then held; all four belts at {FIG7_BELT_SPEED:g} m/s. After 50 s the front CG
runs at {last.v1x_m_s:.3f} m/s on a circle of R1 = {last.R1_m:.3f} m (no slip, as in Fig. 7: {r_kin:.3f} m);
track slips at the end {', '.join(f"{last[f'slip_{t}']:.3f}" for t in ("1L", "1R", "2L", "2R"))}
(front left, front right, rear left, rear right), sinkage {1e3 * last['sinkage_1L_m']:.1f} to
{1e3 * last['sinkage_1R_m']:.1f} mm (front), sprocket power {last.sprocket_power_W:.1f} W, of which
{last.sliding_power_W:.1f} W are dissipated by the belts' sliding and {last.compaction_power_W:.1f} W by compaction.

## What the model leaves out

- No bulldozing at the track sides in a turn, no grouser effect; no record of the ruts' history (the rear tracks'
  overlap with the front ruts comes from the current motion).
- The shear state of the soil is quasi-steady (the current velocities held over each element's contact time).
- The compaction resistance is linearised about the static track load (error a (a - 1) e^2 / 2 of the two-track
  sum, a = (n+1)/n, e the lateral transfer ratio; it grows as e^2 and reaches several percent in the paper vehicle's
  tightest turns: the documentation's terramechanics page, "Affine in the load moments", gives it per soil).
- The track geometry (width, sprocket radius, rotary inertia) of the paper's vehicle is assumed: the paper gives none.
"""


# ------------------------------------------------------------------------------------------ entry point
#: The outputs, in order: (name, data function, plot function).
OUTPUTS = (("drawbar", drawbar_data, _plot_drawbar), ("steady", steady_data, _plot_steady),
           ("skid", skid_data, _plot_skid), ("fig7_soil", fig7_soil_data, _plot_fig7))


def reproduce_soils(out_dir: str | os.PathLike[str], *, vehicle: Vehicle | None = None,
                    force: bool = True, resume: bool = False, snow: bool = False) -> list[Path]:
    """Write the soil study's CSV and PNG files and its REPORT.md into ``out_dir``.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created if missing).
    vehicle : Vehicle, optional
        Default the preset ``paper-fig5`` (its track geometry is assumed: see its notes).
    force : bool, optional
        Overwrite existing files (default True); with False an existing file is refused before
        anything is written.
    resume : bool, optional
        Finish an interrupted study into ``out_dir`` (of the same request: the caller checks that): an
        output whose CSV and PNG are both there is kept and its CSV read back for REPORT.md.
    snow : bool, optional
        Also write the snow case (`atvsim.paper.snow.reproduce_snow`, both shipped vehicles whatever
        ``vehicle`` is) into ``out_dir/snow``; default False.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    veh = vehicle if vehicle is not None else preset("paper-fig5")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"out = {str(out)!r}: exists and is not a directory")
    targets = [out / f"{n}.{ext}" for n, _, _ in OUTPUTS for ext in ("csv", "png")] + [out / "REPORT.md"]
    if snow:
        from .snow import snow_files

        targets += snow_files(out / "snow")
    done = {n for n, _, _ in OUTPUTS if resume and (out / f"{n}.csv").is_file() and (out / f"{n}.png").is_file()}
    force = force or resume
    if not force:
        for t in targets:
            check_writable(t, force=False)
    out.mkdir(parents=True, exist_ok=True)
    data: dict[str, pd.DataFrame] = {}
    written: list[Path] = []
    for name, data_fn, plot_fn in OUTPUTS:
        if name in done:  # complete (atomic writes): read back for the report
            data[name] = pd.read_csv(out / f"{name}.csv")
            continue
        df = data_fn(veh)
        data[name] = df
        write_text_atomic(out / f"{name}.csv", df.to_csv(index=False, float_format="%.10g"), force=force)
        save_png(plot_fn(df, veh), out / f"{name}.png", dpi=150, force=force)
        written += [out / f"{name}.csv", out / f"{name}.png"]
    text = report_markdown(veh, data["drawbar"], data["steady"], data["skid"], data["fig7_soil"],
                           [f"{n}.{ext}" for n, _, _ in OUTPUTS for ext in ("csv", "png")])
    write_text_atomic(out / "REPORT.md", text, force=force)
    written.append(out / "REPORT.md")
    if snow:
        from .snow import reproduce_snow

        written += reproduce_snow(out / "snow", force=force, resume=resume)
    return written
