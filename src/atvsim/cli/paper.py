"""``atvsim paper``: the seed paper's appendix audit."""

from __future__ import annotations

import argparse
import io
import sys
from typing import Any

from ..errors import ConfigError
from ._common import PAPER_VEHICLE, VEHICLE_HELP, Parser, integer, vehicle, write_table


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    pp = sub.add_parser("paper", help="the seed paper: audit of its appendix")
    psub = pp.add_subparsers(dest="paper_command", required=True, parser_class=Parser)
    au = psub.add_parser("audit", help="compare the appendix's a11..a44, b11..b45, T1..T4 with (26)-(33) as printed",
                         description="Evaluates the appendix's closed form exactly as printed and the matrices "
                         "assembled from (26)-(33) at random states, and prints per coefficient whether they "
                         "agree, by how much they differ, and the likely reason.")
    au.add_argument("--vehicle", default=PAPER_VEHICLE, help=VEHICLE_HELP)
    au.add_argument("--terrain", default="paper-soft", help="a soft terrain (default paper-soft)")
    au.add_argument("--samples", type=integer(low=1, high=100_000), default=200,
                    help="random states, 1 to 100000 (default 200)")
    au.add_argument("--seed", type=integer(low=0), default=0, help="random seed, an integer >= 0 (default 0)")
    au.add_argument("--format", choices=("markdown", "csv", "json"), default="markdown",
                    help="markdown (default), csv or json (docs: the JSON layout)")
    au.add_argument("--out", help="write to this file instead of standard output")
    au.add_argument("--force", action="store_true", help="overwrite --out")
    au.set_defaults(func=cmd_paper_audit)



def cmd_paper_audit(args: argparse.Namespace) -> int:
    from ..io import write_text_atomic
    from ..model.terrain import load_terrain
    from ..paper.appendix import audit, audit_markdown

    veh = vehicle(args.vehicle)
    if args.samples < 1 or args.samples > 100_000:
        raise ConfigError(f"--samples {args.samples}: expected an integer from 1 to 100000")
    terrain = load_terrain(args.terrain)
    if terrain.kind != "soft":
        raise ConfigError(f"--terrain {args.terrain!r}: the appendix is the soft-ground form; give a soft terrain")
    table = audit(veh, terrain, n=args.samples, seed=args.seed)
    if args.format == "markdown":
        text = audit_markdown(table)
    else:
        buf = io.StringIO()
        write_table(buf, table, args.format, command="paper audit", float_format="%.6g")
        text = buf.getvalue()
    if args.out:
        write_text_atomic(args.out, text, force=args.force)
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    n_bad = int((table.verdict == "differs").sum())
    print(f"appendix audit: {len(table) - n_bad} of {len(table)} entries agree with (26)-(33) as printed at "
          f"{args.samples} random states; {n_bad} differ", file=sys.stderr)
    return 0
