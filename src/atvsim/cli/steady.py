"""``atvsim steady``: steady turning with slip over angles and speeds."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..errors import ConfigError
from ..model.assembly import FORMULATIONS
from ._common import (FORMAT_HELP, add_vehicle_options, alpha_grid, alpha_help, check_articulation, grid, one_line,
                      vehicle, write_table)


#: Why a number of the table can be infinite (JSON writes it as null and names the reason).
REASONS = {c: "infinite radius: alpha = 0 is straight running" for c in ("R1_m", "R2_m", "R1_kin_m", "R2_kin_m")}


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    st = sub.add_parser("steady", help="steady turning with slip vs articulation angle and speed (CSV)",
                        description="Steady turns (constant alpha and speed, zero accelerations): radii with slip "
                        "and without, ICR offsets, yaw rate, thrusts (paper naming: F11d front inside, F12d front "
                        "outside, F21d rear inside, F22d rear outside; inside = left for alpha >= 0), steer moment, "
                        "power. Rows with converged = False name the reason (lift-off, diverged, thrust sign); n_solutions counts the "
                        "solutions found and note names the one returned (continued from the no-slip turn) and the others. "
                        "With --soil the tracks are driven through their belts by --track-speed-rule and the "
                        "table adds the belt speeds, slips, sprocket torques and powers and the sinkages "
                        "(power = sprocket power; reason traction limit where the soil cannot carry the turn).")
    add_vehicle_options(st, terrain=True)
    st.add_argument("--alpha", required=True, help=alpha_help("-0.8:0.8:17"))
    st.add_argument("--speed", default="1.0", help="front forward speed(s), m/s: V, V1,V2,... or START:STOP:N (default 1)")
    st.add_argument("--rule", default="equal", help="thrust rule: equal, or front_share=F[,differential=D]")
    st.add_argument("--soil", help="a shipped soil or one of its other names (see atvsim soils) or a soil TOML "
                    "file: the tracks are then "
                    "driven through their belts (replaces --terrain and --rule)")
    st.add_argument("--track-speed-rule", default="equal",
                    help="with --soil: equal (belt speeds), kinematic (the no-slip ratio), equal-torque, or "
                    "ratio=FL:FR:RL:RR (default equal)")
    st.add_argument("--pressure", choices=("uniform", "linear", "road-wheels"), default="uniform",
                    help="with --soil: normal-load model (default uniform)")
    st.add_argument("--ruts", choices=("follow", "fresh"), default="follow",
                    help="with --soil: follow (default: the rear tracks in the front ruts, overlap from the turn's "
                    "geometry) or fresh (every track on fresh soil)")
    st.add_argument("--formulation", choices=FORMULATIONS, default="consistent",
                    help="consistent Newton-Euler (default) or the paper's (26)-(33) as printed")
    st.add_argument("--format", choices=("csv", "json"), default="csv", help=FORMAT_HELP)
    st.add_argument("--hold", type=float, metavar="SECONDS",
                    help="check each steady state by a time run of SECONDS from it, its inputs held: adds the "
                    "columns hold_drift (largest drift of v1x, v1y, w1 (L1H + L2H), relative to the speed) and "
                    "held (drift <= 1e-6)")
    st.add_argument("--plot", help="PNG file: radii with slip vs kinematic, and steer moment")
    st.add_argument("--force", action="store_true", help="overwrite an existing plot")
    st.add_argument("--verbose", action="store_true", help="print each row's note on stderr (turns without a "
                    "steady state, other solutions found); by default one summary line (the table's reason and "
                    "note columns hold them)")
    st.set_defaults(func=cmd_steady)



def cmd_steady(args: argparse.Namespace) -> int:
    from ..analysis.steady import parse_rule, steady_sweep
    from ..io import check_writable
    from ..model.terrain import load_terrain

    veh = vehicle(args.vehicle)
    speeds = [float(s) for s in grid(args.speed, "--speed", "m/s", max_count=10_000)]
    for s in speeds:
        if s <= 0:
            raise ConfigError(f"--speed {format(s, 'g')!r}: steady turning needs speeds > 0 m/s"
                              + (f" (in {args.speed!r})" if format(s, "g") != args.speed else ""))
    alphas = alpha_grid(args.alpha)
    check_articulation(veh, alphas)
    rule: Any
    if args.soil:
        from ..analysis.steadybelt import parse_belt_rule
        from ..model.terrain import SoilGround

        terrain: Any = SoilGround(soil=args.soil, pressure=args.pressure, ruts=args.ruts)
        rule = parse_belt_rule(args.track_speed_rule)
    else:
        for flag, val, default in (("--track-speed-rule", args.track_speed_rule, "equal"),
                                   ("--pressure", args.pressure, "uniform"), ("--ruts", args.ruts, "follow")):
            if val != default:
                raise ConfigError(f"{flag} {val!r}: only with --soil")
        terrain = load_terrain(args.terrain)
        rule = parse_rule(args.rule)
    if args.plot:
        check_writable(args.plot, force=args.force)
    if args.hold is not None and not (math.isfinite(args.hold) and 0 < args.hold <= 1e3):
        raise ConfigError(f"--hold {args.hold!r}: expected a duration in (0, 1000] s")
    table = steady_sweep(veh, terrain, alphas, speeds, rule=rule, formulation=args.formulation)
    if args.hold is not None:
        _hold(table, veh, terrain, args.hold, args.formulation)
    write_table(sys.stdout, table, args.format, command="steady", reasons=REASONS)
    _notes(table, args.verbose)
    if args.plot:
        from ..plot import new_figure, plot_steady, save_png

        fig, axes = new_figure(1, 3, figsize=(14, 4.4))
        plot_steady(table, axes=axes)
        fig.suptitle(f"Steady turns with slip: {veh.name or args.vehicle} on {terrain.name or terrain.kind} ground "
                     f"({args.formulation} formulation, thrust rule {args.rule})", fontsize="medium")
        save_png(fig, args.plot, dpi=200, force=args.force)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _hold(table: Any, veh: Any, terrain: Any, seconds: float, formulation: str) -> None:
    """Add the columns hold_drift and held (`atvsim.analysis.steadyhold`) and print one summary line."""
    from ..analysis.steadyhold import HOLD_BOUND, hold_drift

    drift = [hold_drift(veh, terrain, r, seconds, formulation=formulation) if r.converged else math.nan
             for _, r in table.iterrows()]
    table["hold_drift"] = drift
    table["held"] = [bool(d <= HOLD_BOUND) for d in drift]
    bad = table[table.converged & ~table.held]
    shown = ", ".join(f"alpha = {r.alpha_rad:g} rad, v = {r.speed_m_s:g} m/s" for _, r in bad.head(3).iterrows())
    print(f"held {int(table.held.sum())} of {int(table.converged.sum())} steady states over {seconds:g} s "
          f"(drift <= {HOLD_BOUND:g})" + (f"; not steady: {shown}" + (", ..." if len(bad) > 3 else "")
                                         if len(bad) else ""), file=sys.stderr)


def _notes(table: Any, verbose: bool) -> None:
    """The rows without a steady state and with other solutions: each one with ``verbose``, else one line."""
    bad = table[~table.converged]
    multi = table[table.n_solutions > 1]
    if verbose:
        for _, r in bad.iterrows():
            print(one_line(f"no steady state at alpha = {r.alpha_rad:g} rad, v = {r.speed_m_s:g} m/s: {r.reason}"),
                  file=sys.stderr)
        for _, r in multi.iterrows():
            print(one_line(f"alpha = {r.alpha_rad:g} rad, v = {r.speed_m_s:g} m/s: {r.note}"), file=sys.stderr)
        return
    if len(bad) or len(multi):
        reasons = ", ".join(f"{n} {why}" for why, n in bad.reason.value_counts().items())
        print(f"steady: {len(table)} rows; {len(bad)} without a steady state" + (f" ({reasons})" if reasons else "")
              + f"; {len(multi)} with more than one steady state (the one continued from the no-slip turn is "
              "returned); the reason and note columns say which (--verbose prints them)", file=sys.stderr)
