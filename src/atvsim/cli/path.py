"""``atvsim path``: the kinematic (no-slip) trajectory under a steering profile."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import add_vehicle_options, check_articulation, number, vehicle


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    pa = sub.add_parser("path", help="kinematic (no-slip) trajectory under a steering profile",
                        description="Integrate the no-slip path. Profiles: constant:LEVEL (or a number), "
                        "ramp:START:STOP:DURATION[:T0], step:TIME:BEFORE:AFTER, "
                        "sine:AMPLITUDE:PERIOD[:OFFSET[:PHASE]], table:FILE.csv.")
    add_vehicle_options(pa)
    pa.add_argument("--steer", required=True, help="articulation angle profile, rad (within the vehicle's "
                    "articulation limit, paper-fig5: 0.8 rad)")
    pa.add_argument("--speed", default="1.0", help="front CG speed profile, m/s (default 1)")
    pa.add_argument("--t-end", type=number(), required=True, help="end time, s (> 0)")
    pa.add_argument("--dt", type=number(), default=0.01, help="output interval, s (> 0; default 0.01)")
    pa.add_argument("--out", required=True, help="CSV file to write")
    pa.add_argument("--plot", help="PNG file to write")
    pa.add_argument("--force", action="store_true", help="overwrite existing outputs")
    pa.set_defaults(func=cmd_path)



def cmd_path(args: argparse.Namespace) -> int:
    from ..analysis.path import simulate_path
    from ..io import check_writable
    from ..model.profiles import parse_profile

    veh = vehicle(args.vehicle)
    check_writable(args.out, force=args.force)
    if args.plot:
        check_writable(args.plot, force=args.force)
    steer = parse_profile(args.steer, name="--steer")
    for bound, x in zip(("lowest", "highest"), steer.bounds()):
        check_articulation(veh, [x], option=f"--steer {steer.spec()!r}: its {bound} value {x:g} rad")
    speed = parse_profile(args.speed, name="--speed")
    res = simulate_path(veh, steer, speed, args.t_end, dt=args.dt)
    res.to_csv(args.out, force=args.force)
    print(f"wrote {args.out} ({res.time.size} rows)", file=sys.stderr)
    if args.plot:
        _save_plot(res, args.plot, args.force)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _save_plot(res: Any, path: str, force: bool) -> None:
    from ..plot import new_figure, save_png

    fig, ax = new_figure()
    res.plot(ax=ax)
    ax.set_title(res.title, fontsize="small")
    save_png(fig, path, dpi=200, force=force)
