"""``atvsim sweep``: grids and Monte Carlo on Dask, resumable."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import ConfigError


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    sw = sub.add_parser("sweep", help="grid or Monte Carlo sweep over parameters, on Dask, resumable",
                        description="Run a sweep file (see atvsim.sim.sweep): chunks of runs on a Dask cluster (a local "
                        "one by default), each finished chunk written at once to OUT/parts/*.parquet; running "
                        "the same command again resumes, computing only the missing chunks.")
    sw.add_argument("sweep", help="sweep TOML file")
    sw.add_argument("--out", required=True, help="output folder")
    sw.add_argument("--scheduler", help="Dask scheduler address (tcp://host:8786), 'local' (default: a local "
                    "cluster) or 'synchronous' (in this process, no Dask)")
    sw.add_argument("--workers", type=int, help="worker processes of the local cluster (default: one per core)")
    sw.add_argument("--force", action="store_true", help="discard a different sweep found in --out")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw.add_argument("--dashboard", action="store_true", help="serve the local cluster's Dask dashboard on "
                    "127.0.0.1:8787 (default: none)")
    sw.set_defaults(func=cmd_sweep)



def cmd_sweep(args: argparse.Namespace) -> int:
    from ..sim.sweep import check_scheduler, load_sweep_spec, run_sweep

    try:  # before the sweep file is read or the folder touched
        check_scheduler(args.scheduler)
    except ConfigError as exc:
        raise ConfigError(str(exc).replace("scheduler = ", "--scheduler ", 1)) from None
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers {args.workers}: expected an integer >= 1")
    spec = load_sweep_spec(args.sweep)
    try:
        report = run_sweep(spec, args.out, scheduler=args.scheduler, workers=args.workers, force=args.force,
                           progress=not args.no_progress, dashboard=args.dashboard)
    except KeyboardInterrupt:
        print(f"interrupted: finished chunks are kept in {args.out}; run the same command to resume",
              file=sys.stderr)
        return 130
    print(report.describe(), file=sys.stderr)
    print(f"results: {args.out}/parts (Parquet dataset; atvsim.sim.sweep.load_sweep({str(args.out)!r}))",
          file=sys.stderr)
    return 0
