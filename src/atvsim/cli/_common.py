"""Helpers shared by the command modules: one-line argparse errors, grids, presets, progress, JSON."""

from __future__ import annotations

import argparse
import json
import math
import re
from collections.abc import Callable, Mapping
from typing import Any, NoReturn

import numpy as np

from ..errors import ConfigError

__all__ = ["Parser", "PAPER_VEHICLE", "VEHICLE_HELP", "grid", "alpha_grid", "articulation_limit", "check_articulation",
           "vehicle", "speed_value", "number", "integer", "Progress", "json_table",
           "write_table", "user_path", "wrote", "one_line"]

#: A command-line word that is a value, not an option, when it starts with "-": a negative number or a range
#: of them ("-0.3", "-.5", "-1e-3", "-0.3:0.3:3", "-1,2"): a minus sign followed by a digit or ".digit".
NEGATIVE_VALUE = re.compile(r"^-\.?\d")
_ARGUMENT = re.compile(r"^argument (?P<opt>[^ :]+(?:/[^ :]+)*): ")
_REQUIRED = "the following arguments are required: "


class Parser(argparse.ArgumentParser):
    """An ArgumentParser for the ``atvsim`` commands.

    - Values may start with a minus sign: ``--alpha -0.3:0.3:3`` and ``--steer -0.2`` are values, not
      unknown options (no ``atvsim`` option looks like a number).
    - Every error is one line on stderr, exit status 2, naming the option and what it allows (its help).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse treats a word that starts with "-" as an option unless it matches this pattern (by
        # default only plain negative numbers such as "-0.3", not ranges such as "-0.3:0.3:3").
        self._negative_number_matcher = NEGATIVE_VALUE

    def _help_of(self, option: str) -> str:
        for action in self._actions:
            if option in action.option_strings or option == action.dest or option == action.metavar:
                text = action.help or ""
                if action.choices is not None and "choose from" not in text:
                    text = (f"{text}; " if text else "") + "one of " + ", ".join(map(str, action.choices))
                return text
        return ""

    def parse_args(self, args: Any = None, namespace: Any = None) -> Any:  # type: ignore[override]
        """Parse; unknown words are reported by the (sub-)command that got them, with its options."""
        ns, extras = self.parse_known_args(args, namespace)
        if extras:
            target: argparse.ArgumentParser = self
            while True:  # descend into the chosen sub-command(s)
                sub = next((a for a in target._actions if isinstance(a, argparse._SubParsersAction)), None)
                name = getattr(ns, sub.dest, None) if sub is not None else None
                if sub is None or name not in sub.choices:
                    break
                target = sub.choices[name]
            target.error("unrecognized arguments: " + " ".join(extras))
        return ns

    def error(self, message: str) -> NoReturn:
        message = " ".join(message.split())
        m = _ARGUMENT.match(message)
        if m:
            opt = m.group("opt").split("/")[0]
            allowed = self._help_of(opt)
            if allowed and "invalid choice" not in message:
                message += f"; {opt}: {allowed}"
        elif message.startswith(_REQUIRED):
            names = [n.strip() for n in message[len(_REQUIRED):].split(",")]
            commands = {a.dest: a for a in self._actions if isinstance(a, argparse._SubParsersAction)}
            if any(n in commands for n in names):  # a sub-command's internal name is never shown
                choices = [c for n in names if n in commands for c in commands[n].choices]
                self.exit(2, f"{self.prog}: error: a command is required: one of {', '.join(choices)} "
                          f"(see {self.prog} --help)\n")
            message = _REQUIRED + ", ".join(names) + "".join(
                f"; {n}: {self._help_of(n)}" for n in names if self._help_of(n))
        elif message.startswith("unrecognized arguments"):
            opts = [o for a in self._actions for o in a.option_strings if o.startswith("--") and o != "--help"]
            if opts:
                message += "; options: " + ", ".join(opts)
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def user_path(text: str | None) -> str | None:
    """A path typed on the command line, with ``~`` expanded (files never expand it)."""
    import os

    return None if text is None else os.path.expanduser(text)


#: Longest message printed, characters (a message is cut beyond it).
MAX_MESSAGE = 2000


def one_line(text: str) -> str:
    """A message as one line: line breaks and other control characters escaped, cut at `MAX_MESSAGE`."""
    out = "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in str(text))
    return out if len(out) <= MAX_MESSAGE else f"{out[:MAX_MESSAGE]}... (message cut)"


def wrote(path: Any, detail: str = "") -> None:
    """Report one written file on stderr: one line per file."""
    import sys

    print(one_line(f"wrote {path}" + (f" ({detail})" if detail else "")), file=sys.stderr)


def number(*, low: float | None = None, high: float | None = None) -> Callable[[str], float]:
    """An argparse ``type``: a finite float in [low, high] (the error adds the option's help)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value) or (low is not None and value < low) or (high is not None and value > high):
            rng = " and ".join(([f">= {low:g}"] if low is not None else []) + ([f"<= {high:g}"] if high is not None
                                                                               else []))
            raise argparse.ArgumentTypeError(f"{text!r}: expected a finite number" + (f" {rng}" if rng else ""))
        return value

    return parse


def integer(*, low: int | None = None, high: int | None = None) -> Callable[[str], int]:
    """An argparse ``type``: an integer in [low, high] (the error adds the option's help)."""

    def parse(text: str) -> int:
        try:
            value: int | None = int(text)
        except ValueError:
            value = None
        if value is None or (low is not None and value < low) or (high is not None and value > high):
            rng = (f" from {low} to {high}" if low is not None and high is not None
                   else f" >= {low}" if low is not None else f" <= {high}" if high is not None else "")
            raise argparse.ArgumentTypeError(f"{text!r}: expected an integer{rng}")
        return value

    return parse


#: The vehicle of the paper commands (kinematics, path, steady, stability, drawbar, paper audit, reproduce): the
#: seed paper's vehicle, so that their outputs reproduce the paper; ``atvsim maneuver`` defaults to a full-size
#: vehicle with steering hydraulics (bv206-class).
PAPER_VEHICLE = "paper-fig5"
#: The help of their --vehicle option (the same words in each).
VEHICLE_HELP = ("preset name or TOML file (default paper-fig5: the seed paper's 150 kg laboratory vehicle, as in "
                "its figures; atvsim maneuver defaults to the full-size bv206-class)")
#: The help of a --terrain option of the steady and linear analyses.
TERRAIN_HELP = "firm, soft, paper-soft or a terrain TOML file (default firm)"
#: The help of a table's --format option.
FORMAT_HELP = "csv (default) or json (docs: the JSON layout)"


def add_vehicle_options(p: Any, *, terrain: bool = False) -> None:
    """Add ``--vehicle`` (default `PAPER_VEHICLE`) and, with ``terrain``, ``--terrain`` (default firm) to ``p``."""
    p.add_argument("--vehicle", default=PAPER_VEHICLE, help=VEHICLE_HELP)
    if terrain:
        p.add_argument("--terrain", default="firm", help=TERRAIN_HELP)


def alpha_help(example: str) -> str:
    """The help of an --alpha grid option, with an example grid (``-0.3:0.3:3``)."""
    return (f"START:STOP:N in rad (e.g. {example}), one angle or A1,A2,...; within the vehicle's articulation "
            "limit (paper-fig5: 0.8 rad)")


def grid(text: str, option: str, unit: str, *, max_count: int = 1_000_000) -> np.ndarray:
    """Values typed as a range ``START:STOP:N`` (N evenly spaced, both ends included), one value ``V``, or a
    list ``V1,V2,...``: every option that takes a range takes the other two forms too."""
    in_unit = f" in {unit}" if unit else ""
    form = f"expected START:STOP:N (N values from START to STOP), one value or V1,V2,...{in_unit}"
    parts = text.split(":")
    try:
        if len(parts) == 3:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1 or count > max_count:
                raise ConfigError(f"{option} {text!r}: N = {count} must be from 1 to {max_count}")
            values = np.linspace(start, stop, count)
        elif len(parts) == 1:
            values = np.array([float(x) for x in text.split(",")])
        else:
            raise ValueError
    except ValueError:
        raise ConfigError(f"{option} {text!r}: {form}") from None
    if not np.all(np.isfinite(values)):
        raise ConfigError(f"{option} {text!r}: every value must be a finite number{in_unit}")
    return values


def alpha_grid(text: str) -> np.ndarray:
    """Articulation angles from ``--alpha``: START:STOP:N, one angle or A1,A2,... (rad)."""
    return grid(text, "--alpha", "rad")


#: Largest articulation angle of the shipped vehicles' steering data, rad: beyond it a vehicle whose own
#: limit is unknown gets a warning.
WARN_ALPHA = 0.8


def articulation_limit(veh: Any) -> tuple[float, str] | None:
    """The articulation limit of a vehicle with shipped steering data, rad, and the file that gives it.

    The limit is the steering's ``articulation_limit`` (``presets/steering/NAME.toml``, named by the vehicle's
    row in ``presets/maneuvers/vehicles.toml``); None for a vehicle without one.
    """
    from importlib import resources

    from ..io import read_toml
    from ..model.hydraulics import Cylinders

    with resources.as_file(resources.files("atvsim.presets").joinpath("maneuvers", "vehicles.toml")) as p:
        row = read_toml(p).get(getattr(veh, "name", "") or "")
    if not isinstance(row, dict) or not isinstance(row.get("steering"), str):
        return None
    return float(Cylinders.preset(row["steering"]).articulation_limit), f"presets/steering/{row['steering']}.toml"


def check_articulation(veh: Any, alphas: Any, option: str = "--alpha") -> None:
    """Refuse articulation angles beyond the vehicle's limit (`articulation_limit`); for a vehicle without
    one, warn (one line on stderr) beyond `WARN_ALPHA`."""
    import sys

    a = np.asarray(alphas, dtype=float).ravel()
    known = articulation_limit(veh)
    lim = known[0] if known else WARN_ALPHA
    out = np.flatnonzero(np.abs(a) > lim * (1 + 1e-12))
    if not out.size:
        return
    x = float(a[out[0]])
    name = getattr(veh, "name", "") or "(unnamed)"
    if known:
        raise ConfigError(f"{option}: alpha = {x!r} rad ({math.degrees(x):.0f} deg) is beyond the articulation "
                          f"limit of {name}, {lim:g} rad ({math.degrees(lim):.0f} deg; {known[1]}); allowed: "
                          f"-{lim:g} to {lim:g} rad")
    print(one_line(f"warning: {option}: alpha = {x!r} rad ({math.degrees(x):.0f} deg): no articulation limit is "
                   f"known for vehicle {name} (no steering data shipped for it) and the shipped vehicles stop at "
                   f"{WARN_ALPHA:g} rad; check that its units clear each other"), file=sys.stderr)


def vehicle(name: str) -> Any:
    from ..model.vehicle import load_vehicle

    return load_vehicle(name)


def speed_value(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"--speed {text!r}: expected a number in m/s") from None
    if not math.isfinite(value) or value < 0:
        raise ConfigError(f"--speed {text!r}: must be a finite speed >= 0 m/s")
    return value


class Progress:
    """A tqdm bar over simulated time that appears only for runs longer than a second."""

    def __init__(self, t_end: float) -> None:
        self.t_end = t_end
        self.bar: Any = None
        self.done = 0.0

    def __enter__(self) -> Progress:
        from tqdm import tqdm

        self.bar = tqdm(total=self.t_end, unit="s", desc="simulating", delay=1.0, leave=False,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated [{elapsed}]")
        return self

    def __call__(self, t: float) -> None:
        step = min(t, self.t_end) - self.done
        if step > 0:
            self.bar.update(step)
            self.done += step

    def __exit__(self, *exc: Any) -> None:
        self.bar.close()


def _plain(value: Any) -> Any:
    """A JSON value: numpy scalars as Python ones; non-finite floats are handled by the caller."""
    if isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)


def json_table(command: str, table: Any, *, reasons: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The one JSON layout of every ``--format json`` output (strict JSON: no NaN or Infinity tokens).

    ``{"command": ..., "version": ..., "columns": [...], "rows": [{column: value}, ...], "nulls": [...]}``:
    one object per table row, keyed by the CSV column names. A number that is not finite is written as
    ``null`` and listed in ``nulls`` as ``{"row": i, "column": c, "value": "inf" | "-inf" | "nan",
    "reason": ...}``, the reason from ``reasons[column]`` (else "not a finite number").
    """
    from .. import __version__

    reasons = dict(reasons or {})
    columns = [str(c) for c in table.columns]
    rows: list[dict[str, Any]] = []
    nulls: list[dict[str, Any]] = []
    for i, rec in enumerate(table.itertuples(index=False, name=None)):
        row: dict[str, Any] = {}
        for col, val in zip(columns, rec):
            val = _plain(val)
            if isinstance(val, float) and not math.isfinite(val):
                text = "nan" if math.isnan(val) else ("inf" if val > 0 else "-inf")
                nulls.append({"row": i, "column": col, "value": text,
                              "reason": reasons.get(col, "not a finite number")})
                val = None
            row[col] = val
        rows.append(row)
    return {"command": command, "version": __version__, "columns": columns, "rows": rows, "nulls": nulls}


def write_table(stream: Any, table: Any, fmt: str, *, command: str, reasons: Mapping[str, str] | None = None,
                float_format: str = "%.10g") -> None:
    """Write a table to ``stream`` as CSV (the default) or in the JSON layout of `json_table`."""
    if fmt == "json":
        doc = json_table(command, table, reasons=reasons)
        stream.write(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    else:
        stream.write(table.to_csv(index=False, float_format=float_format))
