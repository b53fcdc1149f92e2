"""``atvsim maneuver``: run a standard manoeuvre and write its result table, runs and figure."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from ..errors import ConfigError


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    from ..analysis.maneuvers import MANEUVERS

    mp = sub.add_parser("maneuver", help="run a standard manoeuvre (steady circle, lane change, side slope, grade)",
                        description="Run a standard manoeuvre on the hydraulic steering: " + ", ".join(MANEUVERS)
                        + " (or a manoeuvre TOML file). Writes NAME.csv (the result table), NAME-run.csv (the "
                        "representative run), NAME-trials.csv (a search's runs) and NAME.png into --out. "
                        "See docs/maneuvers.md.")
    mp.add_argument("name", help="manoeuvre: " + ", ".join(MANEUVERS) + ", or a TOML file")
    mp.add_argument("--vehicle", default="bv206-class", help="vehicle preset or TOML file (default bv206-class)")
    mp.add_argument("--terrain", default="firm", help="terrain preset or TOML file (default firm)")
    mp.add_argument("--steering", help="steering hardware: a preset of presets/steering or a TOML file "
                    "(default: the vehicle's)")
    mp.add_argument("--speed", type=float, help="test speed, m/s (default: the vehicle's)")
    mp.add_argument("--grade", type=float, default=0.0, help="grade felt at the start heading, rad "
                    "(steady circle and lane change)")
    mp.add_argument("--cross", type=float, default=0.0, help="cross slope felt at the start heading, rad (> 0: "
                    "the ground falls to the right; steady circle and lane change)")
    mp.add_argument("--out", required=True, help="output directory")
    mp.add_argument("--force", action="store_true", help="overwrite existing outputs")
    mp.set_defaults(func=cmd_maneuver)


def cmd_maneuver(args: argparse.Namespace) -> int:
    from ..analysis.maneuvers import load_maneuver, run_maneuver
    from ..io import check_writable, write_text_atomic
    from ..model.slope import Slope
    from ..model.terrain import load_terrain
    from ..model.vehicle import load_vehicle

    spec = load_maneuver(args.name)
    kind = spec["kind"]
    stem = Path(str(args.name)).stem
    veh = load_vehicle(args.vehicle)
    ter = load_terrain(args.terrain)
    for flag in ("grade", "cross", "speed"):
        val = getattr(args, flag)
        if val is not None and not math.isfinite(val):
            raise ConfigError(f"--{flag} {val!r}: must be finite")
    slope = None
    if args.grade or args.cross:
        if kind in ("side-slope", "grade-climb"):
            raise ConfigError(f"--grade/--cross: the {kind} manoeuvre searches the slope itself; give none")
        slope = Slope.from_grade_cross(grade=args.grade, cross=args.cross)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {str(out)!r}: exists and is not a directory")
    names = {k: out / f"{stem}{k}" for k in (".csv", "-run.csv", "-trials.csv", ".png")}
    for p in names.values():
        check_writable(p, force=args.force)
    res = run_maneuver(args.name, veh, ter, slope=slope, steering=args.steering, speed=args.speed)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(names[".csv"], res.table_csv(), force=args.force)
    if res.run is not None:
        res.run.to_csv(names["-run.csv"], force=args.force)
    if res.trials:
        write_text_atomic(names["-trials.csv"], res.trials_csv(), force=args.force)
    _figure(res, veh, names[".png"], args.force)
    for metric, value, unit, note in res.rows:
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        extra = f" ({note})" if metric == "steady" and value is not True else ""
        print(f"{metric}: {shown} {unit}".rstrip() + extra, file=sys.stderr)
    print(f"wrote {', '.join(str(p) for p in names.values() if p.exists())}", file=sys.stderr)
    return 0


def _figure(res: Any, veh: Any, path: Path, force: bool) -> None:
    from ..plot import save_png

    plot = {"steady-circle": _circle_figure, "double-lane-change": _lane_change_figure}.get(res.name, _search_figure)
    save_png(plot(res), path, dpi=120, force=force)


def _figure_of(mosaic: Any, figsize: tuple[float, float]) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplot_mosaic(mosaic)


def _time_panels(axes: Any, run: Any, names: Any, settle: float | None = None) -> None:
    """One quantity per panel against time (its own unit), the recorded part shaded."""
    import numpy as np

    for key, (col, scale, label) in names.items():
        ax = axes[key]
        y = np.asarray(run[col], dtype=float) * scale
        ax.plot(run.time, y, color="C0")
        lo, hi = float(np.nanmin(y)), float(np.nanmax(y))
        if hi - lo <= 1e-9 * max(1.0, abs(lo), abs(hi)):  # constant to rounding: a readable range around it
            pad = max(0.05 * abs(0.5 * (lo + hi)), 0.01)
            ax.set_ylim(0.5 * (lo + hi) - pad, 0.5 * (lo + hi) + pad)
        ax.set_ylabel(label)
        ax.set_xlabel("t / s")
        ax.ticklabel_format(axis="y", useOffset=False)  # a constant trace: plain ticks, no "1e-13 + 0.0545"
        ax.grid(True, lw=0.3)
        if settle is not None:
            ax.axvspan(settle, float(run.time[-1]), color="0.92", zorder=0)


def _circle_figure(res: Any) -> Any:
    import numpy as np
    from matplotlib.patches import Patch

    from ..plot import legend_outside

    run = res.run
    fig, axes = _figure_of([["path", "alpha"], ["path", "v"], ["path", "M"]], (12, 6.5))
    ax = axes["path"]
    ax.plot(run["x1"], run["y1"], label="front CG")
    ax.plot(run["x2"], run["y2"], "--", label="rear CG")
    cx, cy = res.extra["centre"]
    th = np.linspace(0, 2 * np.pi, 361)
    for d, lab, ls in ((res.extra["d_t"], "track-to-track", "-."), (res.extra["d_w"], "wall-to-wall", ":")):
        ax.plot(cx + 0.5 * d * np.cos(th), cy + 0.5 * d * np.sin(th), ls, label=f"{lab} diameter {d:.2f} m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    ax.grid(True, lw=0.3)
    ax.set_title("steady circle at the articulation limit", fontsize="medium")
    settle = res.extra.get("settle")
    _time_panels(axes, run, {"alpha": ("alpha", 1.0, r"articulation $\alpha$ / rad"),
                             "v": ("v1x", 1.0, "front speed $v_{1x}$ / (m/s)"),
                             "M": ("M", 1e-3, "steer moment M / (kN m)")}, settle)
    handles = ax.get_legend_handles_labels()[0]
    if settle is not None:
        handles.append(Patch(color="0.92", label=f"recorded (t > {settle:g} s)"))
    legend_outside(ax, handles, below=True, ncol=2, bbox_to_anchor=(0.5, -0.1))
    return fig


def _lane_change_figure(res: Any) -> Any:
    from ..plot import legend_outside

    run = res.run
    fig, axes = _figure_of([["path"], ["err"], ["alpha"], ["p"]], (11, 11))
    geo = res.extra["geo"]
    ax = axes["path"]
    e = geo["edges"]
    for k, (lo, hi) in geo["lanes"].items():
        for yb in (lo, hi):
            ax.plot([e[k], e[k + 1]], [yb, yb], "o-", color="tab:orange", ms=3,
                    label="lane edges (cones)" if k == 0 and yb == lo else None)
    body = res.extra["body"]
    for j in range(0, body.shape[0], max(1, body.shape[0] // 60)):
        for u in range(2):
            corners = body[j, 4 * u:4 * u + 4][[0, 1, 3, 2, 0]]
            ax.plot(corners[:, 0], corners[:, 1], color="0.7", lw=0.5, label="unit outlines" if j == 0 and u == 0 else None)
    ax.plot(res.extra["path"].x, res.extra["path"].y, "k:", lw=0.8, label="reference path")
    ax.plot(run["x1"], run["y1"], label="front CG")
    ax.plot(run["x2"], run["y2"], "--", color="C2", label="rear CG")
    ax.set_ylabel("y / m")
    ax.set_title(f"ISO 3888-2 double lane change at {res.value('speed'):g} m/s: "
                 f"{'passed' if res.value('passed') else 'cone hit'}", fontsize="medium")
    legend_outside(ax)
    axes["err"].plot(run["x1"], run["cross_track"], color="C0")
    axes["err"].set_ylabel("cross-track error / m")
    axes["alpha"].plot(run["x1"], run["alpha"], label=r"$\alpha$ (run)")
    axes["alpha"].plot(run["x1"], run["alpha_ref"], "--", label=r"$\alpha_\mathrm{ref}$ (pure pursuit)")
    axes["alpha"].set_ylabel(r"articulation $\alpha$ / rad")
    legend_outside(axes["alpha"])
    axes["p"].plot(run["x1"], run["p1"] / 1e6, label="$p_1$ (left axis)")
    axes["p"].plot(run["x1"], run["p2"] / 1e6, label="$p_2$ (left axis)")
    axes["p"].set_ylabel("cylinder pressure / MPa")
    twin = axes["p"].twinx()
    twin.plot(run["x1"], run["M"] / 1e3, color="C3", lw=0.8, label="M (right axis)")
    twin.set_ylabel("steer moment M / (kN m)", color="C3")
    legend_outside(axes["p"], axes["p"].get_lines() + twin.get_lines(), bbox_to_anchor=(1.12, 1.0))
    for a in axes.values():
        a.set_xlim(-10, e[-1] + 10)
        a.set_xlabel("front-CG position $x_1$ / m" if a is not ax else "x / m")
        a.grid(True, lw=0.3)
    return fig


def _search_figure(res: Any) -> Any:
    import numpy as np

    from ..plot import legend_outside

    run = res.run
    panels = [("margin", "load_margin", 1.0, "load margin / 1"), ("v", "v1x", 1.0, "front speed $v_{1x}$ / (m/s)")]
    if run is not None and "cross_track" in run.output_labels:
        panels.append(("ct", "cross_track", 1.0, "cross-track error / m"))
    fig, axes = _figure_of([["search", key] for key, *_ in panels], (12, 2.2 * len(panels) + 1.2))
    key = "cross_slope_rad" if res.name == "side-slope" else "grade_rad"
    tr = sorted(res.trials, key=lambda r: r[key])
    xs = np.array([r[key] for r in tr])
    ok = np.array([r["held"] for r in tr], dtype=bool)
    crit = "largest_drift_m" if res.name == "side-slope" else "min_load_margin"
    ys = np.array([r[crit] for r in tr])
    ax = axes["search"]
    ax.plot(xs[ok], ys[ok], "go", label="held")
    ax.plot(xs[~ok], ys[~ok], "rx", label="not held")
    ax.set_xlabel(("cross slope" if res.name == "side-slope" else "grade") + " / rad")
    ax.set_ylabel("largest drift / m" if res.name == "side-slope" else "least load margin / 1")
    best = res.rows[0][1]
    ax.axvline(best, color="g", lw=0.8, label=f"largest held {best:.4f} rad")
    styles = iter([":", "--", "-.", (0, (1, 3)), (0, (5, 2, 1, 2))])
    for m, val, _, _ in res.rows:
        if m.startswith("closed_form") and isinstance(val, float) and math.isfinite(val):
            name = m.replace("closed_form_", "").replace("_", " ")
            ax.axvline(val, ls=next(styles, ":"), color="0.35", lw=1.0, label=f"closed form, {name}: {val:.4f} rad")
    ax.grid(True, lw=0.3)
    ax.set_title(f"{res.name}: largest {best:.4f} rad ({100 * math.tan(best):.1f} %)", fontsize="medium")
    legend_outside(ax, below=True, ncol=2, bbox_to_anchor=(0.5, -0.12))
    if run is not None:
        _time_panels(axes, run, {k: (col, scale, lab) for k, col, scale, lab in panels})
        axes[panels[0][0]].set_title("the last run held", fontsize="medium")
    return fig
