"""``atvsim fit``: vehicle and terrain parameters from a time log, with 95 % intervals."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import ConfigError
from ._fitting import add_common, bounds_option, check_outputs, names_list, report, sigma_option


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    p = sub.add_parser("fit", help="fit parameters to a time log (CSV as atvsim simulate writes it)",
                       description="Estimate parameters of a scenario's model from a measured log by weighted "
                       "least squares. The log's columns use atvsim's names and units (t_s, x1_m, theta1_rad, "
                       "v1x_m_s, F1L_N ...; a CSV of atvsim simulate is a valid log); empty cells are gaps. The "
                       "scenario's drive and steering drive the run from its initial state at t = 0. Prints the "
                       "columns parameter, estimate, std_error, ci_low, ci_high, unit and, on stderr, which "
                       "parameters the log cannot determine. Default columns: the log's columns that "
                       "vary (states and outputs).")
    p.add_argument("log", help="the log: CSV or Parquet")
    p.add_argument("--scenario", required=True, help="scenario TOML file: the model and its start values")
    p.add_argument("--params", required=True, help="comma-separated parameter paths (terrain.mu, vehicle.h1c, "
                   "terrain.soil.K, x0.v1x ...)")
    p.add_argument("--inputs", help="log columns that drive the run instead of the scenario's law (alpha_rad)")
    add_common(p)
    p.add_argument("--write-toml", metavar="FILE", help="write the fitted vehicle, terrain or soil as TOML (the "
                   "parameters must all be vehicle.* or all terrain.*)")
    p.set_defaults(func=cmd_fit)


def cmd_fit(args: argparse.Namespace) -> int:
    from ..analysis.fit import fit
    from ..sim.scenario import load_scenario

    params = names_list("--params", args.params) or []
    target = _toml_target(params) if args.write_toml else None
    check_outputs(args, args.write_toml)
    sc = load_scenario(args.scenario)
    opts = sc.options.replace(rtol=min(sc.options.rtol, 1e-8), atol=min(sc.options.atol, 1e-10), dt=0.05)
    result = fit(sc.model(), args.log, params, columns=names_list("--columns", args.columns),
                 sigma=sigma_option(args.sigma), bounds=bounds_option(args.bounds), x0=sc.initial or None,
                 inputs=names_list("--inputs", args.inputs) or (), options=opts)
    report(args, result, "fit")
    if args.write_toml:
        from ._common import wrote

        model = result.model
        if target == "vehicle":
            model.vehicle.save(args.write_toml, force=args.force)
        elif all(p.startswith("terrain.soil.") for p in params):
            model.terrain.soil.save(args.write_toml, force=args.force)
        else:
            model.terrain.save(args.write_toml, force=args.force)
        wrote(args.write_toml)
    return 0


def _toml_target(params: list[str]) -> str:
    heads = {p.split(".")[0] for p in params}
    if heads == {"vehicle"}:
        return "vehicle"
    if heads == {"terrain"}:
        return "terrain"
    raise ConfigError(f"--write-toml: the parameters ({', '.join(params)}) must all be vehicle.* or all terrain.* "
                      "to make one vehicle or terrain file")
