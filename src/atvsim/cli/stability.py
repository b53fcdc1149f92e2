"""``atvsim stability``: eigenvalues of the linearised vehicle against speed, and their root locus."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..model.assembly import FORMULATIONS
from ._common import FORMAT_HELP, add_vehicle_options, check_articulation, vehicle, write_table


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    st = sub.add_parser("stability", help="eigenvalues of straight running or steady turns vs speed (root locus)",
                        description="Linearises the vehicle (complex step of the compiled dynamics) about straight "
                        "running (--alpha 0) or steady turns at each speed and prints every eigenvalue with its "
                        "damping ratio -Re/|lambda| and natural frequency |lambda| (CSV or JSON). By default the "
                        "open-loop vehicle: track forces and steer moment held (--drive thrust --steer moment); "
                        "--steer servo closes a PD loop on the articulation, --drive speed-hold a PI loop on the "
                        "speed. See docs/interop.md.")
    add_vehicle_options(st, terrain=True)
    st.add_argument("--speed", required=True, help="front forward speeds, m/s: START:STOP:N, V or V1,V2,...")
    st.add_argument("--alpha", default="0", help="articulation angle(s) of steady turns, rad: A or A1,A2 "
                    "(default 0: straight running)")
    st.add_argument("--drive", choices=("thrust", "speed-hold"), default="thrust",
                    help="thrust: track forces held (default); speed-hold: the PI speed hold closes the loop")
    st.add_argument("--steer", choices=("moment", "servo"), default="moment",
                    help="moment: steer moment held (default); servo: PD servo on alpha (--kp, --kd)")
    st.add_argument("--kp", type=float, default=2000.0, help="servo stiffness, N m/rad (default 2000)")
    st.add_argument("--kd", type=float, default=200.0, help="servo damping, N m s/rad (default 200)")
    st.add_argument("--formulation", choices=FORMULATIONS, default="consistent")
    st.add_argument("--format", choices=("csv", "json"), default="csv", help=FORMAT_HELP)
    st.add_argument("--plot", help="PNG file: the eigenvalues in the complex plane, coloured and sized by speed")
    st.add_argument("--xlim", help="real-axis range of the plot, 1/s: MIN,MAX (default: the slow modes; the fast "
                    "ones are counted in a note)")
    st.add_argument("--force", action="store_true", help="overwrite an existing plot")
    st.set_defaults(func=cmd_stability)


def speed_grid(text: str) -> list[float]:
    """Speeds from ``START:STOP:N``, ``V`` or ``V1,V2,...`` (m/s, each > 0)."""
    parts = text.split(":")
    try:
        if len(parts) == 3:
            n = int(parts[2])
            if not 1 <= n <= 10_000:
                raise ConfigError(f"--speed {text!r}: N = {n} must be from 1 to 10000")
            vals = [float(x) for x in np.linspace(float(parts[0]), float(parts[1]), n)]
        elif len(parts) == 1:
            vals = [float(x) for x in text.split(",")]
        else:
            raise ValueError
    except ValueError:
        raise ConfigError(f"--speed {text!r}: expected START:STOP:N, V or V1,V2,... in m/s") from None
    for s in vals:
        if not math.isfinite(s) or s <= 0 or s > 100:
            raise ConfigError(f"--speed {text!r}: speeds must be > 0 and <= 100 m/s, got {s:g}")
    return vals


def _floats(text: str, flag: str, unit: str) -> list[float]:
    try:
        vals = [float(x) for x in text.split(",")]
    except ValueError:
        raise ConfigError(f"{flag} {text!r}: expected numbers in {unit}, separated by commas") from None
    if not all(math.isfinite(x) for x in vals):
        raise ConfigError(f"{flag} {text!r}: expected finite numbers in {unit}")
    return vals


def cmd_stability(args: argparse.Namespace) -> int:
    import pandas as pd

    from ..analysis.linearize import eigen_table
    from ..io import check_writable
    from ..model.drives import SpeedHold, ThrustDrive
    from ..model.steering import SteerMoment, SteerServo
    from ..model.terrain import load_terrain
    from ..model.assembly import Model

    veh = vehicle(args.vehicle)
    terrain = load_terrain(args.terrain)
    speeds = speed_grid(args.speed)
    alphas = _floats(args.alpha, "--alpha", "rad")
    check_articulation(veh, alphas)
    xlim = None
    if args.xlim:
        lim = _floats(args.xlim, "--xlim", "1/s")
        if len(lim) != 2 or lim[0] >= lim[1]:
            raise ConfigError(f"--xlim {args.xlim!r}: expected MIN,MAX with MIN < MAX (1/s)")
        xlim = (lim[0], lim[1])
    if args.plot:
        check_writable(args.plot, force=args.force)
    drive = ThrustDrive() if args.drive == "thrust" else SpeedHold(speed=speeds[0])
    steer = SteerMoment() if args.steer == "moment" else SteerServo(kp=args.kp, kd=args.kd)
    model = Model(veh, terrain, drive, steer, formulation=args.formulation)
    table = pd.concat([eigen_table(model, speeds, alpha=a) for a in alphas], ignore_index=True)
    write_table(sys.stdout, table, args.format, command="stability",
                reasons={**{c: "no steady turn at this point (see reason)" for c in ("real_1_s", "imag_1_s",
                                                                                "frequency_rad_s")},
                         "damping": "-Re/|lambda| is undefined for lambda = 0 (or no steady turn: see reason)"})
    for _, r in table[~table.converged].iterrows():
        print(f"no steady turn at alpha = {r.alpha_rad:g} rad, v = {r.speed_m_s:g} m/s: {r.reason}", file=sys.stderr)
    ok = table[table.converged]
    unstable = sorted({float(s) for s in ok[ok.real_1_s > 1e-9].speed_m_s})
    if unstable:
        print(f"unstable (an eigenvalue with Re > 0) at v = {', '.join(f'{s:g}' for s in unstable)} m/s",
              file=sys.stderr)
    if args.plot:
        from ..analysis.linearize import plot_eigen_locus
        from ..plot import new_figure, save_png

        fig, ax = new_figure(figsize=(7, 5))
        plot_eigen_locus(table, ax, xlim=xlim)
        ax.set_title(f"{veh.name or 'vehicle'} on {terrain.name or terrain.kind}: "
                     f"{args.drive}, {args.steer}, alpha = {args.alpha} rad")
        save_png(fig, args.plot, dpi=150, force=args.force)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
