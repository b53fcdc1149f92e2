"""Helpers of the ``atvsim fit`` and ``atvsim fit-drawbar`` commands: option values, the report, the files."""

from __future__ import annotations

import json
import math
import sys
from typing import Any

from ..errors import ConfigError
from ._common import json_table, one_line, write_table, wrote

__all__ = ["names_list", "sigma_option", "bounds_option", "add_common", "check_outputs", "report"]

#: Why a table cell is null in the JSON layout.
REASONS = {"std_error": "not determined by the data (see statement)", "ci_low": "not determined by the data",
           "ci_high": "not determined by the data"}


def names_list(option: str, text: str | None) -> list[str] | None:
    """``a,b,c`` as a list (None stays None)."""
    if text is None:
        return None
    items = [w.strip() for w in text.split(",") if w.strip()]
    if not items:
        raise ConfigError(f"{option} {text!r}: expected comma-separated names")
    return items


def sigma_option(text: str | None) -> float | dict[str, float] | None:
    """``--sigma 0.05`` (every column) or ``--sigma x1_m=0.05,theta1_rad=0.002``."""
    if text is None:
        return None
    if "=" not in text:
        try:
            return float(text)
        except ValueError:
            raise ConfigError(f"--sigma {text!r}: expected a number or COLUMN=VALUE,...") from None
    out: dict[str, float] = {}
    for item in text.split(","):
        key, _, val = item.partition("=")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise ConfigError(f"--sigma {item!r}: expected COLUMN=VALUE with a number") from None
    return out


def bounds_option(text: str | None) -> dict[str, tuple[float, float]] | None:
    """``--bounds terrain.mu=0.1:1.5,vehicle.h1c=0:1`` (an empty side: unbounded)."""
    if text is None:
        return None
    out: dict[str, tuple[float, float]] = {}
    for item in text.split(","):
        key, _, rng = item.partition("=")
        lo, sep, hi = rng.partition(":")
        try:
            if not sep:
                raise ValueError
            out[key.strip()] = (float(lo) if lo.strip() else -math.inf, float(hi) if hi.strip() else math.inf)
        except ValueError:
            raise ConfigError(f"--bounds {item!r}: expected PARAMETER=LOW:HIGH") from None
    return out


def add_common(p: Any) -> None:
    """The options both commands share."""
    p.add_argument("--columns", help="comma-separated columns to fit (default: see the description)")
    p.add_argument("--sigma", help="noise standard deviation: one number for every column, or COLUMN=VALUE,... "
                   "in the columns' units (default: each column scaled by its spread)")
    p.add_argument("--bounds", help="PARAMETER=LOW:HIGH,... (an empty side is unbounded; must contain the start)")
    p.add_argument("--out", help="report file: .json (table, correlation, singular values, statement) or .csv")
    p.add_argument("--plot", help="PNG file: measured against fitted, and the residuals")
    p.add_argument("--format", choices=("csv", "json"), default="csv", help="printed table format (default csv)")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")


def check_outputs(args: Any, extra: str | None = None) -> None:
    """Refuse bad or existing outputs before the fit runs."""
    from ..io import check_writable

    paths = [(args.out, (".json", ".csv"), "--out"), (args.plot, (".png",), "--plot"),
             (extra, (".toml",), "--write-toml")]
    seen = []
    for path, suffixes, opt in paths:
        if path is None:
            continue
        if not str(path).lower().endswith(suffixes):
            raise ConfigError(f"{opt} {str(path)!r}: expected a {' or '.join(suffixes)} file")
        check_writable(path, force=args.force)
        seen.append(str(path))
    if len(set(seen)) != len(seen):
        raise ConfigError("--out, --plot and --write-toml name the same file")


def report(args: Any, result: Any, command: str) -> None:
    """Print the table and the statement; write --out and --plot."""
    from ..io import write_text_atomic

    table = result.to_pandas()
    write_table(sys.stdout, table, args.format, command=command, reasons=REASONS)
    print(one_line(f"{command}: {result.statement}"), file=sys.stderr)
    for note in result.notes:
        print(one_line(f"{command}: {note}"), file=sys.stderr)
    if not result.success:
        print(one_line(f"{command}: the solver did not converge: {result.message}"), file=sys.stderr)
    if args.out:
        if str(args.out).lower().endswith(".json"):
            doc = json_table(command, table, reasons=REASONS)
            doc["fit"] = result.to_dict()
            doc["residuals"] = json_table(command, result.residual_table())["rows"]
            write_text_atomic(args.out, json.dumps(doc, indent=1, allow_nan=False) + "\n", force=args.force)
        else:
            write_text_atomic(args.out, table.to_csv(index=False, float_format="%.10g"), force=args.force)
        wrote(args.out)
    if args.plot:
        from ..plot import new_figure, save_png

        n = len(result.columns)
        fig, axes = new_figure(n, 2, figsize=(10.0, 2.4 * n + 0.6))
        result.plot(axes=axes)
        save_png(fig, args.plot, dpi=150, force=args.force)
        wrote(args.plot)
