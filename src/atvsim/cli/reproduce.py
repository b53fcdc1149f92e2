"""``atvsim reproduce``: the paper's figures, tables and REPORT.md."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..paper.figures import FIGURES
from ._common import VEHICLE_HELP, vehicle


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    r = sub.add_parser("reproduce", help="reproduce the paper's figures (PNG, CSV, REPORT.md); soils: the soil study",
                       description="Writes the seed paper's figures (fig5, fig6, fig7) and the studies beyond it "
                       "(steady, skid, formulations) with a REPORT.md; 'soils' writes the terramechanics study "
                       "(drawbar pull, steady turns, articulated vs skid steering on soils, Fig. 7 on dry sand) "
                       "with its own REPORT.md; 'all' writes every figure and the soil study into OUT/soils.")
    r.add_argument("figure", nargs="?", default="all", choices=(*FIGURES, "soils", "all"))
    r.add_argument("--out", required=True, help="output folder")
    r.add_argument("--vehicle", help=VEHICLE_HELP)
    r.add_argument("--force", action="store_true", help="overwrite existing outputs")
    r.set_defaults(func=cmd_reproduce)



def cmd_reproduce(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..paper.figures import FIGURES, reproduce
    from ..paper.soils import reproduce_soils

    veh = vehicle(args.vehicle) if args.vehicle else None
    if args.figure == "soils":
        files = reproduce_soils(args.out, vehicle=veh, force=args.force)
    else:
        which = list(FIGURES) if args.figure == "all" else [args.figure]
        files = reproduce(args.out, which, vehicle=veh, force=args.force)
        if args.figure == "all":
            files += reproduce_soils(Path(args.out) / "soils", vehicle=veh, force=args.force)
    for f in files:
        print(f"wrote {f}", file=sys.stderr)
    return 0
