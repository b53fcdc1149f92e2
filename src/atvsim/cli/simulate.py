"""``atvsim simulate``: run a scenario file and write its time series."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import ConfigError
from ..model.assembly import FORMULATIONS
from ..sim.options import METHODS
from ._common import Progress, one_line, wrote


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    sm = sub.add_parser("simulate", help="run a dynamic scenario (TOML) and write its time series",
                        description="Simulate the dynamics described by a scenario TOML file (see examples/). "
                        "Writes every time series as CSV or Parquet; events such as lift-off are reported.")
    sm.add_argument("scenario", help="scenario TOML file")
    sm.add_argument("--out", help="CSV or Parquet file (default: [output] csv of the scenario, in its folder)")
    sm.add_argument("--plot", help="PNG file with path, speeds, alpha/M and load margin (default: [output] plot, in the "
                    "scenario's folder, unless --out is given: then only what is asked is written)")
    sm.add_argument("--method", choices=tuple(METHODS),
                    help="override the scenario's method (compiled: "
                    + ", ".join(m for m, i in METHODS.items() if i.backend == "compiled")
                    + "; solve_ivp: " + ", ".join(m for m, i in METHODS.items() if i.backend == "scipy") + ")")
    sm.add_argument("--formulation", choices=FORMULATIONS,
                    help="override the scenario's formulation (paper: (26)-(33) as printed; see docs/theory.md)")
    sm.add_argument("--animate", metavar="FILE", help="GIF or MP4 animation of the run (MP4 through imageio-ffmpeg)")
    sm.add_argument("--fps", type=float, help="frames per second of the animation, > 0 and <= 120 "
                    "(default 15)")
    sm.add_argument("--speedup", type=float,
                    help="simulated seconds per second of animation, > 0 (default: 1, or more to fit 150 frames; "
                    "at most 1000 frames)")
    sm.add_argument("--rut-map", metavar="FILE.png", help="PNG of the rut record (a soil scenario): where each "
                    "track pressed how deep, and the rear tracks' share in the front ruts against the cover the "
                    "forces used (atvsim.analysis.rutmap)")
    sm.add_argument("--ruts-out", metavar="FILE", help="the rut record as netCDF (.nc: the grid and the check) or CSV "
                    "(.csv: x_m, y_m, depth_m, track of every pressed cell)")
    sm.add_argument("--force", action="store_true", help="overwrite existing outputs")
    sm.set_defaults(func=cmd_simulate)



def cmd_simulate(args: argparse.Namespace) -> int:
    from ..io import check_writable
    from ..sim.scenario import load_scenario

    sc = load_scenario(args.scenario)
    out, plot = sc.output_paths(args.out, args.plot)
    if out is None:
        raise ConfigError(f"{args.scenario}: no output; give --out FILE.csv (or .parquet) or [output] csv = ...")
    if out.suffix.lower() not in (".csv", ".parquet", ".pq"):
        raise ConfigError(f"--out {str(out)!r}: unknown format; use .csv or .parquet")
    if plot is not None and plot.suffix.lower() != ".png":
        raise ConfigError(f"--plot {str(plot)!r}: expected a .png file")
    if plot is not None and plot.resolve() == out.resolve():
        raise ConfigError(f"--plot {str(plot)!r}: the same file as the table output")
    check_writable(out, force=args.force)
    if plot is not None:
        check_writable(plot, force=args.force)
    if args.animate:
        from ..animate import frame_plan

        if str(args.animate).lower().rsplit(".", 1)[-1] not in ("gif", "mp4"):
            raise ConfigError(f"--animate {str(args.animate)!r}: unknown format; use .gif or .mp4")
        args.fps = 15.0 if args.fps is None else args.fps
        frame_plan(sc.t_end, args.fps, args.speedup, names=("--fps", "--speedup"))  # before the run
        check_writable(args.animate, force=args.force)
    elif args.speedup is not None or args.fps is not None:
        raise ConfigError("--fps/--speedup: only with --animate FILE")
    rut_outputs = _check_rut_outputs(args, sc, (out, plot))
    overrides = {}
    if args.method:
        overrides["method"] = args.method
    if args.formulation:
        overrides["formulation"] = args.formulation
    with Progress(sc.t_end) as bar:
        res = sc.run(progress=bar, **overrides)
    res.save(out, force=args.force)
    wrote(out, f"{res.time.size} rows, t = 0..{res.time[-1]:g} s: {res.message}")
    for ev in res.events:
        print(one_line(f"event: {ev.message}"), file=sys.stderr)
    if plot is not None:
        _save_sim_plot(res, str(plot), args.force, title=f"{sc.name or args.scenario}: {sc.description}".rstrip(": "))
        wrote(plot)
    if rut_outputs:
        _write_ruts(res, args)
    if args.animate:
        info = res.animate(args.animate, fps=args.fps, speedup=args.speedup, force=args.force)
        print(f"wrote {info.path} ({info.frames} frames, {info.size[0]}x{info.size[1]}, {info.fps:g} fps, "
              f"{info.speedup:.3g}x speed)", file=sys.stderr)
    return 0


def _save_sim_plot(res: Any, path: str, force: bool, title: str = "") -> None:
    from ..plot import new_figure, save_png

    fig, axes = new_figure(2, 2, figsize=(10, 8.5))
    res.plot(axes=axes, title=title)
    save_png(fig, path, dpi=150, force=force)


def _check_rut_outputs(args: argparse.Namespace, sc: Any, others: tuple[Any, ...]) -> bool:
    """Validate --rut-map and --ruts-out before the run; True when either is asked."""
    from pathlib import Path

    from ..io import check_writable
    from ..model.terrain import SoilGround

    asked = [(flag, value, suffixes) for flag, value, suffixes in
             (("--rut-map", args.rut_map, (".png",)), ("--ruts-out", args.ruts_out, (".nc", ".csv")))
             if value is not None]
    if not asked:
        return False
    if not isinstance(sc.terrain, SoilGround):
        raise ConfigError(f"{asked[0][0]}: the scenario's terrain is {type(sc.terrain).__name__}; a rut record "
                          "needs a soil terrain ([terrain] kind = \"soil\")")
    taken = {Path(o).resolve() for o in others if o is not None}
    for flag, value, suffixes in asked:
        if Path(value).suffix.lower() not in suffixes:
            raise ConfigError(f"{flag} {str(value)!r}: unknown format; use {' or '.join(suffixes)}")
        if Path(value).resolve() in taken:
            raise ConfigError(f"{flag} {str(value)!r}: the same file as another output")
        taken.add(Path(value).resolve())
        check_writable(value, force=args.force)
    return True


def _write_ruts(res: Any, args: argparse.Namespace) -> None:
    """Build the rut record of ``res`` and write what --rut-map and --ruts-out ask."""
    from ..analysis.rutmap import rut_figure, rut_record, rut_volume, save_rut_record

    rec = rut_record(res)
    if args.ruts_out:
        save_rut_record(rec, args.ruts_out, force=args.force)
        wrote(args.ruts_out, f"rut record, cell {rec.attrs['cell_m']:g} m, rut volume {rut_volume(rec):.4g} m^3")
    if args.rut_map:
        from ..plot import save_png

        save_png(rut_figure(rec), args.rut_map, dpi=150, force=args.force)
        wrote(args.rut_map)
    if rec.attrs["notes"]:
        print(one_line(f"note: {rec.attrs['notes']}"), file=sys.stderr)

