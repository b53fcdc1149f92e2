"""``atvsim fit-drawbar``: Janosi and Bekker soil parameters from a drawbar-pull-against-slip table."""

from __future__ import annotations

import argparse
from typing import Any

from ._fitting import add_common, bounds_option, check_outputs, names_list, report, sigma_option


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    p = sub.add_parser("fit-drawbar", help="fit soil parameters to a drawbar pull vs slip table",
                       description="Estimate soil parameters (n, k_c, k_phi, c, phi, K) from a table with a slip "
                       "column and columns as atvsim drawbar writes them (drawbar_pull_N, thrust_N, sinkage_front_m "
                       "...), for the vehicle of the test. Prints the columns parameter, estimate, std_error, "
                       "ci_low, ci_high, unit and, on stderr, which parameters the table cannot determine "
                       "(one drawbar test cannot separate c from phi: that needs several normal loads).")
    p.add_argument("table", help="the table: CSV or Parquet")
    p.add_argument("--vehicle", required=True, help="preset name or TOML file of the test vehicle")
    p.add_argument("--soil", required=True, help="start soil: a shipped soil (atvsim soils) or a soil TOML file")
    p.add_argument("--params", default="c,phi,K", help="comma-separated soil parameters (default c,phi,K)")
    p.add_argument("--pressure", choices=("uniform", "linear", "road-wheels"), default="uniform",
                   help="normal-load model (default uniform)")
    add_common(p)
    p.add_argument("--write-toml", metavar="FILE", help="write the fitted soil as a soil TOML file")
    p.set_defaults(func=cmd_fit_drawbar)


def cmd_fit_drawbar(args: argparse.Namespace) -> int:
    from ..analysis.drawbarfit import fit_drawbar

    check_outputs(args, args.write_toml)
    result = fit_drawbar(args.table, soil=args.soil, vehicle=args.vehicle, params=names_list("--params", args.params)
                         or [], columns=names_list("--columns", args.columns), sigma=sigma_option(args.sigma),
                         bounds=bounds_option(args.bounds), pressure=args.pressure)
    report(args, result, "fit-drawbar")
    if args.write_toml:
        from ._common import wrote

        result.model.save(args.write_toml, force=args.force)
        wrote(args.write_toml)
    return 0
