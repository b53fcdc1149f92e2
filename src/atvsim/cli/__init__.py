"""The ``atvsim`` command line.

Every command reports bad input as one line on stderr and exits with status 2;
outputs are written atomically and existing files are kept unless ``--force``.
Each command is a module of this package with a ``register(sub)`` function;
`COMMANDS` lists them in the order ``atvsim --help`` shows.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from .. import __version__
from ..errors import ConfigError, FileKindError, OutputExistsError, SimulationError
from . import (drawbar, fit, fit_drawbar, fmu, kinematics, maneuver, paper, path, presets, reproduce, simulate, soils,
               stability, steady, sweep)
from ._common import Parser, one_line, user_path

__all__ = ["main", "COMMANDS", "one_line"]

#: The command modules, in the order of ``atvsim --help``.
COMMANDS = (kinematics, path, reproduce, simulate, steady, stability, sweep, maneuver, drawbar, fit, fit_drawbar, soils,
            fmu, paper, presets)


def parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    p = Parser(prog="atvsim", description="Kinematics and dynamics of articulated tracked vehicles.")
    p.add_argument("--version", action="version", version=f"atvsim {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for cmd in COMMANDS:
        cmd.register(sub)
    return p


#: Options naming files or folders to write (``~`` is expanded in them).
_PATH_ARGS = ("out", "plot", "write_toml")
_HINTS = {"sweep": "run it with atvsim sweep FILE --out FOLDER", "scenario": "run it with atvsim simulate FILE"}


def _say(text: str) -> None:
    print(one_line(text), file=sys.stderr)


def _explain(exc: Exception) -> str:
    """The one line of a bad-input error, with what the command line can do about it."""
    if isinstance(exc, OutputExistsError):
        return f"{exc}: pass --force to overwrite it"
    if isinstance(exc, FileKindError):
        return f"{exc}: {_HINTS.get(exc.kind, exc.kind)}"
    return str(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (0 ok, 2 bad input, 1 other failure, 130 interrupted,
    141 when the reader of the output closed the pipe, as a process killed by SIGPIPE)."""
    parser_ = parser()
    args = parser_.parse_args(argv)
    for name in _PATH_ARGS:  # the command line expands ~ (files never do)
        if isinstance(getattr(args, name, None), str):
            setattr(args, name, user_path(getattr(args, name)))
    try:
        status = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, inside the handlers below, not at interpreter exit
        return status
    except (OutputExistsError, FileKindError, ConfigError) as exc:
        _say(f"atvsim {args.command}: error: {_explain(exc)}")
        return 2
    except SimulationError as exc:
        _say(f"atvsim {args.command}: simulation failed: {exc}")
        return 1
    except BrokenPipeError:  # the reader stopped reading (atvsim soils | head): stop quietly, as Unix tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # nothing more to flush at exit
        return 128 + signal.SIGPIPE
    except OSError as exc:
        _say(f"atvsim {args.command}: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "))
        return 1
    except KeyboardInterrupt:
        _say(f"atvsim {args.command}: interrupted")
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
