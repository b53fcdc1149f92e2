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
    import numpy as np

    from ..plot import new_figure, save_png

    run = res.run
    if res.name == "steady-circle":
        fig, axes = new_figure(1, 2, figsize=(11, 5))
        ax = axes[0]
        ax.plot(run["x1"], run["y1"], label="front CG")
        ax.plot(run["x2"], run["y2"], label="rear CG")
        cx, cy = res.extra["centre"]
        th = np.linspace(0, 2 * np.pi, 361)
        for d, lab, ls in ((res.extra["d_t"], "track-to-track", "--"), (res.extra["d_w"], "wall-to-wall", ":")):
            ax.plot(cx + 0.5 * d * np.cos(th), cy + 0.5 * d * np.sin(th), ls, label=f"{lab} {d:.2f} m")
        ax.set_aspect("equal")
        ax.set_xlabel("x, m")
        ax.set_ylabel("y, m")
        ax.legend(fontsize=8)
        ax.set_title("steady circle at the articulation limit")
        ax = axes[1]
        ax.plot(run.time, run["alpha"], label="alpha, rad")
        ax.plot(run.time, run["v1x"], label="v1x, m/s")
        ax2 = ax.twinx()
        ax2.plot(run.time, run["M"] / 1e3, "k--", lw=0.8, label="M, kN m")
        ax2.set_ylabel("steer moment, kN m")
        ax.set_xlabel("t, s")
        ax.legend(fontsize=8, loc="center right")
    elif res.name == "double-lane-change":
        fig, axes = new_figure(3, 1, figsize=(10, 9))
        geo = res.extra["geo"]
        ax = axes[0]
        e = geo["edges"]
        for k, (lo, hi) in geo["lanes"].items():
            for yb in (lo, hi):
                ax.plot([e[k], e[k + 1]], [yb, yb], "o-", color="tab:orange", ms=3)
        body = res.extra["body"]
        for j in range(0, body.shape[0], max(1, body.shape[0] // 60)):
            for u in range(2):
                c = body[j, 4 * u:4 * u + 4][[0, 1, 3, 2, 0]]
                ax.plot(c[:, 0], c[:, 1], color="0.7", lw=0.5)
        ax.plot(res.extra["path"].x, res.extra["path"].y, "k:", lw=0.8, label="reference")
        ax.plot(run["x1"], run["y1"], label="front CG")
        ax.plot(run["x2"], run["y2"], label="rear CG")
        for a in axes:
            a.set_xlim(-10, e[-1] + 10)
        ax.set_ylabel("y, m")
        ax.legend(fontsize=8)
        passed = res.value("passed")
        ax.set_title(f"ISO 3888-2 double lane change at {res.value('speed'):g} m/s: "
                     f"{'passed' if passed else 'cone hit'}")
        ax = axes[1]
        ax.plot(run["x1"], run["cross_track"], label="cross-track error, m")
        ax.plot(run["x1"], run["alpha"], label="alpha, rad")
        ax.plot(run["x1"], run["alpha_ref"], "--", label="alpha_ref, rad")
        ax.legend(fontsize=8)
        ax = axes[2]
        ax.plot(run["x1"], run["p1"] / 1e6, label="p1, MPa")
        ax.plot(run["x1"], run["p2"] / 1e6, label="p2, MPa")
        ax.plot(run["x1"], run["M"] / 1e3, label="M, kN m")
        ax.set_xlabel("x1, m")
        ax.legend(fontsize=8)
        for a in axes:
            a.grid(True, lw=0.3)
    else:
        fig, axes = new_figure(1, 2, figsize=(11, 4.5))
        key = "cross_slope_rad" if res.name == "side-slope" else "grade_rad"
        tr = sorted(res.trials, key=lambda r: r[key])
        xs = np.array([r[key] for r in tr])
        ok = np.array([r["held"] for r in tr])
        ax = axes[0]
        crit = "largest_drift_m" if res.name == "side-slope" else "min_load_margin"
        ys = np.array([r[crit] for r in tr])
        ax.plot(xs[ok], ys[ok], "go", label="held")
        ax.plot(xs[~ok], ys[~ok], "rx", label="not held")
        ax.set_xlabel(key.replace("_rad", ", rad"))
        ax.set_ylabel(crit.replace("_m", ", m").replace("min_load, margin", "smallest load margin"))
        for m, val, _, _ in res.rows:
            if m.startswith("closed_form") and isinstance(val, float) and math.isfinite(val):
                ax.axvline(val, ls=":", color="0.4")
                ax.text(val, ax.get_ylim()[1], m.replace("closed_form_", ""), rotation=90, va="top", fontsize=7)
        best = res.rows[0][1]
        ax.axvline(best, color="g", lw=0.8)
        ax.legend(fontsize=8)
        ax.set_title(f"{res.name}: largest {best:.4f} rad ({100 * math.tan(best):.1f} %)")
        ax = axes[1]
        if run is not None:
            ax.plot(run.time, run["load_margin"], label="load margin")
            ax.plot(run.time, run["v1x"], label="v1x, m/s")
            if "cross_track" in run.output_labels:
                ax.plot(run.time, run["cross_track"], label="cross-track, m")
            ax.set_xlabel("t, s")
            ax.legend(fontsize=8)
            ax.set_title("the last run held")
    save_png(fig, path, dpi=120, force=force)
