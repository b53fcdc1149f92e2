"""``atvsim fmu export``: write a scenario as an FMI 2.0 co-simulation FMU."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..sim.options import METHODS
from ._common import Parser


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    fm = sub.add_parser("fmu", help="FMI 2.0 co-simulation units (export a scenario as an FMU)",
                        description="FMI 2.0 co-simulation FMUs of a scenario's model, for FMPy, Simulink, Dymola, "
                        "OpenModelica and other FMI hosts whose Python environment has atvsim (see docs/interop.md).")
    fsub = fm.add_subparsers(dest="fmu_command", required=True, parser_class=Parser)
    ex = fsub.add_parser("export", help="write the FMU of a scenario (TOML)",
                         description="Write the scenario's vehicle, terrain, drive and steering as an FMI 2.0 "
                         "co-simulation FMU: the drive and steer inputs, the states and outputs with units, the "
                         "vehicle, terrain, gains, initial state and tolerances as parameters.")
    ex.add_argument("scenario", help="scenario TOML file")
    ex.add_argument("--out", required=True, help="FMU file to write (.fmu)")
    ex.add_argument("--method", choices=tuple(m for m, i in METHODS.items() if i.backend == "compiled"),
                    help="compiled method of the FMU's steps (default: the scenario's if compiled, else ros4)")
    ex.add_argument("--rtol", type=float, help="relative tolerance (default: the scenario's)")
    ex.add_argument("--atol", type=float, help="absolute tolerance (default: the scenario's)")
    ex.add_argument("--force", action="store_true", help="overwrite an existing file")
    ex.set_defaults(func=cmd_export)


def cmd_export(args: argparse.Namespace) -> int:
    from ..interop.fmu import export_fmu
    from ..sim.scenario import load_scenario

    sc = load_scenario(args.scenario)
    opts = sc.options
    if not opts.compiled:
        opts = opts.replace(method="ros4")
    changes: dict[str, Any] = {}
    if args.method:
        changes["method"] = args.method
    if args.rtol is not None:
        changes["rtol"] = args.rtol
    if args.atol is not None:
        changes["atol"] = args.atol
    if changes:
        opts = opts.replace(**changes)
    out = export_fmu(sc.model(), args.out, x0=sc.initial or None, options=opts, t_end=sc.t_end, dt=opts.dt,
                     name=sc.name, description=sc.description, force=args.force)
    print(f"wrote {out} (FMI 2.0 co-simulation, {opts.method}, rtol {opts.rtol:g})", file=sys.stderr)
    return 0
