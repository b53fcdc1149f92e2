"""``atvsim presets``: the shipped vehicle and terrain presets."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    ps = sub.add_parser("presets", help="list the shipped vehicle and terrain presets")
    ps.add_argument("--show", metavar="NAME", help="print one preset as TOML")
    ps.add_argument("--format", choices=("text", "json"), default="text",
                    help="the listing as tab-separated text (default) or json (docs: the JSON layout)")
    ps.set_defaults(func=cmd_presets)


def cmd_presets(args: argparse.Namespace) -> int:
    from ..model.terrain import list_terrain_presets, load_terrain
    from ..model.vehicle import list_presets, preset

    if args.show:
        if args.show in list_terrain_presets() and args.show not in list_presets():
            sys.stdout.write(load_terrain(args.show).to_toml())
        else:
            sys.stdout.write(preset(args.show).to_toml())
        return 0
    rows = [("vehicle", name, preset(name).source) for name in list_presets()]
    rows += [("terrain", name, load_terrain(name).source) for name in list_terrain_presets()]
    if args.format == "json":
        import pandas as pd

        from ._common import write_table

        write_table(sys.stdout, pd.DataFrame(rows, columns=["kind", "name", "source"]), "json", command="presets")
        return 0
    for kind, name, source in rows:
        print(f"{kind}\t{name}\t{source}")
    return 0
