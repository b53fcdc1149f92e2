"""The ``atvsim`` command line.

Every command reports bad input as one line on stderr and exits with status 2;
outputs are written atomically and existing files are kept unless ``--force``.
Each command is a module of this package with a ``register(sub)`` function;
`COMMANDS` lists them in the order ``atvsim --help`` shows.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .. import __version__
from ..errors import ConfigError, OutputExistsError, SimulationError
from . import drawbar, kinematics, paper, path, presets, reproduce, simulate, soils, steady, sweep
from ._common import Parser

__all__ = ["main", "COMMANDS"]

#: The command modules, in the order of ``atvsim --help``.
COMMANDS = (kinematics, path, reproduce, simulate, steady, sweep, drawbar, soils, paper, presets)


def parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    p = Parser(prog="atvsim", description="Kinematics and dynamics of articulated tracked vehicles.")
    p.add_argument("--version", action="version", version=f"atvsim {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for cmd in COMMANDS:
        cmd.register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (0 ok, 2 bad input, 1 other failure)."""
    parser_ = parser()
    args = parser_.parse_args(argv)
    try:
        return int(args.func(args))
    except OutputExistsError as exc:
        print(f"atvsim {args.command}: error: {exc}: pass --force to overwrite it", file=sys.stderr)
        return 2
    except ConfigError as exc:
        print(f"atvsim {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"atvsim {args.command}: simulation failed: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"atvsim {args.command}: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "),
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"atvsim {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
