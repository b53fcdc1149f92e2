"""``atvsim drawbar``: drawbar pull, thrust, compaction resistance and sinkage against slip on a soil."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import FORMAT_HELP, PAPER_VEHICLE, add_vehicle_options, grid, one_line, vehicle, write_table


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    db = sub.add_parser("drawbar", help="drawbar pull vs slip of the whole vehicle on a soil (CSV or JSON)",
                        description="The whole vehicle running straight at a steady slip shared by the four "
                        "tracks, under static loads (Janosi-Hanamoto shear integrated over each contact, Bekker "
                        "compaction). Prints the columns slip, thrust_N, compaction_resistance_N, drawbar_pull_N, "
                        "sinkage_front_m, sinkage_rear_m, tractive_efficiency, compaction_resistance_front_N, "
                        "compaction_resistance_rear_N, bulldozing_resistance_N. The track widths and surfaces are "
                        "the vehicle's (track_width, track_surface of each unit). Sinkage beyond the track width is "
                        "reported on stderr, one warning a line. With --track: one track alone (the single-track "
                        "soil-bin test), columns slip, thrust_N, compaction_resistance_N, drawbar_pull_N, sinkage_m, "
                        "tractive_efficiency.")
    add_vehicle_options(db)
    db.add_argument("--soil", required=True, help="a shipped soil or one of its other names (see atvsim soils: "
                    "'loose sand', 'heavy clay', ...) or a soil TOML file")
    db.add_argument("--slip", required=True, metavar="SLIPS", help="slips 1 - v / vt, from -1 to 1: START:STOP:N, "
                    "one slip S or S1,S2,...")
    db.add_argument("--pressure", choices=("uniform", "linear", "road-wheels"), default="uniform",
                    help="normal-load model (default uniform)")
    db.add_argument("--ruts", choices=("follow", "fresh"), default="follow",
                    help="follow (default): the rear tracks in the front tracks' ruts, as the vehicle runs straight; "
                    "fresh: every track on fresh soil")
    db.add_argument("--passes", type=int, default=1, metavar="N",
                    help="the soil already passed N-1 times by the same vehicle (default 1; N > 1 needs --ruts follow)")
    db.add_argument("--track", action="store_true",
                    help="one track alone, given --load, --length and --width (not --vehicle, --ruts, --pressure)")
    db.add_argument("--load", type=float, metavar="N", help="with --track: the track's normal load, N")
    db.add_argument("--length", type=float, metavar="M", help="with --track: contact length, m")
    db.add_argument("--width", type=float, metavar="M", help="with --track: track width, m")
    db.add_argument("--bulldozing", action="store_true", help="subtract Bekker's bulldozing resistance of the soil "
                    "pushed ahead of the tracks (the soil must give its unit_weight)")
    db.add_argument("--format", choices=("csv", "json"), default="csv", help=FORMAT_HELP)
    db.set_defaults(func=cmd_drawbar)


def cmd_drawbar(args: argparse.Namespace) -> int:
    from ..analysis.drawbar import drawbar_curve, track_drawbar_curve
    from ..errors import ConfigError

    slips = grid(args.slip, "--slip", "", max_count=100_000)
    track_args = (("--load", args.load), ("--length", args.length), ("--width", args.width))
    if args.track:
        for flag, val, default in (("--vehicle", args.vehicle, PAPER_VEHICLE), ("--ruts", args.ruts, "follow"),
                                   ("--pressure", args.pressure, "uniform"),
                                   ("--bulldozing", args.bulldozing, False)):
            if val != default:
                raise ConfigError(f"{flag} {val!r}: not with --track (one track alone, uniform pressure)")
        for flag, val in track_args:
            if val is None:
                raise ConfigError(f"{flag}: required with --track")
        table = track_drawbar_curve(args.load, args.length, args.width, args.soil, slips, passes=args.passes)
    else:
        for flag, val in track_args:
            if val is not None:
                raise ConfigError(f"{flag} {val!r}: only with --track")
        table = drawbar_curve(vehicle(args.vehicle), args.soil, slips, pressure=args.pressure, ruts=args.ruts,
                              passes=args.passes, bulldozing=args.bulldozing)
    write_table(sys.stdout, table, args.format, command="drawbar")
    for note in table.attrs.get("notes", ()):
        print(one_line(f"warning: {note}"), file=sys.stderr)
    return 0
