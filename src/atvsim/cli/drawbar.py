"""``atvsim drawbar``: drawbar pull, thrust, compaction resistance and sinkage against slip on a soil."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    db = sub.add_parser("drawbar", help="drawbar pull vs slip of the whole vehicle on a soil (CSV or JSON)",
                        description="The whole vehicle running straight at a steady slip shared by the four "
                        "tracks, under static loads (Janosi-Hanamoto shear integrated over each contact, Bekker "
                        "compaction). Prints the columns slip, thrust_N, compaction_resistance_N, drawbar_pull_N, "
                        "sinkage_front_m, sinkage_rear_m, tractive_efficiency. The track widths are the "
                        "vehicle's (track_width of each unit).")
    db.add_argument("--vehicle", default="paper-fig5", help="preset name or TOML file (default paper-fig5)")
    db.add_argument("--soil", required=True, help="a shipped soil (see atvsim soils) or a soil TOML file")
    db.add_argument("--slip", required=True, metavar="START:STOP:N", help="slips 1 - v / vt, from -1 to 1")
    db.add_argument("--pressure", choices=("uniform", "linear", "road-wheels"), default="uniform",
                    help="normal-load model (default uniform)")
    db.add_argument("--format", choices=("csv", "json"), default="csv")
    db.set_defaults(func=cmd_drawbar)


def cmd_drawbar(args: argparse.Namespace) -> int:
    from ..analysis.drawbar import drawbar_curve, parse_slips
    from ._common import vehicle, write_table

    table = drawbar_curve(vehicle(args.vehicle), args.soil, parse_slips(args.slip), pressure=args.pressure)
    write_table(sys.stdout, table, args.format, command="drawbar")
    return 0
