"""``atvsim kinematics``: steady no-slip radii and track speeds (Figs. 5-6)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import (FORMAT_HELP, add_vehicle_options, alpha_grid, alpha_help, check_articulation, speed_value,
                      vehicle, write_table)


#: Why a number of the table can be infinite (JSON writes it as null and names the reason).
REASONS = {"R1_m": "infinite radius: alpha = 0 is straight running", "R2_m": "infinite radius: alpha = 0 is straight running"}


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    k = sub.add_parser("kinematics", help="steady no-slip radii and track speeds vs articulation angle (CSV)",
                       description="Steady no-slip turning: R1, R2, R1/R2 and the four track speeds. "
                       "Paper naming: v11 front inside, v12 front outside, v21 rear inside, v22 rear outside; "
                       "the inside track is the left one for alpha >= 0 and the right one for alpha < 0. "
                       "Radii are magnitudes, inf at alpha = 0.")
    add_vehicle_options(k)
    k.add_argument("--alpha", required=True, help=alpha_help("-0.3:0.3:3"))
    k.add_argument("--speed", default="1.0", help="front CG speed, m/s (default 1)")
    k.add_argument("--format", choices=("csv", "json"), default="csv", help=FORMAT_HELP)
    k.set_defaults(func=cmd_kinematics)



def cmd_kinematics(args: argparse.Namespace) -> int:
    from ..analysis.kinematics import kinematics_table

    veh = vehicle(args.vehicle)
    alphas = alpha_grid(args.alpha)
    check_articulation(veh, alphas)
    table = kinematics_table(veh, alphas, speed_value(args.speed))
    write_table(sys.stdout, table, args.format, command="kinematics", reasons=REASONS)
    return 0
