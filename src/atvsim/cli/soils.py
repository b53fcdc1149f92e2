"""``atvsim soils``: the shipped soil library (Bekker and Janosi-Hanamoto parameters, with sources)."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    so = sub.add_parser("soils", help="list the shipped soils (Bekker, Janosi-Hanamoto parameters and sources)",
                        description="Lists the shipped soils: name, n, k_c (kN/m^(n+1)), k_phi (kN/m^(n+2)), "
                        "c (kPa), phi (deg), K (m), the parameters assumed, the other names each answers to "
                        "('loose sand' is dry-sand; case, spaces and '-' do not matter) and the source; --show "
                        "prints one soil with every parameter, its unit, the source and the assumed values with "
                        "their reasons.")
    so.add_argument("--show", metavar="NAME", help="print one soil (a shipped name, one of its other names or a "
                    "soil TOML file)")
    so.add_argument("--toml", action="store_true", help="with --show: print the soil as TOML")
    so.set_defaults(func=cmd_soils)


def cmd_soils(args: argparse.Namespace) -> int:
    from ..errors import ConfigError
    from ..model.soil import list_soils, load_soil, soil_aliases

    if args.show:
        soil = load_soil(args.show)
        if args.toml:
            sys.stdout.write(soil.to_toml())
        else:
            other = soil_aliases(soil.name) if soil.name in list_soils() else []
            sys.stdout.write(soil.describe() + ("\nother names: " + ", ".join(other) if other else "") + "\n")
        return 0
    if args.toml:
        raise ConfigError("--toml: only with --show NAME")
    print("name\tn\tk_c_kN_m(n+1)\tk_phi_kN_m(n+2)\tc_kPa\tphi_deg\tK_m\tassumed\taliases\tsource")
    for name in list_soils():
        s = load_soil(name)
        assumed = ",".join(s.assumptions) or "-"
        aliases = ",".join(soil_aliases(name)) or "-"
        print(f"{name}\t{s.n:g}\t{s.k_c:g}\t{s.k_phi:g}\t{s.c:g}\t{s.phi:g}\t{s.K:g}\t{assumed}\t{aliases}\t"
              f"{s.source}")
    return 0
